//! Airfoil coordinate files (Selig order) to a mean line.
#![no_main]

use dynstab::io::airfoil;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(camber) = airfoil::parse(text, "fuzz.dat") {
            let _ = camber.height(0.5);
        }
    }
});
