//! `dynstab geometry`: the summary of a geometry (text tables or `--json`), its three-view
//! (`--plot`) and its 3-D view (`--html`); docs/geometry-views.md.

use std::path::PathBuf;

use dynstab::commands::CommandOutput;
use dynstab::commands::geometry::{self, GeometryRequest};

use crate::args::print_notes;
use crate::output::{emit, print_json_sorted};

/// Arguments of `dynstab geometry`.
#[derive(clap::Args)]
pub struct GeometryArgs {
    /// Geometry: an AVL `.avl` file, a dynstab geometry `.toml`, or a built-in name
    /// (uav, uav-vtail35, uav-vtail47, uav-vtail55, transport).
    pub geometry: String,
    /// AVL `.mass` file: its mass, CG and inertias are shown and the CG is marked.
    #[arg(long, value_name = "FILE.mass")]
    pub mass: Option<PathBuf>,
    /// Write the three-view (top, front, side): `.svg` or `.png` by the extension.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,
    /// Write the interactive 3-D view, a self-contained HTML page.
    #[arg(long, value_name = "FILE.html")]
    pub html: Option<PathBuf>,
    /// Print the summary as JSON instead of tables.
    #[arg(long)]
    pub json: bool,
}

impl GeometryArgs {
    /// The library request of these flags.
    pub fn request(&self) -> GeometryRequest {
        GeometryRequest {
            geometry: self.geometry.clone(),
            mass: self.mass.clone(),
            plot: self.plot.clone(),
            html: self.html.clone(),
        }
    }
}

pub fn run(args: GeometryArgs) -> anyhow::Result<()> {
    let outcome = geometry::run(&args.request())?;
    print_notes(&outcome.notes());
    if args.json {
        print_json_sorted(&outcome.json()?)?;
    } else {
        emit(&outcome.text())?;
    }
    for path in &outcome.written {
        crate::output::diagnostic(format_args!("wrote {}", path.display()));
    }
    Ok(())
}
