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
//! | [`levels`] | the same state on coarser lattices (discretisation error) |
//! | [`rows`] | the same kernel vectorised: every horseshoe at one point |
//! | [`solve`] | influence matrix, memory check, LU and solves |
//! | `stages` | the analysis as named stages: assemble → factor → solve → loads (crate-internal) |
//! | [`forces`] | bound-leg velocities, Trefftz-plane drag |
//! | [`table`] | derivative names, stability/body axes, aircraft-file derivatives |
//! | `body` | slender bodies: AVL's source + doublet lines (crate-internal) |
//!
//! The wake is separate data ([`Wake`]): the steady solver uses straight semi-infinite legs; an
//! unsteady solver can move the lattice with a [`crate::geometry::Pose`] and shed panels.

pub(crate) mod body;
pub mod constraints;
pub mod forces;
pub mod influence;
pub mod levels;
pub mod rows;
pub mod solve;
pub(crate) mod stages;
pub mod table;

use std::collections::BTreeMap;
use std::time::Instant;

use crate::Result;
use crate::geometry::lattice::{Lattice, Vec3};
use crate::geometry::{Geometry, Reference};

pub use influence::Cores;
pub use table::{Coefficient, DerivativeName, DerivativeTable, State, Variable, control_suffix};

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
    /// Estimated processor time the solve may take, s (`None`: no cap); see
    /// [`solve::cpu_estimate`].
    pub cpu_limit_s: Option<f64>,
    /// Wake model.
    pub wake: Wake,
    /// How the air velocity due to body rotation is formed.
    pub rates: RateModel,
    /// Solve the full system even when the lattice is mirror-symmetric (by default a
    /// symmetric lattice is solved as a symmetric and an antisymmetric half system).
    pub no_symmetry: bool,
    /// The vortex kernel: singular Biot–Savart (default) or AVL's finite core.
    pub vortex_core: VortexCore,
}

/// The vortex kernel of the lattice (docs/vlm.md, "Vortex core").
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum VortexCore {
    /// Exact (singular) Biot–Savart: no core. A control point on a vortex line is an error.
    #[default]
    Off,
    /// AVL's finite core (Drela & Youngren, AVL 3.x, `aic.f` `VVOR`/`VORVELC`, `atpforc.f`
    /// `TPFORC`): Leishman's R⁴ variant of the Scully core, the tangential speed at a distance
    /// h from a filament Γ h/(2π √(h⁴ + r_c⁴)), with r_c = max(VRCOREC·c, VRCOREW·Δs_yz) between
    /// different components (c the vortex's strip chord, Δs_yz its bound leg's y–z length),
    /// 10⁻⁴·Δs_yz within a component; in the Trefftz plane only the first rule, on the real
    /// trailing legs of other components. Never singular.
    Avl {
        /// AVL's VRCOREC: core radius as a fraction of the strip chord (AVL's default 0).
        chord_fraction: f64,
        /// AVL's VRCOREW: core radius as a fraction of the strip width (AVL's default 2).
        width_fraction: f64,
    },
}

impl VortexCore {
    /// AVL's default core (avl.f: VRCOREC = 0, VRCOREW = 2).
    pub const AVL_DEFAULT: VortexCore = VortexCore::Avl {
        chord_fraction: 0.0,
        width_fraction: 2.0,
    };

