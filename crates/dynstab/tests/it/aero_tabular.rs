//! Nonlinear tabular aerodynamics: a table sampled from a linear model reproduces it; the file
//! format, its validation and the out-of-table rule (hold the edge value, warn once).

use std::sync::Arc;

use dynstab::aero::tabular::{Coefficient, Multiplier, TableTerm, TabularAero, Variable};
use dynstab::aero::{AeroInput, AeroModel, Aerodynamics, Controls, LinearDerivatives};
use dynstab::aircraft::Aircraft;
use dynstab::linear::linearize::relative_discrepancy;
use dynstab::linear::{linearize, linearize_numerical};
use dynstab::numerics::interp::Grid;
use dynstab::trim::{TrimTarget, trim, trim_turn};

fn deg(v: &[f64]) -> Vec<f64> {
    v.iter().map(|d| d.to_radians()).collect()
}

/// One 1-D term `coefficient += multiplier · (slope·x + offset)` sampled on `breakpoints`.
fn line(
    coefficient: Coefficient,
    variable: Variable,
    multiplier: Multiplier,
    breakpoints: &[f64],
    offset: f64,
    slope: f64,
) -> TableTerm {
    let values = breakpoints.iter().map(|x| offset + slope * x).collect();
    let grid = Grid::new("sampled", vec![breakpoints.to_vec()], values).unwrap();
    TableTerm::new(
        format!("{} over {}", coefficient.name(), variable.name()),
        coefficient,
        vec![variable],
        multiplier,
        grid,
    )
    .unwrap()
}

/// A damping table vs α holding the constant `value`.
fn damping(coefficient: Coefficient, multiplier: Multiplier, value: f64) -> TableTerm {
    line(
        coefficient,
        Variable::Alpha,
        multiplier,
        &deg(&[-10.0, 0.0, 20.0]),
        value,
        0.0,
    )
}

/// The linear model as tables, built up as DATCOM data are: base tables vs α (and a 2-D
/// Cm(α, δe) table), control increments, damping tables vs α.
fn sampled(d: &LinearDerivatives) -> TabularAero {
    use Coefficient::*;
    use Multiplier::{AlphadotHat, One, PHat, QHat, RHat};
    use Variable::*;
    let alpha = deg(&[-10.0, -4.0, 0.0, 5.0, 12.0, 20.0]);
    let beta = deg(&[-15.0, 0.0, 15.0]);
    let de = deg(&[-25.0, 0.0, 20.0]);
    let da = deg(&[-20.0, 20.0]);
    let dr = deg(&[-30.0, 30.0]);
    let u = [-0.5, 0.0, 0.5];
    // Cm(α, δe) on a 6 × 3 grid: bilinear data are reproduced exactly.
    let cm_values = alpha
        .iter()
        .flat_map(|a| de.iter().map(move |e| d.Cm0 + d.Cm_alpha * a + d.Cm_de * e))
        .collect();
    let cm = TableTerm::new(
        "Cm(alpha, elevator)",
        Pitch,
        vec![Alpha, Elevator],
        One,
        Grid::new("Cm", vec![alpha.clone(), de.clone()], cm_values).unwrap(),
    )
    .unwrap();
    TabularAero::new(vec![
        line(Lift, Alpha, One, &alpha, d.CL0, d.CL_alpha),
        line(Lift, Elevator, One, &de, 0.0, d.CL_de),
        line(Lift, UHat, One, &u, 0.0, d.CL_u),
        damping(Lift, QHat, d.CL_q),
        damping(Lift, AlphadotHat, d.CL_alphadot),
        line(Drag, Alpha, One, &alpha, d.CD0, d.CD_alpha),
        line(Drag, Elevator, One, &de, 0.0, d.CD_de),
        line(Drag, UHat, One, &u, 0.0, d.CD_u),
        cm,
        line(Pitch, UHat, One, &u, 0.0, d.Cm_u),
        damping(Pitch, QHat, d.Cm_q),
        damping(Pitch, AlphadotHat, d.Cm_alphadot),
        line(Side, Beta, One, &beta, 0.0, d.CY_beta),
        line(Side, Aileron, One, &da, 0.0, d.CY_da),
        line(Side, Rudder, One, &dr, 0.0, d.CY_dr),
        damping(Side, PHat, d.CY_p),
        damping(Side, RHat, d.CY_r),
        line(Roll, Beta, One, &beta, 0.0, d.Cl_beta),
        line(Roll, Aileron, One, &da, 0.0, d.Cl_da),
        line(Roll, Rudder, One, &dr, 0.0, d.Cl_dr),
        damping(Roll, PHat, d.Cl_p),
        damping(Roll, RHat, d.Cl_r),
        line(Yaw, Beta, One, &beta, 0.0, d.Cn_beta),
        line(Yaw, Aileron, One, &da, 0.0, d.Cn_da),
        line(Yaw, Rudder, One, &dr, 0.0, d.Cn_dr),
        damping(Yaw, PHat, d.Cn_p),
        damping(Yaw, RHat, d.Cn_r),
    ])
    .unwrap()
}

