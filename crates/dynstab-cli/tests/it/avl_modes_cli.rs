//! `dynstab modes FILE.avl --mass FILE.mass --linearization avl`: AVL's eigenmode system from the
//! command line gives AVL's eigenvalues (OptVL, tests/data/avl_modes.json of the library crate),
//! and the flags are refused where they do not apply.

use crate::cli_support;

use cli_support::{dynstab, test_data as data};
use serde_json::Value;

fn uav(args: &[&str]) -> assert_cmd::assert::Assert {
    let dir = data().join("avl_modes");
    let mut cmd = dynstab();
    cmd.arg(args[0])
        .arg(dir.join("uav-uniform.avl"))
        .arg("--mass")
        .arg(dir.join("uav.mass"))
        .args(["--airspeed", "15"])
        .args(&args[1..]);
    cmd.assert()
}

#[test]
fn modes_with_avls_system_give_avls_eigenvalues() {
    // The reference is AVL with its core off (an .avl file's default is AVL's core).
    let out = uav(&[
        "modes",
        "--linearization",
        "avl",
        "--json",
        "--vortex-core",
        "off",
    ])
    .success();
    let report: Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    let reference: Value =
        serde_json::from_str(&std::fs::read_to_string(data().join("avl_modes.json")).unwrap())
            .unwrap();
    let avl = &reference["aircraft"]["uav"]["with_apparent_mass"]["eigenvalues"];
    // AVL lists roll, Dutch roll (2), spiral, short period (2), phugoid (2).
    let spiral_avl = avl[3][0].as_f64().unwrap();
    let roll_avl = avl[0][0].as_f64().unwrap();
    let modes = report["modes"].as_array().unwrap();
    let root = |name: &str| {
        modes.iter().find(|m| m["name"] == name).unwrap()["eigenvalues"][0][0]
            .as_f64()
            .unwrap()
    };
    assert!(((root("spiral") - spiral_avl) / spiral_avl).abs() < 1e-6);
    assert!(((root("roll") - roll_avl) / roll_avl).abs() < 1e-6);
    // AVL's reference state: pitch angle 0 (its default elevation), no thrust.
    assert_eq!(report["trim"]["theta_rad"].as_f64().unwrap(), 0.0);
    assert_eq!(report["trim"]["thrust_N"].as_f64().unwrap(), 0.0);
}

#[test]
fn the_avl_flags_are_refused_where_they_do_not_apply() {
    // `--linearization` is a flag of `modes` alone: any other command's parser refuses it.
    let err = uav(&["trim", "--linearization", "avl"]).code(2);
    let msg = String::from_utf8_lossy(&err.get_output().stderr).to_string();
    assert!(
        msg.contains("unexpected argument '--linearization'"),
        "{msg}"
    );
    let err = uav(&["modes", "--elevation", "2"]).failure();
    let msg = String::from_utf8_lossy(&err.get_output().stderr).to_string();
    assert!(msg.contains("with --linearization avl"), "{msg}");
    let err = uav(&["modes", "--linearization", "avl", "--elevation", "95"]).failure();
    let msg = String::from_utf8_lossy(&err.get_output().stderr).to_string();
    assert!(msg.contains("elevation must be within"), "{msg}");
    let err = dynstab()
        .args(["modes", "navion", "--linearization", "avl"])
        .assert()
        .failure();
    let msg = String::from_utf8_lossy(&err.get_output().stderr).to_string();
    assert!(msg.contains("needs a geometry with --mass"), "{msg}");
}

#[test]
fn the_vortex_core_reaches_a_geometrys_modes_and_is_stated() {
    let reference: Value =
        serde_json::from_str(&std::fs::read_to_string(data().join("avl_modes.json")).unwrap())
            .unwrap();
    let avl = &reference["aircraft"]["uav"]["core_with_apparent_mass"]["eigenvalues"];
    let out = uav(&[
        "modes",
        "--linearization",
        "avl",
        "--vortex-core",
        "avl",
        "--json",
    ])
    .success();
    let stderr = String::from_utf8_lossy(&out.get_output().stderr).to_string();
    assert!(stderr.contains("vortex kernel: AVL"), "{stderr}");
    let report: Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    let roll = report["modes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "roll")
        .unwrap()["eigenvalues"][0][0]
        .as_f64()
        .unwrap();
    let roll_avl = avl[0][0].as_f64().unwrap();
    assert!(
        ((roll - roll_avl) / roll_avl).abs() < 1e-6,
        "{roll} vs {roll_avl}"
    );
    // An aircraft file has no lattice.
    let err = dynstab()
        .args(["modes", "navion", "--vortex-core", "avl"])
        .assert()
        .failure();
    let msg = String::from_utf8_lossy(&err.get_output().stderr).to_string();
    assert!(msg.contains("--vortex-core applies to a geometry"), "{msg}");
}
