//! Issue 22, items 9 and 10 (export part) in the library: `export jsbsim` and `export avl
//! --mass` refuse what their readers would refuse — a body no rigid body can be, g ≤ 0, a
//! script JSBSim would not fly as asked, normalised commands beyond ±1 — and `import vspaero`
//! warns on a doubtful case and refuses options its file type does not use.

use std::path::Path;

use dynstab::aircraft::Aircraft;
use dynstab::commands::MassOptions;
use dynstab::commands::export_avl::{self, ExportAvlRequest};
use dynstab::commands::export_jsbsim::{self, ExportJsbsimRequest};
use dynstab::commands::import_vspaero::{self, ImportVspaeroOutcome, ImportVspaeroRequest};
use dynstab::commands::input::AircraftInput;
use dynstab::io::avl;
use dynstab::io::jsbsim::{self, MAX_SCRIPT_STEPS, ScriptOptions, ScriptSurface};

fn navion() -> Aircraft {
    Aircraft::load_named_or_file("navion").unwrap()
}

#[test]
fn jsbsim_export_refuses_a_body_no_reader_would_accept() {
    let script = ScriptOptions::default();
    assert!(jsbsim::export(&navion(), &script).is_ok());
    let mut a = navion();
    a.mass.Izz = 1.5 * (a.mass.Ixx + a.mass.Iyy);
    let e = jsbsim::export(&a, &script).unwrap_err().to_string();
    assert!(
        e.contains("Ixx + Iyy ≥ Izz") && e.contains("no rigid body"),
        "{e}"
    );
    let mut a = navion();
    a.mass.Ixx = 0.0;
    let e = jsbsim::export(&a, &script).unwrap_err().to_string();
    assert!(e.contains("mass.Ixx must be positive, got 0"), "{e}");
    let mut a = navion();
    a.gravity = 0.0;
    let e = jsbsim::export(&a, &script).unwrap_err().to_string();
    assert!(e.contains("gravity must be positive, got 0"), "{e}");
}

#[test]
fn jsbsim_scripts_are_checked_field_by_field() {
    let ok = ScriptOptions::default();
    assert!(ok.validate().is_ok() && ok.cut_short().is_none());
    let cases = [
        (
            ScriptOptions { start: 25.0, ..ok },
            "the 3-2-1-1 starts at 25 s, at or after the end of the run (20 s)",
        ),
        (
            ScriptOptions { dt: 0.0, ..ok },
            "the time step dt must be positive and finite, got 0 s",
        ),
        (
            ScriptOptions {
                dt: f64::INFINITY,
                ..ok
            },
            "the time step dt must be positive and finite, got inf s",
        ),
        (
            ScriptOptions { dt: 2.0, ..ok },
            "the time step dt 2 s is longer than the 3-2-1-1's unit time 1 s",
        ),
        (
            ScriptOptions {
                duration: 2e5,
                dt: 0.01,
                ..ok
            },
            "is 2.000e7 steps, more than the 1e7",
        ),
    ];
    for (o, needle) in cases {
        let e = o.validate().unwrap_err().to_string();
        assert!(e.contains(needle), "'{needle}' not in: {e}");
    }
    assert_eq!(MAX_SCRIPT_STEPS, 1e7);
    // 20 s of run: a 3-2-1-1 from 15 s with 1 s units ends at 22 s.
    let cut = ScriptOptions { start: 15.0, ..ok };
    assert!(cut.validate().is_ok());
    assert!(cut.cut_short().unwrap().contains("ends at 22 s"));
}

