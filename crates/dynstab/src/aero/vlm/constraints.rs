//! Constrained steady solutions, as AVL's OPER menu solves a run case: each variable (α, β, the
//! stability-axis rates p̂, q̂, r̂ and every control deflection) is either given, or driven so
//! that a total coefficient takes a value ("alpha → CL = 0.5", "elevator → Cm = 0"). The
//! derivative tables are then those of the solved state, deflections included.
//!
//! The lattice is factored once. The circulation is linear in the body velocity and rates x
//! (six unit states) and, through the linearised deflected normals, bilinear in (x, δ):
//! Γ = Σ_s x_s (Γ_s + Σ_c δ_c Γ_sc), with Γ_sc the solution for the right-hand side
//! −V_s·∂n/∂δ_c (Drela & Youngren, *AVL 3.36 User Primer*, "Control deflections": AVL's GAM_U_D).
//! Kutta–Joukowski forces F = Σ Γ_j (V_rel,j + v_ind,j) × l_j are then quadratic in x for fixed δ
//! and quadratic in δ for fixed x, so the state and control derivatives are taken by central
//! differences of that closed form, which are exact for quadratics (to rounding). The
//! constraints are met by Newton's method on the same closed form.

use super::table::{self, Coefficient, RawDerivatives};
use super::{Analysis, Condition, Options, Timing, forces, stages};
use crate::geometry::Geometry;
use crate::geometry::lattice::{Lattice, Vec3};
use crate::{Error, Result};

/// What sets one variable of a run case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drive {
    /// The variable has this value: rad for α, β and deflections (a deflection in the file's
    /// own sign), nondimensional for p̂ = pb/2V, q̂ = qc/2V, r̂ = rb/2V (stability axes).
    Value(f64),
    /// The variable is whatever makes this total coefficient take the value. CL, CD, CY as in
    /// [`super::Totals`]; Cl, Cn about the stability axes (AVL's Cl', Cn'), Cm about body y.
    Coefficient(Coefficient, f64),
}

/// A run case: how each variable is set, and the Mach number.
#[derive(Debug, Clone, PartialEq)]
pub struct RunCase {
    /// Angle of attack.
    pub alpha: Drive,
    /// Sideslip.
    pub beta: Drive,
    /// Stability-axis roll rate p̂ = pb/2V.
    pub p: Drive,
    /// Pitch rate q̂ = qc/2V.
    pub q: Drive,
    /// Stability-axis yaw rate r̂ = rb/2V.
    pub r: Drive,
    /// Controls by the lattice's control name; a control not listed is not deflected.
    pub controls: Vec<(String, Drive)>,
    /// Mach number (Prandtl–Glauert).
    pub mach: f64,
}

impl RunCase {
    /// Every variable given as 0 except α (the default of an AVL run case).
    pub fn at_alpha(alpha: f64, mach: f64) -> RunCase {
        RunCase {
            alpha: Drive::Value(alpha),
            beta: Drive::Value(0.0),
            p: Drive::Value(0.0),
            q: Drive::Value(0.0),
            r: Drive::Value(0.0),
            controls: Vec::new(),
            mach,
        }
    }
}

/// The solved run case.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseSolution {
    /// Angle of attack, rad.
    pub alpha: f64,
    /// Sideslip, rad.
    pub beta: f64,
    /// Stability-axis rates (p̂, q̂, r̂).
    pub rates: [f64; 3],
    /// Deflection of every lattice control, rad, in the file's sign (as the lattice defines
    /// it); `Analysis` control derivatives use dynstab's sign (see its notes).
    pub deflections: Vec<(String, f64)>,
    /// Newton iterations used (0 when every variable was given).
    pub iterations: usize,
    /// Totals and derivative tables at the solved state.
    pub analysis: Analysis,
}

/// Number of unit states: body velocity (u, v, w) and body rates (p, q, r), at V = 1.
const STATES: usize = 6;

