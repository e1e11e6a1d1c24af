//! `dynstab design-input`: orthogonal phase-optimised multisine inputs for flight-test
//! identification ([`crate::identify::multisine`]; docs/design-input.md), written as the CSV
//! `simulate --inputs-csv` flies.

use std::fmt::Write as _;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::{CommandOutput, json_value};
use crate::dynamics::Channel;
use crate::error::{Error, Result};
use crate::identify::multisine::{self, MultisineDesign};

/// Default sample interval of the written CSV, s.
pub const DEFAULT_DT: f64 = 0.02;

/// The options of `dynstab design-input`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct DesignInputRequest {
    /// The controls, each once: `elevator`, `aileron`, `rudder`.
    pub controls: Vec<String>,
    /// The band, `[f_lo, f_hi]` Hz (0 ≤ f_lo < f_hi).
    pub band: Vec<f64>,
    /// The period T, s (the fundamental 1/T sets the frequency resolution).
    pub period: f64,
    /// Peak deflection of each control, degrees (one per control, in order).
    pub amplitude: Vec<f64>,
    /// Sample interval of the CSV, s (default 0.02; it must divide the period).
    pub dt: Option<f64>,
    /// Periods written one after the other (default 1).
    pub periods: Option<usize>,
    /// The CSV to write (`t`, `elevator_deg`, … in degrees; the `simulate --inputs-csv`
    /// format).
    pub output: Option<PathBuf>,
}

/// A design and its samples.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignInputOutcome {
    /// The design (SI, rad).
    pub design: MultisineDesign,
    /// Sample interval, s.
    pub dt: f64,
    /// Periods sampled.
    pub periods: usize,
    /// The sample times, s.
    pub times: Vec<f64>,
    /// One column per control, rad.
    pub values: Vec<Vec<f64>>,
    /// The CSV text (what `output` holds when given).
    pub csv: String,
    /// The file written, if any.
    pub written: Option<PathBuf>,
}

/// One control of the `--json` document (degrees where the flag takes degrees).
#[derive(Debug, Clone, PartialEq, Serialize)]
struct ControlDocument<'a> {
    control: &'static str,
    harmonics: &'a [usize],
    frequencies_hz: &'a [f64],
    amplitude_per_harmonic_deg: f64,
    phases_rad: &'a [f64],
    relative_peak_factor: f64,
    peak_deg: f64,
    rms_deg: f64,
}

/// The `--json` document.
#[derive(Debug, Clone, PartialEq, Serialize)]
struct DesignDocument<'a> {
    period_s: f64,
    fundamental_hz: f64,
    band_hz: [f64; 2],
    dt_s: f64,
    periods: usize,
    samples: usize,
    duration_s: f64,
    controls: Vec<ControlDocument<'a>>,
    output: Option<String>,
}

impl CommandOutput for DesignInputOutcome {
    fn json(&self) -> Result<serde_json::Value> {
        let d = &self.design;
        json_value(&DesignDocument {
            period_s: d.period,
            fundamental_hz: 1.0 / d.period,
            band_hz: d.band_hz,
            dt_s: self.dt,
            periods: self.periods,
            samples: self.times.len(),
            duration_s: self.times.last().copied().unwrap_or(0.0),
            controls: d
                .controls
                .iter()
                .map(|c| ControlDocument {
                    control: c.control.name(),
                    harmonics: &c.harmonics,
                    frequencies_hz: &c.frequencies_hz,
                    amplitude_per_harmonic_deg: c
                        .amplitudes
                        .first()
                        .copied()
                        .unwrap_or(0.0)
                        .to_degrees(),
                    phases_rad: &c.phases,
                    relative_peak_factor: c.relative_peak_factor,
                    peak_deg: c.peak.to_degrees(),
                    rms_deg: c.rms.to_degrees(),
                })
                .collect(),
            output: self.written.as_ref().map(|p| p.display().to_string()),
        })
    }

