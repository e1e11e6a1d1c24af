//! Eigenmodes of the linearized aircraft, named from their structure, with their figures of
//! merit and the classical low-order approximations.
//!
//! Eigenvalues come from a real Schur decomposition with an iteration cap (nalgebra
//! `Schur::try_new`), eigenvectors from the null space of A − λI (complex SVD, also capped), so
//! a pathological matrix gives an error, never a hang.
//!
//! Naming (longitudinal, eigenvectors in û = u/V0, α = w/V0, q, θ): the mode whose eigenvector
//! is dominated by speed (|û| > |α|) is the phugoid, the α-dominated one the short period; with
//! two oscillatory pairs the faster is the short period. Lateral (β = v/V0, p, r, φ): the
//! oscillatory pair with the larger |β|/(|β| + |φ|) is the Dutch roll; a second oscillatory pair
//! is the coupled roll-spiral; real roots are the roll (faster) and spiral (slower) modes.

use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;

use super::linearize::Linearization;
use crate::error::{Error, Result};

/// Maximum QR iterations in the Schur and SVD decompositions.
const MAX_ITERATIONS: usize = 10_000;

/// An eigenvalue and its (unit-norm) eigenvector.
pub type EigenPair = (Complex<f64>, DVector<Complex<f64>>);

/// Eigenvalues and unit eigenvectors of a real square matrix.
pub fn eigen(a: &DMatrix<f64>) -> Result<Vec<EigenPair>> {
    let n = a.nrows();
    if a.iter().any(|v| !v.is_finite()) {
        return Err(Error::Numerical("matrix has non-finite entries".into()));
    }
    // Work on A/s with s the largest |entry|: the eigenvalues scale by s and the eigenvectors
    // not at all, and entries of order 1 keep the Schur and SVD iterations' squared norms
    // finite (entries ≳ 1e155 overflowed them, and nalgebra's SVD panicked on the NaN).
    let scale = a.amax();
    if scale == 0.0 {
        let zero = Complex::new(0.0, 0.0);
        return Ok((0..n)
            .map(|k| {
                (
                    zero,
                    DVector::from_fn(n, |i, _| Complex::new(f64::from(i == k), 0.0)),
                )
            })
            .collect());
    }
    let a = a / scale;
    let schur = nalgebra::linalg::Schur::try_new(a.clone(), f64::EPSILON, MAX_ITERATIONS)
        .ok_or_else(|| {
            Error::Numerical(format!(
                "eigenvalue iteration did not converge in {MAX_ITERATIONS} iterations"
            ))
        })?;
    let values = schur.complex_eigenvalues();
    let ac: DMatrix<Complex<f64>> = a.map(|v| Complex::new(v, 0.0));
    let mut out = Vec::with_capacity(n);
    for lambda in values.iter() {
        if !(lambda.re.is_finite() && lambda.im.is_finite()) {
            return Err(Error::Numerical("an eigenvalue is not finite".into()));
        }
        let m = &ac - DMatrix::<Complex<f64>>::identity(n, n) * *lambda;
        let svd = nalgebra::linalg::SVD::try_new(m, false, true, f64::EPSILON, MAX_ITERATIONS)
            .ok_or_else(|| {
                Error::Numerical("eigenvector (SVD) iteration did not converge".into())
            })?;
        // Invariant: v_t was requested above, so it is present.
        let v_t = svd.v_t.expect("SVD computed with v_t");
        let k = (0..n)
            .min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]))
            .unwrap_or(0);
        let v: DVector<Complex<f64>> = DVector::from_fn(n, |i, _| v_t[(k, i)].conj());
        let lambda = *lambda * scale;
        if !(lambda.re.is_finite() && lambda.im.is_finite()) {
            return Err(Error::Numerical(format!(
                "an eigenvalue overflows (matrix entries up to {scale:e})"
            )));
        }
        out.push((lambda, v));
    }
    Ok(out)
}

/// Mode names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModeName {
    /// Longitudinal short period (α, q).
    ShortPeriod,
    /// Longitudinal phugoid (u, θ).
    Phugoid,
    /// Lateral Dutch roll (β, r, φ).
    DutchRoll,
    /// Roll subsidence.
    Roll,
    /// Spiral mode.
    Spiral,
    /// Coupled roll-spiral oscillation (replaces roll and spiral).
    RollSpiral,
}

