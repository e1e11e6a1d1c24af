//! # dynstab — stability derivatives and flight dynamics
//!
//! From geometry to flight dynamics with the library alone: a vortex-lattice analysis of a
//! built-in UAV, an aircraft built from its derivatives and a mass, trim and the named modes.
//!
//! ```
//! use dynstab::aero::vlm::{self, Condition, Options};
//! use dynstab::aircraft::{FlightCondition, MassProperties, aircraft_from_lattice};
//! use dynstab::linear::{ModeName, analyse, linearize};
//! use dynstab::trim::{TrimTarget, trim};
//!
//! # fn main() -> dynstab::Result<()> {
//! // Geometry: a built-in AVL file (or any `.avl` / geometry `.toml` path).
//! let geometry = dynstab::io::load_geometry("uav")?;
//! // Aerodynamics: the steady vortex lattice at α = 2°, derivatives per radian.
//! let at = Condition { alpha: 2f64.to_radians(), beta: 0.0, mach: geometry.mach };
//! let lattice = vlm::analyse(&geometry, &at, &Options::default())?;
//! // Aircraft: those derivatives with a mass (kg, kg·m² about the CG), flown at 25 m/s.
//! let mass = MassProperties { mass: 12.0, Ixx: 1.1, Iyy: 1.6, Izz: 2.5, Ixz: 0.0, xcg: None };
//! let condition = FlightCondition { speed: 25.0, altitude: 0.0, density: None };
//! let uav = aircraft_from_lattice("uav", &lattice, mass, 1.0, condition)?;
//! // Trim and modes.
//! let level = TrimTarget::level(&uav);
//! let trimmed = trim(&uav, &level)?;
//! assert!(trimmed.alpha.to_degrees().abs() < 15.0);
//! let modes = analyse(&linearize(&uav, &level)?)?;
//! let short_period = modes.mode(ModeName::ShortPeriod).expect("a stable airframe has one");
//! assert!(short_period.damping_ratio.unwrap() > 0.0);
//! # Ok(())
//! # }
//! ```
//!
//! The library is organised as the problem is; data flows one way, geometry → aero →
//! aircraft → dynamics / trim → linear / estimate → report, with `io` (every file format)
//! above them, used by no domain module, and `numerics` and `files` underneath (the layer table
//! in docs/architecture.md, checked by `tools/check_layers.py`):
//!
//! | module | what |
//! |---|---|
//! | [`numerics`] | general numerics: finite-difference Jacobian, Newton, multilinear interpolation, matrix exponential, least squares, Levenberg–Marquardt, Fourier, differentiation, ODE integrators |
//! | [`atmosphere`] | ISA 1976 standard atmosphere |
//! | [`geometry`] | lifting surfaces, sections, controls and the vortex lattice |
//! | [`aero`] | aerodynamic models behind the [`aero::AeroModel`] trait ([`aero::Aerodynamics`]: linear derivatives, nonlinear tables, the F-16, any other), and the vortex-lattice solver |
//! | [`propulsion`] | engine models: the [`propulsion::PropulsionModel`] trait, a thrust table with engine lag and the F-16's engine |
//! | [`aircraft`] | aircraft description (reference geometry, mass and CG, flight condition, aero and propulsion models); built-ins |
//! | [`dynamics`] | 6-DOF rigid-body equations, wind, control inputs, simulation |
//! | [`trim`] | steady flight: straight (level, climbing) and turning |
//! | [`linear`] | linearization, eigenmodes, transfer functions, Bode, Dutch roll under disturbances |
//! | [`flying_qualities`] | MIL-F-8785C levels from the modes |
//! | [`scenario`] | a simulation job: aircraft, inputs, wind, options |
//! | [`sweep`] | derivative sensitivity: one run per value, responses classified |
//! | [`estimate`] | derivatives from forced/free-oscillation time histories and static sweeps |
//! | [`table`] | named numeric columns (time-history records, sweeps) |
//! | [`files`] | output files: atomic writes that never replace an input |
//! | [`report`] | presentation: the figure model, figure builders and their rendering |
//! | [`commands`] | one module per `dynstab` command: its typed request, its `run` and its result document (what the CLI and the Python package call) |
//! | [`io`] | every file format (AVL, geometry, aircraft and scenario TOML, CSV records, inputs, trajectories, result CSVs) and the choice of reader for a path |
//!
//! Conventions (axes, signs, nondimensional rates) are in `docs/conventions.md`; everything is
//! SI and radians internally. The papers and books cited in the code are listed in
//! `docs/references.md`.

pub mod aero;
pub mod aircraft;
pub mod atmosphere;
pub mod commands;
pub mod dynamics;
pub mod error;
pub mod estimate;
pub mod files;
pub mod flying_qualities;
pub mod geometry;
pub mod identify;
pub mod io;
pub mod limits;
pub mod linear;
pub mod numerics;
pub mod propulsion;
pub mod report;
pub mod scenario;
pub mod sweep;
pub mod table;
pub mod trim;
pub mod validity;

pub use error::{Error, Result};
