//! A numeric table: named columns of numbers, such as a time-history record or a sweep.
//!
//! The data type only; reading it from CSV is the job of `io::table` (`Table::read`,
//! `Table::parse`), so that the estimators that consume tables do not depend on file formats.

pub mod study;

use crate::error::{Error, Result};

/// A numeric table read column-wise.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Where the table came from (file path or description), for error messages.
    pub source: String,
    /// Column names as in the header, trimmed.
    pub names: Vec<String>,
    /// Column data, `columns[j][i]` is row i of column j.
    pub columns: Vec<Vec<f64>>,
}

impl Table {
    /// Number of data rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// The column called `name` (exact match), if any.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|j| self.columns[j].as_slice())
    }

    /// The column called `name`, or an error naming the file and the columns it has.
    pub fn require(&self, name: &str) -> Result<&[f64]> {
        self.column(name).ok_or_else(|| {
            Error::parse(
                &self.source,
                Some(1),
                Some(name),
                format!("missing column (the header has: {})", self.names.join(", ")),
            )
        })
    }

    /// Checks that column `name` is strictly increasing (a time base).
    pub fn require_increasing(&self, name: &str) -> Result<&[f64]> {
        let t = self.require(name)?;
        for i in 1..t.len() {
            if t[i] <= t[i - 1] {
                // Data row i is on line i + 2 when there are no comment lines (header is line 1).
                return Err(Error::parse(
                    &self.source,
                    None,
                    Some(name),
                    format!(
                        "values must increase strictly, but row {} ({}) follows {}",
                        i + 1,
                        t[i],
                        t[i - 1]
                    ),
                ));
            }
        }
        Ok(t)
    }
}
