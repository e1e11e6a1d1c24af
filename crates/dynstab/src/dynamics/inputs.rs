//! Control inputs: step, pulse, doublet, 3-2-1-1 and multisine shapes on elevator, aileron,
//! rudder and throttle, and tabulated time series.
//!
//! Piecewise-constant shapes switch exactly at their times: the simulation splits its steps at
//! every [`ControlSchedule::breakpoints`] time and evaluates piecewise-constant signals at the
//! middle of each sub-interval, so a switch is never smeared across Runge–Kutta stages.
//! Continuous signals (multisine, tabulated) are evaluated at each stage's time.

use crate::aero::Controls;
use crate::error::{Error, Result};

/// Which control a signal drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// Elevator δe, rad.
    Elevator,
    /// Aileron δa, rad.
    Aileron,
    /// Rudder δr, rad.
    Rudder,
    /// Thrust change, N.
    Throttle,
}

impl Channel {
    /// Parses `elevator`, `aileron`, `rudder`, `throttle` (any case).
    pub fn parse(name: &str) -> Result<Channel> {
        match name.to_ascii_lowercase().as_str() {
            "elevator" => Ok(Channel::Elevator),
            "aileron" => Ok(Channel::Aileron),
            "rudder" => Ok(Channel::Rudder),
            "throttle" => Ok(Channel::Throttle),
            other => Err(Error::InvalidInput(format!(
                "unknown surface '{other}' (expected elevator, aileron, rudder or throttle)"
            ))),
        }
    }

    /// The channel's name as used in files.
    pub fn name(self) -> &'static str {
        match self {
            Channel::Elevator => "elevator",
            Channel::Aileron => "aileron",
            Channel::Rudder => "rudder",
            Channel::Throttle => "throttle",
        }
    }
}

/// Shape of a signal; all shapes start at `start` and are zero before it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// +A from the start on.
    Step,
    /// +A for one unit, then 0.
    Pulse,
    /// +A for one unit, −A for one unit, then 0.
    Doublet,
    /// +A for 3 units, −A for 2, +A for 1, −A for 1, then 0 (7 units in all).
    ThreeTwoOneOne,
    /// Sum of `harmonics` sines at k/unit Hz (k = 1..N), each of amplitude A/N with Schroeder
    /// phases φk = −πk(k−1)/N for a low peak factor, over one fundamental period `unit`.
    Multisine {
        /// Number of harmonics N.
        harmonics: usize,
    },
}

impl Shape {
    /// Parses `step`, `pulse`, `doublet`, `3211` (or `3-2-1-1`), `multisine`.
    pub fn parse(name: &str) -> Result<Shape> {
        match name.to_ascii_lowercase().as_str() {
            "step" => Ok(Shape::Step),
            "pulse" => Ok(Shape::Pulse),
            "doublet" => Ok(Shape::Doublet),
            "3211" | "3-2-1-1" => Ok(Shape::ThreeTwoOneOne),
            "multisine" => Ok(Shape::Multisine { harmonics: 5 }),
            other => Err(Error::InvalidInput(format!(
                "unknown input shape '{other}' (expected step, pulse, doublet, 3211 or multisine)"
            ))),
        }
    }
}

/// One shaped input on one channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputSignal {
    /// The control it drives.
    pub channel: Channel,
    /// The shape.
    pub shape: Shape,
    /// Amplitude: rad for surfaces, N for throttle.
    pub amplitude: f64,
    /// Time unit of the shape, s.
    pub unit: f64,
    /// Start time, s.
    pub start: f64,
}

