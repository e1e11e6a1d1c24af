//! Figure builders of the commands: s-plane (`modes --plot`), Bode (`bode --plot`), Dutch roll
//! (`dutch-roll --plot`) and parameter sweep (`sweep --plot`). Each returns a [`Figure`]; the
//! time history of one simulation is [`super::time_history::figure`]. Angles in degrees for
//! people.

use std::f64::consts::{FRAC_PI_2, PI};

use super::figure::{Annotation, Figure, Panel, Series, SeriesStyle, short_number};
use super::time_history;
use crate::dynamics::classify::ResponseClass;
use crate::dynamics::ensemble::TrajectoryBand;
use crate::estimate::AngleUnit;
use crate::estimate::forced::{Axis, ForcedFit, ForcedRecord, motion_angle};
use crate::linear::dutch_roll::DutchRollResponse;
use crate::linear::frequency_bands::FrequencyBand;
use crate::linear::{BodePoint, Mode};
use crate::sweep::SweepRun;

/// Damping ratios of the constant-ζ rays of the s-plane.
const ZETA_RAYS: [f64; 6] = [0.1, 0.2, 0.35, 0.5, 0.7, 0.9];

/// Points of each constant-ωn half circle.
const ARC_POINTS: usize = 60;

/// Largest |λ| of the modes, at least 1e-3 (so a figure of zero roots still has a scale).
fn largest_modulus(modes: &[Mode]) -> f64 {
    modes
        .iter()
        .flat_map(|m| m.eigenvalues.iter())
        .map(|e| e[0].hypot(e[1]))
        .fold(0.0f64, f64::max)
        .max(1e-3)
}

/// Modes whose largest |λ| is below this fraction of the fastest root are "slow": they pile up
/// at the origin of the full s-plane and get a zoomed second panel.
const SLOW_FRACTION: f64 = 0.12;

/// One s-plane panel of radius `radius`: constant-ζ rays and constant-ωn arcs with their
/// values written on them, and one marker series per mode (its roots inside the radius; every
/// mode keeps its series, so a mode has the same colour in every panel).
fn s_plane_panel(title: String, modes: &[Mode], radius: f64) -> Panel {
    let mut panel = Panel::new(title, "real part σ (1/s)", "imaginary part ω (rad/s)");
    for zeta in ZETA_RAYS {
        // A root of damping ζ lies at angle acos ζ from the negative real axis.
        let (x, y) = (-radius * zeta, radius * f64::acos(zeta).sin());
        panel = panel.with(
            Series::line("", vec![0.0, x, 0.0, x], vec![0.0, y, 0.0, -y])
                .with_style(SeriesStyle::Guide),
        );
        panel
            .annotations
            .push(Annotation::new(0.93 * x, 0.93 * y, format!("ζ={zeta}")));
    }
    for k in 1..=4 {
        let w = radius * k as f64 / 4.0;
        let (xs, ys): (Vec<f64>, Vec<f64>) = (0..=ARC_POINTS)
            .map(|i| {
                let a = FRAC_PI_2 + PI * i as f64 / ARC_POINTS as f64;
                (w * a.cos(), w * a.sin())
            })
            .unzip();
        panel = panel.with(Series::line("", xs, ys).with_style(SeriesStyle::Guide));
        // On the arc just below the negative real axis, clear of the ζ rays' labels.
        let a = PI + 0.08;
        panel.annotations.push(Annotation::new(
            w * a.cos(),
            w * a.sin(),
            format!("ωn={}", short_number(w, 2)),
        ));
    }
    for m in modes {
        let inside: Vec<&[f64; 2]> = m
            .eigenvalues
            .iter()
            .filter(|e| e[0].hypot(e[1]) <= radius)
            .collect();
        let xs = inside.iter().map(|e| e[0]).collect();
        let ys = inside.iter().map(|e| e[1]).collect();
        panel = panel.with(Series::line(m.name.as_str(), xs, ys).with_style(SeriesStyle::Markers));
    }
    // Room on the right (where a legend may sit) so it does not hide roots near the origin.
    let right = modes
        .iter()
        .flat_map(|m| m.eigenvalues.iter())
        .filter(|e| e[0].hypot(e[1]) <= radius)
        .map(|e| e[0] * 1.2)
        .fold(0.0, f64::max);
    panel.x_range = Some((-radius, (0.6 * radius).max(right + 0.45 * radius)));
    panel.y_range = Some((-radius, radius));
    panel
}

