//! Reward programs: compiled, run, and their plans walked from C.

use std::ffi::{c_char, CString};

use lingo::lang::compile::ArgValue;
use lingo::runtime::RewardProgram;

use crate::check::checked_program;
use crate::guard::{self, guard, handle, out_ptr, put, Failure};
use crate::lingo_schema;
use crate::lingo_status;

/// A compiled reward program. Immutable; may be shared by threads.
pub struct lingo_reward {
    program: RewardProgram,
}

/// The plans one run of a reward program asked for: each a list of setter
/// calls (the reward terms) and a duration, in order.
pub struct lingo_plans {
    plans: Vec<PlanC>,
    json: CString,
}

struct PlanC {
    duration: f64,
    terms: Vec<TermC>,
}

struct TermC {
    function: CString,
    args: Vec<ArgC>,
}

struct ArgC {
    name: CString,
    kind: lingo_arg_kind,
    number: f64,
    flag: bool,
    vector: Vec<f64>,
    entity: CString,
}

/// What kind of value an argument holds.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum lingo_arg_kind {
    /// `()`: not set.
    LINGO_ARG_UNSET = 0,
    /// A number (`number`).
    LINGO_ARG_NUMBER = 1,
    /// An integer (`number` holds it exactly up to 2^53).
    LINGO_ARG_INT = 2,
    /// A boolean (`flag`).
    LINGO_ARG_BOOL = 3,
    /// A vector (`vector`, `vector_len`).
    LINGO_ARG_VECTOR = 4,
    /// An entity name (`entity`).
    LINGO_ARG_NAME = 5,
}

/// One argument of a setter call. Its pointers are owned by the
/// `lingo_plans` it came from.
#[repr(C)]
pub struct lingo_arg {
    /// The parameter's name.
    pub name: *const c_char,
    /// Which field holds the value.
    pub kind: lingo_arg_kind,
    /// `LINGO_ARG_NUMBER`, `LINGO_ARG_INT`.
    pub number: f64,
    /// `LINGO_ARG_BOOL`.
    pub flag: bool,
    /// `LINGO_ARG_VECTOR`: the components (NULL otherwise).
    pub vector: *const f64,
    /// `LINGO_ARG_VECTOR`: how many components.
    pub vector_len: usize,
    /// `LINGO_ARG_NAME`: the entity (NULL otherwise).
    pub entity: *const c_char,
}

fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "")).unwrap_or_default()
}

/// Check and compile a reward program against a reward schema (e.g.
/// `"manipulator-reward"`).
#[no_mangle]
pub unsafe extern "C" fn lingo_reward_compile(
    schema: *const lingo_schema,
    source: *const c_char,
    source_len: usize,
    out: *mut *mut lingo_reward,
    error: *mut c_char,
    error_size: usize,
) -> lingo_status {
    guard(error, error_size, || {
        out_ptr(out, "out")?;
        let (schema, program) = checked_program(schema, source, source_len, false)?;
        put(
            out,
            lingo_reward {
                program: RewardProgram::from_program(program, schema)?,
            },
        );
        Ok(())
    })
}

/// Run the reward program and collect its plans.
#[no_mangle]
pub unsafe extern "C" fn lingo_reward_run(
    reward: *const lingo_reward,
    out: *mut *mut lingo_plans,
    error: *mut c_char,
    error_size: usize,
) -> lingo_status {
    guard(error, error_size, || {
        out_ptr(out, "out")?;
        let spec = handle(reward, "reward")?.program.run()?;
        let json = serde_json::to_string(&spec).unwrap_or_default();
        let plans = spec
            .plans
            .iter()
            .map(|p| PlanC {
                duration: p.duration,
                terms: p
                    .terms
                    .iter()
                    .map(|t| TermC {
                        function: c_string(&t.function),
                        args: t.args.iter().map(|(n, v)| arg(n, v)).collect(),
                    })
                    .collect(),
            })
            .collect();
        put(
            out,
            lingo_plans {
                plans,
                json: c_string(&json),
            },
        );
        Ok(())
    })
}

