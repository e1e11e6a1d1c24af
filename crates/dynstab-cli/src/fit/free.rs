//! `dynstab fit free`: free oscillation in yaw on a spring rig (the V-tail UAV thesis (UTM)).

use crate::output::outln;
use std::path::PathBuf;

use clap::Args;
use dynstab::commands::fit_free::{self, FitFreeRequest};
use dynstab::estimate::free;

use super::UnitArg;
use crate::output::print_json;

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
            wind_on: self.wind_on.clone(),
            wind_off: self.wind_off.clone(),
            inertia: Some(self.inertia),
            speed: self.speed,
            density: self.density,
            area: self.area,
            span: self.span,
            pivot2: self.pivot2.clone(),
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
    print_table(&r)?;
    Ok(())
}

fn print_table(r: &free::FreeOscillationResult) -> anyhow::Result<()> {
    outln!(
        "{:<10} {:>12} {:>14} {:>14} {:>12} {:>12} {:>11} {:>12}",
        "record",
        "f_d (Hz)",
        "omega_d rad/s",
        "omega_n rad/s",
        "zeta",
        "zeta (δ)",
        "A (deg)",
        "rms (deg)"
    );
    let row = |name: &str, f: &free::DampedFit| -> anyhow::Result<()> {
        outln!(
            "{:<10} {:>12.6} {:>14.6} {:>14.6} {:>12.6e} {:>12} {:>11.4} {:>12.3e}",
            name,
            f.frequency_hz,
            f.damped_frequency_rad_s,
            f.natural_frequency_rad_s,
            f.damping_ratio,
            f.damping_ratio_log_decrement
                .map_or("-".to_string(), |z| format!("{z:.6e}")),
            f.amplitude,
            f.fit_rms
        );
        Ok(())
    };
    row("wind-off", &r.wind_off)?;
    row("wind-on", &r.wind_on)?;
    if let Some(ps) = &r.pivot_shift {
        row("pivot 2", &ps.wind_on_pivot2)?;
    }
    outln!();
    outln!("frequency ratio f_on/f_off     {:.6}", r.frequency_ratio);
    outln!(
        "rig stiffness k                {:.6e} N·m/rad",
        r.mechanical_stiffness_nm_per_rad
    );
    outln!(
        "rig damping c                  {:.6e} N·m·s/rad",
        r.mechanical_damping_nms_per_rad
    );
    outln!(
        "aerodynamic stiffness N_beta   {:.6e} N·m/rad",
        r.aerodynamic_stiffness_nm_per_rad
    );
    outln!(
        "aerodynamic damping N_r        {:.6e} N·m·s/rad",
        r.aerodynamic_damping_nms_per_rad
    );
    if let (Some(cnb), Some(cnr)) = (r.cn_beta, r.cn_r) {
        outln!("Cn_beta                        {cnb:.6e} /rad");
        outln!("Cn_r                           {cnr:.6e} /rad of rb/2U");
    } else {
        outln!("(give --speed, --density, --area and --span for Cn_beta and Cn_r)");
    }
    if let (Some(k), Some(def)) = (r.reduced_frequency, &r.reduced_frequency_length) {
        outln!("reduced frequency              {k:.6} ({def})");
    }
    if let Some(ps) = &r.pivot_shift {
        outln!(
            "pivot shift d = {} m: Cy_beta = {:.6e} /rad, Cy_r = {:.6e} /rad of rb/2U",
            ps.pivot_offset_m,
            ps.cy_beta,
            ps.cy_r
        );
    }
    Ok(())
}
