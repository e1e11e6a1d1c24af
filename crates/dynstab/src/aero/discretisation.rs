//! Discretisation error of a lattice result: the one definition the steady lattice
//! (`derivatives`) and the unsteady one use (docs/vlm.md, "Discretisation error").
//!
//! A quantity f is computed on the same geometry at two or three lattice levels: fine (the
//! lattice as given, N vortices), coarse (every chordwise and spanwise count halved, ≈ N/4
//! vortices) and coarser (halved again, ≈ N/16). With h the panel size, the refinement ratio
//! between two levels is r = h_coarse/h_fine = √(N_fine/N_coarse) (both directions halved, so
//! the vortex count goes with 1/h²); odd counts round up, so r is not exactly 2 and may differ
//! between the two pairs of levels.
//!
//! Assuming f(h) = f∞ + C·h^p (the asymptotic range), the error of the fine value is
//! e = (f₁ − f₂)/(r₂₁^p − 1), signed so that f∞ ≈ f₁ + e (Richardson extrapolation). With three
//! levels the order p is observed: for equal ratios p = ln(|f₃ − f₂|/|f₂ − f₁|)/ln r; for unequal
//! ones the fixed point p = (ln|ε₃₂/ε₂₁| + q(p))/ln r₂₁, q(p) = ln((r₂₁^p − 1)/(r₃₂^p − 1)),
//! ε_ij = f_i − f_j (Celik et al. 2008, "Procedure for estimation and reporting of uncertainty
//! due to discretization in CFD applications", J. Fluids Eng. 130, 078001, eq. 3–5). The
//! observed order is clamped to [`MIN_ORDER`]..[`MAX_ORDER`]. When the three values are not
//! monotone, the differences do not shrink, or fine and coarse agree to round-off, the
//! estimate falls back to |f₁ − f₂| with the order unknown ([`EstimateMethod`]). With two levels
//! only (a lattice that cannot be halved twice) the order [`ASSUMED_ORDER`] is assumed.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Smallest observed order used: a slower apparent convergence is taken as order ½, which caps
/// the estimate at |f₁ − f₂|/(r^½ − 1) ≈ 2.4 |f₁ − f₂| for r = 2 (p → 0 would make it infinite).
pub const MIN_ORDER: f64 = 0.5;

/// Largest observed order used: a faster apparent convergence (often a coincidence of three
/// values) is taken as order 4, which keeps the estimate from vanishing.
pub const MAX_ORDER: f64 = 4.0;

/// Order assumed with two levels only: 1, the lowest order of the lattice's errors (the
/// spanwise step of a uniformly spaced lattice at a tip or a kink). It is conservative for a
/// lattice converging at order 2: the estimate is then r + 1 = 3 times the true error for r = 2.
pub const ASSUMED_ORDER: f64 = 1.0;

/// Differences below this fraction of the family's largest magnitude (the scale of
/// [`estimate`]) are round-off: the LU solve's relative accuracy is about 10⁻¹² times the
/// system's condition number.
pub const ROUND_OFF: f64 = 1e-9;

/// Values below this fraction of their family's largest magnitude have no relative error
/// ([`ErrorEstimate::relative`] is `None`): they are zero by symmetry (Cl_alpha of a symmetric
/// aircraft at β = 0) or negligible beside the family's others.
pub const RELATIVE_FLOOR: f64 = 1e-4;

/// Absolute floor of the same rule, for a family whose values are all zero or round-off (the
/// totals of a flat plate at α = 0): coefficients below 10⁻⁹ have no relative error.
pub const ABSOLUTE_FLOOR: f64 = 1e-9;

/// How an [`ErrorEstimate`] was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EstimateMethod {
    /// Three levels converging monotonically: Richardson with the observed order.
    Richardson,
    /// Three levels converging monotonically, the observed order outside
    /// [`MIN_ORDER`]..[`MAX_ORDER`] and clamped to it.
    RichardsonClamped,
    /// Two levels only: Richardson with the order [`ASSUMED_ORDER`].
    TwoLevels,
    /// Three levels, not monotone (f₂ − f₁ and f₃ − f₂ of opposite signs): |f₁ − f₂|, order
    /// unknown, direction unknown.
    Oscillating,
    /// Three levels whose differences do not shrink under refinement (|f₂ − f₁| ≥ |f₃ − f₂|):
    /// outside the asymptotic range; |f₁ − f₂|, order unknown, direction unknown.
    NotConverging,
    /// Fine and coarse agree to round-off ([`ROUND_OFF`]): |f₁ − f₂|, order unknown.
    RoundOff,
}

