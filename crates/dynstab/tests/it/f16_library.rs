//! The built-in `f16` through dynstab's own 6-DOF and trim against the printed results of
//! Stevens, Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed. (Tables 3.5-2, 3.6-2,
//! 3.6-3, Example 3.6-2), and against the book's equations written out in tests/it/f16_support.
//!
//! The built-in carries the book program's gravity (32.17 ft/s²) and atmosphere (ADC), so the
//! printed numbers are reproduced through the library: `trim`, `trim_coordinated_turn` and the
//! Euler 6-DOF. It uses the exact inertia tensor, where the program that printed the check case
//! used rounded inertia constants c1…c9; Ṗ, Q̇, Ṙ of the check case are therefore held to the
//! book's equations with exact inertias (Ṗ = 12.62427 against the printed 12.62679) and their
//! difference from the print to the rounding of c1…c9 (< 3·10⁻⁴ relative), see docs/f16.md.
//!
//! Tolerances (as tests/f16_book.rs): trims must round to the printed value (half a unit of
//! its last digit); check-case values, computed in single precision, within one unit of the
//! last printed digit or 3·10⁻⁷ of the value where larger.

use crate::f16_support;

use dynstab::aero::Controls;
use dynstab::aero::f16::units::FOOT;
use dynstab::aircraft::{Aircraft, builtin};
use dynstab::atmosphere::{AtmosphereModel, G0};
use dynstab::dynamics::RigidBody;
use dynstab::dynamics::equations::euler_derivative_with_engine;
use dynstab::dynamics::state::EulerVector;
use dynstab::trim::{TrimTarget, TurnTrim, trim, trim_coordinated_turn, trim_turn};
use f16_support::{
    CHECK_U, CHECK_X, CHECK_XCG, CHECK_XD, Inertia, LEVEL_502_FT_S, Printed, STATE_NAMES, SWEEP,
    Setting, TURN_TABLE_3_6_3, agrees, assert_printed, assert_rounds_to, book_f, level_trim,
};

/// The built-in `f16`.
fn f16_aircraft() -> Aircraft {
    builtin::aircraft("f16")
        .expect("f16 is a built-in")
        .expect("f16 validates")
}

/// The book's equations as the built-in poses them: exact inertias, g = 32.17 ft/s², ADC,
/// exact degrees per radian (the book's RTOD is 57.29578).
fn library_setting() -> Setting {
    Setting {
        degrees_per_radian: 180.0 / std::f64::consts::PI,
        ..Setting::book()
    }
}

