//! `dynstab import vspaero FILE`: an aircraft from a VSPAERO `.stab`, and the unsteady
//! derivatives of a `.qstab`/`.pstab`/`.rstab` or the cases of a `.polar`, in dynstab's axes
//! and names (docs/interop.md).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{CommandOutput, MassOptions};
use crate::aero::{Aerodynamics, LinearDerivatives};
use crate::error::{Error, Result};
use crate::io::vspaero::{self, ImportedAircraft, StabCase, StabImport, UnsteadyCase, VspFile};
use crate::validity::{PRANDTL_GLAUERT_WARN_MACH, SMALL_ANGLE_DEG, Warnings};

/// The options of `dynstab import vspaero` (the aircraft file a `.stab` becomes is written by
/// the caller: [`StabOutcome::imported`]'s `toml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ImportVspaeroRequest {
    /// The VSPAERO output (.stab, .qstab, .pstab, .rstab, .polar).
    pub file: PathBuf,
    /// The .stab case to import (1-based), when the file holds several.
    pub case: Option<usize>,
    /// The .stab case at this AoA_, degrees.
    pub alpha: Option<f64>,
    /// Mass and inertia about the CG (VSPAERO's Xcg_) of the aircraft a .stab becomes.
    #[serde(flatten)]
    pub mass_options: MassOptions,
    /// Control-group columns as dynstab controls (.stab only): `elevator=ConGrp_1`,
    /// `aileron=-ConGrp_2` (a minus when a positive group deflection is dynstab's negative
    /// one).
    pub control: Vec<String>,
    /// VSPAERO's length unit: m, ft, in, or metres per unit.
    pub length_unit: String,
    /// Reference speed, m/s (default Vinf_ × length unit).
    pub speed: Option<f64>,
    /// Altitude of the condition, m.
    pub altitude: f64,
    /// Constant density, kg/m³ (default ISA at the altitude).
    pub density: Option<f64>,
    /// Aircraft name (default the file stem).
    pub name: Option<String>,
}

impl Default for ImportVspaeroRequest {
    fn default() -> Self {
        ImportVspaeroRequest {
            file: PathBuf::new(),
            case: None,
            alpha: None,
            mass_options: MassOptions::default(),
            control: Vec::new(),
            length_unit: "m".into(),
            speed: None,
            altitude: 0.0,
            density: None,
            name: None,
        }
    }
}

/// What a VSPAERO file gives.
#[derive(Debug, Clone, PartialEq)]
pub enum ImportVspaeroOutcome {
    /// A `.stab`: an aircraft.
    Stab(Box<StabOutcome>),
    /// A `.qstab`, `.pstab` or `.rstab`: unsteady derivatives.
    Unsteady(UnsteadyDocument),
    /// A `.polar`: its cases.
    Polar(PolarDocument),
}

/// The aircraft of one `.stab` case.
#[derive(Debug, Clone, PartialEq)]
pub struct StabOutcome {
    /// The case imported (1-based).
    pub case: usize,
    /// Cases in the file.
    pub cases: usize,
    /// The case's AoA_, degrees (NaN when the file gives none).
    pub alpha_deg: f64,
    /// The aircraft, its TOML document and the remarks.
    pub imported: ImportedAircraft,
    /// The aircraft's derivatives (body axes at the CG, per radian).
    pub derivatives: LinearDerivatives,
    /// What makes the imported derivatives doubtful: a negative CD0, a case outside the linear
    /// range of VSPAERO's lattice (|AoA_|, |Beta_| beyond 15°, Mach_ beyond 0.7 or supersonic).
    pub warnings: Warnings,
}

/// The unsteady derivatives of a `.qstab`-family file (`import vspaero --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnsteadyDocument {
    /// The file.
    pub file: String,
    /// How the file's values were taken.
    pub sign_convention: &'static str,
    /// Units of the derivatives.
    pub units: &'static str,
    /// One entry per case.
    pub cases: Vec<UnsteadyCase>,
    /// Damping of the wrong sign (docs/interop.md).
    pub warnings: Vec<String>,
}

