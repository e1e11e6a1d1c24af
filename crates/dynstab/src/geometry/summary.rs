//! The summary of a geometry a user checks a file against (`dynstab geometry`): per surface
//! its spans, area, mean aerodynamic chord, aspect ratio, centroid and lattice size; per
//! segment (section i → i+1) its span, chords, taper, sweeps and dihedral; the controls with
//! their spanwise extent and hinge line; the whole geometry beside the file's reference values;
//! bodies, image planes and (given) the mass data.
//!
//! **Units and axes.** Lengths are in the geometry file's own length unit (the geometry is
//! kept in it: an AVL file has no unit, a geometry TOML and the built-ins are in metres),
//! areas in its square; positions in dynstab body axes (x forward, y right, z down; an AVL
//! file's X, Y, Z are −x, y, −z). Angles are in degrees with AVL's sign conventions, which do
//! not depend on the axes: sweep positive swept back, dihedral positive tip up (docs/
//! geometry-views.md defines every field).
//!
//! Definitions (per input surface as written in the file, its YDUPLICATE image included when
//! mirrored):
//! - developed span b = Σ over segments of the y–z distance between consecutive section
//!   leading edges, ×2 when mirrored (AVL's convention: the span along the surface);
//! - area S = Σ of the lattice's strip areas (both halves; what the solver integrates and AVL
//!   prints as the surface area); `planform_area` = ∫c ds exactly for the linear chord of each
//!   segment (the two agree exactly under dynstab's rules, and under AVL's with uniform
//!   spanwise spacing, where AVL's strip chord is the mid-strip chord);
//! - MAC = (1/S) ∫c² ds with both integrals exact for a linear chord per segment:
//!   ∫c² ds = L (c₀² + c₀c₁ + c₁²)/3 and ∫c ds = L (c₀ + c₁)/2 for a segment of y–z length L;
//! - aspect ratio b²/S (S the lattice area);
//! - centroid: the area centroid of the panels' outlines (`Panel::corners`).

use serde::{Deserialize, Serialize};

use super::lattice::{Lattice, Panel, Vec3};
use super::{Discretization, Geometry, ImagePlane, Section, Surface};
use crate::{Error, Result};

/// Mass data of a mass file, as plain numbers (the command reads the file; `geometry` reads no
/// files).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MassData {
    /// Total mass, kg.
    pub mass_kg: f64,
    /// Centre of gravity, body axes, in the geometry's length unit.
    pub cg: [f64; 3],
    /// Inertias about the CG, body axes, kg·m² (Ixz = ∫xz dm, Etkin's sign).
    pub inertia_kg_m2: Inertias,
    /// Metres per geometry length unit (the mass file's Lunit).
    pub length_unit_m: f64,
}

/// Moments and products of inertia about the CG, body axes, kg·m².
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Inertias {
    /// Roll inertia.
    pub ixx: f64,
    /// Pitch inertia.
    pub iyy: f64,
    /// Yaw inertia.
    pub izz: f64,
    /// ∫xy dm.
    pub ixy: f64,
    /// ∫xz dm.
    pub ixz: f64,
    /// ∫yz dm.
    pub iyz: f64,
}

/// The units of every value of a [`GeometrySummary`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryUnits {
    /// Length unit of every length and position.
    pub length: String,
    /// Unit of every area.
    pub area: String,
    /// Unit of every angle (fields ending `_deg`).
    pub angles: String,
    /// The axes of every position.
    pub axes: String,
}

/// One segment of a surface: from section `from` to section `from + 1` (numbered from 1 as the
/// file's SECTIONs), the real half.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SegmentSummary {
    /// Number of the segment's first section (from 1).
    pub from: usize,
    /// Number of its second section.
    pub to: usize,
    /// y–z distance between the two leading edges.
    pub span: f64,
    /// Chord at the first section.
    pub root_chord: f64,
    /// Chord at the second section.
    pub tip_chord: f64,
    /// tip_chord / root_chord.
    pub taper: f64,
    /// Leading-edge sweep atan2(ΔX, span), ΔX aft (AVL's X); positive swept back.
    pub sweep_le_deg: f64,
    /// Quarter-chord sweep atan2(ΔX + (c₁ − c₀)/4, span).
    pub sweep_c4_deg: f64,
    /// Dihedral atan2(ΔZ, ΔY) in AVL's axes (Z up): positive tip up for a segment toward +y;
    /// 90° for a fin standing up.
    pub dihedral_deg: f64,
}

