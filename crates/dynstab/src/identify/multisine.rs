//! Orthogonal phase-optimised multisine inputs for flight-test identification (docs/design-input.md).
//!
//! The design is Morelli's: E. A. Morelli, "Multiple input design for real-time parameter
//! estimation in the frequency domain", 13th IFAC Symposium on System Identification (2003);
//! Klein & Morelli, *Aircraft System Identification* (AIAA 2006), §9.4.
//!
//! - Over a period T the harmonics k·f0 (f0 = 1/T) inside the band are dealt out to the
//!   controls round-robin, so no two controls share a frequency: the signals are mutually
//!   orthogonal over T (in continuous time and on any grid of more than 2·k_max points per
//!   period), and the effect of each control can be told apart in the response.
//! - Each control's signal is u(t) = Σ a sin(2πkt/T + φ_k) with equal amplitudes (a flat power
//!   spectrum over its harmonics).
//! - The phases minimise the relative peak factor RPF = (max u − min u) / (2√2 · rms u) (1 for
//!   a single sine): the most excitation energy for a given range of deflection. From
//!   Schroeder's, Newman's (each also after iterative clipping, Van der Ouderaa, Schoukens &
//!   Renneboog 1988) and seeded pseudo-random starts, the L_p norm of u − c over a fine time
//!   grid is minimised by L-BFGS for p = 4, 8 … 128 in turn (the continuation of Guillaume,
//!   Schoukens, Pintelon & Kollár 1991, "Crest-factor minimization using nonlinear Chebyshev
//!   approximation methods", IEEE Trans. Instrum. Meas. 40(6)), the best few finished by a
//!   coordinate search on the range itself.
//! - Each signal is shifted in time (φ_k += k·θ0) to start at a zero crossing with the
//!   smallest slope, so the input leaves the trim smoothly and, being periodic, returns to it at
//!   every period's end; then its amplitudes are scaled so that its peak |u| is the requested
//!   amplitude.

use std::f64::consts::PI;

use serde::{Serialize, Serializer};

use crate::dynamics::Channel;
use crate::error::{Error, Result};

/// Fewest harmonics each control needs (one sine has nothing to optimise and no spread).
pub const MIN_HARMONICS_PER_CONTROL: usize = 2;

/// Fewest samples per period of the highest harmonic a sampled signal may have.
pub const MIN_SAMPLES_PER_PERIOD: f64 = 4.0;

/// Largest harmonic index k = f·T a design may use (T·f_hi at most this): it bounds the
/// optimisation's grid and time.
pub const MAX_HARMONIC: usize = 300;

/// Points of the optimisation grid per period of the highest harmonic: the grid misses a
/// peak between points by at most 1 − cos(π/32) ≈ 0.5 %, and every reported peak is refined
/// on the continuous signal.
const GRID_PER_HARMONIC_PERIOD: usize = 32;

/// Fewest points of the optimisation grid.
const MIN_GRID: usize = 512;

/// Points of the screening grid per period of the highest harmonic: the many starts of the
/// L_p continuation run their low exponents here, a quarter of the fine grid's cost.
const COARSE_GRID_PER_HARMONIC_PERIOD: usize = 8;

/// Fewest points of the screening grid.
const MIN_COARSE_GRID: usize = 128;

/// Iterations of the clipping stage from each start.
const CLIPPING_ITERATIONS: usize = 150;

/// Clipping level: the fraction of the half-range kept at each clipping iteration.
const CLIPPING_LEVEL: f64 = 0.9;

/// The work of the random starts' screening, in harmonics × coarse grid points per start:
/// the starts are this over K·N, between [`MIN_RANDOM_STARTS`] and [`MAX_RANDOM_STARTS`]. A sparse
/// set of harmonics (every third, as the round-robin deals them) has many local minima of the
/// peak factor, and it takes of the order of a hundred starts to find one under 1.1.
const SCREENING_WORK: usize = 480_000;

/// Fewest seeded pseudo-random starts.
const MIN_RANDOM_STARTS: usize = 8;

/// Most seeded pseudo-random starts.
const MAX_RANDOM_STARTS: usize = 128;

/// The screened starts that go on to the fine grid and the sharp exponents.
const FINALISTS: usize = 6;

/// The exponents p of the L_p continuation (Guillaume, Schoukens, Pintelon & Kollár 1991):
/// ‖u‖_p tends to max |u| as p grows, and each stage starts from the previous one's optimum,
/// where the sharper norm has no new local minimum nearby.
/// The first four screen the starts on the coarse grid, the last two finish on the fine one.
const LP_EXPONENTS: [i32; 6] = [4, 8, 16, 32, 64, 128];

