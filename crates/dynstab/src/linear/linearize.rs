//! Linearization about trim, two independent ways:
//!
//! 1. [`jacobian_6dof`]: central-difference Jacobians ∂f/∂x, ∂f/∂u of the nonlinear 12-state
//!    Euler-angle equations ([`crate::dynamics::equations::euler_derivative`]) at the trimmed
//!    state. Works for any [`AeroModel`].
//! 2. [`linearize_at`]: the textbook small-perturbation equations (Etkin & Reid, *Dynamics of
//!    Flight*, ch. 4; Nelson, *Flight Stability and Automatic Control*, ch. 3–5) written in body
//!    axes about a trim with U0 = V0 cos α0, W0 = V0 sin α0, θ0, from the dimensional
//!    derivatives of the linear derivative model ([`DimensionalDerivatives`]).
//!
//! Both give the longitudinal model on (u, w, q, θ) and the lateral model on (v, p, r, φ, ψ);
//! `tests/it/linear_modes.rs` checks that they agree to 1e-6 relative. [`linearize`] uses the
//! textbook form for the linear derivative model with simple thrust and the numerical Jacobian
//! for every other model ([`linearize_numerical`]); an engine model's states are appended to the
//! longitudinal states (named `engine`, or `engine_0`, `engine_1`, … for several) and its
//! throttle fraction is the `throttle` input.
//!
//! CG position: the aero moments are about the moment reference point, d = x_ref − x_cg ahead of
//! the CG; the textbook form uses the transferred derivatives Cm_x − (d/c)·∂CZ/∂x and
//! Cn_x + (d/b)·CY_x, as the rigid body does.
//!
//! Longitudinal (q0 = p0 = r0 = φ0 = 0), with the α̇ effect through α̇ = (U0 ẇ − W0 u̇)/V0²:
//!   u̇ = Xu u + Xw w + (Xq − W0) q − g cosθ0 θ + X_α̇ α̇ + Xδe δe + δT/m
//!   ẇ = Zu u + Zw w + (Zq + U0) q − g sinθ0 θ + Z_α̇ α̇ + Zδe δe
//!   q̇ = Mu u + Mw w + Mq q + M_α̇ α̇ + Mδe δe,   θ̇ = q
//! i.e. E ẋ = A0 x + B0 u with E = I − d sᵀ, solved by Sherman–Morrison.
//! Lateral, with the Ixz-coupled (primed) moments L' = (Izz L + Ixz N)/Γ, N' = (Ixz L + Ixx N)/Γ:
//!   v̇ = Yv v + (Yp + W0) p + (Yr − U0) r + g cosθ0 φ + Yδ δ
//!   ṗ = L'v v + L'p p + L'r r + L'δ δ,   ṙ = N'v v + N'p p + N'r r + N'δ δ
//!   φ̇ = p + tanθ0 r,   ψ̇ = r / cosθ0,
//! plus Y_β̇, L_β̇, N_β̇ β̇ terms with β̇ = v̇/V0 (the model's CY_betadot, Cl_betadot, Cn_betadot),
//! folded in by the same Sherman–Morrison step as α̇.
//! Disturbance inputs enter through the aerodynamic terms only (air-relative velocity):
//! `gust` is the NED down wind w_g (body components (−sinθ0, 0, cosθ0)·w_g), `crosswind` the NED
//! east wind (body y for heading 0).

use nalgebra::DMatrix;
use serde::Serialize;

use super::state_space::StateSpace;
use crate::aero::{AeroInput, AeroModel, Controls, DragModel, LinearDerivatives};
use crate::aircraft::{Aircraft, Propulsion};
use crate::atmosphere::G0;
use crate::dynamics::RigidBody;
use crate::dynamics::equations::euler_derivative_with_engine;
use crate::dynamics::state::{EULER_STATES, EulerVector, index};
use crate::error::{Error, Result};
use crate::numerics::jacobian::central_difference;
use crate::propulsion::MAX_ENGINE_STATES;
use crate::trim::{Trim, TrimTarget, trim};

/// Longitudinal states, in order: u (m/s), w (m/s), q (rad/s), θ (rad).
pub const LONGITUDINAL_STATES: [&str; 4] = ["u", "w", "q", "theta"];
/// Longitudinal inputs: elevator (rad), throttle (thrust change, N), gust (NED down wind, m/s).
pub const LONGITUDINAL_INPUTS: [&str; 3] = ["elevator", "throttle", "gust"];
/// Longitudinal outputs: u, w (m/s), air-relative α (rad), q (rad/s), θ (rad), n_z (g, load
/// factor change, positive up).
pub const LONGITUDINAL_OUTPUTS: [&str; 6] = ["u", "w", "alpha", "q", "theta", "n_z"];
/// Lateral states: v (m/s), p, r (rad/s), φ, ψ (rad).
pub const LATERAL_STATES: [&str; 5] = ["v", "p", "r", "phi", "psi"];
/// Lateral inputs: aileron, rudder (rad), crosswind (NED east wind, m/s).
pub const LATERAL_INPUTS: [&str; 3] = ["aileron", "rudder", "crosswind"];
/// Lateral outputs: v (m/s), air-relative β (rad), p, r (rad/s), φ, ψ (rad).
pub const LATERAL_OUTPUTS: [&str; 6] = ["v", "beta", "p", "r", "phi", "psi"];

