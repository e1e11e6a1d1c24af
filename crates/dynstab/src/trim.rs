//! Trim: steady, straight, wings-level flight at a given airspeed, altitude and flight-path
//! angle (level flight or a steady climb/descent).
//!
//! Unknowns are the angle of attack α, the elevator δe and the thrust T; θ = α + γ. They are
//! found by Newton's method on the body-axis force and pitching-moment balance (u̇ = ẇ = q̇ = 0)
//! of the same equations the simulation integrates, so a trimmed simulation stays put.

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

use crate::aero::{AeroModel, Controls};
use crate::aircraft::Aircraft;
use crate::atmosphere;
use crate::dynamics::equations::euler_derivative;
use crate::dynamics::{RigidBody, State};
use crate::error::{Error, Result};

/// What to trim for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimTarget {
    /// True airspeed, m/s.
    pub speed: f64,
    /// Geometric altitude, m.
    pub altitude: f64,
    /// Flight-path angle γ, rad (positive climbing).
    pub flight_path_angle: f64,
}

impl TrimTarget {
    /// Level flight at the aircraft's reference condition.
    pub fn level(aircraft: &Aircraft) -> TrimTarget {
        TrimTarget {
            speed: aircraft.condition.speed,
            altitude: aircraft.condition.altitude,
            flight_path_angle: 0.0,
        }
    }
}

/// A trimmed flight condition.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Trim {
    /// Airspeed, m/s.
    pub speed: f64,
    /// Altitude, m.
    pub altitude: f64,
    /// Density used, kg/m³.
    pub density: f64,
    /// Flight-path angle γ, rad.
    pub flight_path_angle: f64,
    /// Angle of attack, rad.
    pub alpha: f64,
    /// Pitch angle θ = α + γ, rad.
    pub theta: f64,
    /// Elevator, rad.
    pub elevator: f64,
    /// Thrust, N.
    pub thrust: f64,
    /// Lift coefficient at trim.
    pub lift_coefficient: f64,
    /// Drag coefficient at trim.
    pub drag_coefficient: f64,
    /// Residual accelerations (u̇, v̇, ẇ) m/s² and (ṗ, q̇, ṙ) rad/s² at the solution.
    pub residuals: [f64; 6],
    /// Newton iterations used.
    pub iterations: usize,
}

impl Trim {
    /// The trimmed state (north = east = 0, heading 0).
    pub fn state(&self) -> State {
        State {
            u: self.speed * self.alpha.cos(),
            w: self.speed * self.alpha.sin(),
            theta: self.theta,
            altitude: self.altitude,
            ..State::default()
        }
    }

    /// Largest residual magnitude.
    pub fn max_residual(&self) -> f64 {
        self.residuals.iter().fold(0.0f64, |m, r| m.max(r.abs()))
    }
}

/// Largest |α| accepted at trim: beyond it a linear derivative model has no meaning.
pub const MAX_TRIM_ALPHA_DEG: f64 = 30.0;

/// Trims `aircraft` (with its linear derivative model) for `target`.
pub fn trim(aircraft: &Aircraft, target: &TrimTarget) -> Result<Trim> {
    trim_with_model(aircraft, aircraft.aero, target)
}

