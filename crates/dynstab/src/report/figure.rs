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
}

impl Series {
    /// A solid line.
    pub fn line(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            label: label.into(),
            x,
            y,
            style: SeriesStyle::Line,
        }
    }

    /// Same data, another style.
    pub fn with_style(mut self, style: SeriesStyle) -> Self {
        self.style = style;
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
