//! `ferrocam.identify`: ARX models by least squares and instrumental variables, and the
//! pendulum inertia test (§3.1 and eq. 2.20–2.23 of A. Bäckström, "Time-Optimal Control by
//! Iterating Forward and Backward in Time", MSc thesis, Department of Automatic Control,
//! Lund University, 2014).

use ferrocam::identify::arx::{
    ArxEstimate, IoData, instrument, instrumental_variables, least_squares,
};
use ferrocam::identify::inertia::{PendulumTest, pendulum_inertia};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args::{floats, same_length};
use crate::errors::{self, argument};

/// The longest step response `ArxEstimate.step_response` computes.
const MAX_RESPONSE_SAMPLES: usize = 100_000_000;

/// An estimated ARX model y_{k+1} = a_1 y_k + … + a_n y_{k−n+1} + b_1 u_k + … + b_n u_{k−n+1}.
#[pyclass(module = "ferrocam", name = "ArxEstimate", frozen)]
pub struct PyArx {
    estimate: ArxEstimate,
}

#[pymethods]
impl PyArx {
    /// a_1..a_n.
    #[getter]
    fn a<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.estimate.model.a().to_vec().into_pyarray(py)
    }

    /// b_1..b_n.
    #[getter]
    fn b<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.estimate.model.b().to_vec().into_pyarray(py)
    }

    /// The order n.
    #[getter]
    fn order(&self) -> usize {
        self.estimate.model.order()
    }

    /// The sample time [s].
    #[getter]
    fn sample_time(&self) -> f64 {
        self.estimate.model.sample_time()
    }

    /// "ls" (least squares) or "iv" (instrumental variables).
    #[getter]
    fn method(&self) -> &'static str {
        self.estimate.method.short_name()
    }

    /// The covariance of (a_1..a_n, b_1..b_n), a (2n, 2n) array.
    #[getter]
    fn covariance<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let p = 2 * self.estimate.model.order();
        let rows: Vec<Vec<f64>> = self
            .estimate
            .covariance
            .chunks(p)
            .map(<[f64]>::to_vec)
            .collect();
        PyArray2::from_vec2(py, &rows).map_err(|e| argument(e.to_string()))
    }

    /// The standard errors of (a, b).
    #[getter]
    fn standard_errors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.estimate.standard_errors().into_pyarray(py)
    }

    /// The standard deviation of the residuals.
    #[getter]
    fn residual_sigma(&self) -> f64 {
        self.estimate.residual_sigma
    }

    /// Rows of the regression.
    #[getter]
    fn rows(&self) -> usize {
        self.estimate.rows
    }

    /// The model's output for `input` from zero initial conditions.
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        input: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let u = floats(input, "input", 1)?;
        Ok(self
            .estimate
            .model
            .simulate(u.values(), &[])
            .into_pyarray(py))
    }

    /// The step response over `samples` samples (at most 10⁸).
    fn step_response<'py>(
        &self,
        py: Python<'py>,
        samples: usize,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if samples > MAX_RESPONSE_SAMPLES {
            return Err(argument(format!(
                "samples must be <= {MAX_RESPONSE_SAMPLES}, got {samples}"
            )));
        }
        Ok(self.estimate.model.step_response(samples).into_pyarray(py))
    }

    fn __repr__(&self) -> String {
        format!(
            "<ferrocam.ArxEstimate {} order {}: a = {:?}, b = {:?}>",
            self.method(),
            self.order(),
            self.estimate.model.a(),
            self.estimate.model.b()
        )
    }
}

/// Least-squares ARX model of order `order` from the sampled `input` u and `output` y
/// (equal-length 1-D arrays) at `sample_time` [s].
#[pyfunction]
fn identify_arx_ls(
    py: Python<'_>,
    input: &Bound<'_, PyAny>,
    output: &Bound<'_, PyAny>,
    order: usize,
    sample_time: f64,
) -> PyResult<PyArx> {
    let u = floats(input, "input", 1)?;
    let y = floats(output, "output", 1)?;
    same_length(("input", &u), ("output", &y))?;
    let (u, y) = (u.values(), y.values());
    let estimate = py
        .detach(|| least_squares(&IoData::new(u, y)?, order, sample_time))
        .map_err(errors::identify)?;
    Ok(PyArx { estimate })
}

/// Instrumental-variables ARX model: the instruments are the output of the least-squares
/// model of the same order simulated on `input` (the usual two-step IV), or of
/// `instrument_model` when given.
#[pyfunction]
#[pyo3(signature = (input, output, order, sample_time, instrument_model=None))]
fn identify_arx_iv(
    py: Python<'_>,
    input: &Bound<'_, PyAny>,
    output: &Bound<'_, PyAny>,
    order: usize,
    sample_time: f64,
    instrument_model: Option<PyRef<'_, PyArx>>,
) -> PyResult<PyArx> {
    let u = floats(input, "input", 1)?;
    let y = floats(output, "output", 1)?;
    same_length(("input", &u), ("output", &y))?;
    let (u, y) = (u.values(), y.values());
    let given = instrument_model.map(|m| m.estimate.model.clone());
    let estimate = py
        .detach(|| {
            let data = IoData::new(u, y)?;
            let model = match given {
                Some(m) => m,
                None => least_squares(&data, order, sample_time)?.model,
            };
            let z = instrument(&model, &data)?;
            instrumental_variables(&data, &z, order, sample_time)
        })
        .map_err(errors::identify)?;
    Ok(PyArx { estimate })
}

/// The inertia of a body swinging freely about a pivot: N `oscillations` timed over
/// `total_time` [s], mass [kg], distance of the centre of mass from the pivot [m], gravity
/// [m/s²]. Returns a dict "omega" [rad/s], "inertia_pivot" and "inertia_centre" [kg·m²].
#[pyfunction]
#[pyo3(signature = (total_time, oscillations, mass, com_distance, gravity=ferrocam::identify::inertia::STANDARD_GRAVITY))]
fn identify_pendulum<'py>(
    py: Python<'py>,
    total_time: f64,
    oscillations: f64,
    mass: f64,
    com_distance: f64,
    gravity: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let r = pendulum_inertia(&PendulumTest {
        total_time,
        oscillations,
        mass,
        com_distance,
        gravity,
    })
    .map_err(errors::identify)?;
    let d = PyDict::new(py);
    d.set_item("omega", r.omega)?;
    d.set_item("inertia_pivot", r.inertia_pivot)?;
    d.set_item("inertia_centre", r.inertia_centre)?;
    Ok(d)
}

/// Adds the identification functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyArx>()?;
    m.add_function(wrap_pyfunction!(identify_arx_ls, m)?)?;
    m.add_function(wrap_pyfunction!(identify_arx_iv, m)?)?;
    m.add_function(wrap_pyfunction!(identify_pendulum, m)?)?;
    Ok(())
}