fn arg(name: &str, v: &ArgValue) -> ArgC {
    let mut a = ArgC {
        name: c_string(name),
        kind: lingo_arg_kind::LINGO_ARG_UNSET,
        number: 0.0,
        flag: false,
        vector: Vec::new(),
        entity: CString::default(),
    };
    match v {
        ArgValue::Float(f) => (a.kind, a.number) = (lingo_arg_kind::LINGO_ARG_NUMBER, *f),
        ArgValue::Int(i) => (a.kind, a.number) = (lingo_arg_kind::LINGO_ARG_INT, *i as f64),
        ArgValue::Bool(b) => (a.kind, a.flag) = (lingo_arg_kind::LINGO_ARG_BOOL, *b),
        ArgValue::Vec(v) => (a.kind, a.vector) = (lingo_arg_kind::LINGO_ARG_VECTOR, v.clone()),
        ArgValue::Name(n) => (a.kind, a.entity) = (lingo_arg_kind::LINGO_ARG_NAME, c_string(n)),
        ArgValue::Unset => {}
    }
    a
}

/// Free a reward program (NULL is a no-op).
#[no_mangle]
pub unsafe extern "C" fn lingo_reward_free(reward: *mut lingo_reward) {
    guard::free(reward);
}

/// How many plans the run asked for.
#[no_mangle]
pub unsafe extern "C" fn lingo_plans_count(plans: *const lingo_plans) -> usize {
    guard::value(0, || handle(plans, "plans").map_or(0, |p| p.plans.len()))
}

/// How long plan `plan` runs (s); NaN when out of range.
#[no_mangle]
pub unsafe extern "C" fn lingo_plan_duration(plans: *const lingo_plans, plan: usize) -> f64 {
    guard::value(f64::NAN, || {
        plans
            .as_ref()
            .and_then(|p| p.plans.get(plan))
            .map_or(f64::NAN, |p| p.duration)
    })
}

/// How many setter calls plan `plan` has (0 when out of range).
#[no_mangle]
pub unsafe extern "C" fn lingo_plan_term_count(plans: *const lingo_plans, plan: usize) -> usize {
    guard::value(0, || {
        plans
            .as_ref()
            .and_then(|p| p.plans.get(plan))
            .map_or(0, |p| p.terms.len())
    })
}

unsafe fn term<'a>(plans: *const lingo_plans, plan: usize, term: usize) -> Option<&'a TermC> {
    plans.as_ref()?.plans.get(plan)?.terms.get(term)
}

/// The setter a term calls, e.g. `"set_l2_distance_reward"`; NULL when out
/// of range.
#[no_mangle]
pub unsafe extern "C" fn lingo_term_function(
    plans: *const lingo_plans,
    plan: usize,
    index: usize,
) -> *const c_char {
    term(plans, plan, index).map_or(std::ptr::null(), |t| t.function.as_ptr())
}

/// How many arguments a term has (every parameter, defaults filled in).
#[no_mangle]
pub unsafe extern "C" fn lingo_term_arg_count(
    plans: *const lingo_plans,
    plan: usize,
    index: usize,
) -> usize {
    term(plans, plan, index).map_or(0, |t| t.args.len())
}

/// Argument `arg` of term `index` of plan `plan`.
#[no_mangle]
pub unsafe extern "C" fn lingo_term_arg(
    plans: *const lingo_plans,
    plan: usize,
    index: usize,
    arg: usize,
    out: *mut lingo_arg,
) -> lingo_status {
    guard(std::ptr::null_mut(), 0, || {
        handle(plans, "plans")?;
        let out = out.as_mut().ok_or_else(|| Failure::null("out"))?;
        let a = term(plans, plan, index)
            .and_then(|t| t.args.get(arg))
            .ok_or_else(|| Failure::argument("plan, term or argument index out of range"))?;
        *out = lingo_arg {
            name: a.name.as_ptr(),
            kind: a.kind,
            number: a.number,
            flag: a.flag,
            vector: if a.kind == lingo_arg_kind::LINGO_ARG_VECTOR {
                a.vector.as_ptr()
            } else {
                std::ptr::null()
            },
            vector_len: a.vector.len(),
            entity: if a.kind == lingo_arg_kind::LINGO_ARG_NAME {
                a.entity.as_ptr()
            } else {
                std::ptr::null()
            },
        };
        Ok(())
    })
}

/// The plans as JSON: `{"plans": [{"terms": [{"function", "args"}],
/// "duration"}]}`. Owned by the plans.
#[no_mangle]
pub unsafe extern "C" fn lingo_plans_json(plans: *const lingo_plans) -> *const c_char {
    plans.as_ref().map_or(std::ptr::null(), |p| p.json.as_ptr())
}

/// Free the plans (NULL is a no-op).
#[no_mangle]
pub unsafe extern "C" fn lingo_plans_free(plans: *mut lingo_plans) {
    guard::free(plans);
}
