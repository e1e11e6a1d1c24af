//! `dynstab export jsbsim`: a complete JSBSim model of an aircraft in English units (aircraft
//! file, initial condition at dynstab's trim, a 3-2-1-1 script; docs/interop.md).

use serde::{Deserialize, Serialize};

use super::input::{AircraftInput, LoadedAircraft};
use crate::error::{Error, Result, ResultExt};
use crate::io::jsbsim::{self, JsbsimModel, MAX_SCRIPT_STEPS, ScriptOptions, ScriptSurface};
use crate::validity::Warnings;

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
    /// What the script does not fly as asked (a 3-2-1-1 cut short by the end of the run).
    pub warnings: Warnings,
}

impl ExportJsbsimRequest {
    /// Refuses a script JSBSim would not fly as asked, naming the flag: the same rules as
    /// [`ScriptOptions::validate`] (which checks them again for any caller of the library).
    pub fn check_script(&self) -> Result<()> {
        let r = self;
        let bad = |what: String| Err(Error::Request(what));
        if !r.amplitude.is_finite() {
            return bad(format!("--amplitude must be finite, got {}", r.amplitude));
        }
        for (flag, v) in [
            ("--unit", r.unit),
            ("--duration", r.duration),
            ("--dt", r.dt),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(format!(
                    "{flag} must be a positive number of seconds, got {v}"
                ));
            }
        }
        if !(r.start.is_finite() && r.start >= 0.0) {
            return bad(format!(
                "--start must be a finite time of at least 0 s, got {}",
                r.start
            ));
        }
        if r.start >= r.duration {
            return bad(format!(
                "--start {} s is at or after --duration {} s: the script would end before its \
                 3-2-1-1 begins",
                r.start, r.duration
            ));
        }
        if r.dt > r.duration {
            return bad(format!(
                "--dt {} s is longer than --duration {} s",
                r.dt, r.duration
            ));
        }
        if r.dt > r.unit {
            return bad(format!(
                "--dt {} s is longer than the 3-2-1-1's --unit {} s: its one-unit pulses would \
                 fall between JSBSim's frames",
                r.dt, r.unit
            ));
        }
        let steps = r.duration / r.dt;
        if steps > MAX_SCRIPT_STEPS {
            return bad(format!(
                "--duration {} s at --dt {} s is {steps:.3e} JSBSim steps, more than the {:.0e} \
                 an exported script may ask for: raise --dt or shorten --duration",
                r.duration, r.dt, MAX_SCRIPT_STEPS
            ));
        }
        Ok(())
    }
}

/// Runs `dynstab export jsbsim`.
pub fn run(request: &ExportJsbsimRequest) -> Result<ExportJsbsimOutcome> {
    request.check_script()?;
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
    let mut warnings = Warnings::new();
    if let Some(w) = script.cut_short() {
        warnings.push(format!("--start/--unit/--duration: {w}"));
    }
    Ok(ExportJsbsimOutcome {
        loaded,
        model,
        warnings,
    })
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