/// The cases of a `.polar` in dynstab's names.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarDocument {
    /// The file.
    pub file: String,
    /// Number of cases (rows).
    pub rows: usize,
    /// dynstab's name and the values of each column the file has, in the order alpha_deg,
    /// beta_deg, Mach, CL, CD, CY, Cl, Cm, Cn.
    pub columns: Vec<(&'static str, Vec<f64>)>,
}

impl PolarDocument {
    /// The `import vspaero --json` document: column name → values.
    pub fn json(&self) -> BTreeMap<&'static str, &[f64]> {
        self.columns
            .iter()
            .map(|(n, v)| (*n, v.as_slice()))
            .collect()
    }
}

impl StabOutcome {
    /// The text `import vspaero` prints for this case; `output` is the aircraft file written
    /// (`-o`), shown as `-> FILE` on the first line when given ([`CommandOutput::text`] has
    /// no file to name).
    pub fn text_with_output(&self, output: Option<&Path>) -> String {
        // Writing to a String cannot fail: the `let _ =` below drop an always-Ok result.
        let mut s = String::new();
        let _ = write!(
            s,
            "VSPAERO case {} of {} (AoA {} deg)",
            self.case, self.cases, self.alpha_deg
        );
        if let Some(output) = output {
            let _ = write!(s, " -> {}", output.display());
        }
        let _ = writeln!(s);
        let d = &self.derivatives;
        let _ = writeln!(
            s,
            "body axes x fwd, y right, z down; per rad; rates p̂ = pb/2V, q̂ = qc/2V, r̂ = rb/2V"
        );
        let _ = writeln!(
            s,
            "CL_alpha {:.5}  CL_q {:.5}  Cm_alpha {:.5}  Cm_q {:.5}",
            d.CL_alpha, d.CL_q, d.Cm_alpha, d.Cm_q
        );
        let _ = writeln!(
            s,
            "CY_beta {:.5}  Cl_beta {:.5}  Cl_p {:.5}  Cn_beta {:.5}  Cn_r {:.5}",
            d.CY_beta, d.Cl_beta, d.Cl_p, d.Cn_beta, d.Cn_r
        );
        s
    }
}

/// The document of a `.stab` import. The CLI prints none (a `.stab` becomes the aircraft file
/// of `-o`); this is what the library's callers get as the result's values.
#[derive(Serialize)]
struct StabDocument<'a> {
    case: usize,
    cases: usize,
    alpha_deg: f64,
    derivatives: &'a LinearDerivatives,
    aircraft_toml: &'a str,
    notes: &'a [String],
    warnings: &'a Warnings,
}

impl CommandOutput for StabOutcome {
    /// The case, its derivatives, the aircraft file's TOML, the notes and the warnings (the
    /// CLI has no `--json` for a `.stab`).
    fn json(&self) -> Result<serde_json::Value> {
        super::json_value(&StabDocument {
            case: self.case,
            cases: self.cases,
            alpha_deg: self.alpha_deg,
            derivatives: &self.derivatives,
            aircraft_toml: &self.imported.toml,
            notes: &self.imported.notes,
            warnings: &self.warnings,
        })
    }

    /// The case and its main derivatives (without the `-> FILE` of the CLI:
    /// [`StabOutcome::text_with_output`]).
    fn text(&self) -> String {
        self.text_with_output(None)
    }

    fn notes(&self) -> Vec<String> {
        self.imported.notes.clone()
    }

    fn warnings(&self) -> Vec<String> {
        self.warnings.as_slice().to_vec()
    }
}

impl CommandOutput for UnsteadyDocument {
    /// The document (`import vspaero --json` of a `.qstab`-family file).
    fn json(&self) -> Result<serde_json::Value> {
        super::json_value(self)
    }

    /// The sign convention, then each case's derivatives with the file's names and values.
    fn text(&self) -> String {
        // Writing to a String cannot fail: the `let _ =` below drop an always-Ok result.
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{}: unsteady derivatives, per rad of the nondimensional rate",
            self.file
        );
        let _ = writeln!(s, "sign: {}", self.sign_convention);
        for c in &self.cases {
            let _ = writeln!(
                s,
                "case {} (AoA {} deg):",
                c.case,
                c.alpha_deg.map_or("?".to_string(), |v| v.to_string())
            );
            for d in &c.derivatives {
                let _ = writeln!(
                    s,
                    "  {:<22} {:>12.6}   (file: {} = {})",
                    d.name, d.value, d.file_name, d.file_value
                );
            }
        }
        s
    }

    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }
}

