//! AVL's eigenmode system (AVL 3.4x, `MODE` → `N`, subroutine `SYSMAT`; Drela & Youngren,
//! *AVL User Primer*, "Eigenmode analysis") built for an aircraft made from a geometry
//! ([`crate::aircraft::aircraft_from_geometry`]), so that `dynstab modes --linearization avl`
//! gives AVL's eigenvalues on the same .avl/.mass files.
//!
//! What AVL's system matrix is, and how it differs from dynstab's level-flight linearization
//! ([`super::linearize()`]):
//! - **Reference state**: the lattice's trimmed state as AVL's OPER/C1 trim leaves it (α for
//!   CL = W/(q̄S) in stability axes, the elevator for Cm = 0 about the CG, no thrust), with the
//!   pitch angle θ0 = the run case's *elevation* parameter, which the C1 trim does not set (0 by
//!   default). With θ0 = 0 and α0 ≠ 0 the state is not an equilibrium (the flight path descends
//!   at −α0 and nothing balances the drag): AVL drops that residual (its `RSYS`), and so does
//!   this system; the trim's `residuals` report it. dynstab's own linearization flies level
//!   (θ0 = α0) with thrust along body x balancing the drag, the physical choice; AVL agrees
//!   with it when its elevation is set to α0.
//! - **Gravity and kinematics** at θ0: −g cosθ0·θ in u̇, −g sinθ0·θ in ẇ, g cosθ0·φ in v̇,
//!   φ̇ = p + tanθ0·r, ψ̇ = r/cosθ0 — the textbook terms of [`super::linearize_at`] at θ0.
//! - **Apparent mass** ([`crate::aircraft::apparent_mass`]): the momentum is P = (m + M_a)V
//!   and the angular momentum H = (I + J_a)ω, so the force equations are
//!   (m + M_a) V̇ = F − ω × P − (m + M_a) g: the aerodynamic force divides by m + M_a, the
//!   ω × P terms carry (m + M_a), and gravity accelerates the apparent mass too (AVL's choice;
//!   the air's added mass has no weight, so dynstab's own model leaves this out). The moment
//!   equations use I + J_a about the geometry origin, with no Munk (V × P) moment.
//!   For a planar-symmetric aircraft the strip normals have no x component, so M_a is
//!   diag(0, M_yy, M_zz) in body axes; an M_a,yz that couples the longitudinal and lateral
//!   equations (an asymmetric aircraft) is refused.
//! - **Aerodynamics**: the lattice's derivatives at the trimmed state, as in dynstab's model
//!   (the force derivatives w.r.t. u include the dynamic-pressure change, F ∝ V²). AVL's drag is
//!   its near-field induced drag; dynstab's is its Trefftz-plane polar (the one difference left,
//!   docs/avl-modes.md).

use nalgebra::DMatrix;

use super::linearize::{Linearization, lateral_model, linearize_at, longitudinal_model};
use crate::aero::DragModel;
use crate::aircraft::GeometryAircraft;
use crate::error::{Error, Result};
use crate::trim::Trim;

