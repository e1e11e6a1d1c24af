//! JSBSim export: structure and units of the written model (the numbers are proven against real
//! JSBSim by tools/crosscheck/check_jsbsim.py).

use dynstab::aircraft::Aircraft;
use dynstab::io::jsbsim::{self, FOOT, POUND_MASS, SLUG, SLUG_FT2, ScriptOptions, ScriptSurface};

/// Checks that every tag opened is closed in order (comments, the XML declaration and
/// self-closing tags allowed): a minimal well-formedness test without an XML crate.
fn assert_well_formed(xml: &str) {
    let mut stack: Vec<String> = Vec::new();
    let mut rest = xml;
    while let Some(i) = rest.find('<') {
        rest = &rest[i..];
        if rest.starts_with("<!--") {
            let end = rest.find("-->").expect("unclosed comment");
            rest = &rest[end + 3..];
            continue;
        }
        let end = rest.find('>').expect("unclosed tag");
        let tag = &rest[1..end];
        rest = &rest[end + 1..];
        if tag.starts_with('?') || tag.ends_with('/') {
            continue;
        }
        let name = tag.split_whitespace().next().unwrap().to_string();
        if let Some(closing) = name.strip_prefix('/') {
            let open = stack
                .pop()
                .unwrap_or_else(|| panic!("</{closing}> without opening"));
            assert_eq!(open, closing, "</{closing}> closes <{open}>");
        } else {
            stack.push(name);
        }
    }
    assert!(stack.is_empty(), "unclosed: {stack:?}");
}

/// The number between `<tag ...>` and `</tag>` for the first `<tag` after `after`.
fn value_of(xml: &str, after: &str, tag: &str) -> f64 {
    let start = xml.find(after).unwrap_or_else(|| panic!("no '{after}'"));
    let s = &xml[start..];
    let open = s
        .find(&format!("<{tag}"))
        .unwrap_or_else(|| panic!("no <{tag}"));
    let s = &s[open..];
    let gt = s.find('>').unwrap();
    let close = s.find(&format!("</{tag}>")).unwrap();
    s[gt + 1..close].trim().parse().unwrap()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1e-12)
}

#[test]
fn unit_constants_are_the_international_definitions() {
    // 1 slug = 1 lbf·s²/ft = 14.593 902 937 206 kg; 1 slug·ft² = 1.355 817 948 331 kg·m².
    assert!(close(SLUG, 14.593_902_937_206, 1e-12));
    assert!(close(SLUG_FT2, 1.355_817_948_331_4, 1e-12));
    assert!(close(jsbsim::SLUG_PER_FT3, 515.378_818_4, 1e-9));
}

