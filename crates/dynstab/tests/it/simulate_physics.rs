//! 6-DOF simulation against independent references: analytic solutions, a scipy (DOP853,
//! rtol 1e-12) solution of the same equations written independently in Python
//! (tools/crosscheck/check_simulate.py, committed as tests/data/seed2_scipy_*.csv), symmetry
//! and invariants.

use dynstab::aero::LinearDerivatives;
use dynstab::aircraft::{Aircraft, Propulsion, Thrust};
use dynstab::dynamics::{
    Attitude, Calm, ControlSchedule, DegreesOfFreedom, InputSignal, Integrator, RigidBody,
    SimulationOptions, State, simulate,
};
use dynstab::io::table::Table;
use dynstab::scenario::Scenario;
use dynstab::trim::{TrimTarget, trim};

fn seed2() -> Aircraft {
    Aircraft::load_named_or_file("seed2-fighter").unwrap()
}

fn schedule(specs: &[&str]) -> ControlSchedule {
    ControlSchedule {
        signals: specs
            .iter()
            .map(|s| InputSignal::parse_short(s).unwrap())
            .collect(),
        ..Default::default()
    }
}

/// An aircraft with no aerodynamics except what `set` gives it.
fn bare(set: impl Fn(&mut LinearDerivatives)) -> Aircraft {
    let mut a = seed2();
    let mut d = LinearDerivatives::default();
    set(&mut d);
    a.aero = d.into();
    a.propulsion = Propulsion::Simple(Thrust::Constant(0.0));
    a
}

#[test]
fn agrees_with_scipy_reference_to_1e4_of_each_range() {
    let cases = [
        ("case1a_elevator", vec!["elevator:3211:6:1"]),
        ("case1b_aileron", vec!["aileron:3211:6:1"]),
        (
            "case1d_aileron_rudder",
            vec!["aileron:3211:6:1", "rudder:3211:6:1"],
        ),
    ];
    let names = [
        "u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "north", "east", "altitude",
    ];
    for (case, inputs) in cases {
        let path = format!(
            "{}/tests/data/seed2_scipy_{case}.csv",
            env!("CARGO_MANIFEST_DIR")
        );
        let reference = Table::read(std::path::Path::new(&path)).unwrap();
        let mut scenario = Scenario::new(seed2());
        scenario.schedule = schedule(&inputs);
        let traj = scenario.run().unwrap().trajectory;
        let t_ref = reference.require("t").unwrap();
        for name in names {
            let want = reference.require(name).unwrap();
            let range = want.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                - want.iter().cloned().fold(f64::INFINITY, f64::min);
            for (i, &t) in t_ref.iter().enumerate() {
                let k = (t / 0.01).round() as usize;
                let s = &traj.samples[k].state;
                let got = match name {
                    "u" => s.u,
                    "v" => s.v,
                    "w" => s.w,
                    "p" => s.p,
                    "q" => s.q,
                    "r" => s.r,
                    "phi" => s.phi,
                    "theta" => s.theta,
                    "psi" => s.psi,
                    "north" => s.north,
                    "east" => s.east,
                    _ => s.altitude,
                };
                // The issue's criterion: 1e-4 of each state's range at dt = 0.01 s (RK4).
                // States that do not move must stay put to 1e-9.
                let tol = if range > 1e-9 { 1e-4 * range } else { 1e-9 };
                assert!(
                    (got - want[i]).abs() <= tol,
                    "{case} {name} t={t}: {got} vs {}",
                    want[i]
                );
            }
        }
    }
}

#[test]
fn free_fall_without_aerodynamics_is_exact() {
    let ac = bare(|_| {});
    let body = RigidBody::new(&ac, ac.aero.clone(), 0.0);
    let initial = State {
        u: 100.0,
        altitude: 3000.0,
        ..State::default()
    };
    let opts = SimulationOptions {
        duration: 5.0,
        ..Default::default()
    };
    let traj = simulate(&body, &initial, &ControlSchedule::default(), &Calm, &opts).unwrap();
    let g = dynstab::atmosphere::G0;
    for s in &traj.samples {
        // u constant, w = g t, h = h0 − g t²/2, x = u t: RK4 integrates polynomials of degree ≤ 4
        // exactly, so only rounding remains.
        assert!((s.state.u - 100.0).abs() < 1e-9);
        assert!((s.state.w - g * s.t).abs() < 1e-9);
        assert!((s.state.altitude - (3000.0 - 0.5 * g * s.t * s.t)).abs() < 1e-8);
        assert!((s.state.north - 100.0 * s.t).abs() < 1e-8);
        assert_eq!(s.state.theta, 0.0);
    }
}

