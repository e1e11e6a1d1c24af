//! Static angle sweeps (the V-tail UAV thesis (UTM): yaw ±25° in 5° steps): linear region, slopes, amplification
//! factor.
//!
//! For each coefficient the linear region is grown outward from zero over the distinct |angle|
//! values of the sweep: the symmetric range |angle| ≤ L is accepted while a straight line
//! fitted to its points (at least three) has no residual larger than `tolerance` times the
//! coefficient's range over the whole sweep. The first L that fails ends the growth, so the
//! reported `linear_limit_deg` is the largest L below the first break. Outside it, the
//! large-amplitude slope is the mean of the two sides' slopes, each fitted to the points with
//! |angle| ≥ L (the limit point anchors the outer segment).
//!
//! Slopes are per unit of the angle column as given (dC/dψ for a yaw sweep). With β = −ψ
//! (the V-tail UAV thesis (UTM)), the static Cn_beta of a yaw sweep is −dCn/dψ. The amplification factor is
//! AF = Cn_beta(dynamic)/Cn_beta(static).

use std::collections::BTreeMap;

use serde::Serialize;

use super::{AngleUnit, COEFFICIENT_COLUMNS};
use crate::error::{Error, Result};
use crate::numerics::least_squares::{AffineFit, line_slope};
use crate::table::Table;

/// Default linearity tolerance: 2 % of the coefficient's range over the sweep.
pub const DEFAULT_TOLERANCE: f64 = 0.02;

/// The sweep angle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SweepAngle {
    /// Sideslip β.
    Beta,
    /// Yaw angle ψ (β = −ψ).
    Psi,
}

impl SweepAngle {
    /// Column name.
    pub fn name(self) -> &'static str {
        match self {
            SweepAngle::Beta => "beta",
            SweepAngle::Psi => "psi",
        }
    }
}

/// Linear-region result of one coefficient.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepCoefficient {
    /// Half-width L of the linear region, deg; `None` when not even the three innermost points
    /// are linear within the tolerance.
    pub linear_limit_deg: Option<f64>,
    /// Points inside the linear region.
    pub points_in_linear_region: usize,
    /// Slope per degree of the angle column, in the linear region.
    pub slope_per_deg: Option<f64>,
    /// Slope per radian of the angle column.
    pub slope_per_rad: Option<f64>,
    /// Standard error of `slope_per_deg`.
    pub stderr_slope_per_deg: Option<f64>,
    /// Standard error of `slope_per_rad`.
    pub stderr_slope_per_rad: Option<f64>,
    /// Intercept (coefficient at zero angle) of the linear-region line.
    pub intercept: Option<f64>,
    /// R² of the linear-region line.
    pub r_squared: Option<f64>,
    /// Largest residual in the linear region, coefficient units.
    pub max_residual: Option<f64>,
    /// The accepted residual: tolerance × range of the coefficient over the sweep.
    pub residual_limit: f64,
    /// Mean slope of the two sides beyond the linear limit, per degree.
    pub large_amplitude_slope_per_deg: Option<f64>,
}

/// Result of a static sweep fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StaticFit {
    /// Sweep angle column.
    pub angle: SweepAngle,
    /// Linearity tolerance (fraction of each coefficient's range).
    pub tolerance: f64,
    /// Per coefficient column.
    pub coefficients: BTreeMap<String, SweepCoefficient>,
    /// Static Cn_beta, per rad (−dCn/dψ for a yaw sweep), when Cn was swept.
    #[serde(rename = "static_Cn_beta_per_rad")]
    pub static_cn_beta_per_rad: Option<f64>,
    /// Dynamic Cn_beta used for the amplification factor, per rad.
    #[serde(rename = "dynamic_Cn_beta_per_rad")]
    pub dynamic_cn_beta_per_rad: Option<f64>,
    /// AF = dynamic/static Cn_beta.
    pub amplification_factor: Option<f64>,
    /// Remarks.
    pub notes: Vec<String>,
}

