//! The three-view (top, front, side) drawing of a lattice, as hand-written SVG (no plotters,
//! so it exists without the `plot` feature) or as PNG through plotters (`plot` feature).
//!
//! **Sheet.** The side view (x–z) is at the top left, the top view (x–y) below it sharing its
//! x column, the front view (y–z) to the right of the side view sharing its z row (third-angle
//! arrangement). All three use one scale. Each view is a `<g data-view="top|front|side"
//! transform="matrix(a b c d e f)">` whose children are in **model coordinates**: the lattice's
//! body axes in the geometry file's length unit, written with Rust's shortest round-trip
//! formatting, so a point of the drawing is exactly a lattice corner. The transform places and
//! orients the view:
//!
//! | view | model (u, v) | drawn as |
//! |---|---|---|
//! | side | (x, z) | nose left, z down drawn downward: seen from the left wing |
//! | top | (x, y) | nose left, the right wing (+y) up: seen from above |
//! | front | (y, z) | right wing (+y) on the left, z down drawn downward: seen from ahead |
//!
//! **Elements.** Every panel as `<polygon data-panel="i" data-surface="NAME" points="...">`
//! from `Panel::corners` projected on the view's plane (a control's panels shaded: those with
//! a nonzero control effect), hinge lines dashed (through the hinge points of the sections
//! carrying the control), per control and per lattice surface an arrow at the trailing-edge
//! midpoint of its middle strip showing which way the trailing edge moves for a positive
//! deflection — `rotation × (TE − hinge)` of that strip's last panel (`ControlEffect::rotation`
//! is gain × signed hinge axis, so the sign of duplicate and the gain are in it) — marked
//! `data-control="NAME" data-te-motion="down|up|left|right"` (down/up along body z; left/right:
//! toward the aircraft's left (−y) or right (+y) wing), in the side view when the motion has a
//! z component of at least a fifth of its size, and in the front view always (its larger
//! component); for a leading-edge control (negative x_hinge) the arrow is at the leading edge,
//! which is the edge that moves. Bodies as their envelope (top and side) and a circle of the
//! largest radius (front); the reference point and CG markers (`data-marker="reference|cg"`);
//! the overall dimensions, a title and a legend as text on the sheet. Strokes do not scale with
//! the transform (`vector-effect="non-scaling-stroke"`).

use std::fmt::Write as _;
use std::path::Path;

use crate::error::{Error, Result};
use crate::files;
use crate::geometry::Geometry;
use crate::geometry::lattice::{Lattice, Vec3};
use crate::report::markup::escape;

/// Which view.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViewKind {
    /// x–y, seen from above.
    Top,
    /// y–z, seen from ahead.
    Front,
    /// x–z, seen from the left.
    Side,
}

impl ViewKind {
    /// The name written as `data-view`.
    pub fn name(self) -> &'static str {
        match self {
            ViewKind::Top => "top",
            ViewKind::Front => "front",
            ViewKind::Side => "side",
        }
    }

    /// The model point's coordinates in this view's plane (u, v).
    pub fn project(self, p: &Vec3) -> [f64; 2] {
        match self {
            ViewKind::Top => [p.x, p.y],
            ViewKind::Front => [p.y, p.z],
            ViewKind::Side => [p.x, p.z],
        }
    }
}

/// What a polygon of a view is.
#[derive(Debug, Clone, PartialEq)]
enum Shape {
    /// A panel: its index, lattice surface name, whether a control moves it.
    Panel {
        index: usize,
        surface: String,
        control: bool,
    },
    /// A body outline.
    Body(String),
}

/// One drawn element, in model coordinates of its view.
#[derive(Debug, Clone, PartialEq)]
enum Item {
    Polygon {
        shape: Shape,
        points: Vec<[f64; 2]>,
    },
    Hinge {
        control: String,
        surface: String,
        points: Vec<[f64; 2]>,
    },
    Arrow {
        control: String,
        surface: String,
        motion: &'static str,
        from: [f64; 2],
        to: [f64; 2],
        head: [[f64; 2]; 3],
    },
    Circle {
        body: String,
        centre: [f64; 2],
        radius: f64,
    },
    Marker {
        kind: &'static str,
        centre: [f64; 2],
        radius: f64,
    },
}

/// One view: its kind, the affine map model (u, v) → sheet, its items.
#[derive(Debug, Clone, PartialEq)]
struct View {
    kind: ViewKind,
    /// SVG matrix (a, b, c, d, e, f): X = a u + c v + e, Y = b u + d v + f.
    matrix: [f64; 6],
    items: Vec<Item>,
}

