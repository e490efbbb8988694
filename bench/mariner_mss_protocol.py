#!/usr/bin/env python3
"""MSS's maneuvering protocol on the plain-Python Mariner port (bench/mariner_turning_rk4.py):
Fossen's turncircle.m and zigzag.m (github.com/cybergalactic/MSS, LIBRARY/maneuvering) line by
line: untrimmed start (du = v = r = delta = 0, the bias terms act), explicit Euler h = 0.1 s,
the rudder ordered after 100 s (turning, -35 deg command: a port turn) or 10 s (10/10 zig-zag,
switching on the absolute heading), turncircle's measurement (first sample with
round(|psi| deg) >= 90 / 180 of the absolute heading; transfer from the origin, advance from
the execute point). Prints 679 / 389 / 1027 m and overshoots 4.99, 4.54 deg: MSS's numbers, so
the difference from shipstab's (trimmed start, rudder at t = 0, exact events, error-controlled
integrator: 594 / 440 / 1070 m, 4.91 / 4.46 deg) is the protocol, not the model.

Usage: python3 bench/mariner_mss_protocol.py
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mariner_turning_rk4 as mariner  # noqa: E402


def euler(x, h, delta_c):
    d = mariner.f(x, delta_c)
    return [a + h * b for a, b in zip(x, d)]


def turncircle(t_final=700.0, t_execute=100.0, h=0.1, ui_deg=-35.0):
    x = [0.0] * 7
    store1 = store2 = True
    x_execute = None
    for i in range(round(t_final / h) + 1):
        t = i * h
        if round(abs(x[5]) * 180 / math.pi) >= 90 and store1:
            transfer, advance, store1 = x[4], x[3], False
        if round(abs(x[5]) * 180 / math.pi) >= 180 and store2:
            tactical, store2 = x[4], False
        ui = 0.0 if round(t) < t_execute else math.radians(ui_deg)
        if i == round(t_execute / h) - 1:  # MATLAB's x(Nrudder), 1-based
            x_execute = x[3]
        x = euler(x, h, -ui)  # mariner.m: delta_c = -ui
    return abs(advance - x_execute), abs(transfer), abs(tactical)


def zigzag(a_deg=10.0, h_deg=10.0, t_final=600.0, t_execute=10.0, h=0.1):
    x = [0.0] * 7
    ui = 0.0
    psi = []
    for i in range(round(t_final / h) + 1):
        t = i * h
        p, r = math.degrees(x[5]), x[2]
        if round(t) == t_execute:
            ui = math.radians(a_deg)
        if round(t) > t_execute:
            if p >= h_deg and r > 0:
                ui = -math.radians(a_deg)
            elif p <= -h_deg and r < 0:
                ui = math.radians(a_deg)
        psi.append(p)
        x = euler(x, h, -ui)
    over = []
    for k in range(1, len(psi) - 1):
        peak = psi[k] >= psi[k - 1] and psi[k] > psi[k + 1] and psi[k] > h_deg
        trough = psi[k] <= psi[k - 1] and psi[k] < psi[k + 1] and psi[k] < -h_deg
        if peak or trough:
            over.append(abs(psi[k]) - h_deg)
    return over[:3]


if __name__ == "__main__":
    adv, tr, tac = turncircle()
    print(f"turncircle.m protocol: advance {adv:.0f} m, transfer {tr:.0f} m, "
          f"tactical diameter {tac:.0f} m (MSS: 679, 389, 1027)")
    o = zigzag()
    print(f"zigzag.m protocol 10/10: overshoots {o[0]:.2f}, {o[1]:.2f} deg (MSS: 4.99, 4.54)")
