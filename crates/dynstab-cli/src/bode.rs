//! `dynstab bode`: transfer function (poles, zeros, gain) and frequency response of one channel.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use dynstab::aircraft::Aircraft;
use dynstab::linear::transfer::log_space;
use dynstab::linear::{ResponseKind, linearize, time_response};
use dynstab::report::figure::{Figure, Panel, Series};
use dynstab::trim::TrimTarget;

/// Arguments of `dynstab bode`.
#[derive(clap::Args)]
pub struct BodeArgs {
    /// Aircraft file or built-in example name.
    pub aircraft: String,
    /// Input: elevator, aileron, rudder (rad), throttle (N), crosswind, gust (m/s).
    #[arg(long)]
    pub from: String,
    /// Output: u, w (m/s), alpha, theta, beta, phi, psi (rad), q, p, r (rad/s), n_z (g), v (m/s).
    #[arg(long)]
    pub to: String,
    /// Number of frequencies (log-spaced).
    #[arg(long, default_value_t = 200)]
    pub points: usize,
    /// Lowest angular frequency, rad/s (default: a decade below the slowest pole or zero).
    #[arg(long)]
    pub w_min: Option<f64>,
    /// Highest angular frequency, rad/s (default: a decade above the fastest).
    #[arg(long)]
    pub w_max: Option<f64>,
    /// Print the response as CSV on stdout instead of the summary.
    #[arg(long)]
    pub csv: bool,
    /// Write a Bode plot (.svg or .png).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write the channel's A, b, c, d as JSON (for independent cross-checks).
    #[arg(long)]
    pub matrices: Option<PathBuf>,
    /// Write the unit step and impulse responses of the linear model as CSV.
    #[arg(long)]
    pub time_response: Option<PathBuf>,
    /// Duration of the time responses, s.
    #[arg(long, default_value_t = 30.0)]
    pub t_end: f64,
}

pub fn run(args: BodeArgs) -> anyhow::Result<()> {
    let ac = Aircraft::load_named_or_file(&args.aircraft)?;
    let lin = linearize(&ac, &TrimTarget::level(&ac))
        .with_context(|| format!("linearizing '{}'", ac.name))?;
    let siso = lin.channel(&args.from, &args.to)?;
    let tf = dynstab::linear::TransferFunction::from_siso(&siso)?;
    let (lo, hi) = tf.default_range();
    let omegas = log_space(
        args.w_min.unwrap_or(lo),
        args.w_max.unwrap_or(hi),
        args.points,
    )?;
    let bode = tf.bode(&omegas)?;
    if let Some(path) = &args.matrices {
        let json = serde_json::to_string_pretty(&siso)?;
        std::fs::write(path, json).with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(path) = &args.time_response {
        let dt = args.t_end / 3000.0;
        let step = time_response(&siso, ResponseKind::Step, args.t_end, dt)?;
        let imp = time_response(&siso, ResponseKind::Impulse, args.t_end, dt)?;
        let mut text = format!("t_s,step_{0},impulse_{0}\n", args.to);
        for i in 0..step.t.len() {
            text.push_str(&format!("{},{},{}\n", step.t[i], step.y[i], imp.y[i]));
        }
        std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(path) = &args.plot {
        let w: Vec<f64> = bode.iter().map(|b| b.omega_rad_s).collect();
        let mut mag = Panel::new(
            format!("{} → {}: magnitude", args.from, args.to),
            "ω (rad/s)",
            "|G| (dB)",
        )
        .with(Series::line(
            "",
            w.clone(),
            bode.iter().map(|b| b.magnitude_db).collect(),
        ));
        mag.log_x = true;
        let mut ph = Panel::new("phase", "ω (rad/s)", "phase (deg)").with(Series::line(
            "",
            w,
            bode.iter().map(|b| b.phase_deg).collect(),
        ));
        ph.log_x = true;
        Figure::new(format!("{}: Bode", ac.name), vec![mag, ph], 1)
            .save(path)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    let mut out = std::io::stdout().lock();
    if args.csv {
        writeln!(out, "omega_rad_s,magnitude,magnitude_db,phase_deg")?;
        for b in &bode {
            writeln!(
                out,
                "{:.17e},{:.17e},{:.17e},{:.17e}",
                b.omega_rad_s, b.magnitude, b.magnitude_db, b.phase_deg
            )?;
        }
        return Ok(());
    }
    let fmt = |v: &[[f64; 2]]| -> String {
        v.iter()
            .map(|p| {
                if p[1] == 0.0 {
                    format!("{:.5}", p[0])
                } else {
                    format!("{:.5}{:+.5}i", p[0], p[1])
                }
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    writeln!(
        out,
        "{}: {} → {} (SI units, rad)",
        ac.name, args.from, args.to
    )?;
    writeln!(out, "poles:  {}", fmt(&tf.poles))?;
    writeln!(out, "zeros:  {}", fmt(&tf.zeros))?;
    writeln!(out, "gain K: {:.6e}  (G = K Π(s − z)/Π(s − p))", tf.gain)?;
    match tf.dc_gain {
        Some(g) => writeln!(out, "DC gain: {g:.6e}")?,
        None => writeln!(out, "DC gain: none (pole at s = 0)")?,
    }
    let peak = bode
        .iter()
        .max_by(|a, b| a.magnitude.total_cmp(&b.magnitude))
        .map(|b| (b.omega_rad_s, b.magnitude_db));
    if let Some((w, db)) = peak {
        writeln!(out, "peak |G| = {db:.2} dB at ω = {w:.4} rad/s")?;
    }
    Ok(())
}
