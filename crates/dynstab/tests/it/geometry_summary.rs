//! `geometry::summary` and `report::three_view` against hand computations: spans, areas, MACs,
//! aspect ratios, sweeps and dihedrals of a hand-written cranked wing and of the built-in
//! geometries from their files' numbers; the panels' outlines (bound leg at the quarter chord,
//! strips tiled exactly); the three-view's SVG parsed back (every panel polygon is the projected
//! lattice corners, exactly); and deliberately wrong files (a reversed hinge vector flips the
//! drawn trailing-edge motion, a wrong Zle shows at that Zle in the front view).

use std::collections::HashMap;

use dynstab::geometry::lattice::Vec3;
use dynstab::geometry::summary::GeometrySummary;
use dynstab::geometry::{Geometry, Lattice};
use dynstab::io::{avl::parse_avl, geometry_toml, load_geometry};
use dynstab::report::three_view::{ThreeView, ThreeViewOptions, ViewKind};

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-12 * b.abs().max(1e-300),
        "{what}: {a} vs hand {b} (relative {:e})",
        (a - b) / b
    );
}

/// A cranked, tapered, swept wing with dihedral (body axes: x forward, z down), mirrored, with
/// an aileron on the outer panel. Dynstab's rules: the strips' trapezoids sum to the exact area.
const CRANKED: &str = r#"
name = "cranked"
[reference]
area = 10.0
chord = 1.3
span = 10.0
point = [-0.5, 0.0, 0.0]
[[surface]]
name = "Wing"
n_chord = 5
n_span = 14
mirror = true
[[surface.section]]
leading_edge = [0.0, 0.0, 0.0]
chord = 2.0
[[surface.section]]
leading_edge = [-1.5, 3.0, -0.4]
chord = 1.2
[[surface.section.control]]
name = "aileron"
x_hinge = 0.7
sign_duplicate = -1.0
[[surface.section]]
leading_edge = [-2.5, 5.0, -0.9]
chord = 0.6
[[surface.section.control]]
name = "aileron"
x_hinge = 0.7
sign_duplicate = -1.0
"#;

fn cranked() -> Geometry {
    geometry_toml::parse(CRANKED, "cranked wing", None).unwrap()
}

fn summary(g: &Geometry) -> (Lattice, GeometrySummary) {
    let lattice = Lattice::build(g).unwrap();
    let s = GeometrySummary::new(g, &lattice, None).unwrap();
    (lattice, s)
}

/// Hand values of one linear segment of y–z length l and chords c0, c1.
fn trapezoid(l: f64, c0: f64, c1: f64) -> (f64, f64) {
    (l * (c0 + c1) / 2.0, l * (c0 * c0 + c0 * c1 + c1 * c1) / 3.0)
}