/// The exponents of [`LP_EXPONENTS`] run on the coarse grid.
const SCREENING_EXPONENTS: usize = 4;

/// Largest number of quasi-Newton iterations at each exponent.
const LP_ITERATIONS: usize = 80;

/// Pairs (step, gradient change) the L-BFGS direction remembers (Nocedal 1980).
const LBFGS_MEMORY: usize = 6;

/// Largest phase change of a steepest-descent step (the first, and after a reset), rad.
const FIRST_STEP: f64 = 0.1;

/// A design: one multisine per control, all of period [`MultisineDesign::period`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MultisineDesign {
    /// Period T, s (the fundamental f0 = 1/T).
    pub period: f64,
    /// The band the harmonics were taken from, Hz.
    pub band_hz: [f64; 2],
    /// One signal per control, in the order asked for.
    pub controls: Vec<ControlMultisine>,
}

/// One control's multisine u(t) = Σ a_k sin(2π f_k t + φ_k).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControlMultisine {
    /// The control.
    #[serde(serialize_with = "channel_name")]
    pub control: Channel,
    /// The harmonic indices k (f_k = k/T), increasing.
    pub harmonics: Vec<usize>,
    /// The frequencies f_k = k/T, Hz.
    pub frequencies_hz: Vec<f64>,
    /// The amplitude a_k of each harmonic, rad (all equal: a flat spectrum).
    pub amplitudes: Vec<f64>,
    /// The phase φ_k of each harmonic, rad in [0, 2π), after the time shift that puts u(0) = 0.
    pub phases: Vec<f64>,
    /// (max u − min u) / (2√2 · rms u) over one period (1 for a single sine).
    pub relative_peak_factor: f64,
    /// Peak |u| over one period, rad (the requested amplitude).
    pub peak: f64,
    /// Root mean square of u over one period, rad (√(Σ a_k²/2)).
    pub rms: f64,
}

fn channel_name<S: Serializer>(c: &Channel, s: S) -> std::result::Result<S::Ok, S::Error> {
    s.serialize_str(c.name())
}

impl ControlMultisine {
    /// u(t), rad.
    pub fn value(&self, t: f64) -> f64 {
        self.frequencies_hz
            .iter()
            .zip(&self.amplitudes)
            .zip(&self.phases)
            .map(|((f, a), p)| a * (2.0 * PI * f * t + p).sin())
            .sum()
    }

    /// du/dt at t, rad/s.
    pub fn rate(&self, t: f64) -> f64 {
        self.frequencies_hz
            .iter()
            .zip(&self.amplitudes)
            .zip(&self.phases)
            .map(|((f, a), p)| a * 2.0 * PI * f * (2.0 * PI * f * t + p).cos())
            .sum()
    }
}

impl MultisineDesign {
    /// The highest frequency of any control, Hz.
    pub fn highest_frequency_hz(&self) -> f64 {
        self.controls
            .iter()
            .flat_map(|c| c.frequencies_hz.iter().copied())
            .fold(0.0, f64::max)
    }

    /// The largest sample interval for the design: [`MIN_SAMPLES_PER_PERIOD`] samples per
    /// period of its highest frequency, s.
    pub fn max_dt(&self) -> f64 {
        1.0 / (MIN_SAMPLES_PER_PERIOD * self.highest_frequency_hz())
    }

    /// The signals sampled every `dt` seconds over `periods` periods: the times `i·dt`,
    /// i = 0 … periods·T/dt (the last sample ends the last period, back at zero), and one
    /// column of values (rad) per control. `dt` must divide the period and give at least
    /// [`MIN_SAMPLES_PER_PERIOD`] samples per period of the highest harmonic.
    pub fn sample(&self, dt: f64, periods: usize) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
        let steps = self.steps_per_period(dt)?;
        if periods == 0 {
            return Err(Error::Request(
                "--periods must be at least 1 (the signals are orthogonal over whole periods)"
                    .into(),
            ));
        }
        let n = steps
            .checked_mul(periods)
            .filter(|n| *n <= 100_000_000)
            .ok_or_else(|| {
                Error::Request(format!(
                    "{periods} periods of {steps} samples are too many (at most 1e8 samples)"
                ))
            })?;
        let times: Vec<f64> = (0..=n).map(|i| i as f64 * dt).collect();
        let values = self
            .controls
            .iter()
            .map(|c| times.iter().map(|&t| c.value(t)).collect())
            .collect();
        Ok((times, values))
    }

    /// The samples per period at `dt`, checking `dt` against the highest harmonic and the
    /// period.
    pub fn steps_per_period(&self, dt: f64) -> Result<usize> {
        let max_dt = self.max_dt();
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::Request(format!(
                "--dt must be a positive number of seconds, got {dt}"
            )));
        }
        if dt > max_dt * (1.0 + 1e-12) {
            return Err(Error::Request(format!(
                "--dt {dt} s is too coarse for the highest harmonic, {:.6} Hz: it needs at least \
                 {MIN_SAMPLES_PER_PERIOD} samples per period, i.e. dt at most {max_dt:.6} s",
                self.highest_frequency_hz()
            )));
        }
        let ratio = self.period / dt;
        let steps = ratio.round();
        if (ratio - steps).abs() > 1e-9 * ratio {
            return Err(Error::Request(format!(
                "--dt {dt} s does not divide the period {} s into whole steps ({ratio:.6} of \
                 them): the signals are orthogonal over whole periods (choose dt = T/N, e.g. {} s)",
                self.period,
                self.period / steps.max(1.0)
            )));
        }
        // A finite positive ratio under 1e12 (dt ≥ max_dt's scale) fits in usize.
        Ok(steps as usize)
    }
}

