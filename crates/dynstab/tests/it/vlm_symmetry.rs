//! Symmetry, invariance and consistency checks of the vortex-lattice derivatives.

use dynstab::aero::vlm::{Analysis, Condition, Options, RateModel, analyse, table_map};
use dynstab::geometry::Geometry;

fn load(name: &str) -> Geometry {
    Geometry::load(name).expect("built-in geometry")
}

fn run_with(g: &Geometry, alpha_deg: f64, beta_deg: f64, options: &Options) -> Analysis {
    let c = Condition {
        alpha: alpha_deg.to_radians(),
        beta: beta_deg.to_radians(),
        mach: g.mach,
    };
    analyse(g, &c, options).expect("analysis")
}

fn run(g: &Geometry, alpha_deg: f64, beta_deg: f64) -> Analysis {
    run_with(g, alpha_deg, beta_deg, &Options::default())
}

const LATERAL_COEFS: [&str; 3] = ["CY", "Cl", "Cn"];

fn is_lateral_var(var: &str) -> bool {
    matches!(var, "beta" | "p" | "r" | "da" | "dr")
}

fn split(name: &str) -> (&str, &str) {
    name.split_once('_').expect("COEF_VAR")
}

/// Largest magnitude in a table, to scale "zero" tolerances.
fn scale(a: &Analysis) -> f64 {
    table_map(&a.body_axes)
        .values()
        .map(|v| v.abs())
        .fold(0.0, f64::max)
}

#[test]
fn symmetric_aircraft_has_no_lateral_coupling_at_zero_sideslip() {
    for name in ["uav", "transport", "uav-vtail47"] {
        let a = run(&load(name), 5.0, 0.0);
        // Rounding only: the lattice is mirrored exactly. 1e-10 of the largest derivative.
        let tol = 1e-10 * scale(&a);
        for table in [&a.body_axes, &a.stability_axes] {
            for (n, v) in &table_map(table) {
                let (coef, var) = split(n);
                if LATERAL_COEFS.contains(&coef) != is_lateral_var(var) {
                    assert!(v.abs() < tol, "{name}: {n} = {v} should vanish");
                }
            }
        }
        let t = &a.totals;
        assert!(
            t.CY.abs() < tol && t.Cl.abs() < tol && t.Cn.abs() < tol,
            "{name}: {t:?}"
        );
    }
}

/// The uav made asymmetric: horizontal tail on the right only, fin moved to y = 0.05 m.
fn asymmetric_uav() -> Geometry {
    let mut g = load("uav");
    g.surfaces[1].mirror_y = None;
    for s in &mut g.surfaces[2].sections {
        s.leading_edge[1] = 0.05;
    }
    g
}

#[test]
fn mirrored_geometry_gives_mirrored_results() {
    // dynstab's rules: exact to rounding.
    let mut g = asymmetric_uav();
    g.discretization = dynstab::geometry::Discretization::Dynstab;
    check_mirror(&g, 1e-9);
    // AVL's rules (the .avl default): AVL's spanwise law uses π = 3.1415926535 (SPACER), so a
    // cosine spacing and its reverse differ by ~1e-10 of the span; 1e-8 allows for that and is
    // still 10⁵ below any asymmetry the test is there to catch.
    check_mirror(&asymmetric_uav(), 1e-8);
}

fn check_mirror(g: &Geometry, rel: f64) {
    let m = g.mirrored();
    let a = run(g, 4.0, 3.0);
    let b = run(&m, 4.0, -3.0);
    let tol = rel * scale(&a);
    for (table_a, table_b) in [
        (&a.body_axes, &b.body_axes),
        (&a.stability_axes, &b.stability_axes),
    ] {
        for (n, va) in &table_map(table_a) {
            let (coef, var) = split(n);
            // A derivative changes sign when exactly one of coefficient and variable is
            // lateral (both flip under y → −y with dynstab's named-control signs).
            let flip = LATERAL_COEFS.contains(&coef) != is_lateral_var(var);
            let expect = if flip { -va } else { *va };
            let vb = table_b.get(n).unwrap();
            assert!((vb - expect).abs() < tol, "{n}: {va} vs mirrored {vb}");
        }
    }
    let (ta, tb) = (&a.totals, &b.totals);
    assert!((ta.CL - tb.CL).abs() < tol && (ta.Cm - tb.Cm).abs() < tol);
    assert!(
        (ta.CY + tb.CY).abs() < tol && (ta.Cl + tb.Cl).abs() < tol && (ta.Cn + tb.Cn).abs() < tol
    );
    assert!((ta.CDi - tb.CDi).abs() < tol);
}

