//! The built-in F-16 tables against the printed results of Stevens, Lewis & Johnson,
//! *Aircraft Control and Simulation*, 3rd ed. (2016) — the same model and cases as the 2nd
//! edition (2003): the state-derivative check case (Table 3.5-2), the straight-and-level trim
//! sweep (Table 3.6-2), the trims at 502 ft/s (Table 3.6-3) and the coordinated turn of
//! Example 3.6-2.
//!
//! The equations of motion are written out here again, in the book's form (state VT, α, β,
//! φ, θ, ψ, P, Q, R, north, east, h, POW; English units; Stevens & Lewis eqs. 3.5-1 … 3.5-3 as
//! coded in its subroutine F), with a small Newton trim, using only the library's coefficient
//! look-ups, engine functions and nothing else of dynstab. This proves the tables and
//! functions to the printed digits independently of dynstab's 6-DOF and trim.
//!
//! Tolerances: trims must round to the printed value (half a unit of its last digit). The
//! check case was computed in single precision, so its values may be off in the last digit:
//! they are held to one unit of the last printed digit, or 3·10⁻⁷ of the value where larger
//! (ρ = ρ0·tfac^4.14 amplifies float32 rounding ~4×, ≈ 2.5·10⁻⁷ in q̄).

mod f16_support;

use dynstab::aero::f16::{self, F16Engine, tables};
use f16_support::{
    Inertia, Printed, Setting, adc, assert_printed, assert_rounds_to, book_f, level_trim, turn_trim,
};

/// Table 3.5-2: the check case.
const CHECK_X: [f64; 13] = [
    500.0, 0.5, -0.2, -1.0, 1.0, -1.0, 0.7, -0.8, 0.9, 1000.0, 900.0, 10_000.0, 90.0,
];
const CHECK_U: [f64; 4] = [0.9, 20.0, -15.0, -20.0];
const CHECK_XCG: f64 = 0.4;
const CHECK_XD: [Printed; 13] = [
    Printed(-75.23724, 1e-5),
    Printed(-0.8813491, 1e-7),
    Printed(-0.4759990, 1e-7),
    Printed(2.505734, 1e-6),
    Printed(0.3250820, 1e-7),
    Printed(2.145926, 1e-6),
    Printed(12.62679, 1e-5),
    Printed(0.9649671, 1e-7),
    Printed(0.5809759, 1e-7),
    Printed(342.4439, 1e-4),
    Printed(-266.7707, 1e-4),
    Printed(248.1241, 1e-4),
    Printed(-58.68999, 1e-5),
];
const STATE_NAMES: [&str; 13] = [
    "VT", "alpha", "beta", "phi", "theta", "psi", "P", "Q", "R", "north", "east", "h", "POW",
];

#[test]
fn check_case_all_13_state_derivatives_to_the_printed_digits() {
    let xd = book_f(&CHECK_X, &CHECK_U, CHECK_XCG, Setting::CHECK_CASE);
    for k in 0..13 {
        assert_printed(STATE_NAMES[k], xd[k], CHECK_XD[k]);
    }
}

#[test]
fn printed_inertia_constants_are_the_book_inertias_rounded() {
    let exact = Inertia::exact().0;
    let digits = [1e-3, 1e-5, 1e-7, 1e-9, 1e-4, 1e-5, 1e-8, 1e-4, 1e-8];
    for k in 0..9 {
        let printed = Inertia::PRINTED.0[k];
        assert!(
            (exact[k] - printed).abs() <= 0.5 * digits[k] * 1.0001,
            "c{}: {} vs printed {printed}",
            k + 1,
            exact[k]
        );
    }
}