    /// The kernel in words, as the outputs state it.
    pub fn describe(&self) -> String {
        match self {
            VortexCore::Off => "off (singular Biot–Savart)".into(),
            VortexCore::Avl {
                chord_fraction,
                width_fraction,
            } => format!("AVL (Leishman R⁴, VRCOREC {chord_fraction}, VRCOREW {width_fraction})"),
        }
    }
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
    pub(crate) fn velocity(&self, axis: usize, r: &Vec3, r_ref: &Vec3) -> Vec3 {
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
    /// Profile drag of the sections' CD(CL) polars (AVL's CDCL), summed over the strips along
    /// the free stream: AVL's CDvis. Absent (and left out of the JSON) when no section has a
    /// polar. The header's CDp is not included ([`Analysis::cd_profile`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub CDv: Option<f64>,
    /// Side force coefficient.
    pub CY: f64,
    /// Rolling moment (b), right wing down positive.
    pub Cl: f64,
    /// Pitching moment (c), nose up positive.
    pub Cm: f64,
    /// Yawing moment (b), nose right positive.
    pub Cn: f64,
}

/// Near-field loads of one strip (AVL's strip forces, `SFFORC` in `aero.f`): the
/// Kutta–Joukowski forces of the strip's bound legs with the local velocity (free stream,
/// rotation and every induced velocity), normalised by ½ρV²·(strip area). Computed for every
/// strip, NOLOAD surfaces included (as AVL lists them); a CDCL profile force is in cl and cd,
/// not in cn and c·cn/c_ref (AVL's rule).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StripLoad {
    /// Surface name.
    pub surface: String,
    /// Strip mid-span y, body axes, geometry units.
    pub y: f64,
    /// Strip mid-span z, body axes, geometry units.
    pub z: f64,
    /// Strip chord, geometry units.
    pub chord: f64,
    /// Strip area, geometry units².
    pub area: f64,
    /// Strip lift coefficient: the force along V̂∞ × ŝ (ŝ the strip's spanwise axis), AVL's
    /// `CL_LSTRP` (the `cl` of its strip listing).
    pub cl: f64,
    /// Strip drag coefficient: the force along the free stream V̂∞, AVL's `CD_LSTRP`.
    pub cd: f64,
    /// Strip normal-force coefficient: the force along the strip's normal in the y–z plane
    /// (x̂_AVL × ŝ, up on a level wing), AVL's `CNC`/chord.
    pub cn: f64,
    /// Span loading c·cn/c_ref: chord × normal-force coefficient over the reference chord, AVL's
    /// `CNC`/CREF (the "c_cl" of its strip listing, over c_ref).
    pub c_cl_over_cref: f64,
    /// The circulation's span loading 2Γ/(V c_ref), Γ the strip's total circulation (the
    /// Kutta–Joukowski loading with the free stream only; dynstab's `--loading` before issue 10).
    pub circulation_c_cl_over_cref: f64,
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
    /// Span efficiency of the lift-slope loading, e = (CL_ff,α² + CY_ff,α²)/(π AR ∂²CDi/∂α² / 2),
    /// lift and drag both from the Trefftz plane (AVL's definition for an uncambered wing).
    pub span_efficiency: f64,
    /// Spanwise loading.
    pub span_loading: Vec<StripLoad>,
    /// The vortex kernel used.
    pub vortex_core: VortexCore,
    /// Stage timings.
    pub timing: Timing,
    /// Remarks (sign mappings of controls, inputs not applied).
    pub notes: Vec<String>,
    /// The lattice's image planes: with a y image the results are a half geometry's, folded
    /// as AVL folds them (see [`crate::geometry::Images`]).
    pub images: crate::geometry::Images,
}

/// Refuses a lattice that would pass the memory or processor-time caps of `options`, from the
/// geometry's panel counts alone, before anything is built: even the symmetric halves need
/// about n²/2 influence coefficients (the exact check follows once the lattice is known).
/// Every path that solves a geometry's lattice (`derivatives`, the run cases, and the aircraft
/// that `modes`, `trim`, `simulate`, `bode` and `report` build from a geometry) calls it.
pub fn check_resources(geometry: &Geometry, options: &Options) -> Result<()> {
    let n = geometry.vortex_count_exact();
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
    solve::check_cpu(n, (n / 2).saturating_mul(n), options.cpu_limit_s)
}

