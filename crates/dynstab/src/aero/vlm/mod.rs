//! Steady vortex-lattice method: static, rate and control derivatives of a whole aircraft.
//!
//! Horseshoe vortices on the [`Lattice`] (bound leg on each panel's quarter-chord line, control
//! point at three quarters, trailing legs to infinity along the body x axis, as in AVL); flow
//! tangency at every control point gives one dense system A Γ = b. A is factored once (faer LU)
//! and solved for the unit perturbations u, v, w, p, q, r and every control. Forces come from
//! Kutta–Joukowski on the bound legs (ρ Γ V × l with the local velocity including all induced
//! velocities), induced drag from the Trefftz plane, compressibility by Prandtl–Glauert.
//! Everything runs at V = 1, ρ = 1: the results are coefficients.
//!
//! | module | what |
//! |---|---|
//! | [`influence`] | Biot–Savart kernels for arbitrary segments, Prandtl–Glauert stretch |
//! | [`solve`] | influence matrix, memory check, LU and solves |
//! | [`forces`] | bound-leg velocities, Trefftz-plane drag |
//! | [`table`] | derivative names, stability/body axes, aircraft-file derivatives |
//!
//! The wake is separate data ([`Wake`]): the steady solver uses straight semi-infinite legs; an
//! unsteady solver can move the lattice with a [`crate::geometry::Pose`] and shed panels.

pub mod forces;
pub mod influence;
pub mod solve;
pub mod table;

use std::collections::BTreeMap;
use std::time::Instant;

use crate::geometry::lattice::{Lattice, Vec3};
use crate::geometry::{Geometry, Reference};
use crate::{Error, Result};

use influence::Compressibility;
pub use table::{DerivativeTable, control_suffix};

/// The wake model of a steady solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Wake {
    /// Straight semi-infinite trailing legs along the unit direction (body axes).
    Fixed {
        /// Direction the trailing legs run (aft: −x̂ for the classical horseshoe).
        direction: [f64; 3],
    },
}

impl Default for Wake {
    fn default() -> Self {
        Wake::Fixed {
            direction: [-1.0, 0.0, 0.0],
        }
    }
}

/// The flight condition of an analysis.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Condition {
    /// Angle of attack, rad.
    pub alpha: f64,
    /// Sideslip, rad.
    pub beta: f64,
    /// Mach number (Prandtl–Glauert), 0 ≤ M < 1.
    pub mach: f64,
}

/// Solver options.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Options {
    /// Threads for the LU (0: all rayon threads, 1: sequential).
    pub threads: usize,
    /// Memory the solver may use, bytes (`None`: what the system reports available).
    pub memory_limit: Option<u128>,
    /// Wake model.
    pub wake: Wake,
    /// How the air velocity due to body rotation is formed.
    pub rates: RateModel,
    /// Solve the full system even when the lattice is mirror-symmetric (by default a
    /// symmetric lattice is solved as a symmetric and an antisymmetric half system).
    pub no_symmetry: bool,
}

/// The air velocity that a body rotation rate ω produces at a body point r.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum RateModel {
    /// V = −ω × (r − r_ref): the rigid-body kinematics.
    #[default]
    CrossProduct,
    /// V = −(R(+ε)r − R(−ε)r)/(2ε): the central difference of actually rotating the whole
    /// lattice by ±ε about the reference point with [`crate::geometry::Pose`]. Equal to the cross
    /// product to O(ε²); used to check it.
    FiniteRotation {
        /// Rotation angle ε, rad.
        angle: f64,
    },
}

impl RateModel {
    /// Air velocity relative to the body point `r` for a unit rate about body `axis` (0, 1, 2).
    fn velocity(&self, axis: usize, r: &Vec3, r_ref: &Vec3) -> Vec3 {
        let mut e = Vec3::zeros();
        e[axis] = 1.0;
        match *self {
            RateModel::CrossProduct => -e.cross(&(r - r_ref)),
            RateModel::FiniteRotation { angle } => {
                let plus = crate::geometry::Pose::rotation_about(*r_ref, e, angle);
                let minus = crate::geometry::Pose::rotation_about(*r_ref, e, -angle);
                -(plus.point(r) - minus.point(r)) / (2.0 * angle)
            }
        }
    }
}

