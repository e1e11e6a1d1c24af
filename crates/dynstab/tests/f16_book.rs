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
//! Tolerances: the book computed in single precision, so a printed value can be off in its
//! last digit; every comparison allows one unit of the last printed digit, or 3·10⁻⁷ of the
//! value where larger (ρ = ρ0·tfac^4.14 amplifies float32 rounding ~4×, ≈ 2.5·10⁻⁷ in q̄).

use dynstab::aero::f16::{self, F16Engine, tables};

/// Degrees per radian as the book's program has it (RTOD).
const RTOD: f64 = 57.29578;

/// The book's ADC in English units: (Mach, q̄ lbf/ft²).
fn adc(vt: f64, alt_ft: f64) -> (f64, f64) {
    let tfac = 1.0 - 0.703e-5 * alt_ft;
    let t = if alt_ft >= 35_000.0 {
        390.0
    } else {
        519.0 * tfac
    };
    let rho = 2.377e-3 * tfac.powf(4.14);
    (vt / (1.4 * 1716.3 * t).sqrt(), 0.5 * rho * vt * vt)
}

/// The nine inertia combinations c1…c9 of the book's moment equations.
#[derive(Clone, Copy)]
struct Inertia([f64; 9]);

impl Inertia {
    /// As printed in the program that produced the book's check case (1st-edition listing).
    const PRINTED: Inertia = Inertia([
        -0.770, 0.02755, 1.055e-4, 1.642e-6, 0.9604, 1.759e-2, 1.792e-5, -0.7336, 1.587e-5,
    ]);

    /// Computed from Jx, Jy, Jz, Jxz (Stevens & Lewis eq. 1.5-?, the 2nd/3rd-edition form).
    fn exact() -> Inertia {
        let (jx, jy, jz, jxz) = (
            f16::JX_SLUG_FT2,
            f16::JY_SLUG_FT2,
            f16::JZ_SLUG_FT2,
            f16::JXZ_SLUG_FT2,
        );
        let g = jx * jz - jxz * jxz;
        Inertia([
            ((jy - jz) * jz - jxz * jxz) / g,
            (jx - jy + jz) * jxz / g,
            jz / g,
            jxz / g,
            (jz - jx) / jy,
            jxz / jy,
            1.0 / jy,
            (jx * (jx - jy) + jxz * jxz) / g,
            jx / g,
        ])
    }
}