/// Eigenvalues of `modes` on the s-plane with constant-ζ rays and constant-ωn arcs (labelled),
/// one × series per mode; when some modes are much slower than the fastest (phugoid, spiral),
/// a second panel zooms on the origin.
pub fn s_plane(aircraft: &str, modes: &[Mode]) -> Figure {
    let largest = largest_modulus(modes);
    let mut panels = vec![s_plane_panel(
        format!("{aircraft}: eigenvalues"),
        modes,
        largest * 1.15,
    )];
    let slow = modes
        .iter()
        .map(|m| {
            m.eigenvalues
                .iter()
                .map(|e| e[0].hypot(e[1]))
                .fold(0.0, f64::max)
        })
        .filter(|&r| r < SLOW_FRACTION * largest)
        .fold(0.0f64, f64::max);
    if slow > 0.0 {
        panels.push(s_plane_panel(
            "slow modes near the origin (zoom)".to_string(),
            modes,
            slow * 1.3,
        ));
    }
    let columns = panels.len();
    let mut fig = Figure::new(format!("{aircraft}: s-plane"), panels, columns);
    fig.panel_size = (600, 520);
    fig
}

/// How the Bode phase is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PhaseDisplay {
    /// Wrapped into (−180°, 180°] (the default: a phase that winds through many turns stays
    /// readable).
    #[default]
    Wrapped,
    /// Continuous from the first point, as computed.
    Unwrapped,
}

/// `phase_deg` wrapped into (−180°, 180°].
pub fn wrap_phase_deg(phase_deg: f64) -> f64 {
    let wrapped = phase_deg - 360.0 * (phase_deg / 360.0).round();
    if wrapped <= -180.0 {
        wrapped + 360.0
    } else {
        wrapped
    }
}

/// Unit of a linear-model input (`crate::linear::INPUTS`), for axis labels.
pub fn input_unit(input: &str) -> &'static str {
    match input {
        "throttle" => "N",
        "crosswind" | "gust" => "m/s",
        _ => "rad",
    }
}

/// Unit of a linear-model output (`crate::linear::OUTPUTS`), for axis labels.
pub fn output_unit(output: &str) -> &'static str {
    match output {
        "u" | "w" | "v" => "m/s",
        "q" | "p" | "r" => "rad/s",
        "n_z" => "g",
        _ => "rad",
    }
}

/// Magnitude (dB) and phase (deg, wrapped) against log ω of the channel `input` → `output`.
pub fn bode(aircraft: &str, input: &str, output: &str, response: &[BodePoint]) -> Figure {
    bode_with(aircraft, input, output, response, PhaseDisplay::Wrapped)
}

/// [`bode`] with the phase wrapped or unwrapped. The magnitude is 20 log10 |G| with |G| in
/// output units per input unit (stated on the axis).
pub fn bode_with(
    aircraft: &str,
    input: &str,
    output: &str,
    response: &[BodePoint],
    phase_display: PhaseDisplay,
) -> Figure {
    let w: Vec<f64> = response.iter().map(|b| b.omega_rad_s).collect();
    let units = format!("{}/{}", output_unit(output), input_unit(input));
    let mut magnitude = Panel::new(
        format!("{input} → {output}: magnitude"),
        "ω (rad/s)",
        format!("|G| (dB re 1 {units})"),
    )
    .with(Series::line(
        "",
        w.clone(),
        response.iter().map(|b| b.magnitude_db).collect(),
    ));
    magnitude.log_x = true;
    // Wrapped, the curve is broken (a NaN point between) where it jumps by a turn, so no
    // vertical line is drawn across the panel.
    let (mut phase_w, mut phases) = (Vec::new(), Vec::new());
    for b in response {
        let p = match phase_display {
            PhaseDisplay::Wrapped => wrap_phase_deg(b.phase_deg),
            PhaseDisplay::Unwrapped => b.phase_deg,
        };
        if phases.last().is_some_and(|&q: &f64| (p - q).abs() > 180.0) {
            phase_w.push(b.omega_rad_s);
            phases.push(f64::NAN);
        }
        phase_w.push(b.omega_rad_s);
        phases.push(p);
    }
    let (title, label) = match phase_display {
        PhaseDisplay::Wrapped => (
            format!("{input} → {output}: phase"),
            "phase (deg, in (−180, 180])",
        ),
        PhaseDisplay::Unwrapped => (
            format!("{input} → {output}: phase (unwrapped)"),
            "phase (deg)",
        ),
    };
    let mut phase = Panel::new(title, "ω (rad/s)", label).with(Series::line("", phase_w, phases));
    phase.log_x = true;
    if phase_display == PhaseDisplay::Wrapped {
        phase.y_range = Some((-190.0, 190.0));
    }
    Figure::new(format!("{aircraft}: Bode"), vec![magnitude, phase], 1)
}

