//! Forces from a solved lattice: Kutta–Joukowski on the bound legs and Trefftz-plane drag.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par};
use rayon::prelude::*;

use super::VortexCore;
use super::influence::{Compressibility, Scratch};
use super::solve::{HalfPositions, Halves};
use crate::geometry::lattice::{Lattice, Vec3};

/// Points per block of the bound-leg velocities: 16 keeps a block's velocity matrices small
/// (3 · 16 · n values, 290 kB at n = 752) while the product with the circulations stays a
/// matrix product. With 64, a block's fresh memory cost more in page faults (about 3 µs per
/// 4 kB page on the 2-core VMs here) than the larger products saved: b737.avl (1,505
/// vortices) ran 0.065 s against 0.062 s best of 12, single-threaded.
const POINTS_PER_BLOCK: usize = 16;

/// Induced velocity at every bound-leg midpoint for each of `k` circulation columns
/// (`gamma`, n × k column-major). Returns `n × k` velocities, row-major by panel:
/// `out[j * k + c]` is the velocity at panel j's bound midpoint from column c.
///
/// A panel's own bound leg induces nothing at its midpoint (straight segment); other points
/// exactly on a vortex line take the principal value zero.
pub fn bound_velocities(
    lattice: &Lattice,
    wake: &Vec3,
    comp: Compressibility,
    core: VortexCore,
    gamma: &[f64],
    k: usize,
) -> Vec<Vec3> {
    let n = lattice.len();
    let tol = 1e-7 * lattice.typical_width;
    let tol2 = tol * tol;
    let nodes = super::solve::nodes_of(lattice, comp, core);
    let gm = MatRef::from_column_major_slice(gamma, n, k);
    let positions = nodes.all_positions();
    // Blocks of points: velocity components of every horseshoe at the block's points form a
    // matrix (rows: point × component), one product with Γ gives all k columns.
    let mut out = vec![Vec3::zeros(); n * k];
    out.par_chunks_mut(POINTS_PER_BLOCK * k)
        .enumerate()
        .for_each_init(Block::default, |Block { scratch, l, .. }, (blk, out)| {
            let nr = out.len() / k;
            let rows = 3 * nr;
            // Every entry is written below: the buffer is only sized, not cleared.
            l.resize(n * rows, 0.0);
            let l = &mut l[..n * rows];
            for (rr, point) in l.chunks_exact_mut(3 * n).enumerate() {
                let j = blk * POINTS_PER_BLOCK + rr;
                let pj = &lattice.panels[j];
                let fp = comp.stretch(&pj.force_point);
                let v = nodes
                    .at_point(&fp, wake, tol2, j, Some(j), scratch)
                    .physical(comp);
                for (out, v) in point.chunks_exact_mut(n).zip(v) {
                    for (o, &q) in out.iter_mut().zip(positions) {
                        *o = v[q];
                    }
                }
            }
            let mut prod = Mat::<f64>::zeros(rows, k);
            let lm = MatRef::from_column_major_slice(l, n, rows).transpose();
            // Sequential: this already runs inside a rayon task (never nest the two).
            matmul(prod.as_mut(), Accum::Replace, lm, gm, 1.0, Par::Seq);
            for rr in 0..nr {
                for col in 0..k {
                    out[rr * k + col] = point_velocity(&prod, rr, col);
                }
            }
        });
    out
}

/// The Trefftz-plane wake trace: for each loaded strip, the trailing legs of its last
/// (trailing-edge) horseshoe projected on the y–z plane, and the projection of that horseshoe's
/// control point, where the normal wash is evaluated — AVL's far-field model (`TPFORC`, Drela &
/// Youngren, AVL 3.36 `atpforc.f`): the wake is the horseshoes' trailing legs, straight
/// downstream from the bound legs, so only their y, z enter; the strip's whole circulation
/// trails from its last horseshoe's leg ends. (Evaluating at the trace midpoint instead makes
/// the drag differ from AVL's wherever AVL's spanwise spacing puts the control point off the
/// strip's middle: 0.1–11 % on AVL's distribution examples.)
pub struct Trefftz {
    /// Strip indices included: every strip of a surface that sheds a wake. A NOLOAD surface's
    /// wake induces wash on the others (AVL's TPFORC sums every strip's trailing legs) but its
    /// own strips add nothing to the far-field forces (`loaded`).
    pub strips: Vec<usize>,
    /// Whether each included strip's load counts (false on NOLOAD surfaces: AVL's LFLOAD).
    pub loaded: Vec<bool>,
    /// Trace end points (y, z).
    ends: Vec<([f64; 2], [f64; 2])>,
    /// Where each strip's normal wash is evaluated (y, z).
    points: Vec<[f64; 2]>,
    /// Images of the trace in the lattice's image planes (AVL's TPFORC sums them too).
    images: Vec<super::influence::Reflection>,
    /// With AVL's vortex core: each strip's component and r_c⁴ (TPFORC: the trailing legs of
    /// another component's strip are cored with max(VRCOREC·c, VRCOREW·Δs_yz), its own
    /// component's and every image's are not).
    core: Option<(Vec<i64>, Vec<f64>)>,
}

