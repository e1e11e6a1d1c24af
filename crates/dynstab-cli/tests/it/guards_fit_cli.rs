//! Issue 22, items 3, 8, 9, 10 (export) and 12 at the command line: `fit forced` refuses a
//! frequency the record cannot resolve, fits a coefficient without a first harmonic,
//! `import vspaero` warns on a doubtful case and refuses flags its file type does not use,
//! `export avl --mass` and `export jsbsim` refuse what their readers would — each with exit 1,
//! its message, and nothing written or overwritten. Warnings are looked for on stdout and
//! stderr together (item 19 moves them to stderr).

use crate::cli_support;
use crate::fit_support;

use std::f64::consts::PI;
use std::path::Path;
use std::time::{Duration, Instant};

use cli_support::{fails, path_str, run, test_data};
use fit_support::{times, write_csv};

/// A pitch record of CL = 0.3 + 4.5θ + 0.8θ̇ and CD = 0.02 + 0.6θ² (θ = 5° sin 2πt, rad),
/// sampled at 2⁻⁷ s, without a motion column.
fn clcd(dir: &Path) -> String {
    let t = times(641, 1.0 / 128.0, 0.0);
    let a = 5f64.to_radians();
    let th: Vec<f64> = t.iter().map(|x| a * (2.0 * PI * x).sin()).collect();
    let thd: Vec<f64> = t
        .iter()
        .map(|x| a * 2.0 * PI * (2.0 * PI * x).cos())
        .collect();
    let cl: Vec<f64> = (0..t.len())
        .map(|i| 0.3 + 4.5 * th[i] + 0.8 * thd[i])
        .collect();
    let cd: Vec<f64> = th.iter().map(|x| 0.02 + 0.6 * x * x).collect();
    let p = write_csv(dir, "clcd.csv", &["t", "CL", "CD"], &[&t, &cl, &cd]);
    path_str(&p).to_string()
}

#[test]
fn fit_forced_frequency_1e9_is_refused_at_once_and_writes_no_plot() {
    let dir = tempfile::tempdir().unwrap();
    let data = clcd(dir.path());
    let plot = dir.path().join("loops.svg");
    let kept = dir.path().join("kept.svg");
    std::fs::write(&kept, "previous").unwrap();
    let start = Instant::now();
    for out in [&plot, &kept] {
        fails(
            &[
                "fit",
                "forced",
                &data,
                "--axis",
                "pitch",
                "--amplitude",
                "5",
                "--frequency",
                "1e9",
                "--plot",
                path_str(out),
            ],
            &[
                "--frequency 1000000000 Hz",
                "samples per period",
                "fewer than the 4",
            ],
        );
    }
    assert!(
        start.elapsed() < Duration::from_secs(30),
        "{:?}",
        start.elapsed()
    );
    assert!(!plot.exists());
    assert_eq!(std::fs::read_to_string(&kept).unwrap(), "previous");
}

