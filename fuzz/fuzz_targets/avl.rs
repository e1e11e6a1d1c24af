//! AVL geometry `.avl`: parse and validate (no directory, so AFILE names are errors).
#![no_main]

use dynstab::io::avl::parse_avl;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = parse_avl(text, "fuzz.avl", None);
    }
});
