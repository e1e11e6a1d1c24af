//! `dynstab report`: the HTML page's structure (sections, table of contents, figures, levels,
//! embedded JSON, no external reference), its inputs (built-in, geometry + mass, records) and
//! its errors; the synthetic sample records of examples/data recover the models they were
//! generated from; `simulate --output-dt`.

use std::path::{Path, PathBuf};

use cli_support::{dynstab, json_of};
use serde_json::Value;

use crate::cli_support;

const SECTIONS: [&str; 12] = [
    "aircraft",
    "derivatives",
    "trim",
    "modes",
    "s-plane",
    "bode",
    "responses",
    "gust",
    "dutch-roll",
    "records",
    "conventions",
    "data",
];

/// The command failed with `text` in its error message.
fn fails_with(out: &std::process::Output, text: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains(text), "{err}");
}

/// The command succeeded with `text` in its output.
fn succeeds_with(out: &std::process::Output, text: &str) {
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success() && stdout.contains(text),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// Runs `dynstab report ARGS -o DIR/out.html` and returns the page.
fn report(dir: &Path, args: &[&str]) -> String {
    let out = dir.join("out.html");
    let assert = dynstab()
        .arg("report")
        .args(args)
        .arg("-o")
        .arg(&out)
        .assert()
        .success();
    // No progress bar when the output is not a terminal: at most the diagnostics (notes on how
    // a geometry was built, the page's validity warnings).
    let stderr = String::from_utf8_lossy(&assert.get_output().stderr).to_string();
    assert!(
        stderr
            .lines()
            .all(|l| l.starts_with("note: ") || l.starts_with("warning: ")),
        "{stderr}"
    );
    std::fs::read_to_string(out).unwrap()
}

/// The JSON document embedded in the page.
fn embedded(html: &str) -> Value {
    let start = html
        .find("<script type=\"application/json\" id=\"dynstab-data\">")
        .unwrap();
    let body = &html[start..];
    let body = &body[body.find('>').unwrap() + 1..body.find("</script>").unwrap()];
    serde_json::from_str(&body.replace("<\\/", "</")).unwrap()
}

/// `data-NAME="…"` values of the page, in order.
fn attributes(html: &str, name: &str) -> Vec<String> {
    let key = format!("{name}=\"");
    html.match_indices(&key)
        .map(|(i, _)| {
            let rest = &html[i + key.len()..];
            rest[..rest.find('"').unwrap()].to_string()
        })
        .collect()
}

fn assert_structure(html: &str) {
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.trim_end().ends_with("</html>"));
    for id in SECTIONS {
        assert_eq!(
            html.matches(&format!("<section id=\"{id}\">")).count(),
            1,
            "section {id}"
        );
        assert!(html.contains(&format!("<a href=\"#{id}\">")), "toc {id}");
    }
    // Self-contained: nothing is loaded from anywhere.
    for bad in ["src=", "<link", "url(", "@import", "http://", "https://"] {
        let hits: Vec<_> = html
            .match_indices(bad)
            .filter(|(i, _)| {
                !html[..*i].ends_with("xmlns=\"") && !html[*i..].starts_with("http://www.w3.org/")
            })
            .collect();
        assert!(hits.is_empty(), "external reference '{bad}'");
    }
    // Scripts are inline: the JSON data blocks and the scripts of the views, none with a src.
    for (i, _) in html.match_indices("<script") {
        let tag = &html[i..i + html[i..].find('>').unwrap() + 1];
        assert!(
            tag == "<script>" || tag.contains("type=\"application/json\""),
            "{tag}"
        );
    }
    // Every figure declares at least one curve or ×, and holds an SVG.
    let figures = html.matches("<figure class=\"plot\"").count();
    assert!(figures >= 12, "{figures} figures");
    // A geometry input's three-view is an inline SVG of its own.
    let three_views = html.matches("data-three-view=\"1\"").count();
    assert_eq!(html.matches("<svg").count(), figures + three_views);
    let curves = attributes(html, "data-curves");
    let crosses = attributes(html, "data-crosses");
    assert_eq!(curves.len(), figures);
    for (c, x) in curves.iter().zip(&crosses) {
        assert!(c.parse::<usize>().unwrap() + x.parse::<usize>().unwrap() > 0);
    }
    // The renderer-neutral SVG (see Figure::to_svg).
    assert!(!html.contains("opacity=\"1\""));
}

