//! State derivatives for the two attitude representations: Euler angles (3-2-1) and the
//! attitude quaternion. Both share the rigid-body force and moment equations.

use super::rigid_body::{AirData, RigidBody};
use super::state::{EulerVector, QuaternionVector};
use crate::aero::{AeroModel, Controls};

/// Wind velocity in NED axes, m/s.
pub type WindNed = [f64; 3];

/// Body-from-NED direction cosine matrix rows applied to a NED vector.
#[inline]
fn ned_to_body(c: &[[f64; 3]; 3], v: WindNed) -> [f64; 3] {
    [
        c[0][0] * v[0] + c[0][1] * v[1] + c[0][2] * v[2],
        c[1][0] * v[0] + c[1][1] * v[1] + c[1][2] * v[2],
        c[2][0] * v[0] + c[2][1] * v[1] + c[2][2] * v[2],
    ]
}

/// NED-from-body: the transpose.
#[inline]
fn body_to_ned(c: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [
        c[0][0] * v[0] + c[1][0] * v[1] + c[2][0] * v[2],
        c[0][1] * v[0] + c[1][1] * v[1] + c[2][1] * v[2],
        c[0][2] * v[0] + c[1][2] * v[1] + c[2][2] * v[2],
    ]
}

/// Body-from-NED direction cosine matrix.
pub type Dcm = [[f64; 3]; 3];

/// Air-relative body velocity: body velocity minus the wind expressed in body axes.
#[inline]
fn air_relative(c: &Dcm, velocity: [f64; 3], wind: WindNed) -> [f64; 3] {
    if wind == [0.0; 3] {
        return velocity;
    }
    let w = ned_to_body(c, wind);
    [velocity[0] - w[0], velocity[1] - w[1], velocity[2] - w[2]]
}

/// DCM of the 3-2-1 rotation ψ, θ, φ of an Euler state vector (Stevens & Lewis eq. 1.3-20).
#[inline]
pub fn euler_dcm(x: &EulerVector) -> Dcm {
    let (sf, cf) = x[6].sin_cos();
    let (st, ct) = x[7].sin_cos();
    let (sp, cp) = x[8].sin_cos();
    [
        [ct * cp, ct * sp, -st],
        [sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct],
        [cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct],
    ]
}

/// DCM of the (normalised) attitude quaternion of a quaternion state vector.
#[inline]
pub fn quaternion_dcm(x: &QuaternionVector) -> Dcm {
    let norm = (x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9]).sqrt();
    let (q0, q1, q2, q3) = (x[6] / norm, x[7] / norm, x[8] / norm, x[9] / norm);
    [
        [
            q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3,
            2.0 * (q1 * q2 + q0 * q3),
            2.0 * (q1 * q3 - q0 * q2),
        ],
        [
            2.0 * (q1 * q2 - q0 * q3),
            q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3,
            2.0 * (q2 * q3 + q0 * q1),
        ],
        [
            2.0 * (q1 * q3 + q0 * q2),
            2.0 * (q2 * q3 - q0 * q1),
            q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3,
        ],
    ]
}

/// Air data of an Euler state in a wind (for outputs; cheaper than a full derivative).
pub fn euler_air_data<M: AeroModel>(
    body: &RigidBody<M>,
    x: &EulerVector,
    wind: WindNed,
) -> AirData {
    let v = air_relative(&euler_dcm(x), [x[0], x[1], x[2]], wind);
    body.air_data(v, x[11])
}

/// Air data of a quaternion state in a wind.
pub fn quaternion_air_data<M: AeroModel>(
    body: &RigidBody<M>,
    x: &QuaternionVector,
    wind: WindNed,
) -> AirData {
    let v = air_relative(&quaternion_dcm(x), [x[0], x[1], x[2]], wind);
    body.air_data(v, x[12])
}

/// Derivative of the Euler-angle state `[u v w p q r φ θ ψ north east altitude]`, with any
/// engine states held in equilibrium at the commanded throttle (trim, linearization of the
/// rigid-body part).
///
/// Kinematics: φ̇ = p + (q sinφ + r cosφ) tanθ, θ̇ = q cosφ − r sinφ,
/// ψ̇ = (q sinφ + r cosφ)/cosθ; position from the NED velocity C_bnᵀ·(u, v, w).
#[inline]
pub fn euler_derivative<M: AeroModel>(
    body: &RigidBody<M>,
    x: &EulerVector,
    controls: &Controls,
    wind: WindNed,
) -> (EulerVector, AirData) {
    let engine = body.steady_engine(controls.throttle);
    let n = body.engine_state_count();
    euler_derivative_with_engine(body, x, &engine[..n], controls, wind, &mut [])
}

