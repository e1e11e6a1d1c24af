//! `dynstab export state-space`: the longitudinal and lateral state-space models (A, B, C, D
//! with names and units) about the level trim, as JSON, CSV or a MATLAB/Octave script.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::input::{AircraftInput, LoadedAircraft};
use super::{CommandOutput, json_value};
use crate::error::{Result, ResultExt};
use crate::io::state_space::{self, StateSpaceExport, StateSpaceFormat};
use crate::linear::linearize;
use crate::trim::TrimTarget;

/// The options of `dynstab export state-space`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct StateSpaceRequest {
    /// The aircraft and its condition.
    #[serde(flatten)]
    pub aircraft: AircraftInput,
    /// `json`, `csv` or `m` (MATLAB/Octave script).
    pub format: String,
}

impl Default for StateSpaceRequest {
    fn default() -> Self {
        StateSpaceRequest {
            aircraft: AircraftInput::default(),
            format: "json".into(),
        }
    }
}

/// The state-space models and the aircraft they are of.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpaceOutcome {
    /// The aircraft as linearized.
    pub loaded: LoadedAircraft,
    /// The document: both models, their names, units and trim.
    pub document: StateSpaceExport,
    /// The document rendered in the requested format.
    pub text: String,
}

impl StateSpaceOutcome {
    /// Writes [`StateSpaceOutcome::text`] to `path`, atomically and never over one of
    /// `inputs`.
    pub fn write(&self, path: &Path, inputs: &[&Path]) -> Result<()> {
        crate::files::write_text(path, inputs, &self.text)
    }
}

/// `text()` is the document in the requested format, what `export state-space` prints
/// without `-o` (with `-o` it writes that text and prints a `wrote` line); `json()` the
/// document itself (both models, names, units and trim: the content of the JSON format,
/// whatever the requested format); the notes are the aircraft's.
impl CommandOutput for StateSpaceOutcome {
    fn json(&self) -> Result<serde_json::Value> {
        json_value(&self.document)
    }

    fn text(&self) -> String {
        self.text.clone()
    }

    fn notes(&self) -> Vec<String> {
        self.loaded.notes.clone()
    }
}

/// Runs `dynstab export state-space`.
pub fn run(request: &StateSpaceRequest) -> Result<StateSpaceOutcome> {
    let format = StateSpaceFormat::parse(&request.format)?;
    let loaded = request.aircraft.load()?;
    let aircraft = &loaded.aircraft;
    let lin = linearize(aircraft, &TrimTarget::level(aircraft))
        .context_with(|| format!("linearizing {}", aircraft.name))?;
    let document = state_space::state_space_export(aircraft, &lin);
    let text = state_space::render(&document, format)?;
    Ok(StateSpaceOutcome {
        loaded,
        document,
        text,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::parse_request;

    #[test]
    fn a_request_from_json_gives_the_models_in_the_format_asked() {
        let request: StateSpaceRequest =
            parse_request(r#"{"aircraft": "navion", "format": "m"}"#).unwrap();
        let outcome = run(&request).unwrap();
        let lon = &outcome.document.longitudinal;
        assert_eq!(lon.a.nrows(), lon.states.len());
        // The Navion's longitudinal model is stable: every eigenvalue of A in the left half
        // (short period and phugoid; any extra state, such as the altitude, at 0 or below).
        assert!(
            lon.a.complex_eigenvalues().iter().all(|l| l.re <= 1e-9),
            "{}",
            lon.a
        );
        assert!(
            lon.a
                .complex_eigenvalues()
                .iter()
                .filter(|l| l.re < -1e-6)
                .count()
                >= 4
        );
        assert!(
            outcome.text.contains("longitudinal.A = ["),
            "{}",
            outcome.text
        );
        let bad = StateSpaceRequest {
            format: "yaml".into(),
            ..request
        };
        assert!(run(&bad).unwrap_err().to_string().contains("'yaml'"));
    }

    #[test]
    fn the_json_is_the_json_format_and_the_text_the_format_asked() {
        let request: StateSpaceRequest = parse_request(r#"{"aircraft": "navion"}"#).unwrap();
        let outcome = run(&request).unwrap();
        let parsed: serde_json::Value = serde_json::from_str(&outcome.text).unwrap();
        assert_eq!(outcome.json().unwrap(), parsed);
        assert_eq!(outcome.text(), outcome.text);
        let csv = run(&StateSpaceRequest {
            format: "csv".into(),
            ..request
        })
        .unwrap();
        assert_eq!(csv.json().unwrap(), parsed);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("ss.csv");
        csv.write(&path, &[]).unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), csv.text);
    }
}
