#!/usr/bin/env python3
"""JSBSim side by side: `dynstab export jsbsim` flown in real JSBSim (PyPI `jsbsim` 1.3.x)
against `dynstab simulate` from the same trim with the same 3-2-1-1 inputs.

Usage: check_jsbsim.py PATH_TO_DYNSTAB [--verbose]. Exit status 1 on any disagreement.

What is compared
----------------
For each aircraft (the built-in navion and seed2-fighter, and a tabular aircraft written here:
the tabular model's export as JSBSim tables, ISA density tabulated) two runs of 20 s:
  * an elevator 3-2-1-1 (2 deg, unit 1 s, from 1 s): the longitudinal response;
  * a rudder 3-2-1-1 (2 deg, unit 1 s, from 1 s) and the lateral response.
dynstab: `simulate AIRCRAFT --trim --input SURFACE:3211:2:1:1 --duration 20 --dt 0.01` (RK4,
0.01 s). JSBSim: the exported script (its trim commands, initial condition and switch events),
run with `FGFDMExec.load_script`, `run_ic`, `run` at 400 Hz with Adams-Bashforth 3 for every
state (the script sets them), sampled every 0.01 s.

The world is aligned by the export (docs/export.md): a non-rotating spherical planet of 100 x
Earth's radius without J2 whose GM gives dynstab's g at sea level, dynstab's own density and
speed of sound as JSBSim functions of altitude, body-axis X/Y/Z forces and ROLL/PITCH/YAW
moments about the aero reference point. JSBSim's alpha-dot lags one frame (it is computed from
the previous frame's accelerations); at 400 Hz that is far inside the tolerance.

Each state u, v, w (m/s), p, q, r (rad/s), phi, theta, psi (rad), altitude (m), alpha, beta
(rad), airspeed (m/s) must agree at every sample within 1 % of its response amplitude (max - min
over the dynstab run). A state whose amplitude is below a floor (the other plane's states in a
run, e.g. v in the elevator run: amplitude ~1e-12) is checked against the floor instead:
FLOOR 1e-4 in SI units and radians.

Not compared: JSBSim's own linearization (FGLinearization). In JSBSim 1.3.3 it always adds a
throttle input read from engine 0, and on a model without a JSBSim engine (the export writes
thrust as an external force) it crashes the process (segmentation fault, seen here), so the
linearization comparison is left out; `check_state_space.py` checks dynstab's A matrices
against python-control and Octave instead.

The F-16 built-in (aerodynamics defined in code, an engine with power lag) is not exported:
`dynstab export jsbsim f16` is refused with a message saying so, and this check asserts that.
"""
import json
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np

FT = 0.3048
TOL = 0.01
FLOOR = 1e-4
AIRCRAFT = ["navion", "seed2-fighter", "TABULAR"]

