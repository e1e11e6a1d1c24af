//! Time simulation: integrates the 6-DOF equations under a control schedule and a wind field,
//! sampling the state every `dt`.

use nalgebra::SVector;
use serde::Serialize;

use std::str::FromStr;

use super::equations::{
    euler_air_data, euler_derivative_with_engine, quaternion_air_data,
    quaternion_derivative_with_engine,
};
use super::inputs::ControlSchedule;
use super::integrate::{Dopri5, Tolerance, rk4_step};
use super::rigid_body::{AirData, EngineStates, RigidBody};
use super::state::{EULER_STATES, EulerVector, QUATERNION_STATES, QuaternionVector, State, index};
use super::wind::WindField;
use crate::aero::{AeroModel, Controls};
use crate::error::{Error, Result};
use crate::propulsion::MAX_ENGINE_STATES;

/// Integration method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Classic fixed-step RK4 with step `dt` (split at control switches).
    Rk4,
    /// Adaptive Dormand–Prince 5(4) with the given tolerance.
    Dopri5(Tolerance),
}

/// Which motions are free.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DegreesOfFreedom {
    /// All six.
    Full,
    /// Longitudinal only: v, p, r, φ, ψ and east are held at zero.
    Longitudinal,
    /// Lateral-directional only: u, w, q, θ and altitude are held at their initial values.
    Lateral,
}

/// Attitude representation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Attitude {
    /// Euler angles ψ, θ, φ (singular at θ = ±90°).
    Euler,
    /// Attitude quaternion (no singularity); outputs still give Euler angles.
    Quaternion,
}

impl FromStr for Integrator {
    type Err = Error;
    /// `rk4` or `dopri5` (default tolerances).
    fn from_str(name: &str) -> Result<Self> {
        match name {
            "rk4" => Ok(Integrator::Rk4),
            "dopri5" => Ok(Integrator::Dopri5(Tolerance::default())),
            other => Err(Error::InvalidInput(format!(
                "unknown integrator '{other}' (expected rk4 or dopri5)"
            ))),
        }
    }
}

impl FromStr for DegreesOfFreedom {
    type Err = Error;
    /// `full`, `longitudinal` or `lateral`.
    fn from_str(name: &str) -> Result<Self> {
        match name {
            "full" => Ok(DegreesOfFreedom::Full),
            "longitudinal" => Ok(DegreesOfFreedom::Longitudinal),
            "lateral" => Ok(DegreesOfFreedom::Lateral),
            other => Err(Error::InvalidInput(format!(
                "unknown dof '{other}' (expected full, longitudinal or lateral)"
            ))),
        }
    }
}

impl FromStr for Attitude {
    type Err = Error;
    /// `euler` or `quaternion`.
    fn from_str(name: &str) -> Result<Self> {
        match name {
            "euler" => Ok(Attitude::Euler),
            "quaternion" => Ok(Attitude::Quaternion),
            other => Err(Error::InvalidInput(format!(
                "unknown attitude '{other}' (expected euler or quaternion)"
            ))),
        }
    }
}

/// Settings of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationOptions {
    /// End time, s.
    pub duration: f64,
    /// Output interval (and RK4 step), s.
    pub dt: f64,
    /// Integration method.
    pub integrator: Integrator,
    /// Free motions.
    pub dof: DegreesOfFreedom,
    /// Attitude representation (a lateral-only run integrates Euler angles whatever this
    /// says: it holds θ, which is an Euler angle).
    pub attitude: Attitude,
}

impl SimulationOptions {
    /// Checks dt and duration and returns the number of output steps.
    pub fn validate(&self) -> Result<usize> {
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(Error::InvalidInput(format!(
                "dt must be positive, got {} s",
                self.dt
            )));
        }
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(Error::InvalidInput(format!(
                "duration must be positive, got {} s",
                self.duration
            )));
        }
        let steps = (self.duration / self.dt).round();
        if (steps * self.dt - self.duration).abs() > 1e-9 * self.duration {
            return Err(Error::InvalidInput(format!(
                "duration {} s is not a whole number of dt = {} s",
                self.duration, self.dt
            )));
        }
        if steps > 1e8 {
            return Err(Error::InvalidInput(format!(
                "{steps} output rows is too many (at most 1e8)"
            )));
        }
        Ok(steps as usize)
    }
}

