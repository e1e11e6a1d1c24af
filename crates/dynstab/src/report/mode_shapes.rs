//! Animated mode shapes and phasor plots for the report (docs/report.md, "Mode shapes").
//!
//! For each mode the animation data hold the mode's eigenvalue λ and eigenvector v (the
//! modes document's, normalised so its largest component is 1), a display amplitude A and,
//! at each frame time t_k, the state displacement x_k = A·Re(v e^{λ t_k}) of every
//! eigenvector state with the attitude and position offsets the drawing uses, derived
//! analytically from the same exponential (a mode is an exponential, so every integral of it
//! is too: ∫Re(c e^{λt}) dt = Re(c e^{λt}/λ), the particular solution that is itself the
//! mode's component of the augmented state, with no integration constant):
//!
//! - longitudinal (û = Δu/V0, α = Δw/V0, q, θ, body axes about a level trim at α0, θ0):
//!   attitude Δθ; earth-axis offsets from the point flying the trimmed path at V0,
//!   Δẋ_E/V0 = û cosθ0 + α sinθ0 + sin(α0 − θ0) θ and Δż_E/V0 = −û sinθ0 + α cosθ0 −
//!   cos(θ0 − α0) θ (the rows of the body-to-earth matrix linearised at φ = ψ = 0);
//! - lateral (β = Δv/V0, p, r, φ): attitude φ and ψ from ψ̇ = r/cosθ0, i.e. ψ = Re(v_r e^{λt} /
//!   (λ cosθ0)); sideways offset Δẏ_E/V0 = β + cos(θ0 − α0) ψ − sinα0 φ.
//!
//! The outline the animation moves is the lattice's (per surface its perimeter and the chord
//! lines at its kinks, the bodies' lines) or a generic one scaled by the span and chord
//! ([`Outline::generic`]). Everything is serialised for the page's script; nothing here
//! needs the `plot` feature.

use nalgebra::Complex;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::geometry::lattice::{Lattice, Vec3};
use crate::linear::{Mode, ModeName};
use crate::report::figure::{Annotation, Figure, Panel, Series, SeriesStyle};

/// The page's script that plays the animations (one inline `<script>`, no source, no
/// network): it reads `script#dynstab-mode-shapes` and drives every `div.mode-shape`.
pub const SCRIPT: &str = include_str!("mode_shapes.js");

/// Frames of every animation (including both ends of its time window).
pub const FRAMES: usize = 97;

/// The display amplitude makes the largest angle the picture shows reach this, deg.
pub const PEAK_ANGLE_DEG: f64 = 10.0;

/// An oscillatory mode is shown over this many damped periods 2π/|ωd|.
pub const PERIODS_SHOWN: f64 = 2.0;

/// A real root is shown over this many time constants 1/|λ|.
pub const TIME_CONSTANTS_SHOWN: f64 = 3.0;

/// Longest window of a real root (and the window of a root at λ = 0), s.
pub const MAX_REAL_WINDOW_S: f64 = 60.0;

/// Longest window of an oscillatory mode, s.
pub const MAX_OSCILLATORY_WINDOW_S: f64 = 300.0;

/// The playback speeds the page offers (simulated seconds per real second).
pub const TIME_SCALES: [f64; 7] = [0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 10.0];

/// The default playback speed is the one of [`TIME_SCALES`] that plays the window closest
/// (in ratio) to this long, s.
pub const TARGET_LOOP_S: f64 = 6.0;

/// Below this |λ| (1/s) a root is treated as neutral: no position or heading offsets (their
/// integrals grow without bound).
const NEUTRAL_ROOT: f64 = 1e-9;

/// The trimmed flight the modes are perturbations of.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ShapeReference {
    /// True airspeed V0, m/s.
    pub speed_m_s: f64,
    /// Trim angle of attack α0 (body x to the flight path), rad.
    pub alpha0_rad: f64,
    /// Trim pitch angle θ0, rad (the drawing pitches the outline by θ0 + Δθ).
    pub theta0_rad: f64,
}

/// Which equations a mode belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModeAxis {
    /// û, α, q, θ.
    Longitudinal,
    /// β, p, r, φ.
    Lateral,
}

