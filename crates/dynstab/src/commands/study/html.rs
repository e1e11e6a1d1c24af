//! A study's results as one self-contained HTML page (`dynstab study … --html study.html`):
//! inline CSS and inline SVG figures drawn by the project's figure code ([`Figure::to_svg`],
//! the embedded DejaVu Sans), the stability report's style, no script and no external
//! reference. Compiled with the default `plot` feature.
//!
//! The page relies only on the column conventions of a study's [`StudyTable`]: `case`, the
//! parameter columns ([`PageInfo::parameters`]), `status` (`ok`/`error`), `error`, `warnings`,
//! the mode columns `{mode}.real_per_s`, `{mode}.imag_rad_s`, `{mode}.omega_n_rad_s`,
//! `{mode}.zeta`, `{mode}.level` for the modes of [`MODES`], and `worst_level`. A mode whose
//! columns are absent is left out; `case`, `status` and the parameters must be there.
//!
//! Sections, in order: the summary (cases, ok, failed, warnings); for each parameter, every
//! oscillatory mode's ωn and ζ against it with the MIL-F-8785C level boundaries of the page's
//! class and category; for a grid of two or more parameters, the worst level as a map over the
//! first two; the root locus of each mode as the first parameter moves; for Latin-hypercube and
//! Monte Carlo studies, each oscillatory mode's ζ histogram and the probability of each level;
//! the failed cases. Every figure is a `<figure class="plot" data-figure=NAME>` (names in
//! [`figure_names`]); the probability cells carry `data-mode`, `data-level`, `data-count` and
//! `data-total`; failed-case rows `data-case`.

use std::collections::HashMap;
use std::fmt::Write as _;

use super::table::StudyTable;
use crate::aircraft::{AircraftClass, FlightPhase};
use crate::commands::report::html::{STYLE, escape, num, push_figure};
use crate::error::{Error, Result};
use crate::flying_qualities::{self as fq, Level, LevelLimit};
use crate::report::figure::{Annotation, Figure, Panel, Series, SeriesStyle, short_number};

/// What the page says about the study beyond its table.
#[derive(Debug, Clone, PartialEq)]
pub struct PageInfo {
    /// Title of the page (the plan's name).
    pub title: String,
    /// The parameter columns, in the plan's order (the first two span the level map, the first
    /// moves the root locus).
    pub parameters: Vec<String>,
    /// The sampling: `grid`, `lhs` or `monte-carlo`.
    pub method: String,
    /// MIL-F-8785C airplane class of the level boundaries (`None`: none drawn).
    pub class: Option<AircraftClass>,
    /// Flight-phase category of the level boundaries (`None`: none drawn).
    pub category: Option<FlightPhase>,
    /// How the cases were drawn, for people (`500 Monte Carlo samples, seed 1`).
    pub samples_note: String,
}

/// The modes of a study's table: column prefix and name for people.
pub const MODES: [(&str, &str); 6] = [
    ("short_period", "short period"),
    ("phugoid", "phugoid"),
    ("dutch_roll", "Dutch roll"),
    ("roll", "roll"),
    ("spiral", "spiral"),
    ("roll_spiral", "roll-spiral"),
];

/// The second-order modes, whose ωn and ζ are plotted (roll and spiral are single real roots).
const OSCILLATORY: [&str; 4] = ["short_period", "phugoid", "dutch_roll", "roll_spiral"];

/// Most series of one panel told apart by the other parameters' values; past it, one scatter.
const MAX_GROUP_SERIES: usize = 6;

/// Most markers drawn in one panel (a 10,000-sample study would make a page of tens of
/// megabytes); past it, every k-th case is drawn and the caption says so.
const MAX_POINTS: usize = 2000;

/// Most rows of the failed-case table (the count of the others is given).
const MAX_FAILED_ROWS: usize = 500;

/// Most cells of the level map that get their level written in them.
const MAX_LABELLED_CELLS: usize = 200;

/// Colours (RGB) of the lines of the Level 1, 2 and 3 boundaries (a line shared by several
/// levels takes the best one's).
pub const BOUNDARY_COLOURS: [[u8; 3]; 3] = [[44, 160, 44], [230, 145, 0], [214, 39, 40]];

/// Colours (RGB) of the level map's cells: Levels 1, 2, 3, worse than 3, and no result.
pub const LEVEL_COLOURS: [[u8; 3]; 5] = [
    [120, 198, 121],
    [255, 221, 113],
    [253, 161, 84],
    [227, 74, 51],
    [189, 189, 189],
];

/// The names of the page's figures for `table` and `info`, in page order: `parameter-K` (K
/// from 1) for each parameter with a mode to plot, `level-map`, `root-locus`,
/// `zeta-histograms`, each only when it applies.
pub fn figure_names(table: &StudyTable, info: &PageInfo) -> Result<Vec<String>> {
    let study = Study::new(table, info)?;
    Ok(study.figures()?.into_iter().map(|f| f.name).collect())
}

/// The page of a study's results (see the module documentation). A table without `case`,
/// `status` or one of the parameter columns, or with columns of unequal length, is an error
/// naming the column; a level outside 1–4 is an error naming the column and case.
pub fn page(table: &StudyTable, info: &PageInfo) -> Result<String> {
    let study = Study::new(table, info)?;
    let figures = study.figures()?;
    let mut html = String::with_capacity(1 << 20);
    study.head(&mut html);
    study.summary(&mut html);
    let mut section = "";
    for f in &figures {
        if f.section != section {
            if !section.is_empty() {
                html.push_str("</section>\n");
            }
            section = f.section;
            open_section(&mut html, section);
        }
        push_figure(&mut html, &f.name, &f.figure, &f.caption)?;
        if f.name == "zeta-histograms" {
            study.probability_table(&mut html)?;
        }
    }
    if !section.is_empty() {
        html.push_str("</section>\n");
    }
    if study.sampled() && !figures.iter().any(|f| f.name == "zeta-histograms") {
        open_section(&mut html, "distribution");
        study.probability_table(&mut html)?;
        html.push_str("</section>\n");
    }
    study.failed_cases(&mut html);
    html.push_str("</body>\n</html>\n");
    Ok(html)
}

