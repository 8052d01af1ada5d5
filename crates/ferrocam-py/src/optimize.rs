//! `ferrocam.optimize`: the energy-optimal Chebyshev profile — the free coefficients
//! p_6..p_n that minimise the RMS motor torque of a movement (eq. 9–11, backward eq. 38 of
//! F. Vanbecelaere et al., "On-line motion profile optimization for reciprocating
//! mechanisms", Mechanism and Machine Theory, 2022, doi:10.1016/j.mechmachtheory.2022.104833)
//! — by the library's BFGS search from cheb5.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use ferrocam::optimize::{OptimizeOptions, Optimized, optimize};
use ferrocam::profile::Direction;
use ferrocam::torque::{LoadTorque, TorqueProblem};
use ferrocam_cli::config::Machine;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::config::Source;
use crate::errors::{self, argument};
use crate::load::{LoadModel, PyLoad};
use crate::profile::{Law, PyLaw};

/// One optimized movement: the profile, T_RMS and T_max [N·m] of cheb5 (before) and of the
/// optimum (after), the search's work and whether it converged.
#[pyclass(module = "ferrocam", name = "Optimized", frozen)]
pub struct PyOptimized {
    /// "forward" (A → B) or "backward" (B → A).
    #[pyo3(get)]
    direction: &'static str,
    /// Chebyshev degree n.
    #[pyo3(get)]
    degree: usize,
    /// RMS motor torque of cheb5 [N·m].
    #[pyo3(get)]
    rms_before: f64,
    /// RMS motor torque of the optimum [N·m].
    #[pyo3(get)]
    rms_after: f64,
    /// Peak |motor torque| of cheb5 [N·m].
    #[pyo3(get)]
    peak_before: f64,
    /// Peak |motor torque| of the optimum [N·m].
    #[pyo3(get)]
    peak_after: f64,
    /// BFGS iterations.
    #[pyo3(get)]
    iterations: usize,
    /// Objective and gradient evaluations.
    #[pyo3(get)]
    evaluations: usize,
    /// Whether the gradient tolerance was met.
    #[pyo3(get)]
    converged: bool,
    /// (x, φ'(x)) where the optimum moves backwards inside the stroke, or None.
    #[pyo3(get)]
    reversal: Option<(f64, f64)>,
    /// Wall time of the search [s] (measured, varies from run to run).
    #[pyo3(get)]
    solve_time_s: f64,
    free: Vec<f64>,
    all: Vec<f64>,
    law: Law,
}

#[pymethods]
impl PyOptimized {
    /// The free coefficients p_6..p_n of the optimum.
    #[getter]
    fn free_coefficients<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.free.clone().into_pyarray(py)
    }

    /// All coefficients p_0..p_n of the optimum.
    #[getter]
    fn coefficients<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.all.clone().into_pyarray(py)
    }

    /// The optimum as a profile (a `ferrocam.profile.Law`).
    #[getter]
    fn profile(&self) -> PyLaw {
        PyLaw { law: self.law }
    }

    /// rms_after / rms_before − 1 (negative: a reduction).
    #[getter]
    fn rms_change(&self) -> f64 {
        self.rms_after / self.rms_before - 1.0
    }

    /// peak_after / peak_before − 1.
    #[getter]
    fn peak_change(&self) -> f64 {
        self.peak_after / self.peak_before - 1.0
    }

    fn __repr__(&self) -> String {
        format!(
            "<ferrocam.Optimized {} cheb{}: T_RMS {:.3} -> {:.3} N·m, p6.. = {:?}>",
            self.direction, self.degree, self.rms_before, self.rms_after, self.free
        )
    }
}

