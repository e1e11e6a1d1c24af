//! `dynstab oscillate`: forced oscillation of a geometry in the unsteady vortex lattice, fitted
//! like `dynstab fit forced` (docs/uvlm.md).

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use dynstab::aero::uvlm::{MotionAxis, WakeModel};
use dynstab::estimate::forced::CycleSelection;
use dynstab::estimate::oscillation::Frequency;
use dynstab::estimate::oscillation::{ForcedOscillation, OscillationSpec};
use dynstab::geometry::{Geometry, Lattice};
use dynstab::io::{csv_out, history_csv};
use dynstab::table::Table;
use rayon::prelude::*;

use crate::output::{outln, print_json};

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum AxisArg {
    Pitch,
    Roll,
    Yaw,
    Plunge,
    Lateral,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum WakeArg {
    Prescribed,
    Free,
}

/// Arguments of `dynstab oscillate`.
#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub struct OscillateArgs {
    /// Geometry: an AVL `.avl` file, a dynstab geometry `.toml`, or a built-in name.
    geometry: String,
    /// Motion: rotation about body y/x/z (pitch/roll/yaw) after the mean pitch α0, or
    /// translation along the flight-path Z (plunge, down) or Y (lateral, right).
    #[arg(long, value_enum, required_unless_present = "write_aero")]
    axis: Option<AxisArg>,
    /// Amplitude: degrees for pitch/roll/yaw, metres for plunge/lateral.
    #[arg(long)]
    amplitude: Option<f64>,
    /// Frequency f, Hz; a comma list runs a sweep in parallel.
    #[arg(long, value_name = "HZ[,HZ...]", conflicts_with = "reduced_frequency")]
    frequency: Option<String>,
    /// Reduced frequency k = ωc/2V (pitch, plunge) or ωb/2V (roll, yaw, lateral); a comma list
    /// runs a sweep in parallel.
    #[arg(long, value_name = "K[,K...]")]
    reduced_frequency: Option<String>,
    /// Mean angle of attack α0, deg.
    #[arg(long, value_name = "DEG", default_value_t = 0.0)]
    alpha0: f64,
    /// Flight speed V, m/s (needed with --frequency; default 1 with --reduced-frequency: the
    /// coefficients depend on k only).
    #[arg(long, value_name = "M_PER_S")]
    speed: Option<f64>,
    /// Pivot of the rotations, body axes, geometry units (default: the moment reference point).
    #[arg(long, value_name = "X,Y,Z")]
    pivot: Option<String>,
    /// Cycles to run (the last is fitted).
    #[arg(long, default_value_t = 4)]
    cycles: usize,
    /// Time steps per cycle (default: from --courant).
    #[arg(long)]
    steps_per_cycle: Option<usize>,
    /// Convective Courant number V∆t/∆x (∆x the mean chordwise panel length) setting the steps
    /// per cycle when --steps-per-cycle is not given (24 to 2,000 steps).
    #[arg(long, default_value_t = 1.0)]
    courant: f64,
    /// Wake model.
    #[arg(long, value_enum, default_value = "prescribed")]
    wake: WakeArg,
    /// Wake length kept before its steady horseshoe tail, reference chords.
    #[arg(long, value_name = "CHORDS", default_value_t = 20.0)]
    wake_length: f64,
    /// Free-wake vortex core radius, reference chords.
    #[arg(long, value_name = "CHORDS", default_value_t = 0.02)]
    core_radius: f64,
    /// Complete cycles to fit: `last`, a number N (the last N) or `all`.
    #[arg(long, default_value = "last")]
    fit_cycles: String,
    /// Skip the convergence run at half the steps per cycle.
    #[arg(long)]
    no_coarse_check: bool,
    /// Keep every prescribed-wake row's influence on its own instead of grouping the far rows
    /// into polynomial blocks (several times slower; the grouping changes the derivatives by
    /// about 1e-7 of their size).
    #[arg(long)]
    exact_wake: bool,
    /// A CSV time series of the motion instead of a sine: `t` (s) and `theta`/`phi`/`psi`
    /// (deg) or `z`/`y` (m) for the axis; the time step is its sampling step.
    #[arg(long, value_name = "CSV")]
    motion_file: Option<PathBuf>,
    /// Write the coefficient history (the `fit forced` record format); a sweep adds `-N`.
    #[arg(short = 'o', long = "output", value_name = "history.csv")]
    output: Option<PathBuf>,
    /// Write hysteresis loops (.svg or .png); a sweep adds `-N`.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Threads for the LU factorisation (0: all).
    #[arg(long, default_value_t = 1)]
    threads: usize,
    /// Print JSON (the `fit forced --json` document plus the motion, solver and convergence).
    #[arg(long)]
    json: bool,
    /// Write an aircraft file whose [aero] table has the unsteady derivatives at the one
    /// --reduced-frequency K (α, q, α̇ from pitch and plunge; β, p, r, β̇ from roll, yaw and
    /// lateral translation at --alpha0; docs/uvlm.md), the rest from --base-aircraft.
    #[arg(long, value_name = "FILE.toml", requires = "base_aircraft")]
    write_aero: Option<PathBuf>,
    /// The aircraft (file or built-in) whose mass, flight condition, CL0, Cm0, drag and control
    /// derivatives --write-aero keeps, e.g. one written by `dynstab derivatives --write-aero`
    /// for the same geometry (its CG at the geometry's moment reference point).
    #[arg(long, value_name = "AIRCRAFT")]
    base_aircraft: Option<String>,
}

