"""A 3-2-1-1 elevator input on the Navion from trim, the time history in pandas.

    python examples/python/simulate_to_pandas.py [OUTPUT_DIR]
"""

import sys
from pathlib import Path

import numpy as np

import dynstab

out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path.cwd()

# 6 deg elevator 3-2-1-1 with a 1 s unit, starting at t = 1 s; 20 s of flight.
trajectory = dynstab.simulate("navion", input=["elevator:3211:6:1"], duration=20, output_dt=0.05)
print(trajectory)  # the CLI's summary

frame = trajectory.to_pandas()  # columns as in the CSV, SI units and radians
frame["alpha_deg"] = np.degrees(frame["alpha"])
frame["q_deg_s"] = np.degrees(frame["q"])
print(frame[["t", "alpha_deg", "q_deg_s", "airspeed", "altitude"]].describe().round(3))
peak = frame.loc[frame["q_deg_s"].abs().idxmax()]
print(f"peak pitch rate {peak['q_deg_s']:.2f} deg/s at t = {peak['t']:.2f} s")
frame.to_csv(out / "navion-3211.csv", index=False)
print(f"wrote {out / 'navion-3211.csv'} ({len(frame)} rows)")
