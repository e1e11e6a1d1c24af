//! Output files the commands write: CSV tables (Bode response, step/impulse responses, Dutch-roll
//! time history, spanwise loading, trajectory) and any other text output (aircraft TOML, JSON).
//!
//! Every file is written atomically — to a temporary file in the same folder, then renamed over
//! the target — so a failed or interrupted write never leaves a partial file behind, and a path
//! that is also one of the run's input files is refused before anything is written.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::aero::vlm::StripLoad;
use crate::dynamics::Trajectory;
use crate::error::{Error, Result};
use crate::linear::dutch_roll::DutchRollResponse;
use crate::linear::{BodePoint, TimeResponse};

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

/// The Bode response as CSV: `omega_rad_s,magnitude,magnitude_db,phase_deg`, 17 significant
/// digits (round-trips every f64).
pub fn bode_csv(points: &[BodePoint]) -> String {
    let mut s = String::from("omega_rad_s,magnitude,magnitude_db,phase_deg\n");
    for b in points {
        s.push_str(&format!(
            "{:.17e},{:.17e},{:.17e},{:.17e}\n",
            b.omega_rad_s, b.magnitude, b.magnitude_db, b.phase_deg
        ));
    }
    s
}

/// Unit step and impulse responses of one output on a common time grid:
/// `t_s,step_OUTPUT,impulse_OUTPUT`. Both responses must share the grid.
pub fn step_impulse_csv(
    output: &str,
    step: &TimeResponse,
    impulse: &TimeResponse,
) -> Result<String> {
    if step.t != impulse.t {
        return Err(Error::InvalidInput(
            "step and impulse responses must share one time grid".into(),
        ));
    }
    let mut s = format!("t_s,step_{output},impulse_{output}\n");
    for ((t, ys), yi) in step.t.iter().zip(&step.y).zip(&impulse.y) {
        s.push_str(&format!("{t},{ys},{yi}\n"));
    }
    Ok(s)
}

/// The 2-DOF Dutch-roll time history: `t_s,beta_rad,beta_air_rad,yaw_rate_rad_s,beta_g_rad`.
pub fn dutch_roll_csv(r: &DutchRollResponse) -> String {
    let mut s = String::from("t_s,beta_rad,beta_air_rad,yaw_rate_rad_s,beta_g_rad\n");
    for i in 0..r.t.len() {
        s.push_str(&format!(
            "{},{},{},{},{}\n",
            r.t[i], r.beta[i], r.beta_air[i], r.yaw_rate[i], r.beta_g[i]
        ));
    }
    s
}

/// The spanwise loading of a lattice analysis, one row per strip (commas in surface names
/// become spaces so the columns stay aligned): the strips' near-field loads as AVL's strip
/// listing gives them ([`StripLoad`]; docs/vlm.md, "Span loading").
pub fn span_loading_csv(loading: &[StripLoad]) -> String {
    let mut s = String::from(
        "# span loading; y, z body axes (x forward, y right, z down) of the strip middle, geometry length units; \
         one row per strip, AVL's strip forces (SFFORC); chord in length units, area in length units squared; c_cl_over_cref = chord*cn/c_ref (AVL's c_cl/Cref); \
         cl, cd, cn = strip force coefficients on the strip area along the lift direction, the free stream and the strip normal; \
         circulation_c_cl_over_cref = 2*Gamma/(V*c_ref) of the strip's total circulation\n\
         surface,y,z,chord,c_cl_over_cref,cl,cd,cn,area,circulation_c_cl_over_cref\n",
    );
    for l in loading {
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{}\n",
            l.surface.replace(',', " "),
            l.y,
            l.z,
            l.chord,
            l.c_cl_over_cref,
            l.cl,
            l.cd,
            l.cn,
            l.area,
            l.circulation_c_cl_over_cref
        ));
    }
    s
}

/// Writes a simulated trajectory as CSV (columns of [`crate::io::trajectory::write_csv`]),
/// atomically and never over one of `inputs`.
pub fn write_trajectory(path: &Path, inputs: &[&Path], trajectory: &Trajectory) -> Result<()> {
    write_atomic(path, inputs, |out| {
        let mut out = out;
        crate::io::trajectory::write_csv(trajectory, &mut out)
    })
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

    #[test]
    fn bode_csv_round_trips_every_number() {
        let p = BodePoint {
            omega_rad_s: 0.1,
            magnitude: 1.0 / 3.0,
            magnitude_db: 20.0 * (1.0f64 / 3.0).log10(),
            phase_deg: -90.0 - 1e-13,
        };
        let text = bode_csv(&[p]);
        let row: Vec<f64> = text
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(
            row,
            vec![p.omega_rad_s, p.magnitude, p.magnitude_db, p.phase_deg]
        );
    }
}
