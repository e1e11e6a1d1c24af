//! Force and moment coefficients "measured" by a flight record, and the regressors of the
//! linear model ([`crate::aero::derivatives`]) at every sample: what the equation-error methods
//! regress (Klein & Morelli, *Aircraft System Identification*, AIAA 2006, §5.4 and ch. 11).
//!
//! Forces come from the specific force a = (aero + thrust)/m at the CG (body axes):
//! CX = (m·ax − T)/(q̄S), CY = m·ay/(q̄S), CZ = m·az/(q̄S), rotated to stability axes by α:
//! CL = −CZ cosα + CX sinα, CD = −CX cosα − CZ sinα (the inverse of `X = q̄S(CL sinα − CD cosα)`,
//! `Z = q̄S(−CL cosα − CD sinα)` of [`crate::dynamics::rigid_body`]).
//!
//! Moments come from the rigid-body equations I ω̇ + ω × I ω = M with the Ixz product of
//! inertia (the inverse of the moment equations of [`crate::dynamics::rigid_body`]):
//!   L = Ixx ṗ − Ixz(ṙ + p q) + (Izz − Iyy) q r,
//!   M = Iyy q̇ + (Ixx − Izz) p r + Ixz(p² − r²),
//!   N = Izz ṙ − Ixz(ṗ − q r) + (Iyy − Ixx) p q,
//! Cl = L/(q̄Sb), Cm = M/(q̄Sc), Cn = N/(q̄Sb) about the CG, then transferred to the moment
//! reference point, where the derivatives are given: Cm_ref = Cm_cg + (d/c)·CZ,
//! Cn_ref = Cn_cg − (d/b)·CY with d = `Aircraft::cg_to_reference` (the inverse of the rigid
//! body's transfer). Engine angular momentum is not modelled (a record has no engine states).
//!
//! ṗ, q̇, ṙ and α̇, β̇ are differentiated by [`smoothed_derivative`]: a local polynomial
//! least-squares fit (Savitzky & Golay, Anal. Chem. 36, 1964) of degree
//! [`SMOOTHING_DEGREE`] over 2·[`SMOOTHING_HALF_WIDTH`] + 1 samples, evaluated at the sample
//! (windows shifted inside the record at its ends). Degree 6 over 11 samples keeps the gain
//! error at the frequencies of rigid-body motion small (3·10⁻⁷ at ωΔt = 0.13, 5·10⁻⁵ at
//! ωΔt = 0.24: 1 and 1.9 Hz at 50 Hz) while passing white noise with a gain of 0.45/Δt
//! (a central difference: 0.71/Δt).

use nalgebra::{DMatrix, DVector};

use super::FlightRecord;
use crate::aircraft::Aircraft;
use crate::error::{Error, Result};
use crate::trim::{TrimTarget, trim};

/// Degree of the local polynomial of [`smoothed_derivative`].
pub const SMOOTHING_DEGREE: usize = 6;

/// Half-width of the window of [`smoothed_derivative`], samples (the window has 2m + 1).
pub const SMOOTHING_HALF_WIDTH: usize = 5;

/// Time derivative of uniformly sampled `x` (interval `dt`, s) by a local polynomial fit of
/// degree [`SMOOTHING_DEGREE`] over 2·[`SMOOTHING_HALF_WIDTH`] + 1 samples (Savitzky–Golay);
/// near the ends the window is shifted inside the record and the polynomial differentiated at
/// the sample. Records shorter than the window get a fit over all their samples.
pub fn smoothed_derivative(x: &[f64], dt: f64) -> Vec<f64> {
    let n = x.len();
    if n < 2 {
        return vec![0.0; n];
    }
    let width = (2 * SMOOTHING_HALF_WIDTH + 1).min(n);
    let degree = SMOOTHING_DEGREE.min(width - 1);
    let weights = derivative_weights(width, degree);
    let m = width / 2;
    (0..n)
        .map(|i| {
            // Window start, shifted inside the record; the sample's position in it.
            let start = i.saturating_sub(m).min(n - width);
            let w = &weights[i - start];
            w.iter()
                .zip(&x[start..start + width])
                .map(|(a, b)| a * b)
                .sum::<f64>()
                / dt
        })
        .collect()
}