impl ModeName {
    /// The snake-case name used in outputs.
    pub fn as_str(&self) -> &'static str {
        match self {
            ModeName::ShortPeriod => "short_period",
            ModeName::Phugoid => "phugoid",
            ModeName::DutchRoll => "dutch_roll",
            ModeName::Roll => "roll",
            ModeName::Spiral => "spiral",
            ModeName::RollSpiral => "roll_spiral",
        }
    }
}

/// One named mode: one real eigenvalue, one complex pair, or two real eigenvalues of an
/// over-damped (or divergent) second-order mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    /// Mode name.
    pub name: ModeName,
    /// Eigenvalues as [re, im], 1/s.
    pub eigenvalues: Vec<[f64; 2]>,
    /// Natural frequency ωn, rad/s (second-order modes; `None` for a single real root).
    pub natural_frequency_rad_s: Option<f64>,
    /// Damping ratio ζ (second-order modes).
    pub damping_ratio: Option<f64>,
    /// Damped period 2π/ωd, s (oscillatory modes).
    pub period_s: Option<f64>,
    /// Time to half amplitude ln2/|σ|, s (stable modes, slowest root).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_to_half_s: Option<f64>,
    /// Time to double amplitude ln2/σ, s (unstable modes, fastest-growing root).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_to_double_s: Option<f64>,
    /// Time constant 1/|σ| of the slowest (stable) or fastest-growing (unstable) root, s.
    pub time_constant_s: Option<f64>,
    /// All eigenvalues in the left half-plane.
    pub stable: bool,
    /// Names of the eigenvector components.
    pub eigenvector_states: Vec<String>,
    /// Eigenvectors (one per eigenvalue) as [re, im] components in scaled states (velocities
    /// divided by V0), normalised so the largest component is 1.
    pub eigenvectors: Vec<Vec<[f64; 2]>>,
}

impl Mode {
    fn new(
        name: ModeName,
        eigs: &[(Complex<f64>, DVector<Complex<f64>>)],
        states: &[&str],
    ) -> Mode {
        let eigenvalues: Vec<[f64; 2]> = eigs.iter().map(|e| [e.0.re, e.0.im]).collect();
        let stable = eigs.iter().all(|e| e.0.re < 0.0);
        let (mut wn, mut zeta, mut period) = (None, None, None);
        if eigs.len() == 2 {
            let (l1, l2) = (eigs[0].0, eigs[1].0);
            // (s − λ1)(s − λ2) = s² + 2ζωn s + ωn²: ωn² = λ1λ2, 2ζωn = −(λ1 + λ2).
            let prod = (l1 * l2).re;
            if prod > 0.0 {
                let w = prod.sqrt();
                wn = Some(w);
                zeta = Some(-(l1 + l2).re / (2.0 * w));
            }
            if l1.im != 0.0 {
                period = Some(2.0 * std::f64::consts::PI / l1.im.abs());
            }
        }
        // The root that governs the envelope: the largest real part.
        let sigma = eigs
            .iter()
            .map(|e| e.0.re)
            .fold(f64::NEG_INFINITY, f64::max);
        let ln2 = std::f64::consts::LN_2;
        let (half, double) = if sigma < 0.0 {
            (Some(ln2 / -sigma), None)
        } else if sigma > 0.0 {
            (None, Some(ln2 / sigma))
        } else {
            (None, None)
        };
        let time_constant = (sigma != 0.0).then(|| 1.0 / sigma.abs());
        let eigenvectors = eigs
            .iter()
            .map(|e| {
                let big =
                    e.1.iter()
                        .copied()
                        .max_by(|a, b| a.norm().total_cmp(&b.norm()))
                        .unwrap_or(Complex::new(1.0, 0.0));
                e.1.iter()
                    .map(|c| {
                        let z = c / big;
                        [z.re, z.im]
                    })
                    .collect()
            })
            .collect();
        Mode {
            name,
            eigenvalues,
            natural_frequency_rad_s: wn,
            damping_ratio: zeta,
            period_s: period,
            time_to_half_s: half,
            time_to_double_s: double,
            time_constant_s: time_constant,
            stable,
            eigenvector_states: states.iter().map(|s| s.to_string()).collect(),
            eigenvectors,
        }
    }

