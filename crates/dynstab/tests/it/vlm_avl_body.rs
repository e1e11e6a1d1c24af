//! Slender bodies (AVL's BODY) against AVL itself: AVL's distribution files with a BODY
//! (bd, bd2, sub, supra; unchanged), body_alone.avl (bd.avl's fuselage pod beside a far,
//! unloaded surface) and body_wall.avl, body_free.avl (the pod and a wing beside image planes:
//! wall + ground, free surface), the last three written for the check, recorded by `tools/crosscheck/check_avl_body.py
//! --record` into tests/data/avl/optvl_body_reference.json (OptVL 2.5.0 made to apply the bodies'
//! velocity at the bound vortices as AVL 3.32 does, vortex core off, CD0 = 0, SRCORE = 1; the
//! script's docstring says how and why), already mapped onto dynstab's names and signs.
//!
//! Compared: every body node and radius (1e-10 of the body's length), the vortex count, and at
//! (α, β) = (2°, 0°) and (5°, 4°) the totals including CDi, every stability- and body-axis
//! derivative, the control derivatives, the neutral point and the span loading, each to 1e-5
//! relative; and the run cases bd.run, bd2.run, supra.run case 1 (AVL's own, trimmed in lift,
//! roll, pitch and yaw) and sub_trim.run (written for the check) solved as AVL's OPER solves
//! them.

use crate::avl_support;

use avl_support::{Comparison, analysis_value, check_recorded_runs, check_strips, data};
use dynstab::aero::vlm::{Condition, Options, analyse};
use dynstab::geometry::Body;
use dynstab::io::avl::{parse_avl, read_avl};
use serde_json::Value;

