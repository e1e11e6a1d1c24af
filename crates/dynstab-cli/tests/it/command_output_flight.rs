//! The library's `CommandOutput` of `trim`, `modes`, `bode`, `dutch-roll`, `derivatives` and
//! `sweep` is what the CLI prints: for the same options, the binary's stdout is the outcome's
//! `text()`, its `--json` document the outcome's `json()`, and its stderr the outcome's
//! `notes()` and `warnings()` as `note:` and `warning:` lines. The Python package shows these
//! (`repr()`, `to_dict()`, `warnings.warn`), so a table or a line printed only by the CLI makes
//! one of these fail.

use crate::cli_support;

use cli_support::{repo, run};
use dynstab::commands::{self, CommandOutput, parse_request};
use serde_json::Value;

/// `examples/…` and `data/…` (crates/dynstab/tests/data/avl) as absolute paths, in a command
/// line and in a request alike (the tests run in parallel: none changes directory).
fn absolute(text: &str) -> String {
    let examples = repo().join("examples");
    let data = repo().join("crates/dynstab/tests/data/avl");
    text.replace("examples/", &format!("{}/", examples.to_str().unwrap()))
        .replace("data/", &format!("{}/", data.to_str().unwrap()))
}

/// Runs `dynstab ARGS` (paths made absolute); it must succeed. Returns (stdout, stderr).
fn cli(args: &[&str]) -> (String, String) {
    let args: Vec<String> = args.iter().map(|a| absolute(a)).collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{args:?}: {err}");
    (out, err)
}

/// A request from JSON, paths made absolute.
fn request<R: serde::Serialize + serde::de::DeserializeOwned>(json: &str) -> R {
    parse_request(&absolute(json)).unwrap_or_else(|e| panic!("{json}: {e}"))
}

/// The stderr the CLI writes for an outcome: its notes, then (without `--json`) its warnings.
fn diagnostics(outcome: &impl CommandOutput, with_warnings: bool) -> String {
    let mut s: String = outcome
        .notes()
        .iter()
        .map(|n| format!("note: {n}\n"))
        .collect();
    if with_warnings {
        for w in outcome.warnings() {
            s.push_str(&format!("warning: {w}\n"));
        }
    }
    s
}

/// Drops the wall-clock timings (the only values that differ between two runs): the
/// document's `timing_s`, the text's `time:` line.
fn without_timings(mut v: Value) -> Value {
    if let Some(o) = v.as_object_mut() {
        o.remove("timing_s");
    }
    v
}

fn text_without_timings(text: &str) -> String {
    text.lines()
        .filter(|l| !l.starts_with("time: influence "))
        .map(|l| format!("{l}\n"))
        .collect()
}

/// Asserts that `dynstab ARGS` prints `outcome.text()` (and its diagnostics on stderr) and
/// `dynstab ARGS --json` prints `outcome.json()` (and its notes alone).
fn assert_cli_prints(args: &[&str], outcome: &impl CommandOutput) {
    let (out, err) = cli(args);
    assert_eq!(
        text_without_timings(&out),
        text_without_timings(&outcome.text()),
        "{args:?}"
    );
    assert!(!out.is_empty(), "{args:?}");
    assert_eq!(err, diagnostics(outcome, true), "{args:?}");

    let mut json_args = args.to_vec();
    json_args.push("--json");
    let (out, err) = cli(&json_args);
    let printed: Value = serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}"));
    assert_eq!(
        without_timings(printed),
        without_timings(outcome.json().unwrap()),
        "{json_args:?}"
    );
    assert_eq!(err, diagnostics(outcome, false), "{json_args:?}");
}

#[test]
fn trim_straight_turning_and_with_a_throttle() {
    let cases = [
        (
            vec!["trim", "navion", "--gamma", "3", "--speed", "60"],
            r#"{"aircraft": "navion", "gamma": 3, "speed": 60}"#,
        ),
        (
            vec!["trim", "navion", "--bank", "30"],
            r#"{"aircraft": "navion", "bank": 30}"#,
        ),
        (
            vec!["trim", "navion", "--turn-rate", "5"],
            r#"{"aircraft": "navion", "turn_rate": 5}"#,
        ),
        (
            vec!["trim", "f16", "--xcg", "0.3", "--altitude", "1000"],
            r#"{"aircraft": "f16", "xcg": 0.3, "altitude": 1000}"#,
        ),
    ];
    for (args, json) in cases {
        let outcome = commands::trim::run(&request(json)).unwrap();
        assert_cli_prints(&args, &outcome);
    }
}

