//! `dynstab dutch-roll`: the V-tail thesis's 2-DOF (β, r) Dutch-roll model under crosswind and gusts.

use std::path::PathBuf;

use anyhow::Context;
use dynstab::aircraft::Aircraft;
use dynstab::dynamics::{CombinedWind, WindField, parse_wind};
use dynstab::linear::dutch_roll::DutchRollModel;
use dynstab::linear::linearize;
use dynstab::report::figure::{Figure, Panel, Series};
use dynstab::trim::TrimTarget;

/// Arguments of `dynstab dutch-roll`.
#[derive(clap::Args)]
pub struct DutchRollArgs {
    /// Aircraft file or built-in example name.
    pub aircraft: String,
    /// Crosswind (east wind, m/s): `step:SPEED[,START]` or `pulse:SPEED,START,DURATION`.
    #[arg(long)]
    pub crosswind: Vec<String>,
    /// Lateral gust: `sine:AMPLITUDE,FREQ_HZ[,START[,CYCLES]]`, `1-cos:AMPLITUDE,DURATION[,START]`
    /// or `dryden:SIGMA,LENGTH[,SEED]` (airspeed taken from the trim).
    #[arg(long)]
    pub gust: Vec<String>,
    /// Constant rudder deflection from t = 0, degrees.
    #[arg(long, default_value_t = 0.0)]
    pub rudder_deg: f64,
    /// Duration, s.
    #[arg(long, default_value_t = 30.0)]
    pub duration: f64,
    /// Integration step, s.
    #[arg(long, default_value_t = 0.005)]
    pub dt: f64,
    /// Write plots of β, β_air, r and β_g (.svg or .png).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write the time history as CSV.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Print JSON instead of the summary.
    #[arg(long)]
    pub json: bool,
}

/// Maps the CLI's disturbance forms onto `parse_wind` specs; returns the spec and the time after
/// which the disturbance no longer changes (for the log-decrement estimate).
fn to_wind_spec(kind: &str, spec: &str, speed: f64) -> anyhow::Result<(String, f64)> {
    let (form, rest) = spec.split_once(':').unwrap_or((spec, ""));
    let nums: Vec<f64> = rest
        .split(',')
        .filter(|s| !s.trim().is_empty())
        .map(|s| s.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| anyhow::anyhow!("--{kind} '{spec}': values must be numbers"))?;
    let at = |i: usize, d: f64| nums.get(i).copied().unwrap_or(d);
    Ok(match (kind, form) {
        ("crosswind", "step") => (format!("crosswind-step:{rest}"), at(1, 0.0)),
        ("crosswind", "pulse") => (format!("crosswind-pulse:{rest}"), at(1, 0.0) + at(2, 0.0)),
        ("gust", "sine") => {
            let end = nums
                .get(3)
                .map_or(f64::INFINITY, |c| at(2, 0.0) + c / at(1, 1.0));
            (format!("sine-gust:{rest}"), end)
        }
        ("gust", "1-cos") => (format!("1-cos:{rest}"), at(2, 0.0) + at(1, 0.0)),
        ("gust", "dryden") => {
            let sigma = at(0, f64::NAN);
            let length = at(1, f64::NAN);
            let seed = at(2, 1.0);
            (
                format!("dryden:{sigma},{length},{speed},{seed}"),
                f64::INFINITY,
            )
        }
        _ => anyhow::bail!(
            "--{kind} '{spec}': unknown form '{form}' (crosswind: step, pulse; gust: sine, \
             1-cos, dryden)"
        ),
    })
}

pub fn run(args: DutchRollArgs) -> anyhow::Result<()> {
    let ac = Aircraft::load_named_or_file(&args.aircraft)?;
    let lin = linearize(&ac, &TrimTarget::level(&ac))
        .with_context(|| format!("linearizing '{}'", ac.name))?;
    let model = DutchRollModel::from_linearization(&lin);
    let mut wind = CombinedWind::default();
    let mut end = 0.0f64;
    for (kind, list) in [("crosswind", &args.crosswind), ("gust", &args.gust)] {
        for spec in list {
            let (w, e) = to_wind_spec(kind, spec, lin.reference.speed)?;
            wind.parts.push(parse_wind(&w)?);
            end = end.max(e);
        }
    }
    let wind: &dyn WindField = &wind;
    let resp = model.simulate(wind, args.rudder_deg.to_radians(), args.duration, args.dt)?;
    let metrics = resp.metrics(end);
    if let Some(path) = &args.csv {
        let mut text = String::from("t_s,beta_rad,beta_air_rad,yaw_rate_rad_s,beta_g_rad\n");
        for i in 0..resp.t.len() {
            text.push_str(&format!(
                "{},{},{},{},{}\n",
                resp.t[i], resp.beta[i], resp.beta_air[i], resp.yaw_rate[i], resp.beta_g[i]
            ));
        }
        std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(path) = &args.plot {
        let deg = |v: &[f64]| v.iter().map(|x| x.to_degrees()).collect::<Vec<_>>();
        let beta = Panel::new("sideslip", "t (s)", "angle (deg)")
            .with(Series::line(
                "β (inertial)",
                resp.t.clone(),
                deg(&resp.beta),
            ))
            .with(Series::line(
                "β_air = β − β_g",
                resp.t.clone(),
                deg(&resp.beta_air),
            ))
            .with(Series::line(
                "β_g = atan(v_g/U)",
                resp.t.clone(),
                deg(&resp.beta_g),
            ));
        let r = Panel::new("yaw rate", "t (s)", "r (deg/s)").with(Series::line(
            "r",
            resp.t.clone(),
            deg(&resp.yaw_rate),
        ));
        Figure::new(format!("{}: 2-DOF Dutch roll", ac.name), vec![beta, r], 1)
            .save(path)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if args.json {
        let out = serde_json::json!({
            "aircraft": ac.name,
            "model": model,
            "metrics": metrics,
            "units": "rad, rad/s, s",
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    let opt = |v: Option<f64>| v.map_or("—".to_string(), |x| format!("{x:.4}"));
    println!(
        "{}: 2-DOF Dutch roll (β, r), U0 = {:.2} m/s",
        ac.name, model.u0
    );
    println!(
        "model: ωn = {} rad/s, ζ = {}",
        opt(model.natural_frequency_rad_s),
        opt(model.damping_ratio)
    );
    println!(
        "peak sideslip |β_air| = {:.4}° at t = {:.2} s",
        metrics.peak_sideslip_rad.to_degrees(),
        metrics.peak_sideslip_time_s
    );
    println!(
        "peak yaw rate |r| = {:.4}°/s",
        metrics.peak_yaw_rate_rad_s.to_degrees()
    );
    println!(
        "settling time (|β_air| within 5 % of peak) = {} s",
        opt(metrics.settling_time_s)
    );
    println!(
        "damping from logarithmic decrement = {}",
        opt(metrics.log_decrement_damping)
    );
    Ok(())
}