#[test]
fn jsbsim_commands_beyond_plus_minus_one_are_refused() {
    // The Navion has no deflection limits: every channel scales 20°. Its trim elevator is
    // within it, so the largest 3-2-1-1 on the elevator is 20° less the trim's share.
    let a = navion();
    let model = jsbsim::export(&a, &ScriptOptions::default()).unwrap();
    let trim_share = model.trim.elevator.abs() / 20f64.to_radians();
    assert!(trim_share < 1.0);
    let largest = (1.0 - trim_share) * 20.0;
    let just_in = ScriptOptions {
        amplitude: (largest - 1e-6).to_radians(),
        ..ScriptOptions::default()
    };
    assert!(jsbsim::export(&a, &just_in).is_ok());
    let beyond = ScriptOptions {
        amplitude: (largest + 1e-3).to_radians(),
        ..ScriptOptions::default()
    };
    let e = jsbsim::export(&a, &beyond).unwrap_err().to_string();
    assert!(e.contains("beyond JSBSim's ±1"), "{e}");
    // The rudder has no trim: 20° is the edge.
    let rudder = |deg: f64| ScriptOptions {
        surface: ScriptSurface::Rudder,
        amplitude: f64::to_radians(deg),
        ..ScriptOptions::default()
    };
    assert!(jsbsim::export(&a, &rudder(19.999)).is_ok());
    let e = jsbsim::export(&a, &rudder(20.5)).unwrap_err().to_string();
    assert!(e.contains("commands a normalised 1.0250"), "{e}");
}

#[test]
fn export_jsbsim_requests_name_the_flag_and_warn_on_a_cut_3211() {
    let base = ExportJsbsimRequest {
        aircraft: AircraftInput {
            aircraft: "navion".into(),
            ..AircraftInput::default()
        },
        ..ExportJsbsimRequest::default()
    };
    let e = export_jsbsim::run(&ExportJsbsimRequest {
        start: 30.0,
        ..base.clone()
    })
    .unwrap_err()
    .to_string();
    assert_eq!(
        e,
        "--start 30 s is at or after --duration 20 s: the script would end before its 3-2-1-1 begins"
    );
    let out = export_jsbsim::run(&ExportJsbsimRequest {
        start: 15.0,
        ..base.clone()
    })
    .unwrap();
    assert_eq!(out.warnings.as_slice().len(), 1);
    assert!(export_jsbsim::run(&base).unwrap().warnings.is_empty());
}

#[test]
fn avl_mass_files_are_checked_as_every_aircraft_is() {
    let props = |ixx: f64, iyy: f64, izz: f64| dynstab::aircraft::MassProperties {
        mass: 12.0,
        Ixx: ixx,
        Iyy: iyy,
        Izz: izz,
        Ixz: 0.0,
        xcg: None,
    };
    assert!(avl::mass_text(&props(1.0, 2.0, 2.5), [0.0; 3], 1.0, 9.81).is_ok());
    let e = avl::mass_text(&props(1.0, 2.0, 4.0), [0.0; 3], 1.0, 9.81).unwrap_err();
    assert!(e.to_string().contains("Ixx + Iyy ≥ Izz"), "{e}");
    let e = avl::mass_text(&props(0.0, 2.0, 2.0), [0.0; 3], 1.0, 9.81).unwrap_err();
    assert!(e.to_string().contains("mass.Ixx must be positive"), "{e}");
    let e = avl::mass_text(&props(1.0, 2.0, 2.5), [0.0; 3], 1.0, -9.81).unwrap_err();
    assert!(e.to_string().contains("gravity must be positive"), "{e}");
    // The command names the flags, and refuses mass options without a mass file.
    let request = ExportAvlRequest {
        geometry: "uav".into(),
        mass_options: MassOptions {
            mass_kg: Some(12.0),
            ixx: Some(1.0),
            iyy: Some(2.0),
            izz: Some(4.0),
            ixz: 0.0,
        },
        ..ExportAvlRequest::default()
    };
    // `run` builds the mass file of a request that gives a mass, so it is the one refusing it.
    let e = export_avl::run(&request).unwrap_err();
    assert!(e.to_string().contains("--ixx, --iyy, --izz"), "{e}");
    assert!(request.check_mass_flags(true).is_ok());
    let e = request.check_mass_flags(false).unwrap_err().to_string();
    assert!(
        e.starts_with("--mass-kg, --ixx, --iyy, --izz only go into"),
        "{e}"
    );
    assert!(ExportAvlRequest::default().check_mass_flags(false).is_ok());
}