impl EstimateMethod {
    /// Whether the error is signed (f∞ ≈ f₁ + error); otherwise it is a magnitude.
    pub fn is_signed(self) -> bool {
        matches!(
            self,
            EstimateMethod::Richardson
                | EstimateMethod::RichardsonClamped
                | EstimateMethod::TwoLevels
        )
    }
}

/// The discretisation error of one quantity at the fine level.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ErrorEstimate {
    /// Error of the fine value, in the quantity's unit: signed (the converged value is about
    /// fine + error) for the Richardson methods, a magnitude (≥ 0) for the fall-backs
    /// ([`EstimateMethod::is_signed`]).
    pub error: f64,
    /// `error` / |fine value|; `None` for a value below the family's floor
    /// ([`RELATIVE_FLOOR`], [`ABSOLUTE_FLOOR`]).
    pub relative: Option<f64>,
    /// The order used: observed (possibly clamped) with three levels, assumed with two;
    /// `None` for the fall-backs.
    pub order: Option<f64>,
    /// How the estimate was made.
    pub method: EstimateMethod,
}

impl ErrorEstimate {
    /// |error|: the size of the estimate whatever its method.
    pub fn magnitude(&self) -> f64 {
        self.error.abs()
    }
}

/// The lattice levels of an estimate: their vortex counts, fine first.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Levels {
    vortices: Vec<usize>,
}

impl Levels {
    /// Two or three levels, fine first, each with fewer vortices than the one before (at least
    /// one).
    pub fn new(vortices: Vec<usize>) -> Result<Levels> {
        let decreasing = vortices.windows(2).all(|w| w[1] < w[0]);
        if !(2..=3).contains(&vortices.len()) || !decreasing || vortices.contains(&0) {
            return Err(Error::InvalidInput(format!(
                "discretisation error: needs two or three lattice levels of decreasing, \
                 positive vortex counts (fine first), got {vortices:?}"
            )));
        }
        Ok(Levels { vortices })
    }

    /// Vortex counts, fine first.
    pub fn vortices(&self) -> &[usize] {
        &self.vortices
    }

    /// Refinement ratios r₂₁ (fine to coarse) and, with three levels, r₃₂: √(N_i/N_{i+1}).
    pub fn ratios(&self) -> Vec<f64> {
        self.vortices
            .windows(2)
            .map(|w| (w[0] as f64 / w[1] as f64).sqrt())
            .collect()
    }
}

/// The discretisation error of the fine value of one quantity from its `values` at `levels`
/// (fine first). `scale` is the largest magnitude of the quantity's family (the derivatives of
/// one table, say): it sets the round-off level and the floor of the relative error (0: the
/// quantity's own values).
pub fn estimate(levels: &Levels, values: &[f64], scale: f64) -> Result<ErrorEstimate> {
    if values.len() != levels.vortices.len() || values.iter().any(|v| !v.is_finite()) {
        return Err(Error::InvalidInput(format!(
            "discretisation error: needs one finite value per level ({} levels), got {values:?}",
            levels.vortices.len()
        )));
    }
    let own = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let scale = if scale.is_finite() {
        scale.max(own)
    } else {
        own
    };
    let (error, order, method) = error_and_order(&levels.ratios(), values, ROUND_OFF * scale);
    let floor = (RELATIVE_FLOOR * scale).max(ABSOLUTE_FLOOR);
    let relative = (values[0].abs() > floor).then(|| error / values[0].abs());
    Ok(ErrorEstimate {
        error,
        relative,
        order,
        method,
    })
}

