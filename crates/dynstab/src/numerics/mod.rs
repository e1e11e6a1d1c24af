//! General numerical methods, free of any aircraft knowledge. Each file documents its method
//! and the reference it follows, and tests it against analytic results.
//!
//! | module | what |
//! |---|---|
//! | [`expm`] | matrix exponential (scaling and squaring) |
//! | [`least_squares`] | affine least squares with standard errors, straight-line slope |
//! | [`levenberg_marquardt`] | nonlinear least squares over any residual function |
//! | [`fourier`] | Fourier in-phase/quadrature integrals and harmonics over whole periods |
//! | [`differentiate`] | derivative of uniformly sampled data (4th-order central differences) |
//! | [`ode`] | Runge–Kutta integrators: fixed-step RK4 and adaptive Dormand–Prince 5(4) |
//! | [`interp`] | multilinear interpolation on rectilinear grids (aerodynamic and thrust tables) |
//! | [`jacobian`] | central-difference Jacobians (linearization, Newton) |
//! | [`newton`] | damped Newton iteration on a square system (trim) |
//! | [`statistics`] | mean, standard deviation and percentiles of samples (Monte Carlo) |

pub mod differentiate;
pub mod expm;
pub mod fourier;
pub mod interp;
pub mod jacobian;
pub mod least_squares;
pub mod levenberg_marquardt;
pub mod newton;
pub mod ode;
pub mod statistics;