#[test]
fn pure_roll_damping_is_an_exponential() {
    // Only Cl_p: with u held (lateral-only run) ṗ = q̄Sb·Cl_p·(pb/2V)/Ixx = λp,
    // λ = ρ V S b² Cl_p / (4 Ixx). A small p0 keeps the sideslip that gravity induces through
    // the bank angle (and with it the change of V) below 1e-9 relative.
    let mut ac = bare(|a| a.Cl_p = -0.5);
    // Without Ixz, ṗ = L/Ixx exactly (with it, L/(Ixx − Ixz²/Izz) and a coupled ṙ).
    ac.mass.Ixz = 0.0;
    let body = RigidBody::new(&ac, ac.aero.clone(), 0.0);
    let v = 296.0;
    let initial = State {
        u: v,
        p: 1e-3,
        altitude: 2400.0,
        ..State::default()
    };
    // dt = 1 ms keeps RK4's truncation error, ~(λ dt)^5/120 per step, below 1e-12.
    let opts = SimulationOptions {
        duration: 3.0,
        dt: 0.001,
        dof: DegreesOfFreedom::Lateral,
        ..Default::default()
    };
    let traj = simulate(&body, &initial, &ControlSchedule::default(), &Calm, &opts).unwrap();
    let lambda = 1.225 * v * 64.0 * 21.5f64.powi(2) * -0.5 / (4.0 * 189367.2);
    for s in &traj.samples {
        let exact = 1e-3 * (lambda * s.t).exp();
        assert!(
            (s.state.p - exact).abs() < 1e-8 * 1e-3,
            "t {}: {} vs {exact}",
            s.t,
            s.state.p
        );
    }
}

#[test]
fn a_trimmed_aircraft_stays_trimmed() {
    for name in ["seed2-fighter", "navion"] {
        let ac = Aircraft::load_named_or_file(name).unwrap();
        let mut scenario = Scenario::new(ac);
        scenario.start_from_trim = true;
        scenario.options.duration = 30.0;
        let result = scenario.run().unwrap();
        let t0 = result.trim.unwrap();
        for s in &result.trajectory.samples {
            // Residual accelerations < 1e-12 leave drifts far below these bounds in 30 s.
            assert!((s.air.alpha - t0.alpha).abs() < 1e-9, "{name}");
            assert!((s.air.airspeed - t0.speed).abs() < 1e-7, "{name}");
            assert!((s.state.altitude - t0.altitude).abs() < 1e-6, "{name}");
        }
    }
}

#[test]
fn restricted_runs_leave_the_other_states_untouched() {
    let mut scenario = Scenario::new(seed2());
    scenario.schedule = schedule(&["elevator:3211:6:1", "aileron:3211:6:1", "rudder:3211:6:1"]);
    scenario.options.dof = DegreesOfFreedom::Longitudinal;
    let traj = scenario.run().unwrap().trajectory;
    for s in &traj.samples {
        let x = &s.state;
        assert_eq!(
            [x.v, x.p, x.r, x.phi, x.psi, x.east],
            [0.0; 6],
            "t = {}",
            s.t
        );
    }
    assert!(traj.samples.last().unwrap().state.q.abs() > 0.0);
    scenario.options.dof = DegreesOfFreedom::Lateral;
    let traj = scenario.run().unwrap().trajectory;
    for s in &traj.samples {
        let x = &s.state;
        assert_eq!(
            [x.u, x.w, x.q, x.theta, x.altitude],
            [296.0, 0.0, 0.0, 0.0, 2400.0]
        );
    }
    assert!(traj.samples.iter().any(|s| s.state.p.abs() > 0.1));
}

