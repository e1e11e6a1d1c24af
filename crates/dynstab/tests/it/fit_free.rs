//! Free-oscillation (yaw rig, the V-tail UAV thesis (UTM)) estimation against exact and simulated records.

use crate::fit_support;

use dynstab::estimate::free::{PivotShiftInput, TunnelFlow, analyse_rig, fit_free_oscillation};
use fit_support::{Rng, released, times};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The exact solution of ψ̈ + 2ζωnψ̇ + ωn²ψ = 0 released from rest after a 1 s hold: ζ and ωn
/// to 1e-4 relative (the requirement; the fit actually reaches rounding level).
#[test]
fn exact_damped_solution_gives_zeta_and_omega_n() {
    let (zeta, wn) = (0.03, 2.0 * std::f64::consts::PI * 1.2);
    let t = times(2000, 0.01, 0.0);
    let psi = released(zeta, wn, 8f64.to_radians(), 1.0, &t);
    let f = fit_free_oscillation("exact", &t, &psi).unwrap();
    assert!(rel(f.damping_ratio, zeta) < 1e-4, "{f:?}");
    assert!(rel(f.natural_frequency_rad_s, wn) < 1e-4);
    assert!(rel(f.damping_ratio, zeta) < 1e-8 && rel(f.natural_frequency_rad_s, wn) < 1e-10);
    assert!(rel(f.damped_frequency_rad_s, wn * (1.0 - zeta * zeta).sqrt()) < 1e-10);
    // Released from rest: the envelope amplitude at release is ψ0/cos φ with tan φ = σ/ωd ...
    // here the fit starts a few samples after the release, so only check the order.
    assert!(f.amplitude > 7.0 && f.amplitude < 8.0, "{}", f.amplitude);
    assert!(f.release_time_s >= 1.0 && f.release_time_s < 1.2);
    // Log decrement from the half-cycle peaks (parabolic refinement, 83 samples per cycle):
    // ζ to 1 % — a cross-check, not the estimate.
    let zl = f.damping_ratio_log_decrement.unwrap();
    assert!(rel(zl, zeta) < 1e-2, "{zl}");
    assert!(f.offset.abs() < 1e-9 && f.fit_rms < 1e-9);
}

/// Offset (1.5°) and white noise of 0.3 %, 1 % and 3 % of the amplitude: errors stay small and
/// scale with the noise. Tolerances are proportional to the noise fraction and ≥ 3× the errors
/// observed with these seeds (ζ: 2e-4, 3e-3, 4e-3; ωn: 3e-5, 2e-5, 2e-6; offset: 3e-4°,
/// 2e-3°, 4e-3°).
#[test]
fn noise_and_offset_degrade_gracefully() {
    let (zeta, wn) = (0.04, 7.5);
    let t = times(2400, 0.005, 0.0);
    let a_deg = 10.0;
    let clean = released(zeta, wn, a_deg, 0.5, &t);
    let mut last = (0.0, 0.0);
    for (k, frac) in [0.003, 0.01, 0.03].into_iter().enumerate() {
        let mut rng = Rng::new(7 + k as u64);
        let psi: Vec<f64> = clean
            .iter()
            .map(|v| (v + 1.5 + frac * a_deg * rng.normal()).to_radians())
            .collect();
        let f = fit_free_oscillation("noisy", &t, &psi).unwrap();
        let ez = rel(f.damping_ratio, zeta);
        let ew = rel(f.natural_frequency_rad_s, wn);
        // ζ within 2·(noise fraction), ωn within 0.05·(noise fraction).
        assert!(ez < 2.0 * frac, "noise {frac}: zeta error {ez}");
        assert!(ew < 0.05 * frac, "noise {frac}: omega_n error {ew}");
        assert!((f.offset - 1.5).abs() < 0.1 * frac * a_deg, "{}", f.offset);
        // RMS residual measures the noise (±10 %).
        assert!(rel(f.fit_rms, frac * a_deg) < 0.1, "{}", f.fit_rms);
        last = (ez, ew);
    }
    assert!(last.0 > 0.0 && last.1 > 0.0);
}

