"""The Navion's longitudinal state space in python-control: poles and an elevator step.

    python examples/python/state_space_step.py [OUTPUT_DIR]
"""

import sys
from pathlib import Path

import control
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import dynstab

out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path.cwd()

models = dynstab.state_space("navion")
lon = models.longitudinal
print(lon)
sys_lon = lon.to_control()  # control.StateSpace with dynstab's state, input and output names
print("poles (1/s):", np.round(control.poles(sys_lon), 4))
print("modes (1/s):", np.round(dynstab.modes("navion").eigenvalues(), 4))

t = np.linspace(0.0, 10.0, 1001)
# A 1 deg elevator step (inputs in radians), perturbations from trim.
response = control.forced_response(sys_lon, T=t, U=np.outer(np.eye(len(lon.inputs))[lon.inputs.index("elevator")], np.radians(1.0) * np.ones_like(t)))
fig, ax = plt.subplots(figsize=(6, 3.5))
q = response.outputs[lon.outputs.index("q")]
ax.plot(t, np.degrees(q))
ax.set_xlabel("t (s)")
ax.set_ylabel("q (deg/s)")
ax.set_title("Navion: pitch rate after a 1 deg elevator step")
fig.savefig(out / "navion-step.png", dpi=120, bbox_inches="tight")
print(f"wrote {out / 'navion-step.png'}")
