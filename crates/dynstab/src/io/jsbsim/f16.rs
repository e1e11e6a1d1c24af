//! The built-in F-16 (`aero::f16`, Stevens, Lewis & Johnson, *Aircraft Control and Simulation*,
//! 3rd ed., 2016, Appendix A; data of NASA TP-1538) as JSBSim tables, functions and a power-lag
//! engine channel.
//!
//! ## Aerodynamics
//! The book's component build-up in body axes (CX, CY, CZ, Cl, Cm, Cn about 0.35 c̄), one JSBSim
//! table per book table, each sampled from `aero::f16::tables` at the book's own breakpoints
//! (α −10°…45° step 5°, δe ±24° step 12°, |β| 0…30° step 5°, β ±30° step 10°). The book
//! interpolates linearly between breakpoints, as JSBSim's tables do, so inside the data the two
//! agree to rounding. Beyond the data the book continues the end segments linearly while JSBSim
//! holds the end value; one more breakpoint is written at each end (α −30° and 90°, β ±90°,
//! δe ±30°, beyond the ±25° limit), sampled from the book's extrapolation, so the two agree up to
//! those angles. The tables in |β| times sign(β) (CL, CN) are written over signed β (their
//! β = 0 rows are zero, so the odd extension is continuous). CY and the elevator part of CZ are
//! affine in their variables (book routines CY, CZ) and are written as two-point tables over
//! ±90°, exact in between. The CZ factor 1 − (β/57.3)² is written as the book prints it.
//! Variables: `aero/alpha-deg`, `aero/beta-deg` and the deflections in degrees,
//! `aero/dynstab/{elevator,aileron,rudder}-deg` = 180/π × dynstab's δ (the book's EL, AIL, RDR
//! have dynstab's signs, `aero::f16::aero`). Forces are written directly as body X = q̄S·CX,
//! Y = q̄S·CY, Z = q̄S·CZ.
//!
//! ## Engine (book routines TGEAR, PDOT, RTAU, THRUST; `propulsion::f16_engine`)
//! JSBSim's own turbine model (FGTurbine) has other dynamics, so the engine is written as
//! dynstab's: a flight-control channel integrates the power level POW (%) with the book's
//! PDOT (commanded power from TGEAR as a table over throttle 0, 0.77, 1; the RTAU time
//! constant as a table over the power error 25 %, 50 %, held outside, which is RTAU's clamp;
//! the targets 60 % / 40 % and the 5/s afterburner rate of PDOT), JSBSim's trapezoidal
//! `<integrator>` from the trim power (the rate reads the previous frame's POW). Thrust is an
//! external force along body x at the CG: the idle, military and maximum tables over altitude
//! (ft) and Mach, blended in POW as THRUST does, the tables again extended by one sampled
//! breakpoint at each end (−20 000 ft, 70 000 ft, Mach 2). The throttle is JSBSim's
//! `fcs/throttle-cmd-norm` (0 idle … 1 maximum afterburner, dynstab's throttle). The rotor's
//! angular momentum h = 160 slug·ft²/s along body x enters as the moment −ω × h =
//! (0, −r h, q h), written in the PITCH and YAW axes of `<aerodynamics>` (a pure moment: the
//! AERORP transfer does not touch it).

use std::fmt::Write as _;

use super::{P_HAT, Q_HAT, R_HAT};
use super::{function, num, product, prop, sum, val};
use crate::aero::AeroModel;
use crate::aero::f16::F16Aero;
use crate::aero::f16::tables;
use crate::propulsion::PropulsionModel;
use crate::propulsion::f16_engine::{ANGULAR_MOMENTUM_SLUG_FT2_S, F16Engine};

/// Whether an aerodynamic model defined in code is the built-in F-16's (by its type).
pub(super) fn is_f16_aero(model: &dyn AeroModel) -> bool {
    model.type_name() == std::any::type_name::<F16Aero>()
}

/// Whether an engine model is the built-in F-16's (by its type).
pub(super) fn is_f16_engine(model: &dyn PropulsionModel) -> bool {
    model.type_name() == std::any::type_name::<F16Engine>()
}

