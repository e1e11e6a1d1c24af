//! `dynstab derivatives --error-estimate on|off` end to end: the JSON's `error_estimate` and
//! the text's ±.

use crate::cli_support;
use cli_support::{dynstab, json_of};

#[test]
fn derivatives_has_an_error_estimate_by_default_and_none_when_off() {
    let on = dynstab()
        .args(["derivatives", "uav", "--json", "--threads", "1"])
        .output()
        .unwrap();
    let v = json_of(&on);
    let e = &v["error_estimate"];
    let counts: Vec<u64> = e["vortices"]
        .as_array()
        .expect("levels")
        .iter()
        .map(|n| n.as_u64().unwrap())
        .collect();
    // Fine first, each level coarser; the fine one is the document's lattice.
    assert_eq!(counts.first().copied(), v["vortices"].as_u64());
    assert!(
        counts.windows(2).all(|w| w[1] < w[0]) && counts.len() == 3,
        "{counts:?}"
    );
    // CL_alpha's estimate is a few per cent at most of its value, and its relative error is
    // error / |value|.
    let cla = v["body_axes"]["CL_alpha"].as_f64().unwrap();
    let err = e["body_axes"]["CL_alpha"]["error"].as_f64().unwrap();
    let rel = e["body_axes"]["CL_alpha"]["relative"].as_f64().unwrap();
    assert!(
        err.abs() > 0.0 && err.abs() < 0.1 * cla.abs(),
        "{err} of {cla}"
    );
    assert!((rel - err / cla.abs()).abs() < 1e-12);
    for key in ["CL", "Cm"] {
        assert!(e["totals"][key]["error"].is_f64(), "totals.{key}");
    }
    let share = v["timing_s"]["error_estimate"]["share_of_run"]
        .as_f64()
        .unwrap();
    assert!((0.0..1.0).contains(&share), "{share}");

    let off = dynstab()
        .args(["derivatives", "uav", "--json", "--error-estimate", "off"])
        .output()
        .unwrap();
    assert!(json_of(&off).get("error_estimate").is_none());

    let text = dynstab().args(["derivatives", "uav"]).output().unwrap();
    assert!(text.status.success());
    let text = String::from_utf8(text.stdout).unwrap();
    // The body table's Cm row carries Cm_q ± its estimate.
    let cmq = v["body_axes"]["Cm_q"].as_f64().unwrap();
    assert!(text.contains(&format!("{cmq:.5} ± ")), "{text}");
    assert!(
        text.contains("discretisation error (±, per radian)"),
        "{text}"
    );
    let plain = dynstab()
        .args(["derivatives", "uav", "--error-estimate", "off"])
        .output()
        .unwrap();
    assert!(!String::from_utf8(plain.stdout).unwrap().contains(" ± "));
}
