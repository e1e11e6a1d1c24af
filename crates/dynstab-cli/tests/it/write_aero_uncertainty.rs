//! `fit forced|free|static --write-aero OUT.toml --aircraft BASE` (and `oscillate
//! --write-aero`): the base aircraft written back with the fitted derivatives and their
//! least-squares standard errors in `[aero.uncertainty]` (docs/estimation.md, "Writing the
//! aircraft file"; docs/aircraft-format.md).

use std::path::Path;

use dynstab::aircraft::Aircraft;

use crate::cli_support::{self, assert_success, dynstab, json_of};

fn data(name: &str) -> String {
    cli_support::repo()
        .join("examples/data")
        .join(name)
        .display()
        .to_string()
}

/// `a` equals `b` to `tol` relative.
fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol * b.abs().max(1e-300),
        "{what}: {a} vs {b}"
    );
}

/// Runs `dynstab ARGS --json`, expecting success: the JSON document.
fn run_json(args: &[&str]) -> serde_json::Value {
    let out = dynstab().args(args).arg("--json").output().unwrap();
    assert_success(&out);
    json_of(&out)
}

/// Runs and expects a plain error containing every needle; nothing is written to `out`.
fn refused(args: &[&str], needles: &[&str], out: &Path) {
    let before = std::fs::read(out).ok();
    let o = dynstab().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "succeeded: {args:?}");
    assert!(
        err.starts_with("error: ") && !err.contains("panicked"),
        "{err}"
    );
    for n in needles {
        assert!(err.contains(n), "'{n}' not in: {err}");
    }
    assert_eq!(std::fs::read(out).ok(), before, "{} changed", out.display());
}

#[test]
fn fit_forced_writes_the_fitted_derivatives_and_their_standard_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.toml");
    let out_s = out.display().to_string();
    let record = data("forced-pitch.csv");
    let args = [
        "fit",
        "forced",
        &record,
        "--axis",
        "pitch",
        "--aircraft",
        "navion",
        "--write-aero",
        &out_s,
    ];
    let fit = run_json(&args);
    let written = Aircraft::load(&out).unwrap();
    let d = written.aero.linear().unwrap();
    let u = &written.uncertainty;
    let navion = Aircraft::load_named_or_file("navion").unwrap();
    let base = navion.aero.linear().unwrap();
    // Pitch about a mean in the tunnel: θ is α; the out-of-phase sum goes to C_q.
    for (c, alpha, q, alphadot) in [
        ("Cm", d.Cm_alpha, d.Cm_q, d.Cm_alphadot),
        ("CL", d.CL_alpha, d.CL_q, d.CL_alphadot),
    ] {
        let f = &fit["coefficients"][c];
        let v = |k: &str| f[k].as_f64().unwrap();
        close(alpha, v("in_phase"), 1e-12, &format!("{c}_alpha"));
        close(q, v("out_of_phase"), 1e-12, &format!("{c}_q"));
        close(
            u.sigma(&format!("{c}_alpha")),
            v("stderr_in_phase"),
            1e-12,
            c,
        );
        close(
            u.sigma(&format!("{c}_q")),
            v("stderr_out_of_phase"),
            1e-12,
            c,
        );
        assert_eq!(alphadot, 0.0, "{c}_alphadot is in the sum written to {c}_q");
        assert_eq!(u.sigma(&format!("{c}_alphadot")), 0.0);
    }
    // Exactly the four fitted σ, uncorrelated (the fit keeps no covariance), and the source.
    assert_eq!(u.standard_errors.len(), 4, "{u:?}");
    assert!(u.correlations.is_empty());
    let source = u.source.as_deref().unwrap();
    assert!(
        source.starts_with("fit forced: least-squares standard errors, ")
            && source.ends_with("forced-pitch.csv"),
        "{source}"
    );
    // The rest is the base's.
    assert_eq!((d.Cn_r, d.Cm_de, d.CD0), (base.Cn_r, base.Cm_de, base.CD0));
    assert_eq!(written.mass, navion.mass);
    // The record is Cm = 0.02 − 0.80 θ − 0.050 q (q in rad/s) plus noise of σ 0.002
    // (examples/data/generate.py): made nondimensional with the Navion's V0 and c, Cm_q =
    // −0.050 · 2V/c. Within four standard errors.
    let (v0, c) = (navion.condition.speed, navion.reference.chord);
    let truth = -0.050 * 2.0 * v0 / c;
    assert!(
        (d.Cm_q - truth).abs() < 4.0 * u.sigma("Cm_q"),
        "{} vs {truth}",
        d.Cm_q
    );
    assert!(
        (d.Cm_alpha + 0.80).abs() < 4.0 * u.sigma("Cm_alpha"),
        "{}",
        d.Cm_alpha
    );
    // The same as giving that flow explicitly.
    let explicit = run_json(&[
        "fit",
        "forced",
        &record,
        "--axis",
        "pitch",
        "--speed",
        &v0.to_string(),
        "--chord",
        &c.to_string(),
    ]);
    assert_eq!(explicit["coefficients"], fit["coefficients"]);
    // And `modes` reads the file.
    let modes = run_json(&["modes", &out_s]);
    assert!(modes.is_object());
}

