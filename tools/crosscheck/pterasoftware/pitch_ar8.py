#!/usr/bin/env python3
"""PteraSoftware (PyPI `pterasoftware`) reference run for dynstab's unsteady vortex lattice.

Case: rectangular flat plate (NACA 0012 section: PteraSoftware meshes the mean camber line, flat here), chord 1 m, span 8 m (AR 8), 6 chordwise x 24 spanwise uniform
ring panels (144), pitching theta(t) = 1 deg * sin(omega t) about the quarter chord at a mean
alpha of 0, V = 10 m/s, reduced frequency k = omega c / 2V = 0.2, prescribed wake.
For each steps-per-cycle value it fits the last whole cycle by least squares on
[1, sin wt, cos wt] (dynstab's forced-oscillation convention, shared/reference/README.md):
  in-phase     = b_sin / thetaA          (per rad)
  out-of-phase = b_cos / (k thetaA)      (per nondimensional pitch rate q c / 2V)
The pitch angle is measured from the panel geometry at every step (not assumed), so the sign
and phase of PteraSoftware's motion convention are taken from what it actually did.

Axes: PteraSoftware's geometry axes are x aft, y right, z up; its wind-axis force
coefficients are (-CD, CY, -CL); the pitching moment about the CG (quarter chord here) is
momentCoefficients_W_CgP1[1], positive nose up, as dynstab's Cm.

Usage: python3 pitch_ar8.py [steps_per_cycle ...] > pitch_ar8.json   (slow: ~0.5 s per step)
"""
import json
import sys
import time

import numpy as np
import pterasoftware as ps

CHORD, SPAN, SPEED, K, AMPL_DEG, CYCLES = 1.0, 8.0, 10.0, 0.2, 1.0, 3
N_CHORD, N_SPAN_HALF = 6, 12


def airplane():
    root = ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=ps.geometry.airfoil.Airfoil(name="naca0012"),
        num_spanwise_panels=N_SPAN_HALF,
        chord=CHORD,
        spanwise_spacing="uniform",
        control_surface_symmetry_type="symmetric",
    )
    tip = ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=ps.geometry.airfoil.Airfoil(name="naca0012"),
        num_spanwise_panels=None,
        chord=CHORD,
        Lp_Wcsp_Lpp=(0.0, SPAN / 2, 0.0),
        control_surface_symmetry_type="symmetric",
    )
    wing = ps.geometry.wing.Wing(
        wing_cross_sections=[root, tip],
        name="AR8 plate",
        # the CG (the first airplane's origin, required by PteraSoftware) at the quarter chord
        Ler_Gs_Cgs=(-0.25 * CHORD, 0.0, 0.0),
        symmetric=True,
        symmetryNormal_G=(0.0, 1.0, 0.0),
        symmetryPoint_G_Cg=(0.0, 0.0, 0.0),
        num_chordwise_panels=N_CHORD,
        chordwise_spacing="uniform",
    )
    return ps.geometry.airplane.Airplane(
        wings=[wing], name="AR8",
        s_ref=CHORD * SPAN, c_ref=CHORD, b_ref=SPAN,
    )


