//! Output-error identification (Maine & Iliff, *Identification of Dynamic Systems*, NASA
//! RP-1138 (1985) and *Application of Parameter Estimation to Aircraft Stability and Control:
//! The Output-Error Approach*, NASA RP-1168 (1986); Klein & Morelli, *Aircraft System
//! Identification*, AIAA 2006, ch. 6).
//!
//! The stages:
//! 1. `Problem::new`: the outputs compared (V, α, q, θ, ax, az for the longitudinal axes;
//!    β, p, r, φ, ay for the lateral), the states integrated (the others are the measured
//!    ones, fed in as inputs: the decoupled axes of Klein & Morelli §6.2), the parameters
//!    (free derivatives, optionally initial states and output biases).
//! 2. `Problem::simulate`: the equations of motion of [`crate::dynamics`] flown by RK4 at the
//!    record's interval with the measured deflections and thrust (linearly interpolated).
//! 3. Sensitivities ∂y/∂θ by forward differences, one simulation per parameter, in parallel.
//! 4. Levenberg–Marquardt on the cost J = ½ Σᵢ vᵢᵀ R⁻¹ vᵢ (v = z − y), with the measurement
//!    noise covariance R estimated by relaxation: R = diag(1/N Σ vᵢvᵢᵀ) after every accepted
//!    step, held during the step (Maine & Iliff RP-1168 §3.5).
//! 5. Cramér–Rao bounds: the standard errors are the square roots of the diagonal of M⁻¹,
//!    M = Σᵢ Sᵢᵀ R⁻¹ Sᵢ the information matrix at the solution (RP-1168 §3.6).

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

use super::statistics::{correlation, output_fit, separation_warnings};
use super::{
    FlightRecord, Identification, Method, ModelStructure, OutputFit, ParameterEstimate, Response,
    channel_unit, check_excitation,
};
use crate::aero::{Controls, LinearDerivatives};
use crate::aircraft::Aircraft;
use crate::dynamics::RigidBody;
use crate::dynamics::equations::euler_derivative_with_engine;
use crate::dynamics::state::{EulerVector, index};
use crate::error::{Error, Result};

/// Options of output error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputErrorOptions {
    /// Most Levenberg–Marquardt iterations.
    pub max_iterations: usize,
    /// Also estimate the initial values of the integrated states (default; else they come
    /// from a straight-line fit to the record's first samples, whose error — noise, and the
    /// curvature of the first 0.2 s — a long record integrates into a lasting offset that
    /// biases the derivatives: Maine & Iliff RP-1168 §5.3 estimate them for that reason).
    pub estimate_initial_state: bool,
    /// Also estimate a constant bias on every output.
    pub estimate_biases: bool,
    /// Convergence: every step smaller than this fraction of its parameter's standard error.
    pub step_tolerance: f64,
}

impl Default for OutputErrorOptions {
    fn default() -> Self {
        OutputErrorOptions {
            max_iterations: 30,
            estimate_initial_state: true,
            estimate_biases: false,
            step_tolerance: 1e-3,
        }
    }
}

/// A compared output: a record channel the model predicts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Output {
    Airspeed,
    Alpha,
    Beta,
    P,
    Q,
    R,
    Phi,
    Theta,
    Ax,
    Ay,
    Az,
}

impl Output {
    fn name(self) -> &'static str {
        match self {
            Output::Airspeed => "airspeed",
            Output::Alpha => "alpha",
            Output::Beta => "beta",
            Output::P => "p",
            Output::Q => "q",
            Output::R => "r",
            Output::Phi => "phi",
            Output::Theta => "theta",
            Output::Ax => "ax",
            Output::Ay => "ay",
            Output::Az => "az",
        }
    }
}

/// The longitudinal outputs.
const LONGITUDINAL_OUTPUTS: [Output; 6] = [
    Output::Airspeed,
    Output::Alpha,
    Output::Q,
    Output::Theta,
    Output::Ax,
    Output::Az,
];

/// The lateral-directional outputs.
const LATERAL_OUTPUTS: [Output; 5] = [Output::Beta, Output::P, Output::R, Output::Phi, Output::Ay];

/// What one parameter is.
#[derive(Debug, Clone, PartialEq)]
enum Parameter {
    /// A free derivative (`[aero]` key).
    Derivative(String),
    /// The initial value of an integrated state (its index in the Euler state vector).
    Initial(usize),
    /// A constant bias on an output (its index in the outputs).
    Bias(usize),
}

