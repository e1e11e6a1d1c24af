//! `dynstab sweep`: one simulation per value of a derivative, each response classified.

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use rayon::prelude::*;

use super::CommandOutput;
use super::input::LoadedAircraft;
use super::modes::opt;
use super::simulate::{RunRequest, step_size_warning};
use crate::aircraft::Aircraft;
use crate::dynamics::classify::{Classification, ResponseClass};
use crate::error::{Error, Result};
use crate::limits::Estimate;
use crate::linear::{ModalAnalysis, analyse, linearize};
use crate::scenario::Scenario;
use crate::sweep::{SweepRow, SweepRun, SweepSpec, run_sweep};
use crate::trim::TrimTarget;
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
    /// Notes on how the runs were set up (their start, deprecated options), for standard error.
    pub notes: Vec<String>,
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

impl CommandOutput for SweepCommandOutcome {
    fn json(&self) -> Result<serde_json::Value> {
        super::json_value(&self.outcome.report)
    }

    /// One row per value: the verdict, what decided it, the growth ratio and the peaks in
    /// degrees.
    fn text(&self) -> String {
        sweep_text(&self.outcome.report, self.scenario.options.duration)
    }

    /// The aircraft's notes, then those on how the runs were set up.
    fn notes(&self) -> Vec<String> {
        self.loaded
            .notes
            .iter()
            .chain(&self.notes)
            .cloned()
            .collect()
    }

    fn warnings(&self) -> Vec<String> {
        self.outcome.report.warnings.as_slice().to_vec()
    }
}

/// The table of a sweep document whose runs last `duration_s` (writing to a String cannot
/// fail: the `fmt::Result`s are always Ok).
fn sweep_text(report: &SweepReport, duration_s: f64) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "Sweep of {} on {} ({} s runs)",
        report.parameter, report.aircraft, duration_s
    );
    let _ = writeln!(
        o,
        "  by: eigenvalues = the linearisation at trim of each value decides (growth = exp(σ·window/2) of its \
         largest real root σ, signal = its mode); time_history = the response's own history"
    );
    let _ = writeln!(
        o,
        "{:>12}  {:<12} {:<12} {:>8} {:<12} {:>10} {:>10} {:>10} {:>10} {:>10}  note",
        "value",
        "response",
        "by",
        "growth",
        "signal",
        "|α| deg",
        "|β| deg",
        "|p| deg/s",
        "|q| deg/s",
        "|r| deg/s"
    );
    // A failed run has no peaks: a dash, never NaN.
    let deg = |v: Option<f64>| opt(v.map(f64::to_degrees), 3);
    for r in &report.runs {
        let _ = writeln!(
            o,
            "{:>12.5}  {:<12} {:<12} {:>8} {:<12} {:>10} {:>10} {:>10} {:>10} {:>10}  {}",
            r.value,
            r.response,
            r.basis,
            opt(r.growth_ratio, 3),
            r.deciding_signal,
            deg(r.peak_alpha_rad),
            deg(r.peak_beta_rad),
            deg(r.peak_rates_rad_s[0]),
            deg(r.peak_rates_rad_s[1]),
            deg(r.peak_rates_rad_s[2]),
            r.message
        );
    }
    o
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
        notes: prepared.notes,
    })
}

/// Runs `scenario` once per value of `spec` and classifies each response.
pub fn sweep_report(scenario: &Scenario, spec: &SweepSpec) -> Result<SweepOutcome> {
    let mut runs = run_sweep(scenario, spec)?;
    judge_by_eigenvalues(scenario, spec, &mut runs);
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
        warnings: sweep_warnings(scenario, spec, &runs),
    };
    Ok(SweepOutcome { report, runs })
}

/// Largest |Re λ| (1/s) that counts as neutral: a root whose amplitude doubles or halves in
/// more than ln 2 / 1e-3 ≈ 11.6 min is neither growing nor decaying over any run a sweep
/// makes.
pub const NEUTRAL_EIGENVALUE_PER_S: f64 = 1e-3;

/// The modes of `aircraft` linearised at its level trim, if it trims.
fn modes_at_trim(aircraft: &Aircraft) -> Option<ModalAnalysis> {
    let lin = linearize(aircraft, &TrimTarget::level(aircraft)).ok()?;
    analyse(&lin).ok()
}

/// The verdict of the eigenvalues of `analysis` for a response window of `window_s`: the
/// root with the largest real part σ decides — above [`NEUTRAL_EIGENVALUE_PER_S`] diverging,
/// below its negative converging, in between oscillating (a complex root) or neutral — and
/// the growth ratio is the one that root gives two successive half-windows, exp(σ·window/2),
/// the time-history classifier's ratio.
pub fn eigenvalue_verdict(
    analysis: &ModalAnalysis,
    window_s: f64,
) -> Option<(Classification, f64)> {
    let (mode, root) = analysis
        .modes
        .iter()
        .flat_map(|m| m.eigenvalues.iter().map(move |e| (m, *e)))
        .filter(|(_, e)| e[0].is_finite() && e[1].is_finite())
        .max_by(|a, b| a.1[0].total_cmp(&b.1[0]))?;
    let sigma = root[0];
    let class = if sigma > NEUTRAL_EIGENVALUE_PER_S {
        ResponseClass::Diverging
    } else if sigma < -NEUTRAL_EIGENVALUE_PER_S {
        ResponseClass::Converging
    } else if root[1].abs() > 0.0 {
        ResponseClass::Oscillating
    } else {
        ResponseClass::Neutral
    };
    Some((
        Classification {
            class,
            signal: mode.name.as_str().to_string(),
            growth_ratio: (sigma * window_s / 2.0).exp(),
        },
        sigma,
    ))
}