impl Trefftz {
    /// The wake trace of `lattice`, singular 2-D vortices.
    pub fn new(lattice: &Lattice) -> Trefftz {
        Trefftz::with_core(lattice, VortexCore::Off)
    }

    /// The wake trace of `lattice` with the vortex core `core` (AVL's `TPFORC` rule).
    pub fn with_core(lattice: &Lattice, core: VortexCore) -> Trefftz {
        let strips: Vec<usize> = (0..lattice.strips.len())
            .filter(|&s| {
                let surf = &lattice.surfaces[lattice.strips[s].surface];
                !surf.no_wake
            })
            .collect();
        let loaded = strips
            .iter()
            .map(|&s| !lattice.surfaces[lattice.strips[s].surface].no_load)
            .collect();
        let last = |s: usize| {
            let st = &lattice.strips[s];
            &lattice.panels[st.first_panel + st.n_panels - 1]
        };
        let ends: Vec<([f64; 2], [f64; 2])> = strips
            .iter()
            .map(|&s| {
                let p = last(s);
                ([p.a.y, p.a.z], [p.b.y, p.b.z])
            })
            .collect();
        let points = strips
            .iter()
            .map(|&s| {
                let c = last(s).control_point;
                [c.y, c.z]
            })
            .collect();
        let core = match core {
            VortexCore::Off => None,
            VortexCore::Avl {
                chord_fraction,
                width_fraction,
            } => {
                let comps = strips
                    .iter()
                    .map(|&s| lattice.surfaces[lattice.strips[s].surface].component)
                    .collect();
                let rc4 = strips
                    .iter()
                    .zip(&ends)
                    .map(|(&s, (a, b))| {
                        let dsyz = (b[0] - a[0]).hypot(b[1] - a[1]);
                        (chord_fraction * lattice.strips[s].chord)
                            .max(width_fraction * dsyz)
                            .powi(4)
                    })
                    .collect();
                Some((comps, rc4))
            }
        };
        Trefftz {
            strips,
            loaded,
            ends,
            points,
            images: super::influence::Reflection::all(&lattice.images),
            core,
        }
    }

    /// Strip circulations (sum over the chord) of circulation column `gamma`.
    pub fn strip_gamma(&self, lattice: &Lattice, gamma: &[f64]) -> Vec<f64> {
        self.strips
            .iter()
            .map(|&s| {
                let st = &lattice.strips[s];
                gamma[st.first_panel..st.first_panel + st.n_panels]
                    .iter()
                    .sum()
            })
            .collect()
    }

    /// Normal wash times trace length, w_s·|l_s|, at each strip's evaluation point from strip
    /// circulations `g`. The trailing legs are infinite 2-D vortices in the Trefftz plane:
    /// +Γ running aft from B, −Γ (running forward) at A; v = Γ/(2π) (e × r)/|r|².
    /// The normal is m = x̂ × l (downward for a right-wing strip running in +y).
    pub fn normal_wash(&self, g: &[f64]) -> Vec<f64> {
        self.ends
            .iter()
            .zip(&self.points)
            .enumerate()
            .map(|(at, ((a, b), p))| {
                // m = x̂ × (0, ly, lz) = (0, −lz, ly).
                let m = [-(b[1] - a[1]), b[0] - a[0]];
                // Each image adds factor·(D v(R p))·m = factor·v(R p)·(D m) (influence::Reflection).
                let mut w = self.wash_at(g, p, m, Some(at));
                for r in &self.images {
                    let (d, o) = ([r.diagonal.y, r.diagonal.z], [r.offset.y, r.offset.z]);
                    let rp = [d[0] * p[0] + o[0], d[1] * p[1] + o[1]];
                    w += r.factor * self.wash_at(g, &rp, [d[0] * m[0], d[1] * m[1]], None);
                }
                w
            })
            .collect()
    }