/// The factored lattice with the unit solutions and their bound-leg velocities: forces at any
/// (x, δ) in O(n·k) operations.
struct Closed<'l> {
    lattice: &'l Lattice,
    setup: stages::Setup,
    rates: super::RateModel,
    /// Columns: the 6 unit states, then for control c and state s column 6 + 6c + s.
    gamma: Vec<f64>,
    /// Bound-leg velocity of each column at each panel (`ub[j * k + col]`).
    ub: Vec<Vec3>,
    k: usize,
    trefftz: forces::Trefftz,
}

/// Forces at one state: body-axis force and moment (ρ = V = 1, profile forces included),
/// Trefftz drag, and the strips' profile force and its drag along the free stream.
#[derive(Debug, Clone, Copy)]
struct Loads {
    force: Vec3,
    moment: Vec3,
    drag: f64,
    profile_force: Vec3,
    profile_drag: f64,
}

/// The profile force of the whole configuration when a wall image in y = 0 closes the half
/// (`wall` = 2, as `stages::y_wall_totals` folds the totals): x and z doubled, y cancelled.
fn fold_profile(wall: f64, f: Vec3) -> Vec3 {
    if wall == 1.0 {
        f
    } else {
        Vec3::new(wall * f.x, 0.0, wall * f.z)
    }
}

