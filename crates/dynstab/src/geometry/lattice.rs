//! The vortex lattice: panels with their horseshoe bound legs, control points and normals.
//!
//! The lattice is pure geometry, built once from a [`Geometry`] in body axes. It knows nothing
//! about the wake or the flow: the steady solver attaches semi-infinite trailing legs, an
//! unsteady solver can instead move the lattice with a [`Pose`] and shed its own wake.
//!
//! Panel layout follows the classical horseshoe lattice (Katz & Plotkin, *Low-Speed
//! Aerodynamics*, §12.3; AVL): each surface strip is divided chordwise; on each panel the bound
//! leg lies on the panel's quarter-chord line and the control point at the three-quarter chord
//! point of the strip's mid-span. Incidence and camber rotate the normals, not the geometry
//! (as in AVL), which is the consistent small-angle thin-surface model.

use nalgebra::{Matrix3, Vector3};

use super::{Discretization, Geometry, Section, Surface};

mod avl;
use crate::{Error, Result};

/// A 3-vector in body axes.
pub type Vec3 = Vector3<f64>;

/// A rigid-body pose: a point `p` of the body maps to `origin + rotation · p`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Translation, m.
    pub origin: Vec3,
    /// Rotation matrix (orthonormal, det +1).
    pub rotation: Matrix3<f64>,
}

impl Pose {
    /// The identity pose.
    pub fn identity() -> Pose {
        Pose {
            origin: Vec3::zeros(),
            rotation: Matrix3::identity(),
        }
    }

    /// Rotation by `angle` (rad) about the unit `axis` through `centre`.
    pub fn rotation_about(centre: Vec3, axis: Vec3, angle: f64) -> Pose {
        let r = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
        let rotation = *r.matrix();
        Pose {
            origin: centre - rotation * centre,
            rotation,
        }
    }

    /// The image of the body point `p`.
    pub fn point(&self, p: &Vec3) -> Vec3 {
        self.origin + self.rotation * p
    }

    /// The image of the body vector `v` (rotation only).
    pub fn vector(&self, v: &Vec3) -> Vec3 {
        self.rotation * v
    }
}

/// A control's effect on one panel: the normal's change per radian of control deflection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlEffect {
    /// Index into [`Lattice::controls`].
    pub control: usize,
    /// ∂n/∂δ, 1/rad (gain × hinge axis × normal).
    pub d_normal: Vec3,
    /// Rotation axis of this panel's deflection per unit δ (gain × signed unit hinge axis).
    pub rotation: Vec3,
}

/// One panel (one horseshoe vortex).
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Start of the bound leg (quarter-chord line), m.
    pub a: Vec3,
    /// End of the bound leg, m.
    pub b: Vec3,
    /// The point of the bound leg where its velocity and Kutta–Joukowski force are evaluated,
    /// m: the midpoint under dynstab's rules, the strip's control-point line under AVL's (its
    /// `RV`, which need not be the midpoint on a non-uniform spanwise spacing).
    pub force_point: Vec3,
    /// Control point (three-quarter chord, strip mid-span), m.
    pub control_point: Vec3,
    /// Unit normal including incidence and camber slope.
    pub normal: Vec3,
    /// Panel area, m².
    pub area: f64,
    /// Index of its strip.
    pub strip: usize,
    /// Controls that move this panel.
    pub controls: Vec<ControlEffect>,
    /// The panel's outline on the flat chord surface (incidence and camber enter only the
    /// normal, as in AVL), m: leading edge at the bound leg's `a` end, leading edge at its `b`
    /// end, trailing edge at the `b` end, trailing edge at the `a` end. Only drawn (the
    /// geometry views): the solvers use the vortices and control points.
    pub corners: [Vec3; 4],
}

