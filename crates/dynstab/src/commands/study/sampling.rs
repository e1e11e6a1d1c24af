//! How a design study chooses its cases: the full factorial grid, the Latin hypercube and
//! Monte Carlo, and the distributions a sampled parameter is drawn from.
//!
//! Everything here is pure numerics: no plan parsing, no I/O. A study samples *unit points*
//! `u ∈ (0, 1)^d`, one coordinate per sampled parameter in plan order, and maps coordinate `j`
//! through its parameter's inverse CDF, [`Distribution::quantile`]. A Latin hypercube is
//! therefore stratified in probability whatever the distribution (uniform, normal, truncated
//! normal).
//!
//! # Reproducibility: how a seed becomes the points
//!
//! The same `(n, d, seed)` gives the same unit points, bit for bit, on every machine, with any
//! thread count, and in every future build that keeps this algorithm (the points are computed
//! with integer arithmetic and single IEEE 754 operations, which are correctly rounded and so
//! the same everywhere). The algorithm is part of the interface:
//!
//! * **Generator.** ChaCha with 8 rounds (D. J. Bernstein, *ChaCha, a variant of Salsa20*,
//!   2008), as `rand_chacha::ChaCha8Rng`: the 256-bit key is the seed's 8 bytes in
//!   little-endian order followed by 24 zero bytes; state words 12–13 are a 64-bit block counter
//!   starting at 0, words 14–15 the 64-bit stream number. Dimension `j` (0-based, the `j`-th
//!   sampled parameter in plan order) uses its own stream, number `j`. A stream's output is the
//!   16 words of block 0, then of block 1, …; one 64-bit draw is two consecutive words, the
//!   first as the low half. (A test checks `rand_chacha` against an independent
//!   implementation of this definition.)
//! * **Unit number** from a draw `x`: `(2·⌊x / 2¹²⌋ + 1) · 2⁻⁵³`, an odd multiple of 2⁻⁵³: one
//!   of 2⁵² equally likely values, the smallest 2⁻⁵³ and the largest 1 − 2⁻⁵³, never 0 or 1
//!   (where quantiles are infinite), and symmetric about ½.
//! * **Integer below `m`**: draw `x`; while `x < 2⁶⁴ mod m` draw again; the result is `x mod m`
//!   (exactly uniform).
//! * **Monte Carlo**: coordinate `j` of point `i` is the unit number of the `i`-th draw of
//!   stream `j`.
//! * **Latin hypercube**: for each dimension `j`, from stream `j`: first a permutation `π` of
//!   `0..n` by Durstenfeld's Fisher–Yates shuffle — start from the identity and for
//!   `k = n−1, n−2, …, 1` swap `π[k]` with `π[r]`, `r` the next integer below `k + 1` — then,
//!   for `i = 0, 1, …, n−1`, the next unit number `v` gives point `i` the coordinate
//!   `(π[i] + v) / n` (in `f64`; should rounding carry it onto `(π[i] + 1) / n` it is replaced
//!   by the largest double below that, so it stays in its stratum).
//!
//! Consequences: a parameter's column depends only on `(seed, j, n)`, so appending a sampled
//! parameter leaves the columns of the others unchanged; in Monte Carlo the first `n` points
//! of a larger run are those of the run of size `n`.
//!
//! The *values* (unit points through [`Distribution::quantile`]) use `log`, `exp` and `erfc`
//! from the pure-Rust `libm` crate rather than the platform's C library, so they too are
//! identical on every platform for a given `libm` version; a `libm` release that improves a
//! function's last bit may move the last bit of a value.

use std::f64::consts::{FRAC_1_SQRT_2, FRAC_2_SQRT_PI, PI};

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// The generator and draw rule of the samples, as the plan echo names them (the module
/// documentation gives the exact algorithm).
pub const GENERATOR: &str =
    "ChaCha8 (rand_chacha 0.10), one stream per sampled parameter, dynstab sampling v1";

/// The smallest probability a truncated normal's interval must hold, `Φ(β) − Φ(α)` in
/// standardised units. Less is refused: such an interval lies more than about 7 standard
/// deviations from the mean or is narrower than about 10⁻¹² standard deviations, which in a plan is a mistake
/// (a unit, or the mean and the standard deviation exchanged) rather than a distribution.
pub const MIN_TRUNCATED_MASS: f64 = 1e-12;

/// The most points, and the most sampled values (points × dimensions), one call produces:
/// 2²⁸ values are 2 GiB; a study that needs more is refused rather than left to exhaust memory.
pub const MAX_SAMPLED_VALUES: usize = 1 << 28;

/// `|Φ⁻¹(2⁻¹⁰⁷⁴)|` rounded up: no `u` in (0, 1) has a standard normal quantile further from 0
/// (Φ⁻¹ of the smallest positive double is −38.4674). Used to refuse a normal whose quantiles
/// could overflow.
const MAX_DEVIATE: f64 = 38.5;

/// `1/√2 − FRAC_1_SQRT_2`: the part of 1/√2 that the double `FRAC_1_SQRT_2` misses (computed
/// to 50 digits), so that `x/√2` is known to twice the working precision in [`standard_normal_cdf`].
const FRAC_1_SQRT_2_LO: f64 = -4.833646656726457e-17;

/// 2⁻⁵³, the spacing of the unit numbers' grid.
const TWO_POW_M53: f64 = 1.0 / 9_007_199_254_740_992.0;

/// A distribution a sampled parameter is drawn from (the plan's
/// `distribution = { normal = [mean, sd] }` and so on), in the parameter's own unit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Distribution {
    /// Uniform on `[low, high]`: `[low, high]`.
    Uniform([f64; 2]),
    /// Normal: `[mean, standard deviation]`.
    Normal([f64; 2]),
    /// A normal `[mean, sd]` restricted to `[low, high]`: `[mean, sd, low, high]`. One bound may
    /// be infinite (`inf` in TOML) for a one-sided truncation, e.g. a positive quantity.
    TruncatedNormal([f64; 4]),
}

impl Distribution {
    /// Checks that the distribution is usable; `who` names the parameter in the message (e.g.
    /// `"parameter 'wing.span'"`). Refused: non-finite numbers (bar a truncation bound at
    /// ±∞), a standard deviation that is not positive, `low ≥ high`, a range so wide that it or
    /// a quantile overflows, and a truncation interval holding less than
    /// [`MIN_TRUNCATED_MASS`] of the normal's probability.
    pub fn validate(&self, who: &str) -> Result<()> {
        let refuse = |why: String| Err(Error::InvalidInput(format!("{who}: {why}")));
        match *self {
            Distribution::Uniform([low, high]) => {
                if !low.is_finite() || !high.is_finite() {
                    return refuse(format!(
                        "uniform bounds must be finite numbers, got [{low}, {high}]"
                    ));
                }
                if low >= high {
                    return refuse(format!("uniform needs low < high, got [{low}, {high}]"));
                }
                if !(high - low).is_finite() {
                    return refuse(format!(
                        "uniform interval [{low}, {high}] is too wide: its width overflows"
                    ));
                }
            }
            Distribution::Normal([mean, sd]) => {
                if let Err(why) = check_normal("normal", mean, sd) {
                    return refuse(why);
                }
            }
            Distribution::TruncatedNormal([mean, sd, low, high]) => {
                if let Err(why) = check_normal("truncated normal", mean, sd) {
                    return refuse(why);
                }
                if low.is_nan() || high.is_nan() {
                    return refuse(format!(
                        "truncated normal bounds must be numbers, got [{low}, {high}]"
                    ));
                }
                if low >= high {
                    return refuse(format!(
                        "truncated normal needs low < high, got [{low}, {high}]"
                    ));
                }
                let (alpha, beta) = standardise(mean, sd, low, high);
                let mass = standard_mass(alpha, beta);
                if mass.is_nan() || mass < MIN_TRUNCATED_MASS {
                    return refuse(format!(
                        "the truncation interval [{low}, {high}] holds only {mass:e} of the \
                         probability of a normal with mean {mean} and sd {sd} (less than \
                         {MIN_TRUNCATED_MASS:e}): it lies {:.1} standard deviations from the \
                         mean and is {:.3e} standard deviations wide; check the units and \
                         the order [mean, sd, low, high]",
                        distance_from_mean(alpha, beta),
                        (high - low) / sd,
                    ));
                }
            }
        }
        Ok(())
    }

    /// The inverse CDF: the value with probability `u` below it, for `u` in (0, 1), of a
    /// distribution that passed [`validate`](Self::validate) (on another the result is
    /// unspecified). The result is finite, and for the uniform and the truncated normal within
    /// `[low, high]` (rounding clamped). `u` outside (0, 1) is taken as the nearest of 2⁻¹⁰⁷⁴
    /// and 1 − 2⁻⁵³, NaN as ½; the samplers of this module never produce such a `u`.
    ///
    /// The normal's quantile is Wichura's AS 241 ([`standard_normal_quantile`]). The truncated
    /// normal's, in standardised units α, β, is `Φ⁻¹(Φ(α) + u·(Φ(β) − Φ(α)))`; for α > 0 it is
    /// computed on the mirror image, `−Φ⁻¹(Φ(−α) − u·(Φ(−α) − Φ(−β)))`, so that an interval in
    /// the upper tail never subtracts numbers close to 1.
    pub fn quantile(&self, u: f64) -> f64 {
        let u = if u.is_nan() {
            0.5
        } else {
            u.max(f64::from_bits(1)).min(1.0_f64.next_down())
        };
        match *self {
            Distribution::Uniform([low, high]) => (low + u * (high - low)).max(low).min(high),
            Distribution::Normal([mean, sd]) => mean + sd * standard_normal_quantile(u),
            Distribution::TruncatedNormal([mean, sd, low, high]) => {
                let (alpha, beta) = standardise(mean, sd, low, high);
                // The probability is kept inside (0, 1) so that Φ⁻¹ stays finite even where
                // u·Z underflows or rounds onto 1.
                let open = |p: f64| p.max(f64::from_bits(1)).min(1.0_f64.next_down());
                let x = if alpha > 0.0 {
                    let (qa, qb) = (standard_normal_cdf(-alpha), standard_normal_cdf(-beta));
                    -standard_normal_quantile(open(qa - u * (qa - qb)))
                } else {
                    let (pa, pb) = (standard_normal_cdf(alpha), standard_normal_cdf(beta));
                    standard_normal_quantile(open(pa + u * (pb - pa)))
                };
                (mean + sd * x).max(low).min(high)
            }
        }
    }

