//! The package's exceptions: one base, and one class per way things fail.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

use lingo::runtime::RuntimeError;

create_exception!(
    lingo,
    LingoError,
    PyException,
    "Base class of every error lingo raises."
);
create_exception!(
    lingo,
    CheckError,
    LingoError,
    "The checker rejected a program. `diagnostics` lists them (the same codes as `lingo check`); `rendered` is `lingo check`'s text."
);
create_exception!(
    lingo,
    ActError,
    LingoError,
    "A controller call failed: a NaN or infinite output, inputs missing or of the wrong width, or a runtime fault. `kind` says which."
);
create_exception!(
    lingo,
    SchemaError,
    LingoError,
    "A schema could not be found or read."
);

/// A runtime error as the Python exception a user would catch.
pub fn runtime(py: Python<'_>, e: RuntimeError) -> PyErr {
    let kind = match &e {
        RuntimeError::NonFinite { .. } => "non_finite",
        RuntimeError::WrongWidth { .. } => "width",
        RuntimeError::UnknownInput(_) => "unknown_input",
        RuntimeError::WrongKind { .. } => "kind",
        RuntimeError::Check(_) | RuntimeError::Extract(_) => "check",
        _ => "runtime",
    };
    act(py, kind, e.to_string())
}

/// An `ActError` of `kind` with `message`.
pub fn act(py: Python<'_>, kind: &str, message: String) -> PyErr {
    let err = ActError::new_err(message);
    let _ = err.value(py).setattr("kind", kind);
    err
}

/// The `ActError` for inputs the program reads but the call left out.
pub fn missing_inputs(py: Python<'_>, missing: &[&str]) -> PyErr {
    act(
        py,
        "missing_input",
        format!(
            "missing input(s): {} (the program reads them)",
            missing.join(", ")
        ),
    )
}
