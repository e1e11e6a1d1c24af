//! Geometry transforms (`geometry::transform`): each transform against coordinates computed
//! here from the AVL file's own numbers (examples/uav-vtail47.avl, examples/uav.avl), in the
//! file's axes (X aft, Y right, Z up); the lattice of a transformed geometry written with
//! `avl_text` and read back; SCALE placement; composition; refusals.

use dynstab::Error;
use dynstab::geometry::transform::{SectionField, SurfaceField};
use dynstab::geometry::{Geometry, Lattice};
use dynstab::io::avl::{avl_text, parse_avl};
use dynstab::io::builtin_geometry;

const WING: &str = "Wing";
const TAIL: &str = "V-tail 47 deg";
const TOL: f64 = 1e-12;

fn builtin(name: &str) -> Geometry {
    builtin_geometry::by_name(name).unwrap().unwrap()
}

/// Body axes → the AVL file's axes (X, Y, Z) = (−x, y, −z).
fn file(p: [f64; 3]) -> [f64; 3] {
    [-p[0], p[1], -p[2]]
}

/// Leading edges of a surface in file axes.
fn les(g: &Geometry, surface: &str) -> Vec<[f64; 3]> {
    let s = g.surfaces.iter().find(|s| s.name == surface).unwrap();
    s.sections.iter().map(|x| file(x.leading_edge)).collect()
}

fn assert_point(got: [f64; 3], want: [f64; 3], what: &str) {
    for i in 0..3 {
        assert!(
            (got[i] - want[i]).abs() <= TOL,
            "{what}: component {i}: got {got:?}, want {want:?}"
        );
    }
}

/// The rotation of `p` about the X axis through `c` by `psi` (Y toward Z).
fn rotate_about_x(p: [f64; 3], c: [f64; 3], psi: f64) -> [f64; 3] {
    let (dy, dz) = (p[1] - c[1], p[2] - c[2]);
    [
        p[0],
        c[1] + dy * psi.cos() - dz * psi.sin(),
        c[2] + dy * psi.sin() + dz * psi.cos(),
    ]
}

fn invalid(r: dynstab::Result<Geometry>) -> String {
    match r {
        Err(Error::InvalidInput(m)) => m,
        Err(e) => panic!("expected InvalidInput, got {e}"),
        Ok(_) => panic!("expected an error, got a geometry"),
    }
}

/// The V-tail's sections as examples/uav-vtail47.avl writes them.
const TAIL_ROOT: [f64; 3] = [0.900, 0.000, 0.050];
const TAIL_TIP: [f64; 3] = [0.930, 0.30690, 0.37911];

#[test]
fn dihedral_rotates_the_vtail_about_its_root_leading_edge() {
    let g = builtin("uav-vtail47");
    let phi = (TAIL_TIP[2] - TAIL_ROOT[2]).atan2(TAIL_TIP[1] - TAIL_ROOT[1]);
    let r = (TAIL_TIP[2] - TAIL_ROOT[2]).hypot(TAIL_TIP[1] - TAIL_ROOT[1]);
    assert!(
        (g.surface_field(TAIL, SurfaceField::DihedralDeg).unwrap() - phi.to_degrees()).abs() < TOL
    );
    for deg in [30.0_f64, 60.0] {
        let t = g
            .with_surface_field(TAIL, SurfaceField::DihedralDeg, deg)
            .unwrap();
        let p = les(&t, TAIL);
        assert_point(p[0], TAIL_ROOT, "root");
        let want = rotate_about_x(TAIL_TIP, TAIL_ROOT, deg.to_radians() - phi);
        assert_point(p[1], want, &format!("tip at {deg}°"));
        let r_new = (p[1][2] - p[0][2]).hypot(p[1][1] - p[0][1]);
        assert!((r_new - r).abs() < TOL, "Y–Z distance kept");
        let back = t.surface_field(TAIL, SurfaceField::DihedralDeg).unwrap();
        assert!((back - deg).abs() < TOL, "read back {back}");
        // Only the tail's leading edges changed: the wing is the same surface, bit for bit.
        assert_eq!(t.surfaces[0], g.surfaces[0]);
        assert_eq!(t.reference, g.reference);
        let (mut a, b) = (t.surfaces[1].clone(), &g.surfaces[1]);
        for (x, y) in a.sections.iter_mut().zip(&b.sections) {
            x.leading_edge = y.leading_edge;
        }
        assert_eq!(&a, b);
    }
}

