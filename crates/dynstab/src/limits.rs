//! Resource limits: the memory and processor time a run will need, estimated before it starts,
//! and the caps it may not pass (docs/robustness.md).
//!
//! Every estimate is computed from the run's settings alone (rows, frequencies, runs, vortices,
//! turbulence samples) in 128-bit integers, so it cannot overflow, and checked against
//! [`Limits`] before anything large is allocated: a run that would exhaust the machine or take
//! hours is refused with the estimate, the cap and the way to raise it, instead of aborting on
//! a failed allocation or running without an end in sight.
//!
//! The processor-time figures are rough: per-unit costs measured on the reference machine (one
//! core of the 2-core CI machine, release build; docs/robustness.md), so a faster machine takes
//! less. They guard against runs that are wrong by orders of magnitude, not against a second.

use std::fmt;

use serde::Serialize;

use crate::dynamics::{Sample, SimulationOptions, WindField};
use crate::scenario::Scenario;

/// One gibibyte, bytes.
pub const GIB: u128 = 1 << 30;

/// Default memory cap, bytes: 4 GiB (a sixth of the 24 GiB reference machine, so several runs
/// and the rest of the system fit beside it).
pub const DEFAULT_MAX_MEMORY_BYTES: u128 = 4 * GIB;

/// Default processor-time cap, s (estimated; one minute: far above any ordinary run, which
/// takes seconds, and below `bode --points 1e7`, 89 s).
pub const DEFAULT_MAX_CPU_SECONDS: f64 = 60.0;

/// Most values a sweep specification may list or generate (`NAME=START:STOP:COUNT`): a hard
/// cap checked while parsing, before the values are allocated (the run estimate then applies
/// the memory and time caps).
pub const MAX_SWEEP_VALUES: usize = 1_000_000;

/// Estimated processor time of one fixed-step RK4 step of the 6-DOF model with its output row
/// (four derivative evaluations), s: 1e5 steps (`simulate navion --duration 100 --dt 0.001`)
/// in ≈ 0.1 s on the reference machine.
const CPU_SECONDS_PER_STEP: f64 = 1.0e-6;

/// Estimated processor time of one Bode frequency (complex evaluation of the transfer
/// function and phase unwrapping), s: 1e7 points in 89 s on the reference machine.
const CPU_SECONDS_PER_BODE_POINT: f64 = 9.0e-6;

/// Estimated processor time of one generated Dryden sample, s: `dutch-roll navion --gust
/// dryden:1,100 --duration 9e4 --dt 0.2` (9·10⁶ samples, 4.5·10⁵ steps) in 1.07 s on the
/// loaded reference machine, less the steps' share.
const CPU_SECONDS_PER_TURBULENCE_SAMPLE: f64 = 9.0e-8;

/// Estimated processor time of one RK4 step of the 2-DOF Dutch-roll model with its output row,
/// s: `dutch-roll navion --crosswind step:5 --duration 9e5 --dt 0.2` (4.5·10⁶ steps) in 2.8 s
/// on the loaded reference machine.
const CPU_SECONDS_PER_DUTCH_ROLL_STEP: f64 = 6.0e-7;

/// Bytes of one Dutch-roll output row: five `f64` columns (t, β, β_air, r, β_g) and the
/// vectors' spare capacity (measured: 218 MB peak for 4.5·10⁶ rows).
const BYTES_PER_DUTCH_ROLL_ROW: u128 = 5 * 8 * 2;

/// Bytes of one Bode point (frequency, magnitude, dB, phase) and of its share of the
/// frequency vector and the CSV/JSON text it is printed as.
const BYTES_PER_BODE_POINT: u128 = 4 * 8 + 8 + 160;

/// Most cycles an `oscillate` run may take (`--cycles`): a forced oscillation converges in a
/// few cycles (the default is 4; docs/uvlm.md), so thousands only hide a mistyped number.
pub const MAX_OSCILLATION_CYCLES: usize = 1_000;