#[test]
fn quaternion_attitude_matches_euler_and_keeps_its_norm() {
    let ac = seed2();
    let body = RigidBody::new(&ac, ac.aero.clone(), 2000.0);
    let initial = State {
        u: 296.0,
        altitude: 2400.0,
        ..State::default()
    };
    let sched = schedule(&[
        "aileron:3211:6:1",
        "rudder:3211:6:1",
        "elevator:doublet:2:1",
    ]);
    let mut opts = SimulationOptions::default();
    let euler = simulate(&body, &initial, &sched, &Calm, &opts).unwrap();
    opts.attitude = Attitude::Quaternion;
    let quat = simulate(&body, &initial, &sched, &Calm, &opts).unwrap();
    for (a, b) in euler.samples.iter().zip(&quat.samples) {
        // Two discretisations of the same motion: both RK4 at 0.01 s, errors ~1e-8.
        assert!((a.state.phi - b.state.phi).abs() < 1e-6, "t {}", a.t);
        assert!((a.state.theta - b.state.theta).abs() < 1e-6);
        assert!((a.state.psi - b.state.psi).abs() < 1e-6);
        assert!((a.state.altitude - b.state.altitude).abs() < 1e-4);
    }
    // Norm of the integrated quaternion (not renormalised by the integrator).
    let x0 = initial.to_quaternion_vector();
    let f = |_t: f64, x: &dynstab::dynamics::state::QuaternionVector| {
        dynstab::dynamics::equations::quaternion_derivative(
            &body,
            x,
            &sched.controls(0.5, 0.5),
            [0.0; 3],
        )
        .0
    };
    let mut x = x0;
    for i in 0..2000 {
        x = dynstab::dynamics::integrate::rk4_step(&f, i as f64 * 0.01, &x, 0.01);
    }
    let norm = (x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9]).sqrt();
    // RK4 does not conserve the norm exactly: the drift is its truncation error,
    // O((|ω| dt)^5) per step; measured 2.3e-9 after 2000 steps here.
    assert!((norm - 1.0).abs() < 1e-8, "norm drift {}", norm - 1.0);
}

#[test]
fn control_switches_act_exactly_at_their_times() {
    // A switch at 0.005 s lies inside the first 0.01 s output step. Splitting the step there
    // must give the same result as integrating with a step that has a node at 0.005 s.
    let ac = seed2();
    let body = RigidBody::new(&ac, ac.aero.clone(), 2000.0);
    let initial = State {
        u: 296.0,
        altitude: 2400.0,
        ..State::default()
    };
    let sched = schedule(&["elevator:pulse:5:0.02:0.005"]);
    let coarse = SimulationOptions {
        duration: 1.0,
        dt: 0.01,
        ..Default::default()
    };
    let fine = SimulationOptions {
        dt: 0.005,
        ..coarse
    };
    let a = simulate(&body, &initial, &sched, &Calm, &coarse).unwrap();
    let b = simulate(&body, &initial, &sched, &Calm, &fine).unwrap();
    // At t = 0.01: a = RK4(0→0.005) then RK4(0.005→0.01); b = identical steps.
    let (sa, sb) = (a.samples[1].state, b.samples[2].state);
    assert!((sa.q - sb.q).abs() < 1e-15 && (sa.w - sb.w).abs() < 1e-13);
    // And against dopri5 at tight tolerance, which also steps onto the switches.
    let tight = SimulationOptions {
        integrator: Integrator::Dopri5(dynstab::dynamics::integrate::Tolerance {
            relative: 1e-11,
            absolute: 1e-13,
        }),
        ..coarse
    };
    let c = simulate(&body, &initial, &sched, &Calm, &tight).unwrap();
    let (qa, qc) = (a.samples[100].state.q, c.samples[100].state.q);
    // RK4 at 0.01 s vs a near-exact solution: error ~ (ω dt)^4, far below 1e-7 rad/s here.
    assert!((qa - qc).abs() < 1e-7, "{qa} vs {qc}");
    // Recorded deflection: on from 0.005 s, so 0 at t = 0 and 5° at t = 0.01.
    assert_eq!(a.samples[0].controls.elevator, 0.0);
    assert!((a.samples[1].controls.elevator - 5f64.to_radians()).abs() < 1e-15);
}

#[test]
fn dopri5_and_rk4_agree_on_seed_case() {
    let mut scenario = Scenario::new(seed2());
    scenario.schedule = schedule(&["aileron:3211:6:1", "rudder:3211:6:1"]);
    let rk4 = scenario.run().unwrap().trajectory;
    scenario.options.integrator = Integrator::Dopri5(Default::default());
    let dp = scenario.run().unwrap().trajectory;
    for (a, b) in rk4.samples.iter().zip(&dp.samples) {
        // RK4's global error at dt = 0.01 s is ~1e-6 rad/s in p here (the scipy check
        // measures 1.1e-6); dopri5 at rtol 1e-8 is far closer to exact.
        assert!((a.state.p - b.state.p).abs() < 5e-6, "t {}", a.t);
        assert!((a.state.phi - b.state.phi).abs() < 5e-6);
    }
}

