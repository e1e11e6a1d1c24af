#!/usr/bin/env python3
"""AVL's own distribution examples, unchanged: dynstab against AVL (OptVL, `pip install optvl`).

Usage:
  check_avl_distribution.py PATH_TO_DYNSTAB [--verbose]   live comparison, exit 1 on disagreement
  check_avl_distribution.py --record                       (re)write the reference JSON

The files are AVL 3.32's `runs/` folder as mirrored by github.com/RobotLocomotion/avl (see
crates/dynstab/tests/data/avl/ORIGIN.md), kept byte for byte. Every file is read by both
programs as it is; AVL runs with its vortex core off (VRCOREC = VRCOREW = 0: dynstab's default
is the singular kernel) and with the header CDp set to 0 (AVL adds CDp as a drag along the free
stream, which tilts CY in sideslip; dynstab reports CDp separately).

--record writes crates/dynstab/tests/data/avl/optvl_reference.json with, per file: AVL's vortex
count, every vortex's bound-leg end points RV1, RV2, force point RV, control point RC and normal
ENC (in dynstab body axes: (x, y, z) = (-X, Y, -Z) of AVL's), and at (alpha, beta) = (2, 0) and
(5, 4) deg AVL's totals, stability- and body-axis derivatives, control derivatives, neutral point
and CDff, each already mapped onto dynstab's names and conventions (the mapping is the one of
check_avl_parity.py, whose docstring explains it), so that crates/dynstab/tests/it/vlm_avl_distribution.rs
compares without any conversion; and at both conditions the span loading, AVL's strip forces
(SFFORC) in AVL's strip order, which is dynstab's (`strips`): per strip y, z (the strip's first
bound leg's midpoint, body axes), CHORD, area CHORD*WSTRIP, CL_LSTRP (cl), CD_LSTRP (cd),
CNC/CHORD (cn) and CNC/CREF (c_cl_over_cref). Strip coefficients are dot products of the strip
force with directions, unchanged by the 180-degree rotation between AVL's axes and dynstab's. A control's sign s (dynstab reports elevator / aileron / rudder
derivatives per trailing edge down / right trailing edge down / trailing edge left) is decided
here from AVL's own lattice: the area-weighted body y (z for the rudder) component of AVL's
hinge-vector × deflection-gain over the panels it moves (aileron: times the side); a control
whose sum vanishes (within 1e-6 of the total) keeps AVL's sign, as dynstab does.
"""
import json
import math
import os
import pathlib
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent.parent
DATA = REPO / "crates" / "dynstab" / "tests" / "data" / "avl"
OUT = DATA / "optvl_reference.json"
sys.path.insert(0, str(HERE))
from check_avl_parity import COEFS, VARS, AVL_VAR, dyn_key, import_optvl  # noqa: E402

CONDITIONS = [(2.0, 0.0), (5.0, 4.0)]

# Quantities dynstab does not yet compute as AVL does (printed, not asserted). Empty: the
# Trefftz-plane drag (AVL's CDff) follows AVL's far-field model since the wash is evaluated at
# each strip's last control point with the trailing legs of its last horseshoe (AVL's TPFORC);
# it was 0.1-11 % low before.
NOT_YET_EQUAL = set()
D2R = math.pi / 180.0
# Files checked here: all the distribution's .avl files except those with BODY (bd, bd2, sub,
# supra; checked by check_avl_body.py, which has OptVL apply the bodies' velocity at the bound
# vortices as AVL 3.32 does; supraf, a body with no surface, which AVL cannot solve and dynstab
# refuses), NOALBE, CDCL (d81t, ttest, testcd; checked by check_avl_cdcl.py, whose control
# derivatives are AVL's central differences), and those with iYsym != 0 (ellip, ellip2,
# testdes), checked by check_avl_images.py.
FILES = [
    "allegro", "al", "asond", "b737", "d81", "h", "h6", "hershey",
    "longwing", "ow", "plane", "sample", "square", "supergee", "supra0", "test",
    "vanilla", "vanilla2", "wing",
]
TOL = 1e-5


def to_body(p):
    return [-float(p[0]), float(p[1]), -float(p[2])]


