//! Issue 22, items 3, 8 and 12 (fit forced): a motion frequency beyond what the record resolves
//! and a negative ω of an SU2 configuration are refused by `prepare` before any per-cycle work;
//! a coefficient with no first harmonic is fitted (≈ 0 first-harmonic derivatives, a note)
//! instead of failing the whole record; flags that would be ignored are errors.

use crate::fit_support;

use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use dynstab::commands::fit_forced::{FitForcedRequest, prepare, run};
use dynstab::estimate::forced::{Axis, MIN_SAMPLES_PER_PERIOD};
use fit_support::{Rng, times, write_csv};

/// Sampling step of the records, s: 2⁻⁷, exact in binary, so that 32 Hz is exactly 4 samples
/// per period.
const DT: f64 = 1.0 / 128.0;

/// A pitch record without a motion column: t and CL (the motion is prescribed by flags).
fn cl_record(dir: &Path) -> PathBuf {
    let t = times(641, DT, 0.0);
    let cl: Vec<f64> = t.iter().map(|x| 0.3 + 0.1 * (2.0 * PI * x).sin()).collect();
    write_csv(dir, "cl.csv", &["t", "CL"], &[&t, &cl])
}

fn request(data: &Path) -> FitForcedRequest {
    FitForcedRequest {
        data: data.to_path_buf().into(),
        axis: Some(Axis::Pitch),
        amplitude: Some(2.0),
        frequency: Some(1.0),
        ..FitForcedRequest::default()
    }
}

fn err(r: &FitForcedRequest) -> String {
    prepare(r).unwrap_err().to_string()
}

#[test]
fn a_frequency_beyond_four_samples_per_period_is_refused_promptly() {
    let dir = tempfile::tempdir().unwrap();
    let data = cl_record(dir.path());
    let start = Instant::now();
    let r = FitForcedRequest {
        frequency: Some(1e9),
        ..request(&data)
    };
    let msg = err(&r);
    // Before, --frequency 1e9 built 5·10⁹ cycle starts (hang, then abort).
    assert!(
        start.elapsed() < Duration::from_secs(10),
        "{:?}",
        start.elapsed()
    );
    for needle in [
        "--frequency 1000000000 Hz",
        "samples per period",
        "fewer than the 4",
        "at most 3.200000e1 Hz",
        "Nyquist limit is 6.400000e1 Hz",
    ] {
        assert!(msg.contains(needle), "'{needle}' not in: {msg}");
    }
    // run refuses it the same way, and the rule's edge: 4 samples per period pass, fewer not.
    assert_eq!(run(&r).unwrap_err().to_string(), msg);
    assert_eq!(MIN_SAMPLES_PER_PERIOD, 4.0);
    let at_edge = FitForcedRequest {
        frequency: Some(32.0),
        ..request(&data)
    };
    let p = prepare(&at_edge).unwrap();
    assert_eq!(p.dt, DT);
    assert_eq!(p.prescribed.unwrap().frequency_hz, 32.0);
    let beyond = FitForcedRequest {
        frequency: Some(32.5),
        ..request(&data)
    };
    assert!(
        err(&beyond).contains("3.938e0 samples per period"),
        "{}",
        err(&beyond)
    );
    // Zero, negative and non-finite frequencies are refused naming the flag.
    for f in [0.0, -5.0, f64::NAN, f64::INFINITY] {
        let r = FitForcedRequest {
            frequency: Some(f),
            ..request(&data)
        };
        let m = err(&r);
        assert!(
            m.contains("--frequency must be a positive finite number"),
            "{f}: {m}"
        );
    }
}

#[test]
fn a_motion_column_beyond_the_limit_is_refused_naming_the_column() {
    let dir = tempfile::tempdir().unwrap();
    let t = times(400, DT, 0.0);
    // Three samples per period: measurable crossings, but aliased.
    let theta: Vec<f64> = (0..t.len())
        .map(|i| 2.0 * (2.0 * PI * i as f64 / 3.0).sin())
        .collect();
    let cl: Vec<f64> = theta.iter().map(|th| 0.1 * th).collect();
    let data = write_csv(
        dir.path(),
        "col.csv",
        &["t", "theta", "CL"],
        &[&t, &theta, &cl],
    );
    let r = FitForcedRequest {
        data: data.into(),
        axis: Some(Axis::Pitch),
        ..FitForcedRequest::default()
    };
    let msg = run(&r).unwrap_err().to_string();
    assert!(
        msg.contains("the frequency of the motion column 'theta'")
            && msg.contains("3.000e0 samples per period"),
        "{msg}"
    );
    // --frequency on the same column is checked before the column is even read for cycles.
    let given = FitForcedRequest {
        frequency: Some(1e9),
        ..r
    };
    assert!(
        err(&given).contains("--frequency 1000000000 Hz"),
        "{}",
        err(&given)
    );
}

