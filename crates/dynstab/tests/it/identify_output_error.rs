//! Output error (`identify::output_error`) on records simulated from a built-in aircraft with
//! known derivatives: it recovers them, and its Cramér–Rao bounds are honest (the truth lies
//! within two standard errors for about 95 % of parameters over Monte Carlo records).

use dynstab::aero::LinearDerivatives;
use dynstab::aircraft::Aircraft;
use dynstab::commands::simulate::{DEFAULT_SENSOR_NOISE, add_sensor_noise};
use dynstab::dynamics::{Channel, RigidBody, TabulatedInput};
use dynstab::identify::output_error::{OutputErrorOptions, identify};
use dynstab::identify::{Axes, FlightRecord, ModelStructure};
use dynstab::scenario::Scenario;

/// The Navion (Nelson's derivatives: the truth of every test here).
pub fn navion() -> Aircraft {
    Aircraft::load_named_or_file("navion").unwrap()
}

/// Sum of sines at distinct harmonics of 1/period, peak about `amplitude` rad.
pub fn multisine(
    channel: Channel,
    harmonics: &[usize],
    amplitude: f64,
    period: f64,
    dt: f64,
    n: usize,
) -> TabulatedInput {
    let times: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
    let a = amplitude / (harmonics.len() as f64).sqrt();
    let values = times
        .iter()
        .map(|t| {
            harmonics
                .iter()
                .enumerate()
                .map(|(j, &k)| {
                    let phase = -std::f64::consts::PI * (j * j) as f64 / harmonics.len() as f64;
                    a * (2.0 * std::f64::consts::PI * k as f64 * t / period + phase).sin()
                })
                .sum()
        })
        .collect();
    TabulatedInput {
        channel,
        times,
        values,
    }
}

/// A noise-free record of the Navion flown from trim for `duration` s at 50 Hz under
/// interleaved multisines on the three surfaces (2–3° peaks, 0.1–1.5 Hz).
pub fn navion_record(duration: f64) -> (FlightRecord, Aircraft) {
    let aircraft = navion();
    let dt = 0.02;
    let n = (duration / dt).round() as usize + 1;
    let period = duration;
    let band: Vec<usize> = (2..=((1.5 * period) as usize)).collect();
    let of = |j: usize| -> Vec<usize> { band.iter().copied().skip(j).step_by(3).collect() };
    let mut scenario = Scenario::new(aircraft.clone());
    scenario.start_from_trim = true;
    scenario.options.duration = duration;
    scenario.options.dt = dt;
    let deg = std::f64::consts::PI / 180.0;
    scenario.schedule.tables = vec![
        multisine(Channel::Elevator, &of(0), 2.0 * deg, period, dt, n),
        multisine(Channel::Aileron, &of(1), 3.0 * deg, period, dt, n),
        multisine(Channel::Rudder, &of(2), 3.0 * deg, period, dt, n),
    ];
    let run = scenario.run().unwrap();
    let trim = run.trim.unwrap();
    let derivatives = *aircraft.aero.linear().unwrap();
    let body = RigidBody::new(&aircraft, derivatives, trim.thrust);
    let record = FlightRecord::from_samples(&body, &run.trajectory.samples);
    (record, aircraft)
}

/// `record` with seeded Gaussian noise of `scale` × `simulate --sensor-noise 1`'s standard
/// deviations on the measured channels (the same draws as `simulate --sensor-noise`).
pub fn noisy(record: &FlightRecord, scale: f64, seed: u64) -> FlightRecord {
    let mut out = record.clone();
    add_sensor_noise(&mut out, &DEFAULT_SENSOR_NOISE.map(|s| s * scale), seed);
    out
}

/// The truth scaled by `factor` on every free derivative: a start value far from the answer.
fn perturbed(truth: &LinearDerivatives, free: &[String], factor: f64) -> LinearDerivatives {
    let mut d = *truth;
    for name in free {
        let slot = d.get_mut(name).unwrap();
        *slot = if *slot == 0.0 { 0.05 } else { *slot * factor };
    }
    d
}

/// Output error with the default options.
fn output_error(
    record: &FlightRecord,
    aircraft: &Aircraft,
    structure: &ModelStructure,
    start: &LinearDerivatives,
) -> dynstab::identify::Identification {
    identify(
        record,
        aircraft,
        structure,
        start,
        &OutputErrorOptions::default(),
    )
    .unwrap()
}

