//! `dynstab oscillate`: forced oscillation of a geometry in the unsteady vortex lattice, fitted
//! like `dynstab fit forced` (docs/uvlm.md); a list of frequencies runs a sweep in parallel.
//! With a base aircraft, [`unsteady_aircraft`] runs the five motions at one reduced frequency
//! and writes their derivatives into a copy of it (`--write-aero`).

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::aero::uvlm::{MotionAxis, WakeModel};
use crate::aircraft::Aircraft;
use crate::error::{Error, Result, ResultExt, require_finite, require_positive};
use crate::estimate::forced::{CycleSelection, ForcedRecord};
use crate::estimate::oscillation::{
    ForcedOscillation, Frequency, OscillationSpec, UnsteadyDerivatives,
};
use crate::geometry::{Geometry, Lattice};
use crate::io::history_csv;
use crate::report::figure::Figure;
use crate::table::Table;

/// The wake model (`--wake`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WakeChoice {
    /// Frozen along the mean free stream.
    #[default]
    Prescribed,
    /// Nodes convected with the local velocity (vortex core `core_radius`).
    Free,
}

/// The options of `dynstab oscillate`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct OscillateRequest {
    /// Geometry: an AVL `.avl` file, a dynstab geometry `.toml`, or a built-in name.
    pub geometry: String,
    /// Motion: rotation about body y/x/z (`pitch`/`roll`/`yaw`) after the mean pitch α0, or
    /// translation along the flight-path Z (`plunge`, down) or Y (`lateral`, right). Required
    /// by [`run`]; [`unsteady_aircraft`] runs all five.
    pub axis: Option<MotionAxis>,
    /// Amplitude: degrees for pitch/roll/yaw, metres for plunge/lateral.
    pub amplitude: Option<f64>,
    /// Frequencies f, Hz; more than one runs a sweep in parallel.
    pub frequency: Vec<f64>,
    /// Reduced frequencies k = ωc/2V (pitch, plunge) or ωb/2V (roll, yaw, lateral); more than
    /// one runs a sweep in parallel.
    pub reduced_frequency: Vec<f64>,
    /// Mean angle of attack α0, degrees.
    pub alpha: f64,
    /// Flight speed V, m/s (needed with `frequency`; default 1 with `reduced_frequency`: the
    /// coefficients depend on k only).
    pub speed: Option<f64>,
    /// Pivot of the rotations, body axes, geometry units (default: the moment reference
    /// point).
    pub pivot: Option<[f64; 3]>,
    /// Cycles to run (the last is fitted).
    pub cycles: usize,
    /// Time steps per cycle (default: from `courant`).
    pub steps_per_cycle: Option<usize>,
    /// Convective Courant number V∆t/∆x (∆x the mean chordwise panel length) setting the
    /// steps per cycle when `steps_per_cycle` is not given (24 to 2,000 steps).
    pub courant: f64,
    /// Wake model.
    pub wake: WakeChoice,
    /// Wake length kept before its steady horseshoe tail, reference chords.
    pub wake_length: f64,
    /// Free-wake vortex core radius, reference chords.
    pub core_radius: f64,
    /// Complete cycles to fit: `last`, a number N (the last N) or `all`.
    pub fit_cycles: String,
    /// Skip the convergence run at half the steps per cycle.
    pub no_coarse_check: bool,
    /// Keep every prescribed-wake row's influence on its own instead of grouping the far rows
    /// into polynomial blocks (several times slower; the grouping changes the derivatives by
    /// about 1e-7 of their size).
    pub exact_wake: bool,
    /// A CSV time series of the motion instead of a sine: `t` (s) and `theta`/`phi`/`psi`
    /// (deg) or `z`/`y` (m) for the axis; the time step is its sampling step.
    pub motion_file: Option<PathBuf>,
    /// Threads for the LU factorisation (0: all).
    pub threads: usize,
    /// The aircraft (file or built-in) whose mass, flight condition, CL0, Cm0, drag and
    /// control derivatives [`unsteady_aircraft`] keeps (`--write-aero`).
    pub base_aircraft: Option<String>,
}

