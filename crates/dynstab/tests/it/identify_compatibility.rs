//! Flight-path reconstruction: known instrument biases and scale factors injected into a
//! simulated record are recovered within their corrected Cramér–Rao bounds, and removing them
//! gives the true record back; with noisy rates the rate biases stay within the floor the
//! mean of the rate noise sets; a noise-free record is reconstructed without model error.

use dynstab::identify::FlightRecord;
use dynstab::identify::compatibility::{Compatibility, CompatibilityOptions, reconstruct};

use crate::identify_support::{add_noise, navion, simulated};

const INJECTED: [(&str, f64); 11] = [
    ("bias_p", 0.01),
    ("bias_q", -0.005),
    ("bias_r", 0.004),
    ("bias_ax", 0.1),
    ("bias_ay", 0.0),
    ("bias_az", -0.2),
    ("scale_alpha", 0.05),
    ("bias_alpha", 0.01),
    ("scale_beta", 0.0),
    ("bias_beta", -0.005),
    ("bias_airspeed", 0.0),
];

/// Output (air data, attitude) noise, as a flight-test logger's.
const OUTPUT_NOISE: [(&str, f64); 6] = [
    ("airspeed", 0.1),
    ("alpha", 0.002),
    ("beta", 0.002),
    ("phi", 0.002),
    ("theta", 0.002),
    ("psi", 0.002),
];

/// Input (rate gyro, accelerometer) noise.
const INPUT_NOISE: [(&str, f64); 6] = [
    ("p", 0.001),
    ("q", 0.001),
    ("r", 0.001),
    ("ax", 0.02),
    ("ay", 0.02),
    ("az", 0.02),
];

fn injected(name: &str) -> Option<f64> {
    INJECTED.iter().find(|p| p.0 == name).map(|p| p.1)
}

/// The true record with INJECTED's instrument errors.
fn with_instrument_errors(truth: &FlightRecord) -> FlightRecord {
    let mut r = truth.clone();
    let get = |n: &str| injected(n).unwrap();
    r.p.iter_mut().for_each(|v| *v += get("bias_p"));
    r.q.iter_mut().for_each(|v| *v += get("bias_q"));
    r.r.iter_mut().for_each(|v| *v += get("bias_r"));
    r.ax.iter_mut().for_each(|v| *v += get("bias_ax"));
    r.ay.iter_mut().for_each(|v| *v += get("bias_ay"));
    r.az.iter_mut().for_each(|v| *v += get("bias_az"));
    r.alpha
        .iter_mut()
        .for_each(|v| *v = (1.0 + get("scale_alpha")) * *v + get("bias_alpha"));
    r.beta
        .iter_mut()
        .for_each(|v| *v = (1.0 + get("scale_beta")) * *v + get("bias_beta"));
    r.airspeed
        .iter_mut()
        .for_each(|v| *v += get("bias_airspeed"));
    r
}

/// Estimate − injected over the standard error, per instrument parameter (printed).
fn errors_in_sigma(c: &Compatibility) -> Vec<(String, f64, f64)> {
    println!("{} iterations; warnings {:?}", c.iterations, c.warnings);
    c.estimates
        .iter()
        .filter_map(|e| {
            let t = injected(&e.name)?;
            let z = (e.value - t) / e.standard_error;
            println!(
                "  {} {:.6} ± {:.2e} (injected {t}): error {:.2e}, {z:+.2} σ",
                e.name,
                e.value,
                e.standard_error,
                e.value - t
            );
            Some((e.name.clone(), e.value - t, z))
        })
        .collect()
}

fn rms(a: &[f64], b: &[f64]) -> f64 {
    (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / a.len() as f64).sqrt()
}

