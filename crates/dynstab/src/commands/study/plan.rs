//! The study plan (docs/studies.md): a base, the flags of `modes`, the sampling and the
//! parameters, read from TOML (`dynstab study PLAN.toml`) or from the same document as plain
//! data (`dynstab.study({...})`), checked once, and the numbered case list it defines.
//!
//! Case numbering: the parameters given `values` or `range` form a full grid (the first such
//! parameter varying slowest); with `lhs` or `monte-carlo` every grid point is crossed with the
//! same `samples` draws of the parameters given a `distribution` (common random numbers, so
//! grid points are compared on equal draws). Case `g · samples + s` is grid point `g` with
//! draw `s`, counted from 0; a grid study's case `g` is grid point `g`.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use super::sampling::{self, Distribution};
use super::table::ColumnKind;
use crate::aero::{BETADOT_NAMES, DERIVATIVE_NAMES};
use crate::commands::modes::ModesRequest;
use crate::error::{Error, Result};
use crate::geometry::transform::{SectionField, SurfaceField};

/// Most cases a study may have (docs/robustness.md): ten million rows of about 300 columns is
/// already tens of gigabytes of results.
pub const MAX_CASES: usize = 10_000_000;

/// Most values of one grid axis (`range = [lo, hi, n]`).
pub const MAX_AXIS_VALUES: usize = 100_000;

/// How the cases are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Every combination of the parameters' values.
    #[default]
    Grid,
    /// A Latin hypercube of `samples` points over the parameters with a distribution.
    Lhs,
    /// `samples` independent draws of the parameters with a distribution.
    MonteCarlo,
}

impl Method {
    /// The plan's spelling.
    pub fn name(self) -> &'static str {
        match self {
            Method::Grid => "grid",
            Method::Lhs => "lhs",
            Method::MonteCarlo => "monte-carlo",
        }
    }
}

/// The plan's `[sampling]` table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Sampling {
    /// grid, lhs or monte-carlo.
    pub method: Method,
    /// Draws of the sampled parameters (lhs and monte-carlo).
    pub samples: Option<usize>,
    /// Seed of the draws (sampling.rs says how a seed becomes the points).
    pub seed: u64,
}

/// How a parameter's value changes its target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Apply {
    /// The target takes the value.
    #[default]
    Set,
    /// The value is added to the base's (a Monte Carlo over a derivative's error: `add` with
    /// `normal = [0, sd]`).
    Add,
    /// The base's value is multiplied by the value.
    Scale,
}

/// One `[[parameter]]` of the plan, as written.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ParameterSpec {
    /// Column name (default: the address, e.g. `V-tail 47 deg.dihedral_deg`, `xcg`,
    /// `aero.Cn_beta`); the column is called `param.NAME`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The lifting surface a geometry field belongs to (its name in the geometry).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub surface: Option<String>,
    /// Section of `surface`, counted from 1 in the file's order, for a section field.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub section: Option<usize>,
    /// What is varied (docs/studies.md, "Parameters").
    pub field: String,
    /// Grid values.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<f64>>,
    /// Grid values `[lo, hi, n]`: n evenly spaced values from lo to hi.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range: Option<Vec<f64>>,
    /// The distribution a sampled parameter is drawn from.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub distribution: Option<Distribution>,
    /// set, add or scale (mass, inertias and derivatives only).
    pub apply: Apply,
}

/// The quantity a parameter varies.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// A whole-surface geometry transform.
    Surface {
        /// Surface name.
        surface: String,
        /// Transform.
        field: SurfaceField,
    },
    /// One field of one section (1-based).
    Section {
        /// Surface name.
        surface: String,
        /// Section number from 1.
        section: usize,
        /// Field.
        field: SectionField,
    },
    /// Mass, kg (the mass file's or the aircraft's).
    Mass,
    /// An inertia about the CG in body axes, kg·m²: `Ixx`, `Iyy`, `Izz` or `Ixz`.
    Inertia(&'static str),
    /// CG as a fraction of the reference chord (`--xcg`).
    Xcg,
    /// True airspeed, m/s (`--speed`).
    Speed,
    /// Altitude, m (`--altitude`).
    Altitude,
    /// A derivative of the aircraft's linear model (`aero.NAME`, per radian), applied after
    /// the lattice for a geometry.
    Derivative(String),
}

