//! Before/after snapshot of every machine-readable document the CLI prints.
//!
//! `tests/snapshots/commands.txt` lists one command per line; the `.json` / `.csv` beside it were
//! written by the binary *before* the architecture refactor (issue 8). Each command is run again
//! and its output compared: the same keys, the same strings, numbers equal to 1e-9 relative
//! (1e-12 absolute for values that are zero by symmetry). Fields that legitimately change are
//! listed with their reason in `tests/snapshots/DIFFERENCES.md` (one `NAME /json/pointer` per
//! line, `*` for every document); nothing else may differ. A renamed key is listed as
//! `NAME /old/pointer -> /new/pointer`: the snapshot's value at the old pointer is compared with
//! the new output's value at the new pointer, so a renamed value is still checked and a rename
//! that is not listed fails. A pointer segment `*` stands for every array index or key there
//! (`/coefficients/*/per_cycle/*/t_start`); a rename's `*`s fill the new pointer's in order.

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

/// A renamed key: the snapshot's value at `old` is the output's value at `new`.
#[derive(Debug, Clone, PartialEq)]
struct Rename {
    old: String,
    new: String,
}

/// The documented differences of one document (or of `*`, every document).
#[derive(Debug, Clone, Default, PartialEq)]
struct Allowed {
    /// Pointers not compared.
    skip: Vec<String>,
    /// Keys compared under their new name.
    renames: Vec<Rename>,
}

impl Allowed {
    fn extend(&mut self, other: &Allowed) {
        self.skip.extend(other.skip.iter().cloned());
        self.renames.extend(other.renames.iter().cloned());
    }
}

/// Documented differences: snapshot name (or `*`) → pointers not compared and renamed keys.
fn allowed() -> BTreeMap<String, Allowed> {
    let text = std::fs::read_to_string(folder().join("DIFFERENCES.md")).expect("DIFFERENCES.md");
    parse_allowed(&text)
}

/// Reads the list items "- `NAME /pointer` — reason" and "- `NAME /old -> /new` — reason".
fn parse_allowed(text: &str) -> BTreeMap<String, Allowed> {
    let mut map: BTreeMap<String, Allowed> = BTreeMap::new();
    for line in text.lines() {
        let Some(rest) = line.strip_prefix("- `") else {
            continue;
        };
        let Some((entry, _)) = rest.split_once('`') else {
            continue;
        };
        let words: Vec<&str> = entry.split_whitespace().collect();
        match words[..] {
            [name, pointer] => map
                .entry(name.to_string())
                .or_default()
                .skip
                .push(pointer.to_string()),
            [name, old, "->", new] => {
                assert_eq!(
                    old.matches("/*").count(),
                    new.matches("/*").count(),
                    "DIFFERENCES.md: `{entry}`: the old and the new pointer need as many `*`"
                );
                map.entry(name.to_string())
                    .or_default()
                    .renames
                    .push(Rename {
                        old: old.to_string(),
                        new: new.to_string(),
                    });
            }
            _ => panic!(
                "DIFFERENCES.md: `{entry}` is neither `NAME /pointer` nor `NAME /old -> /new`"
            ),
        }
    }
    map
}

/// Whether `path` is matched by `pattern` (`*` matching any one segment).
fn pointer_matches(pattern: &str, path: &str) -> bool {
    let (p, q): (Vec<&str>, Vec<&str>) = (pattern.split('/').collect(), path.split('/').collect());
    p.len() == q.len() && p.iter().zip(&q).all(|(a, b)| a == b || *a == "*")
}

