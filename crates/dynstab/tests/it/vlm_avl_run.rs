//! AVL run cases solved by dynstab as AVL's OPER solves them, against AVL itself (OptVL 2.5.0,
//! vortex core off, CD0 = 0): the distribution's own run files for the geometries dynstab reads
//! (tests/data/avl/ORIGIN.md; all trimmed in lift, pitch, roll and yaw, several with the CG
//! away from the file's reference point), two written for the check (b737_sideslip.run,
//! allegro_given.run) and one trimmed case for every other distribution example dynstab reads
//! (NAME_trim.run: α → CL, and elevator / aileron / rudder → zero pitch / roll / yaw moment
//! where the file has them, at β = 3°); their origin is in their first lines. AVL's numbers were recorded by
//! `tools/crosscheck/check_avl_run.py --record` into tests/data/avl/optvl_run_reference.json,
//! already mapped onto dynstab's names and signs.
//!
//! Compared: the solved α, β and every control deflection, the totals, every stability- and
//! body-axis and control derivative at the solved state, and the neutral point, each to 1e-5
//! relative; the totals include CDi, the Trefftz-plane drag (AVL's CDff); and the span loading
//! (AVL's strip forces) as in vlm_avl_distribution.rs.

use crate::avl_support;

use avl_support::{Comparison, check_recorded_runs, data};
use dynstab::commands::derivatives::run_lattice_case;
use dynstab::io::avl::{read_avl, read_run};
use serde_json::Value;

#[test]
fn run_cases_are_solved_as_avl_solves_them() {
    let text = std::fs::read_to_string(data().join("optvl_run_reference.json")).unwrap();
    let r: Value = serde_json::from_str(&text).unwrap();
    let mut comparison = Comparison::new(1e-5);
    let (mut strip_failures, mut strip_worst) = (Vec::new(), 0.0f64);
    let cases = r["cases"].as_array().unwrap();
    // The distribution's own cases, two written for the check, one trimmed case per other file.
    assert!(cases.len() >= 23);
    // The span loading of each solved (rotating, deflected) state too.
    strip_worst = strip_worst.max(check_recorded_runs(
        cases,
        &one_thread(),
        &mut comparison,
        &mut strip_failures,
        |_, _| {},
    ));
    eprintln!("span loading: worst {strip_worst:.2e}");
    assert!(strip_failures.is_empty(), "{}", strip_failures.join("\n"));
    comparison.finish();
}

#[test]
fn every_run_file_of_the_distribution_reads() {
    // All nine, BODY geometries included (the run file does not depend on the geometry).
    for name in [
        "bd", "bd2", "plane", "supergee", "supra", "supra0", "test", "ttest", "vanilla",
    ] {
        let cases = read_run(&data().join(format!("{name}.run")))
            .unwrap_or_else(|e| panic!("{name}.run: {e}"));
        assert!(!cases.is_empty(), "{name}");
        for c in &cases {
            assert!(c.constraints.len() >= 5, "{name} case {}", c.number);
            assert!(c.mach().is_some() && c.reference_point().is_some());
        }
    }
}

#[test]
fn a_run_case_naming_a_control_the_geometry_lacks_is_refused_with_its_line() {
    // plane.avl has aileron, elevator, rudder; supra0.run also lists flap (line 10).
    let g = read_avl(&data().join("plane.avl")).unwrap();
    let cases = read_run(&data().join("supra0.run")).unwrap();
    let msg = run_lattice_case(g, &cases[0], one_thread())
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("supra0.run") && msg.contains("line 10") && msg.contains("'flap'"),
        "{msg}"
    );
}

/// The solver on one thread, no caps.
fn one_thread() -> dynstab::aero::vlm::Options {
    dynstab::aero::vlm::Options {
        threads: 1,
        ..Default::default()
    }
}
