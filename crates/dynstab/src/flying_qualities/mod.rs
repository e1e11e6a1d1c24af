//! MIL-F-8785C (5 November 1980) flying-qualities levels from the linear modes.
//!
//! Tables used (see `docs/flying-qualities.md` for the full transcription and the disputed
//! entries): 3.2.1.2 phugoid; 3.2.2.1.1 with Figures 1–3 short-period frequency as CAP;
//! Table IV short-period damping; Table VI Dutch roll; Table VII roll-mode time constant;
//! Table VIII spiral time to double; 3.3.1.4 coupled roll-spiral. Limits are inclusive: a value
//! exactly on a Level-1 limit is Level 1. Level 4 in outputs means "worse than Level 3".
//!
//! Class II is treated as land-based (II-L) where Cat C limits distinguish II-C and II-L.

use serde::Serialize;

use crate::aircraft::{AircraftClass, FlightPhase};
use crate::linear::linearize::Linearization;
use crate::linear::modes::{ModalAnalysis, Mode, ModeName};

/// A flying-qualities level (MIL-F-8785C 1.5): 1 is best. Ordered from best to worst, so the
/// level of a mode is the `max` over its criteria. Serialized and printed as its number (1–4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Level {
    /// Level 1: clearly adequate for the mission flight phase.
    One,
    /// Level 2: adequate, with some increase in pilot workload or degradation in effectiveness.
    Two,
    /// Level 3: the airplane can be controlled safely, workload excessive or effectiveness
    /// inadequate.
    Three,
    /// Worse than Level 3 (printed as 4).
    BeyondThree,
}

impl Level {
    /// Levels 1, 2, 3 in the order the spec's tables list their limits.
    pub const TABLE_ORDER: [Level; 3] = [Level::One, Level::Two, Level::Three];

    /// The level's number: 1, 2, 3, or 4 for "worse than Level 3".
    pub fn number(self) -> u8 {
        match self {
            Level::One => 1,
            Level::Two => 2,
            Level::Three => 3,
            Level::BeyondThree => 4,
        }
    }
}

impl std::fmt::Display for Level {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.number())
    }
}

impl Serialize for Level {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_u8(self.number())
    }
}

/// "Worse than Level 3".
pub const BEYOND_LEVEL_3: Level = Level::BeyondThree;

/// The bounds of one level of one criterion (inclusive; `None` = unbounded).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LevelLimit {
    /// Level 1, 2 or 3.
    pub level: Level,
    /// Lower bound.
    pub min: Option<f64>,
    /// Upper bound.
    pub max: Option<f64>,
}

/// One criterion of one mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Criterion {
    /// Quantity, e.g. `damping_ratio`, `cap_per_g_s2`.
    pub quantity: String,
    /// Its value (units in the name).
    pub value: f64,
    /// Level reached: the best level whose limits contain the value (4 = worse than 3).
    pub level: Level,
    /// Limits for Levels 1–3.
    pub limits: Vec<LevelLimit>,
    /// The spec paragraph or table.
    pub source: String,
}

/// Levels of one mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeQualities {
    /// Mode name.
    pub mode: String,
    /// Worst level over the criteria.
    pub level: Level,
    /// The criteria.
    pub criteria: Vec<Criterion>,
    /// Remarks (e.g. adjustments applied).
    pub notes: Vec<String>,
}

/// Flying-qualities assessment.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlyingQualities {
    /// Airplane class used.
    pub class: AircraftClass,
    /// Flight-phase category used.
    pub category: FlightPhase,
    /// Per mode.
    pub modes: Vec<ModeQualities>,
}

/// The best level whose inclusive bounds contain `value`; [`BEYOND_LEVEL_3`] otherwise.
pub fn level_of(value: f64, limits: &[LevelLimit]) -> Level {
    for l in limits {
        let above = l.min.is_none_or(|m| value >= m);
        let below = l.max.is_none_or(|m| value <= m);
        if above && below && value.is_finite() {
            return l.level;
        }
    }
    BEYOND_LEVEL_3
}

fn lim(level: Level, min: Option<f64>, max: Option<f64>) -> LevelLimit {
    LevelLimit { level, min, max }
}

