//! `dynstab geometry`: the summary, three-view and 3-D view of a geometry — what a user looks
//! at first with a new file (docs/geometry-views.md).
//!
//! The geometry (an AVL `.avl`, a geometry TOML or a built-in name) is read, its lattice built
//! ([`Lattice::build`]) and summarised ([`GeometrySummary`]); with `mass` the mass file's mass,
//! CG and inertias join the summary and the CG is marked in the drawings. `plot` writes the
//! three-view ([`ThreeView`]: `.svg`, or `.png` with the `plot` feature), `html` the 3-D view
//! page (`report::view3d`). Every output is checked before the first is written, written
//! atomically, and never over an input.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{CommandOutput, json_value};
use crate::error::{Result, ResultExt};
use crate::files;
use crate::geometry::Lattice;
use crate::geometry::summary::{GeometrySummary, Inertias, MassData};
use crate::io::{avl, load_geometry};
use crate::report::three_view::{ThreeView, ThreeViewOptions};
use crate::report::view3d;

/// The request of `dynstab geometry GEOMETRY [--mass FILE.mass] [--plot FILE] [--html FILE]`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GeometryRequest {
    /// Geometry: an AVL `.avl` file, a dynstab geometry `.toml`, or a built-in name.
    pub geometry: String,
    /// AVL `.mass` file: its mass, CG and inertias are shown, the CG is marked.
    pub mass: Option<PathBuf>,
    /// Write the three-view here: `.svg` or `.png`.
    pub plot: Option<PathBuf>,
    /// Write the interactive 3-D view here (a self-contained HTML page).
    pub html: Option<PathBuf>,
}

impl GeometryRequest {
    /// The files the command reads (an output must never replace one of them); a built-in
    /// name is no file.
    pub fn files(&self) -> Vec<PathBuf> {
        let mut files = Vec::new();
        if crate::io::builtin_geometry::text(&self.geometry).is_none() {
            files.push(PathBuf::from(&self.geometry));
        }
        files.extend(self.mass.clone());
        files
    }

    /// The files the command writes.
    pub fn outputs(&self) -> Vec<PathBuf> {
        self.plot.iter().chain(&self.html).cloned().collect()
    }
}

/// What `dynstab geometry` gives: the summary and the files written.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeometryOutcome {
    /// The summary (what `--json` prints).
    pub summary: GeometrySummary,
    /// The files written (three-view, 3-D view), in that order.
    pub written: Vec<PathBuf>,
    /// Remarks from reading the geometry.
    pub notes: Vec<String>,
}

/// Runs `dynstab geometry`.
pub fn run(request: &GeometryRequest) -> Result<GeometryOutcome> {
    let files = request.files();
    let inputs: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
    let plots: Vec<&Path> = request.plot.iter().map(PathBuf::as_path).collect();
    let html: Vec<&Path> = request.html.iter().map(PathBuf::as_path).collect();
    files::check_destinations(&html, &plots, &inputs)?;
    let geometry = load_geometry(&request.geometry)?;
    let mass = match &request.mass {
        Some(path) => Some(mass_data(&avl::read_mass(path)?)?),
        None => None,
    };
    let lattice = Lattice::build(&geometry)
        .context_with(|| format!("building the lattice of '{}'", request.geometry))?;
    let summary = GeometrySummary::new(&geometry, &lattice, mass)?;
    // Again after reading, which recorded every file the inputs name (AFILE, BFIL).
    files::check_destinations(&html, &plots, &inputs)?;
    let cg = mass.map(|m| m.cg);
    let mut written = Vec::new();
    if let Some(path) = &request.plot {
        let options = ThreeViewOptions {
            title: Some(format!("{} — three-view", geometry.name)),
            cg,
            unit: Some(short_unit(mass.as_ref(), &geometry)),
        };
        ThreeView::new(&geometry, &lattice, &options)?.save_unless_input(path, &inputs)?;
        written.push(path.clone());
    }
    if let Some(path) = &request.html {
        let scene = view3d::Scene::new(&lattice, geometry.reference.point, cg);
        let page = view3d::page(&format!("{} — 3-D view", geometry.name), &scene);
        files::write_text(path, &inputs, &page)?;
        written.push(path.clone());
    }
    Ok(GeometryOutcome {
        summary,
        written,
        notes: geometry.notes.clone(),
    })
}

