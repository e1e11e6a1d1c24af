//! Shared helpers of the `uvlm_*` integration tests: flat-plate geometries and runs.

use dynstab::aero::uvlm::MotionAxis;
use dynstab::estimate::oscillation::Frequency;
use dynstab::estimate::oscillation::{ForcedOscillation, OscillationSpec};
use dynstab::geometry::{Camber, Geometry, Reference, Section, Spacing, Surface};

/// A flat rectangular plate, chord `chord`, span `span`, mirrored about y = 0, with `n_half`
/// uniform strips per half and `n_chord` uniform chordwise panels, moment reference point at
/// the quarter chord. `incidence` in rad.
pub fn plate(chord: f64, span: f64, n_half: usize, n_chord: usize, incidence: f64) -> Geometry {
    let section = |y: f64| Section {
        leading_edge: [0.25 * chord, y, 0.0],
        chord,
        incidence,
        camber: Camber::Flat,
        controls: Vec::new(),
        n_span: Some(n_half),
        span_spacing: Spacing::UNIFORM,
        claf: 1.0,
        profile_polar: None,
    };
    Geometry {
        name: "plate".into(),
        mach: 0.0,
        cd_profile: 0.0,
        reference: Reference {
            area: chord * span,
            chord,
            span,
            point: [0.0; 3],
        },
        surfaces: vec![Surface {
            name: "plate".into(),
            component: None,
            n_chord,
            chord_spacing: Spacing::UNIFORM,
            n_span: None,
            span_spacing: Spacing::UNIFORM,
            sections: vec![section(0.0), section(0.5 * span)],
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

/// A forced-oscillation spec at reduced frequency `k`, V = 1 m/s, steady start, no coarser run.
pub fn spec(
    axis: MotionAxis,
    amplitude: f64,
    k: f64,
    cycles: usize,
    steps: usize,
) -> OscillationSpec {
    let mut s = OscillationSpec::new(axis, amplitude, Frequency::Reduced(k));
    s.cycles = cycles;
    s.steps_per_cycle = steps;
    s.coarse_check = false;
    s
}

/// Runs and returns (in-phase, out-of-phase) of coefficient `name`.
pub fn derivs(run: &ForcedOscillation, name: &str) -> (f64, f64) {
    let c = &run.fit.coefficients[name];
    (c.in_phase, c.out_of_phase)
}
