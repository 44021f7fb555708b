//! Python habits that LLMs write into lingo programs, found on tokens
//! before parsing so each gets its own diagnostic and a mechanical fix
//! instead of one confusing syntax error.

use super::builtins::{self, ALIASES};
use super::diagnostic::{Applicability, Code, Diagnostic, Edit};
use super::lexer::{TokKind, Token};
use super::source::Span;

/// Keywords after which `(` opens a group rather than a call's arguments.
const NON_CALL_KEYWORDS: [&str; 11] = [
    "return", "in", "if", "else", "let", "const", "and", "or", "not", "elif", "while",
];

/// Words that cannot end a statement, so no `;` is missing after them.
const NO_SEMICOLON_AFTER: [&str; 12] = [
    "else", "let", "const", "fn", "if", "for", "in", "return", "and", "or", "not", "elif",
];

/// Words that continue the previous line's expression.
const CONTINUATIONS: [&str; 4] = ["else", "and", "or", "in"];

/// Every Python habit in `text` (the checker lints the tokens it lexed
/// once, with [`lint_tokens`]).
#[cfg(test)]
fn lint(text: &str) -> Vec<Diagnostic> {
    lint_tokens(text, &super::lexer::lex(text))
}

/// [`lint`] on `text` already split into tokens.
pub(crate) fn lint_tokens(text: &str, all: &[Token]) -> Vec<Diagnostic> {
    // A program written with Python's indented blocks is translated as a
    // whole first; the habits below are found on the translation.
    if let Some(translation) = super::python_blocks::translate(text, all) {
        return translation;
    }
    let code: Vec<Token> = all
        .iter()
        .copied()
        .filter(|t| t.kind != TokKind::Comment && t.kind != TokKind::HashComment)
        .collect();
    let s = |t: &Token| &text[t.span.range()];
    let mut out = Vec::new();

    for t in all.iter().filter(|t| t.kind == TokKind::HashComment) {
        if t.span.start == 0 && text.starts_with("#!") {
            continue; // a shebang, which Rhai accepts
        }
        out.push(
            Diagnostic::error(
                Code::PythonComment,
                Span::new(t.span.start, t.span.start + 1),
                "`#` does not start a comment in lingo",
            )
            .with_label("Python comment")
            .with_fix(
                "write `//` for a comment",
                Span::new(t.span.start, t.span.start + 1),
                "//",
            ),
        );
    }

    let parens = match_parens(&code, text);
    let first_on_line = |i: usize| i == 0 || code[i - 1].line != code[i].line;
    let mut i = 0;
    while i < code.len() {
        let t = code[i];
        let word = s(&t);
        match (t.kind, word) {
            (TokKind::Ident, "import" | "from") if first_on_line(i) => {
                let line_tokens: Vec<&Token> =
                    code[i..].iter().take_while(|u| u.line == t.line).collect();
                let is_import = word == "import" || line_tokens.iter().any(|u| s(u) == "import");
                if is_import {
                    let rhai_style = line_tokens.iter().any(|u| u.kind == TokKind::Str);
                    let end = line_tokens.last().map_or(t.span.end, |u| u.span.end);
                    let line_span = whole_line(text, Span::new(t.span.start, end));
                    let (code_, msg) = if rhai_style {
                        (Code::Import, "`import` is not available in lingo")
                    } else {
                        (
                            Code::PythonImport,
                            "Python imports have no meaning in lingo",
                        )
                    };
                    out.push(
                        Diagnostic::error(code_, Span::new(t.span.start, end), msg)
                            .with_label("programs cannot load modules")
                            .with_help("lingo's builtins (norm, clip, dot, ...) need no import")
                            .with_fix("remove the import", line_span, ""),
                    );
                    i += line_tokens.len();
                    continue;
                }
            }
            (TokKind::Ident, "def") if first_on_line(i) => out.push(
                Diagnostic::error(
                    Code::PythonDef,
                    t.span,
                    "`def` is Python; lingo functions are written `fn name(args) { ... }`",
                )
                .with_label("Python function definition")
                .with_help(
                    "write `fn controller(gripper_position, ...) { ... }` with braces and no colon",
                ),
            ),
            (TokKind::Ident, "np" | "numpy" | "math")
                if code.get(i + 1).is_some_and(|d| s(d) == ".")
                    && code.get(i + 2).is_some_and(|n| n.kind == TokKind::Ident) =>
            {
                let mut j = i + 2;
                while code.get(j + 1).is_some_and(|d| s(d) == ".")
                    && code.get(j + 2).is_some_and(|n| n.kind == TokKind::Ident)
                {
                    j += 2;
                }
                let chain = Span::new(t.span.start, code[j].span.end);
                out.push(module_prefix(&text[chain.range()], s(&code[j]), chain));
                i = j + 1;
                continue;
            }
            // `let x = None;`: the checker fixes it to the zero of the
            // type `x` is later assigned, which `()` is not.
            (TokKind::Ident, "None")
                if i >= 3
                    && s(&code[i - 3]) == "let"
                    && code[i - 2].kind == TokKind::Ident
                    && s(&code[i - 1]) == "="
                    && code
                        .get(i + 1)
                        .is_none_or(|n| s(n) == ";" || n.line != t.line) => {}
            (TokKind::Ident, "None") => out.push(
                Diagnostic::error(
                    Code::PythonNone,
                    t.span,
                    "`None` is Python; lingo writes `()` for \"not set\"",
                )
                .with_label("Python `None`")
                .with_fix("replace `None` with `()`", t.span, "()"),
            ),
            (TokKind::Ident, "True" | "False") => {
                let lower = if word == "True" { "true" } else { "false" };
                out.push(
                    Diagnostic::error(
                        Code::PythonBool,
                        t.span,
                        format!("`{word}` is Python; lingo writes `{lower}`"),
                    )
                    .with_label("Python boolean")
                    .with_fix(format!("replace with `{lower}`"), t.span, lower),
                );
            }
            (TokKind::Ident, "elif") => out.push(
                Diagnostic::error(
                    Code::PythonElif,
                    t.span,
                    "`elif` is Python; lingo writes `else if`",
                )
                .with_label("Python `elif`")
                .with_fix("replace with `else if`", t.span, "else if"),
            ),
            (TokKind::Ident, "and" | "or" | "not") => {
                let op = match word {
                    "and" => "&&",
                    "or" => "||",
                    _ => "!",
                };
                out.push(
                    Diagnostic::error(
                        Code::PythonLogicOperator,
                        t.span,
                        format!("`{word}` is Python; lingo writes `{op}`"),
                    )
                    .with_label("Python logic operator")
                    .with_fix(format!("replace with `{op}`"), t.span, op),
                );
            }
            (TokKind::SingleQuoted, _) if word.chars().count() != 3 => {
                let inner = word.trim_start_matches('\'').trim_end_matches('\'');
                let fixed = format!("\"{}\"", inner.replace('"', "\\\""));
                out.push(
                    Diagnostic::error(
                        Code::PythonQuote,
                        t.span,
                        "strings are written in double quotes",
                    )
                    .with_label("single quotes make a character in Rhai")
                    .with_fix("use double quotes", t.span, fixed),
                );
            }
            (TokKind::Punct, "(") => {
                let prev = i.checked_sub(1).map(|p| code[p]);
                let is_call = prev.is_some_and(|p| {
                    (p.kind == TokKind::Ident && !NON_CALL_KEYWORDS.contains(&s(&p)))
                        || matches!(s(&p), ")" | "]")
                });
                if !is_call {
                    if let Some((close, has_comma)) = parens[i] {
                        if has_comma {
                            let span = Span::new(t.span.start, code[close].span.end);
                            out.push(
                                Diagnostic::error(
                                    Code::PythonTuple,
                                    span,
                                    "tuples are not lingo values; a vector is written `[a, b]`",
                                )
                                .with_label("Python tuple")
                                .with_fix_edits(
                                    "write a vector with brackets",
                                    vec![
                                        Edit {
                                            span: t.span,
                                            replacement: "[".into(),
                                        },
                                        Edit {
                                            span: code[close].span,
                                            replacement: "]".into(),
                                        },
                                    ],
                                    Applicability::MachineApplicable,
                                ),
                            );
                        }
                    }
                }
            }
            _ => {}
        }
        i += 1;
    }
    out.extend(super::python_exprs::lint(text, &code));
    let imports: Vec<Span> = out
        .iter()
        .filter(|d| matches!(d.code, Code::PythonImport | Code::Import))
        .map(|d| d.span)
        .collect();
    out.extend(
        missing_semicolons(text, &code)
            .into_iter()
            .filter(|d| !imports.iter().any(|i| i.overlaps(d.span))),
    );
    out.sort_by_key(|d| (d.span.start, d.code));
    out
}