/// Designs orthogonal phase-optimised multisines: for `controls` (surfaces, each once), the
/// harmonics of 1/`period` inside `band_hz` = [f_lo, f_hi] Hz dealt out round-robin, peak
/// |u| of control j equal to `amplitudes_rad[j]`.
pub fn design(
    controls: &[Channel],
    band_hz: [f64; 2],
    period: f64,
    amplitudes_rad: &[f64],
) -> Result<MultisineDesign> {
    check_request(controls, band_hz, period, amplitudes_rad)?;
    let sets = deal_harmonics(controls.len(), band_hz, period)?;
    let controls = controls
        .iter()
        .zip(amplitudes_rad)
        .zip(sets)
        .map(|((&control, &amplitude), harmonics)| {
            design_one(control, harmonics, period, amplitude)
        })
        .collect();
    Ok(MultisineDesign {
        period,
        band_hz,
        controls,
    })
}

/// The checks of [`design`] that do not need the harmonics.
fn check_request(
    controls: &[Channel],
    band_hz: [f64; 2],
    period: f64,
    amplitudes_rad: &[f64],
) -> Result<()> {
    if !(period.is_finite() && period > 0.0) {
        return Err(Error::Request(format!(
            "--period must be a positive number of seconds, got {period}"
        )));
    }
    let [lo, hi] = band_hz;
    if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && lo < hi) {
        return Err(Error::Request(format!(
            "--band {lo},{hi}: the band must be F_LO,F_HI in Hz with 0 ≤ F_LO < F_HI"
        )));
    }
    if controls.is_empty() {
        return Err(Error::Request(
            "no controls: name one or more of elevator, aileron, rudder (--controls)".into(),
        ));
    }
    if amplitudes_rad.len() != controls.len() {
        return Err(Error::Request(format!(
            "{} amplitudes for {} controls: give one amplitude per control (--amplitude)",
            amplitudes_rad.len(),
            controls.len()
        )));
    }
    for (i, c) in controls.iter().enumerate() {
        if *c == Channel::Throttle {
            return Err(Error::Request(
                "throttle: multisine design is for the control surfaces (elevator, aileron, \
                 rudder)"
                    .into(),
            ));
        }
        if controls[..i].contains(c) {
            return Err(Error::Request(format!(
                "the {} is named twice in --controls (each control gets its own harmonics once)",
                c.name()
            )));
        }
    }
    if let Some((c, a)) = controls
        .iter()
        .zip(amplitudes_rad)
        .find(|(_, a)| !(a.is_finite() && **a > 0.0))
    {
        return Err(Error::Request(format!(
            "the {}'s amplitude must be positive and finite, got {a} rad",
            c.name()
        )));
    }
    Ok(())
}

/// The band's harmonic indices for a period: k ≥ 1 with f_lo ≤ k/T ≤ f_hi (a relative
/// tolerance of 1e-9 keeps a harmonic that falls on an edge).
fn band_harmonics(band_hz: [f64; 2], period: f64) -> (usize, usize) {
    let lo = (band_hz[0] * period * (1.0 - 1e-9)).ceil().max(1.0);
    let hi = (band_hz[1] * period * (1.0 + 1e-9)).floor();
    // Saturating casts: a huge index is caught by MAX_HARMONIC.
    (lo as usize, hi.max(0.0) as usize)
}