/// The page's sections: (id, title).
const SECTIONS: [(&str, &str); 6] = [
    ("summary", "Summary"),
    ("parameters", "Modes against each parameter"),
    ("level-map", "Level map"),
    ("root-locus", "Root locus"),
    ("distribution", "Distribution of the levels"),
    ("failed", "Failed cases"),
];

fn open_section(html: &mut String, id: &str) {
    let title = SECTIONS
        .iter()
        .find(|(i, _)| *i == id)
        .map_or(id, |(_, t)| t);
    let _ = write!(html, "<section id=\"{id}\">\n<h2>{}</h2>\n", escape(title));
}

/// One figure of the page with its section, name and caption.
struct PageFigure {
    section: &'static str,
    name: String,
    figure: Figure,
    caption: String,
}

/// A parameter column.
struct Parameter<'a> {
    name: &'a str,
    unit: &'a str,
    values: &'a [Option<f64>],
}

impl Parameter<'_> {
    /// Axis label: the name and its unit (`-` when the table gives none).
    fn label(&self) -> String {
        axis_label(self.name, self.unit)
    }
}

fn axis_label(name: &str, unit: &str) -> String {
    let unit = if unit.is_empty() { "-" } else { unit };
    format!("{name} ({unit})")
}

/// The study's table read by the conventions of the module documentation.
struct Study<'a> {
    table: &'a StudyTable,
    info: &'a PageInfo,
    cases: &'a [Option<i64>],
    ok: Vec<bool>,
    parameters: Vec<Parameter<'a>>,
}

/// A finite value (a NaN or infinity in a table is taken as missing: nothing non-finite is
/// drawn or printed).
fn finite(v: Option<f64>) -> Option<f64> {
    v.filter(|x| x.is_finite())
}

