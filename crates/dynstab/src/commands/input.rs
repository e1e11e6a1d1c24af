//! The one place where a command's input becomes an aircraft: a built-in aircraft or aircraft
//! TOML (with `--speed`, `--altitude`, `--density`, `--xcg` applied), or — with `--mass
//! FILE.mass` — a geometry (AVL `.avl`, geometry TOML or built-in geometry) whose aircraft is
//! built by the vortex lattice trimmed at `--speed` or `--cl`, with the apparent mass of its
//! lifting surfaces ([`crate::aircraft::aircraft_from_geometry`]). Every command that flies an
//! aircraft (`trim`, `modes`, `bode`, `simulate`, `sweep`, `dutch-roll`, `report`, `export
//! jsbsim`, `export state-space`) takes its aircraft from here, so every option reaches every
//! command.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::{LimitsRequest, Switch};
use crate::aero::vlm::VortexCore;
use crate::aircraft::{
    Aircraft, GeometryAircraft, GeometryFlight, GeometryMass, aircraft_from_geometry,
};
use crate::error::{Error, Result, ResultExt};
use crate::geometry::{Discretization, Geometry};
use crate::io::{avl, load_geometry};
use crate::limits::Limits;

/// The vortex kernel of a lattice (`--vortex-core auto|off|avl|avl-off`; docs/vlm.md, "Vortex
/// core").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VortexCoreChoice {
    /// By the geometry's format: AVL's finite core ([`VortexCoreChoice::Avl`]) for an AVL
    /// geometry (an `.avl` file or a built-in geometry, which are AVL files), since AVL users
    /// expect AVL's numbers (AVL always runs with its core); the singular kernel
    /// ([`VortexCoreChoice::Off`]) for a geometry TOML, which follows dynstab's own lattice
    /// rules.
    #[default]
    Auto,
    /// Singular Biot–Savart (no core).
    Off,
    /// AVL's default finite core (Leishman R⁴, VRCOREC 0, VRCOREW 2).
    Avl,
    /// AVL's kernel with VRCOREC = VRCOREW = 0 (a 10⁻⁴-width core within each component).
    AvlOff,
}

impl VortexCoreChoice {
    /// The lattice's kernel for this choice on `geometry` ([`VortexCoreChoice::Auto`] by its
    /// lattice rules, which are AVL's exactly when it was read from an AVL file).
    pub fn core_for(self, geometry: &Geometry) -> VortexCore {
        match self {
            VortexCoreChoice::Auto => match geometry.discretization {
                Discretization::Avl => VortexCore::AVL_DEFAULT,
                Discretization::Dynstab => VortexCore::Off,
            },
            VortexCoreChoice::Off => VortexCore::Off,
            VortexCoreChoice::Avl => VortexCore::AVL_DEFAULT,
            VortexCoreChoice::AvlOff => VortexCore::Avl {
                chord_fraction: 0.0,
                width_fraction: 0.0,
            },
        }
    }
}

/// The aircraft of a command and the flight condition it is taken at.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct AircraftInput {
    /// A built-in aircraft (`dynstab list`), an aircraft TOML file, or — with `mass` — a
    /// geometry: an AVL `.avl`, a geometry TOML or a built-in geometry.
    pub aircraft: String,
    /// AVL mass file (mass, inertia, CG; its g and ρ): makes `aircraft` a geometry, its
    /// derivatives computed by the vortex lattice at the trimmed state (α for the weight, the
    /// elevator for Cm = 0 about the file's CG).
    pub mass: Option<PathBuf>,
    /// True airspeed, m/s: the reference flight of a geometry (or give `cl`), or the new
    /// reference speed of an aircraft file (default: the file's condition).
    pub speed: Option<f64>,
    /// Geometric altitude, m: of a geometry's reference flight (default 0), or the new
    /// reference altitude of an aircraft file (default: the file's condition).
    pub altitude: Option<f64>,
    /// Lift coefficient of a geometry's level reference flight (instead of `speed`).
    pub cl: Option<f64>,
    /// Air density, kg/m³ (default: the mass file's ρ for a geometry, else ISA at the
    /// altitude; for an aircraft file, its condition's).
    pub density: Option<f64>,
    /// CG as a fraction of the reference chord aft of its leading edge (default: the file's
    /// `[mass] xcg`, else its moment reference point; a geometry's, the mass file's CG).
    /// Aerodynamic moments are transferred to this CG; mass and inertia stay as given.
    pub xcg: Option<f64>,
    /// Apparent (added) mass and inertia of a geometry's lifting surfaces, as AVL's
    /// eigenmode analysis takes it.
    pub apparent_mass: Switch,
    /// Vortex kernel of a geometry's lattice.
    pub vortex_core: VortexCoreChoice,
    /// An aircraft TOML document given inline instead of a file (docs/aircraft-format.md):
    /// how the Python package passes an edited aircraft object and a study worker receives
    /// one, as plain data. `aircraft` is then only the name errors call it by (it may be
    /// empty); not with `mass` (a geometry is a file or a built-in).
    pub aircraft_toml: Option<String>,
}

