//! Standard errors and correlations of the linear derivatives: the aircraft file's
//! `[aero.uncertainty]` and `[aero.correlation]` tables (docs/aircraft-format.md).
//!
//! A derivative `Cm_alpha` with standard error σ is read as a normal random variable
//! N(Cm_alpha, σ²); correlations ρ(a, b) make the derivatives jointly normal with covariance
//! Σ_ab = ρ_ab σ_a σ_b. Derivatives without an entry are exact. Who writes the numbers says
//! what they mean in `source`: a fit's standard errors (`fit … --write-aero`), the lattice's
//! discretisation estimate (`derivatives --write-aero`), an identification's Cramér–Rao bounds.
//! The propagation into modes and levels is `linear::uncertainty`.

use std::collections::BTreeMap;

use nalgebra::DMatrix;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use super::LinearDerivatives;
use crate::error::{Error, Result};

/// The standard errors and correlations of a derivative set.
///
/// In a file: `[aero.uncertainty]` holds `NAME = sigma` (the derivative's own unit: per rad,
/// per unit nondimensional rate) and an optional `source = "…"`; `[aero.correlation]` holds
/// `NAME = { OTHER = rho, … }`, each pair once (either order), −1 ≤ ρ ≤ 1.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct DerivativeUncertainty {
    /// Standard error of each uncertain derivative, keyed by its `[aero]` name.
    pub standard_errors: BTreeMap<String, f64>,
    /// Correlation coefficients of pairs of uncertain derivatives, keyed `(a, b)` with a < b.
    #[serde(with = "pair_map")]
    pub correlations: BTreeMap<(String, String), f64>,
    /// What the numbers are (e.g. "fit forced: least-squares standard errors").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
}

/// The covariance of the uncertain derivatives, in the order of `names`.
#[derive(Debug, Clone, PartialEq)]
pub struct Covariance {
    /// Derivative names (those with a positive standard error), sorted.
    pub names: Vec<String>,
    /// Σ, per the names' units squared.
    pub matrix: DMatrix<f64>,
}

impl DerivativeUncertainty {
    /// Whether no derivative is uncertain.
    pub fn is_empty(&self) -> bool {
        self.standard_errors.values().all(|&s| s == 0.0)
    }

    /// Sets the standard error of `name` (`sigma` ≥ 0, finite; checked by [`Self::validate`]).
    pub fn set(&mut self, name: &str, sigma: f64) {
        self.standard_errors.insert(name.to_string(), sigma);
    }

    /// Sets the correlation of `a` and `b` (stored once, in name order).
    pub fn set_correlation(&mut self, a: &str, b: &str, rho: f64) {
        self.correlations.insert(ordered(a, b), rho);
    }

    /// The correlation of `a` and `b` (1 for a = b, 0 when not given).
    pub fn correlation(&self, a: &str, b: &str) -> f64 {
        if a == b {
            return 1.0;
        }
        self.correlations
            .get(&ordered(a, b))
            .copied()
            .unwrap_or(0.0)
    }

    /// The standard error of `name` (0 when it has none).
    pub fn sigma(&self, name: &str) -> f64 {
        self.standard_errors.get(name).copied().unwrap_or(0.0)
    }

    /// Checks that every name is a derivative of the linear model, every σ is finite and
    /// non-negative, every ρ in [−1, 1] between two derivatives that have a σ, and that the
    /// correlation matrix is positive semi-definite (a covariance). `who` names the file.
    pub fn validate(&self, who: &str) -> Result<()> {
        let probe = LinearDerivatives::default();
        for (name, &sigma) in &self.standard_errors {
            if probe.get(name).is_none() || name == "oswald" || name == "aspect_ratio" {
                return Err(invalid(who, &format!("unknown derivative '{name}'")));
            }
            if !sigma.is_finite() || sigma < 0.0 {
                return Err(invalid(
                    who,
                    &format!("the standard error of {name} must be finite and ≥ 0, got {sigma}"),
                ));
            }
        }
        for ((a, b), &rho) in &self.correlations {
            for n in [a, b] {
                if !self.standard_errors.contains_key(n) {
                    return Err(invalid(
                        who,
                        &format!("correlation of {a} and {b}: {n} has no standard error"),
                    ));
                }
            }
            if a == b || !rho.is_finite() || rho.abs() > 1.0 {
                return Err(invalid(
                    who,
                    &format!(
                        "correlation of {a} and {b} must be in [-1, 1] between two derivatives, got {rho}"
                    ),
                ));
            }
        }
        self.factor()
            .map(|_| ())
            .map_err(|e| invalid(who, &e.to_string()))
    }