/// The harmonics of each of `m` controls: the band's indices dealt round-robin.
fn deal_harmonics(m: usize, band_hz: [f64; 2], period: f64) -> Result<Vec<Vec<usize>>> {
    let (lo, hi) = band_harmonics(band_hz, period);
    if hi > MAX_HARMONIC {
        return Err(Error::Request(format!(
            "the band's top harmonic is k = T·f_hi = {hi}, more than {MAX_HARMONIC}: shorten \
             the period or lower f_hi"
        )));
    }
    let count = (hi + 1).saturating_sub(lo);
    let need = MIN_HARMONICS_PER_CONTROL * m;
    if count < need {
        return Err(Error::Request(format!(
            "the band {}–{} Hz holds {count} harmonics of 1/T = {:.6} Hz; {m} control(s) need \
             at least {need} ({MIN_HARMONICS_PER_CONTROL} each): make the period at least {} s \
             or widen the band",
            band_hz[0],
            band_hz[1],
            1.0 / period,
            shortest_period(m, band_hz)
        )));
    }
    let mut sets = vec![Vec::new(); m];
    for (i, k) in (lo..=hi).enumerate() {
        sets[i % m].push(k);
    }
    Ok(sets)
}

/// The shortest period whose band holds [`MIN_HARMONICS_PER_CONTROL`] harmonics per control:
/// the count rises only where a harmonic k/T reaches f_hi, i.e. at T = k/f_hi.
fn shortest_period(m: usize, band_hz: [f64; 2]) -> String {
    let need = MIN_HARMONICS_PER_CONTROL * m;
    for k in 1..=MAX_HARMONIC {
        let t = k as f64 / band_hz[1];
        let (lo, hi) = band_harmonics(band_hz, t);
        if (hi + 1).saturating_sub(lo) >= need {
            return format!("{t:.6}");
        }
    }
    "longer".into()
}

/// One control's signal: phases optimised, shifted to start at zero, scaled to `amplitude`.
fn design_one(
    control: Channel,
    harmonics: Vec<usize>,
    period: f64,
    amplitude: f64,
) -> ControlMultisine {
    let unit = UnitSignal::new(&harmonics, GRID_PER_HARMONIC_PERIOD, MIN_GRID);
    let coarse = UnitSignal::new(&harmonics, COARSE_GRID_PER_HARMONIC_PERIOD, MIN_COARSE_GRID);
    let phases = unit.optimise(&coarse);
    let phases = unit.start_at_zero(&phases);
    let (min, max) = unit.extremes(&phases);
    let peak_unit = max.max(-min);
    let scale = amplitude / peak_unit;
    let k = harmonics.len() as f64;
    let rms_unit = (k / 2.0).sqrt();
    ControlMultisine {
        control,
        frequencies_hz: harmonics.iter().map(|&h| h as f64 / period).collect(),
        amplitudes: vec![scale; harmonics.len()],
        phases,
        relative_peak_factor: (max - min) / (2.0 * 2f64.sqrt() * rms_unit),
        peak: amplitude,
        rms: scale * rms_unit,
        harmonics,
    }
}

/// A unit-amplitude multisine Σ sin(kθ + φ_k) in the phase θ = 2πt/T, with its basis sampled
/// on the optimisation grid.
struct UnitSignal {
    harmonics: Vec<f64>,
    /// sin(kθ_n) per harmonic.
    sin: Vec<Vec<f64>>,
    /// cos(kθ_n) per harmonic.
    cos: Vec<Vec<f64>>,
    /// The grid's θ_n = 2πn/N.
    theta: Vec<f64>,
}

impl UnitSignal {
    /// The signal on a grid of `per_period` points per period of the highest harmonic, at
    /// least `min_points`.
    fn new(harmonics: &[usize], per_period: usize, min_points: usize) -> UnitSignal {
        let k_max = harmonics.iter().copied().max().unwrap_or(1);
        let n = (per_period * k_max).max(min_points);
        let theta: Vec<f64> = (0..n).map(|i| 2.0 * PI * i as f64 / n as f64).collect();
        let harmonics: Vec<f64> = harmonics.iter().map(|&k| k as f64).collect();
        let sin = harmonics
            .iter()
            .map(|k| theta.iter().map(|t| (k * t).sin()).collect())
            .collect();
        let cos = harmonics
            .iter()
            .map(|k| theta.iter().map(|t| (k * t).cos()).collect())
            .collect();
        UnitSignal {
            harmonics,
            sin,
            cos,
            theta,
        }
    }