# A tabular aircraft (the Navion's mass and geometry, nonlinear CL(alpha), a 3-D Cm(alpha,
# elevator, Mach) table, damping and control tables, ISA density at 1000 m): exercises the
# export of `[aero] model = "tabular"` as JSBSim tables and the tabulated atmosphere.
TABULAR = """
name = "tabular-navion"
[reference]
area = 17.094159
span = 10.18032
chord = 1.73736
[mass]
mass = 1247.38
Ixx = 1420.897
Iyy = 4067.454
Izz = 4786.037
Ixz = 50.0
[condition]
speed = 53.6448
altitude = 1000.0
[propulsion]
thrust = "trim"
[aero]
model = "tabular"
angle_unit = "deg"
[[aero.table]]
coefficient = "CL"
variables = ["alpha"]
alpha = [-10, -5, 0, 5, 10, 15, 20]
values = [-0.36, 0.02, 0.41, 0.80, 1.16, 1.45, 1.60]
[[aero.table]]
coefficient = "CL"
multiplier = "q_hat"
values = 3.8
[[aero.table]]
coefficient = "CL"
variables = ["elevator"]
elevator = [-20, 20]
values = [-0.1239, 0.1239]
[[aero.table]]
coefficient = "CD"
variables = ["alpha", "mach"]
alpha = [-10, 0, 10, 20]
mach = [0.1, 0.3]
values = [[0.045, 0.046], [0.05, 0.051], [0.11, 0.112], [0.2, 0.205]]
[[aero.table]]
coefficient = "Cm"
variables = ["alpha", "elevator", "mach"]
alpha = [-10, 0, 10, 20]
elevator = [-20, 0, 20]
mach = [0.1, 0.3]
values = [[[0.4413, 0.4413], [0.1192, 0.1192], [-0.2030, -0.2030]],
          [[0.3222, 0.3222], [0.0, 0.0], [-0.3222, -0.3222]],
          [[0.2030, 0.2030], [-0.1192, -0.1192], [-0.4413, -0.4413]],
          [[0.0838, 0.0838], [-0.2384, -0.2384], [-0.5606, -0.5606]]]
[[aero.table]]
coefficient = "Cm"
multiplier = "q_hat"
values = -9.96
[[aero.table]]
coefficient = "Cm"
multiplier = "alphadot_hat"
values = -4.36
[[aero.table]]
coefficient = "CY"
variables = ["beta"]
beta = [-20, 20]
values = [0.1969, -0.1969]
[[aero.table]]
coefficient = "CY"
variables = ["rudder"]
rudder = [-30, 30]
values = [-0.0822, 0.0822]
[[aero.table]]
coefficient = "Cl"
variables = ["beta", "aileron"]
beta = [-20, 20]
aileron = [-20, 20]
values = [[0.0726, -0.0209], [0.0209, -0.0726]]
[[aero.table]]
coefficient = "Cl"
multiplier = "p_hat"
values = -0.41
[[aero.table]]
coefficient = "Cl"
multiplier = "r_hat"
variables = ["alpha"]
alpha = [-10, 20]
values = [0.08, 0.15]
[[aero.table]]
coefficient = "Cl"
variables = ["rudder"]
rudder = [-30, 30]
values = [-0.056, 0.056]
[[aero.table]]
coefficient = "Cn"
variables = ["beta"]
beta = [-20, 20]
values = [-0.0248, 0.0248]
[[aero.table]]
coefficient = "Cn"
multiplier = "p_hat"
values = -0.0575
[[aero.table]]
coefficient = "Cn"
multiplier = "r_hat"
values = -0.125
[[aero.table]]
coefficient = "Cn"
variables = ["rudder"]
rudder = [-30, 30]
values = [0.0377, -0.0377]
"""
RUNS = [("elevator", 2.0), ("rudder", 2.0)]
DURATION = 20.0
DT_SIM = 0.01
DT_JSB = 0.0025

# (column in dynstab's CSV, JSBSim property, factor JSBSim -> SI)
STATES = [
    ("u", "velocities/u-fps", FT),
    ("v", "velocities/v-fps", FT),
    ("w", "velocities/w-fps", FT),
    ("p", "velocities/p-rad_sec", 1.0),
    ("q", "velocities/q-rad_sec", 1.0),
    ("r", "velocities/r-rad_sec", 1.0),
    ("phi", "attitude/phi-rad", 1.0),
    ("theta", "attitude/theta-rad", 1.0),
    ("psi", "attitude/psi-rad", 1.0),
    ("altitude", "position/h-sl-ft", FT),
    ("alpha", "aero/alpha-rad", 1.0),
    ("beta", "aero/beta-rad", 1.0),
    ("airspeed", "velocities/vt-fps", FT),
]


def dynstab_run(binary, aircraft, surface, amp, tmp):
    out = pathlib.Path(tmp) / f"{pathlib.Path(aircraft).stem}-{surface}.csv"
    subprocess.check_output(
        [binary, "simulate", aircraft, "--trim", "--input", f"{surface}:3211:{amp}:1:1",
         "--duration", str(DURATION), "--dt", str(DT_SIM), "-o", str(out)]
    )
    data = np.genfromtxt(out, delimiter=",", names=True)
    return data


def export(binary, aircraft, surface, amp, root):
    subprocess.check_output(
        [binary, "export", "jsbsim", aircraft, "-o", str(root), "--surface", surface,
         "--amplitude", str(amp), "--unit", "1", "--start", "1", "--duration", str(DURATION),
         "--dt", str(DT_JSB)]
    )
    scripts = list((pathlib.Path(root) / "scripts").glob("*-3211.xml"))
    assert len(scripts) == 1, scripts
    return scripts[0]


