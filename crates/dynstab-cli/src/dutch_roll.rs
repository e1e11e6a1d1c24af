//! `dynstab dutch-roll`: the V-tail thesis's 2-DOF (β, r) Dutch-roll model under crosswind and gusts.

use crate::output::outln;
use std::path::{Path, PathBuf};

use anyhow::Context;
use dynstab::commands::dutch_roll::{self, Crosswind, DutchRollRequest, LateralGust};
use dynstab::io::csv_out;

use crate::args::{AircraftArgs, LimitsArgs, checked, paths, print_notes};
use crate::output::{opt, print_json_sorted};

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
    print_notes(&outcome.loaded.notes);
    let (ac, run) = (&outcome.loaded.aircraft, &outcome.run);
    if let Some(path) = &args.csv {
        csv_out::write_text(path, &inputs, &csv_out::dutch_roll_csv(&run.response))?;
    }
    if let Some(path) = &args.plot {
        outcome
            .figure()
            .save_unless_input(path, &inputs)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    let (model, metrics) = (&run.report.model, &run.report.metrics);
    if args.json {
        return print_json_sorted(&run.report);
    }
    outln!(
        "{}: 2-DOF Dutch roll (β, r), U0 = {:.2} m/s",
        ac.name,
        model.u0
    );
    outln!(
        "model: ωn = {} rad/s, ζ = {}",
        opt(model.natural_frequency_rad_s, 4),
        opt(model.damping_ratio, 4)
    );
    outln!(
        "peak sideslip |β_air| = {:.4}° at t = {:.2} s",
        metrics.peak_sideslip_rad.to_degrees(),
        metrics.peak_sideslip_time_s
    );
    outln!(
        "peak yaw rate |r| = {:.4}°/s",
        metrics.peak_yaw_rate_rad_s.to_degrees()
    );
    let full = &run.report.full_model;
    outln!(
        "full linear model (roll included): ωn = {} rad/s, ζ = {}",
        opt(full.natural_frequency_rad_s, 4),
        opt(full.damping_ratio, 4)
    );
    outln!(
        "settling time (β_air within 5 % of its largest deviation from the steady value) = {} s",
        opt(metrics.settling_time_s, 4)
    );
    outln!(
        "damping from logarithmic decrement (about the steady value) = {}",
        opt(metrics.log_decrement_damping, 4)
    );
    crate::output::print_warnings(&run.report.warnings)
}