#[test]
fn dihedral_rotates_explicit_hinge_vectors_with_their_section() {
    let mut g = builtin("uav-vtail47");
    // A hinge vector along +Y (file axes) on the tail's root and tip elevators.
    for sec in &mut g.surfaces[1].sections {
        sec.controls[0].hinge_axis = Some(file([0.0, 1.0, 0.0]));
    }
    let phi = (TAIL_TIP[2] - TAIL_ROOT[2]).atan2(TAIL_TIP[1] - TAIL_ROOT[1]);
    let t = g
        .with_surface_field(TAIL, SurfaceField::DihedralDeg, 20.0)
        .unwrap();
    let psi = 20f64.to_radians() - phi;
    for sec in &t.surfaces[1].sections {
        let h = file(sec.controls[0].hinge_axis.unwrap());
        assert_point(h, [0.0, psi.cos(), psi.sin()], "hinge vector");
        // The default (zero) hinge vector of the rudder stays the default.
        assert_eq!(sec.controls[1].hinge_axis, None);
    }
}

#[test]
fn a_fin_has_dihedral_90_and_a_mirrored_surface_set_vertical_at_its_plane_is_refused() {
    let g = builtin("uav");
    assert!((g.surface_field("Fin", SurfaceField::DihedralDeg).unwrap() - 90.0).abs() < TOL);
    // Setting the fin to its own 90° reproduces it.
    let same = g
        .with_surface_field("Fin", SurfaceField::DihedralDeg, 90.0)
        .unwrap();
    for (p, q) in les(&same, "Fin").iter().zip(les(&g, "Fin")) {
        assert_point(*p, q, "fin at 90°");
    }
    // Tilted to 60° it leans right: Y = r cos 60°, Z = Z_root + r sin 60° (r = 0.25).
    let t = g
        .with_surface_field("Fin", SurfaceField::DihedralDeg, 60.0)
        .unwrap();
    let (s60, c60) = 60f64.to_radians().sin_cos();
    assert_point(
        les(&t, "Fin")[1],
        [0.960, 0.25 * c60, 0.050 + 0.25 * s60],
        "fin at 60°",
    );
    // A YDUPLICATE V-tail rooted at Y = 0 set to 90° would lie on its own image.
    let v = builtin("uav-vtail47");
    let m = invalid(v.with_surface_field(TAIL, SurfaceField::DihedralDeg, 90.0));
    assert!(
        m.contains(TAIL)
            && m.contains("dihedral_deg")
            && m.contains("coincides with its own image"),
        "{m}"
    );
}

/// Every panel's corners, force and control points and normal, and every strip's edges.
fn assert_same_lattice(a: &Lattice, b: &Lattice) {
    assert_eq!(a.panels.len(), b.panels.len());
    assert_eq!(a.strips.len(), b.strips.len());
    assert_eq!(a.controls, b.controls);
    for (p, q) in a.panels.iter().zip(&b.panels) {
        for (u, v) in [
            (p.a, q.a),
            (p.b, q.b),
            (p.force_point, q.force_point),
            (p.control_point, q.control_point),
            (p.normal, q.normal),
        ] {
            assert!((u - v).amax() <= TOL, "{u} vs {v}");
        }
        assert!((p.area - q.area).abs() <= TOL);
        assert_eq!(p.controls.len(), q.controls.len());
        for (c, d) in p.controls.iter().zip(&q.controls) {
            assert!((c.d_normal - d.d_normal).amax() <= TOL);
            assert!((c.rotation - d.rotation).amax() <= TOL);
        }
    }
    for (s, t) in a.strips.iter().zip(&b.strips) {
        assert!((s.a - t.a).amax() <= TOL && (s.b - t.b).amax() <= TOL);
        assert!((s.chord - t.chord).abs() <= TOL);
    }
}