/// The derivative estimates (not the initial states) with their truth.
fn against_truth<'a>(
    id: &'a dynstab::identify::Identification,
    truth: &'a LinearDerivatives,
) -> impl Iterator<Item = (&'a dynstab::identify::ParameterEstimate, f64)> + 'a {
    id.estimates
        .iter()
        .filter(|e| !e.name.starts_with("initial_"))
        .map(|e| (e, truth.get(&e.name).unwrap()))
}

/// (estimates within two standard errors of the truth, estimates) of one identification.
fn within_two_sigma(
    id: &dynstab::identify::Identification,
    truth: &LinearDerivatives,
) -> (usize, usize) {
    against_truth(id, truth).fold((0, 0), |(inside, total), (e, t)| {
        (
            inside + usize::from((e.value - t).abs() <= 2.0 * e.standard_error),
            total + 1,
        )
    })
}

#[test]
fn output_error_recovers_the_navion_from_a_noise_free_record() {
    let (record, aircraft) = navion_record(30.0);
    let truth = *aircraft.aero.linear().unwrap();
    let structure = ModelStructure::default_for(truth, Axes::Both);
    let start = perturbed(&truth, &structure.free, 1.3);
    // Noise-free: the only residual is the sensitivities' rounding, so R's floor rules; a
    // tiny noise keeps the weights meaningful.
    let record = noisy(&record, 1e-3, 1);
    let id = output_error(&record, &aircraft, &structure, &start);
    for (e, t) in against_truth(&id, &truth) {
        assert!(
            (e.value - t).abs() < 5e-5 + 1e-4 * t.abs(),
            "{}: {} vs truth {t} (se {})",
            e.name,
            e.value,
            e.standard_error
        );
    }
    assert!(id.iterations < 30, "{} iterations", id.iterations);
}

#[test]
fn output_error_bounds_are_honest_over_monte_carlo_records() {
    let (record, aircraft) = navion_record(20.0);
    let truth = *aircraft.aero.linear().unwrap();
    let structure = ModelStructure::default_for(truth, Axes::Longitudinal);
    let start = perturbed(&truth, &structure.free, 1.2);
    let seeds = 50;
    let (mut inside, mut total) = (0, 0);
    for seed in 0..seeds {
        let r = noisy(&record, 1.0, 100 + seed);
        let (i, n) = within_two_sigma(&output_error(&r, &aircraft, &structure, &start), &truth);
        inside += i;
        total += n;
    }
    let fraction = inside as f64 / total as f64;
    eprintln!("output error: {inside} of {total} within 2 standard errors ({fraction:.3})");
    assert!(fraction > 0.88 && fraction <= 1.0, "{fraction}");
}

#[test]
fn at_three_times_the_noise_output_error_stays_honest_while_equation_error_is_biased() {
    use dynstab::identify::equation_error::{Covariance, identify_with};
    let (record, aircraft) = navion_record(20.0);
    let truth = *aircraft.aero.linear().unwrap();
    let structure = ModelStructure::default_for(truth, Axes::Longitudinal);
    let start = perturbed(&truth, &structure.free, 1.2);
    let seeds = 12;
    let (mut inside, mut total) = (0, 0);
    let mut ee_cl_alpha = Vec::new();
    let mut ee_se = Vec::new();
    for seed in 0..seeds {
        let r = noisy(&record, 3.0, 500 + seed);
        let (i, n) = within_two_sigma(&output_error(&r, &aircraft, &structure, &start), &truth);
        inside += i;
        total += n;
        let ee = identify_with(&r, &aircraft, &structure, Covariance::Ordinary).unwrap();
        let e = ee.estimate("CL_alpha").unwrap();
        ee_cl_alpha.push(e.value);
        ee_se.push(e.standard_error);
    }
    let fraction = inside as f64 / total as f64;
    let n = ee_cl_alpha.len() as f64;
    let mean = ee_cl_alpha.iter().sum::<f64>() / n;
    let sd = (ee_cl_alpha.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let se = ee_se.iter().sum::<f64>() / n;
    eprintln!(
        "3x noise: output error {inside}/{total} within 2σ ({fraction:.3}); naive equation error \
         CL_alpha mean {mean:.4} (truth 4.44), spread {sd:.4}, its own standard error {se:.4}"
    );
    // Output error's bounds still cover the truth (Cramér–Rao with the noise estimated).
    assert!(fraction > 0.85, "{fraction}");
    // Equation error with noisy α in its regressors is attenuated toward zero (errors in
    // variables): its mean misses the truth by many times both the spread of the mean and its
    // own stated standard error.
    assert!(mean < 4.44, "{mean}");
    assert!(4.44 - mean > 5.0 * sd / n.sqrt(), "{mean} ± {sd}");
    assert!(
        4.44 - mean > 3.0 * se,
        "bias {} against its standard error {se}",
        4.44 - mean
    );
}
