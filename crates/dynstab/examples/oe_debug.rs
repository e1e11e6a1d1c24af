#[path = "../tests/it/identify_output_error.rs"]
#[allow(dead_code)]
mod support;
use dynstab::identify::output_error::{OutputErrorOptions, identify};
use dynstab::identify::{Axes, ModelStructure};
fn main() {
    let (record, aircraft) = support::navion_record(30.0);
    let truth = *aircraft.aero.linear().unwrap();
    let structure = ModelStructure::default_for(truth, Axes::Both);
    let record = support::noisy(&record, 1e-3, 1);
    let t0 = std::time::Instant::now();
    let id = identify(
        &record,
        &aircraft,
        &structure,
        &truth,
        &OutputErrorOptions {
            max_iterations: 0,
            estimate_initial_state: true,
            ..Default::default()
        },
    )
    .unwrap();
    println!(
        "at truth: {:?} {:.3}s",
        id.fits
            .iter()
            .map(|f| (f.output.clone(), f.residual_rms))
            .collect::<Vec<_>>(),
        t0.elapsed().as_secs_f64()
    );
    let t0 = std::time::Instant::now();
    let id = identify(
        &record,
        &aircraft,
        &structure,
        &truth,
        &OutputErrorOptions {
            estimate_initial_state: true,
            ..Default::default()
        },
    )
    .unwrap();
    println!("iters {} {:.3}s", id.iterations, t0.elapsed().as_secs_f64());
    for e in &id.estimates {
        println!(
            "{:12} {:10.5} {:10.5} se {:.2e}",
            e.name,
            e.value,
            truth.get(&e.name).unwrap(),
            e.standard_error
        );
    }
    println!("{:?}", id.warnings);
}
