//! A record given as columns in memory (`commands::record::RecordSource::Columns`, what the
//! Python package passes for a mapping of arrays) fits exactly as the CSV file with the same
//! columns does, and is checked as a file is.

use std::collections::BTreeMap;
use std::path::PathBuf;

use dynstab::commands::fit_forced::{self, FitForcedRequest, RecordFormatChoice};
use dynstab::commands::fit_free::{self, FitFreeRequest};
use dynstab::commands::fit_static::{self, FitStaticRequest};
use dynstab::commands::record::RecordSource;
use dynstab::commands::{CommandOutput, parse_request};
use dynstab::estimate::forced::Axis;
use dynstab::estimate::static_sweep::SweepAngle;
use dynstab::table::Table;

fn example(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/data")
        .join(name)
}

/// The columns of an example CSV, as a caller holding arrays would pass them.
fn columns(name: &str) -> BTreeMap<String, Vec<f64>> {
    let table = Table::read(&example(name)).unwrap();
    table.names.into_iter().zip(table.columns).collect()
}

fn columns_source(name: &str) -> RecordSource {
    RecordSource::Columns(columns(name))
}

#[test]
fn fit_forced_of_columns_is_the_fit_of_the_file() {
    let from_file = FitForcedRequest {
        data: example("forced-pitch.csv").into(),
        axis: Some(Axis::Pitch),
        cycles: "all".into(),
        ..FitForcedRequest::default()
    };
    let from_columns = FitForcedRequest {
        data: columns_source("forced-pitch.csv"),
        ..from_file.clone()
    };
    let file = fit_forced::run(&from_file).unwrap();
    let cols = fit_forced::run(&from_columns).unwrap();
    assert_eq!(cols.json().unwrap(), file.json().unwrap());
    assert_eq!(cols.text(), file.text());
    // A record in memory is no file an output could overwrite.
    assert_eq!(from_columns.files(), Vec::<PathBuf>::new());
    assert_eq!(from_file.files(), vec![example("forced-pitch.csv")]);

    // The column map applies to columns as to a file's.
    let mut renamed = columns("forced-pitch.csv");
    let cm = renamed.remove("Cm").unwrap();
    renamed.insert("CMy".into(), cm);
    let mapped = fit_forced::run(&FitForcedRequest {
        data: RecordSource::Columns(renamed),
        column: vec!["Cm=CMy".into()],
        ..from_file.clone()
    })
    .unwrap();
    assert_eq!(
        mapped.document.coefficients["Cm"],
        file.document.coefficients["Cm"]
    );
    assert!(
        mapped
            .document
            .notes
            .contains(&"input: CSV table (record (columns))".to_string()),
        "{:?}",
        mapped.document.notes
    );

    // Only dynstab's CSV takes columns.
    let e = fit_forced::run(&FitForcedRequest {
        format: RecordFormatChoice::Su2,
        ..from_columns.clone()
    })
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("record (columns) reads as dynstab's CSV") && e.contains("SU2 history"),
        "{e}"
    );
}

#[test]
fn fit_forced_refuses_columns_of_different_lengths_or_non_finite_values() {
    let base = FitForcedRequest {
        axis: Some(Axis::Pitch),
        ..FitForcedRequest::default()
    };
    let mut short = columns("forced-pitch.csv");
    short.get_mut("theta").unwrap().pop();
    let e = fit_forced::run(&FitForcedRequest {
        data: RecordSource::Columns(short),
        ..base.clone()
    })
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("record (columns), field 'theta': has ")
            && e.contains("every column must have as many values as the others"),
        "{e}"
    );
    let mut nan = columns("forced-pitch.csv");
    nan.get_mut("Cm").unwrap()[3] = f64::NAN;
    let e = fit_forced::run(&FitForcedRequest {
        data: RecordSource::Columns(nan),
        ..base.clone()
    })
    .unwrap_err()
    .to_string();
    assert_eq!(
        e,
        "record (columns), field 'Cm': row 4 (NaN) is not a finite number"
    );
    let e = fit_forced::run(&FitForcedRequest {
        data: RecordSource::Columns(BTreeMap::new()),
        ..base
    })
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("record (columns): no columns"), "{e}");
}

