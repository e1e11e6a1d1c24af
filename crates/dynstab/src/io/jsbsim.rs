//! JSBSim export: an aircraft as a complete JSBSim model (aircraft XML, initial condition at
//! dynstab's trim, a 3-2-1-1 script), written in JSBSim's English units.
//!
//! The written folder is a JSBSim root: `aircraft/NAME/NAME.xml`, `aircraft/NAME/trim.xml` and
//! `scripts/NAME-3211.xml`, run with `jsbsim --root=DIR scripts/NAME-3211.xml` (or from Python,
//! `jsbsim.FGFDMExec(DIR)` and `load_script`). Format: JSBSim Reference Manual (Berndt & the
//! JSBSim team), "Authoring configuration files"; the element names are those JSBSim 1.3 reads.
//!
//! ## Units (JSBSim reads English units)
//! ft = 0.3048 m, in = 0.0254 m, slug = 14.593 902 937 kg, lbf = 4.448 221 615 N,
//! slug·ft² = 1.355 817 948 kg·m², slug/ft³ = 515.378 818 kg/m³; angles in rad; the weight
//! `emptywt` is JSBSim's pound-mass (mass / 0.453 592 37 kg).
//!
//! ## Axes and signs
//! - Forces are written in JSBSim's body X, Y, Z axes (x forward, y right, z down — dynstab's
//!   body axes): X = q̄S(CL sinα − CD cosα), Y = q̄S·CY, Z = q̄S(−CL cosα − CD sinα), as
//!   `dynamics::rigid_body`; moments ROLL, PITCH, YAW about body axes (Cl right wing down, Cm
//!   nose up, Cn nose right, as in dynstab) at the aero reference point `AERORP`, which JSBSim
//!   transfers to the CG like dynstab does.
//! - JSBSim's structural frame has x aft, y right, z up (inches): the reference chord's leading
//!   edge is x = 0, AERORP at `moment_reference`·c and the CG at `xcg`·c aft of it.
//! - Products of inertia are written with `negated_crossproduct_inertia="false"`, so `<ixz>` is
//!   dynstab's Ixz = ∫xz dm (body axes).
//! - Controls: `fcs/dynstab-elevator-rad`, `fcs/dynstab-aileron-rad`, `fcs/dynstab-rudder-rad`
//!   are dynstab's δe (trailing edge down), δa (right aileron trailing edge down), δr (trailing
//!   edge left), rad. They are the pilot command plus JSBSim's trim command times the channel
//!   scale: δe = s_e·(elevator-cmd-norm + pitch-trim-cmd-norm), δr = s_r·(rudder-cmd-norm +
//!   yaw-trim-cmd-norm), and δa = −s_a·(aileron-cmd-norm + roll-trim-cmd-norm), so a positive
//!   JSBSim aileron command rolls right as in JSBSim's own aircraft. The scale s is the larger
//!   magnitude of the file's deflection limits (20° without limits); the deflections are clipped
//!   to the limits. The standard `fcs/elevator-pos-rad`, `fcs/rudder-pos-rad`,
//!   `fcs/left-aileron-pos-rad` (= −δa) and `fcs/right-aileron-pos-rad` (= δa) are set too.
//! - Thrust: an external force along body x through the CG, `fcs/dynstab-thrust-lbs` = the trim
//!   thrust + `fcs/dynstab-thrust-change-lbs` (dynstab's throttle channel, in lbf).
//! - The built-in F-16: its tables in body axes and its engine (power lag, thrust tables, rotor
//!   moment) as described in the `f16` submodule. Every model carries a JSBSim engine without
//!   thrust, which JSBSim's `FGLinearization` needs.
//!
//! ## The world dynstab flies in
//! dynstab's Earth is flat, non-rotating, with constant gravity. The aircraft file therefore
//! carries a `<planet>`: a non-rotating sphere of radius 100 × Earth's (curvature over a 20 s run
//! below 1e-5 rad) without J2, whose GM gives exactly the aircraft's gravity at sea level (it
//! falls by 2h/R, 3e-7 per 100 m). The dynamic pressure uses dynstab's density: the constant of
//! the file, or a table of the aircraft's atmosphere against altitude (every 25 m, ±5 km about the
//! condition's altitude, the edge value held outside); Mach likewise. JSBSim's α̇
//! (`aero/alphadot-rad_sec`) comes from the previous frame's accelerations, where dynstab solves
//! the α̇ terms exactly: a small lag at JSBSim's step. The terrain is placed 1000 m below the
//! start, so the minimal landing gear written never touches during a run at altitude.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::aero::tabular::{Multiplier, TableTerm, Variable};
use crate::aero::{Aerodynamics, DragModel, LinearDerivatives, TabularAero};
use crate::aircraft::{Aircraft, Propulsion};
use crate::error::{Error, Result};
use crate::trim::{Trim, TrimTarget, trim};

mod f16;

/// Metres per foot.
pub const FOOT: f64 = 0.3048;
/// Metres per inch.
pub const INCH: f64 = 0.0254;
/// Newtons per pound-force.
pub const POUND_FORCE: f64 = 4.448_221_615_260_5;
/// Kilograms per pound-mass.
pub const POUND_MASS: f64 = 0.453_592_37;
/// Kilograms per slug (lbf·s²/ft).
pub const SLUG: f64 = POUND_FORCE / FOOT;
/// kg·m² per slug·ft².
pub const SLUG_FT2: f64 = SLUG * FOOT * FOOT;
/// kg/m³ per slug/ft³.
pub const SLUG_PER_FT3: f64 = SLUG / (FOOT * FOOT * FOOT);

/// Planet radius of the exported model, ft: 100 × Earth's, so that curvature is negligible.
const PLANET_RADIUS_FT: f64 = 2.092_564_632e9;
/// Half-width of the tabulated atmosphere about the condition's altitude, m.
const ATMOSPHERE_HALF_RANGE_M: f64 = 5000.0;
/// Altitude spacing of the tabulated atmosphere, m.
const ATMOSPHERE_STEP_M: f64 = 25.0;
/// Height of the start above the terrain, m.
const TERRAIN_CLEARANCE_M: f64 = 1000.0;
/// Channel scale without deflection limits, rad (20°).
const DEFAULT_SCALE_RAD: f64 = 0.349_065_850_398_865_9;

/// Which control the exported script moves with its 3-2-1-1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScriptSurface {
    /// Elevator.
    Elevator,
    /// Aileron.
    Aileron,
    /// Rudder.
    Rudder,
}

