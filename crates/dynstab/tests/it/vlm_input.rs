//! Geometry input: AVL and TOML files, mass files, and the errors bad input must give.

use dynstab::aero::vlm::{Condition, Options, analyse, table_map};
use dynstab::geometry::Camber;
use dynstab::io::avl::{parse_avl, parse_mass};
use dynstab::io::geometry_toml;

/// A file written the way AVL users write them: comments of both kinds, header CDp, per-section
/// spanwise counts, SCALE/TRANSLATE/ANGLE, COMPONENT, NACA, AFILE, inline AIRFOIL, CONTROL
/// with a hinge vector, CDCL, a NOWAKE surface, abbreviated keywords.
const REALISTIC: &str = r#"
# A glider-like test aircraft
Test glider  ! title line
0.10                        ! Mach
0   0   0.0                 ! iYsym iZsym Zsym
 4.20   0.35   12.0         ! Sref Cref Bref
 0.12   0.0    0.0          ! Xref Yref Zref
 0.0120                     ! CDp
#====================================================
SURFACE
Main wing
!Nchord  Cspace
  8      1.0
COMPONENT
1
YDUPLICATE
0.0
ANGLE
1.5
SCALE
1.0  1.0  1.0
TRANSLATE
0.0  0.0  0.1
#----------------------------------------------------
SECTION
!Xle  Yle   Zle    Chord  Ainc  Nspan Sspace
0.0   0.0   0.0    0.45   1.0   10    -2.0
AFILE
wing.dat
CDCL
-0.5 0.020  0.4 0.008  1.2 0.018
SECT
0.05  4.0   0.20   0.33   0.0   6     1.0
NACA
4412
CONT
aileron  1.0  0.72  0. 0. 0.  -1.0
SECTION
0.12  6.0   0.40   0.20  -1.0   1     0.0
AIRFOIL
1.0  0.001
0.5  0.06
0.0  0.0
0.5 -0.03
1.0 -0.001
CONTROL
aileron  1.0  0.72  0. 0. 0.  -1.0
#====================================================
SURFACE
Stabilizer
6  1.0  8  1.0
YDUPLICATE
0.0
TRANSLATE
2.2  0.0  0.3
SECTION
0.0  0.0  0.0  0.25  -2.0
CONTROL
elevator  1.0  0.6  0.0 1.0 0.0  1.0
SECTION
0.04 1.0  0.0  0.18  -2.0
CONTROL
elevator  1.0  0.6  0.0 1.0 0.0  1.0
#====================================================
SURFACE
Fuselage side
4  1.0  4  1.0
NOWAKE
SECTION
-0.6  0.0  -0.1  2.6  0.0
SECTION
-0.6  0.0   0.2  2.6  0.0
"#;

const WING_DAT: &str = "NACA 2412-ish\n1.0 0.0013\n0.75 0.0450\n0.5 0.0700\n0.25 0.0780\n0.1 0.0550\n0.0 0.0\n0.1 -0.0250\n0.25 -0.0310\n0.5 -0.0230\n0.75 -0.0110\n1.0 -0.0013\n";