/// The length unit as the drawings name it.
fn short_unit(mass: Option<&MassData>, geometry: &crate::geometry::Geometry) -> String {
    match (mass, geometry.discretization) {
        (Some(m), _) if m.length_unit_m == 1.0 => "m".into(),
        (Some(m), _) => format!("file units of {} m", m.length_unit_m),
        (None, crate::geometry::Discretization::Dynstab) => "m".into(),
        (None, crate::geometry::Discretization::Avl) => "file units".into(),
    }
}

/// The mass file's numbers for the summary: the CG from metres back into the geometry's
/// length unit (the mass file's Lunit), the inertias as read (SI).
fn mass_data(m: &avl::MassDistribution) -> Result<MassData> {
    let unit = crate::error::require_positive("the mass file's Lunit", m.length_unit)?;
    Ok(MassData {
        mass_kg: m.properties.mass,
        cg: m.cg.map(|x| x / unit),
        inertia_kg_m2: Inertias {
            ixx: m.properties.Ixx,
            iyy: m.properties.Iyy,
            izz: m.properties.Izz,
            ixy: m.ixy,
            ixz: m.properties.Ixz,
            iyz: m.iyz,
        },
        length_unit_m: unit,
    })
}

impl CommandOutput for GeometryOutcome {
    fn json(&self) -> Result<serde_json::Value> {
        json_value(&self.summary)
    }

    fn text(&self) -> String {
        text(&self.summary)
    }

    fn notes(&self) -> Vec<String> {
        // The reference notes are part of the text (beside the reference table).
        self.notes.clone()
    }
}

/// A number for a table: 6 significant figures, no exponent for ordinary sizes.
fn num(v: f64) -> String {
    crate::report::figure::short_number(v, 6)
}

/// A point as (x, y, z); a coordinate below 10⁻¹² of the point's size is the round-off of a
/// sum that cancels (a mirrored surface's centroid y) and is shown as 0.
fn point(p: [f64; 3]) -> String {
    let size = p.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let c = |v: f64| num(if v.abs() < 1e-12 * size { 0.0 } else { v });
    format!("({}, {}, {})", c(p[0]), c(p[1]), c(p[2]))
}

/// Right-aligned columns; the first column left-aligned.
fn table(header: &[&str], rows: &[Vec<String>]) -> String {
    let n = header.len();
    let mut width: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for r in rows {
        for (k, c) in r.iter().enumerate().take(n) {
            width[k] = width[k].max(c.chars().count());
        }
    }
    let line = |cells: Vec<&str>| {
        let mut s = String::new();
        for (k, c) in cells.iter().enumerate() {
            let pad = width[k].saturating_sub(c.chars().count());
            if k == 0 {
                s.push_str(c);
                s.push_str(&" ".repeat(pad));
            } else {
                s.push_str("  ");
                s.push_str(&" ".repeat(pad));
                s.push_str(c);
            }
        }
        s.trim_end().to_string() + "\n"
    };
    let mut out = line(header.to_vec());
    for r in rows {
        out.push_str(&line(r.iter().map(String::as_str).collect()));
    }
    out
}

