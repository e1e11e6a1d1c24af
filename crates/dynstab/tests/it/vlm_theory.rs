//! Vortex lattice against classical theory: elliptic wing (lifting line), rectangular wings
//! (Helmbold), roll damping, Prandtl–Glauert.

use dynstab::aero::vlm::{Analysis, Condition, Options, analyse};
use dynstab::geometry::Geometry;
use dynstab::geometry::examples::{elliptic_wing, rectangular_wing};
use std::f64::consts::PI;

fn run(g: &Geometry, alpha_deg: f64, mach: f64) -> Analysis {
    let c = Condition {
        alpha: alpha_deg.to_radians(),
        beta: 0.0,
        mach,
    };
    analyse(g, &c, &Options::default()).expect("analysis")
}

/// Elliptic lifting line (Prandtl): a = 2π/(1 + 2/AR), CDi = CL²/(πAR).
fn lifting_line_slope(ar: f64) -> f64 {
    2.0 * PI / (1.0 + 2.0 / ar)
}

/// Helmbold's low-aspect-ratio lift slope, with the Prandtl–Glauert factor β:
/// a = 2πA / (2 + √(A²β² + 4)).
fn helmbold(ar: f64, beta: f64) -> f64 {
    2.0 * PI * ar / (2.0 + (ar * ar * beta * beta + 4.0).sqrt())
}

#[test]
fn elliptic_wing_converges_with_refinement() {
    // AR 12, refined spanwise: the lift slope converges (successive changes shrink) and the
    // Trefftz-plane induced drag tends to the elliptic value CDi = CL²/(πAR), i.e. e → 1.
    let ar = 12.0;
    let mut slopes = Vec::new();
    let mut e_errors = Vec::new();
    for n in [8, 16, 32, 64] {
        let a = run(&elliptic_wing(ar, n, 2), 4.0, 0.0);
        slopes.push(
            run(&elliptic_wing(ar, n, 2), 0.0, 0.0)
                .body_axes
                .get("CL_alpha")
                .unwrap(),
        );
        // CDi/(CL²/πAR) at α = 4°: 1 for elliptic loading.
        let ratio = a.totals.CDi / (a.totals.CL * a.totals.CL / (PI * ar));
        e_errors.push((ratio - 1.0).abs());
    }
    let d: Vec<f64> = slopes.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    assert!(
        d.windows(2).all(|w| w[1] < w[0]),
        "lift slope not converging: {slopes:?}"
    );
    assert!(
        e_errors.windows(2).all(|w| w[1] < w[0]),
        "CDi not converging: {e_errors:?}"
    );
    // 64 strips per half: induced drag within 1 % of CL²/(πAR).
    assert!(
        *e_errors.last().unwrap() < 0.01,
        "CDi ratio errors {e_errors:?}"
    );
}

#[test]
fn elliptic_wing_tends_to_lifting_line_as_aspect_ratio_grows() {
    // Lifting-line theory is the large-AR limit of lifting-surface theory (which the lattice
    // converges to): the lift-slope deficit a_VLM/a_LL − 1 must shrink monotonically with AR
    // (it is −6.6 % at AR 6, a genuine lifting-surface effect) and vanish at large AR.
    let mut errs = Vec::new();
    for ar in [6.0, 12.0, 50.0, 200.0] {
        let a = run(&elliptic_wing(ar, 100, 2), 0.0, 0.0);
        let err = a.body_axes.get("CL_alpha").unwrap() / lifting_line_slope(ar) - 1.0;
        // Span efficiency of the α-loading: 1 for the elliptic planform, within the 100-strip
        // discretisation error (≲ 1 %).
        assert!(
            (a.span_efficiency - 1.0).abs() < 0.01,
            "AR {ar}: e = {}",
            a.span_efficiency
        );
        errs.push(err.abs());
    }
    assert!(errs.windows(2).all(|w| w[1] < w[0]), "{errs:?}");
    // AR 50: within 0.5 %; AR 200: within 0.05 %.
    assert!(errs[2] < 5e-3 && errs[3] < 5e-4, "{errs:?}");
}

