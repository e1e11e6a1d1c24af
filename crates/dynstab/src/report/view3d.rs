//! The interactive 3-D view of a lattice: a self-contained HTML page ([`page`]) or a fragment of
//! another page ([`fragment`]), with an inline script and no network access (docs/geometry-view3d.md).
//!
//! The view is a drawing on a 2-D canvas (orthographic projection, painter's algorithm, flat
//! shading by the panel normal, wireframe edges) by the vanilla JavaScript of `view3d.js`: no
//! WebGL and no library, so it opens offline and prints. The scene travels as compact JSON in
//! `<script type="application/json" id="{id}-data">` ([`scene_json`] documents its keys):
//! coordinates rounded to a step of 10⁻⁶ of the lattice's size (the view is a drawing), corners
//! as indices into one shared vertex list, every per-panel quantity a flat array.

use std::collections::HashMap;
use std::fmt::Write as _;

use crate::geometry::lattice::{Lattice, Vec3};
use crate::report::markup::escape;

/// The viewer (defined once per page however many fragments carry it).
const SCRIPT: &str = include_str!("view3d.js");
/// The viewer's style, scoped to `.view3d` containers.
const STYLE: &str = include_str!("view3d.css");

/// What the 3-D view draws: the lattice (panels, normals, controls, trailing legs, bodies),
/// the moment reference point and the CG, in the geometry's length unit and body axes
/// (x forward, y right, z down), as the lattice itself.
pub struct Scene<'a> {
    /// The lattice to draw.
    pub lattice: &'a Lattice,
    /// Moment reference point, body axes like the lattice (`Geometry::reference.point`).
    pub reference_point: [f64; 3],
    /// Centre of gravity from the mass file, body axes like the lattice.
    pub cg: Option<[f64; 3]>,
    /// Name of the length unit the view states ("m" unless set by
    /// [`Scene::with_length_unit`]: metres for TOML and built-in geometries, the file's unit
    /// for an AVL file, e.g. its mass file's Lunit).
    pub length_unit: String,
}

impl<'a> Scene<'a> {
    /// The scene of `lattice` with its reference point and optional CG (lengths in "m").
    pub fn new(lattice: &'a Lattice, reference_point: [f64; 3], cg: Option<[f64; 3]>) -> Self {
        Scene {
            lattice,
            reference_point,
            cg,
            length_unit: "m".into(),
        }
    }

    /// The same scene stating its lengths in `unit` (an AVL file's own length unit).
    pub fn with_length_unit(mut self, unit: &str) -> Self {
        self.length_unit = unit.into();
        self
    }
}

/// A whole HTML page with the view filling the window under a header naming the geometry and
/// counting its surfaces, strips, panels, controls and bodies. Opens offline.
pub fn page(title: &str, scene: &Scene<'_>) -> String {
    let title = escape(title);
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
         <title>{title} — 3-D view</title><style>{PAGE_STYLE}</style></head>\n\
         <body class=\"view3d-page\"><header><h1>{title}</h1><p>{}</p></header>\n{}\n</body></html>\n",
        escape(&counts(scene)),
        fragment("view3d", scene)
    )
}

/// The page's own layout: a header, then the view taking the rest of the window.
const PAGE_STYLE: &str = "html, body { height: 100%; margin: 0; } \
body.view3d-page { display: flex; flex-direction: column; font-family: \"DejaVu Sans\", Helvetica, Arial, sans-serif; color: #1a1a1a; } \
body.view3d-page header { flex: none; padding: 0.4em 1em 0.2em; } \
body.view3d-page h1 { font-size: 1.35em; margin: 0; } \
body.view3d-page header p { margin: 0.15em 0 0.3em; color: #444; font-size: 0.9em; } \
body.view3d-page .view3d { flex: 1 1 auto; height: auto; min-height: 320px; border-left: none; border-right: none; } \
@media print { html, body { height: auto; } body.view3d-page { display: block; } }";

/// "2 surfaces, 40 strips, 320 panels, 3 controls (aileron, …), 1 body; lengths in m".
fn counts(scene: &Scene<'_>) -> String {
    let l = scene.lattice;
    let plural =
        |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
    let mut text = format!(
        "{}, {}, {}, {}",
        plural(l.surfaces.len(), "surface", "surfaces"),
        plural(l.strips.len(), "strip", "strips"),
        plural(l.panels.len(), "panel", "panels"),
        plural(l.controls.len(), "control", "controls"),
    );
    if !l.controls.is_empty() {
        let _ = write!(text, " ({})", l.controls.join(", "));
    }
    let _ = write!(
        text,
        ", {}; lengths in {}, body axes (x forward, y right, z down)",
        plural(l.bodies.len(), "body", "bodies"),
        scene.length_unit
    );
    text
}

