//! The CLI prints what the library's outcomes show (`dynstab::commands::CommandOutput`): for
//! `simulate`, `oscillate` (and `--write-aero`), `export jsbsim|avl|state-space` and `report`,
//! the binary's standard output is the outcome's `text()` (with the lines about the files it
//! wrote, which the outcomes give as `text_with_files` / `text_written_to`) and its `--json`
//! document is `json()`, for the same options given as flags and as a request.

use std::path::Path;

use dynstab::commands::{self, CommandOutput, parse_request};
use serde_json::{Value, json};

use crate::cli_support;
use cli_support::{repo, run};

/// AR-8 flat plate, 2 chordwise × 3 strips per half (a lattice that oscillates in
/// milliseconds).
const PLATE: &str = include_str!("../../../dynstab/tests/data/plate-ar8-2x3.toml");

/// A request of type `R` from a JSON value.
fn request<R: serde::Serialize + serde::de::DeserializeOwned>(value: Value) -> R {
    parse_request(&value.to_string()).unwrap_or_else(|e| panic!("{value}: {e}"))
}

/// Runs `dynstab ARGS` and requires success: (stdout, stderr).
fn ok(args: &[&str]) -> (String, String) {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    (out, err)
}

/// A path as a command-line argument.
fn arg(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `examples/NAME` as an absolute path.
fn example(name: &str) -> String {
    repo().join("examples").join(name).display().to_string()
}

/// Every `warning:` line of `stderr`, without the prefix.
fn warnings_of(stderr: &str) -> Vec<String> {
    stderr
        .lines()
        .filter_map(|l| l.strip_prefix("warning: "))
        .map(String::from)
        .collect()
}

/// The oscillate table with its wall-clock timings (`setup X s, stepping Y s`) cut off: the
/// only text two identical runs may differ in.
fn without_timing_text(text: &str) -> String {
    text.lines()
        .map(|l| l.split("; setup ").next().unwrap_or(l))
        .collect::<Vec<_>>()
        .join("\n")
}

/// A JSON document with the unsteady lattice's timings (`setup_s`, `stepping_s`) set to 0.
fn without_timings(mut v: Value) -> Value {
    fn walk(v: &mut Value) {
        match v {
            Value::Object(m) => {
                for (k, x) in m.iter_mut() {
                    if k == "setup_s" || k == "stepping_s" || k == "timing_s" {
                        *x = json!(0.0);
                    } else {
                        walk(x);
                    }
                }
            }
            Value::Array(a) => a.iter_mut().for_each(walk),
            _ => {}
        }
    }
    walk(&mut v);
    v
}

#[test]
fn simulate_prints_the_outcome_and_writes_its_columns() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let flags = [
        "simulate",
        "navion",
        "--duration",
        "2",
        "--input",
        "elevator:doublet:2:0.5",
        "--output-dt",
        "0.05",
    ];
    let lib = commands::simulate::run(&request(json!({
        "aircraft": "navion", "duration": 2.0, "input": ["elevator:doublet:2:0.5"],
        "output_dt": 0.05
    })))
    .unwrap();
    let mut args = flags.to_vec();
    args.extend(["-o", arg(&csv)]);
    let (out, err) = ok(&args);
    assert_eq!(out, lib.text_with_files(Some(&csv), None));
    assert_eq!(
        out.replace(&format!(", CSV {}", csv.display()), ""),
        lib.text()
    );
    assert_eq!(warnings_of(&err), lib.warnings());
    // The CSV read back is the outcome's columns, value for value (both rounded as the CSV).
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let (names, units, values) = lib.columns();
    assert_eq!(lines.next().unwrap(), names.join(","));
    assert_eq!(units[0], "s");
    let parsed: Vec<f64> = lines
        .flat_map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()))
        .collect();
    assert_eq!(parsed, values);
    assert_eq!(parsed.len(), lib.written.samples.len() * names.len());

    let mut args = flags.to_vec();
    args.push("--json");
    let (out, _) = ok(&args);
    let printed: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(printed, lib.json().unwrap());
}

