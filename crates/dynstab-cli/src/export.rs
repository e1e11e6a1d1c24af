//! `dynstab export`: hand an aircraft to another program — JSBSim (aircraft, initial condition,
//! 3-2-1-1 script), AVL (geometry and mass files) or a state-space model (JSON, CSV, MATLAB/Octave).

use crate::output::outln;
use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::{Args, Subcommand};
use dynstab::aircraft::MassProperties;
use dynstab::io::avl;
use dynstab::io::csv_out;
use dynstab::io::jsbsim::{self, ScriptOptions, ScriptSurface};
use dynstab::io::state_space::{self, StateSpaceFormat};
use dynstab::linear::linearize;
use dynstab::trim::TrimTarget;

/// Arguments of `dynstab export`.
#[derive(Args)]
pub struct ExportArgs {
    #[command(subcommand)]
    target: ExportTarget,
}

#[derive(Subcommand)]
enum ExportTarget {
    /// A complete JSBSim model in English units (DIR/aircraft/NAME/NAME.xml, trim.xml and
    /// DIR/scripts/NAME-3211.xml); run it with `jsbsim --root=DIR scripts/NAME-3211.xml`.
    Jsbsim(JsbsimArgs),
    /// An AVL geometry file (and optionally a mass file) of a dynstab geometry (TOML, AVL or
    /// built-in name).
    Avl(AvlArgs),
    /// The longitudinal and lateral state-space models (A, B, C, D with names and units) about
    /// the level trim, as JSON, CSV or a MATLAB/Octave script.
    StateSpace(StateSpaceArgs),
}

/// Arguments of `dynstab export avl`.
#[derive(Args)]
struct AvlArgs {
    /// Geometry: dynstab TOML, AVL file or built-in name.
    geometry: String,
    /// Output .avl file.
    #[arg(short = 'o', long = "output")]
    output: PathBuf,
    /// Also write an AVL mass file (needs --mass-kg, --ixx, --iyy, --izz): one item at the
    /// geometry's reference point.
    #[arg(long, value_name = "FILE.mass")]
    mass: Option<PathBuf>,
    /// Mass, kg (for --mass).
    #[arg(long)]
    mass_kg: Option<f64>,
    /// Roll inertia Ixx about the CG, kg·m² (for --mass).
    #[arg(long)]
    ixx: Option<f64>,
    /// Pitch inertia Iyy, kg·m² (for --mass).
    #[arg(long)]
    iyy: Option<f64>,
    /// Yaw inertia Izz, kg·m² (for --mass).
    #[arg(long)]
    izz: Option<f64>,
    /// Product of inertia Ixz = ∫xz dm, kg·m² (for --mass).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    ixz: f64,
    /// Metres per geometry length unit, written as the mass file's Lunit.
    #[arg(long, default_value_t = 1.0)]
    length_unit: f64,
    /// Gravity written to the mass file, m/s².
    #[arg(long, default_value_t = 9.80665)]
    gravity: f64,
}

/// Arguments of `dynstab export state-space`.
#[derive(Args)]
struct StateSpaceArgs {
    #[command(flatten)]
    aircraft: crate::args::AircraftArgs,
    /// json, csv or m (MATLAB/Octave script).
    #[arg(long, default_value = "json")]
    format: String,
    /// Output file (default: standard output).
    #[arg(short = 'o', long = "output")]
    output: Option<PathBuf>,
}

/// Arguments of `dynstab export jsbsim`.
#[derive(Args)]
struct JsbsimArgs {
    #[command(flatten)]
    aircraft: crate::args::AircraftArgs,
    /// Output folder (a JSBSim root; created if absent).
    #[arg(short = 'o', long = "output")]
    output: PathBuf,
    /// Surface the script's 3-2-1-1 moves: elevator, aileron or rudder.
    #[arg(long, default_value = "elevator")]
    surface: String,
    /// 3-2-1-1 amplitude, degrees (dynstab's sign convention).
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    amplitude: f64,
    /// 3-2-1-1 unit time, s.
    #[arg(long, default_value_t = 1.0)]
    unit: f64,
    /// 3-2-1-1 start time, s.
    #[arg(long, default_value_t = 1.0)]
    start: f64,
    /// End of the script's run, s.
    #[arg(long, default_value_t = 20.0)]
    duration: f64,
    /// JSBSim time step, s.
    #[arg(long, default_value_t = 0.0025)]
    dt: f64,
}

