//! An [`Aircraft`] straight from a geometry and its mass, the way AVL's eigenmode analysis sets
//! one up: the vortex lattice is trimmed at the flight condition (α for the lift that carries
//! the weight, the elevator for Cm = 0 about the CG), its derivatives at that trimmed state
//! become the linear [aero] table, and the apparent mass and inertia of the lifting surfaces
//! ([`super::apparent_mass`]) are added (switchable).
//!
//! How the apparent mass enters the aircraft (AVL: `SYSMAT`, where (m + M_a) and (I + J_a)
//! replace m and I in the rigid-body equations):
//! - the apparent inertia J_a is added to the inertia tensor (Ixx, Iyy, Izz, Ixz): exactly
//!   AVL's rotational equations;
//! - the apparent mass normal to the wing, M_a,zz (the only large element for a planar
//!   aircraft), enters as the lift per α̇ of a mass M_a,zz accelerating along the lift:
//!   ΔCL_α̇ = 4 M_a,zz/(ρ S c) per α̇̂ = α̇c/2V (ρ-independent), since −M_a,zz·ẇ ≈ −M_a,zz·V·α̇.
//!   This is AVL's term to O(α²) in the z equation; AVL's other apparent-mass terms (M_a,yy of
//!   fins in the side-force equation, M_a,zz·W0 in the ω × P coupling, gravity acting on the
//!   apparent mass) have no counterpart in dynstab's rigid-body equations and are left out;
//!   docs/avl-modes.md gives the resulting eigenvalue differences. AVL's own system, with
//!   those terms and AVL's reference state, is `linear::avl_linearization` of the
//!   [`GeometryAircraft`] built here.

use super::apparent_mass::{ApparentMass, apparent_mass};
use super::{Aircraft, FlightCondition, MassProperties, aircraft_from_lattice};
use crate::aero::vlm::constraints::{CaseSolution, Drive, RunCase, solve_case};
use crate::aero::vlm::levels::{LevelState, coarse_levels, fixed_case};
use crate::aero::vlm::{Coefficient, Options, VortexCore};
use crate::error::{Result, require_positive};
use crate::geometry::{Geometry, Lattice};
use crate::{Error, atmosphere};

/// Mass properties of a geometry (what an AVL mass file gives, in SI and body axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeometryMass {
    /// Mass and inertia about the CG.
    pub properties: MassProperties,
    /// CG in body axes from the geometry origin, m.
    pub cg_m: [f64; 3],
    /// Metres per geometry length unit.
    pub length_unit_m: f64,
    /// Gravity of the mass file, m/s² (`None`: standard gravity).
    pub gravity: Option<f64>,
    /// Air density of the mass file, kg/m³ (`None`: ISA at the altitude).
    pub density: Option<f64>,
}

/// The flight condition to trim at and the model options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeometryFlight {
    /// True airspeed, m/s (give this or `lift_coefficient`).
    pub speed: Option<f64>,
    /// Lift coefficient of level flight (gives the speed from the weight).
    pub lift_coefficient: Option<f64>,
    /// Geometric altitude, m (ISA density unless `density` or the mass file gives one).
    pub altitude: f64,
    /// Air density override, kg/m³.
    pub density: Option<f64>,
    /// Add the apparent mass and inertia of the lifting surfaces (AVL does).
    pub apparent_mass: bool,
    /// Threads for the lattice LU (0: all).
    pub threads: usize,
    /// The lattice's vortex kernel (dynstab's singular one, or AVL's core).
    pub vortex_core: VortexCore,
    /// Memory cap of the lattice solve, bytes (`None`: what the system has available); checked
    /// from the panel counts before the lattice is built ([`crate::aero::vlm::check_resources`]).
    pub memory_limit: Option<u128>,
    /// Cap on the lattice solve's estimated processor time, s (`None`: none).
    pub cpu_limit_s: Option<f64>,
}

