//! Output files: atomic writes that never replace an input.
//!
//! Every file is written to a temporary file in the same folder, then renamed over the target,
//! so a failed or interrupted write never leaves a partial file behind; a path that is also one
//! of the run's input files is refused before anything is written; and a command with several
//! outputs checks them all ([`check_destinations`]) before it writes the first. The writers of
//! `io` (result CSVs, aircraft TOML, JSBSim files) and the figure renderer of `report` write
//! through these.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// Refuses `output` when it names the same file as one of `inputs` (after resolving links and
/// relative parts). An output that does not exist yet cannot be an input.
pub fn refuse_overwriting_inputs(output: &Path, inputs: &[&Path]) -> Result<()> {
    let Ok(out) = output.canonicalize() else {
        return Ok(());
    };
    for input in inputs {
        if input.canonicalize().is_ok_and(|i| i == out) {
            return Err(Error::InvalidInput(format!(
                "refusing to write {}: it is also an input file of this run",
                output.display()
            )));
        }
    }
    Ok(())
}

/// Checks every output of a command before any is written (a multi-output command must not
/// write one file and then fail on the next): each names a file whose folder exists, is not a
/// folder itself, is none of `inputs` and is not given twice. Plot paths (`plots`) must also end
/// in `.svg` or `.png`.
pub fn check_destinations(outputs: &[&Path], plots: &[&Path], inputs: &[&Path]) -> Result<()> {
    let all: Vec<&Path> = outputs.iter().chain(plots).copied().collect();
    for (i, path) in all.iter().enumerate() {
        refuse_overwriting_inputs(path, inputs)?;
        temporary_beside(path)?;
        if path.is_dir() {
            return Err(Error::InvalidInput(format!(
                "output '{}' is a folder, not a file",
                path.display()
            )));
        }
        let folder = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        if !folder.is_dir() {
            return Err(Error::io(
                *path,
                std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    format!(
                        "its folder '{}' does not exist (nothing was written)",
                        folder.display()
                    ),
                ),
            ));
        }
        if all[..i].iter().any(|p| p == path) {
            return Err(Error::InvalidInput(format!(
                "output '{}' is given twice",
                path.display()
            )));
        }
    }
    for path in plots {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        if !matches!(ext.as_deref(), Some("svg" | "png")) {
            return Err(Error::InvalidInput(format!(
                "plot file '{}' must end in .svg or .png",
                path.display()
            )));
        }
    }
    Ok(())
}

/// Writes `path` atomically with the bytes `fill` produces, after checking that `path` is none
/// of `inputs`. On any error the temporary file is removed and `path` is left as it was.
pub fn write_atomic(
    path: &Path,
    inputs: &[&Path],
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    refuse_overwriting_inputs(path, inputs)?;
    let temp = temporary_beside(path)?;
    let outcome = std::fs::File::create(&temp).and_then(|file| {
        let mut out = std::io::BufWriter::new(file);
        fill(&mut out)?;
        let file = out.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()
    });
    let outcome = outcome.and_then(|()| std::fs::rename(&temp, path));
    outcome.map_err(|e| {
        // The temporary file may not exist (creation failed); nothing else to clean up.
        let _ = std::fs::remove_file(&temp);
        Error::io(path, e)
    })
}

/// Writes `text` to `path` atomically (see [`write_atomic`]).
pub fn write_text(path: &Path, inputs: &[&Path], text: &str) -> Result<()> {
    write_atomic(path, inputs, |out| out.write_all(text.as_bytes()))
}

/// `.tmp-PID-NAME` in the folder of `path`: same file system, so the rename is atomic, and the
/// same extension, for writers that choose the format by it.
pub fn temporary_beside(path: &Path) -> Result<PathBuf> {
    let name = path.file_name().ok_or_else(|| {
        Error::InvalidInput(format!("output path '{}' names no file", path.display()))
    })?;
    let mut temp_name = std::ffi::OsString::from(format!(".tmp-{}-", std::process::id()));
    temp_name.push(name);
    Ok(path.with_file_name(temp_name))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn leftovers(dir: &Path) -> Vec<String> {
        std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect()
    }

    #[test]
    fn writing_over_an_input_is_refused_and_the_input_is_untouched() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.csv");
        std::fs::write(&input, "t,psi\n0,1\n").unwrap();
        // The same file reached through another spelling of the path.
        let alias = dir.path().join(".").join("in.csv");
        let err = write_text(&alias, &[&input], "overwritten").unwrap_err();
        assert!(err.to_string().contains("also an input file"), "{err}");
        assert_eq!(std::fs::read_to_string(&input).unwrap(), "t,psi\n0,1\n");
        // Another output beside it is fine.
        let out = dir.path().join("out.csv");
        write_text(&out, &[&input], "a,b\n").unwrap();
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "a,b\n");
    }

    #[test]
    fn a_failed_write_leaves_no_partial_file_and_keeps_the_old_one() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out.csv");
        let failing = |w: &mut dyn Write| {
            w.write_all(b"half a row,")?;
            Err(std::io::Error::other("disk full"))
        };
        assert!(write_atomic(&out, &[], failing).is_err());
        assert!(
            leftovers(dir.path()).is_empty(),
            "{:?}",
            leftovers(dir.path())
        );
        // An existing file survives a failed rewrite unchanged.
        std::fs::write(&out, "old\n").unwrap();
        assert!(write_atomic(&out, &[], failing).is_err());
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "old\n");
        assert_eq!(leftovers(dir.path()), vec!["out.csv".to_string()]);
    }

    #[test]
    fn a_missing_folder_is_an_io_error_naming_the_output() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("no-such-folder").join("x.csv");
        let err = write_text(&out, &[], "x").unwrap_err();
        assert!(err.to_string().contains("x.csv"), "{err}");
    }
}
