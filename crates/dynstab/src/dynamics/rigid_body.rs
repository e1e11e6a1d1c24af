//! Flat-earth 6-DOF rigid-body equations of motion in body axes.
//!
//! Force equations (body axes, x forward, y right, z down; Stevens & Lewis, *Aircraft Control
//! and Simulation*, eq. 1.7-18):
//!   u̇ = r v − q w + X/m + g_x,  v̇ = p w − r u + Y/m + g_y,  ẇ = q u − p v + Z/m + g_z
//! with X = q̄S(CL sinα − CD cosα) + T, Y = q̄S·CY, Z = q̄S(−CL cosα − CD sinα) and g_b the
//! gravity vector in body axes. Moment equations with the Ixz product of inertia
//! (Γ = Ixx Izz − Ixz²):
//!   ṗ = [Izz L + Ixz N + Ixz(Ixx − Iyy + Izz) p q − (Izz(Izz − Iyy) + Ixz²) q r] / Γ
//!   q̇ = [M + (Izz − Ixx) p r − Ixz (p² − r²)] / Iyy
//!   ṙ = [Ixz L + Ixx N + (Ixx(Ixx − Iyy) + Ixz²) p q − Ixz(Ixx − Iyy + Izz) q r] / Γ
//!
//! The engine's angular momentum h adds −ω × h to the moments (Stevens, Lewis & Johnson,
//! *Aircraft Control and Simulation*, 3rd ed., §1.7: I ω̇ + ω × (I ω + h) = M). Aero moments
//! are given about the moment reference point and transferred to the CG: with d = x_ref − x_cg
//! (m, body x forward), ΔCm = −(d/c)·CZ and ΔCn = (d/b)·CY, CZ = −CL cosα − CD sinα.
//!
//! Air data (V, α, β, q̄) are recomputed from the air-relative velocity at every evaluation.
//! The α̇ terms make the equations implicit in α̇; because every [`AeroModel`] is affine in α̇̂,
//! the implicit equation α̇ = f(α̇) is solved exactly (see [`RigidBody::body_accelerations`]).

use std::sync::Arc;

use crate::aero::{AeroEvaluation, AeroInput, AeroModel, Coefficients, Controls};
use crate::aircraft::Aircraft;
use crate::atmosphere;
use crate::propulsion::{MAX_ENGINE_STATES, PropulsionModel, PropulsionOutput};

/// Engine states in a fixed-size buffer (the first `state_count()` entries are used).
pub type EngineStates = [f64; MAX_ENGINE_STATES];

/// Constants of one aircraft needed by the equations of motion, precomputed once.
#[derive(Debug, Clone)]
pub struct RigidBody<M: AeroModel> {
    /// The aerodynamic model.
    pub aero: M,
    /// Mass, kg.
    pub mass: f64,
    ixx: f64,
    iyy: f64,
    izz: f64,
    ixz: f64,
    gamma: f64,
    /// Reference area, m².
    pub area: f64,
    /// Span, m.
    pub span: f64,
    /// Chord, m.
    pub chord: f64,
    /// Reference airspeed V0 for û, m/s.
    pub reference_speed: f64,
    /// Constant density override, kg/m³.
    pub density: Option<f64>,
    /// The atmosphere for density (without the override) and speed of sound.
    pub atmosphere: atmosphere::AtmosphereModel,
    /// Gravitational acceleration, m/s².
    pub gravity: f64,
    /// Thrust with zero throttle input, N (simple propulsion; added to an engine's thrust).
    pub base_thrust: f64,
    /// The engine model, if the aircraft has one: thrust from `Controls::throttle` and the
    /// engine states.
    pub engine: Option<Arc<dyn PropulsionModel>>,
    /// d = x_ref − x_cg, m (body x forward): from the CG to the aero moment reference point.
    pub moment_arm: f64,
}

/// Air-relative quantities at one instant, for outputs.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AirData {
    /// Airspeed, m/s.
    pub airspeed: f64,
    /// Angle of attack, rad.
    pub alpha: f64,
    /// Sideslip, rad.
    pub beta: f64,
    /// Dynamic pressure, Pa.
    pub dynamic_pressure: f64,
}

