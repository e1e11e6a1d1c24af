//! `dynstab simulate`: the summary of a simulated time history.

use serde::Serialize;

use crate::dynamics::{Integrator, Trajectory};
use crate::error::{Error, Result};
use crate::linear::{analyse, linearize};
use crate::scenario::{RunResult, Scenario};
use crate::trim::{Trim, TrimTarget};
use crate::validity::{RK4_MAX_STEP_TIMES_EIGENVALUE, Warnings, require_finite};

/// Peaks and final values of a run (SI, rad).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationSummary {
    /// Time of the last sample, s.
    pub duration_s: f64,
    /// Number of rows.
    pub samples: usize,
    /// The trim the run started from, if any.
    pub trim: Option<Trim>,
    /// Peak |α|, rad.
    pub peak_alpha_rad: f64,
    /// Peak |β|, rad.
    pub peak_beta_rad: f64,
    /// Peak |p|, |q|, |r|, rad/s.
    pub peak_rates_rad_s: [f64; 3],
    /// Final airspeed, m/s.
    pub final_airspeed_m_s: f64,
    /// Final altitude, m.
    pub final_altitude_m: f64,
    /// Final Euler angles φ, θ, ψ, rad.
    pub final_euler_rad: [f64; 3],
    /// Validity warnings (docs/validity.md); left out of the JSON when there are none.
    #[serde(skip_serializing_if = "Warnings::is_empty")]
    pub warnings: Warnings,
}

/// The summary of `result`, a run of `scenario`, with its validity warnings: states outside
/// the linear derivatives' range, inputs the aerodynamics ignore, an RK4 step too coarse for
/// the fastest mode. A non-finite summary is an error.
pub fn simulation_report(scenario: &Scenario, result: &RunResult) -> Result<SimulationSummary> {
    let mut s = simulation_summary(&result.trajectory, result.trim)?;
    s.warnings = simulation_warnings(scenario, &result.trajectory);
    require_finite(&format!("simulation of {}", scenario.aircraft.name), &s)?;
    Ok(s)
}

/// The validity warnings of a run (see [`simulation_report`]).
pub fn simulation_warnings(scenario: &Scenario, trajectory: &Trajectory) -> Warnings {
    let ac = &scenario.aircraft;
    let mut w = scenario.dead_input_warnings(ac);
    if let Some(d) = ac.density_warning() {
        w.push(d);
    }
    // The extremes of the run, checked against the linear derivatives' range.
    let (b, c) = (ac.reference.span, ac.reference.chord);
    for sample in &trajectory.samples {
        let v = sample.air.airspeed.max(1e-9);
        let st = &sample.state;
        let rates_hat = [
            st.p * b / (2.0 * v),
            st.q * c / (2.0 * v),
            st.r * b / (2.0 * v),
        ];
        let found = ac.flight_warnings(
            "simulation",
            sample.air.alpha,
            sample.air.beta,
            v,
            st.altitude,
            rates_hat,
        );
        if !found.is_empty() {
            // The first sample that leaves the range is reported, with its time.
            for text in found.as_slice() {
                w.push(format!("{text} (first at t = {:.2} s)", sample.t));
            }
            break;
        }
    }
    if let Some(text) = step_size_warning(scenario) {
        w.push(text);
    }
    w
}

/// A warning when the fixed RK4 step is coarse for the aircraft's fastest mode at its level
/// trim: dt·|λ|max > [`RK4_MAX_STEP_TIMES_EIGENVALUE`] (no check when there is no trim).
pub fn step_size_warning(scenario: &Scenario) -> Option<String> {
    if !matches!(scenario.options.integrator, Integrator::Rk4) {
        return None;
    }
    let ac = &scenario.aircraft;
    let lin = linearize(ac, &TrimTarget::level(ac)).ok()?;
    let analysis = analyse(&lin).ok()?;
    let fastest = analysis
        .modes
        .iter()
        .map(|m| m.eigenvalue().norm())
        .fold(0.0f64, f64::max);
    let dt = scenario.options.dt;
    (dt * fastest > RK4_MAX_STEP_TIMES_EIGENVALUE).then(|| {
        format!(
            "RK4 step dt = {dt} s is coarse for the fastest mode (|λ| = {fastest:.3} 1/s, \
             dt·|λ| = {:.2} > {RK4_MAX_STEP_TIMES_EIGENVALUE}): peaks are misstated; use dt ≤ \
             {:.3} s or --integrator dopri5",
            dt * fastest,
            RK4_MAX_STEP_TIMES_EIGENVALUE / fastest
        )
    })
}

