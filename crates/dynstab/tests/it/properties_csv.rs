//! Reading back what was written (proptest, few cases): a simulated trajectory written as CSV
//! reads back through the table reader with every column equal to 12 significant digits (the
//! writer's documented precision), and the control-input CSV grammar reads back the deflections
//! a file states.

use dynstab::aircraft::Aircraft;
use dynstab::dynamics::InputSignal;
use dynstab::io::{inputs_csv, trajectory};
use dynstab::scenario::Scenario;
use dynstab::table::Table;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]

    #[test]
    fn a_written_trajectory_reads_back(amplitude in -6.0f64..6.0, unit in 0.3f64..1.5, dt in prop::sample::select(vec![0.01, 0.02, 0.05])) {
        let ac = Aircraft::load_named_or_file("navion").unwrap();
        let mut s = Scenario::new(ac);
        s.start_from_trim = true;
        s.options.duration = 3.0;
        s.options.dt = dt;
        s.schedule.signals.push(InputSignal::parse_short(&format!("elevator:doublet:{amplitude}:{unit}")).unwrap());
        let traj = s.run().unwrap().trajectory;
        let mut bytes = Vec::new();
        trajectory::write_csv(&traj, &mut bytes).unwrap();
        let table = Table::parse(&bytes, "written.csv").unwrap();
        prop_assert_eq!(table.names.join(","), trajectory::HEADER);
        let check = |name: &str, want: Vec<f64>| -> Result<(), TestCaseError> {
            let got = table.require(name).unwrap();
            prop_assert_eq!(got.len(), want.len());
            for (g, w) in got.iter().zip(&want) {
                prop_assert!((g - w).abs() <= 1e-11 * w.abs().max(1e-300), "{}: {} vs {}", name, g, w);
            }
            Ok(())
        };
        check("t", traj.times())?;
        check("q", traj.series(|x| x.state.q))?;
        check("alpha", traj.series(|x| x.air.alpha))?;
        check("elevator", traj.series(|x| x.controls.elevator))?;
        check("altitude", traj.series(|x| x.state.altitude))?;
    }

    #[test]
    fn an_inputs_csv_reads_back_the_stated_deflections(values in prop::collection::vec(-30.0f64..30.0, 2..40)) {
        let mut text = String::from("t,elevator_deg,throttle_N\n");
        for (k, v) in values.iter().enumerate() {
            text.push_str(&format!("{},{v:e},{}\n", k as f64 * 0.1, 10.0 * v));
        }
        let table = Table::parse(text.as_bytes(), "in.csv").unwrap();
        let inputs = inputs_csv::from_table(&table).unwrap();
        prop_assert_eq!(inputs.len(), 2);
        for (k, v) in values.iter().enumerate() {
            prop_assert_eq!(inputs[0].values[k], v.to_radians());
            prop_assert_eq!(inputs[1].values[k], 10.0 * v);
        }
    }
}
