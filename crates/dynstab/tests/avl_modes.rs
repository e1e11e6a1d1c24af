//! Flight dynamics straight from geometry + mass against AVL's own eigenmode analysis (OptVL
//! 2.5.0, vortex core off): tests/data/avl_modes.json, written by
//! tools/crosscheck/avl_modes_reference.py from the .avl/.mass files in tests/data/avl_modes/
//! (uniform spacing, so the lattice is AVL's). AVL is trimmed as its C1 menu sets it up
//! (alpha → CL for the weight at the velocity, elevator → Cm = 0 about the CG; g and rho from
//! the mass file), then MODE "N", with the run case's elevation (pitch angle θ0) left at AVL's
//! default 0 and again set to the trimmed α (level flight). dynstab builds the aircraft with
//! `aircraft_from_geometry` at the same speed and takes its eigenvalues two ways: AVL's system
//! (`avl_linearization`, `dynstab modes --linearization avl`) and dynstab's own level-flight
//! linearization (`dynstab modes`).

use std::path::Path;

use dynstab::aircraft::{GeometryAircraft, GeometryFlight, GeometryMass, aircraft_from_geometry};
use dynstab::geometry::Geometry;
use dynstab::io::avl::read_mass;
use dynstab::linear::{ModeName, analyse, avl_linearization};
use dynstab::report::{ModesOptions, modes_report};
use serde_json::Value;

fn data() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data"))
}

/// The aircraft of `entry` built from its geometry and mass, with the apparent mass on or off.
fn build(entry: &Value, apparent: bool) -> GeometryAircraft {
    let dir = data().join("avl_modes");
    let geometry = Geometry::load(
        dir.join(entry["geometry"].as_str().unwrap())
            .to_str()
            .unwrap(),
    )
    .unwrap();
    let m = read_mass(&dir.join(entry["mass"].as_str().unwrap())).unwrap();
    let mass = GeometryMass {
        properties: m.properties,
        cg_m: m.cg,
        length_unit_m: m.length_unit,
        gravity: m.gravity,
        density: m.density,
    };
    let flight = GeometryFlight {
        speed: entry["velocity_m_s"].as_f64(),
        lift_coefficient: None,
        altitude: 0.0,
        density: None,
        apparent_mass: apparent,
        threads: 1,
    };
    aircraft_from_geometry(geometry, &mass, &flight).unwrap()
}

/// Named eigenvalues [re, im] of dynstab's level-flight linearization (`dynstab modes`).
fn level_modes(built: &GeometryAircraft) -> Vec<(ModeName, [f64; 2])> {
    let report = modes_report(&built.aircraft, &ModesOptions::default()).unwrap();
    named(&report.modes)
}

/// Named eigenvalues of AVL's system at pitch angle `elevation` (rad).
fn avl_system_modes(built: &GeometryAircraft, elevation: f64) -> Vec<(ModeName, [f64; 2])> {
    let lin = avl_linearization(built, elevation).unwrap();
    named(&analyse(&lin).unwrap().modes)
}

fn named(modes: &[dynstab::linear::Mode]) -> Vec<(ModeName, [f64; 2])> {
    modes
        .iter()
        .flat_map(|m| m.eigenvalues.iter().map(|z| (m.name, *z)))
        .collect()
}