#[test]
fn the_navion_report_has_every_section_and_the_levels_of_modes_json() {
    let dir = tempfile::tempdir().unwrap();
    let html = report(dir.path(), &["navion"]);
    assert_structure(&html);
    let doc = embedded(&html);
    assert_eq!(doc["aircraft"]["name"], "navion");
    // The same levels as `dynstab modes --json`, on the page and in the JSON.
    let out = dynstab()
        .args(["modes", "navion", "--json"])
        .output()
        .unwrap();
    let modes: Value = serde_json::from_slice(&out.stdout).unwrap();
    let fq = modes["flying_qualities"]["modes"].as_array().unwrap();
    assert!(!fq.is_empty());
    // One row of the levels table per graded mode (the mode-shape animations carry
    // data-mode too).
    assert_eq!(html.matches("<tr data-mode=\"").count(), fq.len());
    for m in fq {
        let name = m["mode"].as_str().unwrap();
        let row = html.find(&format!("<tr data-mode=\"{name}\"")).unwrap();
        let level = &attributes(&html[row..], "data-level")[0];
        assert_eq!(level, &m["level"].to_string(), "{name}");
    }
    assert_eq!(doc["modes"]["modes"], modes["modes"]);
    // An aircraft file has no geometry to draw.
    assert!(!html.contains("<section id=\"geometry\">") && !html.contains("href=\"#geometry\""));
    // Every key channel, each 3-2-1-1 and the gust; the table carries units and provenance.
    assert_eq!(doc["bode"].as_array().unwrap().len(), 7);
    assert_eq!(doc["responses"].as_array().unwrap().len(), 3);
    let cma = doc["derivatives"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["name"] == "Cm_alpha")
        .unwrap();
    assert_eq!(cma["unit"], "1/rad");
    assert_eq!(cma["provenance"], "file: navion");
    for name in [
        "bode-elevator-q",
        "bode-aileron-phi",
        "bode-rudder-beta",
        "response-rudder",
        "gust",
        "dutch-roll",
        "s-plane",
    ] {
        assert!(html.contains(&format!("data-figure=\"{name}\"")), "{name}");
    }
}

#[test]
fn a_geometry_with_a_mass_file_and_a_record_set_make_reports_too() {
    let dir = tempfile::tempdir().unwrap();
    let ex = examples();
    let avl = ex.join("uav.avl");
    let mass = ex.join("uav.mass");
    let html = report(
        dir.path(),
        &[
            avl.to_str().unwrap(),
            "--mass",
            mass.to_str().unwrap(),
            "--speed",
            "20",
        ],
    );
    assert_structure(&html);
    let doc = embedded(&html);
    let d = doc["derivatives"].as_array().unwrap();
    let prov = |n: &str| d.iter().find(|x| x["name"] == n).unwrap()["provenance"].clone();
    assert_eq!(prov("Cm_alpha"), "steady lattice");
    assert!(prov("Cm_alphadot").as_str().unwrap().starts_with("none"));
    assert_eq!(doc["aircraft"]["condition"]["speed_m_s"], 20.0);
    // A geometry input opens with its geometry: the 3-D view of the lattice and the span
    // loading at trim, listed first in the contents.
    let geometry = &html[html.find("<section id=\"geometry\">").unwrap()..];
    let geometry = &geometry[..geometry.find("</section>").unwrap()];
    assert!(geometry.contains("id=\"geometry-view\""));
    assert!(geometry.contains("data-three-view=\"1\"") && geometry.contains("data-view=\"front\""));
    assert!(geometry.contains("data-figure=\"span-loading\""));
    let toc = &html[html.find("<nav id=\"toc\">").unwrap()..];
    assert!(toc.find("#geometry").unwrap() < toc.find("#aircraft").unwrap());

    let record = ex.join("data/forced-pitch.csv");
    let html = report(
        dir.path(),
        &["navion", "--record", record.to_str().unwrap()],
    );
    assert_structure(&html);
    assert!(html.contains("data-figure=\"record-1-loops\""));
    assert!(html.contains("data-figure=\"record-1-cycles\""));
    let doc = embedded(&html);
    let fit = &doc["records"][0]["fit"];
    // The sample's documented model: Cm_alpha = −0.8 per rad (noise σ 0.002).
    let cm = &fit["coefficients"]["Cm"];
    assert!(
        (cm["in_phase"].as_f64().unwrap() + 0.8).abs() < 0.01,
        "{cm}"
    );
    let from_fit: Vec<_> = doc["derivatives"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|x| x["provenance"].as_str().unwrap().starts_with("fit: "))
        .collect();
    assert_eq!(from_fit.len(), 4);
}