impl ScriptSurface {
    /// Parses `elevator`, `aileron` or `rudder`.
    pub fn parse(name: &str) -> Result<ScriptSurface> {
        match name.to_ascii_lowercase().as_str() {
            "elevator" => Ok(ScriptSurface::Elevator),
            "aileron" => Ok(ScriptSurface::Aileron),
            "rudder" => Ok(ScriptSurface::Rudder),
            other => Err(Error::InvalidInput(format!(
                "unknown surface '{other}' for the JSBSim script (expected elevator, aileron or \
                 rudder)"
            ))),
        }
    }

    /// The name dynstab's `--input` uses.
    pub fn name(self) -> &'static str {
        match self {
            ScriptSurface::Elevator => "elevator",
            ScriptSurface::Aileron => "aileron",
            ScriptSurface::Rudder => "rudder",
        }
    }
}

/// What the exported script flies: a 3-2-1-1 (+A 3 units, −A 2, +A 1, −A 1) on one surface,
/// the same as `dynstab simulate --trim --input SURFACE:3211:AMPLITUDE_DEG:UNIT:START`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScriptOptions {
    /// Surface moved.
    pub surface: ScriptSurface,
    /// Amplitude, rad (dynstab's sign convention for the surface).
    pub amplitude: f64,
    /// Unit time, s.
    pub unit: f64,
    /// Start time, s.
    pub start: f64,
    /// End of the run, s.
    pub duration: f64,
    /// JSBSim time step, s.
    pub dt: f64,
}

impl Default for ScriptOptions {
    fn default() -> Self {
        ScriptOptions {
            surface: ScriptSurface::Elevator,
            amplitude: 2f64.to_radians(),
            unit: 1.0,
            start: 1.0,
            duration: 20.0,
            dt: 0.0025,
        }
    }
}

/// Most integration steps an exported script may ask JSBSim for: 10⁷ steps (23 h at JSBSim's
/// usual 120 Hz) — beyond that a `duration`/`dt` is a typing error, not a flight test.
pub const MAX_SCRIPT_STEPS: f64 = 1e7;

impl ScriptOptions {
    /// Refuses a script JSBSim would not fly as asked: a non-finite amplitude, a non-positive
    /// unit, duration or step, a start before 0 or at or after the end, a step longer than the
    /// 3-2-1-1's unit (its one-unit pulses would fall between frames) or the duration, and more
    /// than [`MAX_SCRIPT_STEPS`] steps. Each error names the field.
    pub fn validate(&self) -> Result<()> {
        let bad = |what: String| Err(Error::InvalidInput(format!("JSBSim script: {what}")));
        if !self.amplitude.is_finite() {
            return bad(format!(
                "the amplitude must be finite, got {} rad",
                self.amplitude
            ));
        }
        for (name, v) in [
            ("unit time", self.unit),
            ("duration", self.duration),
            ("time step dt", self.dt),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(format!("the {name} must be positive and finite, got {v} s"));
            }
        }
        if !(self.start.is_finite() && self.start >= 0.0) {
            return bad(format!(
                "the start must be at least 0 s and finite, got {} s",
                self.start
            ));
        }
        if self.start >= self.duration {
            return bad(format!(
                "the 3-2-1-1 starts at {} s, at or after the end of the run ({} s): the script \
                 would never move the surface",
                self.start, self.duration
            ));
        }
        if self.dt > self.duration {
            return bad(format!(
                "the time step dt {} s is longer than the run ({} s)",
                self.dt, self.duration
            ));
        }
        if self.dt > self.unit {
            return bad(format!(
                "the time step dt {} s is longer than the 3-2-1-1's unit time {} s: its one-unit \
                 pulses would fall between JSBSim's frames",
                self.dt, self.unit
            ));
        }
        let steps = self.duration / self.dt;
        if steps > MAX_SCRIPT_STEPS {
            return bad(format!(
                "{} s at a time step dt of {} s is {steps:.3e} steps, more than the {:.0e} an \
                 exported script may ask for",
                self.duration, self.dt, MAX_SCRIPT_STEPS
            ));
        }
        Ok(())
    }

    /// When the 3-2-1-1 (7 units from its start) ends after the run does, a sentence saying
    /// that the script cuts it short.
    pub fn cut_short(&self) -> Option<String> {
        let end = self.start + 7.0 * self.unit;
        (end > self.duration).then(|| {
            format!(
                "the 3-2-1-1 ends at {end} s (start {} s + 7 units of {} s), after the end of \
                 the run at {} s: the script flies only part of it",
                self.start, self.unit, self.duration
            )
        })
    }
}

/// The three files of an exported JSBSim model, as text.
#[derive(Debug, Clone, PartialEq)]
pub struct JsbsimModel {
    /// File-safe model name (folder and file names).
    pub name: String,
    /// `aircraft/NAME/NAME.xml`.
    pub aircraft_xml: String,
    /// `aircraft/NAME/trim.xml`: the initial condition at dynstab's trim.
    pub initial_condition_xml: String,
    /// `scripts/NAME-3211.xml`.
    pub script_xml: String,
    /// The trim the initial condition and trim commands come from.
    pub trim: Trim,
}

impl JsbsimModel {
    /// Paths of the three files relative to the JSBSim root folder.
    pub fn relative_paths(&self) -> [PathBuf; 3] {
        let dir = Path::new("aircraft").join(&self.name);
        [
            dir.join(format!("{}.xml", self.name)),
            dir.join("trim.xml"),
            Path::new("scripts").join(format!("{}-3211.xml", self.name)),
        ]
    }

    /// Writes the three files under `root` (folders created) as one
    /// ([`crate::files::write_all_atomic`]: all checked and written before any replaces its
    /// predecessor, so a failure leaves a previous export whole); refuses to overwrite any of
    /// `inputs`. Returns the paths written.
    pub fn write(&self, root: &Path, inputs: &[&Path]) -> Result<Vec<PathBuf>> {
        let texts = [
            self.aircraft_xml.as_str(),
            self.initial_condition_xml.as_str(),
            self.script_xml.as_str(),
        ];
        let files: Vec<(PathBuf, &str)> = self
            .relative_paths()
            .iter()
            .zip(texts)
            .map(|(rel, text)| (root.join(rel), text))
            .collect();
        crate::files::write_all_atomic(&files, inputs)
    }
}

/// A file-safe version of an aircraft name: letters, digits, `-` and `_` kept, anything else
/// replaced by `_` (an empty name becomes `aircraft`).
pub fn file_safe_name(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() { "aircraft".into() } else { s }
}

