//! Aircraft geometry for the aerodynamic solvers: lifting surfaces, sections, camber, controls,
//! panel spacing, and the vortex lattice built from them.
//!
//! | module | what |
//! |---|---|
//! | [`surface`] | surfaces made of sections, control surfaces |
//! | [`body`] | slender bodies (AVL's BODY: source/doublet line nodes and radii) |
//! | [`camber`] | mean lines: flat, NACA 4-digit, airfoil coordinate files |
//! | [`spacing`] | uniform / cosine / sine panel spacing (AVL's parameter) |
//! | [`lattice`] | the horseshoe lattice (geometry only, movable with a [`lattice::Pose`]) |
//! | [`examples`] | analytic example wings built in code |
//! | [`transform`] | a surface's dihedral, sweep, incidence, span, chord, position; a section's fields (design studies) |
//!
//! Everything is in body axes (x forward, y right, z down), metres and radians. This module
//! holds no file format: AVL files (x aft, z up), dynstab's geometry TOML, airfoil coordinate
//! files and the built-in named geometries are read by the `io` module, which builds these
//! types (`io::load_geometry` picks the reader).

pub mod body;
pub mod camber;
pub mod camber_avl;
pub mod coarsen;
pub mod examples;
pub mod lattice;
pub mod polar;
pub mod spacing;
pub mod summary;
pub mod surface;
pub mod transform;

pub use body::Body;
pub use camber::Camber;
pub use lattice::{Lattice, Pose};
pub use polar::ProfilePolar;
pub use spacing::Spacing;
pub use surface::{ControlDef, Section, Surface};

use crate::{Error, Result};

/// Reference quantities for the coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// Reference area S, m².
    pub area: f64,
    /// Reference chord c (for Cm and q̂), m.
    pub chord: f64,
    /// Reference span b (for Cl, Cn, p̂, r̂), m.
    pub span: f64,
    /// Moment reference point (CG), body axes, m.
    pub point: [f64; 3],
}

/// The rules by which a geometry is cut into its vortex lattice.
///
/// Both put one horseshoe per panel with its bound leg on the panel's quarter-chord line and
/// rotate normals for incidence and camber; they differ in where strips, vortices and control
/// points go (docs/vlm.md, "Discretization"):
///
/// | | dynstab | AVL |
/// |---|---|---|
/// | chordwise | nodes by [`Spacing::nodes`], vortex at ¼ and control point at ¾ of each panel | AVL's `CSPACER`: quarter-steps of the blended law, control point at ¼ + CLAF/2 |
/// | spanwise | nodes by [`Spacing::nodes`], control point at strip mid-span | AVL's `SPACER` with 2N+1 points: edges at odd, control line at even points |
/// | surface Nspan | nearest node snapped onto each section break | AVL's "fudge": nodes between breaks rescaled |
/// | incidence | linear in span | atan2 of chord-weighted c·sin, c·cos |
/// | camber slope | linear in span | chord-weighted, Akima-interpolated slope tables |
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Discretization {
    /// dynstab's own rules (geometry TOML, built-in geometries).
    #[default]
    Dynstab,
    /// AVL's rules, exactly as AVL 3.x builds its lattice (`.avl` files).
    Avl,
}

/// What an image plane of the flow is (AVL's iYsym / iZsym sign).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImagePlane {
    /// A solid wall (AVL +1): the flow is mirror-symmetric about the plane, no flow through it.
    /// The image vortices are the mirror image of the real ones (ground effect for z).
    Wall,
    /// A free surface (AVL −1): the flow is mirror-antisymmetric, no tangential flow along the
    /// plane (the images have the opposite sense).
    FreeSurface,
}

impl ImagePlane {
    /// AVL's flag: +1 for a wall, −1 for a free surface.
    pub fn sign(self) -> f64 {
        match self {
            ImagePlane::Wall => 1.0,
            ImagePlane::FreeSurface => -1.0,
        }
    }
}

/// Planes of flow symmetry represented by image vortices, as AVL's header line
/// `iYsym iZsym Zsym` defines them (Drela & Youngren, AVL user guide; `VVOR` in AVL's `aic.f`):
/// every horseshoe gets an image in each plane, and one in both when both are set.
///
/// With a y image the geometry is the half (y ≥ 0) of a configuration; AVL (and dynstab) then
/// report for [`ImagePlane::Wall`] the symmetric forces doubled and the lateral ones (CY, Cl,
/// Cn and all their derivatives) as zero, and for [`ImagePlane::FreeSurface`] the loads of the
/// real half only (docs/vlm.md, "Image planes").
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Images {
    /// Image in the plane y = 0 (AVL's iYsym; AVL fixes Ysym = 0).
    pub y: Option<ImagePlane>,
    /// Image in the plane z = `z_plane` (AVL's iZsym): a ground plane for a wall.
    pub z: Option<ImagePlane>,
    /// Body z of the z image plane, m (AVL's Zsym, sign changed: body z is down).
    pub z_plane: f64,
}

impl Images {
    /// True when no image plane is set.
    pub fn is_none(&self) -> bool {
        self.y.is_none() && self.z.is_none()
    }
}