fn navion_pair() -> (Aircraft, Aircraft) {
    let linear = Aircraft::load_named_or_file("navion").unwrap();
    let d = *linear.aero.linear().unwrap();
    let mut tabular = linear.clone();
    tabular.aero = Aerodynamics::Tabular(Arc::new(sampled(&d)));
    tabular.validate().unwrap();
    (linear, tabular)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-12)
}

#[test]
fn the_sampled_table_evaluates_as_the_linear_model_inside_the_table() {
    let (linear, tabular) = navion_pair();
    for (alpha, beta, de, q, r) in [(0.02, 0.0, 0.01, 0.0, 0.0), (0.15, -0.1, -0.2, 0.01, -0.02)] {
        let input = AeroInput {
            alpha,
            beta,
            p_hat: 0.003,
            q_hat: q,
            r_hat: r,
            u_hat: 0.1,
            mach: 0.16,
            controls: Controls {
                elevator: de,
                aileron: 0.05,
                rudder: -0.1,
                ..Controls::default()
            },
        };
        let a = linear.aero.evaluate(&input);
        let b = tabular.aero.evaluate(&input);
        for (x, y) in [
            (a.base.lift, b.base.lift),
            (a.base.drag, b.base.drag),
            (a.base.side, b.base.side),
            (a.base.roll, b.base.roll),
            (a.base.pitch, b.base.pitch),
            (a.base.yaw, b.base.yaw),
            (a.per_alphadot_hat.pitch, b.per_alphadot_hat.pitch),
        ] {
            assert!((x - y).abs() < 1e-13, "{x} vs {y}");
        }
    }
}

#[test]
fn the_sampled_table_reproduces_trim_and_modes_of_the_linear_model() {
    let (linear, tabular) = navion_pair();
    for gamma in [0.0, 3f64.to_radians()] {
        let target = TrimTarget {
            flight_path_angle: gamma,
            ..TrimTarget::level(&linear)
        };
        let a = trim(&linear, &target).unwrap();
        let b = trim(&tabular, &target).unwrap();
        // α and δe are near zero: compare against the scale of the angles (1e-6 rad).
        assert!((a.alpha - b.alpha).abs() < 1e-9, "{} {}", a.alpha, b.alpha);
        assert!((a.elevator - b.elevator).abs() < 1e-9);
        assert!(rel(b.thrust, a.thrust) < 1e-6);
        let la = linearize(&linear, &target).unwrap();
        let lb = linearize(&tabular, &target).unwrap();
        for (what, x, y) in [
            ("long A", &lb.longitudinal.a, &la.longitudinal.a),
            ("long B", &lb.longitudinal.b, &la.longitudinal.b),
            ("lat A", &lb.lateral.a, &la.lateral.a),
            ("lat B", &lb.lateral.b, &la.lateral.b),
        ] {
            let d = relative_discrepancy(x, y, 1e-6);
            assert!(d < 1e-6, "{what} differs by {d:e}");
        }
        // Eigenvalues (the modes) to 1e-6 relative.
        for (x, y) in [
            (&lb.longitudinal.a, &la.longitudinal.a),
            (&lb.lateral.a, &la.lateral.a),
        ] {
            let mut ex: Vec<_> = x.complex_eigenvalues().iter().copied().collect();
            let mut ey: Vec<_> = y.complex_eigenvalues().iter().copied().collect();
            let key = |z: &nalgebra::Complex<f64>| {
                (z.re * 1e6).round() as i64 * 10_000_000 + (z.im * 1e3).round() as i64
            };
            ex.sort_by_key(key);
            ey.sort_by_key(key);
            for (p, q) in ex.iter().zip(&ey) {
                assert!((p - q).norm() <= 1e-6 * q.norm().max(1e-3), "{p} vs {q}");
            }
        }
    }
    // The coordinated turn trims the same too.
    let v = linear.condition.speed;
    let a = trim_turn(&linear, v, 0.0, 30f64.to_radians()).unwrap();
    let b = trim_turn(&tabular, v, 0.0, 30f64.to_radians()).unwrap();
    for (x, y) in a.controls.iter().zip(&b.controls) {
        assert!((x - y).abs() < 1e-9);
    }
    assert!((a.beta - b.beta).abs() < 1e-9 && rel(b.thrust, a.thrust) < 1e-6);
}

