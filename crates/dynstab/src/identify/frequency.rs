//! Frequency-domain equation error (Morelli; Klein & Morelli, *Aircraft System
//! Identification*, AIAA 2006, §7.3): the equations of [`super::equation_error`] written for
//! the finite Fourier transforms of the signals over a band of frequencies, and solved by
//! complex least squares.
//!
//! Transforms: x̃(ω) = ∫₀ᵀ x(t) e^{−iωt} dt by the trapezoidal rule on the samples (t from the
//! record's start), of every signal with its least-squares straight line removed (below).
//! Morelli, "High accuracy evaluation of the finite Fourier transform using sampled data", NASA
//! TM-110340, 1997, discusses the transform's accuracy; at the rigid-body frequencies of a
//! record sampled at 25 Hz or more the trapezoidal sum is accurate to well below the noise.
//!
//! Drift: a constant transforms to zero on the harmonics ω_k = 2πk/T of the record length T,
//! but a ramp b·t does not: its finite transform is i·b·T/ω at every harmonic, a 1/ω leakage
//! into the whole band, so a slow sensor drift (a vane, a gyro warming up) moves the estimates
//! by several standard errors. Every time-domain signal that enters the equations — each
//! coefficient and each regressor — therefore has its least-squares line a + b(t − t̄)
//! (trapezoid-weighted, over the record) removed before it is transformed. This is one linear
//! projection P applied to every signal, and a linear relation z = Σθ_j x_j gives
//! Pz = Σθ_j Px_j, so the parameters are unchanged while constants and linear drifts drop out
//! exactly, on any grid (not only the harmonics). Signals transformed by parts (below) have
//! the line of the differentiated signal itself removed, its moments ∫y dt and ∫y(t − t̄) dt
//! taken by parts too, so the same projection applies to them.
//!
//! What is transformed: the force coefficients CL, CD, CY and the regressors of
//! [`super::coefficients`] as computed in the time domain; the moment coefficients as their
//! coupling part (gyroscopic terms and the transfer to the moment reference point, computed in
//! the time domain) plus their angular-acceleration part s(t)·ẋ(t), x = Ixx p − Ixz r,
//! Iyy q, Izz r − Ixz p, s = 1/(q̄Sb), 1/(q̄Sc), 1/(q̄Sb), whose transform is taken without
//! differentiating the rates, by parts:
//!   FT(s ẋ) = iω·FT(s x) + [s x e^{−iωt}]₀ᵀ − FT(ṡ x),
//! the last term (small: q̄ changes slowly) with ṡ from the smoothed derivative of s. The α̇̂
//! and β̇̂ regressors (s = c/2V, b/2V, x = α, β) are transformed the same way.
//!
//! Least squares: θ̂ = [Re(X*X)]⁻¹ Re(X*z), Cov(θ̂) = s²[Re(X*X)]⁻¹,
//! s² = (z − Xθ̂)*(z − Xθ̂)/(m − n_p) over the m frequencies (Klein & Morelli eqs. 7.41–7.44).
//! The residuals at frequencies 1/T apart are nearly independent, so the default resolution
//! is 1/T; a finer grid gives correlated residuals and optimistic standard errors.
//!
//! Intercepts (CL0, CD0, Cm0) have no transform once the line is removed: free ones are held
//! at their a-priori values, left out of the estimates, and named in a warning.
//!
//! Fits ([`super::OutputFit`]) are of the transformed equations (real and imaginary parts
//! stacked), as the Fourier coefficients x̃/T, which have the unit of the coefficient: 1;
//! their whiteness has no meaning there.

use nalgebra::{DMatrix, DVector};

use super::coefficients::{
    MeasuredCoefficients, measured_coefficients, regressor_of, smoothed_derivative,
};
use super::equation_error::{
    assemble, coefficients_of, derivatives_of, in_model, least_squares, model_warnings,
};
use super::statistics::output_fit;
use super::{FlightRecord, Identification, Method, ModelStructure, check_excitation};
use crate::aero::derivatives::DragModel;
use crate::aircraft::Aircraft;
use crate::error::{Error, Result};

