//! Propagation of the derivatives' uncertainty ([`crate::aero::DerivativeUncertainty`]) into the modes:
//! first order from eigenvalue sensitivities, and Monte Carlo over the derivatives.
//!
//! **First order.** For a mode's eigenvalue λ with right eigenvector v and left eigenvector w
//! (the row of V⁻¹ for λ, so wᵀv = 1), a change dA of the state matrix moves it by
//! dλ = wᵀ dA v (Wilkinson 1965, §2.8; the classical result behind eigenvalue sensitivity
//! in flight dynamics). ∂A/∂p for each uncertain derivative p is the Richardson-extrapolated
//! central difference of the whole linearization (re-trimmed: an uncertain Cm0 moves the trim,
//! not only A), steps h = 10⁻³·max(|p|, σ_p) and h/2: A is affine in the derivatives at fixed
//! trim, so the only truncation error is the trim's curvature, O(h⁴) after extrapolation, and
//! the trim's 1e-12 tolerance keeps the difference's round-off near 1e-9. ωn, ζ, the period and the time constant follow from
//! λ by the chain rule; a quantity q with gradient g has variance gᵀΣg, and derivative i's
//! share of it is gᵢ(Σg)ᵢ/gᵀΣg (the shares add to 1; with correlations one can be negative).
//!
//! **Monte Carlo.** `N` derivative sets drawn from N(nominal, Σ) by [`crate::aero::DerivativeUncertainty::sample`]
//! (seeded; the same seed gives the same samples on any machine and thread count), each
//! trimmed, linearized and analysed as the nominal is; each mode's quantities are collected
//! over the samples in which the mode has the nominal's form (a Dutch roll that turns into two
//! real roots in a sample is counted as `changed_form`, not averaged).

use nalgebra::{Complex, DMatrix};
use rayon::prelude::*;
use serde::Serialize;

use super::linearize::{Linearization, linearize};
use super::modes::{ModalAnalysis, Mode, ModeName, analyse, eigen};
use crate::aero::LinearDerivatives;
use crate::aircraft::Aircraft;
use crate::dynamics::ensemble::{sample_derivative_sets, with_derivatives};
use crate::error::{Error, Result};
use crate::numerics::statistics::{mean_sd, percentiles};
use crate::trim::TrimTarget;

/// Percentiles reported for Monte Carlo distributions.
pub const PERCENTILES: [f64; 3] = [5.0, 50.0, 95.0];

/// Relative step of the derivative differences (of max(|p|, σ_p)).
const STEP: f64 = 1e-3;

/// One uncertain derivative as the propagation used it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UncertainDerivative {
    /// `[aero]` name.
    pub name: String,
    /// Nominal value.
    pub value: f64,
    /// Standard error, the derivative's unit.
    pub standard_error: f64,
}

/// A derivative's part in a quantity's first-order variance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VarianceShare {
    /// `[aero]` name.
    pub derivative: String,
    /// ∂quantity/∂derivative.
    pub gradient: f64,
    /// gᵢ(Σg)ᵢ / gᵀΣg: the fraction of the variance this derivative accounts for.
    pub share: f64,
}

/// A mode quantity with its first-order standard deviation and the derivatives behind it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct QuantitySpread {
    /// Which quantity: `eigenvalue_real_1_s`, `eigenvalue_imag_1_s`, `natural_frequency_rad_s`,
    /// `damping_ratio`, `period_s`, `time_constant_s`.
    pub quantity: &'static str,
    /// Nominal value.
    pub value: f64,
    /// First-order standard deviation √(gᵀΣg), the quantity's unit.
    pub standard_deviation: f64,
    /// Variance shares, largest |share| first.
    pub shares: Vec<VarianceShare>,
}

/// First-order spread of one mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeSpread {
    /// The mode.
    pub mode: ModeName,
    /// Its quantities.
    pub quantities: Vec<QuantitySpread>,
}

impl ModeSpread {
    /// The spread of `quantity`, if the mode has it.
    pub fn quantity(&self, quantity: &str) -> Option<&QuantitySpread> {
        self.quantities.iter().find(|q| q.quantity == quantity)
    }
}

