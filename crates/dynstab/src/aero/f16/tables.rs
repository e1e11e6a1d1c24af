//! The F-16 aerodynamic data of Stevens, Lewis & Johnson, *Aircraft Control and Simulation*
//! (3rd ed. 2016, Appendix A; 2nd ed. 2003, Appendix A), which reduce the wind-tunnel data of
//! Nguyen et al., NASA TP-1538 (1979), and the look-up functions of the book's program
//! (its routines DAMP, CX, CY, CZ, CL, CM, CN, DLDA, DLDR, DNDA, DNDR), in the book's units:
//! angles and deflections in degrees, body-axis coefficients about the reference point
//! x = 0.35 c̄.
//!
//! Where public transcriptions of these tables disagree, the entries here are the book's; the
//! comparison, entry by entry, is in `docs/f16.md`.
//!
//! **Interpolation and out-of-table behaviour.** Every look-up is linear in each variable
//! between breakpoints and, beyond the first or last breakpoint, continues the end segment
//! linearly (the book's index arithmetic `K = INT(S)`, clamped so that `K, K±1` stay inside
//! the table, with `|DA| > 1` outside it). Nothing is clamped and nothing is reported: that is
//! the model's behaviour outside the data (α −10°…45°, β ±30°, δe ±24°), and it is what the
//! book's trim at 130 ft/s (α = 45.6°) relies on.

/// A uniformly spaced breakpoint axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Axis {
    /// First breakpoint.
    first: f64,
    /// Spacing.
    step: f64,
    /// Number of breakpoints (at least 2).
    count: usize,
}

impl Axis {
    /// Segment index `i` (so that the segment is breakpoints `i`, `i + 1`) and the fraction
    /// `t` along it; `t` is below 0 or above 1 outside the table (linear extrapolation).
    fn locate(&self, x: f64) -> (usize, f64) {
        let s = (x - self.first) / self.step;
        let last_segment = (self.count - 2) as f64;
        // NaN input: segment 0; the NaN then propagates through t.
        let i = if s.is_nan() {
            0.0
        } else {
            s.floor().clamp(0.0, last_segment)
        };
        (i as usize, s - i)
    }
}

/// Angle of attack breakpoints −10°, −5°, …, 45° of every aerodynamic table.
const ALPHA: Axis = Axis {
    first: -10.0,
    step: 5.0,
    count: 12,
};
/// Elevator breakpoints −24°, −12°, 0°, 12°, 24° of CX and CM.
const ELEVATOR: Axis = Axis {
    first: -24.0,
    step: 12.0,
    count: 5,
};
/// |β| breakpoints 0°, 5°, …, 30° of CL and CN (odd in β).
const ABS_BETA: Axis = Axis {
    first: 0.0,
    step: 5.0,
    count: 7,
};
/// Signed β breakpoints −30°, −20°, …, 30° of the control-power tables.
const BETA: Axis = Axis {
    first: -30.0,
    step: 10.0,
    count: 7,
};

/// Linear interpolation in a row over α (degrees).
fn along_alpha(row: &[f64; 12], alpha_deg: f64) -> f64 {
    let (i, t) = ALPHA.locate(alpha_deg);
    lerp(row[i], row[i + 1], t)
}

/// `a` at t = 0, `b` at t = 1 (exactly, so breakpoints return table entries), linear in t.
fn lerp(a: f64, b: f64, t: f64) -> f64 {
    (1.0 - t) * a + t * b
}

/// Bilinear interpolation: rows are breakpoints of `row_axis`, columns are α.
fn bilinear<const N: usize>(
    table: &[[f64; 12]; N],
    row_axis: Axis,
    row_value: f64,
    alpha_deg: f64,
) -> f64 {
    let (j, s) = row_axis.locate(row_value);
    lerp(
        along_alpha(&table[j], alpha_deg),
        along_alpha(&table[j + 1], alpha_deg),
        s,
    )
}