fn criterion(quantity: &str, value: f64, limits: Vec<LevelLimit>, source: &str) -> Criterion {
    Criterion {
        quantity: quantity.to_string(),
        value,
        level: level_of(value, &limits),
        limits,
        source: source.to_string(),
    }
}

/// Class groups used by the tables: "I, II-C, IV" against "II-L, III".
fn light_or_agile(class: AircraftClass) -> bool {
    matches!(class, AircraftClass::I | AircraftClass::IV)
}

/// Table IV: short-period damping-ratio limits.
pub fn short_period_damping_limits(cat: FlightPhase) -> Vec<LevelLimit> {
    match cat {
        FlightPhase::A | FlightPhase::C => vec![
            lim(Level::One, Some(0.35), Some(1.30)),
            lim(Level::Two, Some(0.25), Some(2.00)),
            lim(Level::Three, Some(0.15), None),
        ],
        FlightPhase::B => vec![
            lim(Level::One, Some(0.30), Some(2.00)),
            lim(Level::Two, Some(0.20), Some(2.00)),
            lim(Level::Three, Some(0.15), None),
        ],
    }
}

/// Figures 1–3 (3.2.2.1.1): CAP = ωn²/(n/α) limits, 1/(g s²). Level 3 is unbounded (the
/// figures give no Level-3 boundary).
pub fn cap_limits(cat: FlightPhase) -> Vec<LevelLimit> {
    let (l1, l2) = match cat {
        FlightPhase::A => ((0.28, 3.6), (0.16, 10.0)),
        FlightPhase::B => ((0.085, 3.6), (0.038, 10.0)),
        FlightPhase::C => ((0.16, 3.6), (0.096, 10.0)),
    };
    vec![
        lim(Level::One, Some(l1.0), Some(l1.1)),
        lim(Level::Two, Some(l2.0), Some(l2.1)),
        lim(Level::Three, None, None),
    ]
}

/// Figures 1 and 3: minimum short-period ωn (rad/s); Category B has none.
pub fn short_period_frequency_limits(
    class: AircraftClass,
    cat: FlightPhase,
) -> Option<Vec<LevelLimit>> {
    let (l1, l2) = match cat {
        FlightPhase::A => (1.0, 0.6),
        FlightPhase::B => return None,
        FlightPhase::C if light_or_agile(class) => (0.87, 0.6),
        FlightPhase::C => (0.7, 0.4),
    };
    Some(vec![
        lim(Level::One, Some(l1), None),
        lim(Level::Two, Some(l2), None),
        lim(Level::Three, None, None),
    ])
}

/// 3.2.1.2: phugoid damping ratio (Levels 1, 2).
pub fn phugoid_damping_limits() -> Vec<LevelLimit> {
    vec![
        lim(Level::One, Some(0.04), None),
        lim(Level::Two, Some(0.0), None),
    ]
}

/// 3.2.1.2: Level 3 of an unstable phugoid: time to double ≥ 55 s.
pub fn phugoid_time_to_double_limits() -> Vec<LevelLimit> {
    vec![lim(Level::Three, Some(55.0), None)]
}

/// Table VI: Dutch-roll minima (ζ, ζωn rad/s, ωn rad/s) for Levels 1, 2, 3.
pub fn dutch_roll_minima(class: AircraftClass, cat: FlightPhase) -> [[Option<f64>; 3]; 3] {
    let level1 = match cat {
        FlightPhase::A if light_or_agile(class) => [0.19, 0.35, 1.0],
        FlightPhase::A => [0.19, 0.35, 0.4],
        FlightPhase::B => [0.08, 0.15, 0.4],
        FlightPhase::C if light_or_agile(class) => [0.08, 0.15, 1.0],
        FlightPhase::C => [0.08, 0.10, 0.4],
    };
    [
        level1.map(Some),
        [Some(0.02), Some(0.05), Some(0.4)],
        [Some(0.0), None, Some(0.4)],
    ]
}

