//! `dynstab simulate` and the run options it shares with `dynstab sweep`.

use crate::output::outln;
use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use dynstab::dynamics::integrate::Tolerance;
use dynstab::dynamics::{CombinedWind, InputSignal, Integrator, TabulatedInput};
use dynstab::io::{csv_out, scenario_toml::ScenarioFile, wind_spec::parse_wind};
use dynstab::report::{at_output_interval, simulation_report, time_history};
use dynstab::scenario::{Scenario, parse_attitude, parse_dof, parse_integrator};

/// Options that define a run (shared by `simulate` and `sweep`).
#[derive(Args, Clone)]
pub struct RunArgs {
    /// Aircraft TOML file or built-in example name (see `dynstab list`).
    pub aircraft: String,
    #[command(flatten)]
    cg: crate::cg::CgArg,
    #[command(flatten)]
    geometry: crate::aircraft_input::GeometryInput,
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
    /// euler or quaternion attitude [default: euler].
    #[arg(long)]
    pub attitude: Option<String>,
    /// Start from trim at the aircraft's condition instead of the file's initial state.
    #[arg(long)]
    pub trim: bool,
    #[command(flatten)]
    pub limits: crate::limits_arg::LimitsArg,
}

impl RunArgs {
    /// The files this run reads (an output must not overwrite any of them).
    pub fn input_files(&self) -> Vec<&Path> {
        let mut files = vec![Path::new(&self.aircraft)];
        files.extend(self.scenario.as_deref());
        files.extend(self.inputs_csv.as_deref());
        files
    }

    /// Builds the scenario: scenario file first, then command-line flags on top.
    pub fn scenario(&self) -> anyhow::Result<Scenario> {
        let aircraft = self.geometry.load(&self.aircraft, &self.cg)?;
        let mut scenario = Scenario::new(aircraft);
        let file = match &self.scenario {
            Some(path) => Some((ScenarioFile::load(path)?, path.clone())),
            None => None,
        };
        let mut wind_specs = Vec::new();
        if let Some((f, path)) = &file {
            let base = path.parent().map(PathBuf::from).unwrap_or_default();
            scenario.schedule = f.schedule(&base)?;
            if let Some(v) = f.duration {
                scenario.options.duration = v;
            }
            if let Some(v) = f.dt {
                scenario.options.dt = v;
            }
            if let Some(v) = &f.integrator {
                scenario.options.integrator = parse_integrator(v)?;
            }
            if let Some(v) = &f.dof {
                scenario.options.dof = parse_dof(v)?;
            }
            if let Some(v) = &f.attitude {
                scenario.options.attitude = parse_attitude(v)?;
            }
            scenario.start_from_trim = f.trim.unwrap_or(false);
            wind_specs.extend(f.wind.iter().cloned());
        }
        for spec in &self.inputs {
            scenario
                .schedule
                .signals
                .push(InputSignal::parse_short(spec)?);
        }
        if let Some(path) = &self.inputs_csv {
            scenario
                .schedule
                .tables
                .extend(TabulatedInput::read_csv(path)?);
        }
        if let Some(v) = self.duration {
            scenario.options.duration = v;
        }
        if let Some(v) = self.dt {
            scenario.options.dt = v;
        }
        if let Some(v) = &self.integrator {
            scenario.options.integrator = parse_integrator(v)?;
        }
        if let Some(rtol) = self.rtol {
            if !(rtol.is_finite() && rtol > 0.0) {
                anyhow::bail!("--rtol must be positive, got {rtol}");
            }
            scenario.options.integrator = Integrator::Dopri5(Tolerance {
                relative: rtol,
                absolute: rtol * 1e-2,
            });
        }
        if let Some(v) = &self.dof {
            scenario.options.dof = parse_dof(v)?;
        }
        if let Some(v) = &self.attitude {
            scenario.options.attitude = parse_attitude(v)?;
        }
        scenario.start_from_trim |= self.trim;
        wind_specs.extend(self.winds.iter().cloned());
        if !wind_specs.is_empty() {
            let parts = wind_specs
                .iter()
                .map(|s| parse_wind(s))
                .collect::<Result<Vec<_>, _>>()?;
            scenario.wind = Box::new(CombinedWind { parts });
        }
        Ok(scenario)
    }
}

/// Simulate the 6-DOF response to control inputs and wind.
#[derive(Args)]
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
}

pub fn run(args: SimulateArgs) -> anyhow::Result<()> {
    let scenario = args.run.scenario()?;
    args.run
        .limits
        .check(&dynstab::limits::Estimate::scenario(&scenario))?;
    // Every destination is checked before the run, so no file is written if one is bad.
    csv_out::check_destinations(
        &args.output.iter().map(PathBuf::as_path).collect::<Vec<_>>(),
        &args.plot.iter().map(PathBuf::as_path).collect::<Vec<_>>(),
        &args.run.input_files(),
    )?;
    let spinner = crate::progress::spinner(&format!(
        "simulating {} for {} s",
        scenario.aircraft.name, scenario.options.duration
    ));
    let result = scenario
        .run()
        .with_context(|| format!("simulating {}", scenario.aircraft.name));
    spinner.finish_and_clear();
    let result = result?;
    let traj = &result.trajectory;
    let written = match args.output_dt {
        Some(dt) => at_output_interval(traj, dt).context("--output-dt")?,
        None => traj.clone(),
    };
    if let Some(path) = &args.output {
        csv_out::write_trajectory(path, &args.run.input_files(), &written)?;
    }
    if let Some(path) = &args.plot {
        let title = format!("{}: 6-DOF response", scenario.aircraft.name);
        time_history::figure(&title, &written).save_unless_input(path, &args.run.input_files())?;
    }
    let s = simulation_report(&scenario, &result)?;
    let deg = f64::to_degrees;
    outln!(
        "Simulated {} for {} s ({} rows{}{}{})",
        scenario.aircraft.name,
        s.duration_s,
        s.samples,
        if written.samples.len() == s.samples {
            String::new()
        } else {
            format!(", {} written", written.samples.len())
        },
        args.output
            .as_ref()
            .map_or(String::new(), |p| format!(", CSV {}", p.display())),
        args.plot
            .as_ref()
            .map_or(String::new(), |p| format!(", plot {}", p.display())),
    );
    if let Some(t) = &s.trim {
        outln!(
            "  trim: alpha {:.4} deg, elevator {:.4} deg, thrust {:.1} N",
            deg(t.alpha),
            deg(t.elevator),
            t.thrust
        );
    }
    let [p, q, r] = s.peak_rates_rad_s.map(deg);
    outln!(
        "  peak |alpha| {:.3} deg, |beta| {:.3} deg, |p| {p:.3}, |q| {q:.3}, |r| {r:.3} deg/s",
        deg(s.peak_alpha_rad),
        deg(s.peak_beta_rad),
    );
    let [phi, theta, psi] = s.final_euler_rad.map(deg);
    outln!(
        "  final: airspeed {:.3} m/s, altitude {:.2} m, phi {phi:.3} deg, theta {theta:.3} deg, psi {psi:.3} deg",
        s.final_airspeed_m_s,
        s.final_altitude_m,
    );
    crate::output::print_warnings(&s.warnings)
}
