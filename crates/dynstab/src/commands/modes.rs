//! `dynstab modes`: trim, linearization, named eigenmodes, their approximations, MIL-F-8785C
//! levels and the linearization cross-check in one document.

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use super::CommandOutput;
use super::input::{AircraftInput, LoadedAircraft};
use crate::aircraft::{Aircraft, AircraftClass, FlightPhase};
use crate::dynamics::ensemble::check_band_request;
use crate::error::{Error, Result, ResultExt};
use crate::flying_qualities::{FlyingQualities, assess};
use crate::flying_qualities::{LevelProbability, level_probabilities};
use crate::linear::avl_linearization;
use crate::linear::crosscheck::{LinearizationCheck, crosscheck};
use crate::linear::uncertainty::{
    self, ModeDistribution, ModeSpread, UncertainDerivative, mode_distributions,
};
use crate::linear::{
    Approximation, DimensionalDerivatives, FlightReference, Mode, analyse, linearize,
};
use crate::report::figure::Figure;
use crate::trim::{Trim, TrimTarget};

/// Which flying-qualities class and category to grade against; `None` takes the aircraft
/// file's `[flying_qualities]` entry.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct ModesOptions {
    /// MIL-F-8785C airplane class.
    pub class: Option<AircraftClass>,
    /// Flight-phase category.
    pub category: Option<FlightPhase>,
}

/// The modes document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModesReport {
    /// Aircraft name.
    pub aircraft: String,
    /// The level trim linearized about.
    pub trim: Trim,
    /// Reference quantities of the linearization.
    pub reference: FlightReference,
    /// The named eigenmodes.
    pub modes: Vec<Mode>,
    /// Literal approximations of the modes and their errors against the full model.
    pub approximations: Vec<Approximation>,
    /// Levels, when a class and a category are known.
    pub flying_qualities: Option<FlyingQualities>,
    /// SI dimensional derivatives (docs/linear.md).
    pub dimensional_derivatives: DimensionalDerivatives,
    /// Numerical Jacobian of the 6-DOF against the textbook state space.
    pub linearization_check: LinearizationCheck,
    /// Units of the document.
    pub units: &'static str,
    /// Validity warnings (docs/validity.md); left out of the JSON when there are none.
    #[serde(skip_serializing_if = "crate::validity::Warnings::is_empty")]
    pub warnings: crate::validity::Warnings,
    /// The vortex kernel of the lattice, for an aircraft built from a geometry (left out of the
    /// JSON otherwise): which one ran, as `derivatives` says it (docs/vlm.md, "Vortex core").
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vortex_core: Option<String>,
    /// The modes' uncertainty from the derivatives' standard errors; left out of the JSON when
    /// the aircraft has none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<ModesUncertainty>,
}

/// Trims `aircraft` level at its reference condition, linearizes, names and grades the modes
/// and cross-checks the linearization.
pub fn modes_report(aircraft: &Aircraft, options: &ModesOptions) -> Result<ModesReport> {
    let lin = linearize(aircraft, &TrimTarget::level(aircraft))?;
    modes_report_from(aircraft, lin, options)
}

/// The modes document of an existing linearization `lin` of `aircraft` (e.g. AVL's eigenmode
/// system, [`crate::linear::avl_linearization`]); its `linearization_check` compares `lin` with
/// the numerical Jacobian of dynstab's 6-DOF equations at `lin.trim`.
pub fn modes_report_from(
    aircraft: &Aircraft,
    lin: crate::linear::Linearization,
    options: &ModesOptions,
) -> Result<ModesReport> {
    let analysis = analyse(&lin)?;
    let check = crosscheck(aircraft, &lin)?;
    let class = options.class.or(aircraft.flying_qualities.class);
    let category = options.category.or(aircraft.flying_qualities.category);
    let flying_qualities = match (class, category) {
        (Some(c), Some(k)) => Some(assess(&lin, &analysis, c, k)),
        _ => None,
    };
    let t = &lin.trim;
    let warnings =
        aircraft.condition_warnings("modes (trim)", t.alpha, 0.0, t.speed, t.altitude, [0.0; 3]);
    let report = ModesReport {
        aircraft: aircraft.name.clone(),
        trim: lin.trim,
        reference: lin.reference,
        modes: analysis.modes,
        approximations: analysis.approximations,
        flying_qualities,
        dimensional_derivatives: lin.derivatives,
        linearization_check: check,
        units: "eigenvalues 1/s; frequencies rad/s; times s; SI dimensional derivatives (see docs/linear.md)",
        warnings,
        vortex_core: None,
        uncertainty: None,
    };
    crate::validity::require_finite(&format!("modes of {}", aircraft.name), &report)?;
    Ok(report)
}

