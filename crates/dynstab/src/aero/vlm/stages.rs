//! The stages of a steady lattice analysis, with the data passed between them explicit:
//!
//! ```text
//! Setup::new ─→ assemble ─→ factor ─→ right_hand_sides ─→ solve ─→ loads ─→ induced_drag
//!  (condition)   (A, or its     (LU)     (b for unit states   (Γ)    (Kutta–    (Trefftz
//!                 halves)                 and controls)              Joukowski)  plane)
//! ```
//!
//! An unsteady solver reuses [`assemble`] and [`factor`] once per lattice shape and calls
//! [`solve`] with a new right-hand side each step (Katz & Plotkin, *Low-Speed Aerodynamics*,
//! 2nd ed., 2001, ch. 13: the influence matrix of a rigid lattice does not change in time,
//! only the wake and the kinematic right-hand side do).

use super::influence::Compressibility;
use super::{Condition, Options, Wake, forces, solve as system};
use crate::geometry::Reference;
use crate::geometry::lattice::{Lattice, Vec3};
use crate::{Error, Result};

/// Everything the stages share about the lattice at one condition.
pub(crate) struct Setup {
    /// Vortices (unknowns).
    pub n: usize,
    /// Right-hand sides: u, v, w, p, q, r and one per control.
    pub k: usize,
    /// Prandtl–Glauert compressibility at the condition's Mach number.
    pub comp: Compressibility,
    /// Unit direction of the trailing legs, body axes.
    pub wake: Vec3,
    /// Moment reference point, body axes.
    pub r_ref: Vec3,
    /// Body velocity through the air at V = 1: (u, v, w) = (cos α cos β, sin β, sin α cos β).
    pub d0: Vec3,
    /// No-wake strips (first panel, last panel): their last chordwise equation becomes
    /// Σ Γ(strip) = 0.
    pub constrained: Vec<(usize, usize)>,
    /// The vortex kernel ([`Options::vortex_core`]).
    pub core: super::VortexCore,
    /// The slender bodies' source/doublet lines (`body.rs`), when the lattice has bodies.
    pub bodies: Option<super::body::BodyFlow>,
}

/// The influence matrix: whole, or split into the symmetric and antisymmetric halves of a
/// mirror-symmetric lattice. Stored transposed (one column per equation).
pub(crate) enum Assembled {
    /// The n × n matrix.
    Full(Vec<f64>),
    /// The halves and their P × P and Q × Q matrices.
    Half(system::Halves, Vec<f64>, Vec<f64>),
}

/// The factored system.
pub(crate) enum Factored {
    /// LU of the full matrix.
    Full(system::Factored),
    /// The halves, LU of the symmetric half (absent when it is empty), LU of the antisymmetric
    /// half.
    Half(system::Halves, Option<system::Factored>, system::Factored),
}

/// Circulations for every right-hand side (n × k, column-major), with the half solutions of a
/// mirror-symmetric system kept for the half-cost bound-leg velocities.
pub(crate) struct Solution<'s> {
    /// Γ per panel for each right-hand side column.
    pub gamma: Vec<f64>,
    /// The halves and the symmetric (P × k) and antisymmetric (Q × k) solutions.
    pub halves: Option<(&'s system::Halves, Vec<f64>, Vec<f64>)>,
}

/// Kutta–Joukowski loads at the condition and their derivatives per unit state.
pub(crate) struct Loads {
    /// Γ at the condition.
    pub gamma0: Vec<f64>,
    /// Force at the condition (ρ = V = 1), body axes.
    pub force: Vec3,
    /// Moment about the reference point.
    pub moment: Vec3,
    /// ∂F/∂s per unit state.
    pub d_force: Vec<Vec3>,
    /// ∂M/∂s per unit state.
    pub d_moment: Vec<Vec3>,
    /// Kutta–Joukowski force of each strip (empty unless some strip has a profile polar: the
    /// strip's lift coefficient enters its profile drag).
    pub strip_force: Vec<Vec3>,
    /// ∂(strip force)/∂s, `strip_d_force[strip * k + s]` (empty with `strip_force`).
    pub strip_d_force: Vec<Vec3>,
    /// Kutta–Joukowski force of every strip at the condition, NOLOAD surfaces included (the
    /// strips' near-field loads, AVL's `SFFORC`).
    pub strip_near: Vec<Vec3>,
}

