//! `dynstab design-input` and `simulate --sensor-noise` end to end: a multisine designed,
//! flown by simulate, written as the measured flight record `dynstab identify` reads, with the
//! requested noise, reproducibly.

use crate::cli_support::{fails, path_str, run};

/// The columns of the flight record (`identify::CHANNELS`, then thrust and altitude).
const RECORD_HEADER: &str = "t,airspeed,alpha,beta,p,q,r,phi,theta,psi,ax,ay,az,elevator,\
                             aileron,rudder,thrust,altitude";

/// A CSV's header and its columns.
fn read_csv(path: &std::path::Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let columns = (0..rows[0].len())
        .map(|j| rows.iter().map(|r| r[j]).collect())
        .collect();
    (header, columns)
}

fn column<'a>(header: &str, columns: &'a [Vec<f64>], name: &str) -> &'a [f64] {
    let j = header.split(',').position(|n| n == name).unwrap();
    &columns[j]
}

fn sd(v: &[f64]) -> f64 {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
}

#[test]
fn a_designed_input_flies_and_gives_a_noisy_record_of_the_requested_noise() {
    let dir = tempfile::tempdir().unwrap();
    let inputs = dir.path().join("inputs.csv");
    let (code, out, err) = run(&[
        "design-input",
        "--controls",
        "elevator,aileron,rudder",
        "--band",
        "0.1,2",
        "--period",
        "20",
        "--amplitude",
        "2,3,3",
        "-o",
        path_str(&inputs),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("elevator") && out.contains("RPF"), "{out}");
    let (header, cols) = read_csv(&inputs);
    assert_eq!(header, "t,elevator_deg,aileron_deg,rudder_deg");
    // One period at 0.02 s: 1001 rows from 0 to 20 s, starting and ending at zero, peaks at the
    // amplitudes in degrees (sampling reaches the peak to within 1 − cos(π·2 Hz·0.02 s) ≈ 0.8 %).
    assert_eq!(cols[0].len(), 1001);
    assert!((cols[0][1000] - 20.0).abs() < 1e-9);
    for (j, a) in [(1, 2.0), (2, 3.0), (3, 3.0)] {
        assert!(cols[j][0].abs() < 1e-10 && cols[j][1000].abs() < 1e-10);
        let peak = cols[j].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(peak <= a * (1.0 + 1e-9) && peak > 0.99 * a, "{peak} {a}");
    }

    let fly = |noise: &str, seed: &str, name: &str| {
        let path = dir.path().join(name);
        let (code, _, err) = run(&[
            "simulate",
            "navion",
            "--inputs-csv",
            path_str(&inputs),
            "--duration",
            "20",
            "--output-dt",
            "0.02",
            "--sensor-noise",
            noise,
            "--seed",
            seed,
            "-o",
            path_str(&path),
        ]);
        assert_eq!(code, 0, "{err}");
        assert!(err.contains("measured flight record"), "{err}");
        path
    };
    let noisy = fly("1", "7", "noisy.csv");
    let ideal = fly("0", "7", "ideal.csv");
    let again = fly("1", "7", "again.csv");
    assert_eq!(
        std::fs::read(&noisy).unwrap(),
        std::fs::read(&again).unwrap()
    );
    let other = fly("1", "8", "other.csv");
    assert_ne!(
        std::fs::read(&noisy).unwrap(),
        std::fs::read(&other).unwrap()
    );

    let (h, n) = read_csv(&noisy);
    let (hi, i) = read_csv(&ideal);
    assert_eq!(h, RECORD_HEADER);
    assert_eq!(hi, RECORD_HEADER);
    assert_eq!(column(&h, &n, "t").len(), 1001);
    // The default table: airspeed 0.3 m/s, α 0.2°, q 0.3°/s, az 0.05 m/s²; controls exact.
    let deg = f64::to_radians;
    for (name, sigma) in [
        ("airspeed", 0.3),
        ("alpha", deg(0.2)),
        ("q", deg(0.3)),
        ("az", 0.05),
    ] {
        let noise: Vec<f64> = column(&h, &n, name)
            .iter()
            .zip(column(&hi, &i, name))
            .map(|(a, b)| a - b)
            .collect();
        let s = sd(&noise);
        // 1001 samples: the sample sd is within ±2.2 % (1σ) of σ, so 10 % is 4.5σ.
        assert!(
            (s / sigma - 1.0).abs() < 0.1,
            "{name}: sd {s} for σ {sigma}"
        );
    }
    for name in ["elevator", "thrust", "altitude", "t"] {
        assert_eq!(column(&h, &n, name), column(&hi, &i, name), "{name}");
    }
    // The input reaches the record: elevator about trim by the designed deflection.
    let de = column(&hi, &i, "elevator");
    let designed = &cols[1];
    for k in [0, 137, 500, 999] {
        assert!(
            ((de[k] - de[0]).to_degrees() - designed[k]).abs() < 1e-9,
            "{k}: {} {}",
            (de[k] - de[0]).to_degrees(),
            designed[k]
        );
    }
    // The trimmed first sample: steady, so accelerometers read −g in body axes,
    // (g sinθ, 0, −g cosθ) at φ = 0.
    let g = 9.80665;
    let theta = column(&hi, &i, "theta")[0];
    let [ax, ay, az] = ["ax", "ay", "az"].map(|c| column(&hi, &i, c)[0]);
    assert!(
        (ax - g * theta.sin()).abs() < 1e-6 * g,
        "{ax} {}",
        g * theta.sin()
    );
    assert!(ay.abs() < 1e-6 * g, "{ay}");
    assert!(
        (az + g * theta.cos()).abs() < 1e-6 * g,
        "{az} {}",
        -g * theta.cos()
    );
}

#[test]
fn named_sigmas_reach_only_their_channels() {
    let dir = tempfile::tempdir().unwrap();
    let fly = |noise: &str, name: &str| {
        let path = dir.path().join(name);
        let (code, _, err) = run(&[
            "simulate",
            "navion",
            "--input",
            "elevator:doublet:2:1",
            "--duration",
            "10",
            "--sensor-noise",
            noise,
            "-o",
            path_str(&path),
        ]);
        assert_eq!(code, 0, "{err}");
        read_csv(&path)
    };
    let (h, n) = fly("alpha=0.01,p=0.02", "named.csv");
    let (hi, i) = fly("0", "ideal.csv");
    for (name, sigma) in [("alpha", 0.01), ("p", 0.02), ("beta", 0.0), ("q", 0.0)] {
        let noise: Vec<f64> = column(&h, &n, name)
            .iter()
            .zip(column(&hi, &i, name))
            .map(|(a, b)| a - b)
            .collect();
        let s = sd(&noise);
        if sigma == 0.0 {
            assert_eq!(s, 0.0, "{name}");
        } else {
            assert!((s / sigma - 1.0).abs() < 0.1, "{name}: {s}");
        }
    }
}

#[test]
fn bad_requests_are_refused_naming_the_problem() {
    fails(
        &["simulate", "navion", "--sensor-noise", "alpha=-0.1"],
        &["--sensor-noise", "alpha", "≥ 0"],
    );
    fails(
        &["simulate", "navion", "--sensor-noise", "elevator=0.1"],
        &["unknown channel 'elevator'", "noise-free"],
    );
    fails(
        &["simulate", "navion", "--sensor-noise", "nan"],
        &["--sensor-noise"],
    );
    // With --samples, and in sweep: usage errors (exit 2).
    let (code, _, err) = run(&[
        "simulate",
        "navion",
        "--samples",
        "5",
        "--sensor-noise",
        "1",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--sensor-noise") && err.contains("--samples"),
        "{err}"
    );
    let (code, _, err) = run(&[
        "sweep",
        "navion",
        "--param",
        "Cm_q=-10,-9",
        "--sensor-noise",
        "1",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--sensor-noise"), "{err}");
    let base = [
        "design-input",
        "--controls",
        "elevator,aileron",
        "--band",
        "0.1,2",
        "--period",
        "20",
    ];
    let with = |extra: &[&'static str]| {
        let mut a = base.to_vec();
        a.extend_from_slice(extra);
        a
    };
    fails(
        &with(&["--amplitude", "2"]),
        &["1 amplitudes for 2 controls"],
    );
    fails(
        &with(&["--amplitude", "2,2", "--dt", "0.2"]),
        &["too coarse", "0.125000 s"],
    );
    fails(
        &[
            "design-input",
            "--controls",
            "elevator,flap",
            "--band",
            "0.1,2",
            "--period",
            "20",
            "--amplitude",
            "2,2",
        ],
        &["unknown control 'flap'"],
    );
    fails(
        &[
            "design-input",
            "--controls",
            "elevator",
            "--band",
            "0.1,0.2",
            "--period",
            "5",
            "--amplitude",
            "2",
        ],
        &["holds 1 harmonics", "period at least 10.000000 s"],
    );
    // The JSON document: the same design as the table.
    let (code, out, err) = run(&with(&["--amplitude", "2,2", "--json"]));
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(doc["controls"][0]["control"], "elevator");
    assert_eq!(doc["controls"][1]["harmonics"][0], 3);
    assert!((doc["controls"][0]["peak_deg"].as_f64().unwrap() - 2.0).abs() < 1e-12);
    assert_eq!(doc["samples"], 1001);
}
