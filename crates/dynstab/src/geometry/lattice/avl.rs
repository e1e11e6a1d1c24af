//! AVL's lattice rules ([`Discretization::Avl`](crate::geometry::Discretization)): strips,
//! vortices, control points, incidence, camber and control surfaces placed exactly as AVL 3.x
//! places them (Drela & Youngren, `amake.f` `MAKESURF`, `sgutil.f` `SPACER`/`CSPACER`,
//! `amake.f` `ENCALC` for the normals), so that an unchanged `.avl` file gives AVL's lattice.
//!
//! AVL works in its geometry axes (X aft, Y right, Z up); the sections here are already in body
//! axes, which is a rotation by 180° about y of AVL's: lengths, interpolation fractions and
//! cross products (hence normals and right-handed hinge rotations) carry over unchanged.

use super::{ControlEffect, Lattice, LatticeSurface, Panel, Strip, Vec3, aft, rotate, v};
use crate::geometry::spacing::{avl_chordwise, avl_spacer};
use crate::geometry::{Section, Surface};
use crate::{Error, Result};

/// One strip of AVL's layout: section interval `k` (sections k, k+1), edge fractions `f1`, `f2`
/// and the control-point line `fc` within it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StripSpan {
    pub k: usize,
    pub f1: f64,
    pub f2: f64,
    pub fc: f64,
}

/// AVL's spanwise layout of a surface (MAKESURF): arc length in the y–z plane, `SPACER` with
/// 2N+1 points (strip edges at the odd points, control lines at the even ones), either per
/// section interval or over the whole surface with the nodes nearest each interior section
/// moved onto it and the nodes in between rescaled (AVL's "fudge").
pub(crate) fn strip_spans(surface: &Surface) -> Result<Vec<StripSpan>> {
    let secs = &surface.sections;
    let ns = secs.len();
    // AVL measures the arc length on the sections as written, before SCALE.
    let les: Vec<[f64; 3]> = if surface.placement.unscaled_leading_edges.len() == ns {
        surface.placement.unscaled_leading_edges.clone()
    } else {
        secs.iter().map(|s| s.leading_edge).collect()
    };
    let mut yzlen = vec![0.0; ns];
    for i in 1..ns {
        let (a, b) = (&les[i - 1], &les[i]);
        let (dy, dz) = (b[1] - a[1], b[2] - a[2]);
        yzlen[i] = yzlen[i - 1] + (dy * dy + dz * dz).sqrt();
    }
    let mut ypt = vec![yzlen[0]];
    let mut ycp: Vec<f64> = Vec::new();
    let mut iptloc = vec![0usize; ns];
    match surface.n_span.filter(|&n| n > 0) {
        None => {
            let mut nvs = 0;
            for isec in 0..ns - 1 {
                let d = yzlen[isec + 1] - yzlen[isec];
                let nvint = secs[isec].n_span.unwrap_or(0);
                let f = avl_spacer(2 * nvint + 1, secs[isec].span_spacing.0);
                let base = ypt[nvs];
                for n in 1..=nvint {
                    ycp.push(base + d * f[2 * n - 1]);
                    ypt.push(base + d * f[2 * n]);
                }
                iptloc[isec + 1] = nvs + nvint;
                nvs += nvint;
            }
        }
        Some(nvs) => {
            let f = avl_spacer(2 * nvs + 1, surface.span_spacing.0);
            let total = yzlen[ns - 1] - yzlen[0];
            for ivs in 1..=nvs {
                ycp.push(yzlen[0] + total * f[2 * ivs - 1]);
                ypt.push(yzlen[0] + total * f[2 * ivs]);
            }
            let npt = nvs + 1;
            for isec in 1..ns - 1 {
                let mut best = f64::INFINITY;
                for (ipt, y) in ypt.iter().enumerate() {
                    let d = (yzlen[isec] - y).abs();
                    if d < best {
                        best = d;
                        iptloc[isec] = ipt;
                    }
                }
            }
            iptloc[ns - 1] = npt - 1;
            let stuck = |isec: usize| {
                Error::InvalidInput(format!(
                    "surface '{}': cannot align the spanwise spacing with section {} (AVL's rule: too few spanwise vortices, Nspan = {nvs}, for the sections given)",
                    surface.name,
                    isec + 1
                ))
            };
            for isec in 1..ns - 1 {
                let (i1, i2) = (iptloc[isec - 1], iptloc[isec]);
                if i1 >= i2 {
                    return Err(stuck(isec));
                }
                let y1 = ypt[i1];
                let scale = (yzlen[isec] - yzlen[isec - 1]) / (ypt[i2] - y1);
                for ipt in i1..i2 {
                    ypt[ipt] = yzlen[isec - 1] + scale * (ypt[ipt] - y1);
                    ycp[ipt] = yzlen[isec - 1] + scale * (ycp[ipt] - y1);
                }
                let (i1, i2) = (iptloc[isec], iptloc[isec + 1]);
                if i1 >= i2 {
                    return Err(stuck(isec));
                }
                let y1 = ypt[i1];
                let scale = (ypt[i2] - yzlen[isec]) / (ypt[i2] - y1);
                for ipt in i1..i2 {
                    ypt[ipt] = yzlen[isec] + scale * (ypt[ipt] - y1);
                    ycp[ipt] = yzlen[isec] + scale * (ycp[ipt] - y1);
                }
            }
        }
    }
    let mut spans = Vec::new();
    for isec in 0..ns - 1 {
        let (iptl, iptr) = (iptloc[isec], iptloc[isec + 1]);
        let denom = ypt[iptr] - ypt[iptl];
        for ipt1 in iptl..iptr {
            spans.push(StripSpan {
                k: isec,
                f1: (ypt[ipt1] - ypt[iptl]) / denom,
                f2: (ypt[ipt1 + 1] - ypt[iptl]) / denom,
                fc: (ycp[ipt1] - ypt[iptl]) / denom,
            });
        }
    }
    if spans.is_empty() {
        return Err(Error::InvalidInput(format!(
            "surface '{}': no spanwise strips (give Nspan on the surface line or on the sections)",
            surface.name
        )));
    }
    Ok(spans)
}

