//! The `--xcg` flag shared by every command that flies an aircraft.

use clap::Args;
use dynstab::aircraft::Aircraft;

/// Where the CG is, for commands that fly an aircraft.
#[derive(Args, Debug, Clone, Copy)]
pub struct CgArg {
    /// CG position as a fraction of the reference chord aft of its leading edge (default: the
    /// file's `[mass] xcg`, else its moment reference point). Aerodynamic moments are transferred
    /// from the file's `[reference] moment_reference` to this CG; mass and inertia stay as given.
    #[arg(long, value_name = "FRACTION")]
    pub xcg: Option<f64>,
}

impl CgArg {
    /// Loads a built-in or file aircraft and moves its CG if `--xcg` was given.
    pub fn load(&self, name_or_path: &str) -> anyhow::Result<Aircraft> {
        let aircraft = Aircraft::load_named_or_file(name_or_path)?;
        match self.xcg {
            Some(x) => Ok(aircraft
                .with_xcg(x)
                .map_err(|e| anyhow::anyhow!("--xcg: {e}"))?),
            None => Ok(aircraft),
        }
    }
}