impl Target {
    /// The unit of the parameter's values.
    pub fn unit(&self) -> &'static str {
        match self {
            Target::Surface { field, .. } => field.unit(),
            Target::Section { field, .. } => field.unit(),
            Target::Mass => "kg",
            Target::Inertia(_) => "kg m^2",
            Target::Xcg => "fraction of c",
            Target::Speed => "m/s",
            Target::Altitude => "m",
            Target::Derivative(_) => "1/rad",
        }
    }

    /// Whether the target is a geometry's (needs a geometry base).
    pub fn is_geometry(&self) -> bool {
        matches!(self, Target::Surface { .. } | Target::Section { .. })
    }
}

/// The values a parameter takes.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// A grid axis.
    Grid(Vec<f64>),
    /// Drawn from a distribution.
    Sampled(Distribution),
}

/// A checked parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Column name (`param.` + the spec's name or address).
    pub column: String,
    /// What it varies.
    pub target: Target,
    /// Its values.
    pub values: Values,
    /// How the value changes the target.
    pub apply: Apply,
    /// As written in the plan (echoed).
    pub spec: ParameterSpec,
}

/// A checked study plan.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyPlan {
    /// Title of the study (default: the plan file's name).
    pub title: String,
    /// The `modes` request every case starts from: `aircraft` is the base (a path made
    /// absolute, or a built-in name), `mass` makes it a geometry.
    pub modes: ModesRequest,
    /// Sampling.
    pub sampling: Sampling,
    /// The parameters, in plan order (the order geometry transforms are applied in).
    pub parameters: Vec<Parameter>,
    /// Grid axes' values, in plan order of the grid parameters.
    grid_levels: Vec<Vec<f64>>,
    /// The draws in the unit hypercube, `samples` × (number of sampled parameters).
    unit_draws: Vec<Vec<f64>>,
}

/// One case: its number and each parameter's value, in plan order.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Case number from 0.
    pub number: usize,
    /// The parameters' values, in plan order.
    pub values: Vec<f64>,
}

impl StudyPlan {
    /// Reads a plan file; relative paths in it (`base`, `mass`) are relative to the plan's
    /// folder.
    pub fn read(path: &Path) -> Result<StudyPlan> {
        let text = crate::files::read_input_text(path)?;
        let source = path.display().to_string();
        let value: toml::Value = toml::from_str(&text)
            .map_err(|e| Error::InvalidInput(format!("{source}: {}", e.to_string().trim())))?;
        let document = serde_json::to_value(value)
            .map_err(|e| Error::InvalidInput(format!("{source}: {e}")))?;
        let dir = path.parent().unwrap_or_else(|| Path::new(""));
        let default_title = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        StudyPlan::from_document(document, dir, &source, &default_title)
    }

