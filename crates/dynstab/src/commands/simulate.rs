//! `dynstab simulate`: a 6-DOF time simulation under control inputs and wind, and the
//! summary of its time history. [`RunRequest`] (the run's aircraft, inputs, wind and
//! integration) is shared with `dynstab sweep`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::input::{AircraftInput, LoadedAircraft};
use super::{CommandOutput, LimitsRequest, json_value};
use crate::aircraft::Aircraft;
use crate::aircraft::{Propulsion, Thrust};
use crate::dynamics::RigidBody;
use crate::dynamics::ensemble::{
    BAND_CHANNELS, MemberEnd, TrajectoryBand, check_band_request, sample_derivative_sets,
    trajectory_band,
};
use crate::dynamics::integrate::Tolerance;
use crate::dynamics::{
    Attitude, CombinedWind, DegreesOfFreedom, Departure, InputSignal, Integrator, Sample, Stop,
    TabulatedInput, Trajectory,
};
use crate::error::{Error, Result, ResultExt};
use crate::identify::{CHANNELS, FlightRecord, OPTIONAL_CHANNELS, channel_unit};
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
    /// `quaternion` or `euler` attitude (default quaternion; a lateral-only run integrates
    /// Euler angles, and refuses an explicit `quaternion`).
    pub attitude: Option<String>,
    /// Deprecated, no effect: a run starts from trim unless `no_trim` (or the scenario file's
    /// `trim = false`) says otherwise. Kept so that old requests and `--trim` still parse; with
    /// `no_trim` it is an error.
    pub trim: bool,
    /// Start from the aircraft file's `[initial]` state (and its thrust) instead of the level
    /// trim at its condition.
    pub no_trim: bool,
    /// `simulate` only: draw this many derivative sets from the aircraft's
    /// `[aero.uncertainty]`, fly the same run with each, and add the 5/50/95 % band of the
    /// time history over them (`None`: no band; between `dynamics::ensemble::MIN_SAMPLES` and
    /// `dynamics::ensemble::MAX_SAMPLES`). Other commands sharing this request refuse it.
    pub samples: Option<usize>,
    /// Seed of the draws of `samples` (default 0): the same seed gives the same band, on any
    /// number of threads.
    pub seed: u64,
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
    /// Notes on how the run was set up (how it starts, deprecated options), for standard error.
    pub notes: Vec<String>,
}

impl RunRequest {
    /// The files this run reads (an output must never replace one of them).
    pub fn files(&self) -> Vec<PathBuf> {
        let mut files = self.aircraft.files();
        files.extend(self.scenario.clone());
        files.extend(self.inputs_csv.clone());
        files
    }

    /// Builds the scenario: the scenario file first, then the request's options on top. A
    /// request with `samples` is refused (a band is `simulate`'s: [`prepare`]).
    pub fn prepare(&self) -> Result<PreparedRun> {
        if self.samples.is_some() {
            return Err(Error::Request(
                "--samples (a Monte Carlo band over the derivatives' uncertainty) is an option \
                 of simulate and bode, not of this command"
                    .into(),
            ));
        }
        self.prepare_run()
    }

    /// [`RunRequest::prepare`] without the refusal of `samples`.
    fn prepare_run(&self) -> Result<PreparedRun> {
        if self.trim && self.no_trim {
            return Err(Error::Request(
                "--trim and --no-trim contradict each other (a run starts from trim unless \
                 --no-trim)"
                    .into(),
            ));
        }
        let loaded = self.aircraft.load_within(&self.limits)?;
        let mut scenario = Scenario::new(loaded.aircraft.clone());
        // Issue 22: a run starts from trim unless told otherwise, so that the README's first
        // simulation is not a dive from an untrimmed state.
        scenario.start_from_trim = true;
        let mut notes = Vec::new();
        if self.trim {
            notes.push(
                "--trim is deprecated and has no effect: simulate and sweep start from trim \
                 unless --no-trim"
                    .to_string(),
            );
        }
        let mut wind_specs = Vec::new();
        let mut attitude_given = self.attitude.is_some();
        let mut trim_in_file = None;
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
                attitude_given = true;
            }
            if let Some(t) = f.trim {
                scenario.start_from_trim = t;
                trim_in_file = Some(path.display().to_string());
            }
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
        if scenario.options.dof == DegreesOfFreedom::Lateral {
            if attitude_given && scenario.options.attitude == Attitude::Quaternion {
                return Err(Error::Request(
                    "a lateral-only run (--dof lateral) holds θ fixed, which needs --attitude \
                     euler"
                        .into(),
                ));
            }
            scenario.options.attitude = Attitude::Euler;
        }
        notes.push(
            match (scenario.start_from_trim, &trim_in_file, self.no_trim) {
                (true, _, _) => {
                    "starting from the level trim at the aircraft's condition (--no-trim \
                             starts from the file's [initial] state)"
                        .to_string()
                }
                (false, _, true) => {
                    "starting from the aircraft file's [initial] state (--no-trim)".to_string()
                }
                (false, Some(file), false) => {
                    format!(
                        "starting from the aircraft file's [initial] state ({file}: trim = false)"
                    )
                }
                (false, None, false) => "starting from the aircraft file's [initial] state".into(),
            },
        );
        wind_specs.extend(self.wind.iter().cloned());
        if !wind_specs.is_empty() {
            let parts = wind_specs
                .iter()
                .map(|s| parse_wind(s))
                .collect::<Result<Vec<_>>>()?;
            scenario.wind = Box::new(CombinedWind { parts });
        }
        Ok(PreparedRun {
            loaded,
            scenario,
            notes,
        })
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
        if self.no_trim {
            scenario.start_from_trim = false;
        }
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
    /// Write the measured flight record instead of the state history (docs/simulate.md,
    /// "Sensor noise"): a number k (k × [`DEFAULT_SENSOR_NOISE`]; 0 for ideal sensors) or
    /// `NAME=SIGMA,...` in SI (rad, rad/s, m/s², m/s; unnamed channels noise-free). The noise
    /// is drawn from `seed`.
    pub sensor_noise: Option<String>,
}