/// Summarises `trajectory` (started from `trim`, if given); an empty trajectory is an error.
pub fn simulation_summary(
    trajectory: &Trajectory,
    trim: Option<Trim>,
) -> Result<SimulationSummary> {
    let last = trajectory
        .samples
        .last()
        .ok_or_else(|| Error::Numerical("the simulation produced no samples".into()))?;
    // One pass: running maxima of |α|, |β|, |p|, |q|, |r|.
    let mut peaks = [0.0f64; 5];
    for s in &trajectory.samples {
        let values = [s.air.alpha, s.air.beta, s.state.p, s.state.q, s.state.r];
        for (peak, v) in peaks.iter_mut().zip(values) {
            *peak = peak.max(v.abs());
        }
    }
    Ok(SimulationSummary {
        duration_s: last.t,
        samples: trajectory.samples.len(),
        trim,
        peak_alpha_rad: peaks[0],
        peak_beta_rad: peaks[1],
        peak_rates_rad_s: [peaks[2], peaks[3], peaks[4]],
        final_airspeed_m_s: last.air.airspeed,
        final_altitude_m: last.state.altitude,
        final_euler_rad: [last.state.phi, last.state.theta, last.state.psi],
        warnings: Warnings::new(),
    })
}

/// The rows of `trajectory` at (about) every `output_dt_s` seconds: the first sample, then
/// each first sample at or after the next multiple of `output_dt_s`, and always the last, so a
/// written file has fewer rows than integration steps (`simulate --output-dt`). The interval
/// must be positive and finite.
pub fn at_output_interval(trajectory: &Trajectory, output_dt_s: f64) -> Result<Trajectory> {
    if !(output_dt_s.is_finite() && output_dt_s > 0.0) {
        return Err(Error::InvalidInput(format!(
            "output interval must be a positive number of seconds, got {output_dt_s}"
        )));
    }
    let Some(first) = trajectory.samples.first() else {
        return Ok(trajectory.clone());
    };
    let t0 = first.t;
    let last = trajectory.samples.len() - 1;
    let mut next = 0.0f64;
    let mut samples = Vec::new();
    for (i, s) in trajectory.samples.iter().enumerate() {
        // A relative tolerance so that t = k·dt computed by summation still counts as on time.
        let due = s.t - t0 >= next - 1e-9 * output_dt_s.max(s.t.abs());
        if due || i == last {
            samples.push(*s);
            next = ((s.t - t0) / output_dt_s + 1e-9).floor() * output_dt_s + output_dt_s;
        }
    }
    Ok(Trajectory { samples })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::Aircraft;
    use crate::scenario::Scenario;

    #[test]
    fn a_run_from_trim_in_calm_air_stays_at_the_trim() {
        let ac = Aircraft::load_named_or_file("navion").unwrap();
        let mut scenario = Scenario::new(ac);
        scenario.start_from_trim = true;
        scenario.options.duration = 5.0;
        let result = scenario.run().unwrap();
        let s = simulation_summary(&result.trajectory, result.trim).unwrap();
        let trim = s.trim.unwrap();
        assert!((s.peak_alpha_rad - trim.alpha.abs()).abs() < 1e-6);
        assert!(
            s.peak_rates_rad_s.iter().all(|r| *r < 1e-6),
            "{:?}",
            s.peak_rates_rad_s
        );
        assert!((s.final_airspeed_m_s - trim.speed).abs() < 1e-4 * trim.speed);
        assert_eq!(s.samples, result.trajectory.samples.len());
        assert!(simulation_summary(&Trajectory { samples: vec![] }, None).is_err());
        // Every 0.1 s of a 0.01 s run: 51 rows over 5 s, on the 0.1 s grid, last row kept.
        let thin = at_output_interval(&result.trajectory, 0.1).unwrap();
        assert_eq!(thin.samples.len(), 51);
        assert!((thin.samples[7].t - 0.7).abs() < 1e-9);
        assert_eq!(thin.samples.last(), result.trajectory.samples.last());
        assert!(at_output_interval(&result.trajectory, 0.0).is_err());
    }
}
