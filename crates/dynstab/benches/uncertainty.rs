//! Benchmarks of the uncertainty propagation into the modes (docs/uncertainty.md):
//! `modes --samples 10000` on the Navion (10 % standard errors on every derivative) and on
//! the UAV built from its lattice (the lattice's discretisation estimate as standard errors),
//! and the first-order spread alone. Goal: the 10,000-sample Monte Carlo under 1 s on 2 cores.
//! Run with `cargo bench --bench uncertainty`.

use dynstab::aero::DerivativeUncertainty;
use dynstab::aircraft::{Aircraft, AircraftClass, FlightPhase};
use dynstab::commands::input::AircraftInput;
use dynstab::commands::modes::{ModesOptions, UncertaintyOptions, modes_uncertainty};

fn main() {
    divan::main();
}

/// The Navion with σ = 10 % of every nonzero derivative.
fn navion() -> Aircraft {
    let mut a = Aircraft::load_named_or_file("navion").unwrap();
    let d = *a.aero.linear().unwrap();
    let mut u = DerivativeUncertainty::default();
    for n in dynstab::aero::DERIVATIVE_NAMES {
        let v = d.get(n).unwrap();
        if v != 0.0 {
            u.set(n, 0.1 * v.abs());
        }
    }
    a.uncertainty = u;
    a
}

/// The UAV of examples/uav.avl with its mass file, as `modes examples/uav.avl --mass
/// examples/uav.mass --speed 20` builds it (with the lattice's discretisation estimate as its standard
/// errors).
fn uav() -> Aircraft {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/");
    let input = AircraftInput {
        aircraft: format!("{root}uav.avl"),
        mass: Some(format!("{root}uav.mass").into()),
        speed: Some(20.0),
        ..AircraftInput::default()
    };
    input.load().unwrap().aircraft
}

fn grading() -> ModesOptions {
    ModesOptions {
        class: Some(AircraftClass::I),
        category: Some(FlightPhase::B),
    }
}

#[divan::bench(args = [1_000, 10_000], sample_count = 3)]
fn monte_carlo_navion(samples: usize) {
    let a = navion();
    let options = UncertaintyOptions {
        samples: Some(samples),
        seed: 0,
    };
    divan::black_box(modes_uncertainty(&a, &grading(), &options).unwrap());
}

#[divan::bench(sample_count = 3)]
fn monte_carlo_lattice_uav_10000() {
    let a = uav();
    let options = UncertaintyOptions {
        samples: Some(10_000),
        seed: 0,
    };
    divan::black_box(modes_uncertainty(&a, &grading(), &options).unwrap());
}

#[divan::bench]
fn first_order_navion(bencher: divan::Bencher) {
    let a = navion();
    bencher.bench(|| modes_uncertainty(&a, &grading(), &UncertaintyOptions::default()).unwrap());
}
