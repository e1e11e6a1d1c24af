//! Monte Carlo ensembles of 6-DOF simulations (placeholder).
