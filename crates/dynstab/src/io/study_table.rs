//! A design study's results table ([`StudyTable`]) as CSV or Parquet, and back.
//!
//! **CSV.** The header row holds the column names; each later row one case. Integers are
//! written in decimal, reals in Rust's shortest round-trip form (so reading a value back gives
//! the same bits, `-0.0` included), text as it is, quoted by the `csv` crate where it holds a
//! comma, a quote or a line break. A missing value (`None`) is an empty cell. A CSV file does
//! not say which column holds what kind of value, nor its unit, so it is read back against a
//! schema (the names and [`ColumnKind`]s the study's plan gives) and the units are left empty
//! for the caller, who knows them from the same plan.
//!
//! **Parquet.** One column chunk per column, in row groups of [`ROW_GROUP_ROWS`] rows:
//! integers as `INT64`, reals as `DOUBLE` (both `OPTIONAL`, a missing value being a null), text
//! as `BYTE_ARRAY` with the `String` logical type (`REQUIRED`). The physical type gives the
//! column's kind back; the units are in the file's key-value metadata under [`UNITS_KEY`], a
//! JSON object from column name to unit. Pages are not compressed (the parquet crate is built
//! without codecs): a study table is small, and any Parquet reader reads it.
//!
//! Writing to disk goes through [`crate::files`] (atomic, never over an input): [`write()`].

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use parquet::basic::{ConvertedType, LogicalType, Repetition, Type as PhysicalType};
use parquet::column::reader::ColumnReader;
use parquet::column::writer::ColumnWriter;
use parquet::data_type::ByteArray;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::reader::{FileReader, RowGroupReader, SerializedFileReader};
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::{ColumnDescriptor, Type as SchemaType};

use crate::error::{Error, Result};
use crate::files;
use crate::table::study::{Column, ColumnKind, StudyTable, Values};

/// Rows per Parquet row group (a reader may load one row group at a time).
pub const ROW_GROUP_ROWS: usize = 1 << 16;

/// The key of the Parquet key-value metadata entry that holds the units: a JSON object from
/// column name to unit.
pub const UNITS_KEY: &str = "dynstab.units";

/// The file formats of a results table, told apart by the file's extension (any case).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableFormat {
    /// `.csv` ([`csv_text`]).
    Csv,
    /// `.parquet` ([`parquet_bytes`]).
    Parquet,
}

impl TableFormat {
    /// The format a path's extension names, or an error naming the path.
    pub fn of_path(path: &Path) -> Result<TableFormat> {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("csv") => Ok(TableFormat::Csv),
            Some(e) if e.eq_ignore_ascii_case("parquet") => Ok(TableFormat::Parquet),
            _ => Err(Error::InvalidInput(format!(
                "results file '{}' must end in .csv or .parquet",
                path.display()
            ))),
        }
    }
}

/// Writes `table` to `path` as CSV or Parquet, by the extension (`.csv`, `.parquet`; any other
/// is refused before anything is written), atomically and never over an input file of the
/// enclosing [`files::protecting_inputs`] scope ([`files::write_atomic`]).
pub fn write(path: &Path, table: &StudyTable) -> Result<()> {
    let bytes = match TableFormat::of_path(path)? {
        TableFormat::Csv => csv_text(table)?.into_bytes(),
        TableFormat::Parquet => parquet_bytes(table)?,
    };
    files::write_atomic(path, &[], |out| out.write_all(&bytes))
}

/// Reads a table written by [`write()`]: CSV against `schema` (see [`read_csv`]), Parquet with
/// the kinds and units it holds (`schema` unused).
pub fn read(path: &Path, schema: &[(String, ColumnKind)]) -> Result<StudyTable> {
    match TableFormat::of_path(path)? {
        TableFormat::Csv => read_csv(path, schema),
        TableFormat::Parquet => read_parquet(path),
    }
}

// ------------------------------------------------------------------------------------ checks

/// What every writer requires of a table: at least one column, names non-empty and distinct,
/// every column as long as the first, every real finite (a missing number is `None`, never
/// NaN). Errors name the column.
fn check_table(table: &StudyTable) -> Result<()> {
    let Some(first) = table.columns.first() else {
        return Err(Error::InvalidInput(
            "the results table has no columns".into(),
        ));
    };
    let rows = first.values.len();
    for (j, c) in table.columns.iter().enumerate() {
        if c.name.is_empty() {
            return Err(Error::InvalidInput(format!(
                "column {} of the results table has an empty name",
                j + 1
            )));
        }
        if table.columns[..j].iter().any(|d| d.name == c.name) {
            return Err(Error::InvalidInput(format!(
                "the results table has two columns named '{}'",
                c.name
            )));
        }
        if c.values.len() != rows {
            return Err(Error::InvalidInput(format!(
                "column '{}' has {} rows but column '{}' has {rows}",
                c.name,
                c.values.len(),
                first.name
            )));
        }
        if let Values::Real(v) = &c.values
            && let Some(i) = v.iter().position(|x| x.is_some_and(|x| !x.is_finite()))
        {
            return Err(Error::InvalidInput(format!(
                "column '{}', row {}: {} is not a finite number (a missing value is None)",
                c.name,
                i + 1,
                v[i].unwrap_or_default()
            )));
        }
    }
    Ok(())
}

