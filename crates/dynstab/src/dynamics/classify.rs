//! Judging a simulated response: converging, oscillating (sustained), neutral or diverging.
//!
//! The judgement comes from the history itself, not from a model: after the last input, the
//! record is cut into two equal windows and the peak-to-peak excursion of each signal is
//! compared. A growth ratio above 1.1 is diverging, below 0.9 converging; in between the response
//! is oscillating when the signal crosses its mean at least twice in the later window, else
//! neutral (a constant offset or a constant drift rate). The most divergent signal decides.
//! The record must be long enough to hold a period of the slowest mode of interest.

use serde::Serialize;

use crate::error::{Error, Result};

/// The kind of response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ResponseClass {
    /// Excursions decay.
    Converging,
    /// Neither growth nor decay, no oscillation (offset or constant drift rate).
    Neutral,
    /// A sustained oscillation of constant amplitude.
    Oscillating,
    /// Excursions grow (or the simulation itself diverged).
    Diverging,
}

impl ResponseClass {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            ResponseClass::Converging => "converging",
            ResponseClass::Neutral => "neutral",
            ResponseClass::Oscillating => "oscillating",
            ResponseClass::Diverging => "diverging",
        }
    }
}

/// The verdict and the evidence for it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Classification {
    /// The verdict.
    pub class: ResponseClass,
    /// The signal that decided it.
    pub signal: String,
    /// Peak-to-peak of the later window over that of the earlier one.
    pub growth_ratio: f64,
}

/// Growth ratio above which a response is diverging.
pub const DIVERGING_RATIO: f64 = 1.1;
/// Growth ratio below which a response is converging.
pub const CONVERGING_RATIO: f64 = 0.9;

/// Classifies the response of `signals` (name, values at `times`) after time `after`.
/// Signals whose excursion is below `1e-9` of their magnitude scale are ignored as unexcited.
pub fn classify(times: &[f64], signals: &[(&str, Vec<f64>)], after: f64) -> Result<Classification> {
    let start = times.partition_point(|&t| t < after);
    let n = times.len() - start;
    if n < 20 {
        return Err(Error::Data(format!(
            "only {n} samples after the inputs end at t = {after} s: simulate longer to classify \
             the response (at least 20 samples are needed)"
        )));
    }
    let half = n / 2;
    let mut worst: Option<Classification> = None;
    for (name, values) in signals {
        if values.len() != times.len() {
            return Err(Error::InvalidInput(format!(
                "signal '{name}' has {} values for {} times",
                values.len(),
                times.len()
            )));
        }
        let a = &values[start..start + half];
        let b = &values[start + half..];
        let ptp = |w: &[f64]| {
            let (lo, hi) = w
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                    (l.min(v), h.max(v))
                });
            hi - lo
        };
        let (pa, pb) = (ptp(a), ptp(b));
        let scale = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if pa.max(pb) <= 1e-9 * scale.max(1e-12) {
            continue;
        }
        let ratio = if pa > 0.0 { pb / pa } else { f64::INFINITY };
        let class = if ratio > DIVERGING_RATIO {
            ResponseClass::Diverging
        } else if ratio < CONVERGING_RATIO {
            ResponseClass::Converging
        } else if mean_crossings(b) >= 2 {
            ResponseClass::Oscillating
        } else {
            ResponseClass::Neutral
        };
        let better = match &worst {
            None => true,
            Some(w) => (class, ratio) > (w.class, w.growth_ratio),
        };
        if better {
            worst = Some(Classification {
                class,
                signal: name.to_string(),
                growth_ratio: ratio,
            });
        }
    }
    // No signal was excited: nothing moves, which is a converged (undisturbed) response.
    Ok(worst.unwrap_or(Classification {
        class: ResponseClass::Converging,
        signal: String::new(),
        growth_ratio: 0.0,
    }))
}

/// How often the signal crosses its own mean (after removing a linear trend).
fn mean_crossings(w: &[f64]) -> usize {
    let n = w.len() as f64;
    let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
    for (i, &y) in w.iter().enumerate() {
        let x = i as f64;
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    let slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    let intercept = (sy - slope * sx) / n;
    let residual: Vec<f64> = w
        .iter()
        .enumerate()
        .map(|(i, &y)| y - intercept - slope * i as f64)
        .collect();
    // A straight line leaves only rounding noise: that is no oscillation.
    let (lo, hi) = w
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    let wiggle = residual.iter().fold(0.0f64, |m, r| m.max(r.abs()));
    if wiggle <= 1e-6 * (hi - lo).max(lo.abs().max(hi.abs())) {
        return 0;
    }
    residual.windows(2).filter(|p| p[0] * p[1] < 0.0).count()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(f: impl Fn(f64) -> f64) -> ResponseClass {
        let t: Vec<f64> = (0..=3000).map(|i| i as f64 * 0.01).collect();
        let y = t.iter().map(|&t| f(t)).collect();
        classify(&t, &[("y", y)], 5.0).unwrap().class
    }

    #[test]
    fn exact_responses_are_classified() {
        // Damped oscillation ζωn = 0.2: amplitude falls by e^{-2.5} between windows.
        assert_eq!(
            run(|t| (-0.2 * t).exp() * (2.0 * t).sin()),
            ResponseClass::Converging
        );
        assert_eq!(run(|t| (2.0 * t).sin()), ResponseClass::Oscillating);
        assert_eq!(
            run(|t| (0.1 * t).exp() * (2.0 * t).sin()),
            ResponseClass::Diverging
        );
        assert_eq!(run(|t| (0.05 * t).exp()), ResponseClass::Diverging);
        assert_eq!(run(|t| 1.0 - (-t).exp()), ResponseClass::Converging);
        assert_eq!(run(|t| 0.3 * t), ResponseClass::Neutral);
    }

    #[test]
    fn too_short_a_record_is_an_error() {
        let t: Vec<f64> = (0..10).map(f64::from).collect();
        assert!(classify(&t, &[("y", t.clone())], 0.0).is_err());
    }
}