#[test]
fn mirror_symmetry_of_lateral_inputs() {
    // Reversing aileron and rudder mirrors the lateral response exactly (y → −y).
    let run = |sign: f64| {
        let mut scenario = Scenario::new(seed2());
        scenario.schedule = schedule(&[
            &format!("aileron:3211:{}:1", 4.0 * sign),
            &format!("rudder:doublet:{}:1", 3.0 * sign),
        ]);
        scenario.run().unwrap().trajectory
    };
    let (a, b) = (run(1.0), run(-1.0));
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert!((x.state.v + y.state.v).abs() < 1e-9);
        assert!((x.state.p + y.state.p).abs() < 1e-12);
        assert!((x.state.phi + y.state.phi).abs() < 1e-12);
        assert!((x.state.u - y.state.u).abs() < 1e-9);
        assert!((x.state.altitude - y.state.altitude).abs() < 1e-8);
    }
}

#[test]
fn diverging_run_is_reported_not_panicking() {
    let mut ac = seed2();
    ac.aero.linear_mut().unwrap().Cm_alpha = 3.0;
    let mut scenario = Scenario::new(ac);
    scenario.schedule = schedule(&["elevator:pulse:2:0.5"]);
    scenario.options.duration = 60.0;
    // Issue 22: a departure and an early end are results, not errors.
    let result = scenario.run().unwrap();
    let stop = result.stop.expect("the run ends early");
    assert!(stop.reason.contains("diverged"), "{}", stop.reason);
    let departure = result.departure.expect("and departs before");
    assert!(departure.time_s <= stop.time_s);
    let last = result.trajectory.samples.last().unwrap();
    assert!(last.t < stop.time_s && last.state.u.is_finite());
}

#[test]
fn trim_residuals_are_below_1e_8() {
    for name in ["seed2-fighter", "navion"] {
        let ac = Aircraft::load_named_or_file(name).unwrap();
        let t = trim(&ac, &TrimTarget::level(&ac)).unwrap();
        assert!(t.max_residual() < 1e-8, "{name}: {:?}", t.residuals);
    }
}

#[test]
fn a_steady_turn_holds() {
    // Trim a 30° level turn, then fly it: body rates, attitude and air data stay put, heading
    // grows at Ω = g tanφ / V and the ground track is a circle of radius V cosγ/Ω (γ = 0).
    let ac = seed2();
    let turn = dynstab::trim::trim_turn(&ac, 296.0, 2400.0, 30f64.to_radians()).unwrap();
    assert!(
        turn.residuals.iter().all(|r| r.abs() < 1e-9),
        "{:?}",
        turn.residuals
    );
    let body = RigidBody::new(&ac, ac.aero.clone(), turn.thrust);
    let sched = ControlSchedule {
        offset: dynstab::aero::Controls {
            elevator: turn.controls[0],
            aileron: turn.controls[1],
            rudder: turn.controls[2],
            thrust_change: 0.0,
            throttle: 0.0,
        },
        ..Default::default()
    };
    let opts = SimulationOptions {
        duration: 30.0,
        ..Default::default()
    };
    let traj = simulate(&body, &turn.state(), &sched, &Calm, &opts).unwrap();
    let s0 = turn.state();
    // Horizontal velocity at ψ = 0 (NED = C_nb·(u, v, w)); the centre of the circle lies to
    // its right at R = |v_h|/Ω.
    let (sf, cf) = s0.phi.sin_cos();
    let (st, ct) = s0.theta.sin_cos();
    let vn = s0.u * ct + s0.v * sf * st + s0.w * cf * st;
    let ve = s0.v * cf - s0.w * sf;
    let speed_h = (vn * vn + ve * ve).sqrt();
    let radius = speed_h / turn.turn_rate;
    let (cn, ce) = (-ve / speed_h * radius, vn / speed_h * radius);
    for s in &traj.samples {
        let x = &s.state;
        assert!(
            (x.p - s0.p).abs() < 1e-9 && (x.q - s0.q).abs() < 1e-9 && (x.r - s0.r).abs() < 1e-9
        );
        assert!((x.phi - s0.phi).abs() < 1e-8 && (x.theta - s0.theta).abs() < 1e-8);
        assert!((x.psi - turn.turn_rate * s.t).abs() < 1e-7);
        assert!((x.altitude - 2400.0).abs() < 1e-5);
        let d = ((x.north - cn).powi(2) + (x.east - ce).powi(2)).sqrt();
        assert!(
            (d - radius).abs() < 1e-6 * radius,
            "t {}: {d} vs {radius}",
            s.t
        );
    }
}
