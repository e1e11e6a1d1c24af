#!/usr/bin/env python3
"""Profile-drag polars (CDCL) and NOALBE surfaces: dynstab against AVL (OptVL, `pip install optvl`).

Usage:
  check_avl_cdcl.py PATH_TO_DYNSTAB [--verbose]   live comparison, exit 1 on disagreement
  check_avl_cdcl.py --record                       (re)write the reference JSON

Files (crates/dynstab/tests/data/avl): AVL 3.32's own testcd.avl (iYsym = 1, section polars),
d81t.avl and ttest.avl (NOALBE / CDCL surfaces), unchanged; testcd_ydup.avl (runs/testcd.avl, its
section polars, with iYsym = 1 written as YDUPLICATE), cdcl_wing.avl (surface- and
section-level polars, a section without one, controls, a fin) and noalbe.avl (a NOALBE surface
with a polar and a control under a wing). AVL runs as in check_avl_distribution.py: vortex core
off, header CDp = 0.

Compared, at (alpha, beta) = (2, 0) and (5, 4) deg: everything check_avl_distribution.py compares
(totals CL, CY, Cl, Cm, Cn and the Trefftz CDi, stability- and body-axis derivatives, control
derivatives, neutral point) -- the profile forces enter all of them -- plus

  * "total CDv": AVL's CDvis (CDVTOT), the strips' profile drag along the free stream;
  * the span loading (check_avl_distribution.py's strip_values): AVL's strip cl and cd include
    the profile force, its normal force and c*cn/cref do not (SFFORC);
  * "profile stab CD_x": the profile drag's share of AVL's CD derivatives, AVL's dCD/dx with the
    polars on minus the same with them off (LVISC = F). AVL's CD derivatives are near-field
    ones, dynstab's the Trefftz plane's; the circulation does not depend on the polars, so this
    difference isolates the profile part, which dynstab's CD derivatives must contain exactly.
    (dynstab's side is the same difference: the analysis with the polars minus without.)

Control derivatives are AVL's central differences of its own totals (deflections of +-0.001 deg: a strip whose lift coefficient lies near a corner of its polar makes wider steps straddle it),
not the derivatives AVL reports: with polars AVL's reported control derivatives are off
(e.g. cdcl_wing at 5, 4 deg: AVL reports dCm/daileron = -2.47e-4 /deg, its own totals change by
-9.70e-5 /deg). Its SFFORC adds ULIFT_D * CF to the strip lift's control sensitivity CLV_D, an
array it never sets (the lift direction does not depend on a deflection: the term is zero).
Without polars the two agree to rounding.

Also recorded: cdcl_wing.run (alpha -> CL = 0.5, beta 2 deg, pb/2V = 0.01, aileron / elevator /
rudder trimming Cl, Cm, Cn), and testcd_trim.run, d81t_trim.run, ttest_trim.run (written for the
check: alpha -> CL = 0.5 and, where the file has them, aileron / elevator / rudder trimming Cl,
Cm, Cn at beta 3 deg) solved by AVL's OPER as check_avl_run.py solves run cases (its
alpha-derivatives by AVL's differences at fixed stability-axis rates), with the control
derivatives again AVL's central differences at the solved state.
"""
import sys

from check_avl_distribution import (  # noqa: E402  (same folder)
    CONDITIONS, D2R, DATA, VARS, AVL_VAR, Tally, control_signs, dyn_key, dyn_values, import_optvl,
    main, outputs, signs_of, solver, strip_values, write_reference,
)

OUT = DATA / "optvl_cdcl_reference.json"
RUNS = [
    ("cdcl_wing", "cdcl_wing.run", 1),
    ("testcd", "testcd_trim.run", 1),
    ("d81t", "d81t_trim.run", 1),
    ("ttest", "ttest_trim.run", 1),
]
# AVL's own CDCL / NOALBE files (testcd, d81t, ttest, unchanged) and three written for the check.
FILES = ["testcd", "d81t", "ttest", "testcd_ydup", "cdcl_wing", "noalbe"]
STEP_DEG = 0.001
# get_total_forces() names of the compared coefficients (stability-axis moments).
TOTAL = {"CL": "CL", "CY": "CY", "Cl": "Cl'", "Cm": "Cm", "Cn": "Cn'", "CD": "CD"}


def control_differences(s, signs):
    """Central differences of AVL's totals by each control, per radian, in dynstab's signs."""
    out = {}
    for name in s.get_control_names():
        vals = []
        for d in (STEP_DEG, -STEP_DEG):
            s.set_constraint(name, name, d)
            s.execute_run()
            t = s.get_total_forces()
            vals.append({c: float(t[a]) for c, a in TOTAL.items()})
        s.set_constraint(name, name, 0.0)
        for c in TOTAL:
            out[f"stab {c}_{dyn_key(name)}"] = signs[name] / D2R * (vals[0][c] - vals[1][c]) / (2 * STEP_DEG)
    s.execute_run()
    return out


def cd_derivatives(s, signs):
    """AVL's stability-axis CD derivatives of the solved case (controls by central differences)."""
    st = s.get_stab_derivs()
    out = {f"stab CD_{v}": float(st[f"dCD/d{AVL_VAR[v]}"]) for v in VARS}
    diffs = control_differences(s, signs)
    out.update({k: v for k, v in diffs.items() if k.startswith("stab CD_")})
    return out


