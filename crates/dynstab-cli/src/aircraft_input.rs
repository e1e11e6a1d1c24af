//! The aircraft argument of the commands that fly one (`modes`, `trim`, `simulate`, `bode`):
//! an aircraft TOML or built-in aircraft as before, or — with `--mass FILE.mass` — a geometry
//! (AVL `.avl`, geometry TOML or built-in geometry) whose aircraft is built on the fly by the
//! vortex lattice, trimmed at `--airspeed` or `--cl`, with the apparent mass of its lifting
//! surfaces (`dynstab::aircraft::aircraft_from_geometry`).

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use dynstab::aircraft::{
    Aircraft, GeometryAircraft, GeometryFlight, GeometryMass, aircraft_from_geometry,
};
use dynstab::geometry::Geometry;
use dynstab::io::avl;
use dynstab::linear::{Linearization, avl_linearization};

/// On or off.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Switch {
    On,
    Off,
}

/// Which linearization `modes` takes of an aircraft built from a geometry.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum LinearizationKind {
    /// dynstab's: level flight (pitch angle = alpha), thrust along body x balancing the drag.
    Dynstab,
    /// AVL's eigenmode system (MODE/SYSMAT): the lattice's trimmed state at the pitch angle
    /// `--elevation` (AVL's default 0), no thrust, AVL's apparent-mass equations.
    Avl,
}

/// Flags that make the aircraft argument a geometry.
#[derive(Args, Debug, Clone)]
pub struct GeometryInput {
    /// AVL mass file: the aircraft argument is then a geometry (.avl, geometry TOML or built-in
    /// geometry) flown with this mass, its derivatives computed by the vortex lattice at the
    /// trimmed state (alpha for the weight, elevator for Cm = 0 about the file's CG).
    #[arg(long, value_name = "FILE.mass")]
    pub mass: Option<PathBuf>,
    /// Airspeed of the reference flight of a geometry, m/s.
    #[arg(long, value_name = "M_S")]
    pub airspeed: Option<f64>,
    /// Lift coefficient of the reference flight of a geometry (instead of --airspeed).
    #[arg(long, value_name = "CL")]
    pub cl: Option<f64>,
    /// Air density for a geometry, kg/m³ (default: the mass file's rho, else ISA at 0 m).
    #[arg(long, value_name = "KG_M3")]
    pub rho: Option<f64>,
    /// Apparent (added) mass and inertia of the lifting surfaces, as AVL's eigenmode analysis
    /// takes it (geometry input only).
    #[arg(long, value_enum, default_value = "on")]
    pub apparent_mass: Switch,
    /// Linearization of a geometry's aircraft (`modes` only): dynstab's level-flight one, or
    /// AVL's eigenmode system, whose eigenvalues are AVL's `mode` eigenvalues
    /// (docs/avl-modes.md).
    #[arg(long, value_enum, default_value = "dynstab")]
    pub linearization: LinearizationKind,
    /// Pitch angle of AVL's eigenmode system, degrees (AVL's run-case "elevation"; AVL's
    /// default 0 linearises about body x horizontal whatever alpha is). With
    /// `--linearization avl` only.
    #[arg(long, value_name = "DEG")]
    pub elevation: Option<f64>,
    /// Vortex kernel of a geometry's lattice: off (singular Biot–Savart), avl (AVL's default
    /// finite core, VRCOREC 0, VRCOREW 2) or avl-off (AVL's kernel with both fractions 0);
    /// docs/vlm.md, "Vortex core".
    #[arg(long, value_enum, default_value = "off")]
    pub vortex_core: crate::derivatives::VortexCoreArg,
}

impl GeometryInput {
    /// The aircraft named by `name_or_path`, with `--xcg` applied (dynstab's linearization
    /// only: `--linearization avl` is for `modes`, through [`Self::load_linearized`]).
    pub fn load(&self, name_or_path: &str, cg: &crate::cg::CgArg) -> anyhow::Result<Aircraft> {
        if self.linearization == LinearizationKind::Avl || self.elevation.is_some() {
            bail!("--linearization avl and --elevation apply to `dynstab modes` only");
        }
        self.load_any(name_or_path, cg).map(|(ac, _)| ac)
    }