    /// The eigenvalue with non-negative imaginary part (or the first).
    pub fn eigenvalue(&self) -> Complex<f64> {
        let e = self
            .eigenvalues
            .iter()
            .find(|e| e[1] >= 0.0)
            .unwrap_or(&self.eigenvalues[0]);
        Complex::new(e[0], e[1])
    }

    /// |component a| / |component b| of the first eigenvector (e.g. |φ/β| of the Dutch roll).
    pub fn amplitude_ratio(&self, a: &str, b: &str) -> Option<f64> {
        let ia = self.eigenvector_states.iter().position(|s| s == a)?;
        let ib = self.eigenvector_states.iter().position(|s| s == b)?;
        let v = self.eigenvectors.first()?;
        let (za, zb) = (v[ia][0].hypot(v[ia][1]), v[ib][0].hypot(v[ib][1]));
        (zb > 0.0).then(|| za / zb)
    }
}

/// A low-order approximation of one mode and its error against the full model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Approximation {
    /// Which mode.
    pub mode: ModeName,
    /// How it is built.
    pub model: String,
    /// Its eigenvalues [re, im], 1/s.
    pub eigenvalues: Vec<[f64; 2]>,
    /// ωn of the approximation, rad/s (second order), or |λ| (first order).
    pub natural_frequency_rad_s: Option<f64>,
    /// ζ of the approximation (second order).
    pub damping_ratio: Option<f64>,
    /// (approx − full)/full of ωn (or of |λ| for the roll mode).
    pub frequency_error: Option<f64>,
    /// (approx − full)/full of ζ.
    pub damping_error: Option<f64>,
}

/// All modes of a linearization with the approximations.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModalAnalysis {
    /// Longitudinal then lateral modes.
    pub modes: Vec<Mode>,
    /// Short-period, phugoid, Dutch-roll (and roll) approximations.
    pub approximations: Vec<Approximation>,
}

impl ModalAnalysis {
    /// The mode of a given name, if present.
    pub fn mode(&self, name: ModeName) -> Option<&Mode> {
        self.modes.iter().find(|m| m.name == name)
    }
}

type Eig = EigenPair;

/// Splits eigenpairs into complex pairs (upper-half-plane member first) and real roots.
fn split(eigs: Vec<Eig>) -> (Vec<[Eig; 2]>, Vec<Eig>) {
    let mut pairs = Vec::new();
    let mut reals = Vec::new();
    for e in eigs {
        if e.0.im.abs() <= 1e-12 * (1.0 + e.0.norm()) {
            // A real eigenvalue's null vector is real up to a phase: remove the phase.
            let phase =
                e.1.iter()
                    .max_by(|a, b| a.norm().total_cmp(&b.norm()))
                    .map(|c| c / c.norm())
                    .unwrap_or(Complex::new(1.0, 0.0));
            reals.push((Complex::new(e.0.re, 0.0), e.1.map(|c| c / phase)));
        } else if e.0.im > 0.0 {
            // Partner: the conjugate eigenvector of the conjugate eigenvalue.
            let conj = (e.0.conj(), e.1.map(|c| c.conj()));
            pairs.push([e, conj]);
        }
    }
    (pairs, reals)
}

/// Scales velocity components by 1/V0 so eigenvector entries are comparable angles.
fn scaled(eigs: Vec<Eig>, velocity_rows: &[usize], v0: f64) -> Vec<Eig> {
    eigs.into_iter()
        .map(|(l, mut v)| {
            for &r in velocity_rows {
                v[r] /= v0;
            }
            let n = v.norm();
            (l, v / Complex::new(n, 0.0))
        })
        .collect()
}

fn fraction(v: &DVector<Complex<f64>>, a: usize, b: usize) -> f64 {
    let (x, y) = (v[a].norm(), v[b].norm());
    x / (x + y).max(1e-300)
}

