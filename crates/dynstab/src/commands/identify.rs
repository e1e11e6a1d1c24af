//! `dynstab identify`: stability and control derivatives from a flight-test record, by output
//! error, equation error or frequency-domain equation error, with their standard errors, the
//! fit of every output, and the identified model's modes and flying-qualities levels
//! (docs/identify.md).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::input::AircraftInput;
use super::record::RecordSource;
use super::{CommandOutput, json_value};
use crate::aero::{Aerodynamics, LinearDerivatives};
use crate::aircraft::Aircraft;
use crate::error::{Error, Result};
use crate::estimate::AngleUnit;
use crate::flying_qualities::FlyingQualities;
use crate::identify::compatibility::{self, Compatibility, CompatibilityOptions};
use crate::identify::frequency::FrequencyOptions;
use crate::identify::output_error::OutputErrorOptions;
use crate::identify::{
    Axes, FlightRecord, Identification, Method, ModelStructure, OutputFit, ParameterEstimate,
    equation_error, frequency, output_error,
};
use crate::io::flight_record::{from_table, parse_column};
use crate::linear::Mode;

/// Where output error starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Start {
    /// From the equation-error estimates (the a-priori derivatives if that model cannot be
    /// flown with the record's inputs).
    #[default]
    EquationError,
    /// From the aircraft file's derivatives.
    APriori,
}

/// The options of `dynstab identify`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct IdentifyRequest {
    /// The flight record: CSV path (or columns in memory) with the channels of
    /// [`crate::identify::CHANNELS`].
    pub flight: RecordSource,
    /// The aircraft: mass, inertia, reference geometry, flight condition and the a-priori
    /// derivatives (`--aircraft`).
    #[serde(flatten)]
    pub aircraft: AircraftInput,
    /// `output-error` (default), `equation-error` or `frequency`.
    pub method: Method,
    /// `longitudinal`, `lateral` or `both` (default).
    pub axes: Axes,
    /// The derivatives to identify (default: docs/identify.md's set for the axes).
    pub free: Vec<String>,
    /// `NAME=VALUE`: derivatives held at a value (per rad) instead of the file's.
    pub fix: Vec<String>,
    /// `TARGET=SOURCE` (or `TARGET=-SOURCE`): record columns under other names.
    pub column: Vec<String>,
    /// Unit of the record's angles and rates (`rad`, default, or `deg`: deg and deg/s).
    pub angles: AngleUnit,
    /// Reconstruct the flight path first and remove the estimated sensor biases and scale
    /// factors (Klein & Morelli ch. 10).
    pub compatibility: bool,
    /// Frequency band of the frequency-domain method, Hz (two values; default 0.1, 2).
    pub band: Vec<f64>,
    /// Where output error starts (`equation-error`, default, or `a-priori`).
    pub start: Start,
    /// Also estimate a constant bias on every output (output error).
    pub biases: bool,
    /// Most output-error iterations (default 30).
    pub max_iterations: Option<usize>,
}

impl Default for IdentifyRequest {
    fn default() -> Self {
        IdentifyRequest {
            flight: RecordSource::default(),
            aircraft: AircraftInput::default(),
            method: Method::OutputError,
            axes: Axes::Both,
            free: Vec::new(),
            fix: Vec::new(),
            column: Vec::new(),
            angles: AngleUnit::Rad,
            compatibility: false,
            band: Vec::new(),
            start: Start::EquationError,
            biases: false,
            max_iterations: None,
        }
    }
}

/// One estimate as the JSON's `estimates` map gives it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EstimateEntry {
    /// The estimate (per rad for derivatives; rates per rad of pb/2V, qc/2V, rb/2V).
    pub value: f64,
    /// Its standard error.
    pub standard_error: f64,
    /// The start value.
    pub a_priori: f64,
}

/// The record as identified.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RecordSummary {
    /// Where it came from.
    pub source: String,
    /// Samples.
    pub samples: usize,
    /// Duration, s.
    pub duration_s: f64,
    /// Sample interval, s.
    pub dt_s: f64,
}

/// The data-compatibility step as the document gives it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CompatibilitySummary {
    /// The sensor biases (rad, rad/s, m/s², m/s) and scale factors (1), with Cramér–Rao bounds.
    pub estimates: Vec<ParameterEstimate>,
    /// Fit of the reconstructed air data and attitude.
    pub fits: Vec<OutputFit>,
    /// Iterations.
    pub iterations: usize,
    /// Cautions.
    pub warnings: Vec<String>,
}

