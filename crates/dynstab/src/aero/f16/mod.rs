//! The nonlinear F-16 of Stevens, Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed.
//! (Wiley, 2016), Appendix A — the same model and check case as the 2nd edition (Stevens &
//! Lewis, 2003) — with data from Nguyen et al., *Simulator Study of Stall/Post-Stall
//! Characteristics of a Fighter Airplane with Relaxed Longitudinal Static Stability*, NASA
//! TP-1538 (1979).
//!
//! - [`tables`]: the book's aerodynamic tables and look-up functions (degrees, body axes).
//! - [`aero::F16Aero`]: those tables as an [`AeroModel`](crate::aero::AeroModel) in dynstab's
//!   conventions, moments about the reference point 0.35 c̄.
//! - [`atmosphere`]: the book's air-data fit (ADC), which its tables and check cases use.
//! - [`units`]: the exact English-to-SI factors used for every conversion below.
//!
//! The engine (power-level lag and thrust tables, the rotor's angular momentum) is a propulsion
//! model: [`crate::propulsion::f16_engine`].
//!
//! Geometry and mass are given here in the book's units and in SI. The weight is the book
//! program's 20 490.446 lbf with g = 32.17 ft/s² (mass 636.94 slug, the first edition's
//! 1/RM = 1/1.57·10⁻³); its text rounds it to 20 500 lb. See `docs/f16.md`.

pub mod aero;
pub mod atmosphere;
pub mod tables;
pub mod units;

pub use aero::F16Aero;

use units::{FOOT, POUND_FORCE, SLUG, SLUG_FOOT2};

/// Wing area S, ft².
pub const WING_AREA_FT2: f64 = 300.0;
/// Span b, ft.
pub const SPAN_FT: f64 = 30.0;
/// Mean aerodynamic chord c̄, ft.
pub const CHORD_FT: f64 = 11.32;
/// Aerodynamic reference point (the book's XCGR), fraction of c̄ from its leading edge.
pub const REFERENCE_XCG: f64 = 0.35;
/// Weight in the book's program, lbf (its text rounds it to 20 500 lb).
pub const WEIGHT_LBF: f64 = 20_490.446;
/// Gravity in the book's program (GD), ft/s².
pub const GRAVITY_FT_S2: f64 = 32.17;
/// Mass, slug: WEIGHT/GD = 636.94 (= 1/RM with the first edition's RM = 1.57·10⁻³).
pub const MASS_SLUG: f64 = WEIGHT_LBF / GRAVITY_FT_S2;
/// Roll inertia Jx, slug·ft².
pub const JX_SLUG_FT2: f64 = 9_496.0;
/// Pitch inertia Jy, slug·ft².
pub const JY_SLUG_FT2: f64 = 55_814.0;
/// Yaw inertia Jz, slug·ft².
pub const JZ_SLUG_FT2: f64 = 63_100.0;
/// Product of inertia Jxz = ∫xz dm, slug·ft² (dynstab's `Ixz` sign convention).
pub const JXZ_SLUG_FT2: f64 = 982.0;

/// Wing area, m².
pub const WING_AREA: f64 = WING_AREA_FT2 * FOOT * FOOT;
/// Span, m.
pub const SPAN: f64 = SPAN_FT * FOOT;
/// Mean aerodynamic chord, m.
pub const CHORD: f64 = CHORD_FT * FOOT;
/// Mass, kg.
pub const MASS: f64 = MASS_SLUG * SLUG;
/// Weight of the book's program, N.
pub const WEIGHT: f64 = WEIGHT_LBF * POUND_FORCE;
/// Gravity of the book's program, m/s² (32.17 ft/s²; standard gravity is 32.174 ft/s²).
pub const GRAVITY: f64 = GRAVITY_FT_S2 * FOOT;
/// Roll inertia, kg·m².
pub const IXX: f64 = JX_SLUG_FT2 * SLUG_FOOT2;
/// Pitch inertia, kg·m².
pub const IYY: f64 = JY_SLUG_FT2 * SLUG_FOOT2;
/// Yaw inertia, kg·m².
pub const IZZ: f64 = JZ_SLUG_FT2 * SLUG_FOOT2;
/// Product of inertia, kg·m².
pub const IXZ: f64 = JXZ_SLUG_FT2 * SLUG_FOOT2;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn si_values() {
        // 300 ft² = 27.870912 m², 30 ft = 9.144 m, 11.32 ft = 3.450336 m.
        assert!((WING_AREA - 27.870_912).abs() < 1e-12);
        assert!((SPAN - 9.144).abs() < 1e-12);
        assert!((CHORD - 3.450_336).abs() < 1e-12);
        // 1/1.57e-3 slug to the 8 digits of 20 490.446.
        assert!((MASS_SLUG * 1.57e-3 - 1.0).abs() < 1e-8);
        assert!((MASS - 9_295.479_64).abs() < 1e-5, "{MASS}");
        assert!((WEIGHT / GRAVITY - MASS).abs() < 1e-9);
        assert!((IXX - 12_874.847_24).abs() < 1e-5, "{IXX}");
    }
}