/// Time derivatives of body velocity and body rates.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BodyAccelerations {
    /// (u̇, v̇, ẇ), m/s².
    pub velocity: [f64; 3],
    /// (ṗ, q̇, ṙ), rad/s².
    pub rates: [f64; 3],
}

impl<M: AeroModel> RigidBody<M> {
    /// Builds the equations for `aircraft` with the given aerodynamic model and thrust at zero
    /// throttle input (with an engine model, thrust added to the engine's). The engine model
    /// and the CG come from the aircraft.
    pub fn new(aircraft: &Aircraft, aero: M, base_thrust: f64) -> Self {
        let m = &aircraft.mass;
        RigidBody {
            aero,
            mass: m.mass,
            ixx: m.Ixx,
            iyy: m.Iyy,
            izz: m.Izz,
            ixz: m.Ixz,
            gamma: m.Ixx * m.Izz - m.Ixz * m.Ixz,
            area: aircraft.reference.area,
            span: aircraft.reference.span,
            chord: aircraft.reference.chord,
            reference_speed: aircraft.condition.speed,
            density: aircraft.condition.density,
            atmosphere: aircraft.atmosphere.clone(),
            gravity: aircraft.gravity,
            base_thrust,
            engine: aircraft.propulsion.model().cloned(),
            moment_arm: aircraft.cg_to_reference(),
        }
    }

    /// Number of engine states (0 without an engine model).
    #[inline]
    pub fn engine_state_count(&self) -> usize {
        self.engine.as_ref().map_or(0, |e| e.state_count())
    }

    /// Engine states in equilibrium at `throttle` (zeros without an engine model).
    #[inline]
    pub fn steady_engine(&self, throttle: f64) -> EngineStates {
        let mut states = [0.0; MAX_ENGINE_STATES];
        if let Some(e) = &self.engine {
            let n = e.state_count();
            e.steady_state(throttle, &mut states[..n]);
        }
        states
    }

    /// Time derivatives of the engine states into `rates` (length [`Self::engine_state_count`]).
    #[inline]
    pub fn engine_rates(&self, controls: &Controls, engine: &[f64], rates: &mut [f64]) {
        if let Some(e) = &self.engine {
            e.state_rates(controls.throttle, engine, rates);
        }
    }

    /// Thrust (N) and engine angular momentum (kg·m²/s, body axes) at one instant.
    #[inline]
    pub fn propulsion(
        &self,
        controls: &Controls,
        engine: &[f64],
        altitude: f64,
        mach: f64,
    ) -> PropulsionOutput {
        match &self.engine {
            None => PropulsionOutput {
                thrust: self.base_thrust + controls.thrust_change,
                angular_momentum: [0.0; 3],
            },
            Some(e) => {
                let mut out = e.output(controls.throttle, engine, altitude, mach);
                out.thrust += self.base_thrust + controls.thrust_change;
                out
            }
        }
    }

    /// Transfers the moments of `eval` from the aero reference point to the CG.
    #[inline]
    fn about_cg(&self, mut eval: AeroEvaluation, alpha: f64) -> AeroEvaluation {
        if self.moment_arm != 0.0 {
            let (sa, ca) = alpha.sin_cos();
            let (kc, kb) = (self.moment_arm / self.chord, self.moment_arm / self.span);
            for c in [&mut eval.base, &mut eval.per_alphadot_hat] {
                let cz = -c.lift * ca - c.drag * sa;
                c.pitch -= kc * cz;
                c.yaw += kb * c.side;
            }
        }
        eval
    }

    /// ∂C/∂β̇̂ of the model about the CG: the yawing moment gains (d/b)·CY (the side force
    /// acts at the moment reference point, d ahead of the CG).
    #[inline]
    fn betadot_about_cg(&self, input: &AeroInput) -> Coefficients {
        let mut e = self.aero.per_betadot_hat(input);
        if self.moment_arm != 0.0 {
            e.yaw += self.moment_arm / self.span * e.side;
        }
        e
    }