/// The schema's own checks: at least one column, names non-empty and distinct.
fn check_schema(schema: &[(String, ColumnKind)]) -> Result<()> {
    if schema.is_empty() {
        return Err(Error::InvalidInput(
            "the schema of the results table has no columns".into(),
        ));
    }
    for (j, (name, _)) in schema.iter().enumerate() {
        if name.is_empty() || schema[..j].iter().any(|(n, _)| n == name) {
            return Err(Error::InvalidInput(format!(
                "the schema of the results table has an empty or repeated column name '{name}'"
            )));
        }
    }
    Ok(())
}

// --------------------------------------------------------------------------------------- CSV

/// A real in its shortest round-trip decimal form: Rust's `{}` (`0.35`, `-0`, `120`), or
/// `{:e}` (`1e-300`, `5e-324`, `1.5e20`) outside 1e-5 ≤ |v| < 1e16, where `{}` would write
/// hundreds of zeros. Both print the fewest digits that parse back to the same `f64`.
fn real_text(v: f64) -> String {
    let magnitude = v.abs();
    if magnitude != 0.0 && !(1e-5..1e16).contains(&magnitude) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// The cell of row `i` of `values`.
fn cell(values: &Values, i: usize) -> String {
    match values {
        Values::Integer(v) => v[i].map_or(String::new(), |x| x.to_string()),
        Values::Real(v) => v[i].map_or(String::new(), real_text),
        Values::Text(v) => v[i].clone(),
    }
}

/// The table as CSV text: a header of the column names, then one row per case (see the module
/// documentation for the cells). A table the writers refuse (no columns, unequal lengths,
/// repeated names, a non-finite real) is an error naming the column.
pub fn csv_text(table: &StudyTable) -> Result<String> {
    check_table(table)?;
    let mut writer = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    let csv_err = |e: csv::Error| Error::InvalidInput(format!("writing the results CSV: {e}"));
    writer
        .write_record(table.columns.iter().map(|c| c.name.as_str()))
        .map_err(csv_err)?;
    let mut record: Vec<String> = Vec::with_capacity(table.columns.len());
    for i in 0..table.rows() {
        record.clear();
        record.extend(table.columns.iter().map(|c| cell(&c.values, i)));
        writer.write_record(&record).map_err(csv_err)?;
    }
    let bytes = writer
        .into_inner()
        .map_err(|e| Error::InvalidInput(format!("writing the results CSV: {}", e.error())))?;
    // Invariant: every field written is a Rust string and the csv writer adds only ASCII.
    String::from_utf8(bytes)
        .map_err(|e| Error::InvalidInput(format!("writing the results CSV: {e}")))
}

/// Reads a results CSV written by [`csv_text`], expecting the columns of `schema` in order
/// (see [`parse_csv`]). The file is read with the input cap of [`files::read_input`]; errors
/// name the file, the line and the column.
pub fn read_csv(path: &Path, schema: &[(String, ColumnKind)]) -> Result<StudyTable> {
    let text = files::read_input_text(path)?;
    parse_csv(&text, &path.display().to_string(), schema)
}

/// Parses results CSV text (`source` names it in errors) against `schema`: the header must
/// list exactly the schema's names in its order (the first column that differs is named);
/// each row must have one field per column; an empty cell is `None` in a number column and
/// the empty text in a text column; integers are whole decimal numbers, reals finite numbers.
/// Units are left empty (a CSV does not hold them). A header without rows is an empty table.
pub fn parse_csv(text: &str, source: &str, schema: &[(String, ColumnKind)]) -> Result<StudyTable> {
    check_schema(schema)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut record = csv::StringRecord::new();
    let mut columns: Vec<Values> = schema.iter().map(|(_, k)| empty_values(*k)).collect();
    let mut header_seen = false;
    loop {
        match reader.read_record(&mut record) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => return Err(csv_error(source, &e)),
        }
        let line = record.position().map(|p| p.line() as usize);
        if header_seen {
            push_row(&mut columns, &record, schema, source, line)?;
        } else {
            check_header(&record, schema, source, line)?;
            header_seen = true;
        }
    }
    if !header_seen {
        return Err(Error::parse(source, Some(1), None, "no header row"));
    }
    Ok(StudyTable {
        columns: schema
            .iter()
            .zip(columns)
            .map(|((name, _), values)| Column {
                name: name.clone(),
                unit: String::new(),
                values,
            })
            .collect(),
    })
}

fn empty_values(kind: ColumnKind) -> Values {
    match kind {
        ColumnKind::Integer => Values::Integer(Vec::new()),
        ColumnKind::Real => Values::Real(Vec::new()),
        ColumnKind::Text => Values::Text(Vec::new()),
    }
}