/// Table VII: maximum roll-mode time constant, s, for Levels 1, 2, 3.
pub fn roll_time_constant_max(class: AircraftClass, cat: FlightPhase) -> [f64; 3] {
    match cat {
        FlightPhase::A | FlightPhase::C if light_or_agile(class) => [1.0, 1.4, 10.0],
        _ => [1.4, 3.0, 10.0],
    }
}

/// Table VIII: minimum spiral time to double amplitude, s, for Levels 1, 2, 3.
pub fn spiral_time_to_double_min(class: AircraftClass, cat: FlightPhase) -> [f64; 3] {
    match (class, cat) {
        (AircraftClass::I | AircraftClass::IV, FlightPhase::A) => [12.0, 8.0, 4.0],
        _ => [20.0, 8.0, 4.0],
    }
}

/// 3.3.1.4: coupled roll-spiral minimum ζ_RS ω_RS, rad/s, for Levels 1, 2, 3.
pub const ROLL_SPIRAL_MIN: [f64; 3] = [0.5, 0.3, 0.15];

fn worst(criteria: &[Criterion]) -> Level {
    criteria.iter().map(|c| c.level).max().unwrap_or(Level::One)
}

fn short_period(m: &Mode, n_alpha: f64, class: AircraftClass, cat: FlightPhase) -> ModeQualities {
    let mut criteria = Vec::new();
    let mut notes = Vec::new();
    match (m.natural_frequency_rad_s, m.damping_ratio) {
        (Some(wn), Some(zeta)) => {
            criteria.push(criterion(
                "damping_ratio",
                zeta,
                short_period_damping_limits(cat),
                "MIL-F-8785C 3.2.2.1.2, Table IV",
            ));
            // CAP = ωn²/(n/α) needs a lift slope: with n/α ≤ 0 (CL_alpha zero or negative)
            // it is infinite or negative, not a quality to grade.
            if n_alpha.is_finite() && n_alpha > 0.0 {
                criteria.push(criterion(
                    "cap_per_g_s2",
                    wn * wn / n_alpha,
                    cap_limits(cat),
                    "MIL-F-8785C 3.2.2.1.1, Figures 1-3 (CAP = ωn²/(n/α))",
                ));
            } else {
                notes.push(format!(
                    "CAP not assessed: n/α = {n_alpha:.4e} g/rad is not positive (no lift slope, \
                     CL_alpha ≤ 0?)"
                ));
            }
            if let Some(l) = short_period_frequency_limits(class, cat) {
                criteria.push(criterion(
                    "natural_frequency_rad_s",
                    wn,
                    l,
                    "MIL-F-8785C 3.2.2.1.1, Figures 1 and 3 (minimum ωn)",
                ));
            }
        }
        _ => notes.push("short period is divergent (real roots of opposite sign)".into()),
    }
    let level = if criteria.is_empty() {
        BEYOND_LEVEL_3
    } else {
        worst(&criteria)
    };
    ModeQualities {
        mode: m.name.as_str().into(),
        level,
        criteria,
        notes,
    }
}

fn phugoid(m: &Mode) -> ModeQualities {
    let mut criteria = Vec::new();
    let mut notes = Vec::new();
    if let Some(zeta) = m.damping_ratio {
        criteria.push(criterion(
            "damping_ratio",
            zeta,
            phugoid_damping_limits(),
            "MIL-F-8785C 3.2.1.2",
        ));
    }
    if let Some(t2) = m.time_to_double_s {
        // Unstable: Level 3 requires T2 ≥ 55 s; the damping criterion already fails.
        criteria.push(criterion(
            "time_to_double_s",
            t2,
            phugoid_time_to_double_limits(),
            "MIL-F-8785C 3.2.1.2",
        ));
        criteria.retain(|c| c.quantity == "time_to_double_s");
        notes.push("unstable phugoid: judged by time to double".into());
    }
    let level = if criteria.is_empty() {
        BEYOND_LEVEL_3
    } else {
        worst(&criteria)
    };
    ModeQualities {
        mode: m.name.as_str().into(),
        level,
        criteria,
        notes,
    }
}

