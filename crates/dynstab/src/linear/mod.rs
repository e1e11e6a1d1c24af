//! Linear flight dynamics about trim: linearization (numerical Jacobian of the 6-DOF and the
//! textbook small-perturbation equations), named eigenmodes with their approximations,
//! transfer functions, frequency and time responses, and the V-tail thesis's 2-DOF Dutch-roll model under
//! crosswind and gusts. See `docs/linear.md`.

pub mod avl_system;
pub mod crosscheck;
pub mod dutch_roll;
pub mod frequency_bands;
pub mod linearize;
pub mod modes;
pub mod state_space;
pub mod transfer;
pub mod uncertainty;

pub use avl_system::avl_linearization;
pub use linearize::{
    DimensionalDerivatives, FlightReference, Linearization, SixDofJacobian, jacobian_6dof,
    lift_slope, linearize, linearize_at, linearize_numerical,
};
pub use modes::{Approximation, ModalAnalysis, Mode, ModeName, analyse};
pub use state_space::{Siso, StateSpace};
pub use transfer::{BodePoint, ResponseKind, TimeResponse, TransferFunction, time_response};

use crate::error::{Error, Result};

/// Every input name any channel accepts.
pub const INPUTS: [&str; 6] = [
    "elevator",
    "aileron",
    "rudder",
    "throttle",
    "crosswind",
    "gust",
];
/// Every output name any channel accepts.
pub const OUTPUTS: [&str; 12] = [
    "u", "w", "alpha", "theta", "q", "n_z", "v", "beta", "p", "r", "phi", "psi",
];

impl Linearization {
    /// The SISO channel from `input` to `output`, from the longitudinal or lateral model.
    /// Longitudinal and lateral motions decouple about a symmetric trim, so a cross pair
    /// (e.g. elevator → β) is refused with an explanation rather than returned as zero.
    pub fn channel(&self, input: &str, output: &str) -> Result<Siso> {
        let long_in = self.longitudinal.input_index(input).is_some();
        let lat_in = self.lateral.input_index(input).is_some();
        let long_out = self.longitudinal.output_index(output).is_some();
        let lat_out = self.lateral.output_index(output).is_some();
        if !long_in && !lat_in {
            return Err(Error::InvalidInput(format!(
                "unknown input '{input}' (inputs: {})",
                INPUTS.join(", ")
            )));
        }
        if !long_out && !lat_out {
            return Err(Error::InvalidInput(format!(
                "unknown output '{output}' (outputs: {})",
                OUTPUTS.join(", ")
            )));
        }
        match (long_in, long_out, lat_in, lat_out) {
            (true, true, _, _) => self.longitudinal.siso(input, output),
            // ψ neither feeds back nor is seen by the other outputs: drop it (and its pole at
            // the origin) unless ψ itself is wanted, so the realisation is minimal.
            (_, _, true, true) if output == "psi" => self.lateral.siso(input, output),
            (_, _, true, true) => self
                .lateral
                .sub_states(&["v", "p", "r", "phi"])?
                .siso(input, output),
            _ => Err(Error::InvalidInput(format!(
                "'{input}' is a {} input and '{output}' a {} output: about a symmetric \
                 (wings-level) trim the longitudinal and lateral motions decouple, so this \
                 transfer function is identically zero",
                if long_in { "longitudinal" } else { "lateral" },
                if long_out { "longitudinal" } else { "lateral" },
            ))),
        }
    }

    /// The factored transfer function from `input` to `output`.
    pub fn transfer_function(&self, input: &str, output: &str) -> Result<TransferFunction> {
        TransferFunction::from_siso(&self.channel(input, output)?)
    }
}

impl TransferFunction {
    /// The DC gain, or a clear error when the system has a pole at the origin.
    pub fn require_dc_gain(&self) -> Result<f64> {
        self.dc_gain.ok_or_else(|| {
            Error::Numerical(format!(
                "singular system: {} → {} has a pole at s = 0 (an integrator), so it has no \
                 steady-state gain",
                self.input, self.output
            ))
        })
    }
}