#[test]
fn results_do_not_depend_on_the_unit_of_length() {
    let g = load("uav");
    let a = run(&g, 3.0, 2.0);
    for k in [0.0254, 1000.0] {
        let b = run(&g.scaled(k), 3.0, 2.0);
        // Nondimensional: equal to rounding (1e-9 relative).
        for (n, va) in &table_map(&a.body_axes) {
            let vb = b.body_axes.get(n).unwrap();
            assert!(
                (va - vb).abs() <= 1e-9 * va.abs().max(1e-3),
                "k = {k}, {n}: {va} vs {vb}"
            );
        }
        assert!((a.static_margin - b.static_margin).abs() < 1e-9);
        assert!((a.neutral_point_x * k - b.neutral_point_x).abs() < 1e-9 * k);
        assert!((a.totals.CDi - b.totals.CDi).abs() < 1e-12);
    }
}

#[test]
fn rate_derivatives_equal_finite_rotation_of_the_whole_aircraft() {
    // Rotating the lattice by ±ε about the reference point (Pose, nalgebra rotations) and
    // differencing positions gives the kinematic velocity field independently of the
    // cross-product formula; central difference error O(ε²) ≈ 1e-8 relative at ε = 1e-4.
    let g = load("uav-vtail47");
    let a = run(&g, 4.0, 2.0);
    let fd = Options {
        rates: RateModel::FiniteRotation { angle: 1e-4 },
        ..Options::default()
    };
    let b = run_with(&g, 4.0, 2.0, &fd);
    for table in ["body", "stability"] {
        let (ta, tb) = match table {
            "body" => (&a.body_axes, &b.body_axes),
            _ => (&a.stability_axes, &b.stability_axes),
        };
        for (n, va) in &table_map(ta) {
            let (_, var) = split(n);
            if matches!(var, "p" | "q" | "r") {
                let vb = tb.get(n).unwrap();
                assert!(
                    (va - vb).abs() < 1e-6 * va.abs().max(1e-2),
                    "{table} {n}: {va} vs {vb}"
                );
            }
        }
    }
}

/// Picks one total coefficient.
type Pick = fn(&dynstab::aero::vlm::Totals) -> f64;

#[test]
fn static_derivatives_equal_finite_differences_of_the_totals() {
    // The analytic derivatives (product rule through Γ and the induced velocities, axis
    // rotation of CL) against central differences of full nonlinear solutions. Step 0.01°:
    // truncation ~h² ≈ 3e-8 relative; tolerance 1e-5 of the derivative scale.
    let g = asymmetric_uav();
    let (al, be, h): (f64, f64, f64) = (4.0, 2.0, 0.01);
    let a = run(&g, al, be);
    let rad = h.to_radians();
    let pairs: [(&str, Pick); 6] = [
        ("CL", |t| t.CL),
        ("CD", |t| t.CDi),
        ("CY", |t| t.CY),
        ("Cl", |t| t.Cl),
        ("Cm", |t| t.Cm),
        ("Cn", |t| t.Cn),
    ];
    for (var, (da, db)) in [("alpha", (h, 0.0)), ("beta", (0.0, h))] {
        let p = run(&g, al + da, be + db).totals;
        let m = run(&g, al - da, be - db).totals;
        for (coef, f) in pairs {
            let fd = (f(&p) - f(&m)) / (2.0 * rad);
            let an = a.body_axes.get(&format!("{coef}_{var}")).unwrap();
            assert!(
                (fd - an).abs() < 1e-5 * an.abs().max(0.05),
                "{coef}_{var}: analytic {an}, finite difference {fd}"
            );
        }
    }
}

#[test]
fn all_moving_tail_control_equals_incidence_change() {
    // An elevator hinged at the leading edge turns the whole tail; its derivative must equal
    // the finite difference of the tail's incidence (same rotation, trailing edge down =
    // leading edge up about +y). Linearised control vs two full solutions: the control's
    // right-hand side uses the flow at the condition, so agreement to O(h).
    let mut g = load("uav");
    for s in &mut g.surfaces[1].sections {
        for c in &mut s.controls {
            c.x_hinge = 0.0;
        }
    }
    let a = run(&g, 2.0, 0.0);
    let h = 1e-4;
    let mut plus = g.clone();
    let mut minus = g.clone();
    for s in &mut plus.surfaces[1].sections {
        s.incidence += h;
    }
    for s in &mut minus.surfaces[1].sections {
        s.incidence -= h;
    }
    let p = run(&plus, 2.0, 0.0).totals;
    let m = run(&minus, 2.0, 0.0).totals;
    for (name, fd) in [
        ("CL_de", (p.CL - m.CL) / (2.0 * h)),
        ("Cm_de", (p.Cm - m.Cm) / (2.0 * h)),
    ] {
        let an = a.body_axes.get(name).unwrap();
        // Small-angle normal rotation vs exact rotation differ by O(α·h): 1e-3 relative.
        assert!((an - fd).abs() < 1e-3 * an.abs(), "{name}: {an} vs {fd}");
    }
    assert!(
        a.body_axes.get("Cm_de").unwrap() < 0.0,
        "trailing edge down must pitch nose down"
    );
}

