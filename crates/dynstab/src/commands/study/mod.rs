//! `dynstab study PLAN.toml`: a design study — one base aircraft or geometry, parameters
//! addressed by path (geometry transforms per surface, section fields, mass and CG, flight
//! condition, derivatives), sampled on a grid, a Latin hypercube or by Monte Carlo, each case
//! run through geometry → lattice → trim → modes → levels (docs/studies.md).
//!
//! The stages: [`plan`] reads and checks the plan and numbers its cases; [`case`] builds and
//! flies one case; [`row`] turns it into a row of the [`table`]; [`run`] runs a shard of the
//! cases on a pool of threads, journaling each finished row so a killed study resumes where it
//! stopped, and writes the table (CSV or Parquet, [`crate::io::study_table`]), the plan echo
//! and the HTML page ([`html`]). Every case runs on one thread and depends on nothing but the
//! plan and its number, so results are identical whatever the thread count, the sharding or
//! the engine (Dask and Ray workers call [`run_cases`] through the Python package).

pub mod case;
#[cfg(feature = "plot")]
pub mod html;
pub mod plan;
pub mod row;
pub mod sampling;
/// The results table (in [`crate::table::study`], below the file formats that write it).
pub use crate::table::study as table;

use std::collections::BTreeMap;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::CommandOutput;
use crate::error::{Error, Result};
use crate::io::study_table;
use plan::StudyPlan;
use row::Row;
use table::StudyTable;

/// One shard of a study: `index` of `count` (from 1), the cases whose number modulo `count`
/// is `index − 1` (round-robin, so every shard gets a share of every part of a grid).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, 1 … count.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// Parses `i/N` (1 ≤ i ≤ N).
    pub fn parse(text: &str) -> Result<Shard> {
        let bad = || {
            Error::Request(format!(
                "--shard '{text}': expected i/N with 1 ≤ i ≤ N, e.g. 2/4 (Slurm: $((SLURM_ARRAY_TASK_ID + 1))/N for an array from 0)"
            ))
        };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// Whether case `number` is this shard's.
    pub fn has(&self, number: usize) -> bool {
        number % self.count == self.index - 1
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The options of `dynstab study`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct StudyRequest {
    /// The plan file (TOML, docs/studies.md); its relative paths are relative to its folder.
    pub plan: PathBuf,
    /// The plan as plain data instead of a file (the Python package's dict); its relative
    /// paths are relative to the current folder, its title defaults to "study".
    pub plan_document: Option<serde_json::Value>,
    /// Results table: `.csv` or `.parquet` (without it the CLI prints the CSV).
    pub output: Option<PathBuf>,
    /// The study's HTML page.
    pub html: Option<PathBuf>,
    /// Worker threads (0: every core); results do not depend on it.
    pub threads: usize,
    /// Only this shard of the cases, `i/N`.
    pub shard: Option<String>,
    /// Skip the cases already in the output or in its journal (a killed or shorter run).
    pub resume: bool,
}

/// What a study run did, as `--json` prints it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudySummary {
    /// The study's title.
    pub title: String,
    /// grid, lhs or monte-carlo.
    pub method: &'static str,
    /// Cases in the plan.
    pub cases: usize,
    /// The shard run (`i/N`), if any.
    pub shard: Option<String>,
    /// Cases of this run (the shard's, or all).
    pub cases_in_run: usize,
    /// Cases found done in the output or its journal and not run again (`--resume`).
    pub resumed: usize,
    /// Cases that succeeded.
    pub ok: usize,
    /// Cases that failed (their rows carry the error).
    pub failed: usize,
    /// How many ok cases have each worst level ("1" … "4"; "none" without a class and
    /// category).
    pub worst_levels: BTreeMap<String, usize>,
    /// The first failed cases (number and error), at most [`FAILURES_SHOWN`].
    pub failures: Vec<(usize, String)>,
    /// The parameter columns.
    pub parameters: Vec<String>,
    /// The files written.
    pub written: Vec<PathBuf>,
}

/// Failed cases listed in the summary (all of them are in the table).
pub const FAILURES_SHOWN: usize = 20;

/// A study's results.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyOutcome {
    /// The plan.
    pub plan: StudyPlan,
    /// The rows of this run (all of them when resumed), in case order.
    pub table: StudyTable,
    /// The summary.
    pub summary: StudySummary,
}

