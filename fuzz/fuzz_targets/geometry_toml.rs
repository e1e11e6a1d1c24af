//! Geometry TOML (docs/geometry-format.md): parse and validate (no airfoil directory, so
//! airfoil file names are errors, never file reads).
#![no_main]

use dynstab::io::geometry_toml;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = geometry_toml::parse(text, "fuzz.toml", None);
    }
});
