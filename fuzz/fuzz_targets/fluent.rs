//! ANSYS Fluent report files (`.out` of report definitions: a title line, a parenthesised line
//! of quoted column names, rows), as `fit forced --format fluent` reads them.
#![no_main]

use dynstab::io::fluent;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = fluent::looks_like_report(data);
    let text = String::from_utf8_lossy(data);
    let _ = fluent::parse_report(&text, "fuzz.out");
});