impl CommandOutput for StudyOutcome {
    fn json(&self) -> Result<serde_json::Value> {
        super::json_value(&self.summary)
    }

    fn text(&self) -> String {
        summary_text(&self.summary)
    }
}

fn summary_text(s: &StudySummary) -> String {
    let mut o = format!(
        "study '{}': {} cases ({}){}\n",
        s.title,
        s.cases,
        s.method,
        s.shard
            .as_ref()
            .map(|sh| format!(", shard {sh}: {} cases", s.cases_in_run))
            .unwrap_or_default()
    );
    o += &format!(
        "ran {}, resumed {}: {} ok, {} failed\n",
        s.cases_in_run - s.resumed,
        s.resumed,
        s.ok,
        s.failed
    );
    if !s.worst_levels.is_empty() {
        let levels: Vec<String> = s
            .worst_levels
            .iter()
            .map(|(l, n)| format!("level {l}: {n}"))
            .collect();
        o += &format!("worst level of the ok cases: {}\n", levels.join(", "));
    }
    for (case, error) in &s.failures {
        o += &format!("case {case} failed: {error}\n");
    }
    o
}

/// Reads the request's plan (file or document).
pub fn load_plan(request: &StudyRequest) -> Result<StudyPlan> {
    match &request.plan_document {
        Some(doc) => {
            if !request.plan.as_os_str().is_empty() {
                return Err(Error::Request(
                    "give the plan as a file or as a document, not both".into(),
                ));
            }
            let dir = std::env::current_dir().unwrap_or_default();
            StudyPlan::from_document(doc.clone(), &dir, "study plan", "study")
        }
        None if request.plan.as_os_str().is_empty() => Err(Error::Request(
            "no plan: dynstab study PLAN.toml (docs/studies.md)".into(),
        )),
        None => StudyPlan::read(&request.plan),
    }
}

/// Runs the cases `numbers` of `plan` (on the current rayon pool, one case per thread), in
/// the order given: what a Dask or Ray worker calls for its chunk. `done` is called after
/// each case.
pub fn run_cases(
    plan: &StudyPlan,
    numbers: &[usize],
    done: &(dyn Fn(&Row) + Sync),
) -> Result<Vec<Row>> {
    let base = case::Base::load(plan)?;
    numbers
        .par_iter()
        .map(|&n| {
            let case = plan.case(n).ok_or_else(|| {
                Error::Request(format!(
                    "case {n}: the plan has {} cases (0 … {})",
                    plan.case_count(),
                    plan.case_count().saturating_sub(1)
                ))
            })?;
            let row = case::run_case(plan, &base, &case);
            done(&row);
            Ok(row)
        })
        .collect()
}

/// Runs `dynstab study`.
pub fn run(request: &StudyRequest) -> Result<StudyOutcome> {
    run_with_progress(request, &|_, _| {})
}