    /// The CDF, the probability of a value at or below `x`, of a validated distribution. The
    /// truncated normal's upper-tail intervals are computed on the mirror image, as in
    /// [`quantile`](Self::quantile).
    pub fn cdf(&self, x: f64) -> f64 {
        match *self {
            Distribution::Uniform([low, high]) => ((x - low) / (high - low)).clamp(0.0, 1.0),
            Distribution::Normal([mean, sd]) => standard_normal_cdf((x - mean) / sd),
            Distribution::TruncatedNormal([mean, sd, low, high]) => {
                if x <= low {
                    return 0.0;
                }
                if x >= high {
                    return 1.0;
                }
                let (alpha, beta) = standardise(mean, sd, low, high);
                let xi = (x - mean) / sd;
                let p = if alpha > 0.0 {
                    let qa = standard_normal_cdf(-alpha);
                    (qa - standard_normal_cdf(-xi)) / (qa - standard_normal_cdf(-beta))
                } else {
                    let pa = standard_normal_cdf(alpha);
                    (standard_normal_cdf(xi) - pa) / (standard_normal_cdf(beta) - pa)
                };
                p.clamp(0.0, 1.0)
            }
        }
    }

    /// The exact mean of a validated distribution. The truncated normal's is
    /// `μ + σ(φ(α) − φ(β))/Z` in closed form; it is computed instead by Gauss–Legendre
    /// quadrature of the density (8 panels of 16 nodes from the density's peak on the
    /// interval), which stays accurate to ~1e-15 where that formula cancels (narrow intervals,
    /// tails).
    pub fn mean(&self) -> f64 {
        match *self {
            Distribution::Uniform([low, high]) => low + 0.5 * (high - low),
            Distribution::Normal([mean, _]) => mean,
            Distribution::TruncatedNormal([mean, sd, low, high]) => {
                truncated_moments(mean, sd, low, high).0
            }
        }
    }

    /// The exact standard deviation of a validated distribution: `(high − low)/√12` for the
    /// uniform; for the truncated normal `σ·√(1 + (αφ(α) − βφ(β))/Z − ((φ(α) − φ(β))/Z)²)`,
    /// computed by quadrature as [`mean`](Self::mean) is.
    pub fn standard_deviation(&self) -> f64 {
        match *self {
            Distribution::Uniform([low, high]) => (high - low) / 12.0_f64.sqrt(),
            Distribution::Normal([_, sd]) => sd,
            Distribution::TruncatedNormal([mean, sd, low, high]) => {
                truncated_moments(mean, sd, low, high).1
            }
        }
    }
}

/// The checks shared by the normal and the truncated normal, as a reason to refuse.
fn check_normal(kind: &str, mean: f64, sd: f64) -> std::result::Result<(), String> {
    if !mean.is_finite() || !sd.is_finite() {
        return Err(format!(
            "{kind} mean and standard deviation must be finite numbers, got [{mean}, {sd}]"
        ));
    }
    if sd <= 0.0 {
        return Err(format!(
            "{kind} standard deviation must be positive, got {sd}"
        ));
    }
    if !(mean.abs() + MAX_DEVIATE * sd).is_finite() {
        return Err(format!(
            "{kind} with mean {mean} and sd {sd} overflows: its quantiles exceed the largest \
             number"
        ));
    }
    Ok(())
}

/// The truncation bounds in standard deviations from the mean.
fn standardise(mean: f64, sd: f64, low: f64, high: f64) -> (f64, f64) {
    ((low - mean) / sd, (high - mean) / sd)
}

/// `Φ(β) − Φ(α)`, from the lower-tail side for intervals in the upper tail (α > 0).
fn standard_mass(alpha: f64, beta: f64) -> f64 {
    if alpha > 0.0 {
        standard_normal_cdf(-alpha) - standard_normal_cdf(-beta)
    } else {
        standard_normal_cdf(beta) - standard_normal_cdf(alpha)
    }
}

/// How many standard deviations the interval [α, β] lies from the mean (0 if it contains it).
fn distance_from_mean(alpha: f64, beta: f64) -> f64 {
    if alpha > 0.0 {
        alpha
    } else if beta < 0.0 {
        -beta
    } else {
        0.0
    }
}

/// The standard normal CDF Φ(x) = erfc(−x/√2)/2 (Abramowitz & Stegun 26.2.29), accurate to
/// about 1e-16 relative down to Φ ≈ 1e-308 (below, subnormal: absolute 1e-323). NaN gives NaN.
///
/// The rounding of `z = −x/√2` alone would cost a relative error of about 2z²·2⁻⁵³ in the
/// lower tail (since d ln erfc(z)/dz ≈ −2z), 1.5e-13 at Φ = 1e-300; `z`'s rounding error is
/// computed exactly with a fused multiply-add and a two-part 1/√2 and added back to first
/// order: erfc(z + δ) ≈ erfc(z) − δ·(2/√π)·e^(−z²).
pub fn standard_normal_cdf(x: f64) -> f64 {
    let z = -x * FRAC_1_SQRT_2;
    if !x.is_finite() {
        return 0.5 * libm::erfc(z);
    }
    let delta = libm::fma(-x, FRAC_1_SQRT_2, -z) + (-x) * FRAC_1_SQRT_2_LO;
    0.5 * (libm::erfc(z) - delta * FRAC_2_SQRT_PI * libm::exp(-z * z))
}

/// The standard normal density φ(x) = e^(−x²/2)/√(2π).
fn standard_normal_density(x: f64) -> f64 {
    libm::exp(-0.5 * x * x) / (2.0 * PI).sqrt()
}

/// The standard normal quantile Φ⁻¹(p) for p in (0, 1): M. J. Wichura, *Algorithm AS 241: The
/// percentage points of the normal distribution*, Applied Statistics 37(3), 477–484 (1988),
/// function PPND16, relative accuracy about 1e-16 (rational approximations of degree 7 in three
/// ranges: |p − ½| ≤ 0.425, then in r = √(−ln min(p, 1−p)) for r ≤ 5 and beyond), in the tails
/// refined by one Newton step on [`standard_normal_cdf`]. Finite for every double in (0, 1)
/// (|Φ⁻¹| ≤ 38.47); −∞ for p ≤ 0, +∞ for p ≥ 1, NaN for NaN. Exactly antisymmetric:
/// Φ⁻¹(1 − p) = −Φ⁻¹(p) wherever 1 − p is exact.
pub fn standard_normal_quantile(p: f64) -> f64 {
    if p.is_nan() {
        return f64::NAN;
    }
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        let r = 0.180625 - q * q;
        return q * polynomial(&AS241_A, r) / polynomial(&AS241_B, r);
    }
    // Exact for p ≥ ½ (Sterbenz), so the upper tail is as accurate as `p` is.
    let tail = if q < 0.0 { p } else { 1.0 - p };
    let r = (-libm::log(tail)).sqrt();
    let mut x = if r <= 5.0 {
        let r = r - 1.6;
        polynomial(&AS241_C, r) / polynomial(&AS241_D, r)
    } else {
        let r = r - 5.0;
        polynomial(&AS241_E, r) / polynomial(&AS241_F, r)
    };
    // One Newton step on the tail probability, Φ(−x) = tail for x = |Φ⁻¹(p)| > 1.43: AS 241
    // is up to ~6 units of roundoff off in the tails (measured against 40-digit values), the
    // step leaves Φ's relative error (~2⁻⁵²) times the Mills ratio Φ(−x)/φ(x) < 0.6, about
    // one unit. Where the tail probability is subnormal Φ has no relative precision left and
    // the step is skipped.
    if tail >= f64::MIN_POSITIVE {
        x += (standard_normal_cdf(-x) - tail) / standard_normal_density(x);
    }
    if q < 0.0 { -x } else { x }
}

/// Horner evaluation of `c[0] + c[1]·x + … + c[7]·x⁷`.
fn polynomial(c: &[f64; 8], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ci| acc * x + ci)
}

