//! Crosswind and gust models: their shapes, the sign convention, the 2-DOF Dutch-roll model
//! and the same wind driving the full nonlinear 6-DOF simulation.

use dynstab::aircraft::Aircraft;
use dynstab::dynamics::{ControlSchedule, RigidBody, SimulationOptions, simulate};
use dynstab::io::wind_spec::parse_wind;
use dynstab::linear::dutch_roll::DutchRollModel;
use dynstab::linear::{ResponseKind, linearize, time_response};
use dynstab::trim::TrimTarget;

fn east(spec: &str, t: f64) -> f64 {
    parse_wind(spec).unwrap().velocity_ned(t, [0.0; 3])[1]
}

#[test]
fn gust_shapes_follow_their_definitions() {
    // Exact by construction (tolerances are round-off).
    assert_eq!(east("crosswind-step:5,2", 1.999), 0.0);
    assert_eq!(east("crosswind-step:5,2", 2.0), 5.0);
    assert_eq!(east("crosswind-pulse:3,1,0.5", 1.2), 3.0);
    assert_eq!(east("crosswind-pulse:3,1,0.5", 1.5), 0.0);
    assert!((east("sine-gust:2,0.5,1", 1.5) - 2.0).abs() < 1e-12); // quarter period
    assert_eq!(east("sine-gust:2,0.5,1,1", 3.5), 0.0); // after its one cycle
    assert!((east("1-cos:4,2,1", 2.0) - 4.0).abs() < 1e-12); // peak at mid-gust
    assert!(east("1-cos:4,2,1", 1.0).abs() < 1e-12);
    assert_eq!(east("1-cos:4,2,1", 3.1), 0.0);
    let w = parse_wind("crosswind-pulse:3,1,0.5").unwrap();
    assert_eq!(w.breakpoints(), vec![1.0, 1.5]);
    // Dryden through the same parser: seeded, reproducible, seed-dependent.
    let a = east("dryden:1.5,533,53.6,7", 12.34);
    assert_eq!(a, east("dryden:1.5,533,53.6,7", 12.34));
    assert_ne!(a, east("dryden:1.5,533,53.6,8", 12.34));
}

#[test]
fn bad_wind_specs_are_refused_with_the_expected_form() {
    for (spec, needle) in [
        ("gale:3", "unknown wind kind 'gale'"),
        ("crosswind-pulse:3,1", "SPEED,START,DURATION"),
        ("crosswind-pulse:3,1,-2", "DURATION must be positive"),
        ("sine-gust:1,abc", "comma-separated numbers"),
        ("1-cos:2,0", "DURATION must be positive"),
        ("dryden:1,533", "SIGMA,LENGTH,SPEED"),
        ("dryden:1,533,50,1.5", "SEED"),
        ("steady:1,2", "NORTH,EAST,DOWN"),
    ] {
        let e = parse_wind(spec).unwrap_err().to_string();
        assert!(e.contains(needle), "{spec}: {e}");
    }
}

#[test]
fn dutch_roll_model_weathercocks_into_a_step_crosswind_and_its_decrement_gives_its_damping() {
    let ac = Aircraft::load_named_or_file("navion").unwrap();
    let lin = linearize(&ac, &TrimTarget::level(&ac)).unwrap();
    let m = DutchRollModel::from_linearization(&lin);
    let step = parse_wind("crosswind-step:-5,1").unwrap();
    let r = m.simulate(step.as_ref(), 0.0, 60.0, 0.005).unwrap();
    let bg = (-5.0f64 / m.u0).atan();
    // Wind from the right (negative east wind) gives positive aerodynamic sideslip, at once.
    // The step crosswind settles at β_air = 0 (weathercock), the model's steady value.
    let steady = m.steady_sideslip_air(0.0, bg).unwrap();
    assert!(steady.abs() < 1e-12, "{steady}");
    let metrics = r.metrics(1.0, steady);
    let k1 = (1.0f64 / 0.005).round() as usize;
    assert!(bg < 0.0 && r.beta_air[k1] > 0.0);
    assert!((metrics.peak_sideslip_rad - bg.abs()).abs() < 1e-12);
    assert!((metrics.peak_sideslip_time_s - 1.0).abs() < 1e-9);
    // Steady state: the velocity vector turns into the wind: β → β_g, r → 0, β_air → 0 (the
    // 2-DOF response has decayed by e^{−σ·59 s} ≈ 1e-12).
    let n = r.t.len() - 1;
    assert!((r.beta[n] - bg).abs() < 1e-9 * bg.abs());
    assert!(r.yaw_rate[n].abs() < 1e-9);
    assert!(metrics.settling_time_s.unwrap() > 1.0);
    // Free oscillation after the step: log decrement reproduces the model's ζ (peaks one
    // period apart have ratio e^{σ T_d} exactly; 0.5 % covers the 5 ms sampling of the peaks).
    let z = m.damping_ratio.unwrap();
    let zd = metrics.log_decrement_damping.unwrap();
    assert!((zd - z).abs() < 0.005 * z, "{zd} vs {z}");
}

#[test]
fn the_same_crosswind_drives_the_nonlinear_6dof_like_the_linear_model() {
    // A 0.5 m/s east-wind step at t = 1 s in the full nonlinear simulation against the linear
    // lateral model's crosswind → β step response: the air-relative sideslip agrees to within
    // nonlinear terms of order β ≈ 0.01 rad (tolerance 2 % of the peak).
    let ac = Aircraft::load_named_or_file("navion").unwrap();
    let lin = linearize(&ac, &TrimTarget::level(&ac)).unwrap();
    let t = lin.trim;
    let body = RigidBody::new(&ac, ac.aero.clone(), t.thrust);
    let schedule = ControlSchedule {
        offset: dynstab::aero::Controls {
            elevator: t.elevator,
            ..Default::default()
        },
        ..Default::default()
    };
    let wind = parse_wind("crosswind-step:0.5,1").unwrap();
    let opts = SimulationOptions {
        duration: 11.0,
        dt: 0.005,
        ..SimulationOptions::default()
    };
    let traj = simulate(&body, &t.state(), &schedule, wind.as_ref(), &opts).unwrap();
    let sys = lin.channel("crosswind", "beta").unwrap();
    let lin_step = time_response(&sys, ResponseKind::Step, 10.0, 0.005).unwrap();
    let peak = lin_step.y.iter().fold(0.0f64, |m, v| m.max(v.abs())) * 0.5;
    let mut worst = 0.0f64;
    let mut first_sign = 0.0;
    for s in &traj.samples {
        if s.t < 1.0 - 1e-9 {
            assert!(
                s.air.beta.abs() < 1e-9,
                "sideslip before the gust at {}",
                s.t
            );
            continue;
        }
        let k = ((s.t - 1.0) / 0.005).round() as usize;
        let linear = 0.5 * lin_step.y[k.min(lin_step.y.len() - 1)];
        worst = worst.max((s.air.beta - linear).abs());
        if first_sign == 0.0 && s.air.beta != 0.0 {
            first_sign = s.air.beta.signum();
        }
    }
    // Positive east wind = wind from the left: negative sideslip.
    assert_eq!(first_sign, -1.0);
    assert!(worst < 0.02 * peak, "worst {worst} vs peak {peak}");
}
