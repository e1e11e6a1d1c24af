//! Reading AVL run-case files (`.run`), as AVL's OPER menu saves and fetches them (Drela &
//! Youngren, *AVL 3.36 User Primer*, "Run cases"; the distribution's `runs/*.run`).
//!
//! A file holds one or more cases. Each begins with a header `Run case N: name`, then one
//! constraint line per variable, `VARIABLE -> CONSTRAINT = VALUE`, then the parameter block,
//! `NAME = VALUE [unit]`. Lines of dashes and blank lines separate cases; `!` and `#` start
//! comments.
//!
//! Variables: `alpha`, `beta`, `pb/2V`, `qc/2V`, `rb/2V` and the geometry's control names. A
//! variable is either given (`alpha -> alpha = 2`) or driven so that a total coefficient takes
//! a value: `CL`, `CY`, `Cl roll mom`, `Cm pitchmom`, `Cn yaw mom`. A variable constrained by
//! another variable's value (AVL allows `alpha -> beta = 0`) is refused.
//!
//! Sign and axis mapping AVL → dynstab (each checked against AVL through OptVL,
//! `tools/crosscheck/check_avl_run.py`):
//! - α, β in degrees → radians, same definitions.
//! - pb/2V, qc/2V, rb/2V are AVL's stability-axis rates ("NASA" stability axes, x forward,
//!   z down) = dynstab's stability-axis p̂, q̂, r̂, no sign change.
//! - Control deflections in degrees, in the file's own sign (right-handed about the hinge
//!   vector) → radians in the same sign ([`Drive::Value`] of a control).
//! - CL, CY: same; `Cl roll mom`, `Cn yaw mom` are AVL's stability-axis Cl', Cn' = dynstab's
//!   [`Coefficient::Cl`], [`Coefficient::Cn`] as [`crate::aero::vlm::constraints`] uses them;
//!   `Cm pitchmom` = Cm.
//! - Parameters: `Mach` is the case's Mach number; `X_cg Y_cg Z_cg` (geometry units, AVL axes
//!   X aft, Y right, Z up) become the moment reference point, as AVL's OPER makes XYZREF the
//!   run case's CG: body (x, y, z) = (−X_cg, Y_cg, −Z_cg); `CDo` is the profile drag AVL adds
//!   to CD (dynstab reports it separately, as a .avl header's CDp). The others (bank,
//!   velocity, density, mass, inertias, ...) do not enter a steady lattice solution: they are
//!   read, checked to be numbers and kept.

use std::path::Path;

use crate::aero::vlm::Coefficient;
use crate::aero::vlm::constraints::{Drive, RunCase};
use crate::{Error, Result};

/// A variable of a run case.
#[derive(Debug, Clone, PartialEq)]
pub enum RunVariable {
    /// Angle of attack.
    Alpha,
    /// Sideslip.
    Beta,
    /// Stability-axis roll rate pb/2V.
    RollRate,
    /// Pitch rate qc/2V.
    PitchRate,
    /// Stability-axis yaw rate rb/2V.
    YawRate,
    /// A control deflection, by the control's name.
    Control(String),
}

/// What a variable is set by.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RunTarget {
    /// The variable's own value (degrees for angles and deflections).
    Value(f64),
    /// A total coefficient's value.
    Coefficient(Coefficient, f64),
}

/// One constraint line.
#[derive(Debug, Clone, PartialEq)]
pub struct RunConstraint {
    /// 1-based line number in the file.
    pub line: usize,
    /// The variable.
    pub variable: RunVariable,
    /// What sets it.
    pub target: RunTarget,
}

/// One parameter line: name as written, value, unit text (may be empty).
#[derive(Debug, Clone, PartialEq)]
pub struct RunParameter {
    /// 1-based line number.
    pub line: usize,
    /// The name as AVL writes it (`X_cg`, `grav.acc.`, ...).
    pub name: String,
    /// The value.
    pub value: f64,
    /// The unit text after the value, as written (not interpreted).
    pub unit: String,
}

/// A run case as read.
#[derive(Debug, Clone, PartialEq)]
pub struct AvlRunCase {
    /// The file it came from (for messages).
    pub file: String,
    /// 1-based line of the `Run case` header.
    pub line: usize,
    /// The case number of the header.
    pub number: usize,
    /// The case name of the header (`-unnamed-` when AVL had none).
    pub name: String,
    /// The constraint lines in file order.
    pub constraints: Vec<RunConstraint>,
    /// The parameter lines in file order.
    pub parameters: Vec<RunParameter>,
}

