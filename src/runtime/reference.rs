//! The reference interpreter: lingo programs on Rhai's own evaluator.
//!
//! A raw engine (no packages, no module resolver, no `print`) with exactly
//! lingo's builtins registered, every sandbox limit set and a wall-clock
//! deadline. It is deliberately written independently of the closure
//! compiler — values stay `Dynamic`, integers stay integers until an
//! operation mixes them with floats, exactly as Rhai does — so that the
//! differential tests compare two implementations, not one twice.

use std::any::TypeId;
use std::cell::{Cell, RefCell};
use std::rc::Rc;
use std::time::{Duration, Instant};

use rhai::{Array, Dynamic, Engine, EvalAltResult, AST};

use super::reward::{spec_from_calls, RewardSpec};
use super::{Inputs, RuntimeError};
use crate::lang::builtins::{self, UnaryFn};
use crate::lang::compile::ArgValue;
use crate::lang::schema::{
    DefaultValue, FunctionKind, HostArg, Param, ProgramKind, Schema, ValueType,
};

/// How long one reference evaluation may run.
pub const DEADLINE: Duration = Duration::from_secs(1);

/// Why the reference evaluator failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReferenceError {
    /// Rhai did not parse the program.
    #[error("parse: {0}")]
    Parse(String),
    /// Rhai raised an error while running.
    #[error("runtime: {0}")]
    Eval(String),
    /// The result was not a number or vector of numbers.
    #[error("output: {0}")]
    Output(String),
    /// The reward calls did not form a valid specification.
    #[error(transparent)]
    Spec(#[from] RuntimeError),
}

type Res = Result<Dynamic, Box<EvalAltResult>>;

fn num(d: &Dynamic) -> Option<f64> {
    d.as_float()
        .ok()
        .or_else(|| d.as_int().ok().map(|i| i as f64))
}

fn floats(a: &Array) -> Result<Vec<f64>, Box<EvalAltResult>> {
    a.iter()
        .map(|x| num(x).ok_or_else(|| format!("non-numeric vector component {x}").into()))
        .collect()
}

fn arr(v: impl IntoIterator<Item = f64>) -> Dynamic {
    Dynamic::from_array(v.into_iter().map(Dynamic::from_float).collect())
}

fn vector(d: &Dynamic) -> Option<Vec<f64>> {
    d.read_lock::<Array>().and_then(|a| floats(&a).ok())
}

fn scalar(d: &Dynamic, what: &str) -> Result<f64, Box<EvalAltResult>> {
    num(d).ok_or_else(|| format!("{what}: expected a number, got {}", d.type_name()).into())
}

/// An element-wise or scalar application of a one-argument builtin.
fn unary(u: UnaryFn, x: Dynamic) -> Res {
    if let Some(v) = vector(&x) {
        return Ok(arr(v.into_iter().map(|c| u.apply(c))));
    }
    if u == UnaryFn::Abs {
        if let Ok(i) = x.as_int() {
            return i
                .checked_abs()
                .map(Dynamic::from_int)
                .ok_or_else(|| "integer overflow in abs".into());
        }
    }
    Ok(Dynamic::from_float(u.apply(scalar(&x, "math")?)))
}

/// A value that is a scalar or a vector, per component.
fn component(d: &Dynamic, k: usize) -> Result<f64, Box<EvalAltResult>> {
    match d.read_lock::<Array>() {
        Some(a) => a
            .get(k)
            .and_then(num)
            .ok_or_else(|| "vector too short".into()),
        None => scalar(d, "bound"),
    }
}

