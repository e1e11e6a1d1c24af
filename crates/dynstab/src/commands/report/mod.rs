//! `dynstab report`: every analysis of one aircraft at one condition in one document: the
//! derivatives with their provenance, trim, modes graded against MIL-F-8785C, the frequency
//! responses of the key channels, 3-2-1-1 responses on each axis and to a lateral gust, the
//! Dutch roll under a crosswind step, and the fits of any records. It is assembled from the
//! other commands' documents ([`trim_report`], [`modes_report`], [`bode_report`],
//! [`dutch_roll_report`],
//! [`simulation_summary_of`](crate::commands::simulate::simulation_summary_of), the
//! forced-oscillation fit), computed here once; the HTML page (`report::html`) only lays them
//! out.

use std::path::{Path, PathBuf};

#[cfg(feature = "plot")]
pub mod html;
#[cfg(feature = "plot")]
pub mod markdown;

use serde::{Deserialize, Serialize};

use super::bode::{BodeOptions, BodeReport, bode_report};
use super::dutch_roll::{
    Crosswind, DutchRollOptions, DutchRollReport, LateralGust, dutch_roll_report,
};
use super::input::{AircraftInput, LoadedAircraft};
use super::modes::{
    ModesOptions, ModesReport, UncertaintyOptions, modes_report, modes_uncertainty,
};
use super::simulate::{SimulationSummary, simulation_report};
use super::trim::{TrimReport, trim_report};
use super::{CommandOutput, json_value};
use crate::aero::vlm::{Analysis, StripLoad};
use crate::aero::{
    AeroInput, Aerodynamics, BETADOT_NAMES, Coefficients, Controls, DERIVATIVE_NAMES,
    LinearDerivatives,
};
use crate::aircraft::{Aircraft, FlightCondition};
use crate::dynamics::ensemble::{
    MemberEnd, TrajectoryBand, sample_derivative_sets, trajectory_band,
};
use crate::dynamics::{Attitude, InputSignal, RigidBody, Trajectory};
use crate::error::{Error, Result, ResultExt};
use crate::estimate::AngleUnit;
use crate::estimate::forced::{
    Axis, CycleSelection, ForcedFit, ForcedOptions, ForcedRecord, ReferenceFlow, fit_forced,
};
use crate::geometry::Geometry;
use crate::geometry::lattice::Lattice;
use crate::io::table::Table;
use crate::linear::BodePoint;
use crate::linear::dutch_roll::DutchRollResponse;
use crate::linear::frequency_bands::frequency_band;
use crate::report::mode_shapes::Outline;
use crate::scenario::Scenario;
use crate::sweep::DEPARTURE_ANGLE_DEG;
use crate::trim::{Trim, TrimTarget};
use crate::validity::Warnings;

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

/// Most draws flown per response band (`report --samples`): 20-s 6-DOF runs cost ~1 ms
/// each, so four responses of 200 members stay around a second on 2 cores.
const REPORT_RESPONSE_SAMPLES: usize = 200;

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
    /// Propagation of the derivatives' standard errors (first order always when the aircraft
    /// has them; the Monte Carlo with `samples`).
    pub uncertainty: UncertaintyOptions,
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
    /// Its standard error (the aircraft's `[aero.uncertainty]`, a fit's), same unit; left
    /// out of the JSON when it has none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub standard_error: Option<f64>,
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

/// One simulated response. A run that fails (the integration stops: airspeed out of range,
/// flow from behind, a non-finite state) is kept as a flagged result, never an abort of the
/// report: `summary` is then absent and `failure` says why; a run that flies through a
/// departure keeps its summary and `departure` says where it departed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResponseRun {
    /// What was applied (an input short form or the gust).
    pub disturbance: String,
    /// Peaks and final values (with the run's validity warnings), absent when the run failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub summary: Option<SimulationSummary>,
    /// Why the run stopped, when it did (its figure is then left out).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
    /// The first time |α| or |β| passed [`DEPARTURE_ANGLE_DEG`], when it did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub departure: Option<String>,
}

impl ResponseRun {
    /// The run's flags (failure and departure), for the page and the CLI.
    pub fn flags(&self) -> Vec<String> {
        let mut flags = Vec::new();
        if let Some(f) = &self.failure {
            flags.push(format!("{}: the run failed: {f}", self.disturbance));
        }
        if let Some(d) = &self.departure {
            flags.push(format!("{}: {d}", self.disturbance));
        }
        flags
    }
}

/// The resonant peak of a frequency response: the largest |G| at a local maximum strictly
/// inside the frequency range (higher than or level with the point below it and higher than
/// the point above it). A response that only falls from its low-frequency asymptote (the DC
/// gain, the largest |G| of most channels) or only rises to the top of the range has none,
/// so the peak is never the asymptote at an end of the range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ResonantPeak {
    /// Angular frequency of the peak, rad/s.
    pub omega_rad_s: f64,
    /// |G| at the peak, dB.
    pub magnitude_db: f64,
    /// |G| at the peak above |G| at the lowest frequency of the range, dB.
    pub above_low_frequency_db: f64,
}

