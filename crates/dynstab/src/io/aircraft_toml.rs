//! The aircraft TOML file (docs/aircraft-format.md): parsing with located errors, and writing.
//!
//! The `[aero]` table is either the linear derivative keys (the default, `model = "linear"`) or
//! `model = "tabular"` with `[[aero.table]]` entries; `[propulsion]` is either `thrust` (N or
//! "trim") or a `[propulsion.table]` thrust table. `[aero.uncertainty]` and
//! `[aero.correlation]` (linear model only) are the derivatives' standard errors and
//! correlations ([`crate::aero::DerivativeUncertainty`]).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;
use std::sync::Arc;

use serde::{Deserialize, Serialize};
use toml::Spanned;

use super::toml_error;
use crate::aero::tabular::{Coefficient, Multiplier, TableTerm, TabularAero, Variable};
use crate::aero::{Aerodynamics, DerivativeUncertainty, LinearDerivatives};
use crate::aircraft::{
    Aircraft, ControlLimits, FlightCondition, FlyingQualitiesSpec, InitialState, MassProperties,
    Propulsion, Reference, Thrust, builtin,
};
use crate::error::{Error, Result};
use crate::numerics::interp::Grid;
use crate::propulsion::ThrustTable;

impl Aircraft {
    /// Parses and validates an aircraft TOML document; `source` names it in errors.
    pub fn from_toml_str(text: &str, source: &str) -> Result<Aircraft> {
        parse(text, source)
    }

    /// Loads an aircraft from a TOML file.
    pub fn load(path: &Path) -> Result<Aircraft> {
        let text = crate::files::read_input_text(path)?;
        Aircraft::from_toml_str(&text, &path.display().to_string())
    }

    /// Loads a built-in example by name, or else a file by path.
    pub fn load_named_or_file(name_or_path: &str) -> Result<Aircraft> {
        if let Some(aircraft) = builtin::aircraft(name_or_path) {
            return aircraft;
        }
        if let Some(text) = builtin::get(name_or_path) {
            return Aircraft::from_toml_str(text, &format!("built-in example '{name_or_path}'"));
        }
        let path = Path::new(name_or_path);
        if !path.exists() {
            return Err(Error::InvalidInput(format!(
                "'{name_or_path}' is neither a file nor a built-in example (built-ins: {})",
                builtin::names().join(", ")
            )));
        }
        Aircraft::load(path)
    }

    /// The aircraft as an aircraft TOML document (the inverse of [`Aircraft::from_toml_str`]).
    /// Only aircraft with the linear aero model and simple thrust can be written.
    pub fn to_toml_string(&self) -> Result<String> {
        write(self)
    }
}

/// The file exactly as written; unknown keys anywhere are errors (typos must not pass).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    name: String,
    /// m/s², standard gravity when absent.
    gravity: Option<f64>,
    reference: Reference,
    mass: MassProperties,
    condition: FlightCondition,
    #[serde(default)]
    initial: InitialState,
    #[serde(default)]
    propulsion: RawPropulsion,
    #[serde(default)]
    aero: toml::Table,
    #[serde(default)]
    limits: RawLimits,
    #[serde(default)]
    flying_qualities: FlyingQualitiesSpec,
}

/// What [`write`] emits (linear aero, simple thrust).
#[derive(Debug, Serialize)]
struct RawFileOut<'a> {
    name: &'a str,
    /// Written only when it is not standard gravity, so files of Earth aircraft are unchanged.
    #[serde(skip_serializing_if = "Option::is_none")]
    gravity: Option<f64>,
    reference: Reference,
    mass: MassProperties,
    condition: FlightCondition,
    #[serde(skip_serializing_if = "is_default_initial")]
    initial: InitialState,
    propulsion: RawPropulsionOut,
    aero: &'a LinearDerivatives,
}

/// What [`write`] emits after `[aero]` and its uncertainty tables.
#[derive(Debug, Serialize)]
struct RawFileTail {
    #[serde(skip_serializing_if = "RawLimits::is_empty")]
    limits: RawLimits,
    #[serde(skip_serializing_if = "is_default_fq")]
    flying_qualities: FlyingQualitiesSpec,
}

fn is_default_initial(i: &InitialState) -> bool {
    *i == InitialState::default()
}

