//! Benchmarks of `dynstab study`: cases per second of the built-in UAV geometry (lattice +
//! trim + modes + levels per case) on 1 and 2 threads, 32 cases a run (a grid over the V-tail's
//! dihedral and the CG). Divan reports the time of the 32 cases; cases/s = 32 / time. The
//! engines' overhead (Dask, Ray) is measured beside it by crates/dynstab-py/bench/study_overhead.py.
//! Run with `cargo bench --bench study`.

use std::path::Path;

use dynstab::commands::study::plan::StudyPlan;
use dynstab::commands::study::run_cases;

fn main() {
    divan::main();
}

fn plan() -> StudyPlan {
    let mass = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/uav.mass");
    let document = serde_json::json!({
        "base": "uav-vtail47",
        "mass": mass,
        "speed": 20.0,
        "class": "I",
        "category": "B",
        "parameter": [
            {"surface": "V-tail 47 deg", "field": "dihedral_deg", "range": [30.0, 60.0, 8]},
            {"field": "xcg", "values": [0.25, 0.3, 0.35, 0.4]},
        ],
    });
    // Invariant: a fixed, valid plan.
    StudyPlan::from_document(document, Path::new(""), "bench plan", "bench").unwrap()
}

/// Goal: at least 50 cases/s on one core (under 0.64 s for the 32), and 1.8× that on two.
#[divan::bench(args = [1, 2], sample_count = 5)]
fn uav_cases_32(bencher: divan::Bencher, threads: usize) {
    let plan = plan();
    let numbers: Vec<usize> = (0..plan.case_count()).collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    bencher.bench(|| pool.install(|| run_cases(&plan, &numbers, &|_| {}).unwrap()));
}
