//! Propagation of the derivatives' standard errors into the modes (linear::uncertainty,
//! `modes --samples`), against independent computations: central finite differences of the
//! eigenvalues themselves, a Monte Carlo counted here, and the samples' own statistics.

use dynstab::aero::DerivativeUncertainty;
use dynstab::aircraft::{Aircraft, AircraftClass, FlightPhase};
use dynstab::commands::modes::{ModesOptions, UncertaintyOptions, modes_report, modes_uncertainty};
use dynstab::linear::uncertainty::{eigen_sensitivities, first_order, sample_aircraft};
use dynstab::linear::{ModeName, analyse, linearize};
use dynstab::trim::TrimTarget;
use nalgebra::Complex;

/// Every nonzero derivative of the aircraft's linear model with σ = `relative`·|value|.
fn with_relative_errors(name: &str, relative: f64) -> Aircraft {
    let mut a = Aircraft::load_named_or_file(name).unwrap();
    let d = *a.aero.linear().unwrap();
    let mut u = DerivativeUncertainty::default();
    for n in dynstab::aero::DERIVATIVE_NAMES {
        let v = d.get(n).unwrap();
        if v != 0.0 {
            u.set(n, relative * v.abs());
        }
    }
    a.uncertainty = u;
    a
}

/// The eigenvalue of mode `name` nearest `near` in the aircraft's modes.
fn eigenvalue(a: &Aircraft, name: ModeName, near: Complex<f64>) -> Complex<f64> {
    let lin = linearize(a, &TrimTarget::level(a)).unwrap();
    let an = analyse(&lin).unwrap();
    let m = an.mode(name).unwrap();
    m.eigenvalues
        .iter()
        .map(|e| Complex::new(e[0], e[1]))
        .min_by(|x, y| (x - near).norm().total_cmp(&(y - near).norm()))
        .unwrap()
}

