//! the V-tail thesis's 2-DOF Dutch-roll model: sideslip β and yaw rate r with a rudder input and an
//! atmospheric-disturbance input (crosswind and lateral gusts), roll and bank left out.
//!
//!   β̇ = Yv β + (Yr − U0)/V0 r + (Yδr/V0) δr − Yv β_g
//!   ṙ = N'v V0 β + N'r r + N'δr δr − N'v V0 β_g
//!
//! β is the inertial sideslip (velocity direction relative to the body); the disturbance
//! enters as the relative sideslip β_g = atan(v_g/U0) through the aerodynamic terms only, so the
//! aerodynamic sideslip is β_air = β − β_g. v_g is the wind along body y (the east wind for
//! heading 0, see [`crate::dynamics::wind`]); positive v_g gives negative β_air.

use nalgebra::{Matrix2, Vector2};
use serde::Serialize;

use super::linearize::Linearization;
use crate::dynamics::WindField;
use crate::error::{Error, Result};
use crate::numerics::ode::rk4_step;

/// The 2-DOF Dutch-roll state space.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DutchRollModel {
    /// A on (β, r).
    pub a: [[f64; 2]; 2],
    /// Rudder column (per rad).
    pub b_rudder: [f64; 2],
    /// Disturbance column (per rad of β_g).
    pub b_disturbance: [f64; 2],
    /// U0, m/s.
    #[serde(rename = "u0_m_s")]
    pub u0: f64,
    /// Natural frequency, rad/s (`None` if the roots are real of opposite sign).
    pub natural_frequency_rad_s: Option<f64>,
    /// Damping ratio.
    pub damping_ratio: Option<f64>,
}

impl DutchRollModel {
    /// Builds the model from the lateral linearization.
    pub fn from_linearization(lin: &Linearization) -> DutchRollModel {
        let d = &lin.derivatives;
        let r = &lin.reference;
        let a = [
            [d.Yv, (d.Yr - r.u0) / r.speed],
            [d.Nv_primed * r.speed, d.Nr_primed],
        ];
        let tr = a[0][0] + a[1][1];
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        let (wn, zeta) = if det > 0.0 {
            let w = det.sqrt();
            (Some(w), Some(-tr / (2.0 * w)))
        } else {
            (None, None)
        };
        DutchRollModel {
            a,
            b_rudder: [d.Ydr / r.speed, d.Ndr_primed],
            b_disturbance: [-a[0][0], -a[1][0]],
            u0: r.u0,
            natural_frequency_rad_s: wn,
            damping_ratio: zeta,
        }
    }

    fn derivative(&self, x: [f64; 2], rudder: f64, beta_g: f64) -> [f64; 2] {
        let a = &self.a;
        [
            a[0][0] * x[0]
                + a[0][1] * x[1]
                + self.b_rudder[0] * rudder
                + self.b_disturbance[0] * beta_g,
            a[1][0] * x[0]
                + a[1][1] * x[1]
                + self.b_rudder[1] * rudder
                + self.b_disturbance[1] * beta_g,
        ]
    }

    /// Simulates the response to `wind` (its east component is v_g) and a constant rudder
    /// deflection `rudder` (rad) from rest, with classical RK4 at step `dt` up to `t_end`.
    pub fn simulate(
        &self,
        wind: &dyn WindField,
        rudder: f64,
        t_end: f64,
        dt: f64,
    ) -> Result<DutchRollResponse> {
        if !(dt > 0.0 && t_end > dt && dt.is_finite() && t_end.is_finite()) {
            return Err(Error::InvalidInput(format!(
                "Dutch-roll simulation needs 0 < dt < t_end (got dt {dt}, t_end {t_end})"
            )));
        }
        let steps = (t_end / dt).round() as usize;
        if steps > 5_000_000 {
            return Err(Error::InvalidInput(format!(
                "{steps} steps are too many; increase dt"
            )));
        }
        let beta_g = |t: f64| (wind.velocity_ned(t, [0.0; 3])[1] / self.u0).atan();
        let mut x = [0.0; 2];
        let mut out = DutchRollResponse::default();
        for k in 0..=steps {
            let t = k as f64 * dt;
            let bg = beta_g(t);
            out.t.push(t);
            out.beta.push(x[0]);
            out.yaw_rate.push(x[1]);
            out.beta_g.push(bg);
            out.beta_air.push(x[0] - bg);
            // RK4 with the disturbance sampled at t (right limit), t + dt/2 and just before
            // t + dt (left limit), so a step or pulse edge on a sample time is integrated
            // exactly rather than smeared into the preceding step. The stages are told apart
            // by their time: t, t + dt/2 (twice), t + dt.
            let bm = beta_g(t + 0.5 * dt);
            let be = beta_g(t + dt * (1.0 - 1e-9));
            let f = |tau: f64, x: &Vector2<f64>| {
                let disturbance = if tau == t {
                    bg
                } else if tau < t + dt {
                    bm
                } else {
                    be
                };
                Vector2::from(self.derivative([x[0], x[1]], rudder, disturbance))
            };
            let next = rk4_step(&f, t, &Vector2::new(x[0], x[1]), dt);
            x = [next[0], next[1]];
            if !(x[0].is_finite() && x[1].is_finite()) {
                return Err(Error::Numerical(format!(
                    "Dutch-roll response diverged at t = {t:.2} s"
                )));
            }
        }
        Ok(out)
    }