/// ∂λ/∂p of every nominal eigenvalue: the raw sensitivities behind [`ModeSpread`].
#[derive(Debug, Clone, PartialEq)]
pub struct EigenSensitivities {
    /// The uncertain derivatives, in the order of the columns.
    pub derivatives: Vec<UncertainDerivative>,
    /// Per mode (in the nominal analysis' order): per eigenvalue of the mode, ∂λ/∂pᵢ.
    pub modes: Vec<(ModeName, Vec<Vec<Complex<f64>>>)>,
}

/// The uncertain derivatives of `aircraft` (positive σ), checked, with their nominal values.
pub fn uncertain_derivatives(aircraft: &Aircraft) -> Result<Vec<UncertainDerivative>> {
    let nominal = linear_model(aircraft)?;
    aircraft.uncertainty.validate(&aircraft.name)?;
    let cov = aircraft.uncertainty.covariance();
    Ok(cov
        .names
        .iter()
        .map(|n| UncertainDerivative {
            name: n.clone(),
            value: nominal.get(n).unwrap_or(0.0),
            standard_error: aircraft.uncertainty.sigma(n),
        })
        .collect())
}

fn linear_model(aircraft: &Aircraft) -> Result<&LinearDerivatives> {
    aircraft.aero.linear().ok_or_else(|| {
        Error::InvalidInput(format!(
            "derivative uncertainty needs the linear derivative model; '{}' has the {} model",
            aircraft.name,
            aircraft.aero.kind()
        ))
    })
}

/// `aircraft` with derivative `name` set to `value`.
fn with_derivative(aircraft: &Aircraft, name: &str, value: f64) -> Result<Aircraft> {
    let mut d = *linear_model(aircraft)?;
    let slot = d
        .get_mut(name)
        .ok_or_else(|| Error::InvalidInput(format!("unknown derivative '{name}'")))?;
    *slot = value;
    Ok(with_derivatives(aircraft, d))
}

/// The two 4×4 airframe matrices the modes are named from (as [`analyse`] takes them).
fn airframe(lin: &Linearization) -> [DMatrix<f64>; 2] {
    [
        lin.longitudinal.a.view((0, 0), (4, 4)).into_owned(),
        lin.lateral.a.view((0, 0), (4, 4)).into_owned(),
    ]
}

/// The eigenvalues of `a` with the rows of V⁻¹ (left eigenvectors, wᵀv = 1) and the columns
/// of V; an error for a defective (non-diagonalisable) matrix, where first order fails.
type EigenBasis = (
    Vec<Complex<f64>>,
    DMatrix<Complex<f64>>,
    DMatrix<Complex<f64>>,
);

fn eigen_basis(a: &DMatrix<f64>) -> Result<EigenBasis> {
    let pairs = eigen(a)?;
    let n = a.nrows();
    let values: Vec<Complex<f64>> = pairs.iter().map(|p| p.0).collect();
    let v = DMatrix::from_fn(n, n, |i, j| pairs[j].1[i]);
    let w = v.clone().try_inverse().ok_or_else(|| {
        Error::Numerical(
            "the eigenvectors are not independent (a repeated eigenvalue): first-order \
             sensitivities do not exist there; use --samples"
                .into(),
        )
    })?;
    // Invert badly conditioned bases too: a near-defective matrix has huge sensitivities,
    // which is the right answer, not an error.
    Ok((values, w, v))
}

/// ∂λ/∂p for every eigenvalue of every named mode, by dλ = wᵀ (∂A/∂p) v.
pub fn eigen_sensitivities(
    aircraft: &Aircraft,
    target: &TrimTarget,
    analysis: &ModalAnalysis,
    nominal: &Linearization,
) -> Result<EigenSensitivities> {
    let derivatives = uncertain_derivatives(aircraft)?;
    let bases = airframe(nominal).map(|a| eigen_basis(&a));
    let [long, lat] = bases;
    let (long, lat) = (long?, lat?);
    let d_matrices: Vec<[DMatrix<f64>; 2]> = derivatives
        .par_iter()
        .map(|d| matrix_derivative(aircraft, target, d))
        .collect::<Result<_>>()?;
    let mut modes = Vec::new();
    for m in &analysis.modes {
        let (values, w, v) = if is_longitudinal(m.name) {
            (&long.0, &long.1, &long.2)
        } else {
            (&lat.0, &lat.1, &lat.2)
        };
        let block = usize::from(!is_longitudinal(m.name));
        let mut per_eigenvalue = Vec::new();
        for e in &m.eigenvalues {
            let k = nearest(values, Complex::new(e[0], e[1]));
            let grads = d_matrices
                .iter()
                .map(|da| {
                    let da = da[block].map(|x| Complex::new(x, 0.0));
                    (w.row(k) * da * v.column(k))[(0, 0)]
                })
                .collect();
            per_eigenvalue.push(grads);
        }
        modes.push((m.name, per_eigenvalue));
    }
    Ok(EigenSensitivities { derivatives, modes })
}

