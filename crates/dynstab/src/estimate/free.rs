//! Free oscillation in yaw on a spring rig (the V-tail UAV thesis (UTM), ch. 3.5–3.6).
//!
//! The model is held at an initial yaw angle and released; the record `t, psi` is a damped
//! oscillation. After the release is located, the damped sinusoid
//!
//! ```text
//! ψ(t) = e^(−σt')·(B sin ωd t' + C cos ωd t') + D,   t' = t − t_release,
//! ```
//!
//! (equivalently A e^(−ζωn t') sin(ωd t' + φ) + offset, with σ = ζωn, ωn = √(σ² + ωd²)) is
//! fitted by nonlinear least squares (Levenberg–Marquardt on the five parameters, analytic
//! Jacobian, 5×5 normal equations). The logarithmic decrement of the successive half-cycle peaks,
//! δ = σ·2π/ωd and ζ = δ/√(4π² + δ²), is a cross-check.
//!
//! Rig model, I ψ̈ + c ψ̇ + k ψ = N_aero with β = −ψ, r = ψ̇, N_aero = N_β β + N_r r:
//! wind-off k = I ωn_off², c = 2Iζ_off ωn_off; wind-on N_β = I ωn_on² − k and
//! N_r = c − 2Iζ_on ωn_on. Then Cn_beta = N_β/(q̄Sb), Cn_r = N_r·2U/(q̄Sb²) and the reduced
//! frequency is ωd·b/(2U), based on the span b.
//!
//! Pivot shift: with the pivot moved a distance d aft of the first (reference) pivot, the
//! reference point moves sideways at r·d, so β_ref = −ψ + r d/U, and the side force acts with
//! arm d about the new pivot. The apparent derivatives about pivot 2 are
//! Cn_beta,2 = Cn_beta + (d/b) Cy_beta and
//! Cn_r,2 = Cn_r + 2(d/b) Cn_beta + (d/b) Cy_r + 2(d/b)² Cy_beta, which give Cy_beta and Cy_r.

use std::f64::consts::PI;

use nalgebra::Vector5;
use serde::Serialize;

use super::uniform_step;
use crate::error::{Error, Result, require_positive};
use crate::numerics::least_squares::{index_slope, line_slope};
use crate::numerics::levenberg_marquardt::{LmSummary, levenberg_marquardt};

/// Release threshold as a fraction of the record's range (peak to peak): the model has left its
/// held angle once it moved by more than this (or by six hold-noise standard deviations).
pub const RELEASE_FRACTION: f64 = 0.02;

/// A fitted damped sinusoid. Angles (amplitude, offset) are in degrees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DampedFit {
    /// Damped frequency ωd/2π, Hz.
    pub frequency_hz: f64,
    /// Damped circular frequency ωd, rad/s.
    pub damped_frequency_rad_s: f64,
    /// Natural frequency ωn = √(σ² + ωd²), rad/s.
    pub natural_frequency_rad_s: f64,
    /// Damping ratio ζ = σ/ωn.
    pub damping_ratio: f64,
    /// Amplitude A at the release, deg.
    #[serde(rename = "amplitude_deg")]
    pub amplitude: f64,
    /// RMS residual of the fit, deg.
    #[serde(rename = "fit_rms_deg")]
    pub fit_rms: f64,
    /// Decay rate σ = ζωn, 1/s.
    pub decay_rate_per_s: f64,
    /// Phase φ at the release, rad.
    pub phase_rad: f64,
    /// Offset (equilibrium angle), deg.
    #[serde(rename = "offset_deg")]
    pub offset: f64,
    /// Release time, s (first sample that has left the held angle).
    pub release_time_s: f64,
    /// Samples fitted (from the release on).
    pub samples_fitted: usize,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
    /// Logarithmic decrement per cycle from the half-cycle peaks, when ≥ 3 peaks stand out of
    /// the noise.
    pub log_decrement: Option<f64>,
    /// ζ = δ/√(4π² + δ²) from the logarithmic decrement.
    pub damping_ratio_log_decrement: Option<f64>,
}

