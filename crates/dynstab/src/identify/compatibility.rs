//! Data compatibility by flight-path reconstruction (Klein & Morelli, *Aircraft System
//! Identification*, AIAA 2006, ch. 10; Jategaonkar, *Flight Vehicle System Identification*,
//! 2nd ed. 2015, ch. 10): the kinematic equations integrated from the measured rates and
//! specific forces reproduce the measured air data and attitude only when the instruments'
//! biases and scale factors are removed; output error estimates them.
//!
//! Model (body axes, flat earth, no wind), with measured rates p_m = p + b_p (likewise q, r)
//! and specific forces a_m = a + b_a:
//!   u̇ = r v − q w − g sinθ + (ax − b_ax),
//!   v̇ = p w − r u + g cosθ sinφ + (ay − b_ay),
//!   ẇ = q u − p v + g cosθ cosφ + (az − b_az),
//!   φ̇ = p + tanθ (q sinφ + r cosφ),  θ̇ = q cosφ − r sinφ,  ψ̇ = (q sinφ + r cosφ)/cosθ,
//! with p = p_m − b_p etc. Outputs: V = |(u, v, w)| + b_V, α_m = (1 + λ_α) atan(w/u) + b_α,
//! β_m = (1 + λ_β) asin(v/V) + b_β, φ, θ, ψ.
//!
//! Parameters ([`PARAMETERS`], units rad/s, m/s², 1, rad, m/s): `bias_p`, `bias_q`, `bias_r`
//! (rad/s), `bias_ax`, `bias_ay`, `bias_az` (m/s²), `scale_alpha`, `scale_beta` (λ, 1),
//! `bias_alpha`, `bias_beta` (rad), `bias_airspeed` (m/s); and always the initial state
//! `u0`, `v0`, `w0` (m/s), `phi0`, `theta0`, `psi0` (rad), reported after them.
//!
//! Estimation: output error, Gauss–Newton on J = ½ Σ vᵀR⁻¹v with the noise covariance R
//! (diagonal) re-estimated from the residuals before each step (relaxation, Klein & Morelli
//! §6.2); RK4 at the record's interval with the measured inputs interpolated at the half step
//! by the cubic through the four nearest samples (a linear midpoint's −Δt²ü/8 error biased the
//! scale factors of a noise-free record); output sensitivities by central finite differences. Standard errors are the
//! Cramér–Rao bounds corrected for coloured residuals (Morelli & Klein, NASA CR-194893, 1994;
//! Klein & Morelli §6.3): M⁻¹ [Σ_i Σ_j S(i)ᵀ R⁻¹ R̂vv(i − j) R⁻¹ S(j)] M⁻¹,
//! M = Σ Sᵀ R⁻¹ S (Klein & Morelli eq. 6.26). The plain M⁻¹ assumes white residuals, but the
//! noise of the measured rates and specific forces is integrated by the kinematics into the
//! outputs, so the residuals wander (a random walk) and M⁻¹ understates the errors many times.
//! The correction sees that wander only where it stands above the output noise in the
//! residuals' autocorrelation: the mean of the rates' noise over the record, which shifts the
//! rate biases by about σ_rate/√N, sits under the white-noise band of a short record and is
//! not in the bounds. With noisy rates, read the rate biases' errors as at least σ_rate/√N.

use nalgebra::{DMatrix, DVector};

use super::equation_error::coloured_middle;
use super::statistics::{correlation, output_fit, separation_warnings};
use super::{FlightRecord, OutputFit, ParameterEstimate};
use crate::atmosphere::G0;
use crate::error::{Error, Result};

/// The instrument parameters, in the order they are reported.
pub const PARAMETERS: [&str; 11] = [
    "bias_p",
    "bias_q",
    "bias_r",
    "bias_ax",
    "bias_ay",
    "bias_az",
    "scale_alpha",
    "bias_alpha",
    "scale_beta",
    "bias_beta",
    "bias_airspeed",
];

/// The initial-state parameters, always estimated.
pub const INITIAL_STATE: [&str; 6] = ["u0", "v0", "w0", "phi0", "theta0", "psi0"];

/// The outputs compared with the record, with their units.
const OUTPUTS: [(&str, &str); 6] = [
    ("airspeed", "m/s"),
    ("alpha", "rad"),
    ("beta", "rad"),
    ("phi", "rad"),
    ("theta", "rad"),
    ("psi", "rad"),
];

