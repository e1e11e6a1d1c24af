#!/usr/bin/env python3
"""AVL parity: `dynstab derivatives` against AVL itself (OptVL, the AVL Fortran solver as a
Python extension, `pip install optvl`), on the same .avl files and the same lattice.

Usage: check_avl_parity.py PATH_TO_DYNSTAB [--verbose] [--as-is]. Exit status 1 on any
disagreement (--as-is: the files unchanged and AVL's default core, a report that never fails).

What is compared
----------------
For each example geometry (examples/uav.avl, uav-vtail35/47/55.avl, transport.avl) at two
conditions (alpha, beta) = (2°, 0°) and (5°, 4°), the file is first put in a *canonical* form
that both programs turn into the identical horseshoe lattice (written to a temporary folder):

  * chordwise and spanwise spacing parameters set to 0 (uniform). AVL's non-uniform laws place
    the vortex and control points differently from dynstab's (see docs/vlm.md, "AVL parity":
    e.g. AVL's cosine chordwise law puts vortex k and control point k at theta = (2k-1)pi/(2N+1)
    and 2k pi/(2N+1); dynstab at 1/4 and 3/4 of cosine-spaced panels), so only uniform spacing
    gives the same lattice today;
  * a surface-level Nspan replaced by per-section counts, allocated the way AVL allocates them
    for uniform spacing (each section break moves to the nearest of the N+1 uniform nodes of
    the whole surface's arc length in y-z, the nodes between breaks are re-spaced uniformly);
  * each surface's section incidences replaced by their mean (AVL interpolates incidence
    chord-weighted between sections, dynstab linearly; a constant incidence is the same in both).
    Camber (NACA) is the same on all sections of a surface in every example, so its
    interpolation cannot differ.

AVL is run with its vortex core switched off (VRCOREC = VRCOREW = 0; AVL's defaults, 0 and 2,
give every horseshoe a finite core scaled by the strip width, which changes Cm_alpha by 1 % on
the canonical uav and 8 % on the uav as written; dynstab uses the exact singular Biot-Savart
kernel) and with CDp = 0 (see the mapping). With that, the two programs solve the same discrete
problem and agree to 1e-8..1e-6 (the tolerance TOL below is per quantity, relative to that
quantity's largest |AVL value| over all cases).

Sign and axis mapping AVL (OptVL 2.x, AVL 3.4x) -> dynstab (each checked on these files):

  * alpha, beta: same definitions (beta > 0 = wind from the right; AVL's CY_beta < 0 like ours).
  * Rates: AVL's p', q', r' are the nondimensional stability-axis rates pb/2V, qc/2V, rb/2V,
    like dynstab's stability-axis p, q, r (OptVL flags LSA_RATES = LNASA_SA = True, asserted
    below: "NASA" stability axes X forward, Z down). No sign change.
  * Stability-axis moments: AVL's Cl', Cm, Cn' (NASA stability axes) = dynstab's stability-axis
    Cl, Cm, Cn. No sign change, except that AVL's alpha-derivatives of Cl', Cn' include the
    turning of the stability axes with alpha (+Cn', -Cl'), dynstab's are at fixed axes.
    CL, CY: same. (Classic AVL's *geometry-axis* listing, X aft, Z up, flips Cl, Cn, p, r; OptVL's body-axis outputs CXBAX...CNBAX, C*TOT_U_BA are already
    in standard body axes X forward, Y right, Z down: CZ = -CL at beta = 0, dCl/dp < 0.)
  * Body-axis rate derivatives: AVL's d()/dp, d()/dr (C*TOT_U_BA index 3, 5) are per unit
    pb/2V, rb/2V in body axes -> dynstab body_axes *_p, *_r directly.
  * Totals Cl, Cn: AVL CRBAX, CNBAX (body axes, standard signs) = dynstab totals Cl, Cn.
  * CDi: dynstab's Trefftz-plane CDi = AVL's CDff (AVL's CDi is its near-field value).
  * Neutral point: AVL XNP is in AVL geometry X (aft positive) -> dynstab x = -XNP.
  * Controls: AVL derivatives are per degree of its own deflection (right-handed about the
    hinge vector) -> x 180/pi, and x s where s = +1/-1 maps AVL's positive deflection onto
    dynstab's (elevator/aileron: trailing edge down = rotation about body +y; rudder: trailing
    edge left = rotation about body +z). s is computed here from the hinge axis in the file
    (AVL axes (X, Y, Z) -> body (-X, Y, -Z)), independently of dynstab's own rule; e.g. the
    uav's fin listed bottom to top with hinge (0,0,0) has its hinge along +Z (up) = body -z,
    so s = -1 for its rudder. A duplicated surface's image follows SgnDup in both programs.
  * AVL also adds CDp (file header) to CD, as a drag along the free stream, so in sideslip it
    adds -CDp sin(beta) to CY; dynstab reports CDp separately: CDp is set to 0 in AVL here.
    CD derivatives are not compared (AVL's come from its near-field drag, dynstab's from the
    Trefftz plane).
"""
import json
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import time

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent.parent
EXAMPLES = ["uav", "uav-vtail35", "uav-vtail47", "uav-vtail55", "transport"]
CONDITIONS = [(2.0, 0.0), (5.0, 4.0)]
D2R = math.pi / 180.0

