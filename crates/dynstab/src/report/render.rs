//! Drawing a [`Figure`] to SVG or PNG with plotters, with an embedded font so that no system
//! font is needed. Compiled with the default `plot` feature.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::figure::{Figure, Panel, Series, SeriesStyle, short_number};
use crate::error::{Error, Result};
use crate::files;

/// DejaVu Sans (Bitstream Vera licence, see `assets/fonts/DejaVuSans-LICENSE.txt`).
static FONT: &[u8] = include_bytes!("../../../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// Registers the embedded font with plotters once (every drawing of the `plot` feature calls
/// it first: the figures, the three-view's PNG).
pub(super) fn register_font() -> Result<()> {
    let mut ok = true;
    REGISTER.call_once(|| {
        ok = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_ok();
    });
    if ok {
        Ok(())
    } else {
        Err(Error::Plot("embedded font could not be registered".into()))
    }
}

impl Figure {
    /// Writes the figure; the format follows the extension (`.svg` or `.png`). The file is
    /// written atomically (see [`Figure::save_unless_input`]).
    pub fn save(&self, path: &Path) -> Result<()> {
        self.save_unless_input(path, &[])
    }

    /// Writes the figure to a temporary file, then renames it over `path` (following a link,
    /// keeping the permissions of a file it replaces; a device is written in place:
    /// [`files::write_by_path`]), so a failed drawing leaves no partial file; a `path` that is
    /// one of `inputs` is refused.
    pub fn save_unless_input(&self, path: &Path, inputs: &[&Path]) -> Result<()> {
        files::write_by_path(path, inputs, |temp| self.draw_to(temp, path))
    }

    /// Draws the figure into the file `target`, in the format of `path`'s extension (errors
    /// name `path`).
    fn draw_to(&self, target: &Path, path: &Path) -> Result<()> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("svg") => {
                let text = self.to_svg()?;
                std::fs::write(target, text).map_err(|e| Error::io(path, e))
            }
            Some("png") => {
                register_font()?;
                let (width, height, rows) = self.canvas()?;
                let root = BitMapBackend::new(target, (width, height)).into_drawing_area();
                self.draw(&root, rows)?;
                root.present().map_err(|e| plot_err(path, e))
            }
            _ => Err(Error::InvalidInput(format!(
                "plot file '{}' must end in .svg or .png",
                path.display()
            ))),
        }
    }

    /// The figure as SVG text (what `.svg` files hold; also inlined by the HTML report).
    ///
    /// The text is made renderer-neutral: plotters writes `opacity="1"` on every element,
    /// which ImageMagick's internal SVG renderer takes as a fill and so paints every
    /// `fill="none"` polyline as a black polygon; the attribute says nothing (1 is the SVG
    /// default) and is dropped. Rotated labels are written as `rotate(a x y)` with spaces,
    /// the one form every renderer parses.
    pub fn to_svg(&self) -> Result<String> {
        register_font()?;
        let (width, height, rows) = self.canvas()?;
        let mut text = String::new();
        {
            let root = SVGBackend::with_string(&mut text, (width, height)).into_drawing_area();
            self.draw(&root, rows)?;
            root.present()
                .map_err(|e| Error::Plot(format!("SVG drawing: {e}")))?;
        }
        Ok(renderer_neutral_svg(&text))
    }

    /// Width, height (pixels) and rows of the figure's canvas.
    fn canvas(&self) -> Result<(u32, u32, usize)> {
        if self.panels.is_empty() {
            return Err(Error::Plot("figure has no panels".into()));
        }
        let rows = self.panels.len().div_ceil(self.columns);
        let width = self.panel_size.0 * self.columns as u32;
        let height = self.panel_size.1 * rows as u32 + 40;
        Ok((width, height, rows))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, rows: usize) -> Result<()> {
        let e = |err: DrawingAreaErrorKind<DB::ErrorType>| Error::Plot(err.to_string());
        root.fill(&WHITE).map_err(e)?;
        let width = root.dim_in_pixel().0;
        let size = fitting_font_size(&self.title, width, 22.0);
        let body_area = root.titled(&self.title, ("sans-serif", size)).map_err(e)?;
        let areas = body_area.split_evenly((rows, self.columns));
        for (panel, area) in self.panels.iter().zip(areas.iter()) {
            draw_panel(panel, area)?;
        }
        Ok(())
    }
}