#[test]
fn a_transformed_geometry_written_as_avl_reads_back_to_the_same_lattice() {
    let g = builtin("uav-vtail47")
        .with_surface_field(TAIL, SurfaceField::DihedralDeg, 35.0)
        .and_then(|g| g.with_surface_field(TAIL, SurfaceField::SpanScale, 1.2))
        .and_then(|g| g.with_surface_field(TAIL, SurfaceField::Dx, 0.05))
        .and_then(|g| g.with_surface_field(WING, SurfaceField::SweepDeg, 8.0))
        .and_then(|g| g.with_surface_field(WING, SurfaceField::ChordScale, 0.9))
        .and_then(|g| g.with_surface_field(WING, SurfaceField::IncidenceDeg, 1.5))
        .and_then(|g| g.with_section_field(WING, 2, SectionField::Zle, 0.06))
        .unwrap();
    let back = parse_avl(&avl_text(&g).unwrap(), "exported", None).unwrap();
    let (a, b) = (Lattice::build(&g).unwrap(), Lattice::build(&back).unwrap());
    assert!(a.panels.len() > 400, "{}", a.panels.len());
    assert_same_lattice(&a, &b);
    // The transforms changed the lattice (the comparison above is not of two identical files).
    let base = Lattice::build(&builtin("uav-vtail47")).unwrap();
    let moved = a
        .panels
        .iter()
        .zip(&base.panels)
        .map(|(p, q)| (p.control_point - q.control_point).amax())
        .fold(0.0, f64::max);
    assert!(moved > 0.01, "{moved}");
}

/// A surface with SCALE and TRANSLATE: the reader keeps the sections before SCALE (AVL spaces
/// the strips along their arc length). Y and Z scaled differently, so the unscaled arc lengths
/// are not proportional to the scaled ones.
const SCALED: &str = "\
scaled tail
0.0
0 0 0.0
0.1 0.1 1.0
0.0 0.0 0.0
SURFACE
Tail
6 1.0 14 1.0
YDUPLICATE
0.0
SCALE
1.2 2.0 0.5
TRANSLATE
0.9 0.0 0.1
SECTION
0.0 0.0 0.0 0.16 0.0
CONTROL
elevator 1.0 0.7 0 1 0 1
CONTROL
flap 1.0 0.6 0 0 0 1
SECTION
0.02 0.1 0.3 0.14 0.0
CONTROL
elevator 1.0 0.7 0 1 0 1
CONTROL
flap 1.0 0.6 0 0 0 1
SECTION
0.04 0.25 0.5 0.1 0.0
CONTROL
elevator 1.0 0.7 0 1 0 1
CONTROL
flap 1.0 0.6 0 0 0 1
";