/// The parameter names AVL writes, in its order (compared case-insensitively).
const PARAMETERS: [&str; 30] = [
    "alpha",
    "beta",
    "pb/2V",
    "qc/2V",
    "rb/2V",
    "CL",
    "CDo",
    "bank",
    "elevation",
    "heading",
    "Mach",
    "velocity",
    "density",
    "grav.acc.",
    "turn_rad.",
    "load_fac.",
    "X_cg",
    "Y_cg",
    "Z_cg",
    "mass",
    "Ixx",
    "Iyy",
    "Izz",
    "Ixy",
    "Iyz",
    "Izx",
    "visc CL_a",
    "visc CL_u",
    "visc CM_a",
    "visc CM_u",
];

impl AvlRunCase {
    /// A parameter's value by AVL's name (case-insensitive), if the case lists it.
    pub fn parameter(&self, name: &str) -> Option<f64> {
        self.parameters
            .iter()
            .rev()
            .find(|p| p.name.eq_ignore_ascii_case(name))
            .map(|p| p.value)
    }

    /// The Mach number of the case (`None`: not listed).
    pub fn mach(&self) -> Option<f64> {
        self.parameter("Mach")
    }

    /// The profile drag CDo AVL adds to CD (`None`: not listed).
    pub fn cd_profile(&self) -> Option<f64> {
        self.parameter("CDo")
    }

    /// The moment reference point (the case's CG) in dynstab body axes, geometry units:
    /// (−X_cg, Y_cg, −Z_cg). `None` unless all three are listed.
    pub fn reference_point(&self) -> Option<[f64; 3]> {
        let x = self.parameter("X_cg")?;
        let y = self.parameter("Y_cg")?;
        let z = self.parameter("Z_cg")?;
        Some([-x, y, -z])
    }

    /// The case as the constrained solver takes it, for a geometry with these control names
    /// (matched exactly, else ignoring case). A control of the file the geometry lacks is an
    /// error naming the line; a geometry control the file does not list stays undeflected.
    pub fn run_case(&self, controls: &[String], mach: f64) -> Result<RunCase> {
        let mut case = RunCase::at_alpha(0.0, mach);
        for c in &self.constraints {
            let drive = match c.target {
                RunTarget::Coefficient(k, v) => Drive::Coefficient(k, v),
                RunTarget::Value(v) => match c.variable {
                    RunVariable::RollRate | RunVariable::PitchRate | RunVariable::YawRate => {
                        Drive::Value(v)
                    }
                    _ => Drive::Value(v.to_radians()),
                },
            };
            match &c.variable {
                RunVariable::Alpha => case.alpha = drive,
                RunVariable::Beta => case.beta = drive,
                RunVariable::RollRate => case.p = drive,
                RunVariable::PitchRate => case.q = drive,
                RunVariable::YawRate => case.r = drive,
                RunVariable::Control(name) => {
                    let found = controls
                        .iter()
                        .find(|n| *n == name)
                        .or_else(|| controls.iter().find(|n| n.eq_ignore_ascii_case(name)))
                        .ok_or_else(|| {
                            Error::parse(
                                &self.file,
                                Some(c.line),
                                Some(name),
                                format!(
                                    "run case {}: '{name}' is neither alpha, beta, pb/2V, qc/2V, rb/2V nor a control of the geometry (its controls: {})",
                                    self.number,
                                    if controls.is_empty() {
                                        "none".to_string()
                                    } else {
                                        controls.join(", ")
                                    }
                                ),
                            )
                        })?;
                    case.controls.push((found.clone(), drive));
                }
            }
        }
        Ok(case)
    }
}

/// Reads an AVL run file.
pub fn read_run(path: &Path) -> Result<Vec<AvlRunCase>> {
    let text = crate::files::read_input_text(path)?;
    parse_run(&text, &path.display().to_string())
}

/// The case numbered `number` of a run file (`None`: the first), or an error listing the cases.
pub fn select_case(cases: &[AvlRunCase], number: Option<usize>) -> Result<&AvlRunCase> {
    let list = || {
        cases
            .iter()
            .map(|c| format!("{} ({})", c.number, c.name))
            .collect::<Vec<_>>()
            .join(", ")
    };
    match number {
        None => cases
            .first()
            .ok_or_else(|| Error::InvalidInput("run file holds no run case".into())),
        Some(n) => cases.iter().find(|c| c.number == n).ok_or_else(|| {
            Error::InvalidInput(format!(
                "run case {n} is not in the run file (it has: {})",
                list()
            ))
        }),
    }
}

