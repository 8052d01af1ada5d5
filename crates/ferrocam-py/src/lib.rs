//! Python bindings of ferrocam (`import ferrocam`): numpy arrays in and out, the Rust core
//! doing the work with the GIL released around long work. The native module `_ferrocam`
//! holds the classes and functions; the Python package `ferrocam` (python/ferrocam/)
//! arranges them in submodules with typed stubs.

mod args;
mod config;
mod errors;
mod estimate;
mod identify;
mod load;
mod optimize;
mod otg;
mod otg_multi;
mod profile;
mod robot;
mod sim;
mod sizing;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _ferrocam(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    load::register(m)?;
    otg::register(m)?;
    otg_multi::register(m)?;
    profile::register(m)?;
    optimize::register(m)?;
    sim::register(m)?;
    estimate::register(m)?;
    identify::register(m)?;
    robot::register(m)?;
    sizing::register(m)?;
    Ok(())
}
