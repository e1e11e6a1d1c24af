//! `dynstab dutch-roll`: the 2-DOF (β, r) Dutch-roll model of
//! [`crate::linear::dutch_roll`] under crosswind and lateral gusts.
//!
//! The disturbances are typed here ([`Crosswind`], [`LateralGust`], each with a `FromStr` for
//! the command's short forms) and turned into wind fields along body y for heading 0.

use std::fmt::Write as _;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::input::{AircraftInput, LoadedAircraft};
use super::modes::opt;
use super::{CommandOutput, LimitsRequest};
use crate::aircraft::Aircraft;
use crate::dynamics::turbulence::DrydenLateral;
use crate::dynamics::{
    CombinedWind, CrosswindPulse, CrosswindStep, OneMinusCosine, SineGust, WindField,
};
use crate::error::{Error, Result, ResultExt};
use crate::limits::Estimate;
use crate::linear::dutch_roll::{DutchRollMetrics, DutchRollModel, DutchRollResponse};
use crate::linear::{ModeName, analyse, linearize};
use crate::trim::TrimTarget;
use crate::validity::{REFUSED_ANGLE_DEG, SMALL_ANGLE_DEG, Warnings, require_finite};

/// Sample step of the Dryden gust generator, s (as for `dryden:` winds of `simulate`).
const DRYDEN_SAMPLE_STEP_S: f64 = 0.01;

/// A crosswind (east wind, positive from the west).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Crosswind {
    /// `step:SPEED[,START]`: `speed_m_s` from `start_s` on.
    Step {
        /// Wind speed, m/s.
        speed_m_s: f64,
        /// Onset, s.
        start_s: f64,
    },
    /// `pulse:SPEED,START,DURATION`: `speed_m_s` during `duration_s` from `start_s`.
    Pulse {
        /// Wind speed, m/s.
        speed_m_s: f64,
        /// Onset, s.
        start_s: f64,
        /// Duration, s (positive).
        duration_s: f64,
    },
}

/// A lateral gust (east component).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LateralGust {
    /// `sine:AMPLITUDE,FREQ_HZ[,START[,CYCLES]]`: v = A sin 2πf(t − START).
    Sine {
        /// Amplitude, m/s.
        amplitude_m_s: f64,
        /// Frequency, Hz (positive).
        frequency_hz: f64,
        /// Onset, s.
        start_s: f64,
        /// Number of cycles (positive); `None`: for ever.
        cycles: Option<f64>,
    },
    /// `1-cos:AMPLITUDE,DURATION[,START]`: the discrete gust (A/2)(1 − cos 2π(t − START)/T).
    OneMinusCosine {
        /// Peak, m/s.
        amplitude_m_s: f64,
        /// Gust length in time T, s (positive).
        duration_s: f64,
        /// Onset, s.
        start_s: f64,
    },
    /// `dryden:SIGMA,LENGTH[,SEED]`: Dryden lateral turbulence (MIL-F-8785C) at the trim airspeed.
    Dryden {
        /// Intensity σ, m/s (≥ 0).
        sigma_m_s: f64,
        /// Scale length L, m (positive).
        length_m: f64,
        /// Seed of the random sequence.
        seed: u64,
    },
}

/// Splits `FORM:V1,V2,...` into the form and its finite numbers.
fn split_spec<'a>(what: &str, spec: &'a str) -> Result<(&'a str, Vec<f64>)> {
    let (form, rest) = spec.split_once(':').unwrap_or((spec, ""));
    let values = rest
        .split(',')
        .filter(|s| !s.trim().is_empty())
        .map(|s| s.trim().parse::<f64>())
        .collect::<std::result::Result<Vec<f64>, _>>()
        .map_err(|_| Error::InvalidInput(format!("{what} '{spec}': values must be numbers")))?;
    if values.iter().any(|v| !v.is_finite()) {
        return Err(Error::InvalidInput(format!(
            "{what} '{spec}': values must be finite"
        )));
    }
    Ok((form, values))
}

