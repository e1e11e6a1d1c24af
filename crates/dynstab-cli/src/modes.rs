//! `dynstab modes`: trim, linearize, name the eigenmodes and grade them against MIL-F-8785C.

use std::path::PathBuf;

use anyhow::Context;
use clap::ValueEnum;
use dynstab::aircraft::{AircraftClass, FlightPhase};
use dynstab::commands::CommandOutput;
use dynstab::commands::modes::{
    self, LinearizationChoice, ModesOptions, ModesRequest, UncertaintyOptions,
};

use crate::args::{AircraftArgs, paths, print_notes};
use crate::output::{emit, print_json_sorted, warning};

/// Arguments of `dynstab modes`.
#[derive(clap::Args)]
pub struct ModesArgs {
    #[command(flatten)]
    pub aircraft: AircraftArgs,
    #[command(flatten)]
    pub grading: GradingArgs,
    /// Linearization of a geometry's aircraft: dynstab's level-flight one, or AVL's eigenmode
    /// system, whose eigenvalues are AVL's `mode` eigenvalues (docs/avl-modes.md).
    #[arg(long, value_enum, default_value = "dynstab")]
    pub linearization: LinearizationArg,
    /// Pitch angle of AVL's eigenmode system, degrees (AVL's run-case "elevation"; AVL's
    /// default 0 linearises about body x horizontal whatever alpha is). With
    /// `--linearization avl` only.
    #[arg(long, value_name = "DEG")]
    pub elevation: Option<f64>,
    /// Print JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Write an s-plane plot (.svg or .png) of the eigenvalues.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub samples: SamplesArgs,
}

/// The Monte Carlo flags over the derivatives' standard errors (`modes`, `report`).
#[derive(clap::Args, Clone, Copy)]
pub struct SamplesArgs {
    /// Monte Carlo over the derivatives' standard errors ([aero.uncertainty]): N samples, each
    /// trimmed and linearized, giving each mode's distribution and the probability of each
    /// flying-qualities level (docs/uncertainty.md). First order is always shown when the
    /// aircraft has standard errors.
    #[arg(long, value_name = "N")]
    pub samples: Option<usize>,
    /// Seed of the samples: the same seed gives the same numbers on any machine.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
}

impl SamplesArgs {
    /// The request's uncertainty options.
    pub fn request(&self) -> UncertaintyOptions {
        UncertaintyOptions {
            samples: self.samples,
            seed: self.seed,
        }
    }
}

/// The MIL-F-8785C class and category flags (`modes`, `report`).
#[derive(clap::Args, Clone, Copy)]
pub struct GradingArgs {
    /// MIL-F-8785C airplane class (overrides the file's [flying_qualities] class).
    #[arg(long, value_enum)]
    pub class: Option<ClassArg>,
    /// Flight-phase category (overrides the file's [flying_qualities] category).
    #[arg(long, value_enum)]
    pub category: Option<CategoryArg>,
}

impl GradingArgs {
    /// The request's grading options.
    pub fn request(&self) -> ModesOptions {
        ModesOptions {
            class: self.class.map(Into::into),
            category: self.category.map(Into::into),
        }
    }
}

/// Which linearization `modes` takes of an aircraft built from a geometry.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum LinearizationArg {
    /// dynstab's: level flight (pitch angle = alpha), thrust along body x balancing the drag.
    Dynstab,
    /// AVL's eigenmode system (MODE/SYSMAT): the lattice's trimmed state at the pitch angle
    /// `--elevation` (AVL's default 0), no thrust, AVL's apparent-mass equations.
    Avl,
}

impl ModesArgs {
    /// The library request of these flags.
    pub fn request(&self) -> ModesRequest {
        ModesRequest {
            aircraft: self.aircraft.request(),
            grading: self.grading.request(),
            linearization: match self.linearization {
                LinearizationArg::Dynstab => LinearizationChoice::Dynstab,
                LinearizationArg::Avl => LinearizationChoice::Avl,
            },
            elevation: self.elevation,
            uncertainty: self.samples.request(),
        }
    }
}

/// MIL-F-8785C airplane class on the command line (Roman numerals as in the specification).
#[derive(Clone, Copy, ValueEnum)]
pub enum ClassArg {
    #[value(name = "I")]
    One,
    #[value(name = "II")]
    Two,
    #[value(name = "III")]
    Three,
    #[value(name = "IV")]
    Four,
}

/// Flight-phase category on the command line.
#[derive(Clone, Copy, ValueEnum)]
#[value(rename_all = "UPPER")]
pub enum CategoryArg {
    A,
    B,
    C,
}

impl From<ClassArg> for AircraftClass {
    fn from(c: ClassArg) -> Self {
        match c {
            ClassArg::One => AircraftClass::I,
            ClassArg::Two => AircraftClass::II,
            ClassArg::Three => AircraftClass::III,
            ClassArg::Four => AircraftClass::IV,
        }
    }
}

impl From<CategoryArg> for FlightPhase {
    fn from(c: CategoryArg) -> Self {
        match c {
            CategoryArg::A => FlightPhase::A,
            CategoryArg::B => FlightPhase::B,
            CategoryArg::C => FlightPhase::C,
        }
    }
}

pub fn run(args: ModesArgs) -> anyhow::Result<()> {
    let request = args.request();
    let outcome = modes::run(&request)?;
    print_notes(&outcome.notes());
    if let Some(path) = &args.plot {
        outcome
            .s_plane()
            .save_unless_input(path, &paths(&request.aircraft.files()))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if args.json {
        return print_json_sorted(&outcome.json()?);
    }
    emit(&outcome.text())?;
    for w in outcome.warnings() {
        warning(w);
    }
    Ok(())
}