/// The [`ResonantPeak`] of `response`, if it has one.
pub fn resonant_peak(response: &[BodePoint]) -> Option<ResonantPeak> {
    let first = response.first()?;
    response
        .windows(3)
        .filter(|w| {
            w[1].magnitude.is_finite()
                && w[1].magnitude >= w[0].magnitude
                && w[1].magnitude > w[2].magnitude
        })
        .map(|w| w[1])
        .max_by(|a, b| a.magnitude.total_cmp(&b.magnitude))
        .map(|p| ResonantPeak {
            omega_rad_s: p.omega_rad_s,
            magnitude_db: p.magnitude_db,
            above_low_frequency_db: p.magnitude_db - first.magnitude_db,
        })
}

/// One channel of the report's Bode section: the `bode` command's document (its keys at the
/// top level of the JSON object) and the resonant peak.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodeChannel {
    /// The `bode` document of the channel (its `peak` is the largest |G| of the range).
    #[serde(flatten)]
    pub document: BodeReport,
    /// The resonant peak away from DC ([`ResonantPeak`]), when there is one.
    pub resonant_peak: Option<ResonantPeak>,
}

/// A fitted damping derivative beside the aircraft's own.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DampingComparison {
    /// The combined derivative, e.g. `Cm_q+Cm_alphadot` (per rad of the nondimensional rate).
    pub name: String,
    /// The record's value, nondimensional (per rad of qc/2V, pb/2V or rb/2V).
    pub fitted: f64,
    /// The aircraft's value of the same combination (its derivative table), when it has one.
    pub aircraft: Option<f64>,
    /// What the aircraft's value is made of and the α0 used for the β̇ terms.
    pub aircraft_terms: String,
}

/// One fitted record.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordFit {
    /// The CSV file.
    pub file: String,
    /// The fit, rates nondimensional with the aircraft's reference speed and length.
    pub fit: ForcedFit,
    /// The speed and length the rates are made nondimensional with: V0 of the aircraft's
    /// condition, c (pitch) or b (roll, yaw).
    pub reference_speed_m_s: f64,
    /// The reference length, m.
    pub reference_length_m: f64,
    /// The fitted damping derivatives beside the aircraft's.
    pub damping: Vec<DampingComparison>,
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
    pub bode: Vec<BodeChannel>,
    /// The 3-2-1-1 responses, one per axis.
    pub responses: Vec<ResponseRun>,
    /// The response to [`REPORT_GUST`].
    pub gust: ResponseRun,
    /// The 2-DOF Dutch roll under [`REPORT_CROSSWIND`] (`null` with a note when it could not
    /// be computed).
    pub dutch_roll: Option<DutchRollReport>,
    /// The fitted records.
    pub records: Vec<RecordFit>,
    /// The identification from the flight record (`--flight`), when given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flight: Option<super::identify::IdentifyDocument>,
    /// Every validity warning of every section (docs/validity.md), each once, in the order
    /// found: the aircraft's, trim's, the modes', the responses' and the Dutch roll's.
    #[serde(skip_serializing_if = "Warnings::is_empty")]
    pub warnings: Warnings,
    /// Remarks (channels or sections left out, runs that failed or departed, and why).
    pub notes: Vec<String>,
    /// Units of the document.
    pub units: &'static str,
}

/// The document with the time histories and records its figures are drawn from.
#[derive(Debug, Clone)]
pub struct StabilityReportRun {
    /// The document.
    pub report: StabilityReport,
    /// Trajectories of `report.responses`, in order (thinned to about 500 rows; `None` for a
    /// run that failed).
    pub response_trajectories: Vec<Option<Trajectory>>,
    /// Trajectory of `report.gust` (`None` when it failed).
    pub gust_trajectory: Option<Trajectory>,
    /// With `--samples`: the 5/50/95 % band of each response over the derivatives' draws
    /// (in `response_trajectories`' order, then the gust's), at the thinned rows; empty
    /// otherwise. Kept out of the JSON document (it is drawn, not tabulated).
    pub response_bands: Vec<Option<TrajectoryBand>>,
    /// The Dutch-roll time history (`None` when it could not be computed).
    pub dutch_roll_response: Option<DutchRollResponse>,
    /// The tables of the fitted records, in order.
    pub record_tables: Vec<Table>,
    /// The angle unit of each record's columns, in order.
    pub record_angles: Vec<AngleUnit>,
    /// For a geometry input: what the page's geometry section draws (`None` for an aircraft
    /// file or a built-in aircraft, which have no geometry).
    pub geometry: Option<GeometryViews>,
    /// The identification of `--flight` with its time histories (`None` without one).
    pub flight: Option<super::identify::IdentifyOutcome>,
    /// The outline the mode-shape animations move: the geometry's lattice for a geometry
    /// input ([`run`] sets it), a generic one from the span and chord otherwise.
    pub mode_outline: Outline,
}

/// What the report draws of a geometry input: the geometry as its file gives it (controls
/// undeflected), its lattice, the CG and the trimmed lattice's span loading.
#[derive(Debug, Clone)]
pub struct GeometryViews {
    /// The geometry as read.
    pub geometry: Geometry,
    /// Its lattice (the same discretisation the analysis used).
    pub lattice: Lattice,
    /// The mass file's CG in the geometry's length unit (body axes).
    pub cg: [f64; 3],
    /// Metres per geometry length unit (the mass file's Lunit).
    pub length_unit_m: f64,
    /// The spanwise loading of the trimmed lattice (at the trim α and elevator).
    pub span_loading: Vec<StripLoad>,
}

