//! `dynstab list`: the built-in examples.

use crate::output::outln;

pub fn run() -> anyhow::Result<()> {
    outln!("Built-in example aircraft (use the name wherever an AIRCRAFT file is expected):");
    for (name, description) in dynstab::commands::list() {
        outln!("  {name:<16} {description}");
    }
    Ok(())
}
