#[path = "../tests/uvlm_support/mod.rs"]
mod uvlm_support;
use dynstab::aero::uvlm::{ForcedOscillation, MotionAxis};
use uvlm_support::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let axis = if args[1] == "plunge" { MotionAxis::Plunge } else { MotionAxis::Pitch };
    let k: f64 = args[2].parse().unwrap();
    let steps: usize = args[3].parse().unwrap();
    let nc: usize = args[4].parse().unwrap();
    let wl: f64 = args[5].parse().unwrap();
    let g = plate(1.0, 400.0, 4, nc, 0.0);
    let amp = if axis == MotionAxis::Plunge { 0.01 } else { 0.5f64.to_radians() };
    let mut s = spec(axis, amp, k, 3, steps);
    s.wake_length_chords = wl;
    let run = ForcedOscillation::run(&g, &s).unwrap();
    dump(&run);
    let (a, b) = derivs(&run, "CL");
    let (c, d) = derivs(&run, "Cm");
    let im = k * b;
    println!("k {k} steps {steps} nc {nc}: CL in {a:.4} out {b:.4} |{:.4}| ph {:.2}; Cm in {c:.4} out {d:.4}; courant {:.2}", a.hypot(im), im.atan2(a).to_degrees(), run.solver.courant);
}
#[allow(dead_code)]
fn dump(run: &ForcedOscillation) {
    std::fs::write("/tmp/uvlm_hist.csv", dynstab::io::history_csv::table_csv(&run.table, &[])).unwrap();
}
