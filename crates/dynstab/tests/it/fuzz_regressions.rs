//! Inputs on which the fuzzing soak (docs/robustness.md) found a panic, kept byte for byte in
//! `tests/data/fuzz/` and read the way the fuzz target read them: each must now be a result or
//! a clear error, never a panic.

use std::path::Path;

use dynstab::aircraft::MassProperties;
use dynstab::io::avl::parse_avl;
use dynstab::io::vspaero::{self, StabImport};

fn data(name: &str) -> Vec<u8> {
    std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data/fuzz")
            .join(name),
    )
    .unwrap()
}

/// `avl` target, 17 December 2026: an inline AIRFOIL with a point repeated three times made a
/// one-point spline segment in the GETCAM port, which indexed past it.
#[test]
fn avl_airfoil_with_a_point_repeated_three_times() {
    let bytes = data("avl_airfoil_point_repeated.avl");
    let text = std::str::from_utf8(&bytes).unwrap();
    if let Err(e) = parse_avl(text, "crash.avl", None) {
        // The fuzzed file is full of garbage lines: an error is the right answer, and it must
        // name the file.
        assert!(e.to_string().contains("crash.avl"), "{e}");
    }
}

/// `vspaero` target, 17 December 2026 (the reader before its index audit): a `.stab` case
/// whose derivative row is shorter than the column header panicked in `StabCase::derivative`.
#[test]
fn vspaero_stab_with_a_short_derivative_row() {
    let bytes = data("vspaero_short_row.stab");
    let text = String::from_utf8_lossy(&bytes);
    let Ok(cases) = vspaero::parse_stab(&text, "crash.stab") else {
        return;
    };
    let opts = StabImport {
        name: "crash".into(),
        mass: MassProperties {
            mass: 1000.0,
            Ixx: 1000.0,
            Iyy: 2000.0,
            Izz: 2500.0,
            Ixz: 0.0,
            xcg: None,
        },
        length_unit_m: 1.0,
        speed: None,
        altitude: 0.0,
        density: None,
        controls: Vec::new(),
    };
    let mut errors = 0;
    for case in &cases {
        if let Err(e) = vspaero::stab_to_aircraft(case, &opts, "crash.stab") {
            assert!(e.to_string().contains("crash.stab"), "{e}");
            errors += 1;
        }
    }
    // The short row is in one of the cases: at least that one is refused.
    assert!(errors >= 1, "{} cases, none refused", cases.len());
}

/// `su2` target, 17 December 2026 (a timeout, not a panic): a 1,336-byte history whose header
/// repeats an empty column name hundreds of times took seconds, each repeat searching the names
/// from " #2" on (cubic in the repeats). Now linear; the names stay unique ("", " #2", …).
#[test]
fn su2_history_with_hundreds_of_empty_column_names() {
    let bytes = data("su2_many_empty_columns.csv");
    match dynstab::io::su2::parse_history(&bytes, "crash.csv", Some(0.01)) {
        Ok(h) => {
            let names = &h.table.names;
            let unique: std::collections::HashSet<&String> = names.iter().collect();
            assert_eq!(unique.len(), names.len(), "{names:?}");
        }
        Err(e) => assert!(e.to_string().contains("crash.csv"), "{e}"),
    }
    // The same repeat pattern, larger (and valid): 5,000 columns named "CFx", every one kept
    // and distinct ("CFx", "CFx #2", … "CFx #5000").
    let header = format!(
        "\"Time_Iter\",{}\"CL\"\n0, {}1\n",
        "\"CFx\",".repeat(5000),
        "0, ".repeat(5000)
    );
    let h = dynstab::io::su2::parse_history(header.as_bytes(), "wide.csv", Some(0.01))
        .expect("a wide but valid history");
    let unique: std::collections::HashSet<&String> = h.table.names.iter().collect();
    assert_eq!(unique.len(), h.table.names.len());
    assert!(h.table.names.len() >= 5002, "{}", h.table.names.len());
    assert!(h.table.names.iter().any(|n| n == "CFx #5000"));
}
