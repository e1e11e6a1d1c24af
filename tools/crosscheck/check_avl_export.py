#!/usr/bin/env python3
"""AVL export round trip: dynstab geometry -> `dynstab export avl` -> AVL (OptVL) gives dynstab's
numbers.

Usage: check_avl_export.py PATH_TO_DYNSTAB [--verbose]. Exit status 1 on any disagreement.

Cases: every built-in geometry (uav, uav-vtail35/47/55, transport) and a dynstab TOML geometry
(a cambered, twisted wing with ailerons, mirrored, plus a fin with a rudder), each exported with
`dynstab export avl NAME -o x.avl`.

1. Fidelity of the file: `dynstab derivatives` on the exported .avl equals `dynstab derivatives`
   on the original geometry (every number of the JSON but the run times, 1e-9 relative to max(|value|, 1e-6)). The
   TOML case uses uniform spacing with per-section counts, which every reading of the spacing
   rules turns into the same lattice, so this holds independent of how the .avl reader
   interprets non-uniform spacing.
2. AVL on the exported file: the exported file is put in the canonical form of
   check_avl_parity.py (uniform spacing, AVL's strip allocation, mean incidence: the form in
   which AVL and dynstab build the identical lattice) and OptVL and `dynstab derivatives` are
   both run on that same file at (alpha, beta) = (2, 0) and (5, 4) deg, with the sign mapping and
   tolerances of check_avl_parity.py (1e-5 of each quantity's largest |AVL value|). Comparing
   both programs on the same exported file keeps this check independent of the .avl reader's
   spacing rules.
"""
import json
import os
import pathlib
import subprocess
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import check_avl_parity as parity  # noqa: E402

BUILTINS = ["uav", "uav-vtail35", "uav-vtail47", "uav-vtail55", "transport"]
FIDELITY_TOL = 1e-9
# The built-ins are .avl files whose camber is given by NACA lines, read as AVL's slope tables;
# the export recognises those tables and writes the original NACA lines back, so the exported
# file gives the same numbers: measured 0 to 7.6e-15 (transport). (A mean line from an AFILE or
# inline AIRFOIL is still written as a dense tabulated mean line, which AVL re-fits: about 1e-4
# to 5e-3 in the earlier measurement; no built-in uses one.)
BUILTIN_FIDELITY_TOL = 1e-9

TOML = """
name = "Export test wing"
mach = 0.0
cd_profile = 0.0

[reference]
area = 0.48
chord = 0.24
span = 2.0
point = [-0.06, 0.0, 0.0]

[[surface]]
name = "Wing"
n_chord = 6
chord_spacing = 0.0
mirror = true

[[surface.section]]
leading_edge = [0.0, 0.0, 0.0]
chord = 0.28
incidence_deg = 2.0
naca = "2412"
n_span = 10
span_spacing = 0.0

[[surface.section]]
leading_edge = [-0.02, 0.6, -0.03]
chord = 0.24
incidence_deg = 2.0
naca = "2412"
n_span = 6
span_spacing = 0.0

[[surface.section.control]]
name = "aileron"
x_hinge = 0.75
sign_duplicate = -1.0

[[surface.section]]
leading_edge = [-0.05, 1.0, -0.05]
chord = 0.18
incidence_deg = 2.0
naca = "2412"

[[surface.section.control]]
name = "aileron"
x_hinge = 0.75
sign_duplicate = -1.0

[[surface]]
name = "Fin"
n_chord = 4
chord_spacing = 0.0

[[surface.section]]
leading_edge = [-0.62, 0.0, 0.0]
chord = 0.16
n_span = 5
span_spacing = 0.0

[[surface.section.control]]
name = "rudder"
x_hinge = 0.6

[[surface.section]]
leading_edge = [-0.68, 0.0, -0.25]
chord = 0.10

[[surface.section.control]]
name = "rudder"
x_hinge = 0.6
"""


