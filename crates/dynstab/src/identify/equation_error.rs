//! Time-domain equation error: each measured coefficient ([`super::coefficients`]) regressed
//! on the regressors of its free derivatives by ordinary least squares (Klein & Morelli,
//! *Aircraft System Identification*, AIAA 2006, ch. 5).
//!
//! Per coefficient of the structure's axes (CL, CD, Cm and/or CY, Cl, Cn):
//! z = C_measured − Σ_fixed θ_j x_j (the a-priori values of the fixed derivatives times their
//! regressors; with a polar drag, CD's fixed part is CL_qs²/(πeAR) with the measured lift less
//! its a-priori α̇ term, and the linear drag derivatives, which the polar ignores, are not
//! subtracted), and z = X θ + v over the free derivatives (intercepts CL0, CD0, Cm0 regress on
//! 1), solved by SVD of the column-scaled X.
//!
//! Residuals of equation error are coloured (model error, differentiated noise), so
//! s²(XᵀX)⁻¹ understates the errors. The standard errors reported are Morelli's corrected ones
//! (Morelli, "Practical aspects of the equation-error method for aircraft parameter
//! estimation", AIAA 2006-6144; Klein & Morelli eq. 5.92):
//!   Cov(θ̂) = (XᵀX)⁻¹ [Σ_i Σ_j x(i) R̂_vv(i − j) x(j)ᵀ] (XᵀX)⁻¹,
//!   R̂_vv(k) = (1/N) Σ_i v(i) v(i + k),
//! with the lags truncated at [`lag_limit`]: where the residual autocorrelation has stayed
//! inside the ±2/√N band of white noise for [`QUIET_LAGS`] consecutive lags (the estimate
//! beyond is noise, and summing it only adds variance), and at most N·[`MAX_LAG_FRACTION`],
//! tapered by the Bartlett weights
//! 1 − k/(K + 1) (Newey & West, Econometrica 55, 1987) so that the truncated sum stays
//! positive semidefinite (an untapered truncation can give negative variances when the
//! residuals are differentiated noise). [`Covariance::Ordinary`] gives the
//! uncorrected s²(XᵀX)⁻¹, s² = vᵀv/(N − n).

use nalgebra::{DMatrix, DVector};

use super::coefficients::{MeasuredCoefficients, measured_coefficients, regressor_of};
use super::statistics::{correlation, output_fit, separation_warnings};
use super::{
    Axes, FlightRecord, Identification, Method, ModelStructure, OutputFit, ParameterEstimate,
    check_excitation, coefficient_of,
};
use crate::aero::LinearDerivatives;
use crate::aero::derivatives::{BETADOT_NAMES, DERIVATIVE_NAMES, DragModel};
use crate::aircraft::Aircraft;
use crate::error::{Error, Result};

/// Consecutive insignificant residual autocorrelations after which the lag sum of the
/// corrected covariance stops.
pub const QUIET_LAGS: usize = 20;

/// Which covariance the standard errors come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Covariance {
    /// Corrected for coloured residuals (Morelli): the default.
    #[default]
    Coloured,
    /// s²(XᵀX)⁻¹, valid for white residuals only.
    Ordinary,
}

/// The coefficients of `axes`, in order.
pub fn coefficients_of(axes: Axes) -> Vec<&'static str> {
    let mut c = Vec::new();
    if axes.longitudinal() {
        c.extend(["CL", "CD", "Cm"]);
    }
    if axes.lateral() {
        c.extend(["CY", "Cl", "Cn"]);
    }
    c
}

/// Every derivative of one coefficient (`[aero]` keys).
pub(crate) fn derivatives_of(coefficient: &str) -> impl Iterator<Item = &'static str> + '_ {
    DERIVATIVE_NAMES
        .iter()
        .chain(BETADOT_NAMES)
        .copied()
        .filter(move |n| coefficient_of(n) == Some(coefficient))
}

/// Whether a fixed derivative enters the model of its coefficient (a polar drag ignores the
/// linear drag derivatives).
pub(crate) fn in_model(a_priori: &LinearDerivatives, name: &str) -> bool {
    !(coefficient_of(name) == Some("CD")
        && name != "CD0"
        && matches!(a_priori.drag_model(), DragModel::Polar { .. }))
}

