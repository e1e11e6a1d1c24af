//! The commands: one module per `dynstab` command, each with a typed, serialisable request
//! (every option the command has, with the command line's default and unit) and one `run` that
//! turns it into the command's typed result document.
//!
//! This is the layer the command-line interface, the Python package and study workers call:
//! the CLI parses its flags into a request, calls `run` and prints the document; Python builds
//! the same request from keyword arguments. A request's fields are the command's flags with
//! dashes as underscores (`--vortex-core` → `vortex_core`), in the flags' units (degrees where
//! the flag takes degrees, SI otherwise); [`parse_request`] reads one from JSON and refuses a
//! key the request does not have.
//!
//! | command | request | `run` gives |
//! |---|---|---|
//! | `trim` | [`trim::TrimRequest`] | [`trim::TrimDocument`] (straight or turning) |
//! | `modes` | [`modes::ModesRequest`] | [`modes::ModesReport`] |
//! | `bode` | [`bode::BodeRequest`] | [`bode::BodeReport`] |
//! | `simulate` | [`simulate::SimulateRequest`] | [`simulate::SimulateOutcome`] |
//! | `sweep` | [`sweep::SweepRequest`] | [`sweep::SweepOutcome`] |
//! | `dutch-roll` | [`dutch_roll::DutchRollRequest`] | [`dutch_roll::DutchRollRun`] |
//! | `derivatives` | [`derivatives::DerivativesRequest`] | [`derivatives::DerivativesOutcome`] |
//! | `geometry` | [`geometry::GeometryRequest`] | [`geometry::GeometryOutcome`] (summary, three-view, 3-D view) |
//! | `report` | [`report::ReportRequest`] | [`report::StabilityReportRun`] (HTML: `report::html`) |
//! | `fit forced` | [`fit_forced::FitForcedRequest`] | [`fit_forced::FitForcedOutcome`] |
//! | `fit free` | [`fit_free::FitFreeRequest`] | [`crate::estimate::free::FreeOscillationResult`] |
//! | `design-input` | [`design_input::DesignInputRequest`] | [`design_input::DesignInputOutcome`] |
//! | `fit static` | [`fit_static::FitStaticRequest`] | [`crate::estimate::static_sweep::StaticFit`] |
//! | `identify` | [`identify::IdentifyRequest`] | [`identify::IdentifyOutcome`] (document: [`identify::IdentifyDocument`]) |
//! | `oscillate` | [`oscillate::OscillateRequest`] | [`oscillate::OscillateOutcome`] (`--write-aero`: [`oscillate::unsteady_aircraft`]) |
//! | `export jsbsim` | [`export_jsbsim::ExportJsbsimRequest`] | [`export_jsbsim::ExportJsbsimOutcome`] |
//! | `export avl` | [`export_avl::ExportAvlRequest`] | [`export_avl::ExportAvlOutcome`] |
//! | `export state-space` | [`state_space::StateSpaceRequest`] | [`state_space::StateSpaceOutcome`] |
//! | `import vspaero` | [`import_vspaero::ImportVspaeroRequest`] | [`import_vspaero::ImportVspaeroOutcome`] |
//! | `list` | — | [`list`] |
//! | `conventions` | — | [`CONVENTIONS`] |
//!
//! What `run` gives implements [`CommandOutput`]: the `--json` document, the text table, the
//! notes and the validity warnings, which the CLI prints and the Python package returns
//! (`to_dict()`, `repr()`, `warnings.warn`). [`model`] describes and edits aircraft and
//! geometries as plain data (the Python package's objects), [`record`] is a record given as a
//! file or as columns in memory.
//!
//! ```
//! use dynstab::commands::{modes, parse_request};
//! # fn main() -> dynstab::Result<()> {
//! // The flags of `dynstab modes navion --speed 60 --class I --category B`.
//! let request: modes::ModesRequest =
//!     parse_request(r#"{"aircraft": "navion", "speed": 60, "class": "I", "category": "B"}"#)?;
//! let outcome = modes::run(&request)?; // `outcome.document` is what `--json` prints
//! assert!((outcome.document.trim.speed - 60.0).abs() < 1e-9);
//! assert!(outcome.document.flying_qualities.is_some());
//! // A misspelt option is an error, never ignored.
//! assert!(parse_request::<modes::ModesRequest>(r#"{"aircraft": "navion", "sped": 60}"#).is_err());
//! # Ok(())
//! # }
//! ```
//!
//! Every command that flies an aircraft takes its aircraft through [`input::AircraftInput`]
//! (built-in, aircraft file, or geometry + mass file + flight condition + lattice options),
//! so every option reaches every command the same way.

