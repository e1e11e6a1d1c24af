//! SU2 outputs and settings: the `history.csv` of a time-domain run and the motion of its
//! configuration file (SU2 v6–v8).
//!
//! **History.** A header of quoted, padded names (`"Time_Iter","Outer_Iter","Inner_Iter",
//! "CD","CL","CSF","CMx","CMy","CMz",...`; v6 and older: `"Iteration"`, `"CLift"`, `"CDrag"`,
//! `"CSideForce"`), then one row per inner iteration when the output frequency is 1, so a
//! time step appears many times: the last row of each time step (its converged inner
//! iteration) is kept. A final time step whose inner loop stopped short of the others is
//! dropped (the run was stopped inside it). The time base is SU2's own motion clock,
//! `t = Time_Iter × TIME_STEP` (the mesh of time iteration n is moved to n·Δt, see
//! `CVolumetricMovement::Rigid_Pitching`); `Cur_Time` is used only when the step is unknown.
//!
//! **Axes and signs.** SU2's 3-D frame is x downstream (aft), y to starboard, z up: dynstab's
//! body frame (x forward, y right, z down) turned 180° about y. So CL, CD (wind axes) and the
//! side force CFy carry over; CMx = −Cl, CMy = +Cm, CMz = −Cn, CFx = −CX, CFz = −CZ. In 2-D the
//! frame is x aft, y up, z out of the plane towards the left wing: Cm = −CMz, CZ = −CFy. SU2
//! normalises every moment by the one `REF_LENGTH`, dynstab Cl and Cn by the span b and Cm by
//! the chord c, hence the factors L/b and L/c.
//!
//! **Motion** (`GRID_MOVEMENT= RIGID_MOTION`, or v6 `GRID_MOVEMENT_KIND`, or the
//! `SURFACE_PITCHING_*` forms): SU2 turns the mesh per step by
//! Δa = −A[sin(ωt_new + φ) − sin(ωt_old + φ)] about its x, y, z axes (right-handed rotation
//! matrix), i.e. a(t) = −A sin(ωt + φ) from the initial attitude. Mapped to dynstab:
//! pitch (SU2 y, 3-D) θ = −A sin(ωt + φ) = A sin(ωt + φ + π); roll (SU2 x) φ_b = +A sin(ωt + φ);
//! yaw (SU2 z, 3-D) ψ = +A sin(ωt + φ); pitch in 2-D (SU2 z) θ = +A sin(ωt + φ).
//! Amplitudes and phases are in degrees, ω in rad/s (SU2 config template).
//!
//! **Plunge** (`PLUNGING_OMEGA`/`PLUNGING_AMPL`, v6 `*_X/_Y/_Z`, older `SURFACE_PLUNGING_*`):
//! SU2 moves the mesh per step by Δx = −A[sin(ωt_new) − sin(ωt_old)] along its axes
//! (`CVolumetricMovement::Rigid_Plunging`, no phase), i.e. x_su2(t) = −A sin ωt, with the
//! moment origin moving with the mesh. A vertical plunge (SU2 z in 3-D, y in 2-D, both up) is
//! fitted as the angle of attack it induces. The free stream is V(cos α0 cos β0, sin β0,
//! sin α0 cos β0) (3-D; 2-D V(cos α0, sin α0)); the mesh moving up at ż_su2 changes the
//! relative air's vertical component by −ż_su2, so to first order
//! Δα = −ż_su2·cos α0/(V cos β0) = (Aω/V)(cos α0/cos β0) cos ωt. In dynstab's body axes
//! (z down) the plunge is z = −z_su2 = +A sin ωt and Δα = ż·κ/V, κ = cos α0/cos β0 — the same
//! relation as `dynstab oscillate --axis plunge` (Δα = ż/V, z down), and the fit is the same:
//! in-phase C_alpha, out-of-phase C_alphadot per rad of α̇c/2V. SU2's coefficients stay in
//! the free-stream wind axes; the quasi-steady rotation of the relative wind (CD·Δα in CL) and
//! its speed change (ż sin α0) are not removed.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::f64::consts::PI;
use std::path::Path;

use crate::aero::uvlm::motion::MotionAxis;
use crate::error::{Error, Result};
use crate::estimate::forced::{Axis, ForcedFit, PrescribedMotion};
use crate::estimate::oscillation::name_translation_derivatives;
use crate::io::column_map::ColumnMapping;
use crate::table::Table;

/// The converged rows of an SU2 history, one per time step.
#[derive(Debug, Clone, PartialEq)]
pub struct Su2History {
    /// SU2's columns (names unquoted and trimmed), one row per time step, with a first column
    /// `t` (s) when the time base is known.
    pub table: Table,
    /// Rows in the file.
    pub rows_read: usize,
    /// How `t` was obtained, when it was.
    pub time_base: Option<String>,
    /// Remarks (dropped rows, time offsets).
    pub notes: Vec<String>,
}