/// The header against the schema: the first column that differs, a missing or an extra one is
/// an error naming it.
fn check_header(
    header: &csv::StringRecord,
    schema: &[(String, ColumnKind)],
    source: &str,
    line: Option<usize>,
) -> Result<()> {
    for (j, (expected, _)) in schema.iter().enumerate() {
        match header.get(j) {
            Some(found) if found == expected => {}
            Some(found) => {
                return Err(Error::parse(
                    source,
                    line,
                    Some(found),
                    format!(
                        "header column {} is '{found}' where the study's table has '{expected}' \
                         (the file is not this plan's results, or its columns were changed)",
                        j + 1
                    ),
                ));
            }
            None => {
                return Err(Error::parse(
                    source,
                    line,
                    Some(expected),
                    format!(
                        "the header ends after {j} columns: column {} '{expected}' of the study's \
                         table is missing",
                        j + 1
                    ),
                ));
            }
        }
    }
    if let Some(extra) = header.get(schema.len()) {
        return Err(Error::parse(
            source,
            line,
            Some(extra),
            format!(
                "header column {} '{extra}' is not a column of the study's table ({} columns)",
                schema.len() + 1,
                schema.len()
            ),
        ));
    }
    Ok(())
}

/// Appends one data row to `columns`; a row of the wrong length or a cell that does not parse
/// is an error naming the line and the column.
fn push_row(
    columns: &mut [Values],
    record: &csv::StringRecord,
    schema: &[(String, ColumnKind)],
    source: &str,
    line: Option<usize>,
) -> Result<()> {
    if record.len() != schema.len() {
        let (field, detail) = if record.len() < schema.len() {
            let missing = &schema[record.len()].0;
            (
                Some(missing.as_str()),
                format!(
                    ": column {} '{missing}' and those after it are missing (a truncated line?)",
                    record.len() + 1
                ),
            )
        } else {
            (None, String::new())
        };
        return Err(Error::parse(
            source,
            line,
            field,
            format!(
                "row has {} fields but the header has {}{detail}",
                record.len(),
                schema.len()
            ),
        ));
    }
    for ((values, (name, _)), field) in columns.iter_mut().zip(schema).zip(record.iter()) {
        let bad =
            |what: &str| Error::parse(source, line, Some(name), format!("'{field}' is not {what}"));
        match values {
            Values::Integer(v) => v.push(match field.trim() {
                "" => None,
                t => Some(t.parse::<i64>().map_err(|_| bad("a whole number"))?),
            }),
            Values::Real(v) => v.push(match field.trim() {
                "" => None,
                t => {
                    let x: f64 = t.parse().map_err(|_| bad("a number"))?;
                    if !x.is_finite() {
                        return Err(bad("a finite number (a missing value is an empty cell)"));
                    }
                    Some(x)
                }
            }),
            Values::Text(v) => v.push(field.to_string()),
        }
    }
    Ok(())
}

/// A `csv` reader error as a parse error naming the file and the line.
fn csv_error(source: &str, e: &csv::Error) -> Error {
    let line = e.position().map(|p| p.line() as usize);
    Error::parse(source, line, None, e.to_string())
}

// ----------------------------------------------------------------------------------- Parquet

/// A parquet crate error while writing, as an error of the table.
fn parquet_write_err(e: parquet::errors::ParquetError) -> Error {
    Error::InvalidInput(format!("writing the results as Parquet: {e}"))
}

/// The Parquet schema of `table`: one primitive field per column (see the module
/// documentation for the types).
fn parquet_schema(table: &StudyTable) -> Result<SchemaType> {
    let fields = table
        .columns
        .iter()
        .map(|c| {
            let (physical, repetition, logical) = match c.values.kind() {
                ColumnKind::Integer => (PhysicalType::INT64, Repetition::OPTIONAL, None),
                ColumnKind::Real => (PhysicalType::DOUBLE, Repetition::OPTIONAL, None),
                ColumnKind::Text => (
                    PhysicalType::BYTE_ARRAY,
                    Repetition::REQUIRED,
                    Some(LogicalType::String),
                ),
            };
            SchemaType::primitive_type_builder(&c.name, physical)
                .with_repetition(repetition)
                .with_logical_type(logical)
                .build()
                .map(Arc::new)
                .map_err(parquet_write_err)
        })
        .collect::<Result<Vec<_>>>()?;
    SchemaType::group_type_builder("schema")
        .with_fields(fields)
        .build()
        .map_err(parquet_write_err)
}

/// The units as the JSON object stored under [`UNITS_KEY`].
fn units_json(table: &StudyTable) -> Result<String> {
    let units: BTreeMap<&str, &str> = table
        .columns
        .iter()
        .map(|c| (c.name.as_str(), c.unit.as_str()))
        .collect();
    serde_json::to_string(&units).map_err(|e| Error::InvalidInput(format!("units JSON: {e}")))
}

