//! `dynstab oscillate` end to end: a small flat-plate geometry in, the `fit forced` JSON
//! document (plus reduced frequency, solver and convergence) out, a history CSV that
//! `dynstab fit forced` reads back to the same derivatives, a sweep, and plain errors.

use std::path::Path;

use crate::cli_support;
use cli_support::{assert_success, dynstab, json};

/// AR-8 flat plate (chord 1 m, span 8 m), 4 chordwise × 4 strips per half, moment reference
/// point at the quarter chord.
const PLATE: &str = r#"
name = "plate"
[reference]
area = 8.0
chord = 1.0
span = 8.0
point = [0.0, 0.0, 0.0]
[[surface]]
name = "plate"
n_chord = 4
chord_spacing = 0.0
n_span = 4
span_spacing = 0.0
mirror = true
[[surface.section]]
leading_edge = [0.25, 0.0, 0.0]
chord = 1.0
[[surface.section]]
leading_edge = [0.25, 4.0, 0.0]
chord = 1.0
"#;

fn plate(dir: &Path) -> String {
    let p = dir.join("plate.toml");
    std::fs::write(&p, PLATE).unwrap();
    p.to_str().unwrap().to_string()
}

fn num(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn pitch_json_history_and_fit_forced_agree() {
    let dir = tempfile::tempdir().unwrap();
    let g = plate(dir.path());
    let hist = dir.path().join("hist.csv");
    let v = json(&[
        "oscillate",
        &g,
        "--axis",
        "pitch",
        "--amplitude",
        "1",
        "--reduced-frequency",
        "0.2",
        "--cycles",
        "3",
        "--steps-per-cycle",
        "32",
        "--json",
        "-o",
        hist.to_str().unwrap(),
    ]);
    assert_eq!(v["axis"], "pitch");
    assert_eq!(v["motion_axis"], "pitch");
    assert!((num(&v["motion_amplitude_rad"]) - 1f64.to_radians()).abs() < 1e-15);
    assert!(v.get("motion_amplitude_m").is_none());
    assert_eq!(v["pivot_m"], serde_json::json!([0.0, 0.0, 0.0]));
    assert!(num(&v["coefficients"]["CL"]["per_cycle"][0]["t_end_s"]) > 0.0);
    assert!((num(&v["reduced_frequency"]) - 0.2).abs() < 1e-12);
    assert!(
        v["reduced_frequency_definition"]
            .as_str()
            .unwrap()
            .contains("omega*c/(2V)")
    );
    let cl = &v["coefficients"]["CL"];
    let (cl_in, cl_out) = (num(&cl["in_phase"]), num(&cl["out_of_phase"]));
    // AR-8 plate at k = 0.2 (tests/uvlm_properties.rs: 4.2 and 3.9 on 4 × 6 per half).
    assert!((3.8..4.6).contains(&cl_in), "{cl_in}");
    assert!((3.0..4.5).contains(&cl_out), "{cl_out}");
    assert_eq!(cl["in_phase_name"], "CL_theta");
    assert!(num(&v["coefficients"]["Cm"]["out_of_phase"]) < 0.0);
    assert_eq!(v["solver"]["panels"], 32);
    assert_eq!(v["solver"]["steps"], 96);
    assert_eq!(v["solver"]["wake"], "prescribed");
    assert_eq!(v["convergence"]["coarse_steps_per_cycle"], 16);
    for k in ["last_cycle", "coarser_step"] {
        let c = &v["convergence"][k]["CL"];
        assert!(num(&c["in_phase_relative"]).is_finite(), "{k}");
        assert!(num(&c["out_of_phase_relative"]).is_finite(), "{k}");
    }
    assert!(
        v["units"]["out_of_phase"]
            .as_str()
            .unwrap()
            .contains("qc/2V")
    );

    // The history is a `fit forced` record: fitted from its theta column (finite-difference
    // rate), it gives the same derivatives within 1 %.
    let text = std::fs::read_to_string(&hist).unwrap();
    assert!(text.starts_with('#') && text.contains("t,theta,CL,CD,CY,Cl,Cm,Cn"));
    let f = json(&[
        "fit",
        "forced",
        hist.to_str().unwrap(),
        "--axis",
        "pitch",
        "--units",
        "rad",
        "--speed",
        "1",
        "--chord",
        "1",
        "--json",
    ]);
    let fl = &f["coefficients"]["CL"];
    assert!((num(&fl["in_phase"]) / cl_in - 1.0).abs() < 0.01, "{fl}");
    assert!(
        (num(&fl["out_of_phase"]) / cl_out - 1.0).abs() < 0.01,
        "{fl}"
    );
}

#[test]
fn sweep_gives_one_document_per_frequency_and_text_names_units() {
    let dir = tempfile::tempdir().unwrap();
    let g = plate(dir.path());
    let args = [
        "oscillate",
        &g,
        "--axis",
        "plunge",
        "--amplitude",
        "0.01",
        "--reduced-frequency",
        "0.1,0.3",
        "--cycles",
        "2",
        "--steps-per-cycle",
        "24",
        "--no-coarse-check",
    ];
    let mut with_json = args.to_vec();
    with_json.push("--json");
    let v = json(&with_json);
    let runs = v.as_array().unwrap();
    assert_eq!(runs.len(), 2);
    for (r, k) in runs.iter().zip([0.1, 0.3]) {
        assert!((num(&r["reduced_frequency"]) - k).abs() < 1e-12);
        assert_eq!(r["coefficients"]["CL"]["in_phase_name"], "CL_alpha");
        assert_eq!(r["coefficients"]["CL"]["out_of_phase_name"], "CL_alphadot");
        assert_eq!(r["motion_amplitude_unit"], "m");
        // The unit in the key (docs/conventions.md, "JSON keys").
        assert_eq!(num(&r["motion_amplitude_m"]), 0.01);
        assert!(r.get("motion_amplitude_rad").is_none() && r.get("motion_amplitude").is_none());
    }
    let out = dynstab().args(args).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("CL_alphadot") && text.contains("k = 0.1"),
        "{text}"
    );
}