#[test]
fn oscillate_prints_the_outcome_of_one_run_a_sweep_and_write_aero() {
    let dir = tempfile::tempdir().unwrap();
    let g = dir.path().join("plate.toml");
    std::fs::write(&g, PLATE).unwrap();
    let g = arg(&g);
    // One run with its coarser-step check.
    let flags = [
        "oscillate",
        g,
        "--axis",
        "pitch",
        "--amplitude",
        "1",
        "--reduced-frequency",
        "0.2",
        "--cycles",
        "2",
        "--steps-per-cycle",
        "24",
    ];
    let lib = commands::oscillate::run(&request(json!({
        "geometry": g, "axis": "pitch", "amplitude": 1.0, "reduced_frequency": [0.2],
        "cycles": 2, "steps_per_cycle": 24
    })))
    .unwrap();
    let (out, err) = ok(&flags);
    assert!(out.contains("coarser Δ: relative change"), "{out}");
    assert_eq!(without_timing_text(&out), without_timing_text(&lib.text()));
    assert_eq!(warnings_of(&err), lib.warnings());
    for n in lib.notes() {
        assert!(err.contains(&format!("note: {n}\n")), "{n}: {err}");
    }
    let mut args = flags.to_vec();
    args.push("--json");
    let printed: Value = serde_json::from_str(&ok(&args).0).unwrap();
    assert_eq!(
        without_timings(printed),
        without_timings(lib.json().unwrap())
    );

    // A sweep: one table per frequency, in order; warnings numbered by run.
    let (out, err) = ok(&[
        "oscillate",
        g,
        "--axis",
        "plunge",
        "--amplitude",
        "0.01",
        "--reduced-frequency",
        "0.1,0.3",
        "--cycles",
        "2",
        "--steps-per-cycle",
        "24",
        "--no-coarse-check",
    ]);
    let lib = commands::oscillate::run(&request(json!({
        "geometry": g, "axis": "plunge", "amplitude": 0.01, "reduced_frequency": [0.1, 0.3],
        "cycles": 2, "steps_per_cycle": 24, "no_coarse_check": true
    })))
    .unwrap();
    assert_eq!(out.matches("forced plunge oscillation").count(), 2);
    assert_eq!(without_timing_text(&out), without_timing_text(&lib.text()));
    assert_eq!(warnings_of(&err), lib.warnings());

    // --write-aero: the derivatives, then the line about the file written.
    let toml = dir.path().join("unsteady.toml");
    let flags = [
        "oscillate",
        g,
        "--write-aero",
        arg(&toml),
        "--base-aircraft",
        "navion",
        "--reduced-frequency",
        "0.05",
        "--alpha",
        "2",
        "--cycles",
        "2",
        "--steps-per-cycle",
        "24",
    ];
    let lib = commands::oscillate::unsteady_aircraft(&request(json!({
        "geometry": g, "base_aircraft": "navion", "reduced_frequency": [0.05], "alpha": 2.0,
        "cycles": 2, "steps_per_cycle": 24
    })))
    .unwrap();
    let (out, err) = ok(&flags);
    assert_eq!(out, format!("{}wrote {}\n", lib.text(), toml.display()));
    assert!(lib.text().contains("CL_alphadot"), "{}", lib.text());
    for n in lib.notes() {
        assert!(err.contains(&format!("note: {n}\n")), "{n}: {err}");
    }
    assert_eq!(std::fs::read_to_string(&toml).unwrap(), lib.toml);
    let mut args = flags.to_vec();
    args.push("--json");
    let printed: Value = serde_json::from_str(&ok(&args).0).unwrap();
    assert_eq!(printed, lib.json().unwrap());
}

