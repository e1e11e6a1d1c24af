//! `dynstab report`: every analysis of one aircraft at one condition in one document: the
//! derivatives with their provenance, trim, modes graded against MIL-F-8785C, the frequency
//! responses of the key channels, 3-2-1-1 responses on each axis and to a lateral gust, the
//! Dutch roll under a crosswind step, and the fits of any records. It is assembled from the
//! other commands' documents ([`trim_report`], [`modes_report`], [`bode_report`],
//! [`dutch_roll_report`], [`simulation_summary`], the forced-oscillation fit), computed here
//! once; the HTML page (`report::html`) only lays them out.

use std::path::PathBuf;

#[cfg(feature = "plot")]
pub mod html;

use serde::{Deserialize, Serialize};

use super::bode::{BodeOptions, BodeReport, bode_report};
use super::dutch_roll::{
    Crosswind, DutchRollOptions, DutchRollReport, LateralGust, dutch_roll_report,
};
use super::input::{AircraftInput, LoadedAircraft};
use super::modes::{ModesOptions, ModesReport, modes_report};
use super::simulate::{SimulationSummary, simulation_summary};
use super::trim::{TrimReport, trim_report};
use crate::aero::vlm::Analysis;
use crate::aero::{Aerodynamics, BETADOT_NAMES, DERIVATIVE_NAMES};
use crate::aircraft::{Aircraft, FlightCondition};
use crate::dynamics::{InputSignal, Trajectory};
use crate::error::{Error, Result, ResultExt};
use crate::estimate::AngleUnit;
use crate::estimate::forced::{
    Axis, CycleSelection, ForcedFit, ForcedOptions, ForcedRecord, fit_forced,
};
use crate::io::table::Table;
use crate::linear::dutch_roll::DutchRollResponse;
use crate::scenario::Scenario;

/// The key channels of the report's Bode section: (input, output).
pub const REPORT_CHANNELS: [(&str, &str); 7] = [
    ("elevator", "q"),
    ("elevator", "theta"),
    ("elevator", "n_z"),
    ("aileron", "p"),
    ("aileron", "phi"),
    ("rudder", "beta"),
    ("rudder", "r"),
];

/// Frequencies of each Bode curve.
const BODE_POINTS: usize = 240;

/// The 3-2-1-1 of each axis: (surface, amplitude deg, unit s, start s). Amplitudes small
/// enough that every built-in stays in the linear range of its derivatives.
const MANOEUVRES: [(&str, f64, f64, f64); 3] = [
    ("elevator", 1.0, 1.0, 1.0),
    ("aileron", 2.0, 1.0, 1.0),
    ("rudder", 2.0, 1.0, 1.0),
];

/// Length of every simulated response, s.
const RESPONSE_DURATION_S: f64 = 20.0;

/// RK4 step of the responses, s (the report's curves need no finer grid).
const RESPONSE_DT_S: f64 = 0.01;

/// Rows kept per response for the figures and the embedded data (every k-th sample).
const RESPONSE_ROWS: usize = 500;

/// The lateral gust of the report: a 1 − cos gust of 3 m/s peak, 2 s long, from t = 1 s.
pub const REPORT_GUST: LateralGust = LateralGust::OneMinusCosine {
    amplitude_m_s: 3.0,
    duration_s: 2.0,
    start_s: 1.0,
};

/// The crosswind of the report's Dutch-roll section: a 5 m/s step at t = 1 s.
pub const REPORT_CROSSWIND: Crosswind = Crosswind::Step {
    speed_m_s: 5.0,
    start_s: 1.0,
};

/// Where the aircraft's aerodynamics came from.
#[derive(Debug, Clone, PartialEq)]
pub enum AircraftSource {
    /// An aircraft TOML file or a built-in aircraft, by the name given.
    File(String),
    /// A geometry analysed by the steady vortex lattice, with a mass file.
    Lattice {
        /// The geometry as given (path or built-in name).
        geometry: String,
        /// The `.mass` file.
        mass: PathBuf,
        /// The lattice analysis the derivatives come from (at the trimmed state).
        analysis: Box<Analysis>,
        /// Whether the apparent mass of the lifting surfaces was added (CL_alphadot, inertia).
        apparent_mass: bool,
    },
}

