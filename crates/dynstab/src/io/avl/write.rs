//! Writing AVL geometry (`.avl`) and mass (`.mass`) files from dynstab's geometry.
//!
//! Axes: dynstab's body axes (x forward, y right, z down) map to AVL's (X aft, Y right, Z up)
//! by (X, Y, Z) = (−x, y, −z), the inverse of the reader's mapping (a 180° rotation about y, so
//! incidence and hinge rotation senses are unchanged). Angles are written in degrees (AVL's
//! Ainc), lengths in the geometry's own unit (metres for TOML geometry and built-ins).
//!
//! Every value the lattice depends on is written explicitly: each surface's `Nchord Cspace`, its
//! `Nspan Sspace` when the surface has an overall count, otherwise each section's `Nspan Sspace`
//! — so the panelling of the file is fully given, whatever defaults a reader applies. A surface
//! read with a `SCALE` is written with it: AVL's lattice rules use the sections before SCALE
//! (strip arc lengths, default hinge lines), so the file gives those sections, the SCALE and the
//! `TRANSLATE` that places them, as it was read. Camber:
//! `NACA mmpp` for a NACA 4-digit mean line with whole-number digits, otherwise an `AIRFOIL`
//! block of the mean line itself (zero thickness, Selig order), which AVL and dynstab both
//! reduce to the same mean line. Format: Drela & Youngren, AVL user guide (`avl_doc.txt`).

use std::fmt::Write as _;

use crate::aircraft::MassProperties;
use crate::geometry::{Camber, Geometry, Section, Surface};
use crate::{Error, Result};

/// Full-precision number (reads back to the same f64).
fn num(x: f64) -> String {
    format!("{x:?}")
}

/// dynstab body axes → AVL axes.
fn to_avl(p: [f64; 3]) -> [f64; 3] {
    [-p[0], p[1], -p[2]]
}

fn triple(p: [f64; 3]) -> String {
    format!("{} {} {}", num(p[0]), num(p[1]), num(p[2]))
}

/// The NACA digits of a 4-digit mean line whose m·100 and p·10 are whole digits.
fn naca_digits(m: f64, p: f64) -> Option<String> {
    let (mm, pp) = (m * 100.0, p * 10.0);
    let whole = |v: f64| (v - v.round()).abs() < 1e-9 && (0.0..=9.0).contains(&v.round());
    (whole(mm) && whole(pp)).then(|| format!("{}{}12", mm.round() as u32, pp.round() as u32))
}

fn camber_text(c: &Camber) -> String {
    let table = |xs: &[f64], zs: &[f64]| {
        // Zero-thickness contour in Selig order: TE → LE along the "upper" side, LE → TE back.
        let mut s = String::from("AIRFOIL\n");
        for (x, z) in xs.iter().zip(zs).rev() {
            let _ = writeln!(s, "{} {}", num(*x), num(*z));
        }
        for (x, z) in xs.iter().zip(zs).skip(1) {
            let _ = writeln!(s, "{} {}", num(*x), num(*z));
        }
        s
    };
    match c {
        Camber::Flat => String::new(),
        Camber::Naca4 { m, p } => match naca_digits(*m, *p) {
            Some(d) => format!("NACA\n{d}\n"),
            None => {
                // Sample the mean line densely (cosine spacing) where the digits are not whole.
                let n = 60;
                let xs: Vec<f64> = (0..=n)
                    .map(|k| 0.5 * (1.0 - (std::f64::consts::PI * k as f64 / n as f64).cos()))
                    .collect();
                let zs: Vec<f64> = xs.iter().map(|x| naca4_height(*m, *p, *x)).collect();
                table(&xs, &zs)
            }
        },
        Camber::Table { x, z } => table(x, z),
        // AVL's slope form read from a NACA line: written back as that NACA line, which AVL
        // (and dynstab's reader) turns into the identical slope table. Otherwise (an AFILE or
        // AIRFOIL) the mean line is written densely (cosine spacing) with heights from the
        // interpolated slope integrated by Simpson's rule between the written points; AVL
        // re-derives the slopes from them.
        Camber::Slopes { .. } => match naca_of_slopes(c) {
            Some(digits) => format!("NACA\n{digits}\n"),
            None => {
                let n = 120;
                let xs: Vec<f64> = (0..=n)
                    .map(|k| 0.5 * (1.0 - (std::f64::consts::PI * k as f64 / n as f64).cos()))
                    .collect();
                table(&xs, &heights_from_slopes(c, &xs))
            }
        },
    }
}

/// The NACA 4-digit designation whose AVL slope table (`NACA` keyword over the full chord,
/// `camber_avl::naca_slopes`) is exactly `c`, if one is: the provenance of a section read from a
/// `NACA` line, recovered by regenerating the 81 cambered mean lines (digits 1–9, 1–9) and
/// comparing them bit for bit (the reader built `c` with the same function). A symmetric NACA
/// section is read as `Camber::Flat` and needs no line.
fn naca_of_slopes(c: &Camber) -> Option<String> {
    let Camber::Slopes { x, .. } = c else {
        return None;
    };
    if x.is_empty() {
        return None;
    }
    (1..=9u32)
        .flat_map(|m| (1..=9u32).map(move |p| format!("{m}{p}12")))
        .find(|code| match Camber::naca4(code) {
            Ok(Camber::Naca4 { m, p }) => {
                crate::geometry::camber_avl::naca_slopes(m, p, (0.0, 1.0)) == *c
            }
            _ => false,
        })
}