    /// The covariance of the derivatives with a positive standard error.
    pub fn covariance(&self) -> Covariance {
        let names: Vec<String> = self
            .standard_errors
            .iter()
            .filter(|(_, s)| **s > 0.0)
            .map(|(n, _)| n.clone())
            .collect();
        let n = names.len();
        let matrix = DMatrix::from_fn(n, n, |i, j| {
            self.correlation(&names[i], &names[j]) * self.sigma(&names[i]) * self.sigma(&names[j])
        });
        Covariance { names, matrix }
    }

    /// A factor L with L Lᵀ = Σ, from the eigen-decomposition (Σ may be singular, e.g. ρ = ±1):
    /// L = V √Λ. An error if Σ has an eigenvalue below −1e-10 of its largest.
    pub fn factor(&self) -> Result<(Vec<String>, DMatrix<f64>)> {
        let cov = self.covariance();
        let n = cov.names.len();
        if n == 0 {
            return Ok((cov.names, DMatrix::zeros(0, 0)));
        }
        // Factor the correlation matrix (unit diagonal, well scaled) and scale by σ after.
        let sig: Vec<f64> = cov.names.iter().map(|a| self.sigma(a)).collect();
        let corr = DMatrix::from_fn(n, n, |i, j| cov.matrix[(i, j)] / (sig[i] * sig[j]));
        let eig = corr.symmetric_eigen();
        let largest = eig.eigenvalues.max();
        if eig.eigenvalues.min() < -1e-10 * largest.max(1.0) {
            return Err(Error::InvalidInput(format!(
                "the correlations of {} are not a correlation matrix (an eigenvalue is {:.3e} < 0)",
                cov.names.join(", "),
                eig.eigenvalues.min()
            )));
        }
        let mut l = eig.eigenvectors.clone();
        for (j, lam) in eig.eigenvalues.iter().enumerate() {
            let s = lam.max(0.0).sqrt();
            l.column_mut(j).scale_mut(s);
        }
        for (i, s) in sig.iter().enumerate() {
            l.row_mut(i).scale_mut(*s);
        }
        Ok((cov.names, l))
    }

    /// `count` derivative sets drawn from N(`nominal`, Σ), reproducible by `seed` (ChaCha8,
    /// standard normals from `rand_distr`): sample k is nominal + L z_k. The nominal set's
    /// other fields are kept.
    pub fn sample(
        &self,
        nominal: &LinearDerivatives,
        count: usize,
        seed: u64,
    ) -> Result<Vec<LinearDerivatives>> {
        let (names, l) = self.factor()?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n = names.len();
        let mut out = Vec::with_capacity(count);
        let mut z = vec![0.0; n];
        for _ in 0..count {
            for zi in z.iter_mut() {
                *zi = StandardNormal.sample(&mut rng);
            }
            let mut d = *nominal;
            for (i, name) in names.iter().enumerate() {
                let delta: f64 = (0..n).map(|j| l[(i, j)] * z[j]).sum();
                // Every name was checked against the model's keys by `validate`; one that is
                // not is skipped rather than guessed.
                if let Some(v) = d.get_mut(name) {
                    *v += delta;
                }
            }
            out.push(d);
        }
        Ok(out)
    }

    /// This set with `other`'s entries added (`other` wins where both give a derivative).
    pub fn merged(&self, other: &DerivativeUncertainty) -> DerivativeUncertainty {
        let mut m = self.clone();
        for (k, v) in &other.standard_errors {
            m.standard_errors.insert(k.clone(), *v);
        }
        for (k, v) in &other.correlations {
            m.correlations.insert(k.clone(), *v);
        }
        m.source = match (&self.source, &other.source) {
            (Some(a), Some(b)) if a != b => Some(format!("{a}; {b}")),
            (a, b) => b.clone().or_else(|| a.clone()),
        };
        m
    }
}

fn ordered(a: &str, b: &str) -> (String, String) {
    if a <= b {
        (a.to_string(), b.to_string())
    } else {
        (b.to_string(), a.to_string())
    }
}

fn invalid(who: &str, what: &str) -> Error {
    Error::InvalidInput(format!(
        "{who}: [aero.uncertainty]/[aero.correlation]: {what}"
    ))
}

/// Serialises the pair-keyed correlations as `{ "a": { "b": rho } }` (the file's shape).
mod pair_map {
    use std::collections::BTreeMap;

    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    type Pairs = BTreeMap<(String, String), f64>;