impl From<&Compatibility> for CompatibilitySummary {
    fn from(c: &Compatibility) -> Self {
        CompatibilitySummary {
            estimates: c.estimates.clone(),
            fits: c.fits.clone(),
            iterations: c.iterations,
            warnings: c.warnings.clone(),
        }
    }
}

/// The result of `dynstab identify` (`--json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IdentifyDocument {
    /// The aircraft's name.
    pub aircraft: String,
    /// The method.
    pub method: Method,
    /// The axes.
    pub axes: Axes,
    /// The record.
    pub record: RecordSummary,
    /// Each estimated parameter's name → value, standard error and start value.
    pub estimates: BTreeMap<String, EstimateEntry>,
    /// The parameters in the order of `correlation`'s rows.
    pub parameters: Vec<String>,
    /// The estimates' correlation matrix.
    pub correlation: Vec<Vec<f64>>,
    /// Fit quality of every output (output error: record channels) or equation (coefficients).
    pub fits: Vec<OutputFit>,
    /// Iterations.
    pub iterations: usize,
    /// The data-compatibility step's sensor biases and scale factors, when it ran.
    pub compatibility: Option<CompatibilitySummary>,
    /// The identified model's modes at the aircraft's condition.
    pub modes: Vec<Mode>,
    /// Their MIL-F-8785C levels, when the aircraft file names its class and category.
    pub flying_qualities: Option<FlyingQualities>,
    /// Parameters the record cannot separate or determine, and other cautions.
    pub warnings: Vec<String>,
    /// How the run was set up.
    pub notes: Vec<String>,
}

/// What `run` gives: the document, the identified derivatives and the data a plot needs.
#[derive(Debug, Clone)]
pub struct IdentifyOutcome {
    /// The document.
    pub document: IdentifyDocument,
    /// The identification as the method gave it (with its time histories).
    pub identification: Identification,
    /// The record identified (after the compatibility step's corrections, if any).
    pub record: FlightRecord,
    /// The aircraft with the identified derivatives (and their uncertainty).
    pub identified: Aircraft,
    /// The identified aircraft file (`--write-aero`: the aircraft with the identified
    /// derivatives, their standard errors and correlations as `[aero.uncertainty]`).
    pub toml: String,
}

impl IdentifyRequest {
    /// The files this command reads.
    pub fn files(&self) -> Vec<PathBuf> {
        let mut f = self.aircraft.files();
        if let RecordSource::Path(p) = &self.flight {
            f.push(p.clone());
        }
        f
    }

    /// The record, mapped and validated.
    pub fn read_record(&self) -> Result<FlightRecord> {
        let table = self.flight.table("flight record")?;
        let columns = self
            .column
            .iter()
            .map(|c| parse_column(c))
            .collect::<Result<Vec<_>>>()?;
        from_table(&table, &columns, self.angles)
    }

    /// The model structure: the file's derivatives with `fix` applied, and the free set.
    fn structure(&self, aircraft: &Aircraft) -> Result<ModelStructure> {
        let Aerodynamics::Linear(d) = &aircraft.aero else {
            return Err(Error::Request(format!(
                "identify needs an aircraft with a linear [aero] derivative table (start values \
                 and fixed values); '{}' has another aerodynamic model",
                aircraft.name
            )));
        };
        let mut a_priori = *d;
        for spec in &self.fix {
            let (name, value) = parse_fix(spec)?;
            let slot = a_priori.get_mut(name).ok_or_else(|| {
                Error::Request(format!(
                    "--fix '{spec}': '{name}' is not an [aero] derivative"
                ))
            })?;
            *slot = value;
        }
        let mut structure = ModelStructure::default_for(a_priori, self.axes);
        if !self.free.is_empty() {
            structure.free = self.free.clone();
        }
        let fixed: Vec<&str> = self
            .fix
            .iter()
            .filter_map(|s| parse_fix(s).ok())
            .map(|f| f.0)
            .collect();
        if let Some(both) = structure.free.iter().find(|n| fixed.contains(&n.as_str())) {
            if self.free.is_empty() {
                structure.free.retain(|n| !fixed.contains(&n.as_str()));
            } else {
                return Err(Error::Request(format!(
                    "'{both}' is both --free and --fix: a parameter is estimated or held, not both"
                )));
            }
        }
        structure.validate()?;
        Ok(structure)
    }

