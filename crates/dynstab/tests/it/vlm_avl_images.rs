//! AVL's image planes (header `iYsym iZsym Zsym`) against AVL itself and against physics.
//!
//! - AVL (OptVL 2.5.0, vortex core off, CDp = 0; recorded by
//!   `tools/crosscheck/check_avl_images.py --record` into
//!   tests/data/avl_images/optvl_images_reference.json, already mapped onto dynstab's names):
//!   AVL's distribution examples ellip.avl, ellip2.avl and testdes.avl (iYsym = 1), and three
//!   files written for this test: ground_wing.avl (iZsym = 1, ground effect on wing, tail and
//!   fin), ground_half.avl
//!   (iYsym = 1 and iZsym = 1, Mach 0.3: the image in both planes), free_surface.avl (iYsym = −1,
//!   iZsym = −1). Lattice identity, then totals, stability- and body-axis derivatives, control
//!   derivatives, neutral point and span loading (AVL's strip forces) at (α, β) = (2°, 0°) and
//!   (5°, 4°), to 1e-5 relative.
//! - Mirror identity (independent of AVL): a half geometry beside a wall (iYsym = 1) gives the
//!   symmetric-flight coefficients of the whole geometry built with YDUPLICATE, alone and in
//!   ground effect.
//! - Ground effect (image method): the induced drag factor falls and the lift slope rises as
//!   the wing nears the ground, and far from it the free-air values return.
//! - Bad header values give errors naming file, line and field.

use crate::avl_support;

use avl_support::{
    Comparison, analysis_value, at, check_strips, lattice_difference, test_data as data,
};
use dynstab::aero::vlm::{Analysis, State, Variable};
use dynstab::geometry::{Geometry, ImagePlane, Lattice};
use dynstab::io::avl::{parse_avl, read_avl};
use serde_json::Value;

fn reference() -> Value {
    avl_support::reference("avl_images/optvl_images_reference.json")
}

fn geometry(name: &str, f: &Value) -> Geometry {
    read_avl(&data(f["folder"].as_str().unwrap()).join(format!("{name}.avl"))).unwrap()
}

#[test]
fn lattice_is_avls_with_image_planes() {
    let r = reference();
    for (name, f) in r["files"].as_object().unwrap() {
        let g = geometry(name, f);
        let l = Lattice::build(&g).unwrap();
        let (dp, dn) = lattice_difference(&l, &f["lattice"], g.reference.span);
        let worst = dp.max(dn);
        // As in vlm_avl_distribution.rs: rounding of the same formulas (values stored to 12
        // decimals).
        assert!(
            worst < 1e-9,
            "{name}: lattice differs from AVL's by {worst:.1e}"
        );
    }
}

#[test]
fn results_equal_avls_with_image_planes() {
    let r = reference();
    let conditions = r["conditions_deg"].as_array().unwrap();
    let mut comparison = Comparison::new(1e-5);
    let (mut strip_failures, mut strip_worst) = (Vec::new(), 0.0f64);
    for (name, f) in r["files"].as_object().unwrap() {
        let g = geometry(name, f);
        let cases = f["cases"].as_array().unwrap().iter();
        for ((case, strips), cond) in cases.zip(f["strips"].as_array().unwrap()).zip(conditions) {
            let c: Vec<f64> = cond
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            let a = at(&g, c[0], c[1]);
            let label = format!("{name} {c:?}");
            comparison.case(&label, case.as_object().unwrap(), |k| analysis_value(&a, k));
            // Span loading: the real strips only (AVL lists no image strips), as in
            // vlm_avl_distribution.rs.
            let worst = check_strips(&label, &a, strips, 1e-5, &mut strip_failures);
            strip_worst = strip_worst.max(worst);
        }
    }
    eprintln!("span loading: worst {strip_worst:.2e}");
    assert!(strip_failures.is_empty(), "{}", strip_failures.join("\n"));
    comparison.finish();
}