/// Most time steps per cycle of an `oscillate` run (`--steps-per-cycle`): ten times the
/// Courant rule's own ceiling of 2,000.
pub const MAX_STEPS_PER_CYCLE: usize = 20_000;

/// Longest wake an `oscillate` run may keep before its steady tail (`--wake-length`),
/// reference chords: the wake's influence on the body has decayed to well under 10⁻³ of the
/// near wake's within 100 chords (docs/uvlm.md, "Wake length").
pub const MAX_WAKE_LENGTH_CHORDS: f64 = 1_000.0;

/// Estimated processor time of one bound or prescribed-wake ring evaluation while the
/// unsteady lattice builds its influence matrices, s (four Biot–Savart segments): a 256-ring
/// plate with a 161-row wake behind 32 edges (2.6·10⁶ evaluations) set up in 0.24–0.36 s on
/// the reference machine.
const CPU_SECONDS_PER_RING_SETUP: f64 = 1.5e-7;

/// Estimated processor time of one cored ring evaluation of the free wake's convection, s: a
/// 12-ring plate with 77 free rows behind 6 edges (2.1·10⁷ evaluations) in 4.6 s.
const CPU_SECONDS_PER_FREE_WAKE_RING: f64 = 2.5e-7;

/// Estimated processor time of one multiply-add of the unsteady lattice's per-step products
/// (LU solve, bound and wake influence), s: 5.3–8·10⁻¹⁰ measured (a 256-ring plate, 16 and 163
/// wake columns per edge), rounded up.
const CPU_SECONDS_PER_STEP_MAC: f64 = 1.0e-9;

/// Estimated processor time of one multiply-add of the dense LU factorisation, s.
const CPU_SECONDS_PER_LU_FLOP: f64 = 1.0e-9;

/// Bytes per history row of an `oscillate` run: the history (t, value, rate, six
/// coefficients), its table (up to ten columns) and the fit's copies of the record, rounded
/// up.
const BYTES_PER_OSCILLATION_ROW: u128 = 512;

/// The size of one unsteady-lattice run, from its settings (before anything is allocated).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UvlmRunSize {
    /// Bound rings (unknowns).
    pub rings: u128,
    /// Shedding trailing edges (strips).
    pub trailing_edges: u128,
    /// Trailing-edge nodes (one row of wake nodes).
    pub wake_nodes: u128,
    /// Wake rows kept: wake length / (V·Δt), rounded up.
    pub wake_rows: u128,
    /// Prescribed-wake influence columns per trailing edge (`wake_rows` unless grouped).
    pub wake_columns: u128,
    /// Time steps (the history has one row more).
    pub steps: u128,
    /// Free wake (convected every step).
    pub free_wake: bool,
}

impl UvlmRunSize {
    /// Peak bytes of the run's matrices and wake: Aᵀ and its LU (2 × 8n²), the bound velocity
    /// matrix in f64 and f32 (16n² + 8n²), the wake influence in f64 and f32 (36·n·columns),
    /// the steady start's wash (8·n·edges) and the wake's nodes and strengths.
    fn matrix_bytes(&self) -> u128 {
        let n = self.rings;
        let n2 = n.saturating_mul(n);
        let columns = self.wake_columns.saturating_mul(self.trailing_edges);
        let nodes = self
            .wake_rows
            .saturating_add(1)
            .saturating_mul(self.wake_nodes);
        n2.saturating_mul(40)
            .saturating_add(n.saturating_mul(columns).saturating_mul(36))
            .saturating_add(n.saturating_mul(self.trailing_edges).saturating_mul(8))
            .saturating_add(nodes.saturating_mul(48))
            .saturating_add(
                self.wake_rows
                    .saturating_mul(self.trailing_edges)
                    .saturating_mul(8),
            )
    }

    /// Bytes of the run's history and what is fitted from it.
    fn history_bytes(&self) -> u128 {
        self.steps
            .saturating_add(1)
            .saturating_mul(BYTES_PER_OSCILLATION_ROW)
    }

