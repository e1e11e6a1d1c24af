//! The simulation state with named fields, and its vector forms for the integrators.

use nalgebra::SVector;

/// Length of the Euler-angle state vector.
pub const EULER_STATES: usize = 12;
/// Length of the quaternion state vector.
pub const QUATERNION_STATES: usize = 13;

/// Euler-angle state vector `[u, v, w, p, q, r, φ, θ, ψ, north, east, altitude]`.
pub type EulerVector = SVector<f64, EULER_STATES>;
/// Quaternion state vector `[u, v, w, p, q, r, q0, q1, q2, q3, north, east, altitude]`.
pub type QuaternionVector = SVector<f64, QUATERNION_STATES>;

/// Index of each state in [`EulerVector`].
pub mod index {
    /// Body forward velocity.
    pub const U: usize = 0;
    /// Body side velocity.
    pub const V: usize = 1;
    /// Body vertical velocity.
    pub const W: usize = 2;
    /// Roll rate.
    pub const P: usize = 3;
    /// Pitch rate.
    pub const Q: usize = 4;
    /// Yaw rate.
    pub const R: usize = 5;
    /// Bank angle.
    pub const PHI: usize = 6;
    /// Pitch angle.
    pub const THETA: usize = 7;
    /// Heading.
    pub const PSI: usize = 8;
    /// North position.
    pub const NORTH: usize = 9;
    /// East position.
    pub const EAST: usize = 10;
    /// Altitude (−down).
    pub const ALTITUDE: usize = 11;
    /// States of the longitudinal motion.
    pub const LONGITUDINAL: [usize; 5] = [U, W, Q, THETA, ALTITUDE];
    /// States of the lateral-directional motion.
    pub const LATERAL: [usize; 6] = [V, P, R, PHI, PSI, EAST];
}

/// Rigid-body state: body velocities (m/s), body rates (rad/s), Euler angles (rad),
/// NED position north/east (m) and altitude (m).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct State {
    /// Body forward velocity, m/s.
    pub u: f64,
    /// Body side velocity, m/s.
    pub v: f64,
    /// Body vertical velocity (down positive), m/s.
    pub w: f64,
    /// Roll rate, rad/s.
    pub p: f64,
    /// Pitch rate, rad/s.
    pub q: f64,
    /// Yaw rate, rad/s.
    pub r: f64,
    /// Bank angle φ, rad.
    pub phi: f64,
    /// Pitch angle θ, rad.
    pub theta: f64,
    /// Heading ψ, rad.
    pub psi: f64,
    /// North position, m.
    pub north: f64,
    /// East position, m.
    pub east: f64,
    /// Geometric altitude, m.
    pub altitude: f64,
}

impl State {
    /// The Euler-angle state vector.
    pub fn to_vector(&self) -> EulerVector {
        EulerVector::from([
            self.u,
            self.v,
            self.w,
            self.p,
            self.q,
            self.r,
            self.phi,
            self.theta,
            self.psi,
            self.north,
            self.east,
            self.altitude,
        ])
    }

    /// From an Euler-angle state vector.
    pub fn from_vector(x: &EulerVector) -> State {
        State {
            u: x[0],
            v: x[1],
            w: x[2],
            p: x[3],
            q: x[4],
            r: x[5],
            phi: x[6],
            theta: x[7],
            psi: x[8],
            north: x[9],
            east: x[10],
            altitude: x[11],
        }
    }

    /// The quaternion state vector (attitude quaternion rotating NED into body axes).
    pub fn to_quaternion_vector(&self) -> QuaternionVector {
        let q = euler_to_quaternion(self.phi, self.theta, self.psi);
        QuaternionVector::from([
            self.u,
            self.v,
            self.w,
            self.p,
            self.q,
            self.r,
            q[0],
            q[1],
            q[2],
            q[3],
            self.north,
            self.east,
            self.altitude,
        ])
    }

    /// From a quaternion state vector (the quaternion need not be exactly unit).
    pub fn from_quaternion_vector(x: &QuaternionVector) -> State {
        let (phi, theta, psi) = quaternion_to_euler([x[6], x[7], x[8], x[9]]);
        State {
            u: x[0],
            v: x[1],
            w: x[2],
            p: x[3],
            q: x[4],
            r: x[5],
            phi,
            theta,
            psi,
            north: x[10],
            east: x[11],
            altitude: x[12],
        }
    }
}

/// Quaternion (q0, q1, q2, q3) of the 3-2-1 rotation ψ, θ, φ from NED to body axes.
pub fn euler_to_quaternion(phi: f64, theta: f64, psi: f64) -> [f64; 4] {
    let (sf, cf) = (0.5 * phi).sin_cos();
    let (st, ct) = (0.5 * theta).sin_cos();
    let (sp, cp) = (0.5 * psi).sin_cos();
    [
        cf * ct * cp + sf * st * sp,
        sf * ct * cp - cf * st * sp,
        cf * st * cp + sf * ct * sp,
        cf * ct * sp - sf * st * cp,
    ]
}

/// Euler angles (φ, θ, ψ) of a quaternion; it is normalised first.
pub fn quaternion_to_euler(q: [f64; 4]) -> (f64, f64, f64) {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let [q0, q1, q2, q3] = q.map(|c| c / n);
    let phi = (2.0 * (q2 * q3 + q0 * q1)).atan2(q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3);
    // For a unit quaternion the argument is in [−1, 1]; the clamp only absorbs rounding.
    let theta = (-2.0 * (q1 * q3 - q0 * q2)).clamp(-1.0, 1.0).asin();
    let psi = (2.0 * (q1 * q2 + q0 * q3)).atan2(q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3);
    (phi, theta, psi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternion_round_trip() {
        for &(phi, theta, psi) in &[(0.3, -0.2, 1.0), (-1.2, 0.7, -2.5), (0.0, 0.0, 0.0)] {
            let (a, b, c) = quaternion_to_euler(euler_to_quaternion(phi, theta, psi));
            assert!(
                (a - phi).abs() < 1e-12 && (b - theta).abs() < 1e-12 && (c - psi).abs() < 1e-12
            );
        }
    }
}
