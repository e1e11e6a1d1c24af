//! Flight-path reconstruction: known instrument biases and scale factors injected into a noisy
//! simulated record are recovered within their Cramér–Rao bounds, and removing them gives the
//! true record back.

use dynstab::identify::compatibility::{CompatibilityOptions, reconstruct};

use crate::identify_support::{add_noise, navion, simulated};

#[test]
fn injected_instrument_errors_are_recovered() {
    let ac = navion();
    let truth = simulated(&ac, 40.0);
    let mut r = truth.clone();
    let injected = [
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
    let get = |n: &str| injected.iter().find(|p| p.0 == n).unwrap().1;
    r.p.iter_mut().for_each(|v| *v += get("bias_p"));
    r.q.iter_mut().for_each(|v| *v += get("bias_q"));
    r.r.iter_mut().for_each(|v| *v += get("bias_r"));
    r.ax.iter_mut().for_each(|v| *v += get("bias_ax"));
    r.az.iter_mut().for_each(|v| *v += get("bias_az"));
    r.alpha
        .iter_mut()
        .for_each(|v| *v = (1.0 + get("scale_alpha")) * *v + get("bias_alpha"));
    r.beta.iter_mut().for_each(|v| *v += get("bias_beta"));
    for (ch, sd) in [
        ("airspeed", 0.1),
        ("alpha", 0.002),
        ("beta", 0.002),
        ("phi", 0.002),
        ("theta", 0.002),
        ("psi", 0.002),
        ("p", 0.001),
        ("q", 0.001),
        ("r", 0.001),
        ("ax", 0.02),
        ("ay", 0.02),
        ("az", 0.02),
    ] {
        add_noise(&mut r, ch, sd, 11);
    }
    let c = reconstruct(&r, &CompatibilityOptions::default()).unwrap();
    println!("{} iterations; warnings {:?}", c.iterations, c.warnings);
    let mut outside = Vec::new();
    for e in &c.estimates {
        let t = injected.iter().find(|p| p.0 == e.name).map(|p| p.1);
        println!(
            "  {} {:.6} ± {:.2e} (injected {t:?})",
            e.name, e.value, e.standard_error
        );
        if let Some(t) = t
            && (e.value - t).abs() >= 3.0 * e.standard_error
        {
            outside.push(format!(
                "{}: {:.6} vs {t} ({:.1} σ)",
                e.name,
                e.value,
                (e.value - t) / e.standard_error
            ));
        }
    }
    // The corrected α is the true one within the noise (0.002 rad) plus the estimates' errors.
    let rms = |a: &[f64], b: &[f64]| {
        (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / a.len() as f64).sqrt()
    };
    let e_alpha = rms(&c.corrected.alpha, &truth.alpha);
    let e_q = rms(&c.corrected.q, &truth.q);
    let e_az = rms(&c.corrected.az, &truth.az);
    println!("corrected − true rms: alpha {e_alpha:.5} rad, q {e_q:.5} rad/s, az {e_az:.4} m/s²");
    assert!(outside.is_empty(), "{outside:?}");
    assert!(
        e_alpha < 0.0025 && e_q < 0.0012 && e_az < 0.025,
        "{e_alpha} {e_q} {e_az}"
    );
}