/// The whole geometry of a half beside a wall: every surface duplicated about y = 0 instead.
fn whole(half: &Geometry) -> Geometry {
    let mut g = half.clone();
    assert_eq!(g.images.y, Some(ImagePlane::Wall));
    g.images.y = None;
    for s in &mut g.surfaces {
        s.mirror_y = Some(0.0);
    }
    g
}

/// Every symmetric-flight coefficient (CL, CD, Cm) and its α, q̂ and control derivatives, and
/// the totals, of `a` and `b` agree to `tol` relative (to the larger magnitude, floor 1e-3).
fn assert_symmetric_equal(a: &Analysis, b: &Analysis, tol: f64, what: &str) {
    let mut pairs = vec![
        ("CL".to_string(), a.totals.CL, b.totals.CL),
        ("CDi".to_string(), a.totals.CDi, b.totals.CDi),
        ("Cm".to_string(), a.totals.Cm, b.totals.Cm),
        ("x_np".to_string(), a.neutral_point_x, b.neutral_point_x),
    ];
    for (name, v) in a.stability_axes.entries() {
        let symmetric_var = matches!(
            name.variable,
            Variable::State(State::Alpha | State::Q) | Variable::Control(_)
        );
        if symmetric_var && ["CL", "CD", "Cm"].contains(&name.coefficient.name()) {
            let key = name.to_string();
            pairs.push((key.clone(), v, b.stability_axes.get(&key).unwrap()));
        }
    }
    for (key, x, y) in pairs {
        let rel = (x - y).abs() / x.abs().max(y.abs()).max(1e-3);
        assert!(rel <= tol, "{what}: {key}: {x} vs {y} (rel {rel:.1e})");
    }
}

#[test]
fn a_half_beside_a_wall_equals_the_whole_geometry_in_symmetric_flight() {
    // The wall image is the explicit mirror image with the same circulation pattern: the same
    // influence coefficients summed in another order, so agreement is to rounding (1e-9).
    for (folder, name, alphas) in [
        ("avl", "ellip", [2.0, 6.0]),
        ("avl", "ellip2", [-1.0, 4.0]),
        // CDCL polars beside the wall: the profile loads fold like the others.
        ("avl", "testcd", [2.0, 5.0]),
        // Wall and ground images together (the image in both planes), Mach 0.3.
        ("avl_images", "ground_half", [1.0, 5.0]),
    ] {
        let half = read_avl(&data(folder).join(format!("{name}.avl"))).unwrap();
        let full = whole(&half);
        for alpha in alphas {
            let (h, w) = (at(&half, alpha, 0.0), at(&full, alpha, 0.0));
            assert_eq!(2 * h.n_vortices, w.n_vortices);
            assert_symmetric_equal(&h, &w, 1e-9, &format!("{name} at α = {alpha}°"));
            match (h.totals.CDv, w.totals.CDv) {
                (Some(a), Some(b)) => {
                    assert!((a - b).abs() <= 1e-9 * b.abs(), "{name} CDv {a} vs {b}")
                }
                (a, b) => assert_eq!(a.is_some(), b.is_some(), "{name} CDv"),
            }
            // AVL's rule: the lateral coefficients of a wall-bounded half are zero, not computed.
            assert_eq!((h.totals.CY, h.totals.Cl, h.totals.Cn), (0.0, 0.0, 0.0));
            for key in ["CY_beta", "Cl_beta", "Cn_beta", "Cl_p", "Cn_r", "Cl_alpha"] {
                assert_eq!(h.stability_axes.get(key), Some(0.0), "{name} {key}");
            }
        }
    }
}

/// The wing of ground_wing.avl alone, its ground plane `height` below the wing root (AVL Z),
/// or in free air.
fn wing_above_ground(height: Option<f64>) -> Geometry {
    let mut g = read_avl(&data("avl_images").join("ground_wing.avl")).unwrap();
    g.surfaces.retain(|s| s.name == "Wing");
    match height {
        Some(h) => g.images.z_plane = h, // body z is down: the plane is at body z = +h
        None => g.images.z = None,
    }
    g
}