def flatten(prefix, v, out):
    if isinstance(v, dict):
        for k, x in v.items():
            flatten(f"{prefix}.{k}", x, out)
    elif isinstance(v, list):
        for i, x in enumerate(v):
            flatten(f"{prefix}[{i}]", x, out)
    elif isinstance(v, (int, float)) and not isinstance(v, bool):
        out[prefix] = float(v)


def derivatives(binary, geometry, alpha=2.0, beta=0.0):
    return json.loads(subprocess.check_output(
        # One kernel for the source and its export (a TOML source's default is the singular
        # one, an .avl file's AVL's core).
        [binary, "derivatives", str(geometry), "--alpha", str(alpha), "--beta", str(beta), "--json",
         "--vortex-core", "off"]))


def main():
    if len(sys.argv) < 2:
        print("usage: check_avl_export.py PATH_TO_DYNSTAB [--verbose]")
        return 2
    binary = os.path.abspath(sys.argv[1])
    verbose = "--verbose" in sys.argv
    optvl = parity.import_optvl()
    failures = []
    results = []
    with tempfile.TemporaryDirectory(prefix="avlexport") as tmp:
        tmp = pathlib.Path(tmp)
        toml = tmp / "export-test.toml"
        toml.write_text(TOML)
        for source in BUILTINS + [toml]:
            label = source if isinstance(source, str) else "TOML geometry"
            exported = tmp / f"{pathlib.Path(str(source)).stem}-exported.avl"
            subprocess.check_output([binary, "export", "avl", str(source), "-o", str(exported)])
            # 1. Fidelity: same numbers from the exported file as from the original.
            a, b = {}, {}
            flatten("", derivatives(binary, source, 5.0, 4.0), a)
            flatten("", derivatives(binary, exported, 5.0, 4.0), b)
            worst = 0.0
            for k, v in a.items():
                if "timing" in k:  # run times, not results
                    continue
                if k not in b:
                    failures.append(f"{label}: exported file lacks {k}")
                    continue
                worst = max(worst, abs(b[k] - v) / max(abs(v), 1e-6))
            print(f"  {label}: dynstab on the exported .avl vs the original: worst {worst:.1e} ({len(a)} numbers)")
            tol = FIDELITY_TOL if not isinstance(source, str) else BUILTIN_FIDELITY_TOL
            if not worst <= tol:
                failures.append(f"{label}: exported file changes dynstab's numbers by {worst:.2e}")
            # 2. OptVL and dynstab on the same (canonical) exported file.
            text = exported.read_text()
            canon = tmp / f"{exported.stem}-canonical.avl"
            canon.write_text(parity.canonical(text))
            signs = parity.control_signs(text)
            for alpha, beta in parity.CONDITIONS:
                avl = parity.run_avl(optvl, canon, alpha, beta)
                dyn = parity.run_dynstab(binary, canon, alpha, beta)
                case = f"{label} a={alpha:g} b={beta:g}"
                if avl["nvor"] != dyn["vortices"]:
                    failures.append(f"{case}: vortex count AVL {avl['nvor']} vs dynstab {dyn['vortices']}")
                results.append((case, parity.pairs(avl, dyn, signs)))
    scale = {}
    for _, rows in results:
        for fam, name, _, a in rows:
            scale[name] = max(scale.get(name, parity.FLOOR[fam]), abs(a))
    worst = (0.0, "")
    for case, rows in results:
        for fam, name, d, a in rows:
            err = abs(d - a) / scale[name]
            if verbose:
                print(f"    {case:30s} {name:18s} dynstab {d: .6e}  AVL {a: .6e}  rel {err:.1e}")
            if err > parity.TOL[fam]:
                failures.append(f"{case}: {name}: dynstab {d:.8g} vs AVL {a:.8g} (rel {err:.2e})")
            if err > worst[0]:
                worst = (err, f"{case} {name}")
    print(f"  OptVL vs dynstab on the exported files ({len(results)} cases): worst {worst[0]:.1e} ({worst[1]})")
    for f in failures:
        print("FAIL", f)
    if failures:
        return 1
    print("check_avl_export: AVL on the exported files gives dynstab's numbers")
    return 0


if __name__ == "__main__":
    sys.exit(main())
