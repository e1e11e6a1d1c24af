//! Issue 13, "silently wrong", "data safety" and "unclear messages": every case reproduced with
//! the command from the issue, each test named after its case, and the validity layer
//! (docs/validity.md): results outside a model's range carry `warnings`, meaningless ones are
//! refused, nothing non-finite is printed.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::cli_support;
use cli_support::{fails, path_str as s, repo, run};

fn ok_json(args: &[&str]) -> Value {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}: {out}"))
}

fn warnings(doc: &Value) -> Vec<String> {
    doc["warnings"]
        .as_array()
        .map(|a| a.iter().map(|w| w.as_str().unwrap().to_string()).collect())
        .unwrap_or_default()
}

/// The Navion file with `edit` applied (replace the first occurrence of each pair), in `dir`.
fn navion_with(dir: &Path, name: &str, edits: &[(&str, &str)]) -> PathBuf {
    let mut text = std::fs::read_to_string(repo().join("examples/navion.toml")).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

// ---------------------------------------------------------------- silently wrong

#[test]
fn altitude_is_not_ignored_when_file_fixes_density() {
    // The Navion file fixes ρ = 1.225055; --altitude 3000 must fly at ISA 3000 m (0.90925).
    let doc = ok_json(&["trim", "navion", "--altitude", "3000", "--json"]);
    let rho = doc["density_kg_m3"].as_f64().unwrap();
    assert!((rho - 0.909_25).abs() < 1e-4, "{rho}");
    let sea = ok_json(&["trim", "navion", "--json"]);
    assert!(doc["alpha_rad"].as_f64() > sea["alpha_rad"].as_f64());
}

#[test]
fn a_fixed_density_that_is_not_the_altitudes_warns() {
    let dir = tempfile::tempdir().unwrap();
    let f = navion_with(
        dir.path(),
        "hi.toml",
        &[
            ("altitude = 0.0", "altitude = 3000.0"),
            ("density = 1.225055", "density = 0.30450"),
        ],
    );
    let doc = ok_json(&["trim", s(&f), "--json"]);
    let w = warnings(&doc);
    assert!(
        w.iter().any(|w| w.contains("condition.density = 0.30450")),
        "{w:?}"
    );
    // Diagnostics go to stderr, the result alone to stdout (issue 22 item 19).
    let (_, text, err) = run(&["trim", s(&f)]);
    assert!(err.contains("warning: condition.density"), "{err}");
    assert!(!text.contains("warning:"), "{text}");
}

#[test]
fn missing_rudder_derivatives_warn_in_simulate_and_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let f = navion_with(
        dir.path(),
        "norudder.toml",
        &[
            ("CY_dr = 0.157", "CY_dr = 0.0"),
            ("Cl_dr = 0.107", "Cl_dr = 0.0"),
            ("Cn_dr = -0.072", "Cn_dr = 0.0"),
        ],
    );
    let (code, out, err) = run(&[
        "simulate",
        s(&f),
        "--input",
        "rudder:doublet:5:1:1",
        "--duration",
        "5",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("|beta| 0.000"), "{out}");
    assert!(
        err.contains("warning: the rudder input does nothing"),
        "{err}"
    );
    let doc = ok_json(&[
        "sweep",
        s(&f),
        "--input",
        "rudder:doublet:5:1:1",
        "--duration",
        "5",
        "--param",
        "Cn_beta=0.05,0.07",
        "--json",
    ]);
    assert!(
        warnings(&doc)
            .iter()
            .any(|w| w.contains("rudder input does nothing"))
    );
    // Sweeping a rudder derivative gives the rudder power: no warning then.
    let doc = ok_json(&[
        "sweep",
        s(&f),
        "--input",
        "rudder:doublet:5:1:1",
        "--duration",
        "5",
        "--param",
        "Cn_dr=-0.07,-0.05",
        "--json",
    ]);
    assert!(warnings(&doc).iter().all(|w| !w.contains("rudder input")));
    // The Navion itself has its rudder: no warning.
    let (_, out, _) = run(&[
        "simulate",
        "navion",
        "--input",
        "rudder:doublet:5:1:1",
        "--duration",
        "5",
    ]);
    assert!(!out.contains("warning"), "{out}");
}

#[test]
fn dutch_roll_metrics_with_a_steady_offset_are_measured_about_the_final_value() {
    let doc = ok_json(&[
        "dutch-roll",
        "seed2-fighter",
        "--gust",
        "1-cos:3,2,1",
        "--rudder-deg",
        "2",
        "--json",
    ]);
    let zeta = doc["model"]["damping_ratio"].as_f64().unwrap();
    let logdec = doc["metrics"]["log_decrement_damping"].as_f64().unwrap();
    // A 2-state linear model: after the gust the response is one damped sinusoid about the
    // steady sideslip, so the log decrement recovers ζ (was 0.0030 for ζ 0.27).
    assert!((logdec - zeta).abs() < 0.02 * zeta, "{logdec} vs {zeta}");
    let settling = doc["metrics"]["settling_time_s"].as_f64().unwrap();
    assert!(settling > 1.0 && settling < 15.0, "{settling}");
}

#[test]
fn dutch_roll_prints_the_full_models_damping_and_warns_when_the_2dof_differs() {
    let doc = ok_json(&["dutch-roll", "navion", "--json"]);
    let full = doc["full_model"]["damping_ratio"].as_f64().unwrap();
    let two = doc["model"]["damping_ratio"].as_f64().unwrap();
    let differs = (two - full).abs() > 0.2 * full;
    let warned = warnings(&doc)
        .iter()
        .any(|w| w.contains("differs from the full linear model"));
    assert_eq!(differs, warned, "2-DOF {two}, full {full}");
    let (_, text, _) = run(&["dutch-roll", "navion"]);
    assert!(text.contains("full linear model (roll included)"), "{text}");
    // A file whose roll damping is small couples roll into the Dutch roll strongly.
    let dir = tempfile::tempdir().unwrap();
    let f = navion_with(
        dir.path(),
        "coupled.toml",
        &[
            ("Cl_beta = -0.074", "Cl_beta = -0.3"),
            ("Cl_p = -0.41", "Cl_p = -0.1"),
        ],
    );
    let doc = ok_json(&["dutch-roll", s(&f), "--json"]);
    let full = doc["full_model"]["damping_ratio"].as_f64();
    let two = doc["model"]["damping_ratio"].as_f64().unwrap();
    if let Some(full) = full
        && (two - full).abs() > 0.2 * full.abs()
    {
        assert!(
            warnings(&doc)
                .iter()
                .any(|w| w.contains("differs from the full linear model"))
        );
    }
}

#[test]
fn mach_outside_the_files_range_warns_and_transonic_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    // Derivatives recorded for Mach 0.3–0.5 flown at Mach 0.6 (204 m/s at sea level).
    let f = navion_with(
        dir.path(),
        "m.toml",
        &[("CD0 = 0.05", "CD0 = 0.05\nvalid_mach = [0.3, 0.5]")],
    );
    let doc = ok_json(&["trim", s(&f), "--speed", "204", "--json"]);
    assert!(
        warnings(&doc)
            .iter()
            .any(|w| w.contains("is outside the Mach range [0.30, 0.50]")),
        "{:?}",
        warnings(&doc)
    );
    let doc = ok_json(&["trim", s(&f), "--speed", "140", "--json"]);
    assert!(warnings(&doc).is_empty(), "{:?}", warnings(&doc));
    // No stated range: beyond Mach 0.7 warns, from 0.95 is refused (trim at 3000 m/s).
    let doc = ok_json(&["trim", "navion", "--speed", "250", "--json"]);
    assert!(
        warnings(&doc)
            .iter()
            .any(|w| w.contains("the file states no valid_mach"))
    );
    let err = fails(&["trim", "seed2-fighter", "--speed", "3000"], &[]);
    assert!(
        err.contains("beyond the subsonic linear derivatives"),
        "{err}"
    );
}

