//! `dynstab derivatives` end to end: text, JSON, aircraft file written and read back.

use crate::cli_support;
use cli_support::{assert_success, dynstab, json_of};
use dynstab::aircraft::Aircraft;

#[test]
fn json_output_has_the_documented_shape() {
    let out = dynstab()
        .args([
            "derivatives",
            "uav",
            "--alpha",
            "3",
            "--beta",
            "1",
            "--json",
        ])
        .output()
        .unwrap();
    let v = json_of(&out);
    for key in [
        "condition",
        "totals",
        "stability_axes",
        "body_axes",
        "neutral_point_x",
        "static_margin",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    for key in ["CL", "CDi", "CY", "Cl", "Cm", "Cn"] {
        assert!(v["totals"][key].is_f64(), "totals.{key}");
    }
    assert!((v["condition"]["alpha_deg"].as_f64().unwrap() - 3.0).abs() < 1e-12);
    for key in [
        "CL_alpha", "Cm_q", "Cl_p", "CY_dr", "Cl_da", "Cm_de", "Cn_beta", "Cn_r",
    ] {
        assert!(
            v["body_axes"][key].is_f64() && v["stability_axes"][key].is_f64(),
            "{key}"
        );
    }
    // Static margin = −Cm_alpha/CL_alpha, printed consistently.
    let sm = v["static_margin"].as_f64().unwrap();
    let ratio = -v["body_axes"]["Cm_alpha"].as_f64().unwrap()
        / v["body_axes"]["CL_alpha"].as_f64().unwrap();
    assert!((sm - ratio).abs() < 1e-12);
}

#[test]
fn write_aero_produces_a_loadable_aircraft_file() {
    let dir = tempfile::tempdir().unwrap();
    let mass = dir.path().join("uav.mass");
    // 3 kg UAV in metres/kilograms: two lumps and a wing with its own inertia (AVL axes).
    std::fs::write(&mass, "Lunit = 1.0 m\nMunit = 1.0 kg\nTunit = 1.0 s\n1.5 0.05 0 0 0.3 0.05 0.35\n1.0 0.10 0 0 0.01 0.02 0.02\n0.5 0.60 0 0.05\n").unwrap();
    let file = dir.path().join("uav.toml");
    let out = dynstab()
        .args([
            "derivatives",
            "uav",
            "--alpha",
            "2",
            "--speed",
            "18",
            "--altitude",
            "100",
        ])
        .arg("--mass-file")
        .arg(&mass)
        .arg("--write-aero")
        .arg(&file)
        .arg("--json")
        .output()
        .unwrap();
    let v = json_of(&out);
    let a = Aircraft::load(&file).expect("the written file loads with the aircraft loader");
    assert!((a.mass.mass - 3.0).abs() < 1e-12);
    assert!(
        (a.condition.speed - 18.0).abs() < 1e-12 && (a.condition.altitude - 100.0).abs() < 1e-12
    );
    assert!((a.reference.area - 0.48).abs() < 1e-12 && (a.reference.span - 2.0).abs() < 1e-12);
    // The [aero] table is the body-axis table of the same run (moments about the mass file's CG).
    for key in [
        "CL_alpha", "Cm_alpha", "Cm_q", "Cl_p", "Cn_r", "CY_beta", "Cl_da", "Cn_dr", "Cm_de",
    ] {
        let linear = a.aero.linear().unwrap();
        let written = linear.get(key).unwrap();
        let mut printed = v["body_axes"][key].as_f64().unwrap();
        if key == "CY_beta" {
            // The model's CY_beta carries the header CDp acting along the free stream (AVL's
            // CDoref, −CDp sin β of side force), which the lattice's table leaves out.
            printed -= linear.CD0;
        }
        // Both sides are shortest round-trip decimals read by correctly rounded parsers (std for
        // TOML; serde_json with `float_roundtrip`), so they must be bit-identical.
        assert!(
            written == printed,
            "{key}: written {written} vs printed {printed}"
        );
    }
    // CL0 = CL − CL_alpha·α: the linear model reproduces the analysed CL.
    let cl = v["totals"]["CL"].as_f64().unwrap();
    let d = a.aero.linear().unwrap();
    assert!((d.CL0 + d.CL_alpha * 2f64.to_radians() - cl).abs() < 1e-12);
    assert!(d.oswald.is_some() && d.aspect_ratio.is_some());
    // Geometry → derivatives → flight dynamics in one pipeline: the file trims and its modes
    // come out (a conventional UAV: short period and Dutch roll are found).
    let out = dynstab().arg("trim").arg(&file).output().unwrap();
    assert_success(&out);
    let out = dynstab().arg("modes").arg(&file).output().unwrap();
    assert_success(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("short_period") && text.contains("dutch_roll"),
        "{text}"
    );
}

#[test]
fn span_loading_csv_is_written_with_units() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("loading.csv");
    let out = dynstab()
        .args(["derivatives", "uav", "--alpha", "4", "--loading"])
        .arg(&csv)
        .output()
        .unwrap();
    assert_success(&out);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert!(
        lines
            .next()
            .unwrap()
            .starts_with("# span loading; y, z body axes")
    );
    assert_eq!(
        lines.next().unwrap(),
        "surface,y,z,chord,c_cl_over_cref,cl,cd,cn,area,circulation_c_cl_over_cref"
    );
    // 24 + 24 wing strips, 10 + 10 tail strips, 8 fin strips.
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 76);
    // The wing's loading is positive and symmetric at zero sideslip.
    let wing: Vec<Vec<f64>> = rows
        .iter()
        .filter(|r| r.starts_with("Wing"))
        .map(|r| r.split(',').skip(1).map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(wing.len(), 48);
    assert!(wing.iter().all(|r| r[4] > 0.0));
    let (right, left): (Vec<_>, Vec<_>) = wing.iter().partition(|r| r[0] > 0.0);
    for r in &right {
        let m = left
            .iter()
            .find(|l| (l[0] + r[0]).abs() < 1e-12)
            .expect("mirror strip");
        assert!((m[4] - r[4]).abs() < 1e-12);
    }
}