impl Default for OscillateRequest {
    fn default() -> Self {
        OscillateRequest {
            geometry: String::new(),
            axis: None,
            amplitude: None,
            frequency: Vec::new(),
            reduced_frequency: Vec::new(),
            alpha: 0.0,
            speed: None,
            pivot: None,
            cycles: 4,
            steps_per_cycle: None,
            courant: 1.0,
            wake: WakeChoice::Prescribed,
            wake_length: 20.0,
            core_radius: 0.02,
            fit_cycles: "last".into(),
            no_coarse_check: false,
            exact_wake: false,
            motion_file: None,
            threads: 1,
            base_aircraft: None,
        }
    }
}

impl OscillateRequest {
    /// The files this run reads (an output must never replace one of them).
    pub fn files(&self) -> Vec<PathBuf> {
        let mut files = vec![PathBuf::from(&self.geometry)];
        files.extend(self.motion_file.clone());
        files.extend(self.base_aircraft.as_ref().map(PathBuf::from));
        files
    }

    /// How many oscillations [`run`] makes (one per frequency; one for a motion file).
    pub fn run_count(&self) -> usize {
        self.frequency
            .len()
            .max(self.reduced_frequency.len())
            .max(1)
    }

    /// The wake model on `geometry` (the free wake's core radius in metres).
    fn wake_model(&self, geometry: &Geometry) -> Result<WakeModel> {
        Ok(match self.wake {
            WakeChoice::Prescribed => WakeModel::Prescribed,
            WakeChoice::Free => WakeModel::Free {
                core_radius: require_positive("--core-radius", self.core_radius)?
                    * geometry.reference.chord,
            },
        })
    }
}

/// Every value of a frequency list positive.
fn positive_list(values: &[f64], flag: &str) -> Result<()> {
    match values.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
        Some(v) => Err(Error::Request(format!(
            "{flag}: every value must be a positive number, got {v}"
        ))),
        None => Ok(()),
    }
}

/// The motion series of `motion_file`: t and the axis' column, converted to rad or m.
fn motion_series(path: &Path, axis: MotionAxis) -> Result<(Vec<f64>, Vec<f64>)> {
    let table = Table::read(path)?;
    let t = table.require_increasing("t")?.to_vec();
    let (name, scale) = match axis {
        MotionAxis::Pitch => ("theta", 1f64.to_radians()),
        MotionAxis::Roll => ("phi", 1f64.to_radians()),
        MotionAxis::Yaw => ("psi", 1f64.to_radians()),
        MotionAxis::Plunge => ("z", 1.0),
        MotionAxis::Lateral => ("y", 1.0),
    };
    let v = table.require(name)?.iter().map(|x| x * scale).collect();
    Ok((t, v))
}

/// The oscillations of a geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct OscillateOutcome {
    /// The geometry as requested (file or built-in name).
    pub argument: String,
    /// The geometry's name.
    pub geometry: String,
    /// One run per frequency, in the request's order.
    pub runs: Vec<ForcedOscillation>,
}

/// The `oscillate --json` document: the run of one frequency, or the list of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum OscillateDocument<'a> {
    /// One frequency.
    One(&'a ForcedOscillation),
    /// A sweep.
    Sweep(&'a [ForcedOscillation]),
}

impl OscillateOutcome {
    /// The document: the run itself for one frequency, the list of runs for a sweep.
    pub fn document(&self) -> OscillateDocument<'_> {
        match self.runs.as_slice() {
            [one] => OscillateDocument::One(one),
            runs => OscillateDocument::Sweep(runs),
        }
    }

    /// The coefficient history of run `i` as CSV (the `fit forced` record format), with two
    /// comment lines saying what was run.
    pub fn history_csv(&self, i: usize) -> Result<String> {
        let r = self.run(i)?;
        let comments = vec![
            format!(
                "dynstab oscillate {} --axis {}: unsteady vortex lattice, {} wake",
                self.argument,
                r.motion_axis.name(),
                r.solver.wake
            ),
            format!(
                "f = {} Hz, {}, alpha0 = {} deg, V = {} m/s; t in s, angle column in deg, CL CD in the flight-path frame, CY Cl Cm Cn body axes",
                r.fit.frequency_hz, r.reduced_frequency_definition, r.mean_alpha_deg, r.speed_m_s
            ),
        ];
        Ok(history_csv::table_csv(&r.table, &comments))
    }

    /// The record of run `i` (its history read back as a `fit forced` record).
    pub fn record(&self, i: usize) -> Result<ForcedRecord<'_>> {
        self.run(i)?.record()
    }

    /// Hysteresis loops of run `i`.
    pub fn hysteresis_loops(&self, i: usize) -> Result<Figure> {
        let r = self.run(i)?;
        Ok(crate::report::figures::hysteresis_loops(
            &r.record()?,
            &r.fit,
        ))
    }

    fn run(&self, i: usize) -> Result<&ForcedOscillation> {
        self.runs
            .get(i)
            .ok_or_else(|| Error::Request(format!("run {i} of {} runs", self.runs.len())))
    }
}

