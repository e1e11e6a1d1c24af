//! CLI tests of `dynstab modes`, `dynstab bode` and `dynstab dutch-roll`.

use assert_cmd::Command;

fn dynstab() -> Command {
    Command::cargo_bin("dynstab").unwrap()
}

fn stdout(args: &[&str]) -> String {
    let out = dynstab().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn stderr_of_failure(args: &[&str]) -> String {
    let out = dynstab().args(args).output().unwrap();
    assert!(!out.status.success(), "{args:?} should fail");
    String::from_utf8(out.stderr).unwrap()
}

#[test]
fn modes_json_has_the_documented_keys_and_the_published_navion_dutch_roll() {
    let text = stdout(&["modes", "navion", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    for key in ["trim", "modes", "flying_qualities"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let modes = v["modes"].as_array().unwrap();
    let names: Vec<&str> = modes.iter().map(|m| m["name"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        ["short_period", "phugoid", "dutch_roll", "roll", "spiral"]
    );
    for m in modes {
        for key in [
            "eigenvalues",
            "natural_frequency_rad_s",
            "damping_ratio",
            "period_s",
            "time_constant_s",
        ] {
            assert!(m.get(key).is_some(), "{} lacks {key}", m["name"]);
        }
        assert!(m.get("time_to_half_s").is_some() ^ m.get("time_to_double_s").is_some());
    }
    let dr = &modes[2];
    // Nelson: ωn 2.385, ζ 0.204 (1 %).
    let wn = dr["natural_frequency_rad_s"].as_f64().unwrap();
    let z = dr["damping_ratio"].as_f64().unwrap();
    assert!((wn - 2.385).abs() / 2.385 < 0.01 && (z - 0.204).abs() / 0.204 < 0.01);
    let e = &dr["eigenvalues"][0];
    assert!(e[0].as_f64().unwrap() < 0.0 && e[1].as_f64().unwrap().abs() > 2.0);
    // Flying qualities from the file's class I / category B.
    let fq = &v["flying_qualities"];
    assert_eq!(fq["class"], "I");
    assert_eq!(fq["category"], "B");
    let sp = &fq["modes"][0];
    assert_eq!(sp["level"], 1);
    assert!(sp["criteria"][0]["limits"][0]["min"].as_f64().is_some());
    let check = v["linearization_check"]["jacobian_vs_textbook_max_relative_difference"]
        .as_f64()
        .unwrap();
    assert!(check < 1e-6);
}

#[test]
fn modes_flags_override_the_file_and_the_table_and_plot_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let plot = dir.path().join("s-plane.svg");
    let text = stdout(&[
        "modes",
        "seed2-fighter",
        "--class",
        "IV",
        "--category",
        "C",
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert!(text.contains("class IV, category C"), "{text}");
    assert!(text.contains("spiral") && text.contains("NO"), "{text}");
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.contains("<svg") && svg.contains("dutch_roll"));
    let e = stderr_of_failure(&["modes", "navion", "--class", "V"]);
    assert!(e.contains("invalid value 'V'"), "{e}");
}

#[test]
fn bode_csv_and_summary() {
    let csv = stdout(&[
        "bode", "navion", "--from", "rudder", "--to", "beta", "--csv", "--points", "50",
    ]);
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "omega_rad_s,magnitude,magnitude_db,phase_deg"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 50);
    for r in &rows {
        assert!((20.0 * r[1].log10() - r[2]).abs() < 1e-9);
    }
    let text = stdout(&["bode", "navion", "--from", "aileron", "--to", "phi"]);
    assert!(text.contains("poles:") && text.contains("zeros:") && text.contains("gain K"));
    let dir = tempfile::tempdir().unwrap();
    let plot = dir.path().join("bode.svg");
    let tr = dir.path().join("step.csv");
    stdout(&[
        "bode",
        "navion",
        "--from",
        "elevator",
        "--to",
        "alpha",
        "--plot",
        plot.to_str().unwrap(),
        "--time-response",
        tr.to_str().unwrap(),
    ]);
    assert!(std::fs::read_to_string(&plot).unwrap().contains("<svg"));
    let head = std::fs::read_to_string(&tr).unwrap();
    assert!(head.starts_with("t_s,step_alpha,impulse_alpha"));
}

#[test]
fn bode_bad_names_give_clear_errors() {
    let e = stderr_of_failure(&["bode", "navion", "--from", "rudder", "--to", "yaw"]);
    assert!(
        e.contains("unknown output 'yaw'") && e.contains("psi"),
        "{e}"
    );
    let e = stderr_of_failure(&["bode", "navion", "--from", "spoiler", "--to", "beta"]);
    assert!(e.contains("unknown input 'spoiler'"), "{e}");
    let e = stderr_of_failure(&["bode", "no-such-plane", "--from", "rudder", "--to", "beta"]);
    assert!(e.contains("neither a file nor a built-in"), "{e}");
}

#[test]
fn dutch_roll_reports_peaks_and_writes_plots() {
    let dir = tempfile::tempdir().unwrap();
    let plot = dir.path().join("dr.svg");
    let csv = dir.path().join("dr.csv");
    let text = stdout(&[
        "dutch-roll",
        "navion",
        "--crosswind",
        "pulse:-5,1,0.5",
        "--gust",
        "1-cos:2,1,4",
        "--duration",
        "20",
        "--json",
        "--plot",
        plot.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let peak = v["metrics"]["peak_sideslip_rad"].as_f64().unwrap();
    // Pulse of −5 m/s: the aerodynamic sideslip jumps to atan(5/U0) ≈ 0.0929 rad at its start.
    assert!((peak - (5.0f64 / 53.64).atan()).abs() < 1e-3, "{peak}");
    assert!(v["metrics"]["peak_yaw_rate_rad_s"].as_f64().unwrap() > 0.0);
    assert!(std::fs::read_to_string(&plot).unwrap().contains("<svg"));
    assert!(
        std::fs::read_to_string(&csv)
            .unwrap()
            .starts_with("t_s,beta_rad")
    );
    let text = stdout(&["dutch-roll", "navion", "--gust", "dryden:1.5,533,3"]);
    assert!(text.contains("peak sideslip"));
    let e = stderr_of_failure(&["dutch-roll", "navion", "--gust", "gusty:1"]);
    assert!(e.contains("unknown form 'gusty'"), "{e}");
}

#[test]
fn modes_reports_when_no_trim_exists() {
    // The Navion at 8 m/s would need α far beyond the linear range: no trim, no modes.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("slow.toml");
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/navion.toml"
    ))
    .unwrap()
    .replace("speed = 53.6448", "speed = 8.0");
    std::fs::write(&file, text).unwrap();
    let e = stderr_of_failure(&["modes", file.to_str().unwrap()]);
    assert!(e.contains("no trim"), "{e}");
}

#[test]
fn bode_json_agrees_with_its_csv_and_its_peak_is_the_largest_point() {
    let args = [
        "bode", "navion", "--from", "elevator", "--to", "q", "--points", "30",
    ];
    let v: serde_json::Value =
        serde_json::from_str(&stdout(&[&args[..], &["--json"]].concat())).unwrap();
    let csv = stdout(&[&args[..], &["--csv"]].concat());
    let response = v["response"].as_array().unwrap();
    assert_eq!(response.len(), 30);
    for (point, row) in response.iter().zip(csv.lines().skip(1)) {
        let db: f64 = row.split(',').nth(2).unwrap().parse().unwrap();
        // The CSV prints 17 significant digits: equal to the JSON's shortest round-trip form.
        assert_eq!(point["magnitude_db"].as_f64().unwrap(), db);
    }
    let peak = v["peak"]["magnitude_db"].as_f64().unwrap();
    let largest = response
        .iter()
        .map(|p| p["magnitude_db"].as_f64().unwrap())
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(peak, largest);
    let tf = &v["transfer_function"];
    assert_eq!(tf["input"], "elevator");
    assert_eq!(v["state_space"]["output"], "q");
    assert_eq!(tf["poles"].as_array().unwrap().len(), 4);
}
