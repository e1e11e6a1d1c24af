//! `dynstab conventions`: the project's single statement of axes, signs and units
//! (`dynstab::commands::CONVENTIONS`, embedded in the library when it was built).

pub fn run() -> anyhow::Result<()> {
    crate::output::emit(dynstab::commands::CONVENTIONS)?;
    Ok(())
}
