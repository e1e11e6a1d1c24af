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
    fn out_of_range_parameter_is_refused() {
        assert!(Spacing(3.5).validate("test").is_err());
        assert!(Spacing(f64::NAN).validate("test").is_err());
    }
}
