//! One case's row: the columns every case of a plan has (docs/studies.md, "Results"), and the
//! row a case's modes document (or its error) gives.

use serde::{Deserialize, Serialize};

use super::plan::StudyPlan;
use super::table::{Column, ColumnKind, StudyTable, Values};
use crate::aero::DERIVATIVE_NAMES;
use crate::commands::modes::ModesReport;
use crate::error::{Error, Result};
use crate::linear::{Mode, ModeName};

/// The named modes, in column order.
pub const MODES: [ModeName; 6] = [
    ModeName::ShortPeriod,
    ModeName::Phugoid,
    ModeName::DutchRoll,
    ModeName::Roll,
    ModeName::Spiral,
    ModeName::RollSpiral,
];

/// Per mode: column suffix and unit.
const MODE_FIELDS: [(&str, &str); 6] = [
    ("real_per_s", "1/s"),
    ("imag_rad_s", "rad/s"),
    ("omega_n_rad_s", "rad/s"),
    ("zeta", "-"),
    ("time_constant_s", "s"),
    ("time_to_double_s", "s"),
];

/// Trim columns: name, unit.
const TRIM_FIELDS: [(&str, &str); 7] = [
    ("trim.alpha_rad", "rad"),
    ("trim.elevator_rad", "rad"),
    ("trim.theta_rad", "rad"),
    ("trim.thrust_N", "N"),
    ("trim.lift_coefficient", "-"),
    ("trim.drag_coefficient", "-"),
    ("trim.speed_m_s", "m/s"),
];

/// One cell of a row.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Cell {
    /// A whole number or none.
    Integer(Option<i64>),
    /// A real number or none.
    Real(Option<f64>),
    /// Text.
    Text(String),
}

/// A case's row: its number and one cell per column of [`columns`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Case number.
    pub case: usize,
    /// The cells after `case`, in column order.
    pub cells: Vec<Cell>,
}

/// The columns of a plan's rows: name, kind, unit.
pub fn columns(plan: &StudyPlan) -> Vec<(String, ColumnKind, String)> {
    let mut c: Vec<(String, ColumnKind, String)> = Vec::new();
    let mut push = |name: String, kind, unit: &str| c.push((name, kind, unit.to_string()));
    push("case".into(), ColumnKind::Integer, "");
    for p in &plan.parameters {
        push(p.column.clone(), ColumnKind::Real, p.target.unit());
    }
    for name in ["status", "error", "warnings"] {
        push(name.into(), ColumnKind::Text, "");
    }
    for (name, unit) in TRIM_FIELDS {
        push(name.into(), ColumnKind::Real, unit);
    }
    for name in DERIVATIVE_NAMES {
        push(format!("aero.{name}"), ColumnKind::Real, "1/rad");
    }
    for mode in MODES {
        for (field, unit) in MODE_FIELDS {
            push(format!("{}.{field}", mode.as_str()), ColumnKind::Real, unit);
        }
        push(format!("{}.level", mode.as_str()), ColumnKind::Integer, "");
    }
    push("worst_level".into(), ColumnKind::Integer, "");
    c
}

/// The row of a case that ran: its parameters, the trim, the derivatives, the modes and levels.
pub fn ok_row(
    case: usize,
    values: &[f64],
    report: &ModesReport,
    derivatives: Option<&crate::aero::LinearDerivatives>,
) -> Row {
    let mut cells: Vec<Cell> = values.iter().map(|v| Cell::Real(Some(*v))).collect();
    cells.push(Cell::Text("ok".into()));
    cells.push(Cell::Text(String::new()));
    cells.push(Cell::Text(report.warnings.as_slice().join("; ")));
    let t = &report.trim;
    for v in [
        t.alpha,
        t.elevator,
        t.theta,
        t.thrust,
        t.lift_coefficient,
        t.drag_coefficient,
        t.speed,
    ] {
        cells.push(real(v));
    }
    for name in DERIVATIVE_NAMES {
        cells.push(Cell::Real(derivatives.and_then(|d| d.get(name))));
    }
    let level_of = |name: &str| {
        report.flying_qualities.as_ref().and_then(|fq| {
            fq.modes
                .iter()
                .filter(|q| q.mode == name)
                .map(|q| q.level.number())
                .max()
        })
    };
    let mut worst: Option<u8> = None;
    for mode in MODES {
        match report.modes.iter().find(|m| m.name == mode) {
            Some(m) => cells.extend(mode_cells(m)),
            None => cells.extend(std::iter::repeat_n(Cell::Real(None), MODE_FIELDS.len())),
        }
        let level = level_of(mode.as_str());
        worst = worst.max(level);
        cells.push(Cell::Integer(level.map(i64::from)));
    }
    cells.push(Cell::Integer(worst.map(i64::from)));
    Row { case, cells }
}

