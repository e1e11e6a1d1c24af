//! Input and output files: inputs read with a size cap from regular files only, outputs
//! written atomically and never over an input.
//!
//! Inputs ([`read_input`], [`read_input_text`]) are read only from regular files (a device
//! such as `/dev/zero` or a FIFO is refused before it is opened, so it can neither exhaust the
//! memory nor block the run) and only up to [`MAX_INPUT_BYTES`]. Within a
//! [`protecting_inputs`] scope (the CLI runs every command in one) every file read is recorded,
//! including the files an input names (AVL's `AFILE` and `BFIL`, a geometry's airfoil and body
//! files), and no output of the scope may replace one of them or a file the scope already
//! wrote.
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

use std::cell::RefCell;
use std::io::{Read as _, Write};
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// Largest input file read, bytes: 1 GiB. The largest inputs in use (CFD histories of a few
/// hundred thousand rows) are tens of megabytes; parsing a file takes a few times its size in
/// memory, so this keeps a run inside the default memory cap (`limits`).
pub const MAX_INPUT_BYTES: u64 = 1 << 30;

/// Reads an input file whole, refusing anything that is not a regular file (after following
/// links) and any file larger than [`MAX_INPUT_BYTES`]; records the file in the enclosing
/// [`protecting_inputs`] scope. Errors name the path.
pub fn read_input(path: &Path) -> Result<Vec<u8>> {
    let bytes = read_input_capped(path, MAX_INPUT_BYTES)?;
    record_read(path);
    Ok(bytes)
}

/// Reads a command's own earlier output (a study's table when it resumes), with the checks and
/// the cap of [`read_input`], but without protecting it: the command replaces it with the
/// output it writes, which holds what it read.
pub fn read_own_output(path: &Path) -> Result<Vec<u8>> {
    read_input_capped(path, MAX_INPUT_BYTES)
}

/// [`read_input`] as UTF-8 text; invalid UTF-8 is an error naming the path.
pub fn read_input_text(path: &Path) -> Result<String> {
    let bytes = read_input(path)?;
    String::from_utf8(bytes).map_err(|e| {
        Error::io(
            path,
            std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!(
                    "not UTF-8 text (invalid byte at offset {})",
                    e.utf8_error().valid_up_to()
                ),
            ),
        )
    })
}

