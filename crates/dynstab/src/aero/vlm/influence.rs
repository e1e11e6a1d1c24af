//! Biot–Savart influence of vortex segments, for any segment position.
//!
//! Unit circulation; the velocity is Γ/(4π) times the geometric factor. Formulas (Katz & Plotkin,
//! *Low-Speed Aerodynamics*, §2.14 and §10.4): a straight segment from A to B induces at P
//!
//! v = (r₁ × r₂)(|r₁| + |r₂|) / (4π |r₁||r₂|(|r₁||r₂| + r₁·r₂)),   r₁ = P − A, r₂ = P − B,
//!
//! and a semi-infinite segment from A along the unit direction d induces
//!
//! v = (d × r₁) / (4π |r₁|(|r₁| − d·r₁)).
//!
//! Both are exact (no core model). A point on a segment (within `tol`) is reported as
//! singular and contributes nothing — that is the correct principal value for a bound leg at its
//! own midpoint, and an error for a control point (the caller decides).
//!
//! Prandtl–Glauert: the linearised compressible potential is φ(x, y, z) = Φ(x/β, y, z) with Φ
//! harmonic, β = √(1 − M²), the stretch along the free-stream (body x) axis. The velocity is
//! therefore Biot–Savart evaluated with x-coordinates divided by β, then u divided by β; the
//! circulation is the same in both spaces, so Kutta–Joukowski applies unchanged.

use super::rows::{Chains, Row};
use crate::geometry::lattice::Vec3;

const FOUR_PI_INV: f64 = 0.25 / std::f64::consts::PI;

/// Velocity at `p` of a unit vortex segment `a → b`; `None` if `p` lies on the segment.
#[inline]
pub fn segment(p: &Vec3, a: &Vec3, b: &Vec3, tol2: f64) -> Option<Vec3> {
    let r1 = p - a;
    let r2 = p - b;
    segment_from_ends(&r1, r1.norm(), &r2, r2.norm(), (b - a).norm_squared(), tol2)
}

/// [`segment`] from the vectors r₁ = P − A, r₂ = P − B, their lengths and |B − A|², for callers
/// that share the end points between segments (a wake's rows share their corners).
#[inline]
pub fn segment_from_ends(
    r1: &Vec3,
    l1: f64,
    r2: &Vec3,
    l2: f64,
    len2: f64,
    tol2: f64,
) -> Option<Vec3> {
    let cross = r1.cross(r2);
    let c2 = cross.norm_squared();
    let dot = r1.dot(r2);
    // On the line through the segment: inside it (dot < 0) or at an end point is singular,
    // outside it the velocity is exactly zero.
    if c2 <= tol2 * len2 {
        if dot < 0.0 || l1 * l1 <= tol2 || l2 * l2 <= tol2 {
            return None;
        }
        return Some(Vec3::zeros());
    }
    let denom = l1 * l2 * (l1 * l2 + dot);
    Some(cross * (FOUR_PI_INV * (l1 + l2) / denom))
}

/// Velocity at `p` of a unit semi-infinite vortex starting at `a`, running along unit `d`.
#[inline]
pub fn semi_infinite(p: &Vec3, a: &Vec3, d: &Vec3, tol2: f64) -> Option<Vec3> {
    let r1 = p - a;
    let l1 = r1.norm();
    let along = d.dot(&r1);
    let cross = d.cross(&r1);
    let c2 = cross.norm_squared();
    if c2 <= tol2 {
        if along > -tol2.sqrt() {
            return None;
        }
        return Some(Vec3::zeros());
    }
    Some(cross * (FOUR_PI_INV / (l1 * (l1 - along))))
}

/// A horseshoe vortex: trailing leg from infinity to `a`, bound leg `a → b`, trailing leg from
/// `b` to infinity, both trailing legs along the unit direction `wake`.
#[derive(Debug, Clone, Copy)]
pub struct Horseshoe {
    /// Start of the bound leg.
    pub a: Vec3,
    /// End of the bound leg.
    pub b: Vec3,
}

/// What a singular evaluation hit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Leg {
    /// The bound leg.
    Bound,
    /// A trailing leg.
    Trailing,
}

/// Geometry scaled for Prandtl–Glauert: x divided by β.
#[derive(Debug, Clone, Copy)]
pub struct Compressibility {
    /// β = √(1 − M²).
    pub beta: f64,
}

impl Compressibility {
    /// For Mach number `mach` (< 1).
    pub fn new(mach: f64) -> Compressibility {
        Compressibility {
            beta: (1.0 - mach * mach).sqrt(),
        }
    }

