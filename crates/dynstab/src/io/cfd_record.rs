//! Forced-oscillation records as CFD and panel codes write them: format detection, reading and
//! the column map onto dynstab's names (`t`, `theta`/`phi`/`psi`, `CL`, `Cm`, ...).
//!
//! | format | detected by | reader |
//! |---|---|---|
//! | SU2 `history.csv` | quoted header with `"Time_Iter"`, `"Inner_Iter"` or `"Iteration"` | [`super::su2`] |
//! | Fluent report `.out` | a `("name" "name" ...)` line near the top | [`super::fluent`] |
//! | VSPAERO `.history` (unsteady) | extension `.history` | [`super::vspaero`] |
//! | CSV | commas in the header | [`crate::table::Table::parse`] |
//! | whitespace table | anything else | [`crate::table::Table::parse_whitespace_rows`] |

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::io::column_map::{ColumnMapping, ColumnSpec, map_columns};
use crate::io::su2::{self, Dimension, Su2Config, Su2Setup};
use crate::io::{fluent, vspaero};
use crate::table::Table;

/// The record formats `fit forced` reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RecordFormat {
    /// dynstab's CSV (or any CSV with a column map).
    Csv,
    /// A whitespace-separated table with a header line.
    Whitespace,
    /// SU2 `history.csv`.
    Su2,
    /// ANSYS Fluent report file.
    Fluent,
    /// VSPAERO unsteady `.history`.
    VspaeroHistory,
}

impl RecordFormat {
    /// Human-readable name.
    pub fn name(self) -> &'static str {
        match self {
            RecordFormat::Csv => "CSV table",
            RecordFormat::Whitespace => "whitespace table",
            RecordFormat::Su2 => "SU2 history",
            RecordFormat::Fluent => "Fluent report file",
            RecordFormat::VspaeroHistory => "VSPAERO unsteady history",
        }
    }

    /// The format of a file, from its content first and its extension second.
    pub fn detect(path: &Path, bytes: &[u8]) -> RecordFormat {
        if su2::looks_like_history(bytes) {
            return RecordFormat::Su2;
        }
        if fluent::looks_like_report(bytes) {
            return RecordFormat::Fluent;
        }
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if ext.eq_ignore_ascii_case("history") {
            return RecordFormat::VspaeroHistory;
        }
        let text = String::from_utf8_lossy(&bytes[..bytes.len().min(4096)]);
        let header = text
            .lines()
            .find(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
            .unwrap_or("");
        if header.contains(',') || ext.eq_ignore_ascii_case("csv") {
            RecordFormat::Csv
        } else {
            RecordFormat::Whitespace
        }
    }
}

impl std::str::FromStr for RecordFormat {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Ok(match s {
            "csv" => RecordFormat::Csv,
            "table" | "whitespace" => RecordFormat::Whitespace,
            "su2" => RecordFormat::Su2,
            "fluent" => RecordFormat::Fluent,
            "vspaero" | "vspaero-history" => RecordFormat::VspaeroHistory,
            _ => {
                return Err(Error::InvalidInput(format!(
                    "unknown record format '{s}' (auto, csv, table, su2, fluent, vspaero)"
                )));
            }
        })
    }
}

/// How to read a record.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RecordOptions {
    /// The format; `None` detects it.
    pub format: Option<RecordFormat>,
    /// The user's `--column` entries.
    pub columns: Vec<ColumnSpec>,
    /// SU2 configuration: the motion, the time step and REF_LENGTH.
    pub su2_config: Option<PathBuf>,
    /// SU2 run dimension; `None` detects it from the history.
    pub su2_dimension: Option<Dimension>,
    /// dynstab's reference chord c, m (rescales SU2's CMy).
    pub chord: Option<f64>,
    /// dynstab's reference span b, m (rescales SU2's CMx, CMz).
    pub span: Option<f64>,
}

/// A record ready for [`crate::estimate::forced::ForcedRecord::from_table`].
#[derive(Debug, Clone, PartialEq)]
pub struct ForcedInput {
    /// The format read.
    pub format: RecordFormat,
    /// Columns under dynstab's names (plus the unmapped ones).
    pub table: Table,
    /// Where each dynstab column came from.
    pub mapping: Vec<ColumnMapping>,
    /// The SU2 setup, when a configuration was given.
    pub su2: Option<Su2Setup>,
    /// Remarks (rows dropped, time base, axis mapping).
    pub notes: Vec<String>,
}

