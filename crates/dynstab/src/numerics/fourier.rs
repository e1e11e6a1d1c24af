//! Fourier integrals of sampled series over a window of whole periods: the mean, in-phase
//! (sine) and quadrature (cosine) components of harmonics 1..=H (Klein & Morelli, *Aircraft
//! System Identification*, 2006, ch. 8 on forced-oscillation data; the trapezoidal rule for
//! periodic integrands, Trefethen & Weideman, "The exponentially convergent trapezoidal rule",
//! SIAM Review 56, 2014).
//!
//! With ψ = ω(t − a) over a window [a, b] of length L:
//! `mean = (1/L)∫f dt`, `sin[h−1] = (2/L)∫f sin hψ dt`, `cos[h−1] = (2/L)∫f cos hψ dt`.

/// Fourier coefficients of one series over a window: `f ≈ mean + Σₕ sin[h−1] sin hψ +
/// cos[h−1] cos hψ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fourier<const H: usize> {
    /// Mean over the window.
    pub mean: f64,
    /// In-phase (sine) components of harmonics 1..=H.
    pub sin: [f64; H],
    /// Quadrature (cosine) components of harmonics 1..=H.
    pub cos: [f64; H],
}

impl<const H: usize> Fourier<H> {
    /// Amplitude √(sin² + cos²) of harmonic `h` (1-based); 0 outside 1..=H.
    pub fn amplitude(&self, h: usize) -> f64 {
        match h.checked_sub(1) {
            Some(i) if i < H => self.sin[i].hypot(self.cos[i]),
            _ => 0.0,
        }
    }
}

/// A quadrature node: time, sample index, and the linear-interpolation weight toward the next
/// sample (0 on a sample).
type Node = (f64, usize, f64);

/// Fourier integrals over `[a, b]` (a whole number of periods 2π/ω) of each series sampled at
/// the increasing times `t`, by the trapezoidal rule on the samples, the ends interpolated
/// linearly when they fall between samples. Exact for trigonometric polynomials of degree < N
/// when the window spans an integer number N of samples per period; O(h²) otherwise. Times
/// within `eps` of a sample are that sample. `a` and `b` must lie inside `[t₀, t_end]` and `t`
/// must hold at least two samples.
pub fn fourier<const H: usize>(
    t: &[f64],
    series: &[&[f64]],
    a: f64,
    b: f64,
    omega: f64,
    eps: f64,
) -> Vec<Fourier<H>> {
    let nodes = window_nodes(t, a, b, eps);
    let mut acc = vec![
        Fourier::<H> {
            mean: 0.0,
            sin: [0.0; H],
            cos: [0.0; H],
        };
        series.len()
    ];
    let last = nodes.len() - 1;
    for (k, &(tk, i, w)) in nodes.iter().enumerate() {
        // Trapezoid weight: half of each adjacent interval.
        let left = if k > 0 { tk - nodes[k - 1].0 } else { 0.0 };
        let right = if k < last { nodes[k + 1].0 - tk } else { 0.0 };
        let weight = 0.5 * (left + right);
        let (sin_h, cos_h) = harmonics::<H>(omega * (tk - a));
        for (s, acc_j) in series.iter().zip(acc.iter_mut()) {
            let v = if w == 0.0 {
                s[i]
            } else {
                s[i] * (1.0 - w) + s[i + 1] * w
            };
            let f = weight * v;
            acc_j.mean += f;
            for h in 0..H {
                acc_j.sin[h] += f * sin_h[h];
                acc_j.cos[h] += f * cos_h[h];
            }
        }
    }
    let len = b - a;
    for f in acc.iter_mut() {
        f.mean /= len;
        for h in 0..H {
            f.sin[h] = 2.0 * f.sin[h] / len;
            f.cos[h] = 2.0 * f.cos[h] / len;
        }
    }
    acc
}

