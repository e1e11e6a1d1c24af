//! TEMPORARY STUB (replaced by the tableio branch).
#![allow(missing_docs, unused)]
use crate::commands::study::table::{Column, ColumnKind, StudyTable, Values};
use crate::error::{Error, Result};
use std::path::Path;
pub fn csv_text(table: &StudyTable) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(table.columns.iter().map(|c| c.name.as_str()))
        .unwrap();
    for r in 0..table.rows() {
        let rec: Vec<String> = table
            .columns
            .iter()
            .map(|c| match &c.values {
                Values::Integer(v) => v[r].map(|x| x.to_string()).unwrap_or_default(),
                Values::Real(v) => v[r].map(|x| format!("{x:?}")).unwrap_or_default(),
                Values::Text(v) => v[r].clone(),
            })
            .collect();
        w.write_record(&rec).unwrap();
    }
    Ok(String::from_utf8(w.into_inner().unwrap()).unwrap())
}
pub fn read_csv(path: &Path, schema: &[(String, ColumnKind)]) -> Result<StudyTable> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let mut cols: Vec<Column> = schema
        .iter()
        .map(|(n, k)| Column {
            name: n.clone(),
            unit: String::new(),
            values: match k {
                ColumnKind::Integer => Values::Integer(vec![]),
                ColumnKind::Real => Values::Real(vec![]),
                ColumnKind::Text => Values::Text(vec![]),
            },
        })
        .collect();
    for rec in r.records() {
        let rec = rec.unwrap();
        for (i, c) in cols.iter_mut().enumerate() {
            let f = &rec[i];
            match &mut c.values {
                Values::Integer(v) => v.push(f.parse().ok()),
                Values::Real(v) => v.push(f.parse().ok()),
                Values::Text(v) => v.push(f.to_string()),
            }
        }
    }
    Ok(StudyTable { columns: cols })
}
pub fn parquet_bytes(table: &StudyTable) -> Result<Vec<u8>> {
    Err(Error::Request("stub".into()))
}
pub fn read_parquet(path: &Path) -> Result<StudyTable> {
    Err(Error::Request("stub".into()))
}