/// The apparent-mass terms added to an aircraft, for the report.
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ApparentMassTerms {
    /// The tensors per unit density (body axes, SI).
    pub per_density: ApparentMass,
    /// Density they were evaluated at, kg/m³.
    pub density_kg_m3: f64,
    /// Apparent mass normal to the wing M_a,zz, kg.
    pub mass_z_kg: f64,
    /// Apparent mass along body y M_a,yy (fins), kg: not in dynstab's equations of motion.
    pub mass_y_kg: f64,
    /// Added Ixx, Iyy, Izz, kg·m².
    pub inertia_kg_m2: [f64; 3],
    /// Added product of inertia Ixz = ∫xz dm, kg·m².
    pub Ixz_kg_m2: f64,
    /// Added CL per α̇̂ (= 4 M_a,zz/(ρ S c)).
    pub CL_alphadot: f64,
}

/// The aircraft built from a geometry with what it was built from.
#[derive(Debug, Clone, PartialEq)]
pub struct GeometryAircraft {
    /// The aircraft (linear derivatives of the trimmed lattice, mass with apparent inertia).
    pub aircraft: Aircraft,
    /// The trimmed lattice state (α, elevator) and its analysis.
    pub trim: CaseSolution,
    /// Lift coefficient trimmed for.
    pub lift_coefficient: f64,
    /// The trimmed elevator in dynstab's sign (trailing edge down positive), rad; 0 without
    /// a control named `elevator`.
    pub elevator_rad: f64,
    /// The apparent-mass terms, if they were added.
    pub apparent: Option<ApparentMassTerms>,
    /// Remarks: the elevator's name if one was trimmed, and what was left out.
    pub notes: Vec<String>,
}

/// Builds the aircraft of `geometry` with `mass` at `flight`: see the module documentation.
/// Its uncertainty is the lattice's discretisation error ([`aircraft_from_geometry_with`] with
/// the estimate on).
pub fn aircraft_from_geometry(
    geometry: Geometry,
    mass: &GeometryMass,
    flight: &GeometryFlight,
) -> Result<GeometryAircraft> {
    aircraft_from_geometry_with(geometry, mass, flight, true)
}

