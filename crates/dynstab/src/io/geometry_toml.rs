//! dynstab's own TOML geometry file: the same content as an AVL file, in body axes.
//!
//! See `docs/geometry-format.md`. Lengths in metres, body axes (x forward, y right, z down);
//! angles in degrees where the key says `_deg`. Unknown keys are errors.

use std::path::Path;

use serde::Deserialize;

use super::{airfoil, toml_error};
use crate::geometry::{Camber, ControlDef, Geometry, Reference, Section, Spacing, Surface};
use crate::{Error, Result};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileGeometry {
    name: String,
    #[serde(default)]
    mach: f64,
    #[serde(default)]
    cd_profile: f64,
    reference: FileReference,
    #[serde(rename = "surface")]
    surfaces: Vec<FileSurface>,
    #[serde(default)]
    images: FileImages,
}

/// `[images]`: AVL's image planes (iYsym, iZsym, Zsym) in body axes (docs/geometry-format.md).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileImages {
    y: Option<FilePlane>,
    z: Option<FilePlane>,
    #[serde(default)]
    z_plane: f64,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
enum FilePlane {
    Wall,
    FreeSurface,
}

impl FilePlane {
    fn plane(self) -> crate::geometry::ImagePlane {
        match self {
            FilePlane::Wall => crate::geometry::ImagePlane::Wall,
            FilePlane::FreeSurface => crate::geometry::ImagePlane::FreeSurface,
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileReference {
    area: f64,
    chord: f64,
    span: f64,
    #[serde(default)]
    point: [f64; 3],
}

fn default_spacing() -> Spacing {
    Spacing::COSINE
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileSurface {
    name: String,
    #[serde(default)]
    component: Option<i64>,
    n_chord: usize,
    #[serde(default = "default_spacing")]
    chord_spacing: Spacing,
    #[serde(default)]
    n_span: Option<usize>,
    #[serde(default = "default_spacing")]
    span_spacing: Spacing,
    #[serde(default)]
    mirror: bool,
    #[serde(default)]
    no_wake: bool,
    #[serde(default)]
    no_load: bool,
    #[serde(rename = "section")]
    sections: Vec<FileSection>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileSection {
    leading_edge: [f64; 3],
    chord: f64,
    #[serde(default)]
    incidence_deg: f64,
    #[serde(default)]
    naca: Option<String>,
    #[serde(default)]
    airfoil_file: Option<String>,
    #[serde(default)]
    n_span: Option<usize>,
    #[serde(default = "default_spacing")]
    span_spacing: Spacing,
    #[serde(default, rename = "control")]
    controls: Vec<FileControl>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileControl {
    name: String,
    #[serde(default = "one")]
    gain: f64,
    x_hinge: f64,
    #[serde(default)]
    hinge_axis: Option<[f64; 3]>,
    #[serde(default = "one")]
    sign_duplicate: f64,
}

fn one() -> f64 {
    1.0
}

/// Reads a TOML geometry file.
pub fn read(path: &Path) -> Result<Geometry> {
    let text = crate::files::read_input_text(path)?;
    parse(&text, &path.display().to_string(), path.parent())
}

/// Parses TOML geometry text; `source` names it in messages, `dir` resolves airfoil files.
pub fn parse(text: &str, source: &str, dir: Option<&Path>) -> Result<Geometry> {
    let file: FileGeometry = toml::from_str(text).map_err(|e| toml_error(text, source, &e))?;
    let surfaces = file
        .surfaces
        .into_iter()
        .map(|s| surface(s, source, dir))
        .collect::<Result<Vec<_>>>()?;
    let g = Geometry {
        name: file.name,
        mach: file.mach,
        cd_profile: file.cd_profile,
        reference: Reference {
            area: file.reference.area,
            chord: file.reference.chord,
            span: file.reference.span,
            point: file.reference.point,
        },
        surfaces,
        notes: Vec::new(),
        discretization: Default::default(),
        images: crate::geometry::Images {
            y: file.images.y.map(FilePlane::plane),
            z: file.images.z.map(FilePlane::plane),
            z_plane: file.images.z_plane,
        },
        bodies: Vec::new(),
    };
    g.validate()
        .map_err(|e| Error::parse(source, None, None, e.to_string()))?;
    Ok(g)
}

fn surface(s: FileSurface, source: &str, dir: Option<&Path>) -> Result<Surface> {
    let sections = s
        .sections
        .into_iter()
        .map(|sec| section(sec, &s.name, source, dir))
        .collect::<Result<Vec<_>>>()?;
    Ok(Surface {
        name: s.name,
        component: s.component,
        n_chord: s.n_chord,
        chord_spacing: s.chord_spacing,
        n_span: s.n_span,
        span_spacing: s.span_spacing,
        sections,
        mirror_y: s.mirror.then_some(0.0),
        no_wake: s.no_wake,
        no_load: s.no_load,
        no_albe: false,
        placement: Default::default(),
    })
}

fn section(sec: FileSection, surface: &str, source: &str, dir: Option<&Path>) -> Result<Section> {
    let camber = match (&sec.naca, &sec.airfoil_file) {
        (Some(_), Some(_)) => {
            return Err(Error::parse(
                source,
                None,
                Some("naca"),
                format!("surface '{surface}': a section has both naca and airfoil_file"),
            ));
        }
        (Some(code), None) => Camber::naca4(code)
            .map_err(|e| Error::parse(source, None, Some("naca"), e.to_string()))?,
        (None, Some(f)) => airfoil::read(&dir.map(|d| d.join(f)).unwrap_or_else(|| f.into()))?,
        (None, None) => Camber::Flat,
    };
    let controls = sec
        .controls
        .into_iter()
        .map(|c| ControlDef {
            name: c.name,
            gain: c.gain,
            x_hinge: c.x_hinge,
            hinge_axis: c.hinge_axis,
            sign_duplicate: c.sign_duplicate,
        })
        .collect();
    Ok(Section {
        leading_edge: sec.leading_edge,
        chord: sec.chord,
        incidence: sec.incidence_deg.to_radians(),
        camber,
        controls,
        n_span: sec.n_span,
        span_spacing: sec.span_spacing,
        claf: 1.0,
        profile_polar: None,
    })
}