def avl_case(s, alpha, beta, signs):
    """AVL's values (polars on) and the profile part of its CD derivatives."""
    s.set_variable("alpha", alpha)
    s.set_variable("beta", beta)
    s.set_avl_fort_arr("CASE_L", "LVISC", True)
    s.execute_run()
    out = outputs(s, signs)
    out["strips"] = strip_values(s)
    out["total CDv"] = float(s.get_total_forces()["CDv"])
    diffs = control_differences(s, signs)
    out.update({k: v for k, v in diffs.items() if not k.startswith("stab CD_")})
    with_polar = cd_derivatives(s, signs)
    s.set_avl_fort_arr("CASE_L", "LVISC", False)
    s.execute_run()
    without = cd_derivatives(s, signs)
    s.set_avl_fort_arr("CASE_L", "LVISC", True)
    for k, v in with_polar.items():
        out[f"profile {k}"] = v - without[k]
    return out


def run_case(optvl, name, run, number):
    """check_avl_run.py's AVL solution of the run case, control derivatives replaced by AVL's
    central differences at the solved state (every other variable held)."""
    from check_avl_run import VARIABLES, avl_case as solve_run, read_case

    out = solve_run(optvl, name, run, number)
    constraints, parameters = read_case(DATA / run, number)
    s = solver(optvl, name)
    for key, param in {"Mach": "Mach", "X_cg": "X cg", "Y_cg": "Y cg", "Z_cg": "Z cg"}.items():
        if key in parameters:
            s.set_parameter(param, parameters[key])
    controls = s.get_control_names()
    nstrip = int(s.get_avl_fort_arr("CASE_I", "NSTRIP"))
    nvor = int(s.get_avl_fort_arr("CASE_I", "NVOR"))
    signs = control_signs(s, controls, nvor, nstrip)
    held = {"alpha": out["solve alpha_deg"], "beta": out["solve beta_deg"]}
    held.update({VARIABLES[v]: val for v, t, val in constraints if VARIABLES.get(v, "").endswith("rate")})
    solved = {c: out[f"solve d_{c}"] for c in controls}
    for name_c in controls:
        vals = []
        for d in (STEP_DEG, -STEP_DEG):
            for v, val in held.items():
                s.set_constraint(v, None, val)
            for c, val in solved.items():
                s.set_constraint(c, None, val + (d if c == name_c else 0.0))
            s.execute_run(tol=1e-12)
            t = s.get_total_forces()
            vals.append({c: float(t[a]) for c, a in TOTAL.items() if c != "CD"})
        for c in vals[0]:
            out[f"stab {c}_{dyn_key(name_c)}"] = signs[name_c] / D2R * (vals[0][c] - vals[1][c]) / (2 * STEP_DEG)
    del s
    return out


def record():
    optvl = import_optvl()
    ref = {
        "source": "OptVL 2.5.0 (AVL 3.4x), vortex core off, CDp = 0; see tools/crosscheck/check_avl_cdcl.py",
        "conditions_deg": CONDITIONS,
        "files": {},
    }
    for name in FILES:
        s = solver(optvl, name)
        nvor = int(s.get_avl_fort_arr("CASE_I", "NVOR"))
        signs = signs_of(s)
        cases = [avl_case(s, a, b, signs) for a, b in CONDITIONS]
        strips = [c.pop("strips") for c in cases]
        ref["files"][name] = {"nvor": nvor, "cases": cases, "strips": strips, "signs": signs}
        print(f"{name}: {nvor} vortices, CDv {[round(c['total CDv'], 6) for c in cases]}")
        del s
    ref["runs"] = []
    for name, run, number in RUNS:
        values = run_case(optvl, name, run, number)
        strips = values.pop("strips")
        ref["runs"].append({"avl": name, "run": run, "case": number, "values": values, "strips": strips})
        print(f"{run} case {number}: {({k: round(v, 5) for k, v in values.items() if k.startswith('solve')})}")
    write_reference(ref, OUT, sort_keys=True)


def compare(binary, verbose):
    """Live: every recorded quantity but the profile CD-derivative shares (which need two
    dynstab runs; the Rust test checks those) against the binary's JSON."""
    optvl = import_optvl()
    tally = Tally()
    for name in FILES:
        s = solver(optvl, name)
        nvor = int(s.get_avl_fort_arr("CASE_I", "NVOR"))
        signs = signs_of(s)
        for alpha, beta in CONDITIONS:
            avl = {k: v for k, v in avl_case(s, alpha, beta, signs).items() if not k.startswith("profile ")}
            dyn = dyn_values(binary, name, alpha, beta)
            # dynstab reports CDv only when a polar exists (d81t, ttest have none: AVL's is 0).
            dyn.setdefault("total CDv", 0.0)
            if dyn["vortices"] != nvor:
                tally.failures.append(f"{name}: vortex count dynstab {dyn['vortices']} vs AVL {nvor}")
            tally.compare(avl, dyn, f"{name} a={alpha:g} b={beta:g}", verbose)
        del s
    from check_avl_run import dyn_case

    for name, run, number in RUNS:
        tally.compare(run_case(optvl, name, run, number), dyn_case(binary, name, run, number), f"{run} case {number}", verbose)
    return tally.report(f"CDCL / NOALBE files ({len(FILES)}) at {CONDITIONS} deg and run cases {RUNS}")


if __name__ == "__main__":
    sys.exit(main(__doc__, record, compare))
