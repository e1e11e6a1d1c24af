//! The two-dimensional limit of the unsteady lattice: a flat plate of aspect ratio 400 pitching
//! about its quarter chord and plunging, against Theodorsen's function (Theodorsen, NACA Report
//! 496, 1935; Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, ch. 5), and the indicial lift of
//! a sudden start against Wagner's function (R. T. Jones' approximation, NACA Report 681).
//!
//! The lattice error is first order in the chordwise panel length (at a convective Courant
//! number of 1): 8 and 16 chordwise panels are run and both the 16-panel values and the
//! Richardson extrapolation 2·v16 − v8 are checked.

use crate::uvlm_support;

use std::f64::consts::PI;

use dynstab::aero::uvlm::{
    FarWake, Motion, MotionAxis, Options, Signal, Start, WakeModel, simulate,
};
use dynstab::estimate::oscillation::ForcedOscillation;
use dynstab::geometry::Lattice;
use dynstab::geometry::lattice::Vec3;
use uvlm_support::{derivs, plate, spec};

/// Theodorsen's C(k) = F + iG, k = ωc/2V (NACA Report 496; values from the Hankel-function
/// form H1⁽²⁾/(H1⁽²⁾ + iH0⁽²⁾)).
const C_OF_K: [(f64, f64, f64); 4] = [
    (0.05, 0.909009, -0.130644),
    (0.2, 0.72758, -0.188624),
    (0.5, 0.597936, -0.15071),
    (1.0, 0.539435, -0.100273),
];

/// Theodorsen's pitch about the quarter chord (a = −½): CL/θ and CM/θ as (re, im).
fn pitch_theory(k: f64, c: (f64, f64)) -> ((f64, f64), (f64, f64)) {
    let a = -0.5;
    // 2πC(k)[1 + ik(½ − a)] + π(ik + ak²)
    let (x, y) = (1.0, k * (0.5 - a));
    let cl = (
        2.0 * PI * (c.0 * x - c.1 * y) + PI * a * k * k,
        2.0 * PI * (c.0 * y + c.1 * x) + PI * k,
    );
    // About the quarter chord the circulatory moment vanishes.
    let cm = (
        0.5 * PI * k * k * (0.125 + a * a),
        -0.5 * PI * k * (0.5 - a),
    );
    (cl, cm)
}

/// (re, im) of C/θ from (in-phase, out-of-phase per nondimensional rate): C/θ = in + i k out.
fn complex(d: (f64, f64), k: f64) -> (f64, f64) {
    (d.0, k * d.1)
}

fn polar(z: (f64, f64)) -> (f64, f64) {
    (z.0.hypot(z.1), z.1.atan2(z.0).to_degrees())
}

/// A run at Courant number 1 on `nc` chordwise panels, wake one wavelength πc/k (≥ 20 chords).
fn run(axis: MotionAxis, amplitude: f64, k: f64, nc: usize) -> ForcedOscillation {
    let g = plate(1.0, 400.0, 2, nc, 0.0);
    let steps = (PI / k * nc as f64).round() as usize;
    let mut s = spec(axis, amplitude, k, 3, steps);
    s.wake_length_chords = (PI / k).max(20.0);
    ForcedOscillation::run(&g, &s).expect("run")
}

/// Checks (re, im) of 16 panels (4 % in magnitude, 2° in phase) and of the Richardson
/// extrapolation from 8 and 16 panels (1.5 %, 1°) against `theory`.
fn check(what: &str, k: f64, v8: (f64, f64), v16: (f64, f64), theory: (f64, f64)) {
    let rich = (2.0 * v16.0 - v8.0, 2.0 * v16.1 - v8.1);
    let (mt, pt) = polar(theory);
    for (label, v, tm, tp) in [
        ("16 panels", v16, 0.04, 2.0),
        ("extrapolated", rich, 0.015, 1.0),
    ] {
        let (m, p) = polar(v);
        eprintln!("k {k} {what} {label}: |{m:.4}| vs {mt:.4}, phase {p:.2} vs {pt:.2} deg");
        assert!(
            (m / mt - 1.0).abs() < tm,
            "k {k} {what} {label}: magnitude {m} vs {mt}"
        );
        assert!(
            (p - pt).abs() < tp,
            "k {k} {what} {label}: phase {p} vs {pt}"
        );
    }
}