/// The text tables of a summary (what `dynstab geometry` prints without `--json`).
pub fn text(s: &GeometrySummary) -> String {
    let mut out = format!(
        "Geometry {} ({} lattice rules), Mach {}, CDp {}\nLengths: {}; areas: {}; angles: deg; \
         positions: {}\n\n",
        s.name, s.discretization, s.mach, s.cd_profile, s.units.length, s.units.area, s.units.axes
    );
    out.push_str("Surfaces (both halves of a YDUPLICATE surface)\n");
    let rows: Vec<Vec<String>> = s
        .surfaces
        .iter()
        .map(|x| {
            vec![
                x.name.clone(),
                if x.mirrored { "yes" } else { "no" }.into(),
                num(x.span),
                num(x.projected_span),
                num(x.area),
                num(x.planform_area),
                num(x.mac),
                num(x.aspect_ratio),
                point(x.centroid),
                x.strips.to_string(),
                x.vortices.to_string(),
            ]
        })
        .collect();
    out.push_str(&table(
        &[
            "surface",
            "mirrored",
            "span",
            "y-extent",
            "area",
            "planform",
            "MAC",
            "AR",
            "centroid (x, y, z)",
            "strips",
            "vortices",
        ],
        &rows,
    ));
    out.push_str("\nSegments (section i -> i+1, the real half)\n");
    let rows: Vec<Vec<String>> = s
        .surfaces
        .iter()
        .flat_map(|x| {
            x.segments.iter().map(|g| {
                vec![
                    x.name.clone(),
                    format!("{}-{}", g.from, g.to),
                    num(g.span),
                    num(g.root_chord),
                    num(g.tip_chord),
                    num(g.taper),
                    format!("{:.3}", g.sweep_le_deg),
                    format!("{:.3}", g.sweep_c4_deg),
                    format!("{:.3}", g.dihedral_deg),
                ]
            })
        })
        .collect();
    out.push_str(&table(
        &[
            "surface",
            "sections",
            "span",
            "root chord",
            "tip chord",
            "taper",
            "sweep LE",
            "sweep c/4",
            "dihedral",
        ],
        &rows,
    ));
    let rows: Vec<Vec<String>> = s
        .surfaces
        .iter()
        .flat_map(|x| {
            x.controls.iter().map(|c| {
                vec![
                    x.name.clone(),
                    c.name.clone(),
                    num(c.gain),
                    num(c.x_hinge),
                    num(c.sign_duplicate),
                    format!(
                        "{}-{}{}",
                        c.first_section,
                        c.last_section,
                        if c.gaps { " (gaps)" } else { "" }
                    ),
                    format!(
                        "({}, {}) to ({}, {})",
                        num(c.first_le_yz[0]),
                        num(c.first_le_yz[1]),
                        num(c.last_le_yz[0]),
                        num(c.last_le_yz[1])
                    ),
                    format!("{} to {}", point(c.hinge_start), point(c.hinge_end)),
                ]
            })
        })
        .collect();
    if !rows.is_empty() {
        out.push_str("\nControls\n");
        out.push_str(&table(
            &[
                "surface",
                "control",
                "gain",
                "x_hinge",
                "SgnDup",
                "sections",
                "LE (y, z)",
                "hinge line (x, y, z)",
            ],
            &rows,
        ));
    }
    let t = &s.totals;
    let r = &s.reference;
    out.push_str(&format!(
        "\nWhole geometry: area {}, span {} (largest developed span), centroid {}, {} strips, {} vortices\n",
        num(t.area),
        num(t.span),
        point(t.centroid),
        t.strips,
        t.vortices
    ));
    out.push_str(&format!(
        "Reference values against the main surface '{}' (the largest-area surface)\n",
        r.main_surface
    ));
    let pct = |value: f64, reference: f64| format!("{:+.2} %", 100.0 * (reference / value - 1.0));
    out.push_str(&table(
        &["", "file", "main surface", "file vs surface"],
        &[
            vec![
                "Sref / area".into(),
                num(r.sref),
                num(r.main_area),
                pct(r.main_area, r.sref),
            ],
            vec![
                "Bref / span".into(),
                num(r.bref),
                num(r.main_span),
                pct(r.main_span, r.bref),
            ],
            vec![
                "Cref / MAC".into(),
                num(r.cref),
                num(r.main_mac),
                pct(r.main_mac, r.cref),
            ],
        ],
    ));
    out.push_str(&format!("Moment reference point {}\n", point(r.point)));
    for note in &r.notes {
        out.push_str(&format!("note: {note}\n"));
    }
    if !s.bodies.is_empty() {
        out.push_str("\nBodies\n");
        let rows: Vec<Vec<String>> = s
            .bodies
            .iter()
            .map(|b| {
                vec![
                    b.name.clone(),
                    num(b.length),
                    num(b.max_radius),
                    point(b.nose),
                    point(b.tail),
                ]
            })
            .collect();
        out.push_str(&table(
            &["body", "length", "max radius", "nose", "tail"],
            &rows,
        ));
    }
    let im = &s.images;
    if im.y.is_some() || im.z.is_some() {
        out.push_str(&format!(
            "\nImage planes: y = 0: {}; z = {}: {}\n",
            im.y.as_deref().unwrap_or("none"),
            num(im.z_plane),
            im.z.as_deref().unwrap_or("none")
        ));
    }
    if let Some(m) = &s.mass {
        let i = &m.inertia_kg_m2;
        out.push_str(&format!(
            "\nMass {} kg, CG {} (Lunit {} m)\nInertias about the CG, body axes, kg m^2: Ixx {}, Iyy {}, Izz {}, Ixy {}, Ixz {}, Iyz {}\n",
            num(m.mass_kg),
            point(m.cg),
            m.length_unit_m,
            num(i.ixx),
            num(i.iyy),
            num(i.izz),
            num(i.ixy),
            num(i.ixz),
            num(i.iyz)
        ));
    }
    out
}
