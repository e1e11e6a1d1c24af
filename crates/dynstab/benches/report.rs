//! Benchmark of `dynstab report` as a library call: every section computed
//! ([`stability_report`]) and the self-contained HTML page drawn ([`stability_report_html`]),
//! for a built-in aircraft and for a geometry + mass input (vortex lattice first).
//! Run with `cargo bench --bench report`. Goal: the Navion well under 1 s.

use std::path::Path;

use dynstab::aircraft::Aircraft;
use dynstab::commands::input::AircraftInput;
use dynstab::commands::report::html::stability_report_html;
use dynstab::commands::report::{AircraftSource, ReportOptions, ReportRequest, stability_report};

fn main() {
    divan::main();
}

/// Load, compute every section, draw every figure, write the page to a string.
#[divan::bench(args = ["navion", "seed2-fighter"], sample_count = 10)]
fn report_builtin(name: &str) -> usize {
    let ac = Aircraft::load_named_or_file(divan::black_box(name)).unwrap();
    let source = AircraftSource::File(name.to_string());
    let run = stability_report(&ac, &source, &ReportOptions::default(), &mut |_| {}).unwrap();
    stability_report_html(&run).unwrap().len()
}

/// The same from examples/uav.avl + examples/uav.mass at 20 m/s.
#[divan::bench(sample_count = 10)]
fn report_geometry_and_mass() -> usize {
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let request = ReportRequest {
        aircraft: AircraftInput {
            mass: Some(examples.join("uav.mass")),
            speed: Some(20.0),
            ..AircraftInput::named(examples.join("uav.avl").to_str().unwrap())
        },
        ..ReportRequest::default()
    };
    let outcome = dynstab::commands::report::run(&request, &mut |_| {}).unwrap();
    stability_report_html(&outcome.run).unwrap().len()
}