/// What a band is, for a legend or a title: "5–95 % of 500 samples", with the members left
/// out of it named ("5–95 % of 498 samples, 2 failed").
pub fn band_caption(percentiles: [f64; 3], used: usize, left_out: &[(usize, &str)]) -> String {
    let mut text = format!(
        "{}–{} % of {used} samples",
        short_number(percentiles[0], 3),
        short_number(percentiles[2], 3)
    );
    for (count, what) in left_out.iter().filter(|(c, _)| *c > 0) {
        text.push_str(&format!(", {count} {what}"));
    }
    text
}

/// The caption of a frequency band ([`band_caption`]).
fn frequency_band_caption(band: &FrequencyBand) -> String {
    band_caption(
        band.percentiles,
        band.used,
        &[(band.failed, "failed"), (band.unstable, "unstable")],
    )
}

/// [`bode`] with a percentile band ([`FrequencyBand`], `bode --samples`) shaded behind the
/// nominal magnitude and phase, captioned in the legend and the title. The band's phase is
/// moved by the nominal's own wrapping at each frequency, so it stays around the drawn line,
/// and is broken where that line is.
pub fn bode_with_band(
    aircraft: &str,
    input: &str,
    output: &str,
    response: &[BodePoint],
    band: Option<&FrequencyBand>,
) -> Figure {
    let mut fig = bode(aircraft, input, output, response);
    let Some(band) = band else {
        return fig;
    };
    let caption = frequency_band_caption(band);
    fig.title = format!("{aircraft}: Bode (shaded: {caption})");
    let w = &band.omega_rad_s;
    if let Some(magnitude) = fig.panels.first_mut() {
        magnitude.series.insert(
            0,
            Series::band(
                caption.clone(),
                w,
                &band.magnitude_db[0],
                &band.magnitude_db[2],
            ),
        );
    }
    // The nominal's wrapping offset at each frequency; a new offset starts a new run.
    let (mut x, mut lo, mut hi) = (Vec::new(), Vec::new(), Vec::new());
    let mut previous: Option<f64> = None;
    for (i, b) in response.iter().enumerate().take(w.len()) {
        let offset = wrap_phase_deg(b.phase_deg) - b.phase_deg;
        if previous.is_some_and(|p| (p - offset).abs() > 1.0) {
            x.push(f64::NAN);
            lo.push(f64::NAN);
            hi.push(f64::NAN);
        }
        previous = Some(offset);
        x.push(w[i]);
        lo.push((band.phase_deg[0][i] + offset).clamp(-190.0, 190.0));
        hi.push((band.phase_deg[2][i] + offset).clamp(-190.0, 190.0));
    }
    if let Some(phase) = fig.panels.get_mut(1) {
        phase.series.insert(0, Series::band(caption, &x, &lo, &hi));
    }
    fig
}

/// How a time-history series (`time_history::figure`'s legend names) is read from a
/// [`TrajectoryBand`]: its channel and the factor from SI to the plot's unit.
fn plotted_channel(label: &str) -> Option<(&'static str, f64)> {
    let deg = 180.0 / PI;
    Some(match label {
        "alpha" => ("alpha", deg),
        "beta" => ("beta", deg),
        "u" => ("u", 1.0),
        "v" => ("v", 1.0),
        "w" => ("w", 1.0),
        "p" => ("p", deg),
        "q" => ("q", deg),
        "r" => ("r", deg),
        "phi" => ("phi", deg),
        "theta" => ("theta", deg),
        "psi" => ("psi", deg),
        "elevator" => ("elevator", deg),
        "thrust" => ("thrust", 1.0),
        "altitude" => ("altitude", 1.0),
        _ => return None,
    })
}

