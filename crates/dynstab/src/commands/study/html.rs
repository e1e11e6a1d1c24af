//! TEMPORARY STUB (replaced by the tableio branch).
#![allow(missing_docs, unused)]
use super::table::StudyTable;
use crate::aircraft::{AircraftClass, FlightPhase};
use crate::error::Result;
pub struct PageInfo {
    pub title: String,
    pub parameters: Vec<String>,
    pub method: String,
    pub class: Option<AircraftClass>,
    pub category: Option<FlightPhase>,
    pub samples_note: String,
}
pub fn page(table: &StudyTable, info: &PageInfo) -> Result<String> {
    Ok(String::from("<html></html>"))
}