/// The book's 13 state derivatives from dynstab's Euler-angle state derivative at the book's
/// state `x` (VT, α, β, φ, θ, ψ, P, Q, R, north, east, h in ft and rad, POW %) and controls
/// `u` (throttle, el°, ail°, rdr°) with the CG at `xcg`, for `aircraft` (the built-in or a variant).
fn library_f(aircraft: &Aircraft, x: &[f64; 13], u: &[f64; 4], xcg: f64) -> [f64; 13] {
    let aircraft = aircraft.with_xcg(xcg).unwrap();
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

/// Level trim at `vt_ft` ft/s at sea level with the CG at `xcg`, through `trim`.
fn library_level_trim(vt_ft: f64, xcg: f64) -> dynstab::trim::Trim {
    let aircraft = f16_aircraft().with_xcg(xcg).unwrap();
    let target = TrimTarget {
        speed: vt_ft * FOOT,
        altitude: 0.0,
        flight_path_angle: 0.0,
    };
    trim(&aircraft, &target).unwrap()
}

/// The book's body rates (P, Q, R) of a steady turn.
fn turn_rates(t: &TurnTrim) -> [f64; 3] {
    let (sth, cth) = t.theta.sin_cos();
    let (sph, cph) = t.bank.sin_cos();
    [
        -t.turn_rate * sth,
        t.turn_rate * sph * cth,
        t.turn_rate * cph * cth,
    ]
}

#[test]
fn check_case_13_state_derivatives_through_the_library() {
    let ours = library_f(&f16_aircraft(), &CHECK_X, &CHECK_U, CHECK_XCG);
    let exact_inertia = book_f(&CHECK_X, &CHECK_U, CHECK_XCG, library_setting());
    for k in 0..13 {
        if (6..=8).contains(&k) {
            // Ṗ, Q̇, Ṙ: the book's equations with exact inertias, and the print within the
            // rounding of its c1…c9.
            let relative = (ours[k] - exact_inertia[k]).abs() / exact_inertia[k].abs();
            assert!(
                relative < 1e-12,
                "{}: {} vs {}",
                STATE_NAMES[k],
                ours[k],
                exact_inertia[k]
            );
            let printed = CHECK_XD[k].0;
            let off = (ours[k] - printed).abs() / printed.abs();
            assert!(
                off < 3e-4,
                "{}: {} vs printed {printed}",
                STATE_NAMES[k],
                ours[k]
            );
            assert!(
                !agrees(ours[k], CHECK_XD[k]) || k == 7,
                "{} unexpectedly printed",
                STATE_NAMES[k]
            );
        } else {
            assert_printed(STATE_NAMES[k], ours[k], CHECK_XD[k]);
        }
    }
    // Ṗ with exact inertias (docs/f16.md).
    assert!((ours[6] - 12.624_27).abs() < 1e-5, "{}", ours[6]);
    // With the printed c1…c9 the book's equations give the print (tests/f16_book.rs); the
    // same derivative with those constants differs from ours only by them.
    let rounded = book_f(
        &CHECK_X,
        &CHECK_U,
        CHECK_XCG,
        Setting {
            inertia: Inertia::PRINTED,
            ..library_setting()
        },
    );
    for k in 6..=8 {
        assert_printed(STATE_NAMES[k], rounded[k], CHECK_XD[k]);
    }
}

#[test]
fn six_dof_at_the_check_state_equals_the_books_equations() {
    let ours = library_f(&f16_aircraft(), &CHECK_X, &CHECK_U, CHECK_XCG);
    let book = book_f(&CHECK_X, &CHECK_U, CHECK_XCG, library_setting());
    for k in 0..13 {
        let scale = book[k].abs().max(1.0);
        assert!(
            (ours[k] - book[k]).abs() < 1e-12 * scale,
            "{}: dynstab {} vs book equations {}",
            STATE_NAMES[k],
            ours[k],
            book[k]
        );
    }
}

#[test]
fn standard_gravity_and_isa_variant_follows_the_aircrafts_gravity_and_atmosphere() {
    // The same airframe with standard gravity and ISA: the 6-DOF must follow the aircraft's
    // fields (and then misses the print: V̇T by ≈ 0.1 ft/s², docs/f16.md).
    let mut variant = f16_aircraft();
    variant.gravity = G0;
    variant.atmosphere = AtmosphereModel::Isa;
    variant.validate().unwrap();
    let ours = library_f(&variant, &CHECK_X, &CHECK_U, CHECK_XCG);
    let book = book_f(&CHECK_X, &CHECK_U, CHECK_XCG, Setting::dynstab());
    for k in 0..13 {
        let scale = book[k].abs().max(1.0);
        assert!(
            (ours[k] - book[k]).abs() < 1e-12 * scale,
            "{}",
            STATE_NAMES[k]
        );
    }
    assert!((ours[0] - CHECK_XD[0].0).abs() > 0.05, "VT-dot {}", ours[0]);
}

#[test]
fn level_trims_at_502_ft_s_through_the_library_table_3_6_3() {
    for (xcg, alpha, throttle, elevator) in LEVEL_502_FT_S {
        let t = library_level_trim(502.0, xcg);
        assert_rounds_to(&format!("xcg {xcg} alpha"), t.alpha, alpha);
        assert_rounds_to(
            &format!("xcg {xcg} throttle"),
            t.throttle.unwrap(),
            throttle,
        );
        assert_rounds_to(
            &format!("xcg {xcg} elevator"),
            t.elevator.to_degrees(),
            elevator,
        );
        // β, δa, δr: the printed zeros, from the full 7-unknown turn trim at ψ̇ = 0.
        let aircraft = f16_aircraft().with_xcg(xcg).unwrap();
        let full = trim_coordinated_turn(&aircraft, 502.0 * FOOT, 0.0, 0.0).unwrap();
        assert!(
            (full.alpha - t.alpha).abs() < 1e-9,
            "xcg {xcg}: full trim alpha"
        );
        let zero = Printed(0.0, 1e-5);
        assert_rounds_to("beta", full.beta, zero);
        assert_rounds_to("aileron", full.controls[1].to_degrees(), zero);
        assert_rounds_to("rudder", full.controls[2].to_degrees(), zero);
    }
}

#[test]
fn straight_and_level_sweep_through_the_library_table_3_6_2() {
    for (vt, throttle, alpha_deg, elevator_deg) in SWEEP {
        let t = library_level_trim(vt, 0.35);
        assert_rounds_to(
            &format!("{vt} ft/s throttle"),
            t.throttle.unwrap(),
            throttle,
        );
        assert_rounds_to(&format!("{vt} ft/s alpha"), t.alpha.to_degrees(), alpha_deg);
        assert_rounds_to(
            &format!("{vt} ft/s elevator"),
            t.elevator.to_degrees(),
            elevator_deg,
        );
        // And the book's own equations with the built-in's setting.
        let [bt, bel, ba] = level_trim(vt, 0.35, library_setting());
        assert!(
            (t.alpha - ba).abs() < 1e-8,
            "{vt} ft/s alpha vs book equations"
        );
        assert!(
            (t.elevator.to_degrees() - bel).abs() < 1e-6,
            "{vt} ft/s elevator"
        );
        assert!(
            (t.throttle.unwrap() - bt).abs() < 1e-8,
            "{vt} ft/s throttle"
        );
    }
}

#[test]
fn coordinated_turn_through_the_library_table_3_6_3() {
    // 502 ft/s, sea level, ψ̇ = 0.3 rad/s, xcg = 0.3.
    let aircraft = f16_aircraft().with_xcg(0.30).unwrap();
    let t = trim_coordinated_turn(&aircraft, 502.0 * FOOT, 0.0, 0.3).unwrap();
    let [p, q, r] = turn_rates(&t);
    let throttle = t.throttle.unwrap();
    let value = |name: &str| match name {
        "alpha" => t.alpha,
        "beta" => t.beta,
        "phi" => t.bank,
        "theta" => t.theta,
        "P" => p,
        "Q" => q,
        "R" => r,
        "throttle" => throttle,
        "elevator" => t.controls[0].to_degrees(),
        "rudder" => t.controls[2].to_degrees(),
        _ => f64::NAN,
    };
    for (name, printed) in TURN_TABLE_3_6_3 {
        assert_rounds_to(name, value(name), printed);
    }
    // Aileron printed 0.09891°, converged 0.098887°: the book's simplex stopped short (see
    // tests/f16_book.rs), so 3 units of the last digit.
    let aileron = t.controls[1].to_degrees();
    assert!((aileron - 0.09891).abs() < 3e-5, "aileron {aileron}");
    assert!(
        t.residuals.iter().all(|r| r.abs() < 1e-9),
        "{:?}",
        t.residuals
    );
}

#[test]
fn coordinated_turn_through_the_library_example_3_6_2() {
    // 502 ft/s, sea level, ψ̇ = 0.3 rad/s, xcg = 0.35, printed to 7 digits; α, φ, Q, R to the
    // last digit, δe and δr to 10⁻⁵° (the book's simplex did not converge further).
    let aircraft = f16_aircraft();
    let t = trim_coordinated_turn(&aircraft, 502.0 * FOOT, 0.0, 0.3).unwrap();
    let [_, q, r] = turn_rates(&t);
    assert_printed("alpha", t.alpha, Printed(0.2392628, 1e-7));
    assert_printed("phi", t.bank, Printed(1.366289, 1e-6));
    assert_printed("Q", q, Printed(0.2933811, 1e-7));
    assert_printed("R", r, Printed(0.06084932, 1e-8));
    assert_printed(
        "elevator",
        t.controls[0].to_degrees(),
        Printed(-1.481766, 1e-5),
    );
    assert_printed(
        "rudder",
        t.controls[2].to_degrees(),
        Printed(-0.4118124, 1e-5),
    );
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
        dynstab::propulsion::F16Engine::commanded_power(t.throttle.unwrap()),
    ];
    let u = [t.throttle.unwrap(), t.elevator.to_degrees(), 0.0, 0.0];
    let xd = book_f(&x, &u, 0.35, library_setting());
    for k in [0, 1, 7] {
        assert!(xd[k].abs() < 1e-9, "state {k} rate {}", xd[k]);
    }
    assert!((t.theta - t.alpha - gamma).abs() < 1e-12);
    assert!((xd[11] - 502.0 * gamma.sin()).abs() < 1e-9);
}