/// Whether SU2's header (first non-blank, non-comment line) looks like a history file.
pub fn looks_like_history(bytes: &[u8]) -> bool {
    let text = String::from_utf8_lossy(bytes.get(..4096).unwrap_or(bytes));
    let Some(first) = text.lines().find(|l| !l.trim().is_empty()) else {
        return false;
    };
    first.contains('"')
        && [
            "\"Time_Iter\"",
            "\"Inner_Iter\"",
            "\"Iteration\"",
            "\"Outer_Iter\"",
        ]
        .iter()
        .any(|k| first.replace(' ', "").contains(k))
}

/// Reads an SU2 history file; `time_step` (s, from the configuration) fixes the time base.
pub fn read_history(path: &Path, time_step: Option<f64>) -> Result<Su2History> {
    let bytes = crate::files::read_input(path)?;
    parse_history(&bytes, &path.display().to_string(), time_step)
}

/// Parses SU2 history text (see the module documentation).
pub fn parse_history(bytes: &[u8], source: &str, time_step: Option<f64>) -> Result<Su2History> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let (names, body_start, header_line) = header(bytes, source)?;
    let body = bytes.get(body_start..).unwrap_or_default();
    let all = Table::parse_body(names, body, header_line + 1, source)?;
    let rows_read = all.rows();
    let mut notes = Vec::new();
    let step_column = ["Time_Iter", "Iteration"]
        .into_iter()
        .find(|c| all.column(c).is_some());
    let Some(step_column) = step_column else {
        return Err(Error::parse(
            source,
            Some(header_line),
            Some("Time_Iter"),
            format!(
                "no time-step column (Time_Iter, or Iteration in SU2 ≤ 6): the history of a \
                 steady run cannot be a forced-oscillation record (the header has: {})",
                all.names.join(", ")
            ),
        ));
    };
    let keep = converged_rows(&all, step_column, &mut notes);
    let mut table = all.select_rows(&keep);
    if table.rows() < rows_read {
        notes.push(format!(
            "{rows_read} rows read, {} time steps kept (the last inner iteration of each)",
            table.rows()
        ));
    }
    let time_base = add_time(&mut table, step_column, time_step, &mut notes)?;
    Ok(Su2History {
        table,
        rows_read,
        time_base,
        notes,
    })
}

/// The quoted, padded header: names, the body's byte offset and the header's line number.
fn header(bytes: &[u8], source: &str) -> Result<(Vec<String>, usize, usize)> {
    let mut pos = 0;
    for (index, chunk) in bytes.split(|&b| b == b'\n').enumerate() {
        let line = index + 1;
        let text = String::from_utf8_lossy(chunk);
        let next = (pos + chunk.len() + 1).min(bytes.len());
        let trimmed = text.trim();
        if !trimmed.is_empty() && !trimmed.starts_with('#') {
            let mut names: Vec<String> = Vec::new();
            // Names taken, and the next suffix to try per repeated name: a header of thousands
            // of equal (e.g. empty) names stays linear (the fuzzing soak found one of 1,300
            // bytes taking seconds when each repeat searched the list from " #2" on).
            let mut taken: HashSet<String> = HashSet::new();
            let mut next_suffix: HashMap<String, usize> = HashMap::new();
            for n in trimmed.trim_end_matches(',').split(',') {
                let n = n.trim().trim_matches('"').trim();
                // SU2 8.6 writes "Time(sec)" twice (iteration and average wall time).
                let mut name = n.to_string();
                if taken.contains(&name) {
                    let k = next_suffix.entry(name.clone()).or_insert(2);
                    loop {
                        name = format!("{n} #{k}");
                        *k += 1;
                        if !taken.contains(&name) {
                            break;
                        }
                    }
                }
                taken.insert(name.clone());
                names.push(name);
            }
            return Ok((names, next, line));
        }
        pos = next;
    }
    Err(Error::parse(source, Some(1), None, "no header row"))
}

/// Row indices to keep: the last row of each run of equal time-step numbers; a final step
/// with fewer inner iterations than the step before it is dropped (stopped mid-step).
fn converged_rows(table: &Table, step_column: &str, notes: &mut Vec<String>) -> Vec<usize> {
    // Invariant: the caller found `step_column` in `table`.
    let steps = table.column(step_column).unwrap_or(&[]);
    let n = steps.len();
    // A row is kept when the next row's step differs, and the last row always.
    let mut keep: Vec<usize> = steps
        .windows(2)
        .enumerate()
        .filter_map(|(i, w)| match w {
            [a, b] if a != b => Some(i),
            _ => None,
        })
        .chain(n.checked_sub(1))
        .collect();
    let tail = match keep.as_slice() {
        [.., before, last] => Some((*before, *last)),
        _ => None,
    };
    if let (Some(inner), Some((before, last))) = (table.column("Inner_Iter"), tail)
        && let (Some(&inner_last), Some(&inner_before), Some(&step)) =
            (inner.get(last), inner.get(before), steps.get(last))
        && inner_last < inner_before
    {
        notes.push(format!(
            "the last time step ({step_column} {step}) stopped at inner iteration \
             {inner_last} of {inner_before}: dropped as unconverged"
        ));
        keep.pop();
    }
    keep
}