/// A forced-oscillation record to fit: a CSV with `t`, one motion column (`theta`, `phi` or
/// `psi`, which names the axis) and coefficient columns (docs/estimation.md).
#[derive(Debug, Clone, PartialEq)]
pub struct RecordInput {
    /// The CSV file.
    pub path: PathBuf,
    /// Unit of the angle columns.
    pub angles: AngleUnit,
}

/// What the report covers.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReportOptions {
    /// Class and category to grade the modes against.
    pub modes: ModesOptions,
    /// Records to fit.
    pub records: Vec<RecordInput>,
}

/// One derivative of the table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DerivativeEntry {
    /// Name (`[aero]` key or the fit's name).
    pub name: String,
    /// Value.
    pub value: f64,
    /// Unit.
    pub unit: String,
    /// Where the value comes from: `file: …`, `steady lattice`, `unsteady lattice`, `fit: …`.
    pub provenance: String,
}

/// The aircraft and its condition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AircraftSummary {
    /// Name.
    pub name: String,
    /// What the aircraft was read from.
    pub source: String,
    /// The aerodynamic model kind (`linear`, `tabular`, ...).
    pub aero_model: String,
    /// Reference area S, m².
    pub area_m2: f64,
    /// Span b, m.
    pub span_m: f64,
    /// Mean aerodynamic chord c, m.
    pub chord_m: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Ixx, Iyy, Izz, Ixz, kg·m².
    pub inertia_kg_m2: [f64; 4],
    /// CG, fraction of c aft of the reference chord's leading edge.
    pub xcg: f64,
    /// The reference condition (`speed_m_s`, `altitude_m`, `density_kg_m3` when fixed).
    #[serde(serialize_with = "condition_with_units")]
    pub condition: FlightCondition,
}

/// Writes a [`FlightCondition`] with the unit of each value in its key (the aircraft file's
/// `[condition]` keys, `speed`, `altitude`, `density`, stay as they are).
fn condition_with_units<S: serde::Serializer>(
    c: &FlightCondition,
    serializer: S,
) -> std::result::Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct Keys {
        speed_m_s: f64,
        altitude_m: f64,
        #[serde(skip_serializing_if = "Option::is_none")]
        density_kg_m3: Option<f64>,
    }
    Keys {
        speed_m_s: c.speed,
        altitude_m: c.altitude,
        density_kg_m3: c.density,
    }
    .serialize(serializer)
}

/// One simulated response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResponseRun {
    /// What was applied (an input short form or the gust).
    pub disturbance: String,
    /// Peaks and final values.
    pub summary: SimulationSummary,
}

/// One fitted record.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordFit {
    /// The CSV file.
    pub file: String,
    /// The fit.
    pub fit: ForcedFit,
}

/// The report document (embedded in the HTML page as JSON).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StabilityReport {
    /// dynstab version that wrote it.
    pub dynstab_version: &'static str,
    /// The aircraft and condition.
    pub aircraft: AircraftSummary,
    /// Derivatives with provenance (empty for a non-linear aerodynamic model).
    pub derivatives: Vec<DerivativeEntry>,
    /// Remarks on the derivatives (what is not modelled).
    pub derivative_notes: Vec<String>,
    /// Level trim at the reference condition.
    pub trim: TrimReport,
    /// Modes, approximations and MIL-F-8785C levels.
    pub modes: ModesReport,
    /// Bode documents of [`REPORT_CHANNELS`] (a channel the model cannot give is left out
    /// with a note).
    pub bode: Vec<BodeReport>,
    /// The 3-2-1-1 responses, one per axis.
    pub responses: Vec<ResponseRun>,
    /// The response to [`REPORT_GUST`].
    pub gust: ResponseRun,
    /// The 2-DOF Dutch roll under [`REPORT_CROSSWIND`].
    pub dutch_roll: DutchRollReport,
    /// The fitted records.
    pub records: Vec<RecordFit>,
    /// Remarks (channels or sections left out, and why).
    pub notes: Vec<String>,
    /// Units of the document.
    pub units: &'static str,
}

