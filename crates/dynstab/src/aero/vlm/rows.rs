//! Every horseshoe's velocity at one point, vectorised: the n² singular Biot–Savart evaluations
//! of the influence matrix and of the bound-leg velocities, which are most of a steady lattice's
//! time.
//!
//! The horseshoes are laid out in *chains*: runs of neighbours in which one horseshoe's bound
//! leg ends where the next one's starts (a strip row across the span), their end points stored
//! once and contiguously as a structure of arrays. Horseshoe t of a chain then uses nodes t and
//! t + 1, and both passes, node terms then horseshoes, are plain loops over contiguous arrays
//! with selects instead of branches, which the compiler vectorises; [`pulp`] picks the
//! processor's widest instructions (AVX2 where present) at run time. AVL's finite core has its
//! own pair of passes: its radius belongs to the pair of components (the point's and the
//! horseshoe's), so the trailing legs are formed per horseshoe from shared node terms.
//!
//! The arithmetic is that of [`super::influence::Nodes::prepare`] and
//! [`super::influence::Nodes::velocity`] (with the core, `Nodes::velocity_cored`) operation for
//! operation (Rust never contracts a multiply and an add into one rounding), so the two give
//! the same values bit for bit, on any instruction set (`vectorised_rows_equal_the_scalar_kernel`
//! and `vectorised_cored_rows_equal_the_scalar_cored_kernel` assert it). Where the scalar kernel
//! reports a singular evaluation (the point on a vortex leg) the value here is NaN, and a row
//! with any non-finite value is reported as such:
//! [`Field::at_point`](super::influence::Field::at_point) then evaluates that row with the
//! scalar kernel, which reports or resolves it by its own rules.
//!
//! Both kernels fill a row by the same sequence (`fill_row`): node terms at the point, each
//! position's velocity, the point's own bound leg left out, then the same for each image point,
//! added in; a `Kernel` supplies the first three steps.

use super::influence::{Cores, Reflection};
use crate::geometry::lattice::Vec3;

const FOUR_PI_INV: f64 = 0.25 / std::f64::consts::PI;

/// The horseshoes in chains of shared end points (stretched for compressibility).
pub struct Chains {
    /// Node coordinates, chain after chain.
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    /// |node q+1 − node q|² for each position q (a horseshoe's bound leg, or the gap between
    /// two chains).
    len2: Vec<f64>,
    /// Whether position q is a horseshoe (not the gap between two chains).
    valid: Vec<bool>,
    /// Position of each horseshoe: its bound leg runs from node `position` to `position + 1`.
    position: Vec<usize>,
    /// AVL's core radii by position, if the kernel is cored.
    cores: Option<PositionCores>,
    arch: pulp::Arch,
}

/// [`Cores`] by position (a gap between chains gets component `i64::MIN` and zero radii).
struct PositionCores {
    component: Vec<i64>,
    same4: Vec<f64>,
    other4: Vec<f64>,
}

/// Scratch and result of one row: node terms, then each position's velocity.
#[derive(Default)]
pub struct Row {
    terms: Terms,
    /// Velocity per position, images included.
    v: [Vec<f64>; 3],
    /// One image's velocity per position, before it is added to `v`.
    image: [Vec<f64>; 3],
    /// Normal wash per position.
    wash: Vec<f64>,
}

/// The node terms at one point (per node), and the radii the cored kernel uses there.
#[derive(Default)]
struct Terms {
    /// r = P − node.
    r: [Vec<f64>; 3],
    /// |r|.
    len: Vec<f64>,
    /// The trailing leg's velocity (singular kernel) or d × r (cored kernel).
    leg: [Vec<f64>; 3],
    /// d·r (cored kernel).
    along: Vec<f64>,
    /// r_c⁴ of each position's horseshoe seen from the point (cored kernel; per position).
    rc4: Vec<f64>,
}