/// A whole aircraft geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    /// Name (AVL title).
    pub name: String,
    /// Default Mach number for the analysis.
    pub mach: f64,
    /// Profile drag coefficient added to the induced drag (AVL CDp), reported as CD0.
    pub cd_profile: f64,
    /// Reference values.
    pub reference: Reference,
    /// Lifting surfaces.
    pub surfaces: Vec<Surface>,
    /// Remarks from reading (inputs that were read but are not used), shown to the user.
    pub notes: Vec<String>,
    /// How the lattice is built from the surfaces.
    pub discretization: Discretization,
    /// Image planes of the flow (AVL's iYsym, iZsym, Zsym); none by default.
    pub images: Images,
    /// Slender bodies (AVL's BODY), modelled by source + doublet lines; none by default.
    pub bodies: Vec<Body>,
}

impl Geometry {
    /// Checks every value is usable before a lattice is built.
    pub fn validate(&self) -> Result<()> {
        let r = &self.reference;
        for (name, value) in [
            ("reference area", r.area),
            ("reference chord", r.chord),
            ("reference span", r.span),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::InvalidInput(format!(
                    "{name} must be a positive number, got {value}"
                )));
            }
        }
        if r.point.iter().any(|x| !x.is_finite()) {
            return Err(Error::InvalidInput(format!(
                "moment reference point must be finite, got {:?}",
                r.point
            )));
        }
        if !(self.mach.is_finite() && (0.0..1.0).contains(&self.mach)) {
            return Err(Error::Physics(format!(
                "Mach {} is outside the subsonic range [0, 1) of the Prandtl–Glauert vortex lattice",
                self.mach
            )));
        }
        if !self.cd_profile.is_finite() {
            return Err(Error::InvalidInput(format!(
                "profile drag CDp must be finite, got {}",
                self.cd_profile
            )));
        }
        if !self.images.z_plane.is_finite() {
            return Err(Error::InvalidInput(format!(
                "image plane height (AVL Zsym, TOML images.z_plane) must be finite, got {}",
                self.images.z_plane
            )));
        }
        if self.images.y.is_some()
            && let Some(s) = self.surfaces.iter().find(|s| s.mirror_y == Some(0.0))
        {
            return Err(Error::InvalidInput(format!(
                "surface '{}' is mirrored about y = 0 and the geometry has an image plane at y = 0: \
                 both describe the same image (AVL refuses this too); use one or the other",
                s.name
            )));
        }
        for b in &self.bodies {
            b.validate()?;
        }
        if self.surfaces.is_empty() {
            // A body alone has no vortex either: AVL's own solver fails on it (an LU of size 0).
            return Err(Error::InvalidInput(format!(
                "geometry '{}' has no lifting surfaces (a slender body alone gives the lattice no vortex; AVL cannot solve it either)",
                self.name
            )));
        }
        for s in &self.surfaces {
            s.validate_rules(self.discretization)?;
        }
        self.check_image_planes()
    }

    /// Refuses a lifting surface (or its YDUPLICATE copy) that crosses an image plane — points
    /// strictly on both sides — or has a section interval lying in it. The images model a flow
    /// that is mirror-symmetric (or antisymmetric) about the plane with the real geometry on
    /// one side: a surface across the plane overlaps its own image (the lattice then gives
    /// numbers such as CL_α −106 with no error), and one in the plane coincides with it. A
    /// surface that only touches the plane is legitimate: a half wing with its root at y = 0
    /// beside iYsym's wall, or a fin standing on a ground or wall plane (AVL's own examples
    /// model half geometries and tunnel walls this way). Since incidence and camber rotate the
    /// normals only, the panels' corners lie on the ruled surface through the sections'
    /// leading and trailing edges, which share each section's y and z: the sections' leading
    /// edges bound the surface's y and z.
    pub fn check_image_planes(&self) -> Result<()> {
        let r = &self.reference;
        let scale = r.span.max(r.chord).max(self.images.z_plane.abs());
        let tol = 1e-9 * scale;
        let kind = |p: ImagePlane| match p {
            ImagePlane::Wall => "a wall plane",
            ImagePlane::FreeSurface => "a free-surface plane",
        };
        let mut planes: Vec<(usize, f64, String)> = Vec::new();
        if let Some(p) = self.images.y {
            planes.push((
                1,
                0.0,
                format!(
                    "the image plane y = 0 (AVL iYsym = {}, TOML images.y; {})",
                    p.sign(),
                    kind(p)
                ),
            ));
        }
        if let Some(p) = self.images.z {
            // + 0.0 prints a plane at −0.0 as 0.
            let z = self.images.z_plane + 0.0;
            planes.push((
                2,
                z,
                format!(
                    "the image plane at body z = {z} (AVL iZsym = {}, Zsym = {}; TOML \
                     images.z_plane; {})",
                    p.sign(),
                    -z + 0.0,
                    kind(p)
                ),
            ));
        }
        for s in &self.surfaces {
            let mut copies = vec![(
                "",
                s.sections
                    .iter()
                    .map(|x| x.leading_edge)
                    .collect::<Vec<_>>(),
            )];
            if let Some(y0) = s.mirror_y {
                copies.push((
                    " (its YDUPLICATE copy)",
                    s.sections
                        .iter()
                        .map(|x| {
                            let [px, py, pz] = x.leading_edge;
                            [px, 2.0 * y0 - py, pz]
                        })
                        .collect(),
                ));
            }
            for (axis, at, plane) in &planes {
                for (copy, points) in &copies {
                    let d: Vec<f64> = points.iter().map(|p| p[*axis] - at).collect();
                    let above = d.iter().position(|&x| x > tol);
                    let below = d.iter().position(|&x| x < -tol);
                    if let (Some(i), Some(j)) = (above, below) {
                        let (i, j) = (i.min(j) + 1, i.max(j) + 1);
                        return Err(Error::InvalidInput(format!(
                            "surface '{}'{copy} crosses {plane}: its sections {i} and {j} lie on \
                             opposite sides, so it overlaps its own image; the images model a \
                             geometry wholly on one side of the plane (it may touch it): move \
                             the plane or the surface, or remove the image",
                            s.name
                        )));
                    }
                    if let Some(k) = d.windows(2).position(|w| w.iter().all(|x| x.abs() <= tol)) {
                        return Err(Error::InvalidInput(format!(
                            "surface '{}'{copy} lies in {plane} between its sections {} and {}: \
                             its image coincides with it (no load by symmetry, and a singular \
                             system); remove it or the image",
                            s.name,
                            k + 1,
                            k + 2
                        )));
                    }
                }
            }
        }
        Ok(())
    }

    /// The number of vortices the lattice will have (within a few: spanwise nodes snapped to
    /// section breaks can add strips), computed without building it.
    pub fn vortex_count(&self) -> usize {
        usize::try_from(self.vortex_count_exact()).unwrap_or(usize::MAX)
    }

    /// [`Geometry::vortex_count`] without saturation (panel counts from a file can multiply past
    /// `usize`), for memory estimates that must tell two huge lattices apart.
    pub fn vortex_count_exact(&self) -> u128 {
        self.surfaces
            .iter()
            .map(|s| {
                let span = s.n_span.map_or_else(
                    || {
                        s.sections[..s.sections.len().saturating_sub(1)]
                            .iter()
                            .map(|x| x.n_span.unwrap_or(1) as u128)
                            .sum::<u128>()
                    },
                    |n| n as u128,
                );
                let copies = if s.mirror_y.is_some() { 2 } else { 1 };
                (s.n_chord as u128) * span * copies
            })
            .sum()
    }

    /// The same geometry with every length multiplied by `k` (areas by k²).
    pub fn scaled(&self, k: f64) -> Geometry {
        let mut g = self.clone();
        g.reference.area *= k * k;
        g.reference.chord *= k;
        g.reference.span *= k;
        g.reference.point = g.reference.point.map(|x| x * k);
        g.images.z_plane *= k;
        g.bodies = g.bodies.iter().map(|b| b.scaled(k)).collect();
        for s in &mut g.surfaces {
            s.mirror_y = s.mirror_y.map(|y| y * k);
            for sec in &mut s.sections {
                sec.leading_edge = sec.leading_edge.map(|x| x * k);
                sec.chord *= k;
            }
        }
        g
    }

    /// The mirror image about the plane y = 0 (left and right exchanged).
    ///
    /// Incidence, camber and default hinge axes are defined relative to the section order
    /// (AVL's rule), so the image lists each surface's sections in reverse order: the
    /// section-order direction of the image is then −M·s for the original direction s, which
    /// is exactly what maps a right-handed rotation onto its mirror image (a rotation by θ about
    /// s mirrors to a rotation by θ about −M·s). Per-interval panel counts move with their
    /// intervals and spacing laws are reversed (parameter −s).
    pub fn mirrored(&self) -> Geometry {
        let mut g = self.clone();
        g.reference.point[1] = -g.reference.point[1];
        for b in &mut g.bodies {
            for p in &mut b.nodes {
                p[1] = -p[1];
            }
        }
        for s in &mut g.surfaces {
            let n = s.sections.len();
            let counts: Vec<(Option<usize>, Spacing)> = s
                .sections
                .iter()
                .map(|x| (x.n_span, x.span_spacing))
                .collect();
            s.sections.reverse();
            for (j, sec) in s.sections.iter_mut().enumerate() {
                sec.leading_edge[1] = -sec.leading_edge[1];
                // Interval j → j+1 of the image is the original interval n−2−j → n−1−j.
                let (count, spacing) = if j + 1 < n {
                    counts[n - 2 - j]
                } else {
                    (None, Spacing::COSINE)
                };
                sec.n_span = count;
                sec.span_spacing = Spacing(-spacing.0);
                for c in &mut sec.controls {
                    // An explicit axis h maps to −M·h = (−hx, hy, −hz).
                    c.hinge_axis = c.hinge_axis.map(|h| [-h[0], h[1], -h[2]]);
                }
            }
            s.span_spacing = Spacing(-s.span_spacing.0);
        }
        g
    }
}