/// The camera of a mode's oblique view.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct View {
    /// Direction from the aircraft to the camera, from the flight direction toward the right
    /// wing, deg.
    pub azimuth_deg: f64,
    /// Camera height above the horizon, deg.
    pub elevation_deg: f64,
}

/// One eigenvector component as a phasor.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Phasor {
    /// State name (the modes document's).
    pub state: String,
    /// Its unit.
    pub unit: &'static str,
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
    /// |v|.
    pub magnitude: f64,
    /// arg v, deg, in (−180, 180].
    pub phase_deg: f64,
}

/// The animation data of one mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeShape {
    /// Mode name (snake case, as in the modes document).
    pub mode: &'static str,
    /// Longitudinal or lateral.
    pub axis: ModeAxis,
    /// Index in the mode's `eigenvalues` of the root shown: of a complex pair the one with
    /// ω > 0 (its conjugate gives the same real motion), of two real roots the one with the
    /// larger real part (the one that lasts, or grows fastest).
    pub eigenvalue_index: usize,
    /// λ as [re, im], 1/s.
    pub eigenvalue: [f64; 2],
    /// Eigenvector state names.
    pub states: Vec<String>,
    /// Their units.
    pub units: Vec<&'static str>,
    /// v as [re, im] per state (largest component 1).
    pub eigenvector: Vec<[f64; 2]>,
    /// Display amplitude A: the displacement is A·Re(v e^{λt}).
    pub amplitude: f64,
    /// How A was chosen.
    pub amplitude_basis: String,
    /// How the time window was chosen.
    pub window_basis: String,
    /// Frame times t_k, s, from 0.
    pub time_s: Vec<f64>,
    /// `displacement[i][k]` = A·Re(v_i e^{λ t_k}), state i in its unit.
    pub displacement: Vec<Vec<f64>>,
    /// Attitude perturbation (Δφ, Δθ, Δψ) per frame, rad.
    pub attitude_rad: Vec<[f64; 3]>,
    /// Earth-axis offsets (Δx north, Δy east, Δz down) per frame from the point flying the
    /// trimmed path, m (`None` for a neutral root, whose offsets have no bounded mode shape).
    pub position_m: Option<Vec<[f64; 3]>>,
    /// The eigenvector's components as phasors.
    pub phasors: Vec<Phasor>,
    /// The camera.
    pub view: View,
    /// The default playback speed ([`TIME_SCALES`]).
    pub default_time_scale: f64,
}

/// Where an outline comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OutlineSource {
    /// The vortex lattice of the geometry.
    Lattice,
    /// [`Outline::generic`].
    Generic,
}

/// The line drawing the animations move: segments [x1, y1, z1, x2, y2, z2] in body axes
/// (x forward, y right, z down), m, from the CG.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outline {
    /// Lattice or generic.
    pub source: OutlineSource,
    /// What it is, for the caption.
    pub description: String,
    /// The segments.
    pub segments: Vec<[f64; 6]>,
}

/// Everything the page's mode-shape script reads (`script#dynstab-mode-shapes`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeShapes {
    /// The trimmed flight.
    pub reference: ShapeReference,
    /// The drawing.
    pub outline: Outline,
    /// The playback speeds offered.
    pub time_scales: Vec<f64>,
    /// One per mode with an eigenvector, in the modes document's order.
    pub modes: Vec<ModeShape>,
    /// Modes left out and why.
    pub notes: Vec<String>,
}

impl ModeShapes {
    /// The animation data of `modes` about `reference`, drawing `outline`.
    pub fn new(modes: &[Mode], reference: ShapeReference, outline: Outline) -> Result<ModeShapes> {
        let r = &reference;
        let finite =
            r.speed_m_s.is_finite() && r.alpha0_rad.is_finite() && r.theta0_rad.is_finite();
        if !(finite && r.speed_m_s > 0.0 && r.theta0_rad.cos() > 1e-6) {
            return Err(Error::InvalidInput(format!(
                "mode shapes need a finite trim with V0 > 0 and |θ0| < 90°, got {reference:?}"
            )));
        }
        let mut shapes = Vec::new();
        let mut notes = Vec::new();
        for mode in modes {
            match mode_shape(mode, &reference) {
                Some(s) => shapes.push(s),
                None => notes.push(format!(
                    "{}: no eigenvector to animate (or a non-finite one)",
                    mode.name.as_str()
                )),
            }
        }
        Ok(ModeShapes {
            reference,
            outline,
            time_scales: TIME_SCALES.to_vec(),
            modes: shapes,
            notes,
        })
    }
}

