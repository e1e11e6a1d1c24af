//! Presentation: the figure model ([`figure`]), the figure builders of every command's
//! results ([`figures`], [`time_history`]) and their rendering to SVG and PNG (behind the
//! default `plot` feature). The result documents themselves belong to their commands
//! (`crate::commands`); the stability report's HTML page is `commands::report::html`.

pub mod figure;
pub mod figures;
pub mod markup;
pub mod mode_shapes;
#[cfg(feature = "plot")]
mod render;
pub mod span_loading;
pub mod three_view;
pub mod time_history;
pub mod view3d;
