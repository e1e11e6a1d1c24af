//! `dynstab export jsbsim`: a complete JSBSim model of an aircraft in English units (aircraft
//! file, initial condition at dynstab's trim, a 3-2-1-1 script; docs/interop.md).

use serde::{Deserialize, Serialize};

use super::input::{AircraftInput, LoadedAircraft};
use crate::error::{Result, ResultExt};
use crate::io::jsbsim::{self, JsbsimModel, ScriptOptions, ScriptSurface};

/// The options of `dynstab export jsbsim` (the folder the model is written to is the caller's:
/// [`JsbsimModel::write`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ExportJsbsimRequest {
    /// The aircraft and its condition.
    #[serde(flatten)]
    pub aircraft: AircraftInput,
    /// Surface the script's 3-2-1-1 moves: elevator, aileron or rudder.
    pub surface: String,
    /// 3-2-1-1 amplitude, degrees (dynstab's sign convention).
    pub amplitude: f64,
    /// 3-2-1-1 unit time, s.
    pub unit: f64,
    /// 3-2-1-1 start time, s.
    pub start: f64,
    /// End of the script's run, s.
    pub duration: f64,
    /// JSBSim time step, s.
    pub dt: f64,
}

impl Default for ExportJsbsimRequest {
    fn default() -> Self {
        ExportJsbsimRequest {
            aircraft: AircraftInput::default(),
            surface: "elevator".into(),
            amplitude: 2.0,
            unit: 1.0,
            start: 1.0,
            duration: 20.0,
            dt: 0.0025,
        }
    }
}

/// The JSBSim model and the aircraft it is of.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportJsbsimOutcome {
    /// The aircraft as exported (its notes say how a geometry was built).
    pub loaded: LoadedAircraft,
    /// The three files as text, and the trim they start from.
    pub model: JsbsimModel,
}

/// Runs `dynstab export jsbsim`.
pub fn run(request: &ExportJsbsimRequest) -> Result<ExportJsbsimOutcome> {
    let loaded = request.aircraft.load()?;
    let script = ScriptOptions {
        surface: ScriptSurface::parse(&request.surface)?,
        amplitude: request.amplitude.to_radians(),
        unit: request.unit,
        start: request.start,
        duration: request.duration,
        dt: request.dt,
    };
    let aircraft = &loaded.aircraft;
    let model = jsbsim::export(aircraft, &script)
        .context_with(|| format!("exporting {} to JSBSim", aircraft.name))?;
    Ok(ExportJsbsimOutcome { loaded, model })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::parse_request;

    #[test]
    fn a_request_from_json_exports_the_navion_with_its_script() {
        let request: ExportJsbsimRequest =
            parse_request(r#"{"aircraft": "navion", "surface": "rudder", "amplitude": 3}"#)
                .unwrap();
        let outcome = run(&request).unwrap();
        let m = &outcome.model;
        assert_eq!(m.name, "navion");
        assert!(m.script_xml.contains("rudder"), "{}", m.script_xml);
        // Trimmed level at the aircraft's reference speed.
        let v = m.trim.speed;
        assert!(
            (v - outcome.loaded.aircraft.condition.speed).abs() < 1e-9,
            "{v}"
        );
        let bad = ExportJsbsimRequest {
            surface: "flap".into(),
            ..request
        };
        assert!(
            run(&bad)
                .unwrap_err()
                .to_string()
                .contains("unknown surface 'flap'")
        );
    }
}
