//! Sample statistics of Monte Carlo results: mean, standard deviation, percentiles.
//!
//! Percentiles interpolate linearly between order statistics (Hyndman & Fan 1996, definition
//! 7: the position is p·(n − 1) in the sorted sample), the default of numpy and R, so numbers
//! can be checked against `numpy.percentile`.

/// The mean and the sample standard deviation (n − 1 in the denominator) of `values`; `None`
/// for fewer than two values or any non-finite one.
pub fn mean_sd(values: &[f64]) -> Option<(f64, f64)> {
    if values.len() < 2 || values.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    Some((mean, var.sqrt()))
}

/// The `p`-th percentile (0 ≤ p ≤ 100) of an ascending `sorted` sample (Hyndman & Fan
/// definition 7); `None` when empty or `p` is outside [0, 100].
pub fn percentile_of_sorted(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() || !(0.0..=100.0).contains(&p) {
        return None;
    }
    let h = p / 100.0 * (sorted.len() - 1) as f64;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    Some(sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo]))
}

/// The percentiles `ps` of `values` (sorted here, NaN-free required); `None` when `values` is
/// empty, holds a non-finite value, or a `p` is outside [0, 100].
pub fn percentiles(values: &[f64], ps: &[f64]) -> Option<Vec<f64>> {
    if values.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    ps.iter()
        .map(|&p| percentile_of_sorted(&sorted, p))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_match_definition_7() {
        // numpy.percentile([1, 2, 3, 4], [0, 25, 50, 90, 100]) = [1, 1.75, 2.5, 3.7, 4].
        let p = percentiles(&[4.0, 1.0, 3.0, 2.0], &[0.0, 25.0, 50.0, 90.0, 100.0]).unwrap();
        for (a, b) in p.iter().zip([1.0, 1.75, 2.5, 3.7, 4.0]) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
        assert!(percentiles(&[], &[50.0]).is_none());
        assert!(percentiles(&[1.0, f64::NAN], &[50.0]).is_none());
        assert!(percentiles(&[1.0], &[101.0]).is_none());
    }

    #[test]
    fn mean_and_sd_by_hand() {
        // 2, 4, 4, 4, 5, 5, 7, 9: mean 5, Σ(x − 5)² = 32, s = √(32/7).
        let (m, s) = mean_sd(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]).unwrap();
        assert!((m - 5.0).abs() < 1e-15);
        assert!((s - (32.0f64 / 7.0).sqrt()).abs() < 1e-14);
        assert!(mean_sd(&[1.0]).is_none());
    }
}