    /// The real traces' velocity at the Trefftz-plane point `p` (y, z) along `m`; `at` is the
    /// strip whose point it is (for the core; `None` for an image point, never cored).
    fn wash_at(&self, g: &[f64], p: &[f64; 2], m: [f64; 2], at: Option<usize>) -> f64 {
        let two_pi = 2.0 * std::f64::consts::PI;
        let mut w = 0.0;
        for (jv, ((ta, tb), gs)) in self.ends.iter().zip(g).enumerate() {
            let rc4 = match (&self.core, at) {
                (Some((comp, rc4)), Some(at)) if comp[at] != comp[jv] => rc4[jv],
                _ => 0.0,
            };
            // Vortex along e = −x̂ at tb with +Γ, along +x̂ at ta with +Γ (equivalently
            // −Γ along −x̂). For e = −x̂: e × (0, ry, rz) = (0, rz, −ry).
            for (pt, sign) in [(tb, 1.0), (ta, -1.0)] {
                let (ry, rz) = (p[0] - pt[0], p[1] - pt[1]);
                let r2 = ry * ry + rz * rz;
                if r2 <= 0.0 {
                    continue;
                }
                // AVL's core: r² → √(r⁴ + r_c⁴) (Leishman's R⁴ form, as in the lattice).
                let r2 = if rc4 > 0.0 {
                    (r2 * r2 + rc4).sqrt()
                } else {
                    r2
                };
                let k = sign * gs / (two_pi * r2);
                w += k * (rz * m[0] - ry * m[1]);
            }
        }
        w
    }

    /// Induced drag D = ½ Σ Γ_s w_s |l_s| (ρ = V = 1): the far-field kinetic energy of the wake
    /// per unit length (Katz & Plotkin §8.3; Drela, *Flight Vehicle Aerodynamics* §5.5).
    pub fn drag(&self, g: &[f64]) -> f64 {
        let w = self.normal_wash(g);
        0.5 * self.loaded_sum(g, &w)
    }

    /// Σ g_s w_s over the loaded strips (AVL's TPFORC: only LFLOAD strips add to CDff, while
    /// every strip's wake induces the wash w).
    pub fn loaded_sum(&self, g: &[f64], w: &[f64]) -> f64 {
        g.iter()
            .zip(w)
            .zip(&self.loaded)
            .filter(|(_, loaded)| **loaded)
            .map(|((a, b), _)| a * b)
            .sum()
    }
}

/// [`bound_velocities`] for a mirror-symmetric lattice from the half solutions `sym` (P × k)
/// and `anti` (Q × k): velocities are evaluated at the representatives' and self-images'
/// midpoints only, half the work. A symmetric field satisfies v(Mx) = M v(x), an antisymmetric
/// one v(Mx) = −M v(x), so an image midpoint gets M(v^S − v^A).
// The kernel's three parts (wake, compressibility, core) are passed as in `bound_velocities`.
#[allow(clippy::too_many_arguments)]
pub fn bound_velocities_symmetric(
    lattice: &Lattice,
    halves: &Halves,
    wake: &Vec3,
    comp: Compressibility,
    core: VortexCore,
    sym: &[f64],
    anti: &[f64],
    k: usize,
) -> Vec<Vec3> {
    let n = lattice.len();
    let p = halves.reps.len();
    let q = p + halves.selfs.len();
    let tol = 1e-7 * lattice.typical_width;
    let tol2 = tol * tol;
    let nodes = super::solve::nodes_of(lattice, comp, core);
    let points: Vec<usize> = halves.reps.iter().chain(&halves.selfs).copied().collect();
    let at = HalfPositions::new(halves, &nodes);
    let sym_m = MatRef::from_column_major_slice(sym, p, k);
    let anti_m = MatRef::from_column_major_slice(anti, q, k);
    // For each point: k symmetric then k antisymmetric velocities. Points are processed in
    // blocks: the velocity components of every horseshoe pair at a block's points form two
    // matrices (rows: point × component), and one matrix product with the half solutions
    // gives all k columns at once.
    let mut both = vec![Vec3::zeros(); q * 2 * k];
    both.par_chunks_mut(POINTS_PER_BLOCK * 2 * k)
        .enumerate()
        .for_each_init(Block::default, |buffers, (blk, out)| {
            let Block {
                scratch,
                l: ls,
                l2: la,
            } = buffers;
            let nr = out.len() / (2 * k);
            let rows = 3 * nr;
            // Stored transposed (column = one point component, contiguous over horseshoes).
            // Every entry is written below: the buffers are only sized, not cleared.
            ls.resize(p * rows, 0.0);
            la.resize(q * rows, 0.0);
            let (ls, la) = (&mut ls[..p * rows], &mut la[..q * rows]);
            for rr in 0..nr {
                let own = points[blk * POINTS_PER_BLOCK + rr];
                let pj = &lattice.panels[own];
                let fp = comp.stretch(&pj.force_point);
                let vel = nodes
                    .at_point(&fp, wake, tol2, own, Some(own), scratch)
                    .physical(comp);
                for (d, v) in vel.iter().enumerate() {
                    let ls = &mut ls[(3 * rr + d) * p..][..p];
                    let (la_rep, la_self) = la[(3 * rr + d) * q..][..q].split_at_mut(p);
                    let pairs = at.reps.iter().zip(&at.images);
                    for ((s, a), (&qr, &qi)) in ls.iter_mut().zip(la_rep).zip(pairs) {
                        *s = v[qr] - v[qi];
                        *a = v[qr] + v[qi];
                    }
                    for (a, &qs) in la_self.iter_mut().zip(&at.selfs) {
                        *a = v[qs];
                    }
                }
            }
            let mut ps = Mat::<f64>::zeros(rows, k);
            let mut pa = Mat::<f64>::zeros(rows, k);
            let lsm = MatRef::from_column_major_slice(ls, p, rows).transpose();
            let lam = MatRef::from_column_major_slice(la, q, rows).transpose();
            // Sequential: this already runs inside a rayon task (never nest the two).
            matmul(ps.as_mut(), Accum::Replace, lsm, sym_m, 1.0, Par::Seq);
            matmul(pa.as_mut(), Accum::Replace, lam, anti_m, 1.0, Par::Seq);
            for rr in 0..nr {
                for col in 0..k {
                    out[rr * 2 * k + col] = point_velocity(&ps, rr, col);
                    out[rr * 2 * k + k + col] = point_velocity(&pa, rr, col);
                }
            }
        });
    unfold_halves(halves, &points, &both, n, k)
}