/// Dutch-roll levels; `phi_beta` is |φ/β| of the Dutch-roll eigenvector.
pub fn dutch_roll_qualities(
    wn: f64,
    zeta: f64,
    phi_beta: Option<f64>,
    class: AircraftClass,
    cat: FlightPhase,
) -> ModeQualities {
    let minima = dutch_roll_minima(class, cat);
    let mut notes = Vec::new();
    // Table VI footnote: when ωn²|φ/β| > 20 (rad/s)², raise the ζωn minimum by
    // k·(ωn²|φ/β| − 20) with k = 0.014, 0.009, 0.005 for Levels 1, 2, 3.
    let excess = phi_beta.map(|r| wn * wn * r - 20.0).filter(|&x| x > 0.0);
    let bump = [0.014, 0.009, 0.005];
    let mut zw_limits = Vec::new();
    let mut z_limits = Vec::new();
    let mut w_limits = Vec::new();
    for (k, row) in minima.iter().enumerate() {
        let level = Level::TABLE_ORDER[k];
        let zw_min = match (row[1], excess) {
            (Some(v), Some(x)) => Some(v + bump[k] * x),
            (None, Some(x)) => Some(bump[k] * x),
            (v, None) => v,
        };
        z_limits.push(lim(level, row[0], None));
        zw_limits.push(lim(level, zw_min, None));
        w_limits.push(lim(level, row[2], None));
    }
    if let Some(x) = excess {
        notes.push(format!(
            "ωn²|φ/β| = {:.2} (rad/s)² > 20: ζωn minima raised per Table VI footnote",
            x + 20.0
        ));
    }
    let criteria = vec![
        criterion(
            "damping_ratio",
            zeta,
            z_limits,
            "MIL-F-8785C 3.3.1.1, Table VI",
        ),
        criterion(
            "damping_times_frequency_rad_s",
            zeta * wn,
            zw_limits,
            "MIL-F-8785C 3.3.1.1, Table VI",
        ),
        criterion(
            "natural_frequency_rad_s",
            wn,
            w_limits,
            "MIL-F-8785C 3.3.1.1, Table VI",
        ),
    ];
    ModeQualities {
        mode: "dutch_roll".into(),
        level: worst(&criteria),
        criteria,
        notes,
    }
}

/// Roll-mode level from its time constant (s); `None` for a divergent roll mode.
pub fn roll_qualities(tau: Option<f64>, class: AircraftClass, cat: FlightPhase) -> ModeQualities {
    let max = roll_time_constant_max(class, cat);
    let limits: Vec<LevelLimit> = (0..3)
        .map(|k| lim(Level::TABLE_ORDER[k], None, Some(max[k])))
        .collect();
    match tau {
        Some(t) => {
            let c = criterion(
                "time_constant_s",
                t,
                limits,
                "MIL-F-8785C 3.3.1.2, Table VII",
            );
            ModeQualities {
                mode: "roll".into(),
                level: c.level,
                criteria: vec![c],
                notes: vec![],
            }
        }
        None => ModeQualities {
            mode: "roll".into(),
            level: BEYOND_LEVEL_3,
            criteria: vec![],
            notes: vec!["divergent roll mode".into()],
        },
    }
}

/// Spiral level from its time to double amplitude (s); `None` for a stable spiral (Level 1).
pub fn spiral_qualities(
    time_to_double: Option<f64>,
    class: AircraftClass,
    cat: FlightPhase,
) -> ModeQualities {
    let min = spiral_time_to_double_min(class, cat);
    let limits: Vec<LevelLimit> = (0..3)
        .map(|k| lim(Level::TABLE_ORDER[k], Some(min[k]), None))
        .collect();
    match time_to_double {
        Some(t2) => {
            let c = criterion(
                "time_to_double_s",
                t2,
                limits,
                "MIL-F-8785C 3.3.1.3, Table VIII",
            );
            ModeQualities {
                mode: "spiral".into(),
                level: c.level,
                criteria: vec![c],
                notes: vec![],
            }
        }
        None => ModeQualities {
            mode: "spiral".into(),
            level: Level::One,
            criteria: vec![],
            notes: vec!["stable spiral: meets every level".into()],
        },
    }
}

