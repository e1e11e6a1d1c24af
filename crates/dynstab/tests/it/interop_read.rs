//! Reading CFD and panel-code outputs (docs/interop.md): SU2 history and configuration, Fluent
//! report files, VSPAERO .stab/.qstab/.polar/.history, column maps. Samples are in
//! tests/data/interop (origins in ORIGIN.md); SU2 records of known derivatives are generated
//! here with SU2's own sign convention for the motion and must fit back in dynstab's.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use dynstab::aircraft::{Aircraft, MassProperties};
use dynstab::estimate::AngleUnit;
use dynstab::estimate::forced::{
    Axis, CycleSelection, ForcedOptions, ForcedRecord, ReferenceFlow, fit_forced,
};
use dynstab::io::cfd_record::{RecordFormat, RecordOptions, read_forced_input};
use dynstab::io::column_map::ColumnSpec;
use dynstab::io::su2::{self, Dimension, Su2Config};
use dynstab::io::{fluent, vspaero};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/interop")
        .join(name)
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dynstab_interop_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Known dynstab-convention derivatives of the generated records (per rad, rates per l/2V).
struct Model {
    c0: f64,
    in_phase: f64,
    out_of_phase: f64,
}

/// Writes an SU2 v7-style history of a rotation about SU2 axis `k` (0 x, 1 y) as SU2 moves
/// the mesh: a(t) = −A sin(ωt), with three inner iterations per step of which only the last
/// is converged. Every coefficient follows `model` in dynstab's convention for the body axis
/// (pitch: Cm, CL; roll: Cl), then is written in SU2's axes and REF_LENGTH normalisation.
fn write_su2_history(path: &Path, k: usize, cm: &Model, cl: &Model, span: f64) {
    let (ampl, omega, dt, steps) = (2f64.to_radians(), 10.0 * PI, 0.001, 1000);
    let speed = 0.3 * (1.4f64 * 287.058 * 288.15).sqrt();
    let (chord, ref_length) = (1.0, 1.0);
    let mut s = String::from(
        "\"Time_Iter\",\"Outer_Iter\",\"Inner_Iter\",    \"rms[Rho]\"    ,       \"CD\"       ,       \"CL\"       ,      \"CSF\"       ,      \"CMx\"       ,      \"CMy\"       ,      \"CMz\"       ,    \"Cur_Time\"    ,   \"Time_Step\"    \n",
    );
    for n in 0..steps {
        let t = n as f64 * dt;
        let su2_angle = -ampl * (omega * t).sin();
        let su2_rate = -ampl * omega * (omega * t).cos();
        // dynstab: pitch θ = +a (SU2 y = body y); roll φ = −a (SU2 x = −body x).
        let (angle, rate, l) = if k == 1 {
            (su2_angle, su2_rate, chord)
        } else {
            (-su2_angle, -su2_rate, span)
        };
        let hat = rate * l / (2.0 * speed);
        let a = cm.c0 + cm.in_phase * angle + cm.out_of_phase * hat;
        let b = cl.c0 + cl.in_phase * angle + cl.out_of_phase * hat;
        let (lift, cmx, cmy) = if k == 1 {
            (b, 0.0, a * chord / ref_length)
        } else {
            (0.3, -b * span / ref_length, 0.01)
        };
        for inner in 0..3 {
            let wobble = if inner == 2 {
                0.0
            } else {
                0.01 / (inner as f64 + 1.0)
            };
            s.push_str(&format!(
                "{n:>12},{:>12},{inner:>12},{:>15.6},{:>15.9},{:>15.9},{:>15.9},{:>15.9},{:>15.9},{:>15.9},{:>15.6e},{:>15.6e}\n",
                0,
                -5.0 - inner as f64,
                0.02 + wobble,
                lift + wobble,
                0.0,
                cmx + wobble,
                cmy + wobble,
                0.0,
                (n + 1) as f64 * dt,
                dt
            ));
        }
    }
    std::fs::write(path, s).unwrap();
}

