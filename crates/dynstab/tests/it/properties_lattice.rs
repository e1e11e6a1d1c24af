//! Property tests of the vortex lattice on random small wings (proptest; few cases so CI stays
//! fast): mirror symmetry and unit invariance, exact properties of the discretised problem.

use dynstab::aero::vlm::{Analysis, Condition, Options, analyse};
use dynstab::io::avl::parse_avl;
use proptest::prelude::*;

/// A one-sided (not YDUPLICATEd) cambered, swept, dihedralled, twisted panel from `y0` to
/// `y0 + span`, in AVL text; `side` = ±1 puts it right or left of the plane of symmetry, `scale`
/// multiplies every length (geometry and references).
#[allow(clippy::too_many_arguments)]
fn wing(
    y0: f64,
    span: f64,
    sweep: f64,
    dihedral: f64,
    twist: f64,
    taper: f64,
    side: f64,
    scale: f64,
) -> String {
    let (c0, c1) = (0.3 * scale, 0.3 * taper * scale);
    let (x1, y1, z1) = (
        sweep * span * scale,
        side * (y0 + span) * scale,
        dihedral * span * scale,
    );
    // Sections in increasing y (AVL's order), so the mirrored wing lists its tip first.
    let root = format!(
        "SECTION\n0.0 {} 0.0 {c0} 2.0\nNACA\n2412\n",
        side * y0 * scale
    );
    let tip = format!("SECTION\n{x1} {y1} {z1} {c1} {}\nNACA\n2412\n", 2.0 + twist);
    let sections = if side > 0.0 { root + &tip } else { tip + &root };
    format!(
        "random wing\n0.0\n0 0 0.0\n{sref} {cref} {bref}\n{xref} 0.0 0.0\n0.0\n\
         SURFACE\nPanel\n4 1.0 6 1.0\n{sections}",
        sref = 0.5 * scale * scale,
        cref = 0.3 * scale,
        bref = 2.0 * scale,
        xref = 0.1 * scale,
    )
}

fn run(text: &str, alpha_deg: f64, beta_deg: f64) -> Analysis {
    let g = parse_avl(text, "random.avl", None).unwrap();
    let c = Condition {
        alpha: alpha_deg.to_radians(),
        beta: beta_deg.to_radians(),
        mach: 0.0,
    };
    analyse(&g, &c, &Options::default()).unwrap()
}

fn close(a: f64, b: f64, what: &str) {
    // Same equations solved for a mirrored (or rescaled) right-hand side: agreement to
    // round-off of the dense LU on a few dozen unknowns.
    let tol = 1e-9 * (1.0 + a.abs().max(b.abs()));
    assert!((a - b).abs() <= tol, "{what}: {a} vs {b}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    /// Reflecting the geometry in y = 0 and the sideslip with it: longitudinal coefficients
    /// unchanged, lateral ones (CY, Cl, Cn) change sign.
    #[test]
    fn mirrored_geometry_gives_mirrored_lateral_coefficients(
        y0 in 0.05f64..0.5, span in 0.4f64..1.5, sweep in -0.3f64..0.6, dihedral in -0.2f64..0.3,
        twist in -3.0f64..3.0, taper in 0.4f64..1.0, alpha in -4.0f64..8.0, beta in -6.0f64..6.0,
    ) {
        let right = run(&wing(y0, span, sweep, dihedral, twist, taper, 1.0, 1.0), alpha, beta).totals;
        let left = run(&wing(y0, span, sweep, dihedral, twist, taper, -1.0, 1.0), alpha, -beta).totals;
        close(right.CL, left.CL, "CL");
        close(right.CDi, left.CDi, "CDi");
        close(right.Cm, left.Cm, "Cm");
        close(right.CY, -left.CY, "CY");
        close(right.Cl, -left.Cl, "Cl");
        close(right.Cn, -left.Cn, "Cn");
    }

    /// The same wing in other length units (every length and the references scaled by k, as a
    /// file in inches instead of metres would be): the same nondimensional coefficients.
    #[test]
    fn the_same_wing_in_other_length_units_gives_the_same_coefficients(
        k in 0.01f64..100.0, span in 0.4f64..1.5, sweep in -0.3f64..0.6,
        alpha in -4.0f64..8.0, beta in -6.0f64..6.0,
    ) {
        let a = run(&wing(0.1, span, sweep, 0.1, 1.0, 0.7, 1.0, 1.0), alpha, beta).totals;
        let b = run(&wing(0.1, span, sweep, 0.1, 1.0, 0.7, 1.0, k), alpha, beta).totals;
        close(a.CL, b.CL, "CL");
        close(a.CDi, b.CDi, "CDi");
        close(a.Cm, b.Cm, "Cm");
        close(a.CY, b.CY, "CY");
        close(a.Cl, b.Cl, "Cl");
        close(a.Cn, b.Cn, "Cn");
    }
}