#[test]
fn a_realistic_avl_file_parses_and_solves() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("wing.dat"), WING_DAT).unwrap();
    let path = dir.path().join("glider.avl");
    std::fs::write(&path, REALISTIC).unwrap();
    let g = dynstab::io::avl::read_avl(&path).expect("parses");
    assert_eq!(g.name, "Test glider");
    assert_eq!(g.surfaces.len(), 3);
    assert!((g.mach - 0.1).abs() < 1e-15 && (g.cd_profile - 0.012).abs() < 1e-15);
    // Reference point converted from AVL (X aft, Z up) to body axes (x forward, z down).
    assert_eq!(g.reference.point, [-0.12, 0.0, -0.0]);
    let w = &g.surfaces[0];
    assert_eq!(w.component, Some(1));
    assert_eq!(w.mirror_y, Some(0.0));
    // Section 2: AVL (0.05, 4.0, 0.20) + TRANSLATE (0, 0, 0.1) → body (−0.05, 4.0, −0.30);
    // Ainc 0 + ANGLE 1.5°.
    let s = &w.sections[1];
    assert!((s.leading_edge[0] + 0.05).abs() < 1e-15 && (s.leading_edge[2] + 0.30).abs() < 1e-15);
    assert!((s.incidence - 1.5f64.to_radians()).abs() < 1e-15);
    assert_eq!(s.n_span, Some(6));
    // AVL's representation: slope tables at 50 stations (NACA analytic, AFILE via GETCAM).
    assert!(matches!(&s.camber, Camber::Slopes { x, .. } if x.len() == 50));
    assert!(matches!(&w.sections[0].camber, Camber::Slopes { x, .. } if x.len() == 50));
    assert!(matches!(&w.sections[2].camber, Camber::Slopes { x, .. } if x.len() == 50));
    assert_eq!(g.discretization, dynstab::geometry::Discretization::Avl);
    assert_eq!(s.controls[0].name, "aileron");
    assert_eq!(s.controls[0].sign_duplicate, -1.0);
    // Elevator hinge vector AVL (0, 1, 0) → body (−0, 1, −0).
    let e = &g.surfaces[1].sections[0].controls[0];
    assert_eq!(e.hinge_axis.map(|h| h[1]), Some(1.0));
    assert!(g.surfaces[2].no_wake);
    // CDCL after the first SECTION is that section's polar (AVL sorts the points by CL); the
    // others have none (AVL interpolates the strips between toward zeros).
    assert_eq!(
        w.sections[0].profile_polar.map(|p| p.values()),
        Some([-0.5, 0.020, 0.4, 0.008, 1.2, 0.018])
    );
    assert!(w.sections[1].profile_polar.is_none() && w.sections[2].profile_polar.is_none());
    assert!(!g.notes.iter().any(|n| n.contains("CDCL")));
    let a = analyse(
        &g,
        &Condition {
            alpha: 0.05,
            beta: 0.0,
            mach: 0.1,
        },
        &Options::default(),
    )
    .unwrap();
    assert!(a.totals.CL > 0.3 && a.body_axes.get("Cm_alpha").unwrap() < 0.0);
    assert!(a.body_axes.get("Cl_da").unwrap() < 0.0 && a.body_axes.get("Cm_de").unwrap() < 0.0);
    // The NOWAKE fuselage side carries no trailing vorticity: zero net circulation per strip
    // shows as (near) zero side force at zero sideslip and a finite one in sideslip.
    assert!(a.totals.CY.abs() < 1e-10);
    // The symmetric split (with the no-wake centre-line surface as self-images) agrees with
    // the full system.
    let full = analyse(
        &g,
        &Condition {
            alpha: 0.05,
            beta: 0.04,
            mach: 0.1,
        },
        &Options {
            no_symmetry: true,
            ..Options::default()
        },
    )
    .unwrap();
    let half = analyse(
        &g,
        &Condition {
            alpha: 0.05,
            beta: 0.04,
            mach: 0.1,
        },
        &Options::default(),
    )
    .unwrap();
    for (n, v) in &table_map(&full.body_axes) {
        assert!(
            (v - half.body_axes.get(n).unwrap()).abs() < 1e-9 * v.abs().max(1.0),
            "{n}"
        );
    }
}

/// One swept, tapered, dihedral, twisted, cambered wing with an aileron in AVL form.
const WING_AVL: &str = "Wing\n0.0\n0 0 0\n2.0 0.5 4.0\n0.1 0 0\nSURFACE\nW\n6 1.0 12 1.0\nYDUPLICATE\n0\n\
SECTION\n0 0 0 0.6 2.0\nNACA\n2412\nCONTROL\naileron 1.0 0.7 0 0 0 -1\n\
SECTION\n0.3 2.0 0.2 0.4 -1.0\nNACA\n2412\nCONTROL\naileron 1.0 0.7 0 0 0 -1\n";
/// The wing of [`WING_AVL`] in dynstab's TOML form (body axes).
const WING_TOML: &str = r#"
name = "Wing"
[reference]
area = 2.0
chord = 0.5
span = 4.0
point = [-0.1, 0.0, 0.0]
[[surface]]
name = "W"
n_chord = 6
chord_spacing = 1.0
n_span = 12
span_spacing = 1.0
mirror = true
[[surface.section]]
leading_edge = [0.0, 0.0, 0.0]
chord = 0.6
incidence_deg = 2.0
naca = "2412"
[[surface.section.control]]
name = "aileron"
x_hinge = 0.7
sign_duplicate = -1.0
[[surface.section]]
leading_edge = [-0.3, 2.0, -0.2]
chord = 0.4
incidence_deg = -1.0
naca = "2412"
[[surface.section.control]]
name = "aileron"
x_hinge = 0.7
sign_duplicate = -1.0
"#;