/// [`run`], calling `progress(done, total)` after each case of this run.
pub fn run_with_progress(
    request: &StudyRequest,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<StudyOutcome> {
    let plan = load_plan(request)?;
    let shard = request.shard.as_deref().map(Shard::parse).transpose()?;
    let inputs = input_files(request, &plan);
    let outputs = Outputs::of(request, &inputs)?;
    let wanted: Vec<usize> = (0..plan.case_count())
        .filter(|&n| shard.is_none_or(|s| s.has(n)))
        .collect();
    let mut rows = match (&outputs.table, request.resume) {
        (Some(path), true) => done_rows(&plan, path, &outputs.journal_path())?,
        (None, true) => {
            return Err(Error::Request(
                "--resume continues the study in its output: give -o results.csv|parquet".into(),
            ));
        }
        _ => BTreeMap::new(),
    };
    rows.retain(|n, _| shard.is_none_or(|s| s.has(*n)));
    let resumed = rows.len();
    let todo: Vec<usize> = wanted
        .iter()
        .copied()
        .filter(|n| !rows.contains_key(n))
        .collect();
    let journal = outputs.open_journal(&plan, request.resume)?;
    let counter = std::sync::atomic::AtomicUsize::new(resumed);
    let total = wanted.len();
    let record = |row: &Row| {
        if let Some(j) = &journal {
            j.append(row);
        }
        let n = counter.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        progress(n, total);
    };
    let new_rows = super::on_threads(request.threads, || run_cases(&plan, &todo, &record))?;
    if let Some(j) = &journal {
        j.finish()?;
    }
    rows.extend(new_rows.into_iter().map(|r| (r.case, r)));
    let rows: Vec<Row> = rows.into_values().collect();
    let table = row::table(&plan, &rows)?;
    let mut summary = summarise(&plan, &table, shard, total, resumed);
    summary.written = outputs.write(&plan, &table, shard, &inputs)?;
    Ok(StudyOutcome {
        plan,
        table,
        summary,
    })
}

/// Checks a request's output destinations (the table's extension, its echo, the page; none
/// an input) before any case runs: what [`run`] checks first, for a caller that runs the
/// cases elsewhere (the Python package's Dask and Ray studies) and writes them with
/// [`outcome_of_rows`].
pub fn check_outputs(request: &StudyRequest, plan: &StudyPlan) -> Result<()> {
    Outputs::of(request, &input_files(request, plan)).map(|_| ())
}

/// The outcome of rows run elsewhere (Dask or Ray workers, each calling [`run_cases`] on a
/// chunk): checks that every case of the run (the shard's, or all) is there once, puts the
/// rows in case order, summarises them as [`run`] does and writes the results with
/// [`write_results`] (never over the plan's files nor `inputs`).
pub fn outcome_of_rows(
    plan: StudyPlan,
    mut rows: Vec<Row>,
    shard: Option<Shard>,
    output: Option<&Path>,
    html: Option<&Path>,
    inputs: &[&Path],
) -> Result<StudyOutcome> {
    rows.sort_by_key(|r| r.case);
    let mut wanted = (0..plan.case_count()).filter(|&n| shard.is_none_or(|s| s.has(n)));
    let mut total = 0;
    for r in &rows {
        match wanted.next() {
            Some(n) if n == r.case => total += 1,
            Some(n) => {
                return Err(Error::Request(format!(
                    "the gathered rows have case {} where case {n} was expected (a case missing or twice)",
                    r.case
                )));
            }
            None => {
                return Err(Error::Request(format!(
                    "case {} is not a case of this run",
                    r.case
                )));
            }
        }
    }
    if let Some(n) = wanted.next() {
        return Err(Error::Request(format!("case {n} of the run has no row")));
    }
    let table = row::table(&plan, &rows)?;
    let mut summary = summarise(&plan, &table, shard, total, 0);
    let files = plan.modes.aircraft.files();
    let ins: Vec<&Path> = files
        .iter()
        .map(PathBuf::as_path)
        .chain(inputs.iter().copied())
        .collect();
    summary.written = write_results(&plan, &table, shard, output, html, &ins)?;
    Ok(StudyOutcome {
        plan,
        table,
        summary,
    })
}

/// The files a study reads: never written over.
fn input_files(request: &StudyRequest, plan: &StudyPlan) -> Vec<PathBuf> {
    let mut files = Vec::new();
    if request.plan_document.is_none() {
        files.push(request.plan.clone());
    }
    files.extend(plan.modes.aircraft.files());
    files
}

fn summarise(
    plan: &StudyPlan,
    table: &StudyTable,
    shard: Option<Shard>,
    cases_in_run: usize,
    resumed: usize,
) -> StudySummary {
    let status = table.text("status").unwrap_or_default();
    let errors = table.text("error").unwrap_or_default();
    let cases = table.integer("case").unwrap_or_default();
    let worst = table.integer("worst_level").unwrap_or_default();
    let mut worst_levels = BTreeMap::new();
    let mut failures = Vec::new();
    let (mut ok, mut failed) = (0, 0);
    for (i, s) in status.iter().enumerate() {
        if s == "ok" {
            ok += 1;
            let key = worst
                .get(i)
                .copied()
                .flatten()
                .map_or("none".to_string(), |l| l.to_string());
            *worst_levels.entry(key).or_insert(0) += 1;
        } else {
            failed += 1;
            if failures.len() < FAILURES_SHOWN {
                let case = cases.get(i).copied().flatten().unwrap_or(-1);
                failures.push((
                    case.max(0) as usize,
                    errors.get(i).cloned().unwrap_or_default(),
                ));
            }
        }
    }
    StudySummary {
        title: plan.title.clone(),
        method: plan.sampling.method.name(),
        cases: plan.case_count(),
        shard: shard.map(|s| s.to_string()),
        cases_in_run,
        resumed,
        ok,
        failed,
        worst_levels,
        failures,
        parameters: plan.parameter_columns(),
        written: Vec::new(),
    }
}

/// The output files of a run.
struct Outputs {
    table: Option<PathBuf>,
    html: Option<PathBuf>,
}

/// The table formats, by extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Csv,
    Parquet,
}

