//! Issue 22 (items 15, 16, 17, 20, 10): `simulate` from trim by default and through a departure,
//! `sweep` by eigenvalues, `trim` refusing an impossible elevator — from the command line, with
//! exit status, texts and files.

use crate::cli_support;

use cli_support::{dynstab, json};

/// (exit code, stdout + stderr): warnings may go to either (issue 22 item 19 moves them).
fn run_all(args: &[&str]) -> (i32, String) {
    let out = dynstab().args(args).output().unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    assert!(!text.contains("panicked"), "{text}");
    (out.status.code().unwrap_or(-1), text)
}

#[test]
fn the_readme_f16_doublet_flies_through_the_departure() {
    let (code, text) = run_all(&["simulate", "f16", "--input", "elevator:doublet:2:1"]);
    assert_eq!(code, 0, "{text}");
    assert!(
        text.contains("Simulated f16 for 20 s (2001 rows)"),
        "{text}"
    );
    assert!(text.contains("DEPARTURE at t = "), "{text}");
    assert!(
        text.contains("attitude: quaternion") && text.contains("trim: alpha"),
        "{text}"
    );
    let doc = json(&[
        "simulate",
        "f16",
        "--input",
        "elevator:doublet:2:1",
        "--json",
    ]);
    let t = doc["departure"]["time_s"].as_f64().unwrap();
    assert!(t > 1.0 && t < 6.0, "{doc}");
    assert!(doc["departure"]["criterion"].is_string());
    assert!(doc.get("stopped").is_none());
    assert_eq!(doc["start"], "trim");
    assert_eq!(doc["duration_s"], 20.0);
    // The deprecated --trim of the old README line changes nothing but adds a note.
    let out = dynstab()
        .args([
            "simulate",
            "f16",
            "--trim",
            "--input",
            "elevator:doublet:2:1",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap(),
        doc
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("--trim is deprecated"));
}

#[test]
fn euler_attitude_stops_at_the_singularity_with_a_flagged_result() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("f16.csv");
    let (code, text) = run_all(&[
        "simulate",
        "f16",
        "--input",
        "elevator:doublet:2:1",
        "--attitude",
        "euler",
        "-o",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{text}");
    assert!(
        text.contains("ended early") && text.contains("singular"),
        "{text}"
    );
    assert!(text.contains("the run ended at t = 5.38"), "{text}");
    // The history up to the stop is written: the last row is before 5.38 s.
    let rows = std::fs::read_to_string(&csv).unwrap();
    let last_t: f64 = rows
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(last_t < 5.38 && last_t > 5.3, "{last_t}");
}

#[test]
fn seed2_from_the_readme_starts_trimmed_and_no_trim_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("seed2.csv");
    let (code, text) = run_all(&[
        "simulate",
        "seed2-fighter",
        "--input",
        "elevator:3211:6:1",
        "--duration",
        "20",
        "--output-dt",
        "0.05",
        "-o",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("thrust 111509"), "{text}");
    assert!(text.contains("starting from the level trim"), "{text}");
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 402);

    let (code, text) = run_all(&["simulate", "seed2-fighter", "--no-trim", "--duration", "5"]);
    assert_eq!(code, 0, "{text}");
    assert!(!text.contains("trim:"), "{text}");
    assert!(
        text.contains("start: the aircraft file's [initial] state (no trim)"),
        "{text}"
    );

    // Contradicting flags: an error before anything is written.
    let out = dir.path().join("never.csv");
    let (code, text) = run_all(&[
        "simulate",
        "navion",
        "--trim",
        "--no-trim",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("--trim and --no-trim contradict"), "{text}");
    assert!(!out.exists());
    // A bad --output-dt is refused before the run, and the existing CSV is left whole.
    let (code, text) = run_all(&[
        "simulate",
        "navion",
        "--output-dt",
        "-1",
        "-o",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("--output-dt must be a positive"), "{text}");
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 402);
}

#[test]
fn sweep_classifies_by_eigenvalues_and_says_so() {
    let doc = json(&[
        "sweep",
        "navion",
        "--param",
        "Cm_alpha=-0.02,0.05",
        "--input",
        "elevator:doublet:2:1",
        "--json",
    ]);
    let runs = doc["runs"].as_array().unwrap();
    assert_eq!(runs[0]["basis"], "eigenvalues");
    assert_ne!(runs[0]["response"], "diverging", "{doc}");
    assert_eq!(runs[1]["response"], "diverging", "{doc}");
    let (code, text) = run_all(&[
        "sweep",
        "navion",
        "--param",
        "Cm_alpha=-0.02",
        "--input",
        "elevator:doublet:2:1",
    ]);
    assert_eq!(code, 0);
    assert!(
        text.contains("eigenvalues") && text.contains("by"),
        "{text}"
    );
}

#[test]
fn trim_refuses_an_impossible_elevator_and_warns_beyond_the_default_limit() {
    let (code, text) = run_all(&["trim", "navion", "--xcg", "-5"]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("elevator -137.92°") && text.contains("±45°"),
        "{text}"
    );
    assert!(text.contains("xcg = -5"), "{text}");
    let (code, text) = run_all(&["trim", "navion", "--xcg", "-0.8"]);
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("warning: the trim needs elevator"), "{text}");
    assert!(text.contains("beyond the ±25°"), "{text}");
    // simulate from that trim carries the same warning.
    let (code, text) = run_all(&["simulate", "navion", "--xcg", "-0.8", "--duration", "1"]);
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("beyond the ±25°"), "{text}");
    let (code, text) = run_all(&["simulate", "navion", "--xcg", "-5", "--duration", "1"]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("±45°"), "{text}");
}