/// Fits every coefficient column of a sweep table. `angle_unit` is the unit of the angle
/// column; `dynamic_cn_beta` (per rad) gives the amplification factor.
pub fn fit_static(
    table: &Table,
    angle: SweepAngle,
    angle_unit: AngleUnit,
    tolerance: f64,
    dynamic_cn_beta: Option<f64>,
) -> Result<StaticFit> {
    if !(tolerance.is_finite() && tolerance > 0.0 && tolerance < 1.0) {
        return Err(Error::InvalidInput(format!(
            "the linearity tolerance must be a fraction between 0 and 1, got {tolerance}"
        )));
    }
    let raw = table.require(angle.name())?;
    let deg: Vec<f64> = match angle_unit {
        AngleUnit::Deg => raw.to_vec(),
        AngleUnit::Rad => raw.iter().map(|v| v.to_degrees()).collect(),
    };
    let mut notes = Vec::new();
    let mut coefficients = BTreeMap::new();
    for (name, col) in table.names.iter().zip(&table.columns) {
        if COEFFICIENT_COLUMNS.contains(&name.as_str()) {
            let c = fit_coefficient(&table.source, name, &deg, col, tolerance)?;
            if c.linear_limit_deg.is_none() {
                notes.push(format!(
                    "{name}: not linear within {:.1} % of its range even over the three innermost \
                     points",
                    tolerance * 100.0
                ));
            }
            coefficients.insert(name.clone(), c);
        } else if name != angle.name() {
            notes.push(format!("column '{name}' ignored (not a coefficient name)"));
        }
    }
    if coefficients.is_empty() {
        return Err(super::no_coefficient_columns(table));
    }
    let sign = match angle {
        SweepAngle::Beta => 1.0,
        SweepAngle::Psi => -1.0,
    };
    let static_cn_beta = coefficients
        .get("Cn")
        .and_then(|c| c.slope_per_rad)
        .map(|s| sign * s);
    let amplification_factor = match (dynamic_cn_beta, static_cn_beta) {
        (Some(d), Some(s)) if s != 0.0 => Some(d / s),
        (Some(_), Some(_)) => {
            return Err(Error::Data(
                "the static Cn_beta is zero: the amplification factor is undefined".into(),
            ));
        }
        (Some(_), None) => {
            return Err(Error::Data(format!(
                "{}: the amplification factor needs a 'Cn' column with a linear region",
                table.source
            )));
        }
        (None, _) => None,
    };
    if let Some(d) = dynamic_cn_beta
        && !d.is_finite()
    {
        return Err(Error::InvalidInput(format!(
            "the dynamic Cn_beta must be finite, got {d}"
        )));
    }
    Ok(StaticFit {
        angle,
        tolerance,
        coefficients,
        static_cn_beta_per_rad: static_cn_beta,
        dynamic_cn_beta_per_rad: dynamic_cn_beta,
        amplification_factor,
        notes,
    })
}

/// Angles closer than this, deg, are the same sweep point.
const SAME_ANGLE_DEG: f64 = 1e-9;

/// Linear region and slopes of one coefficient against the angle in degrees.
pub fn fit_coefficient(
    source: &str,
    name: &str,
    deg: &[f64],
    c: &[f64],
    tolerance: f64,
) -> Result<SweepCoefficient> {
    if deg.len() < 3 {
        return Err(Error::Data(format!(
            "{source}: a sweep needs at least 3 points, '{name}' has {}",
            deg.len()
        )));
    }
    let (lo, hi) = c
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    let residual_limit = tolerance * (hi - lo);
    let levels = distinct_sorted(deg.iter().map(|a| a.abs()));
    if levels.len() < 2 {
        return Err(Error::Data(format!(
            "{source}: the sweep angle takes fewer than two distinct magnitudes; no slope can be \
             measured"
        )));
    }
    let Some(region) = linear_region(deg, c, &levels, residual_limit)? else {
        return Ok(SweepCoefficient {
            linear_limit_deg: None,
            points_in_linear_region: 0,
            slope_per_deg: None,
            slope_per_rad: None,
            stderr_slope_per_deg: None,
            stderr_slope_per_rad: None,
            intercept: None,
            r_squared: None,
            max_residual: None,
            residual_limit,
            large_amplitude_slope_per_deg: None,
        });
    };
    let per_rad = 180.0 / std::f64::consts::PI;
    let fit = region.fit;
    Ok(SweepCoefficient {
        linear_limit_deg: Some(region.limit_deg),
        points_in_linear_region: region.points,
        slope_per_deg: Some(fit.slopes[0]),
        slope_per_rad: Some(fit.slopes[0] * per_rad),
        stderr_slope_per_deg: Some(fit.stderr_slopes[0]),
        stderr_slope_per_rad: Some(fit.stderr_slopes[0] * per_rad),
        intercept: Some(fit.intercept),
        r_squared: Some(fit.r_squared),
        max_residual: Some(region.max_residual),
        residual_limit,
        large_amplitude_slope_per_deg: large_amplitude_slope(deg, c, region.limit_deg),
    })
}

