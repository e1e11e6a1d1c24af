//! Numeric CSV tables: a header row of column names, then rows of numbers.
//!
//! Used for every time-history input (control deflections, wind-tunnel and CFD records). Errors
//! name the file, the 1-based line and the column; NaN and infinities are refused, never
//! passed on.

use std::path::Path;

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
    /// Reads a CSV file. Lines starting with `#` are comments.
    pub fn read(path: &Path) -> Result<Table> {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        Table::parse(&bytes, &path.display().to_string())
    }

    /// Parses CSV text; `source` names it in error messages.
    pub fn parse(bytes: &[u8], source: &str) -> Result<Table> {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .flexible(false)
            .from_reader(bytes);
        let header = reader
            .byte_headers()
            .map_err(|e| csv_error(source, &e))?
            .clone();
        let names: Vec<String> = header
            .iter()
            .map(|h| String::from_utf8_lossy(h).trim().to_string())
            .collect();
        if names.is_empty() || names.iter().all(String::is_empty) {
            return Err(Error::parse(source, Some(1), None, "no header row"));
        }
        for (j, n) in names.iter().enumerate() {
            if n.is_empty() {
                return Err(Error::parse(
                    source,
                    Some(1),
                    None,
                    format!("column {} has an empty name", j + 1),
                ));
            }
            if names[..j].contains(n) {
                return Err(Error::parse(
                    source,
                    Some(1),
                    Some(n),
                    "column name appears twice",
                ));
            }
        }
        let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
        let mut record = csv::ByteRecord::new();
        loop {
            match reader.read_byte_record(&mut record) {
                Ok(false) => break,
                Ok(true) => {}
                Err(e) => return Err(csv_error(source, &e)),
            }
            let line = record.position().map(|p| p.line() as usize);
            for (j, field) in record.iter().enumerate() {
                let text = std::str::from_utf8(field)
                    .map_err(|_| Error::parse(source, line, Some(&names[j]), "not valid UTF-8"))?;
                let value: f64 = text.parse().map_err(|_| {
                    Error::parse(
                        source,
                        line,
                        Some(&names[j]),
                        format!("'{text}' is not a number"),
                    )
                })?;
                if !value.is_finite() {
                    return Err(Error::parse(
                        source,
                        line,
                        Some(&names[j]),
                        format!("'{text}' is not a finite number"),
                    ));
                }
                columns[j].push(value);
            }
        }
        if columns[0].is_empty() {
            return Err(Error::parse(
                source,
                None,
                None,
                "the table has no data rows",
            ));
        }
        Ok(Table {
            source: source.to_string(),
            names,
            columns,
        })
    }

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

fn csv_error(source: &str, e: &csv::Error) -> Error {
    let line = e.position().map(|p| p.line() as usize);
    let message = match e.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!("row has {len} fields but the header has {expected_len}"),
        _ => e.to_string(),
    };
    Error::parse(source, line, None, message)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_columns_and_comments() {
        let t = Table::parse(b"# comment\nt, x\n0, 1.5\n0.1, -2e-3\n", "mem").unwrap();
        assert_eq!(t.names, vec!["t", "x"]);
        assert_eq!(t.rows(), 2);
        assert_eq!(t.column("x").unwrap(), &[1.5, -2e-3]);
        assert!(t.require_increasing("t").is_ok());
    }

    #[test]
    fn nan_is_refused_with_line_and_column() {
        let err = Table::parse(b"t,x\n0,1\n0.1,NaN\n", "data.csv").unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains("data.csv") && msg.contains("line 3") && msg.contains("'x'"),
            "{msg}"
        );
    }

    #[test]
    fn ragged_rows_bad_numbers_and_missing_columns_are_errors() {
        let msg = Table::parse(b"t,x\n0,1\n0.1\n", "f.csv")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("line 3") && msg.contains("fields"), "{msg}");
        let msg = Table::parse(b"t,x\n0,abc\n", "f.csv")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("'abc' is not a number"), "{msg}");
        let t = Table::parse(b"t,x\n0,1\n", "f.csv").unwrap();
        let msg = t.require("psi").unwrap_err().to_string();
        assert!(msg.contains("psi") && msg.contains("t, x"), "{msg}");
        assert!(Table::parse(b"t,x\n", "f.csv").is_err());
    }

    #[test]
    fn non_monotonic_time_is_refused() {
        let t = Table::parse(b"t,x\n0,1\n0.2,1\n0.1,1\n", "f.csv").unwrap();
        assert!(t.require_increasing("t").is_err());
    }
}
