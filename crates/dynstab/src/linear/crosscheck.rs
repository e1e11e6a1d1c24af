//! Independent check of a linearization: the textbook small-perturbation state spaces
//! ([`super::linearize()`], Etkin & Reid, *Dynamics of Flight: Stability and Control*, ch. 4)
//! against the numerical Jacobian of the nonlinear 6-DOF equations at the same trim
//! ([`super::jacobian_6dof`]). Two constructions that share no code beyond the aerodynamic
//! model agree only if both are right.

use serde::Serialize;

use super::linearize::{Linearization, jacobian_6dof, relative_discrepancy};
use crate::aircraft::Aircraft;
use crate::error::Result;

/// Entries smaller than this fraction of the largest entry of their row or column are compared
/// against that scale rather than against their own (near-zero) size.
pub const RELATIVE_FLOOR: f64 = 1e-6;

/// Result of the cross-check (the `linearization_check` object of `dynstab modes --json`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinearizationCheck {
    /// Largest entry-wise relative difference between the Jacobian's and the textbook A
    /// matrices, longitudinal and lateral (dimensionless; see [`relative_discrepancy`]).
    pub jacobian_vs_textbook_max_relative_difference: f64,
}

/// Compares `lin` (textbook construction for `aircraft`) with the numerical Jacobian of the
/// 6-DOF equations at `lin.trim`.
pub fn crosscheck(aircraft: &Aircraft, lin: &Linearization) -> Result<LinearizationCheck> {
    let jacobian = jacobian_6dof(aircraft, aircraft.aero.clone(), &lin.trim)?;
    let longitudinal = relative_discrepancy(
        &jacobian.longitudinal()?.a,
        &lin.longitudinal.a,
        RELATIVE_FLOOR,
    );
    let lateral = relative_discrepancy(&jacobian.lateral()?.a, &lin.lateral.a, RELATIVE_FLOOR);
    Ok(LinearizationCheck {
        jacobian_vs_textbook_max_relative_difference: longitudinal.max(lateral),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::linearize;
    use crate::trim::TrimTarget;

    fn navion() -> Aircraft {
        Aircraft::load_named_or_file("navion").unwrap()
    }

    #[test]
    fn the_two_constructions_agree_on_the_navion() {
        let ac = navion();
        let lin = linearize(&ac, &TrimTarget::level(&ac)).unwrap();
        let check = crosscheck(&ac, &lin).unwrap();
        // Central differences with steps of 1e-5 of each scale: truncation and round-off both
        // below ~1e-7 relative.
        assert!(
            check.jacobian_vs_textbook_max_relative_difference < 1e-5,
            "{check:?}"
        );
    }

    #[test]
    fn a_wrong_entry_in_the_textbook_model_is_detected() {
        let ac = navion();
        let mut lin = linearize(&ac, &TrimTarget::level(&ac)).unwrap();
        // Zu (row w, column u) off by 1 %.
        lin.longitudinal.a[(1, 0)] *= 1.01;
        let check = crosscheck(&ac, &lin).unwrap();
        let d = check.jacobian_vs_textbook_max_relative_difference;
        assert!(d > 0.009, "{d}");
    }
}