#[test]
fn navion_is_written_in_english_units_with_nelsons_numbers() {
    let ac = Aircraft::load_named_or_file("navion").unwrap();
    let model = jsbsim::export(&ac, &ScriptOptions::default()).unwrap();
    let x = &model.aircraft_xml;
    for text in [x, &model.initial_condition_xml, &model.script_xml] {
        assert_well_formed(text);
    }
    // Nelson's Navion in English units (the example file was converted from these).
    assert!(close(value_of(x, "<metrics>", "wingarea"), 184.0, 1e-6));
    assert!(close(value_of(x, "<metrics>", "wingspan"), 33.4, 1e-6));
    assert!(close(value_of(x, "<metrics>", "chord"), 5.7, 1e-6));
    assert!(close(value_of(x, "<mass_balance", "ixx"), 1048.0, 1e-3));
    assert!(close(value_of(x, "<mass_balance", "iyy"), 3000.0, 1e-3));
    assert!(close(value_of(x, "<mass_balance", "izz"), 3530.0, 1e-3));
    assert!(close(value_of(x, "<mass_balance", "emptywt"), 2750.0, 1e-4));
    assert!(close(
        value_of(x, "<mass_balance", "emptywt") * POUND_MASS,
        ac.mass.mass,
        1e-12
    ));
    // Constant density 0.002377 slug/ft³ (the file's 1.225055 kg/m³).
    assert!(close(
        value_of(x, "aero/dynstab/rho-slug_ft3", "value"),
        0.002377,
        1e-5
    ));
    // Planet: GM/R² is the aircraft's gravity in ft/s², no rotation.
    let r = value_of(x, "<planet", "equatorial_radius");
    let gm = value_of(x, "<planet", "GM");
    assert!(close(gm / (r * r) * FOOT, ac.gravity, 1e-12));
    assert_eq!(value_of(x, "<planet", "rotation_rate"), 0.0);
    // Every derivative of the file appears once as a coefficient.
    let d = ac.aero.linear().unwrap();
    for v in [
        d.CL_alpha,
        d.Cm_alphadot,
        d.Cm_q,
        d.Cl_p,
        d.Cn_dr,
        d.CY_beta,
    ] {
        assert!(x.contains(&format!("<value>{v:?}</value>")), "{v}");
    }
    for axis in ["X", "Y", "Z", "ROLL", "PITCH", "YAW"] {
        assert!(x.contains(&format!("<axis name=\"{axis}\">")), "{axis}");
    }
    // Initial condition = trim, in ft/s; trim command = δe / scale.
    let t = &model.trim;
    let ic = &model.initial_condition_xml;
    assert!(close(
        value_of(ic, "<initialize", "ubody") * FOOT,
        t.speed * t.alpha.cos(),
        1e-12
    ));
    assert!(close(
        value_of(ic, "<initialize", "wbody") * FOOT,
        t.speed * t.alpha.sin(),
        1e-12
    ));
    assert!(close(value_of(ic, "<initialize", "theta"), t.theta, 1e-12));
    let scale = 20f64.to_radians();
    let s = &model.script_xml;
    let key = "\">fcs/pitch-trim-cmd-norm</property>";
    let end = s.find(key).unwrap();
    let start = s[..end].rfind("value=\"").unwrap() + "value=\"".len();
    let trim_cmd: f64 = s[start..end].parse().unwrap();
    assert!(close(trim_cmd * scale, t.elevator, 1e-12));
    // Thrust bias in lbf equals the trim thrust.
    let bias = value_of(x, "fcs/dynstab-thrust-lbs\">", "bias");
    assert!(close(bias * jsbsim::POUND_FORCE, t.thrust, 1e-12));
    // The 3-2-1-1: five switches, +A, -A, +A, -A, 0 in normalised command.
    assert_eq!(s.matches("<event ").count(), 5);
    let a = 2f64.to_radians() / scale;
    assert!(s.contains(&format!("value=\"{a:?}\"")) && s.contains(&format!("value=\"{:?}\"", -a)));
}

#[test]
fn seed2_fighter_carries_its_polar_cross_inertia_and_limits_free_scale() {
    let ac = Aircraft::load_named_or_file("seed2-fighter").unwrap();
    let opts = ScriptOptions {
        surface: ScriptSurface::Rudder,
        ..ScriptOptions::default()
    };
    let model = jsbsim::export(&ac, &opts).unwrap();
    let x = &model.aircraft_xml;
    assert!(x.contains("negated_crossproduct_inertia=\"false\""));
    assert!(close(
        value_of(x, "<mass_balance", "ixz") * SLUG_FT2,
        ac.mass.Ixz,
        1e-12
    ));
    // Drag polar: CD = CD0 + CL_qs²/(π e AR).
    let k = 1.0 / (std::f64::consts::PI * 0.9112 * 7.22);
    assert!(x.contains(&format!("<value>{k:?}</value>")));
    assert!(model.script_xml.contains("fcs/rudder-cmd-norm"));
}

#[test]
fn aileron_sign_follows_jsbsim_pilot_convention() {
    let ac = Aircraft::load_named_or_file("navion").unwrap();
    let model = jsbsim::export(&ac, &ScriptOptions::default()).unwrap();
    let x = &model.aircraft_xml;
    let gain = value_of(x, "fcs/dynstab-aileron-rad\">", "gain");
    assert!(close(gain, -20f64.to_radians(), 1e-12));
}

/// An engine model that is not the F-16's.
#[derive(Debug)]
struct OtherEngine;

impl dynstab::propulsion::PropulsionModel for OtherEngine {
    fn output(
        &self,
        _throttle: f64,
        _engine: &[f64],
        _altitude: f64,
        _mach: f64,
    ) -> dynstab::propulsion::PropulsionOutput {
        dynstab::propulsion::PropulsionOutput::default()
    }
}