/// Index of the release: the first sample that differs from the held angle (mean of the first
/// samples) by more than [`RELEASE_FRACTION`] of the range or six hold-noise deviations.
pub fn find_release(psi: &[f64]) -> usize {
    let m = (psi.len() / 20).clamp(1, 20);
    let hold = psi[..m].iter().sum::<f64>() / m as f64;
    let noise = (psi[..m].iter().map(|v| (v - hold).powi(2)).sum::<f64>() / m as f64).sqrt();
    let (lo, hi) = psi
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    let threshold = (RELEASE_FRACTION * (hi - lo)).max(6.0 * noise);
    psi.iter()
        .position(|v| (v - hold).abs() > threshold)
        .unwrap_or(0)
}

/// Fits a free-oscillation record: `t` in s, `psi` in rad. `source` names it in messages.
pub fn fit_free_oscillation(source: &str, t: &[f64], psi: &[f64]) -> Result<DampedFit> {
    if t.len() < 16 {
        return Err(Error::Data(format!(
            "{source}: {} samples is far too short for a free-oscillation record",
            t.len()
        )));
    }
    let dt = uniform_step(t, source, "t")?;
    let (lo, hi) = psi
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    if hi - lo <= 1e-12 * hi.abs().max(lo.abs()).max(1e-300) {
        return Err(Error::Data(format!(
            "{source}: 'psi' is constant: the record does not oscillate"
        )));
    }
    let i_rel = find_release(psi);
    let t0 = t[i_rel];
    let tt: Vec<f64> = t[i_rel..].iter().map(|v| v - t0).collect();
    let y = &psi[i_rel..];
    let (sigma0, omega0) = initial_decay_and_frequency(source, t0, &tt, y, dt)?;
    let mut p = initial_linear(&tt, y, sigma0, omega0);
    let lm = levenberg_marquardt(y.len(), |i, p| residual(tt[i], y[i], p), &mut p).map_err(
        |e| match e {
            Error::Numerical(m) => Error::Numerical(format!("{source}: damped-sinusoid fit: {m}")),
            other => other,
        },
    )?;
    damped_fit(source, &tt, y, &p, lm, t0)
}

/// First estimates of the decay rate σ (1/s) and the damped frequency ωd (rad/s) after the
/// release at `t0`: the period from the crossings of the mean level (with a ±10 % band
/// against noise), σ from the straight-line decay of ln|peak| between them.
fn initial_decay_and_frequency(
    source: &str,
    t0: f64,
    tt: &[f64],
    y: &[f64],
    dt: f64,
) -> Result<(f64, f64)> {
    let level = y.iter().sum::<f64>() / y.len() as f64;
    let crossings = level_crossings(tt, y, level, dt);
    if crossings.len() < 3 {
        return Err(Error::Data(format!(
            "{source}: no oscillation found after the release at t = {t0:.4} s (only {} \
             crossing(s) of the mean angle, at least 3 needed for one cycle): the record is \
             overdamped, not oscillating, or shorter than one cycle",
            crossings.len()
        )));
    }
    let omega0 = PI / index_slope(&crossings);
    let mut peak_t = Vec::new();
    let mut peak_ln = Vec::new();
    for w in crossings.windows(2) {
        let (ia, ib) = (
            tt.partition_point(|&v| v < w[0]),
            tt.partition_point(|&v| v < w[1]),
        );
        if let Some((i, v)) = (ia..ib)
            .map(|i| (i, (y[i] - level).abs()))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            && v > 0.0
        {
            peak_t.push(tt[i]);
            peak_ln.push(v.ln());
        }
    }
    let sigma0 = if peak_t.len() >= 2 {
        -line_slope(&peak_t, &peak_ln)
    } else {
        0.0
    };
    Ok((sigma0, omega0))
}

