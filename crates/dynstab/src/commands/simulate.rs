//! `dynstab simulate`: a 6-DOF time simulation under control inputs and wind, and the
//! summary of its time history. [`RunRequest`] (the run's aircraft, inputs, wind and
//! integration) is shared with `dynstab sweep`.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::LimitsRequest;
use super::input::{AircraftInput, LoadedAircraft};
use crate::dynamics::integrate::Tolerance;
use crate::dynamics::{CombinedWind, InputSignal, Integrator, TabulatedInput, Trajectory};
use crate::error::{Error, Result, ResultExt};
use crate::io::scenario_toml::ScenarioFile;
use crate::io::wind_spec::parse_wind;
use crate::limits::Estimate;
use crate::linear::{analyse, linearize};
use crate::scenario::{RunResult, Scenario};
use crate::scenario::{parse_attitude, parse_dof, parse_integrator};
use crate::trim::{Trim, TrimTarget};
use crate::validity::{RK4_MAX_STEP_TIMES_EIGENVALUE, Warnings, require_finite};

/// What defines a run (shared by `simulate` and `sweep`): the scenario file first, then the
/// options given here on top of it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct RunRequest {
    /// The aircraft and its condition.
    #[serde(flatten)]
    pub aircraft: AircraftInput,
    /// Control inputs `SURFACE:SHAPE:AMPLITUDE_DEG[:UNIT_S[:START_S]]` (SURFACE elevator,
    /// aileron, rudder or throttle, amplitude in N; SHAPE step, pulse, doublet, 3211 or
    /// multisine), e.g. `elevator:3211:6:1`.
    pub input: Vec<String>,
    /// Scenario TOML file (duration, dt, integrator, dof, trim, `[[input]]`, inputs_csv, wind).
    pub scenario: Option<PathBuf>,
    /// CSV of deflections: `t` and any of elevator_deg, aileron_deg, rudder_deg, throttle_N.
    pub inputs_csv: Option<PathBuf>,
    /// Wind or gust specifications (docs/disturbances.md), e.g. `steady:0,5,0`.
    pub wind: Vec<String>,
    /// End time, s (default: 20 for simulate, 30 for sweep, or the scenario file's).
    pub duration: Option<f64>,
    /// Output interval and RK4 step, s (default 0.01).
    pub dt: Option<f64>,
    /// `rk4` (fixed step) or `dopri5` (adaptive) (default rk4).
    pub integrator: Option<String>,
    /// Relative tolerance of dopri5 (default 1e-8; setting it selects dopri5).
    pub rtol: Option<f64>,
    /// `full`, `longitudinal` or `lateral` (default full).
    pub dof: Option<String>,
    /// `euler` or `quaternion` attitude (default euler).
    pub attitude: Option<String>,
    /// Start from trim at the aircraft's condition instead of the file's initial state.
    pub trim: bool,
    /// Caps on the run.
    #[serde(flatten)]
    pub limits: LimitsRequest,
}

/// The scenario of a request and the aircraft it flies.
#[derive(Debug)]
pub struct PreparedRun {
    /// The aircraft as loaded (notes on how a geometry was built).
    pub loaded: LoadedAircraft,
    /// The scenario to run.
    pub scenario: Scenario,
}

impl RunRequest {
    /// The files this run reads (an output must never replace one of them).
    pub fn files(&self) -> Vec<PathBuf> {
        let mut files = self.aircraft.files();
        files.extend(self.scenario.clone());
        files.extend(self.inputs_csv.clone());
        files
    }

    /// Builds the scenario: the scenario file first, then the request's options on top.
    pub fn prepare(&self) -> Result<PreparedRun> {
        let loaded = self.aircraft.load_within(&self.limits)?;
        let mut scenario = Scenario::new(loaded.aircraft.clone());
        let mut wind_specs = Vec::new();
        if let Some(path) = &self.scenario {
            let f = ScenarioFile::load(path)?;
            let base = path.parent().map(PathBuf::from).unwrap_or_default();
            scenario.schedule = f.schedule(&base)?;
            if let Some(v) = f.duration {
                scenario.options.duration = v;
            }
            if let Some(v) = f.dt {
                scenario.options.dt = v;
            }
            if let Some(v) = &f.integrator {
                scenario.options.integrator = parse_integrator(v)?;
            }
            if let Some(v) = &f.dof {
                scenario.options.dof = parse_dof(v)?;
            }
            if let Some(v) = &f.attitude {
                scenario.options.attitude = parse_attitude(v)?;
            }
            scenario.start_from_trim = f.trim.unwrap_or(false);
            wind_specs.extend(f.wind.iter().cloned());
        }
        for spec in &self.input {
            scenario
                .schedule
                .signals
                .push(InputSignal::parse_short(spec)?);
        }
        if let Some(path) = &self.inputs_csv {
            scenario
                .schedule
                .tables
                .extend(TabulatedInput::read_csv(path)?);
        }
        self.apply_options(&mut scenario)?;
        wind_specs.extend(self.wind.iter().cloned());
        if !wind_specs.is_empty() {
            let parts = wind_specs
                .iter()
                .map(|s| parse_wind(s))
                .collect::<Result<Vec<_>>>()?;
            scenario.wind = Box::new(CombinedWind { parts });
        }
        Ok(PreparedRun { loaded, scenario })
    }

