//! `dynstab study PLAN.toml`: a design study — one base aircraft or geometry, parameters
//! addressed by path (geometry transforms per surface, section fields, mass and CG, flight
//! condition, derivatives), sampled on a grid, a Latin hypercube or by Monte Carlo, each case
//! run through geometry → lattice → trim → modes → levels (docs/studies.md).

#[cfg(feature = "plot")]
pub mod html;
pub mod table;
