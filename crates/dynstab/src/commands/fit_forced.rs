//! `dynstab fit forced`: in-phase and out-of-phase derivatives from a forced simple-harmonic
//! oscillation record (Bottigliero et al. 2025), read from dynstab's CSV or another program's
//! output (SU2, Fluent, VSPAERO, any table with a column map; docs/estimation.md,
//! docs/interop.md).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::CommandOutput;

use super::input::AircraftInput;
use super::record::RecordSource;
use crate::aero::{BETADOT_NAMES, DERIVATIVE_NAMES, DerivativeUncertainty};
use crate::aircraft::Aircraft;
use crate::error::{Error, Result};
use crate::estimate::AngleUnit;
use crate::estimate::forced::{
    self, Axis, CycleSelection, ForcedFit, ForcedOptions, ForcedRecord, PrescribedMotion,
    ReferenceFlow,
};
use crate::io::cfd_record::{
    ForcedInput, RecordFormat, RecordOptions, forced_input_from_table, read_forced_input,
};
use crate::io::column_map::{ColumnMapping, ColumnSpec};
use crate::io::su2::Dimension;

/// The format of a record (`--format`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RecordFormatChoice {
    /// Detected from the content and the extension.
    #[default]
    Auto,
    /// dynstab's CSV (or any CSV with a column map).
    Csv,
    /// A whitespace-separated table with a header line.
    Table,
    /// SU2 `history.csv`.
    Su2,
    /// ANSYS Fluent report file.
    Fluent,
    /// VSPAERO unsteady `.history`.
    Vspaero,
}

impl RecordFormatChoice {
    /// The format to read, `None` to detect it.
    pub fn format(self) -> Option<RecordFormat> {
        match self {
            RecordFormatChoice::Auto => None,
            RecordFormatChoice::Csv => Some(RecordFormat::Csv),
            RecordFormatChoice::Table => Some(RecordFormat::Whitespace),
            RecordFormatChoice::Su2 => Some(RecordFormat::Su2),
            RecordFormatChoice::Fluent => Some(RecordFormat::Fluent),
            RecordFormatChoice::Vspaero => Some(RecordFormat::VspaeroHistory),
        }
    }
}

/// The options of `dynstab fit forced`.
///
/// The record `data` is a file's path or, from the library and the Python package, its
/// columns in memory ([`RecordSource`]): in JSON `"data": "examples/data/forced-pitch.csv"`
/// or `"data": {"t": [...], "theta": [...], "Cm": [...]}`. Columns are read as a dynstab CSV
/// with those columns would be (the same names and values give the same fit); `column` maps
/// them as it maps a file's, and errors name them `record (columns)`. Only the CSV format
/// takes columns (`format` `auto` or `csv`, no `su2_config`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct FitForcedRequest {
    /// The record: dynstab CSV (`t` (s), the motion column `theta`/`phi`/`psi` (optional), any
    /// of CL, CD, CY, Cl, Cm, Cn, CX, CZ), an SU2 history.csv, a Fluent report .out, a VSPAERO
    /// unsteady .history, or any CSV/whitespace table with `column`; or the columns of a
    /// dynstab CSV in memory.
    pub data: RecordSource,
    /// Oscillation axis: pitch, roll or yaw (default: the SU2 configuration's motion).
    pub axis: Option<Axis>,
    /// Record format.
    pub format: RecordFormatChoice,
    /// Column map entries `TARGET=SOURCE` (`TARGET=-SOURCE` changes the sign), e.g.
    /// `time=t`, `Cm=CMy`. Targets: t, theta, phi, psi, CL, CD, CY, Cl, Cm, Cn, CX, CZ.
    pub column: Vec<String>,
    /// SU2 configuration of the run: the motion (RIGID_MOTION pitching, or a vertical plunge
    /// fitted as the induced angle of attack), TIME_STEP, REF_LENGTH and the free-stream speed.
    pub su2_config: Option<PathBuf>,
    /// SU2 run dimension, 2 or 3 (default: detected from the history).
    pub su2_dim: Option<u8>,
    /// Motion amplitude A, degrees, when the file has no motion column.
    pub amplitude: Option<f64>,
    /// Motion frequency f, Hz (prescribes the motion with `amplitude`, or fixes the frequency
    /// of a motion column).
    pub frequency: Option<f64>,
    /// Motion phase φ in θ = A sin(2πft + φ), degrees.
    pub phase: f64,
    /// Mean angle of attack α0, degrees: also derives Cl_beta, Cn_beta, ... (roll, yaw).
    pub alpha: Option<f64>,
    /// Complete cycles to fit: `last`, a number N (the last N) or `all`.
    pub cycles: String,
    /// Angle unit of the derivatives, `deg` or `rad` (rad with `speed` and a length:
    /// nondimensional rates).
    pub units: AngleUnit,
    /// Unit of the angle columns in the file, `deg` or `rad`.
    pub angles: AngleUnit,
    /// Free-stream speed V, m/s (reduced frequency; nondimensional rates with `units = rad`).
    pub speed: Option<f64>,
    /// Reference chord c, m (pitch).
    pub chord: Option<f64>,
    /// Reference span b, m (roll, yaw).
    pub span: Option<f64>,
    /// The base aircraft of `--write-aero` (a built-in name or an aircraft file): the file
    /// written is this aircraft with the fitted derivatives and their standard errors
    /// ([`fitted_aircraft`]). Unused by [`run`].
    pub aircraft: Option<String>,
}

