//! File formats: reading and writing the files users bring and take away.

pub mod avl;
pub mod csv_out;
pub mod table;
pub mod trajectory;
