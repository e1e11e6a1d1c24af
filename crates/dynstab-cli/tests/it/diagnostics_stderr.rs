//! Issue 22, item 19: diagnostics (warnings, notes) go to standard error and the result alone
//! to standard output, so `--json > out.json` is always one valid JSON document and a text
//! table piped on holds no `warning:` lines.

use serde_json::Value;

use crate::cli_support::run;

/// Runs a command expected to succeed with warnings: stdout is the result alone, stderr holds
/// every warning of the result (the JSON's `warnings`, when `json`).
fn split_streams(args: &[&str]) -> (String, String) {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    // A diagnostic is a line of its own (a table's footnote, "  note: ωn²|φ/β| …" under the
    // levels, is part of the result).
    for line in out.lines() {
        assert!(
            !line.starts_with("warning:"),
            "{args:?}: a warning on stdout: {out}"
        );
        assert!(
            !line.starts_with("note:"),
            "{args:?}: a note on stdout: {out}"
        );
    }
    (out, err)
}

#[test]
fn warnings_of_seed2_go_to_stderr_and_its_json_stays_valid() {
    // seed2-fighter flies at Mach 0.894 outside its derivatives' Mach range and fixes a
    // density that is not the atmosphere's: two warnings in `modes`.
    for command in ["modes", "trim"] {
        // With --json the warnings are the document's `warnings`, and stdout is that document.
        let (out, _) = split_streams(&[command, "examples/seed2-fighter.toml", "--json"]);
        let doc: Value = serde_json::from_str(&out)
            .unwrap_or_else(|e| panic!("{command}: stdout is not one JSON document: {e}: {out}"));
        let warnings = doc["warnings"].as_array().expect("the document's warnings");
        assert!(!warnings.is_empty(), "{command}: {doc}");
        // As text, the table on stdout and the same warnings on stderr.
        let (text, err) = split_streams(&[command, "examples/seed2-fighter.toml"]);
        assert!(!text.is_empty(), "{command}: no table on stdout");
        for w in warnings {
            let w = w.as_str().unwrap();
            assert!(
                err.contains(&format!("warning: {w}")),
                "{command}: '{w}' not on stderr: {err}"
            );
        }
        assert!(err.contains("Mach 0.894"), "{command}: {err}");
    }
    // `simulate` prints text only: the summary on stdout, its warnings on stderr.
    let (text, err) = split_streams(&["simulate", "examples/seed2-fighter.toml"]);
    assert!(text.contains("Simulated seed2-fighter"), "{text}");
    assert!(err.contains("warning:"), "{err}");
}

#[test]
fn notes_go_to_stderr() {
    // A deprecated spelling gives a note; the result on stdout stays valid JSON.
    let (out, err) = split_streams(&["trim", "navion", "--airspeed", "50", "--json"]);
    assert!(err.contains("note: --airspeed is deprecated"), "{err}");
    let doc: Value = serde_json::from_str(&out).unwrap();
    assert!(doc["alpha_rad"].as_f64().unwrap().is_finite(), "{doc}");
}