    /// The aero coefficients about the CG at `input` (what the equations of motion use).
    #[inline]
    pub fn coefficients_about_cg(&self, input: &AeroInput) -> AeroEvaluation {
        self.about_cg(self.aero.evaluate(input), input.alpha)
    }

    /// Density at geometric altitude `h`.
    #[inline]
    pub fn density(&self, h: f64) -> f64 {
        match self.density {
            Some(rho) => rho,
            None => self.atmosphere.density_unchecked(h),
        }
    }

    /// Speed of sound at geometric altitude `h`, m/s.
    #[inline]
    pub fn speed_of_sound(&self, h: f64) -> f64 {
        self.atmosphere.speed_of_sound_unchecked(h)
    }

    /// Gravity in body axes from Euler angles: g·(−sinθ, sinφ cosθ, cosφ cosθ).
    #[inline]
    pub fn gravity_from_euler(
        &self,
        sin_phi: f64,
        cos_phi: f64,
        sin_theta: f64,
        cos_theta: f64,
    ) -> [f64; 3] {
        let g = self.gravity;
        [
            -g * sin_theta,
            g * sin_phi * cos_theta,
            g * cos_phi * cos_theta,
        ]
    }

    /// Air data from the air-relative body velocity.
    #[inline]
    pub fn air_data(&self, air_velocity: [f64; 3], altitude: f64) -> AirData {
        let [u, v, w] = air_velocity;
        let airspeed = (u * u + v * v + w * w).sqrt();
        AirData {
            airspeed,
            alpha: w.atan2(u),
            beta: (v / airspeed).asin(),
            dynamic_pressure: 0.5 * self.density(altitude) * airspeed * airspeed,
        }
    }

    /// Accelerations produced by aerodynamic coefficients `c` (no gravity, thrust or inertial
    /// coupling): the part of the equations that is linear in the coefficients.
    #[inline]
    fn coefficient_accelerations(&self, c: &Coefficients, air: &AirData) -> BodyAccelerations {
        let qs = air.dynamic_pressure * self.area;
        let (sa, ca) = air.alpha.sin_cos();
        let x = qs * (c.lift * sa - c.drag * ca);
        let y = qs * c.side;
        let z = qs * (-c.lift * ca - c.drag * sa);
        let l = qs * self.span * c.roll;
        let m = qs * self.chord * c.pitch;
        let n = qs * self.span * c.yaw;
        BodyAccelerations {
            velocity: [x / self.mass, y / self.mass, z / self.mass],
            rates: [
                (self.izz * l + self.ixz * n) / self.gamma,
                m / self.iyy,
                (self.ixz * l + self.ixx * n) / self.gamma,
            ],
        }
    }

