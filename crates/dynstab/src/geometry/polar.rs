//! A section's profile-drag polar CD(CL) from three (CL, CD) points: AVL's CDCL keyword.
//!
//! The curve is AVL's (Drela & Youngren, AVL 3.x `cdcl.f`, subroutine `CDCL`), in four pieces
//! around the three points sorted by CL — (CL_neg, CD_neg), (CL_0, CD_min), (CL_pos, CD_pos):
//!
//! - between CL_neg and CL_0, and between CL_0 and CL_pos: parabolas with their vertex at
//!   (CL_0, CD_min) through the outer points, CD = CD_min + (CD_x − CD_min)(CL − CL_0)²/(CL_x − CL_0)²;
//! - beyond CL_neg and beyond CL_pos (stall): a quadratic rise of ΔCD = 0.05 per ΔCL = 0.2 past the
//!   outer point, plus AVL's linear "slope-matching" term 2(CD_x − CD_min)/(CL_x − CL_0) ·
//!   (1 − (CL − CL_0)/(CL_x − CL_0)), which vanishes at the outer point so CD is continuous there
//!   (its slope is continuous only where |CL_x − CL_0| = 1, as in AVL).

/// AVL's stall-rise constants: the drag rises by `STALL_CD` over `STALL_CL` past an outer point.
const STALL_CL: f64 = 0.2;
const STALL_CD: f64 = 0.05;

/// Three-point profile-drag polar, points sorted by CL (AVL's CLCD array order).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfilePolar {
    /// (CL, CD) at the negative-stall point, the drag minimum and the positive-stall point.
    pub points: [(f64, f64); 3],
}

impl ProfilePolar {
    /// The polar of three (CL, CD) pairs in any order, sorted by CL as AVL sorts them.
    /// `None` unless the three CL are distinct and all six values finite (AVL prints "CDCL: input
    /// CL data out of order" and returns CD = 0 for coincident CL; dynstab refuses them).
    pub fn new(pairs: [(f64, f64); 3]) -> Option<ProfilePolar> {
        if pairs.iter().any(|(l, d)| !l.is_finite() || !d.is_finite()) {
            return None;
        }
        let mut points = pairs;
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        (points[0].0 < points[1].0 && points[1].0 < points[2].0).then_some(ProfilePolar { points })
    }

    /// The six numbers in AVL's order CL_neg, CD_neg, CL_0, CD_min, CL_pos, CD_pos.
    pub fn values(&self) -> [f64; 6] {
        let p = &self.points;
        [p[0].0, p[0].1, p[1].0, p[1].1, p[2].0, p[2].1]
    }

    /// AVL's spanwise interpolation of a strip's polar, (1 − f)·a + f·b of each of the six
    /// numbers, a section without a polar counting as six zeros (AMAKE). The strip has a polar
    /// only when the interpolated CD_min is nonzero (AVL's LVISCSTRP); the interpolated CL are
    /// kept as they come (ordered, since both ends are, or one end is all zeros).
    pub fn interpolate(
        a: Option<&ProfilePolar>,
        b: Option<&ProfilePolar>,
        f: f64,
    ) -> Option<ProfilePolar> {
        if a.is_none() && b.is_none() {
            return None;
        }
        let (va, vb) = (
            a.map_or([0.0; 6], |p| p.values()),
            b.map_or([0.0; 6], |p| p.values()),
        );
        let v: Vec<f64> = va
            .iter()
            .zip(&vb)
            .map(|(x, y)| (1.0 - f) * x + f * y)
            .collect();
        (v[3] != 0.0).then_some(ProfilePolar {
            points: [(v[0], v[1]), (v[2], v[3]), (v[4], v[5])],
        })
    }

