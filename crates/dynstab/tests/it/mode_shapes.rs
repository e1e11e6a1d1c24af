//! The report's mode-shape animations (`report::mode_shapes`), read back from the page: every
//! frame's displacement is A·Re(v e^{λt}) of the eigenvector in the page's report JSON
//! (`script#dynstab-data`), computed here from e^{σt}(a cos ωt − b sin ωt); the phasors are
//! |v| and arg v; the derived heading and offsets are the integrals of their rates (finite
//! differences over the frames); the outline is the lattice's for a geometry (its span) and
//! the generic one for an aircraft file.

use std::path::{Path, PathBuf};

use dynstab::commands::input::AircraftInput;
use dynstab::commands::report::{ReportRequest, html::stability_report_html, run};
use serde_json::Value;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The JSON text of `<script type="application/json" id="ID">` in `html`.
fn json_block(html: &str, id: &str) -> Value {
    let open = format!("<script type=\"application/json\" id=\"{id}\">");
    let start = html.find(&open).expect("the JSON block is on the page") + open.len();
    let end = start
        + html[start..]
            .find("</script>")
            .expect("the block is closed");
    // "<\/" is JSON's escaped "/": serde reads it back.
    serde_json::from_str(&html[start..end]).expect("the block is JSON")
}

fn page(request: &ReportRequest) -> (String, Value, Value) {
    let outcome = run(request, &mut |_| {}).expect("the report runs");
    let html = stability_report_html(&outcome.run).expect("the page is written");
    let report = json_block(&html, "dynstab-data");
    let shapes = json_block(&html, "dynstab-mode-shapes");
    (html, report, shapes)
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().expect("an array").iter().map(f).collect()
}

/// Re(c e^{λt}) by hand: e^{σt}(a cos ωt − b sin ωt).
fn motion(c: [f64; 2], l: [f64; 2], t: f64) -> f64 {
    (l[0] * t).exp() * (c[0] * (l[1] * t).cos() - c[1] * (l[1] * t).sin())
}

fn pair(v: &Value) -> [f64; 2] {
    [f(&v[0]), f(&v[1])]
}

