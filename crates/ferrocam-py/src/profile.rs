//! `ferrocam.profile`: rest-to-rest laws on the scaled axes x, φ ∈ [−1, 1] — Chebyshev
//! profiles of any degree and the classic laws — evaluated on arrays, and run over a
//! stroke in a time (θ = (Δθ/2)(φ + 1) from A, x = 2t/T − 1; eq. 4–5 of F. Vanbecelaere et
//! al., "On-line motion profile optimization for reciprocating mechanisms", Mechanism and
//! Machine Theory, 2022, doi:10.1016/j.mechmachtheory.2022.104833).

use ferrocam::profile::{
    Chebyshev, ClassicLaw, ClassicShape, Direction, Kinematics, MotionLaw, Movement,
};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args::{direction, floats, floats_or_scalar};
use crate::errors::{self, argument};

/// A law the bindings hold (one per Python profile object, copied by value into
/// evaluations, so the size of the Chebyshev variant costs nothing worth a box).
#[derive(Debug, Clone, Copy)]
#[allow(clippy::large_enum_variant)]
pub enum Law {
    /// A Chebyshev profile.
    Chebyshev(Chebyshev),
    /// A classic law.
    Classic(ClassicLaw),
}

impl MotionLaw for Law {
    fn evaluate(&self, x: f64) -> Kinematics {
        match self {
            Self::Chebyshev(c) => c.evaluate(x),
            Self::Classic(c) => c.evaluate(x),
        }
    }
    fn direction(&self) -> Direction {
        match self {
            Self::Chebyshev(c) => c.direction(),
            Self::Classic(c) => c.direction(),
        }
    }
    fn breakpoints(&self) -> &[f64] {
        match self {
            Self::Chebyshev(c) => c.breakpoints(),
            Self::Classic(c) => c.breakpoints(),
        }
    }
}

fn direction_name(d: Direction) -> &'static str {
    match d {
        Direction::Forward => "forward",
        Direction::Backward => "backward",
    }
}

fn kinematics_dict<'py>(
    py: Python<'py>,
    points: &[Kinematics],
    names: [&str; 4],
) -> PyResult<Bound<'py, PyDict>> {
    let column = |f: fn(&Kinematics) -> f64| points.iter().map(f).collect::<Vec<f64>>();
    let d = PyDict::new(py);
    d.set_item(names[0], column(|k| k.position).into_pyarray(py))?;
    d.set_item(names[1], column(|k| k.velocity).into_pyarray(py))?;
    d.set_item(names[2], column(|k| k.acceleration).into_pyarray(py))?;
    d.set_item(names[3], column(|k| k.jerk).into_pyarray(py))?;
    Ok(d)
}

/// A rest-to-rest motion law: a Chebyshev profile (`ferrocam.profile.chebyshev`) or a
/// classic law (`ferrocam.profile.classic`).
#[pyclass(module = "ferrocam", name = "Law", frozen)]
pub struct PyLaw {
    pub law: Law,
}