fn su2_cfg(path: &Path, axis: usize) {
    let text = std::fs::read_to_string(data("su2_pitching_3d.cfg")).unwrap();
    let text = if axis == 0 {
        text.replace(
            "PITCHING_OMEGA= 0.0 31.41592653589793 0.0",
            "PITCHING_OMEGA= 31.41592653589793 0.0 0.0",
        )
        .replace("PITCHING_AMPL= 0.0 2.0 0.0", "PITCHING_AMPL= 2.0 0.0 0.0")
    } else {
        text
    };
    std::fs::write(path, text).unwrap();
}

/// Reads and fits a generated SU2 record; returns the fit of `coef` (in-phase, out-of-phase).
fn fit_su2(history: &Path, cfg: &Path, span: Option<f64>, coef: &str) -> (Axis, f64, f64, f64) {
    let input = read_forced_input(
        history,
        &RecordOptions {
            su2_config: Some(cfg.to_path_buf()),
            span,
            ..RecordOptions::default()
        },
    )
    .unwrap();
    assert_eq!(input.format, RecordFormat::Su2);
    let setup = input.su2.as_ref().unwrap();
    let axis = setup.motion.axis;
    let record = ForcedRecord::from_table(
        &input.table,
        axis,
        AngleUnit::Rad,
        Some(setup.motion.motion),
    )
    .unwrap();
    let length = match axis {
        Axis::Pitch => setup.ref_length.unwrap(),
        _ => span.unwrap(),
    };
    let opts = ForcedOptions {
        axis,
        alpha0: None,
        cycles: CycleSelection::LastN(3),
        units: AngleUnit::Rad,
        reference: Some(ReferenceFlow {
            speed: setup.speed.unwrap(),
            length,
        }),
        frequency_hz: None,
    };
    let fit = fit_forced(&record, &opts).unwrap();
    let c = &fit.coefficients[coef];
    (axis, c.c0, c.in_phase, c.out_of_phase)
}

#[test]
fn su2_pitch_record_fits_back_to_the_known_derivatives_in_dynstab_convention() {
    let (h, cfg) = (temp("pitch_history.csv"), temp("pitch.cfg"));
    let cm = Model {
        c0: 0.01,
        in_phase: -0.8,
        out_of_phase: -12.0,
    };
    let cl = Model {
        c0: 0.3,
        in_phase: 4.5,
        out_of_phase: 7.0,
    };
    write_su2_history(&h, 1, &cm, &cl, 4.0);
    su2_cfg(&cfg, 1);
    let (axis, c0, ip, op) = fit_su2(&h, &cfg, None, "Cm");
    assert_eq!(axis, Axis::Pitch);
    // Exact motion and noise-free converged rows: agreement to the printed digits (9).
    assert!((c0 - cm.c0).abs() < 1e-7, "C0 {c0}");
    assert!(
        (ip - cm.in_phase).abs() < 1e-5 * cm.in_phase.abs(),
        "Cm_theta {ip}"
    );
    assert!(
        (op - cm.out_of_phase).abs() < 1e-4 * cm.out_of_phase.abs(),
        "Cm_q+Cm_thetadot {op}"
    );
    let (_, _, ip, op) = fit_su2(&h, &cfg, None, "CL");
    assert!(
        (ip - cl.in_phase).abs() < 1e-5 * cl.in_phase,
        "CL_theta {ip}"
    );
    assert!(
        (op - cl.out_of_phase).abs() < 1e-4 * cl.out_of_phase,
        "CL_q {op}"
    );
}