/// Shades a [`TrajectoryBand`] (`simulate --samples`) behind each curve of a simulation's
/// time-history figure ([`time_history::figure`]) that has a band, in the curve's colour; the
/// first band of a panel carries the caption in its legend, the title says it too.
pub fn add_trajectory_band(fig: &mut Figure, band: &TrajectoryBand) {
    let caption = band_caption(
        band.percentiles,
        band.used,
        &[
            (band.failed, "failed"),
            (band.stopped, "ended early"),
            (band.departed, "departed"),
        ],
    );
    fig.title = format!("{} (shaded: {caption})", fig.title);
    for panel in &mut fig.panels {
        let mut series = Vec::with_capacity(2 * panel.series.len());
        let mut labelled = false;
        for s in panel.series.drain(..) {
            let channel = plotted_channel(&s.label)
                .and_then(|(name, scale)| band.channel(name).map(|c| (c, scale)));
            if let Some((c, scale)) = channel {
                let scaled = |v: &[f64]| v.iter().map(|x| x * scale).collect::<Vec<_>>();
                let label = if labelled {
                    String::new()
                } else {
                    caption.clone()
                };
                labelled = true;
                series.push(Series::band(
                    label,
                    &band.t_s,
                    &scaled(&c.values[0]),
                    &scaled(&c.values[2]),
                ));
            }
            series.push(s);
        }
        panel.series = series;
    }
}

/// Sideslip (β, β_air, β_g) and yaw rate of a 2-DOF Dutch-roll response, degrees.
pub fn dutch_roll(aircraft: &str, r: &DutchRollResponse) -> Figure {
    let deg = |v: &[f64]| v.iter().map(|x| x.to_degrees()).collect::<Vec<_>>();
    let beta = Panel::new("sideslip", "t (s)", "angle (deg)")
        .with(Series::line("β (inertial)", r.t.clone(), deg(&r.beta)))
        .with(Series::line(
            "β_air = β − β_g",
            r.t.clone(),
            deg(&r.beta_air),
        ))
        .with(Series::line(
            "β_g = atan(v_g/U)",
            r.t.clone(),
            deg(&r.beta_g),
        ));
    let yaw = Panel::new("yaw rate", "t (s)", "r (deg/s)").with(Series::line(
        "r",
        r.t.clone(),
        deg(&r.yaw_rate),
    ));
    Figure::new(format!("{aircraft}: 2-DOF Dutch roll"), vec![beta, yaw], 1)
}

/// Overlaid responses of a sweep of `parameter`: one panel per state that moves, one curve
/// per run labelled `parameter=value` (values rounded to 4 significant figures, values within
/// 1e-9 of the sweep's range of zero shown as 0). A run that departed is drawn up to its
/// departure and marked with a ×; a run that blew up without a history is named in the legend.
pub fn sweep(aircraft: &str, parameter: &str, runs: &[SweepRun]) -> Figure {
    let scale = runs.iter().map(|r| r.value.abs()).fold(0.0f64, f64::max);
    let labelled: Vec<time_history::SweepCurve<'_>> = runs
        .iter()
        .map(|r| {
            let value = if r.value.abs() <= 1e-9 * scale {
                0.0
            } else {
                r.value
            };
            let diverged = r
                .classification
                .as_ref()
                .is_some_and(|c| c.class == ResponseClass::Diverging);
            let label = format!("{parameter}={}", short_number(value, 4));
            let label = match (diverged, r.trajectory.is_some()) {
                (true, true) => format!("{label} (diverged)"),
                (true, false) => format!("{label} (diverged, no history)"),
                (false, false) => format!("{label} (failed)"),
                (false, true) => label,
            };
            time_history::SweepCurve {
                label,
                trajectory: r.trajectory.as_ref(),
                diverged,
            }
        })
        .collect();
    time_history::sweep_figure(&format!("{aircraft}: sweep of {parameter}"), &labelled)
}

