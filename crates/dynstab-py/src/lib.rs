//! `dynstab._native`: the Python package's one door into the library.
//!
//! Every command goes through [`run`]: the command's name and its request as JSON (the
//! library's `commands::<cmd>` request type: the CLI's flags with dashes as underscores), the
//! library's `commands::<cmd>::run` — the call the CLI makes — and back a dict with the
//! `--json` document (as JSON text, parsed lazily by the Python side), the CLI's text table,
//! the notes and validity warnings, and the command's arrays and file contents. The GIL is
//! released for the whole computation, and a panic is caught and raised as `DynstabError`
//! (none is expected: a panic is a bug, reported as one). The pure-Python package around it
//! is `python/dynstab` (docs/python.md).
//!
//! A study (`run("study", ...)`) returns its table as typed columns. For a study on Dask or
//! Ray the package calls the library in three steps instead: [`study_plan`] normalises the
//! plan (paths absolute) into the plain data shipped to the workers, each worker's
//! [`study_cases`] runs a chunk of case numbers on one thread, and [`study_finish`] gathers
//! the rows into the table and writes it as `dynstab study` does.

use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::time::Instant;

use dynstab::commands::study::table::{StudyTable, Values};
use dynstab::commands::study::{self, StudyOutcome, StudyRequest, plan::StudyPlan, row::Row};
use dynstab::commands::{self, CommandOutput, model, request_from_value};
use numpy::IntoPyArray;
use numpy::ndarray::{Array1, Array2};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::Value;

create_exception!(
    _native,
    DynstabError,
    PyValueError,
    "An error of dynstab: bad input (the message names the file, line and field), impossible \
     physics or a numerical failure; the same message the command line prints after `error:`."
);

/// What a command gives back, before it becomes Python objects (built without the GIL).
#[derive(Default)]
struct Output {
    /// The `--json` document as JSON text.
    json: String,
    /// The CLI's text table.
    text: String,
    notes: Vec<String>,
    warnings: Vec<String>,
    /// A table of series: column names, units and row-major values (rows × columns).
    table: Option<Table>,
    /// Files the command makes, by name, with their text (exports, reports, aircraft files).
    files: BTreeMap<String, String>,
    /// The files written on request (`outputs`), in order.
    written: Vec<String>,
    /// A study's results table (typed columns).
    study: Option<StudyTable>,
    /// A study's plan as run (JSON text: the plan document, paths absolute).
    plan: Option<String>,
    /// Seconds spent in the library (the command's `run` and its documents).
    library_seconds: f64,
}

/// Series as a table (the CSV the CLI writes).
struct Table {
    columns: Vec<String>,
    units: Vec<String>,
    values: Vec<f64>,
}

/// An error of the library as the CLI prints it: the message, then one `caused by:` line per
/// cause.
fn message(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(cause) = source {
        text.push_str(&format!("\n  caused by: {cause}"));
        source = cause.source();
    }
    text
}

/// Output files asked for by keyword (`plot=`, `output=`, `write_aero=`, …): option name →
/// path. Written atomically, never over an input of the command (as the CLI writes them).
type Outputs = BTreeMap<String, PathBuf>;

/// Runs a typed command: the request from JSON (unknown keys refused), `run`, the document.
fn typed<R, O>(
    request: Value,
    run: impl FnOnce(&R) -> dynstab::Result<O>,
    extras: impl FnOnce(&R, &O, &mut Output) -> dynstab::Result<()>,
) -> dynstab::Result<Output>
where
    R: Serialize + DeserializeOwned,
    O: CommandOutput,
{
    let request: R = request_from_value(request)?;
    // The library's share of the call: the command's `run`, its documents and files, and
    // dropping the outcome (what a Rust caller of `run` pays too); the rest is the binding's.
    let start = Instant::now();
    let mut out = {
        let outcome = run(&request)?;
        let document = outcome.json()?;
        let mut out = Output {
            json: serde_json::to_string(&document)
                .map_err(|e| dynstab::Error::Request(format!("result as JSON: {e}")))?,
            text: outcome.text(),
            notes: outcome.notes(),
            warnings: outcome.warnings(),
            ..Output::default()
        };
        extras(&request, &outcome, &mut out)?;
        out
    };
    out.library_seconds = start.elapsed().as_secs_f64();
    Ok(out)
}

