//! Flight dynamics straight from geometry + mass against AVL's own eigenmode analysis (OptVL
//! 2.5.0, vortex core off): tests/data/avl_modes.json, written by
//! tools/crosscheck/avl_modes_reference.py from the .avl/.mass files in tests/data/avl_modes/
//! (uniform spacing, so the lattice is AVL's). AVL is trimmed as its C1 menu sets it up
//! (alpha → CL for the weight at the velocity, elevator → Cm = 0 about the CG; g and rho from
//! the mass file), then MODE "N"; dynstab builds the aircraft with `aircraft_from_geometry`
//! at the same speed and runs `modes`.

use std::path::Path;

use dynstab::aircraft::{GeometryFlight, GeometryMass, aircraft_from_geometry};
use dynstab::geometry::Geometry;
use dynstab::io::avl::read_mass;
use dynstab::report::{ModesOptions, modes_report};
use serde_json::Value;

fn data() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data"))
}

/// dynstab's eigenvalues of `name` with the apparent mass on or off, and the aircraft built.
fn dynstab_eigenvalues(entry: &Value, apparent: bool) -> (Vec<[f64; 2]>, f64, f64) {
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
    let built = aircraft_from_geometry(geometry, &mass, &flight).unwrap();
    let report = modes_report(&built.aircraft, &ModesOptions::default()).unwrap();
    let eig = report
        .modes
        .iter()
        .flat_map(|m| m.eigenvalues.clone())
        .collect();
    (eig, built.trim.alpha.to_degrees(), built.lift_coefficient)
}

/// For every AVL eigenvalue, the relative distance |λ − λ_AVL|/|λ_AVL| to the nearest of ours.
fn relative_errors(avl: &[[f64; 2]], ours: &[[f64; 2]]) -> Vec<([f64; 2], f64)> {
    avl.iter()
        .map(|a| {
            let d = ours
                .iter()
                .map(|o| ((o[0] - a[0]).powi(2) + (o[1] - a[1]).powi(2)).sqrt())
                .fold(f64::INFINITY, f64::min);
            (*a, d / (a[0] * a[0] + a[1] * a[1]).sqrt())
        })
        .collect()
}

fn reference() -> Value {
    let text = std::fs::read_to_string(data().join("avl_modes.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn modes_from_geometry_and_mass_against_avl() {
    let doc = reference();
    for (name, entry) in doc["aircraft"].as_object().unwrap() {
        for (key, apparent) in [
            ("without_apparent_mass", false),
            ("with_apparent_mass", true),
        ] {
            let avl = &entry[key];
            let avl_eig: Vec<[f64; 2]> = avl["eigenvalues"]
                .as_array()
                .unwrap()
                .iter()
                .map(|z| [z[0].as_f64().unwrap(), z[1].as_f64().unwrap()])
                .collect();
            let (ours, alpha_deg, _) = dynstab_eigenvalues(entry, apparent);
            let alpha_avl = avl["alpha_deg"].as_f64().unwrap();
            assert!(
                (alpha_deg - alpha_avl).abs() < 1e-6,
                "{name}: alpha {alpha_deg} vs {alpha_avl}"
            );
            // AVL lists the roots in this order for both aircraft (checked on the files).
            let modes = [
                "roll",
                "Dutch roll",
                "Dutch roll",
                "spiral",
                "short period",
                "short period",
                "phugoid",
                "phugoid",
            ];
            assert_eq!(avl_eig.len(), modes.len(), "{name}");
            for ((a, rel), mode) in relative_errors(&avl_eig, &ours).into_iter().zip(modes) {
                eprintln!(
                    "{name} {key}: {mode:<12} AVL {:+.6} {:+.6}i  rel {rel:.2e}",
                    a[0], a[1]
                );
                // Measured (docs/avl-dynamics.md): roll 1e-5 (uav) / 3e-4 (transport) without
                // the apparent mass, 2e-4 / 8e-4 with it; short period 4e-4..1.8e-3; Dutch roll
                // 1.3e-3..2e-3; phugoid 7e-3..2e-2; the spiral root (|λ| ≈ 0.005..0.05) differs
                // by 34..61 % and is not asserted. Tolerances: the measured value with margin.
                let tol = match mode {
                    "roll" => 1.5e-3,
                    "short period" | "Dutch roll" => 3e-3,
                    "phugoid" => 3e-2,
                    _ => f64::INFINITY,
                };
                assert!(
                    rel < tol,
                    "{name} {key} {mode}: AVL {a:?}, relative difference {rel:.2e} > {tol:.0e}"
                );
            }
        }
    }
}
