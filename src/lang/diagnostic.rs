//! Diagnostics: what the checker says about a program, in the manner of
//! rustc — a code, a message, a primary span, labels, help and, where the
//! repair is mechanical, a machine-applicable fix.
//!
//! The same value renders three ways: for a terminal
//! ([`render_human`]), as JSON for an LLM repair loop ([`to_json`]), and as
//! edits that [`crate::lang::fix`] applies.

use codespan_reporting::diagnostic as cs;
use codespan_reporting::files::SimpleFile;
use codespan_reporting::term::{self, termcolor::WriteColor};
use serde::Serialize;

use super::source::{SourceText, Span};

mod elide;

/// How serious a diagnostic is. Only errors make a program invalid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// The program is still accepted.
    Warning,
    /// The program is rejected.
    Error,
}

macro_rules! codes {
    ($($(#[$doc:meta])* $name:ident = $code:literal, $title:literal;)*) => {
        /// Every diagnostic code lingo emits. The numbers are stable: tests,
        /// LLM prompts and users' scripts match on them.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        #[non_exhaustive]
        pub enum Code {
            $($(#[$doc])* $name,)*
        }

        impl Code {
            /// All codes, in numeric order.
            pub const ALL: &'static [Code] = &[$(Code::$name,)*];

            /// The code as written in diagnostics, e.g. `E0204`.
            pub const fn as_str(self) -> &'static str {
                match self { $(Code::$name => $code,)* }
            }

            /// A short title, used in the code index.
            pub const fn title(self) -> &'static str {
                match self { $(Code::$name => $title,)* }
            }

            /// Parse `E0204` back into a code.
            pub fn from_code(s: &str) -> Option<Code> {
                match s { $($code => Some(Code::$name),)* _ => None }
            }
        }
    };
}

codes! {
    /// The answer contains no program.
    NoCode = "E0001", "no program in the answer";
    /// Several different programs in one answer.
    ConflictingPrograms = "E0002", "several conflicting programs";
    /// The source is too large, not UTF-8 or nested too deeply.
    SourceLimit = "E0003", "source exceeds a limit";
    /// A fenced code block is not closed.
    UnclosedFence = "E0004", "unclosed code block";
    /// The text does not parse as Rhai.
    Syntax = "E0100", "syntax error";
    /// `import numpy as np` and the like.
    PythonImport = "E0110", "Python import";
    /// `np.` / `math.` prefixes.
    PythonModulePrefix = "E0111", "Python module prefix";
    /// `None` instead of `()`.
    PythonNone = "E0112", "Python `None`";
    /// `True` / `False` instead of `true` / `false`.
    PythonBool = "E0113", "Python boolean literal";
    /// `#` comments instead of `//`.
    PythonComment = "E0114", "Python comment";
    /// `(a, b)` where a vector `[a, b]` is meant.
    PythonTuple = "E0115", "tuple instead of vector";
    /// A statement without its terminating `;`.
    MissingSemicolon = "E0116", "missing semicolon";
    /// `elif` instead of `else if`.
    PythonElif = "E0117", "Python `elif`";
    /// `and` / `or` / `not` instead of `&&` / `||` / `!`.
    PythonLogicOperator = "E0118", "Python logic operator";
    /// `'text'` instead of `"text"`.
    PythonQuote = "E0119", "single-quoted string";
    /// `def f():` instead of `fn f() { }`, or blocks marked by `:` and
    /// indentation.
    PythonDef = "E0120", "Python function definition or indented block";
    /// `v[0:3]`: a slice.
    PythonSlice = "E0121", "Python slice";
    /// A Python construct with no mechanical lingo translation.
    PythonConstruct = "E0122", "Python construct needing a person";
    /// A variable or input that does not exist.
    UnknownVariable = "E0200", "unknown variable";
    /// A function that neither lingo nor the schema declares.
    UnknownFunction = "E0201", "unknown function";
    /// Wrong number of arguments.
    WrongArity = "E0202", "wrong number of arguments";
    /// A value of the wrong type.
    TypeMismatch = "E0203", "mismatched types";
    /// An entity name outside the schema's set.
    UnknownEntity = "E0204", "unknown entity name";
    /// A constant index outside a vector.
    IndexOutOfRange = "E0205", "index out of range";
    /// The program returns a value of the wrong dimension or type.
    WrongOutput = "E0206", "wrong output type";
    /// No entry function.
    MissingEntry = "E0207", "missing entry function";
    /// A controller parameter that is not a schema input.
    UnknownInput = "E0208", "unknown input";
    /// A function that redefines a builtin or a schema function.
    RedefinedBuiltin = "E0209", "redefined builtin";
    /// A string where no entity name is expected.
    StringValue = "E0210", "string value";
    /// Object maps are not part of lingo.
    ObjectMap = "E0211", "object map";
    /// Closures and function pointers are not part of lingo.
    Closure = "E0212", "closure or function pointer";
    /// `this` is not part of lingo.
    ThisPointer = "E0213", "`this`";
    /// `print` / `debug` reach the host and are not allowed.
    PrintDebug = "E0214", "`print` or `debug`";
    /// `eval` is not allowed.
    Eval = "E0215", "`eval`";
    /// `import` is not allowed.
    Import = "E0216", "`import`";
    /// A construct lingo does not support (switch, try, ...).
    Unsupported = "E0217", "unsupported construct";
    /// A function defined twice.
    DuplicateFunction = "E0218", "function defined twice";
    /// A variable used before it is declared, or declared without a value.
    Uninitialised = "E0219", "uninitialised variable";
    /// A function calls itself, directly or through others.
    Recursion = "E0220", "recursion";
    /// `loop`, `while` and `do` can run forever.
    UnboundedLoop = "E0221", "unbounded loop";
    /// A `for` loop whose range is not a constant.
    NonConstantRange = "E0222", "non-constant range";
    /// Assignment to a constant or an input that cannot change.
    AssignToConstant = "E0223", "assignment to a constant";
    /// Top-level code where only functions may stand.
    TopLevelCode = "E0224", "code outside functions";
    /// A reward program that never calls `execute_plan`.
    NoExecutePlan = "E0230", "reward program never plans";
    /// `execute_plan` with a duration that is not positive.
    BadPlanDuration = "E0231", "non-positive plan duration";
    /// Arguments that must not both be set (or unset).
    ArgumentConstraint = "E0232", "argument constraint";
    /// A setter, reset or plan call used as a value.
    ApiCallAsValue = "E0234", "reward-API call used as a value";
    /// More plans, or more planned time, than the schema allows.
    PlanLimit = "E0233", "too many plans or too long a plan";
    /// The static operation bound exceeds the budget.
    OperationBound = "E0240", "operation bound exceeds the budget";
    /// A vector larger than lingo allows.
    VectorTooLarge = "E0241", "vector too large";
    /// A helper called with more distinct argument types than lingo types.
    TooManyInstances = "E0242", "helper typed too many ways";
    /// Most calls of a reward program are unknown to the schema.
    WrongSchema = "E0243", "program for another schema";
    /// A helper function no one calls.
    UnusedFunction = "W0300", "unused function";
    /// An argument is set to a value outside its documented range.
    ValueOutOfRange = "W0301", "value outside documented range";
    /// A fenced block was chosen among several.
    ChosenBlock = "W0302", "program block chosen";
}

impl std::fmt::Display for Code {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl Serialize for Code {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

/// Whether a fix can be applied without a person looking at it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Applicability {
    /// `lingo fix` applies it.
    MachineApplicable,
    /// Probably right, but shown only.
    MaybeIncorrect,
}

/// One text replacement.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Edit {
    /// What to replace (empty to insert).
    pub span: Span,
    /// What to put there.
    pub replacement: String,
}

/// A suggested repair: one or more edits that belong together.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Fix {
    /// What the fix does, e.g. "replace `None` with `()`".
    pub message: String,
    /// The edits, non-overlapping.
    pub edits: Vec<Edit>,
    /// Whether `lingo fix` may apply it.
    pub applicability: Applicability,
}

/// A secondary label.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Label {
    /// Where.
    pub span: Span,
    /// What to say there.
    pub message: String,
}