#[test]
fn write_aero_records_the_mach_range_of_its_derivatives() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("uav.toml");
    let (code, _, err) = run(&[
        "derivatives",
        "uav",
        "--mach",
        "0.5",
        "--write-aero",
        s(&out),
        "--speed",
        "170",
        "--mass",
        "10",
        "--ixx",
        "1",
        "--iyy",
        "1",
        "--izz",
        "1.8",
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("valid_mach = [0.411, 0.566]"), "{text}");
    // Flown at Mach 0.77 (262 m/s at sea level): warned.
    let doc = ok_json(&["trim", s(&out), "--speed", "262", "--json"]);
    assert!(
        warnings(&doc)
            .iter()
            .any(|w| w.contains("outside the Mach range [0.41, 0.57]")),
        "{:?}",
        warnings(&doc)
    );
}

#[test]
fn prandtl_glauert_warns_beyond_0_7_and_mach_0_95_or_more_is_refused() {
    let doc = ok_json(&["derivatives", "uav", "--mach", "0.8", "--json"]);
    assert!(warnings(&doc).iter().any(|w| w.contains("Prandtl–Glauert")));
    for m in ["0.95", "0.999999999"] {
        let err = fails(&["derivatives", "uav", "--mach", m], &[]);
        assert!(err.contains("Prandtl–Glauert"), "{err}");
    }
    let doc = ok_json(&["derivatives", "uav", "--json"]);
    assert!(doc.get("warnings").is_none());
}

