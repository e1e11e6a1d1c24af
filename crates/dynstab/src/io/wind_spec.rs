//! The wind-specification grammar of `docs/disturbances.md`: the text that `--wind` and a
//! scenario file's `wind = [...]` give (`steady:0,5,0`, `crosswind-step:-5,1`,
//! `dryden:1.5,530,150`, …), read into the wind fields of [`crate::dynamics::wind`].

use crate::dynamics::turbulence::DrydenLateral;
use crate::dynamics::{
    CrosswindPulse, CrosswindStep, OneMinusCosine, SineGust, SteadyWind, WindField,
};
use crate::error::{Error, Result};

/// Parses a `--wind` specification (the air's velocity; several may be added together):
///
/// | spec | meaning |
/// |---|---|
/// | `steady:NORTH,EAST,DOWN` | steady wind, m/s, NED |
/// | `crosswind-step:SPEED[,START]` | east wind SPEED m/s from START s (default 0) |
/// | `crosswind-pulse:SPEED,START,DURATION` | east wind SPEED m/s on [START, START+DURATION) |
/// | `sine-gust:AMPLITUDE,FREQ_HZ[,START[,CYCLES]]` | v = A sin 2πf(t − START), east |
/// | `1-cos:AMPLITUDE,DURATION[,START]` | discrete gust (A/2)(1 − cos 2π(t − START)/T), east |
/// | `dryden:SIGMA,LENGTH,SPEED[,SEED[,DT]]` | Dryden lateral turbulence, σ m/s, scale L m, airspeed m/s, seed (default 1), sample step s (default 0.01) |
///
/// `step`, `pulse` and `sine` (the `dutch-roll` names) are accepted for `crosswind-step`,
/// `crosswind-pulse` and `sine-gust`.
///
/// Positive east wind gives negative sideslip for heading 0 (wind from the left).
pub fn parse_wind(spec: &str) -> Result<Box<dyn WindField>> {
    let (kind, rest) = spec.split_once(':').unwrap_or((spec, ""));
    // `dutch-roll --crosswind/--gust` names, accepted here too: one grammar for both commands.
    let kind = match kind {
        "step" => "crosswind-step",
        "pulse" => "crosswind-pulse",
        "sine" => "sine-gust",
        other => other,
    };
    let bad = |what: &str| Error::InvalidInput(format!("wind '{spec}': expected {kind}:{what}"));
    let values: Vec<f64> = if rest.trim().is_empty() {
        Vec::new()
    } else {
        rest.split(',')
            .map(|s| s.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| {
                Error::InvalidInput(format!(
                    "wind '{spec}': the values after '{kind}:' must be comma-separated numbers"
                ))
            })?
    };
    if values.iter().any(|v| !v.is_finite()) {
        return Err(Error::InvalidInput(format!(
            "wind '{spec}': values must be finite"
        )));
    }
    let positive = |name: &str, v: f64| -> Result<f64> {
        if v > 0.0 {
            Ok(v)
        } else {
            Err(Error::InvalidInput(format!(
                "wind '{spec}': {name} must be positive, got {v}"
            )))
        }
    };
    match kind {
        "steady" => match *values.as_slice() {
            [n, e, d] => Ok(Box::new(SteadyWind {
                velocity: [n, e, d],
            })),
            _ => Err(bad("NORTH,EAST,DOWN (three numbers, m/s)")),
        },
        "crosswind-step" => match *values.as_slice() {
            [speed] => Ok(Box::new(CrosswindStep { speed, start: 0.0 })),
            [speed, start] => Ok(Box::new(CrosswindStep { speed, start })),
            _ => Err(bad("SPEED[,START] (m/s, s)")),
        },
        "crosswind-pulse" => match *values.as_slice() {
            [speed, start, duration] => Ok(Box::new(CrosswindPulse {
                speed,
                start,
                duration: positive("DURATION", duration)?,
            })),
            _ => Err(bad("SPEED,START,DURATION (m/s, s, s)")),
        },
        "sine-gust" => {
            let (amplitude, f, start, cycles) = match *values.as_slice() {
                [a, f] => (a, f, 0.0, None),
                [a, f, s0] => (a, f, s0, None),
                [a, f, s0, c] => (a, f, s0, Some(positive("CYCLES", c)?)),
                _ => return Err(bad("AMPLITUDE,FREQ_HZ[,START[,CYCLES]]")),
            };
            Ok(Box::new(SineGust {
                amplitude,
                frequency_hz: positive("FREQ_HZ", f)?,
                start,
                cycles,
            }))
        }
        "1-cos" => {
            let (amplitude, duration, start) = match *values.as_slice() {
                [a, d] => (a, d, 0.0),
                [a, d, s0] => (a, d, s0),
                _ => return Err(bad("AMPLITUDE,DURATION[,START] (m/s, s, s)")),
            };
            Ok(Box::new(OneMinusCosine {
                amplitude,
                duration: positive("DURATION", duration)?,
                start,
            }))
        }
        "dryden" => {
            let (sigma, length, speed, seed, dt) = match *values.as_slice() {
                [s, l, v] => (s, l, v, 1.0, 0.01),
                [s, l, v, seed] => (s, l, v, seed, 0.01),
                [s, l, v, seed, dt] => (s, l, v, seed, dt),
                _ => {
                    return Err(bad(
                        "SIGMA,LENGTH,SPEED[,SEED[,DT]] (m/s, m, m/s, integer, s)",
                    ));
                }
            };
            if sigma < 0.0 || seed < 0.0 || seed.fract() != 0.0 {
                return Err(Error::InvalidInput(format!(
                    "wind '{spec}': SIGMA must be ≥ 0 and SEED a non-negative integer"
                )));
            }
            Ok(Box::new(DrydenLateral::new(
                sigma,
                positive("LENGTH", length)?,
                positive("SPEED", speed)?,
                seed as u64,
                positive("DT", dt)?,
            )?))
        }
        other => Err(Error::InvalidInput(format!(
            "unknown wind kind '{other}' in '{spec}' (expected steady, crosswind-step, \
             crosswind-pulse, sine-gust, 1-cos or dryden)"
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn east(spec: &str, t: f64) -> f64 {
        parse_wind(spec).unwrap().velocity_ned(t, [0.0; 3])[1]
    }

    #[test]
    fn the_dutch_roll_names_are_the_same_fields() {
        assert_eq!(east("step:2,1", 1.5), east("crosswind-step:2,1", 1.5));
        assert_eq!(
            east("pulse:3,1,0.5", 1.2),
            east("crosswind-pulse:3,1,0.5", 1.2)
        );
        assert_eq!(east("sine:2,0.5,1", 1.5), east("sine-gust:2,0.5,1", 1.5));
        assert_eq!(
            parse_wind("steady:1,2,3")
                .unwrap()
                .velocity_ned(0.0, [0.0; 3]),
            [1.0, 2.0, 3.0]
        );
    }

    #[test]
    fn non_finite_values_and_missing_values_are_refused() {
        for (spec, needle) in [
            ("steady:1,inf,0", "values must be finite"),
            ("crosswind-step:NaN", "values must be finite"),
            ("steady", "NORTH,EAST,DOWN"),
            ("dryden:-1,533,50", "SIGMA must be ≥ 0"),
        ] {
            let e = parse_wind(spec).unwrap_err().to_string();
            assert!(e.contains(needle), "{spec}: {e}");
        }
    }
}
