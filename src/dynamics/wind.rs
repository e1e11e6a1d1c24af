//! Wind fields seen by the simulation: the air's velocity in NED axes as a function of time and
//! position. Aerodynamic forces come from the air-relative velocity (body velocity minus wind).

/// A wind field. Discontinuous fields (steps, pulses) list their switch times in
/// [`WindField::breakpoints`] so the integrator steps exactly onto them.
pub trait WindField: Send + Sync + std::fmt::Debug {
    /// Wind velocity (north, east, down), m/s, at time `t` (s) and NED position (m).
    fn velocity_ned(&self, t: f64, position_ned: [f64; 3]) -> [f64; 3];

    /// Times at which the field jumps, s.
    fn breakpoints(&self) -> Vec<f64> {
        Vec::new()
    }
}

/// Still air.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Calm;

impl WindField for Calm {
    #[inline]
    fn velocity_ned(&self, _t: f64, _position_ned: [f64; 3]) -> [f64; 3] {
        [0.0; 3]
    }
}

/// A steady, uniform wind.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SteadyWind {
    /// Wind velocity (north, east, down), m/s.
    pub velocity: [f64; 3],
}

impl WindField for SteadyWind {
    #[inline]
    fn velocity_ned(&self, _t: f64, _position_ned: [f64; 3]) -> [f64; 3] {
        self.velocity
    }
}

/// Several wind fields added together.
#[derive(Debug, Default)]
pub struct CombinedWind {
    /// The parts.
    pub parts: Vec<Box<dyn WindField>>,
}

impl WindField for CombinedWind {
    fn velocity_ned(&self, t: f64, position_ned: [f64; 3]) -> [f64; 3] {
        let mut v = [0.0; 3];
        for part in &self.parts {
            let w = part.velocity_ned(t, position_ned);
            for i in 0..3 {
                v[i] += w[i];
            }
        }
        v
    }

    fn breakpoints(&self) -> Vec<f64> {
        self.parts.iter().flat_map(|p| p.breakpoints()).collect()
    }
}

/// Parses a `--wind` specification. Forms:
/// - `steady:NORTH,EAST,DOWN` — a steady wind, m/s, NED (the velocity of the air).
pub fn parse_wind(spec: &str) -> crate::Result<Box<dyn WindField>> {
    let (kind, rest) = spec.split_once(':').unwrap_or((spec, ""));
    match kind {
        "steady" => {
            let values: Vec<f64> = rest
                .split(',')
                .map(|s| s.trim().parse::<f64>())
                .collect::<std::result::Result<_, _>>()
                .map_err(|_| {
                    crate::Error::InvalidInput(format!(
                        "wind '{spec}': expected steady:NORTH,EAST,DOWN in m/s"
                    ))
                })?;
            match values.as_slice() {
                &[n, e, d] if n.is_finite() && e.is_finite() && d.is_finite() => {
                    Ok(Box::new(SteadyWind {
                        velocity: [n, e, d],
                    }))
                }
                _ => Err(crate::Error::InvalidInput(format!(
                    "wind '{spec}': expected three finite numbers NORTH,EAST,DOWN in m/s"
                ))),
            }
        }
        other => Err(crate::Error::InvalidInput(format!(
            "unknown wind kind '{other}' in '{spec}' (expected steady)"
        ))),
    }
}