/// Names of the Euler state vector's components, for initial-state parameters.
const STATE_NAMES: [&str; 12] = [
    "u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "north", "east", "altitude",
];

/// The identification problem: record, model and parameters.
struct Problem<'a> {
    record: &'a FlightRecord,
    body: RigidBody<LinearDerivatives>,
    a_priori: LinearDerivatives,
    outputs: Vec<Output>,
    /// Which states are integrated (the others are the measured ones).
    integrated: [bool; 12],
    /// The measured states at every sample (north and east zero).
    measured: Vec<EulerVector>,
    /// The initial state (integrated components from the record's start).
    initial: EulerVector,
    parameters: Vec<Parameter>,
    /// Start values.
    start: Vec<f64>,
    /// The measured outputs, sample-major (N × outputs).
    z: DMatrix<f64>,
}

/// Model outputs, sample-major (N × outputs).
type Outputs = DMatrix<f64>;

impl<'a> Problem<'a> {
    /// Sets up the problem; `start` is the derivatives to start from (the a priori, or
    /// equation-error estimates).
    fn new(
        record: &'a FlightRecord,
        aircraft: &Aircraft,
        structure: &ModelStructure,
        start: &LinearDerivatives,
        options: &OutputErrorOptions,
    ) -> Result<Problem<'a>> {
        let thrust_held = match &record.thrust {
            Some(_) => 0.0,
            None => crate::trim::trim(aircraft, &crate::trim::TrimTarget::level(aircraft))?.thrust,
        };
        let mut body = RigidBody::new(aircraft, structure.a_priori, thrust_held);
        // The record's thrust replaces any engine model: it is what the engine gave.
        body.engine = None;
        let mut outputs = Vec::new();
        let mut integrated = [false; 12];
        if structure.axes.longitudinal() {
            outputs.extend(LONGITUDINAL_OUTPUTS);
            for i in index::LONGITUDINAL {
                integrated[i] = true;
            }
        }
        if structure.axes.lateral() {
            outputs.extend(LATERAL_OUTPUTS);
            for i in index::LATERAL {
                integrated[i] = true;
            }
        }
        let measured = measured_states(record, aircraft);
        let initial = initial_state(&measured, &integrated);
        let mut parameters: Vec<Parameter> = structure
            .free
            .iter()
            .map(|n| Parameter::Derivative(n.clone()))
            .collect();
        let mut start_values: Vec<f64> = structure
            .free
            .iter()
            .map(|n| start.get(n).unwrap_or(0.0))
            .collect();
        if options.estimate_initial_state {
            for i in [
                index::U,
                index::V,
                index::W,
                index::P,
                index::Q,
                index::R,
                index::PHI,
                index::THETA,
            ] {
                if integrated[i] {
                    parameters.push(Parameter::Initial(i));
                    start_values.push(initial[i]);
                }
            }
        }
        if options.estimate_biases {
            for k in 0..outputs.len() {
                parameters.push(Parameter::Bias(k));
                start_values.push(0.0);
            }
        }
        let z = DMatrix::from_fn(record.len(), outputs.len(), |i, k| {
            record.channel(outputs[k].name()).map_or(0.0, |c| c[i])
        });
        Ok(Problem {
            record,
            body,
            a_priori: structure.a_priori,
            outputs,
            integrated,
            measured,
            initial,
            parameters,
            start: start_values,
            z,
        })
    }

    /// The display name of parameter `j`.
    fn name(&self, j: usize) -> String {
        match &self.parameters[j] {
            Parameter::Derivative(n) => n.clone(),
            Parameter::Initial(i) => format!("initial_{}", STATE_NAMES[*i]),
            Parameter::Bias(k) => format!("bias_{}", self.outputs[*k].name()),
        }
    }

    /// The controls at sample `i` plus the fraction `w` of the interval to `i + 1`.
    fn controls(&self, i: usize, w: f64) -> Controls {
        let r = self.record;
        let j = (i + 1).min(r.len() - 1);
        let lerp = |c: &[f64]| c[i] + w * (c[j] - c[i]);
        Controls {
            elevator: lerp(&r.elevator),
            aileron: lerp(&r.aileron),
            rudder: lerp(&r.rudder),
            thrust_change: r.thrust.as_deref().map_or(0.0, lerp),
            throttle: 0.0,
        }
    }

    /// The measured state at sample `i` plus fraction `w`.
    fn measured_at(&self, i: usize, w: f64) -> EulerVector {
        let j = (i + 1).min(self.measured.len() - 1);
        self.measured[i] + (self.measured[j] - self.measured[i]) * w
    }

    /// `x` with its non-integrated components replaced by the measured ones.
    fn with_measured(&self, x: &EulerVector, measured: &EulerVector) -> EulerVector {
        let mut y = *x;
        for k in 0..12 {
            if !self.integrated[k] {
                y[k] = measured[k];
            }
        }
        y
    }

    /// Flies the model with parameter values `theta`; `None` when the run leaves the model's
    /// domain (non-finite state, airspeed outside (0.05·V0, 20·V0)).
    fn simulate(&self, theta: &[f64]) -> Option<Outputs> {
        let mut body = self.body.clone();
        let mut derivatives = self.a_priori;
        let mut x = self.initial;
        let mut biases = vec![0.0; self.outputs.len()];
        for (p, &value) in self.parameters.iter().zip(theta) {
            match p {
                Parameter::Derivative(n) => {
                    if let Some(slot) = derivatives.get_mut(n) {
                        *slot = value;
                    }
                }
                Parameter::Initial(i) => x[*i] = value,
                Parameter::Bias(k) => biases[*k] = value,
            }
        }
        body.aero = derivatives;
        let n = self.record.len();
        let h = self.record.dt();
        let v0 = body.reference_speed;
        let mut y = DMatrix::zeros(n, self.outputs.len());
        // The state derivative at the stage's point, with the measured (not integrated)
        // components in place and their derivatives zeroed.
        let f = |i: usize, w: f64, s: &EulerVector| -> (EulerVector, EulerVector) {
            let state = self.with_measured(s, &self.measured_at(i, w));
            let controls = self.controls(i, w);
            let (full, _) =
                euler_derivative_with_engine(&body, &state, &[], &controls, [0.0; 3], &mut []);
            let mut dx = full;
            for k in 0..12 {
                if !self.integrated[k] {
                    dx[k] = 0.0;
                }
            }
            (full, dx)
        };
        for i in 0..n {
            // RK4's first stage is the derivative at the sample: it gives the accelerations
            // the accelerometer outputs need, so the sample costs no extra evaluation.
            let (full, k1) = f(i, 0.0, &x);
            let xs = self.with_measured(&x, &self.measured[i]);
            self.write_outputs(&body, &xs, &full, &biases, &mut y, i);
            if i + 1 == n {
                break;
            }
            let k2 = f(i, 0.5, &(x + k1 * (0.5 * h))).1;
            let k3 = f(i, 0.5, &(x + k2 * (0.5 * h))).1;
            let k4 = f(i, 1.0, &(x + k3 * h)).1;
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
            x = self.with_measured(&x, &self.measured[i + 1]);
            let speed = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
            if !x.iter().all(|v| v.is_finite()) || speed < 0.05 * v0 || speed > 20.0 * v0 {
                return None;
            }
        }
        Some(y)
    }

    /// Writes row `i` of `y`: the model's outputs in state `x` (measured components in place)
    /// whose derivative is `dx`, plus the output biases. The specific force is the body
    /// acceleration less the inertial and gravity terms (as in
    /// [`crate::dynamics::measurement::specific_force`]).
    fn write_outputs(
        &self,
        body: &RigidBody<LinearDerivatives>,
        x: &EulerVector,
        dx: &EulerVector,
        biases: &[f64],
        y: &mut Outputs,
        i: usize,
    ) {
        let (u, v, w) = (x[index::U], x[index::V], x[index::W]);
        let (p, q, r) = (x[index::P], x[index::Q], x[index::R]);
        let air = body.air_data([u, v, w], x[index::ALTITUDE]);
        let (sp, cp) = x[index::PHI].sin_cos();
        let (st, ct) = x[index::THETA].sin_cos();
        let g = body.gravity_from_euler(sp, cp, st, ct);
        for (k, o) in self.outputs.iter().enumerate() {
            let value = match o {
                Output::Airspeed => air.airspeed,
                Output::Alpha => air.alpha,
                Output::Beta => air.beta,
                Output::P => p,
                Output::Q => q,
                Output::R => r,
                Output::Phi => x[index::PHI],
                Output::Theta => x[index::THETA],
                Output::Ax => dx[index::U] - (r * v - q * w) - g[0],
                Output::Ay => dx[index::V] - (p * w - r * u) - g[1],
                Output::Az => dx[index::W] - (q * u - p * v) - g[2],
            };
            y[(i, k)] = value + biases[k];
        }
    }

    /// The measured and model time histories of every output.
    fn responses(&self, y: &Outputs) -> Vec<Response> {
        self.outputs
            .iter()
            .enumerate()
            .map(|(k, o)| Response {
                output: o.name().to_string(),
                unit: channel_unit(o.name()).to_string(),
                measured: self.z.column(k).iter().copied().collect(),
                model: y.column(k).iter().copied().collect(),
            })
            .collect()
    }

    /// A finite-difference step for parameter `j` at value `value`.
    fn step(&self, j: usize, value: f64) -> f64 {
        let scale = match &self.parameters[j] {
            Parameter::Derivative(_) => 1.0,
            Parameter::Initial(i) if *i <= index::W => self.body.reference_speed,
            Parameter::Initial(_) => 0.1,
            Parameter::Bias(k) => self.z.column(*k).abs().max().max(1e-3),
        };
        1e-6 * value.abs().max(scale * 1e-2).max(1e-3)
    }

    /// Output sensitivities ∂y/∂θⱼ at `theta` (whose outputs are `y`), one matrix per
    /// parameter; `None` if a perturbed run leaves the model's domain.
    fn sensitivities(&self, theta: &[f64], y: &Outputs) -> Option<Vec<Outputs>> {
        (0..theta.len())
            .into_par_iter()
            .map(|j| {
                let mut t = theta.to_vec();
                let d = self.step(j, theta[j]);
                t[j] += d;
                self.simulate(&t).map(|yj| (yj - y) / d)
            })
            .collect()
    }
}