/// Adds the time column `t` (first) when the step is known or `Cur_Time` exists.
fn add_time(
    table: &mut Table,
    step_column: &str,
    time_step: Option<f64>,
    notes: &mut Vec<String>,
) -> Result<Option<String>> {
    let dt = match time_step {
        Some(dt) => Some((dt, "TIME_STEP of the configuration")),
        None => table
            .column("Time_Step")
            .and_then(|c| c.last().copied())
            .filter(|dt| *dt > 0.0)
            .map(|dt| (dt, "the Time_Step column")),
    };
    let (t, base): (Vec<f64>, String) = match (dt, table.column("Cur_Time")) {
        (Some((dt, from)), cur) => {
            // Invariant: the caller found `step_column` in `table`.
            let steps = table.column(step_column).unwrap_or(&[]);
            let t: Vec<f64> = steps.iter().map(|s| s * dt).collect();
            if let Some(cur) = cur {
                let offset = cur.last().copied().unwrap_or(0.0) - t.last().copied().unwrap_or(0.0);
                if offset.abs() > 1e-6 * dt.max(1e-300) * steps.len() as f64 {
                    notes.push(format!(
                        "Cur_Time runs {:.3} steps ahead of {step_column} × Δt; the motion \
                         clock {step_column} × Δt is used (SU2 moves the mesh of step n to n·Δt)",
                        offset / dt
                    ));
                }
            }
            (t, format!("{step_column} × Δt, Δt = {dt} s from {from}"))
        }
        (None, Some(cur)) => (cur.to_vec(), "the Cur_Time column".to_string()),
        (None, None) => return Ok(None),
    };
    table.names.insert(0, "t".to_string());
    table.columns.insert(0, t);
    Ok(Some(base))
}

/// The number of spatial dimensions of the run (SU2's axes differ between 2-D and 3-D).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Dimension {
    /// Airfoil: x aft, y up, z out of the plane (towards the left wing).
    Two,
    /// Aircraft: x aft, y starboard, z up.
    Three,
}

impl Dimension {
    /// A 2-D run's history has no CMx, CMy, CFz (or only zeros in them) but a CMz.
    pub fn detect(history: &Table) -> Dimension {
        let zero_or_absent = |n: &str| {
            history
                .column(n)
                .is_none_or(|c| c.iter().all(|v| *v == 0.0))
        };
        let has_cmz = history
            .column("CMz")
            .is_some_and(|c| c.iter().any(|v| *v != 0.0));
        if has_cmz && ["CMx", "CMy", "CFz"].into_iter().all(zero_or_absent) {
            Dimension::Two
        } else {
            Dimension::Three
        }
    }
}

/// SU2's column names → dynstab's, with the sign and reference-length factors (module
/// documentation). `ref_length` is SU2's REF_LENGTH, `chord` and `span` dynstab's c and b;
/// where c or b is unknown the coefficient stays per REF_LENGTH (the reason says so).
pub fn column_mapping(
    dim: Dimension,
    ref_length: Option<f64>,
    chord: Option<f64>,
    span: Option<f64>,
) -> Vec<ColumnMapping> {
    let ratio = |l: Option<f64>, name: &str| match (ref_length, l) {
        (Some(lr), Some(l)) if lr != l => (lr / l, format!("× REF_LENGTH/{name} = {lr}/{l}")),
        (Some(_), Some(_)) => (1.0, format!("REF_LENGTH = {name}")),
        _ => (1.0, format!("still per REF_LENGTH: give {name} to rescale")),
    };
    let (c_ratio, c_note) = ratio(chord, "c");
    let (b_ratio, b_note) = ratio(span, "b");
    let axes = match dim {
        Dimension::Three => "SU2 3-D axes x aft, y right, z up",
        Dimension::Two => "SU2 2-D axes x aft, y up",
    };
    let mut m = vec![ColumnMapping::new("t", "t", 1.0, "SU2 time base")];
    for (target, source) in [("CL", "CL"), ("CL", "CLift"), ("CD", "CD"), ("CD", "CDrag")] {
        m.push(ColumnMapping::new(
            target,
            source,
            1.0,
            "wind axes, as in SU2",
        ));
    }
    match dim {
        Dimension::Three => {
            m.push(ColumnMapping::new("CY", "CFy", 1.0, axes));
            m.push(ColumnMapping::new(
                "CY",
                "CSF",
                1.0,
                "SU2 side force, +y right",
            ));
            m.push(ColumnMapping::new(
                "CY",
                "CSideForce",
                1.0,
                "SU2 side force, +y right",
            ));
            m.push(ColumnMapping::new(
                "Cl",
                "CMx",
                -b_ratio,
                format!("{axes}; {b_note}"),
            ));
            m.push(ColumnMapping::new(
                "Cm",
                "CMy",
                c_ratio,
                format!("{axes}; {c_note}"),
            ));
            m.push(ColumnMapping::new(
                "Cn",
                "CMz",
                -b_ratio,
                format!("{axes}; {b_note}"),
            ));
            m.push(ColumnMapping::new("CX", "CFx", -1.0, axes));
            m.push(ColumnMapping::new("CZ", "CFz", -1.0, axes));
        }
        Dimension::Two => {
            m.push(ColumnMapping::new(
                "Cm",
                "CMz",
                -c_ratio,
                format!("{axes}; {c_note}"),
            ));
            m.push(ColumnMapping::new("CX", "CFx", -1.0, axes));
            m.push(ColumnMapping::new("CZ", "CFy", -1.0, axes));
        }
    }
    m
}

