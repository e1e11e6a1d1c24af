//! `dynstab export`: hand an aircraft to another program — JSBSim (aircraft, initial condition,
//! 3-2-1-1 script), AVL (geometry and mass files) or a state-space model (JSON, CSV, MATLAB/Octave).

use crate::output::outln;
use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};
use dynstab::commands::CommandOutput;
use dynstab::commands::export_avl::{self, ExportAvlRequest};
use dynstab::commands::export_jsbsim::{self, ExportJsbsimRequest};
use dynstab::commands::state_space::{self, StateSpaceRequest};

use crate::args::{paths, print_notes};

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
    #[command(flatten)]
    pub mass_options: crate::args::MassArgs,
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

impl JsbsimArgs {
    /// The library request of these flags.
    fn request(&self) -> ExportJsbsimRequest {
        ExportJsbsimRequest {
            aircraft: self.aircraft.request(),
            surface: self.surface.clone(),
            amplitude: self.amplitude,
            unit: self.unit,
            start: self.start,
            duration: self.duration,
            dt: self.dt,
        }
    }
}

impl AvlArgs {
    /// The library request of these flags.
    fn request(&self) -> ExportAvlRequest {
        ExportAvlRequest {
            geometry: self.geometry.clone(),
            mass_options: self.mass_options.request(),
            length_unit: self.length_unit,
            gravity: self.gravity,
        }
    }
}

impl StateSpaceArgs {
    /// The library request of these flags.
    fn request(&self) -> StateSpaceRequest {
        StateSpaceRequest {
            aircraft: self.aircraft.request(),
            format: self.format.clone(),
        }
    }
}

pub fn run(args: ExportArgs) -> anyhow::Result<()> {
    match args.target {
        ExportTarget::Jsbsim(a) => run_jsbsim(a),
        ExportTarget::Avl(a) => run_avl(a),
        ExportTarget::StateSpace(a) => run_state_space(a),
    }
}

fn run_jsbsim(args: JsbsimArgs) -> anyhow::Result<()> {
    let request = args.request();
    let outcome = export_jsbsim::run(&request)?;
    print_notes(&outcome.notes());
    for w in outcome.warnings() {
        crate::output::warning(w);
    }
    outcome.write(&args.output, &paths(&request.aircraft.files()))?;
    crate::output::emit(&outcome.text_written_to(&args.output))
}

fn run_avl(args: AvlArgs) -> anyhow::Result<()> {
    let request = args.request();
    request.check_mass_flags(args.mass.is_some())?;
    let outcome = export_avl::run(&request)?;
    if args.mass.is_some() && outcome.mass.is_none() {
        // No mass given: the error saying what the mass file needs.
        outcome.mass_text(&request)?;
    }
    // Both destinations are checked before either is written (and may not be one path).
    let inputs = [Path::new(&args.geometry)];
    outcome.write(&args.output, args.mass.as_deref(), &inputs)?;
    crate::output::emit(&outcome.text_written_to(&args.output, args.mass.as_deref()))
}

fn run_state_space(args: StateSpaceArgs) -> anyhow::Result<()> {
    let request = args.request();
    let outcome = state_space::run(&request)?;
    print_notes(&outcome.notes());
    match &args.output {
        Some(path) => {
            outcome.write(path, &paths(&request.aircraft.files()))?;
            outln!(
                "Exported the state-space models of {} to {}",
                outcome.loaded.aircraft.name,
                path.display()
            );
        }
        None => crate::output::emit(&outcome.text())?,
    }
    Ok(())
}
