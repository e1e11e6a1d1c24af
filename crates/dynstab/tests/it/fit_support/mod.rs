//! Shared helpers of the `fit_*` integration tests: a seeded Gaussian generator and CSV writing.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// SplitMix64 (Steele, Lea & Flood 2014) with Box–Muller normals: small, seeded, reproducible.
pub struct Rng(u64);

impl Rng {
    /// A generator with the given seed.
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    /// Uniform in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Standard normal.
    pub fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

/// Writes columns as CSV with a header; returns the path.
pub fn write_csv(dir: &Path, name: &str, header: &[&str], cols: &[&[f64]]) -> PathBuf {
    let mut s = header.join(",");
    s.push('\n');
    for i in 0..cols[0].len() {
        for (j, c) in cols.iter().enumerate() {
            if j > 0 {
                s.push(',');
            }
            write!(s, "{:.15e}", c[i]).unwrap();
        }
        s.push('\n');
    }
    let p = dir.join(name);
    std::fs::write(&p, s).unwrap();
    p
}

/// Damped oscillation released from rest at `psi0` after `hold` seconds:
/// ψ = ψ0 e^(−ζωn t)(cos ωd t + ζωn/ωd sin ωd t), the exact solution of ψ̈ + 2ζωnψ̇ + ωn²ψ = 0.
pub fn released(zeta: f64, wn: f64, psi0: f64, hold: f64, t: &[f64]) -> Vec<f64> {
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let s = zeta * wn;
    t.iter()
        .map(|&ti| {
            let tr = ti - hold;
            if tr <= 0.0 {
                psi0
            } else {
                psi0 * (-s * tr).exp() * ((wd * tr).cos() + s / wd * (wd * tr).sin())
            }
        })
        .collect()
}

/// Uniform time base of `n` samples at step `h` starting at `t0`.
pub fn times(n: usize, h: f64, t0: f64) -> Vec<f64> {
    (0..n).map(|i| t0 + i as f64 * h).collect()
}
