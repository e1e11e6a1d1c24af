//! Forces from a solved lattice: Kutta–Joukowski on the bound legs and Trefftz-plane drag.

use rayon::prelude::*;

use super::influence::Compressibility;
use super::solve::Halves;
use crate::geometry::lattice::{Lattice, Vec3};

/// Induced velocity at every bound-leg midpoint for each of `k` circulation columns
/// (`gamma`, n × k column-major). Returns `n × k` velocities, row-major by panel:
/// `out[j * k + c]` is the velocity at panel j's bound midpoint from column c.
///
/// A panel's own bound leg induces nothing at its midpoint (straight segment); other points
/// exactly on a vortex line take the principal value zero.
pub fn bound_velocities(
    lattice: &Lattice,
    wake: &Vec3,
    comp: Compressibility,
    gamma: &[f64],
    k: usize,
) -> Vec<Vec3> {
    let n = lattice.len();
    let tol = 1e-7 * lattice.typical_width;
    let tol2 = tol * tol;
    let nodes = super::solve::nodes_of(lattice, comp);
    let mut out = vec![Vec3::zeros(); n * k];
    out.par_chunks_mut(k)
        .enumerate()
        .for_each_init(Vec::new, |terms, (j, row)| {
            let pj = &lattice.panels[j];
            nodes.prepare(&comp.stretch(&((pj.a + pj.b) * 0.5)), wake, tol2, terms);
            for i in 0..n {
                let v = match nodes.velocity(terms, i, i != j, tol2) {
                    Ok(v) => comp.velocity(v),
                    Err(_) => continue,
                };
                for (c, slot) in row.iter_mut().enumerate() {
                    *slot += v * gamma[c * n + i];
                }
            }
        });
    out
}

/// The Trefftz-plane wake trace: for each loaded strip, its edges projected on the y–z plane.
pub struct Trefftz {
    /// Strip indices included (loaded surfaces that shed a wake).
    pub strips: Vec<usize>,
    /// Trace end points (y, z).
    ends: Vec<([f64; 2], [f64; 2])>,
}

impl Trefftz {
    /// The wake trace of `lattice`.
    pub fn new(lattice: &Lattice) -> Trefftz {
        let strips: Vec<usize> = (0..lattice.strips.len())
            .filter(|&s| {
                let surf = &lattice.surfaces[lattice.strips[s].surface];
                !surf.no_wake && !surf.no_load
            })
            .collect();
        let ends = strips
            .iter()
            .map(|&s| {
                let st = &lattice.strips[s];
                ([st.a.y, st.a.z], [st.b.y, st.b.z])
            })
            .collect();
        Trefftz { strips, ends }
    }

    /// Strip circulations (sum over the chord) of circulation column `gamma`.
    pub fn strip_gamma(&self, lattice: &Lattice, gamma: &[f64]) -> Vec<f64> {
        self.strips
            .iter()
            .map(|&s| {
                let st = &lattice.strips[s];
                gamma[st.first_panel..st.first_panel + st.n_panels]
                    .iter()
                    .sum()
            })
            .collect()
    }

    /// Normal wash times trace length, w_s·|l_s|, at each trace midpoint from strip
    /// circulations `g`. The trailing legs are infinite 2-D vortices in the Trefftz plane:
    /// +Γ running aft from B, −Γ (running forward) at A; v = Γ/(2π) (e × r)/|r|².
    /// The normal is m = x̂ × l (downward for a right-wing strip running in +y).
    pub fn normal_wash(&self, g: &[f64]) -> Vec<f64> {
        let two_pi = 2.0 * std::f64::consts::PI;
        self.ends
            .iter()
            .map(|(a, b)| {
                let p = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
                // m = x̂ × (0, ly, lz) = (0, −lz, ly).
                let m = [-(b[1] - a[1]), b[0] - a[0]];
                let mut w = 0.0;
                for ((ta, tb), gs) in self.ends.iter().zip(g) {
                    // Vortex along e = −x̂ at tb with +Γ, along +x̂ at ta with +Γ (equivalently
                    // −Γ along −x̂). For e = −x̂: e × (0, ry, rz) = (0, rz, −ry).
                    for (pt, sign) in [(tb, 1.0), (ta, -1.0)] {
                        let (ry, rz) = (p[0] - pt[0], p[1] - pt[1]);
                        let r2 = ry * ry + rz * rz;
                        if r2 <= 0.0 {
                            continue;
                        }
                        let k = sign * gs / (two_pi * r2);
                        w += k * (rz * m[0] - ry * m[1]);
                    }
                }
                w
            })
            .collect()
    }

