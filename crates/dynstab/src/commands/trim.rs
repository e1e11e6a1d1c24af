//! `dynstab trim`: steady straight flight (level or climbing) or a steady level turn, and the
//! trim documents.

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use super::CommandOutput;
use super::input::{AircraftInput, LoadedAircraft};
use crate::aircraft::Aircraft;
use crate::error::{Error, Result, ResultExt};
use crate::trim::{TrimTarget, TurnTrim, trim, trim_coordinated_turn, trim_turn};
use crate::validity::{Warnings, require_finite};

/// Steady straight flight (level or climbing) at the aircraft's reference condition.
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrimReport {
    /// Aircraft name.
    pub aircraft: String,
    /// Units of the fields without a unit suffix.
    pub units: &'static str,
    /// True airspeed, m/s.
    pub speed_m_s: f64,
    /// Geometric altitude, m.
    pub altitude_m: f64,
    /// Air density, kg/m³.
    pub density_kg_m3: f64,
    /// Flight-path angle γ, rad.
    pub flight_path_angle_rad: f64,
    /// Angle of attack, rad.
    pub alpha_rad: f64,
    /// Pitch angle θ = α + γ, rad.
    pub theta_rad: f64,
    /// Elevator, rad (trailing edge down positive).
    pub elevator_rad: f64,
    /// Thrust, N.
    pub thrust_N: f64,
    /// Throttle (fraction of the engine model's range) when the aircraft has an engine model;
    /// absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub throttle: Option<f64>,
    /// Lift coefficient at trim.
    pub CL: f64,
    /// Drag coefficient at trim.
    pub CD: f64,
    /// Residual accelerations u̇ v̇ ẇ (m/s²), ṗ q̇ ṙ (rad/s²).
    pub residuals: [f64; 6],
    /// Largest |residual|.
    pub max_residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// Validity warnings (docs/validity.md); left out of the JSON when there are none.
    #[serde(skip_serializing_if = "Warnings::is_empty")]
    pub warnings: Warnings,
}

/// Units string of [`TrimReport`].
const TRIM_UNITS: &str = "SI; angles rad; residuals m/s^2 (u,v,w) and rad/s^2 (p,q,r)";

/// Trims `aircraft` for steady straight flight at its reference condition with flight-path
/// angle `flight_path_angle_rad` (positive climbing).
pub fn trim_report(aircraft: &Aircraft, flight_path_angle_rad: f64) -> Result<TrimReport> {
    let target = TrimTarget {
        flight_path_angle: flight_path_angle_rad,
        ..TrimTarget::level(aircraft)
    };
    let t = trim(aircraft, &target)?;
    let mut warnings =
        aircraft.condition_warnings("trim", t.alpha, 0.0, t.speed, t.altitude, [0.0; 3]);
    for text in crate::trim::trim_warnings(aircraft, &t) {
        warnings.push(text);
    }
    let report = TrimReport {
        aircraft: aircraft.name.clone(),
        units: TRIM_UNITS,
        speed_m_s: t.speed,
        altitude_m: t.altitude,
        density_kg_m3: t.density,
        flight_path_angle_rad: t.flight_path_angle,
        alpha_rad: t.alpha,
        theta_rad: t.theta,
        elevator_rad: t.elevator,
        thrust_N: t.thrust,
        throttle: t.throttle,
        CL: t.lift_coefficient,
        CD: t.drag_coefficient,
        residuals: t.residuals,
        max_residual: t.max_residual(),
        iterations: t.iterations,
        warnings,
    };
    require_finite(&format!("trim of {}", aircraft.name), &report)?;
    Ok(report)
}

/// A steady level turn, with the keys of [`TrimReport`] (SI, rad, unit suffixes) so that
/// straight and turning trims read alike (issue 13; tests/snapshots/DIFFERENCES.md).
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TurnTrimReport {
    /// Aircraft name.
    pub aircraft: String,
    /// Units of the fields without a unit suffix.
    pub units: &'static str,
    /// True airspeed, m/s.
    pub speed_m_s: f64,
    /// Geometric altitude, m.
    pub altitude_m: f64,
    /// Air density, kg/m³.
    pub density_kg_m3: f64,
    /// Bank angle φ, rad.
    pub bank_rad: f64,
    /// Turn rate, rad/s (positive turning right).
    pub turn_rate_rad_s: f64,
    /// Angle of attack, rad.
    pub alpha_rad: f64,
    /// Sideslip, rad.
    pub beta_rad: f64,
    /// Pitch angle, rad.
    pub theta_rad: f64,
    /// Elevator, rad (trailing edge down positive).
    pub elevator_rad: f64,
    /// Aileron, rad (right aileron trailing edge down positive).
    pub aileron_rad: f64,
    /// Rudder, rad (trailing edge left positive).
    pub rudder_rad: f64,
    /// Thrust, N.
    pub thrust_N: f64,
    /// Throttle (fraction of the engine model's range) when the aircraft has an engine model.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub throttle: Option<f64>,
    /// Residuals: u̇ v̇ ẇ (m/s²), ṗ q̇ ṙ (rad/s²), climb rate (m/s).
    pub residuals: [f64; 7],
    /// Largest |residual|.
    pub max_residual: f64,
    /// Validity warnings (docs/validity.md); left out of the JSON when there are none.
    #[serde(skip_serializing_if = "Warnings::is_empty")]
    pub warnings: Warnings,
    /// The trimmed turn as the trim solver returns it.
    #[serde(skip)]
    pub turn: TurnTrim,
}

