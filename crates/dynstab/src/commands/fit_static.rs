//! `dynstab fit static`: the linear region and slopes of a static angle sweep, and the
//! amplification factor against a dynamic Cn_beta (the V-tail UAV thesis (UTM);
//! docs/estimation.md).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::CommandOutput;
use super::fit_forced::{Mapped, WithAircraft, load_base, write_into_base};
use super::record::RecordSource;

use crate::error::{Error, Result};
use crate::estimate::AngleUnit;
use crate::estimate::static_sweep::{self, DEFAULT_TOLERANCE, StaticFit, SweepAngle};

/// The options of `dynstab fit static`.
///
/// The `sweep` is a file's path or, from the library and the Python package, its columns in
/// memory ([`RecordSource`]): in JSON `"sweep": "examples/data/static-beta.csv"` or
/// `"sweep": {"beta": [...], "Cn": [...]}`, read as a dynstab CSV with those columns would
/// be; errors name it `sweep (columns)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct FitStaticRequest {
    /// CSV with the angle column and any of CL, CD, CY, Cl, Cm, Cn, CX, CZ (or its columns).
    pub sweep: RecordSource,
    /// The sweep angle column, `beta` or `psi` (required).
    pub angle: Option<SweepAngle>,
    /// Unit of the angle column, `deg` or `rad`.
    pub angles: AngleUnit,
    /// Linearity tolerance: largest residual as a fraction of the coefficient's sweep range.
    pub tolerance: f64,
    /// Dynamic Cn_beta, per rad, for the amplification factor.
    pub dynamic_cn_beta: Option<f64>,
    /// JSON written by `dynstab fit free --json`, whose `Cn_beta` is the dynamic value
    /// (instead of `dynamic_cn_beta`).
    pub dynamic_json: Option<PathBuf>,
    /// The base aircraft of `--write-aero` (a built-in name or an aircraft file): the file
    /// written is this aircraft with the fitted sideslip derivatives and their standard
    /// errors ([`fitted_aircraft`]). Unused by [`run`].
    pub aircraft: Option<String>,
}

impl Default for FitStaticRequest {
    fn default() -> Self {
        FitStaticRequest {
            sweep: RecordSource::default(),
            angle: None,
            angles: AngleUnit::Deg,
            tolerance: DEFAULT_TOLERANCE,
            dynamic_cn_beta: None,
            dynamic_json: None,
            aircraft: None,
        }
    }
}

impl FitStaticRequest {
    /// The files this run reads (an output must never replace one of them): the sweep (a
    /// path), the `dynamic_json` and the base aircraft's file.
    pub fn files(&self) -> Vec<PathBuf> {
        let mut files: Vec<PathBuf> = self
            .sweep
            .path()
            .map(Path::to_path_buf)
            .into_iter()
            .collect();
        files.extend(self.dynamic_json.clone());
        files.extend(super::fit_forced::base_files(self.aircraft.as_deref()));
        files
    }
}

/// An error whose message is `context`, caused by `cause` (printed as `caused by:`).
fn caused(context: String, cause: impl std::fmt::Display) -> Error {
    Error::Context {
        context,
        source: Box::new(Error::Request(cause.to_string())),
    }
}

/// The `Cn_beta` of a `dynstab fit free --json` document.
pub fn dynamic_cn_beta(path: &Path) -> Result<f64> {
    let text = crate::files::read_input_text(path)?;
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| caused(format!("{}: not valid JSON", path.display()), e))?;
    v.get("Cn_beta")
        .and_then(serde_json::Value::as_f64)
        .ok_or_else(|| {
            Error::Request(format!(
                "{}: no numeric 'Cn_beta' (write it with `dynstab fit free --json` and the flow \
                 flags)",
                path.display()
            ))
        })
}

impl CommandOutput for StaticFit {
    /// The document (`fit static --json`).
    fn json(&self) -> Result<serde_json::Value> {
        super::json_value(self)
    }

