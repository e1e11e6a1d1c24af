"""Per-call overhead of the Python package over the library call, and simulate's arrays
against writing the CSV.

    python crates/dynstab-py/bench/overhead.py

The overhead of a call is its wall time in Python minus `result.library_seconds` (the time the
binding measures around the command's `run`, its documents and dropping its outcome: what a
Rust caller of `run` pays): keyword arguments to a request, JSON both ways, the request's
parsing, the call through PyO3 with the GIL released, the result dict and the Result object.
Target: under 50 µs (docs/python.md).
"""

import statistics
import tempfile
import time
from pathlib import Path

import dynstab


def overhead(label, call, n):
    call()  # warm up
    walls, libs = [], []
    for _ in range(n):
        start = time.perf_counter()
        result = call()
        walls.append(time.perf_counter() - start)
        libs.append(result.library_seconds)
    wall, lib = statistics.median(walls), statistics.median(libs)
    extra = statistics.median(w - l for w, l in zip(walls, libs))
    print(f"{label:<34} wall {wall * 1e6:10.1f} µs  library {lib * 1e6:10.1f} µs  overhead {extra * 1e6:7.1f} µs")
    return extra


def main():
    print("per-call overhead (median):")
    worst = max(
        overhead('modes("navion")', lambda: dynstab.modes("navion"), 2000),
        overhead('trim("navion")', lambda: dynstab.trim("navion"), 2000),
        overhead("simulate 1,000 steps", lambda: dynstab.simulate("navion", input=["elevator:3211:6:1"], duration=10, dt=0.01), 300),
    )
    print(f"worst overhead {worst * 1e6:.1f} µs (target < 50 µs)")

    print("\nsimulate returning 10^6 rows (navion, 10,000 s at dt 0.01):")
    kwargs = dict(input=["elevator:3211:1:1"], duration=10000.0, dt=0.01, no_trim=False, max_cpu=600)
    start = time.perf_counter()
    traj = dynstab.simulate("navion", **kwargs)
    arrays = time.perf_counter() - start
    print(f"  numpy arrays {traj.values.shape}: {arrays:.2f} s (library {traj.library_seconds:.2f} s)")
    with tempfile.TemporaryDirectory() as d:
        start = time.perf_counter()
        dynstab.simulate("navion", output=str(Path(d) / "run.csv"), **kwargs)
        csv = time.perf_counter() - start
        size = (Path(d) / "run.csv").stat().st_size
    print(f"  the same run writing the CSV ({size / 2**20:.0f} MB): {csv:.2f} s; ratio CSV/arrays {csv / arrays:.2f}")


if __name__ == "__main__":
    main()