/// Every concrete pointer of `value` that `pattern` matches, with the segments its `*`s took.
fn expand(value: &Value, pattern: &str) -> Vec<(String, Vec<String>)> {
    fn walk(
        v: &Value,
        segments: &[&str],
        path: String,
        taken: Vec<String>,
        out: &mut Vec<(String, Vec<String>)>,
    ) {
        let Some((first, rest)) = segments.split_first() else {
            out.push((path, taken));
            return;
        };
        let children: Vec<(String, &Value)> = match (v, *first) {
            (Value::Object(m), "*") => m.iter().map(|(k, x)| (k.clone(), x)).collect(),
            (Value::Array(a), "*") => a
                .iter()
                .enumerate()
                .map(|(i, x)| (i.to_string(), x))
                .collect(),
            (Value::Object(m), k) => m.get(k).map(|x| (k.to_string(), x)).into_iter().collect(),
            (Value::Array(a), k) => k
                .parse::<usize>()
                .ok()
                .and_then(|i| a.get(i))
                .map(|x| (k.to_string(), x))
                .into_iter()
                .collect(),
            _ => Vec::new(),
        };
        for (k, x) in children {
            let mut t = taken.clone();
            if *first == "*" {
                t.push(k.clone());
            }
            walk(x, rest, format!("{path}/{k}"), t, out);
        }
    }
    let segments: Vec<&str> = pattern.split('/').skip(1).collect();
    let mut out = Vec::new();
    walk(value, &segments, String::new(), Vec::new(), &mut out);
    out
}

/// `pattern` with its `*`s replaced, in order, by `taken`.
fn fill(pattern: &str, taken: &[String]) -> String {
    let mut it = taken.iter();
    pattern
        .split('/')
        .map(|s| match s {
            "*" => it.next().expect("as many segments as `*`").as_str(),
            s => s,
        })
        .collect::<Vec<_>>()
        .join("/")
}

/// Removes the value at a concrete pointer of an object key, returning it.
fn take(value: &mut Value, pointer: &str) -> Option<Value> {
    let (parent, key) = pointer.rsplit_once('/')?;
    value.pointer_mut(parent)?.as_object_mut()?.remove(key)
}

/// Compares two whole documents with their documented differences: every rename's old value
/// (snapshot) against its new value (output), then the rest key by key. A rename that matches
/// nothing in `before` is counted in `unused` (an entry for a key that no longer exists).
fn compare_documents(
    before: &Value,
    after: &Value,
    allowed: &Allowed,
    used: &mut [bool],
    out: &mut Vec<String>,
) {
    let (mut before, mut after) = (before.clone(), after.clone());
    for (rename, used) in allowed.renames.iter().zip(used.iter_mut()) {
        for (old, taken) in expand(&before, &rename.old) {
            *used = true;
            let new = fill(&rename.new, &taken);
            let va = take(&mut before, &old).expect("a rename ends in an object key");
            match take(&mut after, &new) {
                Some(vb) => compare(&format!("{old} -> {new}"), &va, &vb, &[], out),
                None => out.push(format!("{old} -> {new}: renamed key missing after")),
            }
        }
    }
    compare("", &before, &after, &allowed.skip, out);
}

fn numbers_close(a: f64, b: f64) -> bool {
    (a - b).abs() <= REL * a.abs().max(b.abs()) + ABS
}

