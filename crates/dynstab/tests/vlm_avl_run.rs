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

mod avl_support;

use avl_support::{Comparison, analysis_value, check_strips, data};
use dynstab::io::avl::{read_avl, read_run, select_case};
use dynstab::report::run_lattice_case;
use serde_json::Value;

/// dynstab's value for a reference key: the analysis' (`avl_support::analysis_value`), or the
/// solved case's `solve alpha_deg`, `solve beta_deg`, `solve d_CONTROL` (degrees).
fn ours(run: &dynstab::report::LatticeRun, key: &str) -> Option<f64> {
    let rc = run.run_case.as_ref()?;
    match key.split_once(' ')? {
        ("solve", "alpha_deg") => Some(rc.alpha_deg),
        ("solve", "beta_deg") => Some(rc.beta_deg),
        ("solve", name) => rc.deflections_deg.get(name.strip_prefix("d_")?).copied(),
        _ => analysis_value(&run.analysis, key),
    }
}

#[test]
fn run_cases_are_solved_as_avl_solves_them() {
    let text = std::fs::read_to_string(data().join("optvl_run_reference.json")).unwrap();
    let r: Value = serde_json::from_str(&text).unwrap();
    let mut comparison = Comparison::new(1e-5);
    let (mut strip_failures, mut strip_worst) = (Vec::new(), 0.0f64);
    let cases = r["cases"].as_array().unwrap();
    // The distribution's own cases, two written for the check, one trimmed case per other file.
    assert!(cases.len() >= 23);
    for c in cases {
        let (avl, run, number) = (
            c["avl"].as_str().unwrap(),
            c["run"].as_str().unwrap(),
            c["case"].as_u64().unwrap() as usize,
        );
        let g = read_avl(&data().join(format!("{avl}.avl"))).unwrap();
        let cases = read_run(&data().join(run)).unwrap();
        let case = select_case(&cases, Some(number)).unwrap();
        let solved =
            run_lattice_case(g, case, one_thread()).unwrap_or_else(|e| panic!("{run}: {e}"));
        let values = c["values"].as_object().unwrap();
        let label = format!("{run} case {number}");
        comparison.case(&label, values, |k| ours(&solved, k));
        // The span loading of the solved (rotating, deflected) state, as the distribution test.
        let worst = check_strips(
            &label,
            &solved.analysis,
            &c["strips"],
            1e-5,
            &mut strip_failures,
        );
        strip_worst = strip_worst.max(worst);
    }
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
