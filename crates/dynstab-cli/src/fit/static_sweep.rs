//! `dynstab fit static`: static angle sweep (the V-tail UAV thesis (UTM)).

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use dynstab::commands::CommandOutput;
use dynstab::commands::fit_static::{self, FitStaticRequest};
use dynstab::estimate::static_sweep::{self, SweepAngle};

use super::{UnitArg, print_notes};
use crate::args::paths;
use crate::output::{emit, print_json};

#[derive(Clone, Copy, ValueEnum)]
enum SweepAngleArg {
    Beta,
    Psi,
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub struct StaticArgs {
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
    /// Write an aircraft TOML file: --aircraft BASE with CY_beta, Cl_beta, Cn_beta from the
    /// slopes and their standard errors in [aero.uncertainty] (docs/estimation.md).
    #[arg(long, value_name = "OUT.toml", requires = "aircraft")]
    write_aero: Option<PathBuf>,
    /// The base aircraft of --write-aero: a built-in name or an aircraft file.
    #[arg(long, value_name = "BASE", requires = "write_aero")]
    aircraft: Option<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

impl StaticArgs {
    /// The library request of these flags.
    pub fn request(&self) -> FitStaticRequest {
        FitStaticRequest {
            sweep: self.sweep.clone().into(),
            angle: Some(match self.angle {
                SweepAngleArg::Beta => SweepAngle::Beta,
                SweepAngleArg::Psi => SweepAngle::Psi,
            }),
            angles: self.angles.into(),
            tolerance: self.tolerance,
            dynamic_cn_beta: self.dynamic_cn_beta,
            dynamic_json: self.dynamic_json.clone(),
            aircraft: self.aircraft.clone(),
        }
    }
}

pub fn run(a: StaticArgs) -> anyhow::Result<()> {
    if let Some(path) = &a.write_aero {
        let request = a.request();
        let files = request.files();
        let inputs = paths(&files);
        let out = [path.as_path()];
        dynstab::files::check_destinations(&out, &[], &inputs)?;
        let written = fit_static::fitted_aircraft(&request)?;
        if a.json {
            print_json(&written.fit)?;
        } else {
            emit(&written.text())?;
        }
        print_notes(&written.notes());
        return super::forced::write_aircraft(&out, &inputs, &written.file.toml);
    }
    let fit = fit_static::run(&a.request())?;
    if a.json {
        return print_json(&fit);
    }
    emit(&fit.text())?;
    print_notes(&fit.notes());
    Ok(())
}