def control_signs(s, names, nvor, nstrip):
    """s(control) as described in the module docstring, from OptVL's lattice arrays."""
    dcon = s.get_avl_fort_arr("VRTX_R", "DCONTROL")
    vh = s.get_avl_fort_arr("VRTX_R", "VHINGE")
    rc = s.get_avl_fort_arr("VRTX_R", "RC")
    dxv = s.get_avl_fort_arr("VRTX_R", "DXV")
    wst = s.get_avl_fort_arr("STRP_R", "WSTRIP")
    ijf = s.get_avl_fort_arr("STRP_I", "IJFRST")
    nvs = s.get_avl_fort_arr("STRP_I", "NVSTRP")
    signs = {}
    for n, name in enumerate(names):
        low = name.lower()
        comp = {"elevator": 1, "aileron": 1, "rudder": 2}.get(low)
        if comp is None:
            signs[name] = 1.0
            continue
        acc, mag = 0.0, 0.0
        for j in range(nstrip):
            for i in range(int(ijf[j]) - 1, int(ijf[j]) - 1 + int(nvs[j])):
                d = float(dcon[n][i])
                if d == 0.0:
                    continue
                rot = to_body([x * d for x in vh[n][j]])
                side = 1.0 if float(rc[i][1]) >= 0.0 else -1.0
                c = rot[comp] * (side if low == "aileron" else 1.0)
                area = float(dxv[i]) * float(wst[j])
                acc += area * c
                mag += area * math.sqrt(sum(x * x for x in rot))
        # dynstab's rule: a control with no net trailing-edge-down (left) component, within
        # 1e-6 of its total rotation (e.g. vanilla2's full-span "aileron" with equal gains on
        # both sides), keeps the file's sign.
        signs[name] = -1.0 if acc < -1e-6 * mag else 1.0
    return signs


def solver(optvl, name, core=False, folder=DATA):
    """OptVL on the file `folder/name.avl`, CDp = 0, and AVL's vortex core off (default) or at
    AVL's defaults (core=True: VRCOREC = 0, VRCOREW = 2, avl.f)."""
    os.chdir(folder)  # AFILE names are relative to the .avl file
    s = optvl.OVLSolver(geo_file=f"{name}.avl")
    s.set_avl_fort_arr("CASE_R", "VRCOREC", 0.0)
    s.set_avl_fort_arr("CASE_R", "VRCOREW", 2.0 if core else 0.0)
    s.set_parameter("CD0", 0.0)
    return s


def signs_of(s):
    """The control signs of the loaded file (control_signs over its whole lattice)."""
    nstrip = int(s.get_avl_fort_arr("CASE_I", "NSTRIP"))
    nvor = int(s.get_avl_fort_arr("CASE_I", "NVOR"))
    return control_signs(s, s.get_control_names(), nvor, nstrip)


def write_reference(ref, out, sort_keys=False):
    """Writes a reference document atomically (a temporary file renamed over it)."""
    tmp = out.with_suffix(".tmp")
    tmp.write_text(json.dumps(ref, separators=(",", ":"), sort_keys=sort_keys))
    os.replace(tmp, out)
    print(f"wrote {out}")


def lattice(s):
    nvor = int(s.get_avl_fort_arr("CASE_I", "NVOR"))
    arrays = {k: s.get_avl_fort_arr("VRTX_R", k) for k in ["RV1", "RV2", "RV", "RC", "ENC"]}
    out = {k.lower(): [[round(v, 12) for v in to_body(a[i])] for i in range(nvor)] for k, a in arrays.items()}
    out["nvor"] = nvor
    return out


def strip_values(s):
    """AVL's strip loads of the solved case (see the module docstring), in AVL's strip order."""
    nstrip = int(s.get_avl_fort_arr("CASE_I", "NSTRIP"))
    cref = float(s.get_avl_fort_arr("CASE_R", "CREF"))
    ijf = s.get_avl_fort_arr("STRP_I", "IJFRST")
    rv1, rv2 = s.get_avl_fort_arr("VRTX_R", "RV1"), s.get_avl_fort_arr("VRTX_R", "RV2")
    a = {k: s.get_avl_fort_arr("STRP_R", k) for k in ["CNC", "CL_LSTRP", "CD_LSTRP", "CHORD", "WSTRIP"]}
    out = {k: [] for k in ["y", "z", "chord", "area", "cl", "cd", "cn", "c_cl_over_cref"]}
    for j in range(nstrip):
        i = int(ijf[j]) - 1
        mid = to_body([0.5 * (float(rv1[i][k]) + float(rv2[i][k])) for k in range(3)])
        c = float(a["CHORD"][j])
        out["y"].append(mid[1])
        out["z"].append(mid[2])
        out["chord"].append(c)
        out["area"].append(c * float(a["WSTRIP"][j]))
        out["cl"].append(float(a["CL_LSTRP"][j]))
        out["cd"].append(float(a["CD_LSTRP"][j]))
        out["cn"].append(float(a["CNC"][j]) / c)
        out["c_cl_over_cref"].append(float(a["CNC"][j]) / cref)
    return out