/// Builds the JSBSim model of `aircraft`, trimmed in level flight at its reference condition
/// (the same trim `dynstab simulate --trim` starts from), with a script flying `script`.
///
/// Supported: the linear derivative model (as JSBSim functions), the tabular model (as
/// JSBSim tables, at most 3 variables per table) and the built-in F-16's tables and engine
/// (module `f16`), with simple thrust or the F-16's engine. Other models defined in code and
/// other engine models are refused with an error saying so.
///
/// Every export carries a JSBSim engine that gives no thrust (an electric engine of 0 W with a
/// direct thruster): JSBSim's `FGLinearization` reads engine 0 and fails without one, and it
/// provides `fcs/throttle-cmd-norm`, the F-16's throttle.
pub fn export(aircraft: &Aircraft, script: &ScriptOptions) -> Result<JsbsimModel> {
    script.validate()?;
    // What is written must be what JSBSim (and dynstab's own reader) would accept: a rigid
    // body, positive gravity (an aircraft built in code has not necessarily been checked).
    aircraft.validate()?;
    let f16_engine = match &aircraft.propulsion {
        Propulsion::Model(m) if f16::is_f16_engine(m.as_ref()) => true,
        Propulsion::Model(_) => {
            return Err(Error::InvalidInput(format!(
                "JSBSim export: '{}' has an engine model other than the built-in F-16's; only \
                 simple thrust (constant or trim) and the F-16 engine are exported",
                aircraft.name
            )));
        }
        _ => false,
    };
    let aero = aero_xml(aircraft, f16_engine)?;
    let trimmed = trim(aircraft, &TrimTarget::level(aircraft))?;
    let engine = if f16_engine {
        let throttle = trimmed.throttle.ok_or_else(|| {
            Error::Physics(format!(
                "JSBSim export: the trim of '{}' has no throttle for its engine",
                aircraft.name
            ))
        })?;
        Some(EngineTrim {
            throttle,
            power: crate::propulsion::F16Engine::commanded_power(throttle),
        })
    } else {
        None
    };
    let channels = Channels::of(aircraft);
    check_commands(&channels, &trimmed, script)?;
    let name = file_safe_name(&aircraft.name);
    let aircraft_xml = aircraft_xml(aircraft, &name, &channels, &trimmed, engine, &aero);
    let initial_condition_xml = initial_condition_xml(&trimmed);
    let script_xml = script_xml(&name, &channels, &trimmed, engine, script);
    Ok(JsbsimModel {
        name,
        aircraft_xml,
        initial_condition_xml,
        script_xml,
        trim: trimmed,
    })
}

/// Refuses normalised commands beyond ±1 (JSBSim's range of `fcs/*-cmd-norm` and of its trim
/// commands): the trim elevator over the channel's scale, and the script's 3-2-1-1 on top of
/// the trim (elevator) or alone (aileron, rudder).
fn check_commands(c: &Channels, t: &Trim, o: &ScriptOptions) -> Result<()> {
    let pitch_trim = t.elevator / c.elevator.0;
    if pitch_trim.is_nan() || pitch_trim.abs() > 1.0 {
        return Err(Error::Physics(format!(
            "JSBSim export: the trim elevator {:.3} deg is beyond the channel's scale ±{:.3} deg \
             (normalised pitch-trim command {pitch_trim:.4}, JSBSim's commands are within ±1)",
            t.elevator.to_degrees(),
            c.elevator.0.to_degrees()
        )));
    }
    let (scale, trim) = match o.surface {
        ScriptSurface::Elevator => (c.elevator.0, pitch_trim),
        ScriptSurface::Aileron => (c.aileron.0, 0.0),
        ScriptSurface::Rudder => (c.rudder.0, 0.0),
    };
    let norm = o.amplitude.abs() / scale;
    let peak = trim.abs() + norm;
    if peak.is_nan() || peak > 1.0 {
        return Err(Error::InvalidInput(format!(
            "JSBSim script: the 3-2-1-1 amplitude {} deg on the {} (scale ±{:.3} deg{}) commands \
             a normalised {peak:.4}, beyond JSBSim's ±1: at most {:.4} deg",
            o.amplitude.to_degrees(),
            o.surface.name(),
            scale.to_degrees(),
            if trim != 0.0 {
                format!(", on top of the trim's {trim:.4}")
            } else {
                String::new()
            },
            ((1.0 - trim.abs()) * scale).to_degrees()
        )));
    }
    Ok(())
}

/// The F-16 engine at the trim: throttle (0…1) and power level (%).
#[derive(Debug, Clone, Copy)]
struct EngineTrim {
    throttle: f64,
    power: f64,
}

/// Scale (rad per unit normalised command) and clip limits (rad) of the three channels.
#[derive(Debug, Clone, Copy)]
struct Channels {
    elevator: (f64, Option<(f64, f64)>),
    aileron: (f64, Option<(f64, f64)>),
    rudder: (f64, Option<(f64, f64)>),
}

impl Channels {
    fn of(a: &Aircraft) -> Channels {
        let scale = |lim: Option<(f64, f64)>| {
            (
                lim.map_or(DEFAULT_SCALE_RAD, |(lo, hi): (f64, f64)| {
                    lo.abs().max(hi.abs())
                }),
                lim,
            )
        };
        Channels {
            elevator: scale(a.limits.elevator),
            aileron: scale(a.limits.aileron),
            rudder: scale(a.limits.rudder),
        }
    }
}

/// Formats a number for XML: the shortest representation that reads back to the same f64.
fn num(x: f64) -> String {
    format!("{x:?}")
}

