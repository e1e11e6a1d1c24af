//! Where a record of the fit commands comes from: a file, or its columns in memory.
//!
//! The Python package and study workers often hold a record as arrays already; writing it to a
//! CSV only for `fit forced`, `fit free` or `fit static` to read it back would lose time and
//! invite stale files. A [`RecordSource`] is either the path the CLI takes or a mapping of
//! column name → values, which becomes the same [`Table`] dynstab's CSV reader gives for the
//! same columns, so every check after reading (finite values, lengths, sampling, the column
//! map) applies unchanged.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::table::Table;

/// A record: a file (the CLI's argument) or its columns in memory.
///
/// In JSON a path is a string and columns are an object of arrays:
/// `"data": "examples/data/forced-pitch.csv"` or `"data": {"t": [0, 0.01, ...], "theta":
/// [...], "Cm": [...]}`. Columns are dynstab's CSV format only: the column names of the CSV
/// header, the values of its rows (every column as long, every value finite).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum RecordSource {
    /// A record file.
    Path(PathBuf),
    /// Column name → values, as the columns of a dynstab CSV.
    Columns(BTreeMap<String, Vec<f64>>),
}

impl Default for RecordSource {
    /// No record (an empty path): the commands say which record they need.
    fn default() -> Self {
        RecordSource::Path(PathBuf::new())
    }
}

impl From<PathBuf> for RecordSource {
    fn from(path: PathBuf) -> Self {
        RecordSource::Path(path)
    }
}

impl From<&Path> for RecordSource {
    fn from(path: &Path) -> Self {
        RecordSource::Path(path.to_path_buf())
    }
}

impl From<String> for RecordSource {
    fn from(path: String) -> Self {
        RecordSource::Path(path.into())
    }
}

impl From<&str> for RecordSource {
    fn from(path: &str) -> Self {
        RecordSource::Path(path.into())
    }
}

impl From<BTreeMap<String, Vec<f64>>> for RecordSource {
    fn from(columns: BTreeMap<String, Vec<f64>>) -> Self {
        RecordSource::Columns(columns)
    }
}

impl RecordSource {
    /// The file, when the record is one.
    pub fn path(&self) -> Option<&Path> {
        match self {
            RecordSource::Path(p) => Some(p),
            RecordSource::Columns(_) => None,
        }
    }

    /// Whether no record is given (an empty path; columns, even none, are given and checked
    /// when read).
    pub fn is_missing(&self) -> bool {
        matches!(self, RecordSource::Path(p) if p.as_os_str().is_empty())
    }

    /// How messages name the record: the file's path, or `WHAT (columns)` (e.g.
    /// `wind-on record (columns)`).
    pub fn describe(&self, what: &str) -> String {
        match self {
            RecordSource::Path(p) => p.display().to_string(),
            RecordSource::Columns(_) => format!("{what} (columns)"),
        }
    }

    /// The record as a table: a file read as dynstab's CSV, or the columns with the same
    /// checks ([`Table::from_columns`]); `what` names columns in errors.
    pub fn table(&self, what: &str) -> Result<Table> {
        match self {
            RecordSource::Path(p) => Table::read(p),
            RecordSource::Columns(c) => Table::from_columns(
                c.iter().map(|(n, v)| (n.clone(), v.clone())),
                &self.describe(what),
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_takes_a_path_or_columns() {
        let p: RecordSource = serde_json::from_str(r#""a/b.csv""#).unwrap();
        assert_eq!(p, RecordSource::Path("a/b.csv".into()));
        assert_eq!(serde_json::to_string(&p).unwrap(), r#""a/b.csv""#);
        let c: RecordSource = serde_json::from_str(r#"{"t": [0, 1], "psi": [1, 2.5]}"#).unwrap();
        let table = c.table("wind-on record").unwrap();
        assert_eq!(table.source, "wind-on record (columns)");
        assert_eq!(table.column("psi"), Some(&[1.0, 2.5][..]));
        assert_eq!(table.rows(), 2);
        assert!(RecordSource::default().is_missing() && !c.is_missing());
        assert_eq!(c.path(), None);
    }

    #[test]
    fn columns_are_checked_as_a_csv_is() {
        let cols = |pairs: &[(&str, Vec<f64>)]| {
            RecordSource::Columns(
                pairs
                    .iter()
                    .map(|(n, v)| (n.to_string(), v.clone()))
                    .collect(),
            )
        };
        let e = cols(&[]).table("record").unwrap_err().to_string();
        assert!(e.starts_with("record (columns): no columns"), "{e}");
        let e = cols(&[("t", vec![0.0, 1.0]), ("x", vec![1.0])])
            .table("record")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("field 'x': has 1 values but column 't' has 2"),
            "{e}"
        );
        let e = cols(&[("t", vec![0.0, f64::NAN])])
            .table("record")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("field 't': row 2 (NaN) is not a finite number"),
            "{e}"
        );
        let e = cols(&[("t", vec![])])
            .table("record")
            .unwrap_err()
            .to_string();
        assert!(e.contains("no data rows"), "{e}");
    }
}
