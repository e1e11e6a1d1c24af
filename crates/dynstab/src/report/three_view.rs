//! The three-view (top, front, side) drawing of a lattice. Placeholder.
