//! The aircraft: reference geometry, mass properties, default flight condition, propulsion and
//! the aerodynamic model — what an aircraft TOML file holds (see `docs/aircraft-format.md`).
//!
//! An [`Aircraft`] is always validated: positive mass, a physically possible inertia tensor,
//! positive reference lengths, a flight condition inside the atmosphere model. Construct one with
//! `Aircraft::from_toml_str`, `Aircraft::load` (the file format lives in
//! `io::aircraft_toml`, which depends on this module, not the reverse) or [`builtin::get`].
//!
//! The aerodynamic model is any [`Aerodynamics`]; its moments are about the moment reference
//! point [`Reference::moment_reference`], and the rigid body transfers them to the CG
//! [`Aircraft::xcg`] (both fractions of the reference chord aft of its leading edge).

pub mod apparent_mass;
pub mod builtin;
mod from_geometry;
mod from_lattice;

pub use from_geometry::{
    ApparentMassTerms, GeometryAircraft, GeometryFlight, GeometryMass, aircraft_from_geometry,
    aircraft_from_geometry_with,
};
pub use from_lattice::{
    LATTICE_UNCERTAINTY_SOURCE, aircraft_from_lattice, lattice_aircraft_toml,
    lattice_aircraft_uncertainty, lattice_uncertainty,
};

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::aero::{Aerodynamics, LinearDerivatives};
use crate::atmosphere;
use crate::error::{Error, Result, require_finite, require_non_negative, require_positive};
use crate::propulsion::PropulsionModel;

/// Default moment reference point and CG: the quarter chord (fraction of c aft of the leading
/// edge of the reference chord).
pub const DEFAULT_MOMENT_REFERENCE: f64 = 0.25;

fn default_moment_reference() -> f64 {
    DEFAULT_MOMENT_REFERENCE
}

/// Reference geometry for nondimensional coefficients.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reference {
    /// Reference (wing) area S, m².
    pub area: f64,
    /// Span b, m: reference length of Cl, Cn and of p̂, r̂.
    pub span: f64,
    /// Mean aerodynamic chord c, m: reference length of Cm and of q̂, α̇̂.
    pub chord: f64,
    /// Point the aero moments are given about, as a fraction of c aft of the reference chord's
    /// leading edge (default 0.25).
    #[serde(default = "default_moment_reference")]
    pub moment_reference: f64,
}

/// Mass and inertia about the CG in body axes. Ixz is the product of inertia
/// ∫ x z dm (positive for a nose-down principal axis, as in most textbooks).
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassProperties {
    /// Mass, kg.
    pub mass: f64,
    /// Roll inertia, kg·m².
    pub Ixx: f64,
    /// Pitch inertia, kg·m².
    pub Iyy: f64,
    /// Yaw inertia, kg·m².
    pub Izz: f64,
    /// Product of inertia, kg·m².
    #[serde(default)]
    pub Ixz: f64,
    /// CG position, fraction of c aft of the reference chord's leading edge (default: the
    /// moment reference point). The inertias are taken as given whatever the CG.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub xcg: Option<f64>,
}

impl MassProperties {
    /// Positive mass and inertias, a finite Ixz and a positive definite x–z inertia block
    /// (Ixx·Izz > Ixz²): what the equations of motion need to be solvable.
    pub fn check_positive(&self) -> Result<()> {
        let m = self;
        require_positive("mass.mass", m.mass)?;
        require_positive("mass.Ixx", m.Ixx)?;
        require_positive("mass.Iyy", m.Iyy)?;
        require_positive("mass.Izz", m.Izz)?;
        require_finite("mass.Ixz", m.Ixz)?;
        if m.Ixx * m.Izz - m.Ixz * m.Ixz <= 0.0 {
            return Err(Error::Physics(format!(
                "inertia tensor is not positive definite: Ixx·Izz − Ixz² = {} ≤ 0",
                m.Ixx * m.Izz - m.Ixz * m.Ixz
            )));
        }
        Ok(())
    }

    /// Checks that a rigid body can have these mass properties
    /// ([`MassProperties::check_rigid_body`]): what every aircraft is checked for
    /// ([`Aircraft::validate`]) and what `export avl --mass` and `export jsbsim` check before they
    /// write them.
    pub fn validate(&self) -> Result<()> {
        self.check_rigid_body()
    }

