//! A simulation job: aircraft + inputs + wind + options, and how to start it (from the file's
//! initial state or from trim). Also the scenario TOML file (docs/simulate.md).

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::aircraft::{Aircraft, Propulsion, Thrust};
use crate::dynamics::{
    Attitude, Calm, Channel, ControlSchedule, DegreesOfFreedom, InputSignal, Integrator, RigidBody,
    Shape, SimulationOptions, State, TabulatedInput, Trajectory, WindField, simulate,
};
use crate::error::{Error, Result};
use crate::trim::{Trim, TrimTarget, trim};

/// Everything one run needs.
#[derive(Debug)]
pub struct Scenario {
    /// The aircraft.
    pub aircraft: Aircraft,
    /// Control inputs (deviations from the starting deflections).
    pub schedule: ControlSchedule,
    /// The wind field.
    pub wind: Box<dyn WindField>,
    /// Integration settings.
    pub options: SimulationOptions,
    /// Start from trim at the aircraft's condition instead of the file's initial state.
    pub start_from_trim: bool,
}

/// The outcome of a run.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The time history.
    pub trajectory: Trajectory,
    /// The trim used (when starting from trim, or to set thrust when the file says
    /// `thrust = "trim"`, or the throttle of an engine model).
    pub trim: Option<Trim>,
}

impl Scenario {
    /// A scenario with no inputs, calm air and default options.
    pub fn new(aircraft: Aircraft) -> Scenario {
        Scenario {
            aircraft,
            schedule: ControlSchedule::default(),
            wind: Box::new(Calm),
            options: SimulationOptions::default(),
            start_from_trim: false,
        }
    }

    /// The initial state the aircraft file gives.
    pub fn file_initial_state(&self) -> State {
        file_initial_state(&self.aircraft)
    }

    /// Runs the scenario.
    pub fn run(&self) -> Result<RunResult> {
        self.run_aircraft(&self.aircraft)
    }

    /// Runs the scenario's inputs, wind and options on another aircraft (parameter sweeps).
    pub fn run_aircraft(&self, ac: &Aircraft) -> Result<RunResult> {
        // Options first: the limit check below samples the inputs at dt.
        self.options.validate()?;
        // Simple thrust "trim" and engine models take their power setting from a level trim.
        let needs_trim = self.start_from_trim
            || !matches!(ac.propulsion, Propulsion::Simple(Thrust::Constant(_)));
        let trimmed = if needs_trim {
            Some(trim(ac, &TrimTarget::level(ac))?)
        } else {
            None
        };
        let mut schedule = self.schedule.clone();
        let (initial, base_thrust) = match (&trimmed, &ac.propulsion) {
            (Some(t), propulsion) => {
                if self.start_from_trim {
                    schedule.offset.elevator += t.elevator;
                }
                let initial = if self.start_from_trim {
                    t.state()
                } else {
                    file_initial_state(ac)
                };
                match propulsion {
                    Propulsion::Model(_) => {
                        schedule.offset.throttle += t.throttle.unwrap_or(0.0);
                        (initial, 0.0)
                    }
                    Propulsion::Simple(_) => (initial, t.thrust),
                }
            }
            (None, Propulsion::Simple(Thrust::Constant(thrust))) => {
                (file_initial_state(ac), *thrust)
            }
            // Invariant: needs_trim is true for everything but a constant thrust.
            (None, _) => unreachable!("only a constant thrust runs without a trim"),
        };
        schedule.signals.sort_by(|a, b| a.start.total_cmp(&b.start));
        check_limits(ac, &schedule, &self.options)?;
        let body = RigidBody::new(ac, ac.aero.clone(), base_thrust);
        let trajectory = simulate(
            &body,
            &initial,
            &schedule,
            self.wind.as_ref(),
            &self.options,
        )?;
        Ok(RunResult {
            trajectory,
            trim: trimmed,
        })
    }
}

/// The initial state an aircraft file gives (missing values: u = V0, altitude = the
/// condition's, everything else zero).
pub fn file_initial_state(ac: &Aircraft) -> State {
    let i = &ac.initial;
    State {
        u: i.u.unwrap_or(ac.condition.speed),
        v: i.v.unwrap_or(0.0),
        w: i.w.unwrap_or(0.0),
        p: i.p.unwrap_or(0.0),
        q: i.q.unwrap_or(0.0),
        r: i.r.unwrap_or(0.0),
        phi: i.phi.unwrap_or(0.0),
        theta: i.theta.unwrap_or(0.0),
        psi: i.psi.unwrap_or(0.0),
        north: 0.0,
        east: 0.0,
        altitude: i.altitude.unwrap_or(ac.condition.altitude),
    }
}

