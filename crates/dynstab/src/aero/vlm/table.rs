//! The derivative table: names, axes, control sign conventions, and the aircraft-file set.
//!
//! Names follow the aircraft file's `[aero]` keys: `COEF_VAR` with COEF one of CL, CD, CY, Cl,
//! Cm, Cn and VAR one of alpha, beta, p, q, r (per radian of α, β and of p̂ = pb/2V,
//! q̂ = qc/2V, r̂ = rb/2V) or a control (`de`, `da`, `dr` for controls named elevator, aileron,
//! rudder in any case, `dNAME` for any other), per radian of deflection.
//!
//! Body axes: moments about body x, y, z and rates p, q, r about them. Stability axes: body axes
//! rotated by α about y, so Cl_s = Cl cos α + Cn sin α, Cn_s = −Cl sin α + Cn cos α and
//! p_s = p cos α + r sin α, r_s = −p sin α + r cos α (Etkin & Reid, *Dynamics of Flight*, §4.6).
//! CL, CD are in stability axes and CY along y in both tables.

use super::Analysis;
use crate::aero::LinearDerivatives;
use crate::geometry::lattice::{Lattice, Vec3};

/// Coefficient names in table order.
pub const COEFFICIENTS: [&str; 6] = ["CL", "CD", "CY", "Cl", "Cm", "Cn"];
/// State variable names in table order (controls follow).
pub const STATES: [&str; 5] = ["alpha", "beta", "p", "q", "r"];

/// The name suffix of a control: `de`, `da`, `dr` for elevator, aileron, rudder (any case),
/// else `d` + the name.
pub fn control_suffix(name: &str) -> String {
    match name.to_ascii_lowercase().as_str() {
        "elevator" => "de".into(),
        "aileron" => "da".into(),
        "rudder" => "dr".into(),
        _ => format!("d{name}"),
    }
}

/// A force or moment coefficient of the table (the names of the literature: `Cl` is the
/// rolling moment, `CL` the lift).
#[allow(clippy::upper_case_acronyms)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Coefficient {
    /// Lift (stability axes).
    CL,
    /// Drag (stability axes; induced, Trefftz plane, plus the strips' profile drag where
    /// sections carry a polar).
    CD,
    /// Side force (body y).
    CY,
    /// Rolling moment (reference length b).
    Cl,
    /// Pitching moment (reference length c).
    Cm,
    /// Yawing moment (reference length b).
    Cn,
}

impl Coefficient {
    /// Every coefficient in table order.
    pub const ALL: [Coefficient; 6] = [
        Coefficient::CL,
        Coefficient::CD,
        Coefficient::CY,
        Coefficient::Cl,
        Coefficient::Cm,
        Coefficient::Cn,
    ];

    /// The name, as in [`COEFFICIENTS`].
    pub fn name(self) -> &'static str {
        COEFFICIENTS[self as usize]
    }

    /// The coefficient of a name in [`COEFFICIENTS`] (case-sensitive).
    pub fn from_name(name: &str) -> Option<Coefficient> {
        COEFFICIENTS
            .iter()
            .position(|c| *c == name)
            .map(|i| Coefficient::ALL[i])
    }
}

/// A state variable of the table: α, β (per radian) and the nondimensional rates
/// p̂ = pb/2V, q̂ = qc/2V, r̂ = rb/2V.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum State {
    /// Angle of attack α.
    Alpha,
    /// Sideslip β.
    Beta,
    /// Roll rate p̂.
    P,
    /// Pitch rate q̂.
    Q,
    /// Yaw rate r̂.
    R,
}

impl State {
    /// Every state in table order.
    pub const ALL: [State; 5] = [State::Alpha, State::Beta, State::P, State::Q, State::R];

    /// The name, as in [`STATES`].
    pub fn name(self) -> &'static str {
        STATES[self as usize]
    }
}

/// What a derivative is taken with respect to: a state or a control (by its name suffix, see
/// [`control_suffix`]).
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Variable {
    /// A state variable.
    State(State),
    /// A control deflection, per radian, by suffix (`de`, `da`, `dr`, `dNAME`).
    Control(String),
}

impl Variable {
    /// The name in derivative names (`alpha`, ..., `de`).
    pub fn name(&self) -> &str {
        match self {
            Variable::State(s) => s.name(),
            Variable::Control(suffix) => suffix,
        }
    }