    /// The frequency band, Hz.
    fn band(&self) -> Result<[f64; 2]> {
        match self.band.as_slice() {
            [] => Ok(FrequencyOptions::default().band_hz),
            [a, b] => Ok([*a, *b]),
            _ => Err(Error::Request(format!(
                "--band takes two frequencies LOW,HIGH in Hz, not {}",
                self.band.len()
            ))),
        }
    }
}

/// `NAME=VALUE`.
fn parse_fix(spec: &str) -> Result<(&str, f64)> {
    let bad = || {
        Error::Request(format!(
            "--fix '{spec}': expected NAME=VALUE, e.g. Cm_alphadot=-4.4"
        ))
    };
    let (name, value) = spec.split_once('=').ok_or_else(bad)?;
    let value: f64 = value.trim().parse().map_err(|_| bad())?;
    if !value.is_finite() {
        return Err(bad());
    }
    Ok((name.trim(), value))
}

/// Runs `dynstab identify`.
pub fn run(request: &IdentifyRequest) -> Result<IdentifyOutcome> {
    if request.flight.is_missing() {
        return Err(Error::Request("identify needs a flight record".into()));
    }
    let loaded = request.aircraft.load()?;
    let aircraft = loaded.aircraft;
    let mut notes = loaded.notes;
    let structure = request.structure(&aircraft)?;
    let record = request.read_record()?;
    if request.method != Method::Frequency && !request.band.is_empty() {
        return Err(Error::Request(
            "--band is an option of --method frequency".into(),
        ));
    }
    let (record, compatibility) = if request.compatibility {
        let c = compatibility::reconstruct(
            &record,
            &CompatibilityOptions {
                gravity: aircraft.gravity,
                ..CompatibilityOptions::default()
            },
        )?;
        notes.push(format!(
            "data compatibility: the record's sensor biases and scale factors estimated in {} \
             iterations and removed before identification",
            c.iterations
        ));
        (c.corrected.clone(), Some(c))
    } else {
        (record, None)
    };
    if record.thrust.is_none() {
        notes.push(
            "the record has no thrust column: the thrust is held at the aircraft's level-trim \
             value (CD0 absorbs any difference)"
                .into(),
        );
    }
    let identification = match request.method {
        Method::EquationError => equation_error::identify(&record, &aircraft, &structure)?,
        Method::Frequency => frequency::identify(
            &record,
            &aircraft,
            &structure,
            &FrequencyOptions {
                band_hz: request.band()?,
                ..FrequencyOptions::default()
            },
        )?,
        Method::OutputError => {
            output_error_run(request, &record, &aircraft, &structure, &mut notes)?
        }
    };
    let mut identification = identification;
    if identification.responses.is_empty() {
        // The linear methods fit coefficients; what a user checks is the identified model
        // flown with the record's inputs against the measured outputs.
        match output_error::model_responses(
            &record,
            &aircraft,
            &structure,
            &identification.derivatives(&structure.a_priori),
        ) {
            Ok(r) => identification.responses = r,
            Err(e) => notes.push(format!(
                "the identified model could not be flown with the record's inputs: {e}"
            )),
        }
    }
    let identified = identified_aircraft(
        &aircraft,
        &structure.a_priori,
        &identification,
        &record.source,
    )?;
    let report = super::modes::modes_report(&identified, &super::modes::ModesOptions::default());
    let (modes, flying_qualities) = match report {
        Ok(r) => (r.modes, r.flying_qualities),
        Err(e) => {
            notes.push(format!(
                "the identified model's modes could not be computed: {e}"
            ));
            (Vec::new(), None)
        }
    };
    let document = IdentifyDocument {
        aircraft: aircraft.name.clone(),
        method: request.method,
        axes: structure.axes,
        record: RecordSummary {
            source: record.source.clone(),
            samples: record.len(),
            duration_s: record.duration(),
            dt_s: record.dt(),
        },
        estimates: identification
            .estimates
            .iter()
            .map(|e| {
                (
                    e.name.clone(),
                    EstimateEntry {
                        value: e.value,
                        standard_error: e.standard_error,
                        a_priori: e.a_priori,
                    },
                )
            })
            .collect(),
        parameters: identification
            .estimates
            .iter()
            .map(|e| e.name.clone())
            .collect(),
        correlation: identification.correlation.clone(),
        fits: identification.fits.clone(),
        iterations: identification.iterations,
        compatibility: compatibility.as_ref().map(CompatibilitySummary::from),
        modes,
        flying_qualities,
        warnings: identification.warnings.clone(),
        notes,
    };
    crate::validity::require_finite("identify", &document)?;
    let toml = identified_toml(&identified, &aircraft.name, &identification)?;
    Ok(IdentifyOutcome {
        document,
        identification,
        record,
        identified,
        toml,
    })
}