fn is_default_fq(f: &FlyingQualitiesSpec) -> bool {
    *f == FlyingQualitiesSpec::default()
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPropulsion {
    /// Newtons, or the word "trim" (the default when neither key is given).
    thrust: Option<RawThrust>,
    /// A thrust table.
    table: Option<RawThrustTable>,
}

#[derive(Debug, Serialize)]
struct RawPropulsionOut {
    thrust: RawThrust,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(untagged)]
enum RawThrust {
    Newtons(f64),
    Word(String),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawThrustTable {
    /// Throttle breakpoints (fractions).
    throttle: Vec<f64>,
    /// Altitude breakpoints, m.
    altitude: Option<Vec<f64>>,
    /// Mach breakpoints.
    mach: Option<Vec<f64>>,
    /// Thrust, N, nested [throttle][altitude][mach] (absent axes left out).
    thrust: toml::Value,
    /// Engine lag time constant, s.
    time_constant: Option<f64>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLimits {
    #[serde(skip_serializing_if = "Option::is_none")]
    elevator_deg: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    aileron_deg: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    rudder_deg: Option<[f64; 2]>,
}

impl RawLimits {
    fn is_empty(&self) -> bool {
        self.elevator_deg.is_none() && self.aileron_deg.is_none() && self.rudder_deg.is_none()
    }
}

fn to_rad(pair: Option<[f64; 2]>) -> Option<(f64, f64)> {
    pair.map(|[a, b]| (a.to_radians(), b.to_radians()))
}

fn to_deg(pair: Option<(f64, f64)>) -> Option<[f64; 2]> {
    pair.map(|(a, b)| [a.to_degrees(), b.to_degrees()])
}

/// Parses and validates; errors carry the source name, line and key.
pub(crate) fn parse(text: &str, source: &str) -> Result<Aircraft> {
    let raw: RawFile = toml::from_str(text).map_err(|e| toml_error(text, source, &e))?;
    let propulsion = propulsion(raw.propulsion, text, source)?;
    let (aero, uncertainty) = aerodynamics(raw.aero, text, source)?;
    let aircraft = Aircraft {
        name: raw.name,
        reference: raw.reference,
        mass: raw.mass,
        condition: raw.condition,
        initial: raw.initial,
        propulsion,
        aero,
        uncertainty,
        limits: ControlLimits {
            elevator: to_rad(raw.limits.elevator_deg),
            aileron: to_rad(raw.limits.aileron_deg),
            rudder: to_rad(raw.limits.rudder_deg),
        },
        flying_qualities: raw.flying_qualities,
        gravity: raw.gravity.unwrap_or(crate::atmosphere::G0),
        atmosphere: crate::atmosphere::AtmosphereModel::Isa,
    };
    aircraft.validate().map_err(|e| match e {
        // Physical problems are reported with the file they came from.
        Error::Physics(m) | Error::InvalidInput(m) => {
            let key = m.split_whitespace().next().unwrap_or("").to_string();
            let field = key.rsplit('.').next().unwrap_or(&key);
            Error::parse(source, line_of_key(text, field), Some(&key), m.clone())
        }
        other => other,
    })?;
    Ok(aircraft)
}

fn propulsion(raw: RawPropulsion, text: &str, source: &str) -> Result<Propulsion> {
    match (raw.thrust, raw.table) {
        (Some(_), Some(_)) => Err(Error::parse(
            source,
            line_of_key(text, "thrust"),
            Some("propulsion"),
            "give either propulsion.thrust or a [propulsion.table], not both",
        )),
        (None, None) => Ok(Propulsion::Simple(Thrust::Trim)),
        (Some(RawThrust::Newtons(t)), None) => Ok(Propulsion::Simple(Thrust::Constant(t))),
        (Some(RawThrust::Word(w)), None) if w == "trim" => Ok(Propulsion::Simple(Thrust::Trim)),
        (Some(RawThrust::Word(w)), None) => Err(Error::parse(
            source,
            line_of_key(text, "thrust"),
            Some("propulsion.thrust"),
            format!("expected a thrust in newtons or \"trim\", got \"{w}\""),
        )),
        (None, Some(t)) => {
            let mut shape = vec![t.throttle.len()];
            shape.extend(t.altitude.as_ref().map(Vec::len));
            shape.extend(t.mach.as_ref().map(Vec::len));
            let thrust = flatten(&t.thrust, &shape, "propulsion.table.thrust")
                .map_err(|m| Error::parse(source, line_of_key(text, "thrust"), None, m))?;
            let table = ThrustTable::new(
                source,
                t.throttle,
                t.altitude,
                t.mach,
                thrust,
                t.time_constant,
            )?;
            Ok(Propulsion::Model(Arc::new(table)))
        }
    }
}

/// The `[aero]` table: linear derivatives unless `model = "tabular"`, and the uncertainty
/// tables (which only the linear model takes).
fn aerodynamics(
    mut table: toml::Table,
    text: &str,
    source: &str,
) -> Result<(Aerodynamics, DerivativeUncertainty)> {
    let has_uncertainty = table.remove("uncertainty").is_some();
    let has_correlation = table.remove("correlation").is_some();
    let model = match table.remove("model") {
        None => "linear".to_string(),
        Some(toml::Value::String(s)) => s,
        Some(other) => {
            return Err(Error::parse(
                source,
                line_of_key(text, "model"),
                Some("aero.model"),
                format!("expected \"linear\" or \"tabular\", got {other}"),
            ));
        }
    };
    if model == "tabular" && (has_uncertainty || has_correlation) {
        let key = if has_uncertainty {
            "uncertainty"
        } else {
            "correlation"
        };
        return Err(Error::parse(
            source,
            line_of_table(text, key),
            Some(&format!("aero.{key}")),
            format!(
                "[aero.{key}] needs the linear model: the standard errors and correlations are \
                 of the [aero] derivative keys, which a tabular model has not"
            ),
        ));
    }
    match model.as_str() {
        "linear" => {
            let d: LinearDerivatives = toml::Value::Table(table)
                .try_into()
                .map_err(|e: toml::de::Error| located(text, source, e.message()))?;
            let uncertainty = if has_uncertainty || has_correlation {
                uncertainty(text, source)?
            } else {
                DerivativeUncertainty::default()
            };
            Ok((Aerodynamics::Linear(d), uncertainty))
        }
        "tabular" => Ok((
            Aerodynamics::Tabular(Arc::new(tabular(table, text, source)?)),
            DerivativeUncertainty::default(),
        )),
        other => Err(Error::parse(
            source,
            line_of_key(text, "model"),
            Some("aero.model"),
            format!("expected \"linear\" or \"tabular\", got \"{other}\""),
        )),
    }
}

/// An error found in a sub-table: located by the key serde names between backticks.
fn located(text: &str, source: &str, message: &str) -> Error {
    let field = message
        .split('`')
        .nth(1)
        .filter(|_| message.contains('`'))
        .map(str::to_string);
    let line = field.as_deref().and_then(|f| line_of_key(text, f));
    Error::parse(source, line, field.as_deref(), message)
}

/// The uncertainty tables of the file again, with the position of every value (the generic
/// `[aero]` table has none), for errors that name their line.
#[derive(Debug, Deserialize)]
struct SpannedFile {
    aero: SpannedAero,
}

#[derive(Debug, Deserialize)]
struct SpannedAero {
    #[serde(default)]
    uncertainty: Option<Spanned<BTreeMap<String, Spanned<toml::Value>>>>,
    #[serde(default)]
    correlation: Option<Spanned<CorrelationRows>>,
}

/// `[aero.correlation]`: `NAME = { OTHER = rho, … }`.
type CorrelationRows = BTreeMap<String, Spanned<BTreeMap<String, Spanned<toml::Value>>>>;

/// 1-based line of a byte offset.
fn line_at(text: &str, offset: usize) -> usize {
    // Bytes, not a slice: any offset is safe (a '\n' byte is never inside a UTF-8 character).
    text.bytes().take(offset).filter(|&b| b == b'\n').count() + 1
}

/// `[aero.uncertainty]` and `[aero.correlation]` (docs/aircraft-format.md), every entry
/// checked where it is written, then the whole checked as a covariance.
fn uncertainty(text: &str, source: &str) -> Result<DerivativeUncertainty> {
    let spanned: SpannedFile = toml::from_str(text).map_err(|e| toml_error(text, source, &e))?;
    let mut u = DerivativeUncertainty::default();
    let names_line =
        |n: &str| format!("'{n}' is not an [aero] derivative (see docs/aircraft-format.md)");
    if let Some(table) = &spanned.aero.uncertainty {
        for (name, value) in table.get_ref() {
            let line = Some(line_at(text, value.span().start));
            let field = format!("aero.uncertainty.{name}");
            let err = |m: String| Error::parse(source, line, Some(&field), m);
            if name == "source" {
                match value.get_ref() {
                    toml::Value::String(s) => u.source = Some(s.clone()),
                    other => return Err(err(format!("expected a string, got {other}"))),
                }
                continue;
            }
            if !is_derivative(name) {
                return Err(err(names_line(name)));
            }
            let Some(sigma) = number(value.get_ref()) else {
                return Err(err(format!(
                    "expected the standard error of {name} as a number, got {}",
                    value.get_ref()
                )));
            };
            if !sigma.is_finite() || sigma < 0.0 {
                return Err(err(format!(
                    "the standard error of {name} must be finite and ≥ 0, got {sigma}"
                )));
            }
            u.set(name, sigma);
        }
    }
    if let Some(rows) = &spanned.aero.correlation {
        for (a, row) in rows.get_ref() {
            for (b, value) in row.get_ref() {
                let line = Some(line_at(text, value.span().start));
                let field = format!("aero.correlation.{a}.{b}");
                let err = |m: String| Error::parse(source, line, Some(&field), m);
                correlation_entry(&u, a, b, value.get_ref()).map_err(err)?;
                let rho = number(value.get_ref()).unwrap_or(0.0);
                u.set_correlation(a, b, rho);
            }
        }
    }
    u.validate(source).map_err(|e| {
        let (key, span) = match &spanned.aero.correlation {
            Some(c) => ("correlation", c.span()),
            None => (
                "uncertainty",
                spanned.aero.uncertainty.as_ref().map_or(0..0, |t| t.span()),
            ),
        };
        let line = line_of_table(text, key).or(Some(line_at(text, span.start)));
        Error::parse(source, line, Some(&format!("aero.{key}")), e.to_string())
    })?;
    Ok(u)
}

/// Whether `name` is a derivative key of the linear model (not the polar's `oswald`,
/// `aspect_ratio`, which have no uncertainty).
fn is_derivative(name: &str) -> bool {
    crate::aero::DERIVATIVE_NAMES.contains(&name) || crate::aero::BETADOT_NAMES.contains(&name)
}

/// Checks one correlation `a`–`b` = `value` against the standard errors read so far `u`.
fn correlation_entry(
    u: &DerivativeUncertainty,
    a: &str,
    b: &str,
    value: &toml::Value,
) -> std::result::Result<(), String> {
    for n in [a, b] {
        if !is_derivative(n) {
            return Err(format!(
                "'{n}' is not an [aero] derivative (see docs/aircraft-format.md)"
            ));
        }
        if !u.standard_errors.contains_key(n) {
            return Err(format!(
                "correlation of {a} and {b}: {n} has no standard error in [aero.uncertainty]"
            ));
        }
    }
    if a == b {
        return Err(format!(
            "the correlation of {a} with itself is 1 by definition: give pairs of two derivatives"
        ));
    }
    let Some(rho) = number(value) else {
        return Err(format!("expected a correlation coefficient, got {value}"));
    };
    if !rho.is_finite() || rho.abs() > 1.0 {
        return Err(format!(
            "the correlation of {a} and {b} must be in [-1, 1], got {rho}"
        ));
    }
    if u.correlations.contains_key(&ordered_pair(a, b)) {
        return Err(format!(
            "the correlation of {a} and {b} is given twice ({b} = {{ {a} = … }} and {a} = {{ {b} = … }}): give each pair once"
        ));
    }
    Ok(())
}

fn ordered_pair(a: &str, b: &str) -> (String, String) {
    if a <= b {
        (a.to_string(), b.to_string())
    } else {
        (b.to_string(), a.to_string())
    }
}

/// Whether α, β and deflection breakpoints are in degrees or radians.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum AngleUnit {
    Radian,
    Degree,
}

fn tabular(mut table: toml::Table, text: &str, source: &str) -> Result<TabularAero> {
    let err = |field: &str, key: &str, m: String| {
        Error::parse(source, line_of_key(text, key), Some(field), m)
    };
    let unit = match table.remove("angle_unit") {
        None => AngleUnit::Radian,
        Some(toml::Value::String(s)) if s == "rad" => AngleUnit::Radian,
        Some(toml::Value::String(s)) if s == "deg" => AngleUnit::Degree,
        Some(v) => {
            return Err(err(
                "aero.angle_unit",
                "angle_unit",
                format!("expected \"rad\" or \"deg\", got {v}"),
            ));
        }
    };
    let entries = match table.remove("table") {
        Some(toml::Value::Array(a)) => a,
        _ => {
            return Err(err(
                "aero.table",
                "model",
                "a tabular model needs at least one [[aero.table]]".into(),
            ));
        }
    };
    if let Some(key) = table.keys().next() {
        return Err(err(
            &format!("aero.{key}"),
            key,
            format!("unknown key '{key}' in a tabular [aero] (expected model, angle_unit, table)"),
        ));
    }
    let terms = entries
        .into_iter()
        .enumerate()
        .map(|(i, entry)| table_term(i, entry, unit, text, source))
        .collect::<Result<Vec<_>>>()?;
    TabularAero::new(terms)
}

fn table_term(
    i: usize,
    entry: toml::Value,
    unit: AngleUnit,
    text: &str,
    source: &str,
) -> Result<TableTerm> {
    let field = format!("aero.table[{i}]");
    let err = |key: &str, m: String| {
        Error::parse(
            source,
            line_of_key(text, key),
            Some(&format!("{field}.{key}")),
            m,
        )
    };
    let toml::Value::Table(mut t) = entry else {
        return Err(err("", "each [[aero.table]] must be a table".into()));
    };
    let string = |t: &mut toml::Table, key: &str| -> Result<Option<String>> {
        match t.remove(key) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s)),
            Some(v) => Err(err(key, format!("expected a string, got {v}"))),
        }
    };
    let coefficient: Coefficient = string(&mut t, "coefficient")?
        .ok_or_else(|| {
            err(
                "coefficient",
                "missing 'coefficient' (CL, CD, CY, Cl, Cm, Cn)".into(),
            )
        })?
        .parse()
        .map_err(|e: Error| err("coefficient", e.to_string()))?;
    let multiplier: Multiplier = match string(&mut t, "multiplier")? {
        None => Multiplier::One,
        Some(m) => m
            .parse()
            .map_err(|e: Error| err("multiplier", e.to_string()))?,
    };
    let variables: Vec<Variable> = match t.remove("variables") {
        None => Vec::new(),
        Some(toml::Value::Array(a)) => a
            .iter()
            .map(|v| match v {
                toml::Value::String(s) => s
                    .parse()
                    .map_err(|e: Error| err("variables", e.to_string())),
                other => Err(err(
                    "variables",
                    format!("expected variable names, got {other}"),
                )),
            })
            .collect::<Result<_>>()?,
        Some(v) => {
            return Err(err(
                "variables",
                format!("expected a list of names, got {v}"),
            ));
        }
    };
    let values = t
        .remove("values")
        .ok_or_else(|| err("values", "missing 'values'".into()))?;
    let mut axes = Vec::with_capacity(variables.len());
    for v in &variables {
        let key = v.name();
        let breakpoints = match t.remove(key) {
            Some(toml::Value::Array(a)) => a
                .iter()
                .map(number)
                .collect::<Option<Vec<f64>>>()
                .ok_or_else(|| err(key, "breakpoints must be numbers".into()))?,
            Some(other) => return Err(err(key, format!("expected breakpoints, got {other}"))),
            None => {
                return Err(err(
                    key,
                    format!("variable '{key}' listed but no '{key}' breakpoints"),
                ));
            }
        };
        let scale = if v.is_angle() && unit == AngleUnit::Degree {
            1f64.to_radians()
        } else {
            1.0
        };
        axes.push(
            breakpoints
                .into_iter()
                .map(|b| b * scale)
                .collect::<Vec<f64>>(),
        );
    }
    if let Some(key) = t.keys().next() {
        return Err(err(
            key,
            format!(
                "unknown key '{key}' (expected coefficient, variables, multiplier, values and one \
                 breakpoint list per variable)"
            ),
        ));
    }
    let shape: Vec<usize> = axes.iter().map(Vec::len).collect();
    let flat = flatten(&values, &shape, &format!("{field}.values"))
        .map_err(|m| Error::parse(source, line_of_key(text, "values"), None, m))?;
    let label = format!(
        "{source}: {field} ({} over {})",
        coefficient.name(),
        if variables.is_empty() {
            "nothing".to_string()
        } else {
            variables
                .iter()
                .map(|v| v.name())
                .collect::<Vec<_>>()
                .join(", ")
        }
    );
    let grid = Grid::new(&label, axes, flat)?;
    TableTerm::new(label, coefficient, variables, multiplier, grid)
}