/// No extras.
fn none<R, O>(_: &R, _: &O, _: &mut Output) -> dynstab::Result<()> {
    Ok(())
}

/// Refuses an output option the command does not have.
fn check_outputs(command: &str, outputs: &Outputs, allowed: &[&str]) -> dynstab::Result<()> {
    match outputs.keys().find(|k| !allowed.contains(&k.as_str())) {
        Some(k) => Err(dynstab::Error::Request(format!(
            "unknown output option '{k}' of {command} (it takes: {})",
            if allowed.is_empty() {
                "none".to_string()
            } else {
                allowed.join(", ")
            }
        ))),
        None => Ok(()),
    }
}

/// Writes `text` to `path` atomically, refusing to replace any of `inputs`.
fn write_text(
    path: &Path,
    inputs: &[PathBuf],
    text: &str,
    out: &mut Output,
) -> dynstab::Result<()> {
    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    dynstab::files::write_all_atomic(&[(path.to_path_buf(), text)], &inputs)?;
    out.written.push(path.display().to_string());
    Ok(())
}

/// Runs one command by name (`trim`, `modes`, … as the Python functions are named).
fn dispatch(command: &str, request: Value, outputs: &Outputs) -> dynstab::Result<Output> {
    use commands::*;
    let allowed: &[&str] = match command {
        "modes" => &["plot"],
        "oscillate" | "fit_forced" | "fit_static" | "identify" => &["write_aero"],
        "simulate" => &["output", "plot"],
        "derivatives" => &["write_aero", "loading", "plot"],
        "report" | "export_avl" | "state_space" | "import_vspaero" | "export_jsbsim" => &["output"],
        _ => &[],
    };
    check_outputs(command, outputs, allowed)?;
    match command {
        "trim" => typed(request, trim::run, none),
        "modes" => typed(request, modes::run, |r: &modes::ModesRequest, o, out| {
            if let Some(path) = outputs.get("plot") {
                o.s_plane()
                    .save_unless_input(path, &paths(&r.aircraft.files()))?;
                out.written.push(path.display().to_string());
            }
            Ok(())
        }),
        "bode" => typed(request, bode::run, none),
        "simulate" => typed(
            request,
            simulate::run,
            |r: &simulate::SimulateRequest, o, out| {
                // The values as computed; the CSV prints them to 13 significant digits.
                let (columns, units, values) = o.columns_unrounded();
                out.table = Some(Table {
                    columns,
                    units,
                    values,
                });
                let inputs = r.run.files();
                if let Some(path) = outputs.get("output") {
                    o.write_csv(path, &paths(&inputs))?;
                    out.written.push(path.display().to_string());
                }
                if let Some(path) = outputs.get("plot") {
                    o.figure().save_unless_input(path, &paths(&inputs))?;
                    out.written.push(path.display().to_string());
                }
                Ok(())
            },
        ),
        "sweep" => typed(request, sweep::run, none),
        "study" => typed(request, study::run, |_: &StudyRequest, o, out| {
            study_extras(o, out)
        }),
        "dutch_roll" => typed(request, dutch_roll::run, none),
        "derivatives" => typed(
            request,
            derivatives::run,
            |r: &derivatives::DerivativesRequest, o, out| {
                // The aircraft file `--write-aero` writes, built once: in `files` where the
                // request has what it needs (the mass and the speed), and an error only when
                // `write_aero=` asks for it.
                let inputs = r.files();
                match (outputs.get("write_aero"), o.aircraft_toml(r)) {
                    (Some(path), toml) => {
                        let toml = toml?;
                        write_text(path, &inputs, &toml, out)?;
                        out.files.insert("aircraft.toml".into(), toml);
                    }
                    (None, Ok(toml)) => {
                        out.files.insert("aircraft.toml".into(), toml);
                    }
                    (None, Err(_)) => {}
                }
                if let Some(path) = outputs.get("loading") {
                    write_text(path, &inputs, &o.span_loading_csv()?, out)?;
                }
                if let Some(path) = outputs.get("plot") {
                    o.loading_figure()?
                        .save_unless_input(path, &paths(&inputs))?;
                    out.written.push(path.display().to_string());
                }
                Ok(())
            },
        ),
        // The three-view and the 3-D view are the request's own `plot` and `html` (the
        // command writes them, as `dynstab geometry` does).
        "geometry" => typed(
            request,
            geometry::run,
            |_: &geometry::GeometryRequest, o, out| {
                out.written
                    .extend(o.written.iter().map(|p| p.display().to_string()));
                Ok(())
            },
        ),
        // `write_aero=` runs the five motions of the aircraft file instead (`--write-aero`).
        "oscillate" if outputs.contains_key("write_aero") => typed(
            request,
            oscillate::unsteady_aircraft,
            |r: &oscillate::OscillateRequest, o, out| {
                out.files.insert("aircraft.toml".into(), o.toml.clone());
                if let Some(path) = outputs.get("write_aero") {
                    write_text(path, &r.files(), &o.toml, out)?;
                }
                Ok(())
            },
        ),
        "oscillate" => typed(request, oscillate::run, none),
        // `write_aero=` writes the base aircraft (`aircraft=`) with the fitted derivatives
        // and their standard errors (`--write-aero`).
        "fit_forced" if outputs.contains_key("write_aero") => typed(
            request,
            fit_forced::fitted_aircraft,
            |r: &fit_forced::FitForcedRequest, o, out| {
                out.files
                    .insert("aircraft.toml".into(), o.file.toml.clone());
                if let Some(path) = outputs.get("write_aero") {
                    write_text(path, &r.files(), &o.file.toml, out)?;
                }
                Ok(())
            },
        ),
        "fit_forced" => typed(request, fit_forced::run, none),
        "fit_free" => typed(request, fit_free::run, none),
        "design_input" => typed(request, design_input::run, none),
        "fit_static" if outputs.contains_key("write_aero") => typed(
            request,
            fit_static::fitted_aircraft,
            |r: &fit_static::FitStaticRequest, o, out| {
                out.files
                    .insert("aircraft.toml".into(), o.file.toml.clone());
                if let Some(path) = outputs.get("write_aero") {
                    write_text(path, &r.files(), &o.file.toml, out)?;
                }
                Ok(())
            },
        ),
        "fit_static" => typed(request, fit_static::run, none),
        // `write_aero=` writes the aircraft with the identified derivatives and their
        // standard errors and correlations (`--write-aero`).
        "identify" => typed(
            request,
            identify::run,
            |r: &identify::IdentifyRequest, o, out| {
                out.files.insert("aircraft.toml".into(), o.toml.clone());
                if let Some(path) = outputs.get("write_aero") {
                    write_text(path, &r.files(), &o.toml, out)?;
                }
                Ok(())
            },
        ),
        "report" => typed(
            request,
            |r: &report::ReportRequest| report::run(r, &mut |_| {}),
            |r: &report::ReportRequest, o, out| {
                let html = o.html()?;
                if let Some(path) = outputs.get("output") {
                    write_text(path, &r.files(), &html, out)?;
                }
                out.files.insert("report.html".into(), html);
                Ok(())
            },
        ),
        "export_jsbsim" => typed(
            request,
            export_jsbsim::run,
            |r: &export_jsbsim::ExportJsbsimRequest, o, out| {
                for (path, text) in o.files() {
                    out.files
                        .insert(path.display().to_string(), text.to_string());
                }
                if let Some(root) = outputs.get("output") {
                    for path in o.write(root, &paths(&r.aircraft.files()))? {
                        out.written.push(path.display().to_string());
                    }
                }
                Ok(())
            },
        ),
        "export_avl" => typed(
            request,
            export_avl::run,
            |r: &export_avl::ExportAvlRequest, o, out| {
                for (name, text) in o.files() {
                    out.files.insert(name, text.to_string());
                }
                let mass = outputs.get("mass").map(PathBuf::as_path);
                if let Some(path) = outputs.get("output") {
                    // As the CLI: mass options with no mass file to write would go unused (in
                    // memory they are the `.mass` of `files`).
                    r.check_mass_flags(mass.is_some())?;
                    let inputs = [PathBuf::from(&r.geometry)];
                    for path in o.write(path, mass, &paths(&inputs))? {
                        out.written.push(path.display().to_string());
                    }
                } else if mass.is_some() {
                    return Err(dynstab::Error::Request(
                        "mass= (the mass file to write) needs output= (the .avl file)".into(),
                    ));
                }
                Ok(())
            },
        ),
        "state_space" => typed(
            request,
            state_space::run,
            |r: &state_space::StateSpaceRequest, o, out| {
                if let Some(path) = outputs.get("output") {
                    o.write(path, &paths(&r.aircraft.files()))?;
                    out.written.push(path.display().to_string());
                }
                Ok(())
            },
        ),
        "import_vspaero" => typed(
            request,
            import_vspaero::run,
            |r: &import_vspaero::ImportVspaeroRequest, o, out| {
                if let import_vspaero::ImportVspaeroOutcome::Stab(stab) = o {
                    out.files
                        .insert("aircraft.toml".into(), stab.imported.toml.clone());
                }
                if let Some(path) = outputs.get("output") {
                    let import_vspaero::ImportVspaeroOutcome::Stab(stab) = o else {
                        return Err(dynstab::Error::Request(
                            "output=: only a .stab imports to an aircraft file; the unsteady and polar files are documents".into(),
                        ));
                    };
                    write_text(
                        path,
                        std::slice::from_ref(&r.file),
                        &stab.imported.toml,
                        out,
                    )?;
                }
                Ok(())
            },
        ),
        other => Err(dynstab::Error::Request(format!(
            "unknown command '{other}' (the commands: {})",
            COMMANDS.join(", ")
        ))),
    }
}