    /// The variable of a name: a state name, else a control suffix.
    pub fn from_name(name: &str) -> Variable {
        match STATES.iter().position(|s| *s == name) {
            Some(i) => Variable::State(State::ALL[i]),
            None => Variable::Control(name.to_string()),
        }
    }
}

/// A derivative's name: coefficient and variable, printed `COEF_VAR` (`Cm_alpha`, `Cl_da`).
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct DerivativeName {
    /// The differentiated coefficient.
    pub coefficient: Coefficient,
    /// The variable it is differentiated by.
    pub variable: Variable,
}

impl DerivativeName {
    /// Parses `COEF_VAR`; `None` when COEF is not a coefficient of the table or VAR is empty.
    pub fn parse(name: &str) -> Option<DerivativeName> {
        let (coef, var) = name.split_once('_')?;
        if var.is_empty() {
            return None;
        }
        Some(DerivativeName {
            coefficient: Coefficient::from_name(coef)?,
            variable: Variable::from_name(var),
        })
    }
}

impl std::fmt::Display for DerivativeName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}_{}", self.coefficient.name(), self.variable.name())
    }
}

/// The derivatives of every coefficient with respect to every state and control.
///
/// State derivatives are always present (the lookup by [`State`] is total); control
/// derivatives exist for the controls of the lattice. Lookups by name or by a control return
/// `None` for a derivative the table does not hold, never a placeholder value.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DerivativeTable {
    /// `states[state][coefficient]`.
    states: [[f64; 6]; 5],
    /// Per control suffix, by coefficient.
    controls: Vec<(String, [f64; 6])>,
}

impl DerivativeTable {
    /// ∂coefficient/∂state.
    pub fn state(&self, coefficient: Coefficient, state: State) -> f64 {
        self.states[state as usize][coefficient as usize]
    }

    /// ∂coefficient/∂control for the control with name suffix `suffix`, if present.
    pub fn control(&self, coefficient: Coefficient, suffix: &str) -> Option<f64> {
        self.controls
            .iter()
            .find(|(s, _)| s == suffix)
            .map(|(_, v)| v[coefficient as usize])
    }

    /// A derivative by coefficient and variable, if present.
    pub fn derivative(&self, coefficient: Coefficient, variable: &Variable) -> Option<f64> {
        match variable {
            Variable::State(s) => Some(self.state(coefficient, *s)),
            Variable::Control(suffix) => self.control(coefficient, suffix),
        }
    }

    /// A derivative by its typed name, if present.
    pub fn value(&self, name: &DerivativeName) -> Option<f64> {
        self.derivative(name.coefficient, &name.variable)
    }

    /// A derivative by its printed name (`Cm_alpha`), if present.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.value(&DerivativeName::parse(name)?)
    }

    /// The variables in table order: the states, then the controls.
    pub fn variables(&self) -> Vec<Variable> {
        State::ALL
            .into_iter()
            .map(Variable::State)
            .chain(
                self.controls
                    .iter()
                    .map(|(s, _)| Variable::Control(s.clone())),
            )
            .collect()
    }

    /// Every entry, variable by variable (states, then controls), coefficients in table order.
    pub fn entries(&self) -> Vec<(DerivativeName, f64)> {
        let mut out = Vec::with_capacity(6 * (5 + self.controls.len()));
        for variable in self.variables() {
            for coefficient in Coefficient::ALL {
                if let Some(v) = self.derivative(coefficient, &variable) {
                    out.push((
                        DerivativeName {
                            coefficient,
                            variable: variable.clone(),
                        },
                        v,
                    ));
                }
            }
        }
        out
    }

    /// Sets the derivatives of every coefficient (in table order) by `variable`; a control
    /// already present is replaced.
    fn set(&mut self, variable: &Variable, values: [f64; 6]) {
        match variable {
            Variable::State(s) => self.states[*s as usize] = values,
            Variable::Control(suffix) => {
                match self.controls.iter_mut().find(|(s, _)| s == suffix) {
                    Some(e) => e.1 = values,
                    None => self.controls.push((suffix.clone(), values)),
                }
            }
        }
    }
}