/// Replaces the time-history verdict of every run that did not depart by the verdict of its
/// aircraft's eigenvalues at trim, when it trims (issue 22: a 30 s window called a stable
/// Navion with a 115 s phugoid diverging). A departed or diverged run stays diverging: the
/// nonlinear flight left the linearisation's neighbourhood.
fn judge_by_eigenvalues(scenario: &Scenario, spec: &SweepSpec, runs: &mut [SweepRun]) {
    let window = scenario.options.duration - scenario.schedule.end_time().max(0.0);
    runs.par_iter_mut().for_each(|run| {
        let departed = run
            .classification
            .as_ref()
            .is_some_and(|c| c.growth_ratio.is_infinite());
        if departed || run.trajectory.is_none() {
            return;
        }
        let mut ac = scenario.aircraft.clone();
        // Invariant: the sweep ran, so the model is linear and the key is one of its own.
        if let Some(slot) = ac
            .aero
            .linear_mut()
            .and_then(|d| d.get_mut(&spec.parameter))
        {
            *slot = run.value;
        }
        if let Some((c, sigma)) = modes_at_trim(&ac).and_then(|a| eigenvalue_verdict(&a, window)) {
            run.classification = Some(c);
            run.basis = "eigenvalues";
            run.max_real_eigenvalue_per_s = Some(sigma);
        }
    });
}

/// The longest time scale of `analysis`'s modes, s: a period 2π/ω for an oscillation, a time
/// constant 1/|σ| for a real root.
fn slowest_time_scale_s(analysis: &ModalAnalysis) -> f64 {
    analysis
        .modes
        .iter()
        .map(|m| {
            let e = m.eigenvalue();
            if e.im.abs() > 0.0 {
                2.0 * std::f64::consts::PI / e.im.abs()
            } else {
                1.0 / e.re.abs()
            }
        })
        .filter(|t| t.is_finite())
        .fold(0.0, f64::max)
}

/// Inputs the aerodynamics ignore (unless the sweep varies one of that control's derivatives),
/// an RK4 step too coarse for the base aircraft's fastest mode, and — when some verdict rests
/// on the time history — a response window shorter than 3 × the slowest mode's time scale.
fn sweep_warnings(scenario: &Scenario, spec: &SweepSpec, runs: &[SweepRun]) -> Warnings {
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
    let by_history = runs
        .iter()
        .filter(|r| r.basis == "time_history" && r.classification.is_some())
        .filter(|r| {
            r.classification
                .as_ref()
                .is_some_and(|c| c.growth_ratio.is_finite())
        })
        .count();
    if by_history > 0
        && let Some(analysis) = modes_at_trim(&scenario.aircraft)
    {
        let slowest = slowest_time_scale_s(&analysis);
        let window = scenario.options.duration - scenario.schedule.end_time().max(0.0);
        if window < 3.0 * slowest {
            w.push(format!(
                "{by_history} verdict(s) rest on the time history, whose window after the last \
                 input ({window:.1} s) is shorter than 3 × the slowest mode's time scale \
                 ({slowest:.1} s at the base value): give --duration ≥ {:.0}",
                scenario.schedule.end_time().max(0.0) + 3.0 * slowest
            ));
        }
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

    #[test]
    fn the_table_has_one_row_per_run_of_the_document() {
        let request: SweepRequest = crate::commands::parse_request(
            r#"{"aircraft": "navion", "input": ["elevator:doublet:2:1"], "duration": 5,
                "param": "Cm_alpha=-1.2,-0.6"}"#,
        )
        .unwrap();
        let outcome = run(&request).unwrap();
        let (text, json) = (outcome.text(), outcome.json().unwrap());
        let lines: Vec<&str> = text.lines().collect();
        assert!(
            lines[0].starts_with("Sweep of Cm_alpha on ") && lines[0].ends_with("(5 s runs)"),
            "{text}"
        );
        let runs = json["runs"].as_array().unwrap();
        assert_eq!(runs.len(), 2);
        assert_eq!(lines.len(), 3 + runs.len(), "{text}");
        for (r, line) in runs.iter().zip(&lines[3..]) {
            let cells: Vec<&str> = line.split_whitespace().collect();
            assert_eq!(cells[0], format!("{:.5}", r["value"].as_f64().unwrap()));
            assert_eq!(cells[1], r["response"].as_str().unwrap());
            let q = r["peak_rates_rad_s"][1].as_f64().unwrap().to_degrees();
            assert!(
                cells.contains(&format!("{q:.3}").as_str()),
                "{q} not in {line}"
            );
        }
        assert_eq!(
            outcome.notes().len(),
            outcome.loaded.notes.len() + outcome.notes.len()
        );
    }
}