#[test]
fn banked_turn_trim_is_an_equilibrium_of_the_books_equations() {
    // trim_turn fixes the body bank φ and Ω = g tan φ / V with the aircraft's g; at the bank
    // of Table 3.6-3 its solution must be a steady state of the book's equations.
    let aircraft = f16_aircraft().with_xcg(0.30).unwrap();
    let t = trim_turn(&aircraft, 502.0 * FOOT, 0.0, 1.367).unwrap();
    assert!((t.turn_rate - 32.17 * 1.367f64.tan() / 502.0).abs() < 1e-12);
    let [p, q, r] = turn_rates(&t);
    let throttle = t.throttle.unwrap();
    let x = [
        502.0,
        t.alpha,
        t.beta,
        t.bank,
        t.theta,
        0.0,
        p,
        q,
        r,
        0.0,
        0.0,
        0.0,
        dynstab::propulsion::F16Engine::commanded_power(throttle),
    ];
    let u = [
        throttle,
        t.controls[0].to_degrees(),
        t.controls[1].to_degrees(),
        t.controls[2].to_degrees(),
    ];
    let xd = book_f(&x, &u, 0.30, library_setting());
    for k in [0, 1, 2, 6, 7, 8, 11] {
        assert!(xd[k].abs() < 1e-7, "state {k} rate {}", xd[k]);
    }
    assert!((xd[5] - t.turn_rate).abs() < 1e-12, "heading rate");
}

#[test]
fn trim_json_reports_the_throttle() {
    let aircraft = f16_aircraft();
    let report = dynstab::commands::trim::trim_report(&aircraft, 0.0).unwrap();
    let json = serde_json::to_value(&report).unwrap();
    let throttle = json["throttle"]
        .as_f64()
        .expect("throttle in the trim JSON");
    assert_rounds_to("throttle", throttle, Printed(0.1385, 1e-4));
    let turn = dynstab::commands::trim::coordinated_turn_trim_report(&aircraft, 0.3).unwrap();
    let json = serde_json::to_value(&turn).unwrap();
    assert!(json["throttle"].as_f64().is_some() && json["bank_rad"].as_f64().is_some());
}