    /// A plan from its document as plain data (the TOML file's tables and keys as a JSON
    /// value); relative paths are relative to `dir`.
    pub fn from_document(
        document: Value,
        dir: &Path,
        source: &str,
        default_title: &str,
    ) -> Result<StudyPlan> {
        let err = |m: String| Error::InvalidInput(format!("{source}: {m}"));
        let Value::Object(mut map) = document else {
            return Err(err("a plan is a table of keys".into()));
        };
        let title = match map.remove("title") {
            None => default_title.to_string(),
            Some(Value::String(s)) => s,
            Some(_) => return Err(err("title: expected a string".into())),
        };
        let base = match map.remove("base") {
            Some(Value::String(s)) if !s.trim().is_empty() => s,
            Some(_) => return Err(err("base: expected a built-in name or a file path".into())),
            None => {
                return Err(err(
                    "no base: give base = a built-in aircraft or geometry, an aircraft file or a geometry file (with mass = FILE.mass)".into(),
                ));
            }
        };
        let sampling: Sampling = match map.remove("sampling") {
            None => Sampling::default(),
            Some(v) => serde_json::from_value(v).map_err(|e| err(format!("[sampling]: {e}")))?,
        };
        let specs: Vec<ParameterSpec> = match map.remove("parameter") {
            None => Vec::new(),
            Some(v) => serde_json::from_value(v).map_err(|e| err(format!("[[parameter]]: {e}")))?,
        };
        if map.contains_key("aircraft") {
            return Err(err(
                "'aircraft' is the base of a study: write base = ... instead".into(),
            ));
        }
        // Every other key is a flag of `modes`, checked by its request type (an unknown key
        // is refused by name, as for any request).
        let mut modes: ModesRequest = crate::commands::request_from_value(Value::Object(map))
            .map_err(|e| {
                err(format!(
                    "{e} (the plan's other keys are the flags of `dynstab modes`)"
                ))
            })?;
        modes.aircraft.aircraft = resolve_base(&base, modes.aircraft.mass.is_some(), dir);
        modes.aircraft.mass = modes.aircraft.mass.map(|m| absolute(&m, dir));
        let parameters = specs
            .into_iter()
            .enumerate()
            .map(|(i, spec)| {
                Parameter::new(spec, modes.aircraft.is_geometry())
                    .map_err(|e| err(format!("[[parameter]] {}: {e}", i + 1)))
            })
            .collect::<Result<Vec<_>>>()?;
        StudyPlan::checked(title, modes, sampling, parameters).map_err(|e| err(e.to_string()))
    }

    fn checked(
        title: String,
        modes: ModesRequest,
        sampling: Sampling,
        parameters: Vec<Parameter>,
    ) -> Result<StudyPlan> {
        let mut columns = std::collections::BTreeSet::new();
        for p in &parameters {
            if !columns.insert(p.column.clone()) {
                return Err(Error::InvalidInput(format!(
                    "two parameters are called '{}': give one a name = \"...\"",
                    p.column
                )));
            }
        }
        crate::commands::modes::check_request(&modes)?;
        if modes.linearization == crate::commands::modes::LinearizationChoice::Avl
            && let Some(p) = parameters
                .iter()
                .find(|p| matches!(p.target, Target::Derivative(_) | Target::Xcg))
        {
            return Err(Error::InvalidInput(format!(
                "'{}' does not reach AVL's eigenmode system (linearization = \"avl\" takes the lattice's derivatives and the mass file's CG)",
                p.spec.field
            )));
        }
        if modes.aircraft.cl.is_some() && parameters.iter().any(|p| p.target == Target::Speed) {
            return Err(Error::InvalidInput(
                "a speed parameter needs the flight given by speed, not cl".into(),
            ));
        }
        let grid_levels: Vec<Vec<f64>> = parameters
            .iter()
            .filter_map(|p| match &p.values {
                Values::Grid(v) => Some(v.clone()),
                Values::Sampled(_) => None,
            })
            .collect();
        let sampled = parameters.len() - grid_levels.len();
        let grid_size = sampling::grid_size(&grid_levels)?;
        let unit_draws = match sampling.method {
            Method::Grid => {
                if sampled > 0 {
                    return Err(Error::InvalidInput(
                        "a parameter with a distribution needs [sampling] method = \"lhs\" or \"monte-carlo\"".into(),
                    ));
                }
                if sampling.samples.is_some() {
                    return Err(Error::InvalidInput(
                        "[sampling] samples applies to lhs and monte-carlo; a grid has one case per combination".into(),
                    ));
                }
                Vec::new()
            }
            Method::Lhs | Method::MonteCarlo => {
                let Some(n) = sampling.samples.filter(|&n| n > 0) else {
                    return Err(Error::InvalidInput(format!(
                        "[sampling] method = \"{}\" needs samples = N (N ≥ 1)",
                        sampling.method.name()
                    )));
                };
                if sampled == 0 {
                    return Err(Error::InvalidInput(format!(
                        "method = \"{}\" draws the parameters given a distribution: none has one",
                        sampling.method.name()
                    )));
                }
                if n > MAX_CASES {
                    return Err(Error::InvalidInput(format!(
                        "samples = {n} is more than the {MAX_CASES} cases a study may have"
                    )));
                }
                if sampling.method == Method::Lhs {
                    sampling::latin_hypercube(n, sampled, sampling.seed)?
                } else {
                    sampling::monte_carlo(n, sampled, sampling.seed)?
                }
            }
        };
        let plan = StudyPlan {
            title,
            modes,
            sampling,
            parameters,
            grid_levels,
            unit_draws,
        };
        let n = plan.grid_size_unchecked(grid_size);
        if n.is_none_or(|n| n > MAX_CASES) {
            return Err(Error::InvalidInput(format!(
                "the plan has more than the {MAX_CASES} cases a study may have"
            )));
        }
        Ok(plan)
    }