def run(steps_per_cycle):
    omega = 2 * K * SPEED / CHORD
    period = 2 * np.pi / omega
    plane = airplane()
    wing = plane.wings[0]
    wcs_moves = [
        ps.movements.wing_cross_section_movement.WingCrossSectionMovement(base_wing_cross_section=w)
        for w in wing.wing_cross_sections
    ]
    wing_move = ps.movements.wing_movement.WingMovement(
        base_wing=wing,
        wing_cross_section_movements=wcs_moves,
        ampAngles_Gs_to_Wn_ixyz=(0.0, AMPL_DEG, 0.0),
        periodAngles_Gs_to_Wn_ixyz=(0.0, period, 0.0),
        rotationPointOffset_Gs_Ler=(0.25 * CHORD, 0.0, 0.0),
    )
    plane_move = ps.movements.airplane_movement.AirplaneMovement(
        base_airplane=plane, wing_movements=[wing_move]
    )
    op = ps.operating_point.OperatingPoint(rho=1.225, vCg__E=SPEED, alpha=0.0, beta=0.0)
    op_move = ps.movements.operating_point_movement.OperatingPointMovement(base_operating_point=op)
    movement = ps.movements.movement.Movement(
        airplane_movements=[plane_move], operating_point_movement=op_move,
        delta_time=period / steps_per_cycle, num_steps=CYCLES * steps_per_cycle + 1,
    )
    problem = ps.problems.UnsteadyProblem(movement=movement, only_final_results=False)
    solver = ps.unsteady_ring_vortex_lattice_method.UnsteadyRingVortexLatticeMethodSolver(
        unsteady_problem=problem
    )
    start = time.perf_counter()
    solver.run(prescribed_wake=True, calculate_streamlines=False, show_progress=False)
    wall = time.perf_counter() - start
    dt = period / steps_per_cycle
    rows = []
    for step, sp in enumerate(problem.steady_problems):
        a = sp.airplanes[0]
        if a.forceCoefficients_W is None:
            continue
        panels = a.wings[0].panels
        # pitch angle of the chord line from the first spanwise strip's LE/TE corners

        rows.append((step * dt, -a.forceCoefficients_W[2], a.momentCoefficients_W_CgP1[1],
                     a.forceCoefficients_W[1], a.momentCoefficients_W_CgP1[0],
                     a.momentCoefficients_W_CgP1[2], pitch_deg(a)))
    rows = np.array(rows)
    last = rows[-steps_per_cycle:]
    t = last[:, 0]
    basis = np.column_stack([np.ones_like(t), np.sin(omega * t), np.cos(omega * t)])
    th = np.linalg.lstsq(basis, last[:, 6], rcond=None)[0]
    cl = np.linalg.lstsq(basis, last[:, 1], rcond=None)[0]
    cm = np.linalg.lstsq(basis, last[:, 2], rcond=None)[0]
    amp = np.radians(AMPL_DEG)
    return {
        "steps_per_cycle": steps_per_cycle,
        "steps": int(len(problem.steady_problems)),
        "wall_s": wall,
        "s_per_step": wall / len(problem.steady_problems),
        "pitch_fit_deg": {"mean": th[0], "sin": th[1], "cos": th[2]},
        "CL": {"mean": cl[0], "in_phase": cl[1] / amp, "out_of_phase": cl[2] / (K * amp)},
        "Cm": {"mean": cm[0], "in_phase": cm[1] / amp, "out_of_phase": cm[2] / (K * amp)},
        "max_abs_lateral": float(np.max(np.abs(rows[:, 3:6]))),
    }


def pitch_deg(a):
    """Chord-line angle (nose up positive) of the wing's first strip from panel corners."""
    p = a.wings[0].panels
    le = np.asarray(p[0, 0].Flpp_GP1_CgP1)
    te = np.asarray(p[-1, 0].Blpp_GP1_CgP1)
    # geometry axes: x aft, z up; nose up = trailing edge lower than leading edge
    return np.degrees(np.arctan2(le[2] - te[2], te[0] - le[0]))


def main():
    spcs = [int(s) for s in sys.argv[1:]] or [40, 80, 120, 160, 240]
    results = [run(s) for s in spcs]
    doc = {
        "program": f"PteraSoftware {getattr(ps, '__version__', '5.1.0')} (PyPI)",
        "case": {"chord_m": CHORD, "span_m": SPAN, "speed_m_s": SPEED, "reduced_frequency": K,
                 "k_definition": "omega c / 2V", "pitch_amplitude_deg": AMPL_DEG,
                 "pivot": "quarter chord", "alpha0_deg": 0.0, "panels_chordwise": N_CHORD,
                 "panels_spanwise": 2 * N_SPAN_HALF, "spacing": "uniform", "wake": "prescribed",
                 "cycles": CYCLES, "fit": "last whole cycle, least squares on [1, sin, cos]"},
        "units": "in_phase per rad of pitch; out_of_phase per nondimensional pitch rate qc/2V",
        "runs": results,
    }
    json.dump(doc, sys.stdout, indent=1, default=float)


if __name__ == "__main__":
    main()
