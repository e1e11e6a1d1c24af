//! Modes, linearization and transfer functions against independent references: Nelson's
//! published Navion modes, the numerical Jacobian of the nonlinear 6-DOF, and a direct complex
//! evaluation of C(sI − A)⁻¹B + D.

use dynstab::Error;
use dynstab::aircraft::Aircraft;
use dynstab::linear::linearize::relative_discrepancy;
use dynstab::linear::modes::name_modes;
use dynstab::linear::transfer::log_space;
use dynstab::linear::*;
use dynstab::trim::TrimTarget;
use nalgebra::{Complex, DMatrix};

fn lin(name: &str) -> Linearization {
    let ac = Aircraft::load_named_or_file(name).unwrap();
    linearize(&ac, &TrimTarget::level(&ac)).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn wn_zeta(re: f64, im: f64) -> (f64, f64) {
    let wn = re.hypot(im);
    (wn, -re / wn)
}

/// Nelson's printed eigenvalues (3 significant figures; his ωn, ζ are these rounded further).
const NELSON_SP: (f64, f64) = (-2.51, 2.59);
const NELSON_PH: (f64, f64) = (-0.017, 0.213);
const NELSON_DR: (f64, f64) = (-0.487, 2.335);
const NELSON_ROLL_TAU: f64 = 0.1186;
const NELSON_SPIRAL: f64 = -0.0088;

#[test]
fn published_navion_matrices_give_the_published_modes_within_1_percent() {
    // Nelson's state matrices (ft, s; [u, w, q, θ] and [β, p, r, φ]) as transcribed in the
    // project reference; they test the eigen-solver and the naming on the book's own numbers.
    let long = DMatrix::from_row_slice(
        4,
        4,
        &[
            -0.045, 0.036, 0.0, -32.2, -0.369, -2.02, 176.0, 0.0, 0.0019, -0.0396, -2.948, 0.0,
            0.0, 0.0, 1.0, 0.0,
        ],
    );
    let lat_beta = [
        [-0.254, 0.0, -1.0, 0.182_954_545_454_545_48],
        [-15.982, -8.402, 2.193, 0.0],
        [4.495, -0.3498, -0.7605, 0.0],
        [0.0, 1.0, 0.0, 0.0],
    ];
    // To (v, p, r, φ) with v = u0 β: row 0 × u0, column 0 ÷ u0.
    let u0 = 176.0;
    let lat = DMatrix::from_fn(4, 4, |i, j| {
        let mut v = lat_beta[i][j];
        if i == 0 {
            v *= u0;
        }
        if j == 0 {
            v /= u0;
        }
        v
    });
    let modes = name_modes(&long, &lat, u0).unwrap();
    let get = |n: ModeName| modes.iter().find(|m| m.name == n).unwrap();
    // 1 %: the issue's tolerance; the book's figures carry 2–3 significant digits.
    for (name, book) in [
        (ModeName::ShortPeriod, NELSON_SP),
        (ModeName::Phugoid, NELSON_PH),
        (ModeName::DutchRoll, NELSON_DR),
    ] {
        let m = get(name);
        let (wn, z) = wn_zeta(book.0, book.1);
        let (mwn, mz) = (m.natural_frequency_rad_s.unwrap(), m.damping_ratio.unwrap());
        assert!(rel(mwn, wn) < 0.01, "{name:?} ωn {mwn} vs {wn}");
        assert!(rel(mz, z) < 0.01, "{name:?} ζ {mz} vs {z}");
    }
    assert!(
        rel(
            get(ModeName::Roll).time_constant_s.unwrap(),
            NELSON_ROLL_TAU
        ) < 0.01
    );
    assert!(rel(get(ModeName::Spiral).eigenvalue().re, NELSON_SPIRAL) < 0.01);
}

#[test]
fn navion_from_its_nondimensional_derivatives_matches_nelson_within_1_percent() {
    // Nelson's longitudinal example neglects Zq (his A has U0 exactly in the w-row q-column),
    // so CL_q is set to 0 here as in the book; everything else comes from examples/navion.toml
    // through trim → linearize → modes.
    let mut ac = Aircraft::load_named_or_file("navion").unwrap();
    ac.aero.linear_mut().unwrap().CL_q = 0.0;
    let l = linearize(&ac, &TrimTarget::level(&ac)).unwrap();
    let a = analyse(&l).unwrap();
    for (name, book) in [
        (ModeName::ShortPeriod, NELSON_SP),
        (ModeName::Phugoid, NELSON_PH),
        (ModeName::DutchRoll, NELSON_DR),
    ] {
        let m = a.mode(name).unwrap();
        let (wn, z) = wn_zeta(book.0, book.1);
        let (mwn, mz) = (m.natural_frequency_rad_s.unwrap(), m.damping_ratio.unwrap());
        // 1 % (issue); measured: SP 0.0 %/−0.06 %, phugoid −0.5 %/+0.3 %, DR +0.5 %/−0.7 %.
        assert!(rel(mwn, wn) < 0.01, "{name:?} ωn {mwn} vs {wn}");
        assert!(rel(mz, z) < 0.01, "{name:?} ζ {mz} vs {z}");
    }
    let roll = a.mode(ModeName::Roll).unwrap();
    assert!(rel(roll.time_constant_s.unwrap(), NELSON_ROLL_TAU) < 0.01);
    // The spiral root is a small difference of large terms (∝ Lβ Nr − Nβ Lr); Nelson's printed
    // Nβ = 4.495 1/s² is 1.2 % below the 4.550 his own Cnβ, q̄, S, b, Izz give, which moves the
    // root by ~5 %. Checked at 6 % against the book, and at 1 % against the book's matrix above.
    let spiral = a.mode(ModeName::Spiral).unwrap();
    assert!(rel(spiral.eigenvalue().re, NELSON_SPIRAL) < 0.06);
    assert!(spiral.stable);
    // Eigenvector structure: the Dutch roll has |φ/β| ≈ 1 for the Navion, the roll mode is
    // almost pure roll (|β/φ| ≈ 0.07).
    let dr = a.mode(ModeName::DutchRoll).unwrap();
    let phi_beta = dr.amplitude_ratio("phi", "beta").unwrap();
    assert!(phi_beta > 0.3 && phi_beta < 3.0, "φ/β {phi_beta}");
    assert!(roll.amplitude_ratio("beta", "phi").unwrap() < 0.1);
}

#[test]
fn jacobian_of_the_nonlinear_6dof_equals_the_textbook_state_space() {
    // Navion (α0 ≈ 0, Cm_alphadot), seed2-fighter (Ixz ≠ 0, drag polar, α0 = −1.5°) and a
    // variant with every u- and α̇-derivative non-zero trimmed in a 5° climb (θ0 ≠ 0, W0 ≠ 0).
    let navion = Aircraft::load_named_or_file("navion").unwrap();
    let fighter = Aircraft::load_named_or_file("seed2-fighter").unwrap();
    let mut rich = navion.clone();
    rich.aero.linear_mut().unwrap().CL_alphadot = 1.7;
    rich.aero.linear_mut().unwrap().CL_u = 0.05;
    rich.aero.linear_mut().unwrap().CD_u = 0.02;
    rich.aero.linear_mut().unwrap().Cm_u = -0.03;
    rich.aero.linear_mut().unwrap().CD_de = 0.01;
    rich.aero.linear_mut().unwrap().CY_p = -0.1;
    rich.aero.linear_mut().unwrap().CY_r = 0.3;
    rich.aero.linear_mut().unwrap().CY_da = 0.02;
    rich.mass.Ixz = 150.0;
    let climb = TrimTarget {
        flight_path_angle: 5f64.to_radians(),
        ..TrimTarget::level(&rich)
    };
    for (ac, target) in [
        (&navion, TrimTarget::level(&navion)),
        (&fighter, TrimTarget::level(&fighter)),
        (&rich, climb),
    ] {
        let l = linearize(ac, &target).unwrap();
        let j = jacobian_6dof(ac, ac.aero.clone(), &l.trim).unwrap();
        let (jl, jt) = (j.longitudinal().unwrap(), j.lateral().unwrap());
        // 1e-6 relative per entry (issue); exact zeros are compared against 1e-6 of the largest
        // entry in their row/column. Measured worst cases are 1e-7 – 1e-10.
        for (what, num, txt) in [
            ("long A", &jl.a, &l.longitudinal.a),
            ("long B", &jl.b, &l.longitudinal.b),
            ("lat A", &jt.a, &l.lateral.a),
            ("lat B", &jt.b, &l.lateral.b),
        ] {
            let d = relative_discrepancy(num, txt, 1e-6);
            assert!(d < 1e-6, "{}: {what} differs by {d:e}", ac.name);
        }
        // Longitudinal and lateral motions decouple about a wings-level trim.
        assert!(j.coupling() < 1e-9, "coupling {}", j.coupling());
    }
}

/// Direct evaluation of c (jωI − A)⁻¹ b + d by Gaussian elimination with partial pivoting —
/// written here independently of the library's pole/zero path.
fn direct(a: &DMatrix<f64>, b: &[f64], c: &[f64], d: f64, w: f64) -> Complex<f64> {
    let n = b.len();
    let mut m: Vec<Vec<Complex<f64>>> = (0..n)
        .map(|i| {
            let mut row: Vec<Complex<f64>> = (0..n)
                .map(|j| {
                    let diag = if i == j {
                        Complex::new(0.0, w)
                    } else {
                        Complex::new(0.0, 0.0)
                    };
                    diag - a[(i, j)]
                })
                .collect();
            row.push(Complex::new(b[i], 0.0));
            row
        })
        .collect();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&x, &y| m[x][k].norm().total_cmp(&m[y][k].norm()))
            .unwrap();
        m.swap(k, p);
        let pivot = m[k].clone();
        for row in m.iter_mut().skip(k + 1) {
            let f = row[k] / pivot[k];
            for (x, p) in row.iter_mut().zip(&pivot).skip(k) {
                *x -= f * p;
            }
        }
    }
    let mut x = vec![Complex::new(0.0, 0.0); n];
    for i in (0..n).rev() {
        let mut s = m[i][n];
        for j in i + 1..n {
            s -= m[i][j] * x[j];
        }
        x[i] = s / m[i][i];
    }
    x.iter()
        .zip(c)
        .map(|(xi, ci)| xi * *ci)
        .sum::<Complex<f64>>()
        + d
}