/// AS 241 (PPND16) coefficients as published (20 digits, kept for checking the transcription
/// against the paper; the compiler rounds them to `f64`), constant term first; the
/// denominators' constant term is 1.
#[allow(clippy::excessive_precision)]
mod as241 {
    /// Numerator for |p − ½| ≤ 0.425, in r = 0.180625 − q².
    pub(super) const AS241_A: [f64; 8] = [
        3.387_132_872_796_366_608,
        1.331_416_678_917_843_774_5e2,
        1.971_590_950_306_551_442_7e3,
        1.373_169_376_550_946_112_5e4,
        4.592_195_393_154_987_145_7e4,
        6.726_577_092_700_870_085_3e4,
        3.343_057_558_358_812_810_5e4,
        2.509_080_928_730_122_672_7e3,
    ];
    /// Denominator for |p − ½| ≤ 0.425.
    pub(super) const AS241_B: [f64; 8] = [
        1.0,
        4.231_333_070_160_091_125_2e1,
        6.871_870_074_920_579_083e2,
        5.394_196_021_424_751_107_7e3,
        2.121_379_430_158_659_586_7e4,
        3.930_789_580_009_271_061e4,
        2.872_908_573_572_194_267_4e4,
        5.226_495_278_852_854_561e3,
    ];
    /// Numerator for r = √(−ln min(p, 1−p)) ≤ 5, in r − 1.6.
    pub(super) const AS241_C: [f64; 8] = [
        1.423_437_110_749_683_577_34,
        4.630_337_846_156_545_295_9,
        5.769_497_221_460_691_405_5,
        3.647_848_324_763_204_605_04,
        1.270_458_252_452_368_382_58,
        2.417_807_251_774_506_117_7e-1,
        2.272_384_498_926_918_458_33e-2,
        7.745_450_142_783_414_076_4e-4,
    ];
    /// Denominator for r ≤ 5.
    pub(super) const AS241_D: [f64; 8] = [
        1.0,
        2.053_191_626_637_758_821_87,
        1.676_384_830_183_803_849_4,
        6.897_673_349_851_000_045_5e-1,
        1.481_039_764_274_800_745_9e-1,
        1.519_866_656_361_645_719_66e-2,
        5.475_938_084_995_344_946e-4,
        1.050_750_071_644_416_843_24e-9,
    ];
    /// Numerator for r > 5, in r − 5.
    pub(super) const AS241_E: [f64; 8] = [
        6.657_904_643_501_103_777_2,
        5.463_784_911_164_114_369_9,
        1.784_826_539_917_291_335_8,
        2.965_605_718_285_048_912_3e-1,
        2.653_218_952_657_612_309_3e-2,
        1.242_660_947_388_078_438_6e-3,
        2.711_555_568_743_487_578_15e-5,
        2.010_334_399_292_288_132_65e-7,
    ];
    /// Denominator for r > 5.
    pub(super) const AS241_F: [f64; 8] = [
        1.0,
        5.998_322_065_558_879_376_9e-1,
        1.369_298_809_227_358_053_1e-1,
        1.487_536_129_085_061_485_25e-2,
        7.868_691_311_456_132_591e-4,
        1.846_318_317_510_054_681_8e-5,
        1.421_511_758_316_445_888_7e-7,
        2.044_263_103_389_939_785_64e-15,
    ];
}
use as241::*;

/// Gauss–Legendre nodes per panel and panels across the truncated normal's effective interval
/// for its moments: 8 × 16 nodes integrate its density to ~1e-16 (checked against 50-digit
/// quadrature in the tests).
const GL_NODES: usize = 16;
const GL_PANELS: usize = 8;

/// How far below its peak the truncated density may fall before the rest is dropped:
/// e^(−80) ≈ 2e-35 of the peak, negligible against the mass.
const LOG_CUTOFF: f64 = 80.0;

/// The `GL_NODES`-point Gauss–Legendre rule on [−1, 1], as (node, weight) pairs: the nodes are
/// the roots of the Legendre polynomial P₁₆, by Newton's method from Tricomi's approximation
/// cos(π(i + ¾)/(n + ½)) with the three-term recurrence (k+1)P_{k+1} = (2k+1)xP_k − kP_{k−1}
/// and (1 − x²)P′ₙ = n(P_{n−1} − xPₙ) (Abramowitz & Stegun 22.7.10, 22.8.5); the weights are
/// 2/((1 − x²)P′ₙ(x)²) (A&S 25.4.29).
fn gauss_legendre() -> [(f64, f64); GL_NODES] {
    let n = GL_NODES;
    let legendre = |x: f64| {
        let (mut p0, mut p1) = (1.0, x);
        for k in 1..n {
            let k = k as f64;
            let p2 = ((2.0 * k + 1.0) * x * p1 - k * p0) / (k + 1.0);
            p0 = p1;
            p1 = p2;
        }
        // (Pₙ(x), P′ₙ(x)); |x| < 1 at every node.
        (p1, n as f64 * (p0 - x * p1) / (1.0 - x * x))
    };
    let mut rule = [(0.0, 0.0); GL_NODES];
    for i in 0..n / 2 {
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        // Newton's method converges quadratically from this start: 4 steps reach machine
        // precision, the rest change nothing.
        for _ in 0..8 {
            let (p, dp) = legendre(x);
            x -= p / dp;
        }
        let (_, dp) = legendre(x);
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        rule[i] = (-x, w);
        rule[n - 1 - i] = (x, w);
    }
    rule
}

/// Mean and standard deviation of the normal (`mean`, `sd`) truncated to [`low`, `high`].
///
/// The moments are integrals of the density over the interval; they are computed by
/// Gauss–Legendre quadrature in the offset `t` from the density's peak on the interval (the
/// bound nearest the mean, or the mean itself), where the density relative to the peak is
/// `e^(−t(t + 2m)/2) ≤ 1` (`m` the peak in standard units): no under- or overflow, no
/// cancellation (the variance is a sum of squares about the mean, two passes), and a narrow
/// interval keeps its full relative precision because `t` is measured from its own bound.
fn truncated_moments(mean: f64, sd: f64, low: f64, high: f64) -> (f64, f64) {
    let (alpha, beta) = standardise(mean, sd, low, high);
    // The peak and the interval as offsets from it, in standard deviations.
    let (anchor, peak, t_low, t_high) = if alpha > 0.0 {
        (low, alpha, 0.0, (high - low) / sd)
    } else if beta < 0.0 {
        (high, beta, (low - high) / sd, 0.0)
    } else {
        (mean, 0.0, alpha, beta)
    };
    let reach = (peak * peak + 2.0 * LOG_CUTOFF).sqrt();
    let (t_low, t_high) = (t_low.max(-reach - peak), t_high.min(reach - peak));
    let (m_t, var_t) = moments_by_quadrature(peak, t_low, t_high);
    let mean = (anchor + sd * m_t).max(low).min(high);
    (mean, sd * var_t.sqrt())
}

/// The mean and variance of `t` on [`t_low`, `t_high`] under the weight `e^(−t(t + 2·peak)/2)`.
fn moments_by_quadrature(peak: f64, t_low: f64, t_high: f64) -> (f64, f64) {
    let rule = gauss_legendre();
    let half = 0.5 * (t_high - t_low) / GL_PANELS as f64;
    let nodes = (0..GL_PANELS).flat_map(move |panel| {
        let centre = t_low + half * (2 * panel + 1) as f64;
        rule.into_iter().map(move |(y, w)| {
            let t = centre + half * y;
            (t, w * libm::exp(-0.5 * t * (t + 2.0 * peak)))
        })
    });
    let (mass, first) = nodes
        .clone()
        .fold((0.0, 0.0), |(z, s), (t, g)| (z + g, s + g * t));
    let m = first / mass;
    let second = nodes.fold(0.0, |s, (t, g)| s + g * (t - m) * (t - m));
    (m, second / mass)
}

/// Number of cases of the full factorial grid over `levels` (one list of values per grid
/// parameter, plan order): the product of the level counts, 1 for no parameter (the base case
/// alone). Refused: a parameter without levels, a level that is not finite, a product that
/// overflows `usize`.
pub fn grid_size(levels: &[Vec<f64>]) -> Result<usize> {
    levels
        .iter()
        .enumerate()
        .try_fold(1_usize, |size, (j, values)| {
            if values.is_empty() {
                return Err(Error::InvalidInput(format!(
                    "grid parameter {} (in plan order) has no levels",
                    j + 1
                )));
            }
            if let Some(k) = values.iter().position(|v| !v.is_finite()) {
                return Err(Error::InvalidInput(format!(
                    "grid parameter {}: level {} is {}, not a finite number",
                    j + 1,
                    k + 1,
                    values[k]
                )));
            }
            size.checked_mul(values.len()).ok_or_else(|| {
                Error::InvalidInput(format!(
                    "the grid has more than {} cases (the product of the level counts \
                     overflows)",
                    usize::MAX
                ))
            })
        })
}

/// The values of case `index` (0-based) of the full factorial grid over `levels`: every
/// combination of the levels once, as nested loops in plan order, the first parameter varying
/// slowest and the last fastest (index = Σ kⱼ·∏_{l>j} nₗ, kⱼ the level of parameter j).
/// Refused as [`grid_size`] refuses, and an index at or past the grid's size.
pub fn grid_point(levels: &[Vec<f64>], index: usize) -> Result<Vec<f64>> {
    let size = grid_size(levels)?;
    if index >= size {
        return Err(Error::InvalidInput(format!(
            "case {index} is outside the grid of {size} cases (numbered from 0)"
        )));
    }
    let mut rest = index;
    let mut point = vec![0.0; levels.len()];
    for (value, values) in point.iter_mut().zip(levels).rev() {
        *value = values[rest % values.len()];
        rest /= values.len();
    }
    Ok(point)
}

/// `n` points of a Latin hypercube in [0, 1)^`d`, as `n` rows of `d` coordinates: in every
/// dimension exactly one point in each stratum [k/n, (k+1)/n), the order of the strata an
/// independent uniformly random permutation per dimension, the position within the stratum
/// uniform, and no coordinate 0 or 1. The algorithm, fixed by `seed`, is in the module
/// documentation. Refused: more than [`MAX_SAMPLED_VALUES`] points or values.
pub fn latin_hypercube(n: usize, d: usize, seed: u64) -> Result<Vec<Vec<f64>>> {
    check_sample_size(n, d)?;
    let mut points = vec![vec![0.0; d]; n];
    let strata = n as f64;
    for j in 0..d {
        let mut rng = stream(seed, j);
        let mut order: Vec<usize> = (0..n).collect();
        for k in (1..n).rev() {
            // k + 1 ≤ n ≤ 2²⁸: the conversions are exact.
            let r = below(&mut rng, k as u64 + 1) as usize;
            order.swap(k, r);
        }
        for (point, &stratum) in points.iter_mut().zip(&order) {
            let s = stratum as f64;
            let v = unit(rng.next_u64());
            // (s + v)/n ≥ s/n after rounding (rounding is monotone) and > 0 (v ≥ 2⁻⁵³); only
            // the upper side can round onto the next stratum, and n ≤ 2²⁸ leaves doubles
            // between s/n and (s+1)/n.
            point[j] = ((s + v) / strata).min(((s + 1.0) / strata).next_down());
        }
    }
    Ok(points)
}