fn min_max(a: Dynamic, b: Dynamic, is_min: bool) -> Res {
    let pick = if is_min {
        builtins::fmin
    } else {
        builtins::fmax
    };
    if let (Ok(x), Ok(y)) = (a.as_int(), b.as_int()) {
        return Ok(Dynamic::from_int(if is_min { x.min(y) } else { x.max(y) }));
    }
    let n = vector(&a).or_else(|| vector(&b)).map(|v| v.len());
    match n {
        None => Ok(Dynamic::from_float(pick(
            scalar(&a, "min/max")?,
            scalar(&b, "min/max")?,
        ))),
        Some(n) => {
            let mut out = Vec::with_capacity(n);
            for k in 0..n {
                out.push(pick(component(&a, k)?, component(&b, k)?));
            }
            Ok(arr(out))
        }
    }
}

/// Register lingo's builtins, vector operators and properties on `engine`.
/// Float comparisons as IEEE 754 defines them, which is what lingo means
/// by `<` and what the compiler does. Rhai's checked build compares floats
/// with a relative epsilon (`(y - x) / max(|x|, |y|) > EPSILON`), so there
/// `1.0 < inf` is false and `0.1 + 0.2 == 0.3` true; its `unchecked` build
/// uses IEEE. The fuzzer found the difference; lingo documents it. With
/// fast operators off, these registered functions take precedence over
/// Rhai's built-in ones.
fn register_ieee_comparisons(engine: &mut Engine) {
    engine.set_fast_operators(false);
    macro_rules! compare {
        ($($op:literal => $f:expr),*) => {$(
            engine.register_fn($op, |a: f64, b: f64| -> bool { $f(a, b) });
            engine.register_fn($op, |a: i64, b: f64| -> bool { $f(a as f64, b) });
            engine.register_fn($op, |a: f64, b: i64| -> bool { $f(a, b as f64) });
        )*};
    }
    // Fast operators off also drops Rhai's built-in unary operators.
    engine.register_fn("!", |b: bool| !b);
    engine.register_fn("-", |x: f64| -x);
    engine.register_fn("-", |x: i64| -> Res {
        x.checked_neg()
            .map(Dynamic::from_int)
            .ok_or_else(|| format!("Negation overflow: -{x}").into())
    });
    engine.register_fn("+", |x: f64| x);
    engine.register_fn("+", |x: i64| x);
    compare!(
        "<" => |a: f64, b: f64| a < b,
        "<=" => |a: f64, b: f64| a <= b,
        ">" => |a: f64, b: f64| a > b,
        ">=" => |a: f64, b: f64| a >= b,
        "==" => |a: f64, b: f64| a == b,
        "!=" => |a: f64, b: f64| a != b
    );
}

