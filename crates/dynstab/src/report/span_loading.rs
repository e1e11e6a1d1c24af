//! The spanwise loading figure (`derivatives --plot`, the report's derivatives section): the
//! near-field strip loads of a lattice analysis per surface, as AVL's Trefftz-plot window shows
//! them, beside the elliptic loading of the same lift and span.
//!
//! A surface and its YDUPLICATE image ("Wing" and "Wing (mirror)") are one curve. The spanwise
//! coordinate is y for a surface that extends more in y than in z, z otherwise (a fin); lengths
//! are in the geometry's units. Two panels per surface: c·cn/c_ref (AVL's "c cl/cref", the
//! strip's chord times its normal-force coefficient over the reference chord) with the
//! elliptic comparison, and the strip lift coefficient cl.
//!
//! The elliptic comparison has the same integral ∫ c·cn/c_ref ds as the strips (the surface's
//! normal force) over the same extent: a whole ellipse for a surface that spans both sides of
//! its root (a mirrored wing), h·√(1 − (2(s − s_m)/b)²) with h = 4I/(πb); a half ellipse
//! peaking at the root for one that ends there (a centre-line fin, a single panel),
//! h·√(1 − ((s − s_root)/b)²) with h = 4I/(πb). These are the loadings of minimum induced drag
//! for the given lift and span of a planar wing (Prandtl), and of a fin on its reflection
//! plane.

use super::figure::{Figure, Panel, Series, SeriesStyle};
use crate::aero::vlm::StripLoad;

/// Points of each elliptic comparison curve.
const ELLIPSE_POINTS: usize = 81;

/// The spanwise coordinate a surface is drawn against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpanAxis {
    /// y, body axes (right positive): wings, tailplanes, V-tails below 45° dihedral.
    Y,
    /// z, body axes (down positive): fins.
    Z,
}

/// The strips of one surface (with its image) in spanwise order.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceLoading {
    /// Surface name (without " (mirror)").
    pub name: String,
    /// The coordinate `s` is measured along.
    pub axis: SpanAxis,
    /// Strip mid-span coordinate, geometry units, increasing.
    pub s: Vec<f64>,
    /// Each strip's width projected on the axis, geometry units.
    pub width: Vec<f64>,
    /// c·cn/c_ref of each strip.
    pub c_cl_over_cref: Vec<f64>,
    /// Strip lift coefficient cl.
    pub cl: Vec<f64>,
    /// The extent (first strip's outer edge, last strip's outer edge), geometry units.
    pub extent: (f64, f64),
    /// Whether the surface spans both sides of its root (whole ellipse) or ends at it.
    pub both_sides: bool,
}

impl SurfaceLoading {
    /// ∫ c·cn/c_ref ds over the strips (Σ value × projected width), geometry units.
    pub fn integral(&self) -> f64 {
        self.c_cl_over_cref
            .iter()
            .zip(&self.width)
            .map(|(v, w)| v * w)
            .sum()
    }

    /// The elliptic loading of the same integral and extent at `s` (module documentation).
    pub fn elliptic(&self, s: f64) -> f64 {
        let (lo, hi) = self.extent;
        let b = hi - lo;
        if b <= 0.0 {
            return 0.0;
        }
        let h = 4.0 * self.integral() / (std::f64::consts::PI * b);
        let eta = if self.both_sides {
            2.0 * (s - 0.5 * (lo + hi)) / b
        } else {
            // The root is the end nearer the body axis (|s| smaller).
            let root = if lo.abs() <= hi.abs() { lo } else { hi };
            (s - root) / b
        };
        h * (1.0 - eta * eta).max(0.0).sqrt()
    }
}

/// The strips of `loading` grouped by surface (an image with its surface), in spanwise order.
pub fn surfaces(loading: &[StripLoad]) -> Vec<SurfaceLoading> {
    let mut names: Vec<&str> = Vec::new();
    for l in loading {
        let base = base_name(&l.surface);
        if !names.contains(&base) {
            names.push(base);
        }
    }
    names
        .into_iter()
        .map(|name| {
            let strips: Vec<&StripLoad> = loading
                .iter()
                .filter(|l| base_name(&l.surface) == name)
                .collect();
            let mirrored = strips.iter().any(|l| l.surface.ends_with(MIRROR));
            surface_loading(name, &strips, mirrored)
        })
        .collect()
}