/// The channels of the flight record that sensor noise reaches, in the order the noise is
/// drawn (the controls, thrust, altitude and time are recorded noise-free).
pub const NOISY_CHANNELS: [&str; 12] = [
    "airspeed", "alpha", "beta", "p", "q", "r", "phi", "theta", "psi", "ax", "ay", "az",
];

/// The standard deviations of `--sensor-noise 1`, SI (m/s, rad, rad/s, m/s²), in
/// [`NOISY_CHANNELS`]' order: airspeed 0.3 m/s; α, β 0.2°; p, q, r 0.3 °/s; φ, θ, ψ 0.2°;
/// ax, ay, az 0.05 m/s² (typical of flight-test instrumentation; docs/simulate.md).
pub const DEFAULT_SENSOR_NOISE: [f64; 12] = [
    0.3,
    0.2 * std::f64::consts::PI / 180.0,
    0.2 * std::f64::consts::PI / 180.0,
    0.3 * std::f64::consts::PI / 180.0,
    0.3 * std::f64::consts::PI / 180.0,
    0.3 * std::f64::consts::PI / 180.0,
    0.2 * std::f64::consts::PI / 180.0,
    0.2 * std::f64::consts::PI / 180.0,
    0.2 * std::f64::consts::PI / 180.0,
    0.05,
    0.05,
    0.05,
];

/// The standard deviation of each of [`NOISY_CHANNELS`] a `--sensor-noise` SPEC gives: a
/// number k ≥ 0 scales [`DEFAULT_SENSOR_NOISE`], `NAME=SIGMA,...` names channels (SI, ≥ 0,
/// each once; the others noise-free).
pub fn parse_sensor_noise(spec: &str) -> Result<[f64; 12]> {
    let spec = spec.trim();
    let bad_sigma = |what: &str, v: f64| {
        Error::Request(format!(
            "--sensor-noise: {what} must be a finite number ≥ 0, got {v}"
        ))
    };
    if let Ok(k) = spec.parse::<f64>() {
        if !(k.is_finite() && k >= 0.0) {
            return Err(bad_sigma("the scale of the default noise", k));
        }
        return Ok(DEFAULT_SENSOR_NOISE.map(|s| s * k));
    }
    let mut sigmas = [0.0; 12];
    let mut named = [false; 12];
    for part in spec.split(',') {
        let Some((name, value)) = part.split_once('=') else {
            return Err(Error::Request(format!(
                "--sensor-noise: '{part}' is neither a number (a scale of the default noise)                  nor NAME=SIGMA (e.g. alpha=0.0035,q=0.005)"
            )));
        };
        let name = name.trim();
        let Some(i) = NOISY_CHANNELS.iter().position(|c| *c == name) else {
            return Err(Error::Request(format!(
                "--sensor-noise: unknown channel '{name}' (noise goes on {}; controls, thrust,                  altitude and t are recorded noise-free)",
                NOISY_CHANNELS.join(", ")
            )));
        };
        let sigma: f64 = value.trim().parse().map_err(|_| {
            Error::Request(format!(
                "--sensor-noise: {name}={value}: the standard deviation is not a number"
            ))
        })?;
        if !(sigma.is_finite() && sigma >= 0.0) {
            return Err(bad_sigma(
                &format!("the standard deviation of {name}"),
                sigma,
            ));
        }
        if named[i] {
            return Err(Error::Request(format!(
                "--sensor-noise: {name} is named twice"
            )));
        }
        named[i] = true;
        sigmas[i] = sigma;
    }
    Ok(sigmas)
}