#[test]
fn modes_graded_ungraded_and_of_a_geometry() {
    let outcome = commands::modes::run(&request(
        r#"{"aircraft": "navion", "class": "IV", "category": "A"}"#,
    ))
    .unwrap();
    assert!(outcome.text().contains("MIL-F-8785C, class IV"));
    assert_cli_prints(
        &["modes", "navion", "--class", "IV", "--category", "A"],
        &outcome,
    );

    let outcome = commands::modes::run(&request(r#"{"aircraft": "f16"}"#)).unwrap();
    assert_cli_prints(&["modes", "f16"], &outcome);

    // A geometry: the build notes go to stderr.
    let outcome = commands::modes::run(&request(
        r#"{"aircraft": "examples/uav.avl", "mass": "examples/uav.mass", "speed": 18,
            "linearization": "avl"}"#,
    ))
    .unwrap();
    assert!(!outcome.notes().is_empty());
    assert_cli_prints(
        &[
            "modes",
            "examples/uav.avl",
            "--mass",
            "examples/uav.mass",
            "--speed",
            "18",
            "--linearization",
            "avl",
        ],
        &outcome,
    );
}

#[test]
fn bode_summary() {
    let outcome = commands::bode::run(&request(
        r#"{"aircraft": "seed2-fighter", "from": "rudder", "to": "beta", "points": 40,
            "w_min": 0.05}"#,
    ))
    .unwrap();
    assert_cli_prints(
        &[
            "bode",
            "seed2-fighter",
            "--from",
            "rudder",
            "--to",
            "beta",
            "--points",
            "40",
            "--w-min",
            "0.05",
        ],
        &outcome,
    );
    let outcome = commands::bode::run(&request(
        r#"{"aircraft": "navion", "from": "elevator", "to": "theta"}"#,
    ))
    .unwrap();
    assert_cli_prints(
        &["bode", "navion", "--from", "elevator", "--to", "theta"],
        &outcome,
    );
    // `--csv` prints the response instead of the summary: the CLI's own mode.
    let (out, _) = cli(&[
        "bode", "navion", "--from", "elevator", "--to", "theta", "--csv",
    ]);
    assert_ne!(out, outcome.text());
}

#[test]
fn dutch_roll_summary() {
    let outcome = commands::dutch_roll::run(&request(
        r#"{"aircraft": "navion", "crosswind": ["step:-5,1"], "gust": ["sine:1,0.4"],
            "rudder_deg": 1, "duration": 8}"#,
    ))
    .unwrap();
    assert_cli_prints(
        &[
            "dutch-roll",
            "navion",
            "--crosswind",
            "step:-5,1",
            "--gust",
            "sine:1,0.4",
            "--rudder-deg",
            "1",
            "--duration",
            "8",
        ],
        &outcome,
    );
    let outcome = commands::dutch_roll::run(&request(
        r#"{"aircraft": "seed2-fighter", "gust": ["dryden:1.5,533,7"], "duration": 10}"#,
    ))
    .unwrap();
    assert_cli_prints(
        &[
            "dutch-roll",
            "seed2-fighter",
            "--gust",
            "dryden:1.5,533,7",
            "--duration",
            "10",
        ],
        &outcome,
    );
}

#[test]
fn derivatives_plain_with_a_mass_file_beyond_small_angles_and_of_a_run_case() {
    let outcome = commands::derivatives::run(&request(
        r#"{"geometry": "uav-vtail47", "alpha": 2, "beta": -1, "mach": 0.1}"#,
    ))
    .unwrap();
    assert_cli_prints(
        &[
            "derivatives",
            "uav-vtail47",
            "--alpha",
            "2",
            "--beta",
            "-1",
            "--mach",
            "0.1",
        ],
        &outcome,
    );

    let outcome = commands::derivatives::run(&request(
        r#"{"geometry": "examples/uav.avl", "mass": "examples/uav.mass", "alpha": 3}"#,
    ))
    .unwrap();
    assert!(outcome.text().contains("note: moment reference point = CG"));
    assert_cli_prints(
        &[
            "derivatives",
            "examples/uav.avl",
            "--mass",
            "examples/uav.mass",
            "--alpha",
            "3",
        ],
        &outcome,
    );

    // Beyond the lattice's small angles: a validity warning on stderr.
    let outcome =
        commands::derivatives::run(&request(r#"{"geometry": "uav", "alpha": 18}"#)).unwrap();
    assert!(!outcome.warnings().is_empty());
    assert_cli_prints(&["derivatives", "uav", "--alpha", "18"], &outcome);

    // An AVL run case: the text says which case and what it solved.
    let outcome = commands::derivatives::run(&request(
        r#"{"geometry": "data/square.avl", "run": "data/square_trim.run", "case": 1}"#,
    ))
    .unwrap();
    assert!(
        outcome.text().contains("run case 1 ("),
        "{}",
        outcome.text()
    );
    assert_cli_prints(
        &[
            "derivatives",
            "data/square.avl",
            "--run",
            "data/square_trim.run",
            "--case",
            "1",
        ],
        &outcome,
    );
}

#[test]
fn sweep_table() {
    let outcome = commands::sweep::run(&request(
        r#"{"aircraft": "navion", "param": "Cm_alpha=-1.2,-0.6",
            "input": ["elevator:doublet:2:1"], "duration": 5, "trim": true}"#,
    ))
    .unwrap();
    assert_cli_prints(
        &[
            "sweep",
            "navion",
            "--param",
            "Cm_alpha=-1.2,-0.6",
            "--input",
            "elevator:doublet:2:1",
            "--duration",
            "5",
            "--trim",
        ],
        &outcome,
    );
    // The default 30 s runs, a value that diverges, and the notes on how the runs start.
    let outcome = commands::sweep::run(&request(
        r#"{"aircraft": "navion", "param": "Cm_alpha=-0.5,0.3", "input": ["elevator:pulse:1:1"]}"#,
    ))
    .unwrap();
    assert!(outcome.text().contains("(30 s runs)"));
    assert_cli_prints(
        &[
            "sweep",
            "navion",
            "--param",
            "Cm_alpha=-0.5,0.3",
            "--input",
            "elevator:pulse:1:1",
        ],
        &outcome,
    );
}