/// The unit of an eigenvector state.
pub fn state_unit(state: &str) -> &'static str {
    match state {
        "alpha" | "theta" | "beta" | "phi" | "psi" => "rad",
        "q" | "p" | "r" => "rad/s",
        _ => "–",
    }
}

/// The root a mode's animation shows (see [`ModeShape::eigenvalue_index`]).
fn shown_root(mode: &Mode) -> Option<usize> {
    let roots = &mode.eigenvalues;
    if let Some(i) = roots.iter().position(|e| e[1] > 0.0) {
        return Some(i);
    }
    (0..roots.len()).max_by(|&a, &b| roots[a][0].total_cmp(&roots[b][0]))
}

/// The frame times of a root and how they were chosen.
fn time_window(lambda: Complex<f64>) -> (Vec<f64>, String) {
    let (end, basis) = if lambda.im != 0.0 {
        let period = 2.0 * std::f64::consts::PI / lambda.im.abs();
        let end = (PERIODS_SHOWN * period).min(MAX_OSCILLATORY_WINDOW_S);
        (
            end,
            format!(
                "{PERIODS_SHOWN} damped periods (2π/ωd = {period:.4} s){}",
                if end < PERIODS_SHOWN * period {
                    format!(", capped at {MAX_OSCILLATORY_WINDOW_S} s")
                } else {
                    String::new()
                }
            ),
        )
    } else if lambda.re.abs() > NEUTRAL_ROOT {
        let tau = 1.0 / lambda.re.abs();
        let end = (TIME_CONSTANTS_SHOWN * tau).min(MAX_REAL_WINDOW_S);
        (
            end,
            format!(
                "{TIME_CONSTANTS_SHOWN} time constants (1/|λ| = {tau:.4} s){}",
                if end < TIME_CONSTANTS_SHOWN * tau {
                    format!(", capped at {MAX_REAL_WINDOW_S} s")
                } else {
                    String::new()
                }
            ),
        )
    } else {
        (
            MAX_REAL_WINDOW_S,
            format!("a neutral root: {MAX_REAL_WINDOW_S} s"),
        )
    };
    let n = (FRAMES - 1) as f64;
    let times = (0..FRAMES).map(|k| end * k as f64 / n).collect();
    (times, basis)
}

/// Re(c e^{λt}).
fn real_motion(c: Complex<f64>, lambda: Complex<f64>, t: f64) -> f64 {
    (c * (lambda * t).exp()).re
}

fn component(v: &[Complex<f64>], states: &[String], name: &str) -> Complex<f64> {
    states
        .iter()
        .position(|s| s == name)
        .and_then(|i| v.get(i).copied())
        .unwrap_or_default()
}

/// The phasors, per unit A, of the quantities the drawing derives (ψ, Δx, Δy, Δz, the
/// position ones divided by V0 and multiplied by λ, i.e. the rates before integration):
/// see the module documentation.
struct Derived {
    psi: Complex<f64>,
    x_rate: Complex<f64>,
    y_rate: Complex<f64>,
    z_rate: Complex<f64>,
}

fn derived(
    axis: ModeAxis,
    v: &[Complex<f64>],
    states: &[String],
    lambda: Complex<f64>,
    r: &ShapeReference,
) -> Derived {
    let (a0, t0) = (r.alpha0_rad, r.theta0_rad);
    let zero = Complex::default();
    match axis {
        ModeAxis::Longitudinal => {
            let (u, a, th) = (
                component(v, states, "u/V0"),
                component(v, states, "alpha"),
                component(v, states, "theta"),
            );
            Derived {
                psi: zero,
                x_rate: u * t0.cos() + a * t0.sin() + th * (a0 - t0).sin(),
                y_rate: zero,
                z_rate: -u * t0.sin() + a * t0.cos() - th * (t0 - a0).cos(),
            }
        }
        ModeAxis::Lateral => {
            let (b, rr, phi) = (
                component(v, states, "beta"),
                component(v, states, "r"),
                component(v, states, "phi"),
            );
            let psi = if lambda.norm() > NEUTRAL_ROOT {
                rr / (lambda * t0.cos())
            } else {
                zero
            };
            Derived {
                psi,
                x_rate: zero,
                y_rate: b + psi * (t0 - a0).cos() - phi * a0.sin(),
                z_rate: zero,
            }
        }
    }
}