/// `n` independent uniform points in (0, 1)^`d`, as `n` rows of `d` coordinates; no coordinate
/// is 0 or 1. The algorithm, fixed by `seed`, is in the module documentation. Refused: more
/// than [`MAX_SAMPLED_VALUES`] points or values.
pub fn monte_carlo(n: usize, d: usize, seed: u64) -> Result<Vec<Vec<f64>>> {
    check_sample_size(n, d)?;
    let mut points = vec![vec![0.0; d]; n];
    for j in 0..d {
        let mut rng = stream(seed, j);
        for point in points.iter_mut() {
            point[j] = unit(rng.next_u64());
        }
    }
    Ok(points)
}

/// Refuses samples larger than [`MAX_SAMPLED_VALUES`].
fn check_sample_size(n: usize, d: usize) -> Result<()> {
    match n.checked_mul(d) {
        Some(values) if n <= MAX_SAMPLED_VALUES && values <= MAX_SAMPLED_VALUES => Ok(()),
        _ => Err(Error::InvalidInput(format!(
            "{n} points of {d} parameters are more than the {MAX_SAMPLED_VALUES} sampled \
             values a study may draw"
        ))),
    }
}

/// The generator of dimension `j` for `seed`: ChaCha8, key = the seed's little-endian bytes
/// then zeros, stream `j` (module documentation).
fn stream(seed: u64, j: usize) -> ChaCha8Rng {
    let mut key = [0_u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    let mut rng = ChaCha8Rng::from_seed(key);
    rng.set_stream(j as u64);
    rng
}

/// The unit number of a draw: `(2⌊x/2¹²⌋ + 1)·2⁻⁵³`, exact in `f64` (2⌊x/2¹²⌋ + 1 < 2⁵³), in
/// [2⁻⁵³, 1 − 2⁻⁵³].
fn unit(x: u64) -> f64 {
    (2 * (x >> 12) + 1) as f64 * TWO_POW_M53
}

/// A uniform integer in [0, m), m ≥ 1 (callers pass m ≥ 2), by rejection: draws below 2⁶⁴ mod m (= (2⁶⁴ − m) mod m)
/// are redrawn, which leaves a whole number of copies of [0, m) (Lemire 2019, §2).
fn below(rng: &mut ChaCha8Rng, m: u64) -> u64 {
    let reject = m.wrapping_neg() % m;
    loop {
        let x = rng.next_u64();
        if x >= reject {
            return x % m;
        }
    }
}

#[cfg(test)]
// Reference values are kept with the 20 digits they were computed to.
#[allow(clippy::excessive_precision)]
mod tests {
    use super::*;

    /// 2⁻⁵³, the unit roundoff.
    const EPS: f64 = f64::EPSILON / 2.0;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// Φ⁻¹(u) to 20 digits for the double nearest each u, by 60-digit Newton iteration on
    /// ln Φ in mpmath (independent of AS 241).
    const QUANTILES: [(f64, f64); 33] = [
        (5e-324, -38.467405617144346251),
        (1e-300, -37.047096299361199237),
        (1e-200, -30.205594179579643063),
        (1e-100, -21.273453560965324294),
        (1e-50, -14.933337534788488981),
        (1e-20, -9.2623400897984075796),
        (1e-15, -7.9413453261709967713),
        // e^(−25): AS 241's switch between its two tail approximations (r = 5).
        (1.3887943864964021e-11, -6.6579046435011035837),
        (1e-10, -6.3613409024040561991),
        (1e-05, -4.2648907939228246102),
        (0.001, -3.0902323061678135354),
        (0.01, -2.3263478740408410931),
        (0.025, -1.9599639845400542118),
        (0.05, -1.644853626951472688),
        // Around AS 241's switch from the central approximation (|p − ½| = 0.425).
        (0.0749, -1.4402382675279636631),
        (0.075, -1.4395314709384559349),
        (0.0751, -1.4388253927525399824),
        (0.1, -1.2815515655446004353),
        (0.25, -0.6744897501960817432),
        (0.4, -0.25334710313579974132),
        (0.5, 0.0),
        (0.6, 0.25334710313579974132),
        (0.75, 0.6744897501960817432),
        (0.9, 1.2815515655446005935),
        (0.925, 1.4395314709384562291),
        (0.95, 1.6448536269514722843),
        (0.975, 1.9599639845400538556),
        (0.99, 2.3263478740408407676),
        (0.999, 3.0902323061678132778),
        (0.99999, 4.2648907939238407699),
        (0.9999999999, 6.3613408896974218642),
        (0.999999999999999, 7.9414444874159788106),
        (0.9999999999999999, 8.2095361516013868556),
    ];

    /// Φ(x) to 20 digits (mpmath, 50 digits, erfc).
    const CDFS: [(f64, f64); 18] = [
        (-38.0, 2.8854283600687843084e-316),
        (-37.5, 4.6053530095819548438e-308),
        (-30.0, 4.9067139271481870595e-198),
        (-20.0, 2.7536241186062336951e-89),
        (-10.0, 7.619853024160526066e-24),
        (-8.0, 6.2209605742717841235e-16),
        (-5.0, 2.8665157187919391167e-7),
        (-3.0, 0.0013498980316300945267),
        (-1.5, 0.066807201268858066004),
        (-1.0, 0.15865525393145705141),
        (-0.5, 0.30853753872598689636),
        (-0.001, 0.49960105778608893741),
        (0.0, 0.5),
        (0.3, 0.61791142218895263307),
        (1.0, 0.84134474606854294859),
        (2.0, 0.9772498680518207928),
        (5.0, 0.99999971334842812081),
        (8.0, 0.9999999999999993779),
    ];

    #[test]
    fn quantile_matches_high_precision_values() {
        // AS 241 claims about 1e-16 relative; measured against 3600 40-digit values from
        // 1e-300 to 1 − 1e-16 it is within 2.8 units of roundoff (in the centre; ~1 in the
        // Newton-refined tails), so 4 units (4.4e-16) are allowed. The brief's values: Φ⁻¹(0.975) =
        // 1.959963984540054, Φ⁻¹(1e-10) = −6.361340902404056.
        let mut worst: f64 = 0.0;
        for (u, x) in QUANTILES {
            let got = standard_normal_quantile(u);
            if x == 0.0 {
                assert_eq!(got, 0.0);
                continue;
            }
            let e = rel(got, x);
            worst = worst.max(e);
            assert!(
                e <= 4.0 * EPS,
                "Φ⁻¹({u:e}) = {got}, expected {x} (rel. error {e:.1e})"
            );
        }
        assert!((standard_normal_quantile(0.975) - 1.959963984540054).abs() < 1e-15);
        assert!((standard_normal_quantile(1e-10) + 6.361340902404056).abs() < 1e-14);
        // Symmetry: Φ⁻¹(1 − p) = −Φ⁻¹(p) where 1 − p is exact (dyadic p).
        for p in [
            0.375,
            0.0625,
            2f64.powi(-10),
            3.0 * 2f64.powi(-40),
            2f64.powi(-52),
        ] {
            assert_eq!(
                standard_normal_quantile(1.0 - p),
                -standard_normal_quantile(p)
            );
        }
        eprintln!("Φ⁻¹ worst relative error: {worst:.2e}");
    }

    #[test]
    fn quantile_out_of_range() {
        assert_eq!(standard_normal_quantile(0.0), f64::NEG_INFINITY);
        assert_eq!(standard_normal_quantile(-1.0), f64::NEG_INFINITY);
        assert_eq!(standard_normal_quantile(1.0), f64::INFINITY);
        assert!(standard_normal_quantile(f64::NAN).is_nan());
        // The distribution's quantile takes them to the nearest end of (0, 1): finite.
        let n = Distribution::Normal([0.0, 1.0]);
        assert_eq!(n.quantile(0.0), standard_normal_quantile(f64::from_bits(1)));
        assert_eq!(
            n.quantile(2.0),
            standard_normal_quantile(1.0_f64.next_down())
        );
        assert_eq!(n.quantile(f64::NAN), 0.0);
        let t = Distribution::TruncatedNormal([0.0, 1.0, f64::NEG_INFINITY, 0.5]);
        assert!(t.quantile(0.0).is_finite() && t.quantile(1.0) <= 0.5);
    }

    #[test]
    fn cdf_matches_high_precision_values() {
        // libm's erfc is accurate to about 1 ulp; with the rounding of x/√2 compensated the
        // whole is within 4 units of roundoff even at Φ ≈ 1e-308, where the uncompensated
        // formula is off by ~x²·2⁻⁵³ ≈ 1.5e-13.
        for (x, p) in CDFS {
            let got = standard_normal_cdf(x);
            let tol = if p < f64::MIN_POSITIVE {
                // Subnormal: absolute precision 2⁻¹⁰⁷⁴ only.
                4.0 * f64::from_bits(1) / p
            } else {
                4.0 * EPS
            };
            assert!(rel(got, p) <= tol, "Φ({x}) = {got:e}, expected {p:e}");
        }
        assert_eq!(standard_normal_cdf(f64::NEG_INFINITY), 0.0);
        assert_eq!(standard_normal_cdf(f64::INFINITY), 1.0);
        assert_eq!(standard_normal_cdf(-40.0), 0.0);
        assert!(standard_normal_cdf(f64::NAN).is_nan());
    }

    /// |x|·φ(x)/Φ(−|x|): how much a relative change of x changes the tail probability
    /// (Mills), ≈ x² in the tails.
    fn tail_condition(x: f64) -> f64 {
        let a = x.abs();
        (a * standard_normal_density(a) / standard_normal_cdf(-a)).max(1.0)
    }

    #[test]
    fn quantile_round_trip() {
        // Φ(Φ⁻¹(u)) = u, in the lower half on u and in the upper half on the tail probability
        // 1 − u (exact there), which is the harder test. Tolerance 1e-14 relative plus what
        // the rounding of x itself to a double must cost: the tail probability's condition
        // number |x|φ(x)/Φ(−|x|) times 2⁻⁵³, times 4 for Φ⁻¹'s and Φ's own errors; at
        // u = 1e-300 (x = −37) that term is 6e-13, so a flat 1e-14 is not attainable there.
        let mut worst: f64 = 0.0;
        let mut worst_flat: (f64, f64) = (0.0, 0.0);
        let mut count = 0;
        let mut check = |u: f64| {
            let x = standard_normal_quantile(u);
            let (tail, back) = if u <= 0.5 {
                (u, standard_normal_cdf(x))
            } else {
                (1.0 - u, standard_normal_cdf(-x))
            };
            let e = rel(back, tail);
            let tol = 1e-14 + 4.0 * tail_condition(x) * EPS;
            assert!(
                e <= tol,
                "u = {u:e}: x = {x}, Φ(x) off by {e:.1e} > {tol:.1e}"
            );
            worst = worst.max(e / tol);
            if e > worst_flat.0 {
                worst_flat = (e, u);
            }
            count += 1;
        };
        // 1e-300 … 0.5 in steps of 10^0.05.
        for k in 0..=6000 {
            check(10f64.powf(-300.0 + 0.05 * k as f64).min(0.5));
        }
        // 0.5 … 1 − 1e-16: 1 − 10^(−s) for s from log₁₀ 2 to 15.9, and the doubles just
        // below 1.
        for k in 0..=312 {
            check(1.0 - 10f64.powf(-std::f64::consts::LOG10_2 - 0.05 * k as f64));
        }
        let mut u = 1.0_f64;
        for _ in 0..8 {
            u = u.next_down();
            check(u);
        }
        check(1e-300);
        check(1.0 - 1e-16);
        eprintln!(
            "round trip: {count} values, worst error / tolerance {worst:.2}, worst relative \
             error {:.1e} at u = {:e}",
            worst_flat.0, worst_flat.1
        );
    }

    #[test]
    fn cdf_then_quantile_round_trip() {
        // Φ⁻¹(Φ(x)) = x for x ≤ −0.5 (the lower tail, where Φ(x) is a well-conditioned
        // double: d ln x / d ln Φ = 1/(condition) ≤ 1.4): 1e-14 relative.
        let mut x = -0.5;
        while x > -37.5 {
            let back = standard_normal_quantile(standard_normal_cdf(x));
            assert!(rel(back, x) <= 1e-14, "x = {x}: {back}");
            x -= 0.0137;
        }
    }

    #[test]
    fn truncated_quantile_in_the_upper_tail() {
        // mpmath, 50 digits, Φ⁻¹(Φ(α) + u(Φ(β) − Φ(α))). Computed as written in doubles the
        // interval [5, 6] would lose 7 digits (Φ(5) = 1 − 2.9e-7): the mirror image keeps
        // them. 1e-14 relative.
        let cases: [([f64; 4], f64, f64); 7] = [
            ([0.0, 1.0, 5.0, 6.0], 0.5, 5.1313717632839191851),
            ([0.0, 1.0, 5.0, 6.0], 1e-6, 5.0000001921445966274),
            ([0.0, 1.0, 5.0, 6.0], 0.999, 5.9585726503872361456),
            ([0.0, 1.0, 6.5, 7.5], 0.3, 6.5533958780973596401),
            ([0.0, 1.0, -6.0, -5.0], 0.5, -5.1313717632839191851),
            ([0.0, 1.0, 1.0, 2.0], 0.25, 1.1519102717226785208),
            ([1.0, 2.0, 0.0, 3.0], 0.3, 0.84131298620547795575),
        ];
        for (p, u, x) in cases {
            let d = Distribution::TruncatedNormal(p);
            d.validate("t").unwrap();
            let got = d.quantile(u);
            assert!(rel(got, x) <= 1e-14, "{p:?} at {u}: {got}, expected {x}");
        }
    }

    #[test]
    fn truncated_quantile_bounds_monotone_and_round_trip() {
        for p in [
            [0.0, 1.0, 5.0, 6.0],
            [0.0, 1.0, -6.0, -5.0],
            [10.0, 3.0, 4.0, 25.0],
            [10.0, 3.0, 0.0, f64::INFINITY],
            [0.0, 1.0, f64::NEG_INFINITY, -6.9],
            [2.0, 0.5, 2.0, 2.0 + 1e-6],
        ] {
            let d = Distribution::TruncatedNormal(p);
            d.validate("t").unwrap();
            let mut previous = f64::NEG_INFINITY;
            for k in 1..1000 {
                let u = k as f64 / 1000.0;
                let x = d.quantile(u);
                assert!(x >= p[2] && x <= p[3], "{p:?}: quantile({u}) = {x}");
                assert!(x >= previous, "{p:?}: not monotone at {u}");
                previous = x;
                // F(F⁻¹(u)) = u within the error of Φ and Φ⁻¹ relative to the mass Z (1e-12
                // covers it for these Z ≥ 2.6e-12), plus what the rounding of x to a double
                // moves F by, f(x)·|x|·2⁻⁵³ (dominant for the narrow interval: 4e-10).
                let back = d.cdf(x);
                let tol = 1e-12 + 2.0 * EPS * x.abs() * density(p, x);
                assert!((back - u).abs() <= tol, "{p:?}: F(F⁻¹({u})) = {back}");
            }
            for u in [1e-300, f64::from_bits(1), 1.0_f64.next_down()] {
                let x = d.quantile(u);
                assert!(
                    x.is_finite() && x >= p[2] && x <= p[3],
                    "{p:?}: {u:e} → {x}"
                );
            }
        }
    }

    /// The truncated normal density φ(ξ)/(σZ), Z from the side of the mean that does not
    /// subtract numbers near 1.
    fn density(p: [f64; 4], x: f64) -> f64 {
        let (a, b) = ((p[2] - p[0]) / p[1], (p[3] - p[0]) / p[1]);
        let z = if a > 0.0 {
            standard_normal_cdf(-a) - standard_normal_cdf(-b)
        } else {
            standard_normal_cdf(b) - standard_normal_cdf(a)
        };
        standard_normal_density((x - p[0]) / p[1]) / (p[1] * z)
    }

    #[test]
    fn gauss_legendre_rule_is_exact_to_degree_31() {
        // An n-point rule integrates polynomials of degree 2n − 1 exactly, and no higher.
        let rule = gauss_legendre();
        for k in 0..=33 {
            let sum: f64 = rule.iter().map(|&(x, w)| w * x.powi(k)).sum();
            let exact = if k % 2 == 1 {
                0.0
            } else {
                2.0 / (k as f64 + 1.0)
            };
            if k <= 31 {
                assert!((sum - exact).abs() <= 1e-15, "x^{k}: {sum} vs {exact}");
            } else if k == 32 {
                assert!((sum - exact).abs() > 1e-12, "degree 32 cannot be exact");
            }
        }
    }

    /// The closed forms (Johnson, Kotz & Balakrishnan, *Continuous Univariate Distributions*
    /// vol. 1, §10.1): with Z = Φ(β) − Φ(α), mean = μ + σ(φ(α) − φ(β))/Z and variance =
    /// σ²(1 + (αφ(α) − βφ(β))/Z − ((φ(α) − φ(β))/Z)²), in doubles (well conditioned for the
    /// intervals they are used on; Z from the lower side for intervals above the mean).
    fn closed_form(mean: f64, sd: f64, low: f64, high: f64) -> (f64, f64) {
        let (a, b) = ((low - mean) / sd, (high - mean) / sd);
        let z = if a > 0.0 {
            standard_normal_cdf(-a) - standard_normal_cdf(-b)
        } else {
            standard_normal_cdf(b) - standard_normal_cdf(a)
        };
        let (fa, fb) = (standard_normal_density(a), standard_normal_density(b));
        let afa = if a.is_finite() { a * fa } else { 0.0 };
        let bfb = if b.is_finite() { b * fb } else { 0.0 };
        let shift = (fa - fb) / z;
        (
            mean + sd * shift,
            sd * (1.0 + (afa - bfb) / z - shift * shift).sqrt(),
        )
    }

    #[test]
    fn truncated_moments_against_closed_forms() {
        // Half normal: mean √(2/π), sd √(1 − 2/π) exactly.
        let half = Distribution::TruncatedNormal([0.0, 1.0, 0.0, f64::INFINITY]);
        assert!(rel(half.mean(), (2.0 / PI).sqrt()) <= 1e-14);
        assert!(rel(half.standard_deviation(), (1.0 - 2.0 / PI).sqrt()) <= 1e-14);
        for p in [
            [3.0, 2.0, 1.0, 7.0],
            [0.0, 1.0, -1.0, 2.0],
            [0.0, 1.0, -0.25, 0.5],
            [5.0, 0.1, 4.0, 6.0],
            [-2.0, 0.3, -2.5, f64::INFINITY],
            [100.0, 10.0, f64::NEG_INFINITY, 95.0],
            [0.0, 1.0, -40.0, 40.0],
        ] {
            let d = Distribution::TruncatedNormal(p);
            d.validate("t").unwrap();
            let (m, s) = closed_form(p[0], p[1], p[2], p[3]);
            // 1e-13: the closed form's own cancellation here is below 1e-14.
            assert!(
                (d.mean() - m).abs() <= 1e-13 * s.max(m.abs()),
                "{p:?}: mean {} vs {m}",
                d.mean()
            );
            assert!(
                rel(d.standard_deviation(), s) <= 1e-13,
                "{p:?}: sd {} vs {s}",
                d.standard_deviation()
            );
        }
        // Wide interval: the normal itself.
        let wide = Distribution::TruncatedNormal([1.5, 0.2, -1e300, 1e300]);
        assert!(rel(wide.mean(), 1.5) <= 1e-15 && rel(wide.standard_deviation(), 0.2) <= 1e-14);
    }

    #[test]
    fn truncated_moments_where_the_closed_form_cancels() {
        // mpmath, 50 digits, quadrature of φ, xφ and (x − mean)²φ. In doubles the closed form
        // loses all digits of the sd for the narrow intervals (1 + (αφ(α) − βφ(β))/Z − … ≈
        // 1 − 1) and ~2 in the tails; the quadrature is within 1e-13 relative (the narrow
        // intervals' sd is ≈ width/√12, the uniform limit).
        let cases: [([f64; 4], f64, f64); 7] = [
            (
                [0.0, 1.0, 6.5, 7.5],
                6.6465207642995796873,
                0.14170505794038760938,
            ),
            (
                [0.0, 1.0, 1.0, 1.0 + 2f64.powi(-30)],
                1.0000000004656612872,
                2.6884966957831092388e-10,
            ),
            (
                [0.0, 1.0, -(2f64.powi(-30)), 2f64.powi(-30)],
                0.0,
                5.3769933915662184774e-10,
            ),
            (
                [0.0, 1.0, f64::NEG_INFINITY, -6.9],
                -7.0393955418494046096,
                0.13689281994181280998,
            ),
            (
                [0.0, 1.0, 6.9, f64::INFINITY],
                7.0393955418494046096,
                0.13689281994181280998,
            ),
            (
                [0.0, 1.0, 2.0, f64::INFINITY],
                2.3732155328228408673,
                0.33805191970181334358,
            ),
            (
                [0.0, 1.0, -3.0, 1e6],
                0.0044378390421256637933,
                0.99331102302262768848,
            ),
        ];
        for (p, m, s) in cases {
            let d = Distribution::TruncatedNormal(p);
            d.validate("t").unwrap();
            // The mean to 1e-13 of the sd about it (or of itself where larger).
            assert!(
                (d.mean() - m).abs() <= 1e-13 * s.max(m.abs()),
                "{p:?}: mean {} vs {m}",
                d.mean()
            );
            assert!(
                rel(d.standard_deviation(), s) <= 1e-13,
                "{p:?}: sd {} vs {s}",
                d.standard_deviation()
            );
        }
        // Scaling: mean and sd follow μ + σ·(standard) exactly in form.
        let d = Distribution::TruncatedNormal([7.0, 0.25, 7.0 + 0.25 * 6.5, 7.0 + 0.25 * 7.5]);
        assert!(rel(d.mean(), 7.0 + 0.25 * 6.6465207642995796873) <= 1e-14);
        assert!(rel(d.standard_deviation(), 0.25 * 0.14170505794038760938) <= 1e-13);
    }

    #[test]
    fn validate_refuses_with_reasons() {
        let inf = f64::INFINITY;
        let nan = f64::NAN;
        let refused = [
            (Distribution::Uniform([1.0, 1.0]), "low < high"),
            (Distribution::Uniform([2.0, 1.0]), "low < high"),
            (Distribution::Uniform([0.0, inf]), "finite"),
            (Distribution::Uniform([nan, 1.0]), "finite"),
            (Distribution::Uniform([-1e308, 1e308]), "overflows"),
            (Distribution::Normal([0.0, 0.0]), "positive"),
            (Distribution::Normal([0.0, -1.0]), "positive"),
            (Distribution::Normal([nan, 1.0]), "finite"),
            (Distribution::Normal([0.0, inf]), "finite"),
            (Distribution::Normal([0.0, 1e307]), "overflows"),
            (
                Distribution::TruncatedNormal([0.0, 0.0, -1.0, 1.0]),
                "positive",
            ),
            (
                Distribution::TruncatedNormal([0.0, 1.0, 1.0, 1.0]),
                "low < high",
            ),
            (
                Distribution::TruncatedNormal([0.0, 1.0, 2.0, -2.0]),
                "low < high",
            ),
            (
                Distribution::TruncatedNormal([0.0, 1.0, nan, 1.0]),
                "numbers",
            ),
            (
                Distribution::TruncatedNormal([0.0, 1.0, inf, inf]),
                "low < high",
            ),
            // Φ(−8) − Φ(−9) = 6e-16 (and computed on the lower side: 1 − 1 would be 0).
            (
                Distribution::TruncatedNormal([0.0, 1.0, 8.0, 9.0]),
                "8.0 standard deviations",
            ),
            (
                Distribution::TruncatedNormal([0.0, 1.0, -9.0, -8.0]),
                "holds only",
            ),
            // A plan in the wrong unit: mean 2 m, sd 0.1 m, bounds in mm.
            (
                Distribution::TruncatedNormal([2.0, 0.1, 1500.0, 2500.0]),
                "holds only",
            ),
            // Narrower than 1e-12 sd.
            (
                Distribution::TruncatedNormal([0.0, 1.0, 0.0, 1e-13]),
                "1.000e-13 standard deviations wide",
            ),
        ];
        for (d, why) in refused {
            let e = d.validate("parameter 'wing.span'").unwrap_err().to_string();
            assert!(
                e.contains("parameter 'wing.span'") && e.contains(why),
                "{d:?}: {e}"
            );
        }
        // Just inside the limits, and one-sided truncations, are accepted.
        for d in [
            Distribution::Uniform([-1e300, 1e300]),
            Distribution::Normal([0.0, 1e300]),
            Distribution::TruncatedNormal([0.0, 1.0, 7.0, inf]),
            Distribution::TruncatedNormal([0.0, 1.0, -inf, -7.0]),
            Distribution::TruncatedNormal([0.0, 1.0, -inf, inf]),
            Distribution::TruncatedNormal([0.0, 1.0, 0.0, 1e-11]),
        ] {
            d.validate("p").unwrap();
            for u in [f64::from_bits(1), 1e-10, 0.5, 1.0_f64.next_down()] {
                assert!(d.quantile(u).is_finite());
            }
            assert!(d.mean().is_finite() && d.standard_deviation() > 0.0);
        }
    }

    #[test]
    fn distributions_read_from_toml() {
        #[derive(Deserialize)]
        struct P {
            d: Vec<Distribution>,
        }
        let p: P = toml::from_str(
            "d = [{ uniform = [1, 2.5] }, { normal = [0.0, 0.1] }, \
             { truncated-normal = [1.0, 0.2, 0.0, inf] }]",
        )
        .unwrap();
        assert_eq!(
            p.d,
            [
                Distribution::Uniform([1.0, 2.5]),
                Distribution::Normal([0.0, 0.1]),
                Distribution::TruncatedNormal([1.0, 0.2, 0.0, f64::INFINITY]),
            ]
        );
        assert!(toml::from_str::<P>("d = [{ normal = [0.0] }]").is_err());
        assert!(toml::from_str::<P>("d = [{ lognormal = [0.0, 1.0] }]").is_err());
    }

    // ---- grid ----

    #[test]
    fn grid_enumerates_every_combination_once_first_parameter_slowest() {
        let levels = vec![
            vec![1.0, 2.0, 3.0],
            vec![10.0, 20.0],
            vec![100.0, 200.0, 300.0, 400.0],
        ];
        let size = grid_size(&levels).unwrap();
        assert_eq!(size, 24);
        let points: Vec<Vec<f64>> = (0..size).map(|i| grid_point(&levels, i).unwrap()).collect();
        // Every combination exactly once.
        let mut seen = std::collections::BTreeSet::new();
        for p in &points {
            assert!(
                seen.insert(p.iter().map(|v| *v as i64).collect::<Vec<_>>()),
                "{p:?} twice"
            );
        }
        assert_eq!(seen.len(), 3 * 2 * 4);
        // Nested loops in plan order: the first parameter changes every 8 cases, the second
        // every 4, the last every case.
        let mut i = 0;
        for a in &levels[0] {
            for b in &levels[1] {
                for c in &levels[2] {
                    assert_eq!(points[i], [*a, *b, *c], "case {i}");
                    i += 1;
                }
            }
        }
        assert!(grid_point(&levels, 24).is_err());
        assert_eq!(grid_size(&[]).unwrap(), 1);
        assert_eq!(grid_point(&[], 0).unwrap(), Vec::<f64>::new());
    }

    #[test]
    fn grid_refuses_overflow_empty_and_non_finite() {
        // 2⁶³ cases fit in usize, 2⁶⁴ do not.
        let mut levels = vec![vec![0.0, 1.0]; 63];
        assert_eq!(grid_size(&levels).unwrap(), 1 << 63);
        let last = grid_point(&levels, usize::MAX >> 1).unwrap();
        assert!(last.iter().all(|&v| v == 1.0));
        let p = grid_point(&levels, 1 << 62).unwrap();
        assert!(p[0] == 1.0 && p[1..].iter().all(|&v| v == 0.0));
        levels.push(vec![0.0, 1.0]);
        let e = grid_size(&levels).unwrap_err().to_string();
        assert!(e.contains("overflows"), "{e}");
        assert!(grid_point(&levels, 0).is_err());
        let e = grid_size(&[vec![1.0], vec![]]).unwrap_err().to_string();
        assert!(e.contains("parameter 2") && e.contains("no levels"), "{e}");
        let e = grid_size(&[vec![1.0, f64::NAN]]).unwrap_err().to_string();
        assert!(e.contains("level 2") && e.contains("NaN"), "{e}");
    }

    // ---- generator ----

    /// One ChaCha block from the definition (Bernstein 2008; RFC 8439 §2.1–2.3 for the
    /// quarter round), with a 64-bit counter in words 12–13 and a 64-bit stream in 14–15.
    fn chacha_block(rounds: usize, key: [u32; 8], counter: u64, stream: u64) -> [u32; 16] {
        let mut s = [0_u32; 16];
        s[..4].copy_from_slice(&[0x6170_7865, 0x3320_646e, 0x7962_2d32, 0x6b20_6574]);
        s[4..12].copy_from_slice(&key);
        s[12] = counter as u32;
        s[13] = (counter >> 32) as u32;
        s[14] = stream as u32;
        s[15] = (stream >> 32) as u32;
        let initial = s;
        let qr = |s: &mut [u32; 16], a: usize, b: usize, c: usize, d: usize| {
            s[a] = s[a].wrapping_add(s[b]);
            s[d] = (s[d] ^ s[a]).rotate_left(16);
            s[c] = s[c].wrapping_add(s[d]);
            s[b] = (s[b] ^ s[c]).rotate_left(12);
            s[a] = s[a].wrapping_add(s[b]);
            s[d] = (s[d] ^ s[a]).rotate_left(8);
            s[c] = s[c].wrapping_add(s[d]);
            s[b] = (s[b] ^ s[c]).rotate_left(7);
        };
        for _ in 0..rounds / 2 {
            qr(&mut s, 0, 4, 8, 12);
            qr(&mut s, 1, 5, 9, 13);
            qr(&mut s, 2, 6, 10, 14);
            qr(&mut s, 3, 7, 11, 15);
            qr(&mut s, 0, 5, 10, 15);
            qr(&mut s, 1, 6, 11, 12);
            qr(&mut s, 2, 7, 8, 13);
            qr(&mut s, 3, 4, 9, 14);
        }
        for (w, i) in s.iter_mut().zip(initial) {
            *w = w.wrapping_add(i);
        }
        s
    }

    #[test]
    fn reference_chacha_matches_rfc_8439() {
        // RFC 8439 §2.3.2: key 00 01 … 1f, counter 1, nonce 00:00:00:09:00:00:00:4a:00:00:00:00
        // (words 13–15), ChaCha20.
        let key: [u32; 8] =
            std::array::from_fn(|i| u32::from_le_bytes(std::array::from_fn(|b| (4 * i + b) as u8)));
        let block = chacha_block(20, key, 1 | (0x0900_0000 << 32), 0x4a00_0000);
        assert_eq!(
            &block[..4],
            &[0xe4e7_f110, 0x1559_3bd1, 0x1fdd_0f50, 0xc471_20a3]
        );
        assert_eq!(block[15], 0x4e3c_50a2);
    }

    #[test]
    fn generator_is_chacha8_with_the_documented_key_and_stream() {
        // The module documentation's promise, checked against the definition: key = seed in
        // little-endian then zeros, stream = dimension, blocks 0, 1, …, 64-bit draws low word
        // first.
        for (seed, j) in [(0_u64, 0_usize), (42, 3), (0x0123_4567_89ab_cdef, 1 << 40)] {
            let key = [seed as u32, (seed >> 32) as u32, 0, 0, 0, 0, 0, 0];
            let mut rng = stream(seed, j);
            for counter in 0..6 {
                let block = chacha_block(8, key, counter, j as u64);
                for pair in block.chunks(2) {
                    let expected = u64::from(pair[0]) | u64::from(pair[1]) << 32;
                    assert_eq!(rng.next_u64(), expected, "seed {seed}, stream {j}");
                }
            }
        }
    }

    #[test]
    fn unit_numbers_stay_inside_the_open_interval() {
        assert_eq!(unit(0), TWO_POW_M53);
        assert_eq!(unit(u64::MAX), 1.0 - TWO_POW_M53);
        assert_eq!(unit(u64::MAX), 1.0_f64.next_down());
        // Symmetric about ½: the complement of the draw gives 1 − u, exactly.
        for x in [1_u64, 12345, 1 << 63, 0xdead_beef_dead_beef] {
            assert_eq!(unit(x) + unit(!x), 1.0);
        }
    }

    #[test]
    fn integers_below_m_are_uniform() {
        // χ² over 7 classes (6 d.o.f.) of 70 000 draws: 0.9999 quantile 27.86.
        let mut rng = stream(7, 0);
        let mut counts = [0_u32; 7];
        for _ in 0..70_000 {
            counts[below(&mut rng, 7) as usize] += 1;
        }
        let chi2: f64 = counts.iter().map(|&c| (c as f64 - 1e4).powi(2) / 1e4).sum();
        assert!(chi2 < 27.86, "{counts:?}: χ² = {chi2}");
        // Huge m: still in range (rejection rarely fires, but the result is reduced).
        for _ in 0..1000 {
            assert!(below(&mut rng, u64::MAX - 1) < u64::MAX - 1);
        }
    }

    // ---- Latin hypercube ----

    /// The stratum k of u, by the same comparisons the construction guarantees:
    /// k/n ≤ u < (k+1)/n in f64.
    fn stratum(u: f64, n: usize) -> usize {
        let nf = n as f64;
        let mut k = ((u * nf) as usize).min(n - 1);
        while k > 0 && u < k as f64 / nf {
            k -= 1;
        }
        while u >= (k + 1) as f64 / nf {
            k += 1;
        }
        k
    }

    #[test]
    fn latin_hypercube_has_one_point_per_stratum_in_every_dimension() {
        for (n, d, seed) in [(1, 3, 1), (2, 1, 2), (10, 4, 3), (1000, 6, 4), (4097, 2, 5)] {
            let pts = latin_hypercube(n, d, seed).unwrap();
            assert_eq!(pts.len(), n);
            for j in 0..d {
                let mut hit = vec![false; n];
                for p in &pts {
                    assert_eq!(p.len(), d);
                    assert!(p[j] > 0.0 && p[j] < 1.0, "{}", p[j]);
                    let k = stratum(p[j], n);
                    assert!(!hit[k], "n = {n}, dimension {j}: stratum {k} twice");
                    hit[k] = true;
                }
                assert!(hit.iter().all(|&h| h));
            }
        }
        assert!(latin_hypercube(0, 3, 1).unwrap().is_empty());
        assert_eq!(
            latin_hypercube(3, 0, 1).unwrap(),
            vec![Vec::<f64>::new(); 3]
        );
    }

    #[test]
    fn latin_hypercube_positions_in_strata_are_uniform() {
        // n·u − k, the position within the stratum, over 2 × 5000 points: Kolmogorov–Smirnov
        // against U(0, 1), D·√N below 1.95 (significance 0.001).
        let pts = latin_hypercube(5000, 2, 11).unwrap();
        let mut pos: Vec<f64> = pts
            .iter()
            .flat_map(|p| p.iter().map(|&u| u * 5000.0 - stratum(u, 5000) as f64))
            .collect();
        assert!(ks_statistic(&mut pos, |x| x.clamp(0.0, 1.0)) * (pos.len() as f64).sqrt() < 1.95);
    }

    #[test]
    fn latin_hypercube_permutations_are_uniform_and_independent() {
        // The stratum order of n = 4 points, over 12 000 seeds: all 24 permutations equally
        // likely (χ², 23 d.o.f., 0.9999 quantile 57.07), which an off-by-one in the shuffle
        // (e.g. Sattolo's cycles, r < k) fails.
        let mut counts = std::collections::HashMap::new();
        for seed in 0..12_000 {
            let pts = latin_hypercube(4, 1, seed).unwrap();
            let order: Vec<usize> = pts.iter().map(|p| stratum(p[0], 4)).collect();
            *counts.entry(order).or_insert(0_u32) += 1;
        }
        assert_eq!(counts.len(), 24);
        let chi2: f64 = counts
            .values()
            .map(|&c| (c as f64 - 500.0).powi(2) / 500.0)
            .sum();
        assert!(chi2 < 57.07, "χ² = {chi2}");
        // Across dimensions: the rank correlation of the strata of dimensions 0 and j is
        // ~N(0, 1/(n − 1)) for independent permutations; |r| < 4/√(n − 1).
        let n = 2000;
        let pts = latin_hypercube(n, 4, 99).unwrap();
        for j in 1..4 {
            let mean = (n as f64 - 1.0) / 2.0;
            let var = (n as f64 * n as f64 - 1.0) / 12.0;
            let r: f64 = pts
                .iter()
                .map(|p| (stratum(p[0], n) as f64 - mean) * (stratum(p[j], n) as f64 - mean))
                .sum::<f64>()
                / (n as f64 * var);
            assert!(
                r.abs() < 4.0 / (n as f64 - 1.0).sqrt(),
                "dimensions 0, {j}: r = {r}"
            );
        }
    }

    #[test]
    fn latin_hypercube_is_reproducible_and_seeds_differ() {
        let a = latin_hypercube(50, 3, 2024).unwrap();
        assert_eq!(a, latin_hypercube(50, 3, 2024).unwrap());
        let b = latin_hypercube(50, 3, 2025).unwrap();
        assert!(
            a.iter()
                .zip(&b)
                .all(|(p, q)| p.iter().zip(q).all(|(x, y)| x != y))
        );
        // A column depends on (seed, j, n) only: appending a dimension changes nothing.
        let c = latin_hypercube(50, 5, 2024).unwrap();
        assert!(a.iter().zip(&c).all(|(p, q)| p[..] == q[..3]));
    }

    #[test]
    fn latin_hypercube_reduces_the_error_of_the_mean() {
        // Normal marginals N(3, 0.5²), n = 1000. The LHS sample mean of one dimension is
        // (1/n)·Σₖ Xₖ with Xₖ drawn from stratum k alone, so its standard error is exactly
        // σ·√(Σₖ vₖ)/n, vₖ the variance of the standard normal truncated to the stratum
        // [Φ⁻¹(k/n), Φ⁻¹((k+1)/n)]: here 0.0011σ, against σ/√n = 0.032σ for Monte Carlo.
        let (n, d, mu, sigma) = (1000, 3, 3.0, 0.5);
        let normal = Distribution::Normal([mu, sigma]);
        let strata_var: f64 = (0..n)
            .map(|k| {
                let lo = standard_normal_quantile(k as f64 / n as f64);
                let hi = standard_normal_quantile((k + 1) as f64 / n as f64);
                Distribution::TruncatedNormal([0.0, 1.0, lo, hi])
                    .standard_deviation()
                    .powi(2)
            })
            .sum();
        let se_lhs = sigma * strata_var.sqrt() / n as f64;
        let se_mc = sigma / (n as f64).sqrt();
        assert!(se_lhs < se_mc / 20.0, "LHS {se_lhs:e} vs MC {se_mc:e}");
        // 10 seeds × 3 dimensions: every LHS mean within 4 of its standard errors; the RMS
        // of the Monte Carlo errors over the same 30 columns is that of N(0, se_mc²) (√(χ²₃₀/30)
        // in [0.556, 1.50] at 1e-4 each side), so Monte Carlo is ~30× further off.
        let (mut mc_sq, mut lhs_sq) = (0.0, 0.0);
        for seed in 1..=10 {
            let lhs = latin_hypercube(n, d, seed).unwrap();
            let mc = monte_carlo(n, d, seed).unwrap();
            for j in 0..d {
                let mean = |pts: &[Vec<f64>]| {
                    pts.iter().map(|p| normal.quantile(p[j])).sum::<f64>() / n as f64
                };
                let (e_lhs, e_mc) = (mean(&lhs) - mu, mean(&mc) - mu);
                assert!(e_lhs.abs() < 4.0 * se_lhs, "seed {seed}, {j}: {e_lhs:e}");
                lhs_sq += e_lhs * e_lhs;
                mc_sq += e_mc * e_mc;
            }
        }
        let (rms_lhs, rms_mc) = ((lhs_sq / 30.0).sqrt(), (mc_sq / 30.0).sqrt());
        assert!(
            (0.556..1.50).contains(&(rms_mc / se_mc)),
            "MC RMS {rms_mc:e}"
        );
        assert!(
            (0.556..1.50).contains(&(rms_lhs / se_lhs)),
            "LHS RMS {rms_lhs:e}"
        );
        eprintln!(
            "mean of N(3, 0.5²), n = 1000: LHS RMS error {rms_lhs:.2e} (s.e. {se_lhs:.2e}), \
             MC {rms_mc:.2e} (s.e. {se_mc:.2e})"
        );
    }

    // ---- Monte Carlo ----

    /// The Kolmogorov–Smirnov statistic D = sup |Fₙ − F| of a sample (sorted in place).
    fn ks_statistic(sample: &mut [f64], cdf: impl Fn(f64) -> f64) -> f64 {
        sample.sort_by(f64::total_cmp);
        let n = sample.len() as f64;
        sample
            .iter()
            .enumerate()
            .map(|(i, &x)| {
                let f = cdf(x);
                (f - i as f64 / n).max((i + 1) as f64 / n - f)
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn monte_carlo_sizes_bounds_and_reproducibility() {
        let a = monte_carlo(1000, 3, 5).unwrap();
        assert_eq!(a.len(), 1000);
        assert!(
            a.iter()
                .all(|p| p.len() == 3 && p.iter().all(|&u| u > 0.0 && u < 1.0))
        );
        assert_eq!(a, monte_carlo(1000, 3, 5).unwrap());
        let b = monte_carlo(1000, 3, 6).unwrap();
        assert!(
            a.iter()
                .zip(&b)
                .all(|(p, q)| p.iter().zip(q).all(|(x, y)| x != y))
        );
        // Prefix property, and appending a dimension changes nothing.
        let c = monte_carlo(1500, 4, 5).unwrap();
        assert!(a.iter().zip(&c).all(|(p, q)| p[..] == q[..3]));
        assert!(monte_carlo(0, 2, 1).unwrap().is_empty());
        // Sizes past the limit are refused, overflow included.
        assert!(monte_carlo(MAX_SAMPLED_VALUES + 1, 1, 1).is_err());
        assert!(monte_carlo(1 << 20, 1 << 20, 1).is_err());
        assert!(latin_hypercube(usize::MAX, 2, 1).is_err());
        assert!(latin_hypercube(2, usize::MAX, 1).is_err());
    }

    #[test]
    fn monte_carlo_samples_have_the_exact_moments_and_distributions() {
        // n = 20 000 per distribution, one dimension each. The sample mean within 4 standard
        // errors s/√n of mean(); the sample sd within 4 standard errors of
        // standard_deviation(), the delta-method s.e. √((m₄ − s⁴)/(4n s²)) from the sample's
        // fourth central moment m₄; the sample within the bounds; and Kolmogorov–Smirnov
        // against cdf(): D·√n < 1.95 (significance 0.001).
        let n = 20_000;
        let inf = f64::INFINITY;
        let dists = [
            Distribution::Uniform([-2.0, 5.0]),
            Distribution::Normal([3.0, 0.5]),
            Distribution::TruncatedNormal([1.0, 2.0, 0.0, 3.0]),
            Distribution::TruncatedNormal([0.0, 1.0, 1.5, inf]),
            Distribution::TruncatedNormal([0.0, 1.0, 5.0, 6.0]),
            Distribution::TruncatedNormal([10.0, 3.0, -inf, 8.0]),
        ];
        // The exact moments that the sample is held to, against closed forms.
        assert_eq!(dists[0].mean(), 1.5);
        assert!(rel(dists[0].standard_deviation(), 7.0 / 12f64.sqrt()) < 1e-15);
        assert_eq!((dists[1].mean(), dists[1].standard_deviation()), (3.0, 0.5));
        for d in &dists[2..] {
            let Distribution::TruncatedNormal(p) = *d else {
                unreachable!()
            };
            let (m, s) = closed_form(p[0], p[1], p[2], p[3]);
            assert!(
                rel(d.mean(), m) < 1e-12 && rel(d.standard_deviation(), s) < 1e-12,
                "{d:?}"
            );
        }
        let pts = monte_carlo(n, dists.len(), 20_260_518).unwrap();
        for (j, d) in dists.iter().enumerate() {
            d.validate("d").unwrap();
            let mut xs: Vec<f64> = pts.iter().map(|p| d.quantile(p[j])).collect();
            let (lo, hi) = match *d {
                Distribution::Uniform([a, b]) => (a, b),
                Distribution::Normal(_) => (-inf, inf),
                Distribution::TruncatedNormal([_, _, a, b]) => (a, b),
            };
            assert!(
                xs.iter().all(|&x| x >= lo && x <= hi),
                "{d:?}: out of bounds"
            );
            let nf = n as f64;
            let mean = xs.iter().sum::<f64>() / nf;
            let m2 = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / nf;
            let m4 = xs.iter().map(|x| (x - mean).powi(4)).sum::<f64>() / nf;
            let s = (m2 * nf / (nf - 1.0)).sqrt();
            let se_mean = s / nf.sqrt();
            let se_sd = ((m4 - m2 * m2) / (4.0 * nf * m2)).sqrt();
            let (em, es) = (
                (mean - d.mean()) / se_mean,
                (s - d.standard_deviation()) / se_sd,
            );
            assert!(
                em.abs() < 4.0,
                "{d:?}: mean {mean} vs {} ({em:.2} s.e.)",
                d.mean()
            );
            assert!(
                es.abs() < 4.0,
                "{d:?}: sd {s} vs {} ({es:.2} s.e.)",
                d.standard_deviation()
            );
            let ks = ks_statistic(&mut xs, |x| d.cdf(x)) * nf.sqrt();
            assert!(ks < 1.95, "{d:?}: KS {ks}");
            eprintln!("{d:?}: mean {em:+.2} s.e., sd {es:+.2} s.e., KS √n·D = {ks:.2}");
        }
    }

    #[test]
    fn points_do_not_change_between_builds() {
        // Golden values, recorded when the algorithm was fixed (shortest round-trip decimals,
        // so the comparison is bit for bit): a change here breaks the documented promise that
        // a seed gives the same study on every machine and in every future build.
        assert_eq!(
            latin_hypercube(4, 2, 2024).unwrap(),
            [
                [0.9013073304305842, 0.2716307070229096],
                [0.5252096329446503, 0.7123984469375697],
                [0.4036852276979237, 0.08522647976002021],
                [0.024820200554059396, 0.8946736238795269],
            ]
        );
        assert_eq!(
            monte_carlo(2, 2, 2024).unwrap(),
            [
                [0.5042931284412729, 0.7451305012912658],
                [0.17906458223127542, 0.6261864963536866],
            ]
        );
    }
}
