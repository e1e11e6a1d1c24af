//! A numeric table (a time-history record) written as CSV: a header row of the column names,
//! then one row per sample, 17 significant digits (round-trips every f64). `io::table` reads it
//! back, so `dynstab fit forced` reads what `dynstab oscillate -o` writes.

use std::fmt::Write;

use crate::table::Table;

/// The table as CSV text, after `#` comment lines (one per entry of `comments`).
pub fn table_csv(table: &Table, comments: &[String]) -> String {
    let mut s = String::new();
    for c in comments {
        // A comment line cannot contain a line break.
        let _ = writeln!(s, "# {}", c.replace('\n', " "));
    }
    s.push_str(&table.names.join(","));
    s.push('\n');
    for i in 0..table.rows() {
        for (j, col) in table.columns.iter().enumerate() {
            if j > 0 {
                s.push(',');
            }
            let _ = write!(s, "{:.16e}", col[i]);
        }
        s.push('\n');
    }
    s
}