/// AVL's eigenmode linearization of `built` with the pitch angle `elevation` (rad; AVL's run-case
/// "elevation", 0 by default in AVL): see the module documentation.
pub fn avl_linearization(built: &GeometryAircraft, elevation: f64) -> Result<Linearization> {
    if !elevation.is_finite() || elevation.abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(Error::InvalidInput(format!(
            "elevation must be within (-90, 90) deg, got {} deg",
            elevation.to_degrees()
        )));
    }
    // The rigid aircraft with the apparent inertia (AVL's I + J_a) but without the α̇ lift
    // dynstab's own model uses for M_a,zz: AVL's mass matrix takes that role here.
    let mut aircraft = built.aircraft.clone();
    let (m_y, m_z) = match &built.apparent {
        Some(terms) => {
            let mut lin = *aircraft.aero.linear().ok_or_else(|| {
                Error::InvalidInput("AVL's system needs the lattice's linear model".into())
            })?;
            lin.CL_alphadot -= terms.CL_alphadot;
            aircraft.aero = lin.into();
            let m_a = terms.per_density.at_density(terms.density_kg_m3).0;
            let scale = m_a[1][1].abs().max(m_a[2][2].abs());
            if m_a[1][2].abs() > 1e-9 * scale || m_a[0][0].abs() > 1e-9 * scale {
                return Err(Error::InvalidInput(format!(
                    "AVL's eigenmode system: the apparent mass couples the longitudinal and lateral \
                     equations (M_xx = {:.3e} kg, M_yz = {:.3e} kg); only a planar-symmetric \
                     aircraft is supported",
                    m_a[0][0], m_a[1][2]
                )));
            }
            (m_a[1][1], m_a[2][2])
        }
        None => (0.0, 0.0),
    };
    let t = reference_state(built, &aircraft, elevation)?;
    let base = linearize_at(&aircraft, &t)?;
    let m = aircraft.mass.mass;
    let r = base.reference;
    // Mass ratios m/(m + M_a) per axis and the momentum P0 = ((m + M_xx)U0, 0, (m + M_zz)W0)
    // in the ω × P terms (M_xx = 0, checked above).
    let (ky, kz) = (m / (m + m_y), m / (m + m_z));
    let (px, pz) = (m * r.u0, (m + m_z) * r.w0);

    let mut a = base.longitudinal.a.clone();
    let mut b = base.longitudinal.b.clone();
    if a.nrows() != 4 {
        return Err(Error::InvalidInput(
            "AVL's eigenmode system has no engine states (thrust model 'trim' only)".into(),
        ));
    }
    // Row u: aerodynamic X/m as is (M_xx = 0); −q·P_z/m replaces −q·W0.
    a[(0, 2)] += r.w0 - pz / m;
    // Row w: (Z + q·P_x)/(m + M_zz); gravity stays −g sinθ0 (it acts on m + M_zz).
    let grav_w = a[(1, 3)];
    a[(1, 2)] -= r.u0;
    scale_row(&mut a, &mut b, 1, kz);
    a[(1, 2)] += px / (m + m_z);
    a[(1, 3)] = grav_w;
    let longitudinal = longitudinal_model(a, b, &r)?;

    let mut a = base.lateral.a.clone();
    let mut b = base.lateral.b.clone();
    // Row v: (Y + p·P_z − r·P_x)/(m + M_yy); gravity stays g cosθ0.
    let grav_v = a[(0, 3)];
    a[(0, 1)] -= r.w0;
    a[(0, 2)] += r.u0;
    scale_row(&mut a, &mut b, 0, ky);
    a[(0, 1)] += pz / (m + m_y);
    a[(0, 2)] -= px / (m + m_y);
    a[(0, 3)] = grav_v;
    let lateral = lateral_model(a, b, &r)?;

    let mut d = base.derivatives;
    for x in [&mut d.Zu, &mut d.Zw, &mut d.Zq, &mut d.Zde] {
        *x *= kz;
    }
    for x in [&mut d.Yv, &mut d.Yp, &mut d.Yr, &mut d.Yda, &mut d.Ydr] {
        *x *= ky;
    }
    Ok(Linearization {
        aircraft: aircraft.name.clone(),
        trim: t,
        reference: r,
        derivatives: d,
        longitudinal,
        lateral,
    })
}

/// Multiplies row `i` of `a` and `b` by `k`.
fn scale_row(a: &mut DMatrix<f64>, b: &mut DMatrix<f64>, i: usize, k: f64) {
    a.row_mut(i).scale_mut(k);
    b.row_mut(i).scale_mut(k);
}

/// The lattice's trimmed state at pitch angle `elevation`, as a [`Trim`] (no thrust); its
/// residuals are the accelerations AVL's system leaves unbalanced (u̇, ẇ from the drag and
/// the tilt of the weight).
fn reference_state(
    built: &GeometryAircraft,
    aircraft: &crate::aircraft::Aircraft,
    elevation: f64,
) -> Result<Trim> {
    let lin = aircraft.aero.linear().ok_or_else(|| {
        Error::InvalidInput("AVL's system needs the lattice's linear model".into())
    })?;
    let alpha = built.trim.alpha;
    let elevator = built.elevator_rad;
    let cl = lin.CL0 + lin.CL_alpha * alpha + lin.CL_de * elevator;
    // The model's drag at that state (as the aircraft's aerodynamics evaluate it).
    let cd = match lin.drag_model() {
        DragModel::Polar {
            oswald,
            aspect_ratio,
        } => lin.CD0 + cl * cl / (std::f64::consts::PI * oswald * aspect_ratio),
        DragModel::Linear => lin.CD0 + lin.CD_alpha * alpha + lin.CD_de * elevator,
    };
    let c = &aircraft.condition;
    let density = aircraft.density_at(c.altitude);
    let qs_m = 0.5 * density * c.speed * c.speed * aircraft.reference.area / aircraft.mass.mass;
    let (sa, ca) = alpha.sin_cos();
    let (st, ct) = elevation.sin_cos();
    let g = aircraft.gravity;
    Ok(Trim {
        speed: c.speed,
        altitude: c.altitude,
        density,
        flight_path_angle: elevation - alpha,
        alpha,
        theta: elevation,
        elevator,
        thrust: 0.0,
        throttle: None,
        lift_coefficient: cl,
        drag_coefficient: cd,
        residuals: [
            qs_m * (cl * sa - cd * ca) - g * st,
            0.0,
            qs_m * (-cl * ca - cd * sa) + g * ct,
            0.0,
            0.0,
            0.0,
        ],
        iterations: 0,
    })
}