/// Checks every mode's frames, phasors and derived motion against the report JSON.
fn check_modes(report: &Value, shapes: &Value) {
    let modes = report["modes"]["modes"].as_array().expect("modes");
    let animated = shapes["modes"].as_array().expect("mode shapes");
    assert_eq!(animated.len(), modes.len(), "every mode is animated");
    let theta0 = f(&report["modes"]["trim"]["theta_rad"]);
    let alpha0 = f(&report["modes"]["trim"]["alpha_rad"]);
    let v0 = f(&report["modes"]["trim"]["speed_m_s"]);
    assert_eq!(f(&shapes["reference"]["theta0_rad"]), theta0);
    for s in animated {
        let name = s["mode"].as_str().expect("name");
        let mode = modes
            .iter()
            .find(|m| m["name"] == s["mode"])
            .expect("the mode is in the report");
        let idx = s["eigenvalue_index"].as_u64().expect("index") as usize;
        let l = pair(&mode["eigenvalues"][idx]);
        assert_eq!(pair(&s["eigenvalue"]), l, "{name}: λ");
        let states: Vec<&str> = mode["eigenvector_states"]
            .as_array()
            .expect("states")
            .iter()
            .map(|x| x.as_str().expect("state"))
            .collect();
        let v: Vec<[f64; 2]> = mode["eigenvectors"][idx]
            .as_array()
            .expect("eigenvector")
            .iter()
            .map(pair)
            .collect();
        let comp = |n: &str| states.iter().position(|s| *s == n).map(|i| v[i]);
        let a = f(&s["amplitude"]);
        let times = floats(&s["time_s"]);
        assert!(times.len() >= 60 && times.len() <= 121, "{name}: frames");
        // Every frame's displacement, every state.
        for (i, c) in v.iter().enumerate() {
            let d = floats(&s["displacement"][i]);
            for (k, &t) in times.iter().enumerate() {
                let want = a * motion(*c, l, t);
                assert!(
                    (d[k] - want).abs() <= 1e-9 * want.abs().max(1.0),
                    "{name} {} frame {k}: {} against A·Re(v e^(λt)) = {want}",
                    states[i],
                    d[k]
                );
            }
        }
        // Phasors: |v|, arg v.
        for (i, p) in s["phasors"].as_array().expect("phasors").iter().enumerate() {
            let (m, ph) = (v[i][0].hypot(v[i][1]), v[i][1].atan2(v[i][0]).to_degrees());
            assert!((f(&p["magnitude"]) - m).abs() <= 1e-12, "{name}: |v|");
            let dp = (f(&p["phase_deg"]) - ph).rem_euclid(360.0);
            assert!(dp.min(360.0 - dp) <= 1e-9, "{name}: arg v");
        }
        // The derived heading ψ = Re(v_r e^{λt}/(λ cosθ0)), by hand, and its rate.
        let lateral = s["axis"] == "lateral";
        let att: Vec<[f64; 3]> = s["attitude_rad"]
            .as_array()
            .expect("attitude")
            .iter()
            .map(|x| [f(&x[0]), f(&x[1]), f(&x[2])])
            .collect();
        let norm2 = l[0] * l[0] + l[1] * l[1];
        let over_lambda = |c: [f64; 2]| {
            // c/λ = c·conj(λ)/|λ|².
            [
                (c[0] * l[0] + c[1] * l[1]) / norm2,
                (c[1] * l[0] - c[0] * l[1]) / norm2,
            ]
        };
        let dt = times[1] - times[0];
        // d/dt of x against the rate k·Re(c e^{λt}): the central difference errs by
        // h²/6·|x‴(ξ)| with |x‴| ≤ k|c||λ|²e^{σξ}, ξ within a step of t (Taylor);
        // tolerance 1.5 times that bound.
        let check_rate = |what: &str, x: &[f64], k: f64, c: [f64; 2]| {
            for i in 1..times.len() - 1 {
                let fd = (x[i + 1] - x[i - 1]) / (2.0 * dt);
                let want = k * motion(c, l, times[i]);
                let bound = dt * dt / 6.0
                    * k.abs()
                    * c[0].hypot(c[1])
                    * norm2
                    * (l[0] * times[i] + l[0].abs() * dt).exp();
                assert!(
                    (fd - want).abs() <= 1.5 * bound + 1e-12,
                    "{name}: d{what}/dt at frame {i}: {fd} against {want} (bound {bound})"
                );
            }
        };
        // Σ w_j c_j.
        let lin = |terms: &[(f64, [f64; 2])]| {
            terms.iter().fold([0.0, 0.0], |acc, (w, c)| {
                [acc[0] + w * c[0], acc[1] + w * c[1]]
            })
        };
        let pos: Vec<[f64; 3]> = s["position_m"]
            .as_array()
            .expect("offsets")
            .iter()
            .map(|x| [f(&x[0]), f(&x[1]), f(&x[2])])
            .collect();
        let column = |j: usize, rows: &[[f64; 3]]| rows.iter().map(|r| r[j]).collect::<Vec<_>>();
        let mut angles: Vec<f64> = Vec::new();
        if lateral {
            let (b, r, phi) = (
                comp("beta").expect("β"),
                comp("r").expect("r"),
                comp("phi").expect("φ"),
            );
            let psi_c = over_lambda([r[0] / theta0.cos(), r[1] / theta0.cos()]);
            for (k, &t) in times.iter().enumerate() {
                let psi = a * motion(psi_c, l, t);
                assert!(
                    (att[k][2] - psi).abs() <= 1e-9 * psi.abs().max(1.0),
                    "{name}: ψ"
                );
                assert_eq!(att[k][1], 0.0, "{name}: a lateral mode does not pitch");
                angles.extend([
                    (a * motion(b, l, t)).abs(),
                    (a * motion(phi, l, t)).abs(),
                    psi.abs(),
                ]);
            }
            // dψ/dt = r/cosθ0.
            check_rate("psi", &column(2, &att), a / theta0.cos(), r);
            // dy/dt = V0 (β + cos(θ0 − α0) ψ − sinα0 φ).
            let y_rate = lin(&[
                (1.0, b),
                ((theta0 - alpha0).cos(), psi_c),
                (-alpha0.sin(), phi),
            ]);
            check_rate("y", &column(1, &pos), v0 * a, y_rate);
        } else {
            let (u, al, th) = (
                comp("u/V0").expect("û"),
                comp("alpha").expect("α"),
                comp("theta").expect("θ"),
            );
            for (k, &t) in times.iter().enumerate() {
                let theta = a * motion(th, l, t);
                assert!((att[k][1] - theta).abs() <= 1e-9, "{name}: θ");
                assert_eq!([att[k][0], att[k][2]], [0.0, 0.0], "{name}: no roll or yaw");
                angles.extend([(a * motion(al, l, t)).abs(), theta.abs()]);
            }
            // dx/dt = V0 (û cosθ0 + α sinθ0 + sin(α0 − θ0) θ), dz/dt = V0 (−û sinθ0 +
            // α cosθ0 − cos(θ0 − α0) θ): the body-to-earth rows linearised at φ = ψ = 0.
            let x_rate = lin(&[
                (theta0.cos(), u),
                (theta0.sin(), al),
                ((alpha0 - theta0).sin(), th),
            ]);
            check_rate("x", &column(0, &pos), v0 * a, x_rate);
            let z_rate = lin(&[
                (-theta0.sin(), u),
                (theta0.cos(), al),
                (-(theta0 - alpha0).cos(), th),
            ]);
            check_rate("z", &column(2, &pos), v0 * a, z_rate);
        }
        // A makes the largest angle shown peak at 10°.
        let peak = angles.iter().copied().fold(0.0, f64::max);
        assert!(
            (peak - 10f64.to_radians()).abs() <= 1e-12,
            "{name}: largest angle {peak} rad"
        );
    }
}

