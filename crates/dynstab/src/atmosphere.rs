//! U.S. Standard Atmosphere 1976 (identical to ISA up to 32 km), from −5 km to 86 km
//! geometric altitude.
//!
//! The atmosphere is a stack of layers with a constant temperature lapse rate in geopotential
//! altitude H = r0·h/(r0 + h). In each layer the hydrostatic equation integrates to
//! p = pb (Tb/T)^(g0 M0/(R* L)) for L ≠ 0 and p = pb exp(−g0 M0 (H − Hb)/(R* Tb)) for L = 0
//! (NOAA/NASA/USAF, *U.S. Standard Atmosphere, 1976*, eqs. 33a/33b).

use crate::error::{Error, Result};

/// Standard gravity g0, m/s².
pub const G0: f64 = 9.80665;
/// Specific gas constant of dry air R = R*/M0, J/(kg·K).
pub const R_AIR: f64 = 287.052_87;
/// Ratio of specific heats γ.
pub const GAMMA: f64 = 1.4;
/// Effective Earth radius for the geopotential conversion, m.
const EARTH_RADIUS: f64 = 6_356_766.0;

/// Layer bases: geopotential altitude (m) and lapse rate (K/m) valid above that base.
const LAYERS: [(f64, f64); 8] = [
    (-5_000.0, -0.0065),
    (11_000.0, 0.0),
    (20_000.0, 0.001),
    (32_000.0, 0.0028),
    (47_000.0, 0.0),
    (51_000.0, -0.0028),
    (71_000.0, -0.002),
    (84_852.0, 0.0),
];

/// Air properties at one altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirState {
    /// Temperature, K.
    pub temperature: f64,
    /// Static pressure, Pa.
    pub pressure: f64,
    /// Density, kg/m³.
    pub density: f64,
    /// Speed of sound, m/s.
    pub speed_of_sound: f64,
}

/// Lowest geometric altitude the model covers, m.
pub const MIN_ALTITUDE: f64 = -5_000.0;
/// Highest geometric altitude the model covers, m (86 km geometric, 84.852 km geopotential).
pub const MAX_ALTITUDE: f64 = 86_000.0;

/// ISA properties at geometric altitude `h` (m). Errors outside [−5 km, 86 km].
pub fn isa(h: f64) -> Result<AirState> {
    if !(MIN_ALTITUDE..=MAX_ALTITUDE).contains(&h) {
        return Err(Error::Physics(format!(
            "altitude {h} m is outside the standard atmosphere's range ({MIN_ALTITUDE} to {MAX_ALTITUDE} m)"
        )));
    }
    Ok(isa_unchecked(h))
}

/// ISA properties without the range check; used on the simulation's hot path after the range
/// has been checked by the caller. Outside the range the lowest/highest layer is extrapolated.
pub fn isa_unchecked(h: f64) -> AirState {
    let geopotential = EARTH_RADIUS * h / (EARTH_RADIUS + h);
    // Sea-level base values, then walk up the layers accumulating base T and p.
    let mut base_t = 288.15 + 0.0065 * 5_000.0; // T at −5 km geopotential
    let mut base_p = pressure_in_layer(101_325.0, 288.15, -0.0065, 0.0, LAYERS[0].0);
    let mut index = 0;
    while index + 1 < LAYERS.len() && geopotential > LAYERS[index + 1].0 {
        let (hb, lapse) = LAYERS[index];
        let top = LAYERS[index + 1].0;
        base_p = pressure_in_layer(base_p, base_t, lapse, hb, top);
        base_t += lapse * (top - hb);
        index += 1;
    }
    let (hb, lapse) = LAYERS[index];
    let temperature = base_t + lapse * (geopotential - hb);
    let pressure = pressure_in_layer(base_p, base_t, lapse, hb, geopotential);
    AirState {
        temperature,
        pressure,
        density: pressure / (R_AIR * temperature),
        speed_of_sound: (GAMMA * R_AIR * temperature).sqrt(),
    }
}

/// Speed of sound at geometric altitude `h` (m/s), without the range check. Cheaper than
/// [`isa_unchecked`]: temperature needs no pressure integration.
pub fn speed_of_sound_unchecked(h: f64) -> f64 {
    let geopotential = EARTH_RADIUS * h / (EARTH_RADIUS + h);
    let mut base_t = 288.15 + 0.0065 * 5_000.0;
    let mut index = 0;
    while index + 1 < LAYERS.len() && geopotential > LAYERS[index + 1].0 {
        base_t += LAYERS[index].1 * (LAYERS[index + 1].0 - LAYERS[index].0);
        index += 1;
    }
    let temperature = base_t + LAYERS[index].1 * (geopotential - LAYERS[index].0);
    (GAMMA * R_AIR * temperature).sqrt()
}

/// Pressure at geopotential altitude `h` in a layer with base (hb, pb, tb) and lapse rate.
fn pressure_in_layer(pb: f64, tb: f64, lapse: f64, hb: f64, h: f64) -> f64 {
    if lapse == 0.0 {
        pb * (-G0 * (h - hb) / (R_AIR * tb)).exp()
    } else {
        let t = tb + lapse * (h - hb);
        pb * (tb / t).powf(G0 / (R_AIR * lapse))
    }
}