/// Settings of [`reconstruct`].
#[derive(Debug, Clone, PartialEq)]
pub struct CompatibilityOptions {
    /// Gravitational acceleration, m/s².
    pub gravity: f64,
    /// Most Gauss–Newton iterations.
    pub max_iterations: usize,
    /// The instrument parameters to estimate (names of [`PARAMETERS`]); `None`: all of them.
    pub free: Option<Vec<String>>,
}

impl Default for CompatibilityOptions {
    fn default() -> Self {
        CompatibilityOptions {
            gravity: G0,
            max_iterations: 30,
            free: None,
        }
    }
}

/// What [`reconstruct`] gives.
#[derive(Debug, Clone, PartialEq)]
pub struct Compatibility {
    /// The free instrument parameters (in [`PARAMETERS`]' order), then the initial state.
    pub estimates: Vec<ParameterEstimate>,
    /// The estimates' correlation matrix.
    pub correlation: Vec<Vec<f64>>,
    /// Fit of each reconstructed output (airspeed, α, β, φ, θ, ψ).
    pub fits: Vec<OutputFit>,
    /// The record with the estimated biases and scale factors removed: p − b_p, ax − b_ax, …,
    /// α = (α_m − b_α)/(1 + λ_α), β likewise, V − b_V (attitude and controls unchanged).
    pub corrected: FlightRecord,
    /// Gauss–Newton iterations.
    pub iterations: usize,
    /// Parameters the record does not separate or determine, convergence cautions.
    pub warnings: Vec<String>,
}

/// Parameter values in a fixed layout: the 11 instrument parameters, then the 6 initial states.
type Theta = [f64; 17];