fn mode_shape(mode: &Mode, reference: &ShapeReference) -> Option<ModeShape> {
    let index = shown_root(mode)?;
    let e = mode.eigenvalues.get(index)?;
    let lambda = Complex::new(e[0], e[1]);
    let raw = mode.eigenvectors.get(index)?;
    if raw.is_empty()
        || !(lambda.re.is_finite() && lambda.im.is_finite())
        || raw.iter().flatten().any(|c| !c.is_finite())
    {
        return None;
    }
    let v: Vec<Complex<f64>> = raw.iter().map(|c| Complex::new(c[0], c[1])).collect();
    let states = mode.eigenvector_states.clone();
    let axis = match mode.name {
        ModeName::ShortPeriod | ModeName::Phugoid => ModeAxis::Longitudinal,
        _ => ModeAxis::Lateral,
    };
    let (times, window_basis) = time_window(lambda);
    let d = derived(axis, &v, &states, lambda, reference);
    let (amplitude, amplitude_basis) = amplitude(axis, &v, &states, &d, lambda, &times);
    let displacement = v
        .iter()
        .map(|c| {
            times
                .iter()
                .map(|&t| amplitude * real_motion(*c, lambda, t))
                .collect()
        })
        .collect();
    let at = |c: Complex<f64>, t: f64| amplitude * real_motion(c, lambda, t);
    let (phi, theta) = (
        component(&v, &states, "phi"),
        component(&v, &states, "theta"),
    );
    let attitude_rad = times
        .iter()
        .map(|&t| [at(phi, t), at(theta, t), at(d.psi, t)])
        .collect();
    let position_m = (lambda.norm() > NEUTRAL_ROOT).then(|| {
        // Δx = V0·Re(c e^{λt}/λ) for a rate V0·Re(c e^{λt}).
        let k = reference.speed_m_s;
        times
            .iter()
            .map(|&t| {
                [
                    k * at(d.x_rate / lambda, t),
                    k * at(d.y_rate / lambda, t),
                    k * at(d.z_rate / lambda, t),
                ]
            })
            .collect()
    });
    let units: Vec<&'static str> = states.iter().map(|s| state_unit(s)).collect();
    let phasors = states
        .iter()
        .zip(&v)
        .map(|(s, c)| Phasor {
            state: s.clone(),
            unit: state_unit(s),
            re: c.re,
            im: c.im,
            magnitude: c.norm(),
            phase_deg: phase_deg(*c),
        })
        .collect();
    let window = times.last().copied().unwrap_or(0.0);
    Some(ModeShape {
        mode: mode.name.as_str(),
        axis,
        eigenvalue_index: index,
        eigenvalue: [lambda.re, lambda.im],
        states,
        units,
        eigenvector: raw.clone(),
        amplitude,
        amplitude_basis,
        window_basis,
        time_s: times,
        displacement,
        attitude_rad,
        position_m,
        phasors,
        view: match axis {
            ModeAxis::Longitudinal => View {
                azimuth_deg: 70.0,
                elevation_deg: 15.0,
            },
            ModeAxis::Lateral => View {
                azimuth_deg: 150.0,
                elevation_deg: 30.0,
            },
        },
        default_time_scale: default_time_scale(window),
    })
}

/// arg c in degrees, in (−180, 180] (atan2 gives [−π, π]; −180 is folded to 180).
fn phase_deg(c: Complex<f64>) -> f64 {
    let p = c.im.atan2(c.re).to_degrees();
    if p <= -180.0 { p + 360.0 } else { p }
}

