//! Python bindings of ferrocam (`import ferrocam`): numpy arrays in and out, the Rust core
//! doing the work with the GIL released around long work. The native module `_ferrocam`
//! holds the classes and functions; the Python package `ferrocam` (python/ferrocam/)
//! arranges them in submodules with typed stubs.

mod args;
mod errors;
mod load;
mod otg;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _ferrocam(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    load::register(m)?;
    otg::register(m)?;
    Ok(())
}