impl LoadedAircraft {
    /// The vortex kernel that ran, for an aircraft built from a geometry (`None` otherwise):
    /// what a command's document states as its `vortex_core` ([`VortexCore::describe`]).
    pub fn vortex_core(&self) -> Option<VortexCore> {
        self.geometry.as_ref().map(|g| g.trim.analysis.vortex_core)
    }
}

/// An aircraft ready to fly, with what it was built from.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedAircraft {
    /// The aircraft, at the requested condition and CG.
    pub aircraft: Aircraft,
    /// For a geometry: the trimmed lattice, its analysis and the apparent mass.
    pub geometry: Option<GeometryAircraft>,
    /// What a user should know about how it was built (the CLI prints them as `note:`).
    pub notes: Vec<String>,
}

impl AircraftInput {
    /// An input naming a built-in aircraft or aircraft file, every option at its default.
    pub fn named(aircraft: impl Into<String>) -> AircraftInput {
        AircraftInput {
            aircraft: aircraft.into(),
            ..AircraftInput::default()
        }
    }

    /// Whether the input is a geometry (a mass file was given).
    pub fn is_geometry(&self) -> bool {
        self.mass.is_some()
    }

    /// The files this input reads (an output must never replace one of them).
    pub fn files(&self) -> Vec<PathBuf> {
        let mut files = Vec::new();
        if self.aircraft_toml.is_none() {
            files.push(PathBuf::from(&self.aircraft));
        }
        files.extend(self.mass.clone());
        files
    }

    /// Builds the aircraft ([`AircraftInput::load_within`] the library's default caps, 4 GiB
    /// and 60 s, as `derivatives` applies without `--max-memory`/`--max-cpu`).
    pub fn load(&self) -> Result<LoadedAircraft> {
        self.load_within(&LimitsRequest::default())
    }

    /// Builds the aircraft (see the module documentation); a geometry's lattice is refused
    /// before it is built if its estimated memory or processor time passes `limits` (the
    /// request's `max_memory`/`max_cpu`, where the command has them), as `derivatives` refuses
    /// it.
    pub fn load_within(&self, limits: &LimitsRequest) -> Result<LoadedAircraft> {
        if let Some(text) = &self.aircraft_toml {
            if self.mass.is_some() {
                return Err(Error::Request(
                    "an inline aircraft (aircraft_toml) takes no mass file: --mass makes the input a geometry file".into(),
                ));
            }
            let label = if self.aircraft.trim().is_empty() {
                "inline aircraft".to_string()
            } else {
                format!("inline aircraft '{}'", self.aircraft)
            };
            self.refuse_geometry_options()?;
            let aircraft = Aircraft::from_toml_str(text, &label)?;
            return self.at_requested_condition(aircraft);
        }
        if self.aircraft.trim().is_empty() {
            return Err(Error::Request(
                "no aircraft given: a built-in name (dynstab list), an aircraft file, or a geometry with --mass FILE.mass".into(),
            ));
        }
        match &self.mass {
            Some(mass) => self.load_geometry_with_mass(mass, &limits.limits()?),
            None => self.load_aircraft_file(),
        }
    }

    fn load_aircraft_file(&self) -> Result<LoadedAircraft> {
        let name = &self.aircraft;
        if name.to_ascii_lowercase().ends_with(".avl") {
            return Err(Error::Request(format!(
                "'{name}' is a geometry: give its mass with --mass FILE.mass and the flight with --speed or --cl"
            )));
        }
        self.refuse_geometry_options()?;
        self.at_requested_condition(Aircraft::load_named_or_file(name)?)
    }

    /// `aircraft` (already built, e.g. a study's variant of an aircraft file) at this input's
    /// condition, CG and density, as an aircraft file is loaded.
    pub fn load_aircraft_value(&self, aircraft: Aircraft) -> Result<LoadedAircraft> {
        self.refuse_geometry_options()?;
        self.at_requested_condition(aircraft)
    }

    /// Refuses the options that apply to a geometry only, for an aircraft file.
    fn refuse_geometry_options(&self) -> Result<()> {
        if self.cl.is_some() {
            return Err(Error::Request(
                "--cl applies to a geometry, which needs --mass FILE.mass".into(),
            ));
        }
        if !matches!(
            self.vortex_core,
            VortexCoreChoice::Auto | VortexCoreChoice::Off
        ) {
            return Err(Error::Request(
                "--vortex-core applies to a geometry's lattice, which needs --mass FILE.mass"
                    .into(),
            ));
        }
        Ok(())
    }