    /// A point in the stretched (incompressible) space.
    #[inline]
    pub fn stretch(&self, p: &Vec3) -> Vec3 {
        Vec3::new(p.x / self.beta, p.y, p.z)
    }

    /// Physical velocity from the stretched-space Biot–Savart velocity.
    #[inline]
    pub fn velocity(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.x / self.beta, v.y, v.z)
    }
}

impl Horseshoe {
    /// Stretched-space velocity at the stretched point `p` of a unit horseshoe whose points are
    /// already stretched, with its bound leg optionally excluded. `Err` names the leg `p` lies on.
    #[inline]
    pub fn velocity(
        &self,
        p: &Vec3,
        wake: &Vec3,
        tol2: f64,
        include_bound: bool,
    ) -> Result<Vec3, Leg> {
        let ta = semi_infinite(p, &self.a, wake, tol2).ok_or(Leg::Trailing)?;
        let tb = semi_infinite(p, &self.b, wake, tol2).ok_or(Leg::Trailing)?;
        let mut v = tb - ta;
        if include_bound {
            v += segment(p, &self.a, &self.b, tol2).ok_or(Leg::Bound)?;
        }
        Ok(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_segment_approaches_infinite_line() {
        // Infinite line vortex: |v| = 1/(2π h) (Γ = 1), direction by the right-hand rule.
        let a = Vec3::new(-1e6, 0.0, 0.0);
        let b = Vec3::new(1e6, 0.0, 0.0);
        let p = Vec3::new(0.0, 0.0, 2.0);
        let v = segment(&p, &a, &b, 1e-18).unwrap();
        let expect = 1.0 / (2.0 * std::f64::consts::PI * 2.0);
        // x̂ × ẑ = −ŷ. Finite length 2e6 at h = 2: relative error ~ (h/L)² ≈ 1e-12.
        assert!((v.y + expect).abs() < 1e-12 && v.x.abs() < 1e-15 && v.z.abs() < 1e-15);
        // Semi-infinite from the foot of the perpendicular: half the infinite-line value.
        let s = semi_infinite(&p, &Vec3::zeros(), &Vec3::x(), 1e-18).unwrap();
        assert!((s.y + 0.5 * expect).abs() < 1e-15);
    }

    #[test]
    fn semi_infinite_equals_limit_of_segment() {
        let p = Vec3::new(0.3, -0.7, 0.4);
        let a = Vec3::new(0.1, 0.2, -0.1);
        let d = Vec3::new(-1.0, 0.0, 0.0);
        let far = a + d * 1e7;
        let s = semi_infinite(&p, &a, &d, 1e-18).unwrap();
        let f = segment(&p, &a, &far, 1e-18).unwrap();
        // Truncation at 1e7 leaves a relative error ~ 1e-7 in the far part only.
        assert!((s - f).norm() < 1e-9 * s.norm().max(1e-3));
    }

    #[test]
    fn shared_node_evaluation_equals_direct_horseshoes() {
        // Two neighbouring horseshoes sharing a node, evaluated at scattered points (and at a
        // point on a trailing leg): the node-sharing kernel is the same arithmetic reordered.
        let wake = Vec3::new(-1.0, 0.0, 0.0);
        let shoes = [
            Horseshoe {
                a: Vec3::new(0.0, 0.0, 0.0),
                b: Vec3::new(0.1, 0.5, 0.02),
            },
            Horseshoe {
                a: Vec3::new(0.1, 0.5, 0.02),
                b: Vec3::new(0.15, 1.0, 0.05),
            },
        ];
        let nodes = Nodes::new(shoes.iter().map(|h| (h.a, h.b)));
        assert_eq!(nodes.points.len(), 3);
        let tol2 = 1e-18;
        let mut terms = Vec::new();
        for p in [
            Vec3::new(-0.3, 0.2, 0.1),
            Vec3::new(0.4, -0.7, -0.2),
            Vec3::new(-2.0, 0.5, 0.02),
        ] {
            nodes.prepare(&p, &wake, tol2, &mut terms);
            for (j, h) in shoes.iter().enumerate() {
                let direct = h.velocity(&p, &wake, tol2, true);
                let shared = nodes.velocity(&terms, j, true, tol2);
                match (direct, shared) {
                    (Ok(d), Ok(s)) => assert!((d - s).norm() <= 1e-14 * d.norm().max(1.0)),
                    (Err(a), Err(b)) => assert_eq!(a, b),
                    other => panic!("{other:?}"),
                }
            }
        }
    }

    #[test]
    fn image_planes_are_walls_and_free_surfaces() {
        use crate::geometry::{ImagePlane, Images};
        // Two horseshoes with unequal circulations off both planes (y = 0 and z = 0.7), every
        // combination of wall and free surface: on a wall plane the total velocity has no
        // normal component, on a free surface no tangential one. With both planes set this
        // needs the image in both planes as well.
        let wake = Vec3::new(-1.0, 0.0, 0.0);
        let ends = [
            (Vec3::new(0.0, 0.2, 0.1), Vec3::new(0.1, 0.9, 0.0)),
            (Vec3::new(-0.5, 0.4, -0.3), Vec3::new(-0.4, 1.1, -0.2)),
        ];
        let gamma = [1.0, -0.6];
        let tol2 = 1e-18;
        let kinds = [ImagePlane::Wall, ImagePlane::FreeSurface];
        for ky in kinds {
            for kz in kinds {
                let images = Images {
                    y: Some(ky),
                    z: Some(kz),
                    z_plane: 0.7,
                };
                let field = Field::new(Nodes::new(ends.iter().copied()), Reflection::all(&images));
                let total = |p: Vec3| -> Vec3 {
                    let mut terms = Vec::new();
                    field.prepare(&p, &wake, tol2, &mut terms);
                    (0..2)
                        .map(|j| field.velocity(&terms, j, true, tol2).unwrap() * gamma[j])
                        .sum()
                };
                let size = total(Vec3::new(0.3, 0.5, 0.2)).norm();
                for (x, t) in [(-2.0, 0.3), (0.05, -0.8), (1.5, 0.55)] {
                    // On y = 0 (t is z) and on z = 0.7 (t is y).
                    let vy = total(Vec3::new(x, 0.0, t));
                    let vz = total(Vec3::new(x, t, 0.7));
                    let on_y = match ky {
                        ImagePlane::Wall => vy.y.abs(),
                        ImagePlane::FreeSurface => vy.x.abs().max(vy.z.abs()),
                    };
                    let on_z = match kz {
                        ImagePlane::Wall => vz.z.abs(),
                        ImagePlane::FreeSurface => vz.x.abs().max(vz.y.abs()),
                    };
                    assert!(
                        on_y <= 1e-14 * size && on_z <= 1e-14 * size,
                        "{ky:?} {kz:?} at x = {x}: {on_y:e} {on_z:e} (scale {size:e})"
                    );
                }
            }
        }
    }

    #[test]
    fn avl_core_is_biot_savart_far_from_the_core_and_zero_on_the_axis() {
        // A straight segment of length L at distance h: |r₁ × r₂| = h L exactly, so the cored
        // speed is Biot–Savart's times 1/√(1 + (r_c/h)⁴) and the end-distance terms
        // (l⁴ + r_c⁴)^¼ (l ≥ 10³ here: a relative 10⁻¹³ at most).
        let (a, b) = (Vec3::new(0.0, -1e3, 0.0), Vec3::new(0.0, 1e3, 0.0));
        let rc: f64 = 0.2;
        for h in [0.3, 1.0, 4.0, 50.0] {
            let p = Vec3::new(0.7 * h, 0.0, 0.3 * h) * (1.0 / 0.58f64.sqrt());
            let (r1, r2) = (p - a, p - b);
            let kernel = |rc4: f64| {
                let len2 = (b - a).norm_squared();
                cored_segment(&r1, r1.norm(), &r2, r2.norm(), len2, 1e-30, rc4)
            };
            // With r_c = 0: Biot–Savart (the singular form loses ~ε l²/h² to the cancellation
            // in |r₁||r₂| + r₁·r₂ on a segment this long, hence 1e-8 there).
            let singular = kernel(0.0);
            let direct = segment(&p, &a, &b, 1e-30).unwrap();
            assert!((singular - direct).norm() <= 1e-8 * direct.norm());
            let cored = kernel(rc.powi(4));
            let hh = p.norm();
            let factor = 1.0 / (1.0 + (rc / hh).powi(4)).sqrt();
            assert!(
                (cored - singular * factor).norm() <= 1e-12 * singular.norm(),
                "h = {hh}: {cored:?} vs {:?}",
                singular * factor
            );
            // Far from the core the difference is ½(r_c/h)⁴ of the speed.
            let rel = (cored - singular).norm() / singular.norm();
            assert!(rel <= 0.5 * (rc / hh).powi(4) + 1e-14, "h = {hh}: {rel:e}");
        }
        // On the axis nothing; near it bounded by h/(2π r_c²) (the core's solid-body rotation).
        let on = Vec3::new(0.0, 0.3, 0.0);
        let (r1, r2) = (on - a, on - b);
        let v = cored_segment(&r1, r1.norm(), &r2, r2.norm(), 4e6, 1e-30, rc.powi(4));
        assert_eq!(v, Vec3::zeros());
        for h in [1e-9, 1e-6, 1e-3] {
            let p = Vec3::new(0.0, 0.3, h);
            let (r1, r2) = (p - a, p - b);
            let v = cored_segment(&r1, r1.norm(), &r2, r2.norm(), 4e6, 1e-30, rc.powi(4));
            let bound = h / (2.0 * std::f64::consts::PI * rc * rc);
            assert!(
                v.norm().is_finite() && v.norm() <= bound * (1.0 + 1e-9),
                "h = {h}"
            );
            assert!(
                v.norm() >= 0.99 * bound,
                "h = {h}: speed grows linearly in the core"
            );
        }
    }

    #[test]
    fn cored_horseshoe_tends_to_the_singular_one() {
        // With r_c = 0 the cored formulas are Biot–Savart rearranged (rounding only); with a
        // small core the trailing legs too differ by at most (r_c/h)⁴ at distance h.
        let wake = Vec3::new(-1.0, 0.0, 0.0);
        let nodes = Nodes::new([(Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.1, 0.5, 0.02))].into_iter());
        let tol2 = 1e-20;
        let mut terms = Vec::new();
        for p in [
            Vec3::new(-0.3, 0.2, 0.1),
            Vec3::new(0.4, -0.7, -0.2),
            Vec3::new(-2.0, 0.25, 0.3),
        ] {
            nodes.prepare(&p, &wake, tol2, &mut terms);
            let singular = nodes.velocity(&terms, 0, true, tol2).unwrap();
            let zero_core = nodes.velocity_cored(&terms, 0, true, tol2, 0.0);
            assert!((singular - zero_core).norm() <= 1e-13 * singular.norm());
            let rc: f64 = 1e-3;
            let cored = nodes.velocity_cored(&terms, 0, true, tol2, rc.powi(4));
            // Nearest leg distance is ≥ 0.1 at these points: (r_c/h)⁴ ≤ 1e-8.
            assert!((singular - cored).norm() <= 1e-6 * singular.norm());
        }
    }

    #[test]
    fn points_on_a_vortex_are_singular() {
        let a = Vec3::zeros();
        let b = Vec3::new(0.0, 1.0, 0.0);
        assert!(segment(&Vec3::new(0.0, 0.5, 0.0), &a, &b, 1e-18).is_none());
        assert_eq!(
            segment(&Vec3::new(0.0, 2.0, 0.0), &a, &b, 1e-18),
            Some(Vec3::zeros())
        );
        let d = Vec3::new(-1.0, 0.0, 0.0);
        assert!(semi_infinite(&Vec3::new(-3.0, 0.0, 0.0), &a, &d, 1e-18).is_none());
        assert_eq!(
            semi_infinite(&Vec3::new(3.0, 0.0, 0.0), &a, &d, 1e-18),
            Some(Vec3::zeros())
        );
    }
}

/// The lattice's vortex end points, shared between neighbouring horseshoes, for fast
/// evaluation of every horseshoe's velocity at one point: each node's trailing leg and distance
/// are computed once and reused by the (up to four) horseshoes meeting there, and the bound leg
/// reuses the distances of its two end points.
pub struct Nodes {
    points: Vec<Vec3>,
    /// Node indices (a, b) and |b − a|² of each horseshoe.
    shoes: Vec<(usize, usize, f64)>,
}

/// Per-node terms at the evaluation point.
#[derive(Clone, Copy, Default)]
pub struct NodeTerm {
    r: Vec3,
    len: f64,
    leg: Vec3,
    singular: bool,
    /// d × r and d·r of the trailing leg (d its direction): the cored leg needs them.
    cross: Vec3,
    along: f64,
}

impl Nodes {
    /// From horseshoe end points already stretched for compressibility.
    pub fn new(ends: impl Iterator<Item = (Vec3, Vec3)>) -> Nodes {
        let mut index = std::collections::HashMap::new();
        let mut points = Vec::new();
        let mut id = |p: Vec3| -> usize {
            let key = [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
            *index.entry(key).or_insert_with(|| {
                points.push(p);
                points.len() - 1
            })
        };
        let shoes = ends
            .map(|(a, b)| (id(a), id(b), (b - a).norm_squared()))
            .collect();
        Nodes { points, shoes }
    }

    /// Number of horseshoes.
    pub fn len(&self) -> usize {
        self.shoes.len()
    }

    /// True when there are no horseshoes.
    pub fn is_empty(&self) -> bool {
        self.shoes.is_empty()
    }

    /// Fills `scratch` with the node terms at the stretched point `p`.
    pub fn prepare(&self, p: &Vec3, wake: &Vec3, tol2: f64, scratch: &mut Vec<NodeTerm>) {
        scratch.clear();
        scratch.extend(self.points.iter().map(|node| {
            let r = p - node;
            let len = r.norm();
            let along = wake.dot(&r);
            let cross = wake.cross(&r);
            let c2 = cross.norm_squared();
            if c2 <= tol2 {
                // On the leg's line: singular ahead of its start, zero behind it.
                return NodeTerm {
                    r,
                    len,
                    leg: Vec3::zeros(),
                    singular: along > -tol2.sqrt(),
                    cross,
                    along,
                };
            }
            NodeTerm {
                r,
                len,
                leg: cross * (FOUR_PI_INV / (len * (len - along))),
                singular: false,
                cross,
                along,
            }
        }));
    }

    /// Stretched-space velocity of unit horseshoe `j` at the prepared point (prepared with the
    /// same `tol2`), its bound leg included if `bound`. `Err` names the leg the point lies on.
    #[inline]
    pub fn velocity(
        &self,
        terms: &[NodeTerm],
        j: usize,
        bound: bool,
        tol2: f64,
    ) -> Result<Vec3, Leg> {
        let (ia, ib, len2) = self.shoes[j];
        let (ta, tb) = (&terms[ia], &terms[ib]);
        if ta.singular || tb.singular {
            return Err(Leg::Trailing);
        }
        let mut v = tb.leg - ta.leg;
        if bound {
            let cross = ta.r.cross(&tb.r);
            let c2 = cross.norm_squared();
            let dot = ta.r.dot(&tb.r);
            let (l1, l2) = (ta.len, tb.len);
            // Same rule as `segment`: on the line, singular inside or at an end, zero outside.
            if c2 <= tol2 * len2 {
                if dot < 0.0 || l1 * l1 <= tol2 || l2 * l2 <= tol2 {
                    return Err(Leg::Bound);
                }
            } else {
                v += cross * (FOUR_PI_INV * (l1 + l2) / (l1 * l2 * (l1 * l2 + dot)));
            }
        }
        Ok(v)
    }

    /// [`Nodes::velocity`] with AVL's finite core of radius r_c (`rc4` = r_c⁴): never singular;
    /// a point on a leg's line gets nothing from that leg (AVL's `VORVELC` gives 0 there).
    #[inline]
    pub fn velocity_cored(
        &self,
        terms: &[NodeTerm],
        j: usize,
        bound: bool,
        tol2: f64,
        rc4: f64,
    ) -> Vec3 {
        let (ia, ib, len2) = self.shoes[j];
        let (ta, tb) = (&terms[ia], &terms[ib]);
        let mut v = cored_leg(tb, tol2, rc4) - cored_leg(ta, tol2, rc4);
        if bound {
            v += cored_segment(&ta.r, ta.len, &tb.r, tb.len, len2, tol2, rc4);
        }
        v
    }
}

/// AVL's finite-core (Leishman's R⁴ variant of the Scully / Burnham–Hallock core, Drela &
/// Youngren, AVL 3.x `aic.f`, `VORVELC`; Leishman, *Principles of Helicopter Aerodynamics*,
/// 2nd ed., 2006, §10.7) velocity of a unit straight segment, from r₁ = P − A, r₂ = P − B, their
/// lengths and |B − A|²:
///
/// v = (r₁ × r₂) [ (r₂² − r₁·r₂)/(r₂⁴ + r_c⁴)^¼ + (r₁² − r₁·r₂)/(r₁⁴ + r_c⁴)^¼ ]
///     / (4π √(|r₁ × r₂|⁴ + |B − A|⁴ r_c⁴)),
///
/// which is Biot–Savart for r_c = 0 (the bracket over |r₁ × r₂|² is r₀·(r̂₁ − r̂₂)). At a
/// distance h from the line the tangential speed goes as h/√(h⁴ + r_c⁴) instead of 1/h:
/// zero on the line, bounded near it. `rc4` = r_c⁴.
#[inline]
pub fn cored_segment(
    r1: &Vec3,
    l1: f64,
    r2: &Vec3,
    l2: f64,
    len2: f64,
    tol2: f64,
    rc4: f64,
) -> Vec3 {
    let cross = r1.cross(r2);
    let c2 = cross.norm_squared();
    // At an end point or on the line (AVL: |A||B| = 0 or A × B = 0): nothing; without a core
    // (r_c = 0) "on the line" is within the singular kernel's tolerance.
    if l1 == 0.0 || l2 == 0.0 || c2 == 0.0 || (rc4 == 0.0 && c2 <= tol2 * len2) {
        return Vec3::zeros();
    }
    let dot = r1.dot(r2);
    let q = |l: f64| ((l * l) * (l * l) + rc4).sqrt().sqrt();
    let t =
        ((l2 * l2 - dot) / q(l2) + (l1 * l1 - dot) / q(l1)) / (c2 * c2 + len2 * len2 * rc4).sqrt();
    cross * (FOUR_PI_INV * t)
}

/// The cored semi-infinite leg of a prepared node (AVL's `VORVELC` trailing legs):
/// v = (d × r)(1 + d·r/|r|) / (4π √(h⁴ + r_c⁴)), h² = |d × r|², Biot–Savart's
/// (d × r)/(4π |r|(|r| − d·r)) for r_c = 0.
#[inline]
fn cored_leg(t: &NodeTerm, tol2: f64, rc4: f64) -> Vec3 {
    let c2 = t.cross.norm_squared();
    if t.len == 0.0 || (rc4 == 0.0 && c2 <= tol2) {
        return Vec3::zeros();
    }
    t.cross * (FOUR_PI_INV * (1.0 + t.along / t.len) / (c2 * c2 + rc4).sqrt())
}

/// AVL's vortex-core radii (`VVOR` in `aic.f`, Drela & Youngren, AVL 3.x) for every horseshoe:
/// r_c = 10⁻⁴·Δs_yz when the field point lies on the horseshoe's own component, and
/// max(VRCOREC·c, VRCOREW·Δs_yz) when it lies on another, Δs_yz the bound leg's length in the
/// y–z plane and c its strip's chord. Components are AVL's (surface number or its
/// COMPONENT/INDEX; a YDUPLICATE image is its surface's component).
#[derive(Debug, Clone, PartialEq)]
pub struct Cores {
    /// Component of each horseshoe (that of the point is looked up by horseshoe index).
    pub component: Vec<i64>,
    /// r_c⁴ for a field point on the same component.
    pub same4: Vec<f64>,
    /// r_c⁴ for a field point on another component.
    pub other4: Vec<f64>,
}

impl Cores {
    /// The radii of `lattice`'s horseshoes with AVL's fractions `vrcorec` (of the strip chord)
    /// and `vrcorew` (of the bound leg's y–z length).
    pub fn avl(lattice: &crate::geometry::Lattice, vrcorec: f64, vrcorew: f64) -> Cores {
        let mut out = Cores {
            component: Vec::with_capacity(lattice.len()),
            same4: Vec::with_capacity(lattice.len()),
            other4: Vec::with_capacity(lattice.len()),
        };
        for p in &lattice.panels {
            let st = &lattice.strips[p.strip];
            let dsyz = (p.b.y - p.a.y).hypot(p.b.z - p.a.z);
            let same = 1e-4 * dsyz;
            let other = (vrcorec * st.chord).max(vrcorew * dsyz);
            out.component.push(lattice.surfaces[st.surface].component);
            out.same4.push(same.powi(4));
            out.other4.push(other.powi(4));
        }
        out
    }

