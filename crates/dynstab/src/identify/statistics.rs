//! Statistics every identification method reports: fit quality of an output, the correlation
//! of the estimates, and the warnings for parameters the data cannot determine.

use nalgebra::DMatrix;

use super::{OutputFit, ParameterEstimate};

/// Autocorrelation lags examined for whiteness.
pub const WHITENESS_LAGS: usize = 20;

/// Pair correlation above which two estimates are reported as not separable (Klein & Morelli,
/// §5.4: |r| > 0.9 marks a near-linear dependence of the regressors or sensitivities).
pub const MAX_PAIR_CORRELATION: f64 = 0.9;

/// Standard error above which an estimate is reported as not determined, as a fraction of
/// its magnitude (and only where the magnitude is above [`NEGLIGIBLE_VALUE`]).
pub const MAX_RELATIVE_ERROR: f64 = 0.5;

/// Magnitude below which an estimate is compared with [`NEGLIGIBLE_VALUE`] itself rather than
/// with its value (a derivative near zero has no meaningful relative error).
pub const NEGLIGIBLE_VALUE: f64 = 0.01;

/// Normalised autocorrelation of `v` (mean removed) at lags `1..=max_lag`.
pub fn autocorrelation(v: &[f64], max_lag: usize) -> Vec<f64> {
    let n = v.len();
    if n == 0 {
        return Vec::new();
    }
    let mean = v.iter().sum::<f64>() / n as f64;
    let c0: f64 = v.iter().map(|x| (x - mean) * (x - mean)).sum();
    (1..=max_lag.min(n.saturating_sub(1)))
        .map(|k| {
            if c0 == 0.0 {
                return 0.0;
            }
            let ck: f64 = (k..n).map(|i| (v[i] - mean) * (v[i - k] - mean)).sum();
            ck / c0
        })
        .collect()
}

/// The fit quality of one output: `measured` and the `residuals` (measured − model).
pub fn output_fit(output: &str, unit: &str, measured: &[f64], residuals: &[f64]) -> OutputFit {
    let n = measured.len().max(1) as f64;
    let mean = measured.iter().sum::<f64>() / n;
    let total: f64 = measured.iter().map(|z| (z - mean) * (z - mean)).sum();
    let sse: f64 = residuals.iter().map(|v| v * v).sum();
    let r_squared = if total > 0.0 { 1.0 - sse / total } else { 0.0 };
    let rho = autocorrelation(residuals, WHITENESS_LAGS);
    let band = 1.96 / n.sqrt();
    let whiteness = if rho.is_empty() {
        0.0
    } else {
        rho.iter().filter(|r| r.abs() <= band).count() as f64 / rho.len() as f64
    };
    OutputFit {
        output: output.to_string(),
        unit: unit.to_string(),
        r_squared,
        residual_rms: (sse / n).sqrt(),
        whiteness,
    }
}

/// The correlation matrix of a covariance matrix (zero where a variance is zero).
pub fn correlation(covariance: &DMatrix<f64>) -> Vec<Vec<f64>> {
    let n = covariance.nrows();
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let d = (covariance[(i, i)] * covariance[(j, j)]).sqrt();
                    if d > 0.0 {
                        // Rounding can put a near-±1 correlation just outside [−1, 1].
                        (covariance[(i, j)] / d).clamp(-1.0, 1.0)
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect()
}

/// Warnings for estimates the data do not determine: pairs correlated beyond
/// [`MAX_PAIR_CORRELATION`] and estimates whose standard error exceeds [`MAX_RELATIVE_ERROR`]
/// of their magnitude.
pub fn separation_warnings(
    estimates: &[ParameterEstimate],
    correlation: &[Vec<f64>],
) -> Vec<String> {
    let mut out = Vec::new();
    for i in 0..estimates.len() {
        for j in i + 1..estimates.len() {
            let r = correlation
                .get(i)
                .and_then(|row| row.get(j))
                .copied()
                .unwrap_or(0.0);
            if r.abs() > MAX_PAIR_CORRELATION {
                out.push(format!(
                    "{} and {} are correlated at {r:+.3}: the record does not separate them \
                     (excite them differently, or fix one with --fix)",
                    estimates[i].name, estimates[j].name
                ));
            }
        }
    }
    // Initial states are nuisance parameters: a poorly determined one costs nothing.
    for e in estimates.iter().filter(|e| !e.name.starts_with("initial_")) {
        let scale = e.value.abs().max(NEGLIGIBLE_VALUE);
        if e.standard_error > MAX_RELATIVE_ERROR * scale {
            out.push(format!(
                "{} = {:.4} has a standard error of {:.4}: the record does not determine it",
                e.name, e.value, e.standard_error
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_perfect_fit_has_unit_r_squared_and_zero_rms() {
        let z: Vec<f64> = (0..100).map(|i| (i as f64 * 0.1).sin()).collect();
        let f = output_fit("q", "rad/s", &z, &vec![0.0; 100]);
        assert_eq!(f.r_squared, 1.0);
        assert_eq!(f.residual_rms, 0.0);
    }

    #[test]
    fn a_sinusoidal_residual_is_not_white() {
        let v: Vec<f64> = (0..500).map(|i| (i as f64 * 0.05).sin()).collect();
        let f = output_fit("q", "rad/s", &v, &v);
        assert!(f.whiteness < 0.1, "{}", f.whiteness);
        // Its rms is 1/√2 of the amplitude.
        assert!((f.residual_rms - 0.5f64.sqrt()).abs() < 0.02);
    }

    #[test]
    fn correlation_of_a_covariance() {
        let c = DMatrix::from_row_slice(2, 2, &[4.0, 1.0, 1.0, 1.0]);
        let r = correlation(&c);
        assert!((r[0][1] - 0.5).abs() < 1e-15);
        assert_eq!(r[0][0], 1.0);
    }
}
