//! OpenVSP VSPAERO outputs: the `.stab` derivative table, the `.qstab`/`.pstab`/`.rstab`
//! unsteady derivatives, the `.polar` sweep and the `.history` of unsteady runs.
//!
//! **Axes.** VSPAERO's geometry frame is x aft, y right, z up (OpenVSP's), so its CFx, CFy,
//! CFz, CMx, CMy, CMz are dynstab's −CX, +CY, −CZ, −Cl, +Cm, −Cn. It also prints the moments
//! in the flight-mechanics sense, CMl = −CMx, CMm = CMy, CMn = −CMz (checked on every sample:
//! the columns are exact negatives), which are dynstab's Cl, Cm, Cn. CL, CD are wind axes as
//! in dynstab; CS is the wind-axis side force (CS_beta = CFy_beta + CD at β = 0), so dynstab's
//! body-axis CY is taken from CFy. Moments are about (Xcg_, Ycg_, Zcg_), normalised by Cref_
//! (pitch) and Bref_ (roll, yaw).
//!
//! **`.stab`.** One block per case, separated by a line of `*`; a `Name Value Units` header
//! (Sref_, Cref_, Bref_, Xcg_, Mach_, AoA_ (deg), Beta_ (deg), Rho_, Vinf_, rates), a table of
//! perturbed cases and the derivative matrix `Coef Total Alpha Beta p q r Mach U [controls]`:
//! per radian of α and β, and per radian of the nondimensional rates p̂ = pb/2V, q̂ = qc/2V,
//! r̂ = rb/2V (verified on the sample: the Pitch_Rate case's ΔCMm per rad/s divided by
//! c/2V reproduces the matrix's CMm_q to 6 digits), U per û = Δu/V.
//!
//! **`.qstab`, `.pstab`, `.rstab`.** The same header, then `C_(q + alpha_dot) value`
//! (`.qstab`), `C_p value` (`.pstab`) or `C_(r - beta_dot) value` (`.rstab`) lines from
//! VSPAERO's forced-oscillation run. From VSPAERO's source they are dynstab's derivatives in
//! dynstab's sign, taken as written ([`unsteady_sign`]); the published `.qstab` sample
//! (Kai2510/StabVSP) has the anti-damping sign that VSPAERO ≤ 6.4.3's one-step-late integral
//! produces, which [`unsteady_warnings`] reports.

use std::collections::BTreeMap;
use std::path::Path;

use crate::aero::LinearDerivatives;
use crate::aircraft::{
    Aircraft, ControlLimits, FlightCondition, FlyingQualitiesSpec, InitialState, MassProperties,
    Propulsion, Reference, Thrust,
};
use crate::error::{Error, Result, require_positive};
use crate::io::column_map::ColumnMapping;
use crate::table::Table;

/// One `.stab` (or `.qstab`...) block.
#[derive(Debug, Clone, PartialEq)]
pub struct StabCase {
    /// 1-based case number in the file.
    pub case: usize,
    /// Line where the block starts.
    pub line: usize,
    /// `Name Value` header entries (`Sref_`, `AoA_`, ...) and results (`SM`, `X_np`).
    pub values: BTreeMap<String, f64>,
    /// Derivative matrix columns after `Coef` (`Total`, `Alpha`, ..., controls).
    pub wrt: Vec<String>,
    /// Matrix rows: coefficient → values per `wrt` column.
    pub matrix: BTreeMap<String, Vec<f64>>,
    /// `.qstab`-style `C_(x + y) value` entries, as written.
    pub unsteady: BTreeMap<String, f64>,
}

impl StabCase {
    /// A header value, or an error naming the file, the block's line and the key.
    pub fn value(&self, key: &str, source: &str) -> Result<f64> {
        self.values.get(key).copied().ok_or_else(|| {
            Error::parse(
                source,
                Some(self.line),
                Some(key),
                format!("case {} has no '{key}' entry", self.case),
            )
        })
    }

