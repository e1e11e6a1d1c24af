//! AVL mass files (`.mass`): point masses with their own inertias, summed about the common CG
//! and converted to SI and dynstab body axes.

use std::path::Path;

use super::{strip, to_body};
use crate::aircraft::MassProperties;
use crate::{Error, Result};

/// What an AVL mass file gives: the mass properties about the CG plus where the CG is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassDistribution {
    /// Mass (kg) and Ixx, Iyy, Izz, Ixz = ∫x z dm (kg·m², Etkin's definition) about the CG in
    /// body axes.
    pub properties: MassProperties,
    /// Centre of gravity in body axes (x forward, y right, z down), m, from the origin of the
    /// AVL geometry.
    pub cg: [f64; 3],
    /// Product of inertia Ixy = ∫x y dm about the CG, body axes, kg·m². The rigid-body model
    /// assumes an aircraft symmetric about its x–z plane and does not use it.
    pub ixy: f64,
    /// Product of inertia Iyz = ∫y z dm about the CG, body axes, kg·m² (not used, as `ixy`).
    pub iyz: f64,
    /// Metres per AVL length unit (the file's Lunit).
    pub length_unit: f64,
    /// Gravitational acceleration of the file's `g = ...` line, m/s² (`None` when the file has
    /// none). AVL's eigenmode analysis uses it. It is given in the unit *names* of the Lunit and
    /// Tunit lines (AVL's files say "must be in the unit names given above"): 9.81 after
    /// `Lunit = 0.0254 m` is 9.81 m/s², 32.18 after `Lunit = 1.0 ft` is 32.18 ft/s².
    pub gravity: Option<f64>,
    /// Air density of the file's `rho = ...` line, kg/m³, given in the unit names of Munit and
    /// Lunit as `g` is (`None` when absent).
    pub density: Option<f64>,
}

/// Length unit names of `Lunit` and their size in metres (exact: the international foot and
/// inch, NIST SP 811 appendix B).
const LENGTH_UNITS: &[(&str, f64)] = &[
    ("m", 1.0),
    ("cm", 0.01),
    ("mm", 0.001),
    ("km", 1000.0),
    ("in", 0.0254),
    ("ft", 0.3048),
];

/// Mass unit names of `Munit` and their size in kilograms (the avoirdupois pound exactly;
/// the slug = 1 lbf·s²/ft = 0.45359237 · 9.80665 / 0.3048 kg, NIST SP 811 appendix B).
const MASS_UNITS: &[(&str, f64)] = &[
    ("kg", 1.0),
    ("g", 0.001),
    ("lbm", 0.45359237),
    ("lb", 0.45359237),
    ("slug", 0.45359237 * 9.80665 / 0.3048),
];

/// Time unit names of `Tunit` and their size in seconds.
const TIME_UNITS: &[(&str, f64)] = &[("s", 1.0), ("ms", 0.001), ("min", 60.0), ("h", 3600.0)];

/// Reads an AVL mass file.
pub fn read_mass(path: &Path) -> Result<MassDistribution> {
    let text = crate::files::read_input_text(path)?;
    parse_mass(&text, &path.display().to_string())
}

/// The columns of a mass line: mass x y z Ixx Iyy Izz Ixy Ixz Iyz.
const COLUMNS: usize = 10;

/// What the lines read so far have set: units, the `*` factors and `+` offsets applied to the
/// columns that follow them, and the items (AVL units and axes).
struct MassFile {
    length_unit: f64,
    mass_unit: f64,
    time_unit: f64,
    /// SI size of the unit *names* of the Lunit, Munit, Tunit lines (1 without a name): the
    /// units `g` and `rho` are given in (AVL reads them as they are and computes in the named
    /// units, `MASGET`).
    named_length: f64,
    /// See `named_length`.
    named_mass: f64,
    /// See `named_length`.
    named_time: f64,
    gravity: Option<f64>,
    density: Option<f64>,
    factor: [f64; COLUMNS],
    offset: [f64; COLUMNS],
    items: Vec<[f64; COLUMNS]>,
}