/// Dimensional stability derivatives in body axes at trim, SI. Forces are per unit mass
/// (X·/m, Y·/m, Z·/m), moments per unit inertia (M/Iyy, L/Ixx, N/Izz); the `_primed` lateral
/// moments include the Ixz coupling (L' = (Izz L + Ixz N)/Γ, N' = (Ixz L + Ixx N)/Γ, per unit
/// moment, Γ = Ixx Izz − Ixz²). Units: Xu, Xw, Zu, Zw, Yv [1/s]; Xq, Zq, Yp, Yr [m/s per rad/s];
/// Mu, Mw, Lv, Nv [1/(m s)]; Mq, Lp, Lr, Np, Nr [1/s]; Xwdot, Zwdot [−]; Mwdot [1/m];
/// control derivatives per rad (forces m/s², moments 1/s²); Xdt per N (1/kg).
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DimensionalDerivatives {
    /// ∂(X/m)/∂u.
    pub Xu: f64,
    /// ∂(X/m)/∂w.
    pub Xw: f64,
    /// ∂(X/m)/∂q.
    pub Xq: f64,
    /// ∂(X/m)/∂ẇ (α̇ effect).
    pub Xwdot: f64,
    /// ∂(X/m)/∂u̇ (α̇ effect, non-zero for α0 ≠ 0).
    pub Xudot: f64,
    /// ∂(X/m)/∂δe.
    pub Xde: f64,
    /// ∂(X/m)/∂thrust.
    pub Xdt: f64,
    /// ∂(Z/m)/∂u.
    pub Zu: f64,
    /// ∂(Z/m)/∂w.
    pub Zw: f64,
    /// ∂(Z/m)/∂q.
    pub Zq: f64,
    /// ∂(Z/m)/∂ẇ (α̇ effect).
    pub Zwdot: f64,
    /// ∂(Z/m)/∂u̇ (α̇ effect, non-zero for α0 ≠ 0).
    pub Zudot: f64,
    /// ∂(Z/m)/∂δe.
    pub Zde: f64,
    /// ∂(M/Iyy)/∂u.
    pub Mu: f64,
    /// ∂(M/Iyy)/∂w.
    pub Mw: f64,
    /// ∂(M/Iyy)/∂q.
    pub Mq: f64,
    /// ∂(M/Iyy)/∂ẇ (α̇ effect).
    pub Mwdot: f64,
    /// ∂(M/Iyy)/∂u̇ (α̇ effect, non-zero for α0 ≠ 0).
    pub Mudot: f64,
    /// ∂(M/Iyy)/∂δe.
    pub Mde: f64,
    /// ∂(Y/m)/∂v.
    pub Yv: f64,
    /// ∂(Y/m)/∂p.
    pub Yp: f64,
    /// ∂(Y/m)/∂r.
    pub Yr: f64,
    /// ∂(Y/m)/∂δa.
    pub Yda: f64,
    /// ∂(Y/m)/∂δr.
    pub Ydr: f64,
    /// ∂(L/Ixx)/∂v.
    pub Lv: f64,
    /// ∂(L/Ixx)/∂p.
    pub Lp: f64,
    /// ∂(L/Ixx)/∂r.
    pub Lr: f64,
    /// ∂(L/Ixx)/∂δa.
    pub Lda: f64,
    /// ∂(L/Ixx)/∂δr.
    pub Ldr: f64,
    /// ∂(N/Izz)/∂v.
    pub Nv: f64,
    /// ∂(N/Izz)/∂p.
    pub Np: f64,
    /// ∂(N/Izz)/∂r.
    pub Nr: f64,
    /// ∂(N/Izz)/∂δa.
    pub Nda: f64,
    /// ∂(N/Izz)/∂δr.
    pub Ndr: f64,
    /// ∂L' (Ixz-coupled)/∂v.
    pub Lv_primed: f64,
    /// ∂L' (Ixz-coupled)/∂p.
    pub Lp_primed: f64,
    /// ∂L' (Ixz-coupled)/∂r.
    pub Lr_primed: f64,
    /// ∂L' (Ixz-coupled)/∂δa.
    pub Lda_primed: f64,
    /// ∂L' (Ixz-coupled)/∂δr.
    pub Ldr_primed: f64,
    /// ∂N' (Ixz-coupled)/∂v.
    pub Nv_primed: f64,
    /// ∂N' (Ixz-coupled)/∂p.
    pub Np_primed: f64,
    /// ∂N' (Ixz-coupled)/∂r.
    pub Nr_primed: f64,
    /// ∂N' (Ixz-coupled)/∂δa.
    pub Nda_primed: f64,
    /// ∂N' (Ixz-coupled)/∂δr.
    pub Ndr_primed: f64,
}