/// An aerodynamic model defined in code that is not the F-16's.
#[derive(Debug)]
struct OtherAero;

impl dynstab::aero::AeroModel for OtherAero {
    fn evaluate(&self, _input: &dynstab::aero::AeroInput) -> dynstab::aero::AeroEvaluation {
        dynstab::aero::AeroEvaluation::default()
    }
}

#[test]
fn other_models_defined_in_code_and_engines_are_refused_clearly() {
    let f16 = Aircraft::load_named_or_file("f16").unwrap();
    let mut other_engine = f16.clone();
    other_engine.propulsion =
        dynstab::aircraft::Propulsion::Model(std::sync::Arc::new(OtherEngine));
    let err = jsbsim::export(&other_engine, &ScriptOptions::default()).unwrap_err();
    assert!(err.to_string().contains("engine model"), "{err}");
    let mut other_aero = f16.clone();
    other_aero.propulsion = dynstab::aircraft::Propulsion::default();
    other_aero.aero = dynstab::aero::Aerodynamics::Model(std::sync::Arc::new(OtherAero));
    let err = jsbsim::export(&other_aero, &ScriptOptions::default()).unwrap_err();
    assert!(err.to_string().contains("defined in code"), "{err}");
    let bad = ScriptOptions {
        dt: 0.0,
        ..ScriptOptions::default()
    };
    let navion = Aircraft::load_named_or_file("navion").unwrap();
    assert!(jsbsim::export(&navion, &bad).is_err());
}

/// The row of a JSBSim 2-D table after `after` whose first number is `row`, as numbers.
fn table_row(xml: &str, after: &str, row: &str) -> Vec<f64> {
    let start = xml.find(after).unwrap_or_else(|| panic!("no '{after}'"));
    let data = &xml[start..];
    let data = &data[data.find("<tableData>").unwrap() + 11..];
    let data = &data[..data.find("</tableData>").unwrap()];
    let line = data
        .lines()
        .find(|l| l.split_whitespace().next() == Some(row))
        .unwrap_or_else(|| panic!("no row {row}"));
    line.split_whitespace()
        .skip(1)
        .map(|x| x.parse().unwrap())
        .collect()
}

#[test]
fn f16_is_written_as_the_books_tables_with_its_engine() {
    use dynstab::aero::f16::tables;
    use dynstab::propulsion::F16Engine;
    let f16 = Aircraft::load_named_or_file("f16").unwrap();
    let model = jsbsim::export(&f16, &ScriptOptions::default()).unwrap();
    let x = &model.aircraft_xml;
    assert_well_formed(x);
    assert_well_formed(&model.script_xml);
    // Body-axis forces, CM(alpha, el) at the book's breakpoints: row alpha = 0, columns
    // el = -30 (extrapolated), -24, ..., 24, 30.
    assert!(x.contains("<axis name=\"X\">") && x.contains("qbar S CX"));
    let cm = table_row(x, "aero/dynstab/Cm\"", "0.0");
    let els = [-30.0, -24.0, -12.0, 0.0, 12.0, 24.0, 30.0];
    assert_eq!(cm.len(), els.len());
    for (v, el) in cm.iter().zip(els) {
        assert_eq!(*v, tables::cm(0.0, el), "CM(0, {el})");
    }
    // CL over signed beta (odd): the beta = -10 column is minus the +10 one.
    let cl = table_row(x, "aero/dynstab/Cl\"", "20.0");
    assert_eq!(cl.len(), 15);
    assert_eq!(cl[5], -cl[9]);
    assert_eq!(cl[9], tables::cl(20.0, 10.0));
    // Engine: power from the trim throttle (TGEAR), idle/military/maximum thrust tables, the
    // rotor's gyroscopic moments, and the throttle set by the script.
    let throttle = model.trim.throttle.unwrap();
    let power = F16Engine::commanded_power(throttle);
    assert!(close(
        value_of(x, "fcs/dynstab-power-sum", "bias"),
        power,
        1e-15
    ));
    assert!(x.contains("engine-gyro-pitch-ftlbs") && x.contains("engine-gyro-yaw-ftlbs"));
    let command = table_row(x, "power (%) for the throttle", "0.77");
    assert_eq!(command, vec![F16Engine::commanded_power(0.77)]);
    assert!(model.script_xml.contains(&format!(
        "<property value=\"{throttle:?}\">fcs/throttle-cmd-norm"
    )));
    // The first thrust table is idle thrust: its 10 000 ft row at Mach 0 and 0.2.
    let idle = table_row(x, "<external_reactions>", "10000.0");
    assert_eq!(idle[0], F16Engine::thrust_lbf(0.0, 10_000.0, 0.0));
    assert_eq!(idle[1], F16Engine::thrust_lbf(0.0, 10_000.0, 0.2));
    assert!(x.contains("<electric_engine name=\"dynstab-null-engine\">"));
}