/// Output error from the requested start.
fn output_error_run(
    request: &IdentifyRequest,
    record: &FlightRecord,
    aircraft: &Aircraft,
    structure: &ModelStructure,
    notes: &mut Vec<String>,
) -> Result<Identification> {
    let options = OutputErrorOptions {
        max_iterations: request.max_iterations.unwrap_or(30),
        estimate_biases: request.biases,
        ..OutputErrorOptions::default()
    };
    let a_priori = structure.a_priori;
    if request.start == Start::EquationError {
        match equation_error::identify(record, aircraft, structure) {
            Ok(ee) => {
                let start = ee.derivatives(&a_priori);
                match output_error::identify(record, aircraft, structure, &start, &options) {
                    Ok(id) => {
                        notes.push("output error started from the equation-error estimates".into());
                        return Ok(id);
                    }
                    Err(Error::Numerical(_)) => notes.push(
                        "the equation-error start cannot be flown with the record's inputs: \
                         output error started from the aircraft file's derivatives"
                            .into(),
                    ),
                    Err(e) => return Err(e),
                }
            }
            Err(e) => notes.push(format!(
                "equation error gave no start ({e}): output error started from the aircraft \
                 file's derivatives"
            )),
        }
    }
    output_error::identify(record, aircraft, structure, &a_priori, &options)
}

/// The aircraft with the identified derivatives, their standard errors and correlations as
/// `[aero.uncertainty]`.
fn identified_aircraft(
    aircraft: &Aircraft,
    a_priori: &LinearDerivatives,
    id: &Identification,
    source: &str,
) -> Result<Aircraft> {
    let mut out = aircraft.clone();
    out.aero = Aerodynamics::Linear(id.derivatives(a_priori));
    let derivative = |name: &str| a_priori.get(name).is_some() && !name.starts_with("bias_");
    let mut u = crate::aero::DerivativeUncertainty::default();
    for e in id.estimates.iter().filter(|e| derivative(&e.name)) {
        u.set(&e.name, e.standard_error);
    }
    for (i, a) in id.estimates.iter().enumerate() {
        for (j, b) in id.estimates.iter().enumerate().skip(i + 1) {
            let r = id.correlation[i][j];
            if derivative(&a.name) && derivative(&b.name) && r.abs() > 1e-3 {
                let key = if a.name < b.name {
                    (a.name.clone(), b.name.clone())
                } else {
                    (b.name.clone(), a.name.clone())
                };
                u.correlations.insert(key, r);
            }
        }
    }
    u.source = Some(format!(
        "identify ({}) from '{source}': {}",
        method_name(id.method),
        match id.method {
            Method::OutputError => "Cramér–Rao bounds",
            _ => "least-squares standard errors",
        }
    ));
    out.uncertainty = u;
    out.validate()?;
    Ok(out)
}

/// The method's flag value.
pub fn method_name(m: Method) -> &'static str {
    match m {
        Method::OutputError => "output-error",
        Method::EquationError => "equation-error",
        Method::Frequency => "frequency",
    }
}

/// The `--write-aero` file.
fn identified_toml(identified: &Aircraft, base: &str, id: &Identification) -> Result<String> {
    let names: Vec<&str> = id
        .estimates
        .iter()
        .filter(|e| !e.name.starts_with("bias_") && !e.name.starts_with("initial_"))
        .map(|e| e.name.as_str())
        .collect();
    Ok(format!(
        "# Written by `dynstab identify --write-aero` ({}) into '{base}': [aero] {} identified \
         (standard errors and correlations in [aero.uncertainty]); the rest from '{base}'.\n\
         # Per rad; rates per rad of qc/2V, pb/2V, rb/2V (docs/identify.md).\n{}",
        method_name(id.method),
        names.join(", "),
        identified.to_toml_string()?
    ))
}

impl CommandOutput for IdentifyOutcome {
    fn json(&self) -> Result<serde_json::Value> {
        json_value(&self.document)
    }