    /// r_c⁴ of horseshoe `j` seen from the point of horseshoe `at`.
    #[inline]
    pub fn rc4(&self, at: usize, j: usize) -> f64 {
        if self.component[at] == self.component[j] {
            self.same4[j]
        } else {
            self.other4[j]
        }
    }
}

/// One image of the lattice in a symmetry plane (AVL's `VVOR`, `aic.f`): the horseshoes
/// reflected by x ↦ D x + o (D diagonal with entries ±1, o the plane's offset), end points in
/// the same order, trailing legs reflected with them.
///
/// Biot–Savart is covariant under a reflection R: the reflected filament induces at R p the
/// velocity det(D)·D·v(p), because R a × R b = det(D)·R(a × b). The image of a unit horseshoe
/// with circulation s·Γ therefore induces at p the velocity s·det(D)·D·v(R p): the real
/// horseshoe evaluated at the reflected point (R is its own inverse). AVL's image has the end
/// points swapped (for one plane) and the factor iYsym or iZsym, i.e. s = −iYsym, −iZsym, and
/// s = iYsym·iZsym for the image in both planes (end points unswapped); the factor applied
/// to D·v(R p) is then `factor` = iYsym, iZsym and iYsym·iZsym. A wall (+1) makes the normal
/// velocity through its plane vanish, a free surface (−1) the tangential one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reflection {
    /// Diagonal of D.
    pub diagonal: Vec3,
    /// Offset o (in the plane's normal direction: 2·Zsym for z, 0 for y = 0).
    pub offset: Vec3,
    /// s·det(D): the factor of D·v(R p).
    pub factor: f64,
}

impl Reflection {
    /// The reflected point R p.
    #[inline]
    pub fn point(&self, p: &Vec3) -> Vec3 {
        self.diagonal.component_mul(p) + self.offset
    }

