//! The Stevens & Lewis F-16 aerodynamics as an [`AeroModel`]: the book's component build-up
//! (its subroutine F, "look-up tables and component buildup" and "add damping derivatives")
//! mapped to dynstab's conventions.
//!
//! Mapping (`docs/f16.md` has the derivation):
//! - α, β: the same definitions (α = atan(w/u), β = asin(v/V)); the tables take degrees.
//! - Controls: the book's EL, AIL, RDR (degrees) have dynstab's signs — EL positive trailing
//!   edge down (CM falls with EL), AIL positive gives a negative rolling moment (DLDA < 0),
//!   RDR positive gives a negative yawing moment and positive side force (DNDR < 0, CY > 0).
//!   So δ_book = δ·180/π for each of the three.
//! - Rates: the book multiplies by b/2V and c̄/2V, i.e. it uses p̂, q̂, r̂ as dynstab does.
//! - Forces: the book's body-axis CX, CZ become CL = CX sin α − CZ cos α and
//!   CD = −CX cos α − CZ sin α (inverse of docs/conventions.md's X, Z formulas); CY is unchanged.
//! - Moments: Cl, Cm, Cn about the reference point 0.35 c̄ (the book's XCGR). The book's CG
//!   transfer CM + CZ(xcgr − xcg), CN − CY(xcgr − xcg)c̄/b is left to the aircraft's generic
//!   CG shift, which applies it to the same total (damped) CZ and CY.
//! - No α̇ terms and no Mach dependence: the model has none.

use super::tables::{self, Damping};
use crate::aero::{AeroEvaluation, AeroInput, AeroModel, Coefficients};

/// Body-axis coefficients in the book's form, at the reference point 0.35 c̄.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BodyCoefficients {
    /// CX, body x force.
    pub cx: f64,
    /// CY, body y force.
    pub cy: f64,
    /// CZ, body z force.
    pub cz: f64,
    /// Cl, rolling moment (reference length b).
    pub cl: f64,
    /// Cm, pitching moment (reference length c̄).
    pub cm: f64,
    /// Cn, yawing moment (reference length b).
    pub cn: f64,
}

/// The book's inputs to its coefficient build-up: angles and deflections in degrees,
/// nondimensional rates p̂ = pb/2V, q̂ = qc̄/2V, r̂ = rb/2V.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BookInput {
    /// α, degrees.
    pub alpha_deg: f64,
    /// β, degrees.
    pub beta_deg: f64,
    /// Elevator EL, degrees, positive trailing edge down.
    pub elevator_deg: f64,
    /// Aileron AIL, degrees, positive for a left (negative) rolling moment.
    pub aileron_deg: f64,
    /// Rudder RDR, degrees, positive for a left (negative) yawing moment.
    pub rudder_deg: f64,
    /// p̂ = pb/2V.
    pub p_hat: f64,
    /// q̂ = qc̄/2V.
    pub q_hat: f64,
    /// r̂ = rb/2V.
    pub r_hat: f64,
}

/// Static coefficients (zero rates) at the reference point: the table look-ups with the
/// aileron normalised by 20° and the rudder by 30°, as the book does.
fn static_coefficients(i: &BookInput) -> BodyCoefficients {
    let (a, b) = (i.alpha_deg, i.beta_deg);
    let aileron = i.aileron_deg / 20.0;
    let rudder = i.rudder_deg / 30.0;
    BodyCoefficients {
        cx: tables::cx(a, i.elevator_deg),
        cy: tables::cy(b, i.aileron_deg, i.rudder_deg),
        cz: tables::cz(a, b, i.elevator_deg),
        cl: tables::cl(a, b) + tables::dlda(a, b) * aileron + tables::dldr(a, b) * rudder,
        cm: tables::cm(a, i.elevator_deg),
        cn: tables::cn(a, b) + tables::dnda(a, b) * aileron + tables::dndr(a, b) * rudder,
    }
}

/// Adds the rate damping terms (damping derivatives at α times p̂, q̂, r̂).
fn add_damping(c: BodyCoefficients, d: &Damping, i: &BookInput) -> BodyCoefficients {
    BodyCoefficients {
        cx: c.cx + d.CXq * i.q_hat,
        cy: c.cy + d.CYr * i.r_hat + d.CYp * i.p_hat,
        cz: c.cz + d.CZq * i.q_hat,
        cl: c.cl + d.Clr * i.r_hat + d.Clp * i.p_hat,
        cm: c.cm + d.Cmq * i.q_hat,
        cn: c.cn + d.Cnr * i.r_hat + d.Cnp * i.p_hat,
    }
}