    /// Estimated processor time, s: the influence matrices and LU, then every step's products
    /// (prescribed) or the wake's convection (free).
    fn cpu_seconds(&self) -> f64 {
        let n = self.rings as f64;
        let rows = self.wake_rows as f64;
        let edges = self.trailing_edges as f64;
        let setup = CPU_SECONDS_PER_RING_SETUP * (3.0 * n * n + 2.0 * n * edges * rows)
            + CPU_SECONDS_PER_LU_FLOP * 2.0 / 3.0 * n * n * n;
        let per_step = match self.free_wake {
            false => {
                CPU_SECONDS_PER_STEP_MAC
                    * (3.0 * n * n + 3.0 * n * self.wake_columns as f64 * edges)
            }
            true => {
                let wake_rings = rows * edges;
                CPU_SECONDS_PER_FREE_WAKE_RING
                    * (rows * self.wake_nodes as f64 * (wake_rings + n) + 2.0 * n * wake_rings)
            }
        };
        setup + per_step * self.steps as f64
    }
}

/// The caps a run may not pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Memory, bytes.
    pub max_memory_bytes: u128,
    /// Estimated processor time, s.
    pub max_cpu_seconds: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_memory_bytes: DEFAULT_MAX_MEMORY_BYTES,
            max_cpu_seconds: DEFAULT_MAX_CPU_SECONDS,
        }
    }
}

/// What a run will need, estimated from its settings before it starts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    /// The run, in words ("a simulation of 100000001 rows").
    pub what: String,
    /// Memory, bytes.
    pub memory_bytes: u128,
    /// Processor time, s (rough; see the module documentation).
    pub cpu_seconds: f64,
}

/// Which cap a run would pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Resource {
    /// [`Limits::max_memory_bytes`].
    Memory,
    /// [`Limits::max_cpu_seconds`].
    CpuTime,
}

/// A run refused before it started: its estimate, and the cap it would pass.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitExceeded {
    /// The estimate.
    pub estimate: Estimate,
    /// The cap passed.
    pub resource: Resource,
    /// The caps in force.
    pub limits: Limits,
}

impl fmt::Display for LimitExceeded {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = &self.estimate;
        match self.resource {
            Resource::Memory => write!(
                f,
                "{} needs about {} of memory (estimate), more than the cap of {}",
                e.what,
                format_bytes(e.memory_bytes),
                format_bytes(self.limits.max_memory_bytes)
            ),
            Resource::CpuTime => write!(
                f,
                "{} needs about {} of processor time (estimate), more than the cap of {}",
                e.what,
                format_seconds(e.cpu_seconds),
                format_seconds(self.limits.max_cpu_seconds)
            ),
        }
    }
}

impl std::error::Error for LimitExceeded {}

impl From<LimitExceeded> for crate::Error {
    fn from(e: LimitExceeded) -> Self {
        crate::Error::InvalidInput(e.to_string())
    }
}

impl Estimate {
    /// Refuses the run if it would pass a cap (memory first).
    pub fn check(&self, limits: &Limits) -> Result<(), LimitExceeded> {
        let resource = if self.memory_bytes > limits.max_memory_bytes {
            Resource::Memory
        } else if self.cpu_seconds.is_nan() || self.cpu_seconds > limits.max_cpu_seconds {
            Resource::CpuTime
        } else {
            return Ok(());
        };
        Err(LimitExceeded {
            estimate: self.clone(),
            resource,
            limits: *limits,
        })
    }

    /// One simulation: `duration/dt + 1` output rows of [`Sample`] (the whole trajectory is
    /// kept), one RK4 step per row, and the turbulence samples the wind stores. Settings that
    /// [`SimulationOptions::validate`] refuses give a zero-row estimate (validate reports them).
    pub fn simulation(options: &SimulationOptions, wind: &dyn WindField) -> Estimate {
        let rows = rows(options);
        let turbulence = turbulence_samples(wind, options.duration);
        Estimate {
            what: format!("a simulation of {} rows", format_count(rows)),
            memory_bytes: rows * std::mem::size_of::<Sample>() as u128 + turbulence * 8,
            cpu_seconds: rows as f64 * CPU_SECONDS_PER_STEP
                + turbulence as f64 * CPU_SECONDS_PER_TURBULENCE_SAMPLE,
        }
    }

