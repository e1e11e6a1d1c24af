"""Calls from several threads at once are safe and give the documents one thread gives (every
computation releases the GIL, so they run in parallel; the speed-up is measured by
tools/bench/python_threads.py, not asserted here: timings belong in benchmarks)."""

from concurrent.futures import ThreadPoolExecutor

import dynstab
from conftest import without_timings


def one_analysis(alpha):
    # One lattice thread per call, so the threads (not the lattice) use the cores.
    return without_timings(dynstab.derivatives("transport", alpha=alpha, threads=1).to_dict())


def test_two_threads_give_the_documents_of_one():
    alphas = [0.0, 1.0, 2.0, 3.0] * 3
    serial = [one_analysis(a) for a in alphas]
    with ThreadPoolExecutor(max_workers=2) as pool:
        parallel = list(pool.map(one_analysis, alphas))
    assert parallel == serial
