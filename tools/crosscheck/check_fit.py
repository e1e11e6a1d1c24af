#!/usr/bin/env python3
"""Cross-check `dynstab fit` against numpy/scipy re-computations.

1. forced: noisy pitching record, prescribed motion, --cycles all; numpy.linalg.lstsq on
   [1, theta, thetadot] over the same whole cycles must give the same derivatives (1e-9 rel).
2. free: noisy, offset damped record; scipy.optimize.curve_fit of the damped sinusoid on the
   samples from dynstab's release time must give the same zeta and omega_n (1e-6 rel).
3. static: numpy.polyfit through the points inside dynstab's linear limit (1e-10 rel).

Usage: check_fit.py PATH_TO_DYNSTAB. Exit status 1 on disagreement.
"""
import json
import pathlib
import subprocess
import sys
import tempfile

import numpy as np
from scipy.optimize import curve_fit


def run(binary, args):
    out = subprocess.run([binary, *args], capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"dynstab failed: {out.stderr}")
    return json.loads(out.stdout)


def rel(a, b):
    return abs(a - b) / abs(b)


def main() -> int:
    binary = sys.argv[1] if len(sys.argv) > 1 else "target/release/dynstab"
    rng = np.random.default_rng(2024)
    failures = []
    with tempfile.TemporaryDirectory() as d:
        d = pathlib.Path(d)
        # 1. Forced oscillation: f = 1.25 Hz, A = 4 deg, 160 samples per cycle, 7 cycles.
        f, amp, spc = 1.25, 4.0, 160
        w = 2 * np.pi * f
        t = np.arange(spc * 7) / (spc * f)
        th = amp * np.sin(w * t)
        thd = amp * w * np.cos(w * t)
        cm = 0.01 - 0.05 * th - 0.003 * thd + 1e-3 * rng.standard_normal(t.size)
        np.savetxt(d / "forced.csv", np.c_[t, cm], delimiter=",", header="t,Cm",
                   comments="", fmt="%.17g")
        v = run(binary, ["fit", "forced", str(d / "forced.csv"), "--axis", "pitch",
                         "--amplitude", "4", "--frequency", "1.25", "--cycles", "all",
                         "--units", "deg", "--json"])
        n = v["cycles_used"] * spc  # whole cycles from t = 0
        x = np.c_[np.ones(n), th[:n], thd[:n]]
        coef, *_ = np.linalg.lstsq(x, cm[:n], rcond=None)
        c = v["coefficients"]["Cm"]
        for name, ours, ref in [("in_phase", c["in_phase"], coef[1]),
                                ("out_of_phase", c["out_of_phase"], coef[2])]:
            ok = rel(ours, ref) < 1e-9
            print(f"forced {name}: dynstab {ours:.12e} numpy {ref:.12e} {'ok' if ok else 'DIFF'}")
            if not ok:
                failures.append(name)

        # 2. Free oscillation: zeta 0.03, omega_n 6.3, 1 s hold, offset 0.8 deg, noise 0.02 deg.
        h, zeta, wn = 0.005, 0.03, 6.3
        t = np.arange(3000) * h
        wd = wn * np.sqrt(1 - zeta ** 2)
        tr = np.clip(t - 1.0, 0, None)
        psi = 6.0 * np.exp(-zeta * wn * tr) * (np.cos(wd * tr) + zeta * wn / wd * np.sin(wd * tr))
        psi = psi + 0.8 + 0.02 * rng.standard_normal(t.size)
        np.savetxt(d / "on.csv", np.c_[t, psi], delimiter=",", header="t,psi", comments="",
                   fmt="%.17g")
        v = run(binary, ["fit", "free", str(d / "on.csv"), "--wind-off", str(d / "on.csv"),
                         "--inertia", "1", "--json"])
        on = v["wind_on"]
        t0 = on["release_time_s"]
        sel = t >= t0 - 1e-12
        ts, ys = t[sel] - t0, np.radians(psi[sel])

        def model(tt, b, c, s, om, dd):
            return np.exp(-s * tt) * (b * np.sin(om * tt) + c * np.cos(om * tt)) + dd

        p0 = [0.0, ys[0], 0.2, 6.0, 0.0]
        p, _ = curve_fit(model, ts, ys, p0=p0, xtol=1e-14, ftol=1e-14, maxfev=20000)
        s, om = p[2], abs(p[3])
        wn_ref = np.hypot(s, om)
        for name, ours, ref in [("damping_ratio", on["damping_ratio"], s / wn_ref),
                                ("natural_frequency", on["natural_frequency_rad_s"], wn_ref)]:
            ok = rel(ours, ref) < 1e-6
            print(f"free {name}: dynstab {ours:.10e} scipy {ref:.10e} {'ok' if ok else 'DIFF'}")
            if not ok:
                failures.append(name)

        # 3. Static sweep: V-tail-thesis-style yaw sweep with a break at 10 deg and balance noise.
        a = np.arange(-25, 26, 5.0)
        cn = np.where(np.abs(a) <= 10, -0.0015 * a,
                      np.sign(a) * (0.015 + 0.0003 * (np.abs(a) - 10)) * -1)
        cn = cn + 2e-5 * rng.standard_normal(a.size)
        np.savetxt(d / "sweep.csv", np.c_[a, cn], delimiter=",", header="psi,Cn", comments="",
                   fmt="%.17g")
        v = run(binary, ["fit", "static", str(d / "sweep.csv"), "--angle", "psi", "--json"])
        c = v["coefficients"]["Cn"]
        lim = c["linear_limit_deg"]
        inside = np.abs(a) <= lim + 1e-9
        slope, icpt = np.polyfit(a[inside], cn[inside], 1)
        ok = lim == 10.0 and rel(c["slope_per_deg"], slope) < 1e-10
        print(f"static: limit {lim} deg, slope dynstab {c['slope_per_deg']:.12e} "
              f"numpy {slope:.12e} {'ok' if ok else 'DIFF'}")
        if not ok:
            failures.append("static")
    if failures:
        print("check_fit: disagreement in " + ", ".join(failures))
        return 1
    print("check_fit: all agree")
    return 0


if __name__ == "__main__":
    sys.exit(main())
