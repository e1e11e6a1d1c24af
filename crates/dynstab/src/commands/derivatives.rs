//! `dynstab derivatives`: stability and control derivatives of a geometry by the vortex
//! lattice.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::input::VortexCoreChoice;
use super::{CommandOutput, LimitsRequest, MassOptions};
use crate::aero::discretisation::ErrorEstimate;
use crate::aero::vlm::levels::{CoarseLevels, LevelState, coarse_levels, fixed_case};
use crate::aero::vlm::{self, Analysis, Condition, Options, Timing, Totals};
use crate::aircraft::{
    FlightCondition, MassProperties, aircraft_from_lattice, lattice_aircraft_toml,
};
use crate::error::{Error, Result, ResultExt, require_finite, require_positive};
use crate::geometry::Geometry;
use crate::io::avl;
use crate::validity::{REFUSED_ANGLE_DEG, SMALL_ANGLE_DEG, Warnings, prandtl_glauert};

/// What to analyse and how.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatticeOptions {
    /// Angle of attack, rad.
    pub alpha_rad: f64,
    /// Sideslip, rad (positive: wind from the right).
    pub beta_rad: f64,
    /// Mach number for Prandtl–Glauert (`None`: the geometry's).
    pub mach: Option<f64>,
    /// Threads for the LU factorisation (0: all).
    pub threads: usize,
    /// Memory cap for the solve, bytes (`None`: what the system has available).
    pub memory_limit: Option<u128>,
    /// Cap on the solve's estimated processor time, s (`None`: none).
    pub cpu_limit_s: Option<f64>,
    /// Moment reference point (the CG of a mass file), body axes, m; `None` keeps the
    /// geometry's.
    pub cg_m: Option<[f64; 3]>,
    /// Metres per geometry length unit (converts `cg_m` to geometry units).
    pub length_unit_m: f64,
    /// The vortex kernel (singular, or AVL's finite core).
    pub vortex_core: vlm::VortexCore,
}

/// A lattice analysis with the geometry it was made on (reference point and Mach as used).
#[derive(Debug, Clone, PartialEq)]
pub struct LatticeRun {
    /// The geometry as analysed.
    pub geometry: Geometry,
    /// The full analysis (span loading, tables, totals).
    pub analysis: Analysis,
    /// Validity warnings: angles beyond the lattice's small-angle range, Mach beyond
    /// Prandtl–Glauert's (docs/validity.md).
    pub warnings: Warnings,
    /// The AVL run case solved (`derivatives --run`), if any.
    pub run_case: Option<RunCaseReport>,
    /// The state analysed, for solving it again on coarser lattices (its discretisation
    /// error, [`estimate_error`]).
    pub state: LevelState,
    /// Wall-clock time of the analysis (the fine lattice), s.
    pub seconds: f64,
}

/// The solved AVL run case of a `derivatives --run` document: the constraints as read and the
/// values of every variable that meets them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunCaseReport {
    /// The run file.
    pub file: String,
    /// The case number.
    pub number: usize,
    /// The case name.
    pub name: String,
    /// The constraints, as AVL writes them (`alpha -> CL = 0.5`; angles in degrees).
    pub constraints: Vec<String>,
    /// Solved angle of attack, degrees.
    pub alpha_deg: f64,
    /// Solved sideslip, degrees.
    pub beta_deg: f64,
    /// Solved stability-axis rates pb/2V, qc/2V, rb/2V.
    pub rates: [f64; 3],
    /// Solved deflection of every control, degrees, in the file's sign (right-handed about
    /// the hinge vector, as AVL reports them).
    pub deflections_deg: BTreeMap<String, f64>,
    /// Moment reference point used (the case's CG when it lists X_cg, Y_cg, Z_cg), body axes
    /// (x forward, y right, z down), geometry units.
    pub reference_point: [f64; 3],
    /// Newton iterations of the constrained solve (0: every variable given).
    pub newton_iterations: usize,
}

/// The derivatives document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DerivativesReport {
    /// Geometry name.
    pub geometry: String,
    /// The condition analysed, degrees for people.
    pub condition: LatticeCondition,
    /// Units of the document.
    pub units: &'static str,
    /// Number of vortices.
    pub vortices: usize,
    /// The vortex kernel used ([`vlm::VortexCore::describe`]).
    pub vortex_core: String,
    /// Total coefficients at the condition.
    pub totals: Totals,
    /// Derivatives in stability axes by name (`CL_alpha`, ...), per radian.
    pub stability_axes: BTreeMap<String, f64>,
    /// Derivatives in body axes by name, per radian.
    pub body_axes: BTreeMap<String, f64>,
    /// Neutral point x, body axes, geometry length units.
    pub neutral_point_x: f64,
    /// Static margin (x_ref − x_np)/c.
    pub static_margin: f64,
    /// Span efficiency e.
    pub span_efficiency: f64,
    /// Wall-clock time of each stage, s, and of the discretisation error estimate.
    pub timing_s: DerivativesTiming,
    /// Remarks of the analysis.
    pub notes: Vec<String>,
    /// Validity warnings (docs/validity.md); left out of the JSON when there are none.
    #[serde(skip_serializing_if = "Warnings::is_empty")]
    pub warnings: Warnings,
    /// The AVL run case solved (`derivatives --run`); left out of the JSON otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub run_case: Option<RunCaseReport>,
    /// The discretisation error of every derivative and total (docs/vlm.md, "Discretisation
    /// error"); left out of the JSON with `error_estimate = off`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error_estimate: Option<ErrorEstimateReport>,
}

