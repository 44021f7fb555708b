//! `lingo.RewardProgram`: a reward program and the plans it asks for.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use lingo::lang::compile::ArgValue;

use lingo::runtime::RewardProgram as Compiled;

use crate::check::CheckResult;
use crate::errors;
use crate::schema::Schema;

/// A reward program (Language to Rewards): checked and compiled against a
/// reward schema. `plans()` runs it and returns what it asked for as plain
/// Python data, for a planner or a reward function of your own.
///
/// >>> r = lingo.RewardProgram('reset_reward(); set_obj_z_position_reward("apple", 0.5); execute_plan(4);',
/// ...                         "manipulator-reward")
/// >>> r.plans()[0]["duration"]
/// 4.0
#[pyclass(module = "lingo", frozen)]
pub struct RewardProgram {
    compiled: Compiled,
    source: String,
    schema: Py<Schema>,
}

#[pymethods]
impl RewardProgram {
    /// Check and compile `source` (or a raw LLM answer) against `schema`
    /// (a `Schema` or a bundled reward schema's name, e.g.
    /// `"quadruped-reward"`). Raises `CheckError` when it is rejected.
    #[new]
    fn new(py: Python<'_>, source: &str, schema: &Bound<'_, PyAny>) -> PyResult<RewardProgram> {
        let schema = Schema::resolve(schema)?;
        let s = &schema.get().schema;
        let program = CheckResult::program(py, source, s, false)?;
        let compiled = Compiled::from_program(program, s).map_err(|e| errors::runtime(py, e))?;
        Ok(RewardProgram {
            compiled,
            source: source.to_string(),
            schema,
        })
    }

    /// Run the program: a list of plans, each a dict with `duration` in
    /// seconds and `terms`, a list of `{"function": name, "args": {param:
    /// value}}` with defaults filled in and `None` for unset.
    fn plans<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let spec = self.compiled.run().map_err(|e| errors::runtime(py, e))?;
        let plans = PyList::empty(py);
        for plan in &spec.plans {
            let terms = PyList::empty(py);
            for term in plan.terms.iter() {
                let args = PyDict::new(py);
                for (name, value) in &term.args {
                    let v: Bound<'py, PyAny> = match value {
                        ArgValue::Float(f) => f.into_pyobject(py)?.into_any(),
                        ArgValue::Int(i) => i.into_pyobject(py)?.into_any(),
                        ArgValue::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
                        ArgValue::Vec(v) => PyList::new(py, v)?.into_any(),
                        ArgValue::Name(n) => n.into_pyobject(py)?.into_any(),
                        ArgValue::Unset => py.None().into_bound(py),
                    };
                    args.set_item(name, v)?;
                }
                let t = PyDict::new(py);
                t.set_item("function", &term.function)?;
                t.set_item("args", args)?;
                terms.append(t)?;
            }
            let p = PyDict::new(py);
            p.set_item("duration", plan.duration)?;
            p.set_item("terms", terms)?;
            plans.append(p)?;
        }
        Ok(plans)
    }

    /// The program text as given.
    #[getter]
    fn source(&self) -> &str {
        &self.source
    }

    /// The schema.
    #[getter]
    fn schema(&self, py: Python<'_>) -> Py<Schema> {
        self.schema.clone_ref(py)
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let me = slf.get();
        crate::schema::rebuilt_from(slf.as_any(), &me.source, &me.schema)
    }
}