impl Default for FitForcedRequest {
    fn default() -> Self {
        FitForcedRequest {
            data: RecordSource::default(),
            axis: None,
            format: RecordFormatChoice::Auto,
            column: Vec::new(),
            su2_config: None,
            su2_dim: None,
            amplitude: None,
            frequency: None,
            phase: 0.0,
            alpha: None,
            cycles: "last".into(),
            units: AngleUnit::Rad,
            angles: AngleUnit::Deg,
            speed: None,
            chord: None,
            span: None,
            aircraft: None,
        }
    }
}

impl FitForcedRequest {
    /// The files this run reads (an output must never replace one of them); a record given
    /// as columns is none. The base aircraft's file is one when given.
    pub fn files(&self) -> Vec<PathBuf> {
        let mut files: Vec<PathBuf> = self
            .data
            .path()
            .map(Path::to_path_buf)
            .into_iter()
            .collect();
        files.extend(self.su2_config.clone());
        files.extend(base_files(self.aircraft.as_deref()));
        files
    }
}

/// The file a base aircraft name reads (none for a built-in).
pub(crate) fn base_files(base: Option<&str>) -> Vec<PathBuf> {
    base.map(|b| AircraftInput::named(b).files())
        .unwrap_or_default()
}

/// The fit of a forced-oscillation record and what it was read from.
#[derive(Debug, Clone, PartialEq)]
pub struct FitForcedOutcome {
    /// The document (`fit forced --json`): the fit, its notes preceded by the input's and
    /// followed, for a foreign file or a column map, by one `column …` note per mapped column.
    pub document: ForcedFit,
    /// The record as read: its format, columns under dynstab's names, the column map and the
    /// SU2 setup.
    pub input: ForcedInput,
    /// The axis fitted.
    pub axis: Axis,
    /// Unit of the file's angle columns.
    pub angles: AngleUnit,
    /// The motion prescribed when the file has no motion column.
    pub prescribed: Option<PrescribedMotion>,
    /// How many `column …` notes end the document's notes.
    column_notes: usize,
}

impl FitForcedOutcome {
    /// The record fitted (for plots such as [`crate::report::figures::hysteresis_loops`]).
    pub fn record(&self) -> Result<ForcedRecord<'_>> {
        ForcedRecord::from_table(&self.input.table, self.axis, self.angles, self.prescribed)
    }

    /// Whether every column was found under dynstab's own name (no column map to echo).
    pub fn columns_are_identity(&self) -> bool {
        is_identity(&self.input)
    }

    /// The column map: where each of dynstab's columns came from.
    pub fn mapping(&self) -> &[ColumnMapping] {
        &self.input.mapping
    }

    /// The notes of the fit without the `column …` ones (the table output echoes the column
    /// map as a table of its own).
    pub fn notes_without_columns(&self) -> &[String] {
        let notes = &self.document.notes;
        &notes[..notes.len() - self.column_notes]
    }

    /// Hysteresis loops of every coefficient against the motion, the fitted ellipse drawn over.
    pub fn hysteresis_loops(&self) -> Result<crate::report::figure::Figure> {
        Ok(crate::report::figures::hysteresis_loops(
            &self.record()?,
            &self.document,
        ))
    }
}

impl CommandOutput for FitForcedOutcome {
    /// The document (`fit forced --json`).
    fn json(&self) -> Result<serde_json::Value> {
        super::json_value(&self.document)
    }

    /// The column map (unless it is the identity), then the fit's table and the per-cycle
    /// estimates.
    fn text(&self) -> String {
        let mut s = String::new();
        if !self.columns_are_identity() {
            let _ = writeln!(s, "columns (dynstab = file):");
            for m in self.mapping() {
                let _ = writeln!(s, "  {}", m.describe());
            }
            let _ = writeln!(s);
        }
        s.push_str(&table_text(&self.document));
        s
    }

    /// The notes of the fit without the `column …` ones, which the text shows as a table of
    /// its own.
    fn notes(&self) -> Vec<String> {
        self.notes_without_columns().to_vec()
    }
}