/// Linear interpolation as AVL writes it, (1 − f)·a + f·b.
fn lerp(a: f64, b: f64, f: f64) -> f64 {
    (1.0 - f) * a + f * b
}

fn lerp3(a: &[f64; 3], b: &[f64; 3], f: f64) -> Vec3 {
    Vec3::new(
        lerp(a[0], b[0], f),
        lerp(a[1], b[1], f),
        lerp(a[2], b[2], f),
    )
}

/// A control on one AVL strip: chord fractions of the moving part and the gain.
struct StripControl {
    index: usize,
    /// Moving part from `le` to `te`, metres from the strip's leading edge.
    le: f64,
    te: f64,
    gain: f64,
    hinge: Vec3,
}

impl Lattice {
    /// Adds one surface under AVL's rules (see the module documentation).
    pub(super) fn add_surface_avl(&mut self, surface: &Surface) -> Result<()> {
        let secs = &surface.sections;
        let spans = strip_spans(surface)?;
        let first_strip = self.strips.len();
        for span in spans {
            self.add_strip_avl(surface, &secs[span.k], &secs[span.k + 1], span)?;
        }
        self.surfaces.push(LatticeSurface {
            name: surface.name.clone(),
            first_strip,
            n_strips: self.strips.len() - first_strip,
            no_wake: surface.no_wake,
            no_load: surface.no_load,
            no_albe: surface.no_albe,
            component: 0,
        });
        Ok(())
    }

