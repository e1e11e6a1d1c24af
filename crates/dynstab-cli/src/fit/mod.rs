//! `dynstab fit forced|free|static`: derivatives from time histories and sweeps.
//!
//! Thin layer: turns the flags into a request, calls `dynstab::commands::fit_forced`,
//! `fit_free` or `fit_static` and prints a table or JSON. Methods and units are in
//! `docs/estimation.md`.

pub(crate) mod forced;
mod free;
mod static_sweep;

use clap::{Args, Subcommand, ValueEnum};

/// Arguments of `dynstab fit`.
#[derive(Args)]
pub struct FitArgs {
    #[command(subcommand)]
    method: Method,
}

#[derive(Subcommand)]
enum Method {
    /// Forced simple-harmonic oscillation (Bottigliero et al. 2025): in-phase and out-of-phase derivatives.
    Forced(forced::ForcedArgs),
    /// Free oscillation in yaw on a spring rig (the V-tail UAV thesis (UTM)): Cn_beta, Cn_r (and Cy_beta, Cy_r).
    Free(free::FreeArgs),
    /// Static angle sweep (the V-tail UAV thesis (UTM)): linear region, slopes, amplification factor.
    Static(static_sweep::StaticArgs),
}

/// Unit of angles in files and results.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub(crate) enum UnitArg {
    Deg,
    Rad,
}

impl From<UnitArg> for dynstab::estimate::AngleUnit {
    fn from(u: UnitArg) -> Self {
        match u {
            UnitArg::Deg => dynstab::estimate::AngleUnit::Deg,
            UnitArg::Rad => dynstab::estimate::AngleUnit::Rad,
        }
    }
}

/// Runs `dynstab fit`.
pub fn run(args: FitArgs) -> anyhow::Result<()> {
    match args.method {
        Method::Forced(a) => forced::run(a),
        Method::Free(a) => free::run(a),
        Method::Static(a) => static_sweep::run(a),
    }
}

/// Notes of a fit, on stderr.
pub(crate) fn print_notes(notes: &[String]) {
    for n in notes {
        crate::output::note(n);
    }
}
