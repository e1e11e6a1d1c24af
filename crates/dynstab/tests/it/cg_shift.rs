//! CG position as a parameter: moment transfer from the aero reference point to the CG.
//!
//! With the CG moved aft by Δx (fraction Δ = Δx/c of the chord), the arm from the CG forward to
//! the reference point is d = Δx and the rigid body adds ΔCm = −(d/c)·CZ, ΔCn = (d/b)·CY
//! (moment of the aero force at the reference point about the CG: (d, 0, 0) × F). Hence
//!   ΔCm_α = −(Δx/c)·∂CZ/∂α = (Δx/c)·(CL_α cosα − CL sinα + CD_α sinα + CD cosα),
//! which is CL_α·Δx/c when drag is zero and α = 0, and
//!   ΔCn_β = +CY_β·Δx/b   (Δx positive aft; CY_β < 0, so moving the CG aft reduces Cn_β).
//! The neutral point x_np = x_cg − Cm_α/CN_α (fractions of c, CN = −CZ) does not move.

use dynstab::aero::{AeroInput, Controls};
use dynstab::aircraft::Aircraft;
use dynstab::dynamics::RigidBody;
use dynstab::linear::linearize::relative_discrepancy;
use dynstab::linear::{jacobian_6dof, linearize, linearize_at, linearize_numerical};
use dynstab::trim::{TrimTarget, trim};

fn navion() -> Aircraft {
    Aircraft::load_named_or_file("navion").unwrap()
}

/// (Cm, CZ, CY, Cn) about the CG at α, β.
fn coefficients(ac: &Aircraft, alpha: f64, beta: f64) -> (f64, f64, f64, f64) {
    let body = RigidBody::new(ac, ac.aero.clone(), 0.0);
    let c = body
        .coefficients_about_cg(&AeroInput {
            alpha,
            beta,
            controls: Controls::default(),
            ..AeroInput::default()
        })
        .base;
    let cz = -c.lift * alpha.cos() - c.drag * alpha.sin();
    (c.pitch, cz, c.side, c.yaw)
}

/// ∂/∂α of (Cm, CZ) and ∂/∂β of (CY, Cn) at α = β = 0, central differences (exact to
/// round-off: the model is linear in α and β apart from the cos/sin of the axis transfer).
fn slopes(ac: &Aircraft, alpha: f64) -> (f64, f64, f64, f64) {
    let h = 1e-5;
    let (mp, zp, _, _) = coefficients(ac, alpha + h, 0.0);
    let (mm, zm, _, _) = coefficients(ac, alpha - h, 0.0);
    let (_, _, yp, np) = coefficients(ac, alpha, h);
    let (_, _, ym, nm) = coefficients(ac, alpha, -h);
    (
        (mp - mm) / (2.0 * h),
        (zp - zm) / (2.0 * h),
        (yp - ym) / (2.0 * h),
        (np - nm) / (2.0 * h),
    )
}

#[test]
fn moving_the_cg_aft_changes_cm_alpha_and_cn_beta_as_the_lever_arm_says() {
    let base = navion();
    let d = base.aero.linear().unwrap();
    let (c, b) = (base.reference.chord, base.reference.span);
    let delta = 0.08; // fraction of c aft
    let dx = delta * c;
    let moved = base.with_xcg(base.xcg() + delta).unwrap();
    assert!((moved.cg_to_reference() - dx).abs() < 1e-12);
    for alpha in [0.0, 0.1] {
        let (cm0, cz0, cy0, cn0) = slopes(&base, alpha);
        let (cm1, cz1, cy1, cn1) = slopes(&moved, alpha);
        // Forces do not depend on the CG.
        assert!((cz1 - cz0).abs() < 1e-9 && (cy1 - cy0).abs() < 1e-9);
        // ΔCm_α = −(Δx/c)·∂CZ/∂α exactly.
        assert!(
            ((cm1 - cm0) - (-(dx / c) * cz0)).abs() < 1e-8,
            "α = {alpha}"
        );
        // ΔCn_β = +CY_β·Δx/b.
        assert!(((cn1 - cn0) - d.CY_beta * dx / b).abs() < 1e-9);
    }
    // With no drag, at α = 0: ΔCm_α = CL_α·Δx/c exactly.
    let mut clean = base.clone();
    let l = clean.aero.linear_mut().unwrap();
    l.CD0 = 0.0;
    l.CD_alpha = 0.0;
    let clean_moved = clean.with_xcg(clean.xcg() + delta).unwrap();
    let dcm = slopes(&clean_moved, 0.0).0 - slopes(&clean, 0.0).0;
    assert!((dcm - d.CL_alpha * dx / c).abs() < 1e-8, "{dcm}");
}

