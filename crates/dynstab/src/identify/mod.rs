//! Flight-test system identification: stability and control derivatives from measured flight
//! records (docs/identify.md), and the inputs that make a record informative.
//!
//! The methods are those of Klein & Morelli, *Aircraft System Identification* (AIAA 2006),
//! Jategaonkar, *Flight Vehicle System Identification* (AIAA, 2nd ed. 2015) and Maine & Iliff,
//! NASA RP-1168 (1986):
//! - [`output_error`]: the 6-DOF model flown with the measured inputs, its parameters adjusted
//!   by Gauss–Newton / Levenberg–Marquardt until its outputs match the measured ones, the
//!   measurement noise covariance estimated by relaxation; Cramér–Rao bounds.
//! - [`equation_error`]: force and moment coefficients from the measured accelerations, fitted
//!   by ordinary least squares; standard errors corrected for coloured residuals (Morelli 1999).
//! - [`frequency`]: the same regression on finite Fourier transforms over a band (Morelli's
//!   frequency-domain equation error), insensitive to biases and low-frequency drift.
//! - [`compatibility`]: flight-path reconstruction, estimating sensor biases and scale factors
//!   from the kinematic equations (Klein & Morelli ch. 10).
//! - [`multisine`]: orthogonal phase-optimised multisine inputs (Morelli 2003).
//!
//! Every method reads a [`FlightRecord`] and the aircraft's a-priori [`LinearDerivatives`]
//! (start values and the values of fixed parameters) through a [`ModelStructure`], and gives an
//! [`Identification`].

pub mod coefficients;
pub mod compatibility;
pub mod equation_error;
pub mod frequency;
pub mod multisine;
pub mod output_error;
pub mod statistics;

use serde::{Deserialize, Serialize};

use crate::aero::LinearDerivatives;
use crate::dynamics::measurement::specific_force;
use crate::dynamics::{RigidBody, Sample};
use crate::error::{Error, Result};

/// The record's channels, in the order of the flight-record CSV (docs/identify.md): SI units,
/// radians, body axes at the CG. `thrust` (N) and `altitude` (m) are optional.
pub const CHANNELS: [&str; 16] = [
    "t", "airspeed", "alpha", "beta", "p", "q", "r", "phi", "theta", "psi", "ax", "ay", "az",
    "elevator", "aileron", "rudder",
];

/// The optional channels.
pub const OPTIONAL_CHANNELS: [&str; 2] = ["thrust", "altitude"];

/// The unit of a channel of [`CHANNELS`] or [`OPTIONAL_CHANNELS`].
pub fn channel_unit(name: &str) -> &'static str {
    match name {
        "t" => "s",
        "airspeed" => "m/s",
        "alpha" | "beta" | "phi" | "theta" | "psi" | "elevator" | "aileron" | "rudder" => "rad",
        "p" | "q" | "r" => "rad/s",
        "ax" | "ay" | "az" => "m/s^2",
        "thrust" => "N",
        "altitude" => "m",
        _ => "",
    }
}

/// A measured (or simulated) flight record at the CG: SI units, radians, body axes (x forward,
/// y right, z down). `ax, ay, az` are the specific force (aerodynamic + thrust force over mass,
/// what accelerometers at the CG read: about (0, 0, −g) in level flight); α and β are at the CG.
/// Control deflections follow the aircraft file's signs (δe trailing edge down, δa right
/// aileron trailing edge down, δr trailing edge left).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct FlightRecord {
    /// Where the record came from (a file's path, or `columns` for one given in memory), for
    /// messages.
    pub source: String,
    /// Time, s: strictly increasing at a constant interval.
    pub t: Vec<f64>,
    /// True airspeed, m/s.
    pub airspeed: Vec<f64>,
    /// Angle of attack, rad.
    pub alpha: Vec<f64>,
    /// Sideslip, rad.
    pub beta: Vec<f64>,
    /// Body roll rate, rad/s.
    pub p: Vec<f64>,
    /// Body pitch rate, rad/s.
    pub q: Vec<f64>,
    /// Body yaw rate, rad/s.
    pub r: Vec<f64>,
    /// Bank angle, rad.
    pub phi: Vec<f64>,
    /// Pitch angle, rad.
    pub theta: Vec<f64>,
    /// Heading, rad.
    pub psi: Vec<f64>,
    /// Specific force along body x, m/s².
    pub ax: Vec<f64>,
    /// Specific force along body y, m/s².
    pub ay: Vec<f64>,
    /// Specific force along body z, m/s² (about −g in level flight).
    pub az: Vec<f64>,
    /// Elevator, rad.
    pub elevator: Vec<f64>,
    /// Aileron, rad.
    pub aileron: Vec<f64>,
    /// Rudder, rad.
    pub rudder: Vec<f64>,
    /// Thrust along body x, N (absent: the aircraft's trim thrust, held).
    pub thrust: Option<Vec<f64>>,
    /// Geometric altitude, m (absent: the aircraft's condition).
    pub altitude: Option<Vec<f64>>,
}