#[test]
fn linear_model_linearized_numerically_matches_the_textbook_form() {
    for name in ["navion", "seed2-fighter", "roll-spiral-demo"] {
        let ac = Aircraft::load_named_or_file(name).unwrap();
        let text = linearize(&ac, &TrimTarget::level(&ac)).unwrap();
        let num = linearize_numerical(&ac, &text.trim).unwrap();
        for (what, x, y) in [
            ("long A", &num.longitudinal.a, &text.longitudinal.a),
            ("long B", &num.longitudinal.b, &text.longitudinal.b),
            ("lat A", &num.lateral.a, &text.lateral.a),
            ("lat B", &num.lateral.b, &text.lateral.b),
        ] {
            let d = relative_discrepancy(x, y, 1e-6);
            assert!(d < 1e-6, "{name}: {what} differs by {d:e}");
        }
        // n_α from the model's lift slope equals q̄S·CL_α/W.
        assert!(rel(num.reference.n_alpha, text.reference.n_alpha) < 1e-8);
        // Lateral derivatives read off the Jacobian match (no α̇ folding there).
        assert!(rel(num.derivatives.Lp_primed, text.derivatives.Lp_primed) < 1e-6);
        assert!(rel(num.derivatives.Nr, text.derivatives.Nr) < 1e-6);
    }
}

const TABLE_FILE: &str = r#"
name = "table-test"
[reference]
area = 16.0
span = 10.0
chord = 1.6
[mass]
mass = 1200.0
Ixx = 1400.0
Iyy = 4000.0
Izz = 4800.0
[condition]
speed = 50.0
altitude = 0.0
[aero]
model = "tabular"
angle_unit = "deg"

[[aero.table]]
coefficient = "CL"
variables = ["alpha", "mach"]
alpha = [-10, 0, 10, 20]
mach = [0.1, 0.3]
values = [[-0.5, -0.55], [0.3, 0.31], [1.1, 1.15], [1.4, 1.5]]

[[aero.table]]
coefficient = "CD"
variables = ["alpha"]
alpha = [-10, 0, 10, 20]
values = [0.06, 0.03, 0.07, 0.2]

[[aero.table]]
coefficient = "Cm"
variables = ["alpha", "elevator"]
alpha = [-10, 20]
elevator = [-20, 20]
values = [[0.5, -0.4], [0.1, -0.8]]

[[aero.table]]
coefficient = "Cm"
multiplier = "q_hat"
variables = ["alpha"]
alpha = [-10, 20]
values = [-12.0, -8.0]

[[aero.table]]
coefficient = "CY"
variables = ["beta"]
beta = [-20, 20]
values = [0.2, -0.2]

[[aero.table]]
coefficient = "Cl"
variables = ["beta"]
beta = [-20, 20]
values = [0.03, -0.03]

[[aero.table]]
coefficient = "Cl"
multiplier = "p_hat"
values = -0.45

[[aero.table]]
coefficient = "Cl"
variables = ["aileron"]
aileron = [-20, 20]
values = [0.05, -0.05]

[[aero.table]]
coefficient = "Cn"
variables = ["beta"]
beta = [-20, 20]
values = [-0.03, 0.03]

[[aero.table]]
coefficient = "Cn"
multiplier = "r_hat"
values = -0.12

[[aero.table]]
coefficient = "Cn"
variables = ["rudder"]
rudder = [-30, 30]
values = [0.04, -0.04]
"#;

#[test]
fn the_file_format_is_read_with_degrees_and_interpolates_exactly_on_and_linearly_between() {
    let ac = Aircraft::from_toml_str(TABLE_FILE, "table.toml").unwrap();
    assert!(matches!(ac.aero, Aerodynamics::Tabular(_)));
    let eval = |alpha_deg: f64, mach: f64, de_deg: f64, q_hat: f64| {
        ac.aero
            .evaluate(&AeroInput {
                alpha: alpha_deg.to_radians(),
                mach,
                q_hat,
                controls: Controls {
                    elevator: de_deg.to_radians(),
                    ..Controls::default()
                },
                ..AeroInput::default()
            })
            .base
    };
    // On breakpoints: the tabulated values.
    assert!((eval(10.0, 0.3, 0.0, 0.0).lift - 1.15).abs() < 1e-14);
    assert!((eval(0.0, 0.1, 0.0, 0.0).drag - 0.03).abs() < 1e-14);
    // Between: linear in each variable (α = 5°, M = 0.2: mean of the four corners).
    let mid = eval(5.0, 0.2, 0.0, 0.0).lift;
    assert!(
        (mid - (0.3 + 0.31 + 1.1 + 1.15) / 4.0).abs() < 1e-14,
        "{mid}"
    );
    // Cm(α, δe) bilinear: at α = 5°, δe = 0 → mean over δe at the α fraction 0.5.
    let cm = eval(5.0, 0.2, 0.0, 0.0).pitch;
    assert!(
        (cm - 0.5 * ((0.5 - 0.4) / 2.0 + (0.1 - 0.8) / 2.0)).abs() < 1e-14,
        "{cm}"
    );
    // Damping table times q̂.
    let dq = eval(5.0, 0.2, 0.0, 0.01).pitch - cm;
    assert!((dq - 0.01 * -10.0).abs() < 1e-14, "{dq}");
    // It trims.
    let t = trim(&ac, &TrimTarget::level(&ac)).unwrap();
    assert!(t.max_residual() < 1e-8);
}