/// Times at which `y` crosses `level`, counted only when it passes from one side of a band of
/// ±10 % of the largest deviation to the other; each time is the linear interpolation of the
/// last sign change before the band was left.
fn level_crossings(tt: &[f64], y: &[f64], level: f64, dt: f64) -> Vec<f64> {
    let dev_max = y.iter().map(|v| (v - level).abs()).fold(0.0, f64::max);
    let band = 0.1 * dev_max;
    let mut crossings = Vec::new();
    let mut side = 0i8; // +1 above level + band, −1 below level − band
    for i in 0..y.len() {
        let d = y[i] - level;
        let s = if d > band {
            1
        } else if d < -band {
            -1
        } else {
            0
        };
        if s != 0 && side != 0 && s != side {
            // Crossed: locate the last sign change of (y − level) before i.
            let mut j = i;
            while j > 0 && (y[j - 1] - level).signum() == (y[i] - level).signum() {
                j -= 1;
            }
            let j = j.max(1);
            let (a, b) = (y[j - 1] - level, y[j] - level);
            let f = if b != a { -a / (b - a) } else { 0.0 };
            crossings.push(tt[j - 1] + f.clamp(0.0, 1.0) * dt);
        }
        if s != 0 {
            side = s;
        }
    }
    crossings
}

/// The damped-sinusoid result from the fitted parameters p = [B, C, σ, ωd, D], refusing a fit
/// without oscillation or one whose residual is a large part of the amplitude.
fn damped_fit(
    source: &str,
    tt: &[f64],
    y: &[f64],
    p: &Vector5<f64>,
    lm: LmSummary,
    t0: f64,
) -> Result<DampedFit> {
    let rms = lm.rms;
    let (mut b, c, sigma, mut wd, d) = (p[0], p[1], p[2], p[3], p[4]);
    if wd < 0.0 {
        // sin is odd: (B, −ωd) ≡ (−B, ωd).
        wd = -wd;
        b = -b;
    }
    if wd <= 0.0 || !wd.is_finite() {
        return Err(Error::Data(format!(
            "{source}: the fit found no oscillation (damped frequency {wd})"
        )));
    }
    let amplitude = b.hypot(c);
    if rms > 0.3 * amplitude {
        return Err(Error::Data(format!(
            "{source}: the record is not a damped sinusoid: fit RMS {:.3e} deg is {:.0} % of the \
             amplitude",
            rms.to_degrees(),
            100.0 * rms / amplitude
        )));
    }
    let wn = sigma.hypot(wd);
    let phase = c.atan2(b);
    let log_decrement = log_decrement(tt, y, d, wd, phase, rms);
    Ok(DampedFit {
        frequency_hz: wd / (2.0 * PI),
        damped_frequency_rad_s: wd,
        natural_frequency_rad_s: wn,
        damping_ratio: sigma / wn,
        amplitude: amplitude.to_degrees(),
        fit_rms: rms.to_degrees(),
        decay_rate_per_s: sigma,
        phase_rad: phase,
        offset: d.to_degrees(),
        release_time_s: t0,
        samples_fitted: y.len(),
        iterations: lm.iterations,
        log_decrement,
        damping_ratio_log_decrement: log_decrement
            .map(|delta| delta / (4.0 * PI * PI + delta * delta).sqrt()),
    })
}

/// With σ and ωd fixed the model is linear in B, C, D: solve that 3×3 problem for a start.
fn initial_linear(t: &[f64], y: &[f64], sigma: f64, omega: f64) -> Vector5<f64> {
    let mut ata = nalgebra::Matrix3::<f64>::zeros();
    let mut aty = nalgebra::Vector3::<f64>::zeros();
    for (&ti, &yi) in t.iter().zip(y) {
        let e = (-sigma * ti).exp();
        let (s, c) = (omega * ti).sin_cos();
        let row = nalgebra::Vector3::new(e * s, e * c, 1.0);
        ata += row * row.transpose();
        aty += row * yi;
    }
    let sol = ata
        .cholesky()
        .map(|ch| ch.solve(&aty))
        .unwrap_or_else(|| nalgebra::Vector3::new(0.0, y[0], 0.0));
    Vector5::new(sol[0], sol[1], sigma, omega, sol[2])
}

