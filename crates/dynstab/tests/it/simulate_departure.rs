//! Issue 22, items 15, 16, 17, 20 and 10 (simulation part): a departure is a result, runs start
//! from trim, a decimated run is streamed, a sweep never calls a stable aircraft diverging, and a
//! trim beyond the controls is refused or warned.

use dynstab::aircraft::Aircraft;
use dynstab::commands::simulate::{self, RunRequest, SimulateRequest};
use dynstab::commands::sweep::{self as sweep_cmd, SweepRequest};
use dynstab::commands::trim::trim_report;
use dynstab::dynamics::{Attitude, InputSignal};
use dynstab::scenario::Scenario;

fn request(aircraft: &str, inputs: &[&str], duration: f64) -> RunRequest {
    let mut r = RunRequest {
        input: inputs.iter().map(|s| s.to_string()).collect(),
        duration: Some(duration),
        ..RunRequest::default()
    };
    r.aircraft.aircraft = aircraft.to_string();
    r
}

fn f16_doublet(attitude: Attitude) -> Scenario {
    let mut s = Scenario::new(Aircraft::load_named_or_file("f16").unwrap());
    s.start_from_trim = true;
    s.options.attitude = attitude;
    s.schedule
        .signals
        .push(InputSignal::parse_short("elevator:doublet:2:1").unwrap());
    s
}

#[test]
fn the_f16_doublet_flies_through_its_departure_and_reports_it() {
    // The README's `simulate f16 --input elevator:doublet:2:1`: 20 s at dt 0.01.
    let result = f16_doublet(Attitude::Quaternion).run().unwrap();
    assert!(result.stop.is_none(), "{:?}", result.stop);
    let samples = &result.trajectory.samples;
    assert_eq!(samples.len(), 2001);
    assert!((samples.last().unwrap().t - 20.0).abs() < 1e-9);
    let d = result.departure.expect("the doublet departs the F-16");
    // The first criterion met: the dive 100 m below the sea-level start at 3.43 s (α passes
    // 30° later); whichever it is, it comes after the doublet starts and before 6 s.
    assert!(d.time_s > 1.0 && d.time_s < 6.0, "{d:?}");
    assert!(
        ["alpha", "altitude", "airspeed"].contains(&d.criterion),
        "{d:?}"
    );
    // The flight really departs: α passes 30° and the nose goes through the vertical, where
    // the Euler attitude used to abort (|θ| within 0.5° of 90°, or φ and ψ flipped by ~180°).
    let peak_alpha = samples.iter().fold(0.0f64, |m, s| m.max(s.air.alpha.abs()));
    assert!(
        peak_alpha > 30f64.to_radians(),
        "{}",
        peak_alpha.to_degrees()
    );
    let through_vertical = samples
        .iter()
        .any(|s| s.state.theta.abs() > 89.5f64.to_radians() || s.state.phi.abs() > 3.0);
    assert!(through_vertical);
    assert!(
        samples
            .iter()
            .all(|s| s.state.u.is_finite() && s.air.alpha.is_finite())
    );
}

#[test]
fn euler_angles_stop_the_f16_at_the_singularity_as_a_result() {
    let result = f16_doublet(Attitude::Euler).run().unwrap();
    let stop = result.stop.expect("Euler angles end the run at θ = −90°");
    assert!(stop.reason.contains("singular"), "{}", stop.reason);
    // The Euler run of main (35c197a) aborted at 5.380 s.
    assert!((stop.time_s - 5.38).abs() < 0.05, "{}", stop.time_s);
    let last = result.trajectory.samples.last().unwrap();
    assert!(last.t < stop.time_s && last.state.theta.abs() <= 89.9f64.to_radians());
    assert!(result.departure.is_some());
}

