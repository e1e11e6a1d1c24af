//! Slender bodies in the steady lattice: AVL's line source + doublet model (Drela & Youngren,
//! AVL 3.x: `aic.f` `SRDSET`, `VSRD`, `SRDVELC`; `asetup.f` `GUCALC`, `GDCALC`, `VELSUM`;
//! `aero.f` `BDFORC`; read in OptVL 2.5.0's copy, whose numbers the tests compare with).
//!
//! Each body is a line of straight segments between its nodes ([`crate::geometry::Body`]).
//! By slender-body theory (Munk, *The aerodynamic forces on airship hulls*, NACA Report 184,
//! 1924) the axial component of the air velocity U relative to a segment
//! with unit direction ê is carried by a line source whose total strength is the change of the
//! cross-section area along it, σ = Δ(πr²)·(U·ê), and the cross-flow U⊥ = U − (U·ê)ê by a line
//! doublet of total strength μ = 2·(π r̄²)·L·U⊥ (r̄² the mean of the end radii squared, L the
//! segment length). With U the air velocity of each unit state (u, v, w; p, q, r about the
//! reference point, taken at the segment's midpoint) the strengths are linear in the state,
//! so every right-hand side gets its own body velocity.
//!
//! The velocity of a segment at a point is that of a uniform line source / doublet with a
//! finite core, rc = SRCORE·(mean radius) (AVL's `SRDVELC`, SRCORE = 1 by default, as here).
//! It enters the flow-tangency right-hand sides at the control points (the body's velocity
//! added to the free stream, AVL's `WCSRD_U`) and the local velocity of the Kutta–Joukowski
//! forces at the bound legs (`WVSRD_U`). The body's own load is AVL's `BDFORC`: on each
//! segment F = U⊥·σ (the cross-flow times the source strength: zero in uniform flow for a
//! body closed at both ends, leaving Munk's moment), with U the free stream plus rotation only
//! (the lattice's induced velocities do not act on the body), and its moment about the
//! reference point at the segment midpoint. The Trefftz plane does not see the bodies (AVL's
//! `TPFORC`). Image planes reflect each segment as AVL's `VSRD` does: a source stays a source,
//! the doublet's component normal to the plane changes sign, times iYsym / iZsym; with a wall
//! image in y = 0, a body whose first node lies on the plane uses half its area (its image
//! supplies the other half, AVL's `SRDSET`).
//!
//! Prandtl–Glauert as AVL: x distances and the x component of U divided by β, the velocity's
//! x component divided by β. (At M > 0 AVL's body-force derivatives omit the 1/β on U's x
//! component, so they are not the derivatives of its own body force; dynstab's are. Every
//! AVL file with a BODY in the distribution is at Mach 0, where the two agree.)

use super::RateModel;
use crate::geometry::lattice::{Lattice, Vec3};
use crate::geometry::{ImagePlane, Images};

/// AVL's default source/doublet core radius as a fraction of the body radius (`SRCORE`,
/// `ainput.f`; the CORE keyword would change it, dynstab does not read that keyword).
pub const SOURCE_CORE: f64 = 1.0;

/// Number of unit states (u, v, w, p, q, r) the strengths are formed for.
const STATES: usize = 6;

/// One source/doublet segment with its strengths per unit state.
#[derive(Debug, Clone)]
struct Segment {
    a: Vec3,
    b: Vec3,
    /// Core radius, m.
    core: f64,
    /// Midpoint minus the reference point (moment arm), m.
    arm: Vec3,
    /// Unit vector along the segment in the Prandtl–Glauert space (zero for a zero-length
    /// segment).
    e: Vec3,
    /// Area change along the segment π(r_b² − r_a²), halved on a wall plane.
    d_area: f64,
    /// Air velocity of each unit state at the midpoint (x divided by β).
    u: [Vec3; STATES],
    /// Source strength per unit state.
    src: [f64; STATES],
    /// Doublet strength (vector) per unit state.
    dbl: [Vec3; STATES],
}

/// The bodies' source/doublet lines at one Mach number and reference point.
#[derive(Debug, Clone)]
pub(crate) struct BodyFlow {
    segments: Vec<Segment>,
    images: Images,
    beta: f64,
}

