//! The `fit forced` argument grammar with its guards: arbitrary argument lists parsed by the
//! real `dynstab fit forced` clap definition (with the binary's deprecated-flag rewriting and
//! negative numbers), turned into the command's request as the CLI does, and prepared by the
//! library (`commands::fit_forced::prepare`: the record read and every check before the fit,
//! such as the four-samples-per-period limit of the motion frequency). Nothing may panic, abort
//! on an allocation or hang.
//! Input: arguments after `dynstab fit forced`, separated by NUL bytes.
#![no_main]
#![allow(dead_code, unused_imports)]

include!(concat!(env!("OUT_DIR"), "/cli_main.rs"));

#[path = "subcommand.rs"]
mod subcommand;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let args: Vec<String> = text.split('\0').map(String::from).collect();
    let Some(a) = subcommand::parse::<fit::forced::ForcedArgs>(&["fit", "forced"], &args) else {
        return;
    };
    let _ = dynstab::commands::fit_forced::prepare(&a.request());
});