/// The part of a measured coefficient the fixed derivatives explain, at every sample.
pub(crate) fn fixed_part(
    coefficient: &str,
    measured: &MeasuredCoefficients,
    structure: &ModelStructure,
) -> Vec<f64> {
    let a = &structure.a_priori;
    let n = measured.lift.len();
    let mut part = vec![0.0; n];
    for name in derivatives_of(coefficient) {
        if structure.free.iter().any(|f| f == name) || !in_model(a, name) {
            continue;
        }
        let value = a.get(name).unwrap_or(0.0);
        if value == 0.0 {
            continue;
        }
        match regressor_of(name).and_then(|r| measured.regressors.get(r)) {
            Some(x) => part.iter_mut().zip(x).for_each(|(p, x)| *p += value * x),
            None => part.iter_mut().for_each(|p| *p += value),
        }
    }
    if coefficient == "CD"
        && let DragModel::Polar {
            oswald,
            aspect_ratio,
        } = a.drag_model()
    {
        let k = 1.0 / (std::f64::consts::PI * oswald * aspect_ratio);
        for (i, p) in part.iter_mut().enumerate() {
            // The polar uses the quasi-steady lift (without the α̇ term).
            let cl = measured.lift[i] - a.CL_alphadot * measured.regressors.alphadot_hat[i];
            *p += k * cl * cl;
        }
    }
    part
}

/// Cautions for free derivatives the a-priori model does not use.
pub(crate) fn model_warnings(structure: &ModelStructure) -> Vec<String> {
    structure
        .free
        .iter()
        .filter(|n| !in_model(&structure.a_priori, n))
        .map(|n| {
            format!(
                "{n} is identified, but the a-priori drag is a polar (oswald, aspect_ratio), \
                 which ignores it: the identified model is CD0 + {n}·x + CL²/(πeAR), and the \
                 aircraft file's polar will not use it"
            )
        })
        .collect()
}

/// An ordinary least-squares solution.
pub(crate) struct LeastSquares {
    /// θ̂.
    pub theta: DVector<f64>,
    /// (XᵀX)⁻¹.
    pub inverse: DMatrix<f64>,
    /// Residuals z − Xθ̂.
    pub residuals: DVector<f64>,
}

/// Solves z = Xθ by SVD of the column-scaled X. A rank-deficient X (a free derivative whose
/// regressor is zero, or a combination of others) is an error naming the parameters involved.
pub(crate) fn least_squares(
    x: &DMatrix<f64>,
    z: &DVector<f64>,
    names: &[&str],
    what: &str,
) -> Result<LeastSquares> {
    let (m, n) = x.shape();
    if m <= n {
        return Err(Error::Data(format!(
            "{what}: {m} equations cannot determine {n} parameters ({}) with error estimates",
            names.join(", ")
        )));
    }
    let scale: Vec<f64> = (0..n)
        .map(|j| {
            let s = x.column(j).norm();
            if s > 0.0 { s } else { 1.0 }
        })
        .collect();
    let mut xs = x.clone();
    for (j, s) in scale.iter().enumerate() {
        xs.column_mut(j).unscale_mut(*s);
    }
    let svd = xs.svd(true, true);
    let (Some(u), Some(vt)) = (svd.u.as_ref(), svd.v_t.as_ref()) else {
        return Err(Error::Numerical(format!("{what}: the SVD failed")));
    };
    let sv = &svd.singular_values;
    let smax = sv.max();
    let tolerance = 1e-9 * smax.max(f64::MIN_POSITIVE);
    if let Some(k) = (0..n).find(|&k| sv[k] <= tolerance) {
        // The null vector's largest components name the dependent parameters.
        let null = vt.row(k);
        let big: Vec<&str> = (0..n)
            .filter(|&j| null[j].abs() > 0.1)
            .map(|j| names[j])
            .collect();
        return Err(Error::Data(format!(
            "{what}: the record does not determine {} (their regressors are zero or linearly \
             dependent); fix some of them (--fix) or fly inputs that excite them independently",
            big.join(", ")
        )));
    }
    let uz = u.transpose() * z;
    let mut theta_s = DVector::zeros(n);
    let mut inverse_s = DMatrix::zeros(n, n);
    for k in 0..n {
        let vk = vt.row(k).transpose();
        theta_s += &vk * (uz[k] / sv[k]);
        inverse_s += &vk * vk.transpose() / (sv[k] * sv[k]);
    }
    let theta = DVector::from_fn(n, |j, _| theta_s[j] / scale[j]);
    let inverse = DMatrix::from_fn(n, n, |i, j| inverse_s[(i, j)] / (scale[i] * scale[j]));
    let residuals = z - x * &theta;
    Ok(LeastSquares {
        theta,
        inverse,
        residuals,
    })
}

