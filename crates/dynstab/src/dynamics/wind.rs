//! Wind fields seen by the simulation: the air's velocity in NED axes as a function of time and
//! position. Aerodynamic forces come from the air-relative velocity (body velocity minus wind).
//!
//! Sign convention: a wind field gives the velocity *of the air*. A positive east component
//! moves the air toward the right wing of an aircraft heading north (ψ = 0), so the
//! air-relative side velocity v − v_wind is negative and β < 0: positive β is wind *from* the
//! right, i.e. a negative east wind. The lateral disturbances below (crosswind steps and pulses,
//! sinusoidal, 1 − cos and Dryden gusts) all act along east. See `docs/disturbances.md`.
//!
//! The text form of these fields (`steady:0,5,0`, `dryden:1.5,530,150`, …: `--wind` and a
//! scenario file's `wind`) is read by `io::wind_spec`.

use super::turbulence::DrydenLateral;

/// A wind field. Discontinuous fields (steps, pulses) list their switch times in
/// [`WindField::breakpoints`] so the integrator steps exactly onto them.
pub trait WindField: Send + Sync + std::fmt::Debug {
    /// Wind velocity (north, east, down), m/s, at time `t` (s) and NED position (m).
    fn velocity_ned(&self, t: f64, position_ned: [f64; 3]) -> [f64; 3];

    /// Times at which the field jumps, s.
    fn breakpoints(&self) -> Vec<f64> {
        Vec::new()
    }

    /// Samples the field generates and keeps over a run of `duration_s` (generated turbulence;
    /// 0 for analytic fields), for the run's memory estimate (`limits::Estimate`).
    fn stored_samples(&self, _duration_s: f64) -> f64 {
        0.0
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

    fn stored_samples(&self, duration_s: f64) -> f64 {
        self.parts
            .iter()
            .map(|p| p.stored_samples(duration_s))
            .sum()
    }
}

/// A crosswind (east wind) that switches on at `start` and stays.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrosswindStep {
    /// East wind speed after the step, m/s.
    pub speed: f64,
    /// Switch-on time, s.
    pub start: f64,
}

impl WindField for CrosswindStep {
    fn velocity_ned(&self, t: f64, _position_ned: [f64; 3]) -> [f64; 3] {
        [0.0, if t >= self.start { self.speed } else { 0.0 }, 0.0]
    }
    fn breakpoints(&self) -> Vec<f64> {
        vec![self.start]
    }
}

/// A rectangular crosswind pulse on [start, start + duration).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrosswindPulse {
    /// East wind speed during the pulse, m/s.
    pub speed: f64,
    /// Start time, s.
    pub start: f64,
    /// Duration, s.
    pub duration: f64,
}

impl WindField for CrosswindPulse {
    fn velocity_ned(&self, t: f64, _position_ned: [f64; 3]) -> [f64; 3] {
        let on = t >= self.start && t < self.start + self.duration;
        [0.0, if on { self.speed } else { 0.0 }, 0.0]
    }
    fn breakpoints(&self) -> Vec<f64> {
        vec![self.start, self.start + self.duration]
    }
}

/// A sinusoidal lateral gust v = A sin(2π f (t − start)) from `start`, for `cycles` whole
/// cycles (or indefinitely).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineGust {
    /// Amplitude, m/s (east).
    pub amplitude: f64,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Start time, s.
    pub start: f64,
    /// Number of cycles; `None` = no end.
    pub cycles: Option<f64>,
}

impl WindField for SineGust {
    fn velocity_ned(&self, t: f64, _position_ned: [f64; 3]) -> [f64; 3] {
        let tau = t - self.start;
        let end = self.cycles.map_or(f64::INFINITY, |c| c / self.frequency_hz);
        let v = if tau >= 0.0 && tau < end {
            self.amplitude * (2.0 * std::f64::consts::PI * self.frequency_hz * tau).sin()
        } else {
            0.0
        };
        [0.0, v, 0.0]
    }
    fn breakpoints(&self) -> Vec<f64> {
        match self.cycles {
            Some(c) => vec![self.start, self.start + c / self.frequency_hz],
            None => vec![self.start],
        }
    }
}

/// The discrete "1 − cos" lateral gust (MIL-F-8785C 3.7.5):
/// v = (A/2)(1 − cos(2π (t − start)/T)) for start ≤ t ≤ start + T, zero elsewhere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneMinusCosine {
    /// Peak gust speed A, m/s (east).
    pub amplitude: f64,
    /// Gust duration T (gust length over airspeed), s.
    pub duration: f64,
    /// Start time, s.
    pub start: f64,
}

impl WindField for OneMinusCosine {
    fn velocity_ned(&self, t: f64, _position_ned: [f64; 3]) -> [f64; 3] {
        let tau = t - self.start;
        let v = if (0.0..=self.duration).contains(&tau) {
            0.5 * self.amplitude * (1.0 - (2.0 * std::f64::consts::PI * tau / self.duration).cos())
        } else {
            0.0
        };
        [0.0, v, 0.0]
    }
}

impl WindField for DrydenLateral {
    fn velocity_ned(&self, t: f64, _position_ned: [f64; 3]) -> [f64; 3] {
        [0.0, self.sample(t), 0.0]
    }

    /// One sample per `dt` up to the end, kept for the whole run (`DrydenLateral::sample`).
    fn stored_samples(&self, duration_s: f64) -> f64 {
        duration_s / self.dt + 2.0
    }
}