/// Runs `dynstab oscillate`.
pub fn run(request: &OscillateRequest) -> Result<OscillateOutcome> {
    run_with_progress(request, &|| {})
}

/// [`run`], calling `done` after each oscillation of the sweep (from the worker threads).
pub fn run_with_progress(
    request: &OscillateRequest,
    done: &(dyn Fn() + Sync),
) -> Result<OscillateOutcome> {
    let a = request;
    let geometry = Geometry::load(&a.geometry)?;
    let Some(axis) = a.axis else {
        return Err(Error::Request(
            "--axis is required (pitch, roll, yaw, plunge or lateral)".into(),
        ));
    };
    let series = match &a.motion_file {
        Some(p) => Some(motion_series(p, axis)?),
        None => None,
    };
    let hz = !a.frequency.is_empty();
    let reduced = !a.reduced_frequency.is_empty();
    let frequencies: Vec<Frequency> = match (hz, reduced, &series) {
        (true, false, _) => {
            positive_list(&a.frequency, "--frequency")?;
            a.frequency.iter().copied().map(Frequency::Hz).collect()
        }
        (false, true, _) => {
            positive_list(&a.reduced_frequency, "--reduced-frequency")?;
            a.reduced_frequency
                .iter()
                .copied()
                .map(Frequency::Reduced)
                .collect()
        }
        (false, false, Some(_)) => vec![Frequency::Hz(1.0)],
        (false, false, None) => {
            return Err(Error::Request(
                "give --frequency HZ or --reduced-frequency K".into(),
            ));
        }
        (true, true, _) => {
            return Err(Error::Request(
                "give either --frequency or --reduced-frequency".into(),
            ));
        }
    };
    let speed = match (a.speed, hz) {
        (Some(v), _) => require_positive("--speed", v)?,
        (None, true) => {
            return Err(Error::Request(
                "--frequency (Hz) needs the flight speed --speed (m/s)".into(),
            ));
        }
        (None, false) if series.is_some() => {
            return Err(Error::Request("--motion-file needs --speed (m/s)".into()));
        }
        (None, false) => 1.0,
    };
    let amplitude = match (a.amplitude, &series) {
        (Some(v), _) => {
            let v = require_positive("--amplitude", v)?;
            if axis.is_translation() {
                v
            } else {
                v.to_radians()
            }
        }
        (None, Some(_)) => 1.0,
        (None, None) => {
            return Err(Error::Request(format!(
                "give --amplitude ({})",
                if axis.is_translation() { "m" } else { "deg" }
            )));
        }
    };
    if let Some(p) = a.pivot
        && p.iter().any(|x| !x.is_finite())
    {
        return Err(Error::Request(format!(
            "--pivot needs three finite numbers X,Y,Z, got '{},{},{}'",
            p[0], p[1], p[2]
        )));
    }
    let wake = a.wake_model(&geometry)?;
    let lattice = Lattice::build(&geometry)?;
    let specs: Vec<OscillationSpec> = frequencies
        .iter()
        .map(|&frequency| {
            let mut s = OscillationSpec::new(axis, amplitude, frequency);
            s.alpha0 = require_finite("--alpha", a.alpha)?.to_radians();
            s.speed = speed;
            s.pivot = a.pivot;
            s.cycles = a.cycles;
            s.wake = wake;
            s.wake_length_chords = a.wake_length;
            s.fit_cycles = a.fit_cycles.parse::<CycleSelection>()?;
            s.coarse_check = !a.no_coarse_check;
            s.exact_wake = a.exact_wake;
            s.series = series.clone();
            s.threads = a.threads;
            s.steps_per_cycle = match a.steps_per_cycle {
                Some(n) => n,
                None if s.series.is_some() => 0,
                None => s.steps_for_courant(&lattice, &geometry.reference, a.courant)?,
            };
            Ok(s)
        })
        .collect::<Result<_>>()?;
    let results: Vec<Result<ForcedOscillation>> = specs
        .par_iter()
        .map(|s| {
            let mut r = ForcedOscillation::run_lattice(&lattice, &geometry.reference, s);
            if let (Ok(run), true) = (&mut r, geometry.mach > 0.0) {
                run.fit.notes.push(format!(
                    "the geometry's Mach {} is not applied: the unsteady lattice is incompressible",
                    geometry.mach
                ));
            }
            done();
            r
        })
        .collect();
    Ok(OscillateOutcome {
        argument: a.geometry.clone(),
        geometry: geometry.name.clone(),
        runs: results.into_iter().collect::<Result<Vec<_>>>()?,
    })
}