    /// An aircraft file's aircraft at the requested CG, condition and density.
    fn at_requested_condition(&self, mut aircraft: Aircraft) -> Result<LoadedAircraft> {
        if let Some(x) = self.xcg {
            aircraft = aircraft
                .with_xcg(x)
                .map_err(|e| Error::Request(format!("--xcg: {e}")))?;
        }
        if self.speed.is_some() || self.altitude.is_some() {
            aircraft = aircraft.at_condition(self.speed, self.altitude)?;
        }
        if let Some(rho) = self.density {
            aircraft = aircraft.with_density(rho)?;
        }
        Ok(LoadedAircraft {
            aircraft,
            geometry: None,
            notes: Vec::new(),
        })
    }

    /// A geometry's flight condition is given by `speed` or `cl`, exactly one (checked before
    /// any file is read, and again for a study's variants).
    fn check_flight_condition(&self) -> Result<()> {
        if self.speed.is_some() == self.cl.is_some() {
            return Err(Error::Request(format!(
                "the geometry '{}' with --mass needs its flight condition: either --speed (m/s) or --cl, {}",
                self.aircraft,
                if self.speed.is_some() {
                    "not both"
                } else {
                    "neither was given"
                }
            )));
        }
        Ok(())
    }

    fn load_geometry_with_mass(
        &self,
        mass_path: &std::path::Path,
        limits: &Limits,
    ) -> Result<LoadedAircraft> {
        self.check_flight_condition()?;
        let geometry = load_geometry(&self.aircraft)?;
        let file = avl::read_mass(mass_path)?;
        self.load_geometry_parts(geometry, file, &mass_path.display().to_string(), limits, 0)
    }

    /// The aircraft of `geometry` with the mass distribution `file` (read from `mass_source`,
    /// the name its errors give), as `--mass` builds it, its lattice solved on `threads`
    /// threads (0: all, 1: sequentially): how a study builds each variant of a geometry
    /// without writing it to a file. The flight condition and options are this input's.
    pub fn load_geometry_parts(
        &self,
        geometry: Geometry,
        file: avl::MassDistribution,
        mass_source: &str,
        limits: &Limits,
        threads: usize,
    ) -> Result<LoadedAircraft> {
        self.check_flight_condition()?;
        // The user's inertias as a rigid body's, named by their file, before the lattice is
        // built or the apparent inertia added (docs/geometry-format.md).
        file.properties.check_rigid_body().map_err(|e| {
            Error::Physics(format!(
                "{mass_source}: the mass and inertias it sums to about the CG: {e}"
            ))
        })?;
        let mass = GeometryMass {
            properties: file.properties,
            cg_m: file.cg,
            length_unit_m: file.length_unit,
            gravity: file.gravity,
            density: file.density,
        };
        let flight = GeometryFlight {
            speed: self.speed,
            lift_coefficient: self.cl,
            altitude: self.altitude.unwrap_or(0.0),
            density: self.density,
            apparent_mass: self.apparent_mass.is_on(),
            threads,
            vortex_core: self.vortex_core.core_for(&geometry),
            memory_limit: Some(limits.max_memory_bytes),
            cpu_limit_s: Some(limits.max_cpu_seconds),
        };
        let built = aircraft_from_geometry(geometry, &mass, &flight)
            .context_with(|| format!("building the aircraft of '{}'", self.aircraft))?;
        let mut notes: Vec<String> = built
            .notes
            .iter()
            .chain(&built.trim.analysis.notes)
            .cloned()
            .collect();
        notes.push(trim_note(&built));
        let aircraft = match self.xcg {
            // With the apparent inertia in the tensor the rigid-body check was made on the
            // mass file's share (above); only the CG moves here.
            Some(x) if built.apparent.is_some() => {
                let mut a = built.aircraft.clone();
                a.mass.xcg = Some(crate::error::require_finite("--xcg", x)?);
                a.validate_with_apparent_inertia()
                    .map_err(|e| Error::Request(format!("--xcg: {e}")))?;
                a
            }
            Some(x) => built
                .aircraft
                .with_xcg(x)
                .map_err(|e| Error::Request(format!("--xcg: {e}")))?,
            None => built.aircraft.clone(),
        };
        Ok(LoadedAircraft {
            aircraft,
            geometry: Some(built),
            notes,
        })
    }
}

/// The note that says how a geometry's aircraft was trimmed.
fn trim_note(built: &GeometryAircraft) -> String {
    let deflections: String = built
        .trim
        .deflections
        .iter()
        .filter(|(_, d)| *d != 0.0)
        .map(|(n, d)| format!(", {n} = {:.4} deg (file sign)", d.to_degrees()))
        .collect();
    format!(
        "{} from its geometry: {} vortices, trimmed at CL = {:.4}, alpha = {:.4} deg{deflections}",
        built.aircraft.name,
        built.trim.analysis.n_vortices,
        built.lift_coefficient,
        built.trim.alpha.to_degrees(),
    )
}