    /// Induced drag D = ½ Σ Γ_s w_s |l_s| (ρ = V = 1): the far-field kinetic energy of the wake
    /// per unit length (Katz & Plotkin §8.3; Drela, *Flight Vehicle Aerodynamics* §5.5).
    pub fn drag(&self, g: &[f64]) -> f64 {
        let w = self.normal_wash(g);
        0.5 * g.iter().zip(&w).map(|(a, b)| a * b).sum::<f64>()
    }
}

/// [`bound_velocities`] for a mirror-symmetric lattice from the half solutions `sym` (P × k)
/// and `anti` (Q × k): velocities are evaluated at the representatives' and self-images'
/// midpoints only, half the work. A symmetric field satisfies v(Mx) = M v(x), an antisymmetric
/// one v(Mx) = −M v(x), so an image midpoint gets M(v^S − v^A).
pub fn bound_velocities_symmetric(
    lattice: &Lattice,
    halves: &Halves,
    wake: &Vec3,
    comp: Compressibility,
    sym: &[f64],
    anti: &[f64],
    k: usize,
) -> Vec<Vec3> {
    let n = lattice.len();
    let p = halves.reps.len();
    let q = p + halves.selfs.len();
    let tol = 1e-7 * lattice.typical_width;
    let tol2 = tol * tol;
    let nodes = super::solve::nodes_of(lattice, comp);
    let points: Vec<usize> = halves.reps.iter().chain(&halves.selfs).copied().collect();
    // For each point: k symmetric then k antisymmetric velocities.
    let mut both = vec![Vec3::zeros(); q * 2 * k];
    both.par_chunks_mut(2 * k)
        .enumerate()
        .for_each_init(Vec::new, |terms, (r, row)| {
            let own = points[r];
            let pj = &lattice.panels[own];
            nodes.prepare(&comp.stretch(&((pj.a + pj.b) * 0.5)), wake, tol2, terms);
            let (vs, va) = row.split_at_mut(k);
            let vel = |j: usize| {
                nodes
                    .velocity(terms, j, j != own, tol2)
                    .map(|v| comp.velocity(v))
                    .unwrap_or_default()
            };
            for (c, (&j, &ji)) in halves.reps.iter().zip(&halves.images).enumerate() {
                let (v, vi) = (vel(j), vel(ji));
                let (d, s) = (v - vi, v + vi);
                for col in 0..k {
                    vs[col] += d * sym[col * p + c];
                    va[col] += s * anti[col * q + c];
                }
            }
            for (c, &j) in halves.selfs.iter().enumerate() {
                let v = vel(j);
                for col in 0..k {
                    va[col] += v * anti[col * q + p + c];
                }
            }
        });
    let mirror = |v: Vec3| Vec3::new(v.x, -v.y, v.z);
    let mut out = vec![Vec3::zeros(); n * k];
    for (r, &i) in points.iter().enumerate() {
        let row = &both[r * 2 * k..(r + 1) * 2 * k];
        for col in 0..k {
            let (vs, va) = (row[col], row[k + col]);
            out[i * k + col] = vs + va;
            if r < p {
                out[halves.images[r] * k + col] = mirror(vs - va);
            }
        }
    }
    out
}