impl Chains {
    /// From each horseshoe's bound-leg end points (a, b), already stretched. Neighbours are
    /// recognised by bit-identical end points; a horseshoe without one is a chain of its own.
    pub fn new(ends: &[(Vec3, Vec3)]) -> Chains {
        let key = |p: &Vec3| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
        let mut starting: std::collections::HashMap<_, Vec<usize>> =
            std::collections::HashMap::new();
        for (j, (a, _)) in ends.iter().enumerate() {
            starting.entry(key(a)).or_default().push(j);
        }
        let ends_somewhere: std::collections::HashSet<_> =
            ends.iter().map(|(_, b)| key(b)).collect();
        let mut used = vec![false; ends.len()];
        let mut chains = Chains {
            x: Vec::new(),
            y: Vec::new(),
            z: Vec::new(),
            len2: Vec::new(),
            valid: Vec::new(),
            position: vec![0; ends.len()],
            cores: None,
            arch: pulp::Arch::new(),
        };
        // Chains start at horseshoes nothing leads into; what is left then (closed rings) starts
        // anywhere.
        let heads = (0..ends.len())
            .filter(|&j| !ends_somewhere.contains(&key(&ends[j].0)))
            .chain(0..ends.len());
        for head in heads {
            if used[head] {
                continue;
            }
            if !chains.x.is_empty() {
                chains.len2.push(0.0);
                chains.valid.push(false);
            }
            chains.push_node(&ends[head].0);
            let mut j = head;
            loop {
                used[j] = true;
                let (a, b) = &ends[j];
                chains.position[j] = chains.x.len() - 1;
                chains.push_node(b);
                chains.len2.push((b - a).norm_squared());
                chains.valid.push(true);
                let next = starting
                    .get(&key(b))
                    .and_then(|list| list.iter().copied().find(|&k| !used[k]));
                match next {
                    Some(k) => j = k,
                    None => break,
                }
            }
        }
        chains
    }

    fn push_node(&mut self, p: &Vec3) {
        self.x.push(p.x);
        self.y.push(p.y);
        self.z.push(p.z);
    }

    /// Number of nodes stored (horseshoes plus one per chain).
    pub fn nodes(&self) -> usize {
        self.x.len()
    }

    /// The same chains with AVL's core radii (`cores`, by horseshoe) for
    /// [`Chains::velocities`] with a component.
    pub fn set_cores(&mut self, cores: &Cores) {
        let m = self.positions();
        let mut by_position = PositionCores {
            component: vec![i64::MIN; m],
            same4: vec![0.0; m],
            other4: vec![0.0; m],
        };
        for (j, &q) in self.position.iter().enumerate() {
            by_position.component[q] = cores.component[j];
            by_position.same4[q] = cores.same4[j];
            by_position.other4[q] = cores.other4[j];
        }
        self.cores = Some(by_position);
    }

    /// Velocities of every unit horseshoe with its images at the stretched point `p` into
    /// `row`, the real horseshoe `unbound`'s bound leg left out (a bound leg's own midpoint).
    /// With `component` (that of the point's horseshoe), AVL's cored kernel with the radii of
    /// [`Chains::set_cores`] ([`super::influence::cored_segment`], the cored trailing legs);
    /// without, the singular kernel. Returns false if any horseshoe's value is not finite (the
    /// singular kernel with `p` on a vortex leg), or if a component is given to chains without
    /// radii.
    // The point, the kernel's parameters and the output: the scalar kernel's arguments.
    #[allow(clippy::too_many_arguments)]
    pub fn velocities(
        &self,
        p: &Vec3,
        wake: &Vec3,
        tol2: f64,
        images: &[Reflection],
        unbound: Option<usize>,
        component: Option<i64>,
        row: &mut Row,
    ) -> bool {
        let cored = match (component, &self.cores) {
            (None, _) => None,
            (Some(c), Some(cores)) => Some((c, cores)),
            (Some(_), None) => return false,
        };
        let t = &mut row.terms;
        for a in
            t.r.iter_mut()
                .chain(&mut t.leg)
                .chain([&mut t.len, &mut t.along])
        {
            a.resize(self.nodes(), 0.0);
        }
        for a in row.v.iter_mut().chain(&mut row.image) {
            a.resize(self.positions(), 0.0);
        }
        self.arch.dispatch(Pass {
            chains: self,
            p: *p,
            wake: *wake,
            tol2,
            images,
            unbound: unbound.map(|j| self.position[j]),
            cored,
            row,
        })
    }

    /// Where horseshoe `j`'s velocity is stored in a row.
    #[inline]
    pub fn position(&self, j: usize) -> usize {
        self.position[j]
    }

    /// Where each horseshoe (in lattice order) is stored in a row.
    pub fn all_positions(&self) -> &[usize] {
        &self.position
    }

    /// Number of positions in a row (horseshoes plus the gaps between chains).
    pub fn positions(&self) -> usize {
        self.len2.len()
    }

