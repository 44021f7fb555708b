//! `lingo.Controller` and `lingo.PandaPolicy`: compiled controllers called
//! from Python, one state at a time or a batch on Rust threads.

use numpy::{PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple};
use rayon::prelude::*;

use lingo::envs::panda::binding::PandaBinding;
use lingo::envs::panda::task::Task;
use lingo::runtime::Controller as Compiled;

use crate::check::CheckResult;
use crate::errors;
use crate::schema::Schema;
use crate::values::{self, fill};

/// A controller: a lingo program checked and compiled against a controller
/// schema, called once per step with the robot's state.
///
/// Inputs are given by name, as keyword arguments or one dict, each a
/// number, a sequence or a numpy array; the result is a float64 numpy
/// array of the schema's output width. Only the inputs the program reads
/// are required. `act_batch` runs many states at once on Rust threads with
/// the GIL released. A controller pickles (as its source and schema), so it
/// travels to `multiprocessing` workers and Ray tasks.
///
/// >>> c = lingo.Controller(
/// ...     "fn controller(gripper_position, target_position) {"
/// ...     "  clip(target_position - gripper_position, -0.05, 0.05) }",
/// ...     "panda-reach")
/// >>> c(gripper_position=[0, 0, 0.1], target_position=[0.1, 0, 0.1])
/// array([0.05, 0.  , 0.  ])
#[pyclass(module = "lingo")]
pub struct Controller {
    compiled: Compiled,
    source: String,
    schema: Py<Schema>,
    names: Vec<String>,
    /// The names as interned Python strings: a dict lookup with one
    /// hashes nothing.
    keys: Vec<Py<PyString>>,
    offsets: Vec<usize>,
    widths: Vec<usize>,
    /// Whether the program reads each input (unread ones may be omitted).
    read: Vec<bool>,
    scratch: Vec<f64>,
    out: Vec<f64>,
}

impl Controller {
    pub(crate) fn compile(
        py: Python<'_>,
        source: &str,
        schema: Py<Schema>,
    ) -> PyResult<Controller> {
        let s = &schema.get().schema;
        let program = CheckResult::program(py, source, s, true)?;
        let mut read = vec![false; s.inputs.len()];
        for &i in &program.inputs {
            read[i] = true;
        }
        let compiled = Compiled::from_program(program, s).map_err(|e| errors::runtime(py, e))?;
        let inputs = compiled.inputs();
        let widths: Vec<usize> = inputs.types().iter().map(|t| t.width()).collect();
        let mut offsets = Vec::with_capacity(widths.len());
        let mut at = 0;
        for w in &widths {
            offsets.push(at);
            at += w;
        }
        Ok(Controller {
            names: inputs.names().to_vec(),
            keys: inputs
                .names()
                .iter()
                .map(|n| PyString::intern(py, n).unbind())
                .collect(),
            scratch: vec![0.0; at],
            out: vec![0.0; compiled.output_width()],
            compiled,
            source: source.to_string(),
            schema,
            offsets,
            widths,
            read,
        })
    }

    /// Look each input up in the dict(s), in schema order.
    fn gather(
        &mut self,
        py: Python<'_>,
        inputs: Option<&Bound<'_, PyDict>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<()> {
        let given = inputs.map_or(0, |d| d.len()) + kwargs.map_or(0, |d| d.len());
        let mut found = 0;
        let mut missing = Vec::new();
        for i in 0..self.names.len() {
            let name = self.names[i].as_str();
            let key = self.keys[i].bind(py);
            let mut value = None;
            for d in [kwargs, inputs].into_iter().flatten() {
                if let Some(v) = d.get_item(key)? {
                    value = Some(v);
                    break;
                }
            }
            let range = self.offsets[i]..self.offsets[i] + self.widths[i];
            match value {
                Some(v) => {
                    found += 1;
                    if let Err(m) = fill(&v, &mut self.scratch[range]) {
                        return Err(errors::act(
                            py,
                            "width",
                            format!("`{name}` {}", m.describe(self.widths[i])),
                        ));
                    }
                }
                None if self.read[i] => missing.push(name),
                None => self.scratch[range].fill(0.0),
            }
        }
        if !missing.is_empty() {
            return Err(errors::missing_inputs(py, &missing));
        }
        if found < given {
            let unknown: Vec<String> = [inputs, kwargs]
                .into_iter()
                .flatten()
                .flat_map(|d| d.keys())
                .filter_map(|k| k.extract::<String>().ok())
                .filter(|k| !self.names.iter().any(|n| n == k))
                .collect();
            return Err(errors::act(
                py,
                "unknown_input",
                format!(
                    "not input(s) of {}: {}; its inputs are {}",
                    self.schema.get().schema.name,
                    unknown.join(", "),
                    self.names.join(", ")
                ),
            ));
        }
        Ok(())
    }
}