/// Wall-clock time of each stage, seconds.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Timing {
    /// Influence-matrix build.
    pub influence: f64,
    /// LU factorisation.
    pub lu: f64,
    /// Right-hand sides and triangular solves.
    pub solves: f64,
    /// Induced velocities at the bound legs, forces, Trefftz plane, table.
    pub forces: f64,
}

/// Total coefficients at the condition. CL, CD in stability axes, CY along body y, moments
/// about body axes at the reference point (docs/conventions.md).
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Totals {
    /// Lift coefficient.
    pub CL: f64,
    /// Induced drag (Trefftz plane).
    pub CDi: f64,
    /// Side force coefficient.
    pub CY: f64,
    /// Rolling moment (b), right wing down positive.
    pub Cl: f64,
    /// Pitching moment (c), nose up positive.
    pub Cm: f64,
    /// Yawing moment (b), nose right positive.
    pub Cn: f64,
}

/// Spanwise loading of one strip.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StripLoad {
    /// Surface name.
    pub surface: String,
    /// Strip mid-span y, body axes, m.
    pub y: f64,
    /// Strip mid-span z, body axes, m.
    pub z: f64,
    /// Strip chord, m.
    pub chord: f64,
    /// Section lift coefficient times chord over reference chord, c·cl/c_ref = 2Γ/(V c_ref).
    pub c_cl_over_cref: f64,
    /// Section lift coefficient cl = 2Γ/(V c).
    pub cl: f64,
}

/// Everything an analysis returns.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The condition analysed.
    pub condition: Condition,
    /// Reference values used.
    pub reference: Reference,
    /// Number of vortices (unknowns).
    pub n_vortices: usize,
    /// Sizes of the linear systems factored: `[n]`, or `[P, P + F]` for the symmetric and
    /// antisymmetric halves of a mirror-symmetric lattice.
    pub system_sizes: Vec<usize>,
    /// Totals at the condition.
    pub totals: Totals,
    /// Profile drag from the geometry (CDp).
    pub cd_profile: f64,
    /// Derivatives in stability axes.
    pub stability_axes: DerivativeTable,
    /// Derivatives in body axes.
    pub body_axes: DerivativeTable,
    /// Neutral point x, body axes, m.
    pub neutral_point_x: f64,
    /// Static margin (x_ref − x_np)/c = −Cm_alpha/CL_alpha.
    pub static_margin: f64,
    /// Span efficiency of the lift-slope loading, e = CL_α²/(π AR ∂²CDi/∂α² / 2).
    pub span_efficiency: f64,
    /// Spanwise loading.
    pub span_loading: Vec<StripLoad>,
    /// Stage timings.
    pub timing: Timing,
    /// Remarks (sign mappings of controls, inputs not applied).
    pub notes: Vec<String>,
}

/// Analyses a geometry at a condition.
pub fn analyse(geometry: &Geometry, condition: &Condition, options: &Options) -> Result<Analysis> {
    geometry.validate()?;
    // Refuse an impossible lattice before building it: even the symmetric halves need
    // about n²/2 coefficients (the exact check follows once the lattice is known).
    let n = geometry.vortex_count();
    let mut names: Vec<&str> = geometry
        .surfaces
        .iter()
        .flat_map(|s| &s.sections)
        .flat_map(|s| &s.controls)
        .map(|c| c.name.as_str())
        .collect();
    names.sort_unstable();
    names.dedup();
    solve::check_memory(
        n,
        6 + names.len(),
        (n / 2).saturating_mul(n),
        options.memory_limit,
    )?;
    let lattice = Lattice::build(geometry)?;
    let mut a = analyse_lattice(
        &lattice,
        &geometry.reference,
        geometry.cd_profile,
        condition,
        options,
    )?;
    let mut notes = geometry.notes.clone();
    notes.append(&mut a.notes);
    a.notes = notes;
    Ok(a)
}

