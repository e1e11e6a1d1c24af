//! RK4 6-DOF throughput on seed2-fighter, single thread (goal: ≥ 2 million steps/s).
//!
//! `cargo bench --bench simulate`. Two figures: the bare integrator step (equations of motion +
//! RK4, the inner loop) and a whole `simulate` run with 3-2-1-1 inputs, output sampling every
//! step and divergence checks.

use divan::counter::ItemsCount;
use dynstab::aircraft::Aircraft;
use dynstab::dynamics::equations::euler_derivative;
use dynstab::dynamics::state::EulerVector;
use dynstab::dynamics::{
    Calm, ControlSchedule, InputSignal, RigidBody, SimulationOptions, State, simulate,
};
use dynstab::numerics::ode::rk4_step;

/// The built-in's linear derivative model as its concrete type, as `Scenario::run` flies it.
fn linear_model(ac: &Aircraft) -> dynstab::aero::LinearDerivatives {
    // The benchmark aircraft is a built-in with a linear derivative model.
    *ac.aero.linear().expect("linear built-in")
}

fn main() {
    divan::main();
}

const STEPS: usize = 100_000;

#[divan::bench]
fn rk4_steps(bencher: divan::Bencher) {
    let ac = Aircraft::load_named_or_file("seed2-fighter").unwrap();
    let body = RigidBody::new(&ac, linear_model(&ac), 2000.0);
    let controls = dynstab::aero::Controls {
        elevator: 0.01,
        aileron: 0.02,
        rudder: -0.01,
        thrust_change: 0.0,
        throttle: 0.0,
    };
    let x0 = State {
        u: 296.0,
        altitude: 2400.0,
        ..State::default()
    }
    .to_vector();
    bencher.counter(ItemsCount::new(STEPS)).bench(|| {
        let f = |_t: f64, x: &EulerVector| euler_derivative(&body, x, &controls, [0.0; 3]).0;
        let mut x = x0;
        for i in 0..STEPS {
            x = rk4_step(&f, i as f64 * 0.001, &x, 0.001);
        }
        divan::black_box(x)
    });
}

#[divan::bench]
fn simulate_run(bencher: divan::Bencher) {
    let ac = Aircraft::load_named_or_file("seed2-fighter").unwrap();
    let body = RigidBody::new(&ac, linear_model(&ac), 2000.0);
    let schedule = ControlSchedule {
        signals: vec![
            InputSignal::parse_short("aileron:3211:2:1").unwrap(),
            InputSignal::parse_short("rudder:3211:2:1").unwrap(),
        ],
        ..Default::default()
    };
    let initial = State {
        u: 296.0,
        altitude: 2400.0,
        ..State::default()
    };
    let opts = SimulationOptions {
        duration: 20.0,
        dt: 0.001,
        ..Default::default()
    };
    bencher
        .counter(ItemsCount::new(20_000usize))
        .bench(|| simulate(&body, &initial, &schedule, &Calm, &opts).unwrap());
}
