//! Model validity: the range each model's numbers hold for, the warnings a result carries when
//! it was computed outside that range, and the check that no result holds a non-finite number.
//!
//! Every model states its range (docs/validity.md):
//!
//! | model | range | outside |
//! |---|---|---|
//! | linear derivatives (`[aero]`) | the file's `valid_alpha_deg`, `valid_beta_deg`, `valid_mach`, else α ∈ [−10°, 15°], \|β\| ≤ 15°, M ≤ 0.7; \|p̂\|, \|q̂\|, \|r̂\| ≤ 0.1 | warning; M ≥ 0.95 beyond a stated range is refused |
//! | vortex lattice (Prandtl–Glauert) | small angles (\|α\|, \|β\|, incidence ≤ 15°), M ≤ 0.7 | warning; M ≥ 0.95 or an angle ≥ 45° is refused |
//! | 2-DOF Dutch roll | small β (\|β\| ≤ 15°); agreement with the full model's ζ, ωn within 20 % | warning; \|β\| > 45° is refused |
//! | RK4 | dt·\|λ\|max ≤ 0.5 | warning |
//!
//! A [`Warnings`] list is part of every result document that can be computed outside a range
//! (`warnings` in JSON, one `warning:` line each in text); it is left out of the JSON when empty.

use serde::Serialize;
use serde::ser;

use crate::error::{Error, Result};

/// Above this Mach number the Prandtl–Glauert factor 1/√(1 − M²) is a poor correction (it
/// over-predicts the lift rise as M → 1): results carry a warning. Anderson, *Modern
/// Compressible Flow*, 3rd ed., §9.6 (the rule holds for thin sections up to about M 0.7).
pub const PRANDTL_GLAUERT_WARN_MACH: f64 = 0.7;

/// At or above this Mach number the Prandtl–Glauert factor diverges (2.0 at M 0.866, 3.2 at
/// M 0.95, ∞ at M 1) and transonic flow makes a linear subsonic model meaningless: refused.
pub const PRANDTL_GLAUERT_MAX_MACH: f64 = 0.95;

/// α range of linear derivatives whose file states none, degrees (attached flow, linear lift).
pub const DEFAULT_ALPHA_DEG: [f64; 2] = [-10.0, 15.0];

/// |β| limit of linear derivatives whose file states none, degrees.
pub const DEFAULT_BETA_DEG: f64 = 15.0;

/// Mach limit of linear derivatives whose file states none (compressibility not modelled).
pub const DEFAULT_MAX_MACH: f64 = PRANDTL_GLAUERT_WARN_MACH;

/// |p̂|, |q̂|, |r̂| (pb/2V, qc/2V, rb/2V) beyond which rate derivatives are no longer linear:
/// the helix angle pb/2V of a full-aileron roll rarely exceeds 0.1 (Etkin & Reid, *Dynamics of
/// Flight*, 3rd ed., §4.9; MIL-F-8785C's old pb/2V criterion is 0.07–0.09).
pub const MAX_RATE_HAT: f64 = 0.1;

/// Small-angle limit of the vortex lattice (flat wake, linearised boundary condition) and of
/// the 2-DOF Dutch-roll model (sin β ≈ β), degrees.
pub const SMALL_ANGLE_DEG: f64 = 15.0;

/// Angle at or beyond which a small-angle model is refused, degrees: the lattice's angle of
/// attack, sideslip or section incidence (a flat wake in the free-stream plane and linear lift
/// are meaningless there) and the 2-DOF Dutch roll's sideslip.
pub const REFUSED_ANGLE_DEG: f64 = 45.0;

/// RK4 steps with dt·|λ|max above this carry a warning: the step resolves the fastest mode
/// poorly (RK4's amplitude error per step grows as (dt·|λ|)⁵/120 and it goes unstable at
/// dt·|λ| ≈ 2.8 on the imaginary axis; Hairer, Nørsett & Wanner, *Solving ODEs I*, §IV.2).
pub const RK4_MAX_STEP_TIMES_EIGENVALUE: f64 = 0.5;

/// Model-validity warnings attached to a result, each a sentence naming the quantity, its value
/// and the range it left. Serialised as a JSON array of strings.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize)]
#[serde(transparent)]
pub struct Warnings(Vec<String>);

impl Warnings {
    /// No warnings.
    pub fn new() -> Warnings {
        Warnings(Vec::new())
    }

    /// Adds a warning (once: a repeated text is not added again).
    pub fn push(&mut self, warning: impl Into<String>) {
        let w = warning.into();
        if !self.0.contains(&w) {
            self.0.push(w);
        }
    }