/// The discretisation error of a lattice analysis: the same state solved with the chordwise
/// and spanwise vortex counts halved (and halved again), Richardson-extrapolated
/// ([`crate::aero::discretisation`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ErrorEstimateReport {
    /// What the numbers are.
    pub method: String,
    /// Vortices of each lattice level, the analysed (fine) one first.
    pub vortices: Vec<usize>,
    /// Refinement ratios between consecutive levels, √(N_fine/N_coarse).
    pub refinement_ratios: Vec<f64>,
    /// Per stability-axis derivative: error (per radian, signed: converged ≈ value + error,
    /// or a magnitude for the fall-back methods), relative error, order, method.
    pub stability_axes: BTreeMap<String, ErrorEstimate>,
    /// Per body-axis derivative, as `stability_axes`.
    pub body_axes: BTreeMap<String, ErrorEstimate>,
    /// Per total coefficient (CL, CDi, CY, Cl, Cm, Cn; CDv with section polars).
    pub totals: BTreeMap<String, ErrorEstimate>,
    /// The coarse levels' share of the run (fine lattice + coarse levels) predicted by the
    /// solver's operation counts ([`vlm::solve::cpu_estimate`] of each level's influence
    /// coefficients), 0–1: the same on every run; the measured share is
    /// `timing_s.error_estimate.share_of_run`.
    pub predicted_share_of_run: f64,
    /// Derivatives whose estimate exceeds [`NOTE_RELATIVE_ERROR`] of their value, and the
    /// cost when its predicted share exceeds [`NOTE_SHARE_OF_RUN`].
    pub notes: Vec<String>,
}

/// Relative discretisation error above which a derivative gets a note (5 %, the size of the
/// lattice's own error against wind-tunnel lift slopes; docs/validity.md).
pub const NOTE_RELATIVE_ERROR: f64 = 0.05;

/// Share of the run above which the estimate's cost gets a note (the estimate is meant to be
/// on by default because it costs less than this).
pub const NOTE_SHARE_OF_RUN: f64 = 0.25;

/// Whether `derivatives` estimates the lattice's discretisation error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ErrorEstimateChoice {
    /// Solve the coarser levels and report the estimate (default).
    #[default]
    On,
    /// The fine lattice only.
    Off,
}

/// The wall-clock times of a `derivatives` run (the only values that differ between two
/// runs of one request).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct DerivativesTiming {
    /// The lattice's stages, s.
    #[serde(flatten)]
    pub stages: Timing,
    /// The discretisation error estimate; left out when it is off.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error_estimate: Option<EstimateTiming>,
}

/// What the discretisation error estimate cost.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct EstimateTiming {
    /// Wall-clock time of the coarse levels, s.
    pub seconds: f64,
    /// Their share of the run: coarse levels / (fine lattice + coarse levels), 0–1.
    pub share_of_run: f64,
}

/// Angle of attack, sideslip and Mach number of a lattice analysis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LatticeCondition {
    /// Angle of attack, degrees.
    pub alpha_deg: f64,
    /// Sideslip, degrees.
    pub beta_deg: f64,
    /// Mach number.
    pub mach: f64,
}

/// The totals of the document (the lattice's [`Totals`]).
pub type LatticeTotals = Totals;

/// The options of `dynstab derivatives`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct DerivativesRequest {
    /// Geometry: an AVL `.avl` file, a dynstab geometry `.toml`, or a built-in name.
    pub geometry: String,
    /// Angle of attack, degrees.
    pub alpha: f64,
    /// Sideslip, degrees (positive: wind from the right).
    pub beta: f64,
    /// Mach number for Prandtl–Glauert (default: the geometry file's).
    pub mach: Option<f64>,
    /// Worker threads of the lattice — influence matrix, LU and forces (0: every core; 1 for
    /// one analysis per core side by side).
    pub threads: usize,
    /// Vortex kernel.
    pub vortex_core: VortexCoreChoice,
    /// Caps on the run.
    #[serde(flatten)]
    pub limits: LimitsRequest,
    /// AVL `.mass` file: mass, inertia and CG (the CG becomes the moment reference).
    pub mass: Option<PathBuf>,
    /// The aircraft file's mass and inertia as numbers (instead of `mass`).
    #[serde(flatten)]
    pub mass_options: MassOptions,
    /// Reference speed of the aircraft file, m/s.
    pub speed: Option<f64>,
    /// Reference altitude of the aircraft file, m.
    pub altitude: f64,
    /// Metres per geometry length unit when no mass file gives it (AVL files have no unit).
    pub length_unit: Option<f64>,
    /// AVL run file (`.run`): solve its case as AVL's OPER does (constraints such as
    /// `alpha -> CL = 0.5`; the case's Mach, CG and CDo). Excludes alpha, beta, mach and mass.
    pub run: Option<PathBuf>,
    /// The run case number of `run` (default: the file's first case).
    pub case: Option<usize>,
    /// Estimate the lattice's discretisation error from coarser lattices (docs/vlm.md).
    pub error_estimate: ErrorEstimateChoice,
}

/// A lattice analysis of a request, its document and what the aircraft file needs.
#[derive(Debug, Clone, PartialEq)]
pub struct DerivativesOutcome {
    /// The analysis and the geometry as analysed.
    pub run: LatticeRun,
    /// The document.
    pub document: DerivativesReport,
    /// The mass file, if one was given.
    pub mass_file: Option<avl::MassDistribution>,
    /// Metres per geometry length unit.
    pub length_unit_m: f64,
    /// The coarse lattice levels of the discretisation error (`None`: estimate off, or a
    /// lattice with nothing to coarsen).
    pub levels: Option<CoarseLevels>,
}

impl DerivativesRequest {
    /// The files the command reads.
    pub fn files(&self) -> Vec<PathBuf> {
        let mut files = vec![PathBuf::from(&self.geometry)];
        files.extend(self.mass.clone());
        files.extend(self.run.clone());
        files
    }

    fn check_run_case_options(&self) -> Result<()> {
        if self.run.is_none() {
            if self.case.is_some() {
                return Err(Error::Request("--case needs --run FILE.run".into()));
            }
            return Ok(());
        }
        let conflicting = [
            ("--alpha", self.alpha != 0.0),
            ("--beta", self.beta != 0.0),
            ("--mach", self.mach.is_some()),
            ("--mass", self.mass.is_some()),
        ];
        match conflicting.iter().find(|(_, given)| *given) {
            Some((flag, _)) => Err(Error::Request(format!(
                "--run takes the run case's own condition: {flag} cannot be given with it"
            ))),
            None => Ok(()),
        }
    }
}