/// One finding about a program.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Diagnostic {
    /// Stable code.
    pub code: Code,
    /// Error or warning.
    pub severity: Severity,
    /// One line, lower case, no full stop, as rustc writes them.
    pub message: String,
    /// The primary span.
    pub span: Span,
    /// Text under the primary span.
    pub label: String,
    /// Further spans.
    pub labels: Vec<Label>,
    /// `= note:` lines.
    pub notes: Vec<String>,
    /// `= help:` lines.
    pub help: Vec<String>,
    /// Suggested repairs.
    pub fixes: Vec<Fix>,
}

impl Diagnostic {
    /// An error with `code` at `span`.
    pub fn error(code: Code, span: Span, message: impl Into<String>) -> Self {
        Self {
            code,
            severity: Severity::Error,
            message: message.into(),
            span,
            label: String::new(),
            labels: Vec::new(),
            notes: Vec::new(),
            help: Vec::new(),
            fixes: Vec::new(),
        }
    }

    /// A warning with `code` at `span`.
    pub fn warning(code: Code, span: Span, message: impl Into<String>) -> Self {
        Self {
            severity: Severity::Warning,
            ..Self::error(code, span, message)
        }
    }

    /// Set the primary label.
    pub fn with_label(mut self, label: impl Into<String>) -> Self {
        self.label = label.into();
        self
    }