fn read_input_capped(path: &Path, cap: u64) -> Result<Vec<u8>> {
    let meta = std::fs::metadata(path).map_err(|e| Error::io(path, e))?;
    if !meta.is_file() {
        let what = if meta.is_dir() {
            "a folder"
        } else {
            "a device, FIFO or socket"
        };
        return Err(Error::io(
            path,
            std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!("{what}, not a regular file: inputs are read from regular files only"),
            ),
        ));
    }
    let too_large = |size: u64| {
        Error::io(
            path,
            std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("{size} bytes or more, larger than the input cap of {cap} bytes"),
            ),
        )
    };
    if meta.len() > cap {
        return Err(too_large(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    // The file may grow between the size check and the read: read at most one byte past the cap.
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    file.take(cap.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, e))?;
    if bytes.len() as u64 > cap {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// The files read and written in the current [`protecting_inputs`] scope (canonical paths).
#[derive(Default)]
struct Scope {
    read: Vec<PathBuf>,
    written: Vec<PathBuf>,
}

thread_local! {
    /// The innermost scope of this thread (`None`: no scope, nothing recorded).
    static SCOPE: RefCell<Option<Scope>> = const { RefCell::new(None) };
}

/// Runs `f` in a scope where every input read through [`read_input`] is protected: an output
/// written in the scope through this module may not replace a file read in it (whether named on
/// the command line or inside another input), nor a file written earlier in the scope (two
/// outputs of one command sharing a path). The CLI runs each command in one; a library caller
/// running one command may do the same. Scopes do not nest: an inner call runs in the outer
/// scope.
pub fn protecting_inputs<T>(f: impl FnOnce() -> T) -> T {
    let opened = SCOPE.with(|s| {
        let mut s = s.borrow_mut();
        if s.is_some() {
            return false;
        }
        *s = Some(Scope::default());
        true
    });
    // Closes the scope even if `f` unwinds.
    struct Close(bool);
    impl Drop for Close {
        fn drop(&mut self) {
            if self.0 {
                SCOPE.with(|s| *s.borrow_mut() = None);
            }
        }
    }
    let _close = Close(opened);
    f()
}

fn record_read(path: &Path) {
    if let Ok(canonical) = path.canonicalize() {
        SCOPE.with(|s| {
            if let Some(scope) = s.borrow_mut().as_mut()
                && !scope.read.contains(&canonical)
            {
                scope.read.push(canonical);
            }
        });
    }
}

/// Refuses `output` when the current scope read it or already wrote it.
fn refuse_scope_conflicts(output: &Path) -> Result<()> {
    let target = link_target(output)?;
    let Ok(canonical) = target.canonicalize() else {
        return Ok(());
    };
    SCOPE.with(|s| match s.borrow().as_ref() {
        Some(scope) if scope.read.contains(&canonical) => Err(Error::InvalidInput(format!(
            "refusing to write {}: it is also an input file of this run (read while parsing)",
            output.display()
        ))),
        Some(scope) if scope.written.contains(&canonical) => Err(Error::InvalidInput(format!(
            "refusing to write {}: an earlier output of this run has the same path",
            output.display()
        ))),
        _ => Ok(()),
    })
}

fn record_written(path: &Path) {
    let Ok(canonical) =
        link_target(path).and_then(|t| t.canonicalize().map_err(|e| Error::io(path, e)))
    else {
        return;
    };
    SCOPE.with(|s| {
        if let Some(scope) = s.borrow_mut().as_mut() {
            scope.written.push(canonical);
        }
    });
}

/// Refuses `output` when it names the same file as one of `inputs` (after resolving links and
/// relative parts). An output that does not exist yet cannot be an input.
pub fn refuse_overwriting_inputs(output: &Path, inputs: &[&Path]) -> Result<()> {
    refuse_scope_conflicts(output)?;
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
    })?;
    record_written(&target);
    Ok(())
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
            } else {
                record_written(&target);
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

/// Writes several files as one: every destination is checked first ([`check_destinations`]),
/// every file is then written to its temporary beside its target, and only when all of them
/// are written are they renamed over their targets. A failure before the renames (a full disk,
/// a folder that cannot be written) leaves every previous file whole and no temporary behind.
/// Missing folders of the outputs are created. Returns the paths written.
pub fn write_all_atomic(files: &[(PathBuf, &str)], inputs: &[&Path]) -> Result<Vec<PathBuf>> {
    for (path, _) in files {
        if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
        }
    }
    let outputs: Vec<&Path> = files.iter().map(|(p, _)| p.as_path()).collect();
    check_destinations(&outputs, &[], inputs)?;
    for path in &outputs {
        refuse_overwriting_inputs(path, inputs)?;
    }
    let mut staged: Vec<(PathBuf, PathBuf)> = Vec::new();
    let mut devices: Vec<(PathBuf, &str, &Path)> = Vec::new();
    let discard = |staged: &[(PathBuf, PathBuf)]| {
        for (temp, _) in staged {
            let _ = std::fs::remove_file(temp);
        }
    };
    for (path, text) in files {
        match destination(path)? {
            Destination::Device(device) => devices.push((device, text, path)),
            Destination::Replace {
                path: target,
                permissions,
            } => {
                let temp = temporary_beside(&target)?;
                let outcome =
                    std::fs::write(&temp, text.as_bytes()).and_then(|()| match &permissions {
                        Some(p) => std::fs::set_permissions(&temp, p.clone()),
                        None => Ok(()),
                    });
                staged.push((temp, target));
                if let Err(e) = outcome {
                    discard(&staged);
                    return Err(Error::io(path.as_path(), e));
                }
            }
        }
    }
    for (i, (temp, target)) in staged.iter().enumerate() {
        if let Err(e) = std::fs::rename(temp, target) {
            discard(&staged[i..]);
            return Err(Error::io(target.as_path(), e));
        }
        record_written(target);
    }
    for (device, text, path) in devices {
        std::fs::OpenOptions::new()
            .write(true)
            .open(&device)
            .and_then(|mut f| f.write_all(text.as_bytes()))
            .map_err(|e| Error::io(path, e))?;
    }
    Ok(files.iter().map(|(p, _)| p.clone()).collect())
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

    // ------------------------------------------------------------------ inputs (issue 22)

    #[cfg(unix)]
    #[test]
    fn a_device_or_fifo_is_refused_before_it_is_read() {
        let err = read_input(Path::new("/dev/zero")).unwrap_err().to_string();
        assert!(err.contains("/dev/zero"), "{err}");
        assert!(err.contains("not a regular file"), "{err}");
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("pipe");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(made.success());
        // Opening a FIFO with no writer would block: the refusal comes before the open.
        let err = read_input_text(&fifo).unwrap_err().to_string();
        assert!(err.contains("not a regular file"), "{err}");
        let err = read_input(dir.path()).unwrap_err().to_string();
        assert!(err.contains("a folder"), "{err}");
    }

    #[test]
    fn an_input_beyond_the_cap_is_refused_and_one_at_it_is_read() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("big.csv");
        std::fs::write(&path, vec![b'1'; 101]).unwrap();
        let err = read_input_capped(&path, 100).unwrap_err().to_string();
        assert!(err.contains("101 bytes"), "{err}");
        assert!(err.contains("cap of 100 bytes"), "{err}");
        assert_eq!(read_input_capped(&path, 101).unwrap().len(), 101);
        std::fs::write(&path, [0xff, 0xfe]).unwrap();
        let err = read_input_text(&path).unwrap_err().to_string();
        assert!(err.contains("not UTF-8"), "{err}");
    }

    #[test]
    fn in_a_scope_a_file_read_may_not_be_written_nor_one_path_written_twice() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("foil.dat");
        std::fs::write(&input, "1 0\n0 0\n").unwrap();
        let out = dir.path().join("out.csv");
        protecting_inputs(|| {
            read_input(&input).unwrap();
            // Not named in `inputs`: the scope remembers it was read.
            let err = write_text(&input, &[], "x").unwrap_err().to_string();
            assert!(err.contains("also an input file"), "{err}");
            write_text(&out, &[], "first").unwrap();
            let err = write_text(&out, &[], "second").unwrap_err().to_string();
            assert!(err.contains("earlier output of this run"), "{err}");
            let err = check_destinations(&[out.as_path()], &[], &[])
                .unwrap_err()
                .to_string();
            assert!(err.contains("earlier output"), "{err}");
        });
        assert_eq!(std::fs::read_to_string(&input).unwrap(), "1 0\n0 0\n");
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "first");
        // Outside a scope nothing is remembered.
        read_input(&input).unwrap();
        write_text(&out, &[], "third").unwrap();
        write_text(&out, &[], "fourth").unwrap();
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "fourth");
    }

    #[test]
    fn files_written_as_one_leave_the_previous_set_whole_on_a_failure() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a/one.xml");
        let b = dir.path().join("b/two.xml");
        let written = write_all_atomic(&[(a.clone(), "a1"), (b.clone(), "b1")], &[]).unwrap();
        assert_eq!(written, vec![a.clone(), b.clone()]);
        // The second output's folder becomes a file: the set fails before the first is replaced.
        std::fs::remove_dir_all(dir.path().join("b")).unwrap();
        std::fs::write(dir.path().join("b"), "not a folder").unwrap();
        assert!(write_all_atomic(&[(a.clone(), "a2"), (b.clone(), "b2")], &[]).is_err());
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "a1");
        assert_eq!(
            leftovers(&dir.path().join("a")),
            vec!["one.xml".to_string()]
        );
        // An input among the outputs: nothing written.
        let err = write_all_atomic(&[(a.clone(), "a3")], &[a.as_path()]).unwrap_err();
        assert!(err.to_string().contains("input"), "{err}");
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "a1");
    }
}
