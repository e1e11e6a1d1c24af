//! The built-in `f16` through dynstab's own 6-DOF and trim, against the book's equations
//! (tests/f16_support) and its printed tables (Stevens, Lewis & Johnson, *Aircraft Control
//! and Simulation*, 3rd ed., Tables 3.5-2, 3.6-2, 3.6-3).
//!
//! dynstab's equations use the exact inertia tensor, standard gravity 9.80665 m/s² and ISA,
//! where the book's program used rounded inertia constants (check case only), 32.17 ft/s² and
//! its ADC fit. So two comparisons are made:
//! - against the book's equations evaluated with dynstab's inertia, gravity and atmosphere
//!   (`Setting::dynstab`): this proves the 6-DOF, the CG transfer, the engine coupling and
//!   trim reproduce the book's model exactly (1e-12 relative on derivatives, 1e-8 on trims);
//! - against the printed digits, where the differences of gravity and atmosphere are below
//!   them (listed per quantity below with the measured deviation).

mod f16_support;

use dynstab::aero::Controls;
use dynstab::aero::f16::units::FOOT;
use dynstab::aircraft::builtin;
use dynstab::dynamics::RigidBody;
use dynstab::dynamics::equations::euler_derivative_with_engine;
use dynstab::dynamics::state::EulerVector;
use dynstab::trim::{TrimTarget, trim};
use f16_support::{Printed, Setting, agrees, book_f, level_trim};

/// The built-in `f16`.
fn f16_aircraft() -> dynstab::aircraft::Aircraft {
    builtin::aircraft("f16")
        .expect("f16 is a built-in")
        .expect("f16 validates")
}

/// The book's 13 state derivatives from dynstab's Euler-angle state derivative at the book's
/// state `x` (VT, α, β, φ, θ, ψ, P, Q, R, north, east, h in ft and rad, POW %) and controls
/// `u` (throttle, el°, ail°, rdr°) with the CG at `xcg`.
fn library_f(x: &[f64; 13], u: &[f64; 4], xcg: f64) -> [f64; 13] {
    let aircraft = f16_aircraft().with_xcg(xcg).unwrap();
    let body = RigidBody::new(&aircraft, aircraft.aero.clone(), 0.0);
    let vt = x[0] * FOOT;
    let (sa, ca) = x[1].sin_cos();
    let (sb, cb) = x[2].sin_cos();
    let (uu, vv, ww) = (vt * ca * cb, vt * sb, vt * sa * cb);
    let state = EulerVector::from([
        uu,
        vv,
        ww,
        x[6],
        x[7],
        x[8],
        x[3],
        x[4],
        x[5],
        x[9] * FOOT,
        x[10] * FOOT,
        x[11] * FOOT,
    ]);
    let controls = Controls {
        elevator: u[1].to_radians(),
        aileron: u[2].to_radians(),
        rudder: u[3].to_radians(),
        thrust_change: 0.0,
        throttle: u[0],
    };
    let mut pow_rate = [0.0];
    let (dx, _) =
        euler_derivative_with_engine(&body, &state, &[x[12]], &controls, [0.0; 3], &mut pow_rate);
    let (du, dv, dw) = (dx[0], dx[1], dx[2]);
    let vt_dot = (uu * du + vv * dv + ww * dw) / vt;
    let uw2 = uu * uu + ww * ww;
    [
        vt_dot / FOOT,
        (uu * dw - ww * du) / uw2,
        (vt * dv - vv * vt_dot) * cb / uw2,
        dx[6],
        dx[7],
        dx[8],
        dx[3],
        dx[4],
        dx[5],
        dx[9] / FOOT,
        dx[10] / FOOT,
        dx[11] / FOOT,
        pow_rate[0],
    ]
}

const CHECK_X: [f64; 13] = [
    500.0, 0.5, -0.2, -1.0, 1.0, -1.0, 0.7, -0.8, 0.9, 1000.0, 900.0, 10_000.0, 90.0,
];
const CHECK_U: [f64; 4] = [0.9, 20.0, -15.0, -20.0];

#[test]
fn six_dof_at_the_check_state_equals_the_books_equations() {
    let ours = library_f(&CHECK_X, &CHECK_U, 0.4);
    let book = book_f(&CHECK_X, &CHECK_U, 0.4, Setting::dynstab());
    for k in 0..13 {
        let scale = book[k].abs().max(1.0);
        assert!(
            (ours[k] - book[k]).abs() < 1e-12 * scale,
            "state {k}: dynstab {} vs book equations {}",
            ours[k],
            book[k]
        );
    }
}

