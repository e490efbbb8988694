#!/usr/bin/env python3
"""A 35° turning circle of the Mariner (rudder command at t = 10 s), plotted with matplotlib.
Uses simulate() with a rudder schedule; the `maneuver` analyses (turning-circle and zig-zag
indices) will be bound in shipstab when they land.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/turning_circle.py [out.png]
"""

import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import shipstab  # noqa: E402

root = pathlib.Path(__file__).resolve().parents[2]
mariner = shipstab.load_vessel(str(root / "data" / "vessels" / "mariner.toml"))
u0 = mariner.get("design_speed")  # U0 [m/s]
t = shipstab.simulate(mariner, duration=600, output_interval=1.0, initial_velocity=(u0, 0, 0),
                      rudder=[(10.0, math.radians(35.0))])
fig, ax = plt.subplots(figsize=(5, 5))
ax.plot(t.y, t.x)  # north up, east right
ax.set_aspect("equal")
ax.set_xlabel("y (east) [m]")
ax.set_ylabel("x (north) [m]")
ax.set_title("Mariner, δ = 35° (starboard)")
out = sys.argv[1] if len(sys.argv) > 1 else "turning_circle.png"
fig.savefig(out, dpi=120, bbox_inches="tight")
print(out, "final heading", t.psi[-1], "rad, final r", t.r[-1], "rad/s")
