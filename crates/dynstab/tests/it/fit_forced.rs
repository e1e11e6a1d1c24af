//! Forced-oscillation estimation against exact synthetic records (Bottigliero et al. 2025 method).
//!
//! Every record is generated here from C = C0 + a·angle + b·rate (+ transient, cubic term,
//! harmonics, noise) with known a and b; the estimators must return them.

use crate::fit_support;

use std::f64::consts::PI;

use dynstab::estimate::AngleUnit;
use dynstab::estimate::forced::{
    Axis, CycleSelection, ForcedFit, ForcedOptions, ForcedRecord, Motion, PrescribedMotion,
    ReferenceFlow, fit_forced,
};
use fit_support::{Rng, times};

fn opts(axis: Axis, units: AngleUnit, cycles: CycleSelection) -> ForcedOptions {
    ForcedOptions {
        axis,
        alpha0: None,
        cycles,
        units,
        reference: None,
        frequency_hz: None,
    }
}

fn prescribed(a_deg: f64, f: f64) -> Motion {
    Motion::Prescribed(PrescribedMotion {
        amplitude: a_deg.to_radians(),
        frequency_hz: f,
        phase: 0.0,
    })
}

fn record<'a>(t: &'a [f64], motion: Motion, coefs: &[(&str, &'a [f64])]) -> ForcedRecord<'a> {
    ForcedRecord {
        source: "synthetic".into(),
        t,
        motion,
        coefficients: coefs.iter().map(|(n, c)| (n.to_string(), *c)).collect(),
        ignored: vec![],
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Bottigliero et al. 2025 Table 5 at α0 = 10°: Cm_theta = −0.054 /deg, Cm_q + Cm_thetadot = −0.765 s/deg, with
/// A = 5°, f = 2.5 Hz (Bottigliero et al. 2025 §4.2) and 200 samples per cycle.
#[test]
fn clean_pitch_record_reproduces_001_table5_units() {
    let (f, a_deg) = (2.5, 5.0);
    let w = 2.0 * PI * f;
    let t = times(200 * 6, 1.0 / (200.0 * f), 0.0);
    let cm: Vec<f64> = t
        .iter()
        .map(|&x| {
            let th = a_deg * (w * x).sin(); // deg
            let thd = a_deg * w * (w * x).cos(); // deg/s
            0.02 - 0.054 * th - 0.765 * thd
        })
        .collect();
    // A coefficient that does not respond (constant CD) fits with zero slopes, R² = 1 and no
    // harmonic content rather than a ratio of rounding errors.
    let cd = vec![0.021; t.len()];
    let rec = record(&t, prescribed(a_deg, f), &[("Cm", &cm), ("CD", &cd)]);
    let fit = fit_forced(
        &rec,
        &opts(Axis::Pitch, AngleUnit::Deg, CycleSelection::Last),
    )
    .unwrap();
    let d = &fit.coefficients["CD"];
    assert!(d.in_phase.abs() < 1e-15 && d.out_of_phase.abs() < 1e-15);
    assert!(d.r_squared == 1.0 && d.higher_harmonic_ratio == Some(0.0));
    assert!((d.c0 - 0.021).abs() < 1e-15);
    let c = &fit.coefficients["Cm"];
    // Exact data on an aligned grid: both estimators are exact to rounding (1e-10 relative).
    assert!(rel(c.in_phase, -0.054) < 1e-10, "{}", c.in_phase);
    assert!(rel(c.out_of_phase, -0.765) < 1e-10, "{}", c.out_of_phase);
    assert!(rel(c.fourier_in_phase, -0.054) < 1e-10);
    assert!(rel(c.fourier_out_of_phase, -0.765) < 1e-10);
    assert!((c.c0 - 0.02).abs() < 1e-9);
    assert_eq!(c.in_phase_name, "Cm_theta");
    assert_eq!(c.out_of_phase_name, "Cm_q+Cm_thetadot");
    assert_eq!(fit.units.in_phase, "1/deg");
    assert_eq!(fit.units.out_of_phase, "s/deg");
    assert_eq!((fit.cycles_used, fit.cycles_available), (1, 5));
    assert!(c.r_squared > 1.0 - 1e-12 && c.higher_harmonic_ratio.is_some_and(|r| r < 1e-9));

    // The same record in radians: per rad is per deg × 180/π (both derivatives).
    let fr = fit_forced(
        &rec,
        &opts(Axis::Pitch, AngleUnit::Rad, CycleSelection::All),
    )
    .unwrap();
    let cr = &fr.coefficients["Cm"];
    assert!(rel(cr.in_phase, -0.054 * 180.0 / PI) < 1e-10);
    assert!(rel(cr.out_of_phase, -0.765 * 180.0 / PI) < 1e-10);
    assert_eq!(fr.units.out_of_phase, "s/rad");
}

/// Motion read from a column with a non-integer number of samples per cycle (137.3): the rate
/// is numerical and the frequency measured from the crossings.
#[test]
fn motion_column_with_measured_frequency() {
    let (f, a_deg) = (1.7, 4.0);
    let w = 2.0 * PI * f;
    let h = 1.0 / (137.3 * f);
    let t = times((137.3 * 5.5) as usize, h, 0.013);
    let theta: Vec<f64> = t
        .iter()
        .map(|&x| (a_deg * (w * x + 0.4).sin()).to_radians())
        .collect();
    let cl: Vec<f64> = t
        .iter()
        .map(|&x| {
            let th = a_deg * (w * x + 0.4).sin();
            let thd = a_deg * w * (w * x + 0.4).cos();
            0.3 + 0.08 * th + 0.004 * thd
        })
        .collect();
    let rec = record(
        &t,
        Motion::Column {
            name: "theta".into(),
            angle: theta,
        },
        &[("CL", &cl)],
    );
    let fit = fit_forced(
        &rec,
        &opts(Axis::Pitch, AngleUnit::Deg, CycleSelection::LastN(3)),
    )
    .unwrap();
    // Crossing times by linear interpolation at the zero of a sine (curvature-free there):
    // frequency to 1e-7 (observed 6e-9); amplitude from the trapezoid Fourier, 1e-5 (9e-7).
    assert!(rel(fit.frequency_hz, f) < 1e-7, "{}", fit.frequency_hz);
    assert!(
        rel(fit.amplitude_deg, a_deg) < 1e-5,
        "{}",
        fit.amplitude_deg
    );
    let c = &fit.coefficients["CL"];
    // Least squares: limited by the 4th-order rate, (ωh)⁴/30 ≈ 1.5e-7 with ωh = 2π/137.3 (observed 1.5e-7 on the
    // out-of-phase term, 1e-15 in phase).
    assert!(rel(c.in_phase, 0.08) < 1e-6, "{}", c.in_phase);
    assert!(rel(c.out_of_phase, 0.004) < 1e-6, "{}", c.out_of_phase);
    // Fourier: window ends between samples, trapezoid O(h²): 2e-5 relative (observed 2e-6).
    assert!(
        rel(c.fourier_in_phase, 0.08) < 2e-5,
        "{}",
        c.fourier_in_phase
    );
    assert!(
        rel(c.fourier_out_of_phase, 0.004) < 2e-5,
        "{}",
        c.fourier_out_of_phase
    );
    assert_eq!(fit.cycles_used, 3);
}

/// White noise σ = 2e-3 on Cm over 10 cycles: the estimate is within 4 standard errors and the
/// standard error matches the textbook σ/√(Σx²) = σ/(A√(N/2)) within 15 %.
#[test]
fn noisy_record_within_standard_errors() {
    let (f, a_deg) = (2.0, 3.0);
    let w = 2.0 * PI * f;
    let spc = 100;
    let t = times(spc * 10, 1.0 / (spc as f64 * f), 0.0);
    let sigma = 2e-3;
    let mut rng = Rng::new(42);
    let cm: Vec<f64> = t
        .iter()
        .map(|&x| {
            let th = a_deg * (w * x).sin();
            let thd = a_deg * w * (w * x).cos();
            -0.05 * th - 0.002 * thd + sigma * rng.normal()
        })
        .collect();
    let rec = record(&t, prescribed(a_deg, f), &[("Cm", &cm)]);
    let fit = fit_forced(
        &rec,
        &opts(Axis::Pitch, AngleUnit::Deg, CycleSelection::All),
    )
    .unwrap();
    let c = &fit.coefficients["Cm"];
    let n = (spc * 9) as f64; // nine complete cycles in [0, 10/f − h]
    assert_eq!(fit.cycles_used, 9);
    let se_a = sigma / (a_deg * (n / 2.0).sqrt());
    let se_b = sigma / (a_deg * w * (n / 2.0).sqrt());
    assert!(
        rel(c.stderr_in_phase, se_a) < 0.15,
        "{} {se_a}",
        c.stderr_in_phase
    );
    assert!(rel(c.stderr_out_of_phase, se_b) < 0.15);
    assert!((c.in_phase + 0.05).abs() < 4.0 * c.stderr_in_phase);
    assert!((c.out_of_phase + 0.002).abs() < 4.0 * c.stderr_out_of_phase);
    // Residual RMS estimates σ (10 % for 900 samples).
    assert!(rel(c.residual_rms, sigma) < 0.1);
    // LS and the trapezoidal Fourier integrals differ only by the two half-weighted window-end
    // samples, O(σ/N) against a standard error O(σ/√N): agreement within 0.2 standard errors.
    assert!((c.in_phase - c.fourier_in_phase).abs() < 0.2 * c.stderr_in_phase);
    assert!((c.out_of_phase - c.fourier_out_of_phase).abs() < 0.2 * c.stderr_out_of_phase);
}

/// A start-up transient 0.05·e^(−t/τ)·sin(ωt + 1), τ = half a period: the last cycle is free of
/// it to e^(−14)·0.05, the early cycles are not. The per-cycle estimates show the convergence.
#[test]
fn start_up_transient_only_the_last_cycles_are_free_of() {
    let (f, a_deg) = (2.5, 5.0);
    let w = 2.0 * PI * f;
    let tau = 0.5 / f;
    let t = times(100 * 8 + 1, 1.0 / (100.0 * f), 0.0);
    let cn: Vec<f64> = t
        .iter()
        .map(|&x| {
            let psi = a_deg * (w * x).sin();
            let r = a_deg * w * (w * x).cos();
            -0.0259 * psi - 0.0128 * r + 0.05 * (-x / tau).exp() * (w * x + 1.0).sin()
        })
        .collect();
    let rec = record(&t, prescribed(a_deg, f), &[("Cn", &cn)]);
    let last = fit_forced(&rec, &opts(Axis::Yaw, AngleUnit::Deg, CycleSelection::Last)).unwrap();
    let c = &last.coefficients["Cn"];
    assert_eq!(c.in_phase_name, "Cn_psi");
    assert_eq!(c.out_of_phase_name, "Cn_r-Cn_betadot*cos(alpha0)");
    // Residual transient on cycle 8 is ≤ 0.05 e^(−14) ≈ 4e-8 against a·A ≈ 0.13: 1e-6 relative.
    assert!(rel(c.in_phase, -0.0259) < 1e-6, "{}", c.in_phase);
    assert!(rel(c.out_of_phase, -0.0128) < 1e-6, "{}", c.out_of_phase);
    // Using every cycle lets the transient in: visibly worse (> 1e-3 relative).
    let all = fit_forced(&rec, &opts(Axis::Yaw, AngleUnit::Deg, CycleSelection::All)).unwrap();
    let ca = &all.coefficients["Cn"];
    assert!(rel(ca.in_phase, -0.0259) > 1e-3, "{}", ca.in_phase);
    // Per-cycle errors decrease cycle by cycle (by e^(−2) each).
    let errs: Vec<f64> = c
        .per_cycle
        .iter()
        .map(|p| rel(p.in_phase, -0.0259))
        .collect();
    assert_eq!(errs.len(), 8);
    for k in 1..6 {
        assert!(errs[k] < errs[k - 1], "{errs:?}");
    }
    assert!(c.per_cycle.last().unwrap().used && !c.per_cycle[0].used);
}

/// Cubic stiffness and a second harmonic: C = aθ + bθ̇ + c₃θ³ + h₂ sin 2ωt (θ in rad). Over whole
/// cycles θ³ = A³(3 sin ωt − sin 3ωt)/4, so both estimators give the describing-function
/// derivative a + ¾c₃A², the third harmonic has amplitude c₃A³/4, and the second h₂.
#[test]
fn cubic_nonlinearity_and_higher_harmonics() {
    let (f, a) = (1.0, 10f64.to_radians());
    let w = 2.0 * PI * f;
    let (ka, kb, c3, h2) = (-1.2, -8.0, -3.0, 0.004);
    let t = times(256 * 3, 1.0 / (256.0 * f), 0.0);
    let cm: Vec<f64> = t
        .iter()
        .map(|&x| {
            let th = a * (w * x).sin();
            let q = a * w * (w * x).cos();
            ka * th + kb * q + c3 * th.powi(3) + h2 * (2.0 * w * x).sin()
        })
        .collect();
    let rec = record(
        &t,
        Motion::Prescribed(PrescribedMotion {
            amplitude: a,
            frequency_hz: f,
            phase: 0.0,
        }),
        &[("Cm", &cm)],
    );
    let fit = fit_forced(
        &rec,
        &opts(Axis::Pitch, AngleUnit::Rad, CycleSelection::LastN(2)),
    )
    .unwrap();
    let c = &fit.coefficients["Cm"];
    let eff = ka + 0.75 * c3 * a * a;
    // Aligned grid, 256 samples per cycle: exact to rounding.
    assert!(rel(c.in_phase, eff) < 1e-10, "{} {eff}", c.in_phase);
    assert!(rel(c.fourier_in_phase, eff) < 1e-10);
    assert!(rel(c.out_of_phase, kb) < 1e-10 && rel(c.fourier_out_of_phase, kb) < 1e-10);
    let h = &c.harmonic_amplitudes;
    assert!(rel(h[2], c3.abs() * a.powi(3) / 4.0) < 1e-9, "{h:?}");
    assert!(rel(h[1], h2) < 1e-9 && h[3] < 1e-12 && h[4] < 1e-12);
    let expected_ratio = (h2 * h2 + (c3 * a.powi(3) / 4.0).powi(2)).sqrt() / h[0];
    assert!(rel(c.higher_harmonic_ratio.unwrap(), expected_ratio) < 1e-9);
    // The linear model cannot explain the harmonics: R² < 1, residual RMS = their RMS.
    let harm_rms = ((h2 * h2 + (c3 * a.powi(3) / 4.0).powi(2)) / 2.0).sqrt();
    assert!(rel(c.residual_rms, harm_rms) < 1e-9 && c.r_squared < 1.0);
}

/// Roll and yaw at α0 = 10°: Cl_phi = Cl_beta sin α0 and Cn_psi = −Cn_beta cos α0 (Bottigliero et al. 2025 eq. 1),
/// so the derived Cl_beta and Cn_beta are recovered.
#[test]
fn alpha0_derives_beta_derivatives() {
    let (f, a_deg, alpha0) = (2.5, 5.0, 10f64.to_radians());
    let w = 2.0 * PI * f;
    let t = times(100 * 3, 1.0 / (100.0 * f), 0.0);
    let (cl_beta, cn_beta) = (-0.0030, 0.0020); // per deg
    let cl: Vec<f64> = t
        .iter()
        .map(|&x| {
            cl_beta * alpha0.sin() * a_deg * (w * x).sin() + 0.0438 * a_deg * w * (w * x).cos()
        })
        .collect();
    let rec = record(&t, prescribed(a_deg, f), &[("Cl", &cl)]);
    let mut o = opts(Axis::Roll, AngleUnit::Deg, CycleSelection::Last);
    o.alpha0 = Some(alpha0);
    let fit = fit_forced(&rec, &o).unwrap();
    let c = &fit.coefficients["Cl"];
    assert_eq!(c.in_phase_name, "Cl_phi");
    assert_eq!(c.out_of_phase_name, "Cl_p+Cl_betadot*sin(alpha0)");
    assert!(rel(c.derived["Cl_beta"].value, cl_beta) < 1e-10);
    assert!(rel(c.out_of_phase, 0.0438) < 1e-10);

    let cn: Vec<f64> = t
        .iter()
        .map(|&x| {
            -cn_beta * alpha0.cos() * a_deg * (w * x).sin() - 0.0128 * a_deg * w * (w * x).cos()
        })
        .collect();
    let rec = record(&t, prescribed(a_deg, f), &[("Cn", &cn)]);
    o.axis = Axis::Yaw;
    let fit = fit_forced(&rec, &o).unwrap();
    assert!(rel(fit.coefficients["Cn"].derived["Cn_beta"].value, cn_beta) < 1e-10);
    assert_eq!(fit.alpha0_deg.map(|a| (a - 10.0).abs() < 1e-12), Some(true));
}

/// Radians with speed and span: out_of_phase is per rad of rb/2V and k = ωb/2V.
#[test]
fn nondimensional_rate_and_reduced_frequency() {
    let (f, a_deg, v, b) = (2.5, 5.0f64, 250.0, 58.8); // CRM span (Bottigliero et al. 2025 Table 3)
    let w = 2.0 * PI * f;
    let t = times(100 * 3, 1.0 / (100.0 * f), 0.0);
    let (cn_psi, cn_rhat) = (-1.4, -0.9); // per rad, per rad of rb/2V
    let cn: Vec<f64> = t
        .iter()
        .map(|&x| {
            let psi = a_deg.to_radians() * (w * x).sin();
            let r = a_deg.to_radians() * w * (w * x).cos();
            cn_psi * psi + cn_rhat * r * b / (2.0 * v)
        })
        .collect();
    let rec = record(&t, prescribed(a_deg, f), &[("Cn", &cn)]);
    let mut o = opts(Axis::Yaw, AngleUnit::Rad, CycleSelection::Last);
    o.reference = Some(ReferenceFlow {
        speed: v,
        length: b,
    });
    let fit: ForcedFit = fit_forced(&rec, &o).unwrap();
    let k = w * b / (2.0 * v);
    assert!(rel(fit.reduced_frequency.unwrap(), k) < 1e-14);
    let c = &fit.coefficients["Cn"];
    assert!(rel(c.in_phase, cn_psi) < 1e-10);
    assert!(rel(c.out_of_phase, cn_rhat) < 1e-10 && rel(c.fourier_out_of_phase, cn_rhat) < 1e-10);
    assert!(
        fit.units.out_of_phase.contains("rb/2V"),
        "{}",
        fit.units.out_of_phase
    );
}

/// Bad data gives a clear error, never a panic.
#[test]
fn bad_records_are_refused_plainly() {
    let f = 2.0;
    let w = 2.0 * PI * f;
    let o = opts(Axis::Pitch, AngleUnit::Deg, CycleSelection::Last);
    // Shorter than one cycle.
    let t = times(80, 1.0 / (100.0 * f), 0.0);
    let c: Vec<f64> = t.iter().map(|&x| (w * x).sin()).collect();
    let e = fit_forced(&record(&t, prescribed(5.0, f), &[("Cm", &c)]), &o).unwrap_err();
    assert!(
        e.to_string().contains("shorter than one complete cycle"),
        "{e}"
    );
    // Motion column shorter than one cycle.
    let th: Vec<f64> = t.iter().map(|&x| 0.1 * (w * x).sin()).collect();
    let rec = record(
        &t,
        Motion::Column {
            name: "theta".into(),
            angle: th,
        },
        &[("Cm", &c)],
    );
    let e = fit_forced(&rec, &o).unwrap_err();
    assert!(e.to_string().contains("fewer than one cycle"), "{e}");
    // Zero amplitude: a flag of 0 and a constant column.
    let t = times(400, 1.0 / (100.0 * f), 0.0);
    let c: Vec<f64> = t.iter().map(|&x| (w * x).sin()).collect();
    let e = fit_forced(&record(&t, prescribed(0.0, f), &[("Cm", &c)]), &o).unwrap_err();
    assert!(e.to_string().contains("amplitude must be positive"), "{e}");
    let rec = record(
        &t,
        Motion::Column {
            name: "theta".into(),
            angle: vec![0.05; 400],
        },
        &[("Cm", &c)],
    );
    let e = fit_forced(&rec, &o).unwrap_err();
    assert!(e.to_string().contains("zero amplitude"), "{e}");
    // Non-uniform and non-monotonic time.
    let mut tj = t.clone();
    for v in tj.iter_mut().skip(200) {
        *v += 0.003;
    }
    let e = fit_forced(&record(&tj, prescribed(5.0, f), &[("Cm", &c)]), &o).unwrap_err();
    assert!(e.to_string().contains("not uniformly sampled"), "{e}");
    let mut tb = t.clone();
    tb.swap(10, 11);
    let e = fit_forced(&record(&tb, prescribed(5.0, f), &[("Cm", &c)]), &o).unwrap_err();
    assert!(e.to_string().contains("increase strictly"), "{e}");
    // More cycles asked than available.
    let mut o3 = o.clone();
    o3.cycles = CycleSelection::LastN(9);
    let e = fit_forced(&record(&t, prescribed(5.0, f), &[("Cm", &c)]), &o3).unwrap_err();
    assert!(e.to_string().contains("only 3 complete"), "{e}");
}
