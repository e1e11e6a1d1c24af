//! The matrix exponential exp(M) by scaling and squaring with a truncated Taylor series
//! (Moler & Van Loan, "Nineteen dubious ways to compute the exponential of a matrix", SIAM
//! Review 20, 1978, method 3; Higham, *Functions of Matrices*, 2008, §10.3).
//!
//! M is scaled by 2⁻ˢ until its ∞-norm is at most 0.5, the series is summed to 20 terms and
//! the result squared s times. With ‖M/2ˢ‖ ≤ 0.5 the truncation error is below
//! 0.5²⁰/20! ≈ 4e-25 relative, far under rounding.

use nalgebra::DMatrix;

/// Number of Taylor terms summed after scaling.
const TAYLOR_TERMS: usize = 20;

/// ∞-norm bound of the scaled matrix.
const SCALED_NORM: f64 = 0.5;

/// exp(M) for a square matrix `m`.
pub fn expm(m: &DMatrix<f64>) -> DMatrix<f64> {
    let n = m.nrows();
    let norm = m.abs().row_sum().max();
    let squarings = if norm > SCALED_NORM {
        (norm / SCALED_NORM).log2().ceil() as u32
    } else {
        0
    };
    let scaled = m / 2f64.powi(squarings as i32);
    let mut term = DMatrix::identity(n, n);
    let mut sum = DMatrix::identity(n, n);
    for k in 1..=TAYLOR_TERMS {
        term = &term * &scaled / k as f64;
        sum += &term;
    }
    for _ in 0..squarings {
        sum = &sum * &sum;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_generator_gives_the_rotation_matrix() {
        // exp([[0, −θ], [θ, 0]]) = [[cos θ, −sin θ], [sin θ, cos θ]]; θ = 7.3 needs squarings.
        for theta in [0.3, 7.3] {
            let m = DMatrix::from_row_slice(2, 2, &[0.0, -theta, theta, 0.0]);
            let e = expm(&m);
            let (s, c) = f64::sin_cos(theta);
            let exact = DMatrix::from_row_slice(2, 2, &[c, -s, s, c]);
            assert!((e - exact).abs().max() < 1e-12, "theta {theta}");
        }
    }

    #[test]
    fn diagonal_and_nilpotent_matrices_are_exact() {
        // exp(diag(a, b)) = diag(eᵃ, eᵇ); exp of a strictly upper triangular N is I + N + N²/2.
        let d = DMatrix::from_row_slice(2, 2, &[-3.0, 0.0, 0.0, 1.5]);
        let e = expm(&d);
        assert!((e[(0, 0)] / (-3.0f64).exp() - 1.0).abs() < 1e-13);
        assert!((e[(1, 1)] / 1.5f64.exp() - 1.0).abs() < 1e-13);
        assert_eq!(e[(0, 1)], 0.0);
        let n = DMatrix::from_row_slice(3, 3, &[0.0, 2.0, 3.0, 0.0, 0.0, 4.0, 0.0, 0.0, 0.0]);
        let exact = DMatrix::identity(3, 3) + &n + &n * &n / 2.0;
        assert!((expm(&n) - exact).abs().max() < 1e-12);
        assert_eq!(expm(&DMatrix::zeros(2, 2)), DMatrix::identity(2, 2));
    }
}
