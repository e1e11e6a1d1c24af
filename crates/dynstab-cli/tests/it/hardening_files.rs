//! Issue 22, items 4 and 14: inputs are read with a size cap from regular files only (never a
//! device or a FIFO), every file read while parsing (AFILE, BFIL) is protected from the outputs,
//! and `export jsbsim` replaces its files as one set.

use std::path::Path;
use std::time::{Duration, Instant};

use crate::cli_support::{fails, path_str as s, repo, run};

/// bd.avl's fuselage pod under a plain wing: its BODY reads `BFIL fuseBD.dat` and the wing's
/// root section `AFILE foil.dat`, both next to the file, in `dir`. Returns the .avl path.
fn geometry_with_files(dir: &Path, bfil: &str, afile: &str) -> String {
    let data = repo().join("crates/dynstab/tests/data/avl");
    std::fs::copy(data.join("fuseBD.dat"), dir.join("fuseBD.dat")).unwrap();
    std::fs::write(
        dir.join("foil.dat"),
        "foil\n1 0\n0.5 0.06\n0 0\n0.5 -0.02\n1 0\n",
    )
    .unwrap();
    let text = format!(
        "pod and wing\n0.0\n0 0 0.0\n30.0 3.0 10.0\n0.75 0 0\n0.0\nBODY\nFuse pod\n12 1.0\nTRANSLATE\n-1.0 0 -0.2\nBFIL\n{bfil}\n\
         SURFACE\nWing\n8 1.0 12 1.0\nYDUPLICATE\n0.0\nSECTION\n0 0 0 3 0\nAFILE\n{afile}\nSECTION\n0 5 0 3 0\n"
    );
    let path = dir.join("pod.avl");
    std::fs::write(&path, text).unwrap();
    s(&path).to_string()
}

/// Runs a command that must fail at once (a guard, not a hang or an allocation abort).
fn fails_fast(args: &[&str], needles: &[&str]) -> String {
    let start = Instant::now();
    let err = fails(args, needles);
    // Generous: the point is that it does not read a device without end.
    assert!(
        start.elapsed() < Duration::from_secs(30),
        "{args:?} took {:?}",
        start.elapsed()
    );
    err
}

#[cfg(unix)]
#[test]
fn devices_and_fifos_are_refused_as_inputs() {
    let dir = tempfile::tempdir().unwrap();
    // A BODY outline read from /dev/zero (a BFIL inside the geometry).
    let avl = geometry_with_files(dir.path(), "/dev/zero", "foil.dat");
    fails_fast(&["derivatives", &avl], &["/dev/zero", "not a regular file"]);
    // An AVL run file and a forced-oscillation record named on the command line.
    let good = geometry_with_files(dir.path(), "fuseBD.dat", "foil.dat");
    fails_fast(
        &["derivatives", &good, "--run", "/dev/zero"],
        &["/dev/zero", "not a regular file"],
    );
    fails_fast(
        &[
            "fit",
            "forced",
            "/dev/zero",
            "--axis",
            "pitch",
            "--amplitude",
            "1",
            "--frequency",
            "1",
        ],
        &["/dev/zero", "not a regular file"],
    );
    // A FIFO nobody writes to: refused before it is opened (an open would block for ever).
    let fifo = dir.path().join("history.csv");
    assert!(
        std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    fails_fast(
        &[
            "fit",
            "forced",
            s(&fifo),
            "--axis",
            "pitch",
            "--amplitude",
            "1",
            "--frequency",
            "1",
        ],
        &["history.csv", "not a regular file"],
    );
    fails_fast(&["modes", s(&fifo)], &["history.csv", "not a regular file"]);
}

#[test]
fn the_geometry_with_its_files_runs() {
    // The fixture itself is valid, so the refusals above and below are the guards' doing.
    let dir = tempfile::tempdir().unwrap();
    let avl = geometry_with_files(dir.path(), "fuseBD.dat", "foil.dat");
    let (code, out, err) = run(&["derivatives", &avl, "--json"]);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(
        doc["totals"]["CL"].as_f64().is_some_and(f64::is_finite),
        "{doc}"
    );
}

#[test]
fn files_named_inside_an_input_are_protected_from_the_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let avl = geometry_with_files(dir.path(), "fuseBD.dat", "foil.dat");
    let foil = dir.path().join("foil.dat");
    let body = dir.path().join("fuseBD.dat");
    let (foil_before, body_before) = (std::fs::read(&foil).unwrap(), std::fs::read(&body).unwrap());
    fails(
        &["derivatives", &avl, "--loading", s(&foil)],
        &["foil.dat", "also an input file"],
    );
    fails(
        &[
            "derivatives",
            &avl,
            "--write-aero",
            s(&body),
            "--mass",
            "examples/uav.mass",
            "--speed",
            "20",
        ],
        &["fuseBD.dat", "also an input file"],
    );
    assert_eq!(std::fs::read(&foil).unwrap(), foil_before);
    assert_eq!(std::fs::read(&body).unwrap(), body_before);
}

#[test]
fn two_outputs_of_one_command_may_not_share_a_path() {
    let dir = tempfile::tempdir().unwrap();
    let avl = geometry_with_files(dir.path(), "fuseBD.dat", "foil.dat");
    let out = dir.path().join("same.txt");
    fails(
        &[
            "derivatives",
            &avl,
            "--loading",
            s(&out),
            "--write-aero",
            s(&out),
            "--mass",
            "examples/uav.mass",
            "--speed",
            "20",
        ],
        &["same.txt", "twice"],
    );
    assert!(!out.exists(), "nothing may be written");
}

#[test]
fn a_failed_jsbsim_export_leaves_the_previous_export_whole() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("jsbsim");
    let (code, _, err) = run(&["export", "jsbsim", "navion", "-o", s(&root)]);
    assert_eq!(code, 0, "{err}");
    let aircraft = root.join("aircraft/navion/navion.xml");
    let trim = root.join("aircraft/navion/trim.xml");
    let (xml, ic) = (
        std::fs::read(&aircraft).unwrap(),
        std::fs::read(&trim).unwrap(),
    );
    // The scripts folder becomes a file: the second export (at another speed, so every file
    // would change) cannot write its script and must replace none of the three.
    std::fs::remove_dir_all(root.join("scripts")).unwrap();
    std::fs::write(root.join("scripts"), "in the way").unwrap();
    let (code, _, err) = run(&[
        "export",
        "jsbsim",
        "navion",
        "--speed",
        "60",
        "-o",
        s(&root),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("scripts"), "{err}");
    assert_eq!(std::fs::read(&aircraft).unwrap(), xml);
    assert_eq!(std::fs::read(&trim).unwrap(), ic);
    let leftovers: Vec<_> = std::fs::read_dir(root.join("aircraft/navion"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".tmp-"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}
