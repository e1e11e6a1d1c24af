//! Lifting surfaces: sections joined by straight-line interpolation, with controls.
//!
//! All positions are in dynstab body axes (x forward, y right, z down), metres; angles radians.
//! A surface is described by its defining sections in order (root to tip, say). Between two
//! consecutive sections the surface is ruled: leading edge, chord and incidence vary linearly.

use super::Discretization;
use super::camber::Camber;
use super::spacing::Spacing;
use crate::{Error, Result};

/// A control surface carried by a section. The control acts between two consecutive sections
/// that both declare it (AVL's rule); hinge position and gain are interpolated between them.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlDef {
    /// Control name (e.g. "elevator"); deflections of equal names move together.
    pub name: String,
    /// Deflection of this surface per unit control deflection (AVL's gain, 1/rad per rad).
    pub gain: f64,
    /// Hinge line as a chord fraction from the leading edge, in (−1, 1). For x ≥ 0 the part aft
    /// of the hinge moves (a trailing-edge control); for x < 0 the part ahead of |x| moves (a
    /// leading-edge control: slat, drooped nose), AVL's convention.
    pub x_hinge: f64,
    /// Hinge axis in body axes; `None` means along the hinge line between the two sections
    /// (from this section's hinge point to the next one's). A positive deflection is a
    /// right-handed rotation about this axis (AVL's rule).
    pub hinge_axis: Option<[f64; 3]>,
    /// Sign of the deflection on the mirror image (AVL's SgnDup): +1 symmetric (elevator),
    /// −1 antisymmetric (aileron).
    pub sign_duplicate: f64,
}

/// One defining section of a surface.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// Leading-edge point, body axes, m.
    pub leading_edge: [f64; 3],
    /// Chord, m (> 0).
    pub chord: f64,
    /// Incidence (twist), rad, positive leading edge up about the surface's spanwise direction
    /// (from this section toward the next), as AVL's Ainc. Applied to the normals only.
    pub incidence: f64,
    /// Mean line.
    pub camber: Camber,
    /// Controls declared on this section.
    pub controls: Vec<ControlDef>,
    /// Spanwise panels from this section to the next, when the surface has no overall count.
    pub n_span: Option<usize>,
    /// Spanwise spacing from this section to the next (used with `n_span`).
    pub span_spacing: Spacing,
    /// Lift-slope factor (AVL's CLAF, 1 for thin-airfoil theory's 2π). Under AVL's rules it
    /// moves the control points to 1/4 + CLAF/2 of each panel (AVL's way of scaling the section
    /// lift slope); dynstab's own rules accept 1 only.
    pub claf: f64,
    /// Profile-drag polar CD(CL) of this section (AVL's CDCL), interpolated spanwise to each
    /// strip and applied to the strip's local lift coefficient; `None`: no profile drag from
    /// this section (AVL interpolates such a section as a polar of zeros).
    pub profile_polar: Option<super::ProfilePolar>,
}

/// A lifting surface.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    /// Name (for messages and loads).
    pub name: String,
    /// Component index (AVL COMPONENT/INDEX); informational here.
    pub component: Option<i64>,
    /// Chordwise panels.
    pub n_chord: usize,
    /// Chordwise spacing.
    pub chord_spacing: Spacing,
    /// Spanwise panels over the whole surface (distributed by section span); `None` means
    /// each section gives its own count.
    pub n_span: Option<usize>,
    /// Spanwise spacing over the whole surface.
    pub span_spacing: Spacing,
    /// Defining sections, at least two.
    pub sections: Vec<Section>,
    /// Mirror duplication about the plane y = value (AVL YDUPLICATE).
    pub mirror_y: Option<f64>,
    /// No trailing wake (AVL NOWAKE): each strip's total circulation is constrained to zero.
    pub no_wake: bool,
    /// Loads not counted in the totals (AVL NOLOAD).
    pub no_load: bool,
    /// The surface does not see the free stream's α, β and rotation (AVL NOALBE): its
    /// flow-tangency right-hand sides hold only the velocities induced by the lattice, so its
    /// circulation is driven by the other surfaces alone (image surfaces of a ground plane or
    /// tunnel wall). Its loads are still computed with the full local velocity.
    pub no_albe: bool,
    /// The sections as written before AVL's SCALE (default: none, i.e. no scaling).
    pub placement: Placement,
}

/// An AVL surface's SCALE and its sections' leading edges before it (body axes). AVL's lattice
/// rules need them: AVL spaces strips along the *unscaled* y–z arc length of the sections and
/// builds a default hinge vector from unscaled leading edges.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Placement {
    /// SCALE factors (x, y, z) applied to the sections; `None` means [1, 1, 1].
    pub scale: Option<[f64; 3]>,
    /// Leading edges before SCALE (body axes, no translation), one per section; empty when
    /// there is no SCALE.
    pub unscaled_leading_edges: Vec<[f64; 3]>,
}

fn finite3(p: &[f64; 3]) -> bool {
    p.iter().all(|v| v.is_finite())
}

impl Surface {
    /// Checks the surface describes a real, non-degenerate surface (dynstab's rules).
    pub fn validate(&self) -> Result<()> {
        self.validate_rules(Discretization::Dynstab)
    }

