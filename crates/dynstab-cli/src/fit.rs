//! `dynstab fit forced|free|static`: derivatives from time histories and sweeps.
//!
//! Thin layer: reads the CSV files, turns flags into library options (degrees → radians at this
//! edge), calls `dynstab::estimate` and prints a table or JSON. Methods and units are in
//! `docs/estimation.md`.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::{Args, Subcommand, ValueEnum};
use dynstab::estimate::forced::{
    self, Axis, CycleSelection, ForcedOptions, ForcedRecord, PrescribedMotion, ReferenceFlow,
};
use dynstab::estimate::free::{self, PivotShiftInput, TunnelFlow};
use dynstab::estimate::static_sweep::{self, SweepAngle};
use dynstab::estimate::{AngleUnit, to_radians};
use dynstab::io::table::Table;

/// Arguments of `dynstab fit`.
#[derive(Args)]
pub struct FitArgs {
    #[command(subcommand)]
    method: Method,
}

#[derive(Subcommand)]
enum Method {
    /// Forced simple-harmonic oscillation (Bottigliero et al. 2025): in-phase and out-of-phase derivatives.
    Forced(ForcedArgs),
    /// Free oscillation in yaw on a spring rig (the V-tail UAV thesis (UTM)): Cn_beta, Cn_r (and Cy_beta, Cy_r).
    Free(FreeArgs),
    /// Static angle sweep (the V-tail UAV thesis (UTM)): linear region, slopes, amplification factor.
    Static(StaticArgs),
}

