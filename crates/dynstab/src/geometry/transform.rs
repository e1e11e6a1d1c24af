//! Geometry transforms of one lifting surface or one of its sections: the parameters a design
//! study varies (dihedral, sweep, incidence, span, chord, position; a section's leading edge,
//! chord and incidence).
//!
//! # Axes
//!
//! A [`Geometry`] holds its sections in dynstab's body axes (x forward, y right, z down), as the
//! AVL reader builds them. The transforms are stated — and their values given — in **the AVL
//! file's axes: X aft, Y right, Z up**, which is what a user edits (`SECTION Xle Yle Zle`,
//! `TRANSLATE dX dY dZ`); the two are related by (X, Y, Z) = (−x, y, −z) (`io::avl`). For a
//! dynstab geometry TOML (body axes) this means `xle` = −x and `zle` = −z of its
//! `leading_edge`, and `dx` > 0 moves a surface aft. Lengths are in the geometry's own unit (the
//! file's; metres for TOML and built-in geometries), angles in degrees.
//!
//! The *root* of a surface is its first section (the order of `SECTION`s in the file); AVL's
//! convention for YDUPLICATE surfaces and fins is to list them root to tip. A YDUPLICATE surface
//! is one surface: a V-tail's dihedral is one parameter, and the mirror image follows.
//!
//! # Surface fields ([`SurfaceField`], [`Geometry::with_surface_field`])
//!
//! | field | effect |
//! |---|---|
//! | `dihedral_deg` | **sets** Γ: every section's leading edge is rotated about the X axis through the root's leading edge so that the root-to-section line makes the angle Γ with +Y, positive toward +Z (tip up for a surface extending to +Y, 90° for a fin standing up); each section keeps its X and its Y–Z distance from the root, so lengths along the surface are kept. Explicit hinge vectors rotate with their section (the root's with the next section's, the interval it governs). |
//! | `sweep_deg` | **sets** the leading-edge sweep Λ: X_k = X_root + s_k·tan Λ, s_k the Y–Z distance of section k from the root's leading edge (a cranked leading edge becomes straight); positive = swept back (X aft). |
//! | `incidence_deg` | **adds** to every section's incidence (AVL's `ANGLE`). |
//! | `span_scale` | **multiplies** every section's Y and Z offsets from the root's leading edge (X, chords kept: the area grows by the factor, tan Λ shrinks by it). |
//! | `chord_scale` | **multiplies** every chord (leading edges kept). |
//! | `dx`, `dy`, `dz` | **add** to every section's X, Y, Z (AVL's `TRANSLATE`); a YDUPLICATE mirror plane stays at its Y (as AVL's TRANSLATE leaves it), so `dy` moves the two halves apart. |
//!
//! # Section fields ([`SectionField`], [`Geometry::with_section_field`])
//!
//! `xle`, `yle`, `zle`, `chord` (lengths) and `incidence_deg` (degrees) **set** that value of
//! one section, numbered from 1 in the order of the file's `SECTION`s.
//!
//! # Composition
//!
//! Each call returns a new geometry; chained calls apply the transforms in the order they are
//! made. Some commute and some do not: `dihedral_deg` and `span_scale` commute (a rotation and
//! a uniform scaling of the Y–Z offsets about the same point), but `sweep_deg` then
//! `span_scale` keeps the X offsets and so divides tan Λ by the factor, while `span_scale`
//! then `sweep_deg` ends at the set Λ.
//!
//! # What is not changed
//!
//! The reference area, chord, span and moment point (Sref, Cref, Bref, Xref…) are the file's
//! and are **not** changed: a study that changes span and wants another Sref gives it
//! separately. Slender bodies, image planes, other surfaces, panel counts and spacings, camber,
//! control hinge chord fractions, gains and signs are not changed either. Explicit control hinge
//! vectors (AVL's `XYZhvec`) follow the transforms that are rotations or scalings of the
//! surface (dihedral: rotated; span_scale: Y and Z components scaled, as AVL's SCALE scales
//! them); sweep, chord_scale, the translations and the section fields keep them (an explicit
//! vector is a fixed direction); default hinge lines (vector 0) follow the new sections.
//!
//! # SCALE
//!
//! A surface read with AVL's `SCALE` keeps its sections before SCALE
//! ([`Placement`](super::surface::Placement)), which AVL's lattice rules use; a transform moves
//! them consistently (section k's change Δₖ becomes (Δₖ − Δ₀) ⊘ SCALE of its section before
//! SCALE, and Δ₀, the root's, the TRANSLATE's), so the AVL writer can write the SCALE, those
//! sections and the TRANSLATE, and the file reads back to the same lattice.
//!
//! # Refusals
//!
//! An [`Error::InvalidInput`] naming the surface and the field for: an unknown (or ambiguous)
//! surface name, a section number out of range, a non-finite value, a scale ≤ 0, a chord ≤ 0,
//! |dihedral| > 180° (the same direction as an angle within ±180°), |sweep| ≥ 85° (tan Λ grows
//! without bound toward 90°: at 85° the leading edge already runs 11.4 lengths aft per unit of
//! span), a relative move of sections along an axis a SCALE sets to 0, a dihedral or sweep of
//! a surface whose root and tip sections share Y and Z (no root-to-tip line), dihedral, sweep or
//! span_scale of a surface that is not mirrored and has sections on both sides of Y = 0 (a whole wing listed tip to tip: its first section is a tip,
//! not a root — describe it as a half with YDUPLICATE), and any result the geometry's own
//! validation refuses ([`Geometry::validate`]: coincident or crossed sections, a mirrored
//! surface across its plane or lying in it — a V-tail rooted at Y = 0 set to 90° would coincide
//! with its own image —, a surface across an image plane…).

