//! `--xcg` on the commands that fly an aircraft: the CLI moves the CG exactly as the library's
//! `Aircraft::with_xcg` does, and refuses impossible values.

use crate::cli_support;

use cli_support::{fails, json};
use dynstab::aircraft::Aircraft;
use dynstab::commands::modes::{ModesOptions, modes_report};
use dynstab::commands::trim::trim_report;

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
        fails(&["modes", "navion", "--xcg", bad], &["--xcg"]);
    }
}
