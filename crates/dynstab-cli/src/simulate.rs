//! `dynstab simulate` and the run options it shares with `dynstab sweep`.

use std::path::PathBuf;

use clap::Args;
use dynstab::commands::CommandOutput;
use dynstab::commands::simulate::{self, RunRequest, SimulateRequest};
use dynstab::io::csv_out;

use crate::args::{AircraftArgs, LimitsArgs, paths, print_notes};

/// Options that define a run (shared by `simulate` and `sweep`).
#[derive(Args, Clone)]
pub struct RunArgs {
    #[command(flatten)]
    pub aircraft: AircraftArgs,
    /// Control input SURFACE:SHAPE:AMPLITUDE_DEG[:UNIT_S[:START_S]], repeatable. SURFACE is
    /// elevator, aileron, rudder or throttle (amplitude in N); SHAPE is step, pulse, doublet,
    /// 3211 or multisine. Example: elevator:3211:6:1.
    #[arg(long = "input", value_name = "SPEC", allow_hyphen_values = true)]
    pub inputs: Vec<String>,
    /// Scenario TOML file (duration, dt, integrator, dof, trim, [[input]], inputs_csv, wind).
    /// Flags given on the command line override it.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// CSV of deflections: columns t, and any of elevator_deg, aileron_deg, rudder_deg, throttle_N.
    #[arg(long)]
    pub inputs_csv: Option<PathBuf>,
    /// Wind or gust specification, repeatable (see docs/disturbances.md), e.g. steady:0,5,0.
    #[arg(long = "wind", value_name = "SPEC", allow_hyphen_values = true)]
    pub winds: Vec<String>,
    /// End time, s [default: 20 for simulate, 30 for sweep].
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Output interval and RK4 step, s [default: 0.01].
    #[arg(long, allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// rk4 (fixed step) or dopri5 (adaptive) [default: rk4].
    #[arg(long)]
    pub integrator: Option<String>,
    /// Relative tolerance of dopri5 [default: 1e-8].
    #[arg(long, allow_negative_numbers = true)]
    pub rtol: Option<f64>,
    /// full, longitudinal or lateral [default: full].
    #[arg(long)]
    pub dof: Option<String>,
    /// quaternion or euler attitude [default: quaternion; a lateral-only run uses euler].
    #[arg(long)]
    pub attitude: Option<String>,
    /// Deprecated, no effect: runs start from trim unless --no-trim.
    #[arg(long)]
    pub trim: bool,
    /// Start from the aircraft file's [initial] state and thrust instead of the level trim at
    /// its condition (the default).
    #[arg(long)]
    pub no_trim: bool,
    #[command(flatten)]
    pub limits: LimitsArgs,
}

impl RunArgs {
    /// The library request of these flags.
    pub fn request(&self) -> RunRequest {
        RunRequest {
            aircraft: self.aircraft.request(),
            input: self.inputs.clone(),
            scenario: self.scenario.clone(),
            inputs_csv: self.inputs_csv.clone(),
            wind: self.winds.clone(),
            duration: self.duration,
            dt: self.dt,
            integrator: self.integrator.clone(),
            rtol: self.rtol,
            dof: self.dof.clone(),
            attitude: self.attitude.clone(),
            trim: self.trim,
            no_trim: self.no_trim,
            samples: None,
            seed: 0,
            limits: self.limits.request(),
        }
    }
}

/// Simulate the 6-DOF response to control inputs and wind.
#[derive(Args)]
#[command(group(clap::ArgGroup::new("seeded").args(["samples", "sensor_noise"]).multiple(true)))]
pub struct SimulateArgs {
    #[command(flatten)]
    run: RunArgs,
    /// Write the time history as CSV (SI units, radians; columns in docs/simulate.md).
    #[arg(short = 'o', long = "output")]
    output: Option<PathBuf>,
    /// Draw the response (α β; u v w; p q r; φ θ ψ; deflections; thrust; altitude) to .svg or .png.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Interval of the rows written to the CSV and the plot, s (default: every step, --dt).
    /// Peaks in the summary are taken over every step.
    #[arg(long, value_name = "S")]
    output_dt: Option<f64>,
    /// Print the summary document as JSON (start, trim, attitude, departure, early end, peaks,
    /// final state, warnings) instead of text.
    #[arg(long)]
    json: bool,
    /// Also fly the run with N derivative sets drawn from the aircraft's [aero.uncertainty] and
    /// report the 5/50/95 % band of the time history (JSON `band`, shaded in --plot).
    #[arg(long, value_name = "N")]
    samples: Option<usize>,
    /// Write the measured flight record instead of the state history to -o: the columns
    /// `dynstab identify` reads (t, airspeed, alpha, beta, p, q, r, phi, theta, psi, ax, ay, az,
    /// elevator, aileron, rudder, thrust, altitude; SI, rad) with Gaussian sensor noise. SPEC
    /// is a number k (k × the default instrumentation noise; 0 for ideal sensors) or
    /// NAME=SIGMA,... in SI (rad, rad/s, m/s², m/s). See docs/simulate.md, "Sensor noise".
    #[arg(long, value_name = "SPEC", conflicts_with = "samples")]
    sensor_noise: Option<String>,
    /// Seed of the --samples draws and of the --sensor-noise noise (the same seed gives the
    /// same band, the same record).
    #[arg(long, default_value_t = 0, requires = "seeded")]
    seed: u64,
}

impl SimulateArgs {
    /// The library request of these flags.
    pub fn request(&self) -> SimulateRequest {
        let mut run = self.run.request();
        run.samples = self.samples;
        run.seed = self.seed;
        SimulateRequest {
            run,
            output_dt: self.output_dt,
            sensor_noise: self.sensor_noise.clone(),
        }
    }
}

pub fn run(args: SimulateArgs) -> anyhow::Result<()> {
    let request = args.request();
    let prepared = simulate::prepare(&request)?;
    print_notes(&prepared.loaded.notes);
    print_notes(&prepared.notes);
    let files = request.run.files();
    let inputs = paths(&files);
    // Every destination is checked before the run, so no file is written if one is bad.
    csv_out::check_destinations(
        &args.output.iter().map(PathBuf::as_path).collect::<Vec<_>>(),
        &args.plot.iter().map(PathBuf::as_path).collect::<Vec<_>>(),
        &inputs,
    )?;
    let spinner = crate::progress::spinner(&format!(
        "simulating {} for {} s{}",
        prepared.scenario.aircraft.name,
        prepared.scenario.options.duration,
        args.samples.map_or(String::new(), |n| format!(
            ", and {n} samples of its uncertainty"
        ))
    ));
    let outcome = simulate::run_prepared(&request, prepared);
    spinner.finish_and_clear();
    let outcome = outcome?;
    print_notes(&outcome.sensor_noise_note().into_iter().collect::<Vec<_>>());
    if let Some(path) = &args.output {
        outcome.write_csv(path, &inputs)?;
    }
    if let Some(path) = &args.plot {
        outcome.figure().save_unless_input(path, &inputs)?;
    }
    let s = &outcome.summary;
    if args.json {
        return crate::output::print_json_sorted(&outcome.json()?);
    }
    crate::output::emit(&outcome.text_with_files(args.output.as_deref(), args.plot.as_deref()))?;
    crate::output::print_warnings(&s.warnings)
}
