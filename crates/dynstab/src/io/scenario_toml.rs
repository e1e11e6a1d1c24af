//! The scenario TOML file (docs/simulate.md): run settings and inputs, all optional.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::{inputs_csv, toml_error};
use crate::dynamics::{Channel, ControlSchedule, InputSignal, Shape};
use crate::error::{Error, Result};

/// The scenario TOML file: run settings and inputs, all optional.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// End time, s.
    pub duration: Option<f64>,
    /// Output interval, s.
    pub dt: Option<f64>,
    /// `rk4` or `dopri5`.
    pub integrator: Option<String>,
    /// `full`, `longitudinal` or `lateral`.
    pub dof: Option<String>,
    /// `euler` or `quaternion`.
    pub attitude: Option<String>,
    /// Start from trim.
    pub trim: Option<bool>,
    /// Shaped inputs.
    #[serde(default)]
    pub input: Vec<ScenarioInput>,
    /// CSV time series of deflections (path relative to the scenario file).
    pub inputs_csv: Option<PathBuf>,
    /// Wind specifications (the grammar of docs/disturbances.md, e.g. `steady:0,5,0`; read with
    /// [`super::wind_spec::parse_wind`]).
    #[serde(default)]
    pub wind: Vec<String>,
    /// Where the file came from (path or description), for error messages; not a key.
    #[serde(skip)]
    pub source: String,
}

/// One `[[input]]` of a scenario file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioInput {
    /// `elevator`, `aileron`, `rudder` or `throttle`.
    pub surface: String,
    /// `step`, `pulse`, `doublet`, `3211` or `multisine`.
    pub shape: String,
    /// Degrees (newtons for throttle).
    pub amplitude: f64,
    /// Time unit, s (default 1).
    pub unit: Option<f64>,
    /// Start time, s (default 0).
    pub start: Option<f64>,
    /// Harmonics of a multisine (default 5).
    pub harmonics: Option<usize>,
}

impl ScenarioFile {
    /// Reads a scenario file.
    pub fn load(path: &Path) -> Result<ScenarioFile> {
        let text = crate::files::read_input_text(path)?;
        ScenarioFile::parse(&text, &path.display().to_string())
    }

    /// Parses scenario TOML text; `source` names it in messages.
    pub fn parse(text: &str, source: &str) -> Result<ScenarioFile> {
        let mut file: ScenarioFile =
            toml::from_str(text).map_err(|e| toml_error(text, source, &e))?;
        file.source = source.to_string();
        Ok(file)
    }

    /// The inputs it lists (CSV paths resolved against `base_dir`).
    pub fn schedule(&self, base_dir: &Path) -> Result<ControlSchedule> {
        let mut schedule = ControlSchedule::default();
        for (k, i) in self.input.iter().enumerate() {
            schedule.signals.push(self.signal(k, i)?);
        }
        if let Some(csv) = &self.inputs_csv {
            schedule.tables = inputs_csv::read(&base_dir.join(csv))?;
        }
        Ok(schedule)
    }

    /// The signal of the `k`-th (0-based) `[[input]]`; errors name the file and the field.
    fn signal(&self, k: usize, i: &ScenarioInput) -> Result<InputSignal> {
        let at = |key: &str, e: Error| {
            let message = match e {
                Error::InvalidInput(m) => m,
                other => other.to_string(),
            };
            let field = format!("input[{}].{key}", k + 1);
            Error::parse(&self.source, None, Some(&field), message)
        };
        let channel = Channel::parse(&i.surface).map_err(|e| at("surface", e))?;
        let mut shape = Shape::parse(&i.shape).map_err(|e| at("shape", e))?;
        if let (Shape::Multisine { harmonics }, Some(n)) = (&mut shape, i.harmonics) {
            if n == 0 {
                let e = Error::InvalidInput("multisine harmonics must be ≥ 1".into());
                return Err(at("harmonics", e));
            }
            *harmonics = n;
        }
        InputSignal::new(
            channel,
            shape,
            i.amplitude,
            i.unit.unwrap_or(1.0),
            i.start.unwrap_or(0.0),
        )
        .map_err(|e| at("amplitude, unit or start", e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_and_csv_become_a_schedule() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("in.csv"), "t,rudder_deg\n0,0\n1,3\n").unwrap();
        let text = "duration = 5.0\ninputs_csv = \"in.csv\"\n[[input]]\nsurface = \"elevator\"\nshape = \"doublet\"\namplitude = 2.0\n";
        let f = ScenarioFile::parse(text, "s.toml").unwrap();
        assert_eq!(f.duration, Some(5.0));
        let s = f.schedule(dir.path()).unwrap();
        assert_eq!(s.signals.len(), 1);
        // Degrees in the file, radians in the schedule.
        assert_eq!(s.signals[0].amplitude, 2f64.to_radians());
        assert_eq!(s.tables.len(), 1);
        assert_eq!(s.tables[0].values[1], 3f64.to_radians());
    }

    #[test]
    fn unknown_keys_name_file_line_and_field() {
        let msg = ScenarioFile::parse("duration = 5.0\nduraton = 3.0\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("s.toml") && msg.contains("line 2") && msg.contains("'duraton'"),
            "{msg}"
        );
        let text = "[[input]]\nsurface = \"elevator\"\nshape = \"step\"\namplitude = 1.0\n\
[[input]]\nsurface = \"flap\"\nshape = \"step\"\namplitude = 1.0\n";
        let msg = ScenarioFile::parse(text, "s.toml")
            .unwrap()
            .schedule(Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("s.toml")
                && msg.contains("'input[2].surface'")
                && msg.contains("unknown surface 'flap'"),
            "{msg}"
        );
    }
}
