//! Monte Carlo bands of frequency responses (placeholder).
