//! `dynstab design-input`: orthogonal phase-optimised multisine inputs (docs/design-input.md).

use std::path::PathBuf;

use clap::Args;
use dynstab::commands::CommandOutput;
use dynstab::commands::design_input::{self, DesignInputRequest};

use crate::args::print_notes;
use crate::output::{emit, print_json_sorted};

/// Design orthogonal phase-optimised multisine inputs (Morelli 2003) and write them as the CSV
/// `simulate --inputs-csv` flies.
#[derive(Args)]
pub struct DesignInputArgs {
    /// The controls, comma-separated, each once: elevator, aileron, rudder.
    #[arg(long, value_delimiter = ',', required = true)]
    controls: Vec<String>,
    /// The band F_LO,F_HI, Hz (0 ≤ F_LO < F_HI); its harmonics of 1/period are dealt out to the
    /// controls in turn.
    #[arg(long, value_delimiter = ',', value_name = "F_LO,F_HI", required = true)]
    band: Vec<f64>,
    /// The period T, s (frequency resolution 1/T).
    #[arg(long, value_name = "S")]
    period: f64,
    /// Peak deflection of each control, degrees, comma-separated in --controls' order.
    #[arg(long, value_delimiter = ',', value_name = "DEG", required = true)]
    amplitude: Vec<f64>,
    /// Sample interval of the CSV, s [default: 0.02]; it must divide the period.
    #[arg(long, value_name = "S")]
    dt: Option<f64>,
    /// Periods written one after another [default: 1].
    #[arg(long, value_name = "N")]
    periods: Option<usize>,
    /// The CSV to write: t, elevator_deg, aileron_deg, rudder_deg (degrees).
    #[arg(short = 'o', long = "output")]
    output: Option<PathBuf>,
    /// Print the design as JSON instead of the table.
    #[arg(long)]
    json: bool,
}

impl DesignInputArgs {
    /// The library request of these flags.
    pub fn request(&self) -> DesignInputRequest {
        DesignInputRequest {
            controls: self.controls.clone(),
            band: self.band.clone(),
            period: self.period,
            amplitude: self.amplitude.clone(),
            dt: self.dt,
            periods: self.periods,
            output: self.output.clone(),
        }
    }
}

pub fn run(args: DesignInputArgs) -> anyhow::Result<()> {
    let outcome = design_input::run(&args.request())?;
    print_notes(&outcome.notes());
    if args.json {
        return print_json_sorted(&outcome.json()?);
    }
    emit(&outcome.text())
}