    /// The normal wash v·n̂ of each position of a filled row, the stretched x component
    /// divided by `beta` first (Prandtl–Glauert), as the scalar kernel's callers form it.
    pub fn normal_wash<'a>(&self, row: &'a mut Row, normal: &Vec3, beta: f64) -> &'a [f64] {
        let m = self.positions();
        row.wash.resize(m, 0.0);
        let Row { v, wash, .. } = row;
        let (vx, vy, vz, out) = (&v[0][..m], &v[1][..m], &v[2][..m], &mut wash[..m]);
        self.arch.dispatch(|| {
            for q in 0..m {
                out[q] = (vx[q] / beta) * normal.x + vy[q] * normal.y + vz[q] * normal.z;
            }
        });
        &row.wash[..m]
    }

    /// Each position's physical velocity of a filled row (its stretched x component divided
    /// by `beta` in place), by component.
    pub fn physical<'a>(&self, row: &'a mut Row, beta: f64) -> [&'a [f64]; 3] {
        let m = self.positions();
        let vx = &mut row.v[0][..m];
        self.arch.dispatch(|| {
            for x in vx.iter_mut() {
                *x /= beta;
            }
        });
        let [vx, vy, vz] = &row.v;
        [&vx[..m], &vy[..m], &vz[..m]]
    }
}

impl Row {
    /// Every position's velocity zero (before [`Row::set`] fills it horseshoe by horseshoe).
    pub fn clear(&mut self, chains: &Chains) {
        for a in &mut self.v {
            a.clear();
            a.resize(chains.positions(), 0.0);
        }
    }

    /// Stores horseshoe `j`'s velocity.
    pub fn set(&mut self, chains: &Chains, j: usize, v: &Vec3) {
        let q = chains.position(j);
        for d in 0..3 {
            self.v[d][q] = v[d];
        }
    }
}

/// One row as a pulp operation: `with_simd` is inlined into pulp's per-instruction-set entry
/// points, so the plain loops it calls are compiled for AVX2 where the processor has it.
struct Pass<'a> {
    chains: &'a Chains,
    p: Vec3,
    wake: Vec3,
    tol2: f64,
    images: &'a [Reflection],
    unbound: Option<usize>,
    /// The point's component and the radii, for the cored kernel.
    cored: Option<(i64, &'a PositionCores)>,
    row: &'a mut Row,
}

impl pulp::WithSimd for Pass<'_> {
    type Output = bool;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> bool {
        let Pass {
            chains,
            p,
            wake,
            tol2,
            images,
            unbound,
            cored,
            row,
        } = self;
        let Some((component, cores)) = cored else {
            return fill_row(&Singular, chains, &p, &wake, tol2, images, unbound, row);
        };
        let rc4 = &mut row.terms.rc4;
        rc4.clear();
        rc4.extend(
            cores
                .component
                .iter()
                .zip(&cores.same4)
                .zip(&cores.other4)
                .map(|((&c, &same), &other)| if c == component { same } else { other }),
        );
        fill_row(&Cored, chains, &p, &wake, tol2, images, unbound, row)
    }
}

/// The steps of a row that differ between the singular and the cored kernel.
trait Kernel {
    /// The node terms at the point `p` (trailing legs along `d`).
    fn node_terms(&self, c: &Chains, p: &Vec3, d: &Vec3, tol2: f64, t: &mut Terms);
    /// Each position's velocity from the node terms.
    fn horseshoes(&self, c: &Chains, tol2: f64, t: &Terms, v: &mut [Vec<f64>; 3]);
    /// Position q's trailing legs alone (its bound leg left out).
    fn trailing(&self, t: &Terms, q: usize, tol2: f64) -> [f64; 3];
}

/// One row, either kernel: the real point's velocities, the bound leg of position `unbound`
/// left out (the scalar kernel's `bound = false`: the principal value of a bound leg at its own
/// midpoint is zero), then each image point's, added with the image's reflection and factor.
/// True if every horseshoe's value is finite.
// The point, the kernel's parameters and the row: the scalar kernel's arguments.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn fill_row<K: Kernel>(
    kernel: &K,
    chains: &Chains,
    p: &Vec3,
    wake: &Vec3,
    tol2: f64,
    images: &[Reflection],
    unbound: Option<usize>,
    row: &mut Row,
) -> bool {
    let Row {
        terms, v, image, ..
    } = row;
    kernel.node_terms(chains, p, wake, tol2, terms);
    kernel.horseshoes(chains, tol2, terms, v);
    if let Some(q) = unbound {
        let legs = kernel.trailing(terms, q, tol2);
        for d in 0..3 {
            v[d][q] = legs[d];
        }
    }
    for reflection in images {
        kernel.node_terms(chains, &reflection.point(p), wake, tol2, terms);
        kernel.horseshoes(chains, tol2, terms, image);
        for d in 0..3 {
            let scale = reflection.diagonal[d];
            for (out, add) in v[d].iter_mut().zip(&image[d]) {
                *out += (scale * add) * reflection.factor;
            }
        }
    }
    all_finite(&chains.valid, v)
}

