//! `dynstab fit` end to end: CSV files in, table/JSON out, errors for bad files.

use crate::fit_support;

use std::f64::consts::PI;
use std::path::Path;

use crate::cli_support;
use cli_support::{assert_success, dynstab, json};
use fit_support::{released, times, write_csv};

/// Runs and expects a plain error whose message contains every needle.
fn fails_with(args: &[&str], needles: &[&str]) {
    let out = dynstab().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "succeeded: {args:?}");
    assert!(
        err.starts_with("error: ") && !err.contains("panicked"),
        "{err}"
    );
    for n in needles {
        assert!(err.contains(n), "'{n}' not in: {err}");
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// A yaw record like Bottigliero et al. 2025 §4.2.3 (ψA = 5°, f = 2.5 Hz) with Bottigliero et al. 2025 Table 7 derivatives at α0 = 10°:
/// Cn_psi = −0.0259 /deg, Cn_r − Cn_betadot cos α0 = −0.0128 s/deg, Cl_psi = 0.0608 /deg,
/// Cl_r − Cl_betadot cos α0 = −0.0269 s/deg.
fn yaw_record(dir: &Path, with_column: bool) -> std::path::PathBuf {
    let (f, a) = (2.5, 5.0);
    let w = 2.0 * PI * f;
    let t = times(100 * 6, 1.0 / (100.0 * f), 0.0);
    let psi: Vec<f64> = t.iter().map(|&x| a * (w * x).sin()).collect();
    let r: Vec<f64> = t.iter().map(|&x| a * w * (w * x).cos()).collect();
    let cn: Vec<f64> = psi
        .iter()
        .zip(&r)
        .map(|(p, r)| -0.0259 * p - 0.0128 * r)
        .collect();
    let cl: Vec<f64> = psi
        .iter()
        .zip(&r)
        .map(|(p, r)| 0.0608 * p - 0.0269 * r)
        .collect();
    if with_column {
        write_csv(
            dir,
            "yaw.csv",
            &["t", "psi", "Cn", "Cl"],
            &[&t, &psi, &cn, &cl],
        )
    } else {
        write_csv(
            dir,
            "yaw_noangle.csv",
            &["t", "Cn", "Cl", "alpha"],
            &[&t, &cn, &cl, &r],
        )
    }
}

#[test]
fn forced_json_reproduces_001_table7_units_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let p = yaw_record(dir.path(), false);
    let svg = dir.path().join("loops.svg");
    let v = json(&[
        "fit",
        "forced",
        p.to_str().unwrap(),
        "--axis",
        "yaw",
        "--amplitude",
        "5",
        "--frequency",
        "2.5",
        "--alpha0",
        "10",
        "--units",
        "deg",
        "--cycles",
        "2",
        "--json",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    for key in [
        "axis",
        "alpha0_deg",
        "frequency_hz",
        "amplitude_deg",
        "reduced_frequency",
        "cycles_used",
        "units",
        "coefficients",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["axis"], "yaw");
    assert_eq!(v["cycles_used"], 2);
    assert_eq!(v["units"]["in_phase"], "1/deg");
    assert_eq!(v["units"]["out_of_phase"], "s/deg");
    let cn = &v["coefficients"]["Cn"];
    assert_eq!(cn["in_phase_name"], "Cn_psi");
    assert_eq!(cn["out_of_phase_name"], "Cn_r-Cn_betadot*cos(alpha0)");
    // The CSV keeps 15 significant digits: 1e-10 relative.
    assert!(rel(cn["in_phase"].as_f64().unwrap(), -0.0259) < 1e-10);
    assert!(rel(cn["out_of_phase"].as_f64().unwrap(), -0.0128) < 1e-10);
    // Cn_beta = −Cn_psi / cos α0.
    let cnb = cn["derived"]["Cn_beta"]["value"].as_f64().unwrap();
    assert!(rel(cnb, 0.0259 / 10f64.to_radians().cos()) < 1e-10);
    let cl = &v["coefficients"]["Cl"];
    assert!(rel(cl["in_phase"].as_f64().unwrap(), 0.0608) < 1e-10);
    assert!(rel(cl["out_of_phase"].as_f64().unwrap(), -0.0269) < 1e-10);
    for k in [
        "C0",
        "stderr_in_phase",
        "stderr_out_of_phase",
        "r_squared",
        "per_cycle",
    ] {
        assert!(cl.get(k).is_some(), "missing {k}");
    }
    assert_eq!(cl["per_cycle"].as_array().unwrap().len(), 5);
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    assert!(svg_text.contains("<svg") && svg_text.contains("Cn"));

    // The table output names the derivatives and the units; the ignored column is noted.
    let out = dynstab()
        .args([
            "fit",
            "forced",
            p.to_str().unwrap(),
            "--axis",
            "yaw",
            "--amplitude",
            "5",
        ])
        .args(["--frequency", "2.5", "--units", "deg"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("Cn_psi") && text.contains("s/deg"), "{text}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("alpha"));
}

#[test]
fn forced_radians_with_speed_is_nondimensional() {
    let dir = tempfile::tempdir().unwrap();
    let p = yaw_record(dir.path(), true);
    let v = json(&[
        "fit",
        "forced",
        p.to_str().unwrap(),
        "--axis",
        "yaw",
        "--units",
        "rad",
        "--speed",
        "250",
        "--span",
        "58.8",
        "--cycles",
        "all",
        "--json",
    ]);
    let w = 2.0 * PI * 2.5;
    let k = w * 58.8 / 500.0;
    assert!(rel(v["reduced_frequency"].as_f64().unwrap(), k) < 1e-6);
    // Per deg/s → per rad of rb/2V: × (180/π)·(2V/b). Measured motion column: rate by finite
    // differences (1e-6) and crossings frequency.
    let expected = -0.0128 * 180.0 / PI * 500.0 / 58.8;
    let got = v["coefficients"]["Cn"]["out_of_phase"].as_f64().unwrap();
    assert!(rel(got, expected) < 1e-5, "{got} {expected}");
    assert!(
        v["units"]["out_of_phase"]
            .as_str()
            .unwrap()
            .contains("rb/2V")
    );
}

#[test]
fn free_and_static_end_to_end_with_amplification_factor() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let t = times(3000, 0.005, 0.0);
    let (inertia, area, span, speed, rho) = (0.5, 0.3, 1.2, 20.0, 1.2);
    // Wind-off ζ = 0.01, ωn = 9; wind-on ζ = 0.05, ωn = 10 (angles in degrees in the files).
    let off = released(0.01, 9.0, 6.0, 0.5, &t);
    let on = released(0.05, 10.0, 6.0, 0.5, &t);
    let f_off = write_csv(d, "off.csv", &["t", "psi"], &[&t, &off]);
    let f_on = write_csv(d, "on.csv", &["t", "psi"], &[&t, &on]);
    let out = dynstab()
        .args([
            "fit",
            "free",
            f_on.to_str().unwrap(),
            "--wind-off",
            f_off.to_str().unwrap(),
        ])
        .args([
            "--inertia",
            "0.5",
            "--speed",
            "20",
            "--density",
            "1.2",
            "--area",
            "0.3",
        ])
        .args(["--span", "1.2", "--json"])
        .output()
        .unwrap();
    assert_success(&out);
    let free_json = d.join("free.json");
    std::fs::write(&free_json, &out.stdout).unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for side in ["wind_off", "wind_on"] {
        for k in [
            "frequency_hz",
            "damped_frequency_rad_s",
            "natural_frequency_rad_s",
            "damping_ratio",
            "amplitude_deg",
            "fit_rms_deg",
        ] {
            assert!(v[side].get(k).is_some(), "missing {side}.{k}");
        }
    }
    for k in [
        "frequency_ratio",
        "aerodynamic_stiffness_Nm_per_rad",
        "aerodynamic_damping_Nms_per_rad",
        "Cn_beta",
        "Cn_r",
        "reduced_frequency",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    // N_β = I(ωn_on² − ωn_off²), N_r = −I(2ζ_on ωn_on − 2ζ_off ωn_off): exact inputs, 1e-8.
    let nb = inertia * (100.0 - 81.0);
    let nr = -inertia * (2.0 * 0.05 * 10.0 - 2.0 * 0.01 * 9.0);
    let q = 0.5 * rho * speed * speed;
    let cnb = nb / (q * area * span);
    let cnr = nr * 2.0 * speed / (q * area * span * span);
    assert!(rel(v["aerodynamic_stiffness_Nm_per_rad"].as_f64().unwrap(), nb) < 1e-8);
    assert!(rel(v["aerodynamic_damping_Nms_per_rad"].as_f64().unwrap(), nr) < 1e-8);
    assert!(rel(v["Cn_beta"].as_f64().unwrap(), cnb) < 1e-8);
    assert!(rel(v["Cn_r"].as_f64().unwrap(), cnr) < 1e-8);
    assert!(rel(v["wind_on"]["damping_ratio"].as_f64().unwrap(), 0.05) < 1e-8);

    // Static yaw sweep with a slope of −0.0015 /deg in the linear region: AF from the JSON.
    let a: Vec<f64> = (-5..=5).map(|k| 5.0 * k as f64).collect();
    let cn: Vec<f64> = a
        .iter()
        .map(|&x: &f64| {
            (x.abs().min(10.0) * -0.0015 + (x.abs() - 10.0).max(0.0) * -0.0003) * x.signum()
        })
        .collect();
    let sweep = write_csv(d, "sweep.csv", &["psi", "Cn"], &[&a, &cn]);
    let s = json(&[
        "fit",
        "static",
        sweep.to_str().unwrap(),
        "--angle",
        "psi",
        "--dynamic-json",
        free_json.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(s["angle"], "psi");
    let c = &s["coefficients"]["Cn"];
    assert_eq!(c["linear_limit_deg"], 10.0);
    for k in [
        "slope_per_deg",
        "slope_per_rad",
        "stderr_slope_per_deg",
        "intercept",
        "r_squared",
        "large_amplitude_slope_per_deg",
    ] {
        assert!(c.get(k).is_some(), "missing {k}");
    }
    let static_cnb = 0.0015 * 180.0 / PI;
    assert!(
        rel(
            s["amplification_factor"].as_f64().unwrap(),
            cnb / static_cnb
        ) < 1e-8
    );
    let out = dynstab()
        .args(["fit", "static", sweep.to_str().unwrap(), "--angle", "psi"])
        .args(["--dynamic-cn-beta", "0.2"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("amplification factor"), "{text}");
}

#[test]
fn bad_files_give_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let w = |name: &str, text: &str| {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let flags = ["--axis", "pitch", "--amplitude", "5", "--frequency", "1"];
    let run = |file: &str, extra: &[&str], needles: &[&str]| {
        let mut args = vec!["fit", "forced", file];
        args.extend_from_slice(extra);
        fails_with(&args, needles);
    };
    // NaN: file, line and column named.
    let nan = w("nan.csv", "t,Cm\n0,0.1\n0.01,NaN\n0.02,0.3\n");
    run(&nan, &flags, &["nan.csv", "line 3", "'Cm'"]);
    // Missing time column (`time`, `Time` are aliases of t since the column map: docs/interop.md);
    // unknown coefficient (cq); the motion for another axis.
    let not = w("not.csv", "tau,Cm\n0,1\n1,2\n");
    run(&not, &flags, &["missing column", "'t'"]);
    let lower = w("lower.csv", "t,cq\n0,1\n1,2\n");
    run(&lower, &flags, &["no coefficient column", "case-sensitive"]);
    let phi = w("phi.csv", "t,phi,Cl\n0,0,1\n1,1,2\n");
    run(
        &phi,
        &["--axis", "pitch"],
        &["'theta'", "is the oscillation axis right?"],
    );
    // Shorter than one cycle, non-monotonic time, zero amplitude.
    let mut short = String::from("t,Cm\n");
    for i in 0..50 {
        short.push_str(&format!("{},{}\n", i as f64 * 0.01, (i as f64 * 0.1).sin()));
    }
    let short = w("short.csv", &short);
    run(&short, &flags, &["shorter than one complete cycle"]);
    let mut back = String::from("t,Cm\n");
    for i in 0..300 {
        let ti = if i == 100 { 0.985 } else { i as f64 * 0.01 };
        back.push_str(&format!("{ti},{}\n", (i as f64 * 0.1).sin()));
    }
    let back = w("back.csv", &back);
    run(&back, &flags, &["increase strictly", "data row 101"]);
    let mut long = String::from("t,Cm\n");
    for i in 0..300 {
        long.push_str(&format!("{},{}\n", i as f64 * 0.01, (i as f64 * 0.1).sin()));
    }
    let long = w("long.csv", &long);
    run(
        &long,
        &["--axis", "pitch", "--amplitude", "0", "--frequency", "1"],
        &["amplitude"],
    );
    run(
        &long,
        &["--axis", "pitch", "--amplitude", "5"],
        &["--frequency"],
    );
    run(
        &long,
        &["--axis", "pitch", "--frequency", "1"],
        &["--amplitude"],
    );
    run(
        &long,
        &flags
            .iter()
            .copied()
            .chain(["--cycles", "most"])
            .collect::<Vec<_>>(),
        &["cycle selection", "'most'"],
    );
    run(
        &long,
        &flags
            .iter()
            .copied()
            .chain(["--speed", "30"])
            .collect::<Vec<_>>(),
        &["--chord"],
    );
    // Free oscillation: overdamped wind-on record; missing psi column.
    let t = times(1000, 0.01, 0.0);
    let over: Vec<f64> = t
        .iter()
        .map(|&x| 5.0 * (-(x - 0.5).max(0.0) * 3.0).exp())
        .collect();
    let good = released(0.02, 6.0, 5.0, 0.5, &t);
    let over = write_csv(d, "over.csv", &["t", "psi"], &[&t, &over]);
    let good = write_csv(d, "good.csv", &["t", "psi"], &[&t, &good]);
    let g = good.to_str().unwrap();
    fails_with(
        &[
            "fit",
            "free",
            over.to_str().unwrap(),
            "--wind-off",
            g,
            "--inertia",
            "1",
        ],
        &["over.csv", "overdamped"],
    );
    let nopsi = w("nopsi.csv", "t,yaw\n0,1\n1,2\n");
    fails_with(
        &["fit", "free", &nopsi, "--wind-off", g, "--inertia", "1"],
        &["nopsi.csv", "'psi'"],
    );
    fails_with(
        &[
            "fit",
            "free",
            g,
            "--wind-off",
            g,
            "--inertia",
            "1",
            "--speed",
            "20",
        ],
        &["go together"],
    );
    fails_with(
        &["fit", "free", g, "--wind-off", g, "--inertia", "-1"],
        &["inertia must be positive"],
    );
    // Static: a JSON without Cn_beta.
    let js = w("bad.json", "{\"wind_on\": {}}");
    let sweep = w("sw.csv", "beta,Cn\n-5,-0.01\n0,0\n5,0.01\n");
    fails_with(
        &[
            "fit",
            "static",
            &sweep,
            "--angle",
            "beta",
            "--dynamic-json",
            &js,
        ],
        &["Cn_beta"],
    );
}