/// A such that the largest angle the picture shows — α and θ (longitudinal), β, φ and ψ
/// (lateral) — reaches [`PEAK_ANGLE_DEG`] at some frame; 10° per unit of the largest
/// (normalised) component when the mode moves no angle.
fn amplitude(
    axis: ModeAxis,
    v: &[Complex<f64>],
    states: &[String],
    d: &Derived,
    lambda: Complex<f64>,
    times: &[f64],
) -> (f64, String) {
    let angles: Vec<(&str, Complex<f64>)> = match axis {
        ModeAxis::Longitudinal => vec![
            ("alpha", component(v, states, "alpha")),
            ("theta", component(v, states, "theta")),
        ],
        ModeAxis::Lateral => vec![
            ("beta", component(v, states, "beta")),
            ("phi", component(v, states, "phi")),
            ("psi", d.psi),
        ],
    };
    let peak = PEAK_ANGLE_DEG.to_radians();
    let (name, largest) = angles
        .iter()
        .map(|(n, c)| {
            let m = times
                .iter()
                .map(|&t| real_motion(*c, lambda, t).abs())
                .fold(0.0, f64::max);
            (*n, m)
        })
        .fold(("", 0.0), |best, x| if x.1 > best.1 { x } else { best });
    if largest > 0.0 && largest.is_finite() {
        (
            peak / largest,
            format!("the largest angle shown ({name}) peaks at {PEAK_ANGLE_DEG}° over the frames"),
        )
    } else {
        (
            peak,
            format!(
                "the mode moves no angle: {PEAK_ANGLE_DEG}° (in rad) per unit of the largest component"
            ),
        )
    }
}

/// The playback speed of [`TIME_SCALES`] closest in ratio to playing `window` in
/// [`TARGET_LOOP_S`].
fn default_time_scale(window: f64) -> f64 {
    if !(window > 0.0 && window.is_finite()) {
        return 1.0;
    }
    let wanted = window / TARGET_LOOP_S;
    TIME_SCALES
        .iter()
        .copied()
        .min_by(|a, b| (a / wanted).ln().abs().total_cmp(&(b / wanted).ln().abs()))
        .unwrap_or(1.0)
}

/// Angle (rad) under which two consecutive outline directions count as one straight line.
const STRAIGHT: f64 = 0.5 * std::f64::consts::PI / 180.0;

/// The corners of `points` (consecutive points in order): the first, the last and every point
/// where the line turns by more than [`STRAIGHT`] (points on a straight run add nothing to a
/// drawing, and dropping them can move no extreme of it).
fn corners(points: &[Vec3]) -> Vec<Vec3> {
    let mut out: Vec<Vec3> = Vec::new();
    for (i, p) in points.iter().enumerate() {
        if let (Some(prev), Some(next)) = (out.last(), points.get(i + 1)) {
            let (a, b) = (p - prev, next - p);
            if a.norm() == 0.0 {
                continue;
            }
            if b.norm() > 0.0 && a.angle(&b) < STRAIGHT {
                continue;
            }
        }
        out.push(*p);
    }
    out
}

fn push_polyline(segments: &mut Vec<[f64; 6]>, points: &[Vec3], to_m: &dyn Fn(&Vec3) -> Vec3) {
    for w in points.windows(2) {
        let (a, b) = (to_m(&w[0]), to_m(&w[1]));
        segments.push([a.x, a.y, a.z, b.x, b.y, b.z]);
    }
}