# Tolerance: |dynstab - AVL| <= TOL * max(|AVL value| of that quantity over all cases, FLOOR).
# Lattice, kernel and force model are the same, so only arithmetic differs: the worst observed
# difference is 1.4e-6 (CY_alpha, CY_p on the transport), most are 1e-8..1e-7. 1e-5 leaves a 7x
# margin and is 100x below the smallest modelling difference met while making this check (a
# hinge or normal-vector detail, >= 1e-3).
TOL = {"total": 1e-5, "deriv": 1e-5, "control": 1e-5, "np": 1e-5}
FLOOR = {"total": 1e-3, "deriv": 1e-2, "control": 1e-2, "np": 1.0}

MACH_OVERRIDE = float(os.environ["PARITY_MACH"]) if "PARITY_MACH" in os.environ else None

VARS = ["alpha", "beta", "p", "q", "r"]
AVL_VAR = {"alpha": "alpha", "beta": "beta", "p": "p'", "q": "q'", "r": "r'"}
COEFS = {"CL": "CL", "CY": "CY", "Cl": "Cl'", "Cm": "Cm", "Cn": "Cn'"}


def import_optvl():
    """OptVL copies its extension into a fresh folder under tempfile.gettempdir() per solver
    instance and finds its gfortran libraries through $ORIGIN/../optvl.libs, a link it makes in
    /tmp: the temp folder must therefore be /tmp, /tmp must not be on sys.path (else the copy's
    name is "found" and refused), and a dangling /tmp/optvl.libs link left by a removed install
    must go (OptVL only creates the link when it does not exist)."""
    import importlib.util

    tempfile.tempdir = "/tmp"
    sys.path[:] = [p for p in sys.path if os.path.abspath(p or ".") != "/tmp"]
    spec = importlib.util.find_spec("optvl")
    if spec is None or not spec.submodule_search_locations:
        raise SystemExit("optvl is not installed: pip install -r tools/crosscheck/requirements.txt")
    libs = os.path.realpath(os.path.join(spec.submodule_search_locations[0], "..", "optvl.libs"))
    link = "/tmp/optvl.libs"
    # A link left by another (or a removed) OptVL install would load the wrong gfortran copy:
    # point it at this install's libraries (atomically, via a temporary link and rename).
    if os.path.islink(link) and os.path.realpath(link) != libs:
        tmp_link = f"{link}.{os.getpid()}"
        os.symlink(libs, tmp_link)
        os.replace(tmp_link, link)
    import optvl  # noqa: E402  (after the path fix above)

    return optvl


# ---------------------------------------------------------------------------------------------
# .avl reading (just enough for the canonical rewrite and the control signs)
# ---------------------------------------------------------------------------------------------


def is_data(line):
    s = line.strip()
    return bool(s) and s[0] not in "#!"


