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

/// The seven-panel figure of one run.
pub fn figure(title: &str, trajectory: &Trajectory) -> Figure {
    let t = trajectory.times();
    let panels = groups()
        .into_iter()
        .map(|(name, unit, items)| {
            let mut panel = Panel::new(name, "t [s]", unit);
            for (label, get) in items {
                panel
                    .series
                    .push(Series::line(label, t.clone(), trajectory.series(get)));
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
