//! The dense linear system: influence matrix, one LU factorisation, many right-hand sides.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::perm::PermRef;
use faer::{MatMut, MatRef, Par};
use rayon::prelude::*;

use super::influence::{Compressibility, Horseshoe, Leg};
use crate::geometry::lattice::{Lattice, Vec3};
use crate::{Error, Result};

/// Bytes the solver needs for `n` vortices and `k` right-hand sides: the n×n matrix (factored in
/// place), the right-hand sides and solutions, and the 3-component velocities at the bound legs.
pub fn memory_estimate(n: usize, k: usize) -> u128 {
    let (n, k) = (n as u128, k as u128);
    8 * n * n + 8 * n * k * 5 + 64 * n
}

/// Memory currently available to this process (Linux `MemAvailable`), bytes.
pub fn available_memory() -> Option<u128> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u128 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Refuses a lattice whose system would not fit in `limit` bytes (or the available memory).
pub fn check_memory(n: usize, k: usize, limit: Option<u128>) -> Result<()> {
    let need = memory_estimate(n, k);
    let have = limit.or_else(available_memory);
    if let Some(have) = have
        && need > have
    {
        return Err(Error::InvalidInput(format!(
            "a lattice of {n} vortices needs about {:.2} GiB for its dense influence matrix and solutions, \
                 but only {:.2} GiB is available; reduce the panel counts (Nchord, Nspan)",
            need as f64 / 1073741824.0,
            have as f64 / 1073741824.0
        )));
    }
    Ok(())
}

/// Fills an `n × n` column-major buffer with the normal-wash influence coefficients
/// A_ij = v_j(cp_i)·n_i of unit horseshoe j at control point i, in parallel over columns.
/// Returns an error naming the panels if a control point lies on a vortex.
pub fn influence_matrix(
    lattice: &Lattice,
    wake: &Vec3,
    comp: Compressibility,
    data: &mut [f64],
) -> Result<()> {
    let n = lattice.len();
    let tol = 1e-7 * lattice.typical_width;
    let tol2 = tol * tol;
    let cps: Vec<Vec3> = lattice
        .panels
        .iter()
        .map(|p| comp.stretch(&p.control_point))
        .collect();
    let normals: Vec<Vec3> = lattice.panels.iter().map(|p| p.normal).collect();
    let bad = data
        .par_chunks_mut(n)
        .enumerate()
        .map(|(j, col)| {
            let pj = &lattice.panels[j];
            let hs = Horseshoe {
                a: comp.stretch(&pj.a),
                b: comp.stretch(&pj.b),
            };
            let mut bad = None;
            for (i, out) in col.iter_mut().enumerate() {
                match hs.velocity(&cps[i], wake, tol2, true) {
                    Ok(v) => *out = comp.velocity(v).dot(&normals[i]),
                    Err(leg) => {
                        *out = 0.0;
                        bad.get_or_insert((i, j, leg));
                    }
                }
            }
            bad
        })
        .reduce(|| None, |a, b| a.or(b));
    if let Some((i, j, leg)) = bad {
        let name = |k: usize| {
            let s = &lattice.strips[lattice.panels[k].strip];
            format!(
                "panel {} of surface '{}'",
                k + 1,
                lattice.surfaces[s.surface].name
            )
        };
        let which = match leg {
            Leg::Bound => "bound",
            Leg::Trailing => "trailing",
        };
        let cp = lattice.panels[i].control_point;
        return Err(Error::InvalidInput(format!(
            "the control point of {} at ({:.6}, {:.6}, {:.6}) lies on the {which} vortex of {}: \
             offset the surfaces or change the spanwise panel counts",
            name(i),
            cp.x,
            cp.y,
            cp.z,
            name(j)
        )));
    }
    Ok(())
}

/// An LU factorisation with partial pivoting, computed in place.
pub struct Factored {
    lu: Vec<f64>,
    n: usize,
    fwd: Vec<usize>,
    bwd: Vec<usize>,
    par: Par,
}

fn par_for(threads: usize) -> Par {
    if threads == 1 {
        Par::Seq
    } else {
        Par::rayon(threads)
    }
}

impl Factored {
    /// Factors the `n × n` column-major matrix `data` in place (faer's blocked partial-pivoting
    /// LU). `threads` = 0 uses every rayon thread, 1 runs sequentially.
    pub fn new(mut data: Vec<f64>, n: usize, threads: usize) -> Result<Factored> {
        let par = par_for(threads);
        let mut fwd = vec![0usize; n];
        let mut bwd = vec![0usize; n];
        {
            let a = MatMut::from_column_major_slice_mut(&mut data, n, n);
            let mut mem = MemBuffer::new(factor::lu_in_place_scratch::<usize, f64>(
                n,
                n,
                par,
                Default::default(),
            ));
            factor::lu_in_place(
                a,
                &mut fwd,
                &mut bwd,
                par,
                MemStack::new(&mut mem),
                Default::default(),
            );
        }
        // A singular lattice (e.g. two coincident panels) shows as a zero or tiny pivot.
        let lu = MatRef::from_column_major_slice(&data, n, n);
        let mut dmax: f64 = 0.0;
        let mut dmin = f64::INFINITY;
        for i in 0..n {
            let d = lu[(i, i)].abs();
            dmax = dmax.max(d);
            dmin = dmin.min(d);
        }
        if !(dmin.is_finite() && dmin > 1e-13 * dmax) {
            return Err(Error::Numerical(format!(
                "the vortex-lattice system is singular (pivot ratio {:.1e}): overlapping or coincident panels?",
                dmin / dmax
            )));
        }
        Ok(Factored {
            lu: data,
            n,
            fwd,
            bwd,
            par,
        })
    }

    /// Solves A X = B in place for the `n × k` column-major right-hand sides `rhs`.
    pub fn solve(&self, rhs: &mut [f64], k: usize) {
        let n = self.n;
        let lu = MatRef::from_column_major_slice(&self.lu, n, n);
        // fwd/bwd come from lu_in_place: a valid permutation pair.
        let perm = PermRef::new_checked(&self.fwd, &self.bwd, n);
        let b = MatMut::from_column_major_slice_mut(rhs, n, k);
        let mut mem = MemBuffer::new(solve::solve_in_place_scratch::<usize, f64>(n, k, self.par));
        solve::solve_in_place_with_conj(
            lu,
            lu,
            perm,
            faer::Conj::No,
            b,
            self.par,
            MemStack::new(&mut mem),
        );
    }
}

/// Allocates a zeroed buffer, reporting failure as a clear error instead of aborting.
pub fn try_zeroed(len: usize, what: &str) -> Result<Vec<f64>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| {
        Error::InvalidInput(format!(
            "cannot allocate {:.2} GiB for the {what}; reduce the panel counts",
            len as f64 * 8.0 / 1073741824.0
        ))
    })?;
    v.resize(len, 0.0);
    Ok(v)
}
