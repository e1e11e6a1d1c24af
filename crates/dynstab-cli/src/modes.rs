//! `dynstab modes`: trim, linearize, name the eigenmodes and grade them against MIL-F-8785C.

use std::path::PathBuf;

use anyhow::Context;
use dynstab::aircraft::{Aircraft, AircraftClass, FlightPhase};
use dynstab::flying_qualities::{FlyingQualities, assess};
use dynstab::linear::{ModalAnalysis, analyse, jacobian_6dof, linearize};
use dynstab::report::figure::{Figure, Panel, Series, SeriesStyle};
use dynstab::trim::TrimTarget;

/// Arguments of `dynstab modes`.
#[derive(clap::Args)]
pub struct ModesArgs {
    /// Aircraft file or built-in example name.
    pub aircraft: String,
    /// MIL-F-8785C airplane class (overrides the file's [flying_qualities] class).
    #[arg(long, value_parser = ["I", "II", "III", "IV"])]
    pub class: Option<String>,
    /// Flight-phase category (overrides the file's [flying_qualities] category).
    #[arg(long, value_parser = ["A", "B", "C"])]
    pub category: Option<String>,
    /// Print JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Write an s-plane plot (.svg or .png) of the eigenvalues.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

fn parse_class(s: &str) -> AircraftClass {
    match s {
        "I" => AircraftClass::I,
        "II" => AircraftClass::II,
        "III" => AircraftClass::III,
        _ => AircraftClass::IV,
    }
}

fn parse_category(s: &str) -> FlightPhase {
    match s {
        "A" => FlightPhase::A,
        "B" => FlightPhase::B,
        _ => FlightPhase::C,
    }
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("—".into(), |x| format!("{x:.digits$}"))
}

pub fn run(args: ModesArgs) -> anyhow::Result<()> {
    let ac = Aircraft::load_named_or_file(&args.aircraft)?;
    let lin = linearize(&ac, &TrimTarget::level(&ac))
        .with_context(|| format!("linearizing '{}'", ac.name))?;
    let analysis = analyse(&lin)?;
    // Independent check: the numerical Jacobian of the nonlinear 6-DOF at the same trim.
    let jac = jacobian_6dof(&ac, ac.aero.clone(), &lin.trim)?;
    let check = dynstab::linear::linearize::relative_discrepancy(
        &jac.longitudinal()?.a,
        &lin.longitudinal.a,
        1e-6,
    )
    .max(dynstab::linear::linearize::relative_discrepancy(
        &jac.lateral()?.a,
        &lin.lateral.a,
        1e-6,
    ));
    let class = args
        .class
        .as_deref()
        .map(parse_class)
        .or(ac.flying_qualities.class);
    let category = args
        .category
        .as_deref()
        .map(parse_category)
        .or(ac.flying_qualities.category);
    let fq = match (class, category) {
        (Some(c), Some(k)) => Some(assess(&lin, &analysis, c, k)),
        _ => None,
    };
    if let Some(path) = &args.plot {
        s_plane(&analysis, &ac.name)
            .save(path)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if args.json {
        let out = serde_json::json!({
            "aircraft": ac.name,
            "trim": lin.trim,
            "reference": lin.reference,
            "modes": analysis.modes,
            "approximations": analysis.approximations,
            "flying_qualities": fq,
            "dimensional_derivatives": lin.derivatives,
            "linearization_check": {
                "jacobian_vs_textbook_max_relative_difference": check,
            },
            "units": "eigenvalues 1/s; frequencies rad/s; times s; SI dimensional derivatives (see docs/linear.md)",
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    print_table(&ac.name, &lin, &analysis, fq.as_ref(), check);
    Ok(())
}

fn print_table(
    name: &str,
    lin: &dynstab::linear::Linearization,
    analysis: &ModalAnalysis,
    fq: Option<&FlyingQualities>,
    check: f64,
) {
    let t = &lin.trim;
    println!(
        "{name}: trim at V = {:.2} m/s, h = {:.0} m: α = {:.3}°, δe = {:.3}°, thrust = {:.1} N",
        t.speed,
        t.altitude,
        t.alpha.to_degrees(),
        t.elevator.to_degrees(),
        t.thrust
    );
    println!(
        "{:<13} {:>22} {:>9} {:>7} {:>9} {:>11} {:>9} {:>8}",
        "mode", "eigenvalue (1/s)", "ωn rad/s", "ζ", "period s", "T½/T2 s", "τ s", "stable"
    );
    for m in &analysis.modes {
        let l = m.eigenvalue();
        let eig = if m.eigenvalues.len() == 2 && l.im == 0.0 {
            format!("{:.4}, {:.4}", m.eigenvalues[0][0], m.eigenvalues[1][0])
        } else if l.im != 0.0 {
            format!("{:.4} ± {:.4}i", l.re, l.im)
        } else {
            format!("{:.4}", l.re)
        };
        let th = match (m.time_to_half_s, m.time_to_double_s) {
            (Some(h), _) => format!("½ {h:.2}"),
            (_, Some(d)) => format!("2× {d:.2}"),
            _ => "—".into(),
        };
        println!(
            "{:<13} {:>22} {:>9} {:>7} {:>9} {:>11} {:>9} {:>8}",
            m.name.as_str(),
            eig,
            opt(m.natural_frequency_rad_s, 4),
            opt(m.damping_ratio, 4),
            opt(m.period_s, 2),
            th,
            opt(m.time_constant_s, 3),
            if m.stable { "yes" } else { "NO" }
        );
    }
    println!("\napproximations (error vs full model):");
    for a in &analysis.approximations {
        println!(
            "  {:<13} ωn {:>8} ({:>7})  ζ {:>7} ({:>7})  {}",
            a.mode.as_str(),
            opt(a.natural_frequency_rad_s, 4),
            a.frequency_error
                .map_or("—".into(), |e| format!("{:+.1}%", 100.0 * e)),
            opt(a.damping_ratio, 4),
            a.damping_error
                .map_or("—".into(), |e| format!("{:+.1}%", 100.0 * e)),
            a.model
        );
    }
    match fq {
        Some(fq) => {
            println!(
                "\nMIL-F-8785C, class {:?}, category {:?} (level 4 = worse than Level 3):",
                fq.class, fq.category
            );
            for m in &fq.modes {
                let crit: Vec<String> = m
                    .criteria
                    .iter()
                    .map(|c| format!("{} = {:.4} (L{})", c.quantity, c.value, c.level))
                    .collect();
                println!("  {:<13} Level {}  {}", m.mode, m.level, crit.join(", "));
                for n in &m.notes {
                    println!("  {:<13}   note: {n}", "");
                }
            }
        }
        None => println!(
            "\nflying qualities: the file gives no [flying_qualities] class/category; pass \
             --class and --category"
        ),
    }
    println!("\nJacobian vs textbook state space: max relative difference {check:.1e}");
}

/// Eigenvalues on the s-plane with constant-ζ rays and constant-ωn arcs.
fn s_plane(analysis: &ModalAnalysis, name: &str) -> Figure {
    let radius = analysis
        .modes
        .iter()
        .flat_map(|m| m.eigenvalues.iter())
        .map(|e| e[0].hypot(e[1]))
        .fold(0.0f64, f64::max)
        .max(1e-3)
        * 1.15;
    let mut panel = Panel::new(
        format!("{name}: eigenvalues (constant ζ rays, constant ωn arcs)"),
        "real part σ (1/s)",
        "imaginary part ω (rad/s)",
    );
    for zeta in [0.1, 0.2, 0.35, 0.5, 0.7, 0.9] {
        let th = f64::acos(zeta);
        let (x, y) = (-radius * zeta, radius * th.sin());
        panel = panel.with(
            Series::line("", vec![0.0, x, 0.0, x], vec![0.0, y, 0.0, -y])
                .with_style(SeriesStyle::Guide),
        );
    }
    for k in 1..=4 {
        let w = radius * k as f64 / 4.0;
        let n = 60;
        let (xs, ys): (Vec<f64>, Vec<f64>) = (0..=n)
            .map(|i| {
                let a = std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * i as f64 / n as f64;
                (w * a.cos(), w * a.sin())
            })
            .unzip();
        panel = panel.with(Series::line("", xs, ys).with_style(SeriesStyle::Guide));
    }
    for m in &analysis.modes {
        let xs = m.eigenvalues.iter().map(|e| e[0]).collect();
        let ys = m.eigenvalues.iter().map(|e| e[1]).collect();
        panel = panel.with(Series::line(m.name.as_str(), xs, ys).with_style(SeriesStyle::Markers));
    }
    // Room on the right (where the legend sits) so it does not hide roots near the origin.
    let right = analysis
        .modes
        .iter()
        .flat_map(|m| m.eigenvalues.iter())
        .map(|e| e[0] * 1.2)
        .fold(0.0, f64::max);
    panel.x_range = Some((-radius, (0.6 * radius).max(right + 0.45 * radius)));
    panel.y_range = Some((-radius, radius));
    Figure::new(format!("{name}: s-plane"), vec![panel], 1)
}