/// XML-escapes text.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn aircraft_xml(
    a: &Aircraft,
    name: &str,
    channels: &Channels,
    t: &Trim,
    engine: Option<EngineTrim>,
    aero: &str,
) -> String {
    let r = &a.reference;
    let m = &a.mass;
    let x_ref_in = r.moment_reference * r.chord / INCH;
    let x_cg_in = a.xcg() * r.chord / INCH;
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<?xml version="1.0"?>
<!-- Written by dynstab (export jsbsim) from aircraft '{title}'. English units, converted from
     dynstab's SI: ft = 0.3048 m, in = 0.0254 m, slug = 14.5939 kg, lbf = 4.44822 N.
     Structural frame: x aft from the reference chord's leading edge, y right, z up (in).
     Forces in body X Y Z, moments in body ROLL PITCH YAW about AERORP (dynstab's signs).
     Controls (rad, dynstab's signs): fcs/dynstab-elevator-rad (trailing edge down),
     fcs/dynstab-aileron-rad (right aileron trailing edge down; = -scale*(aileron-cmd-norm +
     roll-trim-cmd-norm)), fcs/dynstab-rudder-rad (trailing edge left). -->
<fdm_config name="{name}" version="2.0" release="ALPHA">
  <fileheader>
    <author>dynstab export</author>
    <description>{title}: dynstab's {kind} aerodynamic model</description>
  </fileheader>

  <!-- dynstab's world: no rotation, no J2, a sphere 100 x Earth's radius (negligible
       curvature), GM giving g = {g} m/s2 at sea level. -->
  <planet name="dynstab-flat">
    <equatorial_radius unit="FT">{radius}</equatorial_radius>
    <polar_radius unit="FT">{radius}</polar_radius>
    <rotation_rate unit="RAD/SEC">0.0</rotation_rate>
    <GM unit="FT3/SEC2">{gm}</GM>
    <J2>0.0</J2>
  </planet>

  <metrics>
    <wingarea unit="FT2">{area}</wingarea>
    <wingspan unit="FT">{span}</wingspan>
    <chord unit="FT">{chord}</chord>
    <htailarea unit="FT2">0</htailarea>
    <htailarm unit="FT">0</htailarm>
    <vtailarea unit="FT2">0</vtailarea>
    <vtailarm unit="FT">0</vtailarm>
    <location name="AERORP" unit="IN"><x>{x_ref}</x><y>0</y><z>0</z></location>
    <location name="EYEPOINT" unit="IN"><x>{x_cg}</x><y>0</y><z>0</z></location>
    <location name="VRP" unit="IN"><x>{x_cg}</x><y>0</y><z>0</z></location>
  </metrics>

  <!-- ixz is dynstab's Ixz = integral of x z dm in body axes -->
  <mass_balance negated_crossproduct_inertia="false">
    <ixx unit="SLUG*FT2">{ixx}</ixx>
    <iyy unit="SLUG*FT2">{iyy}</iyy>
    <izz unit="SLUG*FT2">{izz}</izz>
    <ixy unit="SLUG*FT2">0</ixy>
    <ixz unit="SLUG*FT2">{ixz}</ixz>
    <iyz unit="SLUG*FT2">0</iyz>
    <emptywt unit="LBS">{weight}</emptywt>
    <location name="CG" unit="IN"><x>{x_cg}</x><y>0</y><z>0</z></location>
  </mass_balance>
"#,
        title = escape(&a.name),
        kind = a.aero.kind(),
        g = num(a.gravity),
        radius = num(PLANET_RADIUS_FT),
        gm = num(a.gravity / FOOT * PLANET_RADIUS_FT * PLANET_RADIUS_FT),
        area = num(r.area / (FOOT * FOOT)),
        span = num(r.span / FOOT),
        chord = num(r.chord / FOOT),
        x_ref = num(x_ref_in),
        x_cg = num(x_cg_in),
        ixx = num(m.Ixx / SLUG_FT2),
        iyy = num(m.Iyy / SLUG_FT2),
        izz = num(m.Izz / SLUG_FT2),
        ixz = num(m.Ixz / SLUG_FT2),
        weight = num(m.mass / POUND_MASS),
    );
    s.push_str(&ground_reactions_xml(a, x_cg_in));
    s.push_str(NULL_ENGINE_XML);
    s.push_str(&flight_control_xml(channels, t, engine));
    let thrust = match engine {
        Some(_) => f16::thrust_function_xml(),
        None => prop("fcs/dynstab-thrust-lbs"),
    };
    let _ = write!(
        s,
        r#"
  <!-- Thrust along body x through the CG (lbf). -->
  <external_reactions>
    <force name="thrust" frame="BODY" unit="LBS">
      <function>
        {thrust}
      </function>
      <location unit="IN"><x>{x_cg}</x><y>0</y><z>0</z></location>
      <direction><x>1</x><y>0</y><z>0</z></direction>
    </force>
  </external_reactions>
"#,
        x_cg = num(x_cg_in)
    );
    s.push_str(aero);
    s.push_str("</fdm_config>\n");
    s
}

/// Three spring-damper contacts (nose and two mains) below the CG: enough for JSBSim to load
/// and hold the aircraft on the ground, not a landing-gear model.
fn ground_reactions_xml(a: &Aircraft, x_cg_in: f64) -> String {
    let b_in = a.reference.span / INCH;
    let weight_lbf = a.weight() / POUND_FORCE;
    // Static deflection about 0.3 ft on each of three gears, damping ratio about 0.5.
    let spring = weight_lbf;
    let damping = 2.0 * 0.5 * (spring * a.mass.mass / SLUG / 3.0).sqrt();
    let z = -0.08 * b_in;
    let mut s = String::from("\n  <ground_reactions>\n");
    for (name, x, y) in [
        ("NOSE", x_cg_in - 0.15 * b_in, 0.0),
        ("LEFT_MAIN", x_cg_in + 0.05 * b_in, -0.15 * b_in),
        ("RIGHT_MAIN", x_cg_in + 0.05 * b_in, 0.15 * b_in),
    ] {
        let _ = write!(
            s,
            r#"    <contact type="BOGEY" name="{name}">
      <location unit="IN"><x>{x}</x><y>{y}</y><z>{z}</z></location>
      <static_friction>0.8</static_friction>
      <dynamic_friction>0.5</dynamic_friction>
      <rolling_friction>0.02</rolling_friction>
      <spring_coeff unit="LBS/FT">{spring}</spring_coeff>
      <damping_coeff unit="LBS/FT/SEC">{damping}</damping_coeff>
      <max_steer unit="DEG">0</max_steer>
      <brake_group>NONE</brake_group>
      <retractable>0</retractable>
    </contact>
"#,
            x = num(x),
            y = num(y),
            z = num(z),
            spring = num(spring),
            damping = num(damping),
        );
    }
    s.push_str("  </ground_reactions>\n");
    s
}

/// One control channel: normalised command + trim command → scale → clip → dynstab deflection
/// `fcs/dynstab-CHANNEL-rad`, also written to `outputs`; `extra` is appended inside the channel.
fn channel_xml(
    s: &mut String,
    channel: &str,
    inputs: [&str; 2],
    sign: f64,
    (scale, limits): (f64, Option<(f64, f64)>),
    outputs: &[&str],
    extra: &str,
) {
    let _ = writeln!(s, "    <channel name=\"{channel}\">");
    let _ = writeln!(
        s,
        "      <summer name=\"fcs/dynstab-{channel}-sum\">\n        <input>{}</input>\n        \
         <input>{}</input>\n      </summer>",
        inputs[0], inputs[1]
    );
    let _ = writeln!(
        s,
        "      <pure_gain name=\"fcs/dynstab-{channel}-rad\">\n        \
         <input>fcs/dynstab-{channel}-sum</input>\n        <gain>{}</gain>",
        num(sign * scale)
    );
    if let Some((lo, hi)) = limits {
        let _ = writeln!(
            s,
            "        <clipto><min>{}</min><max>{}</max></clipto>",
            num(lo),
            num(hi)
        );
    }
    for out in outputs {
        let _ = writeln!(s, "        <output>{out}</output>");
    }
    let _ = writeln!(s, "      </pure_gain>");
    s.push_str(extra);
    let _ = writeln!(s, "    </channel>");
}

/// A JSBSim engine without thrust (electric, 0 W, direct thruster) and without fuel: JSBSim's
/// FGLinearization needs engine 0, and it defines `fcs/throttle-cmd-norm`.
const NULL_ENGINE_XML: &str = r#"
  <!-- No thrust: present because JSBSim's FGLinearization reads engine 0 (and for
       fcs/throttle-cmd-norm). The thrust is the external force below. -->
  <propulsion>
    <engine>
      <electric_engine name="dynstab-null-engine">
        <power unit="WATTS">0</power>
      </electric_engine>
      <thruster>
        <direct name="dynstab-null-thruster"/>
        <location unit="IN"><x>0</x><y>0</y><z>0</z></location>
        <orient unit="DEG"><roll>0</roll><pitch>0</pitch><yaw>0</yaw></orient>
      </thruster>
    </engine>
  </propulsion>
