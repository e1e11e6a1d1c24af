//! The library's commands called as the Python package and study workers call them — a
//! request deserialised from JSON, then `commands::<cmd>::run` — give the document the CLI
//! prints for the same options (issue 21). Both go through the same `run`, so the documents
//! must be equal to the bit, wall-clock timings apart; a flag whose value the CLI drops or
//! changes on the way to the request makes one of these fail.

use crate::cli_support;

use cli_support::{repo, run};
use dynstab::commands::{self, parse_request};
use serde_json::Value;

/// `examples/…` as an absolute path, in a command line and in a request alike (the tests of
/// this binary run in parallel, so none changes the working directory).
fn absolute(text: &str) -> String {
    let examples = repo().join("examples");
    text.replace("examples/", &format!("{}/", examples.to_str().unwrap()))
}

/// Runs `dynstab ARGS` with the examples given by absolute path.
fn run_abs(args: &[&str]) -> (i32, String, String) {
    let args: Vec<String> = args.iter().map(|a| absolute(a)).collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    run(&args)
}

/// The CLI's `--json` document of `args`.
fn cli_json(args: &[&str]) -> Value {
    let (code, out, err) = run_abs(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}: {out}"))
}

/// A request from JSON, the examples by absolute path.
fn request<R: serde::Serialize + serde::de::DeserializeOwned>(json: &str) -> R {
    parse_request(&absolute(json)).unwrap_or_else(|e| panic!("{json}: {e}"))
}

fn document(v: &impl serde::Serialize) -> Value {
    serde_json::to_value(v).unwrap()
}

/// Drops the wall-clock timings (the only fields that differ between two runs).
fn without_timings(mut v: Value) -> Value {
    if let Some(o) = v.as_object_mut() {
        o.remove("timing_s");
    }
    v
}

#[test]
fn trim_straight_and_turning() {
    let cases = [
        (
            vec!["trim", "navion", "--gamma", "3", "--speed", "60", "--json"],
            r#"{"aircraft": "navion", "gamma": 3, "speed": 60}"#,
        ),
        (
            vec!["trim", "navion", "--bank", "30", "--json"],
            r#"{"aircraft": "navion", "bank": 30}"#,
        ),
        (
            vec![
                "trim",
                "f16",
                "--xcg",
                "0.3",
                "--altitude",
                "1000",
                "--json",
            ],
            r#"{"aircraft": "f16", "xcg": 0.3, "altitude": 1000}"#,
        ),
    ];
    for (args, json) in cases {
        let outcome = commands::trim::run(&request(json)).unwrap();
        assert_eq!(document(&outcome.document), cli_json(&args), "{json}");
    }
}

#[test]
fn modes_of_an_aircraft_file_and_of_a_geometry() {
    let cli = cli_json(&[
        "modes",
        "navion",
        "--class",
        "IV",
        "--category",
        "A",
        "--json",
    ]);
    let outcome = commands::modes::run(&request(
        r#"{"aircraft": "navion", "class": "IV", "category": "A"}"#,
    ))
    .unwrap();
    assert_eq!(document(&outcome.document), cli);
    assert_eq!(cli["flying_qualities"]["class"], "IV");

    let args = [
        "modes",
        "examples/uav.avl",
        "--mass",
        "examples/uav.mass",
        "--speed",
        "18",
        "--apparent-mass",
        "off",
        "--vortex-core",
        "avl",
        "--json",
    ];
    let outcome = commands::modes::run(&request(
        r#"{"aircraft": "examples/uav.avl", "mass": "examples/uav.mass", "speed": 18,
            "apparent_mass": "off", "vortex_core": "avl"}"#,
    ))
    .unwrap();
    assert_eq!(document(&outcome.document), cli_json(&args));
    // The options reached the lattice: AVL's core is named in the build notes.
    assert!(outcome.loaded.geometry.is_some());
    assert!(outcome.loaded.geometry.unwrap().apparent.is_none());
}

#[test]
fn modes_with_avls_linearization() {
    let args = [
        "modes",
        "examples/uav.avl",
        "--mass",
        "examples/uav.mass",
        "--speed",
        "18",
        "--linearization",
        "avl",
        "--elevation",
        "2",
        "--json",
    ];
    let outcome = commands::modes::run(&request(
        r#"{"aircraft": "examples/uav.avl", "mass": "examples/uav.mass", "speed": 18,
            "linearization": "avl", "elevation": 2}"#,
    ))
    .unwrap();
    assert_eq!(document(&outcome.document), cli_json(&args));
}

