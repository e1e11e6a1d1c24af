//! `dynstab sweep`: one simulation per value of a derivative, responses classified.

use crate::output::outln;
use std::path::PathBuf;

use clap::Args;
use dynstab::commands::sweep::{self, SweepReport, SweepRequest};

use crate::args::{paths, print_notes};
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

impl SweepArgs {
    /// The library request of these flags.
    pub fn request(&self) -> SweepRequest {
        SweepRequest {
            run: self.run.request(),
            param: self.param.clone(),
        }
    }
}

pub fn run(args: SweepArgs) -> anyhow::Result<()> {
    let request = args.request();
    let spinner = crate::progress::spinner(&format!("sweep of {}", request.param));
    let outcome = sweep::run(&request);
    spinner.finish_and_clear();
    let outcome = outcome?;
    print_notes(&outcome.loaded.notes);
    print_notes(&outcome.notes);
    if let Some(path) = &args.plot {
        outcome
            .figure()
            .save_unless_input(path, &paths(&request.run.files()))?;
    }
    if args.json {
        return print_json_sorted(&outcome.outcome.report);
    }
    print_table(&outcome.outcome.report, outcome.scenario.options.duration)?;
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
        "  by: eigenvalues = the linearisation at trim of each value decides (growth = exp(σ·window/2) of its \
         largest real root σ, signal = its mode); time_history = the response's own history"
    );
    outln!(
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
        outln!(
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
    crate::output::print_warnings(&report.warnings)
}
