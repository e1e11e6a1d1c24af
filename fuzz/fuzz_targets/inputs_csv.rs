//! Control time-series CSV (`--inputs-csv`, scenario `inputs_csv`).
#![no_main]

use dynstab::io::inputs_csv;
use dynstab::table::Table;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(table) = Table::parse(data, "fuzz.csv") {
        let _ = inputs_csv::from_table(&table);
    }
});