/// Adds Gaussian noise of standard deviation `sigmas` ([`NOISY_CHANNELS`]' order) to a
/// record, drawn from ChaCha8 seeded by `seed`, channel by channel in that order: the same
/// seed gives the same record.
pub fn add_sensor_noise(record: &mut FlightRecord, sigmas: &[f64; 12], seed: u64) {
    use rand_chacha::ChaCha8Rng;
    use rand_chacha::rand_core::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for (name, sigma) in NOISY_CHANNELS.iter().zip(sigmas) {
        if let Some(values) = record.channel_mut(name) {
            for v in values.iter_mut() {
                let z: f64 = StandardNormal.sample(&mut rng);
                *v += sigma * z;
            }
        }
    }
}

/// The flight record as CSV: the columns of [`crate::identify::CHANNELS`], then `thrust` and
/// `altitude` when present (SI, rad), every value to 13 significant digits (`{:.12e}`).
pub fn flight_record_csv(record: &FlightRecord) -> String {
    let (names, _, values) = record_columns(record);
    let mut s = names.join(",");
    s.push('\n');
    for row in values.chunks(names.len().max(1)) {
        let cells: Vec<String> = row.iter().map(|v| format!("{v:.12e}")).collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// The record's columns: names, units and the values row-major.
fn record_columns(record: &FlightRecord) -> (Vec<String>, Vec<String>, Vec<f64>) {
    let names: Vec<&str> = CHANNELS
        .iter()
        .chain(&OPTIONAL_CHANNELS)
        .copied()
        .filter(|n| record.channel(n).is_some())
        .collect();
    let columns: Vec<&[f64]> = names.iter().filter_map(|n| record.channel(n)).collect();
    let mut values = Vec::with_capacity(record.len() * names.len());
    for i in 0..record.len() {
        values.extend(
            columns
                .iter()
                .map(|c| c.get(i).copied().unwrap_or(f64::NAN)),
        );
    }
    (
        names.iter().map(|n| n.to_string()).collect(),
        names.iter().map(|n| channel_unit(n).to_string()).collect(),
        values,
    )
}

/// A simulation: the rows to write and the summary document.
#[derive(Debug)]
pub struct SimulateOutcome {
    /// The aircraft as flown.
    pub loaded: LoadedAircraft,
    /// The scenario that ran.
    pub scenario: Scenario,
    /// The run: its trim, departure and early end; its trajectory holds the rows kept, i.e.
    /// every step without `output_dt` and the rows at `output_dt` with it (the run is
    /// streamed, so a decimated run never holds every step: issue 22).
    pub result: RunResult,
    /// The rows at `output_dt` (all of them without it): the same rows as `result.trajectory`.
    pub written: Trajectory,
    /// The summary document (peaks over every step, final state, departure, warnings).
    pub summary: SimulationSummary,
    /// Notes on how the run was set up (its start, deprecated options), for standard error.
    pub notes: Vec<String>,
    /// The percentile band over samples of the derivatives' uncertainty (`samples`), on the
    /// written rows' times.
    pub band: Option<TrajectoryBand>,
    /// With `sensor_noise`: the measured flight record of the written rows (what the CSV
    /// holds then) and the standard deviations of its noise ([`NOISY_CHANNELS`]' order).
    pub record: Option<(FlightRecord, [f64; 12])>,
    /// The seed of the request (of the band's draws and of the sensor noise).
    pub seed: u64,
}

impl SimulateOutcome {
    /// The response plot of the written rows (α β; u v w; p q r; φ θ ψ; deflections; thrust;
    /// altitude).
    pub fn figure(&self) -> crate::report::figure::Figure {
        let title = format!("{}: 6-DOF response", self.scenario.aircraft.name);
        let mut fig = crate::report::time_history::figure(&title, &self.written);
        if let Some(band) = &self.band {
            crate::report::figures::add_trajectory_band(&mut fig, band);
        }
        fig
    }

    /// The summary `dynstab simulate` prints, its first line naming the CSV and plot written
    /// (`-o`, `--plot`) when given: [`CommandOutput::text`] is this without files.
    pub fn text_with_files(&self, csv: Option<&Path>, plot: Option<&Path>) -> String {
        let (scenario, written, s) = (&self.scenario, &self.written, &self.summary);
        let deg = f64::to_degrees;
        let mut out = String::new();
        let _ = writeln!(
            out,
            "Simulated {} for {} s{} ({} rows{}{}{})",
            scenario.aircraft.name,
            s.duration_s,
            if s.stopped.is_some() {
                format!(" of {} (ended early)", scenario.options.duration)
            } else {
                String::new()
            },
            s.samples,
            if written.samples.len() == s.samples {
                String::new()
            } else {
                format!(", {} written", written.samples.len())
            },
            csv.map_or(String::new(), |p| format!(", CSV {}", p.display())),
            plot.map_or(String::new(), |p| format!(", plot {}", p.display())),
        );
        // Only a run that started from trim has a "trim:" line (issue 22).
        if let Some(t) = &s.trim {
            let _ = writeln!(
                out,
                "  trim: alpha {:.4} deg, elevator {:.4} deg, thrust {:.1} N",
                deg(t.alpha),
                deg(t.elevator),
                t.thrust
            );
        } else {
            let _ = writeln!(
                out,
                "  start: the aircraft file's [initial] state (no trim)"
            );
        }
        let _ = writeln!(out, "  attitude: {}", s.attitude);
        let _ = match &s.departure {
            Some(d) => writeln!(
                out,
                "  DEPARTURE at t = {:.2} s ({}): {}",
                d.time_s, d.criterion, d.description
            ),
            None => writeln!(out, "  departure: none"),
        };
        let [p, q, r] = s.peak_rates_rad_s.map(deg);
        let _ = writeln!(
            out,
            "  peak |alpha| {:.3} deg, |beta| {:.3} deg, |p| {p:.3}, |q| {q:.3}, |r| {r:.3} deg/s",
            deg(s.peak_alpha_rad),
            deg(s.peak_beta_rad),
        );
        let [phi, theta, psi] = s.final_euler_rad.map(deg);
        let _ = writeln!(
            out,
            "  final: airspeed {:.3} m/s, altitude {:.2} m, phi {phi:.3} deg, theta {theta:.3} deg, psi {psi:.3} deg",
            s.final_airspeed_m_s, s.final_altitude_m,
        );
        if let Some(b) = &self.band {
            band_text(&mut out, b);
        }
        out
    }

    /// The written rows ([`SimulateOutcome::written`]) as columns for an array: the CSV's
    /// header names (`t,u,v,…,thrust`, [`crate::io::trajectory::HEADER`]), their units, and
    /// the values row-major (rows × columns), exactly the numbers of the CSV `simulate -o`
    /// writes.
    ///
    /// The CSV rounds: it prints every value with 13 significant digits (`{:.12e}`), so each
    /// value here is that text read back (what a CSV reader gets from the file);
    /// [`SimulateOutcome::columns_unrounded`] gives the values as computed.
    pub fn columns(&self) -> (Vec<String>, Vec<String>, Vec<f64>) {
        let (names, units, mut values) = self.columns_unrounded();
        for v in &mut values {
            // Invariant: a float printed by `{:e}` always parses back (inf and NaN included).
            *v = format!("{v:.12e}").parse().unwrap_or(*v);
        }
        (names, units, values)
    }

    /// The note on the measured flight record the CSV holds with `sensor_noise` (its columns
    /// and noise), `None` without it.
    pub fn sensor_noise_note(&self) -> Option<String> {
        let (_, sigmas) = self.record.as_ref()?;
        let named: Vec<String> = NOISY_CHANNELS
            .iter()
            .zip(sigmas)
            .filter(|(_, s)| **s > 0.0)
            .map(|(n, s)| format!("{n} {s:.3e} {}", channel_unit(n)))
            .collect();
        Some(format!(
            "--sensor-noise: the CSV holds the measured flight record ({}), noise σ: {} \
             (seed {})",
            CHANNELS.join(","),
            if named.is_empty() {
                "none (ideal sensors)".to_string()
            } else {
                named.join(", ")
            },
            self.seed
        ))
    }

    /// Writes the CSV `simulate -o` writes: the measured flight record with `sensor_noise`
    /// ([`flight_record_csv`]), the state history otherwise; atomically, never over one of
    /// `inputs`.
    pub fn write_csv(&self, path: &Path, inputs: &[&Path]) -> Result<()> {
        match &self.record {
            Some((record, _)) => crate::files::write_text(path, inputs, &flight_record_csv(record)),
            None => crate::io::csv_out::write_trajectory(path, inputs, &self.written),
        }
    }

    /// [`SimulateOutcome::columns`] without the CSV's rounding: every value as computed (the
    /// flight record's columns with `sensor_noise`).
    pub fn columns_unrounded(&self) -> (Vec<String>, Vec<String>, Vec<f64>) {
        if let Some((record, _)) = &self.record {
            return record_columns(record);
        }
        let names = crate::io::trajectory::HEADER
            .split(',')
            .map(String::from)
            .collect();
        let units = TRAJECTORY_UNITS.iter().map(|u| u.to_string()).collect();
        let mut values = Vec::with_capacity(self.written.samples.len() * TRAJECTORY_UNITS.len());
        for s in &self.written.samples {
            values.extend(crate::io::trajectory::row(s));
        }
        (names, units, values)
    }
}

/// The units of the trajectory CSV's columns, in [`crate::io::trajectory::HEADER`]'s order.
pub const TRAJECTORY_UNITS: [&str; 20] = crate::io::trajectory::UNITS;

/// `text()` is the summary `simulate` prints (without the files written: see
/// [`SimulateOutcome::text_with_files`]); `json()` the `simulate --json` document (the
/// summary); the notes are the aircraft's and the run's set-up notes; the warnings the
/// summary's.
impl CommandOutput for SimulateOutcome {
    /// The summary, with the `band` when there is one.
    fn json(&self) -> Result<serde_json::Value> {
        let mut value = json_value(&self.summary)?;
        if let (Some(band), Some(map)) = (&self.band, value.as_object_mut()) {
            map.insert("band".into(), json_value(band)?);
        }
        if let (Some((_, sigmas)), Some(map)) = (&self.record, value.as_object_mut()) {
            let noise: serde_json::Map<String, serde_json::Value> = NOISY_CHANNELS
                .iter()
                .zip(sigmas)
                .map(|(n, s)| (n.to_string(), serde_json::json!(s)))
                .collect();
            map.insert("sensor_noise".into(), serde_json::Value::Object(noise));
        }
        Ok(value)
    }

    fn text(&self) -> String {
        self.text_with_files(None, None)
    }

    fn notes(&self) -> Vec<String> {
        let mut notes: Vec<String> = self
            .loaded
            .notes
            .iter()
            .chain(&self.notes)
            .cloned()
            .collect();
        notes.extend(self.sensor_noise_note());
        notes
    }

    fn warnings(&self) -> Vec<String> {
        self.summary.warnings.as_slice().to_vec()
    }
}

/// The run's scenario, checked against the caps: the first stage of [`run`], for a caller that
/// checks its output files before the run starts.
pub fn prepare(request: &SimulateRequest) -> Result<PreparedRun> {
    if let Some(spec) = &request.sensor_noise {
        parse_sensor_noise(spec)?;
        if request.run.samples.is_some() {
            return Err(Error::Request(
                "--sensor-noise (a measured flight record of one run) and --samples (a band                  over many runs) cannot be combined"
                    .into(),
            ));
        }
    }
    if let Some(dt) = request.output_dt
        && !(dt.is_finite() && dt > 0.0)
    {
        return Err(Error::Request(format!(
            "--output-dt must be a positive number of seconds, got {dt}"
        )));
    }
    let prepared = request.run.prepare_run()?;
    let one = Estimate::streamed_scenario(&prepared.scenario, request.output_dt);
    request.run.limits.check(&one)?;
    if let Some(n) = request.run.samples {
        check_band_request(&prepared.scenario.aircraft, n)?;
        request
            .run
            .limits
            .check(&band_estimate(&prepared.scenario, request.output_dt, n))?;
    }
    Ok(prepared)
}

/// What a band of `samples` runs of `scenario` needs: every run's steps, and the band's
/// channels at every written row of every run, kept until the percentiles.
fn band_estimate(scenario: &Scenario, output_dt: Option<f64>, samples: usize) -> Estimate {
    let one = Estimate::streamed_scenario(scenario, output_dt);
    let o = &scenario.options;
    let steps = (o.duration / o.dt).round().max(0.0) + 1.0;
    let kept = output_dt
        .filter(|d| d.is_finite() && *d > 0.0)
        .map_or(steps, |d| ((o.duration / d).ceil() + 1.0).min(steps));
    let per_run = kept * (BAND_CHANNELS.len() * 8) as f64;
    Estimate {
        what: format!("a band of {samples} simulations ({})", one.what),
        // Float to integer saturates.
        memory_bytes: one
            .memory_bytes
            .saturating_add((per_run * samples as f64) as u128),
        cpu_seconds: one.cpu_seconds * (samples as f64 + 1.0),
    }
}

/// The band's line of the summary: what it is, and its members' counts.
fn band_text(out: &mut String, b: &TrajectoryBand) {
    let [lo, mid, hi] = b.percentiles;
    let _ = writeln!(
        out,
        "  band: {lo}/{mid}/{hi} % percentiles at every written row of {} of {} runs with \
         derivatives drawn from their uncertainty (seed {}; {} failed, {} ended early, {} of \
         those used departed)",
        b.used, b.samples, b.seed, b.failed, b.stopped, b.departed
    );
    if let Some(c) = b.channel("airspeed")
        && let [Some(l), Some(m), Some(h)] = [0, 1, 2].map(|k| c.values[k].last())
    {
        let _ = writeln!(
            out,
            "  band of the final airspeed: {l:.3} / {m:.3} / {h:.3} m/s"
        );
    }
}

/// Runs a prepared simulation ([`prepare`]), streaming: the summary's peaks and range
/// warnings are taken over every step as it is computed, and only the rows at `output_dt`
/// are kept.
pub fn run_prepared(request: &SimulateRequest, prepared: PreparedRun) -> Result<SimulateOutcome> {
    let PreparedRun {
        loaded,
        scenario,
        notes,
    } = prepared;
    let mut recorder = Recorder::new(&scenario.aircraft, request.output_dt);
    let end = scenario
        .run_streaming(&scenario.aircraft, &mut |s: &Sample| recorder.push(s))
        .context_with(|| format!("simulating {}", scenario.aircraft.name))?;
    let result = RunResult {
        trajectory: Trajectory { samples: vec![] },
        trim: end.trim,
        from_trim: end.from_trim,
        departure: end.departure,
        stop: end.stop,
    };
    let (mut summary, written) = recorder.finish(&scenario, &result)?;
    summary.vortex_core = loaded.vortex_core().map(|c| c.describe());
    let band = match request.run.samples {
        Some(n) => Some(run_band(&scenario, &written, n, request.run.seed)?),
        None => None,
    };
    let record = match &request.sensor_noise {
        Some(spec) => {
            let sigmas = parse_sensor_noise(spec)?;
            let mut record = measured_record(&scenario, &result, &written, request.output_dt);
            add_sensor_noise(&mut record, &sigmas, request.run.seed);
            Some((record, sigmas))
        }
        None => None,
    };
    let result = RunResult {
        trajectory: written.clone(),
        ..result
    };
    Ok(SimulateOutcome {
        loaded,
        scenario,
        result,
        written,
        summary,
        notes,
        band,
        record,
        seed: request.run.seed,
    })
}

/// The band of `samples` runs of `scenario`, each on an aircraft with derivatives drawn from
/// the scenario aircraft's uncertainty (seed `seed`), read at the times of `written`.
fn run_band(
    scenario: &Scenario,
    written: &Trajectory,
    samples: usize,
    seed: u64,
) -> Result<TrajectoryBand> {
    let ac = &scenario.aircraft;
    let members = sample_derivative_sets(ac, samples, seed)?;
    trajectory_band(ac, written, &members, seed, |member, sink| {
        scenario.run_streaming(member, sink).map(|end| MemberEnd {
            departed: end.departure.is_some(),
            stopped: end.stop.is_some(),
        })
    })
    .context_with(|| format!("the band of '{}' over its uncertainty", ac.name))
}

/// The ideal-sensor record of the written rows ([`FlightRecord::from_samples`]) on the body
/// the run flew: its base thrust is the trim's (simple propulsion from trim), the constant
/// thrust, or zero with an engine model, as `Scenario::run_streaming` builds it. With
/// `output_dt`, a last row off the output grid (kept for the summary) is left out, so the
/// record's sampling is regular.
fn measured_record(
    scenario: &Scenario,
    result: &RunResult,
    written: &Trajectory,
    output_dt: Option<f64>,
) -> FlightRecord {
    let ac = &scenario.aircraft;
    let base_thrust = match (&result.trim, &ac.propulsion) {
        (_, Propulsion::Model(_)) => 0.0,
        (Some(t), Propulsion::Simple(_)) => t.thrust,
        (None, Propulsion::Simple(Thrust::Constant(thrust))) => *thrust,
        (None, Propulsion::Simple(Thrust::Trim)) => 0.0,
    };
    let body = RigidBody::new(ac, ac.aero.clone(), base_thrust);
    let mut samples: &[Sample] = &written.samples;
    if let (Some(dt), [.., a, b]) = (output_dt, samples)
        && ((b.t - a.t) - dt).abs() > crate::identify::MAX_STEP_IRREGULARITY * dt
    {
        samples = &samples[..samples.len() - 1];
    }
    FlightRecord::from_samples(&body, samples)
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
    /// Number of rows (integration steps + 1; every step, whatever was written).
    pub samples: usize,
    /// How the run started: `trim` (the level trim at the aircraft's condition, its elevator
    /// and thrust held) or `initial_state` (the aircraft file's `[initial]` state).
    pub start: &'static str,
    /// The trim the run started from (`None` when it started from the initial state).
    pub trim: Option<Trim>,
    /// The attitude integrated: `quaternion` or `euler`.
    pub attitude: &'static str,
    /// The first departure (docs/simulate.md: |α| or |β| past 30°, the ground, airspeed
    /// below half V0, a spin-like yaw rate), with its time and criterion; left out of the JSON
    /// when the flight did not depart.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub departure: Option<Departure>,
    /// Why the run ended before its duration (the history ends there); left out of the JSON
    /// when it ran to the end.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped: Option<Stop>,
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
    /// The vortex kernel of the lattice, for an aircraft built from a geometry (left out of the
    /// JSON otherwise; docs/vlm.md, "Vortex core").
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vortex_core: Option<String>,
}

/// What a streamed run keeps: the rows due at the output interval, and the running values of
/// the summary (peaks, the last sample, the first sample outside the derivatives' range).
struct Recorder<'a> {
    aircraft: &'a Aircraft,
    output_dt: Option<f64>,
    t0: Option<f64>,
    next_due: f64,
    written: Vec<Sample>,
    last: Option<Sample>,
    last_written: bool,
    count: usize,
    peaks: [f64; 5],
    range: Option<Warnings>,
}

impl<'a> Recorder<'a> {
    fn new(aircraft: &'a Aircraft, output_dt: Option<f64>) -> Recorder<'a> {
        Recorder {
            aircraft,
            output_dt,
            t0: None,
            next_due: 0.0,
            written: Vec::new(),
            last: None,
            last_written: false,
            count: 0,
            peaks: [0.0; 5],
            range: None,
        }
    }

    fn push(&mut self, s: &Sample) {
        self.count += 1;
        let values = [s.air.alpha, s.air.beta, s.state.p, s.state.q, s.state.r];
        for (peak, v) in self.peaks.iter_mut().zip(values) {
            *peak = peak.max(v.abs());
        }
        if self.range.is_none() {
            let found = range_warnings(self.aircraft, s);
            if !found.is_empty() {
                // The first sample that leaves the range is reported, with its time.
                let mut w = Warnings::new();
                for text in found.as_slice() {
                    w.push(format!("{text} (first at t = {:.2} s)", s.t));
                }
                self.range = Some(w);
            }
        }
        let due = match self.output_dt {
            None => true,
            Some(dt) => {
                let t0 = *self.t0.get_or_insert(s.t);
                // A relative tolerance so that t = k·dt computed by summation still counts as
                // on time.
                let due = s.t - t0 >= self.next_due - 1e-9 * dt.max(s.t.abs());
                if due {
                    self.next_due = ((s.t - t0) / dt + 1e-9).floor() * dt + dt;
                }
                due
            }
        };
        if due {
            self.written.push(*s);
        }
        self.last_written = due;
        self.last = Some(*s);
    }

    /// The summary and the rows kept (the last sample always among them).
    fn finish(
        mut self,
        scenario: &Scenario,
        result: &RunResult,
    ) -> Result<(SimulationSummary, Trajectory)> {
        let last = self
            .last
            .ok_or_else(|| Error::Numerical("the simulation produced no samples".into()))?;
        if !self.last_written {
            self.written.push(last);
        }
        let mut w = run_warnings(scenario, result);
        if let Some(range) = self.range.take() {
            w.extend(&range);
        }
        if let Some(text) = step_size_warning(scenario) {
            w.push(text);
        }
        let s = SimulationSummary {
            duration_s: last.t,
            samples: self.count,
            start: start_name(result.from_trim),
            trim: result.trim.filter(|_| result.from_trim),
            attitude: attitude_name(scenario),
            departure: result.departure.clone(),
            stopped: result.stop.clone(),
            peak_alpha_rad: self.peaks[0],
            peak_beta_rad: self.peaks[1],
            peak_rates_rad_s: [self.peaks[2], self.peaks[3], self.peaks[4]],
            final_airspeed_m_s: last.air.airspeed,
            final_altitude_m: last.state.altitude,
            final_euler_rad: [last.state.phi, last.state.theta, last.state.psi],
            vortex_core: None,
            warnings: w,
        };
        require_finite(&format!("simulation of {}", scenario.aircraft.name), &s)?;
        Ok((
            s,
            Trajectory {
                samples: self.written,
            },
        ))
    }
}

fn start_name(from_trim: bool) -> &'static str {
    if from_trim { "trim" } else { "initial_state" }
}

fn attitude_name(scenario: &Scenario) -> &'static str {
    // A lateral-only run integrates Euler angles whatever the option says.
    match (scenario.options.attitude, scenario.options.dof) {
        (_, DegreesOfFreedom::Lateral) | (Attitude::Euler, _) => "euler",
        (Attitude::Quaternion, _) => "quaternion",
    }
}

