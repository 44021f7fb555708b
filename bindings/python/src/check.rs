//! `lingo.check` and `lingo.fix`: what `lingo check` and `lingo fix` do,
//! with the diagnostics as objects.

use pyo3::prelude::*;

use lingo::lang::diagnostic;
use lingo::lang::fix as fixes;

use crate::schema::Schema;
use crate::values::json_to_py;

/// One diagnostic: an error or a warning at a place in the program, with
/// its code (as `lingo explain CODE` takes), a message, help and the
/// machine-applicable fixes `lingo.fix` would apply.
#[pyclass(module = "lingo", frozen)]
pub struct Diagnostic {
    /// The code, e.g. `"E0112"`.
    #[pyo3(get)]
    code: String,
    /// The code's title, e.g. what kind of mistake it is.
    #[pyo3(get)]
    title: String,
    /// `"error"` or `"warning"`.
    #[pyo3(get)]
    severity: String,
    /// What is wrong.
    #[pyo3(get)]
    message: String,
    /// 1-based line of the start.
    #[pyo3(get)]
    line: usize,
    /// 1-based column of the start.
    #[pyo3(get)]
    column: usize,
    /// 1-based line of the end.
    #[pyo3(get)]
    end_line: usize,
    /// 1-based column of the end.
    #[pyo3(get)]
    end_column: usize,
    /// The text the span covers.
    #[pyo3(get)]
    snippet: String,
    /// What the primary label says at the span.
    #[pyo3(get)]
    label: String,
    /// Notes.
    #[pyo3(get)]
    notes: Vec<String>,
    /// How to fix it, in words.
    #[pyo3(get)]
    help: Vec<String>,
    fixes_json: serde_json::Value,
}

#[pymethods]
impl Diagnostic {
    /// The fixes: a list of dicts with `message`, `applicability`
    /// (`"machine-applicable"` or `"maybe-incorrect"`) and `edits`.
    #[getter]
    fn fixes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.fixes_json)
    }

    /// Whether this is an error (else a warning).
    #[getter]
    fn is_error(&self) -> bool {
        self.severity == "error"
    }

    fn __repr__(&self) -> String {
        format!(
            "<Diagnostic {}[{}] at {}:{}: {}>",
            self.severity, self.code, self.line, self.column, self.message
        )
    }
}

impl Diagnostic {
    fn from_json(v: &serde_json::Value) -> Diagnostic {
        let s = |k: &str| v[k].as_str().unwrap_or_default().to_string();
        let n = |k: &str| v[k].as_u64().unwrap_or(0) as usize;
        let list = |k: &str| {
            v[k].as_array()
                .map(|a| {
                    a.iter()
                        .filter_map(|x| x.as_str().map(String::from))
                        .collect()
                })
                .unwrap_or_default()
        };
        Diagnostic {
            code: s("code"),
            title: s("title"),
            severity: s("severity"),
            message: s("message"),
            line: n("line"),
            column: n("column"),
            end_line: n("end_line"),
            end_column: n("end_column"),
            snippet: s("snippet"),
            label: s("label"),
            notes: list("notes"),
            help: list("help"),
            fixes_json: v["fixes"].clone(),
        }
    }
}

/// The result of checking a program (or a raw LLM answer).
#[pyclass(module = "lingo", frozen)]
pub struct CheckResult {
    /// Whether the program is valid (it may still have warnings).
    #[pyo3(get)]
    ok: bool,
    /// The program text checked (extracted from the answer's Markdown
    /// when there was any; empty when no program could be found).
    #[pyo3(get)]
    program: String,
    /// The static bound on operations per call, when valid.
    #[pyo3(get)]
    op_bound: Option<u64>,
    diagnostics: Vec<Py<Diagnostic>>,
    json: String,
    rendered: String,
}

#[pymethods]
impl CheckResult {
    /// The diagnostics, errors and warnings, in source order.
    #[getter]
    fn diagnostics(&self, py: Python<'_>) -> Vec<Py<Diagnostic>> {
        self.diagnostics.iter().map(|d| d.clone_ref(py)).collect()
    }

    /// The error codes, in order (what tests usually compare).
    #[getter]
    fn error_codes(&self) -> Vec<String> {
        self.diagnostics
            .iter()
            .map(|d| d.get())
            .filter(|d| d.severity == "error")
            .map(|d| d.code.clone())
            .collect()
    }

    /// The diagnostics rendered as `lingo check` prints them (rustc-like,
    /// no colour); empty for a clean program.
    fn render(&self) -> String {
        self.rendered.clone()
    }

    /// The result as the JSON `lingo check --format json` prints.
    fn to_json(&self) -> String {
        self.json.clone()
    }

    fn __bool__(&self) -> bool {
        self.ok
    }

    fn __repr__(&self) -> String {
        let errors = self
            .diagnostics
            .iter()
            .filter(|d| d.get().severity == "error")
            .count();
        format!(
            "<CheckResult ok={} errors={} warnings={}>",
            if self.ok { "True" } else { "False" },
            errors,
            self.diagnostics.len() - errors
        )
    }
}