/// An SU2 v7 history of `n` time steps (3-D: CD, CL, CMy) and a pitching configuration with
/// `omega` (rad/s) about SU2's y axis.
fn su2_files(dir: &Path, n: usize, omega: &str) -> (PathBuf, PathBuf) {
    let mut h = String::from(
        "\"Time_Iter\",\"Outer_Iter\",\"Inner_Iter\",\"CD\",\"CL\",\"CMx\",\"CMy\",\"CMz\",\"Cur_Time\"\n",
    );
    for i in 0..n {
        let t = i as f64 * 0.001;
        let th = (2.0 * PI * 5.0 * t).sin();
        h.push_str(&format!(
            "{i}, 0, 0, 0.02, {:.9}, 0.0, {:.9}, 0.0, {t:.6}\n",
            0.3 + 0.1 * th,
            -0.01 - 0.02 * th
        ));
    }
    let cfg = format!(
        "MACH_NUMBER= 0.3\nAOA= 2.0\nREF_LENGTH= 1.0\nREF_AREA= 4.0\nTIME_DOMAIN= YES\n\
         TIME_STEP= 0.001\nGRID_MOVEMENT= RIGID_MOTION\nPITCHING_OMEGA= {omega}\n\
         PITCHING_AMPL= 0.0 2.0 0.0\nPITCHING_PHASE= 0.0 0.0 0.0\n"
    );
    let hp = dir.join("history.csv");
    let cp = dir.join("run.cfg");
    std::fs::write(&hp, h).unwrap();
    std::fs::write(&cp, cfg).unwrap();
    (hp, cp)
}

#[test]
fn an_su2_omega_beyond_the_record_or_negative_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    // The configuration's ω of 31.4 rad/s (5 Hz, 200 samples per period) fits.
    let (h, c) = su2_files(dir.path(), 1000, "0.0 31.41592653589793 0.0");
    let ok = FitForcedRequest {
        data: h.clone().into(),
        su2_config: Some(c),
        ..FitForcedRequest::default()
    };
    let fit = run(&ok).unwrap().document;
    assert!(
        (fit.frequency_hz - 5.0).abs() < 1e-9,
        "{}",
        fit.frequency_hz
    );
    // PITCHING_OMEGA= 1e9: refused promptly, naming the key.
    let (h, c) = su2_files(dir.path(), 1000, "0.0 1e9 0.0");
    let r = FitForcedRequest {
        data: h.into(),
        su2_config: Some(c),
        ..FitForcedRequest::default()
    };
    let start = Instant::now();
    let msg = err(&r);
    assert!(start.elapsed() < Duration::from_secs(10));
    assert!(
        msg.contains("the SU2 configuration's PITCHING_OMEGA")
            && msg.contains("samples per period"),
        "{msg}"
    );
    // A negative ω: an error naming the file, line and key.
    let (h, c) = su2_files(dir.path(), 1000, "0.0 -31.4 0.0");
    let r = FitForcedRequest {
        data: h.into(),
        su2_config: Some(c),
        ..FitForcedRequest::default()
    };
    let msg = err(&r);
    assert!(
        msg.contains("run.cfg, line 8")
            && msg.contains("PITCHING_OMEGA")
            && msg.contains("-31.4 rad/s: it must be positive"),
        "{msg}"
    );
}

/// CL = 0.3 + 4.5 θ + 0.8 θ̇ and CD = 0.02 + 0.6 θ² (θ rad, θ̇ rad/s) of a pitch oscillation
/// about 0°, A = 5°, f = 1 Hz: CD is pure second harmonic.
fn cl_cd_record(dir: &Path, noise: f64) -> PathBuf {
    let t = times(641, DT, 0.0);
    let (a, w) = (5f64.to_radians(), 2.0 * PI);
    let mut rng = Rng::new(22);
    let mut cl = Vec::new();
    let mut cd = Vec::new();
    for &x in &t {
        let (th, thd) = (a * (w * x).sin(), a * w * (w * x).cos());
        cl.push(0.3 + 4.5 * th + 0.8 * thd + noise * rng.normal());
        cd.push(0.02 + 0.6 * th * th + noise * rng.normal());
    }
    write_csv(dir, "clcd.csv", &["t", "CL", "CD"], &[&t, &cl, &cd])
}