/// Damping derivatives, rows CXq, CYr, CYp, CZq, Clr, Clp, Cmq, Cnr, Cnp (per unit q̂, r̂, p̂),
/// columns α = −10°…45° (book routine DAMP). CYp at 45° (−2.27) and Cmq at −5° (−0.540) are
/// the book's values, not the "corrected" ones some ports use (see `docs/f16.md`).
const DAMP: [[f64; 12]; 9] = [
    [
        -0.267, -0.110, 0.308, 1.34, 2.08, 2.91, 2.76, 2.05, 1.50, 1.49, 1.83, 1.21,
    ],
    [
        0.882, 0.852, 0.876, 0.958, 0.962, 0.974, 0.819, 0.483, 0.590, 1.21, -0.493, -1.04,
    ],
    [
        -0.108, -0.108, -0.188, 0.110, 0.258, 0.226, 0.344, 0.362, 0.611, 0.529, 0.298, -2.27,
    ],
    [
        -8.80, -25.8, -28.9, -31.4, -31.2, -30.7, -27.7, -28.2, -29.0, -29.8, -38.3, -35.3,
    ],
    [
        -0.126, -0.026, 0.063, 0.113, 0.208, 0.230, 0.319, 0.437, 0.680, 0.100, 0.447, -0.330,
    ],
    [
        -0.360, -0.359, -0.443, -0.420, -0.383, -0.375, -0.329, -0.294, -0.230, -0.210, -0.120,
        -0.100,
    ],
    [
        -7.21, -0.540, -5.23, -5.26, -6.11, -6.64, -5.69, -6.00, -6.20, -6.40, -6.60, -6.00,
    ],
    [
        -0.380, -0.363, -0.378, -0.386, -0.370, -0.453, -0.550, -0.582, -0.595, -0.637, -1.02,
        -0.840,
    ],
    [
        0.061, 0.052, 0.052, -0.012, -0.013, -0.024, 0.050, 0.150, 0.130, 0.158, 0.240, 0.150,
    ],
];

/// CX(α, δe): rows δe = −24°, −12°, 0°, 12°, 24°; columns α (book routine CX).
const CX: [[f64; 12]; 5] = [
    [
        -0.099, -0.081, -0.081, -0.063, -0.025, 0.044, 0.097, 0.113, 0.145, 0.167, 0.174, 0.166,
    ],
    [
        -0.048, -0.038, -0.040, -0.021, 0.016, 0.083, 0.127, 0.137, 0.162, 0.177, 0.179, 0.167,
    ],
    [
        -0.022, -0.020, -0.021, -0.004, 0.032, 0.094, 0.128, 0.130, 0.154, 0.161, 0.155, 0.138,
    ],
    [
        -0.040, -0.038, -0.039, -0.025, 0.006, 0.062, 0.087, 0.085, 0.100, 0.110, 0.104, 0.091,
    ],
    [
        -0.083, -0.073, -0.076, -0.072, -0.046, 0.012, 0.024, 0.025, 0.043, 0.053, 0.047, 0.040,
    ],
];

/// CZ(α) at β = 0, δe = 0 (book routine CZ). α = 5° is −0.416 and α = 20° is −1.366.
const CZ: [f64; 12] = [
    0.770, 0.241, -0.100, -0.416, -0.731, -1.053, -1.366, -1.646, -1.917, -2.120, -2.248, -2.229,
];

/// CM(α, δe): rows δe = −24°…24°; columns α (book routine CM).
const CM: [[f64; 12]; 5] = [
    [
        0.205, 0.168, 0.186, 0.196, 0.213, 0.251, 0.245, 0.238, 0.252, 0.231, 0.198, 0.192,
    ],
    [
        0.081, 0.077, 0.107, 0.110, 0.110, 0.141, 0.127, 0.119, 0.133, 0.108, 0.081, 0.093,
    ],
    [
        -0.046, -0.020, -0.009, -0.005, -0.006, 0.010, 0.006, -0.001, 0.014, 0.000, -0.013, 0.032,
    ],
    [
        -0.174, -0.145, -0.121, -0.127, -0.129, -0.102, -0.097, -0.113, -0.087, -0.084, -0.069,
        -0.006,
    ],
    [
        -0.259, -0.202, -0.184, -0.193, -0.199, -0.150, -0.160, -0.167, -0.104, -0.076, -0.041,
        -0.005,
    ],
];