/// Units string of [`TurnTrimReport`].
const TURN_UNITS: &str =
    "SI; angles rad; turn_rate rad/s; residuals m/s^2 (u,v,w), rad/s^2 (p,q,r), m/s (climb rate)";

impl TurnTrimReport {
    /// The document of a trimmed turn of `aircraft`.
    pub fn new(aircraft: &Aircraft, turn: TurnTrim) -> Result<TurnTrimReport> {
        let max_residual = turn.residuals.iter().fold(0.0f64, |m, r| m.max(r.abs()));
        let s = turn.state();
        let (b, c, v) = (
            aircraft.reference.span,
            aircraft.reference.chord,
            turn.speed,
        );
        let rates_hat = [
            s.p * b / (2.0 * v),
            s.q * c / (2.0 * v),
            s.r * b / (2.0 * v),
        ];
        let warnings = aircraft.condition_warnings(
            "turn trim",
            turn.alpha,
            turn.beta,
            turn.speed,
            turn.altitude,
            rates_hat,
        );
        let report = TurnTrimReport {
            aircraft: aircraft.name.clone(),
            units: TURN_UNITS,
            speed_m_s: turn.speed,
            altitude_m: turn.altitude,
            density_kg_m3: aircraft.density_at(turn.altitude),
            bank_rad: turn.bank,
            turn_rate_rad_s: turn.turn_rate,
            alpha_rad: turn.alpha,
            beta_rad: turn.beta,
            theta_rad: turn.theta,
            elevator_rad: turn.controls[0],
            aileron_rad: turn.controls[1],
            rudder_rad: turn.controls[2],
            thrust_N: turn.thrust,
            throttle: turn.throttle,
            residuals: turn.residuals,
            max_residual,
            warnings,
            turn,
        };
        require_finite(&format!("turn trim of {}", aircraft.name), &report)?;
        Ok(report)
    }

    /// Largest |residual| of the turn trim.
    pub fn max_residual(&self) -> f64 {
        self.max_residual
    }
}

/// Trims `aircraft` in a steady level turn at bank angle `bank_rad` at its reference speed and
/// altitude.
pub fn turn_trim_report(aircraft: &Aircraft, bank_rad: f64) -> Result<TurnTrimReport> {
    let c = &aircraft.condition;
    let turn = trim_turn(aircraft, c.speed, c.altitude, bank_rad)?;
    TurnTrimReport::new(aircraft, turn)
}

/// Trims `aircraft` in a steady level coordinated turn at turn rate `turn_rate_rad_s` (ψ̇,
/// positive right) at its reference speed and altitude, with the bank from Stevens & Lewis's
/// turn coordination constraint ([`trim_coordinated_turn`]).
pub fn coordinated_turn_trim_report(
    aircraft: &Aircraft,
    turn_rate_rad_s: f64,
) -> Result<TurnTrimReport> {
    let c = &aircraft.condition;
    let turn = trim_coordinated_turn(aircraft, c.speed, c.altitude, turn_rate_rad_s)?;
    TurnTrimReport::new(aircraft, turn)
}

/// The options of `dynstab trim`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct TrimRequest {
    /// The aircraft and its condition (`--speed`, `--altitude`, ... apply to it).
    #[serde(flatten)]
    pub aircraft: AircraftInput,
    /// Flight-path angle, degrees (positive climbing); straight flight only.
    pub gamma: f64,
    /// Bank angle of a steady level turn, degrees (solves α, β, θ, δe, δa, δr and T).
    pub bank: Option<f64>,
    /// Turn rate of a steady level coordinated turn, deg/s (the bank from Stevens & Lewis's
    /// turn coordination constraint); excludes `bank`.
    pub turn_rate: Option<f64>,
}