/// The book's total body-axis coefficients about 0.35 c̄ (subroutine F before its CG
/// transfer).
pub fn book_coefficients(input: &BookInput) -> BodyCoefficients {
    add_damping(
        static_coefficients(input),
        &tables::damp(input.alpha_deg),
        input,
    )
}

/// Converts body-axis coefficients to dynstab's [`Coefficients`] (lift and drag in stability
/// axes) at angle of attack `alpha` (rad).
pub fn to_stability_axes(c: &BodyCoefficients, alpha: f64) -> Coefficients {
    let (s, co) = alpha.sin_cos();
    Coefficients {
        lift: c.cx * s - c.cz * co,
        drag: -c.cx * co - c.cz * s,
        side: c.cy,
        roll: c.cl,
        pitch: c.cm,
        yaw: c.cn,
    }
}

/// The Stevens & Lewis nonlinear F-16 aerodynamic model (NASA TP-1538 data), moments about
/// 0.35 c̄.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct F16Aero;

impl F16Aero {
    /// The book's input for a dynstab [`AeroInput`] (radians → degrees, signs unchanged).
    pub fn book_input(input: &AeroInput) -> BookInput {
        BookInput {
            alpha_deg: input.alpha.to_degrees(),
            beta_deg: input.beta.to_degrees(),
            elevator_deg: input.controls.elevator.to_degrees(),
            aileron_deg: input.controls.aileron.to_degrees(),
            rudder_deg: input.controls.rudder.to_degrees(),
            p_hat: input.p_hat,
            q_hat: input.q_hat,
            r_hat: input.r_hat,
        }
    }
}

impl AeroModel for F16Aero {
    fn evaluate(&self, input: &AeroInput) -> AeroEvaluation {
        let body = book_coefficients(&Self::book_input(input));
        AeroEvaluation {
            base: to_stability_axes(&body, input.alpha),
            per_alphadot_hat: Coefficients::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::Controls;

    #[test]
    fn stability_axes_round_trip_to_the_body_forces() {
        let body = BodyCoefficients {
            cx: 0.05,
            cy: -0.1,
            cz: -1.2,
            cl: 0.01,
            cm: -0.02,
            cn: 0.03,
        };
        let alpha = 0.3_f64;
        let c = to_stability_axes(&body, alpha);
        let (s, co) = alpha.sin_cos();
        // docs/conventions.md: X = CL sinα − CD cosα, Z = −CL cosα − CD sinα.
        assert!((c.lift * s - c.drag * co - body.cx).abs() < 1e-15);
        assert!((-c.lift * co - c.drag * s - body.cz).abs() < 1e-15);
    }

    #[test]
    fn control_signs_match_the_conventions() {
        let at = |elevator: f64, aileron: f64, rudder: f64| {
            F16Aero
                .evaluate(&AeroInput {
                    alpha: 0.05,
                    controls: Controls {
                        elevator,
                        aileron,
                        rudder,
                        thrust_change: 0.0,
                        throttle: 0.0,
                    },
                    ..AeroInput::default()
                })
                .base
        };
        let zero = at(0.0, 0.0, 0.0);
        let d = 0.1;
        assert!(at(d, 0.0, 0.0).pitch < zero.pitch, "Cm_de < 0");
        assert!(at(d, 0.0, 0.0).lift > zero.lift, "CL_de > 0");
        assert!(at(0.0, d, 0.0).roll < zero.roll, "Cl_da < 0");
        assert!(at(0.0, 0.0, d).yaw < zero.yaw, "Cn_dr < 0");
        assert!(at(0.0, 0.0, d).side > zero.side, "CY_dr > 0");
    }

    #[test]
    fn statically_stable_in_yaw_and_roll_at_low_alpha() {
        let c = |beta: f64| {
            F16Aero
                .evaluate(&AeroInput {
                    alpha: 2f64.to_radians(),
                    beta,
                    ..AeroInput::default()
                })
                .base
        };
        let b = 2f64.to_radians();
        assert!(c(b).yaw > 0.0 && c(-b).yaw < 0.0, "Cn_beta > 0");
        assert!(c(b).roll < 0.0, "Cl_beta < 0");
    }
}