#[test]
fn a_cranked_swept_wing_with_dihedral_matches_its_hand_computation() {
    let (_, s) = summary(&cranked());
    let w = &s.surfaces[0];
    let (l1, l2) = (9.16f64.sqrt(), 4.25f64.sqrt());
    let (a1, m1) = trapezoid(l1, 2.0, 1.2);
    let (a2, m2) = trapezoid(l2, 1.2, 0.6);
    let area = 2.0 * (a1 + a2);
    let span = 2.0 * (l1 + l2);
    close(w.span, span, "developed span");
    close(w.projected_span, 10.0, "y-extent");
    close(w.area, area, "area (strips)");
    close(w.planform_area, area, "planform area");
    close(w.mac, (m1 + m2) / (a1 + a2), "MAC");
    close(w.aspect_ratio, span * span / area, "AR");
    let g = &w.segments;
    close(
        g[0].sweep_le_deg,
        1.5f64.atan2(l1).to_degrees(),
        "LE sweep 1",
    );
    close(
        g[0].sweep_c4_deg,
        1.3f64.atan2(l1).to_degrees(),
        "c/4 sweep 1",
    );
    close(
        g[1].sweep_le_deg,
        1.0f64.atan2(l2).to_degrees(),
        "LE sweep 2",
    );
    close(
        g[1].sweep_c4_deg,
        0.85f64.atan2(l2).to_degrees(),
        "c/4 sweep 2",
    );
    close(
        g[0].dihedral_deg,
        0.4f64.atan2(3.0).to_degrees(),
        "dihedral 1",
    );
    close(
        g[1].dihedral_deg,
        0.5f64.atan2(2.0).to_degrees(),
        "dihedral 2",
    );
    close(g[0].taper, 0.6, "taper 1");
    close(g[1].taper, 0.5, "taper 2");
    // Mirror symmetry: the centroid is on y = 0 (to round-off of the span).
    assert!(w.centroid[1].abs() < 1e-12 * span, "{:?}", w.centroid);
    let c = &w.controls[0];
    assert_eq!((c.first_section, c.last_section, c.gaps), (2, 3, false));
    assert_eq!(c.hinge_start, [-1.5 - 0.7 * 1.2, 3.0, -0.4]);
    assert_eq!(c.hinge_end, [-2.5 - 0.7 * 0.6, 5.0, -0.9]);
    assert_eq!((w.strips, w.vortices), (28, 140));
    // Sref 10 is 25 % off the area and Cref 1.3 10 % off the MAC: noted, naming the surface;
    // Bref 10 is 1.7 % off the span 10.18, within the 5 %: not noted.
    assert_eq!(s.reference.main_surface, "Wing");
    assert_eq!(s.reference.notes.len(), 2, "{:?}", s.reference.notes);
    assert!(s.reference.notes[0].starts_with("Sref = 10 is -25.3 % off the area"));
    assert!(s.reference.notes[1].starts_with("Cref = 1.3 is -9.7 % off the MAC"));
    assert!(s.reference.notes[0].contains("'Wing' (the largest-area surface"));
}

#[test]
fn a_rectangular_wing_has_its_centroid_at_the_half_chord_of_its_mid_span() {
    let text = CRANKED
        .replace("mirror = true", "mirror = false")
        .replace("[-1.5, 3.0, -0.4]", "[0.0, 3.0, 0.0]")
        .replace("[-2.5, 5.0, -0.9]", "[0.0, 5.0, 0.0]")
        .replace("chord = 1.2", "chord = 2.0")
        .replace("chord = 0.6", "chord = 2.0");
    let g = geometry_toml::parse(&text, "rectangle", None).unwrap();
    let (_, s) = summary(&g);
    let w = &s.surfaces[0];
    close(w.area, 10.0, "area");
    close(w.mac, 2.0, "MAC");
    close(w.centroid[0], -1.0, "centroid x");
    close(w.centroid[1], 2.5, "centroid y");
    assert_eq!(w.centroid[2], 0.0);
    close(w.aspect_ratio, 2.5, "AR");
}