/// The images of a segment: (mirror y, mirror z, factor), the real one first (AVL's `VSRD`).
fn copies(images: &Images) -> Vec<(bool, bool, f64)> {
    let fy = images.y.map(ImagePlane::sign);
    let fz = images.z.map(ImagePlane::sign);
    let mut out = vec![(false, false, 1.0)];
    if let Some(fy) = fy {
        out.push((true, false, fy));
    }
    if let Some(fz) = fz {
        out.push((false, true, fz));
        if let Some(fy) = fy {
            out.push((true, true, fy * fz));
        }
    }
    out
}

impl BodyFlow {
    /// The strengths per unit state (AVL's `SRDSET`), `None` when the lattice has no body.
    /// Unit states as dynstab's right-hand sides: body velocity +x̂, +ŷ, +ẑ (air velocity
    /// the opposite) and unit body rates about `r_ref` (air velocity from `rates`).
    pub fn new(lattice: &Lattice, r_ref: &Vec3, beta: f64, rates: &RateModel) -> Option<BodyFlow> {
        if lattice.bodies.is_empty() {
            return None;
        }
        let pi = std::f64::consts::PI;
        let mut segments = Vec::new();
        for body in &lattice.bodies {
            let nodes: Vec<Vec3> = body
                .nodes
                .iter()
                .map(|p| Vec3::new(p[0], p[1], p[2]))
                .collect();
            let first = nodes[0];
            let length = (nodes[nodes.len() - 1].x - first.x).abs();
            // A body on the wall plane y = 0 (its first node there): its image is the other
            // half, so each half carries half the area (AVL's SDFAC).
            let half = lattice.images.y == Some(ImagePlane::Wall) && first.y <= 1e-3 * length;
            let fac = if half { 0.5 } else { 1.0 };
            for i in 0..nodes.len() - 1 {
                let (a, b) = (nodes[i], nodes[i + 1]);
                let (ra, rb) = (body.radii[i], body.radii[i + 1]);
                let d = Vec3::new((b.x - a.x) / beta, b.y - a.y, b.z - a.z);
                let len = d.norm();
                let e = if len == 0.0 { Vec3::zeros() } else { d / len };
                let d_area = pi * (rb * rb - ra * ra) * fac;
                let avg_area = pi * 0.5 * (rb * rb + ra * ra) * fac;
                let mid = (a + b) * 0.5;
                let mut u = [Vec3::zeros(); STATES];
                let mut src = [0.0; STATES];
                let mut dbl = [Vec3::zeros(); STATES];
                for c in 0..STATES {
                    let mut v = if c < 3 {
                        let mut v = Vec3::zeros();
                        v[c] = -1.0;
                        v
                    } else {
                        rates.velocity(c - 3, &mid, r_ref)
                    };
                    v.x /= beta;
                    let us = v.dot(&e);
                    u[c] = v;
                    src[c] = d_area * us;
                    dbl[c] = (v - e * us) * (2.0 * avg_area * len);
                }
                let r_avg = (0.5 * (ra * ra + rb * rb)).sqrt();
                segments.push(Segment {
                    a,
                    b,
                    core: SOURCE_CORE * r_avg,
                    arm: mid - r_ref,
                    e,
                    d_area,
                    u,
                    src,
                    dbl,
                });
            }
        }
        Some(BodyFlow {
            segments,
            images: lattice.images,
            beta,
        })
    }

    /// Velocity of the bodies at each point per unit state (AVL's `VSRD`), body axes.
    pub fn velocities(&self, points: &[Vec3]) -> Vec<[Vec3; STATES]> {
        let copies = copies(&self.images);
        let z0 = self.images.z_plane;
        points
            .iter()
            .map(|p| {
                let mut w = [Vec3::zeros(); STATES];
                for s in &self.segments {
                    for &(my, mz, f) in &copies {
                        let image = |q: &Vec3| {
                            Vec3::new(
                                q.x,
                                if my { -q.y } else { q.y },
                                if mz { 2.0 * z0 - q.z } else { q.z },
                            )
                        };
                        let (vs, vd) =
                            line_velocity(p, &image(&s.a), &image(&s.b), self.beta, s.core);
                        for ((wc, src), d) in w.iter_mut().zip(&s.src).zip(&s.dbl) {
                            // The image's doublet: its component normal to the plane reversed.
                            let d = Vec3::new(
                                d.x,
                                if my { -d.y } else { d.y },
                                if mz { -d.z } else { d.z },
                            );
                            *wc += (vs * *src + vd * d) * f;
                        }
                    }
                }
                w
            })
            .collect()
    }