"#;

fn flight_control_xml(c: &Channels, t: &Trim, engine: Option<EngineTrim>) -> String {
    let mut s = String::from(
        "\n  <!-- dynstab deflections (rad) = scale x (pilot command + JSBSim trim command);\n       \
         aileron with a minus sign (a positive JSBSim aileron command rolls right). -->\n  \
         <flight_control name=\"dynstab\">\n",
    );
    let _ = writeln!(
        s,
        "    <property value=\"0\">fcs/dynstab-thrust-change-lbs</property>"
    );
    if let Some(e) = engine {
        s.push_str(&f16::power_property_xml(e.power));
    }
    channel_xml(
        &mut s,
        "elevator",
        ["fcs/elevator-cmd-norm", "fcs/pitch-trim-cmd-norm"],
        1.0,
        c.elevator,
        &["fcs/elevator-pos-rad"],
        "",
    );
    channel_xml(
        &mut s,
        "aileron",
        ["fcs/aileron-cmd-norm", "fcs/roll-trim-cmd-norm"],
        -1.0,
        c.aileron,
        &["fcs/right-aileron-pos-rad"],
        "      <pure_gain name=\"fcs/dynstab-left-aileron-rad\">\n        \
         <input>fcs/dynstab-aileron-rad</input>\n        <gain>-1</gain>\n        \
         <output>fcs/left-aileron-pos-rad</output>\n      </pure_gain>\n",
    );
    channel_xml(
        &mut s,
        "rudder",
        ["fcs/rudder-cmd-norm", "fcs/yaw-trim-cmd-norm"],
        1.0,
        c.rudder,
        &["fcs/rudder-pos-rad"],
        "",
    );
    match engine {
        Some(e) => s.push_str(&f16::engine_channel_xml(e.power)),
        None => {
            let _ = write!(
                s,
                "    <channel name=\"thrust\">\n      <summer name=\"fcs/dynstab-thrust-lbs\">\n        \
                 <input>fcs/dynstab-thrust-change-lbs</input>\n        <bias>{}</bias>\n      \
                 </summer>\n    </channel>\n",
                num(t.thrust / POUND_FORCE)
            );
        }
    }
    s.push_str("  </flight_control>\n");
    s
}

/// A `<property>` element.
fn prop(name: &str) -> String {
    format!("<property>{name}</property>")
}

/// A `<value>` element.
fn val(x: f64) -> String {
    format!("<value>{}</value>", num(x))
}

/// A named function of one expression.
fn function(name: &str, description: &str, expression: &str) -> String {
    format!(
        "    <function name=\"{name}\">\n      <description>{}</description>\n      {expression}\n    \
         </function>\n",
        escape(description)
    )
}

/// `<sum>` of terms (a single term is returned as is; none gives 0).
fn sum(terms: &[String]) -> String {
    match terms.len() {
        0 => val(0.0),
        1 => terms[0].clone(),
        _ => format!("<sum>{}</sum>", terms.concat()),
    }
}

/// `<product>` of factors.
fn product(factors: &[String]) -> String {
    format!("<product>{}</product>", factors.concat())
}

/// The property each tabular variable and multiplier reads.
fn variable_property(v: Variable) -> &'static str {
    match v {
        Variable::Alpha => "aero/alpha-rad",
        Variable::Beta => "aero/beta-rad",
        Variable::Mach => "aero/dynstab/mach",
        Variable::UHat => "aero/dynstab/u-hat",
        Variable::Elevator => "fcs/dynstab-elevator-rad",
        Variable::Aileron => "fcs/dynstab-aileron-rad",
        Variable::Rudder => "fcs/dynstab-rudder-rad",
    }
}

const P_HAT: &str = "aero/dynstab/p-hat";
const Q_HAT: &str = "aero/dynstab/q-hat";
const R_HAT: &str = "aero/dynstab/r-hat";
const ALPHADOT_HAT: &str = "aero/dynstab/alphadot-hat";
const U_HAT: &str = "aero/dynstab/u-hat";
const ALPHA: &str = "aero/alpha-rad";
const BETA: &str = "aero/beta-rad";
const ELEVATOR: &str = "fcs/dynstab-elevator-rad";
const AILERON: &str = "fcs/dynstab-aileron-rad";
const RUDDER: &str = "fcs/dynstab-rudder-rad";

/// A 1-D table of `f(h)` against `position/h-sl-ft` over ±5 km of the condition's altitude
/// (inside the atmosphere model's range), or a constant when `f` does not vary.
fn altitude_table(a: &Aircraft, f: impl Fn(f64) -> f64) -> String {
    let h0 = a.condition.altitude;
    let lo = (h0 - ATMOSPHERE_HALF_RANGE_M).max(crate::atmosphere::MIN_ALTITUDE);
    let hi = (h0 + ATMOSPHERE_HALF_RANGE_M).min(crate::atmosphere::MAX_ALTITUDE);
    let n = ((hi - lo) / ATMOSPHERE_STEP_M).ceil() as usize;
    let rows: Vec<(f64, f64)> = (0..=n)
        .map(|i| {
            let h = (lo + i as f64 * ATMOSPHERE_STEP_M).min(hi);
            (h, f(h))
        })
        .collect();
    if rows.iter().all(|r| r.1 == rows[0].1) {
        return val(rows[0].1);
    }
    let mut s = String::from(
        "<table>\n        <independentVar lookup=\"row\">position/h-sl-ft</independentVar>\n        \
         <tableData>\n",
    );
    for (h, v) in rows {
        let _ = writeln!(s, "          {} {}", num(h / FOOT), num(v));
    }
    s.push_str("        </tableData>\n      </table>");
    s
}

