//! `dynstab fit free`: Cn_beta and Cn_r (and with a second pivot Cy_beta, Cy_r) from free yaw
//! oscillations on a spring rig, wind off and wind on (the V-tail UAV thesis (UTM);
//! docs/estimation.md).

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use super::CommandOutput;
use super::record::RecordSource;

use crate::error::{Error, Result};
use crate::estimate::free::{self, DampedFit, FreeOscillationResult, PivotShiftInput, TunnelFlow};
use crate::estimate::{AngleUnit, to_radians};

/// The options of `dynstab fit free`.
///
/// Each record (`wind_on`, `wind_off`, `pivot2`) is a file's path or, from the library and
/// the Python package, its columns in memory ([`RecordSource`]): in JSON `"wind_on":
/// "examples/data/free-wind-on.csv"` or `"wind_on": {"t": [...], "psi": [...]}`, read as a
/// dynstab CSV with those columns would be; errors name them e.g. `wind-on record (columns)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct FitFreeRequest {
    /// Wind-on record: CSV with `t` (s) and `psi` (in `angles`).
    pub wind_on: RecordSource,
    /// Wind-off record of the same rig.
    pub wind_off: RecordSource,
    /// Yaw moment of inertia about the pivot, kg·m² (required).
    pub inertia: Option<f64>,
    /// Wind speed U, m/s (with `density`, `area` and `span`: Cn_beta and Cn_r).
    pub speed: Option<f64>,
    /// Air density ρ, kg/m³.
    pub density: Option<f64>,
    /// Reference area S, m².
    pub area: Option<f64>,
    /// Reference span b, m.
    pub span: Option<f64>,
    /// Wind-on record with the pivot moved (pivot-shift method for Cy_beta, Cy_r).
    pub pivot2: Option<RecordSource>,
    /// Distance of the second pivot aft of the first, m (negative when forward).
    pub pivot_offset: Option<f64>,
    /// Yaw inertia about the second pivot, kg·m².
    pub inertia2: Option<f64>,
    /// Unit of the `psi` column, `deg` or `rad`.
    pub angles: AngleUnit,
}

impl Default for FitFreeRequest {
    fn default() -> Self {
        FitFreeRequest {
            wind_on: RecordSource::default(),
            wind_off: RecordSource::default(),
            inertia: None,
            speed: None,
            density: None,
            area: None,
            span: None,
            pivot2: None,
            pivot_offset: None,
            inertia2: None,
            angles: AngleUnit::Deg,
        }
    }
}

/// Reads a `t, psi` record and fits it; `what` names a record given as columns.
fn fit_record(record: &RecordSource, what: &str, unit: AngleUnit) -> Result<DampedFit> {
    let table = record.table(what)?;
    let t = table.require("t")?;
    let psi = to_radians(table.require("psi")?, unit);
    free::fit_free_oscillation(&table.source, t, &psi)
}

impl CommandOutput for FreeOscillationResult {
    /// The document (`fit free --json`).
    fn json(&self) -> Result<serde_json::Value> {
        super::json_value(self)
    }