/// Integrates the kinematics and returns the outputs (6 per sample, row-major).
fn simulate(record: &FlightRecord, theta: &Theta, g: f64) -> Vec<[f64; 6]> {
    let n = record.len();
    let dt = record.dt();
    let input = |i: usize| -> [f64; 6] {
        [
            record.p[i] - theta[0],
            record.q[i] - theta[1],
            record.r[i] - theta[2],
            record.ax[i] - theta[3],
            record.ay[i] - theta[4],
            record.az[i] - theta[5],
        ]
    };
    let rates = |x: &[f64; 6], u: &[f64; 6]| -> [f64; 6] {
        let [uu, v, w, phi, th, _] = *x;
        let [p, q, r, ax, ay, az] = *u;
        let (sp, cp) = phi.sin_cos();
        let (st, ct) = th.sin_cos();
        [
            r * v - q * w - g * st + ax,
            p * w - r * uu + g * ct * sp + ay,
            q * uu - p * v + g * ct * cp + az,
            p + st / ct * (q * sp + r * cp),
            q * cp - r * sp,
            (q * sp + r * cp) / ct,
        ]
    };
    let output = |x: &[f64; 6]| -> [f64; 6] {
        let [u, v, w, phi, th, psi] = *x;
        let vt = (u * u + v * v + w * w).sqrt();
        [
            vt + theta[10],
            (1.0 + theta[6]) * w.atan2(u) + theta[7],
            (1.0 + theta[8]) * (v / vt).clamp(-1.0, 1.0).asin() + theta[9],
            phi,
            th,
            psi,
        ]
    };
    let mut x = [
        theta[11], theta[12], theta[13], theta[14], theta[15], theta[16],
    ];
    let mut out = Vec::with_capacity(n);
    out.push(output(&x));
    let add = |x: &[f64; 6], k: &[f64; 6], h: f64| std::array::from_fn(|j| x[j] + h * k[j]);
    for i in 0..n - 1 {
        let (u0, u1) = (input(i), input(i + 1));
        let um = midpoint(i, n, &input);
        let k1 = rates(&x, &u0);
        let k2 = rates(&add(&x, &k1, 0.5 * dt), &um);
        let k3 = rates(&add(&x, &k2, 0.5 * dt), &um);
        let k4 = rates(&add(&x, &k3, dt), &u1);
        x = std::array::from_fn(|j| x[j] + dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
        out.push(output(&x));
    }
    out
}

/// The inputs half-way between samples i and i + 1 by the cubic through the four nearest
/// samples, u(i + ½) = (−u(i−1) + 9u(i) + 9u(i+1) − u(i+2))/16 (the quadratic through three at
/// the record's ends): error O(Δt⁴). A linear midpoint, (u(i) + u(i+1))/2, is off by
/// −Δt²ü/8, which RK4 weights by 2/3 at every step: at 50 Hz a systematic rate error that
/// biased the scale factors by a tenth of their noise-free bounds' worth of signal.
fn midpoint(i: usize, n: usize, input: &dyn Fn(usize) -> [f64; 6]) -> [f64; 6] {
    let (u0, u1) = (input(i), input(i + 1));
    if n < 3 {
        return std::array::from_fn(|j| 0.5 * (u0[j] + u1[j]));
    }
    if i == 0 {
        let u2 = input(2);
        return std::array::from_fn(|j| (3.0 * u0[j] + 6.0 * u1[j] - u2[j]) / 8.0);
    }
    let um1 = input(i - 1);
    if i + 2 >= n {
        return std::array::from_fn(|j| (-um1[j] + 6.0 * u0[j] + 3.0 * u1[j]) / 8.0);
    }
    let u2 = input(i + 2);
    std::array::from_fn(|j| (-um1[j] + 9.0 * u0[j] + 9.0 * u1[j] - u2[j]) / 16.0)
}

/// Measured outputs of the record per sample.
fn measured(record: &FlightRecord, i: usize) -> [f64; 6] {
    [
        record.airspeed[i],
        record.alpha[i],
        record.beta[i],
        record.phi[i],
        record.theta[i],
        record.psi[i],
    ]
}

/// Residual measured − model, heading difference wrapped to (−π, π].
fn residuals(record: &FlightRecord, model: &[[f64; 6]]) -> Vec<[f64; 6]> {
    model
        .iter()
        .enumerate()
        .map(|(i, y)| {
            let z = measured(record, i);
            let mut v: [f64; 6] = std::array::from_fn(|j| z[j] - y[j]);
            v[5] = (v[5] + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
                - std::f64::consts::PI;
            v
        })
        .collect()
}

/// Finite-difference steps of the parameters.
fn step(j: usize) -> f64 {
    match j {
        0..=2 => 1e-5,
        3..=5 => 1e-4,
        6..=9 => 1e-5,
        10..=13 => 1e-3,
        _ => 1e-5,
    }
}

/// The free parameters' indices into [`Theta`].
fn free_indices(options: &CompatibilityOptions) -> Result<Vec<usize>> {
    let mut free: Vec<usize> = match &options.free {
        None => (0..PARAMETERS.len()).collect(),
        Some(names) => names
            .iter()
            .map(|n| {
                PARAMETERS.iter().position(|p| p == n).ok_or_else(|| {
                    Error::Request(format!(
                        "compatibility: '{n}' is not an instrument parameter ({})",
                        PARAMETERS.join(", ")
                    ))
                })
            })
            .collect::<Result<_>>()?,
    };
    free.sort_unstable();
    free.dedup();
    free.extend(11..17);
    Ok(free)
}

/// The start values: zero biases and scale factors, the initial state from the first sample.
fn start(record: &FlightRecord) -> Theta {
    let (v, a, b) = (record.airspeed[0], record.alpha[0], record.beta[0]);
    let mut t = [0.0; 17];
    t[11] = v * a.cos() * b.cos();
    t[12] = v * b.sin();
    t[13] = v * a.sin() * b.cos();
    t[14] = record.phi[0];
    t[15] = record.theta[0];
    t[16] = record.psi[0];
    t
}

/// Diagonal noise variances from the residuals (floored to keep R⁻¹ finite for exact data).
fn noise_variances(v: &[[f64; 6]]) -> [f64; 6] {
    let n = v.len() as f64;
    std::array::from_fn(|j| {
        let mean = v.iter().map(|r| r[j]).sum::<f64>() / n;
        let var = v.iter().map(|r| (r[j] - mean).powi(2)).sum::<f64>() / n;
        var.max(1e-16)
    })
}

/// Flight-path reconstruction of a record: the instrument biases and scale factors (module
/// documentation) and the corrected record.
pub fn reconstruct(record: &FlightRecord, options: &CompatibilityOptions) -> Result<Compatibility> {
    record.validate()?;
    crate::error::require_positive("compatibility gravity (m/s²)", options.gravity)?;
    let free = free_indices(options)?;
    let g = options.gravity;
    let n = record.len();
    let np = free.len();
    let mut theta = start(record);
    let mut v = residuals(record, &simulate(record, &theta, g));
    let mut info: DMatrix<f64>;
    let mut iterations = 0;
    let mut converged = false;
    let mut warnings = Vec::new();
    while iterations < options.max_iterations {
        iterations += 1;
        let r = noise_variances(&v);
        let sens = sensitivities(record, &theta, &free, g);
        info = information(&sens, &r);
        let grad = DVector::from_fn(np, |a, _| {
            (0..n)
                .map(|i| (0..6).map(|k| sens[a][i][k] * v[i][k] / r[k]).sum::<f64>())
                .sum()
        });
        let Some(delta) = solve_scaled(&info, &grad) else {
            return Err(Error::Numerical(
                "compatibility: the information matrix is singular (the record does not \
                 determine the free instrument parameters: free fewer, or fly a record with \
                 more manoeuvring)"
                    .into(),
            ));
        };
        let cost_before = cost(&v, &r);
        // Halve the step until the cost (at the current noise estimate) decreases.
        let mut scale = 1.0;
        let mut accepted = false;
        for _ in 0..10 {
            let mut trial = theta;
            for (a, &j) in free.iter().enumerate() {
                trial[j] += scale * delta[a];
            }
            let vt = residuals(record, &simulate(record, &trial, g));
            if cost(&vt, &r) <= cost_before {
                theta = trial;
                v = vt;
                accepted = true;
                break;
            }
            scale *= 0.5;
        }
        // Converged when the step is small against the parameters' standard errors.
        let inverse = invert_scaled(&info);
        let small = (0..np).all(|a| {
            let var = inverse
                .as_ref()
                .map_or(f64::INFINITY, |m| m[(a, a)].max(0.0));
            (scale * delta[a]).abs() <= 1e-3 * var.sqrt()
        });
        if !accepted || small {
            converged = true;
            break;
        }
    }
    if !converged {
        warnings.push(format!(
            "compatibility: not converged in {} iterations (raise max_iterations)",
            options.max_iterations
        ));
    }
    // Bounds at the estimate: sensitivities, noise and residuals of the final parameters.
    let r = noise_variances(&v);
    let sens = sensitivities(record, &theta, &free, g);
    info = information(&sens, &r);
    let covariance = coloured_bounds(&info, &sens, &v, &r).ok_or_else(|| {
        Error::Numerical("compatibility: the information matrix is singular".into())
    })?;
    let all_names: Vec<&str> = PARAMETERS.iter().chain(&INITIAL_STATE).copied().collect();
    let estimates: Vec<ParameterEstimate> = free
        .iter()
        .enumerate()
        .map(|(a, &j)| ParameterEstimate {
            name: all_names[j].to_string(),
            value: theta[j],
            standard_error: covariance[(a, a)].max(0.0).sqrt(),
            a_priori: start(record)[j],
        })
        .collect();
    let correlation = correlation(&covariance);
    warnings.extend(separation_warnings(&estimates[..np - 6], &correlation));
    let fits = OUTPUTS
        .iter()
        .enumerate()
        .map(|(k, (name, unit))| {
            let z: Vec<f64> = (0..n).map(|i| measured(record, i)[k]).collect();
            let res: Vec<f64> = v.iter().map(|r| r[k]).collect();
            output_fit(name, unit, &z, &res)
        })
        .collect();
    Ok(Compatibility {
        estimates,
        correlation,
        fits,
        corrected: corrected(record, &theta),
        iterations,
        warnings,
    })
}

/// Output sensitivities ∂y/∂θ_j of the free parameters by central differences, per free
/// parameter and sample.
fn sensitivities(
    record: &FlightRecord,
    theta: &Theta,
    free: &[usize],
    g: f64,
) -> Vec<Vec<[f64; 6]>> {
    free.iter()
        .map(|&j| {
            let h = step(j);
            let (mut a, mut b) = (*theta, *theta);
            a[j] += h;
            b[j] -= h;
            let (ya, yb) = (simulate(record, &a, g), simulate(record, &b, g));
            ya.iter()
                .zip(&yb)
                .map(|(ya, yb)| std::array::from_fn(|k| (ya[k] - yb[k]) / (2.0 * h)))
                .collect()
        })
        .collect()
}

/// The Fisher information M = Σ_i S(i)ᵀ R⁻¹ S(i) (Klein & Morelli eq. 6.26), R diagonal.
fn information(sens: &[Vec<[f64; 6]>], r: &[f64; 6]) -> DMatrix<f64> {
    let np = sens.len();
    let n = sens.first().map_or(0, Vec::len);
    DMatrix::from_fn(np, np, |a, b| {
        (0..n)
            .map(|i| {
                (0..6)
                    .map(|k| sens[a][i][k] * sens[b][i][k] / r[k])
                    .sum::<f64>()
            })
            .sum()
    })
}

/// The Cramér–Rao bounds corrected for coloured residuals (Morelli & Klein, NASA CR-194893,
/// 1994; Klein & Morelli §6.3): Cov = M⁻¹ [Σ_i Σ_j S(i)ᵀ R⁻¹ R̂vv(i − j) R⁻¹ S(j)] M⁻¹ with
/// R̂vv the residual autocorrelation, one output at a time (diagonal), lag-truncated and
/// Bartlett-tapered as the equation error's ([`coloured_middle`]). With white residuals the
/// middle is M and this is M⁻¹; here the residuals carry the rate and accelerometer noise
/// integrated through the kinematics (a random walk in the attitude and air data that the
/// white-noise bound M⁻¹ ignores), so M⁻¹ alone is optimistic by a large factor.
fn coloured_bounds(
    info: &DMatrix<f64>,
    sens: &[Vec<[f64; 6]>],
    v: &[[f64; 6]],
    r: &[f64; 6],
) -> Option<DMatrix<f64>> {
    let inverse = invert_scaled(info)?;
    let np = sens.len();
    let n = v.len();
    let mut middle = DMatrix::zeros(np, np);
    for (k, rk) in r.iter().enumerate() {
        // R⁻¹S for output k, and its residuals.
        let s = DMatrix::from_fn(n, np, |i, a| sens[a][i][k] / rk);
        let vk: Vec<f64> = v.iter().map(|x| x[k]).collect();
        middle += coloured_middle(&s, &vk);
    }
    Some(&inverse * middle * &inverse)
}

/// ½ Σ vᵀR⁻¹v.
fn cost(v: &[[f64; 6]], r: &[f64; 6]) -> f64 {
    0.5 * v
        .iter()
        .map(|x| (0..6).map(|k| x[k] * x[k] / r[k]).sum::<f64>())
        .sum::<f64>()
}

/// M⁻¹g with Jacobi scaling for conditioning (parameters span rad/s to m/s).
fn solve_scaled(m: &DMatrix<f64>, g: &DVector<f64>) -> Option<DVector<f64>> {
    let inv = invert_scaled(m)?;
    Some(inv * g)
}

/// M⁻¹ by Cholesky of the Jacobi-scaled matrix.
fn invert_scaled(m: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = m.nrows();
    let d: Vec<f64> = (0..n)
        .map(|i| m[(i, i)].max(f64::MIN_POSITIVE).sqrt())
        .collect();
    let scaled = DMatrix::from_fn(n, n, |i, j| m[(i, j)] / (d[i] * d[j]));
    let inv = scaled.cholesky()?.inverse();
    Some(DMatrix::from_fn(n, n, |i, j| inv[(i, j)] / (d[i] * d[j])))
}

/// The record with the estimated instrument errors removed.
fn corrected(record: &FlightRecord, theta: &Theta) -> FlightRecord {
    let mut c = record.clone();
    let shift = |x: &mut Vec<f64>, b: f64| x.iter_mut().for_each(|v| *v -= b);
    shift(&mut c.p, theta[0]);
    shift(&mut c.q, theta[1]);
    shift(&mut c.r, theta[2]);
    shift(&mut c.ax, theta[3]);
    shift(&mut c.ay, theta[4]);
    shift(&mut c.az, theta[5]);
    c.alpha
        .iter_mut()
        .for_each(|a| *a = (*a - theta[7]) / (1.0 + theta[6]));
    c.beta
        .iter_mut()
        .for_each(|b| *b = (*b - theta[9]) / (1.0 + theta[8]));
    shift(&mut c.airspeed, theta[10]);
    c
}
