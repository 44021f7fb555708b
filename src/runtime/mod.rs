//! What a host embeds: compile a program against a schema, bind inputs,
//! call it every step, get actions or a reward specification back.
//! Errors are values; nothing panics across this API.
//!
//! - [`Controller`]: an entry function mapping inputs to an action.
//! - [`RewardProgram`]: top-level reward-API calls yielding a
//!   [`RewardSpec`].
//! - [`reference`](mod@reference): the same programs on Rhai's own evaluator, sandboxed —
//!   the oracle the compiler is tested against.

mod controller;
mod error;
mod inputs;
pub mod reference;
mod reward;

pub use controller::{Controller, NonFinite};
pub use error::RuntimeError;
pub use inputs::Inputs;
pub use reward::{Plan, RewardProgram, RewardSpec, TermCall};

use crate::lang::diagnostic::{Code, Diagnostic};
use crate::lang::extract::{self, Want};
use crate::lang::schema::{ProgramKind, Schema};
use crate::lang::source::Span;

/// Largest LLM answer accepted: prose around a program of at most
/// [`crate::lang::MAX_SOURCE_BYTES`].
pub const MAX_ANSWER_BYTES: usize = 4 * crate::lang::MAX_SOURCE_BYTES;

/// Extract the program from a raw LLM answer (or return bare program text
/// as is), choosing the block a program for `schema` would be in.
pub fn extract_program<'t>(
    answer: &'t str,
    schema: &Schema,
) -> Result<(&'t str, extract::Extracted), RuntimeError> {
    if answer.len() > MAX_ANSWER_BYTES {
        let d = Diagnostic::error(
            Code::SourceLimit,
            Span::point(0),
            format!(
                "the answer is {} bytes; the limit is {MAX_ANSWER_BYTES}",
                answer.len()
            ),
        )
        .with_label("too large to be a program")
        .with_help("a controller or reward program is a few kilobytes");
        return Err(RuntimeError::Extract(Box::new(d)));
    }
    let api: Vec<&str> = schema.functions.iter().map(|f| f.name.as_str()).collect();
    let want = match &schema.kind {
        ProgramKind::Controller { entry, .. } => Want::Controller(entry),
        ProgramKind::Reward => Want::Reward(&api),
    };
    let e = extract::extract(answer, want).map_err(RuntimeError::Extract)?;
    Ok((&answer[e.span.range()], e))
}
