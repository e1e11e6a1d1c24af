//! Forced simple-harmonic oscillation (Bottigliero, Rossano & De Stefano 2025; Klein & Morelli, *Aircraft System
//! Identification*, ch. 8 forced-oscillation analysis).
//!
//! The model is driven about one body axis, θ(t) = A sin(ωt + φ) (Bottigliero et al. 2025 Table 1), and every
//! coefficient is modelled over whole cycles as
//!
//! ```text
//! C(t) = C0 + a·angle(t) + b·rate(t)            (Bottigliero et al. 2025 eqs. 2–4)
//! ```
//!
//! with `a` the in-phase and `b` the out-of-phase derivative (Bottigliero et al. 2025 Table 2 names them, e.g.
//! Cm_theta and Cm_q + Cm_thetadot). Two estimators are computed and must agree on clean data:
//!
//! * least squares on the regressors `[1, angle, rate]` over the selected cycles, with standard
//!   errors, R² and residual RMS;
//! * the Fourier in-phase and quadrature integrals over whole cycles: with ψ = ω(t − t_start),
//!   `a₁ = (2/L)∫C sin ψ dt`, `b₁ = (2/L)∫C cos ψ dt` (trapezoidal rule, L the window length),
//!   so that `a = a₁/A` and `b = b₁/(A·Ω)` where Ω = ω for a dimensional rate and Ω = k for a
//!   nondimensional one. When the motion comes from a column its own fundamental
//!   `A sin(ψ + δ)` is measured over the same window and the coefficient's components are
//!   rotated by δ.
//!
//! The residual's higher-harmonic content (harmonics 2–5 of C relative to the fundamental) is
//! reported as a nonlinearity measure: for C = a·θ + c₃θ³ the third harmonic is c₃A³/4 while
//! the fundamental's in-phase part is a + ¾c₃A² (the describing-function derivative).

use std::collections::BTreeMap;
use std::f64::consts::PI;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{AngleUnit, COEFFICIENT_COLUMNS, uniform_step};
use crate::error::{Error, Result, require_positive};
use crate::numerics::differentiate::derivative;
use crate::numerics::fourier::{Fourier, fourier};
use crate::numerics::least_squares::{AffineFit, index_slope};
use crate::table::Table;

/// Number of harmonics measured for the nonlinearity figure (fundamental included).
pub const HARMONICS: usize = 5;

/// Fewest samples per motion period a record may have (the rule of `fit forced`): the
/// Nyquist limit is 2, but the fourth-order rate differences of a motion column and the
/// least-squares split of angle and rate need more; at 4 the period's quarter — the phase
/// between θ and θ̇ — falls on a sample. A frequency with fewer samples per period is refused
/// before any per-cycle work (a record of n samples then holds at most n/4 cycles).
pub const MIN_SAMPLES_PER_PERIOD: f64 = 4.0;

/// Response harmonics above the fundamental beyond this ratio (√(Σₙ₌₂..₅ hₙ²)/h₁) make the
/// first-harmonic derivatives a poor summary of the coefficient: a note says so.
pub const HIGHER_HARMONIC_NOTE_RATIO: f64 = 1.0;

/// Times closer than this fraction of the sampling step are the same instant (cycle ends that
/// coincide with samples up to rounding).
const TIME_EPS: f64 = 1e-3;

/// The body axis the model oscillates about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// About y: θ, q; reference length the chord c.
    Pitch,
    /// About x: φ, p; reference length the span b.
    Roll,
    /// About z: ψ, r; reference length the span b.
    Yaw,
}

impl Axis {
    /// Lower-case name as on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Axis::Pitch => "pitch",
            Axis::Roll => "roll",
            Axis::Yaw => "yaw",
        }
    }

    /// Name of the motion column (and of the angle in derivative names).
    pub fn angle_name(self) -> &'static str {
        match self {
            Axis::Pitch => "theta",
            Axis::Roll => "phi",
            Axis::Yaw => "psi",
        }
    }

    /// Name of the angular rate.
    pub fn rate_name(self) -> &'static str {
        match self {
            Axis::Pitch => "q",
            Axis::Roll => "p",
            Axis::Yaw => "r",
        }
    }

    /// Name of the reference length for the nondimensional rate.
    pub fn length_name(self) -> &'static str {
        match self {
            Axis::Pitch => "chord c",
            Axis::Roll | Axis::Yaw => "span b",
        }
    }

    /// The in-phase derivative's name for coefficient `c` (Bottigliero et al. 2025 Table 2).
    pub fn in_phase_name(self, c: &str) -> String {
        format!("{c}_{}", self.angle_name())
    }

    /// The out-of-phase (combined damping) derivative's name for coefficient `c` (Bottigliero et al. 2025 Table 2).
    pub fn out_of_phase_name(self, c: &str) -> String {
        match self {
            Axis::Pitch => format!("{c}_q+{c}_thetadot"),
            Axis::Roll => format!("{c}_p+{c}_betadot*sin(alpha0)"),
            Axis::Yaw => format!("{c}_r-{c}_betadot*cos(alpha0)"),
        }
    }
}

