//! `dynstab derivatives`: stability and control derivatives of a geometry by the vortex lattice.

use std::path::PathBuf;

use anyhow::{Context, bail};
use dynstab::aero::vlm::{self, Analysis, Condition, Options};
use dynstab::aircraft::{
    Aircraft, ControlLimits, FlightCondition, FlyingQualitiesSpec, InitialState, MassProperties,
    Propulsion, Reference, Thrust,
};
use dynstab::geometry::Geometry;
use dynstab::io::avl;

/// Arguments of `dynstab derivatives`.
#[derive(clap::Args)]
pub struct DerivativesArgs {
    /// Geometry: an AVL `.avl` file, a dynstab geometry `.toml`, or a built-in name
    /// (uav, uav-vtail35, uav-vtail47, uav-vtail55, transport).
    pub geometry: String,
    /// Angle of attack, degrees.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub alpha: f64,
    /// Sideslip, degrees (positive: wind from the right).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub beta: f64,
    /// Mach number for Prandtl–Glauert (default: the geometry file's).
    #[arg(long)]
    pub mach: Option<f64>,
    /// Print JSON instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Threads for the LU factorisation (0: all).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Write the spanwise loading to this CSV file.
    #[arg(long)]
    pub loading: Option<PathBuf>,
    /// Write an aircraft TOML file with the body-axis derivatives as its [aero] table.
    #[arg(long, value_name = "AIRCRAFT.toml")]
    pub write_aero: Option<PathBuf>,
    /// AVL `.mass` file: mass, inertia and CG (the CG becomes the moment reference).
    #[arg(long)]
    pub mass_file: Option<PathBuf>,
    /// Mass, kg (instead of --mass-file).
    #[arg(long)]
    pub mass: Option<f64>,
    /// Roll inertia Ixx, kg·m².
    #[arg(long)]
    pub ixx: Option<f64>,
    /// Pitch inertia Iyy, kg·m².
    #[arg(long)]
    pub iyy: Option<f64>,
    /// Yaw inertia Izz, kg·m².
    #[arg(long)]
    pub izz: Option<f64>,
    /// Product of inertia Ixz = ∫xz dm, kg·m².
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub ixz: f64,
    /// Reference speed for the aircraft file, m/s.
    #[arg(long)]
    pub speed: Option<f64>,
    /// Reference altitude for the aircraft file, m.
    #[arg(long, default_value_t = 0.0)]
    pub altitude: f64,
    /// Metres per geometry length unit when no mass file gives it (AVL files have no unit).
    #[arg(long)]
    pub length_unit: Option<f64>,
}

