//! AVL's own distribution examples (AVL 3.32 `runs/`, unchanged: tests/data/avl/ORIGIN.md)
//! against AVL itself (OptVL 2.5.0, vortex core off, CDp = 0), numbers recorded by
//! `tools/crosscheck/check_avl_distribution.py --record` into tests/data/avl/optvl_reference.json
//! already mapped onto dynstab's names and sign conventions.
//!
//! - Lattice identity: dynstab builds the .avl file with AVL's rules by default; every vortex's
//!   bound-leg ends, force point, control point and normal equal AVL's (RV1/RV2, RV, RC, ENC).
//! - Results: totals (CL, CY, Cl, Cm, Cn, and the Trefftz-plane CDi = AVL's CDff),
//!   stability- and body-axis derivatives, control derivatives and the neutral point at
//!   (α, β) = (2°, 0°) and (5°, 4°), each to 1e-5 relative.
//! - Span loading: every strip's near-field loads (AVL's strip forces, `SFFORC`: cl, cd, cn and
//!   c·cn/c_ref, with the strip's y, z, chord and area) at both conditions, to 1e-5 of the
//!   case's largest |c·cn/c_ref| (loads) or |cl| (cl, cd, cn).
//! - The distribution files using keywords dynstab does not support fail with an error naming
//!   the file, line and keyword.

use crate::avl_support;

use avl_support::{Comparison, analysis_value, check_strips, data};
use dynstab::aero::vlm::{Condition, Options, analyse};
use dynstab::geometry::Lattice;
use dynstab::io::avl::read_avl;
use serde_json::Value;

fn reference() -> Value {
    avl_support::reference("avl/optvl_reference.json")
}

/// Worst coordinate difference of dynstab's lattice of `name` from AVL's, relative to the
/// reference span (positions) or absolute (unit normals).
fn lattice_difference(name: &str, lat: &Value) -> (f64, f64) {
    let g = read_avl(&data().join(format!("{name}.avl"))).unwrap();
    let l = Lattice::build(&g).unwrap();
    avl_support::lattice_difference(&l, lat, g.reference.span)
}

#[test]
fn lattice_is_avls_on_every_distribution_example() {
    let r = reference();
    let mut report = Vec::new();
    let mut bad = Vec::new();
    for (name, f) in r["files"].as_object().unwrap() {
        let (dp, dn) = lattice_difference(name, &f["lattice"]);
        report.push(format!("{name}: positions {dp:.1e} b, normals {dn:.1e}"));
        // Same formulas evaluated in the same order: the differences are rounding (AVL's
        // arithmetic, values stored to 12 decimals); 1e-9 is 10⁴ below the smallest layout
        // difference (a spacing law or interpolation rule changes positions by ≥ 1e-4 b).
        if !(dp < 1e-9 && dn < 1e-9) {
            bad.push(name.clone());
        }
    }
    eprintln!("{}", report.join("\n"));
    assert!(bad.is_empty(), "lattice differs from AVL's on {bad:?}");
}

#[test]
fn results_equal_avls_on_every_distribution_example() {
    let r = reference();
    let conditions = r["conditions_deg"].as_array().unwrap();
    let mut comparison = Comparison::new(1e-5);
    let (mut strip_failures, mut strip_worst) = (Vec::new(), 0.0f64);
    for (name, f) in r["files"].as_object().unwrap() {
        let g = read_avl(&data().join(format!("{name}.avl"))).unwrap();
        let strips = f["strips"].as_array().expect("strips recorded");
        for ((case, cond), avl_strips) in f["cases"]
            .as_array()
            .unwrap()
            .iter()
            .zip(conditions)
            .zip(strips)
        {
            let c = cond.as_array().unwrap();
            let condition = Condition {
                alpha: c[0].as_f64().unwrap().to_radians(),
                beta: c[1].as_f64().unwrap().to_radians(),
                mach: g.mach,
            };
            let a = analyse(&g, &condition, &Options::default())
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            let case = case.as_object().unwrap();
            let label = format!("{name} {c:?}");
            comparison.case(&label, case, |k| analysis_value(&a, k));
            let worst = check_strips(&label, &a, avl_strips, 1e-5, &mut strip_failures);
            strip_worst = strip_worst.max(worst);
        }
    }
    eprintln!("span loading: worst {strip_worst:.2e}");
    assert!(strip_failures.is_empty(), "{}", strip_failures.join("\n"));
    comparison.finish();
}
