//! `dynstab study PLAN.toml` and `dynstab study merge`: design studies (docs/studies.md).

use std::path::PathBuf;

use clap::{Args, Subcommand};
use dynstab::commands::CommandOutput;
use dynstab::commands::study::{self, MergeRequest, StudyRequest};

use crate::output::{emit, print_json_sorted};

/// Run a design study: a plan of parameters (geometry, mass, CG, flight, derivatives) on a
/// grid, a Latin hypercube or by Monte Carlo, each case trimmed, linearized and graded.
#[derive(Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct StudyArgs {
    #[command(subcommand)]
    merge: Option<StudyCommand>,
    /// The plan (TOML, docs/studies.md).
    #[arg(required = true)]
    plan: Option<PathBuf>,
    /// Results table, .csv or .parquet (default: CSV on standard output).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// The study's HTML page (plots against the parameters, level map, root locus, Monte
    /// Carlo distributions).
    #[arg(long)]
    html: Option<PathBuf>,
    /// Worker threads (default 0: every core); results do not depend on it.
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Run only shard i of N (1 ≤ i ≤ N: cases with number mod N = i − 1); merge the shards'
    /// tables with `dynstab study merge`.
    #[arg(long)]
    shard: Option<String>,
    /// Skip the cases already in the output or its journal (a stopped run).
    #[arg(long)]
    resume: bool,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
}

#[derive(Subcommand)]
enum StudyCommand {
    /// Merge the tables of a sharded study into one, as one unsharded run writes it.
    Merge(MergeArgs),
}

#[derive(Args)]
struct MergeArgs {
    /// The shards' tables (each with its .plan.json beside it).
    #[arg(required = true)]
    inputs: Vec<PathBuf>,
    /// The merged table, .csv or .parquet.
    #[arg(short, long)]
    output: PathBuf,
    /// The merged study's HTML page.
    #[arg(long)]
    html: Option<PathBuf>,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
}

impl StudyArgs {
    /// The library request of these flags.
    pub fn request(&self) -> StudyRequest {
        StudyRequest {
            plan: self.plan.clone().unwrap_or_default(),
            plan_document: None,
            output: self.output.clone(),
            html: self.html.clone(),
            threads: self.threads,
            shard: self.shard.clone(),
            resume: self.resume,
        }
    }
}

pub fn run(args: StudyArgs) -> anyhow::Result<()> {
    if let Some(StudyCommand::Merge(m)) = &args.merge {
        let request = MergeRequest {
            inputs: m.inputs.clone(),
            output: m.output.clone(),
            html: m.html.clone(),
        };
        return finish(&study::merge(&request)?, m.json, false);
    }
    let request = args.request();
    let bar = std::sync::OnceLock::new();
    let outcome = study::run_with_progress(&request, &|done, total| {
        let bar = bar.get_or_init(|| crate::progress::bar(total as u64, "study"));
        bar.set_position(done as u64);
    });
    if let Some(bar) = bar.get() {
        bar.finish_and_clear();
    }
    let outcome = outcome?;
    finish(&outcome, args.json, request.output.is_none())
}

/// Prints the summary (without -o the table itself goes to standard output as CSV and the
/// summary to standard error).
fn finish(outcome: &study::StudyOutcome, json: bool, table_to_stdout: bool) -> anyhow::Result<()> {
    if table_to_stdout {
        emit(&dynstab::io::study_table::csv_text(&outcome.table)?)?;
        for line in outcome.text().lines() {
            crate::output::note(line);
        }
        return Ok(());
    }
    if json {
        return print_json_sorted(&outcome.json()?);
    }
    emit(&outcome.text())?;
    for path in &outcome.summary.written {
        crate::output::note(format!("wrote {}", path.display()));
    }
    Ok(())
}
