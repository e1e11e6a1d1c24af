//! The F-16 engine of Stevens & Lewis's program (routines TGEAR, PDOT, RTAU, THRUST): a power
//! level with a first-order lag whose time constant depends on the size of the change, and
//! thrust interpolated in altitude and Mach between idle, military and maximum-afterburner
//! tables. Data from Nguyen et al., NASA TP-1538 (1979), as tabulated in Stevens, Lewis &
//! Johnson, *Aircraft Control and Simulation*, 3rd ed. (2016), Appendix A.
//!
//! The engine state is the power level POW in percent (0 idle, 50 military, 100 maximum
//! afterburner). Throttle is 0…1, with 0.77 at military power. The rotor's angular momentum,
//! 160 slug·ft²/s along body x, is constant.
//!
//! Out-of-table behaviour: thrust continues the end segments linearly beyond 0…50 000 ft and
//! Mach 0…1, as the book's index arithmetic does; TGEAR, PDOT and RTAU are closed forms.
//!
//! The airframe of the same model — its aerodynamic tables, air-data fit, geometry, mass and
//! unit factors — is [`crate::aero::f16`] (`docs/f16.md`).

use super::{PropulsionModel, PropulsionOutput};
use crate::aero::f16::units::{FOOT, POUND_FORCE, SLUG_FOOT2};

/// Engine angular momentum along body x, slug·ft²/s (the book's HX).
pub const ANGULAR_MOMENTUM_SLUG_FT2_S: f64 = 160.0;

/// Idle thrust, lbf: rows Mach 0, 0.2, …, 1.0; columns altitude 0, 10 000, …, 50 000 ft.
/// Mach 0.6 at 10 000 ft is −710 and Mach 0 at 20 000 ft is 880 (see `docs/f16.md`).
const IDLE: [[f64; 6]; 6] = [
    [1060.0, 670.0, 880.0, 1140.0, 1500.0, 1860.0],
    [635.0, 425.0, 690.0, 1010.0, 1330.0, 1700.0],
    [60.0, 25.0, 345.0, 755.0, 1130.0, 1525.0],
    [-1020.0, -710.0, -300.0, 350.0, 910.0, 1360.0],
    [-2700.0, -1900.0, -1300.0, -247.0, 600.0, 1100.0],
    [-3600.0, -1400.0, -595.0, -342.0, -200.0, 700.0],
];

/// Military thrust, lbf: rows Mach 0…1.0; columns altitude 0…50 000 ft.
const MILITARY: [[f64; 6]; 6] = [
    [12680.0, 9150.0, 6200.0, 3950.0, 2450.0, 1400.0],
    [12680.0, 9150.0, 6313.0, 4040.0, 2470.0, 1400.0],
    [12610.0, 9312.0, 6610.0, 4290.0, 2600.0, 1560.0],
    [12640.0, 9839.0, 7090.0, 4660.0, 2840.0, 1660.0],
    [12390.0, 10176.0, 7750.0, 5320.0, 3250.0, 1930.0],
    [11680.0, 9848.0, 8050.0, 6100.0, 3800.0, 2310.0],
];

/// Maximum-afterburner thrust, lbf: rows Mach 0…1.0; columns altitude 0…50 000 ft.
const MAXIMUM: [[f64; 6]; 6] = [
    [20000.0, 15000.0, 10800.0, 7000.0, 4000.0, 2500.0],
    [21420.0, 15700.0, 11225.0, 7323.0, 4435.0, 2600.0],
    [22700.0, 16860.0, 12250.0, 8154.0, 5000.0, 2835.0],
    [24240.0, 18910.0, 13760.0, 9285.0, 5700.0, 3215.0],
    [26070.0, 21075.0, 15975.0, 11115.0, 6860.0, 3950.0],
    [28886.0, 23319.0, 18300.0, 13484.0, 8642.0, 5057.0],
];

/// Segment index (0…4) and fraction along it of a six-breakpoint axis in units of its spacing;
/// the fraction leaves 0…1 outside the table (linear extrapolation).
fn locate6(scaled: f64) -> (usize, f64) {
    let i = if scaled.is_nan() {
        0.0
    } else {
        scaled.floor().clamp(0.0, 4.0)
    };
    (i as usize, scaled - i)
}

