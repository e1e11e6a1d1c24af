//! The unsteady lattice's guards through the library (issue 22, items 1, 6, 12): `prepare`
//! refuses oversized runs in milliseconds, a NOALBE surface is driven by induced velocities
//! alone as in the steady lattice, `--write-aero` refers its derivatives to the base
//! aircraft's reference and honours the pivot and the coarse check, and a JSON request gets
//! the command line's conflict checks.

use std::time::{Duration, Instant};

use dynstab::aero::uvlm::MotionAxis;
use dynstab::commands::derivatives::{self, DerivativesRequest};
use dynstab::commands::input::VortexCoreChoice;
use dynstab::commands::oscillate::{self, OscillateRequest};
use dynstab::commands::parse_request;

fn data(name: &str) -> String {
    format!("{}/tests/data/avl/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// AR-8 flat plate, 2 chordwise × 3 strips per half.
const PLATE: &str = include_str!("../data/plate-ar8-2x3.toml");

fn pitch(geometry: &str) -> OscillateRequest {
    OscillateRequest {
        geometry: geometry.into(),
        axis: Some(MotionAxis::Pitch),
        amplitude: Some(1.0),
        reduced_frequency: vec![0.2],
        ..OscillateRequest::default()
    }
}

#[test]
fn prepare_refuses_oversized_runs_in_milliseconds_and_sizes_ordinary_ones() {
    let dir = tempfile::tempdir().unwrap();
    let g = dir.path().join("plate.toml");
    std::fs::write(&g, PLATE).unwrap();
    let g = g.to_str().unwrap();
    for request in [
        OscillateRequest {
            reduced_frequency: vec![1e5],
            ..pitch(g)
        },
        OscillateRequest {
            reduced_frequency: Vec::new(),
            frequency: vec![1.0],
            speed: Some(1e-300),
            ..pitch(g)
        },
    ] {
        let start = Instant::now();
        let e = oscillate::prepare(&request).unwrap_err().to_string();
        assert!(start.elapsed() < Duration::from_secs(1), "{e}");
        assert!(
            e.contains("needs about") && e.contains("--max-memory GIB (default 4 GiB)"),
            "{e}"
        );
    }
    // An ordinary run: its steps counted for the progress bar (4 cycles of 24 steps and the
    // check at 12, each with its initial row), well inside the caps.
    let p = oscillate::prepare(&OscillateRequest {
        steps_per_cycle: Some(24),
        ..pitch(g)
    })
    .unwrap();
    assert_eq!(p.total_steps, (4 * 24 + 1) + (4 * 12 + 1));
    assert!(p.estimate.memory_bytes < 1 << 26, "{:?}", p.estimate);
    assert!(p.estimate.cpu_seconds < 1.0, "{:?}", p.estimate);
    assert!(p.warnings.iter().all(|w| w.is_empty()));
}

#[test]
fn a_json_request_gets_the_conflict_checks_naming_both_flags() {
    let json = r#"{"geometry": "uav", "axis": "pitch", "motion_file": "m.csv", "speed": 10,
                   "cycles": 3}"#;
    let request: OscillateRequest = parse_request(json).unwrap();
    assert_eq!(
        oscillate::run(&request).unwrap_err().to_string(),
        "--cycles cannot be given with --motion-file: the motion file sets the motion (its \
         values, its length and its sampling step)"
    );
}

/// noalbe.avl: a wing and, 0.8 below it, its mirror image marked NOALBE (driven by the induced
/// velocities alone). At k = 0.01 the unsteady lattice's in-phase pitch derivative
/// CL_alpha − k²CL_qdot is the steady lattice's CL_alpha (same singular kernel) within 2 %;
/// driving the NOALBE surface by the motion, as before, gave about twice the steady value.
#[test]
fn a_noalbe_surface_is_not_driven_by_the_motion_so_the_steady_and_unsteady_lift_slopes_agree() {
    let avl = data("noalbe.avl");
    let steady = derivatives::run(&DerivativesRequest {
        geometry: avl.clone(),
        vortex_core: VortexCoreChoice::Off,
        ..DerivativesRequest::default()
    })
    .unwrap();
    let cl_alpha = steady.document.stability_axes["CL_alpha"];
    let outcome = oscillate::run(&OscillateRequest {
        reduced_frequency: vec![0.01],
        cycles: Some(2),
        steps_per_cycle: Some(48),
        no_coarse_check: true,
        ..pitch(&avl)
    })
    .unwrap();
    let unsteady = outcome.runs[0].fit.coefficients["CL"].in_phase;
    let rel = (unsteady / cl_alpha - 1.0).abs();
    assert!(
        rel < 0.02,
        "unsteady {unsteady} vs steady CL_alpha {cl_alpha}: {rel:.4}"
    );
}

#[test]
fn write_aero_refers_its_derivatives_to_the_base_reference_and_honours_pivot_and_coarse_check() {
    let dir = tempfile::tempdir().unwrap();
    let g = dir.path().join("plate.toml");
    std::fs::write(&g, PLATE).unwrap();
    let request = OscillateRequest {
        geometry: g.to_str().unwrap().into(),
        reduced_frequency: vec![0.1],
        cycles: Some(2),
        steps_per_cycle: Some(24),
        base_aircraft: Some("navion".into()),
        ..OscillateRequest::default()
    };
    let w = oscillate::unsteady_aircraft(&request).unwrap();
    let r = &w.aircraft.reference;
    // Navion's S, c, b against the plate's 8 m², 1 m, 8 m: rescaled, with a note.
    let (s, c, b) = (8.0 / r.area, 1.0 / r.chord, 8.0 / r.span);
    let d = &w.document.derivatives;
    let plunge = &w.document.runs["plunge"];
    let cases = [
        ("CL_alpha", plunge["CL"].0 * s),
        ("Cm_alpha", plunge["Cm"].0 * s * c),
        ("CL_alphadot", plunge["CL"].1 * s * c),
        ("Cl_beta", w.document.runs["lateral"]["Cl"].0 * s * b),
    ];
    for (name, want) in cases {
        assert!(
            (d[name] - want).abs() <= 1e-12 * want.abs(),
            "{name}: {} vs {want}",
            d[name]
        );
        assert_eq!(
            w.aircraft.aero.linear().unwrap().get(name).unwrap(),
            d[name]
        );
    }
    // The fits' standard errors come along, split and rescaled as the values: σ(CL_alpha) is
    // the plunge fit's in-phase σ × S ratio; σ(Cm_q) = √(σ_pitch,out² + σ_plunge,out²)·S c c
    // (Cm_q = pitch − plunge out-of-phase, two independent fits).
    let u = &w.aircraft.uncertainty;
    let e = &w.document.standard_errors;
    let (pl, pi) = (e["plunge"]["CL"], e["pitch"]["Cm"]);
    assert!((u.sigma("CL_alpha") - pl.0 * s).abs() <= 1e-12 * pl.0 * s);
    let cm_q = pi.1.hypot(e["plunge"]["Cm"].1) * s * c * c;
    assert!(
        (u.sigma("Cm_q") - cm_q).abs() <= 1e-12 * cm_q,
        "{} vs {cm_q}",
        u.sigma("Cm_q")
    );
    assert!(u.sigma("Cm_q") > 0.0);
    assert!(u.source.as_deref().unwrap_or("").contains("oscillate"));
    let notes = w.document.notes.join("\n");
    assert!(notes.contains("the derivatives are rescaled"), "{notes}");
    assert!(
        notes.contains("coarser-step check (half the steps per cycle)"),
        "{notes}"
    );
    // --no-coarse-check and --pivot are honoured: no check, and Cm_q about another point.
    let w2 = oscillate::unsteady_aircraft(&OscillateRequest {
        no_coarse_check: true,
        pivot: Some([0.5, 0.0, 0.0]),
        ..request
    })
    .unwrap();
    assert!(
        w2.document
            .notes
            .iter()
            .any(|n| n == "no coarser-step check was run")
    );
    let (q1, q2) = (d["Cm_q"], w2.document.derivatives["Cm_q"]);
    assert!((q1 - q2).abs() > 1e-3 * q1.abs(), "{q1} vs {q2}");
}
