//! Ordinary least squares for `y = c0 + Σ a_k x_k` with a handful of regressors.
//!
//! The regressors and the response are centred on their means before the normal equations are
//! formed, so the intercept does not degrade the conditioning (angles of a few degrees and rates
//! of hundreds of deg/s sit side by side). The normal matrix is K×K (K ≤ 3 here) and is
//! accumulated in one pass, so a million samples cost a few milliseconds and no n×K matrix is
//! ever stored.

use nalgebra::{SMatrix, SVector};

use crate::error::{Error, Result};

/// Result of an affine least-squares fit with `K` regressors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AffineFit<const K: usize> {
    /// Intercept c0.
    pub intercept: f64,
    /// Slopes a_k.
    pub slopes: [f64; K],
    /// Standard error of the intercept.
    pub stderr_intercept: f64,
    /// Standard errors of the slopes, from σ̂²(XᵀX)⁻¹ with σ̂² = RSS/(n − K − 1).
    pub stderr_slopes: [f64; K],
    /// Coefficient of determination 1 − RSS/TSS (1 when TSS = 0 and the fit is exact).
    pub r_squared: f64,
    /// Root-mean-square residual √(RSS/n).
    pub residual_rms: f64,
    /// Number of samples used.
    pub samples: usize,
}

impl<const K: usize> AffineFit<K> {
    /// Fits `y(i) = c0 + Σ a_k x(i)_k` over `i in 0..n`.
    ///
    /// Fails with [`Error::Data`] when there are not more samples than unknowns and with
    /// [`Error::Numerical`] when the regressors are collinear (for example a zero-amplitude
    /// motion).
    pub fn fit(n: usize, x: impl Fn(usize) -> [f64; K], y: impl Fn(usize) -> f64) -> Result<Self> {
        if n <= K + 1 {
            return Err(Error::Data(format!(
                "{n} samples cannot determine {} unknowns with an error estimate",
                K + 1
            )));
        }
        let nf = n as f64;
        let mut xm = [0.0; K];
        let mut ym = 0.0;
        for i in 0..n {
            let xi = x(i);
            for k in 0..K {
                xm[k] += xi[k];
            }
            ym += y(i);
        }
        for v in xm.iter_mut() {
            *v /= nf;
        }
        ym /= nf;

        let mut xtx = SMatrix::<f64, K, K>::zeros();
        let mut xty = SVector::<f64, K>::zeros();
        let mut tss = 0.0;
        for i in 0..n {
            let xi = x(i);
            let mut d = [0.0; K];
            for k in 0..K {
                d[k] = xi[k] - xm[k];
            }
            let dy = y(i) - ym;
            for r in 0..K {
                xty[r] += d[r] * dy;
                for c in r..K {
                    xtx[(r, c)] += d[r] * d[c];
                }
            }
            tss += dy * dy;
        }
        for r in 0..K {
            for c in 0..r {
                xtx[(r, c)] = xtx[(c, r)];
            }
        }
        // Relative collinearity test: a regressor with no spread, or one that is a combination
        // of the others, makes the Cholesky factor break down or become tiny.
        let scale: f64 = (0..K).map(|k| xtx[(k, k)]).fold(0.0, f64::max);
        let singular = || {
            Error::Numerical(
                "the regressors are constant or collinear (zero motion amplitude, or angle and \
                 rate not independent)"
                    .to_string(),
            )
        };
        if scale <= 0.0 || !scale.is_finite() {
            return Err(singular());
        }
        let chol = nalgebra::Cholesky::new(xtx).ok_or_else(singular)?;
        let l = chol.l();
        let min_pivot = (0..K)
            .map(|k| l[(k, k)] * l[(k, k)])
            .fold(f64::MAX, f64::min);
        if min_pivot < 1e-12 * scale {
            return Err(singular());
        }
        let a = chol.solve(&xty);
        let inv = chol.inverse();

        let mut slopes = [0.0; K];
        for k in 0..K {
            slopes[k] = a[k];
        }
        let intercept = ym - (0..K).map(|k| a[k] * xm[k]).sum::<f64>();
        // Residuals recomputed directly: RSS = TSS − aᵀXᵀy loses digits when the fit is good.
        let mut rss = 0.0;
        for i in 0..n {
            let xi = x(i);
            let model = intercept + (0..K).map(|k| a[k] * xi[k]).sum::<f64>();
            let e = y(i) - model;
            rss += e * e;
        }
        let dof = (n - K - 1) as f64;
        let s2 = rss / dof;
        let mut stderr_slopes = [0.0; K];
        for k in 0..K {
            stderr_slopes[k] = (s2 * inv[(k, k)]).sqrt();
        }
        // Var(c0) = s²/n + x̄ᵀ Cov(a) x̄ for the centred parametrisation.
        let xv = SVector::<f64, K>::from_column_slice(&xm);
        let var_c0 = s2 / nf + s2 * (xv.transpose() * inv * xv)[(0, 0)];
        // A response constant to rounding (TSS at the 1e-12-relative level) that the fit
        // reproduces counts as fully explained.
        let flat = (1e-12 * ym.abs()).powi(2) * nf;
        let r_squared = if tss <= flat && rss <= flat {
            1.0
        } else if tss > 0.0 {
            1.0 - rss / tss
        } else if rss == 0.0 {
            1.0
        } else {
            0.0
        };
        Ok(AffineFit {
            intercept,
            slopes,
            stderr_intercept: var_c0.max(0.0).sqrt(),
            stderr_slopes,
            r_squared,
            residual_rms: (rss / nf).sqrt(),
            samples: n,
        })
    }
}