    fn grid_size_unchecked(&self, grid_size: usize) -> Option<usize> {
        match self.sampling.method {
            Method::Grid => Some(grid_size),
            _ => grid_size.checked_mul(self.unit_draws.len()),
        }
    }

    /// Number of cases.
    pub fn case_count(&self) -> usize {
        // Invariant: `checked` refused a plan whose count overflows or passes MAX_CASES.
        let grid = sampling::grid_size(&self.grid_levels).unwrap_or(0);
        self.grid_size_unchecked(grid).unwrap_or(0)
    }

    /// Case `number` (`None` beyond the last).
    pub fn case(&self, number: usize) -> Option<Case> {
        if number >= self.case_count() {
            return None;
        }
        let (grid_index, draw) = match self.sampling.method {
            Method::Grid => (number, None),
            _ => {
                let n = self.unit_draws.len();
                (number / n, Some(&self.unit_draws[number % n]))
            }
        };
        let grid = sampling::grid_point(&self.grid_levels, grid_index).ok()?;
        let (mut g, mut s) = (grid.iter(), draw.into_iter().flatten());
        let values = self
            .parameters
            .iter()
            .map(|p| match &p.values {
                // Invariant: one grid value per grid parameter and one unit draw per sampled
                // parameter, both in plan order.
                Values::Grid(_) => g.next().copied().unwrap_or(f64::NAN),
                Values::Sampled(d) => s.next().map_or(f64::NAN, |&u| d.quantile(u)),
            })
            .collect();
        Some(Case { number, values })
    }

    /// The plan as plain data, paths absolute: what a study worker receives, and the
    /// `plan` of the echo; [`StudyPlan::from_document`] of it gives this plan again.
    pub fn document(&self) -> Result<Value> {
        let mut map = match crate::commands::json_value(&self.modes)? {
            Value::Object(m) => m,
            _ => Map::new(),
        };
        let base = map.remove("aircraft").unwrap_or(Value::Null);
        let mut out = Map::new();
        out.insert("title".into(), Value::String(self.title.clone()));
        out.insert("base".into(), base);
        // The flags at their defaults are left out, so the echo reads like the plan.
        let defaults = match crate::commands::json_value(&ModesRequest::default())? {
            Value::Object(m) => m,
            _ => Map::new(),
        };
        for (k, v) in map {
            if defaults.get(&k) != Some(&v) {
                out.insert(k, v);
            }
        }
        out.insert(
            "sampling".into(),
            crate::commands::json_value(&self.sampling)?,
        );
        let specs: Vec<&ParameterSpec> = self.parameters.iter().map(|p| &p.spec).collect();
        out.insert("parameter".into(), crate::commands::json_value(&specs)?);
        Ok(Value::Object(out))
    }

    /// The parameter columns' names, in plan order.
    pub fn parameter_columns(&self) -> Vec<String> {
        self.parameters.iter().map(|p| p.column.clone()).collect()
    }

    /// The columns every case's row has, with their kinds and units
    /// ([`super::row::columns`]).
    pub fn schema(&self) -> Vec<(String, ColumnKind, String)> {
        super::row::columns(self)
    }
}

