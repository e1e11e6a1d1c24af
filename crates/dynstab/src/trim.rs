//! Trim: steady, straight, wings-level flight at a given airspeed, altitude and flight-path
//! angle (level flight or a steady climb/descent).
//!
//! Unknowns are the angle of attack α, the elevator δe and the thrust T — or, when the aircraft
//! has an engine model, the throttle δt with the engine states in equilibrium; θ = α + γ. They
//! are found by Newton's method ([`crate::numerics::newton`]) on the body-axis force and
//! pitching-moment balance (u̇ = ẇ = q̇ = 0) of the same equations the simulation integrates, so
//! a trimmed simulation stays put. The aero model is used only through [`AeroModel`].

use nalgebra::{SVector, Vector3};
use serde::Serialize;

use crate::aero::{AeroInput, AeroModel, Controls};
use crate::aircraft::Aircraft;
use crate::dynamics::equations::euler_derivative;
use crate::dynamics::{RigidBody, State};
use crate::error::{Error, Result};
use crate::numerics::newton::{self, NewtonFailure, NewtonOptions};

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
    #[serde(rename = "speed_m_s")]
    pub speed: f64,
    /// Altitude, m.
    #[serde(rename = "altitude_m")]
    pub altitude: f64,
    /// Density used, kg/m³.
    #[serde(rename = "density_kg_m3")]
    pub density: f64,
    /// Flight-path angle γ, rad.
    #[serde(rename = "flight_path_angle_rad")]
    pub flight_path_angle: f64,
    /// Angle of attack, rad.
    #[serde(rename = "alpha_rad")]
    pub alpha: f64,
    /// Pitch angle θ = α + γ, rad.
    #[serde(rename = "theta_rad")]
    pub theta: f64,
    /// Elevator, rad.
    #[serde(rename = "elevator_rad")]
    pub elevator: f64,
    /// Thrust, N.
    #[serde(rename = "thrust_N")]
    pub thrust: f64,
    /// Throttle (fraction) when the aircraft has an engine model; absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub throttle: Option<f64>,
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

/// Largest |α| accepted at trim with the linear derivative model: beyond it a linear model has
/// no meaning. Other models are trimmed wherever their data go.
pub const MAX_TRIM_ALPHA_DEG: f64 = 30.0;

/// Trims `aircraft` (with its own aerodynamic model) for `target`.
pub fn trim(aircraft: &Aircraft, target: &TrimTarget) -> Result<Trim> {
    trim_with_model(aircraft, aircraft.aero.clone(), target)
}

/// What the third trim unknown is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum PowerUnknown {
    /// Thrust change, N (simple propulsion).
    Thrust,
    /// Throttle fraction in the engine model's range.
    Throttle(f64, f64),
}

impl PowerUnknown {
    fn of<M: AeroModel>(body: &RigidBody<M>) -> PowerUnknown {
        match &body.engine {
            None => PowerUnknown::Thrust,
            Some(e) => {
                let (lo, hi) = e.throttle_range();
                PowerUnknown::Throttle(lo, hi)
            }
        }
    }

    /// Controls with this unknown set to `value`.
    fn controls(self, mut c: Controls, value: f64) -> Controls {
        match self {
            PowerUnknown::Thrust => c.thrust_change = value,
            PowerUnknown::Throttle(..) => c.throttle = value,
        }
        c
    }

    /// What to add to a failed trim's message.
    fn hint(self) -> String {
        match self {
            PowerUnknown::Thrust => String::new(),
            PowerUnknown::Throttle(lo, hi) => format!(
                "; the thrust needed may be beyond the engine's reach within its throttle range \
                 [{lo}, {hi}]"
            ),
        }
    }

    /// Difference step for Newton's Jacobian at `value`.
    fn step(self, value: f64, thrust_step: f64) -> f64 {
        match self {
            PowerUnknown::Thrust => thrust_step * value.abs().max(1.0),
            PowerUnknown::Throttle(..) => 1e-7,
        }
    }
}

/// Mach number at `speed` and `altitude` (the speed of sound of the aircraft's atmosphere).
fn mach<M: AeroModel>(body: &RigidBody<M>, speed: f64, altitude: f64) -> f64 {
    speed / body.speed_of_sound(altitude)
}

