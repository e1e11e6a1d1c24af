//! The library's single error type.
//!
//! Every fallible function in `dynstab` returns [`Result<T>`]. The variants say *what kind* of
//! problem occurred so that the CLI can print it plainly; the messages say *which* file, line,
//! field or quantity is at fault. Nothing in the library panics on bad input, and nothing is
//! silently clamped.

use std::path::PathBuf;

/// Result alias used throughout the library.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong in dynstab.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be opened, read or written.
    // The OS error is part of the message, not a separate `source`, so that reporters that
    // print the cause chain do not print it twice.
    #[error("{}: {error}", path.display())]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The operating-system error.
        error: std::io::Error,
    },

    /// A file's content is malformed. `line` and `field` are given whenever they are known.
    #[error("{}", format_parse(file, *line, field.as_deref(), message))]
    Parse {
        /// File name (or a description such as `built-in example 'seed2-fighter'`).
        file: String,
        /// 1-based line number, if known.
        line: Option<usize>,
        /// The offending key, column or field, if known.
        field: Option<String>,
        /// What is wrong.
        message: String,
    },

    /// A value given by the user (flag, key, argument) is not acceptable.
    #[error("invalid input: {0}")]
    InvalidInput(String),

    /// The request is well-formed but physically impossible (negative mass, zero airspeed,
    /// no trim exists, ...).
    #[error("{0}")]
    Physics(String),

    /// A numerical procedure failed: singular system, no convergence, diverging simulation.
    #[error("numerical failure: {0}")]
    Numerical(String),

    /// Data are not suitable for the requested estimate (too short, non-periodic, NaN, ...).
    #[error("unsuitable data: {0}")]
    Data(String),

    /// A plot could not be drawn or written.
    #[error("plot: {0}")]
    Plot(String),

    /// A command's request is incomplete or contradicts itself (an option missing, two that
    /// exclude each other, one that does not apply to this input); the message names the
    /// options by their command-line spelling.
    #[error("{0}")]
    Request(String),

    /// What was being done when `source` happened (`linearizing 'navion'`); reporters print
    /// the context, then the cause.
    #[error("{context}")]
    Context {
        /// What was being done.
        context: String,
        /// The error it met.
        #[source]
        source: Box<Error>,
    },
}

/// Adds what was being done to an error ([`Error::Context`]), as `anyhow::Context` does.
pub trait ResultExt<T> {
    /// Wraps the error, if any, in the context `f()` returns.
    fn context_with(self, f: impl FnOnce() -> String) -> Result<T>;
}

impl<T> ResultExt<T> for Result<T> {
    fn context_with(self, f: impl FnOnce() -> String) -> Result<T> {
        self.map_err(|source| Error::Context {
            context: f(),
            source: Box::new(source),
        })
    }
}

fn format_parse(file: &str, line: Option<usize>, field: Option<&str>, message: &str) -> String {
    let mut s = file.to_string();
    if let Some(l) = line {
        s.push_str(&format!(", line {l}"));
    }
    if let Some(f) = field {
        s.push_str(&format!(", field '{f}'"));
    }
    s.push_str(": ");
    s.push_str(message);
    s
}

impl Error {
    /// Shorthand for an I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            error: source,
        }
    }

    /// Shorthand for a parse error with all location details.
    pub fn parse(
        file: impl Into<String>,
        line: Option<usize>,
        field: Option<&str>,
        message: impl Into<String>,
    ) -> Self {
        Error::Parse {
            file: file.into(),
            line,
            field: field.map(str::to_string),
            message: message.into(),
        }
    }
}

/// Returns an [`Error::InvalidInput`] unless `value` is finite.
pub fn require_finite(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::InvalidInput(format!(
            "{name} must be a finite number, got {value}"
        )))
    }
}

/// Returns an [`Error::Physics`] unless `value` is finite and strictly positive.
pub fn require_positive(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::Physics(format!(
            "{name} must be positive, got {value}"
        )))
    }
}

/// Returns an [`Error::Physics`] unless `value` is finite and not negative.
pub fn require_non_negative(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::Physics(format!(
            "{name} must not be negative, got {value}"
        )))
    }
}