/// Hysteresis loops: each coefficient against the angle, the earlier cycles faint, the fitted
/// cycles solid, and the fitted linear model's ellipse over one cycle.
pub fn hysteresis_loops(record: &ForcedRecord<'_>, fit: &ForcedFit) -> Figure {
    let angle_scale = match fit.units.angle {
        AngleUnit::Deg => 180.0 / PI,
        AngleUnit::Rad => 1.0,
    };
    let angle: Vec<f64> = motion_angle(record)
        .iter()
        .map(|a| a * angle_scale)
        .collect();
    let t = record.t;
    let i0 = t.partition_point(|&x| x < fit.window.0);
    let i1 = t.partition_point(|&x| x < fit.window.1);
    // At most ~3000 points per series keeps a million-sample record's SVG small.
    let pick = |a: usize, b: usize, s: &[f64]| -> Vec<f64> {
        let stride = ((b - a) / 3000).max(1);
        (a..b).step_by(stride).map(|i| s[i]).collect()
    };
    let amp = fit.amplitude_deg.to_radians() * angle_scale;
    let mut panels = Vec::new();
    for (name, col) in &record.coefficients {
        let Some(c) = fit.coefficients.get(name) else {
            continue;
        };
        let mut panel = Panel::new(
            format!("{name}: {} / {}", c.in_phase_name, c.out_of_phase_name),
            format!(
                "{} ({})",
                record_angle_label(fit.axis),
                fit.units.angle.symbol()
            ),
            name.clone(),
        );
        if i0 > 0 {
            panel = panel.with(
                Series::line("earlier cycles", pick(0, i0, &angle), pick(0, i0, col))
                    .with_style(SeriesStyle::Faint),
            );
        }
        panel = panel.with(Series::line(
            format!("fitted cycles ({})", fit.cycles_used),
            pick(i0, i1, &angle),
            pick(i0, i1, col),
        ));
        let (mut ex, mut ey) = (Vec::new(), Vec::new());
        for k in 0..=200 {
            let psi = 2.0 * PI * k as f64 / 200.0;
            let a = amp * psi.sin();
            let r = amp * fit.rate_factor * psi.cos();
            ex.push(a);
            ey.push(c.c0 + c.in_phase * a + c.out_of_phase * r);
        }
        panel = panel.with(Series::line("linear fit", ex, ey));
        panels.push(panel);
    }
    let columns = if panels.len() > 1 { 2 } else { 1 };
    Figure::new(
        format!(
            "forced {} oscillation, {:.4} Hz, {:.3} deg",
            fit.axis.name(),
            fit.frequency_hz,
            fit.amplitude_deg
        ),
        panels,
        columns,
    )
}

/// Per-cycle convergence of a forced-oscillation fit: for each coefficient, the in-phase and
/// out-of-phase derivatives estimated from each complete cycle alone (Fourier), against the
/// cycle number, with the fitted values as horizontal lines.
pub fn per_cycle_convergence(fit: &ForcedFit) -> Figure {
    let mut panels = Vec::new();
    for (name, c) in &fit.coefficients {
        if c.per_cycle.is_empty() {
            continue;
        }
        let n: Vec<f64> = c.per_cycle.iter().map(|p| p.cycle as f64).collect();
        let ends = vec![n[0], n[n.len() - 1]];
        for (label, values, fitted, unit) in [
            (
                &c.in_phase_name,
                c.per_cycle.iter().map(|p| p.in_phase).collect::<Vec<_>>(),
                c.in_phase,
                &fit.units.in_phase,
            ),
            (
                &c.out_of_phase_name,
                c.per_cycle.iter().map(|p| p.out_of_phase).collect(),
                c.out_of_phase,
                &fit.units.out_of_phase,
            ),
        ] {
            panels.push(
                Panel::new(format!("{name}: {label}"), "cycle", unit.clone())
                    .with(Series::line("per cycle", n.clone(), values))
                    // The fitted value as a solid line in its own colour (a faint grey one
                    // was invisible against the grid).
                    .with(Series::line("fitted", ends.clone(), vec![fitted; 2])),
            );
        }
    }
    if panels.is_empty() {
        panels.push(Panel::new("no complete cycle", "cycle", ""));
    }
    let mut fig = Figure::new(
        format!(
            "forced {} oscillation: per-cycle estimates",
            fit.axis.name()
        ),
        panels,
        2,
    );
    fig.panel_size = (520, 300);
    fig
}

