//! The stability report as one self-contained HTML page: inline CSS and inline SVG figures,
//! one inline script (the mode-shape animations, [`mode_shapes::SCRIPT`]; no source, no
//! network), no external reference of any kind (it opens offline and prints
//! cleanly), and the full [`StabilityReport`] document embedded as JSON
//! (`<script type="application/json" id="dynstab-data">`) for programs. Compiled with the
//! default `plot` feature (the figures are drawn by [`Figure::to_svg`]).
//!
//! Every figure sits in `<figure class="plot" data-figure=NAME data-curves=N data-crosses=M>`,
//! N being the number of its line series with at least three points (what a checker counts as
//! polylines) and M the number of × glyphs (markers and their legend entries);
//! every section is a `<section id=…>` listed in the table of contents; the flying-qualities
//! rows carry `data-mode` and `data-level`.

use std::fmt::Write as _;

use super::{BodeChannel, ResponseRun, StabilityReport, StabilityReportRun, markdown};
use crate::commands::CONVENTIONS;
use crate::commands::modes::ModesUncertainty;
use crate::commands::simulate::SimulationSummary;
use crate::dynamics::Trajectory;
use crate::dynamics::ensemble::TrajectoryBand;
use crate::error::{Error, Result};
use crate::estimate::forced::{ForcedRecord, motion_angle};
use crate::flying_qualities::{Level, LevelLimit};
use crate::linear::Mode;
use crate::report::figure::{Figure, Series, SeriesStyle, short_number};
use crate::report::figures::PhaseDisplay;
use crate::report::mode_shapes::{self, ModeShapes, ShapeReference};
use crate::report::three_view::{ThreeView, ThreeViewOptions};
use crate::report::{figures, span_loading, time_history, view3d};

/// The sections of the page: (id, title), in order.
pub const SECTIONS: [(&str, &str); 14] = [
    ("geometry", "Geometry"),
    ("aircraft", "Aircraft and condition"),
    ("derivatives", "Derivatives"),
    ("trim", "Trim"),
    ("modes", "Modes and flying qualities"),
    ("s-plane", "s-plane"),
    ("bode", "Frequency responses"),
    ("responses", "3-2-1-1 responses"),
    ("gust", "Lateral gust"),
    ("dutch-roll", "Dutch roll under a crosswind step"),
    ("records", "Records"),
    ("flight", "Flight-test identification"),
    ("conventions", "Conventions"),
    ("data", "Data (JSON)"),
];