    /// The derivative of coefficient `coef` with respect to `wrt` (`Total` = the base value).
    pub fn derivative(&self, coef: &str, wrt: &str, source: &str) -> Result<f64> {
        let j = self.wrt.iter().position(|w| w == wrt).ok_or_else(|| {
            Error::parse(
                source,
                Some(self.line),
                Some(wrt),
                format!(
                    "case {}: the derivative matrix has no column '{wrt}' (it has: {})",
                    self.case,
                    self.wrt.join(", ")
                ),
            )
        })?;
        let row = self.matrix.get(coef).ok_or_else(|| {
            Error::parse(
                source,
                Some(self.line),
                Some(coef),
                format!(
                    "case {}: the derivative matrix has no row '{coef}'",
                    self.case
                ),
            )
        })?;
        row.get(j).copied().ok_or_else(|| {
            Error::parse(
                source,
                Some(self.line),
                Some(coef),
                format!(
                    "case {}: the derivative row '{coef}' has no value for column '{wrt}'",
                    self.case
                ),
            )
        })
    }
}

/// Reads a `.stab`, `.qstab`, `.pstab` or `.rstab` file.
pub fn read_stab(path: &Path) -> Result<Vec<StabCase>> {
    let text = crate::files::read_input_text(path)?;
    parse_stab(&text, &path.display().to_string())
}

/// Parses `.stab`-family text into its cases.
pub fn parse_stab(text: &str, source: &str) -> Result<Vec<StabCase>> {
    let mut cases = Vec::new();
    let mut current: Option<StabCase> = None;
    let mut in_matrix = false;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        let n = i + 1;
        if line.starts_with("****") {
            cases.extend(current.take());
            current = Some(new_case(cases.len() + 1, n));
            in_matrix = false;
            continue;
        }
        if line.is_empty() || line.starts_with('#') {
            // The matrix's rows are contiguous: a comment after them (or a blank line) ends it;
            // the comments between the `Coef` line and the first row do not.
            let has_rows = current.as_ref().is_some_and(|c| !c.matrix.is_empty());
            if line.is_empty() || has_rows {
                in_matrix = false;
            }
            continue;
        }
        let case = current.get_or_insert_with(|| new_case(1, n));
        let tokens: Vec<&str> = line.split_whitespace().collect();
        // The line is not blank, so it has a first token.
        let [first, rest @ ..] = tokens.as_slice() else {
            continue;
        };
        let first = *first;
        if first == "Coef" {
            case.wrt = rest.iter().map(|s| s.to_string()).collect();
            in_matrix = true;
            continue;
        }
        if first == "Case" {
            in_matrix = false;
            continue;
        }
        if in_matrix {
            let values = numbers(rest, source, n, first)?;
            if values.len() != case.wrt.len() {
                return Err(Error::parse(
                    source,
                    Some(n),
                    Some(first),
                    format!(
                        "derivative row has {} values but the Coef line names {}",
                        values.len(),
                        case.wrt.len()
                    ),
                ));
            }
            case.matrix.insert(first.to_string(), values);
            continue;
        }
        if let Some(open) = line.find("_(") {
            // `CMm_(q + alpha_dot)   1.83`: the name runs to the closing parenthesis.
            let (before, after) = (
                line.get(..open).unwrap_or_default(),
                line.get(open..).unwrap_or_default(),
            );
            let Some((inside, tail)) = after.split_once(')') else {
                return Err(Error::parse(
                    source,
                    Some(n),
                    None,
                    "unclosed '(' in a name",
                ));
            };
            let name = format!("{before}{inside})")
                .split_whitespace()
                .collect::<Vec<_>>()
                .join(" ");
            let v = numbers(
                &tail.split_whitespace().collect::<Vec<_>>(),
                source,
                n,
                &name,
            )?;
            let Some(v) = v.first() else {
                return Err(Error::parse(source, Some(n), Some(&name), "no value"));
            };
            case.unsteady.insert(name, *v);
            continue;
        }
        // `Name Value Units` header lines and perturbation rows (`Base_Aero +0.000 n/a ...`):
        // only the name/value pairs are kept.
        if (1..=2).contains(&rest.len())
            && let Some(Ok(v)) = rest.first().map(|t| t.parse::<f64>())
        {
            if !v.is_finite() {
                return Err(Error::parse(
                    source,
                    Some(n),
                    Some(first),
                    "not a finite number",
                ));
            }
            case.values.insert(first.to_string(), v);
        }
    }
    cases.extend(current);
    cases.retain(|c| !c.values.is_empty() || !c.matrix.is_empty() || !c.unsteady.is_empty());
    if cases.is_empty() {
        return Err(Error::parse(
            source,
            None,
            None,
            "no VSPAERO case found (expected `****` separated blocks with Sref_, Cref_, ... and \
             a derivative matrix or `C_(q + alpha_dot)` lines)",
        ));
    }
    Ok(cases)
}