#[test]
fn lattice_far_outside_small_angles_is_refused_or_warned() {
    let err = fails(&["derivatives", "uav", "--alpha", "89.99"], &[]);
    assert!(err.contains("the angle of attack makes 89.99°"), "{err}");
    let doc = ok_json(&["derivatives", "uav", "--alpha", "20", "--json"]);
    assert!(
        warnings(&doc)
            .iter()
            .any(|w| w.contains("small-angle range"))
    );
    // A section at 90° incidence (was CDi 637, e 18289): refused, naming the surface.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo().join("examples/uav.avl")).unwrap();
    let text = text.replacen(
        "0.000   0.000  0.00000  0.280   2.0",
        "0.000   0.000  0.00000  0.280   90.0",
        1,
    );
    let f = dir.path().join("inc.avl");
    std::fs::write(&f, text).unwrap();
    let err = fails(&["derivatives", s(&f)], &[]);
    assert!(err.contains("section 1 (incidence 90.00°)"), "{err}");
}

#[test]
fn trim_gamma_1e308_is_refused() {
    let err = fails(&["trim", "navion", "--gamma", "1e308"], &[]);
    assert!(err.contains("must be within ±90°"), "{err}");
}

#[test]
fn dutch_roll_rudder_90_is_refused_and_large_sideslip_warns() {
    let err = fails(&["dutch-roll", "navion", "--rudder-deg", "90"], &[]);
    assert!(err.contains("small-β model means nothing"), "{err}");
    let doc = ok_json(&["dutch-roll", "navion", "--rudder-deg", "15", "--json"]);
    let peak = doc["metrics"]["peak_sideslip_rad"]
        .as_f64()
        .unwrap()
        .to_degrees();
    if peak > 15.0 {
        assert!(warnings(&doc).iter().any(|w| w.contains("small-β")));
    }
}

#[test]
fn sweep_fails_when_every_run_failed() {
    // A strongly negative CL0 needs α beyond the linear model's trim limit: no run starts.
    let err = fails(
        &["sweep", "navion", "--duration", "2", "--param", "CL0=-5,-6"],
        &[],
    );
    assert!(
        err.contains("every run of the sweep of CL0 failed"),
        "{err}"
    );
}

#[test]
fn rk4_step_near_the_fastest_mode_warns() {
    let args = [
        "simulate",
        "navion",
        "--trim",
        "--input",
        "elevator:doublet:2:1",
        "--duration",
        "10",
    ];
    let (_, _, err) = run(&[&args[..], &["--dt", "0.25"]].concat());
    assert!(
        err.contains("warning: RK4 step dt = 0.25 s is coarse"),
        "{err}"
    );
    let (_, _, err) = run(&[&args[..], &["--dt", "0.01"]].concat());
    assert!(!err.contains("RK4 step"), "{err}");
}

#[test]
fn modes_without_cl_alpha_prints_no_infinite_cap() {
    let dir = tempfile::tempdir().unwrap();
    let f = navion_with(
        dir.path(),
        "nocla.toml",
        &[("CL_alpha = 4.44", "CL_alpha = 0.0")],
    );
    let (code, out, err) = run(&["modes", s(&f)]);
    assert!(!out.contains("inf") && !out.contains("NaN"), "{out}");
    if code == 0 {
        assert!(out.contains("CAP not assessed"), "{out}");
    } else {
        assert!(!err.contains("panicked"), "{err}");
    }
}

// ---------------------------------------------------------------- data safety

#[test]
fn a_multi_output_command_checks_every_destination_before_writing() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("good.csv");
    std::fs::write(&good, "previous good file").unwrap();
    let err = fails(
        &[
            "simulate",
            "navion",
            "--duration",
            "1",
            "-o",
            s(&good),
            "--plot",
            "/nonexistent/x.svg",
        ],
        &[],
    );
    assert!(err.contains("does not exist"), "{err}");
    assert_eq!(
        std::fs::read_to_string(&good).unwrap(),
        "previous good file"
    );
    let err = fails(
        &[
            "simulate",
            "navion",
            "--duration",
            "1",
            "-o",
            s(&good),
            "--plot",
            s(&dir.path().join("x.pdf")),
        ],
        &[],
    );
    assert!(err.contains(".svg or .png"), "{err}");
    assert_eq!(
        std::fs::read_to_string(&good).unwrap(),
        "previous good file"
    );
}

