//! AVL export: the written file reads back (with dynstab's AVL reader) to the same geometry, for
//! every built-in and a TOML geometry; the mass file to the same mass properties. OptVL's
//! numbers on the exported files are checked in tools/crosscheck/check_avl_export.py.

use dynstab::aircraft::MassProperties;
use dynstab::geometry::{Camber, Geometry};
use dynstab::io::avl::{avl_text, mass_text, parse_avl, parse_mass};
use dynstab::io::{builtin_geometry, geometry_toml};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1.0)
}

/// Largest |dz/dx| difference between two mean lines at x = 0.05, 0.10, …, 0.95.
fn max_slope_difference(a: &Camber, b: &Camber) -> f64 {
    (1..20)
        .map(|i| i as f64 / 20.0)
        .map(|x| (a.slope(x) - b.slope(x)).abs())
        .fold(0.0, f64::max)
}

/// Mean-line slopes after export and AVL-style re-reading (heights written, slopes re-derived by
/// AVL's spline fit of the written points).
/// Measured: ≤ 3.3e-4 on the built-ins and the NACA 2412 section, 8.1e-4 on a tabulated line.
const CAMBER_SLOPE_TOL: f64 = 2e-3;

fn assert_same(a: &Geometry, b: &Geometry) {
    assert_eq!(a.surfaces.len(), b.surfaces.len());
    assert!(close(a.reference.area, b.reference.area));
    for (p, q) in a.reference.point.iter().zip(&b.reference.point) {
        assert!(close(*p, *q));
    }
    assert!(close(a.mach, b.mach) && close(a.cd_profile, b.cd_profile));
    for (s, t) in a.surfaces.iter().zip(&b.surfaces) {
        assert_eq!(s.name, t.name);
        assert_eq!((s.n_chord, s.n_span), (t.n_chord, t.n_span), "{}", s.name);
        assert_eq!(s.chord_spacing, t.chord_spacing);
        if s.n_span.is_some() {
            // The surface-level spacing only means something with a surface-level count.
            assert_eq!(s.span_spacing, t.span_spacing);
        }
        assert_eq!(
            (s.mirror_y, s.no_wake, s.no_load),
            (t.mirror_y, t.no_wake, t.no_load)
        );
        assert_eq!(s.sections.len(), t.sections.len());
        for (p, q) in s.sections.iter().zip(&t.sections) {
            for (x, y) in p.leading_edge.iter().zip(&q.leading_edge) {
                assert!(close(*x, *y), "{}", s.name);
            }
            assert!(close(p.chord, q.chord) && close(p.incidence, q.incidence));
            assert_eq!((p.n_span, p.span_spacing), (q.n_span, q.span_spacing));
            match (&p.camber, &q.camber) {
                (Camber::Naca4 { m, p: pp }, Camber::Naca4 { m: m2, p: p2 }) => {
                    assert!(close(*m, *m2) && close(*pp, *p2))
                }
                // AVL's reader keeps a mean line as slopes at its own stations (AVL's GETCAM):
                // compare the slopes dz/dx that the lattice uses, across the chord.
                (x, y) => {
                    let worst = max_slope_difference(x, y);
                    assert!(
                        worst < CAMBER_SLOPE_TOL,
                        "{}: camber slopes differ by {worst}",
                        s.name
                    );
                }
            }
            assert_eq!(p.controls.len(), q.controls.len());
            for (c, d) in p.controls.iter().zip(&q.controls) {
                assert_eq!(c.name, d.name);
                assert!(close(c.gain, d.gain) && close(c.x_hinge, d.x_hinge));
                assert_eq!(c.sign_duplicate, d.sign_duplicate);
                match (c.hinge_axis, d.hinge_axis) {
                    (Some(u), Some(v)) => {
                        u.iter().zip(&v).for_each(|(x, y)| assert!(close(*x, *y)))
                    }
                    (u, v) => assert_eq!(u, v),
                }
            }
        }
    }
}

#[test]
fn every_builtin_reads_back_to_the_same_geometry() {
    for name in builtin_geometry::NAMES {
        let g = dynstab::io::load_geometry(name).unwrap();
        let text = avl_text(&g).unwrap();
        let back = parse_avl(&text, "exported", None).unwrap();
        assert_same(&g, &back);
        // Every built-in's camber comes from NACA lines: written back as NACA lines (no dense
        // mean line), so the sections read back to the identical slope tables.
        assert!(text.contains("NACA\n"), "{name}");
        assert!(!text.contains("AIRFOIL\n"), "{name}");
        for (sa, sb) in g.surfaces.iter().zip(&back.surfaces) {
            for (a, b) in sa.sections.iter().zip(&sb.sections) {
                assert_eq!(a.camber, b.camber, "{name}: {}", sa.name);
            }
        }
    }
}

