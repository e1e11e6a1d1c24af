#!/usr/bin/env python3
"""Runs every cross-check script in this folder against a built dynstab binary.

Each script `check_*.py` takes the binary's path, recomputes a result independently
(numpy/scipy, OptVL, JSBSim, Chromium) and exits non-zero when dynstab disagrees beyond the
stated tolerance. The scripts are independent, so two run at a time (the machine's two cores);
each one's output is printed whole, in name order, with its wall time.
"""
import concurrent.futures
import os
import pathlib
import subprocess
import sys
import time

# Two scripts at a time: CI's machine has two cores, and most scripts wait on a subprocess.
WORKERS = int(os.environ.get("DYNSTAB_CROSSCHECK_JOBS", "2"))


def run(script: pathlib.Path, binary: str):
    start = time.monotonic()
    done = subprocess.run([sys.executable, str(script), binary], stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True)
    return done.returncode, done.stdout, time.monotonic() - start


def main() -> int:
    binary = sys.argv[1] if len(sys.argv) > 1 else "target/release/dynstab"
    here = pathlib.Path(__file__).parent
    scripts = sorted(here.glob("check_*.py"))
    passed = failed = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, WORKERS)) as pool:
        futures = [(s, pool.submit(run, s, binary)) for s in scripts]
        for script, future in futures:
            rc, output, seconds = future.result()
            print(f"-- {script.name} ({seconds:.0f} s)", flush=True)
            print(output, end="" if output.endswith("\n") or not output else "\n", flush=True)
            if rc == 0:
                passed += 1
            else:
                failed += 1
                print(f"FAILED: {script.name} (exit {rc})", flush=True)
    print(f"crosscheck: {passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