/// A motion prescribed by flags: θ = A sin(2πf t + φ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrescribedMotion {
    /// Amplitude A, rad.
    pub amplitude: f64,
    /// Frequency f, Hz.
    pub frequency_hz: f64,
    /// Phase φ, rad.
    pub phase: f64,
}

/// Where the angle and rate come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    /// A measured angle column (rad); the rate is its numerical derivative (fourth-order
    /// central differences).
    Column {
        /// Column name, for messages.
        name: String,
        /// Angle samples, rad.
        angle: Vec<f64>,
    },
    /// An analytic motion; the rate is its exact derivative.
    Prescribed(PrescribedMotion),
}

/// Which complete cycles are fitted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CycleSelection {
    /// The last complete cycle only (Bottigliero et al.'s filtering of the start-up transient).
    Last,
    /// The last N complete cycles.
    LastN(usize),
    /// Every complete cycle.
    All,
}

impl std::str::FromStr for CycleSelection {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "last" => Ok(CycleSelection::Last),
            "all" => Ok(CycleSelection::All),
            _ => match s.parse::<usize>() {
                Ok(0) | Err(_) => Err(Error::InvalidInput(format!(
                    "the cycle selection must be 'last', 'all' or a positive number of cycles, \
                     got '{s}'"
                ))),
                Ok(n) => Ok(CycleSelection::LastN(n)),
            },
        }
    }
}

/// Speed and reference length for nondimensional rates and the reduced frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceFlow {
    /// Free-stream speed V, m/s.
    pub speed: f64,
    /// Reference length (c for pitch, b for roll and yaw), m.
    pub length: f64,
}

/// Options of a forced-oscillation fit.
#[derive(Debug, Clone, PartialEq)]
pub struct ForcedOptions {
    /// Oscillation axis.
    pub axis: Axis,
    /// Mean angle of attack α0, rad, when known (names the derived Cl_beta, Cn_beta, ...).
    pub alpha0: Option<f64>,
    /// Cycles to fit.
    pub cycles: CycleSelection,
    /// Angle unit of the reported derivatives.
    pub units: AngleUnit,
    /// Speed and reference length, for k and (with radians) nondimensional rates.
    pub reference: Option<ReferenceFlow>,
    /// Frequency, Hz, when a motion column is used but the frequency is known exactly.
    pub frequency_hz: Option<f64>,
}

/// A forced-oscillation record ready to fit.
#[derive(Debug, Clone, PartialEq)]
pub struct ForcedRecord<'a> {
    /// File name for messages.
    pub source: String,
    /// Time, s, uniformly sampled.
    pub t: &'a [f64],
    /// The motion.
    pub motion: Motion,
    /// Coefficient columns (name, samples).
    pub coefficients: Vec<(String, &'a [f64])>,
    /// Columns present but neither time, motion nor a known coefficient.
    pub ignored: Vec<String>,
}

impl<'a> ForcedRecord<'a> {
    /// Picks the time column `t`, the motion column of `axis` (or the prescribed motion when the
    /// column is absent) and every recognised coefficient column from `table`. The motion
    /// column is in `angle_unit`.
    pub fn from_table(
        table: &'a Table,
        axis: Axis,
        angle_unit: AngleUnit,
        prescribed: Option<PrescribedMotion>,
    ) -> Result<Self> {
        let t = table.require("t")?;
        let angle_col = axis.angle_name();
        let motion = match (table.column(angle_col), prescribed) {
            (Some(a), _) => Motion::Column {
                name: angle_col.to_string(),
                angle: super::to_radians(a, angle_unit),
            },
            (None, Some(p)) => Motion::Prescribed(p),
            (None, None) => {
                let others: Vec<&str> = ["theta", "phi", "psi"]
                    .into_iter()
                    .filter(|n| *n != angle_col && table.column(n).is_some())
                    .collect();
                let hint = if others.is_empty() {
                    String::new()
                } else {
                    format!(
                        " (the file has '{}': is the oscillation axis right?)",
                        others.join("', '")
                    )
                };
                return Err(Error::parse(
                    &table.source,
                    Some(1),
                    Some(angle_col),
                    format!(
                        "no motion column '{angle_col}' for the {} axis and no prescribed motion \
                         (amplitude and frequency); the header has: {}{hint}",
                        axis.name(),
                        table.names.join(", ")
                    ),
                ));
            }
        };
        let mut coefficients = Vec::new();
        let mut ignored = Vec::new();
        for (name, col) in table.names.iter().zip(&table.columns) {
            if COEFFICIENT_COLUMNS.contains(&name.as_str()) {
                coefficients.push((name.clone(), col.as_slice()));
            } else if name != "t" && name != angle_col {
                ignored.push(name.clone());
            }
        }
        if coefficients.is_empty() {
            return Err(super::no_coefficient_columns(table));
        }
        Ok(ForcedRecord {
            source: table.source.clone(),
            t,
            motion,
            coefficients,
            ignored,
        })
    }
}

/// Units of the reported numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ForcedUnits {
    /// Unit of the angle regressor (`deg` or `rad`).
    pub angle: AngleUnit,
    /// Unit of the rate regressor.
    pub rate: String,
    /// Unit of `in_phase`.
    pub in_phase: String,
    /// Unit of `out_of_phase`.
    pub out_of_phase: String,
}