impl CommandOutput for PolarDocument {
    /// The document (`import vspaero --json` of a `.polar`): column name → values.
    fn json(&self) -> Result<serde_json::Value> {
        super::json_value(&PolarDocument::json(self))
    }

    /// One line per case, a column per quantity in dynstab's names.
    fn text(&self) -> String {
        // Writing to a String cannot fail: the `let _ =` below drop an always-Ok result.
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{}: {} cases; dynstab names (Cl = CMl, Cm = CMm, Cn = CMn, CY = CFy)",
            self.file, self.rows
        );
        for (name, _) in &self.columns {
            let _ = write!(s, "{name:>12}");
        }
        let _ = writeln!(s);
        for i in 0..self.rows {
            for (_, c) in &self.columns {
                let _ = write!(s, "{:>12.6}", c[i]);
            }
            let _ = writeln!(s);
        }
        s
    }
}

impl CommandOutput for ImportVspaeroOutcome {
    fn json(&self) -> Result<serde_json::Value> {
        match self {
            ImportVspaeroOutcome::Stab(s) => s.json(),
            ImportVspaeroOutcome::Unsteady(d) => d.json(),
            ImportVspaeroOutcome::Polar(p) => CommandOutput::json(p),
        }
    }

    fn text(&self) -> String {
        match self {
            ImportVspaeroOutcome::Stab(s) => s.text(),
            ImportVspaeroOutcome::Unsteady(d) => d.text(),
            ImportVspaeroOutcome::Polar(p) => p.text(),
        }
    }

    fn notes(&self) -> Vec<String> {
        match self {
            ImportVspaeroOutcome::Stab(s) => s.notes(),
            ImportVspaeroOutcome::Unsteady(d) => d.notes(),
            ImportVspaeroOutcome::Polar(p) => p.notes(),
        }
    }

    fn warnings(&self) -> Vec<String> {
        match self {
            ImportVspaeroOutcome::Stab(s) => s.warnings(),
            ImportVspaeroOutcome::Unsteady(d) => d.warnings(),
            ImportVspaeroOutcome::Polar(p) => p.warnings(),
        }
    }
}

/// Metres per VSPAERO length unit of `--length-unit`.
fn length_unit(s: &str) -> Result<f64> {
    Ok(match s {
        "m" => 1.0,
        "ft" => 0.3048,
        "in" => 0.0254,
        other => match other.parse::<f64>() {
            Ok(v) if v > 0.0 && v.is_finite() => v,
            _ => {
                return Err(Error::Request(format!(
                    "--length-unit must be m, ft, in or a positive number of metres, got '{s}'"
                )));
            }
        },
    })
}

/// Refuses the outputs a file type does not have (the caller's flags): a `.stab` becomes an
/// aircraft file, so it needs `output` and prints no JSON; the other types are printed (`json`
/// for JSON) and write no aircraft, so `output` is an error.
pub fn check_outputs(file: &Path, output: Option<&Path>, json: bool) -> Result<()> {
    let kind = VspFile::of_path(file)?;
    match (kind, output, json) {
        (VspFile::Stab, None, _) => Err(Error::Request(
            "a .stab imports to an aircraft file: give -o FILE.toml".into(),
        )),
        (VspFile::Stab, Some(_), true) => Err(Error::Request(
            "--json prints the derivatives of a .qstab/.pstab/.rstab or the cases of a .polar; \
             a .stab is written to the aircraft file of -o: drop --json"
                .into(),
        )),
        (VspFile::Unsteady | VspFile::Polar | VspFile::History, Some(out), _) => {
            Err(Error::Request(format!(
                "-o {} writes the aircraft of a .stab, but {} is a {}, which writes no aircraft \
                 (its values are printed; --json for JSON): drop -o",
                out.display(),
                file.display(),
                match kind {
                    VspFile::Unsteady => "file of unsteady derivatives",
                    VspFile::Polar => ".polar",
                    _ => ".history",
                }
            )))
        }
        _ => Ok(()),
    }
}

