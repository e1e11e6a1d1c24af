//! Exact conversion factors from the book's English units to SI (NIST Special Publication 811,
//! *Guide for the Use of the International System of Units*, 2008, Appendix B: the foot and the
//! pound are defined exactly; the slug is 1 lbf·s²/ft).

/// 1 ft in m (exact).
pub const FOOT: f64 = 0.3048;
/// 1 lbf in N (exact: 0.45359237 kg × 9.80665 m/s²).
pub const POUND_FORCE: f64 = 4.448_221_615_260_5;
/// 1 slug in kg (1 lbf·s²/ft = 4.4482216152605 / 0.3048).
pub const SLUG: f64 = POUND_FORCE / FOOT;
/// 1 slug·ft² in kg·m².
pub const SLUG_FOOT2: f64 = SLUG * FOOT * FOOT;
/// 1 slug/ft³ in kg/m³.
pub const SLUG_PER_FOOT3: f64 = SLUG / (FOOT * FOOT * FOOT);
/// 1 lbf/ft² in Pa.
pub const POUND_PER_FOOT2: f64 = POUND_FORCE / (FOOT * FOOT);
/// 1 °R in K.
pub const RANKINE: f64 = 5.0 / 9.0;
