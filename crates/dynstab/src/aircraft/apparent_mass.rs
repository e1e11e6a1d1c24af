//! Apparent (added) mass and inertia of the lifting surfaces, as AVL's eigenmode analysis
//! takes them (AVL 3.4x, `APPGET`; Drela & Youngren, *AVL User Primer*, "Eigenmode analysis").
//!
//! Each strip of chord c and width w (in the y–z plane) is a flat plate accelerating along its
//! normal n: the 2-D plate's added mass per span is ρπc⊥²/4 and its added inertia about the
//! mid-chord ρπc⊥⁴/128 (Newman, *Marine Hydrodynamics*, 1977, §4.13, table 4.2; Katz & Plotkin
//! §13.8 for the unsteady plate), with c⊥ = c·cos Λ the chord perpendicular to the strip's
//! mid-chord line. Per unit density, with APPM = (π/4) c c⊥ w and APPI = (π/4) c c⊥³ w/64:
//!
//!   M_a = Σ APPM n nᵀ,   J_a = Σ APPM (r × n)(r × n)ᵀ + APPI s sᵀ,
//!
//! r the strip's mid-chord point, s the unit vector along the mid-chord line. Two of AVL's
//! choices are kept so that the eigenvalues agree with AVL's: r is measured from the
//! *geometry origin* (not from the CG), and the translational added mass does not couple with
//! rotation (no off-diagonal 3 × 3 block). Tensors are in body axes (x forward, y right,
//! z down); AVL's axes (X aft, Y right, Z up) are the body axes rotated by π about y, so
//! n nᵀ and (r × n)(r × n)ᵀ keep their xx, yy, zz, xz elements and flip xy, yz.

use crate::geometry::lattice::{Lattice, Vec3};

/// Apparent mass and inertia per unit air density, body axes, SI units.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ApparentMass {
    /// Added-mass tensor per unit density, m³ (kg per kg/m³).
    pub mass_per_density: [[f64; 3]; 3],
    /// Added-inertia tensor per unit density about the geometry origin, m⁵ (a proper tensor:
    /// off-diagonal elements are minus the products of inertia).
    pub inertia_per_density: [[f64; 3]; 3],
}

impl ApparentMass {
    /// The tensors times density `rho` (kg/m³): kg and kg·m².
    pub fn at_density(&self, rho: f64) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
        let scale = |t: &[[f64; 3]; 3]| t.map(|row| row.map(|v| v * rho));
        (
            scale(&self.mass_per_density),
            scale(&self.inertia_per_density),
        )
    }
}

/// The apparent mass of every strip of `lattice` (geometry units; `length_unit_m` metres per
/// unit converts to SI).
///
/// A strip's mid-chord line runs between the mid-chord points of its edges (AVL's `US`, from
/// its edge chords `CHORD1`, `CHORD2`).
pub fn apparent_mass(lattice: &Lattice, length_unit_m: f64) -> ApparentMass {
    let mut m = [[0.0; 3]; 3];
    let mut j = [[0.0; 3]; 3];
    for st in &lattice.strips {
        let d = st.b - st.a;
        let width = (d.y * d.y + d.z * d.z).sqrt();
        if width == 0.0 {
            continue;
        }
        let normal = Vec3::new(0.0, -d.z, d.y) / width;
        let [ca, cb] = st.edge_chords;
        // Mid-chord points of the edges: a quarter chord aft (−x) of the quarter-chord points.
        let span_dir =
            (st.b - Vec3::new(0.25 * cb, 0.0, 0.0)) - (st.a - Vec3::new(0.25 * ca, 0.0, 0.0));
        let s = span_dir.normalize();
        let c = st.chord;
        let c_perp = c * width / span_dir.norm();
        let appm = 0.25 * std::f64::consts::PI * c * width * c_perp;
        let appi = appm * c_perp * c_perp / 64.0;
        // AVL's moment arm: the mid-chord point of the strip's reference line (its leading edge
        // and chord at the control-point line, RLE + c/2), which is not the strip's mid-span
        // under AVL's non-uniform spanwise spacing.
        let mid = st.quarter_chord - Vec3::new(0.25 * c, 0.0, 0.0);
        let rxn = mid.cross(&normal);
        for k in 0..3 {
            for l in 0..3 {
                m[k][l] += appm * normal[k] * normal[l];
                j[k][l] += appm * rxn[k] * rxn[l] + appi * s[k] * s[l];
            }
        }
    }
    let (l3, l5) = (length_unit_m.powi(3), length_unit_m.powi(5));
    ApparentMass {
        mass_per_density: m.map(|row| row.map(|v| v * l3)),
        inertia_per_density: j.map(|row| row.map(|v| v * l5)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::examples::rectangular_wing;

    #[test]
    fn a_flat_rectangular_wing_has_the_strip_theory_added_mass() {
        // Flat rectangular wing, span b = 1, chord c = 1/AR, no sweep: Σ (π/4) c² w = (π/4) c² b,
        // all along z; Ixx = Σ m y² → (π/4) c² b³/12 as the strips get narrow; the pitch term
        // (π/4)c²·b·(c/2 − c/4... measured from the origin at the leading edge: mid-chord at
        // x = −c/2) plus the plate's own (π/4) c⁴ b /64.
        let ar = 8.0;
        let c = 1.0 / ar;
        let g = rectangular_wing(ar, 40, 4);
        let lat = Lattice::build(&g).unwrap();
        let a = apparent_mass(&lat, 1.0);
        let m0 = 0.25 * std::f64::consts::PI * c * c;
        let mzz = a.mass_per_density[2][2];
        assert!((mzz - m0).abs() < 1e-12 * m0, "{mzz} vs {m0}");
        assert_eq!(a.mass_per_density[0][0], 0.0);
        assert!(a.mass_per_density[1][1].abs() < 1e-30);
        let iyy = a.inertia_per_density[1][1];
        let expect = m0 * (0.5 * c) * (0.5 * c) + m0 * c * c / 64.0;
        assert!((iyy - expect).abs() < 1e-12 * expect, "{iyy} vs {expect}");
        // Ixx: Σ m_s y_s² for cosine-spaced strips → ∫ y² dy / b = b²/12 within 1 %.
        let ixx = a.inertia_per_density[0][0];
        assert!(((ixx - m0 / 12.0) / (m0 / 12.0)).abs() < 1e-2, "{ixx}");
        // Units: 2 m per unit scales mass by 8, inertia by 32.
        let b = apparent_mass(&lat, 2.0);
        assert!((b.mass_per_density[2][2] - 8.0 * mzz).abs() < 1e-12);
        assert!((b.inertia_per_density[1][1] - 32.0 * iyy).abs() < 1e-12);
    }
}