fn number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// Flattens nested arrays of the given shape (first axis outermost) into row-major order.
fn flatten(
    value: &toml::Value,
    shape: &[usize],
    field: &str,
) -> std::result::Result<Vec<f64>, String> {
    fn walk(
        v: &toml::Value,
        shape: &[usize],
        depth: usize,
        field: &str,
        out: &mut Vec<f64>,
    ) -> std::result::Result<(), String> {
        if depth == shape.len() {
            return match number(v) {
                Some(x) => {
                    out.push(x);
                    Ok(())
                }
                None => Err(format!(
                    "{field}: expected a number at depth {depth}, got {v}"
                )),
            };
        }
        let toml::Value::Array(items) = v else {
            return Err(format!(
                "{field}: expected an array of {} at depth {depth} (shape {shape:?}), got {v}",
                shape[depth]
            ));
        };
        if items.len() != shape[depth] {
            return Err(format!(
                "{field}: {} entries at depth {depth}, but the breakpoints give {} (shape {shape:?})",
                items.len(),
                shape[depth]
            ));
        }
        for item in items {
            walk(item, shape, depth + 1, field, out)?;
        }
        Ok(())
    }
    let mut out = Vec::with_capacity(shape.iter().product());
    walk(value, shape, 0, field, &mut out)?;
    Ok(out)
}