/// The table as the bytes of a Parquet file (see the module documentation for the layout).
/// A table the writers refuse (see [`csv_text`]) is an error naming the column.
pub fn parquet_bytes(table: &StudyTable) -> Result<Vec<u8>> {
    check_table(table)?;
    let properties = WriterProperties::builder()
        .set_created_by(format!("dynstab {}", env!("CARGO_PKG_VERSION")))
        .set_max_row_group_row_count(Some(ROW_GROUP_ROWS))
        .set_key_value_metadata(Some(vec![KeyValue::new(
            UNITS_KEY.to_string(),
            units_json(table)?,
        )]))
        .build();
    let schema = Arc::new(parquet_schema(table)?);
    let mut writer = SerializedFileWriter::new(Vec::new(), schema, Arc::new(properties))
        .map_err(parquet_write_err)?;
    let rows = table.rows();
    let mut start = 0;
    while start < rows {
        let end = (start + ROW_GROUP_ROWS).min(rows);
        let mut group = writer.next_row_group().map_err(parquet_write_err)?;
        for column in &table.columns {
            let Some(mut chunk) = group.next_column().map_err(parquet_write_err)? else {
                return Err(Error::InvalidInput(format!(
                    "writing the results as Parquet: no column chunk for '{}'",
                    column.name
                )));
            };
            write_chunk(chunk.untyped(), &column.values, start..end, &column.name)?;
            chunk.close().map_err(parquet_write_err)?;
        }
        group.close().map_err(parquet_write_err)?;
        start = end;
    }
    writer.into_inner().map_err(parquet_write_err)
}

/// Writes rows `range` of `values` into the column chunk `writer`: the non-null values, with
/// definition levels 1 (present) and 0 (null) for the optional number columns.
fn write_chunk(
    writer: &mut ColumnWriter<'_>,
    values: &Values,
    range: std::ops::Range<usize>,
    name: &str,
) -> Result<()> {
    fn split<T: Copy>(v: &[Option<T>]) -> (Vec<T>, Vec<i16>) {
        let present = v.iter().filter_map(|x| *x).collect();
        let levels = v.iter().map(|x| i16::from(x.is_some())).collect();
        (present, levels)
    }
    let written = match (writer, values) {
        (ColumnWriter::Int64ColumnWriter(w), Values::Integer(v)) => {
            let (present, levels) = split(&v[range]);
            w.write_batch(&present, Some(&levels), None)
        }
        (ColumnWriter::DoubleColumnWriter(w), Values::Real(v)) => {
            let (present, levels) = split(&v[range]);
            w.write_batch(&present, Some(&levels), None)
        }
        (ColumnWriter::ByteArrayColumnWriter(w), Values::Text(v)) => {
            let present: Vec<ByteArray> = v[range]
                .iter()
                .map(|s| ByteArray::from(s.as_str()))
                .collect();
            w.write_batch(&present, None, None)
        }
        _ => {
            return Err(Error::InvalidInput(format!(
                "writing the results as Parquet: column '{name}' does not match its schema type"
            )));
        }
    };
    written.map(|_| ()).map_err(parquet_write_err)
}

/// Reads a results table written by [`parquet_bytes`] (read with the input cap of
/// [`files::read_input`]); errors name the file and, where it is known, the column.
pub fn read_parquet(path: &Path) -> Result<StudyTable> {
    let bytes = files::read_input(path)?;
    parse_parquet(bytes, &path.display().to_string())
}

/// Parses the bytes of a Parquet results file (`source` names it in errors): every column of
/// the file's schema must be a top-level `INT64`, `DOUBLE` or UTF-8 `BYTE_ARRAY` column; the
/// units come from [`UNITS_KEY`] (empty when the file has none).
pub fn parse_parquet(bytes: Vec<u8>, source: &str) -> Result<StudyTable> {
    let err = |field: Option<&str>, e: &dyn std::fmt::Display| {
        Error::parse(
            source,
            None,
            field,
            format!("not a readable Parquet table: {e}"),
        )
    };
    let reader = SerializedFileReader::new(bytes::Bytes::from(bytes)).map_err(|e| err(None, &e))?;
    let metadata = reader.metadata();
    let file = metadata.file_metadata();
    let descriptors = file.schema_descr().columns();
    if descriptors.is_empty() {
        return Err(err(None, &"the file has no columns"));
    }
    let kinds = descriptors
        .iter()
        .map(|d| column_kind(d).map_err(|m| err(Some(d.name()), &m)))
        .collect::<Result<Vec<_>>>()?;
    let units = units_of(file.key_value_metadata(), source)?;
    let mut columns: Vec<Column> = descriptors
        .iter()
        .zip(&kinds)
        .map(|(d, &kind)| Column {
            name: d.name().to_string(),
            unit: units.get(d.name()).cloned().unwrap_or_default(),
            values: empty_values(kind),
        })
        .collect();
    if let Some(j) =
        (0..columns.len()).find(|&j| columns[..j].iter().any(|c| c.name == columns[j].name))
    {
        return Err(err(Some(&columns[j].name), &"two columns have this name"));
    }
    for g in 0..reader.num_row_groups() {
        let group = reader.get_row_group(g).map_err(|e| err(None, &e))?;
        let rows = usize::try_from(group.metadata().num_rows())
            .map_err(|_| err(None, &"a row group has a negative row count"))?;
        for (j, column) in columns.iter_mut().enumerate() {
            read_chunk(group.as_ref(), j, rows, &mut column.values)
                .map_err(|m| err(Some(&column.name), &m))?;
        }
    }
    let table = StudyTable { columns };
    let declared = usize::try_from(file.num_rows()).unwrap_or(usize::MAX);
    if table.rows() != declared {
        return Err(err(
            None,
            &format!(
                "the footer declares {declared} rows, the row groups hold {}",
                table.rows()
            ),
        ));
    }
    Ok(table)
}