/// Rolling moment CL(α, |β|): rows |β| = 0°, 5°, …, 30°; columns α; odd in β (book routine
/// CL). The α = 15°, 20°, 25° columns are the book's (see `docs/f16.md`).
const CL: [[f64; 12]; 7] = [
    [0.0; 12],
    [
        -0.001, -0.004, -0.008, -0.012, -0.016, -0.019, -0.020, -0.020, -0.015, -0.008, -0.013,
        -0.015,
    ],
    [
        -0.003, -0.009, -0.017, -0.024, -0.030, -0.034, -0.040, -0.037, -0.016, -0.002, -0.010,
        -0.019,
    ],
    [
        -0.001, -0.010, -0.020, -0.030, -0.039, -0.044, -0.050, -0.049, -0.023, -0.006, -0.014,
        -0.027,
    ],
    [
        0.000, -0.010, -0.022, -0.034, -0.047, -0.046, -0.059, -0.061, -0.033, -0.036, -0.035,
        -0.035,
    ],
    [
        0.007, -0.010, -0.023, -0.034, -0.049, -0.046, -0.068, -0.071, -0.060, -0.058, -0.062,
        -0.059,
    ],
    [
        0.009, -0.011, -0.023, -0.037, -0.050, -0.047, -0.074, -0.079, -0.091, -0.076, -0.077,
        -0.076,
    ],
];

/// Yawing moment CN(α, |β|): rows |β| = 0°…30°; columns α; odd in β (book routine CN).
const CN: [[f64; 12]; 7] = [
    [0.0; 12],
    [
        0.018, 0.019, 0.018, 0.019, 0.019, 0.018, 0.013, 0.007, 0.004, -0.014, -0.017, -0.033,
    ],
    [
        0.038, 0.042, 0.042, 0.042, 0.043, 0.039, 0.030, 0.017, 0.004, -0.035, -0.047, -0.057,
    ],
    [
        0.056, 0.057, 0.059, 0.058, 0.058, 0.053, 0.032, 0.012, 0.002, -0.046, -0.071, -0.073,
    ],
    [
        0.064, 0.077, 0.076, 0.074, 0.073, 0.057, 0.029, 0.007, 0.012, -0.034, -0.065, -0.041,
    ],
    [
        0.074, 0.086, 0.093, 0.089, 0.080, 0.062, 0.049, 0.022, 0.028, -0.012, -0.002, -0.013,
    ],
    [
        0.079, 0.090, 0.106, 0.106, 0.096, 0.080, 0.068, 0.030, 0.064, 0.015, 0.011, -0.001,
    ],
];

/// Rolling moment per unit δa/20° (book routine DLDA): rows β = −30°…30°; columns α.
const DLDA: [[f64; 12]; 7] = [
    [
        -0.041, -0.052, -0.053, -0.056, -0.050, -0.056, -0.082, -0.059, -0.042, -0.038, -0.027,
        -0.017,
    ],
    [
        -0.041, -0.053, -0.053, -0.053, -0.050, -0.051, -0.066, -0.043, -0.038, -0.027, -0.023,
        -0.016,
    ],
    [
        -0.042, -0.053, -0.052, -0.051, -0.049, -0.049, -0.043, -0.035, -0.026, -0.016, -0.018,
        -0.014,
    ],
    [
        -0.040, -0.052, -0.051, -0.052, -0.048, -0.048, -0.042, -0.037, -0.031, -0.026, -0.017,
        -0.012,
    ],
    [
        -0.043, -0.049, -0.048, -0.049, -0.043, -0.042, -0.042, -0.036, -0.025, -0.021, -0.016,
        -0.011,
    ],
    [
        -0.044, -0.048, -0.048, -0.047, -0.042, -0.041, -0.020, -0.028, -0.013, -0.014, -0.011,
        -0.010,
    ],
    [
        -0.043, -0.049, -0.047, -0.045, -0.042, -0.037, -0.003, -0.013, -0.010, -0.003, -0.007,
        -0.008,
    ],
];