/// The frequency grid of the transforms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrequencyOptions {
    /// Band [low, high], Hz: the low edge at least 2/T (two cycles in the record), the high
    /// edge at most the Nyquist frequency 1/(2Δt).
    pub band_hz: [f64; 2],
    /// Spacing of the frequencies, Hz (`None`: the harmonics k/T of the record length T, on
    /// which constants transform to zero exactly).
    pub resolution_hz: Option<f64>,
}

impl Default for FrequencyOptions {
    /// 0.1–2 Hz (rigid-body modes of most aircraft), harmonics of the record length.
    fn default() -> Self {
        FrequencyOptions {
            band_hz: [0.1, 2.0],
            resolution_hz: None,
        }
    }
}

/// The frequencies (rad/s) of `options` for a record of duration `duration` and interval
/// `dt`; errors for an invalid band, a band above the Nyquist frequency or a record too short
/// for its low edge.
pub fn frequencies(
    options: &FrequencyOptions,
    duration: f64,
    dt: f64,
    source: &str,
) -> Result<Vec<f64>> {
    let [lo, hi] = options.band_hz;
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo < hi) {
        return Err(Error::Request(format!(
            "frequency band [{lo}, {hi}] Hz: it must be [low, high] with 0 < low < high"
        )));
    }
    let nyquist = 0.5 / dt;
    if hi > nyquist {
        return Err(Error::Request(format!(
            "frequency band up to {hi} Hz is above the record's Nyquist frequency {nyquist:.3} Hz \
             (sampled every {dt} s): lower the band's high edge"
        )));
    }
    if lo < 2.0 / duration {
        return Err(Error::parse(
            source,
            None,
            Some("t"),
            format!(
                "the record lasts {duration:.3} s, too short for a band from {lo} Hz: two cycles \
                 of the lowest frequency need at least {:.3} s (raise the band's low edge to \
                 {:.3} Hz or fly a longer record)",
                2.0 / lo,
                2.0 / duration
            ),
        ));
    }
    let hz: Vec<f64> = match options.resolution_hz {
        None => {
            let k0 = (lo * duration).ceil() as usize;
            let k1 = (hi * duration).floor() as usize;
            (k0..=k1).map(|k| k as f64 / duration).collect()
        }
        Some(df) => {
            if !(df.is_finite() && df > 0.0) {
                return Err(Error::Request(format!(
                    "frequency resolution {df} Hz: it must be positive"
                )));
            }
            let count = ((hi - lo) / df + 1e-9).floor() as usize;
            (0..=count).map(|k| lo + k as f64 * df).collect()
        }
    };
    Ok(hz
        .into_iter()
        .map(|f| 2.0 * std::f64::consts::PI * f)
        .collect())
}

/// A transform at every frequency of the grid, (re, im).
type Spectrum = Vec<(f64, f64)>;

/// Finite Fourier transforms at a fixed grid of frequencies, by the trapezoidal rule, of
/// signals with their least-squares straight line removed (module documentation, "Drift").
struct Transform {
    omega: Vec<f64>,
    /// cos ωt_i and −sin ωt_i times the trapezoid weights, per frequency.
    weights: Vec<(Vec<f64>, Vec<f64>)>,
    /// e^{−iωT}, per frequency.
    end: Vec<(f64, f64)>,
    /// The trapezoid weights h_i, s (the inner product of the straight-line fit).
    trapezoid: Vec<f64>,
    /// t_i − t̄ with t̄ = Σh t/Σh, s (the line's slope regressor, orthogonal to 1).
    centred: Vec<f64>,
    /// Σh and Σh(t − t̄)².
    moments: (f64, f64),
    /// The raw transforms of 1 and of t − t̄: what a removed line a + b(t − t̄) takes away.
    line: (Spectrum, Spectrum),
}