#[test]
fn the_transport_summary_matches_its_file_numbers() {
    let (_, s) = summary(&load_geometry("transport").unwrap());
    // Wing: sections (X, Y, Z, chord) (0, 0, 0, 10.44), (14.014, 20, 1.75, 5.113),
    // (20.6, 29.4, 2.572, 2.61), YDUPLICATE.
    let w = &s.surfaces[0];
    let (l1, l2) = (20.0f64.hypot(1.75), 9.4f64.hypot(0.822));
    let (a1, m1) = trapezoid(l1, 10.44, 5.113);
    let (a2, m2) = trapezoid(l2, 5.113, 2.61);
    close(w.span, 2.0 * (l1 + l2), "wing span");
    close(w.projected_span, 58.8, "wing y-extent");
    close(w.planform_area, 2.0 * (a1 + a2), "wing planform");
    close(w.mac, (m1 + m2) / (a1 + a2), "wing MAC");
    close(w.aspect_ratio, w.span * w.span / w.area, "wing AR");
    close(
        w.segments[0].sweep_le_deg,
        14.014f64.atan2(l1).to_degrees(),
        "sweep",
    );
    close(
        w.segments[1].sweep_c4_deg,
        (6.586f64 + 0.25 * (2.61 - 5.113)).atan2(l2).to_degrees(),
        "c/4 sweep",
    );
    close(
        w.segments[0].dihedral_deg,
        1.75f64.atan2(20.0).to_degrees(),
        "dihedral",
    );
    // AVL's strips (cosine spanwise spacing) put each strip's chord at its control-point
    // line, not its middle: their sum is near, not equal to, the exact planform area.
    assert!((w.area / w.planform_area - 1.0).abs() < 0.01);
    // Fin: (31, 0, 2, 8) to (39.391, 0, 12, 3), not mirrored: standing up, 90 deg.
    let f = &s.surfaces[2];
    assert!(!f.mirrored);
    close(f.span, 10.0, "fin span");
    close(f.planform_area, 55.0, "fin area");
    close(f.mac, 10.0 * (64.0 + 24.0 + 9.0) / 3.0 / 55.0, "fin MAC");
    close(f.segments[0].dihedral_deg, 90.0, "fin dihedral");
    close(
        f.segments[0].sweep_le_deg,
        8.391f64.atan2(10.0).to_degrees(),
        "fin sweep",
    );
    assert_eq!(f.projected_span, 0.0);
    // Whole geometry, against the file's Sref 383.7, Bref 58.8, Cref 7.
    assert_eq!(s.reference.main_surface, "Wing");
    assert_eq!(
        (s.reference.sref, s.reference.bref, s.reference.cref),
        (383.7, 58.8, 7.0)
    );
    assert!(s.reference.notes.is_empty(), "{:?}", s.reference.notes);
    close(
        s.totals.area,
        s.surfaces.iter().map(|x| x.area).sum(),
        "total area",
    );
    assert_eq!(s.totals.vortices, 10 * 60 + 8 * 28 + 8 * 12);
    assert_eq!(s.reference.point, [-13.0, 0.0, 0.0]);
}

#[test]
fn the_v_tails_dihedral_and_span_match_their_files() {
    // uav-vtail35: V-tail (0.9, 0, 0.05, 0.16) to (0.93, 0.36862, 0.30811, 0.12), mirrored.
    let (_, s) = summary(&load_geometry("uav-vtail35").unwrap());
    let v = s
        .surfaces
        .iter()
        .find(|x| x.name.starts_with("V-tail"))
        .unwrap();
    let (dy, dz) = (0.36862f64, 0.30811 - 0.05);
    close(v.span, 2.0 * dy.hypot(dz), "V-tail span");
    close(
        v.segments[0].dihedral_deg,
        dz.atan2(dy).to_degrees(),
        "V-tail dihedral",
    );
    close(v.mac, (0.0256 + 0.0192 + 0.0144) / 3.0 / 0.14, "V-tail MAC");
    assert!((v.segments[0].dihedral_deg - 35.0).abs() < 0.05);
    for name in ["uav", "uav-vtail47", "uav-vtail55", "transport"] {
        let (lattice, s) = summary(&load_geometry(name).unwrap());
        assert_eq!(s.totals.vortices, lattice.len(), "{name}");
        for x in &s.surfaces {
            close(x.aspect_ratio, x.span * x.span / x.area, name);
        }
    }
}

/// An AVL wing with a fin: uniform chordwise and spanwise spacing (Cspace = Sspace = 0) on the
/// wing, cosine on the fin; `HVEC` is the fin's hinge vector, `ZTIP` the wing tip's Zle.
const AVL_WING_FIN: &str = "test wing and fin
0.0
0 0 0.0
2.0 0.4 5.0
0.1 0.0 0.0
0.0
SURFACE
Wing
4 0.0 6 0.0
YDUPLICATE
0.0
SECTION
0.0 0.0 0.0 0.5 0.0
SECTION
0.1 2.5 ZTIP 0.3 0.0
CONTROL
aileron 1.0 0.7 0 0 0 -1
SECTION
0.2 3.0 ZTIP 0.2 0.0
CONTROL
aileron 1.0 0.7 0 0 0 -1
SURFACE
Fin
5 1.0 4 1.0
SECTION
1.5 0.0 0.0 0.4 0.0
CONTROL
rudder 1.0 0.6 HVEC 1
SECTION
1.7 0.0 0.6 0.25 0.0
CONTROL
rudder 1.0 0.6 HVEC 1
";