impl<'a> Study<'a> {
    /// Checks the columns the page needs and gathers them.
    fn new(table: &'a StudyTable, info: &'a PageInfo) -> Result<Self> {
        let rows = table.rows();
        if let Some(c) = table.columns.iter().find(|c| c.values.len() != rows) {
            return Err(Error::InvalidInput(format!(
                "study table: column '{}' has {} rows, the first column {rows}",
                c.name,
                c.values.len()
            )));
        }
        let missing = |name: &str, kind: &str| {
            Error::InvalidInput(format!(
                "study table: no {kind} column '{name}' (the page needs it)"
            ))
        };
        let cases = table
            .integer("case")
            .ok_or_else(|| missing("case", "integer"))?;
        let status = table
            .text("status")
            .ok_or_else(|| missing("status", "text"))?;
        let parameters = info
            .parameters
            .iter()
            .map(|name| {
                let column = table.column(name).ok_or_else(|| missing(name, "real"))?;
                let values = table.real(name).ok_or_else(|| missing(name, "real"))?;
                Ok(Parameter {
                    name,
                    unit: &column.unit,
                    values,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let study = Study {
            table,
            info,
            cases,
            ok: status.iter().map(|s| s == "ok").collect(),
            parameters,
        };
        study.check_levels()?;
        Ok(study)
    }

    /// Every level in the table is 1–4 (or missing).
    fn check_levels(&self) -> Result<()> {
        for name in MODES
            .iter()
            .map(|(m, _)| format!("{m}.level"))
            .chain(["worst_level".to_string()])
        {
            let Some(levels) = self.table.integer(&name) else {
                continue;
            };
            if let Some((i, l)) = levels
                .iter()
                .enumerate()
                .find_map(|(i, l)| l.filter(|l| !(1..=4).contains(l)).map(|l| (i, l)))
            {
                return Err(Error::InvalidInput(format!(
                    "study table: column '{name}', case {}: level {l} is not 1–4",
                    self.case(i)
                )));
            }
        }
        Ok(())
    }

    fn rows(&self) -> usize {
        self.ok.len()
    }

    fn ok_count(&self) -> usize {
        self.ok.iter().filter(|&&o| o).count()
    }

    /// The case number of row `i` (the row number when the cell is empty).
    fn case(&self, i: usize) -> i64 {
        self.cases[i].unwrap_or(i as i64)
    }

    /// A Latin-hypercube or Monte Carlo study (distributions, probabilities).
    fn sampled(&self) -> bool {
        matches!(self.info.method.as_str(), "lhs" | "monte-carlo")
    }

    fn real(&self, name: &str) -> Option<&'a [Option<f64>]> {
        self.table.real(name)
    }

    /// The ok rows where both `x` and `y` are finite, as (row, x, y).
    fn pairs(&self, x: &[Option<f64>], y: &[Option<f64>]) -> Vec<(usize, f64, f64)> {
        (0..self.rows())
            .filter(|&i| self.ok[i])
            .filter_map(|i| Some((i, finite(x[i])?, finite(y[i])?)))
            .collect()
    }

    /// The values of every parameter but `p` in row `i`, as a grouping key (exact bits).
    fn others_key(&self, p: usize, i: usize) -> Vec<Option<u64>> {
        self.parameters
            .iter()
            .enumerate()
            .filter(|(q, _)| *q != p)
            .map(|(_, q)| q.values[i].map(f64::to_bits))
            .collect()
    }

    /// "name = value, …" of the other parameters in row `i`.
    fn others_label(&self, p: usize, i: usize) -> String {
        self.parameters
            .iter()
            .enumerate()
            .filter(|(q, _)| *q != p)
            .map(|(_, q)| format!("{} = {}", q.name, q.values[i].map_or("—".into(), num)))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// `rows` grouped by the other parameters' values, in first-appearance order.
    fn groups(&self, p: usize, rows: &[usize]) -> Vec<Vec<usize>> {
        let mut index: HashMap<Vec<Option<u64>>, usize> = HashMap::new();
        let mut groups: Vec<Vec<usize>> = Vec::new();
        for &i in rows {
            let k = *index.entry(self.others_key(p, i)).or_insert_with(|| {
                groups.push(Vec::new());
                groups.len() - 1
            });
            groups[k].push(i);
        }
        groups
    }

    /// The oscillatory modes with a ζ or ωn value in some ok case.
    fn oscillatory_modes(&self) -> Vec<(&'static str, &'static str)> {
        MODES
            .iter()
            .filter(|(m, _)| OSCILLATORY.contains(m))
            .filter(|(m, _)| {
                [Quantity::Omega, Quantity::Zeta].iter().any(|q| {
                    self.real(&q.column(m)).is_some_and(|v| {
                        (0..self.rows()).any(|i| self.ok[i] && finite(v[i]).is_some())
                    })
                })
            })
            .copied()
            .collect()
    }

    // ------------------------------------------------------------------------------ text

    /// `<head>`, title and what the study is.
    fn head(&self, html: &mut String) {
        let info = self.info;
        let title = escape(&info.title);
        let _ = write!(
            html,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<meta name=\"generator\" content=\"dynstab {}\">\n<title>Design study: {title}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<header><h1>Design study: {title}</h1>\n",
            env!("CARGO_PKG_VERSION")
        );
        let fq = match (info.class, info.category) {
            (Some(c), Some(k)) => format!("MIL-F-8785C levels for class {c:?}, category {k:?}"),
            _ => "no MIL-F-8785C class and category given: no level boundaries drawn".into(),
        };
        let _ = writeln!(
            html,
            "<p>Sampling: {} — {}; {}.</p>",
            escape(&info.method),
            escape(&info.samples_note),
            escape(&fq)
        );
        html.push_str("<table class=\"parameters\">\n<tr><th>parameter</th><th>unit</th><th>smallest</th><th>largest</th></tr>\n");
        for p in &self.parameters {
            let values = p.values.iter().filter_map(|v| finite(*v));
            let lo = values.clone().fold(f64::INFINITY, f64::min);
            let hi = values.fold(f64::NEG_INFINITY, f64::max);
            let _ = writeln!(
                html,
                "<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>",
                escape(p.name),
                escape(if p.unit.is_empty() { "-" } else { p.unit }),
                num(lo),
                num(hi)
            );
        }
        html.push_str("</table>\n</header>\n");
    }

    /// Cases, ok, failed; the warnings with how many cases gave each.
    fn summary(&self, html: &mut String) {
        open_section(html, "summary");
        let (n, ok) = (self.rows(), self.ok_count());
        let failed = n - ok;
        let _ = writeln!(
            html,
            "<p class=\"summary\" data-cases=\"{n}\" data-ok=\"{ok}\" data-failed=\"{failed}\">{n} cases: {ok} ok, {failed} failed{}.</p>",
            if n > 0 {
                format!(" ({} %)", num(100.0 * failed as f64 / n as f64))
            } else {
                String::new()
            }
        );
        let mut warnings: Vec<(&str, usize)> = Vec::new();
        for w in self.table.text("warnings").unwrap_or_default() {
            for line in w.lines().map(str::trim).filter(|l| !l.is_empty()) {
                match warnings.iter_mut().find(|(t, _)| *t == line) {
                    Some(entry) => entry.1 += 1,
                    None => warnings.push((line, 1)),
                }
            }
        }
        if !warnings.is_empty() {
            warnings.sort_by_key(|w| std::cmp::Reverse(w.1));
            html.push_str("<table class=\"warnings\">\n<tr><th>warning</th><th>cases</th></tr>\n");
            for (text, count) in warnings.iter().take(20) {
                let _ = writeln!(
                    html,
                    "<tr><td class=\"warning\">{}</td><td class=\"num\">{count}</td></tr>",
                    escape(text)
                );
            }
            html.push_str("</table>\n");
        }
        html.push_str("</section>\n");
    }

    /// The failed cases: case, parameters, error.
    fn failed_cases(&self, html: &mut String) {
        open_section(html, "failed");
        let failed: Vec<usize> = (0..self.rows()).filter(|&i| !self.ok[i]).collect();
        if failed.is_empty() {
            html.push_str("<p>No case failed.</p>\n</section>\n");
            return;
        }
        let errors = self.table.text("error").unwrap_or_default();
        html.push_str("<table class=\"failed\">\n<tr><th>case</th>");
        for p in &self.parameters {
            let _ = write!(html, "<th>{}</th>", escape(&p.label()));
        }
        html.push_str("<th>error</th></tr>\n");
        for &i in failed.iter().take(MAX_FAILED_ROWS) {
            let case = self.case(i);
            let _ = write!(
                html,
                "<tr data-case=\"{case}\"><td class=\"num\">{case}</td>"
            );
            for p in &self.parameters {
                let _ = write!(
                    html,
                    "<td class=\"num\">{}</td>",
                    p.values[i].map_or("—".into(), |v| short_or_dash(v, 6))
                );
            }
            let error = errors.get(i).map_or("", String::as_str);
            let _ = writeln!(html, "<td>{}</td></tr>", escape(error));
        }
        html.push_str("</table>\n");
        if failed.len() > MAX_FAILED_ROWS {
            let _ = writeln!(
                html,
                "<p class=\"note\">and {} more failed cases (the results table lists them all).</p>",
                failed.len() - MAX_FAILED_ROWS
            );
        }
        html.push_str("</section>\n");
    }

    /// The probability of each level per mode and of the worst level, over all cases (a failed
    /// case is its own outcome, an ok case without the mode another); for Monte Carlo, the
    /// Wilson 95 % interval of P(Level 1).
    fn probability_table(&self, html: &mut String) -> Result<()> {
        let n = self.rows();
        if n == 0 {
            return Ok(());
        }
        let monte_carlo = self.info.method == "monte-carlo";
        html.push_str("<table class=\"level-probability\">\n<tr><th>mode</th><th class=\"level-1\">Level 1</th><th class=\"level-2\">Level 2</th><th class=\"level-3\">Level 3</th><th class=\"level-4\">worse than Level 3</th><th>no such mode</th><th>failed</th>");
        if monte_carlo {
            html.push_str("<th>P(Level 1), 95 % interval</th>");
        }
        html.push_str("</tr>\n");
        let rows = MODES
            .iter()
            .map(|(m, label)| (format!("{m}.level"), m.to_string(), label.to_string()))
            .chain([(
                "worst_level".to_string(),
                "worst".to_string(),
                "worst level".to_string(),
            )]);
        for (column, key, label) in rows {
            let Some(levels) = self.table.integer(&column) else {
                continue;
            };
            if !levels.iter().any(Option::is_some) {
                continue;
            }
            let mut counts = [0usize; 6];
            for (i, l) in levels.iter().enumerate() {
                let slot = match (self.ok[i], l) {
                    (false, _) => 5,
                    (true, None) => 4,
                    // Checked to be 1–4 in `check_levels`.
                    (true, Some(l)) => (*l as usize).clamp(1, 4) - 1,
                };
                counts[slot] += 1;
            }
            let _ = write!(html, "<tr data-mode=\"{key}\"><td>{}</td>", escape(&label));
            let names = ["1", "2", "3", "4", "absent", "failed"];
            for (slot, count) in counts.iter().enumerate() {
                let _ = write!(
                    html,
                    "<td class=\"num\" data-mode=\"{key}\" data-level=\"{}\" data-count=\"{count}\" data-total=\"{n}\">{} ({count}/{n})</td>",
                    names[slot],
                    short_number(*count as f64 / n as f64, 4)
                );
            }
            if monte_carlo {
                let (lo, hi) = wilson_interval(counts[0], n);
                let _ = write!(html, "<td class=\"num\">{} – {}</td>", num(lo), num(hi));
            }
            html.push_str("</tr>\n");
        }
        html.push_str("</table>\n");
        let _ = writeln!(
            html,
            "<p>Probabilities over all {n} cases: a failed case counts as “failed”, an ok case in which the mode does not appear (the roll-spiral oscillation replaces the roll and spiral roots) as “no such mode”.{}</p>",
            if monte_carlo {
                " The interval is Wilson's score interval for a binomial proportion (E. B. Wilson 1927), z = 1.96."
            } else {
                ""
            }
        );
        Ok(())
    }

    // --------------------------------------------------------------------------- figures

    /// Every figure of the page, in page order.
    fn figures(&self) -> Result<Vec<PageFigure>> {
        let mut figures = Vec::new();
        for p in 0..self.parameters.len() {
            figures.extend(self.parameter_figure(p));
        }
        figures.extend(self.level_map());
        figures.extend(self.root_locus());
        if self.sampled() {
            figures.extend(self.zeta_histograms());
        }
        Ok(figures)
    }

    /// ωn and ζ of each oscillatory mode against parameter `p`, with the level boundaries.
    fn parameter_figure(&self, p: usize) -> Option<PageFigure> {
        let param = &self.parameters[p];
        let mut panels = Vec::new();
        let mut thinned = false;
        let mut grouped = false;
        for (mode, mode_label) in self.oscillatory_modes() {
            for quantity in [Quantity::Omega, Quantity::Zeta] {
                let Some(y) = self.real(&quantity.column(mode)) else {
                    continue;
                };
                let points = self.pairs(param.values, y);
                if points.is_empty() {
                    continue;
                }
                let (points, step) = thin(points);
                thinned |= step > 1;
                let mut panel = Panel::new(
                    format!("{mode_label}: {}", quantity.symbol()),
                    param.label(),
                    quantity.label(),
                );
                let rows: Vec<usize> = points.iter().map(|t| t.0).collect();
                let groups = self.groups(p, &rows);
                if groups.len() > 1 && groups.len() <= MAX_GROUP_SERIES {
                    grouped = true;
                    for g in &groups {
                        let (xs, ys) = g
                            .iter()
                            .filter_map(|&i| Some((finite(param.values[i])?, finite(y[i])?)))
                            .unzip();
                        panel = panel.with(
                            Series::line(self.others_label(p, g[0]), xs, ys)
                                .with_style(SeriesStyle::Markers),
                        );
                    }
                } else {
                    let (xs, ys) = points.iter().map(|t| (t.1, t.2)).unzip();
                    panel = panel.with(Series::line("", xs, ys).with_style(SeriesStyle::Markers));
                }
                let limits = self.level_limits(mode, quantity);
                add_horizontal_boundaries(&mut panel, &points, &limits);
                panels.push(panel);
            }
        }
        if panels.is_empty() {
            return None;
        }
        let ok = self.ok_count();
        let mut caption = format!(
            "One × per ok case ({ok}){}{}. ",
            if grouped {
                "; one colour per combination of the other parameters' values"
            } else if self.parameters.len() > 1 {
                ", every value of the other parameters together"
            } else {
                ""
            },
            if thinned {
                format!("; at most {MAX_POINTS} drawn per panel (every k-th case)")
            } else {
                String::new()
            }
        );
        caption.push_str(&self.boundaries_caption());
        let mut figure = Figure::new(
            format!("{}: modes against {}", self.info.title, param.name),
            panels,
            2,
        );
        figure.panel_size = (600, 330);
        Some(PageFigure {
            section: "parameters",
            name: format!("parameter-{}", p + 1),
            figure,
            caption,
        })
    }

    /// The MIL-F-8785C limits drawn for `quantity` of `mode` (none without class and category,
    /// and none for the roll-spiral mode, whose limit is on ζωn).
    fn level_limits(&self, mode: &str, quantity: Quantity) -> Vec<LevelLimit> {
        let (Some(class), Some(category)) = (self.info.class, self.info.category) else {
            return Vec::new();
        };
        let minima = |column: usize| -> Vec<LevelLimit> {
            fq::dutch_roll_minima(class, category)
                .iter()
                .zip(Level::TABLE_ORDER)
                .map(|(row, level)| LevelLimit {
                    level,
                    min: row[column],
                    max: None,
                })
                .collect()
        };
        match (mode, quantity) {
            ("short_period", Quantity::Zeta) => fq::short_period_damping_limits(category),
            ("short_period", Quantity::Omega) => {
                fq::short_period_frequency_limits(class, category).unwrap_or_default()
            }
            ("phugoid", Quantity::Zeta) => fq::phugoid_damping_limits(),
            ("dutch_roll", Quantity::Zeta) => minima(0),
            ("dutch_roll", Quantity::Omega) => minima(2),
            _ => Vec::new(),
        }
    }

    /// What the boundary lines are, or why there are none.
    fn boundaries_caption(&self) -> String {
        match (self.info.class, self.info.category) {
            (Some(c), Some(k)) => format!(
                "Coloured lines: MIL-F-8785C level boundaries for class {c:?}, category {k:?} (inclusive limits; “L1 min” is Level 1's lower limit; green Level 1, amber Level 2, red Level 3) — short-period ζ (Table IV) and minimum ωn (Figures 1 and 3; none in category B), phugoid ζ (3.2.1.2), Dutch-roll ζ and ωn minima (Table VI). Not drawn: the CAP limits (they need n/α), the Dutch-roll ζωn minima and the roll-spiral ζωn minimum (3.3.1.4)."
            ),
            _ => "No level boundaries drawn: the study gives no aircraft class and flight-phase category.".into(),
        }
    }

    /// The worst level over the first two parameters of a grid, as coloured cells.
    fn level_map(&self) -> Option<PageFigure> {
        if self.info.method != "grid" || self.parameters.len() < 2 {
            return None;
        }
        let worst = self.table.integer("worst_level")?;
        let (px, py) = (&self.parameters[0], &self.parameters[1]);
        let mut cells: Vec<Cell> = Vec::new();
        let mut index: HashMap<(u64, u64), usize> = HashMap::new();
        for (i, &level) in worst.iter().enumerate() {
            let (Some(x), Some(y)) = (finite(px.values[i]), finite(py.values[i])) else {
                continue;
            };
            let k = *index.entry((x.to_bits(), y.to_bits())).or_insert_with(|| {
                cells.push(Cell::new(x, y));
                cells.len() - 1
            });
            cells[k].add(self.ok[i].then_some(level).flatten(), !self.ok[i]);
        }
        if cells.is_empty() {
            return None;
        }
        let mut panel = Panel::new(
            format!("worst level over {} and {}", px.name, py.name),
            px.label(),
            py.label(),
        );
        let names = [
            "Level 1",
            "Level 2",
            "Level 3",
            "worse than Level 3",
            "no result (failed)",
        ];
        for (slot, name) in names.iter().enumerate() {
            let (xs, ys): (Vec<f64>, Vec<f64>) = cells
                .iter()
                .filter(|c| c.slot() == slot)
                .map(|c| (c.x, c.y))
                .unzip();
            if !xs.is_empty() {
                panel = panel.with(
                    Series::line(*name, xs, ys)
                        .with_style(SeriesStyle::Cells)
                        .with_colour(LEVEL_COLOURS[slot]),
                );
            }
        }
        if cells.len() <= MAX_LABELLED_CELLS {
            for c in &cells {
                let text = if c.slot() == 4 {
                    "×".to_string()
                } else {
                    (c.slot() + 1).to_string()
                };
                panel.annotations.push(Annotation::new(c.x, c.y, text));
            }
        }
        let mixed = cells
            .iter()
            .filter(|c| c.failed > 0 && c.worst.is_some())
            .count();
        let mut caption = format!(
            "Worst level over every mode (worst_level) of the case at each ({}, {}); {} cells.",
            px.name,
            py.name,
            cells.len()
        );
        if self.parameters.len() > 2 {
            caption.push_str(" With more than two parameters, a cell shows the worst over the other parameters' values.");
        }
        if mixed > 0 {
            let _ = write!(
                caption,
                " {mixed} cells also hold failed cases (coloured by their ok cases)."
            );
        }
        caption.push_str(" Grey: every case of the cell failed.");
        let mut figure = Figure::new(format!("{}: level map", self.info.title), vec![panel], 1);
        figure.panel_size = (760, 520);
        Some(PageFigure {
            section: "level-map",
            name: "level-map".into(),
            figure,
            caption,
        })
    }

    /// Each mode's root (imag ≥ 0) in the s-plane as the first parameter moves: points coloured
    /// by its value, faint lines joining consecutive values where the other parameters are
    /// fixed.
    fn root_locus(&self) -> Option<PageFigure> {
        let p0 = self.parameters.first()?;
        let ok_values: Vec<f64> = (0..self.rows())
            .filter(|&i| self.ok[i])
            .filter_map(|i| finite(p0.values[i]))
            .collect();
        let bins = ColourBins::new(&ok_values, p0)?;
        let mut panels = Vec::new();
        let mut thinned = false;
        for (mode, mode_label) in MODES {
            let (Some(re), Some(im)) = (
                self.real(&format!("{mode}.real_per_s")),
                self.real(&format!("{mode}.imag_rad_s")),
            ) else {
                continue;
            };
            let points = self.pairs(re, im);
            let points: Vec<(usize, f64, f64)> = points
                .into_iter()
                .filter(|t| finite(p0.values[t.0]).is_some())
                .collect();
            if points.is_empty() {
                continue;
            }
            let (points, step) = thin(points);
            thinned |= step > 1;
            let mut panel = Panel::new(
                format!("{mode_label}: root as {} varies", p0.name),
                "real part σ (1/s)",
                "imaginary part ω (rad/s)",
            );
            let rows: Vec<usize> = points.iter().map(|t| t.0).collect();
            for mut g in self.groups(0, &rows) {
                if g.len() < 2 {
                    continue;
                }
                g.sort_by(|&a, &b| {
                    p0.values[a]
                        .unwrap_or(0.0)
                        .total_cmp(&p0.values[b].unwrap_or(0.0))
                });
                let (xs, ys) = g
                    .iter()
                    .map(|&i| (re[i].unwrap_or(0.0), im[i].unwrap_or(0.0)))
                    .unzip();
                panel = panel.with(Series::line("", xs, ys).with_style(SeriesStyle::Faint));
            }
            for (b, bin) in bins.bins.iter().enumerate() {
                let (xs, ys): (Vec<f64>, Vec<f64>) = points
                    .iter()
                    .filter(|t| finite(p0.values[t.0]).is_some_and(|v| bins.bin_of(v) == b))
                    .map(|t| (t.1, t.2))
                    .unzip();
                if !xs.is_empty() {
                    panel = panel.with(
                        Series::line(bin.label.clone(), xs, ys)
                            .with_style(SeriesStyle::Markers)
                            .with_colour(bin.colour),
                    );
                }
            }
            add_imaginary_axis(&mut panel, &points);
            panels.push(panel);
        }
        if panels.is_empty() {
            return None;
        }
        let columns = panels.len().min(3);
        let mut figure = Figure::new(
            format!("{}: root locus against {}", self.info.title, p0.name),
            panels,
            columns,
        );
        figure.panel_size = (460, 400);
        Some(PageFigure {
            section: "root-locus",
            name: "root-locus".into(),
            figure,
            caption: format!(
                "Each mode's root with ω ≥ 0 per ok case, coloured by {} (dark to light: smallest to largest); faint lines join consecutive values where the other parameters are the same; grey vertical line: the imaginary axis σ = 0 (right of it the mode diverges).{}",
                p0.name,
                if thinned {
                    format!(" At most {MAX_POINTS} cases drawn per panel (every k-th).")
                } else {
                    String::new()
                }
            ),
        })
    }

    /// Each oscillatory mode's ζ histogram over the ok cases, with the ζ level boundaries.
    fn zeta_histograms(&self) -> Option<PageFigure> {
        let mut panels = Vec::new();
        for (mode, mode_label) in self.oscillatory_modes() {
            let Some(z) = self.real(&Quantity::Zeta.column(mode)) else {
                continue;
            };
            let values: Vec<f64> = (0..self.rows())
                .filter(|&i| self.ok[i])
                .filter_map(|i| finite(z[i]))
                .collect();
            let Some(h) = Histogram::new(&values) else {
                continue;
            };
            let mut panel = Panel::new(
                format!("{mode_label}: ζ over {} ok cases", values.len()),
                Quantity::Zeta.label(),
                "cases (count)",
            )
            .with(
                Series::line(
                    "",
                    h.centres(),
                    h.counts.iter().map(|&c| c as f64).collect(),
                )
                .with_style(SeriesStyle::Bars),
            );
            let top = h.counts.iter().copied().max().unwrap_or(1) as f64;
            for b in boundary_lines(&self.level_limits(mode, Quantity::Zeta)) {
                if b.value >= h.lo && b.value <= h.hi {
                    panel = panel.with(b.line(vec![b.value; 2], vec![0.0, 1.05 * top]));
                    panel
                        .annotations
                        .push(Annotation::new(b.value, 1.02 * top, b.label));
                }
            }
            panels.push(panel);
        }
        if panels.is_empty() {
            return None;
        }
        let columns = panels.len().min(2);
        let mut figure = Figure::new(
            format!("{}: damping ratios", self.info.title),
            panels,
            columns,
        );
        figure.panel_size = (600, 320);
        Some(PageFigure {
            section: "distribution",
            name: "zeta-histograms".into(),
            figure,
            caption: format!(
                "Histograms of ζ (bins of equal width, √n of them within 5–30); the ζ level boundaries inside the range as lines. {}",
                self.boundaries_caption()
            ),
        })
    }
}

/// ωn or ζ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Quantity {
    Omega,
    Zeta,
}

impl Quantity {
    fn column(self, mode: &str) -> String {
        match self {
            Quantity::Omega => format!("{mode}.omega_n_rad_s"),
            Quantity::Zeta => format!("{mode}.zeta"),
        }
    }

    fn symbol(self) -> &'static str {
        match self {
            Quantity::Omega => "ωn",
            Quantity::Zeta => "ζ",
        }
    }

    fn label(self) -> &'static str {
        match self {
            Quantity::Omega => "natural frequency ωn (rad/s)",
            Quantity::Zeta => "damping ratio ζ (-)",
        }
    }
}

/// A cell of the level map: its centre, the worst level of its ok cases, its failed cases.
struct Cell {
    x: f64,
    y: f64,
    worst: Option<i64>,
    failed: usize,
}

impl Cell {
    fn new(x: f64, y: f64) -> Self {
        Cell {
            x,
            y,
            worst: None,
            failed: 0,
        }
    }

