//! `dynstab derivatives FILE.avl` end to end on files with CDCL polars and a NOALBE surface
//! (crates/dynstab/tests/data/avl, ORIGIN.md). The numbers against AVL are asserted in
//! crates/dynstab/tests/vlm_avl_cdcl.rs; here: the command, its document and its text.

use crate::cli_support;
use cli_support::{assert_success, avl_data as data, dynstab, json};

fn reference_cdv(file: &str, case: usize) -> f64 {
    let text = std::fs::read_to_string(data("optvl_cdcl_reference.json")).unwrap();
    let r: serde_json::Value = serde_json::from_str(&text).unwrap();
    r["files"][file]["cases"][case]["total CDv"]
        .as_f64()
        .unwrap()
}

#[test]
fn the_document_carries_the_profile_drag_of_the_polars() {
    for (file, case, alpha, beta) in [("cdcl_wing", 0, "2", "0"), ("noalbe", 1, "5", "4")] {
        let v = json(&[
            "derivatives",
            &data(&format!("{file}.avl")),
            "--alpha",
            alpha,
            "--beta",
            beta,
            "--json",
            // The reference is AVL with its core off (an .avl file's default is AVL's core).
            "--vortex-core",
            "off",
        ]);
        let cdv = v["totals"]["CDv"].as_f64().unwrap();
        let avl = reference_cdv(file, case);
        assert!(
            (cdv - avl).abs() <= 1e-5 * avl,
            "{file}: CDv {cdv} vs AVL {avl}"
        );
        let notes = v["notes"].as_array().unwrap();
        assert!(notes.iter().any(|n| n.as_str().unwrap().contains("CDv")));
        assert!(
            !notes
                .iter()
                .any(|n| n.as_str().unwrap().contains("not applied"))
        );
    }
    // Without polars the document has no CDv at all (unchanged documents).
    let v = json(&["derivatives", &data("plane.avl"), "--json"]);
    assert!(v["totals"].get("CDv").is_none());
}

#[test]
fn the_text_output_prints_the_profile_drag() {
    let out = dynstab()
        .args(["derivatives", &data("cdcl_wing.avl"), "--alpha", "3"])
        .output()
        .unwrap();
    assert_success(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("CDv = 0.0"), "{text}");
}
