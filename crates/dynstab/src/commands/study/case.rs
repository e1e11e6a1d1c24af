//! One case of a study: the base's variant with the case's parameter values, built and flown
//! exactly as `dynstab modes` builds and flies an aircraft (the same [`AircraftInput`](crate::commands::input::AircraftInput) loader
//! and [`modes::modes_of_loaded`]), so a case equals the single command on that variant.
//!
//! The order of a variant (docs/studies.md, "Parameters"): the geometry transforms and section
//! fields in plan order, then the mass and inertias, then the lattice (a geometry) or the
//! aircraft file at the case's speed, altitude and CG, then the derivatives.

use std::path::PathBuf;

use super::plan::{Apply, Case, StudyPlan, Target};
use super::row::{self, Row};
use crate::aircraft::{Aircraft, MassProperties};
use crate::commands::input::LoadedAircraft;
use crate::commands::modes;
use crate::error::{Error, Result};
use crate::geometry::Geometry;
use crate::io::avl::{self, MassDistribution};

/// What every case starts from, read once per study (or per worker).
#[derive(Debug, Clone)]
pub enum Base {
    /// A geometry and its mass file.
    Geometry {
        /// The geometry as read (boxed: a geometry is large beside an aircraft's box).
        geometry: Box<Geometry>,
        /// The mass file as read.
        mass: MassDistribution,
        /// The mass file's path (errors name it).
        mass_path: PathBuf,
    },
    /// An aircraft file or built-in aircraft.
    Aircraft(Box<Aircraft>),
}

impl Base {
    /// Reads the plan's base.
    pub fn load(plan: &StudyPlan) -> Result<Base> {
        let input = &plan.modes.aircraft;
        match &input.mass {
            Some(mass_path) => Ok(Base::Geometry {
                geometry: Box::new(crate::io::load_geometry(&input.aircraft)?),
                mass: avl::read_mass(mass_path)?,
                mass_path: mass_path.clone(),
            }),
            None => Ok(Base::Aircraft(Box::new(Aircraft::load_named_or_file(
                &input.aircraft,
            )?))),
        }
    }
}

/// Runs one case on one thread; a failure (or a panic, which would be a defect) is the row's
/// error, never the end of the study.
pub fn run_case(plan: &StudyPlan, base: &Base, case: &Case) -> Row {
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        fly_variant(plan, base, &case.values)
    }));
    match outcome {
        Ok(Ok((report, derivatives))) => {
            row::ok_row(case.number, &case.values, &report, derivatives.as_ref())
        }
        Ok(Err(e)) => row::error_row(plan, case.number, &case.values, &with_causes(&e)),
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            let message = format!("internal error (please report it): {what}");
            row::error_row(plan, case.number, &case.values, &message)
        }
    }
}

/// An error with its causes, as the CLI prints them on one line each ("caused by: …"), here
/// joined by ": " for one table cell.
fn with_causes(e: &Error) -> String {
    let mut text = e.to_string();
    let mut source = std::error::Error::source(e);
    while let Some(cause) = source {
        text.push_str(&format!(": {cause}"));
        source = cause.source();
    }
    text
}

type Flown = (modes::ModesReport, Option<crate::aero::LinearDerivatives>);

/// Builds the variant, trims it, takes its modes and levels.
pub fn fly_variant(plan: &StudyPlan, base: &Base, values: &[f64]) -> Result<Flown> {
    let mut loaded = build_variant(plan, base, values)?;
    apply_derivatives(plan, values, &mut loaded.aircraft)?;
    let outcome = modes::modes_of_loaded(&plan.modes, loaded)?;
    let derivatives = outcome.loaded.aircraft.aero.linear().cloned();
    Ok((outcome.document, derivatives))
}

/// The variant's aircraft, as `modes` would load it from the variant's files.
pub fn build_variant(plan: &StudyPlan, base: &Base, values: &[f64]) -> Result<LoadedAircraft> {
    let mut input = plan.modes.aircraft.clone();
    for (p, &v) in plan.parameters.iter().zip(values) {
        match p.target {
            Target::Xcg => input.xcg = Some(v),
            Target::Speed => input.speed = Some(v),
            Target::Altitude => input.altitude = Some(v),
            _ => {}
        }
    }
    match base {
        Base::Geometry {
            geometry,
            mass,
            mass_path,
        } => {
            let geometry = transformed(plan, geometry, values)?;
            let mut mass = *mass;
            apply_mass(plan, values, &mut mass.properties)?;
            // One thread per case: cases run side by side, and results do not depend on how
            // many there are.
            let limits = crate::commands::LimitsRequest::default().limits()?;
            let source = mass_path.display().to_string();
            input.load_geometry_parts(geometry, mass, &source, &limits, 1)
        }
        Base::Aircraft(aircraft) => {
            let mut aircraft = (**aircraft).clone();
            apply_mass(plan, values, &mut aircraft.mass)?;
            aircraft.validate()?;
            input.load_aircraft_value(aircraft)
        }
    }
}

/// The geometry with the case's transforms and section fields, in plan order.
pub fn transformed(plan: &StudyPlan, geometry: &Geometry, values: &[f64]) -> Result<Geometry> {
    let mut g = geometry.clone();
    for (p, &v) in plan.parameters.iter().zip(values) {
        g = match &p.target {
            Target::Surface { surface, field } => g.with_surface_field(surface, *field, v)?,
            Target::Section {
                surface,
                section,
                field,
            } => g.with_section_field(surface, *section, *field, v)?,
            _ => continue,
        };
    }
    Ok(g)
}

fn applied(apply: Apply, base: f64, v: f64) -> f64 {
    match apply {
        Apply::Set => v,
        Apply::Add => base + v,
        Apply::Scale => base * v,
    }
}

/// Mass and inertias (kg, kg·m² about the CG, body axes).
fn apply_mass(plan: &StudyPlan, values: &[f64], m: &mut MassProperties) -> Result<()> {
    for (p, &v) in plan.parameters.iter().zip(values) {
        let slot = match p.target {
            Target::Mass => &mut m.mass,
            Target::Inertia("Ixx") => &mut m.Ixx,
            Target::Inertia("Iyy") => &mut m.Iyy,
            Target::Inertia("Izz") => &mut m.Izz,
            Target::Inertia(_) => &mut m.Ixz,
            _ => continue,
        };
        *slot = applied(p.apply, *slot, v);
    }
    m.check_positive()
        .map_err(|e| Error::Physics(format!("the case's mass and inertias: {e}")))
}

/// The derivatives of the aircraft's linear model, after the lattice for a geometry.
fn apply_derivatives(plan: &StudyPlan, values: &[f64], aircraft: &mut Aircraft) -> Result<()> {
    let mut any = false;
    for (p, &v) in plan.parameters.iter().zip(values) {
        let Target::Derivative(name) = &p.target else {
            continue;
        };
        any = true;
        let kind = aircraft.aero.kind();
        let slot = aircraft
            .aero
            .linear_mut()
            .and_then(|d| d.get_mut(name))
            .ok_or_else(|| {
                Error::InvalidInput(format!(
                    "aero.{name}: the aircraft has the {kind} aero model, not the linear derivatives a derivative parameter sets"
                ))
            })?;
        *slot = applied(p.apply, *slot, v);
    }
    if any {
        aircraft.validate()?;
    }
    Ok(())
}