fn reference() -> Value {
    let text = std::fs::read_to_string(data().join("optvl_body_reference.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn one_thread() -> Options {
    Options {
        threads: 1,
        ..Default::default()
    }
}

#[test]
fn body_nodes_and_radii_are_avls() {
    let r = reference();
    let files = r["files"].as_object().unwrap();
    assert!(files.len() >= 5);
    for (name, f) in files {
        let g = read_avl(&data().join(format!("{name}.avl"))).unwrap();
        let bodies = f["bodies"].as_array().unwrap();
        assert_eq!(g.bodies.len(), bodies.len(), "{name}");
        for (b, avl) in g.bodies.iter().zip(bodies) {
            let nodes = avl["nodes"].as_array().unwrap();
            let radii = avl["radii"].as_array().unwrap();
            assert_eq!(b.nodes.len(), nodes.len(), "{name}");
            let tol = 1e-10 * b.length();
            for (i, (p, q)) in b.nodes.iter().zip(nodes).enumerate() {
                for c in 0..3 {
                    let a = q[c].as_f64().unwrap();
                    assert!(
                        (p[c] - a).abs() <= tol,
                        "{name} node {i}[{c}]: {} vs AVL {a}",
                        p[c]
                    );
                }
                let ra = radii[i].as_f64().unwrap();
                assert!(
                    (b.radii[i] - ra).abs() <= tol,
                    "{name} radius {i}: {} vs AVL {ra}",
                    b.radii[i]
                );
            }
        }
        let lattice = dynstab::geometry::Lattice::build(&g).unwrap();
        assert_eq!(lattice.len() as u64, f["nvor"].as_u64().unwrap(), "{name}");
    }
}

#[test]
fn body_files_give_avls_totals_and_derivatives() {
    let r = reference();
    let conditions = r["conditions_deg"].as_array().unwrap();
    let mut comparison = Comparison::new(1e-5);
    let mut strip_failures = Vec::new();
    for (name, f) in r["files"].as_object().unwrap() {
        let g = read_avl(&data().join(format!("{name}.avl"))).unwrap();
        let strips = f["strips"].as_array().unwrap();
        for ((cond, case), avl_strips) in conditions
            .iter()
            .zip(f["cases"].as_array().unwrap())
            .zip(strips)
        {
            let (alpha, beta) = (cond[0].as_f64().unwrap(), cond[1].as_f64().unwrap());
            let condition = Condition {
                alpha: alpha.to_radians(),
                beta: beta.to_radians(),
                mach: g.mach,
            };
            let a = analyse(&g, &condition, &one_thread()).unwrap();
            let label = format!("{name} a={alpha} b={beta}");
            comparison.case(&label, case.as_object().unwrap(), |k| analysis_value(&a, k));
            // Span loading: the strips' forces include the bodies' velocity (AVL 3.32).
            check_strips(&label, &a, avl_strips, 1e-5, &mut strip_failures);
        }
    }
    assert!(strip_failures.is_empty(), "{}", strip_failures.join("\n"));
    comparison.finish();
}

#[test]
fn the_trimmed_body_run_cases_are_avls() {
    let r = reference();
    let mut comparison = Comparison::new(1e-5);
    let mut strip_failures = Vec::new();
    check_recorded_runs(
        r["runs"].as_array().unwrap(),
        &one_thread(),
        &mut comparison,
        &mut strip_failures,
        |_, _| {},
    );
    assert!(strip_failures.is_empty(), "{}", strip_failures.join("\n"));
    comparison.finish();
}

/// Independent of AVL: a body alone in uniform flow (the slender-body source model). A body
/// closed at both ends carries no net source, so its force vanishes, and its pitching moment
/// is Munk's, M = ρV² · Vol · sin α cos α (nose up, destabilising) with Vol the volume of the
/// source line's trapezoidal sections Σ π r̄²Δx — exact for the discrete model, by summation by
/// parts. At β instead of α the same body yaws nose away from the wind by the same amount
/// (axisymmetric body: mirror of the α case). Checked to 1e-9 of the moment.
#[test]
fn a_closed_body_alone_has_no_force_and_munks_moment() {
    // An ellipsoid of length 10 and radius 1 (nodes on cosine spacing, radius exactly 0 at
    // both ends) beside a far, unloaded NOALBE surface (the lattice needs a vortex).
    let text = "Closed body\n0.0\n0 0 0.0\n20.0 2.0 10.0\n0.0 0.0 0.0\n\
                SURFACE\nDummy\n1 0.0 1 0.0\nNOALBE\nNOLOAD\n\
                SECTION\n0.0 900.0 0.0 1.0 0.0\nSECTION\n0.0 901.0 0.0 1.0 0.0\n";
    let mut g = parse_avl(text, "closed.avl", None).unwrap();
    let n = 24;
    let xs: Vec<f64> = (0..n)
        .map(|i| 5.0 * (std::f64::consts::PI * i as f64 / (n - 1) as f64).cos())
        .collect();
    g.bodies.push(Body {
        name: "ellipsoid".into(),
        nodes: xs.iter().map(|&x| [x, 0.0, 0.0]).collect(),
        radii: xs
            .iter()
            .map(|&x| (1.0 - (x / 5.0).powi(2)).max(0.0).sqrt())
            .collect(),
    });
    g.bodies[0].radii[0] = 0.0;
    g.bodies[0].radii[n - 1] = 0.0;
    let body = &g.bodies[0];
    let trapezoid: f64 = body
        .nodes
        .windows(2)
        .zip(body.radii.windows(2))
        .map(|(p, r)| {
            std::f64::consts::PI * 0.5 * (r[0] * r[0] + r[1] * r[1]) * (p[1][0] - p[0][0]).abs()
        })
        .sum();
    // An ellipsoid of semi-axes 5, 1, 1: 4π·5/3; the trapezoidal line volume is close.
    assert!((trapezoid / (4.0 * std::f64::consts::PI * 5.0 / 3.0) - 1.0).abs() < 0.02);
    let (s, c) = (20.0, 2.0);
    for deg in [3.0f64, 8.0] {
        let al = deg.to_radians();
        let a = analyse(
            &g,
            &Condition {
                alpha: al,
                beta: 0.0,
                mach: 0.0,
            },
            &one_thread(),
        )
        .unwrap();
        // ρ = V = 1: coefficients over ½ S (and c).
        let munk = trapezoid * al.sin() * al.cos() / (0.5 * s * c);
        let tol = 1e-9 * munk;
        assert!(a.totals.CL.abs() < tol, "CL {}", a.totals.CL);
        assert!(a.totals.CY.abs() < tol, "CY {}", a.totals.CY);
        assert!(
            (a.totals.Cm - munk).abs() < tol,
            "Cm {} vs Munk {munk}",
            a.totals.Cm
        );
        let b = analyse(
            &g,
            &Condition {
                alpha: 0.0,
                beta: al,
                mach: 0.0,
            },
            &one_thread(),
        )
        .unwrap();
        // Wind from the right (β > 0): Munk's moment turns the nose to the left, Cn < 0, by
        // the same moment over b instead of c.
        let munk_yaw = -trapezoid * al.sin() * al.cos() / (0.5 * s * 10.0);
        assert!(
            (b.totals.Cn - munk_yaw).abs() < tol,
            "Cn {} vs {munk_yaw}",
            b.totals.Cn
        );
        assert!(b.totals.CY.abs() < tol && b.totals.CL.abs() < tol);
    }
}

fn body_error(block: &str) -> String {
    let text = format!(
        "Bad\n0.0\n0 0 0\n1.0 0.25 4.0\n0 0 0\n{block}SURFACE\nW\n4 1.0 8 1.0\nSECTION\n0 0 0 0.25 0\nSECTION\n0 2 0 0.25 0\n"
    );
    parse_avl(&text, "bad.avl", Some(&data()))
        .unwrap_err()
        .to_string()
}

#[test]
fn malformed_body_blocks_name_file_line_and_keyword() {
    // A keyword a body does not take (line 9), one AVL reads there without applying it.
    let e = body_error("BODY\nFuse\n12 1.0\nNACA\n0012\nBFIL\nfuseBD.dat\n");
    assert!(
        e.contains("bad.avl")
            && e.contains("line 9")
            && e.contains("NACA")
            && e.contains("BODY 'Fuse'"),
        "{e}"
    );
    let e = body_error("BODY\nFuse\n12 1.0\nANGLE\n2.0\nBFIL\nfuseBD.dat\n");
    assert!(
        e.contains("line 9") && e.contains("does not apply it"),
        "{e}"
    );
    // A number where a keyword belongs.
    let e = body_error("BODY\nFuse\n12 1.0\n3.0 4.0\n");
    assert!(
        e.contains("line 9") && e.contains("expected a keyword"),
        "{e}"
    );
    // No BFIL: the BODY line is named.
    let e = body_error("BODY\nFuse\n12 1.0\nTRANSLATE\n0 0 0\n");
    assert!(e.contains("line 6") && e.contains("no BFIL"), "{e}");
    // TRANSLATE with two numbers.
    let e = body_error("BODY\nFuse\n12 1.0\nTRANSLATE\n0 0\nBFIL\nfuseBD.dat\n");
    assert!(e.contains("line 10") && e.contains("dZ"), "{e}");
    // BFIL outside a body; BFIL with x/c limits (AVL ignores them for bodies).
    let e = body_error("BFIL\nfuseBD.dat\n");
    assert!(e.contains("line 6") && e.contains("outside a BODY"), "{e}");
    let e = body_error("BODY\nFuse\n12 1.0\nBFIL 0.1 0.9\nfuseBD.dat\n");
    assert!(e.contains("line 9") && e.contains("x/c limits"), "{e}");
    // SCALE Y, Z of opposite signs: no radius.
    let e = body_error("BODY\nFuse\n12 1.0\nSCALE\n1 -1 1\nBFIL\nfuseBD.dat\n");
    assert!(e.contains("line 6") && e.contains("opposite signs"), "{e}");
    // YDUPLICATE 0 of a body on y = 0 (AVL: "Cannot duplicate body on symmetry plane").
    let e = body_error("BODY\nFuse\n12 1.0\nYDUPLICATE\n0.0\nBFIL\nfuseBD.dat\n");
    assert!(e.contains("line 10") && e.contains("onto itself"), "{e}");
}

#[test]
fn a_missing_body_file_is_named() {
    let e = body_error("BODY\nFuse\n12 1.0\nBFIL\nno_such_body.dat\n");
    assert!(
        e.contains("bad.avl") && e.contains("line 10") && e.contains("no_such_body.dat"),
        "{e}"
    );
}

#[test]
fn a_bad_node_count_is_an_error_naming_nbody() {
    for (counts, what) in [
        ("1 1.0", "at least 2"),
        ("0 1.0", "whole number"),
        ("2.5 1.0", "whole number"),
        ("x 1.0", "not a number"),
        ("12", "Bspace"),
    ] {
        let e = body_error(&format!("BODY\nFuse\n{counts}\nBFIL\nfuseBD.dat\n"));
        assert!(e.contains("line 8") && e.contains(what), "{counts}: {e}");
    }
}

#[test]
fn a_body_alone_is_refused_as_avl_cannot_solve_it() {
    // AVL's supraf.avl: supra's fuselage, no surface (AVL's LU fails on zero vortices).
    let e = read_avl(&data().join("supraf.avl"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("no lifting surfaces") && e.contains("body"),
        "{e}"
    );
}

/// A YDUPLICATE'd body off the centre line gets its mirror image (AVL's BDUPL), and the pair
/// in symmetric flight gives no side force or rolling/yawing moment.
#[test]
fn a_duplicated_body_is_mirrored() {
    let block = "BODY\nPod\n10 1.0\nYDUPLICATE\n0.0\nTRANSLATE\n-10.0 1.5 0.0\nBFIL\nfuseBD.dat\n";
    let text = format!(
        "Pods\n0.0\n0 0 0\n20.0 2.0 10.0\n0 0 0\n{block}SURFACE\nW\n4 1.0 8 1.0\nYDUPLICATE\n0.0\nSECTION\n0 0 0 2.0 0\nSECTION\n0 5 0 2.0 0\n"
    );
    let g = parse_avl(&text, "pods.avl", Some(&data())).unwrap();
    assert_eq!(g.bodies.len(), 2);
    for (p, q) in g.bodies[0].nodes.iter().zip(&g.bodies[1].nodes) {
        assert_eq!((p[0], -p[1], p[2]), (q[0], q[1], q[2]));
    }
    assert!(g.bodies[1].name.ends_with("(YDUP)"));
    let a = analyse(
        &g,
        &Condition {
            alpha: 0.08,
            beta: 0.0,
            mach: 0.0,
        },
        &one_thread(),
    )
    .unwrap();
    assert!(a.totals.CY.abs() < 1e-12 && a.totals.Cl.abs() < 1e-12 && a.totals.Cn.abs() < 1e-12);
}