/// The kind of a Parquet column, or why it is not a column of a results table.
fn column_kind(d: &ColumnDescriptor) -> std::result::Result<ColumnKind, String> {
    if d.path().parts().len() != 1 || d.max_rep_level() != 0 {
        return Err("a nested or repeated column (a results table has flat columns)".into());
    }
    let utf8 = matches!(d.logical_type_ref(), Some(LogicalType::String))
        || d.converted_type() == ConvertedType::UTF8;
    match d.physical_type() {
        PhysicalType::INT64 => Ok(ColumnKind::Integer),
        PhysicalType::DOUBLE => Ok(ColumnKind::Real),
        PhysicalType::BYTE_ARRAY if utf8 => Ok(ColumnKind::Text),
        other => Err(format!(
            "physical type {other} (a results table has INT64, DOUBLE and UTF-8 BYTE_ARRAY columns)"
        )),
    }
}

/// The units stored under [`UNITS_KEY`]: name → unit, empty when the entry is absent.
fn units_of(metadata: Option<&Vec<KeyValue>>, source: &str) -> Result<BTreeMap<String, String>> {
    let Some(entry) = metadata.and_then(|kv| kv.iter().find(|e| e.key == UNITS_KEY)) else {
        return Ok(BTreeMap::new());
    };
    serde_json::from_str(entry.value.as_deref().unwrap_or("{}")).map_err(|e| {
        Error::parse(
            source,
            None,
            Some(UNITS_KEY),
            format!("the units are not a JSON object of texts: {e}"),
        )
    })
}

/// Appends the `rows` values of column `j` of one row group to `values`; the message says what
/// is wrong (a type that does not match, a null in a text column, too few values).
fn read_chunk(
    group: &dyn RowGroupReader,
    j: usize,
    rows: usize,
    values: &mut Values,
) -> std::result::Result<(), String> {
    let reader = group.get_column_reader(j).map_err(|e| e.to_string())?;
    let mut levels: Vec<i16> = Vec::with_capacity(rows);
    let nullable = group.metadata().column(j).column_descr().max_def_level() > 0;
    match (reader, values) {
        (ColumnReader::Int64ColumnReader(mut r), Values::Integer(out)) => {
            let mut present: Vec<i64> = Vec::with_capacity(rows);
            read_all(rows, |n| {
                r.read_records(n, Some(&mut levels), None, &mut present)
            })?;
            out.extend(assemble(&present, &levels, nullable, rows)?);
        }
        (ColumnReader::DoubleColumnReader(mut r), Values::Real(out)) => {
            let mut present: Vec<f64> = Vec::with_capacity(rows);
            read_all(rows, |n| {
                r.read_records(n, Some(&mut levels), None, &mut present)
            })?;
            if let Some(x) = present.iter().find(|x| !x.is_finite()) {
                return Err(format!(
                    "{x} is not a finite number (a missing value is a null)"
                ));
            }
            out.extend(assemble(&present, &levels, nullable, rows)?);
        }
        (ColumnReader::ByteArrayColumnReader(mut r), Values::Text(out)) => {
            let mut present: Vec<ByteArray> = Vec::with_capacity(rows);
            read_all(rows, |n| {
                r.read_records(n, Some(&mut levels), None, &mut present)
            })?;
            for cell in assemble(&present, &levels, nullable, rows)? {
                let cell = cell.ok_or("a text column holds a null")?;
                let text = cell.as_utf8().map_err(|_| "a text value is not UTF-8")?;
                out.push(text.to_string());
            }
        }
        _ => return Err("the column's reader does not match its type".into()),
    }
    Ok(())
}

/// Calls `read(n)` (a column reader's `read_records`, returning records read first) until
/// `rows` records are read; a read that makes no progress is a truncated chunk.
fn read_all(
    rows: usize,
    mut read: impl FnMut(usize) -> parquet::errors::Result<(usize, usize, usize)>,
) -> std::result::Result<(), String> {
    let mut done = 0;
    while done < rows {
        let (records, _, _) = read(rows - done).map_err(|e| e.to_string())?;
        if records == 0 {
            return Err(format!(
                "the row group holds {rows} rows but the column {done}"
            ));
        }
        done += records;
    }
    Ok(())
}