fn parse_list(s: &str, flag: &str) -> anyhow::Result<Vec<f64>> {
    s.split(',')
        .map(|x| {
            let v: f64 = x
                .trim()
                .parse()
                .with_context(|| format!("{flag}: '{x}' is not a number"))?;
            if !(v.is_finite() && v > 0.0) {
                bail!("{flag}: every value must be a positive number, got {v}");
            }
            Ok(v)
        })
        .collect()
}

fn axis_of(a: AxisArg) -> MotionAxis {
    match a {
        AxisArg::Pitch => MotionAxis::Pitch,
        AxisArg::Roll => MotionAxis::Roll,
        AxisArg::Yaw => MotionAxis::Yaw,
        AxisArg::Plunge => MotionAxis::Plunge,
        AxisArg::Lateral => MotionAxis::Lateral,
    }
}

/// The motion series of `--motion-file`: t and the axis' column, converted to rad or m.
fn motion_series(path: &Path, axis: MotionAxis) -> anyhow::Result<(Vec<f64>, Vec<f64>)> {
    let table = Table::read(path)?;
    let t = table.require_increasing("t")?.to_vec();
    let (name, scale) = match axis {
        MotionAxis::Pitch => ("theta", 1f64.to_radians()),
        MotionAxis::Roll => ("phi", 1f64.to_radians()),
        MotionAxis::Yaw => ("psi", 1f64.to_radians()),
        MotionAxis::Plunge => ("z", 1.0),
        MotionAxis::Lateral => ("y", 1.0),
    };
    let v = table.require(name)?.iter().map(|x| x * scale).collect();
    Ok((t, v))
}

fn numbered(path: &Path, i: usize, count: usize) -> PathBuf {
    if count == 1 {
        return path.to_path_buf();
    }
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("out");
    let name = match path.extension().and_then(|e| e.to_str()) {
        Some(ext) => format!("{stem}-{}.{ext}", i + 1),
        None => format!("{stem}-{}", i + 1),
    };
    path.with_file_name(name)
}

