//! `dynstab oscillate` guards (issue 22, items 1, 5, 6, 12): runs that would exhaust memory or
//! run for hours are refused before they start with the estimate, the cap and the flag; the
//! size flags are bounded; motions beyond the lattice's range are warned about or refused;
//! flags a motion file or `--write-aero` makes meaningless are errors naming both flags; and a
//! refused run writes nothing and leaves an existing output as it was.

use std::path::Path;
use std::time::{Duration, Instant};

use crate::cli_support;
use cli_support::{path_str, run, write};

/// AR-8 flat plate (chord 1 m, span 8 m), 2 chordwise × 3 strips per half.
const PLATE: &str = include_str!("../../../dynstab/tests/data/plate-ar8-2x3.toml");

/// A flat wing whose AVL header gives Cref = 999999999 (the campaign's case).
const HUGE_CREF_AVL: &str = "huge chord
0.0
0 0 0.0
8.0 999999999 8.0
0.0 0.0 0.0
SURFACE
Wing
2 1.0 3 1.0
YDUPLICATE
0.0
SECTION
0.0 0.0 0.0 1.0 0.0
SECTION
0.0 4.0 0.0 1.0 0.0
";

/// Runs `oscillate GEOMETRY ARGS… -o OUT` where OUT already holds a sentinel, and requires a
/// clean refusal (exit 1, no panic) within 10 s with every needle in the error, and OUT left as
/// it was. Returns standard output and error together (warnings may go to either).
fn refused_and_nothing_written(dir: &Path, geometry: &str, args: &[&str], needles: &[&str]) {
    let out = dir.join("history.csv");
    std::fs::write(&out, "sentinel\n").unwrap();
    let mut all = vec!["oscillate", geometry];
    all.extend_from_slice(args);
    all.extend_from_slice(&["-o", path_str(&out)]);
    let start = Instant::now();
    let (code, stdout, stderr) = run(&all);
    let took = start.elapsed();
    assert_eq!(code, 1, "{all:?} should fail with exit 1: {stdout}{stderr}");
    assert!(!stderr.contains("panicked"), "{all:?}: {stderr}");
    assert!(took < Duration::from_secs(10), "{all:?} took {took:?}");
    let text = format!("{stdout}{stderr}");
    for n in needles {
        assert!(text.contains(n), "{all:?}: '{n}' not in: {text}");
    }
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "sentinel\n");
    // No temporary file left beside it either.
    let names: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert!(names.iter().all(|n| !n.contains(".tmp")), "{names:?}");
}

const PITCH: [&str; 4] = ["--axis", "pitch", "--amplitude", "1"];

#[test]
fn the_campaign_s_aborts_and_hangs_are_refused_before_the_run_with_estimate_cap_and_flag() {
    let dir = tempfile::tempdir().unwrap();
    let g = write(dir.path(), "plate.toml", PLATE.as_bytes());
    let flag = [
        "needs about",
        "(estimate), more than the cap of",
        "raise the cap with --max-",
    ];
    // 1e5 cycles of wake per chord: steps per cycle from the Courant rule stay ≥ 24, the wake
    // has 20·k·steps/π rows ≈ 3·10⁷ per edge.
    let mut args = PITCH.to_vec();
    args.extend(["--reduced-frequency", "1e5"]);
    refused_and_nothing_written(dir.path(), &g, &args, &flag);
    // A speed of 1e-300 m/s at 1 Hz: the wake rows are 20 m / (V·Δt), beyond any memory.
    let mut args = PITCH.to_vec();
    args.extend(["--frequency", "1", "--speed", "1e-300"]);
    refused_and_nothing_written(dir.path(), &g, &args, &flag);
    // A motion file sampled every nanosecond: 2·10⁹ wake rows at 10 m/s.
    let mut csv = String::from("t,theta\n");
    for i in 0..200 {
        let t = i as f64 * 1e-9;
        csv.push_str(&format!("{t:e},{}\n", (t * 1e8).sin()));
    }
    let motion = write(dir.path(), "motion.csv", csv.as_bytes());
    refused_and_nothing_written(
        dir.path(),
        &g,
        &["--axis", "pitch", "--motion-file", &motion, "--speed", "10"],
        &flag,
    );
    // An AVL header with Cref = 999999999: a 20-chord wake of 2·10¹⁰ m at 1 Hz, 10 m/s.
    let avl = write(dir.path(), "huge.avl", HUGE_CREF_AVL.as_bytes());
    let mut args = PITCH.to_vec();
    args.extend(["--frequency", "1", "--speed", "10"]);
    refused_and_nothing_written(dir.path(), &avl, &args, &flag);
    // The caps are the user's: a smaller one refuses an ordinary run, naming it.
    let mut args = PITCH.to_vec();
    args.extend(["--reduced-frequency", "0.2", "--max-cpu", "1e-9"]);
    refused_and_nothing_written(
        dir.path(),
        &g,
        &args,
        &["processor time", "--max-cpu SECONDS"],
    );
}

