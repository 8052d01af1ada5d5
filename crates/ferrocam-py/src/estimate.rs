//! `ferrocam.estimate`: the on-line inertia estimator (§3 of F. Vanbecelaere et al.,
//! "On-line motion profile optimization for reciprocating mechanisms", Mechanism and
//! Machine Theory, 2022, doi:10.1016/j.mechmachtheory.2022.104833) — streaming, one
//! `step` per controller sample, or over whole arrays — with the configuration's
//! `[estimator]`, `[estimation]` and `[axis]`.

use std::path::PathBuf;

use ferrocam::estimate::{
    Estimate, EstimatorConfig, InertiaEstimator, Measurement, estimate_trace, fit_error,
};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::args::{common_length, floats, floats_or_scalar};
use crate::config::Source;
use crate::errors::{self, argument};
use crate::load::{LoadModel, PyLoad};

/// The estimator's configuration from `source` at `frequency` [Hz], and the epsilon of a
/// fit against the configured load when `fit` is given.
fn setup(source: &Source, frequency: Option<f64>) -> anyhow::Result<EstimatorConfig> {
    let config = source.read()?;
    config.estimator_config(&config.machine()?, frequency)
}

fn estimate_dict<'py>(py: Python<'py>, e: &Estimate) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("position", e.position)?;
    d.set_item("modulus", e.modulus)?;
    d.set_item("modulus_average", e.modulus_average)?;
    d.set_item("lower", e.roots.lower)?;
    d.set_item("upper", e.roots.upper)?;
    d.set_item("inertia", e.inertia)?;
    d.set_item("threshold", e.threshold)?;
    d.set_item("selected_upper", e.upper)?;
    d.set_item("fitted", e.fitted)?;
    Ok(d)
}

/// The streaming inertia estimator: call `step` once per controller sample with the
/// measured motor position [rad from A], speed [rad/s], torque [N·m] and x_est; after the
/// falling edge of x_est, `last_fit` holds Ĵ_l(φ). `config` a TOML path (None: the
/// reference axis and stroke), `frequency` the injected frequency [Hz] (None:
/// `[estimation] frequency`).
#[pyclass(module = "ferrocam", name = "Estimator")]
pub struct PyEstimator {
    estimator: InertiaEstimator,
}

#[pymethods]
impl PyEstimator {
    #[new]
    #[pyo3(signature = (config=None, *, frequency=None, **sections))]
    fn new(
        py: Python<'_>,
        config: Option<PathBuf>,
        frequency: Option<f64>,
        sections: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let source = Source::new(config, sections)?;
        let config = py
            .detach(|| setup(&source, frequency))
            .map_err(|e| errors::job(&e))?;
        let estimator = InertiaEstimator::new(&config).map_err(errors::estimate)?;
        Ok(Self { estimator })
    }

    /// One sample: position [rad], speed [rad/s], torque [N·m], estimating (x_est). Returns
    /// a dict: "position" (the DFT window's centre), "modulus", "modulus_average", the
    /// roots "lower" and "upper" [kg·m²], "inertia" (Ĵ_l(n), NaN while there is none),
    /// "threshold", "selected_upper", "fitted".
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        position: f64,
        speed: f64,
        torque: f64,
        estimating: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let e = self.estimator.step(Measurement {
            position,
            speed,
            torque,
            estimating,
        });
        estimate_dict(py, &e)
    }

    /// The window N = 1/(f t_s) [samples].
    #[getter]
    fn window(&self) -> usize {
        self.estimator.window()
    }

    /// The fit of the last finished interval as power coefficients a_0..a_d of
    /// Ĵ_l(φ) = Σ a_i φ^i [kg·m²], φ = 2θ/Δθ − 1, or None before the first.
    #[getter]
    fn last_fit<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.estimator
            .last_load()
            .map(|l| l.coefficients().to_vec().into_pyarray(py))
    }

    /// The fit of the last finished interval as a `ferrocam.Load`, or None.
    fn last_load(&self) -> Option<PyLoad> {
        self.estimator.last_load().map(|l| PyLoad {
            model: LoadModel::Polynomial(l),
        })
    }
}

