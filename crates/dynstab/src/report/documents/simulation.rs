//! `dynstab simulate`: the summary of a simulated time history.

use serde::Serialize;

use crate::dynamics::Trajectory;
use crate::error::{Error, Result};
use crate::trim::Trim;

/// Peaks and final values of a run (SI, rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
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
    })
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
    }
}
