//! The figure model: a [`Figure`] is a grid of [`Panel`]s, each with any number of [`Series`].
//! Every plot in dynstab (time histories, hysteresis loops, s-plane, Bode, sweeps) is built from
//! these three types, so the look is uniform; the drawing itself lives in one place
//! (`render`, behind the default `plot` feature). The output format follows the file extension:
//! `.svg` or `.png`.

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesStyle {
    /// Solid line in the series colour.
    Line,
    /// Thin, light line (used for earlier cycles under a highlighted one).
    Faint,
    /// Cross markers, no line (eigenvalues, measured points).
    Markers,
    /// Thin grey guide line (constant-ζ rays, constant-ωn circles).
    Guide,
    /// A × in the colour of the series before it (the end of a diverged run).
    EndMarker,
    /// A filled rectangle centred on each point: the cells of a map over two parameters. A cell
    /// reaches halfway to the nearest other x and y of the panel's cells (an end cell as far
    /// out as in), so a grid of any spacing is tiled without gaps or overlaps.
    Cells,
    /// A filled bar from 0 to each y, centred on its x and reaching halfway to the x of the
    /// panel's neighbouring bars (a histogram: bars at the bin centres fill the bins).
    Bars,
    /// A shaded area (a percentile band), drawn light and translucent in the colour of the
    /// series after it, which it does not use up (so a band and the nominal line drawn next
    /// share a colour). Its points are closed polygons, one per finite run, separated by a NaN
    /// point: build it with [`Series::band`].
    Band,
}

/// One curve or point set.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend entry; empty for none.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates, same length as `x`.
    pub y: Vec<f64>,
    /// Drawing style.
    pub style: SeriesStyle,
    /// Colour as RGB, instead of the palette's next (which is then not used up): a colour
    /// that means something (a flying-qualities level, a parameter's value).
    pub colour: Option<[u8; 3]>,
}

impl Series {
    /// A solid line.
    pub fn line(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            label: label.into(),
            x,
            y,
            style: SeriesStyle::Line,
            colour: None,
        }
    }

    /// A shaded band between `lower` and `upper` at the abscissae `x` ([`SeriesStyle::Band`]):
    /// each run of points where all three are finite becomes one polygon (along `lower`, back
    /// along `upper`), so a gap in the data is a gap in the band. Lengths beyond the shortest
    /// of the three are ignored.
    pub fn band(label: impl Into<String>, x: &[f64], lower: &[f64], upper: &[f64]) -> Self {
        let (mut xs, mut ys) = (Vec::new(), Vec::new());
        let mut run: Vec<(f64, f64, f64)> = Vec::new();
        let close = |run: &mut Vec<(f64, f64, f64)>, xs: &mut Vec<f64>, ys: &mut Vec<f64>| {
            if run.len() >= 2 {
                if !xs.is_empty() {
                    xs.push(f64::NAN);
                    ys.push(f64::NAN);
                }
                xs.extend(run.iter().map(|p| p.0).chain(run.iter().rev().map(|p| p.0)));
                ys.extend(run.iter().map(|p| p.1).chain(run.iter().rev().map(|p| p.2)));
            }
            run.clear();
        };
        for ((&xi, &lo), &hi) in x.iter().zip(lower).zip(upper) {
            if xi.is_finite() && lo.is_finite() && hi.is_finite() {
                run.push((xi, lo, hi));
            } else {
                close(&mut run, &mut xs, &mut ys);
            }
        }
        close(&mut run, &mut xs, &mut ys);
        Series {
            label: label.into(),
            x: xs,
            y: ys,
            style: SeriesStyle::Band,
            colour: None,
        }
    }

    /// Same data, another style.
    pub fn with_style(mut self, style: SeriesStyle) -> Self {
        self.style = style;
        self
    }

    /// Same data, drawn in the colour `rgb` (see [`Series::colour`]).
    pub fn with_colour(mut self, rgb: [u8; 3]) -> Self {
        self.colour = Some(rgb);
        self
    }
}