    fn add(&mut self, level: Option<i64>, failed: bool) {
        if let Some(l) = level {
            self.worst = Some(self.worst.map_or(l, |w| w.max(l)));
        }
        self.failed += usize::from(failed);
    }

    /// Index into [`LEVEL_COLOURS`]: the level less one, 4 for no result.
    fn slot(&self) -> usize {
        self.worst.map_or(4, |l| (l.clamp(1, 4) - 1) as usize)
    }
}

/// A number with `digits` significant figures, or a dash when not finite.
fn short_or_dash(v: f64, digits: usize) -> String {
    if v.is_finite() {
        short_number(v, digits)
    } else {
        "—".into()
    }
}

/// At most [`MAX_POINTS`] of `points` (every k-th), and k.
fn thin<T>(points: Vec<T>) -> (Vec<T>, usize) {
    let step = points.len().div_ceil(MAX_POINTS).max(1);
    if step == 1 {
        return (points, 1);
    }
    (points.into_iter().step_by(step).collect(), step)
}

/// One level boundary: its value, its label ("L1 min 0.35"; levels sharing a value share a
/// line, "L1/L2 max 2") and its colour (of the best level on it).
struct Boundary {
    value: f64,
    label: String,
    colour: [u8; 3],
}

impl Boundary {
    /// The boundary as a thin line through `xs`, `ys` in its colour.
    fn line(&self, xs: Vec<f64>, ys: Vec<f64>) -> Series {
        Series::line("", xs, ys)
            .with_style(SeriesStyle::Faint)
            .with_colour(self.colour)
    }
}

/// The boundaries of `limits`, sorted by value.
fn boundary_lines(limits: &[LevelLimit]) -> Vec<Boundary> {
    let mut lines: Vec<(f64, Vec<Level>, &str)> = Vec::new();
    for l in limits {
        for (bound, side) in [(l.min, "min"), (l.max, "max")] {
            let Some(v) = bound.filter(|v| v.is_finite()) else {
                continue;
            };
            match lines.iter_mut().find(|(w, _, s)| *w == v && *s == side) {
                Some(line) => line.1.push(l.level),
                None => lines.push((v, vec![l.level], side)),
            }
        }
    }
    lines.sort_by(|a, b| a.0.total_cmp(&b.0));
    lines
        .into_iter()
        .map(|(value, levels, side)| {
            let names: Vec<String> = levels.iter().map(|l| format!("L{l}")).collect();
            let best = levels
                .iter()
                .min()
                .map_or(0, |l| usize::from(l.number()) - 1);
            Boundary {
                value,
                label: format!("{} {side} {}", names.join("/"), short_number(value, 3)),
                colour: BOUNDARY_COLOURS[best.min(2)],
            }
        })
        .collect()
}

/// The level boundaries as horizontal lines across the data's x range, with their
/// labels; the y range covers the data and the boundaries.
fn add_horizontal_boundaries(
    panel: &mut Panel,
    points: &[(usize, f64, f64)],
    limits: &[LevelLimit],
) {
    let lines = boundary_lines(limits);
    let Some((x0, x1)) = padded_range(points.iter().map(|t| t.1)) else {
        return;
    };
    let Some((y0, y1)) = padded_range(
        points
            .iter()
            .map(|t| t.2)
            .chain(lines.iter().map(|l| l.value)),
    ) else {
        return;
    };
    for b in lines {
        panel.series.push(b.line(vec![x0, x1], vec![b.value; 2]));
        panel.annotations.push(Annotation::new(
            x0 + 0.01 * (x1 - x0),
            b.value + 0.02 * (y1 - y0),
            b.label,
        ));
    }
    panel.x_range = Some((x0, x1));
    panel.y_range = Some((y0, y1));
}

/// The imaginary axis as a grey line, when σ = 0 is within the roots' real range (padded).
fn add_imaginary_axis(panel: &mut Panel, points: &[(usize, f64, f64)]) {
    let (Some((x0, x1)), Some((y0, y1))) = (
        padded_range(points.iter().map(|t| t.1)),
        padded_range(points.iter().map(|t| t.2)),
    ) else {
        return;
    };
    if x0 <= 0.0 && x1 >= 0.0 {
        panel
            .series
            .push(Series::line("", vec![0.0, 0.0], vec![y0, y1]).with_style(SeriesStyle::Guide));
    }
}

/// The finite range of `values` with 5 % on each side (a flat range widened, as the renderer
/// does), or `None` without values.
fn padded_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return None;
    }
    let span = hi - lo;
    let pad = if span > 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        0.05 * span
    } else {
        0.5 * lo.abs().max(1e-3)
    };
    Some((lo - pad, hi + pad))
}