/// Mean-line heights z(x) with z(x₀) = 0 at the stations `x`: the camber's slope integrated by
/// composite Simpson's rule (8 intervals) between consecutive stations.
fn heights_from_slopes(c: &Camber, x: &[f64]) -> Vec<f64> {
    let mut z = Vec::with_capacity(x.len());
    let mut height = 0.0;
    let mut previous: Option<f64> = None;
    for &xk in x {
        if let Some(x0) = previous {
            let m = 8;
            let h = (xk - x0) / m as f64;
            let sum: f64 = (0..=m)
                .map(|i| {
                    let w = if i == 0 || i == m {
                        1.0
                    } else if i % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    w * c.slope(x0 + h * i as f64)
                })
                .sum();
            height += sum * h / 3.0;
        }
        z.push(height);
        previous = Some(xk);
    }
    z
}

/// NACA 4-digit mean-line height (Abbott & von Doenhoff, *Theory of Wing Sections*, §6.4).
fn naca4_height(m: f64, p: f64, x: f64) -> f64 {
    if x < p {
        m / (p * p) * (2.0 * p * x - x * x)
    } else {
        m / ((1.0 - p) * (1.0 - p)) * ((1.0 - 2.0 * p) + 2.0 * p * x - x * x)
    }
}

/// A surface's AVL SCALE (factors) and TRANSLATE (body axes), when it has one that the file can
/// state: the reader's leading edge = unscaled ⊙ scale + translation, one translation for every
/// section (checked to 1e-9 of the surface's size, else the surface is written without SCALE).
fn placement_of(s: &Surface) -> Option<([f64; 3], [f64; 3])> {
    let scale = s.placement.scale?;
    let unscaled = &s.placement.unscaled_leading_edges;
    if unscaled.len() != s.sections.len() {
        return None;
    }
    let shift = |k: usize| -> [f64; 3] {
        let (le, u) = (s.sections[k].leading_edge, unscaled[k]);
        [0, 1, 2].map(|i| le[i] - u[i] * scale[i])
    };
    let t = shift(0);
    let size = s
        .sections
        .iter()
        .flat_map(|x| x.leading_edge.map(f64::abs).into_iter().chain([x.chord]))
        .fold(0.0, f64::max);
    let same = (1..s.sections.len())
        .all(|k| (0..3).all(|i| (shift(k)[i] - t[i]).abs() <= 1e-9 * size.max(1.0)));
    same.then_some((scale, t))
}

/// One SECTION block; with `unscaled` (its leading edge before SCALE) and the surface's `scale`
/// ([1, 1, 1] without one) the section before SCALE, as the reader will scale it: leading edge, chord and hinge vectors divided by the factors (a hinge
/// component a zero factor removes is written 0; the chord's factor is not 0, since validation
/// refuses a zero chord).
fn section_text(
    s: &Section,
    unscaled: Option<[f64; 3]>,
    scale: [f64; 3],
    with_span: bool,
) -> String {
    let mut t = String::from("SECTION\n#Xle Yle Zle Chord Ainc [Nspan Sspace]\n");
    let le = to_avl(unscaled.unwrap_or(s.leading_edge));
    let _ = write!(
        t,
        "{} {} {}",
        triple(le),
        num(s.chord / scale[0]),
        num(s.incidence.to_degrees())
    );
    if with_span && let Some(n) = s.n_span {
        let _ = write!(t, " {n} {}", num(s.span_spacing.0));
    }
    t.push('\n');
    t.push_str(&camber_text(&s.camber));
    if s.claf != 1.0 {
        // AVL's lift-slope factor moves the control points (¼ + CLAF/2 of each panel).
        let _ = writeln!(t, "CLAF\n{}", num(s.claf));
    }
    if let Some(p) = &s.profile_polar {
        let v = p.values();
        let _ = writeln!(
            t,
            "CDCL\n#CL1 CD1 CL2 CD2 CL3 CD3\n{}",
            v.map(num).join(" ")
        );
    }
    for c in &s.controls {
        let axis = c.hinge_axis.map_or([0.0; 3], |h| {
            to_avl([0, 1, 2].map(|i| {
                if scale[i] == 0.0 {
                    0.0
                } else {
                    h[i] / scale[i]
                }
            }))
        });
        let _ = write!(
            t,
            "CONTROL\n#name gain Xhinge XYZhvec SgnDup\n{} {} {} {} {}\n",
            c.name,
            num(c.gain),
            num(c.x_hinge),
            triple(axis),
            num(c.sign_duplicate)
        );
    }
    t
}