fn new_case(case: usize, line: usize) -> StabCase {
    StabCase {
        case,
        line,
        values: BTreeMap::new(),
        wrt: Vec::new(),
        matrix: BTreeMap::new(),
        unsteady: BTreeMap::new(),
    }
}

fn numbers(tokens: &[&str], source: &str, line: usize, field: &str) -> Result<Vec<f64>> {
    tokens
        .iter()
        .map(|t| {
            let v: f64 = t.parse().map_err(|_| {
                Error::parse(
                    source,
                    Some(line),
                    Some(field),
                    format!("'{t}' is not a number"),
                )
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(Error::parse(
                    source,
                    Some(line),
                    Some(field),
                    format!("'{t}' is not finite"),
                ))
            }
        })
        .collect()
}

/// What the `.stab` import needs besides the file.
#[derive(Debug, Clone, PartialEq)]
pub struct StabImport {
    /// Aircraft name.
    pub name: String,
    /// Mass and inertia about the CG (VSPAERO's Xcg_), SI.
    pub mass: MassProperties,
    /// Metres per VSPAERO length unit (`Lunit`: VSPAERO carries no unit).
    pub length_unit_m: f64,
    /// Reference speed, m/s; default Vinf_ × length unit.
    pub speed: Option<f64>,
    /// Altitude, m.
    pub altitude: f64,
    /// Constant density, kg/m³ (else ISA at the altitude).
    pub density: Option<f64>,
    /// Which control-group column of the derivative matrix is which dynstab control.
    pub controls: Vec<ControlGroup>,
}

/// A dynstab control mapped to a VSPAERO control-group column.
///
/// VSPAERO names the columns of its control groups `ConGrp_1`, `ConGrp_2`, … (the group's
/// index) and gives them per radian of the group's deflection (its `CalculateStabilityDerivatives`
/// divides by `Delta_Control_ · TORAD`); each surface of a group moves by the group angle times
/// that surface's deflection direction. Neither which group is the elevator, aileron or rudder
/// nor whether a positive group deflection is dynstab's positive deflection (δe and δa trailing
/// edge down — for δa the right aileron —, δr trailing edge left) is in the file, so the user
/// states both: `sign` = −1 when a positive group deflection is dynstab's negative one.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlGroup {
    /// `elevator`, `aileron` or `rudder`.
    pub control: String,
    /// The derivative-matrix column (`ConGrp_N`).
    pub column: String,
    /// +1 or −1: dynstab's deflection per unit group deflection.
    pub sign: f64,
}

impl ControlGroup {
    /// Parses `CONTROL=COLUMN` or `CONTROL=-COLUMN` (e.g. `elevator=ConGrp_1`,
    /// `aileron=-ConGrp_2`).
    pub fn parse(text: &str) -> Result<ControlGroup> {
        let Some((control, column)) = text.split_once('=') else {
            return Err(Error::InvalidInput(format!(
                "control mapping '{text}': expected CONTROL=COLUMN, e.g. elevator=ConGrp_1 or \
                 aileron=-ConGrp_2"
            )));
        };
        let control = control.trim().to_ascii_lowercase();
        if !["elevator", "aileron", "rudder"].contains(&control.as_str()) {
            return Err(Error::InvalidInput(format!(
                "control mapping '{text}': '{control}' is not elevator, aileron or rudder"
            )));
        }
        let column = column.trim();
        let (sign, column) = match column.strip_prefix('-') {
            Some(c) => (-1.0, c.trim()),
            None => (1.0, column),
        };
        if column.is_empty() {
            return Err(Error::InvalidInput(format!(
                "control mapping '{text}': no column name"
            )));
        }
        Ok(ControlGroup {
            control,
            column: column.to_string(),
            sign,
        })
    }
}

