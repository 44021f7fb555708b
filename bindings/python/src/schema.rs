//! `lingo.Schema`: the interface a program is checked against.

use pyo3::prelude::*;
use pyo3::types::PyTuple;

use lingo::lang::grammar;
use lingo::lang::schema::ProgramKind;

use crate::errors::SchemaError;

/// A schema: a robot's inputs and output (controllers) or its reward
/// functions (reward programs). Bundled ones by name, others from TOML.
///
/// >>> s = lingo.Schema.bundled("panda-reach")
/// >>> s.kind, [name for name, _, _ in s.inputs]
/// ('controller', ['gripper_position', 'gripper_speed', 'target_position'])
#[pyclass(module = "lingo", frozen)]
pub struct Schema {
    pub(crate) schema: lingo::lang::schema::Schema,
    /// The bundled name it came from, or `None` when read from TOML: a
    /// bundled schema pickles by name (it may carry host functions TOML
    /// cannot).
    bundled: Option<String>,
}

impl Schema {
    /// A `Schema`, or a bundled schema's name, as a `Schema`.
    pub(crate) fn resolve(obj: &Bound<'_, PyAny>) -> PyResult<Py<Schema>> {
        if let Ok(s) = obj.cast::<Schema>() {
            return Ok(s.clone().unbind());
        }
        match obj.extract::<String>() {
            Ok(name) => Py::new(obj.py(), Schema::bundled(&name)?),
            Err(_) => Err(pyo3::exceptions::PyTypeError::new_err(
                "schema must be a lingo.Schema or the name of a bundled schema",
            )),
        }
    }
}

#[pymethods]
impl Schema {
    /// A schema bundled with lingo, e.g. `"panda-pick-and-place"`,
    /// `"manipulator-reward"` (`Schema.names()` lists them).
    #[staticmethod]
    fn bundled(name: &str) -> PyResult<Schema> {
        match lingo::envs::schema(name) {
            Some(schema) => Ok(Schema {
                schema,
                bundled: Some(name.to_string()),
            }),
            None => Err(SchemaError::new_err(format!(
                "no bundled schema is named `{name}`; known: {}",
                lingo::envs::schema_names().collect::<Vec<_>>().join(", ")
            ))),
        }
    }

    /// A schema from the text of a schema TOML file (`Schema.bundled(name)
    /// .to_toml()` gives one to start from).
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Schema> {
        lingo::lang::schema::Schema::from_toml(text)
            .map(|schema| Schema {
                schema,
                bundled: None,
            })
            .map_err(|e| SchemaError::new_err(e.to_string()))
    }

    /// The names of the bundled schemas.
    #[staticmethod]
    fn names() -> Vec<&'static str> {
        lingo::envs::schema_names().collect()
    }

    /// The name, e.g. `"panda-reach"`.
    #[getter]
    fn name(&self) -> &str {
        &self.schema.name
    }

    /// `"controller"` or `"reward"`.
    #[getter]
    fn kind(&self) -> &'static str {
        match self.schema.kind {
            ProgramKind::Controller { .. } => "controller",
            ProgramKind::Reward => "reward",
        }
    }

    /// What the schema is for, in one paragraph.
    #[getter]
    fn description(&self) -> &str {
        &self.schema.description
    }

    /// The inputs, as `(name, type, doc)` in the flat layout's order.
    #[getter]
    fn inputs(&self) -> Vec<(String, String, String)> {
        self.schema
            .inputs
            .iter()
            .map(|i| (i.name.clone(), i.ty.to_string(), i.doc.clone()))
            .collect()
    }

    /// The schema as TOML (what `lingo schema NAME --format toml` prints).
    fn to_toml(&self) -> String {
        self.schema.to_toml()
    }

    /// The schema as the Markdown the prompts show a model.
    fn to_markdown(&self) -> String {
        self.schema.to_markdown()
    }

    /// The grammar of programs for this schema, for constrained decoding:
    /// `"lark"` (llguidance's dialect) or `"gbnf"` (llama.cpp).
    #[pyo3(signature = (format = "lark"))]
    fn grammar(&self, format: &str) -> PyResult<String> {
        let g = grammar::build(&self.schema);
        match format {
            "lark" => Ok(grammar::to_lark(&g)),
            "gbnf" => Ok(grammar::to_gbnf(&g)),
            other => Err(pyo3::exceptions::PyValueError::new_err(format!(
                "unknown grammar format `{other}`; use \"lark\" or \"gbnf\""
            ))),
        }
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let me = slf.get();
        let cls = py.get_type::<Schema>();
        Ok(match &me.bundled {
            Some(name) => (cls.getattr("bundled")?, PyTuple::new(py, [name.as_str()])?),
            None => (
                cls.getattr("from_toml")?,
                PyTuple::new(py, [me.schema.to_toml()])?,
            ),
        })
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Schema>()
            .is_ok_and(|o| o.get().schema.to_toml() == self.schema.to_toml())
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.schema.to_toml().hash(&mut h);
        h.finish()
    }

    fn __repr__(&self) -> String {
        format!("<Schema {} ({})>", self.schema.name, self.kind())
    }
}

/// What `__reduce__` returns for an object rebuilt from program text and a
/// schema (a controller, a reward program): its class and the two
/// arguments, so it pickles as its source and its schema.
pub(crate) fn rebuilt_from<'py>(
    obj: &Bound<'py, PyAny>,
    source: &str,
    schema: &Py<Schema>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
    let py = obj.py();
    let args = PyTuple::new(
        py,
        [
            source.into_pyobject(py)?.into_any(),
            schema.clone_ref(py).into_bound(py).into_any(),
        ],
    )?;
    Ok((obj.get_type().into_any(), args))
}