/// Drops the no-op `opacity="1"` attributes and writes `rotate(a, x, y)` as `rotate(a x y)`
/// (see [`Figure::to_svg`]).
fn renderer_neutral_svg(svg: &str) -> String {
    let mut out = svg.replace(" opacity=\"1\"", "");
    let mut from = 0;
    while let Some(start) = out[from..].find("rotate(") {
        let start = from + start;
        let Some(len) = out[start..].find(')') else {
            break;
        };
        let end = start + len;
        let args = out[start + 7..end].replace(", ", " ").replace(',', " ");
        out.replace_range(start + 7..end, &args);
        from = start + 7;
    }
    out
}

/// A font size no larger than `largest` at which `text` fits in `width` pixels (DejaVu Sans
/// averages about 0.6 em per character), never below 10 px.
fn fitting_font_size(text: &str, width: u32, largest: f64) -> f64 {
    let chars = text.chars().count().max(1) as f64;
    let fit = (width as f64 - 16.0) / (0.6 * chars);
    fit.clamp(10.0, largest).floor()
}

fn plot_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Plot(format!("{}: {e}", path.display()))
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// Finite data range with a margin; a flat range is widened so the axis is drawable.
fn range_of<'a>(values: impl Iterator<Item = &'a f64>) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in values {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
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

/// Tick label of `v` on a linear axis spanning `span`: enough decimals to tell ticks apart,
/// scientific notation when the numbers are very small or very large.
fn linear_tick(v: f64, span: f64) -> String {
    let span = span.abs();
    let magnitude = v.abs().max(span);
    if v == 0.0 || v.abs() < 1e-9 * span {
        return "0".into();
    }
    if !(1e-3..1e6).contains(&magnitude) {
        // Significant figures enough to resolve a tenth of the span.
        let digits = ((v.abs() / (0.1 * span)).log10().ceil().max(0.0) as usize + 1).min(6);
        return short_number(v, digits);
    }
    let decimals = if span >= 50.0 {
        0
    } else {
        // One more decimal per decade below 50: ticks 1/10 of the span apart stay distinct.
        (1.0 - (span / 5.0).log10().floor()).clamp(0.0, 8.0) as usize
    };
    let text = format!("{v:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// Tick label of 10^`exponent` on a log axis: three significant figures, shortest form.
fn log_tick(exponent: f64) -> String {
    short_number(10f64.powf(exponent), 3)
}

/// Where the legend goes: the corner whose box (a fraction `box_w` × `box_h` of the plot) holds
/// the fewest data points, and how much headroom (fraction of the y span to add on top) makes
/// that box empty when every corner has points in it.
fn legend_corner(points: &[(f64, f64)], box_w: f64, box_h: f64) -> (SeriesLabelPosition, f64) {
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let count = |right: bool, upper: bool| {
        points
            .iter()
            .filter(|(x, y)| {
                let in_x = if right { *x > 1.0 - box_w } else { *x < box_w };
                let in_y = if upper { *y > 1.0 - box_h } else { *y < box_h };
                in_x && in_y
            })
            .count()
    };
    let (fewest, position) = corners
        .into_iter()
        .map(|(pos, right, upper)| (count(right, upper), pos))
        .min_by_key(|c| c.0)
        .unwrap_or((0, SeriesLabelPosition::UpperRight));
    if fewest == 0 {
        return (position, 0.0);
    }
    // Every corner is crowded: raise the top so that the upper band holds no data.
    let position = if count(true, true) <= count(false, true) {
        SeriesLabelPosition::UpperRight
    } else {
        SeriesLabelPosition::UpperLeft
    };
    (position, box_h / (1.0 - box_h).max(0.2))
}

/// The distinct centres of a panel's cells or bars along one axis, sorted: each centre's
/// interval reaches halfway to its neighbours.
struct Centres(Vec<f64>);

impl Centres {
    fn new(values: impl Iterator<Item = f64>) -> Self {
        let mut v: Vec<f64> = values.collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        Centres(v)
    }

    /// The interval of the centre `x` (one of the centres): halfway to each neighbour, an end
    /// one as far out as in; a lone centre gets ±5 % of its magnitude (±0.5 at zero).
    fn around(&self, x: f64) -> (f64, f64) {
        let v = &self.0;
        let i = v.partition_point(|&c| c < x);
        let below = (i > 0).then(|| 0.5 * (x - v[i - 1]));
        let above = v.get(i + 1).map(|&c| 0.5 * (c - x));
        let lone = if x == 0.0 { 0.5 } else { 0.05 * x.abs() };
        let (lo, hi) = match (below, above) {
            (Some(b), Some(a)) => (b, a),
            (Some(b), None) => (b, b),
            (None, Some(a)) => (a, a),
            (None, None) => (lone, lone),
        };
        (x - lo, x + hi)
    }
}

/// The rectangles (opposite corners, in drawn coordinates) of every finite point of each
/// series: cells for [`SeriesStyle::Cells`], bars from 0 for [`SeriesStyle::Bars`], none for
/// the other styles; one list per series of the panel.
fn filled_rectangles(panel: &Panel, tx: &dyn Fn(f64) -> f64) -> Vec<Vec<[(f64, f64); 2]>> {
    let finite = |s: &Series| -> Vec<(f64, f64)> {
        s.x.iter()
            .zip(&s.y)
            .map(|(&x, &y)| (tx(x), y))
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .collect()
    };
    let of = |style: SeriesStyle| -> Vec<(f64, f64)> {
        panel
            .series
            .iter()
            .filter(|s| s.style == style)
            .flat_map(finite)
            .collect()
    };
    let (cells, bars) = (of(SeriesStyle::Cells), of(SeriesStyle::Bars));
    let cell_x = Centres::new(cells.iter().map(|p| p.0));
    let cell_y = Centres::new(cells.iter().map(|p| p.1));
    let bar_x = Centres::new(bars.iter().map(|p| p.0));
    panel
        .series
        .iter()
        .map(|s| match s.style {
            SeriesStyle::Cells => finite(s)
                .into_iter()
                .map(|(x, y)| {
                    let ((x0, x1), (y0, y1)) = (cell_x.around(x), cell_y.around(y));
                    [(x0, y0), (x1, y1)]
                })
                .collect(),
            SeriesStyle::Bars => finite(s)
                .into_iter()
                .map(|(x, y)| {
                    let (x0, x1) = bar_x.around(x);
                    [(x0, 0.0), (x1, y)]
                })
                .collect(),
            _ => Vec::new(),
        })
        .collect()
}

/// Opacity of a band's fill: light enough that the grid and the lines over it stay visible.
const BAND_OPACITY: f64 = 0.22;

/// Draws a [`SeriesStyle::Band`]: one filled polygon per NaN-separated run of its points, and
/// its legend entry (a filled square) on the first.
fn draw_band<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    s: &Series,
    colour: RGBColor,
    tx: &dyn Fn(f64) -> f64,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let mut polygons: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for (&x, &y) in s.x.iter().zip(&s.y) {
        let p = (tx(x), y);
        if p.0.is_finite() && p.1.is_finite() {
            if let Some(poly) = polygons.last_mut() {
                poly.push(p);
            }
        } else if polygons.last().is_some_and(|poly| !poly.is_empty()) {
            polygons.push(Vec::new());
        }
    }
    let fill = colour.mix(BAND_OPACITY).filled();
    let drawn = chart.draw_series(
        polygons
            .into_iter()
            .filter(|poly| poly.len() >= 3)
            .map(|poly| Polygon::new(poly, fill)),
    )?;
    if !s.label.is_empty() {
        drawn
            .label(s.label.clone())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 14, y + 5)], fill));
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(panel: &Panel, area: &DrawingArea<DB, Shift>) -> Result<()> {
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| Error::Plot(err.to_string());
    let tx = |x: f64| if panel.log_x { x.log10() } else { x };
    for s in &panel.series {
        if s.x.len() != s.y.len() {
            return Err(Error::Plot(format!(
                "series '{}' has {} x and {} y values",
                s.label,
                s.x.len(),
                s.y.len()
            )));
        }
        if panel.log_x && s.x.iter().any(|&x| x <= 0.0) {
            return Err(Error::Plot(format!(
                "series '{}' has non-positive x on a log axis",
                s.label
            )));
        }
    }
    let data: Vec<(f64, f64)> = panel
        .series
        .iter()
        .filter(|s| s.style != SeriesStyle::Guide)
        .flat_map(|s| s.x.iter().zip(&s.y).map(|(&x, &y)| (tx(x), y)))
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    let rectangles = filled_rectangles(panel, &tx);
    let mut data = data;
    data.extend(rectangles.iter().flatten().flat_map(|r| [r[0], r[1]]));
    let (x0, x1) = panel
        .x_range
        .map(|(a, b)| (tx(a), tx(b)))
        .or_else(|| range_of(data.iter().map(|p| &p.0)))
        .unwrap_or((0.0, 1.0));
    let (y0, mut y1) = panel
        .y_range
        .or_else(|| range_of(data.iter().map(|p| &p.1)))
        .unwrap_or((-1.0, 1.0));

    // The legend's box as a fraction of the plot area (12 px font, 18 px per entry).
    let labels: Vec<&str> = panel
        .series
        .iter()
        .filter(|s| !s.label.is_empty())
        .map(|s| s.label.as_str())
        .collect();
    let (plot_w, plot_h) = {
        let (w, h) = area.dim_in_pixel();
        ((w as f64 - 90.0).max(50.0), (h as f64 - 80.0).max(50.0))
    };
    let longest = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0) as f64;
    let box_w = ((longest * 7.0 + 44.0) / plot_w).min(0.9);
    let box_h = ((labels.len() as f64 * 18.0 + 12.0) / plot_h).min(0.9);
    let normalised: Vec<(f64, f64)> = data
        .iter()
        .map(|&(x, y)| ((x - x0) / (x1 - x0), (y - y0) / (y1 - y0)))
        .collect();
    let (legend_position, headroom) = if labels.is_empty() {
        (SeriesLabelPosition::UpperRight, 0.0)
    } else {
        legend_corner(&normalised, box_w, box_h)
    };
    if panel.y_range.is_none() {
        y1 += headroom * (y1 - y0);
    }

    let caption_size = fitting_font_size(&panel.title, area.dim_in_pixel().0, 16.0);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", caption_size))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    let log_x = panel.log_x;
    let (x_span, y_span) = (x1 - x0, y1 - y0);
    let x_fmt = move |v: &f64| {
        if log_x {
            log_tick(*v)
        } else {
            linear_tick(*v, x_span)
        }
    };
    let y_fmt = move |v: &f64| linear_tick(*v, y_span);
    chart
        .configure_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(("sans-serif", 12))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(e)?;

    let mut colour_index = 0;
    let mut previous = PALETTE[0];
    for (k, s) in panel.series.iter().enumerate() {
        let colour = match (s.colour, s.style) {
            (Some([r, g, b]), _) => RGBColor(r, g, b),
            (None, SeriesStyle::Guide) => RGBColor(190, 190, 190),
            (None, SeriesStyle::Faint) => RGBColor(200, 200, 220),
            (None, SeriesStyle::EndMarker) => previous,
            // The colour of the series after it, not used up (SeriesStyle::Band).
            (None, SeriesStyle::Band) => PALETTE[colour_index % PALETTE.len()],
            (None, _) => {
                let c = PALETTE[colour_index % PALETTE.len()];
                colour_index += 1;
                c
            }
        };
        if matches!(s.style, SeriesStyle::Line | SeriesStyle::Markers) {
            previous = colour;
        }
        if matches!(s.style, SeriesStyle::Cells | SeriesStyle::Bars) {
            let drawn = chart
                .draw_series(
                    rectangles[k]
                        .iter()
                        .map(|r| Rectangle::new(*r, colour.filled())),
                )
                .map_err(e)?;
            if !s.label.is_empty() {
                drawn.label(s.label.clone()).legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 14, y + 5)], colour.filled())
                });
            }
            // A white edge on top, so that neighbouring cells of one colour stay apart.
            chart
                .draw_series(
                    rectangles[k]
                        .iter()
                        .map(|r| Rectangle::new(*r, WHITE.stroke_width(1))),
                )
                .map_err(e)?;
            continue;
        }
        if s.style == SeriesStyle::Band {
            draw_band(&mut chart, s, colour, &tx).map_err(e)?;
            continue;
        }
        // A non-finite value breaks a line (a wrapped phase jumping by 360°): one segment per
        // finite run, the legend entry on the first.
        let mut segments: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for (&x, &y) in s.x.iter().zip(&s.y) {
            let p = (tx(x), y);
            if p.0.is_finite() && p.1.is_finite() {
                if let Some(seg) = segments.last_mut() {
                    seg.push(p);
                }
            } else if segments.last().is_some_and(|seg| !seg.is_empty()) {
                segments.push(Vec::new());
            }
        }
        let mut segments = segments.into_iter().filter(|seg| !seg.is_empty());
        let points = segments.next().unwrap_or_default();
        let rest: Vec<Vec<(f64, f64)>> = segments.collect();
        // The later runs first: the labelled series' handle borrows the chart.
        for run in rest {
            match s.style {
                SeriesStyle::Markers | SeriesStyle::EndMarker => chart
                    .draw_series(
                        run.iter()
                            .map(|&p| Cross::new(p, 5, colour.stroke_width(2))),
                    )
                    .map_err(e)?,
                SeriesStyle::Line => chart
                    .draw_series(LineSeries::new(run, colour.stroke_width(2)))
                    .map_err(e)?,
                // Cells and bars were drawn above.
                SeriesStyle::Faint
                | SeriesStyle::Guide
                | SeriesStyle::Cells
                | SeriesStyle::Bars
                | SeriesStyle::Band => chart
                    .draw_series(LineSeries::new(run, colour.stroke_width(1)))
                    .map_err(e)?,
            };
        }
        let drawn = match s.style {
            SeriesStyle::Markers | SeriesStyle::EndMarker => chart
                .draw_series(
                    points
                        .iter()
                        .map(|&p| Cross::new(p, 5, colour.stroke_width(2))),
                )
                .map_err(e)?,
            SeriesStyle::Line => chart
                .draw_series(LineSeries::new(points, colour.stroke_width(2)))
                .map_err(e)?,
            SeriesStyle::Faint
            | SeriesStyle::Guide
            | SeriesStyle::Cells
            | SeriesStyle::Bars
            | SeriesStyle::Band => chart
                .draw_series(LineSeries::new(points, colour.stroke_width(1)))
                .map_err(e)?,
        };
        if !s.label.is_empty() {
            let markers = matches!(s.style, SeriesStyle::Markers | SeriesStyle::EndMarker);
            drawn.label(s.label.clone()).legend(move |(x, y)| {
                // The legend shows what the plot shows: a × for markers, a stroke for lines.
                let glyph: DynElement<'static, DB, (i32, i32)> = if markers {
                    Cross::new((x + 8, y), 5, colour.stroke_width(2)).into_dyn()
                } else {
                    PathElement::new(vec![(x, y), (x + 16, y)], colour.stroke_width(2)).into_dyn()
                };
                glyph
            });
        }
    }
    for a in &panel.annotations {
        let (x, y) = (tx(a.x), a.y);
        if x.is_finite() && y.is_finite() && (x0..=x1).contains(&x) && (y0..=y1).contains(&y) {
            chart
                .draw_series(std::iter::once(Text::new(
                    a.text.clone(),
                    (x, y),
                    ("sans-serif", 11)
                        .into_font()
                        .color(&RGBColor(110, 110, 110)),
                )))
                .map_err(e)?;
        }
    }
    if !labels.is_empty() {
        chart
            .configure_series_labels()
            .position(legend_position)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .label_font(("sans-serif", 12))
            .draw()
            .map_err(e)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svg_and_png_are_written_and_bad_extension_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let panel = Panel::new("sine", "t [s]", "y [-]").with(Series::line(
            "sin",
            (0..50).map(|i| i as f64 * 0.1).collect(),
            (0..50).map(|i| (i as f64 * 0.1).sin()).collect(),
        ));
        let fig = Figure::new("test", vec![panel.clone(), panel], 2);
        let svg = dir.path().join("a.svg");
        fig.save(&svg).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.contains("<svg") && text.contains("sine"));
        let png = dir.path().join("a.png");
        fig.save(&png).unwrap();
        assert!(std::fs::metadata(&png).unwrap().len() > 1000);
        assert!(fig.save(&dir.path().join("a.jpg")).is_err());
        // Written through a temporary file that is renamed: nothing else is left in the folder.
        let mut names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        names.sort();
        assert_eq!(names, ["a.png", "a.svg"]);
        // A figure is never drawn over an input file.
        let err = fig.save_unless_input(&svg, &[&svg]).unwrap_err();
        assert!(err.to_string().contains("also an input file"), "{err}");
        assert!(std::fs::read_to_string(&svg).unwrap().contains("sine"));
    }

    #[test]
    fn cells_tile_an_uneven_grid_and_bars_fill_their_bins() {
        // Cells at x = 0, 1, 3 (two series: the intervals come from all cells of the panel).
        let panel = Panel::new("map", "x [m]", "y [m]")
            .with(
                Series::line("a", vec![0.0, 3.0], vec![10.0, 10.0])
                    .with_style(SeriesStyle::Cells)
                    .with_colour([10, 20, 30]),
            )
            .with(Series::line("b", vec![1.0], vec![20.0]).with_style(SeriesStyle::Cells))
            .with(Series::line("", vec![0.0, 1.0], vec![0.0, 1.0]));
        let r = filled_rectangles(&panel, &|x| x);
        assert_eq!(
            r[0],
            [[(-0.5, 5.0), (0.5, 15.0)], [(2.0, 5.0), (4.0, 15.0)]]
        );
        assert_eq!(r[1], [[(0.5, 15.0), (2.0, 25.0)]]);
        assert!(r[2].is_empty());
        // Bars at the centres of bins 0.5 wide: each bar fills its bin, from 0 to its count.
        let bars = Panel::new("h", "ζ [-]", "cases [count]").with(
            Series::line("", vec![0.25, 0.75, 1.25], vec![3.0, 0.0, 1.0])
                .with_style(SeriesStyle::Bars),
        );
        let r = filled_rectangles(&bars, &|x| x);
        assert_eq!(
            r[0],
            [
                [(0.0, 0.0), (0.5, 3.0)],
                [(0.5, 0.0), (1.0, 0.0)],
                [(1.0, 0.0), (1.5, 1.0)]
            ]
        );
        // Drawn: one filled rectangle per cell in its colour, and the legend's square.
        let svg = Figure::new("t", vec![panel], 1).to_svg().unwrap();
        assert_eq!(svg.matches("fill=\"#0A141E\"").count(), 3, "{svg}");
    }

    #[test]
    fn log_axis_rejects_non_positive_x() {
        let dir = tempfile::tempdir().unwrap();
        let mut panel =
            Panel::new("bode", "w", "dB").with(Series::line("", vec![0.0, 1.0], vec![1.0, 2.0]));
        panel.log_x = true;
        let fig = Figure::new("t", vec![panel], 1);
        assert!(fig.save(&dir.path().join("b.svg")).is_err());
        // The failed drawing left no file, partial or temporary.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