/// The aircraft of one `.stab` case, with notes on what was not carried over.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedAircraft {
    /// The validated aircraft (linear derivatives, body axes at the CG, per radian).
    pub aircraft: Aircraft,
    /// The TOML document, with a header saying where it came from.
    pub toml: String,
    /// Remarks.
    pub notes: Vec<String>,
}

/// Builds an aircraft from `.stab` case `case` (see the module documentation for the axes).
/// CL0, Cm0 and CD0 are the case's totals extrapolated linearly to α = 0; α̇ derivatives are 0
/// (a steady solution has none); control derivatives are taken from the control-group columns
/// named in `opts.controls` (elevator: CL, CD, Cm; aileron and rudder: CY = CFy, Cl = CMl,
/// Cn = CMn), the others listed in the notes.
pub fn stab_to_aircraft(
    case: &StabCase,
    opts: &StabImport,
    source: &str,
) -> Result<ImportedAircraft> {
    let unit = require_positive("length unit (metres per VSPAERO Lunit)", opts.length_unit_m)?;
    let d = |c: &str, w: &str| case.derivative(c, w, source);
    let alpha0 = case.value("AoA_", source)?.to_radians();
    let beta0 = case.value("Beta_", source)?;
    let mut notes = Vec::new();
    let aero = LinearDerivatives {
        CL0: d("CL", "Total")? - d("CL", "Alpha")? * alpha0,
        CL_alpha: d("CL", "Alpha")?,
        CL_q: d("CL", "q")?,
        CL_u: d("CL", "U").unwrap_or(0.0),
        CD0: d("CD", "Total")? - d("CD", "Alpha")? * alpha0,
        oswald: None,
        aspect_ratio: None,
        CD_alpha: d("CD", "Alpha")?,
        CD_u: d("CD", "U").unwrap_or(0.0),
        Cm0: d("CMm", "Total")? - d("CMm", "Alpha")? * alpha0,
        Cm_alpha: d("CMm", "Alpha")?,
        Cm_q: d("CMm", "q")?,
        Cm_u: d("CMm", "U").unwrap_or(0.0),
        CY_beta: d("CFy", "Beta")?,
        CY_p: d("CFy", "p")?,
        CY_r: d("CFy", "r")?,
        Cl_beta: d("CMl", "Beta")?,
        Cl_p: d("CMl", "p")?,
        Cl_r: d("CMl", "r")?,
        Cn_beta: d("CMn", "Beta")?,
        Cn_p: d("CMn", "p")?,
        Cn_r: d("CMn", "r")?,
        ..LinearDerivatives::default()
    };
    if beta0 != 0.0 {
        notes.push(format!(
            "the case is at Beta_ = {beta0} deg: dynstab's linear model takes the derivatives \
             about beta = 0"
        ));
    }
    let mut aero = aero;
    let mut seen: Vec<&str> = Vec::new();
    for g in &opts.controls {
        if seen.contains(&g.control.as_str()) {
            return Err(Error::InvalidInput(format!(
                "{source}: the {} is mapped twice",
                g.control
            )));
        }
        seen.push(&g.control);
        let dc = |coef: &str| Ok::<f64, Error>(g.sign * d(coef, &g.column)?);
        match g.control.as_str() {
            "elevator" => {
                aero.CL_de = dc("CL")?;
                aero.CD_de = dc("CD")?;
                aero.Cm_de = dc("CMm")?;
            }
            "aileron" => {
                aero.CY_da = dc("CFy")?;
                aero.Cl_da = dc("CMl")?;
                aero.Cn_da = dc("CMn")?;
            }
            _ => {
                aero.CY_dr = dc("CFy")?;
                aero.Cl_dr = dc("CMl")?;
                aero.Cn_dr = dc("CMn")?;
            }
        }
        notes.push(format!(
            "{} = {}{} (per rad of the group's deflection)",
            g.control,
            if g.sign < 0.0 { "-" } else { "" },
            g.column
        ));
    }
    let controls: Vec<&str> = case
        .wrt
        .iter()
        .map(String::as_str)
        .filter(|w| !["Total", "Alpha", "Beta", "p", "q", "r", "Mach", "U"].contains(w))
        .filter(|w| !opts.controls.iter().any(|g| g.column == *w))
        .collect();
    if !controls.is_empty() {
        notes.push(format!(
            "control-group columns not mapped (which is elevator, aileron, rudder is not in \
             the file; name them with --control elevator=ConGrp_N): {}",
            controls.join(", ")
        ));
    }
    notes.push("alpha-dot derivatives are 0: a steady VSPAERO solution has none".to_string());
    let speed = match opts.speed {
        Some(v) => v,
        None => case.value("Vinf_", source)? * unit,
    };
    let aircraft = Aircraft {
        name: opts.name.clone(),
        reference: Reference {
            area: case.value("Sref_", source)? * unit * unit,
            span: case.value("Bref_", source)? * unit,
            chord: case.value("Cref_", source)? * unit,
            // VSPAERO's moments are about Xcg_, which is where the CG is (mass.xcg unset).
            moment_reference: crate::aircraft::DEFAULT_MOMENT_REFERENCE,
        },
        mass: MassProperties {
            xcg: None,
            ..opts.mass
        },
        condition: FlightCondition {
            speed,
            altitude: opts.altitude,
            density: opts.density,
        },
        initial: InitialState::default(),
        propulsion: Propulsion::Simple(Thrust::Trim),
        aero: aero.into(),
        uncertainty: Default::default(),
        limits: ControlLimits::default(),
        flying_qualities: FlyingQualitiesSpec::default(),
        gravity: crate::atmosphere::G0,
        atmosphere: crate::atmosphere::AtmosphereModel::Isa,
    };
    aircraft.validate()?;
    let header = format!(
        "# Written by `dynstab import vspaero {source}` (case {}, AoA_ = {} deg, Beta_ = {} deg, Mach_ = {}).\n\
         # VSPAERO axes x aft, y right, z up -> dynstab body axes: Cl = CMl = -CMx, Cm = CMm = CMy, Cn = CMn = -CMz, CY = CFy.\n\
         # Derivatives per radian, rates per p̂ = pb/2V, q̂ = qc/2V, r̂ = rb/2V, about the VSPAERO Xcg_ (= the CG); 1 Lunit = {unit} m.\n\
         # CL0, Cm0, CD0 extrapolated linearly to alpha = 0; alpha-dot derivatives 0; controls: {}.\n",
        case.case,
        case.value("AoA_", source)?,
        beta0,
        case.values.get("Mach_").copied().unwrap_or(0.0),
        if opts.controls.is_empty() {
            "none mapped (derivatives 0)".to_string()
        } else {
            opts.controls
                .iter()
                .map(|g| {
                    format!(
                        "{} = {}{}",
                        g.control,
                        if g.sign < 0.0 { "-" } else { "" },
                        g.column
                    )
                })
                .collect::<Vec<_>>()
                .join(", ")
        },
    );
    let toml = format!("{header}{}", aircraft.to_toml_string()?);
    Ok(ImportedAircraft {
        aircraft,
        toml,
        notes,
    })
}

