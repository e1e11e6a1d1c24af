#!/usr/bin/env python3
"""AVL's default vortex core: dynstab `--vortex-core avl` against AVL (OptVL) with its defaults.

Usage:
  check_avl_core.py PATH_TO_DYNSTAB [--verbose]   live comparison, exit 1 on disagreement
  check_avl_core.py --record                       (re)write the reference JSON

The files, conditions, mappings and tolerance are check_avl_distribution.py's; only the kernel
differs: AVL runs with VRCOREC = 0, VRCOREW = 2 (avl.f's defaults: the Leishman R^4 core of radius
2 strip widths between components, 1e-4 strip widths within one, aic.f VVOR/VORVELC; the Trefftz
plane cored between components, atpforc.f TPFORC) and dynstab with `--vortex-core avl`.

--record writes crates/dynstab/tests/data/avl/optvl_core_reference.json: per file AVL's vortex
count, and at (alpha, beta) = (2, 0) and (5, 4) deg the mapped totals, derivatives, control
derivatives, neutral point, CDff (`cases`) and the strip loads (`strips`), as the distribution
reference holds them; crates/dynstab/tests/vlm_avl_core.rs compares them.
"""
import json
import os
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import check_avl_distribution as dist  # noqa: E402
from check_avl_parity import import_optvl  # noqa: E402

OUT = dist.DATA / "optvl_core_reference.json"


def record():
    optvl = import_optvl()
    ref = {
        "source": "OptVL 2.5.0 (AVL 3.4x), AVL's default vortex core (VRCOREC 0, VRCOREW 2), CDp = 0; "
        "see tools/crosscheck/check_avl_core.py",
        "conditions_deg": dist.CONDITIONS,
        "files": {},
    }
    for name in dist.FILES:
        s = dist.solver(optvl, name, core=True)
        nstrip = int(s.get_avl_fort_arr("CASE_I", "NSTRIP"))
        nvor = int(s.get_avl_fort_arr("CASE_I", "NVOR"))
        signs = dist.control_signs(s, s.get_control_names(), nvor, nstrip)
        cases, strips = [], []
        for a, b in dist.CONDITIONS:
            cases.append(dist.avl_values(s, a, b, signs))
            strips.append(dist.strip_values(s))
        ref["files"][name] = {"nvor": nvor, "cases": cases, "strips": strips, "signs": signs}
        print(f"{name}: {nvor} vortices")
        del s
    tmp = OUT.with_suffix(".tmp")
    tmp.write_text(json.dumps(ref, separators=(",", ":")))
    os.replace(tmp, OUT)
    print(f"wrote {OUT}")


def compare(binary, verbose):
    return dist.compare(binary, verbose, core=True)


if __name__ == "__main__":
    sys.exit(dist.main(__doc__, record, compare))