/// The view as a fragment of another page (the report); `id` is unique in that page
/// (characters other than ASCII letters, digits, `-` and `_` are replaced by `-`).
///
/// The fragment is one `<div class="view3d" id="{id}">` holding its style, toolbar, canvas,
/// info box, data (`{id}-data`) and the viewer script. The script defines the viewer once per
/// page (`window.dynstabView3d`) and initialises every `.view3d` container, so several
/// fragments work on one page.
pub fn fragment(id: &str, scene: &Scene<'_>) -> String {
    let id = sanitize_id(id);
    let l = scene.lattice;
    let json = scene_json(scene);
    let mut out = String::with_capacity(json.len() + SCRIPT.len() + STYLE.len() + 2048);
    let _ = write!(
        out,
        "<div class=\"view3d\" id=\"{id}\" data-panels=\"{}\" data-strips=\"{}\" data-surfaces=\"{}\" \
         data-controls=\"{}\" data-bodies=\"{}\" data-unit=\"{}\">\n<style>{STYLE}</style>\n",
        l.panels.len(),
        l.strips.len(),
        l.surfaces.len(),
        l.controls.len(),
        l.bodies.len(),
        escape(&scene.length_unit)
    );
    out.push_str(&toolbar());
    let _ = write!(
        out,
        "<canvas role=\"img\" aria-label=\"3-D view of the vortex lattice\"></canvas>\n\
         <div class=\"view3d-info\"><div class=\"view3d-pick\">{}</div>\
         <div class=\"view3d-legend\"></div>\
         <div class=\"view3d-help\">Drag to rotate about the lattice's centre, shift-drag or right-drag to pan, \
         wheel to zoom about the cursor, double-click to reset, click a panel for its surface, strip, chord and controls.</div></div>\n",
        escape(&counts(scene))
    );
    let _ = write!(
        out,
        "<script type=\"application/json\" id=\"{id}-data\">{json}</script>\n<script>{SCRIPT}</script>\n</div>"
    );
    out
}

/// The toolbar: what to draw and the standard views.
fn toolbar() -> String {
    let boxes = [
        ("panels", "panels", true),
        ("normals", "normals", false),
        ("controls", "control surfaces", true),
        ("bodies", "bodies", true),
        ("legs", "trailing legs", true),
    ];
    let mut out = String::from("<div class=\"view3d-toolbar\">");
    for (key, label, on) in boxes {
        let _ = write!(
            out,
            "<label><input type=\"checkbox\" data-show=\"{key}\"{}> {label}</label>",
            if on { " checked" } else { "" }
        );
    }
    out.push_str("<span class=\"view3d-sep\"></span>");
    for (key, label) in [
        ("top", "top"),
        ("front", "front"),
        ("side", "side"),
        ("iso", "iso"),
        ("reset", "reset"),
    ] {
        let _ = write!(
            out,
            "<button type=\"button\" data-view=\"{key}\">{label}</button>"
        );
    }
    out.push_str("</div>\n");
    out
}

