//! `dynstab report`: one self-contained HTML stability report of an aircraft (or of a geometry
//! with a mass file): every section is computed by [`dynstab::report::stability_report`] and
//! laid out by [`dynstab::report::html::stability_report_html`].

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use dynstab::aircraft::Aircraft;
use dynstab::io::csv_out;
use dynstab::report::html::stability_report_html;
use dynstab::report::{
    AircraftSource, ModesOptions, REPORT_STAGES, RecordInput, ReportOptions,
    aircraft_from_geometry_and_mass, stability_report,
};

use crate::fit::UnitArg;
use crate::modes::{CategoryArg, ClassArg};
use crate::output::outln;

/// Arguments of `dynstab report`.
#[derive(clap::Args)]
pub struct ReportArgs {
    /// Aircraft TOML file or built-in aircraft; with --mass, a geometry (AVL .avl, geometry
    /// TOML or built-in geometry) analysed by the steady vortex lattice.
    pub input: String,
    /// AVL .mass file (mass, inertia, CG): makes INPUT a geometry.
    #[arg(long, value_name = "FILE.mass")]
    pub mass: Option<PathBuf>,
    /// Reference speed, m/s (required with --mass; otherwise overrides the file's).
    #[arg(long, value_name = "M_PER_S")]
    pub speed: Option<f64>,
    #[command(flatten)]
    cg: crate::cg::CgArg,
    /// MIL-F-8785C airplane class (overrides the file's [flying_qualities] class).
    #[arg(long, value_enum)]
    pub class: Option<ClassArg>,
    /// Flight-phase category (overrides the file's [flying_qualities] category).
    #[arg(long, value_enum)]
    pub category: Option<CategoryArg>,
    /// Forced-oscillation record to fit (CSV with t, theta|phi|psi and coefficient columns),
    /// repeatable.
    #[arg(long = "record", value_name = "RUN.csv")]
    pub records: Vec<PathBuf>,
    /// Unit of the records' angle columns.
    #[arg(long, value_enum, default_value = "deg")]
    pub record_angles: UnitArg,
    /// Output HTML file.
    #[arg(short = 'o', long = "output", default_value = "report.html")]
    pub output: PathBuf,
}

/// The aircraft and where it came from.
fn load(args: &ReportArgs) -> anyhow::Result<(Aircraft, AircraftSource)> {
    match &args.mass {
        Some(mass) => {
            let Some(speed) = args.speed else {
                bail!("a geometry with --mass needs the reference speed --speed (m/s)");
            };
            let (aircraft, source) = aircraft_from_geometry_and_mass(&args.input, mass, speed)
                .with_context(|| format!("building an aircraft from '{}'", args.input))?;
            let aircraft = match args.cg.xcg {
                Some(x) => aircraft.with_xcg(x).context("--xcg")?,
                None => aircraft,
            };
            Ok((aircraft, source))
        }
        None => {
            let aircraft = args.cg.load(&args.input)?;
            let aircraft = match args.speed {
                Some(v) => aircraft.at_condition(Some(v), None).context("--speed")?,
                None => aircraft,
            };
            Ok((aircraft, AircraftSource::File(args.input.clone())))
        }
    }
}

pub fn run(args: ReportArgs) -> anyhow::Result<()> {
    let (aircraft, source) = load(&args)?;
    let options = ReportOptions {
        modes: ModesOptions {
            class: args.class.map(Into::into),
            category: args.category.map(Into::into),
        },
        records: args
            .records
            .iter()
            .map(|path| RecordInput {
                path: path.clone(),
                angles: args.record_angles.into(),
            })
            .collect(),
    };
    let bar = crate::progress::bar(REPORT_STAGES + 1, "report");
    let run = stability_report(&aircraft, &source, &options, &mut |stage| {
        bar.set_message(stage.to_string());
        bar.inc(1);
    })
    .with_context(|| format!("computing the report of '{}'", aircraft.name))?;
    bar.set_message("figures and HTML");
    let html = stability_report_html(&run)?;
    bar.inc(1);
    bar.finish_and_clear();
    let mut inputs: Vec<&Path> = vec![Path::new(&args.input)];
    inputs.extend(args.mass.as_deref());
    inputs.extend(args.records.iter().map(PathBuf::as_path));
    csv_out::write_text(&args.output, &inputs, &html)?;
    outln!(
        "wrote {} ({} kB): {} — {} modes, {} Bode channels, {} responses, {} records",
        args.output.display(),
        html.len().div_ceil(1024),
        aircraft.name,
        run.report.modes.modes.len(),
        run.report.bode.len(),
        run.report.responses.len() + 1,
        run.report.records.len()
    );
    for n in &run.report.notes {
        outln!("note: {n}");
    }
    Ok(())
}
