//! CLI tests of the derivatives' uncertainty in `modes` and `report`: an aircraft file with
//! `[aero.uncertainty]`, first order by default, `--samples`/`--seed`, the text and the JSON.

use assert_cmd::Command;

fn dynstab() -> Command {
    Command::cargo_bin("dynstab").unwrap()
}

fn run_ok(args: &[&str]) -> String {
    let out = dynstab().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&run_ok(args)).unwrap()
}

/// The Navion's file with standard errors on its lateral damping and stiffness derivatives.
fn navion_with_errors(dir: &std::path::Path) -> std::path::PathBuf {
    let base = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/navion.toml"
    ))
    .unwrap();
    let text = format!(
        "{base}\n[aero.uncertainty]\nsource = \"a wind-tunnel campaign\"\nCn_r = 0.02\nCn_beta = 0.01\nCl_p = 0.04\nCm_q = 1.0\n\n[aero.correlation]\nCn_beta = {{ Cn_r = 0.5 }}\n"
    );
    let path = dir.join("navion-errors.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn modes_gives_first_order_spreads_and_the_monte_carlo_the_level_probabilities() {
    let dir = tempfile::tempdir().unwrap();
    let file = navion_with_errors(dir.path());
    let f = file.to_str().unwrap();
    let v = json(&["modes", f, "--json"]);
    let u = &v["uncertainty"];
    assert_eq!(u["source"], "a wind-tunnel campaign");
    let names: Vec<&str> = u["derivatives"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["Cl_p", "Cm_q", "Cn_beta", "Cn_r"]);
    // The file's σ carried unchanged.
    assert_eq!(u["derivatives"][3]["standard_error"], 0.02);
    assert!(u.get("monte_carlo").is_none());
    // The Dutch roll's ζ: Cn_r dominates its variance, Cm_q (longitudinal) has no share.
    let dr = u["first_order"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["mode"] == "dutch_roll")
        .unwrap();
    let zeta = dr["quantities"]
        .as_array()
        .unwrap()
        .iter()
        .find(|q| q["quantity"] == "damping_ratio")
        .unwrap();
    assert!(zeta["standard_deviation"].as_f64().unwrap() > 0.0);
    let shares = zeta["shares"].as_array().unwrap();
    let total: f64 = shares.iter().map(|s| s["share"].as_f64().unwrap()).sum();
    assert!((total - 1.0).abs() < 1e-9, "{total}");
    let cm_q = shares.iter().find(|s| s["derivative"] == "Cm_q").unwrap();
    assert_eq!(cm_q["share"].as_f64().unwrap(), 0.0);

    let args = ["modes", f, "--samples", "200", "--seed", "4", "--json"];
    let a = json(&args);
    assert_eq!(a, json(&args), "the same seed gives the same document");
    let mc = &a["uncertainty"]["monte_carlo"];
    assert_eq!(mc["samples"], 200);
    assert_eq!(mc["seed"], 4);
    let levels = mc["levels"].as_array().unwrap();
    let dr_levels = levels.iter().find(|l| l["mode"] == "dutch_roll").unwrap();
    let p: f64 = dr_levels["probabilities"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .sum();
    assert!((p - 1.0).abs() < 1e-12);
    assert!(levels.iter().any(|l| l["mode"] == "all"));

    let text = run_ok(&["modes", f, "--samples", "200", "--seed", "4"]);
    assert!(text.contains("Monte Carlo, 200 samples (seed 4"), "{text}");
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("dutch_roll") && l.contains("P(Level 1)"))
        .unwrap_or_else(|| panic!("{text}"));
    assert!(line.contains("ζ ") && line.contains(" ± "), "{line}");
    assert!(text.contains("variance of ζ: Cn_r"), "{text}");
}

#[test]
fn samples_on_an_aircraft_without_standard_errors_is_refused() {
    let out = dynstab()
        .args(["modes", "navion", "--samples", "100"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("no [aero.uncertainty]"), "{e}");
}

#[test]
fn the_report_shows_the_standard_errors_and_the_level_probabilities() {
    let dir = tempfile::tempdir().unwrap();
    let file = navion_with_errors(dir.path());
    let page = dir.path().join("r.html");
    run_ok(&[
        "report",
        file.to_str().unwrap(),
        "--samples",
        "100",
        "-o",
        page.to_str().unwrap(),
    ]);
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("<th>± 1σ</th>"), "derivative table without ±");
    assert!(
        html.contains("<td class=\"num sigma\">± 0.02</td>"),
        "Cn_r's σ"
    );
    assert!(html.contains("<h3>Uncertainty of the modes</h3>"));
    assert!(html.contains("5–95 % range of 100 Monte Carlo samples"));
    assert!(html.contains("<tr data-mode=\"dutch_roll\"><td>dutch_roll</td>"));
}