/// Residual y − ψ(t) of the model ψ = e^(−σt)(B sin ωd t + C cos ωd t) + D and its gradient
/// with respect to p = [B, C, σ, ωd, D].
#[inline]
fn residual(t: f64, y: f64, p: &Vector5<f64>) -> (f64, Vector5<f64>) {
    let e = (-p[2] * t).exp();
    let (s, c) = (p[3] * t).sin_cos();
    let osc = p[0] * s + p[1] * c;
    let f = e * osc + p[4];
    // ∂ψ/∂p; the residual's gradient is its negative.
    let model_gradient = Vector5::new(
        e * s,
        e * c,
        -t * e * osc,
        t * e * (p[0] * c - p[1] * s),
        1.0,
    );
    (y - f, -model_gradient)
}

/// Logarithmic decrement per cycle from the half-cycle extrema of y − D located between the
/// fitted zero crossings and refined by a parabola through three samples. Peaks within ten
/// fit-RMS of zero are ignored; `None` with fewer than three usable peaks.
fn log_decrement(t: &[f64], y: &[f64], d: f64, wd: f64, phase: f64, rms: f64) -> Option<f64> {
    let t_end = *t.last()?;
    let mut m = (phase / PI).ceil();
    let mut ks = Vec::new();
    let mut lns = Vec::new();
    loop {
        let za = (m * PI - phase) / wd;
        let zb = ((m + 1.0) * PI - phase) / wd;
        if zb > t_end {
            break;
        }
        if za >= 0.0 {
            let ia = t.partition_point(|&v| v < za);
            let ib = t.partition_point(|&v| v < zb);
            if ib > ia + 2 {
                let (i, _) = (ia..ib)
                    .map(|i| (i, (y[i] - d).abs()))
                    .max_by(|a, b| a.1.total_cmp(&b.1))?;
                let mut peak = (y[i] - d).abs();
                if i > 0 && i + 1 < y.len() {
                    let (a, b, c) = (y[i - 1] - d, y[i] - d, y[i + 1] - d);
                    let den = a - 2.0 * b + c;
                    if den != 0.0 {
                        peak = (b - (c - a) * (c - a) / (8.0 * den)).abs();
                    }
                }
                if peak > 10.0 * rms && peak > 0.0 {
                    ks.push(m);
                    lns.push(peak.ln());
                }
            }
        }
        m += 1.0;
    }
    if ks.len() < 3 {
        return None;
    }
    // ln|peak| falls by δ/2 per half cycle.
    Some(-2.0 * line_slope(&ks, &lns))
}

/// Tunnel flow and model reference geometry.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TunnelFlow {
    /// Wind speed U, m/s.
    pub speed: f64,
    /// Air density ρ, kg/m³.
    pub density: f64,
    /// Reference area S, m².
    pub area: f64,
    /// Reference span b, m.
    pub span: f64,
}

impl TunnelFlow {
    /// Dynamic pressure q̄ = ½ρU², Pa.
    pub fn dynamic_pressure(&self) -> f64 {
        0.5 * self.density * self.speed * self.speed
    }

    fn validate(&self) -> Result<()> {
        require_positive("wind speed", self.speed)?;
        require_positive("air density", self.density)?;
        require_positive("reference area", self.area)?;
        require_positive("reference span", self.span)?;
        Ok(())
    }
}

/// A second wind-on record taken with the pivot moved for the side-force derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PivotShiftInput {
    /// Fit of the wind-on record at the second pivot.
    pub wind_on: DampedFit,
    /// Yaw inertia about the second pivot, kg·m².
    pub inertia: f64,
    /// Distance d of the second pivot aft of the first, m (negative when forward).
    pub offset: f64,
}