/// Runs `dynstab derivatives`.
pub fn run(request: &DerivativesRequest) -> Result<DerivativesOutcome> {
    request.check_run_case_options()?;
    let limits = request.limits.limits()?;
    let geometry = crate::io::load_geometry(&request.geometry)?;
    let mass_file = match &request.mass {
        Some(p) => Some(avl::read_mass(p)?),
        None => None,
    };
    let length_unit_m = match (&mass_file, request.length_unit) {
        (Some(_), Some(_)) => {
            return Err(Error::Request(
                "give either --mass FILE.mass (its Lunit) or --length-unit, not both".into(),
            ));
        }
        (Some(m), None) => m.length_unit,
        (None, Some(u)) => require_positive("--length-unit", u)?,
        (None, None) => 1.0,
    };
    let solver = Options {
        threads: request.threads,
        memory_limit: Some(limits.max_memory_bytes),
        cpu_limit_s: Some(limits.max_cpu_seconds),
        vortex_core: request.vortex_core.core_for(&geometry),
        ..Default::default()
    };
    let estimate = request.error_estimate == ErrorEstimateChoice::On;
    let (run, error) = match &request.run {
        Some(path) => {
            let cases = avl::read_run(path)?;
            let case = avl::select_case(&cases, request.case)?;
            // Files are read above, on this thread (whose scope records them, `files`); the
            // lattice runs on the request's threads.
            super::on_threads(request.threads, || {
                let run = run_lattice_case(geometry, case, solver)?;
                let error = estimate
                    .then(|| estimate_error(&run, &solver))
                    .transpose()?;
                Ok::<_, Error>((run, error))
            })?
        }
        None => {
            let options = LatticeOptions {
                alpha_rad: require_finite("--alpha", request.alpha)?.to_radians(),
                beta_rad: require_finite("--beta", request.beta)?.to_radians(),
                mach: request.mach,
                threads: request.threads,
                memory_limit: solver.memory_limit,
                cpu_limit_s: solver.cpu_limit_s,
                cg_m: mass_file.as_ref().map(|m| m.cg),
                length_unit_m,
                vortex_core: solver.vortex_core,
            };
            super::on_threads(request.threads, || {
                let run = run_lattice(geometry, &options)?;
                let error = estimate
                    .then(|| estimate_error(&run, &solver))
                    .transpose()?;
                Ok::<_, Error>((run, error))
            })?
        }
    };
    let mut document = lattice_report(&run)?;
    if let Some(levels) = &error {
        document.error_estimate = Some(error_estimate_report(&run, levels.as_ref())?);
        let seconds = levels.as_ref().map_or(0.0, |l| l.seconds);
        let total = run.seconds + seconds;
        document.timing_s.error_estimate = Some(EstimateTiming {
            seconds,
            share_of_run: if total > 0.0 { seconds / total } else { 0.0 },
        });
        crate::validity::require_finite(
            &format!("discretisation error of {}", run.geometry.name),
            &document.error_estimate,
        )?;
    }
    Ok(DerivativesOutcome {
        run,
        document,
        mass_file,
        length_unit_m,
        levels: error.flatten(),
    })
}

impl DerivativesOutcome {
    /// The spanwise loading as CSV (each strip's near-field loads), refused if any value is
    /// not finite.
    pub fn span_loading_csv(&self) -> Result<String> {
        crate::validity::require_finite(
            &format!("spanwise loading of {}", self.run.geometry.name),
            &self.run.analysis.span_loading,
        )?;
        Ok(crate::io::csv_out::span_loading_csv(
            &self.run.analysis.span_loading,
        ))
    }

    /// The spanwise loading figure (`--plot`): per surface c·cn/c_ref with the elliptic
    /// loading of the same lift and span, and the strip cl ([`crate::report::span_loading`]);
    /// refused if any value is not finite.
    pub fn loading_figure(&self) -> Result<crate::report::figure::Figure> {
        crate::validity::require_finite(
            &format!("spanwise loading of {}", self.run.geometry.name),
            &self.run.analysis.span_loading,
        )?;
        Ok(crate::report::span_loading::figure(
            &self.run.geometry.name,
            &self.run.analysis.span_loading,
        ))
    }

    /// The aircraft TOML file (`--write-aero`) of this analysis ([`Self::aircraft`]).
    pub fn aircraft_toml(&self, request: &DerivativesRequest) -> Result<String> {
        let aircraft = self.aircraft(request)?;
        lattice_aircraft_toml(&aircraft, &self.run.analysis, &request.geometry)
    }

    /// The aircraft of `--write-aero`: the body-axis derivatives as its `[aero]` table, their
    /// discretisation errors as its uncertainty (standard error := |error estimate|; none with
    /// the estimate off), the mass from the mass file or the request's mass options, the
    /// request's speed and altitude as its condition.
    pub fn aircraft(&self, request: &DerivativesRequest) -> Result<crate::aircraft::Aircraft> {
        let mass = self.mass_properties(request)?;
        let Some(speed) = request.speed else {
            return Err(Error::Request(
                "--write-aero needs the reference speed --speed (m/s)".into(),
            ));
        };
        let condition = FlightCondition {
            speed,
            altitude: request.altitude,
            density: None,
        };
        let mut aircraft = aircraft_from_lattice(
            &self.run.geometry.name,
            &self.run.analysis,
            mass,
            self.length_unit_m,
            condition,
        )
        .context_with(|| match &request.mass {
            Some(p) => format!(
                "{}: the mass properties it sums to about the CG are not a rigid body's",
                p.display()
            ),
            None => "the mass options (--mass-kg, --ixx, --iyy, --izz, --ixz)".into(),
        })?;
        if let Some(levels) = &self.levels {
            // The discretisation error of each derivative written, as its standard error.
            aircraft.uncertainty =
                crate::aircraft::lattice_aircraft_uncertainty(&self.run.analysis, levels)?;
        }
        if let Some(g) = self.mass_file.as_ref().and_then(|m| m.gravity) {
            // The mass file's g (AVL's eigenmode analysis uses it) travels with the aircraft.
            aircraft.gravity = require_positive("the mass file's gravity g", g)?;
        }
        Ok(aircraft)
    }