impl GeometryViews {
    /// The views of the geometry input `input` (a geometry file or built-in with a mass file),
    /// whose trimmed lattice analysis is `trimmed`.
    fn load(input: &AircraftInput, trimmed: &Analysis) -> Result<Option<GeometryViews>> {
        let Some(mass_path) = &input.mass else {
            return Ok(None);
        };
        let geometry = crate::io::load_geometry(&input.aircraft)?;
        let mass = crate::io::avl::read_mass(mass_path)?;
        let lattice = Lattice::build(&geometry)?;
        let unit = mass.length_unit;
        Ok(Some(GeometryViews {
            geometry,
            lattice,
            cg: mass.cg.map(|c| c / unit),
            length_unit_m: unit,
            span_loading: trimmed.span_loading.clone(),
        }))
    }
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
    /// Flight-test record to identify the aircraft's derivatives from (`dynstab identify`'s
    /// record, output error with its defaults): the page adds measured against identified
    /// responses, residuals and the estimates with their bounds.
    pub flight: Option<PathBuf>,
    /// Monte Carlo over the derivatives' standard errors (`samples`, `seed`).
    #[serde(flatten)]
    pub uncertainty: UncertaintyOptions,
}

impl Default for ReportRequest {
    fn default() -> Self {
        ReportRequest {
            aircraft: AircraftInput::default(),
            grading: ModesOptions::default(),
            record: Vec::new(),
            record_angles: AngleUnit::Deg,
            flight: None,
            uncertainty: UncertaintyOptions::default(),
        }
    }
}