/// The document of `dynstab trim`: straight flight or a level turn.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
#[allow(clippy::large_enum_variant)] // one document per command: boxing would only add a pointer
pub enum TrimDocument {
    /// Steady straight flight.
    Straight(TrimReport),
    /// A steady level turn.
    Turn(TurnTrimReport),
}

/// The trim and the aircraft it was found for.
#[derive(Debug, Clone, PartialEq)]
pub struct TrimOutcome {
    /// The aircraft as flown (its notes say how a geometry was built).
    pub loaded: LoadedAircraft,
    /// The trim document.
    pub document: TrimDocument,
}

impl TrimDocument {
    /// The validity warnings of the trim, straight or turning.
    pub fn warnings(&self) -> &Warnings {
        match self {
            TrimDocument::Straight(t) => &t.warnings,
            TrimDocument::Turn(t) => &t.warnings,
        }
    }
}

impl CommandOutput for TrimOutcome {
    fn json(&self) -> Result<serde_json::Value> {
        super::json_value(&self.document)
    }

    /// The trimmed state in degrees, the controls, thrust and residuals: one table for
    /// straight flight, another for a level turn.
    fn text(&self) -> String {
        match &self.document {
            TrimDocument::Straight(t) => straight_text(t),
            TrimDocument::Turn(t) => turn_text(t),
        }
    }

    fn notes(&self) -> Vec<String> {
        self.loaded.notes.clone()
    }

    fn warnings(&self) -> Vec<String> {
        self.document.warnings().as_slice().to_vec()
    }
}

/// The text of a straight-flight trim (writing to a String cannot fail: the `fmt::Result`s
/// are always Ok).
fn straight_text(t: &TrimReport) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "Trim of {} (steady straight flight)", t.aircraft);
    let _ = writeln!(o, "  airspeed          {:>12.4} m/s", t.speed_m_s);
    let _ = writeln!(
        o,
        "  altitude          {:>12.2} m   (density {:.5} kg/m³)",
        t.altitude_m, t.density_kg_m3
    );
    let _ = writeln!(
        o,
        "  flight-path angle {:>12.4} deg",
        t.flight_path_angle_rad.to_degrees()
    );
    let _ = writeln!(
        o,
        "  angle of attack   {:>12.4} deg",
        t.alpha_rad.to_degrees()
    );
    let _ = writeln!(
        o,
        "  pitch angle       {:>12.4} deg",
        t.theta_rad.to_degrees()
    );
    let _ = writeln!(
        o,
        "  elevator          {:>12.4} deg (trailing edge down positive)",
        t.elevator_rad.to_degrees()
    );
    let _ = writeln!(o, "  thrust            {:>12.2} N", t.thrust_N);
    if let Some(throttle) = t.throttle {
        let _ = writeln!(
            o,
            "  throttle          {throttle:>12.5} (fraction of the engine's range)"
        );
    }
    let _ = writeln!(o, "  CL, CD            {:>12.5}, {:.5}", t.CL, t.CD);
    let _ = writeln!(
        o,
        "  residuals         {:.2e} (largest of u̇ v̇ ẇ [m/s²], ṗ q̇ ṙ [rad/s²]) after {} Newton iterations",
        t.max_residual, t.iterations
    );
    o
}

/// The text of a level-turn trim (writing to a String cannot fail).
fn turn_text(r: &TurnTrimReport) -> String {
    let mut o = String::new();
    let t = &r.turn;
    let _ = writeln!(o, "Steady level turn of {}", r.aircraft);
    let _ = writeln!(
        o,
        "  airspeed, altitude  {:.3} m/s, {:.1} m",
        t.speed, t.altitude
    );
    let _ = writeln!(
        o,
        "  bank, turn rate     {:.3} deg, {:.4} deg/s (radius {:.1} m)",
        t.bank.to_degrees(),
        t.turn_rate.to_degrees(),
        t.speed / t.turn_rate
    );
    let _ = writeln!(
        o,
        "  alpha, beta, theta  {:.4}, {:.4}, {:.4} deg",
        t.alpha.to_degrees(),
        t.beta.to_degrees(),
        t.theta.to_degrees()
    );
    let _ = writeln!(
        o,
        "  elevator, aileron, rudder  {:.4}, {:.4}, {:.4} deg",
        t.controls[0].to_degrees(),
        t.controls[1].to_degrees(),
        t.controls[2].to_degrees()
    );
    let _ = writeln!(o, "  thrust              {:.2} N", t.thrust);
    let _ = writeln!(o, "  largest residual    {:.2e}", r.max_residual());
    o
}