/// [`aircraft_from_geometry`], with `error_estimate` saying whether the trimmed state is
/// solved again on the coarsened lattices (docs/vlm.md, "Discretisation error") to give the
/// aircraft's `uncertainty`: standard error := |discretisation error| of each derivative
/// ([`super::lattice_uncertainty`]). Off, the uncertainty is empty; either way the derivatives,
/// mass and trim are the same.
pub fn aircraft_from_geometry_with(
    mut geometry: Geometry,
    mass: &GeometryMass,
    flight: &GeometryFlight,
    error_estimate: bool,
) -> Result<GeometryAircraft> {
    let unit = require_positive("length unit (metres per geometry unit)", mass.length_unit_m)?;
    // The user's inertias are checked as a rigid body's before anything else, and before the
    // apparent inertia is added: that share acts normal to the surfaces only (it is no rigid
    // body's), so it could otherwise make a valid tensor fail the triangle inequalities or an
    // invalid one pass them.
    mass.properties
        .check_rigid_body()
        .map_err(|e| Error::Physics(format!("the mass and inertias about the CG: {e}")))?;
    geometry.reference.point = mass.cg_m.map(|x| x / unit);
    let gravity = require_positive("gravity", mass.gravity.unwrap_or(atmosphere::G0))?;
    let (density, density_given) = match flight.density.or(mass.density) {
        Some(rho) => (require_positive("air density", rho)?, true),
        None => (atmosphere::isa(flight.altitude)?.density, false),
    };
    let area = geometry.reference.area * unit * unit;
    let weight = require_positive("mass", mass.properties.mass)? * gravity;
    let (speed, cl) = match (flight.speed, flight.lift_coefficient) {
        (Some(v), None) => {
            let v = require_positive("airspeed", v)?;
            (v, weight / (0.5 * density * v * v * area))
        }
        (None, Some(cl)) => {
            let cl = require_positive("lift coefficient", cl)?;
            ((2.0 * weight / (density * area * cl)).sqrt(), cl)
        }
        _ => {
            return Err(Error::InvalidInput(
                "a geometry needs the flight condition: an airspeed or a lift coefficient (one of them)"
                    .into(),
            ));
        }
    };
    let options = Options {
        threads: flight.threads,
        vortex_core: flight.vortex_core,
        memory_limit: flight.memory_limit,
        cpu_limit_s: flight.cpu_limit_s,
        ..Options::default()
    };
    // The caps, from the panel counts, before the lattice is built (as `derivatives` does).
    geometry.validate()?;
    crate::aero::vlm::check_resources(&geometry, &options)?;
    let lattice = Lattice::build(&geometry)?;
    let elevator = lattice
        .controls
        .iter()
        .position(|c| c.eq_ignore_ascii_case("elevator"));
    let mut notes = Vec::new();
    if geometry.images.z.is_some() {
        // The image plane is part of the geometry, fixed in body axes: nothing in the linear
        // model knows the height, so a climb or a descent keeps this height's ground effect.
        notes.push(format!(
            "image plane at body z = {} (AVL iZsym ≠ 0, e.g. ground effect): the derivatives hold at \
             that height and attitude only; trim, modes, simulate and bode use them at every \
             altitude (no height dependence of the image's effect is modelled)",
            geometry.images.z_plane
        ));
    }
    let mut case = RunCase {
        alpha: Drive::Coefficient(Coefficient::CL, cl),
        ..RunCase::at_alpha(0.0, geometry.mach)
    };
    match elevator {
        Some(i) => case.controls.push((
            lattice.controls[i].clone(),
            Drive::Coefficient(Coefficient::Cm, 0.0),
        )),
        None => notes.push(
            "no control named 'elevator': trimmed in alpha only (Cm about the CG is not zero)"
                .into(),
        ),
    }
    // Every output of a geometry's aircraft says which kernel ran (the notes are printed).
    notes.push(format!("vortex kernel: {}", flight.vortex_core.describe()));
    let trim = solve_case(&geometry, &case, &options)?;
    let condition = FlightCondition {
        speed,
        altitude: flight.altitude,
        density: density_given.then_some(density),
    };
    let mut aircraft = aircraft_from_lattice(
        &geometry.name,
        &trim.analysis,
        mass.properties,
        unit,
        condition,
    )?;
    aircraft.gravity = gravity;
    let mut linear = trim.analysis.linear_derivatives();
    // The linear model must give the trimmed state back: remove the elevator's share from the
    // α = 0 extrapolations (control derivatives are in dynstab's sign, the deflection in the
    // file's).
    let mut elevator_rad = 0.0;
    if let Some(i) = elevator {
        let mut sink = Vec::new();
        let sense =
            crate::aero::vlm::table::control_sense(&lattice, i, &lattice.controls[i], &mut sink);
        elevator_rad = sense * trim.deflections[i].1;
        linear.CL0 -= linear.CL_de * elevator_rad;
        linear.Cm0 -= linear.Cm_de * elevator_rad;
    }
    let apparent = if flight.apparent_mass {
        let per_density = apparent_mass(&lattice, unit);
        let (m_a, j_a) = per_density.at_density(density);
        let r = &aircraft.reference;
        let cl_ad = 4.0 * per_density.mass_per_density[2][2] / (r.area * r.chord);
        linear.CL_alphadot += cl_ad;
        let m = &mut aircraft.mass;
        m.Ixx += j_a[0][0];
        m.Iyy += j_a[1][1];
        m.Izz += j_a[2][2];
        // Tensor element (x, z) is −Ixz.
        m.Ixz -= j_a[0][2];
        notes.push(format!(
            "apparent mass of the lifting surfaces (AVL's model) included: M_zz = {:.4e} kg as CL_alphadot += {cl_ad:.4e}, \
             inertia + ({:.4e}, {:.4e}, {:.4e}) kg·m², Ixz + {:.4e} kg·m²; M_yy = {:.4e} kg (fins) is not in the equations of motion",
            m_a[2][2], j_a[0][0], j_a[1][1], j_a[2][2], -j_a[0][2], m_a[1][1]
        ));
        Some(ApparentMassTerms {
            per_density,
            density_kg_m3: density,
            mass_z_kg: m_a[2][2],
            mass_y_kg: m_a[1][1],
            inertia_kg_m2: [j_a[0][0], j_a[1][1], j_a[2][2]],
            Ixz_kg_m2: -j_a[0][2],
            CL_alphadot: cl_ad,
        })
    } else {
        None
    };
    if error_estimate {
        aircraft.uncertainty = trimmed_uncertainty(&geometry, &trim, elevator_rad, &options)?;
    }
    aircraft.aero = linear.into();
    if apparent.is_some() {
        aircraft.validate_with_apparent_inertia()?;
    } else {
        aircraft.validate()?;
    }
    Ok(GeometryAircraft {
        aircraft,
        trim,
        lift_coefficient: cl,
        elevator_rad,
        apparent,
        notes,
    })
}