/// The Fourier estimate of one cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CycleEstimate {
    /// 1-based index among the complete cycles of the record.
    pub cycle: usize,
    /// Cycle start, s.
    #[serde(rename = "t_start_s")]
    pub t_start: f64,
    /// Cycle end, s.
    #[serde(rename = "t_end_s")]
    pub t_end: f64,
    /// Cycle mean of the coefficient.
    #[serde(rename = "C0")]
    pub c0: f64,
    /// In-phase derivative from this cycle alone.
    pub in_phase: f64,
    /// Out-of-phase derivative from this cycle alone.
    pub out_of_phase: f64,
    /// Whether the cycle is among those fitted.
    pub used: bool,
}

/// A value derived with α0 (Cl_beta = Cl_phi / sin α0, Cn_beta = −Cn_psi / cos α0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DerivedValue {
    /// The derivative, in the unit of `in_phase`.
    pub value: f64,
    /// Its standard error.
    pub stderr: f64,
}

/// Everything estimated for one coefficient.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoefficientFit {
    /// Least-squares C0 (the coefficient at zero angle and rate).
    #[serde(rename = "C0")]
    pub c0: f64,
    /// Least-squares in-phase derivative.
    pub in_phase: f64,
    /// Least-squares out-of-phase derivative.
    pub out_of_phase: f64,
    /// Bottigliero et al. 2025 Table 2 name of the in-phase derivative.
    pub in_phase_name: String,
    /// Bottigliero et al. 2025 Table 2 name of the out-of-phase derivative.
    pub out_of_phase_name: String,
    /// Standard error of `in_phase`.
    pub stderr_in_phase: f64,
    /// Standard error of `out_of_phase`.
    pub stderr_out_of_phase: f64,
    /// R² of the least-squares fit.
    pub r_squared: f64,
    /// RMS of the least-squares residual, coefficient units.
    pub residual_rms: f64,
    /// Fourier in-phase derivative over the same cycles.
    pub fourier_in_phase: f64,
    /// Fourier out-of-phase derivative over the same cycles.
    pub fourier_out_of_phase: f64,
    /// Amplitudes of harmonics 1..=5 of the coefficient over the fitted cycles.
    pub harmonic_amplitudes: Vec<f64>,
    /// √(Σₙ₌₂..₅ hₙ²)/h₁: the higher-harmonic content, 0 for a linear response; `None`
    /// (null in JSON) when the coefficient has higher harmonics but no first harmonic (e.g.
    /// the drag of a symmetric wing pitching about 0°, CD = CD0 + kθ²: pure second harmonic),
    /// whose first-harmonic derivatives are then ≈ 0 with their standard errors.
    pub higher_harmonic_ratio: Option<f64>,
    /// Derived with α0 (roll and yaw): `{C}_beta`.
    pub derived: BTreeMap<String, DerivedValue>,
    /// Fourier estimate of every complete cycle, to judge convergence.
    pub per_cycle: Vec<CycleEstimate>,
}

/// Result of a forced-oscillation fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ForcedFit {
    /// Oscillation axis.
    pub axis: Axis,
    /// Mean angle of attack, deg, when given.
    pub alpha0_deg: Option<f64>,
    /// Oscillation frequency, Hz (given or measured from the motion column).
    pub frequency_hz: f64,
    /// Motion amplitude, deg (given or measured).
    pub amplitude_deg: f64,
    /// Reduced frequency k = ωl/2V, when the speed and length are known.
    pub reduced_frequency: Option<f64>,
    /// What k is based on.
    pub reduced_frequency_length: Option<String>,
    /// Number of complete cycles fitted.
    pub cycles_used: usize,
    /// Number of complete cycles in the record.
    pub cycles_available: usize,
    /// Where the motion came from.
    pub motion: String,
    /// Units of the derivatives.
    pub units: ForcedUnits,
    /// Per coefficient column, by name.
    pub coefficients: BTreeMap<String, CoefficientFit>,
    /// Warnings and remarks (ignored columns, omitted derived values).
    pub notes: Vec<String>,
    /// Start and end of the fitted window, s (for plots).
    #[serde(skip)]
    pub window: (f64, f64),
    /// Ω such that out_of_phase = Q/(A·Ω): ω (rad/s) for a dimensional rate, k for a
    /// nondimensional one (for plots).
    #[serde(skip)]
    pub rate_factor: f64,
}

/// The motion evaluated on the samples: angle (rad) and rate (rad/s).
struct Kinematics {
    angle: Vec<f64>,
    rate: Vec<f64>,
}

/// Complete cycles: start times and the period.
struct Cycles {
    starts: Vec<f64>,
    period: f64,
}

/// Stage 1 output: the motion on the samples, its complete cycles and a description.
struct MotionData {
    kinematics: Kinematics,
    cycles: Cycles,
    description: String,
}

/// Stage 2 output: which complete cycles are fitted.
struct CycleWindow {
    /// Complete cycles in the record.
    available: usize,
    /// Cycles fitted (the last `used` ones).
    used: usize,
    /// Index of the first fitted cycle.
    first_used: usize,
    /// Start and end of the fitted window, s.
    span: (f64, f64),
    /// The window's samples, half-open index range `[start, end)`.
    samples: (usize, usize),
}