    /// Adds every warning of `other`.
    pub fn extend(&mut self, other: &Warnings) {
        for w in &other.0 {
            self.push(w.clone());
        }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The warnings, in the order they were found.
    pub fn as_slice(&self) -> &[String] {
        &self.0
    }
}

/// The range a linear derivative set holds for (radians; Mach as a number).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearRange {
    /// Lowest and highest angle of attack, rad.
    pub alpha_rad: [f64; 2],
    /// Largest |β|, rad.
    pub beta_rad: f64,
    /// Lowest and highest Mach number.
    pub mach: [f64; 2],
    /// Whether the file stated the Mach range (a stated range may reach beyond 0.95).
    pub mach_stated: bool,
}

impl LinearRange {
    /// The range from the file's optional `valid_alpha_deg`, `valid_beta_deg` and `valid_mach`,
    /// the defaults for what it leaves out.
    pub fn from_file(
        alpha_deg: Option<[f64; 2]>,
        beta_deg: Option<f64>,
        mach: Option<[f64; 2]>,
    ) -> LinearRange {
        let [a0, a1] = alpha_deg.unwrap_or(DEFAULT_ALPHA_DEG);
        LinearRange {
            alpha_rad: [a0.to_radians(), a1.to_radians()],
            beta_rad: beta_deg.unwrap_or(DEFAULT_BETA_DEG).to_radians(),
            mach: mach.unwrap_or([0.0, DEFAULT_MAX_MACH]),
            mach_stated: mach.is_some(),
        }
    }

    /// Refuses a Mach number where the derivatives are meaningless: at or beyond
    /// [`PRANDTL_GLAUERT_MAX_MACH`] when the file does not state a range that covers it.
    pub fn refuse_mach(&self, what: &str, mach: f64) -> Result<()> {
        let covered = self.mach_stated && mach <= self.mach[1];
        if !mach.is_finite() || (mach >= PRANDTL_GLAUERT_MAX_MACH && !covered) {
            return Err(Error::Physics(format!(
                "{what}: Mach {mach:.4} is beyond the subsonic linear derivatives (refused at \
                 Mach ≥ {PRANDTL_GLAUERT_MAX_MACH}; state [aero] valid_mach if the file's \
                 derivatives hold there)"
            )));
        }
        Ok(())
    }

    /// Warnings for a flight state (α, β rad; Mach; p̂ q̂ r̂ nondimensional) outside the range.
    pub fn check(
        &self,
        what: &str,
        alpha: f64,
        beta: f64,
        mach: f64,
        rates_hat: [f64; 3],
    ) -> Warnings {
        let mut w = Warnings::new();
        let deg = f64::to_degrees;
        let [a0, a1] = self.alpha_rad;
        if alpha < a0 || alpha > a1 {
            w.push(format!(
                "{what}: α = {:.2}° is outside the linear aerodynamics' range [{:.1}°, {:.1}°]",
                deg(alpha),
                deg(a0),
                deg(a1)
            ));
        }
        if beta.abs() > self.beta_rad {
            w.push(format!(
                "{what}: |β| = {:.2}° is outside the linear aerodynamics' range ±{:.1}°",
                deg(beta.abs()),
                deg(self.beta_rad)
            ));
        }
        let [m0, m1] = self.mach;
        if mach < m0 || mach > m1 {
            w.push(format!(
                "{what}: Mach {mach:.3} is outside the Mach range [{m0:.2}, {m1:.2}] the \
                 derivatives hold for{}",
                if self.mach_stated {
                    ""
                } else {
                    " (the file states no valid_mach; compressibility is not modelled)"
                }
            ));
        }
        let largest = rates_hat.iter().fold(0.0f64, |m, r| m.max(r.abs()));
        if largest > MAX_RATE_HAT {
            w.push(format!(
                "{what}: a nondimensional rate (pb/2V, qc/2V, rb/2V) reaches {largest:.3}, beyond \
                 the linear rate derivatives' {MAX_RATE_HAT}"
            ));
        }
        w
    }
}