    /// [`MassProperties::check_positive`] and the triangle inequalities of a rigid body's
    /// principal moments (e.g. Ixx + Iyy ≥ Izz, since Ixx + Iyy − Izz = 2∫z² dm ≥ 0), with 1 %
    /// slack for rounded published data.
    pub fn check_rigid_body(&self) -> Result<()> {
        self.check_positive()?;
        let m = self;
        for (a, b, c, names) in [
            (m.Ixx, m.Iyy, m.Izz, "Ixx + Iyy ≥ Izz"),
            (m.Iyy, m.Izz, m.Ixx, "Iyy + Izz ≥ Ixx"),
            (m.Izz, m.Ixx, m.Iyy, "Izz + Ixx ≥ Iyy"),
        ] {
            if a + b < 0.99 * c {
                return Err(Error::Physics(format!(
                    "inertias violate {names} ({a} + {b} < {c}): no rigid body has them"
                )));
            }
        }
        Ok(())
    }
}

/// The default (reference) flight condition: the derivatives are taken to hold about it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlightCondition {
    /// True airspeed V0, m/s.
    pub speed: f64,
    /// Geometric altitude, m.
    pub altitude: f64,
    /// Constant density override, kg/m³; without it, density follows ISA with altitude.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
}

/// Optional initial state for simulations. Missing values: u = V0, altitude = the condition's,
/// everything else zero. Velocities m/s, rates rad/s, angles rad.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialState {
    /// Body forward velocity, m/s.
    pub u: Option<f64>,
    /// Body side velocity, m/s.
    pub v: Option<f64>,
    /// Body vertical velocity, m/s.
    pub w: Option<f64>,
    /// Roll rate, rad/s.
    pub p: Option<f64>,
    /// Pitch rate, rad/s.
    pub q: Option<f64>,
    /// Yaw rate, rad/s.
    pub r: Option<f64>,
    /// Bank angle φ, rad.
    pub phi: Option<f64>,
    /// Pitch angle θ, rad.
    pub theta: Option<f64>,
    /// Heading ψ, rad.
    pub psi: Option<f64>,
    /// Geometric altitude, m.
    pub altitude: Option<f64>,
}

/// How thrust is set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Thrust {
    /// Constant thrust along body x, N.
    Constant(f64),
    /// Thrust that trims the aircraft at the initial condition.
    Trim,
}

/// Propulsion: a thrust force along the body x axis through the CG.
#[derive(Debug, Clone)]
pub enum Propulsion {
    /// Simple thrust, constant or set by trim, changed by `Controls::thrust_change`.
    Simple(Thrust),
    /// An engine model driven by `Controls::throttle` (trim solves for the throttle).
    Model(Arc<dyn PropulsionModel>),
}

impl Propulsion {
    /// The engine model, if there is one.
    pub fn model(&self) -> Option<&Arc<dyn PropulsionModel>> {
        match self {
            Propulsion::Model(m) => Some(m),
            Propulsion::Simple(_) => None,
        }
    }

    /// The simple thrust setting, if this is not an engine model.
    pub fn simple(&self) -> Option<Thrust> {
        match self {
            Propulsion::Simple(t) => Some(*t),
            Propulsion::Model(_) => None,
        }
    }
}

impl Default for Propulsion {
    fn default() -> Self {
        Propulsion::Simple(Thrust::Trim)
    }
}

impl PartialEq for Propulsion {
    /// Simple settings compare by value, engine models by identity.
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Propulsion::Simple(a), Propulsion::Simple(b)) => a == b,
            (Propulsion::Model(a), Propulsion::Model(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}

/// Deflection limits, rad (file keys in degrees: `elevator_deg = [min, max]`).
/// A commanded deflection outside them is an error, never clamped.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ControlLimits {
    /// Elevator (min, max), rad.
    pub elevator: Option<(f64, f64)>,
    /// Aileron (min, max), rad.
    pub aileron: Option<(f64, f64)>,
    /// Rudder (min, max), rad.
    pub rudder: Option<(f64, f64)>,
}

/// MIL-F-8785C airplane class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum AircraftClass {
    /// Small, light.
    I,
    /// Medium weight, low-to-medium manoeuvrability.
    II,
    /// Large, heavy, low-to-medium manoeuvrability.
    III,
    /// High manoeuvrability.
    IV,
}