/// The document with the time histories and records its figures are drawn from.
#[derive(Debug, Clone)]
pub struct StabilityReportRun {
    /// The document.
    pub report: StabilityReport,
    /// Trajectories of `report.responses`, in order (thinned to about 500 rows).
    pub response_trajectories: Vec<Trajectory>,
    /// Trajectory of `report.gust`.
    pub gust_trajectory: Trajectory,
    /// The Dutch-roll time history.
    pub dutch_roll_response: DutchRollResponse,
    /// The tables of the fitted records, in order.
    pub record_tables: Vec<Table>,
    /// The angle unit of each record's columns, in order.
    pub record_angles: Vec<AngleUnit>,
}

/// The stages of [`stability_report`], for a progress display.
pub const REPORT_STAGES: u64 = 8;

/// The options of `dynstab report`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ReportRequest {
    /// The aircraft and its condition (a geometry with `mass` is analysed by the steady
    /// vortex lattice).
    #[serde(flatten)]
    pub aircraft: AircraftInput,
    /// MIL-F-8785C class and category (override the file's `[flying_qualities]`).
    #[serde(flatten)]
    pub grading: ModesOptions,
    /// Forced-oscillation records to fit (CSV with t, theta|phi|psi and coefficient columns).
    pub record: Vec<PathBuf>,
    /// Unit of the records' angle columns.
    pub record_angles: AngleUnit,
}

impl Default for ReportRequest {
    fn default() -> Self {
        ReportRequest {
            aircraft: AircraftInput::default(),
            grading: ModesOptions::default(),
            record: Vec::new(),
            record_angles: AngleUnit::Deg,
        }
    }
}

impl ReportRequest {
    /// The files the report reads.
    pub fn files(&self) -> Vec<PathBuf> {
        let mut files = self.aircraft.files();
        files.extend(self.record.iter().cloned());
        files
    }
}

/// The report of a request and the aircraft it is of.
#[derive(Debug, Clone)]
pub struct ReportOutcome {
    /// The aircraft as flown.
    pub loaded: LoadedAircraft,
    /// Every section's document and the data of its figures.
    pub run: StabilityReportRun,
}

/// Runs `dynstab report`; `progress` is called with a short stage name before each of the
/// [`REPORT_STAGES`] stages.
pub fn run(request: &ReportRequest, progress: &mut dyn FnMut(&str)) -> Result<ReportOutcome> {
    let loaded = request.aircraft.load()?;
    let source = match &loaded.geometry {
        Some(built) => AircraftSource::Lattice {
            geometry: request.aircraft.aircraft.clone(),
            // Invariant: a geometry is loaded only with a mass file.
            mass: request.aircraft.mass.clone().unwrap_or_default(),
            analysis: Box::new(built.trim.analysis.clone()),
            apparent_mass: built.apparent.is_some(),
        },
        None => AircraftSource::File(request.aircraft.aircraft.clone()),
    };
    let options = ReportOptions {
        modes: request.grading,
        records: request
            .record
            .iter()
            .map(|path| RecordInput {
                path: path.clone(),
                angles: request.record_angles,
            })
            .collect(),
    };
    let run = stability_report(&loaded.aircraft, &source, &options, progress)
        .context_with(|| format!("computing the report of '{}'", loaded.aircraft.name))?;
    Ok(ReportOutcome { loaded, run })
}

/// Unit of an `[aero]` derivative by its name (docs/conventions.md: per radian; rates
/// nondimensional; `_u` per Δu/V0).
pub fn derivative_unit(name: &str) -> &'static str {
    if name.ends_with('0') {
        "–"
    } else if name.ends_with("_alphadot") {
        "per α̇c/2V"
    } else if name.ends_with("_betadot") {
        "per β̇b/2V"
    } else if name.ends_with("_q") {
        "per qc/2V"
    } else if name.ends_with("_p") {
        "per pb/2V"
    } else if name.ends_with("_r") {
        "per rb/2V"
    } else if name.ends_with("_u") {
        "per Δu/V0"
    } else {
        "1/rad"
    }
}

