//! Multilinear interpolation on rectilinear grids (aerodynamic and thrust tables).
//!
//! On a grid with breakpoints x⁽ᵏ⁾ per axis, the value at a point is the tensor-product linear
//! interpolation of the 2ᵈ surrounding grid values (exact on breakpoints, linear between them
//! along each axis). Outside the grid the point is clamped to the edge on each axis: the edge
//! value is held, and [`Interpolated::clamped`] says it happened.

use crate::error::{Error, Result};

/// Most axes a grid may have (evaluation uses fixed-size stack buffers, no allocation).
pub const MAX_AXES: usize = 6;

/// A value on a rectilinear grid with `values` in row-major order (last axis fastest).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    axes: Vec<Vec<f64>>,
    values: Vec<f64>,
}

/// The result of one interpolation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interpolated {
    /// The interpolated value.
    pub value: f64,
    /// Whether any coordinate lay outside its axis and was held at the edge.
    pub clamped: bool,
}

impl Grid {
    /// Builds a grid, checking breakpoints strictly increasing and finite, each axis with at
    /// least one breakpoint, at most [`MAX_AXES`] axes, and `values.len()` the product of the
    /// axis lengths with every value finite. `name` labels errors. An axis with a single
    /// breakpoint is constant along that axis.
    pub fn new(name: &str, axes: Vec<Vec<f64>>, values: Vec<f64>) -> Result<Grid> {
        if axes.len() > MAX_AXES {
            return Err(Error::InvalidInput(format!(
                "{name}: {} axes, at most {MAX_AXES} are supported",
                axes.len()
            )));
        }
        for (k, axis) in axes.iter().enumerate() {
            if axis.is_empty() {
                return Err(Error::InvalidInput(format!(
                    "{name}: axis {k} has no breakpoints"
                )));
            }
            if let Some(i) = axis.iter().position(|v| !v.is_finite()) {
                return Err(Error::InvalidInput(format!(
                    "{name}: axis {k} breakpoint {i} is not finite"
                )));
            }
            if let Some(i) = axis.windows(2).position(|w| w[1] <= w[0]) {
                return Err(Error::InvalidInput(format!(
                    "{name}: axis {k} breakpoints must be strictly increasing \
                     ({} then {} at positions {i}, {})",
                    axis[i],
                    axis[i + 1],
                    i + 1
                )));
            }
        }
        let expected: usize = axes.iter().map(Vec::len).product();
        if values.len() != expected {
            return Err(Error::InvalidInput(format!(
                "{name}: {} values for a grid of {} points ({})",
                values.len(),
                expected,
                axes.iter()
                    .map(|a| a.len().to_string())
                    .collect::<Vec<_>>()
                    .join(" × ")
            )));
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(Error::InvalidInput(format!(
                "{name}: value {i} is not finite"
            )));
        }
        Ok(Grid { axes, values })
    }

    /// Number of axes.
    pub fn dimension(&self) -> usize {
        self.axes.len()
    }

    /// Breakpoints of axis `k`.
    pub fn axis(&self, k: usize) -> &[f64] {
        &self.axes[k]
    }

    /// Values in row-major order.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The multilinear interpolant at `point` (`point.len()` must equal the dimension; extra
    /// coordinates are ignored, missing ones taken as the first breakpoint).
    #[inline]
    pub fn interpolate(&self, point: &[f64]) -> Interpolated {
        let d = self.axes.len();
        let mut lower = [0usize; MAX_AXES];
        let mut weight = [0.0f64; MAX_AXES];
        let mut stride = [0usize; MAX_AXES];
        let mut clamped = false;
        let mut s = 1;
        for k in (0..d).rev() {
            stride[k] = s;
            s *= self.axes[k].len();
        }
        for k in 0..d {
            let axis = &self.axes[k];
            let x = point.get(k).copied().unwrap_or(axis[0]);
            let (i, t, c) = locate(axis, x);
            lower[k] = i;
            weight[k] = t;
            clamped |= c;
        }
        let mut value = 0.0;
        // Sum over the 2ᵈ corners; a corner with zero weight is skipped (so a single-breakpoint
        // axis or an exact breakpoint never reads past the table).
        for corner in 0..(1usize << d) {
            let mut w = 1.0;
            let mut offset = 0;
            for k in 0..d {
                let upper = (corner >> k) & 1 == 1;
                let wk = if upper { weight[k] } else { 1.0 - weight[k] };
                if wk == 0.0 {
                    w = 0.0;
                    break;
                }
                w *= wk;
                offset += (lower[k] + usize::from(upper)) * stride[k];
            }
            if w != 0.0 {
                value += w * self.values[offset];
            }
        }
        Interpolated { value, clamped }
    }
}