/// The singular (exact Biot–Savart) kernel.
struct Singular;

impl Kernel for Singular {
    /// r = P − node, |r| and the unit trailing leg's velocity (d × r)/(4π |r|(|r| − d·r)), NaN
    /// where the point is on the leg (ahead of its start), zero on its line behind it.
    #[inline(always)]
    fn node_terms(&self, c: &Chains, p: &Vec3, d: &Vec3, tol2: f64, t: &mut Terms) {
        let f = c.nodes();
        let tol = tol2.sqrt();
        let (xs, ys, zs) = (&c.x[..f], &c.y[..f], &c.z[..f]);
        let [rx, ry, rz] = &mut t.r;
        let [lx, ly, lz] = &mut t.leg;
        let (rx, ry, rz, len) = (&mut rx[..f], &mut ry[..f], &mut rz[..f], &mut t.len[..f]);
        let (lx, ly, lz) = (&mut lx[..f], &mut ly[..f], &mut lz[..f]);
        for q in 0..f {
            let (ax, ay, az) = (p.x - xs[q], p.y - ys[q], p.z - zs[q]);
            let l = (ax * ax + ay * ay + az * az).sqrt();
            let along = d.x * ax + d.y * ay + d.z * az;
            let (cx, cy, cz) = (
                d.y * az - d.z * ay,
                d.z * ax - d.x * az,
                d.x * ay - d.y * ax,
            );
            let c2 = cx * cx + cy * cy + cz * cz;
            let free = FOUR_PI_INV / (l * (l - along));
            let on_line = if along > -tol { f64::NAN } else { 0.0 };
            let factor = if c2 <= tol2 { on_line } else { free };
            rx[q] = ax;
            ry[q] = ay;
            rz[q] = az;
            len[q] = l;
            lx[q] = cx * factor;
            ly[q] = cy * factor;
            lz[q] = cz * factor;
        }
    }

    /// Trailing legs tb − ta plus the bound leg
    /// (r₁ × r₂)(|r₁| + |r₂|)/(4π |r₁||r₂|(|r₁||r₂| + r₁·r₂)); on the bound leg's line, NaN
    /// inside the segment or at an end, zero outside it.
    #[inline(always)]
    fn horseshoes(&self, c: &Chains, tol2: f64, t: &Terms, v: &mut [Vec<f64>; 3]) {
        let m = c.len2.len();
        let [(ax, bx), (ay, by), (az, bz)] = ends3(&t.r, m);
        let (la, lb) = ends(&t.len, m);
        let [(tax, tbx), (tay, tby), (taz, tbz)] = ends3(&t.leg, m);
        let len2 = &c.len2[..m];
        let [vx, vy, vz] = v;
        let (vx, vy, vz) = (&mut vx[..m], &mut vy[..m], &mut vz[..m]);
        for q in 0..m {
            let (x1, y1, z1, l1) = (ax[q], ay[q], az[q], la[q]);
            let (x2, y2, z2, l2) = (bx[q], by[q], bz[q], lb[q]);
            let (cx, cy, cz) = (y1 * z2 - z1 * y2, z1 * x2 - x1 * z2, x1 * y2 - y1 * x2);
            let c2 = cx * cx + cy * cy + cz * cz;
            let dot = x1 * x2 + y1 * y2 + z1 * z2;
            let free = FOUR_PI_INV * (l1 + l2) / (l1 * l2 * (l1 * l2 + dot));
            // Non-short-circuit `|`: no branch in the loop.
            let singular = (dot < 0.0) | (l1 * l1 <= tol2) | (l2 * l2 <= tol2);
            let on_line = if singular { f64::NAN } else { 0.0 };
            let factor = if c2 <= tol2 * len2[q] { on_line } else { free };
            vx[q] = (tbx[q] - tax[q]) + cx * factor;
            vy[q] = (tby[q] - tay[q]) + cy * factor;
            vz[q] = (tbz[q] - taz[q]) + cz * factor;
        }
    }

    #[inline(always)]
    fn trailing(&self, t: &Terms, q: usize, _tol2: f64) -> [f64; 3] {
        [0, 1, 2].map(|d| t.leg[d][q + 1] - t.leg[d][q])
    }
}

