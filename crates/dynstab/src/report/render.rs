//! Drawing a [`Figure`] to SVG or PNG with plotters, with an embedded font so that no system
//! font is needed. Compiled with the default `plot` feature.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::figure::{Figure, Panel, SeriesStyle};
use crate::error::{Error, Result};
use crate::io::csv_out;

/// DejaVu Sans (Bitstream Vera licence, see `assets/fonts/DejaVuSans-LICENSE.txt`).
static FONT: &[u8] = include_bytes!("../../../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() -> Result<()> {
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

    /// Writes the figure to a temporary file beside `path`, then renames it over `path`, so a
    /// failed drawing leaves no partial file; a `path` that is one of `inputs` is refused.
    pub fn save_unless_input(&self, path: &Path, inputs: &[&Path]) -> Result<()> {
        csv_out::refuse_overwriting_inputs(path, inputs)?;
        let temp = csv_out::temporary_beside(path)?;
        let drawn = self
            .draw_to(&temp, path)
            .and_then(|()| std::fs::rename(&temp, path).map_err(|e| Error::io(path, e)));
        if drawn.is_err() {
            // The temporary file may never have been created; nothing else to clean up.
            let _ = std::fs::remove_file(&temp);
        }
        drawn
    }

    /// Draws the figure into the file `target`, in the format of `path`'s extension (errors
    /// name `path`).
    fn draw_to(&self, target: &Path, path: &Path) -> Result<()> {
        register_font()?;
        if self.panels.is_empty() {
            return Err(Error::Plot("figure has no panels".into()));
        }
        let rows = self.panels.len().div_ceil(self.columns);
        let width = self.panel_size.0 * self.columns as u32;
        let height = self.panel_size.1 * rows as u32 + 40;
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("svg") => {
                let root = SVGBackend::new(target, (width, height)).into_drawing_area();
                self.draw(&root, rows)?;
                root.present().map_err(|e| plot_err(path, e))
            }
            Some("png") => {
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

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, rows: usize) -> Result<()> {
        let e = |err: DrawingAreaErrorKind<DB::ErrorType>| Error::Plot(err.to_string());
        root.fill(&WHITE).map_err(e)?;
        let (body_area, _) = {
            let title_area = root.titled(&self.title, ("sans-serif", 22)).map_err(e)?;
            (title_area, ())
        };
        let areas = body_area.split_evenly((rows, self.columns));
        for (panel, area) in self.panels.iter().zip(areas.iter()) {
            draw_panel(panel, area)?;
        }
        Ok(())
    }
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

/// Decimals that show tick labels of an axis spanning `span` without clutter.
fn decimals_for(span: f64) -> usize {
    let span = span.abs();
    if !span.is_finite() || span >= 50.0 {
        0
    } else if span >= 5.0 {
        1
    } else if span >= 0.5 {
        2
    } else {
        // One more decimal per decade below 0.5, capped at 8.
        (2.0 - span.log10().floor()).clamp(3.0, 8.0) as usize
    }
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
    let xs: Vec<f64> = panel
        .series
        .iter()
        .filter(|s| s.style != SeriesStyle::Guide)
        .flat_map(|s| s.x.iter().map(|&x| tx(x)))
        .collect();
    let ys: Vec<f64> = panel
        .series
        .iter()
        .filter(|s| s.style != SeriesStyle::Guide)
        .flat_map(|s| s.y.iter().copied())
        .collect();
    let (x0, x1) = panel
        .x_range
        .map(|(a, b)| (tx(a), tx(b)))
        .or_else(|| range_of(xs.iter()))
        .unwrap_or((0.0, 1.0));
    let (y0, y1) = panel
        .y_range
        .or_else(|| range_of(ys.iter()))
        .unwrap_or((-1.0, 1.0));

    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    let log_x = panel.log_x;
    let x_decimals = decimals_for(x1 - x0);
    let y_decimals = decimals_for(y1 - y0);
    let x_fmt = move |v: &f64| {
        if log_x {
            // Three significant figures, shortest form: 0.001, 0.05, 1, 20, 300.
            let value = 10f64.powf(*v);
            let magnitude = 10f64.powf(value.log10().floor() - 2.0);
            format!("{}", (value / magnitude).round() * magnitude)
        } else {
            format!("{v:.x_decimals$}")
        }
    };
    let y_fmt = move |v: &f64| format!("{v:.y_decimals$}");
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
    let mut any_label = false;
    for s in &panel.series {
        let points: Vec<(f64, f64)> =
            s.x.iter()
                .zip(&s.y)
                .map(|(&x, &y)| (tx(x), y))
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
        let colour = match s.style {
            SeriesStyle::Guide => RGBColor(190, 190, 190),
            SeriesStyle::Faint => RGBColor(200, 200, 220),
            _ => {
                let c = PALETTE[colour_index % PALETTE.len()];
                colour_index += 1;
                c
            }
        };
        let drawn = match s.style {
            SeriesStyle::Markers => chart
                .draw_series(
                    points
                        .iter()
                        .map(|&p| Cross::new(p, 5, colour.stroke_width(2))),
                )
                .map_err(e)?,
            SeriesStyle::Line => chart
                .draw_series(LineSeries::new(points, colour.stroke_width(2)))
                .map_err(e)?,
            SeriesStyle::Faint | SeriesStyle::Guide => chart
                .draw_series(LineSeries::new(points, colour.stroke_width(1)))
                .map_err(e)?,
        };
        if !s.label.is_empty() {
            any_label = true;
            drawn
                .label(s.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], colour));
        }
    }
    if any_label {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 12))
            .draw()
            .map_err(e)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::figure::Series;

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