/// Interval index i, fraction t ∈ [0, 1] with x = (1 − t)·a[i] + t·a[i+1], and whether x was
/// outside the axis (then clamped). A NaN coordinate is treated as outside (held at the lower
/// edge) so evaluation never panics.
#[inline]
fn locate(axis: &[f64], x: f64) -> (usize, f64, bool) {
    let n = axis.len();
    if n == 1 {
        return (0, 0.0, x != axis[0]);
    }
    if x.is_nan() || x <= axis[0] {
        return (0, 0.0, x.is_nan() || x < axis[0]);
    }
    if x >= axis[n - 1] {
        return (n - 2, 1.0, x > axis[n - 1]);
    }
    // First breakpoint above x (binary search); x is strictly inside (axis[0], axis[n-1]).
    let hi = axis.partition_point(|&a| a <= x);
    let i = hi - 1;
    (i, (x - axis[i]) / (axis[i + 1] - axis[i]), false)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bilinear() -> Grid {
        // f(x, y) = 1 + 2x + 3y + 4xy on x ∈ {0, 1, 3}, y ∈ {−1, 2}: bilinear, so reproduced
        // exactly everywhere inside.
        let xs = vec![0.0, 1.0, 3.0];
        let ys = vec![-1.0, 2.0];
        let f = |x: f64, y: f64| 1.0 + 2.0 * x + 3.0 * y + 4.0 * x * y;
        let values = xs
            .iter()
            .flat_map(|&x| ys.iter().map(move |&y| f(x, y)))
            .collect();
        Grid::new("test", vec![xs, ys], values).unwrap()
    }

    #[test]
    fn exact_on_breakpoints_and_linear_between() {
        let g = bilinear();
        let f = |x: f64, y: f64| 1.0 + 2.0 * x + 3.0 * y + 4.0 * x * y;
        for &x in &[0.0, 1.0, 3.0] {
            for &y in &[-1.0, 2.0] {
                let r = g.interpolate(&[x, y]);
                assert_eq!(r.value, f(x, y));
                assert!(!r.clamped);
            }
        }
        for &(x, y) in &[(0.5, 0.0), (2.2, 1.7), (0.01, -0.99)] {
            assert!((g.interpolate(&[x, y]).value - f(x, y)).abs() < 1e-13);
        }
        // Piecewise: between x = 1 and 3 a quadratic in x is replaced by its chord.
        let xs = vec![0.0, 1.0, 3.0];
        let q = Grid::new("q", vec![xs.clone()], xs.iter().map(|x| x * x).collect()).unwrap();
        assert!((q.interpolate(&[2.0]).value - 5.0).abs() < 1e-15);
    }

    #[test]
    fn outside_the_grid_the_edge_is_held_and_reported() {
        let g = bilinear();
        let edge = g.interpolate(&[3.0, 2.0]).value;
        let r = g.interpolate(&[10.0, 5.0]);
        assert_eq!(r.value, edge);
        assert!(r.clamped);
        let r = g.interpolate(&[f64::NAN, 2.0]);
        assert!(r.value.is_finite() && r.clamped);
    }

    #[test]
    fn bad_grids_are_refused_with_the_reason() {
        let e = Grid::new("CL", vec![vec![0.0, 0.0]], vec![1.0, 2.0]).unwrap_err();
        assert!(e.to_string().contains("strictly increasing"), "{e}");
        let e = Grid::new("CL", vec![vec![0.0, 1.0]], vec![1.0]).unwrap_err();
        assert!(e.to_string().contains("1 values for a grid of 2"), "{e}");
        let e = Grid::new("CL", vec![vec![0.0, 1.0]], vec![1.0, f64::NAN]).unwrap_err();
        assert!(e.to_string().contains("not finite"), "{e}");
    }
}
