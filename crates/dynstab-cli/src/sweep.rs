//! `dynstab sweep`: one simulation per value of a derivative, responses classified.

use std::path::PathBuf;

use clap::Args;
use dynstab::commands::CommandOutput;
use dynstab::commands::sweep::{self, SweepRequest};

use crate::args::{paths, print_notes};
use crate::output::{emit, print_json_sorted, warning};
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
    print_notes(&outcome.notes());
    if let Some(path) = &args.plot {
        outcome
            .figure()
            .save_unless_input(path, &paths(&request.run.files()))?;
    }
    if args.json {
        return print_json_sorted(&outcome.json()?);
    }
    emit(&outcome.text())?;
    for w in outcome.warnings() {
        warning(w);
    }
    Ok(())
}
