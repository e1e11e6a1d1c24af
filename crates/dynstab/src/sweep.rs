//! Derivative sensitivity (Khandey et al.'s "observations"): the same run repeated for several values
//! of one derivative, in parallel, each response classified from its simulated history.

use rayon::prelude::*;
use serde::Serialize;

use crate::aero::{BETADOT_NAMES, DERIVATIVE_NAMES};
use crate::dynamics::Trajectory;
use crate::dynamics::classify::{Classification, ResponseClass, classify};
use crate::error::{Error, Result};
use crate::scenario::Scenario;

/// Which derivative to vary and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// An `[aero]` key.
    pub parameter: String,
    /// Values to try.
    pub values: Vec<f64>,
}

impl SweepSpec {
    /// Parses `NAME=V1,V2,...` (a list) or `NAME=START:STOP:COUNT` (COUNT evenly spaced values).
    pub fn parse(text: &str) -> Result<SweepSpec> {
        let (name, rest) = text.split_once('=').ok_or_else(|| {
            Error::InvalidInput(format!(
                "sweep specification '{text}': expected NAME=V1,V2,... or NAME=START:STOP:COUNT"
            ))
        })?;
        let name = name.trim();
        let known = DERIVATIVE_NAMES.contains(&name) || BETADOT_NAMES.contains(&name);
        if !known && name != "oswald" && name != "aspect_ratio" {
            return Err(Error::InvalidInput(format!(
                "sweep specification: '{name}' is not an [aero] key (keys: {}, {})",
                DERIVATIVE_NAMES.join(", "),
                BETADOT_NAMES.join(", ")
            )));
        }
        let number = |s: &str| -> Result<f64> {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    Error::InvalidInput(format!(
                        "sweep specification '{text}': '{s}' is not a number"
                    ))
                })
        };
        let values = if rest.contains(':') {
            let parts: Vec<&str> = rest.split(':').collect();
            if parts.len() != 3 {
                return Err(Error::InvalidInput(format!(
                    "sweep specification '{text}': a range is START:STOP:COUNT"
                )));
            }
            let (a, b) = (number(parts[0])?, number(parts[1])?);
            let n: usize = parts[2].trim().parse().map_err(|_| {
                Error::InvalidInput(format!(
                    "sweep specification '{text}': COUNT must be a whole number"
                ))
            })?;
            if n < 2 {
                return Err(Error::InvalidInput(format!(
                    "sweep specification '{text}': COUNT must be ≥ 2"
                )));
            }
            if n > crate::limits::MAX_SWEEP_VALUES {
                return Err(Error::InvalidInput(format!(
                    "sweep specification '{text}': COUNT {n} is more than the {} runs a sweep \
                     may have (docs/robustness.md)",
                    crate::limits::MAX_SWEEP_VALUES
                )));
            }
            (0..n)
                .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
                .collect()
        } else {
            rest.split(',').map(number).collect::<Result<Vec<f64>>>()?
        };
        if values.is_empty() {
            return Err(Error::InvalidInput(format!(
                "sweep specification '{text}': no values"
            )));
        }
        if values.len() > crate::limits::MAX_SWEEP_VALUES {
            return Err(Error::InvalidInput(format!(
                "sweep specification: {} values is more than the {} runs a sweep may have",
                values.len(),
                crate::limits::MAX_SWEEP_VALUES
            )));
        }
        Ok(SweepSpec {
            parameter: name.to_string(),
            values,
        })
    }
}

/// One run of a sweep.
#[derive(Debug, Clone)]
pub struct SweepRun {
    /// The derivative's value.
    pub value: f64,
    /// The history, if the run completed.
    pub trajectory: Option<Trajectory>,
    /// The verdict (a diverged simulation is `Diverging`); `None` if the run could not start.
    pub classification: Option<Classification>,
    /// Why the run stopped or could not start, if it did.
    pub message: Option<String>,
    /// What the verdict rests on: `time_history` (the response's own history, [`classify`])
    /// or `eigenvalues` (the linearisation at trim of the aircraft with this value, which
    /// `dynstab sweep` uses whenever it exists: a window shorter than the slowest mode cannot
    /// misjudge it).
    pub basis: &'static str,
    /// Largest real part of the linearisation's eigenvalues, 1/s (with the `eigenvalues`
    /// basis).
    pub max_real_eigenvalue_per_s: Option<f64>,
}

/// The row of a sweep table, for JSON.
#[derive(Debug, Clone, Serialize)]
pub struct SweepRow {
    /// The derivative's value.
    pub value: f64,
    /// `converging`, `neutral`, `oscillating`, `diverging`, or `failed`.
    pub response: String,
    /// The signal that decided the verdict.
    pub deciding_signal: String,
    /// Later/earlier peak-to-peak ratio (`None`, JSON null, when the run failed or departed:
    /// no finite ratio).
    pub growth_ratio: Option<f64>,
    /// Peak |α|, rad (`None` when the run produced no time history).
    pub peak_alpha_rad: Option<f64>,
    /// Peak |β|, rad (`None` when the run produced no time history).
    pub peak_beta_rad: Option<f64>,
    /// Peak |p|, |q|, |r|, rad/s (`None` when the run produced no time history).
    pub peak_rates_rad_s: [Option<f64>; 3],
    /// Note (divergence time, error).
    pub message: String,
    /// `eigenvalues` or `time_history`: what the verdict rests on (see [`SweepRun::basis`]).
    pub basis: &'static str,
    /// Largest real part of the eigenvalues at trim, 1/s (`None` with the `time_history`
    /// basis).
    pub max_real_eigenvalue_per_s: Option<f64>,
}

