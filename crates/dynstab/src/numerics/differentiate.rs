//! Differentiation of uniformly sampled data by central finite differences (Fornberg,
//! "Generation of finite difference formulas on arbitrarily spaced grids", Math. Comp. 51,
//! 1988, Table 1).
//!
//! Interior samples use the fourth-order five-point stencil
//! f'ᵢ ≈ (fᵢ₋₂ − 8fᵢ₋₁ + 8fᵢ₊₁ − fᵢ₊₂)/(12h), whose error for a sinusoid of frequency ω is
//! about (ωh)⁴/30 relative; the two samples next to each end use second-order central and
//! one-sided three-point formulas.

/// Derivative of the samples `f` taken every `h`: fourth-order central differences inside,
/// second order at the two samples nearest each end. Two samples give their difference
/// quotient at both; fewer give zeros.
pub fn derivative(f: &[f64], h: f64) -> Vec<f64> {
    let n = f.len();
    let mut d = vec![0.0; n];
    if n < 3 {
        if n == 2 {
            d[0] = (f[1] - f[0]) / h;
            d[1] = d[0];
        }
        return d;
    }
    for i in 2..n.saturating_sub(2) {
        d[i] = (f[i - 2] - 8.0 * f[i - 1] + 8.0 * f[i + 1] - f[i + 2]) / (12.0 * h);
    }
    d[0] = (-3.0 * f[0] + 4.0 * f[1] - f[2]) / (2.0 * h);
    d[n - 1] = (3.0 * f[n - 1] - 4.0 * f[n - 2] + f[n - 3]) / (2.0 * h);
    if n >= 4 {
        d[1] = (f[2] - f[0]) / (2.0 * h);
        d[n - 2] = (f[n - 1] - f[n - 3]) / (2.0 * h);
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn sine_errors(h: f64) -> (f64, f64) {
        // Largest interior and end errors of the derivative of sin(2πt) over [0, 2].
        let n = (2.0 / h).round() as usize + 1;
        let f: Vec<f64> = (0..n).map(|i| (2.0 * PI * i as f64 * h).sin()).collect();
        let d = derivative(&f, h);
        let err = |i: usize| (d[i] - 2.0 * PI * (2.0 * PI * i as f64 * h).cos()).abs();
        let interior = (2..n - 2).map(err).fold(0.0, f64::max);
        let ends = [0, 1, n - 2, n - 1]
            .into_iter()
            .map(err)
            .fold(0.0, f64::max);
        (interior, ends)
    }

    #[test]
    fn fourth_order_inside_second_order_at_the_ends() {
        // Order = log2(e(h)/e(h/2)) on successive halvings: 4 ± 0.2 inside, 2 ± 0.2 at the ends.
        let hs = [0.02, 0.01, 0.005];
        let e: Vec<(f64, f64)> = hs.iter().map(|&h| sine_errors(h)).collect();
        for w in e.windows(2) {
            let inside = (w[0].0 / w[1].0).log2();
            let ends = (w[0].1 / w[1].1).log2();
            assert!((inside - 4.0).abs() < 0.2, "interior order {inside}");
            assert!((ends - 2.0).abs() < 0.2, "end order {ends}");
        }
    }

    #[test]
    fn fourth_order_derivative_of_sine() {
        // (ωh)⁴/30 with ωh = 0.0628: relative error below 1e-6 in the interior.
        let h = 0.01;
        let f: Vec<f64> = (0..200).map(|i| (2.0 * PI * i as f64 * h).sin()).collect();
        let d = derivative(&f, h);
        for (i, di) in d.iter().enumerate().take(198).skip(2) {
            let exact = 2.0 * PI * (2.0 * PI * i as f64 * h).cos();
            assert!((di - exact).abs() < 1e-5 * 2.0 * PI, "{i}");
        }
    }

    #[test]
    fn cubic_is_differentiated_exactly_inside() {
        // The five-point stencil is exact for polynomials of degree ≤ 4.
        let h = 0.1;
        let f: Vec<f64> = (0..20).map(|i| (i as f64 * h).powi(3)).collect();
        let d = derivative(&f, h);
        for (i, di) in d.iter().enumerate().take(18).skip(2) {
            let t = i as f64 * h;
            assert!((di - 3.0 * t * t).abs() < 1e-12, "{i}");
        }
        assert_eq!(derivative(&[1.0, 3.0], 0.5), vec![4.0, 4.0]);
        assert!(derivative(&[], 0.5).is_empty());
    }
}
