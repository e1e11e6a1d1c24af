//! `dynstab report`: one self-contained HTML stability report of an aircraft (or of a geometry
//! with a mass file): every section is computed by [`dynstab::commands::report::run`] and
//! laid out by [`dynstab::commands::report::html::stability_report_html`].

use std::path::PathBuf;

use dynstab::commands::report::{self, REPORT_STAGES, ReportRequest};
use dynstab::io::csv_out;

use crate::args::{AircraftArgs, paths, print_notes};
use crate::fit::UnitArg;
use crate::modes::{GradingArgs, SamplesArgs};

/// Arguments of `dynstab report`.
#[derive(clap::Args)]
pub struct ReportArgs {
    #[command(flatten)]
    pub aircraft: AircraftArgs,
    #[command(flatten)]
    pub grading: GradingArgs,
    /// Forced-oscillation record to fit (CSV with t, theta|phi|psi and coefficient columns),
    /// repeatable.
    #[arg(long = "record", value_name = "RUN.csv")]
    pub records: Vec<PathBuf>,
    /// Unit of the records' angle columns.
    #[arg(long, value_enum, default_value = "deg")]
    pub record_angles: UnitArg,
    /// Flight-test record (dynstab identify's CSV): adds the identification by output error,
    /// measured against identified responses, residuals and the estimates with their bounds.
    #[arg(long, value_name = "FLIGHT.csv")]
    pub flight: Option<PathBuf>,
    /// Output HTML file.
    #[arg(short = 'o', long = "output", default_value = "report.html")]
    pub output: PathBuf,
    #[command(flatten)]
    pub samples: SamplesArgs,
}

impl ReportArgs {
    /// The library request of these flags.
    pub fn request(&self) -> ReportRequest {
        ReportRequest {
            aircraft: self.aircraft.request(),
            grading: self.grading.request(),
            record: self.records.clone(),
            record_angles: self.record_angles.into(),
            flight: self.flight.clone(),
            uncertainty: self.samples.request(),
        }
    }
}

pub fn run(args: ReportArgs) -> anyhow::Result<()> {
    let request = args.request();
    let files = request.files();
    let inputs = paths(&files);
    csv_out::check_destinations(&[args.output.as_path()], &[], &inputs)?;
    let bar = crate::progress::bar(REPORT_STAGES + 1, "report");
    let outcome = report::run(&request, &mut |stage| {
        bar.set_message(stage.to_string());
        bar.inc(1);
    });
    let outcome = match outcome {
        Ok(o) => o,
        Err(e) => {
            bar.finish_and_clear();
            return Err(e.into());
        }
    };
    print_notes(&outcome.loaded.notes);
    bar.set_message("figures and HTML");
    let html = outcome.html()?;
    bar.inc(1);
    bar.finish_and_clear();
    csv_out::write_text(&args.output, &inputs, &html)?;
    crate::output::emit(&outcome.text_written_to(&args.output, html.len()))?;
    // Diagnostics after the result line: the warnings (shown at the top of the page too) and
    // the notes (sections left out, runs that failed or departed) on standard error.
    let r = &outcome.run.report;
    crate::output::print_warnings(&r.warnings)?;
    print_notes(&r.notes);
    Ok(())
}
