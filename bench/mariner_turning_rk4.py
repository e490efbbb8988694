#!/usr/bin/env python3
"""Plain-Python port of the Mariner (MSS mariner.m, data/vessels/mariner.toml) turning circle
with classic RK4, h = 0.1 s: the reference of issue 12's speed target (shipstab's turning
circle, bench_maneuver.cpp BM_TurningMariner, must take <= 1/100 of this time).

The same maneuver as `shipstab maneuver turning --vessel data/vessels/mariner.toml
--rudder-deg 35`: 35 deg to starboard from the straight-course trim (the trim is taken from
shipstab's numbers below, delta0 = -1.1078 deg), run to 720 deg heading change. Prints the time
taken and advance / transfer / tactical diameter (linear interpolation at 90/180 deg) for a
plausibility check against shipstab's event-located values.

Usage: python3 bench/mariner_turning_rk4.py
"""
import math
import time

L, U0 = 160.93, 7.7175
m, Iz, xG = 798e-5, 39.2e-5, -0.023
C = dict(Xudot=-42e-5, Xu=-184e-5, Xuu=-110e-5, Xuuu=-215e-5, Xvv=-899e-5, Xrr=18e-5,
         Xdd=-95e-5, Xudd=-190e-5, Xrv=798e-5, Xvd=93e-5, Xuvd=93e-5,
         Yvdot=-748e-5, Yrdot=-9.354e-5, Yv=-1160e-5, Yr=-499e-5, Yvvv=-8078e-5, Yvvr=15356e-5,
         Yvu=-1160e-5, Yru=-499e-5, Yd=278e-5, Yddd=-90e-5, Yud=556e-5, Yuud=278e-5,
         Yvdd=-4e-5, Yvvd=1190e-5, Y0=-4e-5, Y0u=-8e-5, Y0uu=-4e-5,
         Nvdot=4.646e-5, Nrdot=-43.8e-5, Nv=-264e-5, Nr=-166e-5, Nvvv=1636e-5, Nvvr=-5483e-5,
         Nvu=-264e-5, Nru=-166e-5, Nd=-139e-5, Nddd=45e-5, Nud=-278e-5, Nuud=-139e-5,
         Nvdd=13e-5, Nvvd=-489e-5, N0=3e-5, N0u=6e-5, N0uu=3e-5)
m11 = m - C["Xudot"]
m22 = m - C["Yvdot"]
m23 = m * xG - C["Yrdot"]
m32 = m * xG - C["Nvdot"]
m33 = Iz - C["Nrdot"]
det = m22 * m33 - m23 * m32
DMAX, RATE = math.radians(40.0), math.radians(5.0)


def f(x, delta_c):
    """MSS mariner.m: x = [du, v, r, x, y, psi, delta] (delta in the source sign)."""
    c = C
    U = math.sqrt((U0 + x[0]) ** 2 + x[1] ** 2)
    du, v, r, psi, d = x[0] / U, x[1] / U, x[2] * L / U, x[5], x[6]
    delta_c = max(-DMAX, min(DMAX, delta_c))
    d_dot = max(-RATE, min(RATE, delta_c - d))
    X = (c["Xu"] * du + c["Xuu"] * du ** 2 + c["Xuuu"] * du ** 3 + c["Xvv"] * v ** 2
         + c["Xrr"] * r ** 2 + c["Xrv"] * r * v + c["Xdd"] * d ** 2 + c["Xudd"] * du * d ** 2
         + c["Xvd"] * v * d + c["Xuvd"] * du * v * d)
    Y = (c["Yv"] * v + c["Yr"] * r + c["Yvvv"] * v ** 3 + c["Yvvr"] * v ** 2 * r
         + c["Yvu"] * v * du + c["Yru"] * r * du + c["Yd"] * d + c["Yddd"] * d ** 3
         + c["Yud"] * du * d + c["Yuud"] * du ** 2 * d + c["Yvdd"] * v * d ** 2
         + c["Yvvd"] * v ** 2 * d + (c["Y0"] + c["Y0u"] * du + c["Y0uu"] * du ** 2))
    N = (c["Nv"] * v + c["Nr"] * r + c["Nvvv"] * v ** 3 + c["Nvvr"] * v ** 2 * r
         + c["Nvu"] * v * du + c["Nru"] * r * du + c["Nd"] * d + c["Nddd"] * d ** 3
         + c["Nud"] * du * d + c["Nuud"] * du ** 2 * d + c["Nvdd"] * v * d ** 2
         + c["Nvvd"] * v ** 2 * d + (c["N0"] + c["N0u"] * du + c["N0uu"] * du ** 2))
    return [X * (U ** 2 / L) / m11,
            -(-m33 * Y + m23 * N) * (U ** 2 / L) / det,
            (-m32 * Y + m22 * N) * (U ** 2 / L ** 2) / det,
            (math.cos(psi) * (U0 / U + du) - math.sin(psi) * v) * U,
            (math.sin(psi) * (U0 / U + du) + math.cos(psi) * v) * U,
            r * (U / L),
            d_dot]


def rk4(x, h, dc):
    k1 = f(x, dc)
    k2 = f([a + 0.5 * h * b for a, b in zip(x, k1)], dc)
    k3 = f([a + 0.5 * h * b for a, b in zip(x, k2)], dc)
    k4 = f([a + h * b for a, b in zip(x, k3)], dc)
    return [a + h / 6.0 * (b1 + 2 * b2 + 2 * b3 + b4) for a, b1, b2, b3, b4 in zip(x, k1, k2, k3, k4)]


def main():
    # Straight-course trim of shipstab (Delta u, v, delta0 in the source sign = -shipstab's).
    x = [7.716047523328282 - U0, 0.00914055618689496, 0.0, 0.0, 0.0, 0.0,
         math.radians(1.107796667873672)]
    delta_c = -math.radians(35.0)  # source sign: -35 deg turns to starboard
    h, t = 0.1, 0.0
    marks = {}
    start = time.perf_counter()
    while x[5] < 4.0 * math.pi:
        prev = x
        x = rk4(x, h, delta_c)
        t += h
        for k, target in ((90, math.pi / 2), (180, math.pi)):
            if k not in marks and prev[5] < target <= x[5]:
                w = (target - prev[5]) / (x[5] - prev[5])
                marks[k] = [p + w * (q - p) for p, q in zip(prev[3:5], x[3:5])]
    elapsed = time.perf_counter() - start
    print(f"python RK4 h = {h} s: {t:.1f} s simulated in {elapsed:.3f} s wall")
    print(f"advance {marks[90][0]:.1f} m, transfer {marks[90][1]:.1f} m, "
          f"tactical diameter {marks[180][1]:.1f} m (x, y from the start; heading axis)")


if __name__ == "__main__":
    main()