#[test]
fn bode_matches_a_direct_evaluation_of_the_state_space() {
    let l = lin("navion");
    let omegas = log_space(1e-3, 1e3, 121).unwrap();
    for (input, output) in [
        ("rudder", "beta"),
        ("rudder", "r"),
        ("aileron", "phi"),
        ("aileron", "p"),
        ("crosswind", "beta"),
        ("elevator", "alpha"),
        ("elevator", "q"),
        ("elevator", "n_z"),
        ("throttle", "u"),
        ("gust", "alpha"),
        ("rudder", "psi"),
    ] {
        let sys = l.channel(input, output).unwrap();
        let tf = TransferFunction::from_siso(&sys).unwrap();
        let bode = tf.bode(&omegas).unwrap();
        for p in &bode {
            let g = direct(&sys.a, &sys.b, &sys.c, sys.d, p.omega_rad_s);
            let (mag_db, phase) = (20.0 * g.norm().log10(), g.arg().to_degrees());
            // Magnitude to 1e-6 dB-relative (≈1e-7 relative in |G|); phase equal modulo 360°
            // to 1e-5°: both are ~1e-12 in exact arithmetic, the slack covers the zeros'
            // conditioning near pole-zero pairs.
            assert!(
                (p.magnitude_db - mag_db).abs() < 1e-6 * mag_db.abs().max(1.0),
                "{input}→{output} at {}: {} vs {mag_db} dB",
                p.omega_rad_s,
                p.magnitude_db
            );
            let dphi = (p.phase_deg - phase).rem_euclid(360.0);
            assert!(
                dphi.min(360.0 - dphi) < 1e-5,
                "{input}→{output} phase {} vs {phase}",
                p.phase_deg
            );
        }
        // Unwrapped phase is continuous: no jumps near 360° between neighbours.
        for w in bode.windows(2) {
            assert!((w[1].phase_deg - w[0].phase_deg).abs() < 90.0);
        }
    }
}

