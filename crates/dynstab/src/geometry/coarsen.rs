//! The same geometry on a coarser lattice: the levels of the lattice's discretisation error
//! estimate ([`crate::aero::discretisation`], docs/vlm.md "Discretisation error").

use super::{Body, Geometry, Surface};

/// `n` halved, rounded up, at least 1.
fn halved(n: usize) -> usize {
    n.div_ceil(2).max(1)
}

impl Geometry {
    /// The same geometry with every surface's chordwise count (AVL's Nchord) and spanwise
    /// counts (the surface's Nspan, or each section's) halved, rounded up and kept at least 1
    /// (a section interval with no strips, allowed under AVL's rules, keeps none), and every
    /// body's node count (AVL's Nbody) halved the same way (at least 2). Spacing laws (Cspace,
    /// Sspace) and everything else are kept, so the coarse lattice covers the same planform:
    /// only the panel sizes double.
    ///
    /// A body's nodes are already placed (by AVL's spacing law, `Body::from_shape`), so the
    /// coarse body keeps every other node of it, ends included.
    pub fn coarsened(&self) -> Geometry {
        let mut g = self.clone();
        for s in &mut g.surfaces {
            coarsen_surface(s);
        }
        g.bodies = g.bodies.iter().map(coarsen_body).collect();
        g
    }

    /// Whether [`Geometry::coarsened`] has fewer vortices than this geometry (false when every
    /// count is already 1).
    pub fn can_coarsen(&self) -> bool {
        self.coarsened().vortex_count_exact() < self.vortex_count_exact()
    }
}

fn coarsen_surface(s: &mut Surface) {
    s.n_chord = halved(s.n_chord);
    s.n_span = s.n_span.map(halved);
    for sec in &mut s.sections {
        // Zero strips in an interval (AVL's rules) stay zero.
        sec.n_span = sec.n_span.map(|n| if n == 0 { 0 } else { halved(n) });
    }
}

fn coarsen_body(b: &Body) -> Body {
    let n = b.nodes.len();
    let m = n.div_ceil(2).max(2).min(n);
    if m == n || m < 2 {
        return b.clone();
    }
    // Node i of the coarse body is node round(i (n − 1)/(m − 1)): every other one for odd n.
    let pick: Vec<usize> = (0..m)
        .map(|i| ((i * (n - 1)) as f64 / (m - 1) as f64).round() as usize)
        .collect();
    Body {
        name: b.name.clone(),
        nodes: pick.iter().map(|&i| b.nodes[i]).collect(),
        radii: pick.iter().map(|&i| b.radii[i]).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Lattice;
    use crate::geometry::examples::rectangular_wing;

    fn planform(l: &Lattice) -> (f64, f64, f64) {
        let area: f64 = l.panels.iter().map(|p| p.area).sum();
        let ys = l.panels.iter().flat_map(|p| p.corners.iter().map(|c| c.y));
        let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
            (lo.min(y), hi.max(y))
        });
        (area, lo, hi)
    }

    #[test]
    fn counts_halve_and_the_planform_stays() {
        // AR 8 plate: 2 × 13 strips (odd: rounds up to 7), 5 chordwise panels (→ 3).
        let g = rectangular_wing(8.0, 13, 5);
        let c = g.coarsened();
        assert_eq!(c.surfaces[0].n_chord, 3);
        assert_eq!(c.surfaces[0].sections[0].n_span, Some(7));
        assert_eq!(c.vortex_count(), 3 * 7 * 2);
        let (fine, coarse) = (Lattice::build(&g).unwrap(), Lattice::build(&c).unwrap());
        assert_eq!(coarse.len(), 3 * 7 * 2);
        let (a0, lo0, hi0) = planform(&fine);
        let (a1, lo1, hi1) = planform(&coarse);
        // Planform area b·c = 1 · 1/8, and the span, to round-off.
        assert!(
            (a0 - 0.125).abs() < 1e-12 && (a1 - 0.125).abs() < 1e-12,
            "{a0} {a1}"
        );
        assert!((lo0 - lo1).abs() < 1e-12 && (hi0 - hi1).abs() < 1e-12);
        assert!((hi1 - lo1 - 1.0).abs() < 1e-12);
        assert_eq!(c.reference, g.reference);
        assert_eq!(
            c.surfaces[0].sections[0].span_spacing,
            g.surfaces[0].sections[0].span_spacing
        );
    }

    #[test]
    fn the_uav_halves_every_surface_and_ones_stay_ones() {
        let g = Geometry::load("uav").unwrap();
        let c = g.coarsened();
        for (a, b) in g.surfaces.iter().zip(&c.surfaces) {
            assert_eq!(b.n_chord, a.n_chord.div_ceil(2), "{}", a.name);
            assert_eq!(b.n_span, a.n_span.map(|n| n.div_ceil(2)), "{}", a.name);
        }
        assert!(g.can_coarsen());
        let mut ones = rectangular_wing(8.0, 1, 1);
        assert!(!ones.can_coarsen());
        ones.surfaces[0].n_chord = 2;
        assert!(ones.can_coarsen());
    }

    #[test]
    fn a_body_keeps_every_other_node_and_its_ends() {
        let b = Body {
            name: "b".into(),
            nodes: (0..7).map(|i| [-(i as f64), 0.0, 0.0]).collect(),
            radii: vec![0.0, 0.1, 0.2, 0.3, 0.2, 0.1, 0.0],
        };
        let c = coarsen_body(&b);
        assert_eq!(c.nodes.len(), 4);
        assert_eq!(c.nodes[3], b.nodes[6]);
        assert_eq!(c.radii, vec![0.0, 0.2, 0.2, 0.0]);
        let two = Body {
            nodes: b.nodes[..2].to_vec(),
            radii: b.radii[..2].to_vec(),
            ..b
        };
        assert_eq!(coarsen_body(&two), two);
    }
}