#[test]
fn su2_roll_record_maps_cmx_sign_and_reference_length() {
    let (h, cfg) = (temp("roll_history.csv"), temp("roll.cfg"));
    let flat = Model {
        c0: 0.01,
        in_phase: 0.0,
        out_of_phase: 0.0,
    };
    let cl = Model {
        c0: 0.0,
        in_phase: -0.05,
        out_of_phase: -0.45,
    };
    write_su2_history(&h, 0, &flat, &cl, 4.0);
    su2_cfg(&cfg, 0);
    let (axis, _, ip, op) = fit_su2(&h, &cfg, Some(4.0), "Cl");
    assert_eq!(axis, Axis::Roll);
    assert!(
        (ip - cl.in_phase).abs() < 1e-4 * cl.in_phase.abs(),
        "Cl_phi {ip}"
    );
    assert!(
        (op - cl.out_of_phase).abs() < 1e-3 * cl.out_of_phase.abs(),
        "Cl_p {op}"
    );
    // Without the span the coefficient stays per REF_LENGTH: 4× too large, and the mapping
    // says so.
    let input = read_forced_input(
        &h,
        &RecordOptions {
            su2_config: Some(cfg.clone()),
            ..RecordOptions::default()
        },
    )
    .unwrap();
    let m = input.mapping.iter().find(|m| m.target == "Cl").unwrap();
    assert_eq!((m.source.as_str(), m.factor), ("CMx", -1.0));
    assert!(m.reason.contains("REF_LENGTH"), "{}", m.reason);
}

#[test]
fn ignoring_su2_motion_sign_would_flip_the_derivatives() {
    // The test above can fail: the same record read as θ = +A sin ωt gives the opposite signs.
    let (h, cfg) = (temp("flip_history.csv"), temp("flip.cfg"));
    let cm = Model {
        c0: 0.0,
        in_phase: -0.8,
        out_of_phase: -12.0,
    };
    write_su2_history(&h, 1, &cm, &cm, 4.0);
    su2_cfg(&cfg, 1);
    let input = read_forced_input(
        &h,
        &RecordOptions {
            su2_config: Some(cfg),
            ..RecordOptions::default()
        },
    )
    .unwrap();
    let mut motion = input.su2.unwrap().motion.motion;
    motion.phase -= PI;
    let record =
        ForcedRecord::from_table(&input.table, Axis::Pitch, AngleUnit::Rad, Some(motion)).unwrap();
    let opts = ForcedOptions {
        axis: Axis::Pitch,
        alpha0: None,
        cycles: CycleSelection::Last,
        units: AngleUnit::Rad,
        reference: None,
        frequency_hz: None,
    };
    let fit = fit_forced(&record, &opts).unwrap();
    assert!((fit.coefficients["Cm"].in_phase - 0.8).abs() < 1e-4);
}

#[test]
fn su2_v7_sample_keeps_converged_rows_and_drops_the_unfinished_step() {
    let h = su2::read_history(&data("su2_v7_history.csv"), Some(0.001)).unwrap();
    assert_eq!(h.rows_read, 10);
    assert_eq!(h.table.column("Time_Iter").unwrap(), &[0.0, 1.0, 2.0]);
    assert_eq!(h.table.column("CL").unwrap(), &[0.30099, 0.3059, 0.3108]);
    assert_eq!(h.table.column("t").unwrap(), &[0.0, 0.001, 0.002]);
    assert!(h.notes.iter().any(|n| n.contains("dropped as unconverged")));
    assert_eq!(Dimension::detect(&h.table), Dimension::Three);
    let m = su2::column_mapping(Dimension::Three, Some(1.0), Some(1.0), None);
    let cm = m.iter().find(|e| e.target == "Cm").unwrap();
    assert_eq!((cm.source.as_str(), cm.factor), ("CMy", 1.0));
    let cn = m.iter().find(|e| e.target == "Cn").unwrap();
    assert_eq!((cn.source.as_str(), cn.factor), ("CMz", -1.0));
}

