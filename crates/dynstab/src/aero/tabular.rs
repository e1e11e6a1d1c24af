//! Nonlinear tabular aerodynamics: coefficients as sums of multilinear-interpolated tables,
//! built up the way DATCOM, wind-tunnel and JSBSim data come — base tables, control
//! increments and damping tables, e.g.
//!
//!   CL = CL_base(α, M) + ΔCL_δe(α, δe) + CL_q(α)·q̂ + CL_α̇(α)·α̇̂,
//!
//! and the same for CD, CY, Cl, Cm, Cn. Each [`TableTerm`] names its coefficient, the variables
//! it is tabulated over (α, β, Mach, û, δe, δa, δr), and an optional multiplier (p̂, q̂, r̂ or α̇̂).
//! The file format is `[aero] model = "tabular"` (docs/aircraft-format.md).
//!
//! Out-of-table inputs: the edge value is held (each variable clamped to its breakpoint range)
//! and the first time a table is left, one warning naming the table and the input is written to
//! standard error; [`TabularAero::out_of_range_tables`] lists every table that has been left.

use std::str::FromStr;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

use super::{AeroEvaluation, AeroInput, AeroModel, Coefficients};
use crate::error::{Error, Result};
use crate::numerics::interp::{Grid, MAX_AXES};

/// Which coefficient a table contributes to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coefficient {
    /// CL (stability axes).
    Lift,
    /// CD (stability axes).
    Drag,
    /// CY (body y).
    Side,
    /// Cl (rolling moment).
    Roll,
    /// Cm (pitching moment).
    Pitch,
    /// Cn (yawing moment).
    Yaw,
}

impl FromStr for Coefficient {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Ok(match s {
            "CL" => Coefficient::Lift,
            "CD" => Coefficient::Drag,
            "CY" => Coefficient::Side,
            "Cl" => Coefficient::Roll,
            "Cm" => Coefficient::Pitch,
            "Cn" => Coefficient::Yaw,
            other => {
                return Err(Error::InvalidInput(format!(
                    "unknown coefficient '{other}' (expected CL, CD, CY, Cl, Cm or Cn)"
                )));
            }
        })
    }
}

impl Coefficient {
    /// The file's name of the coefficient.
    pub fn name(self) -> &'static str {
        match self {
            Coefficient::Lift => "CL",
            Coefficient::Drag => "CD",
            Coefficient::Side => "CY",
            Coefficient::Roll => "Cl",
            Coefficient::Pitch => "Cm",
            Coefficient::Yaw => "Cn",
        }
    }

    fn slot(self, c: &mut Coefficients) -> &mut f64 {
        match self {
            Coefficient::Lift => &mut c.lift,
            Coefficient::Drag => &mut c.drag,
            Coefficient::Side => &mut c.side,
            Coefficient::Roll => &mut c.roll,
            Coefficient::Pitch => &mut c.pitch,
            Coefficient::Yaw => &mut c.yaw,
        }
    }
}

/// An independent variable of a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variable {
    /// Angle of attack α, rad.
    Alpha,
    /// Sideslip β, rad.
    Beta,
    /// Mach number.
    Mach,
    /// û = (V − V0)/V0.
    UHat,
    /// Elevator δe, rad.
    Elevator,
    /// Aileron δa, rad.
    Aileron,
    /// Rudder δr, rad.
    Rudder,
}

impl FromStr for Variable {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Ok(match s {
            "alpha" => Variable::Alpha,
            "beta" => Variable::Beta,
            "mach" => Variable::Mach,
            "u_hat" => Variable::UHat,
            "elevator" => Variable::Elevator,
            "aileron" => Variable::Aileron,
            "rudder" => Variable::Rudder,
            other => {
                return Err(Error::InvalidInput(format!(
                    "unknown table variable '{other}' (expected alpha, beta, mach, u_hat, \
                     elevator, aileron or rudder)"
                )));
            }
        })
    }
}

impl Variable {
    /// The file's name of the variable.
    pub fn name(self) -> &'static str {
        match self {
            Variable::Alpha => "alpha",
            Variable::Beta => "beta",
            Variable::Mach => "mach",
            Variable::UHat => "u_hat",
            Variable::Elevator => "elevator",
            Variable::Aileron => "aileron",
            Variable::Rudder => "rudder",
        }
    }

    /// Whether the variable is an angle (its breakpoints follow the file's angle unit).
    pub fn is_angle(self) -> bool {
        !matches!(self, Variable::Mach | Variable::UHat)
    }

    #[inline]
    fn value(self, x: &AeroInput) -> f64 {
        match self {
            Variable::Alpha => x.alpha,
            Variable::Beta => x.beta,
            Variable::Mach => x.mach,
            Variable::UHat => x.u_hat,
            Variable::Elevator => x.controls.elevator,
            Variable::Aileron => x.controls.aileron,
            Variable::Rudder => x.controls.rudder,
        }
    }
}

/// What a table's value is multiplied by before it is added to its coefficient.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Multiplier {
    /// Nothing: a base table or an increment.
    #[default]
    One,
    /// p̂ = pb/2V (a roll-damping table).
    PHat,
    /// q̂ = qc/2V.
    QHat,
    /// r̂ = rb/2V.
    RHat,
    /// α̇̂ = α̇c/2V (kept separate: the equations of motion solve for α̇ exactly).
    AlphadotHat,
}