/// The quadrature nodes of `[a, b]`: the (possibly interpolated) ends and every sample
/// strictly between them.
fn window_nodes(t: &[f64], a: f64, b: f64, eps: f64) -> Vec<Node> {
    let node = |x: f64| -> Node {
        let j = t.partition_point(|&v| v < x - eps);
        if j < t.len() && (t[j] - x).abs() <= eps {
            (t[j], j, 0.0)
        } else {
            // Invariant (documented precondition): x lies inside [t0, t_end], so 1 ≤ j < n.
            let j = j.clamp(1, t.len() - 1);
            let w = (x - t[j - 1]) / (t[j] - t[j - 1]);
            (x, j - 1, w)
        }
    };
    let start = node(a);
    let end = node(b);
    let mut nodes = Vec::with_capacity(((b - a) / (t[1] - t[0])).max(0.0) as usize + 3);
    nodes.push(start);
    for (i, &ti) in t.iter().enumerate().skip(start.1 + 1) {
        if ti >= end.0 - eps {
            break;
        }
        nodes.push((ti, i, 0.0));
    }
    nodes.push(end);
    nodes
}

/// `(sin hψ, cos hψ)` for h = 1..=H, the multiples by the angle-addition recurrence.
pub fn harmonics<const H: usize>(psi: f64) -> ([f64; H], [f64; H]) {
    let (s1, c1) = psi.sin_cos();
    let (mut sin_h, mut cos_h) = ([0.0; H], [0.0; H]);
    let (mut s, mut co) = (s1, c1);
    for h in 0..H {
        sin_h[h] = s;
        cos_h[h] = co;
        let ns = s * c1 + co * s1;
        let nc = co * c1 - s * s1;
        s = ns;
        co = nc;
    }
    (sin_h, cos_h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn exact_harmonics_on_an_aligned_grid() {
        // 100 samples per period, 2 periods: the trapezoid is exact for harmonics below 100.
        let t: Vec<f64> = (0..=400).map(|i| i as f64 * 0.01).collect();
        let w = 2.0 * PI;
        let s: Vec<f64> = t
            .iter()
            .map(|&x| 0.3 + 2.0 * (w * x).sin() - 0.5 * (w * x).cos() + 0.1 * (3.0 * w * x).sin())
            .collect();
        let f = fourier::<5>(&t, &[&s], 1.0, 3.0, w, 1e-8)[0];
        assert!((f.mean - 0.3).abs() < 1e-13);
        assert!((f.sin[0] - 2.0).abs() < 1e-13 && (f.cos[0] + 0.5).abs() < 1e-13);
        assert!((f.sin[2] - 0.1).abs() < 1e-13 && f.sin[1].abs() < 1e-13);
        assert!((f.amplitude(1) - 2.0f64.hypot(0.5)).abs() < 1e-13 && f.amplitude(6) == 0.0);
    }

    #[test]
    fn window_between_samples_is_second_order() {
        // Window ends fall between samples: the error shrinks ~h² (factor ≈4 per halving).
        let err = |h: f64| {
            let t: Vec<f64> = (0..=(3.0 / h) as usize).map(|i| i as f64 * h).collect();
            let w = 2.0 * PI / 0.977;
            let s: Vec<f64> = t.iter().map(|&x| (w * x).sin()).collect();
            let f = fourier::<1>(&t, &[&s], 0.123_456, 0.123_456 + 2.0 * 0.977, w, 1e-9 * h)[0];
            let phase = w * 0.123_456;
            // sin(ψ + wa) has in-phase cos(wa), quadrature sin(wa).
            (f.sin[0] - phase.cos()).abs() + (f.cos[0] - phase.sin()).abs()
        };
        let (e1, e2) = (err(0.01), err(0.005));
        assert!(e1 < 2e-4, "{e1}");
        assert!(e2 < e1 / 2.5, "{e1} {e2}");
    }

    #[test]
    fn recurrence_matches_direct_multiples() {
        let (s, c) = harmonics::<5>(0.7);
        for h in 0..5 {
            let hp = (h + 1) as f64 * 0.7;
            assert!((s[h] - hp.sin()).abs() < 1e-14 && (c[h] - hp.cos()).abs() < 1e-14);
        }
    }
}
