//! Column maps: which column of a foreign table is dynstab's `t`, `theta`, `CL`, `Cm`, ...
//!
//! A record written by another program names its columns its own way (`Time`, `flow-time`,
//! `"CMy"`, `cm-1`). A [`ColumnMapping`] says where each of dynstab's columns comes from, with a
//! factor for sign changes and reference-length rescaling (SU2's `CMx` is −Cl·b/L_ref, for
//! instance). The mapping is resolved in this order, and every entry records why it was chosen,
//! so the command can echo it:
//!
//! 1. the user's `--column TARGET=SOURCE` (or `TARGET=-SOURCE` to change the sign);
//! 2. the defaults of the file's format (the SU2 and VSPAERO axis mappings);
//! 3. a column named exactly like the target (`Cl` is the rolling moment, `CL` the lift);
//! 4. a common alias, matched case-insensitively (`time`, `Time`, `t`; `cl` → lift `CL`), also
//!    with a Fluent report definition's numeric suffix (`cm-1` → `Cm`).

use std::str::FromStr;

use crate::error::{Error, Result};
use crate::table::Table;

/// dynstab's column names for a forced-oscillation record: time, motion angles, coefficients.
pub const FORCED_TARGETS: [&str; 12] = [
    "t", "theta", "phi", "psi", "CL", "CD", "CY", "Cl", "Cm", "Cn", "CX", "CZ",
];

/// Case-insensitive aliases per target. The rolling-moment `Cl` has no bare `cl` alias: in CFD
/// outputs a lower-case `cl` is the lift (Fluent, SU2), so it maps to `CL`.
const ALIASES: &[(&str, &[&str])] = &[
    (
        "t",
        &[
            "t",
            "time",
            "cur_time",
            "flow-time",
            "flow_time",
            "physical_time",
            "physical-time",
        ],
    ),
    ("theta", &["theta", "pitch_angle"]),
    ("phi", &["phi", "roll_angle"]),
    ("psi", &["psi", "yaw_angle"]),
    ("CL", &["cl", "clift", "lift", "cltot", "lift-coefficient"]),
    ("CD", &["cd", "cdrag", "drag", "cdtot", "drag-coefficient"]),
    (
        "CY",
        &["cy", "cs", "cside", "cstot", "side-force-coefficient"],
    ),
    ("Cl", &["cml", "croll", "roll-moment-coefficient"]),
    ("Cm", &["cm", "cmm", "cpitch", "pitch-moment-coefficient"]),
    ("Cn", &["cn", "cmn", "cyaw", "yaw-moment-coefficient"]),
    ("CX", &["cx"]),
    ("CZ", &["cz"]),
];

/// One `--column TARGET=SOURCE` (or `TARGET=-SOURCE`) given by the user.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnSpec {
    /// dynstab's column name (`t`, `theta`, `Cm`, ...).
    pub target: String,
    /// The file's column name.
    pub source: String,
    /// Whether the source's sign is changed.
    pub negate: bool,
}

impl FromStr for ColumnSpec {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let Some((target, source)) = s.split_once('=') else {
            return Err(Error::InvalidInput(format!(
                "--column '{s}': expected TARGET=SOURCE, e.g. time=t or Cm=CMy (TARGET=-SOURCE \
                 changes the sign)"
            )));
        };
        let target = canonical_target(target.trim()).ok_or_else(|| {
            Error::InvalidInput(format!(
                "--column '{s}': unknown target '{}'; targets are {}",
                target.trim(),
                FORCED_TARGETS.join(", ")
            ))
        })?;
        let source = source.trim();
        let (negate, source) = match source.strip_prefix('-') {
            Some(rest) => (true, rest.trim()),
            None => (false, source),
        };
        if source.is_empty() {
            return Err(Error::InvalidInput(format!(
                "--column '{s}': the source column name is empty"
            )));
        }
        Ok(ColumnSpec {
            target: target.to_string(),
            source: source.to_string(),
            negate,
        })
    }
}