/// AVL's cored kernel, each position with its radius (`Terms::rc4`), the images with the same
/// radius (AVL's `VVOR`), as [`super::influence::Field::velocity_at`] with cores.
struct Cored;

impl Kernel for Cored {
    /// r = P − node, |r|, d × r (in `leg`) and d·r.
    #[inline(always)]
    fn node_terms(&self, c: &Chains, p: &Vec3, d: &Vec3, _tol2: f64, t: &mut Terms) {
        let f = c.nodes();
        let (xs, ys, zs) = (&c.x[..f], &c.y[..f], &c.z[..f]);
        let [rx, ry, rz] = &mut t.r;
        let [cx, cy, cz] = &mut t.leg;
        let (rx, ry, rz, len) = (&mut rx[..f], &mut ry[..f], &mut rz[..f], &mut t.len[..f]);
        let (cx, cy, cz, along) = (&mut cx[..f], &mut cy[..f], &mut cz[..f], &mut t.along[..f]);
        for q in 0..f {
            let (ax, ay, az) = (p.x - xs[q], p.y - ys[q], p.z - zs[q]);
            rx[q] = ax;
            ry[q] = ay;
            rz[q] = az;
            len[q] = (ax * ax + ay * ay + az * az).sqrt();
            along[q] = d.x * ax + d.y * ay + d.z * az;
            cx[q] = d.y * az - d.z * ay;
            cy[q] = d.z * ax - d.x * az;
            cz[q] = d.x * ay - d.y * ax;
        }
    }

    /// Cored trailing legs b − a plus the cored bound leg
    /// ([`super::influence::cored_segment`]), each with the position's r_c⁴.
    #[inline(always)]
    fn horseshoes(&self, c: &Chains, tol2: f64, t: &Terms, v: &mut [Vec<f64>; 3]) {
        let m = c.len2.len();
        let [(ax, bx), (ay, by), (az, bz)] = ends3(&t.r, m);
        let (la, lb) = ends(&t.len, m);
        let [(cax, cbx), (cay, cby), (caz, cbz)] = ends3(&t.leg, m);
        let (da, db) = ends(&t.along, m);
        let (len2, rc4) = (&c.len2[..m], &t.rc4[..m]);
        let [vx, vy, vz] = v;
        let (vx, vy, vz) = (&mut vx[..m], &mut vy[..m], &mut vz[..m]);
        for q in 0..m {
            let k = rc4[q];
            let ta = cored_leg([cax[q], cay[q], caz[q]], da[q], la[q], tol2, k);
            let tb = cored_leg([cbx[q], cby[q], cbz[q]], db[q], lb[q], tol2, k);
            let (x1, y1, z1, l1) = (ax[q], ay[q], az[q], la[q]);
            let (x2, y2, z2, l2) = (bx[q], by[q], bz[q], lb[q]);
            let (cx, cy, cz) = (y1 * z2 - z1 * y2, z1 * x2 - x1 * z2, x1 * y2 - y1 * x2);
            let c2 = cx * cx + cy * cy + cz * cz;
            let dot = x1 * x2 + y1 * y2 + z1 * z2;
            let quartic = |l: f64| ((l * l) * (l * l) + k).sqrt().sqrt();
            let t = ((l2 * l2 - dot) / quartic(l2) + (l1 * l1 - dot) / quartic(l1))
                / (c2 * c2 + len2[q] * len2[q] * k).sqrt();
            let none =
                (l1 == 0.0) | (l2 == 0.0) | (c2 == 0.0) | ((k == 0.0) & (c2 <= tol2 * len2[q]));
            let s = if none { 0.0 } else { FOUR_PI_INV * t };
            vx[q] = (tb[0] - ta[0]) + cx * s;
            vy[q] = (tb[1] - ta[1]) + cy * s;
            vz[q] = (tb[2] - ta[2]) + cz * s;
        }
    }

    #[inline(always)]
    fn trailing(&self, t: &Terms, q: usize, tol2: f64) -> [f64; 3] {
        let leg = |n: usize| {
            let cross = [t.leg[0][n], t.leg[1][n], t.leg[2][n]];
            cored_leg(cross, t.along[n], t.len[n], tol2, t.rc4[q])
        };
        let (a, b) = (leg(q), leg(q + 1));
        [b[0] - a[0], b[1] - a[1], b[2] - a[2]]
    }
}

