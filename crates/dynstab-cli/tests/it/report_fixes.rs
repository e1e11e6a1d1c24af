//! `dynstab report`, issue 22 (item 15's report part and item 18): a report is written for an
//! aircraft whose simulations depart or fail (the F-16, the Navion with its CG at 0.8 c), the
//! failure flagged in its section, the notes and the JSON; every validity warning is on the
//! page; the Conventions section is HTML; the Bode plots use the page width and the unwrapped
//! phase of `bode --csv`, with the resonant peak away from DC; a tabular model gets the
//! derivative table of its linearisation at trim; a record's damping derivatives are
//! nondimensional beside the aircraft's own. Warning texts are looked for on stdout and
//! stderr together (issue 22, item 19 moves them to stderr).

use std::path::Path;

use serde_json::Value;

use crate::cli_support::{self, dynstab};

/// Runs `dynstab report ARGS -o DIR/NAME`: (exit code, stdout + stderr, the page if written).
fn report(dir: &Path, name: &str, args: &[&str]) -> (i32, String, Option<String>) {
    let out = dir.join(name);
    let o = dynstab()
        .arg("report")
        .args(args)
        .arg("-o")
        .arg(&out)
        .current_dir(cli_support::repo())
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    (
        o.status.code().unwrap_or(-1),
        text,
        std::fs::read_to_string(out).ok(),
    )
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

/// The page's `<section id=ID>`.
fn section<'a>(html: &'a str, id: &str) -> &'a str {
    let start = html.find(&format!("<section id=\"{id}\">")).unwrap();
    let len = html[start..].find("</section>").unwrap();
    &html[start..start + len]
}

/// `text` escaped as the page escapes it.
fn escaped(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&#39;")
}

#[test]
fn a_departing_f16_and_an_aft_cg_navion_still_get_their_report_with_the_runs_flagged() {
    let dir = tempfile::tempdir().unwrap();
    for (args, name) in [
        (&["f16"][..], "f16.html"),
        (&["navion", "--xcg", "0.8"][..], "navion-aft.html"),
    ] {
        let (code, text, html) = report(dir.path(), name, args);
        assert_eq!(code, 0, "{args:?}: {text}");
        let html = html.unwrap_or_else(|| panic!("{args:?} wrote no report: {text}"));
        let doc = embedded(&html);
        // Every run that failed or departed is flagged: in the notes (JSON and CLI), in its
        // section of the page, and on the run's own JSON object.
        let runs: Vec<&Value> = doc["responses"]
            .as_array()
            .unwrap()
            .iter()
            .chain(std::iter::once(&doc["gust"]))
            .collect();
        let flagged: Vec<&&Value> = runs
            .iter()
            .filter(|r| r.get("failure").is_some() || r.get("departure").is_some())
            .collect();
        assert!(!flagged.is_empty(), "{args:?}: nothing flagged");
        let notes: Vec<&str> = doc["notes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n.as_str().unwrap())
            .collect();
        for r in &flagged {
            let disturbance = r["disturbance"].as_str().unwrap();
            let why = r
                .get("failure")
                .or_else(|| r.get("departure"))
                .and_then(Value::as_str)
                .unwrap();
            let note = notes
                .iter()
                .find(|n| n.starts_with(disturbance) && n.contains(why))
                .unwrap_or_else(|| panic!("{args:?}: no note for {disturbance}: {notes:?}"));
            assert!(text.contains(&format!("note: {note}")), "{text}");
            assert!(html.contains("<p class=\"flag\" data-flag=\""), "{args:?}");
            assert!(html.contains(&escaped(note)), "{args:?}: {note}");
            // A failed run has no summary and no figure; a departed one keeps both.
            if r.get("failure").is_some() {
                assert!(r.get("summary").is_none());
            } else {
                assert!(why.starts_with("departed: |α| or |β| passed 30° at t = "));
                assert!(r["summary"]["peak_alpha_rad"].as_f64().unwrap() > 30f64.to_radians());
            }
        }
        // The rest of the report is there: every section, the modes, the Bode channels.
        for id in [
            "aircraft",
            "derivatives",
            "modes",
            "bode",
            "conventions",
            "data",
        ] {
            assert!(html.contains(&format!("<section id=\"{id}\">")), "{id}");
        }
        assert!(!doc["modes"]["modes"].as_array().unwrap().is_empty());
    }
    // The F-16's elevator 3-2-1-1 pitches past the Euler singularity: flown with the
    // quaternion attitude, it departs (|α| > 30°) rather than stopping at θ = −90°.
    let f16 = embedded(&std::fs::read_to_string(dir.path().join("f16.html")).unwrap());
    let elevator = &f16["responses"][0];
    assert!(elevator.get("failure").is_none(), "{elevator}");
    assert!(
        elevator["departure"]
            .as_str()
            .unwrap()
            .starts_with("departed: ")
    );
}

#[test]
fn a_report_that_cannot_be_made_writes_nothing_and_keeps_the_old_page() {
    let dir = tempfile::tempdir().unwrap();
    let page = dir.path().join("old.html");
    std::fs::write(&page, "previous report").unwrap();
    // An aircraft that cannot trim level: the report fails with the reason, exit 1.
    let (code, text, html) = report(dir.path(), "old.html", &["navion", "--speed", "1"]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("error: "), "{text}");
    assert_eq!(html.as_deref(), Some("previous report"));
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["old.html"]);
}