#[test]
fn bad_report_inputs_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let ex = examples();
    let out = dir.path().join("r.html");
    let mass = ex.join("uav.mass");
    dynstab()
        .args(["report", "uav", "--mass", mass.to_str().unwrap()])
        .arg("-o")
        .arg(&out)
        .output()
        .map(|o| fails_with(&o, "--speed"))
        .unwrap();
    let no_motion = dir.path().join("bad.csv");
    std::fs::write(&no_motion, "t,Cm\n0,0\n0.1,0.1\n").unwrap();
    dynstab()
        .args(["report", "navion", "--record", no_motion.to_str().unwrap()])
        .arg("-o")
        .arg(&out)
        .output()
        .map(|o| fails_with(&o, "motion column"))
        .unwrap();
    assert!(!out.exists());
}

/// Runs `dynstab fit ARGS --json`.
fn fit_json(args: &[&str]) -> Value {
    json_of(
        &dynstab()
            .arg("fit")
            .args(args)
            .arg("--json")
            .output()
            .unwrap(),
    )
}

#[test]
fn the_synthetic_samples_recover_the_models_they_were_generated_from() {
    let d = examples().join("data");
    let p = |n: &str| d.join(n).to_str().unwrap().to_string();
    // Forced pitch: CL = 0.30 + 4.60 θ + 0.030 q, Cm = 0.02 − 0.80 θ − 0.050 q (θ rad, q rad/s).
    let forced = fit_json(&[
        "forced",
        &p("forced-pitch.csv"),
        "--axis",
        "pitch",
        "--cycles",
        "all",
    ]);
    let c = &forced["coefficients"];
    let close = |v: &Value, x: f64, tol: f64| (v.as_f64().unwrap() - x).abs() < tol;
    assert!(close(&c["CL"]["in_phase"], 4.60, 0.01), "{}", c["CL"]);
    assert!(close(&c["Cm"]["in_phase"], -0.80, 0.01), "{}", c["Cm"]);
    assert!(close(&c["CL"]["out_of_phase"], 0.030, 0.002), "{}", c["CL"]);
    assert!(
        close(&c["Cm"]["out_of_phase"], -0.050, 0.002),
        "{}",
        c["Cm"]
    );
    // Static sideslip: CY = −0.35 β, Cl = −0.040 β, Cn = 0.060 β per rad.
    let stat = fit_json(&["static", &p("static-beta.csv"), "--angle", "beta"]);
    let text = stat.to_string();
    for (name, value) in [("CY", -0.35), ("Cl", -0.040), ("Cn", 0.060)] {
        let v = stat["coefficients"][name]["slope_per_rad"]
            .as_f64()
            .unwrap_or_else(|| panic!("{name} in {text}"));
        assert!((v - value).abs() < 2e-3, "{name} = {v}");
    }
    // Free yaw: wind off ζ = 0.010, ωn = 2π·0.80; wind on ζ = 0.060, ωn = 2π·1.10.
    let free = fit_json(&[
        "free",
        &p("free-wind-on.csv"),
        "--wind-off",
        &p("free-wind-off.csv"),
        "--inertia",
        "0.05",
    ]);
    let text = free.to_string();
    let on = &free["wind_on"];
    let off = &free["wind_off"];
    let wn = |v: &Value| {
        find_number(v, "natural_frequency_rad_s").or_else(|| find_number(v, "wn_rad_s"))
    };
    let zeta = |v: &Value| find_number(v, "damping_ratio").or_else(|| find_number(v, "zeta"));
    let (Some(w_on), Some(w_off), Some(z_on), Some(z_off)) = (wn(on), wn(off), zeta(on), zeta(off))
    else {
        panic!("free-oscillation JSON without ωn/ζ: {text}");
    };
    let tau = std::f64::consts::TAU;
    assert!((w_on - tau * 1.10).abs() < 1e-3 * tau, "{w_on}");
    assert!((w_off - tau * 0.80).abs() < 1e-3 * tau, "{w_off}");
    assert!((z_on - 0.060).abs() < 2e-3, "{z_on}");
    assert!((z_off - 0.010).abs() < 2e-3, "{z_off}");
}