/// Air data and nondimensional rates every model uses (pre-functions of `<aerodynamics>`).
fn air_data_xml(a: &Aircraft) -> String {
    let r = &a.reference;
    let v0 = a.condition.speed / FOOT;
    let inv_vt = "<quotient><value>1</value><property>velocities/vt-fps</property></quotient>";
    let rate = |name: &str, rate: &str, length_m: f64, what: &str| {
        function(
            name,
            &format!("{what} (dynstab's nondimensional rate)"),
            &product(&[prop(rate), val(length_m / FOOT / 2.0), inv_vt.into()]),
        )
    };
    let mut s = String::new();
    s.push_str(&function(
        "aero/dynstab/rho-slug_ft3",
        "density of dynstab's atmosphere (slug/ft3)",
        &altitude_table(a, |h| a.density_at(h) / SLUG_PER_FT3),
    ));
    s.push_str(&function(
        "aero/dynstab/speed-of-sound-fps",
        "speed of sound of dynstab's atmosphere (ft/s)",
        &altitude_table(a, |h| a.speed_of_sound_at(h) / FOOT),
    ));
    s.push_str(&function(
        "aero/dynstab/qbar-area-lbs",
        "dynamic pressure times wing area, 0.5 rho Vt^2 S (lbf)",
        &product(&[
            val(0.5 * r.area / (FOOT * FOOT)),
            prop("aero/dynstab/rho-slug_ft3"),
            prop("velocities/vt-fps"),
            prop("velocities/vt-fps"),
        ]),
    ));
    s.push_str(&function(
        "aero/dynstab/mach",
        "Mach number in dynstab's atmosphere",
        &format!(
            "<quotient>{}{}</quotient>",
            prop("velocities/vt-fps"),
            prop("aero/dynstab/speed-of-sound-fps")
        ),
    ));
    s.push_str(&function(
        U_HAT,
        "u-hat = (Vt - V0)/V0",
        &format!(
            "<quotient><difference>{}{}</difference>{}</quotient>",
            prop("velocities/vt-fps"),
            val(v0),
            val(v0)
        ),
    ));
    s.push_str(&rate(P_HAT, "velocities/p-aero-rad_sec", r.span, "p b/2V"));
    s.push_str(&rate(Q_HAT, "velocities/q-aero-rad_sec", r.chord, "q c/2V"));
    s.push_str(&rate(R_HAT, "velocities/r-aero-rad_sec", r.span, "r b/2V"));
    s.push_str(&rate(
        ALPHADOT_HAT,
        "aero/alphadot-rad_sec",
        r.chord,
        "alphadot c/2V",
    ));
    s
}

/// `coef · property` terms, zero coefficients left out.
fn linear_terms(terms: &[(f64, &str)]) -> Vec<String> {
    terms
        .iter()
        .filter(|(c, _)| *c != 0.0)
        .map(|(c, p)| product(&[val(*c), prop(p)]))
        .collect()
}

/// The six coefficients of the linear model as functions `aero/dynstab/CL` … `Cn`.
fn linear_coefficients_xml(d: &LinearDerivatives) -> String {
    let with_constant = |c0: f64, terms: &[(f64, &str)]| {
        let mut t = vec![val(c0)];
        t.extend(linear_terms(terms));
        sum(&t)
    };
    let mut s = String::new();
    s.push_str(&function(
        "aero/dynstab/CL-quasi-steady",
        "CL0 + CL_alpha a + CL_q q-hat + CL_u u-hat + CL_de de",
        &with_constant(
            d.CL0,
            &[
                (d.CL_alpha, ALPHA),
                (d.CL_q, Q_HAT),
                (d.CL_u, U_HAT),
                (d.CL_de, ELEVATOR),
            ],
        ),
    ));
    s.push_str(&function(
        "aero/dynstab/CL",
        "quasi-steady CL + CL_alphadot alphadot-hat",
        &sum(&[
            prop("aero/dynstab/CL-quasi-steady"),
            product(&[val(d.CL_alphadot), prop(ALPHADOT_HAT)]),
        ]),
    ));
    let drag = match d.drag_model() {
        DragModel::Polar {
            oswald,
            aspect_ratio,
        } => sum(&[
            val(d.CD0),
            product(&[
                val(1.0 / (std::f64::consts::PI * oswald * aspect_ratio)),
                prop("aero/dynstab/CL-quasi-steady"),
                prop("aero/dynstab/CL-quasi-steady"),
            ]),
        ]),
        DragModel::Linear => with_constant(
            d.CD0,
            &[(d.CD_alpha, ALPHA), (d.CD_u, U_HAT), (d.CD_de, ELEVATOR)],
        ),
    };
    s.push_str(&function(
        "aero/dynstab/CD",
        "CD0 + CL_qs^2/(pi e AR) (polar) or CD0 + CD_alpha a + CD_u u-hat + CD_de de",
        &drag,
    ));
    let lateral = |name: &str, what: &str, c: [f64; 5]| {
        function(
            name,
            what,
            &with_constant(
                0.0,
                &[
                    (c[0], BETA),
                    (c[1], P_HAT),
                    (c[2], R_HAT),
                    (c[3], AILERON),
                    (c[4], RUDDER),
                ],
            ),
        )
    };
    s.push_str(&lateral(
        "aero/dynstab/CY",
        "CY_beta b + CY_p p-hat + CY_r r-hat + CY_da da + CY_dr dr",
        [d.CY_beta, d.CY_p, d.CY_r, d.CY_da, d.CY_dr],
    ));
    s.push_str(&lateral(
        "aero/dynstab/Cl",
        "Cl_beta b + Cl_p p-hat + Cl_r r-hat + Cl_da da + Cl_dr dr",
        [d.Cl_beta, d.Cl_p, d.Cl_r, d.Cl_da, d.Cl_dr],
    ));
    s.push_str(&function(
        "aero/dynstab/Cm",
        "Cm0 + Cm_alpha a + Cm_alphadot alphadot-hat + Cm_q q-hat + Cm_u u-hat + Cm_de de",
        &with_constant(
            d.Cm0,
            &[
                (d.Cm_alpha, ALPHA),
                (d.Cm_alphadot, ALPHADOT_HAT),
                (d.Cm_q, Q_HAT),
                (d.Cm_u, U_HAT),
                (d.Cm_de, ELEVATOR),
            ],
        ),
    ));
    s.push_str(&lateral(
        "aero/dynstab/Cn",
        "Cn_beta b + Cn_p p-hat + Cn_r r-hat + Cn_da da + Cn_dr dr",
        [d.Cn_beta, d.Cn_p, d.Cn_r, d.Cn_da, d.Cn_dr],
    ));
    s
}

