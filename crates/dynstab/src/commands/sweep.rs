//! `dynstab sweep`: one simulation per value of a derivative, each response classified.

use serde::{Deserialize, Serialize};

use super::input::LoadedAircraft;
use super::simulate::{RunRequest, step_size_warning};
use crate::error::{Error, Result};
use crate::limits::Estimate;
use crate::scenario::Scenario;
use crate::sweep::{SweepRow, SweepRun, SweepSpec, run_sweep};
use crate::validity::Warnings;

/// The sweep document.
#[derive(Debug, Clone, Serialize)]
pub struct SweepReport {
    /// Aircraft name.
    pub aircraft: String,
    /// The `[aero]` key varied.
    pub parameter: String,
    /// Units of the rows.
    pub units: &'static str,
    /// One row per value, in the order given.
    pub runs: Vec<SweepRow>,
    /// Validity warnings (docs/validity.md); left out of the JSON when there are none.
    #[serde(skip_serializing_if = "Warnings::is_empty")]
    pub warnings: Warnings,
}

/// The document with the runs (trajectories) it summarises.
#[derive(Debug, Clone)]
pub struct SweepOutcome {
    /// The document.
    pub report: SweepReport,
    /// Every run, with its trajectory when it completed.
    pub runs: Vec<SweepRun>,
}

/// Run length when neither `duration` nor a scenario file gives one: long enough for the
/// faster modes after a typical 7 s 3-2-1-1.
pub const DEFAULT_SWEEP_DURATION_S: f64 = 30.0;

/// The options of `dynstab sweep`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct SweepRequest {
    /// The run repeated for every value (duration default 30 s).
    #[serde(flatten)]
    pub run: RunRequest,
    /// `NAME=V1,V2,...` or `NAME=START:STOP:COUNT`, NAME an `[aero]` key, e.g.
    /// `Cm_alpha=-2,-0.02,2`.
    pub param: String,
}

/// A sweep: its document, its runs and what it flew.
#[derive(Debug)]
pub struct SweepCommandOutcome {
    /// The aircraft as loaded.
    pub loaded: LoadedAircraft,
    /// The scenario repeated.
    pub scenario: Scenario,
    /// The parameter and its values.
    pub spec: SweepSpec,
    /// The document and the runs.
    pub outcome: SweepOutcome,
}

impl SweepCommandOutcome {
    /// The overlaid responses, one panel per state.
    pub fn figure(&self) -> crate::report::figure::Figure {
        crate::report::figures::sweep(
            &self.scenario.aircraft.name,
            &self.spec.parameter,
            &self.outcome.runs,
        )
    }
}

/// Runs `dynstab sweep`.
pub fn run(request: &SweepRequest) -> Result<SweepCommandOutcome> {
    let spec =
        SweepSpec::parse(&request.param).map_err(|e| Error::Request(format!("--param: {e}")))?;
    let prepared = request.run.prepare()?;
    let mut scenario = prepared.scenario;
    if request.run.duration.is_none() && request.run.scenario.is_none() {
        scenario.options.duration = DEFAULT_SWEEP_DURATION_S;
    }
    request
        .run
        .limits
        .check(&Estimate::sweep(&scenario, spec.values.len()))?;
    let outcome = sweep_report(&scenario, &spec)?;
    Ok(SweepCommandOutcome {
        loaded: prepared.loaded,
        scenario,
        spec,
        outcome,
    })
}

/// Runs `scenario` once per value of `spec` and classifies each response.
pub fn sweep_report(scenario: &Scenario, spec: &SweepSpec) -> Result<SweepOutcome> {
    let runs = run_sweep(scenario, spec)?;
    // A sweep in which no run produced a response has no result to report.
    if runs.iter().all(|r| r.trajectory.is_none()) {
        let first = runs
            .first()
            .and_then(|r| r.message.clone())
            .unwrap_or_else(|| "no values".into());
        return Err(Error::Physics(format!(
            "every run of the sweep of {} failed (first, at {} = {}: {first})",
            spec.parameter,
            spec.parameter,
            runs.first().map_or(f64::NAN, |r| r.value)
        )));
    }
    let report = SweepReport {
        aircraft: scenario.aircraft.name.clone(),
        parameter: spec.parameter.clone(),
        units: "peaks in rad and rad/s",
        runs: runs.iter().map(SweepRun::row).collect(),
        warnings: sweep_warnings(scenario, spec),
    };
    Ok(SweepOutcome { report, runs })
}

/// Inputs the aerodynamics ignore (unless the sweep varies one of that control's derivatives)
/// and an RK4 step too coarse for the base aircraft's fastest mode.
fn sweep_warnings(scenario: &Scenario, spec: &SweepSpec) -> Warnings {
    let mut w = Warnings::new();
    for text in scenario.dead_input_warnings(&scenario.aircraft).as_slice() {
        // The warning lists the control's derivative keys; sweeping one of them gives it power.
        if !text.contains(&spec.parameter) {
            w.push(text.clone());
        }
    }
    if let Some(text) = step_size_warning(scenario) {
        w.push(text);
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::Aircraft;
    use crate::dynamics::InputSignal;

    #[test]
    fn each_row_is_its_run_and_peaks_are_the_trajectory_maxima() {
        let ac = Aircraft::load_named_or_file("navion").unwrap();
        let mut scenario = Scenario::new(ac);
        scenario.options.duration = 5.0;
        scenario.start_from_trim = true;
        scenario
            .schedule
            .signals
            .push(InputSignal::parse_short("elevator:doublet:2:1").unwrap());
        let spec = SweepSpec::parse("Cm_alpha=-1.2,-0.6").unwrap();
        let out = sweep_report(&scenario, &spec).unwrap();
        assert_eq!(out.report.runs.len(), 2);
        for (row, run) in out.report.runs.iter().zip(&out.runs) {
            assert_eq!(row.value, run.value);
            let traj = run.trajectory.as_ref().unwrap();
            let peak_q = traj
                .samples
                .iter()
                .fold(0.0f64, |m, s| m.max(s.state.q.abs()));
            assert_eq!(row.peak_rates_rad_s[1], Some(peak_q));
        }
        assert_eq!(out.report.parameter, "Cm_alpha");
    }
}
