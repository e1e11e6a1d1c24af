//! Properties of the unsteady lattice the forced-oscillation method rests on (issue 9): the
//! quasi-steady limit k → 0 against the steady lattice on the same geometry, symmetry and
//! mirror symmetry, linearity in amplitude, prescribed against free wake, and convergence in
//! time step, wake length and panel count. Coarse AR-8 plates keep each test to seconds.

use crate::uvlm_support;

use std::f64::consts::PI;

use dynstab::aero::uvlm::{MotionAxis, WakeModel};
use dynstab::aero::vlm::{self, Condition};
use dynstab::estimate::oscillation::{ForcedOscillation, OscillationSpec};
use dynstab::geometry::Geometry;
use uvlm_support::{derivs, plate, spec};

/// AR-8 plate, chord 1, span 8, `n_half` strips per half, `nc` chordwise panels.
fn ar8(n_half: usize, nc: usize) -> Geometry {
    plate(1.0, 8.0, n_half, nc, 0.0)
}

/// Steps per cycle for a convective Courant number of 1 on `nc` chordwise panels of a unit
/// chord at reduced frequency `k` on the reference length `length` (V = 1).
fn courant_one(k: f64, length: f64, nc: usize) -> usize {
    (PI * length / k * nc as f64).round() as usize
}

