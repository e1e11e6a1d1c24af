//! `--xcg` on the commands that fly an aircraft: the CLI moves the CG exactly as the library's
//! `Aircraft::with_xcg` does, and refuses impossible values.

use assert_cmd::Command;
use dynstab::aircraft::Aircraft;
use dynstab::report::{ModesOptions, modes_report, trim_report};

fn json(args: &[&str]) -> serde_json::Value {
    let out = Command::cargo_bin("dynstab")
        .unwrap()
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn xcg_flag_equals_the_library_cg_shift() {
    let shifted = Aircraft::load_named_or_file("navion")
        .unwrap()
        .with_xcg(0.32)
        .unwrap();
    let lib = serde_json::to_value(trim_report(&shifted, 0.0).unwrap()).unwrap();
    let cli = json(&["trim", "navion", "--xcg", "0.32", "--json"]);
    assert_eq!(cli["elevator_rad"], lib["elevator_rad"]);
    assert_eq!(cli["alpha_rad"], lib["alpha_rad"]);
    let base = json(&["trim", "navion", "--json"]);
    // Moving the CG 7 % of the chord aft of the quarter chord changes the trim elevator.
    let (e0, e1) = (
        base["elevator_rad"].as_f64().unwrap(),
        cli["elevator_rad"].as_f64().unwrap(),
    );
    assert!((e1 - e0).abs() > 1e-3, "{e0} {e1}");

    let options = ModesOptions::default();
    let lib = serde_json::to_value(modes_report(&shifted, &options).unwrap()).unwrap();
    let cli = json(&["modes", "navion", "--xcg", "0.32", "--json"]);
    assert_eq!(cli["modes"], lib["modes"]);
}

#[test]
fn an_impossible_xcg_is_refused_with_the_flag_named() {
    for bad in ["nan", "inf"] {
        let out = Command::cargo_bin("dynstab")
            .unwrap()
            .args(["modes", "navion", "--xcg", bad])
            .output()
            .unwrap();
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--xcg"), "{err}");
    }
}