#[test]
fn transforms_keep_the_scale_placement_consistent() {
    let g = parse_avl(SCALED, "scaled", None).unwrap();
    let scale = g.surfaces[0].placement.scale.unwrap();
    let translate = [-0.9, 0.0, -0.1]; // body axes of TRANSLATE 0.9 0 0.1
    let t = g
        .with_surface_field("Tail", SurfaceField::DihedralDeg, 25.0)
        .and_then(|g| g.with_surface_field("Tail", SurfaceField::SweepDeg, 15.0))
        .and_then(|g| g.with_surface_field("Tail", SurfaceField::SpanScale, 1.3))
        .and_then(|g| g.with_surface_field("Tail", SurfaceField::Dz, 0.2))
        .and_then(|g| g.with_section_field("Tail", 2, SectionField::Yle, 0.3))
        .unwrap();
    let s = &t.surfaces[0];
    // What the reader establishes, leading edge = unscaled ⊙ SCALE + TRANSLATE, holds after the
    // transforms with the file's SCALE and its TRANSLATE moved by dz (body z −0.2).
    let translate = [translate[0], translate[1], translate[2] - 0.2];
    for (sec, u) in s.sections.iter().zip(&s.placement.unscaled_leading_edges) {
        for i in 0..3 {
            assert!(
                (sec.leading_edge[i] - (u[i] * scale[i] + translate[i])).abs() <= TOL,
                "{i}: {:?} vs {u:?}",
                sec.leading_edge
            );
        }
    }
    // The same file with the transformed sections written before SCALE reads to the same
    // lattice: the placement is that of a file, not an approximation.
    let mut text = String::from(
        "scaled tail\n0.0\n0 0 0.0\n0.1 0.1 1.0\n0.0 0.0 0.0\nSURFACE\nTail\n6 1.0 14 1.0\nYDUPLICATE\n0.0\n\
         SCALE\n1.2 2.0 0.5\nTRANSLATE\n0.9 0.0 0.3\n",
    );
    for (sec, u) in s.sections.iter().zip(&s.placement.unscaled_leading_edges) {
        let [x, y, z] = file(*u);
        let h = file(sec.controls[0].hinge_axis.unwrap());
        let h = [h[0] / scale[0], h[1] / scale[1], h[2] / scale[2]];
        text.push_str(&format!(
            "SECTION\n{x:?} {y:?} {z:?} {:?} 0.0\nCONTROL\nelevator 1.0 0.7 {:?} {:?} {:?} 1\n\
             CONTROL\nflap 1.0 0.6 0 0 0 1\n",
            sec.chord / scale[0],
            h[0],
            h[1],
            h[2]
        ));
    }
    let direct = parse_avl(&text, "direct", None).unwrap();
    assert_same_lattice(
        &Lattice::build(&t).unwrap(),
        &Lattice::build(&direct).unwrap(),
    );
    // A SCALE that flattens Z (AVL's hershey.avl has one): the surface can still move as a
    // whole along Z (TRANSLATE), but its sections cannot move apart along Z.
    let flat = parse_avl(&SCALED.replace("1.2 2.0 0.5", "1.2 2.0 0.0"), "flat", None).unwrap();
    let up = flat
        .with_surface_field("Tail", SurfaceField::Dz, 0.2)
        .unwrap();
    let back = parse_avl(&avl_text(&up).unwrap(), "exported", None).unwrap();
    assert_same_lattice(
        &Lattice::build(&up).unwrap(),
        &Lattice::build(&back).unwrap(),
    );
    assert_point(
        les(&back, "Tail")[2],
        [0.9 + 0.04 * 1.2, 0.5, 0.3],
        "flat tail moved up",
    );
    let m = invalid(flat.with_surface_field("Tail", SurfaceField::DihedralDeg, 10.0));
    assert!(m.contains("SCALE sets axis Z to 0"), "{m}");
}

