//! Percentile bands of `bode --samples` and `simulate --samples` (issue 26, item 3): checked
//! against the samples themselves, an analytic scaling, the nominal and their seed.

use dynstab::aircraft::Aircraft;
use dynstab::commands::CommandOutput;
use dynstab::commands::bode::{self, BodeOptions, BodeRequest, bode_report};
use dynstab::commands::simulate::{self, SimulateRequest};
use dynstab::dynamics::ensemble::{sample_derivative_sets, with_derivatives};
use dynstab::dynamics::{Sample, Trajectory};
use dynstab::linear::frequency_bands::{FrequencyBand, frequency_band};
use dynstab::report::figure::SeriesStyle;
use dynstab::trim::TrimTarget;

/// The p-th percentile of `values` by numpy's default definition, written out here: sorted,
/// position p/100·(n − 1), linear between its neighbours.
fn numpy_percentile(values: &[f64], p: f64) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let h = p / 100.0 * (v.len() - 1) as f64;
    let (lo, frac) = (h.floor() as usize, h - h.floor());
    if lo + 1 < v.len() {
        v[lo] + frac * (v[lo + 1] - v[lo])
    } else {
        v[lo]
    }
}

/// The Navion with its aileron acting on roll alone (Cn_da = 0), so that aileron → p is
/// L_δa·c(sI − A)⁻¹e_p: exactly proportional to Cl_da, which the symmetric trim never sees.
fn navion_roll_only() -> Aircraft {
    let mut ac = Aircraft::load_named_or_file("navion").unwrap();
    let d = ac.aero.linear_mut().unwrap();
    *d.get_mut("Cn_da").unwrap() = 0.0;
    *d.get_mut("CY_da").unwrap() = 0.0;
    ac
}

fn options(input: &str, output: &str, points: usize) -> BodeOptions {
    BodeOptions {
        input: input.into(),
        output: output.into(),
        points,
        omega_min_rad_s: None,
        omega_max_rad_s: None,
    }
}

fn band_of(ac: &Aircraft, input: &str, output: &str, n: usize, seed: u64) -> FrequencyBand {
    let nominal = bode_report(ac, &options(input, output, 40)).unwrap();
    let members = sample_derivative_sets(ac, n, seed).unwrap();
    frequency_band(
        ac,
        &TrimTarget::level(ac),
        input,
        output,
        &nominal.response,
        &members,
        seed,
    )
    .unwrap()
}

#[test]
fn an_aileron_gain_band_is_the_gain_ratio_of_the_samples_and_its_normal_quantiles() {
    let mut ac = navion_roll_only();
    let cl_da = ac.aero.linear().unwrap().get("Cl_da").unwrap();
    let rel = 0.1;
    ac.uncertainty.set("Cl_da", rel * cl_da.abs());
    let n = 200;
    let nominal = bode_report(&ac, &options("aileron", "p", 40)).unwrap();
    let band = band_of(&ac, "aileron", "p", n, 11);
    assert_eq!(
        (band.samples, band.used, band.failed, band.unstable),
        (n, n, 0, 0)
    );
    assert_eq!(band.percentiles, [5.0, 50.0, 95.0]);
    // Independent: each sample's gain ratio |Cl_da,k / Cl_da| in dB, its numpy percentiles.
    let ratios_db: Vec<f64> = sample_derivative_sets(&ac, n, 11)
        .unwrap()
        .iter()
        .map(|d| 20.0 * (d.get("Cl_da").unwrap() / cl_da).abs().log10())
        .collect();
    for (i, p) in nominal.response.iter().enumerate() {
        for (k, pc) in [5.0, 50.0, 95.0].into_iter().enumerate() {
            let expected = p.magnitude_db + numpy_percentile(&ratios_db, pc);
            // G scales exactly with Cl_da; 1e-9 dB covers the eigen-solver's round-off.
            assert!(
                (band.magnitude_db[k][i] - expected).abs() < 1e-9,
                "ω = {}, {pc} %: {} vs {expected}",
                p.omega_rad_s,
                band.magnitude_db[k][i]
            );
            // A gain changes no phase: the phase band is the nominal line.
            assert!((band.phase_deg[k][i] - p.phase_deg).abs() < 1e-9);
        }
    }
    // Analytic: the 5/95 % ratios of N(1, 0.1²) are 1 ∓ 1.645·0.1. A sample quantile's
    // standard error is √(0.05·0.95/N)/φ(1.645)·σ = 0.0154/0.1031·0.1 = 0.015 for N = 200;
    // the tolerance 0.045 is three of them.
    let ratio = |db: f64| 10f64.powf(db / 20.0);
    let low = ratio(band.magnitude_db[0][0] - nominal.response[0].magnitude_db);
    let high = ratio(band.magnitude_db[2][0] - nominal.response[0].magnitude_db);
    assert!((low - (1.0 - 1.645 * rel)).abs() < 0.045, "{low}");
    assert!((high - (1.0 + 1.645 * rel)).abs() < 0.045, "{high}");
}

