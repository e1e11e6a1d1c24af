//! Running the `dynstab` binary from the CLI tests: one way to run it and to assert that it
//! failed cleanly, shared by the hardening and resource-limit tests.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The release binary under test.
pub fn binary() -> PathBuf {
    assert_cmd::cargo::cargo_bin("dynstab")
}

/// The repository root (examples/, crates/*/tests/data).
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs `dynstab ARGS` in the repository root: (exit code, −1 for a signal; stdout; stderr).
pub fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(binary())
        .args(args)
        .current_dir(repo())
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs and requires a clean failure: exit code 1 (an error, not a panic's 101 or a signal),
/// no panic message, and every one of `needles` in the error. Returns the error text.
pub fn fails(args: &[&str], needles: &[&str]) -> String {
    let (code, out, err) = run(args);
    assert_eq!(code, 1, "{args:?} should fail with exit 1: {out}{err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert!(!err.contains("capacity overflow"), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: '{n}' not in: {err}");
    }
    err
}

/// Writes `bytes` to `dir/name` and returns the path as text.
pub fn write(dir: &Path, name: &str, bytes: &[u8]) -> String {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    path_str(&p).to_string()
}

/// A path as the `&str` argument of a command line (test paths are UTF-8).
pub fn path_str(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The binary as an `assert_cmd` command, for tests that build their arguments from paths.
pub fn dynstab() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("dynstab").unwrap()
}

/// Fails the test with the run's error text unless it succeeded.
pub fn assert_success(out: &std::process::Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The JSON document a successful run printed; fails with its error text otherwise.
pub fn json_of(out: &std::process::Output) -> serde_json::Value {
    assert_success(out);
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Runs `dynstab ARGS` and returns the JSON document it printed (it must succeed).
pub fn json(args: &[&str]) -> serde_json::Value {
    json_of(&dynstab().args(args).output().unwrap())
}

/// The library crate's test data folder (crates/dynstab/tests/data).
pub fn test_data() -> PathBuf {
    repo().join("crates/dynstab/tests/data")
}

/// A file of AVL's distribution examples and their references (crates/dynstab/tests/data/avl,
/// its ORIGIN.md), as a command-line argument.
pub fn avl_data(name: &str) -> String {
    test_data().join("avl").join(name).display().to_string()
}