/// Parses AVL mass-file text. Lines: `Lunit = 0.0254 m`, `Munit = 1 kg`, `Tunit`, `g`, `rho`,
/// `* factors` and `+ offsets` (applied to the columns that follow), then
/// `mass x y z [Ixx Iyy Izz [Ixy Ixz Iyz]]` (AVL axes; inertias about the item's own CG).
pub fn parse_mass(text: &str, source: &str) -> Result<MassDistribution> {
    // A byte-order mark (some Windows editors write one) is not part of the first key.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut file = MassFile {
        length_unit: 1.0,
        mass_unit: 1.0,
        time_unit: 1.0,
        named_length: 1.0,
        named_mass: 1.0,
        named_time: 1.0,
        gravity: None,
        density: None,
        factor: [1.0; COLUMNS],
        offset: [0.0; COLUMNS],
        items: Vec::new(),
    };
    for (i, raw) in text.lines().enumerate() {
        let no = i + 1;
        let line = strip(raw);
        if line.is_empty() {
            continue;
        }
        match line.split_once('=') {
            Some((key, value)) => file.setting(key.trim(), value, source, no)?,
            None => file.columns_line(line, source, no)?,
        }
    }
    file.totals(source)
}

impl MassFile {
    /// A `key = value [unit]` line.
    fn setting(&mut self, key: &str, value: &str, source: &str, no: usize) -> Result<()> {
        let mut toks = value.split_whitespace();
        let v: f64 = toks
            .next()
            .and_then(|t| t.parse().ok())
            .filter(|v: &f64| v.is_finite() && *v > 0.0)
            .ok_or_else(|| {
                Error::parse(source, Some(no), Some(key), "expected a positive number")
            })?;
        let unit = toks.next().unwrap_or("");
        let key_lower = key.to_ascii_lowercase();
        let (target, named, name, units): (_, _, _, &[(&str, f64)]) = match key_lower.as_str() {
            "lunit" => (
                &mut self.length_unit,
                &mut self.named_length,
                "Lunit",
                LENGTH_UNITS,
            ),
            "munit" => (
                &mut self.mass_unit,
                &mut self.named_mass,
                "Munit",
                MASS_UNITS,
            ),
            "tunit" => (
                &mut self.time_unit,
                &mut self.named_time,
                "Tunit",
                TIME_UNITS,
            ),
            // In the named units (e.g. m/s² and kg/m³ after `Lunit = 0.0254 m`, `Munit =
            // 0.001 kg`): converted in `totals`, after every unit line has been read.
            "g" => {
                self.gravity = Some(v);
                return Ok(());
            }
            "rho" => {
                self.density = Some(v);
                return Ok(());
            }
            _ => return Err(Error::parse(source, Some(no), Some(key), "unknown setting")),
        };
        // AVL prints the unit name and computes in the file's units; dynstab converts to SI, so
        // the name must be one it knows (no name: SI).
        let si = if unit.is_empty() {
            Some(1.0)
        } else {
            units
                .iter()
                .find(|(n, _)| n.eq_ignore_ascii_case(unit))
                .map(|&(_, f)| f)
        };
        let Some(si) = si else {
            let known: Vec<&str> = units.iter().map(|(n, _)| *n).collect();
            return Err(Error::parse(
                source,
                Some(no),
                Some(key),
                format!(
                    "unit '{unit}' not understood; give {name} in one of {}",
                    known.join(", ")
                ),
            ));
        };
        *target = v * si;
        *named = si;
        Ok(())
    }

