//! Time-domain equation error on simulated Navion records (identify_support): exact recovery
//! from noise-free data, the coverage of Morelli's corrected standard errors under output
//! noise, the errors-in-variables bias of noisy regressors, and the refusals.

use dynstab::identify::equation_error::{Covariance, identify, identify_with};
use dynstab::identify::frequency::{self, FrequencyOptions};
use dynstab::identify::{DEFAULT_LATERAL, DEFAULT_LONGITUDINAL, Identification};

use crate::identify_support::{
    add_coloured_noise, add_noise, mean_sd, navion, simulated, structure, truth,
};

/// |estimate − truth| over max(|truth|, 0.05): relative for the large derivatives, absolute
/// (scaled by 0.05) for the near-zero ones (Cm0 = 0, Cn_da = −0.0035).
fn worst_error(id: &Identification, truth: &dynstab::aero::LinearDerivatives) -> (String, f64) {
    id.estimates
        .iter()
        .map(|e| {
            let t = truth.get(&e.name).unwrap();
            (e.name.clone(), (e.value - t).abs() / t.abs().max(0.05))
        })
        .fold((String::new(), 0.0), |a, b| if b.1 > a.1 { b } else { a })
}

#[test]
fn noise_free_records_give_the_navion_derivatives_back() {
    let ac = navion();
    let record = simulated(&ac, 40.0);
    let s = structure(&ac);
    let t0 = std::time::Instant::now();
    let ee = identify(&record, &ac, &s).unwrap();
    let ee_time = t0.elapsed();
    let t1 = std::time::Instant::now();
    let fd = frequency::identify(&record, &ac, &s, &FrequencyOptions::default()).unwrap();
    let fd_time = t1.elapsed();
    println!(
        "40 s at 50 Hz, {} free: equation error {ee_time:?}, frequency domain {fd_time:?}",
        s.free.len()
    );
    assert_eq!(
        ee.estimates.len(),
        DEFAULT_LONGITUDINAL.len() + DEFAULT_LATERAL.len()
    );
    // The frequency domain leaves the three intercepts out, with a warning naming them.
    assert_eq!(fd.estimates.len(), ee.estimates.len() - 3);
    assert!(
        fd.warnings.iter().any(|w| w.contains("CL0, CD0, Cm0")),
        "{:?}",
        fd.warnings
    );
    let (name, worst) = worst_error(&ee, &truth(&ac));
    println!("equation error: worst {name} {worst:.2e}");
    for e in &ee.estimates {
        println!(
            "  {} {:.6} ({:.6}) ± {:.2e}",
            e.name,
            e.value,
            truth(&ac).get(&e.name).unwrap(),
            e.standard_error
        );
    }
    let (name_fd, worst_fd) = worst_error(&fd, &truth(&ac));
    println!("frequency domain: worst {name_fd} {worst_fd:.2e}");
    for e in &fd.estimates {
        println!(
            "  {} {:.6} ({:.6}) ± {:.2e}",
            e.name,
            e.value,
            truth(&ac).get(&e.name).unwrap(),
            e.standard_error
        );
    }
    // Limited by the differentiator (EE) and the trapezoidal transform's end terms (FD):
    // measured 4.9e-5 and 3.1e-5.
    assert!(worst < 1e-4, "{name}: {worst}");
    assert!(worst_fd < 1e-4, "{name_fd}: {worst_fd}");
}

/// Names of the derivatives whose coverage is counted (the navion's zero CY_p, CY_r, CY_da
/// included: their truth is 0).
fn covered(
    id: &Identification,
    truth: &dynstab::aero::LinearDerivatives,
    k: f64,
) -> (usize, usize) {
    let inside = id
        .estimates
        .iter()
        .filter(|e| (e.value - truth.get(&e.name).unwrap()).abs() <= k * e.standard_error)
        .count();
    (inside, id.estimates.len())
}

#[test]
fn corrected_standard_errors_cover_the_truth_under_output_noise() {
    let ac = navion();
    let clean = simulated(&ac, 30.0);
    let s = structure(&ac);
    let t = truth(&ac);
    let (mut inside, mut total, mut ratios) = (0, 0, Vec::new());
    let mut inside_ordinary = 0;
    let seeds = 20;
    for seed in 0..seeds {
        let mut r = clean.clone();
        // Filtered (coloured) accelerometer noise, white rate noise (differentiated into the
        // moment coefficients: blue).
        for (ch, sd) in [("ax", 0.05), ("ay", 0.05), ("az", 0.1)] {
            add_coloured_noise(&mut r, ch, sd, seed);
        }
        for (ch, sd) in [("p", 0.001), ("q", 0.001), ("r", 0.001)] {
            add_noise(&mut r, ch, sd, seed);
        }
        let corrected = identify(&r, &ac, &s).unwrap();
        let ordinary = identify_with(&r, &ac, &s, Covariance::Ordinary).unwrap();
        let (i, n) = covered(&corrected, &t, 2.0);
        inside += i;
        total += n;
        inside_ordinary += covered(&ordinary, &t, 2.0).0;
        for (c, o) in corrected.estimates.iter().zip(&ordinary.estimates) {
            ratios.push(c.standard_error / o.standard_error);
        }
    }
    let fraction = inside as f64 / total as f64;
    let fraction_ordinary = inside_ordinary as f64 / total as f64;
    println!("coverage of 2 ordinary standard errors: {fraction_ordinary:.3}");
    ratios.sort_by(f64::total_cmp);
    let median = ratios[ratios.len() / 2];
    println!(
        "coverage of 2 corrected standard errors: {fraction:.3} ({inside}/{total}); \
         corrected/ordinary ratio: min {:.2}, median {median:.2}, max {:.2}",
        ratios[0],
        ratios[ratios.len() - 1]
    );
    assert!(fraction >= 0.85, "{fraction}");
    // The filtered accelerometer noise makes the force equations' residuals low-pass: the
    // ordinary bounds are too small there, and cover the truth less often.
    assert!(ratios[ratios.len() - 1] > 1.5, "{ratios:?}");
    assert!(
        ratios[0] > 0.0,
        "a corrected variance collapsed: {ratios:?}"
    );
    assert!(
        fraction_ordinary < fraction,
        "{fraction_ordinary} vs {fraction}"
    );
}

