//! `dynstab` command-line interface: a thin layer over the library. Each subcommand lives in
//! its own module with its arguments (`clap` derive) and a `run` function.

use clap::{Parser, Subcommand};

mod args;
mod bode;
mod conventions;
mod deprecated;
mod derivatives;
mod design_input;
mod dutch_roll;
mod export;
mod fit;
mod geometry;
mod identify;
mod import;
mod list;
mod modes;
mod oscillate;
mod output;
mod progress;
mod report;
mod simulate;
mod study;
mod sweep;
mod trim;

/// Stability derivatives and flight dynamics of aircraft.
#[derive(Parser)]
#[command(name = "dynstab", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the built-in example aircraft.
    List,
    /// Trim for steady straight flight (α, elevator, thrust).
    Trim(trim::TrimArgs),
    /// Simulate the 6-DOF response to control inputs and wind.
    Simulate(simulate::SimulateArgs),
    /// Vary one derivative and classify each simulated response.
    Sweep(sweep::SweepArgs),
    /// Print the axis, sign and unit conventions every command uses.
    Conventions,
    /// Stability and control derivatives of a geometry (AVL file, TOML or built-in) by the vortex lattice.
    Derivatives(derivatives::DerivativesArgs),
    /// Summary, three-view (--plot) and 3-D view (--html) of a geometry (AVL file, TOML or built-in).
    Geometry(geometry::GeometryArgs),
    /// Trim, linearize and name the eigenmodes; MIL-F-8785C flying-qualities levels.
    Modes(modes::ModesArgs),
    /// Transfer function and Bode response from one input to one output.
    Bode(bode::BodeArgs),
    /// 2-DOF Dutch-roll response to crosswind and lateral gusts.
    DutchRoll(dutch_roll::DutchRollArgs),
    /// Estimate derivatives from forced/free-oscillation records and static sweeps.
    Fit(fit::FitArgs),
    /// Orthogonal phase-optimised multisine inputs for flight-test identification (CSV for
    /// simulate --inputs-csv).
    DesignInput(design_input::DesignInputArgs),
    /// Export an aircraft to JSBSim, AVL or a state-space model (JSON, CSV, MATLAB/Octave).
    Export(export::ExportArgs),
    /// Import another program's output (VSPAERO .stab → aircraft TOML).
    Import(import::ImportArgs),
    /// One self-contained HTML stability report: derivatives, trim, modes and levels, s-plane,
    /// Bode, responses, Dutch roll, record fits.
    Report(report::ReportArgs),
    /// Flight-test system identification: derivatives with standard errors from a flight record.
    Identify(identify::IdentifyArgs),
    /// Forced oscillation in the unsteady vortex lattice: dynamic derivatives from geometry.
    Oscillate(oscillate::OscillateArgs),
    /// Design study over geometry, mass, flight and derivatives: grid, Latin hypercube or
    /// Monte Carlo; `study merge` joins a sharded study.
    Study(study::StudyArgs),
}

/// Parses the command line. Every option that takes a value accepts a negative number after a
/// space (`--altitude -1000`, `--rudder-deg -5`), which clap would otherwise take for a flag.
fn parse_cli() -> Cli {
    let (cli, notes) = parse_args(
        std::env::args_os()
            .map(|a| a.to_string_lossy().into_owned())
            .collect(),
    );
    for note in &notes {
        crate::output::note(note);
    }
    cli.unwrap_or_else(|e| e.exit())
}

/// Parses an argument list (the program name first) as the binary does: old flag spellings
/// rewritten to their new ones (with the deprecation notes returned), negative numbers allowed
/// as option values. The fuzz targets of the argument grammars call this.
fn parse_args(args: Vec<String>) -> (Result<Cli, clap::Error>, Vec<String>) {
    use clap::{CommandFactory, FromArgMatches};
    let (args, notes) = deprecated::rewrite(args);
    let cli = negative_numbers(Cli::command())
        .try_get_matches_from(args)
        .and_then(|matches| Cli::from_arg_matches(&matches));
    (cli, notes)
}

/// `cmd` with every option that takes a value accepting a negative number after a space, in
/// every subcommand.
fn negative_numbers(cmd: clap::Command) -> clap::Command {
    cmd.mut_args(|a| {
        if a.get_action().takes_values() {
            a.allow_negative_numbers(true)
        } else {
            a
        }
    })
    .mut_subcommands(negative_numbers)
}

fn main() {
    let cli = parse_cli();
    // Every file the command reads (also those an input names, such as AVL's AFILE and BFIL)
    // is protected from its outputs, and no two of its outputs share a path (dynstab::files).
    let outcome = dynstab::files::protecting_inputs(|| match cli.command {
        Command::List => list::run(),
        Command::Trim(args) => trim::run(args),
        Command::Simulate(args) => simulate::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Conventions => conventions::run(),
        Command::Derivatives(args) => derivatives::run(args),
        Command::Geometry(args) => geometry::run(args),
        Command::Modes(args) => modes::run(args),
        Command::Bode(args) => bode::run(args),
        Command::DutchRoll(args) => dutch_roll::run(args),
        Command::Fit(args) => fit::run(args),
        Command::DesignInput(args) => design_input::run(args),
        Command::Export(args) => export::run(args),
        Command::Import(args) => import::run(args),
        Command::Report(args) => report::run(args),
        Command::Identify(args) => identify::run(args),
        Command::Oscillate(args) => oscillate::run(args),
        Command::Study(args) => study::run(args),
    });
    if let Err(err) = outcome {
        // One plain line per cause, no backtrace: the messages carry the file, line and field.
        eprintln!("error: {err}");
        for cause in err.chain().skip(1) {
            eprintln!("  caused by: {cause}");
        }
        std::process::exit(1);
    }
}
