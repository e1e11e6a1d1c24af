//! `dynstab fit forced`: forced simple-harmonic oscillation (Bottigliero et al. 2025).

use crate::output::outln;
use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use dynstab::estimate::forced::{
    self, Axis, CycleSelection, ForcedFit, ForcedOptions, ForcedRecord, PrescribedMotion,
    ReferenceFlow,
};
use dynstab::io::cfd_record::{ForcedInput, RecordFormat, RecordOptions, read_forced_input};
use dynstab::io::column_map::ColumnSpec;
use dynstab::io::su2::Dimension;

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
    alpha0: Option<f64>,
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

pub fn run(a: ForcedArgs) -> anyhow::Result<()> {
    let input = read_input(&a)?;
    let su2_motion = input.su2.as_ref().map(|s| &s.motion);
    let axis = match (a.axis, su2_motion) {
        (None, None) => {
            bail!("--axis is required (pitch, roll or yaw) unless --su2-config gives the motion")
        }
        (None, Some(m)) => m.axis,
        (Some(_), Some(m)) if m.plunge.is_some() => bail!(
            "--axis contradicts the SU2 configuration, which plunges along SU2's {} axis (fitted \
             as the induced angle of attack): drop --axis",
            m.su2_axis
        ),
        (Some(arg), m) => {
            let axis = match arg {
                AxisArg::Pitch => Axis::Pitch,
                AxisArg::Roll => Axis::Roll,
                AxisArg::Yaw => Axis::Yaw,
            };
            if let Some(m) = m.filter(|m| m.axis != axis) {
                bail!(
                    "--axis {} contradicts the SU2 configuration, which oscillates about SU2's {} axis ({})",
                    axis.name(),
                    m.su2_axis,
                    m.axis.name()
                );
            }
            axis
        }
    };
    let table = &input.table;
    let has_column = table.column(axis.angle_name()).is_some();
    let prescribed = match (a.amplitude, a.frequency, su2_motion) {
        (Some(_), _, Some(_)) | (_, Some(_), Some(_)) => {
            bail!("the motion comes from --su2-config: drop --amplitude/--frequency")
        }
        // A plunge's induced Δα depends on V: a --speed overrides the configuration's.
        (None, None, Some(m)) => Some(m.prescribed(a.speed)?),
        (Some(amp), Some(f), None) => Some(PrescribedMotion {
            amplitude: amp.to_radians(),
            frequency_hz: f,
            phase: a.phase.to_radians(),
        }),
        (Some(_), None, None) if !has_column => {
            bail!("--amplitude needs --frequency to prescribe the motion")
        }
        (None, Some(_), None) if !has_column => bail!(
            "the file has no '{}' column, so the motion needs --amplitude as well as --frequency",
            axis.angle_name()
        ),
        _ => None,
    };
    let record = ForcedRecord::from_table(table, axis, a.angles.into(), prescribed)?;
    let su2 = input.su2.as_ref();
    let length = match axis {
        Axis::Pitch => a.chord.or(su2.and_then(|s| s.ref_length)),
        Axis::Roll | Axis::Yaw => a.span,
    };
    let speed = a.speed.or(su2.and_then(|s| s.speed));
    let reference = match (speed, length) {
        (Some(speed), Some(length)) => Some(ReferenceFlow { speed, length }),
        (None, None) => None,
        (Some(_), None) if su2.is_some() && a.speed.is_none() => None,
        (None, Some(_)) if su2.is_some() && a.chord.is_none() => None,
        (Some(_), None) => bail!(
            "--speed needs the reference length for --axis {}: {}",
            axis.name(),
            if axis == Axis::Pitch {
                "--chord"
            } else {
                "--span"
            }
        ),
        (None, Some(_)) => bail!("the reference length needs --speed as well"),
    };
    let opts = ForcedOptions {
        axis,
        alpha0: a.alpha0.map(f64::to_radians),
        cycles: a.cycles.parse::<CycleSelection>()?,
        units: a.units.into(),
        reference,
        frequency_hz: if has_column && su2_motion.is_none() {
            a.frequency
        } else {
            None
        },
    };
    let mut fit = forced::fit_forced(&record, &opts)?;
    if let Some(m) = su2_motion {
        m.name_fit(&mut fit);
    }
    if has_column && a.amplitude.is_some() {
        fit.notes.push(format!(
            "--amplitude/--phase ignored: the motion is read from the '{}' column",
            axis.angle_name()
        ));
    }
    dynstab::validity::require_finite(&format!("fit forced of {}", a.data.display()), &fit)?;
    // A plain dynstab CSV gets no input notes (its output stays as it always was).
    let plain = input.format == RecordFormat::Csv && is_identity(&input) && input.notes.is_empty();
    let mut input_notes = Vec::new();
    if !plain {
        input_notes.push(format!(
            "input: {} ({})",
            input.format.name(),
            a.data.display()
        ));
    }
    input_notes.extend(input.notes.iter().cloned());
    if let Some(s) = su2 {
        input_notes.push(format!(
            "SU2 MACH_NUMBER = {}, speed = {}, REF_LENGTH = {}, REF_AREA = {}",
            dynstab_opt(s.mach, ""),
            s.speed
                .map_or_else(|| "unknown".to_string(), |v| format!("{v:.3} m/s")),
            dynstab_opt(s.ref_length, " m"),
            dynstab_opt(s.ref_area, " m²")
        ));
    }
    fit.notes.splice(0..0, input_notes);
    if let Some(path) = &a.plot {
        dynstab::report::figures::hysteresis_loops(&record, &fit)
            .save_unless_input(path, &[a.data.as_path()])
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if a.json {
        if !plain {
            fit.notes.extend(
                input
                    .mapping
                    .iter()
                    .map(|m| format!("column {}", m.describe())),
            );
        }
        return print_json(&fit);
    }
    print_columns(&input)?;
    print_table(&fit)?;
    Ok(())
}

/// Whether every column was found under dynstab's own name.
fn is_identity(input: &ForcedInput) -> bool {
    input
        .mapping
        .iter()
        .all(|m| m.factor == 1.0 && m.reason == "exact name")
}

fn dynstab_opt(v: Option<f64>, unit: &str) -> String {
    v.map_or_else(|| "unknown".to_string(), |v| format!("{v}{unit}"))
}

/// Reads the record in its format, with the column map and the SU2 configuration.
fn read_input(a: &ForcedArgs) -> anyhow::Result<ForcedInput> {
    let columns = a
        .columns
        .iter()
        .map(|c| c.parse::<ColumnSpec>())
        .collect::<Result<Vec<_>, _>>()?;
    let format = match a.format {
        FormatArg::Auto => None,
        FormatArg::Csv => Some(RecordFormat::Csv),
        FormatArg::Table => Some(RecordFormat::Whitespace),
        FormatArg::Su2 => Some(RecordFormat::Su2),
        FormatArg::Fluent => Some(RecordFormat::Fluent),
        FormatArg::Vspaero => Some(RecordFormat::VspaeroHistory),
    };
    let opts = RecordOptions {
        format,
        columns,
        su2_config: a.su2_config.clone(),
        su2_dimension: a.su2_dim.map(|d| match d {
            DimArg::Two => Dimension::Two,
            DimArg::Three => Dimension::Three,
        }),
        chord: a.chord,
        span: a.span,
    };
    Ok(read_forced_input(&a.data, &opts)?)
}

/// The column map, echoed before the results (only when it is not the identity).
fn print_columns(input: &ForcedInput) -> anyhow::Result<()> {
    if is_identity(input) {
        return Ok(());
    }
    outln!("columns (dynstab = file):");
    for m in &input.mapping {
        outln!("  {}", m.describe());
    }
    outln!();
    Ok(())
}

fn print_table(fit: &ForcedFit) -> anyhow::Result<()> {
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
        let harmonics = if c.higher_harmonic_ratio.is_finite() {
            format!("{:.3}%", 100.0 * c.higher_harmonic_ratio)
        } else {
            "no fund.".to_string()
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
    print_notes(&fit.notes);
    Ok(())
}
