//! `fit forced`, `fit free`, `fit static` and `import vspaero` print what the library's
//! outcome shows (`CommandOutput`): stdout without `--json` is `text()`, with `--json` the
//! document is `json()`, and the `note:`/`warning:` lines are `notes()`/`warnings()`. The
//! Python package's `repr()` and `to_dict()` are those, so they are the CLI's output.

use crate::cli_support;

use cli_support::{path_str, repo, run};
use dynstab::commands::CommandOutput;
use dynstab::commands::fit_forced::{self, FitForcedRequest};
use dynstab::commands::fit_free::{self, FitFreeRequest};
use dynstab::commands::fit_static::{self, FitStaticRequest};
use dynstab::commands::import_vspaero::{self, ImportVspaeroOutcome, ImportVspaeroRequest};
use dynstab::commands::request_from_value;
use serde_json::{Value, json};

/// A file of the repository as an absolute path (the binary runs in the repository root, the
/// library in the test's directory).
fn file(path: &str) -> String {
    path_str(&repo().join(path)).to_string()
}

/// A request from JSON.
fn request<R: serde::Serialize + serde::de::DeserializeOwned>(v: Value) -> R {
    request_from_value(v).unwrap()
}

/// The stdout and stderr of a successful `dynstab ARGS`.
fn output(args: &[&str]) -> (String, String) {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    (out, err)
}

/// The `note:` and `warning:` lines the CLI writes for an outcome.
fn diagnostics(outcome: &impl CommandOutput) -> String {
    let notes = outcome.notes().into_iter().map(|n| format!("note: {n}\n"));
    let warnings = outcome
        .warnings()
        .into_iter()
        .map(|w| format!("warning: {w}\n"));
    notes.chain(warnings).collect()
}

/// Requires `args` (without `--json`) to print `outcome`'s text and diagnostics, and `args`
/// with `--json` its document.
fn same_output(args: &[&str], outcome: &impl CommandOutput) {
    let (out, err) = output(args);
    assert_eq!(out, outcome.text(), "{args:?}");
    assert_eq!(err, diagnostics(outcome), "{args:?}");
    let mut with_json = args.to_vec();
    with_json.push("--json");
    let (out, _) = output(&with_json);
    let document: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(document, outcome.json().unwrap(), "{with_json:?}");
}

#[test]
fn fit_forced_prints_the_outcome() {
    let data = file("examples/data/forced-pitch.csv");
    let outcome = fit_forced::run(&request::<FitForcedRequest>(
        json!({"data": data, "axis": "pitch", "cycles": "all"}),
    ))
    .unwrap();
    same_output(
        &["fit", "forced", &data, "--axis", "pitch", "--cycles", "all"],
        &outcome,
    );
    // With a column map: echoed before the table, its notes in the document only.
    let mapped = fit_forced::run(&request::<FitForcedRequest>(
        json!({"data": data, "axis": "pitch", "column": ["Cm=Cm"], "speed": 20, "chord": 0.3}),
    ))
    .unwrap();
    assert!(mapped.text().starts_with("columns (dynstab = file):\n"));
    same_output(
        &[
            "fit", "forced", &data, "--axis", "pitch", "--column", "Cm=Cm", "--speed", "20",
            "--chord", "0.3",
        ],
        &mapped,
    );
}

#[test]
fn fit_free_prints_the_outcome() {
    let on = file("examples/data/free-wind-on.csv");
    let off = file("examples/data/free-wind-off.csv");
    let r = fit_free::run(&request::<FitFreeRequest>(json!({
        "wind_on": on, "wind_off": off, "inertia": 0.05,
        "speed": 15, "density": 1.225, "area": 0.48, "span": 2.0
    })))
    .unwrap();
    same_output(
        &[
            "fit",
            "free",
            &on,
            "--wind-off",
            &off,
            "--inertia",
            "0.05",
            "--speed",
            "15",
            "--density",
            "1.225",
            "--area",
            "0.48",
            "--span",
            "2.0",
        ],
        &r,
    );
    let rig = fit_free::run(&request::<FitFreeRequest>(
        json!({"wind_on": on, "wind_off": off, "inertia": 0.05}),
    ))
    .unwrap();
    same_output(
        &["fit", "free", &on, "--wind-off", &off, "--inertia", "0.05"],
        &rig,
    );
}

#[test]
fn fit_static_prints_the_outcome() {
    let sweep = file("examples/data/static-beta.csv");
    let fit = fit_static::run(&request::<FitStaticRequest>(
        json!({"sweep": sweep, "angle": "beta", "dynamic_cn_beta": 0.09}),
    ))
    .unwrap();
    same_output(
        &[
            "fit",
            "static",
            &sweep,
            "--angle",
            "beta",
            "--dynamic-cn-beta",
            "0.09",
        ],
        &fit,
    );
}

#[test]
fn import_vspaero_prints_the_outcome() {
    for name in ["PR6_001_DegenGeom.qstab", "G103A_DegenGeom.polar"] {
        let path = file(&format!("crates/dynstab/tests/data/interop/{name}"));
        let outcome =
            import_vspaero::run(&request::<ImportVspaeroRequest>(json!({"file": path}))).unwrap();
        same_output(&["import", "vspaero", &path], &outcome);
    }
    // A .stab: written to -o, the text names the file (no --json).
    let stab = file("crates/dynstab/tests/data/interop/PR6_001_DegenGeom.stab");
    let dir = tempfile::tempdir().unwrap();
    let toml = dir.path().join("pr6.toml");
    let outcome = import_vspaero::run(&request::<ImportVspaeroRequest>(json!({
        "file": stab, "case": 2, "mass_kg": 1.2, "ixx": 0.08, "iyy": 0.02, "izz": 0.1
    })))
    .unwrap();
    let (out, err) = output(&[
        "import",
        "vspaero",
        &stab,
        "-o",
        path_str(&toml),
        "--case",
        "2",
        "--mass-kg",
        "1.2",
        "--ixx",
        "0.08",
        "--iyy",
        "0.02",
        "--izz",
        "0.1",
    ]);
    let ImportVspaeroOutcome::Stab(s) = &outcome else {
        panic!("a .stab gives an aircraft");
    };
    assert_eq!(out, s.text_with_output(Some(&toml)));
    assert_eq!(err, diagnostics(&outcome));
    assert_eq!(std::fs::read_to_string(&toml).unwrap(), s.imported.toml);
}