const MIRROR: &str = " (mirror)";

fn base_name(surface: &str) -> &str {
    surface.strip_suffix(MIRROR).unwrap_or(surface)
}

fn surface_loading(name: &str, strips: &[&StripLoad], mirrored: bool) -> SurfaceLoading {
    let range = |f: fn(&StripLoad) -> f64| {
        let (lo, hi) = strips
            .iter()
            .map(|l| f(l))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        hi - lo
    };
    let axis = if range(|l| l.z) > range(|l| l.y) {
        SpanAxis::Z
    } else {
        SpanAxis::Y
    };
    let coordinate = |l: &StripLoad| match axis {
        SpanAxis::Y => l.y,
        SpanAxis::Z => l.z,
    };
    let mut order: Vec<&StripLoad> = strips.to_vec();
    order.sort_by(|a, b| coordinate(a).total_cmp(&coordinate(b)));
    let s: Vec<f64> = order.iter().map(|l| coordinate(l)).collect();
    let width: Vec<f64> = (0..order.len())
        .map(|i| projected_width(&order, i, axis))
        .collect();
    let extent = match (s.first(), s.last(), width.first(), width.last()) {
        (Some(a), Some(b), Some(wa), Some(wb)) => (a - 0.5 * wa, b + 0.5 * wb),
        _ => (0.0, 0.0),
    };
    // A tolerance of a thousandth of the extent decides whether the root is inside the span.
    let tol = 1e-3 * (extent.1 - extent.0).abs();
    let both_sides = mirrored || (extent.0 < -tol && extent.1 > tol);
    SurfaceLoading {
        name: name.to_string(),
        axis,
        s,
        width,
        c_cl_over_cref: order.iter().map(|l| l.c_cl_over_cref).collect(),
        cl: order.iter().map(|l| l.cl).collect(),
        extent,
        both_sides,
    }
}

/// Strip `i`'s width (area / chord, measured in the y–z plane) projected on `axis`, the
/// direction taken from its neighbours' mid-points (the surface's local dihedral).
fn projected_width(order: &[&StripLoad], i: usize, axis: SpanAxis) -> f64 {
    let l = order[i];
    let width = if l.chord > 0.0 { l.area / l.chord } else { 0.0 };
    let (p, q) = match (i.checked_sub(1), order.get(i + 1)) {
        (_, Some(next)) if i == 0 || !mirrored_gap(order, i) => (l, *next),
        (Some(prev), _) => (order[prev], l),
        _ => return width,
    };
    let (dy, dz) = (q.y - p.y, q.z - p.z);
    let length = dy.hypot(dz);
    if length == 0.0 {
        return width;
    }
    let along = match axis {
        SpanAxis::Y => dy.abs(),
        SpanAxis::Z => dz.abs(),
    };
    width * along / length
}

/// Whether strips `i` and `i + 1` straddle the root of a mirrored pair (a V-tail's two halves
/// meet there with opposite slopes, so the neighbour across the root gives no direction).
fn mirrored_gap(order: &[&StripLoad], i: usize) -> bool {
    order
        .get(i + 1)
        .is_some_and(|next| order[i].surface != next.surface)
}