const TOML: &str = r#"
name = "Example wing"
mach = 0.1
cd_profile = 0.02
[reference]
area = 0.48
chord = 0.24
span = 2.0
point = [-0.08, 0.0, 0.0]
[[surface]]
name = "Wing"
n_chord = 8
chord_spacing = 1.0
n_span = 24
span_spacing = 1.0
mirror = true
[[surface.section]]
leading_edge = [0.0, 0.0, 0.0]
chord = 0.28
incidence_deg = 2.0
naca = "2412"
[[surface.section.control]]
name = "aileron"
x_hinge = 0.75
hinge_axis = [0.0, 1.0, 0.0]
sign_duplicate = -1.0
[[surface.section]]
leading_edge = [-0.02, 1.0, -0.05]
chord = 0.20
naca = "2412"
[[surface.section.control]]
name = "aileron"
x_hinge = 0.75
sign_duplicate = -1.0
[[surface]]
name = "Fin"
n_chord = 4
chord_spacing = 0.0
span_spacing = 0.0
[[surface.section]]
leading_edge = [-0.6, 0.0, 0.0]
chord = 0.2
n_span = 5
span_spacing = 0.0
[[surface.section.control]]
name = "rudder"
x_hinge = 0.6
[[surface.section]]
leading_edge = [-0.65, 0.0, -0.3]
chord = 0.12
[[surface.section.control]]
name = "rudder"
x_hinge = 0.6
"#;

#[test]
fn toml_geometry_reads_back_to_the_same_geometry() {
    let g = geometry_toml::parse(TOML, "test", None).unwrap();
    let text = avl_text(&g).unwrap();
    assert!(text.contains("NACA\n2412\n"));
    assert!(text.contains("YDUPLICATE\n0.0\n"));
    // Body (x, y, z) = (-X, Y, -Z): the fin tip at z = -0.3 (up) is Z = +0.3 in AVL axes.
    assert!(text.contains("0.65 0.0 0.3 0.12"), "{text}");
    let back = parse_avl(&text, "exported", None).unwrap();
    assert_same(&g, &back);
}

#[test]
fn tabulated_camber_is_written_as_its_mean_line() {
    let mut g = geometry_toml::parse(TOML, "test", None).unwrap();
    let x: Vec<f64> = (0..=20).map(|i| i as f64 / 20.0).collect();
    let z: Vec<f64> = x.iter().map(|x| 0.04 * x * (1.0 - x)).collect();
    g.surfaces[0].sections[0].camber = Camber::Table { x, z };
    let text = avl_text(&g).unwrap();
    assert!(text.contains("AIRFOIL\n"));
    let back = parse_avl(&text, "exported", None).unwrap();
    // The reader keeps AVL's slope form: the slopes must be those of the written mean line,
    // dz/dx = 0.04 (1 − 2x).
    let back_camber = &back.surfaces[0].sections[0].camber;
    assert!(
        matches!(back_camber, Camber::Slopes { .. }),
        "{back_camber:?}"
    );
    let worst = (1..20)
        .map(|i| i as f64 / 20.0)
        .map(|x| (back_camber.slope(x) - 0.04 * (1.0 - 2.0 * x)).abs())
        .fold(0.0, f64::max);
    assert!(worst < CAMBER_SLOPE_TOL, "slopes differ by {worst}");
}

#[test]
fn mass_file_reads_back_to_the_same_properties() {
    let m = MassProperties {
        mass: 12.5,
        Ixx: 1.1,
        Iyy: 2.2,
        Izz: 3.1,
        Ixz: -0.15,
        xcg: None,
    };
    let cg = [-0.08, 0.0, 0.01];
    let text = mass_text(&m, cg, 0.0254, 9.80665).unwrap();
    let back = parse_mass(&text, "exported").unwrap();
    assert!(close(back.properties.mass, m.mass));
    assert!(close(back.properties.Ixx, m.Ixx) && close(back.properties.Iyy, m.Iyy));
    assert!(close(back.properties.Izz, m.Izz) && close(back.properties.Ixz, m.Ixz));
    assert!(close(back.length_unit, 0.0254));
    // CG in metres from the geometry's origin (geometry units × Lunit).
    for (got, want) in back.cg.iter().zip(&cg) {
        assert!(close(*got, want * 0.0254), "{:?}", back.cg);
    }
    assert!(mass_text(&m, cg, 0.0, 9.8).is_err());
}