/// Pitch about the quarter chord, k = 0.05–1: lift magnitude and phase; the quarter-chord
/// moment's damping −π/2 (16 panels within 10 %, extrapolated within 1.5 %).
#[test]
fn pitching_plate_follows_theodorsen() {
    let amp = 0.5f64.to_radians();
    for &(k, f, g) in &C_OF_K {
        let (r8, r16) = (
            run(MotionAxis::Pitch, amp, k, 8),
            run(MotionAxis::Pitch, amp, k, 16),
        );
        let (cl_th, cm_th) = pitch_theory(k, (f, g));
        let cl = |r: &ForcedOscillation| complex(derivs(r, "CL"), k);
        check("pitch CL", k, cl(&r8), cl(&r16), cl_th);
        let (d8, d16) = (derivs(&r8, "Cm").1, derivs(&r16, "Cm").1);
        let d_th = cm_th.1 / k;
        let rich = 2.0 * d16 - d8;
        eprintln!("k {k} Cm damping: 16 panels {d16:.4}, extrapolated {rich:.4}, theory {d_th:.4}");
        assert!(
            (d16 / d_th - 1.0).abs() < 0.10,
            "k {k}: Cm damping {d16} vs {d_th}"
        );
        assert!(
            (rich / d_th - 1.0).abs() < 0.015,
            "k {k}: extrapolated {rich} vs {d_th}"
        );
    }
}

/// Plunge: CL/Δα = 2πC(k) + iπk with Δα = ż/V.
#[test]
fn plunging_plate_follows_theodorsen() {
    for &(k, f, g) in &C_OF_K {
        let (r8, r16) = (
            run(MotionAxis::Plunge, 0.01, k, 8),
            run(MotionAxis::Plunge, 0.01, k, 16),
        );
        let cl = |r: &ForcedOscillation| complex(derivs(r, "CL"), k);
        check(
            "plunge CL",
            k,
            cl(&r8),
            cl(&r16),
            (2.0 * PI * f, 2.0 * PI * g + PI * k),
        );
    }
}

/// Sudden start at α = 2°: CL(s)/CL(∞) against Wagner's Φ(s) ≈ 1 − 0.165e^(−0.0455s) −
/// 0.335e^(−0.3s) (s = 2Vt/c) within 0.02 for s = 1–20 (the discrete start has an added-mass
/// spike in its first step).
#[test]
fn sudden_start_follows_wagner() {
    let g = plate(1.0, 400.0, 2, 16, 0.0);
    let lattice = Lattice::build(&g).unwrap();
    let motion = Motion {
        axis: MotionAxis::Pitch,
        signal: Signal::Series {
            t: vec![0.0, 1e6],
            value: vec![0.0, 0.0],
        },
        alpha0: 2f64.to_radians(),
        speed: 1.0,
        pivot: Vec3::zeros(),
    };
    let run = |start| {
        let o = Options {
            dt: 1.0 / 16.0,
            steps: 160,
            wake: WakeModel::Prescribed,
            wake_length: 25.0,
            start,
            threads: 1,
            far_wake: FarWake::Exact,
        };
        simulate(&lattice, &g.reference, &motion, &o).unwrap()
    };
    let steady = run(Start::Steady).coefficients[0].CL;
    let h = run(Start::Impulsive);
    let mut worst: f64 = 0.0;
    for (t, c) in h.t.iter().zip(&h.coefficients) {
        let s = 2.0 * t;
        if (1.0..=20.0).contains(&s) {
            let phi = 1.0 - 0.165 * (-0.0455 * s).exp() - 0.335 * (-0.3 * s).exp();
            worst = worst.max((c.CL / steady - phi).abs());
        }
    }
    eprintln!("Wagner: largest |CL/CL_steady − Φ| for s in 1..20: {worst:.4}");
    assert!(worst < 0.02, "{worst}");
}