/// Checks the condition is one the steady Prandtl–Glauert lattice can analyse.
pub(crate) fn check_condition(condition: &Condition) -> Result<()> {
    for (name, v) in [("alpha", condition.alpha), ("beta", condition.beta)] {
        if !v.is_finite() || v.abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(Error::InvalidInput(format!(
                "{name} must be a finite angle within ±90°, got {} rad",
                v
            )));
        }
    }
    if !(condition.mach.is_finite() && (0.0..1.0).contains(&condition.mach)) {
        return Err(Error::Physics(format!(
            "Mach {} is outside the subsonic range [0, 1) of the Prandtl–Glauert vortex lattice",
            condition.mach
        )));
    }
    Ok(())
}

impl Setup {
    /// The shared data for `lattice` at `condition`.
    pub fn new(
        lattice: &Lattice,
        reference: &Reference,
        condition: &Condition,
        options: &Options,
    ) -> Setup {
        let Wake::Fixed { direction } = options.wake;
        let (ca, sa) = (condition.alpha.cos(), condition.alpha.sin());
        let (cb, sb) = (condition.beta.cos(), condition.beta.sin());
        let constrained = lattice
            .surfaces
            .iter()
            .filter(|s| s.no_wake)
            .flat_map(|surf| &lattice.strips[surf.first_strip..surf.first_strip + surf.n_strips])
            .map(|st| (st.first_panel, st.first_panel + st.n_panels - 1))
            .collect();
        let r_ref = Vec3::new(reference.point[0], reference.point[1], reference.point[2]);
        let comp = Compressibility::new(condition.mach);
        let bodies = super::body::BodyFlow::new(lattice, &r_ref, comp.beta, &options.rates);
        Setup {
            bodies,
            n: lattice.len(),
            k: 6 + lattice.controls.len(),
            comp,
            wake: Vec3::new(direction[0], direction[1], direction[2]).normalize(),
            r_ref,
            d0: Vec3::new(ca * cb, sb, sa * cb),
            constrained,
            core: options.vortex_core,
        }
    }
}

/// Refuses a panel lying in a wall image plane y = 0 with its normal across it (a centre-line
/// fin with AVL's iYsym = 1): its image coincides with it and cancels its normal wash, so its
/// equation is empty and the system singular. By symmetry such a surface carries no load.
fn check_wall_plane(lattice: &Lattice) -> Result<()> {
    if lattice.images.y != Some(crate::geometry::ImagePlane::Wall) {
        return Ok(());
    }
    let tol = 1e-9 * lattice.typical_width;
    let in_plane = lattice
        .panels
        .iter()
        .find(|p| p.a.y.abs() <= tol && p.b.y.abs() <= tol && p.control_point.y.abs() <= tol);
    match in_plane {
        Some(p) => Err(Error::InvalidInput(format!(
            "surface '{}' lies in the wall plane y = 0 of iYsym = 1: its mirror image coincides \
             with it (a surface there carries no load by symmetry and makes the system singular); \
             remove it, or use iYsym = 0 with YDUPLICATE on the other surfaces",
            lattice.surfaces[lattice.strips[p.strip].surface].name
        ))),
        None => Ok(()),
    }
}

/// Assemble: the influence matrix (or its halves when the lattice is mirror-symmetric and
/// `options.no_symmetry` is off), after checking it fits in memory.
pub(crate) fn assemble(lattice: &Lattice, setup: &Setup, options: &Options) -> Result<Assembled> {
    check_wall_plane(lattice)?;
    let n = setup.n;
    let halves = if options.no_symmetry {
        None
    } else {
        system::Halves::new(lattice)
    };
    let matrix_entries = match &halves {
        Some(h) => h.reps.len().pow(2) + (h.reps.len() + h.selfs.len()).pow(2),
        None => n * n,
    };
    system::check_memory(
        n as u128,
        setup.k,
        matrix_entries as u128,
        options.memory_limit,
    )?;
    system::check_cpu(n as u128, matrix_entries as u128, options.cpu_limit_s)?;
    match halves {
        None => {
            let mut a = system::try_zeroed(n * n, "influence matrix")?;
            system::influence_matrix(lattice, &setup.wake, setup.comp, setup.core, &mut a)?;
            // Aᵀ is stored: equation `row` is column `row`.
            for &(first, row) in &setup.constrained {
                for j in 0..n {
                    a[row * n + j] = if (first..=row).contains(&j) { 1.0 } else { 0.0 };
                }
            }
            Ok(Assembled::Full(a))
        }
        Some(h) => {
            let (sym, anti) = system::half_systems(
                lattice,
                &h,
                &setup.wake,
                setup.comp,
                setup.core,
                &setup.constrained,
            )?;
            Ok(Assembled::Half(h, sym, anti))
        }
    }
}