/// The estimator over whole arrays of position [rad], speed [rad/s], torque [N·m] and
/// `estimating` (x_est as 0/1 or bools; None: the whole trace is one interval), with the
/// configuration of `config` (None: the reference) at `frequency` [Hz]. Returns a dict:
/// "estimates" (a dict of arrays, one value per sample, as `Estimator.step`), "fits" (one
/// dict per finished interval: "start", "end", "coefficients", "samples_used"), "window",
/// and "epsilon" — ε = RMS(Ĵ_l − J_l)/mean(J_l) of the last fit against the configured load
/// (or `reference`, a `ferrocam.Load`), None without a fit.
#[pyfunction]
#[pyo3(signature = (position, speed, torque, estimating=None, *, config=None, frequency=None, reference=None, **sections))]
#[allow(clippy::too_many_arguments)]
fn estimate_run<'py>(
    py: Python<'py>,
    position: &Bound<'py, PyAny>,
    speed: &Bound<'py, PyAny>,
    torque: &Bound<'py, PyAny>,
    estimating: Option<&Bound<'py, PyAny>>,
    config: Option<PathBuf>,
    frequency: Option<f64>,
    reference: Option<PyRef<'py, PyLoad>>,
    sections: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let p = floats(position, "position", 1)?;
    let w = floats(speed, "speed", 1)?;
    let t = floats(torque, "torque", 1)?;
    let x = estimating
        .map(|x| floats_or_scalar(x, "estimating"))
        .transpose()?;
    let mut named = vec![("position", &p), ("speed", &w), ("torque", &t)];
    if let Some(x) = &x {
        named.push(("estimating", x));
    }
    let n = common_length(&named)?;
    for (name, a) in &named[..3] {
        if a.len() != n {
            return Err(argument(format!(
                "{name} must have {n} values, got {}",
                a.len()
            )));
        }
    }
    if let Some(x) = &x
        && let Some(i) = x.values().iter().position(|&v| v != 0.0 && v != 1.0)
    {
        return Err(argument(format!(
            "estimating[{i}] must be 0 or 1 (x_est), got {}",
            x.values()[i]
        )));
    }
    let measurements: Vec<Measurement> = (0..n)
        .map(|i| Measurement {
            position: p.values()[i],
            speed: w.values()[i],
            torque: t.values()[i],
            estimating: x.as_ref().is_none_or(|x| x.at(i) != 0.0),
        })
        .collect();
    let source = Source::new(config, sections)?;
    let truth = reference.map(|r| r.model.clone());
    let (run, epsilon) = py
        .detach(|| -> anyhow::Result<_> {
            let read = source.read()?;
            let machine = read.machine()?;
            let config = read.estimator_config(&machine, frequency)?;
            let run = estimate_trace(&config, &measurements)?;
            let epsilon = run.fits.last().map(|f| match &truth {
                Some(t) => fit_error(&f.load, t, config.stroke),
                None => fit_error(&f.load, &*machine.load, config.stroke),
            });
            Ok((run, epsilon))
        })
        .map_err(|e| errors::job(&e))?;
    let column = |f: fn(&Estimate) -> f64| run.estimates.iter().map(f).collect::<Vec<f64>>();
    let flag = |f: fn(&Estimate) -> bool| run.estimates.iter().map(f).collect::<Vec<bool>>();
    let estimates = PyDict::new(py);
    estimates.set_item("position", column(|e| e.position).into_pyarray(py))?;
    estimates.set_item("modulus", column(|e| e.modulus).into_pyarray(py))?;
    estimates.set_item(
        "modulus_average",
        column(|e| e.modulus_average).into_pyarray(py),
    )?;
    estimates.set_item("lower", column(|e| e.roots.lower).into_pyarray(py))?;
    estimates.set_item("upper", column(|e| e.roots.upper).into_pyarray(py))?;
    estimates.set_item("inertia", column(|e| e.inertia).into_pyarray(py))?;
    estimates.set_item("threshold", flag(|e| e.threshold).into_pyarray(py))?;
    estimates.set_item("selected_upper", flag(|e| e.upper).into_pyarray(py))?;
    estimates.set_item("fitted", flag(|e| e.fitted).into_pyarray(py))?;
    let fits = PyList::empty(py);
    for f in &run.fits {
        let d = PyDict::new(py);
        d.set_item("start", f.start)?;
        d.set_item("end", f.end)?;
        d.set_item(
            "coefficients",
            f.load.coefficients().to_vec().into_pyarray(py),
        )?;
        d.set_item("samples_used", f.samples_used)?;
        fits.append(d)?;
    }
    let d = PyDict::new(py);
    d.set_item("estimates", estimates)?;
    d.set_item("fits", fits)?;
    d.set_item("window", run.window)?;
    d.set_item("epsilon", epsilon)?;
    Ok(d)
}

/// ε = RMS(Ĵ_l − J_l)/mean(J_l) over the stroke [0, `stroke`] rad between two loads.
#[pyfunction]
fn estimate_fit_error(estimate: PyRef<'_, PyLoad>, truth: PyRef<'_, PyLoad>, stroke: f64) -> f64 {
    fit_error(&estimate.model, &truth.model, stroke)
}

/// Adds the estimator.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyEstimator>()?;
    m.add_function(wrap_pyfunction!(estimate_run, m)?)?;
    m.add_function(wrap_pyfunction!(estimate_fit_error, m)?)?;
    Ok(())
}