/// The accepted linear region |angle| ≤ `limit_deg` and its straight-line fit.
struct LinearRegion {
    limit_deg: f64,
    fit: AffineFit<1>,
    max_residual: f64,
    points: usize,
}

/// The values sorted, those within [`SAME_ANGLE_DEG`] of the previous one dropped.
fn distinct_sorted(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() < SAME_ANGLE_DEG);
    v
}

/// Grows |angle| ≤ L over the magnitude `levels` while the line through the points (at least
/// three, at two distinct angles) leaves no residual above `residual_limit`; `None` when even
/// the innermost points fail.
fn linear_region(
    deg: &[f64],
    c: &[f64],
    levels: &[f64],
    residual_limit: f64,
) -> Result<Option<LinearRegion>> {
    let mut best = None;
    for &l in levels {
        let idx: Vec<usize> = (0..deg.len())
            .filter(|&i| deg[i].abs() <= l + SAME_ANGLE_DEG)
            .collect();
        let distinct = distinct_sorted(idx.iter().map(|&i| deg[i])).len();
        if idx.len() < 3 || distinct < 2 {
            continue;
        }
        let fit = AffineFit::<1>::fit(idx.len(), |k| [deg[idx[k]]], |k| c[idx[k]])?;
        let max_residual = idx
            .iter()
            .map(|&i| (c[i] - fit.intercept - fit.slopes[0] * deg[i]).abs())
            .fold(0.0, f64::max);
        if max_residual <= residual_limit {
            best = Some(LinearRegion {
                limit_deg: l,
                fit,
                max_residual,
                points: idx.len(),
            });
        } else {
            break;
        }
    }
    Ok(best)
}

/// Large-amplitude slope: the mean of each side's straight-line slope through its points with
/// |angle| ≥ `limit` (sides with fewer than two distinct angles are left out).
fn large_amplitude_slope(deg: &[f64], c: &[f64], limit: f64) -> Option<f64> {
    let mut side_slopes = Vec::new();
    for side in [-1.0, 1.0] {
        let pts: Vec<usize> = (0..deg.len())
            .filter(|&i| deg[i] * side >= limit - SAME_ANGLE_DEG && deg[i] * side > SAME_ANGLE_DEG)
            .collect();
        if distinct_sorted(pts.iter().map(|&i| deg[i])).len() >= 2 {
            side_slopes.push(line_slope(
                &pts.iter().map(|&i| deg[i]).collect::<Vec<_>>(),
                &pts.iter().map(|&i| c[i]).collect::<Vec<_>>(),
            ));
        }
    }
    if side_slopes.is_empty() {
        None
    } else {
        Some(side_slopes.iter().sum::<f64>() / side_slopes.len() as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kink_at_ten_degrees_is_found_on_a_five_degree_sweep() {
        // Cn = 0.002ψ for |ψ| ≤ 10°, slope 0.0005 beyond: the 003 ±25° / 5° sweep.
        let deg: Vec<f64> = (-5..=5).map(|k| k as f64 * 5.0).collect();
        let c: Vec<f64> = deg
            .iter()
            .map(|&a: &f64| {
                let m = a.abs().min(10.0) * 0.002 + (a.abs() - 10.0).max(0.0) * 0.0005;
                m * a.signum()
            })
            .collect();
        let r = fit_coefficient("mem", "Cn", &deg, &c, 0.02).unwrap();
        assert_eq!(r.linear_limit_deg, Some(10.0));
        assert!((r.slope_per_deg.unwrap() - 0.002).abs() < 1e-15);
        assert!((r.large_amplitude_slope_per_deg.unwrap() - 0.0005).abs() < 1e-15);
    }
}