/// Factor: LU of the assembled matrix (`threads` as in [`Options::threads`]). The two halves
/// are independent: with more than one thread they are factored side by side, each
/// sequentially (a better use of a few cores than splitting each LU).
pub(crate) fn factor(assembled: Assembled, n: usize, threads: usize) -> Result<Factored> {
    match assembled {
        Assembled::Full(a) => Ok(Factored::Full(system::Factored::new(a, n, threads, true)?)),
        Assembled::Half(h, sym, anti) => {
            let p = h.reps.len();
            let q = p + h.selfs.len();
            let factor_sym = |threads| {
                (p > 0)
                    .then(|| system::Factored::new(sym, p, threads, true))
                    .transpose()
            };
            let (fs, fa) = if threads == 1 {
                (factor_sym(1)?, system::Factored::new(anti, q, 1, true)?)
            } else {
                let (fs, fa) =
                    rayon::join(|| factor_sym(1), || system::Factored::new(anti, q, 1, true));
                (fs?, fa?)
            };
            Ok(Factored::Half(h, fs, fa))
        }
    }
}

impl Factored {
    /// Sizes of the systems factored: `[n]`, or `[P, P + F]` for the halves.
    pub fn sizes(&self, n: usize) -> Vec<usize> {
        match self {
            Factored::Full(_) => vec![n],
            Factored::Half(h, _, _) => vec![h.reps.len(), h.reps.len() + h.selfs.len()],
        }
    }
}

/// Right-hand sides b = −V_rel·n for unit u, v, w, p, q, r and each control (n × k,
/// column-major), zero on the no-wake constraint rows. The air velocity relative to a body
/// point is V_rel = −(u, v, w) − ω × (r − r_ref); a control enters through the linearised
/// tangency with the deflected normal, b = −V_rel(α, β)·∂n/∂δ.
pub(crate) fn right_hand_sides(
    lattice: &Lattice,
    setup: &Setup,
    options: &Options,
) -> Result<Vec<f64>> {
    let (n, k) = (setup.n, setup.k);
    let mut g = system::try_zeroed(n * k, "right-hand sides")?;
    for (i, p) in lattice.panels.iter().enumerate() {
        // AVL's NOALBE (LVALBE false): the control point sees neither the free stream nor the
        // rotation, so every right-hand side, deflections included, is zero (asetup.f GUCALC,
        // GDCALC); only the lattice's induced velocities drive the surface.
        if lattice.surfaces[lattice.strips[p.strip].surface].no_albe {
            continue;
        }
        for c in 0..3 {
            g[c * n + i] = p.normal[c];
            g[(3 + c) * n + i] = -options
                .rates
                .velocity(c, &p.control_point, &setup.r_ref)
                .dot(&p.normal);
        }
        for eff in &p.controls {
            g[(6 + eff.control) * n + i] += setup.d0.dot(&eff.d_normal);
        }
    }
    if let Some(b) = &setup.bodies {
        b.add_to_rhs(lattice, &setup.d0, &mut g, n);
    }
    for &(_, row) in &setup.constrained {
        for c in 0..k {
            g[c * n + row] = 0.0;
        }
    }
    Ok(g)
}

/// Solve: circulations for the `k` right-hand sides `rhs` (n × k, column-major), which it
/// consumes.
pub(crate) fn solve(factored: &Factored, mut rhs: Vec<f64>, n: usize, k: usize) -> Solution<'_> {
    match factored {
        Factored::Full(lu) => {
            lu.solve(&mut rhs, k);
            Solution {
                gamma: rhs,
                halves: None,
            }
        }
        Factored::Half(h, fs, fa) => {
            let (mut bs, mut ba) = system::split_rhs(h, &rhs, n, k);
            if let Some(fs) = fs {
                fs.solve(&mut bs, k);
            }
            fa.solve(&mut ba, k);
            system::join_solutions(h, &bs, &ba, &mut rhs, n, k);
            Solution {
                gamma: rhs,
                halves: Some((h, bs, ba)),
            }
        }
    }
}