impl Parameter {
    fn new(spec: ParameterSpec, geometry_base: bool) -> Result<Parameter> {
        let target = target_of(&spec)?;
        if target.is_geometry() && !geometry_base {
            return Err(Error::InvalidInput(format!(
                "'{}' is a geometry field: the base must be a geometry (give mass = FILE.mass)",
                spec.field
            )));
        }
        let settable = matches!(
            target,
            Target::Mass | Target::Inertia(_) | Target::Derivative(_)
        );
        if spec.apply != Apply::Set && !settable {
            return Err(Error::InvalidInput(format!(
                "apply = add/scale applies to mass, inertias and aero derivatives, not '{}'",
                spec.field
            )));
        }
        let values = values_of(&spec)?;
        let address = match &target {
            Target::Surface { surface, field } => format!("{surface}.{}", field.name()),
            Target::Section {
                surface,
                section,
                field,
            } => format!("{surface}.section{section}.{}", field.name()),
            _ => spec.field.clone(),
        };
        let column = format!("param.{}", spec.name.clone().unwrap_or(address));
        Ok(Parameter {
            column,
            target,
            values,
            apply: spec.apply,
            spec,
        })
    }
}

fn target_of(spec: &ParameterSpec) -> Result<Target> {
    let field = spec.field.trim();
    if let Some(surface) = &spec.surface {
        if let Some(section) = spec.section {
            let f = SectionField::from_name(field).ok_or_else(|| {
                Error::InvalidInput(format!(
                    "'{field}' is not a section field (xle, yle, zle, chord, incidence_deg)"
                ))
            })?;
            if section == 0 {
                return Err(Error::InvalidInput(
                    "section: sections are counted from 1".into(),
                ));
            }
            return Ok(Target::Section {
                surface: surface.clone(),
                section,
                field: f,
            });
        }
        let f = SurfaceField::from_name(field).ok_or_else(|| {
            Error::InvalidInput(format!(
                "'{field}' is not a surface transform ({})",
                SurfaceField::ALL.map(|f| f.name()).join(", ")
            ))
        })?;
        return Ok(Target::Surface {
            surface: surface.clone(),
            field: f,
        });
    }
    if spec.section.is_some() {
        return Err(Error::InvalidInput(
            "section needs surface = \"NAME\"".into(),
        ));
    }
    Ok(match field {
        "mass" => Target::Mass,
        "Ixx" => Target::Inertia("Ixx"),
        "Iyy" => Target::Inertia("Iyy"),
        "Izz" => Target::Inertia("Izz"),
        "Ixz" => Target::Inertia("Ixz"),
        "xcg" => Target::Xcg,
        "speed" => Target::Speed,
        "altitude" => Target::Altitude,
        _ => match field.strip_prefix("aero.") {
            Some(name) if DERIVATIVE_NAMES.contains(&name) || BETADOT_NAMES.contains(&name) => {
                Target::Derivative(name.to_string())
            }
            _ => {
                return Err(Error::InvalidInput(format!(
                    "unknown field '{field}': a surface transform (with surface = ...), a section field (with surface and section), mass, Ixx, Iyy, Izz, Ixz, xcg, speed, altitude, or aero.NAME with NAME one of {}",
                    DERIVATIVE_NAMES.join(", ")
                )));
            }
        },
    })
}