#[test]
fn avl_and_toml_forms_of_one_wing_agree() {
    // Same swept, tapered, dihedral, twisted, cambered wing with an aileron, written in AVL
    // axes (X aft, Z up, degrees) and in dynstab's TOML (body axes): identical results show the
    // axis conversion and both readers are consistent.
    // The .avl file is cut by AVL's lattice rules and keeps AVL's camber slope tables; to test
    // the axis conversion alone, it is cut here by dynstab's rules with the TOML's (analytic,
    // identical) NACA mean lines.
    let mut ga = parse_avl(WING_AVL, "wing.avl", None).unwrap();
    let gt = geometry_toml::parse(WING_TOML, "wing.toml", None).unwrap();
    ga.discretization = dynstab::geometry::Discretization::Dynstab;
    for (sa, st) in ga.surfaces.iter_mut().zip(&gt.surfaces) {
        for (a, t) in sa.sections.iter_mut().zip(&st.sections) {
            a.camber = t.camber.clone();
        }
    }
    let c = Condition {
        alpha: 0.07,
        beta: 0.03,
        mach: 0.0,
    };
    let a = analyse(&ga, &c, &Options::default()).unwrap();
    let t = analyse(&gt, &c, &Options::default()).unwrap();
    for (n, v) in &table_map(&a.body_axes) {
        assert!((v - t.body_axes.get(n).unwrap()).abs() < 1e-12, "{n}");
    }
}

fn avl_error(text: &str) -> String {
    parse_avl(text, "bad.avl", None).unwrap_err().to_string()
}

const HEADER: &str = "Bad\n0.0\n0 0 0\n1.0 0.25 4.0\n0 0 0\n";

#[test]
fn bad_avl_input_names_file_line_and_field() {
    let wing = |sec2: &str| {
        format!("{HEADER}SURFACE\nW\n4 1.0 8 1.0\nSECTION\n0 0 0 0.25 0\nSECTION\n{sec2}\n")
    };
    // Zero chord: line 12 is the second SECTION's data line.
    let e = avl_error(&wing("0 2 0 0.0 0"));
    assert!(
        e.contains("bad.avl, line 12") && e.contains("Chord") && e.contains("positive"),
        "{e}"
    );
    // NaN.
    let e = avl_error(&wing("0 2 0 nan 0"));
    assert!(
        e.contains("line 12") && e.contains("Chord") && e.contains("finite"),
        "{e}"
    );
    // Unsupported keyword with its line number.
    let e = avl_error(&format!(
        "{HEADER}SURFACE\nW\n4 1.0 8 1.0\nHINGEFOO\nSECTION\n0 0 0 0.25 0\n"
    ));
    assert!(
        e.contains("line 9") && e.contains("unsupported keyword 'HINGEFOO'"),
        "{e}"
    );
    // BODY is read (tests/vlm_avl_body.rs); a body file that is not there is named.
    let e = avl_error(&format!("{HEADER}BODY\nFuse\n12 1.0\nBFILE\nfuse.dat\n"));
    assert!(
        e.contains("line 10") && e.contains("fuse.dat") && e.contains("BFIL"),
        "{e}"
    );
    // Crossed sections: the third section folds back over the second.
    let e = avl_error(&format!(
        "{HEADER}SURFACE\nW\n4 1.0 8 1.0\nSECTION\n0 0 0 0.25 0\nSECTION\n0 2 0 0.25 0\nSECTION\n0 1 0 0.25 0\n"
    ));
    assert!(e.contains("crossed"), "{e}");
    // Missing data.
    let e = avl_error(&format!(
        "{HEADER}SURFACE\nW\n4 1.0 8 1.0\nSECTION\n0 0 0\n"
    ));
    assert!(e.contains("line 10") && e.contains("Chord"), "{e}");
    // Symmetry flags other than -1, 0, 1 (images: tests/vlm_avl_images.rs).
    let e = avl_error("Bad\n0.0\n2 0 0\n1.0 0.25 4.0\n0 0 0\n");
    assert!(e.contains("line 3") && e.contains("iYsym"), "{e}");
}