/// The table of a forced fit: the motion, one row per derivative, the per-cycle estimates.
fn table_text(fit: &ForcedFit) -> String {
    // Writing to a String cannot fail: the `let _ =` below drop an always-Ok result.
    let mut s = String::new();
    let _ = writeln!(
        s,
        "forced {} oscillation: f = {:.6} Hz, A = {:.4} deg, {} of {} complete cycles fitted",
        fit.axis.name(),
        fit.frequency_hz,
        fit.amplitude_deg,
        fit.cycles_used,
        fit.cycles_available
    );
    let _ = writeln!(s, "motion: {}", fit.motion);
    if let Some(a0) = fit.alpha0_deg {
        let _ = writeln!(s, "alpha0 = {a0} deg");
    }
    if let (Some(k), Some(def)) = (fit.reduced_frequency, &fit.reduced_frequency_length) {
        let _ = writeln!(s, "reduced frequency k = {k:.6} ({def})");
    }
    let _ = writeln!(
        s,
        "units: in-phase {}, out-of-phase {} (rate in {})",
        fit.units.in_phase, fit.units.out_of_phase, fit.units.rate
    );
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "{:<34} {:>14} {:>11} {:>14} {:>9} {:>9}",
        "derivative", "least squares", "std err", "Fourier", "R²", "harmonics"
    );
    for c in fit.coefficients.values() {
        // Harmonics without a fundamental (e.g. CD ∝ θ²) have no finite ratio.
        let harmonics = match c.higher_harmonic_ratio {
            Some(r) => format!("{:.3}%", 100.0 * r),
            None => "no fund.".to_string(),
        };
        let _ = writeln!(
            s,
            "{:<34} {:>14.6e} {:>11.3e} {:>14.6e} {:>9.6} {:>9}",
            c.in_phase_name,
            c.in_phase,
            c.stderr_in_phase,
            c.fourier_in_phase,
            c.r_squared,
            harmonics
        );
        let _ = writeln!(
            s,
            "{:<34} {:>14.6e} {:>11.3e} {:>14.6e}",
            c.out_of_phase_name, c.out_of_phase, c.stderr_out_of_phase, c.fourier_out_of_phase
        );
        for (name, d) in &c.derived {
            let _ = writeln!(
                s,
                "{:<34} {:>14.6e} {:>11.3e}   (from alpha0)",
                name, d.value, d.stderr
            );
        }
    }
    let _ = writeln!(s);
    let _ = writeln!(s, "per-cycle Fourier estimates (* = fitted):");
    for (name, c) in &fit.coefficients {
        let _ = write!(s, "{name:<4}");
        for pc in &c.per_cycle {
            let _ = write!(
                s,
                "  {}{}: {:.4e} / {:.4e}",
                pc.cycle,
                if pc.used { "*" } else { "" },
                pc.in_phase,
                pc.out_of_phase
            );
        }
        let _ = writeln!(s);
    }
    s
}

/// Whether every column was found under dynstab's own name.
fn is_identity(input: &ForcedInput) -> bool {
    input
        .mapping
        .iter()
        .all(|m| m.factor == 1.0 && m.reason == "exact name")
}

fn or_unknown(v: Option<f64>, unit: &str) -> String {
    v.map_or_else(|| "unknown".to_string(), |v| format!("{v}{unit}"))
}

/// How messages name a record given as columns: `record (columns)`.
const RECORD: &str = "record";

/// Reads the record in its format, with the column map and the SU2 configuration.
fn read_input(request: &FitForcedRequest) -> Result<ForcedInput> {
    let columns = request
        .column
        .iter()
        .map(|c| c.parse::<ColumnSpec>())
        .collect::<Result<Vec<_>>>()?;
    let su2_dimension = match request.su2_dim {
        None => None,
        Some(2) => Some(Dimension::Two),
        Some(3) => Some(Dimension::Three),
        Some(n) => {
            return Err(Error::Request(format!("--su2-dim must be 2 or 3, got {n}")));
        }
    };
    if request.data.is_missing() {
        return Err(Error::Request(
            "no record given: the forced-oscillation record to fit (data)".into(),
        ));
    }
    let opts = RecordOptions {
        format: request.format.format(),
        columns,
        su2_config: request.su2_config.clone(),
        su2_dimension,
        chord: request.chord,
        span: request.span,
    };
    match &request.data {
        RecordSource::Path(path) => read_forced_input(path, &opts),
        columns @ RecordSource::Columns(_) => {
            forced_input_from_table(columns.table(RECORD)?, &opts)
        }
    }
}

/// A `fit forced` request validated and its record read: everything [`run`] does before the
/// fit itself — the flags checked against each other and against the record, the record read
/// and mapped, the motion, the reference flow and the cycle selection set, and the record's
/// length, sampling and motion frequency checked ([`forced::check_record`]: a frequency with
/// fewer than [`forced::MIN_SAMPLES_PER_PERIOD`] samples per period is refused here). Cheap:
/// no per-cycle work (what a fuzz target of the request grammar calls).
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedFit {
    /// The record as read.
    pub input: ForcedInput,
    /// The axis fitted.
    pub axis: Axis,
    /// Unit of the file's angle columns.
    pub angles: AngleUnit,
    /// The motion prescribed when the file has no motion column.
    pub prescribed: Option<PrescribedMotion>,
    /// The fit's options.
    pub options: ForcedOptions,
    /// The record's sampling step, s.
    pub dt: f64,
}

impl PreparedFit {
    /// The record to fit (borrowing the table read).
    pub fn record(&self) -> Result<ForcedRecord<'_>> {
        ForcedRecord::from_table(&self.input.table, self.axis, self.angles, self.prescribed)
    }
}

/// Refuses a value of a flag that must be a positive finite number.
fn positive_flag(flag: &str, value: Option<f64>) -> Result<()> {
    match value {
        Some(v) if !(v.is_finite() && v > 0.0) => Err(Error::Request(format!(
            "{flag} must be a positive finite number, got {v}"
        ))),
        _ => Ok(()),
    }
}