fn interop(name: &str) -> String {
    format!("{}/tests/data/interop/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn stab_request(file: String, case: usize) -> ImportVspaeroRequest {
    ImportVspaeroRequest {
        file: file.into(),
        case: Some(case),
        mass_options: MassOptions {
            mass_kg: Some(1.2),
            ixx: Some(0.08),
            iyy: Some(0.02),
            izz: Some(0.1),
            ixz: 0.0,
        },
        ..ImportVspaeroRequest::default()
    }
}

#[test]
fn vspaero_import_warns_on_negative_cd0_and_beyond_the_linear_range() {
    let ImportVspaeroOutcome::Stab(s) =
        import_vspaero::run(&stab_request(interop("PR6_001_DegenGeom.stab"), 1)).unwrap()
    else {
        panic!("a .stab gives an aircraft");
    };
    // CD 0.0482890 at AoA −10° with CD_alpha −0.3461694 per rad.
    let cd0 = 0.0482890 - (-0.3461694) * (-10f64).to_radians();
    assert!((s.derivatives.CD0 - cd0).abs() < 1e-12);
    assert_eq!(s.warnings.as_slice().len(), 1, "{:?}", s.warnings);
    assert!(s.warnings.as_slice()[0].contains("CD0 = -0.01213"));
    // The same case with a CD of 0.1482890: CD0 = 0.0879 > 0, no warning at all.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(interop("PR6_001_DegenGeom.stab")).unwrap();
    let draggy = text.replacen("CD        0.0482890", "CD        0.1482890", 1);
    assert_ne!(draggy, text);
    let p = dir.path().join("d.stab");
    std::fs::write(&p, draggy).unwrap();
    let ImportVspaeroOutcome::Stab(s2) =
        import_vspaero::run(&stab_request(p.display().to_string(), 1)).unwrap()
    else {
        panic!("a .stab gives an aircraft");
    };
    assert!((s2.derivatives.CD0 - (cd0 + 0.1)).abs() < 1e-12);
    assert!(s2.warnings.is_empty(), "{:?}", s2.warnings);
    // Mach 0.8 and Beta 20°: two warnings (and the CD0 one).
    let moved = text
        .replacen(
            "Mach_                   0.0000000",
            "Mach_                   0.8000000",
            1,
        )
        .replacen(
            "Beta_                   0.0000000",
            "Beta_                  20.0000000",
            1,
        );
    let p = dir.path().join("m.stab");
    std::fs::write(&p, moved).unwrap();
    let ImportVspaeroOutcome::Stab(s) =
        import_vspaero::run(&stab_request(p.display().to_string(), 1)).unwrap()
    else {
        panic!("a .stab gives an aircraft");
    };
    let w = s.warnings.as_slice();
    assert_eq!(w.len(), 3, "{w:?}");
    assert!(w[1].contains("Beta_ = 20 deg puts β beyond"), "{w:?}");
    assert!(w[2].contains("Mach_ = 0.8 is beyond 0.7"), "{w:?}");
}

#[test]
fn vspaero_import_refuses_options_its_file_type_does_not_use() {
    let both = ImportVspaeroRequest {
        alpha: Some(-9.0),
        ..stab_request(interop("PR6_001_DegenGeom.stab"), 2)
    };
    assert_eq!(
        import_vspaero::run(&both).unwrap_err().to_string(),
        "--case 2 and --alpha -9 both choose the .stab case: give one of them"
    );
    let polar = ImportVspaeroRequest {
        file: interop("G103A_DegenGeom.polar").into(),
        altitude: 1000.0,
        name: Some("g".into()),
        ..ImportVspaeroRequest::default()
    };
    let e = import_vspaero::run(&polar).unwrap_err().to_string();
    assert!(
        e.starts_with("--altitude, --name only shape the aircraft a .stab becomes"),
        "{e}"
    );
    let stab = Path::new("x.stab");
    let polar = Path::new("x.polar");
    let out = Path::new("out.toml");
    assert!(import_vspaero::check_outputs(stab, Some(out), false).is_ok());
    assert!(import_vspaero::check_outputs(polar, None, true).is_ok());
    for (file, output, json, needle) in [
        (stab, None, false, "give -o FILE.toml"),
        (stab, Some(out), true, "drop --json"),
        (
            polar,
            Some(out),
            false,
            "x.polar is a .polar, which writes no aircraft",
        ),
        (
            Path::new("x.qstab"),
            Some(out),
            false,
            "is a file of unsteady derivatives, which writes no aircraft",
        ),
    ] {
        let e = import_vspaero::check_outputs(file, output, json)
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle), "'{needle}' not in: {e}");
    }
}
