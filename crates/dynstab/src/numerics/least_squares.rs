//! Ordinary least squares for `y = c0 + Σ a_k x_k` with a handful of regressors, and the
//! straight-line slope (Draper & Smith, *Applied Regression Analysis*, 3rd ed., 1998, ch. 1
//! and 5: normal equations, standard errors from σ̂²(XᵀX)⁻¹, R²).
//!
//! The regressors and the response are centred on their means before the normal equations are
//! formed, so the intercept does not degrade the conditioning (angles of a few degrees and rates
//! of hundreds of deg/s sit side by side). The normal matrix is K×K (K is 1 to 3 in this crate) and is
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

/// Means of the regressors and the response over the samples.
struct Means<const K: usize> {
    x: [f64; K],
    y: f64,
}

/// The centred normal equations (XᵀX) a = Xᵀy and the total sum of squares of the response.
struct NormalEquations<const K: usize> {
    xtx: SMatrix<f64, K, K>,
    xty: SVector<f64, K>,
    tss: f64,
}

impl<const K: usize> AffineFit<K> {
    /// Fits `y(i) = c0 + Σ a_k x(i)_k` over `i in 0..n`.
    ///
    /// Fails with [`Error::Data`] when there are not more samples than unknowns and with
    /// [`Error::Numerical`] when the regressors are constant or collinear (for example a
    /// zero-amplitude motion).
    pub fn fit(n: usize, x: impl Fn(usize) -> [f64; K], y: impl Fn(usize) -> f64) -> Result<Self> {
        if n <= K + 1 {
            return Err(Error::Data(format!(
                "{n} samples cannot determine {} unknowns with an error estimate",
                K + 1
            )));
        }
        let means = Means::of(n, &x, &y);
        let normal = NormalEquations::centred(n, &x, &y, &means);
        let chol = normal.factor()?;
        let a = chol.solve(&normal.xty);
        let inv = chol.inverse();
        let mut slopes = [0.0; K];
        for k in 0..K {
            slopes[k] = a[k];
        }
        let intercept = means.y - (0..K).map(|k| a[k] * means.x[k]).sum::<f64>();
        // Residuals recomputed directly: RSS = TSS − aᵀXᵀy loses digits when the fit is good.
        let mut rss = 0.0;
        for i in 0..n {
            let xi = x(i);
            let model = intercept + (0..K).map(|k| a[k] * xi[k]).sum::<f64>();
            let e = y(i) - model;
            rss += e * e;
        }
        let nf = n as f64;
        let s2 = rss / (n - K - 1) as f64;
        let mut stderr_slopes = [0.0; K];
        for k in 0..K {
            stderr_slopes[k] = (s2 * inv[(k, k)]).sqrt();
        }
        // Var(c0) = s²/n + x̄ᵀ Cov(a) x̄ for the centred parametrisation.
        let xv = SVector::<f64, K>::from_column_slice(&means.x);
        let var_c0 = s2 / nf + s2 * (xv.transpose() * inv * xv)[(0, 0)];
        Ok(AffineFit {
            intercept,
            slopes,
            stderr_intercept: var_c0.max(0.0).sqrt(),
            stderr_slopes,
            r_squared: r_squared(normal.tss, rss, means.y, nf),
            residual_rms: (rss / nf).sqrt(),
            samples: n,
        })
    }
}

impl<const K: usize> Means<K> {
    fn of(n: usize, x: &impl Fn(usize) -> [f64; K], y: &impl Fn(usize) -> f64) -> Self {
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
        Means { x: xm, y: ym / nf }
    }
}