    /// The signal on the grid: Σ sin kθ cos φ + cos kθ sin φ.
    fn on_grid(&self, phases: &[f64]) -> Vec<f64> {
        let mut u = vec![0.0; self.theta.len()];
        for ((s, c), p) in self.sin.iter().zip(&self.cos).zip(phases) {
            let (sp, cp) = p.sin_cos();
            for ((u, s), c) in u.iter_mut().zip(s).zip(c) {
                *u += s * cp + c * sp;
            }
        }
        u
    }

    /// The continuous signal and its first two derivatives in θ.
    fn at(&self, phases: &[f64], theta: f64) -> (f64, f64, f64) {
        let mut out = (0.0, 0.0, 0.0);
        for (k, p) in self.harmonics.iter().zip(phases) {
            let (s, c) = (k * theta + p).sin_cos();
            out.0 += s;
            out.1 += k * c;
            out.2 -= k * k * s;
        }
        out
    }

    /// The best phases of every start: Schroeder's φ_i = −πi(i−1)/K (Schroeder 1970, the
    /// classic flat-spectrum start) and Newman's φ_i = π(i−1)²/K, each as is and improved by
    /// iterative clipping, and seeded pseudo-random draws (their number set by
    /// [`SCREENING_WORK`]). Every start runs the low exponents of the L_p continuation on the
    /// `coarse` grid; the [`FINALISTS`] of smallest range go on to the sharp exponents on the
    /// fine grid and a coordinate search on the range; the best range wins.
    fn optimise(&self, coarse: &UnitSignal) -> Vec<f64> {
        let k = self.harmonics.len();
        let kf = k as f64;
        let schroeder: Vec<f64> = (0..k)
            .map(|i| -PI * (i as f64) * (i as f64 + 1.0) / kf)
            .collect();
        let newman: Vec<f64> = (0..k).map(|i| PI * (i as f64).powi(2) / kf).collect();
        let mut starts = vec![
            self.clip(schroeder.clone()),
            self.clip(newman.clone()),
            schroeder,
            newman,
        ];
        // SplitMix64 (Steele, Lea & Flood 2014) from a fixed seed: the design is deterministic.
        let mut state: u64 = 2003;
        let mut next = move || {
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        };
        let random_starts = (SCREENING_WORK / (k * coarse.theta.len()).max(1))
            .clamp(MIN_RANDOM_STARTS, MAX_RANDOM_STARTS);
        for _ in 0..random_starts {
            starts.push(
                (0..k)
                    .map(|_| 2.0 * PI * (next() >> 11) as f64 / (1u64 << 53) as f64)
                    .collect(),
            );
        }
        let mut screened: Vec<(f64, Vec<f64>)> = starts
            .into_iter()
            .map(|start| {
                let x = coarse.lp_continuation(start, &LP_EXPONENTS[..SCREENING_EXPONENTS]);
                (Self::range(&self.on_grid(&x)), x)
            })
            .collect();
        // A stable sort on the range: ties keep the starts' order, deterministically.
        screened.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut best: Option<(f64, Vec<f64>)> = None;
        for (_, start) in screened.into_iter().take(FINALISTS) {
            let sharp = self.lp_continuation(start, &LP_EXPONENTS[SCREENING_EXPONENTS..]);
            let (range, phases) = self.coordinate_search(sharp);
            if best.as_ref().is_none_or(|(b, _)| range < *b) {
                best = Some((range, phases));
            }
        }
        // At least the four fixed starts ran.
        best.map(|(_, p)| p).unwrap_or_default()
    }

    /// The range max − min of a grid signal.
    fn range(u: &[f64]) -> f64 {
        let (lo, hi) = u
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        hi - lo
    }