impl Outline {
    /// The outline of `lattice` (file units, `unit` metres each; body axes) about the CG at
    /// `cg_m` (body axes, m): per surface the leading- and trailing-edge lines through its
    /// strips' edges and the chord lines at its ends and kinks, each line cut to its corners;
    /// per slender body its axis and its top, bottom and side lines (axis ± radius).
    pub fn from_lattice(lattice: &Lattice, unit: f64, cg_m: [f64; 3]) -> Outline {
        let cg = Vec3::new(cg_m[0], cg_m[1], cg_m[2]);
        let to_m = |p: &Vec3| p * unit - cg;
        let mut segments = Vec::new();
        for s in &lattice.surfaces {
            let strips = lattice
                .strips
                .get(s.first_strip..s.first_strip + s.n_strips)
                .unwrap_or(&[]);
            let mut le = Vec::new();
            let mut te = Vec::new();
            for st in strips {
                let panels = lattice
                    .panels
                    .get(st.first_panel..st.first_panel + st.n_panels)
                    .unwrap_or(&[]);
                let (Some(first), Some(last)) = (panels.first(), panels.last()) else {
                    continue;
                };
                if le.is_empty() {
                    le.push(first.corners[0]);
                    te.push(last.corners[3]);
                }
                le.push(first.corners[1]);
                te.push(last.corners[2]);
            }
            let le_c = corners(&le);
            let te_c = corners(&te);
            push_polyline(&mut segments, &le_c, &to_m);
            push_polyline(&mut segments, &te_c, &to_m);
            // Chord lines where either edge turns, and at both ends.
            for (l, t) in le.iter().zip(&te) {
                if le_c.contains(l) || te_c.contains(t) {
                    push_polyline(&mut segments, &[*l, *t], &to_m);
                }
            }
        }
        for b in &lattice.bodies {
            // Body nodes are in the lattice's (file) units like the panels.
            let axis: Vec<Vec3> = b
                .nodes
                .iter()
                .map(|n| Vec3::new(n[0], n[1], n[2]))
                .collect();
            let thin = decimate(&axis, 16);
            push_polyline(&mut segments, &corners(&axis), &to_m);
            for offset in [
                Vec3::new(0.0, 0.0, -1.0),
                Vec3::new(0.0, 0.0, 1.0),
                Vec3::new(0.0, 1.0, 0.0),
                Vec3::new(0.0, -1.0, 0.0),
            ] {
                let line: Vec<Vec3> = thin
                    .iter()
                    .map(|&i| axis[i] + offset * b.radii.get(i).copied().unwrap_or(0.0))
                    .collect();
                push_polyline(&mut segments, &line, &to_m);
            }
        }
        Outline {
            source: OutlineSource::Lattice,
            description: format!(
                "the vortex lattice's outline: {} surfaces, {} bodies, {} segments",
                lattice.surfaces.len(),
                lattice.bodies.len(),
                segments.len()
            ),
            segments,
        }
    }

    /// A generic outline of an aircraft of span `span_m` and mean chord `chord_m` with its CG
    /// `xcg` chords aft of the wing's leading edge (not the aircraft's geometry, which an
    /// aircraft file does not hold): a tapered wing (root 1.2c, tip 0.8c, 3° dihedral), a
    /// fuselage of length max(0.75b, 4c) with its nose 0.3 of it ahead of the wing, a
    /// tailplane of span 0.35b and a fin of height 0.15b at its tail.
    pub fn generic(span_m: f64, chord_m: f64, xcg: f64) -> Outline {
        let (b, c) = (span_m.abs().max(1e-3), chord_m.abs().max(1e-3));
        let xcg = if xcg.is_finite() { xcg } else { 0.25 };
        let le = xcg * c; // wing root leading edge, ahead of the CG
        let length = (0.75 * b).max(4.0 * c);
        let nose = le + 0.3 * length;
        let tail = nose - length;
        let radius = 0.055 * length;
        let dihedral = 3f64.to_radians().tan();
        let p = |x: f64, y: f64, z: f64| Vec3::new(x, y, z);
        let mut segments = Vec::new();
        let id = |q: &Vec3| *q;
        for side in [1.0, -1.0] {
            let h = side * b / 2.0;
            let tip_z = -dihedral * b / 2.0;
            let wing = [
                p(le, 0.0, 0.0),
                p(le - 0.1 * c, h, tip_z),
                p(le - 0.9 * c, h, tip_z),
                p(le - 1.2 * c, 0.0, 0.0),
            ];
            push_polyline(&mut segments, &wing, &id);
            let ht = side * 0.175 * b;
            let t_le = tail + 0.65 * c;
            let tailplane = [
                p(t_le, 0.0, 0.0),
                p(t_le - 0.15 * c, ht, 0.0),
                p(t_le - 0.55 * c, ht, 0.0),
                p(tail, 0.0, 0.0),
            ];
            push_polyline(&mut segments, &tailplane, &id);
        }
        let fin_h = 0.15 * b;
        let fin = [
            p(tail + 0.8 * c, 0.0, -radius * 0.3),
            p(tail + 0.25 * c, 0.0, -fin_h),
            p(tail - 0.15 * c, 0.0, -fin_h),
            p(tail, 0.0, -radius * 0.3),
        ];
        push_polyline(&mut segments, &fin, &id);
        // Fuselage: a spindle, its top, bottom and side lines and three frames.
        let stations = 10;
        let shape = |s: f64| radius * (std::f64::consts::PI * s).sin().powf(0.6).max(0.05);
        let xs: Vec<(f64, f64)> = (0..=stations)
            .map(|k| {
                let s = k as f64 / stations as f64;
                (nose - s * length, shape(s.clamp(0.02, 0.98)))
            })
            .collect();
        for (dy, dz) in [(0.0, -1.0), (0.0, 1.0), (1.0, 0.0), (-1.0, 0.0)] {
            let line: Vec<Vec3> = xs.iter().map(|&(x, r)| p(x, dy * r, dz * r)).collect();
            push_polyline(&mut segments, &line, &id);
        }
        for k in [2, 4, 7] {
            let (x, r) = xs[k];
            let ring: Vec<Vec3> = (0..=8)
                .map(|j| {
                    let a = j as f64 * std::f64::consts::PI / 4.0;
                    p(x, r * a.cos(), r * a.sin())
                })
                .collect();
            push_polyline(&mut segments, &ring, &id);
        }
        Outline {
            source: OutlineSource::Generic,
            description: format!(
                "a generic outline (the aircraft file holds no geometry) scaled by the span b = {b:.4} m and the chord c = {c:.4} m, the wing's leading edge {xcg:.3} c ahead of the CG"
            ),
            segments,
        }
    }
}