#[test]
fn step_response_settles_on_the_dc_gain_and_impulse_decays() {
    let l = lin("navion");
    for (input, output, t_end) in [
        ("elevator", "alpha", 900.0),
        ("elevator", "u", 900.0),
        ("elevator", "theta", 900.0),
        ("rudder", "beta", 1500.0),
        ("aileron", "p", 1500.0),
    ] {
        let sys = l.channel(input, output).unwrap();
        let tf = TransferFunction::from_siso(&sys).unwrap();
        let dc = tf.require_dc_gain().unwrap();
        // DC gain from the factored form equals −c A⁻¹ b + d computed directly.
        let a_inv = sys.a.clone().try_inverse().unwrap();
        let b = nalgebra::DVector::from_column_slice(&sys.b);
        let c = nalgebra::DVector::from_column_slice(&sys.c);
        let direct_dc = -(c.transpose() * a_inv * b)[(0, 0)] + sys.d;
        assert!(
            (dc - direct_dc).abs() <= 1e-8 * direct_dc.abs(),
            "{dc} vs {direct_dc}"
        );
        let step = time_response(&sys, ResponseKind::Step, t_end, 0.05).unwrap();
        let last = *step.y.last().unwrap();
        // The slowest root (phugoid σ = −0.0167, spiral −0.0084) has decayed by e^{−10} or
        // more over t_end: final value within 1e-3 of the DC gain (relative).
        assert!(
            (last - dc).abs() < 1e-3 * dc.abs(),
            "{input}→{output}: step ends at {last}, DC gain {dc}"
        );
        let imp = time_response(&sys, ResponseKind::Impulse, t_end, 0.05).unwrap();
        let peak = imp.y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(imp.y.last().unwrap().abs() < 1e-3 * peak);
    }
}