/// Names the four longitudinal eigenpairs (states û, α, q, θ).
fn name_longitudinal(eigs: Vec<Eig>) -> Result<Vec<Mode>> {
    const STATES: [&str; 4] = ["u/V0", "alpha", "q", "theta"];
    let speed = |v: &DVector<Complex<f64>>| fraction(v, 0, 1);
    let (mut pairs, mut reals) = split(eigs);
    let mut modes = Vec::new();
    match (pairs.len(), reals.len()) {
        (2, 0) => {
            pairs.sort_by(|a, b| b[0].0.norm().total_cmp(&a[0].0.norm()));
            modes.push(Mode::new(ModeName::ShortPeriod, &pairs[0], &STATES));
            modes.push(Mode::new(ModeName::Phugoid, &pairs[1], &STATES));
        }
        (1, 2) => {
            let pair_is_phugoid = speed(&pairs[0][0].1) > 0.5;
            let (pn, rn) = if pair_is_phugoid {
                (ModeName::Phugoid, ModeName::ShortPeriod)
            } else {
                (ModeName::ShortPeriod, ModeName::Phugoid)
            };
            let p = Mode::new(pn, &pairs[0], &STATES);
            let r = Mode::new(rn, &reals, &STATES);
            if pair_is_phugoid {
                modes.extend([r, p]);
            } else {
                modes.extend([p, r]);
            }
        }
        (0, 4) => {
            reals.sort_by(|a, b| speed(&a.1).total_cmp(&speed(&b.1)));
            modes.push(Mode::new(ModeName::ShortPeriod, &reals[0..2], &STATES));
            modes.push(Mode::new(ModeName::Phugoid, &reals[2..4], &STATES));
        }
        (p, r) => {
            return Err(Error::Numerical(format!(
                "longitudinal model has {p} complex pairs and {r} real roots; expected 4 roots"
            )));
        }
    }
    Ok(modes)
}

/// Names the four lateral eigenpairs (states β, p, r, φ).
fn name_lateral(eigs: Vec<Eig>) -> Result<Vec<Mode>> {
    const STATES: [&str; 4] = ["beta", "p", "r", "phi"];
    let sideslip = |v: &DVector<Complex<f64>>| fraction(v, 0, 3);
    let by_speed = |a: &Eig, b: &Eig| b.0.norm().total_cmp(&a.0.norm());
    let (mut pairs, mut reals) = split(eigs);
    let mut modes = Vec::new();
    match (pairs.len(), reals.len()) {
        (1, 2) => {
            reals.sort_by(by_speed);
            modes.push(Mode::new(ModeName::DutchRoll, &pairs[0], &STATES));
            modes.push(Mode::new(ModeName::Roll, &reals[0..1], &STATES));
            modes.push(Mode::new(ModeName::Spiral, &reals[1..2], &STATES));
        }
        (2, 0) => {
            pairs.sort_by(|a, b| sideslip(&b[0].1).total_cmp(&sideslip(&a[0].1)));
            modes.push(Mode::new(ModeName::DutchRoll, &pairs[0], &STATES));
            modes.push(Mode::new(ModeName::RollSpiral, &pairs[1], &STATES));
        }
        (0, 4) => {
            reals.sort_by(|a, b| sideslip(&b.1).total_cmp(&sideslip(&a.1)));
            let mut rest = reals.split_off(2);
            rest.sort_by(by_speed);
            modes.push(Mode::new(ModeName::DutchRoll, &reals, &STATES));
            modes.push(Mode::new(ModeName::Roll, &rest[0..1], &STATES));
            modes.push(Mode::new(ModeName::Spiral, &rest[1..2], &STATES));
        }
        (p, r) => {
            return Err(Error::Numerical(format!(
                "lateral model has {p} complex pairs and {r} real roots; expected 4 roots"
            )));
        }
    }
    Ok(modes)
}

fn second_order(l: &[Complex<f64>]) -> (Option<f64>, Option<f64>) {
    if l.len() != 2 {
        return (None, None);
    }
    let prod = (l[0] * l[1]).re;
    if prod <= 0.0 {
        return (None, None);
    }
    let w = prod.sqrt();
    (Some(w), Some(-(l[0] + l[1]).re / (2.0 * w)))
}

fn rel_err(approx: Option<f64>, full: Option<f64>) -> Option<f64> {
    match (approx, full) {
        (Some(a), Some(f)) if f != 0.0 => Some((a - f) / f),
        _ => None,
    }
}

fn approximation(
    mode: ModeName,
    model: &str,
    eigs: Vec<Complex<f64>>,
    full: Option<&Mode>,
) -> Approximation {
    let (wn, zeta) = second_order(&eigs);
    let (wn, zeta) = if eigs.len() == 1 {
        (Some(eigs[0].norm()), None)
    } else {
        (wn, zeta)
    };
    let full_wn = full.and_then(|m| {
        if m.eigenvalues.len() == 1 {
            Some(m.eigenvalue().norm())
        } else {
            m.natural_frequency_rad_s
        }
    });
    Approximation {
        mode,
        model: model.to_string(),
        eigenvalues: eigs.iter().map(|c| [c.re, c.im]).collect(),
        natural_frequency_rad_s: wn,
        damping_ratio: zeta,
        frequency_error: rel_err(wn, full_wn),
        damping_error: rel_err(zeta, full.and_then(|m| m.damping_ratio)),
    }
}