/// The sign dynstab applies to an unsteady-derivative file's values, by extension, and what
/// the convention rests on.
///
/// Read from OpenVSP's VSPAERO source (`VSP_Solver.C` setup of `P_ANALYSIS`/`Q_ANALYSIS`/
/// `R_ANALYSIS`, `COMPONENT_GROUP::UpdatePeriodicRates`, `vspaero.C`
/// `UnsteadyStabilityAndControlSolve`; VSPAERO 6.4.4 to 7.2.2): the whole geometry is turned
/// right-handedly by θ(t) = A sin ωt about the CG, about VSPAERO's −x (`.pstab`), +y
/// (`.qstab`) or −z (`.rstab`) axis — VSPAERO's axes are x aft, y right, z up, so these are
/// dynstab's body x (roll, right wing down), y (pitch, nose up) and z (yaw, nose right). The
/// free stream stays put, so the pitch motion changes α with q (hence `q + alpha_dot`) and the
/// yaw motion β = −ψ (hence `r - beta_dot`). Each value is the cosine (out-of-phase) Fourier
/// component of the coefficient over the motion's second cycle divided by k·A, with
/// k = ωb/2V (p, r) or ωc/2V (q): per radian of p̂ = pb/2V, q̂ = qc/2V, r̂ = rb/2V, dynstab's
/// rates, in dynstab's sign. The moments CMl = −CMx, CMm = CMy, CMn = −CMz are the body-axis
/// rolling, pitching and yawing moments in dynstab's sense and CFy the side force (+right).
/// So every file is taken as written (sign +1).
pub fn unsteady_sign(extension: &str) -> (f64, &'static str) {
    let convention = if extension.eq_ignore_ascii_case("qstab") {
        "as written: from VSPAERO's source (6.4.4+), the .qstab pitches the model by \
         A sin(wt) nose-up about body y with the free stream fixed, and each value is \
         (out-of-phase part)/(k A), k = wc/2V: C_q + C_alphadot per rad of qc/2V in dynstab's \
         sign (CMm = Cm nose-up, CMl = -CMx, CMn = -CMz)"
    } else if extension.eq_ignore_ascii_case("pstab") {
        "as written: from VSPAERO's source (6.4.4+), the .pstab rolls the model by A sin(wt) \
         right wing down about body x (VSPAERO -x) with the free stream fixed, and each value \
         is (out-of-phase part)/(k A), k = wb/2V: C_p per rad of pb/2V in dynstab's sign \
         (CMl = Cl = -CMx)"
    } else {
        "as written: from VSPAERO's source (6.4.4+), the .rstab yaws the model by A sin(wt) \
         nose right about body z (VSPAERO -z) with the free stream fixed (beta = -psi), and \
         each value is (out-of-phase part)/(k A), k = wb/2V: C_r - C_betadot per rad of \
         rb/2V in dynstab's sign (CMn = Cn = -CMz)"
    };
    (1.0, convention)
}

