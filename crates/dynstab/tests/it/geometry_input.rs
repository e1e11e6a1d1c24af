//! Issue 22, items 2, 7, 11 and 21, on inputs written here: the geometry path of the flying
//! commands applies the lattice caps before building the lattice; an image plane through or
//! across a lifting surface is refused by name; the user's inertias are checked as a rigid
//! body's before the apparent inertia is added (in both directions: it can neither mask an
//! invalid tensor nor make a valid one fail); an AVL geometry runs with AVL's vortex core by
//! default, a geometry TOML with the singular kernel, and the outputs say which ran.

use std::path::{Path, PathBuf};
use std::time::Instant;

use dynstab::aero::vlm::{Condition, Options, VortexCore, analyse};
use dynstab::aircraft::{GeometryFlight, GeometryMass, MassProperties, aircraft_from_geometry};
use dynstab::commands::LimitsRequest;
use dynstab::commands::derivatives::{self, DerivativesRequest};
use dynstab::commands::input::{AircraftInput, VortexCoreChoice};
use dynstab::geometry::Geometry;
use dynstab::io::avl::parse_avl;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// An AVL file with the header symmetry line `sym` (iYsym iZsym Zsym) and the given surfaces.
fn avl(sym: &str, surfaces: &str) -> dynstab::Result<Geometry> {
    let text = format!("Images test\n0.0\n{sym}\n1.0 0.25 4.0\n0.0 0.0 0.0\n{surfaces}");
    parse_avl(&text, "images.avl", None)
}

/// A surface named `name` through the AVL-axes leading edges `sections` (chord 0.25).
fn surface(name: &str, extra: &str, sections: &[[f64; 3]]) -> String {
    let mut s = format!("SURFACE\n{name}\n4 1.0 8 1.0\n{extra}");
    for [x, y, z] in sections {
        s.push_str(&format!("SECTION\n{x} {y} {z} 0.25 0.0\n"));
    }
    s
}

fn analysed(g: &Geometry) -> dynstab::Result<dynstab::aero::vlm::Analysis> {
    let condition = Condition {
        alpha: 4f64.to_radians(),
        beta: 0.0,
        mach: 0.0,
    };
    analyse(g, &condition, &Options::default())
}

/// The error of reading or analysing a geometry (the reader validates it already).
fn refused(g: dynstab::Result<Geometry>) -> String {
    match g {
        Err(e) => {
            // The reader names the file.
            let e = e.to_string();
            assert!(e.contains("images.avl"), "{e}");
            e
        }
        Ok(g) => analysed(&g).unwrap_err().to_string(),
    }
}

/// An error with the chain of its causes, as the command line prints them.
fn chain(e: &dynstab::Error) -> String {
    let mut text = e.to_string();
    let mut cause = std::error::Error::source(e);
    while let Some(c) = cause {
        text.push_str(&format!("; caused by: {c}"));
        cause = c.source();
    }
    text
}

#[test]
fn a_wing_across_or_in_the_z_image_plane_is_refused_by_name_and_plane() {
    // Dihedral from AVL Z −0.1 to +0.1 across the ground plane Zsym = 0.
    let e = refused(avl(
        "0 1 0.0",
        &surface(
            "Wing",
            "YDUPLICATE\n0.0\n",
            &[[0.0, 0.0, -0.1], [0.0, 2.0, 0.1]],
        ),
    ));
    assert!(
        e.contains("surface 'Wing' crosses the image plane")
            && e.contains("iZsym = 1")
            && e.contains("Zsym = 0")
            && e.contains("sections 1 and 2"),
        "{e}"
    );
    // A free surface (iZsym = −1) through the wing is the same overlap.
    let e = refused(avl(
        "0 -1 0.05",
        &surface(
            "Foil",
            "",
            &[[0.0, 0.0, 0.0], [0.0, 1.0, 0.08], [0.0, 2.0, 0.1]],
        ),
    ));
    assert!(
        e.contains("'Foil' crosses") && e.contains("iZsym = -1") && e.contains("free-surface"),
        "{e}"
    );
    // A flat wing lying in the plane coincides with its image.
    let e = refused(avl(
        "0 1 0.2",
        &surface(
            "Wing",
            "YDUPLICATE\n0.0\n",
            &[[0.0, 0.0, 0.2], [0.1, 2.0, 0.2]],
        ),
    ));
    assert!(
        e.contains("surface 'Wing' lies in the image plane") && e.contains("Zsym = 0.2"),
        "{e}"
    );
}

