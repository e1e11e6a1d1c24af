//! `dynstab derivatives FILE.avl --run FILE.run [--case N]` end to end, on AVL's own
//! distribution files (crates/dynstab/tests/data/avl, ORIGIN.md). The numbers against AVL are
//! asserted in crates/dynstab/tests/vlm_avl_run.rs; here: the command, its document and errors.

use crate::cli_support;
use cli_support::{assert_success, avl_data as data, dynstab, json_of};

/// `dynstab derivatives AVL --run RUN EXTRA…` on files of tests/data/avl.
fn derivatives_run(avl: &str, run: &str, extra: &[&str]) -> std::process::Output {
    dynstab()
        .args(["derivatives", &data(avl), "--run", &data(run)])
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn a_trimmed_run_case_meets_its_constraints_in_the_json_document() {
    // plane.run case 1: alpha -> CL = 0.390510, aileron/elevator/rudder -> Cl/Cm/Cn = 0, with
    // the CG (X_cg 0.02463, Z_cg 0.2239) as the moment reference; AVL's recorded solution in
    // the file is alpha = -0.1455 deg.
    let out = derivatives_run("plane.avl", "plane.run", &["--json"]);
    let v = json_of(&out);
    let t = &v["totals"];
    assert!((t["CL"].as_f64().unwrap() - 0.39051).abs() < 1e-9);
    for k in ["Cl", "Cm", "Cn"] {
        assert!(t[k].as_f64().unwrap().abs() < 1e-9, "{k}");
    }
    let rc = &v["run_case"];
    assert_eq!(rc["number"], 1);
    assert!((rc["alpha_deg"].as_f64().unwrap() + 0.1455).abs() < 1e-4);
    assert!(rc["deflections_deg"]["elevator"].as_f64().unwrap() > 0.5);
    let p = rc["reference_point"].as_array().unwrap();
    assert!((p[0].as_f64().unwrap() + 0.02463).abs() < 1e-12);
    assert!((p[2].as_f64().unwrap() + 0.2239).abs() < 1e-12);
    assert!(
        rc["constraints"][6]
            .as_str()
            .unwrap()
            .contains("elevator -> Cm = 0")
    );
    assert!(
        v["notes"]
            .as_array()
            .unwrap()
            .iter()
            .any(|n| n.as_str().unwrap().contains("run case's CG"))
    );
}

#[test]
fn the_text_output_names_the_case_and_its_solution() {
    let out = derivatives_run("supra0.avl", "supra0.run", &["--case", "4"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_success(&out);
    assert!(text.contains("run case 4 (0 deg bank)"), "{text}");
    assert!(text.contains("alpha -> CL = 0.2"), "{text}");
    assert!(text.contains("elevator = "), "{text}");
}

#[test]
fn bad_cases_and_conflicting_flags_are_refused_clearly() {
    let out = derivatives_run("plane.avl", "plane.run", &["--case", "7"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("run case 7") && err.contains("1 (-unnamed-)"),
        "{err}"
    );
    let out = derivatives_run("plane.avl", "plane.run", &["--alpha", "3"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--alpha") && err.contains("--run"), "{err}");
    // A run file naming a control the geometry lacks: the run file's line.
    let out = derivatives_run("plane.avl", "supra0.run", &[]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("supra0.run") && err.contains("line 10"),
        "{err}"
    );
}