#[test]
fn eigenvalue_sensitivities_equal_central_differences_of_the_eigenvalues() {
    for name in ["navion", "seed2-fighter"] {
        let a = with_relative_errors(name, 0.1);
        let target = TrimTarget::level(&a);
        let lin = linearize(&a, &target).unwrap();
        let an = analyse(&lin).unwrap();
        let sens = eigen_sensitivities(&a, &target, &an, &lin).unwrap();
        let mut checked = 0;
        for (mode, (mname, grads)) in an.modes.iter().zip(&sens.modes) {
            assert_eq!(mode.name, *mname);
            for (e, g) in mode.eigenvalues.iter().zip(grads) {
                let lam = Complex::new(e[0], e[1]);
                // The largest |∂λ/∂p|·σ of this eigenvalue: the scale the errors are relative to
                // (a derivative of the other axis has ∂λ/∂p = 0 exactly in the decoupled model).
                let scale = g
                    .iter()
                    .zip(&sens.derivatives)
                    .map(|(gi, d)| gi.norm() * d.standard_error)
                    .fold(0.0, f64::max);
                for (gi, d) in g.iter().zip(&sens.derivatives) {
                    // The independent answer: λ itself at p ± h, h = 1e-4·|p| (a step 10× smaller
                    // than the one the sensitivity's ∂A/∂p uses).
                    let h = 1e-4 * d.value.abs();
                    let mut plus = a.clone();
                    let mut minus = a.clone();
                    *plus.aero.linear_mut().unwrap().get_mut(&d.name).unwrap() += h;
                    *minus.aero.linear_mut().unwrap().get_mut(&d.name).unwrap() -= h;
                    let fd = (eigenvalue(&plus, mode.name, lam)
                        - eigenvalue(&minus, mode.name, lam))
                        / (2.0 * h);
                    let err = (gi - fd).norm() * d.standard_error;
                    assert!(
                        err <= 1e-6 * scale.max(1e-300),
                        "{name} {:?} λ = {lam:.5}: ∂λ/∂{} = {gi:.8e} vs {fd:.8e} (σ·error {err:.2e}, scale {scale:.2e})",
                        mode.name,
                        d.name
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 100, "{name}: {checked} sensitivities checked");
    }
}

#[test]
fn first_order_standard_deviations_agree_with_a_monte_carlo_for_small_errors() {
    // 1 % standard errors on every derivative of the Navion: the modes move by ~1 %, where
    // first order is accurate; 10⁴ samples give σ to √(1/(2·10⁴)) = 0.7 % (1σ).
    let a = with_relative_errors("navion", 0.01);
    let u = modes_uncertainty(
        &a,
        &ModesOptions::default(),
        &UncertaintyOptions {
            samples: Some(10_000),
            seed: 11,
        },
    )
    .unwrap()
    .unwrap();
    let fo = u.first_order.unwrap();
    let mc = u.monte_carlo.unwrap();
    assert_eq!(mc.failed, 0);
    let mut compared = 0;
    for (f, m) in fo.iter().zip(&mc.modes) {
        assert_eq!(f.mode, m.mode);
        assert_eq!(m.samples, 10_000, "{:?} changed form", m.mode);
        for q in ["natural_frequency_rad_s", "damping_ratio"] {
            let (Some(fq), Some(mq)) =
                (f.quantity(q), m.quantities.iter().find(|x| x.quantity == q))
            else {
                continue;
            };
            let ratio = fq.standard_deviation / mq.standard_deviation;
            assert!(
                (ratio - 1.0).abs() < 0.05,
                "{:?} {q}: first order σ {:.4e} vs Monte Carlo {:.4e}",
                f.mode,
                fq.standard_deviation,
                mq.standard_deviation
            );
            // The mean of a small symmetric perturbation is the nominal to well within σ.
            assert!((mq.mean - fq.value).abs() < 0.1 * mq.standard_deviation + 1e-12);
            compared += 1;
        }
    }
    // Short period, phugoid and Dutch roll: ωn and ζ each.
    assert_eq!(compared, 6);
}

/// The largest |σ_first-order/σ_MonteCarlo − 1| over the modes' ωn and ζ, with every
/// derivative's standard error `relative`·|value|.
fn worst_first_order_error(relative: f64, samples: usize) -> f64 {
    let a = with_relative_errors("navion", relative);
    let u = modes_uncertainty(
        &a,
        &ModesOptions::default(),
        &UncertaintyOptions {
            samples: Some(samples),
            seed: 5,
        },
    )
    .unwrap()
    .unwrap();
    let fo = u.first_order.unwrap();
    let mc = u.monte_carlo.unwrap();
    fo.iter()
        .zip(&mc.modes)
        .flat_map(|(f, m)| {
            ["natural_frequency_rad_s", "damping_ratio"].map(|q| {
                match (f.quantity(q), m.quantities.iter().find(|x| x.quantity == q)) {
                    (Some(fq), Some(mq)) => {
                        (fq.standard_deviation / mq.standard_deviation - 1.0).abs()
                    }
                    _ => 0.0,
                }
            })
        })
        .fold(0.0, f64::max)
}

#[test]
fn first_order_stops_being_adequate_for_large_errors() {
    // Where first order stops: the worst ωn/ζ σ error against 4,000 samples (sampling error
    // of σ ≈ 1.1 % at 1σ) as every derivative's standard error grows.
    let levels = [0.05, 0.1, 0.2, 0.3, 0.4];
    let worst: Vec<f64> = levels
        .iter()
        .map(|&r| worst_first_order_error(r, 4_000))
        .collect();
    eprintln!("relative standard error → worst first-order σ error: {levels:?} → {worst:.3?}");
    // Measured: 1.6, 1.8, 4.7, 12.8, 25.9 %: on the Navion first order is adequate (5 %) up
    // to ~20 % standard errors on every derivative and not beyond.
    assert!(worst[0] < 0.05 && worst[1] < 0.05, "{worst:?}");
    assert!(worst[3] > 0.05 && worst[4] > 0.05, "{worst:?}");
}

#[test]
fn level_probabilities_match_a_count_of_the_same_samples() {
    let a = with_relative_errors("navion", 0.1);
    let (samples, seed) = (300, 42);
    let options = ModesOptions {
        class: Some(AircraftClass::I),
        category: Some(FlightPhase::B),
    };
    let u = modes_uncertainty(
        &a,
        &options,
        &UncertaintyOptions {
            samples: Some(samples),
            seed,
        },
    )
    .unwrap()
    .unwrap();
    let mc = u.monte_carlo.unwrap();
    let levels = mc.levels.clone().unwrap();
    // The independent count: the same draws, each run through the ordinary modes document.
    let drawn = sample_aircraft(&a, samples, seed).unwrap();
    let graded: Vec<_> = drawn
        .iter()
        .map(|s| modes_report(s, &options).unwrap().flying_qualities.unwrap())
        .collect();
    for p in &levels {
        let mut counts = [0usize; 4];
        let mut present = 0;
        for g in &graded {
            let level = if p.mode == "all" {
                g.modes.iter().map(|q| q.level).max()
            } else {
                g.modes.iter().find(|q| q.mode == p.mode).map(|q| q.level)
            };
            if let Some(l) = level {
                counts[usize::from(l.number() - 1)] += 1;
                present += 1;
            }
        }
        assert_eq!(p.samples, present, "{}", p.mode);
        for (k, count) in counts.iter().enumerate() {
            assert_eq!(
                p.probabilities[k],
                *count as f64 / present as f64,
                "{} L{}",
                p.mode,
                k + 1
            );
        }
        assert!((p.probabilities.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }
    // Reproducible by seed, different with another.
    let again = modes_uncertainty(
        &a,
        &options,
        &UncertaintyOptions {
            samples: Some(samples),
            seed,
        },
    )
    .unwrap()
    .unwrap()
    .monte_carlo
    .unwrap();
    assert_eq!(again, mc);
    let other = modes_uncertainty(
        &a,
        &options,
        &UncertaintyOptions {
            samples: Some(samples),
            seed: seed + 1,
        },
    )
    .unwrap()
    .unwrap()
    .monte_carlo
    .unwrap();
    assert_ne!(other.modes, mc.modes);
}

#[test]
fn the_monte_carlo_does_not_depend_on_the_thread_count() {
    let a = with_relative_errors("navion", 0.05);
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                modes_uncertainty(
                    &a,
                    &ModesOptions::default(),
                    &UncertaintyOptions {
                        samples: Some(64),
                        seed: 3,
                    },
                )
                .unwrap()
                .unwrap()
            })
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn correlated_derivatives_add_their_covariance_to_the_variance() {
    // σ² of ζ with ρ(Cn_r, Cn_beta) = ±0.8 against ρ = 0: g'Σg by hand from the gradients.
    let base = |rho: f64| {
        let mut a = Aircraft::load_named_or_file("navion").unwrap();
        a.uncertainty.set("Cn_r", 0.01);
        a.uncertainty.set("Cn_beta", 0.005);
        if rho != 0.0 {
            a.uncertainty.set_correlation("Cn_r", "Cn_beta", rho);
        }
        let t = TrimTarget::level(&a);
        let lin = linearize(&a, &t).unwrap();
        let an = analyse(&lin).unwrap();
        first_order(&a, &t, &an, &lin).unwrap()
    };
    let zeta = |spread: &Vec<dynstab::linear::uncertainty::ModeSpread>| {
        spread
            .iter()
            .find(|m| m.mode == ModeName::DutchRoll)
            .unwrap()
            .quantity("damping_ratio")
            .unwrap()
            .clone()
    };
    let z0 = zeta(&base(0.0));
    let g = |q: &dynstab::linear::uncertainty::QuantitySpread, n: &str| {
        q.shares
            .iter()
            .find(|s| s.derivative == n)
            .unwrap()
            .gradient
    };
    let (gr, gb) = (g(&z0, "Cn_r"), g(&z0, "Cn_beta"));
    for rho in [0.8, -0.8] {
        let z = zeta(&base(rho));
        let by_hand =
            (gr * gr * 1e-4 + gb * gb * 2.5e-5 + 2.0 * rho * gr * gb * 0.01 * 0.005).sqrt();
        assert!(
            (z.standard_deviation - by_hand).abs() < 1e-12 * by_hand,
            "ρ = {rho}"
        );
        // Shares add up to one.
        assert!((z.shares.iter().map(|s| s.share).sum::<f64>() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn samples_without_uncertainty_or_out_of_range_are_refused() {
    let a = Aircraft::load_named_or_file("navion").unwrap();
    let none =
        modes_uncertainty(&a, &ModesOptions::default(), &UncertaintyOptions::default()).unwrap();
    assert!(none.is_none());
    let e = modes_uncertainty(
        &a,
        &ModesOptions::default(),
        &UncertaintyOptions {
            samples: Some(10),
            seed: 0,
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("[aero.uncertainty]"), "{e}");
    let b = with_relative_errors("navion", 0.01);
    for n in [0, 1, 2_000_000] {
        let e = modes_uncertainty(
            &b,
            &ModesOptions::default(),
            &UncertaintyOptions {
                samples: Some(n),
                seed: 0,
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("--samples"), "{e}");
    }
}