fn wing_fin(hinge: &str, z_tip: &str) -> Geometry {
    parse_avl(
        &AVL_WING_FIN.replace("HVEC", hinge).replace("ZTIP", z_tip),
        "wing and fin",
        None,
    )
    .unwrap()
}

/// The bound leg at the panel's quarter chord, and the strip tiled by its panels.
fn check_panels(lattice: &Lattice, strips: std::ops::Range<usize>, quarter_chord: bool) {
    for j in strips {
        let st = &lattice.strips[j];
        let panels = &lattice.panels[st.first_panel..st.first_panel + st.n_panels];
        let mut quad_area = 0.0;
        for (k, p) in panels.iter().enumerate() {
            let [c0, c1, c2, c3] = p.corners;
            let (a, b) = (c0 + (c3 - c0) * 0.25, c1 + (c2 - c1) * 0.25);
            let scale = (c2 - c0).norm();
            if quarter_chord {
                assert!((p.a - a).norm() <= 1e-12 * scale, "strip {j} panel {k}: a");
                assert!((p.b - b).norm() <= 1e-12 * scale, "strip {j} panel {k}: b");
            } else {
                // Off the quarter chord (AVL's cosine law), but inside the panel.
                let t = (p.a - c0).dot(&(c3 - c0)) / (c3 - c0).norm_squared();
                assert!(t > 0.0 && t < 1.0, "strip {j} panel {k}: {t}");
            }
            // A planar trapezoid: |(c2 − c0) × (c3 − c1)| / 2.
            quad_area += 0.5 * (c2 - c0).cross(&(c3 - c1)).norm();
            if let Some(next) = panels.get(k + 1) {
                assert_eq!(
                    next.corners[0],
                    c3,
                    "strip {j}: panels {k}, {} share an edge",
                    k + 1
                );
                assert_eq!(
                    next.corners[1],
                    c2,
                    "strip {j}: panels {k}, {} share an edge",
                    k + 1
                );
            }
        }
        if quarter_chord {
            close(quad_area, st.area, &format!("strip {j} area"));
        }
    }
}

#[test]
fn panel_corners_put_the_bound_leg_at_the_quarter_chord_and_tile_each_strip() {
    // dynstab's rules, cosine chordwise and spanwise.
    let lattice = Lattice::build(&cranked()).unwrap();
    check_panels(&lattice, 0..lattice.strips.len(), true);
    // AVL's rules with uniform spacing (the wing, both halves); with cosine (the fin) AVL puts
    // the vortex at the quarter step of the cosine law, inside the panel but not at its
    // quarter chord.
    let g = wing_fin("0 0 0", "0.1");
    let lattice = Lattice::build(&g).unwrap();
    let wing = lattice.surfaces[0].first_strip
        ..lattice.surfaces[1].first_strip + lattice.surfaces[1].n_strips;
    check_panels(&lattice, wing, true);
    let fin = &lattice.surfaces[2];
    check_panels(
        &lattice,
        fin.first_strip..fin.first_strip + fin.n_strips,
        false,
    );
}

/// One element of the SVG: its name, attributes, and the `data-view` of its enclosing view.
#[derive(Debug)]
struct Element {
    name: String,
    attributes: HashMap<String, String>,
    view: Option<String>,
}