/// The request of `command` with every option at its default, as a JSON value: the keys a
/// call takes (the CLI's flags with dashes as underscores) and their defaults.
fn default_request(command: &str) -> dynstab::Result<Value> {
    use commands::*;
    fn of<R: Serialize + DeserializeOwned>() -> dynstab::Result<Value> {
        // An empty request is every option at its default (`#[serde(default)]` requests).
        let request: R = request_from_value(Value::Object(Default::default()))?;
        json_value(&request)
    }
    match command {
        "trim" => of::<trim::TrimRequest>(),
        "modes" => of::<modes::ModesRequest>(),
        "bode" => of::<bode::BodeRequest>(),
        "simulate" => of::<simulate::SimulateRequest>(),
        "sweep" => of::<sweep::SweepRequest>(),
        "dutch_roll" => of::<dutch_roll::DutchRollRequest>(),
        "derivatives" => of::<derivatives::DerivativesRequest>(),
        "geometry" => of::<geometry::GeometryRequest>(),
        "oscillate" => of::<oscillate::OscillateRequest>(),
        "fit_forced" => of::<fit_forced::FitForcedRequest>(),
        "fit_free" => of::<fit_free::FitFreeRequest>(),
        "design_input" => of::<design_input::DesignInputRequest>(),
        "fit_static" => of::<fit_static::FitStaticRequest>(),
        "identify" => of::<identify::IdentifyRequest>(),
        "report" => of::<report::ReportRequest>(),
        "export_jsbsim" => of::<export_jsbsim::ExportJsbsimRequest>(),
        "export_avl" => of::<export_avl::ExportAvlRequest>(),
        "state_space" => of::<state_space::StateSpaceRequest>(),
        "import_vspaero" => of::<import_vspaero::ImportVspaeroRequest>(),
        "study" => of::<StudyRequest>(),
        other => Err(dynstab::Error::Request(format!(
            "unknown command '{other}' (the commands: {})",
            COMMANDS.join(", ")
        ))),
    }
}

