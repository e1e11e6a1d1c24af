//! Numeric CSV tables: a header row of column names, then rows of numbers.
//!
//! Used for every time-history input (control deflections, wind-tunnel and CFD records). Errors
//! name the file, the 1-based line and the column; NaN and infinities are refused, never
//! passed on.
//!
//! Plain files (no quote characters) take a fast path: the body is split into line-aligned
//! chunks parsed in parallel, because CFD and data-acquisition records run to millions of rows
//! (a 1,000,000-row, 5-column file parses in well under a second). Files with quoted fields go
//! through the general `csv` reader. Both paths give the same table and the same errors.

use std::path::Path;

use crate::error::{Error, Result};
pub use crate::table::Table;

impl Table {
    /// Reads a CSV file. Lines starting with `#` are comments.
    pub fn read(path: &Path) -> Result<Table> {
        let bytes = crate::files::read_input(path)?;
        Table::parse(&bytes, &path.display().to_string())
    }

    /// Parses CSV text; `source` names it in error messages.
    pub fn parse(bytes: &[u8], source: &str) -> Result<Table> {
        match fast::parse(bytes, source) {
            Some(result) => result,
            None => Table::parse_general(bytes, source),
        }
    }

    /// The general reader (quoted fields and all of RFC 4180), via the `csv` crate.
    fn parse_general(bytes: &[u8], source: &str) -> Result<Table> {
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
        check_names(&names, source, 1)?;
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
                columns[j].push(parse_field(field, source, line, &names[j])?);
            }
        }
        finish(names, columns, source)
    }
}

impl Table {
    /// Parses the unquoted, comma-separated numeric body `body` (the bytes after a header the
    /// caller has read itself, e.g. SU2's quoted and padded one) with the fast parallel reader.
    /// `body_line` is the 1-based line the body starts on, for error messages.
    pub fn parse_body(
        names: Vec<String>,
        body: &[u8],
        body_line: usize,
        source: &str,
    ) -> Result<Table> {
        check_names(&names, source, body_line.saturating_sub(1).max(1))?;
        fast::parse_body(names, body, body_line, source).unwrap_or_else(|| {
            Err(Error::parse(
                source,
                None,
                None,
                "a data row holds a quote character; numeric rows must be plain numbers",
            ))
        })
    }

    /// Parses a whitespace-separated numeric table: `names` are the columns, `lines` the
    /// (1-based line number, text) of the data rows. Blank lines and `#` comments are skipped.
    pub fn parse_whitespace_rows<'l>(
        names: Vec<String>,
        lines: impl IntoIterator<Item = (usize, &'l str)>,
        source: &str,
    ) -> Result<Table> {
        check_names(&names, source, 1)?;
        let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
        for (line, text) in lines {
            let text = text.trim();
            if text.is_empty() || text.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = text.split_whitespace().collect();
            if fields.len() != names.len() {
                return Err(Error::parse(
                    source,
                    Some(line),
                    None,
                    format!(
                        "row has {} fields but the header has {}",
                        fields.len(),
                        names.len()
                    ),
                ));
            }
            for (j, f) in fields.iter().enumerate() {
                columns[j].push(parse_field(f.as_bytes(), source, Some(line), &names[j])?);
            }
        }
        finish(names, columns, source)
    }

    /// A table of columns already in memory (a record passed as column name → values rather
    /// than a file), with the checks the CSV reader makes: at least one column, names
    /// non-empty and distinct, every column as long as the first, at least one row, every
    /// value finite. `source` names it in error messages, e.g. `record (columns)`.
    pub fn from_columns(
        columns: impl IntoIterator<Item = (String, Vec<f64>)>,
        source: &str,
    ) -> Result<Table> {
        let (names, columns): (Vec<String>, Vec<Vec<f64>>) = columns.into_iter().unzip();
        let (Some(first_name), Some(first)) = (names.first(), columns.first()) else {
            return Err(Error::parse(
                source,
                None,
                None,
                "no columns: give each column's name and values",
            ));
        };
        let (first_name, rows) = (first_name.clone(), first.len());
        // Checked here, not by `check_names`, whose errors name a header line columns lack.
        if names.iter().any(|n| n.trim().is_empty()) {
            return Err(Error::parse(
                source,
                None,
                None,
                "a column has an empty name",
            ));
        }
        check_names(&names, source, 1)?;
        for (name, column) in names.iter().zip(&columns) {
            if column.len() != rows {
                return Err(Error::parse(
                    source,
                    None,
                    Some(name),
                    format!(
                        "has {} values but column '{}' has {rows}: every column must have as \
                         many values as the others",
                        column.len(),
                        first_name
                    ),
                ));
            }
            if let Some((i, v)) = column.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(Error::parse(
                    source,
                    None,
                    Some(name),
                    format!("row {} ({v}) is not a finite number", i + 1),
                ));
            }
        }
        finish(names, columns, source)
    }

    /// Keeps the rows whose indices are given (in that order); used to drop repeated rows.
    pub fn select_rows(&self, rows: &[usize]) -> Table {
        Table {
            source: self.source.clone(),
            names: self.names.clone(),
            columns: self
                .columns
                .iter()
                .map(|c| rows.iter().map(|&i| c[i]).collect())
                .collect(),
        }
    }
}

