//! A CG-range study through the library: the Navion (Nelson's data, built in) flown with its CG
//! from 10 % to 40 % of the mean chord. For each CG: static margin, trim elevator, short-period
//! and phugoid frequency and damping, and the MIL-F-8785C level of the short period.
//!
//! Run: `cargo run --release -p dynstab --example cg_range`
//!
//! What to expect: the static margin falls linearly as the CG moves aft (by exactly the CG
//! shift, since the neutral point does not move), the trim elevator moves from trailing edge up
//! to trailing edge down, and the short-period frequency falls with the margin.

use dynstab::aero::AeroInput;
use dynstab::aircraft::{Aircraft, AircraftClass, FlightPhase};
use dynstab::dynamics::RigidBody;
use dynstab::flying_qualities::assess;
use dynstab::linear::{ModeName, analyse, linearize};
use dynstab::trim::{Trim, TrimTarget, trim};

/// Static margin −dCm/dCL about the CG at the trim α (central difference of the aero model).
fn static_margin(aircraft: &Aircraft, t: &Trim) -> f64 {
    let body = RigidBody::new(aircraft, aircraft.aero.clone(), 0.0);
    let at = |alpha: f64| {
        body.coefficients_about_cg(&AeroInput {
            alpha,
            mach: 0.0,
            ..AeroInput::default()
        })
        .base
    };
    let h = 1e-4;
    let (up, down) = (at(t.alpha + h), at(t.alpha - h));
    -(up.pitch - down.pitch) / (up.lift - down.lift)
}

fn main() -> dynstab::Result<()> {
    let navion = Aircraft::load_named_or_file("navion")?;
    println!(
        "{} at {:.1} m/s, {:.0} m; CG as a fraction of the mean chord aft of its leading edge",
        navion.name, navion.condition.speed, navion.condition.altitude
    );
    println!(
        "{:>5} {:>8} {:>11} {:>9} {:>7} {:>10} {:>7} {:>6}",
        "xcg", "margin", "elevator°", "ωn_sp", "ζ_sp", "ωn_ph", "ζ_ph", "level"
    );
    for step in 0..=6 {
        let xcg = 0.10 + 0.05 * step as f64;
        let aircraft = navion.with_xcg(xcg)?;
        let level = TrimTarget::level(&aircraft);
        let trimmed = trim(&aircraft, &level)?;
        let lin = linearize(&aircraft, &level)?;
        let modes = analyse(&lin)?;
        let quality = assess(&lin, &modes, AircraftClass::I, FlightPhase::B);
        let sp_level = quality
            .modes
            .iter()
            .find(|m| m.mode == "short_period")
            .map_or("-".to_string(), |m| m.level.to_string());
        let sp = modes.mode(ModeName::ShortPeriod);
        let ph = modes.mode(ModeName::Phugoid);
        let show = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.3}"));
        println!(
            "{:>5.2} {:>8.3} {:>11.3} {:>9} {:>7} {:>10} {:>7} {:>6}",
            xcg,
            static_margin(&aircraft, &trimmed),
            trimmed.elevator.to_degrees(),
            show(sp.and_then(|m| m.natural_frequency_rad_s)),
            show(sp.and_then(|m| m.damping_ratio)),
            show(ph.and_then(|m| m.natural_frequency_rad_s)),
            show(ph.and_then(|m| m.damping_ratio)),
            sp_level
        );
    }
    Ok(())
}
