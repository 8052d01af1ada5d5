//! `ferrocam.load`: what the axis drives — J_l(θ) [kg·m²], dJ_l/dθ [kg·m²/rad] and
//! T_l(θ) [N·m] at motor angles θ [rad] from position A, evaluated on arrays.

use std::sync::Arc;

use ferrocam::load::{
    ConstantLoad, Load, PolynomialLoad, SliderCrank, SliderCrankGeometry, TableLoad, TablePoint,
};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;

use crate::args::{Floats, floats, floats_or_scalar, same_length};
use crate::errors;

/// A load model the bindings hold: one of the library's, shared between Python objects and
/// threads.
#[derive(Debug, Clone)]
pub enum LoadModel {
    /// J_l and T_l constant.
    Constant(ConstantLoad),
    /// A spline table.
    Table(Arc<TableLoad>),
    /// The offset slider-crank.
    SliderCrank(SliderCrank),
    /// A polynomial in the scaled position.
    Polynomial(PolynomialLoad),
}

impl LoadModel {
    fn inner(&self) -> &dyn Load {
        match self {
            Self::Constant(l) => l,
            Self::Table(l) => &**l,
            Self::SliderCrank(l) => l,
            Self::Polynomial(l) => l,
        }
    }

    fn kind(&self) -> &'static str {
        match self {
            Self::Constant(_) => "constant",
            Self::Table(_) => "table",
            Self::SliderCrank(_) => "slider-crank",
            Self::Polynomial(_) => "polynomial",
        }
    }
}

impl Load for LoadModel {
    fn inertia(&self, theta: f64) -> (f64, f64) {
        self.inner().inertia(theta)
    }
    fn torque(&self, theta: f64) -> f64 {
        self.inner().torque(theta)
    }
    fn domain(&self) -> Option<(f64, f64)> {
        self.inner().domain()
    }
    fn is_constant(&self) -> bool {
        self.inner().is_constant()
    }
}

/// A load model: evaluate it on arrays of motor angles, or pass it to `optimize`, `otg.plan`
/// and the other calls that take a `load`. Build one with `ferrocam.load.table`,
/// `slider_crank`, `polynomial`, `constant` or `reference`.
#[pyclass(module = "ferrocam", name = "Load", frozen)]
pub struct PyLoad {
    pub model: LoadModel,
}

fn map<'py>(
    py: Python<'py>,
    theta: &Floats<'_>,
    f: impl Fn(f64) -> f64 + Sync,
) -> Bound<'py, PyArray1<f64>> {
    let values = theta.values();
    let out: Vec<f64> = py.detach(|| values.iter().map(|&t| f(t)).collect());
    out.into_pyarray(py)
}

#[pymethods]
impl PyLoad {
    /// J_l(θ) [kg·m²] at the motor angles `theta` [rad from A] (a number or a 1-D array).
    fn inertia<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let theta = floats_or_scalar(theta, "theta")?;
        Ok(map(py, &theta, |t| self.model.inertia(t).0))
    }

    /// dJ_l/dθ [kg·m²/rad] at `theta` [rad].
    fn slope<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let theta = floats_or_scalar(theta, "theta")?;
        Ok(map(py, &theta, |t| self.model.inertia(t).1))
    }

    /// T_l(θ) [N·m] at `theta` [rad]: the torque the motor supplies to hold the load.
    fn torque<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let theta = floats_or_scalar(theta, "theta")?;
        Ok(map(py, &theta, |t| self.model.torque(t)))
    }

    /// The motor-angle interval [rad] on which the model is defined, or None.
    #[getter]
    fn domain(&self) -> Option<(f64, f64)> {
        self.model.domain()
    }

    /// Whether J_l and T_l are the same everywhere.
    #[getter]
    fn is_constant(&self) -> bool {
        self.model.is_constant()
    }

    /// "constant", "table", "slider-crank" or "polynomial".
    #[getter]
    fn kind(&self) -> &'static str {
        self.model.kind()
    }

    /// Checks that the load can carry a motion over [start, end] rad with the rotor
    /// inertia `rotor_inertia` [kg·m²]: in its domain, finite, J_l ≥ 0, J_r + J_l > 0 at
    /// 2049 points. Raises LoadError naming the position otherwise.
    #[pyo3(signature = (start, end, rotor_inertia=0.0))]
    fn check_motion(&self, start: f64, end: f64, rotor_inertia: f64) -> PyResult<()> {
        ferrocam::load::check_motion(&self.model, rotor_inertia, start, end).map_err(errors::load)
    }

    fn __repr__(&self) -> String {
        format!("<ferrocam.Load {}>", self.model.kind())
    }
}

