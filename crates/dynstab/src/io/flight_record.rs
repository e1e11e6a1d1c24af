//! Flight-test records for `dynstab identify` (docs/identify.md): a CSV table with the columns
//! of [`crate::identify::CHANNELS`] (SI, radians, body axes at the CG; `thrust` and `altitude`
//! optional), or another program's names mapped with `--column TARGET=SOURCE`
//! (`TARGET=-SOURCE` changes the sign, for a logger whose β or δr is the other way round).
//!
//! Sign mapping into dynstab's conventions (docs/conventions.md): α, q positive nose up; β
//! positive with the wind from the right (v > 0); p right wing down; r nose right; ax, ay, az
//! the specific force along body x forward, y right, z down (about −9.81 m/s² on az in level
//! flight: a logger that reads +1 g there needs `--column az=-AZ` and a scale in SI); δe
//! trailing edge down, δa right aileron trailing edge down, δr trailing edge left.
//! `--angles deg` reads every angle in degrees and the rates in degrees per second.

use crate::error::{Error, Result};
use crate::estimate::AngleUnit;
use crate::identify::{CHANNELS, FlightRecord, OPTIONAL_CHANNELS};
use crate::table::Table;

/// One `--column TARGET=SOURCE` of a flight record.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightColumn {
    /// The record channel (`alpha`, `az`, ...).
    pub target: String,
    /// The table's column.
    pub source: String,
    /// Whether the sign is changed.
    pub negate: bool,
}

/// Parses `TARGET=SOURCE` / `TARGET=-SOURCE`.
pub fn parse_column(spec: &str) -> Result<FlightColumn> {
    let Some((target, source)) = spec.split_once('=') else {
        return Err(Error::Request(format!(
            "--column '{spec}': expected TARGET=SOURCE, e.g. alpha=AOA or az=-NZ"
        )));
    };
    let target = target.trim();
    if !CHANNELS.contains(&target) && !OPTIONAL_CHANNELS.contains(&target) {
        return Err(Error::Request(format!(
            "--column '{spec}': unknown target '{target}'; targets are {}, {}",
            CHANNELS.join(", "),
            OPTIONAL_CHANNELS.join(", ")
        )));
    }
    let source = source.trim();
    let (negate, source) = match source.strip_prefix('-') {
        Some(s) => (true, s.trim()),
        None => (false, source),
    };
    if source.is_empty() {
        return Err(Error::Request(format!(
            "--column '{spec}': no source column"
        )));
    }
    Ok(FlightColumn {
        target: target.to_string(),
        source: source.to_string(),
        negate,
    })
}

/// Whether a channel is an angle (degrees with `--angles deg`) or a rate (degrees per second).
fn is_angular(channel: &str) -> bool {
    matches!(
        channel,
        "alpha"
            | "beta"
            | "phi"
            | "theta"
            | "psi"
            | "p"
            | "q"
            | "r"
            | "elevator"
            | "aileron"
            | "rudder"
    )
}

/// The flight record a table holds, with `columns` mapping foreign names and `angles` the unit
/// of angles and rates. A missing channel is an error naming it and the columns there are; the
/// record is validated ([`FlightRecord::validate`]: lengths, finite values, regular time).
pub fn from_table(
    table: &Table,
    columns: &[FlightColumn],
    angles: AngleUnit,
) -> Result<FlightRecord> {
    for (i, c) in columns.iter().enumerate() {
        if columns.iter().take(i).any(|d| d.target == c.target) {
            return Err(Error::Request(format!(
                "--column: '{}' is mapped twice",
                c.target
            )));
        }
    }
    let get = |channel: &str| -> Option<Result<Vec<f64>>> {
        let (name, sign) = match columns.iter().find(|c| c.target == channel) {
            Some(c) => (c.source.as_str(), if c.negate { -1.0 } else { 1.0 }),
            None => (channel, 1.0),
        };
        let mapped = columns.iter().any(|c| c.target == channel);
        let values = match table.column(name) {
            Some(v) => v,
            None if mapped => {
                return Some(Err(Error::parse(
                    &table.source,
                    Some(1),
                    Some(name),
                    format!("--column {channel}={name}: the file has no column '{name}'"),
                )));
            }
            None => return None,
        };
        let scale = if is_angular(channel) {
            angles.radians()
        } else {
            1.0
        };
        Some(Ok(values.iter().map(|v| sign * scale * v).collect()))
    };
    let require = |channel: &str| -> Result<Vec<f64>> {
        get(channel).unwrap_or_else(|| {
            Err(Error::parse(
                &table.source,
                Some(1),
                Some(channel),
                format!(
                    "missing column '{channel}' ({}); the file has {} (map another name with \
                     --column {channel}=NAME)",
                    crate::identify::channel_unit(channel),
                    table.names.join(", ")
                ),
            ))
        })
    };
    let record = FlightRecord {
        source: table.source.clone(),
        t: require("t")?,
        airspeed: require("airspeed")?,
        alpha: require("alpha")?,
        beta: require("beta")?,
        p: require("p")?,
        q: require("q")?,
        r: require("r")?,
        phi: require("phi")?,
        theta: require("theta")?,
        psi: require("psi")?,
        ax: require("ax")?,
        ay: require("ay")?,
        az: require("az")?,
        elevator: require("elevator")?,
        aileron: require("aileron")?,
        rudder: require("rudder")?,
        thrust: get("thrust").transpose()?,
        altitude: get("altitude").transpose()?,
    };
    record.validate()?;
    Ok(record)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(names: &[&str], rows: usize) -> Table {
        Table {
            source: "flight.csv".into(),
            names: names.iter().map(|s| s.to_string()).collect(),
            columns: names
                .iter()
                .enumerate()
                .map(|(j, _)| {
                    (0..rows)
                        .map(|i| {
                            if j == 0 {
                                i as f64 * 0.02
                            } else {
                                1.0 + i as f64 * 1e-3
                            }
                        })
                        .collect()
                })
                .collect(),
        }
    }

    #[test]
    fn a_missing_channel_is_named_with_the_columns_there_are() {
        let t = table(&["t", "airspeed"], 30);
        let e = from_table(&t, &[], AngleUnit::Rad).unwrap_err().to_string();
        assert!(
            e.contains("flight.csv") && e.contains("missing column 'alpha'"),
            "{e}"
        );
        assert!(e.contains("the file has t, airspeed"), "{e}");
    }

    #[test]
    fn columns_map_rename_negate_and_convert_degrees() {
        let mut names: Vec<&str> = CHANNELS.to_vec();
        names[2] = "AOA";
        let t = table(&names, 30);
        let columns = [parse_column("alpha=-AOA").unwrap()];
        let r = from_table(&t, &columns, AngleUnit::Deg).unwrap();
        assert!((r.alpha[0] + 1f64.to_radians()).abs() < 1e-15);
        // Not an angle: airspeed is not converted.
        assert_eq!(r.airspeed[0], 1.0);
        assert!(
            parse_column("alfa=AOA")
                .unwrap_err()
                .to_string()
                .contains("unknown target")
        );
    }
}