/// Trims `aircraft` with any aerodynamic model.
pub fn trim_with_model<M: AeroModel + Clone>(
    aircraft: &Aircraft,
    aero: M,
    target: &TrimTarget,
) -> Result<Trim> {
    crate::error::require_positive("trim speed", target.speed)?;
    atmosphere::isa(target.altitude)?;
    crate::error::require_finite("flight-path angle", target.flight_path_angle)?;
    let mut ac = aircraft.clone();
    ac.condition.speed = target.speed;
    ac.condition.altitude = target.altitude;
    let body = RigidBody::new(&ac, aero, 0.0);
    let rho = body.density(target.altitude);
    let qs = 0.5 * rho * target.speed * target.speed * ac.reference.area;
    let gamma = target.flight_path_angle;

    let eval = |x: &Vector3<f64>| -> [f64; 6] {
        let (alpha, elevator, thrust) = (x[0], x[1], x[2]);
        let state = State {
            u: target.speed * alpha.cos(),
            w: target.speed * alpha.sin(),
            theta: alpha + gamma,
            altitude: target.altitude,
            ..State::default()
        };
        let controls = Controls {
            elevator,
            thrust_change: thrust,
            ..Controls::default()
        };
        let (dx, _) = euler_derivative(&body, &state.to_vector(), &controls, [0.0; 3]);
        [dx[0], dx[1], dx[2], dx[3], dx[4], dx[5]]
    };
    let balance = |r: [f64; 6]| Vector3::new(r[0], r[2], r[4]);

    // Initial guess: lift equals weight component, elevator zero, thrust equals drag.
    let a = &ac.aero;
    let cl_needed = ac.weight() * gamma.cos() / qs;
    let alpha0 = if a.CL_alpha.abs() > 1e-9 {
        (cl_needed - a.CL0) / a.CL_alpha
    } else {
        0.0
    };
    let mut x = Vector3::new(alpha0, 0.0, ac.weight() * gamma.sin() + 0.05 * qs);
    let mut iterations = 0;
    let tolerance = 1e-12;
    loop {
        let r = balance(eval(&x));
        if r.norm() < tolerance {
            break;
        }
        iterations += 1;
        if iterations > 50 || !r.norm().is_finite() {
            return Err(Error::Physics(format!(
                "no trim found at {} m/s, {} m: Newton's method did not converge \
                 (residual {:.3e} after {iterations} iterations)",
                target.speed,
                target.altitude,
                r.norm()
            )));
        }
        // Central-difference Jacobian; steps scaled to each unknown's magnitude.
        let steps = [1e-6, 1e-6, 1e-6 * x[2].abs().max(1.0)];
        let mut jac = Matrix3::zeros();
        for j in 0..3 {
            let mut xp = x;
            let mut xm = x;
            xp[j] += steps[j];
            xm[j] -= steps[j];
            let col = (balance(eval(&xp)) - balance(eval(&xm))) / (2.0 * steps[j]);
            jac.set_column(j, &col);
        }
        let Some(delta) = jac.lu().solve(&(-r)) else {
            return Err(Error::Physics(
                "no trim: the trim equations are singular (is CL_alpha or Cm_de zero?)".into(),
            ));
        };
        x += delta;
    }
    let (alpha, elevator, thrust) = (x[0], x[1], x[2]);
    if alpha.abs() > MAX_TRIM_ALPHA_DEG.to_radians() {
        return Err(Error::Physics(format!(
            "no trim at {} m/s: it would need α = {:.1}°, beyond the ±{MAX_TRIM_ALPHA_DEG}° in \
             which a linear derivative model is meaningful",
            target.speed,
            alpha.to_degrees()
        )));
    }
    if thrust < 0.0 {
        return Err(Error::Physics(format!(
            "no trim at {} m/s, γ = {:.2}°: it would need negative thrust ({thrust:.1} N)",
            target.speed,
            gamma.to_degrees()
        )));
    }
    if let Some((lo, hi)) = ac.limits.elevator
        && !(lo..=hi).contains(&elevator)
    {
        return Err(Error::Physics(format!(
            "no trim at {} m/s: it needs elevator {:.2}°, outside the limits [{:.1}°, {:.1}°]",
            target.speed,
            elevator.to_degrees(),
            lo.to_degrees(),
            hi.to_degrees()
        )));
    }
    let residuals = eval(&x);
    let coeffs = body
        .aero
        .evaluate(&crate::aero::AeroInput {
            alpha,
            controls: Controls {
                elevator,
                ..Controls::default()
            },
            u_hat: 0.0,
            mach: target.speed / atmosphere::speed_of_sound_unchecked(target.altitude),
            ..crate::aero::AeroInput::default()
        })
        .base;
    Ok(Trim {
        speed: target.speed,
        altitude: target.altitude,
        density: rho,
        flight_path_angle: gamma,
        alpha,
        theta: alpha + gamma,
        elevator,
        thrust,
        lift_coefficient: coeffs.lift,
        drag_coefficient: coeffs.drag,
        residuals,
        iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed2_fighter_trims_with_tiny_residuals_and_lift_equals_weight() {
        let ac = Aircraft::load_named_or_file("seed2-fighter").unwrap();
        let t = trim(&ac, &TrimTarget::level(&ac)).unwrap();
        assert!(t.max_residual() < 1e-8, "residuals {:?}", t.residuals);
        // Level flight: L cosα + D sinα... reduces at small α to L ≈ W; check the exact balance
        // in body z: q̄S(CL cosα + CD sinα) = W cosθ with θ = α.
        let qs = 0.5 * 1.225 * 296.0f64.powi(2) * 64.0;
        let lhs = qs * (t.lift_coefficient * t.alpha.cos() + t.drag_coefficient * t.alpha.sin());
        assert!((lhs - ac.weight() * t.theta.cos()).abs() / ac.weight() < 1e-10);
        // Thrust balances drag and weight along x.
        let x = qs * (t.lift_coefficient * t.alpha.sin() - t.drag_coefficient * t.alpha.cos())
            + t.thrust
            - ac.weight() * t.theta.sin();
        assert!(x.abs() / ac.weight() < 1e-10);
    }

    #[test]
    fn climb_needs_more_thrust_and_impossible_trims_are_refused() {
        let ac = Aircraft::load_named_or_file("navion").unwrap();
        let level = trim(&ac, &TrimTarget::level(&ac)).unwrap();
        let climb = trim(
            &ac,
            &TrimTarget {
                flight_path_angle: 3f64.to_radians(),
                ..TrimTarget::level(&ac)
            },
        )
        .unwrap();
        assert!(climb.max_residual() < 1e-8);
        // Extra thrust ≈ W sinγ (to within the change in drag).
        let extra = climb.thrust - level.thrust;
        let w_sin = ac.weight() * 3f64.to_radians().sin();
        assert!(
            (extra - w_sin).abs() / w_sin < 0.05,
            "extra {extra} vs {w_sin}"
        );
        // Far too slow: α beyond the linear range.
        let slow = trim(
            &ac,
            &TrimTarget {
                speed: 8.0,
                ..TrimTarget::level(&ac)
            },
        );
        assert!(matches!(slow, Err(Error::Physics(_))), "{slow:?}");
        // Steep descent: would need negative thrust.
        let dive = trim(
            &ac,
            &TrimTarget {
                flight_path_angle: -20f64.to_radians(),
                ..TrimTarget::level(&ac)
            },
        );
        assert!(dive.unwrap_err().to_string().contains("negative thrust"));
    }
}

/// A steady, level, banked turn.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TurnTrim {
    /// Airspeed, m/s.
    pub speed: f64,
    /// Altitude, m.
    pub altitude: f64,
    /// Bank angle φ, rad.
    pub bank: f64,
    /// Turn rate Ω = g tanφ / V, rad/s (positive turning right).
    pub turn_rate: f64,
    /// Angle of attack, rad.
    pub alpha: f64,
    /// Sideslip, rad.
    pub beta: f64,
    /// Pitch angle, rad.
    pub theta: f64,
    /// Elevator, aileron, rudder, rad.
    pub controls: [f64; 3],
    /// Thrust, N.
    pub thrust: f64,
    /// Residuals: u̇ v̇ ẇ (m/s²), ṗ q̇ ṙ (rad/s²), climb rate (m/s).
    pub residuals: [f64; 7],
}

impl TurnTrim {
    /// The trimmed state at heading 0.
    pub fn state(&self) -> State {
        turn_state(
            self.speed,
            self.altitude,
            self.bank,
            self.turn_rate,
            self.alpha,
            self.beta,
            self.theta,
        )
    }
}

fn turn_state(v: f64, h: f64, phi: f64, omega: f64, alpha: f64, beta: f64, theta: f64) -> State {
    // Body rates of a steady turn about the vertical: ω_b = Ω (−sinθ, sinφ cosθ, cosφ cosθ).
    State {
        u: v * alpha.cos() * beta.cos(),
        v: v * beta.sin(),
        w: v * alpha.sin() * beta.cos(),
        p: -omega * theta.sin(),
        q: omega * phi.sin() * theta.cos(),
        r: omega * phi.cos() * theta.cos(),
        phi,
        theta,
        altitude: h,
        ..State::default()
    }
}

/// Trims a steady, level turn at bank angle `bank` (rad) with turn rate g·tanφ/V.
///
/// Seven unknowns (α, β, θ, δe, δa, δr, T) from seven equations: the six body accelerations
/// and zero climb rate. Needs roll and yaw control power (Cl_da, Cn_dr or their cross terms).
pub fn trim_turn(aircraft: &Aircraft, speed: f64, altitude: f64, bank: f64) -> Result<TurnTrim> {
    crate::error::require_positive("trim speed", speed)?;
    atmosphere::isa(altitude)?;
    if !(bank.is_finite() && bank.abs() < 80f64.to_radians()) {
        return Err(Error::InvalidInput(format!(
            "bank angle {:.1}° must be within ±80°",
            bank.to_degrees()
        )));
    }
    let level = trim(
        aircraft,
        &TrimTarget {
            speed,
            altitude,
            flight_path_angle: 0.0,
        },
    )?;
    let mut ac = aircraft.clone();
    ac.condition.speed = speed;
    ac.condition.altitude = altitude;
    let body = RigidBody::new(&ac, ac.aero, 0.0);
    let omega = atmosphere::G0 * bank.tan() / speed;
    let residual = |x: &nalgebra::SVector<f64, 7>| -> nalgebra::SVector<f64, 7> {
        let s = turn_state(speed, altitude, bank, omega, x[0], x[1], x[2]);
        let controls = Controls {
            elevator: x[3],
            aileron: x[4],
            rudder: x[5],
            thrust_change: x[6],
        };
        let (dx, _) = euler_derivative(&body, &s.to_vector(), &controls, [0.0; 3]);
        nalgebra::SVector::<f64, 7>::from([dx[0], dx[1], dx[2], dx[3], dx[4], dx[5], dx[11]])
    };
    let mut x = nalgebra::SVector::<f64, 7>::from([
        level.alpha,
        0.0,
        level.theta,
        level.elevator,
        0.0,
        0.0,
        level.thrust,
    ]);
    for iteration in 0.. {
        let r = residual(&x);
        if r.norm() < 1e-11 {
            break;
        }
        if iteration >= 50 || !r.norm().is_finite() {
            return Err(Error::Physics(format!(
                "no steady turn found at {speed} m/s, bank {:.1}° (residual {:.3e})",
                bank.to_degrees(),
                r.norm()
            )));
        }
        let mut jac = nalgebra::SMatrix::<f64, 7, 7>::zeros();
        for j in 0..7 {
            let step = if j == 6 {
                1e-6 * x[6].abs().max(1.0)
            } else {
                1e-7
            };
            let (mut xp, mut xm) = (x, x);
            xp[j] += step;
            xm[j] -= step;
            jac.set_column(j, &((residual(&xp) - residual(&xm)) / (2.0 * step)));
        }
        let Some(delta) = jac.lu().solve(&(-r)) else {
            return Err(Error::Physics(
                "no steady turn: the turn equations are singular (no roll or yaw control power?)"
                    .into(),
            ));
        };
        x += delta;
    }
    if x[6] < 0.0 {
        return Err(Error::Physics(format!(
            "no steady turn: it would need negative thrust ({:.1} N)",
            x[6]
        )));
    }
    let r = residual(&x);
    Ok(TurnTrim {
        speed,
        altitude,
        bank,
        turn_rate: omega,
        alpha: x[0],
        beta: x[1],
        theta: x[2],
        controls: [x[3], x[4], x[5]],
        thrust: x[6],
        residuals: [r[0], r[1], r[2], r[3], r[4], r[5], r[6]],
    })
}
