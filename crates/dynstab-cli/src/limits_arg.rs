//! The `--max-memory` and `--max-cpu` flags of the commands whose runs can grow without bound
//! (simulate, sweep, bode, dutch-roll, derivatives): the run's estimate is checked against them
//! before it starts.

use clap::Args;
use dynstab::limits::{
    DEFAULT_MAX_CPU_SECONDS, DEFAULT_MAX_MEMORY_BYTES, Estimate, GIB, Limits, Resource,
};

/// Caps on what one run may use (docs/robustness.md).
#[derive(Args, Debug, Clone, Copy, Default)]
pub struct LimitsArg {
    /// Refuse a run whose estimated memory exceeds GIB gibibytes [default: 4].
    #[arg(long, value_name = "GIB")]
    pub max_memory: Option<f64>,
    /// Refuse a run whose estimated processor time exceeds SECONDS [default: 60].
    #[arg(long, value_name = "SECONDS")]
    pub max_cpu: Option<f64>,
}

impl LimitsArg {
    /// The caps: the flags where given, the library's defaults otherwise.
    pub fn limits(&self) -> anyhow::Result<Limits> {
        let mut limits = Limits::default();
        if let Some(gib) = self.max_memory {
            if !gib.is_finite() || gib <= 0.0 {
                anyhow::bail!("--max-memory must be a positive number of GiB, got {gib}");
            }
            // `as` saturates, so a huge cap is simply no cap.
            limits.max_memory_bytes = (gib * GIB as f64) as u128;
        }
        if let Some(s) = self.max_cpu {
            if s.is_nan() || s <= 0.0 {
                anyhow::bail!("--max-cpu must be a positive number of seconds, got {s}");
            }
            limits.max_cpu_seconds = s;
        }
        Ok(limits)
    }

    /// Refuses the run if its estimate passes a cap, naming the estimate, the cap and the flag
    /// that raises it.
    pub fn check(&self, estimate: &Estimate) -> anyhow::Result<()> {
        let limits = self.limits()?;
        estimate.check(&limits).map_err(|e| {
            let flag = match e.resource {
                Resource::Memory => format!(
                    "--max-memory GIB (default {} GiB)",
                    DEFAULT_MAX_MEMORY_BYTES / GIB
                ),
                Resource::CpuTime => {
                    format!("--max-cpu SECONDS (default {DEFAULT_MAX_CPU_SECONDS} s)")
                }
            };
            anyhow::anyhow!("{e}; make the run smaller, or raise the cap with {flag}")
        })
    }
}
