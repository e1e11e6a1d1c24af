//! The results of a study as a table of typed columns: one row per case, in case order, the
//! same columns for every case of a plan (so shards merge and a resumed study appends). A
//! missing number (a case that failed, a mode the case does not have) is `None`: an empty CSV
//! cell and a Parquet null, never NaN.

use serde::{Deserialize, Serialize};

/// The type of a column's values: what a reader of a CSV table is told to expect, and what a
/// Parquet column's physical type says.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ColumnKind {
    /// [`Values::Integer`].
    Integer,
    /// [`Values::Real`].
    Real,
    /// [`Values::Text`].
    Text,
}

impl ColumnKind {
    /// The kind's name as the serialized form spells it (`integer`, `real`, `text`).
    pub fn name(self) -> &'static str {
        match self {
            ColumnKind::Integer => "integer",
            ColumnKind::Real => "real",
            ColumnKind::Text => "text",
        }
    }
}

/// The values of one column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Values {
    /// Whole numbers (case numbers, flying-qualities levels 1–4).
    Integer(Vec<Option<i64>>),
    /// Real numbers, in the unit the column names.
    Real(Vec<Option<f64>>),
    /// Text (status, error, warnings); empty when there is none.
    Text(Vec<String>),
}

impl Values {
    /// Number of rows.
    pub fn len(&self) -> usize {
        match self {
            Values::Integer(v) => v.len(),
            Values::Real(v) => v.len(),
            Values::Text(v) => v.len(),
        }
    }

    /// Whether the column has no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The kind of these values.
    pub fn kind(&self) -> ColumnKind {
        match self {
            Values::Integer(_) => ColumnKind::Integer,
            Values::Real(_) => ColumnKind::Real,
            Values::Text(_) => ColumnKind::Text,
        }
    }
}

/// One named column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Column {
    /// Column name as written in the CSV header and the Parquet schema; a quantity with a unit
    /// carries it as a suffix (`alpha_rad`, `dutch_roll.omega_n_rad_s`).
    pub name: String,
    /// The unit in words ("rad", "1/s", "-" for dimensionless, "" for text and levels), kept in
    /// the Parquet file's metadata and the plan echo.
    pub unit: String,
    /// The values, one per row.
    pub values: Values,
}

/// A study's results: columns of equal length, one row per case.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct StudyTable {
    /// The columns, in output order (the first is `case`).
    pub columns: Vec<Column>,
}

impl StudyTable {
    /// Number of rows (0 for a table without columns).
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |c| c.values.len())
    }

    /// The columns' names and kinds, in order: the schema a CSV copy of the table is read
    /// back with ([`crate::io::study_table::parse_csv`]).
    pub fn schema(&self) -> Vec<(String, ColumnKind)> {
        self.columns
            .iter()
            .map(|c| (c.name.clone(), c.values.kind()))
            .collect()
    }

    /// The column of that name.
    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    /// The real values of a column (`None` if there is no such real column).
    pub fn real(&self, name: &str) -> Option<&[Option<f64>]> {
        match &self.column(name)?.values {
            Values::Real(v) => Some(v),
            _ => None,
        }
    }

    /// The whole-number values of a column (`None` if there is no such integer column).
    pub fn integer(&self, name: &str) -> Option<&[Option<i64>]> {
        match &self.column(name)?.values {
            Values::Integer(v) => Some(v),
            _ => None,
        }
    }

    /// The text values of a column (`None` if there is no such text column).
    pub fn text(&self, name: &str) -> Option<&[String]> {
        match &self.column(name)?.values {
            Values::Text(v) => Some(v),
            _ => None,
        }
    }
}