fn format_of(path: &Path) -> Result<Format> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("csv") => Ok(Format::Csv),
        Some("parquet") => Ok(Format::Parquet),
        _ => Err(Error::Request(format!(
            "{}: a study's results are written as .csv or .parquet",
            path.display()
        ))),
    }
}

impl Outputs {
    fn of(request: &StudyRequest, inputs: &[PathBuf]) -> Result<Outputs> {
        let ins: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
        if let Some(t) = &request.output {
            format_of(t)?;
        }
        // Checked before the first case runs: hours of cases must not end on a bad path.
        let echo = request.output.as_deref().map(echo_path);
        let outputs: Vec<&Path> = request
            .output
            .as_deref()
            .into_iter()
            .chain(echo.as_deref())
            .chain(request.html.as_deref())
            .collect();
        crate::files::check_destinations(&outputs, &[], &ins)?;
        Ok(Outputs {
            table: request.output.clone(),
            html: request.html.clone(),
        })
    }

    /// `results.csv` → `results.csv.journal`: the rows finished so far, one JSON line each.
    fn journal_path(&self) -> PathBuf {
        let t = self.table.clone().unwrap_or_default();
        let mut name = t.file_name().unwrap_or_default().to_os_string();
        name.push(".journal");
        t.with_file_name(name)
    }

    fn open_journal(&self, plan: &StudyPlan, append: bool) -> Result<Option<Journal>> {
        if self.table.is_none() {
            return Ok(None);
        }
        // A resumed run continues its journal when there is one (a stopped run), else starts
        // one (the rows of a finished output are in the output).
        let path = self.journal_path();
        let append = append && path.exists();
        Journal::open(&path, plan, append).map(Some)
    }

    fn write(
        &self,
        plan: &StudyPlan,
        table: &StudyTable,
        shard: Option<Shard>,
        inputs: &[PathBuf],
    ) -> Result<Vec<PathBuf>> {
        let ins: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
        let written = write_results(
            plan,
            table,
            shard,
            self.table.as_deref(),
            self.html.as_deref(),
            &ins,
        )?;
        if self.table.is_some() {
            // The table holds every row now: the journal has served.
            let journal = self.journal_path();
            std::fs::remove_file(&journal).map_err(|e| Error::io(&journal, e))?;
        }
        Ok(written)
    }
}