    /// The integration options of the request, over those of the scenario file.
    fn apply_options(&self, scenario: &mut Scenario) -> Result<()> {
        if let Some(v) = self.duration {
            scenario.options.duration = v;
        }
        if let Some(v) = self.dt {
            scenario.options.dt = v;
        }
        if let Some(v) = &self.integrator {
            scenario.options.integrator = parse_integrator(v)?;
        }
        if let Some(rtol) = self.rtol {
            if !(rtol.is_finite() && rtol > 0.0) {
                return Err(Error::Request(format!(
                    "--rtol must be positive, got {rtol}"
                )));
            }
            scenario.options.integrator = Integrator::Dopri5(Tolerance {
                relative: rtol,
                absolute: rtol * 1e-2,
            });
        }
        if let Some(v) = &self.dof {
            scenario.options.dof = parse_dof(v)?;
        }
        if let Some(v) = &self.attitude {
            scenario.options.attitude = parse_attitude(v)?;
        }
        scenario.start_from_trim |= self.trim;
        Ok(())
    }
}

/// The options of `dynstab simulate`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct SimulateRequest {
    /// The run.
    #[serde(flatten)]
    pub run: RunRequest,
    /// Interval of the rows kept in [`SimulateOutcome::written`] (the CSV and the plot), s
    /// (default: every step). The summary's peaks are over every step.
    pub output_dt: Option<f64>,
}

/// A simulation: its time history, the rows to write and the summary document.
#[derive(Debug)]
pub struct SimulateOutcome {
    /// The aircraft as flown.
    pub loaded: LoadedAircraft,
    /// The scenario that ran.
    pub scenario: Scenario,
    /// Every step of the run, and the trim it started from.
    pub result: RunResult,
    /// The rows at `output_dt` (all of them without it).
    pub written: Trajectory,
    /// The summary document (peaks, final state, warnings).
    pub summary: SimulationSummary,
}

impl SimulateOutcome {
    /// The response plot of the written rows (α β; u v w; p q r; φ θ ψ; deflections; thrust;
    /// altitude).
    pub fn figure(&self) -> crate::report::figure::Figure {
        let title = format!("{}: 6-DOF response", self.scenario.aircraft.name);
        crate::report::time_history::figure(&title, &self.written)
    }
}

/// The run's scenario, checked against the caps: the first stage of [`run`], for a caller that
/// checks its output files before the run starts.
pub fn prepare(request: &SimulateRequest) -> Result<PreparedRun> {
    let prepared = request.run.prepare()?;
    request
        .run
        .limits
        .check(&Estimate::scenario(&prepared.scenario))?;
    Ok(prepared)
}

/// Runs a prepared simulation ([`prepare`]).
pub fn run_prepared(request: &SimulateRequest, prepared: PreparedRun) -> Result<SimulateOutcome> {
    let PreparedRun { loaded, scenario } = prepared;
    let result = scenario
        .run()
        .context_with(|| format!("simulating {}", scenario.aircraft.name))?;
    let written = match request.output_dt {
        Some(dt) => {
            at_output_interval(&result.trajectory, dt).context_with(|| "--output-dt".to_string())?
        }
        None => result.trajectory.clone(),
    };
    let summary = simulation_report(&scenario, &result)?;
    Ok(SimulateOutcome {
        loaded,
        scenario,
        result,
        written,
        summary,
    })
}

/// Runs `dynstab simulate`.
pub fn run(request: &SimulateRequest) -> Result<SimulateOutcome> {
    run_prepared(request, prepare(request)?)
}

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