/// The scene as the view's JSON (one line, `<` escaped as `\u003c` in strings, so `</script`
/// cannot appear). Keys:
///
/// | key | what |
/// |---|---|
/// | `format`, `version` | `"dynstab-view3d"`, 1 |
/// | `unit` | the length unit's name |
/// | `decimals` | decimals written for coordinates: a step of 10^(⌊log₁₀ size⌋ − 6), `size` the lattice's largest extent (error ≤ 5·10⁻⁷ of it) |
/// | `points` | shared vertices, flat x, y, z (panel corners, trailing-leg starts) |
/// | `surfaces` | surface names |
/// | `strips` | `surface` (index) and `chord` per strip |
/// | `panels` | `corners` (4 point indices per panel: LE at a, LE at b, TE at b, TE at a), `strip`, `control_point` (flat x, y, z), `normal` (flat, 5 decimals) |
/// | `controls` | per control its `name` and the `panels` it moves |
/// | `legs` | point indices where the drawn trailing legs start (each wake-shedding strip's bound-leg ends) |
/// | `leg_end_x` | body x where the drawn legs end: half the lattice's largest extent behind its aftmost point (the solver's legs go to infinity along −x) |
/// | `bodies` | per body `name`, `nodes` (flat x, y, z) and `radii` |
/// | `reference_point`, `cg` | points (`cg` null when not given) |
pub fn scene_json(scene: &Scene<'_>) -> String {
    let l = scene.lattice;
    let (lo, hi) = bounds(l);
    let size = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    let q = Rounding::for_size(size);
    let mut points = Points::new(q);
    let mut corners = Vec::with_capacity(4 * l.panels.len());
    for p in &l.panels {
        for c in &p.corners {
            corners.push(points.index(c));
        }
    }
    let mut legs = Vec::new();
    for s in &l.strips {
        let sheds = l
            .surfaces
            .get(s.surface)
            .is_none_or(|surface| !surface.no_wake);
        if sheds {
            for end in [&s.a, &s.b] {
                let i = points.index(end);
                if !legs.contains(&i) {
                    legs.push(i);
                }
            }
        }
    }
    let mut out = String::with_capacity(64 * l.panels.len() + 1024);
    out.push_str("{\"format\":\"dynstab-view3d\",\"version\":1,\"unit\":");
    out.push_str(&json_string(&scene.length_unit));
    let _ = write!(out, ",\"decimals\":{},\"points\":[", q.decimals);
    out.push_str(&points.text.join(","));
    out.push_str("],\"surfaces\":[");
    let names: Vec<String> = l.surfaces.iter().map(|s| json_string(&s.name)).collect();
    out.push_str(&names.join(","));
    out.push_str("],\"strips\":{\"surface\":");
    list(&mut out, l.strips.iter().map(|s| s.surface.to_string()));
    out.push_str(",\"chord\":");
    list(&mut out, l.strips.iter().map(|s| q.number(s.chord)));
    out.push_str("},\"panels\":{\"corners\":");
    list(&mut out, corners.iter().map(usize::to_string));
    out.push_str(",\"strip\":");
    list(&mut out, l.panels.iter().map(|p| p.strip.to_string()));
    out.push_str(",\"control_point\":");
    list(
        &mut out,
        l.panels.iter().flat_map(|p| vec3(&p.control_point, &q)),
    );
    out.push_str(",\"normal\":");
    let unit = Rounding { decimals: 5 };
    list(
        &mut out,
        l.panels.iter().flat_map(|p| vec3(&p.normal, &unit)),
    );
    out.push_str("},\"controls\":[");
    controls(&mut out, l);
    out.push_str("],\"legs\":");
    list(&mut out, legs.iter().map(usize::to_string));
    let _ = write!(
        out,
        ",\"leg_end_x\":{},\"bodies\":[",
        q.number(lo[0] - 0.5 * size)
    );
    for (k, b) in l.bodies.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        out.push_str("{\"name\":");
        out.push_str(&json_string(&b.name));
        out.push_str(",\"nodes\":");
        list(
            &mut out,
            b.nodes.iter().flat_map(|n| n.map(|x| q.number(x))),
        );
        out.push_str(",\"radii\":");
        list(&mut out, b.radii.iter().map(|r| q.number(*r)));
        out.push('}');
    }
    out.push_str("],\"reference_point\":");
    list(&mut out, scene.reference_point.iter().map(|x| q.number(*x)));
    out.push_str(",\"cg\":");
    match scene.cg {
        Some(cg) => list(&mut out, cg.iter().map(|x| q.number(*x))),
        None => out.push_str("null"),
    }
    out.push('}');
    out
}

/// Each control's name and the panels it moves.
fn controls(out: &mut String, l: &Lattice) {
    for (k, name) in l.controls.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        out.push_str("{\"name\":");
        out.push_str(&json_string(name));
        out.push_str(",\"panels\":");
        let moved = l
            .panels
            .iter()
            .enumerate()
            .filter(|(_, p)| p.controls.iter().any(|c| c.control == k))
            .map(|(i, _)| i.to_string());
        list(out, moved);
        out.push('}');
    }
}