/// α breakpoints, degrees: the book's −10°…45° and one extrapolated point at each end.
const ALPHA_DEG: [f64; 14] = [
    -30.0, -10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 90.0,
];
/// δe breakpoints, degrees (book ±24°, and ±30° beyond the ±25° limit).
const ELEVATOR_DEG: [f64; 7] = [-30.0, -24.0, -12.0, 0.0, 12.0, 24.0, 30.0];
/// Signed β breakpoints of CL and CN, degrees (book |β| 0…30° step 5°, mirrored, and ±90°).
const BETA5_DEG: [f64; 15] = [
    -90.0, -30.0, -25.0, -20.0, -15.0, -10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 90.0,
];
/// β breakpoints of the control-power tables, degrees (book ±30° step 10°, and ±90°).
const BETA10_DEG: [f64; 9] = [-90.0, -30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0, 90.0];
/// End points of the two-point tables of affine terms, degrees.
const AFFINE_DEG: [f64; 2] = [-90.0, 90.0];
/// Altitude breakpoints of the thrust tables, ft (book 0…50 000 ft, and one each side).
const THRUST_ALTITUDE_FT: [f64; 8] = [
    -20_000.0, 0.0, 10_000.0, 20_000.0, 30_000.0, 40_000.0, 50_000.0, 70_000.0,
];
/// Mach breakpoints of the thrust tables (book 0…1 step 0.2, and Mach 2).
const THRUST_MACH: [f64; 7] = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 2.0];

const ALPHA_DEG_PROP: &str = "aero/alpha-deg";
const BETA_DEG_PROP: &str = "aero/beta-deg";
const ELEVATOR_DEG_PROP: &str = "aero/dynstab/elevator-deg";
const AILERON_DEG_PROP: &str = "aero/dynstab/aileron-deg";
const RUDDER_DEG_PROP: &str = "aero/dynstab/rudder-deg";
/// The power level POW, percent.
const POWER: &str = "fcs/dynstab-power-pct";
/// JSBSim's throttle command (with the exported null engine, `fcs/throttle-cmd-norm[0]`).
const THROTTLE: &str = "fcs/throttle-cmd-norm";

/// A JSBSim 1-D table of `f` over `xs` of property `var`.
fn table1(var: &str, xs: &[f64], f: impl Fn(f64) -> f64) -> String {
    let mut s = format!(
        "<table>\n        <independentVar lookup=\"row\">{var}</independentVar>\n        \
         <tableData>\n"
    );
    for x in xs {
        let _ = writeln!(s, "          {} {}", num(*x), num(f(*x)));
    }
    s.push_str("        </tableData>\n      </table>");
    s
}

/// A JSBSim 2-D table of `f(row, column)`.
fn table2(
    (row_var, rows): (&str, &[f64]),
    (col_var, cols): (&str, &[f64]),
    f: impl Fn(f64, f64) -> f64,
) -> String {
    let mut s = format!(
        "<table>\n        <independentVar lookup=\"row\">{row_var}</independentVar>\n        \
         <independentVar lookup=\"column\">{col_var}</independentVar>\n        <tableData>\n          "
    );
    for c in cols {
        let _ = write!(s, " {}", num(*c));
    }
    s.push('\n');
    for r in rows {
        let _ = write!(s, "          {}", num(*r));
        for c in cols {
            let _ = write!(s, " {}", num(f(*r, *c)));
        }
        s.push('\n');
    }
    s.push_str("        </tableData>\n      </table>");
    s
}

/// `rate-hat × table(α)` of one damping derivative.
fn damping(hat: &str, f: impl Fn(&tables::Damping) -> f64) -> String {
    product(&[
        prop(hat),
        table1(ALPHA_DEG_PROP, &ALPHA_DEG, |a| f(&tables::damp(a))),
    ])
}

/// `factor × deflection-deg × table(α, β)` of one control-power table.
fn control_power(factor: f64, deflection: &str, f: impl Fn(f64, f64) -> f64) -> String {
    product(&[
        val(factor),
        prop(deflection),
        table2(
            (ALPHA_DEG_PROP, &ALPHA_DEG),
            (BETA_DEG_PROP, &BETA10_DEG),
            f,
        ),
    ])
}