#[test]
fn ground_effect_lowers_induced_drag_and_raises_lift_slope() {
    let free = at(&wing_above_ground(None), 4.0, 0.0);
    let factor = |a: &Analysis| a.totals.CDi / (a.totals.CL * a.totals.CL);
    let slope = |a: &Analysis| a.stability_axes.get("CL_alpha").unwrap();
    // Heights over span b = 6: h/b from 0.05 to 0.8. Closer to the ground, the image trailing
    // vortices cancel more of the downwash (less induced drag for the lift) and the image
    // bound vortices add to the lift per α (Katz & Plotkin §12.4 ground-effect example).
    let mut previous = (0.0, f64::INFINITY);
    for h in [0.3, 0.6, 1.2, 2.4, 4.8] {
        let a = at(&wing_above_ground(Some(h)), 4.0, 0.0);
        let (k, s) = (factor(&a), slope(&a));
        assert!(k < factor(&free) && s > slope(&free), "h = {h}: {k} {s}");
        assert!(k > previous.0 && s < previous.1, "h = {h}: not monotonic");
        previous = (k, s);
    }
    // Far away (h = 10⁴ b) the image's influence, O((b/h)²) ≈ 1e-8, is gone.
    let far = at(&wing_above_ground(Some(6.0e4)), 4.0, 0.0);
    for (x, y) in [
        (far.totals.CL, free.totals.CL),
        (far.totals.CDi, free.totals.CDi),
        (far.totals.Cm, free.totals.Cm),
        (slope(&far), slope(&free)),
    ] {
        assert!((x - y).abs() <= 1e-6 * y.abs(), "{x} vs {y}");
    }
}

fn header_error(sym: &str, surface: &str) -> String {
    let text = format!(
        "Bad\n0.0\n{sym}\n1.0 0.25 4.0\n0 0 0\nSURFACE\nW\n4 1.0 8 1.0\n{surface}SECTION\n0 0 0 0.25 0\nSECTION\n0 2 0 0.25 0\n"
    );
    parse_avl(&text, "bad.avl", None).unwrap_err().to_string()
}

#[test]
fn bad_image_plane_values_name_file_line_and_field() {
    for (sym, field) in [
        ("2 0 0.0", "iYsym"),
        ("0 0.5 0.0", "iZsym"),
        ("0 1 inf", "Zsym"),
        ("0 1 nan", "Zsym"),
        ("0 1 x", "Zsym"),
    ] {
        let e = header_error(sym, "");
        assert!(
            e.contains("bad.avl") && e.contains("line 3") && e.contains(field),
            "{sym}: {e}"
        );
    }
    // A YDUPLICATE about y = 0 repeats the wall image: AVL stops, so does dynstab.
    let e = header_error("1 0 0.0", "YDUPLICATE\n0.0\n");
    assert!(
        e.contains("line 3") && e.contains("YDUPLICATE") && e.contains("'W'"),
        "{e}"
    );
    // Good values are read, with a note saying what the image means.
    let g = parse_avl(
        "Ok\n0.0\n-1 1 -0.5\n1.0 0.25 4.0\n0 0 0\nSURFACE\nW\n4 1.0 8 1.0\nSECTION\n0 0 0 0.25 0\nSECTION\n0 2 0 0.25 0\n",
        "ok.avl",
        None,
    )
    .unwrap();
    assert_eq!(g.images.y, Some(ImagePlane::FreeSurface));
    assert_eq!(g.images.z, Some(ImagePlane::Wall));
    assert_eq!(g.images.z_plane, 0.5);
    assert!(g.notes.iter().any(|n| n.contains("ground plane")));
}

