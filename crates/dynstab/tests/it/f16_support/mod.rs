//! The book's equations of motion for the F-16 tests, written out in Stevens & Lewis's own form
//! (its subroutine F: state VT, α, β, φ, θ, ψ, P, Q, R, north, east, h, POW; English units),
//! using only the library's coefficient look-ups and engine functions, plus a small Newton
//! trim. Shared by `f16_book.rs` (against the printed tables) and `f16_library.rs` (against
//! dynstab's own 6-DOF and trim).

use dynstab::aero::f16::{self, tables};
use dynstab::propulsion::F16Engine;

/// Degrees per radian as the book's program has it (RTOD).
const RTOD: f64 = 57.29578;

/// The book's ADC in English units: (Mach, q̄ lbf/ft²).
pub fn adc(vt: f64, alt_ft: f64) -> (f64, f64) {
    let tfac = 1.0 - 0.703e-5 * alt_ft;
    let t = if alt_ft >= 35_000.0 {
        390.0
    } else {
        519.0 * tfac
    };
    let rho = 2.377e-3 * tfac.powf(4.14);
    (vt / (1.4 * 1716.3 * t).sqrt(), 0.5 * rho * vt * vt)
}

/// ISA (dynstab's `atmosphere`) in the same English form: (Mach, q̄ lbf/ft²).
pub fn isa(vt: f64, alt_ft: f64) -> (f64, f64) {
    use dynstab::aero::f16::units::{FOOT, SLUG_PER_FOOT3};
    let air = dynstab::atmosphere::isa_unchecked(alt_ft * FOOT);
    let rho = air.density / SLUG_PER_FOOT3;
    (vt * FOOT / air.speed_of_sound, 0.5 * rho * vt * vt)
}

/// The nine inertia combinations c1…c9 of the book's moment equations.
#[derive(Clone, Copy)]
pub struct Inertia(pub [f64; 9]);

impl Inertia {
    /// As printed in the program that produced the book's check case (1st-edition listing).
    pub const PRINTED: Inertia = Inertia([
        -0.770, 0.02755, 1.055e-4, 1.642e-6, 0.9604, 1.759e-2, 1.792e-5, -0.7336, 1.587e-5,
    ]);