#[test]
fn modes_are_named_on_three_aircraft_including_an_unstable_spiral() {
    let expect = |name: &str, names: &[ModeName]| {
        let a = analyse(&lin(name)).unwrap();
        let got: Vec<ModeName> = a.modes.iter().map(|m| m.name).collect();
        assert_eq!(got, names, "{name}");
        a
    };
    use ModeName::*;
    let navion = expect("navion", &[ShortPeriod, Phugoid, DutchRoll, Roll, Spiral]);
    assert!(navion.modes.iter().all(|m| m.stable));
    let sp = navion.mode(ShortPeriod).unwrap();
    let ph = navion.mode(Phugoid).unwrap();
    assert!(sp.natural_frequency_rad_s.unwrap() > 10.0 * ph.natural_frequency_rad_s.unwrap());
    // Short period is α-dominated, phugoid speed-dominated.
    assert!(sp.amplitude_ratio("alpha", "u/V0").unwrap() > 1.0);
    assert!(ph.amplitude_ratio("u/V0", "alpha").unwrap() > 1.0);

    let fighter = expect(
        "seed2-fighter",
        &[ShortPeriod, Phugoid, DutchRoll, Roll, Spiral],
    );
    let spiral = fighter.mode(Spiral).unwrap();
    assert!(!spiral.stable, "seed2-fighter spiral should diverge");
    let l = spiral.eigenvalue().re;
    assert!(spiral.time_to_half_s.is_none());
    assert!((spiral.time_to_double_s.unwrap() - std::f64::consts::LN_2 / l).abs() < 1e-12);

    let rs = expect(
        "roll-spiral-demo",
        &[ShortPeriod, Phugoid, DutchRoll, RollSpiral],
    );
    let m = rs.mode(RollSpiral).unwrap();
    let dr = rs.mode(DutchRoll).unwrap();
    assert!(m.natural_frequency_rad_s.unwrap() < dr.natural_frequency_rad_s.unwrap());
    assert!(m.amplitude_ratio("beta", "phi").unwrap() < dr.amplitude_ratio("beta", "phi").unwrap());
}