impl Transform {
    fn new(omega: Vec<f64>, n: usize, dt: f64) -> Transform {
        let trapezoid: Vec<f64> = (0..n)
            .map(|i| if i == 0 || i == n - 1 { 0.5 * dt } else { dt })
            .collect();
        let weights = omega
            .iter()
            .map(|w| {
                (0..n)
                    .map(|i| {
                        let (s, c) = (w * i as f64 * dt).sin_cos();
                        (trapezoid[i] * c, -trapezoid[i] * s)
                    })
                    .unzip()
            })
            .collect();
        let t_end = (n - 1) as f64 * dt;
        let end = omega
            .iter()
            .map(|w| {
                let (s, c) = (w * t_end).sin_cos();
                (c, -s)
            })
            .collect();
        let h_sum: f64 = trapezoid.iter().sum();
        let t_mean = trapezoid
            .iter()
            .enumerate()
            .map(|(i, h)| h * i as f64 * dt)
            .sum::<f64>()
            / h_sum;
        let centred: Vec<f64> = (0..n).map(|i| i as f64 * dt - t_mean).collect();
        let t_var: f64 = trapezoid.iter().zip(&centred).map(|(h, t)| h * t * t).sum();
        let mut transform = Transform {
            omega,
            weights,
            end,
            trapezoid,
            centred,
            moments: (h_sum, t_var),
            line: (Vec::new(), Vec::new()),
        };
        transform.line = (
            transform.raw(&vec![1.0; n]),
            transform.raw(&transform.centred),
        );
        transform
    }

    /// x̃ at every frequency, (re, im), of the samples as they are.
    fn raw(&self, x: &[f64]) -> Vec<(f64, f64)> {
        self.weights
            .iter()
            .map(|(c, s)| {
                let re = c.iter().zip(x).map(|(a, b)| a * b).sum();
                let im = s.iter().zip(x).map(|(a, b)| a * b).sum();
                (re, im)
            })
            .collect()
    }

    /// The transform of y − a − b(t − t̄) from y's raw transform and its moments
    /// ∫y dt, ∫y (t − t̄) dt: a = ∫y/∫1, b = ∫y(t − t̄)/∫(t − t̄)² (the least-squares line in
    /// the trapezoid inner product).
    fn detrended(&self, raw: Vec<(f64, f64)>, m0: f64, m1: f64) -> Vec<(f64, f64)> {
        let (a, b) = (m0 / self.moments.0, m1 / self.moments.1);
        raw.into_iter()
            .zip(self.line.0.iter().zip(&self.line.1))
            .map(|(y, (one, t))| (y.0 - a * one.0 - b * t.0, y.1 - a * one.1 - b * t.1))
            .collect()
    }

    /// The trapezoidal integrals ∫x dt and ∫x (t − t̄) dt.
    fn moments_of(&self, x: &[f64]) -> (f64, f64) {
        self.trapezoid
            .iter()
            .zip(&self.centred)
            .zip(x)
            .fold((0.0, 0.0), |(m0, m1), ((h, t), x)| {
                (m0 + h * x, m1 + h * t * x)
            })
    }

    /// The transform of x with its least-squares straight line removed, (re, im).
    fn of(&self, x: &[f64]) -> Vec<(f64, f64)> {
        let (m0, m1) = self.moments_of(x);
        self.detrended(self.raw(x), m0, m1)
    }

    /// The transform of y = s ẋ with its least-squares straight line removed, without
    /// differentiating x: by parts, FT(s ẋ) = iω FT(s x) + [s x e^{−iωt}]₀ᵀ − FT(ṡ x), and the
    /// line's moments likewise, ∫y = [s x]₀ᵀ − ∫ṡ x, ∫y(t − t̄) = [(t − t̄) s x]₀ᵀ −
    /// ∫(s + (t − t̄) ṡ) x (the ω = 0 values of the same identity, so the line removed is
    /// that of the y whose transform this is).
    fn of_scaled_derivative(&self, s: &[f64], x: &[f64], dt: f64) -> Vec<(f64, f64)> {
        let sx: Vec<f64> = s.iter().zip(x).map(|(a, b)| a * b).collect();
        let sdot = smoothed_derivative(s, dt);
        let sdx: Vec<f64> = sdot.iter().zip(x).map(|(a, b)| a * b).collect();
        let (a, b) = (self.raw(&sx), self.raw(&sdx));
        let (first, last) = (sx[0], sx[sx.len() - 1]);
        let raw = (0..self.omega.len())
            .map(|k| {
                let w = self.omega[k];
                let (ec, es) = self.end[k];
                (
                    -w * a[k].1 + last * ec - first - b[k].0,
                    w * a[k].0 + last * es - b[k].1,
                )
            })
            .collect();
        let (t0, t1) = (self.centred[0], self.centred[self.centred.len() - 1]);
        let (sdx0, sdx1) = self.moments_of(&sdx);
        let (sx0, _) = self.moments_of(&sx);
        let m0 = last - first - sdx0;
        let m1 = t1 * last - t0 * first - sx0 - sdx1;
        self.detrended(raw, m0, m1)
    }
}