    /// A `* factors`, `+ offsets` or mass line.
    fn columns_line(&mut self, line: &str, source: &str, no: usize) -> Result<()> {
        let (kind, body) = match line.chars().next() {
            Some(c @ ('*' | '+')) => (Some(c), &line[1..]),
            _ => (None, line),
        };
        let vals = numbers(body, source, no)?;
        let target = match kind {
            Some('*') => &mut self.factor,
            Some(_) => &mut self.offset,
            None => {
                if vals.len() < 4 {
                    return Err(Error::parse(
                        source,
                        Some(no),
                        None,
                        "a mass line needs at least 'mass x y z'",
                    ));
                }
                let mut item = [0.0; COLUMNS];
                for (k, v) in vals.iter().enumerate() {
                    item[k] = v * self.factor[k] + self.offset[k];
                }
                // An item's own moments of inertia are sums of m·r²: never negative.
                for (k, name) in [(4, "Ixx"), (5, "Iyy"), (6, "Izz")] {
                    if item[k] < 0.0 {
                        return Err(Error::parse(
                            source,
                            Some(no),
                            Some(&format!("column {} ({name})", k + 1)),
                            format!("an item's own {name} must not be negative, got {}", item[k]),
                        ));
                    }
                }
                self.items.push(item);
                return Ok(());
            }
        };
        target[..vals.len()].copy_from_slice(&vals);
        Ok(())
    }

    /// Total mass, CG and inertia about the CG (parallel-axis theorem), in SI and body axes.
    fn totals(&self, source: &str) -> Result<MassDistribution> {
        let items = &self.items;
        let mass: f64 = items.iter().map(|it| it[0]).sum();
        if mass.is_nan() || mass <= 0.0 {
            return Err(Error::parse(
                source,
                None,
                None,
                format!("total mass must be positive, got {mass}"),
            ));
        }
        let cg: Vec<f64> = (1..4)
            .map(|k| items.iter().map(|it| it[0] * it[k]).sum::<f64>() / mass)
            .collect();
        let (mut ixx, mut iyy, mut izz, mut ixy, mut ixz, mut iyz) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for it in items {
            let (m, x, y, z) = (it[0], it[1] - cg[0], it[2] - cg[1], it[3] - cg[2]);
            ixx += it[4] + m * (y * y + z * z);
            iyy += it[5] + m * (x * x + z * z);
            izz += it[6] + m * (x * x + y * y);
            ixy += it[7] + m * x * y;
            ixz += it[8] + m * x * z;
            iyz += it[9] + m * y * z;
        }
        let (lunit, munit) = (self.length_unit, self.mass_unit);
        let (named_l, named_m, named_t) = (self.named_length, self.named_mass, self.named_time);
        let ki = munit * lunit * lunit;
        // Body axes (−X, Y, −Z): x z keeps its sign, x y and y z change sign.
        Ok(MassDistribution {
            properties: MassProperties {
                mass: mass * munit,
                Ixx: ixx * ki,
                Iyy: iyy * ki,
                Izz: izz * ki,
                Ixz: ixz * ki,
                // The CG position is carried in `cg` (body axes, m), not as a chord fraction.
                xcg: None,
            },
            cg: to_body([cg[0] * lunit, cg[1] * lunit, cg[2] * lunit]),
            ixy: -ixy * ki,
            iyz: -iyz * ki,
            length_unit: lunit,
            gravity: self.gravity.map(|g| g * named_l / (named_t * named_t)),
            density: self
                .density
                .map(|r| r * named_m / (named_l * named_l * named_l)),
        })
    }
}

