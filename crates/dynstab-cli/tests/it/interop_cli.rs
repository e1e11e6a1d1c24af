//! Reading CFD and panel-code outputs from the command line: `fit forced` on an SU2 history
//! with its configuration, on a Fluent report and with a column map; `import vspaero`.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use crate::cli_support;
use cli_support::{assert_success, dynstab, json_of};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../dynstab/tests/data/interop")
        .join(name)
}

/// `dynstab fit forced HISTORY --su2-config CONFIG EXTRA…`.
fn fit_su2(history: &Path, config: &Path, extra: &[&str]) -> std::process::Output {
    dynstab()
        .args(["fit", "forced"])
        .arg(history)
        .arg("--su2-config")
        .arg(config)
        .args(extra)
        .output()
        .unwrap()
}

/// An SU2 v7 history of a pitch oscillation as SU2 moves the mesh (a = −A sin ωt about y),
/// with Cm = −0.8 θ − 12 q̂ + 0.01 in dynstab's convention (θ = a, SU2 CMy = Cm), two inner
/// iterations per step.
fn su2_history(dir: &Path) -> PathBuf {
    let (ampl, omega, dt) = (2f64.to_radians(), 10.0 * PI, 0.001);
    let speed = 0.3 * (1.4f64 * 287.058 * 288.15).sqrt();
    let mut s = String::from(
        "\"Time_Iter\",\"Outer_Iter\",\"Inner_Iter\",       \"CL\"       ,      \"CMy\"       \n",
    );
    for n in 0..1000 {
        let t = n as f64 * dt;
        let theta = -ampl * (omega * t).sin();
        let qhat = -ampl * omega * (omega * t).cos() * 1.0 / (2.0 * speed);
        let cm = 0.01 - 0.8 * theta - 12.0 * qhat;
        let cl = 0.3 + 4.5 * theta + 7.0 * qhat;
        s.push_str(&format!(
            "{n:>12},{:>12},{:>12},{:>15.6},{:>15.6}\n",
            0,
            0,
            cl + 0.1,
            cm + 0.1
        ));
        s.push_str(&format!(
            "{n:>12},{:>12},{:>12},{cl:>15.10},{cm:>15.10}\n",
            0, 1
        ));
    }
    let path = dir.join("history.csv");
    std::fs::write(&path, s).unwrap();
    path
}

