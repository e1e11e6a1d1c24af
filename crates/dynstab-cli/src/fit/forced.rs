//! `dynstab fit forced`: forced simple-harmonic oscillation (Bottigliero et al. 2025).

use crate::output::outln;
use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use dynstab::estimate::forced::{
    self, Axis, CycleSelection, ForcedFit, ForcedOptions, ForcedRecord, PrescribedMotion,
    ReferenceFlow,
};
use dynstab::io::table::Table;

use super::{UnitArg, print_notes};
use crate::output::print_json;

#[derive(Clone, Copy, ValueEnum)]
enum AxisArg {
    Pitch,
    Roll,
    Yaw,
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub struct ForcedArgs {
    /// CSV with a header: `t` (s), the motion column `theta`/`phi`/`psi` (optional), and any of
    /// CL, CD, CY, Cl, Cm, Cn, CX, CZ.
    data: PathBuf,
    /// Oscillation axis.
    #[arg(long, value_enum)]
    axis: AxisArg,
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
    let axis = match a.axis {
        AxisArg::Pitch => Axis::Pitch,
        AxisArg::Roll => Axis::Roll,
        AxisArg::Yaw => Axis::Yaw,
    };
    let table = Table::read(&a.data)?;
    let has_column = table.column(axis.angle_name()).is_some();
    let prescribed = match (a.amplitude, a.frequency) {
        (Some(amp), Some(f)) => Some(PrescribedMotion {
            amplitude: amp.to_radians(),
            frequency_hz: f,
            phase: a.phase.to_radians(),
        }),
        (Some(_), None) if !has_column => {
            bail!("--amplitude needs --frequency to prescribe the motion")
        }
        (None, Some(_)) if !has_column => bail!(
            "the file has no '{}' column, so the motion needs --amplitude as well as --frequency",
            axis.angle_name()
        ),
        _ => None,
    };
    let record = ForcedRecord::from_table(&table, axis, a.angles.into(), prescribed)?;
    let length = match axis {
        Axis::Pitch => a.chord,
        Axis::Roll | Axis::Yaw => a.span,
    };
    let reference = match (a.speed, length) {
        (Some(speed), Some(length)) => Some(ReferenceFlow { speed, length }),
        (None, None) => None,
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
        frequency_hz: if has_column { a.frequency } else { None },
    };
    let mut fit = forced::fit_forced(&record, &opts)?;
    if has_column && a.amplitude.is_some() {
        fit.notes.push(format!(
            "--amplitude/--phase ignored: the motion is read from the '{}' column",
            axis.angle_name()
        ));
    }
    dynstab::validity::require_finite(&format!("fit forced of {}", a.data.display()), &fit)?;
    if let Some(path) = &a.plot {
        dynstab::report::figures::hysteresis_loops(&record, &fit)
            .save_unless_input(path, &[a.data.as_path()])
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if a.json {
        return print_json(&fit);
    }
    print_table(&fit)?;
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
