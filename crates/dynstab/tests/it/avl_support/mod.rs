//! Comparing dynstab with AVL's recorded numbers (tests/data/avl, recorded by the
//! tools/crosscheck/check_avl_*.py scripts already mapped onto dynstab's names and signs):
//! the keys of the reference files and the relative-difference rule, shared by the
//! distribution and run-case tests.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use dynstab::aero::vlm::{Analysis, Condition, Options, analyse};
use dynstab::geometry::lattice::Vec3;
use dynstab::geometry::{Geometry, Lattice};
use serde_json::{Map, Value};

/// The AVL data folder.
pub fn data() -> PathBuf {
    test_data("avl")
}

/// A folder of tests/data.
pub fn test_data(folder: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(folder)
}

/// A recorded reference document, `FOLDER/FILE.json` of tests/data.
pub fn reference(path: &str) -> Value {
    let text = std::fs::read_to_string(test_data(path)).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// A point `[x, y, z]` of a reference document.
pub fn point(v: &Value) -> Vec3 {
    let a = v.as_array().unwrap();
    Vec3::new(
        a[0].as_f64().unwrap(),
        a[1].as_f64().unwrap(),
        a[2].as_f64().unwrap(),
    )
}

/// dynstab's analysis of `g` at (α, β) in degrees, default options.
pub fn at(g: &Geometry, alpha_deg: f64, beta_deg: f64) -> Analysis {
    let condition = Condition {
        alpha: alpha_deg.to_radians(),
        beta: beta_deg.to_radians(),
        mach: g.mach,
    };
    analyse(g, &condition, &Options::default()).unwrap()
}

/// Worst difference of dynstab's lattice from AVL's recorded one (`nvor`, `rv1`, `rv2`, `rv`,
/// `rc`, `enc` per vortex): (positions relative to `span`, unit normals absolute). An image
/// surface (YDUPLICATE) runs the other way in AVL (its edges 1 and 2 exchanged), so either
/// order of the bound leg's ends is accepted.
pub fn lattice_difference(l: &Lattice, lat: &Value, span: f64) -> (f64, f64) {
    assert_eq!(
        l.len() as u64,
        lat["nvor"].as_u64().unwrap(),
        "vortex count"
    );
    let (mut dp, mut dn) = (0.0f64, 0.0f64);
    for (i, p) in l.panels.iter().enumerate() {
        let (rv1, rv2) = (point(&lat["rv1"][i]), point(&lat["rv2"][i]));
        let ends = ((p.a - rv1).amax().max((p.b - rv2).amax()))
            .min((p.a - rv2).amax().max((p.b - rv1).amax()));
        let others = (p.force_point - point(&lat["rv"][i]))
            .amax()
            .max((p.control_point - point(&lat["rc"][i])).amax());
        dp = dp.max(ends.max(others) / span);
        dn = dn.max((p.normal - point(&lat["enc"][i])).amax());
    }
    (dp, dn)
}

/// dynstab's value for a reference key `FAMILY NAME`: `total CL` … `total CDi`, `stab NAME`,
/// `body NAME` (derivatives), `np x` (neutral point).
pub fn analysis_value(a: &Analysis, key: &str) -> Option<f64> {
    let (family, name) = key.split_once(' ')?;
    match family {
        "total" => Some(match name {
            "CL" => a.totals.CL,
            "CY" => a.totals.CY,
            "Cl" => a.totals.Cl,
            "Cm" => a.totals.Cm,
            "Cn" => a.totals.Cn,
            "CDi" => a.totals.CDi,
            _ => return None,
        }),
        "stab" => a.stability_axes.get(name),
        "body" => a.body_axes.get(name),
        "np" => Some(a.neutral_point_x),
        _ => None,
    }
}

/// Relative differences to AVL over many cases: the worst one and every one above the
/// tolerance.
pub struct Comparison {
    tolerance: f64,
    worst: (f64, String),
    failures: Vec<String>,
}

impl Comparison {
    /// A comparison at `tolerance` (relative).
    pub fn new(tolerance: f64) -> Self {
        Comparison {
            tolerance,
            worst: (0.0, String::new()),
            failures: Vec::new(),
        }
    }

    /// One case: every AVL value in `avl` against `ours(key)`. A quantity is judged relative to
    /// itself, or to 1e-3 of its family's scale if it is smaller (those that vanish by
    /// symmetry); the scale is the largest |AVL value| of the family in this case (floor 1e-2).
    pub fn case(
        &mut self,
        label: &str,
        avl: &Map<String, Value>,
        ours: impl Fn(&str) -> Option<f64>,
    ) {
        let mut scale = HashMap::new();
        for (k, v) in avl {
            let fam = k.split(' ').next().unwrap();
            let e = scale.entry(fam).or_insert(1e-2f64);
            *e = e.max(v.as_f64().unwrap().abs());
        }
        for (k, v) in avl {
            let a = v.as_f64().unwrap();
            let Some(d) = ours(k) else {
                self.failures.push(format!("{label}: {k} missing"));
                continue;
            };
            let fam = k.split(' ').next().unwrap();
            let rel = (d - a).abs() / a.abs().max(1e-3 * scale[fam]);
            if rel > self.worst.0 {
                self.worst = (rel, format!("{label} {k}: dynstab {d} AVL {a}"));
            }
            if rel > self.tolerance {
                self.failures.push(format!(
                    "{label} {k}: dynstab {d:.9} vs AVL {a:.9} (rel {rel:.2e})"
                ));
            }
        }
    }

    /// Prints the worst difference and fails listing every one above the tolerance.
    pub fn finish(self) {
        eprintln!("worst: {:.2e} at {}", self.worst.0, self.worst.1);
        assert!(self.failures.is_empty(), "{}", self.failures.join("\n"));
    }
}

/// The worst differences of dynstab's strip loads from AVL's recorded ones (`strips` of a
/// reference case: columns y, z, chord, area, cl, cd, cn, c_cl_over_cref in AVL's strip order,
/// which is dynstab's): the loads relative to the case's largest |AVL c_cl_over_cref| (the span
/// loading) or |cl| (cl, cd, cn), y and z to the largest |y|, |z|, chord and area to their
/// largest. Returns (column, worst relative difference); a different strip count is an error.
pub fn strip_differences(a: &Analysis, avl: &Value) -> Result<Vec<(&'static str, f64)>, String> {
    let col = |k: &str| -> Vec<f64> {
        avl[k]
            .as_array()
            .unwrap_or_else(|| panic!("strips.{k}"))
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    let n = col("y").len();
    if a.span_loading.len() != n {
        return Err(format!(
            "strip count: dynstab {} vs AVL {n}",
            a.span_loading.len()
        ));
    }
    let big = |ks: &[&str]| {
        ks.iter()
            .flat_map(|k| col(k))
            .fold(1e-12f64, |m, v| m.max(v.abs()))
    };
    let ours = |k: &str, s: &dynstab::aero::vlm::StripLoad| match k {
        "y" => s.y,
        "z" => s.z,
        "chord" => s.chord,
        "area" => s.area,
        "cl" => s.cl,
        "cd" => s.cd,
        "cn" => s.cn,
        _ => s.c_cl_over_cref,
    };
    let scales = [
        ("y", big(&["y", "z"])),
        ("z", big(&["y", "z"])),
        ("chord", big(&["chord"])),
        ("area", big(&["area"])),
        ("c_cl_over_cref", big(&["c_cl_over_cref"])),
        ("cl", big(&["cl"])),
        ("cd", big(&["cl"])),
        ("cn", big(&["cl"])),
    ];
    Ok(scales
        .iter()
        .map(|&(k, scale)| {
            let worst = col(k)
                .iter()
                .zip(&a.span_loading)
                .map(|(v, s)| (ours(k, s) - v).abs())
                .fold(0.0f64, f64::max);
            (k, worst / scale)
        })
        .collect())
}

/// Adds every strip difference above `tolerance` of `a` from the reference strips `avl` to
/// `failures`; returns the worst.
pub fn check_strips(
    label: &str,
    a: &Analysis,
    avl: &Value,
    tolerance: f64,
    failures: &mut Vec<String>,
) -> f64 {
    match strip_differences(a, avl) {
        Err(e) => {
            failures.push(format!("{label}: {e}"));
            f64::INFINITY
        }
        Ok(d) => {
            let mut worst = 0.0f64;
            for (k, rel) in d {
                worst = worst.max(rel);
                if rel > tolerance {
                    failures.push(format!("{label}: strips {k}: {rel:.2e} of its scale"));
                }
            }
            worst
        }
    }
}

/// dynstab's value for a run-case reference key: the solved case's `solve alpha_deg`,
/// `solve beta_deg`, `solve d_CONTROL` (degrees), or the analysis' ([`analysis_value`]).
pub fn run_value(run: &dynstab::commands::derivatives::LatticeRun, key: &str) -> Option<f64> {
    let rc = run.run_case.as_ref()?;
    match key.split_once(' ')? {
        ("solve", "alpha_deg") => Some(rc.alpha_deg),
        ("solve", "beta_deg") => Some(rc.beta_deg),
        ("solve", name) => rc.deflections_deg.get(name.strip_prefix("d_")?).copied(),
        _ => analysis_value(&run.analysis, key),
    }
}

/// Solves every recorded run case of `runs` (entries `avl`, `run`, `case`, `values`, `strips`
/// of tests/data/avl) with `options` and compares the solution and its span loading with AVL's
/// to 1e-5: the values into `comparison`, the strips into `strip_failures`. `check` sees each
/// solution (its geometry included) first. Returns the worst strip difference.
pub fn check_recorded_runs(
    runs: &[Value],
    options: &Options,
    comparison: &mut Comparison,
    strip_failures: &mut Vec<String>,
    check: impl Fn(&str, &dynstab::commands::derivatives::LatticeRun),
) -> f64 {
    let mut worst = 0.0f64;
    for c in runs {
        let (avl, run) = (c["avl"].as_str().unwrap(), c["run"].as_str().unwrap());
        let number = c["case"].as_u64().unwrap() as usize;
        let g = dynstab::io::avl::read_avl(&data().join(format!("{avl}.avl"))).unwrap();
        let cases = dynstab::io::avl::read_run(&data().join(run)).unwrap();
        let case = dynstab::io::avl::select_case(&cases, Some(number)).unwrap();
        let solved = dynstab::commands::derivatives::run_lattice_case(g, case, *options)
            .unwrap_or_else(|e| panic!("{run}: {e}"));
        let label = format!("{run} case {number}");
        check(&label, &solved);
        comparison.case(&label, c["values"].as_object().unwrap(), |k| {
            run_value(&solved, k)
        });
        let w = check_strips(&label, &solved.analysis, &c["strips"], 1e-5, strip_failures);
        worst = worst.max(w);
    }
    worst
}
