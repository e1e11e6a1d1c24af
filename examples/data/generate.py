#!/usr/bin/env python3
"""Writes the SYNTHETIC sample records of examples/data/ from the documented models below, so
that every `dynstab fit` method (and `dynstab report --record`) can be tried from a fresh clone.
They are not measurements. Re-run with `python3 examples/data/generate.py` (standard library
only; seeded, so the files are reproducible).

forced-pitch.csv   forced pitch oscillation theta = A sin(2 pi f t), A = 5 deg, f = 1 Hz,
                   8 cycles sampled at 200 Hz; with theta in rad and q = d(theta)/dt in rad/s:
                     CL = 0.30 + 4.60 theta + 0.030 q
                     Cm = 0.02 - 0.80 theta - 0.050 q
                   plus Gaussian noise of sigma 0.002 on each coefficient (seed 12).
                   `dynstab fit forced` gives the in-phase CL_alpha = 4.6, Cm_alpha = -0.8 (per
                   rad) and the out-of-phase CL_q + CL_alphadot = 0.03, Cm_q + Cm_alphadot = -0.05
                   (per rad/s; for c = 0.24 m, V = 20 m/s: x 2V/c = 166.7 per q c/2V).
free-wind-off.csv  free yaw oscillation of a spring rig, released from psi = 10 deg at t = 0.5 s,
free-wind-on.csv   psi'' + 2 zeta wn psi' + wn^2 psi = 0, sampled at 100 Hz for 20 s, noise
                   sigma 0.02 deg (seeds 21, 22): wind off zeta = 0.010, wn = 2 pi 0.80 rad/s;
                   wind on zeta = 0.060, wn = 2 pi 1.10 rad/s. With the rig inertia 0.05 kg m^2
                   and U = 15 m/s, rho = 1.225 kg/m^3, S = 0.48 m^2, b = 2.0 m the fit gives the
                   aerodynamic stiffness and damping (docs/estimation.md).
static-beta.csv    static sideslip sweep beta = -10..10 deg in 1 deg steps, per rad:
                     CY = -0.35 beta, Cl = -0.040 beta, Cn = 0.060 beta
                   plus noise sigma 1e-4 (seed 31).
"""

import math
import random
from pathlib import Path

HERE = Path(__file__).resolve().parent


def write(name, header, rows, comment):
    with open(HERE / name, "w") as f:
        f.write(",".join(header) + "\n")
        for row in rows:
            f.write(",".join(f"{v:.9g}" for v in row) + "\n")
    print(f"wrote {name}: {len(rows)} rows ({comment})")


def forced_pitch():
    rng = random.Random(12)
    amp, freq, rate = math.radians(5.0), 1.0, 200.0
    rows = []
    for i in range(int(8 * rate / freq) + 1):
        t = i / rate
        theta = amp * math.sin(2 * math.pi * freq * t)
        q = amp * 2 * math.pi * freq * math.cos(2 * math.pi * freq * t)
        cl = 0.30 + 4.60 * theta + 0.030 * q + rng.gauss(0, 0.002)
        cm = 0.02 - 0.80 * theta - 0.050 * q + rng.gauss(0, 0.002)
        rows.append((t, math.degrees(theta), cl, cm))
    write("forced-pitch.csv", ["t", "theta", "CL", "Cm"], rows, "synthetic forced pitch")


def free(name, zeta, wn, seed):
    rng = random.Random(seed)
    psi0, hold, rate = 10.0, 0.5, 100.0
    wd = wn * math.sqrt(1 - zeta * zeta)
    s = zeta * wn
    rows = []
    for i in range(int(20 * rate) + 1):
        t = i / rate
        tr = t - hold
        psi = psi0 if tr <= 0 else psi0 * math.exp(-s * tr) * (math.cos(wd * tr) + s / wd * math.sin(wd * tr))
        rows.append((t, psi + rng.gauss(0, 0.02)))
    write(name, ["t", "psi"], rows, f"synthetic free yaw, zeta {zeta}, wn {wn:.4f} rad/s")


def static_beta():
    rng = random.Random(31)
    rows = []
    for k in range(-10, 11):
        b = math.radians(k)
        rows.append((k, -0.35 * b + rng.gauss(0, 1e-4), -0.040 * b + rng.gauss(0, 1e-4), 0.060 * b + rng.gauss(0, 1e-4)))
    write("static-beta.csv", ["beta", "CY", "Cl", "Cn"], rows, "synthetic static sideslip sweep")


if __name__ == "__main__":
    forced_pitch()
    free("free-wind-off.csv", 0.010, 2 * math.pi * 0.80, 21)
    free("free-wind-on.csv", 0.060, 2 * math.pi * 1.10, 22)
    static_beta()