/// Rolling moment per unit δr/30° (book routine DLDR): rows β = −30°…30°; columns α.
/// β = −10°, α = 30° is −0.002.
const DLDR: [[f64; 12]; 7] = [
    [
        0.005, 0.017, 0.014, 0.010, -0.005, 0.009, 0.019, 0.005, 0.000, -0.005, -0.011, 0.008,
    ],
    [
        0.007, 0.016, 0.014, 0.014, 0.013, 0.009, 0.012, 0.005, 0.000, 0.004, 0.009, 0.007,
    ],
    [
        0.013, 0.013, 0.011, 0.012, 0.011, 0.009, 0.008, 0.005, -0.002, 0.005, 0.003, 0.005,
    ],
    [
        0.018, 0.015, 0.015, 0.014, 0.014, 0.014, 0.014, 0.015, 0.013, 0.011, 0.006, 0.001,
    ],
    [
        0.015, 0.014, 0.013, 0.013, 0.012, 0.011, 0.011, 0.010, 0.008, 0.008, 0.007, 0.003,
    ],
    [
        0.021, 0.011, 0.010, 0.011, 0.010, 0.009, 0.008, 0.010, 0.006, 0.005, 0.000, 0.001,
    ],
    [
        0.023, 0.010, 0.011, 0.011, 0.011, 0.010, 0.008, 0.010, 0.006, 0.014, 0.020, 0.000,
    ],
];

/// Yawing moment per unit δa/20° (book routine DNDA): rows β = −30°…30°; columns α.
/// β = −20°, α = 35° is 0.015 (2nd and 3rd editions).
const DNDA: [[f64; 12]; 7] = [
    [
        0.001, -0.027, -0.017, -0.013, -0.012, -0.016, 0.001, 0.017, 0.011, 0.017, 0.008, 0.016,
    ],
    [
        0.002, -0.014, -0.016, -0.016, -0.014, -0.019, -0.021, 0.002, 0.012, 0.015, 0.015, 0.011,
    ],
    [
        -0.006, -0.008, -0.006, -0.006, -0.005, -0.008, -0.005, 0.007, 0.004, 0.007, 0.006, 0.006,
    ],
    [
        -0.011, -0.011, -0.010, -0.009, -0.008, -0.006, 0.000, 0.004, 0.007, 0.010, 0.004, 0.010,
    ],
    [
        -0.015, -0.015, -0.014, -0.012, -0.011, -0.008, -0.002, 0.002, 0.006, 0.012, 0.011, 0.011,
    ],
    [
        -0.024, -0.010, -0.004, -0.002, -0.001, 0.003, 0.014, 0.006, -0.001, 0.004, 0.004, 0.006,
    ],
    [
        -0.022, 0.002, -0.003, -0.005, -0.003, -0.001, -0.009, -0.009, -0.001, 0.003, -0.002, 0.001,
    ],
];