use super::{Geometry, Surface};
use crate::{Error, Result};

/// A whole-surface transform a study can vary (the plan's `field` names in parentheses; see the
/// module documentation for what each does).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SurfaceField {
    /// Sets the dihedral of the root-to-section lines, degrees (`dihedral_deg`).
    DihedralDeg,
    /// Sets the leading-edge sweep of the root-to-section lines, degrees (`sweep_deg`).
    SweepDeg,
    /// Adds to every section's incidence, degrees (`incidence_deg`).
    IncidenceDeg,
    /// Multiplies the sections' Y and Z offsets from the root (`span_scale`).
    SpanScale,
    /// Multiplies every chord (`chord_scale`).
    ChordScale,
    /// Adds to every section's X (aft), length unit (`dx`).
    Dx,
    /// Adds to every section's Y (right), length unit (`dy`).
    Dy,
    /// Adds to every section's Z (up), length unit (`dz`).
    Dz,
}

impl SurfaceField {
    /// Every surface field, in the order of the documentation.
    pub const ALL: [SurfaceField; 8] = [
        SurfaceField::DihedralDeg,
        SurfaceField::SweepDeg,
        SurfaceField::IncidenceDeg,
        SurfaceField::SpanScale,
        SurfaceField::ChordScale,
        SurfaceField::Dx,
        SurfaceField::Dy,
        SurfaceField::Dz,
    ];

    /// The field's name in a plan (`dihedral_deg`, ...).
    pub fn name(self) -> &'static str {
        match self {
            SurfaceField::DihedralDeg => "dihedral_deg",
            SurfaceField::SweepDeg => "sweep_deg",
            SurfaceField::IncidenceDeg => "incidence_deg",
            SurfaceField::SpanScale => "span_scale",
            SurfaceField::ChordScale => "chord_scale",
            SurfaceField::Dx => "dx",
            SurfaceField::Dy => "dy",
            SurfaceField::Dz => "dz",
        }
    }

    /// The field of a name (exact, as [`SurfaceField::name`] gives it).
    pub fn from_name(s: &str) -> Option<SurfaceField> {
        SurfaceField::ALL.into_iter().find(|f| f.name() == s)
    }

    /// The value's unit: "deg", "-" (a factor) or "m" (the geometry's length unit: metres for
    /// TOML and built-in geometries, the file's unit for an AVL file).
    pub fn unit(self) -> &'static str {
        match self {
            SurfaceField::DihedralDeg | SurfaceField::SweepDeg | SurfaceField::IncidenceDeg => {
                "deg"
            }
            SurfaceField::SpanScale | SurfaceField::ChordScale => "-",
            SurfaceField::Dx | SurfaceField::Dy | SurfaceField::Dz => "m",
        }
    }
}