fn compare(path: &str, before: &Value, after: &Value, skip: &[String], out: &mut Vec<String>) {
    let skipped = |p: &str| skip.iter().any(|s| pointer_matches(s, p));
    if skipped(path) {
        return;
    }
    match (before, after) {
        (Value::Object(a), Value::Object(b)) => {
            for (k, va) in a {
                let p = format!("{path}/{k}");
                match b.get(k) {
                    Some(vb) => compare(&p, va, vb, skip, out),
                    None if skipped(&p) => {}
                    None => out.push(format!("{p}: missing after")),
                }
            }
            for k in b.keys() {
                let p = format!("{path}/{k}");
                if !a.contains_key(k) && !skipped(&p) {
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
    let every = allowed.get("*").cloned().unwrap_or_default();
    // Whether each `*` rename matched in some document.
    let mut every_used = vec![false; every.renames.len()];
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
            let own = allowed.get(&name).cloned().unwrap_or_default();
            let mut these = every.clone();
            these.extend(&own);
            let mut used = vec![false; these.renames.len()];
            compare_documents(&before, &after, &these, &mut used, &mut diffs);
            let (for_every, for_this) = used.split_at(every.renames.len());
            for (u, &v) in every_used.iter_mut().zip(for_every) {
                *u |= v;
            }
            for (r, _) in own.renames.iter().zip(for_this).filter(|(_, u)| !**u) {
                diffs.push(format!(
                    "listed rename {} -> {} matches nothing",
                    r.old, r.new
                ));
            }
        }
        failures.extend(diffs.into_iter().map(|d| format!("{name}: {d}")));
    }
    for (r, _) in every.renames.iter().zip(&every_used).filter(|(_, u)| !**u) {
        failures.push(format!(
            "* rename {} -> {} matches no document",
            r.old, r.new
        ));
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

#[test]
fn a_rename_is_compared_under_its_new_key_and_an_unlisted_one_is_reported() {
    let before: Value = serde_json::json!({
        "trim": {"alpha": 0.1, "CL": 0.4},
        "coefficients": {
            "CL": {"per_cycle": [{"t_start": 0.0}, {"t_start": 1.0}]},
            "Cm": {"per_cycle": [{"t_start": 0.0}]}
        }
    });
    let after: Value = serde_json::json!({
        "trim": {"alpha_rad": 0.1, "CL": 0.4},
        "coefficients": {
            "CL": {"per_cycle": [{"t_start_s": 0.0}, {"t_start_s": 1.0}]},
            "Cm": {"per_cycle": [{"t_start_s": 0.0}]}
        }
    });
    let run = |text: &str, after: &Value| {
        let allowed = parse_allowed(text).remove("x").unwrap_or_default();
        let mut used = vec![false; allowed.renames.len()];
        let mut out = Vec::new();
        compare_documents(&before, after, &allowed, &mut used, &mut out);
        (out, used)
    };
    let listed = "- `x /trim/alpha -> /trim/alpha_rad` — units\n\
                  - `x /coefficients/*/per_cycle/*/t_start -> /coefficients/*/per_cycle/*/t_start_s` — units\n";
    // Listed: nothing differs, and both entries were used.
    let (out, used) = run(listed, &after);
    assert!(out.is_empty(), "{out:?}");
    assert_eq!(used, [true, true]);
    // Not listed: the old key is missing and the new one is new, at every place.
    let (out, _) = run("- `x /trim/alpha -> /trim/alpha_rad` — units\n", &after);
    assert_eq!(out.len(), 6, "{out:?}");
    assert!(out.contains(&"/coefficients/CL/per_cycle/1/t_start: missing after".to_string()));
    assert!(out.contains(&"/coefficients/Cm/per_cycle/0/t_start_s: new after".to_string()));
    let (out, _) = run("", &after);
    assert!(
        out.contains(&"/trim/alpha: missing after".to_string()),
        "{out:?}"
    );
    assert!(
        out.contains(&"/trim/alpha_rad: new after".to_string()),
        "{out:?}"
    );
    // Listed, but the value moved: still a difference, named by both pointers.
    let mut moved = after.clone();
    moved["coefficients"]["CL"]["per_cycle"][1]["t_start_s"] = serde_json::json!(1.5);
    let (out, _) = run(listed, &moved);
    assert_eq!(
        out,
        ["/coefficients/CL/per_cycle/1/t_start -> /coefficients/CL/per_cycle/1/t_start_s: 1 → 1.5"]
    );
    // Listed under another new name than the output's: the renamed key is missing.
    let (out, _) = run("- `x /trim/alpha -> /trim/alpha_deg` — units\n", &after);
    assert!(
        out.contains(&"/trim/alpha -> /trim/alpha_deg: renamed key missing after".to_string()),
        "{out:?}"
    );
    // A listed rename of a key the snapshot does not have is not used (the caller reports it).
    let (_, used) = run("- `x /trim/beta -> /trim/beta_rad` — units\n", &after);
    assert_eq!(used, [false]);
}
