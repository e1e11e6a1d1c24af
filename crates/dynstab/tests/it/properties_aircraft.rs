//! Property tests on random valid aircraft (the Navion with its derivatives, mass and speed
//! perturbed; proptest, few cases): trim residual zero (flown from trim, nothing moves), the
//! aircraft TOML reads back as written, and Froude-similar aircraft have the same modes.

use dynstab::aircraft::Aircraft;
use dynstab::linear::{linearize::linearize, modes::analyse};
use dynstab::scenario::Scenario;
use dynstab::trim::{TrimTarget, trim};
use proptest::prelude::*;

/// A random, statically stable, trimmable variant of the Navion.
fn aircraft(f: [f64; 6]) -> Aircraft {
    let mut ac = Aircraft::load_named_or_file("navion").unwrap();
    let d = ac.aero.linear_mut().unwrap();
    for (name, factor) in [
        ("CL_alpha", f[0]),
        ("Cm_alpha", f[1]),
        ("Cm_q", f[2]),
        ("Cm_de", f[3]),
    ] {
        *d.get_mut(name).unwrap() *= factor;
    }
    ac.mass.mass *= f[4];
    ac.condition.speed *= f[5];
    ac
}

fn factors() -> impl Strategy<Value = [f64; 6]> {
    [
        0.8f64..1.2,
        0.6f64..1.4,
        0.6f64..1.4,
        0.7f64..1.3,
        0.85f64..1.15,
        0.9f64..1.2,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 10, ..ProptestConfig::default() })]

    /// Trim's residual is zero: flown from trim with no input for 5 s, the 6-DOF model keeps
    /// its angle of attack, speed and pitch rate (an independent check of the residual through
    /// the simulation's own integration; a 0.1 % mistrim would move α by ~1e-3 rad).
    #[test]
    fn flown_from_trim_nothing_moves(f in factors()) {
        let ac = aircraft(f);
        trim(&ac, &TrimTarget::level(&ac)).unwrap();
        let mut s = Scenario::new(ac);
        s.start_from_trim = true;
        s.options.duration = 5.0;
        let run = s.run().unwrap();
        let first = &run.trajectory.samples[0];
        for x in &run.trajectory.samples {
            prop_assert!((x.air.alpha - first.air.alpha).abs() < 1e-6, "alpha drifts at t = {}", x.t);
            prop_assert!((x.air.airspeed - first.air.airspeed).abs() < 1e-6 * first.air.airspeed);
            prop_assert!(x.state.q.abs() < 1e-6, "q = {} at t = {}", x.state.q, x.t);
        }
    }

    /// Writing an aircraft TOML and reading it back gives the same aircraft (its document
    /// written again is identical, and trim gives the same numbers).
    #[test]
    fn aircraft_toml_reads_back_what_was_written(f in factors()) {
        let ac = aircraft(f);
        let text = ac.to_toml_string().unwrap();
        let back = Aircraft::from_toml_str(&text, "written.toml").unwrap();
        prop_assert_eq!(&back.to_toml_string().unwrap(), &text);
        prop_assert_eq!(back.mass, ac.mass);
        prop_assert_eq!(back.reference, ac.reference);
        prop_assert_eq!(back.aero.linear(), ac.aero.linear());
        let (a, b) = (trim(&ac, &TrimTarget::level(&ac)).unwrap(), trim(&back, &TrimTarget::level(&back)).unwrap());
        prop_assert_eq!(a.alpha, b.alpha);
        prop_assert_eq!(a.elevator, b.elevator);
    }

    /// Froude similarity (unit invariance of the nondimensional derivatives): lengths × k,
    /// areas × k², mass × k³, inertias × k⁵, speed × √k at the same density and gravity keep
    /// every nondimensional group, so the damping ratios are the same and every eigenvalue
    /// scales by 1/√k.
    #[test]
    fn froude_scaled_aircraft_has_the_same_modes(f in factors(), k in 0.5f64..2.0) {
        let ac = aircraft(f);
        let mut big = ac.clone();
        big.reference.area *= k * k;
        big.reference.span *= k;
        big.reference.chord *= k;
        big.mass.mass *= k.powi(3);
        for i in [&mut big.mass.Ixx, &mut big.mass.Iyy, &mut big.mass.Izz, &mut big.mass.Ixz] {
            *i *= k.powi(5);
        }
        big.condition.speed *= k.sqrt();
        let modes = |a: &Aircraft| {
            let lin = linearize(a, &TrimTarget::level(a)).unwrap();
            analyse(&lin).unwrap().modes
        };
        let (m1, m2) = (modes(&ac), modes(&big));
        prop_assert_eq!(m1.len(), m2.len());
        for (a, b) in m1.iter().zip(&m2) {
            prop_assert_eq!(a.name, b.name);
            for (la, lb) in a.eigenvalues.iter().zip(&b.eigenvalues) {
                for c in 0..2 {
                    let want = la[c] / k.sqrt();
                    prop_assert!((lb[c] - want).abs() < 1e-5 * want.abs() + 1e-7,
                        "{:?}: {:?} vs {:?}·k^-1/2", a.name, lb, la);
                }
            }
        }
    }
}
