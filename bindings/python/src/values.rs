//! Between Python values and lingo's: JSON-shaped data into plain Python
//! objects, and numbers, sequences or numpy arrays into `f64`s.

use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyList};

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

/// Write the numbers of `value` (a number, a bool, a sequence or a numpy
/// array of any float or int dtype) into `out`, which must be exactly
/// as long; the error is how many values there were. Tried in order of
/// cost: a float, a contiguous float64 or float32 array, then anything
/// `numpy.asarray` would take.
pub fn fill(value: &Bound<'_, PyAny>, out: &mut [f64]) -> Result<(), usize> {
    if let Ok(f) = value.cast::<PyFloat>() {
        return match out {
            [one] => {
                *one = f.value();
                Ok(())
            }
            _ => Err(1),
        };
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
    if let Ok(x) = value.extract::<f64>() {
        return match out {
            [one] => {
                *one = x;
                Ok(())
            }
            _ => Err(1),
        };
    }
    match value.extract::<Vec<f64>>() {
        Ok(v) => copy_iter(v.into_iter(), out),
        Err(_) => {
            // A strided or int array, a tuple of numpy scalars…: numpy
            // converts.
            let a = as_f64_array(value).map_err(|_| 0usize)?;
            let a = a.readonly();
            copy_iter(a.as_array().iter().copied(), out)
        }
    }
}

/// `value` as a new contiguous 1-D float64 array (`numpy.asarray` and a
/// reshape); strings and objects numpy cannot convert are an error.
fn as_f64_array<'py>(value: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let np = value.py().import("numpy")?;
    let a = np
        .call_method1("ascontiguousarray", (value, "float64"))?
        .call_method1("reshape", (-1,))?;
    Ok(a.cast_into::<PyArray1<f64>>()?)
}

fn copy_iter(values: impl ExactSizeIterator<Item = f64>, out: &mut [f64]) -> Result<(), usize> {
    if values.len() != out.len() {
        return Err(values.len());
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