fn positive(what: &str, spec: &str, name: &str, v: f64) -> Result<f64> {
    if v > 0.0 {
        Ok(v)
    } else {
        Err(Error::InvalidInput(format!(
            "{what} '{spec}': {name} must be positive, got {v}"
        )))
    }
}

fn arity(what: &str, spec: &str, expected: &str) -> Error {
    Error::InvalidInput(format!("{what} '{spec}': expected {expected}"))
}

impl FromStr for Crosswind {
    type Err = Error;

    fn from_str(spec: &str) -> Result<Crosswind> {
        let what = "crosswind";
        let (form, v) = split_spec(what, spec)?;
        // `simulate --wind` names, accepted here too: one grammar for both commands.
        let form = form.strip_prefix("crosswind-").unwrap_or(form);
        match (form, v.as_slice()) {
            ("step", &[speed_m_s]) => Ok(Crosswind::Step {
                speed_m_s,
                start_s: 0.0,
            }),
            ("step", &[speed_m_s, start_s]) => Ok(Crosswind::Step { speed_m_s, start_s }),
            ("step", _) => Err(arity(what, spec, "step:SPEED[,START] (m/s, s)")),
            ("pulse", &[speed_m_s, start_s, d]) => Ok(Crosswind::Pulse {
                speed_m_s,
                start_s,
                duration_s: positive(what, spec, "DURATION", d)?,
            }),
            ("pulse", _) => Err(arity(what, spec, "pulse:SPEED,START,DURATION (m/s, s, s)")),
            _ => Err(Error::InvalidInput(format!(
                "{what} '{spec}': unknown form '{form}' (crosswind: step, pulse)"
            ))),
        }
    }
}

impl FromStr for LateralGust {
    type Err = Error;

    fn from_str(spec: &str) -> Result<LateralGust> {
        let what = "gust";
        let (form, v) = split_spec(what, spec)?;
        // `simulate --wind` names, accepted here too.
        let form = if form == "sine-gust" { "sine" } else { form };
        let sine = |amplitude_m_s, f, start_s, cycles: Option<f64>| -> Result<LateralGust> {
            Ok(LateralGust::Sine {
                amplitude_m_s,
                frequency_hz: positive(what, spec, "FREQ_HZ", f)?,
                start_s,
                cycles: cycles
                    .map(|c| positive(what, spec, "CYCLES", c))
                    .transpose()?,
            })
        };
        let one_minus_cos = |amplitude_m_s, d, start_s| -> Result<LateralGust> {
            Ok(LateralGust::OneMinusCosine {
                amplitude_m_s,
                duration_s: positive(what, spec, "DURATION", d)?,
                start_s,
            })
        };
        let dryden = |sigma_m_s: f64, l, seed: f64| -> Result<LateralGust> {
            if sigma_m_s < 0.0 || seed < 0.0 || seed.fract() != 0.0 {
                return Err(Error::InvalidInput(format!(
                    "{what} '{spec}': SIGMA must be ≥ 0 and SEED a non-negative integer"
                )));
            }
            Ok(LateralGust::Dryden {
                sigma_m_s,
                length_m: positive(what, spec, "LENGTH", l)?,
                // Exact: SEED is a non-negative integer-valued f64 (checked above).
                seed: seed as u64,
            })
        };
        match (form, v.as_slice()) {
            ("sine", &[a, f]) => sine(a, f, 0.0, None),
            ("sine", &[a, f, s]) => sine(a, f, s, None),
            ("sine", &[a, f, s, c]) => sine(a, f, s, Some(c)),
            ("sine", _) => Err(arity(what, spec, "sine:AMPLITUDE,FREQ_HZ[,START[,CYCLES]]")),
            ("1-cos", &[a, d]) => one_minus_cos(a, d, 0.0),
            ("1-cos", &[a, d, s]) => one_minus_cos(a, d, s),
            ("1-cos", _) => Err(arity(
                what,
                spec,
                "1-cos:AMPLITUDE,DURATION[,START] (m/s, s, s)",
            )),
            ("dryden", &[s, l]) => dryden(s, l, 1.0),
            ("dryden", &[s, l, seed]) => dryden(s, l, seed),
            ("dryden", _) => Err(arity(
                what,
                spec,
                "dryden:SIGMA,LENGTH[,SEED] (m/s, m, integer)",
            )),
            _ => Err(Error::InvalidInput(format!(
                "{what} '{spec}': unknown form '{form}' (gust: sine, 1-cos, dryden)"
            ))),
        }
    }
}