    /// A scenario's run ([`Estimate::simulation`] of its options and wind).
    pub fn scenario(scenario: &Scenario) -> Estimate {
        Estimate::simulation(&scenario.options, scenario.wind.as_ref())
    }

    /// A streamed run (`simulate --output-dt`, `commands::simulate::run_prepared`): every RK4
    /// step is computed, but only the rows due every `output_dt` are kept, so the memory is that
    /// of `duration/output_dt + 1` rows (at most the steps' rows) and the processor time that of
    /// every step.
    pub fn streamed_scenario(scenario: &Scenario, output_dt: Option<f64>) -> Estimate {
        let full = Estimate::scenario(scenario);
        let Some(output_dt) = output_dt.filter(|d| d.is_finite() && *d > 0.0) else {
            return full;
        };
        let steps = rows(&scenario.options);
        // Float to integer saturates; a non-finite or huge ratio keeps the steps' count.
        let kept = ((scenario.options.duration / output_dt).ceil() as u128 + 1).min(steps);
        let turbulence = turbulence_samples(scenario.wind.as_ref(), scenario.options.duration);
        Estimate {
            what: format!(
                "a simulation of {} steps keeping {} rows",
                format_count(steps),
                format_count(kept)
            ),
            memory_bytes: kept * std::mem::size_of::<Sample>() as u128 + turbulence * 8,
            cpu_seconds: full.cpu_seconds,
        }
    }

    /// A sweep of `runs` runs of `scenario`: every trajectory is kept (for the table and the
    /// plot), and each run builds its own turbulence.
    pub fn sweep(scenario: &Scenario, runs: usize) -> Estimate {
        let one = Estimate::scenario(scenario);
        let n = runs as u128;
        Estimate {
            what: format!(
                "a sweep of {} runs of {} rows each",
                format_count(n),
                format_count(rows(&scenario.options))
            ),
            memory_bytes: one.memory_bytes.saturating_mul(n),
            cpu_seconds: one.cpu_seconds * runs as f64,
        }
    }

    /// A 2-DOF Dutch-roll run of `duration_s / dt_s` RK4 steps whose disturbances store
    /// `turbulence_samples` generated samples (`report::DutchRollOptions::estimate`). Settings
    /// that the run refuses (dt ≤ 0, non-finite) give a zero-row estimate.
    pub fn dutch_roll(duration_s: f64, dt_s: f64, turbulence_samples: f64) -> Estimate {
        let steps = (duration_s / dt_s).round();
        let rows = if steps.is_finite() && steps >= 0.0 {
            (steps as u128).saturating_add(1)
        } else {
            0
        };
        let turbulence = if turbulence_samples.is_finite() && turbulence_samples > 0.0 {
            turbulence_samples.ceil() as u128
        } else if turbulence_samples.is_nan() || turbulence_samples <= 0.0 {
            0
        } else {
            u128::MAX / 16
        };
        Estimate {
            what: format!(
                "a Dutch-roll run of {} rows with {} turbulence samples",
                format_count(rows),
                format_count(turbulence)
            ),
            memory_bytes: rows
                .saturating_mul(BYTES_PER_DUTCH_ROLL_ROW)
                .saturating_add(turbulence.saturating_mul(8)),
            cpu_seconds: rows as f64 * CPU_SECONDS_PER_DUTCH_ROLL_STEP
                + turbulence as f64 * CPU_SECONDS_PER_TURBULENCE_SAMPLE,
        }
    }