/// Validates the request and reads its record: see [`PreparedFit`].
pub fn prepare(request: &FitForcedRequest) -> Result<PreparedFit> {
    let a = request;
    positive_flag("--amplitude", a.amplitude)?;
    positive_flag("--frequency", a.frequency)?;
    positive_flag("--speed", a.speed)?;
    positive_flag("--chord", a.chord)?;
    positive_flag("--span", a.span)?;
    if !a.phase.is_finite() {
        return Err(Error::Request(format!(
            "--phase must be a finite number of degrees, got {}",
            a.phase
        )));
    }
    if let Some(alpha) = a.alpha
        && !alpha.is_finite()
    {
        return Err(Error::Request(format!(
            "--alpha must be a finite number of degrees, got {alpha}"
        )));
    }
    let cycles = a.cycles.parse::<CycleSelection>()?;
    let input = read_input(a)?;
    if a.su2_dim.is_some() && input.format != RecordFormat::Su2 {
        return Err(Error::Request(format!(
            "--su2-dim is the dimension of an SU2 history, but {} reads as a {}: drop --su2-dim",
            a.data.describe(RECORD),
            input.format.name()
        )));
    }
    let su2_motion = input.su2.as_ref().map(|s| &s.motion);
    let axis = match (a.axis, su2_motion) {
        (None, None) => {
            return Err(Error::Request(
                "--axis is required (pitch, roll or yaw) unless --su2-config gives the motion"
                    .into(),
            ));
        }
        (None, Some(m)) => m.axis,
        (Some(_), Some(m)) if m.plunge.is_some() => {
            return Err(Error::Request(format!(
                "--axis contradicts the SU2 configuration, which plunges along SU2's {} axis \
                 (fitted as the induced angle of attack): drop --axis",
                m.su2_axis
            )));
        }
        (Some(axis), m) => {
            if let Some(m) = m.filter(|m| m.axis != axis) {
                return Err(Error::Request(format!(
                    "--axis {} contradicts the SU2 configuration, which oscillates about SU2's {} axis ({})",
                    axis.name(),
                    m.su2_axis,
                    m.axis.name()
                )));
            }
            axis
        }
    };
    // Without an SU2 history (whose moment columns both lengths rescale), the other axis's
    // reference length would be silently unused.
    if input.format != RecordFormat::Su2 {
        match (axis, a.chord, a.span) {
            (Axis::Roll | Axis::Yaw, Some(_), _) => {
                return Err(Error::Request(format!(
                    "--chord is the reference length of a pitch oscillation; --axis {} uses \
                     --span",
                    axis.name()
                )));
            }
            (Axis::Pitch, _, Some(_)) => {
                return Err(Error::Request(
                    "--span is the reference length of a roll or yaw oscillation; --axis pitch \
                     uses --chord"
                        .into(),
                ));
            }
            _ => {}
        }
    }
    let table = &input.table;
    let has_column = table.column(axis.angle_name()).is_some();
    let phase_given = a.phase != 0.0;
    let prescribed = match (a.amplitude, a.frequency, su2_motion) {
        (Some(_), _, Some(_)) | (_, Some(_), Some(_)) => {
            return Err(Error::Request(
                "the motion comes from --su2-config: drop --amplitude/--frequency".into(),
            ));
        }
        (None, None, Some(_)) if phase_given => {
            return Err(Error::Request(
                "the motion comes from --su2-config (its PITCHING_PHASE): drop --phase".into(),
            ));
        }
        // A plunge's induced Δα depends on V: a --speed overrides the configuration's.
        (None, None, Some(m)) => Some(m.prescribed(a.speed)?),
        (Some(_), _, None) if has_column => {
            return Err(Error::Request(format!(
                "--amplitude prescribes a motion, but the motion is read from the file's '{}' \
                 column: drop --amplitude{} (--frequency may fix the column's frequency)",
                axis.angle_name(),
                if phase_given { " and --phase" } else { "" }
            )));
        }
        (None, _, None) if has_column && phase_given => {
            return Err(Error::Request(format!(
                "--phase belongs to a prescribed motion, but the motion is read from the file's \
                 '{}' column: drop --phase",
                axis.angle_name()
            )));
        }
        (Some(amp), Some(f), None) => Some(PrescribedMotion {
            amplitude: amp.to_radians(),
            frequency_hz: f,
            phase: a.phase.to_radians(),
        }),
        (Some(_), None, None) => {
            return Err(Error::Request(
                "--amplitude needs --frequency to prescribe the motion".into(),
            ));
        }
        (None, Some(_), None) if !has_column => {
            return Err(Error::Request(format!(
                "the file has no '{}' column, so the motion needs --amplitude as well as --frequency",
                axis.angle_name()
            )));
        }
        _ => None,
    };
    let su2 = input.su2.as_ref();
    let length = match axis {
        Axis::Pitch => a.chord.or(su2.and_then(|s| s.ref_length)),
        Axis::Roll | Axis::Yaw => a.span,
    };
    let speed = a.speed.or(su2.and_then(|s| s.speed));
    let reference = match (speed, length) {
        (Some(speed), Some(length)) => Some(ReferenceFlow { speed, length }),
        (None, None) => None,
        (Some(_), None) if su2.is_some() && a.speed.is_none() => None,
        (None, Some(_)) if su2.is_some() && a.chord.is_none() => None,
        (Some(_), None) => {
            return Err(Error::Request(format!(
                "--speed needs the reference length for --axis {}: {}",
                axis.name(),
                if axis == Axis::Pitch {
                    "--chord"
                } else {
                    "--span"
                }
            )));
        }
        (None, Some(_)) => {
            return Err(Error::Request(
                "the reference length needs --speed as well".into(),
            ));
        }
    };
    let options = ForcedOptions {
        axis,
        alpha0: a.alpha.map(f64::to_radians),
        cycles,
        units: a.units,
        reference,
        frequency_hz: if has_column && su2_motion.is_none() {
            a.frequency
        } else {
            None
        },
    };
    let source = a.data.describe(RECORD);
    let dt = {
        let record = ForcedRecord::from_table(table, axis, a.angles, prescribed)?;
        let dt = forced::check_sampling(&record)?;
        // `check_record` checks the frequency too; first the check that names where it came
        // from.
        let origin = match (su2_motion, a.frequency) {
            (Some(m), _) if m.plunge.is_some() => Some("the SU2 configuration's PLUNGING_OMEGA"),
            (Some(_), _) => Some("the SU2 configuration's PITCHING_OMEGA"),
            (None, Some(_)) => Some("--frequency"),
            (None, None) => None,
        };
        let frequency = prescribed.map(|p| p.frequency_hz).or(options.frequency_hz);
        if let (Some(origin), Some(f)) = (origin, frequency) {
            forced::check_frequency(&source, origin, f, dt)?;
        }
        forced::check_record(&record, &options)?
    };
    Ok(PreparedFit {
        input,
        axis,
        angles: a.angles,
        prescribed,
        options,
        dt,
    })
}

