//! Comparing dynstab with AVL's recorded numbers (tests/data/avl, recorded by the
//! tools/crosscheck/check_avl_*.py scripts already mapped onto dynstab's names and signs):
//! the keys of the reference files and the relative-difference rule, shared by the
//! distribution and run-case tests.
#![allow(dead_code)] // each test file uses a different subset

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use dynstab::aero::vlm::Analysis;
use serde_json::{Map, Value};

/// The AVL data folder.
pub fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/avl")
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