#[test]
fn simulate_starts_from_trim_unless_told_not_to() {
    // seed2's file starts at 2,000 N of thrust where trim needs 111.5 kN.
    let req = SimulateRequest {
        run: request("seed2-fighter", &["elevator:3211:6:1"], 20.0),
        output_dt: Some(0.05),
        sensor_noise: None,
    };
    let out = simulate::run(&req).unwrap();
    let s = &out.summary;
    assert_eq!(s.start, "trim");
    let trim = s.trim.expect("started from trim");
    assert!(
        (trim.thrust - 111.5e3).abs() < 0.005 * 111.5e3,
        "{}",
        trim.thrust
    );
    // Trimmed, the 3-2-1-1 leaves the fighter within 300 m of its 2,400 m (untrimmed: −1.6 km).
    assert!(
        (s.final_altitude_m - 2400.0).abs() < 300.0,
        "{}",
        s.final_altitude_m
    );
    assert!(
        out.notes.iter().any(|n| n.contains("level trim")),
        "{:?}",
        out.notes
    );

    let mut no_trim = req.clone();
    no_trim.run.no_trim = true;
    let out = simulate::run(&no_trim).unwrap();
    assert_eq!(out.summary.start, "initial_state");
    assert!(out.summary.trim.is_none());
    assert!(
        out.summary.final_altitude_m < 1000.0,
        "{}",
        out.summary.final_altitude_m
    );
    let json = serde_json::to_value(&out.summary).unwrap();
    assert_eq!(json["start"], "initial_state");
    assert!(json["trim"].is_null() && json.get("departure").is_none());

    let mut both = req.clone();
    both.run.no_trim = true;
    both.run.trim = true;
    let e = simulate::run(&both).unwrap_err().to_string();
    assert!(e.contains("--trim and --no-trim"), "{e}");

    // The deprecated `trim` is a no-op with a note.
    let mut old = req.clone();
    old.run.trim = true;
    let out = simulate::run(&old).unwrap();
    assert_eq!(out.summary.start, "trim");
    assert!(out.notes.iter().any(|n| n.contains("deprecated")));

    // A scenario file's `trim = false` is an explicit start from the initial state.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("s.toml");
    std::fs::write(&file, "trim = false\nduration = 2.0\n").unwrap();
    let mut from_file = req.clone();
    from_file.run.scenario = Some(file);
    from_file.run.duration = None;
    let out = simulate::run(&from_file).unwrap();
    assert_eq!(out.summary.start, "initial_state");
    assert!(
        out.notes.iter().any(|n| n.contains("trim = false")),
        "{:?}",
        out.notes
    );
}

#[test]
fn the_attitude_is_a_quaternion_unless_asked_and_lateral_runs_use_euler() {
    let out = simulate::run(&SimulateRequest {
        run: request("navion", &["aileron:doublet:2:1"], 2.0),
        output_dt: None,
        sensor_noise: None,
    })
    .unwrap();
    assert_eq!(out.summary.attitude, "quaternion");
    let mut lateral = request("navion", &["aileron:doublet:2:1"], 2.0);
    lateral.dof = Some("lateral".into());
    let out = simulate::run(&SimulateRequest {
        run: lateral.clone(),
        output_dt: None,
        sensor_noise: None,
    })
    .unwrap();
    assert_eq!(out.summary.attitude, "euler");
    lateral.attitude = Some("quaternion".into());
    let e = simulate::run(&SimulateRequest {
        run: lateral,
        output_dt: None,
        sensor_noise: None,
    })
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("--dof lateral") && e.contains("--attitude euler"),
        "{e}"
    );
}