#[test]
fn fit_forced_reads_an_su2_history_with_its_configuration() {
    let dir = tempfile::tempdir().unwrap();
    let h = su2_history(dir.path());
    let cfg = data("su2_pitching_3d.cfg");
    let out = fit_su2(&h, &cfg, &["--cycles", "3", "--json"]);
    let v = json_of(&out);
    assert_eq!(v["axis"], "pitch");
    let cm = &v["coefficients"]["Cm"];
    let ip = cm["in_phase"].as_f64().unwrap();
    let op = cm["out_of_phase"].as_f64().unwrap();
    assert!((ip + 0.8).abs() < 1e-5, "Cm_theta {ip}");
    assert!((op + 12.0).abs() < 1e-3, "Cm_q+Cm_thetadot {op}");
    assert_eq!(
        v["units"]["out_of_phase"],
        "1/rad of qc/2V (nondimensional)"
    );
    let notes = v["notes"].to_string();
    assert!(
        notes.contains("SU2 motion") && notes.contains("column Cm"),
        "{notes}"
    );
    // The table output echoes the column map.
    let out = fit_su2(&h, &cfg, &[]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("columns (dynstab = file):") && text.contains("'CMy'"),
        "{text}"
    );
    // A contradicting axis and a steady configuration are errors.
    let out = fit_su2(&h, &cfg, &["--axis", "yaw"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("contradicts"),
        "{err}"
    );
    let out = fit_su2(&h, &data("su2_steady.cfg"), &[]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("steady") && !err.contains("panicked"),
        "{err}"
    );
}

#[test]
fn fit_forced_with_a_column_map_on_a_fluent_report() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cm-rfile.out");
    let (f, a) = (2.0, 3f64.to_radians());
    let mut s = String::from(
        "\"cm-rfile\"\n\"Time Step\" \"moment-y\" \"flow-time\"\n(\"Time Step\" \"moment-y\" \"flow-time\")\n",
    );
    for i in 0..400 {
        let t = i as f64 * 0.005;
        let th = a * (2.0 * PI * f * t).sin();
        // The report's moment is about −y (nose down positive): Cm = −moment-y.
        s.push_str(&format!("{} {:.10} {t:.4}\n", i + 1, -(-0.5 * th)));
    }
    std::fs::write(&path, s).unwrap();
    let out = dynstab()
        .args(["fit", "forced"])
        .arg(&path)
        .args(["--axis", "pitch", "--amplitude", "3", "--frequency", "2"])
        .args(["--column", "Cm=-moment-y", "--cycles", "all", "--json"])
        .output()
        .unwrap();
    let v = json_of(&out);
    let ip = v["coefficients"]["Cm"]["in_phase"].as_f64().unwrap();
    assert!((ip + 0.5).abs() < 1e-6, "{ip}");
    assert!(v["notes"].to_string().contains("Fluent report"));
    let out = dynstab()
        .args(["fit", "forced"])
        .arg(&path)
        .args(["--axis", "pitch", "--column", "Cm=nothing"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("'nothing'") && err.contains("moment-y"),
        "{err}"
    );
}

#[test]
fn import_vspaero_stab_writes_an_aircraft_that_loads() {
    let dir = tempfile::tempdir().unwrap();
    let toml = dir.path().join("pr6.toml");
    let out = dynstab()
        .args(["import", "vspaero"])
        .arg(data("PR6_001_DegenGeom.stab"))
        .args([
            "--case", "2", "--mass", "1.2", "--ixx", "0.08", "--iyy", "0.02", "--izz", "0.1",
        ])
        .arg("-o")
        .arg(&toml)
        .output()
        .unwrap();
    assert_success(&out);
    let text = std::fs::read_to_string(&toml).unwrap();
    assert!(text.contains("Cm_q = -1.0897104"), "{text}");
    assert!(text.contains("Cl_p = -0.4171992"), "{text}");
    // The written file is a valid aircraft for the other commands.
    let out = dynstab().arg("modes").arg(&toml).output().unwrap();
    assert!(
        !String::from_utf8_lossy(&out.stderr).contains("panicked"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Several cases and no choice: an error listing them.
    let out = dynstab()
        .args(["import", "vspaero"])
        .arg(data("PR6_001_DegenGeom.stab"))
        .args([
            "--mass", "1.2", "--ixx", "0.08", "--iyy", "0.02", "--izz", "0.1",
        ])
        .arg("-o")
        .arg(dir.path().join("x.toml"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("--case"), "{err}");
    // The .qstab: values as written (VSPAERO's source defines them in dynstab's sign), with
    // the convention stated.
    let out = dynstab()
        .args(["import", "vspaero"])
        .arg(data("PR6_001_DegenGeom.qstab"))
        .arg("--json")
        .output()
        .unwrap();
    let v = json_of(&out);
    let convention = v["sign_convention"].as_str().unwrap();
    assert!(
        convention.contains("as written") && convention.contains("qc/2V"),
        "{convention}"
    );
    // The sample's positive pitch damping is flagged (VSPAERO ≤ 6.4.3's integral).
    assert!(v["warnings"][0].as_str().unwrap().contains("anti-damping"));
    let d = &v["cases"][0]["derivatives"];
    let cm = d
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["name"] == "Cm_q+Cm_alphadot")
        .unwrap();
    assert_eq!(cm["value"].as_f64().unwrap(), 1.8284747);
}

#[test]
fn import_vspaero_control_flags_are_checked_against_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let run = |control: &str| {
        dynstab()
            .args(["import", "vspaero"])
            .arg(data("PR6_001_DegenGeom.stab"))
            .args([
                "--case",
                "2",
                "--mass",
                "1.2",
                "--ixx",
                "0.08",
                "--iyy",
                "0.02",
                "--izz",
                "0.1",
                "--control",
                control,
            ])
            .arg("-o")
            .arg(dir.path().join("c.toml"))
            .output()
            .unwrap()
    };
    // The sample has no control groups: naming one is an error listing the columns it has.
    let out = run("elevator=ConGrp_1");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("ConGrp_1") && err.contains("Mach"),
        "{err}"
    );
    let out = run("flap=ConGrp_1");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("flap"), "{err}");
    assert!(!dir.path().join("c.toml").exists());
}

