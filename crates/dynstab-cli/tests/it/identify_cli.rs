//! `dynstab identify` end to end from the command line: design-input → simulate with sensor
//! noise → identify recovers the Navion's derivatives within their bounds, writes an aircraft
//! file that the other commands read, and refuses bad records with messages naming the problem.

use std::sync::OnceLock;

use serde_json::Value;

use crate::cli_support;
use cli_support::{fails, json, path_str, write};

/// The Navion's derivatives (examples/navion.toml): the truth of the simulated record.
const TRUTH: [(&str, f64); 10] = [
    ("CL_alpha", 4.44),
    ("CL_de", 0.355),
    ("Cm_alpha", -0.683),
    ("Cm_q", -9.96),
    ("Cm_de", -0.923),
    ("Cl_p", -0.41),
    ("Cl_da", -0.134),
    ("Cn_beta", 0.071),
    ("Cn_r", -0.125),
    ("Cn_dr", -0.072),
];

/// A directory holding `inputs.csv` (designed multisines) and `flight.csv` (the Navion flown
/// with them from trim, 20 s at 50 Hz, default sensor noise, seed 7), made once.
fn flight() -> &'static (tempfile::TempDir, String) {
    static DIR: OnceLock<(tempfile::TempDir, String)> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let inputs = dir.path().join("inputs.csv");
        let flight = dir.path().join("flight.csv");
        let (code, out, err) = cli_support::run(&[
            "design-input",
            "--controls",
            "elevator,aileron,rudder",
            "--band",
            "0.1,1.5",
            "--period",
            "20",
            "--amplitude",
            "2,3,3",
            "-o",
            path_str(&inputs),
        ]);
        assert_eq!(code, 0, "{out}{err}");
        let (code, out, err) = cli_support::run(&[
            "simulate",
            "navion",
            "--inputs-csv",
            path_str(&inputs),
            "--duration",
            "20",
            "--dt",
            "0.02",
            "--sensor-noise",
            "1",
            "--seed",
            "7",
            "-o",
            path_str(&flight),
        ]);
        assert_eq!(code, 0, "{out}{err}");
        let path = path_str(&flight).to_string();
        (dir, path)
    })
}

fn estimate(doc: &Value, name: &str) -> (f64, f64) {
    let e = &doc["estimates"][name];
    (
        e["value"]
            .as_f64()
            .unwrap_or_else(|| panic!("{name}: {doc}")),
        e["standard_error"].as_f64().unwrap(),
    )
}

/// Every truth within 4 standard errors (one record: a 4σ miss has odds of 6e-5 per parameter),
/// and the bounds small enough to mean something (below 10 % of the value).
fn assert_recovers(doc: &Value, what: &str) {
    for (name, truth) in TRUTH {
        let (value, se) = estimate(doc, name);
        assert!(
            (value - truth).abs() <= 4.0 * se,
            "{what}: {name} = {value} ± {se}, truth {truth}"
        );
        assert!(se < 0.1 * truth.abs(), "{what}: {name} ± {se}");
    }
}

#[test]
fn output_error_recovers_the_navion_from_a_designed_and_simulated_flight() {
    let (_, flight) = flight();
    let doc = json(&["identify", flight, "--aircraft", "navion", "--json"]);
    assert_eq!(doc["method"], "output-error");
    assert_recovers(&doc, "output error");
    // Fits: every output explained (R² near 1), residuals at the noise level.
    for f in doc["fits"].as_array().unwrap() {
        let r2 = f["r_squared"].as_f64().unwrap();
        assert!(r2 > 0.5, "{f}");
    }
    let q = doc["fits"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["output"] == "q")
        .unwrap();
    // The default pitch-rate noise is 0.3 °/s = 5.2e-3 rad/s.
    let rms = q["residual_rms"].as_f64().unwrap();
    assert!((rms / 5.24e-3 - 1.0).abs() < 0.15, "q residual rms {rms}");
    // The identified Navion's modes are there, with its short period.
    let modes = doc["modes"].as_array().unwrap();
    assert!(
        modes.iter().any(|m| m["name"] == "short_period"),
        "{modes:?}"
    );
}

#[test]
fn equation_error_and_frequency_domain_recover_the_navion_too() {
    let (_, flight) = flight();
    let ee = json(&[
        "identify",
        flight,
        "--aircraft",
        "navion",
        "--method",
        "equation-error",
        "--json",
    ]);
    assert_eq!(ee["method"], "equation-error");
    let fd = json(&[
        "identify",
        flight,
        "--aircraft",
        "navion",
        "--method",
        "frequency",
        "--band",
        "0.1,1.5",
        "--json",
    ]);
    assert_eq!(fd["method"], "frequency");
    // Equation error is biased by the noise on its regressors (errors in variables) and its
    // bounds widen; at the default noise the damping derivatives stay within 20 %.
    for doc in [&ee, &fd] {
        for (name, truth) in [("Cm_alpha", -0.683), ("Cl_p", -0.41), ("Cn_r", -0.125)] {
            let (value, _) = estimate(doc, name);
            assert!(
                (value - truth).abs() < 0.2 * truth.abs(),
                "{}: {name} = {value}, truth {truth}",
                doc["method"]
            );
        }
    }
}

