//! The library's requests against the command line: for `fit forced|free|static`, `oscillate`,
//! `export jsbsim|avl|state-space` and `import vspaero`, `dynstab::commands::<cmd>::run` on a
//! request read from JSON with `parse_request` gives the document (or the files) the binary
//! gives for the same options; the old spellings `--alpha0` and `import vspaero --mass KG`
//! give what the new ones give, with a deprecation note.

use std::path::{Path, PathBuf};

use dynstab::commands::parse_request;
use serde_json::{Value, json};

use crate::cli_support;
use cli_support::{assert_success, dynstab, json_of, repo};

/// A request of type `R` from a JSON value, through the JSON text as a caller would send it.
fn request<R: serde::Serialize + serde::de::DeserializeOwned>(value: Value) -> R {
    parse_request(&value.to_string()).unwrap()
}

/// The document as JSON (what `--json` prints, read back).
fn value(document: &impl serde::Serialize) -> Value {
    serde_json::to_value(document).unwrap()
}

/// A repository file as an absolute path string.
fn file(rel: &str) -> String {
    repo()
        .join(rel)
        .canonicalize()
        .unwrap()
        .display()
        .to_string()
}

/// `value` with the wall-clock timings of the unsteady lattice (`setup_s`, `stepping_s`) set to
/// 0, at any depth: the only fields two identical runs may differ in.
fn without_timings(mut v: Value) -> Value {
    fn walk(v: &mut Value) {
        match v {
            Value::Object(m) => {
                for (k, x) in m.iter_mut() {
                    if k == "setup_s" || k == "stepping_s" {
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

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn fit_forced_request_from_json_gives_the_cli_document() {
    use dynstab::commands::fit_forced::{self, FitForcedRequest};
    let data = file("examples/data/forced-pitch.csv");
    let lib = fit_forced::run(&request::<FitForcedRequest>(
        json!({"data": data, "axis": "pitch"}),
    ))
    .unwrap();
    let printed = json_of(
        &dynstab()
            .args(["fit", "forced", &data, "--axis", "pitch", "--json"])
            .output()
            .unwrap(),
    );
    assert_eq!(printed, value(&lib.document));
    // examples/data/generate.py: CL = 0.30 + 4.60 θ + 0.030 q, Cm = 0.02 − 0.80 θ − 0.050 q.
    let cl = &printed["coefficients"]["CL"];
    assert!((num(&cl["in_phase"]) - 4.6).abs() < 0.05, "{cl}");
    assert!((num(&printed["coefficients"]["Cm"]["in_phase"]) + 0.8).abs() < 0.02);

    // With the flow, degrees and every cycle.
    let lib = fit_forced::run(&request::<FitForcedRequest>(json!({
        "data": data, "axis": "pitch", "alpha": 3.0, "units": "deg", "speed": 20.0,
        "chord": 0.24, "cycles": "all"
    })))
    .unwrap();
    let printed = json_of(
        &dynstab()
            .args(["fit", "forced", &data, "--axis", "pitch", "--alpha", "3"])
            .args(["--units", "deg", "--speed", "20", "--chord", "0.24"])
            .args(["--cycles", "all", "--json"])
            .output()
            .unwrap(),
    );
    assert_eq!(printed, value(&lib.document));
    assert!((num(&printed["alpha0_deg"]) - 3.0).abs() < 1e-12);
    assert_eq!(printed["cycles_used"], printed["cycles_available"]);
    // k = ωc/2V = 2π·1 Hz·0.24 m/(2·20 m/s).
    let k = num(&printed["reduced_frequency"]);
    assert!((k - std::f64::consts::PI * 0.24 / 20.0).abs() < 1e-4, "{k}");
}

#[test]
fn fit_forced_with_a_column_map_gives_the_cli_document_and_its_notes() {
    use dynstab::commands::fit_forced::{self, FitForcedRequest};
    let dir = tempfile::tempdir().unwrap();
    // The example record under another program's names: Time (alias of t), a pitching moment
    // CMy of the opposite sign.
    let text = std::fs::read_to_string(repo().join("examples/data/forced-pitch.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,theta,CL,Cm"));
    let mut foreign = String::from("Time,theta,CL,CMy\n");
    for l in lines {
        let (rest, cm) = l.rsplit_once(',').unwrap();
        let cm: f64 = cm.parse().unwrap();
        foreign.push_str(&format!("{rest},{}\n", -cm));
    }
    let path = dir.path().join("foreign.csv");
    std::fs::write(&path, foreign).unwrap();
    let data = path.display().to_string();
    let lib = fit_forced::run(&request::<FitForcedRequest>(
        json!({"data": data, "axis": "pitch", "column": ["Cm=-CMy"]}),
    ))
    .unwrap();
    let args = [
        "fit", "forced", &data, "--axis", "pitch", "--column", "Cm=-CMy",
    ];
    let printed = json_of(&dynstab().args(args).arg("--json").output().unwrap());
    assert_eq!(printed, value(&lib.document));
    let notes = printed["notes"].to_string();
    assert!(
        notes.contains("column Cm") && notes.contains("CMy"),
        "{notes}"
    );
    // The sign change gives back the example's Cm_alpha = −0.8.
    assert!((num(&printed["coefficients"]["Cm"]["in_phase"]) + 0.8).abs() < 0.02);
    // The table echoes the map and prints the notes without the column lines.
    let out = dynstab().args(args).output().unwrap();
    assert_success(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.starts_with("columns (dynstab = file):"), "{text}");
    let expected: String = lib
        .notes_without_columns()
        .iter()
        .map(|n| format!("note: {n}\n"))
        .collect();
    assert_eq!(stderr(&out), expected);
    assert!(lib.notes_without_columns().len() < lib.document.notes.len());
}

#[test]
fn fit_free_and_fit_static_requests_give_the_cli_documents() {
    use dynstab::commands::{fit_free, fit_static};
    let on = file("examples/data/free-wind-on.csv");
    let off = file("examples/data/free-wind-off.csv");
    let free = fit_free::run(&request(json!({
        "wind_on": on, "wind_off": off, "inertia": 0.05, "speed": 15.0, "density": 1.225,
        "area": 0.48, "span": 2.0
    })))
    .unwrap();
    let printed = json_of(
        &dynstab()
            .args(["fit", "free", &on, "--wind-off", &off, "--inertia", "0.05"])
            .args([
                "--speed",
                "15",
                "--density",
                "1.225",
                "--area",
                "0.48",
                "--span",
                "2",
            ])
            .arg("--json")
            .output()
            .unwrap(),
    );
    assert_eq!(printed, value(&free));
    // generate.py: wind on ζ = 0.060, ωn = 2π·1.10 rad/s.
    let wn = num(&printed["wind_on"]["natural_frequency_rad_s"]);
    assert!((wn - 2.0 * std::f64::consts::PI * 1.1).abs() < 0.01, "{wn}");
    let cn_beta = num(&printed["Cn_beta"]);
    assert!(cn_beta > 0.0);

    // fit static with the dynamic Cn_beta read from that document.
    let dir = tempfile::tempdir().unwrap();
    let doc = dir.path().join("free.json");
    std::fs::write(&doc, printed.to_string()).unwrap();
    let sweep = file("examples/data/static-beta.csv");
    let lib = fit_static::run(&request(json!({
        "sweep": sweep, "angle": "beta", "tolerance": 0.05, "dynamic_json": doc
    })))
    .unwrap();
    let printed = json_of(
        &dynstab()
            .args([
                "fit",
                "static",
                &sweep,
                "--angle",
                "beta",
                "--tolerance",
                "0.05",
            ])
            .arg("--dynamic-json")
            .arg(&doc)
            .arg("--json")
            .output()
            .unwrap(),
    );
    assert_eq!(printed, value(&lib));
    // generate.py: Cn = 0.060 β; the amplification factor is dynamic over static.
    let s = num(&printed["static_Cn_beta_per_rad"]);
    assert!((s - 0.06).abs() < 1e-3, "{s}");
    assert!((num(&printed["amplification_factor"]) - cn_beta / s).abs() < 1e-12);
}

/// AR-8 flat plate (chord 1 m, span 8 m), 2 chordwise × 3 strips per half.
const PLATE: &str = include_str!("../../../dynstab/tests/data/plate-ar8-2x3.toml");

fn plate(dir: &Path) -> String {
    let p = dir.join("plate.toml");
    std::fs::write(&p, PLATE).unwrap();
    p.display().to_string()
}

#[test]
fn oscillate_request_gives_the_cli_document_history_and_sweep() {
    use dynstab::commands::oscillate;
    let dir = tempfile::tempdir().unwrap();
    let g = plate(dir.path());
    let hist = dir.path().join("hist.csv");
    let out = dynstab()
        .args(["oscillate", &g, "--axis", "pitch", "--amplitude", "1"])
        .args(["--reduced-frequency", "0.2", "--cycles", "2"])
        .args([
            "--steps-per-cycle",
            "24",
            "--pivot",
            "0.1,0,0",
            "--json",
            "-o",
        ])
        .arg(&hist)
        .output()
        .unwrap();
    let printed = json_of(&out);
    let lib = oscillate::run(&request(json!({
        "geometry": g, "axis": "pitch", "amplitude": 1.0, "reduced_frequency": [0.2],
        "cycles": 2, "steps_per_cycle": 24, "pivot": [0.1, 0.0, 0.0]
    })))
    .unwrap();
    assert_eq!(
        without_timings(printed.clone()),
        without_timings(value(&lib.document()))
    );
    assert_eq!(
        std::fs::read_to_string(&hist).unwrap(),
        lib.history_csv(0).unwrap()
    );
    assert_eq!(printed["pivot_m"], json!([0.1, 0.0, 0.0]));
    // An AR-8 plate at k = 0.2: CL_alpha below its steady 2πA/(A + 2) ≈ 5.0.
    let cl = num(&printed["coefficients"]["CL"]["in_phase"]);
    assert!((3.0..5.0).contains(&cl), "{cl}");
    assert!(printed["convergence"]["coarse_steps_per_cycle"] == json!(12));

    // A sweep in Hz: a list of two documents, in order.
    let printed = json_of(
        &dynstab()
            .args(["oscillate", &g, "--axis", "roll", "--amplitude", "2"])
            .args(["--frequency", "0.4,0.8", "--speed", "10", "--cycles", "2"])
            .args(["--steps-per-cycle", "24", "--no-coarse-check", "--json"])
            .output()
            .unwrap(),
    );
    let lib = oscillate::run(&request(json!({
        "geometry": g, "axis": "roll", "amplitude": 2.0, "frequency": [0.4, 0.8],
        "speed": 10.0, "cycles": 2, "steps_per_cycle": 24, "no_coarse_check": true
    })))
    .unwrap();
    assert_eq!(
        without_timings(printed.clone()),
        without_timings(value(&lib.document()))
    );
    let runs = printed.as_array().unwrap();
    assert_eq!(runs.len(), 2);
    assert_eq!(runs[1]["frequency_hz"], json!(0.8));
    // Roll damping Cl_p < 0 at both frequencies.
    for r in runs {
        assert!(num(&r["coefficients"]["Cl"]["out_of_phase"]) < 0.0, "{r}");
    }
}

#[test]
fn alpha0_and_alpha_give_the_same_output_with_a_note() {
    let dir = tempfile::tempdir().unwrap();
    let g = plate(dir.path());
    let run = |flag: &str| {
        dynstab()
            .args(["oscillate", &g, "--axis", "yaw", "--amplitude", "2"])
            .args(["--reduced-frequency", "0.2", "--cycles", "2"])
            .args([
                "--steps-per-cycle",
                "24",
                "--no-coarse-check",
                flag,
                "2",
                "--json",
            ])
            .output()
            .unwrap()
    };
    let (old, new) = (run("--alpha0"), run("--alpha"));
    let note = "note: --alpha0 is deprecated and will be removed in the next release: use --alpha";
    assert!(stderr(&old).contains(note), "{}", stderr(&old));
    assert!(!stderr(&new).contains("deprecated"), "{}", stderr(&new));
    let (old, new) = (json_of(&old), json_of(&new));
    assert_eq!(without_timings(old.clone()), without_timings(new));
    assert_eq!(old["mean_alpha_deg"], json!(2.0));
    // At α0 = 2° the yaw fit derives Cn_beta from Cn_psi = −Cn_beta cos α0.
    let cn = &old["coefficients"]["Cn"];
    let derived = num(&cn["derived"]["Cn_beta"]["value"]);
    let want = -num(&cn["in_phase"]) / 2f64.to_radians().cos();
    assert!(
        (derived - want).abs() < 1e-12 * want.abs().max(1e-12),
        "{derived} vs {want}"
    );

    // The same for `fit forced`, table output included.
    let data = file("examples/data/forced-pitch.csv");
    let fit = |flag: &str, extra: &[&str]| {
        dynstab()
            .args(["fit", "forced", &data, "--axis", "pitch", flag, "2"])
            .args(extra)
            .output()
            .unwrap()
    };
    for extra in [&["--json"][..], &[][..]] {
        let (old, new) = (fit("--alpha0", extra), fit("--alpha", extra));
        assert_success(&old);
        assert_success(&new);
        assert_eq!(old.stdout, new.stdout);
        assert_eq!(stderr(&old), format!("{note}\n{}", stderr(&new)));
    }
    let v = json_of(&fit("--alpha0", &["--json"]));
    assert!((num(&v["alpha0_deg"]) - 2.0).abs() < 1e-12);
}

#[test]
fn oscillate_write_aero_request_gives_the_cli_aircraft_file() {
    use dynstab::commands::oscillate;
    let dir = tempfile::tempdir().unwrap();
    let g = plate(dir.path());
    let toml = dir.path().join("unsteady.toml");
    let printed = json_of(
        &dynstab()
            .args(["oscillate", &g, "--write-aero"])
            .arg(&toml)
            .args(["--base-aircraft", "navion", "--reduced-frequency", "0.05"])
            .args([
                "--alpha",
                "2",
                "--cycles",
                "2",
                "--steps-per-cycle",
                "24",
                "--json",
            ])
            .output()
            .unwrap(),
    );
    let lib = oscillate::unsteady_aircraft(&request(json!({
        "geometry": g, "base_aircraft": "navion", "reduced_frequency": [0.05], "alpha": 2.0,
        "cycles": 2, "steps_per_cycle": 24
    })))
    .unwrap();
    assert_eq!(printed, value(&lib.document));
    assert_eq!(std::fs::read_to_string(&toml).unwrap(), lib.toml);
    // The file is an aircraft whose [aero] has the plate's α̇ derivative.
    let back = dynstab::aircraft::Aircraft::load(&toml).unwrap();
    let d = back.aero.linear().unwrap();
    let want = num(&printed["derivatives"]["CL_alphadot"]);
    assert!(want.is_finite() && want != 0.0);
    assert_eq!(d.get("CL_alphadot").unwrap(), want);
}

/// Every file under `dir`, by its path relative to `dir`.
fn tree(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().to_path_buf();
                out.push((rel, std::fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn export_jsbsim_request_writes_the_cli_files() {
    use dynstab::commands::export_jsbsim;
    for (args, req) in [
        (
            vec![
                "navion",
                "--surface",
                "rudder",
                "--amplitude",
                "-3",
                "--duration",
                "10",
            ],
            json!({"aircraft": "navion", "surface": "rudder", "amplitude": -3.0, "duration": 10.0}),
        ),
        (
            vec![
                "examples/uav.avl",
                "--mass",
                "examples/uav.mass",
                "--speed",
                "20",
            ],
            json!({"aircraft": file("examples/uav.avl"), "mass": file("examples/uav.mass"),
                   "speed": 20.0}),
        ),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let (cli, lib) = (dir.path().join("cli"), dir.path().join("lib"));
        let out = dynstab()
            .current_dir(repo())
            .args(["export", "jsbsim"])
            .args(&args)
            .arg("-o")
            .arg(&cli)
            .output()
            .unwrap();
        assert_success(&out);
        let outcome = export_jsbsim::run(&request(req)).unwrap();
        let written = outcome.model.write(&lib, &[]).unwrap();
        assert_eq!(written.len(), 3);
        let (a, b) = (tree(&cli), tree(&lib));
        assert_eq!(
            a.len(),
            3,
            "{:?}",
            a.iter().map(|f| &f.0).collect::<Vec<_>>()
        );
        assert!(a == b, "{args:?}: the files differ");
        // The initial condition is the library's trim.
        let ic = &b.iter().find(|f| f.0.ends_with("trim.xml")).unwrap().1;
        let ic = String::from_utf8_lossy(ic);
        let alpha = outcome.model.trim.alpha;
        assert!(alpha.abs() > 1e-6 && alpha.abs() < 0.2, "{alpha}");
        assert!(
            ic.contains(&format!("alpha = {alpha} rad")),
            "{alpha}: {ic}"
        );
    }
}

#[test]
fn export_avl_request_gives_the_cli_files() {
    use dynstab::commands::export_avl::{self, ExportAvlRequest};
    let dir = tempfile::tempdir().unwrap();
    let (avl, mass) = (dir.path().join("u.avl"), dir.path().join("u.mass"));
    let out = dynstab()
        .args(["export", "avl", "uav", "-o"])
        .arg(&avl)
        .arg("--mass")
        .arg(&mass)
        .args([
            "--mass-kg",
            "12",
            "--ixx",
            "1",
            "--iyy",
            "2",
            "--izz",
            "3",
            "--ixz",
            "-0.1",
        ])
        .args(["--length-unit", "0.5", "--gravity", "9.8"])
        .output()
        .unwrap();
    assert_success(&out);
    let req: ExportAvlRequest = request(json!({
        "geometry": "uav", "mass_kg": 12.0, "ixx": 1.0, "iyy": 2.0, "izz": 3.0, "ixz": -0.1,
        "length_unit": 0.5, "gravity": 9.8
    }));
    let outcome = export_avl::run(&req).unwrap();
    assert_eq!(std::fs::read_to_string(&avl).unwrap(), outcome.avl);
    let mass_text = outcome.mass_text(&req).unwrap();
    assert_eq!(std::fs::read_to_string(&mass).unwrap(), mass_text);
    // g in Lunit/s²: 9.8 m/s² is 19.6 half-metres per second squared.
    assert!(mass_text.contains("g = 19.6"), "{mass_text}");
    let back = dynstab::io::avl::read_avl(&avl).unwrap();
    assert_eq!(back.reference.span, outcome.geometry.reference.span);
}

#[test]
fn export_state_space_request_gives_the_cli_text() {
    use dynstab::commands::state_space;
    let printed = dynstab()
        .args(["export", "state-space", "navion", "--xcg", "0.3"])
        .output()
        .unwrap();
    assert_success(&printed);
    let lib = state_space::run(&request(json!({"aircraft": "navion", "xcg": 0.3}))).unwrap();
    assert_eq!(String::from_utf8_lossy(&printed.stdout), lib.text);
    let v: Value = serde_json::from_slice(&printed.stdout).unwrap();
    assert_eq!(v, value(&lib.document));
    let a = &v["longitudinal"]["A"];
    assert_eq!(
        a.as_array().unwrap().len(),
        v["longitudinal"]["states"].as_array().unwrap().len()
    );
    assert!(num(&v["trim"]["speed_m_s"]) > 0.0);
    // CSV to a file.
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("ss.csv");
    let out = dynstab()
        .args(["export", "state-space", "navion", "--format", "csv", "-o"])
        .arg(&csv)
        .output()
        .unwrap();
    assert_success(&out);
    let lib = state_space::run(&request(json!({"aircraft": "navion", "format": "csv"}))).unwrap();
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), lib.text);
    assert!(lib.text.lines().count() > 20);
}

#[test]
fn import_vspaero_request_gives_the_cli_aircraft_and_documents() {
    use dynstab::commands::import_vspaero::{self, ImportVspaeroOutcome};
    let stab = file("crates/dynstab/tests/data/interop/PR6_001_DegenGeom.stab");
    let dir = tempfile::tempdir().unwrap();
    let toml = dir.path().join("pr6.toml");
    let out = dynstab()
        .args([
            "import",
            "vspaero",
            &stab,
            "--case",
            "2",
            "--mass-kg",
            "1.2",
        ])
        .args([
            "--ixx",
            "0.08",
            "--iyy",
            "0.02",
            "--izz",
            "0.1",
            "--length-unit",
            "ft",
        ])
        .args(["--speed", "20", "-o"])
        .arg(&toml)
        .output()
        .unwrap();
    assert_success(&out);
    let ImportVspaeroOutcome::Stab(s) = import_vspaero::run(&request(json!({
        "file": stab, "case": 2, "mass_kg": 1.2, "ixx": 0.08, "iyy": 0.02, "izz": 0.1,
        "length_unit": "ft", "speed": 20.0
    })))
    .unwrap() else {
        panic!("a .stab gives an aircraft");
    };
    assert_eq!(std::fs::read_to_string(&toml).unwrap(), s.imported.toml);
    let back = dynstab::aircraft::Aircraft::load(&toml).unwrap();
    assert_eq!(back.mass.mass, 1.2);
    assert_eq!(back.condition.speed, 20.0);

    let qstab = file("crates/dynstab/tests/data/interop/PR6_001_DegenGeom.qstab");
    let printed = json_of(
        &dynstab()
            .args(["import", "vspaero", &qstab, "--json"])
            .output()
            .unwrap(),
    );
    let ImportVspaeroOutcome::Unsteady(doc) =
        import_vspaero::run(&request(json!({"file": qstab}))).unwrap()
    else {
        panic!("a .qstab gives unsteady derivatives");
    };
    assert_eq!(printed, value(&doc));
    assert_eq!(printed["cases"].as_array().unwrap().len(), 2);

    let polar = file("crates/dynstab/tests/data/interop/G103A_DegenGeom.polar");
    let printed = json_of(
        &dynstab()
            .args(["import", "vspaero", &polar, "--json"])
            .output()
            .unwrap(),
    );
    let ImportVspaeroOutcome::Polar(doc) =
        import_vspaero::run(&request(json!({"file": polar}))).unwrap()
    else {
        panic!("a .polar gives its cases");
    };
    assert_eq!(printed, value(&doc.json()));
    assert_eq!(printed["CL"].as_array().unwrap().len(), doc.rows);
}

#[test]
fn import_vspaero_mass_and_mass_kg_are_the_same() {
    let stab = file("crates/dynstab/tests/data/interop/PR6_001_DegenGeom.stab");
    let dir = tempfile::tempdir().unwrap();
    let run = |flag: &str, out: &Path| {
        dynstab()
            .args(["import", "vspaero", &stab, "--case", "2", flag, "1.2"])
            .args(["--ixx", "0.08", "--iyy", "0.02", "--izz", "0.1", "-o"])
            .arg(out)
            .output()
            .unwrap()
    };
    let (a, b) = (dir.path().join("old.toml"), dir.path().join("new.toml"));
    let (old, new) = (run("--mass", &a), run("--mass-kg", &b));
    assert_success(&old);
    assert_success(&new);
    let note = "note: --mass is deprecated and will be removed in the next release: use --mass-kg";
    assert!(stderr(&old).starts_with(note), "{}", stderr(&old));
    assert!(!stderr(&new).contains("deprecated"));
    // The same aircraft file, and the same summary but for the file name.
    let old_toml = std::fs::read_to_string(&a).unwrap();
    assert_eq!(old_toml, std::fs::read_to_string(&b).unwrap());
    assert!(old_toml.contains("mass = 1.2"), "{old_toml}");
    let summary = |o: &std::process::Output, p: &Path| {
        String::from_utf8_lossy(&o.stdout).replace(&p.display().to_string(), "OUT")
    };
    assert_eq!(summary(&old, &a), summary(&new, &b));
    assert!(summary(&new, &b).contains("Cm_alpha -0.01351"));
}
