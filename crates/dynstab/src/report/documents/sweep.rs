//! `dynstab sweep`: one simulation per value of a derivative, each response classified.

use serde::Serialize;

use super::simulation::step_size_warning;
use crate::error::{Error, Result};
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