impl FromStr for Multiplier {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Ok(match s {
            "one" => Multiplier::One,
            "p_hat" => Multiplier::PHat,
            "q_hat" => Multiplier::QHat,
            "r_hat" => Multiplier::RHat,
            "alphadot_hat" => Multiplier::AlphadotHat,
            other => {
                return Err(Error::InvalidInput(format!(
                    "unknown multiplier '{other}' (expected p_hat, q_hat, r_hat or alphadot_hat)"
                )));
            }
        })
    }
}

impl Multiplier {
    /// The file's name of the multiplier.
    pub fn name(self) -> &'static str {
        match self {
            Multiplier::One => "one",
            Multiplier::PHat => "p_hat",
            Multiplier::QHat => "q_hat",
            Multiplier::RHat => "r_hat",
            Multiplier::AlphadotHat => "alphadot_hat",
        }
    }
}

/// One table: its contribution is `multiplier · table(variables)` to `coefficient`.
#[derive(Debug, Clone, PartialEq)]
pub struct TableTerm {
    /// Label used in errors and warnings (e.g. "aero.table[3] (Cm over alpha, elevator)").
    pub name: String,
    /// The coefficient it adds to.
    pub coefficient: Coefficient,
    /// The variables, one per grid axis, in order (breakpoints in SI: rad, Mach, û).
    pub variables: Vec<Variable>,
    /// The multiplier.
    pub multiplier: Multiplier,
    /// The values.
    pub grid: Grid,
}

impl TableTerm {
    /// A term, checking that the grid has one axis per variable and no variable repeats.
    pub fn new(
        name: impl Into<String>,
        coefficient: Coefficient,
        variables: Vec<Variable>,
        multiplier: Multiplier,
        grid: Grid,
    ) -> Result<TableTerm> {
        let name = name.into();
        if grid.dimension() != variables.len() {
            return Err(Error::InvalidInput(format!(
                "{name}: {} variables but a {}-dimensional table",
                variables.len(),
                grid.dimension()
            )));
        }
        for (i, v) in variables.iter().enumerate() {
            if variables[..i].contains(v) {
                return Err(Error::InvalidInput(format!(
                    "{name}: variable '{}' is listed twice",
                    v.name()
                )));
            }
        }
        Ok(TableTerm {
            name,
            coefficient,
            variables,
            multiplier,
            grid,
        })
    }
}

/// The tabular model: a list of terms summed per coefficient.
#[derive(Debug)]
pub struct TabularAero {
    terms: Vec<TableTerm>,
    /// One flag per term: set when that table was first left (the warning is printed then).
    left: Vec<AtomicBool>,
    /// Description of the first excursion of each table that was left.
    excursions: Mutex<Vec<String>>,
}

impl PartialEq for TabularAero {
    fn eq(&self, other: &Self) -> bool {
        self.terms == other.terms
    }
}

impl TabularAero {
    /// A model from its terms (at least one; every grid already validated).
    pub fn new(terms: Vec<TableTerm>) -> Result<TabularAero> {
        if terms.is_empty() {
            return Err(Error::InvalidInput(
                "aero: a tabular model needs at least one [[aero.table]]".into(),
            ));
        }
        if terms.iter().any(|t| t.variables.len() > MAX_AXES) {
            return Err(Error::InvalidInput(format!(
                "aero: a table may have at most {MAX_AXES} variables"
            )));
        }
        let left = terms.iter().map(|_| AtomicBool::new(false)).collect();
        Ok(TabularAero {
            terms,
            left,
            excursions: Mutex::new(Vec::new()),
        })
    }

    /// The terms.
    pub fn terms(&self) -> &[TableTerm] {
        &self.terms
    }

    /// The tables that have been evaluated outside their breakpoints so far, each with the
    /// first input that left it.
    pub fn out_of_range_tables(&self) -> Vec<String> {
        match self.excursions.lock() {
            Ok(list) => list.clone(),
            Err(poisoned) => poisoned.into_inner().clone(),
        }
    }

    #[cold]
    fn note_excursion(&self, i: usize, point: &[f64]) {
        if self.left[i].swap(true, Ordering::Relaxed) {
            return;
        }
        let term = &self.terms[i];
        let inputs: Vec<String> = term
            .variables
            .iter()
            .zip(point)
            .map(|(v, x)| format!("{} = {x}", v.name()))
            .collect();
        let message = format!(
            "{}: input outside the table ({}); holding the edge value",
            term.name,
            inputs.join(", ")
        );
        eprintln!("warning: {message} (reported once per table)");
        match self.excursions.lock() {
            Ok(mut list) => list.push(message),
            Err(poisoned) => poisoned.into_inner().push(message),
        }
    }
}

impl AeroModel for TabularAero {
    fn evaluate(&self, input: &AeroInput) -> AeroEvaluation {
        let mut out = AeroEvaluation::default();
        for (i, term) in self.terms.iter().enumerate() {
            let mut point = [0.0; MAX_AXES];
            let n = term.variables.len();
            for (k, v) in term.variables.iter().enumerate() {
                point[k] = v.value(input);
            }
            let r = term.grid.interpolate(&point[..n]);
            if r.clamped && !self.left[i].load(Ordering::Relaxed) {
                self.note_excursion(i, &point[..n]);
            }
            let (target, factor) = match term.multiplier {
                Multiplier::One => (&mut out.base, 1.0),
                Multiplier::PHat => (&mut out.base, input.p_hat),
                Multiplier::QHat => (&mut out.base, input.q_hat),
                Multiplier::RHat => (&mut out.base, input.r_hat),
                Multiplier::AlphadotHat => (&mut out.per_alphadot_hat, 1.0),
            };
            *term.coefficient.slot(target) += factor * r.value;
        }
        out
    }
}
