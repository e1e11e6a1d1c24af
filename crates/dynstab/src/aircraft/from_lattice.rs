//! An [`Aircraft`] from a vortex-lattice analysis and mass properties: the body-axis
//! derivatives of the lattice become the aircraft's linear [aero] table (`dynstab derivatives
//! --write-aero`).

use super::{
    Aircraft, ControlLimits, FlightCondition, FlyingQualitiesSpec, InitialState, MassProperties,
    Propulsion, Reference, Thrust,
};
use crate::aero::discretisation::{ErrorEstimate, Levels, estimate_family};
use crate::aero::vlm::Analysis;
use crate::aero::vlm::levels::CoarseLevels;
use crate::aero::{DERIVATIVE_NAMES, DerivativeUncertainty, LinearDerivatives};
use crate::error::{Result, require_positive};

/// The `source` of an aircraft's uncertainty set from the lattice's discretisation error.
pub const LATTICE_UNCERTAINTY_SOURCE: &str = "vortex-lattice discretisation estimate (docs/vlm.md)";

/// Builds and validates the aircraft named `name` whose aerodynamics are the linear
/// derivatives of `analysis` ([`Analysis::linear_derivatives`]).
///
/// `length_unit_m` is the number of metres per geometry length unit (AVL files carry no unit;
/// an AVL mass file's `Lunit` gives it): the lattice's reference area, span and chord are
/// converted to m², m, m with it. `mass` is about the CG in SI units, and the analysis is
/// expected to have taken its moments about that CG. Thrust is left to trim; no initial state,
/// limits or flying-qualities class is set.
pub fn aircraft_from_lattice(
    name: &str,
    analysis: &Analysis,
    mass: MassProperties,
    length_unit_m: f64,
    condition: FlightCondition,
) -> Result<Aircraft> {
    let unit = require_positive("length unit (metres per geometry unit)", length_unit_m)?;
    if analysis.images.y.is_some() {
        // AVL's iYsym ≠ 0: half a configuration, its lateral derivatives zero by construction.
        return Err(crate::Error::InvalidInput(format!(
            "'{name}' has an image plane at y = 0 (AVL iYsym ≠ 0): it is half a configuration, \
             whose side-force, rolling- and yawing-moment derivatives are zero by construction \
             (AVL's rule), so it has no flight dynamics; use iYsym = 0 with YDUPLICATE"
        )));
    }
    let r = &analysis.reference;
    let aircraft = Aircraft {
        name: name.to_string(),
        reference: Reference {
            area: r.area * unit * unit,
            span: r.span * unit,
            chord: r.chord * unit,
            // The lattice's derivatives are about its own moment reference point, which is where
            // the CG is taken to be (`mass.xcg` unset = at the moment reference).
            moment_reference: super::DEFAULT_MOMENT_REFERENCE,
        },
        mass,
        condition,
        initial: InitialState::default(),
        propulsion: Propulsion::Simple(Thrust::Trim),
        aero: with_lattice_range(analysis.linear_derivatives(), analysis.condition.mach).into(),
        uncertainty: Default::default(),
        limits: ControlLimits::default(),
        flying_qualities: FlyingQualitiesSpec::default(),
        gravity: crate::atmosphere::G0,
        atmosphere: crate::atmosphere::AtmosphereModel::Isa,
    };
    aircraft.validate()?;
    Ok(aircraft)
}

/// The discretisation error of every `[aero]` derivative from the linear derivatives of each
/// lattice level (`linear[i]` of level i of `levels`, fine first; [`estimate_family`], the
/// whole set one family): per name the estimate, for the derivatives above the family's floor
/// (those ~0 by symmetry have none).
pub fn linear_derivative_errors(
    levels: &Levels,
    linear: &[LinearDerivatives],
) -> Result<std::collections::BTreeMap<String, ErrorEstimate>> {
    let maps: Vec<std::collections::BTreeMap<String, f64>> = linear
        .iter()
        .map(|d| {
            DERIVATIVE_NAMES
                .iter()
                .filter_map(|n| Some((n.to_string(), d.get(n)?)))
                .collect()
        })
        .collect();
    Ok(estimate_family(levels, &maps)?
        .into_iter()
        .filter(|(_, e)| e.relative.is_some())
        .collect())
}

/// The uncertainty of an aircraft whose `[aero]` comes from the lattice: the standard error of
/// each derivative := |its discretisation error| (`linear_derivative_errors`). This is a bias
/// estimate used as a standard error: the lattice's error at one resolution is one number, not
/// a random variable; read as σ it gives the propagation a spread of the size of that bias
/// (docs/vlm.md, "Discretisation error"). Derivatives with a zero estimate are left exact.
pub fn lattice_uncertainty(
    levels: &Levels,
    linear: &[LinearDerivatives],
) -> Result<DerivativeUncertainty> {
    let mut u = DerivativeUncertainty {
        source: Some(LATTICE_UNCERTAINTY_SOURCE.into()),
        ..Default::default()
    };
    for (name, e) in linear_derivative_errors(levels, linear)? {
        if e.magnitude() > 0.0 {
            u.set(&name, e.magnitude());
        }
    }
    u.validate("the lattice's discretisation estimate")?;
    Ok(u)
}

/// [`lattice_uncertainty`] of the aircraft built by [`aircraft_from_lattice`] from `fine`
/// (its `[aero]` is `fine`'s [`Analysis::linear_derivatives`]) with the coarse `levels` of the
/// same state.
pub fn lattice_aircraft_uncertainty(
    fine: &Analysis,
    levels: &CoarseLevels,
) -> Result<DerivativeUncertainty> {
    let linear: Vec<LinearDerivatives> = std::iter::once(fine)
        .chain(&levels.analyses)
        .map(Analysis::linear_derivatives)
        .collect();
    lattice_uncertainty(&levels.levels, &linear)
}