/// The discretisation error of the trimmed aircraft's derivatives: the trimmed state (α, every
/// deflection) solved on the coarse levels, each level's linear derivatives shifted by the
/// same elevator as the aircraft's (the apparent mass is the fine lattice's only and left out);
/// empty for a lattice that cannot be coarsened.
fn trimmed_uncertainty(
    geometry: &Geometry,
    trim: &CaseSolution,
    elevator_rad: f64,
    options: &Options,
) -> Result<crate::aero::DerivativeUncertainty> {
    let state = LevelState::Case(fixed_case(trim, geometry.mach));
    let Some(levels) = coarse_levels(geometry, trim.analysis.n_vortices, &state, options)? else {
        return Ok(Default::default());
    };
    let linear: Vec<_> = std::iter::once(&trim.analysis)
        .chain(&levels.analyses)
        .map(|a| {
            let mut d = a.linear_derivatives();
            d.CL0 -= d.CL_de * elevator_rad;
            d.Cm0 -= d.Cm_de * elevator_rad;
            d
        })
        .collect();
    super::lattice_uncertainty(&levels.levels, &linear)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mass() -> GeometryMass {
        GeometryMass {
            properties: MassProperties {
                mass: 2.5,
                Ixx: 0.3,
                Iyy: 0.2,
                Izz: 0.45,
                Ixz: 0.0,
                xcg: None,
            },
            cg_m: [-0.06, 0.0, 0.0],
            length_unit_m: 1.0,
            gravity: None,
            density: Some(1.225),
        }
    }

    fn flight(apparent_mass: bool) -> GeometryFlight {
        GeometryFlight {
            speed: Some(15.0),
            lift_coefficient: None,
            altitude: 0.0,
            density: None,
            apparent_mass,
            threads: 1,
            vortex_core: VortexCore::Off,
            memory_limit: None,
            cpu_limit_s: None,
        }
    }

    #[test]
    fn the_aircraft_trims_where_the_lattice_was_trimmed() {
        let g = Geometry::load("uav").unwrap();
        let built = aircraft_from_geometry(g, &mass(), &flight(false)).unwrap();
        let w = 2.5 * atmosphere::G0;
        let cl = w / (0.5 * 1.225 * 15.0 * 15.0 * 0.48);
        assert!((built.lift_coefficient - cl).abs() < 1e-12);
        assert!((built.trim.analysis.totals.CL - cl).abs() < 1e-9);
        assert!(built.trim.analysis.totals.Cm.abs() < 1e-9);
        // The linear model reproduces the trimmed CL and Cm = 0 at the trimmed α and elevator.
        let lin = built.aircraft.aero.linear().unwrap();
        let a = built.trim.alpha;
        let de = built
            .trim
            .deflections
            .iter()
            .find(|(n, _)| n == "elevator")
            .unwrap()
            .1;
        assert!((lin.CL0 + lin.CL_alpha * a + lin.CL_de * de - cl).abs() < 1e-9);
        assert!((lin.Cm0 + lin.Cm_alpha * a + lin.Cm_de * de).abs() < 1e-9);
        assert!(built.apparent.is_none());
        assert_eq!(lin.CL_alphadot, 0.0);
        assert_eq!(built.aircraft.mass, mass().properties);
    }

    #[test]
    fn apparent_mass_adds_inertia_and_alphadot_lift_only() {
        let g = Geometry::load("uav").unwrap();
        let off = aircraft_from_geometry(g.clone(), &mass(), &flight(false)).unwrap();
        let on = aircraft_from_geometry(g, &mass(), &flight(true)).unwrap();
        let terms = on.apparent.unwrap();
        let (a, b) = (
            off.aircraft.aero.linear().unwrap(),
            on.aircraft.aero.linear().unwrap(),
        );
        assert!((b.CL_alphadot - terms.CL_alphadot).abs() < 1e-15);
        assert_eq!(a.CL_alpha, b.CL_alpha);
        // Wing + tail: M_zz ≈ 1.225·(π/4)·Σ c² w ≈ 1.225·0.785·(0.24²·2 + 0.15²·0.7) ≈ 0.125 kg.
        assert!(
            terms.mass_z_kg > 0.09 && terms.mass_z_kg < 0.16,
            "{}",
            terms.mass_z_kg
        );
        assert!(terms.mass_y_kg > 0.0 && terms.mass_y_kg < terms.mass_z_kg);
        let (mo, mn) = (&off.aircraft.mass, &on.aircraft.mass);
        assert_eq!(mn.mass, mo.mass);
        assert!((mn.Ixx - mo.Ixx - terms.inertia_kg_m2[0]).abs() < 1e-15);
        assert!(terms.inertia_kg_m2.iter().all(|v| *v > 0.0));
    }

    #[test]
    fn the_aircraft_carries_the_lattices_discretisation_error_and_off_changes_nothing_else() {
        let g = Geometry::load("uav").unwrap();
        let on = aircraft_from_geometry(g.clone(), &mass(), &flight(false)).unwrap();
        let off = aircraft_from_geometry_with(g.clone(), &mass(), &flight(false), false).unwrap();
        assert!(off.aircraft.uncertainty.is_empty());
        assert_eq!(on.aircraft.aero, off.aircraft.aero);
        // The same trim (the analyses differ only in their wall-clock timings).
        assert_eq!(
            (on.trim.alpha, &on.trim.deflections),
            (off.trim.alpha, &off.trim.deflections)
        );
        assert_eq!(on.trim.analysis.body_axes, off.trim.analysis.body_axes);
        let u = &on.aircraft.uncertainty;
        assert_eq!(
            u.source.as_deref(),
            Some(crate::aircraft::LATTICE_UNCERTAINTY_SOURCE)
        );
        // Against a hand-made Richardson step: the coarse levels solved here at the trimmed
        // state give σ(Cm_q) = |Cm_q,1 − Cm_q,2|/(r^p − 1) at the observed order.
        let state = LevelState::Case(fixed_case(&on.trim, g.mach));
        let mut gm = g.clone();
        gm.reference.point = mass().cg_m;
        let opts = Options {
            threads: 1,
            ..Options::default()
        };
        let levels = coarse_levels(&gm, on.trim.analysis.n_vortices, &state, &opts)
            .unwrap()
            .unwrap();
        let f: Vec<f64> = std::iter::once(&on.trim.analysis)
            .chain(&levels.analyses)
            .map(|a| a.body_axes.get("Cm_q").unwrap())
            .collect();
        let e = crate::aero::discretisation::estimate(&levels.levels, &f, 0.0).unwrap();
        assert!((u.sigma("Cm_q") - e.magnitude()).abs() <= 1e-9 * e.magnitude().max(1e-12));
        for name in ["CL_alpha", "Cm_alpha", "Cm_q", "Cl_p", "Cn_r"] {
            let sigma = u.sigma(name);
            let value = on.aircraft.aero.linear().unwrap().get(name).unwrap();
            // A 500-vortex lattice: errors of a few per cent at most, never zero.
            assert!(
                sigma > 0.0 && sigma < 0.2 * value.abs(),
                "{name}: {sigma} of {value}"
            );
        }
    }

    #[test]
    fn a_missing_or_double_flight_condition_is_refused() {
        let g = Geometry::load("uav").unwrap();
        let both = GeometryFlight {
            lift_coefficient: Some(0.5),
            ..flight(true)
        };
        assert!(aircraft_from_geometry(g.clone(), &mass(), &both).is_err());
        let none = GeometryFlight {
            speed: None,
            ..flight(true)
        };
        let msg = aircraft_from_geometry(g, &mass(), &none)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("airspeed or a lift coefficient"), "{msg}");
    }
}
