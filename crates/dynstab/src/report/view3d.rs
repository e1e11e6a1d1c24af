//! The interactive 3-D view of a lattice: a self-contained HTML page or fragment (inline
//! script, no network). Placeholder until the view is written.

use crate::geometry::lattice::Lattice;

/// What the 3-D view draws: the lattice (panels, normals, controls, trailing legs, bodies),
/// the moment reference point and the CG, in the geometry file's length unit.
pub struct Scene<'a> {
    /// The lattice to draw.
    pub lattice: &'a Lattice,
    /// Moment reference point (the file's Xref, Yref, Zref), file units.
    pub reference_point: [f64; 3],
    /// Centre of gravity from the mass file, file units.
    pub cg: Option<[f64; 3]>,
}

impl<'a> Scene<'a> {
    /// The scene of `lattice` with its reference point and optional CG.
    pub fn new(lattice: &'a Lattice, reference_point: [f64; 3], cg: Option<[f64; 3]>) -> Self {
        Scene {
            lattice,
            reference_point,
            cg,
        }
    }
}

/// A whole HTML page with the view.
pub fn page(title: &str, scene: &Scene<'_>) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{title}</title></head><body>{}</body></html>\n",
        fragment("view3d", scene)
    )
}

/// The view as a fragment of another page (the report); `id` is unique in that page.
pub fn fragment(id: &str, scene: &Scene<'_>) -> String {
    format!(
        "<div id=\"{id}\" data-panels=\"{}\"></div>",
        scene.lattice.panels.len()
    )
}