#[test]
fn out_of_table_inputs_hold_the_edge_value_and_are_reported_once() {
    let ac = Aircraft::from_toml_str(TABLE_FILE, "table.toml").unwrap();
    let Aerodynamics::Tabular(t) = &ac.aero else {
        panic!("tabular expected")
    };
    assert!(t.out_of_range_tables().is_empty());
    let at = |alpha_deg: f64, mach: f64| {
        t.evaluate(&AeroInput {
            alpha: alpha_deg.to_radians(),
            mach,
            ..AeroInput::default()
        })
        .base
        .lift
    };
    assert_eq!(at(35.0, 0.3), at(20.0, 0.3));
    assert_eq!(at(-40.0, 0.05), at(-10.0, 0.1));
    assert_eq!(at(45.0, 0.9), 1.5);
    let left = t.out_of_range_tables();
    // CL (α and Mach), CD (α), Cm (α) and the Cm q̂ table (α) were left; each reported once.
    assert!(
        left.iter()
            .any(|m| m.contains("aero.table[0]") && m.contains("CL")),
        "{left:?}"
    );
    assert_eq!(
        left.iter().filter(|m| m.contains("aero.table[0]")).count(),
        1
    );
    assert!(left.iter().all(|m| m.contains("holding the edge value")));
}

#[test]
fn bad_tables_give_errors_naming_the_file_and_field() {
    let cases = [
        (
            TABLE_FILE.replace(
                "alpha = [-10, 0, 10, 20]\nmach",
                "alpha = [-10, 10, 0, 20]\nmach",
            ),
            "strictly increasing",
        ),
        (
            TABLE_FILE.replace(
                "values = [0.06, 0.03, 0.07, 0.2]",
                "values = [0.06, 0.03, 0.07]",
            ),
            "3 entries at depth 0, but the breakpoints give 4",
        ),
        (
            TABLE_FILE.replace(
                "variables = [\"beta\"]\nbeta = [-20, 20]\nvalues = [0.2, -0.2]",
                "variables = [\"gamma\"]\nbeta = [-20, 20]\nvalues = [0.2, -0.2]",
            ),
            "unknown table variable 'gamma'",
        ),
        (
            TABLE_FILE.replace("coefficient = \"CD\"", "coefficient = \"CX\""),
            "unknown coefficient 'CX'",
        ),
        (
            TABLE_FILE.replace("multiplier = \"q_hat\"", "multiplier = \"w_hat\""),
            "unknown multiplier 'w_hat'",
        ),
        (
            TABLE_FILE.replace("elevator = [-20, 20]\n", ""),
            "no 'elevator' breakpoints",
        ),
        (
            TABLE_FILE.replace("angle_unit = \"deg\"", "angle_unit = \"grad\""),
            "expected \"rad\" or \"deg\"",
        ),
        (
            TABLE_FILE.replace("values = -0.45", "values = -0.45\nslope = 2"),
            "unknown key 'slope'",
        ),
    ];
    for (text, expected) in cases {
        let e = Aircraft::from_toml_str(&text, "bad.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(expected) && e.contains("bad.toml"),
            "{expected}: {e}"
        );
    }
    // A shape error names the table.
    let e = Aircraft::from_toml_str(
        &TABLE_FILE.replace(
            "values = [0.06, 0.03, 0.07, 0.2]",
            "values = [0.06, 0.03, 0.07]",
        ),
        "bad.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("aero.table[1].values"), "{e}");
    // A tabular aircraft cannot be written back as a file (only the linear model can).
    let ac = Aircraft::from_toml_str(TABLE_FILE, "table.toml").unwrap();
    assert!(
        ac.to_toml_string()
            .unwrap_err()
            .to_string()
            .contains("tabular")
    );
}