fn values_of(spec: &ParameterSpec) -> Result<Values> {
    let given = [
        spec.values.is_some(),
        spec.range.is_some(),
        spec.distribution.is_some(),
    ];
    if given.iter().filter(|g| **g).count() != 1 {
        return Err(Error::InvalidInput(format!(
            "'{}': give exactly one of values = [...], range = [lo, hi, n] or distribution = {{ ... }}",
            spec.field
        )));
    }
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    if let Some(v) = &spec.values {
        if v.is_empty() || !finite(v) || v.len() > MAX_AXIS_VALUES {
            return Err(Error::InvalidInput(format!(
                "'{}': values must be 1 to {MAX_AXIS_VALUES} finite numbers",
                spec.field
            )));
        }
        return Ok(Values::Grid(v.clone()));
    }
    if let Some(r) = &spec.range {
        let count = r.get(2).copied().unwrap_or(0.0);
        if r.len() != 3 || !finite(r) || count.fract() != 0.0 || count < 2.0 {
            return Err(Error::InvalidInput(format!(
                "'{}': range = [lo, hi, n] with finite lo, hi and a whole n ≥ 2",
                spec.field
            )));
        }
        if count > MAX_AXIS_VALUES as f64 {
            return Err(Error::InvalidInput(format!(
                "'{}': range has more than {MAX_AXIS_VALUES} values",
                spec.field
            )));
        }
        let n = count as usize;
        let (lo, hi) = (r[0], r[1]);
        let values = (0..n)
            .map(|i| {
                // The ends exactly, the rest evenly between them.
                if i + 1 == n {
                    hi
                } else {
                    lo + (hi - lo) * i as f64 / (n - 1) as f64
                }
            })
            .collect();
        return Ok(Values::Grid(values));
    }
    // Invariant: exactly one of the three was given, and it is neither of the above.
    let d = spec
        .distribution
        .unwrap_or(Distribution::Uniform([0.0, 1.0]));
    d.validate(&spec.field)?;
    Ok(Values::Sampled(d))
}

/// A built-in name as it is; a path made absolute against the plan's folder.
fn resolve_base(base: &str, geometry: bool, dir: &Path) -> String {
    let builtin = if geometry {
        crate::io::builtin_geometry::text(base).is_some()
    } else {
        crate::commands::list().iter().any(|(n, _)| *n == base)
    };
    if builtin {
        base.to_string()
    } else {
        absolute(Path::new(base), dir).display().to_string()
    }
}