#[test]
fn write_aero_gives_an_aircraft_with_the_bounds_that_modes_reads() {
    let (dir, flight) = flight();
    let out = dir.path().join("identified.toml");
    let plot = dir.path().join("fit.svg");
    let (code, stdout, err) = cli_support::run(&[
        "identify",
        flight,
        "--aircraft",
        "navion",
        "--axes",
        "longitudinal",
        "--write-aero",
        path_str(&out),
        "--plot",
        path_str(&plot),
    ]);
    assert_eq!(code, 0, "{stdout}{err}");
    assert!(stdout.contains("Cm_alpha"), "{stdout}");
    let toml = std::fs::read_to_string(&out).unwrap();
    assert!(toml.contains("[aero.uncertainty"), "{toml}");
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.contains("<svg") && svg.contains("identified model"));
    // The identified file flies: modes finds the short period, and propagates the bounds.
    let modes = json(&["modes", path_str(&out), "--json"]);
    let names: Vec<&str> = modes["modes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|m| m["name"].as_str())
        .collect();
    assert!(names.contains(&"short_period"), "{names:?}");
    assert!(modes["uncertainty"].is_object(), "{}", modes["uncertainty"]);
}

/// The record's text with `edit` applied to each data row (index, fields).
fn edited(flight: &str, edit: impl Fn(usize, &mut Vec<String>)) -> String {
    let text = std::fs::read_to_string(flight).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let mut out = vec![header];
    for (i, line) in lines.enumerate() {
        let mut fields: Vec<String> = line.split(',').map(str::to_string).collect();
        edit(i, &mut fields);
        out.push(fields.join(","));
    }
    out.join("\n") + "\n"
}

fn column_index(flight: &str, name: &str) -> usize {
    let text = std::fs::read_to_string(flight).unwrap();
    let header = text.lines().next().unwrap();
    header.split(',').position(|c| c == name).unwrap()
}

#[test]
fn bad_records_are_refused_with_the_problem_named() {
    let (dir, flight) = flight();
    let d = dir.path();
    let bad = |name: &str, text: String| write(d, name, text.as_bytes());
    let id = |file: &str, extra: &[&str], needles: &[&str]| {
        let mut args = vec!["identify", file, "--aircraft", "navion"];
        args.extend_from_slice(extra);
        fails(&args, needles)
    };
    // A missing column: named, with the columns there are.
    let az = column_index(flight, "az");
    let f = bad(
        "no-az.csv",
        edited(flight, |_, row| {
            row.remove(az);
        })
        .replacen(",az", "", 1),
    );
    id(&f, &[], &["missing column 'az'", "the file has"]);
    // A NaN sample: the file and the column.
    let alpha = column_index(flight, "alpha");
    let f = bad(
        "nan.csv",
        edited(flight, |i, row| {
            if i == 100 {
                row[alpha] = "NaN".into();
            }
        }),
    );
    id(&f, &[], &["nan.csv", "alpha"]);
    // Time going backwards, and a dropped sample.
    let f = bad(
        "backwards.csv",
        edited(flight, |i, row| {
            if i == 50 {
                row[0] = "0.5".into();
            }
        }),
    );
    id(&f, &[], &["backwards.csv", "time does not increase"]);
    let text = std::fs::read_to_string(flight).unwrap();
    let dropped: String = text
        .lines()
        .enumerate()
        .filter(|(i, _)| *i != 300)
        .map(|(_, l)| format!("{l}\n"))
        .collect();
    let f = bad("dropped.csv", dropped);
    id(&f, &[], &["dropped.csv", "irregular sampling"]);
    // A constant aileron: the parameters it would determine are named.
    let aileron = column_index(flight, "aileron");
    let f = bad(
        "still.csv",
        edited(flight, |_, row| {
            row[aileron] = "0".into();
        }),
    );
    id(
        &f,
        &[],
        &["no excitation", "Cl_da", "aileron does not move"],
    );
    // A record too short for the band's low edge.
    let short: String = text.lines().take(201).map(|l| format!("{l}\n")).collect();
    let f = bad("short.csv", short);
    id(
        &f,
        &["--method", "frequency", "--band", "0.1,2"],
        &["short.csv"],
    );
    // Options that contradict or name nothing.
    id(flight, &["--free", "Cm_alfa"], &["Cm_alfa"]);
    id(flight, &["--band", "0.1,2"], &["--band"]);
    id(
        flight,
        &["--free", "Cm_alpha", "--fix", "Cm_alpha=-0.5"],
        &["both --free and --fix"],
    );
}

#[test]
fn report_flight_adds_the_identification_with_its_bounds_and_figures() {
    let (dir, flight) = flight();
    let page = dir.path().join("report.html");
    let (code, out, err) = cli_support::run(&[
        "report",
        "navion",
        "--flight",
        flight,
        "-o",
        path_str(&page),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let html = std::fs::read_to_string(&page).unwrap();
    let start = html
        .find("<section id=\"flight\">")
        .expect("flight section");
    let section = &html[start..start + html[start..].find("</section>").unwrap()];
    for name in ["Cm_alpha", "Cl_p", "Cn_r"] {
        assert!(
            section.contains(&format!("data-estimate=\"{name}\"")),
            "{name} not in the estimates table"
        );
    }
    assert!(section.contains("flight-fit") && section.contains("flight-residuals"));
    // The page's JSON carries the same document `identify --json` gives.
    let json_start = html.find("id=\"dynstab-data\">").unwrap() + "id=\"dynstab-data\">".len();
    let json_end = json_start + html[json_start..].find("</script>").unwrap();
    let data: Value =
        serde_json::from_str(&html[json_start..json_end].replace("<\\/", "</")).unwrap();
    let direct = json(&["identify", flight, "--aircraft", "navion", "--json"]);
    assert_eq!(data["flight"]["estimates"], direct["estimates"]);
}