fn is_longitudinal(name: ModeName) -> bool {
    matches!(name, ModeName::ShortPeriod | ModeName::Phugoid)
}

fn nearest(values: &[Complex<f64>], z: Complex<f64>) -> usize {
    (0..values.len())
        .min_by(|&i, &j| (values[i] - z).norm().total_cmp(&(values[j] - z).norm()))
        .unwrap_or(0)
}

/// ∂A/∂p (longitudinal, lateral airframe blocks) by a Richardson-extrapolated central
/// difference of the re-trimmed linearization: D = (4 D(h/2) − D(h))/3, error O(h⁴).
fn matrix_derivative(
    aircraft: &Aircraft,
    target: &TrimTarget,
    d: &UncertainDerivative,
) -> Result<[DMatrix<f64>; 2]> {
    let h = STEP * d.value.abs().max(d.standard_error);
    let at = |value: f64| -> Result<[DMatrix<f64>; 2]> {
        let a = with_derivative(aircraft, &d.name, value)?;
        Ok(airframe(&linearize(&a, target).map_err(|e| {
            Error::Numerical(format!(
                "sensitivity to {}: the aircraft with {} = {value} does not trim: {e}",
                d.name, d.name
            ))
        })?))
    };
    let central = |step: f64| -> Result<[DMatrix<f64>; 2]> {
        let [lp, tp] = at(d.value + step)?;
        let [lm, tm] = at(d.value - step)?;
        Ok([(lp - lm) / (2.0 * step), (tp - tm) / (2.0 * step)])
    };
    let [l1, t1] = central(h)?;
    let [l2, t2] = central(h / 2.0)?;
    Ok([(l2 * 4.0 - l1) / 3.0, (t2 * 4.0 - t1) / 3.0])
}

/// A mode quantity as a function of the mode's eigenvalues, with its gradient with respect to
/// them (as complex dq/dλ₁, dq/dλ₂ so that dq = Re(Σ (dq/dλⱼ) dλⱼ)).
struct Quantity {
    name: &'static str,
    value: f64,
    /// Per eigenvalue of the mode: (∂q/∂Re λ, ∂q/∂Im λ).
    partials: Vec<[f64; 2]>,
}

/// The quantities of a mode (those [`Mode`] reports), with their partials.
fn quantities(mode: &Mode) -> Vec<Quantity> {
    let l: Vec<Complex<f64>> = mode
        .eigenvalues
        .iter()
        .map(|e| Complex::new(e[0], e[1]))
        .collect();
    let mut out = Vec::new();
    let zero = [0.0, 0.0];
    if l.len() == 2 && l[0].im != 0.0 {
        // A complex pair: everything from the upper member λ = a + ib (the other is its
        // conjugate and moves with it).
        let k = usize::from(l[0].im < 0.0);
        let (a, b) = (l[k].re, l[k].im);
        let wn = l[k].norm();
        let mut at = |name, value, d: [f64; 2]| {
            let mut partials = vec![zero; 2];
            partials[k] = d;
            out.push(Quantity {
                name,
                value,
                partials,
            });
        };
        at("eigenvalue_real_1_s", a, [1.0, 0.0]);
        at("eigenvalue_imag_1_s", b, [0.0, 1.0]);
        // ωn = |λ|, ζ = −a/ωn, period = 2π/b, τ = 1/|a|.
        at("natural_frequency_rad_s", wn, [a / wn, b / wn]);
        at(
            "damping_ratio",
            -a / wn,
            [-1.0 / wn + a * a / wn.powi(3), a * b / wn.powi(3)],
        );
        at(
            "period_s",
            2.0 * std::f64::consts::PI / b,
            [0.0, -2.0 * std::f64::consts::PI / (b * b)],
        );
        if a != 0.0 {
            at(
                "time_constant_s",
                1.0 / a.abs(),
                [-a.signum() / (a * a), 0.0],
            );
        }
        return out;
    }
    // Real roots: each root's real part; with two (an over-damped second-order mode) also
    // ωn = √(λ1λ2) and ζ = −(λ1+λ2)/(2ωn) when λ1λ2 > 0.
    if l.len() == 2 {
        let (l1, l2) = (l[0].re, l[1].re);
        let prod = l1 * l2;
        if prod > 0.0 {
            let wn = prod.sqrt();
            let s = l1 + l2;
            out.push(Quantity {
                name: "natural_frequency_rad_s",
                value: wn,
                partials: vec![[l2 / (2.0 * wn), 0.0], [l1 / (2.0 * wn), 0.0]],
            });
            let dz = |other: f64| -1.0 / (2.0 * wn) + s * other / (4.0 * wn.powi(3));
            out.push(Quantity {
                name: "damping_ratio",
                value: -s / (2.0 * wn),
                partials: vec![[dz(l2), 0.0], [dz(l1), 0.0]],
            });
        }
    }
    // The governing root (largest real part) sets the time constant, as in `Mode`.
    let k = (0..l.len())
        .max_by(|&i, &j| l[i].re.total_cmp(&l[j].re))
        .unwrap_or(0);
    let mut partials = vec![zero; l.len()];
    partials[k] = [1.0, 0.0];
    out.push(Quantity {
        name: "eigenvalue_real_1_s",
        value: l[k].re,
        partials: partials.clone(),
    });
    let a = l[k].re;
    if a != 0.0 {
        partials[k] = [-a.signum() / (a * a), 0.0];
        out.push(Quantity {
            name: "time_constant_s",
            value: 1.0 / a.abs(),
            partials,
        });
    }
    out
}

