//! State-space export: the longitudinal and lateral models of a linearization (A, B, C, D with
//! state, input and output names and units) as JSON, CSV or a MATLAB/Octave script.
//!
//! The models are those of `dynstab modes` (`linear::linearize` about the level trim at the
//! aircraft's condition): ẋ = A x + B u, y = C x + D u, perturbations from trim, SI units and
//! radians (docs/linear.md). Formats:
//!
//! - **JSON**: `{aircraft, trim, longitudinal: {states, inputs, outputs, units: {states, inputs,
//!   outputs}, A, B, C, D}, lateral: {…}}`, matrices as arrays of rows.
//! - **CSV**: one row per matrix entry, `model,matrix,row,row_unit,column,column_unit,value`.
//! - **m**: a MATLAB/Octave script defining structs `longitudinal` and `lateral` with fields
//!   `A, B, C, D, states, inputs, outputs, state_units, input_units, output_units` (cell arrays
//!   of strings); it calls no toolbox, so `ss(longitudinal.A, …)` is left to the user.

use std::fmt::Write as _;

use nalgebra::DMatrix;
use serde::Serialize;

use crate::aircraft::{Aircraft, Propulsion};
use crate::error::{Error, Result};
use crate::linear::state_space::serialize_rows;
use crate::linear::{Linearization, StateSpace};

/// The file formats [`render`] writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StateSpaceFormat {
    /// JSON document.
    Json,
    /// Long-form CSV, one entry per row.
    Csv,
    /// MATLAB/Octave script.
    M,
}

impl StateSpaceFormat {
    /// Parses `json`, `csv` or `m` (any case).
    pub fn parse(name: &str) -> Result<StateSpaceFormat> {
        match name.to_ascii_lowercase().as_str() {
            "json" => Ok(StateSpaceFormat::Json),
            "csv" => Ok(StateSpaceFormat::Csv),
            "m" => Ok(StateSpaceFormat::M),
            other => Err(Error::InvalidInput(format!(
                "unknown state-space format '{other}' (expected json, csv or m)"
            ))),
        }
    }
}

/// Units of the states, inputs and outputs of one model, in their order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Units {
    /// One unit per state.
    pub states: Vec<String>,
    /// One unit per input.
    pub inputs: Vec<String>,
    /// One unit per output.
    pub outputs: Vec<String>,
}

/// One exported model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NamedModel {
    /// State names.
    pub states: Vec<String>,
    /// Input names.
    pub inputs: Vec<String>,
    /// Output names.
    pub outputs: Vec<String>,
    /// Units of the above.
    pub units: Units,
    /// State matrix.
    #[serde(rename = "A", serialize_with = "serialize_rows")]
    pub a: DMatrix<f64>,
    /// Input matrix.
    #[serde(rename = "B", serialize_with = "serialize_rows")]
    pub b: DMatrix<f64>,
    /// Output matrix.
    #[serde(rename = "C", serialize_with = "serialize_rows")]
    pub c: DMatrix<f64>,
    /// Feed-through matrix.
    #[serde(rename = "D", serialize_with = "serialize_rows")]
    pub d: DMatrix<f64>,
}

/// The trim the models are taken about (SI, rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrimPoint {
    /// Airspeed, m/s.
    pub speed_m_s: f64,
    /// Altitude, m.
    pub altitude_m: f64,
    /// Angle of attack, rad.
    pub alpha_rad: f64,
    /// Pitch angle, rad.
    pub theta_rad: f64,
    /// Elevator, rad.
    pub elevator_rad: f64,
    /// Thrust, N.
    #[serde(rename = "thrust_N")]
    pub thrust_n: f64,
}

/// The exported document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StateSpaceExport {
    /// Aircraft name.
    pub aircraft: String,
    /// What the matrices are.
    pub description: String,
    /// The trim.
    pub trim: TrimPoint,
    /// Longitudinal model.
    pub longitudinal: NamedModel,
    /// Lateral-directional model.
    pub lateral: NamedModel,
}

/// The unit of a state, input or output by name (`engine…` states are the engine model's own
/// variables; the throttle input is newtons of thrust change for simple thrust, the throttle
/// fraction for an engine model).
fn unit_of(name: &str, engine_model: bool) -> &'static str {
    match name {
        "u" | "w" | "v" | "gust" | "crosswind" => "m/s",
        "p" | "q" | "r" => "rad/s",
        "theta" | "phi" | "psi" | "alpha" | "beta" | "elevator" | "aileron" | "rudder" => "rad",
        "n_z" => "g",
        "throttle" if engine_model => "throttle fraction",
        "throttle" => "N",
        _ => "engine model state",
    }
}

fn named(m: &StateSpace, engine_model: bool) -> NamedModel {
    let units = |list: &[String]| -> Vec<String> {
        list.iter()
            .map(|n| unit_of(n, engine_model).to_string())
            .collect()
    };
    NamedModel {
        states: m.states.clone(),
        inputs: m.inputs.clone(),
        outputs: m.outputs.clone(),
        units: Units {
            states: units(&m.states),
            inputs: units(&m.inputs),
            outputs: units(&m.outputs),
        },
        a: m.a.clone(),
        b: m.b.clone(),
        c: m.c.clone(),
        d: m.d.clone(),
    }
}