/// Equal-width bins of a set of values.
struct Histogram {
    lo: f64,
    hi: f64,
    counts: Vec<usize>,
}

impl Histogram {
    /// ⌈√n⌉ bins, within 5–30, over the values' range (widened when flat); `None` without
    /// values.
    fn new(values: &[f64]) -> Option<Self> {
        let (mut lo, mut hi) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        if !lo.is_finite() || !hi.is_finite() {
            return None;
        }
        if hi - lo <= 1e-12 * lo.abs().max(hi.abs()) {
            let pad = 0.05 * lo.abs().max(0.01);
            (lo, hi) = (lo - pad, hi + pad);
        }
        let bins = ((values.len() as f64).sqrt().ceil() as usize).clamp(5, 30);
        let mut counts = vec![0usize; bins];
        for &v in values {
            let k = (((v - lo) / (hi - lo)) * bins as f64).floor();
            // The largest value falls on the upper edge: it belongs to the last bin.
            counts[(k.max(0.0) as usize).min(bins - 1)] += 1;
        }
        Some(Histogram { lo, hi, counts })
    }

    fn centres(&self) -> Vec<f64> {
        let w = (self.hi - self.lo) / self.counts.len() as f64;
        (0..self.counts.len())
            .map(|k| self.lo + (k as f64 + 0.5) * w)
            .collect()
    }
}