/// The trim reference the small perturbations are taken about.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FlightReference {
    /// Airspeed V0, m/s.
    #[serde(rename = "speed_m_s")]
    pub speed: f64,
    /// Body forward velocity U0 = V0 cos α0, m/s.
    #[serde(rename = "u0_m_s")]
    pub u0: f64,
    /// Body vertical velocity W0 = V0 sin α0, m/s.
    #[serde(rename = "w0_m_s")]
    pub w0: f64,
    /// Angle of attack α0, rad.
    #[serde(rename = "alpha0_rad")]
    pub alpha0: f64,
    /// Pitch angle θ0, rad.
    #[serde(rename = "theta0_rad")]
    pub theta0: f64,
    /// Flight-path angle γ0, rad.
    #[serde(rename = "gamma0_rad")]
    pub gamma0: f64,
    /// Dynamic pressure q̄, Pa.
    #[serde(rename = "dynamic_pressure_Pa")]
    pub dynamic_pressure: f64,
    /// Load factor per angle of attack n/α = q̄ S CL_α / W, g/rad (for CAP).
    #[serde(rename = "n_alpha_g_per_rad")]
    pub n_alpha: f64,
}

/// A linearized aircraft: trim, dimensional derivatives and the decoupled longitudinal and
/// lateral state spaces (textbook construction).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Linearization {
    /// Aircraft name.
    pub aircraft: String,
    /// The trim.
    pub trim: Trim,
    /// The reference quantities.
    pub reference: FlightReference,
    /// Dimensional derivatives.
    pub derivatives: DimensionalDerivatives,
    /// Longitudinal model (states [`LONGITUDINAL_STATES`]).
    pub longitudinal: StateSpace,
    /// Lateral-directional model (states [`LATERAL_STATES`]).
    pub lateral: StateSpace,
}

/// Trims `aircraft` for `target` and linearizes about it: the textbook form for the linear
/// derivative model with simple thrust, the numerical Jacobian otherwise.
pub fn linearize(aircraft: &Aircraft, target: &TrimTarget) -> Result<Linearization> {
    let t = trim(aircraft, target)?;
    if aircraft.aero.linear().is_some() && matches!(aircraft.propulsion, Propulsion::Simple(_)) {
        linearize_at(aircraft, &t)
    } else {
        linearize_numerical(aircraft, &t)
    }
}

/// The linearization about `t` from the numerical Jacobian of the nonlinear equations (any aero
/// and propulsion model). The dimensional derivatives are read off the Jacobian, so the α̇
/// effects are folded into the u, w, q and control entries (`Xwdot`, `Xudot`, … are zero).
pub fn linearize_numerical(aircraft: &Aircraft, t: &Trim) -> Result<Linearization> {
    let j = jacobian_6dof(aircraft, aircraft.aero.clone(), t)?;
    let ac = at_trim(aircraft, t);
    Ok(Linearization {
        aircraft: aircraft.name.clone(),
        trim: *t,
        reference: j.reference,
        derivatives: j.dimensional_derivatives(&ac),
        longitudinal: j.longitudinal()?,
        lateral: j.lateral()?,
    })
}

/// The aircraft with its reference condition moved to the trim (û is measured from it), as
/// [`crate::trim`] does.
fn at_trim(aircraft: &Aircraft, t: &Trim) -> Aircraft {
    let mut ac = aircraft.clone();
    ac.condition.speed = t.speed;
    ac.condition.altitude = t.altitude;
    ac
}

/// Effective drag derivatives at trim: (CD_alpha, CD_u, CD_q, CD_de). With the polar
/// CD = CD0 + k CL², ∂CD/∂x = 2 k CL_trim ∂CL/∂x.
fn drag_derivatives(a: &LinearDerivatives, cl_trim: f64) -> [f64; 4] {
    match a.drag_model() {
        DragModel::Polar {
            oswald,
            aspect_ratio,
        } => {
            let k2 = 2.0 * cl_trim / (std::f64::consts::PI * oswald * aspect_ratio);
            [k2 * a.CL_alpha, k2 * a.CL_u, k2 * a.CL_q, k2 * a.CL_de]
        }
        DragModel::Linear => [a.CD_alpha, a.CD_u, 0.0, a.CD_de],
    }
}