impl Crosswind {
    /// Time after which the crosswind no longer changes, s.
    pub fn settled_after_s(&self) -> f64 {
        match *self {
            Crosswind::Step { start_s, .. } => start_s,
            Crosswind::Pulse {
                start_s,
                duration_s,
                ..
            } => start_s + duration_s,
        }
    }

    /// The wind field (east wind for heading 0).
    pub fn wind(&self) -> Box<dyn WindField> {
        match *self {
            Crosswind::Step { speed_m_s, start_s } => Box::new(CrosswindStep {
                speed: speed_m_s,
                start: start_s,
            }),
            Crosswind::Pulse {
                speed_m_s,
                start_s,
                duration_s,
            } => Box::new(CrosswindPulse {
                speed: speed_m_s,
                start: start_s,
                duration: duration_s,
            }),
        }
    }
}

impl LateralGust {
    /// Time after which the gust no longer changes, s (infinite for an endless sine and for
    /// turbulence).
    pub fn settled_after_s(&self) -> f64 {
        match *self {
            LateralGust::Sine {
                frequency_hz,
                start_s,
                cycles,
                ..
            } => cycles.map_or(f64::INFINITY, |c| start_s + c / frequency_hz),
            LateralGust::OneMinusCosine {
                duration_s,
                start_s,
                ..
            } => start_s + duration_s,
            LateralGust::Dryden { .. } => f64::INFINITY,
        }
    }

    /// The wind field; turbulence is generated for airspeed `speed_m_s`.
    pub fn wind(&self, speed_m_s: f64) -> Result<Box<dyn WindField>> {
        Ok(match *self {
            LateralGust::Sine {
                amplitude_m_s,
                frequency_hz,
                start_s,
                cycles,
            } => Box::new(SineGust {
                amplitude: amplitude_m_s,
                frequency_hz,
                start: start_s,
                cycles,
            }),
            LateralGust::OneMinusCosine {
                amplitude_m_s,
                duration_s,
                start_s,
            } => Box::new(OneMinusCosine {
                amplitude: amplitude_m_s,
                duration: duration_s,
                start: start_s,
            }),
            LateralGust::Dryden {
                sigma_m_s,
                length_m,
                seed,
            } => Box::new(DrydenLateral::new(
                sigma_m_s,
                length_m,
                speed_m_s,
                seed,
                DRYDEN_SAMPLE_STEP_S,
            )?),
        })
    }
}

/// The run: disturbances, rudder and time grid.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DutchRollOptions {
    /// Crosswinds, summed.
    pub crosswinds: Vec<Crosswind>,
    /// Lateral gusts, summed with the crosswinds.
    pub gusts: Vec<LateralGust>,
    /// Constant rudder deflection from t = 0, rad.
    pub rudder_rad: f64,
    /// Duration, s.
    pub duration_s: f64,
    /// Integration step, s.
    pub dt_s: f64,
}

impl DutchRollOptions {
    /// What the run will need (steps and the Dryden gusts' stored samples), to check against
    /// the caps before it starts (`limits`).
    pub fn estimate(&self) -> Estimate {
        let dryden_gusts = self
            .gusts
            .iter()
            .filter(|g| matches!(g, LateralGust::Dryden { .. }))
            .count();
        // One sample per DRYDEN_SAMPLE_STEP_S over the run and its end points, as
        // `DrydenLateral::stored_samples` counts them.
        let per_gust = self.duration_s / DRYDEN_SAMPLE_STEP_S + 2.0;
        Estimate::dutch_roll(self.duration_s, self.dt_s, dryden_gusts as f64 * per_gust)
    }
}