/// How the regressors are scaled for output and the units that follow.
struct RegressorScaling {
    /// Output angle per radian.
    angle_scale: f64,
    /// Output rate per rad/s.
    rate_scale: f64,
    /// Ω such that out_of_phase = Q/(A·Ω).
    rate_factor: f64,
    /// Reduced frequency, when the speed and length are known.
    reduced_frequency: Option<f64>,
    rate_unit: String,
    out_of_phase_unit: String,
}

/// Fourier content of one window: the motion's fundamental (amplitude A, rad, and phase lead
/// δ) and the coefficients' harmonics.
struct WindowFourier {
    amplitude: f64,
    phase_lead: f64,
    coefficients: Vec<Fourier<HARMONICS>>,
}

/// Computes [`WindowFourier`] over any window of the record, in one pass over its samples.
struct WindowSpectrum<'a> {
    source: &'a str,
    t: &'a [f64],
    /// The angle first when the motion is measured, then every coefficient.
    series: Vec<&'a [f64]>,
    /// The prescribed amplitude, rad; `None` when the motion's own fundamental is measured.
    prescribed_amplitude: Option<f64>,
    omega: f64,
    eps: f64,
}

/// Fits a forced-oscillation record. See the module documentation for the method.
///
/// Stages: read the motion → select the cycles → Fourier of the fitted window and of every
/// cycle (per-cycle convergence) → least squares, harmonics and derived values per
/// coefficient → the result.
pub fn fit_forced(record: &ForcedRecord<'_>, opts: &ForcedOptions) -> Result<ForcedFit> {
    let dt = check_record(record, opts)?;
    let mut notes = Vec::new();
    if !record.ignored.is_empty() {
        notes.push(format!(
            "columns ignored (not a coefficient name): {}",
            record.ignored.join(", ")
        ));
    }
    let motion = read_motion(record, opts, dt)?;
    let period = motion.cycles.period;
    let eps = TIME_EPS * dt;
    let window = select_cycles(record, &motion.cycles, opts.cycles, eps)?;
    let omega = 2.0 * PI / period;
    let scaling = RegressorScaling::new(opts, omega, &mut notes);
    let spectrum = WindowSpectrum::new(record, &motion.kinematics, omega, eps);
    let fitted = spectrum.over(window.span.0, window.span.1)?;
    let mut per_cycle = per_cycle_estimates(&spectrum, &motion.cycles, &window, &scaling)?;
    let mut coefficients = BTreeMap::new();
    for (j, (name, col)) in record.coefficients.iter().enumerate() {
        let mut fit = fit_coefficient(
            record,
            &motion.kinematics,
            &window,
            &scaling,
            opts.axis,
            (name, col),
            (&fitted, j),
        )?;
        fit.derived = derived_values(name, opts, &fit, &mut notes);
        notes.extend(harmonic_note(name, &fit));
        fit.per_cycle = std::mem::take(&mut per_cycle[j]);
        coefficients.insert(name.clone(), fit);
    }
    if matches!(record.motion, Motion::Column { .. }) && opts.frequency_hz.is_none() {
        notes.push(format!(
            "frequency measured from the motion's upward crossings: {:.6} Hz",
            1.0 / period
        ));
    }
    Ok(ForcedFit {
        axis: opts.axis,
        alpha0_deg: opts.alpha0.map(f64::to_degrees),
        frequency_hz: 1.0 / period,
        amplitude_deg: fitted.amplitude.to_degrees(),
        reduced_frequency: scaling.reduced_frequency,
        reduced_frequency_length: opts.reference.map(|r| {
            format!(
                "k = omega*l/(2V) with l = {} = {} m, V = {} m/s",
                opts.axis.length_name(),
                r.length,
                r.speed
            )
        }),
        cycles_used: window.used,
        cycles_available: window.available,
        motion: motion.description,
        units: ForcedUnits {
            angle: opts.units,
            rate: scaling.rate_unit,
            in_phase: format!("1/{}", opts.units.symbol()),
            out_of_phase: scaling.out_of_phase_unit,
        },
        coefficients,
        notes,
        window: window.span,
        rate_factor: scaling.rate_factor,
    })
}

/// Checks the record length, sampling and options — the prescribed motion's amplitude,
/// frequency and phase, and a known frequency against the sampling ([`check_frequency`]) —
/// before any per-cycle work; returns the sampling step, s. Cheap: one pass over the times.
pub fn check_record(record: &ForcedRecord<'_>, opts: &ForcedOptions) -> Result<f64> {
    let dt = check_sampling(record)?;
    if let Some(a0) = opts.alpha0 {
        crate::error::require_finite("alpha0", a0)?;
    }
    if let Some(r) = opts.reference {
        require_positive("speed", r.speed)?;
        require_positive("reference length", r.length)?;
    }
    if let Motion::Prescribed(p) = &record.motion {
        if !(p.amplitude.is_finite() && p.amplitude > 0.0) {
            return Err(Error::InvalidInput(format!(
                "the oscillation amplitude must be positive, got {} deg",
                p.amplitude.to_degrees()
            )));
        }
        require_positive("oscillation frequency (Hz)", p.frequency_hz)?;
        crate::error::require_finite("phase", p.phase)?;
        check_frequency(
            &record.source,
            "the prescribed oscillation frequency",
            p.frequency_hz,
            dt,
        )?;
    }
    if let Some(f) = opts.frequency_hz {
        require_positive("oscillation frequency (Hz)", f)?;
        check_frequency(&record.source, "the given oscillation frequency", f, dt)?;
    }
    Ok(dt)
}