fn register_builtins(engine: &mut Engine) {
    register_ieee_comparisons(engine);
    engine.register_iterator::<std::ops::Range<i64>>();
    engine.register_iterator::<std::ops::RangeInclusive<i64>>();
    #[allow(deprecated)] // `on_var` is marked volatile, not deprecated
    engine.on_var(|name, _, _| {
        Ok(builtins::CONSTANTS
            .iter()
            .find(|c| c.0 == name)
            .map(|c| Dynamic::from_float(c.1)))
    });

    engine.register_fn("zeros", |n: i64| -> Res {
        if !(1..=crate::lang::types::MAX_VECTOR_DIM as i64).contains(&n) {
            return Err(format!("zeros({n}): size out of range").into());
        }
        Ok(arr(std::iter::repeat_n(0.0, n as usize)))
    });
    engine.register_fn("vec3", |x: Dynamic, y: Dynamic, z: Dynamic| -> Res {
        Ok(arr([
            scalar(&x, "vec3")?,
            scalar(&y, "vec3")?,
            scalar(&z, "vec3")?,
        ]))
    });
    engine.register_fn("norm", |v: Array| -> Res {
        Ok(Dynamic::from_float(builtins::norm(&floats(&v)?)))
    });
    engine.register_fn("normalize", |v: Array| -> Res {
        let v = floats(&v)?;
        let n = builtins::norm(&v);
        Ok(arr(v.into_iter().map(|x| if n == 0.0 { x } else { x / n })))
    });
    engine.register_fn("dot", |a: Array, b: Array| -> Res {
        let (a, b) = (floats(&a)?, floats(&b)?);
        let mut s = 0.0;
        for (x, y) in a.iter().zip(&b) {
            s += x * y;
        }
        Ok(Dynamic::from_float(s))
    });
    engine.register_fn("cross", |a: Array, b: Array| -> Res {
        let (a, b) = (floats(&a)?, floats(&b)?);
        Ok(arr([
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]))
    });
    engine.register_fn("clip", |x: Dynamic, lo: Dynamic, hi: Dynamic| -> Res {
        match vector(&x) {
            Some(v) => {
                let mut out = Vec::with_capacity(v.len());
                for (k, c) in v.into_iter().enumerate() {
                    out.push(builtins::clip(c, component(&lo, k)?, component(&hi, k)?));
                }
                Ok(arr(out))
            }
            None => Ok(Dynamic::from_float(builtins::clip(
                scalar(&x, "clip")?,
                scalar(&lo, "clip")?,
                scalar(&hi, "clip")?,
            ))),
        }
    });
    engine.register_fn("min", |a: Dynamic, b: Dynamic| min_max(a, b, true));
    engine.register_fn("max", |a: Dynamic, b: Dynamic| min_max(a, b, false));
    engine.register_fn("atan2", |y: Dynamic, x: Dynamic| -> Res {
        Ok(Dynamic::from_float(
            scalar(&y, "atan2")?.atan2(scalar(&x, "atan2")?),
        ))
    });
    for b in builtins::BUILTINS {
        if let builtins::Builtin::Unary(u) = b.builtin {
            engine.register_fn(b.name, move |x: Dynamic| unary(u, x));
        }
    }

    // Vector arithmetic, element-wise, as numpy users expect.
    fn zip(a: &Array, b: &Array, op: fn(f64, f64) -> f64) -> Res {
        let (a, b) = (floats(a)?, floats(b)?);
        if a.len() != b.len() {
            return Err("vector dimensions differ".into());
        }
        Ok(arr(a.iter().zip(&b).map(|(x, y)| op(*x, *y))))
    }
    fn with(a: &Array, s: f64, op: fn(f64, f64) -> f64, scalar_first: bool) -> Res {
        let a = floats(a)?;
        Ok(arr(a.into_iter().map(|x| {
            if scalar_first {
                op(s, x)
            } else {
                op(x, s)
            }
        })))
    }
    macro_rules! vector_ops {
        ($($sym:literal => $op:expr),*) => {$(
            engine.register_fn($sym, |a: Array, b: Array| zip(&a, &b, $op));
            engine.register_fn($sym, |a: Array, s: f64| with(&a, s, $op, false));
            engine.register_fn($sym, |a: Array, s: i64| with(&a, s as f64, $op, false));
            engine.register_fn($sym, |s: f64, a: Array| with(&a, s, $op, true));
            engine.register_fn($sym, |s: i64, a: Array| with(&a, s as f64, $op, true));
        )*};
    }
    vector_ops!("+" => |x, y| x + y, "-" => |x, y| x - y, "*" => |x, y| x * y, "/" => |x, y| x / y);
    // `v += w` adds element-wise in lingo. Rhai's built-in `+=` on an
    // array appends (`[1.0, 2.0] += 1` has three elements); with fast
    // operators off these take precedence, as the fuzzer showed they must.
    fn add_assign(a: &mut Array, sum: Res) -> Result<(), Box<EvalAltResult>> {
        *a = sum?.cast::<Array>();
        Ok(())
    }
    engine.register_fn("+=", |a: &mut Array, b: Array| {
        let sum = zip(a, &b, |x, y| x + y);
        add_assign(a, sum)
    });
    engine.register_fn("+=", |a: &mut Array, s: f64| {
        let sum = with(a, s, |x, y| x + y, false);
        add_assign(a, sum)
    });
    engine.register_fn("+=", |a: &mut Array, s: i64| {
        let sum = with(a, s as f64, |x, y| x + y, false);
        add_assign(a, sum)
    });
    engine.register_fn("-", |a: Array| -> Res {
        Ok(arr(floats(&a)?.into_iter().map(|x| -x)))
    });

    for (name, k) in [("x", 0usize), ("y", 1), ("z", 2), ("w", 3)] {
        engine.register_get(name, move |v: &mut Array| -> Res {
            v.get(k)
                .cloned()
                .ok_or_else(|| format!("no component .{name}").into())
        });
        engine.register_set(
            name,
            move |v: &mut Array, x: Dynamic| -> Result<(), Box<EvalAltResult>> {
                match v.get_mut(k) {
                    Some(slot) => {
                        *slot = x;
                        Ok(())
                    }
                    None => Err(format!("no component .{name}").into()),
                }
            },
        );
    }
    engine.register_get("xyz", |v: &mut Array| -> Res {
        if v.len() < 3 {
            return Err("no components .xyz".into());
        }
        Ok(Dynamic::from_array(v[..3].to_vec()))
    });
    engine.register_set(
        "xyz",
        |v: &mut Array, x: Array| -> Result<(), Box<EvalAltResult>> {
            if v.len() < 3 || x.len() != 3 {
                return Err("`.xyz` needs three components".into());
            }
            v[..3].clone_from_slice(&x);
            Ok(())
        },
    );
}