impl std::fmt::Display for SurfaceField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A field of one section (AVL's `SECTION Xle Yle Zle Chord Ainc`, file axes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SectionField {
    /// Leading-edge X (aft), length unit (`xle`).
    Xle,
    /// Leading-edge Y (right), length unit (`yle`).
    Yle,
    /// Leading-edge Z (up), length unit (`zle`).
    Zle,
    /// Chord, length unit (`chord`).
    Chord,
    /// Incidence (AVL's Ainc, without any surface ANGLE: the section's total), degrees
    /// (`incidence_deg`).
    IncidenceDeg,
}

impl SectionField {
    /// Every section field, in the order of AVL's SECTION line.
    pub const ALL: [SectionField; 5] = [
        SectionField::Xle,
        SectionField::Yle,
        SectionField::Zle,
        SectionField::Chord,
        SectionField::IncidenceDeg,
    ];

    /// The field's name in a plan (`xle`, ...).
    pub fn name(self) -> &'static str {
        match self {
            SectionField::Xle => "xle",
            SectionField::Yle => "yle",
            SectionField::Zle => "zle",
            SectionField::Chord => "chord",
            SectionField::IncidenceDeg => "incidence_deg",
        }
    }

    /// The field of a name (exact, as [`SectionField::name`] gives it).
    pub fn from_name(s: &str) -> Option<SectionField> {
        SectionField::ALL.into_iter().find(|f| f.name() == s)
    }

    /// The value's unit: "m" (the geometry's length unit) or "deg".
    pub fn unit(self) -> &'static str {
        match self {
            SectionField::IncidenceDeg => "deg",
            _ => "m",
        }
    }
}

impl std::fmt::Display for SectionField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Body axes ↔ the AVL file's axes: (X, Y, Z) = (−x, y, −z), its own inverse (the mapping of
/// `io::avl`, a 180° rotation about y).
fn file_axes(p: [f64; 3]) -> [f64; 3] {
    [-p[0], p[1], -p[2]]
}

/// The message of an error, without the variant's prefix (for re-wrapping with context).
fn message(e: Error) -> String {
    match e {
        Error::InvalidInput(m) | Error::Physics(m) => m,
        other => other.to_string(),
    }
}

impl Geometry {
    /// The index of the surface named exactly `name`; an error listing the surfaces when there
    /// is none, or when several share the name (one could not be addressed).
    fn surface_index(&self, name: &str) -> Result<usize> {
        let matches: Vec<usize> = (0..self.surfaces.len())
            .filter(|&i| self.surfaces[i].name == name)
            .collect();
        let list = || {
            self.surfaces
                .iter()
                .map(|s| format!("'{}'", s.name))
                .collect::<Vec<_>>()
                .join(", ")
        };
        match matches.as_slice() {
            [i] => Ok(*i),
            [] => Err(Error::InvalidInput(format!(
                "geometry '{}' has no surface named '{name}' (the name must match exactly; surfaces: {})",
                self.name,
                list()
            ))),
            _ => Err(Error::InvalidInput(format!(
                "geometry '{}' has {} surfaces named '{name}': a transform cannot tell them apart \
                 (surfaces: {}); rename one in the file",
                self.name,
                matches.len(),
                list()
            ))),
        }
    }

    /// The geometry with `field` of surface `surface` (matched by its exact name) set to
    /// `value` (dihedral, sweep), added to (incidence, translations) or multiplied by it
    /// (scales), in the AVL file's axes (module documentation). The result is validated.
    pub fn with_surface_field(
        &self,
        surface: &str,
        field: SurfaceField,
        value: f64,
    ) -> Result<Geometry> {
        let index = self.surface_index(surface)?;
        let who = format!("surface '{surface}', {field} = {value}");
        if !value.is_finite() {
            return Err(Error::InvalidInput(format!(
                "{who}: the value must be a finite number"
            )));
        }
        let mut g = self.clone();
        let s = &mut g.surfaces[index];
        match field {
            SurfaceField::DihedralDeg => set_dihedral(s, value, &who)?,
            SurfaceField::SweepDeg => set_sweep(s, value, &who)?,
            SurfaceField::IncidenceDeg => {
                for sec in &mut s.sections {
                    sec.incidence += value.to_radians();
                }
            }
            SurfaceField::SpanScale => scale_span(s, value, &who)?,
            SurfaceField::ChordScale => {
                require_factor(value, &who)?;
                for sec in &mut s.sections {
                    sec.chord *= value;
                }
            }
            SurfaceField::Dx | SurfaceField::Dy | SurfaceField::Dz => {
                let axis = match field {
                    SurfaceField::Dx => 0,
                    SurfaceField::Dy => 1,
                    _ => 2,
                };
                let les = s
                    .sections
                    .iter()
                    .map(|sec| {
                        let mut p = file_axes(sec.leading_edge);
                        p[axis] += value;
                        file_axes(p)
                    })
                    .collect::<Vec<_>>();
                move_leading_edges(s, &les, &who)?;
            }
        }
        g.validate().map_err(|e| {
            Error::InvalidInput(format!(
                "{who}: the transformed geometry is refused: {}",
                message(e)
            ))
        })?;
        Ok(g)
    }