    /// Add a secondary label.
    pub fn with_secondary(mut self, span: Span, message: impl Into<String>) -> Self {
        self.labels.push(Label {
            span,
            message: message.into(),
        });
        self
    }

    /// Add a note.
    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.notes.push(note.into());
        self
    }

    /// Add a help line.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help.push(help.into());
        self
    }

    /// Add a machine-applicable fix replacing `span` with `replacement`.
    pub fn with_fix(
        self,
        message: impl Into<String>,
        span: Span,
        replacement: impl Into<String>,
    ) -> Self {
        self.with_fix_edits(
            message,
            vec![Edit {
                span,
                replacement: replacement.into(),
            }],
            Applicability::MachineApplicable,
        )
    }

    /// Add a fix made of several edits.
    pub fn with_fix_edits(
        mut self,
        message: impl Into<String>,
        edits: Vec<Edit>,
        applicability: Applicability,
    ) -> Self {
        self.fixes.push(Fix {
            message: message.into(),
            edits,
            applicability,
        });
        self
    }

    /// Whether this diagnostic rejects the program.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// The same diagnostic with every span moved right by `by` bytes.
    pub fn shifted(self, by: usize) -> Self {
        self.map_spans(|s| s.shifted(by))
    }

    /// The same diagnostic with `f` applied to every span (its labels' and
    /// its fixes' too): to report it against another text.
    pub fn map_spans(mut self, f: impl Fn(Span) -> Span) -> Self {
        self.span = f(self.span);
        for label in &mut self.labels {
            label.span = f(label.span);
        }
        for fix in &mut self.fixes {
            for edit in &mut fix.edits {
                edit.span = f(edit.span);
            }
        }
        self
    }
}

/// Most edits of one fix listed under a diagnostic.
const MAX_LISTED_EDITS: usize = 4;

/// Render diagnostics as rustc does, against the file they point into.
///
/// ```
/// use lingo::lang::{diagnostic::{Code, Diagnostic, render_human}, source::Span};
/// let d = Diagnostic::error(Code::PythonNone, Span::new(8, 12), "`None` is not a lingo value")
///     .with_label("write `()` for \"not set\"");
/// let mut out = Vec::new();
/// render_human(&mut out, "answer.md", "let x = None;", &[d], false).unwrap();
/// let text = String::from_utf8(out).unwrap();
/// assert!(text.contains("error[E0112]"));
/// assert!(text.contains("answer.md:1:9"));
/// ```
pub fn render_human(
    out: &mut dyn std::io::Write,
    file_name: &str,
    text: &str,
    diagnostics: &[Diagnostic],
    color: bool,
) -> std::io::Result<()> {
    let file = SimpleFile::new(file_name, text);
    let config = term::Config::default();
    let shown = &diagnostics[..diagnostics.len().min(MAX_RENDERED)];
    let emit_all = |target: &mut dyn WriteColor| -> std::io::Result<()> {
        for diagnostic in shown {
            let result = match elide::Elided::new(file_name, text, diagnostic) {
                Some((elided, d)) => {
                    term::emit(target, &config, &elided, &to_codespan(&d, elided.text()))
                }
                None => term::emit(target, &config, &file, &to_codespan(diagnostic, text)),
            };
            result.map_err(std::io::Error::other)?;
        }
        if diagnostics.len() > shown.len() {
            let rest = diagnostics.len() - shown.len();
            let errors = diagnostics[shown.len()..]
                .iter()
                .filter(|d| d.is_error())
                .count();
            writeln!(
                target,
                "note: {rest} more diagnostic(s) not shown ({errors} error(s)); `--format json` lists them all"
            )?;
        }
        Ok(())
    };
    let bytes = if color {
        let mut ansi = term::termcolor::Ansi::new(Vec::new());
        emit_all(&mut ansi)?;
        ansi.into_inner()
    } else {
        let mut plain = term::termcolor::NoColor::new(Vec::new());
        emit_all(&mut plain)?;
        plain.into_inner()
    };
    out.write_all(&bytes)
}

