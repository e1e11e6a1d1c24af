//! `dynstab modes`: trim, linearize, name the eigenmodes and grade them against MIL-F-8785C.

use crate::output::outln;
use std::path::PathBuf;

use anyhow::Context;
use clap::ValueEnum;
use dynstab::aircraft::{AircraftClass, FlightPhase};
use dynstab::commands::modes::{
    self, LinearizationChoice, ModesOptions, ModesReport, ModesRequest,
};

use crate::args::{AircraftArgs, paths, print_notes};
use crate::output::{opt, print_json_sorted};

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
    print_notes(&outcome.loaded.notes);
    if let Some(path) = &args.plot {
        outcome
            .s_plane()
            .save_unless_input(path, &paths(&request.aircraft.files()))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if args.json {
        return print_json_sorted(&outcome.document);
    }
    print_table(&outcome.document)?;
    Ok(())
}

fn print_table(r: &ModesReport) -> anyhow::Result<()> {
    let t = &r.trim;
    outln!(
        "{}: trim at V = {:.2} m/s, h = {:.0} m: α = {:.3}°, δe = {:.3}°, thrust = {:.1} N",
        r.aircraft,
        t.speed,
        t.altitude,
        t.alpha.to_degrees(),
        t.elevator.to_degrees(),
        t.thrust
    );
    outln!(
        "{:<13} {:>22} {:>9} {:>7} {:>9} {:>11} {:>9} {:>8}",
        "mode",
        "eigenvalue (1/s)",
        "ωn rad/s",
        "ζ",
        "period s",
        "T½/T2 s",
        "τ s",
        "stable"
    );
    for m in &r.modes {
        let l = m.eigenvalue();
        let eig = if m.eigenvalues.len() == 2 && l.im == 0.0 {
            format!("{:.4}, {:.4}", m.eigenvalues[0][0], m.eigenvalues[1][0])
        } else if l.im != 0.0 {
            format!("{:.4} ± {:.4}i", l.re, l.im)
        } else {
            format!("{:.4}", l.re)
        };
        let th = match (m.time_to_half_s, m.time_to_double_s) {
            (Some(h), _) => format!("½ {h:.2}"),
            (_, Some(d)) => format!("2× {d:.2}"),
            _ => "—".into(),
        };
        outln!(
            "{:<13} {:>22} {:>9} {:>7} {:>9} {:>11} {:>9} {:>8}",
            m.name.as_str(),
            eig,
            opt(m.natural_frequency_rad_s, 4),
            opt(m.damping_ratio, 4),
            opt(m.period_s, 2),
            th,
            opt(m.time_constant_s, 3),
            if m.stable { "yes" } else { "NO" }
        );
    }
    let percent = |e: Option<f64>| e.map_or("—".into(), |e| format!("{:+.1}%", 100.0 * e));
    outln!("\napproximations (error vs full model):");
    for a in &r.approximations {
        outln!(
            "  {:<13} ωn {:>8} ({:>7})  ζ {:>7} ({:>7})  {}",
            a.mode.as_str(),
            opt(a.natural_frequency_rad_s, 4),
            percent(a.frequency_error),
            opt(a.damping_ratio, 4),
            percent(a.damping_error),
            a.model
        );
    }
    match &r.flying_qualities {
        Some(fq) => {
            outln!(
                "\nMIL-F-8785C, class {:?}, category {:?} (level 4 = worse than Level 3):",
                fq.class,
                fq.category
            );
            for m in &fq.modes {
                let crit: Vec<String> = m
                    .criteria
                    .iter()
                    .map(|c| format!("{} = {:.4} (L{})", c.quantity, c.value, c.level))
                    .collect();
                outln!("  {:<13} Level {}  {}", m.mode, m.level, crit.join(", "));
                for n in &m.notes {
                    outln!("  {:<13}   note: {n}", "");
                }
            }
        }
        None => outln!(
            "\nflying qualities: the file gives no [flying_qualities] class/category; pass \
             --class and --category"
        ),
    }
    outln!(
        "\nJacobian vs textbook state space: max relative difference {:.1e}",
        r.linearization_check
            .jacobian_vs_textbook_max_relative_difference
    );
    crate::output::print_warnings(&r.warnings)
}