/// Coupled roll-spiral level from ζ_RS ω_RS (rad/s).
pub fn roll_spiral_qualities(zeta_omega: f64, cat: FlightPhase) -> ModeQualities {
    let limits: Vec<LevelLimit> = (0..3)
        .map(|k| lim(Level::TABLE_ORDER[k], Some(ROLL_SPIRAL_MIN[k]), None))
        .collect();
    let mut c = criterion(
        "damping_times_frequency_rad_s",
        zeta_omega,
        limits,
        "MIL-F-8785C 3.3.1.4",
    );
    let mut notes = Vec::new();
    if cat == FlightPhase::A && c.level < Level::Three {
        // 3.3.1.4: a coupled roll-spiral oscillation is not permitted in Category A at
        // Levels 1 and 2.
        c.level = Level::Three;
        notes.push(
            "coupled roll-spiral oscillation is not permitted in Category A (Levels 1–2)".into(),
        );
    }
    ModeQualities {
        mode: "roll_spiral".into(),
        level: c.level,
        criteria: vec![c],
        notes,
    }
}

/// Levels of every mode of `analysis` for the given class and category.
pub fn assess(
    lin: &Linearization,
    analysis: &ModalAnalysis,
    class: AircraftClass,
    category: FlightPhase,
) -> FlyingQualities {
    let mut modes = Vec::new();
    for m in &analysis.modes {
        let q = match m.name {
            ModeName::ShortPeriod => short_period(m, lin.reference.n_alpha, class, category),
            ModeName::Phugoid => phugoid(m),
            ModeName::DutchRoll => match (m.natural_frequency_rad_s, m.damping_ratio) {
                (Some(wn), Some(z)) => {
                    dutch_roll_qualities(wn, z, m.amplitude_ratio("phi", "beta"), class, category)
                }
                _ => ModeQualities {
                    mode: "dutch_roll".into(),
                    level: BEYOND_LEVEL_3,
                    criteria: vec![],
                    notes: vec!["directional divergence (real roots of opposite sign)".into()],
                },
            },
            ModeName::Roll => roll_qualities(
                m.stable.then_some(m.time_constant_s).flatten(),
                class,
                category,
            ),
            ModeName::Spiral => spiral_qualities(m.time_to_double_s, class, category),
            ModeName::RollSpiral => {
                let l = m.eigenvalue();
                roll_spiral_qualities(-l.re, category)
            }
        };
        modes.push(q);
    }
    FlyingQualities {
        class,
        category,
        modes,
    }
}

/// How often each level occurs for one mode over a Monte Carlo sample of aircraft.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LevelProbability {
    /// Mode (as in [`ModeQualities::mode`]), or `"all"` for the worst level over the modes.
    pub mode: String,
    /// The nominal aircraft's level.
    pub nominal_level: Level,
    /// P(Level 1), P(Level 2), P(Level 3), P(worse than Level 3) over the samples in which the
    /// mode exists.
    pub probabilities: [f64; 4],
    /// Samples in which the mode exists (and was graded).
    pub samples: usize,
    /// Samples in which it does not (e.g. roll and spiral coupled into a roll-spiral
    /// oscillation).
    pub absent: usize,
}

impl LevelProbability {
    /// P(Level 1) (the probability the mode meets the Level 1 limits).
    pub fn level_1(&self) -> f64 {
        self.probabilities[0]
    }
}

/// The level probabilities of every graded mode of `nominal`, and of the worst over all modes
/// (`"all"`), counted over the graded `samples`.
pub fn level_probabilities(
    nominal: &FlyingQualities,
    samples: &[FlyingQualities],
) -> Vec<LevelProbability> {
    let index = |l: Level| usize::from(l.number() - 1);
    let mut out: Vec<LevelProbability> = nominal
        .modes
        .iter()
        .map(|m| {
            let mut counts = [0usize; 4];
            let mut present = 0;
            for s in samples {
                if let Some(q) = s.modes.iter().find(|q| q.mode == m.mode) {
                    counts[index(q.level)] += 1;
                    present += 1;
                }
            }
            probability(&m.mode, m.level, counts, present, samples.len() - present)
        })
        .collect();
    let worst = |f: &FlyingQualities| f.modes.iter().map(|q| q.level).max().unwrap_or(Level::One);
    let mut counts = [0usize; 4];
    for s in samples {
        counts[index(worst(s))] += 1;
    }
    out.push(probability("all", worst(nominal), counts, samples.len(), 0));
    out
}

