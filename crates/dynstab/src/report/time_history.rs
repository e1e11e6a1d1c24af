//! The standard time-history figure of a simulation (Khandey et al.'s figure set): α β; u v w;
//! p q r; φ θ ψ; control deflections; altitude. Angles and rates in degrees for people.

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
        ("altitude", "m", vec![("altitude", |s| s.state.altitude)]),
    ]
}

/// The six-panel figure of one run.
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

/// Overlaid runs of a parameter sweep: one panel per state, one curve per run.
pub fn sweep_figure(title: &str, runs: &[(String, Option<&Trajectory>)]) -> Figure {
    let mut panels = Vec::new();
    for (group, unit, items) in groups() {
        for (label, get) in items {
            let mut panel = Panel::new(format!("{label} ({group})"), "t [s]", unit);
            for (run_label, traj) in runs {
                if let Some(traj) = traj {
                    panel.series.push(
                        Series::line(run_label.clone(), traj.times(), traj.series(get))
                            .with_style(SeriesStyle::Line),
                    );
                }
            }
            panels.push(panel);
        }
    }
    let mut fig = Figure::new(title, panels, 3);
    fig.panel_size = (520, 320);
    fig
}