impl InputSignal {
    /// Parses the short form `SURFACE:SHAPE:AMPLITUDE[:UNIT_S[:START_S]]`, amplitude in degrees
    /// for surfaces and newtons for throttle; unit defaults to 1 s, start to 0 s.
    pub fn parse_short(text: &str) -> Result<InputSignal> {
        let parts: Vec<&str> = text.split(':').collect();
        if !(3..=5).contains(&parts.len()) {
            return Err(Error::InvalidInput(format!(
                "input '{text}': expected SURFACE:SHAPE:AMPLITUDE_DEG[:UNIT_S[:START_S]]"
            )));
        }
        let channel = Channel::parse(parts[0])
            .map_err(|e| Error::InvalidInput(format!("input '{text}': {}", strip(&e))))?;
        let shape = Shape::parse(parts[1])
            .map_err(|e| Error::InvalidInput(format!("input '{text}': {}", strip(&e))))?;
        let number = |i: usize, what: &str| -> Result<f64> {
            let v: f64 = parts[i].trim().parse().map_err(|_| {
                Error::InvalidInput(format!(
                    "input '{text}': {what} '{}' is not a number",
                    parts[i]
                ))
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(Error::InvalidInput(format!(
                    "input '{text}': {what} must be finite"
                )))
            }
        };
        let amplitude = number(2, "amplitude")?;
        let unit = if parts.len() > 3 {
            number(3, "unit")?
        } else {
            1.0
        };
        let start = if parts.len() > 4 {
            number(4, "start")?
        } else {
            0.0
        };
        InputSignal::new(channel, shape, amplitude, unit, start)
    }

    /// A signal from user units (degrees for surfaces, N for throttle), validated.
    pub fn new(
        channel: Channel,
        shape: Shape,
        amplitude: f64,
        unit: f64,
        start: f64,
    ) -> Result<Self> {
        if !(unit.is_finite() && unit > 0.0) {
            return Err(Error::InvalidInput(format!(
                "input unit time must be positive, got {unit} s"
            )));
        }
        if !(start.is_finite() && start >= 0.0) {
            return Err(Error::InvalidInput(format!(
                "input start time must be ≥ 0, got {start} s"
            )));
        }
        if !amplitude.is_finite() {
            return Err(Error::InvalidInput("input amplitude must be finite".into()));
        }
        let amplitude = match channel {
            Channel::Throttle => amplitude,
            _ => amplitude.to_radians(),
        };
        Ok(InputSignal {
            channel,
            shape,
            amplitude,
            unit,
            start,
        })
    }

    /// Switch times of the piecewise-constant part, and the on/off times of a multisine.
    pub fn breakpoints(&self) -> Vec<f64> {
        let (s, u) = (self.start, self.unit);
        match self.shape {
            Shape::Step => vec![s],
            Shape::Pulse => vec![s, s + u],
            Shape::Doublet => vec![s, s + u, s + 2.0 * u],
            Shape::ThreeTwoOneOne => vec![s, s + 3.0 * u, s + 5.0 * u, s + 6.0 * u, s + 7.0 * u],
            Shape::Multisine { .. } => vec![s, s + u],
        }
    }

    /// Value at time `t`; piecewise-constant shapes are evaluated at `segment_mid`, the middle of
    /// the current switch-free sub-interval (see the module doc).
    #[inline]
    pub fn value(&self, t: f64, segment_mid: f64) -> f64 {
        let a = self.amplitude;
        let tau = (segment_mid - self.start) / self.unit;
        match self.shape {
            Shape::Step => {
                if tau >= 0.0 {
                    a
                } else {
                    0.0
                }
            }
            Shape::Pulse => {
                if (0.0..1.0).contains(&tau) {
                    a
                } else {
                    0.0
                }
            }
            Shape::Doublet => {
                if (0.0..1.0).contains(&tau) {
                    a
                } else if (1.0..2.0).contains(&tau) {
                    -a
                } else {
                    0.0
                }
            }
            Shape::ThreeTwoOneOne => {
                if (0.0..3.0).contains(&tau) {
                    a
                } else if (3.0..5.0).contains(&tau) {
                    -a
                } else if (5.0..6.0).contains(&tau) {
                    a
                } else if (6.0..7.0).contains(&tau) {
                    -a
                } else {
                    0.0
                }
            }
            Shape::Multisine { harmonics } => {
                // On/off is decided on the segment (switch times are breakpoints); the value
                // itself is continuous and taken at the stage time.
                if !(0.0..1.0).contains(&tau) {
                    return 0.0;
                }
                let n = harmonics as f64;
                let x = (t - self.start) / self.unit;
                (1..=harmonics)
                    .map(|k| {
                        let k = k as f64;
                        let phase = -std::f64::consts::PI * k * (k - 1.0) / n;
                        (std::f64::consts::TAU * k * x + phase).sin()
                    })
                    .sum::<f64>()
                    * a
                    / n
            }
        }
    }
}

fn strip(e: &Error) -> String {
    e.to_string()
        .trim_start_matches("invalid input: ")
        .to_string()
}

/// A control time series (read from CSV by `io::inputs_csv`), linearly interpolated and held at
/// its first and last values outside its time range.
#[derive(Debug, Clone, PartialEq)]
pub struct TabulatedInput {
    /// The control it drives.
    pub channel: Channel,
    /// Sample times, s, strictly increasing.
    pub times: Vec<f64>,
    /// Values: rad for surfaces, N for throttle.
    pub values: Vec<f64>,
}

impl TabulatedInput {
    #[inline]
    fn value(&self, t: f64) -> f64 {
        let ts = &self.times;
        if t <= ts[0] {
            return self.values[0];
        }
        if t >= ts[ts.len() - 1] {
            return self.values[ts.len() - 1];
        }
        let i = ts.partition_point(|&x| x <= t) - 1;
        let w = (t - ts[i]) / (ts[i + 1] - ts[i]);
        self.values[i] + w * (self.values[i + 1] - self.values[i])
    }
}

/// All inputs of one simulation, summed per channel.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ControlSchedule {
    /// Shaped signals.
    pub signals: Vec<InputSignal>,
    /// Tabulated series.
    pub tables: Vec<TabulatedInput>,
    /// Constant offsets added to every channel (trim deflections).
    pub offset: Controls,
}