/// Builds the textbook longitudinal and lateral state spaces about an existing trim (the linear
/// derivative model only; see [`linearize_numerical`] for the others).
pub fn linearize_at(aircraft: &Aircraft, t: &Trim) -> Result<Linearization> {
    let ac = at_trim(aircraft, t);
    let Some(a) = ac.aero.linear() else {
        return Err(Error::InvalidInput(format!(
            "the small-perturbation equations need the linear derivative model; '{}' has the {} \
             model (use the numerical linearization)",
            ac.name,
            ac.aero.kind()
        )));
    };
    let m = ac.mass.mass;
    let (ixx, iyy, izz, ixz) = (ac.mass.Ixx, ac.mass.Iyy, ac.mass.Izz, ac.mass.Ixz);
    let (s, b, c) = (ac.reference.area, ac.reference.span, ac.reference.chord);
    let v0 = t.speed;
    let rho = t.density;
    let g = ac.gravity;
    let qbar = 0.5 * rho * v0 * v0;
    let qs = qbar * s;
    let (sa, ca) = t.alpha.sin_cos();
    let (st, ct) = t.theta.sin_cos();
    let (u0, w0) = (v0 * ca, v0 * sa);

    // Trim coefficients exactly as the nonlinear model sees them (û = 0).
    let cl = t.lift_coefficient;
    let cd = t.drag_coefficient;
    let [cd_a, cd_u, cd_q, cd_de] = drag_derivatives(a, cl);
    // Moment transfer from the reference point to the CG (d = x_ref − x_cg).
    let arm = ac.cg_to_reference();
    let (arm_c, arm_b) = (arm / c, arm / b);

    // Body-axis force coefficients C_X = CL sinα − CD cosα, C_Z = −CL cosα − CD sinα and their
    // partial derivatives (α enters both explicitly and through CL, CD).
    let cx = cl * sa - cd * ca;
    let cz = -cl * ca - cd * sa;
    let cx_a = a.CL_alpha * sa + cl * ca - cd_a * ca + cd * sa;
    let cz_a = -a.CL_alpha * ca + cl * sa - cd_a * sa - cd * ca;
    let cx_u = a.CL_u * sa - cd_u * ca;
    let cz_u = -a.CL_u * ca - cd_u * sa;
    let cx_q = a.CL_q * sa - cd_q * ca;
    let cz_q = -a.CL_q * ca - cd_q * sa;
    let cx_de = a.CL_de * sa - cd_de * ca;
    let cz_de = -a.CL_de * ca - cd_de * sa;
    // Pitching moment about the CG: Cm − (d/c)·CZ, and its derivatives.
    let cm = a.Cm0 + a.Cm_alpha * t.alpha + a.Cm_de * t.elevator - arm_c * cz;
    let cm_a = a.Cm_alpha - arm_c * cz_a;
    let cm_u = a.Cm_u - arm_c * cz_u;
    let cm_q = a.Cm_q - arm_c * cz_q;
    let cm_de = a.Cm_de - arm_c * cz_de;
    let cm_ad = a.Cm_alphadot + arm_c * a.CL_alphadot * ca;

    // Sensitivities of V, α, û to (u, w) at (U0, W0): ∂V/∂u = cosα0, ∂α/∂u = −sinα0/V0, ...
    let (dv_du, dv_dw) = (ca, sa);
    let (da_du, da_dw) = (-sa / v0, ca / v0);
    let (duh_du, duh_dw) = (ca / v0, sa / v0);
    // ∂(q̄ S C)/∂x = ρ V S C ∂V/∂x + q̄ S ∂C/∂x.
    let rvs = rho * v0 * s;
    let xu = (rvs * cx * dv_du + qs * (cx_a * da_du + cx_u * duh_du)) / m;
    let xw = (rvs * cx * dv_dw + qs * (cx_a * da_dw + cx_u * duh_dw)) / m;
    let zu = (rvs * cz * dv_du + qs * (cz_a * da_du + cz_u * duh_du)) / m;
    let zw = (rvs * cz * dv_dw + qs * (cz_a * da_dw + cz_u * duh_dw)) / m;
    let mu = (rvs * c * cm * dv_du + qs * c * (cm_a * da_du + cm_u * duh_du)) / iyy;
    let mw = (rvs * c * cm * dv_dw + qs * c * (cm_a * da_dw + cm_u * duh_dw)) / iyy;
    let kq = c / (2.0 * v0);
    let xq = qs * kq * cx_q / m;
    let zq = qs * kq * cz_q / m;
    let mq = qs * c * kq * cm_q / iyy;
    let xde = qs * cx_de / m;
    let zde = qs * cz_de / m;
    let mde = qs * c * cm_de / iyy;
    // α̇ derivatives (per rad/s): the model's CL_alphadot, Cm_alphadot (drag has none).
    let x_ad = qs * kq * a.CL_alphadot * sa / m;
    let z_ad = -qs * kq * a.CL_alphadot * ca / m;
    let m_ad = qs * c * kq * cm_ad / iyy;
    // α̇ = s·ẋ with s = (−W0/V0², U0/V0², 0, 0).
    let s_vec = [-w0 / (v0 * v0), u0 / (v0 * v0), 0.0, 0.0];
    let d_vec = [x_ad, z_ad, m_ad, 0.0];

    let a0 = DMatrix::from_row_slice(
        4,
        4,
        &[
            xu,
            xw,
            xq - w0,
            -g * ct,
            zu,
            zw,
            zq + u0,
            -g * st,
            mu,
            mw,
            mq,
            0.0,
            0.0,
            0.0,
            1.0,
            0.0,
        ],
    );
    // Gust (NED down wind w_g): air-relative (u, w) change by (+sinθ0, −cosθ0)·w_g.
    let gust = |row: [f64; 2]| st * row[0] - ct * row[1];
    let b0 = DMatrix::from_row_slice(
        4,
        3,
        &[
            xde,
            1.0 / m,
            gust([xu, xw]),
            zde,
            0.0,
            gust([zu, zw]),
            mde,
            0.0,
            gust([mu, mw]),
            0.0,
            0.0,
            0.0,
        ],
    );
    let e_inv = rate_term_inverse(
        &d_vec,
        &s_vec,
        "the α̇ derivatives make the longitudinal mass matrix singular",
        "is CL_alphadot ≈ 2m/(ρSc)?",
    )?;
    let a_long = &e_inv * a0;
    let b_long = &e_inv * b0;

    // Lateral.
    let kb = b / (2.0 * v0);
    let yv = qs * a.CY_beta / (m * v0);
    let yp = qs * kb * a.CY_p / m;
    let yr = qs * kb * a.CY_r / m;
    let yda = qs * a.CY_da / m;
    let ydr = qs * a.CY_dr / m;
    let qsb = qs * b;
    // Raw moments per unit perturbation (N·m per m/s, per rad/s, per rad).
    let l_raw = [
        qsb * a.Cl_beta / v0,
        qsb * kb * a.Cl_p,
        qsb * kb * a.Cl_r,
        qsb * a.Cl_da,
        qsb * a.Cl_dr,
    ];
    // Yawing moment about the CG: Cn + (d/b)·CY.
    let n_raw = [
        qsb * (a.Cn_beta + arm_b * a.CY_beta) / v0,
        qsb * kb * (a.Cn_p + arm_b * a.CY_p),
        qsb * kb * (a.Cn_r + arm_b * a.CY_r),
        qsb * (a.Cn_da + arm_b * a.CY_da),
        qsb * (a.Cn_dr + arm_b * a.CY_dr),
    ];
    let gamma = ixx * izz - ixz * ixz;
    let lp: Vec<f64> = (0..5)
        .map(|i| (izz * l_raw[i] + ixz * n_raw[i]) / gamma)
        .collect();
    let np: Vec<f64> = (0..5)
        .map(|i| (ixz * l_raw[i] + ixx * n_raw[i]) / gamma)
        .collect();
    let a_lat = DMatrix::from_row_slice(
        5,
        5,
        &[
            yv,
            yp + w0,
            yr - u0,
            g * ct,
            0.0,
            lp[0],
            lp[1],
            lp[2],
            0.0,
            0.0,
            np[0],
            np[1],
            np[2],
            0.0,
            0.0,
            0.0,
            1.0,
            st / ct,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0 / ct,
            0.0,
            0.0,
        ],
    );
    let b_lat = DMatrix::from_row_slice(
        5,
        3,
        &[
            yda, ydr, -yv, lp[3], lp[4], -lp[0], np[3], np[4], -np[0], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ],
    );
    // β̇ derivatives (per rad/s of β̇): the model's CY_betadot, Cl_betadot, Cn_betadot (Cn
    // transferred to the CG like the others). At trim v = 0, so β̇ = v̇/V0 = s·ẋ with
    // s = (1/V0, 0, 0, 0, 0): E ẋ = A0 x + B0 u with E = I − d sᵀ, as for α̇.
    let lb_raw = qsb * kb * a.Cl_betadot;
    let nb_raw = qsb * kb * (a.Cn_betadot + arm_b * a.CY_betadot);
    let d_lat = [
        qs * kb * a.CY_betadot / m,
        (izz * lb_raw + ixz * nb_raw) / gamma,
        (ixz * lb_raw + ixx * nb_raw) / gamma,
        0.0,
        0.0,
    ];
    let e_inv_lat = rate_term_inverse(
        &d_lat,
        &[1.0 / v0, 0.0, 0.0, 0.0, 0.0],
        "the β̇ derivatives make the lateral mass matrix singular",
        "is CY_betadot ≈ 2m/(ρSb)?",
    )?;
    let a_lat = &e_inv_lat * a_lat;
    let b_lat = &e_inv_lat * b_lat;
    let reference = FlightReference {
        speed: v0,
        u0,
        w0,
        alpha0: t.alpha,
        theta0: t.theta,
        gamma0: t.flight_path_angle,
        dynamic_pressure: qbar,
        n_alpha: qs * a.CL_alpha / ac.weight(),
    };
    let longitudinal = longitudinal_model(a_long, b_long, &reference)?;
    let lateral = lateral_model(a_lat, b_lat, &reference)?;
    let derivatives = DimensionalDerivatives {
        Xu: xu,
        Xw: xw,
        Xq: xq,
        Xwdot: x_ad * u0 / (v0 * v0),
        Xudot: -x_ad * w0 / (v0 * v0),
        Xde: xde,
        Xdt: 1.0 / m,
        Zu: zu,
        Zw: zw,
        Zq: zq,
        Zwdot: z_ad * u0 / (v0 * v0),
        Zudot: -z_ad * w0 / (v0 * v0),
        Zde: zde,
        Mu: mu,
        Mw: mw,
        Mq: mq,
        Mwdot: m_ad * u0 / (v0 * v0),
        Mudot: -m_ad * w0 / (v0 * v0),
        Mde: mde,
        Yv: yv,
        Yp: yp,
        Yr: yr,
        Yda: yda,
        Ydr: ydr,
        Lv: l_raw[0] / ixx,
        Lp: l_raw[1] / ixx,
        Lr: l_raw[2] / ixx,
        Lda: l_raw[3] / ixx,
        Ldr: l_raw[4] / ixx,
        Nv: n_raw[0] / izz,
        Np: n_raw[1] / izz,
        Nr: n_raw[2] / izz,
        Nda: n_raw[3] / izz,
        Ndr: n_raw[4] / izz,
        Lv_primed: lp[0],
        Lp_primed: lp[1],
        Lr_primed: lp[2],
        Lda_primed: lp[3],
        Ldr_primed: lp[4],
        Nv_primed: np[0],
        Np_primed: np[1],
        Nr_primed: np[2],
        Nda_primed: np[3],
        Ndr_primed: np[4],
    };
    Ok(Linearization {
        aircraft: aircraft.name.clone(),
        trim: *t,
        reference,
        derivatives,
        longitudinal,
        lateral,
    })
}