    /// Iterative clipping (Van der Ouderaa et al. 1988): clip the signal to [`CLIPPING_LEVEL`]
    /// of its half-range about its mid-range, keep the phases of the clipped signal's
    /// components at the design's harmonics (its DFT on the grid), reset the amplitudes to
    /// the flat spectrum; the best phases seen are kept.
    fn clip(&self, mut phases: Vec<f64>) -> Vec<f64> {
        let n = self.theta.len() as f64;
        let mut best = (f64::INFINITY, phases.clone());
        for _ in 0..CLIPPING_ITERATIONS {
            let mut u = self.on_grid(&phases);
            let range = Self::range(&u);
            if range < best.0 {
                best = (range, phases.clone());
            }
            let (lo, hi) = u
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                    (lo.min(v), hi.max(v))
                });
            let mid = 0.5 * (lo + hi);
            let half = CLIPPING_LEVEL * 0.5 * (hi - lo);
            for v in &mut u {
                *v = v.clamp(mid - half, mid + half);
            }
            for ((s, c), p) in self.sin.iter().zip(&self.cos).zip(phases.iter_mut()) {
                // u ≈ b sin kθ + a cos kθ = R sin(kθ + φ) with φ = atan2(a, b).
                let b: f64 = s.iter().zip(&u).map(|(s, u)| s * u).sum::<f64>() * 2.0 / n;
                let a: f64 = c.iter().zip(&u).map(|(c, u)| c * u).sum::<f64>() * 2.0 / n;
                if a != 0.0 || b != 0.0 {
                    *p = a.atan2(b);
                }
            }
        }
        best.1
    }

    /// The L_p continuation (Guillaume et al. 1991): log ‖u‖_p on the grid minimised over the
    /// phases for each p of [`LP_EXPONENTS`] in turn, each from the previous optimum. Unlike
    /// the range, ‖u‖_p is smooth in the phases, so a quasi-Newton method moves all of them at
    /// once; at p = 128 it is within (N)^(1/128) − 1 of max |u| and the range search finishes.
    ///
    /// The norm is of u − c with an offset c optimised too (the last unknown): min over c of
    /// max |u − c| is half the range max u − min u, which the peak factor measures.
    fn lp_continuation(&self, phases: Vec<f64>, exponents: &[i32]) -> Vec<f64> {
        let k = phases.len();
        let mut x = phases;
        x.push(0.0);
        for &p in exponents {
            x = self.minimise_lp(x, p);
        }
        x.truncate(k);
        x
    }

    /// log ‖v‖_p of v = u − c, x = (φ_1 … φ_K, c), and its gradient in x. With
    /// r = v/max|v| (so r^p neither overflows nor underflows to all zeros),
    /// ∂ log ‖v‖_p/∂φ_j = Σ r^(p−1) cos(k_j θ + φ_j) / (max|v| Σ r^p), from
    /// ∂‖v‖_p^p/∂φ_j = p Σ v^(p−1) cos(k_j θ + φ_j), and ∂/∂c = −Σ r^(p−1) / (max|v| Σ r^p).
    /// `p` is even, so v^p = |v|^p.
    fn log_lp(&self, x: &[f64], p: i32, grad: &mut [f64]) -> f64 {
        let (phases, offset) = x.split_at(x.len() - 1);
        let mut u = self.on_grid(phases);
        u.iter_mut().for_each(|v| *v -= offset[0]);
        let m = u.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if m == 0.0 {
            // Only a degenerate (empty) signal is zero everywhere: nothing to improve.
            grad.iter_mut().for_each(|g| *g = 0.0);
            return f64::NEG_INFINITY;
        }
        let mut sum = 0.0;
        let w: Vec<f64> = u
            .iter()
            .map(|v| {
                let r = v / m;
                let r1 = r.powi(p - 1);
                sum += r1 * r;
                r1
            })
            .collect();
        for (((g, s), c), ph) in grad.iter_mut().zip(&self.sin).zip(&self.cos).zip(phases) {
            let (sp, cp) = ph.sin_cos();
            let d: f64 = w
                .iter()
                .zip(s.iter().zip(c))
                .map(|(w, (s, c))| w * (c * cp - s * sp))
                .sum();
            *g = d / (m * sum);
        }
        grad[phases.len()] = -w.iter().sum::<f64>() / (m * sum);
        m.ln() + sum.ln() / f64::from(p)
    }

    /// L-BFGS (Nocedal 1980) with a backtracking Armijo line search on log ‖u‖_p, at most
    /// [`LP_ITERATIONS`] iterations; stops when a step no longer lowers it by 1e-12 relative.
    fn minimise_lp(&self, mut x: Vec<f64>, p: i32) -> Vec<f64> {
        let k = x.len();
        let mut g = vec![0.0; k];
        let mut f = self.log_lp(&x, p, &mut g);
        let mut memory: Vec<(Vec<f64>, Vec<f64>, f64)> = Vec::new();
        let mut g_new = vec![0.0; k];
        for _ in 0..LP_ITERATIONS {
            let mut d = Self::lbfgs_direction(&g, &memory);
            let mut slope: f64 = d.iter().zip(&g).map(|(d, g)| d * g).sum();
            if memory.is_empty() || slope >= 0.0 {
                // Steepest descent, scaled to move the phases by at most FIRST_STEP.
                memory.clear();
                let gmax = g.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                if gmax == 0.0 {
                    break;
                }
                d = g.iter().map(|v| -v * FIRST_STEP / gmax).collect();
                slope = d.iter().zip(&g).map(|(d, g)| d * g).sum();
            }
            let Some((step, x_new, f_new)) = self.line_search(&x, &d, f, slope, p, &mut g_new)
            else {
                break;
            };
            let s: Vec<f64> = d.iter().map(|d| step * d).collect();
            let y: Vec<f64> = g_new.iter().zip(&g).map(|(a, b)| a - b).collect();
            let sy: f64 = s.iter().zip(&y).map(|(s, y)| s * y).sum();
            if sy > 1e-300 {
                if memory.len() == LBFGS_MEMORY {
                    memory.remove(0);
                }
                memory.push((s, y, 1.0 / sy));
            }
            let done = f - f_new <= 1e-12 * f.abs().max(1.0);
            x = x_new;
            f = f_new;
            std::mem::swap(&mut g, &mut g_new);
            if done {
                break;
            }
        }
        x
    }

    /// The L-BFGS two-loop recursion: −H·g from the remembered pairs (s, y, 1/sᵀy), with the
    /// initial H = (sᵀy/yᵀy)·I of the newest pair.
    fn lbfgs_direction(g: &[f64], memory: &[(Vec<f64>, Vec<f64>, f64)]) -> Vec<f64> {
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(a, b)| a * b).sum::<f64>();
        let mut q: Vec<f64> = g.iter().map(|v| -v).collect();
        let mut alpha = vec![0.0; memory.len()];
        for (i, (s, y, rho)) in memory.iter().enumerate().rev() {
            alpha[i] = rho * dot(s, &q);
            q.iter_mut().zip(y).for_each(|(q, y)| *q -= alpha[i] * y);
        }
        if let Some((_, y, rho)) = memory.last() {
            let gamma = 1.0 / (rho * dot(y, y));
            q.iter_mut().for_each(|q| *q *= gamma);
        }
        for (i, (s, y, rho)) in memory.iter().enumerate() {
            let beta = rho * dot(y, &q);
            q.iter_mut()
                .zip(s)
                .for_each(|(q, s)| *q += (alpha[i] - beta) * s);
        }
        q
    }

    /// Backtracking from the full step: the first of 1, ½, ¼ … (30 halvings) that lowers f
    /// by at least 1e-4 of the slope's promise (Armijo). The step, the point, its f (and its
    /// gradient in `g`); `None` when none does.
    fn line_search(
        &self,
        x: &[f64],
        d: &[f64],
        f: f64,
        slope: f64,
        p: i32,
        g: &mut [f64],
    ) -> Option<(f64, Vec<f64>, f64)> {
        let mut step = 1.0;
        for _ in 0..30 {
            let trial: Vec<f64> = x.iter().zip(d).map(|(x, d)| x + step * d).collect();
            let f_trial = self.log_lp(&trial, p, g);
            if f_trial <= f + 1e-4 * step * slope {
                return Some((step, trial, f_trial));
            }
            step *= 0.5;
        }
        None
    }

    /// Coordinate search on the grid's range max − min: each phase in turn moved by ±δ while
    /// that lowers the range; δ halves when a whole sweep finds nothing, from 0.3 rad to
    /// 1e-4 rad. Returns the range and the phases.
    fn coordinate_search(&self, mut phases: Vec<f64>) -> (f64, Vec<f64>) {
        let mut u = self.on_grid(&phases);
        let mut range = Self::range(&u);
        let mut trial = vec![0.0; u.len()];
        let mut delta = 0.3;
        let mut sweeps = 0;
        while delta > 1e-4 && sweeps < 400 {
            sweeps += 1;
            let mut improved = false;
            for ((phase, sin), cos) in phases.iter_mut().zip(&self.sin).zip(&self.cos) {
                for step in [delta, -delta] {
                    let p = *phase + step;
                    let (ds, dc) = (p.cos() - phase.cos(), p.sin() - phase.sin());
                    for (((t, u), s), c) in trial.iter_mut().zip(&u).zip(sin).zip(cos) {
                        *t = u + s * ds + c * dc;
                    }
                    let r = Self::range(&trial);
                    if r < range * (1.0 - 1e-12) {
                        range = r;
                        *phase = p;
                        std::mem::swap(&mut u, &mut trial);
                        improved = true;
                        break;
                    }
                }
            }
            if !improved {
                delta *= 0.5;
            }
        }
        (range, phases)
    }

    /// The extremes (min, max) of the continuous signal: every grid extremum near the grid's
    /// (within 5 % of the range, where the true peak may hide between points) refined by
    /// Newton's method on u′ = 0.
    fn extremes(&self, phases: &[f64]) -> (f64, f64) {
        let u = self.on_grid(phases);
        let n = u.len();
        let range = Self::range(&u);
        let (lo, hi) = u
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        let cell = 2.0 * PI / n as f64;
        let (mut min, mut max) = (lo, hi);
        for i in 0..n {
            let (prev, next) = (u[(i + n - 1) % n], u[(i + 1) % n]);
            let is_max = u[i] >= prev && u[i] >= next && u[i] > hi - 0.05 * range;
            let is_min = u[i] <= prev && u[i] <= next && u[i] < lo + 0.05 * range;
            if is_max || is_min {
                let v = self.refine_extremum(phases, self.theta[i], cell);
                max = max.max(v);
                min = min.min(v);
            }
        }
        (min, max)
    }

    /// Newton's method on u′(θ) = 0 from θ, kept within two grid cells; the value there.
    fn refine_extremum(&self, phases: &[f64], theta0: f64, cell: f64) -> f64 {
        let mut theta = theta0;
        for _ in 0..20 {
            let (_, d1, d2) = self.at(phases, theta);
            if d2 == 0.0 {
                break;
            }
            let step = d1 / d2;
            theta -= step;
            if (theta - theta0).abs() > 2.0 * cell {
                return self.at(phases, theta0).0;
            }
            if step.abs() < 1e-15 {
                break;
            }
        }
        self.at(phases, theta).0
    }

    /// The phases of the signal advanced to its zero crossing of smallest slope θ0 (found on
    /// the grid, refined by bisection): u_new(θ) = u(θ + θ0), φ_k ← φ_k + kθ0, in [0, 2π).
    fn start_at_zero(&self, phases: &[f64]) -> Vec<f64> {
        let u = self.on_grid(phases);
        let n = u.len();
        let mut best: Option<(f64, f64)> = None;
        for i in 0..n {
            let (a, b) = (u[i], u[(i + 1) % n]);
            if a == 0.0 || a.signum() != b.signum() {
                let t0 = self.theta[i];
                let t1 = t0 + 2.0 * PI / n as f64;
                let root = self.bisect(phases, t0, t1);
                let slope = self.at(phases, root).1.abs();
                if best.is_none_or(|(s, _)| slope < s) {
                    best = Some((slope, root));
                }
            }
        }
        // A zero-mean signal crosses zero in every period; none found leaves the phases.
        let theta0 = best.map_or(0.0, |(_, r)| r);
        self.harmonics
            .iter()
            .zip(phases)
            .map(|(k, p)| (p + k * theta0).rem_euclid(2.0 * PI))
            .collect()
    }

    /// Bisection of u on [a, b] where u changes sign, to the last bit.
    fn bisect(&self, phases: &[f64], mut a: f64, mut b: f64) -> f64 {
        let mut ua = self.at(phases, a).0;
        if ua == 0.0 {
            return a;
        }
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if m <= a || m >= b {
                break;
            }
            let um = self.at(phases, m).0;
            if um == 0.0 {
                return m;
            }
            if um.signum() == ua.signum() {
                a = m;
                ua = um;
            } else {
                b = m;
            }
        }
        let ub = self.at(phases, b).0;
        if ub.abs() < ua.abs() { b } else { a }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonics_are_dealt_round_robin_inside_the_band() {
        // T = 20 s, 0.1–2 Hz: k = 2 … 40, 39 harmonics over 3 controls.
        let sets = deal_harmonics(3, [0.1, 2.0], 20.0).unwrap();
        assert_eq!(sets[0][..3], [2, 5, 8]);
        assert_eq!(sets[1][..3], [3, 6, 9]);
        assert_eq!(sets[2][..3], [4, 7, 10]);
        assert_eq!(sets.iter().map(Vec::len).sum::<usize>(), 39);
        // 0–0.25 Hz at T = 8 s: k = 1, 2 only; two controls need 4 → the period at 16 s.
        let e = deal_harmonics(2, [0.0, 0.25], 8.0).unwrap_err().to_string();
        assert!(e.contains("at least 16.000000 s"), "{e}");
    }

    #[test]
    fn one_control_of_five_harmonics_has_a_low_peak_factor_and_starts_at_zero() {
        let d = design(&[Channel::Elevator], [0.2, 1.0], 5.0, &[0.05]).unwrap();
        let c = &d.controls[0];
        assert_eq!(c.harmonics, vec![1, 2, 3, 4, 5]);
        assert!(c.relative_peak_factor < 1.1, "{}", c.relative_peak_factor);
        assert!(c.value(0.0).abs() < 1e-15);
        // The rms of a sum of sines of distinct frequencies: √(Σa²/2).
        assert!((c.rms - c.amplitudes[0] * (2.5f64).sqrt()).abs() < 1e-15);
    }
}
