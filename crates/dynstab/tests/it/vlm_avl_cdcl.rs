//! Profile-drag polars (AVL's CDCL) and NOALBE surfaces against AVL itself (OptVL 2.5.0,
//! vortex core off, CDp = 0), numbers recorded by `tools/crosscheck/check_avl_cdcl.py --record`
//! into tests/data/avl/optvl_cdcl_reference.json already mapped onto dynstab's names and signs:
//!
//! - AVL's own testcd.avl (iYsym = 1, section polars), d81t.avl and ttest.avl (NOALBE / CDCL
//!   surfaces), unchanged; testcd_ydup.avl (runs/testcd.avl with its symmetry plane written as
//!   YDUPLICATE),
//!   cdcl_wing.avl (surface- and section-level polars, a section without one, three controls),
//!   noalbe.avl (a NOALBE surface with a polar and a control below a wing);
//! - totals (CL, CY, Cl, Cm, Cn, CDi and the profile drag CDv), stability- and body-axis
//!   derivatives, control derivatives, neutral point and the profile drag's share of every CD
//!   derivative, and the span loading (strip cl and cd with the profile force, AVL's rule), at
//!   (α, β) = (2°, 0°) and (5°, 4°), each to 1e-5 relative.
//!
//! Independent of AVL: a polar of constant CD gives CDv = CD·(strip area)/S_ref at any α, β,
//! its drag along the free stream (CY = −CDv sin β), and the roll damping of a drag acting at
//! each strip's quarter chord, Cl_p = −(2/b)·CD Σ A_s (y_s² + z_s²)/(S b); a NOALBE surface alone
//! carries no circulation at all; malformed CDCL lines are errors naming file, line and field.

use crate::avl_support;

use avl_support::{Comparison, analysis_value, at, check_recorded_runs, check_strips, data};
use dynstab::aero::vlm::{Analysis, Options};
use dynstab::geometry::{Geometry, Lattice};
use dynstab::io::avl::{parse_avl, read_avl};
use serde_json::Value;

fn reference() -> Value {
    avl_support::reference("avl/optvl_cdcl_reference.json")
}

fn without_polars(g: &Geometry) -> Geometry {
    let mut g = g.clone();
    for s in &mut g.surfaces {
        for sec in &mut s.sections {
            sec.profile_polar = None;
        }
    }
    g
}

#[test]
fn polars_and_noalbe_give_avls_numbers() {
    let r = reference();
    let conditions = r["conditions_deg"].as_array().unwrap();
    let mut comparison = Comparison::new(1e-5);
    let mut strip_failures = Vec::new();
    for (name, f) in r["files"].as_object().unwrap() {
        let g = read_avl(&data().join(format!("{name}.avl"))).unwrap();
        let g0 = without_polars(&g);
        let n = Lattice::build(&g).unwrap().len();
        assert_eq!(
            n as u64,
            f["nvor"].as_u64().unwrap(),
            "{name}: vortex count"
        );
        let cases = f["cases"].as_array().unwrap().iter();
        for ((case, strips), cond) in cases.zip(f["strips"].as_array().unwrap()).zip(conditions) {
            let c = cond.as_array().unwrap();
            let (alpha, beta) = (c[0].as_f64().unwrap(), c[1].as_f64().unwrap());
            let a = at(&g, alpha, beta);
            let a0 = at(&g0, alpha, beta);
            assert!(a0.totals.CDv.is_none(), "{name}: no polar, no CDv");
            let label = format!("{name} {c:?}");
            // Span loading: the strip cl and cd carry the profile force, cn does not (AVL).
            check_strips(&label, &a, strips, 1e-5, &mut strip_failures);
            // CDv is reported exactly when a polar exists (d81t and ttest have NOALBE surfaces
            // and no polar: AVL's CDvis is 0 there).
            let polars = g
                .surfaces
                .iter()
                .any(|s| s.sections.iter().any(|sec| sec.profile_polar.is_some()));
            assert_eq!(a.totals.CDv.is_some(), polars, "{label}");
            comparison.case(&label, case.as_object().unwrap(), |k| {
                if k == "total CDv" {
                    return Some(a.totals.CDv.unwrap_or(0.0));
                }
                if let Some(d) = k.strip_prefix("profile stab ") {
                    return Some(a.stability_axes.get(d)? - a0.stability_axes.get(d)?);
                }
                analysis_value(&a, k)
            });
        }
    }
    assert!(strip_failures.is_empty(), "{}", strip_failures.join("\n"));
    comparison.finish();
}

