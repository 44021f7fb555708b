//! The lingo language: extraction from LLM answers, parsing on rhai, the
//! type checker, diagnostics with fixes, the typed IR, and the closure
//! compiler.
//!
//! The pipeline, one stage per module:
//!
//! ```text
//! answer ─extract─► source ─habits─► lints
//!                     └──parse (rhai)──► AST ─check (schema)──► IR ─compile──► closures
//! ```
//!
//! This layer knows nothing of robots or simulators: it sees only a
//! [`Schema`]. What an embedder needs is re-exported here ([`Schema`],
//! [`check_source`], [`Diagnostic`], [`Code`], [`Span`], [`Program`],
//! [`explain()`]); the lexer and the Python-habit lints are internal.

pub(crate) mod bound;
pub mod builtins;
mod check;
pub mod compile;
pub mod diagnostic;
pub mod explain;
pub mod extract;
pub mod fix;
pub mod grammar;
mod habits;
pub mod ir;
mod lexer;
mod python_blocks;
mod python_exprs;
pub mod schema;
pub mod source;
pub mod types;

pub use diagnostic::{Code, Diagnostic, Severity};
pub use explain::{explain, Explanation};
pub use extract::Extracted;
pub use ir::Program;
pub use schema::Schema;
pub use source::Span;

use source::SourceText;

/// Largest program accepted, in bytes. A controller is a few kilobytes.
pub const MAX_SOURCE_BYTES: usize = 256 * 1024;

/// Most `let`/`const` declarations in one program.
pub const MAX_DECLARATIONS: usize = 512;

/// Deepest expression nesting the parser accepts (Rhai's release default
/// is 64 outside functions, 32 inside; long `else if` chains need more
/// inside functions).
pub const MAX_EXPR_DEPTH: usize = 64;

/// The result of checking a program.
#[derive(Clone, Debug)]
pub struct CheckResult {
    /// The typed program, when there are no errors.
    pub program: Option<Program>,
    /// Errors and warnings, in source order.
    pub diagnostics: Vec<Diagnostic>,
}

impl CheckResult {
    /// Whether the program was accepted.
    pub fn is_ok(&self) -> bool {
        self.program.is_some()
    }

    /// The codes of the error diagnostics.
    pub fn error_codes(&self) -> Vec<Code> {
        self.diagnostics
            .iter()
            .filter(|d| d.is_error())
            .map(|d| d.code)
            .collect()
    }
}

/// A rhai engine configured only to parse lingo: no packages, no module
/// resolver, no optimiser (which would rewrite the AST the checker reports
/// on), and depth limits that keep hostile nesting from exhausting the
/// stack.
pub fn parser_engine() -> rhai::Engine {
    let mut engine = rhai::Engine::new_raw();
    engine.set_optimization_level(rhai::OptimizationLevel::None);
    engine.set_max_expr_depths(MAX_EXPR_DEPTH, MAX_EXPR_DEPTH);
    engine.set_max_string_size(4096);
    engine.set_max_functions(256);
    engine.set_max_variables(1024);
    engine
}