    /// u̇, v̇, ẇ, ṗ, q̇, ṙ at one instant.
    ///
    /// `velocity` is the inertial body velocity (u, v, w), `air_velocity` the air-relative one
    /// (equal without wind), `rates` (p, q, r), `gravity_body` the gravity vector in body axes,
    /// `engine` the engine states (empty without an engine model).
    /// α̇ is taken from the body-axis accelerations (the rate of change of the wind seen in
    /// body axes is left out of α̇; the wind itself enters through α and β).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub fn body_accelerations(
        &self,
        velocity: [f64; 3],
        air_velocity: [f64; 3],
        rates: [f64; 3],
        gravity_body: [f64; 3],
        altitude: f64,
        controls: &Controls,
        engine: &[f64],
    ) -> (BodyAccelerations, AirData) {
        let [u, v, w] = velocity;
        let [p, q, r] = rates;
        let air = self.air_data(air_velocity, altitude);
        let two_v = 2.0 * air.airspeed;
        let input = AeroInput {
            alpha: air.alpha,
            beta: air.beta,
            p_hat: p * self.span / two_v,
            q_hat: q * self.chord / two_v,
            r_hat: r * self.span / two_v,
            u_hat: (air.airspeed - self.reference_speed) / self.reference_speed,
            mach: air.airspeed / self.speed_of_sound(altitude),
            controls: *controls,
        };
        let eval = self.coefficients_about_cg(&input);
        let aero0 = self.coefficient_accelerations(&eval.base, &air);
        let prop = self.propulsion(controls, engine, altitude, input.mach);
        let thrust = prop.thrust;

        let (ixx, iyy, izz, ixz) = (self.ixx, self.iyy, self.izz, self.ixz);
        let mut acc = BodyAccelerations {
            velocity: [
                r * v - q * w + aero0.velocity[0] + thrust / self.mass + gravity_body[0],
                p * w - r * u + aero0.velocity[1] + gravity_body[1],
                q * u - p * v + aero0.velocity[2] + gravity_body[2],
            ],
            rates: [
                aero0.rates[0]
                    + (ixz * (ixx - iyy + izz) * p * q - (izz * (izz - iyy) + ixz * ixz) * q * r)
                        / self.gamma,
                aero0.rates[1] + ((izz - ixx) * p * r - ixz * (p * p - r * r)) / iyy,
                aero0.rates[2]
                    + ((ixx * (ixx - iyy) + ixz * ixz) * p * q - ixz * (ixx - iyy + izz) * q * r)
                        / self.gamma,
            ],
        };

        let h = prop.angular_momentum;
        if h != [0.0; 3] {
            // −ω × h, applied through the inverse inertia like the aero moments.
            let l = -(q * h[2] - r * h[1]);
            let m = -(r * h[0] - p * h[2]);
            let n = -(p * h[1] - q * h[0]);
            acc.rates[0] += (izz * l + ixz * n) / self.gamma;
            acc.rates[1] += m / iyy;
            acc.rates[2] += (ixz * l + ixx * n) / self.gamma;
        }

        let d = &eval.per_alphadot_hat;
        let has_alphadot = d.lift != 0.0
            || d.drag != 0.0
            || d.side != 0.0
            || d.roll != 0.0
            || d.pitch != 0.0
            || d.yaw != 0.0;
        let e = self.betadot_about_cg(&input);
        let has_betadot = e.side != 0.0 || e.roll != 0.0 || e.yaw != 0.0;
        if has_alphadot || has_betadot {
            // With a = α̇̂ and b = β̇̂ the accelerations are acc0 + a·acc1 + b·acc2, and α̇, β̇
            // are linear in them: α̇ = (u_a ẇ − w_a u̇)/(u_a² + w_a²) = A0 + A1·a + A2·b and
            // β̇ = [v̇(u_a² + w_a²) − v_a(u_a u̇ + w_a ẇ)]/(V² √(u_a² + w_a²)) = B0 + B1·a + B2·b
            // (β = asin(v_a/V)). Requiring a = k_c α̇, b = k_b β̇ (k_c = c/2V, k_b = b/2V) is a
            // 2 × 2 linear system, solved exactly (Cramer); without β̇ terms it reduces to
            // a = k_c A0 / (1 − k_c A1).
            let acc1 = self.coefficient_accelerations(d, &air);
            let acc2 = self.coefficient_accelerations(&e, &air);
            let [ua, va, wa] = air_velocity;
            let den = ua * ua + wa * wa;
            let v2 = den + va * va;
            let alpha_rate = |x: &[f64; 3]| (ua * x[2] - wa * x[0]) / den;
            let beta_rate =
                |x: &[f64; 3]| (x[1] * den - va * (ua * x[0] + wa * x[2])) / (v2 * den.sqrt());
            let (kc, kb) = (self.chord / two_v, self.span / two_v);
            let m11 = 1.0 - kc * alpha_rate(&acc1.velocity);
            let m12 = -kc * alpha_rate(&acc2.velocity);
            let m21 = -kb * beta_rate(&acc1.velocity);
            let m22 = 1.0 - kb * beta_rate(&acc2.velocity);
            let (r1, r2) = (
                kc * alpha_rate(&acc.velocity),
                kb * beta_rate(&acc.velocity),
            );
            let det = m11 * m22 - m12 * m21;
            let a = (r1 * m22 - m12 * r2) / det;
            let b = (m11 * r2 - m21 * r1) / det;
            for i in 0..3 {
                acc.velocity[i] += a * acc1.velocity[i] + b * acc2.velocity[i];
                acc.rates[i] += a * acc1.rates[i] + b * acc2.rates[i];
            }
        }
        (acc, air)
    }
}