/// The deflections in degrees and the six body-axis coefficients `aero/dynstab/CX` … `Cn`.
pub(super) fn coefficients_xml() -> String {
    let mut s = String::new();
    for (name, rad) in [
        (ELEVATOR_DEG_PROP, super::ELEVATOR),
        (AILERON_DEG_PROP, super::AILERON),
        (RUDDER_DEG_PROP, super::RUDDER),
    ] {
        s.push_str(&function(
            name,
            "deflection in degrees (the book's EL, AIL, RDR; dynstab's signs)",
            &product(&[prop(rad), val(180.0 / std::f64::consts::PI)]),
        ));
    }
    let alpha_elevator = |f: fn(f64, f64) -> f64| {
        table2(
            (ALPHA_DEG_PROP, &ALPHA_DEG),
            (ELEVATOR_DEG_PROP, &ELEVATOR_DEG),
            f,
        )
    };
    let affine = |var: &str, f: &dyn Fn(f64) -> f64| table1(var, &AFFINE_DEG, f);
    s.push_str(&function(
        "aero/dynstab/CX",
        "CX(alpha, de) + CXq(alpha) q-hat (book CX, DAMP)",
        &sum(&[alpha_elevator(tables::cx), damping(Q_HAT, |d| d.CXq)]),
    ));
    s.push_str(&function(
        "aero/dynstab/CY",
        "-0.02 beta + 0.021 ail/20 + 0.086 rdr/30 + CYr r-hat + CYp p-hat (book CY, DAMP)",
        &sum(&[
            affine(BETA_DEG_PROP, &|b| tables::cy(b, 0.0, 0.0)),
            affine(AILERON_DEG_PROP, &|a| tables::cy(0.0, a, 0.0)),
            affine(RUDDER_DEG_PROP, &|r| tables::cy(0.0, 0.0, r)),
            damping(R_HAT, |d| d.CYr),
            damping(P_HAT, |d| d.CYp),
        ]),
    ));
    let beta_factor = format!(
        "<difference><value>1</value><pow><quotient>{}<value>57.3</value></quotient>\
         <value>2</value></pow></difference>",
        prop(BETA_DEG_PROP)
    );
    s.push_str(&function(
        "aero/dynstab/CZ",
        "CZ(alpha) (1 - (beta/57.3)^2) - 0.19 el/25 + CZq(alpha) q-hat (book CZ, DAMP)",
        &sum(&[
            product(&[
                table1(ALPHA_DEG_PROP, &ALPHA_DEG, |a| tables::cz(a, 0.0, 0.0)),
                beta_factor,
            ]),
            affine(ELEVATOR_DEG_PROP, &|e| {
                tables::cz(0.0, 0.0, e) - tables::cz(0.0, 0.0, 0.0)
            }),
            damping(Q_HAT, |d| d.CZq),
        ]),
    ));
    let alpha_beta5 = |f: fn(f64, f64) -> f64| {
        table2((ALPHA_DEG_PROP, &ALPHA_DEG), (BETA_DEG_PROP, &BETA5_DEG), f)
    };
    s.push_str(&function(
        "aero/dynstab/Cl",
        "CL(alpha, beta) + DLDA ail/20 + DLDR rdr/30 + Clr r-hat + Clp p-hat (book CL, DLDA, \
         DLDR, DAMP)",
        &sum(&[
            alpha_beta5(tables::cl),
            control_power(1.0 / 20.0, AILERON_DEG_PROP, tables::dlda),
            control_power(1.0 / 30.0, RUDDER_DEG_PROP, tables::dldr),
            damping(R_HAT, |d| d.Clr),
            damping(P_HAT, |d| d.Clp),
        ]),
    ));
    s.push_str(&function(
        "aero/dynstab/Cm",
        "CM(alpha, de) + Cmq(alpha) q-hat (book CM, DAMP), about 0.35 c",
        &sum(&[alpha_elevator(tables::cm), damping(Q_HAT, |d| d.Cmq)]),
    ));
    s.push_str(&function(
        "aero/dynstab/Cn",
        "CN(alpha, beta) + DNDA ail/20 + DNDR rdr/30 + Cnr r-hat + Cnp p-hat (book CN, DNDA, \
         DNDR, DAMP), about 0.35 c",
        &sum(&[
            alpha_beta5(tables::cn),
            control_power(1.0 / 20.0, AILERON_DEG_PROP, tables::dnda),
            control_power(1.0 / 30.0, RUDDER_DEG_PROP, tables::dndr),
            damping(R_HAT, |d| d.Cnr),
            damping(P_HAT, |d| d.Cnp),
        ]),
    ));
    s
}

