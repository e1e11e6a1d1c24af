//! The spanwise loading figure (`derivatives --plot`): its curves are the analysis's strip
//! loads, and on an untwisted elliptic planform — whose loading is elliptic in lifting-line
//! theory (Prandtl) — the strips lie on the figure's elliptic comparison.

use dynstab::aero::vlm::{Condition, Options, analyse};
use dynstab::geometry::examples::elliptic_wing;
use dynstab::io::load_geometry;
use dynstab::report::span_loading::{self, SpanAxis};

fn condition(alpha_deg: f64) -> Condition {
    Condition {
        alpha: alpha_deg.to_radians(),
        beta: 0.0,
        mach: 0.0,
    }
}

#[test]
fn an_elliptic_planform_carries_the_elliptic_loading_of_its_lift() {
    // AR 8, 24 sections per half (cosine in the span angle), 6 chordwise panels.
    let g = elliptic_wing(8.0, 24, 6);
    let a = analyse(&g, &condition(5.0), &Options::default()).unwrap();
    let surfaces = span_loading::surfaces(&a.span_loading);
    assert_eq!(surfaces.len(), 1, "the wing and its image are one surface");
    let w = &surfaces[0];
    assert!(w.both_sides);
    assert_eq!(w.axis, SpanAxis::Y);
    // The extent is the span (1) to the strip widths' rounding: the outer strips reach the tips.
    assert!(
        (w.extent.0 + 0.5).abs() < 1e-9 && (w.extent.1 - 0.5).abs() < 1e-9,
        "{:?}",
        w.extent
    );
    let peak = w.elliptic(0.0);
    let mut worst: f64 = 0.0;
    for (s, v) in w.s.iter().zip(&w.c_cl_over_cref) {
        // The outermost strips (|η| > 0.95) resolve the tip's square-root fall-off poorly.
        if (2.0 * s).abs() < 0.95 {
            worst = worst.max((v - w.elliptic(*s)).abs() / peak);
        }
    }
    // Measured 0.97 % of the peak (the lifting surface's departure from lifting-line theory at AR 8
    // and the strips' midpoint sampling).
    assert!(
        worst < 0.02,
        "largest departure from elliptic {worst} of the peak"
    );
}

#[test]
fn the_figure_draws_the_strip_loads_of_every_surface() {
    let g = load_geometry("transport").unwrap();
    let a = analyse(&g, &condition(3.0), &Options::default()).unwrap();
    let figure = span_loading::figure(&g.name, &a.span_loading);
    let surfaces = span_loading::surfaces(&a.span_loading);
    assert_eq!(figure.panels.len(), 2 * surfaces.len());
    let mut drawn = 0;
    for (k, s) in surfaces.iter().enumerate() {
        let loading = &figure.panels[2 * k].series[0];
        let cl = &figure.panels[2 * k + 1].series[0];
        assert_eq!(loading.x, s.s);
        for (x, y) in loading.x.iter().zip(&loading.y) {
            // Every point is one strip of that surface (or its image), with its value.
            let strip = a
                .span_loading
                .iter()
                .find(|l| {
                    l.surface.trim_end_matches(" (mirror)") == s.name
                        && match s.axis {
                            SpanAxis::Y => l.y == *x,
                            SpanAxis::Z => l.z == *x,
                        }
                })
                .unwrap();
            assert_eq!(strip.c_cl_over_cref, *y);
            drawn += 1;
        }
        assert_eq!(cl.y, s.cl);
        // The elliptic comparison integrates to the strips' ∫ c·cn/c_ref ds (the trapezoid
        // rule on 81 points loses the tips' square-root ends: 1 % is its error).
        let e = &figure.panels[2 * k].series[1];
        let trapezoid: f64 =
            e.x.windows(2)
                .zip(e.y.windows(2))
                .map(|(x, y)| 0.5 * (y[0] + y[1]) * (x[1] - x[0]))
                .sum();
        let integral = s.integral();
        assert!(
            (trapezoid - integral).abs() <= 0.01 * integral.abs() + 1e-12,
            "{}: {trapezoid} vs {integral}",
            s.name
        );
    }
    assert_eq!(drawn, a.span_loading.len(), "every strip is drawn once");
}
