//! Engine models in the 6-DOF: the thrust table with a first-order lag, trim for throttle,
//! the engine state in the linearization, and the engine's angular momentum.

use std::sync::Arc;

use dynstab::aero::Controls;
use dynstab::aircraft::{Aircraft, Propulsion};
use dynstab::dynamics::equations::euler_derivative;
use dynstab::dynamics::simulate::simulate_with_engine;
use dynstab::dynamics::{Calm, ControlSchedule, RigidBody, SimulationOptions, State};
use dynstab::linear::linearize;
use dynstab::propulsion::{PropulsionModel, PropulsionOutput, ThrustTable};
use dynstab::trim::{TrimTarget, trim};

const TAU: f64 = 1.5;
const MAX_THRUST: f64 = 4000.0;

/// The navion with a thrust table linear in throttle (0 → 0 N, 1 → 4000 N) and lag τ.
fn navion_with_engine() -> Aircraft {
    let mut ac = Aircraft::load_named_or_file("navion").unwrap();
    let table = ThrustTable::new(
        "test",
        vec![0.0, 1.0],
        None,
        None,
        vec![0.0, MAX_THRUST],
        Some(TAU),
    )
    .unwrap();
    ac.propulsion = Propulsion::Model(Arc::new(table));
    ac.validate().unwrap();
    ac
}

#[test]
fn trim_solves_for_throttle_and_matches_the_simple_thrust_trim() {
    let simple = Aircraft::load_named_or_file("navion").unwrap();
    let engine = navion_with_engine();
    let a = trim(&simple, &TrimTarget::level(&simple)).unwrap();
    let b = trim(&engine, &TrimTarget::level(&engine)).unwrap();
    let throttle = b.throttle.unwrap();
    assert!(
        (throttle * MAX_THRUST - a.thrust).abs() < 1e-6 * a.thrust,
        "{throttle}"
    );
    assert!((b.thrust - a.thrust).abs() < 1e-6 * a.thrust);
    assert!((b.alpha - a.alpha).abs() < 1e-10 && b.max_residual() < 1e-8);
    // A 20° climb needs W sin γ ≈ 4180 N plus drag, beyond the 4000 N at full throttle.
    let steep = trim(
        &engine,
        &TrimTarget {
            flight_path_angle: 20f64.to_radians(),
            ..TrimTarget::level(&engine)
        },
    );
    let e = steep.unwrap_err().to_string();
    assert!(e.contains("throttle"), "{e}");
}

#[test]
fn a_throttle_step_gives_thrust_approaching_the_table_value_as_one_minus_exp() {
    let ac = navion_with_engine();
    let t = trim(&ac, &TrimTarget::level(&ac)).unwrap();
    let throttle0 = t.throttle.unwrap();
    let step = 0.2;
    let body = RigidBody::new(&ac, ac.aero.clone(), 0.0);
    let schedule = ControlSchedule {
        offset: Controls {
            elevator: t.elevator,
            throttle: throttle0 + step,
            ..Controls::default()
        },
        ..ControlSchedule::default()
    };
    let options = SimulationOptions {
        duration: 6.0,
        dt: 0.01,
        ..SimulationOptions::default()
    };
    // The engine starts in equilibrium at the trim throttle; the throttle steps at t = 0.
    let run =
        simulate_with_engine(&body, &t.state(), &[throttle0], &schedule, &Calm, &options).unwrap();
    let (t0, t1) = (throttle0 * MAX_THRUST, (throttle0 + step) * MAX_THRUST);
    for s in &run.samples {
        let analytic = t1 + (t0 - t1) * (-s.t / TAU).exp();
        assert!(
            (s.thrust - analytic).abs() < 1e-7 * t1,
            "t = {}: {} vs {analytic}",
            s.t,
            s.thrust
        );
    }
    // The aircraft responds: it speeds up under the extra thrust.
    let last = run.samples.last().unwrap();
    assert!(last.state.u > run.samples[0].state.u);
}

