#!/usr/bin/env python3
"""Slender bodies (AVL's BODY): dynstab against AVL (OptVL, `pip install optvl`).

Usage:
  check_avl_body.py PATH_TO_DYNSTAB [--verbose]   live comparison, exit 1 on disagreement
  check_avl_body.py --record                       (re)write the reference JSON

Files (crates/dynstab/tests/data/avl, ORIGIN.md): AVL's distribution examples with a BODY,
unchanged (bd, bd2, sub, supra), and body_alone.avl, written for this check (bd.avl's fuselage
pod alone, beside a far, unloaded NOALBE surface: AVL, like dynstab, needs at least one vortex;
the distribution's own supraf.avl, supra's fuselage alone, has none, and AVL's LU fails on it
as dynstab refuses it), and body_wall.avl, body_free.avl (written for this check: the pod and a
wing beside image planes, iYsym = 1 with a ground plane iZsym = 1, and a free surface iZsym =
-1). Each at (alpha, beta) = (2, 0) and (5, 4) deg, and the run cases RUNS (bd.run, bd2.run,
supra.run case 1, AVL's own, trimmed: alpha -> CL = 0.7 and the controls -> Cl, Cm, Cn = 0;
sub_trim.run written for the check). Compared: totals including CDi (AVL's CDff), every
stability- and body-axis derivative, control derivatives, the neutral point, the span loading
(AVL's strip forces, check_avl_distribution.strip_values), the solved state of the run cases; tolerance 1e-5 relative (Tally of check_avl_distribution.py).
AVL runs as in check_avl_distribution.py: vortex core off, CD0 = 0; the source/doublet core
SRCORE stays at AVL's default 1.0 (dynstab's too).

Two things differ between OptVL 2.5.0 and AVL 3.32 (Drela & Youngren's distribution), and this
script makes OptVL compute as AVL 3.32 does, which is what dynstab follows:

1. The bodies' velocity at the bound vortices. AVL 3.32 adds it to the local velocity of the
   Kutta-Joukowski forces (aero.f SFFORC: VEFF = VINF + VROT + WV, WV including WVSRD). OptVL
   has a switch for it (LNFLD_WV, off by default: forces without the body's velocity), and with
   the switch on, its SETUP passes NVOR instead of NVMAX as the leading dimension of WVSRD_U to
   VSRD, so only the x-freestream column of that array is where VELSUM reads it (the others read
   as zero). The script therefore has AVL's own VSRD evaluate the bodies' velocity at the force
   points RV with the correct stride: it puts RV into the control-point array RC, runs once
   (SETUP fills WCSRD_U at those points; the lattice solution of that run is discarded),
   restores RC, writes the velocities into WVSRD_U (which SETUP does not recompute while LVEL
   stays true: checked after every run), forces the influence matrix to be rebuilt and turns
   LNFLD_WV on.
2. AVL's reported dCL/dalpha (and so its neutral point) omits the turning of the lift axis for
   the body force (BDFORC adds nothing to CLTOT_A): it differs from the derivative of AVL's own
   CL by AVL's body drag CDBDY (7e-6 on bd.avl). Those two entries are taken here from central
   differences of AVL's totals (h = 1e-3 deg; check_avl_run.alpha_by_differences), as the
   run-case check does for its rolling cases; dynstab's CL_alpha is that derivative.

--record writes crates/dynstab/tests/data/avl/optvl_body_reference.json (per file: every body
node in dynstab body axes and its radius, the vortex count, the two cases; and the run case),
asserted by crates/dynstab/tests/it/vlm_avl_body.rs.
"""
import sys

import numpy as np

import check_avl_run as run
from check_avl_distribution import (
    DATA, Tally, dyn_values, main, outputs, signs_of, solver, strip_values, to_body, write_reference,
)
from check_avl_parity import import_optvl

OUT = DATA / "optvl_body_reference.json"
FILES = ["body_alone", "bd", "bd2", "sub", "supra", "body_wall", "body_free"]
CONDITIONS = [(2.0, 0.0), (5.0, 4.0)]
# AVL's own run files of the BODY examples (bd.run, bd2.run, supra.run: case 1 of each, trimmed
# in lift, roll, pitch and yaw) and one written for the check (sub_trim.run).
RUNS = [("bd", "bd.run", 1), ("bd2", "bd2.run", 1), ("supra", "supra.run", 1), ("sub", "sub_trim.run", 1)]


def body_solver(optvl, name, parameters=None):
    """check_avl_distribution's solver with the bodies' velocity at the bound vortices as AVL
    3.32 applies it (module docstring, item 1). A run case's `parameters` (Mach, CG) are set
    first: the rotation columns of that velocity are about the moment reference, so they must
    be evaluated about the case's CG."""
    s = solver(optvl, name)
    for key, param in run.PARAMETERS.items():
        if parameters and key in parameters:
            s.set_parameter(param, parameters[key])
    g = s.get_avl_fort_arr
    n = int(g("CASE_I", "NVOR"))
    rc = np.array(g("VRTX_R", "RC"))
    at_rv = rc.copy()
    at_rv[:n] = np.array(g("VRTX_R", "RV"))[:n]
    s.set_avl_fort_arr("VRTX_R", "RC", at_rv)
    s.execute_run()
    w = np.array(g("VRTX_R", "WCSRD_U"))
    s.set_avl_fort_arr("VRTX_R", "RC", rc)
    wv = np.array(g("VRTX_R", "WVSRD_U"))
    wv[:, :n, :] = w[:, :n, :]
    s.set_avl_fort_arr("VRTX_R", "WVSRD_U", wv)
    s.set_avl_fort_arr("CASE_L", "LAIC", False)
    s.set_avl_fort_arr("CASE_L", "LNFLD_WV", True)
    s.body_wv = wv[:, :n, :].copy()
    return s