/// The Prandtl–Glauert check of a subsonic linear model at Mach `mach`: refused at or beyond
/// [`PRANDTL_GLAUERT_MAX_MACH`], a warning beyond [`PRANDTL_GLAUERT_WARN_MACH`].
pub fn prandtl_glauert(what: &str, mach: f64) -> Result<Option<String>> {
    if !(mach.is_finite() && (0.0..PRANDTL_GLAUERT_MAX_MACH).contains(&mach)) {
        return Err(Error::InvalidInput(format!(
            "{what}: Mach {mach} is outside the Prandtl–Glauert correction's range \
             0 ≤ M < {PRANDTL_GLAUERT_MAX_MACH} (1/√(1 − M²) diverges towards M 1)"
        )));
    }
    Ok((mach > PRANDTL_GLAUERT_WARN_MACH).then(|| {
        format!(
            "{what}: Mach {mach:.3} is beyond {PRANDTL_GLAUERT_WARN_MACH}, where the \
             Prandtl–Glauert correction (factor {:.2}) over-predicts compressibility",
            1.0 / (1.0 - mach * mach).sqrt()
        )
    }))
}

/// Fails, naming the first field, when any number in `document` is NaN or infinite; `what`
/// says which result it is (e.g. "trim of navion"). Every document is checked before it is
/// printed or written, so no non-finite number is ever reported as a result.
pub fn require_finite<T: Serialize + ?Sized>(what: &str, document: &T) -> Result<()> {
    let mut check = FiniteCheck { path: Vec::new() };
    match document.serialize(&mut check) {
        Err(Found::NonFinite(path, value)) => Err(Error::Numerical(format!(
            "{what}: the result '{path}' is {value} (an input is too large, too small or \
             zero where it divides; check the inputs that feed it)"
        ))),
        // A document serde cannot walk is not ours to judge here.
        Err(Found::Other(_)) | Ok(()) => Ok(()),
    }
}

/// Serializer that only looks for non-finite floats, tracking the field path.
struct FiniteCheck {
    path: Vec<String>,
}

#[derive(Debug)]
enum Found {
    NonFinite(String, f64),
    Other(String),
}

impl std::fmt::Display for Found {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Found::NonFinite(p, v) => write!(f, "{p} = {v}"),
            Found::Other(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for Found {}

impl ser::Error for Found {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        Found::Other(msg.to_string())
    }
}

impl FiniteCheck {
    fn float(&self, v: f64) -> std::result::Result<(), Found> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(Found::NonFinite(self.path.join("."), v))
        }
    }

    fn nested<T: Serialize + ?Sized>(
        &mut self,
        name: String,
        value: &T,
    ) -> std::result::Result<(), Found> {
        self.path.push(name);
        value.serialize(&mut *self)?;
        self.path.pop();
        Ok(())
    }
}

macro_rules! ignore {
    ($($name:ident: $t:ty),*) => {
        $(fn $name(self, _: $t) -> std::result::Result<(), Found> { Ok(()) })*
    };
}

impl<'a> ser::Serializer for &'a mut FiniteCheck {
    type Ok = ();
    type Error = Found;
    type SerializeSeq = Seq<'a>;
    type SerializeTuple = Seq<'a>;
    type SerializeTupleStruct = Seq<'a>;
    type SerializeTupleVariant = Seq<'a>;
    type SerializeMap = Seq<'a>;
    type SerializeStruct = Seq<'a>;
    type SerializeStructVariant = Seq<'a>;

    ignore!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
        serialize_u64: u64, serialize_char: char, serialize_str: &str, serialize_bytes: &[u8]);

    fn serialize_f32(self, v: f32) -> std::result::Result<(), Found> {
        self.float(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> std::result::Result<(), Found> {
        self.float(v)
    }
    fn serialize_none(self) -> std::result::Result<(), Found> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> std::result::Result<(), Found> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> std::result::Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> std::result::Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
    ) -> std::result::Result<(), Found> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        v: &T,
    ) -> std::result::Result<(), Found> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        v: &T,
    ) -> std::result::Result<(), Found> {
        self.nested(variant.to_string(), v)
    }
    fn serialize_seq(self, _: Option<usize>) -> std::result::Result<Seq<'a>, Found> {
        Ok(Seq::new(self))
    }
    fn serialize_tuple(self, _: usize) -> std::result::Result<Seq<'a>, Found> {
        Ok(Seq::new(self))
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Seq<'a>, Found> {
        Ok(Seq::new(self))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Seq<'a>, Found> {
        Ok(Seq::new(self))
    }
    fn serialize_map(self, _: Option<usize>) -> std::result::Result<Seq<'a>, Found> {
        Ok(Seq::new(self))
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> std::result::Result<Seq<'a>, Found> {
        Ok(Seq::new(self))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Seq<'a>, Found> {
        Ok(Seq::new(self))
    }
}

/// Every compound value: elements are named by index, fields by name, map entries by key.
struct Seq<'a> {
    check: &'a mut FiniteCheck,
    index: usize,
    key: String,
}