pub fn run(args: ExportArgs) -> anyhow::Result<()> {
    match args.target {
        ExportTarget::Jsbsim(a) => run_jsbsim(a),
        ExportTarget::Avl(a) => run_avl(a),
        ExportTarget::StateSpace(a) => run_state_space(a),
    }
}

fn run_jsbsim(args: JsbsimArgs) -> anyhow::Result<()> {
    let loaded = args.aircraft.request().load()?;
    crate::args::print_notes(&loaded.notes);
    let aircraft = loaded.aircraft;
    let script = ScriptOptions {
        surface: ScriptSurface::parse(&args.surface)?,
        amplitude: args.amplitude.to_radians(),
        unit: args.unit,
        start: args.start,
        duration: args.duration,
        dt: args.dt,
    };
    let model = jsbsim::export(&aircraft, &script)
        .with_context(|| format!("exporting {} to JSBSim", aircraft.name))?;
    let written = model.write(
        &args.output,
        &crate::args::paths(&args.aircraft.request().files()),
    )?;
    outln!(
        "Exported {} to JSBSim (English units) in {}:",
        aircraft.name,
        args.output.display()
    );
    for path in &written {
        outln!("  {}", path.display());
    }
    let t = &model.trim;
    outln!(
        "  trim: V {:.4} m/s, alpha {:.4} deg, elevator {:.4} deg, thrust {:.1} N",
        t.speed,
        t.alpha.to_degrees(),
        t.elevator.to_degrees(),
        t.thrust
    );
    outln!(
        "  run: jsbsim --root={} scripts/{}-3211.xml",
        args.output.display(),
        model.name
    );
    Ok(())
}

fn run_avl(args: AvlArgs) -> anyhow::Result<()> {
    let geometry = dynstab::io::load_geometry(&args.geometry)?;
    let text =
        avl::avl_text(&geometry).with_context(|| format!("exporting {} to AVL", args.geometry))?;
    let inputs = [Path::new(&args.geometry)];
    if let Some(mass_path) = &args.mass {
        let (Some(mass), Some(ixx), Some(iyy), Some(izz)) =
            (args.mass_kg, args.ixx, args.iyy, args.izz)
        else {
            anyhow::bail!("--mass needs --mass-kg, --ixx, --iyy and --izz");
        };
        let props = MassProperties {
            mass,
            Ixx: ixx,
            Iyy: iyy,
            Izz: izz,
            Ixz: args.ixz,
            xcg: None,
        };
        let mass_text = avl::mass_text(
            &props,
            geometry.reference.point,
            args.length_unit,
            args.gravity,
        )?;
        csv_out::write_text(&args.output, &inputs, &text)?;
        csv_out::write_text(mass_path, &inputs, &mass_text)?;
        outln!(
            "Exported {} to AVL: {} and {}",
            geometry.name,
            args.output.display(),
            mass_path.display()
        );
    } else {
        csv_out::write_text(&args.output, &inputs, &text)?;
        outln!(
            "Exported {} to AVL: {}",
            geometry.name,
            args.output.display()
        );
    }
    Ok(())
}

fn run_state_space(args: StateSpaceArgs) -> anyhow::Result<()> {
    let format = StateSpaceFormat::parse(&args.format)?;
    let loaded = args.aircraft.request().load()?;
    crate::args::print_notes(&loaded.notes);
    let aircraft = loaded.aircraft;
    let lin = linearize(&aircraft, &TrimTarget::level(&aircraft))
        .with_context(|| format!("linearizing {}", aircraft.name))?;
    let doc = state_space::state_space_export(&aircraft, &lin);
    let text = state_space::render(&doc, format)?;
    match &args.output {
        Some(path) => {
            csv_out::write_text(
                path,
                &crate::args::paths(&args.aircraft.request().files()),
                &text,
            )?;
            outln!(
                "Exported the state-space models of {} to {}",
                aircraft.name,
                path.display()
            );
        }
        None => crate::output::emit(&text)?,
    }
    Ok(())
}
