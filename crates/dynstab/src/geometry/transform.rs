//! TEMPORARY STUB (replaced by the transform branch).
#![allow(missing_docs, unused)]
use super::Geometry;
use crate::error::Result;
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SurfaceField {
    DihedralDeg,
    SweepDeg,
    IncidenceDeg,
    SpanScale,
    ChordScale,
    Dx,
    Dy,
    Dz,
}
impl SurfaceField {
    pub const ALL: [SurfaceField; 8] = [
        SurfaceField::DihedralDeg,
        SurfaceField::SweepDeg,
        SurfaceField::IncidenceDeg,
        SurfaceField::SpanScale,
        SurfaceField::ChordScale,
        SurfaceField::Dx,
        SurfaceField::Dy,
        SurfaceField::Dz,
    ];
    pub fn name(self) -> &'static str {
        match self {
            SurfaceField::DihedralDeg => "dihedral_deg",
            SurfaceField::SweepDeg => "sweep_deg",
            SurfaceField::IncidenceDeg => "incidence_deg",
            SurfaceField::SpanScale => "span_scale",
            SurfaceField::ChordScale => "chord_scale",
            SurfaceField::Dx => "dx",
            SurfaceField::Dy => "dy",
            SurfaceField::Dz => "dz",
        }
    }
    pub fn from_name(s: &str) -> Option<SurfaceField> {
        Self::ALL.into_iter().find(|f| f.name() == s)
    }
    pub fn unit(self) -> &'static str {
        "deg"
    }
}
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SectionField {
    Xle,
    Yle,
    Zle,
    Chord,
    IncidenceDeg,
}
impl SectionField {
    pub fn name(self) -> &'static str {
        "chord"
    }
    pub fn from_name(s: &str) -> Option<SectionField> {
        Some(SectionField::Chord)
    }
    pub fn unit(self) -> &'static str {
        "m"
    }
}
impl Geometry {
    pub fn with_surface_field(
        &self,
        surface: &str,
        field: SurfaceField,
        value: f64,
    ) -> Result<Geometry> {
        Ok(self.clone())
    }
    pub fn with_section_field(
        &self,
        surface: &str,
        section: usize,
        field: SectionField,
        value: f64,
    ) -> Result<Geometry> {
        Ok(self.clone())
    }
}
