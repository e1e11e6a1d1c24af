//! The sideslip-rate terms CY_betadot, Cl_betadot, Cn_betadot (per rad of β̇̂ = β̇b/2V, the
//! forced-oscillation method's lateral split, docs/uvlm.md) in the aircraft model: solved
//! exactly like the α̇ terms (implicit in the lateral equations).
//!
//! Three independent routes agree: the textbook lateral state matrix with the β̇ column folded in
//! by Sherman–Morrison (`linearize_at`), the numerical Jacobian of the nonlinear rigid-body
//! equations, whose implicit α̇/β̇ equation is solved per evaluation (`rigid_body`), and the
//! mass-matrix form E·A = A0 built here by hand from the dimensional β̇ derivatives.

use dynstab::aircraft::Aircraft;
use dynstab::linear::linearize::{linearize_at, linearize_numerical, relative_discrepancy};
use dynstab::linear::modes::eigen;
use dynstab::trim::{TrimTarget, trim};
use nalgebra::DMatrix;

/// Navion with a cross product of inertia, every β̇ term nonzero (magnitudes of a swept wing
/// with a fin: illustrative, chosen large enough to move the Dutch roll), in a 5° climb.
fn aircraft(betadot: bool) -> Aircraft {
    let mut ac = Aircraft::load_named_or_file("navion").unwrap();
    ac.mass.Ixz = 150.0;
    let d = ac.aero.linear_mut().unwrap();
    d.CL_alphadot = 1.7;
    if betadot {
        d.CY_betadot = -0.4;
        d.Cl_betadot = 0.05;
        d.Cn_betadot = -0.3;
    }
    ac
}

fn climb(ac: &Aircraft) -> TrimTarget {
    TrimTarget {
        flight_path_angle: 5f64.to_radians(),
        ..TrimTarget::level(ac)
    }
}

#[test]
fn betadot_terms_fold_into_the_lateral_state_matrix_three_ways() {
    let (plain, with) = (aircraft(false), aircraft(true));
    let t = trim(&with, &climb(&with)).unwrap();
    let t0 = trim(&plain, &climb(&plain)).unwrap();
    // The β̇ terms do not change a symmetric trim.
    assert!((t.alpha - t0.alpha).abs() < 1e-12 && (t.elevator - t0.elevator).abs() < 1e-12);
    let (base, txt, num) = (
        linearize_at(&plain, &t).unwrap(),
        linearize_at(&with, &t).unwrap(),
        linearize_numerical(&with, &t).unwrap(),
    );
    // 1. Textbook (Sherman–Morrison) vs the numerical Jacobian of the nonlinear equations:
    //    1e-6 per entry, as tests/linear_modes.rs for α̇.
    for (what, a, b) in [
        ("lat A", &num.lateral.a, &txt.lateral.a),
        ("lat B", &num.lateral.b, &txt.lateral.b),
    ] {
        let d = relative_discrepancy(a, b, 1e-6);
        eprintln!("{what}: numerical vs textbook {d:.2e}");
        assert!(d < 1e-6, "{what}: {d:e}");
    }
    // The longitudinal model is untouched by β̇.
    assert!(relative_discrepancy(&txt.longitudinal.a, &base.longitudinal.a, 1e-9) < 1e-12);

    // 2. By hand: E ẋ = A0 x with E = I − d sᵀ, s = (1/V0, 0, …) (β̇ = v̇/V0 at v = 0) and d
    //    the dimensional β̇ derivatives (Y per m/s², primed L', N' with Ixz), so E·A = A0.
    let (rho, v0) = (t.density, t.speed);
    let (s, b) = (with.reference.area, with.reference.span);
    let (m, ixx, izz, ixz) = (with.mass.mass, with.mass.Ixx, with.mass.Izz, with.mass.Ixz);
    let qs = 0.5 * rho * v0 * v0 * s;
    let kb = b / (2.0 * v0);
    let d = with.aero.linear().unwrap();
    let arm_b = with.cg_to_reference() / b;
    let (l, n) = (
        qs * b * kb * d.Cl_betadot,
        qs * b * kb * (d.Cn_betadot + arm_b * d.CY_betadot),
    );
    let gamma = ixx * izz - ixz * ixz;
    let dv = [
        qs * kb * d.CY_betadot / m,
        (izz * l + ixz * n) / gamma,
        (ixz * l + ixx * n) / gamma,
        0.0,
        0.0,
    ];
    let e = DMatrix::from_fn(5, 5, |i, j| {
        (if i == j { 1.0 } else { 0.0 }) - if j == 0 { dv[i] / v0 } else { 0.0 }
    });
    let back = &e * &txt.lateral.a;
    let gap = relative_discrepancy(&back, &base.lateral.a, 1e-9);
    eprintln!("E·A vs A0: {gap:.2e}");
    assert!(gap < 1e-10, "{gap:e}");

    // The terms matter (the test can fail): the Dutch roll moves.
    let ev = |a: &DMatrix<f64>| {
        let mut v: Vec<(f64, f64)> = eigen(a)
            .unwrap()
            .iter()
            .map(|p| (p.0.re, p.0.im))
            .filter(|z| z.1 > 1e-6)
            .collect();
        v.sort_by(|a, b| a.1.total_cmp(&b.1));
        v
    };
    let (dr0, dr1) = (ev(&base.lateral.a), ev(&txt.lateral.a));
    eprintln!("Dutch roll without β̇ {dr0:?}, with {dr1:?}");
    assert!(
        (dr0[0].0 - dr1[0].0).abs() > 1e-3 * dr0[0].1.abs(),
        "{dr0:?} {dr1:?}"
    );
}

#[test]
fn betadot_keys_round_trip_and_are_written_only_when_nonzero() {
    let with = aircraft(true);
    let text = with.to_toml_string().unwrap();
    for k in [
        "CY_betadot = -0.4",
        "Cl_betadot = 0.05",
        "Cn_betadot = -0.3",
    ] {
        assert!(text.contains(k), "{k} not in:\n{text}");
    }
    let back = Aircraft::from_toml_str(&text, "with.toml").unwrap();
    assert_eq!(back.aero.linear(), with.aero.linear());
    let plain = aircraft(false).to_toml_string().unwrap();
    assert!(!plain.contains("betadot"), "{plain}");
    // A non-finite value is refused with the key named.
    let bad = text.replace("Cn_betadot = -0.3", "Cn_betadot = nan");
    let err = Aircraft::from_toml_str(&bad, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("Cn_betadot"), "{err}");
}