#[test]
fn clear_errors_for_bad_use() {
    let out = dynstab()
        .args(["derivatives", "no-such-geometry"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("neither a file nor a built-in geometry") && err.contains("uav"),
        "{err}"
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dynstab()
        .args(["derivatives", "uav", "--write-aero"])
        .arg(dir.path().join("x.toml"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("needs the mass"));
    let out = dynstab()
        .args(["derivatives", "uav", "--mach", "1.5"])
        .output()
        .unwrap();
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("Mach 1.5"));
}

#[test]
fn loading_plot_draws_every_surface_beside_its_ellipse() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("loading.svg");
    let png = dir.path().join("loading.png");
    for path in [&svg, &png] {
        let out = dynstab()
            .args(["derivatives", "uav", "--alpha", "4", "--plot"])
            .arg(path)
            .output()
            .unwrap();
        assert_success(&out);
    }
    let text = std::fs::read_to_string(&svg).unwrap();
    // The uav has a wing, a tailplane and a fin: per surface the strips' c·cn/c_ref and their
    // elliptic comparison, and the strip cl — 9 curves in the series colours (plotters draws
    // the axes and ticks in black, and a two-point swatch per legend entry).
    let curves = text
        .split("<polyline")
        .skip(1)
        .filter(|tag| {
            let tag = &tag[..tag.find('>').unwrap_or(tag.len())];
            let points = tag.split("points=\"").nth(1).map_or(0, |p| {
                p.split('"').next().unwrap_or("").split_whitespace().count()
            });
            !tag.contains("stroke=\"#000000\"") && points >= 3
        })
        .count();
    assert_eq!(curves, 9, "curves drawn");
    for title in [
        "Wing: span loading",
        "Fin: strip lift coefficient",
        "c·cn/c_ref",
    ] {
        assert!(text.contains(title), "{title}");
    }
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    // A plot is never written over an input.
    let geometry = dir.path().join("uav.avl");
    std::fs::copy(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/uav.avl"),
        &geometry,
    )
    .unwrap();
    let out = dynstab()
        .arg("derivatives")
        .arg(&geometry)
        .arg("--plot")
        .arg(&geometry)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(
        std::fs::read_to_string(&geometry)
            .unwrap()
            .contains("SURFACE")
    );
}