/// Parses run-file text; `source` names it in messages.
pub fn parse_run(text: &str, source: &str) -> Result<Vec<AvlRunCase>> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // CR and CRLF line ends; NUL characters (AVL leaves unset unit strings as NULs, as in the
    // distribution's vanilla.run) read as blanks.
    let normalised;
    let text = if text.contains(['\r', '\0']) {
        normalised = text
            .replace("\r\n", "\n")
            .replace('\r', "\n")
            .replace('\0', " ");
        normalised.as_str()
    } else {
        text
    };
    let err = |line: usize, field: Option<&str>, msg: String| {
        Error::parse(source, Some(line), field, msg)
    };
    let mut cases: Vec<AvlRunCase> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let no = i + 1;
        let line = raw.split(['!', '#']).next().unwrap_or_default().trim();
        if line.is_empty() || line.chars().all(|c| c == '-') {
            continue;
        }
        if let Some(rest) = header_rest(line) {
            let (number, name) = parse_header(rest).map_err(|m| err(no, Some("Run case"), m))?;
            if let Some(prev) = cases.iter().find(|c| c.number == number) {
                return Err(err(
                    no,
                    Some("Run case"),
                    format!(
                        "run case {number} appears twice (first at line {})",
                        prev.line
                    ),
                ));
            }
            cases.push(AvlRunCase {
                file: source.to_string(),
                line: no,
                number,
                name,
                constraints: Vec::new(),
                parameters: Vec::new(),
            });
            continue;
        }
        let Some(case) = cases.last_mut() else {
            return Err(err(
                no,
                None,
                format!("expected a 'Run case N: name' header, found '{line}'"),
            ));
        };
        if let Some((var, rest)) = line.split_once("->") {
            if !case.parameters.is_empty() {
                return Err(err(
                    no,
                    Some(var.trim()),
                    "constraint line after the parameter block (each case lists its constraints first)".into(),
                ));
            }
            let c = parse_constraint(var.trim(), rest, case.number)
                .map_err(|(field, m)| err(no, Some(&field), m))?;
            if case.constraints.iter().any(|o| o.variable == c.variable) {
                return Err(err(
                    no,
                    Some(var.trim()),
                    format!(
                        "run case {}: variable '{}' is constrained twice",
                        case.number,
                        var.trim()
                    ),
                ));
            }
            case.constraints.push(RunConstraint { line: no, ..c });
        } else if let Some((name, rest)) = line.split_once('=') {
            let p = parse_parameter(name, rest).map_err(|(field, m)| err(no, Some(&field), m))?;
            case.parameters.push(RunParameter { line: no, ..p });
        } else {
            return Err(err(
                no,
                None,
                format!(
                    "expected a constraint 'VARIABLE -> CONSTRAINT = VALUE' or a parameter 'NAME = VALUE', found '{line}'"
                ),
            ));
        }
    }
    if cases.is_empty() {
        return Err(Error::parse(
            source,
            None,
            None,
            "no 'Run case N: name' header: not an AVL run file",
        ));
    }
    for c in &cases {
        check_case(c)?;
    }
    Ok(cases)
}

/// What follows "Run case" at the start of a line (case-insensitive), if it is a header.
fn header_rest(line: &str) -> Option<&str> {
    let lower = line.to_ascii_lowercase();
    let rest = lower.strip_prefix("run")?;
    let trimmed = rest.trim_start();
    let after = trimmed.strip_prefix("case")?;
    // `lower` is `line` with ASCII letters lowered: the same byte offsets.
    line.get(line.len() - after.len()..)
}

fn parse_header(rest: &str) -> std::result::Result<(usize, String), String> {
    let (num, name) = rest.split_once(':').unwrap_or((rest, ""));
    let number: usize = num
        .trim()
        .parse()
        .map_err(|_| format!("'{}' is not a run case number ≥ 1", num.trim()))?;
    if number == 0 {
        return Err("run case numbers start at 1".into());
    }
    let name = name.trim();
    Ok((
        number,
        if name.is_empty() { "-unnamed-" } else { name }.to_string(),
    ))
}

fn number(text: &str, field: &str) -> std::result::Result<f64, (String, String)> {
    let token = text.split_whitespace().next().unwrap_or("");
    let v: f64 = token.parse().map_err(|_| {
        (
            field.to_string(),
            if token.is_empty() {
                "value missing after '='".to_string()
            } else {
                format!("'{token}' is not a number")
            },
        )
    })?;
    if !v.is_finite() {
        return Err((
            field.to_string(),
            format!("value must be finite, got {token}"),
        ));
    }
    Ok(v)
}

