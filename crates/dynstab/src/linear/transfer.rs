//! Single-input single-output transfer functions G(s) = c (sI − A)⁻¹ b + d in factored form
//! K Π(s − zᵢ)/Π(s − pᵢ), their frequency response (Bode) and step / impulse responses.
//!
//! Poles are the eigenvalues of A. Zeros come from the numerator polynomial
//! N(s) = det(sI − A + b c) − det(sI − A) + d det(sI − A), which follows from
//! det(sI − A + b c) = det(sI − A)(1 + c (sI − A)⁻¹ b); its roots are the eigenvalues of its
//! companion matrix. Time responses use the exact zero-order-hold discretisation
//! exp([[A, b], [0, 0]] Δt) (scaling and squaring with a Taylor series), so a step response is
//! exact at the sample times.

use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;

use super::modes::eigen;
use super::state_space::Siso;
use crate::error::{Error, Result};
use crate::numerics::expm::expm;

/// A factored transfer function.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransferFunction {
    /// Input name.
    pub input: String,
    /// Output name.
    pub output: String,
    /// Poles [re, im], 1/s.
    pub poles: Vec<[f64; 2]>,
    /// Finite zeros [re, im], 1/s.
    pub zeros: Vec<[f64; 2]>,
    /// Gain K of the factored form (leading numerator coefficient), output units per input
    /// unit times s^(poles − zeros).
    pub gain: f64,
    /// Steady-state (DC) gain G(0); `None` when A has a pole at the origin.
    pub dc_gain: Option<f64>,
    /// Numerator coefficients, highest power first.
    pub numerator: Vec<f64>,
    /// Denominator coefficients (monic), highest power first.
    pub denominator: Vec<f64>,
}

/// Largest pole magnitude, 1/s, for which a transfer function is formed: aircraft modes lie
/// below 10³ 1/s, and beyond 10⁶ the factored polynomial's round-off hides the numerator.
pub const MAX_POLE_MAGNITUDE: f64 = 1e6;

/// Monic polynomial with the given roots, highest power first (real parts kept: the roots
/// come in conjugate pairs).
fn poly_from_roots(roots: &[Complex<f64>]) -> Vec<f64> {
    let mut c = vec![Complex::new(1.0, 0.0)];
    for r in roots {
        let mut next = vec![Complex::new(0.0, 0.0); c.len() + 1];
        for (k, ck) in c.iter().enumerate() {
            next[k] += ck;
            next[k + 1] -= ck * r;
        }
        c = next;
    }
    c.iter().map(|z| z.re).collect()
}

/// Roots of a polynomial (highest power first, leading coefficient non-zero).
fn roots(coeffs: &[f64]) -> Result<Vec<Complex<f64>>> {
    let n = coeffs.len() - 1;
    if n == 0 {
        return Ok(Vec::new());
    }
    let lead = coeffs[0];
    let mut comp = DMatrix::zeros(n, n);
    for j in 0..n {
        comp[(0, j)] = -coeffs[j + 1] / lead;
    }
    for i in 1..n {
        comp[(i, i - 1)] = 1.0;
    }
    Ok(eigen(&comp)?.into_iter().map(|e| e.0).collect())
}

fn to_pairs(v: &[Complex<f64>]) -> Vec<[f64; 2]> {
    v.iter().map(|c| [c.re, c.im]).collect()
}