#[test]
fn su2_v6_history_and_config_read_like_v7() {
    let cfg6 = Su2Config::read(&data("su2_pitching_v6.cfg")).unwrap();
    let cfg7 = Su2Config::read(&data("su2_pitching_3d.cfg")).unwrap();
    let s6 = cfg6.forced_setup(Dimension::Three).unwrap();
    let s7 = cfg7.forced_setup(Dimension::Three).unwrap();
    assert_eq!(s6.motion, s7.motion);
    assert_eq!((s6.time_step, s6.ref_length), (Some(0.001), Some(1.0)));
    assert!((s7.speed.unwrap() - 0.3 * (1.4f64 * 287.058 * 288.15).sqrt()).abs() < 1e-9);
    assert_eq!(s7.motion.origin, [0.25, 0.0, 0.0]);
    let input = read_forced_input(
        &data("su2_v6_history.csv"),
        &RecordOptions {
            su2_config: Some(data("su2_pitching_v6.cfg")),
            ..RecordOptions::default()
        },
    )
    .unwrap();
    assert_eq!(input.table.column("CL").unwrap(), &[0.3012, 0.3059, 0.3108]);
    assert_eq!(input.table.column("t").unwrap(), &[0.0, 0.001, 0.002]);
    // "Time(min)" (wall clock) is not taken as the time base.
    assert!(input.mapping.iter().all(|m| m.source != "Time(min)"));
}

#[test]
fn steady_plunging_and_malformed_su2_inputs_are_clear_errors() {
    let steady = Su2Config::read(&data("su2_steady.cfg")).unwrap();
    let msg = steady
        .forced_setup(Dimension::Three)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("su2_steady.cfg") && msg.contains("steady"),
        "{msg}"
    );
    // A vertical plunge is fitted as the induced angle: Δα = (Aωκ/V) cos ωt, κ = cos AOA.
    let plunge = Su2Config::read(&data("su2_plunge.cfg")).unwrap();
    let setup = plunge.forced_setup(Dimension::Three).unwrap();
    assert_eq!(setup.motion.axis, Axis::Pitch);
    assert!(setup.motion.plunge.is_some());
    let speed = 0.3 * (1.4f64 * 287.058 * 288.15).sqrt();
    let expected = 0.05 * 10.0 * PI * 3f64.to_radians().cos() / speed;
    let m = setup.motion.motion;
    assert!((m.amplitude - expected).abs() < 1e-12, "{}", m.amplitude);
    assert!((m.phase - 0.5 * PI).abs() < 1e-12 && (m.frequency_hz - 5.0).abs() < 1e-12);
    // Contradictory or unfittable plunges are errors naming the reason.
    let base = std::fs::read_to_string(data("su2_plunge.cfg")).unwrap();
    for (from, to, expect) in [
        (
            "PLUNGING_OMEGA= 0.0 0.0 31.41592653589793",
            "PLUNGING_OMEGA= 0.0 0.0 0.0",
            "contradicts itself",
        ),
        (
            "PLUNGING_OMEGA= 0.0 0.0 31.41592653589793\nPLUNGING_AMPL= 0.0 0.0 0.05",
            "PLUNGING_OMEGA= 0.0 31.41592653589793 0.0\nPLUNGING_AMPL= 0.0 0.05 0.0",
            "vertical plunge only",
        ),
        (
            "PITCHING_AMPL= 0.0 0.0 0.0",
            "PITCHING_AMPL= 0.0 1.0 0.0",
            "combined motion",
        ),
        (
            "PLUNGING_AMPL= 0.0 0.0 0.05",
            "PLUNGING_AMPL= 0.0 0.0",
            "three numbers",
        ),
        ("MACH_NUMBER= 0.3", "MACH_NUMBER= 0.0", "free-stream speed"),
    ] {
        let text = base.replace(from, to);
        assert_ne!(text, base, "{from}");
        let text = text.replace(
            "PITCHING_OMEGA= 0.0 0.0 0.0",
            "PITCHING_OMEGA= 0.0 31.41592653589793 0.0",
        );
        let msg = Su2Config::parse(&text, "p.cfg")
            .unwrap()
            .forced_setup(Dimension::Three)
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("p.cfg") && msg.contains(expect),
            "{expect}: {msg}"
        );
    }
    let msg = Su2Config::parse("MACH_NUMBER= 0.3\nthis is not a key\n", "bad.cfg")
        .unwrap_err()
        .to_string();
    assert!(msg.contains("bad.cfg, line 2"), "{msg}");
    let cfg = Su2Config::parse(
        "TIME_DOMAIN= YES\nGRID_MOVEMENT= RIGID_MOTION\nPITCHING_AMPL= 0 x 0\n",
        "c.cfg",
    )
    .unwrap();
    let msg = cfg.forced_setup(Dimension::Three).unwrap_err().to_string();
    assert!(
        msg.contains("c.cfg, line 3") && msg.contains("PITCHING_AMPL") && msg.contains("'x'"),
        "{msg}"
    );
    let text = std::fs::read_to_string(data("su2_v7_history.csv")).unwrap();
    let bad = text.replacen("0.3059200", "0.30x9200", 1);
    let msg = su2::parse_history(bad.as_bytes(), "h.csv", None)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("h.csv, line 6") && msg.contains("'CL'"),
        "{msg}"
    );
    let steady = "\"Inner_Iter\",\"CL\"\n0,0.1\n1,0.2\n";
    let msg = su2::parse_history(steady.as_bytes(), "s.csv", None)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("steady run"), "{msg}");
    let short = text.replacen(",      0.0010000\n", "\n", 2);
    let msg = su2::parse_history(short.as_bytes(), "h.csv", None)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("h.csv, line 2") && msg.contains("fields"),
        "{msg}"
    );
}