fn variable(name: &str) -> RunVariable {
    match name {
        "alpha" => RunVariable::Alpha,
        "beta" => RunVariable::Beta,
        "pb/2V" => RunVariable::RollRate,
        "qc/2V" => RunVariable::PitchRate,
        "rb/2V" => RunVariable::YawRate,
        other => RunVariable::Control(other.to_string()),
    }
}

/// The coefficient a constraint name denotes: AVL writes `CL`, `CY`, `Cl roll mom`,
/// `Cm pitchmom`, `Cn yaw  mom`; the short forms `Cl`, `Cm`, `Cn` are accepted. Case matters
/// (CL is lift, Cl rolling moment).
fn coefficient(name: &str) -> Option<Coefficient> {
    let words: Vec<&str> = name.split_whitespace().collect();
    match words.as_slice() {
        ["CL"] => Some(Coefficient::CL),
        ["CY"] => Some(Coefficient::CY),
        ["Cl"] | ["Cl", "roll", "mom"] => Some(Coefficient::Cl),
        ["Cm"] | ["Cm", "pitchmom"] => Some(Coefficient::Cm),
        ["Cn"] | ["Cn", "yaw", "mom"] => Some(Coefficient::Cn),
        _ => None,
    }
}

fn parse_constraint(
    var: &str,
    rest: &str,
    case: usize,
) -> std::result::Result<RunConstraint, (String, String)> {
    if var.is_empty() {
        return Err((
            "variable".into(),
            "variable name missing before '->'".into(),
        ));
    }
    let Some((target, value)) = rest.split_once('=') else {
        return Err((
            var.to_string(),
            format!("constraint of '{var}': expected 'CONSTRAINT = VALUE' after '->'"),
        ));
    };
    let target = target.trim();
    let value = number(value, var)?;
    let variable = variable(var);
    let target = if let Some(k) = coefficient(target) {
        RunTarget::Coefficient(k, value)
    } else if variable_matches(&variable, target) {
        RunTarget::Value(value)
    } else {
        return Err((
            var.to_string(),
            format!(
                "run case {case}: '{var} -> {target}' is not supported: a variable is either given \
                 ('{var} -> {var} = VALUE') or driven to a total coefficient (CL, CY, Cl roll mom, \
                 Cm pitchmom, Cn yaw mom)"
            ),
        ));
    };
    Ok(RunConstraint {
        line: 0,
        variable,
        target,
    })
}

fn variable_matches(v: &RunVariable, target: &str) -> bool {
    match v {
        RunVariable::Control(name) => name.eq_ignore_ascii_case(target),
        other => *other == variable(target),
    }
}

fn parse_parameter(name: &str, rest: &str) -> std::result::Result<RunParameter, (String, String)> {
    let name = name.split_whitespace().collect::<Vec<_>>().join(" ");
    let Some(known) = PARAMETERS.iter().find(|p| p.eq_ignore_ascii_case(&name)) else {
        return Err((
            name.clone(),
            format!(
                "unknown run-case parameter '{name}' (AVL's are: {})",
                PARAMETERS.join(", ")
            ),
        ));
    };
    let value = number(rest, known)?;
    let unit = rest
        .split_whitespace()
        .skip(1)
        .collect::<Vec<_>>()
        .join(" ");
    Ok(RunParameter {
        line: 0,
        name: known.to_string(),
        value,
        unit,
    })
}

