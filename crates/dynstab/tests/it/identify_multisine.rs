//! Orthogonal phase-optimised multisines (Morelli 2003; docs/design-input.md): orthogonality,
//! peak factor, spectrum, start and peak, and the refusals of a bad design.

use std::f64::consts::PI;

use dynstab::dynamics::Channel;
use dynstab::identify::multisine::{MultisineDesign, design};

const SURFACES: [Channel; 3] = [Channel::Elevator, Channel::Aileron, Channel::Rudder];

/// 3 controls, 0.1–2 Hz, T = 20 s: k = 2 … 40, 13 harmonics each.
fn three_controls() -> MultisineDesign {
    design(
        &SURFACES,
        [0.1, 2.0],
        20.0,
        &[2f64.to_radians(), 3f64.to_radians(), 3f64.to_radians()],
    )
    .unwrap()
}

#[test]
fn the_controls_are_mutually_orthogonal_over_one_period() {
    let d = three_controls();
    let dt = 0.02;
    let (_, values) = d.sample(dt, 1).unwrap();
    // One period: the last sample (t = T) repeats the first.
    let n = (d.period / dt).round() as usize;
    assert_eq!(values[0].len(), n + 1);
    let dot = |a: &[f64], b: &[f64]| a[..n].iter().zip(&b[..n]).map(|(x, y)| x * y).sum::<f64>();
    for i in 0..3 {
        for j in i + 1..3 {
            let c = dot(&values[i], &values[j])
                / (dot(&values[i], &values[i]) * dot(&values[j], &values[j])).sqrt();
            // Disjoint harmonics below N/2: the discrete sines are exactly orthogonal.
            assert!(c.abs() < 1e-12, "controls {i}, {j}: {c:e}");
        }
    }
}

#[test]
fn each_control_of_many_harmonics_has_a_peak_factor_under_1_1() {
    let d = three_controls();
    for c in &d.controls {
        assert_eq!(c.harmonics.len(), 13, "{:?}", c.harmonics);
        assert!(
            c.relative_peak_factor < 1.1,
            "{}: RPF {}",
            c.control.name(),
            c.relative_peak_factor
        );
        // Independently: RPF of the signal sampled densely, (max − min)/(2√2 rms).
        let n = 200_000;
        let u: Vec<f64> = (0..n)
            .map(|i| c.value(d.period * i as f64 / n as f64))
            .collect();
        let (lo, hi) = u
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), &v| (l.min(v), h.max(v)));
        let rms = (u.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
        let rpf = (hi - lo) / (2.0 * 2f64.sqrt() * rms);
        assert!(
            (rpf - c.relative_peak_factor).abs() < 2e-6,
            "{rpf} {}",
            c.relative_peak_factor
        );
        assert!((rms - c.rms).abs() < 1e-9 * c.rms, "{rms} {}", c.rms);
    }
    // Five harmonics on one control (1–5 × 0.2 Hz) also meets it.
    let one = design(&[Channel::Rudder], [0.2, 1.0], 5.0, &[0.05]).unwrap();
    assert_eq!(one.controls[0].harmonics.len(), 5);
    assert!(
        one.controls[0].relative_peak_factor < 1.1,
        "{}",
        one.controls[0].relative_peak_factor
    );
}