/// The row of a case that failed: its parameters and the error, nothing else.
pub fn error_row(plan: &StudyPlan, case: usize, values: &[f64], error: &str) -> Row {
    let mut cells: Vec<Cell> = values.iter().map(|v| Cell::Real(Some(*v))).collect();
    cells.push(Cell::Text("error".into()));
    cells.push(Cell::Text(error.to_string()));
    cells.push(Cell::Text(String::new()));
    for (_, kind, _) in columns(plan).iter().skip(cells.len() + 1) {
        cells.push(match kind {
            ColumnKind::Integer => Cell::Integer(None),
            ColumnKind::Real => Cell::Real(None),
            ColumnKind::Text => Cell::Text(String::new()),
        });
    }
    Row { case, cells }
}

fn real(v: f64) -> Cell {
    Cell::Real(Some(v).filter(|v| v.is_finite()))
}

/// A mode's cells: the eigenvalue with imag ≥ 0 (the slowest root of a real pair), ωn, ζ,
/// time constant, time to double.
fn mode_cells(m: &Mode) -> Vec<Cell> {
    let root = m
        .eigenvalues
        .iter()
        .copied()
        .find(|e| e[1] > 0.0)
        .or_else(|| {
            m.eigenvalues
                .iter()
                .copied()
                .max_by(|a, b| a[0].total_cmp(&b[0]))
        });
    let opt = |v: Option<f64>| Cell::Real(v.filter(|v| v.is_finite()));
    vec![
        opt(root.map(|r| r[0])),
        opt(root.map(|r| r[1])),
        opt(m.natural_frequency_rad_s),
        opt(m.damping_ratio),
        opt(m.time_constant_s),
        opt(m.time_to_double_s),
    ]
}

/// The table of `rows` (sorted by case, each case once) under the plan's columns.
pub fn table(plan: &StudyPlan, rows: &[Row]) -> Result<StudyTable> {
    let schema = columns(plan);
    let mut values: Vec<Values> = schema
        .iter()
        .map(|(_, kind, _)| match kind {
            ColumnKind::Integer => Values::Integer(Vec::with_capacity(rows.len())),
            ColumnKind::Real => Values::Real(Vec::with_capacity(rows.len())),
            ColumnKind::Text => Values::Text(Vec::with_capacity(rows.len())),
        })
        .collect();
    for row in rows {
        if row.cells.len() + 1 != schema.len() {
            return Err(Error::InvalidInput(format!(
                "case {}: {} cells where the plan has {} columns",
                row.case,
                row.cells.len() + 1,
                schema.len()
            )));
        }
        let case = i64::try_from(row.case)
            .map_err(|_| Error::InvalidInput(format!("case number {} is too large", row.case)))?;
        if let Values::Integer(v) = &mut values[0] {
            v.push(Some(case));
        }
        for (i, cell) in row.cells.iter().enumerate() {
            push_cell(&mut values[i + 1], cell, &schema[i + 1].0, row.case)?;
        }
    }
    Ok(StudyTable {
        columns: schema
            .into_iter()
            .zip(values)
            .map(|((name, _, unit), values)| Column { name, unit, values })
            .collect(),
    })
}

fn push_cell(column: &mut Values, cell: &Cell, name: &str, case: usize) -> Result<()> {
    match (column, cell) {
        (Values::Integer(v), Cell::Integer(x)) => v.push(*x),
        (Values::Real(v), Cell::Real(x)) => v.push(*x),
        // An untagged cell read back from JSON: a whole number in a real column, or a null.
        (Values::Real(v), Cell::Integer(x)) => v.push(x.map(|x| x as f64)),
        (Values::Integer(v), Cell::Real(None)) => v.push(None),
        (Values::Text(v), Cell::Text(x)) => v.push(x.clone()),
        _ => {
            return Err(Error::InvalidInput(format!(
                "case {case}: column '{name}' has a cell of the wrong type"
            )));
        }
    }
    Ok(())
}

/// The rows of a table read back (CSV or Parquet output of the same plan): checks the columns
/// are the plan's.
pub fn rows_of(plan: &StudyPlan, table: &StudyTable, source: &str) -> Result<Vec<Row>> {
    let schema = columns(plan);
    let names: Vec<&str> = table.columns.iter().map(|c| c.name.as_str()).collect();
    let expected: Vec<&str> = schema.iter().map(|(n, _, _)| n.as_str()).collect();
    if names != expected {
        return Err(Error::InvalidInput(format!(
            "{source}: its columns are not this plan's (was it written by another plan or another version?)"
        )));
    }
    let cases = table
        .integer("case")
        .ok_or_else(|| Error::InvalidInput(format!("{source}: no integer 'case' column")))?;
    let mut rows = Vec::with_capacity(cases.len());
    for (r, case) in cases.iter().enumerate() {
        let case = case.and_then(|c| usize::try_from(c).ok()).ok_or_else(|| {
            Error::InvalidInput(format!("{source}: row {}: no case number", r + 1))
        })?;
        let cells = table.columns[1..]
            .iter()
            .map(|c| match &c.values {
                Values::Integer(v) => Cell::Integer(v[r]),
                Values::Real(v) => Cell::Real(v[r]),
                Values::Text(v) => Cell::Text(v[r].clone()),
            })
            .collect();
        rows.push(Row { case, cells });
    }
    Ok(rows)
}