#[test]
fn fluent_report_maps_suffixed_names_and_flow_time() {
    let input = read_forced_input(&data("fluent_report.out"), &RecordOptions::default()).unwrap();
    assert_eq!(input.format, RecordFormat::Fluent);
    let src = |t: &str| {
        input
            .mapping
            .iter()
            .find(|m| m.target == t)
            .map(|m| m.source.clone())
    };
    assert_eq!(src("t").as_deref(), Some("flow-time"));
    assert_eq!(src("CL").as_deref(), Some("cl-1"));
    assert_eq!(src("Cm").as_deref(), Some("cm-1"));
    assert_eq!(input.table.column("Cm").unwrap()[1], -0.01037);
    let msg = fluent::read_report(&data("fluent_bad.out"))
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("fluent_bad.out, line 4")
            && msg.contains("'flow-time'")
            && msg.contains("'abc'"),
        "{msg}"
    );
}

#[test]
fn column_map_on_a_whitespace_table_with_sign_change() {
    let path = temp("whitespace.dat");
    std::fs::write(
        &path,
        "# tunnel run 12\nTime  pitch_deg  Cm_meas\n0 0 0.1\n0.1 1 0.2\n",
    )
    .unwrap();
    let opts = RecordOptions {
        columns: vec![
            "theta=pitch_deg".parse::<ColumnSpec>().unwrap(),
            "Cm=-Cm_meas".parse().unwrap(),
        ],
        ..RecordOptions::default()
    };
    let input = read_forced_input(&path, &opts).unwrap();
    assert_eq!(input.format, RecordFormat::Whitespace);
    assert_eq!(input.table.names[..3], ["t", "theta", "Cm"]);
    assert_eq!(input.table.column("Cm").unwrap(), &[-0.1, -0.2]);
    let bad = RecordOptions {
        columns: vec!["Cm=cm_missing".parse().unwrap()],
        ..RecordOptions::default()
    };
    let msg = read_forced_input(&path, &bad).unwrap_err().to_string();
    assert!(
        msg.contains("cm_missing") && msg.contains("Time, pitch_deg, Cm_meas"),
        "{msg}"
    );
}

fn mass() -> MassProperties {
    MassProperties {
        mass: 1.2,
        Ixx: 0.08,
        Iyy: 0.02,
        Izz: 0.1,
        Ixz: 0.0,
        xcg: None,
    }
}

