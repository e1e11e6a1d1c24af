//! The `oscillate` argument grammar with its resource guards: arbitrary argument lists parsed
//! by the real `dynstab oscillate` clap definition (with the binary's deprecated-flag rewriting
//! and negative numbers), turned into the command's request as the CLI does, and prepared by
//! the library (`commands::oscillate::prepare`: every validation, file read and resource
//! estimate of a run, without the time marching). Nothing may panic, abort on an allocation or
//! hang.
//! Input: arguments after `dynstab oscillate`, separated by NUL bytes.
#![no_main]
#![allow(dead_code, unused_imports)]

include!(concat!(env!("OUT_DIR"), "/cli_main.rs"));

#[path = "subcommand.rs"]
mod subcommand;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let args: Vec<String> = text.split('\0').map(String::from).collect();
    let Some(a) = subcommand::parse::<oscillate::OscillateArgs>(&["oscillate"], &args) else {
        return;
    };
    if let Ok(request) = a.request() {
        let _ = dynstab::commands::oscillate::prepare(&request);
    }
});
