//! The 3-D view's page and fragments (`report::view3d`) against the lattice they draw: the
//! embedded JSON parses, every panel corner, control point, strip chord and control set is the
//! lattice's within the documented rounding (5·10⁻⁷ of the lattice's largest extent, tested
//! at 10⁻⁶), the counts match, nothing external is referenced and nothing in the data can end
//! its `<script>` early; several fragments on one page keep distinct ids.

use std::collections::BTreeSet;

use dynstab::geometry::Lattice;
use dynstab::geometry::examples::rectangular_wing;
use dynstab::io::load_geometry;
use dynstab::report::view3d::{Scene, fragment, page};
use serde_json::Value;

/// The JSON of the data block `{id}-data` in `html`.
fn data_block(html: &str, id: &str) -> Value {
    let open = format!("<script type=\"application/json\" id=\"{id}-data\">");
    let start = html.find(&open).expect("data block present") + open.len();
    let len = html[start..].find("</script>").expect("data block closed");
    serde_json::from_str(&html[start..start + len]).expect("data block is JSON")
}

/// Largest extent of the lattice's corners and body nodes (what the rounding is relative to).
fn size(l: &Lattice) -> f64 {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let corners = l
        .panels
        .iter()
        .flat_map(|p| p.corners.iter().map(|c| [c.x, c.y, c.z]));
    for p in corners.chain(l.bodies.iter().flat_map(|b| b.nodes.iter().copied())) {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max)
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

fn indices(v: &Value) -> Vec<usize> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_u64().expect("an index") as usize)
        .collect()
}

/// Every quantity of the data block against the lattice.
fn check_against_lattice(l: &Lattice, data: &Value, reference: [f64; 3], cg: Option<[f64; 3]>) {
    let tol = 1e-6 * size(l);
    let close = |a: f64, b: f64, what: &str| {
        assert!((a - b).abs() <= tol, "{what}: {a} vs {b} (tolerance {tol})");
    };
    let points = numbers(&data["points"]);
    let corners = indices(&data["panels"]["corners"]);
    assert_eq!(corners.len(), 4 * l.panels.len(), "four corners per panel");
    for (i, p) in l.panels.iter().enumerate() {
        for (k, c) in p.corners.iter().enumerate() {
            let j = corners[4 * i + k];
            for (axis, value) in [c.x, c.y, c.z].into_iter().enumerate() {
                close(
                    points[3 * j + axis],
                    value,
                    &format!("panel {i} corner {k}"),
                );
            }
        }
    }
    // Shared vertices: adjacent panels share corners, so far fewer points than corners.
    assert!(points.len() / 3 < 2 * l.panels.len(), "vertices are shared");

    let cp = numbers(&data["panels"]["control_point"]);
    let normal = numbers(&data["panels"]["normal"]);
    let strip = indices(&data["panels"]["strip"]);
    assert_eq!(strip.len(), l.panels.len());
    for (i, p) in l.panels.iter().enumerate() {
        assert_eq!(strip[i], p.strip, "panel {i} strip");
        for k in 0..3 {
            close(cp[3 * i + k], p.control_point[k], "control point");
            // Normals: unit vectors with five decimals.
            assert!(
                (normal[3 * i + k] - p.normal[k]).abs() <= 5e-6,
                "normal of {i}"
            );
        }
    }

    let chords = numbers(&data["strips"]["chord"]);
    let strip_surface = indices(&data["strips"]["surface"]);
    assert_eq!(chords.len(), l.strips.len());
    for (s, strip) in l.strips.iter().enumerate() {
        close(chords[s], strip.chord, "strip chord");
        assert_eq!(strip_surface[s], strip.surface);
    }
    let names: Vec<&str> = data["surfaces"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    let expected: Vec<&str> = l.surfaces.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, expected);

    // Controls: each panel's set of control names, from the data's per-control panel lists.
    let controls = data["controls"].as_array().unwrap();
    assert_eq!(controls.len(), l.controls.len());
    let mut from_data = vec![BTreeSet::new(); l.panels.len()];
    for (k, c) in controls.iter().enumerate() {
        assert_eq!(c["name"].as_str().unwrap(), l.controls[k]);
        for p in indices(&c["panels"]) {
            from_data[p].insert(c["name"].as_str().unwrap().to_string());
        }
    }
    for (i, p) in l.panels.iter().enumerate() {
        let from_lattice: BTreeSet<String> = p
            .controls
            .iter()
            .map(|c| l.controls[c.control].clone())
            .collect();
        assert_eq!(from_data[i], from_lattice, "controls of panel {i}");
    }

    // Trailing legs: start at strip ends, drawn to a plane behind every corner.
    let legs = indices(&data["legs"]);
    let end_x = data["leg_end_x"].as_f64().unwrap();
    let min_x = l
        .panels
        .iter()
        .flat_map(|p| p.corners.iter().map(|c| c.x))
        .fold(f64::INFINITY, f64::min);
    assert!(end_x < min_x, "legs end behind the lattice");
    assert!(!legs.is_empty());
    for j in legs {
        let p = [points[3 * j], points[3 * j + 1], points[3 * j + 2]];
        let at_strip_end = l.strips.iter().any(|s| {
            [s.a, s.b]
                .iter()
                .any(|e| (0..3).all(|k| (e[k] - p[k]).abs() <= tol))
        });
        assert!(at_strip_end, "leg start {p:?} is a strip's bound-leg end");
    }

    let bodies = data["bodies"].as_array().unwrap();
    assert_eq!(bodies.len(), l.bodies.len());
    for (b, body) in bodies.iter().zip(&l.bodies) {
        let nodes = numbers(&b["nodes"]);
        let radii = numbers(&b["radii"]);
        assert_eq!(radii.len(), body.radii.len());
        for (j, n) in body.nodes.iter().enumerate() {
            for k in 0..3 {
                close(nodes[3 * j + k], n[k], "body node");
            }
            close(radii[j], body.radii[j], "body radius");
        }
    }
    for (k, value) in reference.iter().enumerate() {
        close(
            data["reference_point"][k].as_f64().unwrap(),
            *value,
            "reference",
        );
    }
    match cg {
        Some(cg) => {
            for (k, value) in cg.iter().enumerate() {
                close(data["cg"][k].as_f64().unwrap(), *value, "cg");
            }
        }
        None => assert!(data["cg"].is_null()),
    }
}