/// For each position s in a window of `width` samples, the weights giving the derivative (per
/// sample interval) at s of the least-squares polynomial of `degree` through the window.
fn derivative_weights(width: usize, degree: usize) -> Vec<Vec<f64>> {
    // Abscissae centred on the window for conditioning.
    let c = (width as f64 - 1.0) / 2.0;
    let v = DMatrix::from_fn(width, degree + 1, |i, j| (i as f64 - c).powi(j as i32));
    // Pseudo-inverse (VᵀV)⁻¹Vᵀ maps the samples to the polynomial's coefficients.
    let vtv = v.transpose() * &v;
    let pinv = match vtv.try_inverse() {
        Some(inv) => inv * v.transpose(),
        // Invariant: distinct abscissae and degree < width make VᵀV positive definite.
        None => return vec![vec![0.0; width]; width],
    };
    (0..width)
        .map(|s| {
            let x = s as f64 - c;
            let dpoly = DVector::from_fn(degree + 1, |j, _| {
                if j == 0 {
                    0.0
                } else {
                    j as f64 * x.powi(j as i32 - 1)
                }
            });
            (pinv.transpose() * dpoly).iter().copied().collect()
        })
        .collect()
}

/// The regressors of the linear model at every sample (the derivative-name suffixes of the
/// `[aero]` table): angles rad, nondimensional rates, controls rad.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Regressors {
    /// α, rad.
    pub alpha: Vec<f64>,
    /// β, rad.
    pub beta: Vec<f64>,
    /// p̂ = pb/2V.
    pub p_hat: Vec<f64>,
    /// q̂ = qc/2V.
    pub q_hat: Vec<f64>,
    /// r̂ = rb/2V.
    pub r_hat: Vec<f64>,
    /// û = (V − V0)/V0 with V0 the aircraft's condition speed.
    pub u_hat: Vec<f64>,
    /// α̇̂ = α̇c/2V (α̇ smoothed-differentiated).
    pub alphadot_hat: Vec<f64>,
    /// β̇̂ = β̇b/2V (β̇ smoothed-differentiated).
    pub betadot_hat: Vec<f64>,
    /// δe, rad.
    pub elevator: Vec<f64>,
    /// δa, rad.
    pub aileron: Vec<f64>,
    /// δr, rad.
    pub rudder: Vec<f64>,
}

/// The regressor a derivative multiplies, by its `[aero]` name's suffix (`alpha`, `beta`, `p`,
/// `q`, `r`, `u`, `alphadot`, `betadot`, `de`, `da`, `dr`); `None` for the intercepts CL0,
/// CD0, Cm0 (regressor 1) and for unknown names.
pub fn regressor_of(name: &str) -> Option<&'static str> {
    let (_, suffix) = name.split_once('_')?;
    [
        "alpha", "beta", "p", "q", "r", "u", "alphadot", "betadot", "de", "da", "dr",
    ]
    .into_iter()
    .find(|s| *s == suffix)
}

impl Regressors {
    /// A regressor by its suffix ([`regressor_of`]).
    pub fn get(&self, suffix: &str) -> Option<&[f64]> {
        Some(match suffix {
            "alpha" => &self.alpha,
            "beta" => &self.beta,
            "p" => &self.p_hat,
            "q" => &self.q_hat,
            "r" => &self.r_hat,
            "u" => &self.u_hat,
            "alphadot" => &self.alphadot_hat,
            "betadot" => &self.betadot_hat,
            "de" => &self.elevator,
            "da" => &self.aileron,
            "dr" => &self.rudder,
            _ => return None,
        })
    }
}