#[test]
fn fit_forced_su2_pitching_omega_1e9_and_negative_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = String::from("\"Time_Iter\",\"Outer_Iter\",\"Inner_Iter\",\"CD\",\"CL\",\"CMy\"\n");
    for i in 0..1000 {
        let th = (2.0 * PI * 5.0 * i as f64 * 0.001).sin();
        h.push_str(&format!(
            "{i}, 0, 0, 0.02, {:.9}, {:.9}\n",
            0.3 + 0.1 * th,
            -0.02 * th
        ));
    }
    let history = cli_support::write(dir.path(), "history.csv", h.as_bytes());
    let cfg = |omega: &str| {
        format!(
            "MACH_NUMBER= 0.3\nREF_LENGTH= 1.0\nTIME_DOMAIN= YES\nTIME_STEP= 0.001\n\
             GRID_MOVEMENT= RIGID_MOTION\nPITCHING_OMEGA= {omega}\nPITCHING_AMPL= 0.0 2.0 0.0\n"
        )
    };
    let ok = cli_support::write(
        dir.path(),
        "ok.cfg",
        cfg("0 31.41592653589793 0").as_bytes(),
    );
    let (code, out, err) = run(&["fit", "forced", &history, "--su2-config", &ok, "--json"]);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!((doc["frequency_hz"].as_f64().unwrap() - 5.0).abs() < 1e-9);
    let fast = cli_support::write(dir.path(), "fast.cfg", cfg("0 1e9 0").as_bytes());
    let start = Instant::now();
    fails(
        &["fit", "forced", &history, "--su2-config", &fast],
        &[
            "the SU2 configuration's PITCHING_OMEGA",
            "samples per period",
        ],
    );
    assert!(start.elapsed() < Duration::from_secs(30));
    let negative = cli_support::write(dir.path(), "neg.cfg", cfg("0 -31.4 0").as_bytes());
    fails(
        &["fit", "forced", &history, "--su2-config", &negative],
        &[
            "neg.cfg, line 6",
            "PITCHING_OMEGA",
            "-31.4 rad/s: it must be positive",
        ],
    );
}

#[test]
fn fit_forced_fits_a_drag_of_pure_second_harmonic() {
    let dir = tempfile::tempdir().unwrap();
    let data = clcd(dir.path());
    let args = [
        "fit",
        "forced",
        &data,
        "--axis",
        "pitch",
        "--amplitude",
        "5",
        "--frequency",
        "1",
        "--cycles",
        "all",
    ];
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    let both = format!("{out}{err}");
    assert!(both.contains("no fund."), "{both}");
    assert!(
        both.contains("note: CD has no first harmonic")
            && both.contains("dominated by higher harmonics"),
        "{both}"
    );
    let mut json_args = args.to_vec();
    json_args.push("--json");
    let (code, out, err) = run(&json_args);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    let cl = &doc["coefficients"]["CL"];
    assert!(
        (cl["in_phase"].as_f64().unwrap() - 4.5).abs() < 1e-9,
        "{cl}"
    );
    assert!(
        (cl["out_of_phase"].as_f64().unwrap() - 0.8).abs() < 1e-9,
        "{cl}"
    );
    let cd = &doc["coefficients"]["CD"];
    assert!(cd["in_phase"].as_f64().unwrap().abs() < 1e-12, "{cd}");
    assert!(cd["higher_harmonic_ratio"].is_null(), "{cd}");
}

#[test]
fn fit_forced_amplitude_with_a_motion_column_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let t = times(641, 1.0 / 128.0, 0.0);
    let theta: Vec<f64> = t.iter().map(|x| 2.0 * (2.0 * PI * x).sin()).collect();
    let cl: Vec<f64> = theta.iter().map(|th| 0.1 * th).collect();
    let p = write_csv(
        dir.path(),
        "col.csv",
        &["t", "theta", "CL"],
        &[&t, &theta, &cl],
    );
    let data = path_str(&p);
    let plot = dir.path().join("p.svg");
    fails(
        &[
            "fit",
            "forced",
            data,
            "--axis",
            "pitch",
            "--amplitude",
            "3",
            "--plot",
            path_str(&plot),
        ],
        &[
            "--amplitude prescribes a motion",
            "'theta' column",
            "drop --amplitude",
        ],
    );
    fails(
        &["fit", "forced", data, "--axis", "pitch", "--phase", "10"],
        &["--phase belongs to a prescribed motion"],
    );
    fails(
        &[
            "fit", "forced", data, "--axis", "roll", "--chord", "0.3", "--speed", "20",
        ],
        &["--chord is the reference length of a pitch oscillation"],
    );
    assert!(!plot.exists());
}

fn stab() -> String {
    test_data()
        .join("interop/PR6_001_DegenGeom.stab")
        .display()
        .to_string()
}

