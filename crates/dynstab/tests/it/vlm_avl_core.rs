//! AVL's default finite vortex core (`VortexCore::AVL_DEFAULT`, the CLI's `--vortex-core avl`)
//! against AVL itself (OptVL 2.5.0 with its defaults VRCOREC = 0, VRCOREW = 2, CDp = 0) on AVL's
//! distribution examples, numbers recorded by `tools/crosscheck/check_avl_core.py --record`
//! into tests/data/avl/optvl_core_reference.json, mapped onto dynstab's names and signs:
//! totals (CL, CY, Cl, Cm, Cn, CDi = AVL's CDff), stability- and body-axis derivatives,
//! control derivatives, the neutral point and the span loading at (α, β) = (2°, 0°) and
//! (5°, 4°), each to 1e-5 relative (as `vlm_avl_distribution.rs` with the core off).

use crate::avl_support;

use avl_support::{Comparison, analysis_value, check_strips, data};
use dynstab::aero::vlm::{Condition, Options, VortexCore, analyse};
use dynstab::io::avl::read_avl;
use serde_json::Value;

fn reference() -> Value {
    let text = std::fs::read_to_string(data().join("optvl_core_reference.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn condition(c: &Value, mach: f64) -> Condition {
    let c = c.as_array().unwrap();
    Condition {
        alpha: c[0].as_f64().unwrap().to_radians(),
        beta: c[1].as_f64().unwrap().to_radians(),
        mach,
    }
}

#[test]
fn avl_core_results_equal_avls_on_every_distribution_example() {
    let r = reference();
    let conditions = r["conditions_deg"].as_array().unwrap();
    let options = Options {
        vortex_core: VortexCore::AVL_DEFAULT,
        ..Options::default()
    };
    let mut comparison = Comparison::new(1e-5);
    let (mut strip_failures, mut strip_worst) = (Vec::new(), 0.0f64);
    for (name, f) in r["files"].as_object().unwrap() {
        let g = read_avl(&data().join(format!("{name}.avl"))).unwrap();
        let cases = f["cases"].as_array().unwrap();
        let strips = f["strips"].as_array().unwrap();
        for ((case, cond), avl_strips) in cases.iter().zip(conditions).zip(strips) {
            let a = analyse(&g, &condition(cond, g.mach), &options)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(a.n_vortices as u64, f["nvor"].as_u64().unwrap(), "{name}");
            let label = format!("{name} {cond}");
            comparison.case(&label, case.as_object().unwrap(), |k| analysis_value(&a, k));
            let worst = check_strips(&label, &a, avl_strips, 1e-5, &mut strip_failures);
            strip_worst = strip_worst.max(worst);
        }
    }
    eprintln!("span loading: worst {strip_worst:.2e}");
    assert!(strip_failures.is_empty(), "{}", strip_failures.join("\n"));
    comparison.finish();
}

/// AVL's "core off" (VRCOREC = VRCOREW = 0) still cores a component's own vortices with
/// r_c = 10⁻⁴ of the strip width (`VVOR`); dynstab's `Off` is the singular kernel. Measured on
/// every distribution example at both conditions against AVL's core-off numbers
/// (optvl_reference.json): the singular kernel is within 2.6e-6 relative (d81), AVL's 10⁻⁴ core
/// (`VortexCore::Avl` with both fractions 0, the CLI's `--vortex-core avl-off`) within 1.2e-8:
/// all of the singular kernel's residual difference from AVL is that tiny core, which only
/// matters where a control point lies within ~10⁻² strip widths of its own component's vortex
/// (d81). `Off` stays the singular kernel (exact Biot–Savart, node-shared evaluation).
#[test]
fn avl_core_off_equals_the_singular_kernel() {
    let text = std::fs::read_to_string(data().join("optvl_reference.json")).unwrap();
    let r: Value = serde_json::from_str(&text).unwrap();
    let tiny = Options {
        vortex_core: VortexCore::Avl {
            chord_fraction: 0.0,
            width_fraction: 0.0,
        },
        ..Options::default()
    };
    let (mut between, mut off_avl, mut tiny_avl) = (0.0f64, 0.0f64, 0.0f64);
    let mut at = String::new();
    let conditions = r["conditions_deg"].as_array().unwrap();
    for ((name, f), ci) in r["files"]
        .as_object()
        .unwrap()
        .iter()
        .flat_map(|nf| [(nf, 0), (nf, 1)])
    {
        let g = read_avl(&data().join(format!("{name}.avl"))).unwrap();
        let c = condition(&conditions[ci], g.mach);
        let off = analyse(&g, &c, &Options::default()).unwrap();
        let on = analyse(&g, &c, &tiny).unwrap();
        let case = f["cases"][ci].as_object().unwrap();
        // The distribution test's rule: relative, floored at 1e-3 of the family's scale.
        let family = |k: &str| k.split(' ').next().unwrap().to_string();
        let scale = |fam: &str| {
            case.iter()
                .filter(|(k, _)| family(k) == fam)
                .fold(1e-2f64, |m, (_, v)| m.max(v.as_f64().unwrap().abs()))
        };
        for (k, v) in case {
            let avl = v.as_f64().unwrap();
            let (a, b) = (
                analysis_value(&off, k).unwrap(),
                analysis_value(&on, k).unwrap(),
            );
            let floor = avl.abs().max(1e-3 * scale(&family(k)));
            off_avl = off_avl.max((a - avl).abs() / floor);
            tiny_avl = tiny_avl.max((b - avl).abs() / floor);
            if (a - b).abs() / floor > between {
                between = (a - b).abs() / floor;
                at = format!("{name} {k}: {a} vs {b}");
            }
        }
    }
    eprintln!(
        "vs AVL core off: singular {off_avl:.2e}, AVL's 1e-4 core {tiny_avl:.2e}; between them {between:.2e} ({at})"
    );
    assert!(off_avl < 1e-5 && tiny_avl < 1e-7, "{at}");
}

/// With the core the lattice is still mirror-symmetric (an image has its surface's component,
/// width and chord), so the symmetric/antisymmetric halves give the full system's results: to
/// 1e-9 relative on every body-axis derivative and every strip load at (5°, 4°).
#[test]
fn avl_core_halves_equal_the_full_system() {
    for name in ["plane", "vanilla", "supra0"] {
        let g = read_avl(&data().join(format!("{name}.avl"))).unwrap();
        let c = Condition {
            alpha: 5f64.to_radians(),
            beta: 4f64.to_radians(),
            mach: g.mach,
        };
        let halves = Options {
            vortex_core: VortexCore::AVL_DEFAULT,
            ..Options::default()
        };
        let full = Options {
            no_symmetry: true,
            ..halves
        };
        let (h, f) = (
            analyse(&g, &c, &halves).unwrap(),
            analyse(&g, &c, &full).unwrap(),
        );
        assert_eq!(h.system_sizes.len(), 2, "{name}: solved as halves");
        let scale = f
            .body_axes
            .entries()
            .iter()
            .fold(1e-2f64, |m, (_, v)| m.max(v.abs()));
        for (k, v) in f.body_axes.entries() {
            let w = h.body_axes.get(&k.to_string()).unwrap();
            assert!((v - w).abs() <= 1e-9 * scale, "{name} {k}: {v} vs {w}");
        }
        let big = f
            .span_loading
            .iter()
            .fold(1e-12f64, |m, s| m.max(s.c_cl_over_cref.abs()));
        for (a, b) in f.span_loading.iter().zip(&h.span_loading) {
            assert!(
                (a.c_cl_over_cref - b.c_cl_over_cref).abs() <= 1e-9 * big,
                "{name}"
            );
            assert!((a.cl - b.cl).abs() <= 1e-9 * big.max(1.0), "{name}");
        }
    }
}

/// AVL's larger core acts only between components: b737.avl puts every surface in COMPONENT 1,
/// so AVL's default core (VRCOREW = 2) gives exactly AVL's core-off kernel (VRCOREW = 0: the
/// 10⁻⁴ core within the component); vanilla.avl (no COMPONENT: wing, tail and fin are surfaces
/// 1, 3, 5) does not.
#[test]
fn the_larger_core_acts_only_between_components() {
    let off = Options {
        vortex_core: VortexCore::Avl {
            chord_fraction: 0.0,
            width_fraction: 0.0,
        },
        ..Options::default()
    };
    let on = Options {
        vortex_core: VortexCore::AVL_DEFAULT,
        ..Options::default()
    };
    for (name, same) in [("b737", true), ("vanilla", false)] {
        let g = read_avl(&data().join(format!("{name}.avl"))).unwrap();
        let c = Condition {
            alpha: 2f64.to_radians(),
            beta: 0.0,
            mach: g.mach,
        };
        let (a, b) = (
            analyse(&g, &c, &off).unwrap(),
            analyse(&g, &c, &on).unwrap(),
        );
        let (x, y) = (a.totals.Cm, b.totals.Cm);
        if same {
            assert_eq!(a.totals, b.totals, "{name}");
            assert_eq!(a.body_axes, b.body_axes, "{name}");
        } else {
            assert!((x - y).abs() > 1e-3 * x.abs(), "{name}: Cm {x} vs {y}");
        }
    }
}