impl PyOptimized {
    fn new(direction: Direction, o: &Optimized, solve_time_s: f64) -> Self {
        Self {
            direction: match direction {
                Direction::Forward => "forward",
                Direction::Backward => "backward",
            },
            degree: o.profile.degree(),
            rms_before: o.rms_before,
            rms_after: o.rms_after,
            peak_before: o.peak_before,
            peak_after: o.peak_after,
            iterations: o.iterations,
            evaluations: o.evaluations,
            converged: o.converged,
            reversal: o.reversal.map(|r| (r.x, r.velocity)),
            solve_time_s,
            free: o.profile.free_coefficients().to_vec(),
            all: o.profile.coefficients().to_vec(),
            law: Law::Chebyshev(o.profile),
        }
    }
}

/// The mechanism of `source`, its load replaced by `load` if given (checked over the
/// stroke).
pub fn machine(source: &Source, load: Option<LoadModel>) -> anyhow::Result<Machine> {
    let config = source.read()?;
    let mut machine = config.machine()?;
    if let Some(model) = load {
        ferrocam::load::check_motion(
            &model,
            machine.axis.rotor_inertia,
            0.0,
            machine.cycle.stroke,
        )
        .context("load")?;
        machine.load = Box::new(model);
    }
    Ok(machine)
}

/// Optimizes the movement(s) of a mechanism: `config` a TOML path (None: the built-in
/// reference mechanism), with keyword sections over it (e.g. `cycle={"t_ab": 0.08}`) and
/// `load` (a `ferrocam.Load`) replacing its `[load]`; `degree` (≥ 5) and `direction`
/// ("forward", "backward" or "both") replace its `[optimize]` ones, `include_load_torque`
/// (None: the config's) whether T_l enters eq. (9). Returns an `Optimized`, or the tuple
/// (forward, backward) for "both".
#[pyfunction]
#[pyo3(signature = (config=None, degree=7, direction="forward", *, load=None, include_load_torque=None, **sections))]
fn optimize_profile(
    py: Python<'_>,
    config: Option<PathBuf>,
    degree: usize,
    direction: &str,
    load: Option<PyRef<'_, PyLoad>>,
    include_load_torque: Option<bool>,
    sections: Option<&Bound<'_, PyDict>>,
) -> PyResult<Py<PyAny>> {
    let directions: &[Direction] = match direction {
        "forward" => &[Direction::Forward],
        "backward" => &[Direction::Backward],
        "both" => &[Direction::Forward, Direction::Backward],
        other => {
            return Err(argument(format!(
                "direction must be \"forward\", \"backward\" or \"both\", got {other:?}"
            )));
        }
    };
    let source = Source::new(config, sections)?;
    let load = load.map(|l| l.model.clone());
    let results = py
        .detach(|| -> anyhow::Result<Vec<PyOptimized>> {
            let m = machine(&source, load)?;
            let load_torque = match include_load_torque {
                Some(true) => LoadTorque::Include,
                Some(false) => LoadTorque::Neglect,
                None => source.read()?.optimize.load_torque(),
            };
            directions
                .iter()
                .map(|&d| {
                    let problem = TorqueProblem::for_cycle(
                        &m.load,
                        m.axis.rotor_inertia,
                        &m.cycle,
                        d,
                        load_torque,
                    )
                    .with_context(|| format!("setting up the {d:?} torque problem"))?;
                    let start = Instant::now();
                    let best = optimize(&problem, d, degree, &OptimizeOptions::default())
                        .with_context(|| format!("optimizing the {d:?} movement"))?;
                    Ok(PyOptimized::new(d, &best, start.elapsed().as_secs_f64()))
                })
                .collect()
        })
        .map_err(|e| errors::job(&e))?;
    let mut results = results.into_iter();
    match (results.next(), results.next()) {
        (Some(f), None) => Ok(Py::new(py, f)?.into_any()),
        (Some(f), Some(b)) => Ok((Py::new(py, f)?, Py::new(py, b)?)
            .into_pyobject(py)?
            .into_any()
            .unbind()),
        _ => Err(argument("no movement selected")),
    }
}

/// Adds the optimizer.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyOptimized>()?;
    m.add_function(wrap_pyfunction!(optimize_profile, m)?)?;
    Ok(())
}
