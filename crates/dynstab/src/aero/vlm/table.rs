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

/// An ordered table of named derivatives.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DerivativeTable {
    entries: Vec<(String, f64)>,
}

impl DerivativeTable {
    /// All entries in order.
    pub fn entries(&self) -> &[(String, f64)] {
        &self.entries
    }

    /// A derivative by name, if present.
    pub fn value(&self, name: &str) -> Option<f64> {
        self.entries
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| *v)
    }

    /// A derivative by name; NaN if the table has no such entry (e.g. an absent control).
    pub fn get(&self, name: &str) -> f64 {
        self.value(name).unwrap_or(f64::NAN)
    }

    fn set(&mut self, name: String, v: f64) {
        match self.entries.iter_mut().find(|(n, _)| *n == name) {
            Some(e) => e.1 = v,
            None => self.entries.push((name, v)),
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
        let mut weights: Vec<Vec<(usize, f64)>> = vec![
            vec![(0, -sa * cb), (2, ca * cb)],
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
                STATES[vi].to_string()
            } else {
                suffixes[vi - 5].clone()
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
            }
            let m = self.moment_coefficients(&dm);
            let values = [dcl, dd, df.y, m[0], m[1], m[2]];
            for (ci, v) in values.iter().enumerate() {
                t.set(format!("{}_{var}", COEFFICIENTS[ci]), *v);
            }
        }
        t
    }
}

/// The stability-axis table from the body-axis table at angle of attack `alpha`.
pub fn stability_table(body: &DerivativeTable, alpha: f64, suffixes: &[String]) -> DerivativeTable {
    let (ca, sa) = (alpha.cos(), alpha.sin());
    let mut vars: Vec<String> = STATES.iter().map(|s| s.to_string()).collect();
    vars.extend(suffixes.iter().cloned());
    let mut t = DerivativeTable::default();
    // Step 1: rates about stability axes, ∂/∂p_s = cos α ∂/∂p + sin α ∂/∂r,
    // ∂/∂r_s = −sin α ∂/∂p + cos α ∂/∂r (p̂ and r̂ share the reference length b).
    let d = |coef: &str, var: &str| -> f64 {
        match var {
            "p" => ca * body.get(&format!("{coef}_p")) + sa * body.get(&format!("{coef}_r")),
            "r" => -sa * body.get(&format!("{coef}_p")) + ca * body.get(&format!("{coef}_r")),
            _ => body.get(&format!("{coef}_{var}")),
        }
    };
    for coef in COEFFICIENTS {
        for var in &vars {
            // Step 2: moments about stability axes.
            let v = match coef {
                "Cl" => ca * d("Cl", var) + sa * d("Cn", var),
                "Cn" => -sa * d("Cl", var) + ca * d("Cn", var),
                _ => d(coef, var),
            };
            t.set(format!("{coef}_{var}"), v);
        }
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
    /// linearly to α = 0, CD0 = CDp, the induced-drag polar CD = CD0 + CL²/(π e AR) from the
    /// span efficiency (then CD_alpha and CD_de are left out, as the file allows one drag model
    /// only; without a valid e the linear drag terms are written instead), zeros for what a
    /// steady lattice cannot give (α̇ and speed derivatives).
    pub fn linear_derivatives(&self) -> LinearDerivatives {
        let t = &self.body_axes;
        let g = |n: &str| t.value(n).unwrap_or(0.0);
        let a = self.condition.alpha;
        let ar = self.reference.span * self.reference.span / self.reference.area;
        let polar = self.span_efficiency.is_finite() && self.span_efficiency > 0.0;
        LinearDerivatives {
            CL0: self.totals.CL - g("CL_alpha") * a,
            CL_alpha: g("CL_alpha"),
            CL_q: g("CL_q"),
            CL_de: g("CL_de"),
            CD0: self.cd_profile,
            oswald: polar.then_some(self.span_efficiency),
            aspect_ratio: polar.then_some(ar),
            // The aircraft file takes either the polar or the linear drag terms, not both.
            CD_alpha: if polar { 0.0 } else { g("CD_alpha") },
            CD_de: if polar { 0.0 } else { g("CD_de") },
            Cm0: self.totals.Cm - g("Cm_alpha") * a,
            Cm_alpha: g("Cm_alpha"),
            Cm_q: g("Cm_q"),
            Cm_de: g("Cm_de"),
            CY_beta: g("CY_beta"),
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
