//! `dynstab dutch-roll`: the V-tail thesis's 2-DOF (β, r) Dutch-roll model under crosswind and gusts.

use std::path::{Path, PathBuf};

use anyhow::Context;
use dynstab::commands::CommandOutput;
use dynstab::commands::dutch_roll::{self, Crosswind, DutchRollRequest, LateralGust};
use dynstab::io::csv_out;

use crate::args::{AircraftArgs, LimitsArgs, checked, paths, print_notes};
use crate::output::{emit, print_json_sorted, warning};

/// Arguments of `dynstab dutch-roll`.
#[derive(clap::Args)]
pub struct DutchRollArgs {
    #[command(flatten)]
    pub aircraft: AircraftArgs,
    /// Crosswind (east wind, m/s): `step:SPEED[,START]` or `pulse:SPEED,START,DURATION`.
    #[arg(long, value_parser = checked::<Crosswind>)]
    pub crosswind: Vec<String>,
    /// Lateral gust: `sine:AMPLITUDE,FREQ_HZ[,START[,CYCLES]]`, `1-cos:AMPLITUDE,DURATION[,START]`
    /// or `dryden:SIGMA,LENGTH[,SEED]` (airspeed taken from the trim).
    #[arg(long, value_parser = checked::<LateralGust>)]
    pub gust: Vec<String>,
    /// Constant rudder deflection from t = 0, degrees.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub rudder_deg: f64,
    /// Duration, s.
    #[arg(long, default_value_t = 30.0)]
    pub duration: f64,
    /// Integration step, s.
    #[arg(long, default_value_t = 0.005)]
    pub dt: f64,
    /// Write plots of β, β_air, r and β_g (.svg or .png).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write the time history as CSV.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Print JSON instead of the summary.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    limits: LimitsArgs,
}

impl DutchRollArgs {
    /// The library request of these flags.
    pub fn request(&self) -> DutchRollRequest {
        DutchRollRequest {
            aircraft: self.aircraft.request(),
            crosswind: self.crosswind.clone(),
            gust: self.gust.clone(),
            rudder_deg: self.rudder_deg,
            duration: self.duration,
            dt: self.dt,
            limits: self.limits.request(),
        }
    }
}

pub fn run(args: DutchRollArgs) -> anyhow::Result<()> {
    let request = args.request();
    let files = request.aircraft.files();
    let inputs = paths(&files);
    // Every destination is checked first, so no file is written if one of them is bad.
    let outputs: Vec<&Path> = args.csv.iter().map(PathBuf::as_path).collect();
    let plots: Vec<&Path> = args.plot.iter().map(PathBuf::as_path).collect();
    csv_out::check_destinations(&outputs, &plots, &inputs)?;
    let spinner = crate::progress::spinner(&format!("Dutch roll of {}", args.aircraft.aircraft));
    let outcome = dutch_roll::run(&request);
    spinner.finish_and_clear();
    let outcome = outcome?;
    // Again after the run, which has read every file its inputs name (AFILE, BFIL: the
    // protected inputs of dynstab::files::protecting_inputs), before the first output.
    csv_out::check_destinations(&outputs, &plots, &inputs)?;
    print_notes(&outcome.notes());
    let run = &outcome.run;
    if let Some(path) = &args.csv {
        csv_out::write_text(path, &inputs, &csv_out::dutch_roll_csv(&run.response))?;
    }
    if let Some(path) = &args.plot {
        outcome
            .figure()
            .save_unless_input(path, &inputs)
            .with_context(|| format!("writing {}", path.display()))?;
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