/// A control as a surface carries it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControlSummary {
    /// Control name.
    pub name: String,
    /// Gain (at its first section).
    pub gain: f64,
    /// Hinge chord fraction (at its first section; negative: a leading-edge control).
    pub x_hinge: f64,
    /// Sign of the deflection on the YDUPLICATE image (AVL's SgnDup).
    pub sign_duplicate: f64,
    /// Explicit hinge vector (AVL's XYZhvec, body axes), `None` for along the hinge line.
    pub hinge_vector: Option<[f64; 3]>,
    /// First section carrying it (from 1).
    pub first_section: usize,
    /// Last section carrying it.
    pub last_section: usize,
    /// Leading-edge (y, z) of the first section.
    pub first_le_yz: [f64; 2],
    /// Leading-edge (y, z) of the last section.
    pub last_le_yz: [f64; 2],
    /// Hinge point at the first section: leading edge + |x_hinge| · chord aft.
    pub hinge_start: [f64; 3],
    /// Hinge point at the last section.
    pub hinge_end: [f64; 3],
    /// Sections carrying it that are not consecutive (the control then acts on several
    /// separate pieces between the first and the last).
    pub gaps: bool,
}

/// One input surface (as written in the file), its YDUPLICATE image counted when mirrored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurfaceSummary {
    /// Name in the file.
    pub name: String,
    /// Mirrored by YDUPLICATE.
    pub mirrored: bool,
    /// The YDUPLICATE plane y, if mirrored.
    pub mirror_y: Option<f64>,
    /// Developed span: Σ segment y–z lengths, ×2 when mirrored.
    pub span: f64,
    /// Projected span: extent in y of the surface (both halves).
    pub projected_span: f64,
    /// Area: Σ of the lattice's strip areas, both halves.
    pub area: f64,
    /// Planform area ∫c ds, exact for linear chords, both halves.
    pub planform_area: f64,
    /// Mean aerodynamic chord (1/S)∫c² ds, exact for linear chords.
    pub mac: f64,
    /// Aspect ratio span² / area.
    pub aspect_ratio: f64,
    /// Area centroid of the panels (both halves).
    pub centroid: [f64; 3],
    /// Lattice strips (both halves).
    pub strips: usize,
    /// Lattice vortices (both halves).
    pub vortices: usize,
    /// Segments of the real half.
    pub segments: Vec<SegmentSummary>,
    /// Controls in order of first appearance.
    pub controls: Vec<ControlSummary>,
}

/// A slender body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BodySummary {
    /// Name.
    pub name: String,
    /// Distance from the first to the last node of its line.
    pub length: f64,
    /// Largest radius.
    pub max_radius: f64,
    /// First node of the line (the nose).
    pub nose: [f64; 3],
    /// Last node (the tail).
    pub tail: [f64; 3],
}

/// The image planes of the flow.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImagesSummary {
    /// Image in y = 0: "wall", "free surface" or `None`.
    pub y: Option<String>,
    /// Image in z = z_plane.
    pub z: Option<String>,
    /// Body z of the z plane.
    pub z_plane: f64,
}

/// The whole geometry's totals.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TotalsSummary {
    /// Σ of the surfaces' areas.
    pub area: f64,
    /// The largest developed span of any surface.
    pub span: f64,
    /// Area-weighted centroid of all surfaces.
    pub centroid: [f64; 3],
    /// Lattice strips.
    pub strips: usize,
    /// Lattice vortices.
    pub vortices: usize,
}

/// The main surface's values beside the file's reference values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReferenceComparison {
    /// The surface compared: the largest-area surface.
    pub main_surface: String,
    /// Its area.
    pub main_area: f64,
    /// Its developed span.
    pub main_span: f64,
    /// Its MAC.
    pub main_mac: f64,
    /// The file's Sref.
    pub sref: f64,
    /// The file's Bref.
    pub bref: f64,
    /// The file's Cref.
    pub cref: f64,
    /// The moment reference point (Xref, Yref, Zref in body axes).
    pub point: [f64; 3],
    /// One line for each of S, b, c that differs from the reference by more than 5 %.
    pub notes: Vec<String>,
}