    /// One row per record fitted, then the rig's and the aerodynamic stiffness and damping and
    /// the derivatives.
    fn text(&self) -> String {
        // Writing to a String cannot fail: the `let _ =` below drop an always-Ok result.
        let r = self;
        let mut s = String::new();
        let _ = writeln!(
            s,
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
        let mut row = |name: &str, f: &DampedFit| {
            let _ = writeln!(
                s,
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
        };
        row("wind-off", &r.wind_off);
        row("wind-on", &r.wind_on);
        if let Some(ps) = &r.pivot_shift {
            row("pivot 2", &ps.wind_on_pivot2);
        }
        let _ = writeln!(s);
        let _ = writeln!(s, "frequency ratio f_on/f_off     {:.6}", r.frequency_ratio);
        let _ = writeln!(
            s,
            "rig stiffness k                {:.6e} N·m/rad",
            r.mechanical_stiffness_nm_per_rad
        );
        let _ = writeln!(
            s,
            "rig damping c                  {:.6e} N·m·s/rad",
            r.mechanical_damping_nms_per_rad
        );
        let _ = writeln!(
            s,
            "aerodynamic stiffness N_beta   {:.6e} N·m/rad",
            r.aerodynamic_stiffness_nm_per_rad
        );
        let _ = writeln!(
            s,
            "aerodynamic damping N_r        {:.6e} N·m·s/rad",
            r.aerodynamic_damping_nms_per_rad
        );
        if let (Some(cnb), Some(cnr)) = (r.cn_beta, r.cn_r) {
            let _ = writeln!(s, "Cn_beta                        {cnb:.6e} /rad");
            let _ = writeln!(s, "Cn_r                           {cnr:.6e} /rad of rb/2U");
        } else {
            let _ = writeln!(
                s,
                "(give --speed, --density, --area and --span for Cn_beta and Cn_r)"
            );
        }
        if let (Some(k), Some(def)) = (r.reduced_frequency, &r.reduced_frequency_length) {
            let _ = writeln!(s, "reduced frequency              {k:.6} ({def})");
        }
        if let Some(ps) = &r.pivot_shift {
            let _ = writeln!(
                s,
                "pivot shift d = {} m: Cy_beta = {:.6e} /rad, Cy_r = {:.6e} /rad of rb/2U",
                ps.pivot_offset_m, ps.cy_beta, ps.cy_r
            );
        }
        s
    }
}

/// Runs `dynstab fit free`: the rig's and the aerodynamic stiffness and damping, and the
/// derivatives when the flow is given.
pub fn run(request: &FitFreeRequest) -> Result<FreeOscillationResult> {
    let a = request;
    if a.wind_on.is_missing() || a.wind_off.is_missing() {
        return Err(Error::Request(
            "fit free needs the wind-on record and --wind-off FILE".into(),
        ));
    }
    let Some(inertia) = a.inertia else {
        return Err(Error::Request(
            "fit free needs --inertia KG_M2 (the yaw moment of inertia about the pivot)".into(),
        ));
    };
    let unit = a.angles;
    let flow = match (a.speed, a.density, a.area, a.span) {
        (Some(speed), Some(density), Some(area), Some(span)) => Some(TunnelFlow {
            speed,
            density,
            area,
            span,
        }),
        (None, None, None, None) => None,
        _ => {
            return Err(Error::Request(
                "--speed, --density, --area and --span go together (all four or none)".into(),
            ));
        }
    };
    let wind_off = fit_record(&a.wind_off, "wind-off record", unit)?;
    let wind_on = fit_record(&a.wind_on, "wind-on record", unit)?;
    let pivot = match (&a.pivot2, a.pivot_offset, a.inertia2) {
        (Some(p), Some(offset), Some(inertia)) => Some(PivotShiftInput {
            wind_on: fit_record(p, "pivot-2 record", unit)?,
            inertia,
            offset,
        }),
        (None, None, None) => None,
        _ => {
            return Err(Error::Request(
                "the pivot shift needs --pivot2, --pivot-offset and --inertia2 together".into(),
            ));
        }
    };
    let r = free::analyse_rig(wind_off, wind_on, inertia, flow, pivot)?;
    let what = format!(
        "fit free of {} and {} with --inertia {:?}{}",
        a.wind_off.describe("wind-off record"),
        a.wind_on.describe("wind-on record"),
        inertia,
        flow.map_or(String::new(), |f| format!(
            ", --speed {:?} --density {:?} --area {:?} --span {:?}",
            f.speed, f.density, f.area, f.span
        ))
    );
    crate::validity::require_finite(&what, &r)?;
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::parse_request;

    #[test]
    fn a_request_from_json_fits_the_example_rig() {
        let data = format!("{}/../../examples/data", env!("CARGO_MANIFEST_DIR"));
        let json = format!(
            r#"{{"wind_on": "{data}/free-wind-on.csv", "wind_off": "{data}/free-wind-off.csv",
                "inertia": 0.05, "speed": 15, "density": 1.225, "area": 0.48, "span": 2.0}}"#
        );
        let request: FitFreeRequest = parse_request(&json).unwrap();
        let r = run(&request).unwrap();
        // examples/data/generate.py: wind off ζ = 0.010, ωn = 2π·0.80; wind on ζ = 0.060,
        // ωn = 2π·1.10 rad/s.
        assert!(
            (r.wind_off.natural_frequency_rad_s / (2.0 * std::f64::consts::PI) - 0.8).abs() < 1e-3
        );
        assert!(
            (r.wind_on.damping_ratio - 0.06).abs() < 2e-3,
            "{}",
            r.wind_on.damping_ratio
        );
        // N_β = I (ωn_on² − ωn_off²) > 0: a weathercock-stable model.
        assert!(r.cn_beta.unwrap() > 0.0);
        let missing = FitFreeRequest {
            inertia: None,
            ..request.clone()
        };
        assert!(run(&missing).unwrap_err().to_string().contains("--inertia"));
        let partial = FitFreeRequest {
            area: None,
            ..request
        };
        assert!(
            run(&partial)
                .unwrap_err()
                .to_string()
                .contains("go together")
        );
    }

    #[test]
    fn the_text_and_the_document_show_the_same_rig() {
        let data = format!("{}/../../examples/data", env!("CARGO_MANIFEST_DIR"));
        let request = FitFreeRequest {
            wind_on: format!("{data}/free-wind-on.csv").into(),
            wind_off: format!("{data}/free-wind-off.csv").into(),
            inertia: Some(0.05),
            speed: Some(15.0),
            density: Some(1.225),
            area: Some(0.48),
            span: Some(2.0),
            ..FitFreeRequest::default()
        };
        let r = run(&request).unwrap();
        let text = r.text();
        let cnb = r.cn_beta.unwrap();
        assert!(
            text.contains(&format!("Cn_beta                        {cnb:.6e} /rad\n")),
            "{text}"
        );
        let off = text.lines().nth(1).unwrap();
        assert!(off.starts_with("wind-off "), "{off}");
        assert!(
            off.contains(&format!("{:.6}", r.wind_off.frequency_hz)),
            "{off}"
        );
        let json = r.json().unwrap();
        assert_eq!(json["Cn_beta"].as_f64(), Some(cnb));
        assert!(r.notes().is_empty() && r.warnings().is_empty());
        // Without the flow: no derivatives, a line saying what they need.
        let rig = run(&FitFreeRequest {
            speed: None,
            density: None,
            area: None,
            span: None,
            ..request
        })
        .unwrap();
        assert!(
            rig.text()
                .contains("(give --speed, --density, --area and --span")
        );
        assert!(rig.json().unwrap()["Cn_beta"].is_null());
    }
}
