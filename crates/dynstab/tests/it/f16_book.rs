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

use crate::f16_support;

use dynstab::aero::f16::{self, tables};
use dynstab::propulsion::F16Engine;
use f16_support::{
    CHECK_U, CHECK_X, CHECK_XCG, CHECK_XD, Inertia, LEVEL_502_FT_S, Printed, STATE_NAMES, SWEEP,
    Setting, TURN_TABLE_3_6_3, adc, assert_printed, assert_rounds_to, book_f, level_trim,
    turn_trim,
};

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
    for (xcg, alpha, throttle, elevator) in LEVEL_502_FT_S {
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
    let value = |name: &str| match name {
        "alpha" => x[1],
        "beta" => x[2],
        "phi" => x[3],
        "theta" => x[4],
        "P" => x[6],
        "Q" => x[7],
        "R" => x[8],
        "throttle" => u[0],
        "elevator" => u[1],
        "rudder" => u[3],
        _ => f64::NAN,
    };
    for (name, printed) in TURN_TABLE_3_6_3 {
        assert_rounds_to(name, value(name), printed);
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