/// The options of a request that only a `.stab` uses (they shape the aircraft it becomes),
/// as the flags that set them.
fn stab_only_options(r: &ImportVspaeroRequest) -> Vec<&'static str> {
    let defaults = ImportVspaeroRequest::default();
    let m = &r.mass_options;
    [
        ("--case", r.case.is_some()),
        ("--alpha", r.alpha.is_some()),
        ("--mass-kg", m.mass_kg.is_some()),
        ("--ixx", m.ixx.is_some()),
        ("--iyy", m.iyy.is_some()),
        ("--izz", m.izz.is_some()),
        ("--ixz", m.ixz != 0.0),
        ("--control", !r.control.is_empty()),
        ("--length-unit", r.length_unit != defaults.length_unit),
        ("--speed", r.speed.is_some()),
        ("--altitude", r.altitude != defaults.altitude),
        ("--density", r.density.is_some()),
        ("--name", r.name.is_some()),
    ]
    .into_iter()
    .filter_map(|(flag, given)| given.then_some(flag))
    .collect()
}

/// Runs `dynstab import vspaero`.
pub fn run(request: &ImportVspaeroRequest) -> Result<ImportVspaeroOutcome> {
    let source = request.file.display().to_string();
    let kind = VspFile::of_path(&request.file)?;
    if kind != VspFile::Stab {
        let unused = stab_only_options(request);
        if !unused.is_empty() {
            return Err(Error::Request(format!(
                "{} only shape the aircraft a .stab becomes, but {source} is not a .stab: drop \
                 {}",
                unused.join(", "),
                if unused.len() == 1 { "it" } else { "them" }
            )));
        }
    }
    match kind {
        VspFile::Stab => Ok(ImportVspaeroOutcome::Stab(Box::new(stab(
            request, &source,
        )?))),
        VspFile::Unsteady => Ok(ImportVspaeroOutcome::Unsteady(unsteady(request, &source)?)),
        VspFile::Polar => Ok(ImportVspaeroOutcome::Polar(polar(request, &source)?)),
        VspFile::History => Err(Error::Request(format!(
            "{source}: a .history is a time record: read it with `dynstab fit forced {source} --axis ...`"
        ))),
    }
}

fn stab(a: &ImportVspaeroRequest, source: &str) -> Result<StabOutcome> {
    let Some(mass) = a.mass_options.complete() else {
        return Err(Error::Request(
            "the aircraft file needs the mass: --mass-kg --ixx --iyy --izz (and --ixz)".into(),
        ));
    };
    if let (Some(n), Some(alpha)) = (a.case, a.alpha) {
        return Err(Error::Request(format!(
            "--case {n} and --alpha {alpha} both choose the .stab case: give one of them"
        )));
    }
    let cases = vspaero::read_stab(&a.file)?;
    let case = vspaero::pick_case(&cases, a.case, a.alpha, source)?;
    let name = a.name.clone().unwrap_or_else(|| {
        a.file
            .file_stem()
            .map_or("vspaero".to_string(), |s| s.to_string_lossy().to_string())
    });
    let opts = StabImport {
        name,
        mass,
        length_unit_m: length_unit(&a.length_unit)?,
        speed: a.speed,
        altitude: a.altitude,
        density: a.density,
        controls: a
            .control
            .iter()
            .map(|c| vspaero::ControlGroup::parse(c))
            .collect::<Result<Vec<_>>>()?,
    };
    let imported = vspaero::stab_to_aircraft(case, &opts, source)?;
    let derivatives = match &imported.aircraft.aero {
        Aerodynamics::Linear(d) => *d,
        _ => {
            return Err(Error::Numerical(
                "internal: the import builds a linear model".into(),
            ));
        }
    };
    Ok(StabOutcome {
        case: case.case,
        cases: cases.len(),
        alpha_deg: case.values.get("AoA_").copied().unwrap_or(f64::NAN),
        warnings: stab_warnings(case, &derivatives),
        imported,
        derivatives,
    })
}