/// The summary of a geometry ([module documentation](self)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GeometrySummary {
    /// Geometry name (AVL title).
    pub name: String,
    /// Units and axes of every value.
    pub units: SummaryUnits,
    /// The lattice rules of the file ("avl" or "dynstab").
    pub discretization: String,
    /// Default Mach number.
    pub mach: f64,
    /// Profile drag CDp.
    pub cd_profile: f64,
    /// Per input surface.
    pub surfaces: Vec<SurfaceSummary>,
    /// Whole geometry.
    pub totals: TotalsSummary,
    /// Main surface against the reference values.
    pub reference: ReferenceComparison,
    /// Slender bodies.
    pub bodies: Vec<BodySummary>,
    /// Image planes.
    pub images: ImagesSummary,
    /// Mass data, when given.
    pub mass: Option<MassData>,
}

/// Relative difference above which a reference value is noted.
const REFERENCE_TOLERANCE: f64 = 0.05;

impl GeometrySummary {
    /// The summary of `geometry` with its `lattice` (`Lattice::build(geometry)`), and the
    /// mass data when given. An error if the lattice is not the geometry's.
    pub fn new(
        geometry: &Geometry,
        lattice: &Lattice,
        mass: Option<MassData>,
    ) -> Result<GeometrySummary> {
        let groups = lattice_groups(geometry, lattice)?;
        let surfaces: Vec<SurfaceSummary> = geometry
            .surfaces
            .iter()
            .zip(&groups)
            .map(|(s, g)| surface_summary(s, lattice, g))
            .collect();
        let totals = totals(&surfaces);
        let reference = compare_reference(geometry, &surfaces)?;
        Ok(GeometrySummary {
            name: geometry.name.clone(),
            units: units(geometry, mass.as_ref()),
            discretization: match geometry.discretization {
                Discretization::Avl => "avl".into(),
                Discretization::Dynstab => "dynstab".into(),
            },
            mach: geometry.mach,
            cd_profile: geometry.cd_profile,
            surfaces,
            totals,
            reference,
            bodies: geometry.bodies.iter().map(body_summary).collect(),
            images: images(geometry),
            mass,
        })
    }
}

fn units(geometry: &Geometry, mass: Option<&MassData>) -> SummaryUnits {
    let length = match (mass, geometry.discretization) {
        (Some(m), _) => format!(
            "the geometry file's length unit (Lunit = {} m, from the mass file)",
            m.length_unit_m
        ),
        (None, Discretization::Avl) => {
            "the AVL file's length unit (AVL files carry none; give --mass FILE.mass for its Lunit)"
                .into()
        }
        (None, Discretization::Dynstab) => "m (geometry TOML)".into(),
    };
    SummaryUnits {
        area: "the square of the length unit".into(),
        length,
        angles: "deg".into(),
        axes: "body axes: x forward, y right, z down (an AVL file's X, Y, Z are -x, y, -z)".into(),
    }
}

/// The lattice surfaces of each input surface (one, two when mirrored), in the order
/// `Lattice::build` adds them.
fn lattice_groups(geometry: &Geometry, lattice: &Lattice) -> Result<Vec<Vec<usize>>> {
    let mut next = 0;
    let mut groups = Vec::with_capacity(geometry.surfaces.len());
    for s in &geometry.surfaces {
        let n = if s.mirror_y.is_some() { 2 } else { 1 };
        groups.push((next..next + n).collect());
        next += n;
    }
    if next != lattice.surfaces.len() {
        return Err(Error::InvalidInput(format!(
            "geometry '{}': the lattice has {} surfaces, the geometry makes {next}: not its lattice",
            geometry.name,
            lattice.surfaces.len()
        )));
    }
    Ok(groups)
}

/// y–z distance between two sections' leading edges.
fn yz_length(a: &Section, b: &Section) -> f64 {
    let (dy, dz) = (
        b.leading_edge[1] - a.leading_edge[1],
        b.leading_edge[2] - a.leading_edge[2],
    );
    dy.hypot(dz)
}