#[derive(Clone, Copy, ValueEnum)]
enum AxisArg {
    Pitch,
    Roll,
    Yaw,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum UnitArg {
    Deg,
    Rad,
}

impl From<UnitArg> for AngleUnit {
    fn from(u: UnitArg) -> Self {
        match u {
            UnitArg::Deg => AngleUnit::Deg,
            UnitArg::Rad => AngleUnit::Rad,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum SweepAngleArg {
    Beta,
    Psi,
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
struct ForcedArgs {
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

#[derive(Args)]
#[command(allow_negative_numbers = true)]
struct FreeArgs {
    /// Wind-on record: CSV with `t` (s) and `psi` (deg unless --angles rad).
    wind_on: PathBuf,
    /// Wind-off record of the same rig.
    #[arg(long, value_name = "FILE")]
    wind_off: PathBuf,
    /// Yaw moment of inertia about the pivot, kg·m².
    #[arg(long, value_name = "KG_M2")]
    inertia: f64,
    /// Wind speed U, m/s.
    #[arg(long, value_name = "M_PER_S")]
    speed: Option<f64>,
    /// Air density ρ, kg/m³.
    #[arg(long, value_name = "KG_PER_M3")]
    density: Option<f64>,
    /// Reference area S, m².
    #[arg(long, value_name = "M2")]
    area: Option<f64>,
    /// Reference span b, m.
    #[arg(long, value_name = "M")]
    span: Option<f64>,
    /// Wind-on record with the pivot moved (pivot-shift method for Cy_beta, Cy_r).
    #[arg(long, value_name = "FILE")]
    pivot2: Option<PathBuf>,
    /// Distance of the second pivot aft of the first, m (negative when forward).
    #[arg(long, value_name = "M")]
    pivot_offset: Option<f64>,
    /// Yaw inertia about the second pivot, kg·m².
    #[arg(long, value_name = "KG_M2")]
    inertia2: Option<f64>,
    /// Unit of the `psi` column.
    #[arg(long, value_enum, default_value = "deg")]
    angles: UnitArg,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
struct StaticArgs {
    /// CSV with the angle column and any of CL, CD, CY, Cl, Cm, Cn, CX, CZ.
    sweep: PathBuf,
    /// The sweep angle column.
    #[arg(long, value_enum)]
    angle: SweepAngleArg,
    /// Unit of the angle column.
    #[arg(long, value_enum, default_value = "deg")]
    angles: UnitArg,
    /// Linearity tolerance: largest residual as a fraction of the coefficient's sweep range.
    #[arg(long, default_value_t = static_sweep::DEFAULT_TOLERANCE)]
    tolerance: f64,
    /// Dynamic Cn_beta (per rad) for the amplification factor.
    #[arg(long, value_name = "X", conflicts_with = "dynamic_json")]
    dynamic_cn_beta: Option<f64>,
    /// JSON written by `dynstab fit free --json`, whose Cn_beta is the dynamic value.
    #[arg(long, value_name = "FILE")]
    dynamic_json: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// Runs `dynstab fit`.
pub fn run(args: FitArgs) -> anyhow::Result<()> {
    match args.method {
        Method::Forced(a) => run_forced(a),
        Method::Free(a) => run_free(a),
        Method::Static(a) => run_static(a),
    }
}

fn run_forced(a: ForcedArgs) -> anyhow::Result<()> {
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
    if let Some(path) = &a.plot {
        forced::loops_figure(&record, &fit)
            .save(path)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&fit)?);
        return Ok(());
    }
    println!(
        "forced {} oscillation: f = {:.6} Hz, A = {:.4} deg, {} of {} complete cycles fitted",
        fit.axis.name(),
        fit.frequency_hz,
        fit.amplitude_deg,
        fit.cycles_used,
        fit.cycles_available
    );
    println!("motion: {}", fit.motion);
    if let Some(a0) = fit.alpha0_deg {
        println!("alpha0 = {a0} deg");
    }
    if let (Some(k), Some(def)) = (fit.reduced_frequency, &fit.reduced_frequency_length) {
        println!("reduced frequency k = {k:.6} ({def})");
    }
    println!(
        "units: in-phase {}, out-of-phase {} (rate in {})",
        fit.units.in_phase, fit.units.out_of_phase, fit.units.rate
    );
    println!();
    println!(
        "{:<34} {:>14} {:>11} {:>14} {:>9} {:>9}",
        "derivative", "least squares", "std err", "Fourier", "R²", "harmonics"
    );
    for c in fit.coefficients.values() {
        // Harmonics without a fundamental (e.g. CD ∝ θ²) have no finite ratio.
        let harmonics = if c.higher_harmonic_ratio.is_finite() {
            format!("{:.3}%", 100.0 * c.higher_harmonic_ratio)
        } else {
            "no fund.".to_string()
        };
        println!(
            "{:<34} {:>14.6e} {:>11.3e} {:>14.6e} {:>9.6} {:>9}",
            c.in_phase_name,
            c.in_phase,
            c.stderr_in_phase,
            c.fourier_in_phase,
            c.r_squared,
            harmonics
        );
        println!(
            "{:<34} {:>14.6e} {:>11.3e} {:>14.6e}",
            c.out_of_phase_name, c.out_of_phase, c.stderr_out_of_phase, c.fourier_out_of_phase
        );
        for (name, d) in &c.derived {
            println!(
                "{:<34} {:>14.6e} {:>11.3e}   (from alpha0)",
                name, d.value, d.stderr
            );
        }
    }
    println!();
    println!("per-cycle Fourier estimates (* = fitted):");
    for (name, c) in &fit.coefficients {
        print!("{name:<4}");
        for pc in &c.per_cycle {
            print!(
                "  {}{}: {:.4e} / {:.4e}",
                pc.cycle,
                if pc.used { "*" } else { "" },
                pc.in_phase,
                pc.out_of_phase
            );
        }
        println!();
    }
    print_notes(&fit.notes);
    Ok(())
}

/// Reads a `t, psi` record and fits it.
fn fit_record(path: &Path, unit: AngleUnit) -> anyhow::Result<free::DampedFit> {
    let table = Table::read(path)?;
    let t = table.require("t")?;
    let psi = to_radians(table.require("psi")?, unit);
    Ok(free::fit_free_oscillation(&table.source, t, &psi)?)
}

fn run_free(a: FreeArgs) -> anyhow::Result<()> {
    let unit: AngleUnit = a.angles.into();
    let flow = match (a.speed, a.density, a.area, a.span) {
        (Some(speed), Some(density), Some(area), Some(span)) => Some(TunnelFlow {
            speed,
            density,
            area,
            span,
        }),
        (None, None, None, None) => None,
        _ => bail!("--speed, --density, --area and --span go together (all four or none)"),
    };
    let wind_off = fit_record(&a.wind_off, unit)?;
    let wind_on = fit_record(&a.wind_on, unit)?;
    let pivot = match (&a.pivot2, a.pivot_offset, a.inertia2) {
        (Some(p), Some(offset), Some(inertia)) => Some(PivotShiftInput {
            wind_on: fit_record(p, unit)?,
            inertia,
            offset,
        }),
        (None, None, None) => None,
        _ => bail!("the pivot shift needs --pivot2, --pivot-offset and --inertia2 together"),
    };
    let r = free::analyse_rig(wind_off, wind_on, a.inertia, flow, pivot)?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
        return Ok(());
    }
    println!(
        "{:<10} {:>12} {:>14} {:>14} {:>12} {:>12} {:>11} {:>12}",
        "record",
        "f_d (Hz)",
        "omega_d rad/s",
        "omega_n rad/s",
        "zeta",
        "zeta (δ)",
        "A (deg)",
        "rms (deg)"
    );
    let row = |name: &str, f: &free::DampedFit| {
        println!(
            "{:<10} {:>12.6} {:>14.6} {:>14.6} {:>12.6e} {:>12} {:>11.4} {:>12.3e}",
            name,
            f.frequency_hz,
            f.damped_frequency_rad_s,
            f.natural_frequency_rad_s,
            f.damping_ratio,
            f.damping_ratio_log_decrement
                .map_or("-".to_string(), |z| format!("{z:.6e}")),
            f.amplitude,
            f.fit_rms
        );
    };
    row("wind-off", &r.wind_off);
    row("wind-on", &r.wind_on);
    if let Some(ps) = &r.pivot_shift {
        row("pivot 2", &ps.wind_on_pivot2);
    }
    println!();
    println!("frequency ratio f_on/f_off     {:.6}", r.frequency_ratio);
    println!(
        "rig stiffness k                {:.6e} N·m/rad",
        r.mechanical_stiffness_nm_per_rad
    );
    println!(
        "rig damping c                  {:.6e} N·m·s/rad",
        r.mechanical_damping_nms_per_rad
    );
    println!(
        "aerodynamic stiffness N_beta   {:.6e} N·m/rad",
        r.aerodynamic_stiffness_nm_per_rad
    );
    println!(
        "aerodynamic damping N_r        {:.6e} N·m·s/rad",
        r.aerodynamic_damping_nms_per_rad
    );
    if let (Some(cnb), Some(cnr)) = (r.cn_beta, r.cn_r) {
        println!("Cn_beta                        {cnb:.6e} /rad");
        println!("Cn_r                           {cnr:.6e} /rad of rb/2U");
    } else {
        println!("(give --speed, --density, --area and --span for Cn_beta and Cn_r)");
    }
    if let (Some(k), Some(def)) = (r.reduced_frequency, &r.reduced_frequency_length) {
        println!("reduced frequency              {k:.6} ({def})");
    }
    if let Some(ps) = &r.pivot_shift {
        println!(
            "pivot shift d = {} m: Cy_beta = {:.6e} /rad, Cy_r = {:.6e} /rad of rb/2U",
            ps.pivot_offset_m, ps.cy_beta, ps.cy_r
        );
    }
    Ok(())
}

fn run_static(a: StaticArgs) -> anyhow::Result<()> {
    let table = Table::read(&a.sweep)?;
    let dynamic = match (&a.dynamic_json, a.dynamic_cn_beta) {
        (Some(path), _) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading {}", path.display()))?;
            let v: serde_json::Value = serde_json::from_str(&text)
                .with_context(|| format!("{}: not valid JSON", path.display()))?;
            let x = v.get("Cn_beta").and_then(serde_json::Value::as_f64);
            match x {
                Some(x) => Some(x),
                None => bail!(
                    "{}: no numeric 'Cn_beta' (write it with `dynstab fit free --json` and the \
                     flow flags)",
                    path.display()
                ),
            }
        }
        (None, x) => x,
    };
    let angle = match a.angle {
        SweepAngleArg::Beta => SweepAngle::Beta,
        SweepAngleArg::Psi => SweepAngle::Psi,
    };
    let fit = static_sweep::fit_static(&table, angle, a.angles.into(), a.tolerance, dynamic)?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&fit)?);
        return Ok(());
    }
    let n = angle.name();
    println!(
        "static sweep in {n}: linear region = largest |{n}| with every residual ≤ {:.1} % of the \
         coefficient's range",
        100.0 * fit.tolerance
    );
    println!(
        "{:<4} {:>10} {:>7} {:>14} {:>11} {:>14} {:>12} {:>10} {:>16}",
        "",
        "limit deg",
        "points",
        "slope /deg",
        "std err",
        "slope /rad",
        "intercept",
        "R²",
        "large-amp /deg"
    );
    let opt = |v: Option<f64>, w: usize, p: usize| {
        v.map_or(format!("{:>w$}", "-"), |x| format!("{x:>w$.p$e}"))
    };
    for (name, c) in &fit.coefficients {
        println!(
            "{:<4} {:>10} {:>7} {} {} {} {} {:>10} {}",
            name,
            c.linear_limit_deg.map_or("-".into(), |l| format!("{l}")),
            c.points_in_linear_region,
            opt(c.slope_per_deg, 14, 5),
            opt(c.stderr_slope_per_deg, 11, 2),
            opt(c.slope_per_rad, 14, 5),
            opt(c.intercept, 12, 4),
            c.r_squared.map_or("-".into(), |r| format!("{r:.6}")),
            opt(c.large_amplitude_slope_per_deg, 16, 4)
        );
    }
    if let Some(s) = fit.static_cn_beta_per_rad {
        println!("static Cn_beta = {s:.6e} /rad");
    }
    if let (Some(d), Some(af)) = (fit.dynamic_cn_beta_per_rad, fit.amplification_factor) {
        println!("dynamic Cn_beta = {d:.6e} /rad, amplification factor AF = {af:.6}");
    }
    print_notes(&fit.notes);
    Ok(())
}

fn print_notes(notes: &[String]) {
    for n in notes {
        eprintln!("note: {n}");
    }
}