impl Default for SimulationOptions {
    fn default() -> Self {
        SimulationOptions {
            duration: 20.0,
            dt: 0.01,
            integrator: Integrator::Rk4,
            dof: DegreesOfFreedom::Full,
            // Quaternions by default: no singularity at θ = ±90°, so a run that pitches
            // through the vertical (a departure, a loop) is flown, not stopped (issue 22).
            attitude: Attitude::Quaternion,
        }
    }
}

/// One output row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// State.
    pub state: State,
    /// Air data.
    pub air: AirData,
    /// Controls in force from `t` on.
    pub controls: Controls,
    /// Thrust, N.
    pub thrust: f64,
    /// Engine states (the first `RigidBody::engine_state_count()` are used; zeros otherwise).
    pub engine: EngineStates,
}

/// A simulated time history.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Rows every `dt` from 0 to the duration inclusive.
    pub samples: Vec<Sample>,
}

impl Trajectory {
    /// Times, s.
    pub fn times(&self) -> Vec<f64> {
        self.samples.iter().map(|s| s.t).collect()
    }

    /// Any per-sample quantity as a series.
    pub fn series(&self, f: impl Fn(&Sample) -> f64) -> Vec<f64> {
        self.samples.iter().map(f).collect()
    }
}

/// Where a flight leaves the conditions any model of it describes: the criteria of a
/// [`Departure`], checked at every step. A departure is a result (the run goes on, and the
/// first criterion met is reported with its time), never an abort (docs/simulate.md,
/// "Departures and early ends").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepartureCriteria {
    /// Largest |α|, rad (30°: past every linear derivative model's range — the sweep's
    /// departure limit — and past the F-16's stall near 30°).
    pub max_alpha_rad: f64,
    /// Largest |β|, rad (30°: the edge of the F-16's β tables, far past any linear model's).
    pub max_beta_rad: f64,
    /// Lowest altitude, m (0: the ground). A run that starts less than
    /// [`GROUND_MARGIN_M`] above it (the Navion's sea-level condition) departs only
    /// [`GROUND_MARGIN_M`] below its start: the equations fly a flat, mathematical atmosphere
    /// there, and a phugoid dip below a sea-level start is not a crash.
    pub min_altitude_m: f64,
    /// Lowest airspeed as a fraction of the reference speed V0 (0.5: below any 1-g stall of
    /// an aircraft trimmed at V0 with CL under half its maximum).
    pub min_speed_fraction: f64,
    /// Largest nondimensional yaw rate |r|b/2V (0.2: the low end of the spin-rate parameter
    /// Ωb/2V of developed spins, Bihrle & Barnhart's spin studies; a coordinated turn has
    /// r̂ below 0.05).
    pub max_yaw_rate_hat: f64,
}

/// See [`DepartureCriteria::min_altitude_m`], m.
pub const GROUND_MARGIN_M: f64 = 100.0;

impl Default for DepartureCriteria {
    fn default() -> Self {
        DepartureCriteria {
            max_alpha_rad: 30f64.to_radians(),
            max_beta_rad: 30f64.to_radians(),
            min_altitude_m: 0.0,
            min_speed_fraction: 0.5,
            max_yaw_rate_hat: 0.2,
        }
    }
}

/// The first departure of a run: when, which criterion ([`DepartureCriteria`]) and the value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Departure {
    /// Time of the first sample that met the criterion, s.
    pub time_s: f64,
    /// `alpha`, `beta`, `altitude`, `airspeed` or `yaw_rate`.
    pub criterion: &'static str,
    /// What happened, in words, e.g. "|α| = 31.2° passed 30°".
    pub description: String,
}

/// Why a run ended before its duration: the state has left what the equations or the models
/// can describe (non-finite, airspeed outside 0.05–20 × V0, a body rate above 100 rad/s, flow
/// from behind or the side, the Euler singularity, an altitude outside the atmosphere). The
/// history up to the last good sample is kept; the run is a result, not an error.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stop {
    /// Time at which the run ended, s (the history's last sample is the one before).
    pub time_s: f64,
    /// Why, in words.
    pub reason: String,
}