pub mod bode;
pub mod derivatives;
pub mod design_input;
pub mod dutch_roll;
pub mod export_avl;
pub mod export_jsbsim;
pub mod fit_forced;
pub mod fit_free;
pub mod fit_static;
pub mod geometry;
pub mod identify;
pub mod import_vspaero;
pub mod input;
pub mod model;
pub mod modes;
pub mod oscillate;
pub mod record;
pub mod report;
pub mod simulate;
pub mod state_space;
pub mod study;
pub mod sweep;
pub mod trim;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::limits::{
    DEFAULT_MAX_CPU_SECONDS, DEFAULT_MAX_MEMORY_BYTES, Estimate, GIB, Limits, Resource,
};

/// Reads a request from JSON: the keys are the request's fields (the command's flags with
/// dashes as underscores); a missing key takes the command's default, and a key the request
/// does not know is an error naming it (a misspelt option is never silently ignored).
pub fn parse_request<R: Serialize + DeserializeOwned>(json: &str) -> Result<R> {
    let value: serde_json::Value = serde_json::from_str(json)
        .map_err(|e| Error::parse("request JSON", Some(e.line()), None, e.to_string()))?;
    request_from_value(value)
}

/// [`parse_request`] of an already parsed JSON value.
pub fn request_from_value<R: Serialize + DeserializeOwned>(value: serde_json::Value) -> Result<R> {
    let request: R = serde_json::from_value(value.clone())
        .map_err(|e| Error::parse("request JSON", None, None, e.to_string()))?;
    // Every field of a request serialises (absent options as null), so a key of the input that
    // the round trip does not give back is one the request does not have.
    let known =
        serde_json::to_value(&request).map_err(|e| Error::Request(format!("request: {e}")))?;
    if let (Some(given), Some(known)) = (value.as_object(), known.as_object())
        && let Some(unknown) = given.keys().find(|k| !known.contains_key(*k))
    {
        let mut names: Vec<&str> = known.keys().map(String::as_str).collect();
        names.sort_unstable();
        return Err(Error::Request(format!(
            "unknown option '{unknown}' (this command takes: {})",
            names.join(", ")
        )));
    }
    Ok(request)
}

/// What a command's `run` gives to show: the document `--json` prints, the text the command
/// prints without it, and the notes and validity warnings the CLI writes on standard error.
///
/// Every command's outcome implements it, so the CLI, the Python package (`to_dict()`,
/// `repr()`, `warnings.warn`) and study workers show one result the same way. Printing is
/// the caller's: the CLI writes `text` or `json` on standard output, `note:` and `warning:`
/// lines on standard error.
pub trait CommandOutput {
    /// The document `--json` prints (the same values; key order is the printer's).
    fn json(&self) -> Result<serde_json::Value>;
    /// The text the command prints on standard output without `--json` (the table; not the
    /// lines about files written, which depend on the output options, nor the diagnostics).
    fn text(&self) -> String;
    /// What a user should know about how the input was read or built (the CLI's `note:`
    /// lines).
    fn notes(&self) -> Vec<String> {
        Vec::new()
    }
    /// The validity warnings of the result (docs/validity.md; the CLI's `warning:` lines).
    fn warnings(&self) -> Vec<String> {
        Vec::new()
    }
}

/// A serialisable document as the JSON value `--json` prints (for [`CommandOutput::json`]).
pub fn json_value(document: &impl Serialize) -> Result<serde_json::Value> {
    serde_json::to_value(document).map_err(|e| Error::Request(format!("result as JSON: {e}")))
}

/// On or off (`--apparent-mass on|off`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Switch {
    /// On.
    #[default]
    On,
    /// Off.
    Off,
}

impl Switch {
    /// Whether it is on.
    pub fn is_on(self) -> bool {
        self == Switch::On
    }
}

/// A mass and its inertia as numbers (`--mass-kg`, `--ixx`, `--iyy`, `--izz`, `--ixz`): kg and
/// kg·m² about the CG in body axes, Ixz = ∫xz dm. Used where a command takes the mass without a
/// mass file (`derivatives --write-aero`, `export avl --mass`, `import vspaero`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct MassOptions {
    /// Mass, kg.
    pub mass_kg: Option<f64>,
    /// Roll inertia Ixx about the CG, kg·m².
    pub ixx: Option<f64>,
    /// Pitch inertia Iyy, kg·m².
    pub iyy: Option<f64>,
    /// Yaw inertia Izz, kg·m².
    pub izz: Option<f64>,
    /// Product of inertia Ixz = ∫xz dm, kg·m².
    pub ixz: f64,
}

