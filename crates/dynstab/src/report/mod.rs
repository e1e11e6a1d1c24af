//! Output for people and programs: the result documents of every command (`documents`), the
//! figures (figure model, builders, and rendering behind the default `plot` feature).

pub mod documents;
pub mod figure;
pub mod figures;
#[cfg(feature = "plot")]
pub mod html;
#[cfg(feature = "plot")]
mod render;
pub mod time_history;

pub use documents::*;
