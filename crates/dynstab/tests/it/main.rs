//! The library's integration tests, one test binary (`it`) for all of them: each file of this
//! folder is a module, and the shared helpers (`*_support/`) are compiled once, here. Before,
//! every file was its own binary linking the whole library again (issue 21, item 6).
//!
//! Run one file's tests with a filter: `cargo test --release -p dynstab --test it vlm_theory::`.

mod avl_support;
mod f16_support;
mod identify_output_error;
// Shared with the CLI's fit tests (its tests/it/main.rs), which alone write CSV records.
#[allow(dead_code, reason = "write_csv is for the CLI's fit tests")]
mod fit_support;
mod harmonic_support;
mod identify_support;
mod uvlm_support;

mod aero_tabular;
mod avl_modes;
mod cg_shift;
mod export_avl;
mod export_guards;
mod export_jsbsim;
mod export_state_space;
mod f16_book;
mod f16_library;
mod fit_forced;
mod fit_forced_guards;
mod fit_free;
mod fit_records_in_memory;
mod fit_static;
mod fuzz_regressions;
mod geometry_input;
mod geometry_summary;
mod geometry_transform;
mod harmonic_estimate;
mod harmonic_finite_wing;
mod harmonic_limits;
mod harmonic_theodorsen;
mod harmonic_time_marching;
mod identify_compatibility;
mod identify_equation_error;
mod identify_frequency;
mod identify_multisine;
mod interop_read;
mod lattice_error_estimate;
mod linear_disturbances;
mod linear_modes;
mod mode_shapes;
mod mode_uncertainty;
mod properties_aircraft;
mod properties_csv;
mod properties_lattice;
mod propulsion_table;
mod response_bands;
mod simulate_departure;
mod simulate_physics;
mod span_efficiency;
mod span_loading;
mod study_html;
mod uvlm_betadot;
mod uvlm_far_wake;
mod uvlm_guards;
mod uvlm_properties;
mod uvlm_pterasoftware;
mod uvlm_spacing;
mod uvlm_theodorsen;
mod view3d;
mod vlm_avl_body;
mod vlm_avl_cdcl;
mod vlm_avl_core;
mod vlm_avl_distribution;
mod vlm_avl_images;
mod vlm_avl_reference;
mod vlm_avl_run;
mod vlm_input;
mod vlm_symmetry;
mod vlm_theory;