def parse(lines):
    """Surfaces with the line indices of their size line and section lines, section data and
    controls (name, xhinge, hinge vector) per section."""
    surfaces = []
    i = 0
    n = len(lines)

    def next_data(j):
        while j < n and not is_data(lines[j]):
            j += 1
        return j

    while i < n:
        key = lines[i].strip()[:4].upper() if is_data(lines[i]) else ""
        if key == "SURF":
            name_i = next_data(i + 1)
            size_i = next_data(name_i + 1)
            surfaces.append({"name": lines[name_i].strip(), "size": size_i, "sections": [], "ydup": False})
            i = size_i + 1
            continue
        if key == "YDUP":
            surfaces[-1]["ydup"] = True
        if key in ("SCAL", "TRAN"):
            j = next_data(i + 1)
            vals = [float(x) for x in lines[j].split()[:3]]
            if vals != ([1.0, 1.0, 1.0] if key == "SCAL" else [0.0, 0.0, 0.0]):
                raise SystemExit(f"canonical rewrite: {key} with non-trivial values not supported")
        if key == "SECT":
            j = next_data(i + 1)
            f = [float(x) for x in lines[j].split()[:5]]
            surfaces[-1]["sections"].append({"line": j, "le": f[:3], "chord": f[3], "ainc": f[4], "controls": []})
            i = j + 1
            continue
        if key == "CONT":
            j = next_data(i + 1)
            f = lines[j].split()
            surfaces[-1]["sections"][-1]["controls"].append(
                {"name": f[0], "xh": float(f[2]), "vec": [float(x) for x in f[3:6]]}
            )
            i = j + 1
            continue
        i += 1
    return surfaces


def canonical(text):
    """The canonical rewrite described in the module docstring."""
    lines = text.splitlines()
    for s in parse(lines):
        f = lines[s["size"]].split()
        nspan = int(f[2]) if len(f) >= 3 else None
        lines[s["size"]] = f"{f[0]} 0.0"
        secs = s["sections"]
        mean_inc = sum(x["ainc"] for x in secs) / len(secs)
        counts = [None] * len(secs)
        if nspan is not None:
            lengths = [
                math.hypot(b["le"][1] - a["le"][1], b["le"][2] - a["le"][2]) for a, b in zip(secs, secs[1:])
            ]
            total = sum(lengths)
            idx, cum = [0], 0.0
            for L in lengths[:-1]:
                cum += L
                idx.append(int(round(cum / total * nspan)))
            idx.append(nspan)
            counts = [b - a for a, b in zip(idx, idx[1:])] + [None]
            if any(c is not None and c < 1 for c in counts):
                raise SystemExit(f"canonical rewrite: surface {s['name']}: an interval gets no strip")
        for k, sec in enumerate(secs):
            g = lines[sec["line"]].split()
            old_n = int(g[5]) if len(g) >= 6 else None
            n_here = counts[k] if nspan is not None else old_n
            new = g[:4] + [repr(mean_inc)]
            if n_here is not None and k < len(secs) - 1:
                new += [str(n_here), "0.0"]
            lines[sec["line"]] = " ".join(new)
    return "\n".join(lines) + "\n"


def control_signs(text):
    """s(control) = +1/-1 mapping AVL's positive deflection to dynstab's sign (see docstring);
    decided on the first surface segment that carries the control, in body axes."""
    signs = {}
    for s in parse(text.splitlines()):
        secs = s["sections"]
        for a, b in zip(secs, secs[1:]):
            for ca in a["controls"]:
                name = ca["name"]
                cb = next((c for c in b["controls"] if c["name"] == name), None)
                if cb is None or name in signs:
                    continue
                if any(ca["vec"]):
                    axis = ca["vec"]
                else:  # hinge line from this section's hinge point to the next one's (AVL X aft)
                    pa = [a["le"][0] + ca["xh"] * a["chord"], a["le"][1], a["le"][2]]
                    pb = [b["le"][0] + cb["xh"] * b["chord"], b["le"][1], b["le"][2]]
                    axis = [q - p for p, q in zip(pa, pb)]
                body = [-axis[0], axis[1], -axis[2]]
                low = name.lower()
                comp = {"elevator": 1, "aileron": 1, "rudder": 2}.get(low)
                if comp is None:
                    signs[name] = 1.0
                else:
                    signs[name] = 1.0 if body[comp] > 0 else -1.0
    return signs


