//! `dynstab bode`: transfer function (poles, zeros, gain) and frequency response of one channel.

use std::path::{Path, PathBuf};

use anyhow::Context;
use dynstab::commands::CommandOutput;
use dynstab::commands::bode::{self, BodeRequest};
use dynstab::io::csv_out;

use crate::args::{AircraftArgs, LimitsArgs, paths, print_notes};
use crate::output::{emit, print_json_sorted};

/// Arguments of `dynstab bode`.
#[derive(clap::Args)]
pub struct BodeArgs {
    #[command(flatten)]
    pub aircraft: AircraftArgs,
    /// Input: elevator, aileron, rudder (rad), throttle (N), crosswind, gust (m/s).
    #[arg(long)]
    pub from: String,
    /// Output: u, w (m/s), alpha, theta, beta, phi, psi (rad), q, p, r (rad/s), n_z (g), v (m/s).
    #[arg(long)]
    pub to: String,
    /// Number of frequencies (log-spaced).
    #[arg(long, default_value_t = 200)]
    pub points: usize,
    /// Lowest angular frequency, rad/s (default: a decade below the slowest pole or zero).
    #[arg(long)]
    pub w_min: Option<f64>,
    /// Highest angular frequency, rad/s (default: a decade above the fastest).
    #[arg(long)]
    pub w_max: Option<f64>,
    /// Print the response as CSV on stdout instead of the summary.
    #[arg(long, conflicts_with = "json")]
    pub csv: bool,
    /// Print the transfer function, state space and response as JSON instead of the summary.
    #[arg(long)]
    pub json: bool,
    /// Write a Bode plot (.svg or .png).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write the channel's A, b, c, d as JSON (for independent cross-checks).
    #[arg(long)]
    pub matrices: Option<PathBuf>,
    /// Write the unit step and impulse responses of the linear model as CSV.
    #[arg(long)]
    pub time_response: Option<PathBuf>,
    /// Duration of the time responses, s.
    #[arg(long, default_value_t = 30.0)]
    pub t_end: f64,
    /// Also compute the response of N derivative sets drawn from the aircraft's
    /// [aero.uncertainty] and report its 5/50/95 % band (JSON `band`, shaded in --plot).
    #[arg(long, value_name = "N")]
    pub samples: Option<usize>,
    /// Seed of the --samples draws (the same seed gives the same band).
    #[arg(long, default_value_t = 0, requires = "samples")]
    pub seed: u64,
    #[command(flatten)]
    limits: LimitsArgs,
}

impl BodeArgs {
    /// The library request of these flags.
    pub fn request(&self) -> BodeRequest {
        BodeRequest {
            aircraft: self.aircraft.request(),
            from: self.from.clone(),
            to: self.to.clone(),
            points: self.points,
            w_min: self.w_min,
            w_max: self.w_max,
            samples: self.samples,
            seed: self.seed,
            limits: self.limits.request(),
        }
    }
}

pub fn run(args: BodeArgs) -> anyhow::Result<()> {
    let request = args.request();
    let files = request.aircraft.files();
    let inputs = paths(&files);
    // Every destination is checked first, so no file is written if one of them is bad.
    let outputs: Vec<&Path> = [&args.matrices, &args.time_response]
        .into_iter()
        .flatten()
        .map(PathBuf::as_path)
        .collect();
    let plots: Vec<&Path> = args.plot.iter().map(PathBuf::as_path).collect();
    csv_out::check_destinations(&outputs, &plots, &inputs)?;
    let spinner = crate::progress::spinner(&format!(
        "frequency response of {} at {} frequencies{}",
        args.aircraft.aircraft,
        args.points,
        args.samples.map_or(String::new(), |n| format!(
            ", and {n} samples of its uncertainty"
        ))
    ));
    let outcome = bode::run(&request);
    spinner.finish_and_clear();
    let outcome = outcome?;
    // Again after the run, which has read every file its inputs name (AFILE, BFIL: the
    // protected inputs of dynstab::files::protecting_inputs), before the first output.
    csv_out::check_destinations(&outputs, &plots, &inputs)?;
    print_notes(&outcome.notes());
    let report = &outcome.document;
    if let Some(path) = &args.matrices {
        let json = serde_json::to_string_pretty(&report.state_space)?;
        csv_out::write_text(path, &inputs, &json)?;
    }
    if let Some(path) = &args.time_response {
        let (step, impulse) = report.step_and_impulse(args.t_end)?;
        let text = csv_out::step_impulse_csv(&args.to, &step, &impulse)?;
        csv_out::write_text(path, &inputs, &text)?;
    }
    if let Some(path) = &args.plot {
        outcome
            .figure()
            .save_unless_input(path, &inputs)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if args.csv {
        return emit(&csv_out::bode_csv(&report.response));
    }
    if args.json {
        return print_json_sorted(&outcome.json()?);
    }
    emit(&outcome.text())
}
