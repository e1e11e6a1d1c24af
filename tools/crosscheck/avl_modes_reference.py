#!/usr/bin/env python3
"""AVL's own eigenmode analysis (OptVL, `pip install optvl`) of the test aircraft in
crates/dynstab/tests/data/avl_modes/, written to crates/dynstab/tests/data/avl_modes.json.

Usage: avl_modes_reference.py [--print]   (--print: show the numbers, write nothing)

For each aircraft (.avl with uniform spacing, whose lattice is AVL's, and its .mass): AVL's
vortex core off (VRCOREC = VRCOREW = 0, dynstab uses the singular kernel), trim as AVL's C1
menu sets it up (alpha -> CL from the weight at the given velocity, "g" and "rho" of the mass
file) with elevator -> Cm = 0 about the mass file's CG, then AVL's MODE "N" command (SYSMAT,
EIGSOL). Recorded: the trimmed alpha, elevator, CL, CDp; the eigenvalues with AVL's apparent
mass and inertia (its default) and with them set to zero (AMASS = AINER = 0 in the MASS_R
common block); AVL's apparent-mass tensors per unit density in AVL axes (X aft, Y right, Z up).
Each twice: with AVL's default run-case elevation (pitch angle theta0 = 0, which the C1 trim
leaves alone: AVL linearises about body x horizontal whatever alpha is) under
"with/without_apparent_mass", and with the elevation set to the trimmed alpha (level flight,
theta0 = alpha0, dynstab's reference) under "level_with/without_apparent_mass". And once with
AVL's default vortex core (VRCOREC 0, VRCOREW 2), apparent mass on, elevation 0, under
"core_with_apparent_mass" (dynstab's `--vortex-core avl`).

Sign mapping to dynstab: eigenvalues are axis-free. AVL's elevator deflection follows the
file's hinge vector; dynstab reports its own sign (trailing edge down positive).
"""
import json
import os
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent.parent
DATA = REPO / "crates" / "dynstab" / "tests" / "data" / "avl_modes"
OUT = REPO / "crates" / "dynstab" / "tests" / "data" / "avl_modes.json"

# (name, geometry, mass, velocity m/s, the mass file's velocity unit Lunit/Tunit in m/s)
CASES = [
    ("uav", "uav-uniform.avl", "uav.mass", 15.0, 1.0),
    ("transport", "transport-uniform.avl", "transport.mass", 150.0, 1.0),
    # AVL's own plane.avl / plane.mass (tests/data/avl, ORIGIN.md): English units (ft, slug, s),
    # AVL's spacing; AVL is given the velocity in ft/s.
    ("plane", "../avl/plane.avl", "../avl/plane.mass", 9.144, 0.3048),
    # AVL's allegro and supra0 (tests/data/avl): geometry in inches and masses in grams
    # (Lunit = 0.0254 m, Munit = 0.001 kg), g and rho in the named units m, kg, s.
    ("allegro", "../avl/allegro.avl", "../avl/allegro.mass", 8.0, 1.0),
    ("supra0", "../avl/supra0.avl", "../avl/supra0.mass", 8.0, 1.0),
]

sys.path.insert(0, str(HERE))
from check_avl_parity import import_optvl  # noqa: E402


def run(optvl, geo, mass, velocity, apparent, elevation_deg=0.0, core=False):
    """AVL's trim and eigenmodes; core=True keeps AVL's default vortex core (VRCOREW = 2)."""
    os.chdir((DATA / geo).parent)  # AFILE names are relative to the .avl file
    s = optvl.OVLSolver(geo_file=str(DATA / geo), mass_file=str(DATA / mass))
    s.set_avl_fort_arr("CASE_R", "VRCOREC", 0.0)
    s.set_avl_fort_arr("CASE_R", "VRCOREW", 2.0 if core else 0.0)
    amass = s.get_avl_fort_arr("MASS_R", "AMASS").copy()
    ainer = s.get_avl_fort_arr("MASS_R", "AINER").copy()
    if not apparent:
        s.set_avl_fort_arr("MASS_R", "AMASS", 0.0 * amass)
        s.set_avl_fort_arr("MASS_R", "AINER", 0.0 * ainer)
    s.set_trim_condition("velocity", velocity)
    s.set_constraint("elevator", "Cm", 0.0)
    s.execute_run()
    # After the trim, which resets the run case's elevation.
    s.set_parameter("elevation", elevation_deg)
    s.execute_eigen_mode_calc()
    eig = s.get_eigenvalues()
    tot = s.get_total_forces()
    out = {
        "eigenvalues": [[float(z.real), float(z.imag)] for z in eig],
        "alpha_deg": float(s.get_variable("alpha")),
        "elevation_deg": float(s.get_parameter("elevation")),
        "elevator_deg": float(s.get_control_deflections()["elevator"]),
        "CL": float(tot["CL"]),
        "Cm": float(tot["Cm"]),
        "amass_per_density_avl_axes": amass.tolist(),
        "ainer_per_density_avl_axes": ainer.tolist(),
    }
    del s
    return out


def main():
    optvl = import_optvl()
    doc = {
        "source": "OptVL 2.5.0 (AVL 3.4x), tools/crosscheck/avl_modes_reference.py",
        "vortex_core": "off (VRCOREC = VRCOREW = 0), except core_with_apparent_mass: AVL's default (VRCOREC 0, VRCOREW 2)",
        "aircraft": {},
    }
    for name, geo, mass, v_si, unit in CASES:
        v = v_si / unit
        on = run(optvl, geo, mass, v, True)
        off = run(optvl, geo, mass, v, False)
        level_on = run(optvl, geo, mass, v, True, on["alpha_deg"])
        level_off = run(optvl, geo, mass, v, False, off["alpha_deg"])
        core = run(optvl, geo, mass, v, True, core=True)
        doc["aircraft"][name] = {
            "geometry": geo,
            "mass": mass,
            "velocity_m_s": v_si,
            "with_apparent_mass": on,
            "without_apparent_mass": off,
            "level_with_apparent_mass": level_on,
            "level_without_apparent_mass": level_off,
            "core_with_apparent_mass": core,
        }
    text = json.dumps(doc, indent=1, sort_keys=True) + "\n"
    if "--print" in sys.argv:
        print(text)
    else:
        OUT.write_text(text)
        print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