#[test]
fn bad_arguments_are_plain_errors() {
    let dir = tempfile::tempdir().unwrap();
    let g = plate(dir.path());
    for (extra, needle) in [
        (&["--reduced-frequency", "0.2"][..], "--amplitude"),
        (&["--amplitude", "1"][..], "--frequency"),
        (&["--amplitude", "1", "--frequency", "2"][..], "--speed"),
        (
            &["--amplitude", "1", "--reduced-frequency", "0.2,-1"][..],
            "positive",
        ),
    ] {
        let out = dynstab()
            .args(["oscillate", &g, "--axis", "pitch"])
            .args(extra)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{extra:?}");
        assert!(
            err.starts_with("error: ") && !err.contains("panicked") && err.contains(needle),
            "{extra:?}: {err}"
        );
    }
}

/// A wing (AR 8, 4 × 4 per half) and a tail with an elevator 4 m aft and a fin, moment
/// reference point (the CG) ahead of the wing's quarter chord: a small trimmable aircraft.
const AIRPLANE: &str = r#"
name = "airplane"
[reference]
area = 8.0
chord = 1.0
span = 8.0
point = [0.1, 0.0, 0.0]
[[surface]]
name = "wing"
n_chord = 4
chord_spacing = 0.0
n_span = 4
span_spacing = 0.0
mirror = true
[[surface.section]]
leading_edge = [0.25, 0.0, 0.0]
chord = 1.0
incidence_deg = 2.0
[[surface.section]]
leading_edge = [0.25, 4.0, 0.0]
chord = 1.0
incidence_deg = 2.0
[[surface]]
name = "tail"
n_chord = 2
chord_spacing = 0.0
n_span = 2
span_spacing = 0.0
mirror = true
[[surface.section]]
leading_edge = [-3.8, 0.0, 0.0]
chord = 0.6
[[surface.section.control]]
name = "elevator"
x_hinge = 0.6
[[surface.section]]
leading_edge = [-3.8, 1.5, 0.0]
chord = 0.6
[[surface.section.control]]
name = "elevator"
x_hinge = 0.6
[[surface]]
name = "fin"
n_chord = 2
chord_spacing = 0.0
n_span = 2
span_spacing = 0.0
[[surface.section]]
leading_edge = [-3.8, 0.0, 0.0]
chord = 0.7
[[surface.section]]
leading_edge = [-4.0, 0.0, -1.2]
chord = 0.5
"#;

/// `--write-aero`: the steady aircraft of `dynstab derivatives --write-aero` gains the unsteady
/// derivatives; `modes` reads the file; at small k the rate terms are near the steady lattice's.
#[test]
fn write_aero_gives_an_aircraft_that_modes_reads() {
    let dir = tempfile::tempdir().unwrap();
    let g = dir.path().join("airplane.toml");
    std::fs::write(&g, AIRPLANE).unwrap();
    let g = g.to_str().unwrap();
    let base = dir.path().join("base.toml");
    let out = dynstab()
        .args(["derivatives", g, "--write-aero", base.to_str().unwrap()])
        .args([
            "--mass", "400", "--ixx", "900", "--iyy", "700", "--izz", "1500",
        ])
        .args(["--speed", "30", "--length-unit", "1", "--alpha", "2"])
        .output()
        .unwrap();
    assert_success(&out);
    let unsteady = dir.path().join("unsteady.toml");
    let v = json(&[
        "oscillate",
        g,
        "--write-aero",
        unsteady.to_str().unwrap(),
        "--base-aircraft",
        base.to_str().unwrap(),
        "--reduced-frequency",
        "0.02",
        "--alpha0",
        "2",
        "--cycles",
        "2",
        "--json",
    ]);
    let d = &v["derivatives"];
    let text = std::fs::read_to_string(&unsteady).unwrap();
    for k in [
        "CL_alphadot",
        "Cm_alphadot",
        "CY_betadot",
        "Cl_betadot",
        "Cn_betadot",
    ] {
        assert!(num(&d[k]).is_finite(), "{k}");
        assert!(text.contains(&format!("{k} = ")), "{k} not in the file");
    }
    // The tail's lag makes Cm_alphadot strongly negative, as in the steady-lattice estimate.
    assert!(num(&d["Cm_alphadot"]) < 0.0, "{d}");
    // At k = 0.02 the q, p and r terms approach the steady lattice's (within 5 %).
    let steady = dynstab::aircraft::Aircraft::load(&base).unwrap();
    let steady = steady.aero.linear().unwrap();
    for k in ["CL_q", "Cm_q", "Cl_p", "Cn_r", "CL_alpha", "Cn_beta"] {
        let (u, s) = (num(&d[k]), steady.get(k).unwrap());
        eprintln!("{k}: unsteady {u:.4}, steady {s:.4}");
        assert!((u / s - 1.0).abs() < 0.05, "{k}: {u} vs {s}");
    }
    let m = json(&["modes", unsteady.to_str().unwrap(), "--json"]);
    assert!(
        m.get("modes").is_some() || m.get("longitudinal").is_some(),
        "{m}"
    );
}
