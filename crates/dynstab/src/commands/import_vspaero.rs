//! `dynstab import vspaero FILE`: an aircraft from a VSPAERO `.stab`, and the unsteady
//! derivatives of a `.qstab`/`.pstab`/`.rstab` or the cases of a `.polar`, in dynstab's axes
//! and names (docs/interop.md).

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::MassOptions;
use crate::aero::{Aerodynamics, LinearDerivatives};
use crate::error::{Error, Result};
use crate::io::vspaero::{self, ImportedAircraft, StabImport, UnsteadyCase, VspFile};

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

/// Runs `dynstab import vspaero`.
pub fn run(request: &ImportVspaeroRequest) -> Result<ImportVspaeroOutcome> {
    let source = request.file.display().to_string();
    match VspFile::of_path(&request.file)? {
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
        imported,
        derivatives,
    })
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
