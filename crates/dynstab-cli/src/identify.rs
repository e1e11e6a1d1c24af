//! `dynstab identify`: derivatives from a flight-test record (docs/identify.md).

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::{Args, ValueEnum};
use dynstab::commands::CommandOutput;
use dynstab::commands::identify::{self, IdentifyRequest, Start};
use dynstab::commands::input::AircraftInput;
use dynstab::identify::{Axes, Method};

use crate::fit::UnitArg;
use crate::fit::print_notes;
use crate::output::{emit, print_json};

/// `--method`.
#[derive(Clone, Copy, ValueEnum)]
pub enum MethodArg {
    /// The 6-DOF model flown with the measured inputs, fitted to the measured outputs.
    OutputError,
    /// Least squares on the coefficients from the measured accelerations.
    EquationError,
    /// Equation error on Fourier transforms over --band.
    Frequency,
}

/// `--axes`.
#[derive(Clone, Copy, ValueEnum)]
pub enum AxesArg {
    /// CL, CD, Cm.
    Longitudinal,
    /// CY, Cl, Cn.
    Lateral,
    /// All six.
    Both,
}

/// `--start`.
#[derive(Clone, Copy, ValueEnum)]
pub enum StartArg {
    /// The equation-error estimates.
    EquationError,
    /// The aircraft file's derivatives.
    APriori,
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub struct IdentifyArgs {
    /// Flight record CSV: t, airspeed, alpha, beta, p, q, r, phi, theta, psi, ax, ay, az,
    /// elevator, aileron, rudder [, thrust, altitude] (SI, rad, body axes at the CG).
    flight: PathBuf,
    /// Aircraft (built-in name or TOML file): mass, inertia, reference geometry, condition and
    /// the a-priori derivatives (start values, and the values of the fixed ones).
    #[arg(long, value_name = "AIRCRAFT")]
    aircraft: String,
    /// Identification method.
    #[arg(long, value_enum, default_value = "output-error")]
    method: MethodArg,
    /// Which equations.
    #[arg(long, value_enum, default_value = "both")]
    axes: AxesArg,
    /// Derivatives to identify, comma-separated (default: docs/identify.md's set for --axes).
    #[arg(long, value_delimiter = ',', value_name = "NAMES")]
    free: Vec<String>,
    /// Hold a derivative at a value (per rad), NAME=VALUE; repeat or comma-separate.
    #[arg(long, value_delimiter = ',', value_name = "NAME=VALUE")]
    fix: Vec<String>,
    /// Record column under another name: TARGET=SOURCE (TARGET=-SOURCE changes the sign).
    #[arg(long, value_name = "TARGET=SOURCE")]
    column: Vec<String>,
    /// Unit of the record's angles (and rates: deg/s).
    #[arg(long, value_enum, default_value = "rad")]
    angles: UnitArg,
    /// Estimate and remove sensor biases and scale factors first (flight-path reconstruction).
    #[arg(long)]
    compatibility: bool,
    /// Frequency band of --method frequency, Hz: LOW,HIGH (default 0.1,2).
    #[arg(long, value_delimiter = ',', value_name = "HZ")]
    band: Vec<f64>,
    /// Where output error starts.
    #[arg(long, value_enum, default_value = "equation-error")]
    start: StartArg,
    /// Also estimate a constant bias on every output (output error).
    #[arg(long)]
    biases: bool,
    /// Most output-error iterations.
    #[arg(long, value_name = "N")]
    max_iterations: Option<usize>,
    /// Measured against identified responses (SVG or PNG).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Write the aircraft file with the identified derivatives and their uncertainty.
    #[arg(long, value_name = "FILE")]
    write_aero: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

impl IdentifyArgs {
    /// The library request of these flags.
    pub fn request(&self) -> IdentifyRequest {
        IdentifyRequest {
            flight: self.flight.clone().into(),
            aircraft: AircraftInput {
                aircraft: self.aircraft.clone(),
                ..AircraftInput::default()
            },
            method: match self.method {
                MethodArg::OutputError => Method::OutputError,
                MethodArg::EquationError => Method::EquationError,
                MethodArg::Frequency => Method::Frequency,
            },
            axes: match self.axes {
                AxesArg::Longitudinal => Axes::Longitudinal,
                AxesArg::Lateral => Axes::Lateral,
                AxesArg::Both => Axes::Both,
            },
            free: self.free.clone(),
            fix: self.fix.clone(),
            column: self.column.clone(),
            angles: self.angles.into(),
            compatibility: self.compatibility,
            band: self.band.clone(),
            start: match self.start {
                StartArg::EquationError => Start::EquationError,
                StartArg::APriori => Start::APriori,
            },
            biases: self.biases,
            max_iterations: self.max_iterations,
        }
    }
}

pub fn run(a: IdentifyArgs) -> anyhow::Result<()> {
    let request = a.request();
    let files = request.files();
    let inputs: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
    let out: Vec<&Path> = a.write_aero.iter().map(PathBuf::as_path).collect();
    let plots: Vec<&Path> = a.plot.iter().map(PathBuf::as_path).collect();
    dynstab::files::check_destinations(&out, &plots, &inputs)?;
    let outcome = identify::run(&request)?;
    if let Some(path) = &a.plot {
        outcome
            .fit_figure()
            .save_unless_input(path, &inputs)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if a.json {
        print_json(&outcome.document)?;
    } else {
        emit(&outcome.text())?;
        for w in outcome.warnings() {
            crate::output::warning(&w);
        }
    }
    print_notes(&outcome.notes());
    crate::fit::forced::write_aircraft(&out, &inputs, &outcome.toml)
}