/// MIL-F-8785C flight-phase category.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum FlightPhase {
    /// Non-terminal, rapid manoeuvring or precision tracking.
    A,
    /// Non-terminal, gradual manoeuvres.
    B,
    /// Terminal: take-off, approach, landing.
    C,
}

/// Flying-qualities classification of the aircraft, if the file gives it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlyingQualitiesSpec {
    /// Airplane class.
    pub class: Option<AircraftClass>,
    /// Flight-phase category.
    pub category: Option<FlightPhase>,
}

/// A complete, validated aircraft description.
#[derive(Debug, Clone, PartialEq)]
pub struct Aircraft {
    /// Name shown in outputs.
    pub name: String,
    /// Reference geometry.
    pub reference: Reference,
    /// Mass properties.
    pub mass: MassProperties,
    /// Reference flight condition.
    pub condition: FlightCondition,
    /// Initial state for simulations.
    pub initial: InitialState,
    /// Propulsion.
    pub propulsion: Propulsion,
    /// The aerodynamic model.
    pub aero: Aerodynamics,
    /// Standard errors and correlations of the linear model's derivatives (the file's
    /// `[aero.uncertainty]`, `[aero.correlation]`); empty when the derivatives are taken as
    /// exact. `linear::uncertainty` propagates them into the modes.
    pub uncertainty: crate::aero::DerivativeUncertainty,
    /// Control deflection limits.
    pub limits: ControlLimits,
    /// Flying-qualities class and category.
    pub flying_qualities: FlyingQualitiesSpec,
    /// Gravitational acceleration g used by the equations of motion, trim and linearization,
    /// m/s² (standard gravity [`atmosphere::G0`] unless the aircraft's data were computed with
    /// another, like the F-16 of Stevens & Lewis with 32.17 ft/s²).
    pub gravity: f64,
    /// Atmosphere for density and speed of sound (ISA unless the aircraft says otherwise); the
    /// flight condition's constant density, if given, overrides its density.
    pub atmosphere: atmosphere::AtmosphereModel,
}

impl Aircraft {
    /// Checks every physical requirement; called by all constructors. The inertias must be a
    /// rigid body's ([`MassProperties::check_rigid_body`]).
    pub fn validate(&self) -> Result<()> {
        self.mass.check_rigid_body()?;
        self.validate_with_apparent_inertia()
    }

