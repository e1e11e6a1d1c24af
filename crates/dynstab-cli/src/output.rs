//! Printing: JSON documents and text on stdout, a closed pipe ending the output quietly.

use std::io::Write as _;

use serde::Serialize;

/// Prints a document as pretty JSON with its keys sorted at every level (the order of the
/// pre-refactor `json!` documents, independent of struct field order).
pub fn print_json_sorted(document: &impl Serialize) -> anyhow::Result<()> {
    let value = serde_json::to_value(document)?;
    emit(&format!("{}\n", serde_json::to_string_pretty(&value)?))
}

/// Prints a document as pretty JSON in its fields' declaration order.
pub fn print_json(document: &impl Serialize) -> anyhow::Result<()> {
    emit(&format!("{}\n", serde_json::to_string_pretty(document)?))
}

/// Writes to stdout; a closed pipe (e.g. `| head`) ends the output quietly instead of panicking,
/// any other write failure (a full disk, `> /dev/full`) is an error naming stdout.
pub fn emit(text: &str) -> anyhow::Result<()> {
    write_fmt(format_args!("{text}"))
}

/// The one place the CLI writes to stdout (through [`outln!`] and [`emit`]): `println!` would
/// panic on a closed pipe or a full device.
pub fn write_fmt(args: std::fmt::Arguments<'_>) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_fmt(args).and_then(|_| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(anyhow::Error::new(e).context("writing to standard output")),
        Ok(()) => Ok(()),
    }
}

/// `println!` that returns write errors through `?` instead of panicking (see [`write_fmt`]).
macro_rules! outln {
    () => {
        $crate::output::write_fmt(format_args!("\n"))?
    };
    ($($arg:tt)*) => {
        $crate::output::write_fmt(format_args!("{}\n", format_args!($($arg)*)))?
    };
}
pub(crate) use outln;

/// Prints each validity warning of a result as a `warning:` line on standard error
/// (docs/validity.md); the JSON documents carry the same list as `warnings`. Diagnostics never
/// go to stdout, which holds the result only (so `--json > out.json` is always valid JSON).
pub fn print_warnings(warnings: &dynstab::validity::Warnings) -> anyhow::Result<()> {
    for w in warnings.as_slice() {
        warning(w);
    }
    Ok(())
}

/// Writes `warning: TEXT` on standard error.
pub fn warning(text: impl std::fmt::Display) {
    diagnostic(format_args!("warning: {text}"));
}

/// Writes `note: TEXT` on standard error.
pub fn note(text: impl std::fmt::Display) {
    diagnostic(format_args!("note: {text}"));
}

/// Writes one diagnostic line on standard error. A failed write (stderr closed or full) is
/// ignored: a diagnostic that cannot be shown must not turn a result into a failure or a panic,
/// as `eprintln!` would on a full device.
pub fn diagnostic(line: std::fmt::Arguments<'_>) {
    let mut err = std::io::stderr().lock();
    let _ = writeln!(err, "{line}");
}