/// How a run ended: its first departure and its early end, if any.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FlightEnd {
    /// The first departure, if the flight departed.
    pub departure: Option<Departure>,
    /// The early end, if the run did not reach its duration.
    pub stop: Option<Stop>,
    /// Samples handed to the sink.
    pub samples: usize,
}

/// Simulates `body` from `initial` under `schedule` and `wind`; engine states (if the body has
/// an engine model) start in equilibrium at the throttle in force at t = 0.
///
/// Errors: invalid options, and a run that ended early ([`Stop`]: the Euler singularity,
/// divergence — a non-finite state, airspeed outside (0.05·V0, 20·V0), a rate above
/// 100 rad/s), reported with the time. [`simulate_streaming`] returns the history up to such
/// an end instead, with the departure found on the way.
pub fn simulate<M: AeroModel>(
    body: &RigidBody<M>,
    initial: &State,
    schedule: &ControlSchedule,
    wind: &dyn WindField,
    options: &SimulationOptions,
) -> Result<Trajectory> {
    let throttle0 = schedule.controls(0.0, 1e-9 * options.dt.abs()).throttle;
    let engine = body.steady_engine(throttle0);
    let n = body.engine_state_count().min(MAX_ENGINE_STATES);
    simulate_with_engine(body, initial, &engine[..n], schedule, wind, options)
}

/// [`simulate`] from given initial engine states (`engine.len()` must equal the body's
/// engine state count).
pub fn simulate_with_engine<M: AeroModel>(
    body: &RigidBody<M>,
    initial: &State,
    engine: &[f64],
    schedule: &ControlSchedule,
    wind: &dyn WindField,
    options: &SimulationOptions,
) -> Result<Trajectory> {
    let mut samples = Vec::new();
    let end = simulate_streaming(
        body,
        initial,
        engine,
        schedule,
        wind,
        options,
        &DepartureCriteria::default(),
        &mut |s: &Sample| samples.push(*s),
    )?;
    match end.stop {
        Some(stop) => Err(Error::Numerical(stop.reason)),
        None => Ok(Trajectory { samples }),
    }
}