def dyn_key(name):
    return {"elevator": "de", "aileron": "da", "rudder": "dr"}.get(name.lower(), "d" + name)


# ---------------------------------------------------------------------------------------------


def run_avl(optvl, path, alpha, beta, core=False):
    s = optvl.OVLSolver(geo_file=str(path))
    assert s.get_avl_fort_arr("CASE_L", "LNASA_SA") and s.get_avl_fort_arr("CASE_L", "LSA_RATES"), (
        "OptVL stability-axis convention flags changed; the sign mapping must be re-derived"
    )
    if not core:
        s.set_avl_fort_arr("CASE_R", "VRCOREC", 0.0)
        s.set_avl_fort_arr("CASE_R", "VRCOREW", 0.0)
    # CDp (file header) is applied by AVL as a drag along the free stream, which has a side-force
    # component in sideslip (-CDp sin(beta)); dynstab reports CDp separately: remove it here.
    s.set_parameter("CD0", 0.0)
    if MACH_OVERRIDE is not None:
        s.set_parameter("Mach", MACH_OVERRIDE)
    s.set_variable("alpha", alpha)
    s.set_variable("beta", beta)
    s.execute_run()
    out = {
        "tot": s.get_total_forces(),
        "st": s.get_stab_derivs(),
        "ba": s.get_body_axis_derivs(),
        "ctl": s.get_control_stab_derivs(),
        "controls": s.get_control_names(),
        "nvor": int(s.get_avl_fort_arr("CASE_I", "NVOR")),
        "mach": float(s.get_avl_fort_arr("CASE_R", "MACH")),
    }
    del s
    return out


def run_dynstab(binary, path, alpha, beta):
    # The kernel AVL runs with here (core off, or its default core with --as-is): an .avl
    # file's default in dynstab is AVL's core.
    core = "avl" if "--as-is" in sys.argv else "off"
    cmd = [binary, "derivatives", str(path), "--alpha", str(alpha), "--beta", str(beta), "--json",
           "--vortex-core", core]
    if MACH_OVERRIDE is not None:
        cmd += ["--mach", str(MACH_OVERRIDE)]
    return json.loads(subprocess.check_output(cmd))


def pairs(avl, dyn, signs):
    """(family, name, dynstab value, AVL value mapped to dynstab's conventions)."""
    t, st, ba, ctl = avl["tot"], avl["st"], avl["ba"], avl["ctl"]
    dt, ds, db = dyn["totals"], dyn["stability_axes"], dyn["body_axes"]
    out = []
    for k, a in [("CL", "CL"), ("CY", "CY"), ("Cl", "Cl"), ("Cm", "Cm"), ("Cn", "Cn")]:
        out.append(("total", k, dt[k], float(t[a])))
    out.append(("total", "CDi", dt["CDi"], float(t["CDff"])))
    for c, ca in COEFS.items():
        for v in VARS:
            a = float(st[f"d{ca}/d{AVL_VAR[v]}"])
            # AVL differentiates its stability-axis moments with the axes turning with alpha:
            # d(Cl cos a + Cn sin a)/da = [fixed-axis derivative] + Cn', and likewise
            # d(-Cl sin a + Cn cos a)/da = [fixed-axis derivative] - Cl'. dynstab's table holds
            # the fixed-axis derivative (axes at the analysed alpha), so remove the axis term.
            if (c, v) == ("Cl", "alpha"):
                a -= float(t["Cn'"])
            elif (c, v) == ("Cn", "alpha"):
                a += float(t["Cl'"])
            out.append(("deriv", f"{c}_{v} (stab)", ds[f"{c}_{v}"], a))
    for c in ["CY", "Cl", "Cn"]:
        for v in ["p", "r"]:
            out.append(("deriv", f"{c}_{v} (body)", db[f"{c}_{v}"], float(ba[f"d{c}/d{v}"])))
    for name in avl["controls"]:
        s = signs[name] / D2R
        for c, ca in COEFS.items():
            out.append(("control", f"{c}_{dyn_key(name)}", ds[f"{c}_{dyn_key(name)}"], s * float(ctl[f"d{ca}/d{name}"])))
    out.append(("np", "x_np", dyn["neutral_point_x"], -float(st["neutral point"])))
    return out


