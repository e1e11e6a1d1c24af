//! The linear stability-derivative model: the `[aero]` table of an aircraft file.
//!
//! Conventions (docs/conventions.md): derivatives per radian; rates nondimensional with
//! p̂ = pb/2V, q̂ = qc/2V, r̂ = rb/2V, α̇̂ = α̇c/2V; û = (V − V0)/V0. Lift and drag are in
//! stability axes (rotated from body axes by α), side force along body y, moments about body
//! axes at the moment reference point (transferred to the CG by the rigid body): Cl positive right wing down, Cm nose up, Cn nose right.
//! Controls are per radian: δe trailing edge down, δa right aileron trailing edge down, δr
//! trailing edge left.

use serde::{Deserialize, Serialize};

use super::{AeroEvaluation, AeroInput, AeroModel, Coefficients};

/// How drag is modelled.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum DragModel {
    /// CD = CD0 + CL²/(π e AR), with CL the quasi-steady lift (without the α̇ term).
    Polar {
        /// Oswald efficiency e.
        oswald: f64,
        /// Aspect ratio AR.
        aspect_ratio: f64,
    },
    /// CD = CD0 + CD_alpha·α + CD_u·û + CD_de·δe.
    Linear,
}

/// The linear derivative set. Field names are exactly the aircraft file's `[aero]` keys.
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearDerivatives {
    // Lift.
    #[serde(default)]
    pub CL0: f64,
    #[serde(default)]
    pub CL_alpha: f64,
    #[serde(default)]
    pub CL_alphadot: f64,
    #[serde(default)]
    pub CL_q: f64,
    #[serde(default)]
    pub CL_u: f64,
    #[serde(default)]
    pub CL_de: f64,
    // Drag.
    #[serde(default)]
    pub CD0: f64,
    /// Oswald efficiency for the polar (together with `aspect_ratio`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub oswald: Option<f64>,
    /// Aspect ratio for the polar (together with `oswald`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aspect_ratio: Option<f64>,
    /// Mach numbers [min, max] the derivatives hold for (docs/validity.md); flying outside
    /// warns. Absent: [0, 0.7].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub valid_mach: Option<[f64; 2]>,
    /// Angles of attack [min, max] the derivatives hold for, degrees. Absent: [−10, 15].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub valid_alpha_deg: Option<[f64; 2]>,
    /// Largest |β| the derivatives hold for, degrees. Absent: 15.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub valid_beta_deg: Option<f64>,
    #[serde(default)]
    pub CD_alpha: f64,
    #[serde(default)]
    pub CD_u: f64,
    #[serde(default)]
    pub CD_de: f64,
    // Pitching moment.
    #[serde(default)]
    pub Cm0: f64,
    #[serde(default)]
    pub Cm_alpha: f64,
    #[serde(default)]
    pub Cm_alphadot: f64,
    #[serde(default)]
    pub Cm_q: f64,
    #[serde(default)]
    pub Cm_u: f64,
    #[serde(default)]
    pub Cm_de: f64,
    // Side force.
    #[serde(default)]
    pub CY_beta: f64,
    #[serde(default)]
    pub CY_p: f64,
    #[serde(default)]
    pub CY_r: f64,
    #[serde(default)]
    pub CY_da: f64,
    #[serde(default)]
    pub CY_dr: f64,
    // Rolling moment.
    #[serde(default)]
    pub Cl_beta: f64,
    #[serde(default)]
    pub Cl_p: f64,
    #[serde(default)]
    pub Cl_r: f64,
    #[serde(default)]
    pub Cl_da: f64,
    #[serde(default)]
    pub Cl_dr: f64,
    // Yawing moment.
    #[serde(default)]
    pub Cn_beta: f64,
    #[serde(default)]
    pub Cn_p: f64,
    #[serde(default)]
    pub Cn_r: f64,
    #[serde(default)]
    pub Cn_da: f64,
    #[serde(default)]
    pub Cn_dr: f64,
    // Sideslip-rate terms, per rad of β̇̂ = β̇b/2V (the forced-oscillation lateral split,
    // docs/uvlm.md); written only when nonzero, so files without them stay as they were.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub CY_betadot: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub Cl_betadot: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub Cn_betadot: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

impl Default for LinearDerivatives {
    fn default() -> Self {
        // All derivatives zero, linear drag: a file with an empty [aero] table.
        LinearDerivatives {
            CL0: 0.0,
            CL_alpha: 0.0,
            CL_alphadot: 0.0,
            CL_q: 0.0,
            CL_u: 0.0,
            CL_de: 0.0,
            CD0: 0.0,
            oswald: None,
            aspect_ratio: None,
            valid_mach: None,
            valid_alpha_deg: None,
            valid_beta_deg: None,
            CD_alpha: 0.0,
            CD_u: 0.0,
            CD_de: 0.0,
            Cm0: 0.0,
            Cm_alpha: 0.0,
            Cm_alphadot: 0.0,
            Cm_q: 0.0,
            Cm_u: 0.0,
            Cm_de: 0.0,
            CY_beta: 0.0,
            CY_p: 0.0,
            CY_r: 0.0,
            CY_da: 0.0,
            CY_dr: 0.0,
            Cl_beta: 0.0,
            Cl_p: 0.0,
            Cl_r: 0.0,
            Cl_da: 0.0,
            Cl_dr: 0.0,
            Cn_beta: 0.0,
            Cn_p: 0.0,
            Cn_r: 0.0,
            Cn_da: 0.0,
            Cn_dr: 0.0,
            CY_betadot: 0.0,
            Cl_betadot: 0.0,
            Cn_betadot: 0.0,
        }
    }
}

/// Lists the derivative fields once and derives from that list the key table and the
/// by-name accessors, so the three can never disagree.
macro_rules! derivative_fields {
    ($($field:ident),* ; $($extra:ident),* $(,)?) => {
        /// Every `[aero]` derivative key, in file order (`oswald` and `aspect_ratio`, the polar's
        /// parameters, are keys too but not derivatives), except [`BETADOT_NAMES`].
        pub const DERIVATIVE_NAMES: &[&str] = &[$(stringify!($field)),*];

        /// The sideslip-rate keys (CY_betadot, Cl_betadot, Cn_betadot): reachable by name like
        /// the others but listed apart, so documents that list every derivative of
        /// [`DERIVATIVE_NAMES`] are unchanged for models without them.
        pub const BETADOT_NAMES: &[&str] = &[$(stringify!($extra)),*];

        impl LinearDerivatives {
            /// Mutable access to a derivative by its `[aero]` key (also `oswald`,
            /// `aspect_ratio`, which are created at 0 if absent).
            pub fn get_mut(&mut self, name: &str) -> Option<&mut f64> {
                match name {
                    $(stringify!($field) => Some(&mut self.$field),)*
                    $(stringify!($extra) => Some(&mut self.$extra),)*
                    "oswald" => Some(self.oswald.get_or_insert(0.0)),
                    "aspect_ratio" => Some(self.aspect_ratio.get_or_insert(0.0)),
                    _ => None,
                }
            }

            /// A derivative by its `[aero]` key (also `oswald`, `aspect_ratio` if present).
            pub fn get(&self, name: &str) -> Option<f64> {
                match name {
                    $(stringify!($field) => Some(self.$field),)*
                    $(stringify!($extra) => Some(self.$extra),)*
                    "oswald" => self.oswald,
                    "aspect_ratio" => self.aspect_ratio,
                    _ => None,
                }
            }
        }
    };
}

derivative_fields!(
    CL0,
    CL_alpha,
    CL_alphadot,
    CL_q,
    CL_u,
    CL_de,
    CD0,
    CD_alpha,
    CD_u,
    CD_de,
    Cm0,
    Cm_alpha,
    Cm_alphadot,
    Cm_q,
    Cm_u,
    Cm_de,
    CY_beta,
    CY_p,
    CY_r,
    CY_da,
    CY_dr,
    Cl_beta,
    Cl_p,
    Cl_r,
    Cl_da,
    Cl_dr,
    Cn_beta,
    Cn_p,
    Cn_r,
    Cn_da,
    Cn_dr;
    CY_betadot,
    Cl_betadot,
    Cn_betadot,
);

impl LinearDerivatives {
    /// The drag model implied by the keys present: a polar when both `oswald` and
    /// `aspect_ratio` are given, else linear.
    pub fn drag_model(&self) -> DragModel {
        match (self.oswald, self.aspect_ratio) {
            (Some(oswald), Some(aspect_ratio)) => DragModel::Polar {
                oswald,
                aspect_ratio,
            },
            _ => DragModel::Linear,
        }
    }

    /// The α, β and Mach range the derivatives hold for (the file's `valid_*` keys, defaults
    /// for the rest; see [`crate::validity::LinearRange`]).
    pub fn range(&self) -> crate::validity::LinearRange {
        crate::validity::LinearRange::from_file(
            self.valid_alpha_deg,
            self.valid_beta_deg,
            self.valid_mach,
        )
    }

    /// Quasi-steady lift coefficient (everything but the α̇ term).
    fn lift(&self, input: &AeroInput) -> f64 {
        self.CL0
            + self.CL_alpha * input.alpha
            + self.CL_q * input.q_hat
            + self.CL_u * input.u_hat
            + self.CL_de * input.controls.elevator
    }
}

impl AeroModel for LinearDerivatives {
    #[inline]
    fn evaluate(&self, input: &AeroInput) -> AeroEvaluation {
        let c = &input.controls;
        let lift = self.lift(input);
        let drag = match self.drag_model() {
            DragModel::Polar {
                oswald,
                aspect_ratio,
            } => self.CD0 + lift * lift / (std::f64::consts::PI * oswald * aspect_ratio),
            DragModel::Linear => {
                self.CD0
                    + self.CD_alpha * input.alpha
                    + self.CD_u * input.u_hat
                    + self.CD_de * c.elevator
            }
        };
        let base = Coefficients {
            lift,
            drag,
            side: self.CY_beta * input.beta
                + self.CY_p * input.p_hat
                + self.CY_r * input.r_hat
                + self.CY_da * c.aileron
                + self.CY_dr * c.rudder,
            roll: self.Cl_beta * input.beta
                + self.Cl_p * input.p_hat
                + self.Cl_r * input.r_hat
                + self.Cl_da * c.aileron
                + self.Cl_dr * c.rudder,
            pitch: self.Cm0
                + self.Cm_alpha * input.alpha
                + self.Cm_q * input.q_hat
                + self.Cm_u * input.u_hat
                + self.Cm_de * c.elevator,
            yaw: self.Cn_beta * input.beta
                + self.Cn_p * input.p_hat
                + self.Cn_r * input.r_hat
                + self.Cn_da * c.aileron
                + self.Cn_dr * c.rudder,
        };
        AeroEvaluation {
            base,
            per_alphadot_hat: Coefficients {
                lift: self.CL_alphadot,
                pitch: self.Cm_alphadot,
                ..Coefficients::default()
            },
        }
    }

    #[inline]
    fn per_betadot_hat(&self, _input: &AeroInput) -> Coefficients {
        Coefficients {
            side: self.CY_betadot,
            roll: self.Cl_betadot,
            yaw: self.Cn_betadot,
            ..Coefficients::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_is_a_file_key_and_reachable_by_name() {
        for (i, name) in DERIVATIVE_NAMES.iter().enumerate() {
            let mut d = LinearDerivatives::default();
            let value = 1.0 + i as f64;
            *d.get_mut(name).unwrap() = value;
            assert_eq!(d.get(name), Some(value));
            // The accessor's name is the serialised key, so files and --param agree.
            let text = toml::to_string(&d).unwrap();
            assert!(
                text.contains(&format!("{name} = {value:?}")),
                "{name}: {text}"
            );
        }
        assert_eq!(DERIVATIVE_NAMES.len(), 31);
        assert!(LinearDerivatives::default().get("Cm_alfa").is_none());
    }
}