/// A spanwise strip: the panels between two spanwise lattice lines.
#[derive(Debug, Clone, PartialEq)]
pub struct Strip {
    /// Index of the lattice surface it belongs to.
    pub surface: usize,
    /// Quarter-chord point at the strip's first edge, m.
    pub a: Vec3,
    /// Quarter-chord point at the strip's second edge, m.
    pub b: Vec3,
    /// Mid-span chord, m (AVL lattices: the chord at the control-point line, AVL's `CHORD`).
    pub chord: f64,
    /// Chords at the first and second edge (`a`, `b`), m.
    pub edge_chords: [f64; 2],
    /// Strip area, m².
    pub area: f64,
    /// Panels `first_panel .. first_panel + n_panels`, leading edge first.
    pub first_panel: usize,
    /// Number of chordwise panels.
    pub n_panels: usize,
    /// Quarter-chord point on the strip's reference line (AVL's strip c/4 point `RC4`: the
    /// leading edge and chord at the control-point line), where its profile drag acts, m.
    pub quarter_chord: Vec3,
    /// Unit spanwise axis of the strip in the y–z plane, oriented as AVL orients its strip
    /// (its `SPN`: from bound-vortex end 1 to end 2; an image strip's runs from the mirror of
    /// end 2 to that of end 1): V∞ × axis is the strip's lift direction.
    pub span_axis: Vec3,
    /// Profile-drag polar interpolated to this strip (AVL's CLCD, present where its CD_min is
    /// nonzero).
    pub polar: Option<crate::geometry::ProfilePolar>,
}

/// A surface of the lattice (a mirrored input surface gives two).
#[derive(Debug, Clone, PartialEq)]
pub struct LatticeSurface {
    /// Name; the mirror image gets " (mirror)" appended.
    pub name: String,
    /// Strips `first_strip .. first_strip + n_strips`.
    pub first_strip: usize,
    /// Number of strips.
    pub n_strips: usize,
    /// No trailing wake: each strip's total circulation is constrained to zero.
    pub no_wake: bool,
    /// Loads excluded from the totals.
    pub no_load: bool,
    /// Not driven by the free stream (AVL NOALBE): zero right-hand sides.
    pub no_albe: bool,
    /// AVL's component number (`LNCOMP`): the surface's COMPONENT/INDEX if given, else its
    /// number in AVL's count of surfaces (from 1, a YDUPLICATE image counting as the next
    /// one); an image keeps its surface's. Only the vortex core uses it (AVL's larger core acts
    /// between different components).
    pub component: i64,
}

/// The whole lattice.
#[derive(Debug, Clone, PartialEq)]
pub struct Lattice {
    /// Panels (one unknown circulation each).
    pub panels: Vec<Panel>,
    /// Strips.
    pub strips: Vec<Strip>,
    /// Surfaces.
    pub surfaces: Vec<LatticeSurface>,
    /// Control names in order of first appearance.
    pub controls: Vec<String>,
    /// A length typical of the panels (mean strip width), m: the scale of geometric tolerances.
    pub typical_width: f64,
    /// Mirror partner of each panel about y = 0, when the whole lattice is mirror-symmetric:
    /// `partner[i]` is the image of panel i (with end points in the same order), or i itself
    /// for a panel lying in the plane y = 0 with its normal along y (a centre-line fin).
    /// `None` if some panel has no image.
    pub mirror_partners: Option<Vec<usize>>,
    /// Image planes of the flow (from [`Geometry::images`]): the steady solver adds every
    /// horseshoe's images to the influences and the Trefftz plane.
    pub images: super::Images,
    /// Slender bodies (from [`Geometry::bodies`]): source + doublet lines the steady solver
    /// adds to the flow (`aero::vlm::body`).
    pub bodies: Vec<super::Body>,
}

fn v(p: &[f64; 3]) -> Vec3 {
    Vec3::new(p[0], p[1], p[2])
}

fn mirror(p: &Vec3) -> Vec3 {
    Vec3::new(p.x, -p.y, p.z)
}

/// The image of the point `p` in the plane y = `y0` (AVL's YDUPLICATE plane).
fn reflect(p: &Vec3, y0: f64) -> Vec3 {
    Vec3::new(p.x, 2.0 * y0 - p.y, p.z)
}