#[test]
fn fit_free_of_columns_is_the_fit_of_the_files() {
    let from_files = FitFreeRequest {
        wind_on: example("free-wind-on.csv").into(),
        wind_off: example("free-wind-off.csv").into(),
        inertia: Some(0.05),
        speed: Some(15.0),
        density: Some(1.225),
        area: Some(0.48),
        span: Some(2.0),
        ..FitFreeRequest::default()
    };
    let from_columns = FitFreeRequest {
        wind_on: columns_source("free-wind-on.csv"),
        wind_off: columns_source("free-wind-off.csv"),
        ..from_files.clone()
    };
    let files = fit_free::run(&from_files).unwrap();
    let cols = fit_free::run(&from_columns).unwrap();
    assert_eq!(cols.json().unwrap(), files.json().unwrap());
    assert_eq!(cols.text(), files.text());

    let mut nan = columns("free-wind-on.csv");
    nan.get_mut("psi").unwrap()[0] = f64::INFINITY;
    let e = fit_free::run(&FitFreeRequest {
        wind_on: RecordSource::Columns(nan),
        ..from_columns.clone()
    })
    .unwrap_err()
    .to_string();
    assert_eq!(
        e,
        "wind-on record (columns), field 'psi': row 1 (inf) is not a finite number"
    );
    let mut short = columns("free-wind-off.csv");
    short.get_mut("t").unwrap().truncate(10);
    let e = fit_free::run(&FitFreeRequest {
        wind_off: RecordSource::Columns(short),
        ..from_columns
    })
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("wind-off record (columns), field 't': has 10 values but column 'psi' has "),
        "{e}"
    );
}

#[test]
fn fit_static_of_columns_is_the_fit_of_the_file() {
    let from_file = FitStaticRequest {
        sweep: example("static-beta.csv").into(),
        angle: Some(SweepAngle::Beta),
        dynamic_cn_beta: Some(0.09),
        ..FitStaticRequest::default()
    };
    let from_columns = FitStaticRequest {
        sweep: columns_source("static-beta.csv"),
        ..from_file.clone()
    };
    let file = fit_static::run(&from_file).unwrap();
    let cols = fit_static::run(&from_columns).unwrap();
    assert_eq!(cols.json().unwrap(), file.json().unwrap());
    assert_eq!(cols.text(), file.text());

    let mut short = columns("static-beta.csv");
    short.get_mut("Cn").unwrap().pop();
    let e = fit_static::run(&FitStaticRequest {
        sweep: RecordSource::Columns(short),
        ..from_file.clone()
    })
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("sweep (columns), field 'Cn': has ") && e.contains("but column 'CY' has"),
        "{e}"
    );
    let mut nan = columns("static-beta.csv");
    nan.get_mut("beta").unwrap()[2] = f64::NAN;
    let e = fit_static::run(&FitStaticRequest {
        sweep: RecordSource::Columns(nan),
        ..from_file
    })
    .unwrap_err()
    .to_string();
    assert_eq!(
        e,
        "sweep (columns), field 'beta': row 3 (NaN) is not a finite number"
    );
}

#[test]
fn requests_take_a_path_or_columns_in_json_and_keep_their_defaults() {
    // The path form is the JSON of before, and the defaults serialise as before.
    let r: FitForcedRequest =
        parse_request(r#"{"data": "examples/data/forced-pitch.csv", "axis": "pitch"}"#).unwrap();
    assert_eq!(
        r.data,
        RecordSource::Path("examples/data/forced-pitch.csv".into())
    );
    let default = serde_json::to_value(FitForcedRequest::default()).unwrap();
    assert_eq!(default["data"], "");
    let default = serde_json::to_value(FitFreeRequest::default()).unwrap();
    assert_eq!(default["wind_on"], "");
    assert!(default["pivot2"].is_null());
    let r: FitFreeRequest = parse_request(
        r#"{"wind_on": {"t": [0, 1], "psi": [1, 0]}, "wind_off": "off.csv", "inertia": 0.05}"#,
    )
    .unwrap();
    assert!(matches!(&r.wind_on, RecordSource::Columns(c) if c["psi"] == [1.0, 0.0]));
    assert_eq!(r.wind_off, RecordSource::Path("off.csv".into()));
    let r: FitStaticRequest =
        parse_request(r#"{"sweep": {"beta": [-1, 0, 1], "Cn": [0, 0, 0]}, "angle": "beta"}"#)
            .unwrap();
    assert!(matches!(r.sweep, RecordSource::Columns(_)));
}
