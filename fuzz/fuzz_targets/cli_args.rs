//! The CLI's argument grammar: the real `dynstab` clap definitions (crates/dynstab-cli/src,
//! compiled into this binary) parse arbitrary argument lists; errors and help are rendered.
//! Input: arguments separated by NUL bytes (after the program name).
#![no_main]
#![allow(dead_code, unused_imports)]

// The CLI's crate root (crates/dynstab-cli/src/main.rs, prepared by build.rs: its modules by
// path), so this target always fuzzes the grammar the binary has.
include!(concat!(env!("OUT_DIR"), "/cli_main.rs"));

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let args = std::iter::once("dynstab").chain(text.split('\0'));
    if let Err(e) = Cli::try_parse_from(args) {
        let _ = e.render().to_string();
    }
});