/// Which linearization `modes` takes of an aircraft built from a geometry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LinearizationChoice {
    /// dynstab's: level flight (pitch angle = alpha), thrust along body x balancing the drag.
    #[default]
    Dynstab,
    /// AVL's eigenmode system (MODE/SYSMAT): the lattice's trimmed state at the pitch angle
    /// `elevation` (AVL's default 0), no thrust, AVL's apparent-mass equations
    /// (docs/avl-modes.md).
    Avl,
}

/// The options of `dynstab modes`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct ModesRequest {
    /// The aircraft and its condition.
    #[serde(flatten)]
    pub aircraft: AircraftInput,
    /// MIL-F-8785C class and category (override the file's `[flying_qualities]`).
    #[serde(flatten)]
    pub grading: ModesOptions,
    /// Linearization of a geometry's aircraft.
    pub linearization: LinearizationChoice,
    /// Pitch angle of AVL's eigenmode system, degrees (AVL's run-case "elevation", default 0);
    /// with `linearization = avl` only.
    pub elevation: Option<f64>,
    /// Propagation of the derivatives' uncertainty (the aircraft file's `[aero.uncertainty]`).
    #[serde(flatten)]
    pub uncertainty: UncertaintyOptions,
}

/// How `modes` propagates the derivatives' standard errors (docs/uncertainty.md). First order
/// runs whenever the aircraft has any; the Monte Carlo only when `samples` is given.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct UncertaintyOptions {
    /// Monte Carlo sample count (`--samples`), 2 … 100,000; `None`: first order only.
    pub samples: Option<usize>,
    /// Seed of the samples (`--seed`, default 0): the same seed gives the same samples and
    /// results on any machine and thread count.
    pub seed: u64,
}

/// The propagated uncertainty of the modes (the JSON's `uncertainty`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModesUncertainty {
    /// The uncertain derivatives: nominal values and standard errors.
    pub derivatives: Vec<UncertainDerivative>,
    /// Where the standard errors come from (the file's `source`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// First-order standard deviations and variance shares per mode (`None` where the
    /// eigenvalues are repeated and first order does not exist; see `notes`).
    pub first_order: Option<Vec<ModeSpread>>,
    /// The Monte Carlo, with `samples`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub monte_carlo: Option<MonteCarloModes>,
    /// What limits the numbers.
    pub notes: Vec<String>,
}

/// The Monte Carlo over the derivatives.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonteCarloModes {
    /// Samples drawn.
    pub samples: usize,
    /// Their seed.
    pub seed: u64,
    /// Samples that did not trim or linearize (left out of the distributions).
    pub failed: usize,
    /// The first few failures' messages.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub failures: Vec<String>,
    /// Each nominal mode's distribution.
    pub modes: Vec<ModeDistribution>,
    /// Level probabilities per graded mode and overall (`None` without a class and category).
    pub levels: Option<Vec<LevelProbability>>,
}

/// The modes document and the aircraft it is of.
#[derive(Debug, Clone, PartialEq)]
pub struct ModesOutcome {
    /// The aircraft as flown (its notes say how a geometry was built and linearized).
    pub loaded: LoadedAircraft,
    /// The document.
    pub document: ModesReport,
}

impl ModesOutcome {
    /// The s-plane plot of the eigenvalues.
    pub fn s_plane(&self) -> Figure {
        crate::report::figures::s_plane(&self.document.aircraft, &self.document.modes)
    }
}

/// `v` with `digits` decimals, or a dash when absent: the cells of the text tables of
/// `modes`, `dutch-roll` and `sweep` (an absent frequency, damping or peak is never shown as
/// NaN).
pub(crate) fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("—".into(), |x| format!("{x:.digits$}"))
}

impl CommandOutput for ModesOutcome {
    fn json(&self) -> Result<serde_json::Value> {
        super::json_value(&self.document)
    }

    /// The trim line, the mode table, the approximations, the MIL-F-8785C levels (or why
    /// there are none) and the linearization check.
    fn text(&self) -> String {
        modes_text(&self.document)
    }

    fn notes(&self) -> Vec<String> {
        self.loaded.notes.clone()
    }

