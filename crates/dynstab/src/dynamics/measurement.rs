//! What flight-test sensors read from a simulated state: the specific force at the CG.
//!
//! An accelerometer at the CG measures the non-gravitational force per unit mass (aerodynamic
//! plus thrust), in body axes: a = (u̇ − (r v − q w), v̇ − (p w − r u), ẇ − (q u − p v)) − g_b
//! (Klein & Morelli, *Aircraft System Identification*, AIAA 2006, eq. 3.34 with the gravity
//! term moved). In steady level flight it reads (g sinθ, 0, −g cosθ).

use crate::aero::AeroModel;

use super::rigid_body::RigidBody;
use super::simulate::Sample;

/// The specific force (aerodynamic + thrust force over mass) at the CG of `body` in the state
/// of `sample`, body axes, m/s²: what ideal accelerometers at the CG read.
///
/// The air-relative velocity is rebuilt from the sample's air data (so a wind in force at the
/// sample is accounted for), the α̇ and β̇ terms are those the equations of motion solve.
pub fn specific_force<M: AeroModel>(body: &RigidBody<M>, sample: &Sample) -> [f64; 3] {
    let x = &sample.state;
    let (sa, ca) = sample.air.alpha.sin_cos();
    let (sb, cb) = sample.air.beta.sin_cos();
    let v = sample.air.airspeed;
    let air_velocity = [v * ca * cb, v * sb, v * sa * cb];
    let (sp, cp) = x.phi.sin_cos();
    let (st, ct) = x.theta.sin_cos();
    let gravity = body.gravity_from_euler(sp, cp, st, ct);
    let n = body.engine_state_count().min(sample.engine.len());
    let (acc, _) = body.body_accelerations(
        [x.u, x.v, x.w],
        air_velocity,
        [x.p, x.q, x.r],
        gravity,
        x.altitude,
        &sample.controls,
        &sample.engine[..n],
    );
    [
        acc.velocity[0] - (x.r * x.v - x.q * x.w) - gravity[0],
        acc.velocity[1] - (x.p * x.w - x.r * x.u) - gravity[1],
        acc.velocity[2] - (x.q * x.u - x.p * x.v) - gravity[2],
    ]
}
