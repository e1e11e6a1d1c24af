#!/usr/bin/env python3
"""AVL run cases (.run): `dynstab derivatives FILE.avl --run FILE.run --case N` against AVL's
OPER solving the same case (OptVL, `pip install optvl`).

Usage:
  check_avl_run.py PATH_TO_DYNSTAB [--verbose]   live comparison, exit 1 on disagreement
  check_avl_run.py --record                       (re)write the reference JSON

The cases (RUNS below) are the run files of AVL's distribution (tests/data/avl/ORIGIN.md) for
the geometries dynstab reads, unchanged — all trimmed: alpha -> CL, aileron -> Cl roll mom,
elevator -> Cm pitchmom, rudder -> Cn yaw mom = 0, several with a CG away from the file's
reference point — and two written for this check (b737_sideslip.run: sideslip, roll rate, Mach
override, four trim constraints; allegro_given.run: given alpha and rates, beta -> CY = 0), and
one trimmed case, NAME_trim.run, for every other distribution example dynstab reads (alpha -> CL
and each elevator, aileron, rudder driven to zero pitch, roll, yaw moment where the file has
one, at beta 3 deg; with iYsym = 1 symmetric flight only).

This script reads each run file with its own small parser (independently of dynstab's reader)
and sets OptVL up as AVL's OPER would after fetching the case: each constraint through
`set_constraint` (AVL's CONSET), the case's Mach and CG (X_cg, Y_cg, Z_cg become XYZREF, as
OPER uses them), then `execute_run` with a Newton tolerance of 1e-10. As in
check_avl_distribution.py the vortex core is off and CD0 (the case's CDo) is 0 in AVL: dynstab
reports the profile drag separately, and AVL adds it along the free stream. The results are
mapped onto dynstab's names and signs exactly as check_avl_distribution.py maps them; the solved
alpha, beta (degrees) and control deflections (degrees, the file's sign, as both programs report
them) are added as "solve alpha_deg", "solve beta_deg", "solve d_NAME", and the span loading of
the solved case (AVL's strip forces, check_avl_distribution.py's strip_values) as "strips".

--record writes crates/dynstab/tests/data/avl/optvl_run_reference.json, asserted by
crates/dynstab/tests/it/vlm_avl_run.rs.
"""
import json
import pathlib
import subprocess
import sys

from check_avl_distribution import (
    D2R, DATA, Tally, control_signs, doc_values, dyn_strips, main, outputs, solver, strip_values, write_reference,
)
from check_avl_parity import import_optvl

OUT = DATA / "optvl_run_reference.json"
RUNS = [
    ("plane", "plane.run", 1),
    ("supra0", "supra0.run", 1),
    ("supra0", "supra0.run", 4),
    ("vanilla", "vanilla.run", 1),
    ("supergee", "supergee.run", 1),
    ("test", "test.run", 1),
    ("b737", "b737_sideslip.run", 1),
    ("allegro", "allegro_given.run", 1),
    # One trimmed case for every other distribution example dynstab reads (NAME_trim.run,
    # written for this check; their first lines say what they trim).
    ("al", "al_trim.run", 1),
    ("asond", "asond_trim.run", 1),
    ("d81", "d81_trim.run", 1),
    ("h", "h_trim.run", 1),
    ("h6", "h6_trim.run", 1),
    ("hershey", "hershey_trim.run", 1),
    ("longwing", "longwing_trim.run", 1),
    ("ow", "ow_trim.run", 1),
    ("sample", "sample_trim.run", 1),
    ("square", "square_trim.run", 1),
    ("vanilla2", "vanilla2_trim.run", 1),
    ("wing", "wing_trim.run", 1),
    ("ellip", "ellip_trim.run", 1),
    ("ellip2", "ellip2_trim.run", 1),
    ("testdes", "testdes_trim.run", 1),
]
VARIABLES = {"alpha": "alpha", "beta": "beta", "pb/2V": "roll rate", "qc/2V": "pitch rate", "rb/2V": "yaw rate"}
TARGETS = {"CL": "CL", "CY": "CY", "Cl roll mom": "Cl", "Cm pitchmom": "Cm", "Cn yaw mom": "Cn"}
PARAMETERS = {"Mach": "Mach", "X_cg": "X cg", "Y_cg": "Y cg", "Z_cg": "Z cg"}


def read_case(path, number):
    """(constraints [(variable, target or None, value)], parameters {name: value}) of a case."""
    cases, current = {}, None
    for raw in path.read_text(errors="replace").replace("\0", " ").splitlines():
        line = raw.split("!")[0].strip()
        if line.lower().startswith("run case"):
            current = int(line[8:].split(":")[0])
            cases[current] = ([], {})
        elif "->" in line and current is not None:
            var, rest = line.split("->")
            target, value = rest.split("=")
            var, target = var.strip(), " ".join(target.split())
            cases[current][0].append((var, None if target == var else target, float(value)))
        elif "=" in line and current is not None:
            name, rest = line.split("=")
            cases[current][1][" ".join(name.split())] = float(rest.split()[0])
    return cases[number]