    /// The reflected vector D v.
    #[inline]
    pub fn vector(&self, v: &Vec3) -> Vec3 {
        self.diagonal.component_mul(v)
    }

    /// The images of `images`: none, one per plane, and the one in both planes. Reflections in
    /// y and z commute with the Prandtl–Glauert stretch of x, so they apply unchanged in the
    /// stretched space.
    pub fn all(images: &crate::geometry::Images) -> Vec<Reflection> {
        let mut out = Vec::new();
        let y = images.y.map(|p| p.sign());
        let z = images.z.map(|p| p.sign());
        let zo = Vec3::new(0.0, 0.0, 2.0 * images.z_plane);
        if let Some(fy) = y {
            out.push(Reflection {
                diagonal: Vec3::new(1.0, -1.0, 1.0),
                offset: Vec3::zeros(),
                factor: fy,
            });
        }
        if let Some(fz) = z {
            out.push(Reflection {
                diagonal: Vec3::new(1.0, 1.0, -1.0),
                offset: zo,
                factor: fz,
            });
            if let Some(fy) = y {
                out.push(Reflection {
                    diagonal: Vec3::new(1.0, -1.0, -1.0),
                    offset: zo,
                    factor: fy * fz,
                });
            }
        }
        out
    }
}

/// The lattice's horseshoes ([`Nodes`]) with their images ([`Reflection`]): the velocity of
/// each horseshoe together with all of its images, at one prepared point.
pub struct Field {
    nodes: Nodes,
    images: Vec<Reflection>,
    cores: Option<Cores>,
    /// The same horseshoes in chains, for the vectorised kernels ([`super::rows`]); every row
    /// is stored in their order.
    chains: Chains,
}

/// Scratch space for evaluating every horseshoe at one point ([`Field::at_point`]); one per
/// thread, reused from point to point.
#[derive(Default)]
pub struct Scratch {
    terms: Vec<NodeTerm>,
    row: Row,
}

/// Every horseshoe's velocity (with its images) at one point, stored by position
/// ([`Field::positions`]).
pub struct AtPoint<'a> {
    chains: &'a Chains,
    row: &'a mut Row,
    singular: Option<(usize, Leg)>,
}