#[test]
fn export_prints_the_outcome_and_writes_its_files() {
    // JSBSim: the lines name the files written, which are the outcome's, at its sizes.
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("jsb");
    let (out, _) = ok(&[
        "export",
        "jsbsim",
        "navion",
        "-o",
        arg(&root),
        "--surface",
        "aileron",
    ]);
    let lib = commands::export_jsbsim::run(&request(json!({
        "aircraft": "navion", "surface": "aileron"
    })))
    .unwrap();
    assert_eq!(out, lib.text_written_to(&root));
    let doc = lib.json().unwrap();
    for ((path, text), entry) in lib.files().iter().zip(doc["files"].as_array().unwrap()) {
        let written = std::fs::read_to_string(root.join(path)).unwrap();
        assert_eq!(&written, text);
        assert_eq!(entry["bytes"], json!(written.len()));
        assert!(
            lib.text().contains(&format!(
                "{} ({} bytes)",
                entry["path"].as_str().unwrap(),
                written.len()
            )),
            "{}",
            lib.text()
        );
    }

    // AVL with a mass file: the outcome holds both texts.
    let (avl, mass) = (dir.path().join("g.avl"), dir.path().join("g.mass"));
    let uav = example("uav.avl");
    let (out, _) = ok(&[
        "export",
        "avl",
        &uav,
        "-o",
        arg(&avl),
        "--mass",
        arg(&mass),
        "--mass-kg",
        "12",
        "--ixx",
        "1",
        "--iyy",
        "2",
        "--izz",
        "3",
    ]);
    let lib = commands::export_avl::run(&request(json!({
        "geometry": uav, "mass_kg": 12.0, "ixx": 1.0, "iyy": 2.0, "izz": 3.0
    })))
    .unwrap();
    assert_eq!(out, lib.text_written_to(&avl, Some(&mass)));
    let doc = lib.json().unwrap();
    assert_eq!(doc["avl"], json!(std::fs::read_to_string(&avl).unwrap()));
    assert_eq!(doc["mass"], json!(std::fs::read_to_string(&mass).unwrap()));

    // State space: without -o the text is the document in the format asked; with it, the
    // file holds that text.
    for format in ["json", "csv", "m"] {
        let (out, _) = ok(&["export", "state-space", "navion", "--format", format]);
        let lib = commands::state_space::run(&request(json!({
            "aircraft": "navion", "format": format
        })))
        .unwrap();
        assert_eq!(out, lib.text(), "{format}");
        if format == "json" {
            let printed: Value = serde_json::from_str(&out).unwrap();
            assert_eq!(printed, lib.json().unwrap());
        }
    }
    let file = dir.path().join("ss.m");
    let (out, _) = ok(&[
        "export",
        "state-space",
        "navion",
        "--format",
        "m",
        "-o",
        arg(&file),
    ]);
    assert!(
        out.starts_with("Exported the state-space models of "),
        "{out}"
    );
    let lib =
        commands::state_space::run(&request(json!({"aircraft": "navion", "format": "m"}))).unwrap();
    assert_eq!(std::fs::read_to_string(&file).unwrap(), lib.text());
}

#[test]
fn report_prints_the_outcome_and_its_page_is_the_outcome_html() {
    let dir = tempfile::tempdir().unwrap();
    let page = dir.path().join("r.html");
    let (out, err) = ok(&[
        "report",
        "navion",
        "--class",
        "II",
        "--category",
        "B",
        "-o",
        arg(&page),
    ]);
    let lib = commands::report::run(
        &request(json!({"aircraft": "navion", "class": "II", "category": "B"})),
        &mut |_| {},
    )
    .unwrap();
    let html = std::fs::read_to_string(&page).unwrap();
    assert_eq!(out, lib.text_written_to(&page, html.len()));
    assert_eq!(html, lib.html().unwrap());
    assert_eq!(warnings_of(&err), lib.warnings());
    let start = html.find("id=\"dynstab-data\">").unwrap() + "id=\"dynstab-data\">".len();
    let end = start + html[start..].find("</script>").unwrap();
    let embedded: Value = serde_json::from_str(&html[start..end].replace("<\\/", "</")).unwrap();
    assert_eq!(embedded, lib.json().unwrap());
}
