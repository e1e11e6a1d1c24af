//! Output files the commands write: CSV tables (Bode response, step/impulse responses, Dutch-roll
//! time history, spanwise loading, trajectory) and any other text output (aircraft TOML, JSON).
//!
//! Every file is written atomically — to a temporary file in the same folder, then renamed over
//! the target — so a failed or interrupted write never leaves a partial file behind, and a path
//! that is also one of the run's input files is refused before anything is written. The
//! primitives that do this live in [`crate::files`] and are re-exported here.

use std::path::Path;

use crate::aero::vlm::StripLoad;
use crate::dynamics::Trajectory;
use crate::error::{Error, Result};
use crate::linear::dutch_roll::DutchRollResponse;
use crate::linear::{BodePoint, TimeResponse};

// The atomic-write primitives of `crate::files`, re-exported so that `io::csv_out::write_text`
// and the others keep working for their callers.
pub use crate::files::{
    check_destinations, refuse_overwriting_inputs, temporary_beside, write_atomic, write_text,
};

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