    /// The aircraft and, with `--linearization avl`, AVL's eigenmode system of it.
    pub fn load_linearized(
        &self,
        name_or_path: &str,
        cg: &crate::cg::CgArg,
    ) -> anyhow::Result<(Aircraft, Option<Linearization>)> {
        let avl = self.linearization == LinearizationKind::Avl;
        if self.elevation.is_some() && !avl {
            bail!(
                "--elevation is the pitch angle of AVL's system: give it with --linearization avl"
            );
        }
        if avl && self.mass.is_none() {
            bail!("--linearization avl needs a geometry with --mass FILE.mass");
        }
        if avl && cg.xcg.is_some() {
            bail!("--linearization avl takes the CG of the mass file; --xcg does not apply");
        }
        let (aircraft, built) = self.load_any(name_or_path, cg)?;
        let Some(built) = built.filter(|_| avl) else {
            return Ok((aircraft, None));
        };
        let elevation = self.elevation.unwrap_or(0.0);
        let lin = avl_linearization(&built, elevation.to_radians())
            .with_context(|| format!("AVL's eigenmode system of '{name_or_path}'"))?;
        eprintln!(
            "note: AVL's eigenmode system (--linearization avl): the lattice's trimmed state at pitch angle {elevation} deg, no thrust; the state is not an equilibrium when the pitch angle differs from alpha (residuals in the trim)"
        );
        if built.apparent.is_some() {
            eprintln!(
                "note: AVL's apparent-mass equations (m + M_a with its weight, I + J_a): the Jacobian check compares them with dynstab's 6-DOF model, whose apparent-mass terms differ by design (with --apparent-mass off the two agree)"
            );
        }
        Ok((aircraft, Some(lin)))
    }

    fn load_any(
        &self,
        name_or_path: &str,
        cg: &crate::cg::CgArg,
    ) -> anyhow::Result<(Aircraft, Option<GeometryAircraft>)> {
        let Some(mass_path) = &self.mass else {
            if name_or_path.to_ascii_lowercase().ends_with(".avl") {
                bail!(
                    "'{name_or_path}' is a geometry: give its mass with --mass FILE.mass and the flight with --airspeed or --cl"
                );
            }
            if self.airspeed.is_some() || self.cl.is_some() || self.rho.is_some() {
                bail!(
                    "--airspeed, --cl and --rho apply to a geometry, which needs --mass FILE.mass"
                );
            }
            if self.vortex_core != crate::derivatives::VortexCoreArg::Off {
                bail!(
                    "--vortex-core applies to a geometry's lattice, which needs --mass FILE.mass"
                );
            }
            return Ok((cg.load(name_or_path)?, None));
        };
        let built = self.build(name_or_path, mass_path)?;
        for note in built.notes.iter().chain(&built.trim.analysis.notes) {
            eprintln!("note: {note}");
        }
        eprintln!(
            "note: {} from its geometry: {} vortices, trimmed at CL = {:.4}, alpha = {:.4} deg{}",
            built.aircraft.name,
            built.trim.analysis.n_vortices,
            built.lift_coefficient,
            built.trim.alpha.to_degrees(),
            built
                .trim
                .deflections
                .iter()
                .filter(|(_, d)| *d != 0.0)
                .map(|(n, d)| format!(", {n} = {:.4} deg (file sign)", d.to_degrees()))
                .collect::<String>()
        );
        let aircraft = match cg.xcg {
            Some(x) => built
                .aircraft
                .with_xcg(x)
                .map_err(|e| anyhow::anyhow!("--xcg: {e}"))?,
            None => built.aircraft.clone(),
        };
        Ok((aircraft, Some(built)))
    }

    fn build(&self, name_or_path: &str, mass_path: &Path) -> anyhow::Result<GeometryAircraft> {
        let geometry = Geometry::load(name_or_path)?;
        let file = avl::read_mass(mass_path)?;
        let mass = GeometryMass {
            properties: file.properties,
            cg_m: file.cg,
            length_unit_m: file.length_unit,
            gravity: file.gravity,
            density: file.density,
        };
        let flight = GeometryFlight {
            speed: self.airspeed,
            lift_coefficient: self.cl,
            altitude: 0.0,
            density: self.rho,
            apparent_mass: self.apparent_mass == Switch::On,
            threads: 0,
            vortex_core: self.vortex_core.core(),
        };
        aircraft_from_geometry(geometry, &mass, &flight)
            .with_context(|| format!("building the aircraft of '{name_or_path}'"))
    }
}
