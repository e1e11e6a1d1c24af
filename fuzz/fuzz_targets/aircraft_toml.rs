//! Aircraft TOML (docs/aircraft-format.md): parse and validate; a file that parses must also
//! write back out without a panic.
#![no_main]

use dynstab::aircraft::Aircraft;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(aircraft) = Aircraft::from_toml_str(text, "fuzz.toml") {
        let _ = aircraft.to_toml_string();
    }
});