#[test]
fn sweep_sets_the_leading_edge_line_and_straightens_a_crank() {
    let g = builtin("uav-vtail47");
    let t = g
        .with_surface_field(TAIL, SurfaceField::SweepDeg, 20.0)
        .unwrap();
    let s_tip = (TAIL_TIP[1] - TAIL_ROOT[1]).hypot(TAIL_TIP[2] - TAIL_ROOT[2]);
    let tip = les(&t, TAIL)[1];
    assert_point(
        tip,
        [
            0.9 + s_tip * 20f64.to_radians().tan(),
            TAIL_TIP[1],
            TAIL_TIP[2],
        ],
        "swept tip",
    );
    assert!((t.surface_field(TAIL, SurfaceField::SweepDeg).unwrap() - 20.0).abs() < TOL);
    // The wing's leading edge (X 0, 0.012, 0.020) is cranked; swept forward by 5° every
    // section lies on X = −s·tan 5°.
    let w = g
        .with_surface_field(WING, SurfaceField::SweepDeg, -5.0)
        .unwrap();
    let file_wing: [[f64; 3]; 3] = [
        [0.0, 0.0, 0.0],
        [0.012, 0.6, 0.03144],
        [0.020, 1.0, 0.05241],
    ];
    for (p, q) in les(&w, WING).iter().zip(file_wing) {
        let s = q[1].hypot(q[2]);
        assert_point(*p, [-s * 5f64.to_radians().tan(), q[1], q[2]], "wing");
    }
}

#[test]
fn span_scale_chord_scale_incidence_and_translations() {
    let g = builtin("uav-vtail47");
    let file_wing: [[f64; 3]; 3] = [
        [0.0, 0.0, 0.0],
        [0.012, 0.6, 0.03144],
        [0.020, 1.0, 0.05241],
    ];
    let chords = [0.280, 0.232, 0.200];
    let incidences = [2.0, 0.8, 0.0];
    // span_scale: Y and Z offsets from the root times 1.5, X and chords kept; the planform
    // area along the surface (trapezoids over the Y–Z distances) grows by the factor.
    let area = |g: &Geometry| {
        let s = &g.surfaces[0].sections;
        s.windows(2)
            .map(|w| {
                let (a, b) = (w[0].leading_edge, w[1].leading_edge);
                0.5 * (w[0].chord + w[1].chord) * (b[1] - a[1]).hypot(b[2] - a[2])
            })
            .sum::<f64>()
    };
    let t = g
        .with_surface_field(WING, SurfaceField::SpanScale, 1.5)
        .unwrap();
    for (k, (p, q)) in les(&t, WING).iter().zip(file_wing).enumerate() {
        assert_point(*p, [q[0], 1.5 * q[1], 1.5 * q[2]], "span_scale");
        assert_eq!(t.surfaces[0].sections[k].chord, chords[k]);
    }
    assert!((area(&t) / area(&g) - 1.5).abs() < TOL);
    assert_eq!(t.reference, g.reference, "Sref, Cref, Bref are the file's");

    let t = g
        .with_surface_field(WING, SurfaceField::ChordScale, 0.8)
        .unwrap();
    for (k, (p, q)) in les(&t, WING).iter().zip(file_wing).enumerate() {
        assert_point(*p, q, "chord_scale keeps leading edges");
        assert!((t.surfaces[0].sections[k].chord - 0.8 * chords[k]).abs() < TOL);
    }

    let t = g
        .with_surface_field(WING, SurfaceField::IncidenceDeg, 2.5)
        .unwrap();
    for (k, sec) in t.surfaces[0].sections.iter().enumerate() {
        assert!((sec.incidence.to_degrees() - (incidences[k] + 2.5)).abs() < TOL);
    }

    // dx then dz move the tail's sections in file axes (X aft, Z up): body x −1.0 at the root.
    let t = g
        .with_surface_field(TAIL, SurfaceField::Dx, 0.1)
        .and_then(|g| g.with_surface_field(TAIL, SurfaceField::Dz, -0.05))
        .unwrap();
    assert_point(les(&t, TAIL)[0], [1.0, 0.0, 0.0], "root moved");
    assert_point(les(&t, TAIL)[1], [1.03, 0.30690, 0.32911], "tip moved");
    assert!((t.surfaces[1].sections[0].leading_edge[0] + 1.0).abs() < TOL);
    // The lattice of the tail is the base lattice translated by the body vector (−0.1, 0, 0.05).
    let (a, b) = (Lattice::build(&t).unwrap(), Lattice::build(&g).unwrap());
    let shift = nalgebra::Vector3::new(-0.1, 0.0, 0.05);
    let mut tail_panels = 0;
    for (p, q) in a.panels.iter().zip(&b.panels) {
        // The tail and its mirror image move; the wing does not.
        let on_tail = a.surfaces[a.strips[p.strip].surface].name.starts_with(TAIL);
        let d = if on_tail {
            tail_panels += 1;
            shift
        } else {
            nalgebra::Vector3::zeros()
        };
        assert!((p.control_point - q.control_point - d).amax() < TOL);
        assert!((p.normal - q.normal).amax() < TOL);
    }
    assert_eq!(tail_panels, 2 * 6 * 10);
}