/// The estimate of every quantity of a family from its values at each level (`values[i]` the
/// map of level i, fine first); a quantity missing from a coarse level is left out. The scale
/// of the family is the largest fine magnitude.
pub fn estimate_family(
    levels: &Levels,
    values: &[BTreeMap<String, f64>],
) -> Result<BTreeMap<String, ErrorEstimate>> {
    let Some(fine) = values.first() else {
        return Err(Error::InvalidInput(
            "discretisation error: no levels' values".into(),
        ));
    };
    let scale = fine.values().fold(0.0_f64, |m, v| m.max(v.abs()));
    let mut out = BTreeMap::new();
    for name in fine.keys() {
        let series: Option<Vec<f64>> = values.iter().map(|m| m.get(name).copied()).collect();
        if let Some(series) = series {
            out.insert(name.clone(), estimate(levels, &series, scale)?);
        }
    }
    Ok(out)
}

/// Error, order and method from the ratios and values (fine first); `tol` is the round-off.
fn error_and_order(ratios: &[f64], f: &[f64], tol: f64) -> (f64, Option<f64>, EstimateMethod) {
    let e21 = f[1] - f[0];
    if e21.abs() <= tol {
        return (e21.abs(), None, EstimateMethod::RoundOff);
    }
    let r21 = ratios[0];
    if f.len() == 2 {
        let error = -e21 / (r21.powf(ASSUMED_ORDER) - 1.0);
        return (error, Some(ASSUMED_ORDER), EstimateMethod::TwoLevels);
    }
    let e32 = f[2] - f[1];
    if e32 * e21 < 0.0 {
        return (e21.abs(), None, EstimateMethod::Oscillating);
    }
    if e32.abs() <= e21.abs() {
        return (e21.abs(), None, EstimateMethod::NotConverging);
    }
    let observed = observed_order(r21, ratios[1], e32 / e21);
    let (order, method) = if (MIN_ORDER..=MAX_ORDER).contains(&observed) {
        (observed, EstimateMethod::Richardson)
    } else {
        (
            observed.clamp(MIN_ORDER, MAX_ORDER),
            EstimateMethod::RichardsonClamped,
        )
    };
    (-e21 / (r21.powf(order) - 1.0), Some(order), method)
}