#[test]
fn vspaero_stab_becomes_an_aircraft_in_dynstab_axes() {
    let path = data("PR6_001_DegenGeom.stab");
    let cases = vspaero::read_stab(&path).unwrap();
    assert_eq!(cases.len(), 2);
    let src = path.display().to_string();
    let case = vspaero::pick_case(&cases, None, Some(-10.0), &src).unwrap();
    // The rate columns are per nondimensional rate: the Pitch_Rate perturbation (+1 rad/s)
    // changes CMm by 0.0078327 − 0.0191396; divided by q̂ = c/2V = 0.21/20 it is CMm_q.
    let from_perturbation = (0.0078327 - 0.0191396) / (0.21 / (2.0 * 10.0));
    assert!((from_perturbation - case.derivative("CMm", "q", &src).unwrap()).abs() < 1e-4);
    let imported = vspaero::stab_to_aircraft(
        case,
        &vspaero::StabImport {
            name: "pr6".into(),
            mass: mass(),
            length_unit_m: 1.0,
            speed: None,
            altitude: 0.0,
            density: Some(1.225),
            controls: Vec::new(),
        },
        &src,
    )
    .unwrap();
    let dynstab::aero::Aerodynamics::Linear(d) = imported.aircraft.aero else {
        panic!("linear model expected");
    };
    assert_eq!(d.CL_alpha, 4.2132447);
    assert_eq!(d.Cm_q, -1.0768473);
    assert_eq!(d.Cl_p, -0.4152645); // CMl = −CMx: roll damping negative
    assert_eq!(d.Cn_beta, 0.0539899); // weathercock stable, positive
    assert_eq!(d.CY_beta, -0.2231191); // body-axis CFy, not the wind-axis CS
    assert!((d.CL0 - (-0.7496016 + 4.2132447 * 10f64.to_radians())).abs() < 1e-12);
    assert_eq!(imported.aircraft.reference.span, 1.3);
    assert_eq!(imported.aircraft.condition.speed, 10.0);
    let back = Aircraft::from_toml_str(&imported.toml, "round trip").unwrap();
    assert_eq!(back, imported.aircraft);
    let msg = vspaero::pick_case(&cases, None, None, &src)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("2 cases") && msg.contains("AoA -9"), "{msg}");
}