#[test]
fn exact_inertias_change_only_the_rate_derivatives_and_by_the_rounding() {
    // With c1…c9 from Jx…Jxz (the 2nd/3rd-edition listing) the angular accelerations move by
    // the constants' rounding (ṗ by 2·10⁻⁴ of itself); nothing else changes.
    let rounded = book_f(&CHECK_X, &CHECK_U, CHECK_XCG, Setting::CHECK_CASE);
    let exact = book_f(&CHECK_X, &CHECK_U, CHECK_XCG, Setting::book());
    for k in 0..13 {
        let relative = (exact[k] - rounded[k]).abs() / rounded[k].abs();
        if (6..9).contains(&k) {
            assert!(relative < 3e-4, "{}: {relative}", STATE_NAMES[k]);
        } else {
            assert_eq!(exact[k], rounded[k], "{}", STATE_NAMES[k]);
        }
    }
    assert!((exact[6] - 12.624_27).abs() < 1e-5, "{}", exact[6]);
}

/// Table 3.6-2: VT ft/s, then throttle, α°, elevator° with the unit of each last digit.
const SWEEP: [(f64, Printed, Printed, Printed); 16] = [
    (
        130.0,
        Printed(0.816, 1e-3),
        Printed(45.6, 0.1),
        Printed(20.1, 0.1),
    ),
    (
        140.0,
        Printed(0.736, 1e-3),
        Printed(40.3, 0.1),
        Printed(-1.36, 0.01),
    ),
    (
        150.0,
        Printed(0.619, 1e-3),
        Printed(34.6, 0.1),
        Printed(0.173, 1e-3),
    ),
    (
        170.0,
        Printed(0.464, 1e-3),
        Printed(27.2, 0.1),
        Printed(0.621, 1e-3),
    ),
    (
        200.0,
        Printed(0.287, 1e-3),
        Printed(19.7, 0.1),
        Printed(0.723, 1e-3),
    ),
    (
        260.0,
        Printed(0.148, 1e-3),
        Printed(11.6, 0.1),
        Printed(-0.090, 1e-3),
    ),
    (
        300.0,
        Printed(0.122, 1e-3),
        Printed(8.49, 0.01),
        Printed(-0.591, 1e-3),
    ),
    (
        350.0,
        Printed(0.107, 1e-3),
        Printed(5.87, 0.01),
        Printed(-0.539, 1e-3),
    ),
    (
        400.0,
        Printed(0.108, 1e-3),
        Printed(4.16, 0.01),
        Printed(-0.591, 1e-3),
    ),
    (
        440.0,
        Printed(0.113, 1e-3),
        Printed(3.19, 0.01),
        Printed(-0.671, 1e-3),
    ),
    (
        500.0,
        Printed(0.137, 1e-3),
        Printed(2.14, 0.01),
        Printed(-0.756, 1e-3),
    ),
    (
        540.0,
        Printed(0.160, 1e-3),
        Printed(1.63, 0.01),
        Printed(-0.798, 1e-3),
    ),
    (
        600.0,
        Printed(0.200, 1e-3),
        Printed(1.04, 0.01),
        Printed(-0.846, 1e-3),
    ),
    (
        640.0,
        Printed(0.230, 1e-3),
        Printed(0.742, 1e-3),
        Printed(-0.871, 1e-3),
    ),
    (
        700.0,
        Printed(0.282, 1e-3),
        Printed(0.382, 1e-3),
        Printed(-0.900, 1e-3),
    ),
    (
        800.0,
        Printed(0.378, 1e-3),
        Printed(-0.045, 1e-3),
        Printed(-0.943, 1e-3),
    ),
];

#[test]
fn straight_and_level_sweep_table_3_6_2() {
    for (vt, throttle, alpha_deg, elevator_deg) in SWEEP {
        let [t, el, a] = level_trim(vt, 0.35, Setting::book());
        assert_rounds_to(&format!("{vt} ft/s throttle"), t, throttle);
        assert_rounds_to(&format!("{vt} ft/s alpha"), a.to_degrees(), alpha_deg);
        assert_rounds_to(&format!("{vt} ft/s elevator"), el, elevator_deg);
    }
}