/// The record's length (at least 8 samples) and uniform sampling; returns the step, s.
pub fn check_sampling(record: &ForcedRecord<'_>) -> Result<f64> {
    let t = record.t;
    if t.len() < 8 {
        return Err(Error::Data(format!(
            "{}: {} samples is far too short for a forced-oscillation record",
            record.source,
            t.len()
        )));
    }
    uniform_step(t, &record.source, "t")
}

/// Refuses a motion frequency `frequency_hz` (named by `what`) that the record's sampling step
/// `dt` resolves with fewer than [`MIN_SAMPLES_PER_PERIOD`] samples per period: the fit would
/// be of an aliased motion (and a record of n samples would hold up to n·f·dt "cycles" to
/// estimate one by one).
pub fn check_frequency(source: &str, what: &str, frequency_hz: f64, dt: f64) -> Result<()> {
    let per_period = 1.0 / (frequency_hz * dt);
    if per_period.is_nan() || per_period < MIN_SAMPLES_PER_PERIOD {
        return Err(Error::Data(format!(
            "{source}: {what} {frequency_hz} Hz is beyond what the record resolves: its step \
             {dt} s gives {per_period:.3e} samples per period, fewer than the \
             {MIN_SAMPLES_PER_PERIOD} a fit needs (at most {:.6e} Hz; the Nyquist limit is \
             {:.6e} Hz)",
            1.0 / (MIN_SAMPLES_PER_PERIOD * dt),
            0.5 / dt
        )));
    }
    Ok(())
}

/// Stage 1: the motion on the samples (angle, rate), its complete cycles and a description.
fn read_motion(record: &ForcedRecord<'_>, opts: &ForcedOptions, dt: f64) -> Result<MotionData> {
    let t = record.t;
    match &record.motion {
        // The amplitude, frequency and phase were checked by `check_record`.
        Motion::Prescribed(p) => {
            let w = 2.0 * PI * p.frequency_hz;
            let angle = t
                .iter()
                .map(|&ti| p.amplitude * (w * ti + p.phase).sin())
                .collect();
            let rate = t
                .iter()
                .map(|&ti| p.amplitude * w * (w * ti + p.phase).cos())
                .collect();
            // Cycle k starts where ωt + φ = 2πk.
            let period = 1.0 / p.frequency_hz;
            let first = ((w * t[0] + p.phase) / (2.0 * PI) - 1e-9).ceil();
            let starts = cycle_starts(t, dt, (2.0 * PI * first - p.phase) / w, period);
            Ok(MotionData {
                kinematics: Kinematics { angle, rate },
                cycles: Cycles { starts, period },
                description: format!(
                    "prescribed {:.6} deg sin(2π·{:.6} Hz·t + {:.4} deg)",
                    p.amplitude.to_degrees(),
                    p.frequency_hz,
                    p.phase.to_degrees()
                ),
            })
        }
        Motion::Column { name, angle } => {
            let cycles = column_cycles(&record.source, name, t, dt, angle, opts.frequency_hz)?;
            check_frequency(
                &record.source,
                &format!("the frequency of the motion column '{name}'"),
                1.0 / cycles.period,
                dt,
            )?;
            Ok(MotionData {
                kinematics: Kinematics {
                    angle: angle.clone(),
                    rate: derivative(angle, dt),
                },
                cycles,
                description: format!("column '{name}', rate by 4th-order central differences"),
            })
        }
    }
}

/// Stage 2: the complete cycles to fit and the window they span.
fn select_cycles(
    record: &ForcedRecord<'_>,
    cycles: &Cycles,
    selection: CycleSelection,
    eps: f64,
) -> Result<CycleWindow> {
    let (t, period) = (record.t, cycles.period);
    let available = cycles.starts.len();
    if available == 0 {
        return Err(Error::Data(format!(
            "{}: the record ({:.6} s to {:.6} s) is shorter than one complete cycle of period \
             {period:.6} s",
            record.source,
            t[0],
            t[t.len() - 1]
        )));
    }
    let used = match selection {
        CycleSelection::Last => 1,
        CycleSelection::All => available,
        CycleSelection::LastN(n) if n <= available => n,
        CycleSelection::LastN(n) => {
            return Err(Error::Data(format!(
                "{}: {n} cycles asked for, but the record holds only {available} complete \
                 cycle(s)",
                record.source
            )));
        }
    };
    let first_used = available - used;
    let span = (
        cycles.starts[first_used],
        cycles.starts[available - 1] + period,
    );
    Ok(CycleWindow {
        available,
        used,
        first_used,
        span,
        samples: (
            t.partition_point(|&x| x < span.0 - eps),
            t.partition_point(|&x| x < span.1 - eps),
        ),
    })
}