/// Largest lag of the residual autocorrelation sum, as a fraction of the record's samples.
/// Each autocorrelation estimate has a standard error of about 1/√N whatever its lag, so the
/// tapered sum's variance grows as K/N while the truncation bias falls as 1/K (Newey & West
/// 1987: K must grow more slowly than N); beyond N/10 an estimate rests on so few
/// independent products that it adds noise, not information (Box & Jenkins advise lags well
/// under N/4). The cap also bounds the cost at O(N²/10) per equation instead of O(N²).
pub const MAX_LAG_FRACTION: f64 = 0.1;

/// The last lag of the residual autocorrelation sum: where |ρ(k)| has stayed under 2/√N for
/// [`QUIET_LAGS`] consecutive lags, at most N·[`MAX_LAG_FRACTION`].
pub fn lag_limit(residuals: &[f64]) -> usize {
    let n = residuals.len();
    let r0: f64 = residuals.iter().map(|v| v * v).sum();
    if n < 2 || r0 == 0.0 {
        return 0;
    }
    let cap = ((n as f64 * MAX_LAG_FRACTION) as usize).max(1);
    let band = 2.0 / (n as f64).sqrt();
    let mut quiet = 0;
    for k in 1..=cap.min(n - 1) {
        let rk: f64 = (k..n).map(|i| residuals[i] * residuals[i - k]).sum();
        if (rk / r0).abs() < band {
            quiet += 1;
            if quiet >= QUIET_LAGS {
                return k - QUIET_LAGS;
            }
        } else {
            quiet = 0;
        }
    }
    cap.min(n - 1)
}

/// Xᵀ R̂ X, R̂ the N×N Toeplitz matrix of the residuals' autocorrelation
/// R̂(k) = (1/N) Σ_i v(i) v(i + k) up to [`lag_limit`], Bartlett-tapered by 1 − k/(K + 1):
/// the middle of Morelli's sandwich covariance, shared by the equation-error and the
/// compatibility bounds. R̂X is formed column by column (O(N·K) each: R̂ is banded), then
/// Xᵀ(R̂X) in O(N·p²): O(N·K·p + N·p²) in all, never the O(N²·p²) double sum.
pub(crate) fn coloured_middle(x: &DMatrix<f64>, residuals: &[f64]) -> DMatrix<f64> {
    let v = residuals;
    let (n, p) = x.shape();
    let lags = lag_limit(v).min(n.saturating_sub(1));
    let r: Vec<f64> = (0..=lags)
        .map(|k| {
            let taper = 1.0 - k as f64 / (lags as f64 + 1.0);
            taper * (k..n).map(|i| v[i] * v[i - k]).sum::<f64>() / n as f64
        })
        .collect();
    let mut rx = DMatrix::zeros(n, p);
    for j in 0..p {
        let col = x.column(j);
        let mut out = rx.column_mut(j);
        for i in 0..n {
            out[i] = r[0] * col[i];
        }
        for (k, rk) in r.iter().enumerate().skip(1) {
            for i in k..n {
                // R̂ is symmetric: lag k couples i and i − k both ways.
                out[i] += rk * col[i - k];
                out[i - k] += rk * col[i];
            }
        }
    }
    x.transpose() * rx
}

/// Morelli's covariance (XᵀX)⁻¹ Xᵀ R̂ X (XᵀX)⁻¹ ([`coloured_middle`]).
fn coloured_covariance(x: &DMatrix<f64>, ls: &LeastSquares) -> DMatrix<f64> {
    let middle = coloured_middle(x, ls.residuals.as_slice());
    &ls.inverse * middle * &ls.inverse
}

/// [`identify_with`] with the corrected covariance.
pub fn identify(
    record: &FlightRecord,
    aircraft: &Aircraft,
    structure: &ModelStructure,
) -> Result<Identification> {
    identify_with(record, aircraft, structure, Covariance::Coloured)
}

/// One equation's free parameters, estimates and covariance.
struct EquationResult {
    indices: Vec<usize>,
    theta: DVector<f64>,
    covariance: DMatrix<f64>,
    fit: OutputFit,
}