/// The record's states: body velocities from air data (calm air), rates, attitude, altitude.
fn measured_states(record: &FlightRecord, aircraft: &Aircraft) -> Vec<EulerVector> {
    (0..record.len())
        .map(|i| {
            let v = record.airspeed[i];
            let (sa, ca) = record.alpha[i].sin_cos();
            let (sb, cb) = record.beta[i].sin_cos();
            let altitude = record
                .altitude
                .as_ref()
                .map_or(aircraft.condition.altitude, |h| h[i]);
            EulerVector::from([
                v * ca * cb,
                v * sb,
                v * sa * cb,
                record.p[i],
                record.q[i],
                record.r[i],
                record.phi[i],
                record.theta[i],
                record.psi[i],
                0.0,
                0.0,
                altitude,
            ])
        })
        .collect()
}

/// Samples of the straight-line fit that gives the initial state.
const INITIAL_FIT_SAMPLES: usize = 11;

/// The initial state: every component from a straight-line least-squares fit to the first
/// [`INITIAL_FIT_SAMPLES`] samples evaluated at the first (so one noisy sample does not set
/// it); the non-integrated components are the measured ones anyway.
fn initial_state(measured: &[EulerVector], integrated: &[bool; 12]) -> EulerVector {
    let m = INITIAL_FIT_SAMPLES.min(measured.len());
    let mut x = measured[0];
    if m < 3 {
        return x;
    }
    let tm = (m - 1) as f64 / 2.0;
    let stt: f64 = (0..m).map(|i| (i as f64 - tm).powi(2)).sum();
    for k in 0..12 {
        if !integrated[k] {
            continue;
        }
        let mean = (0..m).map(|i| measured[i][k]).sum::<f64>() / m as f64;
        let slope = (0..m)
            .map(|i| (i as f64 - tm) * (measured[i][k] - mean))
            .sum::<f64>()
            / stt;
        x[k] = mean - slope * tm;
    }
    x
}

