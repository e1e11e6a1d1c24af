//! Camber lines: the only airfoil property a vortex lattice sees.
//!
//! A thin-surface lattice enforces flow tangency to the mean line. As in AVL, camber enters
//! through the slope dz/dx of the mean line at each control point, applied as a rotation of the
//! panel normal (the lattice itself stays on the flat chord surface). Coordinates are fractions
//! of the chord, x from the leading edge aft, z up from the chord line.

use crate::{Error, Result};

/// A section's mean line.
#[derive(Debug, Clone, PartialEq)]
pub enum Camber {
    /// Flat plate (symmetric airfoil).
    Flat,
    /// NACA 4-digit mean line: maximum camber `m` (fraction of chord) at `p` (fraction of chord).
    Naca4 {
        /// Maximum camber, fraction of chord (first digit / 100).
        m: f64,
        /// Chordwise position of maximum camber (second digit / 10).
        p: f64,
    },
    /// A tabulated mean line z(x), x strictly increasing from 0 to 1 (from airfoil coordinates).
    Table {
        /// Chord fractions.
        x: Vec<f64>,
        /// Mean-line heights, fraction of chord.
        z: Vec<f64>,
    },
    /// AVL's representation: mean-line slopes dz/dx at chord stations `x` (0..1, ascending),
    /// read with Akima's interpolation (see [`super::camber_avl`]).
    Slopes {
        /// Chord fractions.
        x: Vec<f64>,
        /// Mean-line slopes dz/dx at `x`.
        s: Vec<f64>,
    },
}

impl Camber {
    /// The NACA 4-digit mean line from its designation (e.g. "2412"; thickness is irrelevant).
    pub fn naca4(code: &str) -> Result<Camber> {
        let digits: Vec<u32> = code.chars().filter_map(|c| c.to_digit(10)).collect();
        if code.trim().len() != 4 || digits.len() != 4 {
            return Err(Error::InvalidInput(format!(
                "NACA designation must have 4 digits, got '{code}'"
            )));
        }
        let m = digits[0] as f64 / 100.0;
        let p = digits[1] as f64 / 10.0;
        if m == 0.0 {
            return Ok(Camber::Flat);
        }
        if p <= 0.0 || p >= 1.0 {
            return Err(Error::InvalidInput(format!(
                "NACA '{code}': cambered section needs its maximum-camber position digit between 1 and 9"
            )));
        }
        Ok(Camber::Naca4 { m, p })
    }

    /// Mean-line slope dz/dx at chord fraction `x` (0..1).
    pub fn slope(&self, x: f64) -> f64 {
        match self {
            Camber::Flat => 0.0,
            // NACA 4-digit mean line (Abbott & von Doenhoff, Theory of Wing Sections, §6.4):
            // z = m/p²(2px − x²) for x < p, z = m/(1−p)²((1−2p) + 2px − x²) for x ≥ p.
            Camber::Naca4 { m, p } => {
                if x < *p {
                    2.0 * m / (p * p) * (p - x)
                } else {
                    2.0 * m / ((1.0 - p) * (1.0 - p)) * (p - x)
                }
            }
            Camber::Table { x: xs, z } => {
                // Slope of the piecewise-linear interpolant.
                let k = match xs.iter().position(|&xi| xi >= x) {
                    Some(0) => 1,
                    Some(k) => k,
                    None => xs.len() - 1,
                };
                (z[k] - z[k - 1]) / (xs[k] - xs[k - 1])
            }
            Camber::Slopes { x: xs, s } => super::camber_avl::akima(xs, s, x).0,
        }
    }

    /// Mean slope over the chord interval [x0, x1]: (z(x1) − z(x0))/(x1 − x0). Using the mean
    /// over a panel rather than a point value keeps coarse lattices consistent.
    pub fn mean_slope(&self, x0: f64, x1: f64) -> f64 {
        match self {
            Camber::Flat => 0.0,
            _ => (self.height(x1) - self.height(x0)) / (x1 - x0),
        }
    }

    /// Mean-line height z(x), fraction of chord.
    pub fn height(&self, x: f64) -> f64 {
        match self {
            Camber::Flat => 0.0,
            Camber::Naca4 { m, p } => {
                if x < *p {
                    m / (p * p) * (2.0 * p * x - x * x)
                } else {
                    m / ((1.0 - p) * (1.0 - p)) * ((1.0 - 2.0 * p) + 2.0 * p * x - x * x)
                }
            }
            Camber::Table { x: xs, z } => {
                let k = match xs.iter().position(|&xi| xi >= x) {
                    Some(0) => 1,
                    Some(k) => k,
                    None => xs.len() - 1,
                };
                let t = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
                z[k - 1] + t * (z[k] - z[k - 1])
            }
            Camber::Slopes { .. } => {
                // z(x) = ∫₀ˣ slope, Simpson's rule on 64 intervals (z(0) = 0).
                let n = 64;
                let h = x / n as f64;
                let sum: f64 = (0..=n)
                    .map(|i| {
                        let w = if i == 0 || i == n {
                            1.0
                        } else if i % 2 == 1 {
                            4.0
                        } else {
                            2.0
                        };
                        w * self.slope(i as f64 * h)
                    })
                    .sum();
                sum * h / 3.0
            }
        }
    }