/// Fewest samples a record may have.
pub const MIN_SAMPLES: usize = 20;

/// Largest departure of one time step from the record's mean step, as a fraction of it, that
/// still counts as a regular record (a logger's clock jitter; a dropped sample is 100 %).
pub const MAX_STEP_IRREGULARITY: f64 = 0.01;

impl FlightRecord {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether the record has no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The mean sample interval, s (the record must be valid: [`FlightRecord::validate`]).
    pub fn dt(&self) -> f64 {
        let n = self.t.len();
        if n < 2 {
            return 0.0;
        }
        (self.t[n - 1] - self.t[0]) / (n - 1) as f64
    }

    /// Duration, s.
    pub fn duration(&self) -> f64 {
        match (self.t.first(), self.t.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    /// A channel by its name in [`CHANNELS`] or [`OPTIONAL_CHANNELS`] (`None` for an absent
    /// optional channel or an unknown name).
    pub fn channel(&self, name: &str) -> Option<&[f64]> {
        Some(match name {
            "t" => &self.t,
            "airspeed" => &self.airspeed,
            "alpha" => &self.alpha,
            "beta" => &self.beta,
            "p" => &self.p,
            "q" => &self.q,
            "r" => &self.r,
            "phi" => &self.phi,
            "theta" => &self.theta,
            "psi" => &self.psi,
            "ax" => &self.ax,
            "ay" => &self.ay,
            "az" => &self.az,
            "elevator" => &self.elevator,
            "aileron" => &self.aileron,
            "rudder" => &self.rudder,
            "thrust" => return self.thrust.as_deref(),
            "altitude" => return self.altitude.as_deref(),
            _ => return None,
        })
    }

    /// Mutable access to a channel (optional ones must be present).
    pub fn channel_mut(&mut self, name: &str) -> Option<&mut Vec<f64>> {
        Some(match name {
            "t" => &mut self.t,
            "airspeed" => &mut self.airspeed,
            "alpha" => &mut self.alpha,
            "beta" => &mut self.beta,
            "p" => &mut self.p,
            "q" => &mut self.q,
            "r" => &mut self.r,
            "phi" => &mut self.phi,
            "theta" => &mut self.theta,
            "psi" => &mut self.psi,
            "ax" => &mut self.ax,
            "ay" => &mut self.ay,
            "az" => &mut self.az,
            "elevator" => &mut self.elevator,
            "aileron" => &mut self.aileron,
            "rudder" => &mut self.rudder,
            "thrust" => return self.thrust.as_mut(),
            "altitude" => return self.altitude.as_mut(),
            _ => return None,
        })
    }

    /// Checks what every method relies on: all channels as long as `t`, at least
    /// [`MIN_SAMPLES`], every value finite, time strictly increasing at a constant interval
    /// (within [`MAX_STEP_IRREGULARITY`]), airspeed positive. Errors name the record, the
    /// channel and the sample (row 2 is the first sample under a CSV header).
    pub fn validate(&self) -> Result<()> {
        let n = self.t.len();
        let bad = |row: Option<usize>, field: &str, message: String| {
            Error::parse(&self.source, row.map(|i| i + 2), Some(field), message)
        };
        if n < MIN_SAMPLES {
            return Err(bad(
                None,
                "t",
                format!("{n} samples: a record needs at least {MIN_SAMPLES}"),
            ));
        }
        for name in CHANNELS.iter().chain(&OPTIONAL_CHANNELS) {
            let Some(values) = self.channel(name) else {
                continue;
            };
            if values.len() != n {
                return Err(bad(
                    None,
                    name,
                    format!("{} samples where t has {n}", values.len()),
                ));
            }
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                return Err(bad(
                    Some(i),
                    name,
                    format!(
                        "sample {} at t = {} is {} (remove or fill the gap: every method \
                         needs every sample)",
                        i + 1,
                        self.t.get(i).map_or("?".into(), |t| format!("{t}")),
                        values[i]
                    ),
                ));
            }
        }
        if let Some(i) = (1..n).find(|&i| self.t[i] <= self.t[i - 1]) {
            return Err(bad(
                Some(i),
                "t",
                format!(
                    "time does not increase: {} after {} (sort the record, drop repeats)",
                    self.t[i],
                    self.t[i - 1]
                ),
            ));
        }
        let dt = self.dt();
        if let Some(i) =
            (1..n).find(|&i| ((self.t[i] - self.t[i - 1]) - dt).abs() > MAX_STEP_IRREGULARITY * dt)
        {
            return Err(bad(
                Some(i),
                "t",
                format!(
                    "irregular sampling: step {:.6} s from t = {} where the record's mean step \
                     is {dt:.6} s (resample the record to a constant interval)",
                    self.t[i] - self.t[i - 1],
                    self.t[i - 1]
                ),
            ));
        }
        if let Some(i) = self.airspeed.iter().position(|&v| v <= 0.0) {
            return Err(bad(
                Some(i),
                "airspeed",
                format!("airspeed {} m/s: it must be positive", self.airspeed[i]),
            ));
        }
        Ok(())
    }

    /// The record ideal sensors at the CG would give of a simulated flight (no noise, no
    /// biases): air data, rates and attitude of the samples, the specific force of
    /// [`specific_force`], the controls and the thrust.
    pub fn from_samples<M: crate::aero::AeroModel>(
        body: &RigidBody<M>,
        samples: &[Sample],
    ) -> FlightRecord {
        let col = |f: &dyn Fn(&Sample) -> f64| samples.iter().map(f).collect::<Vec<f64>>();
        let forces: Vec<[f64; 3]> = samples.iter().map(|s| specific_force(body, s)).collect();
        FlightRecord {
            source: "simulation".into(),
            t: col(&|s| s.t),
            airspeed: col(&|s| s.air.airspeed),
            alpha: col(&|s| s.air.alpha),
            beta: col(&|s| s.air.beta),
            p: col(&|s| s.state.p),
            q: col(&|s| s.state.q),
            r: col(&|s| s.state.r),
            phi: col(&|s| s.state.phi),
            theta: col(&|s| s.state.theta),
            psi: col(&|s| s.state.psi),
            ax: forces.iter().map(|f| f[0]).collect(),
            ay: forces.iter().map(|f| f[1]).collect(),
            az: forces.iter().map(|f| f[2]).collect(),
            elevator: col(&|s| s.controls.elevator),
            aileron: col(&|s| s.controls.aileron),
            rudder: col(&|s| s.controls.rudder),
            thrust: Some(col(&|s| s.thrust)),
            altitude: Some(col(&|s| s.state.altitude)),
        }
    }
}

/// Which equations a method identifies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Axes {
    /// CL, CD, Cm (outputs V, α, q, θ, ax, az).
    Longitudinal,
    /// CY, Cl, Cn (outputs β, p, r, φ, ay).
    Lateral,
    /// Both.
    #[default]
    Both,
}