/// Analyses a geometry at a condition.
pub fn analyse(geometry: &Geometry, condition: &Condition, options: &Options) -> Result<Analysis> {
    geometry.validate()?;
    check_resources(geometry, options)?;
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

/// Analyses an already built lattice: the lattice stages (`stages.rs`) in order (assemble → factor →
/// right-hand sides → solve → loads → induced drag), then the derivative tables.
pub fn analyse_lattice(
    lattice: &Lattice,
    reference: &Reference,
    cd_profile: f64,
    condition: &Condition,
    options: &Options,
) -> Result<Analysis> {
    stages::check_condition(condition)?;
    let t0 = Instant::now();
    let setup = stages::Setup::new(lattice, reference, condition, options);
    let (n, k) = (setup.n, setup.k);
    let assembled = stages::assemble(lattice, &setup, options)?;
    let t1 = Instant::now();
    let factored = stages::factor(assembled, n, options.threads)?;
    let t2 = Instant::now();
    let rhs = stages::right_hand_sides(lattice, &setup, options)?;
    let solution = stages::solve(&factored, rhs, n, k);
    let t3 = Instant::now();
    let mut loads = stages::loads(lattice, &setup, &solution, options);
    let trefftz = forces::Trefftz::with_core(lattice, options.vortex_core);
    let (drag0, mut d_drag) = stages::induced_drag(lattice, &trefftz, &solution, &loads.gamma0, k);
    let profile = add_profile(lattice, &setup, options, condition, &mut loads, &mut d_drag);
    let body_drag = add_body_loads(lattice, &setup, &mut loads);
    let q_s = 0.5 * reference.area;
    let raw = table::RawDerivatives {
        alpha: condition.alpha,
        beta: condition.beta,
        force: loads.force / q_s,
        moment: loads.moment,
        d_force: loads.d_force.iter().map(|f| f / q_s).collect(),
        d_moment: loads.d_moment.clone(),
        drag: drag0 / q_s,
        d_drag: d_drag.iter().map(|d| d / q_s).collect(),
        q_s,
        span: reference.span,
        chord: reference.chord,
        body_rates: Vec3::zeros(),
        profile_drag: profile.as_ref().map(|p| p.0 / q_s),
        profile_lift: profile.as_ref().map_or(0.0, |p| p.1 / q_s),
    };
    let mut notes = Vec::new();
    if let Some(cdv) = raw.profile_drag {
        notes.push(format!(
            "profile drag of the sections' CDCL polars: CDv = {cdv:.6} along the free stream, in every total and derivative \
             (CDi is the Trefftz plane's, CDp of the header is separate); an aircraft file written from this analysis \
             (--write-aero) has CD0 = CDp + CDv at this condition, not the polars' variation with CL"
        ));
    }
    if let Some(cdb) = body_drag {
        notes.push(body_note(cdb / q_s, condition.alpha));
    }
    let suffixes: Vec<String> = lattice.controls.iter().map(|c| control_suffix(c)).collect();
    let senses: Vec<f64> = lattice
        .controls
        .iter()
        .enumerate()
        .map(|(ci, name)| table::control_sense(lattice, ci, name, &mut notes))
        .collect();
    let body = raw.body_table(&suffixes, &senses);
    let stab = table::stability_table(&body, condition.alpha);
    let span_efficiency =
        lift_span_efficiency(lattice, &trefftz, &solution.gamma, condition, reference);
    span_efficiency_note(lattice, span_efficiency, &mut notes);
    let cla = body.state(Coefficient::CL, State::Alpha);
    let cma = body.state(Coefficient::Cm, State::Alpha);
    let span_loading = strip_loads(
        lattice,
        &loads.strip_near,
        profile.as_ref().map(|p| p.2.as_slice()),
        &loads.gamma0,
        -setup.d0,
        reference.chord,
    );
    let t4 = Instant::now();
    Ok(Analysis {
        condition: *condition,
        reference: *reference,
        n_vortices: n,
        system_sizes: factored.sizes(n),
        totals: raw.totals(),
        cd_profile,
        stability_axes: stab,
        body_axes: body,
        neutral_point_x: setup.r_ref.x + cma / cla * reference.chord,
        static_margin: -cma / cla,
        span_efficiency,
        span_loading,
        vortex_core: options.vortex_core,
        timing: Timing {
            influence: (t1 - t0).as_secs_f64(),
            lu: (t2 - t1).as_secs_f64(),
            solves: (t3 - t2).as_secs_f64(),
            forces: (t4 - t3).as_secs_f64(),
        },
        notes,
        images: lattice.images,
    })
}

/// Adds the strips' profile loads (where sections carry a polar) to the Kutta–Joukowski loads
/// and their fixed-axes stability-axis drag derivatives to the Trefftz ones; returns the profile
/// drag along the free stream and the profile forces' stability-axis lift (ρ = V = 1), `None`
/// when no strip has a polar (the loads are then untouched).
/// Returns (profile drag, profile lift, each strip's profile force), `None` without polars.
fn add_profile(
    lattice: &Lattice,
    setup: &stages::Setup,
    options: &Options,
    condition: &Condition,
    loads: &mut stages::Loads,
    d_drag: &mut [f64],
) -> Option<(f64, f64, Vec<Vec3>)> {
    if loads.strip_force.is_empty() {
        return None;
    }
    let state = forces::ProfileState {
        lattice,
        r_ref: setup.r_ref,
        rates: options.rates,
        air: -setup.d0,
        omega: Vec3::zeros(),
    };
    let mut p = forces::profile_loads(&state, &loads.strip_force, &loads.strip_d_force, setup.k);
    // A wall image in y = 0: the whole configuration's profile loads, folded as the
    // Kutta–Joukowski totals are (`stages::y_wall_totals`).
    let wall = stages::y_wall_totals(lattice, &mut p.force, &mut p.moment);
    for (f, m) in p.d_force.iter_mut().zip(p.d_moment.iter_mut()) {
        stages::y_wall_totals(lattice, f, m);
    }
    p.drag *= wall;
    let (ca, sa) = (condition.alpha.cos(), condition.alpha.sin());
    loads.force += p.force;
    loads.moment += p.moment;
    let columns = loads.d_force.iter_mut().zip(loads.d_moment.iter_mut());
    for ((df, dm), (pf, pm)) in columns.zip(p.d_force.iter().zip(&p.d_moment)) {
        *df += pf;
        *dm += pm;
    }
    for (dd, pf) in d_drag.iter_mut().zip(&p.d_force) {
        *dd -= pf.x * ca + pf.z * sa;
    }
    Some((p.drag, p.force.x * sa - p.force.z * ca, p.strip_force))
}

/// Adds the slender bodies' own loads (AVL's `BDFORC`, `body.rs`) at the condition and their
/// derivatives per unit state to the lattice loads, folded as the Kutta–Joukowski totals are
/// for a wall image in y = 0; returns the bodies' drag along the free stream (ρ = V = 1), or
/// `None` without bodies. The drag is reported in a note, not added to CDi (the Trefftz plane's)
/// or its derivatives.
fn add_body_loads(
    lattice: &Lattice,
    setup: &stages::Setup,
    loads: &mut stages::Loads,
) -> Option<f64> {
    let flow = setup.bodies.as_ref()?;
    let d0 = setup.d0;
    let x = [d0.x, d0.y, d0.z, 0.0, 0.0, 0.0];
    let (mut f, mut m) = flow.loads(&x);
    stages::y_wall_totals(lattice, &mut f, &mut m);
    loads.force += f;
    loads.moment += m;
    let (mut df, mut dm) = flow.load_derivatives(&x);
    for c in 0..df.len() {
        stages::y_wall_totals(lattice, &mut df[c], &mut dm[c]);
        loads.d_force[c] += df[c];
        loads.d_moment[c] += dm[c];
    }
    // Drag along the free stream: the air moves along −d0.
    Some(-f.dot(&d0))
}

/// The note on the bodies' own drag `cdb` at `alpha` (rad): in AVL's CD (CDBDY), not in
/// dynstab's CDi.
pub(crate) fn body_note(cdb: f64, alpha: f64) -> String {
    format!(
        "slender bodies (AVL BODY, source + doublet lines, SRCORE = {}): their loads are in CL, CY and every moment and \
         derivative; their own drag CDbody = {cdb:.6} at alpha = {:.3} deg (AVL adds it to its CD) is not in CDi, which \
         is the Trefftz plane's",
        body::SOURCE_CORE,
        alpha.to_degrees()
    )
}

/// Span efficiency of the α-loading, e = (CL_ff,α² + CY_ff,α²)/(π AR · ½ CDi_αα): CDi(α) ≈ CDi0 +
/// … + ½ CDi_αα Δα² with ½ CDi_αα = D(Γ_α)/qS for the Trefftz quadratic form D, and CL_ff,α,
/// CY_ff,α the far-field (Trefftz-plane) lift and side force of the same loading Γ_α,
/// 2 Σ Γ_s Δy_s / S and −2 Σ Γ_s Δz_s / S (Drela, *Flight Vehicle Aerodynamics*, §5.5; AVL's
/// SPANEF, which is (CL_ff² + CY_ff²)/(π AR CD_ff) at the condition: the same number for an
/// uncambered, untwisted wing).
///
/// Lift and drag are both taken in the Trefftz plane so that e is the ratio of two quadratic
/// forms of one strip loading: mixing the near-field (Kutta–Joukowski) lift slope with the
/// far-field drag, as before, inflated e by (CL/CL_ff)² (+0.2 % on the rectangular AR-8 wing).
///
/// The discrete value depends on how the spanwise lattice resolves the tips: with uniform strips
/// a rectangular wing's e converges from above, to first order (AR 8: 1.021, 0.996, 0.984, 0.978
/// with 10, 20, 40, 80 strips per side, Richardson limit 0.972), with AVL's cosine law it is
/// converged at 10 strips (0.9722). e > 1 on a single planar wing is therefore a lattice that
/// is too coarse at the tips, reported in the notes (docs/avl-dynamics.md).
fn lift_span_efficiency(
    lattice: &Lattice,
    trefftz: &forces::Trefftz,
    gamma: &[f64],
    condition: &Condition,
    reference: &Reference,
) -> f64 {
    let n = lattice.len();
    let (ca, sa) = (condition.alpha.cos(), condition.alpha.sin());
    let cb = condition.beta.cos();
    let ga: Vec<f64> = (0..n)
        .map(|i| (-sa * cb) * gamma[i] + (ca * cb) * gamma[2 * n + i])
        .collect();
    let sga = trefftz.strip_gamma(lattice, &ga);
    let q_s = 0.5 * reference.area;
    let half_cdaa = trefftz.drag(&sga) / q_s;
    // Far-field force of the loading (ρ = V = 1): ρ V × Γ l with V = −x̂ gives
    // (0, Γ l_z, −Γ l_y): lift (−z) Γ l_y, side force Γ l_z (sign irrelevant, squared).
    let (mut lift, mut side) = (0.0, 0.0);
    let loaded = trefftz.strips.iter().zip(&trefftz.loaded).zip(&sga);
    for ((&s, _), g) in loaded.filter(|((_, loaded), _)| **loaded) {
        let st = &lattice.strips[s];
        lift += g * (st.b.y - st.a.y);
        side += g * (st.b.z - st.a.z);
    }
    let (mut cl, mut cy) = (lift / q_s, side / q_s);
    // A wall image in y = 0: the whole configuration's far-field lift and drag, twice the
    // half's, and no side force (AVL's TPFORC for iYsym = 1).
    let mut half_cdaa = half_cdaa;
    if lattice.images.y == Some(crate::geometry::ImagePlane::Wall) {
        (cl, cy, half_cdaa) = (2.0 * cl, 0.0, 2.0 * half_cdaa);
    }
    let ar = reference.span * reference.span / reference.area;
    let e = (cl * cl + cy * cy) / (std::f64::consts::PI * ar * half_cdaa);
    // No Trefftz-plane loading at all (e.g. a slender body beside unloaded surfaces): e is
    // undefined, reported as 0 with a note (`span_efficiency_note`).
    if e.is_finite() { e } else { 0.0 }
}

/// The note for a span efficiency above 1: impossible for a single planar lifting surface
/// (Munk's minimum induced drag is the elliptic loading's), so a sign of a spanwise lattice
/// that does not resolve the tips; possible for non-planar systems (winglets, biplanes).
///
/// Not given with an image in z (ground effect or a free surface): the image changes the
/// induced drag itself, and e > 1 is then the expected ground effect, not a lattice defect.
fn span_efficiency_note(lattice: &Lattice, e: f64, notes: &mut Vec<String>) {
    if e == 0.0 {
        notes.push(
            "span efficiency undefined (the lifting surfaces shed no Trefftz-plane loading with alpha): reported as 0"
                .to_string(),
        );
    }
    if e > 1.0 && lattice.images.z.is_none() {
        notes.push(format!(
            "span efficiency e = {e:.4} > 1: for a planar wing this means the spanwise lattice does not resolve the tip loading \
             (uniform strips converge from above); cluster the strips at the tips (Sspace = 1 or -2) or add strips. \
             Non-planar configurations (winglets, biplanes) can legitimately exceed 1"
        ));
    }
}

/// Every strip's [`StripLoad`] from its Kutta–Joukowski force `strip_force` (ρ = V = 1, body
/// axes; bound legs with the local velocity), its CDCL profile force `profile` (if any polar),
/// the circulation `gamma` and the air velocity `air` = V∞ relative to the body (unit): AVL's
/// `SFFORC` strip coefficients. Body and AVL axes differ by a rotation of 180° about y, which
/// leaves dot products unchanged, so the directions are formed in body axes: drag along V∞,
/// lift along V∞ × ŝ (AVL: UDRAG × SPN), normal ŝ × x̂ (AVL's ENS = X̂ × SPN with X̂_AVL = −x̂).
/// As in SFFORC, the profile force enters the strip's cl and cd but not its normal force
/// (AVL forms CNC before adding the viscous force).
pub(crate) fn strip_loads(
    lattice: &Lattice,
    strip_force: &[Vec3],
    profile: Option<&[Vec3]>,
    gamma: &[f64],
    air: Vec3,
    c_ref: f64,
) -> Vec<StripLoad> {
    let drag_dir = air.normalize();
    lattice
        .strips
        .iter()
        .zip(strip_force)
        .enumerate()
        .map(|(s, (st, f))| {
            let g: f64 = gamma[st.first_panel..st.first_panel + st.n_panels]
                .iter()
                .sum();
            let mid = (st.a + st.b) * 0.5;
            // Sign of the circulation loading: positive for lift-producing circulation whichever
            // way the strip runs (Γ along +y on the right wing, along −y on its mirror image).
            let dir = if (st.b - st.a).y >= 0.0 { 1.0 } else { -1.0 };
            let cf = f / (0.5 * st.area);
            let raw_lift = air.cross(&st.span_axis);
            let lift_dir = if raw_lift.norm() > 0.0 {
                raw_lift.normalize()
            } else {
                // AVL's fallback (0, 0, 1) in its axes: up, −z in body axes.
                Vec3::new(0.0, 0.0, -1.0)
            };
            let normal = st.span_axis.cross(&Vec3::x());
            let cn = normal.dot(&cf);
            let cf = cf + profile.map_or(Vec3::zeros(), |p| p[s] / (0.5 * st.area));
            StripLoad {
                surface: lattice.surfaces[st.surface].name.clone(),
                y: mid.y,
                z: mid.z,
                chord: st.chord,
                area: st.area,
                cl: lift_dir.dot(&cf),
                cd: drag_dir.dot(&cf),
                cn,
                c_cl_over_cref: st.chord * cn / c_ref,
                circulation_c_cl_over_cref: 2.0 * g * dir / c_ref,
            }
        })
        .collect()
}

/// Builds a map from the derivative table for output (`NAME → value`).
pub fn table_map(t: &DerivativeTable) -> BTreeMap<String, f64> {
    t.entries()
        .into_iter()
        .map(|(name, v)| (name.to_string(), v))
        .collect()
}