/// RPF of a signal measured independently on a dense grid of one period:
/// (max − min)/(2√2 rms).
fn dense_rpf(d: &MultisineDesign, c: usize) -> f64 {
    let n = 100_000;
    let u: Vec<f64> = (0..n)
        .map(|i| d.controls[c].value(d.period * i as f64 / n as f64))
        .collect();
    let (lo, hi) = u
        .iter()
        .fold((f64::MAX, f64::MIN), |(l, h), &v| (l.min(v), h.max(v)));
    let rms = (u.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
    (hi - lo) / (2.0 * 2f64.sqrt() * rms)
}

#[test]
fn the_peak_factor_is_low_from_5_to_40_harmonics_per_control() {
    // T = 10 s, band 0.1 … 0.3·n Hz: k = 1 … 3n dealt to 3 controls, n harmonics each; and
    // one control with all of k = 1 … 40 (0.05–2 Hz at T = 20 s).
    let mut cases: Vec<(Vec<Channel>, [f64; 2], f64, usize)> = [5, 8, 13, 20]
        .iter()
        .map(|&n| (SURFACES.to_vec(), [0.1, 0.3 * n as f64], 10.0, n))
        .collect();
    cases.push((vec![Channel::Elevator], [0.05, 2.0], 20.0, 40));
    for (controls, band, period, n) in cases {
        let started = std::time::Instant::now();
        let d = design(&controls, band, period, &vec![0.05; controls.len()]).unwrap();
        let seconds = started.elapsed().as_secs_f64();
        for (i, c) in d.controls.iter().enumerate() {
            assert_eq!(c.harmonics.len(), n, "{:?}", c.harmonics);
            let rpf = dense_rpf(&d, i);
            // The dense grid reaches each peak to (π·k_max/1e5)²/2 ≈ 7e-6 relative at
            // k_max = 60, and never beyond it.
            assert!(
                rpf <= c.relative_peak_factor * (1.0 + 1e-12)
                    && rpf > c.relative_peak_factor * (1.0 - 2e-5),
                "{n} harmonics, {}: {rpf} vs {}",
                c.control.name(),
                c.relative_peak_factor
            );
            println!(
                "{n} harmonics per control, {}: RPF {rpf:.4} (design of {} control(s) {seconds:.3} s)",
                c.control.name(),
                d.controls.len()
            );
        }
        // Round-robin sets are every third harmonic, k ≡ r (mod 3) with r ≠ 0: their peak
        // factor has a floor above 1.1 at few harmonics (an independent L_p continuation from
        // 150 random starts, SciPy L-BFGS, finds none below 1.180 for k = 1, 4, 7, 10, 13 and
        // 1.116 for k = 1, 4 … 22), so 1.1 is asked from 13 harmonics on and 1.2 below, and
        // at 20 (floor near 1.10 by the same search) 1.15.
        let bound = match n {
            13 | 40 => 1.1,
            20 => 1.15,
            _ => 1.2,
        };
        for c in &d.controls {
            assert!(
                c.relative_peak_factor < bound,
                "{n} harmonics, {}: RPF {}",
                c.control.name(),
                c.relative_peak_factor
            );
        }
    }
}

#[test]
fn the_spectrum_is_only_at_the_assigned_harmonics_inside_the_band() {
    let d = three_controls();
    let dt = 0.02;
    let (_, values) = d.sample(dt, 1).unwrap();
    let n = (d.period / dt).round() as usize;
    let mut all: Vec<usize> = Vec::new();
    for (c, u) in d.controls.iter().zip(&values) {
        // DFT bin k of one period is harmonic k (frequency k/T).
        let power: Vec<f64> = (0..=n / 2)
            .map(|k| {
                let (mut re, mut im) = (0.0, 0.0);
                for (i, v) in u[..n].iter().enumerate() {
                    let a = 2.0 * PI * (k * i) as f64 / n as f64;
                    re += v * a.cos();
                    im -= v * a.sin();
                }
                re * re + im * im
            })
            .collect();
        let total: f64 = power.iter().sum();
        let outside: f64 = power
            .iter()
            .enumerate()
            .filter(|(k, _)| !c.harmonics.contains(k))
            .map(|(_, p)| p)
            .sum();
        assert!(
            outside / total < 1e-20,
            "{}: {:e}",
            c.control.name(),
            outside / total
        );
        // A flat spectrum: every assigned harmonic has the same power.
        let p0 = power[c.harmonics[0]];
        assert!(
            c.harmonics
                .iter()
                .all(|&k| (power[k] - p0).abs() < 1e-9 * p0)
        );
        for &k in &c.harmonics {
            let f = k as f64 / d.period;
            assert!((0.1 - 1e-12..=2.0 + 1e-12).contains(&f), "{f}");
        }
        all.extend(&c.harmonics);
    }
    // Every harmonic of the band is used, by exactly one control.
    all.sort_unstable();
    assert_eq!(all, (2..=40).collect::<Vec<_>>());
}

#[test]
fn each_signal_starts_at_zero_and_peaks_at_its_amplitude() {
    let d = three_controls();
    for (c, a) in d.controls.iter().zip([2.0, 3.0, 3.0]) {
        let amplitude = f64::to_radians(a);
        assert!(c.value(0.0).abs() < 1e-12, "{}", c.value(0.0));
        // Periodic: back at zero at the end of the period.
        assert!(c.value(d.period).abs() < 1e-12);
        assert_eq!(c.peak, amplitude);
        let n = 400_000;
        let peak = (0..n)
            .map(|i| c.value(d.period * i as f64 / n as f64).abs())
            .fold(0.0, f64::max);
        // The dense grid reaches the peak to (π·40/400000)²/2 relative; never beyond it.
        assert!(peak <= amplitude * (1.0 + 1e-12), "{peak} > {amplitude}");
        assert!(peak > amplitude * (1.0 - 1e-6), "{peak} < {amplitude}");
    }
}

fn refused(result: dynstab::Result<MultisineDesign>, needles: &[&str]) {
    let e = result.unwrap_err().to_string();
    for n in needles {
        assert!(e.contains(n), "'{n}' not in: {e}");
    }
}

#[test]
fn a_bad_design_is_refused_naming_the_problem() {
    let a = [0.03];
    refused(
        design(&[Channel::Elevator], [0.1, 2.0], 0.0, &a),
        &["--period", "positive"],
    );
    refused(
        design(&[Channel::Elevator], [0.1, 2.0], f64::NAN, &a),
        &["--period"],
    );
    refused(
        design(&[Channel::Elevator], [2.0, 0.1], 20.0, &a),
        &["--band", "F_LO < F_HI"],
    );
    refused(
        design(&[Channel::Elevator], [-0.1, 2.0], 20.0, &a),
        &["--band", "0 ≤ F_LO"],
    );
    // 0.1–0.3 Hz at T = 10 s: k = 1, 2, 3; three controls need 6. The count rises where
    // k/T reaches 0.3 Hz, T = k/0.3: at k = 7 (23.3 s) the band holds k = 3 … 7, five; at
    // k = 8 (26.7 s) it holds 3 … 8, six.
    refused(
        design(&SURFACES, [0.1, 0.3], 10.0, &[0.03; 3]),
        &[
            "holds 3 harmonics",
            "at least 6",
            "period at least 26.666667 s",
        ],
    );
    refused(
        design(&SURFACES, [0.1, 2.0], 20.0, &[0.03; 2]),
        &["2 amplitudes for 3 controls"],
    );
    refused(
        design(
            &[Channel::Elevator, Channel::Elevator],
            [0.1, 2.0],
            20.0,
            &[0.03; 2],
        ),
        &["elevator is named twice"],
    );
    refused(
        design(&[Channel::Throttle], [0.1, 2.0], 20.0, &a),
        &["throttle", "surfaces"],
    );
    refused(
        design(&[Channel::Rudder], [0.1, 2.0], 20.0, &[-1.0]),
        &["rudder's amplitude"],
    );
    // dt: 2 Hz needs dt ≤ 1/(4·2) = 0.125 s.
    let d = design(&[Channel::Elevator], [0.1, 2.0], 20.0, &a).unwrap();
    let e = d.sample(0.2, 1).unwrap_err().to_string();
    assert!(
        e.contains("too coarse") && e.contains("at most 0.125000 s"),
        "{e}"
    );
    let e = d.sample(0.03, 1).unwrap_err().to_string();
    assert!(e.contains("does not divide the period"), "{e}");
    assert!(d.sample(0.125, 1).is_ok());
}

#[test]
fn the_design_is_deterministic() {
    assert_eq!(three_controls(), three_controls());
}
