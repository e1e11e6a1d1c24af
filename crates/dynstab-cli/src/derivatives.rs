//! `dynstab derivatives`: stability and control derivatives of a geometry by the vortex lattice.

use std::path::{Path, PathBuf};

use dynstab::commands::CommandOutput;
use dynstab::commands::derivatives::{self, DerivativesRequest, ErrorEstimateChoice};
use dynstab::io::csv_out;

use crate::args::{LimitsArgs, VortexCoreArg, paths};
use crate::output::{emit, print_json_sorted};

/// Arguments of `dynstab derivatives`.
#[derive(clap::Args)]
pub struct DerivativesArgs {
    /// Geometry: an AVL `.avl` file, a dynstab geometry `.toml`, or a built-in name
    /// (uav, uav-vtail35, uav-vtail47, uav-vtail55, transport).
    pub geometry: String,
    /// Angle of attack, degrees.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub alpha: f64,
    /// Sideslip, degrees (positive: wind from the right).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub beta: f64,
    /// Mach number for Prandtl–Glauert (default: the geometry file's).
    #[arg(long)]
    pub mach: Option<f64>,
    /// Print JSON instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Worker threads of the lattice: influence matrix, LU and forces (0: every core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Vortex kernel: `auto` (AVL's default core for an AVL geometry, .avl or built-in;
    /// singular for a geometry TOML), `off` (singular Biot–Savart), `avl` (AVL's default
    /// finite core, Leishman R⁴, VRCOREC 0, VRCOREW 2) or `avl-off` (AVL with its core "off",
    /// VRCOREC = VRCOREW = 0, which keeps a 10⁻⁴-width core within each component);
    /// docs/vlm.md.
    #[arg(long, value_enum, default_value = "auto")]
    pub vortex_core: VortexCoreArg,
    #[command(flatten)]
    limits: LimitsArgs,
    /// Write the spanwise loading to this CSV file.
    #[arg(long)]
    pub loading: Option<PathBuf>,
    /// Draw the spanwise loading (per surface c·cn/c_ref beside the elliptic loading of the
    /// same lift and span, and the strip cl; AVL's Trefftz plot) to this SVG or PNG file.
    #[arg(long, value_name = "loading.svg|.png")]
    pub plot: Option<PathBuf>,
    /// Write an aircraft TOML file with the body-axis derivatives as its [aero] table.
    #[arg(long, value_name = "AIRCRAFT.toml")]
    pub write_aero: Option<PathBuf>,
    /// AVL `.mass` file: mass, inertia and CG (the CG becomes the moment reference).
    #[arg(long, value_name = "FILE.mass")]
    pub mass: Option<PathBuf>,
    #[command(flatten)]
    pub mass_options: crate::args::MassArgs,
    /// Reference speed for the aircraft file, m/s.
    #[arg(long, value_name = "M_S")]
    pub speed: Option<f64>,
    /// Reference altitude for the aircraft file, m.
    #[arg(long, default_value_t = 0.0)]
    pub altitude: f64,
    /// Metres per geometry length unit when no mass file gives it (AVL files have no unit).
    #[arg(long)]
    pub length_unit: Option<f64>,
    /// AVL run file (`.run`): solve its case as AVL's OPER does (constraints such as
    /// `alpha -> CL = 0.5`, `elevator -> Cm pitchmom = 0`; the case's Mach, CG and CDo).
    #[arg(long, value_name = "FILE.run", conflicts_with_all = ["alpha", "beta", "mach", "mass", "write_aero"])]
    pub run: Option<PathBuf>,
    /// The run case number of `--run` (default: the file's first case).
    #[arg(long, requires = "run")]
    pub case: Option<usize>,
    /// Estimate each derivative's discretisation error by solving the same state with the
    /// chordwise and spanwise vortex counts halved, and halved again (Richardson; docs/vlm.md,
    /// "Discretisation error"): `on` prints ± next to each derivative and writes the estimate
    /// into --write-aero's [aero.uncertainty]; `off` solves the given lattice only.
    #[arg(long, value_enum, default_value = "on", value_name = "on|off")]
    pub error_estimate: ErrorEstimateArg,
}

/// The `--error-estimate` choices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ErrorEstimateArg {
    /// Estimate the discretisation error (default).
    On,
    /// The given lattice only.
    Off,
}

impl From<ErrorEstimateArg> for ErrorEstimateChoice {
    fn from(c: ErrorEstimateArg) -> Self {
        match c {
            ErrorEstimateArg::On => ErrorEstimateChoice::On,
            ErrorEstimateArg::Off => ErrorEstimateChoice::Off,
        }
    }
}

impl DerivativesArgs {
    /// The library request of these flags.
    pub fn request(&self) -> DerivativesRequest {
        DerivativesRequest {
            geometry: self.geometry.clone(),
            alpha: self.alpha,
            beta: self.beta,
            mach: self.mach,
            threads: self.threads,
            vortex_core: self.vortex_core.into(),
            limits: self.limits.request(),
            mass: self.mass.clone(),
            mass_options: self.mass_options.request(),
            speed: self.speed,
            altitude: self.altitude,
            length_unit: self.length_unit,
            run: self.run.clone(),
            case: self.case,
            error_estimate: self.error_estimate.into(),
        }
    }
}

pub fn run(args: DerivativesArgs) -> anyhow::Result<()> {
    let request = args.request();
    let files = request.files();
    let inputs = paths(&files);
    // Every destination is checked first, so no file is written if one of them is bad.
    let outputs: Vec<&Path> = [&args.loading, &args.plot, &args.write_aero]
        .into_iter()
        .flatten()
        .map(PathBuf::as_path)
        .collect();
    csv_out::check_destinations(&outputs, &[], &inputs)?;
    let spinner = crate::progress::spinner(&format!("vortex lattice of {}", args.geometry));
    let outcome = derivatives::run(&request);
    spinner.finish_and_clear();
    let outcome = outcome?;
    // Again after the run, which has read every file its inputs name (AFILE, BFIL: the
    // protected inputs of dynstab::files::protecting_inputs), before the first output.
    csv_out::check_destinations(&outputs, &[], &inputs)?;
    if args.json {
        print_json_sorted(&outcome.json()?)?;
    } else {
        emit(&outcome.text())?;
        for w in outcome.warnings() {
            crate::output::warning(w);
        }
    }
    if let Some(path) = &args.loading {
        csv_out::write_text(path, &inputs, &outcome.span_loading_csv()?)?;
    }
    if let Some(path) = &args.plot {
        write_plot(&outcome, path, &inputs)?;
    }
    if let Some(path) = &args.write_aero {
        csv_out::write_text(path, &inputs, &outcome.aircraft_toml(&request)?)?;
        crate::output::diagnostic(format_args!("wrote {}", path.display()));
    }
    Ok(())
}

fn write_plot(
    outcome: &derivatives::DerivativesOutcome,
    path: &Path,
    inputs: &[&Path],
) -> anyhow::Result<()> {
    outcome.loading_figure()?.save_unless_input(path, inputs)?;
    crate::output::diagnostic(format_args!("wrote {}", path.display()));
    Ok(())
}
