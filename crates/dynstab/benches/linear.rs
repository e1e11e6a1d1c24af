//! Benchmarks of the linear analysis: `modes` end to end (load, trim, linearize, eigenmodes,
//! flying qualities) on a built-in aircraft, trim + modes of the nonlinear F-16, and a Bode
//! response over 1,000 frequencies.
//! Run with `cargo bench --bench linear`.

use dynstab::aircraft::{Aircraft, AircraftClass, FlightPhase};
use dynstab::flying_qualities::assess;
use dynstab::linear::transfer::log_space;
use dynstab::linear::{analyse, linearize};
use dynstab::trim::TrimTarget;

fn main() {
    divan::main();
}

/// Goal: well under 10 ms.
#[divan::bench(args = ["navion", "seed2-fighter"])]
fn modes_end_to_end(name: &str) {
    let ac = Aircraft::load_named_or_file(divan::black_box(name)).unwrap();
    let lin = linearize(&ac, &TrimTarget::level(&ac)).unwrap();
    let modes = analyse(&lin).unwrap();
    let fq = assess(&lin, &modes, AircraftClass::I, FlightPhase::B);
    divan::black_box(fq);
}

/// The nonlinear F-16 (tables, engine lag, numerical linearization about trim): trim + modes.
/// Goal: under 1 ms.
#[divan::bench]
fn f16_trim_and_modes(bencher: divan::Bencher) {
    let ac = Aircraft::load_named_or_file("f16").unwrap();
    bencher.bench(|| {
        let lin = linearize(divan::black_box(&ac), &TrimTarget::level(&ac)).unwrap();
        analyse(&lin).unwrap()
    });
}

#[divan::bench]
fn jacobian_6dof_navion(bencher: divan::Bencher) {
    let ac = Aircraft::load_named_or_file("navion").unwrap();
    let lin = linearize(&ac, &TrimTarget::level(&ac)).unwrap();
    bencher.bench(|| {
        dynstab::linear::jacobian_6dof(&ac, ac.aero.clone(), divan::black_box(&lin.trim))
    });
}

#[divan::bench]
fn bode_1000_frequencies(bencher: divan::Bencher) {
    let ac = Aircraft::load_named_or_file("navion").unwrap();
    let lin = linearize(&ac, &TrimTarget::level(&ac)).unwrap();
    let omegas = log_space(1e-3, 1e3, 1000).unwrap();
    bencher.bench(|| {
        let tf = lin.transfer_function("rudder", "beta").unwrap();
        tf.bode(divan::black_box(&omegas)).unwrap()
    });
}
