//! Output for people: figures and text tables.

pub mod figure;
#[cfg(feature = "plot")]
mod render;
pub mod time_history;