fn cross(a: &Vec3, b: &Vec3) -> Vec3 {
    a.cross(b)
}

/// Analyses an already built lattice.
pub fn analyse_lattice(
    lattice: &Lattice,
    reference: &Reference,
    cd_profile: f64,
    condition: &Condition,
    options: &Options,
) -> Result<Analysis> {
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
    let n = lattice.len();
    let nc = lattice.controls.len();
    let k = 6 + nc;
    let comp = Compressibility::new(condition.mach);
    let Wake::Fixed { direction } = options.wake;
    let wake = Vec3::new(direction[0], direction[1], direction[2]).normalize();
    let r_ref = Vec3::new(reference.point[0], reference.point[1], reference.point[2]);
    let (ca, sa) = (condition.alpha.cos(), condition.alpha.sin());
    let (cb, sb) = (condition.beta.cos(), condition.beta.sin());
    // Body velocity through the air at V = 1: (u, v, w) = (cos α cos β, sin β, sin α cos β).
    let d0 = Vec3::new(ca * cb, sb, sa * cb);

    let t0 = Instant::now();
    // No-wake strips: their last chordwise equation becomes Σ Γ(strip) = 0.
    let constrained: Vec<(usize, usize)> = lattice
        .surfaces
        .iter()
        .filter(|s| s.no_wake)
        .flat_map(|surf| &lattice.strips[surf.first_strip..surf.first_strip + surf.n_strips])
        .map(|st| (st.first_panel, st.first_panel + st.n_panels - 1))
        .collect();
    let halves = if options.no_symmetry {
        None
    } else {
        solve::Halves::new(lattice)
    };
    let matrix_entries = match &halves {
        Some(h) => h.reps.len().pow(2) + (h.reps.len() + h.selfs.len()).pow(2),
        None => n * n,
    };
    solve::check_memory(n, k, matrix_entries, options.memory_limit)?;
    enum System {
        Full(solve::Factored),
        Half(solve::Halves, Option<solve::Factored>, solve::Factored),
    }
    let (system, t1) = match halves {
        None => {
            let mut a = solve::try_zeroed(n * n, "influence matrix")?;
            solve::influence_matrix(lattice, &wake, comp, &mut a)?;
            // Aᵀ is stored: equation `row` is column `row`.
            for &(first, row) in &constrained {
                for j in 0..n {
                    a[row * n + j] = if (first..=row).contains(&j) { 1.0 } else { 0.0 };
                }
            }
            let t1 = Instant::now();
            (
                System::Full(solve::Factored::new(a, n, options.threads, true)?),
                t1,
            )
        }
        Some(h) => {
            let (sym, anti) = solve::half_systems(lattice, &h, &wake, comp, &constrained)?;
            let t1 = Instant::now();
            let p = h.reps.len();
            let q = p + h.selfs.len();
            // The two factorisations are independent: with more than one thread, run them side
            // by side, each sequential (better use of a few cores than splitting each LU).
            let factor_sym = |threads| {
                (p > 0)
                    .then(|| solve::Factored::new(sym, p, threads, true))
                    .transpose()
            };
            let (fs, fa) = if options.threads == 1 {
                (factor_sym(1)?, solve::Factored::new(anti, q, 1, true)?)
            } else {
                let (fs, fa) =
                    rayon::join(|| factor_sym(1), || solve::Factored::new(anti, q, 1, true));
                (fs?, fa?)
            };
            (System::Half(h, fs, fa), t1)
        }
    };
    let t2 = Instant::now();

    // Right-hand sides b = −V_rel·n for unit u, v, w, p, q, r and each control.
    // Air velocity relative to a body point: V_rel = −(u, v, w) − ω × (r − r_ref).
    let mut g = solve::try_zeroed(n * k, "right-hand sides")?;
    for (i, p) in lattice.panels.iter().enumerate() {
        for c in 0..3 {
            g[c * n + i] = p.normal[c];
            g[(3 + c) * n + i] = -options
                .rates
                .velocity(c, &p.control_point, &r_ref)
                .dot(&p.normal);
        }
        for eff in &p.controls {
            // Linearised tangency with the deflected normal: b = −V_rel(α, β)·∂n/∂δ.
            g[(6 + eff.control) * n + i] += d0.dot(&eff.d_normal);
        }
    }
    for &(_, row) in &constrained {
        for c in 0..k {
            g[c * n + row] = 0.0;
        }
    }
    let halves_solution = match &system {
        System::Full(lu) => {
            lu.solve(&mut g, k);
            None
        }
        System::Half(h, fs, fa) => {
            let (mut bs, mut ba) = solve::split_rhs(h, &g, n, k);
            if let Some(fs) = fs {
                fs.solve(&mut bs, k);
            }
            fa.solve(&mut ba, k);
            solve::join_solutions(h, &bs, &ba, &mut g, n, k);
            Some((h, bs, ba))
        }
    };
    let system_sizes = match &system {
        System::Full(_) => vec![n],
        System::Half(h, _, _) => vec![h.reps.len(), h.reps.len() + h.selfs.len()],
    };
    let t3 = Instant::now();

    // Base state vector s0 and its circulation.
    let mut s0 = vec![0.0; k];
    s0[0] = d0.x;
    s0[1] = d0.y;
    s0[2] = d0.z;
    let gamma0: Vec<f64> = (0..n)
        .map(|i| (0..3).map(|c| s0[c] * g[c * n + i]).sum())
        .collect();
    let ub = match &halves_solution {
        Some((h, bs, ba)) => forces::bound_velocities_symmetric(lattice, h, &wake, comp, bs, ba, k),
        None => forces::bound_velocities(lattice, &wake, comp, &g, k),
    };

    // Kutta–Joukowski: F = Γ (V_loc × l), V_loc = V_rel + induced; dF/ds_c by the product rule.
    let mut f0 = Vec3::zeros();
    let mut m0 = Vec3::zeros();
    let mut df = vec![Vec3::zeros(); k];
    let mut dm = vec![Vec3::zeros(); k];
    for (j, p) in lattice.panels.iter().enumerate() {
        let surf = &lattice.surfaces[lattice.strips[p.strip].surface];
        if surf.no_load {
            continue;
        }
        let mid = (p.a + p.b) * 0.5;
        let arm = mid - r_ref;
        let l = p.b - p.a;
        // V_rel for each unit state at the midpoint.
        let vrel = |c: usize| -> Vec3 {
            if c < 3 {
                let mut e = Vec3::zeros();
                e[c] = -1.0;
                e
            } else if c < 6 {
                options.rates.velocity(c - 3, &mid, &r_ref)
            } else {
                Vec3::zeros()
            }
        };
        let mut vloc = Vec3::zeros();
        for c in 0..3 {
            vloc += (vrel(c) + ub[j * k + c]) * s0[c];
        }
        let vxl = cross(&vloc, &l);
        let fj = vxl * gamma0[j];
        f0 += fj;
        m0 += cross(&arm, &fj);
        for c in 0..k {
            let dfj = vxl * g[c * n + j] + cross(&(vrel(c) + ub[j * k + c]), &l) * gamma0[j];
            df[c] += dfj;
            dm[c] += cross(&arm, &dfj);
        }
    }

    // Trefftz-plane induced drag and its derivatives (quadratic form in Γ).
    let trefftz = forces::Trefftz::new(lattice);
    let sg0 = trefftz.strip_gamma(lattice, &gamma0);
    let w0 = trefftz.normal_wash(&sg0);
    let drag0 = 0.5 * sg0.iter().zip(&w0).map(|(a, b)| a * b).sum::<f64>();
    let mut ddrag = vec![0.0; k];
    let mut col_strip = Vec::with_capacity(k);
    for (c, dd) in ddrag.iter_mut().enumerate() {
        let sgc = trefftz.strip_gamma(lattice, &g[c * n..(c + 1) * n]);
        let wc = trefftz.normal_wash(&sgc);
        *dd = 0.5
            * (sgc.iter().zip(&w0).map(|(a, b)| a * b).sum::<f64>()
                + sg0.iter().zip(&wc).map(|(a, b)| a * b).sum::<f64>());
        col_strip.push(sgc);
    }

    let q_s = 0.5 * reference.area;
    let (b, c_ref) = (reference.span, reference.chord);
    let raw = table::RawDerivatives {
        alpha: condition.alpha,
        beta: condition.beta,
        force: f0 / q_s,
        moment: m0,
        d_force: df.iter().map(|f| f / q_s).collect(),
        d_moment: dm.clone(),
        drag: drag0 / q_s,
        d_drag: ddrag.iter().map(|d| d / q_s).collect(),
        q_s,
        span: b,
        chord: c_ref,
    };
    let mut notes = Vec::new();
    let suffixes: Vec<String> = lattice.controls.iter().map(|c| control_suffix(c)).collect();
    let senses: Vec<f64> = lattice
        .controls
        .iter()
        .enumerate()
        .map(|(ci, name)| table::control_sense(lattice, ci, name, &mut notes))
        .collect();
    let body = raw.body_table(&suffixes, &senses);
    let stab = table::stability_table(&body, condition.alpha, &suffixes);
    let totals = raw.totals();

    // Span efficiency of the α-loading: CDi(α) ≈ CDi0 + … + ½ CDi_αα Δα², with
    // ½ CDi_αα = D(Γ_α)/qS for the quadratic form D.
    let ga: Vec<f64> = (0..n)
        .map(|i| (-sa * cb) * g[i] + (ca * cb) * g[2 * n + i])
        .collect();
    let sga = trefftz.strip_gamma(lattice, &ga);
    let half_cdaa = trefftz.drag(&sga) / q_s;
    let ar = b * b / reference.area;
    let cla = body.get("CL_alpha");
    let span_efficiency = cla * cla / (std::f64::consts::PI * ar * half_cdaa);

    let cma = body.get("Cm_alpha");
    let neutral_point_x = r_ref.x + cma / cla * c_ref;
    let static_margin = -cma / cla;

    let span_loading = trefftz_loading(lattice, &gamma0, c_ref);
    let t4 = Instant::now();
    drop(col_strip);
    Ok(Analysis {
        condition: *condition,
        reference: *reference,
        n_vortices: n,
        system_sizes,
        totals,
        cd_profile,
        stability_axes: stab,
        body_axes: body,
        neutral_point_x,
        static_margin,
        span_efficiency,
        span_loading,
        timing: Timing {
            influence: (t1 - t0).as_secs_f64(),
            lu: (t2 - t1).as_secs_f64(),
            solves: (t3 - t2).as_secs_f64(),
            forces: (t4 - t3).as_secs_f64(),
        },
        notes,
    })
}

fn trefftz_loading(lattice: &Lattice, gamma: &[f64], c_ref: f64) -> Vec<StripLoad> {
    lattice
        .strips
        .iter()
        .map(|st| {
            let g: f64 = gamma[st.first_panel..st.first_panel + st.n_panels]
                .iter()
                .sum();
            let mid = (st.a + st.b) * 0.5;
            // Sign: positive for lift-producing circulation whichever way the strip runs
            // (Γ along +y on the right wing, along −y on its mirror image).
            let dir = if (st.b - st.a).y >= 0.0 { 1.0 } else { -1.0 };
            StripLoad {
                surface: lattice.surfaces[st.surface].name.clone(),
                y: mid.y,
                z: mid.z,
                chord: st.chord,
                c_cl_over_cref: 2.0 * g * dir / c_ref,
                cl: 2.0 * g * dir / st.chord,
            }
        })
        .collect()
}

/// Builds a map from the derivative table for output (`NAME → value`).
pub fn table_map(t: &DerivativeTable) -> BTreeMap<String, f64> {
    t.entries().iter().cloned().collect()
}