#[test]
fn a_wing_above_the_ground_and_a_fin_standing_on_it_are_legitimate() {
    let wing = surface(
        "Wing",
        "YDUPLICATE\n0.0\n",
        &[[0.0, 0.0, 0.0], [0.0, 2.0, 0.1]],
    );
    let free = analysed(&avl("0 0 0.0", &wing).unwrap()).unwrap();
    // Ground 0.3 below the root (AVL Z up): ground effect raises the lift slope.
    let ground = analysed(&avl("0 1 -0.3", &wing).unwrap()).unwrap();
    let slope = |a: &dynstab::aero::vlm::Analysis| a.stability_axes.get("CL_alpha").unwrap();
    assert!(
        slope(&ground) > 1.01 * slope(&free) && slope(&ground) < 2.0 * slope(&free),
        "{} vs {}",
        slope(&ground),
        slope(&free)
    );
    // A fin whose root touches the plane stands on the wall: allowed, finite, its side force
    // the right sign (the image doubles it rather than overlapping it).
    let fin = surface("Fin", "", &[[0.8, 0.0, 0.0], [0.9, 0.0, 0.5]]);
    let g = avl(
        "0 1 0.0",
        &format!(
            "{}{fin}",
            surface(
                "Wing",
                "YDUPLICATE\n0.0\n",
                &[[0.0, 0.0, 0.3], [0.0, 2.0, 0.3]]
            )
        ),
    )
    .unwrap();
    let a = analysed(&g).unwrap();
    let cy_beta = a.stability_axes.get("CY_beta").unwrap();
    assert!(cy_beta.is_finite() && cy_beta < 0.0, "CY_beta {cy_beta}");
}

#[test]
fn a_surface_across_the_y_image_plane_is_refused_but_a_half_wing_touching_it_is_not() {
    let e = refused(avl(
        "1 0 0.0",
        &surface("Wing", "", &[[0.0, -2.0, 0.0], [0.0, 2.0, 0.0]]),
    ));
    assert!(
        e.contains("'Wing' crosses the image plane y = 0")
            && e.contains("iYsym = 1")
            && e.contains("wall plane"),
        "{e}"
    );
    // A YDUPLICATE copy about y = 0.1 of a panel from y = 0.15 to 0.5 runs from 0.05 to −0.3:
    // across y = 0, where the surface itself is not.
    let e = refused(avl(
        "1 0 0.0",
        &surface(
            "Wing",
            "YDUPLICATE\n0.1\n",
            &[[0.0, 0.15, 0.0], [0.0, 0.5, 0.0]],
        ),
    ));
    assert!(e.contains("'Wing' (its YDUPLICATE copy) crosses"), "{e}");
    // The half wing with its root on the plane is the usual iYsym = 1 case: twice its lift is
    // the whole wing's (within the lattice's symmetric identity).
    let half = analysed(
        &avl(
            "1 0 0.0",
            &surface("Wing", "", &[[0.0, 0.0, 0.0], [0.0, 2.0, 0.0]]),
        )
        .unwrap(),
    )
    .unwrap();
    let whole = analysed(
        &avl(
            "0 0 0.0",
            &surface(
                "Wing",
                "YDUPLICATE\n0.0\n",
                &[[0.0, 0.0, 0.0], [0.0, 2.0, 0.0]],
            ),
        )
        .unwrap(),
    )
    .unwrap();
    assert!(
        (half.totals.CL - whole.totals.CL).abs() < 1e-9 * whole.totals.CL,
        "{} vs {}",
        half.totals.CL,
        whole.totals.CL
    );
}