def checked(s):
    """Refuses a run after which AVL recomputed WVSRD_U (the stride fix would be lost)."""
    n = s.body_wv.shape[1]
    now = np.array(s.get_avl_fort_arr("VRTX_R", "WVSRD_U"))[:, :n, :]
    if np.abs(now - s.body_wv).max() > 0.0:
        raise SystemExit("OptVL recomputed WVSRD_U: the body-velocity fix was lost")


def nodes(s):
    """Every body node (dynstab body axes) and radius, body by body."""
    g = s.get_avl_fort_arr
    nb = int(g("CASE_I", "NBODY"))
    first, count = g("BODY_I", "LFRST"), g("BODY_I", "NL")
    rl, radl = g("VRTX_R", "RL"), g("VRTX_R", "RADL")
    out = []
    for b in range(nb):
        idx = range(int(first[b]) - 1, int(first[b]) - 1 + int(count[b]))
        out.append({"nodes": [to_body(rl[i]) for i in idx], "radii": [float(radl[i]) for i in idx]})
    return out


def case_values(s, alpha, beta, signs):
    """AVL's values at (alpha, beta), mapped as check_avl_distribution maps them, with
    CL_alpha and the neutral point from central differences (module docstring, item 2)."""
    s.set_constraint("alpha", None, alpha)
    s.set_constraint("beta", None, beta)
    s.execute_run(tol=1e-12)
    checked(s)
    out = outputs(s, signs)
    out["strips"] = strip_values(s)
    out["solve alpha_deg"], out["solve beta_deg"] = alpha, beta
    run.alpha_by_differences(s, out, [], {})
    checked(s)
    del out["solve alpha_deg"], out["solve beta_deg"]
    return out


def run_case(optvl, name, runfile, number):
    """check_avl_run.avl_case on the body solver, with CL_alpha and the neutral point by
    central differences at the solved state."""
    constraints, parameters = run.read_case(DATA / runfile, number)
    s = body_solver(optvl, name, parameters)
    for var, target, value in constraints:
        s.set_constraint(run.VARIABLES.get(var, var), run.TARGETS[target] if target else None, value)
    s.execute_run(tol=1e-10)
    checked(s)
    out = outputs(s, signs_of(s))
    out["strips"] = strip_values(s)
    out["solve alpha_deg"] = float(s.get_variable("alpha"))
    out["solve beta_deg"] = float(s.get_variable("beta"))
    for c, d in s.get_control_deflections().items():
        out[f"solve d_{c}"] = float(d)
    t = s.get_total_forces()
    for var, target, value in constraints:
        if target:
            got = {"CL": t["CL"], "CY": t["CY"], "Cl": t["Cl'"], "Cm": t["Cm"], "Cn": t["Cn'"]}[run.TARGETS[target]]
            if abs(got - value) > 1e-8:
                raise SystemExit(f"{runfile} case {number}: AVL did not meet {var} -> {target} = {value} (got {got})")
    run.alpha_by_differences(s, out, constraints, parameters)
    checked(s)
    del s
    return out


def record():
    optvl = import_optvl()
    ref = {
        "source": "OptVL 2.5.0 (AVL 3.4x) with AVL 3.32's body velocities at the bound vortices, vortex core off, "
        "CD0 = 0, SRCORE = 1; see tools/crosscheck/check_avl_body.py",
        "conditions_deg": CONDITIONS,
        "files": {},
        "runs": [],
    }
    for name in FILES:
        s = body_solver(optvl, name)
        signs = signs_of(s)
        entry = {
            "bodies": nodes(s),
            "nvor": int(s.get_avl_fort_arr("CASE_I", "NVOR")),
            "signs": signs,
            "cases": [case_values(s, a, b, signs) for a, b in CONDITIONS],
        }
        entry["strips"] = [c.pop("strips") for c in entry["cases"]]
        ref["files"][name] = entry
        print(f"{name}: {entry['nvor']} vortices, {len(entry['bodies'])} bodies")
        del s
    for name, runfile, number in RUNS:
        values = run_case(optvl, name, runfile, number)
        strips = values.pop("strips")
        ref["runs"].append({"avl": name, "run": runfile, "case": number, "values": values, "strips": strips})
        print(f"{name} {runfile} case {number}: " + str({k: round(v, 5) for k, v in values.items() if k.startswith("solve")}))
    write_reference(ref, OUT)


def compare(binary, verbose):
    optvl = import_optvl()
    tally = Tally()
    for name in FILES:
        s = body_solver(optvl, name)
        signs = signs_of(s)
        nvor = int(s.get_avl_fort_arr("CASE_I", "NVOR"))
        for alpha, beta in CONDITIONS:
            avl = case_values(s, alpha, beta, signs)
            dyn = dyn_values(binary, name, alpha, beta)
            if dyn["vortices"] != nvor:
                tally.failures.append(f"{name}: vortex count dynstab {dyn['vortices']} vs AVL {nvor}")
            tally.compare(avl, dyn, f"{name} a={alpha:g} b={beta:g}", verbose)
        del s
    for name, runfile, number in RUNS:
        avl = run_case(optvl, name, runfile, number)
        dyn = run.dyn_case(binary, name, runfile, number)
        tally.compare(avl, dyn, f"{name} {runfile} case {number}", verbose)
    return tally.report(f"AVL BODY files ({len(FILES)}) at {CONDITIONS} deg and {len(RUNS)} run cases")


if __name__ == "__main__":
    sys.exit(main(__doc__, record, compare))
