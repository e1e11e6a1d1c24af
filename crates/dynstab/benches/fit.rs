//! `dynstab fit forced` on a 1,000,000-sample record: CSV read + fit, end to end (goal < 1 s).
//!
//! The record (pitch, 2 Hz, 5°, 10 kHz sampling, 100 s = 200 cycles; columns t, theta, CL, CD,
//! Cm with 10 significant digits, ≈ 80 MB) is generated on first use at
//! `$TMPDIR/dynstab_fit_bench_1M.csv` (or `$DYNSTAB_FIT_BENCH_CSV`), so the same file can be
//! timed through the binary:
//!
//! ```sh
//! cargo bench --bench fit
//! time target/release/dynstab fit forced /tmp/dynstab_fit_bench_1M.csv --axis pitch
//! ```

use std::f64::consts::PI;
use std::io::Write;
use std::path::PathBuf;
use std::sync::OnceLock;

use dynstab::estimate::AngleUnit;
use dynstab::estimate::forced::{Axis, CycleSelection, ForcedOptions, ForcedRecord, fit_forced};
use dynstab::io::table::Table;

const SAMPLES: usize = 1_000_000;

fn main() {
    eprintln!("benchmark record: {}", record_path().display());
    divan::main();
}

/// Path of the benchmark CSV, written once.
fn record_path() -> &'static PathBuf {
    static PATH: OnceLock<PathBuf> = OnceLock::new();
    PATH.get_or_init(|| {
        let path = std::env::var_os("DYNSTAB_FIT_BENCH_CSV")
            .map(PathBuf::from)
            .unwrap_or_else(|| std::env::temp_dir().join("dynstab_fit_bench_1M.csv"));
        let complete = std::fs::metadata(&path)
            .map(|m| m.len() > 50_000_000)
            .unwrap_or(false);
        if !complete {
            write_record(&path).expect("benchmark record could not be written");
        }
        path
    })
}

/// A pitching record with a decaying start-up transient in every coefficient.
fn write_record(path: &PathBuf) -> std::io::Result<()> {
    let file = std::fs::File::create(path)?;
    let mut out = std::io::BufWriter::new(file);
    writeln!(out, "t,theta,CL,CD,Cm")?;
    let (f, a, h) = (2.0, 5.0, 1e-4);
    let w = 2.0 * PI * f;
    for i in 0..SAMPLES {
        let t = i as f64 * h;
        let th = a * (w * t).sin();
        let q = a * w * (w * t).cos();
        let tr = 0.02 * (-t / 2.0).exp() * (w * t + 0.3).sin();
        let cl = 0.45 + 0.09 * th + 0.0004 * q + tr;
        let cd = 0.025 + 0.0004 * th * th + 0.3 * tr;
        let cm = -0.02 - 0.054 * th - 0.0008 * q + 0.5 * tr;
        writeln!(out, "{t:.6},{th:.10e},{cl:.10e},{cd:.10e},{cm:.10e}")?;
    }
    out.flush()
}

fn options() -> ForcedOptions {
    ForcedOptions {
        axis: Axis::Pitch,
        alpha0: None,
        cycles: CycleSelection::Last,
        units: AngleUnit::Deg,
        reference: None,
        frequency_hz: None,
    }
}

/// Read the CSV and fit every coefficient: the issue's end-to-end figure.
#[divan::bench(sample_count = 10, sample_size = 1)]
fn read_and_fit() -> f64 {
    let table = Table::read(record_path()).expect("benchmark record readable");
    let record =
        ForcedRecord::from_table(&table, Axis::Pitch, AngleUnit::Deg, None).expect("record");
    let fit = fit_forced(&record, &options()).expect("fit");
    fit.coefficients["Cm"].in_phase
}

/// The CSV read alone.
#[divan::bench(sample_count = 10, sample_size = 1)]
fn read_only() -> usize {
    Table::read(record_path())
        .expect("benchmark record readable")
        .rows()
}

/// The fit alone, on a table already in memory.
#[divan::bench(sample_count = 10, sample_size = 1)]
fn fit_only(bencher: divan::Bencher) {
    let table = Table::read(record_path()).expect("benchmark record readable");
    bencher.bench_local(|| {
        let record =
            ForcedRecord::from_table(&table, Axis::Pitch, AngleUnit::Deg, None).expect("record");
        fit_forced(&record, &options()).expect("fit").cycles_used
    });
}