#[test]
fn a_coefficient_with_no_first_harmonic_is_fitted_not_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let data = cl_cd_record(dir.path(), 0.0);
    let r = FitForcedRequest {
        amplitude: Some(5.0),
        cycles: "all".into(),
        ..request(&data)
    };
    // Before: "the result 'coefficients.CD.higher_harmonic_ratio' is inf" for the whole record.
    let outcome = run(&r).unwrap();
    let fit = &outcome.document;
    let cl = &fit.coefficients["CL"];
    assert!((cl.in_phase - 4.5).abs() < 1e-9, "{}", cl.in_phase);
    assert!((cl.out_of_phase - 0.8).abs() < 1e-9, "{}", cl.out_of_phase);
    assert!(cl.higher_harmonic_ratio.is_some_and(|h| h < 1e-9));
    let cd = &fit.coefficients["CD"];
    assert!(
        cd.in_phase.abs() < 1e-12 && cd.out_of_phase.abs() < 1e-12,
        "{cd:?}"
    );
    assert!(cd.fourier_in_phase.abs() < 1e-12 && cd.fourier_out_of_phase.abs() < 1e-12);
    assert!(cd.stderr_in_phase.is_finite() && cd.stderr_out_of_phase.is_finite());
    // The second harmonic is 0.6·A²/2 = 2.285e-3; no ratio to a fundamental of 0.
    assert!((cd.harmonic_amplitudes[1] - 0.3 * 5f64.to_radians().powi(2)).abs() < 1e-12);
    assert_eq!(cd.higher_harmonic_ratio, None);
    let json = serde_json::to_value(fit).unwrap();
    assert!(json["coefficients"]["CD"]["higher_harmonic_ratio"].is_null());
    let note = fit
        .notes
        .iter()
        .find(|n| n.starts_with("CD has no first harmonic"))
        .unwrap_or_else(|| panic!("no CD note in {:?}", fit.notes));
    assert!(
        note.contains("dominated by higher harmonics (harmonic 2"),
        "{note}"
    );
    assert!(
        !fit.notes.iter().any(|n| n.starts_with("CL ")),
        "{:?}",
        fit.notes
    );

    // With noise of σ 1e-4 the fundamental is noise: a finite ratio far above 1, the same
    // note, and first-harmonic derivatives within 4 standard errors of 0.
    let noisy = cl_cd_record(dir.path(), 1e-4);
    let fit = run(&FitForcedRequest {
        data: noisy.into(),
        ..r
    })
    .unwrap()
    .document;
    let cd = &fit.coefficients["CD"];
    assert!(cd.higher_harmonic_ratio.is_some_and(|h| h > 1.0), "{cd:?}");
    assert!(cd.in_phase.abs() < 4.0 * cd.stderr_in_phase, "{cd:?}");
    assert!(
        cd.out_of_phase.abs() < 4.0 * cd.stderr_out_of_phase,
        "{cd:?}"
    );
    assert!(
        fit.notes
            .iter()
            .any(|n| n.starts_with("CD has higher harmonics"))
    );
    let cl = &fit.coefficients["CL"];
    assert!((cl.in_phase - 4.5).abs() < 4.0 * cl.stderr_in_phase + 1e-9);
}

#[test]
fn flags_the_record_would_ignore_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let t = times(641, DT, 0.0);
    let theta: Vec<f64> = t.iter().map(|x| 2.0 * (2.0 * PI * x).sin()).collect();
    let cl: Vec<f64> = theta.iter().map(|th| 0.1 * th).collect();
    let col = write_csv(
        dir.path(),
        "col.csv",
        &["t", "theta", "CL"],
        &[&t, &theta, &cl],
    );
    let with_column = FitForcedRequest {
        data: col.into(),
        axis: Some(Axis::Pitch),
        ..FitForcedRequest::default()
    };
    assert!(run(&with_column).is_ok());
    // Before: a note "--amplitude/--phase ignored" and exit 0.
    let cases: Vec<(FitForcedRequest, &str)> = vec![
        (
            FitForcedRequest {
                amplitude: Some(3.0),
                ..with_column.clone()
            },
            "--amplitude prescribes a motion, but the motion is read from the file's 'theta' column",
        ),
        (
            FitForcedRequest {
                phase: 10.0,
                ..with_column.clone()
            },
            "--phase belongs to a prescribed motion",
        ),
        (
            FitForcedRequest {
                chord: Some(0.3),
                speed: Some(20.0),
                axis: Some(Axis::Roll),
                ..with_column.clone()
            },
            "--chord is the reference length of a pitch oscillation; --axis roll uses --span",
        ),
        (
            FitForcedRequest {
                span: Some(1.2),
                speed: Some(20.0),
                ..with_column.clone()
            },
            "--span is the reference length of a roll or yaw oscillation",
        ),
        (
            FitForcedRequest {
                su2_dim: Some(3),
                ..with_column.clone()
            },
            "--su2-dim is the dimension of an SU2 history",
        ),
        (
            FitForcedRequest {
                chord: Some(-1.0),
                ..with_column.clone()
            },
            "--chord must be a positive finite number, got -1",
        ),
    ];
    for (r, needle) in cases {
        let m = err(&r);
        assert!(m.contains(needle), "'{needle}' not in: {m}");
    }
}