/// A text on the sheet (sheet coordinates, pixels).
#[derive(Debug, Clone, PartialEq)]
struct Label {
    x: f64,
    y: f64,
    size: f64,
    text: String,
}

/// A legend entry: a swatch and its text.
#[derive(Debug, Clone, PartialEq)]
struct LegendEntry {
    swatch: Swatch,
    text: &'static str,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Swatch {
    Panel,
    Control,
    Hinge,
    Arrow,
    Body,
    Reference,
    Cg,
}

/// What to draw beside the lattice.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ThreeViewOptions {
    /// Title (default: the geometry's name).
    pub title: Option<String>,
    /// The CG, body axes, file units (from a mass file).
    pub cg: Option<[f64; 3]>,
    /// The length unit named in the dimensions (default "file units").
    pub unit: Option<String>,
}

/// The three-view drawing of a geometry's lattice.
#[derive(Debug, Clone, PartialEq)]
pub struct ThreeView {
    width: f64,
    height: f64,
    views: Vec<View>,
    labels: Vec<Label>,
    legend: Vec<LegendEntry>,
    legend_at: [f64; 2],
}

const PANEL_FILL: [u8; 3] = [198, 219, 239];
const CONTROL_FILL: [u8; 3] = [253, 174, 107];
const BODY_FILL: [u8; 3] = [220, 220, 220];
const STROKE: [u8; 3] = [60, 60, 60];
const HINGE: [u8; 3] = [178, 24, 43];
const ARROW: [u8; 3] = [33, 102, 172];
const REFERENCE: [u8; 3] = [0, 0, 0];
const CG: [u8; 3] = [0, 136, 55];

/// Sheet width, pixels.
const SHEET_WIDTH: f64 = 1200.0;
/// Largest drawing height, pixels.
const MAX_DRAWING_HEIGHT: f64 = 1000.0;
const MARGIN: f64 = 50.0;
const GAP: f64 = 60.0;
const TITLE_HEIGHT: f64 = 50.0;
const LEGEND_HEIGHT: f64 = 90.0;

/// Model-space bounding box of points.
#[derive(Debug, Clone, Copy)]
struct Bounds {
    min: [f64; 3],
    max: [f64; 3],
}

impl Bounds {
    fn new() -> Bounds {
        Bounds {
            min: [f64::INFINITY; 3],
            max: [f64::NEG_INFINITY; 3],
        }
    }

    fn add(&mut self, p: [f64; 3], pad: f64) {
        for (k, v) in p.iter().enumerate() {
            self.min[k] = self.min[k].min(v - pad);
            self.max[k] = self.max[k].max(v + pad);
        }
    }

    fn extent(&self, k: usize) -> f64 {
        self.max[k] - self.min[k]
    }
}

