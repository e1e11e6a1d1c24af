//! `dynstab sweep`: one simulation per value of a derivative, each response classified.

use serde::Serialize;

use crate::error::Result;
use crate::scenario::Scenario;
use crate::sweep::{SweepRow, SweepRun, SweepSpec, run_sweep};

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
    Ok(SweepOutcome {
        report: SweepReport {
            aircraft: scenario.aircraft.name.clone(),
            parameter: spec.parameter.clone(),
            units: "peaks in rad and rad/s",
            runs: runs.iter().map(SweepRun::row).collect(),
        },
        runs,
    })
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
            assert_eq!(row.peak_rates_rad_s[1], peak_q);
        }
        assert_eq!(out.report.parameter, "Cm_alpha");
    }
}
