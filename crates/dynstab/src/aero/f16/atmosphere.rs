//! The atmosphere of Stevens & Lewis's F-16 program (its air-data routine ADC), which the book's
//! trim tables and check case are computed with.
//!
//! ADC is a fit, not the standard atmosphere: with h in ft,
//! tfac = 1 − 0.703·10⁻⁵ h, T = 519 tfac °R (390 °R from 35 000 ft up), ρ = 2.377·10⁻³ tfac^4.14
//! slug/ft³ (the exponent is kept above 35 000 ft too), a = √(1.4 · 1716.3 · T) ft/s and
//! p = 1715 ρ T lbf/ft². Its density differs from ISA by +0.005 % at sea level and +0.17 % at
//! 10 000 ft; the built-in `f16` uses it so that the book's tables are reproduced to the printed
//! digits. The formula is defined while tfac > 0, i.e. below 142 248 ft (43 357 m).

use super::units::{FOOT, POUND_PER_FOOT2, RANKINE, SLUG_PER_FOOT3};
use crate::atmosphere::{AirState, Atmosphere};
use crate::error::{Error, Result};

/// Sea-level density of ADC, slug/ft³.
const SEA_LEVEL_DENSITY_SLUG_FT3: f64 = 2.377e-3;
/// Temperature lapse factor of ADC, per ft.
const LAPSE_PER_FOOT: f64 = 0.703e-5;
/// Altitude from which ADC holds the temperature constant, ft.
const TROPOPAUSE_FT: f64 = 35_000.0;
/// Highest altitude where ADC is defined (tfac > 0), m.
pub const MAX_ALTITUDE: f64 = FOOT / LAPSE_PER_FOOT;

/// Ratio tfac = 1 − 0.703·10⁻⁵ h(ft).
fn temperature_factor(altitude_m: f64) -> f64 {
    1.0 - LAPSE_PER_FOOT * altitude_m / FOOT
}

/// Air properties of ADC at geometric altitude `altitude_m`, SI units. Errors where the fit is
/// undefined (at or above [`MAX_ALTITUDE`]) or for a non-finite altitude.
pub fn air_state(altitude_m: f64) -> Result<AirState> {
    if !altitude_m.is_finite() || altitude_m >= MAX_ALTITUDE {
        return Err(Error::Physics(format!(
            "altitude {altitude_m} m is outside the F-16 book atmosphere (below {MAX_ALTITUDE:.0} m)"
        )));
    }
    Ok(air_state_unchecked(altitude_m))
}

/// [`air_state`] without the range check (NaN above [`MAX_ALTITUDE`]); for hot paths whose
/// altitude has been checked.
pub fn air_state_unchecked(altitude_m: f64) -> AirState {
    let tfac = temperature_factor(altitude_m);
    let temperature_rankine = if altitude_m / FOOT >= TROPOPAUSE_FT {
        390.0
    } else {
        519.0 * tfac
    };
    let density_slug_ft3 = SEA_LEVEL_DENSITY_SLUG_FT3 * tfac.powf(4.14);
    AirState {
        temperature: temperature_rankine * RANKINE,
        pressure: 1715.0 * density_slug_ft3 * temperature_rankine * POUND_PER_FOOT2,
        density: density_slug_ft3 * SLUG_PER_FOOT3,
        speed_of_sound: (1.4 * 1716.3 * temperature_rankine).sqrt() * FOOT,
    }
}

/// ADC as an [`Atmosphere`] for the aircraft (`AtmosphereModel::Custom`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BookAtmosphere;

impl Atmosphere for BookAtmosphere {
    fn air_state(&self, h: f64) -> Result<AirState> {
        air_state(h)
    }

    fn air_state_unchecked(&self, h: f64) -> AirState {
        air_state_unchecked(h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sea_level_and_10000_ft_against_the_formula_and_isa() {
        let sl = air_state(0.0).unwrap();
        assert!((sl.density - 2.377e-3 * SLUG_PER_FOOT3).abs() < 1e-12);
        // Within 0.01 % of ISA's 1.225 kg/m³ and 340.294 m/s at sea level.
        assert!((sl.density / 1.225 - 1.0).abs() < 1e-4);
        assert!((sl.speed_of_sound / 340.294 - 1.0).abs() < 1e-3);
        let h = 10_000.0 * FOOT;
        let a = air_state(h).unwrap();
        let tfac: f64 = 1.0 - 0.0703;
        assert!((a.density / SLUG_PER_FOOT3 - 2.377e-3 * tfac.powf(4.14)).abs() < 1e-15);
        let isa = crate::atmosphere::isa(h).unwrap();
        assert!((a.density / isa.density - 1.0).abs() < 2.5e-3);
    }

    #[test]
    fn above_the_fit_is_an_error() {
        assert!(air_state(MAX_ALTITUDE).is_err());
        assert!(air_state(f64::NAN).is_err());
        assert!(air_state(40_000.0).is_ok());
    }
}
