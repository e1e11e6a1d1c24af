//! Monte Carlo ensembles of 6-DOF simulations: the same run flown by aircraft whose linear
//! derivatives are drawn from their uncertainty (`Aircraft::uncertainty`, the file's
//! `[aero.uncertainty]`), summarised per output time by percentiles (`simulate --samples`).
//!
//! The derivative sets are drawn up front, in order, from one seeded generator
//! ([`crate::aero::DerivativeUncertainty::sample`]), and the runs are collected in that order
//! whatever the number of threads, so a band depends on the seed only. Percentiles follow
//! numpy's default definition ([`crate::numerics::statistics::percentiles`]).
//!
//! This module knows nothing of scenarios (a higher layer): the caller passes the run of one
//! aircraft as a closure ([`trajectory_band`]), so every member flies exactly the nominal's
//! inputs, wind, integration and start (each re-trimmed: a different aircraft trims
//! differently).

use rayon::prelude::*;
use serde::Serialize;

use super::simulate::{Sample, Trajectory};
use crate::aero::{Aerodynamics, LinearDerivatives};
use crate::aircraft::Aircraft;
use crate::error::{Error, Result};
use crate::numerics::statistics::percentile_of_sorted;

/// The percentiles of every band, percent: the 5 % and 95 % bounds (a 90 % interval) and the
/// median. Fixed, so that every band of every command means the same.
pub const BAND_PERCENTILES: [f64; 3] = [5.0, 50.0, 95.0];

/// Fewest samples a band may be drawn from (a percentile of one sample is that sample).
pub const MIN_SAMPLES: usize = 2;

/// Most samples a band may be drawn from: 10⁵ puts the 5 % point within ±0.07 % (its binomial
/// standard error √(0.05·0.95/N)), far below any derivative's own uncertainty, so more only
/// costs time.
pub const MAX_SAMPLES: usize = 100_000;

/// The derivative sets of a Monte Carlo band: `count` draws from the aircraft's uncertainty
/// about its linear derivatives, reproducible by `seed`.
///
/// Refused, with what to do: an aircraft without uncertainty (no `[aero.uncertainty]`), a
/// non-linear aerodynamic model (its tables have no derivatives to perturb), `count` below
/// [`MIN_SAMPLES`] or above [`MAX_SAMPLES`], an invalid uncertainty table.
pub fn sample_derivative_sets(
    aircraft: &Aircraft,
    count: usize,
    seed: u64,
) -> Result<Vec<LinearDerivatives>> {
    let nominal = check_band_request(aircraft, count)?;
    aircraft.uncertainty.sample(nominal, count, seed)
}

/// The refusals of [`sample_derivative_sets`], without drawing (for a command that checks its
/// request before it runs); the nominal derivatives when the band can be drawn.
pub fn check_band_request(aircraft: &Aircraft, count: usize) -> Result<&LinearDerivatives> {
    if !(MIN_SAMPLES..=MAX_SAMPLES).contains(&count) {
        return Err(Error::Request(format!(
            "--samples must be between {MIN_SAMPLES} and {MAX_SAMPLES}, got {count}"
        )));
    }
    let Some(nominal) = aircraft.aero.linear() else {
        return Err(Error::Request(format!(
            "--samples needs the linear derivative model: '{}' has {} aerodynamics, whose \
             tables have no derivatives to perturb",
            aircraft.name,
            aircraft.aero.kind()
        )));
    };
    if aircraft.uncertainty.is_empty() {
        return Err(Error::Request(format!(
            "--samples: '{}' has no [aero.uncertainty] (standard errors of its derivatives); \
             see docs/aircraft-format.md",
            aircraft.name
        )));
    }
    aircraft.uncertainty.validate(&aircraft.name)?;
    Ok(nominal)
}

