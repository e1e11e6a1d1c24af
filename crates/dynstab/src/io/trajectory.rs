//! Writing simulated time histories as CSV.
//!
//! Columns, in this order, SI units and radians (docs/simulate.md):
//! `t,u,v,w,p,q,r,phi,theta,psi,north,east,altitude,alpha,beta,airspeed,elevator,aileron,rudder,thrust`
//! — t s; u v w m/s; p q r rad/s; phi theta psi rad; north east altitude m; alpha beta rad;
//! airspeed m/s; elevator aileron rudder rad; thrust N.

use std::io::Write;
use std::path::Path;

use crate::dynamics::{Sample, Trajectory};
use crate::error::{Error, Result};

/// The header row.
pub const HEADER: &str = "t,u,v,w,p,q,r,phi,theta,psi,north,east,altitude,alpha,beta,airspeed,elevator,aileron,rudder,thrust";

/// The units of the columns, in [`HEADER`]'s order.
pub const UNITS: [&str; 20] = [
    "s", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s", "rad", "rad", "rad", "m", "m", "m", "rad",
    "rad", "m/s", "rad", "rad", "rad", "N",
];

/// One row: the values of [`HEADER`]'s columns for a sample, in order.
pub fn row(s: &Sample) -> [f64; 20] {
    let x = &s.state;
    [
        s.t,
        x.u,
        x.v,
        x.w,
        x.p,
        x.q,
        x.r,
        x.phi,
        x.theta,
        x.psi,
        x.north,
        x.east,
        x.altitude,
        s.air.alpha,
        s.air.beta,
        s.air.airspeed,
        s.controls.elevator,
        s.controls.aileron,
        s.controls.rudder,
        s.thrust,
    ]
}

/// Writes `trajectory` as CSV to any writer.
pub fn write_csv(trajectory: &Trajectory, out: &mut impl Write) -> std::io::Result<()> {
    writeln!(out, "{HEADER}")?;
    for s in &trajectory.samples {
        // 17 significant digits would round-trip exactly; 13 keep files readable and are far
        // below any physical accuracy.
        let mut first = true;
        for v in row(s) {
            if !first {
                out.write_all(b",")?;
            }
            first = false;
            write!(out, "{v:.12e}")?;
        }
        out.write_all(b"\n")?;
    }
    Ok(())
}

/// Writes `trajectory` as CSV to `path`.
pub fn save_csv(trajectory: &Trajectory, path: &Path) -> Result<()> {
    let file = std::fs::File::create(path).map_err(|e| Error::io(path, e))?;
    let mut out = std::io::BufWriter::new(file);
    write_csv(trajectory, &mut out)
        .and_then(|()| out.flush())
        .map_err(|e| Error::io(path, e))
}