/// AVL's cored trailing leg from a node's d × r, d·r and |r| (`cored_leg` of the scalar
/// kernel): (d × r)(1 + d·r/|r|)/(4π √(h⁴ + r_c⁴)), nothing at the node itself or, without a
/// core, on the leg's line.
#[inline(always)]
fn cored_leg(cross: [f64; 3], along: f64, len: f64, tol2: f64, rc4: f64) -> [f64; 3] {
    let c2 = cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2];
    let s = FOUR_PI_INV * (1.0 + along / len) / (c2 * c2 + rc4).sqrt();
    let none = (len == 0.0) | ((rc4 == 0.0) & (c2 <= tol2));
    let s = if none { 0.0 } else { s };
    [cross[0] * s, cross[1] * s, cross[2] * s]
}

/// A node array's values at the start and at the end of the first `m` positions (nodes q and
/// q + 1 of position q).
#[inline(always)]
fn ends(a: &[f64], m: usize) -> (&[f64], &[f64]) {
    (&a[..m], &a[1..=m])
}

/// [`ends`] of each component.
#[inline(always)]
fn ends3(a: &[Vec<f64>; 3], m: usize) -> [(&[f64], &[f64]); 3] {
    [ends(&a[0], m), ends(&a[1], m), ends(&a[2], m)]
}

/// True if every horseshoe's (valid position's) velocity is finite.
#[inline(always)]
fn all_finite(valid: &[bool], v: &[Vec<f64>; 3]) -> bool {
    let m = valid.len();
    let (vx, vy, vz) = (&v[0][..m], &v[1][..m], &v[2][..m]);
    let mut bad = false;
    for q in 0..m {
        let finite = vx[q].is_finite() & vy[q].is_finite() & vz[q].is_finite();
        bad |= valid[q] & !finite;
    }
    !bad
}

#[cfg(test)]
mod tests {
    use super::super::influence::{Compressibility, Field, Leg, Nodes, Reflection, Scratch};
    use super::*;
    use crate::geometry::{ImagePlane, Images};

    /// A swept, tapered wing of 6 strips × 3 chordwise horseshoes (three spanwise chains, end
    /// points shared as a lattice shares them), panel order strip-major as the lattice's, a
    /// canted fin of 2 × 2 and one lone horseshoe.
    fn horseshoes() -> Vec<(Vec3, Vec3)> {
        let mut ends = Vec::new();
        let corner = |s: usize, c: usize| {
            let y = 0.1 + 0.35 * s as f64;
            let chord = 1.0 - 0.08 * s as f64;
            Vec3::new(0.3 * y + chord * (c as f64 + 0.25) / 3.0, y, 0.05 * y)
        };
        for s in 0..6 {
            for c in 0..3 {
                ends.push((corner(s, c), corner(s + 1, c)));
            }
        }
        let fin = |s: usize, c: usize| {
            let h = 0.3 * s as f64;
            Vec3::new(2.0 + 0.4 * h + 0.2 * c as f64, 0.25 + 0.3 * h, -h)
        };
        for s in 0..2 {
            for c in 0..2 {
                ends.push((fin(s, c), fin(s + 1, c)));
            }
        }
        ends.push((Vec3::new(-0.5, -1.0, 0.2), Vec3::new(-0.45, -0.6, 0.25)));
        ends
    }

    fn field(ends: &[(Vec3, Vec3)], images: &Images) -> Field {
        Field::new(Nodes::new(ends.iter().copied()), Reflection::all(images))
    }

    #[test]
    fn chains_follow_shared_end_points() {
        // Wing: 3 chains of 6; fin: 2 chains of 2; the lone horseshoe: 1 chain. Each chain
        // stores one node more than it has horseshoes.
        let ends = horseshoes();
        let chains = Chains::new(&ends);
        assert_eq!(chains.nodes(), ends.len() + 3 + 2 + 1);
        assert_eq!(chains.positions(), chains.nodes() - 1);
        for (j, (a, b)) in ends.iter().enumerate() {
            let q = chains.position(j);
            assert_eq!(Vec3::new(chains.x[q], chains.y[q], chains.z[q]), *a);
            assert_eq!(
                Vec3::new(chains.x[q + 1], chains.y[q + 1], chains.z[q + 1]),
                *b
            );
            assert!(chains.valid[q]);
        }
        assert_eq!(chains.valid.iter().filter(|v| !**v).count(), 5);
    }

