//! A simulation job: aircraft + inputs + wind + options, and how to start it (from the file's
//! initial state or from trim). The scenario TOML file is read by [`crate::io::scenario_toml`].

use crate::aircraft::{Aircraft, Propulsion, Thrust};
use crate::dynamics::{
    Attitude, Calm, ControlSchedule, DegreesOfFreedom, Departure, DepartureCriteria, Integrator,
    RigidBody, Sample, SimulationOptions, State, Stop, Trajectory, WindField, simulate_streaming,
};
use crate::error::{Error, Result};
use crate::trim::{Trim, TrimTarget, trim};
use crate::validity::Warnings;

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
    /// Start from trim at the aircraft's condition instead of the file's initial state
    /// (`false` in [`Scenario::new`]; the `simulate` and `sweep` requests start from trim
    /// unless told not to, docs/simulate.md).
    pub start_from_trim: bool,
    /// When the flight counts as departed (reported, never an abort).
    pub departure: DepartureCriteria,
}

/// The outcome of a run.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The time history.
    pub trajectory: Trajectory,
    /// The trim used (when starting from trim, or to set thrust when the file says
    /// `thrust = "trim"`, or the throttle of an engine model).
    pub trim: Option<Trim>,
    /// Whether the run started from that trim (else from the file's initial state).
    pub from_trim: bool,
    /// The first departure (docs/simulate.md, "Departures and early ends"), if any.
    pub departure: Option<Departure>,
    /// Why the run ended before its duration, if it did (the trajectory ends there).
    pub stop: Option<Stop>,
}

/// How a streamed run ([`Scenario::run_streaming`]) started and ended; its samples went to
/// the sink.
#[derive(Debug, Clone)]
pub struct RunEnd {
    /// The trim used, as in [`RunResult::trim`].
    pub trim: Option<Trim>,
    /// Whether the run started from that trim.
    pub from_trim: bool,
    /// The first departure, if any.
    pub departure: Option<Departure>,
    /// The early end, if any.
    pub stop: Option<Stop>,
    /// Samples handed to the sink.
    pub samples: usize,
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
            departure: DepartureCriteria::default(),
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

    /// Runs the scenario's inputs, wind and options on another aircraft (parameter sweeps),
    /// keeping every sample.
    pub fn run_aircraft(&self, ac: &Aircraft) -> Result<RunResult> {
        let mut samples = Vec::new();
        let end = self.run_streaming(ac, &mut |s: &Sample| samples.push(*s))?;
        Ok(RunResult {
            trajectory: Trajectory { samples },
            trim: end.trim,
            from_trim: end.from_trim,
            departure: end.departure,
            stop: end.stop,
        })
    }

    /// Runs the scenario on `ac`, handing every sample to `sink` as it is computed instead of
    /// keeping them (a long run decimated by its caller holds only what the caller keeps).
    /// A departure or an early end is part of the result, not an error.
    pub fn run_streaming(&self, ac: &Aircraft, sink: &mut dyn FnMut(&Sample)) -> Result<RunEnd> {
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
        let throttle0 = schedule.controls(0.0, 1e-9 * self.options.dt).throttle;
        let engine = body.steady_engine(throttle0);
        let n = body.engine_state_count().min(engine.len());
        let end = simulate_streaming(
            &body,
            &initial,
            &engine[..n],
            &schedule,
            self.wind.as_ref(),
            &self.options,
            &self.departure,
            sink,
        )?;
        Ok(RunEnd {
            trim: trimmed,
            from_trim: self.start_from_trim,
            departure: end.departure,
            stop: end.stop,
            samples: end.samples,
        })
    }
}

impl Scenario {
    /// Warnings for inputs that drive a control the aircraft's linear derivatives ignore (all
    /// of its derivatives zero or absent): the run then shows no response to that input, which
    /// would otherwise read as a result (docs/validity.md).
    pub fn dead_input_warnings(&self, ac: &Aircraft) -> Warnings {
        let mut w = Warnings::new();
        let Some(d) = ac.aero.linear() else {
            return w;
        };
        let extremes = self
            .schedule
            .extremes(self.options.duration, self.options.dt);
        for ((name, keys), (lo, hi)) in [
            ("elevator", ["CL_de", "CD_de", "Cm_de"]),
            ("aileron", ["CY_da", "Cl_da", "Cn_da"]),
            ("rudder", ["CY_dr", "Cl_dr", "Cn_dr"]),
        ]
        .into_iter()
        .zip(extremes)
        {
            let driven = lo.is_finite() && hi.is_finite() && (lo != 0.0 || hi != 0.0);
            if driven && keys.iter().all(|k| d.get(k).unwrap_or(0.0) == 0.0) {
                w.push(format!(
                    "the {name} input does nothing: the aircraft's [aero] has no {name} \
                     derivatives ({} are all zero or absent)",
                    keys.join(", ")
                ));
            }
        }
        w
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

/// Parses `rk4` / `dopri5`.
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