/// The `rows` cells of a chunk from its non-null values and (for a nullable column) its
/// definition levels: level 1 takes the next value, level 0 is a null.
fn assemble<T: Clone>(
    present: &[T],
    levels: &[i16],
    nullable: bool,
    rows: usize,
) -> std::result::Result<Vec<Option<T>>, String> {
    if !nullable {
        if present.len() != rows {
            return Err(format!("{} values for {rows} rows", present.len()));
        }
        return Ok(present.iter().cloned().map(Some).collect());
    }
    if levels.len() != rows || levels.iter().filter(|&&l| l > 0).count() != present.len() {
        return Err(format!(
            "{} definition levels and {} values for {rows} rows",
            levels.len(),
            present.len()
        ));
    }
    let mut next = present.iter();
    Ok(levels
        .iter()
        .map(|&l| if l > 0 { next.next().cloned() } else { None })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn column(name: &str, unit: &str, values: Values) -> Column {
        Column {
            name: name.into(),
            unit: unit.into(),
            values,
        }
    }

    /// A table with every awkward value: signed zero, subnormals, extremes, missing values,
    /// text with separators, quotes, line breaks, padding and non-ASCII.
    fn awkward() -> StudyTable {
        let reals = vec![
            Some(-0.0),
            Some(1e-300),
            Some(5e-324),
            Some(f64::MAX),
            Some(0.1 + 0.2),
            None,
            Some(-1.5e-7),
            Some(1e16),
            Some(123_456_789.123_456_78),
        ];
        let n = reals.len();
        let text = [
            "",
            "a,b",
            "say \"hi\"",
            "line 1\nline 2",
            "ünïcødé ∂ζ/∂β — 47°",
            "  padded  ",
            "crlf\r\ninside",
            "#not a comment",
            "\"",
        ];
        StudyTable {
            columns: vec![
                column(
                    "case",
                    "",
                    Values::Integer((0..n as i64).map(Some).collect()),
                ),
                column("V-tail 47 deg.dihedral_deg", "deg", Values::Real(reals)),
                column(
                    "roll.level",
                    "",
                    Values::Integer(vec![
                        Some(i64::MAX),
                        Some(i64::MIN),
                        None,
                        Some(-1),
                        Some(0),
                        Some(4),
                        None,
                        Some(1 << 53),
                        Some((1 << 53) + 1),
                    ]),
                ),
                column(
                    "error",
                    "",
                    Values::Text(text.iter().map(|s| s.to_string()).collect()),
                ),
            ],
        }
    }

    /// Equal tables with reals compared bit for bit (`==` would take -0.0 for 0.0).
    fn assert_same_bits(a: &StudyTable, b: &StudyTable) {
        assert_eq!(a.schema(), b.schema());
        for (x, y) in a.columns.iter().zip(&b.columns) {
            assert_eq!(x.unit, y.unit, "{}", x.name);
            match (&x.values, &y.values) {
                (Values::Real(u), Values::Real(v)) => {
                    let bits = |w: &[Option<f64>]| -> Vec<Option<u64>> {
                        w.iter().map(|z| z.map(f64::to_bits)).collect()
                    };
                    assert_eq!(bits(u), bits(v), "{}", x.name);
                }
                (u, v) => assert_eq!(u, v, "{}", x.name),
            }
        }
    }

    fn without_units(t: &StudyTable) -> StudyTable {
        let mut t = t.clone();
        for c in &mut t.columns {
            c.unit.clear();
        }
        t
    }

    #[test]
    fn csv_round_trips_every_value_bit_for_bit() {
        let table = awkward();
        let text = csv_text(&table).unwrap();
        let back = parse_csv(&text, "mem.csv", &table.schema()).unwrap();
        assert_same_bits(&back, &without_units(&table));
        // The cells as written: shortest forms, an empty cell for None, quotes where needed.
        let mut lines = text.lines();
        assert_eq!(
            lines.next().unwrap(),
            "case,V-tail 47 deg.dihedral_deg,roll.level,error"
        );
        assert_eq!(lines.next().unwrap(), "0,-0,9223372036854775807,");
        assert_eq!(
            lines.next().unwrap(),
            "1,1e-300,-9223372036854775808,\"a,b\""
        );
        assert_eq!(lines.next().unwrap(), "2,5e-324,,\"say \"\"hi\"\"\"");
        assert!(text.contains("\n5,,4,  padded  \n"), "{text}");
        assert!(text.contains(",1e16,9007199254740992,"), "{text}");
        assert!(text.contains(",123456789.12345678,"), "{text}");
        // A byte-order mark and CRLF line ends (a spreadsheet's save; here the header's, as a
        // CRLF inside a quoted cell would be part of the text) read the same.
        let crlf = format!("\u{feff}{}", text.replacen('\n', "\r\n", 1));
        let back = parse_csv(&crlf, "crlf.csv", &table.schema()).unwrap();
        assert_same_bits(&back, &without_units(&table));
    }

    #[test]
    fn a_header_alone_is_an_empty_table_and_one_column_of_nones_survives() {
        let mut table = awkward();
        for c in &mut table.columns {
            c.values = empty_values(c.values.kind());
        }
        let text = csv_text(&table).unwrap();
        let back = parse_csv(&text, "mem", &table.schema()).unwrap();
        assert_eq!(back.rows(), 0);
        assert_eq!(back, without_units(&table));
        let back = parse_parquet(parquet_bytes(&table).unwrap(), "mem").unwrap();
        assert_eq!(back, table);
        // A single column whose rows are all empty cells: each row is still a row.
        let nones = StudyTable {
            columns: vec![column("x", "m", Values::Real(vec![None, None, Some(1.0)]))],
        };
        let text = csv_text(&nones).unwrap();
        assert_eq!(parse_csv(&text, "mem", &nones.schema()).unwrap().rows(), 3);
    }

    #[test]
    fn parquet_round_trips_every_value_and_unit_bit_for_bit() {
        let table = awkward();
        let bytes = parquet_bytes(&table).unwrap();
        assert_eq!(&bytes[..4], b"PAR1");
        assert_eq!(&bytes[bytes.len() - 4..], b"PAR1");
        let back = parse_parquet(bytes, "mem.parquet").unwrap();
        assert_same_bits(&back, &table);
    }

    #[test]
    fn parquet_file_is_typed_and_carries_its_units_for_any_reader() {
        use parquet::record::Field;
        let table = awkward();
        let reader =
            SerializedFileReader::new(bytes::Bytes::from(parquet_bytes(&table).unwrap())).unwrap();
        let meta = reader.metadata().file_metadata();
        assert_eq!(meta.num_rows(), 9);
        assert_eq!(reader.num_row_groups(), 1);
        assert!(meta.created_by().unwrap().starts_with("dynstab "));
        let columns = meta.schema_descr().columns();
        let types: Vec<_> = columns
            .iter()
            .map(|c| {
                (
                    c.name(),
                    c.physical_type(),
                    c.self_type().get_basic_info().repetition(),
                )
            })
            .collect();
        assert_eq!(
            types,
            [
                ("case", PhysicalType::INT64, Repetition::OPTIONAL),
                (
                    "V-tail 47 deg.dihedral_deg",
                    PhysicalType::DOUBLE,
                    Repetition::OPTIONAL
                ),
                ("roll.level", PhysicalType::INT64, Repetition::OPTIONAL),
                ("error", PhysicalType::BYTE_ARRAY, Repetition::REQUIRED),
            ]
        );
        assert_eq!(columns[3].logical_type_ref(), Some(&LogicalType::String));
        assert_eq!(columns[3].converted_type(), ConvertedType::UTF8);
        let kv = meta.key_value_metadata().unwrap();
        let units = kv.iter().find(|e| e.key == UNITS_KEY).unwrap();
        let units: serde_json::Value = serde_json::from_str(units.value.as_ref().unwrap()).unwrap();
        assert_eq!(
            units,
            serde_json::json!({"case": "", "V-tail 47 deg.dihedral_deg": "deg", "roll.level": "", "error": ""})
        );
        // The crate's row reader (its record API, not the column readers `parse_parquet`
        // uses) sees the same values and nulls.
        let rows: Vec<_> = reader
            .get_row_iter(None)
            .unwrap()
            .map(Result::unwrap)
            .collect();
        assert_eq!(rows.len(), 9);
        let cells = |i: usize| -> Vec<Field> {
            rows[i].get_column_iter().map(|(_, f)| f.clone()).collect()
        };
        assert_eq!(
            cells(1),
            [
                Field::Long(1),
                Field::Double(1e-300),
                Field::Long(i64::MIN),
                Field::Str("a,b".into())
            ]
        );
        assert_eq!(cells(5)[1], Field::Null);
        assert_eq!(cells(2)[2], Field::Null);
        match &cells(0)[1] {
            Field::Double(z) => assert_eq!(z.to_bits(), (-0.0f64).to_bits()),
            other => panic!("{other:?}"),
        }
        assert_eq!(cells(4)[3], Field::Str("ünïcødé ∂ζ/∂β — 47°".into()));
    }

    #[test]
    fn a_long_table_is_split_into_row_groups_and_read_back_whole() {
        let n = ROW_GROUP_ROWS + 7;
        let table = StudyTable {
            columns: vec![
                column(
                    "case",
                    "",
                    Values::Integer((0..n as i64).map(Some).collect()),
                ),
                column(
                    "zeta",
                    "-",
                    Values::Real(
                        (0..n)
                            .map(|i| (i % 3 != 0).then(|| i as f64 / 7.0))
                            .collect(),
                    ),
                ),
                column(
                    "status",
                    "",
                    Values::Text((0..n).map(|i| format!("s{i}")).collect()),
                ),
            ],
        };
        let bytes = parquet_bytes(&table).unwrap();
        let reader = SerializedFileReader::new(bytes::Bytes::from(bytes.clone())).unwrap();
        assert_eq!(reader.num_row_groups(), 2);
        assert_eq!(reader.metadata().row_group(1).num_rows(), 7);
        assert_same_bits(&parse_parquet(bytes, "mem").unwrap(), &table);
    }

    fn schema() -> Vec<(String, ColumnKind)> {
        awkward().schema()
    }

    fn message(text: &str) -> String {
        parse_csv(text, "results.csv", &schema())
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn a_truncated_or_garbled_line_is_an_error_naming_line_and_column() {
        let good = csv_text(&awkward()).unwrap();
        // The file cut in the middle of its last row, after its second field.
        let cut = &good[..good.rfind(",9007199254740993").unwrap()];
        let last_line = good.lines().count();
        let m = message(cut);
        assert!(
            m.contains("results.csv")
                && m.contains(&format!("line {last_line}"))
                && m.contains("'roll.level'")
                && m.contains("truncated"),
            "{m}"
        );
        let header = "case,V-tail 47 deg.dihedral_deg,roll.level,error\n";
        let m = message(&format!("{header}0,1.5,2,ok\n1,1.5e,3,ok\n"));
        assert!(
            m.contains("line 3")
                && m.contains("'V-tail 47 deg.dihedral_deg'")
                && m.contains("'1.5e'"),
            "{m}"
        );
        let m = message(&format!("{header}0,1.5,2.0,ok\n"));
        assert!(
            m.contains("line 2") && m.contains("'roll.level'") && m.contains("whole number"),
            "{m}"
        );
        let m = message(&format!("{header}0,inf,2,ok\n"));
        assert!(m.contains("line 2") && m.contains("finite"), "{m}");
        let m = message(&format!("{header}0,NaN,2,ok\n"));
        assert!(m.contains("finite"), "{m}");
        let m = message(&format!("{header}0,1,2,ok,extra\n"));
        assert!(
            m.contains("line 2") && m.contains("5 fields but the header has 4"),
            "{m}"
        );
        // A quoted cell with a line break counts its lines: the error is on the row's line.
        let m = message(&format!("{header}0,1,2,\"two\nlines\"\n1,x,2,ok\n"));
        assert!(m.contains("line 4"), "{m}");
        assert!(message("").contains("no header row"));
    }

    #[test]
    fn a_header_other_than_the_schema_names_the_first_differing_column() {
        let m = message("case,V-tail 47 deg.dihedral_deg,roll_level,error\n");
        assert!(
            m.contains("line 1")
                && m.contains("'roll_level'")
                && m.contains("'roll.level'")
                && m.contains("column 3"),
            "{m}"
        );
        let m = message("case,V-tail 47 deg.dihedral_deg,roll.level\n");
        assert!(
            m.contains("line 1") && m.contains("'error'") && m.contains("missing"),
            "{m}"
        );
        let m = message("case,V-tail 47 deg.dihedral_deg,roll.level,error,spare\n");
        assert!(m.contains("'spare'") && m.contains("column 5"), "{m}");
        // Reordered columns are a different header, not the same table.
        let m = message("V-tail 47 deg.dihedral_deg,case,roll.level,error\n");
        assert!(m.contains("column 1"), "{m}");
    }

    #[test]
    fn tables_the_writers_cannot_represent_are_refused_naming_the_column() {
        let mut t = awkward();
        t.columns[1].values = Values::Real(vec![Some(f64::NAN); 9]);
        for e in [csv_text(&t).unwrap_err(), parquet_bytes(&t).unwrap_err()] {
            assert!(
                e.to_string()
                    .contains("'V-tail 47 deg.dihedral_deg', row 1"),
                "{e}"
            );
        }
        let mut t = awkward();
        t.columns[2].values = Values::Integer(vec![Some(1)]);
        assert!(
            csv_text(&t)
                .unwrap_err()
                .to_string()
                .contains("'roll.level' has 1 rows")
        );
        let mut t = awkward();
        t.columns[2].name = "case".into();
        assert!(
            parquet_bytes(&t)
                .unwrap_err()
                .to_string()
                .contains("two columns named 'case'")
        );
        assert!(csv_text(&StudyTable::default()).is_err());
        assert!(parse_csv("a\n", "mem", &[]).is_err());
    }

    #[test]
    fn write_picks_the_format_by_extension_and_refuses_others() {
        let dir = tempfile::tempdir().unwrap();
        let table = awkward();
        let csv_path = dir.path().join("results.CSV");
        write(&csv_path, &table).unwrap();
        assert_same_bits(
            &read(&csv_path, &table.schema()).unwrap(),
            &without_units(&table),
        );
        let pq_path = dir.path().join("results.parquet");
        write(&pq_path, &table).unwrap();
        assert_eq!(&std::fs::read(&pq_path).unwrap()[..4], b"PAR1");
        assert_same_bits(&read_parquet(&pq_path).unwrap(), &table);
        assert_same_bits(&read(&pq_path, &[]).unwrap(), &table);
        let err = write(&dir.path().join("results.xlsx"), &table).unwrap_err();
        assert!(
            err.to_string().contains("must end in .csv or .parquet"),
            "{err}"
        );
        assert!(write(&dir.path().join("results"), &table).is_err());
        // Nothing but the two tables (no temporary, nothing for the refused ones).
        let mut names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        names.sort();
        assert_eq!(names, ["results.CSV", "results.parquet"]);
        // A damaged Parquet file is an error naming it, not a panic.
        let bytes = std::fs::read(&pq_path).unwrap();
        std::fs::write(&pq_path, &bytes[..bytes.len() / 2]).unwrap();
        let err = read_parquet(&pq_path).unwrap_err().to_string();
        assert!(
            err.contains("results.parquet") && err.contains("Parquet"),
            "{err}"
        );
        // A CSV file read as the wrong plan's table names the file.
        let mut other = table.schema();
        other[3].0 = "warnings".into();
        let err = read_csv(&csv_path, &other).unwrap_err().to_string();
        assert!(
            err.contains("results.CSV, line 1") && err.contains("'warnings'"),
            "{err}"
        );
    }
}