impl ThreeView {
    /// The three-view of `lattice` (built from `geometry`, whose sections give the hinge
    /// lines and whose reference point is marked).
    pub fn new(
        geometry: &Geometry,
        lattice: &Lattice,
        options: &ThreeViewOptions,
    ) -> Result<ThreeView> {
        if lattice.panels.is_empty() {
            return Err(Error::InvalidInput(format!(
                "geometry '{}': no panels to draw",
                geometry.name
            )));
        }
        let bounds = model_bounds(geometry, lattice, options);
        let size = (0..3).map(|k| bounds.extent(k)).fold(0.0, f64::max);
        // A flat (or thin) geometry still gets a visible band in each view.
        let ext = |k: usize| bounds.extent(k).max(0.05 * size);
        let (lx, ly, lz) = (ext(0), ext(1), ext(2));
        let mid = |k: usize| 0.5 * (bounds.min[k] + bounds.max[k]);
        let (x_max, y_max, z_min) = (mid(0) + 0.5 * lx, mid(1) + 0.5 * ly, mid(2) - 0.5 * lz);
        let s = ((SHEET_WIDTH - 2.0 * MARGIN - GAP) / (lx + ly))
            .min((MAX_DRAWING_HEIGHT - GAP) / (lz + ly));
        let left = MARGIN;
        let top = TITLE_HEIGHT + MARGIN;
        // Side: X = −s x + e, Y = s z + f.
        let e_x = left + s * x_max;
        let f_z = top - s * z_min;
        let top_view_top = top + s * lz + GAP;
        let f_y = top_view_top + s * y_max;
        let e_y = left + s * lx + GAP + s * y_max;
        let mut views = vec![
            View {
                kind: ViewKind::Side,
                matrix: [-s, 0.0, 0.0, s, e_x, f_z],
                items: Vec::new(),
            },
            View {
                kind: ViewKind::Top,
                matrix: [-s, 0.0, 0.0, -s, e_x, f_y],
                items: Vec::new(),
            },
            View {
                kind: ViewKind::Front,
                matrix: [-s, 0.0, 0.0, s, e_y, f_z],
                items: Vec::new(),
            },
        ];
        let marker = 0.012 * size;
        let arrow = 0.06 * size;
        for view in &mut views {
            add_bodies(view, lattice);
            add_panels(view, lattice);
            add_hinges(view, geometry, lattice);
            add_arrows(view, lattice, arrow);
            add_markers(view, geometry.reference.point, options.cg, marker);
        }
        let drawing_bottom = top_view_top + s * ly;
        let width = SHEET_WIDTH;
        let height = drawing_bottom + MARGIN + LEGEND_HEIGHT;
        let unit = options.unit.as_deref().unwrap_or("file units");
        let title = options
            .title
            .clone()
            .unwrap_or_else(|| format!("{} — three-view", geometry.name));
        let real = lattice_bounds(lattice);
        let labels = vec![
            Label {
                x: MARGIN,
                y: 32.0,
                // A long AVL title gets a smaller font (DejaVu Sans is about 0.55 em a glyph).
                size: (22.0f64).min((width - 2.0 * MARGIN) / (0.55 * title.chars().count() as f64)),
                text: title,
            },
            Label {
                x: left,
                y: top - 12.0,
                size: 14.0,
                text: "Side (x–z): nose left, z down drawn down, seen from the left".into(),
            },
            Label {
                x: left,
                y: top_view_top - 12.0,
                size: 14.0,
                text: "Top (x–y): nose left, right wing up, seen from above".into(),
            },
            Label {
                x: left + s * lx + GAP,
                y: top - 12.0,
                size: 14.0,
                text: "Front (y–z): right wing on the left, seen from ahead".into(),
            },
            Label {
                x: left + s * lx + GAP,
                y: top_view_top + 20.0,
                size: 14.0,
                text: format!(
                    "span {} · length {} · height {} ({unit})",
                    dimension(real.extent(1)),
                    dimension(real.extent(0)),
                    dimension(real.extent(2))
                ),
            },
            Label {
                x: left + s * lx + GAP,
                y: top_view_top + 42.0,
                size: 12.0,
                text: format!(
                    "{} panels; arrows: trailing-edge motion for +δ",
                    lattice.panels.len()
                ),
            },
        ];
        let mut legend = vec![
            LegendEntry {
                swatch: Swatch::Panel,
                text: "lifting-surface panel",
            },
            LegendEntry {
                swatch: Swatch::Control,
                text: "control surface",
            },
            LegendEntry {
                swatch: Swatch::Hinge,
                text: "hinge line",
            },
            LegendEntry {
                swatch: Swatch::Arrow,
                text: "edge motion for +δ",
            },
            LegendEntry {
                swatch: Swatch::Reference,
                text: "moment reference point",
            },
        ];
        if !lattice.bodies.is_empty() {
            legend.push(LegendEntry {
                swatch: Swatch::Body,
                text: "body",
            });
        }
        if options.cg.is_some() {
            legend.push(LegendEntry {
                swatch: Swatch::Cg,
                text: "CG",
            });
        }
        Ok(ThreeView {
            width,
            height,
            views,
            labels,
            legend,
            legend_at: [MARGIN, drawing_bottom + MARGIN],
        })
    }

    /// The drawing as SVG text.
    pub fn to_svg(&self) -> String {
        let mut out = String::new();
        let (w, h) = (self.width, self.height);
        // Writing to a String cannot fail: the results of write! are ignored below.
        let _ = writeln!(
            out,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"DejaVu Sans, sans-serif\">"
        );
        let _ = writeln!(out, "<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>");
        for view in &self.views {
            svg_view(&mut out, view);
        }
        for l in &self.labels {
            let _ = writeln!(
                out,
                "<text x=\"{}\" y=\"{}\" font-size=\"{}\">{}</text>",
                l.x,
                l.y,
                l.size,
                escape(&l.text)
            );
        }
        svg_legend(&mut out, &self.legend, self.legend_at);
        out.push_str("</svg>\n");
        out
    }