/// The request of `command` with every option at its default, as JSON text.
#[pyfunction]
fn defaults(command: &str) -> PyResult<String> {
    guarded(|| default_request(command).map(|v| v.to_string())).map_err(DynstabError::new_err)
}

/// The commands [`run`] takes, by their Python names.
const COMMANDS: &[&str] = &[
    "trim",
    "modes",
    "bode",
    "simulate",
    "sweep",
    "dutch_roll",
    "derivatives",
    "geometry",
    "oscillate",
    "fit_forced",
    "fit_free",
    "design_input",
    "fit_static",
    "identify",
    "report",
    "export_jsbsim",
    "export_avl",
    "state_space",
    "import_vspaero",
    "study",
];

fn paths(files: &[PathBuf]) -> Vec<&Path> {
    files.iter().map(PathBuf::as_path).collect()
}

/// Runs `f` in the library's input-protection scope, turning an error or a panic into the
/// message Python raises.
fn guarded<T>(f: impl FnOnce() -> dynstab::Result<T>) -> Result<T, String> {
    match catch_unwind(AssertUnwindSafe(|| dynstab::files::protecting_inputs(f))) {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(e)) => Err(message(&e)),
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            Err(format!(
                "internal error (a bug in dynstab, please report it with the call): {what}"
            ))
        }
    }
}

