//! `lingo._lingo`, the extension module behind the `lingo` Python package
//! (`python/lingo`): checking, fixing, schemas, compiled controllers and
//! reward programs, and the Panda tasks on rapier for the Gymnasium envs.
//!
//! Calls that do real work (a batch of controller calls, a vector env's
//! step) release the GIL and run on Rust threads, as EnvPool does; a single
//! call stays on the calling thread, where releasing would cost more than
//! the call.

use pyo3::prelude::*;

mod check;
mod controller;
mod envs;
mod errors;
mod reward;
mod schema;
mod values;

#[pymodule]
fn _lingo(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("LingoError", py.get_type::<errors::LingoError>())?;
    m.add("CheckError", py.get_type::<errors::CheckError>())?;
    m.add("ActError", py.get_type::<errors::ActError>())?;
    m.add("SchemaError", py.get_type::<errors::SchemaError>())?;
    m.add_class::<schema::Schema>()?;
    m.add_class::<check::Diagnostic>()?;
    m.add_class::<check::CheckResult>()?;
    m.add_class::<check::FixResult>()?;
    m.add_function(wrap_pyfunction!(check::check, m)?)?;
    m.add_function(wrap_pyfunction!(check::fix, m)?)?;
    m.add_class::<controller::Controller>()?;
    m.add_class::<controller::PandaPolicy>()?;
    m.add_class::<reward::RewardProgram>()?;
    m.add_class::<envs::PandaEnv>()?;
    m.add_class::<envs::PandaVecEnv>()?;
    Ok(())
}