/// Writes a study's results: the table (`.csv` or `.parquet`) with its plan echo beside it
/// (`results.plan.json`: the plan as run, the versions, the columns and their units), and the
/// HTML page; never over one of `inputs`. Returns the paths written. What `dynstab study`
/// writes at the end of a run, and what the Python package writes after gathering a Dask or
/// Ray study.
pub fn write_results(
    plan: &StudyPlan,
    table: &StudyTable,
    shard: Option<Shard>,
    output: Option<&Path>,
    html: Option<&Path>,
    inputs: &[&Path],
) -> Result<Vec<PathBuf>> {
    let mut outputs: Vec<&Path> = output.into_iter().collect();
    let echo_file = output.map(echo_path);
    outputs.extend(echo_file.as_deref());
    outputs.extend(html);
    crate::files::check_destinations(&outputs, &[], inputs)?;
    let mut written = Vec::new();
    if let (Some(path), Some(echo_file)) = (output, &echo_file) {
        write_table(path, table, inputs)?;
        let echo = serde_json::to_string_pretty(&echo(plan, table, shard)?)
            .map_err(|e| Error::Request(format!("plan echo: {e}")))?;
        crate::files::write_text(echo_file, inputs, &(echo + "\n"))?;
        written.push(path.to_path_buf());
        written.push(echo_file.clone());
    }
    if let Some(path) = html {
        crate::files::write_text(path, inputs, &html_page(plan, table)?)?;
        written.push(path.to_path_buf());
    }
    Ok(written)
}

/// Writes the table as CSV or Parquet by the path's extension, atomically.
pub fn write_table(path: &Path, table: &StudyTable, inputs: &[&Path]) -> Result<()> {
    let bytes = match format_of(path)? {
        Format::Csv => study_table::csv_text(table)?.into_bytes(),
        Format::Parquet => study_table::parquet_bytes(table)?,
    };
    crate::files::write_atomic(path, inputs, |out| out.write_all(&bytes))
}

/// Reads a table written by [`write_table`] under the plan's columns.
pub fn read_table(path: &Path, plan: &StudyPlan) -> Result<StudyTable> {
    match format_of(path)? {
        Format::Csv => study_table::read_csv(path, &schema_of(plan)),
        Format::Parquet => study_table::read_parquet(path),
    }
}

fn schema_of(plan: &StudyPlan) -> Vec<(String, table::ColumnKind)> {
    plan.schema().into_iter().map(|(n, k, _)| (n, k)).collect()
}

/// `results.csv` → `results.plan.json`.
pub fn echo_path(table: &Path) -> PathBuf {
    table.with_extension("plan.json")
}

/// The plan echo: the plan as run (paths absolute), the versions, the columns and units.
fn echo(plan: &StudyPlan, table: &StudyTable, shard: Option<Shard>) -> Result<serde_json::Value> {
    let columns: Vec<serde_json::Value> = table
        .columns
        .iter()
        .map(|c| serde_json::json!({"name": c.name, "unit": c.unit}))
        .collect();
    Ok(serde_json::json!({
        "dynstab": env!("CARGO_PKG_VERSION"),
        "sampling_generator": sampling::GENERATOR,
        "plan": plan.document()?,
        "cases": plan.case_count(),
        "shard": shard.map(|s| s.to_string()),
        "rows": table.rows(),
        "columns": columns,
    }))
}

/// The study's HTML page (needs the `plot` feature, on by default).
#[cfg(not(feature = "plot"))]
pub fn html_page(_plan: &StudyPlan, _table: &StudyTable) -> Result<String> {
    Err(Error::Request(
        "the study page needs dynstab built with its `plot` feature".into(),
    ))
}