#[test]
fn a_trimmed_rolling_run_case_with_polars_is_avls() {
    // cdcl_wing.run: alpha -> CL = 0.5, beta 2 deg, pb/2V = 0.01, aileron / elevator / rudder
    // trimming Cl, Cm, Cn about the case's CG; testcd_trim.run, d81t_trim.run, ttest_trim.run:
    // one trimmed case for each of AVL's own CDCL / NOALBE files; AVL's solutions as
    // check_avl_cdcl.py records them.
    let r = reference();
    let mut comparison = Comparison::new(1e-5);
    let mut strip_failures = Vec::new();
    check_recorded_runs(
        r["runs"].as_array().unwrap(),
        &Options::default(),
        &mut comparison,
        &mut strip_failures,
        |label, solved| {
            let polars = solved
                .geometry
                .surfaces
                .iter()
                .any(|s| s.sections.iter().any(|sec| sec.profile_polar.is_some()));
            assert_eq!(solved.analysis.totals.CDv.is_some(), polars, "{label}");
        },
    );
    assert!(strip_failures.is_empty(), "{}", strip_failures.join("\n"));
    comparison.finish();
}

#[test]
fn export_keeps_every_polar_and_noalbe() {
    for name in ["cdcl_wing", "noalbe"] {
        let g = read_avl(&data().join(format!("{name}.avl"))).unwrap();
        let text = dynstab::io::avl::write::avl_text(&g).unwrap();
        let back = parse_avl(&text, "exported.avl", None).unwrap();
        for (s, t) in g.surfaces.iter().zip(&back.surfaces) {
            assert_eq!(s.no_albe, t.no_albe, "{name} {}", s.name);
            for (a, b) in s.sections.iter().zip(&t.sections) {
                assert_eq!(a.profile_polar, b.profile_polar, "{name} {}", s.name);
            }
        }
    }
}

/// A wing with dihedral whose sections carry `polar` (a surface-level CDCL), 12 strips a side.
fn wing(polar: &str) -> Geometry {
    let text = format!(
        "polar wing\n0.0\n0 0 0.0\n4.0 0.5 8.0\n0.0 0.0 0.0\n0.0\nSURFACE\nWing\n4 1.0 12 1.0\nYDUPLICATE\n0.0\nCDCL\n{polar}\nSECTION\n0.0 0.0 0.0 0.5 0.0\nSECTION\n0.1 4.0 0.3 0.5 0.0\n"
    );
    parse_avl(&text, "polar-wing.avl", None).unwrap()
}

#[test]
fn a_constant_polar_is_a_drag_along_the_free_stream_at_the_quarter_chords() {
    let cd = 0.0125;
    let g = wing(&format!("-1.0 {cd}  0.0 {cd}  1.0 {cd}"));
    let lattice = Lattice::build(&g).unwrap();
    let s_ref = g.reference.area;
    let b = g.reference.span;
    let area: f64 = lattice.strips.iter().map(|s| s.area).sum();
    let roll: f64 = lattice
        .strips
        .iter()
        .map(|s| s.area * (s.quarter_chord.y.powi(2) + s.quarter_chord.z.powi(2)))
        .sum();
    let g0 = without_polars(&g);
    for (alpha, beta) in [(0.0, 0.0), (4.0, 0.0), (3.0, 5.0)] {
        let a = at(&g, alpha, beta);
        let a0 = at(&g0, alpha, beta);
        let cdv = a.totals.CDv.unwrap();
        assert!(
            (cdv - cd * area / s_ref).abs() < 1e-14,
            "CDv {cdv} at {alpha}, {beta}"
        );
        // Along the free stream: no lift, a side force −CDv sin β (wind from the right pushes
        // the aircraft left), and no change of CD with α in stability axes.
        let sb = beta.to_radians().sin();
        assert!((a.totals.CL - a0.totals.CL).abs() < 1e-13);
        assert!((a.totals.CY - a0.totals.CY + cdv * sb).abs() < 1e-13);
        let d = |t: &Analysis, k: &str| t.stability_axes.get(k).unwrap();
        assert!((d(&a, "CD_alpha") - d(&a0, "CD_alpha")).abs() < 1e-12);
        if alpha == 0.0 && beta == 0.0 {
            // Rolling at p̂ = pb/2V moves the air past each quarter-chord point (y, z) at
            // p (0, z, −y) (reference point at the origin): the drag turns with it, a rolling
            // moment −p q A CD (y² + z²) per strip that resists the roll.
            let clp = -(2.0 / b) * cd * roll / (s_ref * b);
            let dclp = a.body_axes.get("Cl_p").unwrap() - a0.body_axes.get("Cl_p").unwrap();
            assert!((dclp - clp).abs() < 1e-12 * clp.abs(), "{dclp} vs {clp}");
        }
    }
}