/// Names of the longitudinal states for `n` states: [`LONGITUDINAL_STATES`] then the engine
/// states (`engine` for one, `engine_0`, `engine_1`, … for several).
pub fn longitudinal_state_names(n: usize) -> Vec<String> {
    let mut names: Vec<String> = LONGITUDINAL_STATES.iter().map(|s| s.to_string()).collect();
    let engines = n.saturating_sub(LONGITUDINAL_STATES.len());
    for i in 0..engines {
        names.push(if engines == 1 {
            "engine".to_string()
        } else {
            format!("engine_{i}")
        });
    }
    names
}

/// The longitudinal model with its outputs: u, w, air-relative α, q, θ and the load-factor
/// change Δn_z = −(Δẇ − U0 Δq + g sinθ0 Δθ)/g (from n_z = −(ẇ − q u + p v − g cosφ cosθ)/g).
/// States (u, w, q, θ) followed by any engine states (A is n × n with n ≥ 4).
pub fn longitudinal_model(
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    r: &FlightReference,
) -> Result<StateSpace> {
    let v2 = r.speed * r.speed;
    let n = a.nrows().max(LONGITUDINAL_STATES.len());
    let names = longitudinal_state_names(n);
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let mut c = DMatrix::zeros(6, n);
    let mut d = DMatrix::zeros(6, 3);
    c[(0, 0)] = 1.0;
    c[(1, 1)] = 1.0;
    // Δα_air = (U0 Δw_air − W0 Δu_air)/V0², with the gust moving the air-relative velocity.
    c[(2, 0)] = -r.w0 / v2;
    c[(2, 1)] = r.u0 / v2;
    let (st, ct) = r.theta0.sin_cos();
    d[(2, 2)] = (-r.u0 * ct - r.w0 * st) / v2;
    c[(3, 2)] = 1.0;
    c[(4, 3)] = 1.0;
    for j in 0..a.ncols().min(n) {
        c[(5, j)] = -a[(1, j)] / G0;
    }
    c[(5, 2)] += r.u0 / G0;
    c[(5, 3)] -= st;
    for j in 0..b.ncols().min(3) {
        d[(5, j)] = -b[(1, j)] / G0;
    }
    StateSpace::new(
        a,
        b,
        c,
        d,
        &names,
        &LONGITUDINAL_INPUTS,
        &LONGITUDINAL_OUTPUTS,
    )
}