fn surface_text(s: &Surface) -> Result<String> {
    if s.name.trim().is_empty() || s.name.contains('\n') {
        return Err(Error::InvalidInput(
            "AVL export: a surface needs a one-line, non-empty name".into(),
        ));
    }
    let mut t = format!(
        "#{}\nSURFACE\n{}\n#Nchord Cspace [Nspan Sspace]\n{} {}",
        "=".repeat(60),
        s.name.trim(),
        s.n_chord,
        num(s.chord_spacing.0)
    );
    if let Some(n) = s.n_span {
        let _ = write!(t, " {n} {}", num(s.span_spacing.0));
    }
    t.push('\n');
    if let Some(c) = s.component {
        let _ = write!(t, "COMPONENT\n{c}\n");
    }
    if let Some(y) = s.mirror_y {
        let _ = write!(t, "YDUPLICATE\n{}\n", num(y));
    }
    if s.no_wake {
        t.push_str("NOWAKE\n");
    }
    if s.no_load {
        t.push_str("NOLOAD\n");
    }
    if s.no_albe {
        t.push_str("NOALBE\n");
    }
    let placement = placement_of(s);
    if let Some((scale, shift)) = placement {
        let _ = write!(
            t,
            "SCALE\n{}\nTRANSLATE\n{}\n",
            triple(scale),
            triple(to_avl(shift))
        );
    }
    for (k, section) in s.sections.iter().enumerate() {
        let (unscaled, scale) = match placement {
            Some((scale, _)) => (Some(s.placement.unscaled_leading_edges[k]), scale),
            None => (None, [1.0; 3]),
        };
        t.push_str(&section_text(section, unscaled, scale, s.n_span.is_none()));
    }
    Ok(t)
}

/// AVL's iYsym / iZsym flag of an image plane.
fn flag(plane: Option<crate::geometry::ImagePlane>) -> i32 {
    plane.map_or(0, |p| p.sign() as i32)
}

/// The AVL geometry file of `geometry` (validated first).
pub fn avl_text(geometry: &Geometry) -> Result<String> {
    geometry.validate()?;
    if let Some(b) = geometry.bodies.first() {
        // A BODY needs its outline file, which the geometry no longer has (only the line).
        return Err(crate::Error::InvalidInput(format!(
            "export avl: the geometry has a slender body ('{}', AVL BODY) and dynstab keeps only its              source line, not the body file it was shaped from; bodies are not exported",
            b.name
        )));
    }
    let r = &geometry.reference;
    let title = geometry.name.lines().next().unwrap_or("").trim();
    let mut t = format!(
        "{}\n# Written by dynstab (export avl): AVL axes X aft, Y right, Z up = (-x, y, -z) of\n\
         # dynstab's body axes; lengths in the geometry's unit, angles in degrees.\n\
         #Mach\n{}\n#IYsym IZsym Zsym\n{} {} {}\n#Sref Cref Bref\n{} {} {}\n#Xref Yref Zref\n{}\n\
         #CDp\n{}\n",
        if title.is_empty() {
            "dynstab geometry"
        } else {
            title
        },
        num(geometry.mach),
        flag(geometry.images.y),
        flag(geometry.images.z),
        // AVL's Zsym is a height along AVL z (up).
        num(-geometry.images.z_plane),
        num(r.area),
        num(r.chord),
        num(r.span),
        triple(to_avl(r.point)),
        num(geometry.cd_profile)
    );
    for s in &geometry.surfaces {
        t.push_str(&surface_text(s)?);
    }
    Ok(t)
}

/// An AVL mass file of one item at `cg` (body axes, geometry units) with the mass properties
/// `m` (SI, about the CG), for a geometry whose length unit is `length_unit_m` metres. Units
/// written: Lunit = `length_unit_m` m, Munit = kg, Tunit = s; inertias in kg·Lunit².
pub fn mass_text(
    m: &MassProperties,
    cg: [f64; 3],
    length_unit_m: f64,
    gravity: f64,
) -> Result<String> {
    // What a reader of the file would refuse is refused before it is written: the rigid-body
    // checks every aircraft gets (positive mass and inertias, the triangle inequality), a
    // positive length unit and gravity.
    crate::error::require_positive("length unit", length_unit_m)?;
    crate::error::require_positive("gravity", gravity)?;
    m.validate()?;
    let k = 1.0 / (length_unit_m * length_unit_m);
    let p = to_avl(cg);
    Ok(format!(
        "# Written by dynstab (export avl --mass): one item at the CG, AVL axes (X aft, Z up).\n\
         Lunit = {} m\nMunit = 1.0 kg\nTunit = 1.0 s\ng = {}\nrho = {}\n\
         #  mass   x   y   z   Ixx   Iyy   Izz   Ixy   Ixz   Iyz\n{} {} {} {} {} 0.0 {} 0.0\n",
        num(length_unit_m),
        num(gravity / length_unit_m),
        num(1.225 * length_unit_m.powi(3)),
        num(m.mass),
        triple(p),
        num(m.Ixx * k),
        num(m.Iyy * k),
        num(m.Izz * k),
        num(m.Ixz * k),
    ))
}