/// One thread's buffers for a block of points: kernel scratch and the block's velocity
/// matrices.
#[derive(Default)]
struct Block {
    scratch: Scratch,
    l: Vec<f64>,
    l2: Vec<f64>,
}

/// The velocity at point `rr` of a block product (rows: point × component) for column `col`.
#[inline]
fn point_velocity(prod: &Mat<f64>, rr: usize, col: usize) -> Vec3 {
    Vec3::new(
        prod[(3 * rr, col)],
        prod[(3 * rr + 1, col)],
        prod[(3 * rr + 2, col)],
    )
}

/// Full n × k bound-leg velocities from the symmetric and antisymmetric parts `both` at the
/// representatives and self-images `points` (k symmetric then k antisymmetric per point): a
/// point gets v^S + v^A, its mirror image M(v^S − v^A) with M the reflection y → −y.
fn unfold_halves(
    halves: &Halves,
    points: &[usize],
    both: &[Vec3],
    n: usize,
    k: usize,
) -> Vec<Vec3> {
    let p = halves.reps.len();
    let mirror = |v: Vec3| Vec3::new(v.x, -v.y, v.z);
    let mut out = vec![Vec3::zeros(); n * k];
    for (r, &i) in points.iter().enumerate() {
        let row = &both[r * 2 * k..(r + 1) * 2 * k];
        for col in 0..k {
            let (vs, va) = (row[col], row[k + col]);
            out[i * k + col] = vs + va;
            if r < p {
                out[halves.images[r] * k + col] = mirror(vs - va);
            }
        }
    }
    out
}

/// Profile (viscous) loads of the strips that carry a drag polar, at one state, with their
/// derivatives per unit state: AVL's strip viscous drag (Drela & Youngren, AVL 3.x `aero.f`,
/// `SFFORC`, "Drag terms due to viscous effects"), ρ = V = 1.
///
/// For each strip with a polar on a loaded surface:
/// - its local lift coefficient is the strip's Kutta–Joukowski force per ½ρV²·(strip area)
///   along the lift direction V̂∞ × ŝ (ŝ the strip's [`crate::geometry::lattice::Strip::span_axis`],
///   V∞ the free stream without rotation), `c_l = û_L · F_s / (½ A_s)`;
/// - the polar gives `c_d(c_l)` ([`crate::geometry::ProfilePolar::cd`]);
/// - the drag force is `½ A_s c_d |V_e| V_e` along the onset velocity at the strip's quarter-chord
///   point, V_e = V∞ + the rotation's velocity there, acting at that point (so it adds no moment
///   about it, and `(r_c/4 − r_ref) × F` about the reference point);
/// - its derivatives follow by the chain rule through V_e, |V_e|, û_L and `c_l` (the circulation's
///   dependence on the state and on controls), as AVL forms them.
pub struct ProfileLoads {
    /// Profile force, body axes (ρ = V = 1).
    pub force: Vec3,
    /// Its moment about the reference point.
    pub moment: Vec3,
    /// Profile drag along the free stream, V̂∞ · F (AVL's CDvis × q̄S).
    pub drag: f64,
    /// ∂F/∂s per unit state (k columns).
    pub d_force: Vec<Vec3>,
    /// ∂M/∂s per unit state.
    pub d_moment: Vec<Vec3>,
    /// Each strip's profile force (zero where it has no polar or is NOLOAD), body axes.
    pub strip_force: Vec<Vec3>,
}