#[test]
fn a_control_point_on_a_vortex_is_refused() {
    // A tail strip centred exactly on a trailing leg of the wing, in the wing's plane.
    let text = format!(
        "{HEADER}SURFACE\nWing\n2 0.0 2 0.0\nYDUPLICATE\n0\nSECTION\n0 0 0 0.25 0\nSECTION\n0 1 0 0.25 0\n\
SURFACE\nTail\n2 0.0 1 0.0\nYDUPLICATE\n0\nSECTION\n1 0 0 0.2 0\nSECTION\n1 1 0 0.2 0\n"
    );
    let g = parse_avl(&text, "bad.avl", None).unwrap();
    let e = analyse(
        &g,
        &Condition {
            alpha: 0.0,
            beta: 0.0,
            mach: 0.0,
        },
        &Options::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("control point")
            && e.contains("lies on the trailing vortex")
            && e.contains("Wing"),
        "{e}"
    );
}

#[test]
fn impossible_conditions_and_oversized_lattices_are_refused() {
    let g = dynstab::io::load_geometry("uav").unwrap();
    let e = analyse(
        &g,
        &Condition {
            alpha: 0.0,
            beta: 0.0,
            mach: 1.2,
        },
        &Options::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("Mach 1.2"), "{e}");
    let e = analyse(
        &g,
        &Condition {
            alpha: f64::NAN,
            beta: 0.0,
            mach: 0.0,
        },
        &Options::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("alpha"), "{e}");
    // Memory: the estimate is checked before anything large is allocated.
    let small = Options {
        memory_limit: Some(1 << 20),
        ..Options::default()
    };
    let e = analyse(
        &g,
        &Condition {
            alpha: 0.0,
            beta: 0.0,
            mach: 0.0,
        },
        &small,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("552 vortices") && e.contains("GiB") && e.contains("reduce the panel counts"),
        "{e}"
    );
    // A lattice beyond this machine's memory (10⁵ vortices: 80 GB) is refused by the real
    // check too, before the matrix is allocated.
    let mut big = g.clone();
    big.surfaces[0].n_chord = 400;
    big.surfaces[0].n_span = Some(125);
    assert_eq!(big.vortex_count(), 100_000 + 120 + 48);
    // Absurd counts are refused before anything is built (no overflow, no allocation).
    let mut absurd = g.clone();
    absurd.surfaces[0].n_chord = 1 << 40;
    let e = analyse(
        &absurd,
        &Condition {
            alpha: 0.0,
            beta: 0.0,
            mach: 0.0,
        },
        &Options::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("GiB"), "{e}");
    let e = analyse(
        &big,
        &Condition {
            alpha: 0.0,
            beta: 0.0,
            mach: 0.0,
        },
        &Options::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("GiB"), "{e}");
}

#[test]
fn toml_geometry_errors_have_line_numbers() {
    let text = "name = \"x\"\n[reference]\narea = 1.0\nchord = 0.25\nspan = 4.0\nwingspan = 3\n[[surface]]\n";
    let e = geometry_toml::parse(text, "g.toml", None)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("g.toml, line 6") && e.contains("wingspan"),
        "{e}"
    );
    let text = "name = \"x\"\n[reference]\narea = 1.0\nchord = 0.25\nspan = 4.0\n[[surface]]\nname = \"w\"\nn_chord = 4\nn_span = 4\n\
[[surface.section]]\nleading_edge = [0.0, 0.0, 0.0]\nchord = -1.0\n[[surface.section]]\nleading_edge = [0.0, 1.0, 0.0]\nchord = 1.0\n";
    let e = geometry_toml::parse(text, "g.toml", None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("chord must be positive"), "{e}");
}

