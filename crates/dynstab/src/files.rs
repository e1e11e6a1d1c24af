//! Output files: atomic writes that never replace an input.
//!
//! Every file is written to a temporary file in the same folder, then renamed over the target,
//! so a failed or interrupted write never leaves a partial file behind; a path that is also one
//! of the run's input files is refused before anything is written; and a command with several
//! outputs checks them all ([`check_destinations`]) before it writes the first.
//!
//! What an output path names decides how it is written ([`destination`]): a symbolic link is
//! followed, so its target is replaced and the link stays a link; a file being replaced keeps
//! its permission bits; a character device (`/dev/null`, `/dev/stdout`) is written directly,
//! never renamed over (a rename would put a regular file in place of the device); a FIFO, a
//! socket or a block device is refused (a FIFO would block the run for as long as nobody reads
//! it). The writers of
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
        let path = &match destination(path)? {
            Destination::Device(_) => continue,
            Destination::Replace { path, .. } => path,
        };
        let folder = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        if !folder.is_dir() {
            return Err(Error::io(
                path.as_path(),
                std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    format!(
                        "its folder '{}' does not exist (nothing was written)",
                        folder.display()
                    ),
                ),
            ));
        }
        if all[..i]
            .iter()
            .any(|p| link_target(p).is_ok_and(|p| p == *path))
        {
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

/// How an output path is written (see the module documentation).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Destination {
    /// A regular file (existing or not) at `path`, the target of any symbolic link on the way:
    /// written beside it and renamed over it, with the `permissions` of the file it replaces.
    Replace {
        /// The file to replace.
        path: PathBuf,
        /// The permissions of the existing file (`None`: a new file).
        permissions: Option<std::fs::Permissions>,
    },
    /// A character device, written in place.
    Device(PathBuf),
}

/// Links followed before a chain of symbolic links counts as a loop (Linux's limit).
const MAX_LINKS: usize = 40;

/// The file a symbolic link `path` leads to, following a chain of links; the last target need
/// not exist (a dangling link creates its target).
fn link_target(path: &Path) -> Result<PathBuf> {
    let mut current = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&current) {
            Ok(m) if m.file_type().is_symlink() => {
                let next = std::fs::read_link(&current).map_err(|e| Error::io(path, e))?;
                current = match current.parent() {
                    Some(folder) if next.is_relative() => folder.join(next),
                    _ => next,
                };
            }
            _ => return Ok(current),
        }
    }
    Err(Error::InvalidInput(format!(
        "refusing to write {}: more than {MAX_LINKS} symbolic links on the way (a loop?)",
        path.display()
    )))
}

/// What `path` names and so how it is written; a folder, a FIFO, a socket or a block device is
/// an error naming it.
pub fn destination(path: &Path) -> Result<Destination> {
    let target = link_target(path)?;
    let meta = match std::fs::metadata(&target) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Ok(Destination::Replace {
                path: target,
                permissions: None,
            });
        }
        Err(e) => return Err(Error::io(path, e)),
        Ok(m) => m,
    };
    if meta.is_file() {
        return Ok(Destination::Replace {
            path: target,
            permissions: Some(meta.permissions()),
        });
    }
    if meta.is_dir() {
        return Err(Error::InvalidInput(format!(
            "output '{}' is a folder, not a file",
            path.display()
        )));
    }
    if is_character_device(&meta) {
        return Ok(Destination::Device(target));
    }
    Err(Error::InvalidInput(format!(
        "refusing to write {}: it is a FIFO, socket or block device, not a regular file",
        path.display()
    )))
}

#[cfg(unix)]
fn is_character_device(meta: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::FileTypeExt as _;
    meta.file_type().is_char_device()
}

#[cfg(not(unix))]
fn is_character_device(_: &std::fs::Metadata) -> bool {
    false
}

/// Writes `path` atomically with the bytes `fill` produces, after checking that `path` is none
/// of `inputs`: see the module documentation for links, permissions and devices. On any error
/// the temporary file is removed and `path` is left as it was.
pub fn write_atomic(
    path: &Path,
    inputs: &[&Path],
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    refuse_overwriting_inputs(path, inputs)?;
    let (target, permissions) = match destination(path)? {
        Destination::Device(device) => {
            let outcome = std::fs::OpenOptions::new()
                .write(true)
                .open(&device)
                .and_then(|file| {
                    let mut out = std::io::BufWriter::new(file);
                    fill(&mut out)?;
                    out.flush()
                });
            return outcome.map_err(|e| Error::io(path, e));
        }
        Destination::Replace { path, permissions } => (path, permissions),
    };
    let temp = temporary_beside(&target)?;
    let outcome = std::fs::File::create(&temp).and_then(|file| {
        let mut out = std::io::BufWriter::new(file);
        fill(&mut out)?;
        let file = out.into_inner().map_err(|e| e.into_error())?;
        if let Some(p) = permissions {
            file.set_permissions(p)?;
        }
        file.sync_all()
    });
    let outcome = outcome.and_then(|()| std::fs::rename(&temp, &target));
    outcome.map_err(|e| {
        // The temporary file may not exist (creation failed); nothing else to clean up.
        let _ = std::fs::remove_file(&temp);
        Error::io(path, e)
    })
}