/// Serialises an aircraft to the file format.
pub(crate) fn write(a: &Aircraft) -> Result<String> {
    let Some(aero) = a.aero.linear() else {
        return Err(Error::InvalidInput(format!(
            "cannot write aircraft '{}': only the linear aero model can be written as a file \
             (this one is {})",
            a.name,
            a.aero.kind()
        )));
    };
    let Some(thrust) = a.propulsion.simple() else {
        return Err(Error::InvalidInput(format!(
            "cannot write aircraft '{}': an engine model cannot be written as a file",
            a.name
        )));
    };
    let raw = RawFileOut {
        name: &a.name,
        gravity: (a.gravity != crate::atmosphere::G0).then_some(a.gravity),
        reference: a.reference,
        mass: a.mass,
        condition: a.condition,
        initial: a.initial,
        propulsion: RawPropulsionOut {
            thrust: match thrust {
                Thrust::Constant(t) => RawThrust::Newtons(t),
                Thrust::Trim => RawThrust::Word("trim".into()),
            },
        },
        aero,
    };
    let tail = RawFileTail {
        limits: RawLimits {
            elevator_deg: to_deg(a.limits.elevator),
            aileron_deg: to_deg(a.limits.aileron),
            rudder_deg: to_deg(a.limits.rudder),
        },
        flying_qualities: a.flying_qualities,
    };
    let cannot =
        |e: toml::ser::Error| Error::InvalidInput(format!("cannot write aircraft file: {e}"));
    let body = toml::to_string(&raw).map_err(cannot)?;
    let uncertainty = uncertainty_tables(a)?;
    let tail = toml::to_string(&tail).map_err(cannot)?;
    let tail = if tail.is_empty() {
        tail
    } else {
        format!("\n{tail}")
    };
    Ok(format!(
        "# dynstab aircraft file (docs/aircraft-format.md). SI units: m, m², kg, kg·m², m/s, N;\n\
         # angles and rates in rad and rad/s; derivatives per rad, rates as pb/2V, qc/2V, rb/2V.\n\
         {body}{uncertainty}{tail}"
    ))
}