#[test]
fn vspaero_unsteady_files_are_read_in_the_sign_of_vspaeros_source() {
    // VSPAERO's source (6.4.4+) defines every .pstab/.qstab/.rstab value in dynstab's sign
    // (io::vspaero::unsteady_sign): taken as written.
    for ext in ["qstab", "pstab", "rstab"] {
        assert_eq!(vspaero::unsteady_sign(ext).0, 1.0, "{ext}");
    }
    // The published sample (Kai2510/StabVSP) has positive pitch damping at every α while its
    // .stab has Cm_q < 0 and CL_q > 0: the signature of VSPAERO ≤ 6.4.3's one-step-late
    // integral (−C_alpha·sin(wΔt)/k added, negative for CL, positive for Cm), so it is
    // reported as written with a warning per case.
    let stab = vspaero::read_stab(&data("PR6_001_DegenGeom.stab")).unwrap();
    let src = "PR6_001_DegenGeom.stab";
    assert!(stab[0].derivative("CMm", "q", src).unwrap() < 0.0);
    let q = vspaero::read_stab(&data("PR6_001_DegenGeom.qstab")).unwrap();
    let out = vspaero::unsteady_derivatives(&q, vspaero::unsteady_sign("qstab").0);
    let find = |c: &vspaero::UnsteadyCase, n: &str| {
        c.derivatives.iter().find(|d| d.name == n).unwrap().value
    };
    assert_eq!(find(&out[0], "Cm_q+Cm_alphadot"), 1.8284747);
    assert_eq!(find(&out[0], "CL_q+CL_alphadot"), -0.8385947);
    assert_eq!(find(&out[0], "Cl_q+Cl_alphadot"), -0.0001321);
    let warnings = vspaero::unsteady_warnings(&out);
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(warnings[0].contains("case 1") && warnings[0].contains("6.4.3"));

    // A .pstab and an .rstab in VSPAERO's layout (names as vspaero.C prints them) with
    // damping of the physical sign: named in dynstab's terms, no warning.
    let header = std::fs::read_to_string(data("PR6_001_DegenGeom.qstab")).unwrap();
    let header: String = header
        .lines()
        .take_while(|l| !l.starts_with("# Name \t"))
        .map(|l| format!("{l}\n"))
        .collect();
    let p_text = format!(
        "{header}# Name \t\t Value \nCFy_p \t\t   -0.0100000 \nCMx_p \t\t    0.4500000 \n \
         CL_p \t\t    0.0000000 \nCMl_p \t\t   -0.4500000 \nCMn_p \t\t   -0.0300000 \n#\n#\n#\n"
    );
    let path = temp("x.pstab");
    std::fs::write(&path, p_text).unwrap();
    let p = vspaero::read_stab(&path).unwrap();
    let out = vspaero::unsteady_derivatives(&p, vspaero::unsteady_sign("pstab").0);
    assert_eq!(find(&out[0], "Cl_p"), -0.45);
    assert_eq!(find(&out[0], "CY_p"), -0.01);
    assert!(vspaero::unsteady_warnings(&out).is_empty());
    let r_text =
        format!("{header}# Name \t\t Value \nCMn_(r - beta_dot) \t\t   -0.1200000 \n#\n#\n#\n");
    let path = temp("x.rstab");
    std::fs::write(&path, r_text).unwrap();
    let r = vspaero::read_stab(&path).unwrap();
    let out = vspaero::unsteady_derivatives(&r, vspaero::unsteady_sign("rstab").0);
    assert_eq!(find(&out[0], "Cn_r-Cn_betadot"), -0.12);
    assert!(vspaero::unsteady_warnings(&out).is_empty());
}

#[test]
fn vspaero_polar_and_unsteady_history() {
    let text = std::fs::read_to_string(data("G103A_DegenGeom.polar")).unwrap();
    let t = vspaero::parse_polar(&text, "G103A.polar").unwrap();
    assert_eq!(t.rows(), 4);
    let (cmx, cml) = (t.column("CMx").unwrap(), t.column("CMl").unwrap());
    assert!(cmx.iter().zip(cml).all(|(a, b)| a == &-b));
    let bad = text.replacen("0.356472113939", "nan", 1);
    let msg = vspaero::parse_polar(&bad, "G103A.polar")
        .unwrap_err()
        .to_string();
    assert!(msg.contains("line 4") && msg.contains("'CL'"), "{msg}");
    let input =
        read_forced_input(&data("vspaero_unsteady.history"), &RecordOptions::default()).unwrap();
    assert_eq!(input.format, RecordFormat::VspaeroHistory);
    let cl = input.mapping.iter().find(|m| m.target == "Cl").unwrap();
    assert_eq!((cl.source.as_str(), cl.factor), ("CMl", 1.0));
    assert_eq!(input.table.column("t").unwrap()[..2], [0.0, 0.01]);
    let msg = vspaero::parse_history("Iter Mach AoA\n1 0.1 2\n", "steady.history")
        .unwrap_err()
        .to_string();
    assert!(msg.contains("Time"), "{msg}");
}

/// The sample's first case with two control-group columns added the way VSPAERO writes them
/// (`ConGrp_1`, `ConGrp_2` after `U`; OpenVSP's vspaero.C, CalculateStabilityDerivatives): row k
/// (CFx = 0 … CMn = 11) gets 0.1·(k + 1) and −0.01·(k + 1).
fn stab_with_control_groups() -> String {
    let text = std::fs::read_to_string(data("PR6_001_DegenGeom.stab")).unwrap();
    let rows = [
        "CFx", "CFy", "CFz", "CMx", "CMy", "CMz", "CL", "CD", "CS", "CMl", "CMm", "CMn",
    ];
    let mut out = String::new();
    let mut second_block = false;
    for line in text.lines() {
        if line.starts_with("****") && !out.is_empty() {
            second_block = true;
        }
        if second_block {
            break;
        }
        let name = line.split_whitespace().next().unwrap_or("");
        let mut l = line.trim_end().to_string();
        if name == "Coef" {
            l.push_str("     ConGrp_1     ConGrp_2");
        } else if let Some(k) = rows.iter().position(|r| *r == name)
            && l.split_whitespace().count() == 9
        {
            let k = k as f64 + 1.0;
            l.push_str(&format!(" {:12.7} {:12.7}", 0.1 * k, -0.01 * k));
        }
        out.push_str(&l);
        out.push('\n');
    }
    out
}

