//! The aircraft TOML file (docs/aircraft-format.md): parsing with located errors, and writing.

use serde::{Deserialize, Serialize};

use super::{
    Aircraft, ControlLimits, FlightCondition, FlyingQualitiesSpec, InitialState, MassProperties,
    Propulsion, Reference, Thrust,
};
use crate::aero::LinearDerivatives;
use crate::error::{Error, Result};

/// The file exactly as written; unknown keys anywhere are errors (typos must not pass).
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    name: String,
    reference: Reference,
    mass: MassProperties,
    condition: FlightCondition,
    #[serde(default, skip_serializing_if = "is_default_initial")]
    initial: InitialState,
    #[serde(default)]
    propulsion: RawPropulsion,
    #[serde(default)]
    aero: LinearDerivatives,
    #[serde(default, skip_serializing_if = "RawLimits::is_empty")]
    limits: RawLimits,
    #[serde(default, skip_serializing_if = "is_default_fq")]
    flying_qualities: FlyingQualitiesSpec,
}

fn is_default_initial(i: &InitialState) -> bool {
    *i == InitialState::default()
}

fn is_default_fq(f: &FlyingQualitiesSpec) -> bool {
    *f == FlyingQualitiesSpec::default()
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPropulsion {
    /// Newtons, or the word "trim".
    thrust: RawThrust,
}

impl Default for RawPropulsion {
    fn default() -> Self {
        RawPropulsion {
            thrust: RawThrust::Word("trim".into()),
        }
    }
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(untagged)]
enum RawThrust {
    Newtons(f64),
    Word(String),
}

#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLimits {
    #[serde(skip_serializing_if = "Option::is_none")]
    elevator_deg: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    aileron_deg: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    rudder_deg: Option<[f64; 2]>,
}

impl RawLimits {
    fn is_empty(&self) -> bool {
        self.elevator_deg.is_none() && self.aileron_deg.is_none() && self.rudder_deg.is_none()
    }
}

fn to_rad(pair: Option<[f64; 2]>) -> Option<(f64, f64)> {
    pair.map(|[a, b]| (a.to_radians(), b.to_radians()))
}

fn to_deg(pair: Option<(f64, f64)>) -> Option<[f64; 2]> {
    pair.map(|(a, b)| [a.to_degrees(), b.to_degrees()])
}

/// Parses and validates; errors carry the source name, line and key.
pub(super) fn parse(text: &str, source: &str) -> Result<Aircraft> {
    let raw: RawFile = toml::from_str(text).map_err(|e| toml_error(text, source, &e))?;
    let thrust = match raw.propulsion.thrust {
        RawThrust::Newtons(t) => Thrust::Constant(t),
        RawThrust::Word(w) if w == "trim" => Thrust::Trim,
        RawThrust::Word(w) => {
            return Err(Error::parse(
                source,
                line_of_key(text, "thrust"),
                Some("propulsion.thrust"),
                format!("expected a thrust in newtons or \"trim\", got \"{w}\""),
            ));
        }
    };
    let aircraft = Aircraft {
        name: raw.name,
        reference: raw.reference,
        mass: raw.mass,
        condition: raw.condition,
        initial: raw.initial,
        propulsion: Propulsion { thrust },
        aero: raw.aero,
        limits: ControlLimits {
            elevator: to_rad(raw.limits.elevator_deg),
            aileron: to_rad(raw.limits.aileron_deg),
            rudder: to_rad(raw.limits.rudder_deg),
        },
        flying_qualities: raw.flying_qualities,
    };
    aircraft.validate().map_err(|e| match e {
        // Physical problems are reported with the file they came from.
        Error::Physics(m) | Error::InvalidInput(m) => {
            let key = m.split_whitespace().next().unwrap_or("").to_string();
            let field = key.rsplit('.').next().unwrap_or(&key);
            Error::parse(source, line_of_key(text, field), Some(&key), m.clone())
        }
        other => other,
    })?;
    Ok(aircraft)
}