/// Parses a JSON argument from the Python side.
fn json_arg(name: &str, text: &str) -> Result<Value, String> {
    serde_json::from_str(text).map_err(|e| format!("{name}: not JSON: {e}"))
}

/// Runs `command` on `request` (JSON text of the request's fields) and writes the files that
/// `outputs` (JSON text: output option → path) asks for. Returns a dict: `json` (the document
/// as JSON text), `text`, `notes`, `warnings`, `files` (name → text), `written` (paths),
/// `library_seconds`, and for a table of series `columns`, `units`, `values` (2-D float64).
#[pyfunction]
#[pyo3(signature = (command, request, outputs = "{}"))]
fn run<'py>(
    py: Python<'py>,
    command: &str,
    request: &str,
    outputs: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let (command, request, outputs) = (command.to_owned(), request.to_owned(), outputs.to_owned());
    let out = py
        .detach(move || {
            let request = json_arg("request", &request)?;
            let outputs: Outputs = serde_json::from_str(&outputs)
                .map_err(|e| format!("outputs: not a map of option to path: {e}"))?;
            guarded(|| dispatch(&command, request, &outputs))
        })
        .map_err(DynstabError::new_err)?;
    output_dict(py, out)
}

/// The dict [`run`] returns, from a command's output.
fn output_dict(py: Python<'_>, out: Output) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("json", out.json)?;
    d.set_item("text", out.text)?;
    d.set_item("notes", out.notes)?;
    d.set_item("warnings", out.warnings)?;
    d.set_item("files", out.files)?;
    d.set_item("written", out.written)?;
    d.set_item("library_seconds", out.library_seconds)?;
    if let Some(table) = out.table {
        let cols = table.columns.len();
        let rows = table.values.len().checked_div(cols).unwrap_or(0);
        let values = Array2::from_shape_vec((rows, cols), table.values)
            .map_err(|e| DynstabError::new_err(format!("internal error: table shape: {e}")))?;
        d.set_item("columns", table.columns)?;
        d.set_item("units", table.units)?;
        d.set_item("values", values.into_pyarray(py))?;
    }
    if let Some(table) = out.study {
        d.set_item("table", study_columns(py, table)?)?;
    }
    if let Some(plan) = out.plan {
        d.set_item("plan", plan)?;
    }
    Ok(d)
}

/// A study's outcome into the output: the table, the plan as run, the files written.
fn study_extras(o: &StudyOutcome, out: &mut Output) -> dynstab::Result<()> {
    out.study = Some(o.table.clone());
    out.plan = Some(plan_json(&o.plan)?);
    out.written = o
        .summary
        .written
        .iter()
        .map(|p| p.display().to_string())
        .collect();
    Ok(())
}

/// The plan document as JSON text.
fn plan_json(plan: &StudyPlan) -> dynstab::Result<String> {
    serde_json::to_string(&plan.document()?)
        .map_err(|e| dynstab::Error::Request(format!("plan as JSON: {e}")))
}

