//! Before/after snapshot of every machine-readable document the CLI prints.
//!
//! `tests/snapshots/commands.txt` lists one command per line; the `.json` / `.csv` beside it were
//! written by the binary *before* the architecture refactor (issue 8). Each command is run again
//! and its output compared: the same keys, the same strings, numbers equal to 1e-9 relative
//! (1e-12 absolute for values that are zero by symmetry). Fields that legitimately change are
//! listed with their reason in `tests/snapshots/DIFFERENCES.md` (one `NAME /json/pointer` per
//! line, `*` for every document); nothing else may differ.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use assert_cmd::Command;
use serde_json::Value;

const REL: f64 = 1e-9;
const ABS: f64 = 1e-12;

fn folder() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots")
}

/// (name, arguments) of every snapshot.
fn commands() -> Vec<(String, Vec<String>)> {
    let text = std::fs::read_to_string(folder().join("commands.txt")).expect("commands.txt");
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| {
            let (name, args) = l.split_once('|').expect("NAME | args");
            (
                name.trim().to_string(),
                args.split_whitespace().map(str::to_string).collect(),
            )
        })
        .collect()
}

/// Documented differences: snapshot name (or `*`) → JSON pointers not compared.
fn allowed() -> BTreeMap<String, Vec<String>> {
    let text = std::fs::read_to_string(folder().join("DIFFERENCES.md")).expect("DIFFERENCES.md");
    let mut map: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for line in text.lines() {
        // Entries are list items: "- `NAME /pointer` — reason".
        let Some(rest) = line.strip_prefix("- `") else {
            continue;
        };
        let Some((entry, _)) = rest.split_once('`') else {
            continue;
        };
        let mut it = entry.split_whitespace();
        if let (Some(name), Some(pointer)) = (it.next(), it.next()) {
            map.entry(name.to_string())
                .or_default()
                .push(pointer.to_string());
        }
    }
    map
}

fn numbers_close(a: f64, b: f64) -> bool {
    (a - b).abs() <= REL * a.abs().max(b.abs()) + ABS
}

fn compare(path: &str, before: &Value, after: &Value, skip: &[String], out: &mut Vec<String>) {
    if skip.iter().any(|s| s == path) {
        return;
    }
    match (before, after) {
        (Value::Object(a), Value::Object(b)) => {
            for (k, va) in a {
                let p = format!("{path}/{k}");
                match b.get(k) {
                    Some(vb) => compare(&p, va, vb, skip, out),
                    None if skip.contains(&p) => {}
                    None => out.push(format!("{p}: missing after")),
                }
            }
            for k in b.keys() {
                let p = format!("{path}/{k}");
                if !a.contains_key(k) && !skip.contains(&p) {
                    out.push(format!("{p}: new after"));
                }
            }
        }
        (Value::Array(a), Value::Array(b)) => {
            if a.len() != b.len() {
                out.push(format!("{path}: length {} → {}", a.len(), b.len()));
                return;
            }
            for (i, (va, vb)) in a.iter().zip(b).enumerate() {
                compare(&format!("{path}/{i}"), va, vb, skip, out);
            }
        }
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (
                a.as_f64().unwrap_or(f64::NAN),
                b.as_f64().unwrap_or(f64::NAN),
            );
            if !numbers_close(a, b) {
                out.push(format!("{path}: {a} → {b}"));
            }
        }
        (a, b) if a == b => {}
        (a, b) => out.push(format!("{path}: {a} → {b}")),
    }
}

fn compare_csv(before: &str, after: &str, out: &mut Vec<String>) {
    let (a, b): (Vec<&str>, Vec<&str>) = (before.lines().collect(), after.lines().collect());
    if a.len() != b.len() {
        out.push(format!("{} lines → {}", a.len(), b.len()));
        return;
    }
    for (row, (la, lb)) in a.iter().zip(&b).enumerate() {
        let (ca, cb): (Vec<&str>, Vec<&str>) = (la.split(',').collect(), lb.split(',').collect());
        if ca.len() != cb.len() {
            out.push(format!(
                "line {}: {} fields → {}",
                row + 1,
                ca.len(),
                cb.len()
            ));
            continue;
        }
        for (x, y) in ca.iter().zip(&cb) {
            let same = match (x.trim().parse::<f64>(), y.trim().parse::<f64>()) {
                (Ok(p), Ok(q)) => numbers_close(p, q),
                _ => x == y,
            };
            if !same {
                out.push(format!("line {}: {x} → {y}", row + 1));
            }
        }
    }
}

#[test]
fn every_document_matches_its_pre_refactor_snapshot() {
    let allowed = allowed();
    let mut failures = Vec::new();
    for (name, args) in commands() {
        let output = Command::cargo_bin("dynstab")
            .expect("binary")
            .current_dir(folder())
            .args(&args)
            .output()
            .expect("run");
        if !output.status.success() {
            failures.push(format!(
                "{name}: exit {:?}: {}",
                output.status.code(),
                String::from_utf8_lossy(&output.stderr)
            ));
            continue;
        }
        let after = String::from_utf8_lossy(&output.stdout).to_string();
        let mut diffs = Vec::new();
        if args.iter().any(|a| a == "--csv") {
            let before = std::fs::read_to_string(folder().join(format!("{name}.csv"))).unwrap();
            compare_csv(&before, &after, &mut diffs);
        } else {
            let before: Value = serde_json::from_str(
                &std::fs::read_to_string(folder().join(format!("{name}.json"))).unwrap(),
            )
            .unwrap();
            let after: Value = match serde_json::from_str(&after) {
                Ok(v) => v,
                Err(e) => {
                    failures.push(format!("{name}: not JSON: {e}"));
                    continue;
                }
            };
            let mut skip = allowed.get("*").cloned().unwrap_or_default();
            skip.extend(allowed.get(&name).cloned().unwrap_or_default());
            compare("", &before, &after, &skip, &mut diffs);
        }
        failures.extend(diffs.into_iter().map(|d| format!("{name}: {d}")));
    }
    assert!(
        failures.is_empty(),
        "{} undocumented differences:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn the_comparison_catches_a_changed_number_and_a_missing_key() {
    // The comparison itself must be able to fail.
    let a: Value = serde_json::json!({"x": 1.0, "y": {"z": [1.0, 2.0]}});
    let b: Value = serde_json::json!({"x": 1.0 + 1e-6, "y": {}});
    let mut out = Vec::new();
    compare("", &a, &b, &[], &mut out);
    assert_eq!(out.len(), 2, "{out:?}");
    let mut out = Vec::new();
    compare("", &a, &a, &[], &mut out);
    assert!(out.is_empty());
}
