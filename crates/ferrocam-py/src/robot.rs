//! `ferrocam.robot`: the delta robot — inverse and forward kinematics and the inverse
//! rigid-body dynamics (§2.1–2.3 of A. Bäckström, "Time-Optimal Control by Iterating
//! Forward and Backward in Time", MSc thesis, Department of Automatic Control, Lund
//! University, 2014, with the corrections the library documents), vectorised over rows of
//! (n, 3) arrays.

use std::path::PathBuf;

use ferrocam::robot::delta::{DeltaError, DeltaRobot, PlateMotion};
use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args::points3;
use crate::config::Source;
use crate::errors::{self, argument};

/// A delta robot (frame: y up; arm angles θ_i [rad], 0 with the axis–elbow line horizontal
/// outward, positive with the elbow moving down). `config` a TOML path with a `[robot]`
/// section (None: the built-in reference robot).
#[pyclass(module = "ferrocam", name = "DeltaRobot", frozen)]
pub struct PyDelta {
    robot: DeltaRobot,
}

/// (n, 3) rows as an array; a single point in gives a (3,) array.
fn rows<'py>(py: Python<'py>, rows: &[[f64; 3]], single: bool) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    let array = flat.into_pyarray(py);
    if single {
        Ok(array.into_any())
    } else {
        Ok(array.reshape([rows.len(), 3])?.into_any())
    }
}

/// Applies `f` to every row, naming the row of the first failure.
fn each(
    points: &[[f64; 3]],
    f: impl Fn([f64; 3]) -> Result<[f64; 3], DeltaError> + Sync,
) -> PyResult<Vec<[f64; 3]>> {
    points
        .iter()
        .enumerate()
        .map(|(i, &p)| f(p).map_err(|e| errors::robot(format!("row {i}: {e}"))))
        .collect()
}

#[pymethods]
impl PyDelta {
    #[new]
    #[pyo3(signature = (config=None, **sections))]
    fn new(config: Option<PathBuf>, sections: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let source = Source::new(config, sections)?;
        let robot = source
            .read()
            .and_then(|c| c.delta_robot())
            .map_err(|e| errors::job(&e))?;
        Ok(Self { robot })
    }

    /// Arm angles θ [rad] for plate positions [m]: (3,) or (n, 3) in, the same shape out
    /// (elbows out). Raises RobotError naming the row outside the workspace.
    fn inverse_kinematics<'py>(
        &self,
        py: Python<'py>,
        position: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (p, single) = points3(position, "position")?;
        let out = py.detach(|| each(&p, |x| self.robot.inverse_kinematics(x)))?;
        rows(py, &out, single)
    }

    /// Plate positions [m] for arm angles θ [rad]: (3,) or (n, 3) (the plate below).
    fn forward_kinematics<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (t, single) = points3(theta, "theta")?;
        let out = py.detach(|| each(&t, |x| self.robot.forward_kinematics(x)))?;
        rows(py, &out, single)
    }

    /// Inverse dynamics of a plate motion: position [m], velocity [m/s], acceleration
    /// [m/s²], each (3,) or (n, 3) of the same shape. Returns a dict of arrays of that
    /// shape: "theta" [rad], "omega" [rad/s], "alpha" [rad/s²], "torque" (on the upper
    /// arms) and "motor_torque" (at the motors, through the gear) [N·m].
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        position: &Bound<'py, PyAny>,
        velocity: &Bound<'py, PyAny>,
        acceleration: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (p, single) = points3(position, "position")?;
        let (v, _) = points3(velocity, "velocity")?;
        let (a, _) = points3(acceleration, "acceleration")?;
        if v.len() != p.len() || a.len() != p.len() {
            return Err(argument(format!(
                "position, velocity and acceleration must have the same number of rows, got {}, {} and {}",
                p.len(),
                v.len(),
                a.len()
            )));
        }
        let out = py.detach(|| {
            (0..p.len())
                .map(|i| {
                    self.robot
                        .inverse_dynamics(&PlateMotion {
                            position: p[i],
                            velocity: v[i],
                            acceleration: a[i],
                        })
                        .map_err(|e| format!("row {i}: {e}"))
                })
                .collect::<Result<Vec<_>, _>>()
        });
        let out = out.map_err(errors::robot)?;
        let d = PyDict::new(py);
        let column = |f: fn(&ferrocam::robot::delta::JointDynamics) -> [f64; 3]| -> Vec<[f64; 3]> {
            out.iter().map(f).collect()
        };
        d.set_item("theta", rows(py, &column(|j| j.theta), single)?)?;
        d.set_item("omega", rows(py, &column(|j| j.omega), single)?)?;
        d.set_item("alpha", rows(py, &column(|j| j.alpha), single)?)?;
        d.set_item("torque", rows(py, &column(|j| j.torque), single)?)?;
        d.set_item(
            "motor_torque",
            rows(py, &column(|j| j.motor_torque), single)?,
        )?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        "<ferrocam.DeltaRobot>".to_owned()
    }
}

/// Adds the robot class.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyDelta>()?;
    Ok(())
}
