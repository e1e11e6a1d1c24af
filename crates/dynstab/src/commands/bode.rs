//! `dynstab bode`: one channel's transfer function (poles, zeros, gain) and frequency response.

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use super::input::{AircraftInput, LoadedAircraft};
use super::{CommandOutput, LimitsRequest};
use crate::aircraft::Aircraft;
use crate::dynamics::ensemble::sample_derivative_sets;
use crate::error::{Result, ResultExt};
use crate::limits::Estimate;
use crate::linear::frequency_bands::{FrequencyBand, frequency_band};
use crate::linear::transfer::log_space;
use crate::linear::{
    BodePoint, ResponseKind, Siso, TimeResponse, TransferFunction, linearize, time_response,
};
use crate::trim::TrimTarget;

/// Which channel and which frequencies.
#[derive(Debug, Clone, PartialEq)]
pub struct BodeOptions {
    /// Input name (see [`crate::linear::INPUTS`]).
    pub input: String,
    /// Output name (see [`crate::linear::OUTPUTS`]).
    pub output: String,
    /// Number of log-spaced frequencies.
    pub points: usize,
    /// Lowest angular frequency, rad/s (`None`: a decade below the slowest pole or zero).
    pub omega_min_rad_s: Option<f64>,
    /// Highest angular frequency, rad/s (`None`: a decade above the fastest).
    pub omega_max_rad_s: Option<f64>,
}

/// The transfer-function document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodeReport {
    /// Aircraft name.
    pub aircraft: String,
    /// The channel's state space (A, b, c, d) about the level trim.
    pub state_space: Siso,
    /// The factored transfer function.
    pub transfer_function: TransferFunction,
    /// Frequency response at the requested frequencies.
    pub response: Vec<BodePoint>,
    /// Largest |G| over the response, dB, and where, rad/s (`None` for an empty response).
    pub peak: Option<BodePeak>,
    /// Units of the document.
    pub units: &'static str,
    /// The vortex kernel of the lattice, for an aircraft built from a geometry (left out of the
    /// JSON otherwise; docs/vlm.md, "Vortex core").
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vortex_core: Option<String>,
    /// The percentile band of the response over samples of the derivatives' uncertainty
    /// (`--samples`; left out of the JSON otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub band: Option<FrequencyBand>,
}

/// The largest magnitude of a frequency response.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BodePeak {
    /// Angular frequency of the peak, rad/s.
    pub omega_rad_s: f64,
    /// Peak magnitude, dB.
    pub magnitude_db: f64,
}

/// Trims `aircraft` level, linearizes, and computes the transfer function and frequency
/// response of one channel.
pub fn bode_report(aircraft: &Aircraft, options: &BodeOptions) -> Result<BodeReport> {
    let lin = linearize(aircraft, &TrimTarget::level(aircraft))?;
    let siso = lin.channel(&options.input, &options.output)?;
    let tf = TransferFunction::from_siso(&siso)?;
    let (lo, hi) = tf.default_range();
    let omegas = log_space(
        options.omega_min_rad_s.unwrap_or(lo),
        options.omega_max_rad_s.unwrap_or(hi),
        options.points,
    )?;
    let response = tf.bode(&omegas)?;
    let peak = response
        .iter()
        .max_by(|a, b| a.magnitude.total_cmp(&b.magnitude))
        .map(|b| BodePeak {
            omega_rad_s: b.omega_rad_s,
            magnitude_db: b.magnitude_db,
        });
    Ok(BodeReport {
        aircraft: aircraft.name.clone(),
        state_space: siso,
        transfer_function: tf,
        response,
        peak,
        units: "SI, rad; omega rad/s; magnitude output units per input unit; phase deg",
        vortex_core: None,
        band: None,
    })
}

impl BodeReport {
    /// Unit step and unit impulse responses of the channel over `t_end_s` seconds, on 3000
    /// equal steps.
    pub fn step_and_impulse(&self, t_end_s: f64) -> Result<(TimeResponse, TimeResponse)> {
        let dt = t_end_s / 3000.0;
        let step = time_response(&self.state_space, ResponseKind::Step, t_end_s, dt)?;
        let impulse = time_response(&self.state_space, ResponseKind::Impulse, t_end_s, dt)?;
        Ok((step, impulse))
    }
}