/// The lateral model with its outputs v, air-relative β = (v − v_wind)/V0, p, r, φ, ψ.
pub fn lateral_model(a: DMatrix<f64>, b: DMatrix<f64>, r: &FlightReference) -> Result<StateSpace> {
    let mut c = DMatrix::zeros(6, 5);
    let mut d = DMatrix::zeros(6, 3);
    c[(0, 0)] = 1.0;
    c[(1, 0)] = 1.0 / r.speed;
    d[(1, 2)] = -1.0 / r.speed;
    for k in 1..5 {
        c[(k + 1, k)] = 1.0;
    }
    StateSpace::new(
        a,
        b,
        c,
        d,
        &LATERAL_STATES,
        &LATERAL_INPUTS,
        &LATERAL_OUTPUTS,
    )
}

/// Inputs of the full 6-DOF Jacobian, in order: elevator, aileron, rudder (rad), throttle
/// (thrust change, N, for simple thrust; the throttle fraction for an engine model), wind north,
/// east, down (m/s).
pub const SIX_DOF_INPUTS: [&str; 7] = [
    "elevator",
    "aileron",
    "rudder",
    "throttle",
    "wind_north",
    "wind_east",
    "wind_down",
];

/// Central-difference Jacobians of the nonlinear equations at trim.
#[derive(Debug, Clone, PartialEq)]
pub struct SixDofJacobian {
    /// ∂f/∂x ((12 + e) × (12 + e)), states `[u v w p q r φ θ ψ north east altitude]` followed by
    /// the e engine states.
    pub a: DMatrix<f64>,
    /// ∂f/∂u ((12 + e) × 7), inputs [`SIX_DOF_INPUTS`].
    pub b: DMatrix<f64>,
    /// The trim reference.
    pub reference: FlightReference,
}

/// Lift-curve slope ∂CL/∂α of `aero` at the trim (central difference, step 1e-4 rad; exact to
/// round-off for a model linear in α).
pub fn lift_slope<M: AeroModel>(aero: &M, t: &Trim, mach: f64) -> f64 {
    let h = 1e-4;
    let lift = |alpha: f64| {
        aero.evaluate(&AeroInput {
            alpha,
            mach,
            controls: Controls {
                elevator: t.elevator,
                throttle: t.throttle.unwrap_or(0.0),
                ..Controls::default()
            },
            ..AeroInput::default()
        })
        .base
        .lift
    };
    (lift(t.alpha + h) - lift(t.alpha - h)) / (2.0 * h)
}