    /// The mean line of an airfoil given by coordinates in the usual (Selig) order: from the
    /// trailing edge over the upper surface to the leading edge and back along the lower surface.
    /// The chord runs from the point of minimum x to the mean of the two trailing-edge points;
    /// the mean line is the average of the upper and lower surfaces at common chord stations.
    pub fn from_coordinates(points: &[(f64, f64)], source: &str) -> Result<Camber> {
        let (upper, lower) = chord_surfaces(points, source)?;
        // Cosine-spaced chord stations resolve the leading-edge region.
        let n = 60;
        let xs: Vec<f64> = (0..=n)
            .map(|k| 0.5 * (1.0 - (std::f64::consts::PI * k as f64 / n as f64).cos()))
            .collect();
        let z: Vec<f64> = xs
            .iter()
            .map(|&x| 0.5 * (interpolate(&upper, x) + interpolate(&lower, x)))
            .collect();
        Ok(Camber::Table { x: xs, z })
    }
}

/// A polyline of (x, z) points, chord fractions.
type Curve = Vec<(f64, f64)>;

/// The upper and lower surfaces of Selig-ordered airfoil coordinates in chord axes (x along
/// the chord from the leading edge, normalised to 1), each running leading edge → trailing edge.
fn chord_surfaces(points: &[(f64, f64)], source: &str) -> Result<(Curve, Curve)> {
    let fail = |message: String| Error::parse(source, None, None, message);
    if points.len() < 5 {
        return Err(fail(format!(
            "airfoil needs at least 5 coordinate points, got {}",
            points.len()
        )));
    }
    if let Some((i, _)) = points
        .iter()
        .enumerate()
        .find(|(_, (x, z))| !x.is_finite() || !z.is_finite())
    {
        return Err(fail(format!(
            "airfoil coordinate point {} is not a finite number",
            i + 1
        )));
    }
    let ile = points
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.0.total_cmp(&b.1.0))
        .map(|(i, _)| i)
        .unwrap_or(0); // non-empty: checked above
    if ile == 0 || ile == points.len() - 1 {
        return Err(fail("airfoil coordinates must run trailing edge → upper surface → leading edge → lower surface → trailing edge".into()));
    }
    let (xle, zle) = points[ile];
    let first = points[0];
    let last = points[points.len() - 1];
    let (xte, zte) = (0.5 * (first.0 + last.0), 0.5 * (first.1 + last.1));
    let chord = ((xte - xle).powi(2) + (zte - zle).powi(2)).sqrt();
    if chord <= 0.0 {
        return Err(fail("airfoil has zero chord".into()));
    }
    // Rotate into chord axes (x along the chord, normalised to 1).
    let (cx, cz) = ((xte - xle) / chord, (zte - zle) / chord);
    let to_chord = |(x, z): (f64, f64)| {
        let (dx, dz) = (x - xle, z - zle);
        ((dx * cx + dz * cz) / chord, (-dx * cz + dz * cx) / chord)
    };
    let upper: Curve = points[..=ile].iter().rev().map(|&p| to_chord(p)).collect();
    let lower: Curve = points[ile..].iter().map(|&p| to_chord(p)).collect();
    for (name, surface) in [("upper", &upper), ("lower", &lower)] {
        if surface.windows(2).any(|w| w[1].0 < w[0].0) {
            return Err(fail(format!(
                "airfoil {name} surface is not monotone in x (expected Selig order)"
            )));
        }
    }
    Ok((upper, lower))
}

/// Linear interpolation of z(x) on a surface given as (x, z) points with x non-decreasing.
fn interpolate(s: &[(f64, f64)], x: f64) -> f64 {
    let k = s
        .iter()
        .position(|p| p.0 >= x)
        .unwrap_or(s.len() - 1)
        .max(1);
    let (x0, z0) = s[k - 1];
    let (x1, z1) = s[k];
    if x1 > x0 {
        z0 + (x - x0) / (x1 - x0) * (z1 - z0)
    } else {
        z1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn naca_mean_line_is_continuous_with_zero_end_heights() {
        let c = Camber::naca4("2412").unwrap();
        // z(0) = z(1) = 0, maximum 0.02 at x = 0.4 (definition of the 4-digit line).
        assert!(c.height(0.0).abs() < 1e-15 && c.height(1.0).abs() < 1e-15);
        assert!((c.height(0.4) - 0.02).abs() < 1e-15);
        assert!(c.slope(0.4).abs() < 1e-15);
        assert_eq!(Camber::naca4("0012").unwrap(), Camber::Flat);
        assert!(Camber::naca4("24x2").is_err());
    }

    #[test]
    fn mean_line_from_coordinates_recovers_naca_camber() {
        // Build NACA 2412-like coordinates: camber ± a thickness, then recover the camber.
        let c = Camber::naca4("2412").unwrap();
        let n = 80;
        let xs: Vec<f64> = (0..=n)
            .map(|k| 0.5 * (1.0 - (std::f64::consts::PI * k as f64 / n as f64).cos()))
            .collect();
        let t = |x: f64| 0.06 * x.sqrt() * (1.0 - x);
        let mut pts: Vec<(f64, f64)> = xs.iter().rev().map(|&x| (x, c.height(x) + t(x))).collect();
        pts.extend(xs.iter().skip(1).map(|&x| (x, c.height(x) - t(x))));
        let table = Camber::from_coordinates(&pts, "test").unwrap();
        // Thickness applied vertically keeps the mean line exact up to interpolation (~1e-4 c).
        for x in [0.1, 0.3, 0.5, 0.8] {
            assert!((table.height(x) - c.height(x)).abs() < 2e-4, "x = {x}");
        }
    }
}