    /// CD and dCD/dCL at `cl` (AVL's `CDCL`). A polar whose interpolated CL are not strictly
    /// increasing (an end without a polar interpolated toward zeros can give that) gives CD = 0,
    /// as AVL's does.
    pub fn cd(&self, cl: f64) -> (f64, f64) {
        let [(clmin, cdmin), (cl0, cd0), (clmax, cdmax)] = self.points;
        if clmax <= cl0 || cl0 <= clmin {
            return (0.0, 0.0);
        }
        let cdx1 = 2.0 * (cdmin - cd0) * (clmin - cl0) / (clmin - cl0).powi(2);
        let cdx2 = 2.0 * (cdmax - cd0) * (clmax - cl0) / (clmax - cl0).powi(2);
        let k = STALL_CD / (STALL_CL * STALL_CL);
        if cl < clmin {
            (
                cdmin + k * (cl - clmin).powi(2) + cdx1 * (1.0 - (cl - cl0) / (clmin - cl0)),
                k * (cl - clmin) * 2.0 - cdx1 / (clmin - cl0),
            )
        } else if cl < cl0 {
            (
                cd0 + (cdmin - cd0) * (cl - cl0).powi(2) / (clmin - cl0).powi(2),
                (cdmin - cd0) * (cl - cl0) * 2.0 / (clmin - cl0).powi(2),
            )
        } else if cl < clmax {
            (
                cd0 + (cdmax - cd0) * (cl - cl0).powi(2) / (clmax - cl0).powi(2),
                (cdmax - cd0) * (cl - cl0) * 2.0 / (clmax - cl0).powi(2),
            )
        } else {
            (
                cdmax + k * (cl - clmax).powi(2) - cdx2 * (1.0 - (cl - cl0) / (clmax - cl0)),
                k * (cl - clmax) * 2.0 + cdx2 / (clmax - cl0),
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn polar() -> ProfilePolar {
        // Given out of order on purpose: AVL sorts by CL.
        ProfilePolar::new([(1.2, 0.02), (-0.4, 0.015), (0.3, 0.008)]).unwrap()
    }

    #[test]
    fn the_three_points_are_on_the_curve_and_the_minimum_is_flat() {
        let p = polar();
        for (cl, cd) in [(-0.4, 0.015), (0.3, 0.008), (1.2, 0.02)] {
            assert!((p.cd(cl).0 - cd).abs() < 1e-15, "CD({cl})");
        }
        assert_eq!(p.cd(0.3).1, 0.0);
        // Parabola between the points: halfway from CL_0 to CL_pos, a quarter of the rise.
        let (cd, slope) = p.cd(0.75);
        assert!((cd - (0.008 + 0.25 * 0.012)).abs() < 1e-12);
        assert!((slope - 2.0 * 0.012 * 0.45 / 0.81).abs() < 1e-14);
    }

    #[test]
    fn drag_is_continuous_at_every_breakpoint_and_slopes_match_their_formula() {
        let p = polar();
        for cl in [-0.4, 0.3, 1.2] {
            let (lo, hi) = (p.cd(cl - 1e-9), p.cd(cl + 1e-9));
            assert!((lo.0 - hi.0).abs() < 1e-10, "jump at CL = {cl}");
        }
        // Each piece's slope is the derivative of its value (central differences).
        for cl in [-1.0, -0.1, 0.5, 1.6] {
            let h = 1e-6;
            let fd = (p.cd(cl + h).0 - p.cd(cl - h).0) / (2.0 * h);
            assert!((fd - p.cd(cl).1).abs() < 1e-8, "slope at CL = {cl}");
        }
        // Stall: 0.05 more (plus the slope-matching term) 0.2 beyond CL_pos.
        let cdx2 = 2.0 * 0.012 / 0.9;
        let expect = 0.02 + 0.05 - cdx2 * (1.0 - 1.1 / 0.9);
        assert!((p.cd(1.4).0 - expect).abs() < 1e-12);
    }

    #[test]
    fn coincident_cl_are_refused_and_interpolation_follows_avl() {
        assert!(ProfilePolar::new([(0.3, 0.01), (0.3, 0.02), (1.0, 0.03)]).is_none());
        assert!(ProfilePolar::new([(0.3, f64::NAN), (0.5, 0.02), (1.0, 0.03)]).is_none());
        let p = polar();
        let half = ProfilePolar::interpolate(Some(&p), None, 0.5).unwrap();
        assert_eq!(half.values(), p.values().map(|v| 0.5 * v));
        assert!(ProfilePolar::interpolate(Some(&p), None, 1.0).is_none());
        assert!(ProfilePolar::interpolate(None, None, 0.3).is_none());
    }
}
