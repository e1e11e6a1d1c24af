//! Propagation of derivative uncertainty into the modes (placeholder).