/// Convert a Rhai argument to a host argument of the declared type.
fn host_value(d: &Dynamic, ty: &ValueType) -> Result<OwnedArg, Box<EvalAltResult>> {
    Ok(match ty {
        ValueType::Bool => OwnedArg::Bool(d.as_bool().map_err(|_| "expected a bool")?),
        ValueType::Int => OwnedArg::Int(d.as_int().map_err(|_| "expected an int")?),
        ValueType::Float => OwnedArg::Float(scalar(d, "host argument")?),
        ValueType::Vec(_) | ValueType::Quat => OwnedArg::Vec(vector(d).ok_or("expected a vector")?),
        ValueType::Name(_) => OwnedArg::Name(d.to_string()),
        _ => return Err("unsupported host argument".into()),
    })
}

enum OwnedArg {
    Float(f64),
    Int(i64),
    Bool(bool),
    Vec(Vec<f64>),
    Name(String),
}

/// The recorded value of an omitted setter argument (the checker admits
/// omitting only parameters with a default).
fn default_arg(p: &Param) -> ArgValue {
    match p.default_value() {
        Some(DefaultValue::Int(i)) => ArgValue::Int(i),
        Some(DefaultValue::Bool(b)) => ArgValue::Bool(b),
        Some(DefaultValue::Vec(v)) => ArgValue::Vec(v),
        Some(DefaultValue::Float(x)) => ArgValue::Float(x),
        None => ArgValue::Float(0.0),
    }
}

/// Convert a recorded setter argument to the form the compiler records.
fn arg_value(d: &Dynamic, ty: &ValueType) -> ArgValue {
    if d.is_unit() {
        return ArgValue::Unset;
    }
    match ty {
        ValueType::Name(_) => ArgValue::Name(d.to_string()),
        ValueType::Float => num(d).map_or(ArgValue::Unset, ArgValue::Float),
        ValueType::Int => d.as_int().map_or(ArgValue::Unset, ArgValue::Int),
        ValueType::Bool => d.as_bool().map_or(ArgValue::Unset, ArgValue::Bool),
        ValueType::Vec(_) | ValueType::Quat => vector(d).map_or(ArgValue::Unset, ArgValue::Vec),
        ValueType::Unit => ArgValue::Unset,
    }
}

/// A sandboxed engine for `schema`, recording reward calls into `calls`.
/// Where reward-API calls are recorded.
type Recorder = Rc<RefCell<Vec<(usize, Vec<ArgValue>)>>>;