/// One tabular term as a JSBSim `<table>` (1 to 3 variables) or a value (none).
fn table_xml(term: &TableTerm) -> Result<String> {
    let g = &term.grid;
    let vars = &term.variables;
    let var = |k: usize, lookup: &str| {
        format!(
            "        <independentVar lookup=\"{lookup}\">{}</independentVar>\n",
            variable_property(vars[k])
        )
    };
    // Values are row-major, last axis fastest (numerics::interp::Grid).
    let at = |idx: &[usize]| {
        let mut flat = 0;
        for (k, i) in idx.iter().enumerate() {
            flat = flat * g.axis(k).len() + i;
        }
        g.values()[flat]
    };
    let two_d = |s: &mut String, fixed: &[usize]| {
        let (rows, cols) = (g.axis(fixed.len()), g.axis(fixed.len() + 1));
        s.push_str("          ");
        for c in cols {
            let _ = write!(s, " {}", num(*c));
        }
        s.push('\n');
        for (i, r) in rows.iter().enumerate() {
            let _ = write!(s, "          {}", num(*r));
            for j in 0..cols.len() {
                let mut idx = fixed.to_vec();
                idx.extend([i, j]);
                let _ = write!(s, " {}", num(at(&idx)));
            }
            s.push('\n');
        }
    };
    let mut s = String::from("<table>\n");
    match vars.len() {
        0 => return Ok(val(g.values()[0])),
        1 => {
            s.push_str(&var(0, "row"));
            s.push_str("        <tableData>\n");
            for (i, x) in g.axis(0).iter().enumerate() {
                let _ = writeln!(s, "          {} {}", num(*x), num(at(&[i])));
            }
            s.push_str("        </tableData>\n");
        }
        2 => {
            s.push_str(&var(0, "row"));
            s.push_str(&var(1, "column"));
            s.push_str("        <tableData>\n");
            two_d(&mut s, &[]);
            s.push_str("        </tableData>\n");
        }
        3 => {
            // JSBSim's 3-D table: breakPoint = the "table" variable (our first), each a 2-D
            // table of the other two.
            s.push_str(&var(1, "row"));
            s.push_str(&var(2, "column"));
            s.push_str(&var(0, "table"));
            for (i, bp) in g.axis(0).iter().enumerate() {
                let _ = writeln!(s, "        <tableData breakPoint=\"{}\">", num(*bp));
                two_d(&mut s, &[i]);
                s.push_str("        </tableData>\n");
            }
        }
        n => {
            return Err(Error::InvalidInput(format!(
                "JSBSim export: {} has {n} variables; JSBSim tables have at most 3",
                term.name
            )));
        }
    }
    s.push_str("      </table>");
    Ok(s)
}

/// The six coefficients of the tabular model: each a sum of `multiplier · table` terms.
fn tabular_coefficients_xml(t: &TabularAero) -> Result<String> {
    let mut by_coefficient: Vec<(&str, Vec<String>)> = ["CL", "CD", "CY", "Cl", "Cm", "Cn"]
        .iter()
        .map(|c| (*c, Vec::new()))
        .collect();
    for term in t.terms() {
        let table = table_xml(term)?;
        let expression = match term.multiplier {
            Multiplier::One => table,
            Multiplier::PHat => product(&[prop(P_HAT), table]),
            Multiplier::QHat => product(&[prop(Q_HAT), table]),
            Multiplier::RHat => product(&[prop(R_HAT), table]),
            Multiplier::AlphadotHat => product(&[prop(ALPHADOT_HAT), table]),
        };
        let slot = by_coefficient
            .iter_mut()
            .find(|(c, _)| *c == term.coefficient.name());
        // Invariant: every Coefficient's name is one of the six listed above.
        if let Some((_, list)) = slot {
            list.push(expression);
        }
    }
    let mut s = String::new();
    for (c, terms) in by_coefficient {
        s.push_str(&function(
            &format!("aero/dynstab/{c}"),
            &format!("{c}: sum of dynstab's tables for {c}"),
            &sum(&terms),
        ));
    }
    Ok(s)
}

/// The `<aerodynamics>` element: air data, the six coefficients, the body-axis forces and
/// moments.
fn aero_xml(a: &Aircraft, f16_engine: bool) -> Result<String> {
    let (coefficients, body_axes) = match &a.aero {
        Aerodynamics::Linear(d) => (linear_coefficients_xml(d), false),
        Aerodynamics::Tabular(t) => (tabular_coefficients_xml(t)?, false),
        Aerodynamics::Model(m) if f16::is_f16_aero(m.as_ref()) => (f16::coefficients_xml(), true),
        Aerodynamics::Model(_) => {
            return Err(Error::InvalidInput(format!(
                "JSBSim export: '{}' has an aerodynamic model defined in code (not the linear \
                 or tabular model of an aircraft file, nor the built-in F-16), which cannot be \
                 written as JSBSim functions",
                a.name
            )));
        }
    };
    let (gyro_pitch, gyro_yaw) = if f16_engine {
        f16::gyroscopic_xml()
    } else {
        (String::new(), String::new())
    };
    let r = &a.reference;
    let qs = prop("aero/dynstab/qbar-area-lbs");
    let sin_a = format!("<sin>{}</sin>", prop(ALPHA));
    let cos_a = format!("<cos>{}</cos>", prop(ALPHA));
    let axis = |name: &str, description: &str, expression: String, extra: &str| {
        let body = function(
            &format!("aero/dynstab/force-{}", name.to_ascii_lowercase()),
            description,
            &expression,
        ) + extra;
        format!(
            "    <axis name=\"{name}\">\n  {}    </axis>\n",
            body.replace('\n', "\n  ").trim_end_matches("  ")
        )
    };
    let mut s = String::from("\n  <aerodynamics>\n");
    s.push_str(&air_data_xml(a));
    s.push_str(&coefficients);
    if body_axes {
        for (name, c) in [("X", "CX"), ("Y", "CY"), ("Z", "CZ")] {
            s.push_str(&axis(
                name,
                &format!("{name} = qbar S {c} (lbf, body axes)"),
                product(&[qs.clone(), prop(&format!("aero/dynstab/{c}"))]),
                "",
            ));
        }
    } else {
        s.push_str(&axis(
            "X",
            "X = qbar S (CL sin(alpha) - CD cos(alpha)) (lbf)",
            product(&[
                qs.clone(),
                format!(
                    "<difference>{}{}</difference>",
                    product(&[prop("aero/dynstab/CL"), sin_a.clone()]),
                    product(&[prop("aero/dynstab/CD"), cos_a.clone()])
                ),
            ]),
            "",
        ));
        s.push_str(&axis(
            "Y",
            "Y = qbar S CY (lbf)",
            product(&[qs.clone(), prop("aero/dynstab/CY")]),
            "",
        ));
        s.push_str(&axis(
            "Z",
            "Z = -qbar S (CL cos(alpha) + CD sin(alpha)) (lbf)",
            product(&[
                val(-1.0),
                qs.clone(),
                sum(&[
                    product(&[prop("aero/dynstab/CL"), cos_a]),
                    product(&[prop("aero/dynstab/CD"), sin_a]),
                ]),
            ]),
            "",
        ));
    }
    s.push_str(&axis(
        "ROLL",
        "L = qbar S b Cl (ft lbf, about AERORP)",
        product(&[qs.clone(), val(r.span / FOOT), prop("aero/dynstab/Cl")]),
        "",
    ));
    s.push_str(&axis(
        "PITCH",
        "M = qbar S c Cm (ft lbf, about AERORP)",
        product(&[qs.clone(), val(r.chord / FOOT), prop("aero/dynstab/Cm")]),
        &gyro_pitch,
    ));
    s.push_str(&axis(
        "YAW",
        "N = qbar S b Cn (ft lbf, about AERORP)",
        product(&[qs, val(r.span / FOOT), prop("aero/dynstab/Cn")]),
        &gyro_yaw,
    ));
    s.push_str("  </aerodynamics>\n");
    Ok(s)
}

