#!/usr/bin/env python3
"""Checks that the library's top-level modules form no import cycle (docs/architecture.md).

Reads every `crate::MODULE` reference outside test modules in crates/dynstab/src and exits
non-zero, naming the cycle, if any module reaches itself.
"""
import os
import re
import sys
from collections import defaultdict

ROOT = os.path.join(os.path.dirname(__file__), "..", "crates", "dynstab", "src")


def module_files(root, name):
    single = os.path.join(root, name + ".rs")
    if os.path.isfile(single):
        return [single]
    return [os.path.join(d, f) for d, _, fs in os.walk(os.path.join(root, name)) for f in fs if f.endswith(".rs")]


def main():
    names = sorted(n[:-3] if n.endswith(".rs") else n for n in os.listdir(ROOT) if n != "lib.rs")
    deps = defaultdict(set)
    for m in names:
        for path in module_files(ROOT, m):
            text = open(path, encoding="utf-8").read().split("#[cfg(test)]")[0]
            deps[m].update(d for d in re.findall(r"crate::([a-z_]+)", text) if d != m and d in names)

    def path_back(start, goal, seen):
        for d in sorted(deps[start]):
            if d == goal:
                return [d]
            if d not in seen:
                seen.add(d)
                rest = path_back(d, goal, seen)
                if rest:
                    return [d] + rest
        return None

    cycles = []
    for m in names:
        loop = path_back(m, m, set())
        if loop:
            cycles.append(" → ".join([m] + loop))
    for m in names:
        print(f"{m:17} uses {', '.join(sorted(deps[m])) or '-'}")
    if cycles:
        print("import cycles:\n  " + "\n  ".join(cycles))
        return 1
    print("no import cycles")
    return 0


if __name__ == "__main__":
    sys.exit(main())
