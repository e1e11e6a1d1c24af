//! Levenberg–Marquardt nonlinear least squares with Marquardt's diagonal scaling
//! (Marquardt, "An algorithm for least-squares estimation of nonlinear parameters", J. SIAM 11,
//! 1963; Madsen, Nielsen & Tingleff, *Methods for Non-Linear Least Squares Problems*, DTU 2004,
//! §3.2).
//!
//! Minimises S(p) = Σᵢ rᵢ(p)² over P parameters given each residual rᵢ and its gradient
//! ∂rᵢ/∂p. Each iteration solves (JᵀJ + λ diag(JᵀJ)) δ = −Jᵀr by Cholesky; a step that lowers S
//! is taken and λ divided by 3, otherwise λ is multiplied by 4 (by 10 when the damped matrix is
//! not positive definite).

use nalgebra::{SMatrix, SVector};

use crate::error::{Error, Result};

/// Iteration limit of [`levenberg_marquardt`].
pub const MAX_ITERATIONS: usize = 200;

/// Damping beyond which no descent direction is left (the minimum to working precision).
const MAX_DAMPING: f64 = 1e16;

/// Outcome of a converged minimisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmSummary {
    /// Iterations (Jacobian evaluations) used.
    pub iterations: usize,
    /// Root-mean-square residual √(S/n) at the solution.
    pub rms: f64,
}

/// Minimises Σᵢ rᵢ(p)² for i in 0..n from the start `p`, which holds the solution on return.
///
/// `residual(i, p)` returns rᵢ and its gradient ∂rᵢ/∂p. Converges when a step changes no
/// parameter by more than 1e-12 of its size, when the decrease of S falls to 1e-15 of S, or
/// when S reaches 0. Fails with [`Error::Numerical`] when the normal equations stay singular
/// (the data do not determine the parameters) or after [`MAX_ITERATIONS`] iterations.
pub fn levenberg_marquardt<const P: usize>(
    n: usize,
    residual: impl Fn(usize, &SVector<f64, P>) -> (f64, SVector<f64, P>),
    p: &mut SVector<f64, P>,
) -> Result<LmSummary> {
    let nf = n as f64;
    let cost = |q: &SVector<f64, P>| -> f64 {
        (0..n)
            .map(|i| {
                let r = residual(i, q).0;
                r * r
            })
            .sum()
    };
    let mut lambda = 1e-3;
    let mut current = cost(p);
    for iter in 1..=MAX_ITERATIONS {
        let mut jtj = SMatrix::<f64, P, P>::zeros();
        let mut jtr = SVector::<f64, P>::zeros();
        for i in 0..n {
            let (r, j) = residual(i, p);
            jtj += j * j.transpose();
            jtr += j * r;
        }
        loop {
            let mut a = jtj;
            for k in 0..P {
                a[(k, k)] += lambda * jtj[(k, k)].max(1e-300);
            }
            let Some(ch) = a.cholesky() else {
                lambda *= 10.0;
                if lambda > MAX_DAMPING {
                    return Err(Error::Numerical(
                        "the normal equations are singular: the data do not determine the \
                         parameters"
                            .into(),
                    ));
                }
                continue;
            };
            let step = -ch.solve(&jtr);
            let trial = *p + step;
            let trial_cost = cost(&trial);
            if trial_cost.is_finite() && trial_cost <= current {
                let small = (0..P).all(|k| step[k].abs() <= 1e-12 * (trial[k].abs() + 1e-9));
                let gain = current - trial_cost;
                *p = trial;
                current = trial_cost;
                lambda = (lambda / 3.0).max(1e-12);
                if small || gain <= 1e-15 * current || current == 0.0 {
                    return Ok(LmSummary {
                        iterations: iter,
                        rms: (current / nf).sqrt(),
                    });
                }
                break;
            }
            lambda *= 4.0;
            if lambda > MAX_DAMPING {
                // No descent direction left: we are at the minimum to working precision.
                return Ok(LmSummary {
                    iterations: iter,
                    rms: (current / nf).sqrt(),
                });
            }
        }
    }
    Err(Error::Numerical(format!(
        "Levenberg-Marquardt did not converge in {MAX_ITERATIONS} iterations"
    )))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector2, Vector4};

    #[test]
    fn recovers_an_exponential_from_clean_data() {
        // y = 2.5 e^(−0.8 t) sampled exactly; start far off.
        let t: Vec<f64> = (0..60).map(|i| i as f64 * 0.1).collect();
        let y: Vec<f64> = t.iter().map(|&x| 2.5 * (-0.8 * x).exp()).collect();
        let mut p = Vector2::new(1.0, -0.1);
        let s = levenberg_marquardt(
            t.len(),
            |i, p: &Vector2<f64>| {
                let e = (-p[1] * t[i]).exp();
                (y[i] - p[0] * e, Vector2::new(-e, t[i] * p[0] * e))
            },
            &mut p,
        )
        .unwrap();
        assert!(
            (p[0] - 2.5).abs() < 1e-12 && (p[1] - 0.8).abs() < 1e-12,
            "{p}"
        );
        assert!(s.rms < 1e-13 && s.iterations < MAX_ITERATIONS);
    }

    #[test]
    fn recovers_a_damped_sine_from_clean_data() {
        // y = 1.5 e^(−0.3 t) sin(4t + 0.4): parameters [A, σ, ω, φ], started 10–20 % off.
        let t: Vec<f64> = (0..400).map(|i| i as f64 * 0.01).collect();
        let model = |x: f64, p: &Vector4<f64>| p[0] * (-p[1] * x).exp() * (p[2] * x + p[3]).sin();
        let exact = Vector4::new(1.5, 0.3, 4.0, 0.4);
        let y: Vec<f64> = t.iter().map(|&x| model(x, &exact)).collect();
        let mut p = Vector4::new(1.3, 0.35, 3.6, 0.3);
        levenberg_marquardt(
            t.len(),
            |i, p: &Vector4<f64>| {
                let x = t[i];
                let e = (-p[1] * x).exp();
                let (s, c) = (p[2] * x + p[3]).sin_cos();
                let grad = Vector4::new(e * s, -x * p[0] * e * s, x * p[0] * e * c, p[0] * e * c);
                (y[i] - p[0] * e * s, -grad)
            },
            &mut p,
        )
        .unwrap();
        assert!((p - exact).abs().max() < 1e-10, "{p}");
    }

    #[test]
    fn a_non_finite_gradient_is_an_error_not_a_panic() {
        // The damped normal matrix is never positive definite: λ grows past its limit.
        let mut p = Vector2::new(1.0, 1.0);
        let e = levenberg_marquardt(
            10,
            |_, _: &Vector2<f64>| (1.0, Vector2::new(f64::NAN, 1.0)),
            &mut p,
        );
        assert!(matches!(e, Err(Error::Numerical(_))), "{e:?}");
    }
}
