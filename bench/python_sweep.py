#!/usr/bin/env python3
"""A 10^6-point sweep from Python against the same sweep from C++ (not a timed test).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_sweep.py [--build build] [--repeat 7]

C++: build/bin/shipstab-bench's BM_SweepMillion (bench/bench_sweep_million.cpp: run_sweep into
preallocated arrays, the work shipstab.sweep does). Python: shipstab.sweep(n=10**6), the same
grid, returning numpy arrays. Both on 1 and 2 threads, alternating, --repeat runs each; the
target is min(Python) / min(C++) <= 1.2 (the minimum: the least disturbed run on a shared box).
"""

import argparse
import json
import pathlib
import statistics
import subprocess
import time

import shipstab


def cpp_time(bench, threads):
    """BM_SweepMillion/<threads>: mean of the iterations of one second [s]."""
    out = subprocess.run(
        [bench, f"--benchmark_filter=BM_SweepMillion/{threads}/", "--benchmark_format=json",
         "--benchmark_min_time=1"], capture_output=True, text=True, check=True).stdout
    (b,) = json.loads(out)["benchmarks"]
    return b["real_time"] / 1e3  # ms -> s


def python_time(ship, threads):
    """One timed shipstab.sweep of the same grid [s]."""
    start = time.perf_counter()
    s = shipstab.sweep(ship, u_min=0.5, u_max=12.0, n=10**6, threads=threads)
    elapsed = time.perf_counter() - start
    assert s.eigenvalues.shape == (10**6, 2)
    return elapsed


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build", help="the CMake build folder")
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    bench = str(pathlib.Path(args.build) / "bin" / "shipstab-bench")
    ship = shipstab.Vessel()
    python_time(ship, 1)  # warm-up (imports, first page faults)
    print("threads  C++ min/median [s]  Python min/median [s]  ratio of min / median")
    worst = 0.0
    for threads in (1, 2):
        # Alternate the two so that load from other processes hits both alike.
        cpp, py = [], []
        for _ in range(args.repeat):
            cpp.append(cpp_time(bench, threads))
            py.append(python_time(ship, threads))
        ratio_min = min(py) / min(cpp)
        ratio_median = statistics.median(py) / statistics.median(cpp)
        worst = max(worst, ratio_min)
        print(f"{threads:7d}  {min(cpp):.4f} / {statistics.median(cpp):.4f}      "
              f"{min(py):.4f} / {statistics.median(py):.4f}         "
              f"{ratio_min:.3f} / {ratio_median:.3f}")
    print(f"worst ratio of the minima {worst:.3f} (target <= 1.2): "
          f"{'ok' if worst <= 1.2 else 'MISSED'}")
    return 0 if worst <= 1.2 else 1


if __name__ == "__main__":
    raise SystemExit(main())