/// The first number under key `name` anywhere in `v` (depth first).
fn find_number(v: &Value, name: &str) -> Option<f64> {
    match v {
        Value::Object(m) => {
            if let Some(x) = m.get(name).and_then(|x| {
                x.as_f64()
                    .or_else(|| x.get("value").and_then(Value::as_f64))
            }) {
                return Some(x);
            }
            m.values().find_map(|x| find_number(x, name))
        }
        Value::Array(a) => a.iter().find_map(|x| find_number(x, name)),
        _ => None,
    }
}

#[test]
fn simulate_output_dt_writes_fewer_rows_than_steps() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    dynstab()
        .args([
            "simulate",
            "navion",
            "--trim",
            "--duration",
            "5",
            "--dt",
            "0.01",
            "--output-dt",
            "0.1",
            "-o",
        ])
        .arg(&csv)
        .output()
        .map(|o| succeeds_with(&o, "501 rows, 51 written"))
        .unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    // Header and 51 rows: t = 0, 0.1, …, 5.
    assert_eq!(text.lines().count(), 52);
    dynstab()
        .args(["simulate", "navion", "--output-dt=-1", "-o"])
        .arg(dir.path().join("x.csv"))
        .output()
        .map(|o| fails_with(&o, "--output-dt"))
        .unwrap();
}

/// An aircraft with sideslip-rate terms (as `oscillate --write-aero` writes them): the report's
/// derivative table lists them with their unit; the Navion without them lists none (above).
#[test]
fn the_report_lists_the_sideslip_rate_terms_when_the_model_has_them() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(examples().join("navion.toml")).unwrap();
    let text = text.replacen(
        "[aero]\n",
        "[aero]\nCn_betadot = -0.05\nCY_betadot = 0.02\n",
        1,
    );
    assert!(
        text.contains("Cn_betadot"),
        "navion.toml has an [aero] table"
    );
    let file = dir.path().join("navion_betadot.toml");
    std::fs::write(&file, text).unwrap();
    let html = report(dir.path(), &[file.to_str().unwrap()]);
    let doc = embedded(&html);
    let d = doc["derivatives"].as_array().unwrap();
    let get = |n: &str| d.iter().find(|e| e["name"] == n).cloned();
    let cn = get("Cn_betadot").expect("Cn_betadot listed");
    assert_eq!(cn["value"].as_f64(), Some(-0.05));
    assert_eq!(cn["unit"], "per β̇b/2V");
    assert_eq!(get("CY_betadot").unwrap()["value"].as_f64(), Some(0.02));
    assert_eq!(get("Cl_betadot").unwrap()["value"].as_f64(), Some(0.0));
    let plain = embedded(&report(dir.path(), &["navion"]));
    let names: Vec<_> = plain["derivatives"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["name"].clone())
        .collect();
    assert!(
        !names
            .iter()
            .any(|n| n.as_str().is_some_and(|s| s.ends_with("_betadot")))
    );
}
