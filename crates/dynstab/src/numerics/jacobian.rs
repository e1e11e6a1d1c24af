//! Central-difference Jacobians (shared by trim's Newton iterations and the linearization).
//!
//! Central differences ∂f/∂x_j ≈ (f(x + h e_j) − f(x − h e_j)) / 2h have truncation error
//! ~h²·f‴/6 and round-off ~ε|f|/h, so the best step is h ≈ ε^{1/3}·scale ≈ 6e-6·scale
//! (Press et al., *Numerical Recipes*, 3rd ed., §5.7). Callers pass the step of each variable.

use nalgebra::{DMatrix, SMatrix, SVector};

/// Jacobian of a fixed-size function `f: ℝᴺ → ℝᴹ` at `x`, with step `step(j, x)` for variable j.
pub fn central_difference_fixed<const N: usize, const M: usize>(
    f: impl Fn(&SVector<f64, N>) -> SVector<f64, M>,
    x: &SVector<f64, N>,
    step: impl Fn(usize, &SVector<f64, N>) -> f64,
) -> SMatrix<f64, M, N> {
    let mut jac = SMatrix::<f64, M, N>::zeros();
    for j in 0..N {
        let h = step(j, x);
        let (mut xp, mut xm) = (*x, *x);
        xp[j] += h;
        xm[j] -= h;
        jac.set_column(j, &((f(&xp) - f(&xm)) / (2.0 * h)));
    }
    jac
}

/// Jacobian of `f: ℝⁿ → ℝᵐ` at `x` (n = `x.len()`, m = `outputs`), steps `steps[j]`.
/// `f(x, out)` writes f(x) into `out` (length m). Allocates only the result and two buffers.
pub fn central_difference(
    mut f: impl FnMut(&[f64], &mut [f64]),
    x: &[f64],
    steps: &[f64],
    outputs: usize,
) -> DMatrix<f64> {
    let n = x.len();
    let mut jac = DMatrix::zeros(outputs, n);
    let mut xs = x.to_vec();
    let mut fp = vec![0.0; outputs];
    let mut fm = vec![0.0; outputs];
    for j in 0..n {
        let h = steps[j];
        xs[j] = x[j] + h;
        f(&xs, &mut fp);
        xs[j] = x[j] - h;
        f(&xs, &mut fm);
        xs[j] = x[j];
        for i in 0..outputs {
            jac[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    jac
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_for_a_quadratic_and_matches_the_analytic_jacobian() {
        // f(x, y) = (x² y, sin x + y): J = [[2xy, x²], [cos x, 1]].
        let f = |v: &SVector<f64, 2>| SVector::<f64, 2>::new(v[0] * v[0] * v[1], v[0].sin() + v[1]);
        let x = SVector::<f64, 2>::new(0.7, -1.3);
        let j = central_difference_fixed(f, &x, |_, _| 1e-5);
        assert!((j[(0, 0)] - 2.0 * 0.7 * -1.3).abs() < 1e-9);
        assert!((j[(0, 1)] - 0.49).abs() < 1e-9);
        assert!((j[(1, 0)] - 0.7f64.cos()).abs() < 1e-9);
        assert!((j[(1, 1)] - 1.0).abs() < 1e-9);
        let d = central_difference(
            |v, out| {
                out[0] = v[0] * v[0] * v[1];
                out[1] = v[0].sin() + v[1];
            },
            &[0.7, -1.3],
            &[1e-5, 1e-5],
            2,
        );
        for i in 0..2 {
            for k in 0..2 {
                assert!((d[(i, k)] - j[(i, k)]).abs() < 1e-12);
            }
        }
    }
}
