#!/usr/bin/env python3
"""Cross-check of `dynstab bode`: evaluates C(sI - A)^-1 B + D with numpy (a dense complex
solve at every frequency, sharing nothing with dynstab's pole/zero path) for the channel's A, b,
c, d written by `--matrices`, and compares it with the magnitude and phase of `--csv`.

Tolerance: |G_dynstab - G_numpy| <= 1e-6 |G_numpy| at every frequency (phase compared as a
complex number, so 360-degree unwrapping does not matter). Exits non-zero on disagreement.
Usage: check_bode.py PATH_TO_DYNSTAB
"""
import csv
import io
import json
import pathlib
import subprocess
import sys
import tempfile

import numpy as np

CHANNELS = [
    ("navion", "rudder", "beta"),
    ("navion", "aileron", "phi"),
    ("navion", "crosswind", "r"),
    ("navion", "elevator", "q"),
    ("navion", "elevator", "n_z"),
    ("navion", "gust", "alpha"),
    ("seed2-fighter", "rudder", "beta"),
    ("seed2-fighter", "throttle", "u"),
]


def check(binary, aircraft, src, dst, tmp):
    mats = pathlib.Path(tmp) / f"{aircraft}_{src}_{dst}.json"
    out = subprocess.run(
        [binary, "bode", aircraft, "--from", src, "--to", dst, "--csv",
         "--points", "300", "--matrices", str(mats)],
        check=True, capture_output=True, text=True,
    ).stdout
    sys_ = json.loads(mats.read_text())
    a = np.array(sys_["a"], dtype=float)
    b = np.array(sys_["b"], dtype=float)
    c = np.array(sys_["c"], dtype=float)
    d = float(sys_["d"])
    n = a.shape[0]
    worst = 0.0
    rows = list(csv.DictReader(io.StringIO(out)))
    for row in rows:
        w = float(row["omega_rad_s"])
        g_ref = c @ np.linalg.solve(1j * w * np.eye(n) - a, b) + d
        mag = 10.0 ** (float(row["magnitude_db"]) / 20.0)
        g = mag * np.exp(1j * np.deg2rad(float(row["phase_deg"])))
        worst = max(worst, abs(g - g_ref) / abs(g_ref))
    ok = worst <= 1e-6 and len(rows) == 300
    print(f"{aircraft:14s} {src:>9s} -> {dst:<5s}: max relative |dG| = {worst:.2e} "
          f"over {len(rows)} frequencies {'ok' if ok else 'FAIL'}")
    return ok


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "target/release/dynstab"
    with tempfile.TemporaryDirectory() as tmp:
        results = [check(binary, *ch, tmp) for ch in CHANNELS]
    return 0 if all(results) else 1


if __name__ == "__main__":
    sys.exit(main())
