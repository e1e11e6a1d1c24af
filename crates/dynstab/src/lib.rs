//! # dynstab — stability derivatives and flight dynamics
//!
//! The library is organised as the problem is (geometry → aerodynamics → flight mechanics):
//!
//! | module | what |
//! |---|---|
//! | [`atmosphere`] | ISA 1976 standard atmosphere |
//! | [`aircraft`] | aircraft description (reference geometry, mass, flight condition) and its TOML file |
//! | [`aero`] | aerodynamic models: any model behind the [`aero::AeroModel`] trait ([`aero::Aerodynamics`]: linear derivatives, nonlinear tables, others) |
//! | [`geometry`] | lifting surfaces, sections, controls and the vortex lattice (AVL files via [`io::avl`]) |
//! | [`dynamics`] | 6-DOF rigid-body equations, integrators, control inputs, simulation |
//! | [`trim`] | steady-flight trim |
//! | [`propulsion`] | engine models: the [`propulsion::PropulsionModel`] trait and a thrust table |
//! | [`numerics`] | finite-difference Jacobian, Newton's method, multilinear interpolation |
//! | [`linear`] | linearization, eigenmodes, transfer functions, Bode, Dutch roll under disturbances |
//! | [`flying_qualities`] | MIL-F-8785C levels from the modes |
//! | [`scenario`] | a simulation job: aircraft, inputs, wind, options; the scenario file |
//! | [`sweep`] | derivative sensitivity: one run per value, responses classified |
//! | [`estimate`] | derivatives from forced/free-oscillation time histories and static sweeps (`dynstab fit`) |
//! | [`io`] | file formats: numeric CSV tables, trajectory CSV, AVL `.avl`/`.mass` |
//! | [`report`] | plots and tables |
//!
//! Conventions (axes, signs, nondimensional rates) are in `docs/conventions.md`; everything is
//! SI and radians internally.

pub mod aero;
pub mod aircraft;
pub mod atmosphere;
pub mod dynamics;
pub mod error;
pub mod estimate;
pub mod flying_qualities;
pub mod geometry;
pub mod io;
pub mod linear;
pub mod numerics;
pub mod propulsion;
pub mod report;
pub mod scenario;
pub mod sweep;
pub mod trim;

pub use error::{Error, Result};