#[test]
fn noisy_regressors_bias_the_lift_curve_slope_toward_zero() {
    // Errors in variables: noise on α attenuates CL_alpha by about σ_α²/(σ_α² + σ_n²).
    let ac = navion();
    let clean = simulated(&ac, 30.0);
    let s = structure(&ac);
    let t = truth(&ac);
    let seeds = 12;
    let mut cla = Vec::new();
    let mut cma = Vec::new();
    for seed in 0..seeds {
        let mut r = clean.clone();
        for (ch, sd) in [
            ("alpha", 0.005),
            ("beta", 0.005),
            ("p", 0.003),
            ("q", 0.003),
            ("r", 0.003),
        ] {
            add_noise(&mut r, ch, sd, 100 + seed);
        }
        let id = identify(&r, &ac, &s).unwrap();
        cla.push(id.estimate("CL_alpha").unwrap().value);
        cma.push(id.estimate("Cm_alpha").unwrap().value);
    }
    let (m_l, sd_l) = mean_sd(&cla);
    let (m_m, sd_m) = mean_sd(&cma);
    let n = seeds as f64;
    let ratio_l = (m_l - t.CL_alpha).abs() / (sd_l / n.sqrt());
    let ratio_m = (m_m - t.Cm_alpha).abs() / (sd_m / n.sqrt());
    println!(
        "CL_alpha mean {m_l:.4} (truth {}), bias/(sd/√n) = {ratio_l:.1}; Cm_alpha mean {m_m:.4} \
         (truth {}), bias/(sd/√n) = {ratio_m:.1}",
        t.CL_alpha, t.Cm_alpha
    );
    assert!(ratio_l > 2.0, "{ratio_l}");
    assert!(m_l.abs() < t.CL_alpha.abs(), "toward zero: {m_l}");
    assert!(
        ratio_m > 2.0 && m_m.abs() < t.Cm_alpha.abs(),
        "toward zero: {m_m}"
    );
}

#[test]
fn a_missing_thrust_channel_uses_the_trim_thrust_and_says_so() {
    let ac = navion();
    let mut r = simulated(&ac, 20.0);
    let s = structure(&ac);
    let with = identify(&r, &ac, &s).unwrap();
    r.thrust = None;
    let without = identify(&r, &ac, &s).unwrap();
    assert!(
        without
            .warnings
            .iter()
            .any(|w| w.contains("no thrust channel")),
        "{:?}",
        without.warnings
    );
    // The simulation held the trim thrust: the same estimates.
    for (a, b) in with.estimates.iter().zip(&without.estimates) {
        assert!(
            (a.value - b.value).abs() < 1e-9 * a.value.abs().max(1.0),
            "{}",
            a.name
        );
    }
}

#[test]
fn invalid_records_and_unexcited_controls_are_refused_by_name() {
    let ac = navion();
    let good = simulated(&ac, 10.0);
    let s = structure(&ac);
    let mut r = good.clone();
    r.q[57] = f64::NAN;
    let e = identify(&r, &ac, &s).unwrap_err().to_string();
    assert!(e.contains("'q'") && e.contains("59"), "{e}");
    let mut r = good.clone();
    r.t[30] = r.t[29];
    let e = identify(&r, &ac, &s).unwrap_err().to_string();
    assert!(e.contains("does not increase"), "{e}");
    let mut r = good.clone();
    r.t[30] += 0.3 * (r.t[31] - r.t[30]);
    let e = identify(&r, &ac, &s).unwrap_err().to_string();
    assert!(e.contains("irregular"), "{e}");
    let mut r = good.clone();
    let a0 = r.aileron[0];
    r.aileron.iter_mut().for_each(|a| *a = a0);
    let e = identify(&r, &ac, &s).unwrap_err().to_string();
    assert!(e.contains("Cl_da") && e.contains("aileron"), "{e}");
    let e = frequency::identify(&r, &ac, &s, &FrequencyOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("Cl_da"), "{e}");
}
