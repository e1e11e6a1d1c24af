//! Output for people: figures and text tables.

pub mod plot;