/// A target given on the command line: exact, else the case-insensitive match of a target or
/// the aliases `time`/`Time` for `t` (`Cl` and `CL` differ only in case, so they must be exact).
fn canonical_target(name: &str) -> Option<&'static str> {
    if let Some(t) = FORCED_TARGETS.iter().find(|t| **t == name) {
        return Some(t);
    }
    if name.eq_ignore_ascii_case("time") {
        return Some("t");
    }
    FORCED_TARGETS
        .iter()
        .find(|t| t.eq_ignore_ascii_case(name) && !t.eq_ignore_ascii_case("cl"))
        .copied()
}

/// Where one of dynstab's columns comes from.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ColumnMapping {
    /// dynstab's column.
    pub target: String,
    /// The file's column.
    pub source: String,
    /// target = factor × source (−1 for a sign change; reference-length ratios for SU2's
    /// moment coefficients).
    pub factor: f64,
    /// Why: "--column", "exact name", "alias", or the format's axis mapping.
    pub reason: String,
}

impl ColumnMapping {
    /// A mapping from a format's defaults.
    pub fn new(target: &str, source: &str, factor: f64, reason: impl Into<String>) -> Self {
        ColumnMapping {
            target: target.to_string(),
            source: source.to_string(),
            factor,
            reason: reason.into(),
        }
    }

    /// One line for the echo: `Cm = -1 × "CMy"   (SU2 axes ...)`.
    pub fn describe(&self) -> String {
        let how = if self.factor == 1.0 {
            format!("'{}'", self.source)
        } else if self.factor == -1.0 {
            format!("-'{}'", self.source)
        } else {
            format!("{} × '{}'", self.factor, self.source)
        };
        format!("{:<5} = {how}  ({})", self.target, self.reason)
    }
}

/// A table with dynstab's column names, and how they were found.
#[derive(Debug, Clone, PartialEq)]
pub struct MappedTable {
    /// Mapped columns under the target names, then the unmapped ones under their own names.
    pub table: Table,
    /// One entry per mapped column.
    pub mapping: Vec<ColumnMapping>,
    /// Remarks (ambiguous aliases).
    pub notes: Vec<String>,
}

/// Resolves the mapping of `table`'s columns onto [`FORCED_TARGETS`] (see the module
/// documentation for the order) and builds the renamed table.
pub fn map_columns(
    table: &Table,
    explicit: &[ColumnSpec],
    format_defaults: &[ColumnMapping],
) -> Result<MappedTable> {
    let mut mapping: Vec<ColumnMapping> = Vec::new();
    let mut notes = Vec::new();
    let taken = |m: &[ColumnMapping], target: &str| m.iter().any(|e| e.target == target);
    for spec in explicit {
        if taken(&mapping, &spec.target) {
            return Err(Error::InvalidInput(format!(
                "--column gives '{}' twice",
                spec.target
            )));
        }
        let source = find_source(table, &spec.source)?;
        mapping.push(ColumnMapping::new(
            &spec.target,
            source,
            if spec.negate { -1.0 } else { 1.0 },
            "--column",
        ));
    }
    for d in format_defaults {
        if !taken(&mapping, &d.target) && table.column(&d.source).is_some() {
            mapping.push(d.clone());
        }
    }
    let used = |m: &[ColumnMapping], name: &str| m.iter().any(|e| e.source == name);
    for target in FORCED_TARGETS {
        if taken(&mapping, target) || table.column(target).is_none() || used(&mapping, target) {
            continue;
        }
        mapping.push(ColumnMapping::new(target, target, 1.0, "exact name"));
    }
    for (target, aliases) in ALIASES {
        if taken(&mapping, target) {
            continue;
        }
        let candidates: Vec<&String> = table
            .names
            .iter()
            .filter(|n| {
                !used(&mapping, n)
                    && aliases
                        .iter()
                        .any(|a| a.eq_ignore_ascii_case(without_report_suffix(n.trim())))
            })
            .collect();
        if let Some(first) = candidates.first() {
            if candidates.len() > 1 {
                notes.push(format!(
                    "columns '{}' could all be '{target}'; '{first}' is used (choose with \
                     --column {target}=NAME)",
                    candidates
                        .iter()
                        .map(|c| c.as_str())
                        .collect::<Vec<_>>()
                        .join("', '")
                ));
            }
            mapping.push(ColumnMapping::new(target, first, 1.0, "alias"));
        }
    }
    // Keep the targets' order for a stable echo.
    mapping.sort_by_key(|m| FORCED_TARGETS.iter().position(|t| *t == m.target));
    Ok(MappedTable {
        table: build(table, &mapping),
        mapping,
        notes,
    })
}