/// An aircraft with the unsteady derivatives of a geometry (`oscillate --write-aero`).
#[derive(Debug, Clone, PartialEq)]
pub struct UnsteadyAircraft {
    /// The geometry's name.
    pub geometry: String,
    /// The reduced frequency of the five motions.
    pub reduced_frequency: f64,
    /// The document (`oscillate --write-aero --json`): the derivatives split from the five
    /// motions, the runs and the notes.
    pub document: UnsteadyDerivatives,
    /// The base aircraft with the unsteady derivatives in its `[aero]` table.
    pub aircraft: Aircraft,
    /// The aircraft file: a header saying where its derivatives came from, then the TOML.
    pub toml: String,
}

/// `--write-aero`: the five motions of the geometry at the one reduced frequency of the
/// request, split into the aircraft model's derivatives (α, q, α̇ from pitch and plunge; β, p,
/// r, β̇ from roll, yaw and lateral translation at α0; docs/uvlm.md), written into a copy of
/// `base_aircraft`.
pub fn unsteady_aircraft(request: &OscillateRequest) -> Result<UnsteadyAircraft> {
    let a = request;
    let geometry = Geometry::load(&a.geometry)?;
    if !a.frequency.is_empty() || a.reduced_frequency.is_empty() {
        return Err(Error::Request(
            "--write-aero needs one --reduced-frequency K (not --frequency)".into(),
        ));
    }
    positive_list(&a.reduced_frequency, "--reduced-frequency")?;
    let [k] = a.reduced_frequency[..] else {
        return Err(Error::Request(format!(
            "--write-aero takes one reduced frequency, got {}",
            a.reduced_frequency.len()
        )));
    };
    if a.motion_file.is_some() {
        return Err(Error::Request(
            "--write-aero runs its own five motions: drop --motion-file, -o and --plot".into(),
        ));
    }
    let Some(base) = a.base_aircraft.as_deref() else {
        return Err(Error::Request(
            "--write-aero needs --base-aircraft AIRCRAFT (whose mass, condition and other derivatives it keeps)"
                .into(),
        ));
    };
    let mut aircraft =
        Aircraft::load_named_or_file(base).context_with(|| format!("--base-aircraft '{base}'"))?;
    let Some(model) = aircraft.aero.linear_mut() else {
        return Err(Error::Request(format!(
            "--base-aircraft '{base}' has no linear [aero] derivative table to write into"
        )));
    };
    let lattice = Lattice::build(&geometry)?;
    let mut template = OscillationSpec::new(MotionAxis::Pitch, 1.0, Frequency::Reduced(k));
    template.alpha0 = require_finite("--alpha", a.alpha)?.to_radians();
    template.speed = a.speed.unwrap_or(1.0);
    template.cycles = a.cycles;
    template.wake_length_chords = a.wake_length;
    template.fit_cycles = a.fit_cycles.parse::<CycleSelection>()?;
    template.threads = a.threads;
    template.exact_wake = a.exact_wake;
    template.steps_per_cycle = a.steps_per_cycle.unwrap_or(0);
    if a.wake == WakeChoice::Free {
        template.wake = a.wake_model(&geometry)?;
    }
    let split = UnsteadyDerivatives::run(&lattice, &geometry.reference, &template, k)?;
    split.apply(model);
    aircraft.validate()?;
    let header = format!(
        "# Written by `dynstab oscillate {} --write-aero`: [aero] alpha, q, alphadot, beta, p, r and betadot \
         derivatives from forced oscillations of the unsteady vortex lattice at k = {} (omega*c/2V for pitch/plunge, \
         omega*b/2V for roll/yaw/lateral), alpha0 = {} deg; the rest from '{base}'.\n\
         # Per rad; rates per rad of qc/2V, pb/2V, rb/2V, alphadot*c/2V, betadot*b/2V; body-axis moments.\n",
        a.geometry, k, a.alpha
    );
    let toml = format!("{header}{}", aircraft.to_toml_string()?);
    Ok(UnsteadyAircraft {
        geometry: geometry.name.clone(),
        reduced_frequency: k,
        document: split,
        aircraft,
        toml,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::parse_request;

    /// AR-8 flat plate, 2 chordwise × 3 strips per half.
    const PLATE: &str = r#"
name = "plate"
[reference]
area = 8.0
chord = 1.0
span = 8.0
point = [0.0, 0.0, 0.0]
[[surface]]
name = "plate"
n_chord = 2
chord_spacing = 0.0
n_span = 3
span_spacing = 0.0
mirror = true
[[surface.section]]
leading_edge = [0.25, 0.0, 0.0]
chord = 1.0
[[surface.section]]
leading_edge = [0.25, 4.0, 0.0]
chord = 1.0
"#;

    #[test]
    fn a_sweep_from_json_runs_every_frequency_and_reports_progress() {
        let dir = tempfile::tempdir().unwrap();
        let g = dir.path().join("plate.toml");
        std::fs::write(&g, PLATE).unwrap();
        let json = format!(
            r#"{{"geometry": "{}", "axis": "pitch", "amplitude": 1, "reduced_frequency": [0.1, 0.3],
                "cycles": 2, "steps_per_cycle": 24, "no_coarse_check": true}}"#,
            g.display()
        );
        let request: OscillateRequest = parse_request(&json).unwrap();
        assert_eq!(request.run_count(), 2);
        let count = std::sync::atomic::AtomicUsize::new(0);
        let outcome = run_with_progress(&request, &|| {
            count.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        })
        .unwrap();
        assert_eq!(count.into_inner(), 2);
        assert_eq!(outcome.runs.len(), 2);
        for (r, k) in outcome.runs.iter().zip([0.1, 0.3]) {
            assert!((r.fit.reduced_frequency.unwrap() - k).abs() < 1e-9);
            // A flat plate of AR 8 at small k: CL_alpha a little under its steady 2πA/(A + 2).
            let cl = r.fit.coefficients["CL"].in_phase;
            assert!((3.0..5.1).contains(&cl), "k = {k}: CL_alpha {cl}");
        }
        assert!(matches!(outcome.document(), OscillateDocument::Sweep(s) if s.len() == 2));
        let csv = outcome.history_csv(1).unwrap();
        assert!(
            csv.starts_with("# dynstab oscillate ") && csv.contains("t,theta,CL"),
            "{csv}"
        );
        assert_eq!(
            outcome.record(0).unwrap().t.len(),
            outcome.runs[0].table.rows()
        );
        // A bad list value and a missing amplitude are request errors naming the flag.
        let bad = OscillateRequest {
            reduced_frequency: vec![0.2, -1.0],
            ..request.clone()
        };
        assert_eq!(
            run(&bad).unwrap_err().to_string(),
            "--reduced-frequency: every value must be a positive number, got -1"
        );
        let bad = OscillateRequest {
            amplitude: None,
            ..request
        };
        assert_eq!(run(&bad).unwrap_err().to_string(), "give --amplitude (deg)");
    }
}
