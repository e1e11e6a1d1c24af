"""Every computation releases the GIL: two threads on two cores run lattice analyses in
parallel."""

import os
import time
from concurrent.futures import ThreadPoolExecutor

import pytest

import dynstab


def batch(n):
    # One lattice thread per call, so the threads (not the lattice) use the cores.
    for _ in range(n):
        dynstab.derivatives("transport", alpha=2, threads=1)


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="needs two cores")
def test_two_threads_run_a_batch_of_lattice_analyses_at_least_1_6_times_faster():
    batch(1)  # warm up
    n = 24
    start = time.perf_counter()
    batch(2 * n)
    one = time.perf_counter() - start
    start = time.perf_counter()
    with ThreadPoolExecutor(max_workers=2) as pool:
        list(pool.map(batch, [n, n]))
    two = time.perf_counter() - start
    assert one / two >= 1.6, f"one thread {one:.2f} s, two threads {two:.2f} s: speed-up {one / two:.2f}"