impl<'l> Closed<'l> {
    fn new(
        lattice: &'l Lattice,
        reference: &crate::geometry::Reference,
        mach: f64,
        options: &Options,
    ) -> Result<Closed<'l>> {
        let condition = Condition {
            alpha: 0.0,
            beta: 0.0,
            mach,
        };
        stages::check_condition(&condition)?;
        let setup = stages::Setup::new(lattice, reference, &condition, options);
        let n = setup.n;
        let nc = lattice.controls.len();
        let k = STATES * (1 + nc);
        let factored = stages::factor(
            stages::assemble(lattice, &setup, options)?,
            n,
            options.threads,
        )?;
        let mut rhs = super::solve::try_zeroed(n * k, "right-hand sides")?;
        for (i, p) in lattice.panels.iter().enumerate() {
            // NOALBE: no free-stream or rotation term (see `stages::right_hand_sides`).
            if lattice.surfaces[lattice.strips[p.strip].surface].no_albe {
                continue;
            }
            // Tangency (V_rel + v)·(n + Σ δ ∂n/∂δ) = 0 with V_rel = −Σ x_s e_s + Σ ω_a V_a(r):
            // each unit state s gives −V_s·n, and with control c also −V_s·∂n/∂δ_c.
            let unit = |s: usize, normal: &Vec3| -> f64 {
                if s < 3 {
                    normal[s]
                } else {
                    -options
                        .rates
                        .velocity(s - 3, &p.control_point, &setup.r_ref)
                        .dot(normal)
                }
            };
            for s in 0..STATES {
                rhs[s * n + i] = unit(s, &p.normal);
                for eff in &p.controls {
                    let col = STATES * (1 + eff.control) + s;
                    rhs[col * n + i] += unit(s, &eff.d_normal);
                }
            }
        }
        if let Some(b) = &setup.bodies {
            b.add_to_rhs_per_state(lattice, &mut rhs, n);
        }
        for &(_, row) in &setup.constrained {
            for c in 0..k {
                rhs[c * n + row] = 0.0;
            }
        }
        let gamma = stages::solve(&factored, rhs, n, k).gamma;
        let mut ub =
            forces::bound_velocities(lattice, &setup.wake, setup.comp, setup.core, &gamma, k);
        if let Some(b) = &setup.bodies {
            b.add_to_bound_velocities(lattice, &mut ub, k);
        }
        Ok(Closed {
            lattice,
            setup,
            rates: options.rates,
            gamma,
            ub,
            k,
            trefftz: forces::Trefftz::with_core(lattice, options.vortex_core),
        })
    }

    /// Column weights of state `x` with deflections `d`.
    fn weights(&self, x: &[f64; STATES], d: &[f64]) -> Vec<f64> {
        let mut w = vec![0.0; self.k];
        for s in 0..STATES {
            w[s] = x[s];
            for (c, dc) in d.iter().enumerate() {
                w[STATES * (1 + c) + s] = dc * x[s];
            }
        }
        w
    }

    /// Circulation of every panel at (x, d).
    fn circulation(&self, w: &[f64]) -> Vec<f64> {
        let n = self.setup.n;
        (0..n)
            .map(|j| {
                w.iter()
                    .enumerate()
                    .map(|(c, wc)| wc * self.gamma[c * n + j])
                    .sum()
            })
            .collect()
    }

    /// The Kutta–Joukowski force of every strip at (x, d), NOLOAD surfaces included (the
    /// strips' near-field loads, as [`Closed::loads`] forms each bound leg's force).
    /// The state the strips' profile loads are evaluated at: the air and rotation of `x`.
    fn profile_state(&self, x: &[f64; STATES]) -> forces::ProfileState<'_> {
        forces::ProfileState {
            lattice: self.lattice,
            r_ref: self.setup.r_ref,
            rates: self.rates,
            air: -Vec3::new(x[0], x[1], x[2]),
            omega: Vec3::new(x[3], x[4], x[5]),
        }
    }

    fn strip_forces(&self, x: &[f64; STATES], d: &[f64]) -> Vec<Vec3> {
        let w = self.weights(x, d);
        let gamma = self.circulation(&w);
        let mut out = vec![Vec3::zeros(); self.lattice.strips.len()];
        for (j, p) in self.lattice.panels.iter().enumerate() {
            let mid = p.force_point;
            let mut v = -Vec3::new(x[0], x[1], x[2]);
            for a in 0..3 {
                v += self.rates.velocity(a, &mid, &self.setup.r_ref) * x[3 + a];
            }
            for (c, wc) in w.iter().enumerate() {
                v += self.ub[j * self.k + c] * *wc;
            }
            out[p.strip] += v.cross(&(p.b - p.a)) * gamma[j];
        }
        out
    }

    fn loads(&self, x: &[f64; STATES], d: &[f64]) -> Loads {
        let w = self.weights(x, d);
        let gamma = self.circulation(&w);
        let r_ref = self.setup.r_ref;
        let mut force = Vec3::zeros();
        let mut moment = Vec3::zeros();
        let by_strip = self.lattice.strips.iter().any(|s| s.polar.is_some());
        let mut strip_force = vec![
            Vec3::zeros();
            if by_strip {
                self.lattice.strips.len()
            } else {
                0
            }
        ];
        for (j, p) in self.lattice.panels.iter().enumerate() {
            let surf = &self.lattice.surfaces[self.lattice.strips[p.strip].surface];
            if surf.no_load {
                continue;
            }
            // The same force point as the plain analysis (`stages`: AVL's RV point).
            let mid = p.force_point;
            let mut v = -Vec3::new(x[0], x[1], x[2]);
            for a in 0..3 {
                v += self.rates.velocity(a, &mid, &r_ref) * x[3 + a];
            }
            for (c, wc) in w.iter().enumerate() {
                v += self.ub[j * self.k + c] * *wc;
            }
            let f = v.cross(&(p.b - p.a)) * gamma[j];
            force += f;
            moment += (mid - r_ref).cross(&f);
            if by_strip {
                strip_force[p.strip] += f;
            }
        }
        let (mut profile_force, mut profile_drag) = (Vec3::zeros(), 0.0);
        if by_strip {
            let p = forces::profile_loads(&self.profile_state(x), &strip_force, &[], 0);
            force += p.force;
            moment += p.moment;
            (profile_force, profile_drag) = (p.force, p.drag);
        }
        if let Some(b) = &self.setup.bodies {
            let (f, m) = b.loads(x);
            force += f;
            moment += m;
        }
        let sg = self.trefftz.strip_gamma(self.lattice, &gamma);
        // The whole configuration's load when a wall image in y = 0 closes the half (AVL).
        let wall = stages::y_wall_totals(self.lattice, &mut force, &mut moment);
        Loads {
            force,
            moment,
            drag: wall * self.trefftz.drag(&sg),
            profile_force: fold_profile(wall, profile_force),
            profile_drag: wall * profile_drag,
        }
    }
}