/// The run of [`simulate_with_engine`], every sample handed to `sink` as it is computed (so
/// a caller that keeps one row in a hundred holds no more than that: `simulate --output-dt`),
/// checked against `criteria` for a [`Departure`] at every step, and ended early — as a
/// result, [`FlightEnd::stop`] — when the state leaves what the models describe.
///
/// Errors only for invalid options and initial states, never for what the flight does.
#[allow(clippy::too_many_arguments)]
pub fn simulate_streaming<M: AeroModel>(
    body: &RigidBody<M>,
    initial: &State,
    engine: &[f64],
    schedule: &ControlSchedule,
    wind: &dyn WindField,
    options: &SimulationOptions,
    criteria: &DepartureCriteria,
    sink: &mut dyn FnMut(&Sample),
) -> Result<FlightEnd> {
    let mut opts = *options;
    let steps = opts.validate()?;
    if opts.dof == DegreesOfFreedom::Lateral {
        // θ is held, and θ is an Euler angle.
        opts.attitude = Attitude::Euler;
    }
    let opts = &opts;
    if engine.len() != body.engine_state_count() {
        return Err(Error::InvalidInput(format!(
            "{} initial engine states given, the engine model has {}",
            engine.len(),
            body.engine_state_count()
        )));
    }
    if let Some(i) = engine.iter().position(|e| !e.is_finite()) {
        return Err(Error::InvalidInput(format!(
            "initial engine state {i} is not finite"
        )));
    }
    let airspeed0 = (initial.u * initial.u + initial.v * initial.v + initial.w * initial.w).sqrt();
    if airspeed0.is_nan() || airspeed0 <= 0.0 {
        return Err(Error::Physics(format!(
            "initial airspeed must be positive, got {airspeed0} m/s"
        )));
    }
    // A longitudinal run starts with the lateral states at zero (they are held there).
    let mut initial = *initial;
    if opts.dof == DegreesOfFreedom::Longitudinal {
        initial.v = 0.0;
        initial.p = 0.0;
        initial.r = 0.0;
        initial.phi = 0.0;
        initial.psi = 0.0;
        initial.east = 0.0;
    }
    let mut watch = Watch {
        criteria,
        min_altitude: criteria
            .min_altitude_m
            .min(initial.altitude - GROUND_MARGIN_M),
        v0: body.reference_speed,
        span: body.span,
        end: FlightEnd::default(),
        sink,
    };
    let job = Job {
        body,
        initial: &initial,
        engine,
        schedule,
        wind,
        opts,
        steps,
    };
    match (opts.attitude, engine.len()) {
        (Attitude::Euler, 0) => job.euler::<EULER_STATES>(&mut watch),
        (Attitude::Euler, 1) => job.euler::<{ EULER_STATES + 1 }>(&mut watch),
        (Attitude::Euler, 2) => job.euler::<{ EULER_STATES + 2 }>(&mut watch),
        (Attitude::Euler, 3) => job.euler::<{ EULER_STATES + 3 }>(&mut watch),
        (Attitude::Euler, 4) => job.euler::<{ EULER_STATES + 4 }>(&mut watch),
        (Attitude::Quaternion, 0) => job.quaternion::<QUATERNION_STATES>(&mut watch),
        (Attitude::Quaternion, 1) => job.quaternion::<{ QUATERNION_STATES + 1 }>(&mut watch),
        (Attitude::Quaternion, 2) => job.quaternion::<{ QUATERNION_STATES + 2 }>(&mut watch),
        (Attitude::Quaternion, 3) => job.quaternion::<{ QUATERNION_STATES + 3 }>(&mut watch),
        (Attitude::Quaternion, 4) => job.quaternion::<{ QUATERNION_STATES + 4 }>(&mut watch),
        (_, n) => {
            return Err(Error::InvalidInput(format!(
                "{n} engine states: at most {MAX_ENGINE_STATES} are supported"
            )));
        }
    }
    Ok(watch.end)
}

/// The sink of a run with its departure watch.
struct Watch<'a, 'b> {
    criteria: &'a DepartureCriteria,
    /// The altitude floor of this run (see [`DepartureCriteria::min_altitude_m`]).
    min_altitude: f64,
    v0: f64,
    span: f64,
    end: FlightEnd,
    sink: &'b mut dyn FnMut(&Sample),
}

impl Watch<'_, '_> {
    /// Hands `s` on and records the first departure.
    fn push(&mut self, s: &Sample) {
        if self.end.departure.is_none() {
            self.end.departure = departure(s, self.criteria, self.min_altitude, self.v0, self.span);
        }
        self.end.samples += 1;
        (self.sink)(s);
    }
}

/// The first criterion of `c` that `s` meets, if any.
fn departure(
    s: &Sample,
    c: &DepartureCriteria,
    min_altitude: f64,
    v0: f64,
    span: f64,
) -> Option<Departure> {
    let deg = f64::to_degrees;
    let (alpha, beta, v) = (s.air.alpha, s.air.beta, s.air.airspeed);
    let r_hat = s.state.r * span / (2.0 * v.max(1e-9));
    let found = if alpha.abs() > c.max_alpha_rad {
        Some((
            "alpha",
            format!(
                "|α| = {:.1}° passed {:.1}°",
                deg(alpha.abs()),
                deg(c.max_alpha_rad)
            ),
        ))
    } else if beta.abs() > c.max_beta_rad {
        Some((
            "beta",
            format!(
                "|β| = {:.1}° passed {:.1}°",
                deg(beta.abs()),
                deg(c.max_beta_rad)
            ),
        ))
    } else if s.state.altitude < min_altitude {
        Some((
            "altitude",
            format!(
                "altitude {:.1} m fell below {:.1} m",
                s.state.altitude, min_altitude
            ),
        ))
    } else if v < c.min_speed_fraction * v0 {
        Some((
            "airspeed",
            format!(
                "airspeed {v:.2} m/s fell below {} × V0 = {:.2} m/s",
                c.min_speed_fraction,
                c.min_speed_fraction * v0
            ),
        ))
    } else if r_hat.abs() > c.max_yaw_rate_hat {
        Some((
            "yaw_rate",
            format!(
                "spin-like yaw rate: |r|b/2V = {:.3} passed {} (r = {:.1}°/s)",
                r_hat.abs(),
                c.max_yaw_rate_hat,
                deg(s.state.r)
            ),
        ))
    } else {
        None
    };
    found.map(|(criterion, description)| Departure {
        time_s: s.t,
        criterion,
        description,
    })
}