/// One colour bin of the root locus: the label and the colour of its points.
struct ColourBin {
    label: String,
    colour: [u8; 3],
}

/// The first parameter's values split into colour bins: one per value when there are at most
/// eight distinct values (a grid), else six of equal width.
struct ColourBins {
    /// Distinct values (one bin each), or empty for equal-width bins.
    values: Vec<f64>,
    lo: f64,
    hi: f64,
    bins: Vec<ColourBin>,
}

impl ColourBins {
    fn new(values: &[f64], p: &Parameter<'_>) -> Option<Self> {
        let mut distinct: Vec<f64> = values.to_vec();
        distinct.sort_by(f64::total_cmp);
        distinct.dedup();
        let (&lo, &hi) = (distinct.first()?, distinct.last()?);
        let unit = if p.unit.is_empty() || p.unit == "-" {
            String::new()
        } else {
            format!(" {}", p.unit)
        };
        let (values, labels): (Vec<f64>, Vec<String>) = if distinct.len() <= 8 {
            let labels = distinct
                .iter()
                .map(|v| format!("{} = {}{unit}", p.name, short_number(*v, 4)))
                .collect();
            (distinct, labels)
        } else {
            let w = (hi - lo) / 6.0;
            let labels = (0..6)
                .map(|k| {
                    let (a, b) = (lo + k as f64 * w, lo + (k + 1) as f64 * w);
                    format!("{} – {}{unit}", short_number(a, 3), short_number(b, 3))
                })
                .collect();
            (Vec::new(), labels)
        };
        let n = labels.len();
        let bins = labels
            .into_iter()
            .enumerate()
            .map(|(k, label)| ColourBin {
                label,
                // Up to 0.85 of the map: its last, light yellow stretch is faint on white.
                colour: sequential_colour(
                    0.85 * if n > 1 {
                        k as f64 / (n - 1) as f64
                    } else {
                        0.5
                    },
                ),
            })
            .collect();
        Some(ColourBins {
            values,
            lo,
            hi,
            bins,
        })
    }