/// Numerical linearization of the nonlinear 6-DOF equations (with any engine states) about `t`.
///
/// Step choice: central differences have truncation error ~h²f‴/6 and round-off ~ε|f|/h; the
/// optimum h ≈ ε^{1/3}·scale ≈ 6e-6·scale. Steps are 1e-5 of each variable's natural scale
/// (V0 for velocities and winds, 1 rad/s for rates, 1 rad for angles and controls, the larger
/// of thrust and weight for thrust, 1 for a throttle fraction and engine states, 100 m for
/// position), so errors stay below ~1e-9 relative.
pub fn jacobian_6dof<M: AeroModel>(
    aircraft: &Aircraft,
    aero: M,
    t: &Trim,
) -> Result<SixDofJacobian> {
    let ac = at_trim(aircraft, t);
    let has_engine = ac.propulsion.model().is_some();
    let body = RigidBody::new(&ac, aero, if has_engine { 0.0 } else { t.thrust });
    let ne = body.engine_state_count();
    if ne > MAX_ENGINE_STATES {
        return Err(Error::InvalidInput(format!(
            "{ne} engine states: at most {MAX_ENGINE_STATES} are supported"
        )));
    }
    let n = EULER_STATES + ne;
    let throttle0 = t.throttle.unwrap_or(0.0);
    let engine0 = body.steady_engine(throttle0);
    let mut x0 = t.state().to_vector().as_slice().to_vec();
    x0.extend_from_slice(&engine0[..ne]);
    // f(x, u) for the stacked state and the seven inputs (deviations from trim).
    let f = |x: &[f64], du: &[f64; 7], out: &mut [f64]| {
        let controls = Controls {
            elevator: t.elevator + du[0],
            aileron: du[1],
            rudder: du[2],
            thrust_change: if has_engine { 0.0 } else { du[3] },
            throttle: if has_engine { throttle0 + du[3] } else { 0.0 },
        };
        let rigid = EulerVector::from_column_slice(&x[..EULER_STATES]);
        let (d, _) = euler_derivative_with_engine(
            &body,
            &rigid,
            &x[EULER_STATES..],
            &controls,
            [du[4], du[5], du[6]],
            &mut out[EULER_STATES..],
        );
        out[..EULER_STATES].copy_from_slice(d.as_slice());
    };
    let v0 = t.speed;
    let rel = 1e-5;
    let mut state_scale = vec![
        v0, v0, v0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 100.0, 100.0, 100.0,
    ];
    state_scale.resize(n, 1.0);
    let steps: Vec<f64> = state_scale.iter().map(|s| rel * s).collect();
    let a = central_difference(|x, out| f(x, &[0.0; 7], out), &x0, &steps, n);
    let throttle_scale = if has_engine {
        1.0
    } else {
        t.thrust.max(ac.weight())
    };
    let input_scale = [1.0, 1.0, 1.0, throttle_scale, v0, v0, v0];
    let input_steps: Vec<f64> = input_scale.iter().map(|s| rel * s).collect();
    let b = central_difference(
        |u, out| {
            let du = [u[0], u[1], u[2], u[3], u[4], u[5], u[6]];
            f(&x0, &du, out)
        },
        &[0.0; 7],
        &input_steps,
        n,
    );
    if a.iter().chain(b.iter()).any(|v| !v.is_finite()) {
        return Err(Error::Numerical(
            "the 6-DOF Jacobian has non-finite entries at this trim".into(),
        ));
    }
    let (sa, ca) = t.alpha.sin_cos();
    let qs = 0.5 * t.density * v0 * v0 * ac.reference.area;
    let mach = v0 / body.speed_of_sound(t.altitude);
    Ok(SixDofJacobian {
        a,
        b,
        reference: FlightReference {
            speed: v0,
            u0: v0 * ca,
            w0: v0 * sa,
            alpha0: t.alpha,
            theta0: t.theta,
            gamma0: t.flight_path_angle,
            dynamic_pressure: 0.5 * t.density * v0 * v0,
            n_alpha: qs * lift_slope(&body.aero, t, mach) / ac.weight(),
        },
    })
}