/// The observed order for ratio ε₃₂/ε₂₁ = `q` > 1 (monotone, converging): the fixed point of
/// p = (ln q + ln((r₂₁^p − 1)/(r₃₂^p − 1)))/ln r₂₁ (Celik et al. 2008, eq. 3–5 with s = 1),
/// exact in one step for equal ratios. Iterated from the equal-ratio value; a value beyond
/// the clamping range stops the iteration (it is clamped anyway).
fn observed_order(r21: f64, r32: f64, q: f64) -> f64 {
    let ln_r = r21.ln();
    let mut p = q.ln() / ln_r;
    for _ in 0..100 {
        if !(p.is_finite() && p > 1e-3 && p < 4.0 * MAX_ORDER) {
            break;
        }
        let next = (q.ln() + ((r21.powf(p) - 1.0) / (r32.powf(p) - 1.0)).ln()) / ln_r;
        let done = (next - p).abs() <= 1e-13 * p.abs().max(1.0);
        p = next;
        if done {
            break;
        }
    }
    if p.is_finite() { p } else { MAX_ORDER }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f(h) = f∞ + C h^p at the panel sizes of vortex counts n (h ∝ 1/√n).
    fn values(n: &[usize], f_inf: f64, c: f64, p: f64) -> Vec<f64> {
        n.iter()
            .map(|&k| f_inf + c * (1.0 / (k as f64).sqrt()).powf(p))
            .collect()
    }

    #[test]
    fn an_analytic_sequence_of_order_one_or_two_gives_its_order_and_error() {
        // Equal ratios (2) and unequal ones (odd counts rounded up: 11×7 → 6×4 → 3×2).
        for n in [vec![1600, 400, 100], vec![77, 24, 6]] {
            let levels = Levels::new(n.clone()).unwrap();
            for p in [1.0, 2.0] {
                for c in [3.0, -0.7] {
                    let f = values(&n, 1.5, c, p);
                    let e = estimate(&levels, &f, 0.0).unwrap();
                    assert_eq!(e.method, EstimateMethod::Richardson, "{n:?} p {p}");
                    let order = e.order.unwrap();
                    assert!((order - p).abs() < 1e-9, "{n:?}: order {order} vs {p}");
                    // The converged value is fine + error.
                    assert!((f[0] + e.error - 1.5).abs() < 1e-12, "{n:?} p {p}: {e:?}");
                    let exact = 1.5 - f[0];
                    assert!((e.relative.unwrap() - exact / f[0].abs()).abs() < 1e-10);
                }
            }
        }
    }

    #[test]
    fn two_levels_assume_order_one() {
        let levels = Levels::new(vec![400, 100]).unwrap();
        let f = values(&[400, 100], 2.0, 1.0, 1.0);
        let e = estimate(&levels, &f, 0.0).unwrap();
        assert_eq!(e.method, EstimateMethod::TwoLevels);
        assert_eq!(e.order, Some(1.0));
        // r = 2, order 1: error = (f₁ − f₂)/(2 − 1), exact for an order-1 sequence.
        assert!((e.error - (f[0] - f[1])).abs() < 1e-15);
        assert!((f[0] + e.error - 2.0).abs() < 1e-12);
    }

    #[test]
    fn non_monotone_slow_and_round_off_sequences_fall_back_to_the_difference() {
        let levels = Levels::new(vec![400, 100, 25]).unwrap();
        let osc = estimate(&levels, &[1.0, 1.1, 0.95], 0.0).unwrap();
        assert_eq!(osc.method, EstimateMethod::Oscillating);
        assert!((osc.error - 0.1).abs() < 1e-12 && osc.order.is_none());
        let grow = estimate(&levels, &[1.0, 1.2, 1.3], 0.0).unwrap();
        assert_eq!(grow.method, EstimateMethod::NotConverging);
        assert!((grow.error - 0.2).abs() < 1e-12);
        let flat = estimate(&levels, &[2.0, 2.0 + 1e-14, 2.0], 0.0).unwrap();
        assert_eq!(flat.method, EstimateMethod::RoundOff);
        assert!(flat.error < 1e-13);
        // Differences shrinking 1000-fold per halving: order ≈ 10, clamped to 4.
        let fast = estimate(&levels, &[1.0, 1.001, 2.0], 0.0).unwrap();
        assert_eq!(fast.method, EstimateMethod::RichardsonClamped);
        assert_eq!(fast.order, Some(MAX_ORDER));
        assert!((fast.error + 0.001 / 15.0).abs() < 1e-15);
    }

    #[test]
    fn a_value_zero_by_symmetry_has_no_relative_error_and_families_share_a_scale() {
        let levels = Levels::new(vec![400, 100, 25]).unwrap();
        let fine = BTreeMap::from([("CL_alpha".to_string(), 5.0), ("Cl_alpha".into(), 1e-17)]);
        let coarse = BTreeMap::from([("CL_alpha".to_string(), 4.9), ("Cl_alpha".into(), -2e-17)]);
        let coarser = BTreeMap::from([("CL_alpha".to_string(), 4.5)]);
        let out = estimate_family(&levels, &[fine, coarse, coarser]).unwrap();
        assert!(out["CL_alpha"].relative.is_some());
        // Cl_alpha is missing from the coarsest level: left out.
        assert!(!out.contains_key("Cl_alpha"));
        let two = Levels::new(vec![400, 100]).unwrap();
        let zero = estimate(&two, &[1e-17, -2e-17], 5.0).unwrap();
        assert_eq!(zero.method, EstimateMethod::RoundOff);
        assert_eq!(zero.relative, None);
    }

    #[test]
    fn bad_levels_or_values_are_refused() {
        assert!(Levels::new(vec![100]).is_err());
        assert!(Levels::new(vec![100, 100]).is_err());
        assert!(Levels::new(vec![100, 25, 0]).is_err());
        let levels = Levels::new(vec![100, 25]).unwrap();
        assert!(estimate(&levels, &[1.0], 0.0).is_err());
        assert!(estimate(&levels, &[1.0, f64::NAN], 0.0).is_err());
    }
}
