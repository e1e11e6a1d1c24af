//! OpenVSP VSPAERO outputs (`import vspaero`, `fit forced --format vspaero`): the `.stab`
//! derivative tables, the aircraft built from each case, the unsteady-derivative reading of
//! `.pstab/.qstab/.rstab`, and the `.polar` and `.history` tables. The first byte picks the
//! reader.
#![no_main]

use dynstab::aircraft::MassProperties;
use dynstab::io::vspaero::{self, StabImport};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else {
        return;
    };
    let text = String::from_utf8_lossy(rest);
    match selector % 3 {
        0 => stab(&text),
        1 => {
            let _ = vspaero::parse_polar(&text, "fuzz.polar");
        }
        _ => {
            let _ = vspaero::parse_history(&text, "fuzz.history");
        }
    }
});

fn stab(text: &str) {
    let Ok(cases) = vspaero::parse_stab(text, "fuzz.stab") else {
        return;
    };
    for extension in ["stab", "pstab", "qstab", "rstab"] {
        let (sign, _) = vspaero::unsteady_sign(extension);
        let _ = vspaero::unsteady_derivatives(&cases, sign);
    }
    let opts = StabImport {
        name: "fuzz".into(),
        mass: MassProperties {
            mass: 1000.0,
            Ixx: 1000.0,
            Iyy: 2000.0,
            Izz: 2500.0,
            Ixz: 0.0,
            xcg: None,
        },
        length_unit_m: 1.0,
        speed: None,
        altitude: 0.0,
        density: None,
        controls: Vec::new(),
    };
    for case in &cases {
        let _ = vspaero::stab_to_aircraft(case, &opts, "fuzz.stab");
    }
}