/// The engine and the start time of the current evaluation, which the
/// caller resets before each run so the deadline applies per call.
fn engine(schema: &Schema, calls: Recorder) -> (Engine, Rc<Cell<Instant>>) {
    let mut engine = crate::lang::parser_engine();
    engine.set_max_operations(10_000_000);
    engine.set_max_call_levels(32);
    engine.set_max_array_size(4096);
    engine.set_max_map_size(64);
    engine.disable_symbol("eval");
    let start = Rc::new(Cell::new(Instant::now()));
    let started = start.clone();
    engine.on_progress(move |_| {
        (started.get().elapsed() > DEADLINE).then(|| Dynamic::from("deadline exceeded"))
    });
    register_builtins(&mut engine);
    for (index, decl) in schema.functions.iter().enumerate() {
        for arity in decl.min_arity()..=decl.params.len() {
            let types = vec![TypeId::of::<Dynamic>(); arity];
            let decl = decl.clone();
            match decl.kind {
                FunctionKind::Host => {
                    let Some(host) = schema.host_fn(&decl.name).cloned() else {
                        continue;
                    };
                    engine.register_raw_fn(decl.name.clone(), types, move |_, args| -> Res {
                        let mut owned = args
                            .iter()
                            .zip(&decl.params)
                            .map(|(a, p)| host_value(a, &p.ty))
                            .collect::<Result<Vec<_>, _>>()?;
                        // Omitted trailing arguments take their defaults, as
                        // the checker fills them in for the compiled path.
                        for p in &decl.params[owned.len()..] {
                            owned.push(match p.default_value() {
                                Some(DefaultValue::Int(i)) => OwnedArg::Int(i),
                                Some(DefaultValue::Bool(b)) => OwnedArg::Bool(b),
                                Some(DefaultValue::Vec(v)) => OwnedArg::Vec(v),
                                Some(DefaultValue::Float(x)) => OwnedArg::Float(x),
                                None => OwnedArg::Float(0.0),
                            });
                        }
                        let borrowed: Vec<HostArg> = owned
                            .iter()
                            .map(|o| match o {
                                OwnedArg::Float(x) => HostArg::Float(*x),
                                OwnedArg::Int(i) => HostArg::Int(*i),
                                OwnedArg::Bool(b) => HostArg::Bool(*b),
                                OwnedArg::Vec(v) => HostArg::Vec(v),
                                OwnedArg::Name(n) => HostArg::Name(n),
                            })
                            .collect();
                        let width = match decl.returns {
                            ValueType::Vec(n) => n as usize,
                            _ => 1,
                        };
                        let mut out = vec![0.0; width];
                        host(&borrowed, &mut out)
                            .map_err(|m| format!("host function `{}` failed: {m}", decl.name))?;
                        Ok(match decl.returns {
                            ValueType::Bool => Dynamic::from_bool(out[0] != 0.0),
                            ValueType::Int => Dynamic::from_int(out[0] as i64),
                            ValueType::Vec(_) | ValueType::Quat => arr(out),
                            _ => Dynamic::from_float(out[0]),
                        })
                    });
                }
                _ => {
                    let calls = calls.clone();
                    engine.register_raw_fn(decl.name.clone(), types, move |_, args| -> Res {
                        let mut values: Vec<ArgValue> = args
                            .iter()
                            .zip(&decl.params)
                            .map(|(a, p)| arg_value(a, &p.ty))
                            .collect();
                        for p in &decl.params[values.len()..] {
                            values.push(default_arg(p));
                        }
                        calls.borrow_mut().push((index, values));
                        Ok(Dynamic::UNIT)
                    });
                }
            }
        }
    }
    (engine, start)
}

/// A controller on the reference evaluator.
pub struct ReferenceController {
    engine: Engine,
    started: Rc<Cell<Instant>>,
    ast: AST,
    entry: String,
    /// For each parameter: index into the schema's inputs.
    params: Vec<usize>,
}

