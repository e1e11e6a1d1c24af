//! Flag groups shared by several commands, each turned into its part of a library request
//! (`dynstab::commands`): the aircraft and its condition, and the resource caps.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use dynstab::commands::input::{AircraftInput, VortexCoreChoice};
use dynstab::commands::{LimitsRequest, MassOptions, Switch};

/// On or off.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SwitchArg {
    On,
    Off,
}

impl From<SwitchArg> for Switch {
    fn from(s: SwitchArg) -> Self {
        match s {
            SwitchArg::On => Switch::On,
            SwitchArg::Off => Switch::Off,
        }
    }
}

/// The `--vortex-core` choices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum VortexCoreArg {
    /// By the geometry's format: AVL's default core for an AVL geometry (.avl or built-in),
    /// singular for a geometry TOML.
    Auto,
    /// Singular Biot–Savart (no core).
    Off,
    /// AVL's default finite core (Leishman R⁴, VRCOREC 0, VRCOREW 2).
    Avl,
    /// AVL's kernel with VRCOREC = VRCOREW = 0 (a 10⁻⁴-width core within each component).
    AvlOff,
}

impl From<VortexCoreArg> for VortexCoreChoice {
    fn from(c: VortexCoreArg) -> Self {
        match c {
            VortexCoreArg::Auto => VortexCoreChoice::Auto,
            VortexCoreArg::Off => VortexCoreChoice::Off,
            VortexCoreArg::Avl => VortexCoreChoice::Avl,
            VortexCoreArg::AvlOff => VortexCoreChoice::AvlOff,
        }
    }
}

/// The aircraft of a command that flies one, and its condition.
#[derive(Args, Debug, Clone)]
pub struct AircraftArgs {
    /// Aircraft: a built-in name (dynstab list), an aircraft TOML file, or with --mass a
    /// geometry (AVL .avl, geometry TOML or built-in geometry).
    pub aircraft: String,
    /// AVL mass file: the aircraft argument is then a geometry flown with this mass, its
    /// derivatives computed by the vortex lattice at the trimmed state (alpha for the weight,
    /// elevator for Cm = 0 about the file's CG).
    #[arg(long, value_name = "FILE.mass")]
    pub mass: Option<PathBuf>,
    /// True airspeed, m/s: of a geometry's reference flight (or --cl), or the new reference
    /// speed of an aircraft file (default: the file's condition).
    #[arg(long, value_name = "M_S")]
    pub speed: Option<f64>,
    /// Geometric altitude, m: of a geometry's reference flight (default 0), or the new
    /// reference altitude of an aircraft file (default: the file's condition).
    #[arg(long, value_name = "M")]
    pub altitude: Option<f64>,
    /// Lift coefficient of a geometry's level reference flight (instead of --speed).
    #[arg(long, value_name = "CL")]
    pub cl: Option<f64>,
    /// Air density, kg/m³ (default: a geometry's mass-file rho, else ISA at the altitude; an
    /// aircraft file's condition).
    #[arg(long, value_name = "KG_M3")]
    pub density: Option<f64>,
    /// CG position as a fraction of the reference chord aft of its leading edge (default: the
    /// file's `[mass] xcg`, else its moment reference point). Aerodynamic moments are
    /// transferred from the file's `[reference] moment_reference` to this CG; mass and inertia
    /// stay as given.
    #[arg(long, value_name = "FRACTION")]
    pub xcg: Option<f64>,
    /// Apparent (added) mass and inertia of a geometry's lifting surfaces, as AVL's eigenmode
    /// analysis takes it.
    #[arg(long, value_enum, default_value = "on")]
    pub apparent_mass: SwitchArg,
    /// Vortex kernel of a geometry's lattice: auto (AVL's core for an AVL geometry, .avl or
    /// built-in; singular for a geometry TOML), off (singular Biot–Savart), avl (AVL's default
    /// finite core, VRCOREC 0, VRCOREW 2) or avl-off (AVL's kernel with both fractions 0);
    /// docs/vlm.md, "Vortex core".
    #[arg(long, value_enum, default_value = "auto")]
    pub vortex_core: VortexCoreArg,
}

impl AircraftArgs {
    /// The request's aircraft input.
    pub fn request(&self) -> AircraftInput {
        AircraftInput {
            aircraft: self.aircraft.clone(),
            mass: self.mass.clone(),
            speed: self.speed,
            altitude: self.altitude,
            cl: self.cl,
            density: self.density,
            xcg: self.xcg,
            apparent_mass: self.apparent_mass.into(),
            vortex_core: self.vortex_core.into(),
            // The command line names aircraft by file or built-in; inline documents are the
            // library's and the Python package's.
            aircraft_toml: None,
        }
    }
}

/// A mass and its inertia as numbers (`derivatives --write-aero`, `export avl --mass`,
/// `import vspaero`).
#[derive(Args, Debug, Clone, Copy, Default)]
pub struct MassArgs {
    /// Mass, kg (with --ixx, --iyy and --izz; instead of a mass file).
    #[arg(long, value_name = "KG")]
    pub mass_kg: Option<f64>,
    /// Roll inertia Ixx about the CG, kg·m².
    #[arg(long, value_name = "KG_M2")]
    pub ixx: Option<f64>,
    /// Pitch inertia Iyy about the CG, kg·m².
    #[arg(long, value_name = "KG_M2")]
    pub iyy: Option<f64>,
    /// Yaw inertia Izz about the CG, kg·m².
    #[arg(long, value_name = "KG_M2")]
    pub izz: Option<f64>,
    /// Product of inertia Ixz = ∫xz dm, kg·m².
    #[arg(
        long,
        value_name = "KG_M2",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub ixz: f64,
}

impl MassArgs {
    /// The request's mass options.
    pub fn request(&self) -> MassOptions {
        MassOptions {
            mass_kg: self.mass_kg,
            ixx: self.ixx,
            iyy: self.iyy,
            izz: self.izz,
            ixz: self.ixz,
        }
    }
}

/// Caps on what one run may use (docs/robustness.md).
#[derive(Args, Debug, Clone, Copy, Default)]
pub struct LimitsArgs {
    /// Refuse a run whose estimated memory exceeds GIB gibibytes [default: 4].
    #[arg(long, value_name = "GIB")]
    pub max_memory: Option<f64>,
    /// Refuse a run whose estimated processor time exceeds SECONDS [default: 60].
    #[arg(long, value_name = "SECONDS")]
    pub max_cpu: Option<f64>,
}

impl LimitsArgs {
    /// The request's caps.
    pub fn request(&self) -> LimitsRequest {
        LimitsRequest {
            max_memory: self.max_memory,
            max_cpu: self.max_cpu,
        }
    }
}

/// Prints the notes of a loaded aircraft on standard error.
pub fn print_notes(notes: &[String]) {
    for n in notes {
        crate::output::note(n);
    }
}

/// A clap value parser that checks a value with `T::from_str` and keeps the text (the request
/// carries the specification as written; clap reports a bad one as before).
pub fn checked<T>(s: &str) -> Result<String, String>
where
    T: std::str::FromStr,
    T::Err: std::fmt::Display,
{
    s.parse::<T>()
        .map(|_| s.to_string())
        .map_err(|e| e.to_string())
}

/// The paths of a request as borrowed paths (for the output checks).
pub fn paths(files: &[PathBuf]) -> Vec<&std::path::Path> {
    files.iter().map(PathBuf::as_path).collect()
}
