#!/usr/bin/env python3
"""Stability map of the idealized ship: the largest real eigenvalue of the sway-yaw subsystem
over surge speed u0 and the added-mass ratio a22/m, with the critical-speed curve.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/stability_map.py [out.png]
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import shipstab  # noqa: E402

ship = shipstab.Vessel()
s = shipstab.sweep(ship, u_min=0.5, u_max=12.0, n=300,
                   parameters={"added_mass.a22_ratio": (0.1, 0.6, 200)})
a22 = s.parameter_values[0]

# u_crit(a22) from the root finder, one vessel per value (eq. 24 for this ship).
u_crit = [shipstab.critical_speed(ship.with_({"added_mass.a22_ratio": a})).u_crit for a in a22]

fig, ax = plt.subplots(figsize=(7, 4.5))
limit = np.abs(s.max_real).max()
mesh = ax.pcolormesh(s.u0, a22, s.max_real, cmap="RdBu_r", vmin=-limit, vmax=limit,
                     shading="auto")
ax.plot([u if u is not None else np.nan for u in u_crit], a22, "k-", label="u_crit (eq. 24)")
ax.set_xlabel("surge speed u0 [m/s]")
ax.set_ylabel("a22 / m [-]")
ax.set_title("max Re λ of the sway–yaw subsystem [1/s]")
fig.colorbar(mesh, ax=ax)
ax.legend(loc="upper right")
out = sys.argv[1] if len(sys.argv) > 1 else "stability_map.png"
fig.savefig(out, dpi=120, bbox_inches="tight")
print(out)