/// Lowest and highest coordinates of the panel corners and body nodes (zeros when empty).
fn bounds(l: &Lattice) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let corners = l
        .panels
        .iter()
        .flat_map(|p| p.corners.iter().map(|c| [c.x, c.y, c.z]));
    let nodes = l.bodies.iter().flat_map(|b| b.nodes.iter().copied());
    for p in corners.chain(nodes) {
        for k in 0..3 {
            if p[k].is_finite() {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
    }
    if lo.iter().any(|x| !x.is_finite()) {
        return ([0.0; 3], [0.0; 3]);
    }
    (lo, hi)
}

/// How numbers are written: a fixed number of decimals.
#[derive(Clone, Copy)]
struct Rounding {
    decimals: usize,
}

impl Rounding {
    /// About 7 significant digits of `size`: a step of 10^(⌊log₁₀ size⌋ − 6), so that the
    /// rounding error is at most half a step, 5·10⁻⁷ of `size`.
    fn for_size(size: f64) -> Rounding {
        let exponent = if size.is_finite() && size > 0.0 {
            size.log10().floor()
        } else {
            0.0
        };
        // Clamped: no decimals beyond a step of 10⁻¹² (a lattice smaller than a micrometre in
        // metres is no drawing), none below 0 (a step of 1 is still within 5·10⁻⁷ of a size
        // of 10⁷ and more).
        let decimals = (6.0 - exponent).clamp(0.0, 12.0) as usize;
        Rounding { decimals }
    }

    /// `x` with `decimals` decimals, trailing zeros trimmed; `null` when not finite (a
    /// drawing shows it at 0).
    fn number(&self, x: f64) -> String {
        if !x.is_finite() {
            return "null".into();
        }
        let mut text = format!("{x:.*}", self.decimals);
        if text.contains('.') {
            let trimmed = text.trim_end_matches('0').trim_end_matches('.').len();
            text.truncate(trimmed);
        }
        if text == "-0" {
            text = "0".into();
        }
        text
    }
}

/// A vertex list with each distinct written point once.
struct Points {
    rounding: Rounding,
    index_of: HashMap<String, usize>,
    text: Vec<String>,
}

impl Points {
    fn new(rounding: Rounding) -> Points {
        Points {
            rounding,
            index_of: HashMap::new(),
            text: Vec::new(),
        }
    }

    /// The index of `p` as written (points equal after rounding share one entry).
    fn index(&mut self, p: &Vec3) -> usize {
        let text = vec3(p, &self.rounding).join(",");
        if let Some(&i) = self.index_of.get(&text) {
            return i;
        }
        let i = self.text.len();
        self.index_of.insert(text.clone(), i);
        self.text.push(text);
        i
    }
}

fn vec3(p: &Vec3, q: &Rounding) -> [String; 3] {
    [q.number(p.x), q.number(p.y), q.number(p.z)]
}

/// Appends `[a,b,…]`.
fn list(out: &mut String, items: impl Iterator<Item = String>) {
    out.push('[');
    for (k, item) in items.enumerate() {
        if k > 0 {
            out.push(',');
        }
        out.push_str(&item);
    }
    out.push(']');
}

/// A JSON string literal with `<` written `\u003c`: inside `<script>` no `</script` (nor
/// `<!--`) can then appear.
fn json_string(text: &str) -> String {
    // Serialising a &str cannot fail (serde_json errors only on non-string map keys and
    // failing writers; this one writes to a Vec).
    let quoted = serde_json::to_string(text).unwrap_or_else(|_| "\"\"".into());
    quoted.replace('<', "\\u003c")
}

/// `id` with every character but ASCII letters, digits, `-` and `_` replaced by `-` (it names
/// the element and its data block, and the script looks both up); "view3d" when empty.
fn sanitize_id(id: &str) -> String {
    let clean: String = id
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect();
    if clean.is_empty() {
        "view3d".into()
    } else {
        clean
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_keeps_seven_digits_of_the_size() {
        let q = Rounding::for_size(58.8);
        // ⌊log₁₀ 58.8⌋ = 1: a step of 10⁻⁵, five decimals.
        assert_eq!(q.decimals, 5);
        assert_eq!(q.number(13.123456789), "13.12346");
        assert_eq!(q.number(-0.000001), "0");
        assert_eq!(q.number(2.5), "2.5");
        assert_eq!(q.number(f64::NAN), "null");
        assert_eq!(Rounding::for_size(0.3).decimals, 7);
        assert_eq!(Rounding::for_size(3.0e8).decimals, 0);
    }

    #[test]
    fn ids_and_strings_cannot_break_the_markup() {
        assert_eq!(sanitize_id("a b\"<c>"), "a-b--c-");
        assert_eq!(sanitize_id(""), "view3d");
        assert_eq!(json_string("x</script>"), "\"x\\u003c/script>\"");
        assert_eq!(escape("<a & 'b'>"), "&lt;a &amp; &#39;b&#39;&gt;");
    }
}
