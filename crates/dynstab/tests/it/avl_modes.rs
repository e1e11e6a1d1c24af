//! Flight dynamics straight from geometry + mass against AVL's own eigenmode analysis (OptVL
//! 2.5.0, vortex core off): tests/data/avl_modes.json, written by
//! tools/crosscheck/avl_modes_reference.py from the .avl/.mass files in tests/data/avl_modes/
//! and AVL's own plane.avl / plane.mass (English units, AVL's sine spanwise spacing;
//! tests/data/avl). AVL is trimmed as its C1 menu sets it up
//! (alpha → CL for the weight at the velocity, elevator → Cm = 0 about the CG; g and rho from
//! the mass file), then MODE "N", with the run case's elevation (pitch angle θ0) left at AVL's
//! default 0 and again set to the trimmed α (level flight). dynstab builds the aircraft with
//! `aircraft_from_geometry` at the same speed and takes its eigenvalues two ways: AVL's system
//! (`avl_linearization`, `dynstab modes --linearization avl`) and dynstab's own level-flight
//! linearization (`dynstab modes`).

use std::path::Path;

use dynstab::aero::vlm::VortexCore;
use dynstab::aircraft::{GeometryAircraft, GeometryFlight, GeometryMass, aircraft_from_geometry};
use dynstab::commands::modes::{ModesOptions, modes_report};
use dynstab::geometry::Geometry;
use dynstab::io::avl::read_mass;
use dynstab::linear::{ModeName, analyse, avl_linearization};
use serde_json::Value;

fn data() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data"))
}

/// The geometry file of a reference `entry` (relative to tests/data/avl_modes).
fn geometry_of(entry: &Value) -> Geometry {
    let path = data()
        .join("avl_modes")
        .join(entry["geometry"].as_str().unwrap());
    Geometry::load(path.to_str().unwrap()).unwrap()
}

/// The aircraft of `entry` built from its geometry and mass, with the apparent mass on or off.
fn build(entry: &Value, apparent: bool) -> GeometryAircraft {
    build_with(entry, apparent, VortexCore::Off)
}

/// [`build`] with the lattice's vortex kernel `core`.
fn build_with(entry: &Value, apparent: bool, core: VortexCore) -> GeometryAircraft {
    let geometry = geometry_of(entry);
    let m = read_mass(
        &data()
            .join("avl_modes")
            .join(entry["mass"].as_str().unwrap()),
    )
    .unwrap();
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
        vortex_core: core,
        memory_limit: None,
        cpu_limit_s: None,
    };
    aircraft_from_geometry(geometry, &mass, &flight).unwrap()
}

