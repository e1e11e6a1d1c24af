//! Aircraft and geometries as plain data, for code: what an aircraft input is (its name,
//! model, derivatives, mass, reference and condition), an edited copy of it as an aircraft
//! TOML document, and what a geometry file holds.
//!
//! The Python package's `Aircraft` and `Geometry` objects are built on these: an object is an
//! [`AircraftInput`] (a built-in, a file, a geometry + mass file + condition, or an inline TOML
//! document, [`AircraftInput::aircraft_toml`]), so it pickles as plain data and a study worker
//! rebuilds exactly the aircraft the caller had. An edit ([`AircraftEdit`]: CG, mass,
//! inertias, derivatives) is applied to the loaded aircraft and written back as TOML
//! ([`edited_toml`]), which is then flown like any aircraft file.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::input::AircraftInput;
use crate::aero::Aerodynamics;
use crate::aircraft::{Aircraft, FlightCondition, MassProperties, Reference};
use crate::error::{Error, Result};
use crate::geometry::Geometry;

/// An aircraft as a document: what [`describe`] says of an aircraft input.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AircraftDescription {
    /// Name shown in outputs.
    pub name: String,
    /// The aerodynamic model: `linear` (the `[aero]` derivative keys), `tabular` or `model`
    /// (a built-in nonlinear model such as the F-16's).
    pub model: &'static str,
    /// The linear derivatives by their aircraft-file names (per radian; rates nondimensional
    /// by b/2V and c/2V), for the linear model only.
    pub derivatives: Option<BTreeMap<String, f64>>,
    /// Reference area (m²), chord and span (m).
    pub reference: Reference,
    /// Mass (kg), inertias about the CG (kg·m², body axes) and CG (fraction of the chord).
    pub mass: MassProperties,
    /// The reference flight condition (speed m/s, altitude m).
    pub condition: FlightCondition,
    /// Gravitational acceleration, m/s².
    pub gravity: f64,
    /// The aircraft as an aircraft TOML document, where it can be written (the linear model
    /// with simple thrust; `None` otherwise).
    pub toml: Option<String>,
    /// How the aircraft was built (a geometry's lattice trim, for instance).
    pub notes: Vec<String>,
}

/// Loads an aircraft input and describes it.
pub fn describe(input: &AircraftInput) -> Result<AircraftDescription> {
    let loaded = input.load()?;
    let a = &loaded.aircraft;
    let (model, derivatives) = match &a.aero {
        Aerodynamics::Linear(d) => ("linear", Some(derivative_map(d)?)),
        Aerodynamics::Tabular(_) => ("tabular", None),
        Aerodynamics::Model(_) => ("model", None),
    };
    Ok(AircraftDescription {
        name: a.name.clone(),
        model,
        derivatives,
        reference: a.reference,
        mass: a.mass,
        condition: a.condition,
        gravity: a.gravity,
        toml: a.to_toml_string().ok(),
        notes: loaded.notes,
    })
}

/// The linear derivatives as a map of their aircraft-file names.
fn derivative_map(d: &crate::aero::LinearDerivatives) -> Result<BTreeMap<String, f64>> {
    let value = super::json_value(d)?;
    let map = value
        .as_object()
        .ok_or_else(|| Error::Request("derivatives: not a table".into()))?;
    Ok(map
        .iter()
        .filter_map(|(k, v)| v.as_f64().map(|x| (k.clone(), x)))
        .collect())
}

/// Changes to an aircraft: every field absent leaves the aircraft's value. Mass and inertias
/// are kg and kg·m² about the CG in body axes; the CG a fraction of the reference chord aft
/// of its leading edge; derivatives by their aircraft-file names, per radian.
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AircraftEdit {
    /// A new name.
    pub name: Option<String>,
    /// CG, fraction of the reference chord (aerodynamic moments are transferred to it).
    pub xcg: Option<f64>,
    /// Mass, kg.
    pub mass: Option<f64>,
    /// Roll inertia, kg·m².
    pub Ixx: Option<f64>,
    /// Pitch inertia, kg·m².
    pub Iyy: Option<f64>,
    /// Yaw inertia, kg·m².
    pub Izz: Option<f64>,
    /// Product of inertia ∫xz dm, kg·m².
    pub Ixz: Option<f64>,
    /// Reference speed, m/s.
    pub speed: Option<f64>,
    /// Reference altitude, m.
    pub altitude: Option<f64>,
    /// Derivatives to set, by name (`Cm_alpha`, `Cn_beta`, …).
    pub derivatives: BTreeMap<String, f64>,
}

/// Applies `edit` to the aircraft of `input` and checks the result as an aircraft file is
/// checked; the aircraft with its changes.
pub fn edited(input: &AircraftInput, edit: &AircraftEdit) -> Result<Aircraft> {
    let mut aircraft = input.load()?.aircraft;
    if let Some(name) = &edit.name {
        aircraft.name = name.clone();
    }
    if let Some(x) = edit.xcg {
        aircraft = aircraft
            .with_xcg(x)
            .map_err(|e| Error::Request(format!("xcg: {e}")))?;
    }
    if edit.speed.is_some() || edit.altitude.is_some() {
        aircraft = aircraft.at_condition(edit.speed, edit.altitude)?;
    }
    let mass = &mut aircraft.mass;
    for (field, value, name) in [
        (&mut mass.mass, edit.mass, "mass"),
        (&mut mass.Ixx, edit.Ixx, "Ixx"),
        (&mut mass.Iyy, edit.Iyy, "Iyy"),
        (&mut mass.Izz, edit.Izz, "Izz"),
        (&mut mass.Ixz, edit.Ixz, "Ixz"),
    ] {
        if let Some(v) = value {
            *field = crate::error::require_finite(name, v)?;
        }
    }
    if !edit.derivatives.is_empty() {
        let Aerodynamics::Linear(d) = &mut aircraft.aero else {
            return Err(Error::Request(format!(
                "{}: derivatives can be set on the linear model only (this aircraft's aerodynamics are tables or a built-in model)",
                aircraft.name
            )));
        };
        for (name, value) in &edit.derivatives {
            let slot = d.get_mut(name).ok_or_else(|| {
                Error::Request(format!(
                    "unknown derivative '{name}' (the aircraft file's [aero] keys, docs/aircraft-format.md)"
                ))
            })?;
            *slot = crate::error::require_finite(name, *value)?;
        }
    }
    aircraft.validate()?;
    Ok(aircraft)
}

