#!/usr/bin/env python3
"""`dynstab modes FILE.avl --mass FILE.mass --linearization avl` against AVL's own eigenmode
analysis run live (OptVL, `pip install optvl`), on the aircraft of
crates/dynstab/tests/data/avl_modes/ (see avl_modes_reference.py for how AVL is set up).

Usage: check_avl_modes.py path/to/dynstab

For each aircraft, with AVL's apparent mass (its default) and AVL's default elevation 0 and
again with the elevation at the trimmed alpha: every AVL eigenvalue must have a dynstab
eigenvalue within 1e-3 relative (issue 10; measured <= 5.4e-4, lateral <= 2e-7). Eigenvalues
are axis-free, so no sign mapping is needed. Exits non-zero on disagreement.
"""
import json
import os
import subprocess
import sys

import avl_modes_reference as ref

TOLERANCE = 1e-3


def dynstab_eigenvalues(binary, geo, mass, velocity, elevation_deg):
    out = subprocess.run(
        [binary, "modes", str(ref.DATA / geo), "--mass", str(ref.DATA / mass),
         "--speed", str(velocity), "--linearization", "avl",
         "--elevation", repr(elevation_deg), "--json", "--vortex-core", "off"],
        check=True, capture_output=True, text=True).stdout
    doc = json.loads(out)
    return [complex(z[0], z[1]) for m in doc["modes"] for z in m["eigenvalues"]]


def main():
    # Absolute: the reference runs change directory (AFILE names are relative to the .avl).
    binary = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "target/release/dynstab")
    optvl = ref.import_optvl()
    worst = 0.0
    for name, geo, mass, v_si, unit in ref.CASES:
        # AVL takes the velocity in the mass file's units, dynstab's --speed is m/s.
        at_zero = ref.run(optvl, geo, mass, v_si / unit, True)
        level = ref.run(optvl, geo, mass, v_si / unit, True, at_zero["alpha_deg"])
        for label, avl in [("elevation 0", at_zero), ("elevation = alpha", level)]:
            ours = dynstab_eigenvalues(binary, geo, mass, v_si, avl["elevation_deg"])
            for re, im in avl["eigenvalues"]:
                a = complex(re, im)
                rel = min(abs(o - a) for o in ours) / abs(a)
                worst = max(worst, rel)
                flag = "" if rel < TOLERANCE else "   <-- FAIL"
                print(f"{name:9s} {label:18s} AVL {a.real:+.6f}{a.imag:+.6f}i  rel {rel:.2e}{flag}")
    print(f"worst relative difference {worst:.2e} (tolerance {TOLERANCE:.0e})")
    return 0 if worst < TOLERANCE else 1


if __name__ == "__main__":
    sys.exit(main())