/// `[aero.uncertainty]` and `[aero.correlation]` of `a` (nothing when its derivatives are
/// exact), after the derivatives. Every name is a bare key (checked by `validate`), every
/// number written in Rust's shortest round-trip form, so reading back is lossless.
fn uncertainty_tables(a: &Aircraft) -> Result<String> {
    let u = &a.uncertainty;
    if u.is_empty() {
        return Ok(String::new());
    }
    u.validate(&format!("cannot write aircraft '{}'", a.name))?;
    let float = |x: f64| toml::Value::Float(x).to_string();
    // Writing to a String cannot fail: the `let _ =` below drop an always-Ok result.
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\n# 1-sigma standard errors of the derivatives above, in their units (jointly normal \
         with [aero.correlation])"
    );
    if let Some(source) = &u.source {
        // The comment names the source on one line; the key keeps it exactly.
        let _ = writeln!(s, "# source: {}", source.replace(['\n', '\r'], " "));
    }
    let _ = writeln!(s, "[aero.uncertainty]");
    if let Some(source) = &u.source {
        let _ = writeln!(s, "source = {}", toml::Value::String(source.clone()));
    }
    for (name, sigma) in &u.standard_errors {
        let _ = writeln!(s, "{name} = {}", float(*sigma));
    }
    if !u.correlations.is_empty() {
        let mut rows: BTreeMap<&str, Vec<String>> = BTreeMap::new();
        for ((x, y), rho) in &u.correlations {
            rows.entry(x)
                .or_default()
                .push(format!("{y} = {}", float(*rho)));
        }
        let _ = writeln!(s, "\n[aero.correlation]");
        for (x, entries) in rows {
            let _ = writeln!(s, "{x} = {{ {} }}", entries.join(", "));
        }
    }
    Ok(s)
}