/// Indices of about `n` points of `points`, always the first and the last.
fn decimate(points: &[Vec3], n: usize) -> Vec<usize> {
    let len = points.len();
    if len <= n.max(2) {
        return (0..len).collect();
    }
    let step = (len - 1) as f64 / (n - 1) as f64;
    let mut out: Vec<usize> = (0..n).map(|k| (k as f64 * step).round() as usize).collect();
    out.dedup();
    out
}

/// The phasor plot of one mode: each eigenvector component an arrow from the origin in the
/// complex plane (the largest one is 1 at 0°), labelled with its magnitude and phase; the unit
/// circle as a guide.
pub fn phasor_figure(aircraft: &str, shape: &ModeShape) -> Figure {
    let mut panel = Panel::new(
        format!("{} eigenvector", shape.mode.replace('_', " ")),
        "Re (scaled state units)",
        "Im",
    );
    let circle_n = 73;
    let (cx, cy): (Vec<f64>, Vec<f64>) = (0..circle_n)
        .map(|k| {
            let a = 2.0 * std::f64::consts::PI * k as f64 / (circle_n - 1) as f64;
            (a.cos(), a.sin())
        })
        .unzip();
    panel
        .series
        .push(Series::line("", cx, cy).with_style(SeriesStyle::Guide));
    for ph in &shape.phasors {
        if ph.magnitude < 1e-6 {
            continue;
        }
        let (x, y) = (ph.re, ph.im);
        let head = (0.12f64).min(0.4 * ph.magnitude);
        let back = (-y).atan2(-x);
        let wing = |da: f64| (x + head * (back + da).cos(), y + head * (back + da).sin());
        let (w1, w2) = (wing(0.45), wing(-0.45));
        panel.series.push(Series::line(
            format!(
                "{} ({}): {:.3} ∠ {:.1}°",
                ph.state, ph.unit, ph.magnitude, ph.phase_deg
            ),
            vec![0.0, x, w1.0, x, w2.0],
            vec![0.0, y, w1.1, y, w2.1],
        ));
        panel.annotations.push(Annotation::new(
            x + 0.03 * x.signum(),
            y + 0.03,
            ph.state.clone(),
        ));
    }
    panel.x_range = Some((-1.25, 1.25));
    panel.y_range = Some((-1.25, 1.25));
    let mut fig = Figure::new(
        format!("{aircraft}: {} phasors", shape.mode.replace('_', " ")),
        vec![panel],
        1,
    );
    fig.panel_size = (420, 420);
    fig
}
