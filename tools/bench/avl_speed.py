#!/usr/bin/env python3
"""AVL vs dynstab speed for the full derivative table on the same lattice.

Usage: avl_speed.py PATH_TO_DYNSTAB [--reps 3] [--sizes 1000,2000,4000] [--distribution b737,...]
Needs `pip install optvl` (MDO Lab's OptVL: the AVL 3.4x Fortran solver as a Python extension).

Lattices: the built-in `uav` (examples/uav.avl) with every surface's chordwise and spanwise
counts multiplied by k = sqrt(target/552) and rounded, as benches/vlm.rs does, written to a
temporary folder in the canonical form of tools/crosscheck/check_avl_parity.py (uniform
spacing, per-section strip counts, constant incidence per surface), so that AVL and dynstab
build the *identical* lattice; the script checks the vortex counts are equal and prints the CL
difference as a sanity check. Condition: alpha = 4°, beta = 2°, Mach 0.2 (as the bench).

What is timed
  AVL:     a fresh OVLSolver on the file (geometry read + lattice: reported separately as
           "load"), then set alpha/beta and `execute_run()` (AVL's OPER "x": influence matrix,
           LU factorisation of the full N x N system, solves for the six unit free-stream and
           rotation right-hand sides and every control, forces, Trefftz plane, stability
           derivatives and control derivatives), then reading the stability-axis, body-axis
           and control derivative tables. "AVL table" = execute + reads; "AVL total" = load too.
           AVL is single-threaded (this build links only libgfortran).
  dynstab: the whole CLI process `dynstab derivatives FILE --alpha 4 --beta 2 --mach 0.2
           --json` (process start, file read, lattice, influence, LU of the two mirror-symmetric
           halves, solves, forces, Trefftz, both tables, JSON), wall clock, with 1 thread
           (--threads 1, RAYON_NUM_THREADS=1) and with both cores (--threads 0).
--distribution NAMES times AVL's own distribution examples instead, unchanged
(crates/dynstab/tests/data/avl/NAME.avl, read by both programs with AVL's rules: the same
lattice, vortex counts checked), at the same condition.
Each figure: best and median of `reps` repetitions. Machine: 2-core CI-class VM (shared).
"""
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent.parent
sys.path.insert(0, str(REPO / "tools" / "crosscheck"))
import check_avl_parity as parity  # noqa: E402  (canonical form, OptVL import fix)


def scaled(text, target):
    """The uav with each surface's Nchord and Nspan scaled by sqrt(target/552) (benches/vlm.rs)."""
    k = (target / 552.0) ** 0.5
    lines = text.splitlines()
    for s in parity.parse(lines):
        f = lines[s["size"]].split()
        f[0] = str(round(int(f[0]) * k))
        if len(f) >= 3:
            f[2] = str(round(int(f[2]) * k))
        lines[s["size"]] = " ".join(f)
    return "\n".join(lines) + "\n"


def timed_avl(optvl, path):
    t0 = time.perf_counter()
    s = optvl.OVLSolver(geo_file=str(path))
    t1 = time.perf_counter()
    s.set_avl_fort_arr("CASE_R", "VRCOREC", 0.0)
    s.set_avl_fort_arr("CASE_R", "VRCOREW", 0.0)
    s.set_parameter("Mach", 0.2)
    s.set_variable("alpha", 4.0)
    s.set_variable("beta", 2.0)
    s.execute_run()
    st = s.get_stab_derivs()
    s.get_body_axis_derivs()
    s.get_control_stab_derivs()
    t2 = time.perf_counter()
    out = (t1 - t0, t2 - t1, int(s.get_avl_fort_arr("CASE_I", "NVOR")), float(s.get_total_forces()["CL"]), st)
    del s
    return out


def timed_dynstab(binary, path, threads):
    env = dict(os.environ)
    if threads == 1:
        env["RAYON_NUM_THREADS"] = "1"
    cmd = [binary, "derivatives", str(path), "--alpha", "4", "--beta", "2", "--mach", "0.2", "--json", "--threads", str(threads)]
    t0 = time.perf_counter()
    out = subprocess.check_output(cmd, env=env)
    t = time.perf_counter() - t0
    return t, json.loads(out)


def stats(xs):
    return min(xs), statistics.median(xs)


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    binary = os.path.abspath(sys.argv[1])
    reps = int(sys.argv[sys.argv.index("--reps") + 1]) if "--reps" in sys.argv else 3
    sizes = (
        [int(x) for x in sys.argv[sys.argv.index("--sizes") + 1].split(",")]
        if "--sizes" in sys.argv
        else [1000, 2000, 4000]
    )
    optvl = parity.import_optvl()
    base = (REPO / "examples" / "uav.avl").read_text()
    rows = []
    data = REPO / "crates" / "dynstab" / "tests" / "data" / "avl"
    with tempfile.TemporaryDirectory(prefix="avlspeed") as tmp:
        if "--distribution" in sys.argv:
            names = sys.argv[sys.argv.index("--distribution") + 1].split(",")
            paths = [(name, data / f"{name}.avl") for name in names]
            os.chdir(data)  # AFILE names are relative to the .avl
        else:
            paths = []
            for target in sizes:
                path = pathlib.Path(tmp) / f"uav-{target}.avl"
                path.write_text(parity.canonical(scaled(base, target)))
                paths.append((target, path))
        for target, path in paths:
            try:
                avl = [timed_avl(optvl, path) for _ in range(reps)]
            except Exception as e:  # OptVL's compiled array limits (NVMAX) refuse the size
                print(f"{target}: AVL refused: {e}")
                continue
            d1 = [timed_dynstab(binary, path, 1) for _ in range(reps)]
            d2 = [timed_dynstab(binary, path, 0) for _ in range(reps)]
            n_avl, n_dyn = avl[0][2], d1[0][1]["vortices"]
            if n_avl != n_dyn:
                print(f"{target}: vortex counts differ (AVL {n_avl}, dynstab {n_dyn})")
                return 1
            dcl = abs(avl[0][3] - d1[0][1]["totals"]["CL"])
            load = stats([a[0] for a in avl])
            table = stats([a[1] for a in avl])
            total = stats([a[0] + a[1] for a in avl])
            t1 = stats([d[0] for d in d1])
            t2 = stats([d[0] for d in d2])
            inner = stats([sum(d[1]["timing_s"].values()) for d in d1])
            rows.append((n_dyn, load, table, total, t1, t2, inner, dcl))
    print("2-core CI-class VM (shared); best / median of", reps, "runs; seconds")
    hdr = f"{'vortices':>8} {'AVL load':>13} {'AVL table':>15} {'AVL total':>15} {'dynstab 1 thr':>15} {'dynstab 2 thr':>15} {'dyn kernels 1t':>15} {'ratio 1t':>9} {'ratio 2t':>9} {'|dCL|':>8}"
    print(hdr)
    for n, load, table, total, t1, t2, inner, dcl in rows:
        print(
            f"{n:8d} {load[0]:6.3f}/{load[1]:6.3f} {table[0]:7.3f}/{table[1]:7.3f} {total[0]:7.3f}/{total[1]:7.3f}"
            f" {t1[0]:7.3f}/{t1[1]:7.3f} {t2[0]:7.3f}/{t2[1]:7.3f} {inner[0]:7.3f}/{inner[1]:7.3f}"
            f" {total[0] / t1[0]:9.1f} {total[0] / t2[0]:9.1f} {dcl:8.1e}"
        )
    print("ratio = best AVL total (load + table) / best dynstab CLI wall time")
    return 0


if __name__ == "__main__":
    sys.exit(main())