fn module_prefix(chain_text: &str, last: &str, chain: Span) -> Diagnostic {
    let base = Diagnostic::error(
        Code::PythonModulePrefix,
        chain,
        format!("`{chain_text}` is Python; lingo has no modules"),
    )
    .with_label("Python module prefix");
    let (replacement, what) = match last {
        "pi" => ("PI".to_string(), "the constant `PI`".to_string()),
        "array" | "asarray" => (String::new(), "a plain vector literal".to_string()),
        _ => {
            let alias = ALIASES.iter().find(|(a, _)| *a == last).map(|(_, b)| *b);
            match alias.or_else(|| builtins::lookup(last).map(|_| last)) {
                Some(name) => (name.to_string(), format!("the builtin `{name}`")),
                None => {
                    return base.with_help(format!(
                        "lingo has no `{last}`; the builtins are listed by `lingo schema NAME --format md`"
                    ))
                }
            }
        }
    };
    base.with_fix(format!("use {what}"), chain, replacement)
}

/// For each `(` token, the index of its matching `)` and whether a comma
/// stands directly inside; one pass with a stack, so deeply nested input
/// stays linear.
fn match_parens(code: &[Token], text: &str) -> Vec<Option<(usize, bool)>> {
    let mut out = vec![None; code.len()];
    let mut stack: Vec<(usize, bool, bool)> = Vec::new(); // (token, is paren, comma seen)
    for (j, t) in code.iter().enumerate() {
        match &text[t.span.range()] {
            "(" => stack.push((j, true, false)),
            "[" | "{" | "#{" => stack.push((j, false, false)),
            "," => {
                if let Some(top) = stack.last_mut() {
                    top.2 = true;
                }
            }
            close @ (")" | "]" | "}") => {
                if let Some((open, is_paren, comma)) = stack.pop() {
                    if is_paren && close == ")" {
                        out[open] = Some((j, comma));
                    }
                }
            }
            _ => {}
        }
    }
    out
}