    #[test]
    fn a_closed_ring_of_horseshoes_is_one_chain() {
        // A box wing's loop (every end point shared, no chain start): one chain from the first
        // horseshoe, closed by a repeated node, and the same velocities as the scalar kernel.
        let corners = [
            Vec3::new(0.0, -1.0, 0.0),
            Vec3::new(0.1, 1.0, 0.0),
            Vec3::new(0.2, 1.0, -0.5),
            Vec3::new(0.1, -1.0, -0.5),
        ];
        let ends: Vec<(Vec3, Vec3)> = (0..4).map(|j| (corners[j], corners[(j + 1) % 4])).collect();
        let chains = Chains::new(&ends);
        assert_eq!(chains.nodes(), 5);
        assert_eq!(
            (0..4).map(|j| chains.position(j)).collect::<Vec<_>>(),
            [0, 1, 2, 3]
        );
        let wake = Vec3::new(-1.0, 0.0, 0.0);
        let tol2 = 1e-16;
        let field = field(&ends, &Images::default());
        let p = Vec3::new(0.6, 0.3, -0.2);
        let mut terms = Vec::new();
        field.prepare(&p, &wake, tol2, &mut terms);
        let mut scratch = Scratch::default();
        let v = field
            .at_point(&p, &wake, tol2, 0, None, &mut scratch)
            .physical(Compressibility::new(0.0));
        for j in 0..4 {
            let q = chains.position(j);
            let expect = field.velocity(&terms, j, true, tol2).unwrap();
            assert_eq!(Vec3::new(v[0][q], v[1][q], v[2][q]), expect);
        }
    }

    #[test]
    fn vectorised_rows_equal_the_scalar_kernel() {
        // The same operations in the same order: equal to the last bit, with and without image
        // planes (walls and free surfaces), with a bound leg left out, and at M = 0.6.
        let wake = Vec3::new(-1.0, 0.0, 0.0);
        let tol2 = (1e-7 * 0.35f64).powi(2);
        let ends = horseshoes();
        let configurations = [
            Images::default(),
            Images {
                y: Some(ImagePlane::Wall),
                z: Some(ImagePlane::FreeSurface),
                z_plane: -0.7,
            },
            Images {
                y: None,
                z: Some(ImagePlane::Wall),
                z_plane: 0.9,
            },
        ];
        let points = [
            Vec3::new(0.4, 0.6, 0.1),
            Vec3::new(-1.3, 0.2, -0.4),
            Vec3::new(2.2, 0.4, -0.3),
            Vec3::new(5.0, -2.0, 1.0),
            (ends[7].0 + ends[7].1) * 0.5,
        ];
        let comp = Compressibility::new(0.6);
        let beta = comp.beta;
        let normal = Vec3::new(0.1, -0.2, 0.97);
        for images in &configurations {
            let field = field(&ends, images);
            let all: Vec<usize> = (0..ends.len()).collect();
            let positions = field.positions(&all);
            let mut terms = Vec::new();
            let mut scratch = Scratch::default();
            for (k, p) in points.iter().enumerate() {
                let unbound = (k == 4).then_some(7);
                field.prepare(p, &wake, tol2, &mut terms);
                let mut row = Row::default();
                let regular = Chains::new(&ends).velocities(
                    p,
                    &wake,
                    tol2,
                    &Reflection::all(images),
                    unbound,
                    None,
                    &mut row,
                );
                assert!(regular, "{images:?}: point {k} is regular");
                let here = field.at_point(p, &wake, tol2, 0, unbound, &mut scratch);
                assert_eq!(here.singular(), None);
                let wash = here.normal_wash(&normal, comp);
                for (j, &q) in positions.iter().enumerate() {
                    let v = field.velocity(&terms, j, unbound != Some(j), tol2).unwrap();
                    assert_eq!(
                        Vec3::new(row.v[0][q], row.v[1][q], row.v[2][q]),
                        v,
                        "{images:?}: point {k}, horseshoe {j}"
                    );
                    let scalar = Vec3::new(v.x / beta, v.y, v.z).dot(&normal);
                    assert_eq!(wash[q], scalar, "{images:?}: point {k}, horseshoe {j}");
                }
            }
        }
    }

