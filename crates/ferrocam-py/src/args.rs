//! Arguments from Python: arrays of floats, read in place where the caller's array is
//! already a contiguous float64 one (converted once otherwise), checked for dtype, shape,
//! length and finiteness with the argument's name in every message.

use numpy::{PyReadonlyArray1, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyString};

use crate::errors::argument;

/// A 1-D float64 array borrowed from Python (a view, or the one converted copy).
pub struct Floats<'py> {
    array: PyReadonlyArray1<'py, f64>,
}

impl Floats<'_> {
    /// The values, contiguous.
    pub fn values(&self) -> &[f64] {
        // Contiguous by construction (`float_array`).
        self.array.as_slice().unwrap_or(&[])
    }

    /// Number of values.
    pub fn len(&self) -> usize {
        self.array.len()
    }

    /// Value `i`, or the only value of a broadcast scalar.
    pub fn at(&self, i: usize) -> f64 {
        let v = self.values();
        if v.len() == 1 { v[0] } else { v[i] }
    }
}

/// `value` as a contiguous float64 array of 1 to `max_ndim` dimensions (a scalar is 0-d):
/// the caller's array itself when it is one, otherwise a converted copy. Integer and
/// float arrays, lists and numbers convert; strings, booleans, complex numbers and objects
/// do not.
fn float_array<'py>(
    value: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    if let Ok(array) = value.extract::<PyReadonlyArrayDyn<'py, f64>>()
        && array.is_c_contiguous()
    {
        return Ok(array);
    }
    let py = value.py();
    let numpy = py.import("numpy")?;
    let wrong = |what: String| argument(format!("{name} must be {what}"));
    if value.is_instance_of::<PyString>() || value.is_instance_of::<PyBytes>() {
        return Err(wrong(format!(
            "a number or an array of numbers, got a string {}",
            value.repr()?
        )));
    }
    let array = if value.is_instance(&numpy.getattr("ndarray")?)? {
        value.clone()
    } else {
        numpy.call_method1("asarray", (value,)).map_err(|e| {
            wrong(format!(
                "a number or an array of numbers, got {} ({e})",
                type_name(value)
            ))
        })?
    };
    let dtype = array.getattr("dtype")?;
    let kind: String = dtype.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "i" | "u" | "f") {
        return Err(wrong(format!(
            "an array of real numbers (integer or float dtype), got dtype {}",
            dtype.str()?
        )));
    }
    let converted = numpy.call_method1("ascontiguousarray", (&array, numpy.getattr("float64")?))?;
    converted
        .extract::<PyReadonlyArrayDyn<'py, f64>>()
        .map_err(|_| wrong("an array of real numbers".to_owned()))
}

fn type_name(value: &Bound<'_, PyAny>) -> String {
    value
        .get_type()
        .name()
        .map_or_else(|_| "an object".to_owned(), |n| format!("a {n}"))
}

/// The first value that is not finite, as an error naming `name[index]`.
fn check_finite(values: &[f64], name: &str, shape: &[usize]) -> PyResult<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => {
            let index = if shape.len() == 2 {
                format!("[{}, {}]", i / shape[1], i % shape[1])
            } else {
                format!("[{i}]")
            };
            Err(argument(format!(
                "{name}{index} must be finite, got {}",
                values[i]
            )))
        }
    }
}

fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// `value` as a 1-D array of finite floats with at least `min_len` values.
pub fn floats<'py>(value: &Bound<'py, PyAny>, name: &str, min_len: usize) -> PyResult<Floats<'py>> {
    let array = float_array(value, name)?;
    if array.ndim() != 1 {
        return Err(argument(format!(
            "{name} must be a 1-D array, got shape {}",
            shape_text(array.shape())
        )));
    }
    one_dimensional(array.as_any(), name, min_len)
}

/// `value` as a number or a 1-D array of finite floats (a number is one value, broadcast
/// by [`common_length`]).
pub fn floats_or_scalar<'py>(value: &Bound<'py, PyAny>, name: &str) -> PyResult<Floats<'py>> {
    let array = float_array(value, name)?;
    match array.ndim() {
        0 => {
            let flat: Vec<f64> = array.as_array().iter().copied().collect();
            let one = numpy::PyArray1::from_vec(value.py(), flat);
            one_dimensional(one.as_any(), name, 1)
        }
        1 => one_dimensional(array.as_any(), name, 0),
        _ => Err(argument(format!(
            "{name} must be a number or a 1-D array, got shape {}",
            shape_text(array.shape())
        ))),
    }
}

/// A contiguous 1-D float64 array (from [`float_array`]) as [`Floats`], checked.
fn one_dimensional<'py>(
    array: &Bound<'py, PyAny>,
    name: &str,
    min_len: usize,
) -> PyResult<Floats<'py>> {
    let array: PyReadonlyArray1<'py, f64> = array
        .extract()
        .map_err(|_| argument(format!("{name} must be a 1-D array")))?;
    let n = array.len();
    if n < min_len {
        return Err(argument(format!(
            "{name} must have at least {min_len} value{}, got {n}",
            if min_len == 1 { "" } else { "s" }
        )));
    }
    check_finite(array.as_slice().unwrap_or(&[]), name, &[n])?;
    Ok(Floats { array })
}

/// `value` as an (n, 3) array of finite floats (one point per row; a single point of 3
/// values is (1, 3)), row-major, and n.
pub fn points3<'py>(value: &Bound<'py, PyAny>, name: &str) -> PyResult<(Vec<[f64; 3]>, bool)> {
    let array = float_array(value, name)?;
    let shape = array.shape().to_vec();
    let single = shape == [3];
    if !(single || (shape.len() == 2 && shape[1] == 3)) {
        return Err(argument(format!(
            "{name} must have shape (3,) or (n, 3), got {}",
            shape_text(&shape)
        )));
    }
    let values = array.as_slice().unwrap_or(&[]);
    check_finite(values, name, &shape)?;
    Ok((
        values.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
        single,
    ))
}

/// The common length of arrays given as (name, values): each has that length or one value
/// (broadcast); 1 if every array has one value, 0 for no arrays.
pub fn common_length(arrays: &[(&str, &Floats<'_>)]) -> PyResult<usize> {
    let mut common: Option<(&str, usize)> = None;
    for &(name, a) in arrays {
        match common {
            _ if a.len() == 1 => {}
            None => common = Some((name, a.len())),
            Some((first, n)) if a.len() != n => {
                return Err(argument(format!(
                    "{name} has {} values and {first} has {n}: the arrays must have the same length (or one value, broadcast)",
                    a.len()
                )));
            }
            Some(_) => {}
        }
    }
    Ok(common.map_or(usize::from(!arrays.is_empty()), |(_, n)| n))
}

/// Two 1-D arrays of the same length.
pub fn same_length(a: (&str, &Floats<'_>), b: (&str, &Floats<'_>)) -> PyResult<()> {
    if a.1.len() == b.1.len() {
        Ok(())
    } else {
        Err(argument(format!(
            "{} has {} values and {} has {}: they must have the same length",
            a.0,
            a.1.len(),
            b.0,
            b.1.len()
        )))
    }
}

/// A direction by name.
pub fn direction(text: &str, name: &str) -> PyResult<ferrocam::profile::Direction> {
    match text {
        "forward" => Ok(ferrocam::profile::Direction::Forward),
        "backward" => Ok(ferrocam::profile::Direction::Backward),
        _ => Err(argument(format!(
            "{name} must be \"forward\" or \"backward\", got {text:?}"
        ))),
    }
}
