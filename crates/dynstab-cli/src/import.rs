//! `dynstab import vspaero FILE`: an aircraft file from a VSPAERO `.stab`, and the unsteady
//! derivatives of a `.qstab`/`.pstab`/`.rstab` or the cases of a `.polar`, in dynstab's axes
//! and names (docs/interop.md).

use std::path::PathBuf;

use anyhow::bail;
use clap::{Args, Subcommand};
use dynstab::commands::CommandOutput;
use dynstab::commands::import_vspaero::{
    self, ImportVspaeroOutcome, ImportVspaeroRequest, PolarDocument, StabOutcome, UnsteadyDocument,
};
use dynstab::io::csv_out;

use crate::output::{emit, print_json};

/// Arguments of `dynstab import`.
#[derive(Args)]
pub struct ImportArgs {
    #[command(subcommand)]
    source: Source,
}

#[derive(Subcommand)]
enum Source {
    /// OpenVSP VSPAERO outputs: .stab → aircraft TOML (-o); .qstab/.pstab/.rstab, .polar → printed.
    Vspaero(VspaeroArgs),
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
struct VspaeroArgs {
    /// The VSPAERO output (.stab, .qstab, .pstab, .rstab, .polar).
    file: PathBuf,
    /// Aircraft TOML to write (.stab only; written atomically, never over the input).
    #[arg(short, long, value_name = "FILE.toml")]
    output: Option<PathBuf>,
    /// The .stab case to import (1-based), when the file holds several.
    #[arg(long)]
    case: Option<usize>,
    /// The .stab case at this AoA_, deg.
    #[arg(long, value_name = "DEG")]
    alpha: Option<f64>,
    #[command(flatten)]
    pub mass_options: crate::args::MassArgs,
    /// A control-group column as a dynstab control (.stab only; repeatable):
    /// `elevator=ConGrp_1`, `aileron=-ConGrp_2` (a minus when a positive group deflection is
    /// dynstab's negative one: δe, δa trailing edge down, δa of the right aileron, δr trailing
    /// edge left). VSPAERO's file says neither which group is which nor its sign.
    #[arg(long = "control", value_name = "CONTROL=[-]ConGrp_N")]
    controls: Vec<String>,
    /// VSPAERO's length unit: m, ft, in, or metres per unit.
    #[arg(long, default_value = "m")]
    length_unit: String,
    /// Reference speed, m/s (default Vinf_ × length unit).
    #[arg(long, value_name = "M_PER_S")]
    speed: Option<f64>,
    /// Altitude of the condition, m.
    #[arg(long, default_value_t = 0.0)]
    altitude: f64,
    /// Constant density, kg/m³ (default ISA at the altitude).
    #[arg(long)]
    density: Option<f64>,
    /// Aircraft name (default the file stem).
    #[arg(long)]
    name: Option<String>,
    /// Print JSON (.qstab family and .polar).
    #[arg(long)]
    json: bool,
}

/// Runs `dynstab import`.
pub fn run(args: ImportArgs) -> anyhow::Result<()> {
    match args.source {
        Source::Vspaero(a) => vspaero_run(a),
    }
}

impl VspaeroArgs {
    /// The library request of these flags.
    fn request(&self) -> ImportVspaeroRequest {
        ImportVspaeroRequest {
            file: self.file.clone(),
            case: self.case,
            alpha: self.alpha,
            mass_options: self.mass_options.request(),
            control: self.controls.clone(),
            length_unit: self.length_unit.clone(),
            speed: self.speed,
            altitude: self.altitude,
            density: self.density,
            name: self.name.clone(),
        }
    }
}

fn vspaero_run(a: VspaeroArgs) -> anyhow::Result<()> {
    // A .stab becomes an aircraft file (without one to write, nothing is read); the other
    // types are printed and write none.
    import_vspaero::check_outputs(&a.file, a.output.as_deref(), a.json)?;
    match import_vspaero::run(&a.request())? {
        ImportVspaeroOutcome::Stab(s) => stab(&a, &s),
        ImportVspaeroOutcome::Unsteady(d) => unsteady(&a, &d),
        ImportVspaeroOutcome::Polar(p) => polar(&a, &p),
    }
}

fn stab(a: &VspaeroArgs, s: &StabOutcome) -> anyhow::Result<()> {
    // Invariant: checked before the import.
    let Some(output) = &a.output else {
        bail!("a .stab imports to an aircraft file: give -o FILE.toml");
    };
    csv_out::write_text(output, &[a.file.as_path()], &s.imported.toml)?;
    emit(&s.text_with_output(Some(output)))?;
    diagnostics(s);
    Ok(())
}

fn unsteady(a: &VspaeroArgs, doc: &UnsteadyDocument) -> anyhow::Result<()> {
    if a.json {
        return print_json(doc);
    }
    emit(&doc.text())?;
    diagnostics(doc);
    Ok(())
}

fn polar(a: &VspaeroArgs, doc: &PolarDocument) -> anyhow::Result<()> {
    if a.json {
        return print_json(&doc.json());
    }
    emit(&doc.text())
}

/// The notes and warnings of a result, on stderr.
fn diagnostics(outcome: &impl CommandOutput) {
    for n in outcome.notes() {
        crate::output::note(n);
    }
    for w in outcome.warnings() {
        crate::output::warning(w);
    }
}