/// First-order spread of every mode: gradients from [`eigen_sensitivities`], variances
/// gᵀΣg with the aircraft's covariance, and the variance shares.
pub fn first_order(
    aircraft: &Aircraft,
    target: &TrimTarget,
    analysis: &ModalAnalysis,
    nominal: &Linearization,
) -> Result<Vec<ModeSpread>> {
    let sens = eigen_sensitivities(aircraft, target, analysis, nominal)?;
    let names: Vec<&str> = sens.derivatives.iter().map(|d| d.name.as_str()).collect();
    let cov = &aircraft.uncertainty;
    let sigma = DMatrix::from_fn(names.len(), names.len(), |i, j| {
        cov.correlation(names[i], names[j]) * cov.sigma(names[i]) * cov.sigma(names[j])
    });
    let mut spreads = Vec::new();
    for (mode, (name, grads)) in analysis.modes.iter().zip(&sens.modes) {
        let quantities = quantities(mode)
            .into_iter()
            .map(|q| spread_of(&q, grads, &names, &sigma))
            .collect();
        spreads.push(ModeSpread {
            mode: *name,
            quantities,
        });
    }
    Ok(spreads)
}

fn spread_of(
    q: &Quantity,
    grads: &[Vec<Complex<f64>>],
    names: &[&str],
    sigma: &DMatrix<f64>,
) -> QuantitySpread {
    // dq/dpᵢ = Σⱼ (∂q/∂Re λⱼ · Re ∂λⱼ/∂pᵢ + ∂q/∂Im λⱼ · Im ∂λⱼ/∂pᵢ).
    let g: Vec<f64> = (0..names.len())
        .map(|i| {
            q.partials
                .iter()
                .zip(grads)
                .map(|(p, gj)| p[0] * gj[i].re + p[1] * gj[i].im)
                .sum()
        })
        .collect();
    let g = nalgebra::DVector::from_vec(g);
    let sg = sigma * &g;
    let variance = g.dot(&sg);
    let mut shares: Vec<VarianceShare> = names
        .iter()
        .enumerate()
        .map(|(i, n)| VarianceShare {
            derivative: n.to_string(),
            gradient: g[i],
            share: if variance > 0.0 {
                g[i] * sg[i] / variance
            } else {
                0.0
            },
        })
        .collect();
    shares.sort_by(|a, b| b.share.abs().total_cmp(&a.share.abs()));
    QuantitySpread {
        quantity: q.name,
        value: q.value,
        standard_deviation: variance.max(0.0).sqrt(),
        shares,
    }
}

/// One Monte Carlo sample's outcome.
#[derive(Debug, Clone)]
pub struct SampleOutcome {
    /// The sample's linearization and modes, or why it has none (it does not trim, …).
    pub result: std::result::Result<(Linearization, ModalAnalysis), String>,
}