/// The warnings of a sample outside the linear derivatives' range (none for other models).
fn range_warnings(ac: &Aircraft, sample: &Sample) -> Warnings {
    let (b, c) = (ac.reference.span, ac.reference.chord);
    let v = sample.air.airspeed.max(1e-9);
    let st = &sample.state;
    let rates_hat = [
        st.p * b / (2.0 * v),
        st.q * c / (2.0 * v),
        st.r * b / (2.0 * v),
    ];
    ac.flight_warnings(
        "simulation",
        sample.air.alpha,
        sample.air.beta,
        v,
        st.altitude,
        rates_hat,
    )
}

/// The warnings that do not depend on the samples: inputs the aerodynamics ignore, the fixed
/// density, the trim's deflections and CG (`trim::trim_warnings`), an early end.
fn run_warnings(scenario: &Scenario, result: &RunResult) -> Warnings {
    let ac = &scenario.aircraft;
    let mut w = scenario.dead_input_warnings(ac);
    if let Some(d) = ac.density_warning() {
        w.push(d);
    }
    if result.from_trim
        && let Some(t) = &result.trim
    {
        for text in crate::trim::trim_warnings(ac, t) {
            w.push(text);
        }
    }
    if let Some(stop) = &result.stop {
        w.push(format!(
            "the run ended at t = {:.3} s, before its duration of {} s: {}",
            stop.time_s, scenario.options.duration, stop.reason
        ));
    }
    w
}

