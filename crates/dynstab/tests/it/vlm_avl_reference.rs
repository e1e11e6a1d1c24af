//! AVL itself as the reference: a swept, tapered, cambered wing with dihedral and a flap whose
//! hinge line crosses a panel, at alpha = 4°, beta = 3°, against numbers computed by AVL 3.4x
//! (MDO Lab's OptVL 2.5.0, `pip install optvl`, the AVL Fortran solver as a Python extension)
//! on the same file and hence the same lattice (uniform spacing, constant incidence), with AVL's
//! vortex core switched off (VRCOREC = VRCOREW = 0) since dynstab uses the singular kernel.
//! tools/crosscheck/check_avl_parity.py repeats the comparison on every built-in example.
//!
//! Regression for two differences found that way (both in `geometry::lattice`):
//! - panel normals: dynstab rotated the unswept strip normal by incidence + camber slope, which
//!   is not perpendicular to a swept bound leg; AVL (and the geometry) take the normal as the
//!   camber-line direction × the bound leg. Before the fix CY_beta, Cl_beta, Cn_beta here were
//!   off by 18 %, 11 %, 91 %;
//! - the panel the hinge crosses: dynstab deflected it fully when its control point lay behind
//!   the hinge; AVL weights it by the chord fraction behind the hinge (CL_dflap was 13 % high).

use dynstab::aero::vlm::{Condition, Options, analyse};
use dynstab::geometry::Lattice;
use dynstab::io::avl::parse_avl;

const WING: &str = "AVL reference wing: swept, tapered, cambered, dihedral, hinge inside a panel
0.0
0 0 0
3.0 0.75 4.0
0.3 0 0
0.0
SURFACE
Wing
4 0.0 6 0.0
YDUPLICATE
0.0
SECTION
0.0 0.0 0.0 1.0 2.0
NACA
2412
CONTROL
flap 1.0 0.6 0 0 0 1
SECTION
1.0 2.0 0.2 0.5 2.0
NACA
2412
CONTROL
flap 1.0 0.6 0 0 0 1
";

/// AVL's values (OptVL `get_total_forces`, `get_stab_derivs`, `get_control_stab_derivs`; the
/// control derivatives converted from per degree to per radian). Sign mapping to dynstab: none
/// for these (OptVL's totals Cl, Cn are standard body axes; its stability-axis derivatives use
/// NASA stability axes like dynstab's); see the parity script for the full mapping.
const AVL: [(&str, f64); 9] = [
    ("CL", 0.5981684617945238),
    ("Cl", -0.007587801627545257),
    ("Cn", -0.0003888995315112307),
    ("CY_beta", -0.03654131640152258),
    ("Cl_beta", -0.14455071891059795),
    ("Cn_beta", 0.0026896364899418367),
    ("CL_dflap", 2.7715358892433306),
    ("Cm_dflap", -1.8140227948171692),
    ("Cl_dflap", -0.02166738573805067),
];

#[test]
fn matches_avl_on_the_same_lattice() {
    let g = parse_avl(WING, "reference.avl", None).unwrap();
    let c = Condition {
        alpha: 4f64.to_radians(),
        beta: 3f64.to_radians(),
        mach: 0.0,
    };
    let a = analyse(&g, &c, &Options::default()).unwrap();
    for (name, avl) in AVL {
        let ours = match name {
            "CL" => a.totals.CL,
            "Cl" => a.totals.Cl,
            "Cn" => a.totals.Cn,
            _ => a.stability_axes.get(name).unwrap(),
        };
        // Same discrete problem: the observed difference is 5.7e-9 relative for every quantity
        // (a common factor, AVL's arithmetic); 1e-7 leaves margin yet is 10⁴× below the errors
        // the two fixed differences produced (>= 4e-4 on CL, >= 7 % on the rest).
        let rel = (ours - avl).abs() / avl.abs();
        assert!(
            rel < 1e-7,
            "{name}: dynstab {ours} vs AVL {avl} (rel {rel:.2e})"
        );
    }
}

#[test]
fn panel_normals_are_perpendicular_to_their_bound_legs() {
    // The thin surface contains its bound legs, so its normal is perpendicular to them
    // whatever the sweep, taper, incidence or camber (rounding: 1e-14).
    let g = parse_avl(WING, "reference.avl", None).unwrap();
    let lattice = Lattice::build(&g).unwrap();
    for (i, p) in lattice.panels.iter().enumerate() {
        let leg = (p.b - p.a).normalize();
        assert!(
            p.normal.dot(&leg).abs() < 1e-14 && (p.normal.norm() - 1.0).abs() < 1e-14,
            "panel {i}: n·l = {}",
            p.normal.dot(&leg)
        );
    }
}

#[test]
fn control_derivative_is_linear_in_the_hinge_position_within_a_panel() {
    // With the crossed panel weighted by the chord fraction behind the hinge, a hinge moved
    // across one panel (4 uniform panels: edges at 0.5 and 0.75) interpolates linearly between
    // the two edge positions (the system is linear in the normal changes; rounding 1e-12).
    // Before the fix it jumped where the hinge passed the control point (at 0.6875).
    let cl_de = |xh: f64| {
        // A fixed hinge vector: the default hinge line's direction would change with xh.
        let text = WING.replace("flap 1.0 0.6 0 0 0", &format!("flap 1.0 {xh} 0 1 0"));
        let g = parse_avl(&text, "reference.avl", None).unwrap();
        let c = Condition {
            alpha: 4f64.to_radians(),
            beta: 0.0,
            mach: 0.0,
        };
        analyse(&g, &c, &Options::default())
            .unwrap()
            .stability_axes
            .get("CL_dflap")
            .unwrap()
    };
    let (e0, e1) = (cl_de(0.5), cl_de(0.75));
    for t in [0.2, 0.6] {
        let mid = cl_de(0.5 + 0.25 * t);
        let lin = (1.0 - t) * e0 + t * e1;
        assert!(
            (mid - lin).abs() < 1e-12 * e0.abs(),
            "t = {t}: {mid} vs {lin}"
        );
    }
    // And it does change across the panel (the test can fail): e0 > e1 by a whole panel.
    assert!(e0 - e1 > 0.1 * e0);
}
