//! Benchmarks of the geometry views on the largest lattice of AVL's distribution, the 737
//! (`crates/dynstab/tests/data/avl/b737.avl`, 1,505 vortices, 7 surfaces with their images, the
//! nacelles as 12-section rings): what `dynstab geometry b737.avl --plot --html` and the
//! report's geometry section cost — the lattice and its summary, the three-view's SVG, the 3-D
//! view's page — with the sizes of the drawings printed before the timings. Time to first
//! render in Chromium is measured beside it by tools/bench/geometry_render.py.
//! Run with `cargo bench --bench geometry`.

use std::path::Path;

use dynstab::geometry::Geometry;
use dynstab::geometry::lattice::Lattice;
use dynstab::geometry::summary::GeometrySummary;
use dynstab::report::three_view::{ThreeView, ThreeViewOptions};
use dynstab::report::view3d::{Scene, page};

fn b737() -> Geometry {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/avl/b737.avl");
    // Invariant: a file of the repository that the tests read.
    dynstab::io::load_geometry(path.to_str().unwrap()).unwrap()
}

fn main() {
    let geometry = b737();
    // Invariant: the 737 builds (tests/it/vlm_avl_distribution.rs).
    let lattice = Lattice::build(&geometry).unwrap();
    let svg = ThreeView::new(&geometry, &lattice, &ThreeViewOptions::default())
        .unwrap()
        .to_svg();
    let html = page(
        "b737",
        &Scene::new(&lattice, geometry.reference.point, None),
    );
    println!(
        "b737: {} vortices, {} strips; three-view SVG {} kB, 3-D view page {} kB",
        lattice.len(),
        lattice.strips.len(),
        svg.len() / 1000,
        html.len() / 1000
    );
    divan::main();
}

/// The lattice and the summary (`dynstab geometry b737.avl`, after reading the file).
/// Goal: under 10 ms.
#[divan::bench(sample_count = 20)]
fn summary(bencher: divan::Bencher) {
    let geometry = b737();
    bencher.bench(|| {
        let lattice = Lattice::build(&geometry).unwrap();
        GeometrySummary::new(&geometry, &lattice, None).unwrap()
    });
}

/// The three-view as SVG text. Goal: under 20 ms.
#[divan::bench(sample_count = 20)]
fn three_view_svg(bencher: divan::Bencher) {
    let geometry = b737();
    let lattice = Lattice::build(&geometry).unwrap();
    bencher.bench(|| {
        ThreeView::new(&geometry, &lattice, &ThreeViewOptions::default())
            .unwrap()
            .to_svg()
    });
}

/// The 3-D view's self-contained page. Goal: under 20 ms.
#[divan::bench(sample_count = 20)]
fn view3d_page(bencher: divan::Bencher) {
    let geometry = b737();
    let lattice = Lattice::build(&geometry).unwrap();
    bencher.bench(|| {
        page(
            "b737",
            &Scene::new(&lattice, geometry.reference.point, None),
        )
    });
}