impl ReferenceController {
    /// Parse `source` for a controller schema.
    pub fn new(source: &str, schema: &Schema) -> Result<Self, ReferenceError> {
        let ProgramKind::Controller { entry, .. } = &schema.kind else {
            return Err(ReferenceError::Parse("not a controller schema".into()));
        };
        let (engine, started) = engine(schema, Rc::default());
        let ast = engine
            .compile(source)
            .map_err(|e| ReferenceError::Parse(e.to_string()))?;
        let def = ast
            .iter_fn_def()
            .find(|f| f.name == entry.as_str())
            .ok_or_else(|| ReferenceError::Parse(format!("no fn {entry}")))?;
        let params = def
            .params
            .iter()
            .map(|p| {
                schema
                    .inputs
                    .iter()
                    .position(|i| i.name == p.as_str())
                    .ok_or_else(|| ReferenceError::Parse(format!("unknown input {p}")))
            })
            .collect::<Result<_, _>>()?;
        Ok(Self {
            engine,
            started,
            ast,
            entry: entry.clone(),
            params,
        })
    }

    /// The engine (sandboxed, with lingo's builtins and the schema's
    /// functions registered), the parsed program, the entry's name and
    /// the arguments of a call on `inputs`: what another Rhai back end
    /// needs to run the same call (the language benchmark runs them on
    /// Rhai's bytecode VM).
    /// The call's deadline starts now, as [`call`](Self::call)'s does.
    pub fn prepared(&self, inputs: &Inputs) -> (&Engine, &AST, &str, Vec<Dynamic>) {
        self.started.set(Instant::now());
        (&self.engine, &self.ast, &self.entry, self.args(inputs))
    }

    fn args(&self, inputs: &Inputs) -> Vec<Dynamic> {
        self.params
            .iter()
            .map(|&i| {
                let at = inputs.offset(i);
                let values = &inputs.as_slice()[at..at + inputs.types()[i].width()];
                match &inputs.types()[i] {
                    ValueType::Vec(_) | ValueType::Quat => arr(values.iter().copied()),
                    ValueType::Bool => Dynamic::from_bool(values[0] != 0.0),
                    ValueType::Int => Dynamic::from_int(values[0] as i64),
                    _ => Dynamic::from_float(values[0]),
                }
            })
            .collect()
    }

    /// Call the controller on `inputs`; returns the output as floats.
    pub fn call(&self, inputs: &Inputs) -> Result<Vec<f64>, ReferenceError> {
        let args = self.args(inputs);
        let options = rhai::CallFnOptions::new().eval_ast(false);
        self.started.set(Instant::now());
        let out: Dynamic = self
            .engine
            .call_fn_with_options(
                options,
                &mut rhai::Scope::new(),
                &self.ast,
                &self.entry,
                args,
            )
            .map_err(|e| ReferenceError::Eval(e.to_string()))?;
        if let Some(a) = out.read_lock::<Array>() {
            return floats(&a).map_err(|e| ReferenceError::Output(e.to_string()));
        }
        num(&out)
            .map(|x| vec![x])
            .ok_or_else(|| ReferenceError::Output(format!("a {}", out.type_name())))
    }
}

/// Run a reward program on the reference evaluator.
pub fn run_reward(source: &str, schema: &Schema) -> Result<RewardSpec, ReferenceError> {
    let calls = Rc::new(RefCell::new(Vec::new()));
    let (engine, started) = engine(schema, calls.clone());
    started.set(Instant::now());
    let ast = engine
        .compile(source)
        .map_err(|e| ReferenceError::Parse(e.to_string()))?;
    engine
        .run_ast(&ast)
        .map_err(|e| ReferenceError::Eval(e.to_string()))?;
    let recorded = std::mem::take(&mut *calls.borrow_mut());
    Ok(spec_from_calls(schema, recorded)?)
}