#[test]
fn write_aero_refuses_an_input_as_output_and_a_model_without_derivative_keys() {
    let dir = tempfile::tempdir().unwrap();
    let record = data("forced-pitch.csv");
    // The base aircraft file itself, and the record, are never overwritten.
    let base = dir.path().join("base.toml");
    let navion = Aircraft::load_named_or_file("navion").unwrap();
    std::fs::write(&base, navion.to_toml_string().unwrap()).unwrap();
    let base_s = base.display().to_string();
    let fit = ["fit", "forced", &record, "--axis", "pitch", "--aircraft"];
    refused(
        &[&fit[..], &[&base_s, "--write-aero", &base_s]].concat(),
        &["base.toml"],
        &base,
    );
    refused(
        &[&fit[..], &["navion", "--write-aero", &record]].concat(),
        &["forced-pitch.csv"],
        Path::new(&record),
    );
    // A tabular model and the F-16's nonlinear one have no [aero] keys to write.
    let out = dir.path().join("out.toml");
    let out_s = out.display().to_string();
    let tabular = dir.path().join("tabular.toml");
    let text = navion.to_toml_string().unwrap();
    let aero_at = text.find("[aero]").unwrap();
    let tail_at = text[aero_at..].find("\n[flying_qualities]").unwrap() + aero_at;
    let table = "[aero]\nmodel = \"tabular\"\n[[aero.table]]\ncoefficient = \"CL\"\nvalues = 0.4\n";
    std::fs::write(
        &tabular,
        format!("{}{table}{}", &text[..aero_at], &text[tail_at..]),
    )
    .unwrap();
    let tabular_s = tabular.display().to_string();
    refused(
        &[&fit[..], &[&tabular_s, "--write-aero", &out_s]].concat(),
        &["tabular", "linear model"],
        &out,
    );
    refused(
        &[&fit[..], &["f16", "--write-aero", &out_s]].concat(),
        &["linear model"],
        &out,
    );
    assert!(!out.exists());
    // --write-aero writes per-rad derivatives.
    refused(
        &[
            &fit[..],
            &["navion", "--write-aero", &out_s, "--units", "deg"],
        ]
        .concat(),
        &["--units deg"],
        &out,
    );
}

#[test]
fn fit_static_writes_the_sideslip_slopes_and_their_standard_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.toml");
    let out_s = out.display().to_string();
    let sweep = data("static-beta.csv");
    let fit = run_json(&[
        "fit",
        "static",
        &sweep,
        "--angle",
        "beta",
        "--aircraft",
        "navion",
        "--write-aero",
        &out_s,
    ]);
    let written = Aircraft::load(&out).unwrap();
    let d = written.aero.linear().unwrap();
    let u = &written.uncertainty;
    for (c, value) in [("CY", d.CY_beta), ("Cl", d.Cl_beta), ("Cn", d.Cn_beta)] {
        let f = &fit["coefficients"][c];
        close(value, f["slope_per_rad"].as_f64().unwrap(), 1e-12, c);
        close(
            u.sigma(&format!("{c}_beta")),
            f["stderr_slope_per_rad"].as_f64().unwrap(),
            1e-12,
            c,
        );
    }
    assert_eq!(u.standard_errors.len(), 3, "{u:?}");
    assert!(u.source.as_deref().unwrap().starts_with("fit static: "));
    // examples/data/generate.py: Cn = 0.060 β (per rad) with noise of σ 1e-4, within four
    // standard errors; the other derivatives are the Navion's.
    assert!(
        (d.Cn_beta - 0.060).abs() < 4.0 * u.sigma("Cn_beta"),
        "{}",
        d.Cn_beta
    );
    let navion = Aircraft::load_named_or_file("navion").unwrap();
    assert_eq!(d.Cn_r, navion.aero.linear().unwrap().Cn_r);
    // The same sweep as a yaw angle ψ = −β: the same derivatives (β = −ψ).
    let psi = dir.path().join("static-psi.csv");
    let text = std::fs::read_to_string(&sweep).unwrap();
    let (header, rows) = text.split_once('\n').unwrap();
    let flipped: String = rows
        .lines()
        .map(|l| {
            let (b, rest) = l.split_once(',').unwrap();
            format!("{},{rest}\n", -b.parse::<f64>().unwrap())
        })
        .collect();
    std::fs::write(
        &psi,
        format!("{}\n{flipped}", header.replacen("beta", "psi", 1)),
    )
    .unwrap();
    let out2 = dir.path().join("out-psi.toml");
    let o = dynstab()
        .args([
            "fit",
            "static",
            &psi.display().to_string(),
            "--angle",
            "psi",
        ])
        .args([
            "--aircraft",
            "navion",
            "--write-aero",
            &out2.display().to_string(),
        ])
        .output()
        .unwrap();
    assert_success(&o);
    let yaw = Aircraft::load(&out2).unwrap();
    close(
        yaw.aero.linear().unwrap().Cn_beta,
        d.Cn_beta,
        1e-9,
        "Cn_beta from psi",
    );
    close(
        yaw.uncertainty.sigma("Cn_beta"),
        u.sigma("Cn_beta"),
        1e-9,
        "sigma from psi",
    );
}