/// Warnings for unsteady derivatives with the wrong sign for damping: pitch damping
/// Cm_q+Cm_alphadot > 0, roll damping Cl_p > 0 or yaw damping Cn_r-Cn_betadot > 0. VSPAERO up
/// to 6.4.3 (OpenVSP before 2022-10-29) evaluated the cosine of its damping integral one time
/// step late (at (p + ½)Δt for the interval ending at pΔt), which adds −C_angle·sin(ωΔt)/k to
/// every value; with VSPAERO's coarse step that term can exceed the derivative and reverse its
/// sign, and the file does not say which version wrote it.
pub fn unsteady_warnings(cases: &[UnsteadyCase]) -> Vec<String> {
    let damping = ["Cm_q+Cm_alphadot", "Cl_p", "Cn_r-Cn_betadot"];
    let mut out = Vec::new();
    for c in cases {
        for d in c
            .derivatives
            .iter()
            .filter(|d| damping.contains(&d.name.as_str()))
        {
            if d.value > 0.0 {
                out.push(format!(
                    "case {}: {} = {} is positive (anti-damping); VSPAERO up to 6.4.3 \
                     (OpenVSP before 2022-10-29) took the out-of-phase integral one time step \
                     late, adding -(in-phase derivative)·sin(wΔt)/k to every value of such a \
                     file; if it was written by such a version these are not derivatives",
                    c.case, d.name, d.value
                ));
            }
        }
    }
    out
}

/// A `.polar` file: one whitespace header line, then one row per case.
pub fn parse_polar(text: &str, source: &str) -> Result<Table> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        return Err(Error::parse(source, Some(1), None, "empty .polar file"));
    };
    let names: Vec<String> = header.split_whitespace().map(str::to_string).collect();
    if !names.iter().any(|n| n == "AoA") {
        return Err(Error::parse(
            source,
            Some(1),
            Some("AoA"),
            "not a VSPAERO .polar header (no AoA column)",
        ));
    }
    Table::parse_whitespace_rows(names, lines.map(|(i, l)| (i + 1, l)), source)
}