pub fn run(args: DerivativesArgs) -> anyhow::Result<()> {
    let mut geometry = Geometry::load(&args.geometry)?;
    let mass = match &args.mass_file {
        Some(p) => Some(avl::read_mass(p)?),
        None => None,
    };
    let unit = match (&mass, args.length_unit) {
        (Some(_), Some(_)) => {
            bail!("give either --mass-file (its Lunit) or --length-unit, not both")
        }
        (Some(m), None) => m.length_unit,
        (None, Some(u)) => dynstab::error::require_positive("--length-unit", u)?,
        (None, None) => 1.0,
    };
    if let Some(m) = &mass {
        // Moments about the CG of the mass file (converted to geometry units).
        geometry.reference.point = m.cg.map(|x| x / unit);
        geometry
            .notes
            .push("moment reference point = CG from the mass file".into());
    }
    if let Some(m) = args.mach {
        geometry.mach = m;
    }
    let condition = Condition {
        alpha: dynstab::error::require_finite("--alpha", args.alpha)?.to_radians(),
        beta: dynstab::error::require_finite("--beta", args.beta)?.to_radians(),
        mach: geometry.mach,
    };
    let options = Options {
        threads: args.threads,
        ..Options::default()
    };
    let analysis = vlm::analyse(&geometry, &condition, &options)?;
    if args.json {
        let json = serde_json::to_string_pretty(&to_json(&geometry, &analysis))?;
        emit(&format!("{json}\n"))?;
    } else {
        emit(&tables(&geometry, &analysis))?;
    }
    if let Some(path) = &args.loading {
        write_loading(path, &analysis)?;
    }
    if let Some(path) = &args.write_aero {
        let mass_props = match (&mass, args.mass, args.ixx, args.iyy, args.izz) {
            (Some(m), None, None, None, None) => MassProperties {
                mass: m.mass,
                Ixx: m.ixx,
                Iyy: m.iyy,
                Izz: m.izz,
                Ixz: m.ixz,
                xcg: None,
            },
            (None, Some(mass), Some(ixx), Some(iyy), Some(izz)) => MassProperties {
                mass,
                Ixx: ixx,
                Iyy: iyy,
                Izz: izz,
                Ixz: args.ixz,
                xcg: None,
            },
            (Some(_), ..) => bail!(
                "give the mass either with --mass-file or with --mass/--ixx/--iyy/--izz, not both"
            ),
            _ => bail!(
                "--write-aero needs the mass: --mass-file FILE.mass, or all of --mass --ixx --iyy --izz"
            ),
        };
        let Some(speed) = args.speed else {
            bail!("--write-aero needs the reference speed --speed (m/s)");
        };
        let r = &geometry.reference;
        let aircraft = Aircraft {
            name: geometry.name.clone(),
            reference: Reference {
                area: r.area * unit * unit,
                span: r.span * unit,
                chord: r.chord * unit,
                moment_reference: dynstab::aircraft::DEFAULT_MOMENT_REFERENCE,
            },
            mass: mass_props,
            condition: FlightCondition {
                speed,
                altitude: args.altitude,
                density: None,
            },
            initial: InitialState::default(),
            propulsion: Propulsion::Simple(Thrust::Trim),
            aero: analysis.linear_derivatives().into(),
            limits: ControlLimits::default(),
            flying_qualities: FlyingQualitiesSpec::default(),
        };
        aircraft.validate()?;
        let header = format!(
            "# Written by `dynstab derivatives {}` (vortex lattice, {} vortices, alpha = {} deg, beta = {} deg, Mach {}).\n\
             # Derivatives: body axes, per radian; rates p̂ = pb/2V, q̂ = qc/2V, r̂ = rb/2V (docs/conventions.md).\n\
             # CL0/Cm0 are linear extrapolations to alpha = 0; CD0 is the geometry's CDp; alpha-dot and speed derivatives are 0 (steady lattice).\n",
            args.geometry, analysis.n_vortices, args.alpha, args.beta, condition.mach
        );
        let text = format!("{header}{}", aircraft.to_toml_string()?);
        std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

fn to_json(geometry: &Geometry, a: &Analysis) -> serde_json::Value {
    serde_json::json!({
        "geometry": geometry.name,
        "condition": {
            "alpha_deg": a.condition.alpha.to_degrees(),
            "beta_deg": a.condition.beta.to_degrees(),
            "mach": a.condition.mach,
        },
        "units": "coefficients nondimensional; derivatives per radian; rates p̂ = pb/2V, q̂ = qc/2V, r̂ = rb/2V; neutral_point_x in geometry length units, body axes (x forward)",
        "vortices": a.n_vortices,
        "totals": {
            "CL": a.totals.CL,
            "CDi": a.totals.CDi,
            "CY": a.totals.CY,
            "Cl": a.totals.Cl,
            "Cm": a.totals.Cm,
            "Cn": a.totals.Cn,
        },
        "stability_axes": vlm::table_map(&a.stability_axes),
        "body_axes": vlm::table_map(&a.body_axes),
        "neutral_point_x": a.neutral_point_x,
        "static_margin": a.static_margin,
        "span_efficiency": a.span_efficiency,
        "timing_s": a.timing,
        "notes": a.notes,
    })
}

fn tables(geometry: &Geometry, a: &Analysis) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    let c = &a.condition;
    let _ = writeln!(
        o,
        "{} — vortex lattice, {} vortices",
        geometry.name, a.n_vortices
    );
    let _ = writeln!(
        o,
        "alpha = {:.3} deg, beta = {:.3} deg, Mach = {:.3}; body axes x forward, y right, z down; per radian; p̂ = pb/2V, q̂ = qc/2V, r̂ = rb/2V",
        c.alpha.to_degrees(),
        c.beta.to_degrees(),
        c.mach
    );
    let t = &a.totals;
    let _ = writeln!(
        o,
        "CL = {:.5}  CDi = {:.6}  CY = {:.5}  Cl = {:.5}  Cm = {:.5}  Cn = {:.5}",
        t.CL, t.CDi, t.CY, t.Cl, t.Cm, t.Cn
    );
    let _ = writeln!(
        o,
        "neutral point x = {:.5} (body axes, geometry units), static margin = {:.4} c, span efficiency e = {:.4}",
        a.neutral_point_x, a.static_margin, a.span_efficiency
    );
    for (title, table) in [
        ("stability axes", &a.stability_axes),
        ("body axes", &a.body_axes),
    ] {
        writeln!(o, "\n{title}:").ok();
        let vars: Vec<String> = table
            .entries()
            .iter()
            .filter(|(n, _)| n.starts_with("CL_"))
            .map(|(n, _)| n[3..].to_string())
            .collect();
        write!(o, "{:>6}", "").ok();
        for v in &vars {
            write!(o, "{v:>12}").ok();
        }
        writeln!(o).ok();
        for coef in vlm::table::COEFFICIENTS {
            write!(o, "{coef:>6}").ok();
            for v in &vars {
                write!(o, "{:>12.5}", table.get(&format!("{coef}_{v}"))).ok();
            }
            writeln!(o).ok();
        }
    }
    let tm = &a.timing;
    let _ = writeln!(
        o,
        "\ntime: influence {:.3} s, LU {:.3} s, solves {:.3} s, forces {:.3} s",
        tm.influence, tm.lu, tm.solves, tm.forces
    );
    for n in &a.notes {
        writeln!(o, "note: {n}").ok();
    }
    o
}

/// Writes to stdout; a closed pipe (e.g. `| head`) ends the output quietly instead of panicking.
fn emit(text: &str) -> anyhow::Result<()> {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}

fn write_loading(path: &PathBuf, a: &Analysis) -> anyhow::Result<()> {
    let mut s = String::from(
        "# span loading; y, z body axes in geometry length units; c_cl_over_cref = c·cl/c_ref; cl = section lift coefficient\nsurface,y,z,chord,c_cl_over_cref,cl\n",
    );
    for l in &a.span_loading {
        s.push_str(&format!(
            "{},{},{},{},{},{}\n",
            l.surface.replace(',', " "),
            l.y,
            l.z,
            l.chord,
            l.c_cl_over_cref,
            l.cl
        ));
    }
    std::fs::write(path, s).with_context(|| format!("writing {}", path.display()))
}
