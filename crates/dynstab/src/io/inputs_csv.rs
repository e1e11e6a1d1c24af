//! Control time series from CSV (docs/simulate.md): a `t` column (s) and any of `elevator_deg`,
//! `aileron_deg`, `rudder_deg` (degrees) and `throttle_N` (newtons). Any other column is an
//! error naming the file, the header line and the column.

use std::path::Path;

use crate::dynamics::{Channel, TabulatedInput};
use crate::error::{Error, Result};
use crate::table::Table;

/// The column names this format accepts besides `t`, with the channel each drives and the
/// factor from the file's unit to SI (rad for surfaces, N for throttle).
const COLUMNS: [(&str, Channel, f64); 4] = [
    (
        "elevator_deg",
        Channel::Elevator,
        std::f64::consts::PI / 180.0,
    ),
    (
        "aileron_deg",
        Channel::Aileron,
        std::f64::consts::PI / 180.0,
    ),
    ("rudder_deg", Channel::Rudder, std::f64::consts::PI / 180.0),
    ("throttle_N", Channel::Throttle, 1.0),
];

/// Reads an inputs CSV file: one [`TabulatedInput`] per control column.
pub fn read(path: &Path) -> Result<Vec<TabulatedInput>> {
    from_table(&Table::read(path)?)
}

/// The inputs a table holds (already read from CSV): one per control column, converted to SI.
pub fn from_table(table: &Table) -> Result<Vec<TabulatedInput>> {
    let times = table.require_increasing("t")?.to_vec();
    let mut out = Vec::new();
    for (name, column) in table.names.iter().zip(&table.columns) {
        if name == "t" {
            continue;
        }
        let Some(&(_, channel, scale)) = COLUMNS.iter().find(|c| c.0 == name) else {
            return Err(Error::parse(
                &table.source,
                Some(1),
                Some(name),
                "unknown column (expected t, elevator_deg, aileron_deg, rudder_deg, throttle_N)",
            ));
        };
        out.push(TabulatedInput {
            channel,
            times: times.clone(),
            values: column.iter().map(|v| v * scale).collect(),
        });
    }
    if out.is_empty() {
        return Err(Error::parse(
            &table.source,
            Some(1),
            None,
            "no control columns",
        ));
    }
    Ok(out)
}

impl TabulatedInput {
    /// Reads an inputs CSV file; the same as [`read`] (kept here so that existing callers of
    /// `TabulatedInput::read_csv` keep working; the format lives in `io`, not in `dynamics`).
    pub fn read_csv(path: &Path) -> Result<Vec<TabulatedInput>> {
        read(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::ControlSchedule;

    #[test]
    fn tabulated_interpolates_and_rejects_unknown_columns() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("in.csv");
        std::fs::write(&p, "t,elevator_deg,throttle_N\n0,0,0\n1,2,100\n").unwrap();
        let tabs = read(&p).unwrap();
        let sched = ControlSchedule {
            tables: tabs,
            ..Default::default()
        };
        // Halfway between samples: half of 2° and of 100 N (linear interpolation).
        let c = sched.controls(0.5, 0.5);
        assert!((c.elevator - 1f64.to_radians()).abs() < 1e-15);
        assert!((c.thrust_change - 50.0).abs() < 1e-12);
        std::fs::write(&p, "t,flap_deg\n0,0\n1,2\n").unwrap();
        let msg = read(&p).unwrap_err().to_string();
        assert!(
            msg.contains("flap_deg") && msg.contains("line 1") && msg.contains("in.csv"),
            "{msg}"
        );
        std::fs::write(&p, "t,elevator_deg\n0,0\n1,nan\n").unwrap();
        assert!(read(&p).is_err());
        std::fs::write(&p, "t\n0\n1\n").unwrap();
        let msg = read(&p).unwrap_err().to_string();
        assert!(msg.contains("no control columns"), "{msg}");
    }
}