const MASS: [&str; 8] = [
    "--mass-kg",
    "1.2",
    "--ixx",
    "0.08",
    "--iyy",
    "0.02",
    "--izz",
    "0.1",
];

#[test]
fn import_vspaero_case_and_alpha_together_is_an_error_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a.toml");
    let stab = stab();
    let mut args = vec![
        "import",
        "vspaero",
        &stab,
        "-o",
        path_str(&out),
        "--case",
        "2",
        "--alpha",
        "-9",
    ];
    args.extend(MASS);
    fails(
        &args,
        &["--case 2 and --alpha -9 both choose the .stab case"],
    );
    assert!(!out.exists());
}

#[test]
fn import_vspaero_output_or_stab_flags_on_a_polar_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p.toml");
    let polar = test_data()
        .join("interop/G103A_DegenGeom.polar")
        .display()
        .to_string();
    fails(
        &["import", "vspaero", &polar, "-o", path_str(&out)],
        &[
            "writes the aircraft of a .stab",
            ".polar, which writes no aircraft",
            "drop -o",
        ],
    );
    assert!(!out.exists());
    let mut args = vec!["import", "vspaero", polar.as_str()];
    args.extend(MASS);
    fails(
        &args,
        &["--mass-kg, --ixx, --iyy, --izz only shape the aircraft a .stab becomes"],
    );
    let qstab = test_data()
        .join("interop/PR6_001_DegenGeom.qstab")
        .display()
        .to_string();
    fails(
        &["import", "vspaero", &qstab, "--case", "1"],
        &["--case only shape", "drop it"],
    );
    let stab = stab();
    let mut args = vec![
        "import",
        "vspaero",
        stab.as_str(),
        "-o",
        path_str(&out),
        "--case",
        "2",
        "--json",
    ];
    args.extend(MASS);
    fails(&args, &["drop --json"]);
    assert!(!out.exists());
}

#[test]
fn import_vspaero_warns_on_negative_cd0_and_a_case_beyond_the_linear_range() {
    let dir = tempfile::tempdir().unwrap();
    // Case 1 of the PR6 file, at AoA −10°: CD 0.04829 − CD_alpha (−0.34617) × (−0.17453 rad)
    // = −0.01213 at α = 0.
    let out = dir.path().join("a.toml");
    let stab = stab();
    let mut args = vec![
        "import",
        "vspaero",
        stab.as_str(),
        "-o",
        path_str(&out),
        "--case",
        "1",
    ];
    args.extend(MASS);
    let (code, o, e) = run(&args);
    assert_eq!(code, 0, "{e}");
    let both = format!("{o}{e}");
    assert!(
        both.contains("warning: VSPAERO case 1: CD0 = -0.01213"),
        "{both}"
    );
    assert!(
        !both.contains("small-angle") && !both.contains("Mach_"),
        "{both}"
    );
    // The same case moved to AoA 90° and Mach 1.2 (the header only: the warnings read it).
    let text = std::fs::read_to_string(&stab).unwrap();
    let moved = text
        .replacen(
            "AoA_                  -10.0000000",
            "AoA_                   90.0000000",
            1,
        )
        .replacen(
            "Mach_                   0.0000000",
            "Mach_                   1.2000000",
            1,
        );
    assert_ne!(moved, text);
    let file = cli_support::write(dir.path(), "steep.stab", moved.as_bytes());
    let out2 = dir.path().join("b.toml");
    let mut args = vec![
        "import",
        "vspaero",
        file.as_str(),
        "-o",
        path_str(&out2),
        "--case",
        "1",
    ];
    args.extend(MASS);
    let (code, o, e) = run(&args);
    assert_eq!(code, 0, "{e}");
    let both = format!("{o}{e}");
    for needle in [
        "VSPAERO case 1: AoA_ = 90 deg puts α beyond the vortex lattice's small-angle range",
        "VSPAERO case 1: Mach_ = 1.2 is supersonic",
    ] {
        assert!(both.contains(needle), "'{needle}' not in: {both}");
    }
    assert!(out2.exists());
}