impl RegressorScaling {
    /// Output scaling for the options' angle unit; with radians and a reference flow the rate
    /// is nondimensional (l/2V), otherwise dimensional (a note says so when a reference flow
    /// was given with degrees).
    fn new(opts: &ForcedOptions, omega: f64, notes: &mut Vec<String>) -> Self {
        let angle_scale = 1.0 / opts.units.radians();
        let k = opts.reference.map(|r| omega * r.length / (2.0 * r.speed));
        let (rate_scale, rate_factor, rate_unit, out_of_phase_unit) =
            match (opts.units, opts.reference) {
                (AngleUnit::Rad, Some(r)) => {
                    let hat = match opts.axis {
                        Axis::Pitch => "qc/2V",
                        Axis::Roll => "pb/2V",
                        Axis::Yaw => "rb/2V",
                    };
                    (
                        r.length / (2.0 * r.speed),
                        k.unwrap_or(omega),
                        format!("rad ({hat})"),
                        format!("1/rad of {hat} (nondimensional)"),
                    )
                }
                (u, r) => {
                    if r.is_some() {
                        notes.push(
                            "with derivatives in degrees the rate stays dimensional (deg/s); \
                             nondimensional rates are per radian: report in radians for them"
                                .to_string(),
                        );
                    }
                    (
                        angle_scale,
                        omega,
                        format!("{}/s", u.symbol()),
                        format!("s/{}", u.symbol()),
                    )
                }
            };
        RegressorScaling {
            angle_scale,
            rate_scale,
            rate_factor,
            reduced_frequency: k,
            rate_unit,
            out_of_phase_unit,
        }
    }

    /// In-phase and out-of-phase derivatives from a coefficient's fundamental (sin, cos
    /// components) rotated by the motion's phase lead δ and divided by its amplitude A.
    fn derivatives(&self, sin1: f64, cos1: f64, amplitude: f64, delta: f64) -> (f64, f64) {
        let i = sin1 * delta.cos() + cos1 * delta.sin();
        let q = -sin1 * delta.sin() + cos1 * delta.cos();
        (
            i / (amplitude * self.angle_scale),
            q / (amplitude * self.angle_scale * self.rate_factor),
        )
    }
}

impl<'a> WindowSpectrum<'a> {
    fn new(record: &'a ForcedRecord<'a>, kinematics: &'a Kinematics, omega: f64, eps: f64) -> Self {
        let prescribed_amplitude = match record.motion {
            Motion::Prescribed(p) => Some(p.amplitude),
            Motion::Column { .. } => None,
        };
        let mut series: Vec<&[f64]> = Vec::with_capacity(record.coefficients.len() + 1);
        if prescribed_amplitude.is_none() {
            series.push(&kinematics.angle);
        }
        series.extend(record.coefficients.iter().map(|(_, c)| *c));
        WindowSpectrum {
            source: &record.source,
            t: record.t,
            series,
            prescribed_amplitude,
            omega,
            eps,
        }
    }

    /// Fourier content over `[a, b]`, a whole number of periods inside the record.
    fn over(&self, a: f64, b: f64) -> Result<WindowFourier> {
        let mut f = fourier::<HARMONICS>(self.t, &self.series, a, b, self.omega, self.eps);
        match self.prescribed_amplitude {
            Some(amplitude) => Ok(WindowFourier {
                amplitude,
                phase_lead: 0.0,
                coefficients: f,
            }),
            None => {
                let m = f.remove(0);
                let amplitude = m.sin[0].hypot(m.cos[0]);
                if amplitude <= 0.0 {
                    return Err(Error::Data(format!(
                        "{}: the motion has zero amplitude",
                        self.source
                    )));
                }
                Ok(WindowFourier {
                    amplitude,
                    phase_lead: m.cos[0].atan2(m.sin[0]),
                    coefficients: f,
                })
            }
        }
    }
}

/// Per-cycle convergence: the Fourier estimate of every complete cycle, per coefficient
/// (cycles in parallel: they are independent).
fn per_cycle_estimates(
    spectrum: &WindowSpectrum<'_>,
    cycles: &Cycles,
    window: &CycleWindow,
    scaling: &RegressorScaling,
) -> Result<Vec<Vec<CycleEstimate>>> {
    let period = cycles.period;
    let results: Vec<Result<WindowFourier>> = cycles
        .starts
        .par_iter()
        .map(|&start| spectrum.over(start, start + period))
        .collect();
    let n_coefficients =
        spectrum.series.len() - usize::from(spectrum.prescribed_amplitude.is_none());
    let mut per_cycle = vec![Vec::with_capacity(window.available); n_coefficients];
    for (ci, (&start, res)) in cycles.starts.iter().zip(results).enumerate() {
        let wf = res?;
        for (j, f) in wf.coefficients.iter().enumerate() {
            let (ip, op) = scaling.derivatives(f.sin[0], f.cos[0], wf.amplitude, wf.phase_lead);
            per_cycle[j].push(CycleEstimate {
                cycle: ci + 1,
                t_start: start,
                t_end: start + period,
                c0: f.mean,
                in_phase: ip,
                out_of_phase: op,
                used: ci >= window.first_used,
            });
        }
    }
    Ok(per_cycle)
}