/// Side-force derivatives from the pivot shift.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PivotShiftResult {
    /// Offset d of the second pivot aft of the first, m.
    pub pivot_offset_m: f64,
    /// The wind-on fit at the second pivot.
    pub wind_on_pivot2: DampedFit,
    /// Apparent Cn_beta about the second pivot.
    #[serde(rename = "Cn_beta_pivot2")]
    pub cn_beta_pivot2: f64,
    /// Apparent Cn_r about the second pivot.
    #[serde(rename = "Cn_r_pivot2")]
    pub cn_r_pivot2: f64,
    /// Side force due to sideslip, per rad.
    #[serde(rename = "Cy_beta")]
    pub cy_beta: f64,
    /// Side force due to yaw rate, per rad of rb/2U.
    #[serde(rename = "Cy_r")]
    pub cy_r: f64,
}

/// Result of the wind-off/wind-on analysis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FreeOscillationResult {
    /// Wind-off (rig only) fit.
    pub wind_off: DampedFit,
    /// Wind-on fit.
    pub wind_on: DampedFit,
    /// Damped-frequency ratio f_on/f_off.
    pub frequency_ratio: f64,
    /// Rig spring stiffness k = Iωn_off², N·m/rad.
    #[serde(rename = "mechanical_stiffness_Nm_per_rad")]
    pub mechanical_stiffness_nm_per_rad: f64,
    /// Rig damping c = 2Iζ_off ωn_off, N·m·s/rad.
    #[serde(rename = "mechanical_damping_Nms_per_rad")]
    pub mechanical_damping_nms_per_rad: f64,
    /// N_β = Iωn_on² − k, N·m/rad.
    #[serde(rename = "aerodynamic_stiffness_Nm_per_rad")]
    pub aerodynamic_stiffness_nm_per_rad: f64,
    /// N_r = c − 2Iζ_on ωn_on, N·m·s/rad.
    #[serde(rename = "aerodynamic_damping_Nms_per_rad")]
    pub aerodynamic_damping_nms_per_rad: f64,
    /// Dynamic pressure, Pa, when the flow is given.
    #[serde(rename = "dynamic_pressure_Pa")]
    pub dynamic_pressure_pa: Option<f64>,
    /// N_β/(q̄Sb), per rad.
    #[serde(rename = "Cn_beta")]
    pub cn_beta: Option<f64>,
    /// N_r·2U/(q̄Sb²), per rad of rb/2U.
    #[serde(rename = "Cn_r")]
    pub cn_r: Option<f64>,
    /// ωd_on·b/(2U).
    pub reduced_frequency: Option<f64>,
    /// What the reduced frequency is based on.
    pub reduced_frequency_length: Option<String>,
    /// Side-force derivatives from a second pivot, when given.
    pub pivot_shift: Option<PivotShiftResult>,
}