#[test]
fn export_avl_mass_refuses_what_the_reader_would_and_writes_neither_file() {
    let dir = tempfile::tempdir().unwrap();
    let avl = dir.path().join("uav.avl");
    let mass = dir.path().join("uav.mass");
    std::fs::write(&mass, "previous").unwrap();
    let base = |extra: &[&'static str]| {
        let mut a: Vec<String> = [
            "export",
            "avl",
            "uav",
            "-o",
            path_str(&avl),
            "--mass",
            path_str(&mass),
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    for (extra, needles) in [
        (
            vec!["--mass-kg", "12", "--ixx", "1", "--iyy", "2", "--izz", "4"],
            vec![
                "--mass-kg, --ixx, --iyy, --izz, --ixz",
                "Ixx + Iyy ≥ Izz",
                "no rigid body",
            ],
        ),
        (
            vec!["--mass-kg", "12", "--ixx", "0", "--iyy", "2", "--izz", "2"],
            vec!["mass.Ixx must be positive, got 0"],
        ),
        (
            vec![
                "--mass-kg",
                "12",
                "--ixx",
                "1",
                "--iyy",
                "2",
                "--izz",
                "2.5",
                "--gravity",
                "0",
            ],
            vec!["--gravity must be a positive finite number, got 0"],
        ),
    ] {
        let args = base(&extra);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        fails(&args, &needles);
    }
    assert!(!avl.exists());
    assert_eq!(std::fs::read_to_string(&mass).unwrap(), "previous");
    // Mass options without --mass would be silently unused.
    fails(
        &[
            "export",
            "avl",
            "uav",
            "-o",
            path_str(&avl),
            "--mass-kg",
            "12",
            "--gravity",
            "9.7",
        ],
        &["--mass-kg, --gravity only go into the AVL mass file"],
    );
    assert!(!avl.exists());
    // A valid body is written as before.
    let args = base(&[
        "--mass-kg",
        "12",
        "--ixx",
        "1",
        "--iyy",
        "2",
        "--izz",
        "2.5",
    ]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, _, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read_to_string(&mass).unwrap().contains("Lunit"));
}

#[test]
fn export_jsbsim_refuses_a_script_jsbsim_would_not_fly_and_writes_no_folder() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("jsb");
    let r = path_str(&root);
    for (extra, needle) in [
        (
            vec!["--start", "30"],
            "--start 30 s is at or after --duration 20 s",
        ),
        (
            vec!["--dt", "0"],
            "--dt must be a positive number of seconds, got 0",
        ),
        (
            vec!["--dt", "NaN"],
            "--dt must be a positive number of seconds, got NaN",
        ),
        (
            vec!["--dt", "40"],
            "--dt 40 s is longer than --duration 20 s",
        ),
        (
            vec!["--dt", "1e-9"],
            "2.000e10 JSBSim steps, more than the 1e7",
        ),
        (vec!["--dt", "1.5"], "longer than the 3-2-1-1's --unit 1 s"),
        (vec!["--amplitude", "25"], "beyond JSBSim's ±1"),
    ] {
        let mut args = vec!["export", "jsbsim", "navion", "-o", r];
        args.extend(extra);
        fails(&args, &[needle]);
        assert!(!root.exists(), "{needle}");
    }
    // A 3-2-1-1 cut short by the end of the run is written with a warning.
    let (code, out, err) = run(&["export", "jsbsim", "navion", "-o", r, "--start", "15"]);
    assert_eq!(code, 0, "{err}");
    let both = format!("{out}{err}");
    assert!(
        both.contains("warning: --start/--unit/--duration: the 3-2-1-1 ends at 22 s"),
        "{both}"
    );
    assert!(root.join("scripts/navion-3211.xml").exists());
}