    fn warnings(&self) -> Vec<String> {
        self.document.warnings.as_slice().to_vec()
    }
}

/// The text table of a modes document (what `dynstab modes` prints without `--json`).
fn modes_text(r: &ModesReport) -> String {
    // Writing to a String cannot fail: the `fmt::Result`s below are always Ok.
    let mut o = String::new();
    let t = &r.trim;
    let _ = writeln!(
        o,
        "{}: trim at V = {:.2} m/s, h = {:.0} m: α = {:.3}°, δe = {:.3}°, thrust = {:.1} N",
        r.aircraft,
        t.speed,
        t.altitude,
        t.alpha.to_degrees(),
        t.elevator.to_degrees(),
        t.thrust
    );
    let _ = writeln!(
        o,
        "{:<13} {:>22} {:>9} {:>7} {:>9} {:>11} {:>9} {:>8}",
        "mode", "eigenvalue (1/s)", "ωn rad/s", "ζ", "period s", "T½/T2 s", "τ s", "stable"
    );
    for m in &r.modes {
        let l = m.eigenvalue();
        let eig = if m.eigenvalues.len() == 2 && l.im == 0.0 {
            format!("{:.4}, {:.4}", m.eigenvalues[0][0], m.eigenvalues[1][0])
        } else if l.im != 0.0 {
            format!("{:.4} ± {:.4}i", l.re, l.im)
        } else {
            format!("{:.4}", l.re)
        };
        let th = match (m.time_to_half_s, m.time_to_double_s) {
            (Some(h), _) => format!("½ {h:.2}"),
            (_, Some(d)) => format!("2× {d:.2}"),
            _ => "—".into(),
        };
        let _ = writeln!(
            o,
            "{:<13} {:>22} {:>9} {:>7} {:>9} {:>11} {:>9} {:>8}",
            m.name.as_str(),
            eig,
            opt(m.natural_frequency_rad_s, 4),
            opt(m.damping_ratio, 4),
            opt(m.period_s, 2),
            th,
            opt(m.time_constant_s, 3),
            if m.stable { "yes" } else { "NO" }
        );
    }
    let percent = |e: Option<f64>| e.map_or("—".into(), |e| format!("{:+.1}%", 100.0 * e));
    let _ = writeln!(o, "\napproximations (error vs full model):");
    for a in &r.approximations {
        let _ = writeln!(
            o,
            "  {:<13} ωn {:>8} ({:>7})  ζ {:>7} ({:>7})  {}",
            a.mode.as_str(),
            opt(a.natural_frequency_rad_s, 4),
            percent(a.frequency_error),
            opt(a.damping_ratio, 4),
            percent(a.damping_error),
            a.model
        );
    }
    match &r.flying_qualities {
        Some(fq) => {
            let _ = writeln!(
                o,
                "\nMIL-F-8785C, class {:?}, category {:?} (level 4 = worse than Level 3):",
                fq.class, fq.category
            );
            for m in &fq.modes {
                let crit: Vec<String> = m
                    .criteria
                    .iter()
                    .map(|c| format!("{} = {:.4} (L{})", c.quantity, c.value, c.level))
                    .collect();
                let _ = writeln!(o, "  {:<13} Level {}  {}", m.mode, m.level, crit.join(", "));
                for n in &m.notes {
                    let _ = writeln!(o, "  {:<13}   note: {n}", "");
                }
            }
        }
        None => {
            let _ = writeln!(
                o,
                "\nflying qualities: the file gives no [flying_qualities] class/category; pass \
                 --class and --category"
            );
        }
    }
    if let Some(u) = &r.uncertainty {
        uncertainty_text(&mut o, u);
    }
    let _ = writeln!(
        o,
        "\nJacobian vs textbook state space: max relative difference {:.1e}",
        r.linearization_check
            .jacobian_vs_textbook_max_relative_difference
    );
    o
}

