#!/usr/bin/env python3
"""JSBSim side by side: `dynstab export jsbsim` flown in real JSBSim (PyPI `jsbsim` 1.3.x)
against `dynstab simulate` from the same trim with the same 3-2-1-1 inputs.

Usage: check_jsbsim.py PATH_TO_DYNSTAB [--verbose]. Exit status 1 on any disagreement.

What is compared
----------------
For each aircraft (the built-in navion, seed2-fighter and f16, and a tabular aircraft written
here: the tabular model's export as JSBSim tables, ISA density tabulated) two runs of 20 s:
  * an elevator 3-2-1-1 (2 deg, unit 1 s, from 1 s): the longitudinal response;
  * a rudder 3-2-1-1 (2 deg, unit 1 s, from 1 s) and the lateral response.
The F-16 (the book's tables sampled at their breakpoints, its engine's thrust tables and power
lag, its rotor's gyroscopic moment; docs/export.md) flies the elevator 3-2-1-1 at 0.2 deg: its
short period is divergent at the book's 0.35 c CG (real root +0.098 1/s, `dynstab modes f16`)
and 0.5 deg already takes the open-loop aircraft to -90 deg pitch within 8 s.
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

JSBSim's own linearization
--------------------------
`jsbsim.FGLinearization` at the exported trim (after `run_ic`) for navion, seed2-fighter and
f16, against dynstab's `export state-space AIRCRAFT --format json`. JSBSim 1.3.3's
FGLinearization reads engine 0 and crashes on a model without one, so every export carries a
JSBSim engine without thrust (electric, 0 W, direct thruster). JSBSim's states are
(Vt ft/s, alpha, theta, q, beta, phi, p, psi, r, latitude, longitude, altitude ft); dynstab's are
(u, w, q, theta) and (v, p, r, phi, psi) in SI. They are mapped at the trim (u0, w0, V):
dVt = (u0 du + w0 dw)/V (ft/s), dalpha = (u0 dw - w0 du)/V^2, dbeta = dv/V, so
A_JSBSim = T A_dynstab T^-1 on the longitudinal (Vt, alpha, theta, q) and lateral
(beta, phi, p, psi, r) blocks. For the F-16 dynstab's engine state is left out (JSBSim's
linearization holds the FCS power level): the rigid-body block at constant power is compared.
Each entry must agree within LIN_TOL = 1e-4 of the largest entry of its row (measured: up to
8e-6, the finite-difference steps of FGLinearization), and the couplings between the blocks
in JSBSim's matrix must agree within LIN_TOL of the same row scale with the couplings
expected: none, except for the F-16, whose engine rotor (h = 160 slug ft^2/s along x, Stevens
& Lewis's HX) gives dq'/dr = -h/Iy, dp'/dq = Ixz h/Gamma, dr'/dq = Ix h/Gamma
(Gamma = Ix Iz - Ixz^2), which dynstab's longitudinal/lateral split leaves out.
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
AIRCRAFT = ["navion", "seed2-fighter", "f16", "TABULAR"]
LIN_TOL = 1e-4
LINEARIZED = ["navion", "seed2-fighter", "f16"]
# The F-16's rotor angular momentum and inertias (slug ft^2/s, slug ft^2; Stevens & Lewis).
F16_ROTOR_H = 160.0
F16_INERTIA = {"Ix": 9496.0, "Iy": 55814.0, "Iz": 63100.0, "Ixz": 982.0}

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
# The F-16 is open-loop unstable in pitch (see above): a small elevator 3-2-1-1.
RUNS_BY_AIRCRAFT = {"f16": [("elevator", 0.2), ("rudder", 2.0)]}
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


def compare_linearization(jsbsim, binary, aircraft, tmp, verbose):
    """FGLinearization's A at the exported trim against dynstab's, mapped (see the docstring)."""
    root = tmp / f"{aircraft}-linearization"
    script = export(binary, aircraft, "elevator", 2.0, root)
    fdm = new_fdm(jsbsim, root)
    if not fdm.load_script(str(script.relative_to(root))):
        raise SystemExit(f"JSBSim could not load {script}")
    fdm.run_ic()
    lin = jsbsim.FGLinearization(fdm)
    a_jsb = np.array(lin.system_matrix)
    names = list(lin.x_names)
    doc = json.loads(subprocess.check_output(
        [binary, "export", "state-space", aircraft, "--format", "json"]))
    v = doc["trim"]["speed_m_s"]
    alpha = doc["trim"]["alpha_rad"]
    u0, w0 = v * math.cos(alpha), v * math.sin(alpha)
    lon, lat = doc["longitudinal"], doc["lateral"]
    assert lon["states"][:4] == ["u", "w", "q", "theta"], lon["states"]
    assert lat["states"] == ["v", "p", "r", "phi", "psi"], lat["states"]
    # Rigid-body block (the F-16's engine state, if any, is the fifth longitudinal state).
    a_lon = np.array(lon["A"])[:4, :4]
    a_lat = np.array(lat["A"])
    t_lon = np.zeros((4, 4))
    t_lon[0, :2] = [u0 / v / FT, w0 / v / FT]      # Vt (ft/s) from u, w (m/s)
    t_lon[1, :2] = [-w0 / v**2, u0 / v**2]         # alpha from u, w
    t_lon[2, 3] = 1.0                              # theta
    t_lon[3, 2] = 1.0                              # q
    t_lat = np.zeros((5, 5))
    t_lat[0, 0] = 1.0 / v                          # beta from v
    t_lat[1, 3] = 1.0                              # phi
    t_lat[2, 1] = 1.0                              # p
    t_lat[3, 4] = 1.0                              # psi
    t_lat[4, 2] = 1.0                              # r
    blocks = [
        ("longitudinal", ["Vt", "Alpha", "Theta", "Q"], t_lon @ a_lon @ np.linalg.inv(t_lon)),
        ("lateral", ["Beta", "Phi", "P", "Psi", "R"], t_lat @ a_lat @ np.linalg.inv(t_lat)),
    ]
    # Expected couplings between the planes: the F-16's rotor only.
    coupling_lon = np.zeros((4, 5))
    coupling_lat = np.zeros((5, 4))
    if aircraft == "f16":
        h, i = F16_ROTOR_H, F16_INERTIA
        gamma = i["Ix"] * i["Iz"] - i["Ixz"] ** 2
        coupling_lon[3, 4] = -h / i["Iy"]            # dq'/dr
        coupling_lat[2, 3] = i["Ixz"] * h / gamma    # dp'/dq
        coupling_lat[4, 3] = i["Ix"] * h / gamma     # dr'/dq
    couplings = [coupling_lon, coupling_lat]
    failures = []
    for k, (plane, states, predicted) in enumerate(blocks):
        rows = [names.index(n) for n in states]
        other = [names.index(n) for n in blocks[1 - k][1]]
        scale = np.maximum(np.abs(predicted).max(axis=1), 1e-12)
        rel = np.abs(a_jsb[np.ix_(rows, rows)] - predicted) / scale[:, None]
        coupling = np.abs(a_jsb[np.ix_(rows, other)] - couplings[k]) / scale[:, None]
        worst = float(rel.max())
        print(f"  {aircraft} FGLinearization {plane} A ({', '.join(states)}): worst entry "
              f"{worst:.2e} of its row's largest; couplings to the other plane vs expected {float(coupling.max()):.2e}")
        if verbose:
            with np.printoptions(precision=6, suppress=True, linewidth=160):
                print("      JSBSim\n", a_jsb[np.ix_(rows, rows)], "\n      dynstab mapped\n", predicted)
        if not worst <= LIN_TOL:
            failures.append(f"{aircraft} FGLinearization {plane}: worst entry {worst:.3e} > {LIN_TOL:g}")
        if not float(coupling.max()) <= LIN_TOL:
            failures.append(f"{aircraft} FGLinearization {plane}: coupling {float(coupling.max()):.3e} > {LIN_TOL:g}")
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
            for surface, amp in RUNS_BY_AIRCRAFT.get(aircraft, RUNS):
                root = pathlib.Path(tmp) / f"{pathlib.Path(aircraft).stem}-{surface}"
                script = export(binary, aircraft, surface, amp, root)
                dyn = dynstab_run(binary, aircraft, surface, amp, tmp)
                jsb, _ = jsbsim_run(jsbsim, root, script)
                failures += compare(f"{pathlib.Path(aircraft).stem} {surface} 3-2-1-1", dyn, jsb, verbose)
        for aircraft in LINEARIZED:
            failures += compare_linearization(jsbsim, binary, aircraft, pathlib.Path(tmp), verbose)
    print(f"check_jsbsim: {time.perf_counter() - t0:.1f} s")
    for f in failures:
        print("FAIL", f)
    if failures:
        return 1
    print("check_jsbsim: JSBSim and dynstab agree")
    return 0


if __name__ == "__main__":
    sys.exit(main())