impl<'a> AtPoint<'a> {
    /// The first horseshoe (in lattice order) whose leg the point lies on, and which leg; its
    /// velocity is stored as zero, the principal value.
    pub fn singular(&self) -> Option<(usize, Leg)> {
        self.singular
    }

    /// The normal wash v·n̂ of each position's horseshoe, the physical velocity (`comp`'s
    /// stretch undone).
    pub fn normal_wash(self, normal: &Vec3, comp: Compressibility) -> &'a [f64] {
        self.chains.normal_wash(self.row, normal, comp.beta)
    }

    /// Each position's physical velocity (`comp`'s stretch undone), by component.
    pub fn physical(self, comp: Compressibility) -> [&'a [f64]; 3] {
        self.chains.physical(self.row, comp.beta)
    }
}

impl Field {
    /// From the shared-node horseshoes and their images (singular kernel).
    pub fn new(nodes: Nodes, images: Vec<Reflection>) -> Field {
        let ends: Vec<(Vec3, Vec3)> = nodes
            .shoes
            .iter()
            .map(|&(a, b, _)| (nodes.points[a], nodes.points[b]))
            .collect();
        Field {
            chains: Chains::new(&ends),
            nodes,
            images,
            cores: None,
        }
    }

    /// Where each horseshoe (in lattice order) is stored in the rows of [`Field::at_point`].
    pub fn all_positions(&self) -> &[usize] {
        self.chains.all_positions()
    }