/// The derivative table of `aircraft` with the provenance of each value.
fn derivative_table(
    aircraft: &Aircraft,
    source: &AircraftSource,
) -> (Vec<DerivativeEntry>, Vec<String>) {
    let Aerodynamics::Linear(d) = &aircraft.aero else {
        return (
            Vec::new(),
            vec![format!(
                "the {} aerodynamic model has no constant derivatives; the dimensional \
                 derivatives at trim are in the modes document",
                aircraft.aero.kind()
            )],
        );
    };
    let mut notes = Vec::new();
    // The sideslip-rate terms are listed when the model has any (an aircraft file written by
    // `oscillate --write-aero`), so the other reports are unchanged.
    let betadot = BETADOT_NAMES.iter().filter(|_| {
        BETADOT_NAMES
            .iter()
            .any(|n| d.get(n).is_some_and(|v| v != 0.0))
    });
    let entries = DERIVATIVE_NAMES
        .iter()
        .chain(betadot)
        .map(|&name| {
            // Invariant: every DERIVATIVE_NAMES and BETADOT_NAMES key is a field of
            // LinearDerivatives.
            let value = d.get(name).unwrap_or(0.0);
            let provenance = match source {
                AircraftSource::File(f) => format!("file: {f}"),
                AircraftSource::Lattice {
                    apparent_mass: true,
                    ..
                } if name == "CL_alphadot" => {
                    "apparent mass of the lifting surfaces: 4 M_zz/(ρSc) (AVL's strip model)"
                        .to_string()
                }
                AircraftSource::Lattice { .. }
                    if name.ends_with("_alphadot") || name.ends_with("_u") =>
                {
                    "none (0): the steady lattice has no α̇ or speed terms".to_string()
                }
                AircraftSource::Lattice { .. } if name == "CD0" => {
                    "geometry file: profile drag CDp".to_string()
                }
                AircraftSource::Lattice { .. } => "steady lattice".to_string(),
            };
            DerivativeEntry {
                name: name.to_string(),
                value,
                unit: derivative_unit(name).to_string(),
                provenance,
            }
        })
        .collect();
    if let AircraftSource::Lattice { analysis, .. } = source {
        notes.push(format!(
            "steady vortex lattice, {} vortices, trimmed at α = {:.3}° for the weight at the \
             reference speed, moments about the mass file's CG; CL0/Cm0 are linear \
             extrapolations to α = 0 and δe = 0; no unsteady-lattice values (CL_alphadot is \
             the apparent mass's, Cm_alphadot is 0)",
            analysis.n_vortices,
            analysis.condition.alpha.to_degrees()
        ));
    }
    (entries, notes)
}

/// The fitted derivatives of a record as table rows.
fn fit_entries(file: &str, fit: &ForcedFit) -> Vec<DerivativeEntry> {
    let mut rows = Vec::new();
    for c in fit.coefficients.values() {
        rows.push(DerivativeEntry {
            name: c.in_phase_name.clone(),
            value: c.in_phase,
            unit: fit.units.in_phase.clone(),
            provenance: format!("fit: {file}"),
        });
        rows.push(DerivativeEntry {
            name: c.out_of_phase_name.clone(),
            value: c.out_of_phase,
            unit: fit.units.out_of_phase.clone(),
            provenance: format!("fit: {file}"),
        });
    }
    rows
}

/// The axis of a record: the one whose motion column it has.
fn record_axis(table: &Table) -> Result<Axis> {
    let found: Vec<Axis> = [Axis::Pitch, Axis::Roll, Axis::Yaw]
        .into_iter()
        .filter(|a| table.column(a.angle_name()).is_some())
        .collect();
    match found.as_slice() {
        [axis] => Ok(*axis),
        [] => Err(Error::InvalidInput(format!(
            "{}: a report record needs one motion column, theta (pitch), phi (roll) or psi (yaw)",
            table.source
        ))),
        _ => Err(Error::InvalidInput(format!(
            "{}: more than one motion column (theta, phi, psi); a report record oscillates \
             about one axis",
            table.source
        ))),
    }
}