pub fn run(a: OscillateArgs) -> anyhow::Result<()> {
    let geometry = Geometry::load(&a.geometry)?;
    if a.write_aero.is_some() {
        return write_aero(&a, &geometry);
    }
    // Invariant: clap requires --axis unless --write-aero is given.
    let axis = axis_of(a.axis.expect("--axis is required without --write-aero"));
    let series = match &a.motion_file {
        Some(p) => Some(motion_series(p, axis)?),
        None => None,
    };
    let frequencies: Vec<Frequency> = match (&a.frequency, &a.reduced_frequency, &series) {
        (Some(f), None, _) => parse_list(f, "--frequency")?
            .into_iter()
            .map(Frequency::Hz)
            .collect(),
        (None, Some(k), _) => parse_list(k, "--reduced-frequency")?
            .into_iter()
            .map(Frequency::Reduced)
            .collect(),
        (None, None, Some(_)) => vec![Frequency::Hz(1.0)],
        (None, None, None) => bail!("give --frequency HZ or --reduced-frequency K"),
        (Some(_), Some(_), _) => bail!("give either --frequency or --reduced-frequency"),
    };
    let speed = match (a.speed, &a.frequency) {
        (Some(v), _) => dynstab::error::require_positive("--speed", v)?,
        (None, Some(_)) => bail!("--frequency (Hz) needs the flight speed --speed (m/s)"),
        (None, None) if series.is_some() => bail!("--motion-file needs --speed (m/s)"),
        (None, None) => 1.0,
    };
    let amplitude = match (a.amplitude, &series) {
        (Some(v), _) => {
            let v = dynstab::error::require_positive("--amplitude", v)?;
            if axis.is_translation() {
                v
            } else {
                v.to_radians()
            }
        }
        (None, Some(_)) => 1.0,
        (None, None) => bail!(
            "give --amplitude ({})",
            if axis.is_translation() { "m" } else { "deg" }
        ),
    };
    let pivot = match &a.pivot {
        Some(s) => {
            let v = s
                .split(',')
                .map(|x| x.trim().parse::<f64>())
                .collect::<Result<Vec<f64>, _>>()
                .with_context(|| format!("--pivot: '{s}' is not X,Y,Z"))?;
            if v.len() != 3 || v.iter().any(|x| !x.is_finite()) {
                bail!("--pivot needs three finite numbers X,Y,Z, got '{s}'");
            }
            Some([v[0], v[1], v[2]])
        }
        None => None,
    };
    let wake = match a.wake {
        WakeArg::Prescribed => WakeModel::Prescribed,
        WakeArg::Free => WakeModel::Free {
            core_radius: dynstab::error::require_positive("--core-radius", a.core_radius)?
                * geometry.reference.chord,
        },
    };
    let lattice = Lattice::build(&geometry)?;
    let specs: Vec<OscillationSpec> = frequencies
        .iter()
        .map(|&frequency| {
            let mut s = OscillationSpec::new(axis, amplitude, frequency);
            s.alpha0 = dynstab::error::require_finite("--alpha0", a.alpha0)?.to_radians();
            s.speed = speed;
            s.pivot = pivot;
            s.cycles = a.cycles;
            s.wake = wake;
            s.wake_length_chords = a.wake_length;
            s.fit_cycles = a.fit_cycles.parse::<CycleSelection>()?;
            s.coarse_check = !a.no_coarse_check;
            s.exact_wake = a.exact_wake;
            s.series = series.clone();
            s.threads = a.threads;
            s.steps_per_cycle = match a.steps_per_cycle {
                Some(n) => n,
                None if s.series.is_some() => 0,
                None => s.steps_for_courant(&lattice, &geometry.reference, a.courant)?,
            };
            Ok(s)
        })
        .collect::<anyhow::Result<_>>()?;
    let runs = run_all(&lattice, &geometry, &specs)?;
    write_files(&a, &runs)?;
    if a.json {
        if runs.len() == 1 {
            return print_json(&runs[0]);
        }
        return print_json(&runs);
    }
    for r in &runs {
        print_run(&geometry.name, r)?;
    }
    Ok(())
}

/// Runs every spec, in parallel for a sweep, with a progress bar on a terminal
/// (`progress::bar`: hidden when stdout or stderr is not a terminal).
fn run_all(
    lattice: &Lattice,
    geometry: &Geometry,
    specs: &[OscillationSpec],
) -> anyhow::Result<Vec<ForcedOscillation>> {
    let bar = (specs.len() > 1)
        .then(|| crate::progress::bar(specs.len() as u64, &format!("{} frequencies", specs.len())));
    let results: Vec<dynstab::Result<ForcedOscillation>> = specs
        .par_iter()
        .map(|s| {
            let mut r = ForcedOscillation::run_lattice(lattice, &geometry.reference, s);
            if let (Ok(run), true) = (&mut r, geometry.mach > 0.0) {
                run.fit.notes.push(format!(
                    "the geometry's Mach {} is not applied: the unsteady lattice is incompressible",
                    geometry.mach
                ));
            }
            if let Some(b) = &bar {
                b.inc(1);
            }
            r
        })
        .collect();
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    results
        .into_iter()
        .collect::<dynstab::Result<Vec<_>>>()
        .map_err(Into::into)
}