    /// Writes the drawing: `.svg` or (with the `plot` feature) `.png` by the extension, any
    /// case; atomically, and never over one of `inputs` ([`files::write_by_path`]).
    pub fn save_unless_input(&self, path: &Path, inputs: &[&Path]) -> Result<()> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("svg") => files::write_text(path, inputs, &self.to_svg()),
            #[cfg(feature = "plot")]
            Some("png") => files::write_by_path(path, inputs, |temp| png::draw(self, temp, path)),
            #[cfg(not(feature = "plot"))]
            Some("png") => Err(Error::InvalidInput(format!(
                "plot file '{}': PNG needs dynstab built with the `plot` feature; write .svg",
                path.display()
            ))),
            _ => Err(Error::InvalidInput(format!(
                "plot file '{}' must end in .svg or .png",
                path.display()
            ))),
        }
    }
}

/// A dimension for the sheet, 4 significant figures.
fn dimension(v: f64) -> String {
    crate::report::figure::short_number(v, 4)
}

/// Bounds of the panel corners and body envelopes.
fn lattice_bounds(lattice: &Lattice) -> Bounds {
    let mut b = Bounds::new();
    for p in &lattice.panels {
        for c in &p.corners {
            b.add([c.x, c.y, c.z], 0.0);
        }
    }
    for body in &lattice.bodies {
        for (n, r) in body.nodes.iter().zip(&body.radii) {
            b.add(*n, *r);
        }
    }
    b
}

/// Bounds of everything drawn (the markers too).
fn model_bounds(geometry: &Geometry, lattice: &Lattice, options: &ThreeViewOptions) -> Bounds {
    let mut b = lattice_bounds(lattice);
    b.add(geometry.reference.point, 0.0);
    if let Some(cg) = options.cg {
        b.add(cg, 0.0);
    }
    b
}

fn add_panels(view: &mut View, lattice: &Lattice) {
    for ls in &lattice.surfaces {
        for strip in &lattice.strips[ls.first_strip..ls.first_strip + ls.n_strips] {
            for i in strip.first_panel..strip.first_panel + strip.n_panels {
                let p = &lattice.panels[i];
                view.items.push(Item::Polygon {
                    shape: Shape::Panel {
                        index: i,
                        surface: ls.name.clone(),
                        control: p.controls.iter().any(|c| c.rotation.norm() > 0.0),
                    },
                    points: p.corners.iter().map(|c| view.kind.project(c)).collect(),
                });
            }
        }
    }
}

fn add_bodies(view: &mut View, lattice: &Lattice) {
    for body in &lattice.bodies {
        let nodes: Vec<Vec3> = body.nodes.iter().map(|n| Vec3::from(*n)).collect();
        match view.kind {
            ViewKind::Front => {
                let (k, r) = body
                    .radii
                    .iter()
                    .enumerate()
                    .fold(
                        (0, 0.0),
                        |acc, (k, &r)| if r > acc.1 { (k, r) } else { acc },
                    );
                if let Some(n) = nodes.get(k) {
                    view.items.push(Item::Circle {
                        body: body.name.clone(),
                        centre: view.kind.project(n),
                        radius: r,
                    });
                }
            }
            ViewKind::Top | ViewKind::Side => {
                let mut upper = Vec::new();
                let mut lower = Vec::new();
                for (n, r) in nodes.iter().zip(&body.radii) {
                    let [u, v] = view.kind.project(n);
                    upper.push([u, v + r]);
                    lower.push([u, v - r]);
                }
                lower.reverse();
                upper.extend(lower);
                view.items.push(Item::Polygon {
                    shape: Shape::Body(body.name.clone()),
                    points: upper,
                });
            }
        }
    }
}

/// Hinge lines through the hinge points of consecutive sections carrying each control, on the
/// real surface and its YDUPLICATE image.
fn add_hinges(view: &mut View, geometry: &Geometry, lattice: &Lattice) {
    let mut k = 0;
    for s in &geometry.surfaces {
        let mut names: Vec<&str> = Vec::new();
        for sec in &s.sections {
            for c in &sec.controls {
                if !names.contains(&c.name.as_str()) {
                    names.push(&c.name);
                }
            }
        }
        let copies: Vec<Option<f64>> = match s.mirror_y {
            Some(y0) => vec![None, Some(y0)],
            None => vec![None],
        };
        for (j, mirror) in copies.iter().enumerate() {
            let surface = lattice
                .surfaces
                .get(k + j)
                .map_or_else(|| s.name.clone(), |l| l.name.clone());
            for name in &names {
                for run in hinge_runs(s, name) {
                    let points = run
                        .iter()
                        .map(|p| {
                            let y = mirror.map_or(p[1], |y0| 2.0 * y0 - p[1]);
                            view.kind.project(&Vec3::new(p[0], y, p[2]))
                        })
                        .collect();
                    view.items.push(Item::Hinge {
                        control: name.to_string(),
                        surface: surface.clone(),
                        points,
                    });
                }
            }
        }
        k += copies.len();
    }
}