/// Line of the `[aero.KEY]` header (or else of a `KEY =` inline table).
fn line_of_table(text: &str, key: &str) -> Option<usize> {
    let header = format!("[aero.{key}]");
    text.lines()
        .position(|l| l.trim_start().starts_with(&header))
        .map(|i| i + 1)
        .or_else(|| line_of_key(text, key))
}

/// Best-effort line of the first `key =` assignment, for errors found after parsing.
fn line_of_key(text: &str, key: &str) -> Option<usize> {
    text.lines()
        .position(|l| {
            let l = l.trim_start();
            l.strip_prefix(key)
                .is_some_and(|rest| rest.trim_start().starts_with('='))
        })
        .map(|i| i + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
name = "test"
[reference]
area = 10.0
span = 10.0
chord = 1.0
[mass]
mass = 1000.0
Ixx = 1000.0
Iyy = 2000.0
Izz = 2500.0
[condition]
speed = 50.0
altitude = 1000.0
[aero]
CL_alpha = 5.0
Cm_alpha = -1.0
"#;

    #[test]
    fn minimal_file_parses_with_defaults() {
        let a = parse(MINIMAL, "t.toml").unwrap();
        let d = a.aero.linear().unwrap();
        assert_eq!(d.CL_alpha, 5.0);
        assert_eq!(d.Cn_r, 0.0, "a missing derivative is zero");
        assert_eq!(a.propulsion, Propulsion::Simple(Thrust::Trim));
        assert_eq!(a.reference.moment_reference, 0.25);
        assert_eq!(a.xcg(), 0.25);
        assert_eq!(a.mass.Ixz, 0.0);
    }

    #[test]
    fn unknown_key_is_an_error_with_line_and_field() {
        let text = MINIMAL.replace("Cm_alpha", "Cm_alfa");
        let msg = parse(&text, "t.toml").unwrap_err().to_string();
        assert!(
            msg.contains("t.toml") && msg.contains("Cm_alfa") && msg.contains("line"),
            "{msg}"
        );
    }

    #[test]
    fn negative_mass_and_zero_speed_are_refused() {
        let msg = parse(&MINIMAL.replace("mass = 1000.0", "mass = -5.0"), "t.toml")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("mass") && msg.contains("positive"), "{msg}");
        let msg = parse(&MINIMAL.replace("speed = 50.0", "speed = 0.0"), "t.toml")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("speed") && msg.contains("line 13"), "{msg}");
        let msg = parse(&MINIMAL.replace("Izz = 2500.0", "Izz = 9000.0"), "t.toml")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("Ixx + Iyy"), "{msg}");
    }

    #[test]
    fn gravity_is_read_written_back_and_checked() {
        assert_eq!(
            parse(MINIMAL, "t.toml").unwrap().gravity,
            crate::atmosphere::G0
        );
        assert!(
            !write(&parse(MINIMAL, "t.toml").unwrap())
                .unwrap()
                .contains("gravity"),
            "standard gravity is not written"
        );
        // A Mars helicopter's file: 3.721 m/s² survives a round trip and sets the weight.
        let mars = MINIMAL.replace("name = \"test\"", "name = \"test\"\ngravity = 3.721");
        let a = parse(&mars, "t.toml").unwrap();
        assert_eq!(a.gravity, 3.721);
        assert_eq!(
            parse(&write(&a).unwrap(), "written").unwrap().gravity,
            3.721
        );
        assert!((a.weight() - 3721.0).abs() < 1e-9);
        let msg = parse(&mars.replace("3.721", "-1.0"), "t.toml")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("gravity") && msg.contains("line 3"), "{msg}");
    }

    #[test]
    fn writing_and_reading_back_is_lossless() {
        let mut a = parse(MINIMAL, "t.toml").unwrap();
        a.propulsion = Propulsion::Simple(Thrust::Constant(123.0));
        a.mass.xcg = Some(0.3);
        a.limits.elevator = Some((-0.4, 0.3));
        let text = write(&a).unwrap();
        let b = parse(&text, "written").unwrap();
        assert_eq!(a.aero, b.aero);
        assert_eq!(a.propulsion, b.propulsion);
        assert_eq!(b.xcg(), 0.3);
        let (lo, hi) = b.limits.elevator.unwrap();
        assert!((lo + 0.4).abs() < 1e-12 && (hi - 0.3).abs() < 1e-12);
    }

    /// MINIMAL with uncertainty tables appended (the [aero] table is the file's last).
    fn with_tables(tables: &str) -> String {
        format!("{MINIMAL}{tables}")
    }

    const TABLES: &str = r#"