    /// One row per control: its harmonics in Hz, RPF, peak and rms in degrees.
    fn text(&self) -> String {
        let d = &self.design;
        let mut s = String::new();
        // Writing to a String cannot fail: the `let _ =` drop an always-Ok result.
        let _ = writeln!(
            s,
            "Orthogonal multisines: period {} s (f0 = {:.6} Hz), band {}–{} Hz, {} period(s) at \
             dt = {} s, {} samples{}",
            d.period,
            1.0 / d.period,
            d.band_hz[0],
            d.band_hz[1],
            self.periods,
            self.dt,
            self.times.len(),
            self.written
                .as_ref()
                .map_or(String::new(), |p| format!(", CSV {}", p.display()))
        );
        let _ = writeln!(
            s,
            "{:<9} {:>4} {:>7} {:>10} {:>10}  harmonics (Hz)",
            "control", "n", "RPF", "peak (deg)", "rms (deg)"
        );
        for c in &d.controls {
            let hz: Vec<String> = c.frequencies_hz.iter().map(|f| format!("{f:.4}")).collect();
            let _ = writeln!(
                s,
                "{:<9} {:>4} {:>7.4} {:>10.4} {:>10.4}  {}",
                c.control.name(),
                c.harmonics.len(),
                c.relative_peak_factor,
                c.peak.to_degrees(),
                c.rms.to_degrees(),
                hz.join(" ")
            );
        }
        s
    }

    fn notes(&self) -> Vec<String> {
        vec![
            "the deflections are about trim: simulate --inputs-csv adds them to the trim's \
             controls; fly at least one whole period (--duration) for orthogonal excitation"
                .into(),
        ]
    }
}

/// Runs `dynstab design-input`: the design, its samples and CSV, written to `output` if given
/// (atomically, never over a file the run read).
pub fn run(request: &DesignInputRequest) -> Result<DesignInputOutcome> {
    let controls = parse_controls(&request.controls)?;
    let [lo, hi] = match request.band.as_slice() {
        [lo, hi] => [*lo, *hi],
        other => {
            return Err(Error::Request(format!(
                "--band takes two frequencies F_LO,F_HI in Hz, got {} value(s)",
                other.len()
            )));
        }
    };
    if request.amplitude.len() != controls.len() {
        return Err(Error::Request(format!(
            "{} amplitudes for {} controls: give one --amplitude (degrees) per control",
            request.amplitude.len(),
            controls.len()
        )));
    }
    let amplitudes: Vec<f64> = request.amplitude.iter().map(|a| a.to_radians()).collect();
    let design = multisine::design(&controls, [lo, hi], request.period, &amplitudes)?;
    let dt = request.dt.unwrap_or(DEFAULT_DT);
    let periods = request.periods.unwrap_or(1);
    let (times, values) = design.sample(dt, periods)?;
    let csv = crate::io::multisine_csv::to_csv(&times, &controls, &values);
    let written = match &request.output {
        Some(path) => {
            crate::files::write_text(path, &[], &csv)?;
            Some(path.clone())
        }
        None => None,
    };
    Ok(DesignInputOutcome {
        design,
        dt,
        periods,
        times,
        values,
        csv,
        written,
    })
}

/// The controls by name (any case); an unknown name is an error naming it.
fn parse_controls(names: &[String]) -> Result<Vec<Channel>> {
    if names.is_empty() {
        return Err(Error::Request(
            "design-input needs --controls (one or more of elevator, aileron, rudder)".into(),
        ));
    }
    names
        .iter()
        .map(|n| match n.trim().to_ascii_lowercase().as_str() {
            "elevator" => Ok(Channel::Elevator),
            "aileron" => Ok(Channel::Aileron),
            "rudder" => Ok(Channel::Rudder),
            _ => Err(Error::Request(format!(
                "--controls: unknown control '{n}' (expected elevator, aileron or rudder)"
            ))),
        })
        .collect()
}