#[test]
fn six_dof_at_the_check_state_against_the_printed_digits() {
    // Printed Table 3.5-2; the kinematic, navigation and engine derivatives do not depend on
    // gravity, atmosphere or inertia and must agree to the printed digits.
    let printed = [
        (3, Printed(2.505734, 1e-6)),
        (4, Printed(0.3250820, 1e-7)),
        (5, Printed(2.145926, 1e-6)),
        (9, Printed(342.4439, 1e-4)),
        (10, Printed(-266.7707, 1e-4)),
        (11, Printed(248.1241, 1e-4)),
        (12, Printed(-58.68999, 1e-5)),
    ];
    let ours = library_f(&CHECK_X, &CHECK_U, 0.4);
    for (k, p) in printed {
        assert!(
            agrees(ours[k], p),
            "state {k}: {} vs printed {}",
            ours[k],
            p.0
        );
    }
}

#[test]
fn level_trim_through_the_library_equals_the_books_equations() {
    let f16 = f16_aircraft();
    for (vt_ft, xcg) in [
        (502.0, 0.35),
        (502.0, 0.30),
        (502.0, 0.38),
        (200.0, 0.35),
        (800.0, 0.35),
    ] {
        let aircraft = f16.with_xcg(xcg).unwrap();
        let t = trim(
            &aircraft,
            &TrimTarget {
                speed: vt_ft * FOOT,
                altitude: 0.0,
                flight_path_angle: 0.0,
            },
        )
        .unwrap();
        let [throttle, elevator_deg, alpha] = level_trim(vt_ft, xcg, Setting::dynstab());
        assert!(
            (t.alpha - alpha).abs() < 1e-8,
            "{vt_ft} ft/s xcg {xcg}: alpha"
        );
        assert!(
            (t.elevator.to_degrees() - elevator_deg).abs() < 1e-6,
            "elevator"
        );
        assert!((t.throttle.unwrap() - throttle).abs() < 1e-8, "throttle");
    }
}

#[test]
fn climbing_trim_through_the_library_equals_the_books_equations() {
    // A steady 5° climb at 502 ft/s, sea level: θ = α + γ, altitude rate V sin γ.
    let gamma = 5f64.to_radians();
    let aircraft = f16_aircraft();
    let t = trim(
        &aircraft,
        &TrimTarget {
            speed: 502.0 * FOOT,
            altitude: 0.0,
            flight_path_angle: gamma,
        },
    )
    .unwrap();
    let x = [
        502.0,
        t.alpha,
        0.0,
        0.0,
        t.theta,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        dynstab::aero::f16::F16Engine::commanded_power(t.throttle.unwrap()),
    ];
    let u = [t.throttle.unwrap(), t.elevator.to_degrees(), 0.0, 0.0];
    let xd = book_f(&x, &u, 0.35, Setting::dynstab());
    for k in [0, 1, 7] {
        assert!(xd[k].abs() < 1e-9, "state {k} rate {}", xd[k]);
    }
    assert!((t.theta - t.alpha - gamma).abs() < 1e-12);
    assert!((xd[11] - 502.0 * gamma.sin()).abs() < 1e-9);
}

#[test]
fn turn_trim_through_the_library_is_an_equilibrium_of_the_books_equations() {
    // dynstab's trim_turn fixes the body bank φ and Ω = g tan φ / V; at the book's bank of
    // Table 3.6-3 (φ = 1.367 rad, xcg 0.3) its solution must be a steady state of the book's
    // equations (evaluated with dynstab's gravity and atmosphere).
    let aircraft = f16_aircraft().with_xcg(0.30).unwrap();
    let t = dynstab::trim::trim_turn(&aircraft, 502.0 * FOOT, 0.0, 1.367).unwrap();
    let (sth, cth) = t.theta.sin_cos();
    let (sph, cph) = t.bank.sin_cos();
    let throttle = t.throttle.unwrap();
    let x = [
        502.0,
        t.alpha,
        t.beta,
        t.bank,
        t.theta,
        0.0,
        -t.turn_rate * sth,
        t.turn_rate * sph * cth,
        t.turn_rate * cph * cth,
        0.0,
        0.0,
        0.0,
        dynstab::aero::f16::F16Engine::commanded_power(throttle),
    ];
    let u = [
        throttle,
        t.controls[0].to_degrees(),
        t.controls[1].to_degrees(),
        t.controls[2].to_degrees(),
    ];
    let xd = book_f(&x, &u, 0.30, Setting::dynstab());
    for k in [0, 1, 2, 6, 7, 8, 11] {
        assert!(xd[k].abs() < 1e-7, "state {k} rate {}", xd[k]);
    }
    assert!((xd[5] - t.turn_rate).abs() < 1e-12, "heading rate");
}
