//! `dynstab trim`: steady straight flight (level or climbing) or a level turn.

use crate::output::outln;
use clap::Args;
use dynstab::commands::trim::{self, TrimDocument, TrimReport, TrimRequest, TurnTrimReport};

use crate::args::{AircraftArgs, print_notes};
use crate::output::print_json_sorted;

/// Trim for steady, straight, wings-level flight.
#[derive(Args)]
pub struct TrimArgs {
    #[command(flatten)]
    aircraft: AircraftArgs,
    /// Flight-path angle, degrees (positive climbing).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    gamma: f64,
    /// Bank angle of a steady level turn, degrees (solves α, β, θ, δe, δa, δr and T).
    #[arg(long, allow_negative_numbers = true)]
    bank: Option<f64>,
    /// Turn rate of a steady level coordinated turn, deg/s (bank from Stevens & Lewis's turn
    /// coordination constraint).
    #[arg(long, allow_negative_numbers = true, conflicts_with = "bank")]
    turn_rate: Option<f64>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

impl TrimArgs {
    /// The library request of these flags.
    pub fn request(&self) -> TrimRequest {
        TrimRequest {
            aircraft: self.aircraft.request(),
            gamma: self.gamma,
            bank: self.bank,
            turn_rate: self.turn_rate,
        }
    }
}

pub fn run(args: TrimArgs) -> anyhow::Result<()> {
    let outcome = trim::run(&args.request())?;
    print_notes(&outcome.loaded.notes);
    if args.json {
        return print_json_sorted(&outcome.document);
    }
    match &outcome.document {
        TrimDocument::Straight(t) => print_straight(t),
        TrimDocument::Turn(t) => print_turn(t),
    }
}

fn print_straight(t: &TrimReport) -> anyhow::Result<()> {
    outln!("Trim of {} (steady straight flight)", t.aircraft);
    outln!("  airspeed          {:>12.4} m/s", t.speed_m_s);
    outln!(
        "  altitude          {:>12.2} m   (density {:.5} kg/m³)",
        t.altitude_m,
        t.density_kg_m3
    );
    outln!(
        "  flight-path angle {:>12.4} deg",
        t.flight_path_angle_rad.to_degrees()
    );
    outln!("  angle of attack   {:>12.4} deg", t.alpha_rad.to_degrees());
    outln!("  pitch angle       {:>12.4} deg", t.theta_rad.to_degrees());
    outln!(
        "  elevator          {:>12.4} deg (trailing edge down positive)",
        t.elevator_rad.to_degrees()
    );
    outln!("  thrust            {:>12.2} N", t.thrust_N);
    if let Some(throttle) = t.throttle {
        outln!("  throttle          {throttle:>12.5} (fraction of the engine's range)");
    }
    outln!("  CL, CD            {:>12.5}, {:.5}", t.CL, t.CD);
    outln!(
        "  residuals         {:.2e} (largest of u̇ v̇ ẇ [m/s²], ṗ q̇ ṙ [rad/s²]) after {} Newton iterations",
        t.max_residual,
        t.iterations
    );
    crate::output::print_warnings(&t.warnings)
}

fn print_turn(r: &TurnTrimReport) -> anyhow::Result<()> {
    let t = &r.turn;
    outln!("Steady level turn of {}", r.aircraft);
    outln!(
        "  airspeed, altitude  {:.3} m/s, {:.1} m",
        t.speed,
        t.altitude
    );
    outln!(
        "  bank, turn rate     {:.3} deg, {:.4} deg/s (radius {:.1} m)",
        t.bank.to_degrees(),
        t.turn_rate.to_degrees(),
        t.speed / t.turn_rate
    );
    outln!(
        "  alpha, beta, theta  {:.4}, {:.4}, {:.4} deg",
        t.alpha.to_degrees(),
        t.beta.to_degrees(),
        t.theta.to_degrees()
    );
    outln!(
        "  elevator, aileron, rudder  {:.4}, {:.4}, {:.4} deg",
        t.controls[0].to_degrees(),
        t.controls[1].to_degrees(),
        t.controls[2].to_degrees()
    );
    outln!("  thrust              {:.2} N", t.thrust);
    outln!("  largest residual    {:.2e}", r.max_residual());
    crate::output::print_warnings(&r.warnings)
}