    /// Steady aerodynamic sideslip β_air = β − β_g under a constant rudder `rudder` (rad) and
    /// a constant disturbance `beta_g` (rad): the state x = −A⁻¹(b_r δr + b_d β_g). `None` when
    /// A is singular (no steady state).
    pub fn steady_sideslip_air(&self, rudder: f64, beta_g: f64) -> Option<f64> {
        let a = &self.a;
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let f = [
            self.b_rudder[0] * rudder + self.b_disturbance[0] * beta_g,
            self.b_rudder[1] * rudder + self.b_disturbance[1] * beta_g,
        ];
        // Cramer's rule for A x = −f, first component.
        let beta = -(a[1][1] * f[0] - a[0][1] * f[1]) / det;
        Some(beta - beta_g)
    }

    /// Eigenvalues of A as (re, im) of the upper member.
    pub fn eigenvalue(&self) -> (f64, f64) {
        let m = Matrix2::new(self.a[0][0], self.a[0][1], self.a[1][0], self.a[1][1]);
        let tr = m.trace();
        let det = m.determinant();
        let disc = tr * tr / 4.0 - det;
        if disc < 0.0 {
            (tr / 2.0, (-disc).sqrt())
        } else {
            (tr / 2.0 + disc.sqrt(), 0.0)
        }
    }
}

/// Time history of the 2-DOF Dutch-roll model (rad, rad/s).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct DutchRollResponse {
    /// Time, s.
    pub t: Vec<f64>,
    /// Inertial sideslip β, rad.
    pub beta: Vec<f64>,
    /// Aerodynamic sideslip β − β_g, rad.
    pub beta_air: Vec<f64>,
    /// Yaw rate r, rad/s.
    pub yaw_rate: Vec<f64>,
    /// Disturbance β_g = atan(v_g/U0), rad.
    pub beta_g: Vec<f64>,
}

/// Figures of merit of a Dutch-roll response.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DutchRollMetrics {
    /// Peak |β_air|, rad.
    pub peak_sideslip_rad: f64,
    /// Time of the peak sideslip, s.
    pub peak_sideslip_time_s: f64,
    /// Peak |r|, rad/s.
    pub peak_yaw_rate_rad_s: f64,
    /// Time after which β_air stays within 5 % of its largest deviation from the steady value
    /// (the final steady sideslip, non-zero under a rudder), s (`None`: not within the run).
    pub settling_time_s: Option<f64>,
    /// Damping ratio from the logarithmic decrement of successive extrema of β_air about its
    /// steady value after the last disturbance change, ζ = δ/√(4π² + δ²) (`None` with fewer
    /// than three extrema).
    pub log_decrement_damping: Option<f64>,
}

impl DutchRollResponse {
    /// Peak values, settling time and the log-decrement damping estimate; the last two are
    /// measured about `steady_beta_air`, the sideslip the response settles to (a rudder held
    /// on gives a steady offset: about zero the response would never settle and its extrema
    /// would not decay).
    pub fn metrics(&self, disturbance_end: f64, steady_beta_air: f64) -> DutchRollMetrics {
        let (mut peak, mut tpeak) = (0.0f64, 0.0);
        for (t, b) in self.t.iter().zip(&self.beta_air) {
            if b.abs() > peak {
                peak = b.abs();
                tpeak = *t;
            }
        }
        let peak_r = self.yaw_rate.iter().fold(0.0f64, |m, r| m.max(r.abs()));
        let deviation: Vec<f64> = self.beta_air.iter().map(|b| b - steady_beta_air).collect();
        let largest = deviation.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        let band = 0.05 * largest;
        let last_out = deviation.iter().rposition(|d| d.abs() > band);
        let settling = match last_out {
            Some(i) if i + 1 < self.t.len() => {
                let end = self.t[self.t.len() - 1];
                // Require the band to hold over at least the last 10 % of the run.
                (self.t[i + 1] < 0.9 * end).then_some(self.t[i + 1])
            }
            Some(_) => None,
            None => Some(0.0),
        };
        // Successive extrema of β_air after the disturbance stops changing.
        let mut peaks = Vec::new();
        for i in 1..self.t.len().saturating_sub(1) {
            if self.t[i] <= disturbance_end {
                continue;
            }
            let (a, b, c) = (deviation[i - 1], deviation[i], deviation[i + 1]);
            if (b > a && b >= c && b > 0.0) || (b < a && b <= c && b < 0.0) {
                peaks.push(b.abs());
            }
        }
        let damping = if peaks.len() >= 3 && peaks[0] > 1e-12 && peaks[2] > 1e-12 {
            // Peaks alternate in sign: peaks[0] and peaks[2] are one full period apart.
            let delta = (peaks[0] / peaks[2]).ln();
            Some(delta / (4.0 * std::f64::consts::PI.powi(2) + delta * delta).sqrt())
        } else {
            None
        };
        DutchRollMetrics {
            peak_sideslip_rad: peak,
            peak_sideslip_time_s: tpeak,
            peak_yaw_rate_rad_s: peak_r,
            settling_time_s: settling,
            log_decrement_damping: damping,
        }
    }
}