/// Writes `path` through a writer that only knows how to fill a file by its path (`draw`, e.g.
/// a PNG encoder): `draw` fills a temporary file, which then replaces `path` as in
/// [`write_atomic`] (links followed, permissions kept) or, for a character device, is copied
/// into it. Errors name `path`; on any error nothing is left behind.
pub fn write_by_path(
    path: &Path,
    inputs: &[&Path],
    draw: impl FnOnce(&Path) -> Result<()>,
) -> Result<()> {
    refuse_overwriting_inputs(path, inputs)?;
    match destination(path)? {
        Destination::Replace {
            path: target,
            permissions,
        } => {
            let temp = temporary_beside(&target)?;
            let outcome = draw(&temp).and_then(|()| {
                if let Some(p) = permissions {
                    std::fs::set_permissions(&temp, p).map_err(|e| Error::io(path, e))?;
                }
                std::fs::rename(&temp, &target).map_err(|e| Error::io(path, e))
            });
            if outcome.is_err() {
                // The temporary file may never have been created; nothing else to clean up.
                let _ = std::fs::remove_file(&temp);
            }
            outcome
        }
        Destination::Device(device) => {
            let name = temporary_beside(path)?;
            // Invariant: temporary_beside gives a path with a file name.
            let temp = std::env::temp_dir().join(name.file_name().unwrap_or_default());
            let outcome = draw(&temp).and_then(|()| {
                let bytes = std::fs::read(&temp).map_err(|e| Error::io(path, e))?;
                std::fs::OpenOptions::new()
                    .write(true)
                    .open(&device)
                    .and_then(|mut f| f.write_all(&bytes))
                    .map_err(|e| Error::io(path, e))
            });
            let _ = std::fs::remove_file(&temp);
            outcome
        }
    }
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

    #[cfg(unix)]
    #[test]
    fn a_link_is_followed_and_stays_a_link_and_permissions_are_kept() {
        use std::os::unix::fs::PermissionsExt as _;
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("target.csv");
        std::fs::write(&target, "old\n").unwrap();
        std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o640)).unwrap();
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink("target.csv", &link).unwrap();
        write_text(&link, &[], "new\n").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new\n");
        let mode = std::fs::metadata(&target).unwrap().permissions().mode();
        assert_eq!(mode & 0o777, 0o640);
        // A dangling link creates its target; the same by path (the figure writer's way).
        let dangling = dir.path().join("dangling.svg");
        std::os::unix::fs::symlink("made.svg", &dangling).unwrap();
        write_by_path(&dangling, &[], |p| {
            std::fs::write(p, "<svg/>").map_err(|e| Error::io(p, e))
        })
        .unwrap();
        assert!(
            std::fs::symlink_metadata(&dangling)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(
            std::fs::read_to_string(dir.path().join("made.svg")).unwrap(),
            "<svg/>"
        );
        // Two outputs that are one file through a link are one output given twice.
        let err = check_destinations(&[&link, &target], &[], &[]).unwrap_err();
        assert!(err.to_string().contains("given twice"), "{err}");
        let mut names = leftovers(dir.path());
        names.sort();
        assert_eq!(
            names,
            ["dangling.svg", "link.csv", "made.svg", "target.csv"]
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_device_is_written_in_place_and_a_fifo_is_refused() {
        use std::os::unix::fs::FileTypeExt as _;
        // /dev/null takes the bytes and stays a device (a rename would replace it by a file).
        write_text(Path::new("/dev/null"), &[], "discarded").unwrap();
        write_by_path(Path::new("/dev/null"), &[], |p| {
            std::fs::write(p, "discarded").map_err(|e| Error::io(p, e))
        })
        .unwrap();
        let meta = std::fs::metadata("/dev/null").unwrap();
        assert!(meta.file_type().is_char_device());
        check_destinations(&[Path::new("/dev/null")], &[], &[]).unwrap();
        // A full device is an error naming it, and stays a device.
        if Path::new("/dev/full").exists() {
            let err = write_text(Path::new("/dev/full"), &[], "x").unwrap_err();
            assert!(err.to_string().contains("/dev/full"), "{err}");
            assert!(
                std::fs::metadata("/dev/full")
                    .unwrap()
                    .file_type()
                    .is_char_device()
            );
        }
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            let err = write_text(&fifo, &[], "x").unwrap_err();
            assert!(err.to_string().contains("FIFO"), "{err}");
            let err = check_destinations(&[&fifo], &[], &[]).unwrap_err();
            assert!(err.to_string().contains("FIFO"), "{err}");
            assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
        }
        assert_eq!(leftovers(dir.path()).len(), usize::from(fifo.exists()));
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
