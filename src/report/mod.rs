//! Output for people: figures and text tables.

pub mod plot;
pub mod time_history;