    /// An `oscillate` run of the unsteady lattice: `runs` (a sweep's frequencies, each
    /// followed by its coarser-step check when made), up to `parallel` of them at once. Memory
    /// is the matrices of the largest run times the runs at once plus every history (all are
    /// kept for the document); time is the sum of the runs' (rough, one core).
    pub fn oscillation(runs: &[UvlmRunSize], parallel: usize) -> Estimate {
        let at_once = (parallel.max(1) as u128).min(runs.len() as u128);
        let matrices = runs
            .iter()
            .map(UvlmRunSize::matrix_bytes)
            .max()
            .unwrap_or(0);
        let histories = runs
            .iter()
            .fold(0u128, |a, r| a.saturating_add(r.history_bytes()));
        let largest = runs.iter().max_by_key(|r| r.matrix_bytes());
        let steps = runs.iter().fold(0u128, |a, r| a.saturating_add(r.steps));
        Estimate {
            what: match largest {
                Some(r) => format!(
                    "an unsteady-lattice run of {} time steps in all ({} runs; the largest {} rings, \
                     {} wake rows × {} trailing edges{})",
                    format_count(steps),
                    runs.len(),
                    format_count(r.rings),
                    format_count(r.wake_rows),
                    format_count(r.trailing_edges),
                    if r.free_wake { ", free wake" } else { "" }
                ),
                None => "an unsteady-lattice run".into(),
            },
            memory_bytes: matrices.saturating_mul(at_once).saturating_add(histories),
            cpu_seconds: runs.iter().map(UvlmRunSize::cpu_seconds).sum(),
        }
    }

    /// A Bode response at `points` frequencies.
    pub fn bode(points: usize) -> Estimate {
        let n = points as u128;
        Estimate {
            what: format!("a frequency response at {} frequencies", format_count(n)),
            memory_bytes: n * BYTES_PER_BODE_POINT,
            cpu_seconds: points as f64 * CPU_SECONDS_PER_BODE_POINT,
        }
    }
}

/// Output rows of a simulation (`duration/dt` steps and the initial row), 0 for settings that
/// are not a valid run.
fn rows(options: &SimulationOptions) -> u128 {
    let steps = (options.duration / options.dt).round();
    if steps.is_finite() && steps >= 0.0 {
        // `as` saturates: a count beyond u128 (impossible for f64 < 2^128) stays at the maximum.
        (steps as u128).saturating_add(1)
    } else {
        0
    }
}

/// Turbulence samples a wind field stores over `duration_s`, 0 when it stores none.
fn turbulence_samples(wind: &dyn WindField, duration_s: f64) -> u128 {
    let n = wind.stored_samples(duration_s);
    if n.is_finite() && n > 0.0 {
        n.ceil() as u128
    } else if n.is_nan() || n <= 0.0 {
        0
    } else {
        u128::MAX / 16
    }
}

/// Bytes in binary units ("512 MiB", "4.0 GiB", "7.3e+03 TiB"): never a saturated integer.
pub fn format_bytes(bytes: u128) -> String {
    let b = bytes as f64;
    const KIB: f64 = 1024.0;
    if b < KIB {
        format!("{bytes} B")
    } else if b < KIB * KIB {
        format!("{:.0} KiB", b / KIB)
    } else if b < KIB.powi(3) {
        format!("{:.0} MiB", b / KIB.powi(2))
    } else if b < KIB.powi(4) {
        format!("{:.1} GiB", b / KIB.powi(3))
    } else if b < KIB.powi(4) * 1e3 {
        format!("{:.0} TiB", b / KIB.powi(4))
    } else {
        format!("{:.1e} TiB", b / KIB.powi(4))
    }
}

/// Seconds as "12 s", "3.5 min", "2.1 h", "4.2e+03 days".
pub fn format_seconds(s: f64) -> String {
    if !s.is_finite() {
        "an unbounded time".into()
    } else if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else if s < 172_800.0 {
        format!("{:.1} h", s / 3600.0)
    } else if s < 8.64e7 {
        format!("{:.0} days", s / 86_400.0)
    } else {
        format!("{:.1e} days", s / 86_400.0)
    }
}

