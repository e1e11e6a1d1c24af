//! `dynstab fit static`: static angle sweep (the V-tail UAV thesis (UTM)).

use crate::output::outln;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use dynstab::commands::fit_static::{self, FitStaticRequest};
use dynstab::estimate::static_sweep::{self, SweepAngle};

use super::{UnitArg, print_notes};
use crate::output::print_json;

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
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

impl StaticArgs {
    /// The library request of these flags.
    pub fn request(&self) -> FitStaticRequest {
        FitStaticRequest {
            sweep: self.sweep.clone(),
            angle: Some(match self.angle {
                SweepAngleArg::Beta => SweepAngle::Beta,
                SweepAngleArg::Psi => SweepAngle::Psi,
            }),
            angles: self.angles.into(),
            tolerance: self.tolerance,
            dynamic_cn_beta: self.dynamic_cn_beta,
            dynamic_json: self.dynamic_json.clone(),
        }
    }
}

pub fn run(a: StaticArgs) -> anyhow::Result<()> {
    let fit = fit_static::run(&a.request())?;
    if a.json {
        return print_json(&fit);
    }
    print_table(&fit, fit.angle)?;
    Ok(())
}

fn print_table(fit: &static_sweep::StaticFit, angle: SweepAngle) -> anyhow::Result<()> {
    let n = angle.name();
    outln!(
        "static sweep in {n}: linear region = largest |{n}| with every residual ≤ {:.1} % of the \
         coefficient's range",
        100.0 * fit.tolerance
    );
    outln!(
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
        outln!(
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
        outln!("static Cn_beta = {s:.6e} /rad");
    }
    if let (Some(d), Some(af)) = (fit.dynamic_cn_beta_per_rad, fit.amplification_factor) {
        outln!("dynamic Cn_beta = {d:.6e} /rad, amplification factor AF = {af:.6}");
    }
    print_notes(&fit.notes);
    Ok(())
}
