//! The CLI's integration tests, one test binary (`it`) for all of them: each file of this folder
//! is a module running the `dynstab` binary, and the shared helpers are compiled once, here.
//! Before, every file was its own binary (issue 21, item 6).
//!
//! Run one file's tests with a filter: `cargo test --release -p dynstab-cli --test it fit_cli::`.

mod cli_support;
// The library's fit-test helpers (seeded noise, CSV records), shared with crates/dynstab/tests.
#[path = "../../../dynstab/tests/it/fit_support/mod.rs"]
#[allow(dead_code, reason = "the seeded noise is for the library's fit tests")]
mod fit_support;

mod avl_cdcl_cli;
mod avl_images_cli;
mod avl_modes_cli;
mod avl_run_cli;
mod bands_cli;
mod cg_cli;
mod cli_simulate;
mod command_output_files;
mod command_output_fits;
mod command_output_flight;
mod commands_from_json;
mod design_input_cli;
mod diagnostics_stderr;
mod error_estimate_cli;
mod fit_cli;
mod geometry_cli;
mod geometry_views_cli;
mod guards_fit_cli;
mod hardening_files;
mod hardening_fit;
mod hardening_messages;
mod hardening_validity;
mod identify_cli;
mod interop_cli;
mod linear_cli;
mod modes_uncertainty_cli;
mod oscillate_cli;
mod oscillate_guards;
mod oscillate_harmonic_cli;
mod report_cli;
mod report_fixes;
mod requests_cli;
mod resource_limits;
mod simulate_start_cli;
mod snapshot_json;
mod stdout_errors;
mod stdout_every_command;
mod study_cli;
mod vlm_cli;
mod write_aero_uncertainty;
