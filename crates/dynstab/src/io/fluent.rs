//! ANSYS Fluent report files (`.out`, written by report definitions): a title line, a
//! parenthesised line of quoted column names, then whitespace-separated rows.
//!
//! ```text
//! "cm-rfile"
//! "Time Step" "cl" "cm" "flow-time"
//! ("Time Step" "cl" "cm" "flow-time")
//! 1 0.1234 -0.0123 0.0005
//! ```
//!
//! The column names are the report definitions' own (`cl`, `cm-1`, `flow-time`); the axis and
//! sign of a Fluent moment coefficient are those its report definition sets (moment centre and
//! axis direction), so they are mapped by name only and echoed for the user to check.

use std::path::Path;

use crate::error::{Error, Result};
use crate::table::Table;

/// A Fluent report file.
#[derive(Debug, Clone, PartialEq)]
pub struct FluentReport {
    /// The title line, unquoted.
    pub title: String,
    /// The columns as named in the file.
    pub table: Table,
}

/// Whether the text looks like a Fluent report: a line `("name" "name" ...)` near the top.
pub fn looks_like_report(bytes: &[u8]) -> bool {
    let text = String::from_utf8_lossy(bytes.get(..4096).unwrap_or(bytes));
    text.lines()
        .take(6)
        .any(|l| l.trim_start().starts_with("(\"") && l.trim_end().ends_with(')'))
}

/// Reads a Fluent report file.
pub fn read_report(path: &Path) -> Result<FluentReport> {
    let text = crate::files::read_input_text(path)?;
    parse_report(&text, &path.display().to_string())
}

/// Parses Fluent report text.
pub fn parse_report(text: &str, source: &str) -> Result<FluentReport> {
    let lines: Vec<&str> = text.lines().collect();
    let Some((head, header)) = lines
        .iter()
        .take(20)
        .enumerate()
        .find(|(_, l)| l.trim_start().starts_with('('))
    else {
        return Err(Error::parse(
            source,
            Some(1),
            None,
            "not a Fluent report file: no parenthesised line of quoted column names, such as \
             (\"Time Step\" \"cl\" \"flow-time\"), in the first 20 lines",
        ));
    };
    let Some(inside) = header
        .trim()
        .strip_prefix('(')
        .and_then(|h| h.strip_suffix(')'))
    else {
        return Err(Error::parse(
            source,
            Some(head + 1),
            None,
            "the column-name line opens '(' but does not close it with ')'",
        ));
    };
    let names = quoted_names(inside, source, head + 1)?;
    let title = lines
        .iter()
        .take(head)
        .map(|l| l.trim())
        .find(|l| !l.is_empty())
        .unwrap_or("")
        .trim_matches('"')
        .to_string();
    let rows = lines
        .iter()
        .enumerate()
        .skip(head + 1)
        .map(|(i, l)| (i + 1, *l));
    let table = Table::parse_whitespace_rows(names, rows, source)?;
    Ok(FluentReport { title, table })
}

/// The quoted names of a header line (`"Time Step" "cl"`); anything outside quotes but
/// blanks is an error.
fn quoted_names(s: &str, source: &str, line: usize) -> Result<Vec<String>> {
    let mut names = Vec::new();
    let mut rest = s.trim();
    while !rest.is_empty() {
        let Some(after) = rest.strip_prefix('"') else {
            return Err(Error::parse(
                source,
                Some(line),
                None,
                format!("expected a quoted column name, found '{rest}'"),
            ));
        };
        let Some((name, tail)) = after.split_once('"') else {
            return Err(Error::parse(
                source,
                Some(line),
                None,
                "a column name's quote is not closed",
            ));
        };
        names.push(name.trim().to_string());
        rest = tail.trim_start();
    }
    if names.is_empty() {
        return Err(Error::parse(source, Some(line), None, "no column names"));
    }
    Ok(names)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_title_names_and_rows() {
        let text = "\"cm-rfile\"\n\"Time Step\" \"cm\" \"flow-time\"\n(\"Time Step\" \"cm\" \"flow-time\")\n1 0.5 0.001\n2 0.25 0.002\n";
        let r = parse_report(text, "cm.out").unwrap();
        assert_eq!(r.title, "cm-rfile");
        assert_eq!(r.table.names, vec!["Time Step", "cm", "flow-time"]);
        assert_eq!(r.table.column("cm").unwrap(), &[0.5, 0.25]);
        let bad = text.replace("2 0.25 0.002", "2 0.25");
        let msg = parse_report(&bad, "cm.out").unwrap_err().to_string();
        assert!(
            msg.contains("cm.out, line 5") && msg.contains("2 fields"),
            "{msg}"
        );
        let msg = parse_report("1 2 3\n", "x.out").unwrap_err().to_string();
        assert!(msg.contains("not a Fluent report"), "{msg}");
    }
}