impl CheckResult {
    pub(crate) fn new(
        py: Python<'_>,
        answer: &str,
        schema: &lingo::lang::schema::Schema,
    ) -> PyResult<(Self, lingo::runtime::AnswerCheck)> {
        let check = lingo::runtime::check_answer(answer, schema);
        let d = &check.result.diagnostics;
        let items = diagnostic::to_json(answer, d);
        let value = serde_json::json!({
            "schema": schema.name,
            "ok": check.result.is_ok(),
            "extracted": { "offset": check.offset, "note": check.note },
            "op_bound": check.result.program.as_ref().map(|p| p.op_bound),
            "diagnostics": items,
        });
        let mut rendered = Vec::new();
        let _ = diagnostic::render_human(&mut rendered, "program", answer, d, false);
        let diagnostics = items
            .as_array()
            .into_iter()
            .flatten()
            .map(|v| Py::new(py, Diagnostic::from_json(v)))
            .collect::<PyResult<_>>()?;
        Ok((
            CheckResult {
                ok: check.result.is_ok(),
                program: check.program.clone(),
                op_bound: check.result.program.as_ref().map(|p| p.op_bound),
                diagnostics,
                json: value.to_string(),
                rendered: String::from_utf8_lossy(&rendered).into_owned(),
            },
            check,
        ))
    }

    /// The checked program of `source` for a schema of the kind wanted (a
    /// controller's or a reward program's): `ActError` of kind `kind` for
    /// the other kind, `CheckError` when the checker rejects it.
    pub(crate) fn program(
        py: Python<'_>,
        source: &str,
        schema: &lingo::lang::schema::Schema,
        controller: bool,
    ) -> PyResult<lingo::lang::ir::Program> {
        if schema.is_controller() != controller {
            let kind = |c: bool| if c { "controller" } else { "reward" };
            return Err(crate::errors::runtime(
                py,
                lingo::runtime::RuntimeError::WrongKind {
                    schema: schema.name.clone(),
                    actual: kind(!controller),
                    wanted: kind(controller),
                },
            ));
        }
        let (result, check) = CheckResult::new(py, source, schema)?;
        check.result.program.ok_or_else(|| result.into_error(py))
    }

    /// The `CheckError` for a result that is not ok.
    pub(crate) fn into_error(self, py: Python<'_>) -> PyErr {
        let first = self
            .diagnostics
            .iter()
            .map(|d| d.get())
            .find(|d| d.severity == "error")
            .map(|d| {
                format!(
                    "error[{}]: {} (line {}, column {})",
                    d.code, d.message, d.line, d.column
                )
            })
            .unwrap_or_else(|| "the program was rejected".into());
        let err = crate::errors::CheckError::new_err(format!("{first}\n\n{}", self.rendered));
        let value = err.value(py);
        let _ = value.setattr("diagnostics", self.diagnostics(py));
        let _ = value.setattr("error_codes", self.error_codes());
        let _ = value.setattr("rendered", self.rendered.clone());
        err
    }
}

/// Check a program against a schema, as `lingo check` does. `source` may
/// be a raw LLM answer: the program is taken from its fenced block.
///
/// >>> r = lingo.check("fn controller(gripper_position) { None }", "panda-reach")
/// >>> r.ok, r.error_codes
/// (False, ['E0112'])
#[pyfunction]
#[pyo3(signature = (source, schema))]
pub fn check(py: Python<'_>, source: &str, schema: &Bound<'_, PyAny>) -> PyResult<CheckResult> {
    let schema = Schema::resolve(schema)?;
    Ok(CheckResult::new(py, source, &schema.get().schema)?.0)
}

/// What `lingo.fix` did: the program with every machine-applicable fix
/// applied, how many were, and the check of the result.
#[pyclass(module = "lingo", frozen, get_all)]
pub struct FixResult {
    /// The fixed program.
    text: String,
    /// How many fixes were applied.
    applied: usize,
    /// The check of the fixed program (what still needs a person).
    check: Py<CheckResult>,
}

#[pymethods]
impl FixResult {
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "<FixResult applied={} ok={}>",
            self.applied,
            if self.check.borrow(py).ok {
                "True"
            } else {
                "False"
            }
        )
    }
}

/// Apply every machine-applicable fix, as `lingo fix` does, and check
/// the result.
///
/// >>> lingo.fix("fn controller(gripper_position) { None }", "panda-reach").text
/// 'fn controller(gripper_position) { () }'
#[pyfunction]
#[pyo3(signature = (source, schema))]
pub fn fix(py: Python<'_>, source: &str, schema: &Bound<'_, PyAny>) -> PyResult<FixResult> {
    let schema = Schema::resolve(schema)?;
    let schema = &schema.get().schema;
    let (_, c) = CheckResult::new(py, source, schema)?;
    let program = if c.program.is_empty() {
        source
    } else {
        c.program.as_str()
    };
    let (text, applied) = fixes::fix_all(program, schema, 16);
    let (after, _) = CheckResult::new(py, &text, schema)?;
    Ok(FixResult {
        text,
        applied,
        check: Py::new(py, after)?,
    })
}