    /// The geometry with field `field` of section `section` (1-based, the order of the file's
    /// `SECTION`s) of surface `surface` set to `value` (file axes, the geometry's length unit,
    /// degrees). The result is validated.
    pub fn with_section_field(
        &self,
        surface: &str,
        section: usize,
        field: SectionField,
        value: f64,
    ) -> Result<Geometry> {
        let index = self.surface_index(surface)?;
        let who = format!("surface '{surface}', section {section}, {field} = {value}");
        let n = self.surfaces[index].sections.len();
        if !(1..=n).contains(&section) {
            return Err(Error::InvalidInput(format!(
                "{who}: the surface has sections 1 to {n} (numbered in the order of the file)"
            )));
        }
        if !value.is_finite() {
            return Err(Error::InvalidInput(format!(
                "{who}: the value must be a finite number"
            )));
        }
        let mut g = self.clone();
        let s = &mut g.surfaces[index];
        let k = section - 1;
        match field {
            SectionField::Xle | SectionField::Yle | SectionField::Zle => {
                let axis = match field {
                    SectionField::Xle => 0,
                    SectionField::Yle => 1,
                    _ => 2,
                };
                let mut les: Vec<[f64; 3]> = s.sections.iter().map(|x| x.leading_edge).collect();
                let mut p = file_axes(les[k]);
                p[axis] = value;
                les[k] = file_axes(p);
                move_leading_edges(s, &les, &who)?;
            }
            SectionField::Chord => {
                if value <= 0.0 {
                    return Err(Error::InvalidInput(format!(
                        "{who}: a chord must be positive"
                    )));
                }
                s.sections[k].chord = value;
            }
            SectionField::IncidenceDeg => s.sections[k].incidence = value.to_radians(),
        }
        g.validate().map_err(|e| {
            Error::InvalidInput(format!(
                "{who}: the transformed geometry is refused: {}",
                message(e)
            ))
        })?;
        Ok(g)
    }

    /// The current value of a surface field: for `dihedral_deg` and `sweep_deg` the angles of
    /// the root-to-tip line (file axes: Γ = atan2(ΔZ, ΔY), Λ = atan2(ΔX, √(ΔY² + ΔZ²))); for
    /// the fields that add or multiply, the value that changes nothing (0, or 1 for the
    /// scales). Setting a surface to its current values therefore reproduces it (dihedral and
    /// sweep exactly so for a surface whose leading edge is straight, since they straighten
    /// it).
    pub fn surface_field(&self, surface: &str, field: SurfaceField) -> Result<f64> {
        let s = &self.surfaces[self.surface_index(surface)?];
        let who = format!("surface '{surface}', {field}");
        Ok(match field {
            SurfaceField::DihedralDeg => {
                refuse_tip_to_tip(s, &who)?;
                let [_, dy, dz] = root_to_tip(s, &who)?;
                dz.atan2(dy).to_degrees()
            }
            SurfaceField::SweepDeg => {
                refuse_tip_to_tip(s, &who)?;
                let [dx, dy, dz] = root_to_tip(s, &who)?;
                dx.atan2(dy.hypot(dz)).to_degrees()
            }
            SurfaceField::SpanScale | SurfaceField::ChordScale => 1.0,
            SurfaceField::IncidenceDeg | SurfaceField::Dx | SurfaceField::Dy | SurfaceField::Dz => {
                0.0
            }
        })
    }