/// Fits one coefficient: least squares on `[1, angle, rate]` over the window's samples, the
/// Fourier derivatives and the harmonic content of the
/// window's Fourier `fitted.0` at index `fitted.1`. `derived` and `per_cycle` are left empty.
fn fit_coefficient(
    record: &ForcedRecord<'_>,
    kin: &Kinematics,
    window: &CycleWindow,
    scaling: &RegressorScaling,
    axis: Axis,
    (name, col): (&str, &[f64]),
    (fitted, j): (&WindowFourier, usize),
) -> Result<CoefficientFit> {
    let (i0, i1) = window.samples;
    let angle_u = |i: usize| kin.angle[i0 + i] * scaling.angle_scale;
    let rate_u = |i: usize| kin.rate[i0 + i] * scaling.rate_scale;
    let ls = AffineFit::<2>::fit(i1 - i0, |i| [angle_u(i), rate_u(i)], |i| col[i0 + i]).map_err(
        |e| match e {
            Error::Numerical(_) => Error::Data(format!(
                "{}: the motion has zero amplitude over the fitted cycles, so '{name}' cannot \
                 be regressed on angle and rate",
                record.source
            )),
            other => other,
        },
    )?;
    let f = &fitted.coefficients[j];
    let (fourier_in_phase, fourier_out_of_phase) =
        scaling.derivatives(f.sin[0], f.cos[0], fitted.amplitude, fitted.phase_lead);
    let (harmonic_amplitudes, higher_harmonic_ratio) = harmonic_content(f);
    Ok(CoefficientFit {
        c0: ls.intercept,
        in_phase: ls.slopes[0],
        out_of_phase: ls.slopes[1],
        in_phase_name: axis.in_phase_name(name),
        out_of_phase_name: axis.out_of_phase_name(name),
        stderr_in_phase: ls.stderr_slopes[0],
        stderr_out_of_phase: ls.stderr_slopes[1],
        r_squared: ls.r_squared,
        residual_rms: ls.residual_rms,
        fourier_in_phase,
        fourier_out_of_phase,
        harmonic_amplitudes,
        higher_harmonic_ratio,
        derived: BTreeMap::new(),
        per_cycle: Vec::new(),
    })
}

/// Harmonics: amplitudes of harmonics 1..=5 and √(Σₙ₌₂..₅ hₙ²)/h₁. A coefficient that does not
/// respond at all (constant column) has no harmonics: ratio 0. Harmonics without a
/// fundamental have no ratio (`None`, null in JSON; the fit itself stands, its first-harmonic
/// derivatives ≈ 0). Amplitudes at rounding level (1e-12 of the coefficient's size) count as
/// zero.
fn harmonic_content(f: &Fourier<HARMONICS>) -> (Vec<f64>, Option<f64>) {
    let amplitudes: Vec<f64> = (1..=HARMONICS).map(|h| f.amplitude(h)).collect();
    let higher: f64 = amplitudes[1..].iter().map(|h| h * h).sum::<f64>().sqrt();
    let tiny = 1e-12 * (f.mean.abs() + amplitudes.iter().sum::<f64>());
    let ratio = if amplitudes[0] > tiny {
        Some(higher / amplitudes[0])
    } else if higher <= tiny {
        Some(0.0)
    } else {
        None
    };
    (amplitudes, ratio)
}

/// The note of a coefficient whose response is dominated by harmonics above the first (ratio
/// beyond [`HIGHER_HARMONIC_NOTE_RATIO`], or no first harmonic at all): its first-harmonic
/// derivatives describe little of it.
fn harmonic_note(name: &str, fit: &CoefficientFit) -> Option<String> {
    let [h1, rest @ ..] = fit.harmonic_amplitudes.as_slice() else {
        return None;
    };
    let (strongest, amplitude) =
        rest.iter().enumerate().fold(
            (2, 0.0f64),
            |(k, a), (i, &h)| if h > a { (i + 2, h) } else { (k, a) },
        );
    let what = match fit.higher_harmonic_ratio {
        None => format!("has no first harmonic (amplitude {h1:.3e})"),
        Some(r) if r > HIGHER_HARMONIC_NOTE_RATIO => {
            format!(
                "has higher harmonics {:.0} % of its first ({h1:.3e})",
                100.0 * r
            )
        }
        Some(_) => return None,
    };
    Some(format!(
        "{name} {what}: its response is dominated by higher harmonics (harmonic {strongest} of          amplitude {amplitude:.3e}), so its in-phase and out-of-phase derivatives ({} = {:.3e}          ± {:.1e}, {} = {:.3e} ± {:.1e}) describe little of it",
        fit.in_phase_name,
        fit.in_phase,
        fit.stderr_in_phase,
        fit.out_of_phase_name,
        fit.out_of_phase,
        fit.stderr_out_of_phase
    ))
}

/// Values derived with α0 from the in-phase derivative: Cl_beta = Cl_phi / sin α0 (roll about
/// the body x axis at incidence α0) and Cn_beta = −Cn_psi / cos α0 (yaw about the body z axis:
/// β = −ψ cos α0). A note replaces a value whose factor is too small.
fn derived_values(
    name: &str,
    opts: &ForcedOptions,
    fit: &CoefficientFit,
    notes: &mut Vec<String>,
) -> BTreeMap<String, DerivedValue> {
    let mut derived = BTreeMap::new();
    let Some(a0) = opts.alpha0 else {
        return derived;
    };
    let (factor, trig) = match opts.axis {
        Axis::Roll => (a0.sin(), "sin"),
        Axis::Yaw => (-a0.cos(), "cos"),
        Axis::Pitch => return derived,
    };
    if factor.abs() > 1e-3 {
        derived.insert(
            format!("{name}_beta"),
            DerivedValue {
                value: fit.in_phase / factor,
                stderr: fit.stderr_in_phase / factor.abs(),
            },
        );
    } else {
        notes.push(format!(
            "{name}_beta not derived: the {trig} factor of alpha0 is {factor:.2e}, too small"
        ));
    }
    derived
}