fn write_files(a: &OscillateArgs, runs: &[ForcedOscillation]) -> anyhow::Result<()> {
    let mut inputs = vec![Path::new(&a.geometry)];
    inputs.extend(a.motion_file.as_deref());
    for (i, r) in runs.iter().enumerate() {
        if let Some(p) = &a.output {
            let path = numbered(p, i, runs.len());
            let comments = vec![
                format!(
                    "dynstab oscillate {} --axis {}: unsteady vortex lattice, {} wake",
                    a.geometry,
                    r.motion_axis.name(),
                    r.solver.wake
                ),
                format!(
                    "f = {} Hz, {}, alpha0 = {} deg, V = {} m/s; t in s, angle column in deg, CL CD in the flight-path frame, CY Cl Cm Cn body axes",
                    r.fit.frequency_hz,
                    r.reduced_frequency_definition,
                    r.mean_alpha_deg,
                    r.speed_m_s
                ),
            ];
            csv_out::write_text(&path, &inputs, &history_csv::table_csv(&r.table, &comments))?;
        }
        if let Some(p) = &a.plot {
            let path = numbered(p, i, runs.len());
            dynstab::report::figures::hysteresis_loops(&r.record()?, &r.fit)
                .save_unless_input(&path, &inputs)
                .with_context(|| format!("writing {}", path.display()))?;
        }
    }
    Ok(())
}

fn print_run(name: &str, r: &ForcedOscillation) -> anyhow::Result<()> {
    let f = &r.fit;
    outln!(
        "{name}: forced {} oscillation, unsteady vortex lattice ({} wake), {} panels",
        r.motion_axis.name(),
        r.solver.wake,
        r.solver.panels
    );
    outln!(
        "f = {:.6} Hz, k = {:.6} ({}), amplitude {} {}, alpha0 = {} deg, V = {} m/s",
        f.frequency_hz,
        f.reduced_frequency.unwrap_or(f64::NAN),
        r.reduced_frequency_definition,
        if r.motion_amplitude_unit == "rad" {
            r.motion_amplitude.to_degrees()
        } else {
            r.motion_amplitude
        },
        if r.motion_amplitude_unit == "rad" {
            "deg"
        } else {
            "m"
        },
        r.mean_alpha_deg,
        r.speed_m_s
    );
    outln!(
        "{} steps ({} per cycle, dt = {:.4e} s, Courant {:.2}), {} wake rows ({} influence columns each); setup {:.3} s, stepping {:.3} s",
        r.solver.steps,
        r.solver.steps_per_cycle,
        r.solver.dt_s,
        r.solver.courant,
        r.solver.wake_rows,
        r.solver.wake_columns,
        r.solver.setup_s,
        r.solver.stepping_s
    );
    outln!(
        "units: in-phase {}, out-of-phase {}",
        f.units.in_phase,
        f.units.out_of_phase
    );
    outln!();
    outln!(
        "{:<34} {:>13} {:>13} {:>12} {:>12}",
        "derivative",
        "value",
        "Fourier",
        "last cycle Δ",
        "coarser Δ"
    );
    for (c, fit) in &f.coefficients {
        let last = r.convergence.last_cycle.get(c);
        let coarse = r.convergence.coarser_step.get(c);
        let pct = |x: Option<f64>| x.map_or("—".to_string(), |v| format!("{:.2}%", 100.0 * v));
        outln!(
            "{:<34} {:>13.6e} {:>13.6e} {:>12} {:>12}",
            fit.in_phase_name,
            fit.in_phase,
            fit.fourier_in_phase,
            pct(last.map(|l| l.in_phase_relative)),
            pct(coarse.map(|l| l.in_phase_relative))
        );
        outln!(
            "{:<34} {:>13.6e} {:>13.6e} {:>12} {:>12}",
            fit.out_of_phase_name,
            fit.out_of_phase,
            fit.fourier_out_of_phase,
            pct(last.map(|l| l.out_of_phase_relative)),
            pct(coarse.map(|l| l.out_of_phase_relative))
        );
        for (name, d) in &fit.derived {
            outln!("{:<34} {:>13.6e}   (from alpha0)", name, d.value);
        }
    }
    if let Some(n) = r.convergence.coarse_steps_per_cycle {
        outln!("coarser Δ: relative change against a run with {n} steps per cycle");
    }
    for n in &f.notes {
        eprintln!("note: {n}");
    }
    outln!();
    Ok(())
}

