//! Explicit Runge–Kutta integrators for ordinary differential equations x' = f(t, x) over
//! fixed-size state vectors.
//!
//! - [`rk4_step`]: the classic fourth-order method with a fixed step (Khandey et al.'s method).
//! - [`Dopri5`]: Dormand–Prince 5(4) with embedded error estimate and step-size control
//!   (Dormand & Prince, J. Comp. Appl. Math. 6, 1980; Hairer, Nørsett & Wanner, *Solving ODEs I*,
//!   §II.4–5), advancing over one interval and landing exactly on its end.
//!
//! Both take the right-hand side as a closure `f(t, x)`; the simulation builds one closure per
//! interval between control switches, so inputs never change inside a step.

use nalgebra::SVector;

use crate::error::{Error, Result};

/// One classic RK4 step of size `h` from (t, x).
#[inline]
pub fn rk4_step<const N: usize>(
    f: &impl Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t: f64,
    x: &SVector<f64, N>,
    h: f64,
) -> SVector<f64, N> {
    let k1 = f(t, x);
    let k2 = f(t + 0.5 * h, &(x + k1 * (0.5 * h)));
    let k3 = f(t + 0.5 * h, &(x + k2 * (0.5 * h)));
    let k4 = f(t + h, &(x + k3 * h));
    x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

/// Error-control settings of [`Dopri5`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Relative tolerance per component.
    pub relative: f64,
    /// Absolute tolerance per component.
    pub absolute: f64,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance {
            relative: 1e-8,
            absolute: 1e-10,
        }
    }
}

/// Statistics of an adaptive integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StepStats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
}

// Dormand–Prince 5(4) tableau.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// Fifth-order weights (also the last stage: first-same-as-last).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Fifth minus fourth-order weights: the local error estimate.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// An adaptive Dormand–Prince 5(4) integrator that keeps its step-size suggestion and
/// statistics from one interval to the next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5 {
    /// Error tolerance.
    pub tolerance: Tolerance,
    /// Maximum steps per call of [`Dopri5::advance`].
    pub max_steps: usize,
    /// Trial size of the next step, s.
    pub next_step: f64,
    /// Accepted and rejected steps so far.
    pub stats: StepStats,
}

impl Dopri5 {
    /// A new integrator with first trial step `first_step`.
    pub fn new(tolerance: Tolerance, first_step: f64) -> Self {
        Dopri5 {
            tolerance,
            max_steps: 1_000_000,
            next_step: first_step,
            stats: StepStats::default(),
        }
    }