/// The Dutch-roll document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DutchRollReport {
    /// Aircraft name.
    pub aircraft: String,
    /// The 2-DOF model.
    pub model: DutchRollModel,
    /// Peaks, settling time and log-decrement damping of the response.
    pub metrics: DutchRollMetrics,
    /// Units of the document.
    pub units: &'static str,
    /// The Dutch-roll mode of the full linear model (all lateral states, roll included) at the
    /// same trim, for comparison with the 2-DOF model's (which leaves roll out).
    pub full_model: FullModelDutchRoll,
    /// Validity warnings (docs/validity.md); left out of the JSON when there are none.
    #[serde(skip_serializing_if = "Warnings::is_empty")]
    pub warnings: Warnings,
}

/// The Dutch-roll mode of the full linear model (`None` when it has no oscillatory Dutch roll).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FullModelDutchRoll {
    /// Natural frequency, rad/s.
    pub natural_frequency_rad_s: Option<f64>,
    /// Damping ratio.
    pub damping_ratio: Option<f64>,
}

/// Relative difference of the 2-DOF and the full model's ζ or ωn beyond which the document
/// warns that the 2-DOF figures do not describe the aircraft (20 %: the approximation's usual
/// error on a conventional aircraft is a few per cent; Etkin & Reid §6.5 on its limits).
pub const TWO_DOF_DISAGREEMENT: f64 = 0.2;

/// The document with the time history it summarises.
#[derive(Debug, Clone, PartialEq)]
pub struct DutchRollRun {
    /// The document.
    pub report: DutchRollReport,
    /// β, β_air, r and β_g against time.
    pub response: DutchRollResponse,
}

/// The options of `dynstab dutch-roll`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct DutchRollRequest {
    /// The aircraft and its condition.
    #[serde(flatten)]
    pub aircraft: AircraftInput,
    /// Crosswinds (east wind, m/s), summed: `step:SPEED[,START]` or
    /// `pulse:SPEED,START,DURATION` ([`Crosswind`]).
    pub crosswind: Vec<String>,
    /// Lateral gusts: `sine:AMPLITUDE,FREQ_HZ[,START[,CYCLES]]`,
    /// `1-cos:AMPLITUDE,DURATION[,START]` or `dryden:SIGMA,LENGTH[,SEED]` ([`LateralGust`]).
    pub gust: Vec<String>,
    /// Constant rudder deflection from t = 0, degrees.
    pub rudder_deg: f64,
    /// Duration, s.
    pub duration: f64,
    /// Integration step, s.
    pub dt: f64,
    /// Caps on the run.
    #[serde(flatten)]
    pub limits: LimitsRequest,
}

impl Default for DutchRollRequest {
    fn default() -> Self {
        DutchRollRequest {
            aircraft: AircraftInput::default(),
            crosswind: Vec::new(),
            gust: Vec::new(),
            rudder_deg: 0.0,
            duration: 30.0,
            dt: 0.005,
            limits: LimitsRequest::default(),
        }
    }
}

impl DutchRollRequest {
    /// The run's disturbances, rudder and time grid, parsed from the request.
    pub fn options(&self) -> Result<DutchRollOptions> {
        Ok(DutchRollOptions {
            crosswinds: self
                .crosswind
                .iter()
                .map(|s| s.parse())
                .collect::<Result<_>>()?,
            gusts: self.gust.iter().map(|s| s.parse()).collect::<Result<_>>()?,
            rudder_rad: self.rudder_deg.to_radians(),
            duration_s: self.duration,
            dt_s: self.dt,
        })
    }
}