/// The book's subroutine F: state derivative of x (13 states) for controls
/// u = [throttle, elevator°, aileron°, rudder°] with the CG at `xcg` (fraction of c̄).
fn book_f(x: &[f64; 13], u: &[f64; 4], xcg: f64, c: Inertia) -> [f64; 13] {
    let (s, b, cbar, xcgr, hx) = (300.0, 30.0, 11.32, 0.35, 160.0);
    let (g, mass) = (32.17, 20_490.446 / 32.17);
    let [
        vt,
        alpha_r,
        beta_r,
        phi,
        theta,
        psi,
        p,
        q,
        r,
        _,
        _,
        alt,
        pow,
    ] = *x;
    let [thtl, el, ail, rdr] = *u;
    let (alpha, beta) = (alpha_r * RTOD, beta_r * RTOD);
    let mut xd = [0.0; 13];
    let (amach, qbar) = adc(vt, alt);
    xd[12] = F16Engine::power_rate(pow, F16Engine::commanded_power(thtl));
    let thrust = F16Engine::thrust_lbf(pow, alt, amach);
    // Look-up tables and component build-up.
    let (dail, drdr) = (ail / 20.0, rdr / 30.0);
    let mut cxt = tables::cx(alpha, el);
    let mut cyt = tables::cy(beta, ail, rdr);
    let mut czt = tables::cz(alpha, beta, el);
    let mut clt = tables::cl(alpha, beta)
        + tables::dlda(alpha, beta) * dail
        + tables::dldr(alpha, beta) * drdr;
    let mut cmt = tables::cm(alpha, el);
    let mut cnt = tables::cn(alpha, beta)
        + tables::dnda(alpha, beta) * dail
        + tables::dndr(alpha, beta) * drdr;
    // Damping derivatives and the CG transfer.
    let tvt = 0.5 / vt;
    let (b2v, cq) = (b * tvt, cbar * q * tvt);
    let d = tables::damp(alpha);
    cxt += cq * d.CXq;
    cyt += b2v * (d.CYr * r + d.CYp * p);
    czt += cq * d.CZq;
    clt += b2v * (d.Clr * r + d.Clp * p);
    cmt += cq * d.Cmq + czt * (xcgr - xcg);
    cnt += b2v * (d.Cnr * r + d.Cnp * p) - cyt * (xcgr - xcg) * cbar / b;
    // Force equations in body axes, then VT, α, β.
    let (sa, ca) = alpha_r.sin_cos();
    let (sb, cb) = beta_r.sin_cos();
    let (u_, v_, w_) = (vt * ca * cb, vt * sb, vt * sa * cb);
    let (sth, cth) = theta.sin_cos();
    let (sph, cph) = phi.sin_cos();
    let (sps, cps) = psi.sin_cos();
    let qs = qbar * s;
    let udot = r * v_ - q * w_ - g * sth + (qs * cxt + thrust) / mass;
    let vdot = p * w_ - r * u_ + g * cth * sph + qs * cyt / mass;
    let wdot = q * u_ - p * v_ + g * cth * cph + qs * czt / mass;
    let dum = u_ * u_ + w_ * w_;
    xd[0] = (u_ * udot + v_ * vdot + w_ * wdot) / vt;
    xd[1] = (u_ * wdot - w_ * udot) / dum;
    xd[2] = (vt * vdot - v_ * xd[0]) * cb / dum;
    // Kinematics.
    xd[3] = p + (sth / cth) * (q * sph + r * cph);
    xd[4] = q * cph - r * sph;
    xd[5] = (q * sph + r * cph) / cth;
    // Moments.
    let [c1, c2, c3, c4, c5, c6, c7, c8, c9] = c.0;
    let (roll, pitch, yaw) = (qs * b * clt, qs * cbar * cmt, qs * b * cnt);
    xd[6] = (c2 * p + c1 * r + c4 * hx) * q + c3 * roll + c4 * yaw;
    xd[7] = (c5 * p - c7 * hx) * r + c6 * (r * r - p * p) + c7 * pitch;
    xd[8] = (c8 * p - c2 * r + c9 * hx) * q + c4 * roll + c9 * yaw;
    // Navigation.
    xd[9] =
        u_ * cth * cps + v_ * (sph * cps * sth - cph * sps) + w_ * (cph * sth * cps + sph * sps);
    xd[10] =
        u_ * cth * sps + v_ * (sph * sps * sth + cph * cps) + w_ * (cph * sth * sps - sph * cps);
    xd[11] = u_ * sth - v_ * sph * cth - w_ * cph * cth;
    xd
}

/// A printed number and the unit of its last printed digit.
#[derive(Clone, Copy, Debug)]
struct Printed(f64, f64);

/// Whether `value` agrees with `printed` to its printed digits (see the module tolerances).
fn agrees(value: f64, printed: Printed) -> bool {
    (value - printed.0).abs() <= printed.1.max(3e-7 * printed.0.abs())
}

fn assert_printed(what: &str, value: f64, printed: Printed) {
    assert!(
        agrees(value, printed),
        "{what}: {value} vs printed {} (last digit {})",
        printed.0,
        printed.1
    );
}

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
    let xd = book_f(&CHECK_X, &CHECK_U, CHECK_XCG, Inertia::PRINTED);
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
    let rounded = book_f(&CHECK_X, &CHECK_U, CHECK_XCG, Inertia::PRINTED);
    let exact = book_f(&CHECK_X, &CHECK_U, CHECK_XCG, Inertia::exact());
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

/// Solves a·x = b by Gaussian elimination with partial pivoting (small dense systems).
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap();
        a.swap(col, pivot);
        b.swap(col, pivot);
        let pivot_row = a[col].clone();
        for row in col + 1..n {
            let f = a[row][col] / pivot_row[col];
            for (x, p) in a[row].iter_mut().zip(&pivot_row).skip(col) {
                *x -= f * p;
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = vec![0.0; n];
    for row in (0..n).rev() {
        let tail: f64 = (row + 1..n).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - tail) / a[row][row];
    }
    x
}