#[test]
fn a_half_geometry_has_no_flight_dynamics() {
    use dynstab::aircraft::{FlightCondition, MassProperties, aircraft_from_lattice};
    let g = read_avl(&data("avl").join("ellip.avl")).unwrap();
    let mass = MassProperties {
        mass: 1.0,
        Ixx: 0.1,
        Iyy: 0.1,
        Izz: 0.2,
        Ixz: 0.0,
        xcg: None,
    };
    let condition = FlightCondition {
        speed: 20.0,
        altitude: 0.0,
        density: None,
    };
    let e = aircraft_from_lattice(&g.name, &at(&g, 2.0, 0.0), mass, 1.0, condition)
        .unwrap_err()
        .to_string();
    assert!(e.contains("iYsym") && e.contains("YDUPLICATE"), "{e}");
}

const TOML_WING: &str = r#"
name = "Half wing"
[reference]
area = 1.2
chord = 0.3
span = 4.0
point = [-0.075, 0.0, 0.0]
[[surface]]
name = "Wing"
n_chord = 6
n_span = 10
MIRROR
[[surface.section]]
leading_edge = [0.0, 0.0, 0.0]
chord = 0.35
naca = "2412"
[[surface.section]]
leading_edge = [-0.2, 2.0, -0.1]
chord = 0.25
naca = "2412"
"#;

fn toml(images: &str, mirror: bool) -> dynstab::Result<Geometry> {
    let text = TOML_WING.replace("MIRROR", if mirror { "mirror = true" } else { "" });
    dynstab::io::geometry_toml::parse(&format!("{text}{images}"), "wing.toml", None)
}

#[test]
fn geometry_toml_images_are_read_and_checked() {
    // dynstab's own lattice rules: the wall image again equals the mirrored whole, in ground
    // effect (the double image) too.
    let ground = "[images]\nz = \"wall\"\nz_plane = 0.4\n";
    let half = toml(
        "[images]\ny = \"wall\"\nz = \"wall\"\nz_plane = 0.4\n",
        false,
    )
    .unwrap();
    let full = toml(ground, true).unwrap();
    assert_eq!(full.images.z, Some(ImagePlane::Wall));
    assert_symmetric_equal(&at(&half, 4.0, 0.0), &at(&full, 4.0, 0.0), 1e-9, "TOML");
    // The ground plane makes a difference (CL up by more than 1 %).
    let free = at(&toml("", true).unwrap(), 4.0, 0.0);
    assert!(at(&full, 4.0, 0.0).totals.CL > 1.01 * free.totals.CL);
    // Errors: the same image twice, a non-finite height, an unknown kind (with its line).
    let e = toml("[images]\ny = \"wall\"\n", true)
        .unwrap_err()
        .to_string();
    assert!(e.contains("wing.toml") && e.contains("mirrored"), "{e}");
    let e = toml("[images]\nz = \"wall\"\nz_plane = nan\n", false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("z_plane") && e.contains("finite"), "{e}");
    let e = toml("[images]\ny = \"mirror\"\n", false)
        .unwrap_err()
        .to_string();
    // The y line is the last: the wing's lines (the MIRROR line left empty) plus two.
    let line = TOML_WING.lines().count() + 2;
    assert!(
        e.contains(&format!("line {line}")) && e.contains("wall"),
        "{e}"
    );
}

#[test]
fn a_fin_in_the_wall_plane_is_refused_by_name() {
    // Its image coincides with it: without the check the system is singular. The reader's
    // validation refuses it (Geometry::check_image_planes), naming the file.
    let e = parse_avl(
        "Fin on the wall\n0.0\n1 0 0.0\n1.0 0.5 2.0\n0 0 0\nSURFACE\nWing\n4 1.0 6 1.0\nSECTION\n0 0 0 0.5 0\nSECTION\n0 1 0 0.5 0\nSURFACE\nFin\n4 1.0 4 1.0\nSECTION\n1 0 0 0.4 0\nSECTION\n1.1 0 0.5 0.3 0\n",
        "fin.avl",
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("fin.avl") && e.contains("'Fin'") && e.contains("wall plane"),
        "{e}"
    );
}
