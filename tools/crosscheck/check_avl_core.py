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
reference holds them; crates/dynstab/tests/it/vlm_avl_core.rs compares them.
"""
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
        entry = dist.record_file(optvl, name, core=True)
        ref["files"][name] = {"nvor": entry["lattice"]["nvor"], **{k: entry[k] for k in ["cases", "strips", "signs"]}}
    dist.write_reference(ref, OUT)


def compare(binary, verbose):
    return dist.compare(binary, verbose, core=True)


if __name__ == "__main__":
    sys.exit(dist.main(__doc__, record, compare))
