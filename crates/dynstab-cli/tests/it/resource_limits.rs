//! The panics, aborts and unbounded runs of issue 13 ("Panics and aborts today"): each is now a
//! clear error before the run starts (naming the estimate, the cap and the flag that raises it)
//! or a correct answer, never a panic, a `capacity overflow` or an allocation abort.

use std::path::PathBuf;
use std::process::Output;

use crate::cli_support;
use cli_support::{assert_success, fails as refused};

fn dynstab(args: &[&str]) -> Output {
    std::process::Command::new(cli_support::binary())
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn sweep_param_count_u64_max_is_refused_not_a_capacity_overflow() {
    refused(
        &[
            "sweep",
            "navion",
            "--param",
            "Cm_alpha=0:1:18446744073709551615",
        ],
        &["COUNT", "1000000"],
    );
}

#[test]
fn bode_points_u64_max_is_refused_with_the_estimate_and_the_flag() {
    refused(
        &[
            "bode",
            "navion",
            "--from",
            "elevator",
            "--to",
            "q",
            "--points",
            "18446744073709551615",
        ],
        &["frequencies", "memory", "cap of 4.0 GiB", "--max-memory"],
    );
}

#[test]
fn bode_points_1e9_is_refused_not_an_allocation_abort() {
    refused(
        &[
            "bode",
            "navion",
            "--from",
            "elevator",
            "--to",
            "q",
            "--points",
            "1000000000",
        ],
        &["GiB", "--max-memory"],
    );
}

#[test]
fn bode_points_1e7_is_refused_for_its_processor_time() {
    refused(
        &[
            "bode", "navion", "--from", "elevator", "--to", "q", "--points", "10000000",
        ],
        &["processor time", "--max-cpu"],
    );
}

#[test]
fn simulate_duration_100000_dt_0_001_is_refused_not_an_allocation_abort() {
    refused(
        &[
            "simulate",
            "navion",
            "--duration",
            "100000",
            "--dt",
            "0.001",
        ],
        &["100000001 rows", "GiB", "--max-memory"],
    );
}

#[test]
fn simulate_with_a_nanosecond_dryden_step_is_refused() {
    refused(
        &[
            "simulate",
            "navion",
            "--duration",
            "30",
            "--wind",
            "dryden:1,100,50,1,1e-9",
        ],
        &["memory", "--max-memory"],
    );
}

#[test]
fn sweep_of_1e5_runs_is_refused_before_it_starts() {
    refused(
        &["sweep", "navion", "--param", "Cm_alpha=-1:0:100000"],
        &["sweep of 100000 runs", "--max-memory"],
    );
}

#[test]
fn dutch_roll_with_a_long_dryden_gust_is_refused_for_its_memory() {
    // 1.5e6 s at dt 0.3: 5.0e6 steps (accepted by the step cap) but 1.5e8 Dryden samples at
    // the generator's 0.01 s: 1.2 GB of turbulence plus 0.4 GB of rows, 16 s estimated.
    let long = [
        "dutch-roll",
        "navion",
        "--gust",
        "dryden:1,100",
        "--duration",
        "1.5e6",
        "--dt",
        "0.3",
    ];
    let mut capped = long.to_vec();
    capped.extend(["--max-memory", "1"]);
    refused(
        &capped,
        &[
            "Dutch-roll run of 5000001 rows",
            "150000002 turbulence samples",
            "cap of 1.0 GiB",
            "--max-memory",
        ],
    );
    let mut slow = long.to_vec();
    slow.extend(["--max-cpu", "5"]);
    refused(&slow, &["Dutch-roll run", "processor time", "--max-cpu"]);
}

#[test]
fn dutch_roll_within_the_caps_runs() {
    let out = dynstab(&[
        "dutch-roll",
        "navion",
        "--gust",
        "dryden:1,100",
        "--duration",
        "10",
        "--max-memory",
        "0.01",
        "--max-cpu",
        "1",
    ]);
    assert_success(&out);
}

#[test]
fn derivatives_obeys_the_memory_and_processor_time_caps() {
    // examples/uav.avl: a few hundred vortices, well inside the default caps.
    let uav = cli_support::repo().join("examples/uav.avl");
    let uav = uav.to_str().unwrap();
    let out = dynstab(&["derivatives", uav]);
    assert_success(&out);
    refused(
        &["derivatives", uav, "--max-memory", "0.000001"],
        &["vortices needs about", "the memory cap"],
    );
    refused(
        &["derivatives", uav, "--max-cpu", "0.000001"],
        &["processor time (estimate)", "the cap of 0.0 s"],
    );
}

#[test]
fn the_caps_are_overridable_by_flag_and_bad_caps_are_named() {
    // A tiny memory cap refuses an ordinary run; a sufficient one lets it through.
    refused(
        &[
            "simulate",
            "navion",
            "--duration",
            "2",
            "--max-memory",
            "0.000001",
        ],
        &["cap of 1 KiB", "--max-memory"],
    );
    let out = dynstab(&["simulate", "navion", "--duration", "2", "--max-memory", "1"]);
    assert_success(&out);
    refused(
        &["simulate", "navion", "--duration", "2", "--max-memory", "0"],
        &["--max-memory must be a positive number"],
    );
    refused(
        &[
            "bode",
            "navion",
            "--from",
            "elevator",
            "--to",
            "q",
            "--max-cpu",
            "nan",
        ],
        &["--max-cpu must be a positive number"],
    );
}

fn navion_with(key: &str, value: &str) -> (tempfile::TempDir, PathBuf) {
    let text = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/navion.toml"),
    )
    .unwrap();
    let line = text
        .lines()
        .find(|l| l.starts_with(&format!("{key} =")))
        .unwrap()
        .to_string();
    let text = text.replace(&line, &format!("{key} = {value}"));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("big.toml");
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

#[test]
fn modes_with_a_derivative_of_1e200_does_not_panic_in_the_svd() {
    for value in ["1e155", "1e200", "-1e300"] {
        let (_dir, path) = navion_with("Cm_q", value);
        let out = dynstab(&["modes", path.to_str().unwrap(), "--json"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "Cm_q = {value}: {err}");
        assert!(
            !err.contains("Singular value was NaN"),
            "Cm_q = {value}: {err}"
        );
        // Either a clear error or a document; never a crash signal (exit code absent).
        assert!(out.status.code().is_some(), "Cm_q = {value}: killed");
    }
}

#[test]
fn lattice_memory_estimates_do_not_saturate_and_tell_two_lattices_apart() {
    let dir = tempfile::tempdir().unwrap();
    let uav = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/uav.avl"),
    )
    .unwrap();
    let mut messages = Vec::new();
    for nchord in ["900000", "500000"] {
        let text = uav.replacen(
            "8        1.0      24     1.0",
            &format!("{nchord} 1.0 900000 1.0"),
            1,
        );
        assert_ne!(text, uav, "the panel line of examples/uav.avl changed");
        let path = dir.path().join(format!("big{nchord}.avl"));
        std::fs::write(&path, text).unwrap();
        let err = refused(&["derivatives", path.to_str().unwrap()], &["GiB"]);
        assert!(!err.contains("137439039488"), "{err}");
        messages.push(err);
    }
    assert_ne!(messages[0], messages[1]);
}