/// The transformed regressors and coefficients one identification needs.
struct Spectra<'a> {
    transform: Transform,
    measured: &'a MeasuredCoefficients,
    record: &'a FlightRecord,
    aircraft: &'a Aircraft,
    dt: f64,
}

impl Spectra<'_> {
    /// The transform of a regressor (by its suffix; `None`: the constant 1).
    fn regressor(&self, suffix: Option<&str>) -> Vec<(f64, f64)> {
        let (b, c) = (self.aircraft.reference.span, self.aircraft.reference.chord);
        let r = self.record;
        match suffix {
            // Zero: the constant is its own straight line.
            None => self.transform.of(&vec![1.0; r.len()]),
            Some("alphadot") => {
                let s: Vec<f64> = r.airspeed.iter().map(|v| c / (2.0 * v)).collect();
                self.transform.of_scaled_derivative(&s, &r.alpha, self.dt)
            }
            Some("betadot") => {
                let s: Vec<f64> = r.airspeed.iter().map(|v| b / (2.0 * v)).collect();
                self.transform.of_scaled_derivative(&s, &r.beta, self.dt)
            }
            Some(name) => self.measured.regressors.get(name).map_or_else(
                || vec![(0.0, 0.0); self.transform.omega.len()],
                |x| self.transform.of(x),
            ),
        }
    }

    /// The transform of a measured coefficient.
    fn coefficient(&self, name: &str) -> Vec<(f64, f64)> {
        let m = self.measured;
        let mp = &self.aircraft.mass;
        let (area, b, c) = (
            self.aircraft.reference.area,
            self.aircraft.reference.span,
            self.aircraft.reference.chord,
        );
        let r = self.record;
        let (k, length, x): (usize, f64, Vec<f64>) = match name {
            "Cl" => (
                0,
                b,
                r.p.iter()
                    .zip(&r.r)
                    .map(|(p, rr)| mp.Ixx * p - mp.Ixz * rr)
                    .collect(),
            ),
            "Cm" => (1, c, r.q.iter().map(|q| mp.Iyy * q).collect()),
            "Cn" => (
                2,
                b,
                r.r.iter()
                    .zip(&r.p)
                    .map(|(rr, p)| mp.Izz * rr - mp.Ixz * p)
                    .collect(),
            ),
            // Invariant: the other names are force coefficients `coefficient` knows.
            _ => return self.transform.of(m.coefficient(name).unwrap_or(&[])),
        };
        let s: Vec<f64> = m
            .dynamic_pressure
            .iter()
            .map(|q| 1.0 / (q * area * length))
            .collect();
        let coupling = self.transform.of(&m.moment_coupling[k]);
        let acceleration = self.transform.of_scaled_derivative(&s, &x, self.dt);
        coupling
            .iter()
            .zip(&acceleration)
            .map(|(a, b)| (a.0 + b.0, a.1 + b.1))
            .collect()
    }
}

/// Is `name` an intercept (regressor 1)?
fn is_intercept(name: &str) -> bool {
    regressor_of(name).is_none()
}