    fn add_strip_avl(
        &mut self,
        surface: &Surface,
        s0: &Section,
        s1: &Section,
        span: StripSpan,
    ) -> Result<()> {
        let StripSpan { f1, f2, fc, .. } = span;
        let (cl, cr) = (s0.chord, s1.chord);
        let (le1, le2, lec) = (
            lerp3(&s0.leading_edge, &s1.leading_edge, f1),
            lerp3(&s0.leading_edge, &s1.leading_edge, f2),
            lerp3(&s0.leading_edge, &s1.leading_edge, fc),
        );
        let (c1, c2, cc) = (lerp(cl, cr, f1), lerp(cl, cr, f2), lerp(cl, cr, fc));
        let (dy, dz) = (
            s1.leading_edge[1] - s0.leading_edge[1],
            s1.leading_edge[2] - s0.leading_edge[2],
        );
        let width = (dy * dy + dz * dz).sqrt();
        let wstrip = (f2 - f1).abs() * width;
        // Incidence: the angle of the chord-weighted interpolated chord vector (not a linear
        // interpolation of the angles), AVL's rule.
        let (chsinl, chcosl) = (cl * s0.incidence.sin(), cl * s0.incidence.cos());
        let (chsinr, chcosr) = (cr * s1.incidence.sin(), cr * s1.incidence.cos());
        let incidence = (chsinl + fc * (chsinr - chsinl)).atan2(chcosl + fc * (chcosr - chcosl));
        let claf = (1.0 - fc) * (cl / cc) * s0.claf + fc * (cr / cc) * s1.claf;
        let stations = avl_chordwise(surface.n_chord, surface.chord_spacing.0, claf);
        let (axis, _) = super::strip_axis(&surface.name, le2 - le1)?;
        let controls = self.strip_controls_avl(surface, s0, s1, fc, cc)?;
        let strip_index = self.strips.len();
        let first_panel = self.panels.len();
        for i in 0..surface.n_chord {
            let (xv, xc) = (stations.vortex[i], stations.control[i]);
            let a = le1 + aft() * (xv * c1);
            let b = le2 + aft() * (xv * c2);
            let force_point = lec + aft() * (xv * cc);
            let cp = lec + aft() * (xc * cc);
            let slope =
                (1.0 - fc) * (cl / cc) * s0.camber.slope(xc) + fc * (cr / cc) * s1.camber.slope(xc);
            // ENCALC: normal ⟂ bound leg and the camber-line direction, the chord direction
            // turned by incidence − atan(slope) about the strip's spanwise axis.
            let angle = incidence - slope.atan();
            let camber_dir = rotate(&aft(), &axis, angle);
            let normal = camber_dir
                .cross(&(b - a))
                .try_normalize(0.0)
                .unwrap_or_else(|| aft().cross(&axis).normalize());
            let (x0, x1) = (stations.edges[i], stations.edges[i + 1]);
            let dxoc = x1 - x0;
            let effects = controls
                .iter()
                .filter_map(|c| {
                    let frac = |x: f64| ((x / cc - x0) / dxoc).clamp(0.0, 1.0);
                    let d = c.gain * (frac(c.te) - frac(c.le));
                    (d != 0.0).then(|| {
                        let rotation = c.hinge * d;
                        ControlEffect {
                            control: c.index,
                            d_normal: rotation.cross(&normal),
                            rotation,
                        }
                    })
                })
                .collect();
            self.panels.push(Panel {
                a,
                b,
                force_point,
                control_point: cp,
                normal,
                area: dxoc * cc * wstrip,
                strip: strip_index,
                controls: effects,
                corners: [
                    le1 + aft() * (x0 * c1),
                    le2 + aft() * (x0 * c2),
                    le2 + aft() * (x1 * c2),
                    le1 + aft() * (x1 * c1),
                ],
            });
        }
        self.strips.push(Strip {
            surface: self.surfaces.len(),
            a: le1 + aft() * (0.25 * c1),
            b: le2 + aft() * (0.25 * c2),
            chord: cc,
            edge_chords: [c1, c2],
            area: wstrip * cc,
            first_panel,
            n_panels: surface.n_chord,
            // AVL's RC4: the strip leading edge RLE and chord at the control-point line.
            quarter_chord: lec + aft() * (0.25 * cc),
            span_axis: axis,
            polar: crate::geometry::ProfilePolar::interpolate(
                s0.profile_polar.as_ref(),
                s1.profile_polar.as_ref(),
                fc,
            ),
        });
        Ok(())
    }

    /// The controls acting on an AVL strip: declared on both bounding sections; hinge position
    /// interpolated as a distance (chord × fraction, chord-weighted), gain linearly, the hinge
    /// axis the left section's vector or, if zero, the hinge line through |chord × Xhinge| aft
    /// of both leading edges. A negative Xhinge moves the part ahead of |Xhinge| (a leading-edge
    /// control).
    fn strip_controls_avl(
        &self,
        surface: &Surface,
        s0: &Section,
        s1: &Section,
        fc: f64,
        cc: f64,
    ) -> Result<Vec<StripControl>> {
        let mut out = Vec::new();
        for c0 in &s0.controls {
            let Some(c1) = s1.controls.iter().find(|c| c.name == c0.name) else {
                continue;
            };
            let index = self
                .controls
                .iter()
                .position(|n| *n == c0.name)
                .unwrap_or(0); // every name was collected in build()
            let xhd = s0.chord * c0.x_hinge * (1.0 - fc) + s1.chord * c1.x_hinge * fc;
            let (le, te) = if xhd >= 0.0 { (xhd, cc) } else { (0.0, -xhd) };
            let hinge = match c0.hinge_axis {
                Some(h) if v(&h).norm() > 0.0 => v(&h).normalize(),
                _ => {
                    // AVL: the unscaled leading-edge offset plus the (scaled) hinge-chord
                    // offsets, the sum then multiplied by the x scale.
                    let sx = surface.placement.scale.map_or(1.0, |s| s[0]);
                    let d = v(&s1.leading_edge) - v(&s0.leading_edge)
                        + aft()
                            * (sx
                                * ((s1.chord * c1.x_hinge).abs() - (s0.chord * c0.x_hinge).abs()));
                    d.try_normalize(0.0).ok_or_else(|| {
                        Error::InvalidInput(format!(
                            "surface '{}', control '{}': hinge line has zero length",
                            surface.name, c0.name
                        ))
                    })?
                }
            };
            out.push(StripControl {
                index,
                le,
                te,
                gain: lerp(c0.gain, c1.gain, fc),
                hinge,
            });
        }
        Ok(out)
    }
}