    /// Computed from Jx, Jy, Jz, Jxz (Stevens & Lewis eq. 1.5-?, the 2nd/3rd-edition form).
    pub fn exact() -> Inertia {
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

/// What the equations are evaluated with: inertia constants, gravity (ft/s²) and atmosphere.
#[derive(Clone, Copy)]
pub struct Setting {
    /// c1…c9.
    pub inertia: Inertia,
    /// Gravity, ft/s².
    pub gravity: f64,
    /// (VT ft/s, h ft) → (Mach, q̄ lbf/ft²).
    pub air: fn(f64, f64) -> (f64, f64),
    /// Degrees per radian for the table look-ups (the book's RTOD = 57.29578, or exact).
    pub degrees_per_radian: f64,
}

impl Setting {
    /// The program that printed the check case: rounded c1…c9, g = 32.17, ADC.
    pub const CHECK_CASE: Setting = Setting {
        inertia: Inertia::PRINTED,
        gravity: 32.17,
        air: adc,
        degrees_per_radian: RTOD,
    };

    /// The 2nd/3rd-edition listing: exact inertias, g = 32.17, ADC.
    pub fn book() -> Setting {
        Setting {
            inertia: Inertia::exact(),
            gravity: 32.17,
            air: adc,
            degrees_per_radian: RTOD,
        }
    }

    /// What dynstab's 6-DOF uses: exact inertias, standard gravity, ISA, exact 180/π.
    pub fn dynstab() -> Setting {
        Setting {
            inertia: Inertia::exact(),
            gravity: dynstab::atmosphere::G0 / dynstab::aero::f16::units::FOOT,
            air: isa,
            degrees_per_radian: 180.0 / std::f64::consts::PI,
        }
    }
}

/// The book's subroutine F: state derivative of x (13 states) for controls
/// u = [throttle, elevator°, aileron°, rudder°] with the CG at `xcg` (fraction of c̄).
/// The mass is the program's WEIGHT/GD = 20 490.446/32.17 slug whatever `setting.gravity`.
pub fn book_f(x: &[f64; 13], u: &[f64; 4], xcg: f64, setting: Setting) -> [f64; 13] {
    let (s, b, cbar, xcgr, hx) = (300.0, 30.0, 11.32, 0.35, 160.0);
    let (g, mass) = (setting.gravity, f16::MASS_SLUG);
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
    let (alpha, beta) = (
        alpha_r * setting.degrees_per_radian,
        beta_r * setting.degrees_per_radian,
    );
    let mut xd = [0.0; 13];
    let (amach, qbar) = (setting.air)(vt, alt);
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
    let [c1, c2, c3, c4, c5, c6, c7, c8, c9] = setting.inertia.0;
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
pub struct Printed(pub f64, pub f64);

/// Whether `value` agrees with `printed` to its printed digits (see the module tolerances).
pub fn agrees(value: f64, printed: Printed) -> bool {
    (value - printed.0).abs() <= printed.1.max(3e-7 * printed.0.abs())
}

/// Whether `value` rounds to `printed` at its last printed digit (half a unit).
pub fn rounds_to(value: f64, printed: Printed) -> bool {
    (value - printed.0).abs() <= 0.5 * printed.1 * (1.0 + 1e-9)
}

/// Asserts [`rounds_to`].
pub fn assert_rounds_to(what: &str, value: f64, printed: Printed) {
    assert!(
        rounds_to(value, printed),
        "{what}: {value} does not round to the printed {} (last digit {})",
        printed.0,
        printed.1
    );
}

pub fn assert_printed(what: &str, value: f64, printed: Printed) {
    assert!(
        agrees(value, printed),
        "{what}: {value} vs printed {} (last digit {})",
        printed.0,
        printed.1
    );
}

/// Solves a·x = b by Gaussian elimination with partial pivoting (small dense systems).
pub fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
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
pub fn newton(residual: impl Fn(&[f64]) -> Vec<f64>, start: &[f64]) -> Vec<f64> {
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
pub fn level_trim(vt: f64, xcg: f64, setting: Setting) -> [f64; 3] {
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
            let xd = book_f(&state(z), &[z[0], z[1], 0.0, 0.0], xcg, setting);
            vec![xd[0], xd[1], xd[7]]
        },
        &[0.3, -1.0, 0.1],
    );
    // The lateral equations hold by symmetry at β = δa = δr = 0.
    let xd = book_f(&state(&z), &[z[0], z[1], 0.0, 0.0], xcg, setting);
    assert!(xd[2] == 0.0 && xd[6] == 0.0 && xd[8] == 0.0);
    [z[0], z[1], z[2]]
}

/// The book's turn constraints (Stevens & Lewis eqs. 3.6-5, coordination, and 3.6-3, rate of
/// climb, at γ = 0): the state of a coordinated level turn at rate `psidot` for α, β.
pub fn turn_state(
    vt: f64,
    alpha: f64,
    beta: f64,
    psidot: f64,
    pow: f64,
    gravity: f64,
) -> [f64; 13] {
    let g = psidot * vt / gravity;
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
pub fn turn_trim(vt: f64, xcg: f64, psidot: f64, setting: Setting) -> ([f64; 13], [f64; 4]) {
    let assemble = |z: &[f64]| {
        let x = turn_state(
            vt,
            z[2],
            z[5],
            psidot,
            F16Engine::commanded_power(z[0]),
            setting.gravity,
        );
        (x, [z[0], z[1], z[3], z[4]])
    };
    let z = newton(
        |z| {
            let (x, u) = assemble(z);
            let xd = book_f(&x, &u, xcg, setting);
            vec![xd[0], xd[1], xd[2], xd[6], xd[7], xd[8]]
        },
        &[0.8, -2.0, 0.2, 0.0, 0.0, 0.0],
    );
    assemble(&z)
}

/// Table 3.5-2: the check case.
pub const CHECK_X: [f64; 13] = [
    500.0, 0.5, -0.2, -1.0, 1.0, -1.0, 0.7, -0.8, 0.9, 1000.0, 900.0, 10_000.0, 90.0,
];
pub const CHECK_U: [f64; 4] = [0.9, 20.0, -15.0, -20.0];
pub const CHECK_XCG: f64 = 0.4;
pub const CHECK_XD: [Printed; 13] = [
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
pub const STATE_NAMES: [&str; 13] = [
    "VT", "alpha", "beta", "phi", "theta", "psi", "P", "Q", "R", "north", "east", "h", "POW",
];

/// Table 3.6-2: VT ft/s, then throttle, α°, elevator° with the unit of each last digit.
pub const SWEEP: [(f64, Printed, Printed, Printed); 16] = [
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

/// Table 3.6-3, 502 ft/s at sea level: xcg, α = θ (rad), throttle, elevator (°).
pub const LEVEL_502_FT_S: [(f64, Printed, Printed, Printed); 3] = [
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

/// Table 3.6-3, coordinated-turn column (502 ft/s, sea level, ψ̇ = 0.3 rad/s, xcg = 0.3):
/// name, printed value (rad, rad/s, throttle fraction, degrees for the controls). The aileron
/// (printed 0.09891°) is not here: the book's simplex stopped short of convergence in it.
pub const TURN_TABLE_3_6_3: [(&str, Printed); 10] = [
    ("alpha", Printed(0.2485, 1e-4)),
    ("beta", Printed(4.8e-4, 1e-5)),
    ("phi", Printed(1.367, 1e-3)),
    ("theta", Printed(0.05185, 1e-5)),
    ("P", Printed(-0.01555, 1e-5)),
    ("Q", Printed(0.2934, 1e-4)),
    ("R", Printed(0.06071, 1e-5)),
    ("throttle", Printed(0.8499, 1e-4)),
    ("elevator", Printed(-6.256, 1e-3)),
    ("rudder", Printed(-0.4218, 1e-4)),
];
