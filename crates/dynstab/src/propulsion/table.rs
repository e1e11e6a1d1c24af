//! A thrust table: thrust vs throttle, altitude and Mach (multilinear), with an optional
//! first-order engine lag.
//!
//! With a time constant τ > 0 the engine has one state, the effective throttle δ_e, with
//! δ̇_e = (δ − δ_e)/τ, and thrust T(δ_e, h, M): a throttle step then moves δ_e as
//! 1 − e^{−t/τ} (and the thrust too where the table is linear in throttle). Without τ the
//! thrust follows the throttle instantly. Outside the table the edge value is held.

use super::{PropulsionModel, PropulsionOutput};
use crate::error::{Error, Result};
use crate::numerics::interp::Grid;

/// Thrust vs (throttle, altitude, Mach).
#[derive(Debug, Clone, PartialEq)]
pub struct ThrustTable {
    grid: Grid,
    has_altitude: bool,
    has_mach: bool,
    time_constant: Option<f64>,
}

impl ThrustTable {
    /// Builds a table. `thrust` is row-major over (throttle, altitude, Mach) for the axes given
    /// (an absent axis is left out); throttle fractions, altitudes m, thrust N, `time_constant`
    /// s (None or 0: no lag). Errors name `source` and the offending field.
    pub fn new(
        source: &str,
        throttle: Vec<f64>,
        altitude: Option<Vec<f64>>,
        mach: Option<Vec<f64>>,
        thrust: Vec<f64>,
        time_constant: Option<f64>,
    ) -> Result<ThrustTable> {
        if throttle.len() < 2 {
            return Err(Error::InvalidInput(format!(
                "{source}: propulsion.table.throttle needs at least two breakpoints"
            )));
        }
        let (has_altitude, has_mach) = (altitude.is_some(), mach.is_some());
        let mut axes = vec![throttle];
        axes.extend(altitude);
        axes.extend(mach);
        let grid = Grid::new(&format!("{source}: propulsion.table.thrust"), axes, thrust)?;
        let time_constant = match time_constant.filter(|&t| t != 0.0) {
            None => None,
            Some(t) if t.is_finite() && t > 0.0 => Some(t),
            Some(t) => {
                return Err(Error::InvalidInput(format!(
                    "{source}: propulsion.table.time_constant must be ≥ 0 s, got {t}"
                )));
            }
        };
        Ok(ThrustTable {
            grid,
            has_altitude,
            has_mach,
            time_constant,
        })
    }

    /// The engine lag time constant τ, s, if any.
    pub fn time_constant(&self) -> Option<f64> {
        self.time_constant
    }

    /// The grid (axes throttle, then altitude and Mach where given).
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// Whether the table has an altitude axis, and a Mach axis.
    pub fn axes_present(&self) -> (bool, bool) {
        (self.has_altitude, self.has_mach)
    }

    /// Tabulated thrust at (effective throttle, altitude, Mach), N.
    pub fn thrust(&self, throttle: f64, altitude: f64, mach: f64) -> f64 {
        let mut point = [throttle, 0.0, 0.0];
        let mut n = 1;
        if self.has_altitude {
            point[n] = altitude;
            n += 1;
        }
        if self.has_mach {
            point[n] = mach;
            n += 1;
        }
        self.grid.interpolate(&point[..n]).value
    }
}

impl PropulsionModel for ThrustTable {
    fn state_count(&self) -> usize {
        usize::from(self.time_constant.is_some())
    }

    fn output(&self, throttle: f64, engine: &[f64], altitude: f64, mach: f64) -> PropulsionOutput {
        let effective = match (self.time_constant, engine.first()) {
            (Some(_), Some(&e)) => e,
            _ => throttle,
        };
        PropulsionOutput {
            thrust: self.thrust(effective, altitude, mach),
            angular_momentum: [0.0; 3],
        }
    }

    fn state_rates(&self, throttle: f64, engine: &[f64], rates: &mut [f64]) {
        if let (Some(tau), Some(&e), Some(rate)) =
            (self.time_constant, engine.first(), rates.first_mut())
        {
            *rate = (throttle - e) / tau;
        }
    }

    fn steady_state(&self, throttle: f64, engine: &mut [f64]) {
        if let (Some(_), Some(e)) = (self.time_constant, engine.first_mut()) {
            *e = throttle;
        }
    }

    fn throttle_range(&self) -> (f64, f64) {
        let axis = self.grid.axis(0);
        (axis[0], axis[axis.len() - 1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_interpolates_and_the_lag_relaxes_to_the_throttle() {
        let t = ThrustTable::new(
            "t",
            vec![0.0, 1.0],
            Some(vec![0.0, 1000.0]),
            None,
            vec![0.0, 0.0, 1000.0, 800.0],
            Some(2.0),
        )
        .unwrap();
        assert_eq!(t.state_count(), 1);
        assert!((t.thrust(0.5, 500.0, 0.3) - 450.0).abs() < 1e-12);
        let mut e = [0.0];
        t.steady_state(0.4, &mut e);
        assert_eq!(e[0], 0.4);
        let mut r = [0.0];
        t.state_rates(1.0, &e, &mut r);
        assert!((r[0] - 0.3).abs() < 1e-15);
        assert!((t.output(1.0, &e, 0.0, 0.0).thrust - 400.0).abs() < 1e-12);
        assert_eq!(t.throttle_range(), (0.0, 1.0));
        let bad = ThrustTable::new("f.toml", vec![0.0, 1.0], None, None, vec![1.0], None);
        assert!(
            bad.unwrap_err()
                .to_string()
                .contains("f.toml: propulsion.table.thrust")
        );
    }
}