/// Frequency-domain equation-error identification of the structure's free derivatives (module
/// documentation). Free intercepts are held at their a-priori values with a warning.
pub fn identify(
    record: &FlightRecord,
    aircraft: &Aircraft,
    structure: &ModelStructure,
    options: &FrequencyOptions,
) -> Result<Identification> {
    structure.validate()?;
    check_excitation(record, structure)?;
    let measured = measured_coefficients(record, aircraft)?;
    let dt = record.dt();
    let omega = frequencies(options, record.duration(), dt, &record.source)?;
    let m = omega.len();
    let spectra = Spectra {
        transform: Transform::new(omega, record.len(), dt),
        measured: &measured,
        record,
        aircraft,
        dt,
    };
    let mut warnings = measured.notes.clone();
    warnings.extend(model_warnings(structure));
    let intercepts: Vec<&str> = structure
        .free
        .iter()
        .map(String::as_str)
        .filter(|n| is_intercept(n))
        .collect();
    if !intercepts.is_empty() {
        warnings.push(format!(
            "{} cannot be identified in the frequency domain (a constant has no transform at \
             nonzero frequency): held at the a-priori value and left out of the estimates (use \
             the time-domain equation error or output error for them)",
            intercepts.join(", ")
        ));
    }
    let mut results = Vec::new();
    for coefficient in coefficients_of(structure.axes) {
        let free: Vec<(usize, &str)> = structure
            .free_of(coefficient)
            .into_iter()
            .filter(|(_, n)| !is_intercept(n))
            .collect();
        if free.is_empty() {
            continue;
        }
        if m <= free.len() {
            return Err(Error::Request(format!(
                "frequency domain, {coefficient}: {m} frequencies in the band cannot determine \
                 {} parameters with error estimates (widen the band or refine the resolution)",
                free.len()
            )));
        }
        let z = fixed_removed(coefficient, &spectra, structure);
        let columns: Vec<Vec<(f64, f64)>> = free
            .iter()
            .map(|(_, n)| spectra.regressor(regressor_of(n)))
            .collect();
        // Stacked real and imaginary parts: XᵀX = Re(X*X), Xᵀz = Re(X*z).
        let x = DMatrix::from_fn(2 * m, free.len(), |i, j| {
            let v = columns[j][i % m];
            if i < m { v.0 } else { v.1 }
        });
        let zs = DVector::from_fn(2 * m, |i, _| if i < m { z[i].0 } else { z[i % m].1 });
        let names: Vec<&str> = free.iter().map(|f| f.1).collect();
        let ls = least_squares(&x, &zs, &names, &format!("frequency domain, {coefficient}"))?;
        let s2 = ls.residuals.norm_squared() / (m - free.len()) as f64;
        let cov = &ls.inverse * s2;
        // Fourier coefficients x̃/T: dimensionless, like the coefficient (x̃ is in s).
        let duration = record.duration();
        let measured_stacked: Vec<f64> = {
            let c = spectra.coefficient(coefficient);
            c.iter()
                .map(|v| v.0)
                .chain(c.iter().map(|v| v.1))
                .map(|v| v / duration)
                .collect()
        };
        let residuals: Vec<f64> = ls.residuals.iter().map(|v| v / duration).collect();
        let fit = output_fit(coefficient, "1", &measured_stacked, &residuals);
        results.push((free.iter().map(|f| f.0).collect(), ls.theta, cov, fit));
    }
    Ok(assemble(Method::Frequency, structure, results, warnings))
}