#[pymethods]
impl PyLaw {
    /// φ, φ', φ'', φ''' (derivatives by x) at scaled times `x` ∈ [−1, 1] (outside, the law
    /// rests at its ends): a dict of arrays "position", "velocity", "acceleration", "jerk".
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let x = floats_or_scalar(x, "x")?;
        let points: Vec<Kinematics> = x.values().iter().map(|&x| self.law.evaluate(x)).collect();
        kinematics_dict(
            py,
            &points,
            ["position", "velocity", "acceleration", "jerk"],
        )
    }

    /// The law over a stroke Δθ = `stroke` [rad] in `duration` T [s], at times `t` [s]
    /// from its start: a dict of arrays "theta" [rad from A], "speed" [rad/s],
    /// "acceleration" [rad/s²], "jerk" [rad/s³].
    fn movement<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
        stroke: f64,
        duration: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let t = floats_or_scalar(t, "t")?;
        let m = Movement::new(self.law, stroke, duration).map_err(errors::profile)?;
        let points: Vec<Kinematics> = t.values().iter().map(|&t| m.at(t)).collect();
        kinematics_dict(py, &points, ["theta", "speed", "acceleration", "jerk"])
    }

    /// "forward" (A → B, φ from −1 to 1) or "backward".
    #[getter]
    fn direction(&self) -> &'static str {
        direction_name(self.law.direction())
    }

    /// The Chebyshev degree n, or None for a classic law.
    #[getter]
    fn degree(&self) -> Option<usize> {
        match &self.law {
            Law::Chebyshev(c) => Some(c.degree()),
            Law::Classic(_) => None,
        }
    }

    /// All Chebyshev coefficients p_0..p_n, or None for a classic law.
    #[getter]
    fn coefficients<'py>(&self, py: Python<'py>) -> Option<Bound<'py, numpy::PyArray1<f64>>> {
        match &self.law {
            Law::Chebyshev(c) => Some(c.coefficients().to_vec().into_pyarray(py)),
            Law::Classic(_) => None,
        }
    }

    /// The free Chebyshev coefficients p_6..p_n, or None for a classic law.
    #[getter]
    fn free_coefficients<'py>(&self, py: Python<'py>) -> Option<Bound<'py, numpy::PyArray1<f64>>> {
        match &self.law {
            Law::Chebyshev(c) => Some(c.free_coefficients().to_vec().into_pyarray(py)),
            Law::Classic(_) => None,
        }
    }

    /// Where a Chebyshev profile would move backwards inside the stroke: (x, φ'(x)) of the
    /// strongest reversal, or None (always None for a classic law).
    fn reversal(&self) -> Option<(f64, f64)> {
        match &self.law {
            Law::Chebyshev(c) => c.reversal().map(|r| (r.x, r.velocity)),
            Law::Classic(_) => None,
        }
    }

    fn __repr__(&self) -> String {
        match &self.law {
            Law::Chebyshev(c) => format!(
                "<ferrocam.Law cheb{} {} {:?}>",
                c.degree(),
                direction_name(c.direction()),
                c.free_coefficients()
            ),
            Law::Classic(c) => format!(
                "<ferrocam.Law {:?} {}>",
                c.shape(),
                direction_name(c.direction())
            ),
        }
    }
}

/// The Chebyshev profile φ = Σ p_i T_i(x) with the free coefficients p_6..p_n (empty: cheb5,
/// the 3-4-5 polynomial); p_0..p_5 follow from the end conditions. Degree 5 ≤ n ≤ 31.
#[pyfunction]
#[pyo3(signature = (free_coefficients=None, direction="forward"))]
fn profile_chebyshev(
    free_coefficients: Option<&Bound<'_, PyAny>>,
    direction: &str,
) -> PyResult<PyLaw> {
    let d = self::direction_arg(direction)?;
    let free = match free_coefficients {
        Some(f) => floats(f, "free_coefficients", 0)?.values().to_vec(),
        None => Vec::new(),
    };
    let c = Chebyshev::new(d, &free).map_err(errors::profile)?;
    Ok(PyLaw {
        law: Law::Chebyshev(c),
    })
}

fn direction_arg(text: &str) -> PyResult<Direction> {
    direction(text, "direction")
}

/// A classic law: "trapezoidal" (the 1/3-profile), "cycloidal", "polynomial345" or
/// "modified_sine".
#[pyfunction]
#[pyo3(signature = (shape, direction="forward"))]
fn profile_classic(shape: &str, direction: &str) -> PyResult<PyLaw> {
    let shape = classic_shape(shape)?;
    Ok(PyLaw {
        law: Law::Classic(ClassicLaw::new(shape, direction_arg(direction)?)),
    })
}

/// A classic shape by name.
pub fn classic_shape(shape: &str) -> PyResult<ClassicShape> {
    Ok(match shape {
        "trapezoidal" => ClassicShape::Trapezoidal,
        "cycloidal" => ClassicShape::Cycloidal,
        "polynomial345" => ClassicShape::Polynomial345,
        "modified_sine" => ClassicShape::ModifiedSine,
        _ => {
            return Err(argument(format!(
                "shape must be \"trapezoidal\", \"cycloidal\", \"polynomial345\" or \"modified_sine\", got {shape:?}"
            )));
        }
    })
}

/// The characteristic values (Cv, Ca, Cj) of a classic law on unit axes: peak |s'|, |s''|,
/// |s'''| (inf where the acceleration jumps).
#[pyfunction]
fn profile_characteristic_values(shape: &str) -> PyResult<(f64, f64, f64)> {
    let c = classic_shape(shape)?.characteristic_values();
    Ok((c.velocity, c.acceleration, c.jerk))
}

/// Adds the profile class and functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyLaw>()?;
    m.add_function(wrap_pyfunction!(profile_chebyshev, m)?)?;
    m.add_function(wrap_pyfunction!(profile_classic, m)?)?;
    m.add_function(wrap_pyfunction!(profile_characteristic_values, m)?)?;
    Ok(())
}
