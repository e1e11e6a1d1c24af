//! Seeded, reproducible Dryden lateral turbulence.
//!
//! The Dryden lateral spectrum (MIL-F-8785C 3.7.2.2) as a shaping filter on unit-intensity
//! white noise: H_v(s) = σ √τ (1 + √3 τ s)/(1 + τ s)², τ = L/V. With E[w(t)w(t+θ)] = δ(θ) its
//! output variance is σ² (∫|H(jω)|² dω/2π = σ²; tested). The filter is discretised exactly
//! for noise held constant over each sample step Δt (noise samples N(0, 1/Δt)); between
//! samples the gust is interpolated linearly, so it is a continuous function of time that any
//! integrator can evaluate at any t. The noise is xoshiro256** seeded through splitmix64 and
//! made Gaussian by Box–Muller, so the same seed always gives the same gust history.

use std::sync::Mutex;

use nalgebra::DMatrix;

use crate::error::Result;
use crate::numerics::expm::expm;

/// splitmix64 (Steele, Lea & Flood 2014): used to expand a seed into generator state.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// xoshiro256** (Blackman & Vigna 2018): a small, fast, seeded generator.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Xoshiro256 {
    s: [u64; 4],
}

impl Xoshiro256 {
    /// A generator seeded from `seed` through splitmix64 (never the all-zero state).
    pub fn new(seed: u64) -> Self {
        let mut sm = seed;
        Xoshiro256 {
            s: [
                splitmix64(&mut sm),
                splitmix64(&mut sm),
                splitmix64(&mut sm),
                splitmix64(&mut sm),
            ],
        }
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let result = self.s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = self.s[1] << 17;
        self.s[2] ^= self.s[0];
        self.s[3] ^= self.s[1];
        self.s[1] ^= self.s[2];
        self.s[0] ^= self.s[3];
        self.s[2] ^= t;
        self.s[3] = self.s[3].rotate_left(45);
        result
    }

    /// Uniform in (0, 1] (53 random bits; never 0, so ln is finite).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal sample (Box–Muller, cosine branch).
    pub fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

#[derive(Debug)]
struct Generated {
    rng: Xoshiro256,
    x: [f64; 2],
    samples: Vec<f64>,
}

/// Dryden lateral turbulence along east (body y for heading 0), m/s.
#[derive(Debug)]
pub struct DrydenLateral {
    /// RMS intensity σ_v, m/s.
    pub sigma: f64,
    /// Scale length L_v, m.
    pub length: f64,
    /// Airspeed V, m/s (turns the spatial spectrum into a temporal one).
    pub speed: f64,
    /// Seed.
    pub seed: u64,
    /// Sample step, s.
    pub dt: f64,
    phi: [[f64; 2]; 2],
    gamma: [f64; 2],
    out: [f64; 2],
    generated: Mutex<Generated>,
}

impl DrydenLateral {
    /// A Dryden lateral gust generator.
    pub fn new(sigma: f64, length: f64, speed: f64, seed: u64, dt: f64) -> Result<Self> {
        let tau = length / speed;
        if dt > tau / 5.0 {
            return Err(crate::Error::InvalidInput(format!(
                "Dryden sample step {dt} s is too coarse for the time scale L/V = {tau:.3} s \
                 (need dt ≤ L/(5V))"
            )));
        }
        // Controllable canonical form of 1/(1 + τs)²·τ⁻²: x1' = x2, x2' = −x1/τ² − 2x2/τ + w;
        // y = σ τ^{-3/2} (x1 + √3 τ x2) realises σ√τ (1 + √3τs)/(1 + τs)².
        let mut aug = DMatrix::zeros(3, 3);
        aug[(0, 1)] = 1.0;
        aug[(1, 0)] = -1.0 / (tau * tau);
        aug[(1, 1)] = -2.0 / tau;
        aug[(1, 2)] = 1.0;
        let e = expm(&(aug * dt));
        let k = sigma * tau.powf(-1.5);
        Ok(DrydenLateral {
            sigma,
            length,
            speed,
            seed,
            dt,
            phi: [[e[(0, 0)], e[(0, 1)]], [e[(1, 0)], e[(1, 1)]]],
            gamma: [e[(0, 2)], e[(1, 2)]],
            out: [k, k * 3f64.sqrt() * tau],
            generated: Mutex::new(Generated {
                rng: Xoshiro256::new(seed),
                x: [0.0; 2],
                samples: vec![0.0],
            }),
        })
    }

