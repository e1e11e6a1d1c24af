//! The standard time-history figure of a simulation (Khandey et al.'s figure set): α β; u v w;
//! p q r; φ θ ψ; control deflections; thrust; altitude. Angles and rates in degrees for people.

use crate::dynamics::{Sample, Trajectory};
use crate::report::figure::{Figure, Panel, Series, SeriesStyle};

/// Reads one plotted quantity from a sample.
type Getter = fn(&Sample) -> f64;

/// One panel of the figure set: (title, y label, [(legend, accessor)]).
type Group = (&'static str, &'static str, Vec<(&'static str, Getter)>);

fn groups() -> Vec<Group> {
    vec![
        (
            "angle of attack and sideslip",
            "deg",
            vec![
                ("alpha", |s| s.air.alpha.to_degrees()),
                ("beta", |s| s.air.beta.to_degrees()),
            ],
        ),
        (
            "body velocities",
            "m/s",
            vec![
                ("u", |s| s.state.u),
                ("v", |s| s.state.v),
                ("w", |s| s.state.w),
            ],
        ),
        (
            "body rates",
            "deg/s",
            vec![
                ("p", |s| s.state.p.to_degrees()),
                ("q", |s| s.state.q.to_degrees()),
                ("r", |s| s.state.r.to_degrees()),
            ],
        ),
        (
            "Euler angles",
            "deg",
            vec![
                ("phi", |s| s.state.phi.to_degrees()),
                ("theta", |s| s.state.theta.to_degrees()),
                ("psi", |s| s.state.psi.to_degrees()),
            ],
        ),
        (
            "control deflections",
            "deg",
            vec![
                ("elevator", |s| s.controls.elevator.to_degrees()),
                ("aileron", |s| s.controls.aileron.to_degrees()),
                ("rudder", |s| s.controls.rudder.to_degrees()),
            ],
        ),
        ("thrust", "N", vec![("thrust", |s| s.thrust)]),
        ("altitude", "m", vec![("altitude", |s| s.state.altitude)]),
    ]
}

/// `angles_deg` made continuous for plotting: each sample moved by the whole turns (360°)
/// that bring it within 180° of the one before, so a heading that passes ±180° is drawn as
/// one curve instead of a vertical jump across the panel (the state keeps ψ in (−180°, 180°]).
pub fn unwrap_degrees(angles_deg: &[f64]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::with_capacity(angles_deg.len());
    for &a in angles_deg {
        let v = match out.last() {
            Some(&prev) if prev.is_finite() && a.is_finite() => {
                a + 360.0 * ((prev - a) / 360.0).round()
            }
            _ => a,
        };
        out.push(v);
    }
    out
}

/// The seven-panel figure of one run (ψ and φ unwrapped, [`unwrap_degrees`]).
pub fn figure(title: &str, trajectory: &Trajectory) -> Figure {
    let t = trajectory.times();
    let panels = groups()
        .into_iter()
        .map(|(name, unit, items)| {
            let mut panel = Panel::new(name, "t [s]", unit);
            for (label, get) in items {
                let mut y = trajectory.series(get);
                if matches!(label, "psi" | "phi") {
                    y = unwrap_degrees(&y);
                }
                panel.series.push(Series::line(label, t.clone(), y));
            }
            panel
        })
        .collect();
    Figure::new(title, panels, 2)
}

/// One run of a sweep as drawn.
#[derive(Debug, Clone)]
pub struct SweepCurve<'a> {
    /// Legend entry.
    pub label: String,
    /// The history, when there is one.
    pub trajectory: Option<&'a Trajectory>,
    /// The run diverged: its curve ends at the departure (|α| or |β| past
    /// [`crate::sweep::DEPARTURE_ANGLE_DEG`]) or at its last sample, marked with a ×.
    pub diverged: bool,
}

/// Samples of a diverged run up to and including its departure.
fn up_to_departure(trajectory: &Trajectory) -> &[crate::dynamics::Sample] {
    let limit = crate::sweep::DEPARTURE_ANGLE_DEG.to_radians();
    let end = trajectory
        .samples
        .iter()
        .position(|s| s.air.alpha.abs() > limit || s.air.beta.abs() > limit)
        .map_or(trajectory.samples.len(), |i| i + 1);
    &trajectory.samples[..end]
}

/// Overlaid runs of a parameter sweep: one panel per state that moves in some run (panels of
/// states that stay constant are left out), one curve per run. The legend is drawn once, on
/// the first panel; diverged runs end with a × where they departed.
pub fn sweep_figure(title: &str, runs: &[SweepCurve<'_>]) -> Figure {
    let mut panels = Vec::new();
    for (group, unit, items) in groups() {
        for (label, get) in items {
            let mut panel = Panel::new(format!("{label} ({group})"), "t [s]", unit);
            for run in runs {
                let samples = match run.trajectory {
                    Some(t) if run.diverged => up_to_departure(t),
                    Some(t) => &t.samples[..],
                    None => &[],
                };
                let t: Vec<f64> = samples.iter().map(|s| s.t).collect();
                let y: Vec<f64> = samples.iter().map(get).collect();
                let end = (t.last().copied(), y.last().copied());
                panel.series.push(Series::line(run.label.clone(), t, y));
                if let (true, (Some(te), Some(ye))) = (run.diverged, end) {
                    panel.series.push(
                        Series::line("", vec![te], vec![ye]).with_style(SeriesStyle::EndMarker),
                    );
                }
            }
            if panel.shows_variation() {
                panels.push(panel);
            }
        }
    }
    // The legend once, on the first panel: the same runs are in every panel.
    for panel in panels.iter_mut().skip(1) {
        for s in &mut panel.series {
            s.label.clear();
        }
    }
    if panels.is_empty() {
        panels.push(Panel::new("no state moved in any run", "t [s]", ""));
    }
    let columns = panels.len().min(3);
    let mut fig = Figure::new(title, panels, columns);
    fig.panel_size = (520, 320);
    fig
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::State;
    use crate::dynamics::rigid_body::AirData;

    #[test]
    fn heading_through_180_degrees_is_drawn_without_a_jump() {
        assert_eq!(
            unwrap_degrees(&[170.0, 179.0, -179.0, -170.0, -100.0]),
            // Each sample the whole turns nearest to the one before: −100° after 190° is 260°.
            vec![170.0, 179.0, 181.0, 190.0, 260.0]
        );
        assert!(unwrap_degrees(&[f64::NAN, 5.0])[1] == 5.0);
        // A yaw through ±180°: the figure's ψ curve moves by at most its largest step.
        let samples: Vec<Sample> = (0..40)
            .map(|i| {
                let psi = (150.0 + 3.0 * i as f64).to_radians();
                let psi = psi - std::f64::consts::TAU * (psi / std::f64::consts::TAU).round();
                Sample {
                    t: i as f64 * 0.1,
                    state: State {
                        psi,
                        ..State::default()
                    },
                    air: AirData::default(),
                    controls: Default::default(),
                    thrust: 0.0,
                    engine: [0.0; crate::propulsion::MAX_ENGINE_STATES],
                }
            })
            .collect();
        let raw: Vec<f64> = samples.iter().map(|s| s.state.psi.to_degrees()).collect();
        assert!(raw.windows(2).any(|w| (w[1] - w[0]).abs() > 300.0));
        let fig = figure("t", &Trajectory { samples });
        let euler = fig
            .panels
            .iter()
            .find(|p| p.title == "Euler angles")
            .unwrap();
        let psi = &euler.series.iter().find(|s| s.label == "psi").unwrap().y;
        for w in psi.windows(2) {
            assert!((w[1] - w[0] - 3.0).abs() < 1e-9, "{w:?}");
        }
        assert!((psi[39] - 267.0).abs() < 1e-9);
    }
}