/// `aircraft` flying the derivative set `derivatives` (one member of an ensemble).
pub fn with_derivatives(aircraft: &Aircraft, derivatives: LinearDerivatives) -> Aircraft {
    let mut member = aircraft.clone();
    member.aero = Aerodynamics::Linear(derivatives);
    member
}

/// How one member's run ended, as its caller's run reports it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct MemberEnd {
    /// The flight met a departure criterion (it is still part of the band: a departure is a
    /// result of the aircraft, not of the method).
    pub departed: bool,
    /// The run ended before its duration (the state left what the models describe).
    pub stopped: bool,
}

/// One quantity of a trajectory in a band.
#[derive(Debug, Clone, Copy)]
pub struct BandChannel {
    /// Name, as the trajectory CSV's column (docs/simulate.md).
    pub name: &'static str,
    /// SI unit.
    pub unit: &'static str,
    /// Reads it from a sample.
    pub get: fn(&Sample) -> f64,
    /// An angle made continuous along time before its percentiles (φ, ψ: the state keeps them
    /// in (−π, π], and a heading passing ±π would split the samples into two clouds).
    pub unwrap: bool,
}

/// The channels of a trajectory band: those of the time-history plot and the summary (air
/// data, rates, attitude, speed, altitude) and the two that a re-trim changes (elevator,
/// thrust).
pub const BAND_CHANNELS: [BandChannel; 15] = [
    channel("alpha", "rad", |s| s.air.alpha),
    channel("beta", "rad", |s| s.air.beta),
    channel("u", "m/s", |s| s.state.u),
    channel("v", "m/s", |s| s.state.v),
    channel("w", "m/s", |s| s.state.w),
    channel("p", "rad/s", |s| s.state.p),
    channel("q", "rad/s", |s| s.state.q),
    channel("r", "rad/s", |s| s.state.r),
    BandChannel {
        unwrap: true,
        ..channel("phi", "rad", |s| s.state.phi)
    },
    channel("theta", "rad", |s| s.state.theta),
    BandChannel {
        unwrap: true,
        ..channel("psi", "rad", |s| s.state.psi)
    },
    channel("airspeed", "m/s", |s| s.air.airspeed),
    channel("altitude", "m", |s| s.state.altitude),
    channel("elevator", "rad", |s| s.controls.elevator),
    channel("thrust", "N", |s| s.thrust),
];

const fn channel(name: &'static str, unit: &'static str, get: fn(&Sample) -> f64) -> BandChannel {
    BandChannel {
        name,
        unit,
        get,
        unwrap: false,
    }
}

/// The percentiles of one channel at every output time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChannelBand {
    /// Channel name ([`BAND_CHANNELS`]).
    pub name: &'static str,
    /// SI unit of the values.
    pub unit: &'static str,
    /// The values at [`TrajectoryBand::percentiles`], in that order, one per output time.
    pub values: [Vec<f64>; 3],
}

/// A percentile band around a nominal time history.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrajectoryBand {
    /// The percentiles, percent ([`BAND_PERCENTILES`]).
    pub percentiles: [f64; 3],
    /// The output times, s: the nominal run's written rows.
    pub t_s: Vec<f64>,
    /// One band per channel ([`BAND_CHANNELS`]).
    pub channels: Vec<ChannelBand>,
    /// Derivative sets drawn.
    pub samples: usize,
    /// Runs that reached the nominal's last output time: the percentiles are over these.
    pub used: usize,
    /// Runs that could not start (the trim or the set-up failed); not in the percentiles.
    pub failed: usize,
    /// Runs that ended before the nominal's last output time; not in the percentiles.
    pub stopped: usize,
    /// Runs, among those used, that met a departure criterion.
    pub departed: usize,
    /// The seed of the draws.
    pub seed: u64,
    /// The first failure's error, when a run failed (the others are counted).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_failure: Option<String>,
}

impl TrajectoryBand {
    /// The band of the channel `name`, if it has one.
    pub fn channel(&self, name: &str) -> Option<&ChannelBand> {
        self.channels.iter().find(|c| c.name == name)
    }
}