/// Serialises an aircraft to the file format.
pub(super) fn write(a: &Aircraft) -> Result<String> {
    let raw = RawFile {
        name: a.name.clone(),
        reference: a.reference,
        mass: a.mass,
        condition: a.condition,
        initial: a.initial,
        propulsion: RawPropulsion {
            thrust: match a.propulsion.thrust {
                Thrust::Constant(t) => RawThrust::Newtons(t),
                Thrust::Trim => RawThrust::Word("trim".into()),
            },
        },
        aero: a.aero,
        limits: RawLimits {
            elevator_deg: to_deg(a.limits.elevator),
            aileron_deg: to_deg(a.limits.aileron),
            rudder_deg: to_deg(a.limits.rudder),
        },
        flying_qualities: a.flying_qualities,
    };
    let body = toml::to_string(&raw)
        .map_err(|e| Error::InvalidInput(format!("cannot write aircraft file: {e}")))?;
    Ok(format!(
        "# dynstab aircraft file (docs/aircraft-format.md). SI units: m, m², kg, kg·m², m/s, N;\n\
         # angles and rates in rad and rad/s; derivatives per rad, rates as pb/2V, qc/2V, rb/2V.\n{body}"
    ))
}

fn toml_error(text: &str, source: &str, e: &toml::de::Error) -> Error {
    let line = e
        .span()
        .map(|span| text[..span.start.min(text.len())].matches('\n').count() + 1);
    let message = e.message().to_string();
    // serde names the offending key between backticks: "unknown field `CL_alfa`, expected ...".
    let field = message
        .split('`')
        .nth(1)
        .filter(|_| message.contains('`'))
        .map(str::to_string);
    Error::parse(source, line, field.as_deref(), message)
}

/// Best-effort line of the first `key =` assignment, for errors found after parsing.
fn line_of_key(text: &str, key: &str) -> Option<usize> {
    text.lines()
        .position(|l| {
            let l = l.trim_start();
            l.strip_prefix(key)
                .is_some_and(|rest| rest.trim_start().starts_with('='))
        })
        .map(|i| i + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
name = "test"
[reference]
area = 10.0
span = 10.0
chord = 1.0
[mass]
mass = 1000.0
Ixx = 1000.0
Iyy = 2000.0
Izz = 2500.0
[condition]
speed = 50.0
altitude = 1000.0
[aero]
CL_alpha = 5.0
Cm_alpha = -1.0
"#;

    #[test]
    fn minimal_file_parses_with_defaults() {
        let a = parse(MINIMAL, "t.toml").unwrap();
        assert_eq!(a.aero.CL_alpha, 5.0);
        assert_eq!(a.aero.Cn_r, 0.0, "a missing derivative is zero");
        assert_eq!(a.propulsion.thrust, Thrust::Trim);
        assert_eq!(a.mass.Ixz, 0.0);
    }

    #[test]
    fn unknown_key_is_an_error_with_line_and_field() {
        let text = MINIMAL.replace("Cm_alpha", "Cm_alfa");
        let msg = parse(&text, "t.toml").unwrap_err().to_string();
        assert!(
            msg.contains("t.toml") && msg.contains("Cm_alfa") && msg.contains("line"),
            "{msg}"
        );
    }

    #[test]
    fn negative_mass_and_zero_speed_are_refused() {
        let msg = parse(&MINIMAL.replace("mass = 1000.0", "mass = -5.0"), "t.toml")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("mass") && msg.contains("positive"), "{msg}");
        let msg = parse(&MINIMAL.replace("speed = 50.0", "speed = 0.0"), "t.toml")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("speed") && msg.contains("line 13"), "{msg}");
        let msg = parse(&MINIMAL.replace("Izz = 2500.0", "Izz = 9000.0"), "t.toml")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("Ixx + Iyy"), "{msg}");
    }

    #[test]
    fn writing_and_reading_back_is_lossless() {
        let mut a = parse(MINIMAL, "t.toml").unwrap();
        a.propulsion.thrust = Thrust::Constant(123.0);
        a.limits.elevator = Some((-0.4, 0.3));
        let text = write(&a).unwrap();
        let b = parse(&text, "written").unwrap();
        assert_eq!(a.aero, b.aero);
        assert_eq!(a.propulsion, b.propulsion);
        let (lo, hi) = b.limits.elevator.unwrap();
        assert!((lo + 0.4).abs() < 1e-12 && (hi - 0.3).abs() < 1e-12);
    }
}