fn mass(ixx: f64, iyy: f64, izz: f64) -> GeometryMass {
    GeometryMass {
        properties: MassProperties {
            mass: 2.5,
            Ixx: ixx,
            Iyy: iyy,
            Izz: izz,
            Ixz: 0.0,
            xcg: None,
        },
        cg_m: [-0.06, 0.0, 0.0],
        length_unit_m: 1.0,
        gravity: None,
        density: Some(1.225),
    }
}

fn flight(apparent_mass: bool) -> GeometryFlight {
    GeometryFlight {
        speed: Some(15.0),
        lift_coefficient: None,
        altitude: 0.0,
        density: None,
        apparent_mass,
        threads: 1,
        vortex_core: VortexCore::Off,
        memory_limit: None,
        cpu_limit_s: None,
    }
}

#[test]
fn an_invalid_user_inertia_is_reported_even_where_the_apparent_inertia_would_hide_it() {
    let g = Geometry::load("uav").unwrap();
    let valid = aircraft_from_geometry(g.clone(), &mass(0.3, 0.2, 0.45), &flight(true)).unwrap();
    let ja = valid.apparent.unwrap().inertia_kg_m2;
    // Ixx + Iyy = 0.02 < 0.99·0.0205: no rigid body. The apparent inertia (≈ 0.032, 0.017,
    // 0.005 kg·m²) would make the sum pass the triangle inequalities: checked here, so the
    // test fails if the check ran after the apparent inertia was added.
    let (ixx, iyy, izz) = (0.01, 0.01, 0.0205);
    let summed = MassProperties {
        Ixx: ixx + ja[0],
        Iyy: iyy + ja[1],
        Izz: izz + ja[2],
        ..mass(ixx, iyy, izz).properties
    };
    assert!(summed.check_rigid_body().is_ok(), "{summed:?}");
    for apparent in [true, false] {
        let e = aircraft_from_geometry(g.clone(), &mass(ixx, iyy, izz), &flight(apparent))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("the mass and inertias about the CG")
                && e.contains("Ixx + Iyy ≥ Izz")
                && e.contains("no rigid body"),
            "{e}"
        );
    }
}

#[test]
fn a_valid_user_inertia_is_not_refused_because_of_the_apparent_inertia() {
    // A flat, wing-like body: Iyy + Izz = 0.41 ≥ Ixx = 0.41. The apparent inertia acts normal
    // to the wing (≈ 0.032 in Ixx, 0.017 in Iyy, 0.005 in Izz), so the sum is no rigid body's
    // (0.0266 + 0.4053 < 0.99·0.4421): before, the build failed on it.
    let g = Geometry::load("uav").unwrap();
    let built = aircraft_from_geometry(g, &mass(0.41, 0.01, 0.40), &flight(true)).unwrap();
    let terms = built.apparent.unwrap();
    let m = &built.aircraft.mass;
    assert!((m.Ixx - 0.41 - terms.inertia_kg_m2[0]).abs() < 1e-15);
    assert!((m.Iyy - 0.01 - terms.inertia_kg_m2[1]).abs() < 1e-15);
    assert!(m.check_rigid_body().is_err(), "{m:?}");
    assert!(m.check_positive().is_ok());
}

/// Writes `text` to `dir/name`.
fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// The uav with a wing of 30 × 500 panels, mirrored: 30,168 vortices.
fn big_uav(dir: &Path) -> String {
    let text = std::fs::read_to_string(repo().join("examples/uav.avl")).unwrap();
    let big = text.replacen(
        "8        1.0      24     1.0",
        "30       1.0      500    1.0",
        1,
    );
    assert_ne!(big, text, "the uav's wing panel line moved");
    write(dir, "big.avl", &big)
}