/// The hinge points of each run of consecutive sections carrying control `name`.
fn hinge_runs(s: &crate::geometry::Surface, name: &str) -> Vec<Vec<[f64; 3]>> {
    let mut runs: Vec<Vec<[f64; 3]>> = Vec::new();
    let mut current: Vec<[f64; 3]> = Vec::new();
    for sec in &s.sections {
        match sec.controls.iter().find(|c| c.name == name) {
            Some(c) => {
                let [x, y, z] = sec.leading_edge;
                current.push([x - c.x_hinge.abs() * sec.chord, y, z]);
            }
            None => {
                if current.len() >= 2 {
                    runs.push(std::mem::take(&mut current));
                }
                current.clear();
            }
        }
    }
    if current.len() >= 2 {
        runs.push(current);
    }
    runs
}

/// The moving edge's motion for +δ of each control on each lattice surface, at the middle
/// strip it moves: (control index, surface name, edge midpoint, motion vector).
fn edge_motions(lattice: &Lattice) -> Vec<(usize, String, Vec3, Vec3)> {
    let mut out = Vec::new();
    for ls in &lattice.surfaces {
        for (ci, _) in lattice.controls.iter().enumerate() {
            let strips: Vec<usize> = (ls.first_strip..ls.first_strip + ls.n_strips)
                .filter(|&j| {
                    let st = &lattice.strips[j];
                    lattice.panels[st.first_panel..st.first_panel + st.n_panels]
                        .iter()
                        .any(|p| p.controls.iter().any(|c| c.control == ci))
                })
                .collect();
            let Some(&j) = strips.get(strips.len() / 2) else {
                continue;
            };
            let st = &lattice.strips[j];
            let panels = &lattice.panels[st.first_panel..st.first_panel + st.n_panels];
            let (Some(first), Some(last)) = (panels.first(), panels.last()) else {
                continue;
            };
            let le = (first.corners[0] + first.corners[1]) * 0.5;
            let te = (last.corners[2] + last.corners[3]) * 0.5;
            // A trailing-edge control moves the trailing edge (its last panel moves); a
            // leading-edge one the leading edge.
            let (edge, effect, lever) = match last.controls.iter().find(|c| c.control == ci) {
                Some(c) => (te, c, te - le),
                None => match first.controls.iter().find(|c| c.control == ci) {
                    Some(c) => (le, c, le - te),
                    None => continue,
                },
            };
            // The hinge lies between the two edges along the chord; the direction of
            // rotation × (edge − hinge) is that of rotation × (edge − other edge).
            let motion = effect.rotation.cross(&lever);
            if motion.norm() > 0.0 {
                out.push((ci, ls.name.clone(), edge, motion));
            }
        }
    }
    out
}

fn add_arrows(view: &mut View, lattice: &Lattice, length: f64) {
    for (ci, surface, edge, m) in edge_motions(lattice) {
        let m = m.normalize();
        let (direction, motion) = match view.kind {
            ViewKind::Side if m.z.abs() >= 0.2 => (Vec3::new(0.0, 0.0, m.z.signum()), ud(m.z)),
            ViewKind::Front if m.z.abs() >= m.y.abs() => {
                (Vec3::new(0.0, 0.0, m.z.signum()), ud(m.z))
            }
            ViewKind::Front => (
                Vec3::new(0.0, m.y.signum(), 0.0),
                if m.y > 0.0 { "right" } else { "left" },
            ),
            _ => continue,
        };
        let from = view.kind.project(&edge);
        let tip = edge + direction * length;
        let to = view.kind.project(&tip);
        let d = [to[0] - from[0], to[1] - from[1]];
        let n = [-d[1], d[0]];
        let base = [to[0] - 0.35 * d[0], to[1] - 0.35 * d[1]];
        let head = [
            to,
            [base[0] + 0.2 * n[0], base[1] + 0.2 * n[1]],
            [base[0] - 0.2 * n[0], base[1] - 0.2 * n[1]],
        ];
        view.items.push(Item::Arrow {
            control: lattice.controls[ci].clone(),
            surface,
            motion,
            from,
            to,
            head,
        });
    }
}