/// An SU2 configuration file: `KEY= value` lines, `%` comments.
#[derive(Debug, Clone, PartialEq)]
pub struct Su2Config {
    /// File name for messages.
    pub source: String,
    /// Upper-case key → (1-based line, raw value).
    keys: BTreeMap<String, (usize, String)>,
}

impl Su2Config {
    /// Reads a configuration file.
    pub fn read(path: &Path) -> Result<Su2Config> {
        let text = crate::files::read_input_text(path)?;
        Su2Config::parse(&text, &path.display().to_string())
    }

    /// Parses configuration text; a line that is neither blank, a comment nor `KEY= value`
    /// is an error naming it.
    pub fn parse(text: &str, source: &str) -> Result<Su2Config> {
        let mut keys = BTreeMap::new();
        for (i, raw) in text.lines().enumerate() {
            let line = raw.split('%').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let Some((k, v)) = line.split_once('=') else {
                return Err(Error::parse(
                    source,
                    Some(i + 1),
                    None,
                    format!("expected KEY= value, found '{line}'"),
                ));
            };
            keys.insert(k.trim().to_ascii_uppercase(), (i + 1, v.trim().to_string()));
        }
        Ok(Su2Config {
            source: source.to_string(),
            keys,
        })
    }

    /// The raw value of `key`.
    pub fn get(&self, key: &str) -> Option<&str> {
        self.keys.get(key).map(|(_, v)| v.as_str())
    }

    /// The numbers of `key` (separated by spaces, commas or parentheses), or an error naming
    /// the line and key.
    pub fn numbers(&self, key: &str) -> Result<Option<Vec<f64>>> {
        let Some((line, value)) = self.keys.get(key) else {
            return Ok(None);
        };
        let mut out = Vec::new();
        for tok in value
            .split(|c: char| c.is_whitespace() || c == ',' || c == '(' || c == ')')
            .filter(|t| !t.is_empty())
        {
            let v: f64 = tok.parse().map_err(|_| {
                Error::parse(
                    &self.source,
                    Some(*line),
                    Some(key),
                    format!("'{tok}' is not a number"),
                )
            })?;
            if !v.is_finite() {
                return Err(Error::parse(
                    &self.source,
                    Some(*line),
                    Some(key),
                    format!("'{tok}' is not a finite number"),
                ));
            }
            out.push(v);
        }
        Ok(Some(out))
    }

    /// The first number of `key`.
    pub fn number(&self, key: &str) -> Result<Option<f64>> {
        Ok(self.numbers(key)?.and_then(|v| v.first().copied()))
    }

    /// A 3-vector: `KEY= x y z` (v7+) or `KEY_X=`, `KEY_Y=`, `KEY_Z=` (v6); missing parts 0.
    pub fn vector3(&self, key: &str) -> Result<Option<[f64; 3]>> {
        if let Some(v) = self.numbers(key)? {
            let [x, y, z, ..] = v.as_slice() else {
                let line = self.keys.get(key).map(|(l, _)| *l);
                return Err(Error::parse(
                    &self.source,
                    line,
                    Some(key),
                    format!("expected three numbers (x y z), found {}", v.len()),
                ));
            };
            return Ok(Some([*x, *y, *z]));
        }
        let mut out = [0.0; 3];
        let mut any = false;
        for (slot, axis) in out.iter_mut().zip(["_X", "_Y", "_Z"]) {
            if let Some(v) = self.number(&format!("{key}{axis}"))? {
                *slot = v;
                any = true;
            }
        }
        Ok(any.then_some(out))
    }

    fn yes(&self, key: &str) -> bool {
        self.get(key)
            .is_some_and(|v| v.eq_ignore_ascii_case("YES") || v.eq_ignore_ascii_case("TRUE"))
    }
}

/// A single-axis pitching motion read from the configuration, in dynstab's convention.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Su2Motion {
    /// dynstab's oscillation axis.
    pub axis: Axis,
    /// SU2's axis letter (x, y, z).
    pub su2_axis: char,
    /// SU2's amplitude A (deg), ω (rad/s) and phase φ (deg) as written (0 for a plunge: its
    /// amplitude is in `plunge`).
    pub su2_amplitude_deg: f64,
    /// ω, rad/s.
    pub su2_omega: f64,
    /// φ, deg.
    pub su2_phase_deg: f64,
    /// dynstab's motion: angle = A sin(2πft + phase) about the body axis.
    #[serde(skip)]
    pub motion: PrescribedMotion,
    /// MOTION_ORIGIN, m (SU2 axes).
    pub origin: [f64; 3],
    /// The sign relation used, for the echo.
    pub relation: String,
    /// The plunge, when the motion is a vertical plunge fitted as the induced Δα (then `axis`
    /// is pitch, the fit's regressors are Δα and α̇, and `motion` is Δα(t) at the speed of
    /// the configuration).
    pub plunge: Option<Su2Plunge>,
}