fn record_angle_label(axis: Axis) -> &'static str {
    match axis {
        Axis::Pitch => "θ",
        Axis::Roll => "φ",
        Axis::Yaw => "ψ",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::Aircraft;
    use crate::commands::modes::{ModesOptions, modes_report};

    #[test]
    fn the_s_plane_has_one_marker_series_per_mode_at_its_eigenvalues() {
        let ac = Aircraft::load_named_or_file("navion").unwrap();
        let r = modes_report(&ac, &ModesOptions::default()).unwrap();
        let fig = s_plane(&r.aircraft, &r.modes);
        let panel = &fig.panels[0];
        let markers: Vec<_> = panel
            .series
            .iter()
            .filter(|s| s.style == SeriesStyle::Markers)
            .collect();
        assert_eq!(markers.len(), r.modes.len());
        for (s, m) in markers.iter().zip(&r.modes) {
            assert_eq!(s.label, m.name.as_str());
            assert_eq!(s.x, m.eigenvalues.iter().map(|e| e[0]).collect::<Vec<_>>());
        }
        // Every root inside the drawn range; the ζ = 0.5 ray at 60° from the negative axis.
        let (x0, x1) = panel.x_range.unwrap();
        assert!(
            r.modes
                .iter()
                .flat_map(|m| &m.eigenvalues)
                .all(|e| e[0] > x0 && e[0] < x1)
        );
        let ray = &panel.series[3];
        assert!((ray.y[1] / -ray.x[1] - 60f64.to_radians().tan()).abs() < 1e-12);
    }

    #[test]
    fn the_fitted_value_is_drawn_as_a_solid_coloured_line() {
        use crate::estimate::forced::{
            CycleSelection, ForcedOptions, PrescribedMotion, fit_forced,
        };
        let n = 2001;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.002).collect();
        let a = 0.05;
        let cm: Vec<f64> = t
            .iter()
            .map(|&x| {
                let w = 2.0 * PI * x;
                -0.5 * a * w.sin() - 0.2 * a * 2.0 * PI * w.cos()
            })
            .collect();
        let record = ForcedRecord {
            source: "synthetic".into(),
            t: &t,
            motion: crate::estimate::forced::Motion::Prescribed(PrescribedMotion {
                amplitude: a,
                frequency_hz: 1.0,
                phase: 0.0,
            }),
            coefficients: vec![("Cm".to_string(), &cm[..])],
            ignored: Vec::new(),
        };
        let fit = fit_forced(
            &record,
            &ForcedOptions {
                axis: Axis::Pitch,
                alpha0: None,
                cycles: CycleSelection::All,
                units: AngleUnit::Rad,
                reference: None,
                frequency_hz: None,
            },
        )
        .unwrap();
        let fig = per_cycle_convergence(&fit);
        for panel in &fig.panels {
            let fitted = panel.series.iter().find(|s| s.label == "fitted").unwrap();
            // Solid and in a palette colour (a Faint line is drawn in light grey-blue).
            assert_eq!(fitted.style, SeriesStyle::Line);
        }
        assert!((fig.panels[0].series[1].y[0] - (-0.5)).abs() < 1e-6);
        assert!((fig.panels[1].series[1].y[0] - (-0.2)).abs() < 1e-6);
    }

    #[test]
    fn bode_and_dutch_roll_figures_carry_the_data_in_their_units() {
        let p = BodePoint {
            omega_rad_s: 2.0,
            magnitude: 1.0,
            magnitude_db: 0.0,
            phase_deg: -45.0,
        };
        let fig = bode("x", "elevator", "q", &[p]);
        assert!(fig.panels.iter().all(|p| p.log_x));
        assert_eq!(fig.panels[1].series[0].y, vec![-45.0]);
        let r = DutchRollResponse {
            t: vec![0.0, 1.0],
            beta: vec![0.0, 0.1],
            beta_air: vec![0.0, 0.05],
            yaw_rate: vec![0.0, -0.2],
            beta_g: vec![0.0, 0.05],
        };
        let fig = dutch_roll("x", &r);
        assert_eq!(fig.panels[1].series[0].y[1], (-0.2f64).to_degrees());
    }
}

/// One output of an identification: measured and identified model time histories (SI; rad and
/// rad/s are drawn in degrees).
#[derive(Debug, Clone, Copy)]
pub struct FitCurve<'a> {
    /// The output's name (`alpha`, `q`, `Cm`, ...).
    pub output: &'a str,
    /// Its unit.
    pub unit: &'a str,
    /// Measured values at `t`.
    pub measured: &'a [f64],
    /// The identified model's values at `t`.
    pub model: &'a [f64],
}

/// Measured against identified responses, one panel per output (`identify --plot`,
/// `report --flight`): the match a flight-test engineer checks before trusting the numbers.
pub fn identification_fit(title: &str, t: &[f64], curves: &[FitCurve<'_>]) -> Figure {
    let panels = curves
        .iter()
        .map(|c| {
            let (scale, unit) = match c.unit {
                "rad" => (180.0 / PI, "deg".to_string()),
                "rad/s" => (180.0 / PI, "deg/s".to_string()),
                u => (1.0, u.to_string()),
            };
            let scaled = |v: &[f64]| v.iter().map(|x| x * scale).collect::<Vec<f64>>();
            Panel::new(
                c.output.to_string(),
                "t (s)",
                format!("{} ({unit})", c.output),
            )
            .with(Series::line("measured", t.to_vec(), scaled(c.measured)))
            .with(Series::line(
                "identified model",
                t.to_vec(),
                scaled(c.model),
            ))
        })
        .collect();
    Figure::new(title.to_string(), panels, 2)
}