/// Runs `dynstab fit forced`: [`prepare`], then the fit.
pub fn run(request: &FitForcedRequest) -> Result<FitForcedOutcome> {
    let a = request;
    let prepared = prepare(a)?;
    let su2_motion = prepared.input.su2.as_ref().map(|s| &s.motion);
    let mut fit = forced::fit_forced(&prepared.record()?, &prepared.options)?;
    if let Some(m) = su2_motion {
        m.name_fit(&mut fit);
    }
    crate::validity::require_finite(&format!("fit forced of {}", a.data.describe(RECORD)), &fit)?;
    let PreparedFit {
        input,
        axis,
        angles,
        prescribed,
        ..
    } = prepared;
    let su2 = input.su2.as_ref();
    // A plain dynstab CSV gets no input notes (its output stays as it always was).
    let plain = input.format == RecordFormat::Csv && is_identity(&input) && input.notes.is_empty();
    let mut input_notes = Vec::new();
    if !plain {
        input_notes.push(format!(
            "input: {} ({})",
            input.format.name(),
            a.data.describe(RECORD)
        ));
    }
    input_notes.extend(input.notes.iter().cloned());
    if let Some(s) = su2 {
        input_notes.push(format!(
            "SU2 MACH_NUMBER = {}, speed = {}, REF_LENGTH = {}, REF_AREA = {}",
            or_unknown(s.mach, ""),
            s.speed
                .map_or_else(|| "unknown".to_string(), |v| format!("{v:.3} m/s")),
            or_unknown(s.ref_length, " m"),
            or_unknown(s.ref_area, " m²")
        ));
    }
    fit.notes.splice(0..0, input_notes);
    let mut column_notes = 0;
    if !plain {
        fit.notes.extend(
            input
                .mapping
                .iter()
                .map(|m| format!("column {}", m.describe())),
        );
        column_notes = input.mapping.len();
    }
    Ok(FitForcedOutcome {
        document: fit,
        input,
        axis,
        angles,
        prescribed,
        column_notes,
    })
}

/// One fitted value written to an `[aero]` key by `fit … --write-aero`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FittedDerivative {
    /// The `[aero]` key written.
    pub key: String,
    /// The fit's name for it (e.g. `Cm_q+Cm_thetadot`).
    pub from: String,
    /// The value, in the key's unit (per rad; rates per unit nondimensional rate).
    pub value: f64,
    /// Its least-squares standard error, same unit (written to `[aero.uncertainty]`).
    pub stderr: f64,
}

/// A base aircraft with fitted derivatives written in (`fit … --write-aero`).
#[derive(Debug, Clone, PartialEq)]
pub struct FittedAircraft {
    /// The base aircraft with the fitted derivatives and their standard errors.
    pub aircraft: Aircraft,
    /// What was written, key by key.
    pub derivatives: Vec<FittedDerivative>,
    /// Keys set to 0 because the fitted combination went to another key (e.g. `Cm_alphadot`
    /// when `Cm_q` receives `Cm_q + Cm_alphadot`).
    pub zeroed: Vec<String>,
    /// What the user should know: what was left out and why, how the rates were scaled.
    pub notes: Vec<String>,
    /// The aircraft file: a header saying where its derivatives came from, then the TOML.
    pub toml: String,
}

/// Loads `base` (a built-in or an aircraft file, as every command loads one) for
/// `--write-aero`, refusing a model without `[aero]` derivative keys.
pub(crate) fn load_base(base: Option<&str>) -> Result<Aircraft> {
    let Some(base) = base else {
        return Err(Error::Request(
            "--write-aero needs --aircraft BASE (a built-in name or an aircraft file: the \
             aircraft whose other derivatives, mass and condition the file keeps)"
                .into(),
        ));
    };
    let aircraft = AircraftInput::named(base).load()?.aircraft;
    if aircraft.aero.linear().is_none() {
        return Err(Error::Request(format!(
            "--aircraft '{base}' has a {} aero model: --write-aero writes [aero] derivative \
             keys and their standard errors, which need the linear model",
            aircraft.aero.kind()
        )));
    }
    Ok(aircraft)
}