#[test]
fn level_trims_at_502_ft_s_table_3_6_3() {
    // xcg, α = θ (rad), throttle, elevator (°); β, δa, δr are zero (printed: |x| < 5e-6,
    // the residue of the book's simplex trim).
    let cases = [
        (
            0.35,
            Printed(0.03691, 1e-5),
            Printed(0.1385, 1e-4),
            Printed(-0.7588, 1e-4),
        ),
        (
            0.30,
            Printed(0.03936, 1e-5),
            Printed(0.1485, 1e-4),
            Printed(-1.931, 1e-3),
        ),
        (
            0.38,
            Printed(0.03544, 1e-5),
            Printed(0.1325, 1e-4),
            Printed(-0.05590, 1e-5),
        ),
    ];
    for (xcg, alpha, throttle, elevator) in cases {
        let [t, el, a] = level_trim(502.0, xcg, Setting::book());
        assert_rounds_to(&format!("xcg {xcg} alpha"), a, alpha);
        assert_rounds_to(&format!("xcg {xcg} throttle"), t, throttle);
        assert_rounds_to(&format!("xcg {xcg} elevator"), el, elevator);
    }
}

#[test]
fn coordinated_turn_table_3_6_3() {
    // Table 3.6-3, fourth column: 502 ft/s, sea level, ψ̇ = 0.3 rad/s, xcg = 0.3.
    let (x, u) = turn_trim(502.0, 0.30, 0.3, Setting::book());
    let expected = [
        ("alpha", x[1], Printed(0.2485, 1e-4)),
        ("beta", x[2], Printed(4.8e-4, 1e-5)),
        ("phi", x[3], Printed(1.367, 1e-3)),
        ("theta", x[4], Printed(0.05185, 1e-5)),
        ("P", x[6], Printed(-0.01555, 1e-5)),
        ("Q", x[7], Printed(0.2934, 1e-4)),
        ("R", x[8], Printed(0.06071, 1e-5)),
        ("throttle", u[0], Printed(0.8499, 1e-4)),
        ("elevator", u[1], Printed(-6.256, 1e-3)),
        ("rudder", u[3], Printed(-0.4218, 1e-4)),
    ];
    for (name, value, printed) in expected {
        assert_rounds_to(name, value, printed);
    }
    // The aileron is printed 0.09891; the converged trim is 0.098887. The book's simplex
    // stops short of convergence in the lateral controls by ~1e-5° (Example 3.6-2 below shows
    // the same at 7 digits), so this entry is held to 3 units of its last digit.
    assert!((u[2] - 0.09891).abs() < 3e-5, "aileron {}", u[2]);
}

#[test]
fn coordinated_turn_example_3_6_2_and_the_books_convergence() {
    // Example 3.6-2: 502 ft/s, sea level, ψ̇ = 0.3 rad/s, xcg = 0.35, printed to 7 digits.
    let book_x = [
        502.0,
        0.2392628,
        0.0005061803,
        1.366289,
        0.05000808,
        0.0,
        -0.01499617,
        0.2933811,
        0.06084932,
        0.0,
        0.0,
        0.0,
        64.12363,
    ];
    let book_u = [0.8349601, -1.481766, 0.09553108, -0.4118124];
    let (x, u) = turn_trim(502.0, 0.35, 0.3, Setting::book());
    for (k, name) in [(1, "alpha"), (3, "phi"), (7, "Q"), (8, "R")] {
        assert_printed(name, x[k], Printed(book_x[k], 1e-7));
    }
    assert_printed("elevator", u[1], Printed(book_u[1], 1e-5));
    assert_printed("rudder", u[3], Printed(book_u[3], 1e-5));
    // β, θ (and so P = −ψ̇ sin θ), POW, throttle and aileron differ from the print by more
    // than its last digit.
    // The printed point is not a converged trim: its roll and yaw accelerations (ṗ ≈ −4.9e-6,
    // ṙ ≈ −5.6e-7 rad/s²) are over 100 times those of the converged trim rounded to the same
    // 7 digits — the aileron and rudder, which those accelerations set, are where the print
    // differs.
    let lateral_acceleration = |x: &[f64; 13], u: &[f64; 4]| {
        let xd = book_f(x, u, 0.35, Setting::book());
        xd[6].abs().max(xd[8].abs())
    };
    let round7 = |v: f64| {
        if v == 0.0 {
            0.0
        } else {
            let e = 10f64.powi(6 - v.abs().log10().floor() as i32);
            (v * e).round() / e
        }
    };
    let book = lateral_acceleration(&book_x, &book_u);
    let ours = lateral_acceleration(&x.map(round7), &u.map(round7));
    assert!(
        book > 100.0 * ours,
        "printed point {book:e} rad/s², converged trim rounded to 7 digits {ours:e} rad/s²"
    );
}