/// Body velocity at V = 1 and body rates (geometry units) from α, β and stability-axis p̂, q̂, r̂.
fn unit_state(
    alpha: f64,
    beta: f64,
    rates: [f64; 3],
    reference: &crate::geometry::Reference,
) -> [f64; STATES] {
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    let [ps, q, rs] = rates;
    // Body rates from stability-axis rates: a rotation by α about y.
    let pb = ps * ca - rs * sa;
    let rb = ps * sa + rs * ca;
    [
        ca * cb,
        sb,
        sa * cb,
        2.0 * pb / reference.span,
        2.0 * q / reference.chord,
        2.0 * rb / reference.span,
    ]
}

/// The value of a constrained coefficient at one state.
fn coefficient(
    loads: &Loads,
    alpha: f64,
    reference: &crate::geometry::Reference,
    which: Coefficient,
) -> f64 {
    let q_s = 0.5 * reference.area;
    let (sa, ca) = alpha.sin_cos();
    let f = loads.force / q_s;
    let cl = loads.moment.x / (q_s * reference.span);
    let cn = loads.moment.z / (q_s * reference.span);
    match which {
        Coefficient::CL => f.x * sa - f.z * ca,
        Coefficient::CD => (loads.drag + loads.profile_drag) / q_s,
        Coefficient::CY => f.y,
        Coefficient::Cl => cl * ca + cn * sa,
        Coefficient::Cm => loads.moment.y / (q_s * reference.chord),
        Coefficient::Cn => -cl * sa + cn * ca,
    }
}

/// The case's variables in a fixed order: α, β, p̂, q̂, r̂, then one per lattice control.
fn drives(lattice: &Lattice, case: &RunCase) -> Result<Vec<Drive>> {
    for (name, _) in &case.controls {
        if !lattice.controls.iter().any(|c| c == name) {
            return Err(Error::InvalidInput(format!(
                "run case: control '{name}' is not a control of the geometry (it has: {})",
                if lattice.controls.is_empty() {
                    "none".to_string()
                } else {
                    lattice.controls.join(", ")
                }
            )));
        }
    }
    let mut v = vec![case.alpha, case.beta, case.p, case.q, case.r];
    for name in &lattice.controls {
        v.push(
            case.controls
                .iter()
                .find(|(n, _)| n == name)
                .map_or(Drive::Value(0.0), |(_, d)| *d),
        );
    }
    Ok(v)
}

const VARIABLE_NAMES: [&str; 5] = ["alpha", "beta", "pb/2V", "qc/2V", "rb/2V"];

fn variable_name(lattice: &Lattice, i: usize) -> String {
    VARIABLE_NAMES
        .get(i)
        .map_or_else(|| lattice.controls[i - 5].clone(), |s| s.to_string())
}

/// Solves a run case on a geometry: the lattice is built and factored once, the constraints met
/// by Newton's method (at most 50 iterations, to 1e-10 in every driven coefficient), and the
/// derivative tables formed at the solved state.
pub fn solve_case(geometry: &Geometry, case: &RunCase, options: &Options) -> Result<CaseSolution> {
    geometry.validate()?;
    super::check_resources(geometry, options)?;
    let lattice = Lattice::build(geometry)?;
    let mut s = solve_case_on_lattice(&lattice, geometry, case, options)?;
    let mut notes = geometry.notes.clone();
    notes.append(&mut s.analysis.notes);
    s.analysis.notes = notes;
    Ok(s)
}

