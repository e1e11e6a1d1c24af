//! Issue 13, "unclear messages": each case from the issue, its message now saying what is wrong
//! and where.

use std::path::Path;

use crate::cli_support;
use cli_support::{fails, repo, run, write};

const MASS: &str = "Lunit = 1.0 m\nMunit = 1.0 kg\nTunit = 1.0 s\n1.5 0.05 0 0 0.3 0.05 0.35\n";

fn write_aero_with(mass: &str, out: &Path) -> (i32, String, String) {
    run(&[
        "derivatives",
        "uav",
        "--mass-file",
        mass,
        "--write-aero",
        out.to_str().unwrap(),
        "--speed",
        "20",
    ])
}

#[test]
fn a_bom_in_a_mass_file_is_not_part_of_the_first_key() {
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = "\u{feff}".as_bytes().to_vec();
    bytes.extend(MASS.as_bytes());
    let m = write(dir.path(), "bom.mass", &bytes);
    let (code, _, err) = write_aero_with(&m, &dir.path().join("a.toml"));
    assert_eq!(code, 0, "{err}");
}

#[test]
fn mass_file_errors_name_the_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let m = write(
        dir.path(),
        "neg.mass",
        b"Lunit = 1.0 m\nMunit = 1.0 kg\nTunit = 1.0 s\n1 0.05 0 0 -0.3 0.05 0.35\n",
    );
    let out = dir.path().join("a.toml");
    let err = fails(
        &[
            "derivatives",
            "uav",
            "--mass-file",
            &m,
            "--write-aero",
            out.to_str().unwrap(),
            "--speed",
            "20",
        ],
        &["neg.mass, line 4", "Ixx"],
    );
    assert!(!out.exists(), "{err}");
}

#[test]
fn a_cr_only_avl_file_reports_real_line_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo().join("examples/uav.avl")).unwrap();
    let good = write(dir.path(), "cr.avl", text.replace('\n', "\r").as_bytes());
    let (code, _, err) = run(&["derivatives", &good]);
    assert_eq!(code, 0, "CR-only file: {err}");
    // A bad value on line 26 (the first section) is reported there, not on "line 0".
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[25].starts_with("0.000   0.000"), "{}", lines[25]);
    let bad = text.replacen(
        "0.000   0.000  0.00000  0.280   2.0",
        "0.000   0.000  0.00000  abc   2.0",
        1,
    );
    let bad = write(dir.path(), "bad.avl", bad.replace('\n', "\r").as_bytes());
    fails(&["derivatives", &bad], &["line 26"]);
}

#[test]
fn toml_duplicate_keys_are_named_and_values_are_not_labelled_as_fields() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo().join("examples/navion.toml")).unwrap();
    let dup = write(
        dir.path(),
        "dup.toml",
        text.replacen("span = ", "area = 1.0\nspan = ", 1)
            .as_bytes(),
    );
    fails(&["trim", &dup], &["duplicate key 'area'", "field 'area'"]);
    let bad = write(
        dir.path(),
        "val.toml",
        text.replacen("area = 17.094159", "area = \"big\"", 1)
            .as_bytes(),
    );
    let err = fails(&["trim", &bad], &["field 'area'"]);
    assert!(
        !err.contains("field '\"big\"'") && !err.contains("field 'big'"),
        "{err}"
    );
}

#[test]
fn a_lattice_error_names_the_offending_surface_and_section() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo().join("examples/uav.avl")).unwrap();
    let far = text.replacen("0.960   0.000  0.300", "1e15   0.000  0.300", 1);
    assert_ne!(far, text);
    let f = write(dir.path(), "far.avl", far.as_bytes());
    let err = fails(&["derivatives", &f], &["surface 'Fin' section 2"]);
    assert!(!err.contains("'Wing'"), "{err}");
}

#[test]
fn fit_forced_frequency_that_contradicts_the_data_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("t,theta,Cm\n");
    for k in 0..600 {
        let t = k as f64 * 0.01;
        let w = 2.0 * std::f64::consts::PI;
        csv.push_str(&format!(
            "{t},{},{}\n",
            5.0 * (w * t).sin(),
            -0.05 * (w * t).sin() - 0.01 * (w * t).cos()
        ));
    }
    let f = write(dir.path(), "one_hz.csv", csv.as_bytes());
    let (code, _, err) = run(&[
        "fit",
        "forced",
        &f,
        "--axis",
        "pitch",
        "--units",
        "deg",
        "--frequency",
        "1.0",
    ]);
    assert_eq!(code, 0, "{err}");
    let err = fails(
        &[
            "fit",
            "forced",
            &f,
            "--axis",
            "pitch",
            "--units",
            "deg",
            "--frequency",
            "1.3",
        ],
        &["1.3 Hz contradicts", "1.000 Hz"],
    );
    assert!(!err.contains("not periodic"), "{err}");
}

#[test]
fn bode_with_an_absurd_derivative_does_not_say_identically_zero() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo().join("examples/navion.toml")).unwrap();
    let f = write(
        dir.path(),
        "cnr.toml",
        text.replacen("Cn_r = -0.125", "Cn_r = 1e200", 1).as_bytes(),
    );
    let err = fails(
        &["bode", &f, "--from", "rudder", "--to", "r"],
        &["cannot be formed"],
    );
    assert!(!err.contains("identically zero"), "{err}");
}

#[test]
fn one_wind_grammar_for_simulate_wind_and_dutch_roll_gust() {
    let sim = |w: &str| {
        let (code, out, err) = run(&["simulate", "navion", "--duration", "3", "--wind", w]);
        assert_eq!(code, 0, "{w}: {err}");
        out
    };
    assert_eq!(sim("step:2,1"), sim("crosswind-step:2,1"));
    assert_eq!(sim("pulse:2,1,0.5"), sim("crosswind-pulse:2,1,0.5"));
    assert_eq!(sim("sine:1,0.5"), sim("sine-gust:1,0.5"));
    let dr = |flag: &str, w: &str| {
        let (code, out, err) = run(&["dutch-roll", "navion", "--duration", "5", flag, w, "--json"]);
        assert_eq!(code, 0, "{w}: {err}");
        out
    };
    assert_eq!(
        dr("--crosswind", "step:-5,1"),
        dr("--crosswind", "crosswind-step:-5,1")
    );
    assert_eq!(dr("--gust", "sine:1,0.5"), dr("--gust", "sine-gust:1,0.5"));
}
