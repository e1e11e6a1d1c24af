//! The string grammars inside command-line values: `--input SURFACE:SHAPE:…`, `--wind`/`--gust`
//! specifications, `sweep --param NAME=…`, `--integrator`, `--dof`, `--attitude`. The first byte
//! picks the grammar, the rest is the value.
#![no_main]

use dynstab::dynamics::InputSignal;
use dynstab::io::wind_spec::parse_wind;
use dynstab::scenario::{parse_attitude, parse_dof, parse_integrator};
use dynstab::sweep::SweepSpec;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&which, rest)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    match which % 6 {
        0 => drop(InputSignal::parse_short(text)),
        1 => drop(parse_wind(text)),
        2 => drop(SweepSpec::parse(text)),
        3 => drop(parse_integrator(text)),
        4 => drop(parse_dof(text)),
        _ => drop(parse_attitude(text)),
    }
});