/// Angle of attack at which the model's lift (elevator zero, no rates) equals `cl_needed`, by
/// the secant method from α = 0 and 0.05 rad; exact in one step for a model linear in α. The
/// starting guess only: falls back to 0 when the lift does not respond.
fn initial_alpha<M: AeroModel>(body: &RigidBody<M>, cl_needed: f64, mach: f64) -> f64 {
    let lift = |alpha: f64| {
        body.aero
            .evaluate(&AeroInput {
                alpha,
                mach,
                ..AeroInput::default()
            })
            .base
            .lift
    };
    let limit = 0.6;
    let (mut a0, mut a1) = (0.0, 0.05);
    let (mut f0, mut f1) = (lift(a0) - cl_needed, lift(a1) - cl_needed);
    for _ in 0..20 {
        if !(f1 - f0).is_finite() || (f1 - f0).abs() < 1e-12 {
            break;
        }
        let a2 = (a1 - f1 * (a1 - a0) / (f1 - f0)).clamp(-limit, limit);
        (a0, f0) = (a1, f1);
        a1 = a2;
        f1 = lift(a1) - cl_needed;
        if f1.abs() < 1e-12 {
            break;
        }
    }
    if a1.is_finite() && (f1.abs() < (f0.abs().max(1e-12)) || f1.abs() < 1e-6) {
        a1
    } else {
        0.0
    }
}

/// Throttle whose steady thrust is closest to `thrust_needed` (scan of the range and linear
/// interpolation between the bracketing points): the starting guess of an engine trim.
fn initial_throttle<M: AeroModel>(
    body: &RigidBody<M>,
    thrust_needed: f64,
    altitude: f64,
    mach: f64,
    (lo, hi): (f64, f64),
) -> f64 {
    let thrust = |throttle: f64| {
        let controls = Controls {
            throttle,
            ..Controls::default()
        };
        let engine = body.steady_engine(throttle);
        let n = body.engine_state_count();
        body.propulsion(&controls, &engine[..n], altitude, mach)
            .thrust
    };
    let n = 20;
    let mut previous = (lo, thrust(lo));
    for i in 1..=n {
        let d = lo + (hi - lo) * i as f64 / n as f64;
        let t = thrust(d);
        if (previous.1 - thrust_needed) * (t - thrust_needed) <= 0.0 && t != previous.1 {
            return previous.0 + (d - previous.0) * (thrust_needed - previous.1) / (t - previous.1);
        }
        previous = (d, t);
    }
    0.5 * (lo + hi)
}