#[test]
fn library_aero_model_reproduces_the_book_build_up() {
    use dynstab::aero::{AeroInput, AeroModel, Controls};
    // At the check state, F16Aero (radians, stability axes) against the book's look-ups.
    let (vt, alpha, beta) = (500.0, 0.5_f64, -0.2_f64);
    let (p, q, r) = (0.7, -0.8, 0.9);
    let input = AeroInput {
        alpha,
        beta,
        p_hat: p * 30.0 / (2.0 * vt),
        q_hat: q * 11.32 / (2.0 * vt),
        r_hat: r * 30.0 / (2.0 * vt),
        u_hat: 0.0,
        mach: 0.46,
        controls: Controls {
            elevator: 20f64.to_radians(),
            aileron: (-15f64).to_radians(),
            rudder: (-20f64).to_radians(),
            thrust_change: 0.0,
            throttle: 0.0,
        },
    };
    let c = f16::F16Aero.evaluate(&input).base;
    let (a, b) = (alpha.to_degrees(), beta.to_degrees());
    let d = tables::damp(a);
    let cq = 11.32 * q / (2.0 * vt);
    let b2v = 30.0 / (2.0 * vt);
    let cx = tables::cx(a, 20.0) + cq * d.CXq;
    let cz = tables::cz(a, b, 20.0) + cq * d.CZq;
    let cy = tables::cy(b, -15.0, -20.0) + b2v * (d.CYr * r + d.CYp * p);
    let cl = tables::cl(a, b)
        + tables::dlda(a, b) * -0.75
        + tables::dldr(a, b) * (-2.0 / 3.0)
        + b2v * (d.Clr * r + d.Clp * p);
    let cm = tables::cm(a, 20.0) + cq * d.Cmq;
    let cn = tables::cn(a, b)
        + tables::dnda(a, b) * -0.75
        + tables::dndr(a, b) * (-2.0 / 3.0)
        + b2v * (d.Cnr * r + d.Cnp * p);
    let (sa, ca) = alpha.sin_cos();
    let close = |x: f64, y: f64| (x - y).abs() < 1e-13;
    assert!(close(c.lift * sa - c.drag * ca, cx), "CX");
    assert!(close(-c.lift * ca - c.drag * sa, cz), "CZ");
    assert!(close(c.side, cy) && close(c.roll, cl) && close(c.pitch, cm) && close(c.yaw, cn));
}

#[test]
fn library_si_engine_and_atmosphere_match_the_english_forms() {
    use dynstab::aero::f16::{atmosphere, units};
    let h = 10_000.0;
    let air = atmosphere::air_state(h * units::FOOT).unwrap();
    let (mach, qbar) = adc(500.0, h);
    let mach_si = 500.0 * units::FOOT / air.speed_of_sound;
    assert!((mach_si / mach - 1.0).abs() < 1e-14);
    let qbar_si = 0.5 * air.density * (500.0 * units::FOOT).powi(2);
    assert!((qbar_si / (qbar * units::POUND_PER_FOOT2) - 1.0).abs() < 1e-14);
    let t = F16Engine::thrust(90.0, h * units::FOOT, mach);
    assert!((t / (F16Engine::thrust_lbf(90.0, h, mach) * units::POUND_FORCE) - 1.0).abs() < 1e-14);
}