impl<'a> Seq<'a> {
    fn new(check: &'a mut FiniteCheck) -> Seq<'a> {
        Seq {
            check,
            index: 0,
            key: String::new(),
        }
    }

    fn element<T: Serialize + ?Sized>(&mut self, v: &T) -> std::result::Result<(), Found> {
        let name = format!("[{}]", self.index);
        self.index += 1;
        self.check.nested(name, v)
    }
}

macro_rules! compound {
    ($($trait:ident :: $method:ident),*) => {
        $(impl ser::$trait for Seq<'_> {
            type Ok = ();
            type Error = Found;
            fn $method<T: Serialize + ?Sized>(&mut self, v: &T) -> std::result::Result<(), Found> {
                self.element(v)
            }
            fn end(self) -> std::result::Result<(), Found> {
                Ok(())
            }
        })*
    };
}

compound!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

macro_rules! fields {
    ($($trait:ident),*) => {
        $(impl ser::$trait for Seq<'_> {
            type Ok = ();
            type Error = Found;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                key: &'static str,
                v: &T,
            ) -> std::result::Result<(), Found> {
                self.check.nested(key.to_string(), v)
            }
            fn end(self) -> std::result::Result<(), Found> {
                Ok(())
            }
        })*
    };
}

fields!(SerializeStruct, SerializeStructVariant);

impl ser::SerializeMap for Seq<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> std::result::Result<(), Found> {
        self.key = serde_json::to_string(key)
            .map(|k| k.trim_matches('"').to_string())
            .unwrap_or_else(|_| "?".into());
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> std::result::Result<(), Found> {
        let key = std::mem::take(&mut self.key);
        self.check.nested(key, v)
    }
    fn end(self) -> std::result::Result<(), Found> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    #[derive(Serialize)]
    struct Doc {
        name: String,
        values: Vec<f64>,
        inner: Option<Inner>,
        by_name: BTreeMap<String, f64>,
    }

    #[derive(Serialize)]
    struct Inner {
        cap_per_g_s2: f64,
    }

    fn doc(bad: f64) -> Doc {
        Doc {
            name: "x".into(),
            values: vec![1.0, 2.0],
            inner: Some(Inner { cap_per_g_s2: 1.0 }),
            by_name: [("N_beta".to_string(), bad)].into(),
        }
    }

    #[test]
    fn a_non_finite_number_anywhere_is_refused_with_its_path() {
        assert!(require_finite("t", &doc(3.0)).is_ok());
        let e = require_finite("fit free", &doc(f64::NAN))
            .unwrap_err()
            .to_string();
        assert!(e.contains("'by_name.N_beta' is NaN"), "{e}");
        let mut d = doc(1.0);
        d.values[1] = f64::INFINITY;
        let e = require_finite("t", &d).unwrap_err().to_string();
        assert!(e.contains("'values.[1]' is inf"), "{e}");
        d.values[1] = 0.0;
        d.inner = Some(Inner {
            cap_per_g_s2: f64::NEG_INFINITY,
        });
        let e = require_finite("t", &d).unwrap_err().to_string();
        assert!(e.contains("'inner.cap_per_g_s2' is -inf"), "{e}");
    }

    #[test]
    fn prandtl_glauert_warns_beyond_0_7_and_refuses_from_0_95() {
        assert_eq!(prandtl_glauert("m", 0.5).unwrap(), None);
        assert!(prandtl_glauert("m", 0.8).unwrap().unwrap().contains("1.67"));
        for m in [0.95, 0.999_999_999, 1.2, f64::NAN, -0.1] {
            assert!(prandtl_glauert("m", m).is_err(), "{m}");
        }
    }

    #[test]
    fn a_state_outside_the_default_linear_range_warns_once_per_quantity() {
        let r = LinearRange::from_file(None, None, None);
        assert!(r.check("t", 0.05, 0.0, 0.3, [0.0; 3]).is_empty());
        let w = r.check("t", 89.99f64.to_radians(), 0.3, 0.8, [0.2, 0.0, 0.0]);
        assert_eq!(w.as_slice().len(), 4, "{w:?}");
        assert!(r.refuse_mach("trim", 8.8).is_err());
        let stated = LinearRange::from_file(None, None, Some([0.9, 1.2]));
        assert!(stated.refuse_mach("trim", 1.1).is_ok());
        assert!(!stated.check("t", 0.0, 0.0, 0.5, [0.0; 3]).is_empty());
    }
}