/// Trims `aircraft` with any aerodynamic model.
pub fn trim_with_model<M: AeroModel>(
    aircraft: &Aircraft,
    aero: M,
    target: &TrimTarget,
) -> Result<Trim> {
    crate::error::require_positive("trim speed", target.speed)?;
    aircraft.atmosphere.air_state(target.altitude)?;
    crate::error::require_finite("flight-path angle", target.flight_path_angle)?;
    if target.flight_path_angle.abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(Error::InvalidInput(format!(
            "flight-path angle γ = {:.4e}° must be within ±90° (steady straight flight)",
            target.flight_path_angle.to_degrees()
        )));
    }
    let mut ac = aircraft.clone();
    ac.condition.speed = target.speed;
    ac.condition.altitude = target.altitude;
    let body = RigidBody::new(&ac, aero, 0.0);
    let power = PowerUnknown::of(&body);
    let rho = body.density(target.altitude);
    let qs = 0.5 * rho * target.speed * target.speed * ac.reference.area;
    let gamma = target.flight_path_angle;
    let mach = mach(&body, target.speed, target.altitude);

    let eval = |x: &Vector3<f64>| -> [f64; 6] {
        let (alpha, elevator) = (x[0], x[1]);
        let state = State {
            u: target.speed * alpha.cos(),
            w: target.speed * alpha.sin(),
            theta: alpha + gamma,
            altitude: target.altitude,
            ..State::default()
        };
        let controls = power.controls(
            Controls {
                elevator,
                ..Controls::default()
            },
            x[2],
        );
        let (dx, _) = euler_derivative(&body, &state.to_vector(), &controls, [0.0; 3]);
        [dx[0], dx[1], dx[2], dx[3], dx[4], dx[5]]
    };
    let balance = |x: &Vector3<f64>| {
        let r = eval(x);
        Vector3::new(r[0], r[2], r[4])
    };

    // Initial guess: lift equals the weight component (from the model itself), elevator zero,
    // thrust a typical drag plus the weight component along the path.
    let cl_needed = ac.weight() * gamma.cos() / qs;
    refuse_impossible_lift(&ac, cl_needed, qs, target.speed)?;
    let alpha0 = initial_alpha(&body, cl_needed, mach);
    let thrust0 = ac.weight() * gamma.sin() + 0.05 * qs;
    let power0 = match power {
        PowerUnknown::Thrust => thrust0,
        PowerUnknown::Throttle(lo, hi) => {
            initial_throttle(&body, thrust0, target.altitude, mach, (lo, hi))
        }
    };
    let options = NewtonOptions {
        tolerance: 1e-12,
        max_iterations: 50,
    };
    let solution = newton::solve(
        balance,
        Vector3::new(alpha0, 0.0, power0),
        |j, x| if j == 2 { power.step(x[2], 1e-6) } else { 1e-6 },
        &options,
    )
    .map_err(|f| {
        let message = match f {
            NewtonFailure::NotConverged {
                residual,
                iterations,
            } => format!(
                "no trim found at {} m/s, {} m: Newton's method did not converge \
                 (residual {residual:.3e} after {iterations} iterations, tolerance {:.0e})",
                target.speed, target.altitude, options.tolerance
            ),
            NewtonFailure::Singular => {
                "no trim: the trim equations are singular (no lift slope or no pitch control?)"
                    .to_string()
            }
        };
        Error::Physics(message + &power.hint())
    })?;
    let x = solution.x;
    let (alpha, elevator) = (x[0], x[1]);
    check_alpha(&ac, alpha, target.speed)?;
    let controls = power.controls(
        Controls {
            elevator,
            ..Controls::default()
        },
        x[2],
    );
    let (thrust, throttle) = match power {
        PowerUnknown::Thrust => {
            if x[2] < 0.0 {
                return Err(Error::Physics(format!(
                    "no trim at {} m/s, γ = {:.2}°: it would need negative thrust ({:.1} N)",
                    target.speed,
                    gamma.to_degrees(),
                    x[2]
                )));
            }
            (x[2], None)
        }
        PowerUnknown::Throttle(lo, hi) => {
            check_throttle(x[2], lo, hi, target.speed)?;
            let engine = body.steady_engine(x[2]);
            let n = body.engine_state_count();
            let out = body.propulsion(&controls, &engine[..n], target.altitude, mach);
            (out.thrust, Some(x[2]))
        }
    };
    check_limit("elevator", ac.limits.elevator, elevator, target.speed)?;
    check_plausible_deflection("elevator", elevator, target.speed, &ac)?;
    let residuals = eval(&x);
    let coeffs = body
        .aero
        .evaluate(&AeroInput {
            alpha,
            controls,
            u_hat: 0.0,
            mach,
            ..AeroInput::default()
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
        throttle,
        lift_coefficient: coeffs.lift,
        drag_coefficient: coeffs.drag,
        residuals,
        iterations: solution.iterations,
    })
}

/// Largest |CL| any steady trim may need: no wing gives more than about 3 even with high-lift
/// devices (Raymer, *Aircraft Design*, 6th ed., §12.4), so beyond this the inputs (mass, speed,
/// area, density) are wrong, not the lift slope or the pitch control.
pub const MAX_TRIM_LIFT_COEFFICIENT: f64 = 5.0;

/// Refuses a trim whose weight would need |CL| > [`MAX_TRIM_LIFT_COEFFICIENT`].
fn refuse_impossible_lift(ac: &Aircraft, cl_needed: f64, qs: f64, speed: f64) -> Result<()> {
    if cl_needed.abs() > MAX_TRIM_LIFT_COEFFICIENT {
        return Err(Error::Physics(format!(
            "no trim at {speed} m/s: the weight {:.4e} N needs CL = {cl_needed:.4e} (q̄S = \
             {qs:.4e} N), more than any wing gives (|CL| ≤ {MAX_TRIM_LIFT_COEFFICIENT}); check \
             mass.mass, the speed, reference.area and the density",
            ac.weight()
        )));
    }
    Ok(())
}

/// Refuses a linear-model trim beyond [`MAX_TRIM_ALPHA_DEG`].
fn check_alpha(ac: &Aircraft, alpha: f64, speed: f64) -> Result<()> {
    if ac.aero.linear().is_some() && alpha.abs() > MAX_TRIM_ALPHA_DEG.to_radians() {
        return Err(Error::Physics(format!(
            "no trim at {speed} m/s: it would need α = {:.1}°, beyond the ±{MAX_TRIM_ALPHA_DEG}° in \
             which a linear derivative model is meaningful",
            alpha.to_degrees()
        )));
    }
    Ok(())
}