    /// The mass for the aircraft file: from the mass file or from the options, never both.
    fn mass_properties(&self, r: &DerivativesRequest) -> Result<MassProperties> {
        let options = &r.mass_options;
        match (self.mass_file.as_ref(), options.complete()) {
            (Some(m), _) if options.is_empty() => Ok(m.properties),
            (Some(_), _) => Err(Error::Request(
                "give the mass either with --mass FILE.mass or with --mass-kg/--ixx/--iyy/--izz, not both".into(),
            )),
            (None, Some(p)) => Ok(p),
            (None, None) => Err(Error::Request(
                "--write-aero needs the mass: --mass FILE.mass, or all of --mass-kg --ixx --iyy --izz".into(),
            )),
        }
    }
}

impl CommandOutput for DerivativesOutcome {
    fn json(&self) -> Result<serde_json::Value> {
        super::json_value(&self.document)
    }

    /// The tables `dynstab derivatives` prints, of the run case when the request solved one
    /// (`--run`, which adds the case, its solution and the moment reference point): totals,
    /// neutral point, the stability- and body-axis derivative tables, the stage timings and
    /// the analysis's remarks (`note:` lines of the table, on standard output).
    fn text(&self) -> String {
        derivatives_text(
            &self.run.geometry,
            &self.run.analysis,
            self.document.run_case.as_ref(),
            self.document.error_estimate.as_ref(),
            &self.document.timing_s,
        )
    }

    fn warnings(&self) -> Vec<String> {
        self.document.warnings.as_slice().to_vec()
    }
}

