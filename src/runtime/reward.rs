//! Compiled reward programs and the reward specification they yield.

use std::sync::Arc;

use serde::Serialize;

use super::{extract_program, RuntimeError};
use crate::lang::compile::{self, ArgValue, Compiled};
use crate::lang::ir::Program;
use crate::lang::schema::{FunctionKind, Schema};

/// A reward program, compiled. Running it yields a [`RewardSpec`].
pub struct RewardProgram {
    code: Compiled,
    schema: Schema,
}

/// One setter call with named arguments.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TermCall {
    /// The setter.
    pub function: String,
    /// Arguments by parameter name, defaults filled in.
    pub args: Vec<(String, ArgValue)>,
}

impl TermCall {
    fn arg(&self, param: &str) -> Option<&ArgValue> {
        self.args.iter().find(|(n, _)| n == param).map(|(_, v)| v)
    }

    /// A number argument (an integer counts); `None` when unset or absent.
    ///
    /// ```
    /// use lingo::runtime::{RewardProgram, TermCall};
    /// let schema = lingo::envs::schema("manipulator-reward").unwrap();
    /// let spec = RewardProgram::compile(r#"set_obj_z_position_reward("apple", 1); execute_plan(1);"#, &schema)
    ///     .unwrap().run().unwrap();
    /// let call: &TermCall = &spec.plans[0].terms[0];
    /// assert_eq!(call.float("z_height"), Some(1.0));
    /// assert_eq!(call.name("name_obj"), Some("apple"));
    /// ```
    pub fn float(&self, param: &str) -> Option<f64> {
        match self.arg(param)? {
            ArgValue::Float(f) => Some(*f),
            ArgValue::Int(i) => Some(*i as f64),
            _ => None,
        }
    }

    /// A vector argument; `None` when unset or absent.
    pub fn vector(&self, param: &str) -> Option<&[f64]> {
        match self.arg(param)? {
            ArgValue::Vec(v) => Some(v),
            _ => None,
        }
    }

    /// An entity-name argument.
    pub fn name(&self, param: &str) -> Option<&str> {
        match self.arg(param)? {
            ArgValue::Name(s) => Some(s),
            _ => None,
        }
    }

    /// A boolean argument.
    pub fn flag(&self, param: &str) -> Option<bool> {
        match self.arg(param)? {
            ArgValue::Bool(b) => Some(*b),
            _ => None,
        }
    }
}

/// Most setter calls in force in one plan. A real program sets a dozen
/// terms; the cap bounds the memory of a program that sets terms in a loop
/// (at most [`Schema::max_plans`] × this many calls are held).
pub const MAX_TERMS_PER_PLAN: usize = 1024;

/// One `execute_plan`: the setter calls in force (since the last
/// `reset_reward`), applied on top of the defaults, and the duration.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plan {
    /// Setter calls in order. Shared with the previous plan when no setter
    /// or reset ran between the two.
    pub terms: Arc<[TermCall]>,
    /// Seconds to plan for.
    pub duration: f64,
}

/// What a reward program asks for: one plan per `execute_plan` call.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct RewardSpec {
    /// Plans in order.
    pub plans: Vec<Plan>,
}

impl RewardProgram {
    /// Check and compile a reward program.
    pub fn compile(source: &str, schema: &Schema) -> Result<RewardProgram, RuntimeError> {
        if schema.is_controller() {
            return Err(RuntimeError::WrongKind {
                schema: schema.name.clone(),
                actual: "controller",
                wanted: "reward",
            });
        }
        let checked = crate::lang::check_source(source, schema);
        let program = checked
            .program
            .ok_or(RuntimeError::Check(checked.diagnostics))?;
        Self::from_program(program, schema)
    }

    /// Compile an already checked program.
    pub fn from_program(program: Program, schema: &Schema) -> Result<RewardProgram, RuntimeError> {
        if schema.is_controller() {
            return Err(RuntimeError::WrongKind {
                schema: schema.name.clone(),
                actual: "controller",
                wanted: "reward",
            });
        }
        let code = compile::compile(&program, schema)?;
        Ok(RewardProgram {
            code,
            schema: schema.clone(),
        })
    }

    /// Extract from a raw LLM answer, then compile.
    pub fn from_answer(answer: &str, schema: &Schema) -> Result<RewardProgram, RuntimeError> {
        let (program, _) = extract_program(answer, schema)?;
        Self::compile(program, schema)
    }

    /// Run the program and collect its plans.
    pub fn run(&self) -> Result<RewardSpec, RuntimeError> {
        self.run_counted().map(|(spec, _)| spec)
    }

    /// Run the program; its plans and the operations the run charged
    /// (never more than the program's static bound).
    pub fn run_counted(&self) -> Result<(RewardSpec, u64), RuntimeError> {
        let mut frame = self.code.new_frame();
        self.code.run(&mut frame)?;
        let ops = frame.operations();
        let spec = spec_from_calls(
            &self.schema,
            frame.calls.into_iter().map(|c| (c.function, c.args)),
        )?;
        Ok((spec, ops))
    }
}

/// Fold recorded calls into plans: setters accumulate, `reset_reward`
/// clears, `execute_plan` closes a plan with what is in force.
pub(crate) fn spec_from_calls(
    schema: &Schema,
    calls: impl IntoIterator<Item = (usize, Vec<ArgValue>)>,
) -> Result<RewardSpec, RuntimeError> {
    let mut spec = RewardSpec::default();
    let mut current: Vec<TermCall> = Vec::new();
    // The terms of the last plan, while no setter or reset has run since.
    let mut unchanged: Option<Arc<[TermCall]>> = None;
    let mut total = 0.0;
    for (index, args) in calls {
        let decl = &schema.functions[index];
        match decl.kind {
            FunctionKind::Reset => {
                current.clear();
                unchanged = None;
            }
            FunctionKind::Setter => {
                if current.len() == MAX_TERMS_PER_PLAN {
                    return Err(RuntimeError::PlanLimit(format!(
                        "more than {MAX_TERMS_PER_PLAN} setter calls in force in one plan"
                    )));
                }
                current.push(TermCall {
                    function: decl.name.clone(),
                    args: decl
                        .params
                        .iter()
                        .map(|p| p.name.clone())
                        .zip(args)
                        .collect(),
                });
                unchanged = None;
            }
            FunctionKind::Plan => {
                let duration = match args.first() {
                    Some(ArgValue::Float(d)) => *d,
                    Some(ArgValue::Int(i)) => *i as f64,
                    _ => decl.params.first().and_then(|p| p.default).unwrap_or(2.0),
                };
                if !(duration.is_finite() && duration > 0.0) {
                    return Err(RuntimeError::BadDuration(duration));
                }
                total += duration;
                if spec.plans.len() as u64 >= u64::from(schema.max_plans) {
                    return Err(RuntimeError::PlanLimit(format!(
                        "more than {} plans ({} allows {})",
                        schema.max_plans, schema.name, schema.max_plans
                    )));
                }
                if total > schema.max_plan_seconds {
                    return Err(RuntimeError::PlanLimit(format!(
                        "the plans last {total} s together; {} allows {} s",
                        schema.name, schema.max_plan_seconds
                    )));
                }
                let terms = unchanged
                    .get_or_insert_with(|| Arc::from(current.as_slice()))
                    .clone();
                spec.plans.push(Plan { terms, duration });
            }
            FunctionKind::Host => {}
        }
    }
    Ok(spec)
}