/// A vertical SU2 plunge x_su2(t) = −A sin ωt (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Su2Plunge {
    /// PLUNGING_AMPL on the vertical axis, as written (mesh length unit, m).
    pub amplitude_m: f64,
    /// PLUNGING_OMEGA on the vertical axis, rad/s.
    pub omega: f64,
    /// κ = cos α0 / cos β0 (AOA, SIDESLIP_ANGLE of the configuration): Δα = κ·ż/V.
    pub kappa: f64,
}

impl Su2Plunge {
    /// The induced angle of attack at free-stream speed `speed` (m/s):
    /// Δα = (Aωκ/V) cos ωt = |Aωκ/V| sin(ωt + π/2 (or 3π/2 when Aω < 0)).
    pub fn induced_alpha(&self, speed: f64) -> Result<PrescribedMotion> {
        let speed =
            crate::error::require_positive("free-stream speed for the plunge (m/s)", speed)?;
        let a = self.amplitude_m * self.omega * self.kappa / speed;
        Ok(PrescribedMotion {
            amplitude: a.abs(),
            frequency_hz: self.omega.abs() / (2.0 * PI),
            phase: if a >= 0.0 { 0.5 * PI } else { 1.5 * PI },
        })
    }
}

impl Su2Motion {
    /// The prescribed motion of the fit: the rotation, or for a plunge the induced Δα at
    /// `speed` (m/s; `None`: the configuration's speed, already in `motion`).
    pub fn prescribed(&self, speed: Option<f64>) -> Result<PrescribedMotion> {
        match (self.plunge, speed) {
            (Some(p), Some(v)) => p.induced_alpha(v),
            _ => Ok(self.motion),
        }
    }

    /// Names a plunge fit's derivatives as the induced angle's (C_alpha, C_alphadot, as
    /// `dynstab oscillate --axis plunge` does) and says so in its notes; a rotation's fit is
    /// left as it is.
    pub fn name_fit(&self, fit: &mut ForcedFit) {
        if let Some(p) = self.plunge {
            name_translation_derivatives(fit, MotionAxis::Plunge);
            fit.notes.push(format!(
                "SU2 plunge along its {} axis (up), z_su2 = -A sin(wt), A = {} m, w = {} rad/s: \
                 fitted as the induced angle of attack Δα = -(dz_su2/dt)·κ/V (dynstab body z = \
                 -z_su2 = +A sin(wt), Δα = (dz/dt)·κ/V), κ = cos(alpha0)/cos(beta0) = {:.6}; \
                 amplitude_deg is Δα's amplitude; out-of-phase per rad of alphadot*c/2V",
                self.su2_axis, p.amplitude_m, p.omega, p.kappa
            ));
        }
    }
}

/// What a configuration says about a forced-oscillation run.
#[derive(Debug, Clone, PartialEq)]
pub struct Su2Setup {
    /// TIME_STEP (v7+) or UNST_TIMESTEP (v6), s.
    pub time_step: Option<f64>,
    /// The rotation, when the run pitches about one axis.
    pub motion: Su2Motion,
    /// REF_LENGTH (or v6 REF_LENGTH_MOMENT), m.
    pub ref_length: Option<f64>,
    /// REF_AREA, m² (0 in SU2 means "computed from the mesh").
    pub ref_area: Option<f64>,
    /// MACH_NUMBER.
    pub mach: Option<f64>,
    /// Free-stream speed, m/s (velocity keys, or Mach × speed of sound at the free-stream
    /// temperature).
    pub speed: Option<f64>,
    /// Remarks.
    pub notes: Vec<String>,
}