#[test]
fn every_validity_warning_is_on_the_page() {
    let dir = tempfile::tempdir().unwrap();
    let (code, text, html) = report(dir.path(), "seed2.html", &["seed2-fighter"]);
    assert_eq!(code, 0, "{text}");
    let html = html.unwrap();
    // Every warning `modes` prints for the same aircraft is on the page, in the warnings box
    // at the top (before the first section), as the CLI prints it.
    let (mcode, mout, merr) = cli_support::run(&["modes", "seed2-fighter"]);
    assert_eq!(mcode, 0);
    let warnings: Vec<String> = format!("{mout}{merr}")
        .lines()
        .filter_map(|l| l.strip_prefix("warning: "))
        .map(str::to_string)
        .collect();
    assert!(
        warnings.iter().any(|w| w.contains("Mach 0.894"))
            && warnings.iter().any(|w| w.contains("condition.density")),
        "{warnings:?}"
    );
    let top = &html[..html.find("<section id=\"aircraft\">").unwrap()];
    assert!(top.contains("<div id=\"validity-warnings\""));
    for w in &warnings {
        assert!(
            top.contains(&format!("<p class=\"warning\">warning: {}</p>", escaped(w))),
            "not on the page: {w}"
        );
    }
    // The box holds the JSON's `warnings`, every one, and the CLI prints them all.
    let doc = embedded(&html);
    let all = doc["warnings"].as_array().unwrap();
    assert_eq!(
        top.matches("<p class=\"warning\">").count(),
        all.len(),
        "{all:?}"
    );
    for w in all {
        assert!(text.contains(&format!("warning: {}", w.as_str().unwrap())));
    }
    // The trim section's Mach warning and the density warning are among them.
    let texts: Vec<&str> = all.iter().map(|w| w.as_str().unwrap()).collect();
    assert!(texts.iter().any(|w| w.starts_with("trim: Mach 0.894")));
    assert!(
        texts
            .iter()
            .any(|w| w.starts_with("condition.density = 1.22500"))
    );
}

