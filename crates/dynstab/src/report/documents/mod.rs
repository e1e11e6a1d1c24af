//! The result documents of the `dynstab` commands: one `Serialize` type per document the CLI
//! prints as JSON, each with the library function that computes it. Field names are stable and
//! carry their unit (`_rad`, `_m_s`, `_N`, ...) unless a `units` string in the document states
//! it; everything is SI and radians.
//!
//! | command | function | document |
//! |---|---|---|
//! | `trim` | [`trim_report`] | [`TrimReport`] |
//! | `trim --bank` | [`turn_trim_report`] | [`TurnTrimReport`] |
//! | `modes` | [`modes_report`] | [`ModesReport`] |
//! | `bode` | [`bode_report`] | [`BodeReport`] |
//! | `derivatives` | [`run_lattice`], [`derivatives_report`] | [`DerivativesReport`] |
//! | `dutch-roll` | [`dutch_roll_report`] | [`DutchRollReport`] |
//! | `sweep` | [`sweep_report`] | [`SweepReport`] |
//! | `simulate` | [`simulation_summary`] | [`SimulationSummary`] |
//! | `report` | [`stability_report`] | [`StabilityReport`] (HTML page: `report::html`) |
//!
//! The three fits (`fit forced|free|static`) print the estimate types themselves
//! ([`crate::estimate::forced::ForcedFit`], [`crate::estimate::free::FreeOscillationResult`],
//! [`crate::estimate::static_sweep::StaticFit`]).

mod bode;
mod derivatives;
mod dutch_roll;
mod modes;
mod simulation;
mod stability_report;
mod sweep;
mod trim;

pub use bode::{BodeOptions, BodePeak, BodeReport, bode_report};
pub use derivatives::{
    DerivativesReport, LatticeCondition, LatticeOptions, LatticeRun, LatticeTotals, RunCaseReport,
    derivatives_report, lattice_report, lattice_validity, run_lattice, run_lattice_case,
};
pub use dutch_roll::{
    Crosswind, DutchRollOptions, DutchRollReport, DutchRollRun, FullModelDutchRoll, LateralGust,
    TWO_DOF_DISAGREEMENT, dutch_roll_report,
};
pub use modes::{ModesOptions, ModesReport, modes_report, modes_report_from};
pub use simulation::{
    SimulationSummary, at_output_interval, simulation_report, simulation_summary,
    simulation_warnings, step_size_warning,
};
pub use stability_report::{
    AircraftSource, AircraftSummary, DerivativeEntry, REPORT_CHANNELS, REPORT_CROSSWIND,
    REPORT_GUST, REPORT_STAGES, RecordFit, RecordInput, ReportOptions, ResponseRun,
    StabilityReport, StabilityReportRun, aircraft_from_geometry_and_mass, derivative_unit,
    stability_report,
};
pub use sweep::{SweepOutcome, SweepReport, sweep_report};
pub use trim::{
    TrimReport, TurnTrimReport, coordinated_turn_trim_report, trim_report, turn_trim_report,
};