/// The coefficients a record measures, at every sample. Moments are about the moment
/// reference point (where the `[aero]` derivatives are given).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeasuredCoefficients {
    /// Dynamic pressure q̄ = ½ρV², Pa.
    pub dynamic_pressure: Vec<f64>,
    /// Thrust used in CX, N.
    pub thrust: Vec<f64>,
    /// Lift coefficient CL (stability axes).
    pub lift: Vec<f64>,
    /// Drag coefficient CD (stability axes).
    pub drag: Vec<f64>,
    /// Side-force coefficient CY.
    pub side: Vec<f64>,
    /// Body-x aerodynamic force coefficient CX (thrust removed).
    pub x_force: Vec<f64>,
    /// Body-z force coefficient CZ.
    pub z_force: Vec<f64>,
    /// Rolling-moment coefficient Cl.
    pub roll: Vec<f64>,
    /// Pitching-moment coefficient Cm.
    pub pitch: Vec<f64>,
    /// Yawing-moment coefficient Cn.
    pub yaw: Vec<f64>,
    /// Cl, Cm, Cn without their angular-acceleration terms (Ixx ṗ − Ixz ṙ, Iyy q̇,
    /// Izz ṙ − Ixz ṗ over q̄Sb, q̄Sc, q̄Sb): the gyroscopic coupling and the transfer to the
    /// moment reference point only (what the frequency-domain method transforms directly).
    pub moment_coupling: [Vec<f64>; 3],
    /// Smoothed ṗ, q̇, ṙ, rad/s².
    pub rate_derivatives: [Vec<f64>; 3],
    /// The regressors.
    pub regressors: Regressors,
    /// How the coefficients were formed where the record left a choice (e.g. the thrust).
    pub notes: Vec<String>,
}

impl MeasuredCoefficients {
    /// A coefficient by name: `CL`, `CD`, `Cm`, `CY`, `Cl`, `Cn`.
    pub fn coefficient(&self, name: &str) -> Option<&[f64]> {
        Some(match name {
            "CL" => &self.lift,
            "CD" => &self.drag,
            "CY" => &self.side,
            "Cl" => &self.roll,
            "Cm" => &self.pitch,
            "Cn" => &self.yaw,
            _ => return None,
        })
    }
}

/// The thrust of every sample, N: the record's, else the level-trim thrust of the aircraft
/// at its condition (with a note saying so).
fn record_thrust(
    record: &FlightRecord,
    aircraft: &Aircraft,
    notes: &mut Vec<String>,
) -> Result<Vec<f64>> {
    if let Some(t) = &record.thrust {
        return Ok(t.clone());
    }
    let level = trim(aircraft, &TrimTarget::level(aircraft)).map_err(|e| {
        Error::Numerical(format!(
            "the record has no thrust channel and the aircraft's level trim, which would \
             give it, failed: {e}"
        ))
    })?;
    notes.push(format!(
        "the record has no thrust channel: CX uses the aircraft's level-trim thrust {:.1} N, \
         held (a thrust change during the record appears as drag)",
        level.thrust
    ));
    Ok(vec![level.thrust; record.len()])
}