/// A small XML reader for the drawing: start and empty-element tags with quoted attributes,
/// end tags, text between them (ignored); the enclosing `data-view` tracked on a stack.
fn parse_svg(svg: &str) -> Vec<Element> {
    let mut out = Vec::new();
    let mut stack: Vec<Option<String>> = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find('<') {
        let end = start + rest[start..].find('>').expect("a tag ends");
        let tag = &rest[start + 1..end];
        rest = &rest[end + 1..];
        if let Some(closing) = tag.strip_prefix('/') {
            assert!(stack.pop().is_some(), "unbalanced </{closing}>");
            continue;
        }
        let empty = tag.ends_with('/');
        let tag = tag.trim_end_matches('/');
        let (name, mut attrs) = tag.split_once(char::is_whitespace).unwrap_or((tag, ""));
        let mut attributes = HashMap::new();
        while let Some(eq) = attrs.find("=\"") {
            let key = attrs[..eq].trim().to_string();
            let value_end = eq + 2 + attrs[eq + 2..].find('"').expect("a quoted value");
            attributes.insert(key, attrs[eq + 2..value_end].to_string());
            attrs = &attrs[value_end + 1..];
        }
        let inherited = stack.iter().rev().find_map(|v| v.clone());
        let view = attributes.get("data-view").cloned().or(inherited);
        if !empty {
            stack.push(attributes.get("data-view").cloned());
        }
        out.push(Element {
            name: name.to_string(),
            attributes,
            view,
        });
    }
    assert!(stack.is_empty(), "unclosed elements");
    out
}

fn points(text: &str) -> Vec<[f64; 2]> {
    text.split_whitespace()
        .map(|p| {
            let (u, v) = p.split_once(',').unwrap();
            [u.parse().unwrap(), v.parse().unwrap()]
        })
        .collect()
}

fn kind(name: &str) -> ViewKind {
    match name {
        "top" => ViewKind::Top,
        "front" => ViewKind::Front,
        "side" => ViewKind::Side,
        other => panic!("unknown view {other}"),
    }
}

/// Sheet position of model (u, v) under a view's `matrix(a b c d e f)`.
fn matrix(text: &str) -> [f64; 6] {
    let inner = text.trim_start_matches("matrix(").trim_end_matches(')');
    let m: Vec<f64> = inner
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    [m[0], m[1], m[2], m[3], m[4], m[5]]
}

fn svg_of(g: &Geometry) -> (Lattice, Vec<Element>) {
    let lattice = Lattice::build(g).unwrap();
    let svg = ThreeView::new(g, &lattice, &ThreeViewOptions::default())
        .unwrap()
        .to_svg();
    (lattice, parse_svg(&svg))
}

#[test]
fn every_panel_polygon_is_its_projected_lattice_corners_exactly_in_every_view() {
    for g in [
        load_geometry("transport").unwrap(),
        cranked(),
        wing_fin("0 0 1", "0.1"),
    ] {
        let (lattice, elements) = svg_of(&g);
        let mut seen: HashMap<String, usize> = HashMap::new();
        for e in elements
            .iter()
            .filter(|e| e.attributes.contains_key("data-panel"))
        {
            let view = e.view.clone().expect("a panel is inside a view");
            let i: usize = e.attributes["data-panel"].parse().unwrap();
            let p = &lattice.panels[i];
            let expected: Vec<[f64; 2]> =
                p.corners.iter().map(|c| kind(&view).project(c)).collect();
            assert_eq!(
                points(&e.attributes["points"]),
                expected,
                "{view} panel {i}"
            );
            let surface = &lattice.surfaces[lattice.strips[p.strip].surface].name;
            assert_eq!(&e.attributes["data-surface"], surface);
            *seen.entry(view).or_default() += 1;
        }
        for view in ["top", "front", "side"] {
            assert_eq!(seen[view], lattice.len(), "{}: {view}", g.name);
        }
        // Every view group's transform is uniform in scale, and strokes do not scale.
        for e in elements
            .iter()
            .filter(|e| e.attributes.contains_key("data-view"))
        {
            let m = matrix(&e.attributes["transform"]);
            assert_eq!(m[0].abs(), m[3].abs());
            assert_eq!((m[1], m[2]), (0.0, 0.0));
        }
        assert!(
            elements
                .iter()
                .filter(|e| e.name == "polygon" && e.attributes.contains_key("data-panel"))
                .all(|e| e.attributes["vector-effect"] == "non-scaling-stroke")
        );
    }
}