#[test]
fn a_geometry_aircraft_is_refused_by_the_lattice_caps_before_its_lattice_is_built() {
    let dir = tempfile::tempdir().unwrap();
    let input = AircraftInput {
        aircraft: big_uav(dir.path()),
        mass: Some(repo().join("examples/uav.mass")),
        speed: Some(20.0),
        ..AircraftInput::default()
    };
    let t = Instant::now();
    let e = chain(&input.load().unwrap_err());
    assert!(t.elapsed().as_secs_f64() < 10.0, "{:?}", t.elapsed());
    assert!(
        e.contains("a lattice of 30168 vortices needs about")
            && e.contains("processor time")
            && e.contains("cap of 60.0 s"),
        "{e}"
    );
    // The same message as `derivatives` gives on the same file.
    let d = derivatives::run(&DerivativesRequest {
        geometry: input.aircraft.clone(),
        ..DerivativesRequest::default()
    })
    .unwrap_err()
    .to_string();
    let tail = |s: &str| s[s.find("a lattice of").unwrap()..].to_string();
    assert_eq!(tail(&e), tail(&d));
    // A request's own caps reach the lattice: the ordinary uav within 1e-4 GiB is refused.
    let small = AircraftInput {
        aircraft: repo().join("examples/uav.avl").display().to_string(),
        ..input
    };
    let e = chain(
        &small
            .load_within(&LimitsRequest {
                max_memory: Some(1e-4),
                max_cpu: None,
            })
            .unwrap_err(),
    );
    assert!(
        e.contains("vortices needs about") && e.contains("GiB"),
        "{e}"
    );
    assert!(small.load().is_ok());
}

#[test]
fn an_avl_geometry_runs_with_avls_core_by_default_and_a_toml_one_without() {
    let uav = repo().join("examples/uav.avl").display().to_string();
    let run = |geometry: &str, core: VortexCoreChoice| {
        derivatives::run(&DerivativesRequest {
            geometry: geometry.into(),
            alpha: 2.0,
            vortex_core: core,
            ..DerivativesRequest::default()
        })
        .unwrap()
        .document
    };
    let auto = run(&uav, VortexCoreChoice::Auto);
    let avl = run(&uav, VortexCoreChoice::Avl);
    let off = run(&uav, VortexCoreChoice::Off);
    assert_eq!(auto.vortex_core, VortexCore::AVL_DEFAULT.describe());
    assert_eq!(auto.vortex_core, "AVL (Leishman R⁴, VRCOREC 0, VRCOREW 2)");
    assert_eq!(auto.body_axes["Cm_alpha"], avl.body_axes["Cm_alpha"]);
    assert_eq!(auto.static_margin, avl.static_margin);
    // The core matters at the tail (its legs pass near the wing's): well above round-off.
    let d = (auto.body_axes["Cm_alpha"] - off.body_axes["Cm_alpha"]).abs();
    assert!(d > 1e-3 * off.body_axes["Cm_alpha"].abs(), "{d}");
    // The built-in uav is the same AVL file: the same default.
    assert_eq!(run("uav", VortexCoreChoice::Auto).body_axes, auto.body_axes);
    // A geometry TOML keeps dynstab's singular kernel.
    let dir = tempfile::tempdir().unwrap();
    let toml = write(
        dir.path(),
        "wing.toml",
        "name = \"Wing\"\n[reference]\narea = 1.2\nchord = 0.3\nspan = 4.0\npoint = [-0.075, 0.0, 0.0]\n\
         [[surface]]\nname = \"Wing\"\nn_chord = 6\nn_span = 10\nmirror = true\n\
         [[surface.section]]\nleading_edge = [0.0, 0.0, 0.0]\nchord = 0.35\n\
         [[surface.section]]\nleading_edge = [-0.2, 2.0, -0.1]\nchord = 0.25\n",
    );
    let t = run(&toml, VortexCoreChoice::Auto);
    assert_eq!(t.vortex_core, "off (singular Biot–Savart)");
    assert_eq!(t.body_axes, run(&toml, VortexCoreChoice::Off).body_axes);
    // A geometry aircraft states its kernel among its notes and in `vortex_core()`.
    let loaded = AircraftInput {
        aircraft: uav,
        mass: Some(repo().join("examples/uav.mass")),
        speed: Some(15.0),
        ..AircraftInput::default()
    }
    .load()
    .unwrap();
    assert_eq!(loaded.vortex_core(), Some(VortexCore::AVL_DEFAULT));
    assert!(
        loaded
            .notes
            .iter()
            .any(|n| n == "vortex kernel: AVL (Leishman R⁴, VRCOREC 0, VRCOREW 2)"),
        "{:?}",
        loaded.notes
    );
}