impl Su2Config {
    /// The forced-oscillation setup: a time-domain run with a rigid rotation about one axis, or
    /// a vertical plunge (fitted as the induced Δα). A configuration without time-domain keys
    /// (SU2 then runs steady), without grid motion, with a plunge that is not vertical or
    /// contradicts itself, or with several motions is an error saying so.
    pub fn forced_setup(&self, dim: Dimension) -> Result<Su2Setup> {
        let src = &self.source;
        let unsteady_v6 = self
            .get("UNSTEADY_SIMULATION")
            .map(|v| v.to_ascii_uppercase());
        let time_domain = self.yes("TIME_DOMAIN")
            || unsteady_v6
                .as_deref()
                .is_some_and(|v| v.contains("TIME_STEPPING"));
        if !time_domain {
            return Err(Error::Data(format!(
                "{src}: no time-domain keys (TIME_DOMAIN= YES, or UNSTEADY_SIMULATION= \
                 DUAL_TIME_STEPPING-… in SU2 ≤ 6): SU2 runs this configuration steady, so its \
                 history is not a forced oscillation"
            )));
        }
        let prefix = self.motion_prefix()?;
        let omega = self
            .vector3(&format!("{prefix}PITCHING_OMEGA"))?
            .unwrap_or([0.0; 3]);
        let ampl = self
            .vector3(&format!("{prefix}PITCHING_AMPL"))?
            .unwrap_or([0.0; 3]);
        let phase = self
            .vector3(&format!("{prefix}PITCHING_PHASE"))?
            .unwrap_or([0.0; 3]);
        let plunge_ampl = self
            .vector3(&format!("{prefix}PLUNGING_AMPL"))?
            .unwrap_or([0.0; 3]);
        let plunge_omega = self
            .vector3(&format!("{prefix}PLUNGING_OMEGA"))?
            .unwrap_or([0.0; 3]);
        // SU2 moves the mesh by −A sin(ωt + φ) with ω the angular frequency, rad/s: a negative
        // ω is no frequency (the sense of the motion is the amplitude's sign and the phase),
        // and is refused here, before any per-cycle work, as a non-finite one is by `numbers`.
        for (key, values) in [("PITCHING_OMEGA", omega), ("PLUNGING_OMEGA", plunge_omega)] {
            if let Some((k, w)) = values.iter().enumerate().find(|(_, w)| **w < 0.0) {
                let key = format!("{prefix}{key}");
                let line = self
                    .keys
                    .get(&key)
                    .or_else(|| self.keys.get(&format!("{key}_{}", ['X', 'Y', 'Z'][k])))
                    .map(|(l, _)| *l);
                return Err(Error::parse(
                    src,
                    line,
                    Some(&key),
                    format!(
                        "the angular frequency about SU2's {} axis is {w} rad/s: it must be \
                         positive (0 for an axis that does not move; the sense of the motion is \
                         the amplitude's sign and the phase)",
                        ['x', 'y', 'z'][k]
                    ),
                ));
            }
        }
        // (axis, amplitude, ω, phase) of each axis that rotates.
        let active: Vec<(usize, f64, f64, f64)> = ampl
            .iter()
            .zip(&omega)
            .zip(&phase)
            .enumerate()
            .filter(|(_, ((a, w), _))| **a != 0.0 && **w != 0.0)
            .map(|(k, ((a, w), p))| (k, *a, *w, *p))
            .collect();
        let plunging = self.plunge_axes(prefix, plunge_ampl, plunge_omega)?;
        let mut motion = match (active.as_slice(), plunging.as_slice()) {
            ([(k, k_ampl, k_omega, k_phase)], []) => {
                su2_motion(dim, *k, *k_ampl, *k_omega, *k_phase)?
            }
            ([], [(k, a, w)]) => self.plunge_motion(dim, prefix, *k, *a, *w)?,
            ([], []) => {
                return Err(Error::Data(format!(
                    "{src}: {prefix}PITCHING_AMPL/{prefix}PITCHING_OMEGA and \
                     {prefix}PLUNGING_AMPL/{prefix}PLUNGING_OMEGA give no motion (amplitude or \
                     frequency zero on every axis)"
                )));
            }
            _ => {
                return Err(Error::Data(format!(
                    "{src}: combined motion (rotation about several axes, plunge along several \
                     axes, or rotation with plunge): fit forced needs a single-axis oscillation"
                )));
            }
        };
        let origin = self
            .vector3(&format!("{prefix}MOTION_ORIGIN"))?
            .unwrap_or([0.0; 3]);
        motion.origin = origin;
        let mut notes = Vec::new();
        let moment = self.vector3("REF_ORIGIN_MOMENT")?.unwrap_or([0.0; 3]);
        if moment != origin {
            notes.push(format!(
                "MOTION_ORIGIN {origin:?} differs from REF_ORIGIN_MOMENT {moment:?}: the moments \
                 are about the moment origin, the rotation about the motion origin"
            ));
        }
        let time_step = match self.number("TIME_STEP")? {
            Some(dt) => Some(dt),
            None => self.number("UNST_TIMESTEP")?,
        };
        let ref_length = match self.number("REF_LENGTH")? {
            Some(l) => Some(l),
            None => self.number("REF_LENGTH_MOMENT")?,
        };
        Ok(Su2Setup {
            time_step: time_step.filter(|dt| *dt > 0.0),
            motion,
            ref_length: ref_length.filter(|l| *l > 0.0),
            ref_area: self.number("REF_AREA")?,
            mach: self.number("MACH_NUMBER")?,
            speed: self.speed()?,
            notes,
        })
    }