#[pymethods]
impl Controller {
    /// Check and compile `source` (program text, or a raw LLM answer with
    /// the program in a fenced block) against `schema` (a `Schema` or a
    /// bundled schema's name). Raises `CheckError` with the diagnostics
    /// when the checker rejects it.
    #[new]
    fn new(py: Python<'_>, source: &str, schema: &Bound<'_, PyAny>) -> PyResult<Controller> {
        Controller::compile(py, source, Schema::resolve(schema)?)
    }

    /// One step: the inputs by name (keyword arguments, or a dict, or
    /// both), the output as a float64 array.
    #[pyo3(signature = (inputs = None, **kwargs))]
    fn __call__<'py>(
        &mut self,
        py: Python<'py>,
        inputs: Option<&Bound<'py, PyDict>>,
        kwargs: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.gather(py, inputs, kwargs)?;
        self.run(py)
    }

    /// One step on inputs already in the schema's flat layout (`inputs`
    /// gives the order): a float64 array of `input_width` values.
    fn act_flat<'py>(
        &mut self,
        py: Python<'py>,
        inputs: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if let Err(m) = fill(inputs, &mut self.scratch) {
            return Err(errors::act(
                py,
                "width",
                format!("the flat inputs {}", m.describe(self.scratch.len())),
            ));
        }
        self.run(py)
    }

    /// Many steps at once: each input an array whose first axis is the N
    /// states (shape `(N,)` for a scalar, `(N, width)` for a vector), or
    /// one `(N, input_width)` array in the flat layout. Returns `(N,
    /// output_width)`. Runs on Rust threads with the GIL released; equal to
    /// N single calls.
    #[pyo3(signature = (inputs = None, **kwargs))]
    fn act_batch<'py>(
        &mut self,
        py: Python<'py>,
        inputs: Option<&Bound<'py, PyAny>>,
        kwargs: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let width = self.scratch.len();
        let out_width = self.compiled.output_width();
        // The states are read where they are: one (N, width) array, or a
        // column per input. Either way nothing is copied before the work.
        let (n, columns) = match inputs {
            Some(a) if !a.is_instance_of::<PyDict>() => {
                let a = values::f64_array(a)?;
                if a.ndim() != 2 || a.shape()[1] != width {
                    return Err(errors::act(
                        py,
                        "width",
                        format!(
                            "the flat inputs are (N, {width}) float64; got shape {:?}",
                            a.shape()
                        ),
                    ));
                }
                (a.shape()[0], vec![Some((a, 0, width))])
            }
            dict => self.columns(
                py,
                dict.map(|d| d.cast::<PyDict>()).transpose()?.cloned(),
                kwargs,
            )?,
        };
        // SAFETY: the arrays are contiguous (`f64_array`), the GIL-holding
        // caller is blocked in this call, and this crate writes none of
        // them, so the slices stay valid and unchanged while threads read.
        let columns: Vec<Option<(&[f64], usize, usize)>> = columns
            .iter()
            .map(|c| {
                c.as_ref()
                    .map(|(a, at, w)| (unsafe { a.as_slice() }.unwrap_or(&[]), *at, *w))
            })
            .collect();
        let result_array = PyArray1::<f64>::zeros(py, n * out_width, false);
        let mut guard = result_array.readwrite();
        let out = guard.as_slice_mut().expect("a new array is contiguous");
        let template = &self.compiled;
        let result: Result<(), (usize, lingo::runtime::RuntimeError)> = py.detach(|| {
            // Chunks large enough that cloning the frame is noise, small
            // enough that both cores share the work.
            let chunk = (n / (4 * rayon::current_num_threads())).clamp(256, 65536);
            out.par_chunks_mut(chunk * out_width.max(1))
                .enumerate()
                .try_for_each(|(k, outs)| {
                    let mut c = template.clone();
                    let mut row = vec![0.0; width];
                    let rows = outs.len() / out_width.max(1);
                    for r in 0..rows {
                        let state = k * chunk + r;
                        for (data, at, w) in columns.iter().flatten() {
                            row[*at..at + w].copy_from_slice(&data[state * w..(state + 1) * w]);
                        }
                        c.act_flat(&row, &mut outs[r * out_width..(r + 1) * out_width])
                            .map_err(|e| (state, e))?;
                    }
                    Ok(())
                })
        });
        drop(guard);
        if let Err((row, e)) = result {
            let err = errors::runtime(py, e);
            let msg = format!("state {row}: {}", err.value(py));
            let kind: String = err.value(py).getattr("kind")?.extract()?;
            return Err(errors::act(py, &kind, msg));
        }
        result_array.reshape([n, out_width])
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

    /// Every input name of the schema, in the flat layout's order.
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.names.clone()
    }

    /// The inputs the program reads (the ones a call must give).
    #[getter]
    fn required_inputs(&self) -> Vec<String> {
        self.names
            .iter()
            .zip(&self.read)
            .filter(|(_, r)| **r)
            .map(|(n, _)| n.clone())
            .collect()
    }

    /// How many values the flat layout holds.
    #[getter]
    fn input_width(&self) -> usize {
        self.scratch.len()
    }

    /// How many values a call returns.
    #[getter]
    fn output_width(&self) -> usize {
        self.compiled.output_width()
    }

    /// The static bound on operations one call may charge.
    #[getter]
    fn op_bound(&self) -> u64 {
        self.compiled.program().op_bound
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let me = slf.borrow();
        crate::schema::rebuilt_from(slf.as_any(), &me.source, &me.schema)
    }

    fn __repr__(&self) -> String {
        format!(
            "<Controller for {} ({} inputs, {} outputs, at most {} operations a call)>",
            self.schema.get().schema.name,
            self.names.len(),
            self.compiled.output_width(),
            self.compiled.program().op_bound
        )
    }
}

