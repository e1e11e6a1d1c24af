//! State derivatives for the two attitude representations: Euler angles (3-2-1) and the
//! attitude quaternion. Both share the rigid-body force and moment equations.

use super::rigid_body::{AirData, RigidBody, gravity_from_euler};
use super::state::{EulerVector, QuaternionVector};
use crate::aero::{AeroModel, Controls};
use crate::atmosphere::G0;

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

#[inline]
fn relative(velocity: [f64; 3], wind_body: [f64; 3]) -> [f64; 3] {
    [
        velocity[0] - wind_body[0],
        velocity[1] - wind_body[1],
        velocity[2] - wind_body[2],
    ]
}

/// Derivative of the Euler-angle state `[u v w p q r φ θ ψ north east altitude]`.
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
    let (sf, cf) = x[6].sin_cos();
    let (st, ct) = x[7].sin_cos();
    let (sp, cp) = x[8].sin_cos();
    // Body-from-NED DCM of the 3-2-1 rotation (Stevens & Lewis eq. 1.3-20).
    let c = [
        [ct * cp, ct * sp, -st],
        [sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct],
        [cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct],
    ];
    let velocity = [x[0], x[1], x[2]];
    let rates = [x[3], x[4], x[5]];
    let air_velocity = if wind == [0.0; 3] {
        velocity
    } else {
        relative(velocity, ned_to_body(&c, wind))
    };
    let gravity = gravity_from_euler(sf, cf, st, ct);
    let (acc, air) =
        body.body_accelerations(velocity, air_velocity, rates, gravity, x[11], controls);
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
/// so a small norm drift does not distort forces.
#[inline]
pub fn quaternion_derivative<M: AeroModel>(
    body: &RigidBody<M>,
    x: &QuaternionVector,
    controls: &Controls,
    wind: WindNed,
) -> (QuaternionVector, AirData) {
    let (q0r, q1r, q2r, q3r) = (x[6], x[7], x[8], x[9]);
    let norm = (q0r * q0r + q1r * q1r + q2r * q2r + q3r * q3r).sqrt();
    let (q0, q1, q2, q3) = (q0r / norm, q1r / norm, q2r / norm, q3r / norm);
    let c = [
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
    ];
    let velocity = [x[0], x[1], x[2]];
    let rates = [x[3], x[4], x[5]];
    let air_velocity = if wind == [0.0; 3] {
        velocity
    } else {
        relative(velocity, ned_to_body(&c, wind))
    };
    let gravity = [G0 * c[0][2], G0 * c[1][2], G0 * c[2][2]];
    let (acc, air) =
        body.body_accelerations(velocity, air_velocity, rates, gravity, x[12], controls);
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