/// The initial condition at the trim: body velocities, attitude, altitude (ft above the
/// planet's sea level), terrain 1000 m below.
fn initial_condition_xml(t: &Trim) -> String {
    let st = t.state();
    format!(
        r#"<?xml version="1.0"?>
<!-- dynstab's level trim: V = {v} m/s, alpha = {alpha} rad, theta = {theta} rad,
     elevator = {de} rad, thrust = {thrust} N, altitude = {h} m. English units below. -->
<initialize name="trim">
  <ubody unit="FT/SEC">{u}</ubody>
  <vbody unit="FT/SEC">0.0</vbody>
  <wbody unit="FT/SEC">{w}</wbody>
  <phi unit="RAD">0.0</phi>
  <theta unit="RAD">{theta}</theta>
  <psi unit="RAD">0.0</psi>
  <p unit="RAD/SEC">0.0</p>
  <q unit="RAD/SEC">0.0</q>
  <r unit="RAD/SEC">0.0</r>
  <latitude unit="RAD">0.0</latitude>
  <longitude unit="RAD">0.0</longitude>
  <elevation unit="FT">{terrain}</elevation>
  <altitudeMSL unit="FT">{h_ft}</altitudeMSL>
</initialize>
"#,
        v = num(t.speed),
        alpha = num(t.alpha),
        theta = num(t.theta),
        de = num(t.elevator),
        thrust = num(t.thrust),
        h = num(t.altitude),
        u = num(st.u / FOOT),
        w = num(st.w / FOOT),
        terrain = num((t.altitude - TERRAIN_CLEARANCE_M) / FOOT),
        h_ft = num(t.altitude / FOOT),
    )
}

/// The 3-2-1-1 script: trim commands set before the initial condition is run, integrators
/// chosen, and one event per switch of the input.
fn script_xml(
    name: &str,
    c: &Channels,
    t: &Trim,
    engine: Option<EngineTrim>,
    o: &ScriptOptions,
) -> String {
    let (command, scale, sign) = match o.surface {
        ScriptSurface::Elevator => ("fcs/elevator-cmd-norm", c.elevator.0, 1.0),
        ScriptSurface::Aileron => ("fcs/aileron-cmd-norm", c.aileron.0, -1.0),
        ScriptSurface::Rudder => ("fcs/rudder-cmd-norm", c.rudder.0, 1.0),
    };
    let norm = sign * o.amplitude / scale;
    let u = o.unit;
    let switches = [
        (o.start, norm, "+A for 3 units"),
        (o.start + 3.0 * u, -norm, "-A for 2 units"),
        (o.start + 5.0 * u, norm, "+A for 1 unit"),
        (o.start + 6.0 * u, -norm, "-A for 1 unit"),
        (o.start + 7.0 * u, 0.0, "back to trim"),
    ];
    let mut events = String::new();
    for (i, (time, value, what)) in switches.iter().enumerate() {
        // Half a step early, so that the switch is not lost to round-off in the time sum:
        // JSBSim applies a set value from the frame that starts at the switch time on.
        let _ = write!(
            events,
            r#"    <event name="3211 switch {k}: {what}">
      <condition>simulation/sim-time-sec ge {at}</condition>
      <set name="{command}" value="{value}"/>
    </event>
"#,
            k = i + 1,
            at = num(time - 0.5 * o.dt),
            value = num(*value),
        );
    }
    format!(
        r#"<?xml version="1.0"?>
<!-- dynstab export: a 3-2-1-1 on the {surface} of {amp_deg} deg (dynstab's sign), unit {u} s,
     from {start} s, flown from dynstab's trim. The same run in dynstab is "dynstab simulate
     AIRCRAFT" with the options trim, input {surface}:3211:{amp_deg}:{u}:{start} and duration {dur}
     (no double hyphens here: XML comments cannot hold them).
     Integrators: Adams-Bashforth 3 for rates and positions, step {dt} s. -->
<runscript name="{name} 3-2-1-1">
  <use aircraft="{name}" initialize="trim"/>
  <run start="0.0" end="{dur}" dt="{dt}">
    <property value="{pitch_trim}">fcs/pitch-trim-cmd-norm</property>
    <property value="0">fcs/roll-trim-cmd-norm</property>
    <property value="0">fcs/yaw-trim-cmd-norm</property>
    <property value="{throttle}">fcs/throttle-cmd-norm</property>
    <property value="4">simulation/integrator/rate/rotational</property>
    <property value="4">simulation/integrator/rate/translational</property>
    <property value="4">simulation/integrator/position/rotational</property>
    <property value="4">simulation/integrator/position/translational</property>
{events}  </run>
</runscript>
"#,
        surface = o.surface.name(),
        amp_deg = num(o.amplitude.to_degrees()),
        u = num(u),
        start = num(o.start),
        dur = num(o.duration),
        dt = num(o.dt),
        pitch_trim = num(t.elevator / c.elevator.0),
        throttle = num(engine.map_or(0.0, |e| e.throttle)),
    )
}