impl Controller {
    /// Run on the gathered inputs into a new array.
    fn run<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.compiled
            .act_flat(&self.scratch, &mut self.out)
            .map_err(|e| errors::runtime(py, e))?;
        Ok(PyArray1::from_slice(py, &self.out))
    }

    /// A batch given by name: per input, its array of N states (as a
    /// contiguous float64 array), where it goes in a state and its width.
    #[allow(clippy::type_complexity)]
    fn columns<'py>(
        &self,
        py: Python<'py>,
        inputs: Option<Bound<'py, PyDict>>,
        kwargs: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<(
        usize,
        Vec<Option<(Bound<'py, PyArrayDyn<f64>>, usize, usize)>>,
    )> {
        let mut columns = Vec::with_capacity(self.names.len());
        let mut n = None;
        let mut missing = Vec::new();
        for (i, name) in self.names.iter().enumerate() {
            let key = self.keys[i].bind(py);
            let mut value = None;
            for d in [kwargs, inputs.as_ref()].into_iter().flatten() {
                if let Some(v) = d.get_item(key)? {
                    value = Some(v);
                    break;
                }
            }
            let Some(v) = value else {
                if self.read[i] {
                    missing.push(name.as_str());
                }
                continue;
            };
            let a = values::f64_array(&v)?;
            let w = self.widths[i];
            let shape_ok = match a.shape() {
                [_] => w == 1,
                [_, cols] => *cols == w,
                _ => false,
            };
            let rows = a.shape().first().copied().unwrap_or(0);
            if !shape_ok || n.is_some_and(|n| n != rows) {
                return Err(errors::act(
                    py,
                    "width",
                    format!(
                        "`{name}` has shape {:?}: not N states of {w}{}",
                        a.shape(),
                        n.map_or(String::new(), |n| format!(
                            " (N = {n} from the other inputs)"
                        ))
                    ),
                ));
            }
            n = Some(rows);
            columns.push(Some((a, self.offsets[i], w)));
        }
        if !missing.is_empty() {
            return Err(errors::missing_inputs(py, &missing));
        }
        Ok((n.unwrap_or(0), columns))
    }
}