/// An atmosphere other than ISA that an aircraft can fly in (e.g. the fit of a textbook's
/// program, so that its printed numbers are reproduced).
pub trait Atmosphere: std::fmt::Debug + Send + Sync {
    /// Air properties at geometric altitude `h` (m); an error where the model is undefined.
    fn air_state(&self, h: f64) -> Result<AirState>;
    /// [`Atmosphere::air_state`] without the range check, for hot paths whose altitude has
    /// been checked (may return NaN outside the model's range, never panics).
    fn air_state_unchecked(&self, h: f64) -> AirState;
}

/// The atmosphere an aircraft flies in. A constant density given by the aircraft's flight
/// condition (`FlightCondition::density`) overrides the density of either model; the speed of
/// sound always comes from the model.
#[derive(Debug, Clone, Default)]
pub enum AtmosphereModel {
    /// The standard atmosphere ([`isa`]).
    #[default]
    Isa,
    /// Another model.
    Custom(std::sync::Arc<dyn Atmosphere>),
}

impl PartialEq for AtmosphereModel {
    /// ISA equals ISA; custom models compare by identity.
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (AtmosphereModel::Isa, AtmosphereModel::Isa) => true,
            (AtmosphereModel::Custom(a), AtmosphereModel::Custom(b)) => {
                std::sync::Arc::ptr_eq(a, b)
            }
            _ => false,
        }
    }
}

impl AtmosphereModel {
    /// Air properties at geometric altitude `h` (m); errors outside the model's range.
    pub fn air_state(&self, h: f64) -> Result<AirState> {
        match self {
            AtmosphereModel::Isa => isa(h),
            AtmosphereModel::Custom(m) => m.air_state(h),
        }
    }

    /// Density at `h` without the range check, kg/m³.
    #[inline]
    pub fn density_unchecked(&self, h: f64) -> f64 {
        match self {
            AtmosphereModel::Isa => isa_unchecked(h).density,
            AtmosphereModel::Custom(m) => m.air_state_unchecked(h).density,
        }
    }

    /// Speed of sound at `h` without the range check, m/s.
    #[inline]
    pub fn speed_of_sound_unchecked(&self, h: f64) -> f64 {
        match self {
            AtmosphereModel::Isa => speed_of_sound_unchecked(h),
            AtmosphereModel::Custom(m) => m.air_state_unchecked(h).speed_of_sound,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// U.S. Standard Atmosphere 1976, Table I (geometric altitude): h [m], T [K], p [Pa], ρ [kg/m³].
    const TABLE: [(f64, f64, f64, f64); 8] = [
        (0.0, 288.150, 101_325.0, 1.2250),
        (1_000.0, 281.651, 89_874.6, 1.1117),
        (5_000.0, 255.676, 54_048.3, 0.736_43),
        (10_000.0, 223.252, 26_499.9, 0.413_51),
        (15_000.0, 216.650, 12_111.8, 0.194_76),
        (20_000.0, 216.650, 5_529.3, 0.088_910),
        (30_000.0, 226.509, 1_197.03, 0.018_410),
        (-2_000.0, 301.154, 127_783.0, 1.4782),
    ];

    #[test]
    fn matches_the_1976_table() {
        for (h, t, p, rho) in TABLE {
            let a = isa(h).unwrap();
            // Table values are given to 5–6 significant figures.
            assert!(
                (a.temperature - t).abs() < 2e-3,
                "T at {h}: {}",
                a.temperature
            );
            assert!(
                (a.pressure - p).abs() / p < 5e-5,
                "p at {h}: {}",
                a.pressure
            );
            assert!(
                (a.density - rho).abs() / rho < 5e-5,
                "rho at {h}: {}",
                a.density
            );
        }
        // Sea-level speed of sound 340.294 m/s.
        assert!((isa(0.0).unwrap().speed_of_sound - 340.294).abs() < 1e-3);
        for h in [0.0, 9_000.0, 25_000.0, 60_000.0] {
            let a = speed_of_sound_unchecked(h);
            assert!((a - isa(h).unwrap().speed_of_sound).abs() < 1e-9);
        }
    }

    #[test]
    fn pressure_is_continuous_across_layer_boundaries() {
        for (hb, _) in LAYERS.iter().skip(1).take(6) {
            // Convert geopotential base to geometric altitude.
            let h = EARTH_RADIUS * hb / (EARTH_RADIUS - hb);
            let below = isa(h - 1e-3).unwrap();
            let above = isa(h + 1e-3).unwrap();
            assert!((below.pressure - above.pressure).abs() / below.pressure < 1e-6);
            assert!((below.temperature - above.temperature).abs() < 1e-4);
        }
    }

    #[test]
    fn out_of_range_is_an_error() {
        assert!(isa(90_000.0).is_err());
        assert!(isa(-6_000.0).is_err());
        assert!(isa(f64::NAN).is_err());
    }
}