/// A study table as a list of `(name, unit, kind, data)`: a real column's data is a float64
/// array (a missing value is NaN), an integer column's an `(int64 array, missing mask)` pair
/// (0 where missing; the package makes a nullable pandas `Int64` of it), a text column's a
/// list of str.
fn study_columns(py: Python<'_>, table: StudyTable) -> PyResult<Bound<'_, PyList>> {
    let list = PyList::empty(py);
    for column in table.columns {
        let (kind, data): (&str, Bound<'_, PyAny>) = match column.values {
            Values::Real(v) => {
                let a: Array1<f64> = v.iter().map(|x| x.unwrap_or(f64::NAN)).collect();
                ("real", a.into_pyarray(py).into_any())
            }
            Values::Integer(v) => {
                let values: Array1<i64> = v.iter().map(|x| x.unwrap_or(0)).collect();
                let mask: Array1<bool> = v.iter().map(Option::is_none).collect();
                let pair = (values.into_pyarray(py), mask.into_pyarray(py));
                ("integer", pair.into_pyobject(py)?.into_any())
            }
            Values::Text(v) => ("text", v.into_pyobject(py)?.into_any()),
        };
        list.append((column.name, column.unit, kind, data))?;
    }
    Ok(list)
}

/// A study plan from the JSON text of its document as [`study_plan`] gives it (paths
/// absolute, so the folder it is read in does not matter).
fn plan_of_json(plan: &str) -> Result<StudyPlan, String> {
    let document = json_arg("plan", plan)?;
    guarded(|| StudyPlan::from_document(document, Path::new(""), "study plan", "study"))
}

/// What [`study_plan`] returns: the plan's document (JSON text), its number of cases, the
/// shard `(i, N)` if any.
type PlanForWorkers = (String, usize, Option<(usize, usize)>);

/// Reads and checks the plan of a study request (JSON text of `StudyRequest`'s fields: the
/// plan file `plan` or the document `plan_document`, and `output`, `html`, `shard`), checks
/// its output destinations as `dynstab study` does before the first case, and returns
/// `(plan_json, case_count, shard)`: the plan's document as JSON text with its paths made
/// absolute (what the workers receive), its number of cases and the shard `(i, N)` if any.
#[pyfunction]
fn study_plan(py: Python<'_>, request: &str) -> PyResult<PlanForWorkers> {
    let request = request.to_owned();
    py.detach(move || {
        let value = json_arg("request", &request)?;
        guarded(|| {
            let request: StudyRequest = request_from_value(value)?;
            let plan = study::load_plan(&request)?;
            let shard = request
                .shard
                .as_deref()
                .map(study::Shard::parse)
                .transpose()?;
            study::check_outputs(&request, &plan)?;
            Ok((
                plan_json(&plan)?,
                plan.case_count(),
                shard.map(|s| (s.index, s.count)),
            ))
        })
    })
    .map_err(DynstabError::new_err)
}

/// Runs the cases `cases` (JSON list of case numbers) of the plan `plan` (JSON text from
/// [`study_plan`]) on one thread, GIL released, and returns their rows as JSON text (a list,
/// in the order given; reals to the bit): what a Dask or Ray task calls for its chunk. A case
/// that fails is a row with its error; only a plan or base that cannot be read is an error.
#[pyfunction]
fn study_cases(py: Python<'_>, plan: &str, cases: &str) -> PyResult<String> {
    let (plan, cases) = (plan.to_owned(), cases.to_owned());
    py.detach(move || {
        let plan = plan_of_json(&plan)?;
        let numbers: Vec<usize> = serde_json::from_str(&cases)
            .map_err(|e| format!("cases: not a list of case numbers: {e}"))?;
        guarded(|| {
            // One thread: the engine's workers share the cores, not rayon (and a case's
            // results do not depend on the thread count).
            let rows = commands::on_threads(1, || study::run_cases(&plan, &numbers, &|_| {}))?;
            serde_json::to_string(&rows)
                .map_err(|e| dynstab::Error::Request(format!("rows as JSON: {e}")))
        })
    })
    .map_err(DynstabError::new_err)
}

/// Gathers the rows of a study run on workers — `chunks`, the JSON texts [`study_cases`]
/// returned, in any order — into the table (each case of the run once, in case order),
/// writes the table, its plan echo and the page where `output` and `html` ask (never over the
/// plan's files nor `inputs`), and returns what [`run`] returns for `study`.
#[pyfunction]
#[pyo3(signature = (plan, chunks, output = None, html = None, shard = None, inputs = Vec::new()))]
fn study_finish<'py>(
    py: Python<'py>,
    plan: &str,
    chunks: Vec<String>,
    output: Option<PathBuf>,
    html: Option<PathBuf>,
    shard: Option<String>,
    inputs: Vec<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let plan = plan.to_owned();
    let out = py
        .detach(move || {
            let plan = plan_of_json(&plan)?;
            let mut rows: Vec<Row> = Vec::new();
            for (i, chunk) in chunks.iter().enumerate() {
                let part: Vec<Row> = serde_json::from_str(chunk)
                    .map_err(|e| format!("chunk {i}: not the rows of study_cases: {e}"))?;
                rows.extend(part);
            }
            guarded(|| {
                let start = Instant::now();
                let shard = shard.as_deref().map(study::Shard::parse).transpose()?;
                let outcome = study::outcome_of_rows(
                    plan,
                    rows,
                    shard,
                    output.as_deref(),
                    html.as_deref(),
                    &paths(&inputs),
                )?;
                let mut out = Output {
                    json: serde_json::to_string(&outcome.json()?)
                        .map_err(|e| dynstab::Error::Request(format!("result as JSON: {e}")))?,
                    text: outcome.text(),
                    notes: outcome.notes(),
                    warnings: outcome.warnings(),
                    ..Output::default()
                };
                study_extras(&outcome, &mut out)?;
                out.library_seconds = start.elapsed().as_secs_f64();
                Ok(out)
            })
        })
        .map_err(DynstabError::new_err)?;
    output_dict(py, out)
}