impl TransferFunction {
    /// Builds the factored transfer function of a SISO channel.
    pub fn from_siso(sys: &Siso) -> Result<TransferFunction> {
        let n = sys.order();
        let poles: Vec<Complex<f64>> = eigen(&sys.a)?.into_iter().map(|e| e.0).collect();
        let b = DVector::from_column_slice(&sys.b);
        let c = DVector::from_column_slice(&sys.c);
        let abc = &sys.a - &b * c.transpose();
        let closed: Vec<Complex<f64>> = eigen(&abc)?.into_iter().map(|e| e.0).collect();
        let den = poly_from_roots(&poles);
        let cl = poly_from_roots(&closed);
        // Poles far beyond any aircraft's (an absurd derivative, e.g. Cn_r = 1e200) make the
        // coefficients overflow or cancel to nothing: say so, rather than "identically zero".
        let largest = poles.iter().map(|p| p.norm()).fold(0.0f64, f64::max);
        if den.iter().chain(&cl).any(|v| !v.is_finite())
            || largest.is_nan()
            || largest > MAX_POLE_MAGNITUDE
        {
            return Err(Error::Numerical(format!(
                "the transfer function from {} to {} cannot be formed: its poles reach |s| = \
                 {largest:.3e} 1/s, beyond {MAX_POLE_MAGNITUDE:.0e} (a derivative or mass \
                 property of the aircraft is far out of range)",
                sys.input, sys.output
            )));
        }
        // N = cl − den + d·den; coefficients within round-off of cancellation are zero.
        let mut num: Vec<f64> = (0..=n)
            .map(|k| {
                let v = cl[k] - den[k] + sys.d * den[k];
                let scale = cl[k].abs() + den[k].abs() * (1.0 + sys.d.abs());
                if v.abs() <= 1e-10 * scale { 0.0 } else { v }
            })
            .collect();
        while num.len() > 1 && num[0] == 0.0 {
            num.remove(0);
        }
        if num.iter().all(|&v| v == 0.0) {
            return Err(Error::InvalidInput(format!(
                "the transfer function from {} to {} is identically zero: this output does not \
                 respond to this input",
                sys.input, sys.output
            )));
        }
        let zeros = roots(&num)?;
        let gain = num[0];
        let dc_gain = (den[n] != 0.0
            && den[n].abs() > 1e-14 * den.iter().map(|v| v.abs()).fold(0.0, f64::max))
        .then(|| num[num.len() - 1] / den[n]);
        Ok(TransferFunction {
            input: sys.input.clone(),
            output: sys.output.clone(),
            poles: to_pairs(&poles),
            zeros: to_pairs(&zeros),
            gain,
            dc_gain,
            numerator: num,
            denominator: den,
        })
    }

    /// G(s) from the factored form.
    pub fn evaluate(&self, s: Complex<f64>) -> Complex<f64> {
        let mut g = Complex::new(self.gain, 0.0);
        for z in &self.zeros {
            g *= s - Complex::new(z[0], z[1]);
        }
        for p in &self.poles {
            g /= s - Complex::new(p[0], p[1]);
        }
        g
    }

    /// Frequency response at the angular frequencies `omegas` (rad/s, positive, increasing),
    /// phase unwrapped continuously from the first point (taken in (−180°, 180°]).
    pub fn bode(&self, omegas: &[f64]) -> Result<Vec<BodePoint>> {
        let mut out: Vec<BodePoint> = Vec::with_capacity(omegas.len());
        for &w in omegas {
            if !(w.is_finite() && w > 0.0) {
                return Err(Error::InvalidInput(format!(
                    "Bode frequencies must be positive and finite, got {w}"
                )));
            }
            let g = self.evaluate(Complex::new(0.0, w));
            if !(g.re.is_finite() && g.im.is_finite()) {
                return Err(Error::Numerical(format!(
                    "singular system: {} → {} has a pole on the imaginary axis at ω = {w} rad/s",
                    self.input, self.output
                )));
            }
            let mut phase = g.arg().to_degrees();
            if let Some(prev) = out.last() {
                phase += 360.0 * ((prev.phase_deg - phase) / 360.0).round();
            }
            out.push(BodePoint {
                omega_rad_s: w,
                magnitude: g.norm(),
                magnitude_db: 20.0 * g.norm().log10(),
                phase_deg: phase,
            });
        }
        Ok(out)
    }