/// Nothing that would load a resource: no src/href, url(), @import, <link>.
fn assert_self_contained(html: &str) {
    for needle in [
        "src=", "href=", "url(", "@import", "<link", "http://", "https://",
    ] {
        assert!(!html.contains(needle), "page contains {needle}");
    }
}

fn scene_page(name: &str, cg: Option<[f64; 3]>) -> (Lattice, [f64; 3], String) {
    let g = load_geometry(name).unwrap();
    let lattice = Lattice::build(&g).unwrap();
    let reference = g.reference.point;
    let html = page(&g.name, &Scene::new(&lattice, reference, cg));
    (lattice, reference, html)
}

#[test]
fn uav_page_matches_its_lattice() {
    let cg = Some([-0.1, 0.0, 0.02]);
    let (lattice, reference, html) = scene_page("uav", cg);
    assert!(html.starts_with("<!DOCTYPE html>"));
    check_against_lattice(&lattice, &data_block(&html, "view3d"), reference, cg);
    assert_self_contained(&html);
    assert!(
        lattice.controls.len() == 3,
        "uav has aileron, elevator, rudder"
    );
    // The header counts.
    assert!(html.contains(&format!("{} panels", lattice.panels.len())));
    assert!(html.contains(&format!("{} strips", lattice.strips.len())));
}

#[test]
fn transport_page_matches_its_lattice() {
    let (lattice, reference, html) = scene_page("transport", None);
    check_against_lattice(&lattice, &data_block(&html, "view3d"), reference, None);
    assert_self_contained(&html);
    eprintln!(
        "transport: {} panels, page {} bytes",
        lattice.panels.len(),
        html.len()
    );
}

#[test]
fn body_geometry_draws_its_bodies() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/avl/bd.avl");
    let (lattice, reference, html) = scene_page(path, None);
    assert!(!lattice.bodies.is_empty());
    check_against_lattice(&lattice, &data_block(&html, "view3d"), reference, None);
}

#[test]
fn names_cannot_end_the_script_early() {
    let g = load_geometry("uav").unwrap();
    let mut lattice = Lattice::build(&g).unwrap();
    let hostile = "Wing</script><script>alert(1)</script><!--";
    lattice.surfaces[0].name = hostile.into();
    lattice.controls[0] = "ail</SCRIPT>".into();
    let html = page(
        "a <title> & more",
        &Scene::new(&lattice, g.reference.point, None),
    );
    // Exactly two closing tags: the data block's and the viewer's.
    assert_eq!(html.to_lowercase().matches("</script").count(), 2);
    assert!(!html.contains("<!--"));
    let data = data_block(&html, "view3d");
    assert_eq!(data["surfaces"][0].as_str().unwrap(), hostile);
    assert_eq!(
        data["controls"][0]["name"].as_str().unwrap(),
        "ail</SCRIPT>"
    );
    assert!(html.contains("<title>a &lt;title&gt; &amp; more"));
}

#[test]
fn two_fragments_keep_distinct_ids() {
    let g = load_geometry("uav").unwrap();
    let lattice = Lattice::build(&g).unwrap();
    let scene = Scene::new(&lattice, g.reference.point, None).with_length_unit("ft");
    let page = format!(
        "{}{}",
        fragment("longitudinal", &scene),
        fragment("lateral", &scene)
    );
    for id in ["longitudinal", "lateral"] {
        assert_eq!(page.matches(&format!("id=\"{id}\"")).count(), 1);
        assert_eq!(page.matches(&format!("id=\"{id}-data\"")).count(), 1);
        assert_eq!(data_block(&page, id)["unit"].as_str().unwrap(), "ft");
    }
    // One viewer script per fragment (the script guards itself to define the viewer once).
    assert_eq!(page.matches("<script>").count(), 2);
    assert_eq!(page.matches("if (window.dynstabView3d)").count(), 2);
    // An id that could break the markup is cleaned.
    let odd = fragment("a\"b c", &scene);
    assert!(odd.contains("id=\"a-b-c\"") && odd.contains("id=\"a-b-c-data\""));
    assert_self_contained(&page);
}

#[test]
fn page_stays_compact_for_a_dense_lattice() {
    // 2 × 125 strips × 20 chordwise panels.
    let g = rectangular_wing(8.0, 125, 20);
    let lattice = Lattice::build(&g).unwrap();
    assert_eq!(lattice.panels.len(), 5000);
    let html = page(&g.name, &Scene::new(&lattice, g.reference.point, None));
    check_against_lattice(
        &lattice,
        &data_block(&html, "view3d"),
        g.reference.point,
        None,
    );
    let per_panel = html.len() as f64 / lattice.panels.len() as f64;
    eprintln!(
        "5000-panel wing: page {} bytes, {per_panel:.0} bytes per panel",
        html.len()
    );
    // Shared vertices and flat arrays: well under the ~400 bytes per panel that a verbose
    // object per panel (4 corners, control point, normal as named fields) takes.
    assert!(per_panel < 120.0, "{per_panel} bytes per panel");
}
