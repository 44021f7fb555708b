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
mod snapshot;

/// The schema programs are checked against, re-exported for embedders.
pub use crate::lang::schema::Schema;
pub use controller::{Controller, NonFinite};
pub use error::RuntimeError;
pub use inputs::Inputs;
pub use reward::{Plan, RewardProgram, RewardSpec, TermCall};
pub use snapshot::snapshot;

use crate::lang::diagnostic::{Code, Diagnostic};
use crate::lang::extract::{self, Want};
use crate::lang::schema::ProgramKind;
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
    extract_program_from(answer, schema, None)
}

/// [`extract_program`], or with `block: Some(n)` the answer's `n`-th
/// fenced block (1-based) as chosen by a person.
pub fn extract_program_from<'t>(
    answer: &'t str,
    schema: &Schema,
    block: Option<usize>,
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
    let e = match block {
        Some(n) => extract::extract_block(answer, n),
        None => extract::extract(answer, want),
    }
    .map_err(RuntimeError::Extract)?;
    Ok((&answer[e.span.range()], e))
}

/// A raw answer checked as `lingo check` checks it.
#[derive(Clone, Debug)]
pub struct AnswerCheck {
    /// Byte offset of the program in the answer.
    pub offset: usize,
    /// The program text (empty when none could be extracted).
    pub program: String,
    /// Which block was chosen, when the answer had several.
    pub note: Option<String>,
    /// The check, with every span in answer coordinates and extraction
    /// warnings included.
    pub result: crate::lang::CheckResult,
}

/// Extract the program from `answer` and check it, reporting every
/// diagnostic against the whole answer — what `lingo check` prints and what
/// a repair loop sends back to a model.
///
/// ```
/// let schema = lingo::envs::schema("panda-reach").unwrap();
/// let c = lingo::runtime::check_answer("Here:\n```rhai\nfn controller(gripper_position) { None }\n```\n", &schema);
/// assert!(!c.result.is_ok());
/// assert_eq!(c.offset, 14);
/// ```
pub fn check_answer(answer: &str, schema: &Schema) -> AnswerCheck {
    check_answer_from(answer, schema, None)
}

/// [`check_answer`] on the answer's `n`-th fenced block when `block` is
/// `Some(n)` (see [`extract_program_from`]).
pub fn check_answer_from(answer: &str, schema: &Schema, block: Option<usize>) -> AnswerCheck {
    match extract_program_from(answer, schema, block) {
        Ok((program, e)) => {
            let mut result = crate::lang::check_source(program, schema);
            result.diagnostics = result
                .diagnostics
                .into_iter()
                .map(|d| d.shifted(e.span.start))
                .chain(e.warnings)
                .collect();
            AnswerCheck {
                offset: e.span.start,
                program: program.to_string(),
                note: (e.blocks > 1).then_some(e.note),
                result,
            }
        }
        Err(err) => {
            let d = match err {
                RuntimeError::Extract(d) => *d,
                other => Diagnostic::error(Code::NoCode, Span::point(0), other.to_string()),
            };
            AnswerCheck {
                offset: 0,
                program: String::new(),
                note: None,
                result: crate::lang::CheckResult {
                    program: None,
                    diagnostics: vec![d],
                },
            }
        }
    }
}