    /// The estimates table with standard errors, the fits, the modes.
    fn text(&self) -> String {
        let d = &self.document;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{}: {} ({} axes) from {} ({} samples, {:.2} s at {:.4} s), {} iterations",
            d.aircraft,
            method_name(d.method),
            match d.axes {
                Axes::Longitudinal => "longitudinal",
                Axes::Lateral => "lateral",
                Axes::Both => "both",
            },
            d.record.source,
            d.record.samples,
            d.record.duration_s,
            d.record.dt_s,
            d.iterations
        );
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "{:<16} {:>12} {:>12} {:>9} {:>12}",
            "parameter", "estimate", "std error", "rel (%)", "start"
        );
        for name in &d.parameters {
            let e = &d.estimates[name];
            let rel = if e.value != 0.0 {
                format!("{:.1}", 100.0 * e.standard_error / e.value.abs())
            } else {
                "-".into()
            };
            let _ = writeln!(
                s,
                "{:<16} {:>12.5} {:>12.5} {:>9} {:>12.5}",
                name, e.value, e.standard_error, rel, e.a_priori
            );
        }
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "{:<10} {:>8} {:>14} {:>8} {:>10}",
            "output", "R²", "residual rms", "unit", "whiteness"
        );
        for f in &d.fits {
            let _ = writeln!(
                s,
                "{:<10} {:>8.4} {:>14.4e} {:>8} {:>10.2}",
                f.output, f.r_squared, f.residual_rms, f.unit, f.whiteness
            );
        }
        if let Some(c) = &d.compatibility {
            let _ = writeln!(s);
            let _ = writeln!(s, "data compatibility (sensor biases and scale factors):");
            for e in &c.estimates {
                let _ = writeln!(
                    s,
                    "{:<16} {:>12.5} ± {:.5}",
                    e.name, e.value, e.standard_error
                );
            }
        }
        if !d.modes.is_empty() {
            let _ = writeln!(s);
            let _ = writeln!(s, "identified model's modes:");
            for m in &d.modes {
                let _ = writeln!(s, "  {}", mode_line(m));
            }
        }
        s
    }

    fn notes(&self) -> Vec<String> {
        self.document.notes.clone()
    }

    fn warnings(&self) -> Vec<String> {
        self.document.warnings.clone()
    }
}

/// One mode as a line: name, then ωn and ζ (oscillatory) or its time constant.
fn mode_line(m: &Mode) -> String {
    let stability = if m.stable { "stable" } else { "unstable" };
    match (m.natural_frequency_rad_s, m.damping_ratio) {
        (Some(wn), Some(z)) => format!(
            "{:<14} ωn {:.4} rad/s  ζ {:.4}  ({stability})",
            m.name.as_str(),
            wn,
            z
        ),
        _ => format!(
            "{:<14} time constant {} s  ({stability})",
            m.name.as_str(),
            m.time_constant_s
                .map_or("-".to_string(), |t| format!("{t:.4}"))
        ),
    }
}

impl IdentifyOutcome {
    /// The residuals (measured − identified), one panel per output.
    pub fn residual_figure(&self) -> crate::report::figure::Figure {
        let residuals: Vec<(String, String, Vec<f64>)> = self
            .identification
            .responses
            .iter()
            .map(|r| {
                let v = r
                    .measured
                    .iter()
                    .zip(&r.model)
                    .map(|(z, y)| z - y)
                    .collect();
                (r.output.clone(), r.unit.clone(), v)
            })
            .collect();
        let zeros = vec![0.0; self.record.len()];
        let curves: Vec<crate::report::figures::FitCurve<'_>> = residuals
            .iter()
            .map(|(o, u, v)| crate::report::figures::FitCurve {
                output: o,
                unit: u,
                measured: v,
                model: &zeros,
            })
            .collect();
        let mut fig = crate::report::figures::identification_fit(
            &format!("{}: residuals", self.document.aircraft),
            &self.record.t,
            &curves,
        );
        for panel in &mut fig.panels {
            // The second series is the zero line: residuals, not a model.
            panel.series.truncate(1);
            if let Some(s) = panel.series.first_mut() {
                s.label = "measured − identified".into();
            }
        }
        fig
    }

    /// Measured against identified responses, one panel per output (`--plot`).
    pub fn fit_figure(&self) -> crate::report::figure::Figure {
        let curves: Vec<crate::report::figures::FitCurve<'_>> = self
            .identification
            .responses
            .iter()
            .map(|r| crate::report::figures::FitCurve {
                output: &r.output,
                unit: &r.unit,
                measured: &r.measured,
                model: &r.model,
            })
            .collect();
        crate::report::figures::identification_fit(
            &format!(
                "{}: {} identification, measured and identified",
                self.document.aircraft,
                method_name(self.document.method)
            ),
            &self.record.t,
            &curves,
        )
    }
}