/// One chart in a figure.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Caption above the chart.
    pub title: String,
    /// Label of the x axis (with units).
    pub x_label: String,
    /// Label of the y axis (with units).
    pub y_label: String,
    /// Curves and point sets.
    pub series: Vec<Series>,
    /// Logarithmic x axis (Bode plots); all x must then be positive.
    pub log_x: bool,
    /// Force equal scaling of x and y ranges' centre on zero is not needed; when `Some`, these
    /// bounds replace the automatic x range.
    pub x_range: Option<(f64, f64)>,
    /// When `Some`, these bounds replace the automatic y range.
    pub y_range: Option<(f64, f64)>,
    /// Text placed at data coordinates (ζ and ωn labels of the s-plane, markers' notes).
    pub annotations: Vec<Annotation>,
}

/// A short text at a point of a panel, in data coordinates (x untransformed on a log axis).
#[derive(Debug, Clone, PartialEq)]
pub struct Annotation {
    /// Abscissa of the text's anchor (its left end, vertically centred).
    pub x: f64,
    /// Ordinate of the anchor.
    pub y: f64,
    /// The text.
    pub text: String,
}

impl Annotation {
    /// `text` anchored at (`x`, `y`).
    pub fn new(x: f64, y: f64, text: impl Into<String>) -> Self {
        Annotation {
            x,
            y,
            text: text.into(),
        }
    }
}

impl Panel {
    /// A panel with a title and axis labels and no series yet.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Panel::default()
        }
    }

    /// Adds a series (builder style).
    pub fn with(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Whether some non-guide series has a finite point that differs from its first one, i.e.
    /// the panel shows something that moves (empty panels are left out of figures).
    pub fn shows_variation(&self) -> bool {
        self.series
            .iter()
            .filter(|s| s.style != SeriesStyle::Guide)
            .any(|s| {
                let mut finite = s.y.iter().filter(|v| v.is_finite());
                let Some(first) = finite.next() else {
                    return false;
                };
                let scale = first.abs().max(1e-9);
                finite.any(|v| (v - first).abs() > 1e-9 * scale)
            })
    }
}

/// `value` with at most `significant` significant figures in its shortest decimal form
/// (`0.001`, `0.05`, `1`, `20`, `1.25e-05`), exactly representable forms only: the rounding is
/// done in decimal text, so `1e-4` prints as `0.0001`, never `0.00009999999999999999`.
pub fn short_number(value: f64, significant: usize) -> String {
    if !value.is_finite() {
        return format!("{value}");
    }
    if value == 0.0 {
        return "0".into();
    }
    let significant = significant.max(1);
    // Scientific text rounds correctly in decimal; re-parse it and print the shortest form.
    let rounded: f64 = format!("{value:.*e}", significant - 1)
        .parse()
        .unwrap_or(value);
    let magnitude = rounded.abs().log10().floor();
    if (-4.0..6.0).contains(&magnitude) {
        // `{}` prints the shortest text that parses back to `rounded`.
        let text = format!("{rounded}");
        if text.len() <= significant + 7 {
            return text;
        }
    }
    let mut text = format!("{rounded:.*e}", significant - 1);
    // Trim trailing zeros of the mantissa: 1.50e3 → 1.5e3.
    if let Some((mantissa, exponent)) = text.clone().split_once('e') {
        let mantissa = if mantissa.contains('.') {
            mantissa.trim_end_matches('0').trim_end_matches('.')
        } else {
            mantissa
        };
        text = format!("{mantissa}e{exponent}");
    }
    text
}

/// A grid of panels written to one file.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Title drawn at the top.
    pub title: String,
    /// The panels, filled row by row.
    pub panels: Vec<Panel>,
    /// Number of panel columns.
    pub columns: usize,
    /// Size of one panel in pixels (width, height).
    pub panel_size: (u32, u32),
}

impl Figure {
    /// A figure with the given title and panels in `columns` columns.
    pub fn new(title: impl Into<String>, panels: Vec<Panel>, columns: usize) -> Self {
        Figure {
            title: title.into(),
            panels,
            columns: columns.max(1),
            panel_size: (640, 360),
        }
    }
}
