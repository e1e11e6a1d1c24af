#!/usr/bin/env python3
"""Independent re-computation of dynstab's 6-DOF simulation with scipy.

The flat-earth rigid-body equations (body axes, Euler angles 3-2-1, Ixz coupling) and the linear
derivative model of the aircraft file are written out here from the textbook (Stevens & Lewis,
Aircraft Control and Simulation, eqs. 1.7-18 to 1.7-24) without reusing any dynstab code, and
integrated with scipy's DOP853 at tight tolerance, piece by piece between control switches.

Usage: check_simulate.py DYNSTAB_BINARY [--write-reference DIR]
Compares `dynstab simulate seed2-fighter` under Khandey et al.'s 3-2-1-1 cases with the scipy solution:
every state must agree to 1e-4 of its range over the run (dt = 0.01 s, RK4).
"""
import csv
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy.integrate import solve_ivp

G0 = 9.80665
DEG = math.pi / 180.0

# seed2-fighter (examples/seed2-fighter.toml), SI.
AC = dict(S=64.0, b=21.5, c=3.159, m=19633.23, Ixx=189367.2, Iyy=252687.0, Izz=415850.9,
          Ixz=11442.0, rho=1.225, V0=296.0, T=2000.0,
          CL0=0.0, CLa=2.6307, CLq=4.4134, CLde=1.0425, CD0=0.0323, e=0.9112, AR=7.22,
          Cm0=0.0, Cma=-1.66, Cmq=-1.228, Cmde=-0.3557,
          CYb=-1.333, CYp=0.303, CYr=0.727, CYda=0.29, CYdr=0.191,
          Clb=-0.126, Clp=-0.978, Clr=0.418, Clda=-0.247, Cldr=0.046,
          Cnb=0.281, Cnp=-0.115, Cnr=-0.495, Cnda=0.0, Cndr=-0.166)


def three_two_one_one(t, amp, unit=1.0, start=0.0):
    tau = (t - start) / unit
    if 0 <= tau < 3:
        return amp
    if 3 <= tau < 5:
        return -amp
    if 5 <= tau < 6:
        return amp
    if 6 <= tau < 7:
        return -amp
    return 0.0