/// Runs `dynstab dutch-roll`.
pub fn run(request: &DutchRollRequest) -> Result<DutchRollOutcome> {
    let options = request.options()?;
    request.limits.check(&options.estimate())?;
    let loaded = request.aircraft.load_within(&request.limits)?;
    let run = dutch_roll_report(&loaded.aircraft, &options)
        .context_with(|| format!("linearizing '{}'", loaded.aircraft.name))?;
    Ok(DutchRollOutcome { loaded, run })
}

/// The Dutch-roll run and the aircraft it is of.
#[derive(Debug, Clone, PartialEq)]
pub struct DutchRollOutcome {
    /// The aircraft as flown.
    pub loaded: LoadedAircraft,
    /// The document and its time history.
    pub run: DutchRollRun,
}

impl DutchRollOutcome {
    /// Plots of β, β_air, r and β_g against time.
    pub fn figure(&self) -> crate::report::figure::Figure {
        crate::report::figures::dutch_roll(&self.loaded.aircraft.name, &self.run.response)
    }
}

impl CommandOutput for DutchRollOutcome {
    fn json(&self) -> Result<serde_json::Value> {
        super::json_value(&self.run.report)
    }

    /// The 2-DOF model's ωn and ζ, the response's peaks, the full linear model's Dutch roll,
    /// the settling time and the log-decrement damping.
    fn text(&self) -> String {
        dutch_roll_text(&self.loaded.aircraft.name, &self.run.report)
    }

    fn notes(&self) -> Vec<String> {
        self.loaded.notes.clone()
    }

    fn warnings(&self) -> Vec<String> {
        self.run.report.warnings.as_slice().to_vec()
    }
}

/// The summary of a Dutch-roll document of the aircraft `name` (writing to a String cannot
/// fail: the `fmt::Result`s are always Ok).
fn dutch_roll_text(name: &str, report: &DutchRollReport) -> String {
    let (model, metrics) = (&report.model, &report.metrics);
    let mut o = String::new();
    let _ = writeln!(
        o,
        "{name}: 2-DOF Dutch roll (β, r), U0 = {:.2} m/s",
        model.u0
    );
    let _ = writeln!(
        o,
        "model: ωn = {} rad/s, ζ = {}",
        opt(model.natural_frequency_rad_s, 4),
        opt(model.damping_ratio, 4)
    );
    let _ = writeln!(
        o,
        "peak sideslip |β_air| = {:.4}° at t = {:.2} s",
        metrics.peak_sideslip_rad.to_degrees(),
        metrics.peak_sideslip_time_s
    );
    let _ = writeln!(
        o,
        "peak yaw rate |r| = {:.4}°/s",
        metrics.peak_yaw_rate_rad_s.to_degrees()
    );
    let full = &report.full_model;
    let _ = writeln!(
        o,
        "full linear model (roll included): ωn = {} rad/s, ζ = {}",
        opt(full.natural_frequency_rad_s, 4),
        opt(full.damping_ratio, 4)
    );
    let _ = writeln!(
        o,
        "settling time (β_air within 5 % of its largest deviation from the steady value) = {} s",
        opt(metrics.settling_time_s, 4)
    );
    let _ = writeln!(
        o,
        "damping from logarithmic decrement (about the steady value) = {}",
        opt(metrics.log_decrement_damping, 4)
    );
    o
}

