//! Animated mode shapes and phasor plots for the report. Placeholder.