const TABULAR: &str = r#"
name = "tab test"
[reference]
area = 17.0
span = 10.0
chord = 1.7
[mass]
mass = 1250.0
Ixx = 1400.0
Iyy = 4000.0
Izz = 4800.0
[condition]
speed = 55.0
altitude = 1000.0
[aero]
model = "tabular"
angle_unit = "deg"
[[aero.table]]
coefficient = "CL"
variables = ["alpha"]
alpha = [-10, 0, 20]
values = [-0.37, 0.4, 1.95]
[[aero.table]]
coefficient = "CD"
variables = ["alpha", "mach"]
alpha = [-10, 20]
mach = [0.1, 0.3]
values = [[0.05, 0.06], [0.12, 0.13]]
[[aero.table]]
coefficient = "Cm"
variables = ["alpha", "elevator", "mach"]
alpha = [-10, 20]
elevator = [-20, 20]
mach = [0.1, 0.3]
values = [[[0.3, 0.3], [-0.3, -0.3]], [[0.0, 0.0], [-0.6, -0.6]]]
[[aero.table]]
coefficient = "Cm"
multiplier = "q_hat"
values = -10.0
[[aero.table]]
coefficient = "Cn"
variables = ["beta"]
beta = [-20, 20]
values = [-0.025, 0.025]
"#;

#[test]
fn tabular_model_becomes_jsbsim_tables_with_breakpoints_in_radians() {
    let ac = Aircraft::from_toml_str(TABULAR, "test").unwrap();
    let model = jsbsim::export(&ac, &ScriptOptions::default()).unwrap();
    let x = &model.aircraft_xml;
    assert_well_formed(x);
    assert!(x.contains("<independentVar lookup=\"row\">aero/alpha-rad</independentVar>"));
    assert!(x.contains("<independentVar lookup=\"table\">aero/alpha-rad</independentVar>"));
    assert!(x.contains("<independentVar lookup=\"column\">aero/dynstab/mach</independentVar>"));
    assert!(x.contains(&format!("{:?} 0.4", 0f64.to_radians())));
    assert!(x.contains(&format!("breakPoint=\"{:?}\"", (-10f64).to_radians())));
    // ISA density is tabulated against altitude (ft) around the condition.
    assert!(x.contains("<independentVar lookup=\"row\">position/h-sl-ft</independentVar>"));
    // The constant q_hat table.
    assert!(x.contains("<value>-10.0</value>"));
}

#[test]
fn written_files_land_in_a_jsbsim_root_atomically() {
    let ac = Aircraft::load_named_or_file("navion").unwrap();
    let model = jsbsim::export(&ac, &ScriptOptions::default()).unwrap();
    let dir = std::env::temp_dir().join(format!("dynstab-jsbsim-{}", std::process::id()));
    let written = model.write(&dir, &[]).unwrap();
    assert_eq!(written.len(), 3);
    assert!(dir.join("aircraft/navion/navion.xml").exists());
    assert!(dir.join("aircraft/navion/trim.xml").exists());
    assert!(dir.join("scripts/navion-3211.xml").exists());
    // Refuses to overwrite an input.
    let input = dir.join("aircraft/navion/navion.xml");
    assert!(model.write(&dir, &[input.as_path()]).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(jsbsim::file_safe_name("my plane/2"), "my_plane_2");
}