def avl_values(s, alpha, beta, signs):
    """name -> AVL value mapped to dynstab's conventions (as in check_avl_parity.pairs)."""
    s.set_variable("alpha", alpha)
    s.set_variable("beta", beta)
    s.execute_run()
    return outputs(s, signs)


def outputs(s, signs):
    """AVL's results of the solved case, mapped as avl_values describes."""
    t, st, ba, ctl = s.get_total_forces(), s.get_stab_derivs(), s.get_body_axis_derivs(), s.get_control_stab_derivs()
    out = {}
    for k in ["CL", "CY", "Cl", "Cm", "Cn"]:
        out[f"total {k}"] = float(t[k])
    out["total CDi"] = float(t["CDff"])
    for c, ca in COEFS.items():
        for v in VARS:
            a = float(st[f"d{ca}/d{AVL_VAR[v]}"])
            if (c, v) == ("Cl", "alpha"):
                a -= float(t["Cn'"])
            elif (c, v) == ("Cn", "alpha"):
                a += float(t["Cl'"])
            out[f"stab {c}_{v}"] = a
    for c in ["CY", "Cl", "Cn"]:
        for v in ["p", "r"]:
            out[f"body {c}_{v}"] = float(ba[f"d{c}/d{v}"])
    for name in s.get_control_names():
        k = signs[name] / D2R
        for c, ca in COEFS.items():
            out[f"stab {c}_{dyn_key(name)}"] = k * float(ctl[f"d{ca}/d{name}"])
    out["np x_np"] = -float(st["neutral point"])
    return out


def record():
    optvl = import_optvl()
    ref = {
        "source": "OptVL 2.5.0 (AVL 3.4x), vortex core off, CDp = 0; see tools/crosscheck/check_avl_distribution.py",
        "conditions_deg": CONDITIONS,
        "files": {},
    }
    for name in FILES:
        ref["files"][name] = record_file(optvl, name)
    write_reference(ref, OUT)


def record_file(optvl, name, core=False, folder=DATA):
    """One file's reference entry: AVL's lattice, and its values and strip loads at each of
    CONDITIONS."""
    s = solver(optvl, name, core, folder)
    lat = lattice(s)
    signs = signs_of(s)
    cases, strips = [], []
    for a, b in CONDITIONS:
        cases.append(avl_values(s, a, b, signs))
        strips.append(strip_values(s))
    print(f"{name}: {lat['nvor']} vortices, controls {signs}")
    del s
    return {"lattice": lat, "cases": cases, "strips": strips, "signs": signs}


def dyn_strips(path):
    """dynstab's --loading CSV as columns (the strip-load keys of strip_values)."""
    rows = [l.split(",") for l in pathlib.Path(path).read_text().splitlines() if l and not l.startswith("#")]
    head = rows[0]
    cols = {k: [float(r[head.index(k)]) for r in rows[1:]] for k in head if k != "surface"}
    return {k: cols[k] for k in ["y", "z", "chord", "area", "cl", "cd", "cn", "c_cl_over_cref"]}


def strip_differences(avl, dyn):
    """key -> worst difference of dynstab's strip loads from AVL's: loads (cl, cd, cn and
    c_cl_over_cref) relative to the largest |AVL c_cl_over_cref| and |cl| of the case, geometry
    (y, z, chord, area) to the largest |y|, |z| (the span) and the largest chord and area."""
    if len(dyn["y"]) != len(avl["y"]):
        return {"strip count": float("inf")}
    big = lambda *ks: max(max(abs(v) for v in avl[k]) for k in ks)
    scale = {"y": big("y", "z"), "z": big("y", "z"), "chord": big("chord"), "area": big("area"),
             "c_cl_over_cref": big("c_cl_over_cref"), "cl": big("cl"), "cd": big("cl"), "cn": big("cl")}
    return {k: max(abs(a - d) for a, d in zip(avl[k], dyn[k])) / max(scale[k], 1e-12) for k in scale}


def doc_values(d):
    """dynstab's `derivatives --json` document as reference keys (totals, stability- and
    body-axis derivatives, neutral point) plus its vortex count."""
    out = {f"total {k}": v for k, v in d["totals"].items()}
    out.update({f"stab {k}": v for k, v in d["stability_axes"].items()})
    out.update({f"body {k}": v for k, v in d["body_axes"].items()})
    out["np x_np"] = d["neutral_point_x"]
    out["vortices"] = d["vortices"]
    return out