/// The options of `dynstab bode`. (The file outputs — plot, matrices, step and impulse
/// responses — are written by the caller from the document: [`BodeReport::step_and_impulse`],
/// [`BodeOutcome::figure`].)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct BodeRequest {
    /// The aircraft and its condition.
    #[serde(flatten)]
    pub aircraft: AircraftInput,
    /// Input: elevator, aileron, rudder (rad), throttle (N), crosswind, gust (m/s).
    pub from: String,
    /// Output: u, w (m/s), alpha, theta, beta, phi, psi (rad), q, p, r (rad/s), n_z (g), v (m/s).
    pub to: String,
    /// Number of log-spaced frequencies.
    pub points: usize,
    /// Lowest angular frequency, rad/s (default: a decade below the slowest pole or zero).
    pub w_min: Option<f64>,
    /// Highest angular frequency, rad/s (default: a decade above the fastest).
    pub w_max: Option<f64>,
    /// Draw this many derivative sets from the aircraft's `[aero.uncertainty]` and add the
    /// 5/50/95 % band of the response over them (`None`: no band). Between
    /// `dynamics::ensemble::MIN_SAMPLES` and `dynamics::ensemble::MAX_SAMPLES`.
    pub samples: Option<usize>,
    /// Seed of the draws (default 0): the same seed gives the same band, on any number of
    /// threads.
    pub seed: u64,
    /// Caps on the run.
    #[serde(flatten)]
    pub limits: LimitsRequest,
}

impl Default for BodeRequest {
    fn default() -> Self {
        BodeRequest {
            aircraft: AircraftInput::default(),
            from: String::new(),
            to: String::new(),
            points: 200,
            w_min: None,
            w_max: None,
            samples: None,
            seed: 0,
            limits: LimitsRequest::default(),
        }
    }
}

/// The Bode document and the aircraft it is of.
#[derive(Debug, Clone, PartialEq)]
pub struct BodeOutcome {
    /// The aircraft as flown.
    pub loaded: LoadedAircraft,
    /// The document.
    pub document: BodeReport,
}

impl BodeOutcome {
    /// The Bode plot (magnitude and phase against ω), with the band shaded behind when the
    /// document has one.
    pub fn figure(&self) -> crate::report::figure::Figure {
        let tf = &self.document.transfer_function;
        crate::report::figures::bode_with_band(
            &self.document.aircraft,
            &tf.input,
            &tf.output,
            &self.document.response,
            self.document.band.as_ref(),
        )
    }
}

impl CommandOutput for BodeOutcome {
    fn json(&self) -> Result<serde_json::Value> {
        super::json_value(&self.document)
    }

    /// The summary: channel, poles, zeros, gain, DC gain and the response's peak (the default
    /// output; `--csv` prints the response instead, [`crate::io::csv_out::bode_csv`]).
    fn text(&self) -> String {
        bode_text(&self.document)
    }

    fn notes(&self) -> Vec<String> {
        self.loaded.notes.clone()
    }
}