    /// The current value of a section field (file axes, the geometry's length unit, degrees).
    pub fn section_field(&self, surface: &str, section: usize, field: SectionField) -> Result<f64> {
        let s = &self.surfaces[self.surface_index(surface)?];
        let sec = s.sections.get(section.wrapping_sub(1)).ok_or_else(|| {
            Error::InvalidInput(format!(
                "surface '{surface}', section {section}, {field}: the surface has sections 1 to {}",
                s.sections.len()
            ))
        })?;
        let p = file_axes(sec.leading_edge);
        Ok(match field {
            SectionField::Xle => p[0],
            SectionField::Yle => p[1],
            SectionField::Zle => p[2],
            SectionField::Chord => sec.chord,
            SectionField::IncidenceDeg => sec.incidence.to_degrees(),
        })
    }
}

/// A scale factor must be a positive number (a zero or negative one would collapse or turn the
/// surface inside out).
fn require_factor(k: f64, who: &str) -> Result<()> {
    if k > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidInput(format!(
            "{who}: a scale factor must be positive"
        )))
    }
}

/// The root-to-tip leading-edge vector in file axes; an error when root and tip share Y and Z
/// (the tolerance of the surface's own layout check, 1e-9 of their chords).
fn root_to_tip(s: &Surface, who: &str) -> Result<[f64; 3]> {
    let (root, tip) = match (s.sections.first(), s.sections.last()) {
        (Some(r), Some(t)) => (r, t),
        _ => {
            return Err(Error::InvalidInput(format!(
                "{who}: the surface has no sections"
            )));
        }
    };
    let (a, b) = (file_axes(root.leading_edge), file_axes(tip.leading_edge));
    let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    if d[1].hypot(d[2]) <= 1e-9 * (root.chord + tip.chord) {
        return Err(Error::InvalidInput(format!(
            "{who}: the root (first) and tip (last) sections have the same Y and Z, so the \
             surface has no root-to-tip line to measure an angle on"
        )));
    }
    Ok(d)
}

/// The root's (first section's) leading edge, body axes.
fn root_leading_edge(s: &Surface, who: &str) -> Result<[f64; 3]> {
    s.sections
        .first()
        .map(|x| x.leading_edge)
        .ok_or_else(|| Error::InvalidInput(format!("{who}: the surface has no sections")))
}

/// Refuses a surface that is not mirrored and has sections strictly on both sides of Y = 0: a
/// whole surface listed tip to tip, whose first section is a tip, so angles and scalings
/// about it would not be the surface's dihedral, sweep or span.
fn refuse_tip_to_tip(s: &Surface, who: &str) -> Result<()> {
    if s.mirror_y.is_some() {
        return Ok(());
    }
    let tol = 1e-9 * s.sections.iter().map(|x| x.chord).fold(0.0, f64::max);
    let right = s.sections.iter().any(|x| x.leading_edge[1] > tol);
    let left = s.sections.iter().any(|x| x.leading_edge[1] < -tol);
    if right && left {
        return Err(Error::InvalidInput(format!(
            "{who}: the surface is not mirrored and has sections on both sides of Y = 0 (listed \
             tip to tip), so its first section is a tip, not a root; these transforms act about \
             the root: describe the surface as its right half with YDUPLICATE 0"
        )));
    }
    Ok(())
}

