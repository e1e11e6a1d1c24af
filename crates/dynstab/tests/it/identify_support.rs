//! Simulated flight records for the identification tests: the built-in Navion (linear
//! derivatives, so the truth is its `[aero]` table) trimmed level and flown with sums of sines
//! on elevator, aileron and rudder (distinct frequencies 0.15–1.9 Hz per control), sampled
//! at 50 Hz like a flight-test logger.

use dynstab::aero::LinearDerivatives;
use dynstab::aircraft::Aircraft;
use dynstab::dynamics::{Attitude, Channel, RigidBody, SimulationOptions, TabulatedInput};
use dynstab::identify::{Axes, FlightRecord, ModelStructure};
use dynstab::scenario::Scenario;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use rand_distr::{Distribution, Normal};

/// Sample interval, s.
pub const DT: f64 = 0.02;

/// The Navion.
pub fn navion() -> Aircraft {
    Aircraft::load_named_or_file("navion").unwrap()
}

/// Its true derivatives.
pub fn truth(aircraft: &Aircraft) -> LinearDerivatives {
    *aircraft.aero.linear().unwrap()
}

/// The default structure of both axes.
pub fn structure(aircraft: &Aircraft) -> ModelStructure {
    ModelStructure::default_for(truth(aircraft), Axes::Both)
}

/// Simulation step: a tenth of the record's, so the linearly interpolated input tables are
/// smooth at the record's rate (a piecewise-linear input sampled at its own nodes is not
/// band-limited, and its finite Fourier transform differs by (ωΔt)²/12 from its samples').
const SIM_DT: f64 = DT / 10.0;

/// A sum of sines of `amplitude_deg` each at `hz`, Schroeder-like phases, tabulated every
/// SIM_DT.
fn sines(channel: Channel, hz: &[f64], amplitude_deg: f64, duration: f64) -> TabulatedInput {
    let n = (duration / SIM_DT).round() as usize + 1;
    let times: Vec<f64> = (0..n).map(|i| i as f64 * SIM_DT).collect();
    let k = hz.len() as f64;
    let values = times
        .iter()
        .map(|t| {
            hz.iter()
                .enumerate()
                .map(|(j, f)| {
                    let phase = std::f64::consts::PI * (j as f64 + 1.0) * (j as f64) / k;
                    amplitude_deg.to_radians()
                        * (2.0 * std::f64::consts::PI * f * t + phase).sin()
                        * ramp(*t)
                })
                .sum::<f64>()
        })
        .collect();
    TabulatedInput {
        channel,
        times,
        values,
    }
}

/// Fade-in over the first second so the record starts at trim.
fn ramp(t: f64) -> f64 {
    (t / 1.0).min(1.0)
}

/// The noise-free record of `aircraft` flown for `duration` s.
pub fn simulated(aircraft: &Aircraft, duration: f64) -> FlightRecord {
    let mut scenario = Scenario::new(aircraft.clone());
    scenario.start_from_trim = true;
    scenario.options = SimulationOptions {
        duration,
        dt: SIM_DT,
        attitude: Attitude::Euler,
        ..SimulationOptions::default()
    };
    scenario.schedule.tables = vec![
        sines(
            Channel::Elevator,
            &[0.15, 0.35, 0.65, 1.05, 1.55],
            0.6,
            duration,
        ),
        sines(
            Channel::Aileron,
            &[0.2, 0.45, 0.8, 1.2, 1.75],
            0.8,
            duration,
        ),
        sines(
            Channel::Rudder,
            &[0.25, 0.55, 0.95, 1.4, 1.9],
            0.8,
            duration,
        ),
    ];
    let run = scenario.run().unwrap();
    let thrust = run.trim.unwrap().thrust;
    let body = RigidBody::new(aircraft, aircraft.aero.clone(), thrust);
    let samples: Vec<_> = run.trajectory.samples.iter().step_by(10).copied().collect();
    FlightRecord::from_samples(&body, &samples)
}

/// Gaussian noise of standard deviation `sd` added to `channel`, seeded.
pub fn add_noise(record: &mut FlightRecord, channel: &str, sd: f64, seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ hash(channel));
    let normal = Normal::new(0.0, sd).unwrap();
    for v in record.channel_mut(channel).unwrap() {
        *v += normal.sample(&mut rng);
    }
}

fn hash(name: &str) -> u64 {
    name.bytes().fold(1469598103934665603u64, |h, b| {
        (h ^ b as u64).wrapping_mul(1099511628211)
    })
}

/// Mean and standard deviation.
pub fn mean_sd(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|a| (a - m) * (a - m)).sum::<f64>() / (n - 1.0);
    (m, v.sqrt())
}

/// Low-pass (first-order autoregressive, coefficient 0.9) noise of standard deviation `sd`
/// added to `channel`: what an accelerometer's vibration passes through its filter.
pub fn add_coloured_noise(record: &mut FlightRecord, channel: &str, sd: f64, seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ hash(channel) ^ 0x5eed);
    let a: f64 = 0.9;
    let normal = Normal::new(0.0, sd * (1.0 - a * a).sqrt()).unwrap();
    let mut e = 0.0;
    for v in record.channel_mut(channel).unwrap() {
        e = a * e + normal.sample(&mut rng);
        *v += e;
    }
}