impl ReportRequest {
    /// The files the report reads.
    pub fn files(&self) -> Vec<PathBuf> {
        let mut files = self.aircraft.files();
        files.extend(self.record.iter().cloned());
        files.extend(self.flight.iter().cloned());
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

impl ReportOutcome {
    /// The self-contained HTML page of the report (what `dynstab report` writes), without
    /// writing a file.
    #[cfg(feature = "plot")]
    pub fn html(&self) -> Result<String> {
        html::stability_report_html(&self.run)
    }

    /// Writes the HTML page to `path`, atomically and never over one of `inputs`; returns its
    /// text.
    #[cfg(feature = "plot")]
    pub fn write(&self, path: &Path, inputs: &[&Path]) -> Result<String> {
        let page = self.html()?;
        crate::files::write_text(path, inputs, &page)?;
        Ok(page)
    }

    /// The line `dynstab report` prints once it has written the page (`html_bytes` long) to
    /// `path`: `wrote PATH (N kB): ` then [`CommandOutput::text`].
    pub fn text_written_to(&self, path: &Path, html_bytes: usize) -> String {
        format!(
            "wrote {} ({} kB): {}",
            path.display(),
            html_bytes.div_ceil(1024),
            self.text()
        )
    }
}

/// `dynstab report` prints only the line about the page it wrote, so `text()` is that line's
/// summary, `NAME — N modes, N Bode channels, N responses, N records` (the gust response
/// counted with the 3-2-1-1 ones); the CLI's line is [`ReportOutcome::text_written_to`].
/// `json()` is the report document, the JSON the page embeds as `script#dynstab-data`; the
/// notes are the aircraft's then the report's (sections left out, runs that failed or
/// departed); the warnings the report's.
impl CommandOutput for ReportOutcome {
    fn json(&self) -> Result<serde_json::Value> {
        json_value(&self.run.report)
    }

    fn text(&self) -> String {
        let r = &self.run.report;
        format!(
            "{} — {} modes, {} Bode channels, {} responses, {} records\n",
            self.loaded.aircraft.name,
            r.modes.modes.len(),
            r.bode.len(),
            r.responses.len() + 1,
            r.records.len()
        )
    }

    fn notes(&self) -> Vec<String> {
        let r = &self.run.report;
        self.loaded.notes.iter().chain(&r.notes).cloned().collect()
    }

    fn warnings(&self) -> Vec<String> {
        self.run.report.warnings.as_slice().to_vec()
    }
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
        uncertainty: request.uncertainty,
    };
    let mut run = stability_report(&loaded.aircraft, &source, &options, progress)
        .context_with(|| format!("computing the report of '{}'", loaded.aircraft.name))?;
    if let Some(built) = &loaded.geometry {
        let views = GeometryViews::load(&request.aircraft, &built.trim.analysis)
            .context_with(|| format!("the geometry views of '{}'", request.aircraft.aircraft))?;
        if let Some(v) = &views {
            let cg_m = v.cg.map(|c| c * v.length_unit_m);
            run.mode_outline = Outline::from_lattice(&v.lattice, v.length_unit_m, cg_m);
        }
        run.geometry = views;
    }
    if let Some(flight) = &request.flight {
        let identified = super::identify::run(&super::identify::IdentifyRequest {
            flight: flight.clone().into(),
            aircraft: request.aircraft.clone(),
            ..super::identify::IdentifyRequest::default()
        })
        .context_with(|| format!("identifying from the flight record '{}'", flight.display()))?;
        run.report.flight = Some(identified.document.clone());
        run.flight = Some(identified);
    }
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

/// Central-difference steps of [`linearised_derivatives`]: 1e-4 rad in the angles and
/// deflections, 1e-4 in the nondimensional rates and û. Small against the breakpoint spacing
/// of the tables (the F-16's are 5° in α and β, Stevens & Lewis Table 3.5-1), so the slope is
/// the local one (the mean of the two sides at a breakpoint); large against the round-off of
/// coefficients near 1 (ε/h ≈ 2e-12).
const LINEARISATION_STEP: f64 = 1e-4;

/// The nondimensional derivatives of a non-linear aerodynamic model at the trim `trim`
/// (α0, δe0, Mach and throttle of the trim, no rates): central differences of the coefficients
/// about the CG (what the equations of motion and `modes` linearise; Cm and Cn transferred
/// from the model's moment reference point), per radian, rates nondimensional (p̂ = pb/2V,
/// q̂ = qc/2V, r̂ = rb/2V, û = ΔV/V0; docs/conventions.md); the α̇ terms are the model's own
/// (it is affine in α̇̂). Longitudinal coefficients (CL, CD, Cm) against α, q̂, û, δe and α̇̂,
/// lateral ones (CY, Cl, Cn) against β, p̂, r̂, δa and δr; the values at trim as `CL`, `CD`,
/// `Cm` (Cm ≈ 0 at trim, a check).
fn linearised_derivatives(aircraft: &Aircraft, trim: &Trim) -> Result<Vec<(String, f64)>> {
    let body = RigidBody::new(aircraft, aircraft.aero.clone(), 0.0);
    let base = AeroInput {
        alpha: trim.alpha,
        beta: 0.0,
        p_hat: 0.0,
        q_hat: 0.0,
        r_hat: 0.0,
        u_hat: (trim.speed - aircraft.condition.speed) / aircraft.condition.speed,
        mach: trim.speed / body.speed_of_sound(trim.altitude),
        controls: Controls {
            elevator: trim.elevator,
            throttle: trim.throttle.unwrap_or(0.0),
            ..Controls::default()
        },
    };
    let h = LINEARISATION_STEP;
    let at = |f: &dyn Fn(&mut AeroInput, f64)| -> Coefficients {
        let (mut plus, mut minus) = (base, base);
        f(&mut plus, h);
        f(&mut minus, -h);
        let (cp, cm) = (
            body.coefficients_about_cg(&plus).base,
            body.coefficients_about_cg(&minus).base,
        );
        cp.add_scaled(&cm, -1.0)
    };
    let slope = |c: Coefficients| -> Coefficients {
        Coefficients::default().add_scaled(&c, 1.0 / (2.0 * h))
    };
    let trimmed = body.coefficients_about_cg(&base);
    let longitudinal = |c: &Coefficients| [("CL", c.lift), ("CD", c.drag), ("Cm", c.pitch)];
    let lateral = |c: &Coefficients| [("CY", c.side), ("Cl", c.roll), ("Cn", c.yaw)];
    let mut out: Vec<(String, f64)> = longitudinal(&trimmed.base)
        .into_iter()
        .map(|(n, v)| (n.to_string(), v))
        .collect();
    type Perturb = fn(&mut AeroInput, f64);
    let long_vars: [(&str, Perturb); 4] = [
        ("alpha", |i, d| i.alpha += d),
        ("q", |i, d| i.q_hat += d),
        ("u", |i, d| i.u_hat += d),
        ("de", |i, d| i.controls.elevator += d),
    ];
    for (var, f) in long_vars {
        for (c, v) in longitudinal(&slope(at(&f))) {
            out.push((format!("{c}_{var}"), v));
        }
    }
    for (c, v) in longitudinal(&trimmed.per_alphadot_hat) {
        out.push((format!("{c}_alphadot"), v));
    }
    let lat_vars: [(&str, Perturb); 5] = [
        ("beta", |i, d| i.beta += d),
        ("p", |i, d| i.p_hat += d),
        ("r", |i, d| i.r_hat += d),
        ("da", |i, d| i.controls.aileron += d),
        ("dr", |i, d| i.controls.rudder += d),
    ];
    for (var, f) in lat_vars {
        for (c, v) in lateral(&slope(at(&f))) {
            out.push((format!("{c}_{var}"), v));
        }
    }
    if let Some((name, _)) = out.iter().find(|(_, v)| !v.is_finite()) {
        return Err(Error::Numerical(format!(
            "the {} aerodynamic model's {name} at trim is not finite",
            aircraft.aero.kind()
        )));
    }
    Ok(out)
}

/// The derivative table of `aircraft` with the provenance of each value; a non-linear model
/// gives the derivatives of its linearisation at the level trim `trim`.
fn derivative_table(
    aircraft: &Aircraft,
    source: &AircraftSource,
    trim: &Trim,
) -> (Vec<DerivativeEntry>, Vec<String>) {
    let Aerodynamics::Linear(d) = &aircraft.aero else {
        let kind = aircraft.aero.kind();
        return match linearised_derivatives(aircraft, trim) {
            Ok(values) => (
                values
                    .into_iter()
                    .map(|(name, value)| DerivativeEntry {
                        unit: if matches!(name.as_str(), "CL" | "CD" | "Cm") {
                            "–".to_string()
                        } else {
                            derivative_unit(&name).to_string()
                        },
                        name,
                        value,
                        provenance: "linearisation at trim".to_string(),
                        standard_error: None,
                    })
                    .collect(),
                vec![format!(
                    "the {kind} aerodynamic model has no constant derivatives: these are its \
                     derivatives at the level trim (α = {:.3}°, δe = {:.3}°, Mach {:.3}), \
                     central differences of ±{LINEARISATION_STEP} about the CG (moments \
                     transferred from the model's reference point); CL, CD, Cm are the values \
                     at trim; valid for small perturbations only",
                    trim.alpha.to_degrees(),
                    trim.elevator.to_degrees(),
                    trim.speed
                        / RigidBody::new(aircraft, aircraft.aero.clone(), 0.0)
                            .speed_of_sound(trim.altitude)
                )],
            ),
            Err(e) => (
                Vec::new(),
                vec![format!(
                    "the {kind} aerodynamic model has no constant derivatives and its \
                     linearisation at trim failed ({e}); the dimensional derivatives at trim \
                     are in the modes document"
                )],
            ),
        };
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
            let sigma = aircraft.uncertainty.sigma(name);
            DerivativeEntry {
                name: name.to_string(),
                value,
                unit: derivative_unit(name).to_string(),
                provenance,
                standard_error: (sigma > 0.0).then_some(sigma),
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
            standard_error: Some(c.stderr_in_phase),
        });
        rows.push(DerivativeEntry {
            name: c.out_of_phase_name.clone(),
            value: c.out_of_phase,
            unit: fit.units.out_of_phase.clone(),
            provenance: format!("fit: {file}"),
            standard_error: Some(c.stderr_out_of_phase),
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

/// Fits one record as `dynstab fit forced FILE --axis AXIS --units rad --speed V
/// --length L` does (the last complete cycle; radians, rates nondimensional with `reference`).
fn fit_record(
    table: &Table,
    axis: Axis,
    angles: AngleUnit,
    reference: ReferenceFlow,
) -> Result<ForcedFit> {
    let record = ForcedRecord::from_table(table, axis, angles, None)?;
    let options = ForcedOptions {
        axis,
        alpha0: None,
        cycles: CycleSelection::Last,
        units: AngleUnit::Rad,
        reference: Some(reference),
        frequency_hz: None,
    };
    fit_forced(&record, &options)
}

/// The record's damping derivatives beside the same combinations of the aircraft's table
/// (`derivatives`, the file's values or the linearisation's at trim): pitch Cx_q + Cx_alphadot
/// (θ̇ = q + α̇ for a pitching oscillation about a body axis), roll Cx_p + Cx_betadot·sin α0,
/// yaw Cx_r − Cx_betadot·cos α0 (docs/conventions.md, forced oscillation), with α0 the trim
/// angle of attack `alpha0` (rad).
fn damping_comparison(
    fit: &ForcedFit,
    derivatives: &[DerivativeEntry],
    alpha0: f64,
) -> Vec<DampingComparison> {
    let value = |name: &str| derivatives.iter().find(|d| d.name == name).map(|d| d.value);
    fit.coefficients
        .iter()
        .map(|(c, f)| {
            let (rate, name, factor, terms) = match fit.axis {
                Axis::Pitch => (
                    format!("{c}_q"),
                    format!("{c}_alphadot"),
                    1.0,
                    format!("{c}_q + {c}_alphadot"),
                ),
                Axis::Roll => (
                    format!("{c}_p"),
                    format!("{c}_betadot"),
                    alpha0.sin(),
                    format!(
                        "{c}_p + {c}_betadot·sin α0, α0 = {:.3}° (trim)",
                        alpha0.to_degrees()
                    ),
                ),
                Axis::Yaw => (
                    format!("{c}_r"),
                    format!("{c}_betadot"),
                    -alpha0.cos(),
                    format!(
                        "{c}_r − {c}_betadot·cos α0, α0 = {:.3}° (trim)",
                        alpha0.to_degrees()
                    ),
                ),
            };
            // The rate term is what the table must have; a missing α̇ or β̇ term is zero (the
            // table lists them only when the model has them).
            let aircraft = value(&rate).map(|r| r + factor * value(&name).unwrap_or(0.0));
            DampingComparison {
                name: f.out_of_phase_name.clone(),
                fitted: f.out_of_phase,
                aircraft,
                aircraft_terms: terms,
            }
        })
        .collect()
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

/// The first sample where |α| or |β| passed [`DEPARTURE_ANGLE_DEG`] (the threshold `sweep`
/// calls a departure), described.
fn departure(trajectory: &Trajectory) -> Option<String> {
    let limit = DEPARTURE_ANGLE_DEG.to_radians();
    trajectory
        .samples
        .iter()
        .find(|s| s.air.alpha.abs() > limit || s.air.beta.abs() > limit)
        .map(|s| {
            format!(
                "departed: |α| or |β| passed {DEPARTURE_ANGLE_DEG}° at t = {:.2} s (α = {:.1}°, \
                 β = {:.1}°); the derivative model describes nothing past it",
                s.t,
                s.air.alpha.to_degrees(),
                s.air.beta.to_degrees()
            )
        })
}

/// One response from trim, with the quaternion attitude (the report's runs must fly through
/// θ = ±90°, where Euler angles are singular, whatever the simulator's default). A run that
/// fails is returned flagged, without a trajectory, never as an error: the rest of the report
/// is written (issue 22, item 15).
fn response(
    aircraft: &Aircraft,
    input: Option<&str>,
    gust: Option<LateralGust>,
    members: Option<&[LinearDerivatives]>,
    seed: u64,
) -> (ResponseRun, Option<Trajectory>, Option<TrajectoryBand>) {
    let mut disturbance = String::new();
    let attempt = || -> Result<(SimulationSummary, Trajectory, Scenario)> {
        let mut scenario = Scenario::new(aircraft.clone());
        scenario.start_from_trim = true;
        scenario.options.duration = RESPONSE_DURATION_S;
        scenario.options.dt = RESPONSE_DT_S;
        scenario.options.attitude = Attitude::Quaternion;
        if let Some(spec) = input {
            scenario
                .schedule
                .signals
                .push(InputSignal::parse_short(spec)?);
        }
        if let Some(g) = gust {
            scenario.wind = g.wind(aircraft.condition.speed)?;
        }
        let result = scenario.run()?;
        let summary = simulation_report(&scenario, &result)?;
        Ok((summary, result.trajectory, scenario))
    };
    if let Some(spec) = input {
        disturbance = format!("input {spec}");
    }
    if gust.is_some() {
        disturbance = "lateral 1 − cos gust, 3 m/s peak, 2 s, from t = 1 s".to_string();
    }
    match attempt() {
        Ok((summary, trajectory, scenario)) => {
            let departure = departure(&trajectory);
            let thin = thinned(trajectory, RESPONSE_ROWS);
            // A band that cannot be drawn leaves the nominal response as it is.
            let band = members.and_then(|m| {
                trajectory_band(aircraft, &thin, m, seed, |member, sink| {
                    scenario.run_streaming(member, sink).map(|end| MemberEnd {
                        departed: end.departure.is_some(),
                        stopped: end.stop.is_some(),
                    })
                })
                .ok()
            });
            (
                ResponseRun {
                    disturbance,
                    summary: Some(summary),
                    failure: None,
                    departure,
                },
                Some(thin),
                band,
            )
        }
        Err(e) => (
            ResponseRun {
                disturbance,
                summary: None,
                failure: Some(e.to_string()),
                departure: None,
            },
            None,
            None,
        ),
    }
}

/// Computes every section of the report of `aircraft` (read from `source`). `progress` is
/// called with a short stage name before each of the [`REPORT_STAGES`] stages.
///
/// Trim and the modes are needed by every other section and their failure is an error; a
/// Bode channel, a response or the Dutch roll that cannot be computed is left out with a note
/// (and a response that fails or departs is flagged in its section), so a report is always
/// written for an aircraft that trims.
pub fn stability_report(
    aircraft: &Aircraft,
    source: &AircraftSource,
    options: &ReportOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<StabilityReportRun> {
    let mut notes = Vec::new();
    let mut warnings = Warnings::new();
    if let Some(d) = aircraft.density_warning() {
        warnings.push(d);
    }
    progress("trim");
    let trim = trim_report(aircraft, 0.0)?;
    warnings.extend(&trim.warnings);
    progress("modes");
    let mut modes = modes_report(aircraft, &options.modes)?;
    modes.uncertainty = modes_uncertainty(aircraft, &options.modes, &options.uncertainty)?;
    warnings.extend(&modes.warnings);
    // The draws of --samples, shared by the Bode and response bands (the modes' Monte Carlo
    // draws the same ones from the same seed).
    let members = match options.uncertainty.samples {
        Some(n) => Some(sample_derivative_sets(
            aircraft,
            n,
            options.uncertainty.seed,
        )?),
        None => None,
    };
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
            Ok(mut b) => {
                if let Some(m) = &members {
                    let target = TrimTarget::level(aircraft);
                    let seed = options.uncertainty.seed;
                    match frequency_band(aircraft, &target, input, output, &b.response, m, seed) {
                        Ok(band) => b.band = Some(band),
                        Err(e) => notes.push(format!("Bode {input} → {output}: no band: {e}")),
                    }
                }
                bode.push(BodeChannel {
                    resonant_peak: resonant_peak(&b.response),
                    document: b,
                })
            }
            Err(e) => notes.push(format!("Bode {input} → {output} left out: {e}")),
        }
    }
    progress("3-2-1-1 responses");
    let mut responses = Vec::new();
    let mut response_trajectories = Vec::new();
    let mut response_bands = Vec::new();
    let response_members = match &members {
        Some(m) if m.len() > REPORT_RESPONSE_SAMPLES => {
            notes.push(format!(
                "the responses' bands use the first {REPORT_RESPONSE_SAMPLES} of the {} samples (the modes and Bode bands use all)",
                m.len()
            ));
            Some(&m[..REPORT_RESPONSE_SAMPLES])
        }
        Some(m) => Some(&m[..]),
        None => None,
    };
    let seed = options.uncertainty.seed;
    for (surface, amplitude, unit, start) in MANOEUVRES {
        let spec = format!("{surface}:3211:{amplitude}:{unit}:{start}");
        let (run, trajectory, band) = response(aircraft, Some(&spec), None, response_members, seed);
        responses.push(run);
        response_trajectories.push(trajectory);
        response_bands.push(band);
    }
    progress("lateral gust");
    let (gust, gust_trajectory, gust_band) =
        response(aircraft, None, Some(REPORT_GUST), response_members, seed);
    response_bands.push(gust_band);
    response_bands.retain(|_| members.is_some());
    for run in responses.iter().chain(std::iter::once(&gust)) {
        notes.extend(run.flags());
        if let Some(s) = &run.summary {
            warnings.extend(&s.warnings);
        }
    }
    progress("Dutch roll");
    let dutch = match dutch_roll_report(
        aircraft,
        &DutchRollOptions {
            crosswinds: vec![REPORT_CROSSWIND],
            duration_s: 30.0,
            dt_s: 0.01,
            ..DutchRollOptions::default()
        },
    ) {
        Ok(d) => {
            warnings.extend(&d.report.warnings);
            Some(d)
        }
        Err(e) => {
            notes.push(format!("Dutch roll under a crosswind step left out: {e}"));
            None
        }
    };
    progress("records");
    let (mut derivatives, derivative_notes) = derivative_table(aircraft, source, &modes.trim);
    let mut records = Vec::new();
    let mut record_tables = Vec::new();
    for r in &options.records {
        let table = Table::read(&r.path)?;
        let axis = record_axis(&table)?;
        let reference = ReferenceFlow {
            speed: aircraft.condition.speed,
            length: match axis {
                Axis::Pitch => aircraft.reference.chord,
                Axis::Roll | Axis::Yaw => aircraft.reference.span,
            },
        };
        let fit = fit_record(&table, axis, r.angles, reference)
            .context_with(|| format!("fitting the record '{}'", r.path.display()))?;
        let file = r.path.display().to_string();
        let damping = damping_comparison(&fit, &derivatives, modes.trim.alpha);
        derivatives.extend(fit_entries(&file, &fit));
        records.push(RecordFit {
            file,
            fit,
            reference_speed_m_s: reference.speed,
            reference_length_m: reference.length,
            damping,
        });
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
    let (dutch_roll, dutch_roll_response) = match dutch {
        Some(d) => (Some(d.report), Some(d.response)),
        None => (None, None),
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
            dutch_roll,
            records,
            flight: None,
            warnings,
            notes,
            units: "SI and radians throughout (each sub-document states its own units); \
                    derivatives per radian, rates nondimensional (docs/conventions.md)",
        },
        response_trajectories,
        gust_trajectory,
        response_bands,
        dutch_roll_response,
        mode_outline: Outline::generic(
            aircraft.reference.span,
            aircraft.reference.chord,
            aircraft.xcg(),
        ),
        record_tables,
        record_angles: options.records.iter().map(|r| r.angles).collect(),
        flight: None,
        geometry: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(omega_rad_s: f64, magnitude: f64) -> BodePoint {
        BodePoint {
            omega_rad_s,
            magnitude,
            magnitude_db: 20.0 * magnitude.log10(),
            phase_deg: 0.0,
        }
    }

    #[test]
    fn the_resonant_peak_is_inside_the_range_never_the_dc_asymptote() {
        // Largest at DC (10), a resonance of 4 at ω = 3: the peak is the resonance.
        let mags = [10.0, 8.0, 3.0, 4.0, 2.0, 1.0];
        let r: Vec<BodePoint> = mags
            .iter()
            .enumerate()
            .map(|(i, &m)| point(i as f64 + 0.5, m))
            .collect();
        let p = resonant_peak(&r).unwrap();
        assert_eq!(p.omega_rad_s, 3.5);
        assert!((p.magnitude_db - 20.0 * 4f64.log10()).abs() < 1e-12);
        assert!((p.above_low_frequency_db - 20.0 * 0.4f64.log10()).abs() < 1e-12);
        // Only falling, or only rising to the top of the range: none.
        let falling: Vec<BodePoint> = (1..20).map(|i| point(i as f64, 1.0 / i as f64)).collect();
        assert_eq!(resonant_peak(&falling), None);
        let rising: Vec<BodePoint> = (1..20).map(|i| point(i as f64, i as f64)).collect();
        assert_eq!(resonant_peak(&rising), None);
        assert_eq!(resonant_peak(&[]), None);
    }

    #[test]
    fn the_f16_table_is_the_linearisation_at_trim_nondimensional() {
        let ac = Aircraft::load_named_or_file("f16").unwrap();
        let modes = modes_report(&ac, &ModesOptions::default()).unwrap();
        let (table, notes) =
            derivative_table(&ac, &AircraftSource::File("f16".into()), &modes.trim);
        assert!(
            notes[0].contains("derivatives at the level trim"),
            "{notes:?}"
        );
        let get = |n: &str| table.iter().find(|d| d.name == n).unwrap();
        assert_eq!(get("Cm_q").unit, "per qc/2V");
        assert_eq!(get("Cm_alpha").provenance, "linearisation at trim");
        // Against the modes document's dimensional derivatives (the Jacobian of the 6-DOF,
        // linear/): Mq = q̄Sc²/(2V0·Iyy)·Cm_q exactly (q enters only through q̂), and
        // Mw = q̄Sc/Iyy·Cm_α·∂α/∂w with ∂α/∂w = U0/V0² (Cm ≈ 0 at trim, so the change of q̄
        // with w adds nothing).
        let r = &modes.reference;
        let (s, c) = (ac.reference.area, ac.reference.chord);
        let iyy = ac.mass.Iyy;
        let dd = &modes.dimensional_derivatives;
        let cm_q = dd.Mq * 2.0 * r.speed * iyy / (r.dynamic_pressure * s * c * c);
        assert!(
            (get("Cm_q").value - cm_q).abs() < 1e-6 * cm_q.abs(),
            "{} {cm_q}",
            get("Cm_q").value
        );
        let cm_alpha = dd.Mw * iyy * r.speed * r.speed / (r.dynamic_pressure * s * c * r.u0);
        assert!(
            (get("Cm_alpha").value - cm_alpha).abs() < 1e-3 * cm_alpha.abs(),
            "{} {cm_alpha}",
            get("Cm_alpha").value
        );
        // Trimmed: no pitching moment left; a stable F-16 at its reference CG.
        assert!(get("Cm").value.abs() < 1e-6, "{}", get("Cm").value);
        assert!(get("Cl_p").value < 0.0 && get("Cn_beta").value > 0.0);
        assert!(table.iter().all(|d| d.value.is_finite()));
    }

    #[test]
    fn a_failing_run_is_a_flagged_result_not_an_error() {
        // A 3-2-1-1 of 60° of elevator: the aircraft leaves every range the simulator accepts.
        let ac = Aircraft::load_named_or_file("navion").unwrap();
        let (run, trajectory, _) = response(&ac, Some("elevator:3211:60:1:1"), None, None, 0);
        let flags = run.flags();
        assert!(!flags.is_empty());
        assert!(
            flags[0].starts_with("input elevator:3211:60:1:1: "),
            "{flags:?}"
        );
        // Either the run stopped (no history, the reason kept) or it flew through the
        // departure (its history kept, the departure named).
        match &run.failure {
            Some(_) => assert!(trajectory.is_none() && run.summary.is_none()),
            None => assert!(run.departure.as_ref().unwrap().starts_with("departed: ")),
        }
        // A good run has no flag and a summary.
        let (run, trajectory, _) = response(&ac, Some("elevator:3211:1:1:1"), None, None, 0);
        assert!(run.flags().is_empty() && run.summary.is_some() && trajectory.is_some());
    }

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
        assert!(run.response_trajectories[0].as_ref().unwrap().samples.len() <= RESPONSE_ROWS + 2);
        // The file's derivatives, each with its unit and provenance.
        let cma = r.derivatives.iter().find(|d| d.name == "Cm_alpha").unwrap();
        assert_eq!(cma.value, ac.aero.linear().unwrap().Cm_alpha);
        assert_eq!(cma.unit, "1/rad");
        assert_eq!(cma.provenance, "file: navion");
        assert_eq!(derivative_unit("Cl_p"), "per pb/2V");
        // The elevator 3-2-1-1 moves the pitch rate; the rudder one the yaw rate.
        let peak = |k: usize| r.responses[k].summary.as_ref().unwrap().peak_rates_rad_s;
        assert!(peak(0)[1] > 1e-3);
        assert!(peak(2)[2] > 1e-3);
        assert!(r.notes.is_empty() && r.warnings.is_empty(), "{:?}", r.notes);
    }

    #[cfg(feature = "plot")]
    #[test]
    fn the_outcome_gives_the_page_its_document_and_its_summary() {
        let request: ReportRequest =
            crate::commands::parse_request(r#"{"aircraft": "navion"}"#).unwrap();
        let outcome = run(&request, &mut |_| {}).unwrap();
        let json = outcome.json().unwrap();
        let text = outcome.text();
        let modes = json["modes"]["modes"].as_array().unwrap().len();
        assert!(
            text.contains(&format!(
                " — {modes} modes, 7 Bode channels, 4 responses, 0 records\n"
            )),
            "{text}"
        );
        // The page embeds the same document.
        let page = outcome.html().unwrap();
        let start = page.find(r#"id="dynstab-data">"#).unwrap() + r#"id="dynstab-data">"#.len();
        let end = start + page[start..].find("</script>").unwrap();
        let embedded: serde_json::Value =
            serde_json::from_str(&page[start..end].replace("<\\/", "</")).unwrap();
        assert_eq!(embedded, json);
        assert!(
            outcome
                .text_written_to(Path::new("r.html"), 2049)
                .starts_with("wrote r.html (3 kB): ")
        );
        assert!(outcome.warnings().is_empty() && outcome.notes().is_empty());
    }
}