/// Raw sums from the solver: coefficients and their derivatives per unit state
/// (u, v, w, p, q, r at V = 1, then each control).
pub struct RawDerivatives {
    /// α, rad.
    pub alpha: f64,
    /// β, rad.
    pub beta: f64,
    /// Force coefficient vector F/(q̄S), body axes.
    pub force: Vec3,
    /// Moment about the reference point, ρ = V = 1.
    pub moment: Vec3,
    /// ∂(F/q̄S)/∂s per unit state.
    pub d_force: Vec<Vec3>,
    /// ∂M/∂s per unit state.
    pub d_moment: Vec<Vec3>,
    /// Trefftz-plane CDi.
    pub drag: f64,
    /// ∂CDi/∂s per unit state.
    pub d_drag: Vec<f64>,
    /// q̄S at ρ = V = 1.
    pub q_s: f64,
    /// Reference span.
    pub span: f64,
    /// Reference chord.
    pub chord: f64,
    /// Body rates of the state (p, q, r at V = 1, geometry units): the α-derivatives hold the
    /// stability-axis rates fixed, as AVL's do, so a nonzero p or r turns with α (zero in a
    /// plain analysis).
    pub body_rates: Vec3,
    /// Profile drag of the strip polars along the free stream (AVL's CDvis), `None` without
    /// polars. Its fixed-axes stability-axis drag derivatives are already in `d_drag`.
    pub profile_drag: Option<f64>,
    /// Stability-axis lift coefficient of the profile forces, X sin α − Z cos α: the turning of
    /// the drag axis with α adds it to CD_alpha (AVL's CDTOT_A).
    pub profile_lift: f64,
}

impl RawDerivatives {
    fn moment_coefficients(&self, m: &Vec3) -> [f64; 3] {
        [
            m.x / (self.q_s * self.span),
            m.y / (self.q_s * self.chord),
            m.z / (self.q_s * self.span),
        ]
    }

    /// Totals at the condition.
    pub fn totals(&self) -> super::Totals {
        let (ca, sa) = (self.alpha.cos(), self.alpha.sin());
        let m = self.moment_coefficients(&self.moment);
        super::Totals {
            CL: self.force.x * sa - self.force.z * ca,
            CDi: self.drag,
            CDv: self.profile_drag,
            CY: self.force.y,
            Cl: m[0],
            Cm: m[1],
            Cn: m[2],
        }
    }

    /// The body-axis table. `senses` multiplies each control's derivatives (+1 or −1) to map a
    /// file's deflection sign onto dynstab's convention.
    pub fn body_table(&self, suffixes: &[String], senses: &[f64]) -> DerivativeTable {
        let (ca, sa) = (self.alpha.cos(), self.alpha.sin());
        let (cb, sb) = (self.beta.cos(), self.beta.sin());
        // Chain rule from unit states to the table's variables:
        // (u, v, w) = (cos α cos β, sin β, sin α cos β); p = 2V p̂/b, q = 2V q̂/c, r = 2V r̂/b.
        // At fixed stability-axis rates p_s, r_s, the body rates p = p_s cos α − r_s sin α,
        // r = p_s sin α + r_s cos α turn with α: ∂p/∂α = −r, ∂r/∂α = p.
        let w = &self.body_rates;
        let mut weights: Vec<Vec<(usize, f64)>> = vec![
            vec![(0, -sa * cb), (2, ca * cb), (3, -w.z), (5, w.x)],
            vec![(0, -ca * sb), (1, cb), (2, -sa * sb)],
            vec![(3, 2.0 / self.span)],
            vec![(4, 2.0 / self.chord)],
            vec![(5, 2.0 / self.span)],
        ];
        for (i, s) in senses.iter().enumerate() {
            weights.push(vec![(6 + i, *s)]);
        }
        let near_cd = -(self.force.x * ca + self.force.z * sa);
        let mut t = DerivativeTable::default();
        for (vi, w) in weights.iter().enumerate() {
            let var = if vi < 5 {
                Variable::State(State::ALL[vi])
            } else {
                Variable::Control(suffixes[vi - 5].clone())
            };
            let mut df = Vec3::zeros();
            let mut dm = Vec3::zeros();
            let mut dd = 0.0;
            for &(c, k) in w {
                df += self.d_force[c] * k;
                dm += self.d_moment[c] * k;
                dd += self.d_drag[c] * k;
            }
            // CL = X sin α − Z cos α; its α-derivative also turns the axes: + (X cos α + Z sin α)
            // = −CD (near-field).
            let mut dcl = df.x * sa - df.z * ca;
            if vi == 0 {
                dcl -= near_cd;
                dd += self.profile_lift;
            }
            let m = self.moment_coefficients(&dm);
            t.set(&var, [dcl, dd, df.y, m[0], m[1], m[2]]);
        }
        t
    }
}