/// Applies the rig model to the wind-off and wind-on fits (`inertia` in kg·m² about the pivot).
pub fn analyse_rig(
    wind_off: DampedFit,
    wind_on: DampedFit,
    inertia: f64,
    flow: Option<TunnelFlow>,
    pivot: Option<PivotShiftInput>,
) -> Result<FreeOscillationResult> {
    require_positive("yaw inertia", inertia)?;
    if let Some(f) = flow {
        f.validate()?;
    }
    let (wn_off, z_off) = (wind_off.natural_frequency_rad_s, wind_off.damping_ratio);
    let k = inertia * wn_off * wn_off;
    let c = 2.0 * inertia * z_off * wn_off;
    let aero = |fit: &DampedFit, i: f64| {
        let (wn, z) = (fit.natural_frequency_rad_s, fit.damping_ratio);
        (i * wn * wn - k, c - 2.0 * i * z * wn)
    };
    let (n_beta, n_r) = aero(&wind_on, inertia);
    let nondim = |nb: f64, nr: f64| {
        flow.map(|f| {
            let qsb = f.dynamic_pressure() * f.area * f.span;
            (nb / qsb, nr * 2.0 * f.speed / (qsb * f.span))
        })
    };
    let cn = nondim(n_beta, n_r);
    let pivot_shift = match pivot {
        None => None,
        Some(ps) => {
            require_positive("yaw inertia about the second pivot", ps.inertia)?;
            let Some(f) = flow else {
                return Err(Error::InvalidInput(
                    "the pivot shift needs the tunnel flow (speed, density, reference area and \
                     span)"
                        .into(),
                ));
            };
            if !ps.offset.is_finite() || ps.offset == 0.0 {
                return Err(Error::InvalidInput(format!(
                    "the offset of the second pivot must be a non-zero distance in m, got {}",
                    ps.offset
                )));
            }
            let (nb2, nr2) = aero(&ps.wind_on, ps.inertia);
            let (cnb1, cnr1) = cn.unwrap_or_default();
            let (cnb2, cnr2) = nondim(nb2, nr2).unwrap_or_default();
            let e = ps.offset / f.span;
            let cy_beta = (cnb2 - cnb1) / e;
            let cy_r = (cnr2 - cnr1 - 2.0 * e * cnb1 - 2.0 * e * e * cy_beta) / e;
            Some(PivotShiftResult {
                pivot_offset_m: ps.offset,
                wind_on_pivot2: ps.wind_on,
                cn_beta_pivot2: cnb2,
                cn_r_pivot2: cnr2,
                cy_beta,
                cy_r,
            })
        }
    };
    Ok(FreeOscillationResult {
        wind_off,
        wind_on,
        frequency_ratio: wind_on.frequency_hz / wind_off.frequency_hz,
        mechanical_stiffness_nm_per_rad: k,
        mechanical_damping_nms_per_rad: c,
        aerodynamic_stiffness_nm_per_rad: n_beta,
        aerodynamic_damping_nms_per_rad: n_r,
        dynamic_pressure_pa: flow.map(|f| f.dynamic_pressure()),
        cn_beta: cn.map(|v| v.0),
        cn_r: cn.map(|v| v.1),
        reduced_frequency: flow.map(|f| wind_on.damped_frequency_rad_s * f.span / (2.0 * f.speed)),
        reduced_frequency_length: flow.map(|f| {
            format!(
                "k = omega_d*b/(2U) with the span b = {} m, U = {} m/s",
                f.span, f.speed
            )
        }),
        pivot_shift,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(zeta: f64, wn: f64, hold: f64, dur: f64, h: f64) -> (Vec<f64>, Vec<f64>) {
        // Released from rest at 0.1 rad: ψ = ψ0 e^(−σt)(cos ωd t + σ/ωd sin ωd t).
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let s = zeta * wn;
        let n = (dur / h) as usize;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * h).collect();
        let y = t
            .iter()
            .map(|&ti| {
                let tr = ti - hold;
                if tr <= 0.0 {
                    0.1
                } else {
                    0.1 * (-s * tr).exp() * ((wd * tr).cos() + s / wd * (wd * tr).sin())
                }
            })
            .collect();
        (t, y)
    }

    #[test]
    fn exact_record_and_log_decrement() {
        let (t, y) = record(0.04, 9.0, 0.5, 8.0, 0.005);
        let f = fit_free_oscillation("mem", &t, &y).unwrap();
        // Exact data: the fit is limited by rounding only.
        assert!((f.damping_ratio - 0.04).abs() < 1e-8, "{f:?}");
        assert!((f.natural_frequency_rad_s - 9.0).abs() < 1e-8);
        // Parabolic peak refinement: δ to ~1e-3 relative with 140 samples per cycle.
        let z = f.damping_ratio_log_decrement.unwrap();
        assert!((z - 0.04).abs() < 1e-3 * 0.04 * 10.0, "{z}");
        assert!(f.release_time_s > 0.5 && f.release_time_s < 0.6);
    }

    #[test]
    fn overdamped_is_refused() {
        let h = 0.01;
        let t: Vec<f64> = (0..500).map(|i| i as f64 * h).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&x| {
                if x < 0.5 {
                    0.1
                } else {
                    0.1 * (-(x - 0.5) * 2.0).exp()
                }
            })
            .collect();
        let e = fit_free_oscillation("rig.csv", &t, &y)
            .unwrap_err()
            .to_string();
        assert!(e.contains("overdamped") && e.contains("rig.csv"), "{e}");
    }
}