/// The study's HTML page.
#[cfg(feature = "plot")]
pub fn html_page(plan: &StudyPlan, table: &StudyTable) -> Result<String> {
    let samples_note = match plan.sampling.method {
        plan::Method::Grid => format!("full grid, {} cases", plan.case_count()),
        m => format!(
            "{} samples ({}), seed {}, {} cases",
            plan.sampling.samples.unwrap_or(0),
            m.name(),
            plan.sampling.seed,
            plan.case_count()
        ),
    };
    let info = html::PageInfo {
        title: plan.title.clone(),
        parameters: plan.parameter_columns(),
        method: plan.sampling.method.name().to_string(),
        class: plan.modes.grading.class,
        category: plan.modes.grading.category,
        samples_note,
    };
    html::page(table, &info)
}

/// The rows already done: those of an existing output (a finished or shorter run of the same
/// plan) and of its journal (a run that was stopped).
fn done_rows(plan: &StudyPlan, output: &Path, journal: &Path) -> Result<BTreeMap<usize, Row>> {
    let mut rows = BTreeMap::new();
    if output.exists() {
        // The run's own table, which it rewrites: read without protecting it as an input.
        let bytes = crate::files::read_own_output(output)?;
        let source = output.display().to_string();
        let table = match format_of(output)? {
            Format::Csv => {
                let text = String::from_utf8(bytes)
                    .map_err(|_| Error::InvalidInput(format!("{source}: not UTF-8 text")))?;
                study_table::parse_csv(&text, &source, &schema_of(plan))?
            }
            Format::Parquet => study_table::parse_parquet(bytes, &source)?,
        };
        for r in row::rows_of(plan, &table, &output.display().to_string())? {
            rows.insert(r.case, r);
        }
    }
    if journal.exists() {
        for r in Journal::read(journal, plan)? {
            rows.insert(r.case, r);
        }
    }
    Ok(rows)
}

/// The journal of a running study: its plan on the first line, then one finished row per line
/// (JSON, reals to the bit), flushed as each case ends so that a killed run loses at most the
/// line being written.
struct Journal {
    path: PathBuf,
    file: Mutex<std::io::BufWriter<std::fs::File>>,
    failed: Mutex<Option<std::io::Error>>,
}

impl Journal {
    fn open(path: &Path, plan: &StudyPlan, append: bool) -> Result<Journal> {
        let file = if append {
            std::fs::OpenOptions::new().append(true).open(path)
        } else {
            std::fs::File::create(path)
        }
        .map_err(|e| Error::io(path, e))?;
        let mut out = std::io::BufWriter::new(file);
        if !append {
            let header = serde_json::to_string(&plan.document()?)
                .map_err(|e| Error::Request(format!("journal: {e}")))?;
            writeln!(out, "{header}")
                .and_then(|()| out.flush())
                .map_err(|e| Error::io(path, e))?;
        } else {
            // A line cut short by a kill is ended, so the next row starts on its own line.
            writeln!(out)
                .and_then(|()| out.flush())
                .map_err(|e| Error::io(path, e))?;
        }
        Ok(Journal {
            path: path.to_path_buf(),
            file: Mutex::new(out),
            failed: Mutex::new(None),
        })
    }

    fn append(&self, row: &Row) {
        let Ok(line) = serde_json::to_string(row) else {
            return;
        };
        // A poisoned lock means another case panicked while writing: its line may be cut, the
        // reader skips it; this row is still written.
        let mut out = self.file.lock().unwrap_or_else(|p| p.into_inner());
        if let Err(e) = writeln!(out, "{line}").and_then(|()| out.flush()) {
            let mut failed = self.failed.lock().unwrap_or_else(|p| p.into_inner());
            failed.get_or_insert(e);
        }
    }

    fn finish(&self) -> Result<()> {
        let mut failed = self.failed.lock().unwrap_or_else(|p| p.into_inner());
        match failed.take() {
            Some(e) => Err(Error::io(&self.path, e)),
            None => Ok(()),
        }
    }

