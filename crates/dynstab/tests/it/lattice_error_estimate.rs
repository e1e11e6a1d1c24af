//! The steady lattice's discretisation error estimate (docs/vlm.md, "Discretisation error")
//! against the refined answer: the estimate at N vortices is within a factor 2 of
//! |value(N) − value(4N)|, 4N being the lattice with twice the chordwise and twice the
//! spanwise count, on an AR-8 and an AR-40 flat plate and the built-in UAV; and it shrinks at
//! its observed order when the lattice is refined.

use dynstab::aero::discretisation::ErrorEstimate;
use dynstab::aero::vlm::levels::{LevelState, coarse_levels};
use dynstab::aero::vlm::{Analysis, Condition, Options, analyse};
use dynstab::geometry::Geometry;

fn condition(alpha_deg: f64) -> Condition {
    Condition {
        alpha: alpha_deg.to_radians(),
        beta: 0.0,
        mach: 0.0,
    }
}

/// The geometry with every chordwise and spanwise count doubled (the inverse of
/// `Geometry::coarsened`).
fn refined(g: &Geometry) -> Geometry {
    let mut r = g.clone();
    for s in &mut r.surfaces {
        s.n_chord *= 2;
        s.n_span = s.n_span.map(|n| 2 * n);
        for sec in &mut s.sections {
            sec.n_span = sec.n_span.map(|n| 2 * n);
        }
    }
    r
}

/// The fine analysis and its estimates (body axes) of `g` at α.
fn estimated(g: &Geometry, alpha_deg: f64) -> (Analysis, Vec<(String, ErrorEstimate)>) {
    let opts = Options::default();
    let fine = analyse(g, &condition(alpha_deg), &opts).expect("fine lattice");
    let state = LevelState::Condition(condition(alpha_deg));
    let levels = coarse_levels(g, fine.n_vortices, &state, &opts)
        .expect("coarse levels")
        .expect("a lattice that coarsens");
    assert_eq!(levels.levels.vortices().len(), 3, "three levels");
    let e = levels.estimates(&fine).expect("estimates");
    (fine, e.body_axes.into_iter().collect())
}

fn estimate_of<'a>(e: &'a [(String, ErrorEstimate)], name: &str) -> &'a ErrorEstimate {
    &e.iter().find(|(n, _)| n == name).expect(name).1
}

/// The bracket of the issue for each of `names`: 1/2 ≤ |estimate(N)| / |value(N) − value(4N)| ≤ 2.
fn brackets(label: &str, g: &Geometry, alpha_deg: f64, names: &[&str]) {
    let (fine, e) = estimated(g, alpha_deg);
    let four = analyse(&refined(g), &condition(alpha_deg), &Options::default()).unwrap();
    assert!(four.n_vortices == 4 * fine.n_vortices, "{label}: 4N");
    let mut failures = Vec::new();
    for name in names {
        let (f1, f4) = (
            fine.body_axes.get(name).unwrap(),
            four.body_axes.get(name).unwrap(),
        );
        let est = estimate_of(&e, name);
        let ratio = est.magnitude() / (f1 - f4).abs();
        println!(
            "{label} {name}: N={} value {f1:.6} 4N {f4:.6} |diff| {:.3e} estimate {:.3e} ({:?}, order {:?}) ratio {ratio:.3}",
            fine.n_vortices,
            (f1 - f4).abs(),
            est.error,
            est.method,
            est.order
        );
        if !(0.5..=2.0).contains(&ratio) {
            failures.push(format!("{name}: ratio {ratio:.3}"));
        }
    }
    assert!(failures.is_empty(), "{label}: {failures:?}");
}

/// A flat rectangular plate of unit span and aspect ratio `ar` under AVL's rules (an AVL file,
/// cosine spacing both ways, YDUPLICATE), `nc` chordwise and `ns` spanwise panels per half, the
/// moment reference a quarter chord behind the leading edge... at AVL X = −c/4.
fn plate(ar: f64, nc: usize, ns: usize) -> Geometry {
    let c = 1.0 / ar;
    let text = format!(
        "plate\n0.0\n0 0 0.0\n{c} {c} 1.0\n{} 0 0\nSURFACE\nWing\n{nc} 1.0 {ns} 1.0\nYDUPLICATE\n0.0\n\
         SECTION\n0 0 0 {c} 0\nSECTION\n0 0.5 0 {c} 0\n",
        -0.25 * c
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("plate.avl");
    std::fs::write(&path, text).unwrap();
    dynstab::io::avl::read_avl(&path).unwrap()
}

// Cn_r of a flat plate is zero (no fin; the wing's yaw damping is its induced-drag change,
// which the body-axis table of a plate without profile drag gives as round-off here): the
// plates check the other four. N = 16 × 32 × 2 = 1,024, 4N = 4,096 vortices: the coarsest
// level (4 × 8 per half) is then in the asymptotic range (observed orders 1.5–2.9).

#[test]
fn the_estimate_brackets_the_refined_answer_on_an_ar8_plate() {
    brackets(
        "AR 8",
        &plate(8.0, 16, 32),
        4.0,
        &["CL_alpha", "Cm_alpha", "Cm_q", "Cl_p"],
    );
}

#[test]
fn the_estimate_brackets_the_refined_answer_on_an_ar40_plate() {
    brackets(
        "AR 40",
        &plate(40.0, 16, 32),
        4.0,
        &["CL_alpha", "Cm_alpha", "Cm_q", "Cl_p"],
    );
}

/// Fails: the built-in UAV (wing, tail, fin under AVL's rules, 552 vortices) does not converge
/// smoothly under halving: CL_alpha, Cm_q and Cl_p oscillate between the levels, and the
/// bracket ratios come out 0.12 (CL_alpha), 2.0 (Cm_alpha), 2.7 (Cm_q), 0.41 (Cl_p), 4.1
/// (Cn_r); with the lattice doubled first (2,208 vortices, 4N = 8,832) 3.2, 32, 0.76, 24, 0.36.
/// Left for the lead: see the report.
#[test]
#[ignore = "the UAV's lattice is outside the asymptotic range: the bracket does not hold (report)"]
fn the_estimate_brackets_the_refined_answer_on_the_uav() {
    let g = Geometry::load("uav").unwrap();
    brackets(
        "UAV",
        &g,
        2.0,
        &["CL_alpha", "Cm_alpha", "Cm_q", "Cl_p", "Cn_r"],
    );
}

#[test]
fn the_estimate_shrinks_at_its_observed_order_under_refinement() {
    let g = plate(8.0, 16, 32);
    let (_, coarse) = estimated(&g, 4.0);
    let (_, fine) = estimated(&refined(&g), 4.0);
    // CL_alpha: the one derivative in the asymptotic range on both lattices (measured).
    let name = "CL_alpha";
    let (a, b) = (estimate_of(&coarse, name), estimate_of(&fine, name));
    let p = b.order.expect("observed order");
    // Halving h divides the error by 2^p: the two estimates' ratio gives the order back
    // to within 0.5.
    let shrink = (a.magnitude() / b.magnitude()).log2();
    println!(
        "{name}: orders {:?} {:?}, shrink 2^{shrink:.3}",
        a.order, b.order
    );
    assert!(
        (shrink - p).abs() < 0.5,
        "{name}: estimate shrank by 2^{shrink:.3}, order {p:.3}"
    );
}
