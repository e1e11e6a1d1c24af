//! `dynstab sweep`: one simulation per value of a derivative, responses classified.

use crate::output::outln;
use std::path::PathBuf;

use clap::Args;
use dynstab::report::{SweepReport, figures, sweep_report};
use dynstab::sweep::SweepSpec;

use crate::output::{opt, print_json_sorted};
use crate::simulate::RunArgs;

/// Vary one derivative and classify each response (converging, oscillating, neutral, diverging).
#[derive(Args)]
pub struct SweepArgs {
    #[command(flatten)]
    run: RunArgs,
    /// NAME=V1,V2,... or NAME=START:STOP:COUNT, NAME an [aero] key, e.g. Cm_alpha=-2,-0.02,2.
    #[arg(long, allow_hyphen_values = true)]
    param: String,
    /// Overlaid responses, one panel per state, to .svg or .png.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// Run length when neither --duration nor a scenario gives one: long enough for the faster
/// modes after a typical 7 s 3-2-1-1.
const DEFAULT_SWEEP_DURATION_S: f64 = 30.0;

pub fn run(args: SweepArgs) -> anyhow::Result<()> {
    let spec = SweepSpec::parse(&args.param).map_err(|e| anyhow::anyhow!("--param: {e}"))?;
    let mut scenario = args.run.scenario()?;
    if args.run.duration.is_none() && args.run.scenario.is_none() {
        scenario.options.duration = DEFAULT_SWEEP_DURATION_S;
    }
    let estimate = dynstab::limits::Estimate::sweep(&scenario, spec.values.len());
    args.run.limits.check(&estimate)?;
    let spinner = crate::progress::spinner(&format!(
        "sweep of {}: {} runs of {} s",
        spec.parameter,
        spec.values.len(),
        scenario.options.duration
    ));
    let outcome = sweep_report(&scenario, &spec);
    spinner.finish_and_clear();
    let outcome = outcome?;
    if let Some(path) = &args.plot {
        figures::sweep(&scenario.aircraft.name, &spec.parameter, &outcome.runs)
            .save_unless_input(path, &args.run.input_files())?;
    }
    if args.json {
        return print_json_sorted(&outcome.report);
    }
    print_table(&outcome.report, scenario.options.duration)?;
    Ok(())
}

fn print_table(report: &SweepReport, duration_s: f64) -> anyhow::Result<()> {
    outln!(
        "Sweep of {} on {} ({} s runs)",
        report.parameter,
        report.aircraft,
        duration_s
    );
    outln!(
        "{:>12}  {:<12} {:>8} {:<8} {:>10} {:>10} {:>10} {:>10} {:>10}  note",
        "value",
        "response",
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
        outln!(
            "{:>12.5}  {:<12} {:>8} {:<8} {:>10} {:>10} {:>10} {:>10} {:>10}  {}",
            r.value,
            r.response,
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
    crate::output::print_warnings(&report.warnings)
}