def avl_case(optvl, name, run, number):
    constraints, parameters = read_case(DATA / run, number)
    s = solver(optvl, name)
    for key, param in PARAMETERS.items():
        if key in parameters:
            s.set_parameter(param, parameters[key])
    controls = s.get_control_names()
    for var, target, value in constraints:
        v = VARIABLES.get(var, var)
        if v not in VARIABLES.values() and v not in controls:
            raise SystemExit(f"{run}: unknown variable {var}")
        s.set_constraint(v, TARGETS[target] if target else None, value)
    s.execute_run(tol=1e-10)
    nstrip = int(s.get_avl_fort_arr("CASE_I", "NSTRIP"))
    nvor = int(s.get_avl_fort_arr("CASE_I", "NVOR"))
    signs = control_signs(s, controls, nvor, nstrip)
    out = outputs(s, signs)
    out["strips"] = strip_values(s)
    out["solve alpha_deg"] = float(s.get_variable("alpha"))
    out["solve beta_deg"] = float(s.get_variable("beta"))
    for c, d in s.get_control_deflections().items():
        out[f"solve d_{c}"] = float(d)
    if any(VARIABLES.get(v) in ("roll rate", "yaw rate") and t is None and val != 0.0 for v, t, val in constraints):
        alpha_by_differences(s, out, constraints, parameters)
    # The constraints AVL met (a check on the set-up: an unconverged AVL solve is refused).
    t = s.get_total_forces()
    for var, target, value in constraints:
        if target:
            got = {"CL": t["CL"], "CY": t["CY"], "Cl": t["Cl'"], "Cm": t["Cm"], "Cn": t["Cn'"]}[TARGETS[target]]
            if abs(got - value) > 1e-8:
                raise SystemExit(f"{run} case {number}: AVL did not meet {var} -> {target} = {value} (got {got})")
    del s
    return out


def alpha_by_differences(s, out, constraints, parameters):
    """With a roll or yaw rate, AVL's reported alpha-derivatives are not the derivatives at
    fixed stability-axis rates (on allegro_given.run AVL reports dCY/dalpha = 0.0021 where
    central differences of its own CY, stability-axis rates and deflections held, give 0.0130;
    dynstab's 0.0130 is that derivative): they are replaced here by central differences of
    AVL's totals (h = 1e-3 deg) at the solved beta and deflections, with the rates held, and
    the neutral point recomputed from them (AVL's definition x_np = x_ref + Cref Cm_a / CL_a,
    body x). Exact to O(h^2) ~ 1e-10 relative."""
    solved = {k: out[k] for k in out if k.startswith("solve")}
    deflections = s.get_control_deflections()
    rates = {VARIABLES[v]: val for v, t, val in constraints if VARIABLES.get(v, "").endswith("rate") and t is None}

    def totals(alpha):
        s.set_constraint("alpha", None, alpha)
        s.set_constraint("beta", None, solved["solve beta_deg"])
        for v, val in rates.items():
            s.set_constraint(v, None, val)
        for c, d in deflections.items():
            s.set_constraint(c, None, float(d))
        s.execute_run(tol=1e-12)
        return s.get_total_forces()

    a0 = solved["solve alpha_deg"]
    h = 1e-3
    tp, tm, t0 = totals(a0 + h), totals(a0 - h), totals(a0)
    d = {k: (tp[k] - tm[k]) / (2.0 * h * D2R) for k in ["CL", "CY", "Cl'", "Cm", "Cn'"]}
    out["stab CL_alpha"] = d["CL"]
    out["stab CY_alpha"] = d["CY"]
    out["stab Cl_alpha"] = d["Cl'"] - float(t0["Cn'"])
    out["stab Cm_alpha"] = d["Cm"]
    out["stab Cn_alpha"] = d["Cn'"] + float(t0["Cl'"])
    ref = s.get_reference_data()
    out["np x_np"] = -float(ref["XYZref"][0]) + float(ref["Cref"]) * d["Cm"] / d["CL"]


def record():
    optvl = import_optvl()
    ref = {
        "source": "OptVL 2.5.0 (AVL 3.4x) OPER on each run case, vortex core off, CD0 = 0; see tools/crosscheck/check_avl_run.py",
        "cases": [],
    }
    for name, run, number in RUNS:
        values = avl_case(optvl, name, run, number)
        strips = values.pop("strips")
        ref["cases"].append({"avl": name, "run": run, "case": number, "values": values, "strips": strips})
        solved = {k: round(v, 5) for k, v in values.items() if k.startswith("solve")}
        print(f"{name} {run} case {number}: {solved}")
    write_reference(ref, OUT)


def dyn_case(binary, name, run, number):
    """dynstab's solution of the case: doc_values, its strip loads and the solved state."""
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        loading = pathlib.Path(tmp) / "loading.csv"
        d = json.loads(
            subprocess.check_output(
                [binary, "derivatives", str(DATA / f"{name}.avl"), "--run", str(DATA / run), "--case", str(number),
                 "--json", "--loading", str(loading), "--vortex-core", "off"]
            )
        )
        strips = dyn_strips(loading)
    out = doc_values(d)
    del out["vortices"]
    out["strips"] = strips
    rc = d["run_case"]
    out["solve alpha_deg"] = rc["alpha_deg"]
    out["solve beta_deg"] = rc["beta_deg"]
    for c, v in rc["deflections_deg"].items():
        out[f"solve d_{c}"] = v
    return out


def compare(binary, verbose):
    optvl = import_optvl()
    tally = Tally()
    for name, run, number in RUNS:
        avl = avl_case(optvl, name, run, number)
        dyn = dyn_case(binary, name, run, number)
        tally.compare(avl, dyn, f"{name} {run} case {number}", verbose)
    return tally.report(f"AVL run cases ({len(RUNS)})")


if __name__ == "__main__":
    sys.exit(main(__doc__, record, compare))