/// Least-squares slope of `y` on `x` (a straight-line fit's slope).
pub(crate) fn line_slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let xm = x.iter().sum::<f64>() / n;
    let ym = y.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - xm) * (b - ym);
        sxx += (a - xm) * (a - xm);
    }
    sxy / sxx
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_plane_is_recovered() {
        // y = 2 − 3x1 + 0.5x2 on a non-degenerate design: exact to rounding.
        let x = |i: usize| {
            [
                (i as f64 * 0.37).sin() * 5.0,
                (i as f64 * 0.37).cos() * 80.0,
            ]
        };
        let y = |i: usize| {
            let v = x(i);
            2.0 - 3.0 * v[0] + 0.5 * v[1]
        };
        let f = AffineFit::<2>::fit(200, x, y).unwrap();
        assert!((f.intercept - 2.0).abs() < 1e-12);
        assert!((f.slopes[0] + 3.0).abs() < 1e-12 && (f.slopes[1] - 0.5).abs() < 1e-13);
        assert!(f.r_squared > 1.0 - 1e-14 && f.residual_rms < 1e-12);
    }

    #[test]
    fn standard_error_matches_textbook_line_fit() {
        // For a straight line the slope's standard error is s/√Σ(x−x̄)²; residuals ±1 alternate.
        let n = 10;
        let x = |i: usize| [i as f64];
        let y = |i: usize| 1.0 + 2.0 * i as f64 + if i.is_multiple_of(2) { 1.0 } else { -1.0 };
        let f = AffineFit::<1>::fit(n, x, y).unwrap();
        let sxx: f64 = (0..n).map(|i| (i as f64 - 4.5).powi(2)).sum();
        let mut rss = 0.0;
        for i in 0..n {
            let e = y(i) - f.intercept - f.slopes[0] * i as f64;
            rss += e * e;
        }
        let expected = (rss / (n as f64 - 2.0) / sxx).sqrt();
        assert!((f.stderr_slopes[0] - expected).abs() < 1e-12 * expected);
    }

    #[test]
    fn collinear_and_short_inputs_are_errors() {
        let e = AffineFit::<2>::fit(50, |i| [i as f64, 2.0 * i as f64], |i| i as f64).unwrap_err();
        assert!(e.to_string().contains("collinear"), "{e}");
        let e = AffineFit::<1>::fit(50, |_| [3.0], |i| i as f64).unwrap_err();
        assert!(e.to_string().contains("constant"), "{e}");
        assert!(AffineFit::<2>::fit(3, |i| [i as f64, 1.0], |i| i as f64).is_err());
    }
}