/// Derivative of the Euler-angle state with explicit engine states `engine`; their time
/// derivatives are written to `engine_rates` (pass an empty slice to skip them).
// Always inlined: it is the integrator's inner loop, and without it the RK4 stage pays a call
// and loses the constant-folding of the empty engine slice (measured 7 % in `bench simulate`).
#[inline(always)]
pub fn euler_derivative_with_engine<M: AeroModel>(
    body: &RigidBody<M>,
    x: &EulerVector,
    engine: &[f64],
    controls: &Controls,
    wind: WindNed,
    engine_rates: &mut [f64],
) -> (EulerVector, AirData) {
    if !engine_rates.is_empty() {
        body.engine_rates(controls, engine, engine_rates);
    }
    let (sf, cf) = x[6].sin_cos();
    let (st, ct) = x[7].sin_cos();
    let c = euler_dcm(x);
    let velocity = [x[0], x[1], x[2]];
    let rates = [x[3], x[4], x[5]];
    let air_velocity = air_relative(&c, velocity, wind);
    let gravity = body.gravity_from_euler(sf, cf, st, ct);
    let (acc, air) = body.body_accelerations(
        velocity,
        air_velocity,
        rates,
        gravity,
        x[11],
        controls,
        engine,
    );
    let [p, q, r] = rates;
    let ned = body_to_ned(&c, velocity);
    let qs_rc = q * sf + r * cf;
    let dx = EulerVector::from([
        acc.velocity[0],
        acc.velocity[1],
        acc.velocity[2],
        acc.rates[0],
        acc.rates[1],
        acc.rates[2],
        p + qs_rc * st / ct,
        q * cf - r * sf,
        qs_rc / ct,
        ned[0],
        ned[1],
        -ned[2],
    ]);
    (dx, air)
}

/// Derivative of the quaternion state `[u v w p q r q0 q1 q2 q3 north east altitude]`.
///
/// q̇ = ½ Ω(ω) q (Stevens & Lewis eq. 1.8-15); the quaternion is used normalised in the DCM,
/// so a small norm drift does not distort forces. Engine states are held in equilibrium.
#[inline]
pub fn quaternion_derivative<M: AeroModel>(
    body: &RigidBody<M>,
    x: &QuaternionVector,
    controls: &Controls,
    wind: WindNed,
) -> (QuaternionVector, AirData) {
    let engine = body.steady_engine(controls.throttle);
    let n = body.engine_state_count();
    quaternion_derivative_with_engine(body, x, &engine[..n], controls, wind, &mut [])
}

/// Derivative of the quaternion state with explicit engine states (see
/// [`euler_derivative_with_engine`]).
#[inline]
pub fn quaternion_derivative_with_engine<M: AeroModel>(
    body: &RigidBody<M>,
    x: &QuaternionVector,
    engine: &[f64],
    controls: &Controls,
    wind: WindNed,
    engine_rates: &mut [f64],
) -> (QuaternionVector, AirData) {
    if !engine_rates.is_empty() {
        body.engine_rates(controls, engine, engine_rates);
    }
    let (q0r, q1r, q2r, q3r) = (x[6], x[7], x[8], x[9]);
    let c = quaternion_dcm(x);
    let velocity = [x[0], x[1], x[2]];
    let rates = [x[3], x[4], x[5]];
    let air_velocity = air_relative(&c, velocity, wind);
    let g = body.gravity;
    let gravity = [g * c[0][2], g * c[1][2], g * c[2][2]];
    let (acc, air) = body.body_accelerations(
        velocity,
        air_velocity,
        rates,
        gravity,
        x[12],
        controls,
        engine,
    );
    let [p, q, r] = rates;
    let ned = body_to_ned(&c, velocity);
    let dx = QuaternionVector::from([
        acc.velocity[0],
        acc.velocity[1],
        acc.velocity[2],
        acc.rates[0],
        acc.rates[1],
        acc.rates[2],
        0.5 * (-p * q1r - q * q2r - r * q3r),
        0.5 * (p * q0r + r * q2r - q * q3r),
        0.5 * (q * q0r - r * q1r + p * q3r),
        0.5 * (r * q0r + q * q1r - p * q2r),
        ned[0],
        ned[1],
        -ned[2],
    ]);
    (dx, air)
}