/// Up to ten finite numbers; an error names the line and the column.
fn numbers(body: &str, source: &str, no: usize) -> Result<Vec<f64>> {
    let vals: Vec<f64> = body
        .split_whitespace()
        .enumerate()
        .map(|(k, t)| {
            t.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    Error::parse(
                        source,
                        Some(no),
                        Some(&format!("column {}", k + 1)),
                        format!("'{t}' is not a finite number"),
                    )
                })
        })
        .collect::<Result<_>>()?;
    if vals.len() > COLUMNS {
        return Err(Error::parse(
            source,
            Some(no),
            None,
            "more than 10 columns (mass x y z Ixx Iyy Izz Ixy Ixz Iyz)",
        ));
    }
    Ok(vals)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_of_inertia_change_sign_as_the_axes_do() {
        // Two 1 kg points at AVL (1, 1, 1) and (−1, −1, −1): CG at the origin, and in AVL axes
        // Ixy = Ixz = Iyz = Σ m·(product) = 2 kg·m². Body axes (x, y, z) = (−X, Y, −Z): x·z keeps
        // its sign, x·y and y·z change sign (exact arithmetic on small integers).
        let m = parse_mass("1 1 1 1\n1 -1 -1 -1\n", "p.mass").unwrap();
        assert_eq!(m.cg, [0.0; 3]);
        assert_eq!(m.properties.Ixz, 2.0);
        assert_eq!((m.ixy, m.iyz), (-2.0, -2.0));
        assert_eq!(m.properties.mass, 2.0);
        // Ixx = Σ m (y² + z²) = 4.
        assert_eq!(m.properties.Ixx, 4.0);
        assert_eq!(m.length_unit, 1.0);
        assert_eq!((m.gravity, m.density), (None, None));
    }

    #[test]
    fn gravity_and_density_are_read_in_the_named_units() {
        // AVL's MASGET reads g and rho as they are and computes in the units the Lunit, Munit,
        // Tunit lines name (its files: "must be in the unit names given above"). After
        // `Lunit = 0.0254 m`, `Munit = 0.001 kg` (geometry in inches, masses in grams) g = 9.81
        // is m/s² and rho = 1.225 kg/m³ (AVL's own allegro.mass, bd.mass, supra.mass).
        let text = "Lunit = 0.0254 m\nMunit = 0.001 kg\nTunit = 1.0 s\ng = 9.81\nrho = 1.225\n1000 0 0 0\n";
        let m = parse_mass(text, "p.mass").unwrap();
        assert_eq!((m.gravity, m.density), (Some(9.81), Some(1.225)));
        assert_eq!(m.properties.mass, 1.0);
        assert_eq!(m.length_unit, 0.0254);
        // Named English units (AVL's plane.mass): 32.18 ft/s², 0.002378 slug/ft³, to SI.
        let text =
            "Lunit = 1.0 ft\nMunit = 1.0 slug\nTunit = 1.0 s\ng = 32.18\nrho = 0.002378\n1 0 0 0\n";
        let m = parse_mass(text, "p.mass").unwrap();
        let slug = 0.45359237 * 9.80665 / 0.3048;
        assert!((m.gravity.unwrap() - 32.18 * 0.3048).abs() < 1e-12);
        assert!((m.density.unwrap() - 0.002378 * slug / 0.3048f64.powi(3)).abs() < 1e-12);
        // Half-foot file units named in ft: g stays in ft/s², not in half-feet per s².
        let m = parse_mass("Lunit = 0.5 ft\ng = 32.18\n1 0 0 0\n", "p.mass").unwrap();
        assert!((m.gravity.unwrap() - 32.18 * 0.3048).abs() < 1e-12);
        assert_eq!(m.length_unit, 0.5 * 0.3048);
    }

    #[test]
    fn errors_name_the_setting_or_the_line() {
        let msg = parse_mass("Munit = 1 stone\n", "p.mass")
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("p.mass, line 1") && msg.contains("Munit in one of kg, g, lbm"),
            "{msg}"
        );
        let msg = parse_mass("1 0 0\n", "p.mass").unwrap_err().to_string();
        assert!(
            msg.contains("line 1") && msg.contains("mass x y z"),
            "{msg}"
        );
        let msg = parse_mass("# nothing\n", "p.mass").unwrap_err().to_string();
        assert!(msg.contains("total mass must be positive"), "{msg}");
    }
}