    /// Integrates from `t0` to `t1`, landing exactly on `t1`.
    ///
    /// Fails when the step size underflows (stiff or singular right-hand side) or after
    /// `max_steps` steps.
    pub fn advance<const N: usize>(
        &mut self,
        f: &impl Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
        t0: f64,
        t1: f64,
        x0: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>> {
        let (tol, max_steps) = (self.tolerance, self.max_steps);
        let h = &mut self.next_step;
        let stats = &mut self.stats;
        let mut t = t0;
        let mut x = *x0;
        let span = t1 - t0;
        if span <= 0.0 {
            return Ok(x);
        }
        let mut k1 = f(t, &x);
        let mut steps = 0;
        while t < t1 {
            steps += 1;
            if steps > max_steps {
                return Err(Error::Numerical(format!(
                    "dopri5 needed more than {max_steps} steps between t = {t0} s and {t1} s"
                )));
            }
            let mut step = h.min(t1 - t);
            // Land exactly on t1 rather than leaving a sliver for the next step.
            let last = t + step >= t1 - 1e-12 * span.max(1.0);
            if last {
                step = t1 - t;
            }
            if step < 1e-14 * t1.abs().max(1.0) {
                return Err(Error::Numerical(format!(
                    "dopri5 step size underflow at t = {t} s (stiff or singular equations)"
                )));
            }
            let (x_new, k7, err) = dopri5_trial(f, t, &x, &k1, step, &tol);
            if !err.is_finite() || x_new.iter().any(|v| !v.is_finite()) {
                // A non-finite trial is treated as a rejected step with a much smaller size.
                stats.rejected += 1;
                *h = step * 0.1;
                continue;
            }
            let factor = if err == 0.0 {
                5.0
            } else {
                (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
            };
            if err <= 1.0 {
                stats.accepted += 1;
                t = if last { t1 } else { t + step };
                x = x_new;
                k1 = k7;
                // Keep the untruncated step suggestion when the last step was cut to land on t1.
                *h = if last {
                    h.max(step * factor)
                } else {
                    step * factor
                };
            } else {
                stats.rejected += 1;
                *h = step * factor.min(1.0);
            }
        }
        Ok(x)
    }
}

/// One Dormand–Prince 5(4) trial step of size `step` from (t, x) with k1 = f(t, x): the
/// fifth-order solution, its derivative k7 (first-same-as-last: the next step's k1) and the
/// scaled RMS norm of the embedded error estimate (Hairer, Nørsett & Wanner, §II.4, eq. 4.11).
#[inline]
fn dopri5_trial<const N: usize>(
    f: &impl Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t: f64,
    x: &SVector<f64, N>,
    k1: &SVector<f64, N>,
    step: f64,
    tol: &Tolerance,
) -> (SVector<f64, N>, SVector<f64, N>, f64) {
    let (x, k1) = (*x, *k1);
    let k2 = f(t + C2 * step, &(x + k1 * (A21 * step)));
    let k3 = f(t + C3 * step, &(x + (k1 * A31 + k2 * A32) * step));
    let k4 = f(
        t + C4 * step,
        &(x + (k1 * A41 + k2 * A42 + k3 * A43) * step),
    );
    let k5 = f(
        t + C5 * step,
        &(x + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * step),
    );
    let k6 = f(
        t + step,
        &(x + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * step),
    );
    let x_new = x + (k1 * B1 + k3 * B3 + k4 * B4 + k5 * B5 + k6 * B6) * step;
    let k7 = f(t + step, &x_new);
    let err_vec = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * step;
    // Hairer's scaled RMS error norm.
    let mut sum = 0.0;
    for i in 0..N {
        let scale = tol.absolute + tol.relative * x[i].abs().max(x_new[i].abs());
        sum += (err_vec[i] / scale).powi(2);
    }
    (x_new, k7, (sum / N as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    /// Harmonic oscillator x'' = −ω²x: exact solution x = cos ωt, v = −ω sin ωt.
    fn oscillator(_t: f64, x: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(x[1], -4.0 * x[0])
    }

    fn rk4_error(h: f64) -> f64 {
        let n = (2.0 / h).round() as usize;
        let mut x = Vector2::new(1.0, 0.0);
        for i in 0..n {
            x = rk4_step(&oscillator, i as f64 * h, &x, h);
        }
        let t = n as f64 * h;
        ((x[0] - (2.0 * t).cos()).powi(2) + (x[1] + 2.0 * (2.0 * t).sin()).powi(2)).sqrt()
    }

    #[test]
    fn rk4_is_fourth_order() {
        // Order = log2(e(h)/e(h/2)); asymptotically 4. Checked on three successive halvings.
        let hs = [0.1, 0.05, 0.025, 0.0125];
        let errors: Vec<f64> = hs.iter().map(|&h| rk4_error(h)).collect();
        for w in errors.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!((order - 4.0).abs() < 0.2, "measured order {order}");
        }
    }

    #[test]
    fn dopri5_meets_its_tolerance() {
        // Linear decaying oscillation x'' + 0.2x' + 4x = 0 over 10 s with an exact solution.
        let f = |_t: f64, x: &Vector2<f64>| Vector2::new(x[1], -4.0 * x[0] - 0.2 * x[1]);
        let (zeta_w, wd) = (0.1, (4.0f64 - 0.01).sqrt());
        let exact = |t: f64| (-zeta_w * t).exp() * ((wd * t).cos() + zeta_w / wd * (wd * t).sin());
        for rtol in [1e-6, 1e-9] {
            let tol = Tolerance {
                relative: rtol,
                absolute: rtol * 1e-2,
            };
            let mut solver = Dopri5::new(tol, 0.1);
            let x = solver
                .advance(&f, 0.0, 10.0, &Vector2::new(1.0, 0.0))
                .unwrap();
            let stats = solver.stats;
            let err = (x[0] - exact(10.0)).abs();
            // Global error is within a small multiple of the local tolerance over ~3 periods.
            assert!(err < 50.0 * rtol, "rtol {rtol}: error {err}");
            assert!(stats.accepted > 5);
        }
    }

    #[test]
    fn dopri5_reports_step_limit() {
        let f = |_t: f64, x: &Vector2<f64>| Vector2::new(x[1], -1e6 * x[0]);
        let mut solver = Dopri5::new(Tolerance::default(), 0.1);
        solver.max_steps = 50;
        let r = solver.advance(&f, 0.0, 100.0, &Vector2::new(1.0, 0.0));
        assert!(matches!(r, Err(Error::Numerical(_))));
    }
}