fn probability(
    mode: &str,
    nominal_level: Level,
    counts: [usize; 4],
    samples: usize,
    absent: usize,
) -> LevelProbability {
    let n = samples.max(1) as f64;
    LevelProbability {
        mode: mode.to_string(),
        nominal_level,
        probabilities: counts.map(|c| c as f64 / n),
        samples,
        absent,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use AircraftClass::*;
    use FlightPhase::*;

    /// The next representable f64 below / above `x`: the tightest possible boundary test.
    fn below(x: f64) -> f64 {
        f64::from_bits(x.to_bits() - 1)
    }
    fn above(x: f64) -> f64 {
        f64::from_bits(x.to_bits() + 1)
    }

    #[test]
    fn short_period_damping_flips_exactly_at_table_iv_limits() {
        let a = short_period_damping_limits(A);
        assert_eq!(level_of(0.35, &a), Level::One);
        assert_eq!(level_of(below(0.35), &a), Level::Two);
        assert_eq!(level_of(1.30, &a), Level::One);
        assert_eq!(level_of(above(1.30), &a), Level::Two);
        assert_eq!(level_of(0.25, &a), Level::Two);
        assert_eq!(level_of(below(0.25), &a), Level::Three);
        assert_eq!(level_of(2.0, &a), Level::Two);
        assert_eq!(level_of(above(2.0), &a), Level::Three);
        assert_eq!(level_of(0.15, &a), Level::Three);
        assert_eq!(level_of(below(0.15), &a), BEYOND_LEVEL_3);
        let b = short_period_damping_limits(B);
        assert_eq!(level_of(0.30, &b), Level::One);
        assert_eq!(level_of(below(0.30), &b), Level::Two);
        assert_eq!(level_of(below(0.20), &b), Level::Three);
        assert_eq!(short_period_damping_limits(C), a);
    }

    #[test]
    fn cap_and_frequency_limits_flip_at_the_figure_values() {
        let a = cap_limits(A);
        assert_eq!(level_of(0.28, &a), Level::One);
        assert_eq!(level_of(below(0.28), &a), Level::Two);
        assert_eq!(level_of(3.6, &a), Level::One);
        assert_eq!(level_of(above(3.6), &a), Level::Two);
        assert_eq!(level_of(above(10.0), &a), Level::Three);
        assert_eq!(level_of(below(0.16), &a), Level::Three);
        assert_eq!(level_of(below(0.085), &cap_limits(B)), Level::Two);
        assert_eq!(level_of(below(0.096), &cap_limits(C)), Level::Three);
        let w = short_period_frequency_limits(I, C).unwrap();
        assert_eq!(level_of(0.87, &w), Level::One);
        assert_eq!(level_of(below(0.87), &w), Level::Two);
        let w3 = short_period_frequency_limits(III, C).unwrap();
        assert_eq!(level_of(0.7, &w3), Level::One);
        assert_eq!(level_of(below(0.4), &w3), Level::Three);
        assert!(short_period_frequency_limits(I, B).is_none());
    }

    #[test]
    fn phugoid_dutch_roll_roll_and_spiral_flip_at_their_limits() {
        let p = phugoid_damping_limits();
        assert_eq!(level_of(0.04, &p), Level::One);
        assert_eq!(level_of(below(0.04), &p), Level::Two);
        assert_eq!(level_of(0.0, &p), Level::Two);
        assert_eq!(level_of(-1e-300, &p), BEYOND_LEVEL_3);
        assert_eq!(
            level_of(55.0, &phugoid_time_to_double_limits()),
            Level::Three
        );
        assert_eq!(
            level_of(below(55.0), &phugoid_time_to_double_limits()),
            Level::BeyondThree
        );

        // Dutch roll, Class I Cat A Level 1: ζ ≥ 0.19, ζωn ≥ 0.35, ωn ≥ 1.0 (no φ/β bump).
        let dr = |wn: f64, z: f64| dutch_roll_qualities(wn, z, None, I, A).level;
        assert_eq!(dr(2.0, 0.19), Level::One);
        assert_eq!(dr(2.0, below(0.19)), Level::Two);
        assert_eq!(dr(1.0, 0.35), Level::One); // ζωn = 0.35 exactly, ωn = 1.0 exactly
        assert_eq!(dr(below(1.0), 0.4), Level::Two);
        assert_eq!(dr(5.0, 0.02), Level::Two);
        assert_eq!(dr(5.0, below(0.02)), Level::Three);
        assert_eq!(dr(0.4, 0.0), Level::Three);
        assert_eq!(dr(below(0.4), 0.5), BEYOND_LEVEL_3);
        // Class II-L/III Cat C: ζωn ≥ 0.10, ωn ≥ 0.4.
        assert_eq!(
            dutch_roll_qualities(0.5, 0.2, None, III, C).level,
            Level::One
        );
        assert_eq!(
            dutch_roll_qualities(0.5, below(0.2), None, III, C).level,
            Level::Two
        );
        // Footnote: ωn²|φ/β| = 40 raises the Level-1 ζωn minimum by 0.014·20 = 0.28.
        let q = dutch_roll_qualities(2.0, 0.3, Some(10.0), I, A);
        assert!((q.criteria[1].limits[0].min.unwrap() - 0.63).abs() < 1e-12);
        assert_eq!(q.criteria[1].level, Level::Two); // ζωn = 0.6 < 0.63, ≥ 0.05 + 0.009·20

        let roll = |t: f64| roll_qualities(Some(t), I, A).level;
        assert_eq!(roll(1.0), Level::One);
        assert_eq!(roll(above(1.0)), Level::Two);
        assert_eq!(roll(1.4), Level::Two);
        assert_eq!(roll(above(1.4)), Level::Three);
        assert_eq!(roll(10.0), Level::Three);
        assert_eq!(roll(above(10.0)), BEYOND_LEVEL_3);
        assert_eq!(roll_qualities(Some(above(1.4)), II, B).level, Level::Two);
        assert_eq!(roll_qualities(None, I, A).level, BEYOND_LEVEL_3);

        let spiral = |c, k, t: f64| spiral_qualities(Some(t), c, k).level;
        assert_eq!(spiral(I, A, 12.0), Level::One);
        assert_eq!(spiral(I, A, below(12.0)), Level::Two);
        assert_eq!(spiral(IV, B, below(20.0)), Level::Two);
        assert_eq!(spiral(II, A, below(20.0)), Level::Two);
        assert_eq!(spiral(I, C, 8.0), Level::Two);
        assert_eq!(spiral(I, C, below(8.0)), Level::Three);
        assert_eq!(spiral(I, C, below(4.0)), BEYOND_LEVEL_3);
        assert_eq!(spiral_qualities(None, I, A).level, Level::One);

        assert_eq!(roll_spiral_qualities(0.5, B).level, Level::One);
        assert_eq!(roll_spiral_qualities(below(0.5), B).level, Level::Two);
        assert_eq!(roll_spiral_qualities(0.5, A).level, Level::Three);
        assert_eq!(roll_spiral_qualities(below(0.15), C).level, BEYOND_LEVEL_3);
    }

    #[test]
    fn navion_is_level_1_in_class_i_category_b() {
        let ac = crate::aircraft::Aircraft::load_named_or_file("navion").unwrap();
        let lin = crate::linear::linearize(&ac, &crate::trim::TrimTarget::level(&ac)).unwrap();
        let modes = crate::linear::analyse(&lin).unwrap();
        let fq = assess(&lin, &modes, I, B);
        assert!(fq.modes.iter().all(|m| m.level == Level::One), "{fq:?}");
        // CAP = ωn²/(n/α) with n/α = q̄ S CLα / W.
        let sp = &fq.modes[0];
        let wn = modes.modes[0].natural_frequency_rad_s.unwrap();
        let cap = sp
            .criteria
            .iter()
            .find(|c| c.quantity == "cap_per_g_s2")
            .unwrap();
        assert!((cap.value - wn * wn / lin.reference.n_alpha).abs() < 1e-12);
    }
}
