//! A designed input as the control time-series CSV `simulate --inputs-csv` reads
//! ([`crate::io::inputs_csv`]; docs/design-input.md): `t` (s), then one column per designed
//! control, `elevator_deg`, `aileron_deg`, `rudder_deg`, in degrees.

use std::fmt::Write as _;

use crate::dynamics::Channel;

/// The inputs-CSV column of a surface (`None` for the throttle, which a multisine does not
/// drive).
pub fn column_name(control: Channel) -> Option<&'static str> {
    match control {
        Channel::Elevator => Some("elevator_deg"),
        Channel::Aileron => Some("aileron_deg"),
        Channel::Rudder => Some("rudder_deg"),
        Channel::Throttle => None,
    }
}

/// The CSV text: the header, then one row per time; `values[j][i]` is control j at
/// `times[i]`, rad (written in degrees, 13 significant digits).
pub fn to_csv(times: &[f64], controls: &[Channel], values: &[Vec<f64>]) -> String {
    let mut s = String::from("t");
    for c in controls {
        s.push(',');
        s.push_str(column_name(*c).unwrap_or("throttle_N"));
    }
    s.push('\n');
    for (i, t) in times.iter().enumerate() {
        // Writing to a String cannot fail.
        let _ = write!(s, "{t:.12e}");
        for column in values {
            let v = column.get(i).copied().unwrap_or(0.0).to_degrees();
            let _ = write!(s, ",{v:.12e}");
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_csv_reads_back_as_the_inputs_it_describes() {
        let times = [0.0, 0.5, 1.0];
        let values = vec![vec![0.0, 0.01, 0.0], vec![0.0, -0.02, 0.0]];
        let text = to_csv(&times, &[Channel::Elevator, Channel::Rudder], &values);
        assert!(text.starts_with("t,elevator_deg,rudder_deg\n"), "{text}");
        let table = crate::table::Table::parse(text.as_bytes(), "mem").unwrap();
        let inputs = crate::io::inputs_csv::from_table(&table).unwrap();
        assert_eq!(inputs[1].channel, Channel::Rudder);
        // Degrees out, radians back in: −0.02 rad to 13 digits.
        assert!((inputs[1].values[1] + 0.02).abs() < 1e-14);
    }
}
