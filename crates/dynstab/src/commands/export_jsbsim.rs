//! `dynstab export jsbsim`: a complete JSBSim model of an aircraft in English units (aircraft
//! file, initial condition at dynstab's trim, a 3-2-1-1 script; docs/interop.md).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::input::{AircraftInput, LoadedAircraft};
use super::{CommandOutput, json_value};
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

impl ExportJsbsimOutcome {
    /// The three files in memory, in the order written: each path relative to the JSBSim root
    /// folder (`aircraft/NAME/NAME.xml`, `aircraft/NAME/trim.xml`, `scripts/NAME-3211.xml`)
    /// and its text.
    pub fn files(&self) -> Vec<(PathBuf, &str)> {
        let m = &self.model;
        m.relative_paths()
            .into_iter()
            .zip([
                m.aircraft_xml.as_str(),
                m.initial_condition_xml.as_str(),
                m.script_xml.as_str(),
            ])
            .collect()
    }

    /// Writes the three files under the JSBSim root folder `root` (created if absent), all
    /// or none, never over one of `inputs` ([`JsbsimModel::write`]); returns the paths
    /// written.
    pub fn write(&self, root: &Path, inputs: &[&Path]) -> Result<Vec<PathBuf>> {
        self.model.write(root, inputs)
    }

    /// What `export jsbsim -o ROOT` prints once it has written the model under `root`: the
    /// files, the trim and the command that runs the script.
    pub fn text_written_to(&self, root: &Path) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "Exported {} to JSBSim (English units) in {}:",
            self.loaded.aircraft.name,
            root.display()
        );
        for (path, _) in self.files() {
            let _ = writeln!(out, "  {}", root.join(path).display());
        }
        self.trim_and_run_lines(&mut out, &root.display().to_string());
        out
    }

    fn trim_and_run_lines(&self, out: &mut String, root: &str) {
        let t = &self.model.trim;
        let _ = writeln!(
            out,
            "  trim: V {:.4} m/s, alpha {:.4} deg, elevator {:.4} deg, thrust {:.1} N",
            t.speed,
            t.alpha.to_degrees(),
            t.elevator.to_degrees(),
            t.thrust
        );
        let _ = writeln!(
            out,
            "  run: jsbsim --root={root} scripts/{}-3211.xml",
            self.model.name
        );
    }
}

/// `export jsbsim` has no `--json` and prints only what it wrote, so: `text()` is what would
/// be written, the files relative to the JSBSim root folder with their sizes in bytes, then
/// the trim and the command that runs the script (`ROOT` standing for the folder; the CLI's
/// own lines are [`ExportJsbsimOutcome::text_written_to`]); `json()` is a small document of
/// the outcome: `{"aircraft", "model", "files": [{"path", "bytes"}], "trim": {"speed_m_s",
/// "alpha_deg", "elevator_deg", "thrust_N"}, "warnings"}` (paths relative to the root, `/`
/// separated). The notes are the aircraft's; the warnings the script's.
impl CommandOutput for ExportJsbsimOutcome {
    fn json(&self) -> Result<serde_json::Value> {
        let t = &self.model.trim;
        let files: Vec<serde_json::Value> = self
            .files()
            .iter()
            .map(|(path, text)| serde_json::json!({"path": slash_path(path), "bytes": text.len()}))
            .collect();
        json_value(&serde_json::json!({
            "aircraft": self.loaded.aircraft.name,
            "model": self.model.name,
            "files": files,
            "trim": {
                "speed_m_s": t.speed,
                "alpha_deg": t.alpha.to_degrees(),
                "elevator_deg": t.elevator.to_degrees(),
                "thrust_N": t.thrust,
            },
            "warnings": self.warnings.as_slice(),
        }))
    }

    fn text(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "Exports {} to JSBSim (English units), under a root folder ROOT:",
            self.loaded.aircraft.name
        );
        for (path, text) in self.files() {
            let _ = writeln!(out, "  {} ({} bytes)", slash_path(&path), text.len());
        }
        self.trim_and_run_lines(&mut out, "ROOT");
        out
    }

    fn notes(&self) -> Vec<String> {
        self.loaded.notes.clone()
    }

    fn warnings(&self) -> Vec<String> {
        self.warnings.as_slice().to_vec()
    }
}

/// A relative path with `/` between its parts on every platform (for a document).
fn slash_path(path: &Path) -> String {
    path.iter()
        .map(|p| p.to_string_lossy())
        .collect::<Vec<_>>()
        .join("/")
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

    #[test]
    fn the_outcome_describes_the_files_it_writes() {
        let request: ExportJsbsimRequest = parse_request(r#"{"aircraft": "navion"}"#).unwrap();
        let outcome = run(&request).unwrap();
        let json = outcome.json().unwrap();
        let text = outcome.text();
        assert_eq!(json["model"], "navion");
        let files = json["files"].as_array().unwrap();
        assert_eq!(files.len(), 3);
        assert_eq!(files[1]["path"], "aircraft/navion/trim.xml");
        assert_eq!(files[2]["bytes"], outcome.model.script_xml.len());
        assert!(
            text.contains(&format!(
                "  scripts/navion-3211.xml ({} bytes)\n",
                outcome.model.script_xml.len()
            )),
            "{text}"
        );
        let speed = json["trim"]["speed_m_s"].as_f64().unwrap();
        assert!(text.contains(&format!("trim: V {speed:.4} m/s")), "{text}");
        // Written, the files are the outcome's texts and the lines name them under the root.
        let dir = tempfile::tempdir().unwrap();
        let written = outcome.write(dir.path(), &[]).unwrap();
        for (path, (_, text)) in written.iter().zip(outcome.files()) {
            assert_eq!(std::fs::read_to_string(path).unwrap(), text);
        }
        let lines = outcome.text_written_to(dir.path());
        assert!(
            lines.contains(&format!("  {}\n", written[0].display())),
            "{lines}"
        );
    }
}