def rhs(t, x, de, da, dr, a=AC):
    u, v, w, p, q, r, phi, theta, psi, north, east, h = x
    V = math.sqrt(u * u + v * v + w * w)
    alpha = math.atan2(w, u)
    beta = math.asin(v / V)
    qbar = 0.5 * a["rho"] * V * V
    ph, qh, rh = p * a["b"] / (2 * V), q * a["c"] / (2 * V), r * a["b"] / (2 * V)
    CL = a["CL0"] + a["CLa"] * alpha + a["CLq"] * qh + a["CLde"] * de
    CD = a["CD0"] + CL * CL / (math.pi * a["e"] * a["AR"])
    CY = a["CYb"] * beta + a["CYp"] * ph + a["CYr"] * rh + a["CYda"] * da + a["CYdr"] * dr
    Cl = a["Clb"] * beta + a["Clp"] * ph + a["Clr"] * rh + a["Clda"] * da + a["Cldr"] * dr
    Cm = a["Cm0"] + a["Cma"] * alpha + a["Cmq"] * qh + a["Cmde"] * de
    Cn = a["Cnb"] * beta + a["Cnp"] * ph + a["Cnr"] * rh + a["Cnda"] * da + a["Cndr"] * dr
    S = a["S"]
    X = qbar * S * (CL * math.sin(alpha) - CD * math.cos(alpha)) + a["T"]
    Y = qbar * S * CY
    Z = qbar * S * (-CL * math.cos(alpha) - CD * math.sin(alpha))
    L, M, N = qbar * S * a["b"] * Cl, qbar * S * a["c"] * Cm, qbar * S * a["b"] * Cn
    m = a["m"]
    sf, cf, st, ct = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
    sp, cp = math.sin(psi), math.cos(psi)
    du = r * v - q * w - G0 * st + X / m
    dv = p * w - r * u + G0 * sf * ct + Y / m
    dw = q * u - p * v + G0 * cf * ct + Z / m
    # Moment equations: solve the inertia-matrix system directly (no closed form reused).
    I = np.array([[a["Ixx"], 0, -a["Ixz"]], [0, a["Iyy"], 0], [-a["Ixz"], 0, a["Izz"]]])
    omega = np.array([p, q, r])
    domega = np.linalg.solve(I, np.array([L, M, N]) - np.cross(omega, I @ omega))
    dphi = p + (q * sf + r * cf) * st / ct
    dtheta = q * cf - r * sf
    dpsi = (q * sf + r * cf) / ct
    # NED velocity = C_nb (u, v, w).
    C = np.array([
        [ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
        [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
        [-st, sf * ct, cf * ct]])
    ned = C @ np.array([u, v, w])
    return [du, dv, dw, *domega, dphi, dtheta, dpsi, ned[0], ned[1], -ned[2]]


def scipy_solution(inputs, duration=20.0, dt=0.01):
    """inputs: dict channel -> amplitude (deg) of a 1 s 3-2-1-1."""
    x = [296.0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2400.0]
    switches = [0, 3, 5, 6, 7, duration]
    times = np.round(np.arange(0, duration + dt / 2, dt), 10)
    out = []
    for a, b in zip(switches[:-1], switches[1:]):
        mid = 0.5 * (a + b)
        de = three_two_one_one(mid, inputs.get("elevator", 0) * DEG)
        da = three_two_one_one(mid, inputs.get("aileron", 0) * DEG)
        dr = three_two_one_one(mid, inputs.get("rudder", 0) * DEG)
        sel = times[(times >= a - 1e-9) & (times < b - 1e-9)] if b < duration else times[times >= a - 1e-9]
        sol = solve_ivp(rhs, (a, b), x, method="DOP853", rtol=1e-12, atol=1e-12,
                        t_eval=sel, args=(de, da, dr))
        if not sol.success:
            raise RuntimeError(sol.message)
        out.append(sol.y.T)
        x = solve_ivp(rhs, (a, b), x, method="DOP853", rtol=1e-12, atol=1e-12,
                      args=(de, da, dr)).y[:, -1]
    return times, np.vstack(out)


STATES = ["u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "north", "east", "altitude"]
CASES = {
    "case1a_elevator": ({"elevator": 6}, ["--input", "elevator:3211:6:1"]),
    "case1b_aileron": ({"aileron": 6}, ["--input", "aileron:3211:6:1"]),
    "case1d_aileron_rudder": ({"aileron": 6, "rudder": 6},
                              ["--input", "aileron:3211:6:1", "--input", "rudder:3211:6:1"]),
}


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    header = rows[0]
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    return header, data


def main():
    binary = sys.argv[1]
    write_dir = None
    if "--write-reference" in sys.argv:
        write_dir = sys.argv[sys.argv.index("--write-reference") + 1]
    worst = 0.0
    failures = 0
    for name, (amps, flags) in CASES.items():
        times, ref = scipy_solution(amps)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "out.csv")
            # The paper's cases start from the aircraft file's [initial] state, not from trim
            # (simulate trims by default since issue 22): --no-trim.
            subprocess.run([binary, "simulate", "seed2-fighter", "--no-trim", *flags,
                            "--duration", "20", "--dt", "0.01", "-o", path],
                           check=True, stdout=subprocess.DEVNULL)
            header, data = read_csv(path)
        if data.shape[0] != len(times):
            print(f"{name}: dynstab gave {data.shape[0]} rows, expected {len(times)}")
            failures += 1
            continue
        for j, s in enumerate(STATES):
            ours = data[:, header.index(s)]
            span = ref[:, j].max() - ref[:, j].min()
            err = np.abs(ours - ref[:, j]).max()
            rel = err / span if span > 1e-9 else err
            # States that do not move (lateral ones in case 1a) must stay within 1e-9 absolute.
            limit = 1e-4 if span > 1e-9 else 1e-9
            worst = max(worst, rel if span > 1e-9 else 0.0)
            status = "ok" if rel <= limit else "FAIL"
            if status == "FAIL":
                failures += 1
            print(f"{name:24s} {s:9s} range {span:12.5g}  max|diff| {err:10.3e}  "
                  f"relative {rel:9.2e}  {status}")
        if write_dir:
            # Every 10th row (0.1 s) as a committed reference for the Rust test suite.
            out = os.path.join(write_dir, f"seed2_scipy_{name}.csv")
            with open(out, "w") as f:
                f.write("t," + ",".join(STATES) + "\n")
                for i in range(0, len(times), 10):
                    f.write(",".join(f"{v:.15e}" for v in [times[i], *ref[i]]) + "\n")
    print(f"worst relative difference (to each state's range): {worst:.3e}")
    print(f"check_simulate: {'FAILED' if failures else 'passed'}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
