#!/usr/bin/env python3
"""The Python package releases the GIL: a batch of lattice analyses on two threads against one.

Run after `pip install ./crates/dynstab-py`: `python3 tools/bench/python_threads.py`. Prints
both times and the speed-up (2 on two idle cores is the ideal; the target is at least 1.6).
"""
import time
from concurrent.futures import ThreadPoolExecutor

import dynstab


def batch(n):
    for _ in range(n):
        dynstab.derivatives("transport", alpha=2, threads=1)


def main():
    batch(1)  # warm up
    n = 24
    start = time.perf_counter()
    batch(2 * n)
    one = time.perf_counter() - start
    start = time.perf_counter()
    with ThreadPoolExecutor(max_workers=2) as pool:
        list(pool.map(batch, [n, n]))
    two = time.perf_counter() - start
    print(f"{2 * n} analyses: one thread {one:.2f} s, two threads {two:.2f} s, speed-up {one / two:.2f}")


if __name__ == "__main__":
    main()
