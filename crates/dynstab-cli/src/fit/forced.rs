//! `dynstab fit forced`: forced simple-harmonic oscillation (Bottigliero et al. 2025).

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::{Args, ValueEnum};
use dynstab::commands::CommandOutput;
use dynstab::commands::fit_forced::{self, FitForcedRequest, RecordFormatChoice};
use dynstab::estimate::forced::Axis;

use super::{UnitArg, print_notes};
use crate::args::paths;
use crate::output::{emit, print_json};

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum FormatArg {
    Auto,
    Csv,
    Table,
    Su2,
    Fluent,
    Vspaero,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum DimArg {
    #[value(name = "2")]
    Two,
    #[value(name = "3")]
    Three,
}

#[derive(Clone, Copy, ValueEnum)]
enum AxisArg {
    Pitch,
    Roll,
    Yaw,
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub struct ForcedArgs {
    /// The record: dynstab CSV (`t` (s), the motion column `theta`/`phi`/`psi` (optional), any
    /// of CL, CD, CY, Cl, Cm, Cn, CX, CZ), an SU2 history.csv, a Fluent report .out, a VSPAERO
    /// unsteady .history, or any CSV/whitespace table with --column (docs/interop.md).
    data: PathBuf,
    /// Oscillation axis (taken from --su2-config when given).
    #[arg(long, value_enum)]
    axis: Option<AxisArg>,
    /// Record format; `auto` detects it from the content and extension.
    #[arg(long, value_enum, default_value = "auto")]
    format: FormatArg,
    /// Column map TARGET=SOURCE (repeatable), e.g. `--column time=t --column Cm=CMy`;
    /// TARGET=-SOURCE changes the sign. Targets: t, theta, phi, psi, CL, CD, CY, Cl, Cm, Cn, CX, CZ.
    #[arg(long = "column", value_name = "TARGET=SOURCE")]
    columns: Vec<String>,
    /// SU2 configuration of the run: the motion (RIGID_MOTION pitching, or a vertical plunge
    /// fitted as the induced angle of attack), TIME_STEP, REF_LENGTH and the free-stream speed.
    #[arg(long, value_name = "FILE.cfg")]
    su2_config: Option<PathBuf>,
    /// SU2 run dimension (axes differ: 3-D x aft, y right, z up; 2-D x aft, y up); detected
    /// from the history when omitted.
    #[arg(long, value_enum)]
    su2_dim: Option<DimArg>,
    /// Motion amplitude A, deg, when the file has no motion column.
    #[arg(long, value_name = "DEG")]
    amplitude: Option<f64>,
    /// Motion frequency f, Hz (prescribes the motion with --amplitude, or fixes the frequency of
    /// a motion column).
    #[arg(long, value_name = "HZ")]
    frequency: Option<f64>,
    /// Motion phase φ in θ = A sin(2πft + φ), deg.
    #[arg(long, value_name = "DEG", default_value_t = 0.0)]
    phase: f64,
    /// Mean angle of attack α0, deg: also derives Cl_beta, Cn_beta, ... (roll, yaw).
    #[arg(long, value_name = "DEG")]
    alpha: Option<f64>,
    /// Complete cycles to fit: `last`, a number N (the last N) or `all`.
    #[arg(long, default_value = "last")]
    cycles: String,
    /// Angle unit of the derivatives (rad with --speed and a length: nondimensional rates).
    #[arg(long, value_enum, default_value = "rad")]
    units: UnitArg,
    /// Unit of the angle columns in the file.
    #[arg(long, value_enum, default_value = "deg")]
    angles: UnitArg,
    /// Free-stream speed V, m/s (reduced frequency; nondimensional rates with --units rad).
    #[arg(long, value_name = "M_PER_S")]
    speed: Option<f64>,
    /// Reference chord c, m (pitch).
    #[arg(long, value_name = "M")]
    chord: Option<f64>,
    /// Reference span b, m (roll, yaw).
    #[arg(long, value_name = "M")]
    span: Option<f64>,
    /// Write hysteresis loops (.svg or .png).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Write an aircraft TOML file: --aircraft BASE with the fitted derivatives and their
    /// standard errors in [aero.uncertainty] (docs/estimation.md, "Writing the aircraft file").
    #[arg(long, value_name = "OUT.toml", requires = "aircraft")]
    write_aero: Option<PathBuf>,
    /// The base aircraft of --write-aero: a built-in name or an aircraft file.
    #[arg(long, value_name = "BASE", requires = "write_aero")]
    aircraft: Option<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

impl ForcedArgs {
    /// The library request of these flags.
    pub fn request(&self) -> FitForcedRequest {
        FitForcedRequest {
            data: self.data.clone().into(),
            axis: self.axis.map(|a| match a {
                AxisArg::Pitch => Axis::Pitch,
                AxisArg::Roll => Axis::Roll,
                AxisArg::Yaw => Axis::Yaw,
            }),
            format: match self.format {
                FormatArg::Auto => RecordFormatChoice::Auto,
                FormatArg::Csv => RecordFormatChoice::Csv,
                FormatArg::Table => RecordFormatChoice::Table,
                FormatArg::Su2 => RecordFormatChoice::Su2,
                FormatArg::Fluent => RecordFormatChoice::Fluent,
                FormatArg::Vspaero => RecordFormatChoice::Vspaero,
            },
            column: self.columns.clone(),
            su2_config: self.su2_config.clone(),
            su2_dim: self.su2_dim.map(|d| match d {
                DimArg::Two => 2,
                DimArg::Three => 3,
            }),
            amplitude: self.amplitude,
            frequency: self.frequency,
            phase: self.phase,
            alpha: self.alpha,
            cycles: self.cycles.clone(),
            units: self.units.into(),
            angles: self.angles.into(),
            speed: self.speed,
            chord: self.chord,
            span: self.span,
            aircraft: self.aircraft.clone(),
        }
    }
}

pub fn run(a: ForcedArgs) -> anyhow::Result<()> {
    if a.write_aero.is_some() {
        return run_write_aero(a);
    }
    let outcome = fit_forced::run(&a.request())?;
    if let Some(path) = &a.plot {
        outcome
            .hysteresis_loops()?
            .save_unless_input(path, &[a.data.as_path()])
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if a.json {
        return print_json(&outcome.document);
    }
    emit(&outcome.text())?;
    print_notes(&outcome.notes());
    Ok(())
}

/// `--write-aero`: the fit, then the base aircraft with its derivatives, every destination
/// checked against every input (the record, the SU2 configuration, the base file) first.
fn run_write_aero(a: ForcedArgs) -> anyhow::Result<()> {
    let request = a.request();
    let files = request.files();
    let inputs = paths(&files);
    let out: Vec<&Path> = a.write_aero.iter().map(PathBuf::as_path).collect();
    let plots: Vec<&Path> = a.plot.iter().map(PathBuf::as_path).collect();
    dynstab::files::check_destinations(&out, &plots, &inputs)?;
    let written = fit_forced::fitted_aircraft(&request)?;
    if let Some(path) = &a.plot {
        written
            .fit
            .hysteresis_loops()?
            .save_unless_input(path, &inputs)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if a.json {
        print_json(&written.fit.document)?;
    } else {
        emit(&written.text())?;
    }
    print_notes(&written.notes());
    write_aircraft(&out, &inputs, &written.file.toml)
}

/// Writes the aircraft file (atomically, never over an input) and says so on stderr.
pub(crate) fn write_aircraft(out: &[&Path], inputs: &[&Path], toml: &str) -> anyhow::Result<()> {
    for path in out {
        dynstab::files::write_text(path, inputs, toml)?;
        crate::output::diagnostic(format_args!("wrote {}", path.display()));
    }
    Ok(())
}
