//! TEMPORARY STUB (replaced by the sampling branch).
#![allow(missing_docs, unused)]
use crate::error::Result;
use serde::{Deserialize, Serialize};
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Distribution {
    Uniform([f64; 2]),
    Normal([f64; 2]),
    TruncatedNormal([f64; 4]),
}
impl Distribution {
    pub fn validate(&self, who: &str) -> Result<()> {
        Ok(())
    }
    pub fn quantile(&self, u: f64) -> f64 {
        match self {
            Distribution::Uniform([a, b]) => a + (b - a) * u,
            Distribution::Normal([m, s]) => m + s * (u - 0.5),
            Distribution::TruncatedNormal([m, s, _, _]) => m + s * (u - 0.5),
        }
    }
}
pub fn grid_size(levels: &[Vec<f64>]) -> Result<usize> {
    Ok(levels.iter().map(|l| l.len()).product())
}
pub fn grid_point(levels: &[Vec<f64>], mut index: usize) -> Vec<f64> {
    let mut out = vec![0.0; levels.len()];
    for (i, l) in levels.iter().enumerate().rev() {
        out[i] = l[index % l.len()];
        index /= l.len();
    }
    out
}
pub fn latin_hypercube(n: usize, d: usize, seed: u64) -> Vec<Vec<f64>> {
    (0..n)
        .map(|i| vec![(i as f64 + 0.5) / n as f64; d])
        .collect()
}
pub fn monte_carlo(n: usize, d: usize, seed: u64) -> Vec<Vec<f64>> {
    latin_hypercube(n, d, seed)
}
pub const GENERATOR: &str = "stub";
