#!/usr/bin/env python3
"""AVL's image planes (header iYsym, iZsym, Zsym): dynstab against AVL (OptVL, `pip install optvl`).

Usage:
  check_avl_images.py PATH_TO_DYNSTAB [--verbose]   live comparison, exit 1 on disagreement
  check_avl_images.py --record                       (re)write the reference JSON

Files (every one read unchanged by both programs):
- ellip.avl, ellip2.avl, testdes.avl: AVL's own distribution examples with iYsym = 1 (testdes'
  DESIGN variables are at their default 0, the geometry as written; a wall at y = 0:
  AVL doubles the half's CL, CD, Cm and their derivatives and reports CY, Cl, Cn and their
  derivatives as zero), crates/dynstab/tests/data/avl;
- ground_wing.avl (iZsym = 1: a ground plane under a wing, tail and fin), ground_half.avl
  (iYsym = 1 and iZsym = 1: the image in both planes, at Mach 0.3) and free_surface.avl
  (iYsym = -1, iZsym = -1: antisymmetric images, loads of the real half only), written for
  this check, crates/dynstab/tests/data/avl_images.

AVL runs with its vortex core off and CDp = 0 as in check_avl_distribution.py, whose mapping
of AVL's numbers onto dynstab's names and signs is used unchanged. --record writes
crates/dynstab/tests/data/avl_images/optvl_images_reference.json (lattice and, at (alpha, beta)
= (2, 0) and (5, 4) deg, totals, stability- and body-axis derivatives, control derivatives,
neutral point, CDff, and the strip loads as check_avl_distribution.py records them) for
crates/dynstab/tests/it/vlm_avl_images.rs.
"""
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent.parent
DIST = REPO / "crates" / "dynstab" / "tests" / "data" / "avl"
OWN = REPO / "crates" / "dynstab" / "tests" / "data" / "avl_images"
OUT = OWN / "optvl_images_reference.json"
sys.path.insert(0, str(HERE))
from check_avl_distribution import CONDITIONS, compare_files, main, record_file, write_reference  # noqa: E402
from check_avl_parity import import_optvl  # noqa: E402

FILES = {"ellip": DIST, "ellip2": DIST, "testdes": DIST, "ground_wing": OWN, "ground_half": OWN, "free_surface": OWN}


def record():
    optvl = import_optvl()
    ref = {
        "source": "OptVL 2.5.0 (AVL 3.4x), vortex core off, CDp = 0; see tools/crosscheck/check_avl_images.py",
        "conditions_deg": CONDITIONS,
        "files": {},
    }
    for name, folder in FILES.items():
        ref["files"][name] = {"folder": folder.name, **record_file(optvl, name, folder=folder)}
    write_reference(ref, OUT)


def compare(binary, verbose):
    return compare_files(binary, verbose, FILES, f"AVL image planes ({len(FILES)} files, unchanged)")


if __name__ == "__main__":
    sys.exit(main(__doc__, record, compare))