/// The information matrix M = Σ Sᵀ R⁻¹ S and gradient g = Σ Sᵀ R⁻¹ v for sensitivities `s`,
/// residuals `v` and noise variances `r`.
fn information(s: &[Outputs], v: &Outputs, r: &[f64]) -> (DMatrix<f64>, DVector<f64>) {
    let np = s.len();
    let mut m = DMatrix::zeros(np, np);
    let mut g = DVector::zeros(np);
    for a in 0..np {
        for (k, rk) in r.iter().enumerate() {
            let sa = s[a].column(k);
            g[a] += sa.dot(&v.column(k)) / rk;
            for b in a..np {
                m[(a, b)] += sa.dot(&s[b].column(k)) / rk;
            }
        }
        for b in a..np {
            m[(b, a)] = m[(a, b)];
        }
    }
    (m, g)
}

/// The relaxation estimate of the noise variances: mean square residual per output (floored
/// so a perfectly fitted output does not divide by zero).
fn noise_variances(v: &Outputs) -> Vec<f64> {
    let n = v.nrows().max(1) as f64;
    v.column_iter()
        .map(|c| (c.norm_squared() / n).max(1e-30))
        .collect()
}

/// The weighted cost Σ vᵀR⁻¹v.
fn cost(v: &Outputs, r: &[f64]) -> f64 {
    v.column_iter()
        .zip(r)
        .map(|(c, rk)| c.norm_squared() / rk)
        .sum()
}

