//! The wake: rows of ring vortices shed from the trailing edges, one row per time step.
//!
//! Row k (1-based) of trailing edge j is the ring between row boundaries k − 1 and k of that
//! edge's two nodes (boundary 0 is the bound lattice's last ring trailing segment), with the
//! bound rings' sense, so a row shed with strength G_te continues the trailing-edge ring.
//! Katz & Plotkin, *Low-Speed Aerodynamics*, 2nd ed., §13.12: at each step the wake moves one row
//! aft, the row next to the trailing edge takes the trailing-edge ring's strength of the step
//! before (Kutta condition), and the net spanwise vortex between them is the vorticity shed.
//!
//! **Truncation.** The last row is a horseshoe: its leading segment and two semi-infinite legs
//! along the mean free stream, carrying the strength of the oldest row kept. The wake beyond the
//! truncation length is thus replaced by a steady wake of that strength instead of a starting
//! vortex, so a steady solution is independent of the truncation length.
//!
//! Two models:
//!
//! * **prescribed** (frozen geometry): the boundaries lie on straight lines from the
//!   trailing-edge nodes along the mean air velocity, k·V∆t apart (the linearised wake of a
//!   small-amplitude motion). The geometry is fixed in the body frame, so the influence of every
//!   row on the body is computed once; a step is then matrix–vector products with the row
//!   strengths shifted by one row.
//! * **free**: the boundary nodes move with the local air velocity (free stream, body motion,
//!   and the velocity induced by the bound and wake vortices, with a vortex core), forward
//!   Euler, and the wake rolls up. Its influence is re-evaluated every step (cost ∝ wake size²).

use rayon::prelude::*;

use super::rings::{BoundRings, cored_ring_velocity, cored_segment, ring_velocity};
use crate::aero::vlm::influence;
use crate::aero::vlm::solve::{available_memory, try_zeroed};
use crate::geometry::lattice::Vec3;
use crate::{Error, Result};

/// The wake's geometry and strengths.
#[derive(Debug, Clone)]
pub struct WakeState {
    /// Rows kept (≥ 1); the last is the semi-infinite horseshoe.
    pub rows: usize,
    /// Boundary nodes, `(rows + 1) × nodes` row-major: boundary 0 is at the trailing edge.
    pub points: Vec<Vec3>,
    /// Nodes per boundary.
    pub nodes: usize,
    /// Strengths, `rows × edges` row-major (row 0 next to the trailing edge).
    pub strength: Vec<f64>,
    /// Unit direction of the semi-infinite legs (mean air velocity).
    pub direction: Vec3,
    /// Sum and count of the strengths that have passed into the horseshoe tail, per edge: the
    /// tail carries their mean (the steady part of the far wake; its oscillating part, of
    /// alternating sign, is dropped rather than left as an oscillating vortex at the
    /// truncation distance).
    pub tail_sum: Vec<f64>,
    /// Number of strengths in `tail_sum`.
    pub tail_count: f64,
}

impl WakeState {
    /// The frozen (prescribed) geometry: boundary k at the trailing-edge nodes + k·step·d.
    pub fn prescribed(rings: &BoundRings, rows: usize, step: f64, direction: Vec3) -> WakeState {
        let m = rings.te_nodes.len();
        let mut points = Vec::with_capacity((rows + 1) * m);
        for k in 0..=rows {
            points.extend(
                rings
                    .te_nodes
                    .iter()
                    .map(|p| p + direction * (k as f64 * step)),
            );
        }
        WakeState {
            rows,
            points,
            nodes: m,
            strength: vec![0.0; rows * rings.trailing_edges.len()],
            direction,
            tail_sum: vec![0.0; rings.trailing_edges.len()],
            tail_count: 0.0,
        }
    }

    /// Corners of the ring of row `k` (0-based) behind trailing edge `e`.
    #[inline]
    pub fn corners(&self, rings: &BoundRings, k: usize, e: usize) -> [Vec3; 4] {
        let te = &rings.trailing_edges[e];
        let (r0, r1) = (k * self.nodes, (k + 1) * self.nodes);
        [
            self.points[r0 + te.node_a],
            self.points[r0 + te.node_b],
            self.points[r1 + te.node_b],
            self.points[r1 + te.node_a],
        ]
    }