/// Whether `key` is a derivative of the linear model.
fn is_key(key: &str) -> bool {
    DERIVATIVE_NAMES.contains(&key) || BETADOT_NAMES.contains(&key)
}

/// Writes `fitted` into `base` (and `zeroed` to 0): their old standard errors and
/// correlations are dropped, the fitted standard errors set, with `source`; `what` is the
/// command for the header and errors. Refuses an empty `fitted`.
pub(crate) fn write_into_base(
    mut base: Aircraft,
    base_name: &str,
    what: &str,
    source: String,
    fitted: Vec<FittedDerivative>,
    zeroed: Vec<String>,
    notes: Vec<String>,
) -> Result<FittedAircraft> {
    if fitted.is_empty() {
        return Err(Error::Request(format!(
            "{what} --write-aero: none of the fitted coefficients maps to an [aero] derivative \
             (docs/estimation.md, \"Writing the aircraft file\")"
        )));
    }
    let Some(model) = base.aero.linear_mut() else {
        return Err(Error::Request(format!(
            "--aircraft '{base_name}' has no linear [aero] table to write into"
        )));
    };
    let keys: Vec<&str> = fitted
        .iter()
        .map(|f| f.key.as_str())
        .chain(zeroed.iter().map(String::as_str))
        .collect();
    for f in &fitted {
        // Every key was checked against the model's keys by `is_key`.
        if let Some(slot) = model.get_mut(&f.key) {
            *slot = f.value;
        }
    }
    for z in &zeroed {
        if let Some(slot) = model.get_mut(z) {
            *slot = 0.0;
        }
    }
    base.uncertainty = replaced_uncertainty(&base.uncertainty, &keys, &fitted, source);
    base.validate()?;
    let header = format!(
        "# Written by `dynstab {what} --write-aero` into '{base_name}': [aero] {} from the fit \
         (least-squares standard errors in [aero.uncertainty]){}; the rest from '{base_name}'.\n\
         # Per rad; rates per rad of qc/2V, pb/2V, rb/2V (docs/estimation.md).\n",
        fitted
            .iter()
            .map(|f| f.key.as_str())
            .collect::<Vec<_>>()
            .join(", "),
        if zeroed.is_empty() {
            String::new()
        } else {
            format!(
                ", {} set to 0 (combined into the fitted terms)",
                zeroed.join(", ")
            )
        }
    );
    let toml = format!("{header}{}", base.to_toml_string()?);
    Ok(FittedAircraft {
        aircraft: base,
        derivatives: fitted,
        zeroed,
        notes,
        toml,
    })
}

/// The base's uncertainty without any entry of `keys`, plus the fitted standard errors
/// (uncorrelated with each other and with the base's: one record's fits of different
/// coefficients share no regression, and the fit keeps no covariance of in-phase and
/// out-of-phase terms).
fn replaced_uncertainty(
    old: &DerivativeUncertainty,
    keys: &[&str],
    fitted: &[FittedDerivative],
    source: String,
) -> DerivativeUncertainty {
    let mut u = old.clone();
    u.standard_errors.retain(|k, _| !keys.contains(&k.as_str()));
    u.correlations
        .retain(|(a, b), _| !keys.contains(&a.as_str()) && !keys.contains(&b.as_str()));
    let others = !u.is_empty();
    for f in fitted {
        u.set(&f.key, f.stderr);
    }
    u.source = match (&old.source, others) {
        (Some(old), true) => Some(format!("{source}; the other derivatives: {old}")),
        _ => Some(source),
    };
    u
}

/// A fit (`fit forced`, `fit static`) with the base aircraft it was written into
/// (`--write-aero`): printed as the fit, then what was written to which key.
#[derive(Debug, Clone, PartialEq)]
pub struct WithAircraft<F> {
    /// The fit, printed as its command prints it.
    pub fit: F,
    /// The aircraft written.
    pub file: FittedAircraft,
}

/// `fit forced --write-aero`: the fit (as [`run`] makes it) and the base aircraft with the
/// fitted derivatives.
pub type ForcedAircraft = WithAircraft<FitForcedOutcome>;

impl<F: CommandOutput> CommandOutput for WithAircraft<F> {
    /// The fit's document (its command's `--json`).
    fn json(&self) -> Result<serde_json::Value> {
        self.fit.json()
    }

    /// The fit's table, then what was written to which key.
    fn text(&self) -> String {
        let mut s = self.fit.text();
        s.push_str(&written_text(&self.file));
        s
    }

    /// The fit's notes, then the file's.
    fn notes(&self) -> Vec<String> {
        let mut n = self.fit.notes();
        n.extend(self.file.notes.iter().cloned());
        n
    }
}

/// The table of what `--write-aero` wrote: key, value, standard error, the fit's name.
pub(crate) fn written_text(file: &FittedAircraft) -> String {
    // Writing to a String cannot fail: the `let _ =` below drop an always-Ok result.
    let mut s = String::new();
    let _ = writeln!(s, "\n[aero] written (per rad; rates nondimensional):");
    for f in &file.derivatives {
        let _ = writeln!(
            s,
            "{:<14} {:>14.6e} ± {:<11.3e} from {}",
            f.key, f.value, f.stderr, f.from
        );
    }
    for z in &file.zeroed {
        let _ = writeln!(s, "{z:<14} {:>14} (combined into the fitted terms)", "0");
    }
    s
}

