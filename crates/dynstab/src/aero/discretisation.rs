//! Discretisation error of a lattice result (placeholder: filled by the lattice error-estimate
//! work).
