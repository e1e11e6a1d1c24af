//! File formats: reading and writing the files users bring and take away, and the choice of
//! reader for a path.
//!
//! `io` sits at the edge of the library: it builds the domain types (geometry, aircraft,
//! control inputs, tables) from files and writes results out; the domain modules never use it.
//!
//! | module | format |
//! |---|---|
//! | [`avl`] | AVL geometry `.avl` and mass `.mass` files |
//! | [`geometry_toml`] | dynstab's geometry TOML |
//! | [`airfoil`] | airfoil coordinate files (Selig order) |
//! | [`builtin_geometry`] | the built-in named geometries (embedded AVL files) |
//! | [`scenario_toml`] | the simulation scenario TOML |
//! | [`table`] | numeric CSV records (time histories, sweeps) |
//! | [`inputs_csv`] | control time series CSV |
//! | [`multisine_csv`] | a designed multisine input as control time series CSV |
//! | [`trajectory`] | simulated trajectory CSV |
//! | [`su2`] | SU2 `history.csv` and configuration (motion) |
//! | [`fluent`] | ANSYS Fluent report files `.out` |
//! | [`vspaero`] | OpenVSP VSPAERO `.stab`, `.qstab`, `.polar`, `.history` |
//! | [`column_map`] | mapping foreign column names onto dynstab's |
//! | [`cfd_record`] | forced-oscillation records in any of these formats |
//! | [`jsbsim`] | JSBSim aircraft, initial condition and script (export) |
//! | [`state_space`] | state-space models as JSON, CSV, MATLAB/Octave (export) |
//! | [`history_csv`] | coefficient time histories (the `fit forced` record) as CSV |
//! | [`study_table`] | a design study's results table as CSV or Parquet |
//! | [`wind_spec`] | wind specifications (`--wind`, a scenario's `wind`; docs/disturbances.md) |

pub mod aircraft_toml;
pub mod airfoil;
pub mod avl;
pub mod builtin_geometry;
pub mod cfd_record;
pub mod column_map;
pub mod csv_out;
pub mod flight_record;
pub mod fluent;
pub mod geometry_toml;
pub mod history_csv;
pub mod inputs_csv;
pub mod jsbsim;
pub mod multisine_csv;
pub mod scenario_toml;
pub mod state_space;
pub mod study_table;
pub mod su2;
pub mod table;
pub mod trajectory;
pub mod vspaero;
pub mod wind_spec;

use std::path::Path;

use crate::geometry::Geometry;
use crate::{Error, Result};

/// The geometry file formats, told apart by the file's extension (any case).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GeometryFormat {
    /// AVL `.avl` ([`avl::read_avl`]).
    Avl,
    /// dynstab geometry `.toml` ([`geometry_toml::read`]).
    Toml,
}

impl GeometryFormat {
    /// The format a path's extension names, or an error naming the path.
    pub fn of_path(path: &Path) -> Result<GeometryFormat> {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("avl") => Ok(GeometryFormat::Avl),
            Some(e) if e.eq_ignore_ascii_case("toml") => Ok(GeometryFormat::Toml),
            _ => Err(Error::InvalidInput(format!(
                "{}: unknown geometry file type (expected .avl or .toml)",
                path.display()
            ))),
        }
    }
}

/// Reads a geometry file with the reader its extension names.
pub fn read_geometry(path: &Path) -> Result<Geometry> {
    match GeometryFormat::of_path(path)? {
        GeometryFormat::Avl => avl::read_avl(path),
        GeometryFormat::Toml => geometry_toml::read(path),
    }
}

/// A geometry by built-in name (see [`builtin_geometry::NAMES`]) or from an `.avl` or `.toml`
/// file. A built-in name wins over a file of the same name in the working directory.
pub fn load_geometry(name_or_path: &str) -> Result<Geometry> {
    if let Some(g) = builtin_geometry::by_name(name_or_path) {
        return g;
    }
    let path = Path::new(name_or_path);
    if !path.exists() {
        return Err(Error::InvalidInput(format!(
            "'{name_or_path}' is neither a file nor a built-in geometry (built-in: {})",
            builtin_geometry::NAMES.join(", ")
        )));
    }
    read_geometry(path)
}

impl Geometry {
    /// Reads a geometry: an `.avl` file, a dynstab geometry `.toml`, or the name of a built-in
    /// geometry. The same as [`load_geometry`], kept for existing callers; it is defined in
    /// `io` so that `geometry` does not depend on file formats.
    pub fn load(spec: &str) -> Result<Geometry> {
        load_geometry(spec)
    }
}

/// A TOML deserialisation error as a parse error naming the file, the line (from the error's
/// byte span) and, where serde names it between backticks ("unknown field `x`"), the field.
pub(crate) fn toml_error(text: &str, source: &str, e: &toml::de::Error) -> Error {
    let line = e
        .span()
        .map(|span| text[..span.start.min(text.len())].matches('\n').count() + 1);
    let mut message = e.message().to_string();
    // serde names the field between backticks only in "unknown field `x`" / "missing field
    // `x`"; elsewhere a backticked word is a value, so the field is the key written on the
    // error's line (or the table header there).
    let backticked = message
        .split('`')
        .nth(1)
        .filter(|_| message.contains('`'))
        .map(str::to_string);
    let names_field = message.starts_with("unknown field") || message.starts_with("missing field");
    let on_line = line
        .and_then(|l| text.lines().nth(l - 1))
        .and_then(key_on_line);
    let field = if names_field {
        backticked
    } else {
        on_line.clone()
    };
    if message.starts_with("duplicate key")
        && let Some(k) = &on_line
        && !message.contains(k.as_str())
    {
        message = format!("duplicate key '{k}' (each key may appear once per table)");
    }
    Error::parse(source, line, field.as_deref(), message)
}

/// The key a TOML line defines (`key = value`, `"key" = value`) or the table it opens
/// (`[a.b]`, `[[a]]`).
fn key_on_line(line: &str) -> Option<String> {
    let t = line.trim();
    if let Some(header) = t.strip_prefix('[') {
        let name = header.trim_start_matches('[');
        let name = name.split(']').next()?.trim();
        return (!name.is_empty()).then(|| name.to_string());
    }
    let (key, _) = t.split_once('=')?;
    let key = key.trim().trim_matches('"').trim_matches('\'').trim();
    (!key.is_empty() && !key.starts_with('#')).then(|| key.to_string())
}