/// The warnings of an imported `.stab` case: a negative CD0 (no physical drag), and a case
/// outside the linear range of a vortex lattice such as VSPAERO's — |AoA_| or |Beta_| beyond
/// the small-angle limit [`SMALL_ANGLE_DEG`] (flat wake, linearised boundary condition;
/// docs/validity.md), Mach_ beyond [`PRANDTL_GLAUERT_WARN_MACH`] (where the Prandtl–Glauert
/// correction over-predicts compressibility), or supersonic — whose derivatives the aircraft
/// file then holds as if linear.
fn stab_warnings(case: &StabCase, d: &LinearDerivatives) -> Warnings {
    let mut w = Warnings::new();
    let n = case.case;
    let value = |k: &str| case.values.get(k).copied().filter(|v| v.is_finite());
    if d.CD0 < 0.0 {
        w.push(format!(
            "VSPAERO case {n}: CD0 = {:.5} (the case's CD extrapolated linearly to α = 0 with \
             CD_alpha {:.5}) is negative, which no drag is: the aircraft would gain energy \
             (a case far from α = 0, or VSPAERO run without parasite drag)",
            d.CD0, d.CD_alpha
        ));
    }
    for (key, name) in [("AoA_", "α"), ("Beta_", "β")] {
        if let Some(a) = value(key)
            && a.abs() > SMALL_ANGLE_DEG
        {
            w.push(format!(
                "VSPAERO case {n}: {key} = {a} deg puts {name} beyond the vortex lattice's \
                 small-angle range (|{name}| ≤ {SMALL_ANGLE_DEG}°): the case is outside the \
                 linear range its derivatives hold for"
            ));
        }
    }
    if let Some(m) = value("Mach_") {
        if m >= 1.0 {
            w.push(format!(
                "VSPAERO case {n}: Mach_ = {m} is supersonic: dynstab's linear model and its \
                 Prandtl–Glauert checks are subsonic, so the derivatives hold for this Mach only"
            ));
        } else if m > PRANDTL_GLAUERT_WARN_MACH {
            w.push(format!(
                "VSPAERO case {n}: Mach_ = {m} is beyond {PRANDTL_GLAUERT_WARN_MACH}, where the \
                 Prandtl–Glauert correction of a lattice over-predicts compressibility"
            ));
        }
    }
    w
}

fn unsteady(a: &ImportVspaeroRequest, source: &str) -> Result<UnsteadyDocument> {
    let cases = vspaero::read_stab(&a.file)?;
    let ext = a.file.extension().and_then(|e| e.to_str()).unwrap_or("");
    let (sign, convention) = vspaero::unsteady_sign(ext);
    let out = vspaero::unsteady_derivatives(&cases, sign);
    let warnings = vspaero::unsteady_warnings(&out);
    Ok(UnsteadyDocument {
        file: source.to_string(),
        sign_convention: convention,
        units: "per rad of the nondimensional rate (q̂ = qc/2V, p̂ = pb/2V, r̂ = rb/2V)",
        cases: out,
        warnings,
    })
}