#[test]
fn section_fields_set_one_section_in_file_axes() {
    let g = builtin("uav-vtail47");
    let t = g
        .with_section_field(WING, 2, SectionField::Xle, 0.015)
        .and_then(|g| g.with_section_field(WING, 2, SectionField::Yle, 0.7))
        .and_then(|g| g.with_section_field(WING, 2, SectionField::Zle, 0.04))
        .and_then(|g| g.with_section_field(WING, 2, SectionField::Chord, 0.25))
        .and_then(|g| g.with_section_field(WING, 2, SectionField::IncidenceDeg, 1.25))
        .unwrap();
    let sec = &t.surfaces[0].sections[1];
    assert_eq!(sec.leading_edge, [-0.015, 0.7, -0.04]);
    assert_eq!(sec.chord, 0.25);
    assert!((sec.incidence.to_degrees() - 1.25).abs() < TOL);
    for f in SectionField::ALL {
        let want = match f {
            SectionField::Xle => 0.015,
            SectionField::Yle => 0.7,
            SectionField::Zle => 0.04,
            SectionField::Chord => 0.25,
            SectionField::IncidenceDeg => 1.25,
        };
        assert!(
            (t.section_field(WING, 2, f).unwrap() - want).abs() < TOL,
            "{f}"
        );
    }
    // The other sections are untouched.
    assert_eq!(t.surfaces[0].sections[0], g.surfaces[0].sections[0]);
    assert_eq!(t.surfaces[0].sections[2], g.surfaces[0].sections[2]);
}

#[test]
fn transforms_apply_in_the_order_given() {
    let g = builtin("uav-vtail47");
    let r = (TAIL_TIP[1] - TAIL_ROOT[1]).hypot(TAIL_TIP[2] - TAIL_ROOT[2]);
    // Dihedral then span_scale: the tip at 1.3 r along 40°.
    let a = g
        .with_surface_field(TAIL, SurfaceField::DihedralDeg, 40.0)
        .and_then(|g| g.with_surface_field(TAIL, SurfaceField::SpanScale, 1.3))
        .unwrap();
    let (s40, c40) = 40f64.to_radians().sin_cos();
    let want = [0.93, 1.3 * r * c40, 0.05 + 1.3 * r * s40];
    assert_point(les(&a, TAIL)[1], want, "dihedral then span_scale");
    // A rotation and a scaling about the same point commute.
    let b = g
        .with_surface_field(TAIL, SurfaceField::SpanScale, 1.3)
        .and_then(|g| g.with_surface_field(TAIL, SurfaceField::DihedralDeg, 40.0))
        .unwrap();
    assert_point(les(&b, TAIL)[1], want, "span_scale then dihedral");
    // Sweep then span_scale keeps the X offsets (tan Λ halves); the other order keeps Λ.
    let sweep = |g: &Geometry| g.surface_field(TAIL, SurfaceField::SweepDeg).unwrap();
    let c = g
        .with_surface_field(TAIL, SurfaceField::SweepDeg, 20.0)
        .and_then(|g| g.with_surface_field(TAIL, SurfaceField::SpanScale, 2.0))
        .unwrap();
    let want = (20f64.to_radians().tan() / 2.0).atan().to_degrees();
    assert!((sweep(&c) - want).abs() < TOL, "{} vs {want}", sweep(&c));
    let d = g
        .with_surface_field(TAIL, SurfaceField::SpanScale, 2.0)
        .and_then(|g| g.with_surface_field(TAIL, SurfaceField::SweepDeg, 20.0))
        .unwrap();
    assert!((sweep(&d) - 20.0).abs() < TOL);
}