/// Solves (M + λ·diag M) Δ = g with the parameters scaled by √diag M (so the damping and the
/// conditioning do not depend on units); `None` if singular.
fn damped_step(m: &DMatrix<f64>, g: &DVector<f64>, lambda: f64) -> Option<DVector<f64>> {
    let np = m.nrows();
    let d: Vec<f64> = (0..np).map(|i| m[(i, i)].sqrt()).collect();
    if d.iter().any(|x| x.is_nan() || *x <= 0.0) {
        return None;
    }
    let mut a = DMatrix::from_fn(np, np, |i, j| m[(i, j)] / (d[i] * d[j]));
    for i in 0..np {
        a[(i, i)] += lambda;
    }
    let b = DVector::from_fn(np, |i, _| g[i] / d[i]);
    let x = a.cholesky()?.solve(&b);
    Some(DVector::from_fn(np, |i, _| x[i] / d[i]))
}

/// The model with `derivatives` flown with the record's inputs from its initial state (a
/// straight-line fit to the first samples), against the measured outputs of `structure`'s axes:
/// how any method's result is checked in the time domain.
pub fn model_responses(
    record: &FlightRecord,
    aircraft: &Aircraft,
    structure: &ModelStructure,
    derivatives: &LinearDerivatives,
) -> Result<Vec<Response>> {
    record.validate()?;
    let options = OutputErrorOptions {
        estimate_initial_state: false,
        ..OutputErrorOptions::default()
    };
    let problem = Problem::new(record, aircraft, structure, derivatives, &options)?;
    let y = problem.simulate(&problem.start).ok_or_else(|| {
        Error::Numerical("the model diverges when flown with the record's inputs".into())
    })?;
    Ok(problem.responses(&y))
}

/// Identifies the free derivatives of `structure` from `record` by output error, starting from
/// the derivatives `start` (the a priori, or equation-error estimates).
///
/// Errors: an invalid record, a structure the record cannot determine (no excitation, a
/// parameter without sensitivity), a start model that cannot be flown with the record's inputs.
pub fn identify(
    record: &FlightRecord,
    aircraft: &Aircraft,
    structure: &ModelStructure,
    start: &LinearDerivatives,
    options: &OutputErrorOptions,
) -> Result<Identification> {
    record.validate()?;
    structure.validate()?;
    check_excitation(record, structure)?;
    let problem = Problem::new(record, aircraft, structure, start, options)?;
    let mut theta = problem.start.clone();
    let mut y = problem.simulate(&theta).ok_or_else(|| {
        Error::Numerical(
            "output error: the start model diverges when flown with the record's inputs (start \
             from equation-error estimates: --start equation-error, or correct the a-priori \
             derivatives)"
                .into(),
        )
    })?;
    let mut v = &problem.z - &y;
    let mut r = noise_variances(&v);
    let mut lambda = 1e-3;
    let mut iterations = 0;
    let mut converged = false;
    let mut s = problem
        .sensitivities(&theta, &y)
        .ok_or_else(|| diverged("the sensitivities at the start"))?;
    while iterations < options.max_iterations {
        iterations += 1;
        let (m, g) = information(&s, &v, &r);
        check_sensitivity(&problem, &m)?;
        let j0 = cost(&v, &r);
        let mut accepted = None;
        for _ in 0..12 {
            let Some(step) = damped_step(&m, &g, lambda) else {
                lambda *= 10.0;
                continue;
            };
            let trial: Vec<f64> = theta.iter().zip(step.iter()).map(|(a, b)| a + b).collect();
            if let Some(yt) = problem.simulate(&trial) {
                let vt = &problem.z - &yt;
                if cost(&vt, &r) <= j0 {
                    accepted = Some((trial, yt, vt, step));
                    break;
                }
            }
            lambda *= 10.0;
        }
        let Some((trial, yt, vt, step)) = accepted else {
            // No step lowers the cost: the minimum is reached to the precision of the runs.
            converged = true;
            break;
        };
        lambda = (lambda / 10.0).max(1e-9);
        theta = trial;
        y = yt;
        v = vt;
        r = noise_variances(&v);
        s = problem
            .sensitivities(&theta, &y)
            .ok_or_else(|| diverged("the sensitivities"))?;
        let bounds = covariance(&problem, &s, &v, &r)?;
        let small = step
            .iter()
            .enumerate()
            .all(|(j, d)| d.abs() <= options.step_tolerance * bounds[(j, j)].sqrt());
        if small {
            converged = true;
            break;
        }
    }
    let cov = covariance(&problem, &s, &v, &r)?;
    Ok(result(&problem, &theta, &cov, &y, iterations, converged))
}