/// Yawing moment per unit δr/30° (book routine DNDR): rows β = −30°…30°; columns α.
const DNDR: [[f64; 12]; 7] = [
    [
        -0.018, -0.052, -0.052, -0.052, -0.054, -0.049, -0.059, -0.051, -0.030, -0.037, -0.026,
        -0.013,
    ],
    [
        -0.028, -0.051, -0.043, -0.046, -0.045, -0.049, -0.057, -0.052, -0.030, -0.033, -0.030,
        -0.008,
    ],
    [
        -0.037, -0.041, -0.038, -0.040, -0.040, -0.038, -0.037, -0.030, -0.027, -0.024, -0.019,
        -0.013,
    ],
    [
        -0.048, -0.045, -0.045, -0.045, -0.044, -0.045, -0.047, -0.048, -0.049, -0.045, -0.033,
        -0.016,
    ],
    [
        -0.043, -0.044, -0.041, -0.041, -0.040, -0.038, -0.034, -0.035, -0.035, -0.029, -0.022,
        -0.009,
    ],
    [
        -0.052, -0.034, -0.036, -0.036, -0.035, -0.028, -0.024, -0.023, -0.020, -0.016, -0.010,
        -0.014,
    ],
    [
        -0.062, -0.034, -0.027, -0.028, -0.027, -0.027, -0.023, -0.023, -0.019, -0.009, -0.025,
        -0.010,
    ],
];

/// The nine damping derivatives at one α (book routine DAMP), per unit nondimensional rate
/// (p̂ = pb/2V, q̂ = qc̄/2V, r̂ = rb/2V).
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Damping {
    /// ∂CX/∂q̂.
    pub CXq: f64,
    /// ∂CY/∂r̂.
    pub CYr: f64,
    /// ∂CY/∂p̂.
    pub CYp: f64,
    /// ∂CZ/∂q̂.
    pub CZq: f64,
    /// ∂Cl/∂r̂.
    pub Clr: f64,
    /// ∂Cl/∂p̂.
    pub Clp: f64,
    /// ∂Cm/∂q̂.
    pub Cmq: f64,
    /// ∂Cn/∂r̂.
    pub Cnr: f64,
    /// ∂Cn/∂p̂.
    pub Cnp: f64,
}

/// Damping derivatives at angle of attack `alpha_deg` (book routine DAMP).
pub fn damp(alpha_deg: f64) -> Damping {
    let d = |row: usize| along_alpha(&DAMP[row], alpha_deg);
    Damping {
        CXq: d(0),
        CYr: d(1),
        CYp: d(2),
        CZq: d(3),
        Clr: d(4),
        Clp: d(5),
        Cmq: d(6),
        Cnr: d(7),
        Cnp: d(8),
    }
}

/// Body-x force coefficient CX(α, δe), degrees (book routine CX).
pub fn cx(alpha_deg: f64, elevator_deg: f64) -> f64 {
    bilinear(&CX, ELEVATOR, elevator_deg, alpha_deg)
}

/// Side-force coefficient CY(β, δa, δr), degrees (book routine CY, a closed form).
pub fn cy(beta_deg: f64, aileron_deg: f64, rudder_deg: f64) -> f64 {
    -0.02 * beta_deg + 0.021 * (aileron_deg / 20.0) + 0.086 * (rudder_deg / 30.0)
}

/// Body-z force coefficient CZ(α, β, δe), degrees (book routine CZ). The book's factor
/// 1 − (β/57.3)² uses the rounded 57.3, kept as printed.
pub fn cz(alpha_deg: f64, beta_deg: f64, elevator_deg: f64) -> f64 {
    along_alpha(&CZ, alpha_deg) * (1.0 - (beta_deg / 57.3).powi(2)) - 0.19 * (elevator_deg / 25.0)
}

/// Pitching moment coefficient CM(α, δe) about 0.35 c̄, degrees (book routine CM).
pub fn cm(alpha_deg: f64, elevator_deg: f64) -> f64 {
    bilinear(&CM, ELEVATOR, elevator_deg, alpha_deg)
}

/// The book's `SIGN(1.0, BETA)`: +1 for β ≥ 0 (including +0), −1 below.
fn sign_of(beta_deg: f64) -> f64 {
    if beta_deg < 0.0 { -1.0 } else { 1.0 }
}