/// Describes an aircraft input (JSON text of `AircraftInput`'s fields): name, model,
/// derivatives, mass, reference, condition, gravity, TOML (where writable), notes — as JSON.
#[pyfunction]
fn describe_aircraft(py: Python<'_>, input: &str) -> PyResult<String> {
    let input = input.to_owned();
    py.detach(move || {
        let value = json_arg("aircraft", &input)?;
        guarded(|| {
            let input: commands::input::AircraftInput = request_from_value(value)?;
            commands::json_value(&model::describe(&input)?).map(|v| v.to_string())
        })
    })
    .map_err(DynstabError::new_err)
}

/// The aircraft input `input` with `edit` (JSON text of `AircraftEdit`'s fields) applied, as
/// an aircraft TOML document.
#[pyfunction]
fn edited_aircraft_toml(py: Python<'_>, input: &str, edit: &str) -> PyResult<String> {
    let (input, edit) = (input.to_owned(), edit.to_owned());
    py.detach(move || {
        let input = json_arg("aircraft", &input)?;
        let edit = json_arg("edit", &edit)?;
        guarded(|| {
            let input: commands::input::AircraftInput = request_from_value(input)?;
            let edit: model::AircraftEdit = serde_json::from_value(edit)
                .map_err(|e| dynstab::Error::Request(format!("aircraft edit: {e}")))?;
            model::edited_toml(&input, &edit)
        })
    })
    .map_err(DynstabError::new_err)
}

/// Describes a geometry (an `.avl` file, a geometry TOML or a built-in geometry), as JSON.
#[pyfunction]
fn describe_geometry(py: Python<'_>, name_or_path: &str) -> PyResult<String> {
    let name = name_or_path.to_owned();
    py.detach(move || {
        guarded(|| commands::json_value(&model::describe_geometry(&name)?).map(|v| v.to_string()))
    })
    .map_err(DynstabError::new_err)
}

/// The built-in aircraft: (name, description) pairs.
#[pyfunction]
fn builtins() -> Vec<(&'static str, &'static str)> {
    commands::list()
}

/// The project's conventions (axes, signs, units): docs/conventions.md.
#[pyfunction]
fn conventions() -> &'static str {
    commands::CONVENTIONS
}

/// Writes `text` to `path` atomically, never over one of `inputs` (the library's writer).
#[pyfunction]
fn write_file(py: Python<'_>, path: PathBuf, text: String, inputs: Vec<PathBuf>) -> PyResult<()> {
    py.detach(move || {
        guarded(|| {
            let mut out = Output::default();
            write_text(&path, &inputs, &text, &mut out)
        })
    })
    .map_err(DynstabError::new_err)
}

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("DynstabError", m.py().get_type::<DynstabError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("COMMANDS", COMMANDS.to_vec())?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(defaults, m)?)?;
    m.add_function(wrap_pyfunction!(describe_aircraft, m)?)?;
    m.add_function(wrap_pyfunction!(edited_aircraft_toml, m)?)?;
    m.add_function(wrap_pyfunction!(describe_geometry, m)?)?;
    m.add_function(wrap_pyfunction!(builtins, m)?)?;
    m.add_function(wrap_pyfunction!(conventions, m)?)?;
    m.add_function(wrap_pyfunction!(write_file, m)?)?;
    m.add_function(wrap_pyfunction!(study_plan, m)?)?;
    m.add_function(wrap_pyfunction!(study_cases, m)?)?;
    m.add_function(wrap_pyfunction!(study_finish, m)?)?;
    Ok(())
}