impl MassOptions {
    /// Whether none of mass, Ixx, Iyy, Izz is given.
    pub fn is_empty(&self) -> bool {
        self.mass_kg.is_none() && self.ixx.is_none() && self.iyy.is_none() && self.izz.is_none()
    }

    /// The mass properties when the mass and the three inertias are all given (the CG is the
    /// caller's); `None` otherwise, for the command to say what it needs.
    pub fn complete(&self) -> Option<crate::aircraft::MassProperties> {
        let (Some(mass), Some(ixx), Some(iyy), Some(izz)) =
            (self.mass_kg, self.ixx, self.iyy, self.izz)
        else {
            return None;
        };
        Some(crate::aircraft::MassProperties {
            mass,
            Ixx: ixx,
            Iyy: iyy,
            Izz: izz,
            Ixz: self.ixz,
            xcg: None,
        })
    }
}

/// The caps on what one run may use (`--max-memory GIB`, `--max-cpu SECONDS`;
/// docs/robustness.md); absent, the library's defaults.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct LimitsRequest {
    /// Refuse a run whose estimated memory exceeds this many GiB (default 4).
    pub max_memory: Option<f64>,
    /// Refuse a run whose estimated processor time exceeds this many seconds (default 60).
    pub max_cpu: Option<f64>,
}

impl LimitsRequest {
    /// The caps: the options where given, the library's defaults otherwise.
    pub fn limits(&self) -> Result<Limits> {
        let mut limits = Limits::default();
        if let Some(gib) = self.max_memory {
            if !gib.is_finite() || gib <= 0.0 {
                return Err(Error::Request(format!(
                    "--max-memory must be a positive number of GiB, got {gib}"
                )));
            }
            // `as` saturates, so a huge cap is simply no cap.
            limits.max_memory_bytes = (gib * GIB as f64) as u128;
        }
        if let Some(s) = self.max_cpu {
            if s.is_nan() || s <= 0.0 {
                return Err(Error::Request(format!(
                    "--max-cpu must be a positive number of seconds, got {s}"
                )));
            }
            limits.max_cpu_seconds = s;
        }
        Ok(limits)
    }

    /// Refuses the run if its estimate passes a cap, naming the estimate, the cap and the
    /// option that raises it.
    pub fn check(&self, estimate: &Estimate) -> Result<()> {
        let limits = self.limits()?;
        estimate.check(&limits).map_err(|e| {
            let flag = match e.resource {
                Resource::Memory => format!(
                    "--max-memory GIB (default {} GiB)",
                    DEFAULT_MAX_MEMORY_BYTES / GIB
                ),
                Resource::CpuTime => {
                    format!("--max-cpu SECONDS (default {DEFAULT_MAX_CPU_SECONDS} s)")
                }
            };
            Error::Request(format!(
                "{e}; make the run smaller, or raise the cap with {flag}"
            ))
        })
    }
}

/// The built-in example aircraft (`dynstab list`): name and one-line description of each.
pub fn list() -> Vec<(&'static str, &'static str)> {
    crate::aircraft::builtin::list()
}

/// The project's single statement of axes, signs and units (`dynstab conventions`;
/// docs/conventions.md), embedded so a build always gives the one it was built with.
pub const CONVENTIONS: &str = include_str!("../../../../docs/conventions.md");

/// Runs `f` on its own pool of `threads` worker threads, so that everything parallel inside
/// (a lattice's influence matrix, LU and forces) uses that many and no more: callers running
/// side by side (Python threads, study workers) then share the cores instead of contending
/// for them. `threads` = 0 runs on the global pool (every core). Public for the Python
/// package's study workers: a Dask or Ray task runs its chunk of cases on one thread
/// (`on_threads(1, ...)`), since the engine's workers, not rayon, share the cores.
pub fn on_threads<T: Send>(threads: usize, f: impl FnOnce() -> Result<T> + Send) -> Result<T> {
    if threads == 0 {
        return f();
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::Numerical(format!("starting {threads} worker threads: {e}")))?;
    pool.install(f)
}

/// A degree value from a request, finite, in radians.
pub(crate) fn radians(name: &str, degrees: f64) -> Result<f64> {
    Ok(crate::error::require_finite(name, degrees)?.to_radians())
}
