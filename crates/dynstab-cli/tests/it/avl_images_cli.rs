//! `dynstab derivatives FILE.avl` on files with AVL image planes (iYsym, iZsym), end to end:
//! AVL's numbers (tests/data/avl_images/optvl_images_reference.json, OptVL), the note saying what
//! the image means, and the refusal of flight dynamics for a half geometry.

use crate::cli_support;

use cli_support::{fails, json, repo, run, test_data};
use serde_json::Value;

fn reference() -> Value {
    let path = test_data().join("avl_images/optvl_images_reference.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn derivatives_of_image_plane_files_equal_avls() {
    let r = reference();
    for (name, folder, note) in [
        ("ellip", "avl", "iYsym = 1"),
        ("ground_wing", "avl_images", "ground plane"),
        ("free_surface", "avl_images", "free surface"),
    ] {
        let path = format!("crates/dynstab/tests/data/{folder}/{name}.avl");
        // The reference's second condition, (α, β) = (5°, 4°).
        let d = json(&[
            "derivatives",
            &repo().join(&path).display().to_string(),
            "--alpha",
            "5",
            "--beta",
            "4",
            "--json",
            // The reference is AVL with its core off (an .avl file's default is AVL's core).
            "--vortex-core",
            "off",
        ]);
        let avl = &r["files"][name]["cases"][1];
        for (ours, key) in [
            (&d["totals"]["CL"], "total CL"),
            (&d["totals"]["CDi"], "total CDi"),
            (&d["totals"]["Cm"], "total Cm"),
            (&d["stability_axes"]["CL_alpha"], "stab CL_alpha"),
            (&d["stability_axes"]["Cm_q"], "stab Cm_q"),
        ] {
            let (x, a) = (ours.as_f64().unwrap(), avl[key].as_f64().unwrap());
            assert!(
                (x - a).abs() <= 1e-5 * a.abs(),
                "{name} {key}: {x} vs AVL {a}"
            );
        }
        let notes = d["notes"].to_string();
        assert!(notes.contains(note), "{name}: {notes}");
        // The text output states the image too.
        let (code, out, err) = run(&["derivatives", &path, "--alpha", "2"]);
        assert_eq!(code, 0, "{err}");
        assert!(format!("{out}{err}").contains(note), "{name}: {out}{err}");
    }
}

#[test]
fn a_half_geometry_beside_a_wall_has_no_modes() {
    fails(
        &[
            "modes",
            "crates/dynstab/tests/data/avl/ellip.avl",
            "--mass",
            "crates/dynstab/tests/data/avl_modes/uav.mass",
            "--airspeed",
            "20",
        ],
        &["iYsym", "YDUPLICATE"],
    );
}

#[test]
fn flight_dynamics_in_ground_effect_say_the_height_is_fixed() {
    let (code, _out, err) = run(&[
        "modes",
        "crates/dynstab/tests/data/avl_images/ground_wing.avl",
        "--mass",
        "crates/dynstab/tests/data/avl_modes/uav.mass",
        "--airspeed",
        "20",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("image plane at body z") && err.contains("no height dependence"),
        "{err}"
    );
}