    /// Velocity at `p` of the unit ring of row `k` behind edge `e` (the last row as a
    /// horseshoe), with vortex core radius² `rc2` (0: singular kernels).
    #[inline]
    pub fn unit_velocity(
        &self,
        rings: &BoundRings,
        p: &Vec3,
        k: usize,
        e: usize,
        rc2: f64,
    ) -> Vec3 {
        let c = self.corners(rings, k, e);
        let tol2 = rings.tol2;
        if k + 1 < self.rows {
            return if rc2 > 0.0 {
                cored_ring_velocity(p, &c, rc2, tol2)
            } else {
                ring_velocity(p, &c, tol2)
            };
        }
        // Horseshoe: a → b, then b → ∞ and ∞ → a along the wake direction.
        let d = &self.direction;
        let lead = if rc2 > 0.0 {
            cored_segment(p, &c[0], &c[1], rc2, tol2)
        } else {
            influence::segment(p, &c[0], &c[1], tol2).unwrap_or_default()
        };
        let leg = |a: &Vec3| {
            let v = influence::semi_infinite(p, a, d, tol2).unwrap_or_default();
            if rc2 > 0.0 {
                let h2 = (p - a).cross(d).norm_squared();
                v * (h2 / (h2 + rc2))
            } else {
                v
            }
        };
        lead + leg(&c[1]) - leg(&c[0])
    }

    /// Velocity at `p` induced by the whole wake at its current strengths.
    pub fn velocity(&self, rings: &BoundRings, p: &Vec3, rc2: f64) -> Vec3 {
        let edges = rings.trailing_edges.len();
        let mut v = Vec3::zeros();
        for k in 0..self.rows {
            for e in 0..edges {
                let g = self.strength[k * edges + e];
                if g != 0.0 {
                    v += self.unit_velocity(rings, p, k, e, rc2) * g;
                }
            }
        }
        v
    }

    /// Moves the strengths one row aft (the oldest row's strength is dropped into the
    /// horseshoe tail) and sheds `shed` (one per trailing edge) into row 0.
    pub fn shift_strengths(&mut self, shed: &[f64]) {
        let edges = shed.len();
        let rows = self.rows;
        if rows > 1 {
            // Row rows − 2 moves into the tail: the tail becomes the mean of all it received.
            self.tail_count += 1.0;
            for e in 0..edges {
                self.tail_sum[e] += self.strength[(rows - 2) * edges + e];
            }
            self.strength.rotate_right(edges);
            for e in 0..edges {
                self.strength[(rows - 1) * edges + e] = self.tail_sum[e] / self.tail_count;
            }
        }
        self.strength[..edges].copy_from_slice(shed);
    }

    /// Sets every row (and the tail's history) to the strengths `g` per edge: a steady wake.
    pub fn fill_steady(&mut self, g: &[f64]) {
        let edges = g.len();
        for k in 0..self.rows {
            self.strength[k * edges..(k + 1) * edges].copy_from_slice(g);
        }
        self.tail_sum.copy_from_slice(g);
        self.tail_count = 1.0;
    }
}

/// Unit-strength influence of every prescribed-wake ring on the body: normal wash at the
/// control points (`n × R` column-major, R = rows × edges) and velocity at the bound-segment
/// midpoints (`3n × R`). Column r = row k·edges + e.
pub struct WakeInfluence {
    /// Normal wash, n × R.
    pub normal: Vec<f64>,
    /// Velocities at the bound midpoints, 3n × R.
    pub velocity: Vec<f64>,
    /// R.
    pub columns: usize,
}

impl WakeInfluence {
    /// Computes both matrices (columns in parallel), after checking they fit in memory.
    pub fn new(rings: &BoundRings, wake: &WakeState) -> Result<WakeInfluence> {
        let n = rings.len();
        let edges = rings.trailing_edges.len();
        let columns = wake.rows * edges;
        let bytes = 4 * 8 * (n as u128) * (columns as u128);
        if let Some(have) = available_memory()
            && bytes > have
        {
            return Err(Error::InvalidInput(format!(
                "the prescribed wake of {} rows × {edges} trailing edges needs about {:.2} GiB \
                 for its influence on {n} panels, but only {:.2} GiB is available: shorten the \
                 wake (wake length) or take fewer steps per cycle",
                wake.rows,
                bytes as f64 / 1073741824.0,
                have as f64 / 1073741824.0
            )));
        }
        let mut normal = try_zeroed(n * columns, "wake influence matrix")?;
        let mut velocity = try_zeroed(3 * n * columns, "wake velocity matrix")?;
        normal
            .par_chunks_mut(n.max(1))
            .zip(velocity.par_chunks_mut((3 * n).max(1)))
            .enumerate()
            .for_each(|(col, (wn, wv))| {
                let (k, e) = (col / edges, col % edges);
                for i in 0..n {
                    let v = wake.unit_velocity(rings, &rings.control[i], k, e, 0.0);
                    wn[i] = v.dot(&rings.normal[i]);
                    let u = wake.unit_velocity(rings, &rings.bound_mid[i], k, e, 0.0);
                    wv[3 * i..3 * i + 3].copy_from_slice(u.as_slice());
                }
            });
        Ok(WakeInfluence {
            normal,
            velocity,
            columns,
        })
    }
}