    pub fn serialize<S: Serializer>(m: &Pairs, s: S) -> Result<S::Ok, S::Error> {
        let mut nested: BTreeMap<&str, BTreeMap<&str, f64>> = BTreeMap::new();
        for ((a, b), rho) in m {
            nested.entry(a).or_default().insert(b, *rho);
        }
        nested.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Pairs, D::Error> {
        let nested: BTreeMap<String, BTreeMap<String, f64>> = BTreeMap::deserialize(d)?;
        let mut m = Pairs::new();
        for (a, row) in nested {
            for (b, rho) in row {
                m.insert(super::ordered(&a, &b), rho);
            }
        }
        Ok(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two() -> DerivativeUncertainty {
        let mut u = DerivativeUncertainty::default();
        u.set("Cm_alpha", 0.1);
        u.set("Cm_q", 2.0);
        u.set_correlation("Cm_q", "Cm_alpha", -0.6);
        u
    }

    #[test]
    fn factor_reproduces_the_covariance() {
        let u = two();
        let (names, l) = u.factor().unwrap();
        assert_eq!(names, ["Cm_alpha", "Cm_q"]);
        let s = &l * l.transpose();
        // Σ = [[σa², ρσaσb], [ρσaσb, σb²]] by hand.
        assert!((s[(0, 0)] - 0.01).abs() < 1e-15);
        assert!((s[(1, 1)] - 4.0).abs() < 1e-12);
        assert!((s[(0, 1)] - (-0.6 * 0.1 * 2.0)).abs() < 1e-14);
    }

    #[test]
    fn samples_have_the_given_moments_and_are_reproducible() {
        let u = two();
        let nominal = LinearDerivatives {
            Cm_alpha: -1.0,
            Cm_q: -10.0,
            ..LinearDerivatives::default()
        };
        let n = 20_000;
        let s = u.sample(&nominal, n, 7).unwrap();
        assert_eq!(s, u.sample(&nominal, n, 7).unwrap());
        assert_ne!(s[0], u.sample(&nominal, 1, 8).unwrap()[0]);
        let a: Vec<f64> = s.iter().map(|d| d.Cm_alpha).collect();
        let q: Vec<f64> = s.iter().map(|d| d.Cm_q).collect();
        let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
        let (ma, mq) = (mean(&a), mean(&q));
        let sd = |x: &[f64], m: f64| {
            (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
        };
        let (sa, sq) = (sd(&a, ma), sd(&q, mq));
        let r = a
            .iter()
            .zip(&q)
            .map(|(x, y)| (x - ma) * (y - mq))
            .sum::<f64>()
            / ((n - 1) as f64 * sa * sq);
        // Sampling errors at n = 20000: mean σ/√n, sd σ/√(2n), ρ (1 − ρ²)/√n; 4 of them.
        assert!((ma + 1.0).abs() < 4.0 * 0.1 / (n as f64).sqrt());
        assert!((mq + 10.0).abs() < 4.0 * 2.0 / (n as f64).sqrt());
        assert!((sa / 0.1 - 1.0).abs() < 4.0 / (2.0 * n as f64).sqrt());
        assert!((sq / 2.0 - 1.0).abs() < 4.0 / (2.0 * n as f64).sqrt());
        assert!((r + 0.6).abs() < 4.0 * 0.64 / (n as f64).sqrt());
        // Untouched derivatives stay exact.
        assert!(s.iter().all(|d| d.Cn_r == 0.0));
    }

    #[test]
    fn bad_tables_are_refused() {
        let mut u = two();
        u.set("Cm_nothing", 1.0);
        assert!(
            u.validate("f.toml")
                .unwrap_err()
                .to_string()
                .contains("Cm_nothing")
        );
        let mut u = two();
        u.set("Cm_q", f64::NAN);
        assert!(u.validate("f.toml").is_err());
        let mut u = two();
        u.set_correlation("Cm_alpha", "Cm_q", 1.5);
        assert!(u.validate("f.toml").is_err());
        // Three derivatives, pairwise ρ = −0.9: not positive semi-definite.
        let mut u = two();
        u.set("CL_alpha", 0.2);
        u.set_correlation("Cm_alpha", "Cm_q", -0.9);
        u.set_correlation("Cm_alpha", "CL_alpha", -0.9);
        u.set_correlation("Cm_q", "CL_alpha", -0.9);
        assert!(
            u.validate("f.toml")
                .unwrap_err()
                .to_string()
                .contains("not a correlation")
        );
        assert!(two().validate("f.toml").is_ok());
    }
}
