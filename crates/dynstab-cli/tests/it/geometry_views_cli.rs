//! `dynstab geometry` from the command line: the text tables and `--json` carry the library's
//! numbers, `--plot` writes SVG or PNG, `--html` the 3-D view page, the mass file's data are
//! shown, an output over an input is refused (the input left whole), and a missing file is a
//! clean error naming it.

use dynstab::geometry::Lattice;
use dynstab::geometry::summary::GeometrySummary;

use crate::cli_support::{self, dynstab, fails, json, path_str, repo};

fn library_summary(name: &str) -> GeometrySummary {
    let g = dynstab::io::load_geometry(name).unwrap();
    let lattice = Lattice::build(&g).unwrap();
    GeometrySummary::new(&g, &lattice, None).unwrap()
}

#[test]
fn json_is_the_library_summary_and_text_shows_its_tables() {
    let printed = json(&["geometry", "transport", "--json"]);
    let summary = library_summary("transport");
    assert_eq!(printed, serde_json::to_value(&summary).unwrap());
    let (code, out, err) = cli_support::run(&["geometry", "transport"]);
    assert_eq!(code, 0, "{err}");
    for heading in [
        "Surfaces",
        "Segments",
        "Controls",
        "Whole geometry",
        "Reference values",
    ] {
        assert!(out.contains(heading), "{heading}: {out}");
    }
    // The wing's row: its developed span and MAC to the table's 6 figures.
    let wing = out.lines().find(|l| l.starts_with("Wing ")).unwrap();
    let short = |v: f64| dynstab::report::figure::short_number(v, 6);
    assert!(wing.contains(&short(summary.surfaces[0].span)), "{wing}");
    assert!(wing.contains(&short(summary.surfaces[0].mac)), "{wing}");
    assert!(out.contains("Sref / area  383.7"), "{out}");
}

#[test]
fn the_mass_file_is_shown_with_its_units() {
    let mass = repo().join("examples/uav.mass");
    let printed = json(&["geometry", "uav", "--mass", path_str(&mass), "--json"]);
    let m = &printed["mass"];
    // examples/uav.mass: 1.2 + 1.6 + 0.35 + 0.25 kg; CG x (AVL, aft) = Σ m x / M.
    let total = 1.2 + 1.6 + 0.35 + 0.25;
    assert!((m["mass_kg"].as_f64().unwrap() - total).abs() < 1e-12);
    let x_aft = (1.2 * 0.10 - 1.6 * 0.10 + 0.35 * 0.35 + 0.25 * 0.85) / total;
    assert!((m["cg"][0].as_f64().unwrap() + x_aft).abs() < 1e-12, "{m}");
    assert_eq!(m["length_unit_m"], 1.0);
    assert!(
        printed["units"]["length"]
            .as_str()
            .unwrap()
            .contains("Lunit = 1 m")
    );
}

#[test]
fn plot_writes_svg_and_png_and_html_the_3d_view() {
    let dir = tempfile::tempdir().unwrap();
    let (svg, png, html) = (
        dir.path().join("three.svg"),
        dir.path().join("three.png"),
        dir.path().join("view.html"),
    );
    let out = dynstab()
        .args([
            "geometry",
            "uav",
            "--plot",
            path_str(&svg),
            "--html",
            path_str(&html),
        ])
        .output()
        .unwrap();
    cli_support::assert_success(&out);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"));
    for view in ["top", "front", "side"] {
        assert!(text.contains(&format!("data-view=\"{view}\"")), "{view}");
    }
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(page.starts_with("<!DOCTYPE html>") && page.contains("</html>"));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains(&format!("wrote {}", svg.display())),
        "{stderr}"
    );
    let out = dynstab()
        .args(["geometry", "uav", "--plot", path_str(&png)])
        .output()
        .unwrap();
    cli_support::assert_success(&out);
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn an_output_over_the_input_is_refused_and_the_input_kept() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("wing.avl");
    let text = std::fs::read_to_string(repo().join("examples/uav.avl")).unwrap();
    std::fs::write(&input, &text).unwrap();
    let err = fails(
        &["geometry", path_str(&input), "--html", path_str(&input)],
        &["refusing to write", "wing.avl"],
    );
    assert!(err.contains("input"), "{err}");
    assert_eq!(std::fs::read_to_string(&input).unwrap(), text);
    // A plot that is not .svg or .png is refused before anything is read or written.
    fails(
        &[
            "geometry",
            path_str(&input),
            "--plot",
            path_str(&dir.path().join("x.pdf")),
        ],
        &["x.pdf", ".svg or .png"],
    );
}

#[test]
fn a_missing_file_is_a_clean_error_naming_it() {
    fails(&["geometry", "no-such-wing.avl"], &["no-such-wing.avl"]);
    let dir = tempfile::tempdir().unwrap();
    let mass = dir.path().join("absent.mass");
    fails(
        &["geometry", "uav", "--mass", path_str(&mass)],
        &["absent.mass"],
    );
}
