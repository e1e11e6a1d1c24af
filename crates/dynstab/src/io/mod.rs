//! File formats: reading and writing the files users bring and take away.

pub mod aircraft_toml;
pub mod avl;
pub mod table;
pub mod trajectory;