/// Bilinear interpolation of a thrust table in altitude (ft) and Mach.
fn thrust_table(table: &[[f64; 6]; 6], altitude_ft: f64, mach: f64) -> f64 {
    // 5·Mach as the book writes it (0.6/0.2 would fall just short of the breakpoint 3).
    let (i, dh) = locate6(altitude_ft / 10_000.0);
    let (m, dm) = locate6(5.0 * mach);
    // (1 − t)·a + t·b returns the table entry exactly at t = 0 and t = 1.
    let lerp = |a: f64, b: f64, t: f64| (1.0 - t) * a + t * b;
    let at_mach = |row: &[f64; 6]| lerp(row[i], row[i + 1], dh);
    lerp(at_mach(&table[m]), at_mach(&table[m + 1]), dm)
}

/// The Stevens & Lewis F-16 engine (F100-class afterburning turbofan model of NASA TP-1538).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct F16Engine;

impl F16Engine {
    /// Commanded power level, percent, for throttle 0…1 (book routine TGEAR): 64.94·thtl up
    /// to 0.77 (military, 50 %), then 217.38·thtl − 117.38 (100 % at full throttle).
    pub fn commanded_power(throttle: f64) -> f64 {
        if throttle <= 0.77 {
            64.94 * throttle
        } else {
            217.38 * throttle - 117.38
        }
    }

    /// Reciprocal time constant of the power lag, 1/s, for a power change `dp` percent
    /// (book routine RTAU): 1 up to 25 %, 0.1 from 50 %, linear in between.
    pub fn reciprocal_time_constant(dp: f64) -> f64 {
        if dp <= 25.0 {
            1.0
        } else if dp >= 50.0 {
            0.1
        } else {
            1.9 - 0.036 * dp
        }
    }

    /// Rate of the power level, percent/s, at power `power` and command `commanded` (book
    /// routine PDOT). Crossing military power from below aims at 60 % with the RTAU lag;
    /// in afterburner the lag is 5/s; from afterburner down it aims at 40 % at 5/s.
    pub fn power_rate(power: f64, commanded: f64) -> f64 {
        let (target, rate) = match (commanded >= 50.0, power >= 50.0) {
            (true, true) => (commanded, 5.0),
            (true, false) => (60.0, Self::reciprocal_time_constant(60.0 - power)),
            (false, true) => (40.0, 5.0),
            (false, false) => (commanded, Self::reciprocal_time_constant(commanded - power)),
        };
        rate * (target - power)
    }

    /// Thrust, lbf, at power level `power` percent, altitude `altitude_ft` and Mach (book
    /// routine THRUST): idle-to-military below 50 %, military-to-maximum above.
    pub fn thrust_lbf(power: f64, altitude_ft: f64, mach: f64) -> f64 {
        let military = thrust_table(&MILITARY, altitude_ft, mach);
        if power < 50.0 {
            let idle = thrust_table(&IDLE, altitude_ft, mach);
            idle + (military - idle) * power * 0.02
        } else {
            let maximum = thrust_table(&MAXIMUM, altitude_ft, mach);
            military + (maximum - military) * (power - 50.0) * 0.02
        }
    }

    /// Thrust along body x, N, at power level `power` percent, altitude `altitude_m` and Mach.
    pub fn thrust(power: f64, altitude_m: f64, mach: f64) -> f64 {
        Self::thrust_lbf(power, altitude_m / FOOT, mach) * POUND_FORCE
    }

    /// The rotor's angular momentum in body axes, kg·m²/s: 160 slug·ft²/s along +x.
    pub fn angular_momentum() -> [f64; 3] {
        [ANGULAR_MOMENTUM_SLUG_FT2_S * SLUG_FOOT2, 0.0, 0.0]
    }

    /// Number of engine states: one, the power level (percent).
    pub const STATE_COUNT: usize = 1;

    /// The power level stored in `engine` (percent); the commanded level for `throttle` if the
    /// slice is empty.
    fn power_of(throttle: f64, engine: &[f64]) -> f64 {
        engine
            .first()
            .copied()
            .unwrap_or_else(|| Self::commanded_power(throttle))
    }

    /// Thrust (N, body x) and angular momentum (kg·m²/s, body axes) for engine state `engine`
    /// = [power level %] at altitude `altitude_m` and Mach `mach`; `throttle` is used only if
    /// `engine` is empty (then the steady power level for it).
    pub fn output(throttle: f64, engine: &[f64], altitude_m: f64, mach: f64) -> (f64, [f64; 3]) {
        let power = Self::power_of(throttle, engine);
        (
            Self::thrust(power, altitude_m, mach),
            Self::angular_momentum(),
        )
    }