/// Fits one record as `dynstab fit forced FILE --axis AXIS` does (the last complete cycle,
/// radians, dimensional rates).
fn fit_record(table: &Table, angles: AngleUnit) -> Result<ForcedFit> {
    let axis = record_axis(table)?;
    let record = ForcedRecord::from_table(table, axis, angles, None)?;
    let options = ForcedOptions {
        axis,
        alpha0: None,
        cycles: CycleSelection::Last,
        units: AngleUnit::Rad,
        reference: None,
        frequency_hz: None,
    };
    fit_forced(&record, &options)
}

/// Every `k`-th sample (and the last) so that about `rows` remain.
fn thinned(trajectory: Trajectory, rows: usize) -> Trajectory {
    let n = trajectory.samples.len();
    let stride = n.div_ceil(rows.max(2)).max(1);
    if stride == 1 {
        return trajectory;
    }
    let last = n - 1;
    Trajectory {
        samples: trajectory
            .samples
            .into_iter()
            .enumerate()
            .filter(|(i, _)| i % stride == 0 || *i == last)
            .map(|(_, s)| s)
            .collect(),
    }
}

/// One response from trim.
fn response(
    aircraft: &Aircraft,
    input: Option<&str>,
    gust: Option<LateralGust>,
) -> Result<(ResponseRun, Trajectory)> {
    let mut scenario = Scenario::new(aircraft.clone());
    scenario.start_from_trim = true;
    scenario.options.duration = RESPONSE_DURATION_S;
    scenario.options.dt = RESPONSE_DT_S;
    let mut disturbance = String::new();
    if let Some(spec) = input {
        scenario
            .schedule
            .signals
            .push(InputSignal::parse_short(spec)?);
        disturbance = format!("input {spec}");
    }
    if let Some(g) = gust {
        scenario.wind = g.wind(aircraft.condition.speed)?;
        disturbance = "lateral 1 − cos gust, 3 m/s peak, 2 s, from t = 1 s".to_string();
    }
    let result = scenario
        .run()
        .map_err(|e| Error::Numerical(format!("{disturbance}: {e}")))?;
    let summary = simulation_summary(&result.trajectory, result.trim)?;
    Ok((
        ResponseRun {
            disturbance,
            summary,
        },
        thinned(result.trajectory, RESPONSE_ROWS),
    ))
}