/// `--write-aero`: the five motions at one reduced frequency, split into the aircraft model's
/// derivatives, written into a copy of the base aircraft.
fn write_aero(a: &OscillateArgs, geometry: &Geometry) -> anyhow::Result<()> {
    // Invariant: clap makes --write-aero require --base-aircraft.
    let (path, base) = (
        a.write_aero.as_ref().expect("checked by the caller"),
        a.base_aircraft
            .as_deref()
            .expect("clap: requires base_aircraft"),
    );
    let ks = match (&a.reduced_frequency, &a.frequency) {
        (Some(k), None) => parse_list(k, "--reduced-frequency")?,
        _ => bail!("--write-aero needs one --reduced-frequency K (not --frequency)"),
    };
    if ks.len() != 1 {
        bail!("--write-aero takes one reduced frequency, got {}", ks.len());
    }
    if a.motion_file.is_some() || a.output.is_some() || a.plot.is_some() {
        bail!("--write-aero runs its own five motions: drop --motion-file, -o and --plot");
    }
    let mut aircraft = dynstab::aircraft::Aircraft::load_named_or_file(base)
        .with_context(|| format!("--base-aircraft '{base}'"))?;
    let Some(model) = aircraft.aero.linear_mut() else {
        bail!("--base-aircraft '{base}' has no linear [aero] derivative table to write into");
    };
    let lattice = Lattice::build(geometry)?;
    let mut template = OscillationSpec::new(MotionAxis::Pitch, 1.0, Frequency::Reduced(ks[0]));
    template.alpha0 = dynstab::error::require_finite("--alpha0", a.alpha0)?.to_radians();
    template.speed = a.speed.unwrap_or(1.0);
    template.cycles = a.cycles;
    template.wake_length_chords = a.wake_length;
    template.fit_cycles = a.fit_cycles.parse::<CycleSelection>()?;
    template.threads = a.threads;
    template.exact_wake = a.exact_wake;
    template.steps_per_cycle = a.steps_per_cycle.unwrap_or(0);
    if a.wake == WakeArg::Free {
        template.wake = WakeModel::Free {
            core_radius: dynstab::error::require_positive("--core-radius", a.core_radius)?
                * geometry.reference.chord,
        };
    }
    let split = dynstab::estimate::oscillation::UnsteadyDerivatives::run(
        &lattice,
        &geometry.reference,
        &template,
        ks[0],
    )?;
    split.apply(model);
    aircraft.validate()?;
    let header = format!(
        "# Written by `dynstab oscillate {} --write-aero`: [aero] alpha, q, alphadot, beta, p, r and betadot \
         derivatives from forced oscillations of the unsteady vortex lattice at k = {} (omega*c/2V for pitch/plunge, \
         omega*b/2V for roll/yaw/lateral), alpha0 = {} deg; the rest from '{base}'.\n\
         # Per rad; rates per rad of qc/2V, pb/2V, rb/2V, alphadot*c/2V, betadot*b/2V; body-axis moments.\n",
        a.geometry, ks[0], a.alpha0
    );
    let inputs = [Path::new(&a.geometry), Path::new(base)];
    csv_out::write_text(
        path,
        &inputs,
        &format!("{header}{}", aircraft.to_toml_string()?),
    )?;
    if a.json {
        return print_json(&split);
    }
    outln!(
        "{}: unsteady derivatives at k = {}, alpha0 = {} deg (per rad; rates per nondimensional rate)",
        geometry.name,
        ks[0],
        a.alpha0
    );
    for (name, v) in &split.derivatives {
        outln!("{name:<14} {v:>13.6e}");
    }
    for n in &split.notes {
        eprintln!("note: {n}");
    }
    outln!("wrote {}", path.display());
    Ok(())
}
