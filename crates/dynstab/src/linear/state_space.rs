//! Continuous-time linear state-space models ẋ = A x + B u, y = C x + D u with named states,
//! inputs and outputs (units in the names' documentation, see `docs/linear.md`).

use nalgebra::DMatrix;
use serde::Serialize;

use crate::error::Error;

type Result<T> = crate::error::Result<T>;

/// A named continuous-time state-space model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StateSpace {
    /// State matrix A (n × n).
    #[serde(serialize_with = "serialize_rows")]
    pub a: DMatrix<f64>,
    /// Input matrix B (n × m).
    #[serde(serialize_with = "serialize_rows")]
    pub b: DMatrix<f64>,
    /// Output matrix C (p × n).
    #[serde(serialize_with = "serialize_rows")]
    pub c: DMatrix<f64>,
    /// Feed-through matrix D (p × m).
    #[serde(serialize_with = "serialize_rows")]
    pub d: DMatrix<f64>,
    /// State names, in order.
    pub states: Vec<String>,
    /// Input names, in order.
    pub inputs: Vec<String>,
    /// Output names, in order.
    pub outputs: Vec<String>,
}

/// One input-to-output channel of a [`StateSpace`]: A, the input column b, the output row c and
/// the scalar feed-through d.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Siso {
    /// State matrix.
    #[serde(serialize_with = "serialize_rows")]
    pub a: DMatrix<f64>,
    /// Input column (n).
    pub b: Vec<f64>,
    /// Output row (n).
    pub c: Vec<f64>,
    /// Feed-through.
    pub d: f64,
    /// Input name.
    pub input: String,
    /// Output name.
    pub output: String,
}

/// Serialises a matrix as an array of rows.
pub fn serialize_rows<S: serde::Serializer>(
    m: &DMatrix<f64>,
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(m.nrows()))?;
    for i in 0..m.nrows() {
        let row: Vec<f64> = m.row(i).iter().copied().collect();
        seq.serialize_element(&row)?;
    }
    seq.end()
}

fn names(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

impl StateSpace {
    /// Builds a model, checking that the dimensions agree and every entry is finite.
    pub fn new(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
        states: &[&str],
        inputs: &[&str],
        outputs: &[&str],
    ) -> Result<StateSpace> {
        let (n, m, p) = (states.len(), inputs.len(), outputs.len());
        let ok = a.shape() == (n, n)
            && b.shape() == (n, m)
            && c.shape() == (p, n)
            && d.shape() == (p, m);
        if !ok {
            return Err(Error::InvalidInput(format!(
                "state-space dimensions disagree: A {:?}, B {:?}, C {:?}, D {:?} for {n} states, \
                 {m} inputs, {p} outputs",
                a.shape(),
                b.shape(),
                c.shape(),
                d.shape()
            )));
        }
        for (name, mat) in [("A", &a), ("B", &b), ("C", &c), ("D", &d)] {
            if mat.iter().any(|v| !v.is_finite()) {
                return Err(Error::Numerical(format!(
                    "state-space matrix {name} has a non-finite entry"
                )));
            }
        }
        Ok(StateSpace {
            a,
            b,
            c,
            d,
            states: names(states),
            inputs: names(inputs),
            outputs: names(outputs),
        })
    }

    /// Number of states.
    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// Index of a state by name.
    pub fn state_index(&self, name: &str) -> Option<usize> {
        self.states.iter().position(|s| s == name)
    }

    /// Index of an input by name.
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|s| s == name)
    }

    /// Index of an output by name.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|s| s == name)
    }

    /// The channel from input `input` to output `output`.
    pub fn siso(&self, input: &str, output: &str) -> Result<Siso> {
        let j = self.input_index(input).ok_or_else(|| {
            Error::InvalidInput(format!(
                "unknown input '{input}' (this model has: {})",
                self.inputs.join(", ")
            ))
        })?;
        let i = self.output_index(output).ok_or_else(|| {
            Error::InvalidInput(format!(
                "unknown output '{output}' (this model has: {})",
                self.outputs.join(", ")
            ))
        })?;
        Ok(Siso {
            a: self.a.clone(),
            b: self.b.column(j).iter().copied().collect(),
            c: self.c.row(i).iter().copied().collect(),
            d: self.d[(i, j)],
            input: input.to_string(),
            output: output.to_string(),
        })
    }

    /// The sub-model on the listed states (rows and columns of A, rows of B, columns of C).
    /// Outputs are kept; only meaningful when the dropped states do not feed the kept ones.
    pub fn sub_states(&self, keep: &[&str]) -> Result<StateSpace> {
        let idx: Vec<usize> = keep
            .iter()
            .map(|s| {
                self.state_index(s)
                    .ok_or_else(|| Error::InvalidInput(format!("unknown state '{s}'")))
            })
            .collect::<Result<_>>()?;
        let n = idx.len();
        let a = DMatrix::from_fn(n, n, |r, c| self.a[(idx[r], idx[c])]);
        let b = DMatrix::from_fn(n, self.inputs.len(), |r, c| self.b[(idx[r], c)]);
        let c = DMatrix::from_fn(self.outputs.len(), n, |r, c| self.c[(r, idx[c])]);
        let inputs: Vec<&str> = self.inputs.iter().map(String::as_str).collect();
        let outputs: Vec<&str> = self.outputs.iter().map(String::as_str).collect();
        StateSpace::new(a, b, c, self.d.clone(), keep, &inputs, &outputs)
    }
}

impl Siso {
    /// Number of states.
    pub fn order(&self) -> usize {
        self.b.len()
    }
}