fn eigenvalues_of(a: DMatrix<f64>) -> Result<Vec<Complex<f64>>> {
    Ok(eigen(&a)?.into_iter().map(|e| e.0).collect())
}

/// Quadratic roots of s² + b s + c.
fn quadratic(b: f64, c: f64) -> Vec<Complex<f64>> {
    let disc = Complex::new(b * b - 4.0 * c, 0.0).sqrt();
    vec![(-b + disc) / 2.0, (-b - disc) / 2.0]
}

/// Named modes of a longitudinal matrix on (u, w, q, θ) and a lateral matrix on (v, p, r, φ),
/// velocities in any unit consistent with `v0` (eigenvectors are reported with velocities
/// divided by `v0`: û, α ≈ w/V0, β ≈ v/V0).
pub fn name_modes(long: &DMatrix<f64>, lat: &DMatrix<f64>, v0: f64) -> Result<Vec<Mode>> {
    if long.shape() != (4, 4) || lat.shape() != (4, 4) {
        return Err(Error::InvalidInput(format!(
            "mode naming needs 4×4 longitudinal and lateral matrices, got {:?} and {:?}",
            long.shape(),
            lat.shape()
        )));
    }
    let mut modes = name_longitudinal(scaled(eigen(long)?, &[0, 1], v0))?;
    modes.extend(name_lateral(scaled(eigen(lat)?, &[0], v0))?);
    Ok(modes)
}

/// Eigenmodes and approximations of a linearization.
pub fn analyse(lin: &Linearization) -> Result<ModalAnalysis> {
    let v0 = lin.reference.speed;
    // Longitudinal 4×4 on (u, w, q, θ): engine states, appended after θ, are driven by the
    // throttle and themselves only (a power lag), so A is block-triangular and their roots
    // are separate from the airframe's.
    let long_owned = lin.longitudinal.a.view((0, 0), (4, 4)).into_owned();
    let long = &long_owned;
    // Lateral 4×4 on (v, p, r, φ): ψ does not feed back and only adds a root at 0.
    let lat4 = lin.lateral.a.view((0, 0), (4, 4)).into_owned();
    let modes = name_modes(long, &lat4, v0)?;

    let find = |n: ModeName| modes.iter().find(|m| m.name == n);
    let d = &lin.derivatives;
    let mut approximations = Vec::new();
    // Short period: the (w, q) block of the full matrix (constant speed, θ and u frozen).
    let sp = DMatrix::from_fn(2, 2, |i, j| long[(i + 1, j + 1)]);
    approximations.push(approximation(
        ModeName::ShortPeriod,
        "2-DOF (w, q) block at constant speed",
        eigenvalues_of(sp)?,
        find(ModeName::ShortPeriod),
    ));
    // Phugoid (Nelson eq. 4.xx, after Lanchester): s² − Xu s − Zu g/U0 = 0.
    let g = crate::atmosphere::G0;
    approximations.push(approximation(
        ModeName::Phugoid,
        "2-DOF (u, θ) at constant α: s² − Xu s − Zu g/U0 = 0",
        quadratic(-d.Xu, -d.Zu * g / lin.reference.u0),
        find(ModeName::Phugoid),
    ));
    // Dutch roll: the (v, r) block (the V-tail thesis's 2-DOF model, β = v/V0, no roll).
    let dr = DMatrix::from_fn(2, 2, |i, j| lat4[([0, 2][i], [0, 2][j])]);
    approximations.push(approximation(
        ModeName::DutchRoll,
        "2-DOF (β, r) sideslip-yaw model",
        eigenvalues_of(dr)?,
        find(ModeName::DutchRoll),
    ));
    // Roll subsidence: single-DOF ṗ = L'p p.
    approximations.push(approximation(
        ModeName::Roll,
        "1-DOF ṗ = L'p p",
        vec![Complex::new(d.Lp_primed, 0.0)],
        find(ModeName::Roll),
    ));
    Ok(ModalAnalysis {
        modes,
        approximations,
    })
}