#[test]
fn v_tail_dihedral_trends() {
    // Larger V-tail dihedral turns tail area from horizontal to vertical: more weathercock
    // stability (Cn_beta up) and more side force (CY_beta more negative); the tail's side force
    // acts above the CG, and its dihedral adds to the roll due to sideslip (Cl_beta more
    // negative); less horizontal projection means less pitch stiffness (Cm_alpha less negative).
    let v: Vec<Analysis> = [35, 47, 55]
        .iter()
        .map(|d| run(&load(&format!("uav-vtail{d}")), 2.0, 0.0))
        .collect();
    let get = |k: &str| -> Vec<f64> { v.iter().map(|a| a.body_axes.get(k).unwrap()).collect() };
    let (cnb, clb, cyb, cma) = (
        get("Cn_beta"),
        get("Cl_beta"),
        get("CY_beta"),
        get("Cm_alpha"),
    );
    eprintln!("Cn_beta {cnb:?}\nCl_beta {clb:?}\nCY_beta {cyb:?}\nCm_alpha {cma:?}");
    assert!(
        cnb[0] < cnb[1] && cnb[1] < cnb[2] && cnb[0] > 0.0,
        "Cn_beta {cnb:?}"
    );
    assert!(
        clb[0] > clb[1] && clb[1] > clb[2] && clb[2] < 0.0,
        "Cl_beta {clb:?}"
    );
    assert!(cyb[0] > cyb[1] && cyb[1] > cyb[2], "CY_beta {cyb:?}");
    assert!(
        cma[0] < cma[1] && cma[1] < cma[2] && cma[2] < 0.0,
        "Cm_alpha {cma:?}"
    );
    // Ruddervators mapped to dynstab's rudder sign: trailing edge left gives nose left.
    for a in &v {
        assert!(a.body_axes.get("Cn_dr").unwrap() < 0.0 && a.body_axes.get("Cm_de").unwrap() < 0.0);
    }
}

#[test]
fn conventional_aircraft_signs_follow_the_conventions() {
    // docs/conventions.md: stable aircraft Cm_alpha < 0, Cn_beta > 0, Cl_beta < 0; damping
    // Cl_p, Cm_q, Cn_r < 0; Cm_de < 0, Cl_da < 0, Cn_dr < 0.
    for name in ["uav", "transport"] {
        let a = run(&load(name), 2.0, 0.0);
        let t = &a.body_axes;
        for (k, negative) in [
            ("Cm_alpha", true),
            ("Cn_beta", false),
            ("Cl_beta", true),
            ("Cl_p", true),
            ("Cm_q", true),
            ("Cn_r", true),
            ("Cm_de", true),
            ("Cl_da", true),
            ("Cn_dr", true),
            ("CL_alpha", false),
            ("CY_dr", false),
        ] {
            let v = t.get(k).unwrap();
            assert!(
                if negative { v < 0.0 } else { v > 0.0 },
                "{name}: {k} = {v}"
            );
        }
        assert!(a.static_margin > 0.0);
    }
}

#[test]
fn symmetric_half_systems_equal_the_full_system() {
    // Splitting a mirror-symmetric lattice into symmetric and antisymmetric halves is exact:
    // both paths must agree to rounding at any condition (here with sideslip, so both halves
    // carry load), including the centre-line fin (self-image panels).
    for name in ["uav", "uav-vtail55", "transport"] {
        let g = load(name);
        let half = run(&g, 3.0, 4.0);
        let full = run_with(
            &g,
            3.0,
            4.0,
            &Options {
                no_symmetry: true,
                ..Options::default()
            },
        );
        let tol = 1e-9 * scale(&full);
        for (n, v) in &table_map(&full.body_axes) {
            assert!(
                (v - half.body_axes.get(n).unwrap()).abs() < tol,
                "{name} {n}: {v} vs {}",
                half.body_axes.get(n).unwrap()
            );
        }
        assert!((full.totals.CDi - half.totals.CDi).abs() < 1e-12);
    }
}
