//! Forces from a solved lattice: Kutta–Joukowski on the bound legs and Trefftz-plane drag.

use rayon::prelude::*;

use super::influence::{Compressibility, Horseshoe};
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
    let shoes: Vec<Horseshoe> = lattice
        .panels
        .iter()
        .map(|p| Horseshoe {
            a: comp.stretch(&p.a),
            b: comp.stretch(&p.b),
        })
        .collect();
    let mut out = vec![Vec3::zeros(); n * k];
    out.par_chunks_mut(k).enumerate().for_each(|(j, row)| {
        let pj = &lattice.panels[j];
        let m = comp.stretch(&((pj.a + pj.b) * 0.5));
        for (i, hs) in shoes.iter().enumerate() {
            let v = match hs.velocity(&m, wake, tol2, i != j) {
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