#[test]
fn an_output_may_not_overwrite_the_input() {
    let dir = tempfile::tempdir().unwrap();
    let n = navion_with(dir.path(), "n.toml", &[]);
    let before = std::fs::read_to_string(&n).unwrap();
    let err = fails(&["simulate", s(&n), "--duration", "1", "-o", s(&n)], &[]);
    assert!(err.contains("also an input file"), "{err}");
    assert_eq!(std::fs::read_to_string(&n).unwrap(), before);
    let u = dir.path().join("u.avl");
    std::fs::copy(repo().join("examples/uav.avl"), &u).unwrap();
    let before = std::fs::read_to_string(&u).unwrap();
    let err = fails(
        &[
            "derivatives",
            s(&u),
            "--write-aero",
            s(&u),
            "--speed",
            "20",
            "--mass",
            "10",
            "--ixx",
            "1",
            "--iyy",
            "1",
            "--izz",
            "1.8",
        ],
        &[],
    );
    assert!(err.contains("also an input file"), "{err}");
    assert_eq!(std::fs::read_to_string(&u).unwrap(), before);
}

// ---------------------------------------------------------------- unclear messages

#[test]
fn negative_numbers_after_a_space_are_accepted() {
    let doc = ok_json(&["trim", "navion", "--altitude", "-1000", "--json"]);
    assert_eq!(doc["altitude_m"].as_f64(), Some(-1000.0));
    let doc = ok_json(&["dutch-roll", "navion", "--rudder-deg", "-5", "--json"]);
    assert!(doc["metrics"]["peak_sideslip_rad"].as_f64().unwrap() > 0.0);
    let (code, _, err) = run(&["derivatives", "uav", "--alpha", "-2", "--beta", "-1"]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn straight_and_turning_trim_share_json_keys() {
    let straight = ok_json(&["trim", "navion", "--json"]);
    let turn = ok_json(&["trim", "navion", "--bank", "30", "--json"]);
    for key in [
        "speed_m_s",
        "altitude_m",
        "density_kg_m3",
        "alpha_rad",
        "theta_rad",
        "elevator_rad",
        "thrust_N",
        "residuals",
        "max_residual",
        "units",
    ] {
        assert!(straight.get(key).is_some(), "straight {key}");
        assert!(turn.get(key).is_some(), "turn {key}");
    }
    assert!(turn.get("alpha").is_none() && turn.get("bank").is_none());
    assert!((turn["bank_rad"].as_f64().unwrap() - 30f64.to_radians()).abs() < 1e-12);
}

#[test]
fn bank_80_message_says_less_than_80() {
    let err = fails(&["trim", "navion", "--bank", "80"], &[]);
    assert!(err.contains("must be less than 80°"), "{err}");
}

#[test]
fn trim_of_an_absurd_mass_names_the_lift_it_would_need() {
    let dir = tempfile::tempdir().unwrap();
    let f = navion_with(
        dir.path(),
        "heavy.toml",
        &[("mass = 1247.38", "mass = 1e30")],
    );
    let err = fails(&["trim", s(&f)], &[]);
    assert!(err.contains("needs CL = "), "{err}");
    assert!(!err.contains("CL_alpha or"), "{err}");
}

#[test]
fn sweep_help_states_its_own_default_duration() {
    let (_, out, _) = run(&["sweep", "--help"]);
    assert!(out.contains("30 for sweep"), "{out}");
}

#[test]
fn write_aero_keeps_the_mass_files_gravity() {
    // AVL's plane.mass: Lunit = 1 ft, Tunit = 1 s, g = 32.18 (ft/s²) = 9.808464 m/s², not
    // standard gravity; the aircraft file written from it carries it, and trim weighs with it.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("plane.toml");
    let data = repo().join("crates/dynstab/tests/data/avl");
    let (code, _, err) = run(&[
        "derivatives",
        s(&data.join("plane.avl")),
        "--mass-file",
        s(&data.join("plane.mass")),
        "--write-aero",
        s(&out),
        "--speed",
        "10",
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    let g: f64 = text
        .lines()
        .find_map(|l| l.strip_prefix("gravity = "))
        .unwrap_or_else(|| panic!("no gravity line in {text}"))
        .parse()
        .unwrap();
    assert!((g - 32.18 * 0.3048).abs() < 1e-9, "{g}");
}