/// Runs `dynstab trim`.
pub fn run(request: &TrimRequest) -> Result<TrimOutcome> {
    let loaded = request.aircraft.load()?;
    let aircraft = &loaded.aircraft;
    let document = match (request.bank, request.turn_rate) {
        (Some(_), Some(_)) => {
            return Err(Error::Request(
                "give either --bank or --turn-rate, not both".into(),
            ));
        }
        (Some(bank), None) => turn_trim_report(aircraft, super::radians("--bank", bank)?)
            .map(TrimDocument::Turn)
            .context_with(|| format!("trimming {} in a turn", aircraft.name))?,
        (None, Some(rate)) => {
            coordinated_turn_trim_report(aircraft, super::radians("--turn-rate", rate)?)
                .map(TrimDocument::Turn)
                .context_with(|| format!("trimming {} in a turn", aircraft.name))?
        }
        (None, None) => trim_report(aircraft, super::radians("--gamma", request.gamma)?)
            .map(TrimDocument::Straight)
            .context_with(|| format!("trimming {}", aircraft.name))?,
    };
    Ok(TrimOutcome { loaded, document })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::G0;

    #[test]
    fn level_trim_balances_weight_with_lift_and_thrust_with_drag() {
        let ac = Aircraft::load_named_or_file("navion").unwrap();
        let r = trim_report(&ac, 0.0).unwrap();
        let s = ac.reference.area;
        let qbar = 0.5 * r.density_kg_m3 * r.speed_m_s * r.speed_m_s;
        // Level flight: L cos α + D sin α... to first order L ≈ W − T sin α; check the exact
        // balance along the flight path normal: L + T sin α = W.
        let lift = r.CL * qbar * s;
        let weight = ac.mass.mass * G0;
        let normal = lift + r.thrust_N * r.alpha_rad.sin();
        assert!(
            (normal - weight).abs() < 1e-6 * weight,
            "{normal} vs {weight}"
        );
        // Along the path: T cos α = D.
        let drag = r.CD * qbar * s;
        assert!((r.thrust_N * r.alpha_rad.cos() - drag).abs() < 1e-6 * weight);
        assert_eq!(r.theta_rad, r.alpha_rad);
        assert!(r.max_residual < 1e-8);
    }

    #[test]
    fn the_turn_rate_is_g_tan_phi_over_v() {
        let ac = Aircraft::load_named_or_file("navion").unwrap();
        let bank = 30f64.to_radians();
        let r = turn_trim_report(&ac, bank).unwrap();
        let expected = G0 * bank.tan() / ac.condition.speed;
        assert!((r.turn.turn_rate - expected).abs() < 1e-12 * expected);
        let json = serde_json::to_value(&r).unwrap();
        assert_eq!(json["bank_rad"], bank);
        assert!(json.get("bank").is_none() && json.get("alpha").is_none());
        assert_eq!(json["aircraft"], ac.name.as_str());
    }

    #[test]
    fn the_text_prints_the_documents_trim_and_json_is_the_document() {
        let request: TrimRequest =
            crate::commands::parse_request(r#"{"aircraft": "navion", "gamma": 3}"#).unwrap();
        let outcome = run(&request).unwrap();
        let text = outcome.text();
        let json = outcome.json().unwrap();
        assert!(text.starts_with("Trim of "), "{text}");
        let speed = json["speed_m_s"].as_f64().unwrap();
        let line = format!("  airspeed          {speed:>12.4} m/s\n");
        assert!(text.contains(&line), "{line} not in {text}");
        let gamma = json["flight_path_angle_rad"].as_f64().unwrap().to_degrees();
        assert!((gamma - 3.0).abs() < 1e-12);
        assert!(text.contains(&format!("flight-path angle {gamma:>12.4} deg")));
        assert!(json.get("bank_rad").is_none());
        assert_eq!(outcome.notes(), outcome.loaded.notes);

        let request: TrimRequest =
            crate::commands::parse_request(r#"{"aircraft": "navion", "bank": 30}"#).unwrap();
        let outcome = run(&request).unwrap();
        let (text, json) = (outcome.text(), outcome.json().unwrap());
        assert!(text.starts_with("Steady level turn of "), "{text}");
        let bank = json["bank_rad"].as_f64().unwrap().to_degrees();
        assert!((bank - 30.0).abs() < 1e-9, "{bank}");
        let rate = json["turn_rate_rad_s"].as_f64().unwrap().to_degrees();
        assert!(
            text.contains(&format!(
                "bank, turn rate     {bank:.3} deg, {rate:.4} deg/s"
            )),
            "{text}"
        );
        assert_eq!(text.lines().count(), 7);
    }
}
