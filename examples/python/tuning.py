#!/usr/bin/env python3
"""Tune the sway added mass so that the idealized ship loses directional stability at 3 m/s,
then check the tuned vessel with the root finder and a sweep, and save its vessel file.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/tuning.py [tuned.toml]
"""

import sys

import numpy as np

import shipstab

ship = shipstab.Vessel()
print("before:", shipstab.critical_speed(ship).u_crit, "m/s")
result = shipstab.tune(ship, free={"a22": (0.0, 2.0)}, critical_speed=3.0)
print(result.status, result.values)
tuned = result.vessel
print("after: ", shipstab.critical_speed(tuned).u_crit, "m/s")
s = shipstab.sweep(tuned, u_min=2.0, u_max=4.0, n=201)
print("first unstable speed on the grid:", s.u0[np.argmax(s.stability == shipstab.UNSTABLE)])
out = sys.argv[1] if len(sys.argv) > 1 else "tuned.toml"
with open(out, "w", encoding="utf-8") as f:
    f.write(tuned.to_toml())
print(out)