/// The stability-axis table from the body-axis table at angle of attack `alpha`.
pub fn stability_table(body: &DerivativeTable, alpha: f64) -> DerivativeTable {
    use Coefficient::{Cl, Cn};
    let (ca, sa) = (alpha.cos(), alpha.sin());
    let mut t = DerivativeTable::default();
    // Step 1: rates about stability axes, ∂/∂p_s = cos α ∂/∂p + sin α ∂/∂r,
    // ∂/∂r_s = −sin α ∂/∂p + cos α ∂/∂r (p̂ and r̂ share the reference length b).
    let d = |coef: Coefficient, var: &Variable| -> f64 {
        let p = body.state(coef, State::P);
        let r = body.state(coef, State::R);
        match var {
            Variable::State(State::P) => ca * p + sa * r,
            Variable::State(State::R) => -sa * p + ca * r,
            // A variable of `body.variables()`: always present.
            other => body.derivative(coef, other).unwrap_or_default(),
        }
    };
    for var in body.variables() {
        let mut values = [0.0; 6];
        for coef in Coefficient::ALL {
            // Step 2: moments about stability axes.
            values[coef as usize] = match coef {
                Cl => ca * d(Cl, &var) + sa * d(Cn, &var),
                Cn => -sa * d(Cl, &var) + ca * d(Cn, &var),
                _ => d(coef, &var),
            };
        }
        t.set(&var, values);
    }
    t
}

/// +1 or −1: the sign that maps a control's positive deflection (as the geometry defines it)
/// onto dynstab's convention for the controls named elevator (trailing edge down), aileron
/// (right trailing edge down) and rudder (trailing edge left). Other controls keep the file's
/// sign. The test is geometric: a trailing-edge-down rotation is a positive rotation about body
/// +y, a trailing-edge-left one about body +z.
pub fn control_sense(
    lattice: &Lattice,
    control: usize,
    name: &str,
    notes: &mut Vec<String>,
) -> f64 {
    let lower = name.to_ascii_lowercase();
    let (mut s, mut mag) = (0.0, 0.0);
    for p in &lattice.panels {
        for e in p.controls.iter().filter(|e| e.control == control) {
            let side = if p.control_point.y >= 0.0 { 1.0 } else { -1.0 };
            let component = match lower.as_str() {
                "elevator" => e.rotation.y,
                "aileron" => e.rotation.y * side,
                "rudder" => e.rotation.z,
                _ => return 1.0,
            };
            s += p.area * component;
            mag += p.area * e.rotation.norm();
        }
    }
    let rule = match lower.as_str() {
        "elevator" => "trailing edge down",
        "aileron" => "right trailing edge down",
        "rudder" => "trailing edge left",
        _ => return 1.0,
    };
    if mag == 0.0 {
        notes.push(format!("control '{name}' moves no panel"));
        return 1.0;
    }
    if s.abs() < 1e-6 * mag {
        notes.push(format!(
            "control '{name}': its deflection has no {rule} component; derivatives keep the file's sign"
        ));
        1.0
    } else if s < 0.0 {
        notes.push(format!(
            "control '{name}': a positive deflection in the file is opposite to dynstab's ({rule} positive); its derivatives are reported per dynstab's sign (multiplied by −1)"
        ));
        -1.0
    } else {
        1.0
    }
}