    /// [`Aircraft::validate`] for an aircraft whose inertia includes the apparent inertia of
    /// its lifting surfaces (AVL's eigenmode model, `aircraft::from_geometry`): that share acts
    /// normal to the surfaces only, so the sum need not obey a rigid body's triangle
    /// inequalities; it must still be positive definite ([`MassProperties::check_positive`]).
    /// The rigid-body share is checked when such an aircraft is built.
    pub fn validate_with_apparent_inertia(&self) -> Result<()> {
        let r = &self.reference;
        require_positive("reference.area", r.area)?;
        require_positive("reference.span", r.span)?;
        require_positive("reference.chord", r.chord)?;
        self.mass.check_positive()?;
        let c = &self.condition;
        require_positive("condition.speed (airspeed)", c.speed)?;
        require_positive("gravity", self.gravity)?;
        self.atmosphere.air_state(c.altitude)?;
        if let Some(rho) = c.density {
            require_positive("condition.density", rho)?;
        }
        let i = &self.initial;
        for (name, v) in [
            ("initial.u", i.u),
            ("initial.v", i.v),
            ("initial.w", i.w),
            ("initial.p", i.p),
            ("initial.q", i.q),
            ("initial.r", i.r),
            ("initial.phi", i.phi),
            ("initial.theta", i.theta),
            ("initial.psi", i.psi),
        ] {
            if let Some(v) = v {
                require_finite(name, v)?;
            }
        }
        if let Some(h) = i.altitude {
            self.atmosphere.air_state(h)?;
        }
        if let Some(theta) = i.theta
            && theta.abs() >= std::f64::consts::FRAC_PI_2
        {
            return Err(Error::Physics(format!(
                "initial.theta = {theta} rad: |θ| must be below π/2 for Euler angles"
            )));
        }
        if let Propulsion::Simple(Thrust::Constant(t)) = self.propulsion {
            require_non_negative("propulsion.thrust", t)?;
        }
        if let Propulsion::Model(m) = &self.propulsion {
            let (lo, hi) = m.throttle_range();
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(Error::InvalidInput(format!(
                    "propulsion: the engine model's throttle range [{lo}, {hi}] is empty"
                )));
            }
            if m.state_count() > crate::propulsion::MAX_ENGINE_STATES {
                return Err(Error::InvalidInput(format!(
                    "propulsion: the engine model has {} states, at most {} are supported",
                    m.state_count(),
                    crate::propulsion::MAX_ENGINE_STATES
                )));
            }
        }
        require_finite("reference.moment_reference", r.moment_reference)?;
        if let Some(x) = self.mass.xcg {
            require_finite("mass.xcg", x)?;
        }
        if let Some(d) = self.aero.linear() {
            validate_linear(d)?;
            // A linear subsonic derivative set flown transonic or supersonic is meaningless
            // (docs/validity.md): refused unless the file states a Mach range that covers it.
            let mach = c.speed / self.speed_of_sound_at(c.altitude);
            if d.range().refuse_mach("", mach).is_err() {
                return Err(Error::Physics(format!(
                    "condition.speed = {} m/s is Mach {mach:.3} at {} m, beyond the subsonic \
                     linear derivatives (refused from Mach {}; state [aero] valid_mach if they \
                     hold there)",
                    c.speed,
                    c.altitude,
                    crate::validity::PRANDTL_GLAUERT_MAX_MACH
                )));
            }
        }
        for (name, lim) in [
            ("elevator", self.limits.elevator),
            ("aileron", self.limits.aileron),
            ("rudder", self.limits.rudder),
        ] {
            if let Some((lo, hi)) = lim
                && !(lo.is_finite() && hi.is_finite() && lo < hi)
            {
                return Err(Error::InvalidInput(format!(
                    "limits.{name}_deg must be [min, max] with min < max"
                )));
            }
        }
        Ok(())
    }

    /// Air density at geometric altitude `h`: the constant override if the file gives one,
    /// else the aircraft's atmosphere model.
    pub fn density_at(&self, h: f64) -> f64 {
        match self.condition.density {
            Some(rho) => rho,
            None => self.atmosphere.density_unchecked(h),
        }
    }

    /// Validity warnings of a flight state (docs/validity.md): α, β (rad), airspeed (m/s),
    /// altitude (m) and nondimensional rates p̂ q̂ r̂ outside the range of the linear
    /// derivatives (none for other aero models, whose tables bound themselves). `what` names
    /// the result (e.g. "trim").
    pub fn flight_warnings(
        &self,
        what: &str,
        alpha: f64,
        beta: f64,
        speed: f64,
        altitude: f64,
        rates_hat: [f64; 3],
    ) -> crate::validity::Warnings {
        match self.aero.linear() {
            Some(d) => {
                let mach = speed / self.speed_of_sound_at(altitude);
                d.range().check(what, alpha, beta, mach, rates_hat)
            }
            None => crate::validity::Warnings::new(),
        }
    }

    /// A warning when the file's constant `condition.density` is not the atmosphere's at the
    /// condition's altitude (more than 2 % apart: rounding of published densities stays well
    /// inside that), so that an altitude printed beside it is not taken for the one flown.
    pub fn density_warning(&self) -> Option<String> {
        let rho = self.condition.density?;
        let h = self.condition.altitude;
        let isa = self.atmosphere.density_unchecked(h);
        ((rho - isa).abs() > 0.02 * isa).then(|| {
            format!(
                "condition.density = {rho:.5} kg/m³ is fixed by the file and is not the \
                 atmosphere's {isa:.5} kg/m³ at the condition's altitude {h:.1} m: the results \
                 use {rho:.5} kg/m³ (give --altitude, or remove the density, to use the \
                 atmosphere)"
            )
        })
    }

    /// [`Aircraft::flight_warnings`] and [`Aircraft::density_warning`] together.
    pub fn condition_warnings(
        &self,
        what: &str,
        alpha: f64,
        beta: f64,
        speed: f64,
        altitude: f64,
        rates_hat: [f64; 3],
    ) -> crate::validity::Warnings {
        let mut w = self.flight_warnings(what, alpha, beta, speed, altitude, rates_hat);
        if let Some(d) = self.density_warning() {
            w.push(d);
        }
        w
    }

    /// Speed of sound at geometric altitude `h` in the aircraft's atmosphere model, m/s.
    pub fn speed_of_sound_at(&self, h: f64) -> f64 {
        self.atmosphere.speed_of_sound_unchecked(h)
    }

    /// Weight m·g with the aircraft's gravity, N.
    pub fn weight(&self) -> f64 {
        self.mass.mass * self.gravity
    }

    /// CG position, fraction of c aft of the reference chord's leading edge (the file's
    /// `mass.xcg`, or the moment reference point when it is not given).
    pub fn xcg(&self) -> f64 {
        self.mass.xcg.unwrap_or(self.reference.moment_reference)
    }

    /// Distance from the CG forward to the aero moment reference point along body x,
    /// d = x_ref − x_cg = (xcg − moment_reference)·c, m (x forward, fractions measured aft).
    pub fn cg_to_reference(&self) -> f64 {
        (self.xcg() - self.reference.moment_reference) * self.reference.chord
    }

    /// The same aircraft with its CG at `xcg` (fraction of c aft of the reference chord's
    /// leading edge); mass and inertias unchanged. The aero moments are transferred from the
    /// moment reference point by the rigid body (`dynamics::rigid_body`).
    pub fn with_xcg(&self, xcg: f64) -> Result<Aircraft> {
        require_finite("xcg", xcg)?;
        let mut a = self.clone();
        a.mass.xcg = Some(xcg);
        a.validate()?;
        Ok(a)
    }

    /// The same aircraft flown in air of constant density `density` kg/m³ at its reference
    /// condition (re-validated), instead of its file's or the atmosphere's.
    pub fn with_density(&self, density: f64) -> Result<Aircraft> {
        let mut a = self.clone();
        a.condition.density = Some(crate::error::require_positive(
            "--density (kg/m³)",
            density,
        )?);
        a.validate()?;
        Ok(a)
    }

    /// The same aircraft at another reference speed and/or altitude (re-validated). A new
    /// altitude drops the file's constant `condition.density`: the density is then the
    /// atmosphere's at that altitude.
    pub fn at_condition(&self, speed: Option<f64>, altitude: Option<f64>) -> Result<Aircraft> {
        let mut a = self.clone();
        if let Some(v) = speed {
            a.condition.speed = v;
            // An explicit new speed also moves the default initial forward speed.
            a.initial.u = None;
        }
        if let Some(h) = altitude {
            a.condition.altitude = h;
            a.initial.altitude = None;
            // A new altitude means the atmosphere's density there: a constant density of the
            // file belongs to the file's own altitude (otherwise --altitude would be ignored).
            a.condition.density = None;
        }
        a.validate()?;
        Ok(a)
    }
}