impl ControlSchedule {
    /// Controls at time `t` within the switch-free interval whose midpoint is `segment_mid`.
    #[inline]
    pub fn controls(&self, t: f64, segment_mid: f64) -> Controls {
        let mut c = self.offset;
        for s in &self.signals {
            add(&mut c, s.channel, s.value(t, segment_mid));
        }
        for table in &self.tables {
            add(&mut c, table.channel, table.value(t));
        }
        c
    }

    /// Sorted, de-duplicated switch times (tabulated samples included: their kinks are
    /// stepped over exactly).
    pub fn breakpoints(&self) -> Vec<f64> {
        let mut b: Vec<f64> = self
            .signals
            .iter()
            .flat_map(InputSignal::breakpoints)
            .collect();
        for t in &self.tables {
            b.extend_from_slice(&t.times);
        }
        b.sort_by(f64::total_cmp);
        b.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        b
    }

    /// The time after which every shaped input is back to zero (tables: their last sample).
    pub fn end_time(&self) -> f64 {
        self.breakpoints().last().copied().unwrap_or(0.0)
    }

    /// Extreme values of each surface over `[0, duration]`, sampled at `dt`/4 and at every
    /// breakpoint; used to check the aircraft's deflection limits before a run.
    pub fn extremes(&self, duration: f64, dt: f64) -> [(f64, f64); 3] {
        let mut ext = [(f64::INFINITY, f64::NEG_INFINITY); 3];
        let mut visit = |t: f64| {
            if t > duration {
                return;
            }
            let c = self.controls(t, t + 1e-9);
            for (k, v) in [c.elevator, c.aileron, c.rudder].into_iter().enumerate() {
                ext[k].0 = ext[k].0.min(v);
                ext[k].1 = ext[k].1.max(v);
            }
        };
        for t in self.breakpoints() {
            visit(t);
        }
        // Sampled without collecting the times: long runs must not allocate here.
        let n = (duration / (0.25 * dt)).ceil() as usize;
        for i in 0..=n {
            visit(i as f64 * 0.25 * dt);
        }
        ext
    }
}

#[inline]
fn add(c: &mut Controls, channel: Channel, v: f64) {
    match channel {
        Channel::Elevator => c.elevator += v,
        Channel::Aileron => c.aileron += v,
        Channel::Rudder => c.rudder += v,
        Channel::Throttle => c.thrust_change += v,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_3211_matches_case_1a() {
        // Khandey et al. case 1a: +6° 0–3 s, −6° 3–5 s, +6° 5–6 s, −6° 6–7 s, then 0.
        let s = InputSignal::parse_short("elevator:3211:6:1").unwrap();
        let six = 6f64.to_radians();
        for (t, expected) in [
            (0.5, six),
            (2.9, six),
            (3.1, -six),
            (4.9, -six),
            (5.5, six),
            (6.5, -six),
            (7.5, 0.0),
        ] {
            assert_eq!(s.value(t, t), expected, "t = {t}");
        }
        assert_eq!(s.breakpoints(), vec![0.0, 3.0, 5.0, 6.0, 7.0]);
    }

    #[test]
    fn short_form_errors_name_the_problem() {
        let msg = InputSignal::parse_short("flaperon:3211:6")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("unknown surface 'flaperon'"), "{msg}");
        assert!(InputSignal::parse_short("elevator:zigzag:6").is_err());
        assert!(InputSignal::parse_short("elevator:step").is_err());
        assert!(InputSignal::parse_short("elevator:step:x").is_err());
        assert!(InputSignal::parse_short("elevator:step:1:0").is_err());
        assert!(InputSignal::parse_short("elevator:step:1:1:-2").is_err());
    }

    #[test]
    fn multisine_is_bounded_and_zero_outside_its_period() {
        let s = InputSignal::parse_short("aileron:multisine:5:10:2").unwrap();
        let a = 5f64.to_radians();
        for i in 0..2000 {
            let t = i as f64 * 0.01;
            let v = s.value(t, t);
            assert!(v.abs() <= a + 1e-12);
            if !(2.0..12.0).contains(&t) {
                assert_eq!(v, 0.0);
            }
        }
    }
}
