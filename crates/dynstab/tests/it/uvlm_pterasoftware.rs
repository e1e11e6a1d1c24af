//! The unsteady lattice against an independent UVLM on one identical finite-wing case:
//! PteraSoftware 5.1.0, recorded once (`tests/data/pterasoftware/pitch_ar8.json`, script
//! `tools/crosscheck/pterasoftware/pitch_ar8.py`): AR-8 flat plate, chord 1 m, 6 chordwise ×
//! 24 spanwise uniform panels, pitch ±1° about the quarter chord, α0 = 0, k = ωc/2V = 0.2,
//! V = 10 m/s, prescribed wake, 3 cycles, the last one fitted.
//!
//! What is compared (docs/uvlm.md, "PteraSoftware"): the in-phase CL_theta, which both codes
//! settle on within a few per cent, and each code's time-step study of the out-of-phase
//! (damping) terms, which both move with the steps per cycle at fixed panels.

use crate::uvlm_support;

use dynstab::aero::uvlm::MotionAxis;
use dynstab::estimate::oscillation::ForcedOscillation;
use serde_json::Value;
use uvlm_support::{derivs, plate, spec};

/// ((CL in, out), (Cm in, out)).
type Derivs = ((f64, f64), (f64, f64));

fn reference() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/pterasoftware/pitch_ar8.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// dynstab on the identical case at `steps` per cycle (wake kept 20 chords, beyond which the
/// derivatives change by < 0.05 %, tests/uvlm_properties.rs); returns ((CL in, out), (Cm in,
/// out)) and the stepping seconds.
fn dynstab_case(steps: usize, nc: usize, n_half: usize) -> (Derivs, f64) {
    let g = plate(1.0, 8.0, n_half, nc, 0.0);
    let mut s = spec(MotionAxis::Pitch, 1f64.to_radians(), 0.2, 3, steps);
    s.speed = 10.0;
    s.wake_length_chords = 20.0;
    let r = ForcedOscillation::run(&g, &s).unwrap();
    (
        (derivs(&r, "CL"), derivs(&r, "Cm")),
        r.solver.stepping_s + r.solver.setup_s,
    )
}

/// One recorded PteraSoftware run: steps per cycle, (CL in, out), (Cm in, out), s per step.
fn recorded(r: &Value) -> (usize, (f64, f64), (f64, f64), f64) {
    let f = |c: &str, k: &str| r[c][k].as_f64().unwrap();
    (
        r["steps_per_cycle"].as_u64().unwrap() as usize,
        (f("CL", "in_phase"), f("CL", "out_of_phase")),
        (f("Cm", "in_phase"), f("Cm", "out_of_phase")),
        r["s_per_step"].as_f64().unwrap(),
    )
}

/// In-phase: dynstab's CL_theta within 4 % of PteraSoftware's at the same steps per cycle
/// (2.6–3.4 % measured, dynstab lower). Out-of-phase: from 40 to 240 steps PteraSoftware's CL
/// damping grows sixfold (0.66 → 4.17) and its Cm damping changes sign, while dynstab's moves
/// by 12 % and 4 % (3.62 → 4.06, −1.76 → −1.82); at 240 steps, the finest of both studies, the
/// two agree within 5 % (CL 2.7 %, Cm 1.3 % measured). The full table is in docs/uvlm.md.
#[test]
fn pitching_ar8_plate_against_pterasoftware() {
    let pt = reference();
    let runs: Vec<_> = pt["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(recorded)
        .collect();
    let mut ours = Vec::new();
    for &(steps, pcl, pcm, _) in runs.iter().filter(|r| [40, 120, 240].contains(&r.0)) {
        let ((cl, cm), secs) = dynstab_case(steps, 6, 12);
        eprintln!(
            "{steps:>4} steps: PteraSoftware CL {pcl:.4?} Cm {pcm:.4?} | dynstab CL {cl:.4?} \
             Cm {cm:.4?} ({secs:.2} s)"
        );
        assert!(
            rel(cl.0, pcl.0) < 0.04,
            "{steps}: CL in-phase {} vs {}",
            cl.0,
            pcl.0
        );
        ours.push((cl, cm));
    }
    let (first, last) = (ours[0], ours[ours.len() - 1]);
    let fine = runs.iter().find(|r| r.0 == 240).unwrap();
    // dynstab's own time-step study: the damping moves by less than 15 % (CL) and 8 % (Cm)
    // from 40 to 240 steps.
    assert!(rel(first.0.1, last.0.1) < 0.15, "{first:?} {last:?}");
    assert!(rel(first.1.1, last.1.1) < 0.08, "{first:?} {last:?}");
    // At the finest step of both: within 5 %.
    assert!(
        rel(last.0.1, fine.1.1) < 0.05,
        "{} vs {}",
        last.0.1,
        fine.1.1
    );
    assert!(
        rel(last.1.1, fine.2.1) < 0.05,
        "{} vs {}",
        last.1.1,
        fine.2.1
    );
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The longer studies quoted in docs/uvlm.md (about 3 minutes): dynstab at 80 and 160 steps,
/// at 480 and 960 steps per cycle on the same panels, and at Courant 1 on 12 and 24 chordwise
/// panels.
/// `cargo test --release -p dynstab --test it uvlm_pterasoftware:: -- --ignored --nocapture`
#[test]
#[ignore = "slow (minutes): the figures of docs/uvlm.md"]
fn pterasoftware_case_long_studies() {
    for steps in [80, 160, 480, 960] {
        let ((cl, cm), secs) = dynstab_case(steps, 6, 12);
        eprintln!("{steps:>4} steps, 6 chordwise: CL {cl:.4?} Cm {cm:.4?} ({secs:.2} s)");
    }
    for nc in [6, 12, 24] {
        let steps = (std::f64::consts::PI / 0.2 * nc as f64).round() as usize;
        let ((cl, cm), secs) = dynstab_case(steps, nc, 12);
        eprintln!(
            "Courant 1, {nc} chordwise, {steps} steps: CL {cl:.4?} Cm {cm:.4?} ({secs:.2} s)"
        );
    }
}
