//! `beadpath._core`: the thin PyO3 binding of beadpath-core. Every function converts
//! the Python values, calls the core and converts the answer; the exceptions are the
//! classes of `beadpath.errors`. By concept: [`errors`] (error mapping, the guard of
//! long calls), [`convert`] (values both ways), [`plan`], [`print`], [`grid`], [`env`], [`site`],
//! [`registry`] (planners, options, metric names).

mod convert;
mod env;
mod errors;
mod gcode;
mod grid;
mod plan;
mod print;
mod program;
mod program_build;
mod registry;
mod robot;
mod sensing;
mod site;
mod timing;

use beadpath_core::Error;
use pyo3::prelude::*;

/// Raise a Rust panic inside the guard (tests check it becomes `InternalError`).
#[pyfunction]
fn _panic_for_test(py: Python<'_>) -> PyResult<()> {
    errors::run_core(py, errors::Stop::OnCancel, |_| -> Result<(), Error> {
        panic!("deliberate panic for the test suite")
    })
}

/// The `beadpath._core` module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::install_quiet_hook();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(registry::planners, m)?)?;
    m.add_function(wrap_pyfunction!(registry::option_specs, m)?)?;
    m.add_function(wrap_pyfunction!(registry::metric_names, m)?)?;
    m.add_function(wrap_pyfunction!(registry::resolve_params, m)?)?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    m.add_function(wrap_pyfunction!(plan::check_scene, m)?)?;
    m.add_function(wrap_pyfunction!(print::plan_print, m)?)?;
    m.add_function(wrap_pyfunction!(grid::grid_path, m)?)?;
    m.add_function(wrap_pyfunction!(sensing::first_within, m)?)?;
    m.add_function(wrap_pyfunction!(timing::motion_profile, m)?)?;
    m.add_function(wrap_pyfunction!(timing::program_timing, m)?)?;
    m.add_function(wrap_pyfunction!(gcode::gcode_lines, m)?)?;
    m.add_function(wrap_pyfunction!(program_build::build_print_moves, m)?)?;
    m.add_function(wrap_pyfunction!(program_build::pump_split, m)?)?;
    m.add_function(wrap_pyfunction!(robot::tangent_headings, m)?)?;
    m.add_function(wrap_pyfunction!(robot::rapid_targets, m)?)?;
    m.add_function(wrap_pyfunction!(robot::krl_motions, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    m.add_class::<env::PyEnvironment>()?;
    m.add_class::<grid::PyGridMap>()?;
    m.add_class::<site::PySite>()?;
    Ok(())
}