/// The state a profile load is evaluated at and the rule for the rotation's velocity.
pub struct ProfileState<'a> {
    /// The lattice.
    pub lattice: &'a Lattice,
    /// Moment reference point (the rotation's centre).
    pub r_ref: Vec3,
    /// How rotation turns into a velocity at a point.
    pub rates: super::RateModel,
    /// Free-stream velocity of the air relative to the body (−(u, v, w)), V = 1.
    pub air: Vec3,
    /// Body rates (p, q, r) at V = 1, geometry units.
    pub omega: Vec3,
}

/// [`ProfileLoads`] of `state` from each strip's Kutta–Joukowski force `strip_force` and its
/// derivatives `strip_d_force[strip * k + c]` for the k unit columns (u, v, w, p, q, r, then
/// controls; `k = 0` gives the values only).
pub fn profile_loads(
    state: &ProfileState<'_>,
    strip_force: &[Vec3],
    strip_d_force: &[Vec3],
    k: usize,
) -> ProfileLoads {
    let lattice = state.lattice;
    let mut out = ProfileLoads {
        force: Vec3::zeros(),
        moment: Vec3::zeros(),
        drag: 0.0,
        d_force: vec![Vec3::zeros(); k],
        d_moment: vec![Vec3::zeros(); k],
        strip_force: vec![Vec3::zeros(); lattice.strips.len()],
    };
    for (s, st) in lattice.strips.iter().enumerate() {
        let Some(polar) = st.polar else {
            continue;
        };
        if lattice.surfaces[st.surface].no_load {
            continue;
        }
        let q = 0.5 * st.area;
        let cf = strip_force[s] / q;
        // Lift direction V∞ × ŝ (AVL: ULIFT = UDRAG × SPN, UDRAG = VINF), up for a right wing.
        let raw_lift = state.air.cross(&st.span_axis);
        let lift_norm = raw_lift.norm();
        let lift_dir = if lift_norm > 0.0 {
            raw_lift / lift_norm
        } else {
            // AVL's fallback (0, 0, 1) in its axes: up, −z in body axes.
            Vec3::new(0.0, 0.0, -1.0)
        };
        let cl = lift_dir.dot(&cf);
        let (cd, cd_cl) = polar.cd(cl);
        let point = st.quarter_chord;
        let spin = |a: usize| state.rates.velocity(a, &point, &state.r_ref);
        let veff = state.air + (0..3).map(|a| spin(a) * state.omega[a]).sum::<Vec3>();
        let vmag = veff.norm();
        let fv = veff * (vmag * cd * q);
        let arm = point - state.r_ref;
        out.strip_force[s] = fv;
        out.force += fv;
        out.moment += arm.cross(&fv);
        out.drag += state.air.dot(&fv);
        for c in 0..k {
            let dcf = strip_d_force[s * k + c] / q;
            let (dair, dveff) = match c {
                0..3 => {
                    let mut e = Vec3::zeros();
                    e[c] = -1.0;
                    (e, e)
                }
                3..6 => (Vec3::zeros(), spin(c - 3)),
                _ => (Vec3::zeros(), Vec3::zeros()),
            };
            let dlift_dir = if lift_norm > 0.0 {
                let d = dair.cross(&st.span_axis);
                (d - lift_dir * lift_dir.dot(&d)) / lift_norm
            } else {
                Vec3::zeros()
            };
            let dcl = lift_dir.dot(&dcf) + dlift_dir.dot(&cf);
            let dvmag = if vmag > 0.0 {
                veff.dot(&dveff) / vmag
            } else {
                0.0
            };
            let dfv = (dveff * vmag + veff * dvmag) * (cd * q) + veff * (vmag * cd_cl * dcl * q);
            out.d_force[c] += dfv;
            out.d_moment[c] += arm.cross(&dfv);
        }
    }
    out
}