/// The uncertainty lines of the modes text: per mode ωn and ζ with their standard deviation
/// (the Monte Carlo's when it ran, first order otherwise), the largest variance shares of ζ
/// (of ωn for a mode without ζ) and the level probabilities.
fn uncertainty_text(o: &mut String, u: &ModesUncertainty) {
    let what = match &u.monte_carlo {
        Some(mc) => format!(
            "Monte Carlo, {} samples (seed {}; {} failed): mean ± sd [5 %, 95 %]",
            mc.samples, mc.seed, mc.failed
        ),
        None => "first order: value ± sd".into(),
    };
    let _ = writeln!(
        o,
        "\nuncertainty from {} derivative standard errors{} — {what}:",
        u.derivatives.len(),
        u.source
            .as_ref()
            .map_or(String::new(), |s| format!(" ({s})"))
    );
    let spreads = u.first_order.as_deref().unwrap_or(&[]);
    let modes: Vec<crate::linear::ModeName> = match (&u.monte_carlo, spreads) {
        (Some(mc), _) => mc.modes.iter().map(|m| m.mode).collect(),
        (None, s) => s.iter().map(|m| m.mode).collect(),
    };
    for mode in modes {
        let mut cells = Vec::new();
        for (q, label, unit) in [
            ("natural_frequency_rad_s", "ωn", " rad/s"),
            ("damping_ratio", "ζ", ""),
            ("time_constant_s", "τ", " s"),
        ] {
            if let Some(cell) = quantity_cell(u, spreads, mode, q) {
                cells.push(format!("{label} {cell}{unit}"));
            }
        }
        let level = u
            .monte_carlo
            .as_ref()
            .and_then(|mc| mc.levels.as_ref())
            .and_then(|l| l.iter().find(|p| p.mode == mode.as_str()))
            .map(|p| format!(", P(Level 1) {:.2}", p.level_1()))
            .unwrap_or_default();
        let _ = writeln!(o, "  {:<13} {}{level}", mode.as_str(), cells.join(", "));
        if let Some(shares) = top_shares(spreads, mode) {
            let _ = writeln!(o, "  {:<13}   variance of {shares}", "");
        }
    }
    if let Some(all) = u
        .monte_carlo
        .as_ref()
        .and_then(|mc| mc.levels.as_ref())
        .and_then(|l| l.iter().find(|p| p.mode == "all"))
    {
        let p = all.probabilities;
        let _ = writeln!(
            o,
            "  every mode: P(Level 1) {:.2}, P(Level 2) {:.2}, P(Level 3) {:.2}, P(worse) {:.2} (nominal Level {})",
            p[0], p[1], p[2], p[3], all.nominal_level
        );
    }
}

/// `value ± sd`, with `[p5, p95]` from the Monte Carlo when it ran.
fn quantity_cell(
    u: &ModesUncertainty,
    spreads: &[ModeSpread],
    mode: crate::linear::ModeName,
    quantity: &str,
) -> Option<String> {
    if let Some(mc) = &u.monte_carlo {
        let d = mc.modes.iter().find(|m| m.mode == mode)?;
        let q = d.quantities.iter().find(|q| q.quantity == quantity)?;
        return Some(format!(
            "{:.4} ± {:.4} [{:.4}, {:.4}]",
            q.mean, q.standard_deviation, q.percentiles[0], q.percentiles[2]
        ));
    }
    let q = spreads
        .iter()
        .find(|m| m.mode == mode)?
        .quantity(quantity)?;
    Some(format!("{:.4} ± {:.4}", q.value, q.standard_deviation))
}

/// The three largest variance shares of ζ (or of ωn, or τ), e.g. "ζ: Cn_r 61 %, Cn_beta 22 %".
fn top_shares(spreads: &[ModeSpread], mode: crate::linear::ModeName) -> Option<String> {
    let s = spreads.iter().find(|m| m.mode == mode)?;
    let (label, q) = [
        ("ζ", "damping_ratio"),
        ("ωn", "natural_frequency_rad_s"),
        ("τ", "time_constant_s"),
    ]
    .into_iter()
    .find_map(|(l, q)| s.quantity(q).map(|x| (l, x)))?;
    let top: Vec<String> = q
        .shares
        .iter()
        // A longitudinal derivative's share of a lateral mode is exactly 0: not listed.
        .filter(|x| x.share.abs() >= 0.005)
        .take(3)
        .map(|x| format!("{} {:.0} %", x.derivative, 100.0 * x.share))
        .collect();
    Some(format!("{label}: {}", top.join(", ")))
}

/// Runs `dynstab modes`.
pub fn run(request: &ModesRequest) -> Result<ModesOutcome> {
    check_request(request)?;
    let loaded = request.aircraft.load()?;
    modes_of_loaded(request, loaded)
}

