//! The ODE integrators the simulation uses. They are general numerics and live in
//! [`crate::numerics::ode`]; this module keeps the `dynamics::integrate` path.

pub use crate::numerics::ode::{Dopri5, StepStats, Tolerance, rk4_step};