    /// [`Surface::validate`] under the given lattice rules: AVL's allow a section interval with
    /// no spanwise strips and a CLAF other than 1.
    pub fn validate_rules(&self, rules: Discretization) -> Result<()> {
        let who = format!("surface '{}'", self.name);
        if self.sections.len() < 2 {
            return Err(Error::InvalidInput(format!(
                "{who}: needs at least two sections, has {}",
                self.sections.len()
            )));
        }
        if self.n_chord == 0 {
            return Err(Error::InvalidInput(format!(
                "{who}: chordwise panel count must be at least 1"
            )));
        }
        self.chord_spacing.validate(&who)?;
        self.span_spacing.validate(&who)?;
        if self.n_span == Some(0) {
            return Err(Error::InvalidInput(format!(
                "{who}: spanwise panel count must be at least 1"
            )));
        }
        if let Some(y) = self.mirror_y
            && !y.is_finite()
        {
            return Err(Error::InvalidInput(format!(
                "{who}: mirror plane y = {y} must be finite"
            )));
        }
        for (k, section) in self.sections.iter().enumerate() {
            self.validate_section(k, section, &who, rules)?;
        }
        self.validate_layout(&who)
    }

    /// One section: finite, positive chord, a spanwise count where one is needed, sane controls.
    fn validate_section(
        &self,
        k: usize,
        s: &Section,
        who: &str,
        rules: Discretization,
    ) -> Result<()> {
        let sec = format!("{who}, section {}", k + 1);
        if !finite3(&s.leading_edge) || !s.chord.is_finite() || !s.incidence.is_finite() {
            return Err(Error::InvalidInput(format!(
                "{sec}: leading edge, chord and incidence must be finite numbers (got {:?}, chord {}, incidence {})",
                s.leading_edge, s.chord, s.incidence
            )));
        }
        if s.chord <= 0.0 {
            return Err(Error::InvalidInput(format!(
                "{sec}: chord must be positive, got {}",
                s.chord
            )));
        }
        s.span_spacing.validate(&sec)?;
        let avl = rules == Discretization::Avl;
        if !(s.claf.is_finite() && s.claf > 0.0 && (avl || s.claf == 1.0)) {
            return Err(Error::InvalidInput(format!(
                "{sec}: lift-slope factor CLAF must be a positive number{}, got {}",
                if avl {
                    ""
                } else {
                    " (dynstab's rules: 1 only)"
                },
                s.claf
            )));
        }
        if !avl
            && self.n_span.is_none()
            && k + 1 < self.sections.len()
            && s.n_span.unwrap_or(0) == 0
        {
            return Err(Error::InvalidInput(format!(
                "{sec}: no spanwise panel count (give Nspan on the surface or on each section)"
            )));
        }
        for c in &s.controls {
            if !(c.gain.is_finite() && c.x_hinge.is_finite() && c.sign_duplicate.is_finite())
                || c.hinge_axis.is_some_and(|h| !finite3(&h))
            {
                return Err(Error::InvalidInput(format!(
                    "{sec}, control '{}': values must be finite",
                    c.name
                )));
            }
            if !(c.x_hinge > -1.0 && c.x_hinge < 1.0) {
                return Err(Error::InvalidInput(format!(
                    "{sec}, control '{}': hinge chord fraction must be in (-1, 1) (negative: a leading-edge control hinged at |x_hinge|), got {}",
                    c.name, c.x_hinge
                )));
            }
        }
        Ok(())
    }

    /// The sections' arrangement: consecutive sections apart, no fold-back, and a mirrored
    /// surface on one side of y = 0.
    fn validate_layout(&self, who: &str) -> Result<()> {
        // Consecutive sections must not coincide, and the span direction must not fold back on
        // itself (crossed sections make panels with reversed orientation).
        let mut prev_dir: Option<[f64; 2]> = None;
        for (k, w) in self.sections.windows(2).enumerate() {
            let (a, b) = (&w[0].leading_edge, &w[1].leading_edge);
            // Span direction in the y–z plane (the chord runs along x).
            let d = [b[1] - a[1], b[2] - a[2]];
            let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
            if len <= 1e-9 * (w[0].chord + w[1].chord) {
                return Err(Error::InvalidInput(format!(
                    "{who}: sections {} and {} have no spanwise separation (same y and z)",
                    k + 1,
                    k + 2
                )));
            }
            if let Some(p) = prev_dir
                && p[0] * d[0] + p[1] * d[1] < 0.0
            {
                return Err(Error::InvalidInput(format!(
                    "{who}: sections {} to {} fold back on sections {} to {} (crossed sections): the span direction reverses",
                    k + 1,
                    k + 2,
                    k,
                    k + 1
                )));
            }
            prev_dir = Some([d[0] / len, d[1] / len]);
        }
        if self.mirror_y.is_some() {
            // A mirrored surface must stay on one side of the plane, else the two halves cross.
            let y0 = self.mirror_y.unwrap_or(0.0);
            let ys: Vec<f64> = self
                .sections
                .iter()
                .map(|s| s.leading_edge[1] - y0)
                .collect();
            let tol = 1e-9 * self.sections.iter().map(|s| s.chord).fold(0.0, f64::max);
            let pos = ys.iter().any(|&y| y > tol);
            let neg = ys.iter().any(|&y| y < -tol);
            if pos && neg {
                return Err(Error::InvalidInput(format!(
                    "{who}: a mirrored (YDUPLICATE) surface crosses its mirror plane y = {y0}; its image would cross it"
                )));
            }
            // An interval in the plane coincides with its own image: two coincident vortex
            // sheets, a singular system (a YDUPLICATE V-tail set to 90° dihedral, say).
            if let Some(k) = ys.windows(2).position(|w| w.iter().all(|y| y.abs() <= tol)) {
                return Err(Error::InvalidInput(format!(
                    "{who}: a mirrored (YDUPLICATE) surface lies in its mirror plane y = {y0} \
                     between sections {} and {}, so it coincides with its own image; remove the \
                     YDUPLICATE (one surface in the plane) or move the surface off the plane",
                    k + 1,
                    k + 2
                )));
            }
        }
        Ok(())
    }
}