/// What one member's run gave.
enum Member {
    /// Values at every output time, `[time][channel]`, and whether it departed.
    Complete(Vec<[f64; BAND_CHANNELS.len()]>, bool),
    /// It ended early.
    Stopped,
    /// It could not run.
    Failed(String),
}

/// The band of the runs of `members` (derivative sets, e.g. [`sample_derivative_sets`]) of
/// `aircraft` around `nominal` (the nominal run's written rows: their times are the band's).
/// `run` flies one aircraft, handing every sample to the sink, as the nominal was flown.
///
/// Each member is read at the nominal's output times (to 10⁻⁹ relative); φ and ψ are unwrapped
/// along time and moved by whole turns to start nearest the nominal's. A member that fails is
/// counted in `failed`, one that does not reach the last time in `stopped`; neither is in the
/// percentiles. An error when no member ran to the end.
pub fn trajectory_band<F>(
    aircraft: &Aircraft,
    nominal: &Trajectory,
    members: &[LinearDerivatives],
    seed: u64,
    run: F,
) -> Result<TrajectoryBand>
where
    F: Fn(&Aircraft, &mut dyn FnMut(&Sample)) -> Result<MemberEnd> + Sync,
{
    let times: Vec<f64> = nominal.times();
    let first = nominal
        .samples
        .first()
        .ok_or_else(|| Error::Numerical("the nominal run has no samples".into()))?;
    let start = BAND_CHANNELS.map(|c| (c.get)(first));
    let results: Vec<Member> = members
        .par_iter()
        .map(|d| fly_member(&with_derivatives(aircraft, *d), &times, &start, &run))
        .collect();
    summarise(&times, members.len(), seed, results)
}

/// One member's values at `times`.
fn fly_member<F>(
    member: &Aircraft,
    times: &[f64],
    start: &[f64; BAND_CHANNELS.len()],
    run: &F,
) -> Member
where
    F: Fn(&Aircraft, &mut dyn FnMut(&Sample)) -> Result<MemberEnd> + Sync,
{
    let mut rows: Vec<[f64; BAND_CHANNELS.len()]> = Vec::with_capacity(times.len());
    let mut next = 0usize;
    let mut sink = |s: &Sample| {
        // Output times the stream has passed without hitting (none for one set of options)
        // are skipped; the member then counts as incomplete.
        if next < times.len() && times[next] < s.t - time_tolerance(s.t) {
            next = times.len();
        }
        if next < times.len() && (times[next] - s.t).abs() <= time_tolerance(s.t) {
            rows.push(BAND_CHANNELS.map(|c| (c.get)(s)));
            next += 1;
        }
    };
    let end = match run(member, &mut sink) {
        Ok(end) => end,
        Err(e) => return Member::Failed(e.to_string()),
    };
    if end.stopped || rows.len() < times.len() {
        return Member::Stopped;
    }
    for (k, c) in BAND_CHANNELS.iter().enumerate() {
        if c.unwrap {
            unwrap_column(&mut rows, k, start[k]);
        }
    }
    Member::Complete(rows, end.departed)
}

/// Two times within this are the same output time, s.
fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// Column `k` of `rows` (an angle, rad) made continuous along time, starting within π of
/// `start`.
fn unwrap_column(rows: &mut [[f64; BAND_CHANNELS.len()]], k: usize, start: f64) {
    let tau = std::f64::consts::TAU;
    let mut previous = start;
    for row in rows.iter_mut() {
        let v = row[k];
        if v.is_finite() && previous.is_finite() {
            row[k] = v + tau * ((previous - v) / tau).round();
        }
        previous = row[k];
    }
}

