//! `dynstab fit forced`: forced simple-harmonic oscillation (Bottigliero et al. 2025).

use crate::output::outln;
use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, ValueEnum};
use dynstab::commands::fit_forced::{self, FitForcedOutcome, FitForcedRequest, RecordFormatChoice};
use dynstab::estimate::forced::{Axis, ForcedFit};

use super::{UnitArg, print_notes};
use crate::output::print_json;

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
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

impl ForcedArgs {
    /// The library request of these flags.
    pub fn request(&self) -> FitForcedRequest {
        FitForcedRequest {
            data: self.data.clone(),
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
        }
    }
}

pub fn run(a: ForcedArgs) -> anyhow::Result<()> {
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
    print_columns(&outcome)?;
    print_table(&outcome.document, outcome.notes_without_columns())?;
    Ok(())
}

/// The column map, echoed before the results (only when it is not the identity).
fn print_columns(outcome: &FitForcedOutcome) -> anyhow::Result<()> {
    if outcome.columns_are_identity() {
        return Ok(());
    }
    outln!("columns (dynstab = file):");
    for m in outcome.mapping() {
        outln!("  {}", m.describe());
    }
    outln!();
    Ok(())
}

fn print_table(fit: &ForcedFit, notes: &[String]) -> anyhow::Result<()> {
    outln!(
        "forced {} oscillation: f = {:.6} Hz, A = {:.4} deg, {} of {} complete cycles fitted",
        fit.axis.name(),
        fit.frequency_hz,
        fit.amplitude_deg,
        fit.cycles_used,
        fit.cycles_available
    );
    outln!("motion: {}", fit.motion);
    if let Some(a0) = fit.alpha0_deg {
        outln!("alpha0 = {a0} deg");
    }
    if let (Some(k), Some(def)) = (fit.reduced_frequency, &fit.reduced_frequency_length) {
        outln!("reduced frequency k = {k:.6} ({def})");
    }
    outln!(
        "units: in-phase {}, out-of-phase {} (rate in {})",
        fit.units.in_phase,
        fit.units.out_of_phase,
        fit.units.rate
    );
    outln!();
    outln!(
        "{:<34} {:>14} {:>11} {:>14} {:>9} {:>9}",
        "derivative",
        "least squares",
        "std err",
        "Fourier",
        "R²",
        "harmonics"
    );
    for c in fit.coefficients.values() {
        // Harmonics without a fundamental (e.g. CD ∝ θ²) have no finite ratio.
        let harmonics = match c.higher_harmonic_ratio {
            Some(r) => format!("{:.3}%", 100.0 * r),
            None => "no fund.".to_string(),
        };
        outln!(
            "{:<34} {:>14.6e} {:>11.3e} {:>14.6e} {:>9.6} {:>9}",
            c.in_phase_name,
            c.in_phase,
            c.stderr_in_phase,
            c.fourier_in_phase,
            c.r_squared,
            harmonics
        );
        outln!(
            "{:<34} {:>14.6e} {:>11.3e} {:>14.6e}",
            c.out_of_phase_name,
            c.out_of_phase,
            c.stderr_out_of_phase,
            c.fourier_out_of_phase
        );
        for (name, d) in &c.derived {
            outln!(
                "{:<34} {:>14.6e} {:>11.3e}   (from alpha0)",
                name,
                d.value,
                d.stderr
            );
        }
    }
    outln!();
    outln!("per-cycle Fourier estimates (* = fitted):");
    for (name, c) in &fit.coefficients {
        crate::output::write_fmt(format_args!("{name:<4}"))?;
        for pc in &c.per_cycle {
            crate::output::write_fmt(format_args!(
                "  {}{}: {:.4e} / {:.4e}",
                pc.cycle,
                if pc.used { "*" } else { "" },
                pc.in_phase,
                pc.out_of_phase
            ))?;
        }
        outln!();
    }
    print_notes(notes);
    Ok(())
}
