//! Influence matrices stored in single precision, multiplied in double.
//!
//! A time step of the unsteady lattice streams its wake and bound-velocity matrices from
//! memory once (matrix–vector products: memory-bound), so storing their entries as `f32` halves
//! the step's cost. Each entry is rounded to 6·10⁻⁸ relative; the products accumulate in `f64`,
//! so a result carries about that relative error times the sum's cancellation, far below the
//! lattice's discretisation error (`tests/it/uvlm_far_wake.rs` compares with `f64` storage). The
//! factored bound matrix stays in `f64`: its solve amplifies rounding by the condition number.

use crate::{Error, Result};

/// A column-major `rows × cols` matrix of `f32` entries.
#[derive(Debug, Clone, PartialEq)]
pub struct CompactMatrix {
    data: Vec<f32>,
    rows: usize,
    cols: usize,
}

impl CompactMatrix {
    /// Rounds the column-major `f64` matrix `m` (`rows` rows) to single precision.
    pub fn from_f64(m: &[f64], rows: usize, what: &str) -> Result<CompactMatrix> {
        let mut data = Vec::new();
        data.try_reserve_exact(m.len()).map_err(|_| {
            Error::InvalidInput(format!(
                "cannot allocate {:.2} GiB for the {what}; reduce the panel counts",
                m.len() as f64 * 4.0 / 1073741824.0
            ))
        })?;
        data.extend(m.iter().map(|&x| x as f32));
        let cols = m.len().checked_div(rows).unwrap_or(0);
        Ok(CompactMatrix { data, rows, cols })
    }

    /// Rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// y = M x, accumulated in `f64` (`x.len()` = cols, `y.len()` = rows).
    pub fn mul(&self, x: &[f64], y: &mut [f64]) {
        y.fill(0.0);
        if self.rows == 0 {
            return;
        }
        pulp::Arch::new().dispatch(Product { m: self, x, y });
    }
}

/// y += M x as a pulp operation: `with_simd` is inlined into pulp's per-instruction-set entry
/// points, so the plain loops below are compiled (auto-vectorised) for AVX2/FMA where the
/// processor has it, chosen at run time.
struct Product<'a> {
    m: &'a CompactMatrix,
    x: &'a [f64],
    y: &'a mut [f64],
}

impl pulp::WithSimd for Product<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        let Product { m, x, y } = self;
        let rows = m.rows;
        // Four columns per pass over y: a quarter of y's traffic.
        let quads = m.data.chunks_exact(4 * rows).zip(x.chunks_exact(4));
        for (block, xs) in quads {
            let (c0, rest) = block.split_at(rows);
            let (c1, rest) = rest.split_at(rows);
            let (c2, c3) = rest.split_at(rows);
            let (x0, x1, x2, x3) = (xs[0], xs[1], xs[2], xs[3]);
            for ((((yi, a), b), c), d) in y.iter_mut().zip(c0).zip(c1).zip(c2).zip(c3) {
                *yi += x0 * f64::from(*a)
                    + x1 * f64::from(*b)
                    + x2 * f64::from(*c)
                    + x3 * f64::from(*d);
            }
        }
        let done = (x.len() / 4) * 4;
        for (col, xi) in m.data[done * rows..].chunks_exact(rows).zip(&x[done..]) {
            for (yi, a) in y.iter_mut().zip(col) {
                *yi += xi * f64::from(*a);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_product_equals_the_double_precision_one_to_single_rounding() {
        // 7 × 11: four-column passes plus a remainder of three.
        let (rows, cols) = (7, 11);
        let m: Vec<f64> = (0..rows * cols)
            .map(|k| ((k * 7919) % 101) as f64 / 17.0 - 3.0)
            .collect();
        let x: Vec<f64> = (0..cols).map(|j| 1.0 / (j as f64 + 1.5)).collect();
        let c = CompactMatrix::from_f64(&m, rows, "test").expect("small");
        let mut y = vec![0.0; rows];
        c.mul(&x, &mut y);
        for (i, yi) in y.iter().enumerate() {
            let exact: f64 = (0..cols).map(|j| m[j * rows + i] * x[j]).sum();
            let bound: f64 = (0..cols)
                .map(|j| (m[j * rows + i] * x[j]).abs())
                .sum::<f64>()
                * 1e-7;
            assert!((yi - exact).abs() <= bound, "row {i}: {yi} vs {exact}");
        }
        assert_eq!((c.rows(), c.cols()), (rows, cols));
    }
}