/// Sets the sections' leading edges to `new` (body axes), keeping AVL's SCALE placement
/// consistent. AVL's lattice rules use the leading edges before SCALE (`Placement`: strip arc
/// lengths, default hinge lines), and the reader's sections satisfy
/// `leading edge = unscaled ⊙ scale + translation` with one translation for the surface
/// (TRANSLATE). A change Δₖ of section k's leading edge is kept in that form by moving the
/// translation by the root's Δ₀ (implicitly: it is the root's leading edge less its unscaled
/// one, which is how the AVL writer recovers it) and the unscaled section by (Δₖ − Δ₀) ⊘ scale
/// componentwise. A translation of the whole surface (dx, dy, dz) thus leaves the unscaled
/// sections as they are and moves TRANSLATE, as in the file; a transform about the root
/// (dihedral, sweep, span_scale: Δ₀ = 0) makes the unscaled differences the new differences
/// ⊘ scale, what a file with these sections under the same SCALE would hold. A relative change
/// along an axis the SCALE sets to 0 has no unscaled counterpart and is refused.
fn move_leading_edges(s: &mut Surface, new: &[[f64; 3]], who: &str) -> Result<()> {
    let placement = &mut s.placement;
    if let Some(scale) = placement.scale
        && placement.unscaled_leading_edges.len() == s.sections.len()
        && let (Some(root), Some(root_new)) = (s.sections.first(), new.first())
    {
        let d0: [f64; 3] = [0, 1, 2].map(|i| root_new[i] - root.leading_edge[i]);
        for ((u, sec), n) in placement
            .unscaled_leading_edges
            .iter_mut()
            .zip(&s.sections)
            .zip(new)
        {
            for i in 0..3 {
                let d = (n[i] - sec.leading_edge[i]) - d0[i];
                if d != 0.0 {
                    if scale[i] == 0.0 {
                        return Err(Error::InvalidInput(format!(
                            "{who}: the surface's SCALE sets axis {} to 0, so its sections \
                             cannot move apart along it",
                            ["X", "Y", "Z"][i]
                        )));
                    }
                    u[i] += d / scale[i];
                }
            }
        }
    }
    for (sec, n) in s.sections.iter_mut().zip(new) {
        sec.leading_edge = *n;
    }
    Ok(())
}

/// `dihedral_deg`: each section at Y–Z distance r from the root is put at angle Γ, i.e. rotated
/// about the X axis through the root by ψ = Γ − φ (φ its present angle); its explicit hinge
/// vectors rotate by the same ψ. The root's (and any section at the root's Y–Z) rotation is
/// that of the first section away from it, the interval its hinge vector governs.
fn set_dihedral(s: &mut Surface, deg: f64, who: &str) -> Result<()> {
    if deg.abs() > 180.0 {
        return Err(Error::InvalidInput(format!(
            "{who}: a dihedral must be within ±180° (a larger angle is the same direction as one \
             within it)"
        )));
    }
    refuse_tip_to_tip(s, who)?;
    root_to_tip(s, who)?;
    let root = file_axes(root_leading_edge(s, who)?);
    let gamma = deg.to_radians();
    let (sin_g, cos_g) = gamma.sin_cos();
    // (Y–Z distance, rotation ψ) of each section; ψ is None at the root's Y–Z.
    let polar: Vec<(f64, Option<f64>)> = s
        .sections
        .iter()
        .map(|sec| {
            let p = file_axes(sec.leading_edge);
            let (dy, dz) = (p[1] - root[1], p[2] - root[2]);
            let r = dy.hypot(dz);
            (r, (r > 0.0).then(|| gamma - dz.atan2(dy)))
        })
        .collect();
    // The tip is away from the root (root_to_tip above), so some section has a rotation.
    let first = polar.iter().find_map(|(_, psi)| *psi).unwrap_or(0.0);
    let les: Vec<[f64; 3]> = s
        .sections
        .iter()
        .zip(&polar)
        .map(|(sec, (r, _))| {
            let x = file_axes(sec.leading_edge)[0];
            file_axes([x, root[1] + r * cos_g, root[2] + r * sin_g])
        })
        .collect();
    move_leading_edges(s, &les, who)?;
    for (sec, (_, psi)) in s.sections.iter_mut().zip(&polar) {
        let (sin_p, cos_p) = psi.unwrap_or(first).sin_cos();
        for c in &mut sec.controls {
            if let Some(h) = c.hinge_axis {
                // Rotation about +X (file axes) by ψ: Y toward Z.
                let [hx, hy, hz] = file_axes(h);
                c.hinge_axis = Some(file_axes([
                    hx,
                    hy * cos_p - hz * sin_p,
                    hy * sin_p + hz * cos_p,
                ]));
            }
        }
    }
    Ok(())
}

/// `sweep_deg`: X_k = X_root + s_k·tan Λ, s_k the section's Y–Z distance from the root.
fn set_sweep(s: &mut Surface, deg: f64, who: &str) -> Result<()> {
    if deg.abs() >= 85.0 {
        return Err(Error::InvalidInput(format!(
            "{who}: a sweep must be within ±85°: tan Λ grows without bound toward 90° (at 85° \
             the leading edge already runs 11.4 lengths aft per unit of span)"
        )));
    }
    refuse_tip_to_tip(s, who)?;
    root_to_tip(s, who)?;
    let root = file_axes(root_leading_edge(s, who)?);
    let t = deg.to_radians().tan();
    let les: Vec<[f64; 3]> = s
        .sections
        .iter()
        .map(|sec| {
            let p = file_axes(sec.leading_edge);
            let dist = (p[1] - root[1]).hypot(p[2] - root[2]);
            file_axes([root[0] + dist * t, p[1], p[2]])
        })
        .collect();
    move_leading_edges(s, &les, who)
}