/// A load table θ [rad from A] → J_l [kg·m²] (and T_l [N·m] if `torque` is given),
/// interpolated by cubic splines with not-a-knot ends. θ strictly increasing, at least 4
/// rows, J_l ≥ 0, all finite.
#[pyfunction]
#[pyo3(signature = (theta, inertia, torque=None))]
fn load_table(
    theta: &Bound<'_, PyAny>,
    inertia: &Bound<'_, PyAny>,
    torque: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyLoad> {
    let theta = floats(theta, "theta", 1)?;
    let inertia = floats(inertia, "inertia", 1)?;
    same_length(("theta", &theta), ("inertia", &inertia))?;
    let torque = torque.map(|t| floats(t, "torque", 1)).transpose()?;
    if let Some(t) = &torque {
        same_length(("theta", &theta), ("torque", t))?;
    }
    let points: Vec<TablePoint> = (0..theta.len())
        .map(|i| TablePoint {
            theta: theta.values()[i],
            inertia: inertia.values()[i],
            torque: torque.as_ref().map(|t| t.values()[i]),
        })
        .collect();
    let table = TableLoad::new(&points).map_err(errors::load)?;
    Ok(PyLoad {
        model: LoadModel::Table(Arc::new(table)),
    })
}

/// An offset slider-crank on the motor (direct drive), from the folded dead centre A.
/// Lengths [m], masses [kg], inertias [kg·m²]; `offset` [m] of the guide, or derived from
/// `stroke` [rad] (default: the reference's 173.8°) when None; `gravity` (g_x, g_y) [m/s²]
/// in the mechanism frame (x along the guide). Defaults: the reference mechanism.
#[pyfunction]
#[pyo3(signature = (
    crank_radius=ferrocam::reference::CRANK_RADIUS, rod_length=ferrocam::reference::ROD_LENGTH,
    rod_com=0.11, rod_mass=0.3, sledge_mass=2.264, rod_inertia=0.00121, crank_inertia=0.001134,
    offset=None, stroke=None, gravity=(0.0, 0.0)
))]
#[allow(clippy::too_many_arguments)]
fn load_slider_crank(
    crank_radius: f64,
    rod_length: f64,
    rod_com: f64,
    rod_mass: f64,
    sledge_mass: f64,
    rod_inertia: f64,
    crank_inertia: f64,
    offset: Option<f64>,
    stroke: Option<f64>,
    gravity: (f64, f64),
) -> PyResult<PyLoad> {
    let offset = match offset {
        Some(e) => e,
        None => SliderCrankGeometry::offset_for_stroke(
            crank_radius,
            rod_length,
            stroke.unwrap_or(ferrocam::reference::STROKE),
        )
        .map_err(errors::load)?,
    };
    let geometry = SliderCrankGeometry {
        crank_radius,
        rod_length,
        rod_com,
        rod_mass,
        rod_inertia,
        sledge_mass,
        crank_inertia,
        offset,
    };
    let crank = SliderCrank::new(geometry, [gravity.0, gravity.1]).map_err(errors::load)?;
    Ok(PyLoad {
        model: LoadModel::SliderCrank(crank),
    })
}

/// J_l(φ) = Σ a_i φ^i [kg·m²] in the scaled position φ = 2θ/Δθ − 1 over the stroke
/// Δθ = `stroke` [rad] (the form the estimator fits); degree ≤ 15.
#[pyfunction]
fn load_polynomial(coefficients: &Bound<'_, PyAny>, stroke: f64) -> PyResult<PyLoad> {
    let c = floats(coefficients, "coefficients", 1)?;
    let p = PolynomialLoad::new(c.values(), stroke).map_err(errors::load)?;
    Ok(PyLoad {
        model: LoadModel::Polynomial(p),
    })
}

/// A constant load inertia `inertia` [kg·m²] ≥ 0 and load torque `torque` [N·m].
#[pyfunction]
#[pyo3(signature = (inertia, torque=0.0))]
fn load_constant(inertia: f64, torque: f64) -> PyResult<PyLoad> {
    let c = ConstantLoad::new(inertia)
        .and_then(|c| c.with_torque(torque))
        .map_err(errors::load)?;
    Ok(PyLoad {
        model: LoadModel::Constant(c),
    })
}

/// The built-in reference mechanism: the offset slider-crank of 173.8° stroke, horizontal.
#[pyfunction]
fn load_reference() -> PyLoad {
    PyLoad {
        model: LoadModel::SliderCrank(ferrocam::reference::load()),
    }
}

/// Adds the load classes and functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyLoad>()?;
    m.add_function(wrap_pyfunction!(load_table, m)?)?;
    m.add_function(wrap_pyfunction!(load_slider_crank, m)?)?;
    m.add_function(wrap_pyfunction!(load_polynomial, m)?)?;
    m.add_function(wrap_pyfunction!(load_constant, m)?)?;
    m.add_function(wrap_pyfunction!(load_reference, m)?)?;
    Ok(())
}

impl LoadModel {
    /// Whether this is a constant load (the closed-form planners take it).
    pub fn is_constant_model(&self) -> bool {
        matches!(self, Self::Constant(_))
    }
}