fn missing_semicolons(text: &str, code: &[Token]) -> Vec<Diagnostic> {
    let s = |t: &Token| &text[t.span.range()];
    let mut out = Vec::new();
    let mut depth = 0i32;
    for (k, t) in code.iter().enumerate() {
        match s(t) {
            "(" | "[" => depth += 1,
            ")" | "]" => depth -= 1,
            _ => {}
        }
        let Some(next) = code.get(k + 1) else { break };
        if depth != 0
            || next.line == t.line
            || next.kind != TokKind::Ident
            || CONTINUATIONS.contains(&s(next))
        {
            continue;
        }
        let ends_expression = match t.kind {
            TokKind::Number | TokKind::Str => true,
            TokKind::Ident => !NO_SEMICOLON_AFTER.contains(&s(t)),
            TokKind::Punct => matches!(s(t), ")" | "]"),
            _ => false,
        };
        if ends_expression {
            let at = Span::point(t.span.end);
            out.push(
                Diagnostic::error(
                    Code::MissingSemicolon,
                    t.span,
                    "expected `;` after this statement",
                )
                .with_label("the statement ends here")
                .with_help("every statement except the last expression of a block ends with `;`")
                .with_fix("add `;`", at, ";"),
            );
        }
    }
    out
}

/// Extend a span to cover its whole line, newline included.
fn whole_line(text: &str, span: Span) -> Span {
    let start = text[..span.start].rfind('\n').map_or(0, |i| i + 1);
    let end = text[span.end..]
        .find('\n')
        .map_or(text.len(), |i| span.end + i + 1);
    Span::new(start, end)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn codes(text: &str) -> Vec<&'static str> {
        lint(text).iter().map(|d| d.code.as_str()).collect()
    }

    #[test]
    fn finds_each_habit() {
        assert_eq!(codes("import numpy as np\nlet x = 1;"), ["E0110"]);
        assert_eq!(codes("let d = np.linalg.norm(v);"), ["E0111"]);
        assert_eq!(codes("f(None, True);"), ["E0112", "E0113"]);
        assert_eq!(codes("# hi\nlet x = 1;"), ["E0114"]);
        assert_eq!(codes("f((0.5, 0.0));"), ["E0115"]);
        assert_eq!(codes("reset_reward()\nexecute_plan(2)"), ["E0116"]);
        assert_eq!(codes("if a { } elif b { }"), ["E0117"]);
        assert_eq!(codes("if a and not b { }"), ["E0118", "E0118"]);
        assert_eq!(codes("f('palm');"), ["E0119"]);
    }

    #[test]
    fn leaves_lingo_alone() {
        let ok = "fn controller(a, b) {\n  let v = [a, b];\n  if a > b && !(a < 0.0) {\n    v.x = (a + b) * 2.0;\n  }\n  f(a, (b))\n}\n";
        assert!(lint(ok).is_empty(), "{:?}", lint(ok));
    }
}