fn solve_case_on_lattice(
    lattice: &Lattice,
    geometry: &Geometry,
    case: &RunCase,
    options: &Options,
) -> Result<CaseSolution> {
    let t0 = std::time::Instant::now();
    let reference = &geometry.reference;
    let closed = Closed::new(lattice, reference, case.mach, options)?;
    let t1 = std::time::Instant::now();
    let drives = drives(lattice, case)?;
    let mut z: Vec<f64> = drives
        .iter()
        .map(|d| match d {
            Drive::Value(v) => *v,
            Drive::Coefficient(..) => 0.0,
        })
        .collect();
    for (i, v) in z.iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::InvalidInput(format!(
                "run case: {} must be finite, got {v}",
                variable_name(lattice, i)
            )));
        }
    }
    let free: Vec<usize> = (0..z.len())
        .filter(|&i| matches!(drives[i], Drive::Coefficient(..)))
        .collect();
    let residual = |z: &[f64]| -> Vec<f64> {
        let x = unit_state(z[0], z[1], [z[2], z[3], z[4]], reference);
        let l = closed.loads(&x, &z[5..]);
        free.iter()
            .map(|&i| match drives[i] {
                Drive::Coefficient(c, target) => coefficient(&l, z[0], reference, c) - target,
                Drive::Value(_) => 0.0,
            })
            .collect()
    };
    let iterations = newton(&mut z, &free, residual, lattice)?;
    let (alpha, beta) = (z[0], z[1]);
    if alpha.abs() >= std::f64::consts::FRAC_PI_2 || beta.abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(Error::Numerical(format!(
            "run case: the constraints give alpha = {:.2} deg, beta = {:.2} deg, outside ±90°",
            alpha.to_degrees(),
            beta.to_degrees()
        )));
    }
    let rates = [z[2], z[3], z[4]];
    let d = z[5..].to_vec();
    // The lattice linearises deflections (rotated normals): beyond ±30° the answer has no
    // physical meaning (a control that reaches its target only through a quadratic effect
    // lands here, e.g. a rudder asked for Cm).
    for (name, v) in lattice.controls.iter().zip(&d) {
        if v.abs() > 30f64.to_radians() {
            return Err(Error::Numerical(format!(
                "run case: the constraints need {name} = {:.1} deg, beyond the ±30° a linearised control can represent",
                v.to_degrees()
            )));
        }
    }
    let analysis = analysis_at(&closed, geometry, alpha, beta, rates, &d, case.mach, t0, t1);
    Ok(CaseSolution {
        alpha,
        beta,
        rates,
        deflections: lattice.controls.iter().cloned().zip(d).collect(),
        iterations,
        analysis,
    })
}