pub(crate) const STYLE: &str = r#"
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; margin: 0 auto; max-width: 1300px; padding: 1em 2em; color: #1a1a1a; line-height: 1.4; }
h1 { font-size: 1.7em; margin-bottom: 0.2em; }
h2 { border-bottom: 2px solid #1f77b4; padding-bottom: 0.15em; margin-top: 1.6em; }
h3 { margin-bottom: 0.3em; }
table { border-collapse: collapse; margin: 0.5em 0 1em; font-size: 0.9em; }
th, td { border: 1px solid #c8c8c8; padding: 0.2em 0.55em; text-align: left; vertical-align: top; }
th { background: #eef3f8; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
.level-1 { background: #cfeed6; }
.level-2 { background: #fff1bf; }
.level-3 { background: #ffd6b3; }
.level-4 { background: #f5b5b5; font-weight: bold; }
figure.plot { margin: 0.8em 0 1.5em; page-break-inside: avoid; break-inside: avoid; }
figure.plot svg { max-width: 100%; height: auto; border: 1px solid #e4e4e4; }
figure.three-view { margin: 0.8em 0 1.5em; break-inside: avoid; }
figure.three-view svg { max-width: 100%; height: auto; border: 1px solid #e4e4e4; }
figcaption { font-size: 0.88em; color: #444; margin-top: 0.3em; }
nav ol { columns: 2; }
pre { white-space: pre-wrap; background: #f7f7f7; padding: 0.8em; font-size: 0.82em; border: 1px solid #e4e4e4; }
.note { color: #5a4a00; background: #fffbe6; padding: 0.3em 0.6em; border-left: 3px solid #e0c000; }
.warning { color: #7a1010; background: #fdeaea; padding: 0.3em 0.6em; border-left: 3px solid #d62728; }
.flag { color: #7a1010; background: #fdeaea; padding: 0.3em 0.6em; border-left: 3px solid #d62728; font-weight: bold; }
figure.plot[data-width="page"] svg { width: 100%; }
div.mode-shape { display: grid; grid-template-columns: minmax(0, 580px) minmax(0, 440px); gap: 0.4em 1.5em; align-items: start; margin: 0.5em 0 1.5em; page-break-inside: avoid; break-inside: avoid; }
div.mode-shape h4 { grid-column: 1 / -1; margin: 0.4em 0 0; }
div.mode-shape canvas { max-width: 100%; border: 1px solid #e4e4e4; display: block; }
.mode-controls { font-size: 0.88em; margin-top: 0.3em; display: flex; flex-wrap: wrap; gap: 0.3em 0.8em; align-items: center; }
.mode-controls .mode-t, .mode-controls .mode-k { font-variant-numeric: tabular-nums; min-width: 6.5em; }
.mode-caption { font-size: 0.85em; color: #444; margin: 0.3em 0; }
div.mode-phasors figure.plot { margin: 0 0 0.4em; }
@media print {
  .mode-controls { display: none; }
  body { max-width: none; padding: 0; }
  section { page-break-before: auto; }
  h2 { page-break-after: avoid; break-after: avoid; }
  table, figure.plot { page-break-inside: avoid; break-inside: avoid; }
  #data pre { display: none; }
}
"#;

pub use crate::report::markup::escape;

/// A number for a table cell (4 significant figures; a dash for none or non-finite).
pub(crate) fn num(v: f64) -> String {
    if v.is_finite() {
        short_number(v, 4)
    } else {
        "—".into()
    }
}

fn opt(v: Option<f64>) -> String {
    v.map_or("—".into(), num)
}

/// Drawn polylines of at least three points: the curves a checker can count (a line broken by
/// non-finite values is drawn as one polyline per finite run).
pub fn curve_count(figure: &Figure) -> usize {
    figure
        .panels
        .iter()
        .flat_map(|p| &p.series)
        .filter(|s| matches!(s.style, SeriesStyle::Line | SeriesStyle::Faint))
        .map(|s| {
            let mut runs = vec![0usize];
            for (x, y) in s.x.iter().zip(&s.y) {
                if x.is_finite() && y.is_finite() {
                    if let Some(r) = runs.last_mut() {
                        *r += 1;
                    }
                } else if runs.last().is_some_and(|r| *r > 0) {
                    runs.push(0);
                }
            }
            runs.into_iter().filter(|&r| r >= 3).count()
        })
        .sum()
}

/// × glyphs a figure draws: one per finite marker point, and one per labelled marker series
/// in the legend (each × is two line segments in the SVG).
pub fn cross_count(figure: &Figure) -> usize {
    figure
        .panels
        .iter()
        .flat_map(|p| &p.series)
        .filter(|s| matches!(s.style, SeriesStyle::Markers | SeriesStyle::EndMarker))
        .map(|s| {
            let points =
                s.x.iter()
                    .zip(&s.y)
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .count();
            points + usize::from(!s.label.is_empty())
        })
        .sum()
}

/// Appends `figure` as an inline SVG with its name, curve count and caption.
pub(crate) fn push_figure(
    html: &mut String,
    name: &str,
    figure: &Figure,
    caption: &str,
) -> Result<()> {
    push_figure_as(html, "", name, figure, caption)
}

/// [`push_figure`] marked `data-width="page"`: drawn at [`PAGE_WIDTH_PX`] and stretched by
/// the CSS to the width of the page.
fn push_wide_figure(html: &mut String, name: &str, figure: &Figure, caption: &str) -> Result<()> {
    push_figure_as(html, " data-width=\"page\"", name, figure, caption)
}

/// [`push_figure`] with the extra attributes `attributes` on the `<figure>`.
fn push_figure_as(
    html: &mut String,
    attributes: &str,
    name: &str,
    figure: &Figure,
    caption: &str,
) -> Result<()> {
    let svg = figure.to_svg()?;
    // The SVG starts with an XML declaration in some plotters versions: drop it inline.
    let svg = svg.find("<svg").map_or(svg.as_str(), |start| &svg[start..]);
    let _ = write!(
        html,
        "<figure class=\"plot\"{attributes} data-figure=\"{}\" data-curves=\"{}\" data-crosses=\"{}\" data-panels=\"{}\">\n{svg}\n<figcaption>{}</figcaption></figure>\n",
        escape(name),
        curve_count(figure),
        cross_count(figure),
        figure.panels.len(),
        escape(caption)
    );
    Ok(())
}

fn open_section(html: &mut String, id: &str) {
    let title = SECTIONS
        .iter()
        .find(|(i, _)| *i == id)
        .map_or(id, |(_, t)| t);
    let _ = write!(html, "<section id=\"{id}\">\n<h2>{}</h2>\n", escape(title));
}

fn aircraft_section(html: &mut String, r: &StabilityReport) {
    open_section(html, "aircraft");
    let a = &r.aircraft;
    let c = &a.condition;
    let density = r.trim.density_kg_m3;
    let rows: Vec<(&str, String)> = vec![
        ("name", escape(&a.name)),
        ("read from", escape(&a.source)),
        ("aerodynamic model", escape(&a.aero_model)),
        ("reference area S", format!("{} m²", num(a.area_m2))),
        ("span b", format!("{} m", num(a.span_m))),
        ("mean aerodynamic chord c", format!("{} m", num(a.chord_m))),
        ("mass", format!("{} kg", num(a.mass_kg))),
        (
            "Ixx, Iyy, Izz, Ixz",
            format!(
                "{}, {}, {}, {} kg·m²",
                num(a.inertia_kg_m2[0]),
                num(a.inertia_kg_m2[1]),
                num(a.inertia_kg_m2[2]),
                num(a.inertia_kg_m2[3])
            ),
        ),
        (
            "CG",
            format!("{} c aft of the reference chord's leading edge", num(a.xcg)),
        ),
        ("true airspeed V0", format!("{} m/s", num(c.speed))),
        ("altitude", format!("{} m", num(c.altitude))),
        (
            "density",
            format!(
                "{} kg/m³{}",
                num(density),
                if c.density.is_some() {
                    " (fixed by the file)"
                } else {
                    " (ISA)"
                }
            ),
        ),
    ];
    html.push_str("<table class=\"aircraft\">\n");
    for (k, v) in rows {
        let _ = writeln!(html, "<tr><th>{k}</th><td>{v}</td></tr>");
    }
    html.push_str("</table>\n</section>\n");
}

fn derivatives_section(html: &mut String, r: &StabilityReport) {
    open_section(html, "derivatives");
    for n in &r.derivative_notes {
        let _ = writeln!(html, "<p class=\"note\">{}</p>", escape(n));
    }
    if !r.derivatives.is_empty() {
        // The ± column only when some value has a standard error.
        let sigma = r.derivatives.iter().any(|d| d.standard_error.is_some());
        let _ = writeln!(
            html,
            "<table class=\"derivatives\">\n<tr><th>derivative</th><th>value</th>{}<th>unit</th><th>provenance</th></tr>",
            if sigma { "<th>± 1σ</th>" } else { "" }
        );
        for d in &r.derivatives {
            let error = match (sigma, d.standard_error) {
                (false, _) => String::new(),
                (true, Some(e)) => format!("<td class=\"num sigma\">± {}</td>", num(e)),
                (true, None) => "<td class=\"num\">—</td>".into(),
            };
            let _ = writeln!(
                html,
                "<tr><td>{}</td><td class=\"num\">{}</td>{error}<td>{}</td><td>{}</td></tr>",
                escape(&d.name),
                num(d.value),
                escape(&d.unit),
                escape(&d.provenance)
            );
        }
        html.push_str("</table>\n");
        if sigma {
            html.push_str(
                "<p class=\"note\">± 1σ: the standard errors the modes' spreads below are propagated from (docs/uncertainty.md).</p>\n",
            );
        }
    }
    html.push_str("</section>\n");
}

fn trim_section(html: &mut String, r: &StabilityReport) {
    open_section(html, "trim");
    let t = &r.trim;
    let deg = f64::to_degrees;
    let mut rows = vec![
        ("angle of attack α", format!("{}°", num(deg(t.alpha_rad)))),
        ("pitch angle θ", format!("{}°", num(deg(t.theta_rad)))),
        (
            "elevator δe",
            format!(
                "{}° (trailing edge down positive)",
                num(deg(t.elevator_rad))
            ),
        ),
        ("thrust", format!("{} N", num(t.thrust_N))),
        ("CL, CD", format!("{}, {}", num(t.CL), num(t.CD))),
        (
            "largest residual",
            format!("{:.1e} (m/s², rad/s²)", t.max_residual),
        ),
        ("Newton iterations", t.iterations.to_string()),
    ];
    if let Some(th) = t.throttle {
        rows.insert(4, ("throttle", num(th)));
    }
    let _ = writeln!(
        html,
        "<p>Level flight at V = {} m/s, h = {} m.</p>\n<table class=\"trim\">",
        num(t.speed_m_s),
        num(t.altitude_m)
    );
    for (k, v) in rows {
        let _ = writeln!(html, "<tr><th>{k}</th><td>{v}</td></tr>");
    }
    html.push_str("</table>\n</section>\n");
}

fn eigenvalue_text(m: &Mode) -> String {
    let l = m.eigenvalue();
    if m.eigenvalues.len() == 2 && l.im == 0.0 {
        format!("{}, {}", num(m.eigenvalues[0][0]), num(m.eigenvalues[1][0]))
    } else if l.im != 0.0 {
        format!("{} ± {}i", num(l.re), num(l.im.abs()))
    } else {
        num(l.re)
    }
}

fn limits_text(limits: &[LevelLimit]) -> String {
    limits
        .iter()
        .map(|l| {
            let range = match (l.min, l.max) {
                (Some(a), Some(b)) => format!("{} – {}", num(a), num(b)),
                (Some(a), None) => format!("≥ {}", num(a)),
                (None, Some(b)) => format!("≤ {}", num(b)),
                (None, None) => "any".into(),
            };
            format!("L{}: {range}", l.level)
        })
        .collect::<Vec<_>>()
        .join("; ")
}

fn level_cell(level: Level) -> String {
    format!(
        "<td class=\"level-{0}\" data-level=\"{0}\">Level {0}{1}</td>",
        level.number(),
        if level == Level::BeyondThree {
            " (worse than 3)"
        } else {
            ""
        }
    )
}

fn modes_section(html: &mut String, run: &StabilityReportRun) -> Result<()> {
    let r = &run.report;
    open_section(html, "modes");
    let m = &r.modes;
    html.push_str(
        "<table class=\"modes\">\n<tr><th>mode</th><th>eigenvalue (1/s)</th><th>ωn (rad/s)</th><th>ζ</th><th>period (s)</th><th>T½ / T2 (s)</th><th>τ (s)</th><th>stable</th><th>level</th></tr>\n",
    );
    for mode in &m.modes {
        let th = match (mode.time_to_half_s, mode.time_to_double_s) {
            (Some(h), _) => format!("½ {}", num(h)),
            (_, Some(d)) => format!("2× {}", num(d)),
            _ => "—".into(),
        };
        let level = m.flying_qualities.as_ref().and_then(|fq| {
            fq.modes
                .iter()
                .find(|q| q.mode == mode.name.as_str())
                .map(|q| q.level)
        });
        let _ = writeln!(
            html,
            "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td>{}</tr>",
            mode.name.as_str(),
            eigenvalue_text(mode),
            opt(mode.natural_frequency_rad_s),
            opt(mode.damping_ratio),
            opt(mode.period_s),
            th,
            opt(mode.time_constant_s),
            if mode.stable { "yes" } else { "<b>NO</b>" },
            level.map_or("<td>—</td>".to_string(), level_cell)
        );
    }
    html.push_str("</table>\n");
    match &m.flying_qualities {
        Some(fq) => {
            let _ = writeln!(
                html,
                "<h3>MIL-F-8785C, class {:?}, category {:?}</h3>\n<p>Levels: <span class=\"level-1\">Level 1</span> <span class=\"level-2\">Level 2</span> <span class=\"level-3\">Level 3</span> <span class=\"level-4\">worse than Level 3</span>. Limits are inclusive (docs/flying-qualities.md).</p>",
                fq.class, fq.category
            );
            html.push_str(
                "<table class=\"flying-qualities\">\n<tr><th>mode</th><th>level</th><th>criterion</th><th>value</th><th>criterion level</th><th>limits used</th><th>source</th></tr>\n",
            );
            for q in &fq.modes {
                let rows = q.criteria.len().max(1);
                let notes = if q.notes.is_empty() {
                    String::new()
                } else {
                    format!("<br><small>{}</small>", escape(&q.notes.join("; ")))
                };
                let _ = write!(
                    html,
                    "<tr data-mode=\"{0}\" data-level=\"{1}\"><td rowspan=\"{rows}\">{0}{notes}</td>{2}",
                    escape(&q.mode),
                    q.level.number(),
                    level_cell(q.level).replace("<td ", &format!("<td rowspan=\"{rows}\" "))
                );
                if q.criteria.is_empty() {
                    html.push_str("<td colspan=\"5\">no criterion applies</td></tr>\n");
                }
                for (i, c) in q.criteria.iter().enumerate() {
                    if i > 0 {
                        html.push_str("<tr>");
                    }
                    let _ = writeln!(
                        html,
                        "<td>{}</td><td class=\"num\">{}</td>{}<td>{}</td><td>{}</td></tr>",
                        escape(&c.quantity),
                        num(c.value),
                        level_cell(c.level),
                        limits_text(&c.limits),
                        escape(&c.source)
                    );
                }
            }
            html.push_str("</table>\n");
        }
        None => html.push_str(
            "<p class=\"note\">No MIL-F-8785C levels: the aircraft file gives no [flying_qualities] class and category; pass --class and --category.</p>\n",
        ),
    }
    if let Some(u) = &m.uncertainty {
        mode_uncertainty_block(html, u);
    }
    let _ = writeln!(
        html,
        "<p>Linearization check: numerical Jacobian of the 6-DOF against the textbook state space, largest relative difference {:.1e}.</p>",
        m.linearization_check
            .jacobian_vs_textbook_max_relative_difference
    );
    mode_shapes_block(html, run)?;
    html.push_str("</section>\n");
    Ok(())
}

/// Variance shares below this are not listed (a longitudinal derivative's share of a lateral
/// mode is exactly 0).
const MIN_SHOWN_SHARE: f64 = 0.005;

/// The modes' uncertainty: per mode ωn, ζ and τ with ± 1σ (first order) and, after a Monte
/// Carlo, its 5–95 % range and the level probabilities; the derivatives that dominate ζ's
/// variance (ωn's or τ's for modes without ζ).
fn mode_uncertainty_block(html: &mut String, u: &ModesUncertainty) {
    let mc = u.monte_carlo.as_ref();
    let _ = writeln!(
        html,
        "<h3>Uncertainty of the modes</h3>\n<p>From the standard errors of {} derivatives{}: ± is one standard deviation by first order (eigenvalue sensitivities){}.</p>",
        u.derivatives.len(),
        u.source
            .as_ref()
            .map_or(String::new(), |s| format!(" ({})", escape(s))),
        mc.map_or(String::new(), |mc| format!(
            "; [ ] is the 5–95 % range of {} Monte Carlo samples (seed {}, {} failed)",
            mc.samples, mc.seed, mc.failed
        ))
    );
    html.push_str("<table class=\"mode-uncertainty\">\n<tr><th>mode</th><th>ωn (rad/s)</th><th>ζ</th><th>τ (s)</th><th>P(Level 1)</th><th>P(Level 2)</th><th>P(Level 3)</th><th>P(worse)</th><th>largest variance shares</th></tr>\n");
    let spreads = u.first_order.as_deref().unwrap_or(&[]);
    for s in spreads {
        let cell = |q: &str| -> String {
            let Some(f) = s.quantity(q) else {
                return "<td>—</td>".into();
            };
            let range = mc
                .and_then(|mc| mc.modes.iter().find(|d| d.mode == s.mode))
                .and_then(|d| d.quantities.iter().find(|x| x.quantity == q))
                .map_or(String::new(), |d| {
                    format!(
                        " <small>[{}, {}]</small>",
                        num(d.percentiles[0]),
                        num(d.percentiles[2])
                    )
                });
            format!(
                "<td class=\"num\">{} ± {}{range}</td>",
                num(f.value),
                num(f.standard_deviation)
            )
        };
        let levels = mc
            .and_then(|mc| mc.levels.as_ref())
            .and_then(|l| l.iter().find(|p| p.mode == s.mode.as_str()))
            .map_or("<td colspan=\"4\">—</td>".to_string(), |p| {
                p.probabilities
                    .iter()
                    .map(|x| format!("<td class=\"num\">{x:.2}</td>"))
                    .collect()
            });
        let shares = [
            "damping_ratio",
            "natural_frequency_rad_s",
            "time_constant_s",
        ]
        .iter()
        .find_map(|q| s.quantity(q))
        .map(|q| {
            q.shares
                .iter()
                .filter(|x| x.share.abs() >= MIN_SHOWN_SHARE)
                .take(3)
                .map(|x| format!("{} {:.0} %", escape(&x.derivative), 100.0 * x.share))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_default();
        let _ = writeln!(
            html,
            "<tr data-mode=\"{}\"><td>{}</td>{}{}{}{levels}<td>{shares}</td></tr>",
            s.mode.as_str(),
            s.mode.as_str(),
            cell("natural_frequency_rad_s"),
            cell("damping_ratio"),
            cell("time_constant_s"),
        );
    }
    html.push_str("</table>\n");
    if let Some(all) = mc
        .and_then(|mc| mc.levels.as_ref())
        .and_then(|l| l.iter().find(|p| p.mode == "all"))
    {
        let _ = writeln!(
            html,
            "<p>Every mode at Level 1 in {:.0} % of the samples (nominal: Level {}).</p>",
            100.0 * all.probabilities[0],
            all.nominal_level
        );
    }
    for n in &u.notes {
        let _ = writeln!(html, "<p class=\"note\">{}</p>", escape(n));
    }
}

/// The mode shapes: per mode an animation (canvas and controls), its phasor plot and table;
/// the data as `script#dynstab-mode-shapes` and the one script that plays them
/// ([`mode_shapes::SCRIPT`]).
fn mode_shapes_block(html: &mut String, run: &StabilityReportRun) -> Result<()> {
    let r = &run.report;
    html.push_str("<h3 id=\"mode-shapes\">Mode shapes</h3>\n");
    let t = &r.modes.trim;
    let shapes = ModeShapes::new(
        &r.modes.modes,
        ShapeReference {
            speed_m_s: t.speed,
            alpha0_rad: t.alpha,
            theta0_rad: t.theta,
        },
        run.mode_outline.clone(),
    )?;
    for n in &shapes.notes {
        let _ = writeln!(html, "<p class=\"note\">{}</p>", escape(n));
    }
    if shapes.modes.is_empty() {
        html.push_str("<p class=\"note\">No mode has an eigenvector to animate: no mode shape is drawn.</p>\n");
        return Ok(());
    }
    let _ = writeln!(
        html,
        "<p>Each mode moves {} along the real part of its eigenvector, x(t) = A·Re(v e^{{λt}}), A chosen so the largest angle shown (α, θ; β, φ, ψ) peaks at {}°; grey: the undisturbed aircraft at its trim attitude, blue: the path of the CG relative to the trimmed flight. Oblique view, body axes x forward, y right, z down; the time runs at the chosen scale (×1 real time), over two damped periods (oscillatory modes) or three time constants (real roots; at most 60 s). Phasors: the eigenvector's components in the complex plane (the largest is 1 at 0°; states scaled as in the modes table: û = Δu/V0, α = Δw/V0, β = Δv/V0). docs/report.md, \"Mode shapes\".</p>",
        escape(&shapes.outline.description),
        mode_shapes::PEAK_ANGLE_DEG
    );
    html.push_str("<noscript><p class=\"note\">The animations need JavaScript; the phasor plots and tables hold the eigenvectors.</p></noscript>\n");
    for (i, s) in shapes.modes.iter().enumerate() {
        let l = s.eigenvalue;
        let _ = writeln!(
            html,
            "<div class=\"mode-shape\" id=\"mode-shape-{0}\" data-mode=\"{0}\" data-index=\"{i}\" data-frames=\"{1}\" data-frame=\"0\" data-time=\"0\" data-playing=\"false\">\n<h4>{2}: λ = {3}{4} 1/s</h4>\n<div class=\"mode-animation\"><canvas width=\"560\" height=\"360\" role=\"img\" aria-label=\"{2} mode shape\"></canvas>\n<div class=\"mode-controls\"><button type=\"button\" class=\"mode-play\">Play</button> <label>speed <select class=\"mode-scale\"></select></label> <label><input type=\"checkbox\" class=\"mode-translate\"> translation</label> <input type=\"range\" class=\"mode-scrub\" min=\"0\" max=\"{5}\" value=\"0\" aria-label=\"frame\"> <span class=\"mode-t\">t = 0 s</span> <span class=\"mode-k\">frame 1/{1}</span></div>\n<p class=\"mode-caption\">A = {6}: {7}; window {8}; {1} frames.</p></div>",
            s.mode,
            s.time_s.len(),
            escape(&s.mode.replace('_', " ")),
            num(l[0]),
            if l[1] != 0.0 {
                format!(" ± {}i", num(l[1].abs()))
            } else {
                String::new()
            },
            s.time_s.len().saturating_sub(1),
            num(s.amplitude),
            escape(&s.amplitude_basis),
            escape(&s.window_basis)
        );
        html.push_str("<div class=\"mode-phasors\">\n");
        push_figure(
            html,
            &format!("phasors-{}", s.mode),
            &mode_shapes::phasor_figure(&r.aircraft.name, s),
            "Eigenvector components: magnitude and phase (deg) in the complex plane; unit circle grey.",
        )?;
        html.push_str("<table class=\"phasors\">\n<tr><th>state</th><th>unit</th><th>|v|</th><th>phase (deg)</th><th>Re</th><th>Im</th></tr>\n");
        for p in &s.phasors {
            let _ = writeln!(
                html,
                "<tr data-state=\"{0}\"><td>{0}</td><td>{1}</td><td class=\"num\">{2}</td><td class=\"num\">{3}</td><td class=\"num\">{4}</td><td class=\"num\">{5}</td></tr>",
                escape(&p.state),
                p.unit,
                num(p.magnitude),
                num(p.phase_deg),
                num(p.re),
                num(p.im)
            );
        }
        html.push_str("</table></div>\n</div>\n");
    }
    let json = serde_json::to_string(&shapes)
        .map_err(|e| Error::Plot(format!("mode shapes JSON: {e}")))?
        .replace("</", "<\\/");
    let _ = writeln!(
        html,
        "<script type=\"application/json\" id=\"dynstab-mode-shapes\">{json}</script>\n<script>{}</script>",
        mode_shapes::SCRIPT
    );
    Ok(())
}

/// The geometry section of a geometry input: the three-view, the interactive 3-D view of the
/// lattice and the span loading of the trimmed lattice (nothing for an aircraft file).
fn geometry_section(html: &mut String, run: &StabilityReportRun) -> Result<()> {
    let Some(g) = &run.geometry else {
        return Ok(());
    };
    open_section(html, "geometry");
    let _ = writeln!(
        html,
        "<p>{}: {} surfaces in the lattice, {} strips, {} vortices, {} bodies; lengths in the geometry file's unit, body axes (x forward, y right, z down). Reference point (the file's Xref, Yref, Zref) and the mass file's CG are marked. <code>dynstab geometry</code> gives the same views and the summary of every surface.</p>",
        escape(&g.geometry.name),
        g.lattice.surfaces.len(),
        g.lattice.strips.len(),
        g.lattice.len(),
        g.lattice.bodies.len()
    );
    let unit = if g.length_unit_m == 1.0 {
        "m".to_string()
    } else {
        format!("file units of {} m", num(g.length_unit_m))
    };
    let scene = view3d::Scene::new(&g.lattice, g.geometry.reference.point, Some(g.cg))
        .with_length_unit(&unit);
    let three_view = ThreeView::new(
        &g.geometry,
        &g.lattice,
        &ThreeViewOptions {
            title: Some(format!("{} — three-view", g.geometry.name)),
            cg: Some(g.cg),
            unit: Some(unit.clone()),
        },
    )?;
    html.push_str("<h3>Three-view</h3>\n<p>Side, top and front views of the lattice's panels (control surfaces shaded, hinge lines dashed, arrows: the trailing edge's motion for a positive deflection in the file's sign), bodies, the reference point and the CG (docs/geometry-views.md).</p>\n<figure class=\"three-view\" data-three-view=\"1\">");
    html.push_str(&three_view.to_svg());
    html.push_str("</figure>\n");
    html.push_str("<h3>Interactive view</h3>\n<p>Drag to rotate, shift-drag or right-drag to pan, the wheel zooms; a click on a panel names its surface, strip, chord and controls.</p>\n");
    html.push_str(&view3d::fragment("geometry-view", &scene));
    html.push_str("\n<h3>Span loading at trim</h3>\n");
    push_figure(
        html,
        "span-loading",
        &span_loading::figure(&g.geometry.name, &g.span_loading),
        "Per surface: the strips' c·cn/c_ref (near field, AVL's strip forces) beside the elliptic loading of the same lift and span, and the strip lift coefficient, at the trimmed α and elevator (docs/vlm.md, \"Span loading plot\").",
    )?;
    html.push_str("</section>\n");
    Ok(())
}

/// The page of a computed report.
pub fn stability_report_html(run: &StabilityReportRun) -> Result<String> {
    let r = &run.report;
    let name = &r.aircraft.name;
    let mut html = String::with_capacity(1 << 20);
    let _ = write!(
        html,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<meta name=\"generator\" content=\"dynstab {}\">\n<title>Stability report: {}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<header><h1>Stability report: {}</h1>\n<p>dynstab {} — {}; V0 = {} m/s, h = {} m. Everything below is computed by the dynstab library from this one input; the same numbers are in the JSON at the end.</p></header>\n",
        r.dynstab_version,
        escape(name),
        escape(name),
        r.dynstab_version,
        escape(&r.aircraft.source),
        num(r.aircraft.condition.speed),
        num(r.aircraft.condition.altitude)
    );
    html.push_str("<nav id=\"toc\"><h2>Contents</h2><ol>\n");
    for (id, title) in SECTIONS {
        // Only a geometry input has a geometry section.
        if id == "geometry" && run.geometry.is_none() {
            continue;
        }
        let _ = writeln!(html, "<li><a href=\"#{id}\">{}</a></li>", escape(title));
    }
    html.push_str("</ol></nav>\n");
    // Every validity warning of every section, at the top where nobody misses it (the same
    // texts `modes`, `trim` and `simulate` print as `warning:` lines).
    if !r.warnings.is_empty() {
        let _ = writeln!(
            html,
            "<div id=\"validity-warnings\" data-warnings=\"{}\"><h2>Validity warnings</h2>",
            r.warnings.as_slice().len()
        );
        for w in r.warnings.as_slice() {
            let _ = writeln!(html, "<p class=\"warning\">warning: {}</p>", escape(w));
        }
        html.push_str("</div>\n");
    }
    for n in &r.notes {
        let _ = writeln!(html, "<p class=\"note\">{}</p>", escape(n));
    }

    geometry_section(&mut html, run)?;
    aircraft_section(&mut html, r);
    derivatives_section(&mut html, r);
    trim_section(&mut html, r);
    modes_section(&mut html, run)?;

    open_section(&mut html, "s-plane");
    push_figure(
        &mut html,
        "s-plane",
        &figures::s_plane(name, &r.modes.modes),
        "Eigenvalues (×) with constant-ζ rays and constant-ωn arcs; the second panel, when present, zooms on the slow modes near the origin.",
    )?;
    html.push_str("</section>\n");

    open_section(&mut html, "bode");
    html.push_str("<p>Magnitude in dB re 1 output unit per input unit (SI, rad); phase unwrapped continuously from the lowest frequency, the same values as <code>bode --csv</code> gives. The resonant peak is the largest local maximum of |G| strictly inside the frequency range (not the low-frequency asymptote); a channel whose |G| only falls from DC has none. About the level trim.</p>\n");
    for b in &r.bode {
        let d = &b.document;
        let (i, o) = (&d.transfer_function.input, &d.transfer_function.output);
        let peak = match b.resonant_peak {
            Some(p) => format!(
                "; resonant peak {} dB at {} rad/s ({} dB above the low-frequency gain)",
                num(p.magnitude_db),
                num(p.omega_rad_s),
                num(p.above_low_frequency_db)
            ),
            None => "; no resonant peak (|G| has no maximum inside the range)".to_string(),
        };
        push_wide_figure(
            &mut html,
            &format!("bode-{i}-{o}"),
            &bode_figure(name, b),
            &format!(
                "{i} → {o}: gain {}, {} poles, {} zeros{peak}",
                num(d.transfer_function.gain),
                d.transfer_function.poles.len(),
                d.transfer_function.zeros.len(),
            ),
        )?;
    }
    html.push_str("</section>\n");

    open_section(&mut html, "responses");
    html.push_str("<p>6-DOF responses from trim to a 3-2-1-1 on each axis (RK4, 0.01 s, quaternion attitude; curves thinned to about 500 points).</p>\n");
    let band = |i: usize| run.response_bands.get(i).and_then(Option::as_ref);
    for (i, (resp, traj)) in r
        .responses
        .iter()
        .zip(&run.response_trajectories)
        .enumerate()
    {
        let surface = resp
            .disturbance
            .trim_start_matches("input ")
            .split(':')
            .next()
            .unwrap_or("input");
        response_block(
            &mut html,
            &format!("response-{surface}"),
            name,
            resp,
            traj.as_ref(),
            band(i),
        )?;
    }
    html.push_str("</section>\n");

    open_section(&mut html, "gust");
    response_block(
        &mut html,
        "gust",
        name,
        &r.gust,
        run.gust_trajectory.as_ref(),
        band(r.responses.len()),
    )?;
    html.push_str("</section>\n");

    open_section(&mut html, "dutch-roll");
    match (&r.dutch_roll, &run.dutch_roll_response) {
        (Some(d), Some(response)) => {
            let _ = writeln!(
                html,
                "<p>2-DOF (β, r) model from the lateral linearization, 5 m/s crosswind step at t = 1 s: ωn = {} rad/s, ζ = {}; peak |β_air| {}° at {} s, peak |r| {}°/s, settling time {} s, log-decrement ζ {}.</p>",
                opt(d.model.natural_frequency_rad_s),
                opt(d.model.damping_ratio),
                num(d.metrics.peak_sideslip_rad.to_degrees()),
                num(d.metrics.peak_sideslip_time_s),
                num(d.metrics.peak_yaw_rate_rad_s.to_degrees()),
                opt(d.metrics.settling_time_s),
                opt(d.metrics.log_decrement_damping)
            );
            push_figure(
                &mut html,
                "dutch-roll",
                &figures::dutch_roll(name, response),
                "Sideslip (inertial, air-relative, gust) and yaw rate.",
            )?;
        }
        _ => {
            for n in r.notes.iter().filter(|n| n.starts_with("Dutch roll")) {
                let _ = writeln!(html, "<p class=\"flag\">{}</p>", escape(n));
            }
        }
    }
    html.push_str("</section>\n");

    records_section(&mut html, run)?;
    flight_section(&mut html, run)?;

    open_section(&mut html, "conventions");
    html.push_str(&markdown::to_html(CONVENTIONS));
    html.push_str("</section>\n");

    open_section(&mut html, "data");
    let json = serde_json::to_string(r).map_err(|e| Error::Plot(format!("report JSON: {e}")))?;
    // Inside <script>, only "</" could end the element early; "<\/" means the same in JSON.
    let json = json.replace("</", "<\\/");
    let _ = writeln!(
        html,
        "<p>The whole report document as JSON ({} bytes), for programs: the element <code>script#dynstab-data</code>.</p>\n<script type=\"application/json\" id=\"dynstab-data\">{json}</script>\n</section>",
        json.len()
    );
    html.push_str("</body>\n</html>\n");
    Ok(html)
}

/// Width of the page's content, px: the body's 1300 px less its 2 × 2 em padding (the wide
/// figures are drawn at it and scaled to the page by the CSS).
pub const PAGE_WIDTH_PX: u32 = 1240;

/// The report's Bode figure of one channel: magnitude and the unwrapped phase
/// ([`PhaseDisplay::Unwrapped`], the values `bode --csv` writes), stacked on the page width.
pub fn bode_figure(aircraft: &str, b: &BodeChannel) -> Figure {
    let tf = &b.document.transfer_function;
    let mut fig = figures::bode_with(
        aircraft,
        &tf.input,
        &tf.output,
        &b.document.response,
        PhaseDisplay::Unwrapped,
    );
    fig.panel_size = (PAGE_WIDTH_PX, 300);
    if let Some(band) = &b.document.band {
        // The band's phase is continuous and shifted to the nominal's unwrapped phase
        // (linear::frequency_bands), the display drawn here: no re-wrapping needed.
        let caption = figures::band_caption(
            band.percentiles,
            band.used,
            &[(band.failed, "failed"), (band.unstable, "unstable")],
        );
        fig.title = format!("{} (shaded: {caption})", fig.title);
        let w = &band.omega_rad_s;
        let bands = [&band.magnitude_db, &band.phase_deg];
        for (panel, values) in fig.panels.iter_mut().zip(bands) {
            panel
                .series
                .insert(0, Series::band(caption.clone(), w, &values[0], &values[2]));
        }
    }
    fig
}

/// One response of the report: its flags (failure, departure), and its figure and caption
/// when it has a history.
fn response_block(
    html: &mut String,
    figure_name: &str,
    aircraft: &str,
    run: &ResponseRun,
    trajectory: Option<&Trajectory>,
    band: Option<&TrajectoryBand>,
) -> Result<()> {
    for flag in run.flags() {
        let _ = writeln!(
            html,
            "<p class=\"flag\" data-flag=\"{figure_name}\">{}</p>",
            escape(&flag)
        );
    }
    if let (Some(summary), Some(t)) = (&run.summary, trajectory) {
        let mut fig = time_history::figure(&format!("{aircraft}: {}", run.disturbance), t);
        if let Some(b) = band {
            figures::add_trajectory_band(&mut fig, b);
        }
        push_figure(html, figure_name, &fig, &summary_caption(summary))?;
    }
    Ok(())
}

fn summary_caption(s: &SimulationSummary) -> String {
    let deg = f64::to_degrees;
    format!(
        "peak |α| {}°, |β| {}°, |p| {}, |q| {}, |r| {} °/s; final airspeed {} m/s, altitude {} m",
        num(deg(s.peak_alpha_rad)),
        num(deg(s.peak_beta_rad)),
        num(deg(s.peak_rates_rad_s[0])),
        num(deg(s.peak_rates_rad_s[1])),
        num(deg(s.peak_rates_rad_s[2])),
        num(s.final_airspeed_m_s),
        num(s.final_altitude_m)
    )
}

/// The identification of `--flight`: the estimates with their bounds, the fits, measured
/// against identified responses and the residuals.
fn flight_section(html: &mut String, run: &StabilityReportRun) -> Result<()> {
    open_section(html, "flight");
    let Some(outcome) = &run.flight else {
        html.push_str("<p>No flight record given (<code>--flight flight.csv</code> adds the identification of the derivatives from it: docs/identify.md).</p>\n</section>\n");
        return Ok(());
    };
    let d = &outcome.document;
    let _ = writeln!(
        html,
        "<p>{} from <code>{}</code>: {} samples over {} s, {} iterations. Standard errors are Cramér–Rao bounds (output error) or least-squares errors (equation error).</p>",
        escape(super::super::identify::method_name(d.method)),
        escape(&d.record.source),
        d.record.samples,
        num(d.record.duration_s),
        d.iterations
    );
    html.push_str("<table class=\"estimates\">\n<tr><th>parameter</th><th>estimate</th><th>std error</th><th>start</th></tr>\n");
    for name in &d.parameters {
        let e = &d.estimates[name];
        let _ = writeln!(
            html,
            "<tr data-estimate=\"{0}\"><td>{0}</td><td class=\"num\">{1}</td><td class=\"num\">{2}</td><td class=\"num\">{3}</td></tr>",
            escape(name),
            num(e.value),
            num(e.standard_error),
            num(e.a_priori)
        );
    }
    html.push_str("</table>\n<table class=\"fits\">\n<tr><th>output</th><th>R²</th><th>residual rms</th><th>unit</th><th>whiteness</th></tr>\n");
    for f in &d.fits {
        let _ = writeln!(
            html,
            "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td><td class=\"num\">{}</td></tr>",
            escape(&f.output),
            num(f.r_squared),
            num(f.residual_rms),
            escape(&f.unit),
            num(f.whiteness)
        );
    }
    html.push_str("</table>\n");
    for w in &d.warnings {
        let _ = writeln!(html, "<p class=\"flag\">{}</p>", escape(w));
    }
    push_figure(
        html,
        "flight-fit",
        &outcome.fit_figure(),
        "Measured (record) and identified model flown with the record's inputs.",
    )?;
    push_figure(
        html,
        "flight-residuals",
        &outcome.residual_figure(),
        "Residuals: measured minus identified model.",
    )?;
    html.push_str("</section>\n");
    Ok(())
}

fn records_section(html: &mut String, run: &StabilityReportRun) -> Result<()> {
    open_section(html, "records");
    if run.report.records.is_empty() {
        html.push_str("<p>No record given (<code>--record run.csv</code> adds the fit of a forced-oscillation record).</p>\n</section>\n");
        return Ok(());
    }
    for (k, (rec, table)) in run
        .report
        .records
        .iter()
        .zip(&run.record_tables)
        .enumerate()
    {
        let fit = &rec.fit;
        let _ = writeln!(
            html,
            "<h3>{}</h3>\n<p>forced {} oscillation, f = {} Hz, A = {}°, {} of {} complete cycles fitted; motion: {}. Units: in-phase {}, out-of-phase {}.</p>",
            escape(&rec.file),
            fit.axis.name(),
            num(fit.frequency_hz),
            num(fit.amplitude_deg),
            fit.cycles_used,
            fit.cycles_available,
            escape(&fit.motion),
            escape(&fit.units.in_phase),
            escape(&fit.units.out_of_phase)
        );
        html.push_str("<table class=\"fit\">\n<tr><th>derivative</th><th>least squares</th><th>std err</th><th>Fourier</th><th>R²</th></tr>\n");
        for c in fit.coefficients.values() {
            let _ = writeln!(
                html,
                "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td></td></tr>",
                escape(&c.in_phase_name),
                num(c.in_phase),
                num(c.stderr_in_phase),
                num(c.fourier_in_phase),
                num(c.r_squared),
                escape(&c.out_of_phase_name),
                num(c.out_of_phase),
                num(c.stderr_out_of_phase),
                num(c.fourier_out_of_phase)
            );
        }
        html.push_str("</table>\n");
        let _ = writeln!(
            html,
            "<p>Damping derivatives, nondimensional (per rad of the rate times {}/2V, with the aircraft's V0 = {} m/s and {} = {} m), beside the aircraft's own:</p>\n<table class=\"damping\">\n<tr><th>derivative</th><th>record</th><th>aircraft</th><th>aircraft's terms</th></tr>",
            if fit.axis == crate::estimate::forced::Axis::Pitch {
                "c"
            } else {
                "b"
            },
            num(rec.reference_speed_m_s),
            if fit.axis == crate::estimate::forced::Axis::Pitch {
                "c"
            } else {
                "b"
            },
            num(rec.reference_length_m)
        );
        for c in &rec.damping {
            let _ = writeln!(
                html,
                "<tr data-damping=\"{}\"><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td></tr>",
                escape(&c.name),
                escape(&c.name),
                num(c.fitted),
                opt(c.aircraft),
                escape(&c.aircraft_terms)
            );
        }
        html.push_str("</table>\n");
        for n in &fit.notes {
            let _ = writeln!(html, "<p class=\"note\">{}</p>", escape(n));
        }
        let record = ForcedRecord::from_table(table, fit.axis, run.record_angles[k], None)?;
        // The loops need the motion; it is the record's own column (checked by the fit).
        debug_assert_eq!(motion_angle(&record).len(), record.t.len());
        push_figure(
            html,
            &format!("record-{}-loops", k + 1),
            &figures::hysteresis_loops(&record, fit),
            "Hysteresis loops: coefficient against the motion angle; earlier cycles faint, the fitted cycles solid, the fitted linear model's ellipse.",
        )?;
        push_figure(
            html,
            &format!("record-{}-cycles", k + 1),
            &figures::per_cycle_convergence(fit),
            "Per-cycle convergence: the derivatives from each complete cycle alone against the cycle number, and the fitted value.",
        )?;
    }
    html.push_str("</section>\n");
    Ok(())
}