#[test]
fn conventions_bode_and_the_f16_table_are_rendered_for_people() {
    let dir = tempfile::tempdir().unwrap();
    let (code, text, html) = report(dir.path(), "navion.html", &["navion"]);
    assert_eq!(code, 0, "{text}");
    let html = html.unwrap();

    // Conventions: HTML headings, lists and tables, no Markdown left.
    let conventions = section(&html, "conventions");
    assert!(conventions.contains("<h3>Axes and angles</h3>"));
    assert!(conventions.contains("<li><strong>Body axes</strong>: x forward"));
    assert!(conventions.contains("<th>flag</th><th>quantity</th>"));
    assert!(conventions.contains("<td><code>--speed</code></td>"));
    for raw in ["<pre>", "**", "## ", "|---", "\n- "] {
        assert!(!conventions.contains(raw), "raw {raw:?} in the Conventions");
    }

    // Bode: drawn at the page width (1240 px, stretched by the CSS), the phase unwrapped as
    // `bode --csv` gives it, the resonant peak inside the range.
    let bode = section(&html, "bode");
    assert_eq!(bode.matches("data-width=\"page\"").count(), 7);
    assert_eq!(bode.matches("<svg width=\"1240\"").count(), 7);
    assert!(html.contains("figure.plot[data-width=\"page\"] svg { width: 100%; }"));
    assert!(bode.contains("phase unwrapped continuously"));
    let doc = embedded(&html);
    let out = dynstab()
        .args([
            "bode", "navion", "--from", "elevator", "--to", "theta", "--points", "240", "--csv",
        ])
        .output()
        .unwrap();
    cli_support::assert_success(&out);
    let csv = String::from_utf8(out.stdout).unwrap();
    let theta = doc["bode"]
        .as_array()
        .unwrap()
        .iter()
        .find(|b| b["transfer_function"]["output"] == "theta")
        .unwrap();
    let phases: Vec<f64> = theta["response"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["phase_deg"].as_f64().unwrap())
        .collect();
    let csv_phases: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(3).unwrap().parse().unwrap())
        .collect();
    assert_eq!(phases.len(), csv_phases.len());
    for (a, b) in phases.iter().zip(&csv_phases) {
        assert!((a - b).abs() < 1e-9 * b.abs().max(1.0), "{a} {b}");
    }
    // Unwrapped: θ/δe of the Navion runs below −180° at high frequency (wrapped, it would
    // jump back to +180°).
    assert!(phases.iter().copied().fold(f64::INFINITY, f64::min) < -180.0);
    assert!(phases.windows(2).all(|w| (w[1] - w[0]).abs() < 180.0));
    // The resonant peak is a local maximum strictly inside the range, not the DC end.
    for b in doc["bode"].as_array().unwrap() {
        let mags: Vec<f64> = b["response"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["magnitude_db"].as_f64().unwrap())
            .collect();
        if let Some(p) = b["resonant_peak"].as_object() {
            let w = p["omega_rad_s"].as_f64().unwrap();
            let k = b["response"]
                .as_array()
                .unwrap()
                .iter()
                .position(|q| q["omega_rad_s"].as_f64() == Some(w))
                .unwrap();
            assert!(k > 0 && k + 1 < mags.len());
            assert!(mags[k] >= mags[k - 1] && mags[k] > mags[k + 1]);
        }
    }
    // elevator → q: the short-period resonance is a local maximum within 10 % of the
    // short period's ωn... or, when the phugoid's is higher, that one; either way not DC.
    let q = &doc["bode"][0];
    assert_eq!(q["transfer_function"]["output"], "q");
    let peak_w = q["resonant_peak"]["omega_rad_s"].as_f64().unwrap();
    let modes = doc["modes"]["modes"].as_array().unwrap();
    let wn = |name: &str| {
        modes.iter().find(|m| m["name"] == name).unwrap()["natural_frequency_rad_s"]
            .as_f64()
            .unwrap()
    };
    let near = |w: f64| (peak_w / w - 1.0).abs() < 0.1;
    assert!(
        near(wn("short_period")) || near(wn("phugoid")),
        "{peak_w} {} {}",
        wn("short_period"),
        wn("phugoid")
    );
    assert!(peak_w > q["response"][0]["omega_rad_s"].as_f64().unwrap());

    // The F-16 (tabular aerodynamics): the derivative table of its linearisation at trim.
    let (code, text, f16) = report(dir.path(), "f16.html", &["f16"]);
    assert_eq!(code, 0, "{text}");
    let f16 = f16.unwrap();
    let table = section(&f16, "derivatives");
    for name in [
        "CL_alpha", "Cm_alpha", "Cm_q", "Cm_de", "Cl_p", "Cn_r", "Cn_beta",
    ] {
        assert!(
            table.contains(&format!("<tr><td>{name}</td><td class=\"num\">")),
            "{name} not in the F-16's table"
        );
    }
    assert!(table.contains("linearisation at trim"));
    let doc = embedded(&f16);
    let d = doc["derivatives"].as_array().unwrap();
    let entry = |n: &str| d.iter().find(|x| x["name"] == n).unwrap();
    assert_eq!(entry("Cm_q")["unit"], "per qc/2V");
    assert_eq!(entry("Cl_p")["unit"], "per pb/2V");
    assert_eq!(entry("Cm_alpha")["unit"], "1/rad");
    // Cm_q from the modes document's Mq: Mq = q̄Sc²/(2V0·Iyy)·Cm_q.
    let r = &doc["modes"]["reference"];
    let a = &doc["aircraft"];
    let (qbar, v0) = (
        r["dynamic_pressure_Pa"].as_f64().unwrap(),
        r["speed_m_s"].as_f64().unwrap(),
    );
    let (s, c, iyy) = (
        a["area_m2"].as_f64().unwrap(),
        a["chord_m"].as_f64().unwrap(),
        a["inertia_kg_m2"][1].as_f64().unwrap(),
    );
    let mq = doc["modes"]["dimensional_derivatives"]["Mq"]
        .as_f64()
        .unwrap();
    let cm_q = mq * 2.0 * v0 * iyy / (qbar * s * c * c);
    let shown = entry("Cm_q")["value"].as_f64().unwrap();
    assert!((shown - cm_q).abs() < 1e-6 * cm_q.abs(), "{shown} {cm_q}");
}