impl Axes {
    /// Whether the longitudinal equations are included.
    pub fn longitudinal(self) -> bool {
        matches!(self, Axes::Longitudinal | Axes::Both)
    }

    /// Whether the lateral-directional equations are included.
    pub fn lateral(self) -> bool {
        matches!(self, Axes::Lateral | Axes::Both)
    }
}

/// The longitudinal derivatives identified by default: CL_u, CD_u, Cm_u (little speed change
/// in a short manoeuvre), the α̇ terms (not separable from q with q ≈ α̇ in short-period
/// motion) and CD_de are held at their a-priori values unless freed.
pub const DEFAULT_LONGITUDINAL: [&str; 10] = [
    "CL0", "CL_alpha", "CL_q", "CL_de", "CD0", "CD_alpha", "Cm0", "Cm_alpha", "Cm_q", "Cm_de",
];

/// The lateral-directional derivatives identified by default.
pub const DEFAULT_LATERAL: [&str; 15] = [
    "CY_beta", "CY_p", "CY_r", "CY_da", "CY_dr", "Cl_beta", "Cl_p", "Cl_r", "Cl_da", "Cl_dr",
    "Cn_beta", "Cn_p", "Cn_r", "Cn_da", "Cn_dr",
];

/// The coefficient a derivative belongs to: `CL`, `CD`, `Cm`, `CY`, `Cl` or `Cn` (its name's
/// prefix), `None` for a name that is not a derivative.
pub fn coefficient_of(name: &str) -> Option<&'static str> {
    let prefix = name.split('_').next()?;
    let prefix = match prefix {
        "CL0" => "CL",
        "CD0" => "CD",
        "Cm0" => "Cm",
        p => p,
    };
    ["CL", "CD", "Cm", "CY", "Cl", "Cn"]
        .into_iter()
        .find(|c| *c == prefix)
        .filter(|_| {
            crate::aero::derivatives::DERIVATIVE_NAMES.contains(&name)
                || crate::aero::derivatives::BETADOT_NAMES.contains(&name)
        })
}