/// The unsteady `.history` of a VSPAERO time-domain run: the table that starts at the header
/// line whose first name is `Time`, up to the first line that is not a row of numbers.
pub fn parse_history(text: &str, source: &str) -> Result<Table> {
    let lines: Vec<&str> = text.lines().collect();
    let Some((head, header)) = lines
        .iter()
        .enumerate()
        .find(|(_, l)| l.split_whitespace().next() == Some("Time"))
    else {
        return Err(Error::parse(
            source,
            None,
            Some("Time"),
            "no header line starting with 'Time': a VSPAERO .history of a steady run (Iter \
             first) holds no time history",
        ));
    };
    let names: Vec<String> = header.split_whitespace().map(str::to_string).collect();
    let rows = lines
        .iter()
        .enumerate()
        .skip(head + 1)
        .take_while(|(_, l)| {
            let t = l.trim();
            t.is_empty()
                || t.starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '+' || c == '.')
        })
        .map(|(i, l)| (i + 1, *l));
    Table::parse_whitespace_rows(names, rows, source)
}

/// VSPAERO column names → dynstab's (module documentation): the flight-mechanics moments
/// CMl, CMm, CMn when present, else the geometry-axis ones with their signs; totals (`...tot`)
/// of the `.history` as well.
pub fn column_mapping() -> Vec<ColumnMapping> {
    let axes = "VSPAERO axes x aft, y right, z up";
    let mut m = vec![ColumnMapping::new("t", "Time", 1.0, "VSPAERO time")];
    for (target, source, f, why) in [
        ("CL", "CL", 1.0, "wind axes"),
        ("CL", "CLtot", 1.0, "wind axes"),
        ("CD", "CD", 1.0, "wind axes"),
        ("CD", "CDtot", 1.0, "wind axes"),
        ("CY", "CFy", 1.0, axes),
        ("CY", "CFytot", 1.0, axes),
        ("Cl", "CMl", 1.0, "VSPAERO roll moment, = -CMx"),
        ("Cl", "CMxtot", -1.0, axes),
        ("Cl", "CMx", -1.0, axes),
        ("Cm", "CMm", 1.0, "VSPAERO pitch moment, = CMy"),
        ("Cm", "CMytot", 1.0, axes),
        ("Cm", "CMy", 1.0, axes),
        ("Cn", "CMn", 1.0, "VSPAERO yaw moment, = -CMz"),
        ("Cn", "CMztot", -1.0, axes),
        ("Cn", "CMz", -1.0, axes),
        ("CX", "CFxtot", -1.0, axes),
        ("CX", "CFx", -1.0, axes),
        ("CZ", "CFztot", -1.0, axes),
        ("CZ", "CFz", -1.0, axes),
    ] {
        m.push(ColumnMapping::new(target, source, f, why));
    }
    m
}

/// The kinds of VSPAERO file, told apart by extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VspFile {
    /// `.stab`: steady derivative matrix.
    Stab,
    /// `.qstab`, `.pstab`, `.rstab`: unsteady (oscillation) derivatives.
    Unsteady,
    /// `.polar`: one row per case.
    Polar,
    /// `.history`.
    History,
}

impl VspFile {
    /// The kind named by `path`'s extension, or an error listing the known ones.
    pub fn of_path(path: &Path) -> Result<VspFile> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        Ok(match ext.as_str() {
            "stab" => VspFile::Stab,
            "qstab" | "pstab" | "rstab" => VspFile::Unsteady,
            "polar" => VspFile::Polar,
            "history" => VspFile::History,
            _ => {
                return Err(Error::InvalidInput(format!(
                    "{}: not a VSPAERO output this reader knows (.stab, .qstab, .pstab, .rstab,                      .polar, .history)",
                    path.display()
                )));
            }
        })
    }
}

/// One unsteady derivative of a `.qstab`-family case, in dynstab's names and sign.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct UnsteadyDerivative {
    /// dynstab's name, e.g. `Cm_q+Cm_alphadot`.
    pub name: String,
    /// The file's name, e.g. `CMm_(q + alpha_dot)`.
    pub file_name: String,
    /// The value in dynstab's sign (per radian of the nondimensional rate).
    pub value: f64,
    /// The value as written.
    pub file_value: f64,
}

/// The unsteady derivatives of one case.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct UnsteadyCase {
    /// 1-based case number.
    pub case: usize,
    /// AoA_, deg.
    pub alpha_deg: Option<f64>,
    /// Beta_, deg.
    pub beta_deg: Option<f64>,
    /// The flight-mechanics coefficients' derivatives (CL, CD, CY from CFy, Cl, Cm, Cn).
    pub derivatives: Vec<UnsteadyDerivative>,
}