/// Newton's method with a central-difference Jacobian; panics (failing the test) if it does
/// not converge to |residual| < 1e-10.
fn newton(residual: impl Fn(&[f64]) -> Vec<f64>, start: &[f64]) -> Vec<f64> {
    let mut z = start.to_vec();
    for _ in 0..50 {
        let r = residual(&z);
        if r.iter().all(|v| v.abs() < 1e-10) {
            return z;
        }
        let n = z.len();
        let mut jac = vec![vec![0.0; n]; n];
        for j in 0..n {
            let h = 1e-7 * z[j].abs().max(1.0);
            let (mut zp, mut zm) = (z.clone(), z.clone());
            zp[j] += h;
            zm[j] -= h;
            let (rp, rm) = (residual(&zp), residual(&zm));
            for i in 0..n {
                jac[i][j] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        let step = solve(jac, r.iter().map(|v| -v).collect());
        for (zi, s) in z.iter_mut().zip(step) {
            *zi += s;
        }
    }
    panic!("trim did not converge: residual {:?}", residual(&z));
}

/// Straight and level at sea level: (throttle, elevator°, α rad) with θ = α, POW = TGEAR.
fn level_trim(vt: f64, xcg: f64) -> [f64; 3] {
    let state = |z: &[f64]| {
        [
            vt,
            z[2],
            0.0,
            0.0,
            z[2],
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            F16Engine::commanded_power(z[0]),
        ]
    };
    let z = newton(
        |z| {
            let xd = book_f(&state(z), &[z[0], z[1], 0.0, 0.0], xcg, Inertia::exact());
            vec![xd[0], xd[1], xd[7]]
        },
        &[0.3, -1.0, 0.1],
    );
    // The lateral equations hold by symmetry at β = δa = δr = 0.
    let xd = book_f(&state(&z), &[z[0], z[1], 0.0, 0.0], xcg, Inertia::exact());
    assert!(xd[2] == 0.0 && xd[6] == 0.0 && xd[8] == 0.0);
    [z[0], z[1], z[2]]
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
        let [t, el, a] = level_trim(vt, 0.35);
        assert_printed(&format!("{vt} ft/s throttle"), t, throttle);
        assert_printed(&format!("{vt} ft/s alpha"), a.to_degrees(), alpha_deg);
        assert_printed(&format!("{vt} ft/s elevator"), el, elevator_deg);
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
        let [t, el, a] = level_trim(502.0, xcg);
        assert_printed(&format!("xcg {xcg} alpha"), a, alpha);
        assert_printed(&format!("xcg {xcg} throttle"), t, throttle);
        assert_printed(&format!("xcg {xcg} elevator"), el, elevator);
    }
}

/// The book's turn constraints (Stevens & Lewis eqs. 3.6-5, coordination, and 3.6-3, rate of
/// climb, at γ = 0): the state of a coordinated level turn at rate `psidot` for α, β.
fn turn_state(vt: f64, alpha: f64, beta: f64, psidot: f64, pow: f64) -> [f64; 13] {
    let g = psidot * vt / 32.17;
    let (ta, cb, sb) = (alpha.tan(), beta.cos(), beta.sin());
    let a = 1.0 - g * ta * sb;
    // With γ = 0 (so b = 0 in eq. 3.6-5) the coordination reduces to
    // tan φ = G cos β · a / (cos α · a²).
    let phi = (g * cb / alpha.cos() * a / (a * a)).atan();
    let aa = alpha.cos() * cb;
    let bb = phi.sin() * sb + phi.cos() * alpha.sin() * cb;
    let theta = (aa * bb / (aa * aa)).atan();
    let (st, ct) = theta.sin_cos();
    [
        vt,
        alpha,
        beta,
        phi,
        theta,
        0.0,
        -psidot * st,
        psidot * ct * phi.sin(),
        psidot * ct * phi.cos(),
        0.0,
        0.0,
        0.0,
        pow,
    ]
}

/// Coordinated level turn: (state, controls [throttle, el°, ail°, rdr°]).
fn turn_trim(vt: f64, xcg: f64, psidot: f64) -> ([f64; 13], [f64; 4]) {
    let assemble = |z: &[f64]| {
        let x = turn_state(vt, z[2], z[5], psidot, F16Engine::commanded_power(z[0]));
        (x, [z[0], z[1], z[3], z[4]])
    };
    let z = newton(
        |z| {
            let (x, u) = assemble(z);
            let xd = book_f(&x, &u, xcg, Inertia::exact());
            vec![xd[0], xd[1], xd[2], xd[6], xd[7], xd[8]]
        },
        &[0.8, -2.0, 0.2, 0.0, 0.0, 0.0],
    );
    assemble(&z)
}

#[test]
fn coordinated_turn_table_3_6_3() {
    // Table 3.6-3, fourth column: 502 ft/s, sea level, ψ̇ = 0.3 rad/s, xcg = 0.3.
    let (x, u) = turn_trim(502.0, 0.30, 0.3);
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
        assert_printed(name, value, printed);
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
    let (x, u) = turn_trim(502.0, 0.35, 0.3);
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
        let xd = book_f(x, u, 0.35, Inertia::exact());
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