#[test]
fn cycles_steps_and_wake_length_are_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let g = write(dir.path(), "plate.toml", PLATE.as_bytes());
    let cases: [(&[&str], &str); 5] = [
        (
            &["--cycles", "1000000"],
            "--cycles must be 1 to 1000, got 1000000",
        ),
        (&["--cycles", "0"], "--cycles must be 1 to 1000, got 0"),
        (
            &["--steps-per-cycle", "1000000"],
            "--steps-per-cycle must be 4 to 20000, got 1000000",
        ),
        (
            &["--wake-length", "1e9"],
            "--wake-length must be a positive number of reference chords up to 1000, got 1000000000",
        ),
        (
            &["--wake-length", "inf"],
            "--wake-length must be a positive number of reference chords up to 1000, got inf",
        ),
    ];
    for (extra, message) in cases {
        let mut args = PITCH.to_vec();
        args.extend(["--reduced-frequency", "0.2"]);
        args.extend_from_slice(extra);
        refused_and_nothing_written(dir.path(), &g, &args, &[message]);
    }
}

#[test]
fn motions_beyond_the_lattice_s_range_are_refused_or_warned() {
    let dir = tempfile::tempdir().unwrap();
    let g = write(dir.path(), "plate.toml", PLATE.as_bytes());
    let k = ["--reduced-frequency", "0.2"];
    // 90° amplitude, α0 89.9°, a pivot 1e160 m away, V = 1000 m/s (Mach 2.9): refused.
    let refused: [(&[&str], &str); 4] = [
        (&["--amplitude", "90"], "of angle of attack or sideslip"),
        (&["--amplitude", "1", "--alpha", "89.9"], "refused from 45°"),
        (
            &["--amplitude", "1", "--pivot", "1e160,0,0"],
            "--pivot with --amplitude's angle and the angle its rate induces 1.000e160 m from",
        ),
        (
            &["--amplitude", "1", "--speed", "1000"],
            "--speed 1000 m/s is Mach 2.939",
        ),
    ];
    for (extra, message) in refused {
        let mut args = vec!["--axis", "pitch"];
        args.extend_from_slice(extra);
        args.extend(k);
        refused_and_nothing_written(dir.path(), &g, &args, &[message]);
    }
    // A 20° pitch at k = 0.2 (ω = 0.4 rad/s at V = 1 m/s, c = 1 m) reaches 20° plus the angle
    // its rate induces at the control point farthest along x from the pivot, 0.625 m (named in
    // the warning): atan(0.349 · 0.4 · 0.625) = 5.0°, so 25.0°; a plunge of 0.91 m induces
    // atan(0.91 · 0.4) = 20.0°. Both warnings, the run made.
    let out = dir.path().join("h.csv");
    for (axis, amplitude, needle) in [
        (
            "pitch",
            "20",
            "0.6250 m from the pivot (atan(Ω·d/V) = 4.99°): the motion reaches 25.0° of angle of attack",
        ),
        ("plunge", "0.91", "reaches 20.0° of angle of attack"),
    ] {
        let (code, stdout, stderr) = run(&[
            "oscillate",
            &g,
            "--axis",
            axis,
            "--amplitude",
            amplitude,
            "--reduced-frequency",
            "0.2",
            "--cycles",
            "2",
            "--steps-per-cycle",
            "24",
            "--no-coarse-check",
            "-o",
            path_str(&out),
        ]);
        assert_eq!(code, 0, "{stdout}{stderr}");
        let text = format!("{stdout}{stderr}");
        assert!(
            text.contains("warning: ") && text.contains(needle),
            "{text}"
        );
        assert!(text.contains("small-angle range (±15°)"), "{text}");
        assert!(out.exists());
    }
    // The same in JSON: the run's `warnings`, and standard output is the document alone.
    let (code, stdout, stderr) = run(&[
        "oscillate",
        &g,
        "--axis",
        "pitch",
        "--amplitude",
        "20",
        "--reduced-frequency",
        "0.2",
        "--cycles",
        "2",
        "--steps-per-cycle",
        "24",
        "--no-coarse-check",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let w = v["warnings"][0].as_str().unwrap();
    assert!(w.contains("reaches 25.0°"), "{w}");
}

#[test]
fn flags_a_motion_file_or_write_aero_makes_meaningless_are_errors_naming_both() {
    let dir = tempfile::tempdir().unwrap();
    let g = write(dir.path(), "plate.toml", PLATE.as_bytes());
    let mut csv = String::from("t,theta\n");
    for i in 0..100 {
        let t = i as f64 * 0.05;
        csv.push_str(&format!("{t},{}\n", (2.0 * t).sin()));
    }
    let motion = write(dir.path(), "motion.csv", csv.as_bytes());
    let base = ["--axis", "pitch", "--motion-file", &motion, "--speed", "10"];
    for (extra, flag) in [
        (&["--amplitude", "2"][..], "--amplitude"),
        (&["--reduced-frequency", "0.2"][..], "--reduced-frequency"),
        (&["--frequency", "1"][..], "--frequency"),
        (&["--cycles", "4"][..], "--cycles"),
        (&["--steps-per-cycle", "30"][..], "--steps-per-cycle"),
        (&["--courant", "2"][..], "--courant"),
        (&["--no-coarse-check"][..], "--no-coarse-check"),
        (&["--exact-wake"][..], "--exact-wake"),
    ] {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        refused_and_nothing_written(
            dir.path(),
            &g,
            &args,
            &[&format!("{flag} cannot be given with --motion-file")],
        );
    }
    // --write-aero: its own axis, amplitude and Courant number; -o is refused by the CLI.
    let toml = dir.path().join("out.toml");
    for (extra, needle) in [
        (
            &["--axis", "pitch"][..],
            "--axis cannot be given with --write-aero",
        ),
        (
            &["--amplitude", "1"][..],
            "--amplitude cannot be given with --write-aero",
        ),
        (
            &["--courant", "2"][..],
            "--courant cannot be given with --write-aero",
        ),
    ] {
        let mut args = vec![
            "oscillate",
            &g,
            "--write-aero",
            path_str(&toml),
            "--base-aircraft",
            "navion",
            "--reduced-frequency",
            "0.1",
        ];
        args.extend_from_slice(extra);
        let (code, stdout, stderr) = run(&args);
        assert_eq!(code, 1, "{stdout}{stderr}");
        assert!(stderr.contains(needle), "{stderr}");
        assert!(!toml.exists());
    }
    // --base-aircraft without --write-aero.
    let mut args = PITCH.to_vec();
    args.extend(["--reduced-frequency", "0.2", "--base-aircraft", "navion"]);
    refused_and_nothing_written(
        dir.path(),
        &g,
        &args,
        &["--base-aircraft cannot be given with a single oscillation"],
    );
}
