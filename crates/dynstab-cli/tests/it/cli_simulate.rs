//! The `simulate`, `trim`, `sweep` and `list` commands end to end, and their error messages.

use crate::cli_support;

use cli_support::{dynstab, json, repo};

fn stderr_of(args: &[&str]) -> String {
    let out = dynstab().args(args).output().unwrap();
    assert_eq!(out.status.code(), Some(1), "expected failure for {args:?}");
    String::from_utf8(out.stderr).unwrap()
}

const HEADER: &str = "t,u,v,w,p,q,r,phi,theta,psi,north,east,altitude,alpha,beta,airspeed,elevator,aileron,rudder,thrust";

#[test]
fn quick_start_writes_csv_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("seed2.csv");
    let svg = dir.path().join("seed2.svg");
    dynstab()
        .args([
            "simulate",
            "seed2-fighter",
            "--input",
            "elevator:3211:6:1",
            "--duration",
            "20",
        ])
        .arg("-o")
        .arg(&csv)
        .arg("--plot")
        .arg(&svg)
        .assert()
        .success();
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), HEADER);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(
        rows.len(),
        2001,
        "one row every 0.01 s from 0 to 20 s inclusive"
    );
    assert!((rows[2000][0] - 20.0).abs() < 1e-12);
    // Elevator column (total deflection, radians): the run starts from trim (issue 22), so the
    // trim elevator (6.807° for seed2) then +6° for 0–3 s, −6° for 3–5 s about it.
    let six = 6f64.to_radians();
    let trim = rows[800][16];
    assert!(
        (trim.to_degrees() - 6.8072).abs() < 1e-3,
        "{}",
        trim.to_degrees()
    );
    assert!(
        (rows[100][16] - trim - six).abs() < 1e-12 && (rows[400][16] - trim + six).abs() < 1e-12
    );
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
}

#[test]
fn trim_json_reports_tiny_residuals() {
    let out = dynstab()
        .args(["trim", "navion", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["max_residual"].as_f64().unwrap() < 1e-8);
    // Level flight: thrust equals drag (α ≈ 0 for the Navion's CL0 = 0.41).
    let drag = v["CD"].as_f64().unwrap() * 0.5 * 1.225055 * 53.6448f64.powi(2) * 17.094159;
    assert!((v["thrust_N"].as_f64().unwrap() - drag).abs() / drag < 1e-3);
}

#[test]
fn sweep_classifies_stable_and_unstable_derivatives() {
    let dir = tempfile::tempdir().unwrap();
    let plot = dir.path().join("sweep.svg");
    let out = dynstab()
        .args([
            "sweep",
            "navion",
            "--trim",
            "--param",
            "Cn_beta=0.071,-0.05",
            "--input",
            "rudder:doublet:2:0.5",
            "--duration",
            "60",
            "--json",
            "--plot",
        ])
        .arg(&plot)
        .output()
        .unwrap();
    assert!(
        std::fs::read_to_string(&plot)
            .unwrap()
            .contains("Cn_beta=-0.05")
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs[0]["response"], "converging");
    assert_eq!(
        runs[1]["response"], "diverging",
        "negative Cn_beta is directionally unstable"
    );
}

#[test]
fn list_names_the_builtins() {
    let out = dynstab().arg("list").output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("seed2-fighter") && text.contains("navion"));
}

fn aircraft_file(dir: &std::path::Path, edit: impl Fn(String) -> String) -> std::path::PathBuf {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/navion.toml"
    ))
    .unwrap();
    let path = dir.join("ac.toml");
    std::fs::write(&path, edit(text)).unwrap();
    path
}

