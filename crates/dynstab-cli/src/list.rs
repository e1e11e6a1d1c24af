//! `dynstab list`: the built-in examples.

use dynstab::aircraft::builtin;

pub fn run() -> anyhow::Result<()> {
    println!("Built-in example aircraft (use the name wherever an AIRCRAFT file is expected):");
    for (name, description) in builtin::list() {
        println!("  {name:<16} {description}");
    }
    Ok(())
}