def main():
    if len(sys.argv) < 2:
        print("usage: check_avl_parity.py PATH_TO_DYNSTAB [--verbose]")
        return 2
    binary = os.path.abspath(sys.argv[1])
    verbose = "--verbose" in sys.argv
    # --as-is: the example files unchanged and AVL's default vortex core, to show how far the
    # remaining modelling differences (spacing laws, strip allocation, incidence interpolation,
    # core) move the numbers. Informational: never fails.
    as_is = "--as-is" in sys.argv
    optvl = import_optvl()
    t0 = time.perf_counter()
    worst = {}  # name -> (rel error, case, dyn, avl)
    failures = []
    results = []
    with tempfile.TemporaryDirectory(prefix="avlparity") as tmp:
        for ex in EXAMPLES:
            src = (REPO / "examples" / f"{ex}.avl").read_text()
            path = pathlib.Path(tmp) / f"{ex}-canonical.avl"
            path.write_text(src if as_is else canonical(src))
            signs = control_signs(src)
            for alpha, beta in CONDITIONS:
                avl = run_avl(optvl, path, alpha, beta, core=as_is)
                dyn = run_dynstab(binary, path, alpha, beta)
                case = f"{ex} a={alpha:g} b={beta:g}"
                if avl["nvor"] != dyn["vortices"]:
                    failures.append(f"{case}: vortex count AVL {avl['nvor']} vs dynstab {dyn['vortices']}")
                if abs(avl["mach"] - dyn["condition"]["mach"]) > 1e-12:
                    failures.append(f"{case}: Mach AVL {avl['mach']} vs dynstab {dyn['condition']['mach']}")
                results.append((case, pairs(avl, dyn, signs)))
    # Scale per quantity: the largest |AVL value| of that quantity over all cases, at least
    # FLOOR (so that quantities which vanish by symmetry are judged on an absolute scale).
    scale = {}
    for _, rows in results:
        for fam, name, _, a in rows:
            scale[name] = max(scale.get(name, FLOOR[fam]), abs(a))
    for case, rows in results:
        for fam, name, d, a in rows:
            err = abs(d - a) / scale[name]
            if verbose:
                print(f"  {case:28s} {name:18s} dynstab {d: .6e}  AVL {a: .6e}  rel {err:.1e}")
            if err > TOL[fam]:
                failures.append(f"{case}: {name}: dynstab {d:.8g} vs AVL {a:.8g} (rel {err:.2e})")
            if name not in worst or err > worst[name][0]:
                worst[name] = (err, case, d, a)
    print(f"AVL (OptVL) vs dynstab on the canonical lattices of {', '.join(EXAMPLES)}")
    print(f"at (alpha, beta) = {CONDITIONS} deg; difference / max |AVL value| of the quantity; tolerance {TOL}")
    print(f"{'quantity':20s} {'worst rel diff':>14s}  {'case':28s} {'dynstab':>14s} {'AVL (mapped)':>14s}")
    for name, (err, case, d, a) in worst.items():
        print(f"{name:20s} {err:14.2e}  {case:28s} {d:14.7g} {a:14.7g}")
    print(f"time {time.perf_counter() - t0:.1f} s")
    if as_is:
        print(f"--as-is: files unchanged, AVL's default vortex core; {len(failures)} quantities beyond the tolerance (informational)")
        return 0
    if failures:
        print("DISAGREEMENT:")
        for f in failures:
            print("  " + f)
        return 1
    print("AVL parity: all quantities agree")
    return 0


if __name__ == "__main__":
    sys.exit(main())