#[test]
fn a_bode_band_collapses_onto_the_nominal_follows_its_median_and_its_seed() {
    let mut ac = Aircraft::load_named_or_file("navion").unwrap();
    ac.uncertainty.set("Cm_q", 1e-12);
    let nominal = bode_report(&ac, &options("elevator", "q", 40)).unwrap();
    let tiny = band_of(&ac, "elevator", "q", 20, 0);
    for (i, p) in nominal.response.iter().enumerate() {
        for k in 0..3 {
            assert!((tiny.magnitude_db[k][i] - p.magnitude_db).abs() < 1e-9);
            assert!((tiny.phase_deg[k][i] - p.phase_deg).abs() < 1e-9);
        }
    }
    // 5 % of Cm_q: the median within 0.1 dB and 1° of the nominal everywhere (the response
    // is smooth in Cm_q, so the median sample is the nominal to first order).
    ac.uncertainty.set("Cm_q", 0.05 * 9.96);
    let band = band_of(&ac, "elevator", "q", 60, 5);
    for (i, p) in nominal.response.iter().enumerate() {
        assert!((band.magnitude_db[1][i] - p.magnitude_db).abs() < 0.1);
        assert!((band.phase_deg[1][i] - p.phase_deg).abs() < 1.0);
        assert!(band.magnitude_db[0][i] <= band.magnitude_db[2][i]);
    }
    // The band has width somewhere (near the short period) and none of the ±360° jumps.
    let widest = (0..40)
        .map(|i| band.magnitude_db[2][i] - band.magnitude_db[0][i])
        .fold(0.0, f64::max);
    assert!(widest > 0.05, "{widest}");
    assert!((0..40).all(|i| (band.phase_deg[1][i] - nominal.response[i].phase_deg).abs() < 90.0));
    // Reproducible by seed, another seed another band; the same on 1 and 2 threads.
    assert_eq!(band, band_of(&ac, "elevator", "q", 60, 5));
    assert_ne!(
        band.magnitude_db,
        band_of(&ac, "elevator", "q", 60, 6).magnitude_db
    );
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| band_of(&ac, "elevator", "q", 60, 5))
    };
    assert_eq!(on(1), on(2));
    assert_eq!(on(1), band);
}

#[test]
fn the_bode_command_carries_the_band_in_its_document_text_and_plot() {
    let request = BodeRequest {
        from: "elevator".into(),
        to: "q".into(),
        points: 30,
        samples: Some(30),
        seed: 2,
        ..BodeRequest::default()
    };
    let mut loaded = dynstab::commands::input::AircraftInput::named("navion")
        .load()
        .unwrap();
    loaded.aircraft.uncertainty.set("Cm_de", 0.1);
    let outcome = bode::run_loaded(&request, loaded.clone()).unwrap();
    let json = outcome.json().unwrap();
    let band = &json["band"];
    assert_eq!(band["samples"], 30);
    assert_eq!(band["seed"], 2);
    assert_eq!(band["magnitude_db"].as_array().unwrap().len(), 3);
    assert_eq!(band["magnitude_db"][0].as_array().unwrap().len(), 30);
    assert!(
        outcome
            .text()
            .contains("band: 5/50/95 % percentiles of 30 of 30 samples")
    );
    let fig = outcome.figure();
    assert!(
        fig.title.contains("shaded: 5–95 % of 30 samples"),
        "{}",
        fig.title
    );
    for panel in &fig.panels {
        assert_eq!(panel.series[0].style, SeriesStyle::Band);
        assert_eq!(panel.series[0].label, "5–95 % of 30 samples");
    }
    // Without --samples: no band, in the JSON or the figure.
    let plain = bode::run_loaded(
        &BodeRequest {
            samples: None,
            ..request.clone()
        },
        loaded,
    )
    .unwrap();
    assert!(plain.json().unwrap().get("band").is_none());
    assert!(
        plain.figure().panels[0]
            .series
            .iter()
            .all(|s| s.style != SeriesStyle::Band)
    );
}

