#!/usr/bin/env python3
"""State-space export: `dynstab export state-space` loaded by python-control (and Octave) gives
the eigenvalues `dynstab modes --json` reports.

Usage: check_state_space.py PATH_TO_DYNSTAB [--verbose]. Exit status 1 on any disagreement.

For each built-in aircraft (navion, seed2-fighter, roll-spiral-demo, f16):
  * JSON: `control.ss(A, B, C, D)` of the longitudinal and lateral models; its poles must equal
    the eigenvalues in `dynstab modes --json` (every mode's pair or real root, and the lateral
    heading integrator at 0) within 1e-9 relative; names and units must have the matrices' sizes.
  * CSV: the long-form rows rebuilt into matrices must equal the JSON's exactly.
  * m: the MATLAB/Octave script run by Octave (`octave-cli`, installed by .ci/run from Debian's
    `octave` package) printing eig(A) and the sizes; where Octave is absent (a developer machine
    without it) the script is parsed here instead (assignments of numeric matrices and cell
    arrays) and the check says so. Either way its matrices must equal the JSON's to 1e-15.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np

AIRCRAFT = ["navion", "seed2-fighter", "roll-spiral-demo", "f16"]
TOL = 1e-9


def run(binary, *args):
    return subprocess.check_output([binary, *args], text=True)


LONGITUDINAL_MODES = {"short_period", "phugoid"}


def modes_eigenvalues(doc):
    """The eigenvalues `modes --json` lists, per plane (its modes are one flat list)."""
    out = {"longitudinal": [], "lateral": []}
    for m in doc["modes"]:
        plane = "longitudinal" if m["name"] in LONGITUDINAL_MODES else "lateral"
        out[plane] += [complex(re, im) for re, im in m["eigenvalues"]]
    return out


def match(ours, theirs):
    """Worst relative distance from each of `theirs` to the nearest of `ours`."""
    worst = 0.0
    pool = list(ours)
    if len(theirs) > len(pool):
        return float("inf")
    for z in theirs:
        k = min(range(len(pool)), key=lambda i: abs(pool[i] - z))
        worst = max(worst, abs(pool[k] - z) / max(abs(z), 1e-6))
        pool.pop(k)
    return worst


def csv_matrices(text):
    rows = [l.split(",") for l in text.strip().splitlines()]
    assert rows[0] == ["model", "matrix", "row", "row_unit", "column", "column_unit", "value"], rows[0]
    out = {}
    for model, matrix, r, _, c, _, v in rows[1:]:
        out.setdefault((model, matrix), []).append((r, c, float(v)))
    return out


def parse_m(text):
    """Numeric matrices and cell arrays of `name.field = ...;` assignments."""
    values = {}
    for m in re.finditer(r"^(\w+)\.(\w+) = (\[.*?\]|\{.*?\}|zeros\(\d+, \d+\));", text, re.S | re.M):
        key, body = (m.group(1), m.group(2)), m.group(3)
        if body.startswith("["):
            rows = [r for r in body.strip("[]").split(";") if r.strip()]
            values[key] = np.array([[float(x) for x in r.split(",")] for r in rows])
        elif body.startswith("{"):
            values[key] = re.findall(r"'((?:[^']|'')*)'", body)
        else:
            n, k = map(int, re.findall(r"\d+", body))
            values[key] = np.zeros((n, k))
    return values


def octave_matrices(path):
    """Runs the script in Octave and prints every matrix back at full precision."""
    code = (
        f"source('{path}');"
        "for m = {'longitudinal', 'lateral'}; s = eval(m{1});"
        "for f = {'A', 'B', 'C', 'D'}; x = s.(f{1});"
        "printf('%s %s %d %d', m{1}, f{1}, rows(x), columns(x)); printf(' %.17g', x'); printf('\\n');"
        "end; printf('%s eig', m{1}); e = eig(s.A); printf(' %.17g %.17g', [real(e) imag(e)]'); printf('\\n');"
        "printf('%s states %s\\n', m{1}, strjoin(s.states, ','));"
        "end"
    )
    out = subprocess.check_output(["octave-cli", "--no-gui", "--quiet", "--eval", code], text=True)
    values, eigs = {}, {}
    for line in out.strip().splitlines():
        parts = line.split()
        if parts[1] == "eig":
            z = [float(x) for x in parts[2:]]
            eigs[parts[0]] = [complex(a, b) for a, b in zip(z[0::2], z[1::2])]
        elif parts[1] == "states":
            values[(parts[0], "states")] = parts[2].split(",")
        else:
            n, k = int(parts[2]), int(parts[3])
            values[(parts[0], parts[1])] = np.array([float(x) for x in parts[4:]]).reshape(n, k)
    return values, eigs


def main():
    if len(sys.argv) < 2:
        print("usage: check_state_space.py PATH_TO_DYNSTAB [--verbose]")
        return 2
    binary = os.path.abspath(sys.argv[1])
    verbose = "--verbose" in sys.argv
    try:
        import control
    except ImportError:
        raise SystemExit("python-control is not installed: pip install -r tools/crosscheck/requirements.txt")
    octave = shutil.which("octave-cli")
    print(f"python-control {control.__version__}; "
          + ("Octave: " + octave if octave else "Octave not found: parsing the .m script in Python instead"))
    failures = []
    with tempfile.TemporaryDirectory(prefix="sscheck") as tmp:
        for ac in AIRCRAFT:
            doc = json.loads(run(binary, "export", "state-space", ac, "--format", "json"))
            modes = modes_eigenvalues(json.loads(run(binary, "modes", ac, "--json")))
            csv = csv_matrices(run(binary, "export", "state-space", ac, "--format", "csv"))
            mpath = os.path.join(tmp, f"{ac.replace('-', '_')}.m")
            run(binary, "export", "state-space", ac, "--format", "m", "-o", mpath)
            if octave:
                mvals, oeigs = octave_matrices(mpath)
            else:
                mvals, oeigs = parse_m(open(mpath).read()), None
            for plane in ("longitudinal", "lateral"):
                m = doc[plane]
                A, B, C, D = (np.array(m[k], dtype=float).reshape(len(m[r]), len(m[c]))
                              for k, r, c in [("A", "states", "states"), ("B", "states", "inputs"),
                                              ("C", "outputs", "states"), ("D", "outputs", "inputs")])
                for key in ("states", "inputs", "outputs"):
                    if len(m["units"][key]) != len(m[key]):
                        failures.append(f"{ac} {plane}: {key} and units differ in length")
                sys_ = control.ss(A, B, C, D)
                poles = np.asarray(control.poles(sys_))
                want = modes[plane]
                if plane == "lateral" and "psi" in m["states"]:
                    want = want + [0j]  # the heading integrator, not a mode
                if len(want) < 4:
                    failures.append(f"{ac} {plane}: modes lists only {len(want)} roots")
                err = match(poles, want)
                print(f"  {ac} {plane}: python-control poles vs modes --json: {err:.2e}")
                if verbose:
                    print("     ", np.round(np.sort_complex(poles), 6))
                if not err <= TOL:
                    failures.append(f"{ac} {plane}: poles {poles} vs modes {want} ({err:.2e})")
                # CSV rebuilt.
                for name, mat, rows, cols in [("A", A, m["states"], m["states"]), ("B", B, m["states"], m["inputs"]),
                                              ("C", C, m["outputs"], m["states"]), ("D", D, m["outputs"], m["inputs"])]:
                    entries = csv[(plane, name)]
                    rebuilt = np.zeros(mat.shape)
                    for r, c, v in entries:
                        rebuilt[rows.index(r), cols.index(c)] = v
                    if len(entries) != mat.size or not np.array_equal(rebuilt, mat):
                        failures.append(f"{ac} {plane}: CSV {name} differs from the JSON")
                    got = mvals.get((plane, name))
                    if got is None or got.shape != mat.shape or not np.allclose(got, mat, rtol=1e-15, atol=0):
                        failures.append(f"{ac} {plane}: .m {name} differs from the JSON")
                if mvals.get((plane, "states")) != m["states"]:
                    failures.append(f"{ac} {plane}: .m states {mvals.get((plane, 'states'))}")
                if oeigs is not None:
                    e = match(oeigs[plane], want)
                    print(f"  {ac} {plane}: Octave eig(A) vs modes --json: {e:.2e}")
                    if not e <= TOL:
                        failures.append(f"{ac} {plane}: Octave eig {oeigs[plane]} vs {want}")
    for f in failures:
        print("FAIL", f)
    if failures:
        return 1
    print("check_state_space: python-control" + (" and Octave" if octave else "") + " agree with dynstab modes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