[aero.uncertainty]
source = "fit forced: least-squares standard errors, r.csv"
CL_alpha = 0.25
Cm_alpha = 0.05
Cm_q = 2

[aero.correlation]
Cm_alpha = { Cm_q = -0.5, CL_alpha = 0.25 }
"#;

    #[test]
    fn uncertainty_tables_are_read() {
        let a = parse(&with_tables(TABLES), "t.toml").unwrap();
        let u = &a.uncertainty;
        assert_eq!(u.sigma("CL_alpha"), 0.25);
        assert_eq!(u.sigma("Cm_q"), 2.0, "an integer is a number");
        assert_eq!(u.sigma("Cn_r"), 0.0, "a derivative without σ is exact");
        assert_eq!(u.correlation("Cm_q", "Cm_alpha"), -0.5);
        assert_eq!(u.correlation("CL_alpha", "Cm_alpha"), 0.25);
        assert_eq!(u.correlation("CL_alpha", "Cm_q"), 0.0);
        assert_eq!(
            u.source.as_deref(),
            Some("fit forced: least-squares standard errors, r.csv")
        );
        // The derivatives themselves are untouched by the tables.
        assert_eq!(a.aero.linear().unwrap().Cm_alpha, -1.0);
        // Σ_ab = ρ σa σb by hand: −0.5 · 0.05 · 2.
        let cov = u.covariance();
        let (i, j) = (
            cov.names.iter().position(|n| n == "Cm_alpha").unwrap(),
            cov.names.iter().position(|n| n == "Cm_q").unwrap(),
        );
        assert!((cov.matrix[(i, j)] + 0.05).abs() < 1e-15);
        // No tables: exact derivatives.
        assert!(parse(MINIMAL, "t.toml").unwrap().uncertainty.is_empty());
        // The [aero.correlation.NAME] sub-table form is the same table.
        let sub = TABLES.replace(
            "Cm_alpha = { Cm_q = -0.5, CL_alpha = 0.25 }",
            "[aero.correlation.Cm_alpha]\nCm_q = -0.5\nCL_alpha = 0.25",
        );
        assert_eq!(parse(&with_tables(&sub), "t.toml").unwrap().uncertainty, *u);
    }

    /// The error of MINIMAL + `tables`: its message, which must name the file.
    fn table_error(tables: &str) -> String {
        let msg = parse(&with_tables(tables), "t.toml")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("t.toml"), "{msg}");
        msg
    }

    #[test]
    fn each_bad_entry_is_an_error_naming_its_line_and_field() {
        // MINIMAL ends on line 17 (its first is empty); TABLES' `[aero.uncertainty]` is line 19.
        let line = |n: usize| format!("line {n}");
        let cases: [(&str, &str, usize, &str); 9] = [
            ("Cm_q = 2", "Cm_qq = 2", 23, "aero.uncertainty.Cm_qq"),
            ("Cm_q = 2", "Cm_q = \"big\"", 23, "aero.uncertainty.Cm_q"),
            ("Cm_q = 2", "Cm_q = -2.0", 23, "aero.uncertainty.Cm_q"),
            ("Cm_q = 2", "Cm_q = nan", 23, "aero.uncertainty.Cm_q"),
            ("Cm_q = 2", "Cm_q = inf", 23, "aero.uncertainty.Cm_q"),
            (
                "Cm_q = -0.5",
                "Cm_q = -1.5",
                26,
                "aero.correlation.Cm_alpha.Cm_q",
            ),
            (
                "Cm_q = -0.5",
                "Cn_r = 0.1",
                26,
                "aero.correlation.Cm_alpha.Cn_r",
            ),
            (
                "source = \"fit",
                "source = 3\n#\"fit",
                20,
                "aero.uncertainty.source",
            ),
            (
                "Cm_q = -0.5",
                "Cm_alpha = 0.5",
                26,
                "aero.correlation.Cm_alpha.Cm_alpha",
            ),
        ];
        for (from, to, at, field) in cases {
            let tables = TABLES.replace(from, to);
            assert_ne!(tables, TABLES, "{from}");
            let msg = table_error(&tables);
            assert!(
                msg.contains(&line(at)) && msg.contains(field),
                "{to}: {msg}"
            );
        }
        // A pair given twice, in either order: the later in name order is refused where it is.
        let twice = format!("{TABLES}Cm_q = {{ Cm_alpha = -0.5 }}\n");
        let msg = table_error(&twice);
        assert!(
            msg.contains("line 27")
                && msg.contains("aero.correlation.Cm_q.Cm_alpha")
                && msg.contains("twice"),
            "{msg}"
        );
        // Three derivatives pairwise ρ = −0.9 are no covariance (eigenvalue 1 − 1.8 < 0): the
        // [aero.correlation] table's header line is named.
        let psd = "\n[aero.uncertainty]\nCL_alpha = 0.1\nCm_alpha = 0.1\nCm_q = 0.1\n\
                   [aero.correlation]\nCm_alpha = { Cm_q = -0.9, CL_alpha = -0.9 }\nCL_alpha = { Cm_q = -0.9 }\n";
        let msg = table_error(psd);
        assert!(
            msg.contains("line 23")
                && msg.contains("aero.correlation")
                && msg.contains("not a correlation"),
            "{msg}"
        );
        // A tabular model takes no uncertainty.
        let tabular = MINIMAL.replace(
            "CL_alpha = 5.0\nCm_alpha = -1.0\n",
            "model = \"tabular\"\n[[aero.table]]\ncoefficient = \"CL\"\nvalues = 0.5\n\
             [aero.uncertainty]\nCL_alpha = 0.1\n",
        );
        let msg = parse(&tabular, "t.toml").unwrap_err().to_string();
        assert!(
            msg.contains("line 20")
                && msg.contains("aero.uncertainty")
                && msg.contains("needs the linear model"),
            "{msg}"
        );
    }

    #[test]
    fn uncertainty_survives_writing_and_reading_back() {
        let mut a = parse(&with_tables(TABLES), "t.toml").unwrap();
        // Numbers with no short decimal form and a σ of 0 must come back bit for bit.
        a.uncertainty.set("Cn_r", 1.0 / 3.0);
        a.uncertainty.set("Cl_p", 0.0);
        a.uncertainty.set_correlation("Cn_r", "Cm_q", 0.1 + 0.2);
        a.uncertainty.source = Some("a \"quoted\" source\nover two lines".into());
        let text = write(&a).unwrap();
        assert!(
            text.contains("\n# source: a \"quoted\" source over two lines\n"),
            "{text}"
        );
        let b = parse(&text, "written").unwrap();
        assert_eq!(b.uncertainty, a.uncertainty);
        assert_eq!(b.aero, a.aero);
        // The tables follow the derivatives, before [limits].
        a.limits.rudder = Some((-0.5, 0.5));
        let text = write(&a).unwrap();
        let (aero, unc, lim) = (
            text.find("[aero]\n").unwrap(),
            text.find("[aero.uncertainty]").unwrap(),
            text.find("[limits]").unwrap(),
        );
        assert!(aero < unc && unc < lim, "{text}");
        assert_eq!(parse(&text, "written").unwrap().uncertainty, a.uncertainty);
        // Exact derivatives write no tables; an invalid set is not written.
        assert!(
            !write(&parse(MINIMAL, "t.toml").unwrap())
                .unwrap()
                .contains("uncertainty")
        );
        a.uncertainty.set("Cm_q", -1.0);
        assert!(write(&a).is_err());
    }
}
