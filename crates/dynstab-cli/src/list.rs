//! `dynstab list`: the built-in examples.

use crate::output::outln;
use dynstab::aircraft::builtin;

pub fn run() -> anyhow::Result<()> {
    outln!("Built-in example aircraft (use the name wherever an AIRCRAFT file is expected):");
    for (name, description) in builtin::list() {
        outln!("  {name:<16} {description}");
    }
    Ok(())
}