/// Values a steady lattice solution needs in range.
fn check_case(c: &AvlRunCase) -> Result<()> {
    for p in &c.parameters {
        let bad = match p.name.as_str() {
            "Mach" => (!(0.0..1.0).contains(&p.value)).then_some("must be in [0, 1)"),
            "CDo" => (p.value < 0.0).then_some("must be ≥ 0"),
            _ => None,
        };
        if let Some(why) = bad {
            return Err(Error::parse(
                &c.file,
                Some(p.line),
                Some(&p.name),
                format!("run case {}: {} = {} {why}", c.number, p.name, p.value),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLE: &str = "
 ---------------------------------------------
 Run case  1:   -unnamed-

 alpha        ->  CL          =  0.390510
 beta         ->  beta        =   0.00000
 pb/2V        ->  pb/2V       =   0.00000
 qc/2V        ->  qc/2V       =   0.00000
 rb/2V        ->  rb/2V       =   0.00000
 aileron      ->  Cl roll mom =   0.00000
 elevator     ->  Cm pitchmom =   0.00000
 rudder       ->  Cn yaw  mom =   0.00000

 alpha     = -0.145500     deg
 CDo       =  0.835000E-02
 Mach      =   0.00000
 velocity  =   64.5396     ft/s
 X_cg      =  0.246300E-01
 Y_cg      =   0.00000
 Z_cg      =  0.223900
 visc CM_u =   0.00000

 ---------------------------------------------
 Run case  2:  cruise, 2 deg
 alpha        ->  alpha       =   2.00000
 elevator     ->  elevator    =  -1.50000
";

    #[test]
    fn a_sample_file_reads_into_its_cases() {
        let cases = parse_run(SAMPLE, "plane.run").unwrap();
        assert_eq!(cases.len(), 2);
        let c = &cases[0];
        assert_eq!((c.number, c.name.as_str(), c.line), (1, "-unnamed-", 3));
        assert_eq!(c.constraints.len(), 8);
        assert_eq!(
            c.constraints[0].target,
            RunTarget::Coefficient(Coefficient::CL, 0.39051)
        );
        assert_eq!(
            c.constraints[7].target,
            RunTarget::Coefficient(Coefficient::Cn, 0.0)
        );
        assert_eq!(c.cd_profile(), Some(0.00835));
        assert_eq!(c.reference_point(), Some([-0.02463, 0.0, -0.2239]));
        assert_eq!(c.parameters[3].unit, "ft/s");
        let controls: Vec<String> = ["aileron", "Elevator", "rudder"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let rc = c.run_case(&controls, 0.0).unwrap();
        assert_eq!(rc.alpha, Drive::Coefficient(Coefficient::CL, 0.39051));
        assert_eq!(rc.controls[1].0, "Elevator");
        let rc2 = cases[1].run_case(&controls, 0.0).unwrap();
        assert_eq!(rc2.alpha, Drive::Value(2f64.to_radians()));
        assert_eq!(rc2.controls[0].1, Drive::Value((-1.5f64).to_radians()));
        assert_eq!(cases[1].name, "cruise, 2 deg");
        assert_eq!(select_case(&cases, Some(2)).unwrap().number, 2);
        let e = select_case(&cases, Some(3)).unwrap_err().to_string();
        assert!(e.contains("1 (-unnamed-), 2 (cruise, 2 deg)"), "{e}");
    }

    fn error(text: &str) -> String {
        parse_run(text, "bad.run").unwrap_err().to_string()
    }

    #[test]
    fn malformed_files_name_the_line_and_field() {
        let head = "Run case 1: x\n";
        for (body, line, needle) in [
            ("alpha -> CL = abc\n", 2, "'abc' is not a number"),
            ("alpha -> CL =\n", 2, "value missing"),
            ("alpha -> CL 0.5\n", 2, "expected 'CONSTRAINT = VALUE'"),
            ("alpha -> beta = 0\n", 2, "not supported"),
            ("alpha -> CD = 0.01\n", 2, "not supported"),
            (
                "alpha -> CL = 0.5\nalpha -> alpha = 1\n",
                3,
                "constrained twice",
            ),
            (
                "alpha = 1\nbeta -> beta = 0\n",
                3,
                "after the parameter block",
            ),
            ("flux      =  1.0\n", 2, "unknown run-case parameter 'flux'"),
            ("Mach      =  1.2\n", 2, "Mach = 1.2 must be in [0, 1)"),
            ("X_cg      =  nan\n", 2, "must be finite"),
            ("what is this\n", 2, "expected a constraint"),
        ] {
            let msg = error(&format!("{head}{body}"));
            assert!(
                msg.contains("bad.run") && msg.contains(&format!("line {line}")),
                "{body}: {msg}"
            );
            assert!(msg.contains(needle), "{body}: {msg}");
        }
        assert!(error("alpha -> CL = 0.5\n").contains("expected a 'Run case N: name' header"));
        assert!(error("\n\n").contains("not an AVL run file"));
        assert!(error("Run case x: a\n").contains("'x' is not a run case number"));
        let twice = error("Run case 1: a\nRun case 1: b\n");
        assert!(
            twice.contains("appears twice") && twice.contains("line 2"),
            "{twice}"
        );
    }

    #[test]
    fn nul_padded_units_read_as_blanks() {
        let cases = parse_run(
            "Run case 1: a\r\n alpha -> alpha = 2\r\n Mach = 0.1  \0\0\0\r\n",
            "v.run",
        )
        .unwrap();
        assert_eq!(cases[0].mach(), Some(0.1));
        assert_eq!(cases[0].parameters[0].unit, "");
    }

    #[test]
    fn an_unknown_control_names_its_line() {
        let cases = parse_run("Run case 1: a\n flap -> flap = 3\n", "f.run").unwrap();
        let msg = cases[0]
            .run_case(&["elevator".to_string()], 0.0)
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("f.run") && msg.contains("line 2") && msg.contains("elevator"),
            "{msg}"
        );
    }
}
