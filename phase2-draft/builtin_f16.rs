// Draft for crates/dynstab/src/aircraft/builtin.rs (phase 2): the code-defined built-in `f16`.

use std::sync::Arc;

use crate::aero::Aerodynamics;
use crate::aero::f16::{self, F16Aero, F16Engine};
use crate::aircraft::{
    Aircraft, AircraftClass, ControlLimits, FlightCondition, FlightPhase, FlyingQualitiesSpec,
    InitialState, MassProperties, Propulsion, Reference,
};
use crate::error::Result;

/// (name, one-line description, constructor) of the built-ins defined in code.
const MODELS: [(&str, &str, fn() -> Result<Aircraft>); 1] = [(
    "f16",
    "Stevens & Lewis nonlinear F-16 (NASA TP-1538 tables, engine with power lag), 502 ft/s at sea level",
    f16_aircraft,
)];

/// The Stevens & Lewis F-16 (`docs/f16.md`): tables about 0.35 c̄, CG at 0.35 c̄, 502 ft/s
/// (153.01 m/s) at sea level, deflection limits of the book's data ranges.
fn f16_aircraft() -> Result<Aircraft> {
    let deg = |d: f64| d.to_radians();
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
        limits: ControlLimits {
            elevator: Some((deg(-25.0), deg(25.0))),
            aileron: Some((deg(-21.5), deg(21.5))),
            rudder: Some((deg(-30.0), deg(30.0))),
        },
        flying_qualities: FlyingQualitiesSpec {
            class: Some(AircraftClass::IV),
            category: Some(FlightPhase::A),
        },
    };
    aircraft.validate()?;
    Ok(aircraft)
}

/// A built-in aircraft defined in code, if `name` is one.
pub fn aircraft(name: &str) -> Option<Result<Aircraft>> {
    MODELS.iter().find(|m| m.0 == name).map(|m| (m.2)())
}

// names() and list() chain MODELS after EXAMPLES; io::aircraft_toml::load_named_or_file asks
// `builtin::aircraft(name)` before `builtin::get(name)`.

// Adapter, crates/dynstab/src/aero/f16/engine.rs:
//
// impl crate::propulsion::PropulsionModel for F16Engine {
//     fn state_count(&self) -> usize { Self::STATE_COUNT }
//     fn output(&self, throttle: f64, engine: &[f64], altitude: f64, mach: f64) -> PropulsionOutput {
//         let (thrust, angular_momentum) = Self::output(throttle, engine, altitude, mach);
//         PropulsionOutput { thrust, angular_momentum }
//     }
//     fn state_rates(&self, t: f64, e: &[f64], r: &mut [f64]) { Self::state_rates(t, e, r) }
//     fn steady_state(&self, t: f64, e: &mut [f64]) { Self::steady_state(t, e) }
//     fn throttle_range(&self) -> (f64, f64) { Self::throttle_range() }
// }