/// What is identified: the a-priori model (start values, and the values of every fixed
/// derivative) and the names of the free derivatives.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelStructure {
    /// The a-priori derivatives (the aircraft file's `[aero]`, with `--fix` applied).
    pub a_priori: LinearDerivatives,
    /// The free derivatives, `[aero]` keys, each once.
    pub free: Vec<String>,
    /// Which equations.
    pub axes: Axes,
}

impl ModelStructure {
    /// The default structure for `axes`: [`DEFAULT_LONGITUDINAL`] and/or [`DEFAULT_LATERAL`].
    pub fn default_for(a_priori: LinearDerivatives, axes: Axes) -> ModelStructure {
        let mut free: Vec<String> = Vec::new();
        if axes.longitudinal() {
            free.extend(DEFAULT_LONGITUDINAL.iter().map(|s| s.to_string()));
        }
        if axes.lateral() {
            free.extend(DEFAULT_LATERAL.iter().map(|s| s.to_string()));
        }
        ModelStructure {
            a_priori,
            free,
            axes,
        }
    }

    /// Checks the free names: known derivatives, each once, of the chosen axes.
    pub fn validate(&self) -> Result<()> {
        if self.free.is_empty() {
            return Err(Error::Request(
                "no free parameters: name the derivatives to identify (--free)".into(),
            ));
        }
        for (i, name) in self.free.iter().enumerate() {
            let Some(coefficient) = coefficient_of(name) else {
                return Err(Error::Request(format!(
                    "--free: '{name}' is not a derivative of the [aero] table (e.g. Cm_alpha, \
                     Cl_p, CD0)"
                )));
            };
            if self.free[..i].contains(name) {
                return Err(Error::Request(format!("--free: '{name}' is named twice")));
            }
            let longitudinal = matches!(coefficient, "CL" | "CD" | "Cm");
            if (longitudinal && !self.axes.longitudinal())
                || (!longitudinal && !self.axes.lateral())
            {
                return Err(Error::Request(format!(
                    "--free: '{name}' is a {} derivative, and --axes leaves those equations out",
                    if longitudinal {
                        "longitudinal"
                    } else {
                        "lateral-directional"
                    }
                )));
            }
        }
        Ok(())
    }

    /// The free derivatives of one coefficient, in the structure's order, with their indices
    /// in [`ModelStructure::free`].
    pub fn free_of(&self, coefficient: &str) -> Vec<(usize, &str)> {
        self.free
            .iter()
            .enumerate()
            .filter(|(_, n)| coefficient_of(n) == Some(coefficient))
            .map(|(i, n)| (i, n.as_str()))
            .collect()
    }
}

/// The identification methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Output error (Maine & Iliff).
    #[default]
    OutputError,
    /// Time-domain equation error (ordinary least squares).
    EquationError,
    /// Frequency-domain equation error (Morelli).
    Frequency,
}

/// One identified parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParameterEstimate {
    /// The parameter's name: an `[aero]` key, or e.g. `bias_ax` for a nuisance parameter.
    pub name: String,
    /// The estimate (per rad for derivatives; the parameter's unit otherwise).
    pub value: f64,
    /// Its standard error (Cramér–Rao bound for output error; the corrected least-squares
    /// error for equation error).
    pub standard_error: f64,
    /// The start (a-priori) value.
    pub a_priori: f64,
}