/// Angle of the record's motion at every sample, rad (the column, or the prescribed sine).
pub fn motion_angle(record: &ForcedRecord<'_>) -> Vec<f64> {
    match &record.motion {
        Motion::Column { angle, .. } => angle.clone(),
        Motion::Prescribed(p) => {
            let w = 2.0 * PI * p.frequency_hz;
            record
                .t
                .iter()
                .map(|&ti| p.amplitude * (w * ti + p.phase).sin())
                .collect()
        }
    }
}

/// Start times of the complete cycles `first + k·period` inside the record.
fn cycle_starts(t: &[f64], dt: f64, first: f64, period: f64) -> Vec<f64> {
    let eps = TIME_EPS * dt;
    let t_end = t[t.len() - 1];
    let mut starts = Vec::new();
    let mut k = 0usize;
    loop {
        let s = first + k as f64 * period;
        if s + period > t_end + eps {
            break;
        }
        if s >= t[0] - eps {
            starts.push(s);
        }
        k += 1;
    }
    starts
}

/// Cycles of a measured motion: upward crossings of its mid-level (with hysteresis against
/// noise), a straight line through the crossing times gives the period and the phase origin.
fn column_cycles(
    src: &str,
    name: &str,
    t: &[f64],
    dt: f64,
    angle: &[f64],
    frequency_hz: Option<f64>,
) -> Result<Cycles> {
    let (lo, hi) = angle
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    let half = 0.5 * (hi - lo);
    if half <= 1e-12 * hi.abs().max(lo.abs()).max(1e-300) {
        return Err(Error::Data(format!(
            "{src}: the motion column '{name}' is constant (zero amplitude)"
        )));
    }
    let mid = 0.5 * (hi + lo);
    let band = 0.25 * half;
    let mut armed = false;
    let mut crossings = Vec::new();
    for i in 0..angle.len() {
        if angle[i] < mid - band {
            armed = true;
        } else if armed && i > 0 && angle[i] >= mid {
            let (a, b) = (angle[i - 1], angle[i]);
            let f = if b > a { (mid - a) / (b - a) } else { 0.0 };
            crossings.push(t[i - 1] + f * (t[i] - t[i - 1]));
            armed = false;
        }
    }
    let period = match frequency_hz {
        Some(f) => {
            let given = 1.0 / require_positive("oscillation frequency (Hz)", f)?;
            // A given frequency the record contradicts is the user's mistake, not a
            // non-periodic motion: say so with the measured value.
            if crossings.len() >= 3 {
                let measured = index_slope(&crossings);
                if (measured - given).abs() > 0.05 * measured {
                    return Err(Error::Data(format!(
                        "{src}: the given oscillation frequency {f} Hz contradicts the motion \
                         '{name}', which oscillates at {:.3} Hz (from {} upward crossings of \
                         its mid-level)",
                        1.0 / measured,
                        crossings.len()
                    )));
                }
            }
            given
        }
        None => {
            if crossings.len() < 2 {
                return Err(Error::Data(format!(
                    "{src}: the motion '{name}' completes fewer than one cycle (found {} upward \
                     crossing(s) of its mid-level); a fit needs at least one complete cycle",
                    crossings.len()
                )));
            }
            index_slope(&crossings)
        }
    };
    if crossings.is_empty() {
        return Err(Error::Data(format!(
            "{src}: the motion '{name}' never crosses its mid-level upward: not an oscillation"
        )));
    }
    // Phase origin: least-squares intercept of t_c = t_ref + k·T.
    let t_ref = crossings
        .iter()
        .enumerate()
        .map(|(k, &c)| c - k as f64 * period)
        .sum::<f64>()
        / crossings.len() as f64;
    for (k, &c) in crossings.iter().enumerate() {
        let dev = c - (t_ref + k as f64 * period);
        if dev.abs() > 0.05 * period {
            return Err(Error::Data(format!(
                "{src}: the motion '{name}' is not periodic: crossing {} at {c:.6} s is off the \
                 regular {period:.6} s spacing by {dev:.3e} s",
                k + 1
            )));
        }
    }
    let back = ((t_ref - t[0] + TIME_EPS * dt) / period).floor();
    Ok(Cycles {
        starts: cycle_starts(t, dt, t_ref - back * period, period),
        period,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cycle_selection_parses() {
        assert_eq!(
            "last".parse::<CycleSelection>().unwrap(),
            CycleSelection::Last
        );
        assert_eq!(
            "3".parse::<CycleSelection>().unwrap(),
            CycleSelection::LastN(3)
        );
        assert!("0".parse::<CycleSelection>().is_err());
        assert!("most".parse::<CycleSelection>().is_err());
    }
}