#[test]
fn mass_file_totals_cg_and_inertia() {
    // Two 1 kg points 2 m apart along AVL X, at Z = 1 and Z = −1 (inches → metres via Lunit,
    // grams via Munit), plus an item with its own inertia. Parallel-axis theorem by hand.
    let text = "Lunit = 0.0254 m\nMunit = 0.001 kg\nTunit = 1.0 s\ng = 9.81\nrho = 1.225\n\
* 1 1 1 1 1 1 1 1 1 1\n+ 0 0 0 0 0 0 0 0 0 0\n\
1000  0  0  1   ! nose\n1000  2  0 -1   ! tail\n* 1 1 1 1 1 1 1 1 1 1\n0 0 0 0  5000 0 0 0 0 0\n";
    let m = parse_mass(text, "t.mass").unwrap();
    let l = 0.0254;
    assert!((m.properties.mass - 2.0).abs() < 1e-12);
    // CG at AVL (1, 0, 0) → body (−1, 0, −0) in inches.
    assert!((m.cg[0] + l).abs() < 1e-15 && m.cg[2].abs() < 1e-15);
    // Ixx = Σ m z² + own = 2·1·l² + 5 kg·in²·l²/… (5000 g·in² = 5 kg·in²).
    assert!((m.properties.Ixx - (2.0 * l * l + 5.0 * l * l)).abs() < 1e-15);
    assert!((m.properties.Iyy - 2.0 * (1.0 + 1.0) * l * l).abs() < 1e-15);
    assert!((m.properties.Izz - 2.0 * l * l).abs() < 1e-15);
    // Ixz = Σ m x z about the CG: (−1)(1) + (1)(−1) = −2 (in AVL and body axes alike).
    assert!((m.properties.Ixz + 2.0 * l * l).abs() < 1e-15);
    // English units as AVL's plane.mass writes them (ft, slug, s): converted to SI exactly;
    // a slug is 14.593903 kg, so 1 slug at 1 ft from the CG line has Iyy = 2·… in kg·m².
    let english = parse_mass(
        "Lunit = 1.0 ft\nMunit = 1.0 slug\nTunit = 1.0 s\ng = 32.174049\n1 1 0 0\n1 -1 0 0\n",
        "t.mass",
    )
    .unwrap();
    let slug = 14.593_902_937_206_36;
    assert_eq!(english.length_unit, 0.3048);
    assert!((english.properties.mass - 2.0 * slug).abs() < 1e-12);
    assert!((english.properties.Iyy - 2.0 * slug * 0.3048 * 0.3048).abs() < 1e-12);
    // 32.174049 ft/s² is standard gravity.
    assert!((english.gravity.unwrap() - 9.80665).abs() < 1e-6);
    let e = parse_mass("Lunit = 1 furlong\n1 0 0 0\n", "t.mass")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("line 1") && e.contains("Lunit") && e.contains("ft"),
        "{e}"
    );
    let e = parse_mass("1 0 x 0\n", "t.mass").unwrap_err().to_string();
    assert!(e.contains("line 1") && e.contains("column 3"), "{e}");
}

#[test]
fn load_geometry_picks_the_reader_by_name_or_extension() {
    use dynstab::io::{GeometryFormat, builtin_geometry, load_geometry};
    // Built-in name: the embedded AVL text, parsed.
    let uav = load_geometry("uav").unwrap();
    let expected = parse_avl(
        builtin_geometry::text("uav").unwrap(),
        "built-in geometry 'uav'",
        None,
    )
    .unwrap();
    assert_eq!(uav, expected);
    // Files: by extension, in any case; each gives what its own reader gives.
    let dir = tempfile::tempdir().unwrap();
    let avl = dir.path().join("wing.avl");
    let toml = dir.path().join("wing.TOML");
    std::fs::write(&avl, WING_AVL).unwrap();
    std::fs::write(&toml, WING_TOML).unwrap();
    let from_avl = load_geometry(avl.to_str().unwrap()).unwrap();
    assert_eq!(
        from_avl,
        parse_avl(WING_AVL, &avl.display().to_string(), None).unwrap()
    );
    let from_toml = load_geometry(toml.to_str().unwrap()).unwrap();
    assert_eq!(
        from_toml,
        geometry_toml::parse(WING_TOML, "wing.toml", None).unwrap()
    );
    assert_eq!(
        GeometryFormat::of_path(&toml).unwrap(),
        GeometryFormat::Toml
    );
    // The old entry point forwards to the same dispatch.
    assert_eq!(dynstab::geometry::Geometry::load("uav").unwrap(), uav);
    // An existing file with another extension: the error names the path and the choices.
    let odd = dir.path().join("wing.xyz");
    std::fs::write(&odd, WING_AVL).unwrap();
    let msg = load_geometry(odd.to_str().unwrap())
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains(&odd.display().to_string()) && msg.contains(".avl or .toml"),
        "{msg}"
    );
    // Neither a file nor a built-in name: the error lists the built-ins.
    let msg = load_geometry("no-such-wing").unwrap_err().to_string();
    assert!(
        msg.contains("'no-such-wing'") && msg.contains("transport"),
        "{msg}"
    );
}