    /// Writes d(power level)/dt, percent/s, into `rates[0]` for throttle `throttle` (0…1).
    pub fn state_rates(throttle: f64, engine: &[f64], rates: &mut [f64]) {
        if let Some(rate) = rates.first_mut() {
            let power = Self::power_of(throttle, engine);
            *rate = Self::power_rate(power, Self::commanded_power(throttle));
        }
    }

    /// Sets the power level in `engine[0]` to its steady value for `throttle` (TGEAR).
    pub fn steady_state(throttle: f64, engine: &mut [f64]) {
        if let Some(power) = engine.first_mut() {
            *power = Self::commanded_power(throttle);
        }
    }

    /// Throttle range (0 idle, 1 maximum afterburner).
    pub fn throttle_range() -> (f64, f64) {
        (0.0, 1.0)
    }
}

impl PropulsionModel for F16Engine {
    fn state_count(&self) -> usize {
        Self::STATE_COUNT
    }

    fn output(&self, throttle: f64, engine: &[f64], altitude: f64, mach: f64) -> PropulsionOutput {
        let (thrust, angular_momentum) = Self::output(throttle, engine, altitude, mach);
        PropulsionOutput {
            thrust,
            angular_momentum,
        }
    }

    fn state_rates(&self, throttle: f64, engine: &[f64], rates: &mut [f64]) {
        Self::state_rates(throttle, engine, rates);
    }

    fn steady_state(&self, throttle: f64, engine: &mut [f64]) {
        Self::steady_state(throttle, engine);
    }

    fn throttle_range(&self) -> (f64, f64) {
        Self::throttle_range()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gearing_is_continuous_at_military_power() {
        let below = F16Engine::commanded_power(0.77);
        let above: f64 = 217.38 * 0.77 - 117.38;
        assert!((below - 50.0).abs() < 0.01 && (above - 50.0).abs() < 0.01);
        assert!((F16Engine::commanded_power(1.0) - 100.0).abs() < 1e-12);
    }

    #[test]
    fn steady_state_has_zero_rate() {
        for throttle in [0.0, 0.3, 0.77, 0.9, 1.0] {
            let mut engine = [0.0];
            F16Engine::steady_state(throttle, &mut engine);
            let mut rate = [1.0];
            F16Engine::state_rates(throttle, &engine, &mut rate);
            assert!(rate[0].abs() < 1e-12, "throttle {throttle}: {}", rate[0]);
        }
    }

    #[test]
    fn thrust_reproduces_the_tables_at_breakpoints() {
        assert_eq!(F16Engine::thrust_lbf(0.0, 10_000.0, 0.6), -710.0);
        assert_eq!(F16Engine::thrust_lbf(50.0, 30_000.0, 0.8), 5320.0);
        assert_eq!(F16Engine::thrust_lbf(100.0, 50_000.0, 1.0), 5057.0);
        // Halfway from military to maximum power at sea level, Mach 0.
        assert!((F16Engine::thrust_lbf(75.0, 0.0, 0.0) - 16340.0).abs() < 1e-9);
        assert!(F16Engine::thrust(50.0, f64::NAN, 0.5).is_nan());
    }

    #[test]
    fn trait_adapter_matches_the_book_functions() {
        let engine: &dyn PropulsionModel = &F16Engine;
        assert_eq!(engine.state_count(), 1);
        let out = engine.output(0.9, &[90.0], 3048.0, 0.46);
        assert_eq!(out.thrust, F16Engine::thrust(90.0, 3048.0, 0.46));
        assert_eq!(out.angular_momentum, F16Engine::angular_momentum());
        let mut rate = [0.0];
        engine.state_rates(0.9, &[90.0], &mut rate);
        // Table 3.5-2's POW rate: 5·(TGEAR(0.9) − 90) = −58.69 %/s.
        assert!((rate[0] + 58.69).abs() < 1e-12);
    }

    #[test]
    fn angular_momentum_in_si() {
        let h = F16Engine::angular_momentum();
        assert!((h[0] - 216.930_871_7).abs() < 1e-6, "{}", h[0]);
    }
}