/// The summary of `result`, a run of `scenario`, with its validity warnings: states outside
/// the linear derivatives' range, inputs the aerodynamics ignore, an RK4 step too coarse for
/// the fastest mode, the departure and early end of the run. A non-finite summary is an error.
pub fn simulation_report(scenario: &Scenario, result: &RunResult) -> Result<SimulationSummary> {
    let mut recorder = Recorder::new(&scenario.aircraft, None);
    for s in &result.trajectory.samples {
        recorder.push(s);
    }
    recorder.finish(scenario, result).map(|(s, _)| s)
}

/// The validity warnings of a run (see [`simulation_report`]).
pub fn simulation_warnings(scenario: &Scenario, trajectory: &Trajectory) -> Warnings {
    let ac = &scenario.aircraft;
    let mut w = scenario.dead_input_warnings(ac);
    if let Some(d) = ac.density_warning() {
        w.push(d);
    }
    if let Some(found) = trajectory
        .samples
        .iter()
        .map(|s| (s.t, range_warnings(ac, s)))
        .find(|(_, f)| !f.is_empty())
    {
        for text in found.1.as_slice() {
            w.push(format!("{text} (first at t = {:.2} s)", found.0));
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

/// Summarises `trajectory`, a run started from `trim` if given (else from an initial state);
/// an empty trajectory is an error. [`simulation_summary_of`] also carries the run's
/// departure and early end.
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
        start: start_name(trim.is_some()),
        trim,
        attitude: "quaternion",
        departure: None,
        stopped: None,
        peak_alpha_rad: peaks[0],
        peak_beta_rad: peaks[1],
        peak_rates_rad_s: [peaks[2], peaks[3], peaks[4]],
        final_airspeed_m_s: last.air.airspeed,
        final_altitude_m: last.state.altitude,
        final_euler_rad: [last.state.phi, last.state.theta, last.state.psi],
        vortex_core: None,
        warnings: Warnings::new(),
    })
}

