"""10^5 calls of modes("navion") grow the resident memory by less than 10 MB."""

import resource
import sys


def resident_mb():
    # Current resident set from /proc (Linux); ru_maxrss is the peak, not the current.
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * resource.getpagesize() / 2**20


def test_a_hundred_thousand_modes_calls_do_not_leak():
    import dynstab

    for _ in range(2000):  # reach the steady state (allocator pools, caches)
        dynstab.modes("navion")
    before = resident_mb()
    for _ in range(100_000):
        dynstab.modes("navion")
    grown = resident_mb() - before
    print(f"resident memory grew {grown:.2f} MB over 100000 calls", file=sys.stderr)
    assert grown < 10.0, f"grew {grown:.2f} MB"