/// Rig with spring k and bearing damping c, and an aerodynamic yaw moment from Cn_beta, Cn_r and
/// (about a shifted pivot) Cy_beta, Cy_r. Records are simulated by RK4 from the raw moment
/// equation — independent of the inversion formulas in the library.
struct Rig {
    inertia: f64,
    k: f64,
    c: f64,
}

struct Aero {
    cn_beta: f64,
    cn_r: f64,
    cy_beta: f64,
    cy_r: f64,
    flow: TunnelFlow,
}

/// ψ(t) (rad) of the rig released from `psi0` at t = 0.5 s, pivot `d` aft of the reference
/// point (the moment reference is ahead of the pivot by d); `aero` None for wind-off.
fn simulate(rig: &Rig, aero: Option<&Aero>, d: f64, psi0: f64, t: &[f64]) -> Vec<f64> {
    let accel = |psi: f64, r: f64| -> f64 {
        let mut n = -rig.k * psi - rig.c * r;
        if let Some(a) = aero {
            let f = a.flow;
            let q = f.dynamic_pressure();
            // The reference point moves sideways at r·d: β_ref = −ψ + r d/U.
            let beta = -psi + r * d / f.speed;
            let rhat = r * f.span / (2.0 * f.speed);
            let side = q * f.area * (a.cy_beta * beta + a.cy_r * rhat);
            let yaw_ref = q * f.area * f.span * (a.cn_beta * beta + a.cn_r * rhat);
            // Moment about the pivot: N_ref + d·Y.
            n += yaw_ref + d * side;
        }
        n / rig.inertia
    };
    let h = 1e-3;
    // Steps are counted in integers: accumulating `time += h` drifts by ~1e-11 s and would
    // eventually skip a step.
    let (mut psi, mut r, mut steps) = (psi0, 0.0, 0usize);
    let mut out = Vec::with_capacity(t.len());
    for &ti in t {
        if ti <= 0.5 {
            out.push(psi0);
            continue;
        }
        let target = ((ti - 0.5) / h).round() as usize;
        while steps < target {
            let (k1p, k1r) = (r, accel(psi, r));
            let (k2p, k2r) = (
                r + 0.5 * h * k1r,
                accel(psi + 0.5 * h * k1p, r + 0.5 * h * k1r),
            );
            let (k3p, k3r) = (
                r + 0.5 * h * k2r,
                accel(psi + 0.5 * h * k2p, r + 0.5 * h * k2r),
            );
            let (k4p, k4r) = (r + h * k3r, accel(psi + h * k3p, r + h * k3r));
            psi += h / 6.0 * (k1p + 2.0 * k2p + 2.0 * k3p + k4p);
            r += h / 6.0 * (k1r + 2.0 * k2r + 2.0 * k3r + k4r);
            steps += 1;
        }
        out.push(psi);
    }
    out
}

