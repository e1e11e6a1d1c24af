//! `dynstab import vspaero FILE`: an aircraft file from a VSPAERO `.stab`, and the unsteady
//! derivatives of a `.qstab`/`.pstab`/`.rstab` or the cases of a `.polar`, in dynstab's axes
//! and names (docs/interop.md).

use std::path::PathBuf;

use anyhow::bail;
use clap::{Args, Subcommand};
use dynstab::aircraft::MassProperties;
use dynstab::io::csv_out;
use dynstab::io::vspaero::{self, StabImport, VspFile};

use crate::output::{outln, print_json};

/// Arguments of `dynstab import`.
#[derive(Args)]
pub struct ImportArgs {
    #[command(subcommand)]
    source: Source,
}

#[derive(Subcommand)]
enum Source {
    /// OpenVSP VSPAERO outputs: .stab → aircraft TOML (-o); .qstab/.pstab/.rstab, .polar → printed.
    Vspaero(VspaeroArgs),
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
struct VspaeroArgs {
    /// The VSPAERO output (.stab, .qstab, .pstab, .rstab, .polar).
    file: PathBuf,
    /// Aircraft TOML to write (.stab only; written atomically, never over the input).
    #[arg(short, long, value_name = "FILE.toml")]
    output: Option<PathBuf>,
    /// The .stab case to import (1-based), when the file holds several.
    #[arg(long)]
    case: Option<usize>,
    /// The .stab case at this AoA_, deg.
    #[arg(long, value_name = "DEG")]
    alpha: Option<f64>,
    /// Mass, kg.
    #[arg(long, value_name = "KG")]
    mass: Option<f64>,
    /// Ixx about the CG (VSPAERO's Xcg_), kg·m².
    #[arg(long)]
    ixx: Option<f64>,
    /// Iyy, kg·m².
    #[arg(long)]
    iyy: Option<f64>,
    /// Izz, kg·m².
    #[arg(long)]
    izz: Option<f64>,
    /// Ixz, kg·m².
    #[arg(long, default_value_t = 0.0)]
    ixz: f64,
    /// A control-group column as a dynstab control (.stab only; repeatable):
    /// `elevator=ConGrp_1`, `aileron=-ConGrp_2` (a minus when a positive group deflection is
    /// dynstab's negative one: δe, δa trailing edge down, δa of the right aileron, δr trailing
    /// edge left). VSPAERO's file says neither which group is which nor its sign.
    #[arg(long = "control", value_name = "CONTROL=[-]ConGrp_N")]
    controls: Vec<String>,
    /// VSPAERO's length unit: m, ft, in, or metres per unit.
    #[arg(long, default_value = "m")]
    length_unit: String,
    /// Reference speed, m/s (default Vinf_ × length unit).
    #[arg(long, value_name = "M_PER_S")]
    speed: Option<f64>,
    /// Altitude of the condition, m.
    #[arg(long, default_value_t = 0.0)]
    altitude: f64,
    /// Constant density, kg/m³ (default ISA at the altitude).
    #[arg(long)]
    density: Option<f64>,
    /// Aircraft name (default the file stem).
    #[arg(long)]
    name: Option<String>,
    /// Print JSON (.qstab family and .polar).
    #[arg(long)]
    json: bool,
}

/// Runs `dynstab import`.
pub fn run(args: ImportArgs) -> anyhow::Result<()> {
    match args.source {
        Source::Vspaero(a) => vspaero_run(a),
    }
}

fn vspaero_run(a: VspaeroArgs) -> anyhow::Result<()> {
    let source = a.file.display().to_string();
    match VspFile::of_path(&a.file)? {
        VspFile::Stab => stab(&a, &source),
        VspFile::Unsteady => unsteady(&a, &source),
        VspFile::Polar => polar(&a, &source),
        VspFile::History => bail!(
            "{source}: a .history is a time record: read it with `dynstab fit forced {source} --axis ...`"
        ),
    }
}

fn length_unit(s: &str) -> anyhow::Result<f64> {
    Ok(match s {
        "m" => 1.0,
        "ft" => 0.3048,
        "in" => 0.0254,
        other => match other.parse::<f64>() {
            Ok(v) if v > 0.0 && v.is_finite() => v,
            _ => bail!("--length-unit must be m, ft, in or a positive number of metres, got '{s}'"),
        },
    })
}

fn stab(a: &VspaeroArgs, source: &str) -> anyhow::Result<()> {
    let Some(output) = &a.output else {
        bail!("a .stab imports to an aircraft file: give -o FILE.toml");
    };
    let (Some(mass), Some(ixx), Some(iyy), Some(izz)) = (a.mass, a.ixx, a.iyy, a.izz) else {
        bail!("the aircraft file needs the mass: --mass --ixx --iyy --izz (and --ixz)");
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
        mass: MassProperties {
            mass,
            Ixx: ixx,
            Iyy: iyy,
            Izz: izz,
            Ixz: a.ixz,
            xcg: None,
        },
        length_unit_m: length_unit(&a.length_unit)?,
        speed: a.speed,
        altitude: a.altitude,
        density: a.density,
        controls: a
            .controls
            .iter()
            .map(|c| vspaero::ControlGroup::parse(c))
            .collect::<dynstab::Result<Vec<_>>>()?,
    };
    let imported = vspaero::stab_to_aircraft(case, &opts, source)?;
    csv_out::write_text(output, &[a.file.as_path()], &imported.toml)?;
    let d = match &imported.aircraft.aero {
        dynstab::aero::Aerodynamics::Linear(d) => *d,
        _ => bail!("internal: the import builds a linear model"),
    };
    outln!(
        "VSPAERO case {} of {} (AoA {} deg) -> {}",
        case.case,
        cases.len(),
        case.values.get("AoA_").copied().unwrap_or(f64::NAN),
        output.display()
    );
    outln!("body axes x fwd, y right, z down; per rad; rates p̂ = pb/2V, q̂ = qc/2V, r̂ = rb/2V");
    outln!(
        "CL_alpha {:.5}  CL_q {:.5}  Cm_alpha {:.5}  Cm_q {:.5}",
        d.CL_alpha,
        d.CL_q,
        d.Cm_alpha,
        d.Cm_q
    );
    outln!(
        "CY_beta {:.5}  Cl_beta {:.5}  Cl_p {:.5}  Cn_beta {:.5}  Cn_r {:.5}",
        d.CY_beta,
        d.Cl_beta,
        d.Cl_p,
        d.Cn_beta,
        d.Cn_r
    );
    for n in &imported.notes {
        eprintln!("note: {n}");
    }
    Ok(())
}

fn unsteady(a: &VspaeroArgs, source: &str) -> anyhow::Result<()> {
    let cases = vspaero::read_stab(&a.file)?;
    let ext = a.file.extension().and_then(|e| e.to_str()).unwrap_or("");
    let (sign, convention) = vspaero::unsteady_sign(ext);
    let out = vspaero::unsteady_derivatives(&cases, sign);
    let warnings = vspaero::unsteady_warnings(&out);
    if a.json {
        #[derive(serde::Serialize)]
        struct Doc<'a> {
            file: &'a str,
            sign_convention: &'a str,
            units: &'a str,
            cases: &'a [vspaero::UnsteadyCase],
            warnings: &'a [String],
        }
        return print_json(&Doc {
            file: source,
            sign_convention: convention,
            units: "per rad of the nondimensional rate (q̂ = qc/2V, p̂ = pb/2V, r̂ = rb/2V)",
            cases: &out,
            warnings: &warnings,
        });
    }
    outln!("{source}: unsteady derivatives, per rad of the nondimensional rate");
    outln!("sign: {convention}");
    for w in &warnings {
        outln!("warning: {w}");
    }
    for c in &out {
        outln!(
            "case {} (AoA {} deg):",
            c.case,
            c.alpha_deg.map_or("?".to_string(), |v| v.to_string())
        );
        for d in &c.derivatives {
            outln!(
                "  {:<22} {:>12.6}   (file: {} = {})",
                d.name,
                d.value,
                d.file_name,
                d.file_value
            );
        }
    }
    Ok(())
}

fn polar(a: &VspaeroArgs, source: &str) -> anyhow::Result<()> {
    let text = std::fs::read_to_string(&a.file).map_err(|e| dynstab::Error::io(&a.file, e))?;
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
    let cols: Vec<(&str, &[f64])> = wanted
        .iter()
        .filter_map(|(file, ours)| table.column(file).map(|c| (*ours, c)))
        .collect();
    if a.json {
        let doc: std::collections::BTreeMap<&str, &[f64]> = cols.iter().copied().collect();
        return print_json(&doc);
    }
    outln!(
        "{source}: {} cases; dynstab names (Cl = CMl, Cm = CMm, Cn = CMn, CY = CFy)",
        table.rows()
    );
    let mut line = String::new();
    for (name, _) in &cols {
        line.push_str(&format!("{name:>12}"));
    }
    outln!("{line}");
    for i in 0..table.rows() {
        let mut line = String::new();
        for (_, c) in &cols {
            line.push_str(&format!("{:>12.6}", c[i]));
        }
        outln!("{line}");
    }
    Ok(())
}