#[test]
fn a_decimated_run_keeps_only_its_rows_and_its_peaks_are_over_every_step() {
    let run = request(
        "navion",
        &["elevator:3211:4:1", "aileron:doublet:3:1"],
        200.0,
    );
    let every = simulate::run(&SimulateRequest {
        run: run.clone(),
        output_dt: None,
        sensor_noise: None,
    })
    .unwrap();
    let thin = simulate::run(&SimulateRequest {
        run,
        output_dt: Some(10.0),
        sensor_noise: None,
    })
    .unwrap();
    // 20,001 steps, 21 rows kept (0, 10, …, 200 s), and only those are held.
    assert_eq!(every.summary.samples, 20_001);
    assert_eq!(thin.summary.samples, 20_001);
    assert_eq!(thin.written.samples.len(), 21);
    assert_eq!(thin.result.trajectory.samples.len(), 21);
    assert!((thin.written.samples[3].t - 30.0).abs() < 1e-9);
    // The same rows as decimating the full history afterwards.
    let after = simulate::at_output_interval(&every.written, 10.0).unwrap();
    assert_eq!(after.samples, thin.written.samples);
    // Peaks and warnings over every step, not over the 21 rows.
    assert_eq!(
        thin.summary.peak_rates_rad_s,
        every.summary.peak_rates_rad_s
    );
    assert_eq!(thin.summary.peak_alpha_rad, every.summary.peak_alpha_rad);
    assert_eq!(thin.summary.warnings, every.summary.warnings);
    let thin_peak_q = thin
        .written
        .samples
        .iter()
        .fold(0.0f64, |m, s| m.max(s.state.q.abs()));
    assert!(thin_peak_q < every.summary.peak_rates_rad_s[1]);
    // A bad interval is refused before the run.
    let e = simulate::prepare(&SimulateRequest {
        run: request("navion", &[], 1.0),
        output_dt: Some(0.0),
        sensor_noise: None,
    })
    .unwrap_err()
    .to_string();
    assert!(e.contains("--output-dt"), "{e}");
}

fn sweep(param: &str, duration: Option<f64>) -> sweep_cmd::SweepCommandOutcome {
    let mut run = request("navion", &["elevator:doublet:2:1"], 0.0);
    run.duration = duration;
    sweep_cmd::run(&SweepRequest {
        run,
        param: param.into(),
    })
    .unwrap()
}

#[test]
fn a_stable_navion_is_never_called_diverging_and_an_unstable_one_is() {
    // Cm_α = −0.02: statically stable by a hair, phugoid period ~115 s, 30 s default window.
    let out = sweep("Cm_alpha=-0.02,0.05", None);
    let rows = &out.outcome.report.runs;
    assert_eq!(rows[0].basis, "eigenvalues");
    assert_ne!(rows[0].response, "diverging", "{:?}", rows[0]);
    let sigma = rows[0].max_real_eigenvalue_per_s.unwrap();
    assert!(sigma < 0.0, "{sigma}");
    // Cm_α = +0.05: statically unstable, a real root in the right half-plane.
    assert_eq!(rows[1].response, "diverging", "{:?}", rows[1]);
    if rows[1].basis == "eigenvalues" {
        assert!(rows[1].max_real_eigenvalue_per_s.unwrap() > 1e-3);
    }
    let json = serde_json::to_value(&out.outcome.report).unwrap();
    assert_eq!(json["runs"][0]["basis"], "eigenvalues");
}

#[test]
fn a_trim_beyond_the_controls_is_refused_and_one_beyond_the_default_limits_warned() {
    let navion = Aircraft::load_named_or_file("navion").unwrap();
    // --xcg -5 needed −138° of elevator on main.
    let e = trim_report(&navion.with_xcg(-5.0).unwrap(), 0.0)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("beyond the ±45°") && e.contains("xcg = -5") && e.contains("-137.9"),
        "{e}"
    );
    // A CG 0.8 c ahead of the leading edge: a trim exists, beyond the default ±25°.
    let ahead = navion.with_xcg(-0.8).unwrap();
    let r = trim_report(&ahead, 0.0).unwrap();
    let de = r.elevator_rad.to_degrees();
    assert!(de.abs() > 25.0 && de.abs() < 45.0, "{de}");
    assert!(
        r.warnings
            .as_slice()
            .iter()
            .any(|w| w.contains("beyond the ±25°") && w.contains("[limits]")),
        "{:?}",
        r.warnings
    );
    // The normal CG has neither.
    let r = trim_report(&navion, 0.0).unwrap();
    assert!(
        !r.warnings
            .as_slice()
            .iter()
            .any(|w| w.contains("±25°") || w.contains("CG"))
    );
    // A CG outside the aircraft whose trim is still moderate is warned.
    let far = navion.with_xcg(2.5).unwrap();
    if let Ok(r) = trim_report(&far, 0.0) {
        assert!(
            r.warnings
                .as_slice()
                .iter()
                .any(|w| w.contains("xcg = 2.5")),
            "{:?}",
            r.warnings
        );
    }
}