/// The figure: per surface, c·cn/c_ref with its elliptic comparison and cl, against the
/// spanwise coordinate.
pub fn figure(geometry: &str, loading: &[StripLoad]) -> Figure {
    let mut panels = Vec::new();
    for surface in surfaces(loading) {
        let axis = match surface.axis {
            SpanAxis::Y => "y (geometry units, right positive)",
            SpanAxis::Z => "z (geometry units, down positive)",
        };
        let (lo, hi) = surface.extent;
        let xs: Vec<f64> = (0..ELLIPSE_POINTS)
            .map(|k| lo + (hi - lo) * k as f64 / (ELLIPSE_POINTS - 1) as f64)
            .collect();
        let ellipse: Vec<f64> = xs.iter().map(|&s| surface.elliptic(s)).collect();
        panels.push(
            Panel::new(
                format!("{}: span loading", surface.name),
                axis,
                "c·cn/c_ref",
            )
            .with(Series::line(
                "strips (near field)",
                surface.s.clone(),
                surface.c_cl_over_cref.clone(),
            ))
            .with(
                Series::line("elliptic, same lift and span", xs, ellipse)
                    .with_style(SeriesStyle::Faint),
            ),
        );
        panels.push(
            Panel::new(
                format!("{}: strip lift coefficient", surface.name),
                axis,
                "cl",
            )
            .with(Series::line("cl", surface.s.clone(), surface.cl.clone())),
        );
    }
    Figure::new(format!("{geometry}: spanwise loading"), panels, 2)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strip(surface: &str, y: f64, z: f64, c_cl: f64) -> StripLoad {
        StripLoad {
            surface: surface.into(),
            y,
            z,
            chord: 1.0,
            area: 0.5,
            cl: c_cl,
            cd: 0.0,
            cn: c_cl,
            c_cl_over_cref: c_cl,
            circulation_c_cl_over_cref: c_cl,
        }
    }

    #[test]
    fn a_wing_and_its_image_are_one_whole_ellipse_of_the_same_integral() {
        // Strips 0.5 wide at y = ±0.25 … ±1.75: extent −2 … 2.
        let mut loading = Vec::new();
        for k in 0..4 {
            let y = 0.25 + 0.5 * k as f64;
            loading.push(strip("Wing", y, 0.0, 1.0));
            loading.push(strip("Wing (mirror)", -y, 0.0, 1.0));
        }
        let s = surfaces(&loading);
        assert_eq!(s.len(), 1);
        let w = &s[0];
        assert_eq!(w.axis, SpanAxis::Y);
        assert!(w.both_sides);
        assert_eq!(w.extent, (-2.0, 2.0));
        assert!((w.integral() - 4.0).abs() < 1e-15);
        // h = 4I/(πb) = 4/π at the centre, 0 at the tips, and ∫ over the ellipse = I.
        assert!((w.elliptic(0.0) - 4.0 / std::f64::consts::PI).abs() < 1e-15);
        assert_eq!(w.elliptic(2.0), 0.0);
        let n = 200_000;
        let area: f64 = (0..n)
            .map(|k| w.elliptic(-2.0 + 4.0 * (k as f64 + 0.5) / n as f64) * 4.0 / n as f64)
            .sum();
        assert!((area - 4.0).abs() < 1e-6, "{area}");
    }

    #[test]
    fn a_fin_is_drawn_against_z_as_a_half_ellipse_from_its_root() {
        let loading: Vec<StripLoad> = (0..4)
            .map(|k| strip("Fin", 0.0, -0.25 - 0.5 * k as f64, 0.5))
            .collect();
        let s = surfaces(&loading);
        let fin = &s[0];
        assert_eq!(fin.axis, SpanAxis::Z);
        assert!(!fin.both_sides);
        assert_eq!(fin.extent, (-2.0, 0.0));
        assert_eq!(fin.s, vec![-1.75, -1.25, -0.75, -0.25]);
        // Peak at the root z = 0: h = 4I/(πb) with I = 4 × 0.5 × 0.5 = 1, b = 2.
        assert!((fin.elliptic(0.0) - 2.0 / std::f64::consts::PI).abs() < 1e-15);
        assert_eq!(fin.elliptic(-2.0), 0.0);
    }

    #[test]
    fn a_dihedral_wing_projects_its_strip_widths_on_y() {
        // 30° dihedral: mid-points along (cos 30°, −sin 30°) · 0.5 k; width 0.5 along the surface.
        let (c, sn) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let loading: Vec<StripLoad> = (0..3)
            .map(|k| {
                let d = 0.25 + 0.5 * k as f64;
                strip("Wing", d * c, -d * sn, 1.0)
            })
            .collect();
        let w = &surfaces(&loading)[0];
        for width in &w.width {
            assert!((width - 0.5 * c).abs() < 1e-15);
        }
        assert!((w.extent.0 - 0.0).abs() < 1e-15 && (w.extent.1 - 1.5 * c).abs() < 1e-15);
        let figure = figure("test", &loading);
        assert_eq!(figure.panels.len(), 2);
        assert_eq!(figure.panels[0].series[0].y, vec![1.0; 3]);
    }
}