fn ud(z: f64) -> &'static str {
    if z > 0.0 { "down" } else { "up" }
}

fn add_markers(view: &mut View, reference: [f64; 3], cg: Option<[f64; 3]>, radius: f64) {
    view.items.push(Item::Marker {
        kind: "reference",
        centre: view.kind.project(&Vec3::from(reference)),
        radius,
    });
    if let Some(cg) = cg {
        view.items.push(Item::Marker {
            kind: "cg",
            centre: view.kind.project(&Vec3::from(cg)),
            radius: 0.8 * radius,
        });
    }
}

fn rgb(c: [u8; 3]) -> String {
    format!("rgb({},{},{})", c[0], c[1], c[2])
}

/// Model coordinates in shortest round-trip form (`{:?}`: the exact f64 back when parsed).
fn points(ps: &[[f64; 2]]) -> String {
    ps.iter()
        .map(|[u, v]| format!("{u:?},{v:?}"))
        .collect::<Vec<_>>()
        .join(" ")
}

const NON_SCALING: &str = "vector-effect=\"non-scaling-stroke\"";

fn svg_view(out: &mut String, view: &View) {
    let [a, b, c, d, e, f] = view.matrix;
    let _ = writeln!(
        out,
        "<g data-view=\"{}\" transform=\"matrix({a:?} {b:?} {c:?} {d:?} {e:?} {f:?})\">",
        view.kind.name()
    );
    for item in &view.items {
        svg_item(out, item);
    }
    out.push_str("</g>\n");
}

fn svg_item(out: &mut String, item: &Item) {
    match item {
        Item::Polygon { shape, points: ps } => match shape {
            Shape::Panel {
                index,
                surface,
                control,
            } => {
                let fill = if *control { CONTROL_FILL } else { PANEL_FILL };
                let _ = writeln!(
                    out,
                    "<polygon data-panel=\"{index}\" data-surface=\"{}\"{} points=\"{}\" fill=\"{}\" stroke=\"{}\" stroke-width=\"0.5\" {NON_SCALING}/>",
                    escape(surface),
                    if *control {
                        " data-moving=\"true\""
                    } else {
                        ""
                    },
                    points(ps),
                    rgb(fill),
                    rgb(STROKE)
                );
            }
            Shape::Body(name) => {
                let _ = writeln!(
                    out,
                    "<polygon data-body=\"{}\" points=\"{}\" fill=\"{}\" stroke=\"{}\" stroke-width=\"1\" {NON_SCALING}/>",
                    escape(name),
                    points(ps),
                    rgb(BODY_FILL),
                    rgb(STROKE)
                );
            }
        },
        Item::Hinge {
            control,
            surface,
            points: ps,
        } => {
            let _ = writeln!(
                out,
                "<polyline data-hinge=\"{}\" data-surface=\"{}\" points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\" {NON_SCALING}/>",
                escape(control),
                escape(surface),
                points(ps),
                rgb(HINGE)
            );
        }
        Item::Arrow {
            control,
            surface,
            motion,
            from,
            to,
            head,
        } => {
            let _ = writeln!(
                out,
                "<g data-control=\"{}\" data-surface=\"{}\" data-te-motion=\"{motion}\"><line x1=\"{:?}\" y1=\"{:?}\" x2=\"{:?}\" y2=\"{:?}\" stroke=\"{}\" stroke-width=\"2\" {NON_SCALING}/><polygon points=\"{}\" fill=\"{}\"/></g>",
                escape(control),
                escape(surface),
                from[0],
                from[1],
                to[0],
                to[1],
                rgb(ARROW),
                points(head),
                rgb(ARROW)
            );
        }
        Item::Circle {
            body,
            centre,
            radius,
        } => {
            let _ = writeln!(
                out,
                "<circle data-body=\"{}\" cx=\"{:?}\" cy=\"{:?}\" r=\"{radius:?}\" fill=\"{}\" stroke=\"{}\" stroke-width=\"1\" {NON_SCALING}/>",
                escape(body),
                centre[0],
                centre[1],
                rgb(BODY_FILL),
                rgb(STROKE)
            );
        }
        Item::Marker {
            kind,
            centre,
            radius,
        } => {
            let colour = if *kind == "cg" { CG } else { REFERENCE };
            let _ = writeln!(
                out,
                "<circle data-marker=\"{kind}\" cx=\"{:?}\" cy=\"{:?}\" r=\"{radius:?}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\" {NON_SCALING}/>",
                centre[0],
                centre[1],
                rgb(colour)
            );
        }
    }
}