/// The requirements on a linear derivative model.
fn validate_linear(d: &LinearDerivatives) -> Result<()> {
    for name in crate::aero::DERIVATIVE_NAMES
        .iter()
        .chain(crate::aero::BETADOT_NAMES)
    {
        // Invariant: every name in DERIVATIVE_NAMES and BETADOT_NAMES is a field of
        // LinearDerivatives.
        let v = d.get(name).unwrap_or(0.0);
        require_finite(&format!("aero.{name}"), v)?;
    }
    for (name, range) in [
        ("aero.valid_mach", d.valid_mach),
        ("aero.valid_alpha_deg", d.valid_alpha_deg),
    ] {
        if let Some([lo, hi]) = range
            && !(lo.is_finite() && hi.is_finite() && lo < hi)
        {
            return Err(Error::InvalidInput(format!(
                "{name} must be [min, max] with min < max, got [{lo}, {hi}]"
            )));
        }
    }
    if d.valid_mach.is_some_and(|[lo, _]| lo < 0.0) {
        return Err(Error::InvalidInput(
            "aero.valid_mach must not start below Mach 0".into(),
        ));
    }
    if let Some(b) = d.valid_beta_deg {
        require_positive("aero.valid_beta_deg", b)?;
    }
    match (d.oswald, d.aspect_ratio) {
        (Some(e), Some(ar)) => {
            require_positive("aero.oswald", e)?;
            require_positive("aero.aspect_ratio", ar)?;
            if d.CD_alpha != 0.0 || d.CD_u != 0.0 || d.CD_de != 0.0 {
                return Err(Error::InvalidInput(
                    "aero: give either the polar (oswald, aspect_ratio) or CD_alpha/CD_u/CD_de, not both"
                        .into(),
                ));
            }
        }
        (None, None) => {}
        _ => {
            return Err(Error::InvalidInput(
                "aero: the drag polar needs both 'oswald' and 'aspect_ratio'".into(),
            ));
        }
    }
    Ok(())
}