    /// Where each of `horseshoes` is stored in the rows of [`Field::at_point`].
    pub fn positions(&self, horseshoes: &[usize]) -> Vec<usize> {
        horseshoes
            .iter()
            .map(|&j| self.chains.position(j))
            .collect()
    }

    /// Every horseshoe's velocity at the stretched point `p` of horseshoe `at` (its control
    /// point or force point), the real bound leg of `unbound` left out (a bound leg's own
    /// midpoint). Both kernels, singular and AVL's core, are vectorised ([`super::rows`]); a
    /// row where `p` lies on a vortex leg (singular kernel) takes the scalar
    /// [`Field::velocity_at`], which resolves an image's bound leg in its plane and reports the
    /// rest ([`AtPoint::singular`]).
    pub fn at_point<'a>(
        &'a self,
        p: &Vec3,
        wake: &Vec3,
        tol2: f64,
        at: usize,
        unbound: Option<usize>,
        scratch: &'a mut Scratch,
    ) -> AtPoint<'a> {
        let Scratch { terms, row } = scratch;
        let component = self.cores.as_ref().map(|c| c.component[at]);
        let vectorised =
            self.chains
                .velocities(p, wake, tol2, &self.images, unbound, component, row);
        let mut singular = None;
        if !vectorised {
            self.prepare(p, wake, tol2, terms);
            row.clear(&self.chains);
            for j in 0..self.len() {
                match self.velocity_at(terms, at, j, unbound != Some(j), tol2) {
                    Ok(v) => row.set(&self.chains, j, &v),
                    Err(leg) => {
                        singular.get_or_insert((j, leg));
                    }
                }
            }
        }
        AtPoint {
            chains: &self.chains,
            row,
            singular,
        }
    }

    /// The same horseshoes with AVL's finite vortex core ([`Cores`]).
    pub fn with_cores(mut self, cores: Cores) -> Field {
        self.chains.set_cores(&cores);
        self.cores = Some(cores);
        self
    }

    /// [`Field::velocity`] at the prepared point of horseshoe `at` (its control point or force
    /// point): with cores, AVL's cored kernel with the radius of the pair (`at`, `j`), the
    /// images with the same radius (as `VVOR`), never singular; without, [`Field::velocity`].
    #[inline]
    pub fn velocity_at(
        &self,
        terms: &[NodeTerm],
        at: usize,
        j: usize,
        bound: bool,
        tol2: f64,
    ) -> Result<Vec3, Leg> {
        let Some(cores) = &self.cores else {
            return self.velocity(terms, j, bound, tol2);
        };
        let rc4 = cores.rc4(at, j);
        let m = self.nodes.points.len();
        let mut v = self.nodes.velocity_cored(&terms[..m], j, bound, tol2, rc4);
        for (k, r) in self.images.iter().enumerate() {
            let t = &terms[(k + 1) * m..(k + 2) * m];
            let vi = self.nodes.velocity_cored(t, j, true, tol2, rc4);
            v += r.vector(&vi) * r.factor;
        }
        Ok(v)
    }

    /// Number of horseshoes (images not counted).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when there are no horseshoes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Fills `scratch` with the node terms at the stretched point `p` and at each of its
    /// reflected points (one block of terms per image).
    pub fn prepare(&self, p: &Vec3, wake: &Vec3, tol2: f64, scratch: &mut Vec<NodeTerm>) {
        self.nodes.prepare(p, wake, tol2, scratch);
        let mut more = Vec::new();
        for r in &self.images {
            self.nodes.prepare(&r.point(p), wake, tol2, &mut more);
            scratch.extend_from_slice(&more);
        }
    }

    /// Stretched-space velocity of unit horseshoe `j` and its images at the prepared point, the
    /// real horseshoe's bound leg included if `bound`. An image's bound leg is always included
    /// except where the point lies on it (an image of a panel in the plane itself), where its
    /// principal value zero is taken, as AVL does. `Err` names the real leg the point lies on,
    /// or an image's trailing leg.
    #[inline]
    pub fn velocity(
        &self,
        terms: &[NodeTerm],
        j: usize,
        bound: bool,
        tol2: f64,
    ) -> Result<Vec3, Leg> {
        let m = self.nodes.points.len();
        let mut v = self.nodes.velocity(&terms[..m], j, bound, tol2)?;
        for (k, r) in self.images.iter().enumerate() {
            let t = &terms[(k + 1) * m..(k + 2) * m];
            let vi = match self.nodes.velocity(t, j, true, tol2) {
                Err(Leg::Bound) => self.nodes.velocity(t, j, false, tol2)?,
                other => other?,
            };
            v += r.vector(&vi) * r.factor;
        }
        Ok(v)
    }
}