/// The text of a lattice analysis `a` of `geometry`, with the run case `case` it solved and
/// the discretisation error `error` (± next to every derivative above its table's floor).
fn derivatives_text(
    geometry: &Geometry,
    a: &Analysis,
    case: Option<&RunCaseReport>,
    error: Option<&ErrorEstimateReport>,
    timing: &DerivativesTiming,
) -> String {
    // Writing to a String cannot fail: the `fmt::Result`s below are always Ok.
    let mut o = String::new();
    let c = &a.condition;
    let _ = writeln!(
        o,
        "{} — vortex lattice, {} vortices, vortex core: {}",
        geometry.name,
        a.n_vortices,
        a.vortex_core.describe()
    );
    if let Some(rc) = case {
        let _ = writeln!(
            o,
            "run case {} ({}) of {}: {}",
            rc.number,
            rc.name,
            rc.file,
            rc.constraints.join("; ")
        );
        let _ = writeln!(
            o,
            "solved in {} Newton iterations: pb/2V = {:.6}, qc/2V = {:.6}, rb/2V = {:.6} (stability axes); deflections (deg, the file's sign): {}",
            rc.newton_iterations,
            rc.rates[0],
            rc.rates[1],
            rc.rates[2],
            if rc.deflections_deg.is_empty() {
                "none".to_string()
            } else {
                rc.deflections_deg
                    .iter()
                    .map(|(n, d)| format!("{n} = {d:.5}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        );
        let [x, y, z] = rc.reference_point;
        let _ = writeln!(
            o,
            "moment reference point ({x:.5}, {y:.5}, {z:.5}) (body axes, geometry units)"
        );
    }
    let _ = writeln!(
        o,
        "alpha = {:.3} deg, beta = {:.3} deg, Mach = {:.3}; body axes x forward, y right, z down; per radian; p̂ = pb/2V, q̂ = qc/2V, r̂ = rb/2V",
        c.alpha.to_degrees(),
        c.beta.to_degrees(),
        c.mach
    );
    let t = &a.totals;
    let _ = writeln!(
        o,
        "CL = {:.5}  CDi = {:.6}  CY = {:.5}  Cl = {:.5}  Cm = {:.5}  Cn = {:.5}",
        t.CL, t.CDi, t.CY, t.Cl, t.Cm, t.Cn
    );
    if let Some(cdv) = t.CDv {
        let _ = writeln!(
            o,
            "CDv = {cdv:.6} (profile drag of the sections' CDCL polars; CD derivatives include it), CDp = {:.6} (header, separate)",
            a.cd_profile
        );
    }
    let _ = writeln!(
        o,
        "neutral point x = {:.5} (body axes, geometry units), static margin = {:.4} c, span efficiency e = {:.4}",
        a.neutral_point_x, a.static_margin, a.span_efficiency
    );
    if let Some(e) = error {
        let _ = writeln!(o, "{}", totals_error_line(e));
    }
    for (title, table, errors) in [
        (
            "stability axes",
            &a.stability_axes,
            error.map(|e| &e.stability_axes),
        ),
        ("body axes", &a.body_axes, error.map(|e| &e.body_axes)),
    ] {
        let _ = writeln!(o, "\n{title}:");
        let vars = table.variables();
        let width = if errors.is_some() { 22 } else { 12 };
        let _ = write!(o, "{:>6}", "");
        for v in &vars {
            let _ = write!(o, "{:>width$}", v.name());
        }
        let _ = writeln!(o);
        for coef in vlm::Coefficient::ALL {
            let _ = write!(o, "{:>6}", coef.name());
            for v in &vars {
                // Every variable of `variables()` has a value for every coefficient.
                if let Some(value) = table.derivative(coef, v) {
                    let name = format!("{}_{}", coef.name(), v.name());
                    let cell = match errors.and_then(|m| m.get(&name)) {
                        Some(e) if e.relative.is_some() => {
                            format!("{value:.5} ± {}", two_digits(e.magnitude()))
                        }
                        _ => format!("{value:.5}"),
                    };
                    let _ = write!(o, "{cell:>width$}");
                }
            }
            let _ = writeln!(o);
        }
    }
    if let Some(e) = error {
        let _ = writeln!(
            o,
            "\ndiscretisation error (±, per radian): {}",
            error_summary(e)
        );
    }
    let tm = &timing.stages;
    let estimate_time = match timing.error_estimate {
        Some(t) => format!(
            "; error estimate {:.3} s ({:.0} % of the run)",
            t.seconds,
            100.0 * t.share_of_run
        ),
        None => String::new(),
    };
    let _ = writeln!(
        o,
        "\ntime: influence {:.3} s, LU {:.3} s, solves {:.3} s, forces {:.3} s{estimate_time}",
        tm.influence, tm.lu, tm.solves, tm.forces
    );
    for n in a.notes.iter().chain(error.iter().flat_map(|e| &e.notes)) {
        let _ = writeln!(o, "note: {n}");
    }
    o
}

/// The totals' errors on one line (`CL ± 0.0012  CDi ± …`), those above the floor.
fn totals_error_line(e: &ErrorEstimateReport) -> String {
    let parts: Vec<String> = ["CL", "CDi", "CDv", "CY", "Cl", "Cm", "Cn"]
        .iter()
        .filter_map(|n| {
            let x = e.totals.get(*n)?;
            x.relative?;
            Some(format!("{n} ± {}", two_digits(x.magnitude())))
        })
        .collect();
    if parts.is_empty() {
        "discretisation error of the totals: none above round-off".into()
    } else {
        format!("discretisation error of the totals: {}", parts.join("  "))
    }
}

/// What the ± are: the levels, the method, the cost.
fn error_summary(e: &ErrorEstimateReport) -> String {
    let counts: Vec<String> = e.vortices.iter().map(|n| n.to_string()).collect();
    format!(
        "{}; levels of {} vortices; values ~0 by symmetry (below 10⁻⁴ of their table's largest) have none",
        e.method,
        counts.join(", "),
    )
}

/// Analyses `geometry` by the vortex lattice at `options` (moments about the given CG).
pub fn run_lattice(mut geometry: Geometry, options: &LatticeOptions) -> Result<LatticeRun> {
    if let Some(cg) = options.cg_m {
        let unit = require_positive(
            "length unit (metres per geometry unit)",
            options.length_unit_m,
        )?;
        geometry.reference.point = cg.map(|x| x / unit);
        geometry
            .notes
            .push("moment reference point = CG from the mass file".into());
    }
    if let Some(m) = options.mach {
        geometry.mach = m;
    }
    let condition = Condition {
        alpha: require_finite("angle of attack", options.alpha_rad)?,
        beta: require_finite("sideslip", options.beta_rad)?,
        mach: geometry.mach,
    };
    let warnings = lattice_validity(&geometry, &condition)?;
    let solver = Options {
        threads: options.threads,
        memory_limit: options.memory_limit,
        cpu_limit_s: options.cpu_limit_s,
        vortex_core: options.vortex_core,
        ..Options::default()
    };
    let t0 = std::time::Instant::now();
    let analysis = vlm::analyse(&geometry, &condition, &solver)?;
    Ok(LatticeRun {
        geometry,
        analysis,
        warnings,
        run_case: None,
        state: LevelState::Condition(condition),
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// Solves an AVL run case on `geometry` as AVL's OPER does (constraints by Newton's method,
/// [`vlm::constraints::solve_case`]): the case's Mach number, its CG as the moment reference
/// point and its CDo as the profile drag, when it lists them. `solver` carries the threads and
/// the caps (as in [`LatticeOptions`]).
pub fn run_lattice_case(
    mut geometry: Geometry,
    case: &avl::AvlRunCase,
    solver: Options,
) -> Result<LatticeRun> {
    if let Some(m) = case.mach() {
        geometry.mach = m;
    }
    if let Some(cd) = case.cd_profile() {
        geometry.cd_profile = cd;
    }
    if let Some(p) = case.reference_point() {
        geometry.reference.point = p;
        geometry.notes.push(
            "moment reference point = the run case's CG (X_cg, Y_cg, Z_cg), as AVL's OPER uses it"
                .into(),
        );
    }
    vlm::check_resources(&geometry, &solver)?;
    let t0 = std::time::Instant::now();
    let controls = crate::geometry::Lattice::build(&geometry)?.controls;
    let spec = case.run_case(&controls, geometry.mach)?;
    let solved = vlm::constraints::solve_case(&geometry, &spec, &solver).map_err(|e| {
        Error::InvalidInput(format!(
            "{}, run case {} ({}): {e}",
            case.file, case.number, case.name
        ))
    })?;
    let seconds = t0.elapsed().as_secs_f64();
    let warnings = lattice_validity(&geometry, &solved.analysis.condition)?;
    let state = LevelState::Case(fixed_case(&solved, geometry.mach));
    let report = RunCaseReport {
        file: case.file.clone(),
        number: case.number,
        name: case.name.clone(),
        constraints: case.constraints.iter().map(constraint_text).collect(),
        alpha_deg: solved.alpha.to_degrees(),
        beta_deg: solved.beta.to_degrees(),
        rates: solved.rates,
        deflections_deg: solved
            .deflections
            .iter()
            .map(|(n, d)| (n.clone(), d.to_degrees()))
            .collect(),
        reference_point: geometry.reference.point,
        newton_iterations: solved.iterations,
    };
    Ok(LatticeRun {
        geometry,
        analysis: solved.analysis,
        warnings,
        run_case: Some(report),
        state,
        seconds,
    })
}

fn constraint_text(c: &crate::io::avl::run::RunConstraint) -> String {
    use crate::io::avl::run::{RunTarget, RunVariable};
    let var = match &c.variable {
        RunVariable::Alpha => "alpha",
        RunVariable::Beta => "beta",
        RunVariable::RollRate => "pb/2V",
        RunVariable::PitchRate => "qc/2V",
        RunVariable::YawRate => "rb/2V",
        RunVariable::Control(n) => n.as_str(),
    };
    match c.target {
        RunTarget::Value(v) => format!("{var} -> {var} = {v}"),
        RunTarget::Coefficient(k, v) => format!("{var} -> {} = {v}", k.name()),
    }
}

/// How far from the origin, in reference spans (or chords, if larger), a section may lie.
pub const SECTION_REACH_SPANS: f64 = 100.0;

/// The lattice's range (docs/validity.md): Mach by Prandtl–Glauert ([`prandtl_glauert`]), and
/// small angles — α, β and every section's incidence + α warn beyond [`SMALL_ANGLE_DEG`] and
/// are refused from [`REFUSED_ANGLE_DEG`] (a flat wake and linear lift mean nothing there).
pub fn lattice_validity(geometry: &Geometry, condition: &Condition) -> Result<Warnings> {
    let mut w = Warnings::new();
    if let Some(text) = prandtl_glauert("vortex lattice", condition.mach)? {
        w.push(text);
    }
    // A section far outside the aircraft (a typo such as 1e15) spoils the lattice's geometric
    // tolerance everywhere, and the solver would then blame an innocent panel: name it here.
    let reach = SECTION_REACH_SPANS * geometry.reference.span.max(geometry.reference.chord);
    for s in &geometry.surfaces {
        for (i, sec) in s.sections.iter().enumerate() {
            let far = sec
                .leading_edge
                .iter()
                .chain([&sec.chord])
                .any(|v| !v.is_finite() || v.abs() > reach);
            if far {
                let [x, y, z] = sec.leading_edge;
                return Err(Error::InvalidInput(format!(
                    "surface '{}' section {}: leading edge ({x:e}, {y:e}, {z:e}), chord {:e} lie \
                     beyond {SECTION_REACH_SPANS} reference spans ({reach:e}) of the origin: a \
                     typo in its coordinates?",
                    s.name,
                    i + 1,
                    sec.chord
                )));
            }
        }
    }
    let mut angles = vec![
        ("the angle of attack".to_string(), condition.alpha),
        ("the sideslip".to_string(), condition.beta),
    ];
    for s in &geometry.surfaces {
        for (i, sec) in s.sections.iter().enumerate() {
            angles.push((
                format!(
                    "surface '{}' section {} (incidence {:.2}°) at the angle of attack",
                    s.name,
                    i + 1,
                    sec.incidence.to_degrees()
                ),
                sec.incidence + condition.alpha,
            ));
        }
    }
    for (what, angle) in angles {
        let deg = angle.to_degrees().abs();
        if deg >= REFUSED_ANGLE_DEG {
            return Err(Error::InvalidInput(format!(
                "vortex lattice: {what} makes {deg:.2}°, beyond the small angles the lattice \
                 holds for (refused from {REFUSED_ANGLE_DEG}°: flat wake, linear lift)"
            )));
        }
        if deg > SMALL_ANGLE_DEG {
            w.push(format!(
                "vortex lattice: {what} makes {deg:.2}°, beyond its small-angle range \
                 (±{SMALL_ANGLE_DEG}°): no stall or wake roll-up is modelled"
            ));
        }
    }
    Ok(w)
}

/// The derivatives document of a lattice run, with its warnings; a non-finite number in it is
/// an error naming the field.
pub fn lattice_report(run: &LatticeRun) -> Result<DerivativesReport> {
    let mut report = derivatives_report(&run.geometry.name, &run.analysis);
    report.warnings = run.warnings.clone();
    report.run_case = run.run_case.clone();
    crate::validity::require_finite(&format!("vortex lattice of {}", run.geometry.name), &report)?;
    Ok(report)
}

/// The derivatives document of a lattice analysis of the geometry named `geometry`.
pub fn derivatives_report(geometry: &str, a: &Analysis) -> DerivativesReport {
    DerivativesReport {
        geometry: geometry.to_string(),
        condition: LatticeCondition {
            alpha_deg: a.condition.alpha.to_degrees(),
            beta_deg: a.condition.beta.to_degrees(),
            mach: a.condition.mach,
        },
        units: "coefficients nondimensional; derivatives per radian; rates p̂ = pb/2V, q̂ = qc/2V, r̂ = rb/2V; neutral_point_x and run_case.reference_point in geometry length units, body axes (x forward)",
        vortices: a.n_vortices,
        vortex_core: a.vortex_core.describe(),
        totals: a.totals,
        stability_axes: vlm::table_map(&a.stability_axes),
        body_axes: vlm::table_map(&a.body_axes),
        neutral_point_x: a.neutral_point_x,
        static_margin: a.static_margin,
        span_efficiency: a.span_efficiency,
        timing_s: DerivativesTiming {
            stages: a.timing,
            error_estimate: None,
        },
        notes: a.notes.clone(),
        warnings: Warnings::new(),
        run_case: None,
        error_estimate: None,
    }
}

/// Solves the state of `run` on its geometry coarsened once and twice
/// ([`coarse_levels`]); `None` inside when the lattice cannot be coarsened.
pub fn estimate_error(run: &LatticeRun, solver: &Options) -> Result<Option<CoarseLevels>> {
    coarse_levels(&run.geometry, run.analysis.n_vortices, &run.state, solver)
}

/// The document's discretisation-error section of `run` from its coarse `levels` (`None`: a
/// lattice that cannot be coarsened, which the section says).
pub fn error_estimate_report(
    run: &LatticeRun,
    levels: Option<&CoarseLevels>,
) -> Result<ErrorEstimateReport> {
    let Some(levels) = levels else {
        return Ok(ErrorEstimateReport {
            method: "none: every chordwise and spanwise count is 1, the lattice cannot be coarsened".into(),
            vortices: vec![run.analysis.n_vortices],
            refinement_ratios: Vec::new(),
            stability_axes: BTreeMap::new(),
            body_axes: BTreeMap::new(),
            totals: BTreeMap::new(),
            predicted_share_of_run: 0.0,
            notes: vec!["no discretisation error estimate: the lattice has one panel per surface and direction, nothing to coarsen".into()],
        });
    };
    let e = levels.estimates(&run.analysis)?;
    let vortices = levels.levels.vortices().to_vec();
    let method = if vortices.len() == 3 {
        "Richardson extrapolation from 3 lattice levels (chordwise and spanwise counts halved, then halved again), observed order (docs/vlm.md, Discretisation error)".to_string()
    } else {
        format!(
            "Richardson extrapolation from 2 lattice levels (the coarse one cannot be halved again), assumed order {} (docs/vlm.md, Discretisation error)",
            crate::aero::discretisation::ASSUMED_ORDER
        )
    };
    let share = predicted_share(&vortices);
    let mut notes = large_error_notes(&run.analysis, &e.stability_axes, &e.body_axes);
    if share > NOTE_SHARE_OF_RUN {
        notes.push(format!(
            "the discretisation error estimate costs about {:.0} % of the run for this lattice (over {:.0} %; coarse levels of {:?} vortices): --error-estimate off skips it",
            100.0 * share,
            100.0 * NOTE_SHARE_OF_RUN,
            &vortices[1..]
        ));
    }
    Ok(ErrorEstimateReport {
        method,
        refinement_ratios: levels.levels.ratios(),
        vortices,
        stability_axes: e.stability_axes,
        body_axes: e.body_axes,
        totals: e.totals,
        predicted_share_of_run: share,
        notes,
    })
}

/// The coarse levels' predicted share of the run: each level's solve time by the solver's
/// model ([`vlm::solve::cpu_estimate`] of n²/2 influence coefficients, the symmetric halves).
fn predicted_share(vortices: &[usize]) -> f64 {
    let cost = |n: &usize| vlm::solve::cpu_estimate((*n as u128).pow(2) / 2);
    let all: f64 = vortices.iter().map(cost).sum();
    let coarse: f64 = vortices.iter().skip(1).map(cost).sum();
    if all > 0.0 { coarse / all } else { 0.0 }
}

/// A note per derivative whose relative error exceeds [`NOTE_RELATIVE_ERROR`] (derivatives
/// below their table's floor have no relative error: zero by symmetry), one per name for
/// both tables.
fn large_error_notes(
    a: &Analysis,
    stability: &BTreeMap<String, ErrorEstimate>,
    body: &BTreeMap<String, ErrorEstimate>,
) -> Vec<String> {
    let mut large: BTreeMap<&str, Vec<(&str, f64, &ErrorEstimate)>> = BTreeMap::new();
    for (axes, table, estimates) in [
        ("stability", &a.stability_axes, stability),
        ("body", &a.body_axes, body),
    ] {
        for (name, e) in estimates {
            if e.relative.is_some_and(|r| r.abs() > NOTE_RELATIVE_ERROR) {
                let value = table.get(name).unwrap_or(f64::NAN);
                large.entry(name).or_default().push((axes, value, e));
            }
        }
    }
    large
        .into_iter()
        .map(|(name, hits)| {
            let axes: Vec<&str> = hits.iter().map(|h| h.0).collect();
            let (_, value, e) = hits[0];
            format!(
                "{name} ({} axes): discretisation error {} of {value:.5} ({:.1} %): refine the lattice (Nchord, Nspan) for this derivative",
                axes.join(" and "),
                signed_error(e),
                100.0 * e.relative.unwrap_or(0.0).abs()
            )
        })
        .collect()
}

/// `± e` (magnitude) or `+e`/`−e` for a signed estimate, two significant digits.
fn signed_error(e: &ErrorEstimate) -> String {
    if e.method.is_signed() {
        let sign = if e.error < 0.0 { "−" } else { "+" };
        format!("{sign}{}", two_digits(e.error.abs()))
    } else {
        format!("±{}", two_digits(e.error.abs()))
    }
}

/// A non-negative number to two significant digits (exponent form outside 10⁻⁴..10⁵).
fn two_digits(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let d = x.log10().floor();
    if !(-4.0..5.0).contains(&d) {
        return format!("{x:.1e}");
    }
    let decimals = (1.0 - d).max(0.0) as usize;
    format!("{x:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn options(alpha_deg: f64) -> LatticeOptions {
        LatticeOptions {
            alpha_rad: alpha_deg.to_radians(),
            beta_rad: 0.0,
            mach: None,
            threads: 1,
            memory_limit: None,
            cpu_limit_s: None,
            cg_m: None,
            length_unit_m: 1.0,
            vortex_core: vlm::VortexCore::Off,
        }
    }

    #[test]
    fn the_static_margin_is_minus_cm_alpha_over_cl_alpha_and_the_neutral_point_agrees() {
        let run = run_lattice(Geometry::load("uav").unwrap(), &options(2.0)).unwrap();
        let r = derivatives_report(&run.geometry.name, &run.analysis);
        let (cla, cma) = (r.body_axes["CL_alpha"], r.body_axes["Cm_alpha"]);
        assert!((r.static_margin + cma / cla).abs() < 1e-12);
        // x_np = x_ref + SM·c (x forward: the neutral point lies aft, at smaller x).
        let g = &run.geometry.reference;
        let x_np = g.point[0] - r.static_margin * g.chord;
        assert!(
            (x_np - r.neutral_point_x).abs() < 1e-9 * g.chord,
            "{x_np} vs {}",
            r.neutral_point_x
        );
        assert!((r.condition.alpha_deg - 2.0).abs() < 1e-12);
    }

    #[test]
    fn moving_the_moment_reference_aft_by_dx_changes_cm_alpha_by_cl_alpha_dx_over_c() {
        let base = run_lattice(Geometry::load("uav").unwrap(), &options(0.0)).unwrap();
        let g = &base.geometry.reference;
        let dx = 0.05 * g.chord;
        let moved = LatticeOptions {
            cg_m: Some([g.point[0] - dx, g.point[1], g.point[2]]),
            ..options(0.0)
        };
        let shifted = run_lattice(Geometry::load("uav").unwrap(), &moved).unwrap();
        let (a, b) = (&base.analysis.body_axes, &shifted.analysis.body_axes);
        let cla = a.get("CL_alpha").unwrap();
        let expected = a.get("Cm_alpha").unwrap() + cla * dx / g.chord;
        let got = b.get("Cm_alpha").unwrap();
        // Exact but for the body-axis normal force's drag share, CD·Δx/c (CDi ≪ CL_alpha).
        let shift = cla * dx / g.chord;
        assert!(
            (got - expected).abs() < 2e-3 * shift.abs(),
            "{got} vs {expected}"
        );
        // The neutral point does not move (to the same order).
        let np_move = base.analysis.neutral_point_x - shifted.analysis.neutral_point_x;
        assert!(np_move.abs() < 1e-3 * g.chord, "{np_move}");
        assert!(
            shifted
                .analysis
                .notes
                .iter()
                .any(|n| n.contains("CG from the mass file"))
        );
    }

    #[test]
    fn the_tables_print_the_documents_totals_and_derivatives() {
        let request: DerivativesRequest = crate::commands::parse_request(
            r#"{"geometry": "uav", "alpha": 2, "threads": 1, "vortex_core": "off", "error_estimate": "off"}"#,
        )
        .unwrap();
        let outcome = run(&request).unwrap();
        let (text, json) = (outcome.text(), outcome.json().unwrap());
        let first = text.lines().next().unwrap();
        assert!(
            first.contains(&format!("vortex lattice, {} vortices", json["vortices"])),
            "{first}"
        );
        assert!(
            first.ends_with(json["vortex_core"].as_str().unwrap()),
            "{first}"
        );
        let cl = json["totals"]["CL"].as_f64().unwrap();
        assert!(text.contains(&format!("CL = {cl:.5}  CDi = ")), "{text}");
        assert!(text.contains("alpha = 2.000 deg"), "{text}");
        assert!(text.contains("\nstability axes:\n") && text.contains("\nbody axes:\n"));
        // The body-axis table's CL row holds CL_alpha to five decimals.
        let body = text.split("\nbody axes:\n").nth(1).unwrap();
        let header: Vec<&str> = body.lines().next().unwrap().split_whitespace().collect();
        let column = header.iter().position(|v| *v == "alpha").unwrap();
        let row: Vec<&str> = body
            .lines()
            .find(|l| l.split_whitespace().next() == Some("CL"))
            .unwrap()
            .split_whitespace()
            .collect();
        let cla = json["body_axes"]["CL_alpha"].as_f64().unwrap();
        assert_eq!(row[column + 1], format!("{cla:.5}"), "{body}");
        assert!(json.get("run_case").is_none() && !text.contains("run case"));
        assert!(outcome.notes().is_empty());
        assert!(json.get("error_estimate").is_none() && !text.contains(" ± "));
    }

    #[test]
    fn the_estimate_prints_beside_each_derivative_and_writes_the_aircrafts_uncertainty() {
        let request: DerivativesRequest = crate::commands::parse_request(
            r#"{"geometry": "uav", "alpha": 2, "threads": 1, "vortex_core": "off",
                "speed": 18, "mass_kg": 3, "ixx": 0.3, "iyy": 0.25, "izz": 0.5}"#,
        )
        .unwrap();
        let outcome = run(&request).unwrap();
        let (text, json) = (outcome.text(), outcome.json().unwrap());
        let e = &json["error_estimate"];
        let levels: Vec<u64> = e["vortices"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_u64().unwrap())
            .collect();
        assert_eq!(levels[0], json["vortices"].as_u64().unwrap());
        assert!(levels.len() == 3 && levels[2] < levels[1] && levels[1] < levels[0]);
        let share = json["timing_s"]["error_estimate"]["share_of_run"]
            .as_f64()
            .unwrap();
        assert!(share > 0.0 && share < 1.0, "{share}");
        // The predicted share lies between the limits of a cost ∝ n³ (all LU) and ∝ n² (all
        // influence coefficients) of the levels' sizes.
        let predicted = e["predicted_share_of_run"].as_f64().unwrap();
        let share_of = |k: i32| {
            let c: Vec<f64> = levels.iter().map(|&n| (n as f64).powi(k)).collect();
            c[1..].iter().sum::<f64>() / c.iter().sum::<f64>()
        };
        assert!(
            predicted > share_of(3) && predicted < share_of(2),
            "{predicted}"
        );
        // The Cm row of the body table: Cm_q printed with its ± (two significant digits).
        let cmq = json["body_axes"]["Cm_q"].as_f64().unwrap();
        let sigma = e["body_axes"]["Cm_q"]["error"].as_f64().unwrap().abs();
        let cell = format!("{cmq:.5} ± {}", two_digits(sigma));
        assert!(text.contains(&cell), "{cell} in {text}");
        // Cl_alpha is zero by symmetry: no relative error, no ±.
        assert!(e["body_axes"]["Cl_alpha"]["relative"].is_null());
        // --write-aero's aircraft: σ = |estimate| of each derivative it writes.
        let aircraft = outcome.aircraft(&request).unwrap();
        let u = &aircraft.uncertainty;
        assert_eq!(u.sigma("Cm_q"), sigma);
        let cla = e["body_axes"]["CL_alpha"]["error"].as_f64().unwrap().abs();
        assert_eq!(u.sigma("CL_alpha"), cla);
        assert_eq!(
            u.source.as_deref(),
            Some(crate::aircraft::LATTICE_UNCERTAINTY_SOURCE)
        );
        assert_eq!(u.sigma("Cl_alpha"), 0.0);
        assert!(
            outcome
                .aircraft_toml(&request)
                .unwrap()
                .contains("bias estimate")
        );
    }

    #[test]
    fn two_significant_digits() {
        assert_eq!(two_digits(0.2134), "0.21");
        assert_eq!(two_digits(12.6), "13");
        assert_eq!(two_digits(0.000123), "0.00012");
        assert_eq!(two_digits(1.26e-7), "1.3e-7");
    }
}