/// The options' consistency, before anything is built.
pub(crate) fn check_request(request: &ModesRequest) -> Result<()> {
    let avl = request.linearization == LinearizationChoice::Avl;
    if request.elevation.is_some() && !avl {
        return Err(Error::Request(
            "--elevation is the pitch angle of AVL's system: give it with --linearization avl"
                .into(),
        ));
    }
    if avl && !request.aircraft.is_geometry() {
        return Err(Error::Request(
            "--linearization avl needs a geometry with --mass FILE.mass".into(),
        ));
    }
    if avl && request.aircraft.xcg.is_some() {
        return Err(Error::Request(
            "--linearization avl takes the CG of the mass file; --xcg does not apply".into(),
        ));
    }
    Ok(())
}

/// `dynstab modes` on an aircraft already built from `request.aircraft` (or, in a study, from
/// a variant of it): the linearization the request chooses, the named modes and their levels.
pub fn modes_of_loaded(request: &ModesRequest, mut loaded: LoadedAircraft) -> Result<ModesOutcome> {
    let avl = request.linearization == LinearizationChoice::Avl;
    let aircraft = &loaded.aircraft;
    let document = match loaded.geometry.as_ref().filter(|_| avl) {
        Some(built) => {
            let elevation = request.elevation.unwrap_or(0.0);
            let lin = avl_linearization(built, super::radians("--elevation", elevation)?)
                .context_with(|| format!("AVL's eigenmode system of '{}'", request.aircraft.aircraft))?;
            loaded.notes.push(format!(
                "AVL's eigenmode system (--linearization avl): the lattice's trimmed state at pitch angle {elevation} deg, no thrust; the state is not an equilibrium when the pitch angle differs from alpha (residuals in the trim)"
            ));
            if built.apparent.is_some() {
                loaded.notes.push(
                    "AVL's apparent-mass equations (m + M_a with its weight, I + J_a): the Jacobian check compares them with dynstab's 6-DOF model, whose apparent-mass terms differ by design (with --apparent-mass off the two agree)".into(),
                );
            }
            modes_report_from(aircraft, lin, &request.grading)
        }
        None => modes_report(aircraft, &request.grading),
    }
    .context_with(|| format!("linearizing '{}'", aircraft.name))?;
    let uncertainty = if avl {
        if !aircraft.uncertainty.is_empty() {
            loaded.notes.push(
                "the derivatives' uncertainty is propagated through dynstab's linearization only; with --linearization avl it is not".into(),
            );
        }
        None
    } else {
        modes_uncertainty(aircraft, &request.grading, &request.uncertainty)?
    };
    let document = ModesReport {
        vortex_core: loaded.vortex_core().map(|c| c.describe()),
        uncertainty,
        ..document
    };
    Ok(ModesOutcome { loaded, document })
}

/// How many sample failures are quoted in the document.
const QUOTED_FAILURES: usize = 3;

/// The modes' uncertainty of `aircraft` (level trim at its condition): first order always,
/// the Monte Carlo with `options.samples`; `None` when the derivatives carry no uncertainty
/// (an error if samples were asked for).
pub fn modes_uncertainty(
    aircraft: &Aircraft,
    grading: &ModesOptions,
    options: &UncertaintyOptions,
) -> Result<Option<ModesUncertainty>> {
    if aircraft.uncertainty.is_empty() {
        if let Some(n) = options.samples {
            // Refuses: the derivatives carry no standard errors to sample.
            check_band_request(aircraft, n)?;
        }
        return Ok(None);
    }
    let target = TrimTarget::level(aircraft);
    let derivatives = uncertainty::uncertain_derivatives(aircraft)?;
    let lin = linearize(aircraft, &target)?;
    let analysis = analyse(&lin)?;
    let mut notes = vec![
        "first order: eigenvalue sensitivities w^T (dA/dp) v, A differentiated with re-trim; exact for small standard errors (docs/uncertainty.md)".to_string(),
    ];
    let first_order = match uncertainty::first_order(aircraft, &target, &analysis, &lin) {
        Ok(f) => Some(f),
        Err(e @ Error::Numerical(_)) => {
            notes.push(format!("no first-order spread: {e}"));
            None
        }
        Err(e) => return Err(e),
    };
    let monte_carlo = match options.samples {
        Some(n) => Some(monte_carlo(
            aircraft,
            &target,
            &lin,
            &analysis,
            grading,
            n,
            options.seed,
        )?),
        None => None,
    };
    Ok(Some(ModesUncertainty {
        derivatives,
        source: aircraft.uncertainty.source.clone(),
        first_order,
        monte_carlo,
        notes,
    }))
}