fn absolute(path: &Path, dir: &Path) -> PathBuf {
    if path.is_absolute() {
        return path.to_path_buf();
    }
    let joined = dir.join(path);
    std::path::absolute(&joined).unwrap_or(joined)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(text: &str) -> Result<StudyPlan> {
        let value: toml::Value = toml::from_str(text).unwrap();
        let document = serde_json::to_value(value).unwrap();
        StudyPlan::from_document(document, Path::new("/plans"), "test.toml", "test")
    }

    const LHS: &str = r#"
base = "navion"
[sampling]
method = "lhs"
samples = 7
seed = 11
[[parameter]]
field = "xcg"
values = [0.2, 0.3, 0.4]
[[parameter]]
field = "aero.Cn_beta"
apply = "add"
distribution = { normal = [0.0, 0.02] }
[[parameter]]
field = "mass"
distribution = { uniform = [1000.0, 1400.0] }
"#;

    #[test]
    fn a_sampled_plan_crosses_every_grid_point_with_the_same_draws() {
        let p = plan(LHS).unwrap();
        assert_eq!(p.case_count(), 21);
        let draws = sampling::latin_hypercube(7, 2, 11).unwrap();
        let normal = Distribution::Normal([0.0, 0.02]);
        let uniform = Distribution::Uniform([1000.0, 1400.0]);
        for g in 0..3 {
            for (s, u) in draws.iter().enumerate() {
                let case = p.case(g * 7 + s).unwrap();
                assert_eq!(case.number, g * 7 + s);
                assert_eq!(case.values[0], [0.2, 0.3, 0.4][g]);
                assert_eq!(case.values[1], normal.quantile(u[0]));
                assert_eq!(case.values[2], uniform.quantile(u[1]));
            }
        }
        assert!(p.case(21).is_none());
        // The same seed gives the same cases; another seed other draws.
        assert_eq!(plan(LHS).unwrap().case(5), p.case(5));
        let other = plan(&LHS.replace("seed = 11", "seed = 12")).unwrap();
        assert_ne!(
            other.case(5).unwrap().values[1],
            p.case(5).unwrap().values[1]
        );
    }

    #[test]
    fn the_plan_document_reads_back_as_the_same_plan() {
        let p = plan(LHS).unwrap();
        let again =
            StudyPlan::from_document(p.document().unwrap(), Path::new("/x"), "echo", "t").unwrap();
        assert_eq!(again, p);
        let grid = plan(
            "base = \"uav\"\nmass = \"m/uav.mass\"\nspeed = 20.0\n[[parameter]]\nsurface = \"Wing\"\nfield = \"dihedral_deg\"\nrange = [0.0, 6.0, 4]\n",
        )
        .unwrap();
        // Relative paths are made absolute against the plan's folder; built-ins stay names.
        assert_eq!(grid.modes.aircraft.aircraft, "uav");
        assert_eq!(
            grid.modes.aircraft.mass.as_deref(),
            Some(Path::new("/plans/m/uav.mass"))
        );
        let Values::Grid(v) = &grid.parameters[0].values else {
            panic!("a range is a grid axis")
        };
        assert_eq!(v, &[0.0, 2.0, 4.0, 6.0]);
        assert_eq!(grid.parameters[0].column, "param.Wing.dihedral_deg");
        let doc = grid.document().unwrap();
        assert_eq!(
            StudyPlan::from_document(doc, Path::new("/y"), "e", "t").unwrap(),
            grid
        );
    }

    #[test]
    fn a_grid_is_numbered_with_the_first_parameter_slowest() {
        let p = plan(
            "base = \"navion\"\n[[parameter]]\nfield = \"xcg\"\nvalues = [0.2, 0.3]\n[[parameter]]\nfield = \"speed\"\nrange = [40.0, 60.0, 3]\n",
        )
        .unwrap();
        let cases: Vec<Vec<f64>> = (0..p.case_count())
            .map(|n| p.case(n).unwrap().values)
            .collect();
        assert_eq!(
            cases,
            [
                [0.2, 40.0],
                [0.2, 50.0],
                [0.2, 60.0],
                [0.3, 40.0],
                [0.3, 50.0],
                [0.3, 60.0]
            ]
        );
    }

    #[test]
    fn inconsistent_plans_are_refused_by_name() {
        let refused = |text: &str, needle: &str| {
            let e = plan(text).unwrap_err().to_string();
            assert!(
                e.contains(needle) && e.contains("test.toml"),
                "{needle}: {e}"
            );
        };
        refused(
            "base = \"navion\"\n[[parameter]]\nfield = \"xcg\"\nvalues = [0.2]\n[[parameter]]\nfield = \"xcg\"\nvalues = [0.3]\n",
            "two parameters are called 'param.xcg'",
        );
        refused(
            "base = \"navion\"\n[[parameter]]\nfield = \"xcg\"\napply = \"add\"\nvalues = [0.2]\n",
            "apply = add/scale",
        );
        refused(
            "base = \"navion\"\n[[parameter]]\nfield = \"xcg\"\nrange = [0.2, 0.3, 2.5]\n",
            "whole n",
        );
        refused(
            "base = \"navion\"\n[sampling]\nsamples = 3\n[[parameter]]\nfield = \"xcg\"\nvalues = [0.2]\n",
            "samples applies to lhs",
        );
        refused(
            "base = \"navion\"\n[sampling]\nmethod = \"monte-carlo\"\nsamples = 3\n[[parameter]]\nfield = \"xcg\"\nvalues = [0.2]\n",
            "none has one",
        );
        refused("base = \"navion\"\n[sampling]\nmethd = \"grid\"\n", "methd");
        refused(
            "base = \"navion\"\n[[parameter]]\nfield = \"xcg\"\nvalues = [0.2]\nvalue = 3\n",
            "value",
        );
        refused(
            "base = \"navion\"\n[[parameter]]\nfield = \"xcg\"\nrange = [0.0, 1.0, 1e9]\n",
            "more than",
        );
        refused(
            "base = \"uav\"\nmass = \"u.mass\"\ncl = 0.5\n[[parameter]]\nfield = \"speed\"\nvalues = [20.0]\n",
            "not cl",
        );
    }
}
