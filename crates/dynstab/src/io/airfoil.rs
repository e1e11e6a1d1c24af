//! Airfoil coordinate files (Selig format: an optional name line, then `x z` pairs from the
//! trailing edge over the upper surface to the leading edge and back along the lower surface).
//! Only the mean line is kept ([`Camber::from_coordinates`]).

use std::path::Path;

use crate::geometry::Camber;
use crate::{Error, Result};

/// Reads an airfoil coordinate file and returns its mean line.
pub fn read(path: &Path) -> Result<Camber> {
    let text = crate::files::read_input_text(path)?;
    parse(&text, &path.display().to_string())
}

/// Parses airfoil coordinate text; `source` names it in messages.
pub fn parse(text: &str, source: &str) -> Result<Camber> {
    let mut points = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.is_empty() {
            continue;
        }
        let parsed: Option<Vec<f64>> = fields.iter().map(|f| f.parse::<f64>().ok()).collect();
        match parsed {
            Some(v) if v.len() == 2 => points.push((v[0], v[1])),
            _ if i == 0 => continue, // the airfoil's name
            _ => {
                return Err(Error::parse(
                    source,
                    Some(i + 1),
                    None,
                    format!("expected two numbers 'x z', got '{}'", line.trim()),
                ));
            }
        }
    }
    Camber::from_coordinates(&points, source)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn name_line_is_skipped_and_bad_lines_are_named() {
        let text = "flat plate\n1 0\n0.5 0\n0 0\n0.5 0\n1 0\n";
        assert_eq!(parse(text, "p.dat").unwrap().height(0.3), 0.0);
        let msg = parse("name\n1 0\n0.5 x\n", "p.dat")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("p.dat") && msg.contains("line 3"), "{msg}");
    }
}