/// The export document of a linearization of `aircraft`.
pub fn state_space_export(aircraft: &Aircraft, lin: &Linearization) -> StateSpaceExport {
    let engine_model = matches!(aircraft.propulsion, Propulsion::Model(_));
    let t = &lin.trim;
    StateSpaceExport {
        aircraft: lin.aircraft.clone(),
        description: "continuous-time small-perturbation models about the level trim: \
                      dx/dt = A x + B u, y = C x + D u; perturbations from trim, SI units and \
                      radians (docs/linear.md)"
            .into(),
        trim: TrimPoint {
            speed_m_s: t.speed,
            altitude_m: t.altitude,
            alpha_rad: t.alpha,
            theta_rad: t.theta,
            elevator_rad: t.elevator,
            thrust_n: t.thrust,
        },
        longitudinal: named(&lin.longitudinal, engine_model),
        lateral: named(&lin.lateral, engine_model),
    }
}

/// Full-precision number (round-trips to the same f64).
fn num(x: f64) -> String {
    format!("{x:?}")
}

/// The document as text in `format`.
pub fn render(doc: &StateSpaceExport, format: StateSpaceFormat) -> Result<String> {
    match format {
        StateSpaceFormat::Json => serde_json::to_string_pretty(doc)
            .map(|s| s + "\n")
            .map_err(|e| Error::Numerical(format!("state-space JSON: {e}"))),
        StateSpaceFormat::Csv => Ok(csv_text(doc)),
        StateSpaceFormat::M => Ok(m_text(doc)),
    }
}

fn models(doc: &StateSpaceExport) -> [(&'static str, &NamedModel); 2] {
    [
        ("longitudinal", &doc.longitudinal),
        ("lateral", &doc.lateral),
    ]
}

/// (matrix name, matrix, row names and units, column names and units).
type Block<'a> = (
    &'static str,
    &'a DMatrix<f64>,
    (&'a [String], &'a [String]),
    (&'a [String], &'a [String]),
);

fn blocks(m: &NamedModel) -> [Block<'_>; 4] {
    let s = (&m.states[..], &m.units.states[..]);
    let i = (&m.inputs[..], &m.units.inputs[..]);
    let o = (&m.outputs[..], &m.units.outputs[..]);
    [
        ("A", &m.a, s, s),
        ("B", &m.b, s, i),
        ("C", &m.c, o, s),
        ("D", &m.d, o, i),
    ]
}

fn csv_text(doc: &StateSpaceExport) -> String {
    let mut s = String::from("model,matrix,row,row_unit,column,column_unit,value\n");
    for (model, m) in models(doc) {
        for (matrix, mat, (rows, row_units), (cols, col_units)) in blocks(m) {
            for (i, (row, row_unit)) in rows.iter().zip(row_units).enumerate() {
                for (j, (col, col_unit)) in cols.iter().zip(col_units).enumerate() {
                    let _ = writeln!(
                        s,
                        "{model},{matrix},{row},{row_unit},{col},{col_unit},{}",
                        num(mat[(i, j)])
                    );
                }
            }
        }
    }
    s
}

fn cell(list: &[String]) -> String {
    let quoted: Vec<String> = list
        .iter()
        .map(|s| format!("'{}'", s.replace('\'', "''")))
        .collect();
    format!("{{{}}}", quoted.join(", "))
}

fn m_matrix(mat: &DMatrix<f64>) -> String {
    if mat.nrows() == 0 || mat.ncols() == 0 {
        return format!("zeros({}, {})", mat.nrows(), mat.ncols());
    }
    let rows: Vec<String> = (0..mat.nrows())
        .map(|i| {
            (0..mat.ncols())
                .map(|j| num(mat[(i, j)]))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .collect();
    format!("[\n  {}\n]", rows.join(";\n  "))
}

fn m_text(doc: &StateSpaceExport) -> String {
    let t = &doc.trim;
    let mut s = format!(
        "% dynstab state-space export of '{}': {}.\n% Trim: V = {} m/s, h = {} m, alpha = {} rad, \
         theta = {} rad, elevator = {} rad, thrust = {} N.\n% With the control package: \
         sys = ss(longitudinal.A, longitudinal.B, longitudinal.C, longitudinal.D);\n",
        doc.aircraft.replace('\n', " "),
        doc.description,
        num(t.speed_m_s),
        num(t.altitude_m),
        num(t.alpha_rad),
        num(t.theta_rad),
        num(t.elevator_rad),
        num(t.thrust_n)
    );
    for (model, m) in models(doc) {
        let _ = writeln!(s, "\n{model} = struct();");
        for (matrix, mat, _, _) in blocks(m) {
            let _ = writeln!(s, "{model}.{matrix} = {};", m_matrix(mat));
        }
        for (field, list) in [
            ("states", &m.states),
            ("inputs", &m.inputs),
            ("outputs", &m.outputs),
            ("state_units", &m.units.states),
            ("input_units", &m.units.inputs),
            ("output_units", &m.units.outputs),
        ] {
            let _ = writeln!(s, "{model}.{field} = {};", cell(list));
        }
    }
    s
}