/// Runs `fit forced --write-aero`: the fit in the file's units (per rad; rates
/// nondimensional, with the base aircraft's speed and reference length when the request
/// gives no reference flow), mapped to the base aircraft's `[aero]` keys
/// (docs/estimation.md, "Writing the aircraft file").
pub fn fitted_aircraft(request: &FitForcedRequest) -> Result<ForcedAircraft> {
    let base_name = request.aircraft.clone().unwrap_or_default();
    let base = load_base(request.aircraft.as_deref())?;
    if request.units != AngleUnit::Rad {
        return Err(Error::Request(
            "--write-aero writes per-rad derivatives with nondimensional rates: drop --units deg"
                .into(),
        ));
    }
    let (request, mut notes) = with_reference_flow(request, &base)?;
    let fit = run(&request)?;
    let (fitted, zeroed) = map_forced(&fit.document, &mut notes);
    let source = format!(
        "fit forced: least-squares standard errors, {}",
        request.data.describe(RECORD)
    );
    let file = write_into_base(
        base,
        &base_name,
        "fit forced",
        source,
        fitted,
        zeroed,
        notes,
    )?;
    Ok(ForcedAircraft { fit, file })
}

/// The request with a reference flow for nondimensional rates: as given, or (neither the
/// request nor an SU2 configuration giving one) the base aircraft's speed V0 and reference
/// chord (pitch) or span (roll, yaw), with a note.
fn with_reference_flow(
    request: &FitForcedRequest,
    base: &Aircraft,
) -> Result<(FitForcedRequest, Vec<String>)> {
    let prepared = prepare(request)?;
    if prepared.options.reference.is_some() {
        return Ok((request.clone(), Vec::new()));
    }
    if prepared.input.su2.is_some() {
        return Err(Error::Request(
            "--write-aero needs nondimensional rates: give --speed (and the reference length) \
             of the SU2 run"
                .into(),
        ));
    }
    let mut r = request.clone();
    let speed = base.condition.speed;
    r.speed = Some(speed);
    let (name, length) = match prepared.axis {
        Axis::Pitch => {
            r.chord = Some(base.reference.chord);
            ("chord c", base.reference.chord)
        }
        Axis::Roll | Axis::Yaw => {
            r.span = Some(base.reference.span);
            ("span b", base.reference.span)
        }
    };
    let note = format!(
        "--write-aero: the record gives no reference flow, so its rates are made \
         nondimensional with the base aircraft's speed V0 = {speed} m/s and reference {name} = \
         {length} m (give --speed and --{} for the test's own)",
        if prepared.axis == Axis::Pitch {
            "chord"
        } else {
            "span"
        }
    );
    Ok((r, vec![note]))
}

/// The `[aero]` keys of a forced fit (docs/estimation.md, "Writing the aircraft file"):
/// the fitted derivatives and the keys set to 0; a note names each term left out.
fn map_forced(fit: &ForcedFit, notes: &mut Vec<String>) -> (Vec<FittedDerivative>, Vec<String>) {
    let mut out = Mapped::default();
    for (c, f) in &fit.coefficients {
        // In-phase: a pitch (or plunge) oscillation's angle is the angle of attack; a roll or
        // yaw angle is not a model variable, its derived C_beta is.
        if [format!("{c}_theta"), format!("{c}_alpha")].contains(&f.in_phase_name) {
            out.push(
                format!("{c}_alpha"),
                &f.in_phase_name,
                f.in_phase,
                f.stderr_in_phase,
            );
        } else if f.derived.is_empty() {
            out.left_out.push(f.in_phase_name.clone());
        }
        for (name, d) in &f.derived {
            out.push(name.clone(), name, d.value, d.stderr);
        }
        // Out-of-phase: the motion's one damping combination, to the rate key; the other
        // term of the sum is zeroed so the model does not count it twice.
        let n = f.out_of_phase_name.as_str();
        let (key, other) = if n == format!("{c}_q+{c}_thetadot") {
            (format!("{c}_q"), Some(format!("{c}_alphadot")))
        } else if n == format!("{c}_alphadot") {
            (format!("{c}_alphadot"), None)
        } else if n == format!("{c}_p+{c}_betadot*sin(alpha0)") {
            (format!("{c}_p"), Some(format!("{c}_betadot")))
        } else if n == format!("{c}_r-{c}_betadot*cos(alpha0)") {
            (format!("{c}_r"), Some(format!("{c}_betadot")))
        } else {
            out.left_out.push(n.to_string());
            continue;
        };
        if out.push(key, n, f.out_of_phase, f.stderr_out_of_phase)
            && let Some(o) = other.filter(|o| is_key(o) && !out.zeroed.contains(o))
        {
            out.zeroed.push(o);
        }
    }
    out.finish(notes)
}

/// The keys a fit maps to, what it zeroes and what it leaves out.
#[derive(Default)]
pub(crate) struct Mapped {
    pub(crate) fitted: Vec<FittedDerivative>,
    pub(crate) zeroed: Vec<String>,
    pub(crate) left_out: Vec<String>,
}

