//! Panel spacing along the chord or the span.
//!
//! AVL's spacing parameter is a continuous number in [−3, 3]: 0 uniform, 1 cosine, 2 sine,
//! −2 "negative sine" (dense at the start), with values in between blending the two
//! neighbouring laws linearly (AVL user guide, "Spacing"). dynstab implements the same family so
//! that AVL files give the same lattice. Node fractions run from 0 to 1.

use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// A spacing law for `n` intervals between 0 and 1, AVL's parameter convention.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Spacing(pub f64);

impl Spacing {
    /// Equal intervals.
    pub const UNIFORM: Spacing = Spacing(0.0);
    /// Cosine: dense at both ends (leading and trailing edge, root and tip).
    pub const COSINE: Spacing = Spacing(1.0);
    /// Sine: dense at the end (e.g. at the tip when sections run root to tip).
    pub const SINE: Spacing = Spacing(2.0);
    /// Negative sine: dense at the start.
    pub const NEG_SINE: Spacing = Spacing(-2.0);

    /// Checks the parameter is finite and within AVL's range [−3, 3].
    pub fn validate(self, what: &str) -> Result<Self> {
        if self.0.is_finite() && self.0.abs() <= 3.0 {
            Ok(self)
        } else {
            Err(Error::InvalidInput(format!(
                "{what}: spacing parameter must be within [-3, 3] (0 uniform, 1 cosine, 2 sine, -2 -sine), got {}",
                self.0
            )))
        }
    }

    /// The `n + 1` node fractions 0 = s₀ < s₁ < … < sₙ = 1.
    pub fn nodes(self, n: usize) -> Vec<f64> {
        let s = self.0;
        let a = s.abs();
        // Weights of the uniform, cosine and sine laws: piecewise-linear blend in |s|.
        let (wu, wc, ws) = if a <= 1.0 {
            (1.0 - a, a, 0.0)
        } else if a <= 2.0 {
            (0.0, 2.0 - a, a - 1.0)
        } else {
            (a - 2.0, 0.0, 3.0 - a)
        };
        let pi = std::f64::consts::PI;
        (0..=n)
            .map(|k| {
                let t = k as f64 / n as f64;
                let uniform = t;
                let cosine = 0.5 * (1.0 - (pi * t).cos());
                // Sine: dense at t = 1 for s > 0, at t = 0 for s < 0.
                let sine = if s >= 0.0 {
                    (0.5 * pi * t).sin()
                } else {
                    1.0 - (0.5 * pi * (1.0 - t)).sin()
                };
                wu * uniform + wc * cosine + ws * sine
            })
            .collect()
    }
}

/// AVL's value of π in its spanwise spacing routine (`DATA PI / 3.1415926535 /` in
/// `SPACER`, sgutil.f): kept so that AVL files give AVL's node positions to the last digit.
// Deliberately not `PI`: AVL's truncated value is what reproduces its lattice.
#[allow(clippy::approx_constant)]
const AVL_SPACER_PI: f64 = 3.1415926535;

/// AVL's `SPACER` (Drela & Youngren, AVL 3.x, sgutil.f): `n` fractions from 0 to 1 for the
/// spacing parameter `p` (|p| ≤ 3). Between the integer laws 0 (uniform), 1 (cosine), 2 (sine,
/// dense at 0 for p > 0, at 1 for p < 0) and 3 (uniform) the law is the linear blend of its two
/// neighbours. AVL calls it with `2N + 1` points for `N` strips: odd entries are the strip
/// edges, even entries the control-point (and force) lines.
pub fn avl_spacer(n: usize, p: f64) -> Vec<f64> {
    let a = p.abs();
    let (pequ, pcos, psin) = match a.trunc() as i64 {
        0 => (1.0 - a, a, 0.0),
        1 => (0.0, 2.0 - a, a - 1.0),
        _ => (a - 2.0, 0.0, 3.0 - a),
    };
    let pi = AVL_SPACER_PI;
    (0..n)
        .map(|k| {
            let frac = k as f64 / (n as f64 - 1.0);
            let theta = frac * pi;
            let sine = if p >= 0.0 {
                1.0 - (theta / 2.0).cos()
            } else {
                (theta / 2.0).sin()
            };
            pequ * frac + pcos * (1.0 - theta.cos()) / 2.0 + psin * sine
        })
        .collect()
}

/// AVL's chordwise stations for one strip (`CSPACER`, sgutil.f), chord fractions.
#[derive(Debug, Clone, PartialEq)]
pub struct AvlChordStations {
    /// Panel edges, `n + 1` values from 0 to 1.
    pub edges: Vec<f64>,
    /// Bound-vortex positions, `n` values.
    pub vortex: Vec<f64>,
    /// Control points, `n` values.
    pub control: Vec<f64>,
}