#[test]
fn rectangular_wings_match_helmbold() {
    // Helmbold's formula is quoted accurate to a few per cent for aspect ratios up to ~4
    // (e.g. Anderson, Fundamentals of Aerodynamics §5.3.4 / Kuethe & Chow); for rectangular
    // planforms its elliptic-loading assumption overestimates slightly more as AR grows.
    for (ar, tol) in [(1.0, 0.03), (2.0, 0.04), (4.0, 0.06)] {
        let a = run(&rectangular_wing(ar, 16, 8), 0.0, 0.0);
        let cla = a.body_axes.get("CL_alpha").unwrap();
        let h = helmbold(ar, 1.0);
        eprintln!("AR {ar}: CL_alpha = {cla:.4}, Helmbold {h:.4}");
        assert!(((cla - h) / h).abs() < tol, "AR {ar}: {cla} vs {h}");
        // Lifting surface: the lattice lies below Helmbold for rectangular wings, never above
        // the 2-D value 2π.
        assert!(cla < 2.0 * PI);
    }
}

#[test]
fn elliptic_roll_damping_tends_to_lifting_line() {
    // Lifting line, elliptic wing, a0 = 2π: Cl_p = −πAR/(4(AR + 4)) (antisymmetric n = 2 mode
    // answering Δα = p̂·2y/b). As for the lift slope, the lattice (a lifting surface) lies below
    // in magnitude and approaches it as AR grows. The sign checks the roll convention:
    // right wing down (p > 0) raises its angle of attack, so the moment opposes the roll.
    let mut errs = Vec::new();
    for ar in [12.0, 50.0, 200.0] {
        let a = run(&elliptic_wing(ar, 100, 2), 0.0, 0.0);
        let clp = a.body_axes.get("Cl_p").unwrap();
        let ll = -PI * ar / (4.0 * (ar + 4.0));
        assert!(clp < 0.0);
        errs.push((clp / ll - 1.0).abs());
    }
    assert!(errs.windows(2).all(|w| w[1] < w[0]), "{errs:?}");
    assert!(errs[0] < 0.07 && errs[2] < 2e-3, "{errs:?}");
}

#[test]
fn prandtl_glauert_follows_gothert() {
    // Göthert's rule (exact for the linearised equations, and for this planar lattice at α = 0):
    // CL_alpha(M) = CL_alpha,incompressible(wing stretched by 1/β in x) / β.
    let ar = 6.0;
    let m: f64 = 0.7;
    let beta = (1.0 - m * m).sqrt();
    let g = rectangular_wing(ar, 12, 6);
    let comp = run(&g, 0.0, m).body_axes.get("CL_alpha").unwrap();
    let mut stretched = g.clone();
    for s in &mut stretched.surfaces {
        for sec in &mut s.sections {
            sec.leading_edge[0] /= beta;
            sec.chord /= beta;
        }
    }
    stretched.reference.area /= beta;
    stretched.reference.chord /= beta;
    let inc = run(&stretched, 0.0, 0.0).body_axes.get("CL_alpha").unwrap();
    // Same discrete system in both: agreement to rounding.
    assert!(
        ((comp - inc / beta) / comp).abs() < 1e-9,
        "{comp} vs {}",
        inc / beta
    );
    // And the compressibility gain is the one Helmbold–Prandtl–Glauert predicts within 2 %.
    let inc0 = run(&g, 0.0, 0.0).body_axes.get("CL_alpha").unwrap();
    let gain = comp / inc0;
    let h = helmbold(ar, beta) / helmbold(ar, 1.0);
    assert!(((gain - h) / h).abs() < 0.02, "gain {gain} vs {h}");
}

#[test]
fn swept_wing_matches_the_classic_horseshoe_example() {
    // Bertin & Smith, Aerodynamics for Engineers (VLM chapter, worked example): untapered wing,
    // AR 5, 45° sweep, one chordwise and four spanwise horseshoes per semispan, trailing legs
    // parallel to the x axis: CL_alpha = 3.443 per radian (their hand calculation, rounded to
    // four figures: tolerance 0.1 %).
    let mut g = rectangular_wing(5.0, 4, 1);
    g.surfaces[0].sections[1].leading_edge[0] = -0.5; // tip moved aft by (b/2)·tan 45°
    for s in &mut g.surfaces[0].sections {
        s.span_spacing = dynstab::geometry::Spacing::UNIFORM;
    }
    g.surfaces[0].chord_spacing = dynstab::geometry::Spacing::UNIFORM;
    let a = run(&g, 0.0, 0.0);
    assert_eq!(a.n_vortices, 8);
    let cla = a.body_axes.get("CL_alpha").unwrap();
    assert!((cla / 3.443 - 1.0).abs() < 1e-3, "{cla}");
}