/// [`simulation_summary`] of a scenario's run: its start, attitude, departure and early end
/// too (no validity warnings; [`simulation_report`] adds them).
pub fn simulation_summary_of(scenario: &Scenario, result: &RunResult) -> Result<SimulationSummary> {
    let mut s = simulation_summary(&result.trajectory, result.trim.filter(|_| result.from_trim))?;
    s.attitude = attitude_name(scenario);
    s.departure = result.departure.clone();
    s.stopped = result.stop.clone();
    Ok(s)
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

    #[test]
    fn the_outcome_prints_the_summary_and_its_columns_are_the_csv_read_back() {
        let request: SimulateRequest = crate::commands::parse_request(
            r#"{"aircraft": "navion", "duration": 2, "input": ["elevator:doublet:2:0.5"],
                "output_dt": 0.05}"#,
        )
        .unwrap();
        let outcome = run(&request).unwrap();
        let text = outcome.text();
        let json = outcome.json().unwrap();
        let name = &outcome.scenario.aircraft.name;
        assert!(
            text.starts_with(&format!("Simulated {name} for 2 s (")),
            "{text}"
        );
        // 201 steps in the summary, 41 rows kept at 0.05 s.
        assert!(text.contains("(201 rows, 41 written)"), "{text}");
        let alpha = json["trim"]["alpha_rad"].as_f64().unwrap().to_degrees();
        assert!(
            text.contains(&format!("  trim: alpha {alpha:.4} deg,")),
            "{alpha} {text}"
        );
        let airspeed = json["final_airspeed_m_s"].as_f64().unwrap();
        assert!(
            text.contains(&format!("final: airspeed {airspeed:.3} m/s")),
            "{text}"
        );
        assert_eq!(json["samples"], 201);
        assert!(
            outcome
                .text_with_files(Some(Path::new("a.csv")), None)
                .contains("41 written, CSV a.csv)")
        );
        // The columns are the CSV's, number for number, and their rounding is the CSV's.
        let mut csv = Vec::new();
        crate::io::trajectory::write_csv(&outcome.written, &mut csv).unwrap();
        let csv = String::from_utf8(csv).unwrap();
        let mut lines = csv.lines();
        let (names, units, values) = outcome.columns();
        assert_eq!(lines.next().unwrap(), names.join(","));
        assert_eq!(units.len(), names.len());
        let parsed: Vec<f64> = lines
            .flat_map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()))
            .collect();
        assert_eq!(parsed.len(), 41 * names.len());
        assert_eq!(values, parsed);
        let (_, _, exact) = outcome.columns_unrounded();
        assert!(
            exact
                .iter()
                .zip(&values)
                .all(|(a, b)| (a - b).abs() <= 1e-12 * a.abs().max(1e-300))
        );
        assert_eq!(outcome.warnings(), outcome.summary.warnings.as_slice());
    }
}