impl Analysis {
    /// The aircraft file's `[aero]` set from the body-axis table: CL0 and Cm0 extrapolated
    /// linearly to α = 0, CD0 = CDp plus the strip polars' profile drag CDv at the condition,
    /// the induced-drag polar CD = CD0 + CL²/(π e AR) from the span efficiency (then CD_alpha
    /// and CD_de are left out, as the file allows one drag model only; without a valid e the linear drag terms are written instead), zeros for what a
    /// steady lattice cannot give (α̇ and speed derivatives).
    pub fn linear_derivatives(&self) -> LinearDerivatives {
        let t = &self.body_axes;
        // State derivatives are always in the table; an absent control contributes nothing.
        let g = |n: &str| t.get(n).unwrap_or(0.0);
        let a = self.condition.alpha;
        let ar = self.reference.span * self.reference.span / self.reference.area;
        let polar = self.span_efficiency.is_finite() && self.span_efficiency > 0.0;
        LinearDerivatives {
            CL0: self.totals.CL - g("CL_alpha") * a,
            CL_alpha: g("CL_alpha"),
            CL_q: g("CL_q"),
            CL_de: g("CL_de"),
            // The strips' profile drag at this condition (CDCL polars) joins the header's CDp.
            CD0: self.cd_profile + self.totals.CDv.unwrap_or(0.0),
            oswald: polar.then_some(self.span_efficiency),
            aspect_ratio: polar.then_some(ar),
            // The aircraft file takes either the polar or the linear drag terms, not both.
            CD_alpha: if polar { 0.0 } else { g("CD_alpha") },
            CD_de: if polar { 0.0 } else { g("CD_de") },
            Cm0: self.totals.Cm - g("Cm_alpha") * a,
            Cm_alpha: g("Cm_alpha"),
            Cm_q: g("Cm_q"),
            Cm_de: g("Cm_de"),
            // The header's CDp acts along the free stream, as AVL applies CDoref (`AERO`:
            // CYTOT += CDREF·VINF(2)·|V|): in sideslip a body side force −CDp sin β, which the
            // aircraft model's drag (in the stability x–z plane) does not carry. The CDCL
            // profile force is along the local velocity and already in the lattice's CY.
            CY_beta: g("CY_beta") - self.cd_profile,
            CY_p: g("CY_p"),
            CY_r: g("CY_r"),
            CY_da: g("CY_da"),
            CY_dr: g("CY_dr"),
            Cl_beta: g("Cl_beta"),
            Cl_p: g("Cl_p"),
            Cl_r: g("Cl_r"),
            Cl_da: g("Cl_da"),
            Cl_dr: g("Cl_dr"),
            Cn_beta: g("Cn_beta"),
            Cn_p: g("Cn_p"),
            Cn_r: g("Cn_r"),
            Cn_da: g("Cn_da"),
            Cn_dr: g("Cn_dr"),
            ..LinearDerivatives::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> DerivativeTable {
        let mut t = DerivativeTable::default();
        for (i, s) in State::ALL.into_iter().enumerate() {
            let base = 10.0 * i as f64;
            t.set(
                &Variable::State(s),
                [
                    base,
                    base + 1.0,
                    base + 2.0,
                    base + 3.0,
                    base + 4.0,
                    base + 5.0,
                ],
            );
        }
        t.set(&Variable::Control("de".into()), [0.5; 6]);
        t
    }

    #[test]
    fn names_round_trip_and_misses_are_none() {
        let t = sample();
        for (name, v) in t.entries() {
            let printed = name.to_string();
            assert_eq!(DerivativeName::parse(&printed), Some(name.clone()));
            assert_eq!(t.get(&printed), Some(v));
        }
        assert_eq!(t.entries().len(), 6 * 6);
        assert_eq!(t.get("Cm_q"), Some(34.0));
        assert_eq!(t.get("Cl_de"), Some(0.5));
        // An absent control, an unknown coefficient, a malformed name: None, never NaN.
        assert_eq!(t.get("Cl_da"), None);
        assert_eq!(t.get("Cx_alpha"), None);
        assert_eq!(t.get("CL"), None);
        assert_eq!(t.get("CL_"), None);
        assert_eq!(t.control(Coefficient::Cn, "dr"), None);
    }

    #[test]
    fn stability_axes_rotate_rates_and_moments() {
        // At α the lateral block is R·D·Rᵀ with R the rotation by α about y (Etkin & Reid §4.6):
        // check Cl_p_s and Cn_r_s against the rotation written out, and that α-independent
        // rows (CL, Cm by q) are untouched.
        let t = sample();
        let a = 0.3f64;
        let s = stability_table(&t, a);
        let (c, sn) = (a.cos(), a.sin());
        let b = |coef, st| t.state(coef, st);
        let d = |coef, st| match st {
            State::P => c * b(coef, State::P) + sn * b(coef, State::R),
            _ => -sn * b(coef, State::P) + c * b(coef, State::R),
        };
        let clp = c * d(Coefficient::Cl, State::P) + sn * d(Coefficient::Cn, State::P);
        let cnr = -sn * d(Coefficient::Cl, State::R) + c * d(Coefficient::Cn, State::R);
        assert!((s.state(Coefficient::Cl, State::P) - clp).abs() < 1e-12);
        assert!((s.state(Coefficient::Cn, State::R) - cnr).abs() < 1e-12);
        assert_eq!(
            s.state(Coefficient::Cm, State::Q),
            t.state(Coefficient::Cm, State::Q)
        );
        assert_eq!(s.control(Coefficient::CL, "de"), Some(0.5));
        // At α = 0 the two tables are the same.
        assert_eq!(stability_table(&t, 0.0), t);
    }
}