/// One run's inputs, shared by the state-vector sizes.
struct Job<'a, M: AeroModel> {
    body: &'a RigidBody<M>,
    initial: &'a State,
    engine: &'a [f64],
    schedule: &'a ControlSchedule,
    wind: &'a dyn WindField,
    opts: &'a SimulationOptions,
    steps: usize,
}

/// The first `K` components of `x` (the rigid-body part of a state with engine states).
#[inline]
fn head<const N: usize, const K: usize>(x: &SVector<f64, N>) -> SVector<f64, K> {
    x.fixed_rows::<K>(0).into_owned()
}

/// `[rigid-body part, engine rates]` as one vector.
#[inline]
fn join<const N: usize, const K: usize>(
    rigid: &SVector<f64, K>,
    engine_rates: &[f64],
) -> SVector<f64, N> {
    let mut out = SVector::<f64, N>::zeros();
    out.fixed_rows_mut::<K>(0).copy_from(rigid);
    out.as_mut_slice()[K..].copy_from_slice(engine_rates);
    out
}

impl<M: AeroModel> Job<'_, M> {
    fn euler<const N: usize>(&self, watch: &mut Watch) {
        let body = self.body;
        let ne = N - EULER_STATES;
        let frozen = frozen_indices(self.opts.dof, &index_map_euler());
        let x0 = join::<N, EULER_STATES>(&self.initial.to_vector(), self.engine);
        run(
            body,
            x0,
            EULER_STATES,
            |x| State::from_vector(&head::<N, EULER_STATES>(x)),
            |x| [x[index::NORTH], x[index::EAST], -x[index::ALTITUDE]],
            |x, c, w| {
                let mut rates = [0.0; MAX_ENGINE_STATES];
                let rigid: EulerVector = head(x);
                let engine = &x.as_slice()[EULER_STATES..];
                let (d, _) =
                    euler_derivative_with_engine(body, &rigid, engine, c, w, &mut rates[..ne]);
                join::<N, EULER_STATES>(&d, &rates[..ne])
            },
            |x, w| euler_air_data(body, &head::<N, EULER_STATES>(x), w),
            &frozen,
            self.schedule,
            self.wind,
            self.opts,
            self.steps,
            watch,
        )
    }

    fn quaternion<const N: usize>(&self, watch: &mut Watch) {
        let body = self.body;
        let ne = N - QUATERNION_STATES;
        let frozen = frozen_indices(self.opts.dof, &index_map_quaternion());
        let x0 = join::<N, QUATERNION_STATES>(&self.initial.to_quaternion_vector(), self.engine);
        run(
            body,
            x0,
            QUATERNION_STATES,
            |x| State::from_quaternion_vector(&head::<N, QUATERNION_STATES>(x)),
            |x| [x[10], x[11], -x[12]],
            |x, c, w| {
                let mut rates = [0.0; MAX_ENGINE_STATES];
                let rigid: QuaternionVector = head(x);
                let engine = &x.as_slice()[QUATERNION_STATES..];
                let (d, _) =
                    quaternion_derivative_with_engine(body, &rigid, engine, c, w, &mut rates[..ne]);
                join::<N, QUATERNION_STATES>(&d, &rates[..ne])
            },
            |x, w| quaternion_air_data(body, &head::<N, QUATERNION_STATES>(x), w),
            &frozen,
            self.schedule,
            self.wind,
            self.opts,
            self.steps,
            watch,
        )
    }
}

