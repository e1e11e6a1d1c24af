//! `dynstab sweep`: one simulation per value of a derivative, responses classified.

use std::path::PathBuf;

use clap::Args;
use dynstab::report::time_history;
use dynstab::sweep::{SweepSpec, run_sweep};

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

pub fn run(args: SweepArgs) -> anyhow::Result<()> {
    let spec = SweepSpec::parse(&args.param)?;
    let mut scenario = args.run.scenario()?;
    if args.run.duration.is_none() && args.run.scenario.is_none() {
        // Long enough for the faster modes after a typical 7 s 3-2-1-1.
        scenario.options.duration = 30.0;
    }
    let runs = run_sweep(&scenario, &spec)?;
    if let Some(path) = &args.plot {
        let labelled: Vec<(String, Option<&dynstab::dynamics::Trajectory>)> = runs
            .iter()
            .map(|r| {
                (
                    format!("{}={}", spec.parameter, r.value),
                    r.trajectory.as_ref(),
                )
            })
            .collect();
        let title = format!("{}: sweep of {}", scenario.aircraft.name, spec.parameter);
        time_history::sweep_figure(&title, &labelled).save(path)?;
    }
    let rows: Vec<_> = runs.iter().map(|r| r.row()).collect();
    if args.json {
        let value = serde_json::json!({
            "aircraft": scenario.aircraft.name,
            "parameter": spec.parameter,
            "units": "peaks in rad and rad/s",
            "runs": rows,
        });
        println!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(());
    }
    println!(
        "Sweep of {} on {} ({} s runs)",
        spec.parameter, scenario.aircraft.name, scenario.options.duration
    );
    println!(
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
    for r in rows {
        println!(
            "{:>12.5}  {:<12} {:>8.3} {:<8} {:>10.3} {:>10.3} {:>10.3} {:>10.3} {:>10.3}  {}",
            r.value,
            r.response,
            r.growth_ratio,
            r.deciding_signal,
            r.peak_alpha_rad.to_degrees(),
            r.peak_beta_rad.to_degrees(),
            r.peak_rates_rad_s[0].to_degrees(),
            r.peak_rates_rad_s[1].to_degrees(),
            r.peak_rates_rad_s[2].to_degrees(),
            r.message
        );
    }
    Ok(())
}