/// AVL's chordwise law for `n` panels and parameter `c` (`CSPACER`): each panel is four
/// quarter-steps of the blended uniform / cosine / sine law (θ steps π/(4n+2) for the cosine
/// law, π/(2(4n+1)) for the sine law), the panel edge at quarter-step 0, the vortex at 1 and the
/// control point at 1 + 2·CLAF (3 for CLAF = 1: the classical ¼–¾ rule on each panel).
pub fn avl_chordwise(n: usize, c: f64, claf: f64) -> AvlChordStations {
    let a = c.abs();
    let (f0, f1, f2) = match a.trunc() as i64 {
        0 => (1.0 - a, a, 0.0),
        1 => (0.0, 2.0 - a, a - 1.0),
        _ => (a - 2.0, 0.0, 3.0 - a),
    };
    let pi = 4.0 * 1.0f64.atan();
    let nf = n as f64;
    let dth1 = pi / (4.0 * nf + 2.0);
    let dth2 = 0.5 * pi / (4.0 * nf + 1.0);
    let dxc0 = 1.0 / (4.0 * nf);
    let mut edges = Vec::with_capacity(n + 1);
    let mut vortex = Vec::with_capacity(n);
    let mut control = Vec::with_capacity(n);
    for ivc in 1..=n {
        let q = 4.0 * ivc as f64;
        let xc0 = (q - 4.0) * dxc0;
        let (pt0, vr0, cp0) = (xc0, xc0 + dxc0, xc0 + dxc0 + 2.0 * dxc0 * claf);
        let th1 = (q - 3.0) * dth1;
        let cosine = |t: f64| 0.5 * (1.0 - t.cos());
        let (pt1, vr1, cp1) = (
            cosine(th1),
            cosine(th1 + dth1),
            cosine(th1 + dth1 + 2.0 * dth1 * claf),
        );
        let (pt2, vr2, cp2) = if c > 0.0 {
            let th2 = (q - 3.0) * dth2;
            let sine = |t: f64| 1.0 - t.cos();
            (
                sine(th2),
                sine(th2 + dth2),
                sine(th2 + dth2 + 2.0 * dth2 * claf),
            )
        } else {
            let th2 = (q - 4.0) * dth2;
            (
                th2.sin(),
                (th2 + dth2).sin(),
                (th2 + dth2 + 2.0 * dth2 * claf).sin(),
            )
        };
        edges.push(f0 * pt0 + f1 * pt1 + f2 * pt2);
        vortex.push(f0 * vr0 + f1 * vr1 + f2 * vr2);
        control.push(f0 * cp0 + f1 * cp1 + f2 * cp2);
    }
    edges[0] = 0.0;
    edges.push(1.0);
    AvlChordStations {
        edges,
        vortex,
        control,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn laws_are_monotone_and_span_unit_interval() {
        for s in [-3.0, -2.5, -2.0, -1.0, 0.0, 0.5, 1.0, 1.5, 2.0, 3.0] {
            let nodes = Spacing(s).nodes(7);
            assert_eq!(nodes.len(), 8);
            assert!(nodes[0].abs() < 1e-15 && (nodes[7] - 1.0).abs() < 1e-15);
            assert!(nodes.windows(2).all(|w| w[1] > w[0]), "s = {s}: {nodes:?}");
        }
        // Cosine spacing is symmetric about the middle.
        let c = Spacing::COSINE.nodes(6);
        for k in 0..=6 {
            assert!((c[k] + c[6 - k] - 1.0).abs() < 1e-14);
        }
        // Sine spacing is denser at the end than at the start.
        let s = Spacing::SINE.nodes(6);
        assert!(s[6] - s[5] < s[1] - s[0]);
    }

    #[test]
    fn avl_laws_reduce_to_the_classical_rules() {
        // Uniform: AVL's strip edges and control lines interleave at k/(2N).
        let u = avl_spacer(7, 0.0);
        for (k, f) in u.iter().enumerate() {
            assert!((f - k as f64 / 6.0).abs() < 1e-15);
        }
        // Uniform chordwise: vortex at 1/4, control point at 3/4 of each panel.
        let c = avl_chordwise(4, 0.0, 1.0);
        for i in 0..4 {
            let (x0, x1) = (c.edges[i], c.edges[i + 1]);
            assert!((c.vortex[i] - (x0 + 0.25 * (x1 - x0))).abs() < 1e-15);
            assert!((c.control[i] - (x0 + 0.75 * (x1 - x0))).abs() < 1e-15);
        }
        // Cosine chordwise: vortex k at θ = (4k−2)π/(4N+2) (Lan's quasi-vortex-lattice points).
        let c = avl_chordwise(3, 1.0, 1.0);
        let pi = std::f64::consts::PI;
        for k in 1..=3 {
            let th = (4 * k - 2) as f64 * pi / 14.0;
            assert!((c.vortex[k - 1] - 0.5 * (1.0 - th.cos())).abs() < 1e-15);
        }
        // Negative sine is the mirror image of sine.
        let (s, m) = (avl_spacer(9, 2.0), avl_spacer(9, -2.0));
        for k in 0..9 {
            assert!((s[k] + m[8 - k] - 1.0).abs() < 1e-9);
        }
    }

    #[test]
    fn out_of_range_parameter_is_refused() {
        assert!(Spacing(3.5).validate("test").is_err());
        assert!(Spacing(f64::NAN).validate("test").is_err());
    }
}
