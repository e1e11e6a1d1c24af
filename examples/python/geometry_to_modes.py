"""Geometry -> derivatives -> modes: the UAV of examples/ through the vortex lattice, its
derivatives, its eigenmodes and MIL-F-8785C levels, and a root plot (s-plane) with matplotlib.

    python examples/python/geometry_to_modes.py [OUTPUT_DIR]
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt

import dynstab

EXAMPLES = Path(__file__).resolve().parents[1]
out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path.cwd()

# The vortex lattice at 2 deg: coefficients and derivatives per radian (rates by b/2V, c/2V).
lattice = dynstab.derivatives(EXAMPLES / "uav.avl", alpha=2.0)
d = lattice.body_axes  # body-axis derivatives by name
print(f"CL_alpha {d['CL_alpha']:.3f} /rad, Cm_alpha {d['Cm_alpha']:.3f} /rad, Cn_beta {d['Cn_beta']:.4f} /rad")
print(f"static margin {lattice.static_margin:.3f} chords")

# The aircraft of the geometry with its mass file, trimmed at 18 m/s, and its modes.
uav = dynstab.aircraft_from_geometry(EXAMPLES / "uav.avl", mass=EXAMPLES / "uav.mass", airspeed=18.0)
result = dynstab.modes(uav, klass="I", category="B")
print(result)  # the CLI's table

fig, ax = plt.subplots(figsize=(6, 4.5))
for mode in result.modes:
    roots = mode.eigenvalues
    ax.plot([r.real for r in roots], [r.imag for r in roots], "x", ms=9, mew=2, label=mode.name)
ax.axvline(0.0, color="0.6", lw=0.8)
ax.axhline(0.0, color="0.6", lw=0.8)
ax.set_xlabel("real part (1/s)")
ax.set_ylabel("imaginary part (rad/s)")
ax.set_title(f"{result.aircraft}: eigenvalues at {result.trim.speed_m_s:.1f} m/s")
ax.legend(fontsize=8)
fig.savefig(out / "uav-roots.png", dpi=120, bbox_inches="tight")
print(f"wrote {out / 'uav-roots.png'}")