/// A short elevator doublet of the Navion, every 0.05 s of a 0.01 s run.
fn doublet_request(samples: Option<usize>, seed: u64) -> SimulateRequest {
    let mut r = SimulateRequest {
        output_dt: Some(0.05),
        ..SimulateRequest::default()
    };
    r.run.aircraft.aircraft = "navion".into();
    r.run.input = vec!["elevator:doublet:3:0.5".into()];
    r.run.duration = Some(3.0);
    r.run.samples = samples;
    r.run.seed = seed;
    r
}

/// The outcome of `request` on the Navion with standard errors `sigmas`.
fn simulate_with(request: &SimulateRequest, sigmas: &[(&str, f64)]) -> simulate::SimulateOutcome {
    // Prepared without the band (the built-in Navion has no uncertainty), then given one.
    let plain = SimulateRequest {
        run: dynstab::commands::simulate::RunRequest {
            samples: None,
            ..request.run.clone()
        },
        ..request.clone()
    };
    let mut prepared = simulate::prepare(&plain).unwrap();
    for (name, s) in sigmas {
        prepared.scenario.aircraft.uncertainty.set(name, *s);
    }
    simulate::run_prepared(request, prepared).unwrap()
}

/// Reads one quantity from a sample.
type Getter = fn(&Sample) -> f64;

fn value_at(trajectory: &Trajectory, t: f64, get: Getter) -> f64 {
    let s = trajectory
        .samples
        .iter()
        .find(|s| (s.t - t).abs() < 1e-9)
        .unwrap();
    get(s)
}

#[test]
fn a_simulation_band_is_the_numpy_percentiles_of_the_runs_and_contains_the_nominal() {
    let sigmas = [("Cm_q", 2.0), ("Cm_de", 0.09)];
    let n = 40;
    let outcome = simulate_with(&doublet_request(Some(n), 4), &sigmas);
    let band = outcome.band.as_ref().unwrap();
    assert_eq!(
        (band.samples, band.used, band.failed, band.stopped),
        (n, n, 0, 0)
    );
    assert_eq!(band.t_s, outcome.written.times());
    // Independent: the same draws, each flown by the scenario, read at the band's times.
    let scenario = &outcome.scenario;
    let runs: Vec<Trajectory> = sample_derivative_sets(&scenario.aircraft, n, 4)
        .unwrap()
        .into_iter()
        .map(|d| {
            scenario
                .run_aircraft(&with_derivatives(&scenario.aircraft, d))
                .unwrap()
                .trajectory
        })
        .collect();
    let channels: [(&str, Getter); 4] = [
        ("alpha", |s| s.air.alpha),
        ("q", |s| s.state.q),
        ("theta", |s| s.state.theta),
        ("altitude", |s| s.state.altitude),
    ];
    for (name, get) in channels {
        let c = band.channel(name).unwrap();
        for (i, &t) in band.t_s.iter().enumerate().step_by(3) {
            let values: Vec<f64> = runs.iter().map(|r| value_at(r, t, get)).collect();
            for (k, p) in [5.0, 50.0, 95.0].into_iter().enumerate() {
                let expected = numpy_percentile(&values, p);
                assert!(
                    (c.values[k][i] - expected).abs() <= 1e-12 * expected.abs().max(1e-9),
                    "{name} at t = {t}, {p} %: {} vs {expected}",
                    c.values[k][i]
                );
            }
            // The nominal inside the 5–95 % band (to 1 % of the band's width and 1e-12).
            let nominal = value_at(&outcome.written, t, get);
            let slack = 0.01 * (c.values[2][i] - c.values[0][i]) + 1e-12 * nominal.abs();
            assert!(
                c.values[0][i] - slack <= nominal && nominal <= c.values[2][i] + slack,
                "{name} at t = {t}: {nominal} outside [{}, {}]",
                c.values[0][i],
                c.values[2][i]
            );
        }
    }
    // The band has width where the doublet acts: q at 1 s spreads by more than 0.1 deg/s.
    let q = band.channel("q").unwrap();
    let i = band
        .t_s
        .iter()
        .position(|t| (t - 1.0).abs() < 1e-9)
        .unwrap();
    assert!((q.values[2][i] - q.values[0][i]).to_degrees() > 0.1);
}