impl Mapped {
    /// Adds `key` = `value` ± `stderr` (the fit's `from`) if it is a key of the model, else
    /// leaves `from` out; whether it was added.
    pub(crate) fn push(&mut self, key: String, from: &str, value: f64, stderr: f64) -> bool {
        if is_key(&key) {
            self.fitted.push(FittedDerivative {
                key,
                from: from.to_string(),
                value,
                stderr,
            });
            true
        } else {
            self.left_out.push(from.to_string());
            false
        }
    }

    /// The fitted and zeroed keys, with a note on what was left out and on combinations.
    pub(crate) fn finish(self, notes: &mut Vec<String>) -> (Vec<FittedDerivative>, Vec<String>) {
        if !self.left_out.is_empty() {
            notes.push(format!(
                "--write-aero: not written (no [aero] key of the linear model): {}",
                self.left_out.join(", ")
            ));
        }
        if !self.zeroed.is_empty() {
            notes.push(format!(
                "--write-aero: the out-of-phase terms are the motion's combinations (e.g. Cm_q + \
                 Cm_alphadot): each is written to the rate key and {} set to 0",
                self.zeroed.join(", ")
            ));
        }
        (self.fitted, self.zeroed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::parse_request;

    fn example(name: &str) -> String {
        format!("{}/../../examples/data/{name}", env!("CARGO_MANIFEST_DIR"))
    }

    #[test]
    fn a_request_from_json_fits_the_example_pitch_record() {
        let json = format!(
            r#"{{"data": "{}", "axis": "pitch", "cycles": "all"}}"#,
            example("forced-pitch.csv")
        );
        let request: FitForcedRequest = parse_request(&json).unwrap();
        assert_eq!(request.units, AngleUnit::Rad);
        let outcome = run(&request).unwrap();
        let fit = &outcome.document;
        assert_eq!(fit.axis, Axis::Pitch);
        assert!(
            (fit.frequency_hz - 1.0).abs() < 1e-6,
            "{}",
            fit.frequency_hz
        );
        // examples/data/generate.py: Cm = 0.02 - 0.80 θ - 0.050 q (θ in rad, q in rad/s), noise
        // of σ 0.002.
        let cm = &fit.coefficients["Cm"];
        assert!((cm.in_phase + 0.8).abs() < 0.01, "{}", cm.in_phase);
        assert!(
            (cm.out_of_phase + 0.05).abs() < 0.002,
            "{}",
            cm.out_of_phase
        );
        // A plain dynstab CSV: no input or column notes.
        assert!(outcome.columns_are_identity());
        assert_eq!(outcome.notes_without_columns(), &fit.notes[..]);
        assert!(outcome.record().unwrap().t.len() > 100);
    }

    #[test]
    fn the_text_and_the_document_show_the_same_fit() {
        let request = FitForcedRequest {
            data: example("forced-pitch.csv").into(),
            axis: Some(Axis::Pitch),
            ..FitForcedRequest::default()
        };
        let outcome = run(&request).unwrap();
        let fit = &outcome.document;
        let text = outcome.text();
        // A plain dynstab CSV: no column map to echo, the table starts with the motion.
        let first = text.lines().next().unwrap();
        assert!(
            first.starts_with("forced pitch oscillation: f = "),
            "{first}"
        );
        assert!(
            first.contains(&format!("f = {:.6} Hz", fit.frequency_hz)),
            "{first}"
        );
        let cm = &fit.coefficients["Cm"];
        let row = text
            .lines()
            .find(|l| l.starts_with(&cm.in_phase_name))
            .unwrap();
        assert!(row.contains(&format!("{:.6e}", cm.in_phase)), "{row}");
        assert!(text.contains("per-cycle Fourier estimates (* = fitted):\n"));
        let json = outcome.json().unwrap();
        assert_eq!(json["frequency_hz"].as_f64(), Some(fit.frequency_hz));
        assert_eq!(
            json["coefficients"]["Cm"]["in_phase"].as_f64(),
            Some(cm.in_phase)
        );
        assert_eq!(outcome.notes(), outcome.notes_without_columns());
        // A column map is echoed before the table, and its notes are not repeated.
        let mapped = FitForcedRequest {
            column: vec!["Cm=Cm".into()],
            ..request
        };
        let outcome = run(&mapped).unwrap();
        let text = outcome.text();
        assert!(text.starts_with("columns (dynstab = file):\n"), "{text}");
        assert!(outcome.notes().iter().all(|n| !n.starts_with("column ")));
        assert!(
            outcome
                .document
                .notes
                .iter()
                .any(|n| n.starts_with("column "))
        );
    }

    #[test]
    fn contradicting_options_are_request_errors() {
        let base = FitForcedRequest {
            data: example("forced-pitch.csv").into(),
            ..FitForcedRequest::default()
        };
        let e = run(&base).unwrap_err();
        assert!(matches!(e, Error::Request(_)) && e.to_string().contains("--axis is required"));
        let r = FitForcedRequest {
            axis: Some(Axis::Pitch),
            speed: Some(20.0),
            ..base.clone()
        };
        assert_eq!(
            run(&r).unwrap_err().to_string(),
            "--speed needs the reference length for --axis pitch: --chord"
        );
        let r = FitForcedRequest {
            axis: Some(Axis::Pitch),
            su2_dim: Some(4),
            ..base
        };
        assert!(run(&r).unwrap_err().to_string().contains("--su2-dim"));
    }
}
