//! `dynstab identify` on a 40 s, 50 Hz record (2,001 samples) of the Navion flown from trim
//! under designed multisines on the three surfaces, with the default sensor noise: output
//! error on the full 6-DOF with 24 free derivatives (plus the 8 initial states it estimates),
//! equation error and frequency domain with the same 24 (goals: < 1 s, < 50 ms, < 50 ms).
//!
//! `cargo bench --bench identify`

use std::sync::OnceLock;

use dynstab::aircraft::Aircraft;
use dynstab::commands::simulate::{DEFAULT_SENSOR_NOISE, add_sensor_noise};
use dynstab::dynamics::{Channel, RigidBody, TabulatedInput};
use dynstab::identify::frequency::FrequencyOptions;
use dynstab::identify::output_error::OutputErrorOptions;
use dynstab::identify::{
    Axes, FlightRecord, ModelStructure, equation_error, frequency, multisine, output_error,
};
use dynstab::scenario::Scenario;

const DURATION: f64 = 40.0;
const DT: f64 = 0.02;

fn main() {
    divan::main();
}

/// The aircraft, the record and the 24-parameter structure, built once.
fn case() -> &'static (Aircraft, FlightRecord, ModelStructure) {
    static CASE: OnceLock<(Aircraft, FlightRecord, ModelStructure)> = OnceLock::new();
    CASE.get_or_init(|| {
        let aircraft = Aircraft::load_named_or_file("navion").unwrap();
        let channels = [Channel::Elevator, Channel::Aileron, Channel::Rudder];
        let deg = std::f64::consts::PI / 180.0;
        let design = multisine::design(
            &channels,
            [0.1, 1.5],
            20.0,
            &[2.0 * deg, 3.0 * deg, 3.0 * deg],
        )
        .unwrap();
        let (times, values) = design.sample(DT, 2).unwrap();
        let mut scenario = Scenario::new(aircraft.clone());
        scenario.start_from_trim = true;
        scenario.options.duration = DURATION;
        scenario.options.dt = DT;
        scenario.schedule.tables = channels
            .iter()
            .zip(values)
            .map(|(&channel, values)| TabulatedInput {
                channel,
                times: times.clone(),
                values,
            })
            .collect();
        let run = scenario.run().unwrap();
        let truth = *aircraft.aero.linear().unwrap();
        let body = RigidBody::new(&aircraft, truth, run.trim.unwrap().thrust);
        let mut record = FlightRecord::from_samples(&body, &run.trajectory.samples);
        add_sensor_noise(&mut record, &DEFAULT_SENSOR_NOISE, 1);
        let mut structure = ModelStructure::default_for(truth, Axes::Both);
        structure.free.retain(|n| n != "CY_da");
        assert_eq!(structure.free.len(), 24);
        (aircraft, record, structure)
    })
}

/// Output error from the truth scaled by 1.2 (what equation error typically gives).
#[divan::bench(sample_count = 5)]
fn output_error_24_parameters() -> usize {
    let (aircraft, record, structure) = case();
    let mut start = structure.a_priori;
    for n in &structure.free {
        let v = start.get_mut(n).unwrap();
        *v = if *v == 0.0 { 0.02 } else { *v * 1.2 };
    }
    let id = output_error::identify(
        record,
        aircraft,
        structure,
        &start,
        &OutputErrorOptions::default(),
    )
    .unwrap();
    id.iterations
}

#[divan::bench(sample_count = 20)]
fn equation_error_24_parameters() -> usize {
    let (aircraft, record, structure) = case();
    equation_error::identify(record, aircraft, structure)
        .unwrap()
        .estimates
        .len()
}

#[divan::bench(sample_count = 20)]
fn frequency_domain_24_parameters() -> usize {
    let (aircraft, record, structure) = case();
    frequency::identify(record, aircraft, structure, &FrequencyOptions::default())
        .unwrap()
        .estimates
        .len()
}