    /// Adds the bodies' velocity at the control points to dynstab's right-hand sides
    /// (`stages::right_hand_sides`): b = −(V_rel + W)·n for the unit states (columns 0..6) and
    /// −(V_rel + W(α, β))·∂n/∂δ for each control (column 6 + control), W(α, β) the bodies'
    /// velocity at the condition's unit body velocity `d0` (AVL's `GUCALC`, `GDCALC`: every
    /// control point, NOALBE ones included).
    pub fn add_to_rhs(&self, lattice: &Lattice, d0: &Vec3, rhs: &mut [f64], n: usize) {
        let points: Vec<Vec3> = lattice.panels.iter().map(|p| p.control_point).collect();
        let w = self.velocities(&points);
        for (i, p) in lattice.panels.iter().enumerate() {
            for c in 0..STATES {
                rhs[c * n + i] -= w[i][c].dot(&p.normal);
            }
            let w0 = w[i][0] * d0.x + w[i][1] * d0.y + w[i][2] * d0.z;
            for eff in &p.controls {
                rhs[(STATES + eff.control) * n + i] -= w0.dot(&eff.d_normal);
            }
        }
    }

    /// As [`BodyFlow::add_to_rhs`] for the run-case solver's columns: state s in column s,
    /// control c times state s in column 6(1 + c) + s (`constraints`).
    pub fn add_to_rhs_per_state(&self, lattice: &Lattice, rhs: &mut [f64], n: usize) {
        let points: Vec<Vec3> = lattice.panels.iter().map(|p| p.control_point).collect();
        let w = self.velocities(&points);
        for (i, p) in lattice.panels.iter().enumerate() {
            for s in 0..STATES {
                rhs[s * n + i] -= w[i][s].dot(&p.normal);
                for eff in &p.controls {
                    rhs[(STATES * (1 + eff.control) + s) * n + i] -= w[i][s].dot(&eff.d_normal);
                }
            }
        }
    }

    /// Adds the bodies' velocity at every panel's force point to the bound-leg velocities
    /// `ub[j * k + c]` of the unit-state columns c < 6 (AVL's `WVSRD_U` in `VELSUM`).
    pub fn add_to_bound_velocities(&self, lattice: &Lattice, ub: &mut [Vec3], k: usize) {
        let points: Vec<Vec3> = lattice.panels.iter().map(|p| p.force_point).collect();
        let w = self.velocities(&points);
        for (j, wj) in w.iter().enumerate() {
            for (c, v) in wj.iter().enumerate() {
                ub[j * k + c] += v;
            }
        }
    }

    /// The bodies' force and moment about the reference point at the state `x` (unit-state
    /// weights: body velocity and rates), ρ = V = 1 (AVL's `BDFORC`).
    pub fn loads(&self, x: &[f64; STATES]) -> (Vec3, Vec3) {
        let (mut force, mut moment) = (Vec3::zeros(), Vec3::zeros());
        for s in &self.segments {
            let u: Vec3 = (0..STATES).map(|c| s.u[c] * x[c]).sum();
            let us = u.dot(&s.e);
            let f = (u - s.e * us) * (s.d_area * us);
            force += f;
            moment += s.arm.cross(&f);
        }
        (force, moment)
    }

    /// Derivatives of [`BodyFlow::loads`] with respect to each unit-state weight at `x`.
    pub fn load_derivatives(&self, x: &[f64; STATES]) -> ([Vec3; STATES], [Vec3; STATES]) {
        let mut df = [Vec3::zeros(); STATES];
        let mut dm = [Vec3::zeros(); STATES];
        for s in &self.segments {
            let u: Vec3 = (0..STATES).map(|c| s.u[c] * x[c]).sum();
            let us = u.dot(&s.e);
            let un = u - s.e * us;
            let src = s.d_area * us;
            for c in 0..STATES {
                let un_c = s.u[c] - s.e * s.u[c].dot(&s.e);
                let f = un * s.src[c] + un_c * src;
                df[c] += f;
                dm[c] += s.arm.cross(&f);
            }
        }
        (df, dm)
    }
}

