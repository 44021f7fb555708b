//! Between Python values and lingo's: JSON-shaped data into plain Python
//! objects, and numbers, sequences or numpy arrays into `f64`s.

use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyFloat, PyList, PyString};

/// A JSON value as the Python object `json.loads` would give.
pub fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value as J;
    Ok(match v {
        J::Null => py.None().into_bound(py),
        J::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        J::Number(n) => match n.as_i64() {
            Some(i) => i.into_pyobject(py)?.into_any(),
            None => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        J::String(s) => s.into_pyobject(py)?.into_any(),
        J::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(json_to_py(py, item)?)?;
            }
            list.into_any()
        }
        J::Object(map) => {
            let dict = PyDict::new(py);
            for (k, item) in map {
                dict.set_item(k, json_to_py(py, item)?)?;
            }
            dict.into_any()
        }
    })
}

/// Why a value could not fill an input.
#[derive(Debug)]
pub enum Mismatch {
    /// It held this many numbers.
    Count(usize),
    /// It is not numbers at all (its Python type).
    NotNumbers(String),
    /// An array of more than one dimension where one was expected.
    Shape(Vec<usize>),
}

impl Mismatch {
    /// The problem, for a message that names the input first.
    pub fn describe(&self, expected: usize) -> String {
        match self {
            Mismatch::Count(got) => format!("takes {expected} value(s), got {got}"),
            Mismatch::NotNumbers(ty) => format!("takes {expected} number(s), not a {ty}"),
            Mismatch::Shape(shape) => {
                format!(
                    "takes {expected} value(s) in one dimension, not an array of shape {shape:?}"
                )
            }
        }
    }
}

/// Write the numbers of `value` (a number, a bool, a sequence or a 0- or
/// 1-D numpy array of any float or int dtype) into `out`, which must be
/// exactly as long. Tried in order of cost: a float, a contiguous float64
/// or float32 array, then anything else numpy converts to numbers. `None`
/// and text are refused (numpy would make NaN of one and parse the other).
pub fn fill(value: &Bound<'_, PyAny>, out: &mut [f64]) -> Result<(), Mismatch> {
    fill_shaped(value, out, false)
}

/// [`fill`] from an array of any shape, read in C order (a batch of
/// actions).
pub fn fill_any_shape(value: &Bound<'_, PyAny>, out: &mut [f64]) -> Result<(), Mismatch> {
    fill_shaped(value, out, true)
}

fn fill_shaped(value: &Bound<'_, PyAny>, out: &mut [f64], any_shape: bool) -> Result<(), Mismatch> {
    if let Ok(f) = value.cast::<PyFloat>() {
        return one(f.value(), out);
    }
    if let Ok(a) = value.cast::<PyArray1<f64>>() {
        // SAFETY: the GIL is held for the whole copy and this crate keeps
        // no borrow of a caller's array, so nothing writes it meanwhile.
        // (numpy's borrow tracking would cost more than the controller.)
        if let Ok(s) = unsafe { a.as_slice() } {
            return copy_iter(s.iter().copied(), out);
        }
    }
    if let Ok(a) = value.cast::<PyArray1<f32>>() {
        // SAFETY: as above.
        if let Ok(s) = unsafe { a.as_slice() } {
            return copy_iter(s.iter().map(|&x| f64::from(x)), out);
        }
    }
    let not_numbers = || {
        Mismatch::NotNumbers(
            value
                .get_type()
                .name()
                .map_or_else(|_| "value".into(), |n| n.to_string()),
        )
    };
    if value.is_none() || value.is_instance_of::<PyString>() || value.is_instance_of::<PyBytes>() {
        return Err(not_numbers());
    }
    if let Ok(x) = value.extract::<f64>() {
        return one(x, out);
    }
    if let Ok(v) = value.extract::<Vec<f64>>() {
        return copy_iter(v.into_iter(), out);
    }
    // A strided, int or N-D array, a tuple of numpy scalars…: numpy
    // converts, and refuses what is not numbers.
    let np = value.py().import("numpy").map_err(|_| not_numbers())?;
    let a = np
        .call_method1("asarray", (value, "float64"))
        .map_err(|_| not_numbers())?;
    let a = a
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|_| not_numbers())?;
    if !any_shape && a.ndim() > 1 {
        return Err(Mismatch::Shape(a.shape().to_vec()));
    }
    let a = a.readonly();
    copy_iter(a.as_array().iter().copied(), out)
}

/// A single number into `out`, which must hold one.
fn one(x: f64, out: &mut [f64]) -> Result<(), Mismatch> {
    match out {
        [slot] => {
            *slot = x;
            Ok(())
        }
        _ => Err(Mismatch::Count(1)),
    }
}

fn copy_iter(values: impl ExactSizeIterator<Item = f64>, out: &mut [f64]) -> Result<(), Mismatch> {
    if values.len() != out.len() {
        return Err(Mismatch::Count(values.len()));
    }
    for (o, v) in out.iter_mut().zip(values) {
        *o = v;
    }
    Ok(())
}

/// A contiguous float64 array with a leading axis of states: the array
/// itself when it already is one, else numpy's conversion.
pub fn f64_array<'py>(value: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if let Ok(a) = value.cast::<PyArrayDyn<f64>>() {
        if a.is_c_contiguous() {
            return Ok(a.clone());
        }
    }
    let np = value.py().import("numpy")?;
    Ok(np
        .call_method1("ascontiguousarray", (value, "float64"))?
        .cast_into::<PyArrayDyn<f64>>()?)
}
