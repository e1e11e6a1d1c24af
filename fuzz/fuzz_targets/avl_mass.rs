//! AVL mass `.mass` file: parse, total mass, CG and inertia.
#![no_main]

use dynstab::io::avl::parse_mass;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = parse_mass(text, "fuzz.mass");
    }
});
