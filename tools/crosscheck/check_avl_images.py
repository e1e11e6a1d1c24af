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
neutral point, CDff) for crates/dynstab/tests/vlm_avl_images.rs.
"""
import json
import os
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent.parent
DIST = REPO / "crates" / "dynstab" / "tests" / "data" / "avl"
OWN = REPO / "crates" / "dynstab" / "tests" / "data" / "avl_images"
OUT = OWN / "optvl_images_reference.json"
sys.path.insert(0, str(HERE))
from check_avl_distribution import (  # noqa: E402
    CONDITIONS, Tally, avl_values, control_signs, lattice, main,
)
from check_avl_parity import import_optvl  # noqa: E402

FILES = {"ellip": DIST, "ellip2": DIST, "testdes": DIST, "ground_wing": OWN, "ground_half": OWN, "free_surface": OWN}


def solver(optvl, name):
    os.chdir(FILES[name])
    s = optvl.OVLSolver(geo_file=f"{name}.avl")
    s.set_avl_fort_arr("CASE_R", "VRCOREC", 0.0)
    s.set_avl_fort_arr("CASE_R", "VRCOREW", 0.0)
    s.set_parameter("CD0", 0.0)
    return s


def signs_of(s):
    nstrip = int(s.get_avl_fort_arr("CASE_I", "NSTRIP"))
    nvor = int(s.get_avl_fort_arr("CASE_I", "NVOR"))
    return control_signs(s, s.get_control_names(), nvor, nstrip)


def record():
    optvl = import_optvl()
    ref = {
        "source": "OptVL 2.5.0 (AVL 3.4x), vortex core off, CDp = 0; see tools/crosscheck/check_avl_images.py",
        "conditions_deg": CONDITIONS,
        "files": {},
    }
    for name, folder in FILES.items():
        s = solver(optvl, name)
        lat = lattice(s)
        signs = signs_of(s)
        cases = [avl_values(s, a, b, signs) for a, b in CONDITIONS]
        ref["files"][name] = {
            "folder": folder.name,
            "lattice": lat,
            "cases": cases,
            "signs": signs,
        }
        print(f"{name}: {lat['nvor']} vortices, controls {signs}")
        del s
    tmp = OUT.with_suffix(".tmp")
    tmp.write_text(json.dumps(ref, separators=(",", ":")))
    os.replace(tmp, OUT)
    print(f"wrote {OUT}")


def dyn_values(binary, name, alpha, beta):
    import subprocess

    d = json.loads(
        subprocess.check_output(
            [binary, "derivatives", str(FILES[name] / f"{name}.avl"), "--alpha", str(alpha),
             "--beta", str(beta), "--json"]
        )
    )
    out = {f"total {k}": v for k, v in d["totals"].items()}
    out.update({f"stab {k}": v for k, v in d["stability_axes"].items()})
    out.update({f"body {k}": v for k, v in d["body_axes"].items()})
    out["np x_np"] = d["neutral_point_x"]
    out["vortices"] = d["vortices"]
    return out


def compare(binary, verbose):
    optvl = import_optvl()
    tally = Tally()
    for name in FILES:
        s = solver(optvl, name)
        nvor = int(s.get_avl_fort_arr("CASE_I", "NVOR"))
        signs = signs_of(s)
        for alpha, beta in CONDITIONS:
            avl = avl_values(s, alpha, beta, signs)
            dyn = dyn_values(binary, name, alpha, beta)
            if dyn["vortices"] != nvor:
                tally.failures.append(f"{name}: vortex count dynstab {dyn['vortices']} vs AVL {nvor}")
            tally.compare(avl, dyn, f"{name} a={alpha:g} b={beta:g}", verbose)
        del s
    return tally.report(f"AVL image planes ({len(FILES)} files, unchanged) at {CONDITIONS} deg")


if __name__ == "__main__":
    sys.exit(main(__doc__, record, compare))