/// The gyroscopic moments of the rotor, (pitch, yaw) functions in ft·lbf: −r h and q h.
pub(super) fn gyroscopic_xml() -> (String, String) {
    let h = ANGULAR_MOMENTUM_SLUG_FT2_S;
    (
        function(
            "aero/dynstab/engine-gyro-pitch-ftlbs",
            "engine rotor: -r h, h = 160 slug ft2/s along body x (ft lbf)",
            &product(&[val(-h), prop("velocities/r-rad_sec")]),
        ),
        function(
            "aero/dynstab/engine-gyro-yaw-ftlbs",
            "engine rotor: q h, h = 160 slug ft2/s along body x (ft lbf)",
            &product(&[val(h), prop("velocities/q-rad_sec")]),
        ),
    )
}

/// `<ifthen>` of JSBSim's function language.
fn ifthen(condition: String, then: String, otherwise: String) -> String {
    format!("<ifthen>{condition}{then}{otherwise}</ifthen>")
}

/// `<ge>` of a property and a value.
fn ge(property: &str, x: f64) -> String {
    format!("<ge>{}{}</ge>", prop(property), val(x))
}

/// An FCS `<fcs_function>` component.
fn fcs_function(name: &str, description: &str, expression: &str) -> String {
    format!(
        "      <fcs_function name=\"{name}\">\n        <!-- {description} -->\n        \
         <function>{expression}</function>\n      </fcs_function>\n"
    )
}

/// The engine channel: commanded power, PDOT, the integrated power level from `trim_power`.
pub(super) fn engine_channel_xml(trim_power: f64) -> String {
    let command = "fcs/dynstab-power-command-pct";
    let target = "fcs/dynstab-power-target-pct";
    let error = "fcs/dynstab-power-error-pct";
    let rate = "fcs/dynstab-power-rate-pct_sec";
    let change = "fcs/dynstab-power-change-pct";
    let mut s = String::from("    <channel name=\"engine\">\n");
    s.push_str(&fcs_function(
        command,
        "TGEAR: commanded power (%) for the throttle",
        &table1(THROTTLE, &[0.0, 0.77, 1.0], F16Engine::commanded_power),
    ));
    s.push_str(&fcs_function(
        target,
        "PDOT: aim at the command, or at 60 % crossing military power upwards, 40 % downwards",
        &ifthen(
            ge(command, 50.0),
            ifthen(ge(POWER, 50.0), prop(command), val(60.0)),
            ifthen(ge(POWER, 50.0), val(40.0), prop(command)),
        ),
    ));
    s.push_str(&fcs_function(
        error,
        "PDOT: target minus power (%)",
        &format!("<difference>{}{}</difference>", prop(target), prop(POWER)),
    ));
    s.push_str(&fcs_function(
        rate,
        "PDOT: 5/s from military power up, else RTAU of the error (1/s up to 25 %, 0.1/s from 50 %)",
        &product(&[
            ifthen(
                ge(POWER, 50.0),
                val(5.0),
                table1(error, &[25.0, 50.0], F16Engine::reciprocal_time_constant),
            ),
            prop(error),
        ]),
    ));
    let _ = write!(
        s,
        "      <integrator name=\"{change}\">\n        <input>{rate}</input>\n        \
         <c1>1</c1>\n      </integrator>\n      <summer name=\"fcs/dynstab-power-sum\">\n        \
         <input>{change}</input>\n        <bias>{p0}</bias>\n        <output>{POWER}</output>\n      \
         </summer>\n    </channel>\n",
        p0 = num(trim_power)
    );
    s
}

/// The declaration of the power-level property at the trim power (before the channels).
pub(super) fn power_property_xml(trim_power: f64) -> String {
    format!(
        "    <property value=\"{}\">{POWER}</property>\n",
        num(trim_power)
    )
}

/// The thrust (lbf) as a function of POW, altitude and Mach (book THRUST).
pub(super) fn thrust_function_xml() -> String {
    let at = |power: f64| {
        table2(
            ("position/h-sl-ft", &THRUST_ALTITUDE_FT),
            ("aero/dynstab/mach", &THRUST_MACH),
            move |h, m| F16Engine::thrust_lbf(power, h, m),
        )
    };
    let (idle, military, maximum) = (at(0.0), at(50.0), at(100.0));
    let blend = |low: &str, high: &str, offset: f64| {
        sum(&[
            low.to_string(),
            product(&[
                format!("<difference>{high}{low}</difference>"),
                format!("<difference>{}{}</difference>", prop(POWER), val(offset)),
                val(0.02),
            ]),
        ])
    };
    ifthen(
        format!("<lt>{}{}</lt>", prop(POWER), val(50.0)),
        blend(&idle, &military, 0.0),
        blend(&military, &maximum, 50.0),
    )
}