fn svg_legend(out: &mut String, legend: &[LegendEntry], at: [f64; 2]) {
    for (i, entry) in legend.iter().enumerate() {
        let x = at[0] + 270.0 * (i % 4) as f64;
        let y = at[1] + 30.0 * (i / 4) as f64;
        let swatch = match entry.swatch {
            Swatch::Panel | Swatch::Control | Swatch::Body => format!(
                "<rect x=\"{x}\" y=\"{}\" width=\"24\" height=\"14\" fill=\"{}\" stroke=\"{}\"/>",
                y - 12.0,
                rgb(match entry.swatch {
                    Swatch::Panel => PANEL_FILL,
                    Swatch::Control => CONTROL_FILL,
                    _ => BODY_FILL,
                }),
                rgb(STROKE)
            ),
            Swatch::Hinge => format!(
                "<line x1=\"{x}\" y1=\"{0}\" x2=\"{1}\" y2=\"{0}\" stroke=\"{2}\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"/>",
                y - 5.0,
                x + 24.0,
                rgb(HINGE)
            ),
            Swatch::Arrow => format!(
                "<line x1=\"{x}\" y1=\"{0}\" x2=\"{1}\" y2=\"{0}\" stroke=\"{2}\" stroke-width=\"2\"/><polygon points=\"{3},{4} {1},{0} {3},{5}\" fill=\"{2}\"/>",
                y - 5.0,
                x + 24.0,
                rgb(ARROW),
                x + 16.0,
                y - 10.0,
                y
            ),
            Swatch::Reference | Swatch::Cg => format!(
                "<circle cx=\"{}\" cy=\"{}\" r=\"6\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>",
                x + 12.0,
                y - 5.0,
                rgb(if entry.swatch == Swatch::Cg {
                    CG
                } else {
                    REFERENCE
                })
            ),
        };
        let _ = writeln!(
            out,
            "<g data-legend=\"{}\">{swatch}<text x=\"{}\" y=\"{y}\" font-size=\"13\">{}</text></g>",
            i,
            x + 32.0,
            escape(entry.text)
        );
    }
}

/// The same primitives drawn through plotters into a PNG, with the embedded font.
#[cfg(feature = "plot")]
mod png {
    use std::path::Path;

    use plotters::prelude::*;

    use super::*;
    use crate::report::render::register_font;

    fn colour(c: [u8; 3]) -> RGBColor {
        RGBColor(c[0], c[1], c[2])
    }

    /// Sheet pixel of a model point of a view.
    fn sheet(m: &[f64; 6], p: [f64; 2]) -> (i32, i32) {
        let x = m[0] * p[0] + m[2] * p[1] + m[4];
        let y = m[1] * p[0] + m[3] * p[1] + m[5];
        (x.round() as i32, y.round() as i32)
    }

