//! `dynstab fit free`: free oscillation in yaw on a spring rig (the V-tail UAV thesis (UTM)).

use std::path::PathBuf;

use clap::Args;
use dynstab::commands::CommandOutput;
use dynstab::commands::fit_free::{self, FitFreeRequest};

use super::UnitArg;
use crate::output::{emit, print_json};

#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub struct FreeArgs {
    /// Wind-on record: CSV with `t` (s) and `psi` (deg unless --angles rad).
    wind_on: PathBuf,
    /// Wind-off record of the same rig.
    #[arg(long, value_name = "FILE")]
    wind_off: PathBuf,
    /// Yaw moment of inertia about the pivot, kg·m².
    #[arg(long, value_name = "KG_M2")]
    inertia: f64,
    /// Wind speed U, m/s.
    #[arg(long, value_name = "M_PER_S")]
    speed: Option<f64>,
    /// Air density ρ, kg/m³.
    #[arg(long, value_name = "KG_PER_M3")]
    density: Option<f64>,
    /// Reference area S, m².
    #[arg(long, value_name = "M2")]
    area: Option<f64>,
    /// Reference span b, m.
    #[arg(long, value_name = "M")]
    span: Option<f64>,
    /// Wind-on record with the pivot moved (pivot-shift method for Cy_beta, Cy_r).
    #[arg(long, value_name = "FILE")]
    pivot2: Option<PathBuf>,
    /// Distance of the second pivot aft of the first, m (negative when forward).
    #[arg(long, value_name = "M")]
    pivot_offset: Option<f64>,
    /// Yaw inertia about the second pivot, kg·m².
    #[arg(long, value_name = "KG_M2")]
    inertia2: Option<f64>,
    /// Unit of the `psi` column.
    #[arg(long, value_enum, default_value = "deg")]
    angles: UnitArg,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

impl FreeArgs {
    /// The library request of these flags.
    pub fn request(&self) -> FitFreeRequest {
        FitFreeRequest {
            wind_on: self.wind_on.clone().into(),
            wind_off: self.wind_off.clone().into(),
            inertia: Some(self.inertia),
            speed: self.speed,
            density: self.density,
            area: self.area,
            span: self.span,
            pivot2: self.pivot2.clone().map(Into::into),
            pivot_offset: self.pivot_offset,
            inertia2: self.inertia2,
            angles: self.angles.into(),
        }
    }
}

pub fn run(a: FreeArgs) -> anyhow::Result<()> {
    let r = fit_free::run(&a.request())?;
    if a.json {
        return print_json(&r);
    }
    emit(&r.text())
}