/// Rotates `vec` about the unit `axis` by `angle` (Rodrigues' formula).
fn rotate(vec: &Vec3, axis: &Vec3, angle: f64) -> Vec3 {
    let (s, c) = angle.sin_cos();
    vec * c + axis.cross(vec) * s + axis * axis.dot(vec) * (1.0 - c)
}

/// A control acting on one strip, interpolated to the strip's mid-span.
struct ActiveControl {
    /// Index into [`Lattice::controls`].
    index: usize,
    /// Hinge position, fraction of the chord.
    x_hinge: f64,
    gain: f64,
    /// Unit hinge axis, body axes.
    hinge: Vec3,
}

/// The effects of the strip's controls on a panel spanning chord fractions `x0..x1`.
fn control_effects(
    active: &[ActiveControl],
    x0: f64,
    x1: f64,
    normal: &Vec3,
) -> Vec<ControlEffect> {
    let mut controls = Vec::new();
    for c in active {
        // Fraction of the panel's chord behind the hinge line (AVL weights the panel the hinge
        // crosses the same way), so that control derivatives vary continuously with the hinge
        // position instead of jumping when the hinge passes a control point.
        // A negative hinge fraction is a leading-edge control (AVL's rule): the part ahead of
        // |x_hinge| moves.
        let behind = if c.x_hinge >= 0.0 {
            ((x1 - c.x_hinge) / (x1 - x0)).clamp(0.0, 1.0)
        } else {
            ((-c.x_hinge - x0) / (x1 - x0)).clamp(0.0, 1.0)
        };
        if behind > 0.0 {
            let rotation = c.hinge * (c.gain * behind);
            controls.push(ControlEffect {
                control: c.index,
                d_normal: rotation.cross(normal),
                rotation,
            });
        }
    }
    controls
}

/// One strip's geometry: the part of a section interval between fractions `u0` and `u1`, with
/// leading edges, chords at both edges and mid-span, the spanwise axis and the incidence.
struct StripFrame<'s> {
    s0: &'s Section,
    s1: &'s Section,
    /// Mid-span fraction within the interval.
    um: f64,
    le0: Vec3,
    le1: Vec3,
    lem: Vec3,
    c0: f64,
    c1: f64,
    cm: f64,
    /// Unit spanwise axis (the leading-edge direction without its x part).
    axis: Vec3,
    /// Strip width normal to x, m.
    axis_len: f64,
    /// Unswept strip normal (aft × axis).
    n0: Vec3,
    /// Incidence at mid-span, rad.
    incidence: f64,
}

/// The unit spanwise axis of a strip and its projected width: the leading-edge vector
/// `span_vec` projected on the y–z plane (both rule sets; AVL's strip axis is the same
/// projection). A strip of zero projected width is an error naming the surface.
pub(crate) fn strip_axis(surface: &str, span_vec: Vec3) -> Result<(Vec3, f64)> {
    let axis = span_vec - Vec3::x() * span_vec.x;
    let axis_len = axis.norm();
    if axis_len <= 0.0 {
        return Err(Error::InvalidInput(format!(
            "surface '{surface}': a strip has zero width"
        )));
    }
    Ok((axis / axis_len, axis_len))
}

impl<'s> StripFrame<'s> {
    fn new(
        surface: &Surface,
        s0: &'s Section,
        s1: &'s Section,
        u0: f64,
        u1: f64,
    ) -> Result<StripFrame<'s>> {
        let le = |u: f64| v(&s0.leading_edge) * (1.0 - u) + v(&s1.leading_edge) * u;
        let chord = |u: f64| s0.chord * (1.0 - u) + s1.chord * u;
        let um = 0.5 * (u0 + u1);
        let (le0, le1, lem) = (le(u0), le(u1), le(um));
        let (axis, axis_len) = strip_axis(&surface.name, le1 - le0)?;
        Ok(StripFrame {
            s0,
            s1,
            um,
            le0,
            le1,
            lem,
            c0: chord(u0),
            c1: chord(u1),
            cm: chord(um),
            axis,
            axis_len,
            n0: aft().cross(&axis).normalize(),
            incidence: s0.incidence * (1.0 - um) + s1.incidence * um,
        })
    }
}