/// An SU2 v7 history of a vertical plunge as SU2 moves the mesh (`su2_plunge.cfg`:
/// z_su2 = −A sin ωt along SU2's z, up; AOA 3°), with CL = 0.25 + 5.2 Δα + 2.1 α̂̇ and
/// Cm = −0.02 − 1.1 Δα − 3.5 α̂̇ in dynstab's convention: Δα = −ż_su2 cos α0 / V (the air
/// comes from below when the mesh moves down), α̂̇ = α̇c/2V, c = REF_LENGTH = 1 m, SU2 3-D
/// CMy = +Cm. Two inner iterations per step, the first unconverged.
fn su2_plunge_history(dir: &Path) -> PathBuf {
    let (ampl, omega, dt) = (0.05, 10.0 * PI, 0.001);
    let speed = 0.3 * (1.4f64 * 287.058 * 288.15).sqrt();
    let kappa = 3f64.to_radians().cos();
    let mut s = String::from(
        "\"Time_Iter\",\"Outer_Iter\",\"Inner_Iter\",       \"CD\"       ,       \"CL\"       ,      \"CMx\"       ,      \"CMy\"       ,      \"CMz\"       \n",
    );
    for n in 0..1000 {
        let t = n as f64 * dt;
        let zdot = -ampl * omega * (omega * t).cos();
        let zddot = ampl * omega * omega * (omega * t).sin();
        let alpha = -zdot * kappa / speed;
        let alphadot_hat = -zddot * kappa / speed * 1.0 / (2.0 * speed);
        let cl = 0.25 + 5.2 * alpha + 2.1 * alphadot_hat;
        let cm = -0.02 - 1.1 * alpha - 3.5 * alphadot_hat;
        for inner in 0..2 {
            let wobble = if inner == 0 { 0.05 } else { 0.0 };
            s.push_str(&format!(
                "{n:>12},{:>12},{inner:>12},{:>15.10},{:>15.10},{:>15.10},{:>15.10},{:>15.10}\n",
                0,
                0.02 + wobble,
                cl + wobble,
                0.0,
                cm + wobble,
                0.0
            ));
        }
    }
    let path = dir.join("history.csv");
    std::fs::write(&path, s).unwrap();
    path
}

#[test]
fn fit_forced_fits_an_su2_plunge_as_the_induced_angle_of_attack() {
    let dir = tempfile::tempdir().unwrap();
    let h = su2_plunge_history(dir.path());
    let cfg = data("su2_plunge.cfg");
    let out = fit_su2(&h, &cfg, &["--format", "su2", "--cycles", "3", "--json"]);
    let v = json_of(&out);
    // Exact motion, converged rows printed to 10 digits: 1e-5 relative in-phase, 1e-4
    // out-of-phase (the α̂̇ regressor is k = 0.154 times smaller). Leaving out SU2's sign
    // flips both; leaving out cos(AOA) moves C_alpha by 0.14 %.
    for (c, name, ip_want, op_want) in [("CL", "CL", 5.2, 2.1), ("Cm", "Cm", -1.1, -3.5)] {
        let f = &v["coefficients"][c];
        assert_eq!(f["in_phase_name"], format!("{name}_alpha"));
        assert_eq!(f["out_of_phase_name"], format!("{name}_alphadot"));
        let ip = f["in_phase"].as_f64().unwrap();
        let op = f["out_of_phase"].as_f64().unwrap();
        assert!(
            (ip - ip_want).abs() < 1e-5 * ip_want.abs(),
            "{c}_alpha {ip}"
        );
        assert!(
            (op - op_want).abs() < 1e-4 * op_want.abs(),
            "{c}_alphadot {op}"
        );
        assert!((f["C0"].as_f64().unwrap() - [0.25, -0.02][usize::from(c == "Cm")]).abs() < 1e-7);
    }
    assert_eq!(
        v["units"]["out_of_phase"],
        "1/rad of qc/2V (nondimensional)"
    );
    let notes = v["notes"].to_string();
    assert!(notes.contains("SU2 plunge along its z axis"), "{notes}");
    assert!(notes.contains("z_su2 = -A sin(wt)"), "{notes}");

    // The table output names the derivatives alike.
    let out = fit_su2(&h, &cfg, &[]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("CL_alpha ") && text.contains("Cm_alphadot"),
        "{text}"
    );

    // --axis contradicts a plunge configuration; a plunge without a frequency contradicts
    // itself.
    let out = fit_su2(&h, &cfg, &["--axis", "pitch"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("plunges along SU2's z axis"), "{err}");
    let bad = dir.path().join("bad.cfg");
    std::fs::write(
        &bad,
        std::fs::read_to_string(&cfg).unwrap().replace(
            "PLUNGING_OMEGA= 0.0 0.0 31.41592653589793",
            "PLUNGING_OMEGA= 0.0 0.0 0.0",
        ),
    )
    .unwrap();
    let out = fit_su2(&h, &bad, &[]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.cfg")
            && err.contains("PLUNGING_OMEGA")
            && err.contains("contradicts itself"),
        "{err}"
    );
}