#[test]
fn bode_sweep_and_dutch_roll() {
    let cli = cli_json(&[
        "bode",
        "seed2-fighter",
        "--from",
        "rudder",
        "--to",
        "beta",
        "--points",
        "40",
        "--w-min",
        "0.05",
        "--json",
    ]);
    let outcome = commands::bode::run(&request(
        r#"{"aircraft": "seed2-fighter", "from": "rudder", "to": "beta", "points": 40,
            "w_min": 0.05}"#,
    ))
    .unwrap();
    assert_eq!(document(&outcome.document), cli);
    assert_eq!(cli["response"].as_array().unwrap().len(), 40);

    let cli = cli_json(&[
        "sweep",
        "navion",
        "--param",
        "Cm_alpha=-1.2,-0.6",
        "--input",
        "elevator:doublet:2:1",
        "--duration",
        "5",
        "--trim",
        "--json",
    ]);
    let outcome = commands::sweep::run(&request(
        r#"{"aircraft": "navion", "param": "Cm_alpha=-1.2,-0.6",
            "input": ["elevator:doublet:2:1"], "duration": 5, "trim": true}"#,
    ))
    .unwrap();
    assert_eq!(document(&outcome.outcome.report), cli);

    let cli = cli_json(&[
        "dutch-roll",
        "navion",
        "--crosswind",
        "step:-5,1",
        "--gust",
        "sine:1,0.4",
        "--rudder-deg",
        "1",
        "--duration",
        "8",
        "--json",
    ]);
    let outcome = commands::dutch_roll::run(&request(
        r#"{"aircraft": "navion", "crosswind": ["step:-5,1"], "gust": ["sine:1,0.4"],
            "rudder_deg": 1, "duration": 8}"#,
    ))
    .unwrap();
    assert_eq!(document(&outcome.run.report), cli);
}

#[test]
fn simulate_writes_what_the_library_returns() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let csv_arg = csv.to_str().unwrap();
    let (code, _, err) = run_abs(&[
        "simulate",
        "seed2-fighter",
        "--input",
        "elevator:3211:2:1",
        "--wind",
        "steady:0,3,0",
        "--duration",
        "6",
        "--output-dt",
        "0.05",
        "-o",
        csv_arg,
    ]);
    assert_eq!(code, 0, "{err}");
    let outcome = commands::simulate::run(&request(
        r#"{"aircraft": "seed2-fighter", "input": ["elevator:3211:2:1"],
            "wind": ["steady:0,3,0"], "duration": 6, "output_dt": 0.05}"#,
    ))
    .unwrap();
    let library = dir.path().join("library.csv");
    dynstab::io::csv_out::write_trajectory(&library, &[], &outcome.written).unwrap();
    assert_eq!(
        std::fs::read_to_string(&csv).unwrap(),
        std::fs::read_to_string(&library).unwrap()
    );
    // 6 s every 0.05 s: 121 rows and the header.
    assert_eq!(outcome.written.samples.len(), 121);
}

#[test]
fn derivatives_plain_with_a_mass_file_and_with_a_run_case() {
    let cli = cli_json(&[
        "derivatives",
        "uav-vtail47",
        "--alpha",
        "2",
        "--beta",
        "-1",
        "--mach",
        "0.1",
        "--json",
    ]);
    let outcome = commands::derivatives::run(&request(
        r#"{"geometry": "uav-vtail47", "alpha": 2, "beta": -1, "mach": 0.1}"#,
    ))
    .unwrap();
    assert_eq!(
        without_timings(document(&outcome.document)),
        without_timings(cli)
    );
    let cli = cli_json(&[
        "derivatives",
        "examples/uav.avl",
        "--mass",
        "examples/uav.mass",
        "--alpha",
        "3",
        "--json",
    ]);
    let outcome = commands::derivatives::run(&request(
        r#"{"geometry": "examples/uav.avl", "mass": "examples/uav.mass", "alpha": 3}"#,
    ))
    .unwrap();
    assert_eq!(
        without_timings(document(&outcome.document)),
        without_timings(cli)
    );
    // An AVL run case (its constraints solved as AVL's OPER does).
    let data = repo().join("crates/dynstab/tests/data/avl");
    let (avl, run) = (data.join("square.avl"), data.join("square_trim.run"));
    let (avl, run) = (avl.to_str().unwrap(), run.to_str().unwrap());
    let cli = cli_json(&["derivatives", avl, "--run", run, "--case", "1", "--json"]);
    let outcome = commands::derivatives::run(
        &parse_request(&format!(
            r#"{{"geometry": "{avl}", "run": "{run}", "case": 1}}"#
        ))
        .unwrap(),
    )
    .unwrap();
    assert_eq!(
        without_timings(document(&outcome.document)),
        without_timings(cli.clone())
    );
    assert!(
        cli["run_case"]["constraints"]
            .as_array()
            .is_some_and(|c| !c.is_empty())
    );
}

