//! `ferrocam.sizing`: the cycle figures of a motor and gear on a mechanism — RMS and peak
//! torque, peak speed and their utilisation of the motor's ratings — for cheb5, a classic
//! law or the optimum within the motor's limits.

use std::path::PathBuf;

use anyhow::Context;
use ferrocam::optimize::OptimizeOptions;
use ferrocam::profile::{Chebyshev, Direction};
use ferrocam::sizing::{
    CycleFigures, CycleProblem, MovementFigures, classic_cycle, cycle_figures, optimized_cycle,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::config::Source;
use crate::errors;
use crate::profile::classic_shape;

fn movement<'py>(py: Python<'py>, m: &MovementFigures) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("rms", m.rms)?;
    d.set_item("peak", m.peak)?;
    d.set_item("peak_time", m.peak_time)?;
    d.set_item("torque_utilisation", m.utilisation.torque)?;
    d.set_item("speed_utilisation", m.utilisation.speed)?;
    d.set_item("peak_speed", m.utilisation.peak_speed)?;
    Ok(d)
}

fn figures<'py>(py: Python<'py>, f: &CycleFigures) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("forward", movement(py, &f.forward)?)?;
    d.set_item("backward", movement(py, &f.backward)?)?;
    d.set_item("holding", f.holding.to_vec())?;
    d.set_item("rms_torque", f.rms_torque)?;
    d.set_item("peak_torque", f.peak_torque)?;
    d.set_item("peak_speed", f.peak_speed)?;
    d.set_item("thermal_utilisation", f.thermal_utilisation)?;
    d.set_item("peak_utilisation", f.peak_utilisation)?;
    d.set_item("curve_utilisation", f.curve_utilisation)?;
    d.set_item("speed_utilisation", f.speed_utilisation)?;
    let v = PyDict::new(py);
    v.set_item("thermal", f.verdict.thermal)?;
    v.set_item("peak", f.verdict.peak)?;
    v.set_item("speed", f.verdict.speed)?;
    v.set_item("passes", f.verdict.passes())?;
    d.set_item("verdict", v)?;
    Ok(d)
}

/// The cycle figures of the mechanism, motor and gear of `config` (a TOML path with
/// `[motor]` and `[gear]`; None: the reference mechanism on its direct drive) for `law`:
/// "cheb5", "optimized" (the `[optimize] degree` optimum within the motor's limits), or a
/// classic law ("trapezoidal", "cycloidal", "polynomial345", "modified_sine"). Returns a
/// dict: per movement "rms", "peak" [N·m], "peak_time" [s], utilisations; over the cycle
/// "rms_torque", "peak_torque" [N·m], "peak_speed" [rad/s], the utilisations and the
/// "verdict".
#[pyfunction]
#[pyo3(signature = (config=None, law="cheb5", **sections))]
fn sizing_cycle_figures<'py>(
    py: Python<'py>,
    config: Option<PathBuf>,
    law: &str,
    sections: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let shape = match law {
        "cheb5" | "optimized" => None,
        other => Some(classic_shape(other)?),
    };
    let optimized = law == "optimized";
    let source = Source::new(config, sections)?;
    let result = py
        .detach(|| -> anyhow::Result<CycleFigures> {
            let job = source.read()?.sizing()?;
            let problem =
                CycleProblem::new(&job.load, &job.cycle, &job.motor, job.gear, job.load_torque)
                    .context("setting up the cycle's torque problem")?;
            Ok(match (shape, optimized) {
                (Some(s), _) => classic_cycle(&problem, &job.motor, s)?,
                (None, true) => {
                    optimized_cycle(
                        &problem,
                        &job.motor,
                        job.degree,
                        &OptimizeOptions::default(),
                    )?
                    .1
                }
                (None, false) => cycle_figures(
                    &problem,
                    &Chebyshev::cheb5(Direction::Forward),
                    &Chebyshev::cheb5(Direction::Backward),
                    &job.motor,
                )?,
            })
        })
        .map_err(|e| {
            if e.chain().any(|c| c.is::<ferrocam::sizing::SizingError>()) {
                errors::sizing(format!("{e:#}"))
            } else {
                errors::job(&e)
            }
        })?;
    figures(py, &result)
}

/// Adds the sizing functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(sizing_cycle_figures, m)?)?;
    Ok(())
}