#[test]
fn the_neutral_point_does_not_move() {
    let base = navion();
    let np = |ac: &Aircraft| {
        let (cm_a, cz_a, _, _) = slopes(ac, 0.05);
        ac.xcg() - cm_a / (-cz_a)
    };
    let reference = np(&base);
    // Navion: x_np − x_cg = −Cm_α/CN_α ≈ 0.683/4.49 ≈ 0.15 of the chord.
    assert!((reference - 0.25 - 0.152).abs() < 0.01, "{reference}");
    for xcg in [0.05, 0.15, 0.35, 0.45] {
        let ac = base.with_xcg(xcg).unwrap();
        assert!((np(&ac) - reference).abs() < 1e-8, "xcg {xcg}: {}", np(&ac));
    }
}

#[test]
fn textbook_and_numerical_linearizations_agree_with_a_shifted_cg() {
    for (name, shift) in [("navion", 0.07), ("navion", -0.05), ("seed2-fighter", 0.04)] {
        let base = Aircraft::load_named_or_file(name).unwrap();
        let ac = base.with_xcg(base.xcg() + shift).unwrap();
        let t = trim(&ac, &TrimTarget::level(&ac)).unwrap();
        assert!(t.max_residual() < 1e-8);
        let text = linearize_at(&ac, &t).unwrap();
        let num = linearize_numerical(&ac, &t).unwrap();
        for (what, x, y) in [
            ("long A", &num.longitudinal.a, &text.longitudinal.a),
            ("long B", &num.longitudinal.b, &text.longitudinal.b),
            ("lat A", &num.lateral.a, &text.lateral.a),
            ("lat B", &num.lateral.b, &text.lateral.b),
        ] {
            let d = relative_discrepancy(x, y, 1e-6);
            assert!(d < 1e-6, "{name} {shift}: {what} differs by {d:e}");
        }
        // The cross-check path used by `modes` agrees as well.
        let j = jacobian_6dof(&ac, ac.aero.clone(), &t).unwrap();
        assert!(
            relative_discrepancy(&j.longitudinal().unwrap().a, &text.longitudinal.a, 1e-6) < 1e-6
        );
    }
}

#[test]
fn trim_and_modes_run_with_a_shifted_cg_and_aft_cg_softens_the_short_period() {
    let base = navion();
    let short_period_frequency = |ac: &Aircraft| {
        let l = linearize(ac, &TrimTarget::level(ac)).unwrap();
        let eig = l.longitudinal.a.complex_eigenvalues();
        eig.iter().map(|z| z.norm()).fold(0.0f64, f64::max)
    };
    let forward = base.with_xcg(0.15).unwrap();
    let aft = base.with_xcg(0.35).unwrap();
    let t_fwd = trim(&forward, &TrimTarget::level(&forward)).unwrap();
    let t_aft = trim(&aft, &TrimTarget::level(&aft)).unwrap();
    // Aft CG: the lift's nose-up moment about the CG grows, so trim needs more trailing-edge-down
    // elevator (Cm_de < 0).
    assert!(
        t_aft.elevator > t_fwd.elevator,
        "{} {}",
        t_aft.elevator,
        t_fwd.elevator
    );
    assert!(short_period_frequency(&aft) < short_period_frequency(&forward));
    // Invalid CG values are refused.
    assert!(base.with_xcg(f64::NAN).is_err());
}