    /// `""` for the grid's rigid motion, `"SURFACE_"` for the older surface-motion keys.
    fn motion_prefix(&self) -> Result<&'static str> {
        let grid = self
            .get("GRID_MOVEMENT")
            .unwrap_or("NONE")
            .to_ascii_uppercase();
        let kind = self
            .get("GRID_MOVEMENT_KIND")
            .unwrap_or("")
            .to_ascii_uppercase();
        if grid.contains("RIGID_MOTION") || (grid == "YES" && kind.contains("RIGID_MOTION")) {
            return Ok("");
        }
        if [
            "SURFACE_PITCHING_OMEGA",
            "SURFACE_PITCHING_OMEGA_X",
            "SURFACE_PLUNGING_OMEGA",
            "SURFACE_PLUNGING_OMEGA_Z",
        ]
        .into_iter()
        .any(|k| self.get(k).is_some())
        {
            return Ok("SURFACE_");
        }
        Err(Error::Data(format!(
            "{}: no rigid motion (GRID_MOVEMENT= {grid}{}): the configuration does not \
             oscillate the model",
            self.source,
            if kind.is_empty() {
                String::new()
            } else {
                format!(", GRID_MOVEMENT_KIND= {kind}")
            }
        )))
    }

    /// The plunging axes (axis, A, ω); an amplitude without a frequency is a contradiction
    /// and an error naming the keys.
    fn plunge_axes(
        &self,
        prefix: &str,
        ampl: [f64; 3],
        omega: [f64; 3],
    ) -> Result<Vec<(usize, f64, f64)>> {
        let mut out = Vec::new();
        for (k, (a, w)) in ampl.iter().zip(&omega).enumerate() {
            let letter = ['x', 'y', 'z'].get(k).copied().unwrap_or('?');
            match (*a != 0.0, *w != 0.0) {
                (true, true) => out.push((k, *a, *w)),
                // No amplitude: SU2 moves nothing, whatever the frequency.
                (false, _) => {}
                (true, false) => {
                    return Err(Error::Data(format!(
                        "{}: {prefix}PLUNGING_AMPL asks for a {a} m plunge along SU2's {letter} \
                         axis but {prefix}PLUNGING_OMEGA is 0 there, so SU2 does not move the \
                         mesh (x = -A sin(wt) = 0): the plunge contradicts itself",
                        self.source
                    )));
                }
            }
        }
        Ok(out)
    }

    /// A plunge along SU2 axis `k`: only the vertical one (3-D z, 2-D y, both up) is fitted,
    /// as the induced Δα at the configuration's speed (module documentation).
    fn plunge_motion(
        &self,
        dim: Dimension,
        prefix: &str,
        k: usize,
        ampl: f64,
        omega: f64,
    ) -> Result<Su2Motion> {
        let src = &self.source;
        let letter = ['x', 'y', 'z'].get(k).copied().unwrap_or('?');
        let vertical = match dim {
            Dimension::Three => 2,
            Dimension::Two => 1,
        };
        if k != vertical {
            return Err(Error::Data(format!(
                "{src}: {prefix}PLUNGING_AMPL plunges along SU2's {letter} axis; fit forced fits \
                 the vertical plunge only (SU2 {} in {}), as the angle of attack it induces",
                if vertical == 2 { 'z' } else { 'y' },
                if dim == Dimension::Three {
                    "3-D"
                } else {
                    "2-D"
                }
            )));
        }
        if self
            .get("SYSTEM_MEASUREMENTS")
            .is_some_and(|v| v.trim().eq_ignore_ascii_case("US"))
        {
            return Err(Error::Data(format!(
                "{src}: SYSTEM_MEASUREMENTS= US: the plunge amplitude is in feet and the \
                 free-stream speed would need US units; fit forced reads SI plunge runs only"
            )));
        }
        let alpha0 = self.number("AOA")?.unwrap_or(0.0).to_radians();
        let beta0 = self.number("SIDESLIP_ANGLE")?.unwrap_or(0.0).to_radians();
        let kappa = alpha0.cos() / beta0.cos();
        if !(kappa.is_finite() && kappa > 1e-3) {
            return Err(Error::Data(format!(
                "{src}: AOA {} deg and SIDESLIP_ANGLE {} deg leave a vertical plunge no \
                 angle of attack to induce",
                alpha0.to_degrees(),
                beta0.to_degrees()
            )));
        }
        let plunge = Su2Plunge {
            amplitude_m: ampl,
            omega,
            kappa,
        };
        let Some(speed) = self.speed()? else {
            return Err(Error::Data(format!(
                "{src}: the plunge's induced angle Δα = ż/V needs the free-stream speed: give \
                 MACH_NUMBER (and FREESTREAM_TEMPERATURE) or FREESTREAM_VELOCITY"
            )));
        };
        Ok(Su2Motion {
            axis: Axis::Pitch,
            su2_axis: letter,
            su2_amplitude_deg: 0.0,
            su2_omega: omega,
            su2_phase_deg: 0.0,
            motion: plunge.induced_alpha(speed)?,
            origin: [0.0; 3],
            relation: format!(
                "SU2 plunges the mesh by z_su2 = -A sin(wt) along its {letter} axis (up); dynstab \
                 body z = -z_su2 = +A sin(wt) (down), induced alpha = (dz/dt)·κ/V = \
                 (A w κ/V) cos(wt), κ = cos(AOA)/cos(SIDESLIP_ANGLE) = {kappa:.6}"
            ),
            plunge: Some(plunge),
        })
    }

    /// Free-stream speed: a velocity vector's magnitude, or Mach × √(γRT).
    fn speed(&self) -> Result<Option<f64>> {
        for key in ["FREESTREAM_VELOCITY", "INC_VELOCITY_INIT"] {
            if let Some(v) = self.numbers(key)? {
                let s = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                if s > 0.0 {
                    return Ok(Some(s));
                }
            }
        }
        let Some(mach) = self.number("MACH_NUMBER")?.filter(|m| *m > 0.0) else {
            return Ok(None);
        };
        let t = self.number("FREESTREAM_TEMPERATURE")?.unwrap_or(288.15);
        let gamma = self.number("GAMMA_VALUE")?.unwrap_or(1.4);
        let r = self.number("GAS_CONSTANT")?.unwrap_or(287.058);
        Ok(Some(mach * (gamma * r * t).sqrt()))
    }
}