/// Most diagnostics [`render_human`] prints: a person reads the first few,
/// and a one-line file of thousands of bad calls once printed 481 MB.
pub const MAX_RENDERED: usize = 50;

fn to_codespan(d: &Diagnostic, text: &str) -> cs::Diagnostic<()> {
    let len = text.len();
    let clamp = |s: Span| s.start.min(len)..s.end.min(len).max(s.start.min(len));
    let base = match d.severity {
        Severity::Error => cs::Diagnostic::error(),
        Severity::Warning => cs::Diagnostic::warning(),
    };
    let mut labels = vec![cs::Label::primary((), clamp(d.span)).with_message(&d.label)];
    labels.extend(
        d.labels
            .iter()
            .map(|l| cs::Label::secondary((), clamp(l.span)).with_message(&l.message)),
    );
    let mut notes: Vec<String> = d.notes.iter().map(|n| format!("note: {n}")).collect();
    notes.extend(d.help.iter().map(|h| format!("help: {h}")));
    for fix in &d.fixes {
        let edits: Vec<String> = fix
            .edits
            .iter()
            .map(|e| {
                if e.replacement.is_empty() {
                    let removed = text
                        .get(e.span.range())
                        .unwrap_or("")
                        .trim_end_matches('\n');
                    format!("remove `{removed}`")
                } else {
                    format!("`{}`", e.replacement.trim_end_matches('\n'))
                }
            })
            .collect();
        let kind = match fix.applicability {
            Applicability::MachineApplicable => "fix",
            Applicability::MaybeIncorrect => "suggestion",
        };
        // A fix of many edits (a Python block translated whole) is named,
        // not listed: its pieces mean nothing out of place.
        if edits.len() > MAX_LISTED_EDITS {
            notes.push(format!(
                "{kind}: {} ({} edits; `lingo fix` applies them)",
                fix.message,
                edits.len()
            ));
        } else {
            notes.push(format!("{kind}: {} — {}", fix.message, edits.join(", ")));
        }
    }
    base.with_code(d.code.as_str())
        .with_message(&d.message)
        .with_labels(labels)
        .with_notes(notes)
}

/// A diagnostic as the JSON the repair loop sends back to a model: spans
/// also as 1-based line/column so a model need not count bytes.
#[derive(Serialize)]
struct JsonDiagnostic<'a> {
    code: Code,
    title: &'static str,
    severity: Severity,
    message: &'a str,
    line: usize,
    column: usize,
    end_line: usize,
    end_column: usize,
    snippet: &'a str,
    label: &'a str,
    labels: Vec<JsonLabel<'a>>,
    notes: &'a [String],
    help: &'a [String],
    fixes: &'a [Fix],
}

#[derive(Serialize)]
struct JsonLabel<'a> {
    line: usize,
    column: usize,
    message: &'a str,
}

/// Diagnostics as a JSON array value.
pub fn to_json(text: &str, diagnostics: &[Diagnostic]) -> serde_json::Value {
    let src = SourceText::new(text);
    let items: Vec<_> = diagnostics
        .iter()
        .map(|d| {
            let (line, column) = src.line_col(d.span.start);
            let (end_line, end_column) = src.line_col(d.span.end);
            JsonDiagnostic {
                code: d.code,
                title: d.code.title(),
                severity: d.severity,
                message: &d.message,
                line,
                column,
                end_line,
                end_column,
                snippet: src.slice(d.span),
                label: &d.label,
                labels: d
                    .labels
                    .iter()
                    .map(|l| {
                        let (line, column) = src.line_col(l.span.start);
                        JsonLabel {
                            line,
                            column,
                            message: &l.message,
                        }
                    })
                    .collect(),
                notes: &d.notes,
                help: &d.help,
                fixes: &d.fixes,
            }
        })
        .collect();
    serde_json::to_value(items).unwrap_or(serde_json::Value::Null)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_unique_and_parse_back() {
        let mut seen = std::collections::HashSet::new();
        for &code in Code::ALL {
            assert!(seen.insert(code.as_str()), "{code} twice");
            assert_eq!(Code::from_code(code.as_str()), Some(code));
        }
    }
}