/// Loads: Kutta–Joukowski on the bound legs, F = Γ (V_loc × l) with V_loc = V_rel + induced
/// velocity, and dF/ds per unit state by the product rule (Katz & Plotkin, ch. 12).
/// Surfaces marked no-load carry none.
pub(crate) fn loads(
    lattice: &Lattice,
    setup: &Setup,
    solution: &Solution<'_>,
    options: &Options,
) -> Loads {
    let (n, k) = (setup.n, setup.k);
    let g = &solution.gamma;
    let s0 = [setup.d0.x, setup.d0.y, setup.d0.z];
    let gamma0: Vec<f64> = (0..n)
        .map(|i| (0..3).map(|c| s0[c] * g[c * n + i]).sum())
        .collect();
    let mut ub = match &solution.halves {
        Some((h, bs, ba)) => {
            let (wake, comp) = (&setup.wake, setup.comp);
            forces::bound_velocities_symmetric(lattice, h, wake, comp, setup.core, bs, ba, k)
        }
        None => forces::bound_velocities(lattice, &setup.wake, setup.comp, setup.core, g, k),
    };
    if let Some(b) = &setup.bodies {
        b.add_to_bound_velocities(lattice, &mut ub, k);
    }
    let by_strip = lattice.strips.iter().any(|s| s.polar.is_some());
    let n_strips = if by_strip { lattice.strips.len() } else { 0 };
    let mut out = Loads {
        gamma0,
        force: Vec3::zeros(),
        moment: Vec3::zeros(),
        d_force: vec![Vec3::zeros(); k],
        d_moment: vec![Vec3::zeros(); k],
        strip_force: vec![Vec3::zeros(); n_strips],
        strip_d_force: vec![Vec3::zeros(); n_strips * k],
        strip_near: vec![Vec3::zeros(); lattice.strips.len()],
    };
    for (j, p) in lattice.panels.iter().enumerate() {
        let surf = &lattice.surfaces[lattice.strips[p.strip].surface];
        let mid = p.force_point;
        let arm = mid - setup.r_ref;
        let l = p.b - p.a;
        // V_rel for each unit state at the midpoint.
        let vrel = |c: usize| -> Vec3 {
            if c < 3 {
                let mut e = Vec3::zeros();
                e[c] = -1.0;
                e
            } else if c < 6 {
                options.rates.velocity(c - 3, &mid, &setup.r_ref)
            } else {
                Vec3::zeros()
            }
        };
        let mut vloc = Vec3::zeros();
        for c in 0..3 {
            vloc += (vrel(c) + ub[j * k + c]) * s0[c];
        }
        let vxl = vloc.cross(&l);
        let fj = vxl * out.gamma0[j];
        out.strip_near[p.strip] += fj;
        if surf.no_load {
            continue;
        }
        out.force += fj;
        out.moment += arm.cross(&fj);
        if by_strip {
            out.strip_force[p.strip] += fj;
        }
        for c in 0..k {
            let dfj = vxl * g[c * n + j] + (vrel(c) + ub[j * k + c]).cross(&l) * out.gamma0[j];
            out.d_force[c] += dfj;
            out.d_moment[c] += arm.cross(&dfj);
            if by_strip {
                out.strip_d_force[p.strip * k + c] += dfj;
            }
        }
    }
    y_wall_totals(lattice, &mut out.force, &mut out.moment);
    for (f, m) in out.d_force.iter_mut().zip(&mut out.d_moment) {
        y_wall_totals(lattice, f, m);
    }
    out
}