/// How well one output (or equation) is fitted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OutputFit {
    /// The output: a record channel (output error) or a coefficient (equation error).
    pub output: String,
    /// Its unit.
    pub unit: String,
    /// Coefficient of determination 1 − Σv²/Σ(z − z̄)².
    pub r_squared: f64,
    /// Root mean square of the residuals, in `unit`.
    pub residual_rms: f64,
    /// Fraction of the residuals' first [`statistics::WHITENESS_LAGS`] normalised
    /// autocorrelations inside the 95 % band ±1.96/√N of white noise (white: about 0.95).
    pub whiteness: f64,
}

/// What a method gives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Identification {
    /// The method.
    pub method: Method,
    /// Every free parameter, in the structure's order (nuisance parameters after).
    pub estimates: Vec<ParameterEstimate>,
    /// The estimates' correlation matrix, in [`Identification::estimates`]' order.
    pub correlation: Vec<Vec<f64>>,
    /// Fit quality per output or equation.
    pub fits: Vec<OutputFit>,
    /// Iterations (output error; 1 for the linear methods).
    pub iterations: usize,
    /// Parameters the data cannot separate or determine, and other cautions.
    pub warnings: Vec<String>,
    /// The measured and the identified model's time histories of every fitted output, in
    /// [`Identification::fits`]' order (for plots and reports; not in the JSON document).
    #[serde(skip)]
    pub responses: Vec<Response>,
}

/// One output's measured and model time histories.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Response {
    /// The output (as in [`OutputFit::output`]).
    pub output: String,
    /// Its unit.
    pub unit: String,
    /// Measured, at the record's samples.
    pub measured: Vec<f64>,
    /// The identified model's.
    pub model: Vec<f64>,
}

impl Identification {
    /// An estimate by name.
    pub fn estimate(&self, name: &str) -> Option<&ParameterEstimate> {
        self.estimates.iter().find(|e| e.name == name)
    }

    /// The a-priori derivatives with the identified values in place.
    pub fn derivatives(&self, a_priori: &LinearDerivatives) -> LinearDerivatives {
        let mut d = *a_priori;
        for e in &self.estimates {
            if let Some(slot) = d.get_mut(&e.name) {
                *slot = e.value;
            }
        }
        d
    }
}

/// Standard deviation below which a control counts as not moving, rad (0.01°).
pub const MIN_CONTROL_EXCITATION: f64 = 1.7e-4;

/// The control a control derivative multiplies (`_de`, `_da`, `_dr` suffix), as a record
/// channel name.
pub fn control_of(name: &str) -> Option<&'static str> {
    if name.ends_with("_de") {
        Some("elevator")
    } else if name.ends_with("_da") {
        Some("aileron")
    } else if name.ends_with("_dr") {
        Some("rudder")
    } else {
        None
    }
}

/// Refuses a structure whose free control derivatives multiply a control the record does not
/// move (standard deviation under [`MIN_CONTROL_EXCITATION`]): nothing in the record
/// determines them. The error names every such parameter.
pub fn check_excitation(record: &FlightRecord, structure: &ModelStructure) -> Result<()> {
    let mut dead: Vec<(&str, &str)> = Vec::new();
    for name in &structure.free {
        let Some(control) = control_of(name) else {
            continue;
        };
        let Some(values) = record.channel(control) else {
            continue;
        };
        let n = values.len().max(1) as f64;
        let mean = values.iter().sum::<f64>() / n;
        let sd = (values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n).sqrt();
        if sd < MIN_CONTROL_EXCITATION {
            dead.push((name, control));
        }
    }
    if dead.is_empty() {
        return Ok(());
    }
    let list: Vec<String> = dead
        .iter()
        .map(|(n, c)| format!("{n} (the {c} does not move)"))
        .collect();
    Err(Error::parse(
        &record.source,
        None,
        Some(dead[0].1),
        format!(
            "no excitation: {} cannot be identified from this record; fix them (--fix NAME=VALUE, \
             or leave them out of --free) or fly an input on that control",
            list.join(", ")
        ),
    ))
}
