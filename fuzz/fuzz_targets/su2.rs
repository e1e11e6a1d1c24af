//! SU2 files (`fit forced --format su2 --su2-config`): the history reader (quoted, padded
//! headers, repeated inner-iteration rows), the dimension and column mapping it leads to, and
//! the configuration reader with the forced-oscillation setup it derives. The first byte picks
//! the reader, so one corpus covers both formats.
#![no_main]

use dynstab::io::su2::{self, Dimension, Su2Config};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else {
        return;
    };
    if selector % 2 == 0 {
        history(rest);
    } else {
        config(rest);
    }
});

fn history(bytes: &[u8]) {
    let _ = su2::looks_like_history(bytes);
    for time_step in [None, Some(0.01)] {
        if let Ok(h) = su2::parse_history(bytes, "fuzz.csv", time_step) {
            let dim = Dimension::detect(&h.table);
            let _ = su2::column_mapping(dim, Some(1.0), Some(0.5), Some(2.0));
        }
    }
}

fn config(bytes: &[u8]) {
    let text = String::from_utf8_lossy(bytes);
    let Ok(cfg) = Su2Config::parse(&text, "fuzz.cfg") else {
        return;
    };
    for key in ["PITCHING_OMEGA", "MOTION_ORIGIN", "REF_LENGTH", "MACH_NUMBER"] {
        let _ = cfg.numbers(key);
        let _ = cfg.vector3(key);
    }
    let _ = cfg.forced_setup(Dimension::Two);
    let _ = cfg.forced_setup(Dimension::Three);
}