/// The unsteady derivatives in dynstab's names, with `sign` from [`unsteady_sign`].
pub fn unsteady_derivatives(cases: &[StabCase], sign: f64) -> Vec<UnsteadyCase> {
    let names = [
        ("CL", "CL"),
        ("CD", "CD"),
        ("CFy", "CY"),
        ("CMl", "Cl"),
        ("CMm", "Cm"),
        ("CMn", "Cn"),
    ];
    cases
        .iter()
        .map(|c| UnsteadyCase {
            case: c.case,
            alpha_deg: c.values.get("AoA_").copied(),
            beta_deg: c.values.get("Beta_").copied(),
            // A .pstab's `CMl_p value` lines have no parentheses and are read as name/value
            // pairs: the `C…_p` ones are its derivatives.
            derivatives: c
                .unsteady
                .iter()
                .chain(c.values.iter().filter(|(k, _)| k.ends_with("_p")))
                .filter_map(|(file_name, &v)| {
                    // `CMm_(q + alpha_dot)` (.qstab, .rstab) or `CMl_p` (.pstab).
                    let (coef, rest) = file_name
                        .split_once("_(")
                        .or_else(|| file_name.split_once('_'))?;
                    let (_, dynstab) = names.iter().find(|(n, _)| *n == coef)?;
                    // `q + alpha_dot`, `r - beta_dot`: each term named after the coefficient.
                    let mut name = String::new();
                    for (k, part) in rest.trim_end_matches(')').split(" + ").enumerate() {
                        for (j, t) in part.split(" - ").enumerate() {
                            let t = t.trim().replace("_dot", "dot");
                            let joint = match (k, j) {
                                (0, 0) => "",
                                (_, 0) => "+",
                                _ => "-",
                            };
                            name.push_str(&format!("{joint}{dynstab}_{t}"));
                        }
                    }
                    Some(UnsteadyDerivative {
                        name,
                        file_name: file_name.clone(),
                        value: sign * v,
                        file_value: v,
                    })
                })
                .collect(),
        })
        .collect()
}

/// Picks the `.stab` case: `case` (1-based) or the one at AoA_ = `alpha_deg`; with neither,
/// the only case, else an error listing the cases' angles.
pub fn pick_case<'c>(
    cases: &'c [StabCase],
    case: Option<usize>,
    alpha_deg: Option<f64>,
    source: &str,
) -> Result<&'c StabCase> {
    let listing = || {
        cases
            .iter()
            .map(|c| {
                format!(
                    "{}: AoA {} deg",
                    c.case,
                    c.values
                        .get("AoA_")
                        .map_or("?".to_string(), |a| a.to_string())
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    match (case, alpha_deg) {
        (Some(n), _) => cases.iter().find(|c| c.case == n).ok_or_else(|| {
            Error::InvalidInput(format!("{source} has no case {n} (cases: {})", listing()))
        }),
        (None, Some(a)) => cases
            .iter()
            .find(|c| c.values.get("AoA_").is_some_and(|v| (v - a).abs() < 1e-6))
            .ok_or_else(|| {
                Error::InvalidInput(format!(
                    "{source} has no case at AoA {a} deg (cases: {})",
                    listing()
                ))
            }),
        (None, None) => match cases {
            [only] => Ok(only),
            _ => Err(Error::InvalidInput(format!(
                "{source} holds {} cases; choose one with --case N or --alpha DEG ({})",
                cases.len(),
                listing()
            ))),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn malformed_matrix_row_names_line_and_field() {
        let text = "****\nSref_ 1.0 Lunit^2\nCoef Total Alpha\nCL 0.1 x\n";
        let msg = parse_stab(text, "a.stab").unwrap_err().to_string();
        assert!(
            msg.contains("a.stab, line 4") && msg.contains("'CL'") && msg.contains("'x'"),
            "{msg}"
        );
        let text = "****\nSref_ 1.0 Lunit^2\nCoef Total Alpha\nCL 0.1\n";
        let msg = parse_stab(text, "a.stab").unwrap_err().to_string();
        assert!(msg.contains("line 4") && msg.contains("1 values"), "{msg}");
        assert!(parse_stab("hello\n", "a.stab").is_err());
    }
}