/// Computes every section of the report of `aircraft` (read from `source`). `progress` is
/// called with a short stage name before each of the [`REPORT_STAGES`] stages.
pub fn stability_report(
    aircraft: &Aircraft,
    source: &AircraftSource,
    options: &ReportOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<StabilityReportRun> {
    let mut notes = Vec::new();
    progress("trim");
    let trim = trim_report(aircraft, 0.0)?;
    progress("modes");
    let modes = modes_report(aircraft, &options.modes)?;
    progress("frequency responses");
    let mut bode = Vec::new();
    for (input, output) in REPORT_CHANNELS {
        let o = BodeOptions {
            input: input.into(),
            output: output.into(),
            points: BODE_POINTS,
            omega_min_rad_s: None,
            omega_max_rad_s: None,
        };
        match bode_report(aircraft, &o) {
            Ok(b) => bode.push(b),
            Err(e) => notes.push(format!("Bode {input} → {output} left out: {e}")),
        }
    }
    progress("3-2-1-1 responses");
    let mut responses = Vec::new();
    let mut response_trajectories = Vec::new();
    for (surface, amplitude, unit, start) in MANOEUVRES {
        let spec = format!("{surface}:3211:{amplitude}:{unit}:{start}");
        let (run, trajectory) = response(aircraft, Some(&spec), None)?;
        responses.push(run);
        response_trajectories.push(trajectory);
    }
    progress("lateral gust");
    let (gust, gust_trajectory) = response(aircraft, None, Some(REPORT_GUST))?;
    progress("Dutch roll");
    let dutch = dutch_roll_report(
        aircraft,
        &DutchRollOptions {
            crosswinds: vec![REPORT_CROSSWIND],
            duration_s: 30.0,
            dt_s: 0.01,
            ..DutchRollOptions::default()
        },
    )?;
    progress("records");
    let (mut derivatives, derivative_notes) = derivative_table(aircraft, source);
    let mut records = Vec::new();
    let mut record_tables = Vec::new();
    for r in &options.records {
        let table = Table::read(&r.path)?;
        let fit = fit_record(&table, r.angles)?;
        let file = r.path.display().to_string();
        derivatives.extend(fit_entries(&file, &fit));
        records.push(RecordFit { file, fit });
        record_tables.push(table);
    }
    progress("document");
    let m = &aircraft.mass;
    let source_text = match source {
        AircraftSource::File(f) => f.clone(),
        AircraftSource::Lattice { geometry, mass, .. } => {
            format!("geometry {geometry} + mass {}", mass.display())
        }
    };
    Ok(StabilityReportRun {
        report: StabilityReport {
            dynstab_version: env!("CARGO_PKG_VERSION"),
            aircraft: AircraftSummary {
                name: aircraft.name.clone(),
                source: source_text,
                aero_model: aircraft.aero.kind().to_string(),
                area_m2: aircraft.reference.area,
                span_m: aircraft.reference.span,
                chord_m: aircraft.reference.chord,
                mass_kg: m.mass,
                inertia_kg_m2: [m.Ixx, m.Iyy, m.Izz, m.Ixz],
                xcg: aircraft.xcg(),
                condition: aircraft.condition,
            },
            derivatives,
            derivative_notes,
            trim,
            modes,
            bode,
            responses,
            gust,
            dutch_roll: dutch.report,
            records,
            notes,
            units: "SI and radians throughout (each sub-document states its own units); \
                    derivatives per radian, rates nondimensional (docs/conventions.md)",
        },
        response_trajectories,
        gust_trajectory,
        dutch_roll_response: dutch.response,
        record_tables,
        record_angles: options.records.iter().map(|r| r.angles).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_report_holds_the_documents_of_the_single_commands() {
        let ac = Aircraft::load_named_or_file("navion").unwrap();
        let mut stages = Vec::new();
        let run = stability_report(
            &ac,
            &AircraftSource::File("navion".into()),
            &ReportOptions::default(),
            &mut |s| stages.push(s.to_string()),
        )
        .unwrap();
        assert_eq!(stages.len() as u64, REPORT_STAGES);
        let r = &run.report;
        // The same documents as `modes` and `trim` give on their own.
        assert_eq!(
            r.modes,
            modes_report(&ac, &ModesOptions::default()).unwrap()
        );
        assert_eq!(r.trim, trim_report(&ac, 0.0).unwrap());
        assert_eq!(r.bode.len(), REPORT_CHANNELS.len());
        assert_eq!(r.responses.len(), 3);
        assert_eq!(run.response_trajectories.len(), 3);
        assert!(run.response_trajectories[0].samples.len() <= RESPONSE_ROWS + 2);
        // The file's derivatives, each with its unit and provenance.
        let cma = r.derivatives.iter().find(|d| d.name == "Cm_alpha").unwrap();
        assert_eq!(cma.value, ac.aero.linear().unwrap().Cm_alpha);
        assert_eq!(cma.unit, "1/rad");
        assert_eq!(cma.provenance, "file: navion");
        assert_eq!(derivative_unit("Cl_p"), "per pb/2V");
        // The elevator 3-2-1-1 moves the pitch rate; the rudder one the yaw rate.
        assert!(r.responses[0].summary.peak_rates_rad_s[1] > 1e-3);
        assert!(r.responses[2].summary.peak_rates_rad_s[2] > 1e-3);
    }
}
