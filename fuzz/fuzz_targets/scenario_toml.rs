//! Scenario TOML (docs/simulate.md): parse, then build the control schedule (an `inputs_csv`
//! path resolves against a folder that does not exist, so it is an error, never a file read).
#![no_main]

use dynstab::io::scenario_toml::ScenarioFile;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(file) = ScenarioFile::parse(text, "fuzz.toml") {
        let _ = file.schedule(std::path::Path::new("/nonexistent-dynstab-fuzz"));
    }
});