/// Relative change of the Prandtl–Glauert factor 1/√(1 − M²) within which derivatives computed
/// at one Mach number are taken to hold at another (5 %, the size of the lattice's own error
/// against wind-tunnel lift slopes; docs/validity.md).
pub const LATTICE_MACH_TOLERANCE: f64 = 0.05;

/// The derivatives with the range they hold for recorded in the file: the Mach numbers whose
/// Prandtl–Glauert factor is within [`LATTICE_MACH_TOLERANCE`] of the analysed Mach's (capped
/// at the correction's own limit), and the default attached-flow α range.
fn with_lattice_range(
    mut d: crate::aero::LinearDerivatives,
    mach: f64,
) -> crate::aero::LinearDerivatives {
    let factor = 1.0 / (1.0 - mach * mach).sqrt();
    // Mach with factor f: M = √(1 − 1/f²).
    let mach_of = |f: f64| (1.0 - 1.0 / (f * f)).max(0.0).sqrt();
    let lo = if factor * (1.0 - LATTICE_MACH_TOLERANCE) <= 1.0 {
        0.0
    } else {
        mach_of(factor * (1.0 - LATTICE_MACH_TOLERANCE))
    };
    let hi = mach_of(factor * (1.0 + LATTICE_MACH_TOLERANCE))
        .min(crate::validity::PRANDTL_GLAUERT_WARN_MACH.max(mach));
    // Rounded outward to 3 decimals for a readable file.
    d.valid_mach = Some([(lo * 1e3).floor() / 1e3, (hi * 1e3).ceil() / 1e3]);
    d.valid_alpha_deg = Some(crate::validity::DEFAULT_ALPHA_DEG);
    d
}

/// The aircraft TOML document of an aircraft built by [`aircraft_from_lattice`], with a header
/// saying where the derivatives came from (`source` names the geometry, e.g. the command's
/// argument).
pub fn lattice_aircraft_toml(
    aircraft: &Aircraft,
    analysis: &Analysis,
    source: &str,
) -> Result<String> {
    let c = &analysis.condition;
    let header = format!(
        "# Written by `dynstab derivatives {source}` (vortex lattice, {} vortices, alpha = {} deg, beta = {} deg, Mach {}).\n\
         # Derivatives: body axes, per radian; rates p̂ = pb/2V, q̂ = qc/2V, r̂ = rb/2V (docs/conventions.md).\n\
         # CL0/Cm0 are linear extrapolations to alpha = 0; CD0 is the geometry's CDp; alpha-dot and speed derivatives are 0 (steady lattice).\n",
        analysis.n_vortices,
        c.alpha.to_degrees(),
        c.beta.to_degrees(),
        c.mach
    );
    let header = if aircraft.uncertainty.is_empty() {
        header
    } else {
        format!(
            "{header}# [aero.uncertainty]: standard error := |discretisation error| of each derivative ({}): a bias estimate used as a standard error.\n",
            aircraft
                .uncertainty
                .source
                .as_deref()
                .unwrap_or(LATTICE_UNCERTAINTY_SOURCE)
        )
    };
    Ok(format!("{header}{}", aircraft.to_toml_string()?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::vlm::{Condition, Options, analyse};
    use crate::geometry::Geometry;

    fn analysis() -> Analysis {
        let g = Geometry::load("uav").unwrap();
        let c = Condition {
            alpha: 2f64.to_radians(),
            beta: 0.0,
            mach: g.mach,
        };
        analyse(&g, &c, &Options::default()).unwrap()
    }

    fn mass() -> MassProperties {
        MassProperties {
            mass: 3.2,
            Ixx: 0.35,
            Iyy: 0.25,
            Izz: 0.55,
            Ixz: 0.01,
            xcg: None,
        }
    }

    fn condition() -> FlightCondition {
        FlightCondition {
            speed: 18.0,
            altitude: 100.0,
            density: None,
        }
    }

    #[test]
    fn reloads_bit_for_bit_through_the_aircraft_toml() {
        let a = analysis();
        let ac = aircraft_from_lattice("uav", &a, mass(), 1.0, condition()).unwrap();
        let text = lattice_aircraft_toml(&ac, &a, "uav").unwrap();
        let back = Aircraft::from_toml_str(&text, "round trip").unwrap();
        assert_eq!(back, ac);
        assert!(text.starts_with("# Written by `dynstab derivatives uav`"));
    }

    #[test]
    fn the_length_unit_scales_area_by_its_square_and_derivatives_not_at_all() {
        let a = analysis();
        let metres = aircraft_from_lattice("uav", &a, mass(), 1.0, condition()).unwrap();
        let inches = aircraft_from_lattice("uav", &a, mass(), 0.0254, condition()).unwrap();
        assert_eq!(inches.reference.area, a.reference.area * 0.0254 * 0.0254);
        assert_eq!(inches.reference.span, a.reference.span * 0.0254);
        assert_eq!(inches.reference.chord, a.reference.chord * 0.0254);
        assert_eq!(inches.aero, metres.aero);
        // The lattice's CL_alpha is the aircraft's (body axes at alpha = 2 deg).
        assert_eq!(
            metres.aero.linear().unwrap().CL_alpha,
            a.body_axes.get("CL_alpha").unwrap()
        );
    }

    #[test]
    fn an_impossible_mass_or_unit_is_refused() {
        let a = analysis();
        let bad = MassProperties {
            mass: -1.0,
            ..mass()
        };
        assert!(aircraft_from_lattice("uav", &a, bad, 1.0, condition()).is_err());
        assert!(aircraft_from_lattice("uav", &a, mass(), 0.0, condition()).is_err());
    }
}