/// Where each named state sits in the vector (None: not a component, e.g. φ in a quaternion).
struct IndexMap {
    longitudinal: Vec<usize>,
    lateral: Vec<usize>,
}

fn index_map_euler() -> IndexMap {
    IndexMap {
        longitudinal: index::LONGITUDINAL.to_vec(),
        lateral: index::LATERAL.to_vec(),
    }
}

fn index_map_quaternion() -> IndexMap {
    // [u v w p q r q0 q1 q2 q3 n e h]: with p = r = 0 and a wings-level, zero-heading start,
    // the quaternion stays a pure pitch rotation, so only v, p, r and east need freezing.
    IndexMap {
        longitudinal: vec![0, 2, 4, 12],
        lateral: vec![1, 3, 5, 11],
    }
}

fn frozen_indices(dof: DegreesOfFreedom, map: &IndexMap) -> Vec<usize> {
    match dof {
        DegreesOfFreedom::Full => Vec::new(),
        DegreesOfFreedom::Longitudinal => map.lateral.clone(),
        DegreesOfFreedom::Lateral => map.longitudinal.clone(),
    }
}

#[allow(clippy::too_many_arguments)]
fn run<const N: usize, M: AeroModel>(
    body: &RigidBody<M>,
    x0: SVector<f64, N>,
    engine_offset: usize,
    to_state: impl Fn(&SVector<f64, N>) -> State,
    position: impl Fn(&SVector<f64, N>) -> [f64; 3],
    derivative: impl Fn(&SVector<f64, N>, &Controls, [f64; 3]) -> SVector<f64, N>,
    air_data: impl Fn(&SVector<f64, N>, [f64; 3]) -> AirData,
    frozen: &[usize],
    schedule: &ControlSchedule,
    wind: &dyn WindField,
    opts: &SimulationOptions,
    steps: usize,
    watch: &mut Watch,
) {
    let mut switches = schedule.breakpoints();
    switches.extend(wind.breakpoints());
    switches.sort_by(f64::total_cmp);
    let mut next_switch = 0;

    // In a restricted run the frozen states must not move: their derivatives are zeroed.
    let rhs = |t: f64, x: &SVector<f64, N>, mid: f64| {
        let controls = schedule.controls(t, mid);
        let mut dx = derivative(x, &controls, wind.velocity_ned(t, position(x)));
        for &i in frozen {
            dx[i] = 0.0;
        }
        dx
    };
    let sample = |t: f64, x: &SVector<f64, N>| -> Sample {
        // Controls in force just after t (right-continuous at a switch).
        let controls = schedule.controls(t, t + 1e-9 * opts.dt);
        let air = air_data(x, wind.velocity_ned(t, position(x)));
        let state = to_state(x);
        let engine_slice = &x.as_slice()[engine_offset..];
        let mut engine = [0.0; MAX_ENGINE_STATES];
        engine[..engine_slice.len()].copy_from_slice(engine_slice);
        let thrust = if body.engine.is_some() {
            let mach = air.airspeed / body.speed_of_sound(state.altitude);
            body.propulsion(&controls, engine_slice, state.altitude, mach)
                .thrust
        } else {
            body.base_thrust + controls.thrust_change
        };
        Sample {
            t,
            state,
            air,
            controls,
            thrust,
            engine,
        }
    };

    let mut x = x0;
    watch.push(&sample(0.0, &x));
    let mut dopri = match opts.integrator {
        Integrator::Dopri5(tol) => Some(Dopri5::new(tol, opts.dt)),
        Integrator::Rk4 => None,
    };
    let mut t = 0.0;
    for k in 1..=steps {
        let target = k as f64 * opts.dt;
        while target - t > 1e-12 * opts.dt {
            while next_switch < switches.len() && switches[next_switch] <= t + 1e-12 * opts.dt {
                next_switch += 1;
            }
            let end = match switches.get(next_switch) {
                Some(&s) if s < target - 1e-12 * opts.dt => s,
                _ => target,
            };
            let mid = 0.5 * (t + end);
            let f = |tt: f64, xx: &SVector<f64, N>| rhs(tt, xx, mid);
            x = match dopri.as_mut() {
                None => rk4_step(&f, t, &x, end - t),
                Some(solver) => match solver.advance(&f, t, end, &x) {
                    Ok(next) => next,
                    Err(e) => {
                        // The adaptive step collapses where the state runs away.
                        watch.end.stop = Some(Stop {
                            time_s: t,
                            reason: format!("simulation failed near t = {t:.4} s: {e}"),
                        });
                        return;
                    }
                },
            };
            t = end;
        }
        t = target;
        let s = sample(t, &x);
        let mut reason = divergence(&s, body.reference_speed, opts.attitude);
        if reason.is_none()
            && body.density.is_none()
            && body.atmosphere.air_state(s.state.altitude).is_err()
        {
            reason = Some(format!(
                "altitude {:.1} m at t = {t:.3} s is outside the aircraft's atmosphere model",
                s.state.altitude
            ));
        }
        if let Some(reason) = reason {
            watch.end.stop = Some(Stop { time_s: t, reason });
            return;
        }
        watch.push(&s);
    }
}