#[test]
fn the_report_embeds_the_document_the_library_computes() {
    let dir = tempfile::tempdir().unwrap();
    let html = dir.path().join("r.html");
    let (code, _, err) = run_abs(&[
        "report",
        "navion",
        "--class",
        "II",
        "--category",
        "B",
        "-o",
        html.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let page = std::fs::read_to_string(&html).unwrap();
    let start = page.find("id=\"dynstab-data\">").unwrap() + "id=\"dynstab-data\">".len();
    let end = start + page[start..].find("</script>").unwrap();
    let embedded: Value = serde_json::from_str(&page[start..end]).unwrap();
    let outcome = commands::report::run(
        &request(r#"{"aircraft": "navion", "class": "II", "category": "B"}"#),
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(document(&outcome.run.report), embedded);
}

#[test]
fn an_unknown_or_mistyped_option_is_an_error_naming_it() {
    let e =
        parse_request::<commands::modes::ModesRequest>(r#"{"aircraft": "navion", "airspeed": 20}"#)
            .unwrap_err()
            .to_string();
    assert!(e.contains("unknown option 'airspeed'"), "{e}");
    assert!(e.contains("speed"), "{e}");
    let e = parse_request::<commands::trim::TrimRequest>(r#"{"aircraft": "navion", "bank": "x"}"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("request JSON"), "{e}");
    // Defaults are the CLI's.
    let r: commands::bode::BodeRequest = parse_request(r#"{"aircraft": "navion"}"#).unwrap();
    assert_eq!(r.points, 200);
    let r: commands::dutch_roll::DutchRollRequest = parse_request("{}").unwrap();
    assert_eq!((r.duration, r.dt), (30.0, 0.005));
}

#[test]
fn old_flag_spellings_give_the_same_output_with_a_note() {
    let new = [
        "modes",
        "examples/uav.avl",
        "--mass",
        "examples/uav.mass",
        "--speed",
        "18",
        "--density",
        "1.1",
        "--json",
    ];
    let old = [
        "modes",
        "examples/uav.avl",
        "--mass",
        "examples/uav.mass",
        "--airspeed",
        "18",
        "--rho",
        "1.1",
        "--json",
    ];
    let (c1, out_new, err_new) = run_abs(&new);
    let (c2, out_old, err_old) = run_abs(&old);
    assert_eq!((c1, c2), (0, 0), "{err_new}{err_old}");
    assert_eq!(out_new, out_old);
    assert!(!err_new.contains("deprecated"), "{err_new}");
    assert!(
        err_old.contains("note: --airspeed is deprecated"),
        "{err_old}"
    );
    assert!(err_old.contains("note: --rho is deprecated"), "{err_old}");

    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.toml"), dir.path().join("b.toml"));
    let (c1, _, e1) = run_abs(&[
        "derivatives",
        "uav",
        "--write-aero",
        a.to_str().unwrap(),
        "--mass-kg",
        "12",
        "--ixx",
        "1.1",
        "--iyy",
        "1.6",
        "--izz",
        "2.5",
        "--speed",
        "25",
    ]);
    let (c2, _, e2) = run_abs(&[
        "derivatives",
        "uav",
        "--write-aero",
        b.to_str().unwrap(),
        "--mass",
        "12",
        "--ixx",
        "1.1",
        "--iyy",
        "1.6",
        "--izz",
        "2.5",
        "--speed",
        "25",
    ]);
    assert_eq!((c1, c2), (0, 0), "{e1}{e2}");
    assert!(e2.contains("--mass is deprecated"), "{e2}");
    assert_eq!(
        std::fs::read_to_string(&a).unwrap(),
        std::fs::read_to_string(&b).unwrap()
    );
}

#[test]
fn speed_is_one_flag_for_an_aircraft_file_and_a_geometry() {
    // `--speed` moves an aircraft file's reference condition in every command that flies it.
    let at_60 = cli_json(&["modes", "navion", "--speed", "60", "--json"]);
    assert!((at_60["trim"]["speed_m_s"].as_f64().unwrap() - 60.0).abs() < 1e-9);
    assert!((at_60["reference"]["speed_m_s"].as_f64().unwrap() - 60.0).abs() < 1e-9);
    let trim = cli_json(&["trim", "navion", "--speed", "60", "--json"]);
    assert!((trim["speed_m_s"].as_f64().unwrap() - 60.0).abs() < 1e-9);
}
