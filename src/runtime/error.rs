//! The runtime layer's error type.

use crate::lang::compile::{CompileError, ExecError};
use crate::lang::diagnostic::Diagnostic;

/// Why a program could not be built or did not run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RuntimeError {
    /// No program could be extracted from the answer.
    #[error("extraction: {}", .0.message)]
    Extract(Box<Diagnostic>),
    /// The checker rejected the program.
    #[error("the program has {} error(s); first: {}", .0.iter().filter(|d| d.is_error()).count(), .0.iter().find(|d| d.is_error()).map_or("", |d| d.message.as_str()))]
    Check(Vec<Diagnostic>),
    /// The program checked but could not be compiled.
    #[error(transparent)]
    Compile(#[from] CompileError),
    /// The program failed while running.
    #[error(transparent)]
    Exec(#[from] ExecError),
    /// The program is a reward program but a controller was asked for, or
    /// the other way round.
    #[error("schema `{schema}` describes {actual} programs, not {wanted}")]
    WrongKind {
        /// The schema.
        schema: String,
        /// Its kind.
        actual: &'static str,
        /// What was asked for.
        wanted: &'static str,
    },
    /// An input name the schema does not have.
    #[error("`{0}` is not an input of this schema")]
    UnknownInput(String),
    /// An input or output of the wrong size.
    #[error("`{name}` takes {expected} value(s), got {got}")]
    WrongWidth {
        /// What.
        name: String,
        /// Expected width.
        expected: usize,
        /// Given width.
        got: usize,
    },
    /// The program produced NaN or an infinity.
    #[error("output component {index} is {value} (not finite)")]
    NonFinite {
        /// Which component.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A plan with a duration that is not positive and finite.
    #[error("execute_plan was given {0} s; a plan needs a positive, finite duration")]
    BadDuration(f64),
    /// A reward program asked for more plans, more planned time or more
    /// terms than its schema allows.
    #[error("the reward program is over its schema's limits: {0}")]
    PlanLimit(String),
}