/// Refuses a throttle outside the engine model's range.
fn check_throttle(throttle: f64, lo: f64, hi: f64, speed: f64) -> Result<()> {
    if !(lo..=hi).contains(&throttle) {
        return Err(Error::Physics(format!(
            "no trim at {speed} m/s: it needs throttle {throttle:.4}, outside the engine's range \
             [{lo}, {hi}]"
        )));
    }
    Ok(())
}

/// Largest |deflection| any trim may need, degrees: a trailing-edge flap beyond about 45° has
/// lost most of its effectiveness and its hinge line carries separated flow, so no control
/// derivative (linear or tabulated to ±25–30°) describes it; a trim asking for more (the
/// Navion with its CG five chords ahead, `--xcg -5`: −138°) is impossible, not merely beyond
/// the stops.
pub const MAX_PLAUSIBLE_DEFLECTION_DEG: f64 = 45.0;

/// Limits assumed for the elevator when the aircraft gives none (`[limits]` of the aircraft
/// file), degrees; a trim beyond it is reported with a warning naming this default. ±25° is the usual travel of a conventional
/// elevator (light aircraft and transports stop at about −25°…+20°).
pub const DEFAULT_ELEVATOR_LIMIT_DEG: f64 = 25.0;

/// The CG fractions (of the reference chord, aft of its leading edge) inside which a CG is
/// plausible: from a chord ahead of the leading edge to a chord behind the trailing edge. A CG
/// outside is warned (a typo such as `--xcg -5` for `-0.05` or a mass file in other units).
pub const PLAUSIBLE_XCG: (f64, f64) = (-1.0, 2.0);

/// Refuses a deflection beyond [`MAX_PLAUSIBLE_DEFLECTION_DEG`], naming the CG when the
/// aircraft's CG is outside [`PLAUSIBLE_XCG`] (the usual cause).
fn check_plausible_deflection(name: &str, value: f64, speed: f64, ac: &Aircraft) -> Result<()> {
    if value.abs() > MAX_PLAUSIBLE_DEFLECTION_DEG.to_radians() {
        let xcg = ac.xcg();
        let cause = if xcg < PLAUSIBLE_XCG.0 || xcg > PLAUSIBLE_XCG.1 {
            format!(
                "; the CG at xcg = {xcg} (fraction of the reference chord aft of its leading \
                 edge) is outside the aircraft [{}, {}]",
                PLAUSIBLE_XCG.0, PLAUSIBLE_XCG.1
            )
        } else {
            String::new()
        };
        return Err(Error::Physics(format!(
            "no trim at {speed} m/s: it needs {name} {:.2}°, beyond the ±{MAX_PLAUSIBLE_DEFLECTION_DEG}° \
             any control surface can give{cause}",
            value.to_degrees()
        )));
    }
    Ok(())
}

/// Warnings on a trim that was found but is doubtful: a CG outside [`PLAUSIBLE_XCG`], and an
/// elevator beyond the default limits [`DEFAULT_ELEVATOR_LIMIT_DEG`] when the aircraft states
/// none (stated limits are enforced by [`trim`] itself).
pub fn trim_warnings(ac: &Aircraft, t: &Trim) -> Vec<String> {
    let mut w = Vec::new();
    let xcg = ac.xcg();
    if xcg < PLAUSIBLE_XCG.0 || xcg > PLAUSIBLE_XCG.1 {
        w.push(format!(
            "the CG at xcg = {xcg} (fraction of the reference chord aft of its leading edge) is \
             outside the aircraft [{}, {}]: check --xcg or the mass data",
            PLAUSIBLE_XCG.0, PLAUSIBLE_XCG.1
        ));
    }
    let limit = DEFAULT_ELEVATOR_LIMIT_DEG.to_radians();
    if ac.limits.elevator.is_none() && t.elevator.abs() > limit {
        w.push(format!(
            "the trim needs elevator {:.2}°, beyond the ±{DEFAULT_ELEVATOR_LIMIT_DEG}° assumed for \
             an elevator when the aircraft states no [limits] (docs/simulate.md)",
            t.elevator.to_degrees()
        ));
    }
    w
}