/// Newton's method on the free variables; returns the iterations used.
fn newton(
    z: &mut [f64],
    free: &[usize],
    residual: impl Fn(&[f64]) -> Vec<f64>,
    lattice: &Lattice,
) -> Result<usize> {
    let m = free.len();
    if m == 0 {
        return Ok(0);
    }
    const H: f64 = 1e-6;
    for it in 1..=50 {
        let r0 = residual(z);
        let mut jac = nalgebra::DMatrix::<f64>::zeros(m, m);
        for (col, &i) in free.iter().enumerate() {
            let keep = z[i];
            z[i] = keep + H;
            let rp = residual(z);
            z[i] = keep - H;
            let rm = residual(z);
            z[i] = keep;
            for row in 0..m {
                jac[(row, col)] = (rp[row] - rm[row]) / (2.0 * H);
            }
        }
        let rhs = nalgebra::DVector::from_iterator(m, r0.iter().map(|v| -v));
        let Some(step) = jac.clone().lu().solve(&rhs) else {
            let names: Vec<String> = free.iter().map(|&i| variable_name(lattice, i)).collect();
            return Err(Error::Numerical(format!(
                "run case: the constraints on {} do not determine those variables (singular Jacobian): \
                 a control that does not move its target coefficient, or two variables driving the same one?",
                names.join(", ")
            )));
        };
        // Angles change by at most 10° a step (the forces are periodic in α, β).
        let scale = step.iter().fold(0.0f64, |a, s| a.max(s.abs())) / 10f64.to_radians();
        let damp = if scale > 1.0 { 1.0 / scale } else { 1.0 };
        for (k, &i) in free.iter().enumerate() {
            z[i] += damp * step[k];
        }
        let worst = r0.iter().fold(0.0f64, |a, r| a.max(r.abs()));
        if worst < 1e-10 && damp == 1.0 && step.amax() < 1e-9 {
            return Ok(it);
        }
    }
    let r = residual(z);
    let names: Vec<String> = free
        .iter()
        .zip(&r)
        .map(|(&i, ri)| format!("{} (residual {ri:.2e})", variable_name(lattice, i)))
        .collect();
    Err(Error::Numerical(format!(
        "run case: the constraints did not converge in 50 Newton iterations: {}",
        names.join(", ")
    )))
}