#[test]
fn a_noalbe_surface_alone_carries_nothing_and_a_bad_polar_is_refused() {
    let text = "image only\n0.0\n0 0 0.0\n3.0 0.5 6.0\n0.0 0.0 0.0\nSURFACE\nImage\n4 1.0 6 1.0\nYDUPLICATE\n0.0\nNOALBE\nSECTION\n0.0 0.0 0.0 0.5 3.0\nNACA\n4412\nSECTION\n0.0 3.0 0.0 0.5 3.0\n";
    let g = parse_avl(text, "image.avl", None).unwrap();
    assert!(g.surfaces[0].no_albe);
    let a = at(&g, 5.0, 3.0);
    let t = &a.totals;
    for v in [t.CL, t.CY, t.Cl, t.Cm, t.Cn, t.CDi] {
        assert_eq!(v, 0.0);
    }
    for (name, v) in a.body_axes.entries() {
        assert_eq!(v, 0.0, "{name}");
    }
    let bad = text.replace("NOALBE\n", "CDCL\n0.2 0.01 0.2 0.02 0.8 0.03\n");
    let e = parse_avl(&bad, "bad.avl", None).unwrap_err().to_string();
    assert!(
        e.contains("bad.avl") && e.contains("line 12") && e.contains("CDCL"),
        "{e}"
    );
    let short = text.replace("NOALBE\n", "CDCL\n0.2 0.01 0.5\n");
    let e = parse_avl(&short, "short.avl", None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 12") && e.contains("CD2"), "{e}");
}

/// Independent of AVL: the Trefftz-plane drag is a quadratic form of the whole wake, so with two
/// wings in each other's wash the drag charged to each (the other NOLOAD: its wake still
/// induces, its load does not count, AVL's TPFORC rule) adds up to the drag of both loaded,
/// mutual interference included. (Leaving a NOLOAD wake out of the wash, as dynstab did before,
/// charges each wing its isolated drag: the sum then misses the interference.)
#[test]
fn noload_wakes_still_induce_and_the_drag_shares_add_up() {
    let wing = |name: &str, z: f64, noload: bool| {
        format!(
            "SURFACE\n{name}\n4 1.0 8 1.0\nYDUPLICATE\n0.0\n{}ANGLE\n3.0\nSECTION\n0.0 0.0 {z} 1.0 0.0\nSECTION\n0.2 4.0 {z} 0.6 0.0\n",
            if noload { "NOLOAD\n" } else { "" }
        )
    };
    let file = |a: bool, b: bool| {
        let head = "biplane\n0.0\n0 0 0.0\n6.4 0.8 8.0\n0.25 0.0 0.0\n";
        parse_avl(
            &format!("{head}{}{}", wing("Lower", 0.0, a), wing("Upper", -1.0, b)),
            "biplane.avl",
            None,
        )
        .unwrap()
    };
    let both = at(&file(false, false), 4.0, 0.0).totals;
    let lower = at(&file(false, true), 4.0, 0.0).totals;
    let upper = at(&file(true, false), 4.0, 0.0).totals;
    let sum = lower.CDi + upper.CDi;
    assert!(
        (sum - both.CDi).abs() < 1e-12 * both.CDi,
        "{sum} vs {}",
        both.CDi
    );
    assert!((lower.CL + upper.CL - both.CL).abs() < 1e-12 * both.CL);
    // The interference is not small here: each wing alone (the other removed) has a drag that
    // differs from its share.
    let alone = at(
        &parse_avl(
            &format!(
                "biplane\n0.0\n0 0 0.0\n6.4 0.8 8.0\n0.25 0.0 0.0\n{}",
                wing("Lower", 0.0, false)
            ),
            "lower.avl",
            None,
        )
        .unwrap(),
        4.0,
        0.0,
    )
    .totals;
    assert!(
        (alone.CDi - lower.CDi).abs() > 0.05 * lower.CDi,
        "{} vs {}",
        alone.CDi,
        lower.CDi
    );
}
