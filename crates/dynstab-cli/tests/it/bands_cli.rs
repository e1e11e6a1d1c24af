//! `bode --samples` and `simulate --samples` on the command line: what they refuse, and how.
//! (The bands themselves are checked in the library's tests/it/response_bands.rs; a file's
//! `[aero.uncertainty]` is read by the aircraft reader.)

use crate::cli_support::{fails, run};

#[test]
fn a_band_of_an_aircraft_without_uncertainty_is_refused_with_where_to_look() {
    for args in [
        &[
            "bode",
            "navion",
            "--from",
            "elevator",
            "--to",
            "q",
            "--samples",
            "50",
        ][..],
        &[
            "simulate",
            "navion",
            "--duration",
            "1",
            "--samples",
            "50",
            "--seed",
            "3",
        ][..],
    ] {
        fails(
            args,
            &[
                "'navion' has no [aero.uncertainty]",
                "docs/aircraft-format.md",
            ],
        );
    }
}

#[test]
fn a_band_of_a_table_model_or_of_too_few_or_too_many_samples_is_refused() {
    fails(
        &[
            "bode",
            "f16",
            "--from",
            "elevator",
            "--to",
            "q",
            "--samples",
            "50",
        ],
        &["--samples needs the linear derivative model", "'f16'"],
    );
    for n in ["1", "100001"] {
        fails(
            &["simulate", "navion", "--duration", "1", "--samples", n],
            &[
                "--samples must be between 2 and 100000",
                &format!("got {n}"),
            ],
        );
    }
}

#[test]
fn seed_needs_samples_and_sweep_has_no_band() {
    // Usage errors (clap's exit code 2), not silently ignored options.
    let (code, _, err) = run(&[
        "bode", "navion", "--from", "elevator", "--to", "q", "--seed", "3",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--samples"), "{err}");
    let (code, _, err) = run(&[
        "sweep",
        "navion",
        "--param",
        "Cm_q=-10,-9",
        "--samples",
        "5",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--samples"), "{err}");
}