/// The summary of a Bode document (writing to a String cannot fail: the `fmt::Result`s are
/// always Ok).
fn bode_text(r: &BodeReport) -> String {
    let roots = |v: &[[f64; 2]]| -> String {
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
    let mut o = String::new();
    let tf = &r.transfer_function;
    let _ = writeln!(
        o,
        "{}: {} → {} (SI units, rad)",
        r.aircraft, tf.input, tf.output
    );
    let _ = writeln!(o, "poles:  {}", roots(&tf.poles));
    let _ = writeln!(o, "zeros:  {}", roots(&tf.zeros));
    let _ = writeln!(o, "gain K: {:.6e}  (G = K Π(s − z)/Π(s − p))", tf.gain);
    let _ = match tf.dc_gain {
        Some(g) => writeln!(o, "DC gain: {g:.6e}"),
        None => writeln!(o, "DC gain: none (pole at s = 0)"),
    };
    if let Some(p) = &r.peak {
        let _ = writeln!(
            o,
            "peak |G| = {:.2} dB at ω = {:.4} rad/s",
            p.magnitude_db, p.omega_rad_s
        );
    }
    if let Some(b) = &r.band {
        band_text(&mut o, r, b);
    }
    o
}

/// The band's lines of the summary: what it is, and the band of |G| at the nominal's peak.
fn band_text(o: &mut String, r: &BodeReport, b: &FrequencyBand) {
    let [lo, mid, hi] = b.percentiles;
    let _ = writeln!(
        o,
        "band: {lo}/{mid}/{hi} % percentiles of {} of {} samples of the derivatives' \
         uncertainty (seed {}; {} failed, {} unstable where the nominal is stable)",
        b.used, b.samples, b.seed, b.failed, b.unstable
    );
    let at_peak = r.peak.and_then(|p| {
        b.omega_rad_s
            .iter()
            .position(|&w| w == p.omega_rad_s)
            .map(|i| (p.omega_rad_s, i))
    });
    if let Some((w, i)) = at_peak {
        let _ = writeln!(
            o,
            "  |G| at ω = {w:.4} rad/s: {:.2} / {:.2} / {:.2} dB; phase {:.1} / {:.1} / {:.1} deg",
            b.magnitude_db[0][i],
            b.magnitude_db[1][i],
            b.magnitude_db[2][i],
            b.phase_deg[0][i],
            b.phase_deg[1][i],
            b.phase_deg[2][i],
        );
    }
}

/// Estimated processor time of one member of a band: a trim, a linearization and the
/// transfer function's eigenvalues, s (`bode navion --samples 1000` in 0.3 s of one core).
const CPU_SECONDS_PER_BAND_MEMBER: f64 = 3.0e-4;

/// What a band of `samples` members at `points` frequencies needs: each member's
/// linearization and response, and its magnitudes and phases kept until the percentiles.
fn band_estimate(samples: usize, points: usize) -> Estimate {
    let one = Estimate::bode(points);
    let n = samples as u128;
    Estimate {
        what: format!("a band of {samples} frequency responses at {points} frequencies"),
        memory_bytes: one.memory_bytes.saturating_add(n.saturating_mul(
            points as u128 * 16 + std::mem::size_of::<crate::aero::LinearDerivatives>() as u128,
        )),
        cpu_seconds: (one.cpu_seconds + CPU_SECONDS_PER_BAND_MEMBER) * samples as f64,
    }
}

/// Runs `dynstab bode`.
pub fn run(request: &BodeRequest) -> Result<BodeOutcome> {
    request.limits.check(&Estimate::bode(request.points))?;
    if let Some(n) = request.samples {
        request.limits.check(&band_estimate(n, request.points))?;
    }
    let loaded = request.aircraft.load_within(&request.limits)?;
    run_loaded(request, loaded)
}

/// [`run`] on an aircraft already loaded (its `aircraft` field is not read): for a caller
/// that changed the aircraft, e.g. set its uncertainty in code.
pub fn run_loaded(request: &BodeRequest, loaded: LoadedAircraft) -> Result<BodeOutcome> {
    // Refused before the nominal run: a band that cannot be drawn is a request error.
    let members = match request.samples {
        Some(n) => Some(sample_derivative_sets(&loaded.aircraft, n, request.seed)?),
        None => None,
    };
    let options = BodeOptions {
        input: request.from.clone(),
        output: request.to.clone(),
        points: request.points,
        omega_min_rad_s: request.w_min,
        omega_max_rad_s: request.w_max,
    };
    let mut document = bode_report(&loaded.aircraft, &options)
        .context_with(|| format!("linearizing '{}'", loaded.aircraft.name))?;
    document.vortex_core = loaded.vortex_core().map(|c| c.describe());
    if let Some(members) = &members {
        let ac = &loaded.aircraft;
        let band = frequency_band(
            ac,
            &TrimTarget::level(ac),
            &options.input,
            &options.output,
            &document.response,
            members,
            request.seed,
        )
        .context_with(|| format!("the band of '{}' over its uncertainty", ac.name))?;
        document.band = Some(band);
    }
    Ok(BodeOutcome { loaded, document })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn options(input: &str, output: &str) -> BodeOptions {
        BodeOptions {
            input: input.into(),
            output: output.into(),
            points: 50,
            omega_min_rad_s: None,
            omega_max_rad_s: None,
        }
    }

    #[test]
    fn the_response_is_the_transfer_function_evaluated_on_the_imaginary_axis() {
        let ac = Aircraft::load_named_or_file("navion").unwrap();
        let r = bode_report(&ac, &options("elevator", "q")).unwrap();
        assert_eq!(r.response.len(), 50);
        // Independent evaluation: c (jωI − A)⁻¹ b + d from the state space itself.
        let s = &r.state_space;
        let n = s.a.nrows();
        for p in r.response.iter().step_by(7) {
            let jw = nalgebra::Complex::new(0.0, p.omega_rad_s);
            let m = nalgebra::DMatrix::<nalgebra::Complex<f64>>::identity(n, n) * jw
                - s.a.map(|x| nalgebra::Complex::new(x, 0.0));
            let b = nalgebra::DVector::from_iterator(
                n,
                s.b.iter().map(|&x| nalgebra::Complex::new(x, 0.0)),
            );
            let x = m.lu().solve(&b).unwrap();
            let g: nalgebra::Complex<f64> =
                s.c.iter()
                    .zip(x.iter())
                    .map(|(c, xi)| xi * *c)
                    .sum::<nalgebra::Complex<f64>>()
                    + s.d;
            assert!(
                (g.norm() - p.magnitude).abs() < 1e-8 * g.norm(),
                "ω = {}",
                p.omega_rad_s
            );
        }
        let peak = r.peak.unwrap();
        assert!(
            r.response
                .iter()
                .all(|p| p.magnitude_db <= peak.magnitude_db)
        );
    }

    #[test]
    fn step_and_impulse_share_the_grid_and_the_step_settles_at_the_dc_gain() {
        let ac = Aircraft::load_named_or_file("navion").unwrap();
        let r = bode_report(&ac, &options("elevator", "alpha")).unwrap();
        let (step, impulse) = r.step_and_impulse(600.0).unwrap();
        assert_eq!(step.t, impulse.t);
        // α per unit elevator settles at G(0) once the phugoid (τ ≈ 1/ζωn ≈ 60 s) has decayed.
        let dc = r.transfer_function.dc_gain.unwrap();
        let last = *step.y.last().unwrap();
        assert!((last - dc).abs() < 0.01 * dc.abs(), "{last} vs {dc}");
    }

    #[test]
    fn the_summary_lists_the_documents_poles_zeros_and_gains() {
        let request: BodeRequest = crate::commands::parse_request(
            r#"{"aircraft": "navion", "from": "elevator", "to": "q", "points": 20}"#,
        )
        .unwrap();
        let outcome = run(&request).unwrap();
        let (text, json) = (outcome.text(), outcome.json().unwrap());
        let lines: Vec<&str> = text.lines().collect();
        assert!(
            lines[0].ends_with(": elevator → q (SI units, rad)"),
            "{text}"
        );
        let tf = &json["transfer_function"];
        let poles = tf["poles"].as_array().unwrap();
        assert_eq!(lines[1].matches(", ").count() + 1, poles.len(), "{text}");
        let p0 = poles[0][0].as_f64().unwrap();
        assert!(lines[1].contains(&format!("{p0:.5}")), "{text}");
        let gain = tf["gain"].as_f64().unwrap();
        assert_eq!(
            lines[3],
            format!("gain K: {gain:.6e}  (G = K Π(s − z)/Π(s − p))")
        );
        let peak = json["peak"]["magnitude_db"].as_f64().unwrap();
        assert!(
            lines[5].starts_with(&format!("peak |G| = {peak:.2} dB")),
            "{text}"
        );
        assert_eq!(json["response"].as_array().unwrap().len(), 20);
        assert!(outcome.warnings().is_empty());
    }
}
