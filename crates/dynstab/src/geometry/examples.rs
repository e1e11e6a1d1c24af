//! Example geometries built in code: the analytic reference wings of the lattice tests. The
//! built-in *named* geometries (`uav`, `transport`, ...) are AVL files, read by
//! `io::builtin_geometry`.

use super::{Camber, Geometry, Reference, Section, Spacing, Surface};

fn flat_section(le: [f64; 3], chord: f64, n_span: usize, spacing: Spacing) -> Section {
    Section {
        leading_edge: le,
        chord,
        incidence: 0.0,
        camber: Camber::Flat,
        controls: Vec::new(),
        n_span: Some(n_span),
        span_spacing: spacing,
        claf: 1.0,
        profile_polar: None,
    }
}

/// A flat, untwisted wing of unit span with an elliptic chord distribution and a straight
/// quarter-chord line (x = 0), mirrored about y = 0: the lifting-line reference case.
/// The half span has `n_half` strips with edges at y = ½ sin θ, θ uniform (cosine spacing in
/// y, dense at the tip); chords are elliptic at the edges (the tip edge gets 0.1 % of the root
/// chord, since a chord must be positive), linear in between. Reference area is the exact
/// elliptic area π b c₀/4, reference chord S/b.
pub fn elliptic_wing(aspect_ratio: f64, n_half: usize, n_chord: usize) -> Geometry {
    let b = 1.0;
    let c0 = 4.0 * b / (std::f64::consts::PI * aspect_ratio);
    let sections = (0..=n_half)
        .map(|k| {
            let th = k as f64 / n_half as f64 * std::f64::consts::FRAC_PI_2;
            let y = 0.5 * b * th.sin();
            let c = (c0 * th.cos()).max(1e-3 * c0);
            flat_section([0.25 * c, y, 0.0], c, 1, Spacing::UNIFORM)
        })
        .collect();
    let area = std::f64::consts::PI * b * c0 / 4.0;
    one_surface("elliptic wing", area, b, sections, n_chord)
}

/// A flat rectangular wing of unit span, mirrored about y = 0, `n_half` cosine-spaced strips
/// per half and `n_chord` cosine-spaced chordwise panels.
pub fn rectangular_wing(aspect_ratio: f64, n_half: usize, n_chord: usize) -> Geometry {
    let c = 1.0 / aspect_ratio;
    let sections = vec![
        flat_section([0.0, 0.0, 0.0], c, n_half, Spacing::COSINE),
        flat_section([0.0, 0.5, 0.0], c, n_half, Spacing::COSINE),
    ];
    let mut g = one_surface("rectangular wing", c, 1.0, sections, n_chord);
    g.reference.point = [-0.25 * c, 0.0, 0.0];
    g
}

fn one_surface(
    name: &str,
    area: f64,
    span: f64,
    sections: Vec<Section>,
    n_chord: usize,
) -> Geometry {
    Geometry {
        name: name.into(),
        mach: 0.0,
        cd_profile: 0.0,
        reference: Reference {
            area,
            chord: area / span,
            span,
            point: [0.0; 3],
        },
        surfaces: vec![Surface {
            name: name.into(),
            component: None,
            n_chord,
            chord_spacing: Spacing::UNIFORM,
            n_span: None,
            span_spacing: Spacing::COSINE,
            sections,
            mirror_y: Some(0.0),
            no_wake: false,
            no_load: false,
            no_albe: false,
            placement: Default::default(),
        }],
        notes: Vec::new(),
        discretization: Default::default(),
        images: Default::default(),
        bodies: Vec::new(),
    }
}