#[test]
fn bad_inputs_give_clear_messages() {
    let dir = tempfile::tempdir().unwrap();
    let msg = stderr_of(&["simulate", "no-such-file.toml"]);
    assert!(
        msg.contains("no-such-file.toml") && msg.contains("neither a file nor a built-in"),
        "{msg}"
    );

    let p = aircraft_file(dir.path(), |t| t.replace("Cm_alpha", "Cm_alfa"));
    let msg = stderr_of(&["simulate", p.to_str().unwrap()]);
    assert!(msg.contains("Cm_alfa") && msg.contains("line"), "{msg}");

    let p = aircraft_file(dir.path(), |t| {
        t.replace("mass = 1247.38", "mass = -1247.38")
    });
    let msg = stderr_of(&["simulate", p.to_str().unwrap()]);
    assert!(msg.contains("mass") && msg.contains("positive"), "{msg}");

    let p = aircraft_file(dir.path(), |t| t.replace("Iyy = 4067.454", "Iyy = -1.0"));
    let msg = stderr_of(&["trim", p.to_str().unwrap()]);
    assert!(msg.contains("Iyy"), "{msg}");

    let p = aircraft_file(dir.path(), |t| t.replace("speed = 53.6448", "speed = 0.0"));
    let msg = stderr_of(&["simulate", p.to_str().unwrap()]);
    assert!(msg.contains("speed") && msg.contains("positive"), "{msg}");

    let msg = stderr_of(&["simulate", "navion", "--input", "flaperon:3211:6:1"]);
    assert!(msg.contains("unknown surface 'flaperon'"), "{msg}");

    let csv = dir.path().join("in.csv");
    std::fs::write(&csv, "t,elevator_deg\n0,0\n0.5,NaN\n1,0\n").unwrap();
    let msg = stderr_of(&["simulate", "navion", "--inputs-csv", csv.to_str().unwrap()]);
    assert!(
        msg.contains("in.csv") && msg.contains("line 3") && msg.contains("elevator_deg"),
        "{msg}"
    );

    let p = aircraft_file(dir.path(), |t| {
        t.replace("Cm_alpha = -0.683", "Cm_alpha = 2.0")
    });
    // Issue 22: the run ends early as a result (exit 0), with a warning naming the end.
    let out = dynstab()
        .args([
            "simulate",
            p.to_str().unwrap(),
            "--attitude",
            "quaternion",
            "--input",
            "elevator:pulse:1:0.5",
            "--duration",
            "60",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let all =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    assert!(
        all.contains("diverged") && all.contains("ended early"),
        "{all}"
    );

    let msg = stderr_of(&["simulate", "navion", "--duration", "1.005", "--dt", "0.01"]);
    assert!(msg.contains("whole number of dt"), "{msg}");
    // dt and duration are checked before anything samples the inputs at dt.
    let msg = stderr_of(&[
        "simulate",
        "navion",
        "--dt",
        "0",
        "--input",
        "elevator:step:1",
    ]);
    assert!(msg.contains("dt must be positive"), "{msg}");
    let msg = stderr_of(&["simulate", "navion", "--duration", "-1"]);
    assert!(msg.contains("duration must be positive"), "{msg}");
    let msg = stderr_of(&["simulate", "navion", "--duration", "1e9"]);
    assert!(
        msg.contains("needs about") && msg.contains("--max-memory"),
        "{msg}"
    );
    let msg = stderr_of(&["simulate", "navion", "--dof", "sideways"]);
    assert!(msg.contains("unknown dof"), "{msg}");
    let msg = stderr_of(&["trim", "navion", "--speed", "8"]);
    assert!(msg.contains("no trim"), "{msg}");
    let msg = stderr_of(&["sweep", "navion", "--param", "Cm_alfa=1,2"]);
    assert!(msg.contains("not an [aero] key"), "{msg}");
    let msg = stderr_of(&["simulate", "navion", "--plot", "x.jpg"]);
    assert!(msg.contains(".svg or .png"), "{msg}");
}

#[test]
fn scenario_file_drives_a_run() {
    let dir = tempfile::tempdir().unwrap();
    let scen = dir.path().join("case.toml");
    std::fs::write(
        &scen,
        "duration = 8.0\ndt = 0.02\ndof = \"lateral\"\n[[input]]\nsurface = \"aileron\"\nshape = \"3211\"\namplitude = 6.0\n",
    )
    .unwrap();
    let csv = dir.path().join("out.csv");
    dynstab()
        .args(["simulate", "seed2-fighter", "--scenario"])
        .arg(&scen)
        .arg("-o")
        .arg(&csv)
        .assert()
        .success();
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 1 + 401);
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "duration = 8.0\ndurration = 2\n").unwrap();
    let msg = stderr_of(&["simulate", "navion", "--scenario", bad.to_str().unwrap()]);
    assert!(
        msg.contains("bad.toml") && msg.contains("line 2") && msg.contains("durration"),
        "{msg}"
    );
}

#[test]
fn an_output_over_an_input_file_is_refused_and_the_input_is_kept() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("in.csv");
    let inputs = "t,elevator_deg\n0,0\n1,1\n2,0\n";
    std::fs::write(&csv, inputs).unwrap();
    let path = csv.to_str().unwrap();
    let run = [
        "simulate",
        "navion",
        "--inputs-csv",
        path,
        "--duration",
        "2",
        "-o",
    ];
    let msg = stderr_of(&[&run[..], &[path]].concat());
    assert!(msg.contains("also an input file"), "{msg}");
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), inputs);
    // A different output beside it is written, and no temporary file is left behind.
    let out = dir.path().join("out.csv");
    dynstab().args(run).arg(&out).assert().success();
    assert!(std::fs::read_to_string(&out).unwrap().starts_with(HEADER));
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

/// `sweep --param` reaches the sideslip-rate keys: Cn_betadot changes the rudder response,
/// and the run at Cn_betadot = 0 equals the Navion's own (which has no β̇ terms).
#[test]
fn sweep_reaches_the_sideslip_rate_terms() {
    let run = |param: &str| {
        json(&[
            "sweep",
            "navion",
            "--trim",
            "--param",
            param,
            "--input",
            "rudder:doublet:2:0.5",
            "--duration",
            "20",
            "--json",
        ])
    };
    let v = run("Cn_betadot=0,-0.5");
    let runs = v["runs"].as_array().unwrap();
    let beta = |r: &serde_json::Value| r["peak_beta_rad"].as_f64().unwrap();
    let (b0, b1) = (beta(&runs[0]), beta(&runs[1]));
    assert!(
        (b1 - b0).abs() > 1e-3 * b0,
        "Cn_betadot had no effect: {b0} vs {b1}"
    );
    // Cn_beta swept at its file value: no β̇ terms, the same peak as Cn_betadot = 0.
    let navion = std::fs::read_to_string(repo().join("examples/navion.toml")).unwrap();
    let cn_beta = navion
        .lines()
        .find_map(|l| {
            l.trim()
                .strip_prefix("Cn_beta =")
                .map(|v| v.trim().to_string())
        })
        .expect("navion.toml sets Cn_beta");
    let base = run(&format!("Cn_beta={cn_beta}"));
    let b = beta(&base["runs"][0]);
    assert!((b - b0).abs() <= 1e-12 * b0, "{b} vs {b0}");
}