/// One canvas per mode, one inline script (no source).
fn check_page(html: &str, shapes: &Value) {
    let n = shapes["modes"].as_array().expect("modes").len();
    assert_eq!(html.matches("<div class=\"mode-shape\"").count(), n);
    // (A geometry input's page also holds the 3-D view's canvas, outside the animations.)
    assert_eq!(
        html.matches("<div class=\"mode-animation\"><canvas ")
            .count(),
        n
    );
    // The animations' script once, inline (no source attribute on any script).
    assert_eq!(
        html.matches(dynstab::report::mode_shapes::SCRIPT).count(),
        1
    );
    assert!(!html.contains("<script src"));
    assert_eq!(html.matches("data-figure=\"phasors-").count(), n);
}

fn segment_y_extent(shapes: &Value) -> (f64, f64, usize) {
    let segs = shapes["outline"]["segments"].as_array().expect("segments");
    let ys = segs.iter().flat_map(|s| [f(&s[1]), f(&s[4])]);
    let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
        (lo.min(y), hi.max(y))
    });
    (lo, hi, segs.len())
}

#[test]
fn navion_mode_shapes_are_the_eigenvectors_on_a_generic_outline() {
    let request = ReportRequest {
        aircraft: AircraftInput::named("navion"),
        ..ReportRequest::default()
    };
    let (html, report, shapes) = page(&request);
    check_modes(&report, &shapes);
    check_page(&html, &shapes);
    assert_eq!(shapes["outline"]["source"], "generic");
    let b = f(&report["aircraft"]["span_m"]);
    let (lo, hi, n) = segment_y_extent(&shapes);
    // The generic wing's tips are at ±b/2.
    assert!((lo + b / 2.0).abs() < 1e-12 * b && (hi - b / 2.0).abs() < 1e-12 * b);
    assert!(n <= 500, "{n} segments");
}

#[test]
fn geometry_mode_shapes_move_the_lattice_outline() {
    let avl = root().join("examples/uav.avl");
    let mass = root().join("examples/uav.mass");
    let request = ReportRequest {
        aircraft: AircraftInput {
            aircraft: avl.display().to_string(),
            mass: Some(mass.clone()),
            speed: Some(20.0),
            ..AircraftInput::default()
        },
        ..ReportRequest::default()
    };
    let (html, report, shapes) = page(&request);
    check_modes(&report, &shapes);
    check_page(&html, &shapes);
    assert_eq!(shapes["outline"]["source"], "lattice");
    // The lattice's y extent (every panel corner), in metres from the CG.
    let geometry = dynstab::io::load_geometry(&avl.display().to_string()).expect("geometry");
    let lattice = dynstab::geometry::Lattice::build(&geometry).expect("lattice");
    let m = dynstab::io::avl::read_mass(&mass).expect("mass file");
    let corners = lattice.panels.iter().flat_map(|p| p.corners.iter());
    let (lo, hi) = corners.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| {
        (lo.min(c.y), hi.max(c.y))
    });
    let (lo, hi) = (lo * m.length_unit - m.cg[1], hi * m.length_unit - m.cg[1]);
    let (olo, ohi, n) = segment_y_extent(&shapes);
    assert!(
        (olo - lo).abs() < 1e-12 && (ohi - hi).abs() < 1e-12,
        "outline y {olo}..{ohi} m, lattice {lo}..{hi} m"
    );
    // The uav's span is 2 m (its file): the outline spans it.
    assert!((ohi - olo - 2.0).abs() < 0.05, "span {}", ohi - olo);
    assert!(n <= 500, "{n} segments");
}
