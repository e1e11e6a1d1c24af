//! Static-sweep linear-region detection and slopes (the V-tail UAV thesis (UTM): yaw ±25° in 5° steps).

use crate::fit_support;

use dynstab::estimate::AngleUnit;
use dynstab::estimate::static_sweep::{SweepAngle, fit_static};
use dynstab::io::table::Table;
use fit_support::Rng;

/// Piecewise-linear odd function: slope `s1` up to `brk` degrees, `s2` beyond.
fn kinked(a: f64, brk: f64, s1: f64, s2: f64) -> f64 {
    let m = a.abs().min(brk) * s1 + (a.abs() - brk).max(0.0) * s2;
    m * a.signum()
}

fn table(header: &str, rows: impl Iterator<Item = Vec<f64>>) -> Table {
    let mut s = format!("{header}\n");
    for r in rows {
        let cells: Vec<String> = r.iter().map(|v| format!("{v:.15e}")).collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    Table::parse(s.as_bytes(), "sweep.csv").unwrap()
}

#[test]
fn finds_the_break_point_of_a_003_style_yaw_sweep() {
    // Cn breaks at 10° (slope −0.0015/deg → −0.0003/deg), CY is linear over the whole sweep.
    let tab = table(
        "psi,Cn,CY",
        (-5..=5).map(|k| {
            let a = 5.0 * k as f64;
            vec![a, 0.001 + kinked(a, 10.0, -0.0015, -0.0003), 0.012 * a]
        }),
    );
    let fit = fit_static(&tab, SweepAngle::Psi, AngleUnit::Deg, 0.02, Some(0.12)).unwrap();
    let cn = &fit.coefficients["Cn"];
    assert_eq!(cn.linear_limit_deg, Some(10.0));
    assert_eq!(cn.points_in_linear_region, 5);
    // Exact piecewise-linear data: slopes exact to rounding.
    assert!((cn.slope_per_deg.unwrap() + 0.0015).abs() < 1e-15);
    let per_rad = -0.0015 * 180.0 / std::f64::consts::PI;
    assert!((cn.slope_per_rad.unwrap() - per_rad).abs() < 1e-13);
    assert!((cn.intercept.unwrap() - 0.001).abs() < 1e-15);
    assert!((cn.large_amplitude_slope_per_deg.unwrap() + 0.0003).abs() < 1e-15);
    assert_eq!(fit.coefficients["CY"].linear_limit_deg, Some(25.0));
    // β = −ψ: static Cn_beta = −dCn/dψ per rad; AF = dynamic/static.
    let static_cnb = -per_rad;
    assert!((fit.static_cn_beta_per_rad.unwrap() - static_cnb).abs() < 1e-13);
    assert!((fit.amplification_factor.unwrap() - 0.12 / static_cnb).abs() < 1e-12);
}

#[test]
fn fine_sweep_and_noise_locate_the_break_within_two_steps() {
    // 1° steps, break at 12°: the detector can accept a point or two past the break while the
    // deviation (0.7·slope·1°) stays under 2 % of the range; it must stop by 14°.
    let tab = table(
        "beta,Cn",
        (-25..=25).map(|k| vec![k as f64, kinked(k as f64, 12.0, 0.002, 0.0006)]),
    );
    let fit = fit_static(&tab, SweepAngle::Beta, AngleUnit::Deg, 0.02, None).unwrap();
    let l = fit.coefficients["Cn"].linear_limit_deg.unwrap();
    assert!((12.0..=14.0).contains(&l), "{l}");
    // β sweep: static Cn_beta is the slope itself.
    let s = fit.coefficients["Cn"].slope_per_rad.unwrap();
    assert_eq!(fit.static_cn_beta_per_rad, Some(s));

    // V-tail-thesis-style sweep with balance noise of 0.5 % of the range: still 10°.
    let mut rng = Rng::new(11);
    let tab = table(
        "psi,Cn",
        (-5..=5).map(|k| {
            let a = 5.0 * k as f64;
            vec![a, kinked(a, 10.0, -0.0015, -0.0003) + 1e-4 * rng.normal()]
        }),
    );
    let fit = fit_static(&tab, SweepAngle::Psi, AngleUnit::Deg, 0.02, None).unwrap();
    let c = &fit.coefficients["Cn"];
    assert_eq!(c.linear_limit_deg, Some(10.0));
    assert!((c.slope_per_deg.unwrap() + 0.0015).abs() < 4.0 * c.stderr_slope_per_deg.unwrap());
}

#[test]
fn angles_in_radians_give_the_same_region() {
    let tab = table(
        "psi,Cn",
        (-5..=5).map(|k| {
            let a = 5.0 * k as f64;
            vec![a.to_radians(), kinked(a, 10.0, -0.0015, -0.0003)]
        }),
    );
    let fit = fit_static(&tab, SweepAngle::Psi, AngleUnit::Rad, 0.02, None).unwrap();
    let c = &fit.coefficients["Cn"];
    assert!((c.linear_limit_deg.unwrap() - 10.0).abs() < 1e-9);
    assert!((c.slope_per_deg.unwrap() + 0.0015).abs() < 1e-13);
}

#[test]
fn bad_sweeps_are_refused_plainly() {
    let tab = table("beta,Cn", (-2..=2).map(|k| vec![k as f64, 0.1 * k as f64]));
    let e = fit_static(&tab, SweepAngle::Psi, AngleUnit::Deg, 0.02, None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("psi") && e.contains("missing column"), "{e}");
    let tab = table("beta,cn", (-2..=2).map(|k| vec![k as f64, 0.1 * k as f64]));
    let e = fit_static(&tab, SweepAngle::Beta, AngleUnit::Deg, 0.02, None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("no coefficient column") && e.contains("beta, cn"),
        "{e}"
    );
    let tab = table("beta,Cn", (0..2).map(|k| vec![k as f64, 0.1 * k as f64]));
    let e = fit_static(&tab, SweepAngle::Beta, AngleUnit::Deg, 0.02, None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("at least 3 points"), "{e}");
    let tab = table("beta,Cn", (-2..=2).map(|k| vec![k as f64, 0.1 * k as f64]));
    assert!(fit_static(&tab, SweepAngle::Beta, AngleUnit::Deg, 1.5, None).is_err());
    let tab = table("beta,CY", (-2..=2).map(|k| vec![k as f64, 0.1 * k as f64]));
    let e = fit_static(&tab, SweepAngle::Beta, AngleUnit::Deg, 0.02, Some(0.1))
        .unwrap_err()
        .to_string();
    assert!(e.contains("'Cn' column"), "{e}");
}