/// The whole configuration's load from the real half's when the lattice has a wall image in
/// y = 0 (AVL's iYsym = 1): force x and z and moment y doubled, side force, rolling and yawing
/// moment zero — AVL's rule for the totals and every derivative (`AERO` in `aero.f`, `TPFORC`
/// in `atpforc.f`, Drela & Youngren, AVL 3.x). Unchanged for any other image planes (AVL reports
/// the real surfaces' loads then). Returns the factor for the drag (2 or 1).
pub(crate) fn y_wall_totals(lattice: &Lattice, force: &mut Vec3, moment: &mut Vec3) -> f64 {
    if lattice.images.y != Some(crate::geometry::ImagePlane::Wall) {
        return 1.0;
    }
    *force = Vec3::new(2.0 * force.x, 0.0, 2.0 * force.z);
    *moment = Vec3::new(0.0, 2.0 * moment.y, 0.0);
    2.0
}

/// Trefftz-plane induced drag at the condition and its derivative per unit state (the drag is
/// a quadratic form D(Γ), so ∂D/∂s_c = ½(D(Γ_c, Γ₀) + D(Γ₀, Γ_c))), ρ = V = 1.
pub(crate) fn induced_drag(
    lattice: &Lattice,
    trefftz: &forces::Trefftz,
    solution: &Solution<'_>,
    gamma0: &[f64],
    k: usize,
) -> (f64, Vec<f64>) {
    let n = gamma0.len();
    let sg0 = trefftz.strip_gamma(lattice, gamma0);
    let w0 = trefftz.normal_wash(&sg0);
    let drag0 = 0.5 * trefftz.loaded_sum(&sg0, &w0);
    // A wall image in y = 0: the whole configuration's drag, twice the half's (AVL's TPFORC).
    let wall = y_wall_totals(lattice, &mut Vec3::zeros(), &mut Vec3::zeros());
    let d_drag = (0..k)
        .map(|c| {
            let sgc = trefftz.strip_gamma(lattice, &solution.gamma[c * n..(c + 1) * n]);
            let wc = trefftz.normal_wash(&sgc);
            0.5 * wall * (trefftz.loaded_sum(&sgc, &w0) + trefftz.loaded_sum(&sg0, &wc))
        })
        .collect();
    (wall * drag0, d_drag)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Geometry;

    /// The stages as an unsteady solver would use them: assemble and factor once, then solve
    /// one new right-hand side at a time. Each single-column solve must reproduce the matching
    /// column of the all-at-once solve (the same LU, so to rounding: 1e-12 relative), for the
    /// full system and for the symmetric halves, and satisfy A Γ = b on the full matrix.
    #[test]
    fn factored_system_is_reused_for_new_right_hand_sides() {
        let g = Geometry::load("uav").expect("built-in geometry");
        let lattice = Lattice::build(&g).expect("lattice");
        let condition = Condition {
            alpha: 0.05,
            beta: 0.02,
            mach: 0.0,
        };
        for no_symmetry in [false, true] {
            let options = Options {
                no_symmetry,
                ..Options::default()
            };
            let setup = Setup::new(&lattice, &g.reference, &condition, &options);
            let (n, k) = (setup.n, setup.k);
            let factored =
                factor(assemble(&lattice, &setup, &options).unwrap(), n, 1).expect("factor");
            let rhs = right_hand_sides(&lattice, &setup, &options).unwrap();
            let all = solve(&factored, rhs.clone(), n, k).gamma;
            let scale = all.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for c in [2, 4, k - 1] {
                let one = solve(&factored, rhs[c * n..(c + 1) * n].to_vec(), n, 1).gamma;
                for i in 0..n {
                    assert!(
                        (one[i] - all[c * n + i]).abs() <= 1e-12 * scale,
                        "no_symmetry {no_symmetry}, column {c}, panel {i}"
                    );
                }
            }
            if no_symmetry {
                // Residual of the full system for the w column (Aᵀ stored: row i is column i).
                let Assembled::Full(a) = assemble(&lattice, &setup, &options).unwrap() else {
                    panic!("no_symmetry assembles the full matrix");
                };
                let gamma = &all[2 * n..3 * n];
                // Backward-stable LU: the residual is rounding of the sum Σ|a_ij γ_j|.
                for i in 0..n {
                    let lhs: f64 = (0..n).map(|j| a[i * n + j] * gamma[j]).sum();
                    let size: f64 = (0..n).map(|j| (a[i * n + j] * gamma[j]).abs()).sum();
                    assert!(
                        (lhs - rhs[2 * n + i]).abs() <= 1e-11 * (size + 1.0),
                        "equation {i}"
                    );
                }
            }
        }
    }
}