/// Reads a forced-oscillation record in any supported format and maps its columns.
pub fn read_forced_input(path: &Path, opts: &RecordOptions) -> Result<ForcedInput> {
    let bytes = crate::files::read_input(path)?;
    let source = path.display().to_string();
    let format = opts
        .format
        .unwrap_or_else(|| RecordFormat::detect(path, &bytes));
    let config = opts
        .su2_config
        .as_deref()
        .map(Su2Config::read)
        .transpose()?;
    if config.is_some() && format != RecordFormat::Su2 {
        return Err(Error::InvalidInput(format!(
            "--su2-config goes with an SU2 history, but {source} reads as a {}",
            format.name()
        )));
    }
    let mut notes = Vec::new();
    let mut su2_setup = None;
    let (table, defaults) = match format {
        RecordFormat::Csv => (Table::parse(&bytes, &source)?, Vec::new()),
        RecordFormat::Whitespace => (whitespace_table(&bytes, &source)?, Vec::new()),
        RecordFormat::Fluent => {
            let text = utf8(&bytes, &source)?;
            let r = fluent::parse_report(text, &source)?;
            notes.push(format!(
                "Fluent report '{}': moment coefficients are about the axis and in the sign \
                 of their report definition; check the column map",
                r.title
            ));
            (r.table, Vec::new())
        }
        RecordFormat::VspaeroHistory => {
            let text = utf8(&bytes, &source)?;
            (
                vspaero::parse_history(text, &source)?,
                vspaero::column_mapping(),
            )
        }
        RecordFormat::Su2 => {
            let time_step = match &config {
                Some(c) => c.number("TIME_STEP")?.or(c.number("UNST_TIMESTEP")?),
                None => None,
            };
            let h = su2::parse_history(&bytes, &source, time_step)?;
            notes.extend(h.notes.iter().cloned());
            if let Some(base) = &h.time_base {
                notes.push(format!("SU2 time base: {base}"));
            }
            let dim = opts
                .su2_dimension
                .unwrap_or_else(|| Dimension::detect(&h.table));
            let setup = config.as_ref().map(|c| c.forced_setup(dim)).transpose()?;
            let ref_length = setup.as_ref().and_then(|s| s.ref_length);
            if let Some(s) = &setup {
                notes.extend(s.notes.iter().cloned());
                notes.push(format!("SU2 motion: {}", s.motion.relation));
            }
            let chord = opts.chord.or(ref_length);
            let defaults = su2::column_mapping(dim, ref_length, chord, opts.span);
            su2_setup = setup;
            (h.table, defaults)
        }
    };
    let mapped = map_columns(&table, &opts.columns, &defaults)?;
    notes.extend(mapped.notes);
    Ok(ForcedInput {
        format,
        table: mapped.table,
        mapping: mapped.mapping,
        su2: su2_setup,
        notes,
    })
}

/// A record already in memory as a table (the columns of a dynstab CSV, e.g. from the Python
/// package), mapped as a CSV file is. Only dynstab's CSV format is a table of columns: a
/// `format` other than CSV, or an SU2 configuration, is an error.
pub fn forced_input_from_table(table: Table, opts: &RecordOptions) -> Result<ForcedInput> {
    let source = &table.source;
    if let Some(format) = opts.format.filter(|f| *f != RecordFormat::Csv) {
        return Err(Error::InvalidInput(format!(
            "{source} reads as dynstab's CSV, but the format asked for is a {}, which is read \
             from a file: give the file's path, or drop the format",
            format.name()
        )));
    }
    if opts.su2_config.is_some() {
        return Err(Error::InvalidInput(format!(
            "--su2-config goes with an SU2 history, but {source} reads as a {}",
            RecordFormat::Csv.name()
        )));
    }
    let mapped = map_columns(&table, &opts.columns, &[])?;
    Ok(ForcedInput {
        format: RecordFormat::Csv,
        table: mapped.table,
        mapping: mapped.mapping,
        su2: None,
        notes: mapped.notes,
    })
}

fn utf8<'b>(bytes: &'b [u8], source: &str) -> Result<&'b str> {
    std::str::from_utf8(bytes)
        .map_err(|e| Error::parse(source, None, None, format!("not valid UTF-8 text ({e})")))
}

/// A whitespace table: the first non-blank, non-comment line names the columns.
fn whitespace_table(bytes: &[u8], source: &str) -> Result<Table> {
    let text = utf8(bytes, source)?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((_, header)) = lines.next() else {
        return Err(Error::parse(source, Some(1), None, "no header row"));
    };
    let names = header
        .split_whitespace()
        .map(|n| n.trim_matches('"').to_string())
        .collect();
    Table::parse_whitespace_rows(names, lines.map(|(i, l)| (i + 1, l)), source)
}