#[test]
fn current_values_reproduce_the_geometry() {
    let g = builtin("uav-vtail47");
    for f in SurfaceField::ALL {
        let v = g.surface_field(TAIL, f).unwrap();
        let t = g.with_surface_field(TAIL, f, v).unwrap();
        for (p, q) in les(&t, TAIL).iter().zip(les(&g, TAIL)) {
            assert_point(*p, q, f.name());
        }
        assert_eq!(
            t.surfaces[1].sections[0].chord,
            g.surfaces[1].sections[0].chord
        );
        // The names round-trip.
        assert_eq!(SurfaceField::from_name(f.name()), Some(f));
    }
}

#[test]
fn refusals_name_the_surface_and_the_field() {
    let g = builtin("uav-vtail47");
    let m = invalid(g.with_surface_field("Tail", SurfaceField::Dx, 0.1));
    assert!(
        m.contains("'Tail'") && m.contains("'Wing'") && m.contains(TAIL),
        "{m}"
    );
    let cases: Vec<(SurfaceField, f64, &str)> = vec![
        (SurfaceField::Dx, f64::NAN, "finite"),
        (SurfaceField::DihedralDeg, f64::INFINITY, "finite"),
        (SurfaceField::SpanScale, 0.0, "positive"),
        (SurfaceField::SpanScale, -1.0, "positive"),
        (SurfaceField::ChordScale, 0.0, "positive"),
        (SurfaceField::DihedralDeg, 180.5, "180"),
        (SurfaceField::SweepDeg, 85.0, "tan"),
        (SurfaceField::SweepDeg, -85.0, "tan"),
    ];
    for (f, v, why) in cases {
        let m = invalid(g.with_surface_field(TAIL, f, v));
        assert!(
            m.contains(TAIL) && m.contains(f.name()) && m.contains(why),
            "{m}"
        );
    }
    for k in [0, 3] {
        let m = invalid(g.with_section_field(TAIL, k, SectionField::Chord, 0.1));
        assert!(m.contains("sections 1 to 2") && m.contains("chord"), "{m}");
    }
    let m = invalid(g.with_section_field(TAIL, 1, SectionField::Chord, 0.0));
    assert!(m.contains("positive"), "{m}");
    // Moving the wing (YDUPLICATE about Y = 0, root on the plane) left makes it cross its
    // mirror plane: the geometry's own validation refuses it, named.
    let m = invalid(g.with_surface_field(WING, SurfaceField::Dy, -0.1));
    assert!(
        m.contains("dy") && m.contains("crosses its mirror plane"),
        "{m}"
    );
    // A wing listed tip to tip (no YDUPLICATE) has no root for dihedral, sweep, span_scale;
    // the other fields are fine.
    let mut whole = g.clone();
    let w = &mut whole.surfaces[0];
    w.mirror_y = None;
    let mut left: Vec<_> = w.sections.iter().rev().cloned().collect();
    for s in &mut left {
        s.leading_edge[1] = -s.leading_edge[1];
    }
    left.pop(); // the root is already there
    left.extend(w.sections.iter().cloned());
    w.sections = left;
    whole.validate().unwrap();
    for f in [
        SurfaceField::DihedralDeg,
        SurfaceField::SweepDeg,
        SurfaceField::SpanScale,
    ] {
        let m = invalid(whole.with_surface_field(WING, f, 1.1));
        assert!(m.contains("tip to tip") && m.contains(f.name()), "{m}");
    }
    whole
        .with_surface_field(WING, SurfaceField::ChordScale, 1.1)
        .unwrap();
    // A surface whose tip shares its root's Y and Z has no root-to-tip line.
    let mut ring = g.clone();
    let s = &mut ring.surfaces[1];
    let mut back = s.sections[0].clone();
    back.leading_edge[0] -= 0.1;
    s.sections.push(back);
    let m = invalid(ring.with_surface_field(TAIL, SurfaceField::DihedralDeg, 30.0));
    assert!(m.contains("same Y and Z"), "{m}");
    assert!(ring.surface_field(TAIL, SurfaceField::SweepDeg).is_err());
}

