//! Frequency-domain equation error: insensitive to a constant bias and a slow drift that shift
//! the time-domain estimates, and its refusals of a band the record cannot carry.

use dynstab::identify::equation_error;
use dynstab::identify::frequency::{FrequencyOptions, identify};

use crate::identify_support::{DT, add_noise, navion, simulated, structure, truth};

#[test]
fn a_bias_and_a_drift_on_alpha_leave_the_frequency_domain_estimates_inside_their_bounds() {
    let ac = navion();
    let mut r = simulated(&ac, 40.0);
    for (ch, sd) in [("ax", 0.05), ("az", 0.1), ("q", 0.001)] {
        add_noise(&mut r, ch, sd, 7);
    }
    let s = structure(&ac);
    let t = truth(&ac);
    let unbiased = identify(&r, &ac, &s, &FrequencyOptions::default()).unwrap();
    let unbiased_ee = equation_error::identify(&r, &ac, &s).unwrap();
    // 0.5° vane bias and 0.25° drift over the record.
    let t0 = r.t[0];
    let times = r.t.clone();
    for (a, ti) in r.alpha.iter_mut().zip(&times) {
        *a += 0.5f64.to_radians() + 0.25f64.to_radians() * (ti - t0) / 40.0;
    }
    let fd = identify(&r, &ac, &s, &FrequencyOptions::default()).unwrap();
    let ee = equation_error::identify(&r, &ac, &s).unwrap();
    for name in ["CL_alpha", "Cm_alpha", "CL_de", "Cm_de"] {
        let f = fd.estimate(name).unwrap();
        let e = ee.estimate(name).unwrap();
        let truth = t.get(name).unwrap();
        println!(
            "{name}: truth {truth}, frequency {:.4} ± {:.4} ({:.1} σ), equation error {:.4} ± {:.4} ({:.1} σ)",
            f.value,
            f.standard_error,
            (f.value - truth) / f.standard_error,
            e.value,
            e.standard_error,
            (e.value - truth) / e.standard_error
        );
        assert!((f.value - truth).abs() < 3.0 * f.standard_error, "{name}");
        // The bias and the drift drop out with each signal's straight line (module
        // documentation); what is left is the second-order change of the α rotation in CL, CD.
        let u = unbiased.estimate(name).unwrap();
        let u_ee = unbiased_ee.estimate(name).unwrap();
        println!(
            "  shift by the bias and drift: frequency {:.2} σ, equation error {:.2} σ",
            (f.value - u.value) / f.standard_error,
            (e.value - u_ee.value) / e.standard_error
        );
        assert!((f.value - u.value).abs() < 0.5 * f.standard_error, "{name}");
    }
    // The time domain's intercepts take the bias: CL0 shifts by −CL_alpha·b.
    let cl0 = ee.estimate("CL0").unwrap();
    let shift = -t.CL_alpha * 0.5f64.to_radians();
    println!(
        "CL0: {:.4} ± {:.4}, expected shift {shift:.4}",
        cl0.value, cl0.standard_error
    );
    assert!((cl0.value - t.CL0).abs() > 10.0 * cl0.standard_error);
    // And the drift, a regressor the time-domain model lacks, moves its CL_alpha.
    let (e, u) = (
        ee.estimate("CL_alpha").unwrap(),
        unbiased_ee.estimate("CL_alpha").unwrap(),
    );
    assert!((e.value - u.value).abs() > e.standard_error, "{e:?} {u:?}");
}

#[test]
fn bands_the_record_cannot_carry_are_refused() {
    let ac = navion();
    let r = simulated(&ac, 10.0);
    let s = structure(&ac);
    let e = identify(&r, &ac, &s, &FrequencyOptions::default())
        .unwrap_err()
        .to_string();
    // 0.1 Hz needs two cycles: 20 s.
    assert!(e.contains("too short") && e.contains("20.000 s"), "{e}");
    let above = FrequencyOptions {
        band_hz: [0.5, 30.0],
        resolution_hz: None,
    };
    let e = identify(&r, &ac, &s, &above).unwrap_err().to_string();
    assert!(
        e.contains("Nyquist") && e.contains(&format!("{:.3}", 0.5 / DT)),
        "{e}"
    );
    let inverted = FrequencyOptions {
        band_hz: [2.0, 0.5],
        resolution_hz: None,
    };
    let e = identify(&r, &ac, &s, &inverted).unwrap_err().to_string();
    assert!(e.contains("0 < low < high"), "{e}");
}
