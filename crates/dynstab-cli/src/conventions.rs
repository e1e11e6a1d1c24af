//! `dynstab conventions`: the project's single statement of axes, signs and units.

/// The conventions document, embedded so the binary always prints the one it was built with.
const CONVENTIONS: &str = include_str!("../../../docs/conventions.md");

pub fn run() -> anyhow::Result<()> {
    crate::output::emit(CONVENTIONS)?;
    Ok(())
}