/// The drawn trailing-edge motion of `control` on `surface` in `view`.
fn motion(elements: &[Element], view: &str, control: &str, surface: &str) -> Option<String> {
    elements
        .iter()
        .find(|e| {
            e.view.as_deref() == Some(view)
                && e.attributes.get("data-control").map(String::as_str) == Some(control)
                && e.attributes.get("data-surface").map(String::as_str) == Some(surface)
        })
        .map(|e| e.attributes["data-te-motion"].clone())
}

#[test]
fn a_reversed_fin_hinge_vector_flips_the_drawn_trailing_edge_motion() {
    // AVL hinge vector (0, 0, 1) is body (0, 0, −1), up: a right-handed rotation about it moves
    // the trailing edge (aft, −x) along (−z) × (−x) = +y, to the right.
    let (_, up) = svg_of(&wing_fin("0 0 1", "0.1"));
    assert_eq!(
        motion(&up, "front", "rudder", "Fin").as_deref(),
        Some("right")
    );
    let (_, down) = svg_of(&wing_fin("0 0 -1", "0.1"));
    assert_eq!(
        motion(&down, "front", "rudder", "Fin").as_deref(),
        Some("left")
    );
    // A sideways motion is not drawn in the side view.
    assert_eq!(motion(&up, "side", "rudder", "Fin"), None);
    // The aileron (default hinge along +y-ish, SgnDup −1): right trailing edge down, left up.
    assert_eq!(
        motion(&up, "side", "aileron", "Wing").as_deref(),
        Some("down")
    );
    assert_eq!(
        motion(&up, "front", "aileron", "Wing (mirror)").as_deref(),
        Some("up")
    );
}

#[test]
fn a_section_at_a_wrong_zle_is_drawn_at_that_zle_in_the_front_view() {
    let (_, right) = svg_of(&wing_fin("0 0 1", "0.1"));
    let (_, wrong) = svg_of(&wing_fin("0 0 1", "0.8"));
    // The wing's outermost front-view corner (largest y): its v is the body z = −Zle.
    let tip = |elements: &[Element]| -> ([f64; 2], [f64; 6]) {
        let view = elements
            .iter()
            .find(|e| e.attributes.get("data-view").map(String::as_str) == Some("front"))
            .unwrap();
        let m = matrix(&view.attributes["transform"]);
        let p = elements
            .iter()
            .filter(|e| {
                e.view.as_deref() == Some("front")
                    && e.attributes.contains_key("data-panel")
                    && e.attributes.get("data-surface").map(String::as_str) == Some("Wing")
            })
            .flat_map(|e| points(&e.attributes["points"]))
            .max_by(|a, b| a[0].total_cmp(&b[0]))
            .unwrap();
        (p, m)
    };
    let (p_right, _) = tip(&right);
    let (p_wrong, m) = tip(&wrong);
    assert_eq!(p_right, [3.0, -0.1]);
    assert_eq!(p_wrong, [3.0, -0.8]);
    // On the sheet the tip is above the root (z up drawn up), by 0.8 × the scale, and the
    // right wing (+y) on the left of the centre line (seen from ahead).
    let sheet = |p: [f64; 2]| {
        [
            m[0] * p[0] + m[2] * p[1] + m[4],
            m[1] * p[0] + m[3] * p[1] + m[5],
        ]
    };
    let (tip, root) = (sheet(p_wrong), sheet([0.0, 0.0]));
    close(root[1] - tip[1], 0.8 * m[3], "tip height on the sheet");
    assert!(tip[0] < root[0]);
    // Vector lengths of the markers: the reference point is marked in every view.
    for view in ["top", "front", "side"] {
        let marker = wrong
            .iter()
            .find(|e| {
                e.view.as_deref() == Some(view)
                    && e.attributes.get("data-marker").map(String::as_str) == Some("reference")
            })
            .unwrap();
        let at = [
            marker.attributes["cx"].parse::<f64>().unwrap(),
            marker.attributes["cy"].parse::<f64>().unwrap(),
        ];
        assert_eq!(at, kind(view).project(&Vec3::new(-0.1, 0.0, 0.0)), "{view}");
    }
}