#[test]
fn a_scaled_surface_written_as_avl_keeps_its_scale_and_lattice() {
    // AVL spaces the strips of a surface-level Nspan along the arc length before SCALE, with
    // Y and Z scaled differently here: written without its SCALE the file would read back to
    // another lattice. Both the file as read and a transformed one.
    let g = parse_avl(SCALED, "scaled", None).unwrap();
    let t = g
        .with_surface_field("Tail", SurfaceField::DihedralDeg, 25.0)
        .and_then(|g| g.with_surface_field("Tail", SurfaceField::Dz, 0.2))
        .unwrap();
    for (g, dz) in [(g, "0.1"), (t, "0.30000000000000004")] {
        let text = avl_text(&g).unwrap();
        let placement = format!("SCALE\n1.2 2.0 0.5\nTRANSLATE\n0.9 0.0 {dz}\n");
        assert!(text.contains(&placement), "{text}");
        let back = parse_avl(&text, "exported", None).unwrap();
        assert_same_lattice(
            &Lattice::build(&g).unwrap(),
            &Lattice::build(&back).unwrap(),
        );
        let (s, b) = (&g.surfaces[0], &back.surfaces[0]);
        assert_eq!(b.placement.scale, s.placement.scale);
        for (u, v) in s
            .placement
            .unscaled_leading_edges
            .iter()
            .zip(&b.placement.unscaled_leading_edges)
        {
            assert_point(file(*u), file(*v), "unscaled leading edge");
        }
    }
}

#[test]
fn avls_own_scaled_files_written_back_give_the_same_lattice_points() {
    // AVL's example files with SCALE (tests/data/avl): exported and read again, every vortex
    // and control point where it was (camber written as a mean line may move the normals by
    // the mean-line fit, so only the points are compared). Files with a BODY are not exported.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/avl");
    let mut checked = Vec::new();
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "avl"))
        .collect();
    names.sort();
    for path in names {
        let text = std::fs::read_to_string(&path).unwrap();
        if !text
            .lines()
            .any(|l| l.trim_start().to_ascii_uppercase().starts_with("SCAL"))
        {
            continue;
        }
        let g = dynstab::io::avl::read_avl(&path).unwrap();
        if !g.bodies.is_empty() {
            continue;
        }
        let back = parse_avl(&avl_text(&g).unwrap(), "exported", None).unwrap();
        let (a, b) = (Lattice::build(&g).unwrap(), Lattice::build(&back).unwrap());
        assert_eq!(a.panels.len(), b.panels.len(), "{}", path.display());
        let size = a
            .panels
            .iter()
            .map(|p| p.control_point.amax())
            .fold(1.0, f64::max);
        for (p, q) in a.panels.iter().zip(&b.panels) {
            for (u, v) in [
                (p.a, q.a),
                (p.b, q.b),
                (p.force_point, q.force_point),
                (p.control_point, q.control_point),
            ] {
                assert!(
                    (u - v).amax() <= TOL * size,
                    "{}: {u} vs {v}",
                    path.display()
                );
            }
        }
        checked.push(path.file_name().unwrap().to_string_lossy().into_owned());
    }
    assert!(checked.len() >= 3, "{checked:?}");
    eprintln!("checked {checked:?}");
}
