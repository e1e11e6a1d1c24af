//! Monte Carlo bands of frequency responses (`bode --samples`): one channel's Bode response
//! for aircraft whose linear derivatives are drawn from their uncertainty, summarised per
//! frequency by percentiles of the magnitude (dB) and of the phase (deg).
//!
//! Each member is re-trimmed and linearized as the nominal is (`linearize` at the trim target),
//! and its transfer function evaluated at the nominal's frequencies. Its phase, unwrapped along
//! frequency ([`TransferFunction::bode`]), is moved by whole turns to start nearest the
//! nominal's at the first frequency, so the band has no ±180° jumps. The derivative sets are
//! drawn up front (`dynamics::ensemble::sample_derivative_sets`) and the members collected in
//! order, so the band depends on the seed only, never on the number of threads.

use rayon::prelude::*;
use serde::Serialize;

use super::linearize::linearize;
use super::transfer::{BodePoint, TransferFunction};
use crate::aero::LinearDerivatives;
use crate::aircraft::Aircraft;
use crate::dynamics::ensemble::{BAND_PERCENTILES, with_derivatives};
use crate::error::{Error, Result};
use crate::numerics::statistics::percentile_of_sorted;
use crate::trim::TrimTarget;

/// A percentile band around a nominal frequency response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrequencyBand {
    /// The percentiles, percent (`dynamics::ensemble::BAND_PERCENTILES`: 5, 50, 95).
    pub percentiles: [f64; 3],
    /// The angular frequencies, rad/s (the nominal response's).
    pub omega_rad_s: Vec<f64>,
    /// 20 log10 |G| at each percentile (in [`FrequencyBand::percentiles`]' order), dB.
    pub magnitude_db: [Vec<f64>; 3],
    /// Phase at each percentile, deg, continuous along frequency from the nominal's first
    /// value (the percentiles of the members' phases so aligned).
    pub phase_deg: [Vec<f64>; 3],
    /// Derivative sets drawn.
    pub samples: usize,
    /// Members in the percentiles (all but the failed ones).
    pub used: usize,
    /// Members whose trim, linearization or transfer function failed; not in the percentiles.
    pub failed: usize,
    /// Members with a pole in the right half-plane while the nominal channel has none; they
    /// are in the percentiles (G(jω) is defined, but is no steady-state sinusoidal response).
    pub unstable: usize,
    /// The seed of the draws.
    pub seed: u64,
    /// The first failure's error, when a member failed (the others are counted).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_failure: Option<String>,
}

/// A pole whose real part exceeds this fraction of (1 + |p|), 1/s, is unstable: a pole at the
/// origin (ψ, a free integrator) comes out of the eigensolver at ±10⁻¹⁵.
const RIGHT_HALF_PLANE_TOLERANCE: f64 = 1e-9;

/// Whether the transfer function has a pole in the right half-plane.
fn is_unstable(tf: &TransferFunction) -> bool {
    tf.poles
        .iter()
        .any(|p| p[0] > RIGHT_HALF_PLANE_TOLERANCE * (1.0 + p[0].hypot(p[1])))
}

/// One member's response: magnitude and aligned phase at each frequency, and whether it is
/// unstable.
type MemberResponse = (Vec<f64>, Vec<f64>, bool);

/// The band of channel `input` → `output` of the members `members` (derivative sets of
/// `aircraft`, e.g. `dynamics::ensemble::sample_derivative_sets`) around `nominal`, the
/// nominal aircraft's response on the frequencies of the band. Every member is trimmed at
/// `target` and linearized there. An error when every member failed or `nominal` is empty.
pub fn frequency_band(
    aircraft: &Aircraft,
    target: &TrimTarget,
    input: &str,
    output: &str,
    nominal: &[BodePoint],
    members: &[LinearDerivatives],
    seed: u64,
) -> Result<FrequencyBand> {
    let first = nominal
        .first()
        .ok_or_else(|| Error::InvalidInput("the nominal response has no frequencies".into()))?;
    let omegas: Vec<f64> = nominal.iter().map(|b| b.omega_rad_s).collect();
    let nominal_stable = !is_unstable(&nominal_transfer(aircraft, target, input, output)?);
    let results: Vec<Result<MemberResponse>> = members
        .par_iter()
        .map(|d| {
            member_response(
                &with_derivatives(aircraft, *d),
                target,
                input,
                output,
                &omegas,
                first.phase_deg,
            )
        })
        .collect();
    let (mut failed, mut unstable, mut first_failure) = (0, 0, None);
    let mut good = Vec::with_capacity(results.len());
    for r in results {
        match r {
            Ok(m) => {
                unstable += usize::from(nominal_stable && m.2);
                good.push(m);
            }
            Err(e) => {
                failed += 1;
                first_failure.get_or_insert(e.to_string());
            }
        }
    }
    if good.is_empty() {
        return Err(Error::Numerical(format!(
            "every one of the {} samples of the band failed; the first: {}",
            members.len(),
            first_failure.unwrap_or_default()
        )));
    }
    Ok(FrequencyBand {
        percentiles: BAND_PERCENTILES,
        magnitude_db: percentiles_along(&good, omegas.len(), |m| &m.0),
        phase_deg: percentiles_along(&good, omegas.len(), |m| &m.1),
        omega_rad_s: omegas,
        samples: members.len(),
        used: good.len(),
        failed,
        unstable,
        seed,
        first_failure,
    })
}

/// The nominal aircraft's transfer function (for its stability).
fn nominal_transfer(
    aircraft: &Aircraft,
    target: &TrimTarget,
    input: &str,
    output: &str,
) -> Result<TransferFunction> {
    let lin = linearize(aircraft, target)?;
    TransferFunction::from_siso(&lin.channel(input, output)?)
}

/// One member: trim, linearize, its transfer function on `omegas`, its phase moved by whole
/// turns to start nearest `phase0_deg`.
fn member_response(
    member: &Aircraft,
    target: &TrimTarget,
    input: &str,
    output: &str,
    omegas: &[f64],
    phase0_deg: f64,
) -> Result<MemberResponse> {
    let tf = nominal_transfer(member, target, input, output)?;
    let response = tf.bode(omegas)?;
    let shift = response.first().map_or(0.0, |b| {
        360.0 * ((phase0_deg - b.phase_deg) / 360.0).round()
    });
    let magnitude: Vec<f64> = response.iter().map(|b| b.magnitude_db).collect();
    if magnitude.iter().any(|m| !m.is_finite()) {
        return Err(Error::Numerical(format!(
            "the response of {input} → {output} is not finite (|G| = 0 or ∞ at some frequency)"
        )));
    }
    let phase = response.iter().map(|b| b.phase_deg + shift).collect();
    Ok((magnitude, phase, is_unstable(&tf)))
}

/// The percentiles ([`BAND_PERCENTILES`]) over the members of the series `of` picks, at each of
/// `n` frequencies.
fn percentiles_along(
    members: &[MemberResponse],
    n: usize,
    of: impl Fn(&MemberResponse) -> &Vec<f64>,
) -> [Vec<f64>; 3] {
    let mut out: [Vec<f64>; 3] = std::array::from_fn(|_| Vec::with_capacity(n));
    let mut column = Vec::with_capacity(members.len());
    for i in 0..n {
        column.clear();
        column.extend(members.iter().map(|m| of(m)[i]));
        column.sort_by(f64::total_cmp);
        for (values, p) in out.iter_mut().zip(BAND_PERCENTILES) {
            // Invariant: `column` is non-empty (members is) and p is in [0, 100].
            values.push(percentile_of_sorted(&column, p).unwrap_or(f64::NAN));
        }
    }
    out
}