/// Spanwise node positions for a surface: (section interval, fraction within it) pairs.
fn span_nodes(surface: &Surface) -> Vec<(usize, f64)> {
    let secs = &surface.sections;
    let lengths: Vec<f64> = secs
        .windows(2)
        .map(|w| {
            let (a, b) = (&w[0].leading_edge, &w[1].leading_edge);
            ((b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt()
        })
        .collect();
    let mut nodes = Vec::new();
    match surface.n_span {
        None => {
            for (k, s) in secs.iter().enumerate().take(secs.len() - 1) {
                // validate() guarantees a count here.
                let n = s.n_span.unwrap_or(1);
                let fr = s.span_spacing.nodes(n);
                for (i, f) in fr.iter().enumerate() {
                    if i == 0 && k > 0 {
                        continue;
                    }
                    nodes.push((k, *f));
                }
            }
        }
        Some(n) => {
            // Spacing over the whole surface, then the node nearest to each section break is
            // moved onto it (AVL does the same) so that every strip lies within one interval.
            let total: f64 = lengths.iter().sum();
            let mut cum = vec![0.0];
            for l in &lengths {
                cum.push(cum.last().copied().unwrap_or(0.0) + l / total);
            }
            let mut t = surface.span_spacing.nodes(n);
            let mut snapped = vec![false; t.len()];
            snapped[0] = true;
            snapped[n] = true;
            for &c in &cum[1..cum.len() - 1] {
                let best = (0..t.len())
                    .filter(|&i| !snapped[i])
                    .min_by(|&i, &j| (t[i] - c).abs().total_cmp(&(t[j] - c).abs()));
                match best {
                    Some(i) => {
                        t[i] = c;
                        snapped[i] = true;
                    }
                    None => {
                        t.push(c);
                        snapped.push(true);
                    }
                }
            }
            let mut pairs: Vec<(f64, bool)> = t.into_iter().zip(snapped).collect();
            pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
            pairs.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-12);
            for (tt, _) in pairs {
                // Interval containing tt.
                let k = (0..lengths.len())
                    .find(|&k| tt <= cum[k + 1] + 1e-12)
                    .unwrap_or(lengths.len() - 1);
                let f = ((tt - cum[k]) / (cum[k + 1] - cum[k])).clamp(0.0, 1.0);
                nodes.push((k, f));
            }
        }
    }
    // Express interior breaks as the start of the next interval: a strip then always runs
    // from (k, f0) to either (k, f1) or the break (k + 1, 0).
    let last = lengths.len() - 1;
    nodes
        .into_iter()
        .map(|(k, f)| {
            if f >= 1.0 - 1e-12 && k < last {
                (k + 1, 0.0)
            } else {
                (k, f)
            }
        })
        .collect::<Vec<_>>()
}

/// Aft unit vector: chord lines are parallel to the body x axis, leading edge forward.
fn aft() -> Vec3 {
    Vec3::new(-1.0, 0.0, 0.0)
}

impl Lattice {
    /// Builds the lattice of a geometry (validating it first).
    pub fn build(geometry: &Geometry) -> Result<Lattice> {
        geometry.validate()?;
        let mut lattice = Lattice {
            panels: Vec::new(),
            strips: Vec::new(),
            surfaces: Vec::new(),
            controls: Vec::new(),
            typical_width: 0.0,
            mirror_partners: None,
            images: geometry.images,
            bodies: geometry.bodies.clone(),
        };
        let mut partner: Vec<Option<usize>> = Vec::new();
        for surface in &geometry.surfaces {
            for sec in &surface.sections {
                for c in &sec.controls {
                    if !lattice.controls.contains(&c.name) {
                        lattice.controls.push(c.name.clone());
                    }
                }
            }
        }
        // AVL's surface number (ainput.f: NSURF, images included; LNCOMP defaults to it).
        let mut avl_number = 0i64;
        for surface in &geometry.surfaces {
            let first_panel = lattice.panels.len();
            let first_strip = lattice.strips.len();
            match geometry.discretization {
                Discretization::Dynstab => lattice.add_surface(surface)?,
                Discretization::Avl => lattice.add_surface_avl(surface)?,
            }
            avl_number += 1;
            let component = surface.component.unwrap_or(avl_number);
            if let Some(s) = lattice.surfaces.last_mut() {
                s.component = component;
            }
            let n_new = lattice.panels.len() - first_panel;
            if let Some(y0) = surface.mirror_y {
                lattice.add_mirror(surface, first_panel, first_strip, y0);
                avl_number += 1;
                if let Some(s) = lattice.surfaces.last_mut() {
                    s.component = component;
                }
                // Images about a plane other than y = 0 are not mirror partners of the body.
                let pair = |i: usize| (y0 == 0.0).then_some(i);
                partner.extend((0..n_new).map(|i| pair(first_panel + n_new + i)));
                partner.extend((0..n_new).map(|i| pair(first_panel + i)));
            } else {
                partner.extend((first_panel..first_panel + n_new).map(|_| None));
            }
        }
        let widths: f64 = lattice.strips.iter().map(|s| (s.b - s.a).norm()).sum();
        lattice.typical_width = widths / lattice.strips.len().max(1) as f64;
        // Unmirrored panels are their own image if they lie in y = 0 with a normal along y.
        let tol = 1e-12 * lattice.typical_width;
        for (i, p) in lattice.panels.iter().enumerate() {
            if partner[i].is_none()
                && p.a.y.abs() <= tol
                && p.b.y.abs() <= tol
                && p.control_point.y.abs() <= tol
                && p.normal.x.abs() <= 1e-12
                && p.normal.z.abs() <= 1e-12
            {
                partner[i] = Some(i);
            }
        }
        lattice.mirror_partners = partner.into_iter().collect();
        Ok(lattice)
    }

    fn add_surface(&mut self, surface: &Surface) -> Result<()> {
        let secs = &surface.sections;
        let nodes = span_nodes(surface);
        let chord_nodes = surface.chord_spacing.nodes(surface.n_chord);
        let first_strip = self.strips.len();
        let surface_index = self.surfaces.len();
        for w in nodes.windows(2) {
            let (k0, f0) = w[0];
            let (k1, f1) = w[1];
            // A strip lies in one interval: (k, f0)..(k, f1), or ends exactly at the next break.
            let (k, u0, u1) = if k1 == k0 {
                (k0, f0, f1)
            } else {
                (k0, f0, 1.0)
            };
            if u1 <= u0 {
                continue;
            }
            let frame = StripFrame::new(surface, &secs[k], &secs[k + 1], u0, u1)?;
            let active = self.strip_controls(surface, &frame)?;
            let first_panel = self.panels.len();
            self.add_strip_panels(&frame, &chord_nodes, &active);
            self.strips.push(Strip {
                surface: surface_index,
                a: frame.le0 + aft() * (0.25 * frame.c0),
                b: frame.le1 + aft() * (0.25 * frame.c1),
                chord: frame.cm,
                edge_chords: [frame.c0, frame.c1],
                area: 0.5 * (frame.c0 + frame.c1) * frame.axis_len,
                first_panel,
                n_panels: surface.n_chord,
                quarter_chord: frame.lem + aft() * (0.25 * frame.cm),
                span_axis: frame.axis,
                polar: crate::geometry::ProfilePolar::interpolate(
                    frame.s0.profile_polar.as_ref(),
                    frame.s1.profile_polar.as_ref(),
                    frame.um,
                ),
            });
        }
        self.surfaces.push(LatticeSurface {
            name: surface.name.clone(),
            first_strip,
            n_strips: self.strips.len() - first_strip,
            no_wake: surface.no_wake,
            no_load: surface.no_load,
            no_albe: surface.no_albe,
            component: 0,
        });
        Ok(())
    }

    /// Controls active on a strip: those declared on both bounding sections, with the hinge
    /// position, gain and unit hinge axis interpolated to the strip's mid-span.
    fn strip_controls(&self, surface: &Surface, f: &StripFrame) -> Result<Vec<ActiveControl>> {
        let (s0, s1, um) = (f.s0, f.s1, f.um);
        let mut active = Vec::new();
        for c0d in &s0.controls {
            let Some(c1d) = s1.controls.iter().find(|c| c.name == c0d.name) else {
                continue;
            };
            let index = self
                .controls
                .iter()
                .position(|n| *n == c0d.name)
                .unwrap_or(0); // collected in build()
            let hinge = match c0d.hinge_axis {
                Some(h) if v(&h).norm() > 0.0 => v(&h).normalize(),
                _ => {
                    let h0 = v(&s0.leading_edge) + aft() * (c0d.x_hinge * s0.chord);
                    let h1 = v(&s1.leading_edge) + aft() * (c1d.x_hinge * s1.chord);
                    let d = h1 - h0;
                    if d.norm() <= 0.0 {
                        return Err(Error::InvalidInput(format!(
                            "surface '{}', control '{}': hinge line has zero length",
                            surface.name, c0d.name
                        )));
                    }
                    d.normalize()
                }
            };
            active.push(ActiveControl {
                index,
                x_hinge: c0d.x_hinge * (1.0 - um) + c1d.x_hinge * um,
                gain: c0d.gain * (1.0 - um) + c1d.gain * um,
                hinge,
            });
        }
        Ok(active)
    }

    /// The chordwise panels of one strip (the strip itself is pushed next, at index
    /// `self.strips.len()`).
    fn add_strip_panels(&mut self, f: &StripFrame, chord_nodes: &[f64], active: &[ActiveControl]) {
        let (s0, s1, um) = (f.s0, f.s1, f.um);
        let strip_index = self.strips.len();
        for i in 0..chord_nodes.len() - 1 {
            let (x0, x1) = (chord_nodes[i], chord_nodes[i + 1]);
            let xq = x0 + 0.25 * (x1 - x0);
            let xc = x0 + 0.75 * (x1 - x0);
            let a = f.le0 + aft() * (xq * f.c0);
            let b = f.le1 + aft() * (xq * f.c1);
            let cp = f.lem + aft() * (xc * f.cm);
            // Camber slope interpolated between the sections (as AVL), applied as a
            // leading-edge-down rotation by atan(dz/dx) of the local camber-line direction.
            let slope = s0.camber.slope(xc) * (1.0 - um) + s1.camber.slope(xc) * um;
            let angle = f.incidence - slope.atan();
            // The (thin) surface contains both the rotated camber-line direction and the
            // bound leg, so its normal is their cross product (AVL's construction). Rotating
            // the unswept strip normal n0 instead ignores the bound leg's sweep: on a swept
            // or tapered cambered/twisted strip that normal is not perpendicular to the bound
            // leg and tilts sideways, which changed Cl_beta by 4–12 % against AVL.
            let camber_dir = rotate(&aft(), &f.axis, angle);
            let normal = match camber_dir.cross(&(b - a)).try_normalize(0.0) {
                Some(n) => n,
                None => rotate(&f.n0, &f.axis, angle),
            };
            let area = 0.5 * (f.c0 + f.c1) * (x1 - x0) * f.axis_len;
            self.panels.push(Panel {
                a,
                b,
                force_point: (a + b) * 0.5,
                control_point: cp,
                normal,
                area,
                strip: strip_index,
                controls: control_effects(active, x0, x1, &normal),
                corners: [
                    f.le0 + aft() * (x0 * f.c0),
                    f.le1 + aft() * (x0 * f.c1),
                    f.le1 + aft() * (x1 * f.c1),
                    f.le0 + aft() * (x1 * f.c0),
                ],
            });
        }
    }
    /// Appends the mirror image about y = 0 of the surface just added. Positions and normals
    /// mirror as polar vectors; a control's normal change mirrors too and is multiplied by
    /// the section's duplicate sign (AVL's SgnDup), so SgnDup = +1 deflects both sides alike.
    fn add_mirror(&mut self, surface: &Surface, first_panel: usize, first_strip: usize, y0: f64) {
        let n_panels = self.panels.len() - first_panel;
        let n_strips = self.strips.len() - first_strip;
        let sgn: std::collections::HashMap<&str, f64> = surface
            .sections
            .iter()
            .flat_map(|s| s.controls.iter())
            .map(|c| (c.name.as_str(), c.sign_duplicate))
            .collect();
        let surface_index = self.surfaces.len();
        let strip_offset = n_strips;
        for k in 0..n_strips {
            let s = self.strips[first_strip + k].clone();
            self.strips.push(Strip {
                surface: surface_index,
                a: reflect(&s.a, y0),
                b: reflect(&s.b, y0),
                first_panel: s.first_panel + n_panels,
                quarter_chord: reflect(&s.quarter_chord, y0),
                // AVL's image strip runs from the image of end 2 to that of end 1.
                span_axis: -mirror(&s.span_axis),
                ..s
            });
        }
        for i in 0..n_panels {
            let p = self.panels[first_panel + i].clone();
            let controls = p
                .controls
                .iter()
                .map(|c| {
                    let g = sgn
                        .get(self.controls[c.control].as_str())
                        .copied()
                        .unwrap_or(1.0);
                    // A mirrored rotation is the rotation about the mirrored axis (as a polar
                    // vector) by the opposite angle: hence the minus sign on `rotation`.
                    ControlEffect {
                        control: c.control,
                        d_normal: mirror(&c.d_normal) * g,
                        rotation: -mirror(&c.rotation) * g,
                    }
                })
                .collect();
            self.panels.push(Panel {
                a: reflect(&p.a, y0),
                b: reflect(&p.b, y0),
                force_point: reflect(&p.force_point, y0),
                control_point: reflect(&p.control_point, y0),
                normal: mirror(&p.normal),
                area: p.area,
                strip: p.strip + strip_offset,
                controls,
                corners: p.corners.map(|c| reflect(&c, y0)),
            });
        }
        self.surfaces.push(LatticeSurface {
            name: format!("{} (mirror)", surface.name),
            first_strip: first_strip + n_strips,
            n_strips,
            no_wake: surface.no_wake,
            no_load: surface.no_load,
            no_albe: surface.no_albe,
            component: 0,
        });
    }

    /// Number of vortices (unknowns).
    pub fn len(&self) -> usize {
        self.panels.len()
    }

    /// True when the lattice has no panels.
    pub fn is_empty(&self) -> bool {
        self.panels.is_empty()
    }

    /// The lattice moved rigidly by `pose` (for a body moving in time). Normals and control
    /// effects rotate with the body.
    pub fn transformed(&self, pose: &Pose) -> Lattice {
        let mut out = self.clone();
        // A general pose breaks the mirror symmetry about the body's y = 0 plane.
        out.mirror_partners = None;
        for p in &mut out.panels {
            p.a = pose.point(&p.a);
            p.b = pose.point(&p.b);
            p.control_point = pose.point(&p.control_point);
            p.normal = pose.vector(&p.normal);
            p.force_point = pose.point(&p.force_point);
            p.corners = p.corners.map(|c| pose.point(&c));
            for c in &mut p.controls {
                c.d_normal = pose.vector(&c.d_normal);
                c.rotation = pose.vector(&c.rotation);
            }
        }
        for b in &mut out.bodies {
            for p in &mut b.nodes {
                let q = pose.point(&v(p));
                *p = [q.x, q.y, q.z];
            }
        }
        for s in &mut out.strips {
            s.a = pose.point(&s.a);
            s.b = pose.point(&s.b);
            s.quarter_chord = pose.point(&s.quarter_chord);
            s.span_axis = pose.vector(&s.span_axis);
        }
        out
    }
}