    /// Draws `view` into the PNG file `target` (errors name `path`).
    pub(super) fn draw(view: &ThreeView, target: &Path, path: &Path) -> Result<()> {
        register_font()?;
        let e = |err: String| Error::Plot(format!("{}: {err}", path.display()));
        let (w, h) = (view.width.ceil() as u32, view.height.ceil() as u32);
        let root = BitMapBackend::new(target, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
        for v in &view.views {
            for item in &v.items {
                draw_item(&root, &v.matrix, item).map_err(&e)?;
            }
        }
        for l in &view.labels {
            root.draw(&Text::new(
                l.text.clone(),
                (l.x as i32, (l.y - l.size) as i32),
                ("sans-serif", l.size).into_font().color(&BLACK),
            ))
            .map_err(|x| e(x.to_string()))?;
        }
        for (i, entry) in view.legend.iter().enumerate() {
            let x = (view.legend_at[0] + 270.0 * (i % 4) as f64) as i32;
            let y = (view.legend_at[1] + 30.0 * (i / 4) as f64) as i32;
            draw_swatch(&root, entry.swatch, x, y).map_err(&e)?;
            root.draw(&Text::new(
                entry.text,
                (x + 32, y - 13),
                ("sans-serif", 13.0).into_font().color(&BLACK),
            ))
            .map_err(|x| e(x.to_string()))?;
        }
        root.present().map_err(|x| e(x.to_string()))
    }

    type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

    fn draw_item(root: &Area<'_>, m: &[f64; 6], item: &Item) -> std::result::Result<(), String> {
        let to = |ps: &[[f64; 2]]| ps.iter().map(|p| sheet(m, *p)).collect::<Vec<_>>();
        let err = |x: DrawingAreaErrorKind<_>| x.to_string();
        match item {
            Item::Polygon { shape, points } => {
                let fill = match shape {
                    Shape::Panel { control: true, .. } => CONTROL_FILL,
                    Shape::Panel { .. } => PANEL_FILL,
                    Shape::Body(_) => BODY_FILL,
                };
                let pts = to(points);
                root.draw(&Polygon::new(pts.clone(), colour(fill).filled()))
                    .map_err(err)?;
                let mut closed = pts;
                if let Some(&p) = closed.first() {
                    closed.push(p);
                }
                root.draw(&PathElement::new(closed, colour(STROKE)))
                    .map_err(err)?;
            }
            Item::Hinge { points, .. } => {
                for pair in dashes(&to(points)) {
                    root.draw(&PathElement::new(
                        pair.to_vec(),
                        colour(HINGE).stroke_width(2),
                    ))
                    .map_err(err)?;
                }
            }
            Item::Arrow {
                from, to: t, head, ..
            } => {
                root.draw(&PathElement::new(
                    to(&[*from, *t]),
                    colour(ARROW).stroke_width(2),
                ))
                .map_err(err)?;
                root.draw(&Polygon::new(to(head), colour(ARROW).filled()))
                    .map_err(err)?;
            }
            Item::Circle { centre, radius, .. } => {
                let r = (radius * m[0].abs()).round().max(1.0) as i32;
                let c = sheet(m, *centre);
                root.draw(&Circle::new(c, r, colour(BODY_FILL).filled()))
                    .map_err(err)?;
                root.draw(&Circle::new(c, r, colour(STROKE))).map_err(err)?;
            }
            Item::Marker {
                kind,
                centre,
                radius,
            } => {
                let r = (radius * m[0].abs()).round().max(3.0) as i32;
                let c = if *kind == "cg" { CG } else { REFERENCE };
                root.draw(&Circle::new(
                    sheet(m, *centre),
                    r,
                    colour(c).stroke_width(2),
                ))
                .map_err(err)?;
            }
        }
        Ok(())
    }

    /// A polyline cut into 6-pixel dashes with 4-pixel gaps.
    fn dashes(points: &[(i32, i32)]) -> Vec<[(i32, i32); 2]> {
        let mut out = Vec::new();
        for w in points.windows(2) {
            let (a, b) = (w[0], w[1]);
            let (dx, dy) = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
            let len = dx.hypot(dy);
            let mut t = 0.0;
            while t < len {
                let t1 = (t + 6.0).min(len);
                let at = |s: f64| {
                    (
                        (f64::from(a.0) + dx * s / len).round() as i32,
                        (f64::from(a.1) + dy * s / len).round() as i32,
                    )
                };
                out.push([at(t), at(t1)]);
                t += 10.0;
            }
        }
        out
    }

    fn draw_swatch(
        root: &Area<'_>,
        swatch: Swatch,
        x: i32,
        y: i32,
    ) -> std::result::Result<(), String> {
        let err = |x: DrawingAreaErrorKind<_>| x.to_string();
        match swatch {
            Swatch::Panel | Swatch::Control | Swatch::Body => {
                let fill = match swatch {
                    Swatch::Panel => PANEL_FILL,
                    Swatch::Control => CONTROL_FILL,
                    _ => BODY_FILL,
                };
                root.draw(&Rectangle::new(
                    [(x, y - 12), (x + 24, y + 2)],
                    colour(fill).filled(),
                ))
                .map_err(err)?;
            }
            Swatch::Hinge => {
                for d in dashes(&[(x, y - 5), (x + 24, y - 5)]) {
                    root.draw(&PathElement::new(d.to_vec(), colour(HINGE).stroke_width(2)))
                        .map_err(err)?;
                }
            }
            Swatch::Arrow => {
                root.draw(&PathElement::new(
                    vec![(x, y - 5), (x + 24, y - 5)],
                    colour(ARROW).stroke_width(2),
                ))
                .map_err(err)?;
                root.draw(&Polygon::new(
                    vec![(x + 16, y - 10), (x + 24, y - 5), (x + 16, y)],
                    colour(ARROW).filled(),
                ))
                .map_err(err)?;
            }
            Swatch::Reference | Swatch::Cg => {
                let c = if swatch == Swatch::Cg { CG } else { REFERENCE };
                root.draw(&Circle::new((x + 12, y - 5), 6, colour(c).stroke_width(2)))
                    .map_err(err)?;
            }
        }
        Ok(())
    }
}
