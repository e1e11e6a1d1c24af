//! Flight mechanics: the 6-DOF rigid body, its integration in time, control inputs and wind.
//!
//! The pipeline is split as JSBSim splits it: the aerodynamic model ([`crate::aero`]) gives
//! coefficients, [`rigid_body`] turns them into accelerations, [`equations`] adds the attitude
//! and position kinematics, [`integrate`] advances the state, [`mod@simulate`] drives a run with
//! [`inputs`] and [`wind`], and [`classify`] judges a response.

pub mod classify;
pub mod ensemble;
pub mod equations;
pub mod inputs;
pub mod integrate;
pub mod measurement;
pub mod rigid_body;
pub mod simulate;
pub mod state;
pub mod turbulence;
pub mod wind;

pub use inputs::{Channel, ControlSchedule, InputSignal, Shape, TabulatedInput};
pub use rigid_body::{AirData, RigidBody};
pub use simulate::{
    Attitude, DegreesOfFreedom, Departure, DepartureCriteria, FlightEnd, Integrator, Sample,
    SimulationOptions, Stop, Trajectory, simulate, simulate_streaming,
};
pub use state::State;
pub use wind::{
    Calm, CombinedWind, CrosswindPulse, CrosswindStep, OneMinusCosine, SineGust, SteadyWind,
    WindField,
};