fn polar(a: &ImportVspaeroRequest, source: &str) -> Result<PolarDocument> {
    let text = crate::files::read_input_text(&a.file)?;
    let table = vspaero::parse_polar(&text, source)?;
    let wanted = [
        ("AoA", "alpha_deg"),
        ("Beta", "beta_deg"),
        ("Mach", "Mach"),
        ("CL", "CL"),
        ("CDtot", "CD"),
        ("CFy", "CY"),
        ("CMl", "Cl"),
        ("CMm", "Cm"),
        ("CMn", "Cn"),
    ];
    Ok(PolarDocument {
        file: source.to_string(),
        rows: table.rows(),
        columns: wanted
            .iter()
            .filter_map(|(file, ours)| table.column(file).map(|c| (*ours, c.to_vec())))
            .collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::parse_request;

    fn data(name: &str) -> String {
        format!("{}/tests/data/interop/{name}", env!("CARGO_MANIFEST_DIR"))
    }

    #[test]
    fn a_stab_request_from_json_builds_the_aircraft_of_its_case() {
        let json = format!(
            r#"{{"file": "{}", "case": 2, "mass_kg": 1.2, "ixx": 0.08, "iyy": 0.02, "izz": 0.1}}"#,
            data("PR6_001_DegenGeom.stab")
        );
        let request: ImportVspaeroRequest = parse_request(&json).unwrap();
        let ImportVspaeroOutcome::Stab(s) = run(&request).unwrap() else {
            panic!("a .stab gives an aircraft");
        };
        assert_eq!((s.case, s.cases, s.alpha_deg), (2, 2, -9.0));
        assert_eq!(s.imported.aircraft.mass.mass, 1.2);
        // The values `import vspaero` printed for this case before the commands layer.
        let d = &s.derivatives;
        for (v, want) in [
            (d.CL_alpha, 4.26304),
            (d.Cm_alpha, -0.01351),
            (d.Cn_beta, 0.05510),
        ] {
            assert!((v - want).abs() < 5e-6, "{v} vs {want}");
        }
        assert!(s.imported.toml.contains("Cm_alpha"));
        let no_mass = ImportVspaeroRequest {
            mass_options: MassOptions {
                mass_kg: None,
                ..request.mass_options
            },
            ..request
        };
        assert!(run(&no_mass).unwrap_err().to_string().contains("--mass-kg"));
    }

    #[test]
    fn the_text_of_each_file_type_shows_its_document() {
        let request = ImportVspaeroRequest {
            file: data("PR6_001_DegenGeom.stab").into(),
            case: Some(2),
            mass_options: MassOptions {
                mass_kg: Some(1.2),
                ixx: Some(0.08),
                iyy: Some(0.02),
                izz: Some(0.1),
                ixz: 0.0,
            },
            ..ImportVspaeroRequest::default()
        };
        let outcome = run(&request).unwrap();
        let ImportVspaeroOutcome::Stab(s) = &outcome else {
            panic!("a .stab gives an aircraft");
        };
        let text = outcome.text();
        assert!(
            text.starts_with("VSPAERO case 2 of 2 (AoA -9 deg)\n"),
            "{text}"
        );
        assert!(text.contains(&format!("Cm_alpha {:.5}", s.derivatives.Cm_alpha)));
        let written = s.text_with_output(Some(Path::new("pr6.toml")));
        assert_eq!(written, text.replacen(" deg)\n", " deg) -> pr6.toml\n", 1));
        let json = outcome.json().unwrap();
        assert_eq!(json["case"], 2);
        assert_eq!(
            json["derivatives"]["Cm_alpha"].as_f64(),
            Some(s.derivatives.Cm_alpha)
        );
        assert_eq!(outcome.notes(), s.imported.notes);

        let polar = run(&ImportVspaeroRequest {
            file: data("G103A_DegenGeom.polar").into(),
            ..ImportVspaeroRequest::default()
        })
        .unwrap();
        let ImportVspaeroOutcome::Polar(p) = &polar else {
            panic!("a .polar gives its cases");
        };
        let text = polar.text();
        assert_eq!(text.lines().count(), 2 + p.rows);
        let first_cl = format!("{:>12.6}", p.json()["CL"][0]);
        assert!(text.lines().nth(2).unwrap().contains(&first_cl), "{text}");
        let json = polar.json().unwrap();
        assert_eq!(json["CL"].as_array().unwrap().len(), p.rows);

        let unsteady = run(&ImportVspaeroRequest {
            file: data("PR6_001_DegenGeom.qstab").into(),
            ..ImportVspaeroRequest::default()
        })
        .unwrap();
        let ImportVspaeroOutcome::Unsteady(d) = &unsteady else {
            panic!("a .qstab gives unsteady derivatives");
        };
        let text = unsteady.text();
        assert!(text.starts_with(&format!("{}: unsteady derivatives", d.file)));
        assert_eq!(
            text.lines().filter(|l| l.starts_with("case ")).count(),
            d.cases.len()
        );
        assert_eq!(unsteady.warnings(), d.warnings);
        assert_eq!(unsteady.json().unwrap()["file"], d.file.as_str());
    }

    #[test]
    fn a_polar_lists_its_columns_in_dynstab_names() {
        let request = ImportVspaeroRequest {
            file: data("G103A_DegenGeom.polar").into(),
            ..ImportVspaeroRequest::default()
        };
        let ImportVspaeroOutcome::Polar(p) = run(&request).unwrap() else {
            panic!("a .polar gives its cases");
        };
        let json = p.json();
        assert_eq!(json["alpha_deg"].len(), p.rows);
        assert!(p.rows >= 4 && json.contains_key("CL") && json.contains_key("Cm"));
    }
}
