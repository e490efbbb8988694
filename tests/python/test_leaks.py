"""No reference or memory leak when the bindings are called in a loop."""

import gc
import sys
import tracemalloc

import pytest

import shipstab


def calls(ship):
    shipstab.critical_speed(ship)
    shipstab.sweep(ship, n=64, parameters={"a22": (0.2, 0.4, 2)})
    shipstab.simulate(ship, duration=10, initial_velocity=(5, 0, 0), force=(1e5, 0, 1e6))
    shipstab.linearize(ship, 5.0)
    ship.with_({"a22": 0.31}).parameters()
    try:
        ship.get("nope")
    except ValueError:
        pass
    try:
        shipstab.simulate(ship, duration=100, initial_velocity=(5, 0, 0), max_steps=2)
    except shipstab.SolverError:
        pass


def test_no_reference_leak(ship):
    for _ in range(20):
        calls(ship)
    gc.collect()
    before_ship = sys.getrefcount(ship)
    before_total = sys.gettotalrefcount() if hasattr(sys, "gettotalrefcount") else None
    for _ in range(200):
        calls(ship)
    gc.collect()
    assert sys.getrefcount(ship) == before_ship
    if before_total is not None:  # debug interpreters only
        assert sys.gettotalrefcount() - before_total < 100


def test_no_memory_growth(ship):
    tracemalloc.start()
    try:
        # Warm-up under tracing: one-time caches and the interpreter's free lists (bounded; they
        # fill over the first few hundred rounds) are counted here.
        for _ in range(300):
            calls(ship)
        gc.collect()
        growth = []
        for _ in range(3):
            first, _ = tracemalloc.get_traced_memory()
            for _ in range(300):
                calls(ship)
            gc.collect()
            growth.append(tracemalloc.get_traced_memory()[0] - first)
    finally:
        tracemalloc.stop()
    # Each interval allocates ~100 MB of arrays. A leak grows in every interval (one 56-byte
    # object per round: 16.8 kB); a free list that fills up now and then grows in one.
    assert min(growth) < 12 * 1024, f"bytes retained per 300 rounds: {growth}"


@pytest.mark.parametrize("n", [1, 1000])
def test_sweep_arrays_are_freed(ship, n):
    import weakref

    s = shipstab.sweep(ship, n=n)
    before = sys.getrefcount(s.eigenvalues)
    ref = weakref.ref(s)
    del s
    gc.collect()
    assert ref() is None and before >= 2