/// Velocity at `p` of a uniform unit line source from `a` to `b` and (columns) of unit line
/// doublets along x, y, z, with core radius `core` (AVL's `SRDVELC`: the line-source velocity
/// with the squared distances to the line and to its end points each increased by rc², and its
/// gradient with respect to the source position). A unit
/// doublet along μ is AVL's: source behind, sink ahead along μ. Distances in x are divided by
/// β, the velocity's x component too.
fn line_velocity(
    p: &Vec3,
    a: &Vec3,
    b: &Vec3,
    beta: f64,
    core: f64,
) -> (Vec3, nalgebra::Matrix3<f64>) {
    let r1 = Vec3::new((a.x - p.x) / beta, a.y - p.y, a.z - p.z);
    let r2 = Vec3::new((b.x - p.x) / beta, b.y - p.y, b.z - p.z);
    let rcsq = core * core;
    let (r1sq, r2sq) = (r1.norm_squared(), r2.norm_squared());
    let (r1e, r2e) = ((r1sq + rcsq).sqrt(), (r2sq + rcsq).sqrt());
    let rdr = r1.dot(&r2);
    let xdx = r1.cross(&r2).norm_squared();
    let all = r1sq + r2sq - 2.0 * rdr;
    let den = rcsq * all + xdx;
    let ai1 = ((rdr + rcsq) / r1e - r2e) / den;
    let ai2 = ((rdr + rcsq) / r2e - r1e) / den;
    let mut vs = r1 * ai1 + r2 * ai2;
    let mut vd = nalgebra::Matrix3::zeros();
    for k in 0..3 {
        let rr1 = (r1[k] + r2[k]) / r1e - r1[k] * (rdr + rcsq) / (r1e * r1e * r1e) - r2[k] / r2e;
        let rr2 = (r1[k] + r2[k]) / r2e - r2[k] * (rdr + rcsq) / (r2e * r2e * r2e) - r1[k] / r1e;
        let rrt = 2.0 * r1[k] * (r2sq - rdr) + 2.0 * r2[k] * (r1sq - rdr);
        let aj1 = (rr1 - ai1 * rrt) / den;
        let aj2 = (rr2 - ai2 * rrt) / den;
        for j in 0..3 {
            vd[(k, j)] = -aj1 * r1[j] - aj2 * r2[j];
        }
        vd[(k, k)] -= ai1 + ai2;
    }
    let pi4inv = 0.25 / std::f64::consts::PI;
    vs *= pi4inv;
    vd *= pi4inv;
    vs.x /= beta;
    for j in 0..3 {
        vd[(0, j)] /= beta;
    }
    (vs, vd)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Far from a short source segment its velocity is that of a point source of the same
    /// total strength: q/(4π r²) radially outward (here with no core).
    #[test]
    fn a_short_segment_far_away_is_a_point_source() {
        let a = Vec3::new(-0.005, 0.0, 0.0);
        let b = Vec3::new(0.005, 0.0, 0.0);
        let p = Vec3::new(1.0, 2.0, -2.0);
        let (vs, vd) = line_velocity(&p, &a, &b, 1.0, 0.0);
        let r = p.norm();
        let expect = p / r * (1.0 / (4.0 * std::f64::consts::PI * r * r));
        // The finite length L = 0.01 at r = 3 departs from the point source by O((L/r)²).
        assert!(
            (vs - expect).norm() < 1e-4 * expect.norm(),
            "{vs} vs {expect}"
        );
        // The doublet columns: velocity of a point doublet μ along each axis in AVL's sense
        // (source behind, sink ahead along μ, so that μ along the air velocity U makes the
        // perturbation of a body in the stream U), −(3(μ·r̂)r̂ − μ)/(4π r³) with r from the
        // doublet to the point.
        for j in 0..3 {
            let mut mu = Vec3::zeros();
            mu[j] = 1.0;
            let rh = p / r;
            let expect = (mu - rh * (3.0 * mu.dot(&rh))) / (4.0 * std::f64::consts::PI * r.powi(3));
            let got = vd.column(j).into_owned();
            assert!(
                (got - expect).norm() < 1e-4 * expect.norm(),
                "column {j}: {got} vs {expect}"
            );
        }
    }
}
