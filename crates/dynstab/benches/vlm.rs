//! Vortex-lattice benchmark: the full derivative table of a wing + tail + fin aircraft (the
//! built-in `uav`, panel counts scaled) at about 1,000, 2,000 and 4,000 vortices, with the time
//! split into influence build, LU and solves, the LU's GFLOP/s (2n³/3 flops), and faer's own
//! dense LU on a matrix of the same size as the yardstick.
//!
//! The discretisation error estimate (`aero::vlm::levels`: the same state on the lattice halved
//! and halved again) is timed at about 1,000 and 4,000 vortices with its share of a
//! `derivatives` run (fine lattice + levels) printed; `error_estimate` benches the run with it.
//!
//! Run: `cargo bench --bench vlm` (threads: `DYNSTAB_THREADS`, default 1; 0 = all;
//! `DYNSTAB_NO_SYMMETRY=1` for the full system instead of the two mirror-symmetric halves).

use dynstab::aero::vlm::levels::{LevelState, coarse_levels};
use dynstab::aero::vlm::{Condition, Options, analyse};
use dynstab::geometry::{Geometry, Lattice};

fn threads() -> usize {
    std::env::var("DYNSTAB_THREADS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1)
}

/// The uav with chordwise and spanwise counts scaled by `k` (552 vortices at k = 1).
fn aircraft(target: usize) -> Geometry {
    let mut g = Geometry::load("uav").expect("built-in");
    let k = (target as f64 / 552.0).sqrt();
    for s in &mut g.surfaces {
        s.n_chord = ((s.n_chord as f64) * k).round() as usize;
        s.n_span = s.n_span.map(|n| ((n as f64) * k).round() as usize);
    }
    g
}

/// Flops of dense LU factorisations of the given sizes, 2m³/3 each.
fn lu_flops(sizes: &[usize]) -> f64 {
    sizes.iter().map(|&m| 2.0 * (m as f64).powi(3) / 3.0).sum()
}

fn condition() -> Condition {
    Condition {
        alpha: 4f64.to_radians(),
        beta: 2f64.to_radians(),
        mach: 0.2,
    }
}

fn options() -> Options {
    Options {
        threads: threads(),
        // DYNSTAB_NO_SYMMETRY=1 solves the full system (for comparison with the halves).
        no_symmetry: std::env::var("DYNSTAB_NO_SYMMETRY").is_ok_and(|v| v == "1"),
        ..Options::default()
    }
}

fn main() {
    let threads = threads();
    if threads == 1 {
        // faer's high-level LU (the yardstick below) uses the global parallelism setting.
        faer::set_global_parallelism(faer::Par::Seq);
    }
    println!("vortex-lattice derivative table, threads = {threads} (0 = all)");
    println!(
        "{:>8} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "vortices", "influence", "LU", "solves", "forces", "total", "LU GFLOP/s"
    );
    for target in [1000, 2000, 4000] {
        let g = aircraft(target);
        // Best of three runs (the machine is shared).
        let mut best: Option<dynstab::aero::vlm::Analysis> = None;
        for _ in 0..3 {
            let a = analyse(&g, &condition(), &options()).expect("analysis");
            let total = |a: &dynstab::aero::vlm::Analysis| {
                a.timing.influence + a.timing.lu + a.timing.solves + a.timing.forces
            };
            if best.as_ref().is_none_or(|b| total(&a) < total(b)) {
                best = Some(a);
            }
        }
        let a = best.expect("three runs");
        let t = a.timing;
        println!(
            "{:>8} {:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>10.1}",
            a.n_vortices,
            t.influence,
            t.lu,
            t.solves,
            t.forces,
            t.influence + t.lu + t.solves + t.forces,
            lu_flops(&a.system_sizes) / t.lu / 1e9
        );
        println!("{:>8} systems factored: {:?}", a.n_vortices, a.system_sizes);
        // Yardstick: faer's own LU of a dense matrix of the largest size factored.
        let m = *a.system_sizes.iter().max().expect("one system");
        let n = m as f64;
        let mat = faer::Mat::<f64>::from_fn(m, m, |i, j| {
            let x = ((i * 7919 + j * 104729) % 1000) as f64 / 1000.0;
            if i == j { x + m as f64 } else { x }
        });
        let mut tbest = f64::INFINITY;
        for _ in 0..3 {
            let t0 = std::time::Instant::now();
            let lu = mat.partial_piv_lu();
            tbest = tbest.min(t0.elapsed().as_secs_f64());
            std::hint::black_box(&lu);
        }
        println!(
            "{:>8} faer Mat::partial_piv_lu (copy + LU) of one {m}×{m} matrix: {:.4} s, {:.1} GFLOP/s",
            m,
            tbest,
            2.0 * n * n * n / 3.0 / tbest / 1e9
        );
    }
    error_estimate_shares();
    divan::main();
}

/// Best-of-three wall clock of `f`, s.
fn best_of_three<T>(mut f: impl FnMut() -> T) -> f64 {
    (0..3)
        .map(|_| {
            let t0 = std::time::Instant::now();
            std::hint::black_box(f());
            t0.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The estimate's share of a `derivatives` run: coarse levels / (fine analysis + levels).
fn error_estimate_shares() {
    println!(
        "\ndiscretisation error estimate (levels N/4, N/16):\n{:>8} {:>10} {:>10} {:>8} {:>16}",
        "vortices", "run", "estimate", "share", "levels"
    );
    for target in [1000, 4000] {
        let g = aircraft(target);
        let fine = analyse(&g, &condition(), &options()).expect("analysis");
        let state = LevelState::Condition(condition());
        let levels = || {
            coarse_levels(&g, fine.n_vortices, &state, &options())
                .expect("levels")
                .expect("coarsens")
        };
        let counts = levels().levels.vortices().to_vec();
        let run = best_of_three(|| analyse(&g, &condition(), &options()).expect("analysis"));
        let estimate = best_of_three(levels);
        println!(
            "{:>8} {:>9.4}s {:>9.4}s {:>7.1}% {:>16}",
            fine.n_vortices,
            run,
            estimate,
            100.0 * estimate / (run + estimate),
            format!("{counts:?}")
        );
    }
}

/// A `derivatives` run with its discretisation error estimate: the fine table, then the same
/// state on the lattice halved and halved again (compare `full_table`, the run without).
#[divan::bench(args = [1000, 4000], sample_count = 3, sample_size = 1)]
fn error_estimate(bencher: divan::Bencher, target: usize) {
    let g = aircraft(target);
    let state = LevelState::Condition(condition());
    bencher.bench(|| {
        let fine = analyse(&g, &condition(), &options()).expect("analysis");
        let levels = coarse_levels(&g, fine.n_vortices, &state, &options()).expect("levels");
        (fine, levels)
    });
}

/// The whole table (lattice, influence, LU, solves, forces, Trefftz) at each size.
#[divan::bench(args = [1000, 2000, 4000], sample_count = 3, sample_size = 1)]
fn full_table(bencher: divan::Bencher, target: usize) {
    let g = aircraft(target);
    bencher.bench(|| analyse(&g, &condition(), &options()).expect("analysis"));
}

/// Lattice construction alone.
#[divan::bench(args = [4000], sample_count = 5, sample_size = 1)]
fn lattice_build(bencher: divan::Bencher, target: usize) {
    let g = aircraft(target);
    bencher.bench(|| Lattice::build(&g).expect("lattice"));
}

/// Every horseshoe's velocity at every control point of the uav scaled to about 1,500
/// vortices (n² singular Biot–Savart evaluations, the influence matrix's work): the scalar
/// shared-node kernel against the vectorised rows (`aero::vlm::rows`) that the solver uses.
#[divan::bench(args = ["scalar", "vectorised"], sample_count = 5, sample_size = 1)]
fn horseshoe_rows(bencher: divan::Bencher, kernel: &str) {
    use dynstab::aero::vlm::VortexCore;
    use dynstab::aero::vlm::influence::{Compressibility, Scratch};
    use dynstab::geometry::lattice::Vec3;
    let lattice = Lattice::build(&aircraft(1500)).expect("lattice");
    let comp = Compressibility::new(0.2);
    let field = dynstab::aero::vlm::solve::nodes_of(&lattice, comp, VortexCore::Off);
    let wake = Vec3::new(-1.0, 0.0, 0.0);
    let tol2 = (1e-7 * lattice.typical_width).powi(2);
    let points: Vec<Vec3> = lattice
        .panels
        .iter()
        .map(|p| comp.stretch(&p.control_point))
        .collect();
    bencher.bench(|| {
        let mut sum = 0.0;
        let (mut terms, mut scratch) = (Vec::new(), Scratch::default());
        for (i, p) in points.iter().enumerate() {
            if kernel == "scalar" {
                field.prepare(p, &wake, tol2, &mut terms);
                for j in 0..field.len() {
                    sum += field.velocity(&terms, j, true, tol2).map_or(0.0, |v| v.z);
                }
            } else {
                let here = field.at_point(p, &wake, tol2, i, None, &mut scratch);
                sum += here.physical(comp)[2].iter().sum::<f64>();
            }
        }
        sum
    });
}
