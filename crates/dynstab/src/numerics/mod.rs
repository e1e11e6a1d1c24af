//! General numerical methods shared by trim, linearization and the aerodynamic tables.

pub mod interp;
pub mod jacobian;
pub mod newton;
