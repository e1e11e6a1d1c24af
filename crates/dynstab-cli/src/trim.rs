//! `dynstab trim`: steady straight flight (level or climbing) at a speed and altitude.

use anyhow::Context;
use clap::Args;
use dynstab::aircraft::Aircraft;
use dynstab::trim::{TrimTarget, trim, trim_turn};

/// Trim for steady, straight, wings-level flight.
#[derive(Args)]
pub struct TrimArgs {
    /// Aircraft TOML file or built-in example name.
    aircraft: String,
    /// True airspeed, m/s (default: the file's condition).
    #[arg(long)]
    speed: Option<f64>,
    /// Geometric altitude, m (default: the file's condition).
    #[arg(long)]
    altitude: Option<f64>,
    /// Flight-path angle, degrees (positive climbing).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    gamma: f64,
    /// Bank angle of a steady level turn, degrees (solves α, β, θ, δe, δa, δr and T).
    #[arg(long, allow_negative_numbers = true)]
    bank: Option<f64>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: TrimArgs) -> anyhow::Result<()> {
    let aircraft = Aircraft::load_named_or_file(&args.aircraft)?;
    let aircraft = aircraft.at_condition(args.speed, args.altitude)?;
    if let Some(bank) = args.bank {
        return run_turn(&aircraft, bank.to_radians(), args.json);
    }
    let target = TrimTarget {
        flight_path_angle: args.gamma.to_radians(),
        ..TrimTarget::level(&aircraft)
    };
    let t = trim(&aircraft, &target).with_context(|| format!("trimming {}", aircraft.name))?;
    if args.json {
        let value = serde_json::json!({
            "aircraft": aircraft.name,
            "units": "SI; angles rad; residuals m/s^2 (u,v,w) and rad/s^2 (p,q,r)",
            "speed_m_s": t.speed,
            "altitude_m": t.altitude,
            "density_kg_m3": t.density,
            "flight_path_angle_rad": t.flight_path_angle,
            "alpha_rad": t.alpha,
            "theta_rad": t.theta,
            "elevator_rad": t.elevator,
            "thrust_N": t.thrust,
            "CL": t.lift_coefficient,
            "CD": t.drag_coefficient,
            "residuals": t.residuals,
            "max_residual": t.max_residual(),
            "iterations": t.iterations,
        });
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else {
        println!("Trim of {} (steady straight flight)", aircraft.name);
        println!("  airspeed          {:>12.4} m/s", t.speed);
        println!(
            "  altitude          {:>12.2} m   (density {:.5} kg/m³)",
            t.altitude, t.density
        );
        println!(
            "  flight-path angle {:>12.4} deg",
            t.flight_path_angle.to_degrees()
        );
        println!("  angle of attack   {:>12.4} deg", t.alpha.to_degrees());
        println!("  pitch angle       {:>12.4} deg", t.theta.to_degrees());
        println!(
            "  elevator          {:>12.4} deg (trailing edge down positive)",
            t.elevator.to_degrees()
        );
        println!("  thrust            {:>12.2} N", t.thrust);
        println!(
            "  CL, CD            {:>12.5}, {:.5}",
            t.lift_coefficient, t.drag_coefficient
        );
        println!(
            "  residuals         {:.2e} (largest of u̇ v̇ ẇ [m/s²], ṗ q̇ ṙ [rad/s²]) after {} Newton iterations",
            t.max_residual(),
            t.iterations
        );
    }
    Ok(())
}

fn run_turn(aircraft: &Aircraft, bank: f64, json: bool) -> anyhow::Result<()> {
    let c = &aircraft.condition;
    let t = trim_turn(aircraft, c.speed, c.altitude, bank)
        .with_context(|| format!("trimming {} in a turn", aircraft.name))?;
    if json {
        let mut value = serde_json::to_value(t)?;
        value["units"] =
            "SI; angles rad; turn_rate rad/s; controls [elevator, aileron, rudder] rad".into();
        value["aircraft"] = aircraft.name.clone().into();
        println!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(());
    }
    println!("Steady level turn of {}", aircraft.name);
    println!(
        "  airspeed, altitude  {:.3} m/s, {:.1} m",
        t.speed, t.altitude
    );
    println!(
        "  bank, turn rate     {:.3} deg, {:.4} deg/s (radius {:.1} m)",
        t.bank.to_degrees(),
        t.turn_rate.to_degrees(),
        t.speed / t.turn_rate
    );
    println!(
        "  alpha, beta, theta  {:.4}, {:.4}, {:.4} deg",
        t.alpha.to_degrees(),
        t.beta.to_degrees(),
        t.theta.to_degrees()
    );
    println!(
        "  elevator, aileron, rudder  {:.4}, {:.4}, {:.4} deg",
        t.controls[0].to_degrees(),
        t.controls[1].to_degrees(),
        t.controls[2].to_degrees()
    );
    println!("  thrust              {:.2} N", t.thrust);
    println!(
        "  largest residual    {:.2e}",
        t.residuals.iter().fold(0.0f64, |m, r| m.max(r.abs()))
    );
    Ok(())
}