/// A count, exact up to a billion, in scientific notation beyond.
fn format_count(n: u128) -> String {
    if n <= 1_000_000_000 {
        n.to_string()
    } else {
        format!("{:.2e}", n as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{Calm, CombinedWind};
    use crate::io::wind_spec::parse_wind;

    fn options(duration: f64, dt: f64) -> SimulationOptions {
        SimulationOptions {
            duration,
            dt,
            ..SimulationOptions::default()
        }
    }

    #[test]
    fn simulation_memory_is_rows_times_the_row_size() {
        let e = Estimate::simulation(&options(10.0, 0.01), &Calm);
        assert_eq!(e.memory_bytes, 1001 * std::mem::size_of::<Sample>() as u128);
        assert!(e.check(&Limits::default()).is_ok());
    }

    #[test]
    fn simulate_duration_100000_dt_0_001_is_refused_before_it_starts() {
        // The case: 1e8 rows (the old row cap allowed it) abort on allocation.
        let e = Estimate::simulation(&options(100_000.0, 0.001), &Calm);
        let err = e.check(&Limits::default()).unwrap_err();
        assert_eq!(err.resource, Resource::Memory);
        let msg = err.to_string();
        assert!(
            msg.contains("100000001 rows") && msg.contains("GiB") && msg.contains("cap of 4.0 GiB"),
            "{msg}"
        );
    }

    #[test]
    fn dryden_with_a_nanosecond_step_is_counted_in_the_estimate() {
        let wind = CombinedWind {
            parts: vec![parse_wind("dryden:1,100,50,1,1e-9").unwrap()],
        };
        let e = Estimate::simulation(&options(30.0, 0.01), &wind);
        // 3e10 samples of 8 bytes.
        assert!(e.memory_bytes >= 30 * 8 * 1_000_000_000, "{e:?}");
        assert!(e.check(&Limits::default()).is_err());
    }

    #[test]
    fn bode_of_ten_million_points_passes_the_time_cap_and_huge_counts_do_not_overflow() {
        let e = Estimate::bode(10_000_000);
        let err = e.check(&Limits::default()).unwrap_err();
        assert_eq!(err.resource, Resource::CpuTime);
        assert!(err.to_string().contains("processor time"), "{err}");
        let e = Estimate::bode(usize::MAX);
        assert_eq!(e.memory_bytes, usize::MAX as u128 * BYTES_PER_BODE_POINT);
        assert!(e.check(&Limits::default()).is_err());
        assert!(Estimate::bode(200).check(&Limits::default()).is_ok());
    }

    #[test]
    fn byte_figures_never_saturate() {
        assert_eq!(format_bytes(512), "512 B");
        assert_eq!(format_bytes(4 * GIB), "4.0 GiB");
        // 8·2^64 bytes: printed as a number of TiB, not "137439039488 GiB".
        let s = format_bytes(8 * (u64::MAX as u128));
        assert!(s.ends_with("TiB") && s.contains('e'), "{s}");
        assert_eq!(format_seconds(30.0), "30 s");
        assert_eq!(format_seconds(f64::INFINITY), "an unbounded time");
    }

    #[test]
    fn nan_time_estimates_are_refused() {
        let e = Estimate {
            what: "x".into(),
            memory_bytes: 0,
            cpu_seconds: f64::NAN,
        };
        assert_eq!(
            e.check(&Limits::default()).unwrap_err().resource,
            Resource::CpuTime
        );
    }

    #[test]
    fn a_streamed_run_needs_the_memory_of_its_kept_rows_and_the_time_of_its_steps() {
        let mut long =
            Scenario::new(crate::aircraft::Aircraft::load_named_or_file("navion").unwrap());
        long.options = options(100_000.0, 0.001);
        let full = Estimate::scenario(&long);
        let streamed = Estimate::streamed_scenario(&long, Some(100.0));
        // 10⁸ steps, 1001 rows kept.
        assert_eq!(
            streamed.memory_bytes,
            1001 * std::mem::size_of::<Sample>() as u128
        );
        assert_eq!(streamed.cpu_seconds, full.cpu_seconds);
        assert!(full.memory_bytes > 10_000 * streamed.memory_bytes);
        assert_eq!(Estimate::streamed_scenario(&long, None), full);
        // An output step finer than the integration step keeps at most every step.
        let fine = Estimate::streamed_scenario(&long, Some(1e-9));
        assert_eq!(fine.memory_bytes, full.memory_bytes);
    }
}