fn monte_carlo(
    aircraft: &Aircraft,
    target: &TrimTarget,
    lin: &crate::linear::Linearization,
    analysis: &crate::linear::ModalAnalysis,
    grading: &ModesOptions,
    samples: usize,
    seed: u64,
) -> Result<MonteCarloModes> {
    let outcomes = uncertainty::sample_analyses(aircraft, target, samples, seed)?;
    let failures: Vec<String> = outcomes
        .iter()
        .filter_map(|o| o.result.as_ref().err().cloned())
        .collect();
    let class = grading.class.or(aircraft.flying_qualities.class);
    let category = grading.category.or(aircraft.flying_qualities.category);
    let levels = match (class, category) {
        (Some(c), Some(k)) => {
            let graded: Vec<FlyingQualities> = outcomes
                .iter()
                .filter_map(|o| o.result.as_ref().ok())
                .map(|(l, a)| assess(l, a, c, k))
                .collect();
            Some(level_probabilities(&assess(lin, analysis, c, k), &graded))
        }
        _ => None,
    };
    Ok(MonteCarloModes {
        samples,
        seed,
        failed: failures.len(),
        failures: failures.into_iter().take(QUOTED_FAILURES).collect(),
        modes: mode_distributions(analysis, &outcomes),
        levels,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::ModeName;

    #[test]
    fn oscillatory_modes_have_omega_n_equal_to_the_eigenvalue_modulus() {
        let ac = Aircraft::load_named_or_file("navion").unwrap();
        let r = modes_report(&ac, &ModesOptions::default()).unwrap();
        let mut oscillatory = 0;
        for m in &r.modes {
            let l = m.eigenvalue();
            if l.im != 0.0 {
                oscillatory += 1;
                let wn = m.natural_frequency_rad_s.unwrap();
                assert!((wn - l.norm()).abs() < 1e-12 * wn, "{:?}", m.name);
                let zeta = m.damping_ratio.unwrap();
                assert!((zeta + l.re / l.norm()).abs() < 1e-12, "{:?}", m.name);
            }
        }
        // Short period, phugoid and Dutch roll of the Navion are all oscillatory.
        assert_eq!(oscillatory, 3);
        // Graded exactly when the file gives both class and category.
        let fq = ac.flying_qualities;
        assert_eq!(
            r.flying_qualities.is_some(),
            fq.class.is_some() && fq.category.is_some()
        );
        assert!(
            r.linearization_check
                .jacobian_vs_textbook_max_relative_difference
                < 1e-5
        );
    }

    #[test]
    fn a_given_class_and_category_are_graded() {
        let ac = Aircraft::load_named_or_file("navion").unwrap();
        let options = ModesOptions {
            class: Some(AircraftClass::IV),
            category: Some(FlightPhase::A),
        };
        let r = modes_report(&ac, &options).unwrap();
        let fq = r.flying_qualities.unwrap();
        assert_eq!(fq.class, AircraftClass::IV);
        assert!(r.modes.iter().any(|m| m.name == ModeName::DutchRoll));
    }

    #[test]
    fn the_text_has_one_row_per_mode_of_the_document_and_its_levels() {
        let request: ModesRequest = crate::commands::parse_request(
            r#"{"aircraft": "navion", "class": "IV", "category": "A"}"#,
        )
        .unwrap();
        let outcome = run(&request).unwrap();
        let (text, json) = (outcome.text(), outcome.json().unwrap());
        let speed = json["trim"]["speed_m_s"].as_f64().unwrap();
        assert!(
            text.lines()
                .next()
                .unwrap()
                .contains(&format!("trim at V = {speed:.2} m/s")),
            "{text}"
        );
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines[1].starts_with("mode ") && lines[1].ends_with("stable"));
        let modes = json["modes"].as_array().unwrap();
        assert!(!modes.is_empty());
        for (m, line) in modes.iter().zip(&lines[2..]) {
            assert!(line.starts_with(m["name"].as_str().unwrap()), "{line}");
            if let Some(wn) = m["natural_frequency_rad_s"].as_f64() {
                assert!(line.contains(&format!(" {wn:.4} ")), "{line}");
            }
        }
        assert_eq!(json["flying_qualities"]["class"], "IV");
        assert!(text.contains("MIL-F-8785C, class IV, category A"), "{text}");
        assert_eq!(
            outcome.warnings(),
            outcome.document.warnings.as_slice().to_vec()
        );
        assert_eq!(opt(None, 3), "—");
        assert_eq!(opt(Some(1.23456), 3), "1.235");
    }
}
