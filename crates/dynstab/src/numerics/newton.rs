//! Newton's method for square nonlinear systems with a central-difference Jacobian (trim).

use nalgebra::{Const, DimMin, SVector};

use super::jacobian::central_difference_fixed;

/// Stopping rules.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// Converged when the residual's Euclidean norm is below this.
    pub tolerance: f64,
    /// Most Newton steps taken before giving up.
    pub max_iterations: usize,
}

/// Why Newton's method stopped without a solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NewtonFailure {
    /// The residual did not fall below the tolerance (or became non-finite).
    NotConverged {
        /// Residual norm when it stopped.
        residual: f64,
        /// Steps taken.
        iterations: usize,
    },
    /// The Jacobian was singular.
    Singular,
}

/// A converged solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonSolution<const N: usize> {
    /// The root.
    pub x: SVector<f64, N>,
    /// Newton steps taken.
    pub iterations: usize,
}

/// Solves `residual(x) = 0` from `x0`; `step(j, x)` is the difference step of unknown j.
pub fn solve<const N: usize>(
    residual: impl Fn(&SVector<f64, N>) -> SVector<f64, N>,
    x0: SVector<f64, N>,
    step: impl Fn(usize, &SVector<f64, N>) -> f64,
    options: &NewtonOptions,
) -> Result<NewtonSolution<N>, NewtonFailure>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let mut x = x0;
    let mut iterations = 0;
    loop {
        let r = residual(&x);
        let norm = r.norm();
        if norm < options.tolerance {
            return Ok(NewtonSolution { x, iterations });
        }
        if iterations >= options.max_iterations || !norm.is_finite() {
            return Err(NewtonFailure::NotConverged {
                residual: norm,
                iterations,
            });
        }
        iterations += 1;
        let jac = central_difference_fixed(&residual, &x, &step);
        let Some(delta) = jac.lu().solve(&(-r)) else {
            return Err(NewtonFailure::Singular);
        };
        x += delta;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_root_of_a_coupled_system_and_reports_failure() {
        // x² + y² = 4, x = y: root (√2, √2).
        let f = |v: &SVector<f64, 2>| {
            SVector::<f64, 2>::new(v[0] * v[0] + v[1] * v[1] - 4.0, v[0] - v[1])
        };
        let opts = NewtonOptions {
            tolerance: 1e-12,
            max_iterations: 50,
        };
        let s = solve(f, SVector::<f64, 2>::new(1.0, 0.5), |_, _| 1e-6, &opts).unwrap();
        assert!((s.x[0] - 2f64.sqrt()).abs() < 1e-12 && (s.x[1] - 2f64.sqrt()).abs() < 1e-12);
        // No real root: x² + 1 = 0.
        let g = |v: &SVector<f64, 1>| SVector::<f64, 1>::new(v[0] * v[0] + 1.0);
        let e = solve(g, SVector::<f64, 1>::new(0.3), |_, _| 1e-6, &opts);
        assert!(e.is_err());
    }
}