/// Why sample `s` ends the run, if it does (see [`Stop`]).
fn divergence(s: &Sample, v0: f64, attitude: Attitude) -> Option<String> {
    let st = &s.state;
    let values = [
        st.u,
        st.v,
        st.w,
        st.p,
        st.q,
        st.r,
        st.phi,
        st.theta,
        st.psi,
        st.north,
        st.east,
        st.altitude,
    ];
    let t = s.t;
    if values.iter().any(|v| !v.is_finite()) {
        return Some(format!(
            "simulation diverged at t = {t:.3} s: the state is no longer finite"
        ));
    }
    let v = s.air.airspeed;
    if !(v > 0.05 * v0 && v < 20.0 * v0) {
        return Some(format!(
            "simulation diverged at t = {t:.3} s: airspeed {v:.3} m/s is outside 0.05–20 × V0 \
             ({v0} m/s); the aerodynamic model is meaningless there"
        ));
    }
    // Flow from behind or from the side: the aircraft has departed, and a derivative model
    // describes nothing there.
    let (alpha, beta) = (s.air.alpha.abs(), s.air.beta.abs());
    if alpha > std::f64::consts::FRAC_PI_2 || beta > std::f64::consts::FRAC_PI_2 * 0.999 {
        return Some(format!(
            "simulation diverged at t = {t:.3} s: the aircraft departed (α = {:.1}°, β = {:.1}°)",
            s.air.alpha.to_degrees(),
            s.air.beta.to_degrees()
        ));
    }
    let rate = st.p.abs().max(st.q.abs()).max(st.r.abs());
    if rate > 100.0 {
        return Some(format!(
            "simulation diverged at t = {t:.3} s: body rate {rate:.1} rad/s exceeds 100 rad/s"
        ));
    }
    if attitude == Attitude::Euler && st.theta.abs() > 89.9f64.to_radians() {
        return Some(format!(
            "pitch angle reached {:.2}° at t = {t:.3} s: Euler angles are singular at ±90° \
             (the quaternion attitude, the default, has no singularity)",
            st.theta.to_degrees()
        ));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_and_errors_list_the_choices_without_flag_names() {
        assert_eq!("rk4".parse::<Integrator>().unwrap(), Integrator::Rk4);
        assert!(matches!(
            "dopri5".parse::<Integrator>(),
            Ok(Integrator::Dopri5(_))
        ));
        assert_eq!(
            "longitudinal".parse::<DegreesOfFreedom>().unwrap(),
            DegreesOfFreedom::Longitudinal
        );
        assert_eq!(
            "quaternion".parse::<Attitude>().unwrap(),
            Attitude::Quaternion
        );
        for e in [
            "euler4".parse::<Integrator>().unwrap_err(),
            "sideways".parse::<DegreesOfFreedom>().unwrap_err(),
            "matrix".parse::<Attitude>().unwrap_err(),
        ] {
            let m = e.to_string();
            assert!(m.contains("expected") && !m.contains("--"), "{m}");
        }
    }
}