def new_fdm(jsbsim, root):
    fdm = jsbsim.FGFDMExec(str(root))
    fdm.set_debug_level(0)
    return fdm


def jsbsim_run(jsbsim, root, script):
    fdm = new_fdm(jsbsim, root)
    if not fdm.load_script(str(script.relative_to(root))):
        raise SystemExit(f"JSBSim could not load {script}")
    fdm.run_ic()
    every = int(round(DT_SIM / DT_JSB))
    n_out = int(round(DURATION / DT_SIM)) + 1
    rows = []
    k = 0
    while len(rows) < n_out:
        if k % every == 0:
            rows.append([fdm[p] * f for _, p, f in STATES])
        if not fdm.run():
            break
        k += 1
    out = np.array(rows)
    # JSBSim's heading runs 0..2 pi: bring it to dynstab's (-pi, pi].
    i = [s[0] for s in STATES].index("psi")
    out[:, i] = np.angle(np.exp(1j * out[:, i]))
    return out, fdm


def compare(name, dyn, jsb, verbose):
    failures = []
    n = min(len(dyn), len(jsb))
    report = []
    for j, (col, _, _) in enumerate(STATES):
        d = np.asarray(dyn[col][:n], dtype=float)
        s = jsb[:n, j]
        amp = float(d.max() - d.min())
        err = float(np.max(np.abs(s - d)))
        scale = max(amp, FLOOR)
        rel = err / scale
        report.append((col, amp, err, rel))
        if not (rel <= TOL) or n < len(dyn):
            failures.append(f"{name}: {col}: max |JSBSim - dynstab| = {err:.3e} is {rel:.2%} of "
                            f"{'amplitude' if amp >= FLOOR else 'floor'} {scale:.3e} (tolerance {TOL:.0%})")
    worst = max(report, key=lambda r: r[3] if r[1] >= FLOOR else 0.0)
    print(f"  {name}: {n} samples; worst responding state {worst[0]}: {worst[3]:.3%} of its "
          f"amplitude {worst[1]:.4g}")
    if verbose:
        for col, amp, err, rel in report:
            print(f"      {col:9s} amplitude {amp:11.4e}  max error {err:10.3e}  {rel:8.3%}")
    return failures


def main():
    if len(sys.argv) < 2:
        print("usage: check_jsbsim.py PATH_TO_DYNSTAB [--verbose]")
        return 2
    binary = os.path.abspath(sys.argv[1])
    verbose = "--verbose" in sys.argv
    try:
        import jsbsim
    except ImportError:
        raise SystemExit("jsbsim is not installed: pip install -r tools/crosscheck/requirements.txt")
    print(f"JSBSim {jsbsim.__version__}")
    t0 = time.perf_counter()
    failures = []
    with tempfile.TemporaryDirectory(prefix="jsbsimcheck") as tmp:
        tabular = pathlib.Path(tmp) / "tabular-navion.toml"
        tabular.write_text(TABULAR)
        for aircraft in AIRCRAFT:
            if aircraft == "TABULAR":
                aircraft = str(tabular)
            for surface, amp in RUNS:
                root = pathlib.Path(tmp) / f"{pathlib.Path(aircraft).stem}-{surface}"
                script = export(binary, aircraft, surface, amp, root)
                dyn = dynstab_run(binary, aircraft, surface, amp, tmp)
                jsb, _ = jsbsim_run(jsbsim, root, script)
                failures += compare(f"{pathlib.Path(aircraft).stem} {surface} 3-2-1-1", dyn, jsb, verbose)
        refused = subprocess.run([binary, "export", "jsbsim", "f16", "-o", str(pathlib.Path(tmp) / "f16")],
                                 capture_output=True, text=True)
        if refused.returncode == 0 or not ("defined in code" in refused.stderr or "engine model" in refused.stderr):
            failures.append(f"f16: expected a clear refusal, got exit {refused.returncode}: {refused.stderr}")
        else:
            print("  f16: export refused as documented (engine model, aerodynamics defined in code)")
    print(f"check_jsbsim: {time.perf_counter() - t0:.1f} s")
    for f in failures:
        print("FAIL", f)
    if failures:
        return 1
    print("check_jsbsim: JSBSim and dynstab agree")
    return 0


if __name__ == "__main__":
    sys.exit(main())