#[test]
fn mode_figures_follow_from_the_eigenvalues() {
    let a = analyse(&lin("navion")).unwrap();
    let dr = a.mode(ModeName::DutchRoll).unwrap();
    let l = dr.eigenvalue();
    let wn = dr.natural_frequency_rad_s.unwrap();
    let z = dr.damping_ratio.unwrap();
    // Exact identities (to round-off): ωn = |λ|, ζωn = −σ, period 2π/ωd, T½ = ln2/|σ|.
    assert!((wn - l.norm()).abs() < 1e-12 * wn);
    assert!((z * wn + l.re).abs() < 1e-12 * wn);
    assert!((dr.period_s.unwrap() - 2.0 * std::f64::consts::PI / l.im).abs() < 1e-12);
    assert!((dr.time_to_half_s.unwrap() + std::f64::consts::LN_2 / l.re).abs() < 1e-12);
    // Eigenvectors satisfy A v = λ v (β-scaled lateral matrix).
    let l4 = lin("navion");
    let v0 = l4.reference.speed;
    let mut lat = l4.lateral.a.view((0, 0), (4, 4)).into_owned();
    for j in 0..4 {
        lat[(0, j)] /= v0;
        lat[(j, 0)] *= v0;
    }
    let v: Vec<Complex<f64>> = dr.eigenvectors[0]
        .iter()
        .map(|c| Complex::new(c[0], c[1]))
        .collect();
    for i in 0..4 {
        let av: Complex<f64> = (0..4).map(|j| v[j] * lat[(i, j)]).sum();
        assert!((av - l * v[i]).norm() < 1e-9, "row {i}");
    }
    // Approximations: short period within 1 % of the full model for the Navion.
    let sp = &a.approximations[0];
    assert!(sp.frequency_error.unwrap().abs() < 0.01 && sp.damping_error.unwrap().abs() < 0.01);
}

#[test]
fn bad_input_gives_clear_errors() {
    let ac = Aircraft::load_named_or_file("navion").unwrap();
    // No trim: far too slow for the linear model.
    let slow = linearize(
        &ac,
        &TrimTarget {
            speed: 8.0,
            ..TrimTarget::level(&ac)
        },
    );
    assert!(
        matches!(slow, Err(Error::Physics(ref m)) if m.contains("no trim")),
        "{slow:?}"
    );
    let l = lin("navion");
    let e = l.channel("rudder", "sideslip").unwrap_err().to_string();
    assert!(
        e.contains("unknown output 'sideslip'") && e.contains("beta"),
        "{e}"
    );
    let e = l.channel("flaps", "beta").unwrap_err().to_string();
    assert!(e.contains("unknown input 'flaps'"), "{e}");
    let e = l.channel("elevator", "beta").unwrap_err().to_string();
    assert!(e.contains("decouple"), "{e}");
    // Singular system: heading integrates yaw rate, so rudder → ψ has no DC gain.
    let tf = l.transfer_function("rudder", "psi").unwrap();
    let e = tf.require_dc_gain().unwrap_err().to_string();
    assert!(e.contains("singular system"), "{e}");
    // A pole exactly on the imaginary axis makes the Bode evaluation there singular.
    let osc = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, 0.0]),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
        DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
        DMatrix::zeros(1, 1),
        &["x", "xdot"],
        &["f"],
        &["x"],
    )
    .unwrap();
    let tf = TransferFunction::from_siso(&osc.siso("f", "x").unwrap()).unwrap();
    let e = tf.bode(&[2.0]).unwrap_err().to_string();
    assert!(e.contains("singular system"), "{e}");
    // Non-finite matrices are refused.
    let nan = StateSpace::new(
        DMatrix::from_element(1, 1, f64::NAN),
        DMatrix::zeros(1, 1),
        DMatrix::zeros(1, 1),
        DMatrix::zeros(1, 1),
        &["x"],
        &["u"],
        &["y"],
    );
    assert!(nan.is_err());
}

/// A double zero at the origin (crosswind → yaw rate: a steady crosswind gives no steady yaw
/// rate) comes out of the root finder as ±1e-9-sized noise; the default Bode range must still
/// start a decade below the slowest real corner (the spiral, 0.00835 rad/s), not at 1e-10.
#[test]
fn bode_range_ignores_root_finder_noise_at_the_origin() {
    let ac = dynstab::aircraft::Aircraft::load_named_or_file("navion").unwrap();
    let lin = dynstab::linear::linearize(&ac, &dynstab::trim::TrimTarget::level(&ac)).unwrap();
    let tf = lin.transfer_function("crosswind", "r").unwrap();
    let (lo, hi) = tf.default_range();
    let spiral = tf
        .poles
        .iter()
        .map(|p| p[0].hypot(p[1]))
        .fold(f64::INFINITY, f64::min);
    assert!(
        (lo - spiral / 10.0).abs() < 1e-12,
        "lo {lo}, spiral {spiral}"
    );
    assert!(hi > 10.0 && hi < 1000.0, "hi {hi}");
}
