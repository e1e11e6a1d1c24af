//! Reading a 1,000,000-row SU2 history against reading the same numbers as a plain CSV
//! (issue 11: the SU2 reader must stay within 2× of the plain-CSV read time).
//!
//! Both files hold the same 1,000,000 rows of 8 columns (Time_Iter, Outer_Iter, Inner_Iter,
//! rms[Rho], CD, CL, CMy, Cur_Time; 5 inner iterations per time step, so 200,000 time steps),
//! written once under `$TMPDIR`: the SU2 one with SU2's quoted, padded header and right-aligned
//! fields, the plain one with a bare header and the same fields unpadded.
//!
//! ```sh
//! cargo bench --bench su2_read
//! ```

use std::io::Write;
use std::path::PathBuf;
use std::sync::OnceLock;

use dynstab::io::su2;
use dynstab::io::table::Table;

const ROWS: usize = 1_000_000;
const INNER: usize = 5;

fn main() {
    let (su2_path, plain_path) = paths();
    eprintln!(
        "SU2 history: {}\nplain CSV: {}",
        su2_path.display(),
        plain_path.display()
    );
    divan::main();
}

/// Paths of the two files, written once.
fn paths() -> &'static (PathBuf, PathBuf) {
    static PATHS: OnceLock<(PathBuf, PathBuf)> = OnceLock::new();
    PATHS.get_or_init(|| {
        let dir = std::env::temp_dir();
        let su2_path = dir.join("dynstab_su2_bench_1M.csv");
        let plain_path = dir.join("dynstab_su2_bench_1M_plain.csv");
        let big = |p: &PathBuf| {
            std::fs::metadata(p)
                .map(|m| m.len() > 40_000_000)
                .unwrap_or(false)
        };
        if !big(&su2_path) || !big(&plain_path) {
            write_files(&su2_path, &plain_path).expect("benchmark files could not be written");
        }
        (su2_path, plain_path)
    })
}

fn write_files(su2_path: &PathBuf, plain_path: &PathBuf) -> std::io::Result<()> {
    let mut su2_out = std::io::BufWriter::new(std::fs::File::create(su2_path)?);
    let mut plain = std::io::BufWriter::new(std::fs::File::create(plain_path)?);
    writeln!(
        su2_out,
        "\"Time_Iter\",\"Outer_Iter\",\"Inner_Iter\",    \"rms[Rho]\"    ,       \"CD\"       ,       \"CL\"       ,      \"CMy\"       ,    \"Cur_Time\"    "
    )?;
    writeln!(
        plain,
        "Time_Iter,Outer_Iter,Inner_Iter,rms_Rho,CD,CL,CMy,Cur_Time"
    )?;
    let dt = 1e-4;
    for i in 0..ROWS {
        let (n, inner) = (i / INNER, i % INNER);
        let t = n as f64 * dt;
        let th = 0.035 * (31.4 * t).sin();
        let (rms, cd, cl, cmy) = (
            -5.0 - inner as f64,
            0.02 + 0.01 * th * th,
            0.3 + 4.5 * th,
            -0.8 * th,
        );
        writeln!(
            su2_out,
            "{n:>12},{:>12},{inner:>12},{rms:>15.6},{cd:>15.9},{cl:>15.9},{cmy:>15.9},{t:>15.6e}",
            0
        )?;
        writeln!(
            plain,
            "{n},0,{inner},{rms:.6},{cd:.9},{cl:.9},{cmy:.9},{t:.6e}"
        )?;
    }
    su2_out.flush()?;
    plain.flush()
}

/// The SU2 reader: quoted header, fast numeric body, last inner iteration per time step kept,
/// time column added.
#[divan::bench(sample_count = 10, sample_size = 1)]
fn su2_history() -> usize {
    su2::read_history(&paths().0, Some(1e-4))
        .expect("SU2 history readable")
        .table
        .rows()
}

/// The plain CSV reader on the same numbers.
#[divan::bench(sample_count = 10, sample_size = 1)]
fn plain_csv() -> usize {
    Table::read(&paths().1).expect("plain CSV readable").rows()
}