/// Trims `aircraft` level, builds the 2-DOF Dutch-roll model from the lateral linearization
/// and simulates it under the disturbances of `options`.
pub fn dutch_roll_report(aircraft: &Aircraft, options: &DutchRollOptions) -> Result<DutchRollRun> {
    let lin = linearize(aircraft, &TrimTarget::level(aircraft))?;
    let model = DutchRollModel::from_linearization(&lin);
    let full = analyse(&lin)?;
    let full_dr = full.mode(ModeName::DutchRoll);
    let full_model = FullModelDutchRoll {
        natural_frequency_rad_s: full_dr.and_then(|m| m.natural_frequency_rad_s),
        damping_ratio: full_dr.and_then(|m| m.damping_ratio),
    };
    let mut wind = CombinedWind::default();
    let mut settled = 0.0f64;
    for c in &options.crosswinds {
        wind.parts.push(c.wind());
        settled = settled.max(c.settled_after_s());
    }
    for g in &options.gusts {
        wind.parts.push(g.wind(lin.reference.speed)?);
        settled = settled.max(g.settled_after_s());
    }
    let response = model.simulate(&wind, options.rudder_rad, options.duration_s, options.dt_s)?;
    // The response settles to the steady sideslip of the held rudder and, when the disturbance
    // ends on a constant (a step), of its final value; an endless gust is measured about the
    // rudder's offset alone.
    let beta_g_end = if settled.is_finite() {
        response.beta_g.last().copied().unwrap_or(0.0)
    } else {
        0.0
    };
    let steady = model
        .steady_sideslip_air(options.rudder_rad, beta_g_end)
        .or_else(|| response.beta_air.last().copied())
        .unwrap_or(0.0);
    let metrics = response.metrics(settled, steady);
    let peak_beta = response.beta.iter().fold(0.0f64, |m, b| m.max(b.abs()));
    let peak = peak_beta.max(metrics.peak_sideslip_rad);
    if peak > REFUSED_ANGLE_DEG.to_radians() {
        return Err(Error::Physics(format!(
            "the 2-DOF Dutch-roll model's sideslip reaches {:.1}°: a small-β model means nothing \
             there (refused beyond {REFUSED_ANGLE_DEG}°); reduce the rudder or the disturbance",
            peak.to_degrees()
        )));
    }
    let t = &lin.trim;
    let mut warnings = aircraft.condition_warnings(
        "Dutch roll (trim)",
        t.alpha,
        0.0,
        t.speed,
        t.altitude,
        [0.0; 3],
    );
    if peak > SMALL_ANGLE_DEG.to_radians() {
        warnings.push(format!(
            "the sideslip reaches {:.1}°, beyond the {SMALL_ANGLE_DEG}° of the 2-DOF model's \
             small-β assumption",
            peak.to_degrees()
        ));
    }
    for (what, two_dof, full) in [
        (
            "damping ratio ζ",
            model.damping_ratio,
            full_model.damping_ratio,
        ),
        (
            "natural frequency ωn",
            model.natural_frequency_rad_s,
            full_model.natural_frequency_rad_s,
        ),
    ] {
        if let (Some(a), Some(b)) = (two_dof, full)
            && (a - b).abs() > TWO_DOF_DISAGREEMENT * b.abs()
        {
            warnings.push(format!(
                "the 2-DOF {what} {a:.4} differs from the full linear model's {b:.4} by \
                 {:+.0} %: roll coupling matters for this aircraft, so the 2-DOF figures do \
                 not describe its Dutch roll (use `dynstab modes`)",
                100.0 * (a - b) / b
            ));
        }
    }
    let report = DutchRollReport {
        aircraft: aircraft.name.clone(),
        model,
        metrics,
        units: "rad, rad/s, s; model: states (beta rad, r rad/s), a = [[1/s, 1], [1/s^2, 1/s]], \
                b_rudder per rad of rudder and b_disturbance per rad of beta_g = [1/s, 1/s^2]",
        full_model,
        warnings,
    };
    require_finite(&format!("Dutch roll of {}", aircraft.name), &report)?;
    Ok(DutchRollRun { report, response })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_short_forms_parse_to_their_fields_and_bad_ones_are_refused() {
        assert_eq!(
            "step:-5,1".parse::<Crosswind>().unwrap(),
            Crosswind::Step {
                speed_m_s: -5.0,
                start_s: 1.0
            }
        );
        let g: LateralGust = "sine:2,0.5,1,2".parse().unwrap();
        assert_eq!(g.settled_after_s(), 1.0 + 2.0 / 0.5);
        assert_eq!(
            "dryden:1.5,533"
                .parse::<LateralGust>()
                .unwrap()
                .settled_after_s(),
            f64::INFINITY
        );
        // The `simulate --wind` names are the same gusts.
        assert_eq!(
            "crosswind-step:-5,1".parse::<Crosswind>().unwrap(),
            "step:-5,1".parse::<Crosswind>().unwrap()
        );
        assert_eq!(
            "sine-gust:2,0.5,1,2".parse::<LateralGust>().unwrap(),
            "sine:2,0.5,1,2".parse::<LateralGust>().unwrap()
        );
        let e = "gusty:1".parse::<LateralGust>().unwrap_err().to_string();
        assert!(e.contains("unknown form 'gusty'"), "{e}");
        assert!("pulse:5,1,0".parse::<Crosswind>().is_err());
        assert!("dryden:1,100,1.5".parse::<LateralGust>().is_err());
        assert!("1-cos:3".parse::<LateralGust>().is_err());
    }

    #[test]
    fn a_steady_crosswind_ends_at_zero_sideslip_and_the_rudder_alone_at_the_static_value() {
        let ac = Aircraft::load_named_or_file("navion").unwrap();
        let options = DutchRollOptions {
            crosswinds: vec![Crosswind::Step {
                speed_m_s: 5.0,
                start_s: 1.0,
            }],
            duration_s: 60.0,
            dt_s: 0.01,
            ..DutchRollOptions::default()
        };
        let run = dutch_roll_report(&ac, &options).unwrap();
        // Weathercock stability: the aircraft turns into the wind until β_air = 0 again.
        let last = *run.response.beta_air.last().unwrap();
        assert!(
            last.abs() < 1e-3 * run.report.metrics.peak_sideslip_rad,
            "{last}"
        );
        // The model's ωn is the modulus of its eigenvalue.
        let (re, im) = run.report.model.eigenvalue();
        let wn = run.report.model.natural_frequency_rad_s.unwrap();
        assert!((wn - re.hypot(im)).abs() < 1e-12 * wn);
        // Rudder alone, calm air: steady state x = −A⁻¹ b δr.
        let rudder = 0.02;
        let run = dutch_roll_report(
            &ac,
            &DutchRollOptions {
                rudder_rad: rudder,
                duration_s: 60.0,
                dt_s: 0.01,
                ..DutchRollOptions::default()
            },
        )
        .unwrap();
        let m = &run.report.model;
        let det = m.a[0][0] * m.a[1][1] - m.a[0][1] * m.a[1][0];
        let beta_ss = -(m.a[1][1] * m.b_rudder[0] - m.a[0][1] * m.b_rudder[1]) / det * rudder;
        let beta_end = *run.response.beta.last().unwrap();
        assert!(
            (beta_end - beta_ss).abs() < 1e-4 * beta_ss.abs(),
            "{beta_end} vs {beta_ss}"
        );
    }

    #[test]
    fn the_summary_prints_the_documents_model_and_peaks() {
        let request: DutchRollRequest = crate::commands::parse_request(
            r#"{"aircraft": "navion", "crosswind": ["step:5,1"], "duration": 10, "dt": 0.01}"#,
        )
        .unwrap();
        let outcome = run(&request).unwrap();
        let (text, json) = (outcome.text(), outcome.json().unwrap());
        let u0 = json["model"]["u0_m_s"].as_f64().unwrap();
        assert!(
            text.starts_with(&format!(
                "{}: 2-DOF Dutch roll (β, r), U0 = {u0:.2} m/s\n",
                json["aircraft"].as_str().unwrap()
            )),
            "{text}"
        );
        let wn = json["model"]["natural_frequency_rad_s"].as_f64().unwrap();
        assert!(
            text.contains(&format!("model: ωn = {wn:.4} rad/s")),
            "{text}"
        );
        let peak = json["metrics"]["peak_sideslip_rad"].as_f64().unwrap();
        assert!(peak > 0.0);
        assert!(
            text.contains(&format!("|β_air| = {:.4}°", peak.to_degrees())),
            "{text}"
        );
        assert_eq!(text.lines().count(), 7);
    }
}