    /// Angular-frequency range covering the poles and zeros: a decade below the slowest
    /// non-zero corner to a decade above the fastest, rad/s.
    pub fn default_range(&self) -> (f64, f64) {
        let moduli: Vec<f64> = self
            .poles
            .iter()
            .chain(&self.zeros)
            .map(|p| p[0].hypot(p[1]))
            .collect();
        // A root at the origin comes out of the polynomial root finder as ±√ε-sized noise (a
        // double zero of crosswind → r at 1.6e-9 rad/s): roots below 1e-6 of the largest corner
        // are taken as at the origin, so they do not drag the range down to 1e-10 rad/s.
        let largest = moduli.iter().copied().fold(0.0, f64::max);
        let corners: Vec<f64> = moduli
            .into_iter()
            .filter(|&m| m > 1e-9 && m > 1e-6 * largest)
            .collect();
        let lo = corners.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = corners.iter().copied().fold(0.0, f64::max);
        if lo.is_finite() && hi > 0.0 {
            (lo / 10.0, hi * 10.0)
        } else {
            (0.01, 100.0)
        }
    }
}

/// One frequency-response point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BodePoint {
    /// Angular frequency, rad/s.
    pub omega_rad_s: f64,
    /// |G(jω)| in output units per input unit.
    pub magnitude: f64,
    /// 20 log10 |G|, dB.
    pub magnitude_db: f64,
    /// arg G(jω), degrees, unwrapped.
    pub phase_deg: f64,
}

/// `n` logarithmically spaced values from `lo` to `hi` inclusive.
pub fn log_space(lo: f64, hi: f64, n: usize) -> Result<Vec<f64>> {
    if !(lo > 0.0 && hi > lo && lo.is_finite() && hi.is_finite()) || n < 2 {
        return Err(Error::InvalidInput(format!(
            "frequency range must satisfy 0 < low < high with at least 2 points \
             (got {lo}..{hi}, {n} points)"
        )));
    }
    let (a, b) = (lo.log10(), hi.log10());
    Ok((0..n)
        .map(|k| 10f64.powf(a + (b - a) * k as f64 / (n - 1) as f64))
        .collect())
}

/// A time response of a SISO channel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeResponse {
    /// Times, s.
    pub t: Vec<f64>,
    /// Output values (output units per unit input step, or per unit impulse area).
    pub y: Vec<f64>,
}

/// Which standard input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ResponseKind {
    /// Unit step at t = 0.
    Step,
    /// Unit impulse at t = 0 (the d·δ(t) feed-through term is not represented).
    Impulse,
}

/// Step or impulse response of `sys` from 0 to `t_end` with samples every `dt` seconds.
pub fn time_response(sys: &Siso, kind: ResponseKind, t_end: f64, dt: f64) -> Result<TimeResponse> {
    if !(dt > 0.0 && t_end > 0.0 && dt.is_finite() && t_end.is_finite()) {
        return Err(Error::InvalidInput(format!(
            "time response needs positive t_end and dt (got {t_end}, {dt})"
        )));
    }
    let steps = (t_end / dt).round() as usize;
    if steps > 10_000_000 {
        return Err(Error::InvalidInput(format!(
            "time response of {steps} samples is too long; increase dt"
        )));
    }
    let n = sys.order();
    let mut aug = DMatrix::zeros(n + 1, n + 1);
    aug.view_mut((0, 0), (n, n)).copy_from(&sys.a);
    for i in 0..n {
        aug[(i, n)] = sys.b[i];
    }
    let phi_aug = expm(&(aug * dt));
    let phi = phi_aug.view((0, 0), (n, n)).into_owned();
    let gamma = DVector::from_fn(n, |i, _| phi_aug[(i, n)]);
    let c = DVector::from_column_slice(&sys.c);
    let (mut x, u, d) = match kind {
        ResponseKind::Step => (DVector::zeros(n), 1.0, sys.d),
        ResponseKind::Impulse => (DVector::from_column_slice(&sys.b), 0.0, 0.0),
    };
    let mut t = Vec::with_capacity(steps + 1);
    let mut y = Vec::with_capacity(steps + 1);
    for k in 0..=steps {
        t.push(k as f64 * dt);
        y.push(c.dot(&x) + d * u);
        x = &phi * x + &gamma * u;
    }
    if y.iter().any(|v| !v.is_finite()) {
        return Err(Error::Numerical(
            "time response overflowed (strongly unstable system over a long time)".into(),
        ));
    }
    Ok(TimeResponse { t, y })
}