#[test]
fn wind_off_wind_on_model_and_pivot_shift_recover_derivatives() {
    let flow = TunnelFlow {
        speed: 20.0,
        density: 1.2,
        area: 0.3,
        span: 1.2,
    };
    let rig = Rig {
        inertia: 0.5,
        k: 40.0,
        c: 0.05,
    };
    let aero = Aero {
        cn_beta: 0.08,
        cn_r: -0.15,
        cy_beta: -0.5,
        cy_r: 0.3,
        flow,
    };
    let t = times(3000, 0.005, 0.0); // 200 Hz, 15 s
    let psi0 = 6f64.to_radians();
    let off = simulate(&rig, None, 0.0, psi0, &t);
    let on = simulate(&rig, Some(&aero), 0.0, psi0, &t);
    let (d, i2) = (0.2, 0.6);
    let rig2 = Rig { inertia: i2, ..rig };
    let on2 = simulate(&rig2, Some(&aero), d, psi0, &t);
    let f_off = fit_free_oscillation("off", &t, &off).unwrap();
    let f_on = fit_free_oscillation("on", &t, &on).unwrap();
    let f_on2 = fit_free_oscillation("on2", &t, &on2).unwrap();
    let r = analyse_rig(
        f_off,
        f_on,
        rig.inertia,
        Some(flow),
        Some(PivotShiftInput {
            wind_on: f_on2,
            inertia: i2,
            offset: d,
        }),
    )
    .unwrap();
    // RK4 at h = 1 ms (ωh ≈ 0.01) is accurate to ~1e-10, the fits to rounding; observed errors
    // are ~4e-10 (Cn) and ~9e-10 (Cy). Tolerances: rig constants 1e-6, Cn 1e-7, Cy 1e-6.
    assert!(rel(r.mechanical_stiffness_nm_per_rad, rig.k) < 1e-6);
    assert!(rel(r.mechanical_damping_nms_per_rad, rig.c) < 1e-6);
    let q = flow.dynamic_pressure();
    let nb = aero.cn_beta * q * flow.area * flow.span;
    assert!(rel(r.aerodynamic_stiffness_nm_per_rad, nb) < 1e-7);
    assert!(
        rel(r.cn_beta.unwrap(), aero.cn_beta) < 1e-7,
        "{:?}",
        r.cn_beta
    );
    assert!(rel(r.cn_r.unwrap(), aero.cn_r) < 1e-7, "{:?}", r.cn_r);
    let k = f_on.damped_frequency_rad_s * flow.span / (2.0 * flow.speed);
    assert!(rel(r.reduced_frequency.unwrap(), k) < 1e-14);
    assert!(rel(r.frequency_ratio, f_on.frequency_hz / f_off.frequency_hz) < 1e-14);
    let ps = r.pivot_shift.unwrap();
    // Differences of nearby numbers divided by d/b = 1/6.
    assert!(rel(ps.cy_beta, aero.cy_beta) < 1e-6, "{}", ps.cy_beta);
    assert!(rel(ps.cy_r, aero.cy_r) < 1e-6, "{}", ps.cy_r);
}

#[test]
fn unsuitable_records_are_refused() {
    let t = times(1000, 0.01, 0.0);
    // Overdamped (ζ = 1.5): decays without oscillating.
    let wn: f64 = 5.0;
    let (s1, s2) = (
        -wn * (1.5 - (1.5f64 * 1.5 - 1.0).sqrt()),
        -wn * (1.5 + (1.5f64 * 1.5 - 1.0).sqrt()),
    );
    let over: Vec<f64> = t
        .iter()
        .map(|&x| {
            let tr = (x - 0.5).max(0.0);
            0.1 * (s2 * (s1 * tr).exp() - s1 * (s2 * tr).exp()) / (s2 - s1)
        })
        .collect();
    let e = fit_free_oscillation("over.csv", &t, &over)
        .unwrap_err()
        .to_string();
    assert!(e.contains("overdamped") && e.contains("over.csv"), "{e}");
    // Never released: constant.
    let e = fit_free_oscillation("flat.csv", &t, &[0.1; 1000])
        .unwrap_err()
        .to_string();
    assert!(e.contains("does not oscillate"), "{e}");
    // Shorter than one cycle (0.6 of a period after release).
    let psi = released(0.02, 2.0 * std::f64::consts::PI, 0.1, 0.2, &t[..80]);
    let e = fit_free_oscillation("short.csv", &t[..80], &psi)
        .unwrap_err()
        .to_string();
    assert!(e.contains("shorter than one cycle"), "{e}");
    // Random noise is not a damped sinusoid.
    let mut rng = Rng::new(3);
    let noise: Vec<f64> = t.iter().map(|_| rng.normal()).collect();
    assert!(fit_free_oscillation("noise.csv", &t, &noise).is_err());
    // Non-uniform time.
    let mut tj = t.clone();
    tj[500] += 0.004;
    let good = released(0.02, 6.0, 0.1, 0.5, &t);
    let e = fit_free_oscillation("gap.csv", &tj, &good)
        .unwrap_err()
        .to_string();
    assert!(e.contains("not uniformly sampled"), "{e}");
    // Rig model: zero inertia is impossible physics.
    let f = fit_free_oscillation("ok", &t, &good).unwrap();
    assert!(analyse_rig(f, f, 0.0, None, None).is_err());
}