/// A `panda-*` controller as a policy on panda_gym's observations: it reads
/// the dict observation of `PandaReach-v3` … `PandaStack-v3` (panda_gym's
/// own envs, or lingo's) and returns the env's normalised float32 action,
/// as `lingo run` drives lingo's envs.
///
/// >>> import gymnasium as gym
/// >>> env = gym.make("lingo/PandaReach-v3")  # or panda_gym's "PandaReach-v3"
/// >>> obs, _ = env.reset(seed=0)
/// >>> policy = lingo.PandaPolicy(open("examples/controllers/reach.rhai").read(), "PandaReach")
/// >>> policy(obs).dtype, policy(obs).shape
/// (dtype('float32'), (3,))
#[pyclass(module = "lingo")]
pub struct PandaPolicy {
    controller: Py<Controller>,
    task: Task,
    binding: PandaBinding,
    inputs: lingo::runtime::Inputs,
    out: Vec<f64>,
    observation: Vec<f64>,
    goal: Vec<f64>,
}

#[pymethods]
impl PandaPolicy {
    /// `controller`: a `Controller` or the program's source; `task`:
    /// `"PandaPickAndPlace"` (with or without `Panda` and `-v3`).
    #[new]
    fn new(py: Python<'_>, controller: &Bound<'_, PyAny>, task: &str) -> PyResult<PandaPolicy> {
        let task = Task::parse(task).ok_or_else(|| {
            pyo3::exceptions::PyValueError::new_err(format!(
                "unknown Panda task `{task}`; one of PandaReach, PandaPush, PandaSlide, PandaPickAndPlace, PandaStack"
            ))
        })?;
        let controller = match controller.cast::<Controller>() {
            Ok(c) => c.clone().unbind(),
            Err(_) => {
                let source: String = controller.extract()?;
                let name = pyo3::types::PyString::new(py, task.schema_name());
                let schema = Schema::resolve(name.as_any())?;
                Py::new(py, Controller::compile(py, &source, schema)?)?
            }
        };
        let c = controller.borrow(py);
        if c.schema.get().schema.name != task.schema_name() {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "{} takes a controller for {}, not {}",
                task.env_name(),
                task.schema_name(),
                c.schema.get().schema.name
            )));
        }
        let inputs = c.compiled.inputs();
        let binding = PandaBinding::new(task, &inputs).map_err(|e| errors::runtime(py, e))?;
        let out = vec![0.0; c.compiled.output_width()];
        drop(c);
        // panda_gym's layout: grasp point position and velocity, the
        // finger width when the gripper is free, 12 values per object.
        let observation = vec![0.0; 6 + usize::from(task.gripper_free()) + 12 * task.num_objects()];
        Ok(PandaPolicy {
            controller,
            task,
            binding,
            inputs,
            out,
            observation,
            goal: vec![0.0; task.goal_dim()],
        })
    }

    /// The action for one observation (a dict with `observation` and
    /// `desired_goal`).
    fn __call__<'py>(
        &mut self,
        py: Python<'py>,
        obs: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        for (key, buf) in [
            ("observation", &mut self.observation),
            ("desired_goal", &mut self.goal),
        ] {
            if let Err(m) = fill(&obs.get_item(key)?, buf) {
                let expected = buf.len();
                return Err(errors::act(
                    py,
                    "width",
                    format!(
                        "{}'s `{key}` {}",
                        self.task.env_name(),
                        m.describe(expected)
                    ),
                ));
            }
        }
        self.binding
            .fill(&self.observation, &self.goal, &mut self.inputs)
            .map_err(|e| errors::runtime(py, e))?;
        let mut c = self.controller.borrow_mut(py);
        c.compiled
            .act(&self.inputs, &mut self.out)
            .map_err(|e| errors::runtime(py, e))?;
        let action: Vec<f32> = self
            .binding
            .action(&self.out)
            .iter()
            .map(|&a| a as f32)
            .collect();
        Ok(PyArray1::from_vec(py, action))
    }

    /// The controller.
    #[getter]
    fn controller(&self, py: Python<'_>) -> Py<Controller> {
        self.controller.clone_ref(py)
    }

    /// The task's env name, e.g. `"PandaPickAndPlace"`.
    #[getter]
    fn task(&self) -> &'static str {
        self.task.env_name()
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let me = slf.borrow();
        let args = PyTuple::new(
            py,
            [
                me.controller.clone_ref(py).into_bound(py).into_any(),
                me.task.env_name().into_pyobject(py)?.into_any(),
            ],
        )?;
        Ok((py.get_type::<PandaPolicy>().into_any(), args))
    }
}