    /// The bin of value `v`.
    fn bin_of(&self, v: f64) -> usize {
        if !self.values.is_empty() {
            return self
                .values
                .partition_point(|&c| c < v)
                .min(self.values.len() - 1);
        }
        let k = ((v - self.lo) / (self.hi - self.lo) * 6.0).floor();
        (k.max(0.0) as usize).min(5)
    }
}

/// A colour of a sequential map, dark purple (t = 0) through blue and green to yellow (t = 1):
/// linear between five stops of matplotlib's viridis (perceptually ordered, readable in grey).
fn sequential_colour(t: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let s = t.clamp(0.0, 1.0) * 4.0;
    let k = (s.floor() as usize).min(3);
    let f = s - k as f64;
    let mix = |j: usize| (STOPS[k][j] + f * (STOPS[k + 1][j] - STOPS[k][j])).round() as u8;
    [mix(0), mix(1), mix(2)]
}

/// Wilson's score interval for `k` successes in `n` trials at 95 % (z = 1.959964):
/// (p̂ + z²/2n ± z √(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n) (E. B. Wilson, JASA 22, 1927).
fn wilson_interval(k: usize, n: usize) -> (f64, f64) {
    let z = 1.959_964;
    let (k, n) = (k as f64, n.max(1) as f64);
    let p = k / n;
    let z2 = z * z;
    let centre = p + z2 / (2.0 * n);
    let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    let d = 1.0 + z2 / n;
    (
        ((centre - half) / d).max(0.0),
        ((centre + half) / d).min(1.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boundaries_merge_shared_values_and_name_their_levels() {
        // Category B short period: L1 0.30–2.00, L2 0.20–2.00, L3 ≥ 0.15.
        let lines = boundary_lines(&fq::short_period_damping_limits(FlightPhase::B));
        let labels: Vec<&str> = lines.iter().map(|l| l.label.as_str()).collect();
        assert_eq!(
            labels,
            ["L3 min 0.15", "L2 min 0.2", "L1 min 0.3", "L1/L2 max 2"]
        );
        // A shared line takes the best level's colour.
        let colours: Vec<[u8; 3]> = lines.iter().map(|l| l.colour).collect();
        assert_eq!(
            colours,
            [
                BOUNDARY_COLOURS[2],
                BOUNDARY_COLOURS[1],
                BOUNDARY_COLOURS[0],
                BOUNDARY_COLOURS[0]
            ]
        );
    }

    #[test]
    fn histogram_counts_every_value_once_and_wilson_matches_a_hand_value() {
        let values: Vec<f64> = (0..100).map(|i| i as f64 / 99.0).collect();
        let h = Histogram::new(&values).unwrap();
        assert_eq!(h.counts.len(), 10);
        assert_eq!(h.counts.iter().sum::<usize>(), 100);
        assert!(h.counts.iter().all(|&c| c == 10), "{:?}", h.counts);
        // k = 50 of n = 100: p̂ = 0.5, interval 0.5 ± 0.0960 / 1.0384 ... = (0.4038, 0.5962).
        let (lo, hi) = wilson_interval(50, 100);
        assert!(
            (lo - 0.403_831).abs() < 1e-5 && (hi - 0.596_169).abs() < 1e-5,
            "{lo} {hi}"
        );
        assert_eq!(wilson_interval(0, 10).0, 0.0);
        assert_eq!(sequential_colour(0.0), [68, 1, 84]);
        assert_eq!(sequential_colour(1.0), [253, 231, 37]);
    }
}