/// Named eigenvalues [re, im] of dynstab's level-flight linearization (`dynstab modes`).
fn level_modes(built: &GeometryAircraft) -> Vec<(ModeName, [f64; 2])> {
    level_modes_of(&built.aircraft)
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
fn avls_vortex_core_gives_avls_eigenvalues_with_its_core() {
    // `--vortex-core avl` against AVL with its default core (VRCOREW = 2), apparent mass on,
    // elevation 0: the same tolerances as with the core off. The core moves the roots (the
    // plane's Dutch roll by 8 %, the uav's short period by 4e-3), so this is not the core-off
    // comparison again.
    let doc = reference();
    for (name, entry) in doc["aircraft"].as_object().unwrap() {
        let avl = &entry["core_with_apparent_mass"];
        let built = build_with(entry, true, VortexCore::AVL_DEFAULT);
        assert!(
            built
                .notes
                .iter()
                .any(|n| n.starts_with("vortex kernel: AVL"))
        );
        let ours = avl_system_modes(&built, 0.0);
        let off = &entry["with_apparent_mass"];
        for ((mode, a, rel), (_, b, _)) in compare(avl, &ours).into_iter().zip(compare(off, &ours))
        {
            eprintln!(
                "{name} core: {:<12} AVL {:+.6} {:+.6}i  rel {rel:.2e} (core-off root {:+.6} {:+.6}i)",
                mode.as_str(),
                a[0],
                a[1],
                b[0],
                b[1]
            );
            let tol = match mode {
                ModeName::ShortPeriod | ModeName::Phugoid => 1e-3,
                _ => 1e-6,
            };
            assert!(rel < tol, "{name} core {mode:?}: {rel:.2e} > {tol:.0e}");
        }
    }
}

#[test]
fn dynstabs_level_flight_modes_against_avl_at_level_elevation() {
    // dynstab's own linearization (thrust along body x balancing the drag, the apparent mass
    // as α̇ lift and added inertia) against AVL's system with θ0 = α0: the same reference
    // state, so what is left is the physics each leaves out (docs/avl-modes.md).
    let mut failures = Vec::new();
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
                // Measured on the five aircraft: roll, Dutch roll, short period 1e-6..1.1e-3,
                // phugoid 2.3e-4..1.8e-3, spiral 8e-5..7.9e-3 (dynstab trims with thrust along
                // body x, 0.01 deg below the lattice's alpha on the transport, and leaves out
                // AVL's weight of the apparent mass, its fin side-force mass and its M_zz·W0
                // couplings). The fin's side-force mass M_a,yy (a β̇ term dynstab's rigid body
                // does not have) moves the Dutch roll of the light gliders most: 2.7e-3
                // (supra0) and 3.5e-3 (allegro) with the apparent mass on, 3e-5 without.
                let tol = match mode {
                    ModeName::Spiral => 1e-2,
                    ModeName::DutchRoll if apparent => 5e-3,
                    _ => 2e-3,
                };
                if rel >= tol {
                    failures.push(format!("{name} {key} {mode:?}: {rel:.2e} > {tol:.0e}"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn apparent_mass_off_reproduces_the_previous_modes() {
    // With the apparent mass off the geometry path is the aircraft-file path it replaced
    // (`derivatives --write-aero`, then `modes` on the file): the aircraft written to TOML and
    // read back has the same modes, and it carries no apparent-mass term. Before AVL's system
    // was added (commit 7ebe996) `dynstab modes uav-uniform.avl --mass uav.mass --airspeed 15
    // --apparent-mass off` gave the spiral +0.064929 1/s and the phugoid −0.003639 ± 0.681596i;
    // they are asserted loosely (1e-4), so that lattice work on these files shows up here only
    // if it moves them.
    let doc = reference();
    for (name, entry) in doc["aircraft"].as_object().unwrap() {
        let built = build(entry, false);
        assert!(built.apparent.is_none());
        let lin = built.aircraft.aero.linear().unwrap();
        assert_eq!(lin.CL_alphadot, 0.0);
        let text = built.aircraft.to_toml_string().unwrap();
        let file = dynstab::aircraft::Aircraft::from_toml_str(&text, name).unwrap();
        // The mass file's g (9.81 m/s², or plane.mass's 32.18 ft/s²) travels in the file.
        assert_eq!(file.gravity, built.aircraft.gravity);
        let (a, b) = (level_modes(&built), level_modes_of(&file));
        for ((ma, za), (mb, zb)) in a.iter().zip(&b) {
            assert_eq!(ma, mb);
            let scale = (za[0] * za[0] + za[1] * za[1]).sqrt();
            assert!(
                ((za[0] - zb[0]).powi(2) + (za[1] - zb[1]).powi(2)).sqrt() < 1e-12 * scale,
                "{name} {ma:?}: {za:?} vs {zb:?}"
            );
        }
        if name == "uav" {
            let find = |m: ModeName| a.iter().find(|(n, z)| *n == m && z[1] >= 0.0).unwrap().1;
            let close = |z: [f64; 2], w: [f64; 2]| {
                ((z[0] - w[0]).powi(2) + (z[1] - w[1]).powi(2)).sqrt()
                    < 1e-4 * (w[0] * w[0] + w[1] * w[1]).sqrt()
            };
            assert!(close(find(ModeName::Spiral), [0.06492896336197697, 0.0]));
            assert!(close(
                find(ModeName::Phugoid),
                [-0.0036386994774932763, 0.6815958183933482]
            ));
        }
    }
}

fn level_modes_of(aircraft: &dynstab::aircraft::Aircraft) -> Vec<(ModeName, [f64; 2])> {
    named(
        &modes_report(aircraft, &ModesOptions::default())
            .unwrap()
            .modes,
    )
}

#[test]
fn apparent_mass_tensors_are_avls() {
    // AVL's APPGET tensors per unit density (AMASS, AINER in AVL axes X aft, Y right, Z up, in
    // the mass file's length unit: Lunit's number, cubed and to the fifth), against dynstab's in
    // body axes: the rotation by π about y keeps xx, yy, zz, xz and flips xy, yz. plane.avl has
    // AVL's sine spacing on its wing, so the strips' reference lines are off their mid-spans.
    let doc = reference();
    for (name, entry) in doc["aircraft"].as_object().unwrap() {
        let geometry = geometry_of(entry);
        let mass_path = data()
            .join("avl_modes")
            .join(entry["mass"].as_str().unwrap());
        let mass_text = std::fs::read_to_string(mass_path).unwrap();
        let lunit: f64 = mass_text
            .lines()
            .find_map(|l| l.trim().strip_prefix("Lunit"))
            .and_then(|v| v.trim_start_matches([' ', '=']).split_whitespace().next())
            .unwrap()
            .parse()
            .unwrap();
        let lattice = dynstab::geometry::Lattice::build(&geometry).unwrap();
        let ours = dynstab::aircraft::apparent_mass::apparent_mass(&lattice, lunit);
        let avl = &entry["with_apparent_mass"];
        for (ours, key) in [
            (ours.mass_per_density, "amass_per_density_avl_axes"),
            (ours.inertia_per_density, "ainer_per_density_avl_axes"),
        ] {
            let a = |k: usize, l: usize| avl[key][k][l].as_f64().unwrap();
            let scale = (0..3).map(|k| a(k, k).abs()).fold(0.0, f64::max);
            for (k, row) in ours.iter().enumerate() {
                for (l, value) in row.iter().enumerate() {
                    let sign = if (k == 1) != (l == 1) { -1.0 } else { 1.0 };
                    let d = (value - sign * a(k, l)).abs();
                    assert!(
                        d < 1e-10 * scale,
                        "{name} {key}[{k}][{l}]: dynstab {value} AVL {}",
                        sign * a(k, l)
                    );
                }
            }
        }
    }
}
