//! The prescribed wake's far rows grouped into polynomial blocks (`aero::uvlm::far_wake`), with
//! the step's matrices in single precision (`aero::uvlm::compact`), against every row kept on
//! its own, on the same runs: the fitted derivatives agree to 1e-6 of the run's largest.
//!
//! Measured (worst difference / largest derivative; rows → columns per trailing edge): uav
//! pitch k = 0.1, 100 steps per cycle, 6.9e-9 (64 → 16); uav plunge k = 0.5, 40 steps, 1.7e-8
//! (128 → 50); AR-8 plate pitch k = 0.005 at Courant 1 (2,513 steps per cycle), 1.4e-7
//! (160 → 11); uav yaw k_b = 0.3 at Courant 1: see the message. With no exact rows next to the
//! trailing edge the k = 0.005 run diverged (the step-to-step part of the newest rows'
//! strengths, which no smooth block sees, feeds back through the Kutta condition); four exact
//! rows keep it stable.
//!
//! The yaw run takes one to three minutes on 2 cores (every other test of the crate seconds):
//! ignored unless the `slow` feature is on, `cargo test --release --features slow`,
//! as CI runs it.

use crate::uvlm_support;

use dynstab::aero::uvlm::MotionAxis;
use dynstab::estimate::oscillation::{ForcedOscillation, Frequency, OscillationSpec};
use dynstab::geometry::{Geometry, Lattice};
use uvlm_support::plate;

/// Runs `s` grouped and exact; returns the worst difference of any fitted derivative over the
/// largest derivative, and the (grouped, exact) columns per trailing edge.
fn grouped_against_exact(g: &Geometry, s: &OscillationSpec) -> (f64, usize, usize) {
    let l = Lattice::build(g).expect("lattice");
    let grouped = ForcedOscillation::run_lattice(&l, &g.reference, s).expect("grouped");
    let mut e = s.clone();
    e.exact_wake = true;
    let exact = ForcedOscillation::run_lattice(&l, &g.reference, &e).expect("exact");
    let scale = exact
        .fit
        .coefficients
        .values()
        .map(|c| c.in_phase.abs().max(c.out_of_phase.abs()))
        .fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for (name, c) in &exact.fit.coefficients {
        let d = &grouped.fit.coefficients[name];
        worst = worst
            .max((d.in_phase - c.in_phase).abs() / scale)
            .max((d.out_of_phase - c.out_of_phase).abs() / scale);
    }
    (
        worst,
        grouped.history.wake_columns,
        exact.history.wake_columns,
    )
}

fn uav_spec(axis: MotionAxis, k: f64, steps: usize) -> OscillationSpec {
    let mut s = OscillationSpec::new(axis, 1f64.to_radians(), Frequency::Reduced(k));
    s.cycles = 4;
    s.steps_per_cycle = steps;
    s.coarse_check = false;
    s.alpha0 = 2f64.to_radians();
    s.speed = 20.0;
    s
}

fn check(tag: &str, g: &Geometry, s: &OscillationSpec, fewer_than: usize) {
    let (worst, grouped, exact) = grouped_against_exact(g, s);
    eprintln!("{tag}: worst {worst:.2e}; {exact} rows as {grouped} columns");
    assert!(worst < 1e-6, "{tag}: {worst:e}");
    assert!(
        grouped <= fewer_than && exact > grouped,
        "{tag}: {grouped} of {exact}"
    );
}

#[test]
fn grouped_pitch_and_plunge_of_the_uav_equal_the_exact_wake() {
    let g = Geometry::load("uav").expect("built-in");
    check(
        "uav pitch k 0.1",
        &g,
        &uav_spec(MotionAxis::Pitch, 0.1, 100),
        20,
    );
    check(
        "uav plunge k 0.5",
        &g,
        &uav_spec(MotionAxis::Plunge, 0.5, 40),
        60,
    );
}

#[test]
#[cfg_attr(
    not(feature = "slow"),
    ignore = "slow: cargo test --release --features slow"
)]
fn grouped_yaw_of_the_uav_at_courant_one_equals_the_exact_wake() {
    let g = Geometry::load("uav").expect("built-in");
    let l = Lattice::build(&g).expect("lattice");
    let mut s = uav_spec(MotionAxis::Yaw, 0.3, 0);
    s.cycles = 2;
    s.steps_per_cycle = s.steps_for_courant(&l, &g.reference, 1.0).expect("steps");
    check("uav yaw k_b 0.3, Courant 1", &g, &s, 40);
}

#[test]
fn grouped_slow_pitch_of_a_plate_at_courant_one_equals_the_exact_wake() {
    // The run that diverged with no exact rows: 2,513 steps per cycle, a 40-chord wake.
    let g = plate(1.0, 8.0, 6, 4, 0.0);
    let mut s = OscillationSpec::new(
        MotionAxis::Pitch,
        0.5f64.to_radians(),
        Frequency::Reduced(0.005),
    );
    s.cycles = 2;
    s.steps_per_cycle = 2513;
    s.coarse_check = false;
    s.wake_length_chords = 40.0;
    check("plate pitch k 0.005", &g, &s, 30);
}
