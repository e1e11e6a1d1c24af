//! Built-in example aircraft: TOML files embedded in the binary (also shipped in `examples/`)
//! and aircraft defined in code (the nonlinear `f16`, `docs/f16.md`).

use std::sync::Arc;

use crate::aero::Aerodynamics;
use crate::aero::f16::atmosphere::BookAtmosphere;
use crate::aero::f16::{self, F16Aero};
use crate::aircraft::{
    Aircraft, AircraftClass, ControlLimits, FlightCondition, FlightPhase, FlyingQualitiesSpec,
    InitialState, MassProperties, Propulsion, Reference,
};
use crate::atmosphere::AtmosphereModel;
use crate::error::Result;
use crate::propulsion::F16Engine;

/// (name, one-line description, TOML text).
const EXAMPLES: [(&str, &str, &str); 3] = [
    (
        "seed2-fighter",
        "appendix aircraft of Khandey et al. (6-DOF 3-2-1-1 study), 296 m/s at 2400 m",
        include_str!("../../../../examples/seed2-fighter.toml"),
    ),
    (
        "navion",
        "Ryan Navion, sea level, 53.6 m/s (Nelson's textbook example with published modes)",
        include_str!("../../../../examples/navion.toml"),
    ),
    (
        "roll-spiral-demo",
        "synthetic Navion variant with a coupled roll-spiral oscillation (mode-naming example)",
        include_str!("../../../../examples/roll-spiral-demo.toml"),
    ),
];

/// A constructor of a built-in aircraft defined in code.
type Constructor = fn() -> Result<Aircraft>;

/// (name, one-line description, constructor) of the built-ins defined in code.
const MODELS: [(&str, &str, Constructor); 1] = [(
    "f16",
    "Stevens & Lewis nonlinear F-16 (NASA TP-1538 tables, engine with power lag), 502 ft/s at sea level",
    f16_aircraft,
)];

/// The Stevens & Lewis F-16 (`docs/f16.md`): tables about 0.35 c̄ with the CG there, 502 ft/s
/// (153.01 m/s) at sea level, deflection limits of the book's data (δe ±25°, δa ±21.5°,
/// δr ±30°), MIL-F-8785C class IV, category A; the book program's gravity (32.17 ft/s²) and
/// atmosphere (its ADC fit), with which its printed tables were computed.
fn f16_aircraft() -> Result<Aircraft> {
    let degrees = |lo: f64, hi: f64| Some((lo.to_radians(), hi.to_radians()));
    let aircraft = Aircraft {
        name: "f16".into(),
        reference: Reference {
            area: f16::WING_AREA,
            span: f16::SPAN,
            chord: f16::CHORD,
            moment_reference: f16::REFERENCE_XCG,
        },
        mass: MassProperties {
            mass: f16::MASS,
            Ixx: f16::IXX,
            Iyy: f16::IYY,
            Izz: f16::IZZ,
            Ixz: f16::IXZ,
            xcg: Some(f16::REFERENCE_XCG),
        },
        condition: FlightCondition {
            speed: 502.0 * f16::units::FOOT,
            altitude: 0.0,
            density: None,
        },
        initial: InitialState::default(),
        propulsion: Propulsion::Model(Arc::new(F16Engine)),
        aero: Aerodynamics::Model(Arc::new(F16Aero)),
        uncertainty: Default::default(),
        limits: ControlLimits {
            elevator: degrees(-25.0, 25.0),
            aileron: degrees(-21.5, 21.5),
            rudder: degrees(-30.0, 30.0),
        },
        flying_qualities: FlyingQualitiesSpec {
            class: Some(AircraftClass::IV),
            category: Some(FlightPhase::A),
        },
        gravity: f16::GRAVITY,
        atmosphere: AtmosphereModel::Custom(Arc::new(BookAtmosphere)),
    };
    aircraft.validate()?;
    Ok(aircraft)
}

/// The TOML text of a built-in example, if `name` is one defined by a file.
pub fn get(name: &str) -> Option<&'static str> {
    EXAMPLES.iter().find(|e| e.0 == name).map(|e| e.2)
}

/// A built-in aircraft defined in code (no TOML form), if `name` is one.
pub fn aircraft(name: &str) -> Option<Result<Aircraft>> {
    MODELS.iter().find(|m| m.0 == name).map(|m| (m.2)())
}

/// Names of all built-in examples.
pub fn names() -> Vec<&'static str> {
    EXAMPLES
        .iter()
        .map(|e| e.0)
        .chain(MODELS.iter().map(|m| m.0))
        .collect()
}

/// (name, description) of all built-in examples.
pub fn list() -> Vec<(&'static str, &'static str)> {
    EXAMPLES
        .iter()
        .map(|e| (e.0, e.1))
        .chain(MODELS.iter().map(|m| (m.0, m.1)))
        .collect()
}

#[cfg(test)]
mod tests {
    use crate::aircraft::Aircraft;

    #[test]
    fn every_builtin_parses() {
        for name in super::names() {
            let a = Aircraft::load_named_or_file(name).unwrap();
            assert_eq!(a.name, name);
        }
    }
}