/// The coefficients and regressors a valid record measures (see the module documentation).
/// Errors on an invalid record ([`FlightRecord::validate`]) or when a thrust is needed and
/// the aircraft cannot be trimmed.
pub fn measured_coefficients(
    record: &FlightRecord,
    aircraft: &Aircraft,
) -> Result<MeasuredCoefficients> {
    record.validate()?;
    let n = record.len();
    let dt = record.dt();
    let mut notes = Vec::new();
    let thrust = record_thrust(record, aircraft, &mut notes)?;
    let (s, b, c) = (
        aircraft.reference.area,
        aircraft.reference.span,
        aircraft.reference.chord,
    );
    let mp = &aircraft.mass;
    let (mass, ixx, iyy, izz, ixz) = (mp.mass, mp.Ixx, mp.Iyy, mp.Izz, mp.Ixz);
    let d = aircraft.cg_to_reference();
    let v0 = aircraft.condition.speed;
    let qbar: Vec<f64> = (0..n)
        .map(|i| {
            let h = record
                .altitude
                .as_ref()
                .map_or(aircraft.condition.altitude, |a| a[i]);
            0.5 * aircraft.density_at(h) * record.airspeed[i] * record.airspeed[i]
        })
        .collect();
    let rate_derivatives = [
        smoothed_derivative(&record.p, dt),
        smoothed_derivative(&record.q, dt),
        smoothed_derivative(&record.r, dt),
    ];
    let alpha_dot = smoothed_derivative(&record.alpha, dt);
    let beta_dot = smoothed_derivative(&record.beta, dt);

    let mut out = MeasuredCoefficients {
        notes,
        ..MeasuredCoefficients::default()
    };
    for i in 0..n {
        let qs = qbar[i] * s;
        let (sa, ca) = record.alpha[i].sin_cos();
        let cx = (mass * record.ax[i] - thrust[i]) / qs;
        let cy = mass * record.ay[i] / qs;
        let cz = mass * record.az[i] / qs;
        let (p, q, r) = (record.p[i], record.q[i], record.r[i]);
        let [pd, qd, rd] = [
            rate_derivatives[0][i],
            rate_derivatives[1][i],
            rate_derivatives[2][i],
        ];
        // Gyroscopic coupling of I ω̇ + ω × Iω = M, and the transfer to the reference point.
        let l_coupling = -ixz * p * q + (izz - iyy) * q * r;
        let m_coupling = (ixx - izz) * p * r + ixz * (p * p - r * r);
        let n_coupling = ixz * q * r + (iyy - ixx) * p * q;
        let roll_c = l_coupling / (qs * b);
        let pitch_c = m_coupling / (qs * c) + d / c * cz;
        let yaw_c = n_coupling / (qs * b) - d / b * cy;
        out.dynamic_pressure.push(qbar[i]);
        out.x_force.push(cx);
        out.z_force.push(cz);
        out.side.push(cy);
        out.lift.push(-cz * ca + cx * sa);
        out.drag.push(-cx * ca - cz * sa);
        out.roll.push(roll_c + (ixx * pd - ixz * rd) / (qs * b));
        out.pitch.push(pitch_c + iyy * qd / (qs * c));
        out.yaw.push(yaw_c + (izz * rd - ixz * pd) / (qs * b));
        out.moment_coupling[0].push(roll_c);
        out.moment_coupling[1].push(pitch_c);
        out.moment_coupling[2].push(yaw_c);
        let two_v = 2.0 * record.airspeed[i];
        let reg = &mut out.regressors;
        reg.alpha.push(record.alpha[i]);
        reg.beta.push(record.beta[i]);
        reg.p_hat.push(p * b / two_v);
        reg.q_hat.push(q * c / two_v);
        reg.r_hat.push(r * b / two_v);
        reg.u_hat.push((record.airspeed[i] - v0) / v0);
        reg.alphadot_hat.push(alpha_dot[i] * c / two_v);
        reg.betadot_hat.push(beta_dot[i] * b / two_v);
        reg.elevator.push(record.elevator[i]);
        reg.aileron.push(record.aileron[i]);
        reg.rudder.push(record.rudder[i]);
    }
    out.thrust = thrust;
    out.rate_derivatives = rate_derivatives;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_smoothed_derivative_of_a_polynomial_of_its_degree_is_exact() {
        // x = t⁴ − 2t³ + t: the local quartic reproduces it everywhere, ends included.
        let dt = 0.05;
        let x: Vec<f64> = (0..40)
            .map(|i| {
                let t = i as f64 * dt;
                t.powi(4) - 2.0 * t.powi(3) + t
            })
            .collect();
        let d = smoothed_derivative(&x, dt);
        for (i, di) in d.iter().enumerate() {
            let t = i as f64 * dt;
            let exact = 4.0 * t.powi(3) - 6.0 * t * t + 1.0;
            assert!((di - exact).abs() < 1e-9, "{i}: {di} vs {exact}");
        }
    }

    #[test]
    fn the_smoothed_derivative_of_a_sine_has_a_small_gain_error_at_1_hz_and_50_hz() {
        let (dt, w) = (0.02, 2.0 * std::f64::consts::PI);
        let x: Vec<f64> = (0..500).map(|i| (w * i as f64 * dt).sin()).collect();
        let d = smoothed_derivative(&x, dt);
        for (i, di) in d.iter().enumerate().skip(10).take(480) {
            let exact = w * (w * i as f64 * dt).cos();
            assert!((di - exact).abs() < 1e-5 * w, "{i}: {di} vs {exact}");
        }
    }

    #[test]
    fn regressor_names() {
        assert_eq!(regressor_of("Cm_alphadot"), Some("alphadot"));
        assert_eq!(regressor_of("CL_de"), Some("de"));
        assert_eq!(regressor_of("CL0"), None);
    }
}