/// The table read by either reader, refused when it has no data rows (`columns` has one
/// vector per name, and `check_names` has made sure there is at least one name).
fn finish(names: Vec<String>, columns: Vec<Vec<f64>>, source: &str) -> Result<Table> {
    if columns.first().is_none_or(Vec::is_empty) {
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

/// Header checks shared by both readers: names present, non-empty and distinct.
fn check_names(names: &[String], source: &str, line: usize) -> Result<()> {
    if names.is_empty() || names.iter().all(String::is_empty) {
        return Err(Error::parse(source, Some(line), None, "no header row"));
    }
    for (j, n) in names.iter().enumerate() {
        if n.is_empty() {
            return Err(Error::parse(
                source,
                Some(line),
                None,
                format!("column {} has an empty name", j + 1),
            ));
        }
        if names[..j].contains(n) {
            return Err(Error::parse(
                source,
                Some(line),
                Some(n),
                "column name appears twice",
            ));
        }
    }
    Ok(())
}

/// One numeric field (already trimmed): finite number or an error naming line and column.
fn parse_field(field: &[u8], source: &str, line: Option<usize>, name: &str) -> Result<f64> {
    let text = std::str::from_utf8(field)
        .map_err(|_| Error::parse(source, line, Some(name), "not valid UTF-8"))?;
    let value: f64 = text.parse().map_err(|_| {
        Error::parse(
            source,
            line,
            Some(name),
            format!("'{text}' is not a number"),
        )
    })?;
    if !value.is_finite() {
        return Err(Error::parse(
            source,
            line,
            Some(name),
            format!("'{text}' is not a finite number"),
        ));
    }
    Ok(value)
}

/// The fast reader for unquoted numeric CSV: comment (`#`) and blank lines skipped, fields
/// trimmed, LF or CRLF line ends.
mod fast {
    use rayon::prelude::*;

    use super::{Table, check_names, parse_field};
    use crate::error::{Error, Result};

    /// Bodies smaller than this are parsed on one thread.
    const PARALLEL_BYTES: usize = 1 << 20;

    /// `None` when the file needs the general reader (quote characters).
    pub(super) fn parse(bytes: &[u8], source: &str) -> Option<Result<Table>> {
        let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
        let (header, line, body_start) = match find_header(bytes, source) {
            Ok(found) => found,
            Err(e) => return Some(Err(e)),
        };
        if header.contains(&b'"') {
            return None;
        }
        let names: Vec<String> = header
            .split(|&b| b == b',')
            .map(|h| String::from_utf8_lossy(trim(h)).to_string())
            .collect();
        if let Err(e) = check_names(&names, source, line) {
            return Some(Err(e));
        }
        let chunks = split_chunks(&bytes[body_start..]);
        let parsed: Vec<Chunk> = if chunks.len() == 1 {
            vec![parse_chunk(chunks[0], names.len())]
        } else {
            chunks
                .par_iter()
                .map(|c| parse_chunk(c, names.len()))
                .collect()
        };
        let total = match first_failure(&parsed, &names, source, line + 1)? {
            Ok(total) => total,
            Err(e) => return Some(Err(e)),
        };
        Some(assemble(parsed, names, total, source))
    }

    /// The body after a header read by the caller; `None` when a row holds a quote.
    pub(super) fn parse_body(
        names: Vec<String>,
        body: &[u8],
        body_line: usize,
        source: &str,
    ) -> Option<Result<Table>> {
        let chunks = split_chunks(body);
        let parsed: Vec<Chunk> = if chunks.len() == 1 {
            vec![parse_chunk(chunks[0], names.len())]
        } else {
            chunks
                .par_iter()
                .map(|c| parse_chunk(c, names.len()))
                .collect()
        };
        let total = match first_failure(&parsed, &names, source, body_line)? {
            Ok(total) => total,
            Err(e) => return Some(Err(e)),
        };
        Some(assemble(parsed, names, total, source))
    }

    /// The header: the first line that is neither blank nor a comment, with its 1-based line
    /// number and the byte offset of the body after it.
    fn find_header<'b>(bytes: &'b [u8], source: &str) -> Result<(&'b [u8], usize, usize)> {
        let mut pos = 0;
        let mut line = 0;
        loop {
            if pos >= bytes.len() {
                return Err(Error::parse(source, Some(1), None, "no header row"));
            }
            let end = memchr_newline(&bytes[pos..]).map_or(bytes.len(), |e| pos + e);
            line += 1;
            let text = trim(&bytes[pos..end]);
            pos = (end + 1).min(bytes.len());
            if !text.is_empty() && text[0] != b'#' {
                return Ok((text, line, pos));
            }
        }
    }

    /// The first failure in file order, with its absolute line number (`body_line` is the line
    /// the body starts on), or the total row count. `None`: the general reader must take over.
    fn first_failure(
        parsed: &[Chunk],
        names: &[String],
        source: &str,
        body_line: usize,
    ) -> Option<Result<usize>> {
        let mut first_line = body_line;
        let mut total = 0;
        for c in parsed {
            if let Some(fail) = &c.failure {
                let at = first_line + fail.line;
                return match fail.kind {
                    FailureKind::Quote => None,
                    FailureKind::Fields(len) => Some(Err(Error::parse(
                        source,
                        Some(at),
                        None,
                        format!("row has {len} fields but the header has {}", names.len()),
                    ))),
                    FailureKind::Value(col) => {
                        let err = parse_field(&fail.field, source, Some(at), &names[col])
                            .err()
                            // Invariant: the chunk parser recorded this field because it failed.
                            .unwrap_or_else(|| {
                                Error::parse(source, Some(at), Some(&names[col]), "bad value")
                            });
                        Some(Err(err))
                    }
                };
            }
            first_line += c.lines;
            total += c.rows;
        }
        Some(Ok(total))
    }

    /// Joins the chunks' columns into one table (at least one row).
    fn assemble(
        parsed: Vec<Chunk>,
        names: Vec<String>,
        total: usize,
        source: &str,
    ) -> Result<Table> {
        if total == 0 {
            return Err(Error::parse(
                source,
                None,
                None,
                "the table has no data rows",
            ));
        }
        let mut columns: Vec<Vec<f64>> = (0..names.len())
            .map(|_| Vec::with_capacity(total))
            .collect();
        for c in parsed {
            for (dst, src) in columns.iter_mut().zip(c.columns) {
                dst.extend_from_slice(&src);
            }
        }
        Ok(Table {
            source: source.to_string(),
            names,
            columns,
        })
    }

    enum FailureKind {
        /// A quote character: the general reader must handle the file.
        Quote,
        /// Wrong number of fields.
        Fields(usize),
        /// Column index of a field that is not a finite number.
        Value(usize),
    }

    struct Failure {
        /// 0-based line within the chunk.
        line: usize,
        kind: FailureKind,
        field: Vec<u8>,
    }

    struct Chunk {
        columns: Vec<Vec<f64>>,
        rows: usize,
        lines: usize,
        failure: Option<Failure>,
    }

    fn memchr_newline(s: &[u8]) -> Option<usize> {
        s.iter().position(|&b| b == b'\n')
    }

    fn trim(s: &[u8]) -> &[u8] {
        s.trim_ascii()
    }

    /// Splits the body at line ends into about two chunks per thread.
    fn split_chunks(body: &[u8]) -> Vec<&[u8]> {
        if body.len() < PARALLEL_BYTES {
            return vec![body];
        }
        let n = 2 * rayon::current_num_threads().max(1);
        let target = body.len() / n;
        let mut out = Vec::with_capacity(n);
        let mut start = 0;
        while start < body.len() {
            let mut end = (start + target).min(body.len());
            if end < body.len() {
                end = memchr_newline(&body[end..]).map_or(body.len(), |e| end + e + 1);
            }
            out.push(&body[start..end]);
            start = end;
        }
        out
    }

    fn parse_chunk(chunk: &[u8], ncol: usize) -> Chunk {
        let estimate = chunk.len() / (ncol * 8).max(1);
        let mut columns: Vec<Vec<f64>> = (0..ncol).map(|_| Vec::with_capacity(estimate)).collect();
        let mut rows = 0;
        let mut lines = 0;
        let fail = |line, kind, field: &[u8]| Failure {
            line,
            kind,
            field: field.to_vec(),
        };
        for raw in chunk.split(|&b| b == b'\n') {
            let this_line = lines;
            lines += 1;
            let text = trim(raw);
            if text.is_empty() || text[0] == b'#' {
                continue;
            }
            let mut j = 0;
            for field in text.split(|&b| b == b',') {
                let field = trim(field);
                if j >= ncol {
                    j += 1;
                    continue;
                }
                match parse_fast(field) {
                    Some(v) => columns[j].push(v),
                    None => {
                        let kind = if field.contains(&b'"') {
                            FailureKind::Quote
                        } else {
                            FailureKind::Value(j)
                        };
                        return Chunk {
                            columns,
                            rows,
                            lines,
                            failure: Some(fail(this_line, kind, field)),
                        };
                    }
                }
                j += 1;
            }
            if j != ncol {
                let kind = if text.contains(&b'"') {
                    FailureKind::Quote
                } else {
                    FailureKind::Fields(j)
                };
                return Chunk {
                    columns,
                    rows,
                    lines,
                    failure: Some(fail(this_line, kind, text)),
                };
            }
            rows += 1;
        }
        // `split` yields one piece after the final newline; it is not a line of the file.
        if chunk.last() == Some(&b'\n') {
            lines -= 1;
        }
        Chunk {
            columns,
            rows,
            lines,
            failure: None,
        }
    }

    /// A finite number, or `None` (the caller re-parses to build the error).
    #[inline]
    fn parse_fast(field: &[u8]) -> Option<f64> {
        let text = std::str::from_utf8(field).ok()?;
        let v: f64 = text.parse().ok()?;
        v.is_finite().then_some(v)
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
    fn fast_and_general_readers_agree() {
        // Comments, blank lines, CRLF, padding: the fast path; quotes: the general reader.
        let plain = b"# c\r\n t , x \r\n\r\n0, 1.5\r\n# mid\r\n0.1 ,-2e-3\r\n";
        let quoted = b"# c\n\"t\",\"x\"\n0,1.5\n0.1,-2e-3\n";
        let a = Table::parse(plain, "a").unwrap();
        let b = Table::parse(quoted, "a").unwrap();
        assert_eq!(a, b);
        assert_eq!(a, Table::parse_general(plain, "a").unwrap());
        // The same error text (file, line, field) from both readers.
        let bad = b"t,x\n0,1\n0.1,abc\n";
        let fast = Table::parse(bad, "f.csv").unwrap_err().to_string();
        let general = Table::parse_general(bad, "f.csv").unwrap_err().to_string();
        assert_eq!(fast, general);
        // The fast reader counts comment lines too (the csv crate's record positions do not),
        // so the line is the one an editor shows.
        let bad = b"t,x\n0,1\n# note\n0.1,abc\n";
        let fast = Table::parse(bad, "f.csv").unwrap_err().to_string();
        assert!(fast.contains("line 4") && fast.contains("'x'"), "{fast}");
        let ragged = b"t,x\n0,1\n0.1,2,3\n";
        let fast = Table::parse(ragged, "f.csv").unwrap_err().to_string();
        assert!(
            fast.contains("line 3") && fast.contains("3 fields"),
            "{fast}"
        );
    }

    #[test]
    fn large_files_parse_in_parallel_chunks_with_correct_lines() {
        // > 1 MiB body: several chunks; an error deep inside is reported on its own line.
        let mut s = String::from("t,x,y\n");
        for i in 0..60_000 {
            s.push_str(&format!("{},{},{}\n", i, i as f64 * 0.5, -(i as f64)));
        }
        let t = Table::parse(s.as_bytes(), "big").unwrap();
        assert_eq!(t.rows(), 60_000);
        assert_eq!(t.columns[1][59_999], 59_999.0 * 0.5);
        assert!(t.require_increasing("t").is_ok());
        let broken = s.replace("\n45000,", "\n45000,inf,");
        let broken = broken.replacen("inf,22500,", "inf,", 1);
        let msg = Table::parse(broken.as_bytes(), "big")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("line 45002") && msg.contains("'x'"), "{msg}");
    }

    #[test]
    fn non_monotonic_time_is_refused() {
        let t = Table::parse(b"t,x\n0,1\n0.2,1\n0.1,1\n", "f.csv").unwrap();
        assert!(t.require_increasing("t").is_err());
    }
}