    /// The linear region and slopes of each coefficient, the static Cn_beta and the
    /// amplification factor.
    fn text(&self) -> String {
        // Writing to a String cannot fail: the `let _ =` below drop an always-Ok result.
        let fit = self;
        let n = fit.angle.name();
        let mut s = String::new();
        let _ = writeln!(
            s,
            "static sweep in {n}: linear region = largest |{n}| with every residual ≤ {:.1} % of \
             the coefficient's range",
            100.0 * fit.tolerance
        );
        let _ = writeln!(
            s,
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
            let _ = writeln!(
                s,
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
        if let Some(v) = fit.static_cn_beta_per_rad {
            let _ = writeln!(s, "static Cn_beta = {v:.6e} /rad");
        }
        if let (Some(d), Some(af)) = (fit.dynamic_cn_beta_per_rad, fit.amplification_factor) {
            let _ = writeln!(
                s,
                "dynamic Cn_beta = {d:.6e} /rad, amplification factor AF = {af:.6}"
            );
        }
        s
    }

    /// The fit's notes.
    fn notes(&self) -> Vec<String> {
        self.notes.clone()
    }
}

/// Runs `dynstab fit static`.
pub fn run(request: &FitStaticRequest) -> Result<StaticFit> {
    let a = request;
    let Some(angle) = a.angle else {
        return Err(Error::Request(
            "fit static needs --angle beta|psi (the sweep angle column)".into(),
        ));
    };
    if a.dynamic_json.is_some() && a.dynamic_cn_beta.is_some() {
        return Err(Error::Request(
            "give either --dynamic-cn-beta or --dynamic-json, not both".into(),
        ));
    }
    if a.sweep.is_missing() {
        return Err(Error::Request(
            "no sweep given: the CSV to fit (sweep)".into(),
        ));
    }
    let table = a.sweep.table("sweep")?;
    let dynamic = match &a.dynamic_json {
        Some(path) => Some(dynamic_cn_beta(path)?),
        None => a.dynamic_cn_beta,
    };
    let fit = static_sweep::fit_static(&table, angle, a.angles, a.tolerance, dynamic)?;
    crate::validity::require_finite(&format!("fit static of {}", table.source), &fit)?;
    Ok(fit)
}

/// `fit static --write-aero`: the fit (as [`run`] makes it) and the base aircraft with the
/// sideslip derivatives.
pub type StaticAircraft = WithAircraft<StaticFit>;

/// Runs `fit static --write-aero`: the slopes per rad of CY, Cl and Cn in the linear region
/// become `CY_beta`, `Cl_beta`, `Cn_beta` of the base aircraft (minus the slope for a ψ sweep:
/// β = −ψ at zero incidence), with their standard errors (docs/estimation.md, "Writing the
/// aircraft file").
pub fn fitted_aircraft(request: &FitStaticRequest) -> Result<StaticAircraft> {
    let base_name = request.aircraft.clone().unwrap_or_default();
    let base = load_base(request.aircraft.as_deref())?;
    let fit = run(request)?;
    let sign = match fit.angle {
        SweepAngle::Beta => 1.0,
        SweepAngle::Psi => -1.0,
    };
    let mut out = Mapped::default();
    for (c, f) in &fit.coefficients {
        let from = format!("d{c}/d{} (linear region)", fit.angle.name());
        match (f.slope_per_rad, f.stderr_slope_per_rad) {
            (Some(slope), Some(stderr)) => {
                out.push(format!("{c}_beta"), &from, sign * slope, stderr);
            }
            _ => out.left_out.push(format!("{from}: no linear region")),
        }
    }
    let mut notes = Vec::new();
    if fit.angle == SweepAngle::Psi {
        notes.push(
            "--write-aero: a yaw sweep's slopes are written with the sign of beta = -psi \
             (zero incidence)"
                .to_string(),
        );
    }
    let (fitted, zeroed) = out.finish(&mut notes);
    let source = format!(
        "fit static: least-squares standard errors of the linear-region slopes, {}",
        request.sweep.describe("sweep")
    );
    let file = write_into_base(
        base,
        &base_name,
        "fit static",
        source,
        fitted,
        zeroed,
        notes,
    )?;
    Ok(StaticAircraft { fit, file })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::parse_request;

    #[test]
    fn a_request_from_json_fits_the_example_sweep() {
        let json = format!(
            r#"{{"sweep": "{}/../../examples/data/static-beta.csv", "angle": "beta",
                "dynamic_cn_beta": 0.09}}"#,
            env!("CARGO_MANIFEST_DIR")
        );
        let request: FitStaticRequest = parse_request(&json).unwrap();
        let fit = run(&request).unwrap();
        // examples/data/generate.py: Cn = 0.060 β per rad, noise σ 1e-4.
        let s = fit.static_cn_beta_per_rad.unwrap();
        assert!((s - 0.06).abs() < 1e-3, "{s}");
        let af = fit.amplification_factor.unwrap();
        assert!((af - 0.09 / s).abs() < 1e-12, "{af}");
        let e = parse_request::<FitStaticRequest>(r#"{"sweep": "x.csv", "angel": "beta"}"#)
            .unwrap_err();
        assert!(e.to_string().contains("'angel'"), "{e}");
    }

    #[test]
    fn the_text_and_the_document_show_the_same_sweep() {
        let request = FitStaticRequest {
            sweep: format!(
                "{}/../../examples/data/static-beta.csv",
                env!("CARGO_MANIFEST_DIR")
            )
            .into(),
            angle: Some(SweepAngle::Beta),
            dynamic_cn_beta: Some(0.09),
            ..FitStaticRequest::default()
        };
        let fit = run(&request).unwrap();
        let text = fit.text();
        assert!(text.starts_with("static sweep in beta: "), "{text}");
        let s = fit.static_cn_beta_per_rad.unwrap();
        let af = fit.amplification_factor.unwrap();
        assert!(
            text.contains(&format!("static Cn_beta = {s:.6e} /rad\n")),
            "{text}"
        );
        assert!(text.contains(&format!("amplification factor AF = {af:.6}\n")));
        // One row per coefficient, after the title and the header.
        assert_eq!(text.lines().count(), 2 + fit.coefficients.len() + 2);
        let json = fit.json().unwrap();
        assert_eq!(json["static_Cn_beta_per_rad"].as_f64(), Some(s));
        assert_eq!(json["amplification_factor"].as_f64(), Some(af));
        assert_eq!(fit.notes(), fit.notes);
    }

    #[test]
    fn the_dynamic_value_is_read_from_a_fit_free_document() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("free.json");
        std::fs::write(&p, r#"{"Cn_beta": 0.125}"#).unwrap();
        assert_eq!(dynamic_cn_beta(&p).unwrap(), 0.125);
        std::fs::write(&p, r#"{"Cn_r": 0.125}"#).unwrap();
        assert!(
            dynamic_cn_beta(&p)
                .unwrap_err()
                .to_string()
                .contains("no numeric 'Cn_beta'")
        );
        std::fs::write(&p, "not json").unwrap();
        let e = dynamic_cn_beta(&p).unwrap_err();
        assert!(e.to_string().ends_with("not valid JSON"), "{e}");
    }
}