/// For every AVL eigenvalue: the nearest of ours, its mode, and |λ − λ_AVL|/|λ_AVL|.
fn compare(avl: &Value, ours: &[(ModeName, [f64; 2])]) -> Vec<(ModeName, [f64; 2], f64)> {
    let avl: Vec<[f64; 2]> = avl["eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .map(|z| [z[0].as_f64().unwrap(), z[1].as_f64().unwrap()])
        .collect();
    assert_eq!(avl.len(), 8, "AVL gives the 8 rigid-body roots");
    assert_eq!(ours.len(), 8);
    avl.iter()
        .map(|a| {
            let dist = |o: &[f64; 2]| ((o[0] - a[0]).powi(2) + (o[1] - a[1]).powi(2)).sqrt();
            let (name, z) = ours
                .iter()
                .min_by(|x, y| dist(&x.1).total_cmp(&dist(&y.1)))
                .unwrap();
            (*name, *a, dist(z) / (a[0] * a[0] + a[1] * a[1]).sqrt())
        })
        .collect()
}

fn reference() -> Value {
    let text = std::fs::read_to_string(data().join("avl_modes.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// The (key, apparent mass, level) combinations recorded for each aircraft.
const CASES: [(&str, bool, bool); 4] = [
    ("without_apparent_mass", false, false),
    ("with_apparent_mass", true, false),
    ("level_without_apparent_mass", false, true),
    ("level_with_apparent_mass", true, true),
];

#[test]
fn avls_system_from_geometry_and_mass_gives_avls_eigenvalues() {
    let doc = reference();
    for (name, entry) in doc["aircraft"].as_object().unwrap() {
        for (key, apparent, level) in CASES {
            let avl = &entry[key];
            let built = build(entry, apparent);
            let alpha_avl = avl["alpha_deg"].as_f64().unwrap();
            assert!(
                (built.trim.alpha.to_degrees() - alpha_avl).abs() < 1e-6,
                "{name}: alpha {} vs {alpha_avl}",
                built.trim.alpha.to_degrees()
            );
            let elevation = avl["elevation_deg"].as_f64().unwrap().to_radians();
            assert_eq!(elevation != 0.0, level);
            let ours = avl_system_modes(&built, elevation);
            for (mode, a, rel) in compare(avl, &ours) {
                eprintln!(
                    "{name} {key}: {:<12} AVL {:+.6} {:+.6}i  rel {rel:.2e}",
                    mode.as_str(),
                    a[0],
                    a[1]
                );
                // Issue 10: every mode, the spiral included, within 1e-3 of AVL's. Measured:
                // lateral 1e-9..1.4e-7 (the same lattice, the same equations); short period
                // 5.6e-5..1.1e-4 and phugoid 1.2e-4..5.4e-4, the drag polar's share (dynstab's
                // Trefftz-plane polar against AVL's near-field drag, docs/avl-modes.md).
                let tol = match mode {
                    ModeName::ShortPeriod | ModeName::Phugoid => 1e-3,
                    _ => 1e-6,
                };
                assert!(
                    rel < tol,
                    "{name} {key} {mode:?}: AVL {a:?}, relative difference {rel:.2e} > {tol:.0e}"
                );
            }
        }
    }
}

#[test]
fn dynstabs_level_flight_modes_against_avl_at_level_elevation() {
    // dynstab's own linearization (thrust along body x balancing the drag, the apparent mass
    // as α̇ lift and added inertia) against AVL's system with θ0 = α0: the same reference
    // state, so what is left is the physics each leaves out (docs/avl-modes.md).
    let doc = reference();
    for (name, entry) in doc["aircraft"].as_object().unwrap() {
        for (key, apparent, level) in CASES {
            if !level {
                continue;
            }
            let ours = level_modes(&build(entry, apparent));
            for (mode, a, rel) in compare(&entry[key], &ours) {
                eprintln!(
                    "{name} {key} (dynstab level): {:<12} AVL {:+.6} {:+.6}i  rel {rel:.2e}",
                    mode.as_str(),
                    a[0],
                    a[1]
                );
                // Measured: roll, Dutch roll, short period 3e-6..1.1e-3, phugoid 2.3e-4..9.3e-4,
                // spiral 2.9e-4..4.8e-3 (dynstab trims with thrust along body x, 0.01 deg
                // below the lattice's alpha on the transport, and leaves out AVL's weight of
                // the apparent mass, its fin side-force mass and its M_zz·W0 couplings).
                let tol = match mode {
                    ModeName::Spiral => 1e-2,
                    _ => 2e-3,
                };
                assert!(rel < tol, "{name} {key} {mode:?}: {rel:.2e} > {tol:.0e}");
            }
        }
    }
}

#[test]
fn apparent_mass_off_reproduces_the_previous_modes() {
    // dynstab's level-flight modes with the apparent mass off, as `dynstab modes ... --apparent-mass
    // off` printed them before AVL's system was added (commit 7ebe996): the geometry path without
    // apparent mass is unchanged.
    let before: [(&str, [[f64; 2]; 5]); 2] = [
        (
            "uav",
            [
                [-12.237947765780028, 10.594160745640615],
                [-0.0036386994774932763, 0.6815958183933482],
                [-1.3020438132688836, 5.631021914522455],
                [-15.763373668827477, 0.0],
                [0.06492896336197697, 0.0],
            ],
        ),
        (
            "transport",
            [
                [-0.6097892484858907, 0.825382425273018],
                [4.2517028665898105e-05, 0.07521393540540534],
                [-0.05237515602237759, 0.9677613830653147],
                [-1.4724401753938559, 0.0],
                [-0.002314290462680692, 0.0],
            ],
        ),
    ];
    let doc = reference();
    for (name, expected) in before {
        let ours = level_modes(&build(&doc["aircraft"][name], false));
        let order = [
            ModeName::ShortPeriod,
            ModeName::Phugoid,
            ModeName::DutchRoll,
            ModeName::Roll,
            ModeName::Spiral,
        ];
        for (mode, z) in order.into_iter().zip(expected) {
            let (_, got) = ours
                .iter()
                .find(|(m, e)| *m == mode && e[1] >= 0.0)
                .unwrap();
            let rel = ((got[0] - z[0]).powi(2) + (got[1] - z[1]).powi(2)).sqrt()
                / (z[0] * z[0] + z[1] * z[1]).sqrt();
            assert!(rel < 1e-9, "{name} {mode:?}: {got:?} vs {z:?}");
        }
    }
}
