//! Every command writing to a stdout that cannot take its output (issue 13, "Panics and aborts
//! today"): `dynstab CMD > /dev/full` fails with exit 1 naming standard output, and
//! `dynstab CMD | true` (the reader gone) ends quietly with exit 0; neither panics.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn binary() -> PathBuf {
    assert_cmd::cargo::cargo_bin("dynstab")
}

fn inputs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots/inputs")
}

/// One short invocation of every command, text and JSON output.
fn commands() -> Vec<Vec<String>> {
    let i = |f: &str| inputs().join(f).display().to_string();
    vec![
        vec!["list".into()],
        vec!["conventions".into()],
        vec!["modes".into(), "navion".into()],
        vec!["modes".into(), "navion".into(), "--json".into()],
        vec!["trim".into(), "navion".into()],
        vec!["trim".into(), "navion".into(), "--json".into()],
        "simulate navion --duration 2"
            .split(' ')
            .map(String::from)
            .collect(),
        "dutch-roll navion --crosswind step:-5,1 --duration 2"
            .split(' ')
            .map(String::from)
            .collect(),
        "sweep navion --param Cm_alpha=-1.2,-0.6 --duration 2"
            .split(' ')
            .map(String::from)
            .collect(),
        "bode navion --from elevator --to q --points 25 --csv"
            .split(' ')
            .map(String::from)
            .collect(),
        "bode navion --from elevator --to q --points 25"
            .split(' ')
            .map(String::from)
            .collect(),
        vec!["derivatives".into(), "uav".into()],
        vec![
            "fit".into(),
            "forced".into(),
            i("forced_pitch.csv"),
            "--axis".into(),
            "pitch".into(),
        ],
        vec![
            "fit".into(),
            "static".into(),
            i("static_beta.csv"),
            "--angle".into(),
            "beta".into(),
        ],
        "design-input --controls elevator,aileron --band 0.2,2 --period 10 --amplitude 2,2"
            .split(' ')
            .map(String::from)
            .collect(),
        vec![
            "identify".into(),
            i("flight_navion.csv"),
            "--aircraft".into(),
            "navion".into(),
            "--axes".into(),
            "longitudinal".into(),
        ],
        vec![
            "fit".into(),
            "free".into(),
            i("free_on.csv"),
            "--wind-off".into(),
            i("free_off.csv"),
            "--inertia".into(),
            "0.5".into(),
        ],
    ]
}

#[test]
fn every_command_to_dev_full_is_an_error_naming_stdout_not_a_panic() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return; // no /dev/full on this system: nothing to test
    };
    for args in commands() {
        let out = Command::new(binary())
            .args(&args)
            .stdout(Stdio::from(full.try_clone().unwrap()))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains("writing to standard output"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn every_command_piped_into_a_closed_reader_ends_quietly() {
    for args in commands() {
        let mut child = Command::new(binary())
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take()); // `| true`: the reader is gone before anything is written
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(out.status.success(), "{args:?}: {err}");
    }
}