#[test]
fn a_simulation_band_collapses_without_uncertainty_and_is_reproducible_on_any_threads() {
    let tiny = simulate_with(&doublet_request(Some(10), 0), &[("Cm_q", 1e-12)]);
    let band = tiny.band.as_ref().unwrap();
    for c in &band.channels {
        let nominal: Vec<f64> = match c.name {
            "alpha" => tiny.written.series(|s| s.air.alpha),
            "q" => tiny.written.series(|s| s.state.q),
            "airspeed" => tiny.written.series(|s| s.air.airspeed),
            "altitude" => tiny.written.series(|s| s.state.altitude),
            "thrust" => tiny.written.series(|s| s.thrust),
            _ => continue,
        };
        for k in 0..3 {
            for (b, v) in c.values[k].iter().zip(&nominal) {
                assert!(
                    (b - v).abs() <= 1e-9 * v.abs().max(1.0),
                    "{}: {b} vs {v}",
                    c.name
                );
            }
        }
    }
    let sigmas = [("Cm_q", 2.0), ("Cn_r", 0.02)];
    let request = doublet_request(Some(12), 3);
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| simulate_with(&request, &sigmas).json().unwrap())
    };
    let one = on(1);
    assert_eq!(one, on(2));
    assert_eq!(one["band"]["seed"], 3);
    let other = simulate_with(&doublet_request(Some(12), 4), &sigmas)
        .json()
        .unwrap();
    assert_ne!(one["band"]["channels"], other["band"]["channels"]);
    // The summary says what the band is; the plot shades it, captioned, behind each curve.
    let outcome = simulate_with(&request, &sigmas);
    assert!(
        outcome
            .text()
            .contains("band: 5/50/95 % percentiles at every written row of 12 of 12 runs")
    );
    let fig = outcome.figure();
    assert!(
        fig.title.ends_with("(shaded: 5–95 % of 12 samples)"),
        "{}",
        fig.title
    );
    let rates = fig.panels.iter().find(|p| p.title == "body rates").unwrap();
    let styles: Vec<SeriesStyle> = rates.series.iter().map(|s| s.style).collect();
    assert_eq!(
        styles,
        [SeriesStyle::Band, SeriesStyle::Line].repeat(3),
        "a band behind each of p, q, r"
    );
    assert_eq!(rates.series[0].label, "5–95 % of 12 samples");
    // q's band in deg/s, around the curve: its polygon's first point is q's 5 % at t = 0.
    let q = outcome.band.as_ref().unwrap().channel("q").unwrap();
    assert!((rates.series[2].y[0] - q.values[0][0].to_degrees()).abs() < 1e-12);
}

#[test]
fn bands_are_refused_where_they_cannot_be_drawn() {
    // The built-in Navion has no [aero.uncertainty]; the F-16's tables have no derivatives.
    let e = simulate::prepare(&doublet_request(Some(10), 0))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("no [aero.uncertainty]") && e.contains("docs/aircraft-format.md"),
        "{e}"
    );
    let mut f16 = doublet_request(Some(10), 0);
    f16.run.aircraft.aircraft = "f16".into();
    let e = simulate::prepare(&f16).unwrap_err().to_string();
    assert!(e.contains("linear derivative model"), "{e}");
    // A sweep shares the run request and refuses the option rather than ignore it.
    let e = doublet_request(Some(10), 0)
        .run
        .prepare()
        .unwrap_err()
        .to_string();
    assert!(e.contains("an option of simulate and bode"), "{e}");
    let bode = BodeRequest {
        from: "elevator".into(),
        to: "q".into(),
        samples: Some(1),
        ..BodeRequest::default()
    };
    let mut loaded = dynstab::commands::input::AircraftInput::named("navion")
        .load()
        .unwrap();
    loaded.aircraft.uncertainty.set("Cm_q", 0.1);
    let e = bode::run_loaded(&bode, loaded).unwrap_err().to_string();
    assert!(e.contains("between 2 and 100000"), "{e}");
}