/// The percentiles at each time and channel over the complete members, and the counts.
fn summarise(
    times: &[f64],
    drawn: usize,
    seed: u64,
    results: Vec<Member>,
) -> Result<TrajectoryBand> {
    let (mut failed, mut stopped, mut departed) = (0, 0, 0);
    let mut first_failure = None;
    let mut complete = Vec::new();
    for r in results {
        match r {
            Member::Complete(rows, dep) => {
                departed += usize::from(dep);
                complete.push(rows);
            }
            Member::Stopped => stopped += 1,
            Member::Failed(e) => {
                failed += 1;
                first_failure.get_or_insert(e);
            }
        }
    }
    if complete.is_empty() {
        return Err(Error::Numerical(format!(
            "no sample of the band ran to the end ({drawn} drawn: {failed} failed, {stopped} \
             ended early){}",
            first_failure
                .map(|e| format!("; the first failure: {e}"))
                .unwrap_or_default()
        )));
    }
    let mut channels: Vec<ChannelBand> = BAND_CHANNELS
        .iter()
        .map(|c| ChannelBand {
            name: c.name,
            unit: c.unit,
            values: std::array::from_fn(|_| Vec::with_capacity(times.len())),
        })
        .collect();
    let mut column = Vec::with_capacity(complete.len());
    for i in 0..times.len() {
        for (k, band) in channels.iter_mut().enumerate() {
            column.clear();
            column.extend(complete.iter().map(|rows| rows[i][k]));
            // NaN sorts last under total_cmp; a run with a non-finite state stops early, so
            // every value here is finite.
            column.sort_by(f64::total_cmp);
            for (values, p) in band.values.iter_mut().zip(BAND_PERCENTILES) {
                values.push(percentile_of_sorted(&column, p).unwrap_or(f64::NAN));
            }
        }
    }
    Ok(TrajectoryBand {
        percentiles: BAND_PERCENTILES,
        t_s: times.to_vec(),
        channels,
        samples: drawn,
        used: complete.len(),
        failed,
        stopped,
        departed,
        seed,
        first_failure,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_angle_column_is_unwrapped_from_the_start_value() {
        let mut rows = vec![[0.0; BAND_CHANNELS.len()]; 3];
        let pi = std::f64::consts::PI;
        rows[0][10] = pi - 0.1;
        rows[1][10] = -pi + 0.1;
        rows[2][10] = -pi + 0.3;
        // Starting near +π: the jump to −π + 0.1 is a step of +0.2 rad, not −2π + 0.2.
        unwrap_column(&mut rows, 10, pi - 0.2);
        assert!((rows[1][10] - (pi + 0.1)).abs() < 1e-12);
        assert!((rows[2][10] - (pi + 0.3)).abs() < 1e-12);
        // Starting near −π: the first value moves a turn down.
        rows[0][10] = pi - 0.1;
        unwrap_column(&mut rows[..1], 10, -pi);
        assert!((rows[0][10] - (-pi - 0.1)).abs() < 1e-12);
    }

    #[test]
    fn refusals_name_the_problem() {
        let mut ac = Aircraft::load_named_or_file("navion").unwrap();
        let e = sample_derivative_sets(&ac, 10, 0).unwrap_err().to_string();
        assert!(e.contains("has no [aero.uncertainty]") && e.contains("docs/aircraft-format.md"));
        ac.uncertainty.set("Cm_q", 0.5);
        for n in [0, 1, MAX_SAMPLES + 1] {
            let e = sample_derivative_sets(&ac, n, 0).unwrap_err().to_string();
            assert!(e.contains("between 2 and 100000"), "{e}");
        }
        assert_eq!(sample_derivative_sets(&ac, 2, 0).unwrap().len(), 2);
        let mut f16 = Aircraft::load_named_or_file("f16").unwrap();
        f16.uncertainty.set("Cm_q", 0.5);
        let e = sample_derivative_sets(&f16, 10, 0).unwrap_err().to_string();
        assert!(e.contains("linear derivative model"), "{e}");
    }
}
