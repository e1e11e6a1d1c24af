//! Propulsion models: throttle → thrust, with optional engine states (e.g. a power lag) and
//! the engine's angular momentum.
//!
//! A [`PropulsionModel`] gives thrust along body x through the CG and the engine's angular
//! momentum h in body axes; the rigid body adds −ω × h to the moment equations
//! (Stevens, Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed., §1.7, with a rotor:
//! I ω̇ + ω × (I ω + h) = M). Engine states are integrated with the rigid-body states and held
//! at [`PropulsionModel::steady_state`] in trim.
//!
//! Models: [`ThrustTable`] (thrust over throttle, altitude and Mach with an optional lag, from an
//! aircraft file) and [`F16Engine`] (the Stevens & Lewis F-16's, [`f16_engine`]).

pub mod f16_engine;
mod table;

pub use f16_engine::F16Engine;
pub use table::ThrustTable;

/// Most engine states a model may have (the state derivative uses fixed-size buffers).
pub const MAX_ENGINE_STATES: usize = 4;

/// A propulsion model.
pub trait PropulsionModel: Send + Sync + std::fmt::Debug {
    /// Number of engine states (e.g. 1 for a first-order power lag).
    fn state_count(&self) -> usize {
        0
    }
    /// Thrust along body x through the CG, N, and engine angular momentum in body axes, kg·m²/s.
    fn output(&self, throttle: f64, engine: &[f64], altitude: f64, mach: f64) -> PropulsionOutput;
    /// Time derivatives of the engine states (`rates.len() == state_count()`).
    fn state_rates(&self, _throttle: f64, _engine: &[f64], _rates: &mut [f64]) {}
    /// Engine states in equilibrium at `throttle` (for trim).
    fn steady_state(&self, _throttle: f64, _engine: &mut [f64]) {}
    /// Admissible throttle range.
    fn throttle_range(&self) -> (f64, f64) {
        (0.0, 1.0)
    }

    /// The model's type (`std::any::type_name`), so that a writer that knows one particular
    /// engine (the JSBSim export of the built-in F-16's) can recognise it.
    fn type_name(&self) -> &'static str {
        std::any::type_name::<Self>()
    }
}

/// What a propulsion model produces at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PropulsionOutput {
    /// Thrust along body x through the CG, N.
    pub thrust: f64,
    /// Engine angular momentum in body axes, kg·m²/s.
    pub angular_momentum: [f64; 3],
}