/// Refuses a deflection outside the aircraft's limits.
fn check_limit(name: &str, limit: Option<(f64, f64)>, value: f64, speed: f64) -> Result<()> {
    if let Some((lo, hi)) = limit
        && !(lo..=hi).contains(&value)
    {
        return Err(Error::Physics(format!(
            "no trim at {speed} m/s: it needs {name} {:.2}°, outside the limits [{:.1}°, {:.1}°]",
            value.to_degrees(),
            lo.to_degrees(),
            hi.to_degrees()
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coordinated_bank_reduces_to_the_textbook_forms() {
        // α = β = 0: tan φ = ψ̇V/g; β = 0: tan φ = G / cos α (Stevens & Lewis eq. 3.6-5).
        assert!((coordinated_bank(0.5, 0.0, 0.0) - 0.5f64.atan()).abs() < 1e-15);
        let expected = (0.5 / 0.2f64.cos()).atan();
        assert!((coordinated_bank(0.5, 0.2, 0.0) - expected).abs() < 1e-15);
        // Sideslip towards the turn (β > 0 turning right at α > 0) steepens the bank.
        assert!(coordinated_bank(0.5, 0.2, 0.01) > expected);
    }

    #[test]
    fn coordinated_turn_by_rate_is_a_steady_state_with_the_constrained_bank() {
        let ac = Aircraft::load_named_or_file("navion").unwrap();
        let (v, h) = (ac.condition.speed, ac.condition.altitude);
        let rate = 0.15;
        let t = trim_coordinated_turn(&ac, v, h, rate).unwrap();
        assert!(
            t.residuals.iter().all(|r| r.abs() < 1e-8),
            "{:?}",
            t.residuals
        );
        assert_eq!(t.turn_rate, rate);
        let g_parameter = rate * v / ac.gravity;
        assert!((t.bank - coordinated_bank(g_parameter, t.alpha, t.beta)).abs() < 1e-15);
        // Too tight a turn (more than 80° of bank) is refused.
        let e = trim_coordinated_turn(&ac, v, h, 2.0).unwrap_err();
        assert!(matches!(e, Error::InvalidInput(_)), "{e}");
    }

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
    /// Turn rate Ω, rad/s (positive turning right): g tanφ / V from [`trim_turn`], the given
    /// ψ̇ from [`trim_coordinated_turn`].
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
    /// Throttle (fraction) when the aircraft has an engine model; absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub throttle: Option<f64>,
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
    aircraft.atmosphere.air_state(altitude)?;
    if !(bank.is_finite() && bank.abs() < 80f64.to_radians()) {
        return Err(Error::InvalidInput(format!(
            "bank angle {:.1}° is too steep: |bank| must be less than 80° (a load factor \
             below 5.8 g)",
            bank.to_degrees()
        )));
    }
    let omega = aircraft.gravity * bank.tan() / speed;
    solve_turn(aircraft, speed, altitude, omega, |_, _| bank, None)
}

/// Trims a steady, level, coordinated turn at turn rate `turn_rate` ψ̇ (rad/s, positive
/// turning right), posed as Stevens, Lewis & Johnson pose it (*Aircraft Control and
/// Simulation*, 3rd ed., §3.6, the turn coordination constraint, eq. 3.6-5 at γ = 0):
/// the bank follows from α and β as
/// tan φ = G cos β / (cos α (1 − G tan α sin β)), G = ψ̇ V / g,
/// and the body rates are ψ̇ (−sin θ, sin φ cos θ, cos φ cos θ). The unknowns and equations are
/// [`trim_turn`]'s (α, β, θ, δe, δa, δr and thrust or throttle; six accelerations and zero
/// climb rate). `|ψ̇| V/g` is limited to tan 80°.
pub fn trim_coordinated_turn(
    aircraft: &Aircraft,
    speed: f64,
    altitude: f64,
    turn_rate: f64,
) -> Result<TurnTrim> {
    crate::error::require_positive("trim speed", speed)?;
    crate::error::require_finite("turn rate", turn_rate)?;
    aircraft.atmosphere.air_state(altitude)?;
    let g_parameter = turn_rate * speed / aircraft.gravity;
    if g_parameter.abs() > 80f64.to_radians().tan() {
        return Err(Error::InvalidInput(format!(
            "turn rate {:.2}°/s at {speed} m/s needs more than 80° of bank",
            turn_rate.to_degrees()
        )));
    }
    let bank_at = |fraction: f64| {
        move |alpha: f64, beta: f64| coordinated_bank(fraction * g_parameter, alpha, beta)
    };
    let direct = solve_turn(aircraft, speed, altitude, turn_rate, bank_at(1.0), None);
    if direct.is_ok() {
        return direct;
    }
    // Continuation in the turn rate from the level trim, for tight turns whose α is far from
    // the level trim's.
    const STEPS: usize = 8;
    let mut previous: Option<TurnTrim> = None;
    for k in 1..=STEPS {
        let fraction = k as f64 / STEPS as f64;
        let start = previous.as_ref();
        let t = solve_turn(
            aircraft,
            speed,
            altitude,
            fraction * turn_rate,
            bank_at(fraction),
            start,
        )?;
        previous = Some(t);
    }
    // Invariant: the loop runs STEPS ≥ 1 times and returns early on any error.
    previous.ok_or_else(|| Error::Numerical("turn continuation made no step".into()))
}

/// Bank angle of a level coordinated turn (Stevens, Lewis & Johnson eq. 3.6-5 with γ = 0):
/// tan φ = G cos β / (cos α (1 − G tan α sin β)), G = ψ̇V/g.
pub fn coordinated_bank(g_parameter: f64, alpha: f64, beta: f64) -> f64 {
    let a = 1.0 - g_parameter * alpha.tan() * beta.sin();
    (g_parameter * beta.cos()).atan2(alpha.cos() * a)
}

/// Newton solution of a steady level turn at turn rate `omega` with the bank given by
/// `bank_of(α, β)`.
fn solve_turn(
    aircraft: &Aircraft,
    speed: f64,
    altitude: f64,
    omega: f64,
    bank_of: impl Fn(f64, f64) -> f64,
    start: Option<&TurnTrim>,
) -> Result<TurnTrim> {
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
    let body = RigidBody::new(&ac, ac.aero.clone(), 0.0);
    let power = PowerUnknown::of(&body);
    let residual = |x: &SVector<f64, 7>| -> SVector<f64, 7> {
        let s = turn_state(
            speed,
            altitude,
            bank_of(x[0], x[1]),
            omega,
            x[0],
            x[1],
            x[2],
        );
        let controls = power.controls(
            Controls {
                elevator: x[3],
                aileron: x[4],
                rudder: x[5],
                ..Controls::default()
            },
            x[6],
        );
        let (dx, _) = euler_derivative(&body, &s.to_vector(), &controls, [0.0; 3]);
        SVector::<f64, 7>::from([dx[0], dx[1], dx[2], dx[3], dx[4], dx[5], dx[11]])
    };
    let x0 = match start {
        Some(t) => SVector::<f64, 7>::from([
            t.alpha,
            t.beta,
            t.theta,
            t.controls[0],
            t.controls[1],
            t.controls[2],
            t.throttle.unwrap_or(t.thrust),
        ]),
        None => SVector::<f64, 7>::from([
            level.alpha,
            0.0,
            level.theta,
            level.elevator,
            0.0,
            0.0,
            level.throttle.unwrap_or(level.thrust),
        ]),
    };
    let options = NewtonOptions {
        tolerance: 1e-11,
        max_iterations: 50,
    };
    let x = newton::solve(
        residual,
        x0,
        |j, x| if j == 6 { power.step(x[6], 1e-6) } else { 1e-7 },
        &options,
    )
    .map_err(|f| match f {
        NewtonFailure::NotConverged {
            residual,
            iterations,
        } => Error::Physics(format!(
            "no steady turn found at {speed} m/s, turn rate {:.2}°/s: Newton's method did not \
             converge (residual {residual:.3e} after {iterations} iterations, tolerance {:.0e})",
            omega.to_degrees(),
            options.tolerance
        )),
        NewtonFailure::Singular => Error::Physics(
            "no steady turn: the turn equations are singular (no roll or yaw control power?)"
                .into(),
        ),
    })?
    .x;
    let (thrust, throttle) = match power {
        PowerUnknown::Thrust => {
            if x[6] < 0.0 {
                return Err(Error::Physics(format!(
                    "no steady turn: it would need negative thrust ({:.1} N)",
                    x[6]
                )));
            }
            (x[6], None)
        }
        PowerUnknown::Throttle(lo, hi) => {
            check_throttle(x[6], lo, hi, speed)?;
            let controls = power.controls(Controls::default(), x[6]);
            let engine = body.steady_engine(x[6]);
            let n = body.engine_state_count();
            let h = altitude;
            let out = body.propulsion(&controls, &engine[..n], h, mach(&body, speed, h));
            (out.thrust, Some(x[6]))
        }
    };
    let r = residual(&x);
    Ok(TurnTrim {
        speed,
        altitude,
        bank: bank_of(x[0], x[1]),
        turn_rate: omega,
        alpha: x[0],
        beta: x[1],
        theta: x[2],
        controls: [x[3], x[4], x[5]],
        thrust,
        throttle,
        residuals: [r[0], r[1], r[2], r[3], r[4], r[5], r[6]],
    })
}