/// z̃ = C̃ − Σ_fixed θ x̃ for one coefficient (intercepts included at their a-priori values:
/// zero on the harmonic grid).
fn fixed_removed(
    coefficient: &str,
    spectra: &Spectra,
    structure: &ModelStructure,
) -> Vec<(f64, f64)> {
    let a = &structure.a_priori;
    let mut z = spectra.coefficient(coefficient);
    for name in derivatives_of(coefficient) {
        let free = structure.free.iter().any(|f| f == name) && !is_intercept(name);
        if free || !in_model(a, name) {
            continue;
        }
        let value = a.get(name).unwrap_or(0.0);
        if value == 0.0 {
            continue;
        }
        let x = spectra.regressor(regressor_of(name));
        for (zk, xk) in z.iter_mut().zip(&x) {
            zk.0 -= value * xk.0;
            zk.1 -= value * xk.1;
        }
    }
    if coefficient == "CD"
        && let DragModel::Polar {
            oswald,
            aspect_ratio,
        } = a.drag_model()
    {
        let m = spectra.measured;
        let k = 1.0 / (std::f64::consts::PI * oswald * aspect_ratio);
        let polar: Vec<f64> = (0..m.lift.len())
            .map(|i| {
                let cl = m.lift[i] - a.CL_alphadot * m.regressors.alphadot_hat[i];
                k * cl * cl
            })
            .collect();
        for (zk, xk) in z.iter_mut().zip(&spectra.transform.of(&polar)) {
            zk.0 -= xk.0;
            zk.1 -= xk.1;
        }
    }
    z
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_transform_of_a_sine_on_a_harmonic_is_half_its_length() {
        // x = sin ω0 t over T = 10 s at ω0 = 2π·0.5: ∫ sin ω0 t e^{−iω0 t} dt = −iT/2.
        let (dt, n) = (0.01, 1001);
        let w0 = 2.0 * std::f64::consts::PI * 0.5;
        let t = Transform::new(vec![w0], n, dt);
        let x: Vec<f64> = (0..n).map(|i| (w0 * i as f64 * dt).sin()).collect();
        let f = t.raw(&x)[0];
        assert!(f.0.abs() < 1e-12 && (f.1 + 5.0).abs() < 1e-12, "{f:?}");
        // And a constant transforms to zero there.
        let c = t.raw(&vec![3.0; n])[0];
        assert!(c.0.abs() < 1e-12 && c.1.abs() < 1e-12, "{c:?}");
    }

    #[test]
    fn a_straight_line_is_removed_and_the_rest_kept_on_any_grid() {
        // Off the harmonics (0.37 Hz over 10 s) a ramp leaks into the raw transform; the
        // detrended transform of sin + a + bt is that of sin with its own line removed, and
        // the line alone transforms to zero.
        let (dt, n) = (0.01, 1001);
        let w = 2.0 * std::f64::consts::PI * 0.37;
        let t = Transform::new(vec![w, 3.0], n, dt);
        let ts: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
        let line: Vec<f64> = ts.iter().map(|t| 0.3 - 0.05 * t).collect();
        let raw = t.raw(&line)[0];
        assert!(raw.0.hypot(raw.1) > 0.1, "{raw:?}");
        for f in t.of(&line) {
            assert!(f.0.abs() < 1e-12 && f.1.abs() < 1e-12, "{f:?}");
        }
        let sine: Vec<f64> = ts.iter().map(|t| (w * t).sin()).collect();
        let sum: Vec<f64> = sine.iter().zip(&line).map(|(a, b)| a + b).collect();
        for (a, b) in t.of(&sum).iter().zip(&t.of(&sine)) {
            assert!((a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12);
        }
    }

    #[test]
    fn the_derivative_transform_matches_the_transform_of_the_derivative() {
        // x = cos(1.3 t) + 0.2 t, s = 1 + 0.1 t: s ẋ known in closed form.
        let (dt, n) = (0.01, 1201);
        let t = Transform::new(vec![1.0, 3.0], n, dt);
        let ts: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
        let x: Vec<f64> = ts.iter().map(|t| (1.3 * t).cos() + 0.2 * t).collect();
        let s: Vec<f64> = ts.iter().map(|t| 1.0 + 0.1 * t).collect();
        let sxd: Vec<f64> = ts
            .iter()
            .map(|t| (1.0 + 0.1 * t) * (-1.3 * (1.3 * t).sin() + 0.2))
            .collect();
        let a = t.of_scaled_derivative(&s, &x, dt);
        let b = t.of(&sxd);
        // Both sides are trapezoidal sums: they differ by the Euler–Maclaurin end terms
        // (Δt²/12)·|f'| at each end, f = s ẋ e^{−iωt}: about 1e-4 at ω = 3 here.
        for k in 0..2 {
            assert!(
                (a[k].0 - b[k].0).abs() < 3e-4 && (a[k].1 - b[k].1).abs() < 3e-4,
                "{a:?} {b:?}"
            );
        }
    }
}
