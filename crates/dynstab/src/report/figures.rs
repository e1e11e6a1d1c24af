//! Figure builders of the commands: s-plane (`modes --plot`), Bode (`bode --plot`), Dutch roll
//! (`dutch-roll --plot`) and parameter sweep (`sweep --plot`). Each returns a [`Figure`]; the
//! time history of one simulation is [`super::time_history::figure`]. Angles in degrees for
//! people.

use std::f64::consts::{FRAC_PI_2, PI};

use super::figure::{Figure, Panel, Series, SeriesStyle};
use super::time_history;
use crate::estimate::AngleUnit;
use crate::estimate::forced::{Axis, ForcedFit, ForcedRecord, motion_angle};
use crate::linear::dutch_roll::DutchRollResponse;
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

/// Eigenvalues of `modes` on the s-plane with constant-ζ rays and constant-ωn arcs, one
/// marker series per mode.
pub fn s_plane(aircraft: &str, modes: &[Mode]) -> Figure {
    let radius = largest_modulus(modes) * 1.15;
    let mut panel = Panel::new(
        format!("{aircraft}: eigenvalues (constant ζ rays, constant ωn arcs)"),
        "real part σ (1/s)",
        "imaginary part ω (rad/s)",
    );
    for zeta in ZETA_RAYS {
        // A root of damping ζ lies at angle acos ζ from the negative real axis.
        let (x, y) = (-radius * zeta, radius * f64::acos(zeta).sin());
        panel = panel.with(
            Series::line("", vec![0.0, x, 0.0, x], vec![0.0, y, 0.0, -y])
                .with_style(SeriesStyle::Guide),
        );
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
    }
    for m in modes {
        let xs = m.eigenvalues.iter().map(|e| e[0]).collect();
        let ys = m.eigenvalues.iter().map(|e| e[1]).collect();
        panel = panel.with(Series::line(m.name.as_str(), xs, ys).with_style(SeriesStyle::Markers));
    }
    // Room on the right (where the legend sits) so it does not hide roots near the origin.
    let right = modes
        .iter()
        .flat_map(|m| m.eigenvalues.iter())
        .map(|e| e[0] * 1.2)
        .fold(0.0, f64::max);
    panel.x_range = Some((-radius, (0.6 * radius).max(right + 0.45 * radius)));
    panel.y_range = Some((-radius, radius));
    Figure::new(format!("{aircraft}: s-plane"), vec![panel], 1)
}

/// Magnitude (dB) and phase (deg) against log ω of the channel `input` → `output`.
pub fn bode(aircraft: &str, input: &str, output: &str, response: &[BodePoint]) -> Figure {
    let w: Vec<f64> = response.iter().map(|b| b.omega_rad_s).collect();
    let mut magnitude = Panel::new(
        format!("{input} → {output}: magnitude"),
        "ω (rad/s)",
        "|G| (dB)",
    )
    .with(Series::line(
        "",
        w.clone(),
        response.iter().map(|b| b.magnitude_db).collect(),
    ));
    magnitude.log_x = true;
    let mut phase = Panel::new("phase", "ω (rad/s)", "phase (deg)").with(Series::line(
        "",
        w,
        response.iter().map(|b| b.phase_deg).collect(),
    ));
    phase.log_x = true;
    Figure::new(format!("{aircraft}: Bode"), vec![magnitude, phase], 1)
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

/// Overlaid responses of a sweep of `parameter`: one panel per state, one curve per run that
/// completed, labelled `parameter=value`.
pub fn sweep(aircraft: &str, parameter: &str, runs: &[SweepRun]) -> Figure {
    let labelled: Vec<_> = runs
        .iter()
        .map(|r| (format!("{parameter}={}", r.value), r.trajectory.as_ref()))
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
    use crate::report::{ModesOptions, modes_report};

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