impl SixDofJacobian {
    fn block(&self, rows: &[usize], inputs: &[usize]) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = rows.len();
        let a = DMatrix::from_fn(n, n, |i, j| self.a[(rows[i], rows[j])]);
        let b = DMatrix::from_fn(n, inputs.len(), |i, j| self.b[(rows[i], inputs[j])]);
        (a, b)
    }

    /// Number of engine states.
    pub fn engine_states(&self) -> usize {
        self.a.nrows().saturating_sub(EULER_STATES)
    }

    /// The longitudinal block on (u, w, q, θ, engine states…) with inputs elevator, throttle,
    /// gust (wind down).
    pub fn longitudinal(&self) -> Result<StateSpace> {
        let mut rows = vec![index::U, index::W, index::Q, index::THETA];
        rows.extend(EULER_STATES..EULER_STATES + self.engine_states());
        let (a, b) = self.block(&rows, &[0, 3, 6]);
        longitudinal_model(a, b, &self.reference)
    }

    /// Dimensional derivatives read off the Jacobian (α̇ effects folded into the other
    /// entries; `Xwdot`, `Xudot`, `Zwdot`, `Zudot`, `Mwdot`, `Mudot` are zero). Unprimed lateral
    /// moments from the primed ones: L/Ixx = L' − (Ixz/Ixx)·N', N/Izz = N' − (Ixz/Izz)·L'.
    pub fn dimensional_derivatives(&self, ac: &Aircraft) -> DimensionalDerivatives {
        use index::{P, Q, R, U, V, W};
        let (a, b, r) = (&self.a, &self.b, &self.reference);
        let (ixx, izz, ixz) = (ac.mass.Ixx, ac.mass.Izz, ac.mass.Ixz);
        let lp = |j: usize, input: bool| if input { b[(P, j)] } else { a[(P, j)] };
        let np = |j: usize, input: bool| if input { b[(R, j)] } else { a[(R, j)] };
        let l = |j: usize, input: bool| lp(j, input) - ixz / ixx * np(j, input);
        let n = |j: usize, input: bool| np(j, input) - ixz / izz * lp(j, input);
        DimensionalDerivatives {
            Xu: a[(U, U)],
            Xw: a[(U, W)],
            Xq: a[(U, Q)] + r.w0,
            Xwdot: 0.0,
            Xudot: 0.0,
            Xde: b[(U, 0)],
            Xdt: b[(U, 3)],
            Zu: a[(W, U)],
            Zw: a[(W, W)],
            Zq: a[(W, Q)] - r.u0,
            Zwdot: 0.0,
            Zudot: 0.0,
            Zde: b[(W, 0)],
            Mu: a[(Q, U)],
            Mw: a[(Q, W)],
            Mq: a[(Q, Q)],
            Mwdot: 0.0,
            Mudot: 0.0,
            Mde: b[(Q, 0)],
            Yv: a[(V, V)],
            Yp: a[(V, P)] - r.w0,
            Yr: a[(V, R)] + r.u0,
            Yda: b[(V, 1)],
            Ydr: b[(V, 2)],
            Lv: l(V, false),
            Lp: l(P, false),
            Lr: l(R, false),
            Lda: l(1, true),
            Ldr: l(2, true),
            Nv: n(V, false),
            Np: n(P, false),
            Nr: n(R, false),
            Nda: n(1, true),
            Ndr: n(2, true),
            Lv_primed: lp(V, false),
            Lp_primed: lp(P, false),
            Lr_primed: lp(R, false),
            Lda_primed: lp(1, true),
            Ldr_primed: lp(2, true),
            Nv_primed: np(V, false),
            Np_primed: np(P, false),
            Nr_primed: np(R, false),
            Nda_primed: np(1, true),
            Ndr_primed: np(2, true),
        }
    }

    /// The lateral block on (v, p, r, φ, ψ) with inputs aileron, rudder, crosswind (wind east).
    pub fn lateral(&self) -> Result<StateSpace> {
        let (a, b) = self.block(
            &[index::V, index::P, index::R, index::PHI, index::PSI],
            &[1, 2, 5],
        );
        lateral_model(a, b, &self.reference)
    }

    /// Largest |entry| of the coupling blocks between the longitudinal (u, w, q, θ) and lateral
    /// (v, p, r, φ, ψ) states: zero (to round-off) about a symmetric trim.
    pub fn coupling(&self) -> f64 {
        let long = [index::U, index::W, index::Q, index::THETA];
        let lat = [index::V, index::P, index::R, index::PHI, index::PSI];
        let mut worst = 0.0f64;
        for &i in &long {
            for &j in &lat {
                worst = worst.max(self.a[(i, j)].abs()).max(self.a[(j, i)].abs());
            }
        }
        worst
    }
}

/// Largest entry-wise discrepancy between two matrices, relative to the larger of the entry's
/// magnitude and `floor` times the largest entry of its row or column in `reference` (so exact
/// zeros are compared against the size of their neighbours, not against nothing).
pub fn relative_discrepancy(test: &DMatrix<f64>, reference: &DMatrix<f64>, floor: f64) -> f64 {
    let mut worst = 0.0f64;
    for i in 0..reference.nrows() {
        let row_max = reference.row(i).amax();
        for j in 0..reference.ncols() {
            let col_max = reference.column(j).amax();
            let scale = reference[(i, j)]
                .abs()
                .max(floor * row_max.max(col_max))
                .max(f64::MIN_POSITIVE);
            worst = worst.max((test[(i, j)] - reference[(i, j)]).abs() / scale);
        }
    }
    worst
}

/// E⁻¹ for the mass matrix E = I − d sᵀ of a rate term (α̇ or β̇: the state derivative enters
/// the forces through the rate sᵀẋ with the column d), by Sherman–Morrison:
/// E⁻¹ = I + d sᵀ/(1 − sᵀd). A singular E is reported with `what` and `hint`.
fn rate_term_inverse(d: &[f64], s: &[f64], what: &str, hint: &str) -> Result<DMatrix<f64>> {
    let sd: f64 = d.iter().zip(s).map(|(di, si)| di * si).sum();
    if (1.0 - sd).abs() < 1e-9 {
        return Err(Error::Numerical(format!(
            "singular system: {what} (1 − sᵀd = {:.3e}); {hint}",
            1.0 - sd
        )));
    }
    let n = d.len();
    Ok(DMatrix::from_fn(n, n, |i, j| {
        let id = if i == j { 1.0 } else { 0.0 };
        id + d[i] * s[j] / (1.0 - sd)
    }))
}