/// Refuses inputs that command deflections beyond the aircraft's limits (never clamps).
fn check_limits(ac: &Aircraft, schedule: &ControlSchedule, opts: &SimulationOptions) -> Result<()> {
    let ext = schedule.extremes(opts.duration, opts.dt);
    for ((name, limit), (lo, hi)) in [
        ("elevator", ac.limits.elevator),
        ("aileron", ac.limits.aileron),
        ("rudder", ac.limits.rudder),
    ]
    .into_iter()
    .zip(ext)
    {
        if let Some((min, max)) = limit
            && (lo < min - 1e-12 || hi > max + 1e-12)
        {
            return Err(Error::InvalidInput(format!(
                "{name} is commanded over [{:.2}°, {:.2}°] but the aircraft's limits are \
                 [{:.2}°, {:.2}°]",
                lo.to_degrees(),
                hi.to_degrees(),
                min.to_degrees(),
                max.to_degrees()
            )));
        }
    }
    Ok(())
}

/// The scenario TOML file: run settings and inputs, all optional.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// End time, s.
    pub duration: Option<f64>,
    /// Output interval, s.
    pub dt: Option<f64>,
    /// `rk4` or `dopri5`.
    pub integrator: Option<String>,
    /// `full`, `longitudinal` or `lateral`.
    pub dof: Option<String>,
    /// `euler` or `quaternion`.
    pub attitude: Option<String>,
    /// Start from trim.
    pub trim: Option<bool>,
    /// Shaped inputs.
    #[serde(default)]
    pub input: Vec<ScenarioInput>,
    /// CSV time series of deflections (path relative to the scenario file).
    pub inputs_csv: Option<PathBuf>,
    /// Wind specifications (as `--wind`).
    #[serde(default)]
    pub wind: Vec<String>,
}

/// One `[[input]]` of a scenario file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioInput {
    /// `elevator`, `aileron`, `rudder` or `throttle`.
    pub surface: String,
    /// `step`, `pulse`, `doublet`, `3211` or `multisine`.
    pub shape: String,
    /// Degrees (newtons for throttle).
    pub amplitude: f64,
    /// Time unit, s (default 1).
    pub unit: Option<f64>,
    /// Start time, s (default 0).
    pub start: Option<f64>,
    /// Harmonics of a multisine (default 5).
    pub harmonics: Option<usize>,
}

impl ScenarioFile {
    /// Reads a scenario file.
    pub fn load(path: &Path) -> Result<ScenarioFile> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        toml::from_str(&text).map_err(|e| {
            let line = e
                .span()
                .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
            Error::parse(path.display().to_string(), line, None, e.message())
        })
    }

    /// The inputs it lists (CSV paths resolved against `base_dir`).
    pub fn schedule(&self, base_dir: &Path) -> Result<ControlSchedule> {
        let mut schedule = ControlSchedule::default();
        for i in &self.input {
            let channel = Channel::parse(&i.surface)?;
            let mut shape = Shape::parse(&i.shape)?;
            if let (Shape::Multisine { harmonics }, Some(n)) = (&mut shape, i.harmonics) {
                if n == 0 {
                    return Err(Error::InvalidInput(
                        "multisine harmonics must be ≥ 1".into(),
                    ));
                }
                *harmonics = n;
            }
            schedule.signals.push(InputSignal::new(
                channel,
                shape,
                i.amplitude,
                i.unit.unwrap_or(1.0),
                i.start.unwrap_or(0.0),
            )?);
        }
        if let Some(csv) = &self.inputs_csv {
            schedule.tables = TabulatedInput::read_csv(&base_dir.join(csv))?;
        }
        Ok(schedule)
    }
}

/// Parses `rk4` / `dopri5` (see [`Integrator`]'s `FromStr`).
pub fn parse_integrator(name: &str) -> Result<Integrator> {
    name.parse()
}

/// Parses `full` / `longitudinal` / `lateral` (see [`DegreesOfFreedom`]'s `FromStr`).
pub fn parse_dof(name: &str) -> Result<DegreesOfFreedom> {
    name.parse()
}

/// Parses `euler` / `quaternion` (see [`Attitude`]'s `FromStr`).
pub fn parse_attitude(name: &str) -> Result<Attitude> {
    name.parse()
}
