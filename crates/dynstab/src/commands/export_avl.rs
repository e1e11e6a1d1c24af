//! `dynstab export avl`: the AVL geometry file of a dynstab geometry, and an AVL mass file of
//! one item at its reference point (docs/interop.md).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{CommandOutput, MassOptions, json_value};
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
    /// The AVL mass file ([`ExportAvlOutcome::mass_text`]) when the request gives a mass or
    /// an inertia; `None` when it gives none.
    pub mass: Option<String>,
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

impl ExportAvlOutcome {
    /// The files in memory: `NAME.avl` and, with a mass, `NAME.mass` (NAME the geometry's
    /// file-safe name; the names a caller writes them to are its own), each with its text.
    pub fn files(&self) -> Vec<(String, &str)> {
        let name = crate::io::jsbsim::file_safe_name(&self.geometry.name);
        let mut files = vec![(format!("{name}.avl"), self.avl.as_str())];
        if let Some(mass) = &self.mass {
            files.push((format!("{name}.mass"), mass.as_str()));
        }
        files
    }

    /// Writes the `.avl` file to `avl_path` and, given `mass_path`, the mass file there: both
    /// destinations checked before either is written (and not one path), each atomically and
    /// never over one of `inputs`; returns the paths written.
    /// A mass path without a mass in the outcome is an error (the request gave no mass).
    pub fn write(
        &self,
        avl_path: &Path,
        mass_path: Option<&Path>,
        inputs: &[&Path],
    ) -> Result<Vec<PathBuf>> {
        let mut files: Vec<(&Path, &str)> = vec![(avl_path, self.avl.as_str())];
        if let Some(path) = mass_path {
            let Some(mass) = &self.mass else {
                return Err(Error::Request(
                    "--mass needs --mass-kg, --ixx, --iyy and --izz".into(),
                ));
            };
            files.push((path, mass.as_str()));
        }
        // Each file on its own (as `export avl` always has: no folder is created), once both
        // destinations are checked.
        let outputs: Vec<&Path> = files.iter().map(|(p, _)| *p).collect();
        crate::files::check_destinations(&outputs, &[], inputs)?;
        for (path, text) in &files {
            crate::files::write_text(path, inputs, text)?;
        }
        Ok(outputs.into_iter().map(Path::to_path_buf).collect())
    }

    /// What `export avl -o FILE.avl [--mass FILE.mass]` prints once it has written them.
    pub fn text_written_to(&self, avl_path: &Path, mass_path: Option<&Path>) -> String {
        match mass_path {
            Some(mass) => format!(
                "Exported {} to AVL: {} and {}\n",
                self.geometry.name,
                avl_path.display(),
                mass.display()
            ),
            None => format!(
                "Exported {} to AVL: {}\n",
                self.geometry.name,
                avl_path.display()
            ),
        }
    }
}

/// `export avl` has no `--json` and prints only what it wrote, so: `text()` says what would be
/// written, the files of [`ExportAvlOutcome::files`] with their sizes in bytes (the CLI's own
/// line is [`ExportAvlOutcome::text_written_to`]); `json()` is `{"geometry": NAME, "avl":
/// TEXT, "mass": TEXT or null}`, the files' contents.
impl CommandOutput for ExportAvlOutcome {
    fn json(&self) -> Result<serde_json::Value> {
        json_value(&serde_json::json!({
            "geometry": self.geometry.name,
            "avl": self.avl,
            "mass": self.mass,
        }))
    }

    fn text(&self) -> String {
        let files: Vec<String> = self
            .files()
            .iter()
            .map(|(name, text)| format!("{name} ({} bytes)", text.len()))
            .collect();
        format!(
            "Exports {} to AVL: {}\n",
            self.geometry.name,
            files.join(" and ")
        )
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

/// Runs `dynstab export avl`: the `.avl` text, and the mass file's when the request gives a
/// mass or an inertia (all four of mass, Ixx, Iyy, Izz then, or an error saying so).
pub fn run(request: &ExportAvlRequest) -> Result<ExportAvlOutcome> {
    let geometry = crate::io::load_geometry(&request.geometry)?;
    let avl = avl::avl_text(&geometry)
        .context_with(|| format!("exporting {} to AVL", request.geometry))?;
    let mut outcome = ExportAvlOutcome {
        geometry,
        avl,
        mass: None,
    };
    if !request.mass_options.is_empty() {
        outcome.mass = Some(outcome.mass_text(request)?);
    }
    Ok(outcome)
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

    #[test]
    fn the_outcome_holds_both_files_and_writes_them() {
        let request: ExportAvlRequest =
            parse_request(r#"{"geometry": "uav", "mass_kg": 12, "ixx": 1, "iyy": 2, "izz": 3}"#)
                .unwrap();
        let outcome = run(&request).unwrap();
        let mass = outcome.mass.clone().unwrap();
        assert_eq!(mass, outcome.mass_text(&request).unwrap());
        let json = outcome.json().unwrap();
        assert_eq!(json["avl"], outcome.avl.as_str());
        assert_eq!(json["mass"], mass.as_str());
        let text = outcome.text();
        assert!(
            text.contains(&format!(".avl ({} bytes) and ", outcome.avl.len()))
                && text.contains(&format!(".mass ({} bytes)", mass.len())),
            "{text}"
        );
        let dir = tempfile::tempdir().unwrap();
        let (a, m) = (dir.path().join("g.avl"), dir.path().join("g.mass"));
        outcome.write(&a, Some(&m), &[]).unwrap();
        assert_eq!(std::fs::read_to_string(&a).unwrap(), outcome.avl);
        assert_eq!(std::fs::read_to_string(&m).unwrap(), mass);
        // Without a mass: one file, and a mass path is refused.
        let bare = run(&ExportAvlRequest {
            geometry: "uav".into(),
            ..ExportAvlRequest::default()
        })
        .unwrap();
        assert_eq!(bare.files().len(), 1);
        assert_eq!(bare.json().unwrap()["mass"], serde_json::Value::Null);
        assert!(bare.write(&a, Some(&m), &[]).is_err());
    }
}