    /// The rows of a journal of `plan` (a line that does not parse, such as one cut short by
    /// a kill, is skipped: its case runs again).
    fn read(path: &Path, plan: &StudyPlan) -> Result<Vec<Row>> {
        // The run's own journal, which it goes on writing and then removes.
        let bytes = crate::files::read_own_output(path)?;
        let text = String::from_utf8_lossy(&bytes);
        let mut lines = text.lines();
        let header: Option<serde_json::Value> =
            lines.next().and_then(|l| serde_json::from_str(l).ok());
        if header.as_ref() != Some(&plan.document()?) {
            return Err(Error::Request(format!(
                "{}: this journal is of another plan; remove it to start the study afresh",
                path.display()
            )));
        }
        let columns = plan.schema().len();
        Ok(lines
            .filter_map(|l| serde_json::from_str::<Row>(l).ok())
            .filter(|r| r.cells.len() + 1 == columns && r.case < plan.case_count())
            .collect())
    }
}

/// The options of `dynstab study merge`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct MergeRequest {
    /// The shards' tables (each with its `.plan.json` echo beside it).
    pub inputs: Vec<PathBuf>,
    /// The merged table (`.csv` or `.parquet`; its echo and, with `html`, the page beside).
    pub output: PathBuf,
    /// The merged study's HTML page.
    pub html: Option<PathBuf>,
}

/// Merges shards: checks they are of one plan, that no case is twice and none is missing, and
/// writes the table in case order, as one unsharded run writes it.
pub fn merge(request: &MergeRequest) -> Result<StudyOutcome> {
    let first = request.inputs.first().ok_or_else(|| {
        Error::Request("dynstab study merge -o ALL.csv SHARD.csv ...: no shard given".into())
    })?;
    format_of(&request.output)?;
    let plan = plan_of_echo(first)?;
    let document = plan.document()?;
    let mut rows: BTreeMap<usize, Row> = BTreeMap::new();
    for input in &request.inputs {
        let other = plan_of_echo(input)?;
        if other.document()? != document {
            return Err(Error::Request(format!(
                "{} is a shard of another plan than {}",
                input.display(),
                first.display()
            )));
        }
        let table = read_table(input, &plan)?;
        for r in row::rows_of(&plan, &table, &input.display().to_string())? {
            if rows.contains_key(&r.case) {
                return Err(Error::Request(format!(
                    "case {} is in two shards ({} and another)",
                    r.case,
                    input.display()
                )));
            }
            rows.insert(r.case, r);
        }
    }
    let missing: Vec<usize> = (0..plan.case_count())
        .filter(|n| !rows.contains_key(n))
        .collect();
    if !missing.is_empty() {
        let shown: Vec<String> = missing.iter().take(10).map(|n| n.to_string()).collect();
        return Err(Error::Request(format!(
            "{} of the plan's {} cases are in no shard (first: {}): merge every shard",
            missing.len(),
            plan.case_count(),
            shown.join(", ")
        )));
    }
    let rows: Vec<Row> = rows.into_values().collect();
    let table = row::table(&plan, &rows)?;
    let inputs: Vec<PathBuf> = request
        .inputs
        .iter()
        .flat_map(|p| [p.clone(), echo_path(p)])
        .collect();
    let ins: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    let mut summary = summarise(&plan, &table, None, plan.case_count(), 0);
    let written = write_results(
        &plan,
        &table,
        None,
        Some(&request.output),
        request.html.as_deref(),
        &ins,
    )?;
    summary.written = written;
    Ok(StudyOutcome {
        plan,
        table,
        summary,
    })
}

/// The plan of a table's echo.
fn plan_of_echo(table: &Path) -> Result<StudyPlan> {
    let path = echo_path(table);
    let text = crate::files::read_input_text(&path)?;
    let value: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| Error::InvalidInput(format!("{}: {e}", path.display())))?;
    let document = value
        .get("plan")
        .cloned()
        .ok_or_else(|| Error::InvalidInput(format!("{}: no 'plan' in the echo", path.display())))?;
    let source = path.display().to_string();
    StudyPlan::from_document(document, Path::new(""), &source, "study")
}
