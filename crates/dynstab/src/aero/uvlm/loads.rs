//! Loads of one time step: the unsteady Kutta–Joukowski form of the unsteady Bernoulli
//! equation.
//!
//! Katz & Plotkin, *Low-Speed Aerodynamics*, 2nd ed., eq. 13.37: the pressure jump across ring
//! i is Δp = ρ[(V_loc·τ) ∂Γ/∂τ + ∂Γ_i/∂t]. The first (steady) term, summed over the panel, is
//! Kutta–Joukowski on the spanwise bound vortex at the quarter chord, F = ρ(G_i − G_{i−1})
//! V_loc × l, with V_loc the air velocity relative to the moving body plus the velocity induced
//! by every bound and wake vortex (as the steady solver, the chordwise vortices carry no load);
//! the second acts along the panel normal on the ring area, F = ρ (dG_i/dt) S_i n_i, at the
//! ring's centroid. dG/dt is the second-order backward difference (first order at the second
//! step). Forces are summed in body axes; moments about the moment reference point.

use super::motion::Kinematics;
use super::rings::BoundRings;
use crate::geometry::Reference;
use crate::geometry::lattice::Vec3;

/// Coefficients of one instant: CL, CD in the flight-path (wind) frame, CY along body y,
/// moments about body axes at the reference point (docs/conventions.md).
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct InstantCoefficients {
    /// Lift: −Z force of the flight-path frame / qS.
    pub CL: f64,
    /// Drag: −X force of the flight-path frame / qS (near field, no profile drag).
    pub CD: f64,
    /// Side force along body y / qS.
    pub CY: f64,
    /// Rolling moment / qSb, right wing down positive.
    pub Cl: f64,
    /// Pitching moment / qSc, nose up positive.
    pub Cm: f64,
    /// Yawing moment / qSb, nose right positive.
    pub Cn: f64,
}

impl InstantCoefficients {
    /// Names in CSV order.
    pub const NAMES: [&'static str; 6] = ["CL", "CD", "CY", "Cl", "Cm", "Cn"];

    /// Values in [`Self::NAMES`] order.
    pub fn values(&self) -> [f64; 6] {
        [self.CL, self.CD, self.CY, self.Cl, self.Cm, self.Cn]
    }
}

/// Force and moment (ρ = 1, body axes, moment about `r_ref`) from circulations `gamma`, their
/// rates `gamma_dot` and the induced velocity at each bound midpoint `induced` (its part across
/// the segment suffices: the part along it carries no load).
pub fn force_and_moment(
    rings: &BoundRings,
    kin: &Kinematics,
    gamma: &[f64],
    gamma_dot: &[f64],
    induced: &[Vec3],
    r_ref: &Vec3,
) -> (Vec3, Vec3) {
    let mut force = Vec3::zeros();
    let mut moment = Vec3::zeros();
    for i in 0..rings.len() {
        if !rings.loaded[i] {
            continue;
        }
        let mid = &rings.bound_mid[i];
        let g = gamma[i] - rings.previous[i].map_or(0.0, |j| gamma[j]);
        let v = kin.air_velocity(mid) + induced[i];
        let f_kj = v.cross(&rings.bound_vec[i]) * g;
        let f_dt = rings.lift_dir[i] * (gamma_dot[i] * rings.area[i]);
        force += f_kj + f_dt;
        moment += (mid - r_ref).cross(&f_kj) + (rings.centroid[i] - r_ref).cross(&f_dt);
    }
    (force, moment)
}

/// Coefficients from the body-axis force and moment (ρ = 1) at flight speed `speed`.
pub fn coefficients(
    force: &Vec3,
    moment: &Vec3,
    kin: &Kinematics,
    reference: &Reference,
    speed: f64,
) -> InstantCoefficients {
    let qs = 0.5 * speed * speed * reference.area;
    let wind = kin.to_body.transpose() * force;
    InstantCoefficients {
        CL: -wind.z / qs,
        CD: -wind.x / qs,
        CY: force.y / qs,
        Cl: moment.x / (qs * reference.span),
        Cm: moment.y / (qs * reference.chord),
        Cn: moment.z / (qs * reference.span),
    }
}
