#!/usr/bin/env python3
"""A 10^6-point sweep from Python against the same sweep from C++ (not a timed test).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_sweep.py [--build build] [--repeat 7]

C++: build/bin/shipstab-bench's BM_SweepMillion (bench/bench_sweep_million.cpp: run_sweep into
preallocated arrays, the work shipstab.sweep does). Python: shipstab.sweep(n=10**6), the same
grid, returning numpy arrays. Both on 1 and 2 threads; medians of --repeat runs. The target is
python / C++ <= 1.2.
"""

import argparse
import json
import pathlib
import statistics
import subprocess
import time

import shipstab


def cpp_times(bench, repeat):
    out = subprocess.run(
        [bench, "--benchmark_filter=BM_SweepMillion", "--benchmark_format=json",
         f"--benchmark_repetitions={repeat}", "--benchmark_report_aggregates_only=true"],
        capture_output=True, text=True, check=True).stdout
    result = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            threads = int(b["run_name"].split("/")[1])
            result[threads] = b["real_time"] / 1e3  # ms -> s
    return result


def python_time(threads, repeat):
    ship = shipstab.Vessel()
    shipstab.sweep(ship, u_min=0.5, u_max=12.0, n=10**6, threads=threads)  # warm-up
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        s = shipstab.sweep(ship, u_min=0.5, u_max=12.0, n=10**6, threads=threads)
        times.append(time.perf_counter() - start)
        assert s.eigenvalues.shape == (10**6, 2)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build", help="the CMake build folder")
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    bench = pathlib.Path(args.build) / "bin" / "shipstab-bench"
    cpp = cpp_times(str(bench), args.repeat)
    print("threads  C++ [s]  Python [s]  Python/C++")
    worst = 0.0
    for threads in sorted(cpp):
        py = python_time(threads, args.repeat)
        ratio = py / cpp[threads]
        worst = max(worst, ratio)
        print(f"{threads:7d}  {cpp[threads]:7.4f}  {py:10.4f}  {ratio:10.3f}")
    print(f"worst ratio {worst:.3f} (target <= 1.2): {'ok' if worst <= 1.2 else 'MISSED'}")
    return 0 if worst <= 1.2 else 1


if __name__ == "__main__":
    raise SystemExit(main())