impl SweepRun {
    /// The table row.
    pub fn row(&self) -> SweepRow {
        let peak = |f: fn(&crate::dynamics::Sample) -> f64| {
            self.trajectory
                .as_ref()
                .map(|t| t.samples.iter().fold(0.0f64, |m, s| m.max(f(s).abs())))
                .filter(|v| v.is_finite())
        };
        SweepRow {
            value: self.value,
            response: self
                .classification
                .as_ref()
                .map_or("failed".into(), |c| c.class.name().to_string()),
            deciding_signal: self
                .classification
                .as_ref()
                .map_or(String::new(), |c| c.signal.clone()),
            growth_ratio: self
                .classification
                .as_ref()
                .map(|c| c.growth_ratio)
                .filter(|g| g.is_finite()),
            peak_alpha_rad: peak(|s| s.air.alpha),
            peak_beta_rad: peak(|s| s.air.beta),
            peak_rates_rad_s: [
                peak(|s| s.state.p),
                peak(|s| s.state.q),
                peak(|s| s.state.r),
            ],
            message: self.message.clone().unwrap_or_default(),
            basis: self.basis,
            max_real_eigenvalue_per_s: self.max_real_eigenvalue_per_s,
        }
    }
}

/// The signals a response is judged by.
pub fn response_signals(t: &Trajectory) -> Vec<(&'static str, Vec<f64>)> {
    vec![
        ("u", t.series(|s| s.state.u)),
        ("alpha", t.series(|s| s.air.alpha)),
        ("beta", t.series(|s| s.air.beta)),
        ("p", t.series(|s| s.state.p)),
        ("q", t.series(|s| s.state.q)),
        ("r", t.series(|s| s.state.r)),
        ("phi", t.series(|s| s.state.phi)),
        ("theta", t.series(|s| s.state.theta)),
    ]
}

/// Largest |α| or |β| (deg) a response may reach before it counts as a departure: beyond it
/// a linear derivative model no longer describes the aircraft, so the run has diverged from the
/// flight condition the derivatives belong to, whatever the later history looks like.
pub const DEPARTURE_ANGLE_DEG: f64 = 30.0;

/// The departure verdict of a run that departed in α or β or ended early (the run's own
/// [`crate::dynamics::Departure`] and [`crate::dynamics::Stop`]).
fn departure(result: &crate::scenario::RunResult) -> Option<(Classification, String)> {
    let diverging = |signal: &str| Classification {
        class: ResponseClass::Diverging,
        signal: signal.into(),
        growth_ratio: f64::INFINITY,
    };
    if let Some(d) = &result.departure
        && matches!(d.criterion, "alpha" | "beta")
    {
        return Some((
            diverging(d.criterion),
            format!("departed: {} at t = {:.2} s", d.description, d.time_s),
        ));
    }
    result
        .stop
        .as_ref()
        .map(|s| (diverging("simulation"), s.reason.clone()))
}

/// Runs `scenario` once per value of `spec`, in parallel (rayon), and classifies each.
pub fn run_sweep(scenario: &Scenario, spec: &SweepSpec) -> Result<Vec<SweepRun>> {
    let after = scenario.schedule.end_time();
    let Some(derivatives) = scenario.aircraft.aero.linear() else {
        return Err(Error::InvalidInput(format!(
            "a derivative sweep needs the linear aero model; '{}' has the {} model",
            scenario.aircraft.name,
            scenario.aircraft.aero.kind()
        )));
    };
    derivatives
        .get(&spec.parameter)
        .ok_or_else(|| Error::InvalidInput(format!("unknown parameter {}", spec.parameter)))?;
    let runs = spec
        .values
        .par_iter()
        .map(|&value| {
            let mut ac = scenario.aircraft.clone();
            // Invariant: SweepSpec::parse accepted only [aero] keys, which get_mut knows, and
            // the model was checked to be linear above.
            if let Some(slot) = ac
                .aero
                .linear_mut()
                .and_then(|d| d.get_mut(&spec.parameter))
            {
                *slot = value;
            }
            let run = |trajectory, classification, message| SweepRun {
                value,
                trajectory,
                classification,
                message,
                basis: "time_history",
                max_real_eigenvalue_per_s: None,
            };
            if let Err(e) = ac.validate() {
                return run(None, None, Some(e.to_string()));
            }
            match scenario.run_aircraft(&ac) {
                Ok(result) => {
                    // A run that departed or blew up is the clearest divergence there is.
                    if let Some((c, m)) = departure(&result) {
                        return run(Some(result.trajectory), Some(c), Some(m));
                    }
                    let t = result.trajectory;
                    match classify(&t.times(), &response_signals(&t), after) {
                        Ok(c) => run(Some(t), Some(c), None),
                        Err(e) => run(Some(t), None, Some(e.to_string())),
                    }
                }
                Err(e) => run(None, None, Some(e.to_string())),
            }
        })
        .collect();
    Ok(runs)
}