/// A name without a Fluent report definition's numeric suffix (`cl-1` → `cl`).
fn without_report_suffix(name: &str) -> &str {
    match name.rsplit_once('-') {
        Some((stem, digits))
            if !stem.is_empty()
                && !digits.is_empty()
                && digits.bytes().all(|b| b.is_ascii_digit()) =>
        {
            stem
        }
        _ => name,
    }
}

/// The column `name` of `table`: exact, else the unique case-insensitive match.
fn find_source<'t>(table: &'t Table, name: &str) -> Result<&'t str> {
    if let Some(n) = table.names.iter().find(|n| *n == name) {
        return Ok(n);
    }
    let matches: Vec<&String> = table
        .names
        .iter()
        .filter(|n| n.eq_ignore_ascii_case(name))
        .collect();
    match matches.as_slice() {
        [one] => Ok(one),
        _ => Err(Error::parse(
            &table.source,
            None,
            Some(name),
            format!(
                "--column names a column the file does not have{} (the header has: {})",
                if matches.is_empty() {
                    ""
                } else {
                    " exactly; several differ only in case"
                },
                table.names.join(", ")
            ),
        )),
    }
}

/// The renamed table: mapped columns (scaled) first, then the unmapped ones.
fn build(table: &Table, mapping: &[ColumnMapping]) -> Table {
    let mut names = Vec::new();
    let mut columns = Vec::new();
    for m in mapping {
        // Invariant: every source was looked up in `table` when the mapping was made.
        let Some(src) = table.column(&m.source) else {
            continue;
        };
        names.push(m.target.clone());
        columns.push(if m.factor == 1.0 {
            src.to_vec()
        } else {
            src.iter().map(|v| v * m.factor).collect()
        });
    }
    for (n, c) in table.names.iter().zip(&table.columns) {
        if mapping.iter().any(|m| &m.source == n) {
            continue;
        }
        let name = if names.contains(n) {
            format!("{n} (unmapped)")
        } else {
            n.clone()
        };
        names.push(name);
        columns.push(c.clone());
    }
    Table {
        source: table.source.clone(),
        names,
        columns,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(names: &[&str]) -> Table {
        Table {
            source: "mem".into(),
            names: names.iter().map(|s| s.to_string()).collect(),
            columns: names.iter().map(|_| vec![1.0, 2.0]).collect(),
        }
    }

    #[test]
    fn aliases_exact_names_and_explicit_columns() {
        let t = table(&["Time", "cl", "Cm", "Cl", "alpha"]);
        let m = map_columns(&t, &[], &[]).unwrap();
        let find = |target: &str| m.mapping.iter().find(|e| e.target == target).cloned();
        assert_eq!(find("t").unwrap().source, "Time");
        assert_eq!(find("CL").unwrap().source, "cl");
        assert_eq!(find("Cl").unwrap().source, "Cl");
        assert_eq!(find("Cm").unwrap().reason, "exact name");
        assert_eq!(m.table.names, vec!["t", "CL", "Cl", "Cm", "alpha"]);
        let spec: ColumnSpec = "Cm=-alpha".parse().unwrap();
        assert!(spec.negate);
        let m = map_columns(&t, &[spec], &[]).unwrap();
        assert_eq!(m.table.column("Cm").unwrap(), &[-1.0, -2.0]);
        assert!(m.table.column("Cm (unmapped)").is_some());
    }

    #[test]
    fn bad_specs_are_errors() {
        assert!("Cm".parse::<ColumnSpec>().is_err());
        assert!("Cq=x".parse::<ColumnSpec>().is_err());
        assert!("Cm=".parse::<ColumnSpec>().is_err());
        assert_eq!("time=t".parse::<ColumnSpec>().unwrap().target, "t");
        let t = table(&["t", "x"]);
        let msg = map_columns(&t, &["Cm=y".parse().unwrap()], &[])
            .unwrap_err()
            .to_string();
        assert!(msg.contains("'y'") && msg.contains("t, x"), "{msg}");
    }
}