fn segment_summary(k: usize, a: &Section, b: &Section) -> SegmentSummary {
    let span = yz_length(a, b);
    // AVL axes: X = −x (aft), Z = −z (up).
    let dx_aft = -(b.leading_edge[0] - a.leading_edge[0]);
    let dy = b.leading_edge[1] - a.leading_edge[1];
    let dz_up = -(b.leading_edge[2] - a.leading_edge[2]);
    SegmentSummary {
        from: k + 1,
        to: k + 2,
        span,
        root_chord: a.chord,
        tip_chord: b.chord,
        taper: b.chord / a.chord,
        sweep_le_deg: dx_aft.atan2(span).to_degrees(),
        sweep_c4_deg: (dx_aft + 0.25 * (b.chord - a.chord))
            .atan2(span)
            .to_degrees(),
        dihedral_deg: dz_up.atan2(dy).to_degrees(),
    }
}

/// ∫c ds and ∫c² ds over the real half, exact for linear chords.
fn chord_integrals(s: &Surface) -> (f64, f64) {
    s.sections.windows(2).fold((0.0, 0.0), |(i1, i2), w| {
        let (l, c0, c1) = (yz_length(&w[0], &w[1]), w[0].chord, w[1].chord);
        (
            i1 + l * 0.5 * (c0 + c1),
            i2 + l * (c0 * c0 + c0 * c1 + c1 * c1) / 3.0,
        )
    })
}

/// Area and first moments of a panel's outline (a planar quadrilateral: two triangles).
fn quad_moments(p: &Panel) -> (f64, Vec3) {
    let [c0, c1, c2, c3] = p.corners;
    let tri = |a: Vec3, b: Vec3, c: Vec3| {
        let area = 0.5 * (b - a).cross(&(c - a)).norm();
        (area, (a + b + c) * (area / 3.0))
    };
    let (a1, m1) = tri(c0, c1, c2);
    let (a2, m2) = tri(c0, c2, c3);
    (a1 + a2, m1 + m2)
}

/// The area centroid of the panels of the lattice surfaces `group`.
fn centroid(lattice: &Lattice, group: &[usize]) -> [f64; 3] {
    let (mut area, mut moment) = (0.0, Vec3::zeros());
    for &k in group {
        let ls = &lattice.surfaces[k];
        for strip in &lattice.strips[ls.first_strip..ls.first_strip + ls.n_strips] {
            for p in &lattice.panels[strip.first_panel..strip.first_panel + strip.n_panels] {
                let (a, m) = quad_moments(p);
                area += a;
                moment += m;
            }
        }
    }
    let c = if area > 0.0 { moment / area } else { moment };
    [c.x, c.y, c.z]
}

fn surface_summary(s: &Surface, lattice: &Lattice, group: &[usize]) -> SurfaceSummary {
    let copies = if s.mirror_y.is_some() { 2.0 } else { 1.0 };
    let segments: Vec<SegmentSummary> = s
        .sections
        .windows(2)
        .enumerate()
        .map(|(k, w)| segment_summary(k, &w[0], &w[1]))
        .collect();
    let span = copies * segments.iter().map(|g| g.span).sum::<f64>();
    let (int_c, int_c2) = chord_integrals(s);
    let mut ys: Vec<f64> = s.sections.iter().map(|x| x.leading_edge[1]).collect();
    if let Some(y0) = s.mirror_y {
        let images: Vec<f64> = ys.iter().map(|y| 2.0 * y0 - y).collect();
        ys.extend(images);
    }
    let projected_span = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - ys.iter().copied().fold(f64::INFINITY, f64::min);
    let (mut area, mut strips, mut vortices) = (0.0, 0, 0);
    for &k in group {
        let ls = &lattice.surfaces[k];
        for strip in &lattice.strips[ls.first_strip..ls.first_strip + ls.n_strips] {
            area += strip.area;
            vortices += strip.n_panels;
        }
        strips += ls.n_strips;
    }
    SurfaceSummary {
        name: s.name.clone(),
        mirrored: s.mirror_y.is_some(),
        mirror_y: s.mirror_y,
        span,
        projected_span,
        area,
        planform_area: copies * int_c,
        mac: int_c2 / int_c,
        aspect_ratio: span * span / area,
        centroid: centroid(lattice, group),
        strips,
        vortices,
        segments,
        controls: controls(s),
    }
}

/// The hinge point of a control on a section: leading edge + |x_hinge| · chord aft.
fn hinge_point(s: &Section, x_hinge: f64) -> [f64; 3] {
    let [x, y, z] = s.leading_edge;
    [x - x_hinge.abs() * s.chord, y, z]
}

