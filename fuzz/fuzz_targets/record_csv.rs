//! Record CSV / numeric tables (`fit forced|free|static`, inputs): the table reader, then what
//! the fits pick out of it (columns by name, forced-oscillation records for every axis).
#![no_main]

use dynstab::estimate::AngleUnit;
use dynstab::estimate::forced::{Axis, ForcedRecord, PrescribedMotion};
use dynstab::table::Table;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(table) = Table::parse(data, "fuzz.csv") else {
        return;
    };
    let _ = table.require("t");
    let _ = table.require_increasing("t");
    let motion = PrescribedMotion {
        amplitude: 0.1,
        frequency_hz: 1.0,
        phase: 0.0,
    };
    for axis in [Axis::Pitch, Axis::Roll, Axis::Yaw] {
        let _ = ForcedRecord::from_table(&table, axis, AngleUnit::Deg, None);
        let _ = ForcedRecord::from_table(&table, axis, AngleUnit::Rad, Some(motion));
    }
});