#[test]
fn the_engine_lag_is_a_longitudinal_state_with_eigenvalue_minus_one_over_tau() {
    let ac = navion_with_engine();
    let l = linearize(&ac, &TrimTarget::level(&ac)).unwrap();
    assert_eq!(l.longitudinal.states, ["u", "w", "q", "theta", "engine"]);
    let eig = l.longitudinal.a.complex_eigenvalues();
    assert!(
        eig.iter()
            .any(|z| (z.re + 1.0 / TAU).abs() < 1e-6 && z.im.abs() < 1e-9),
        "{eig:?}"
    );
    // The throttle input drives the engine state at 1/τ.
    assert!((l.longitudinal.b[(4, 1)] - 1.0 / TAU).abs() < 1e-6);
}

/// An engine with constant angular momentum (a spinning rotor along body x) and no thrust.
#[derive(Debug)]
struct Rotor(f64);

impl PropulsionModel for Rotor {
    fn output(&self, _: f64, _: &[f64], _: f64, _: f64) -> PropulsionOutput {
        PropulsionOutput {
            thrust: 0.0,
            angular_momentum: [self.0, 0.0, 0.0],
        }
    }
}

#[test]
fn engine_angular_momentum_adds_minus_omega_cross_h_to_the_moments() {
    let plain = {
        let mut ac = Aircraft::load_named_or_file("seed2-fighter").unwrap();
        ac.propulsion = Propulsion::Model(Arc::new(Rotor(0.0)));
        ac
    };
    let h = 5000.0;
    let mut spinning = plain.clone();
    spinning.propulsion = Propulsion::Model(Arc::new(Rotor(h)));
    let (q, r) = (0.2, -0.3);
    let x = State {
        u: 296.0,
        w: 10.0,
        p: 0.1,
        q,
        r,
        altitude: 2400.0,
        ..State::default()
    }
    .to_vector();
    let c = Controls::default();
    let d0 = euler_derivative(
        &RigidBody::new(&plain, plain.aero.clone(), 0.0),
        &x,
        &c,
        [0.0; 3],
    )
    .0;
    let d1 = euler_derivative(
        &RigidBody::new(&spinning, spinning.aero.clone(), 0.0),
        &x,
        &c,
        [0.0; 3],
    )
    .0;
    // −ω × (h, 0, 0) = (0, −r h, q h): pitch gets −r h / Iyy, roll and yaw share q h through the
    // inverse inertia (Γ = Ixx Izz − Ixz²).
    let m = &plain.mass;
    let gamma = m.Ixx * m.Izz - m.Ixz * m.Ixz;
    let n = q * h;
    assert!(((d1[4] - d0[4]) - (-r * h / m.Iyy)).abs() < 1e-12);
    assert!(((d1[3] - d0[3]) - m.Ixz * n / gamma).abs() < 1e-12);
    assert!(((d1[5] - d0[5]) - m.Ixx * n / gamma).abs() < 1e-12);
    for i in [0, 1, 2, 6, 7, 8, 9, 10, 11] {
        assert_eq!(d1[i], d0[i]);
    }
}

#[test]
fn the_thrust_table_is_read_from_the_aircraft_file() {
    let text = include_str!("../../../../examples/navion.toml").replace(
        "[propulsion]\nthrust = \"trim\"",
        "[propulsion.table]\nthrottle = [0.0, 0.5, 1.0]\naltitude = [0.0, 3000.0]\n\
         thrust = [[0.0, 0.0], [2000.0, 1500.0], [4000.0, 3000.0]]\ntime_constant = 1.5",
    );
    let ac = Aircraft::from_toml_str(&text, "engine.toml").unwrap();
    let Propulsion::Model(engine) = &ac.propulsion else {
        panic!("an engine model expected")
    };
    assert_eq!(engine.state_count(), 1);
    assert!((engine.output(0.0, &[0.75], 1500.0, 0.2).thrust - 2625.0).abs() < 1e-9);
    let bad = text.replace("[2000.0, 1500.0]", "[2000.0]");
    let e = Aircraft::from_toml_str(&bad, "engine.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("propulsion.table.thrust"), "{e}");
    let both = text.replace(
        "[propulsion.table]",
        "[propulsion]\nthrust = 10.0\n[propulsion.table]",
    );
    assert!(Aircraft::from_toml_str(&both, "engine.toml").is_err());
}
