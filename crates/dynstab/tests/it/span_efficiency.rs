//! Span efficiency e of single wings: against AVL (OptVL 2.5.0, vortex core off) on the same
//! lattice, and against the converged lifting-surface value under spanwise refinement.
//!
//! Why single wings showed e ≥ 1 (issue 10): (1) e mixed the near-field lift slope with the
//! Trefftz-plane drag (+0.2 % on the AR-8 rectangle); it now takes both from the Trefftz plane,
//! AVL's definition; (2) with strips of equal width the tip loading is under-resolved and the
//! discrete Trefftz drag is too low: e converges from *above*, to first order in the strip
//! width. AVL shows the same on the same lattice (1.021 with 10 uniform strips per side); its
//! tip-clustered cosine law is converged at 10 strips (0.97219). So e > 1 on a planar wing is a
//! discretisation error, now reported in the notes.

use dynstab::aero::vlm::{Analysis, Condition, Options, analyse};
use dynstab::geometry::examples::elliptic_wing;
use dynstab::io::avl::parse_avl;

/// Flat rectangular wing, span 1, chord 1/8 (AR 8), `n` uniform strips per side, 4 or 8 chordwise.
fn rect8(n_chord: usize, n_span: usize) -> Analysis {
    let text = format!(
        "rectangular AR 8\n0.0\n0 0 0\n0.125 0.125 1.0\n0 0 0\n0.0\nSURFACE\nWing\n{n_chord} 0.0 {n_span} 0.0\n\
         YDUPLICATE\n0.0\nSECTION\n0.0 0.0 0.0 0.125 0.0\nSECTION\n0.0 0.5 0.0 0.125 0.0\n"
    );
    let g = parse_avl(&text, "rect8.avl", None).unwrap();
    let c = Condition {
        alpha: 4f64.to_radians(),
        beta: 0.0,
        mach: 0.0,
    };
    analyse(&g, &c, &Options::default()).unwrap()
}

#[test]
fn rectangular_wing_matches_avl_on_the_same_lattice() {
    // OptVL 2.5.0 on the same file (8 chordwise, 20 uniform strips per side), alpha = 4°,
    // VRCOREC = VRCOREW = 0: e = SPANEF, CDi = CDff (tools/crosscheck/avl_modes_reference.py's
    // import of OptVL; numbers from `get_total_forces()["e"]`, `["CDff"]`).
    let a = rect8(8, 20);
    let avl_e = 0.9960169206018714;
    let avl_cdff = 0.004213230817178493;
    assert!(
        ((a.span_efficiency - avl_e) / avl_e).abs() < 1e-6,
        "e = {} vs AVL {avl_e}",
        a.span_efficiency
    );
    assert!(
        ((a.totals.CDi - avl_cdff) / avl_cdff).abs() < 1e-6,
        "{}",
        a.totals.CDi
    );
}

#[test]
fn uniform_strips_converge_from_above_to_the_lifting_surface_value() {
    // AVL's own discretisation-converged value for this wing (cosine spanwise law, 10 → 80
    // strips per side: 0.97228, 0.97221, 0.97219, 0.97219): the lifting-surface e.
    let converged = 0.97219;
    let e: Vec<f64> = [10, 20, 40, 80]
        .iter()
        .map(|&n| rect8(4, n).span_efficiency)
        .collect();
    // AVL, same lattices: 1.02066, 0.99613, 0.98409, 0.97812.
    let avl = [1.02066, 0.99613, 0.98409, 0.97812];
    for (ours, theirs) in e.iter().zip(avl) {
        assert!((ours - theirs).abs() < 2e-5, "{e:?} vs AVL {avl:?}");
    }
    assert!(e.windows(2).all(|w| w[1] < w[0]), "{e:?}");
    assert!(e.iter().all(|&v| v > converged), "{e:?}");
    // First order: the error halves with the strip width, and the Richardson extrapolation
    // 2 e(80) − e(40) lands on the converged value.
    let err: Vec<f64> = e.iter().map(|v| v - converged).collect();
    for w in err.windows(2) {
        let ratio = w[0] / w[1];
        assert!((1.8..2.3).contains(&ratio), "error ratios {err:?}");
    }
    let richardson = 2.0 * e[3] - e[2];
    assert!((richardson - converged).abs() < 1e-3, "{richardson}");
    // The 10-strip lattice is the one that shows e > 1: it says so.
    let coarse = rect8(4, 10);
    assert!(
        coarse
            .notes
            .iter()
            .any(|n| n.contains("span efficiency e = 1.02")),
        "{:?}",
        coarse.notes
    );
    assert!(
        !rect8(4, 80)
            .notes
            .iter()
            .any(|n| n.contains("span efficiency"))
    );
}

#[test]
fn elliptic_wing_tends_to_one_with_refinement() {
    // Elliptic planform, AR 12 (Prandtl: e = 1 in the limit), built from one strip per section
    // with elliptic chords at the strip edges: like the rectangle, the discrete e converges
    // from above and to first order (measured 1.0805, 1.0395, 1.0192, 1.0091 for 8…64 strips
    // per side; the error halves with the strip width), and the Richardson extrapolation
    // 2 e(64) − e(32) is 1 to 1e-3.
    let e: Vec<f64> = [8, 16, 32, 64]
        .iter()
        .map(|&n| {
            analyse(
                &elliptic_wing(12.0, n, 2),
                &Condition {
                    alpha: 4f64.to_radians(),
                    beta: 0.0,
                    mach: 0.0,
                },
                &Options::default(),
            )
            .unwrap()
            .span_efficiency
        })
        .collect();
    assert!(e.iter().all(|&v| v > 1.0), "{e:?}");
    let err: Vec<f64> = e.iter().map(|v| v - 1.0).collect();
    for w in err.windows(2) {
        let ratio = w[0] / w[1];
        assert!((1.8..2.3).contains(&ratio), "{e:?}");
    }
    let richardson = 2.0 * e[3] - e[2];
    assert!((richardson - 1.0).abs() < 1e-3, "{richardson}");
}