impl<const K: usize> NormalEquations<K> {
    /// Accumulates the normal equations of the centred regressors in one pass.
    fn centred(
        n: usize,
        x: &impl Fn(usize) -> [f64; K],
        y: &impl Fn(usize) -> f64,
        means: &Means<K>,
    ) -> Self {
        let mut xtx = SMatrix::<f64, K, K>::zeros();
        let mut xty = SVector::<f64, K>::zeros();
        let mut tss = 0.0;
        for i in 0..n {
            let xi = x(i);
            let mut d = [0.0; K];
            for k in 0..K {
                d[k] = xi[k] - means.x[k];
            }
            let dy = y(i) - means.y;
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
        NormalEquations { xtx, xty, tss }
    }

    /// The Cholesky factor of XᵀX, refusing constant or collinear regressors: a regressor with
    /// no spread, or one that is a combination of the others, makes the factor break down or
    /// its smallest pivot tiny relative to the largest diagonal entry.
    fn factor(&self) -> Result<nalgebra::Cholesky<f64, nalgebra::Const<K>>> {
        let scale: f64 = (0..K).map(|k| self.xtx[(k, k)]).fold(0.0, f64::max);
        let singular = || Error::Numerical("the regressors are constant or collinear".to_string());
        if scale <= 0.0 || !scale.is_finite() {
            return Err(singular());
        }
        let chol = nalgebra::Cholesky::new(self.xtx).ok_or_else(singular)?;
        let l = chol.l();
        let min_pivot = (0..K)
            .map(|k| l[(k, k)] * l[(k, k)])
            .fold(f64::MAX, f64::min);
        if min_pivot < 1e-12 * scale {
            return Err(singular());
        }
        Ok(chol)
    }
}

/// R² = 1 − RSS/TSS. A response constant to rounding (TSS at the 1e-12-relative level of its
/// mean `ym` over `nf` samples) that the fit reproduces counts as fully explained.
fn r_squared(tss: f64, rss: f64, ym: f64, nf: f64) -> f64 {
    let flat = (1e-12 * ym.abs()).powi(2) * nf;
    if tss <= flat && rss <= flat {
        1.0
    } else if tss > 0.0 {
        1.0 - rss / tss
    } else if rss == 0.0 {
        1.0
    } else {
        0.0
    }
}

/// Least-squares slope of `y` on `x`: Σ(x − x̄)(y − ȳ)/Σ(x − x̄)² (a straight-line fit's
/// slope). NaN when `x` has no spread; the slices are paired up to the shorter one.
pub fn line_slope(x: &[f64], y: &[f64]) -> f64 {
    slope(x.len().min(y.len()), |i| x[i], y)
}

/// Least-squares slope of `y_k` against its index k = 0, 1, 2, … (for example event times
/// against their count, whose slope is the period). NaN with fewer than two values.
pub fn index_slope(y: &[f64]) -> f64 {
    slope(y.len(), |k| k as f64, y)
}

fn slope(n: usize, x: impl Fn(usize) -> f64, y: &[f64]) -> f64 {
    let nf = n as f64;
    let xm = (0..n).map(&x).sum::<f64>() / nf;
    let ym = y[..n].iter().sum::<f64>() / nf;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, b) in y[..n].iter().enumerate() {
        let dx = x(i) - xm;
        sxy += dx * (b - ym);
        sxx += dx * dx;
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

    #[test]
    fn equals_the_uncentred_normal_equations_solution() {
        // Noisy data: the centred solution must equal [1 x1 x2]ᵀ[1 x1 x2] β = [1 x1 x2]ᵀ y
        // solved directly (an independent route to the same least-squares estimate).
        let n = 300;
        let x = |i: usize| {
            [
                (i as f64 * 0.11).sin() * 3.0,
                (i as f64 * 0.07).cos() * 40.0 + 5.0,
            ]
        };
        let y = |i: usize| {
            let v = x(i);
            0.7 + 1.3 * v[0] - 0.02 * v[1] + 0.05 * (i as f64 * 1.7).sin()
        };
        let f = AffineFit::<2>::fit(n, x, y).unwrap();
        let design =
            nalgebra::DMatrix::from_fn(n, 3, |i, c| if c == 0 { 1.0 } else { x(i)[c - 1] });
        let rhs = nalgebra::DVector::from_fn(n, |i, _| y(i));
        let xtx = design.transpose() * &design;
        let beta = xtx.lu().solve(&(design.transpose() * rhs)).unwrap();
        assert!((f.intercept - beta[0]).abs() < 1e-10);
        assert!((f.slopes[0] - beta[1]).abs() < 1e-11 && (f.slopes[1] - beta[2]).abs() < 1e-12);
        assert!(f.r_squared < 1.0 && f.r_squared > 0.99);
    }

    #[test]
    fn line_slopes_are_exact_on_lines() {
        // y = 4 − 2.5x on uneven x; event times 0.3 + 1.25k against their index k.
        let x = [0.0, 0.4, 1.7, 2.0, 5.5];
        let y: Vec<f64> = x.iter().map(|v| 4.0 - 2.5 * v).collect();
        assert!((line_slope(&x, &y) + 2.5).abs() < 1e-14);
        let times: Vec<f64> = (0..7).map(|k| 0.3 + 1.25 * k as f64).collect();
        assert!((index_slope(&times) - 1.25).abs() < 1e-14);
        assert!(line_slope(&[1.0, 1.0], &[0.0, 2.0]).is_nan());
    }
}
