//! `dynstab trim`: steady straight flight (level or climbing) or a level turn.

use clap::Args;
use dynstab::commands::CommandOutput;
use dynstab::commands::trim::{self, TrimRequest};

use crate::args::{AircraftArgs, print_notes};
use crate::output::{emit, print_json_sorted, warning};

/// Trim for steady, straight, wings-level flight.
#[derive(Args)]
pub struct TrimArgs {
    #[command(flatten)]
    aircraft: AircraftArgs,
    /// Flight-path angle, degrees (positive climbing).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    gamma: f64,
    /// Bank angle of a steady level turn, degrees (solves α, β, θ, δe, δa, δr and T).
    #[arg(long, allow_negative_numbers = true)]
    bank: Option<f64>,
    /// Turn rate of a steady level coordinated turn, deg/s (bank from Stevens & Lewis's turn
    /// coordination constraint).
    #[arg(long, allow_negative_numbers = true, conflicts_with = "bank")]
    turn_rate: Option<f64>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

impl TrimArgs {
    /// The library request of these flags.
    pub fn request(&self) -> TrimRequest {
        TrimRequest {
            aircraft: self.aircraft.request(),
            gamma: self.gamma,
            bank: self.bank,
            turn_rate: self.turn_rate,
        }
    }
}

pub fn run(args: TrimArgs) -> anyhow::Result<()> {
    let outcome = trim::run(&args.request())?;
    print_notes(&outcome.notes());
    if args.json {
        return print_json_sorted(&outcome.json()?);
    }
    emit(&outcome.text())?;
    for w in outcome.warnings() {
        warning(w);
    }
    Ok(())
}