#[test]
fn vspaero_control_groups_map_to_the_named_controls_with_their_signs() {
    let text = stab_with_control_groups();
    let cases = vspaero::parse_stab(&text, "groups.stab").unwrap();
    assert_eq!(cases.len(), 1);
    let case = &cases[0];
    let opts = |controls: Vec<&str>| vspaero::StabImport {
        name: "groups".into(),
        mass: mass(),
        length_unit_m: 1.0,
        speed: None,
        altitude: 0.0,
        density: Some(1.225),
        controls: controls
            .into_iter()
            .map(|c| vspaero::ControlGroup::parse(c).unwrap())
            .collect(),
    };
    let imported = vspaero::stab_to_aircraft(
        case,
        &opts(vec!["elevator=ConGrp_1", "Rudder = -ConGrp_2"]),
        "groups.stab",
    )
    .unwrap();
    let dynstab::aero::Aerodynamics::Linear(d) = imported.aircraft.aero else {
        panic!("linear model expected");
    };
    // Elevator: the CL (row 7), CD (8), CMm (11) entries of ConGrp_1.
    assert!((d.CL_de - 0.7).abs() < 1e-12 && (d.CD_de - 0.8).abs() < 1e-12);
    assert!((d.Cm_de - 1.1).abs() < 1e-12);
    // Rudder = -ConGrp_2: CFy (2), CMl (10), CMn (12) negated.
    assert!((d.CY_dr - 0.02).abs() < 1e-12 && (d.Cl_dr - 0.10).abs() < 1e-12);
    assert!((d.Cn_dr - 0.12).abs() < 1e-12);
    // The aileron is not mapped: zero, and nothing is left unmapped to report.
    assert_eq!((d.CY_da, d.Cl_da, d.Cn_da), (0.0, 0.0, 0.0));
    assert!(
        !imported.notes.iter().any(|n| n.contains("not mapped")),
        "{:?}",
        imported.notes
    );
    assert!(
        imported
            .toml
            .contains("controls: elevator = ConGrp_1, rudder = -ConGrp_2")
    );
    let back = Aircraft::from_toml_str(&imported.toml, "round trip").unwrap();
    assert_eq!(back, imported.aircraft);
    // Without a mapping the columns are listed as unmapped.
    let plain = vspaero::stab_to_aircraft(case, &opts(vec![]), "groups.stab").unwrap();
    assert!(
        plain
            .notes
            .iter()
            .any(|n| n.contains("not mapped") && n.contains("ConGrp_1, ConGrp_2")),
        "{:?}",
        plain.notes
    );
    // A column that is not in the file, a control mapped twice, bad mappings: clear errors.
    let err = vspaero::stab_to_aircraft(case, &opts(vec!["aileron=ConGrp_3"]), "groups.stab")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("ConGrp_3") && err.contains("ConGrp_2"),
        "{err}"
    );
    let err = vspaero::stab_to_aircraft(
        case,
        &opts(vec!["aileron=ConGrp_1", "aileron=ConGrp_2"]),
        "groups.stab",
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("mapped twice"), "{err}");
    for bad in ["elevator", "flap=ConGrp_1", "rudder=-", "rudder="] {
        assert!(vspaero::ControlGroup::parse(bad).is_err(), "{bad}");
    }
}