fn run(g: &Geometry, s: &OscillationSpec) -> ForcedOscillation {
    ForcedOscillation::run(g, s).expect("run")
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The steady lattice's stability-axis derivative `name` at α = β = 0.
fn steady(g: &Geometry, name: &str) -> f64 {
    let c = Condition {
        alpha: 0.0,
        beta: 0.0,
        mach: 0.0,
    };
    let a = vlm::analyse(g, &c, &vlm::Options::default()).expect("steady lattice");
    a.stability_axes.get(name).expect(name)
}

/// k → 0 in pitch and plunge: the in-phase derivatives approach the steady lattice's CL_alpha
/// and Cm_alpha; the plunge out-of-phase is the α̇ term and pitch minus plunge the q term, which
/// approaches the steady CL_q and Cm_q.
///
/// The limits are not exact: the ring lattice sheds its wake from ¼V∆t behind the trailing
/// edge while the steady horseshoes trail from the bound quarter-chord line, and the wake
/// beyond 40 chords is dropped to its mean. Measured at k = 0.005 (4 chordwise × 6 strips
/// per half): CL_alpha within 0.08 %, Cm_alpha 0.07 %, CL_q 0.16 %, Cm_q 0.002 % (at k = 0.05:
/// about 2 %, the lift deficiency of the oscillating wake); the test allows 0.5 % and 1 % and
/// checks that the lift gap shrinks from k = 0.05 to k = 0.005.
#[test]
fn quasi_steady_limit_matches_the_steady_lattice() {
    let g = ar8(6, 4);
    let (cla, cma, clq, cmq) = (
        steady(&g, "CL_alpha"),
        steady(&g, "Cm_alpha"),
        steady(&g, "CL_q"),
        steady(&g, "Cm_q"),
    );
    eprintln!("steady: CL_alpha {cla:.5} Cm_alpha {cma:.5} CL_q {clq:.5} Cm_q {cmq:.5}");
    let mut gaps = Vec::new();
    for k in [0.05, 0.02, 0.005] {
        let steps = courant_one(k, 1.0, 4);
        let mut sp = spec(MotionAxis::Pitch, 0.5f64.to_radians(), k, 2, steps);
        sp.wake_length_chords = 40.0;
        let mut sz = spec(MotionAxis::Plunge, 0.01, k, 2, steps);
        sz.wake_length_chords = 40.0;
        let (p, z) = (run(&g, &sp), run(&g, &sz));
        let (pl, pm) = (derivs(&p, "CL"), derivs(&p, "Cm"));
        let (zl, zm) = (derivs(&z, "CL"), derivs(&z, "Cm"));
        let (q_l, q_m) = (pl.1 - zl.1, pm.1 - zm.1);
        eprintln!(
            "k {k}: pitch CL {:.5}/{:.5} Cm {:.5}/{:.5}; plunge CL {:.5}/{:.5} Cm {:.5}/{:.5}; \
             q terms CL {q_l:.5} Cm {q_m:.5}",
            pl.0, pl.1, pm.0, pm.1, zl.0, zl.1, zm.0, zm.1
        );
        gaps.push([
            rel(pl.0, cla),
            rel(zl.0, cla),
            rel(pm.0, cma),
            rel(q_l, clq),
            rel(q_m, cmq),
        ]);
    }
    let (first, last) = (gaps[0], gaps[gaps.len() - 1]);
    eprintln!("relative gaps at k = 0.05: {first:?}\n               at k = 0.005: {last:?}");
    for (i, tol) in [0.005, 0.005, 0.005, 0.01, 0.01].iter().enumerate() {
        assert!(last[i] < *tol, "gap {i}: {} ≥ {tol}", last[i]);
    }
    // The in-phase lift gap closes as k → 0 (the lift deficiency of the oscillating wake).
    assert!(
        last[0] < first[0] && last[1] < first[1],
        "{first:?} {last:?}"
    );
}

/// k → 0 in roll at α0 = 0: the out-of-phase rolling moment approaches the steady Cl_p
/// (p̂ = pb/2V; no β at α0 = 0, so no β̇ term). Measured gap at k_b = 0.04: see the message;
/// allowed 3 %.
#[test]
fn quasi_steady_roll_damping_matches_the_steady_lattice() {
    let g = ar8(6, 4);
    let clp = steady(&g, "Cl_p");
    let k = 0.04;
    let mut s = spec(
        MotionAxis::Roll,
        1f64.to_radians(),
        k,
        2,
        courant_one(k, 8.0, 4),
    );
    s.wake_length_chords = 40.0;
    let r = run(&g, &s);
    let (cl_in, cl_out) = derivs(&r, "Cl");
    eprintln!("roll k_b {k}: Cl in {cl_in:.3e} out {cl_out:.5}, steady Cl_p {clp:.5}");
    assert!(rel(cl_out, clp) < 0.03, "{cl_out} vs {clp}");
    // At α0 = 0 rolling gives no sideslip: the in-phase rolling moment is small.
    assert!(cl_in.abs() < 0.02 * clp.abs(), "{cl_in}");
}

/// A symmetric plate pitching at zero mean angle: zero mean lift over the fitted cycle and no
/// lateral loads at any step (round-off). Rolling the same plate gives no first-harmonic lift
/// or pitching moment.
#[test]
fn symmetric_plate_pitching_has_no_mean_lift_and_no_lateral_loads() {
    let g = ar8(6, 4);
    let r = run(&g, &spec(MotionAxis::Pitch, 1f64.to_radians(), 0.2, 3, 48));
    let h = &r.history;
    let last: Vec<_> = h.coefficients[h.coefficients.len() - 48..].to_vec();
    let mean_cl = last.iter().map(|c| c.CL).sum::<f64>() / 48.0;
    let amp_cl = last.iter().map(|c| c.CL.abs()).fold(0.0, f64::max);
    let lateral = h
        .coefficients
        .iter()
        .flat_map(|c| [c.CY, c.Cl, c.Cn])
        .map(f64::abs)
        .fold(0.0, f64::max);
    eprintln!("pitch: mean CL {mean_cl:.3e} (amplitude {amp_cl:.3e}), max lateral {lateral:.3e}");
    assert!(mean_cl.abs() < 1e-3 * amp_cl, "{mean_cl}");
    assert!(lateral < 1e-12, "{lateral}");

    let r = run(&g, &spec(MotionAxis::Roll, 1f64.to_radians(), 0.2, 3, 48));
    let (cl, cm) = (derivs(&r, "CL"), derivs(&r, "Cm"));
    let lp = derivs(&r, "Cl").1;
    eprintln!("roll: CL {cl:?} Cm {cm:?} vs Cl out-of-phase {lp:.4}");
    for v in [cl.0, cl.1, cm.0, cm.1] {
        assert!(v.abs() < 1e-9 * lp.abs(), "{v}");
    }
}

/// A single right half-wing and its mirror image (the left half-wing), rolling and yawing at
/// α0 = 5°: the lateral derivatives (CY, Cl, Cn) are equal, the longitudinal ones (CL, CD, Cm)
/// change sign (a reflection y → −y flips p, r, side force, rolling and yawing moment). Equal to
/// 1e-6 of the largest derivative (5e-7 measured: the two lattices are cut from sections in
/// opposite order, so they agree to round-off only and the LU pivots differ).
#[test]
fn mirrored_half_wings_give_mirrored_roll_and_yaw_derivatives() {
    let half = |left: bool| {
        let mut g = plate(1.0, 8.0, 6, 3, 0.0);
        let s = &mut g.surfaces[0];
        s.mirror_y = None;
        if left {
            s.sections[0].leading_edge[1] = -4.0;
            s.sections[1].leading_edge[1] = 0.0;
        } else {
            s.sections[1].leading_edge[1] = 4.0;
        }
        g.reference.area = 4.0;
        g
    };
    let (right, left) = (half(false), half(true));
    for axis in [MotionAxis::Roll, MotionAxis::Yaw] {
        let mut s = spec(axis, 1f64.to_radians(), 0.1, 2, 40);
        s.alpha0 = 5f64.to_radians();
        s.wake_length_chords = 10.0;
        let (a, b) = (run(&right, &s), run(&left, &s));
        let scale = ["CY", "Cl", "Cn", "CL", "Cm"]
            .iter()
            .flat_map(|c| {
                let d = derivs(&a, c);
                [d.0.abs(), d.1.abs()]
            })
            .fold(0.0, f64::max);
        for (c, sign) in [
            ("CY", 1.0),
            ("Cl", 1.0),
            ("Cn", 1.0),
            ("CL", -1.0),
            ("CD", -1.0),
            ("Cm", -1.0),
        ] {
            let (da, db) = (derivs(&a, c), derivs(&b, c));
            eprintln!("{} {c}: right {da:?} left {db:?}", axis.name());
            assert!(
                (da.0 - sign * db.0).abs() < 1e-6 * scale
                    && (da.1 - sign * db.1).abs() < 1e-6 * scale,
                "{} {c}: {da:?} vs {db:?}",
                axis.name()
            );
        }
        // The half-wing's rolling motion does change its lift (nonzero, so the test can fail).
        assert!(derivs(&a, "CL").1.abs() > 0.1 * scale);
    }
}

/// Linearity in amplitude: pitch at k = 0.2 with 0.5° and 1° gives the same derivatives within
/// 1e-3 relative (the nonlinearity of the rotation and the loads is O(θ²) ≈ 3e-4 at 1°); at 10°
/// the change is larger, so the comparison is not blind.
#[test]
fn derivatives_are_linear_in_small_amplitudes() {
    let g = ar8(6, 4);
    let d = |deg: f64| {
        let r = run(&g, &spec(MotionAxis::Pitch, deg.to_radians(), 0.2, 3, 64));
        (derivs(&r, "CL"), derivs(&r, "Cm"))
    };
    let (a, b, c) = (d(0.5), d(1.0), d(10.0));
    eprintln!("0.5°: {a:?}\n1°:   {b:?}\n10°:  {c:?}");
    let worst = |x: ((f64, f64), (f64, f64)), y: ((f64, f64), (f64, f64))| {
        [
            rel(x.0.0, y.0.0),
            rel(x.0.1, y.0.1),
            rel(x.1.0, y.1.0),
            rel(x.1.1, y.1.1),
        ]
        .into_iter()
        .fold(0.0, f64::max)
    };
    let (small, large) = (worst(a, b), worst(a, c));
    eprintln!("largest relative change 0.5° → 1°: {small:.2e}, 0.5° → 10°: {large:.2e}");
    assert!(small < 1e-3, "{small}");
    assert!(large > 3.0 * small, "{large} vs {small}");
}

/// Prescribed and free wakes agree at small amplitude (0.5° pitch, k = 0.2, 6-chord wake):
/// the free wake hardly leaves the plane of the prescribed one. Agreement within 0.1 % in CL
/// and Cm in- and out-of-phase (1e-5 measured with a 10-chord wake; before the body was made to
/// see the free wake through the singular kernel, the Scully core biased the lift by 3.5 %).
#[test]
fn prescribed_and_free_wakes_agree_at_small_amplitude() {
    let g = ar8(6, 4);
    let mut s = spec(MotionAxis::Pitch, 0.5f64.to_radians(), 0.2, 3, 64);
    s.wake_length_chords = 6.0;
    let p = run(&g, &s);
    s.wake = WakeModel::Free { core_radius: 0.02 };
    let f = run(&g, &s);
    eprintln!(
        "free wake: {} rows, setup {:.3} s, stepping {:.3} s (prescribed {:.3} s)",
        f.solver.wake_rows, f.solver.setup_s, f.solver.stepping_s, p.solver.stepping_s
    );
    for c in ["CL", "Cm"] {
        let (a, b) = (derivs(&p, c), derivs(&f, c));
        eprintln!("{c}: prescribed {a:?} free {b:?}");
        assert!(
            rel(b.0, a.0) < 1e-3 && rel(b.1, a.1) < 1e-3,
            "{c}: {a:?} {b:?}"
        );
    }
}

type Derivs = ((f64, f64), (f64, f64));

/// Pitch derivatives (k = 0.2, 0.5°) on `g` at `steps` per cycle with a `wake`-chord wake.
fn pitch(g: &Geometry, steps: usize, wake: f64) -> Derivs {
    let mut s = spec(MotionAxis::Pitch, 0.5f64.to_radians(), 0.2, 3, steps);
    s.wake_length_chords = wake;
    let r = run(g, &s);
    (derivs(&r, "CL"), derivs(&r, "Cm"))
}

/// [CL in, CL out, Cm in, Cm out] of `d`.
fn flat(d: Derivs) -> [f64; 4] {
    [d.0.0, d.0.1, d.1.0, d.1.1]
}

/// |a − b| / |b| for each of the four.
fn changes(a: Derivs, b: Derivs) -> [f64; 4] {
    let (a, b) = (flat(a), flat(b));
    std::array::from_fn(|i| rel(a[i], b[i]))
}

/// Convergence of the pitch derivatives (AR-8 plate, k = 0.2) in wake length, panel count and
/// time step, with the limits stated at each assertion (measured values in docs/uvlm.md).
///
/// The method's consistent refinement is at a fixed convective Courant number (V∆t equal to
/// the chordwise panel length, docs/uvlm.md): there the damping converges at first order in
/// the panel length. At fixed panels and a shrinking step the in-phase terms converge and the
/// damping terms drift slowly towards a limit of their own (the newest shed vortex moves
/// closer to the last control point), which the last assertion bounds.
#[test]
fn derivatives_converge_in_step_wake_length_and_panels() {
    let g = ar8(6, 4);
    // Wake length: 20 → 40 chords changes every derivative by less than 0.1 % (0.03 %
    // measured; 10 → 20 chords: 1 %).
    let (w20, w40) = (pitch(&g, 64, 20.0), pitch(&g, 64, 40.0));
    let c = changes(w20, w40);
    eprintln!("wake 20 → 40 chords: {c:?}");
    assert!(c.iter().all(|&x| x < 1e-3), "{c:?}");

    // Chordwise panels at Courant 1 (4, 8, 16): the damping changes halve with each halving
    // of the panel length (ratio < 0.65; 0.51–0.54 measured) and the 8 → 16 change is below
    // 6 % (3.5 % CL, 5.2 % Cm measured); the lift slope changes by less than 0.2 %.
    let nc: Vec<Derivs> = [4, 8, 16]
        .iter()
        .map(|&n| pitch(&ar8(6, n), courant_one(0.2, 1.0, n), 20.0))
        .collect();
    eprintln!("Courant 1, 4/8/16 chordwise: {nc:?}");
    for i in [1, 3] {
        let v: Vec<f64> = nc.iter().map(|d| flat(*d)[i]).collect();
        let ratio = (v[2] - v[1]).abs() / (v[1] - v[0]).abs();
        assert!(ratio < 0.65, "{i}: {v:?}");
        assert!(rel(v[1], v[2]) < 0.06, "{i}: {v:?}");
    }
    assert!(rel(flat(nc[1])[0], flat(nc[2])[0]) < 2e-3);

    // Spanwise strips (6, 12, 24 per half, 4 chordwise): the lift slope's changes shrink
    // (ratio < 0.7; 0.56 measured) and the 12 → 24 change is below 1.5 % (1.1 %).
    let sp: Vec<f64> = [6, 12, 24]
        .iter()
        .map(|&n| pitch(&ar8(n, 4), courant_one(0.2, 1.0, 4), 20.0).0.0)
        .collect();
    eprintln!("CL in-phase, 6/12/24 strips per half: {sp:?}");
    assert!(
        (sp[2] - sp[1]).abs() < 0.7 * (sp[1] - sp[0]).abs(),
        "{sp:?}"
    );
    assert!(rel(sp[1], sp[2]) < 0.015, "{sp:?}");

    // Time step at fixed panels (4 × 6 per half; 64, 128, 256, 512 steps per cycle, Courant
    // 1 to 1/8): the in-phase lift converges (each change smaller than the last, 256 → 512
    // below 0.5 %; 0.24 % measured); the damping terms' changes shrink too but slowly: the
    // 256 → 512 change is smaller than the 128 → 256 one and below 5 % (3.8 % CL, 2.0 % Cm).
    let st: Vec<Derivs> = [64, 128, 256, 512]
        .iter()
        .map(|&n| pitch(&g, n, 20.0))
        .collect();
    eprintln!("fixed panels, 64/128/256/512 steps: {st:?}");
    let col = |i: usize| -> Vec<f64> { st.iter().map(|d| flat(*d)[i]).collect() };
    let cl = col(0);
    assert!((cl[3] - cl[2]).abs() < (cl[2] - cl[1]).abs());
    assert!((cl[2] - cl[1]).abs() < (cl[1] - cl[0]).abs());
    assert!(rel(cl[3], cl[2]) < 0.005, "{cl:?}");
    for i in [1, 3] {
        let v = col(i);
        assert!((v[3] - v[2]).abs() < (v[2] - v[1]).abs(), "{i}: {v:?}");
        assert!(rel(v[3], v[2]) < 0.05, "{i}: {v:?}");
    }
}