#[test]
fn injected_instrument_errors_are_recovered_within_their_corrected_bounds() {
    let ac = navion();
    let truth = simulated(&ac, 40.0);
    let mut r = with_instrument_errors(&truth);
    for (ch, sd) in OUTPUT_NOISE {
        add_noise(&mut r, ch, sd, 11);
    }
    let c = reconstruct(&r, &CompatibilityOptions::default()).unwrap();
    let errors = errors_in_sigma(&c);
    let outside: Vec<_> = errors.iter().filter(|e| e.2.abs() >= 3.0).collect();
    assert!(outside.is_empty(), "{outside:?}");
    // Corrected − true: α within its noise (0.002 rad) plus the scale and bias errors; the
    // exact rates and accelerations back to within their bias errors (≪ their magnitudes).
    let e_alpha = rms(&c.corrected.alpha, &truth.alpha);
    let e_q = rms(&c.corrected.q, &truth.q);
    let e_az = rms(&c.corrected.az, &truth.az);
    println!("corrected − true rms: alpha {e_alpha:.5} rad, q {e_q:.2e} rad/s, az {e_az:.2e} m/s²");
    assert!(e_alpha < 0.0025, "{e_alpha}");
    let se = |n: &str| {
        c.estimates
            .iter()
            .find(|e| e.name == n)
            .unwrap()
            .standard_error
    };
    assert!(
        e_q < 3.0 * se("bias_q") && e_az < 3.0 * se("bias_az"),
        "{e_q} {e_az}"
    );
}

#[test]
fn with_noisy_rates_the_rate_biases_are_known_to_the_mean_of_the_rate_noise() {
    // The rate noise, integrated, is process noise the output-error model does not have: the
    // rate biases absorb its record mean, of standard deviation σ/√N, which the bounds (from
    // the output residuals) do not contain (module documentation).
    let ac = navion();
    let truth = simulated(&ac, 40.0);
    let mut r = with_instrument_errors(&truth);
    for (ch, sd) in OUTPUT_NOISE.iter().chain(&INPUT_NOISE) {
        add_noise(&mut r, ch, *sd, 11);
    }
    let c = reconstruct(&r, &CompatibilityOptions::default()).unwrap();
    let errors = errors_in_sigma(&c);
    let floor = 0.001 / (r.len() as f64).sqrt();
    for (name, error, _) in errors.iter().filter(|e| e.0.len() == 6) {
        let bound = 3.0
            * floor.hypot(
                c.estimates
                    .iter()
                    .find(|e| &e.name == name)
                    .unwrap()
                    .standard_error,
            );
        println!("{name}: error {error:.2e}, 3·√(σ²/N + se²) = {bound:.2e}");
        assert!(error.abs() < bound, "{name}: {error} vs {bound}");
    }
    let e_alpha = rms(&c.corrected.alpha, &truth.alpha);
    let e_q = rms(&c.corrected.q, &truth.q);
    let e_az = rms(&c.corrected.az, &truth.az);
    println!("corrected − true rms: alpha {e_alpha:.5} rad, q {e_q:.5} rad/s, az {e_az:.4} m/s²");
    // The noise itself (0.002 rad, 0.001 rad/s, 0.02 m/s²) plus a little.
    assert!(
        e_alpha < 0.0025 && e_q < 0.0012 && e_az < 0.025,
        "{e_alpha} {e_q} {e_az}"
    );
}

#[test]
fn a_noise_free_record_is_reconstructed_without_model_error() {
    // The kinematics integrated from exact samples: the estimates' errors are the
    // integration's, far below the bounds of a logger's noise (the first test's, ~3e-6 rad/s
    // for the rate biases, ~4e-3 for the α scale factor): under a tenth of them.
    let ac = navion();
    let truth = simulated(&ac, 40.0);
    let r = with_instrument_errors(&truth);
    let c = reconstruct(&r, &CompatibilityOptions::default()).unwrap();
    let errors = errors_in_sigma(&c);
    let tolerance = |name: &str| match name {
        "bias_p" | "bias_q" | "bias_r" => 3e-7,
        "bias_ax" | "bias_ay" | "bias_az" => 3e-5,
        "scale_alpha" | "scale_beta" | "bias_alpha" | "bias_beta" => 1e-4,
        _ => 1e-2,
    };
    for (name, error, _) in &errors {
        assert!(error.abs() < tolerance(name), "{name}: {error}");
    }
}