/// Fits one coefficient's free derivatives.
fn fit_equation(
    coefficient: &str,
    measured: &MeasuredCoefficients,
    structure: &ModelStructure,
    covariance: Covariance,
) -> Result<Option<EquationResult>> {
    let free = structure.free_of(coefficient);
    if free.is_empty() {
        return Ok(None);
    }
    // Invariant: coefficient is one of the six names `coefficient` knows.
    let c = measured.coefficient(coefficient).unwrap_or(&[]);
    let fixed = fixed_part(coefficient, measured, structure);
    let n = c.len();
    let z = DVector::from_fn(n, |i, _| c[i] - fixed[i]);
    let x = DMatrix::from_fn(n, free.len(), |i, j| {
        regressor_of(free[j].1)
            .and_then(|r| measured.regressors.get(r))
            .map_or(1.0, |x| x[i])
    });
    let names: Vec<&str> = free.iter().map(|f| f.1).collect();
    let ls = least_squares(&x, &z, &names, &format!("equation error, {coefficient}"))?;
    let cov = match covariance {
        Covariance::Coloured => coloured_covariance(&x, &ls),
        Covariance::Ordinary => {
            let s2 = ls.residuals.norm_squared() / (n - free.len()) as f64;
            &ls.inverse * s2
        }
    };
    let fit = output_fit(coefficient, "1", c, ls.residuals.as_slice());
    Ok(Some(EquationResult {
        indices: free.iter().map(|f| f.0).collect(),
        theta: ls.theta,
        covariance: cov,
        fit,
    }))
}

/// Equation-error identification of the structure's free derivatives (module documentation),
/// with the standard errors of `covariance`.
pub fn identify_with(
    record: &FlightRecord,
    aircraft: &Aircraft,
    structure: &ModelStructure,
    covariance: Covariance,
) -> Result<Identification> {
    structure.validate()?;
    check_excitation(record, structure)?;
    let measured = measured_coefficients(record, aircraft)?;
    let mut results = Vec::new();
    for c in coefficients_of(structure.axes) {
        if let Some(r) = fit_equation(c, &measured, structure, covariance)? {
            results.push(r);
        }
    }
    let mut warnings = measured.notes.clone();
    warnings.extend(model_warnings(structure));
    Ok(assemble(
        Method::EquationError,
        structure,
        results
            .into_iter()
            .map(|r| (r.indices, r.theta, r.covariance, r.fit))
            .collect(),
        warnings,
    ))
}

/// One equation's result for [`assemble`]: the free parameters' indices in the structure,
/// their estimates, their covariance and the equation's fit.
pub(crate) type EquationFit = (Vec<usize>, DVector<f64>, DMatrix<f64>, OutputFit);

/// The [`Identification`] of per-equation results: estimates in the structure's order, the
/// block-diagonal correlation, the fits and the separation warnings after `warnings`.
pub(crate) fn assemble(
    method: Method,
    structure: &ModelStructure,
    results: Vec<EquationFit>,
    mut warnings: Vec<String>,
) -> Identification {
    // Positions of the estimated parameters in the structure's order.
    let mut order: Vec<usize> = results.iter().flat_map(|r| r.0.clone()).collect();
    order.sort_unstable();
    let pos = |i: usize| order.iter().position(|&o| o == i).unwrap_or(0);
    let np = order.len();
    let mut cov = DMatrix::zeros(np, np);
    let mut estimates: Vec<Option<ParameterEstimate>> = vec![None; np];
    let mut fits = Vec::new();
    for (indices, theta, c, fit) in results {
        for (a, &i) in indices.iter().enumerate() {
            for (b, &j) in indices.iter().enumerate() {
                cov[(pos(i), pos(j))] = c[(a, b)];
            }
            let name = &structure.free[i];
            estimates[pos(i)] = Some(ParameterEstimate {
                name: name.clone(),
                value: theta[a],
                standard_error: c[(a, a)].max(0.0).sqrt(),
                a_priori: structure.a_priori.get(name).unwrap_or(0.0),
            });
        }
        fits.push(fit);
    }
    let estimates: Vec<ParameterEstimate> = estimates.into_iter().flatten().collect();
    let correlation = correlation(&cov);
    warnings.extend(separation_warnings(&estimates, &correlation));
    Identification {
        method,
        estimates,
        correlation,
        fits,
        iterations: 1,
        warnings,
        responses: Vec::new(),
    }
}