/// Draws `count` derivative sets (seed `seed`), and trims, linearizes and analyses each, in
/// parallel (the outcome is in sample order and independent of the thread count).
pub fn sample_analyses(
    aircraft: &Aircraft,
    target: &TrimTarget,
    count: usize,
    seed: u64,
) -> Result<Vec<SampleOutcome>> {
    let sets = sample_derivative_sets(aircraft, count, seed)?;
    Ok(sets
        .into_par_iter()
        .map(|d| {
            let a = with_derivatives(aircraft, d);
            let result = linearize(&a, target)
                .and_then(|lin| analyse(&lin).map(|an| (lin, an)))
                .map_err(|e| e.to_string());
            SampleOutcome { result }
        })
        .collect())
}

/// The Monte Carlo distribution of one mode quantity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct QuantityDistribution {
    /// Which quantity (the names of [`QuantitySpread::quantity`]).
    pub quantity: &'static str,
    /// Sample mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub standard_deviation: f64,
    /// The [`PERCENTILES`] (5, 50, 95 %).
    pub percentiles: [f64; 3],
}

/// The Monte Carlo distribution of one mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeDistribution {
    /// The mode.
    pub mode: ModeName,
    /// Samples in which the mode has the nominal's form (same name, same number of roots,
    /// oscillatory or not as the nominal) — the samples its quantities are over.
    pub samples: usize,
    /// Samples in which it is missing or changed form (e.g. a Dutch roll split into real
    /// roots, roll and spiral coupled into a roll-spiral oscillation).
    pub changed_form: usize,
    /// Fraction of the successful samples in which the mode is unstable.
    pub probability_unstable: f64,
    /// Its quantities.
    pub quantities: Vec<QuantityDistribution>,
}

/// The distribution of every nominal mode over the samples.
pub fn mode_distributions(
    nominal: &ModalAnalysis,
    samples: &[SampleOutcome],
) -> Vec<ModeDistribution> {
    let ok: Vec<&ModalAnalysis> = samples
        .iter()
        .filter_map(|s| s.result.as_ref().ok().map(|r| &r.1))
        .collect();
    nominal
        .modes
        .iter()
        .map(|m| {
            let same: Vec<&Mode> = ok
                .iter()
                .filter_map(|a| a.mode(m.name))
                .filter(|s| same_form(m, s))
                .collect();
            let unstable = ok
                .iter()
                .filter(|a| a.mode(m.name).is_some_and(|s| !s.stable))
                .count();
            let names: Vec<&'static str> = quantities(m).iter().map(|q| q.name).collect();
            let quantities = names
                .iter()
                .filter_map(|&name| {
                    let values: Vec<f64> = same
                        .iter()
                        .filter_map(|s| {
                            quantities(s)
                                .into_iter()
                                .find(|q| q.name == name)
                                .map(|q| q.value)
                        })
                        .collect();
                    distribution(name, &values)
                })
                .collect();
            ModeDistribution {
                mode: m.name,
                samples: same.len(),
                changed_form: ok.len() - same.len(),
                probability_unstable: if ok.is_empty() {
                    0.0
                } else {
                    unstable as f64 / ok.len() as f64
                },
                quantities,
            }
        })
        .collect()
}

fn same_form(nominal: &Mode, sample: &Mode) -> bool {
    let oscillatory = |m: &Mode| m.eigenvalues.iter().any(|e| e[1] != 0.0);
    nominal.eigenvalues.len() == sample.eigenvalues.len()
        && oscillatory(nominal) == oscillatory(sample)
}

fn distribution(quantity: &'static str, values: &[f64]) -> Option<QuantityDistribution> {
    let (mean, standard_deviation) = mean_sd(values)?;
    let p = percentiles(values, &PERCENTILES)?;
    Some(QuantityDistribution {
        quantity,
        mean,
        standard_deviation,
        percentiles: [p[0], p[1], p[2]],
    })
}

/// The aircraft of [`sample_analyses`]' draws, in order (for an independent check of its
/// statistics).
pub fn sample_aircraft(aircraft: &Aircraft, count: usize, seed: u64) -> Result<Vec<Aircraft>> {
    Ok(sample_derivative_sets(aircraft, count, seed)?
        .into_iter()
        .map(|d| with_derivatives(aircraft, d))
        .collect())
}