/// `span_scale`: the Y and Z offsets from the root's leading edge times k; explicit hinge
/// vectors get their Y and Z components times k (the linear part of the same map, as AVL's
/// SCALE treats them).
fn scale_span(s: &mut Surface, k: f64, who: &str) -> Result<()> {
    require_factor(k, who)?;
    refuse_tip_to_tip(s, who)?;
    let root = root_leading_edge(s, who)?;
    let les: Vec<[f64; 3]> = s
        .sections
        .iter()
        .map(|sec| {
            let p = sec.leading_edge;
            // Y and Z of body and file axes differ by signs only: scaling offsets is the same.
            [
                p[0],
                root[1] + k * (p[1] - root[1]),
                root[2] + k * (p[2] - root[2]),
            ]
        })
        .collect();
    move_leading_edges(s, &les, who)?;
    for sec in &mut s.sections {
        for c in &mut sec.controls {
            c.hinge_axis = c.hinge_axis.map(|h| [h[0], k * h[1], k * h[2]]);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::examples::rectangular_wing;

    #[test]
    fn names_are_distinct_and_read_back() {
        for f in SurfaceField::ALL {
            assert_eq!(SurfaceField::from_name(f.name()), Some(f));
            assert_eq!(f.to_string(), f.name());
        }
        for f in SectionField::ALL {
            assert_eq!(SectionField::from_name(f.name()), Some(f));
        }
        let mut names: Vec<&str> = SurfaceField::ALL.iter().map(|f| f.name()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), 8);
        assert_eq!(SurfaceField::from_name("Dihedral_deg"), None);
        assert_eq!(SectionField::from_name("x"), None);
        let units: Vec<&str> = SurfaceField::ALL.iter().map(|f| f.unit()).collect();
        assert_eq!(units, ["deg", "deg", "deg", "-", "-", "m", "m", "m"]);
        let units: Vec<&str> = SectionField::ALL.iter().map(|f| f.unit()).collect();
        assert_eq!(units, ["m", "m", "m", "m", "deg"]);
    }

    #[test]
    fn a_flat_half_wing_tilted_and_stretched() {
        // rectangular_wing(4, ..): chord 0.25, half span 0.5 along body +y, mirrored.
        let g = rectangular_wing(4.0, 4, 2);
        let name = g.surfaces[0].name.clone();
        assert_eq!(
            g.surface_field(&name, SurfaceField::DihedralDeg).unwrap(),
            0.0
        );
        let t = g
            .with_surface_field(&name, SurfaceField::DihedralDeg, 30.0)
            .unwrap();
        // Tip up: file Z = 0.5 sin 30° = 0.25, i.e. body z = −0.25.
        let tip = t.surfaces[0].sections[1].leading_edge;
        assert!((tip[1] - 0.5 * 30f64.to_radians().cos()).abs() < 1e-15);
        assert!((tip[2] + 0.25).abs() < 1e-15, "{tip:?}");
        let t = t
            .with_surface_field(&name, SurfaceField::SpanScale, 2.0)
            .unwrap();
        let tip = t.surfaces[0].sections[1].leading_edge;
        assert!((tip[1].hypot(tip[2]) - 1.0).abs() < 1e-15);
        // Neither touched the reference quantities.
        assert_eq!(t.reference, g.reference);
    }

    #[test]
    fn two_surfaces_of_one_name_cannot_be_addressed() {
        let mut g = rectangular_wing(4.0, 4, 2);
        let mut twin = g.surfaces[0].clone();
        for s in &mut twin.sections {
            s.leading_edge[0] -= 2.0;
        }
        g.surfaces.push(twin);
        let name = g.surfaces[0].name.clone();
        let e = g
            .with_surface_field(&name, SurfaceField::Dx, 1.0)
            .unwrap_err();
        assert!(e.to_string().contains("2 surfaces named"), "{e}");
    }
}
