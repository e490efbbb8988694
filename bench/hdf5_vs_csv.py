#!/usr/bin/python3
"""A stability map written as CSV and as HDF5: file sizes and the time to load it into numpy.

Usage: /usr/bin/python3 bench/hdf5_vs_csv.py [build/bin/shipstab] [--n 1000] [--repeat 3]

Runs `shipstab sweep` over an n x n map (u0 in [1, 15] m/s x added_mass.a22_ratio in [0.5, 1.5]),
once to map.csv and once to map.h5 (in a temporary folder), then loads every number of each:
numpy.loadtxt of the CSV's numeric columns against h5py reading the grid datasets and axes.
Must hold (issue 17): HDF5 size <= 1/5 of the CSV, HDF5 load >= 10x faster. Exit 1 otherwise.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np


def best_of(repeat, load):
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        load()
        best = min(best, time.perf_counter() - t0)
    return best


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("cli", nargs="?", default="build/bin/shipstab")
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        csv_path, h5_path = os.path.join(tmp, "map.csv"), os.path.join(tmp, "map.h5")
        args = [a.cli, "sweep", "--u-min", "1", "--u-max", "15", "--n", str(a.n), "--param", "a22",
                "--from", "0.5", "--to", "1.5", "--n-param", str(a.n), "--quiet"]
        write = {}
        for path in (csv_path, h5_path):
            t0 = time.perf_counter()
            subprocess.run(args + ["--out", path], check=True)
            write[path] = time.perf_counter() - t0
        header = open(csv_path).readline().strip().split(",")
        numeric = [i for i, c in enumerate(header) if c != "stability"]

        def load_csv():
            return np.loadtxt(csv_path, delimiter=",", skiprows=1, usecols=numeric)

        def load_h5():
            with h5py.File(h5_path, "r") as f:
                return {k: f[k][()] for k in f.keys()}

        t_csv, t_h5 = best_of(a.repeat, load_csv), best_of(a.repeat, load_h5)
        size_csv, size_h5 = os.path.getsize(csv_path), os.path.getsize(h5_path)
        result = {
            "grid": f"{a.n} x {a.n}",
            "csv_bytes": size_csv,
            "hdf5_bytes": size_h5,
            "size_ratio_csv_over_hdf5": round(size_csv / size_h5, 2),
            "write_csv_s": round(write[csv_path], 3),
            "write_hdf5_s": round(write[h5_path], 3),
            "numpy_loadtxt_s": round(t_csv, 3),
            "h5py_load_s": round(t_h5, 4),
            "load_speedup": round(t_csv / t_h5, 1),
        }
        print(json.dumps(result, indent=2))
        ok = size_h5 * 5 <= size_csv and t_h5 * 10 <= t_csv
        if not ok:
            print("FAILED: HDF5 must be <= 1/5 of the CSV and load >= 10x faster", file=sys.stderr)
        return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