/// [`edited`] as an aircraft TOML document (what an edited object carries as
/// [`AircraftInput::aircraft_toml`]); it reads back to the same aircraft.
pub fn edited_toml(input: &AircraftInput, edit: &AircraftEdit) -> Result<String> {
    let aircraft = edited(input, edit)?;
    let text = aircraft.to_toml_string()?;
    // The document must give back the aircraft (the writer covers the linear model with
    // simple thrust; anything else is refused by `to_toml_string`).
    Aircraft::from_toml_str(&text, "edited aircraft")?;
    Ok(text)
}

/// A geometry file as a document: what [`describe_geometry`] says of it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeometryDescription {
    /// Name in the file.
    pub name: String,
    /// Reference area Sref, m².
    pub area: f64,
    /// Reference chord Cref, m.
    pub chord: f64,
    /// Reference span Bref, m.
    pub span: f64,
    /// Moment reference point (Xref, Yref, Zref), m, body axes.
    pub moment_point: [f64; 3],
    /// Mach number of the file.
    pub mach: f64,
    /// The lifting surfaces by name, in file order.
    pub surfaces: Vec<String>,
    /// The bodies by name.
    pub bodies: Vec<String>,
    /// How the file was read.
    pub notes: Vec<String>,
}

/// Reads a geometry (an `.avl` file, a geometry TOML or a built-in geometry) and describes it.
pub fn describe_geometry(name_or_path: &str) -> Result<GeometryDescription> {
    let g = Geometry::load(name_or_path)?;
    Ok(GeometryDescription {
        name: g.name.clone(),
        area: g.reference.area,
        chord: g.reference.chord,
        span: g.reference.span,
        moment_point: g.reference.point,
        mach: g.mach,
        surfaces: g.surfaces.iter().map(|s| s.name.clone()).collect(),
        bodies: g.bodies.iter().map(|b| b.name.clone()).collect(),
        notes: g.notes.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_edited_navion_reads_back_with_its_changes_and_nothing_else() {
        let input = AircraftInput::named("navion");
        let before = describe(&input).unwrap();
        let edit = AircraftEdit {
            xcg: Some(0.25),
            derivatives: BTreeMap::from([("Cm_q".to_string(), -12.5)]),
            ..AircraftEdit::default()
        };
        let toml = edited_toml(&input, &edit).unwrap();
        let after = describe(&AircraftInput {
            aircraft_toml: Some(toml),
            ..AircraftInput::default()
        })
        .unwrap();
        let (b, a) = (before.derivatives.unwrap(), after.derivatives.unwrap());
        assert_eq!(a["Cm_q"], -12.5);
        assert_eq!(after.mass.xcg, Some(0.25));
        for (name, value) in &b {
            if name != "Cm_q" {
                // The CG is stored, the derivatives stay about the moment reference point.
                assert_eq!(a[name], *value, "{name}");
            }
        }
        assert_eq!(after.mass.mass, before.mass.mass);
    }

    #[test]
    fn an_unknown_derivative_and_a_tabular_aircraft_are_refused_by_name() {
        let edit = AircraftEdit {
            derivatives: BTreeMap::from([("Cm_alfa".to_string(), -1.0)]),
            ..AircraftEdit::default()
        };
        let e = edited(&AircraftInput::named("navion"), &edit).unwrap_err();
        assert!(
            e.to_string().contains("unknown derivative 'Cm_alfa'"),
            "{e}"
        );
        let e = edited(&AircraftInput::named("f16"), &edit).unwrap_err();
        assert!(e.to_string().contains("linear model only"), "{e}");
    }

    #[test]
    fn an_inline_aircraft_flies_as_its_file_and_refuses_a_mass_file() {
        let text = include_str!("../../../../examples/navion.toml");
        let by_name = super::super::modes::run(
            &super::super::parse_request(r#"{"aircraft": "navion", "xcg": 0.28}"#).unwrap(),
        )
        .unwrap();
        let request = serde_json::json!({"aircraft_toml": text, "xcg": 0.28});
        let inline =
            super::super::modes::run(&super::super::request_from_value(request).unwrap()).unwrap();
        assert_eq!(inline.document, by_name.document);
        let input = AircraftInput {
            aircraft_toml: Some(text.into()),
            mass: Some("examples/uav.mass".into()),
            ..AircraftInput::default()
        };
        let e = input.load().unwrap_err().to_string();
        assert!(e.contains("takes no mass file"), "{e}");
        assert!(
            input.files().iter().all(|p| p.as_os_str() != ""),
            "no label path"
        );
        let bad = AircraftInput {
            aircraft: "mine".into(),
            aircraft_toml: Some(text.replace("[mass]", "[mass]\nmas = 1")),
            ..AircraftInput::default()
        };
        let e = bad.load().unwrap_err().to_string();
        assert!(
            e.contains("inline aircraft 'mine'") && e.contains("mas"),
            "{e}"
        );
    }
}