/// Check program text (already extracted from any answer) against a schema.
///
/// ```
/// use lingo::lang::check_source;
/// let schema = lingo::envs::schema("panda-reach").unwrap();
/// let ok = check_source("fn controller(gripper_position, target_position) {
///     let d = target_position - gripper_position;
///     [d.x, d.y, d.z] * 10.0
/// }", &schema);
/// assert!(ok.is_ok(), "{:?}", ok.diagnostics);
///
/// let bad = check_source("fn controller(gripper_position) { norm(gripper_position) }", &schema);
/// assert_eq!(bad.error_codes(), [lingo::lang::diagnostic::Code::WrongOutput]);
/// ```
pub fn check_source(text: &str, schema: &Schema) -> CheckResult {
    let fail = |d: Diagnostic| CheckResult {
        program: None,
        diagnostics: vec![d],
    };
    if text.len() > MAX_SOURCE_BYTES {
        return fail(
            Diagnostic::error(
                Code::SourceLimit,
                Span::new(0, 0),
                format!(
                    "the program is {} bytes; the limit is {MAX_SOURCE_BYTES}",
                    text.len()
                ),
            )
            .with_label("too large")
            .with_help("a controller or reward program is a few kilobytes"),
        );
    }
    // Rhai's parser looks each name up by walking every variable declared
    // before it: quadratic, 0.75 s for 9,000 `let`s. Real programs declare
    // a few dozen.
    let tokens = lexer::lex(text);
    if let Some(t) = tokens
        .iter()
        .filter(|t| {
            t.kind == lexer::TokKind::Ident && matches!(&text[t.span.range()], "let" | "const")
        })
        .nth(MAX_DECLARATIONS)
    {
        return fail(
            Diagnostic::error(
                Code::SourceLimit,
                t.span,
                format!("the program declares more than {MAX_DECLARATIONS} variables"),
            )
            .with_label("one too many")
            .with_help(
                "a controller or reward program needs a few dozen; reuse variables or use vectors",
            ),
        );
    }
    let lints = habits::lint_tokens(text, &tokens);
    let src = SourceText::new(text);
    let engine = parser_engine();
    let ast = match engine.compile(text) {
        Ok(ast) => ast,
        Err(e) => {
            if lints.iter().any(Diagnostic::is_error) {
                return CheckResult {
                    program: None,
                    diagnostics: lints,
                };
            }
            return fail(parse_error(&src, &e));
        }
    };
    let (program, mut diagnostics) = check::check(&src, &ast, schema);
    let linted = Covered::new(lints.iter().map(|l| l.span));
    diagnostics.retain(|d| !linted.overlaps(d.span));
    diagnostics.extend(lints);
    diagnostics.sort_by_key(|d| (d.span.start, d.code));
    let program = program.filter(|_| !diagnostics.iter().any(Diagnostic::is_error));
    CheckResult {
        program,
        diagnostics,
    }
}

/// Spans sorted by start with the running maximum of their ends, for
/// overlap queries that look only at spans that can overlap: a file of
/// thousands of lints and thousands of diagnostics was quadratic.
struct Covered {
    spans: Vec<Span>,
    max_end: Vec<usize>,
}

impl Covered {
    fn new(spans: impl Iterator<Item = Span>) -> Self {
        let mut spans: Vec<Span> = spans.collect();
        spans.sort_by_key(|s| (s.start, s.end));
        let max_end = spans
            .iter()
            .scan(0, |m, s| {
                *m = s.end.max(*m);
                Some(*m)
            })
            .collect();
        Covered { spans, max_end }
    }

    /// Whether `span` overlaps any of the spans (`Span::overlaps`).
    fn overlaps(&self, span: Span) -> bool {
        // A span starting after `span.end` cannot overlap; walking back,
        // once every earlier span ends before `span.start`, none can.
        let i = self.spans.partition_point(|s| s.start <= span.end);
        (0..i)
            .rev()
            .take_while(|&j| self.max_end[j] >= span.start)
            .any(|j| self.spans[j].overlaps(span))
    }
}

fn parse_error(src: &SourceText, e: &rhai::ParseError) -> Diagnostic {
    use rhai::ParseErrorType as P;
    let span = src.span_at(e.1);
    match &*e.0 {
        P::ExprTooDeep => Diagnostic::error(
            Code::SourceLimit,
            span,
            format!("expressions are nested more than {MAX_EXPR_DEPTH} deep"),
        )
        .with_label("nested too deeply")
        .with_help("split the expression with `let` bindings"),
        P::LiteralTooLarge(what, max) => Diagnostic::error(
            Code::SourceLimit,
            span,
            format!("{what} exceeds the limit of {max}"),
        )
        .with_label("too large"),
        P::UnexpectedEOF => Diagnostic::error(
            Code::Syntax,
            Span::point(src.text().trim_end().len()),
            "the program ends in the middle of a statement",
        )
        .with_label("unexpected end")
        .with_help("check for a missing `}` or `)`; the answer may have been cut off"),
        other => {
            let message = other.to_string();
            let mut d = Diagnostic::error(
                Code::Syntax,
                span,
                format!(
                    "syntax error: {}",
                    message.to_lowercase().trim_end_matches('.')
                ),
            )
            .with_label("here");
            if message.contains("';'") || message.contains("terminate") {
                d = d.with_help("statements end with `;`");
            }
            d
        }
    }
}
