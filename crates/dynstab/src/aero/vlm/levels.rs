//! The steady lattice on coarser levels of the same geometry, for its discretisation error
//! ([`crate::aero::discretisation`]; docs/vlm.md, "Discretisation error"): the state analysed
//! on the given lattice is solved again with every chordwise and spanwise count halved
//! ([`Geometry::coarsened`]), and halved once more when that still coarsens.

use std::collections::BTreeMap;
use std::time::Instant;

use super::constraints::{CaseSolution, Drive, RunCase, solve_case};
use super::{Analysis, Condition, Options, Totals, analyse, table_map};
use crate::aero::discretisation::{ErrorEstimate, Levels, estimate_family};
use crate::error::Result;
use crate::geometry::Geometry;

/// The state every level is solved at.
#[derive(Debug, Clone, PartialEq)]
pub enum LevelState {
    /// α, β and Mach with no rates and no deflections ([`analyse`]).
    Condition(Condition),
    /// A run case whose every variable is given ([`solve_case`]; see [`fixed_case`]).
    Case(RunCase),
}

/// The coarse levels of a lattice analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct CoarseLevels {
    /// The vortex counts of every level, the given (fine) lattice first.
    pub levels: Levels,
    /// The analyses of the coarse levels, coarse first (one or two).
    pub analyses: Vec<Analysis>,
    /// Wall-clock time of the coarse levels, s.
    pub seconds: f64,
    /// Why coarsening stopped before two coarse levels, when a coarser geometry has no valid
    /// lattice (AVL's rules need a few spanwise vortices per section interval).
    pub stopped: Option<String>,
}

/// The run case that holds every variable of `solution` at its solved value: the same state,
/// solved without Newton iterations on any lattice of the geometry.
pub fn fixed_case(solution: &CaseSolution, mach: f64) -> RunCase {
    let [p, q, r] = solution.rates;
    RunCase {
        alpha: Drive::Value(solution.alpha),
        beta: Drive::Value(solution.beta),
        p: Drive::Value(p),
        q: Drive::Value(q),
        r: Drive::Value(r),
        controls: solution
            .deflections
            .iter()
            .map(|(n, d)| (n.clone(), Drive::Value(*d)))
            .collect(),
        mach,
    }
}

/// Solves `state` on the coarsened `geometry` (and on it coarsened again while that still
/// lowers the vortex count), `fine_vortices` being the count of the given lattice; `None`
/// when the geometry cannot be coarsened at all (every count already 1, or the first coarse
/// geometry has no valid lattice). A coarse geometry whose lattice cannot be built or solved
/// ends the levels there (`stopped`): the estimate never fails the analysis it estimates.
pub fn coarse_levels(
    geometry: &Geometry,
    fine_vortices: usize,
    state: &LevelState,
    options: &Options,
) -> Result<Option<CoarseLevels>> {
    let t0 = Instant::now();
    let mut counts = vec![fine_vortices];
    let mut analyses = Vec::new();
    let mut current = geometry.clone();
    let mut stopped = None;
    while analyses.len() < 2 && current.can_coarsen() {
        current = current.coarsened();
        let a = match solve_level(&current, state, options) {
            Ok(a) => a,
            Err(e) => {
                stopped = Some(format!("coarse level {}: {e}", analyses.len() + 1));
                break;
            }
        };
        if counts.last().is_some_and(|&n| a.n_vortices >= n) {
            break;
        }
        counts.push(a.n_vortices);
        analyses.push(a);
    }
    if analyses.is_empty() {
        return Ok(None);
    }
    Ok(Some(CoarseLevels {
        levels: Levels::new(counts)?,
        analyses,
        seconds: t0.elapsed().as_secs_f64(),
        stopped,
    }))
}

fn solve_level(geometry: &Geometry, state: &LevelState, options: &Options) -> Result<Analysis> {
    match state {
        LevelState::Condition(c) => analyse(geometry, c, options),
        LevelState::Case(case) => Ok(solve_case(geometry, case, options)?.analysis),
    }
}

/// The estimates of one analysis's families: its stability- and body-axis derivatives and
/// its totals.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisEstimates {
    /// Per stability-axis derivative.
    pub stability_axes: BTreeMap<String, ErrorEstimate>,
    /// Per body-axis derivative.
    pub body_axes: BTreeMap<String, ErrorEstimate>,
    /// Per total coefficient (CL, CDi, CY, Cl, Cm, Cn; CDv when the sections have polars).
    pub totals: BTreeMap<String, ErrorEstimate>,
}

impl CoarseLevels {
    /// The estimates of `fine`'s derivatives and totals (each table one family,
    /// [`estimate_family`]).
    pub fn estimates(&self, fine: &Analysis) -> Result<AnalysisEstimates> {
        let all: Vec<&Analysis> = std::iter::once(fine).chain(&self.analyses).collect();
        let family = |f: &dyn Fn(&Analysis) -> BTreeMap<String, f64>| {
            let maps: Vec<BTreeMap<String, f64>> = all.iter().map(|a| f(a)).collect();
            estimate_family(&self.levels, &maps)
        };
        Ok(AnalysisEstimates {
            stability_axes: family(&|a| table_map(&a.stability_axes))?,
            body_axes: family(&|a| table_map(&a.body_axes))?,
            totals: family(&|a| totals_map(&a.totals))?,
        })
    }
}

/// The totals by name (CDv only when present).
pub fn totals_map(t: &Totals) -> BTreeMap<String, f64> {
    let mut m = BTreeMap::from([
        ("CL".to_string(), t.CL),
        ("CDi".into(), t.CDi),
        ("CY".into(), t.CY),
        ("Cl".into(), t.Cl),
        ("Cm".into(), t.Cm),
        ("Cn".into(), t.Cn),
    ]);
    if let Some(v) = t.CDv {
        m.insert("CDv".into(), v);
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::examples::rectangular_wing;

    #[test]
    fn a_plate_gets_three_levels_and_a_run_case_matches_its_condition() {
        let g = rectangular_wing(8.0, 8, 4);
        let c = Condition {
            alpha: 0.05,
            beta: 0.0,
            mach: 0.0,
        };
        let opts = Options::default();
        let fine = analyse(&g, &c, &opts).unwrap();
        let levels = coarse_levels(&g, fine.n_vortices, &LevelState::Condition(c), &opts)
            .unwrap()
            .unwrap();
        assert_eq!(levels.levels.vortices(), &[64, 16, 4]);
        let e = levels.estimates(&fine).unwrap();
        assert!(e.body_axes["CL_alpha"].magnitude() > 0.0);
        // The same state as a run case with every value given: the same coarse values.
        let case = RunCase {
            alpha: Drive::Value(0.05),
            ..RunCase::at_alpha(0.0, 0.0)
        };
        let by_case = coarse_levels(&g, fine.n_vortices, &LevelState::Case(case), &opts)
            .unwrap()
            .unwrap();
        let (a, b) = (&levels.analyses[0], &by_case.analyses[0]);
        let (x, y) = (
            a.body_axes.get("CL_alpha").unwrap(),
            b.body_axes.get("CL_alpha").unwrap(),
        );
        assert!((x - y).abs() < 1e-10 * x.abs(), "{x} vs {y}");
        // One strip and one chordwise panel everywhere: nothing to coarsen.
        let ones = rectangular_wing(8.0, 1, 1);
        let state = LevelState::Condition(c);
        assert!(coarse_levels(&ones, 2, &state, &opts).unwrap().is_none());
    }
}
