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
                };
            }
            NodeTerm {
                r,
                len,
                leg: cross * (FOUR_PI_INV / (len * (len - along))),
                singular: false,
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
}