/// Rolling moment coefficient CL(α, β) at zero controls and rates, degrees (book routine CL):
/// the table in |β|, times the sign of β.
pub fn cl(alpha_deg: f64, beta_deg: f64) -> f64 {
    sign_of(beta_deg) * bilinear(&CL, ABS_BETA, beta_deg.abs(), alpha_deg)
}

/// Yawing moment coefficient CN(α, β) at zero controls and rates about 0.35 c̄, degrees
/// (book routine CN): the table in |β|, times the sign of β.
pub fn cn(alpha_deg: f64, beta_deg: f64) -> f64 {
    sign_of(beta_deg) * bilinear(&CN, ABS_BETA, beta_deg.abs(), alpha_deg)
}

/// ∂Cl per unit δa/20°, degrees (book routine DLDA).
pub fn dlda(alpha_deg: f64, beta_deg: f64) -> f64 {
    bilinear(&DLDA, BETA, beta_deg, alpha_deg)
}

/// ∂Cl per unit δr/30°, degrees (book routine DLDR).
pub fn dldr(alpha_deg: f64, beta_deg: f64) -> f64 {
    bilinear(&DLDR, BETA, beta_deg, alpha_deg)
}

/// ∂Cn per unit δa/20°, degrees (book routine DNDA).
pub fn dnda(alpha_deg: f64, beta_deg: f64) -> f64 {
    bilinear(&DNDA, BETA, beta_deg, alpha_deg)
}

/// ∂Cn per unit δr/30°, degrees (book routine DNDR).
pub fn dndr(alpha_deg: f64, beta_deg: f64) -> f64 {
    bilinear(&DNDR, BETA, beta_deg, alpha_deg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn breakpoints_return_table_entries_exactly() {
        for (i, alpha) in (-10..=45).step_by(5).enumerate() {
            let a = f64::from(alpha);
            assert_eq!(cz(a, 0.0, 0.0), CZ[i]);
            assert_eq!(damp(a).Cmq, DAMP[6][i]);
            for (j, el) in (-24..=24).step_by(12).enumerate() {
                assert_eq!(cx(a, f64::from(el)), CX[j][i]);
                assert_eq!(cm(a, f64::from(el)), CM[j][i]);
            }
            for (j, beta) in (0..=30).step_by(5).enumerate() {
                assert_eq!(cl(a, f64::from(beta)), CL[j][i]);
                assert_eq!(cn(a, -f64::from(beta)), -CN[j][i]);
            }
            for (j, beta) in (-30..=30).step_by(10).enumerate() {
                assert_eq!(dndr(a, f64::from(beta)), DNDR[j][i]);
            }
        }
    }

    #[test]
    fn linear_between_breakpoints_and_beyond_the_edges() {
        // Midway between α = 25° and 30° at δe = 12°.
        let mid = cm(27.5, 12.0);
        assert!((mid - 0.5 * (CM[3][7] + CM[3][8])).abs() < 1e-15);
        // 10° beyond the last breakpoint continues the 40°–45° segment.
        let beyond = cz(55.0, 0.0, 0.0);
        assert!((beyond - (CZ[11] + 2.0 * (CZ[11] - CZ[10]))).abs() < 1e-15);
        // Below the first breakpoint continues the −10°…−5° segment.
        let below = damp(-20.0).CZq;
        assert!((below - (DAMP[3][0] - 2.0 * (DAMP[3][1] - DAMP[3][0]))).abs() < 1e-12);
        // Elevator beyond ±24° continues the end segment.
        let el = cx(0.0, 30.0);
        assert!((el - (CX[4][2] + 0.5 * (CX[4][2] - CX[3][2]))).abs() < 1e-15);
    }

    #[test]
    fn nan_input_gives_nan_not_a_panic() {
        assert!(cx(f64::NAN, 0.0).is_nan());
        assert!(dlda(0.0, f64::NAN).is_nan());
    }
}
