#!/usr/bin/env python3
"""Runs every cross-check script in this folder against a built dynstab binary.

Each script `check_*.py` takes the binary's path, recomputes a result independently
(numpy/scipy) and exits non-zero when dynstab disagrees beyond the stated tolerance.
"""
import pathlib
import subprocess
import sys

def main() -> int:
    binary = sys.argv[1] if len(sys.argv) > 1 else "target/release/dynstab"
    here = pathlib.Path(__file__).parent
    scripts = sorted(here.glob("check_*.py"))
    passed = failed = 0
    for script in scripts:
        print(f"-- {script.name}", flush=True)
        rc = subprocess.call([sys.executable, str(script), binary])
        if rc == 0:
            passed += 1
        else:
            failed += 1
            print(f"FAILED: {script.name} (exit {rc})", flush=True)
    print(f"crosscheck: {passed} passed, {failed} failed")
    return 1 if failed else 0

if __name__ == "__main__":
    sys.exit(main())