    #[test]
    fn vectorised_cored_rows_equal_the_scalar_cored_kernel() {
        // AVL's core (radii by component, as `Cores::avl` makes them) and its core-off variant
        // (zero radius between components): bit-identical to `Field::velocity_at`, also at a
        // node, on a trailing leg's line and on a bound leg (where the cored kernel is regular),
        // with images.
        let wake = Vec3::new(-1.0, 0.0, 0.0);
        let tol2 = (1e-7 * 0.35f64).powi(2);
        let ends = horseshoes();
        let component: Vec<i64> = (0..ends.len())
            .map(|j| match j {
                0..18 => 1,
                18..22 => 2,
                _ => 3,
            })
            .collect();
        let dsyz: Vec<f64> = ends
            .iter()
            .map(|(a, b)| (b.y - a.y).hypot(b.z - a.z))
            .collect();
        let images = Images {
            y: None,
            z: Some(ImagePlane::Wall),
            z_plane: 0.9,
        };
        for width_fraction in [2.0, 0.0] {
            let cores = Cores {
                component: component.clone(),
                same4: dsyz.iter().map(|d| (1e-4 * d).powi(4)).collect(),
                other4: dsyz.iter().map(|d| (width_fraction * d).powi(4)).collect(),
            };
            for images in [Images::default(), images] {
                let field = field(&ends, &images).with_cores(cores.clone());
                let positions = field.all_positions();
                let points = [
                    (Vec3::new(0.4, 0.6, 0.1), 3, None),
                    (Vec3::new(2.2, 0.4, -0.3), 19, None),
                    (ends[4].1, 4, None),
                    (ends[4].1 + wake * 0.8, 4, None),
                    ((ends[4].0 + ends[4].1) * 0.5, 0, None),
                    ((ends[7].0 + ends[7].1) * 0.5, 7, Some(7)),
                ];
                let (mut terms, mut scratch) = (Vec::new(), Scratch::default());
                let mut chains = Chains::new(&ends);
                chains.set_cores(&cores);
                let reflections = Reflection::all(&images);
                for (k, (p, at, unbound)) in points.into_iter().enumerate() {
                    // The vectorised pass itself is regular here (no scalar fallback).
                    let mut row = Row::default();
                    let c = Some(component[at]);
                    assert!(chains.velocities(&p, &wake, tol2, &reflections, unbound, c, &mut row));
                    field.prepare(&p, &wake, tol2, &mut terms);
                    let here = field.at_point(&p, &wake, tol2, at, unbound, &mut scratch);
                    assert_eq!(here.singular(), None);
                    let v = here.physical(Compressibility::new(0.0));
                    for (j, &q) in positions.iter().enumerate() {
                        let bound = unbound != Some(j);
                        let expect = field.velocity_at(&terms, at, j, bound, tol2).unwrap();
                        assert_eq!(
                            Vec3::new(v[0][q], v[1][q], v[2][q]),
                            expect,
                            "VRCOREW {width_fraction}, {images:?}: point {k}, horseshoe {j}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn points_on_a_vortex_leg_are_the_scalar_kernels_cases() {
        // On a trailing leg (behind a node) and on another horseshoe's bound leg: the row is
        // not finite, `at_point` takes the scalar kernel and reports the first horseshoe hit;
        // every other value is the scalar kernel's.
        let wake = Vec3::new(-1.0, 0.0, 0.0);
        let tol2 = (1e-7 * 0.35f64).powi(2);
        let ends = horseshoes();
        let field = field(&ends, &Images::default());
        let positions = field.all_positions();
        let on_trailing = ends[4].1 + wake * 0.8;
        let on_bound = (ends[4].0 + ends[4].1) * 0.5;
        let mut terms = Vec::new();
        let mut scratch = Scratch::default();
        for (p, leg) in [(on_trailing, Leg::Trailing), (on_bound, Leg::Bound)] {
            let mut row = Row::default();
            let chains = Chains::new(&ends);
            assert!(!chains.velocities(&p, &wake, tol2, &[], None, None, &mut row));
            let here = field.at_point(&p, &wake, tol2, 0, None, &mut scratch);
            let (j, hit) = here.singular().expect("on a leg");
            assert_eq!(hit, leg);
            field.prepare(&p, &wake, tol2, &mut terms);
            assert_eq!(field.velocity(&terms, j, true, tol2), Err(leg));
            let v = here.physical(Compressibility::new(0.0));
            for (k, &q) in positions.iter().enumerate() {
                let expect = field.velocity(&terms, k, true, tol2).unwrap_or_default();
                assert_eq!(
                    Vec3::new(v[0][q], v[1][q], v[2][q]),
                    expect,
                    "horseshoe {k}"
                );
            }
        }
        // The same bound-leg midpoint as that horseshoe's own force point: regular.
        let here = field.at_point(&on_bound, &wake, tol2, 4, Some(4), &mut scratch);
        assert_eq!(here.singular(), None);
    }
}