/// M⁻¹ at the current point (the Cramér–Rao bounds' covariance).
fn covariance(problem: &Problem, s: &[Outputs], v: &Outputs, r: &[f64]) -> Result<DMatrix<f64>> {
    let (m, _) = information(s, v, r);
    check_sensitivity(problem, &m)?;
    let np = m.nrows();
    let d: Vec<f64> = (0..np).map(|i| m[(i, i)].sqrt()).collect();
    let a = DMatrix::from_fn(np, np, |i, j| m[(i, j)] / (d[i] * d[j]));
    let inv = a.try_inverse().ok_or_else(|| {
        Error::Numerical("output error: the information matrix is singular".into())
    })?;
    Ok(DMatrix::from_fn(np, np, |i, j| inv[(i, j)] / (d[i] * d[j])))
}

/// Refuses parameters no output is sensitive to (a zero diagonal of M).
fn check_sensitivity(problem: &Problem, m: &DMatrix<f64>) -> Result<()> {
    let dead: Vec<String> = (0..m.nrows())
        .filter(|&j| m[(j, j)].is_nan() || m[(j, j)] <= 0.0 || !m[(j, j)].is_finite())
        .map(|j| problem.name(j))
        .collect();
    if dead.is_empty() {
        return Ok(());
    }
    Err(Error::parse(
        &problem.record.source,
        None,
        None,
        format!(
            "no output of the record depends on {}: they cannot be identified (fix them or \
             fly inputs that excite them)",
            dead.join(", ")
        ),
    ))
}

fn diverged(what: &str) -> Error {
    Error::Numerical(format!(
        "output error: a perturbed model diverges when computing {what} (the record leaves the \
         model's domain; shorten the record or fix the parameters that drive it)"
    ))
}

/// The identification document from the solution.
fn result(
    problem: &Problem,
    theta: &[f64],
    cov: &DMatrix<f64>,
    y: &Outputs,
    iterations: usize,
    converged: bool,
) -> Identification {
    let estimates: Vec<ParameterEstimate> = theta
        .iter()
        .enumerate()
        .map(|(j, &value)| ParameterEstimate {
            name: problem.name(j),
            value,
            standard_error: cov[(j, j)].max(0.0).sqrt(),
            a_priori: problem.start[j],
        })
        .collect();
    let correlation = correlation(cov);
    let responses = problem.responses(y);
    let fits: Vec<OutputFit> = responses
        .iter()
        .map(|r| {
            let v: Vec<f64> = r
                .measured
                .iter()
                .zip(&r.model)
                .map(|(z, y)| z - y)
                .collect();
            output_fit(&r.output, &r.unit, &r.measured, &v)
        })
        .collect();
    let mut warnings = separation_warnings(&estimates, &correlation);
    if !converged {
        warnings.insert(
            0,
            format!(
                "output error did not converge in {iterations} iterations: the estimates are \
                 the last iterate's"
            ),
        );
    }
    Identification {
        method: Method::OutputError,
        estimates,
        correlation,
        fits,
        iterations,
        warnings,
        responses,
    }
}
