//! `dynstab export avl`: the AVL geometry file of a dynstab geometry, and an AVL mass file of
//! one item at its reference point (docs/interop.md).

use serde::{Deserialize, Serialize};

use super::MassOptions;
use crate::error::{Error, Result, ResultExt};
use crate::geometry::Geometry;
use crate::io::avl;

/// The options of `dynstab export avl` (the files written are the caller's: the `.avl` text
/// and, on request, [`ExportAvlOutcome::mass_text`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ExportAvlRequest {
    /// Geometry: dynstab TOML, AVL file or built-in name.
    pub geometry: String,
    /// The mass and inertia of the mass file.
    #[serde(flatten)]
    pub mass_options: MassOptions,
    /// Metres per geometry length unit, written as the mass file's Lunit.
    pub length_unit: f64,
    /// Gravity written to the mass file, m/s².
    pub gravity: f64,
}

impl Default for ExportAvlRequest {
    fn default() -> Self {
        ExportAvlRequest {
            geometry: String::new(),
            mass_options: MassOptions::default(),
            length_unit: 1.0,
            gravity: 9.80665,
        }
    }
}

/// The AVL text of a geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportAvlOutcome {
    /// The geometry as exported.
    pub geometry: Geometry,
    /// The `.avl` file.
    pub avl: String,
}

impl ExportAvlOutcome {
    /// The AVL mass file of the request's mass and inertia (needs `mass_kg`, `ixx`, `iyy`,
    /// `izz`): one item at the geometry's reference point.
    pub fn mass_text(&self, request: &ExportAvlRequest) -> Result<String> {
        let r = request;
        let Some(props) = r.mass_options.complete() else {
            return Err(Error::Request(
                "--mass needs --mass-kg, --ixx, --iyy and --izz".into(),
            ));
        };
        for (flag, v) in [("--length-unit", r.length_unit), ("--gravity", r.gravity)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::Request(format!(
                    "{flag} must be a positive finite number, got {v}"
                )));
            }
        }
        avl::mass_text(
            &props,
            self.geometry.reference.point,
            r.length_unit,
            r.gravity,
        )
        .context_with(|| {
            "the mass file's mass and inertias (--mass-kg, --ixx, --iyy, --izz, --ixz)".to_string()
        })
    }
}

impl ExportAvlRequest {
    /// Refuses the mass-file options when no mass file is written (`mass_file` false): the
    /// mass, inertias, `length_unit` and `gravity` go only into the mass file, and would be
    /// silently unused.
    pub fn check_mass_flags(&self, mass_file: bool) -> Result<()> {
        if mass_file {
            return Ok(());
        }
        let defaults = ExportAvlRequest::default();
        let m = &self.mass_options;
        let given: Vec<&str> = [
            ("--mass-kg", m.mass_kg.is_some()),
            ("--ixx", m.ixx.is_some()),
            ("--iyy", m.iyy.is_some()),
            ("--izz", m.izz.is_some()),
            ("--ixz", m.ixz != 0.0),
            ("--length-unit", self.length_unit != defaults.length_unit),
            ("--gravity", self.gravity != defaults.gravity),
        ]
        .into_iter()
        .filter_map(|(flag, given)| given.then_some(flag))
        .collect();
        if given.is_empty() {
            Ok(())
        } else {
            Err(Error::Request(format!(
                "{} only go into the AVL mass file: give --mass FILE.mass, or drop them",
                given.join(", ")
            )))
        }
    }
}

/// Runs `dynstab export avl`.
pub fn run(request: &ExportAvlRequest) -> Result<ExportAvlOutcome> {
    let geometry = crate::io::load_geometry(&request.geometry)?;
    let avl = avl::avl_text(&geometry)
        .context_with(|| format!("exporting {} to AVL", request.geometry))?;
    Ok(ExportAvlOutcome { geometry, avl })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::parse_request;

    #[test]
    fn a_request_from_json_writes_a_geometry_avl_reads_back() {
        let request: ExportAvlRequest = parse_request(
            r#"{"geometry": "uav", "mass_kg": 12, "ixx": 1, "iyy": 2, "izz": 3, "length_unit": 0.5}"#,
        )
        .unwrap();
        let outcome = run(&request).unwrap();
        let back = avl::parse_avl(&outcome.avl, "export", None).unwrap();
        assert_eq!(back.reference.area, outcome.geometry.reference.area);
        assert_eq!(back.surfaces.len(), outcome.geometry.surfaces.len());
        // The mass file reads back to the request's mass and inertia (written in kg·Lunit²).
        let mass = avl::parse_mass(&outcome.mass_text(&request).unwrap(), "mass").unwrap();
        assert_eq!(mass.length_unit, 0.5);
        let p = mass.properties;
        assert!((p.mass - 12.0).abs() < 1e-12, "{p:?}");
        assert!(
            (p.Ixx - 1.0).abs() < 1e-12 && (p.Izz - 3.0).abs() < 1e-12,
            "{p:?}"
        );
        let partial = ExportAvlRequest {
            mass_options: MassOptions {
                izz: None,
                ..request.mass_options
            },
            ..request
        };
        assert_eq!(
            outcome.mass_text(&partial).unwrap_err().to_string(),
            "--mass needs --mass-kg, --ixx, --iyy and --izz"
        );
    }
}