#[test]
fn a_record_damping_is_nondimensional_beside_the_aircraft_own() {
    let dir = tempfile::tempdir().unwrap();
    // A pitching record made with the Navion's V0 and c: θ = 5° sin 2πt, Cm = −0.7 θ
    // − 12 (c/2V) θ̇ (so Cm_q + Cm_α̇ = −12 per rad of qc/2V).
    let (v0, c) = (53.6448, 1.73736);
    let mut csv = String::from("t,theta,Cm\n");
    for i in 0..=1000 {
        let t = i as f64 * 0.005;
        let w = 2.0 * std::f64::consts::PI;
        let a = 5f64.to_radians();
        let theta = a * (w * t).sin();
        let rate = a * w * (w * t).cos();
        let cm = -0.7 * theta - 12.0 * c / (2.0 * v0) * rate;
        csv.push_str(&format!("{t},{},{cm}\n", theta.to_degrees()));
    }
    let record = cli_support::write(dir.path(), "pitch.csv", csv.as_bytes());
    let (code, text, html) = report(
        dir.path(),
        "fit.html",
        &["examples/navion.toml", "--record", &record],
    );
    assert_eq!(code, 0, "{text}");
    let html = html.unwrap();
    let doc = embedded(&html);
    assert_eq!(doc["aircraft"]["chord_m"], c);
    assert_eq!(doc["aircraft"]["condition"]["speed_m_s"], v0);
    let rec = &doc["records"][0];
    assert_eq!(rec["reference_speed_m_s"], v0);
    assert_eq!(rec["reference_length_m"], c);
    assert_eq!(
        rec["fit"]["units"]["out_of_phase"],
        "1/rad of qc/2V (nondimensional)"
    );
    let damping = &rec["damping"][0];
    assert_eq!(damping["name"], "Cm_q+Cm_thetadot");
    let fitted = damping["fitted"].as_f64().unwrap();
    assert!((fitted + 12.0).abs() < 0.012, "{fitted}");
    // The Navion's own Cm_q + Cm_alphadot = −9.96 − 4.36.
    let own = damping["aircraft"].as_f64().unwrap();
    assert!((own - (-9.96 - 4.36)).abs() < 1e-12, "{own}");
    assert_eq!(damping["aircraft_terms"], "Cm_q + Cm_alphadot");
    let records = section(&html, "records");
    assert!(records.contains("<tr data-damping=\"Cm_q+Cm_thetadot\"><td>Cm_q+Cm_thetadot</td>"));
    assert!(
        records.contains("<td class=\"num\">-14.32</td>"),
        "{records}"
    );
    assert!(records.contains("V0 = 53.64 m/s and c = 1.737 m"));
}