fn controls(s: &Surface) -> Vec<ControlSummary> {
    let mut names: Vec<&str> = Vec::new();
    for sec in &s.sections {
        for c in &sec.controls {
            if !names.contains(&c.name.as_str()) {
                names.push(&c.name);
            }
        }
    }
    names
        .into_iter()
        .filter_map(|name| {
            let carrying: Vec<usize> = (0..s.sections.len())
                .filter(|&k| s.sections[k].controls.iter().any(|c| c.name == name))
                .collect();
            let (&first, &last) = (carrying.first()?, carrying.last()?);
            let def = |k: usize| s.sections[k].controls.iter().find(|c| c.name == name);
            let (d0, d1) = (def(first)?, def(last)?);
            let le_yz = |k: usize| [s.sections[k].leading_edge[1], s.sections[k].leading_edge[2]];
            Some(ControlSummary {
                name: name.to_string(),
                gain: d0.gain,
                x_hinge: d0.x_hinge,
                sign_duplicate: d0.sign_duplicate,
                hinge_vector: d0.hinge_axis,
                first_section: first + 1,
                last_section: last + 1,
                first_le_yz: le_yz(first),
                last_le_yz: le_yz(last),
                hinge_start: hinge_point(&s.sections[first], d0.x_hinge),
                hinge_end: hinge_point(&s.sections[last], d1.x_hinge),
                gaps: carrying.len() != last - first + 1,
            })
        })
        .collect()
}

fn totals(surfaces: &[SurfaceSummary]) -> TotalsSummary {
    let area: f64 = surfaces.iter().map(|s| s.area).sum();
    let mut c = [0.0; 3];
    for s in surfaces {
        for (ci, si) in c.iter_mut().zip(s.centroid) {
            *ci += s.area * si;
        }
    }
    if area > 0.0 {
        c = c.map(|v| v / area);
    }
    TotalsSummary {
        area,
        span: surfaces.iter().map(|s| s.span).fold(0.0, f64::max),
        centroid: c,
        strips: surfaces.iter().map(|s| s.strips).sum(),
        vortices: surfaces.iter().map(|s| s.vortices).sum(),
    }
}

fn compare_reference(
    geometry: &Geometry,
    surfaces: &[SurfaceSummary],
) -> Result<ReferenceComparison> {
    let main = surfaces
        .iter()
        .max_by(|a, b| a.area.total_cmp(&b.area))
        .ok_or_else(|| {
            Error::InvalidInput(format!("geometry '{}' has no surfaces", geometry.name))
        })?;
    let r = &geometry.reference;
    let mut notes = Vec::new();
    for (what, file_name, value, reference) in [
        ("area", "Sref", main.area, r.area),
        ("span", "Bref", main.span, r.span),
        ("MAC", "Cref", main.mac, r.chord),
    ] {
        // How far the file's value is off the surface's, relative to the surface's.
        let off = reference / value - 1.0;
        if off.abs() > REFERENCE_TOLERANCE {
            notes.push(format!(
                "{file_name} = {reference} is {:+.1} % off the {what} {} of '{}' (the \
                 largest-area surface, taken as the main surface)",
                100.0 * off,
                short(value),
                main.name
            ));
        }
    }
    Ok(ReferenceComparison {
        main_surface: main.name.clone(),
        main_area: main.area,
        main_span: main.span,
        main_mac: main.mac,
        sref: r.area,
        bref: r.span,
        cref: r.chord,
        point: r.point,
        notes,
    })
}

/// Six significant figures, for notes.
fn short(v: f64) -> String {
    format!("{}", (v * 1e6).round() / 1e6)
}

fn body_summary(b: &super::Body) -> BodySummary {
    let nose = b.nodes.first().copied().unwrap_or([0.0; 3]);
    let tail = b.nodes.last().copied().unwrap_or([0.0; 3]);
    let d = [tail[0] - nose[0], tail[1] - nose[1], tail[2] - nose[2]];
    BodySummary {
        name: b.name.clone(),
        length: (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt(),
        max_radius: b.radii.iter().copied().fold(0.0, f64::max),
        nose,
        tail,
    }
}

fn images(g: &Geometry) -> ImagesSummary {
    let name = |p: ImagePlane| match p {
        ImagePlane::Wall => "wall".to_string(),
        ImagePlane::FreeSurface => "free surface".to_string(),
    };
    ImagesSummary {
        y: g.images.y.map(name),
        z: g.images.z.map(name),
        z_plane: g.images.z_plane,
    }
}