/// SU2's rotation about axis `k` mapped to dynstab's axis and motion (module documentation).
fn su2_motion(
    dim: Dimension,
    k: usize,
    ampl_deg: f64,
    omega: f64,
    phase_deg: f64,
) -> Result<Su2Motion> {
    let letter = ['x', 'y', 'z'][k];
    // sign: dynstab angle = sign × SU2 rotation a(t), and a(t) = −A sin(ωt + φ).
    let (axis, sign) = match (dim, k) {
        (Dimension::Three, 0) => (Axis::Roll, -1.0),
        (Dimension::Three, 1) => (Axis::Pitch, 1.0),
        (Dimension::Three, _) => (Axis::Yaw, -1.0),
        (Dimension::Two, 2) => (Axis::Pitch, -1.0),
        (Dimension::Two, _) => {
            return Err(Error::Data(format!(
                "a 2-D run can only pitch about z, but PITCHING_AMPL is set about {letter}"
            )));
        }
    };
    // angle = sign·(−A sin(ωt + φ)) = A sin(ωt + φ + π·[sign > 0]).
    let extra = if sign > 0.0 { PI } else { 0.0 };
    let phase = (phase_deg.to_radians() + extra).rem_euclid(2.0 * PI);
    let angle = axis.angle_name();
    let relation = format!(
        "SU2 turns the mesh by a = -A sin(wt + phi) about its {letter} axis; dynstab {angle} = {}a = {}A sin(wt + phi)",
        if sign > 0.0 { "+" } else { "-" },
        if sign > 0.0 { "-" } else { "+" },
    );
    Ok(Su2Motion {
        axis,
        su2_axis: letter,
        su2_amplitude_deg: ampl_deg,
        su2_omega: omega,
        su2_phase_deg: phase_deg,
        motion: PrescribedMotion {
            amplitude: ampl_deg.abs().to_radians(),
            frequency_hz: omega.abs() / (2.0 * PI),
            phase: if (ampl_deg < 0.0) != (omega < 0.0) {
                (phase + PI).rem_euclid(2.0 * PI)
            } else {
                phase
            },
        },
        origin: [0.0; 3],
        relation,
        plunge: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repeated_inner_iterations_keep_the_last() {
        let text = b"\"Time_Iter\",\"Outer_Iter\",\"Inner_Iter\",     \"CL\"     ,   \"CMy\"   \n\
            0, 0, 0, 0.1, 0.01\n0, 0, 1, 0.2, 0.02\n1, 0, 0, 0.3, 0.03\n1, 0, 1, 0.4, 0.04\n\
            2, 0, 0, 0.5, 0.05\n";
        let h = parse_history(text, "history.csv", Some(0.01)).unwrap();
        assert_eq!(h.rows_read, 5);
        assert_eq!(h.table.column("CL").unwrap(), &[0.2, 0.4]);
        assert_eq!(h.table.column("t").unwrap(), &[0.0, 0.01]);
        assert!(
            h.notes.iter().any(|n| n.contains("unconverged")),
            "{:?}",
            h.notes
        );
    }

    #[test]
    fn motion_sign_per_axis() {
        // 3-D pitch about y: θ = −A sin(ωt + φ): phase φ + π.
        let m = su2_motion(Dimension::Three, 1, 2.0, 10.0, 0.0).unwrap();
        assert_eq!(m.axis, Axis::Pitch);
        assert!((m.motion.phase - PI).abs() < 1e-12);
        let m = su2_motion(Dimension::Three, 0, 2.0, 10.0, 30.0).unwrap();
        assert_eq!(m.axis, Axis::Roll);
        assert!((m.motion.phase - 30f64.to_radians()).abs() < 1e-12);
        let m = su2_motion(Dimension::Two, 2, 1.0, 10.0, 0.0).unwrap();
        assert_eq!(m.axis, Axis::Pitch);
        assert!(m.motion.phase.abs() < 1e-12);
    }
}
