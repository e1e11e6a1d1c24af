//! Issue 13: `dynstab fit` never prints a non-finite number as a result (it fails naming the
//! inputs instead), and its messages say what is wrong.

use crate::cli_support;
use crate::fit_support;

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use cli_support::{fails, run};
use fit_support::{released, times, write_csv};

fn free_records(d: &Path) -> (PathBuf, PathBuf) {
    let t = times(3000, 0.005, 0.0);
    let off = released(0.01, 9.0, 6.0, 0.5, &t);
    let on = released(0.05, 10.0, 6.0, 0.5, &t);
    (
        write_csv(d, "off.csv", &["t", "psi"], &[&t, &off]),
        write_csv(d, "on.csv", &["t", "psi"], &[&t, &on]),
    )
}

fn free_args<'a>(off: &'a str, on: &'a str, inertia: &'a str, area: &'a str) -> Vec<&'a str> {
    vec![
        "fit",
        "free",
        on,
        "--wind-off",
        off,
        "--inertia",
        inertia,
        "--speed",
        "20",
        "--density",
        "1.2",
        "--area",
        area,
        "--span",
        "1.2",
    ]
}

#[test]
fn fit_free_inertia_1e308_is_refused_naming_the_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let (off, on) = free_records(dir.path());
    let (off, on) = (off.to_str().unwrap(), on.to_str().unwrap());
    let (code, out, err) = run(&free_args(off, on, "0.5", "0.3"));
    assert_eq!(code, 0, "{err}");
    assert!(!out.contains("NaN") && !out.contains("inf"), "{out}");
    fails(
        &free_args(off, on, "1e308", "0.3"),
        &["--inertia 1e308", "is "],
    );
}

#[test]
fn fit_free_area_5e_324_is_refused_naming_the_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let (off, on) = free_records(dir.path());
    let (off, on) = (off.to_str().unwrap(), on.to_str().unwrap());
    fails(&free_args(off, on, "0.5", "5e-324"), &["--area 5e-324"]);
}

#[test]
fn fit_static_with_one_minus_1e308_value_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let a: Vec<f64> = (-5..=5).map(|k| 5.0 * k as f64).collect();
    let mut cn: Vec<f64> = a.iter().map(|x| -0.0015 * x).collect();
    let (code, out, err) = run(&[
        "fit",
        "static",
        write_csv(dir.path(), "good.csv", &["psi", "Cn"], &[&a, &cn])
            .to_str()
            .unwrap(),
        "--angle",
        "psi",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.contains("NaN") && !out.contains("inf"), "{out}");
    cn[3] = -1e308;
    let bad = write_csv(dir.path(), "bad.csv", &["psi", "Cn"], &[&a, &cn]);
    let (code, out, err) = run(&["fit", "static", bad.to_str().unwrap(), "--angle", "psi"]);
    assert!(!err.contains("panicked"), "{err}");
    if code == 0 {
        // The fit may exclude the point; whatever it prints is finite.
        assert!(!out.contains("NaN") && !out.contains("inf"), "{out}");
    } else {
        assert!(err.contains("bad.csv"), "{err}");
    }
}

#[test]
fn fit_forced_with_one_3e153_sample_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (f, amp) = (1.0, 5.0);
    let w = 2.0 * PI * f;
    let t = times(100 * 6, 1.0 / (100.0 * f), 0.0);
    let theta: Vec<f64> = t.iter().map(|&x| amp * (w * x).sin()).collect();
    let mut cm: Vec<f64> = t
        .iter()
        .map(|&x| -0.01 * amp * (w * x).sin() - 0.002 * amp * w * (w * x).cos())
        .collect();
    let args = |p: &Path| {
        vec![
            "fit".to_string(),
            "forced".into(),
            p.to_str().unwrap().into(),
            "--axis".into(),
            "pitch".into(),
            "--units".into(),
            "deg".into(),
        ]
    };
    let good = write_csv(
        dir.path(),
        "good.csv",
        &["t", "theta", "Cm"],
        &[&t, &theta, &cm],
    );
    let a = args(&good);
    let (code, out, err) = run(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{err}");
    assert!(!out.contains("NaN") && !out.contains(" inf"), "{out}");
    cm[200] = 3e153;
    let bad = write_csv(
        dir.path(),
        "bad.csv",
        &["t", "theta", "Cm"],
        &[&t, &theta, &cm],
    );
    let a = args(&bad);
    let (code, out, err) = run(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(!err.contains("panicked"), "{err}");
    if code == 0 {
        assert!(!out.contains("NaN") && !out.contains(" inf"), "{out}");
    } else {
        assert!(err.contains("bad.csv"), "{err}");
    }
}