def dyn_values(binary, name, alpha, beta, extra=(), folder=DATA):
    """dynstab on `folder/name.avl` at (alpha, beta) deg: doc_values and its strip loads."""
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        loading = os.path.join(tmp, "loading.csv")
        d = json.loads(
            subprocess.check_output(
                [binary, "derivatives", str(folder / f"{name}.avl"), "--alpha", str(alpha), "--beta", str(beta),
                 # AVL runs with its core off unless `extra` asks for the core: say so explicitly,
                 # since an .avl file's default kernel is AVL's core (issue 22, item 21).
                 "--json", "--loading", loading, *(extra or ("--vortex-core", "off"))]
            )
        )
        strips = dyn_strips(loading)
    out = doc_values(d)
    out["strips"] = strips
    return out


class Tally:
    """Failures, the worst relative difference, and the owed (printed, not asserted) values."""

    def __init__(self):
        self.failures, self.worst, self.owed = [], 0.0, {}

    def compare(self, avl, dyn, label, verbose):
        """Every AVL value against dynstab's, relative to the larger of |AVL| and 1e-3 of its
        family's scale (per family, the largest |AVL value| of that family here, floor 1e-2)."""
        scale = {}
        for k, a in avl.items():
            if k == "strips":
                continue
            fam = k.split()[0]
            scale[fam] = max(scale.get(fam, 1e-2), abs(a))
        for k, a in avl.items():
            if k == "strips":
                for sk, rel in strip_differences(a, dyn["strips"]).items():
                    self.worst = max(self.worst, rel)
                    if verbose:
                        print(f"  {label:24s} strips {sk:15s} rel {rel:.1e}")
                    if rel > TOL:
                        self.failures.append(f"{label}: strips {sk}: worst difference {rel:.2e} of its scale")
                continue
            d = dyn.get(k)
            if k in NOT_YET_EQUAL and d is not None:
                self.owed[k] = max(self.owed.get(k, 0.0), abs(d - a) / max(abs(a), 1e-12))
                continue
            if d is None:
                self.failures.append(f"{label}: {k} missing from dynstab's output")
                continue
            rel = abs(d - a) / max(abs(a), 1e-3 * scale[k.split()[0]])
            self.worst = max(self.worst, rel)
            if verbose:
                print(f"  {label:24s} {k:22s} dynstab {d: .8e} AVL {a: .8e} rel {rel:.1e}")
            if rel > TOL:
                self.failures.append(f"{label}: {k}: dynstab {d:.9g} vs AVL {a:.9g} (rel {rel:.2e})")

    def report(self, what):
        """Prints the summary; 1 on any failure, else 0."""
        print(f"{what}: worst relative difference {self.worst:.2e} (tolerance {TOL})")
        for k, rel in self.owed.items():
            print(f"  not yet equal to AVL (owed, not asserted): {k}: worst relative difference {rel:.2e}")
        if self.failures:
            print("DISAGREEMENT:")
            for f in self.failures:
                print("  " + f)
            return 1
        return 0


def compare(binary, verbose, core=False):
    what = "AVL's default vortex core" if core else "vortex core off"
    files = {name: DATA for name in FILES}
    return compare_files(binary, verbose, files, f"AVL distribution examples ({len(FILES)} files, unchanged, {what})", core)


def compare_files(binary, verbose, files, what, core=False):
    """Live: every file of `files` (name -> folder) at CONDITIONS, AVL's values and strip loads
    against the binary's; prints the summary, 1 on any disagreement."""
    optvl = import_optvl()
    tally = Tally()
    extra = ("--vortex-core", "avl") if core else ()
    for name, folder in files.items():
        s = solver(optvl, name, core, folder)
        nvor = int(s.get_avl_fort_arr("CASE_I", "NVOR"))
        signs = signs_of(s)
        for alpha, beta in CONDITIONS:
            avl = avl_values(s, alpha, beta, signs)
            avl["strips"] = strip_values(s)
            dyn = dyn_values(binary, name, alpha, beta, extra, folder)
            if dyn["vortices"] != nvor:
                tally.failures.append(f"{name}: vortex count dynstab {dyn['vortices']} vs AVL {nvor}")
            tally.compare(avl, dyn, f"{name} a={alpha:g} b={beta:g}", verbose)
        del s
    return tally.report(f"{what} at {CONDITIONS} deg")


def main(doc, record, compare):
    """The command line of the AVL checks: `--record` writes the reference JSON with OptVL;
    `PATH_TO_DYNSTAB [--verbose]` compares the binary with AVL live."""
    if "--record" in sys.argv:
        record()
        return 0
    if len(sys.argv) < 2:
        print(doc)
        return 2
    return compare(os.path.abspath(sys.argv[1]), "--verbose" in sys.argv)


if __name__ == "__main__":
    sys.exit(main(__doc__, record, compare))