/// The analysis (totals, tables, neutral point, span efficiency, loading) at a solved state.
#[allow(clippy::too_many_arguments)]
fn analysis_at(
    closed: &Closed<'_>,
    geometry: &Geometry,
    alpha: f64,
    beta: f64,
    rates: [f64; 3],
    d: &[f64],
    mach: f64,
    t0: std::time::Instant,
    t1: std::time::Instant,
) -> Analysis {
    let lattice = closed.lattice;
    let reference = &geometry.reference;
    let x0 = unit_state(alpha, beta, rates, reference);
    let base = closed.loads(&x0, d);
    // Central differences: exact for the quadratic dependence on x and on δ (any step) of the
    // Kutta–Joukowski loads. The profile loads of strip polars are not quadratic and have
    // corners (the polars' outer points, where a strip's drag slope jumps): a step of 1e-3
    // straddling a corner was off by 2e-5 in Cm_q (cdcl_wing.run), so with polars the step is
    // 1e-6 (rounding ~1e-10 relative, O(H²) ~1e-12).
    let has_polars = lattice.strips.iter().any(|s| s.polar.is_some());
    let h_step: f64 = if has_polars { 1e-6 } else { 1e-3 };
    let mut d_force = Vec::new();
    let mut d_moment = Vec::new();
    let mut d_drag = Vec::new();
    let (ca, sa) = (alpha.cos(), alpha.sin());
    // The profile force's drag in the solved state's stability axes (fixed axes).
    let stab_drag = |l: &Loads| l.drag - (l.profile_force.x * ca + l.profile_force.z * sa);
    let mut push = |p: Loads, m: Loads| {
        d_force.push((p.force - m.force) / (2.0 * h_step));
        d_moment.push((p.moment - m.moment) / (2.0 * h_step));
        d_drag.push((stab_drag(&p) - stab_drag(&m)) / (2.0 * h_step));
    };
    for s in 0..STATES {
        let (mut xp, mut xm) = (x0, x0);
        xp[s] += h_step;
        xm[s] -= h_step;
        push(closed.loads(&xp, d), closed.loads(&xm, d));
    }
    for c in 0..d.len() {
        let (mut dp, mut dm) = (d.to_vec(), d.to_vec());
        dp[c] += h_step;
        dm[c] -= h_step;
        push(closed.loads(&x0, &dp), closed.loads(&x0, &dm));
    }
    let q_s = 0.5 * reference.area;
    let raw = RawDerivatives {
        alpha,
        beta,
        force: base.force / q_s,
        moment: base.moment,
        d_force: d_force.iter().map(|f| f / q_s).collect(),
        d_moment,
        drag: base.drag / q_s,
        d_drag: d_drag.iter().map(|v| v / q_s).collect(),
        q_s,
        span: reference.span,
        chord: reference.chord,
        body_rates: Vec3::new(x0[3], x0[4], x0[5]),
        profile_drag: lattice
            .strips
            .iter()
            .any(|s| s.polar.is_some())
            .then_some(base.profile_drag / q_s),
        profile_lift: (base.profile_force.x * sa - base.profile_force.z * ca) / q_s,
    };
    let mut notes = Vec::new();
    if let Some(b) = &closed.setup.bodies {
        // The bodies' own drag along the free stream at the state (as `analyse` reports it).
        let (mut f, mut m) = b.loads(&x0);
        stages::y_wall_totals(lattice, &mut f, &mut m);
        let stream = Vec3::new(x0[0], x0[1], x0[2]);
        notes.push(super::body_note(-f.dot(&stream) / q_s, alpha));
    }
    let suffixes: Vec<String> = lattice
        .controls
        .iter()
        .map(|c| table::control_suffix(c))
        .collect();
    let senses: Vec<f64> = lattice
        .controls
        .iter()
        .enumerate()
        .map(|(ci, name)| table::control_sense(lattice, ci, name, &mut notes))
        .collect();
    let body = raw.body_table(&suffixes, &senses);
    let stab = table::stability_table(&body, alpha);
    // The α-loading at the state, as `analyse` forms it: columns u and w of the unit solutions
    // with the deflections applied.
    let n = lattice.len();
    let mut per_state = vec![0.0; 3 * n];
    for s in [0, 2] {
        let mut unit = [0.0; STATES];
        unit[s] = 1.0;
        let g = closed.circulation(&closed.weights(&unit, d));
        per_state[s * n..(s + 1) * n].copy_from_slice(&g);
    }
    let condition = Condition { alpha, beta, mach };
    let span_efficiency =
        super::lift_span_efficiency(lattice, &closed.trefftz, &per_state, &condition, reference);
    super::span_efficiency_note(lattice, span_efficiency, &mut notes);
    let gamma0 = closed.circulation(&closed.weights(&x0, d));
    let near = closed.strip_forces(&x0, d);
    let profile = lattice
        .strips
        .iter()
        .any(|s| s.polar.is_some())
        .then(|| forces::profile_loads(&closed.profile_state(&x0), &near, &[], 0));
    let cla = body.state(Coefficient::CL, table::State::Alpha);
    let cma = body.state(Coefficient::Cm, table::State::Alpha);
    let t2 = std::time::Instant::now();
    Analysis {
        condition,
        reference: *reference,
        n_vortices: n,
        system_sizes: vec![n],
        totals: raw.totals(),
        cd_profile: geometry.cd_profile,
        stability_axes: stab,
        body_axes: body,
        neutral_point_x: closed.setup.r_ref.x + cma / cla * reference.chord,
        static_margin: -cma / cla,
        span_efficiency,
        span_loading: super::strip_loads(
            lattice,
            &near,
            profile.as_ref().map(|p| p.strip_force.as_slice()),
            &gamma0,
            -Vec3::new(x0[0], x0[1], x0[2]),
            reference.chord,
        ),
        vortex_core: closed.setup.core,
        timing: Timing {
            influence: 0.0,
            lu: (t1 - t0).as_secs_f64(),
            solves: 0.0,
            forces: (t2 - t1).as_secs_f64(),
        },
        notes,
        images: lattice.images,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::vlm::analyse;

    fn uav() -> Geometry {
        Geometry::load("uav").expect("built-in geometry")
    }

    #[test]
    fn a_case_of_given_values_is_the_plain_analysis() {
        // Nothing to solve: α, β given, no rates or deflections. The closed form must reproduce
        // `analyse` (the same lattice, unit solutions and Kutta–Joukowski loads) to rounding.
        let g = uav();
        let (a, b) = (3f64.to_radians(), 2f64.to_radians());
        let case = RunCase {
            beta: Drive::Value(b),
            ..RunCase::at_alpha(a, 0.0)
        };
        let s = solve_case(&g, &case, &Options::default()).unwrap();
        let plain = analyse(
            &g,
            &Condition {
                alpha: a,
                beta: b,
                mach: 0.0,
            },
            &Options::default(),
        )
        .unwrap();
        assert_eq!(s.iterations, 0);
        let t = (&s.analysis.totals, &plain.totals);
        for (x, y) in [
            (t.0.CL, t.1.CL),
            (t.0.CY, t.1.CY),
            (t.0.Cl, t.1.Cl),
            (t.0.Cm, t.1.Cm),
            (t.0.Cn, t.1.Cn),
            (t.0.CDi, t.1.CDi),
        ] {
            assert!((x - y).abs() < 1e-11, "{x} vs {y}");
        }
        for (name, v) in plain.body_axes.entries() {
            let ours = s.analysis.body_axes.get(&name.to_string()).unwrap();
            assert!(
                (ours - v).abs() < 1e-9 * (1.0 + v.abs()),
                "{name}: {ours} vs {v}"
            );
        }
        assert!((s.analysis.span_efficiency - plain.span_efficiency).abs() < 1e-10);
    }

    #[test]
    fn trim_meets_its_constraints_and_the_linear_prediction() {
        // alpha → CL = 0.5, elevator → Cm = 0: the solved totals meet the targets, and the
        // deflection agrees with the linear estimate from the untrimmed derivatives to first order.
        let g = uav();
        let case = RunCase {
            alpha: Drive::Coefficient(Coefficient::CL, 0.5),
            controls: vec![("elevator".into(), Drive::Coefficient(Coefficient::Cm, 0.0))],
            ..RunCase::at_alpha(0.0, 0.0)
        };
        let s = solve_case(&g, &case, &Options::default()).unwrap();
        assert!((s.analysis.totals.CL - 0.5).abs() < 1e-10);
        assert!(s.analysis.totals.Cm.abs() < 1e-10);
        assert!(s.iterations >= 2);
        let plain = analyse(
            &g,
            &Condition {
                alpha: s.alpha,
                beta: 0.0,
                mach: 0.0,
            },
            &Options::default(),
        )
        .unwrap();
        // Linear: Cm(α, δ) ≈ Cm(α, 0) + Cm_δ δ → δ ≈ −Cm(α, 0)/Cm_δ (file sign = dynstab's for
        // this elevator). The bilinear Γ makes Cm_δ depend on δ only weakly.
        let de = s
            .deflections
            .iter()
            .find(|(n, _)| n == "elevator")
            .unwrap()
            .1;
        let cm_d = plain.body_axes.get("Cm_de").unwrap();
        let linear = -plain.totals.Cm / cm_d;
        assert!(((de - linear) / linear).abs() < 0.05, "{de} vs {linear}");
    }

    #[test]
    fn an_unknown_control_or_an_impossible_constraint_is_an_error() {
        let g = uav();
        let case = RunCase {
            controls: vec![("flap".into(), Drive::Value(0.1))],
            ..RunCase::at_alpha(0.0, 0.0)
        };
        let msg = solve_case(&g, &case, &Options::default())
            .unwrap_err()
            .to_string();
        assert!(msg.contains("'flap'") && msg.contains("elevator"), "{msg}");
        // The rudder cannot trim the pitching moment of a symmetric state (zero Jacobian).
        let case = RunCase {
            controls: vec![("rudder".into(), Drive::Coefficient(Coefficient::Cm, 0.0))],
            ..RunCase::at_alpha(0.05, 0.0)
        };
        let msg = solve_case(&g, &case, &Options::default())
            .unwrap_err()
            .to_string();
        assert!(msg.contains("rudder"), "{msg}");
    }
}