    /// Gust velocity at time `t` (s; zero for t ≤ 0), m/s.
    pub fn sample(&self, t: f64) -> f64 {
        if t.is_nan() || t <= 0.0 {
            return 0.0;
        }
        let pos = t / self.dt;
        let k = pos.floor() as usize;
        // A poisoned lock only means another thread panicked mid-extension; the data up to
        // its last push are still a valid prefix of the sequence.
        let mut g = match self.generated.lock() {
            Ok(g) => g,
            Err(poisoned) => poisoned.into_inner(),
        };
        while g.samples.len() < k + 2 {
            let w = g.rng.normal() / self.dt.sqrt();
            let x = g.x;
            let nx = [
                self.phi[0][0] * x[0] + self.phi[0][1] * x[1] + self.gamma[0] * w,
                self.phi[1][0] * x[0] + self.phi[1][1] * x[1] + self.gamma[1] * w,
            ];
            g.x = nx;
            let y = self.out[0] * nx[0] + self.out[1] * nx[1];
            g.samples.push(y);
        }
        let frac = pos - k as f64;
        g.samples[k] * (1.0 - frac) + g.samples[k + 1] * frac
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xoshiro_is_reproducible_and_normal_has_unit_variance() {
        let mut a = Xoshiro256::new(7);
        let mut b = Xoshiro256::new(7);
        let mut c = Xoshiro256::new(8);
        let (xa, xb, xc) = (a.next_u64(), b.next_u64(), c.next_u64());
        assert_eq!(xa, xb);
        assert_ne!(xa, xc);
        let n = 200_000;
        let samples: Vec<f64> = (0..n).map(|_| a.normal()).collect();
        let mean = samples.iter().sum::<f64>() / n as f64;
        let var = samples.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        // Standard errors: mean 1/√n ≈ 0.0022, variance √(2/n) ≈ 0.0032; allow ~5σ.
        assert!(mean.abs() < 0.012, "mean {mean}");
        assert!((var - 1.0).abs() < 0.016, "variance {var}");
    }

    #[test]
    fn dryden_output_has_the_requested_rms_and_is_reproducible() {
        let (sigma, length, speed) = (2.0, 200.0, 50.0); // τ = 4 s
        let g = DrydenLateral::new(sigma, length, speed, 42, 0.02).unwrap();
        let t_end = 20_000.0; // 5000 correlation times
        let n = (t_end / 0.02) as usize;
        let v: Vec<f64> = (1..=n).map(|k| g.sample(k as f64 * 0.02)).collect();
        let var = v.iter().map(|x| x * x).sum::<f64>() / n as f64;
        // Integral time scale ≈ τ, so ~t_end/(2τ) = 2500 independent samples: relative standard
        // error of the variance ≈ √(2/2500) ≈ 2.8 %; allow 10 % (≈3.5σ) plus the small ZOH bias.
        assert!(
            (var.sqrt() - sigma).abs() / sigma < 0.10,
            "rms {} vs σ {sigma}",
            var.sqrt()
        );
        let again = DrydenLateral::new(sigma, length, speed, 42, 0.02).unwrap();
        // Evaluated in a different order, the same seed gives the same history.
        assert_eq!(again.sample(1234.5), g.sample(1234.5));
        assert_eq!(again.sample(3.3), g.sample(3.3));
        let other = DrydenLateral::new(sigma, length, speed, 43, 0.02).unwrap();
        assert_ne!(other.sample(100.0), g.sample(100.0));
    }
}
