//! Python's indentation-structured blocks translated into lingo's braces.
//!
//! An LLM asked for lingo often answers in Python: `def controller(...):`,
//! `if …:` / `elif …:` / `else:` and `for i in range(n):` bodies marked by
//! indentation, and `x = …` introducing a local. Fixing those one token at
//! a time leaves a program half Python, half lingo, that fails with a bare
//! syntax error. This pass rewrites the structure as a whole, as one fix of
//! many small edits (so what the checker says afterwards still points at
//! the lines the model wrote):
//!
//! - a header's `:` becomes ` {`, and a `}` closes the block where the
//!   indentation falls back (a one-line `if c: x = 1` is a header and a
//!   body one level in); `elif`/`else` continue the chain as
//!   `} else if … {` / `} else {`;
//! - `def name(a: T, b=1):` becomes `fn name(a, b) {`;
//! - `for i in range(a, b):` becomes `for i in a..b {`;
//! - every simple statement ends with `;`, `pass` disappears, a docstring
//!   becomes a comment;
//! - the first assignment of a name in a function becomes `let`. A name
//!   first assigned inside a block (Python's `target` set in every branch
//!   of an `if` and used after it) is declared before the statement that
//!   holds that block as `let target = ();`, which the checker then fixes
//!   to the zero of the type the branch assigns.
//!
//! Expression-level habits (`np.`, `and`, `True`, slices, `#` comments)
//! are left to the lints that follow, in the next fix round.

use std::collections::{HashMap, HashSet};

use super::diagnostic::{Applicability, Code, Diagnostic, Edit};
use super::lexer::{TokKind, Token};
use super::source::Span;

/// Words that open a Python block when their line ends with `:`.
const HEADERS: [&str; 11] = [
    "def", "if", "elif", "else", "for", "while", "try", "except", "finally", "with", "class",
];

/// One statement or header: physical lines joined while brackets are open.
struct Line {
    /// Indentation width (a tab counts as 8 columns, as in Python).
    indent: usize,
    /// The leading whitespace as written, to indent inserted lines alike.
    indent_text: String,
    /// Indices into the code tokens, inclusive.
    first: usize,
    last: usize,
}

/// An open block: the indentation of its header.
struct Open {
    indent: usize,
    indent_text: String,
    /// Whether the header was `def`: a new scope of names.
    is_def: bool,
}

/// The translation of `text` as one diagnostic with one fix, when it is
/// written with Python's indented blocks; `None` otherwise.
pub(crate) fn translate(text: &str, all: &[Token]) -> Option<Vec<Diagnostic>> {
    let docstrings = triple_quoted(text);
    // The lexer splits `"""` into strings that may run past the
    // docstring's end: any token touching one is part of it.
    let inside_docstring = |t: &Token| {
        let k = docstrings.partition_point(|d| d.outer.end <= t.span.start);
        docstrings
            .get(k)
            .is_some_and(|d| d.outer.start < t.span.end)
    };
    let code: Vec<Token> = all
        .iter()
        .copied()
        .filter(|t| t.kind != TokKind::Comment && t.kind != TokKind::HashComment)
        .filter(|t| !inside_docstring(t))
        .collect();
    // A program already in braces (every lingo program, and one that only
    // misspells a header) is left to the token lints, before any work.
    if code.iter().any(|t| &text[t.span.range()] == "{") {
        return None;
    }
    let s = |i: usize| &text[code[i].span.range()];
    let lines = split_inline_bodies(text, &code, logical_lines(text, &code));
    let is_header = |l: &Line| HEADERS.contains(&s(l.first)) && s(l.last) == ":";
    let first_header = lines.iter().find(|l| is_header(l))?;

    // The end of the last token starting on each physical line.
    let mut line_ends = vec![0usize; all.last().map_or(0, |t| t.line) + 1];
    for t in all {
        line_ends[t.line] = line_ends[t.line].max(t.span.end);
    }
    let mut edits: Vec<Edit> = Vec::new();
    let mut edit = |start: usize, end: usize, replacement: String| {
        edits.push(Edit {
            span: Span::new(start, end),
            replacement,
        });
    };
    for d in &docstrings {
        let inner = text[d.inner.range()].replace("*/", "* /");
        edit(d.outer.start, d.outer.end, format!("/*{inner}*/"));
    }

    // Pass 1: block depth of each line within its scope, and the line at
    // depth 0 that holds it (where a hoisted `let` goes).
    let mut stack: Vec<Open> = Vec::new();
    let mut scope_of = Vec::with_capacity(lines.len());
    let mut depth_of = Vec::with_capacity(lines.len());
    let mut holder_of = Vec::with_capacity(lines.len());
    let mut scope = 0usize;
    let mut holder = 0usize;
    for (k, line) in lines.iter().enumerate() {
        while stack.last().is_some_and(|o| o.indent >= line.indent) {
            stack.pop();
        }
        let def_at = stack.iter().rposition(|o| o.is_def);
        let depth = stack.len() - def_at.map_or(0, |d| d + 1);
        if s(line.first) == "def" && is_header(line) {
            scope = k + 1;
        } else if def_at.is_none() && stack.is_empty() {
            scope = 0;
        }
        // An `elif`/`else` belongs to the `if` that opened the chain.
        let continues_chain = matches!(s(line.first), "elif" | "else" | "except" | "finally");
        if depth == 0 && !continues_chain {
            holder = k;
        }
        scope_of.push(scope);
        depth_of.push(depth);
        holder_of.push(holder);
        if is_header(line) {
            stack.push(Open {
                indent: line.indent,
                indent_text: line.indent_text.clone(),
                is_def: s(line.first) == "def",
            });
        }
    }

    // Names each scope declares: parameters, and the first assignment.
    let mut declared: HashMap<usize, HashSet<String>> = HashMap::new();
    let mut hoisted: HashMap<usize, Vec<String>> = HashMap::new();
    let mut needs_person: Vec<Diagnostic> = Vec::new();

    // Pass 2: the edits.
    let mut stack: Vec<Open> = Vec::new();
    let mut last_end = 0usize;
    for (k, line) in lines.iter().enumerate() {
        let first_word = s(line.first);
        let chains = matches!(first_word, "elif" | "else" | "except" | "finally");
        let mut closed_into_chain = false;
        while stack.last().is_some_and(|o| o.indent >= line.indent) {
            let open = stack.pop().expect("checked");
            let continues = chains
                && open.indent == line.indent
                && stack.last().is_none_or(|o| o.indent < line.indent);
            if continues {
                closed_into_chain = true;
            } else {
                edit(last_end, last_end, format!("\n{}}}", open.indent_text));
            }
        }
        let start = code[line.first].span.start;
        let end = code[line.last].span.end;
        if closed_into_chain {
            edit(start, start, "} ".into());
        }
        let names = declared.entry(scope_of[k]).or_default();
        if is_header(line) {
            let colon = code[line.last].span;
            match first_word {
                "def" => {
                    let (header, params) = def_header(text, &code, line);
                    names.extend(params);
                    edit(start, end, header);
                }
                "elif" => {
                    edit(
                        code[line.first].span.start,
                        code[line.first].span.end,
                        "else if".into(),
                    );
                    edit(colon.start, colon.end, " {".into());
                }
                "for" => {
                    if let Some((range, bounds)) = range_call(text, &code, line) {
                        edit(range.start, range.end, bounds);
                    }
                    edit(colon.start, colon.end, " {".into());
                }
                "try" | "except" | "finally" | "with" | "class" => {
                    needs_person.push(construct(
                        code[line.first].span.to(colon),
                        &format!("Python's `{first_word}` block"),
                        "a controller is one function of its inputs; write the steps it takes directly",
                    ));
                    edit(colon.start, colon.end, " {".into());
                }
                _ => edit(colon.start, colon.end, " {".into()),
            }
            stack.push(Open {
                indent: line.indent,
                indent_text: line.indent_text.clone(),
                is_def: first_word == "def",
            });
        } else if first_word == "pass" && line.first == line.last {
            edit(start, end, String::new());
        } else {
            if let Some((name, annotation)) = assigned_name(text, &code, line) {
                if !names.contains(&name) {
                    names.insert(name.clone());
                    if depth_of[k] == 0 {
                        edit(start, start, "let ".into());
                    } else {
                        hoisted.entry(holder_of[k]).or_default().push(name);
                    }
                }
                if let Some(a) = annotation {
                    edit(a.start, a.end, String::new());
                }
            }
            if s(line.last) != ";" && !matches!(first_word, "import" | "from") {
                edit(end, end, ";".into());
            }
        }
        // A block closes after the comment that ends its last line.
        last_end = line_ends[code[line.last].line].max(end);
    }
    for open in stack.iter().rev() {
        edit(last_end, last_end, format!("\n{}}}", open.indent_text));
    }
    for (holder, names) in hoisted {
        let line = &lines[holder];
        let at = code[line.first].span.start;
        let lets: String = names
            .iter()
            .map(|n| format!("let {n} = ();\n{}", line.indent_text))
            .collect();
        edits.push(Edit {
            span: Span::new(at, at),
            replacement: lets,
        });
    }

    let at = code[first_header.first].span;
    let d = Diagnostic::error(
        Code::PythonDef,
        at,
        "this is Python: blocks are marked by `:` and indentation",
    )
    .with_label("a Python block")
    .with_help("lingo writes `fn name(args) { ... }`, `if c { ... } else { ... }` and `for i in 0..N { ... }`")
    .with_fix_edits(
        "translate the blocks into braces, `x = ...` into `let`, and end statements with `;`",
        coalesce(edits),
        Applicability::MachineApplicable,
    );
    // What the translation cannot carry over is reported beside it, so a
    // fix round that translates is never counted as making things worse.
    let exprs = super::python_exprs::lint(text, &code)
        .into_iter()
        .filter(|d| d.fixes.is_empty());
    Some(
        std::iter::once(d)
            .chain(needs_person)
            .chain(exprs)
            .collect(),
    )
}

/// An error for a construct with no mechanical translation.
pub(crate) fn construct(span: Span, what: &str, help: &str) -> Diagnostic {
    Diagnostic::error(
        Code::PythonConstruct,
        span,
        format!("{what} has no lingo form and needs a person"),
    )
    .with_label("Python")
    .with_help(help.to_string())
}

/// A triple-quoted string: all of it, and its text inside the quotes.
struct Docstring {
    outer: Span,
    inner: Span,
}

/// Every `"""…"""` and `'''…'''`, in order (an unclosed one runs to the end).
fn triple_quoted(text: &str) -> Vec<Docstring> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut at = 0;
    while let Some(open) = text[at..].find(['"', '\'']).map(|i| at + i) {
        let quote: &[u8] = if bytes[open..].starts_with(b"\"\"\"") {
            b"\"\"\""
        } else if bytes[open..].starts_with(b"'''") {
            b"'''"
        } else {
            at = open + 1;
            continue;
        };
        let body = open + 3;
        let (inner_end, end) = match bytes[body..].windows(3).position(|w| w == quote) {
            Some(i) => (body + i, body + i + 3),
            None => (text.len(), text.len()),
        };
        out.push(Docstring {
            outer: Span::new(open, end),
            inner: Span::new(body, inner_end),
        });
        at = end;
    }
    out
}

fn logical_lines(text: &str, code: &[Token]) -> Vec<Line> {
    let mut lines = Vec::new();
    let mut i = 0;
    while i < code.len() {
        let first = i;
        let mut depth = 0i32;
        let mut last = i;
        while i < code.len() {
            match &text[code[i].span.range()] {
                "(" | "[" | "{" => depth += 1,
                ")" | "]" | "}" => depth -= 1,
                _ => {}
            }
            last = i;
            i += 1;
            if i >= code.len() {
                break;
            }
            if code[i].line != code[last].line && depth <= 0 {
                // A line ending in `\` continues on the next.
                let between = &text[code[last].span.end..code[i].span.start];
                let continued = between.split('\n').next().is_some_and(|r| r.trim() == "\\");
                if !continued {
                    break;
                }
            }
        }
        let line_start = text[..code[first].span.start]
            .rfind('\n')
            .map_or(0, |p| p + 1);
        let indent_text = text[line_start..code[first].span.start].to_string();
        let indent = indent_text
            .chars()
            .fold(0, |w, c| if c == '\t' { (w / 8 + 1) * 8 } else { w + 1 });
        lines.push(Line {
            indent,
            indent_text,
            first,
            last,
        });
    }
    lines
}

/// `if c: x = 1` as two lines, the header and its body one level in, so
/// the one-line form is translated as the indented one is.
fn split_inline_bodies(text: &str, code: &[Token], lines: Vec<Line>) -> Vec<Line> {
    let s = |i: usize| &text[code[i].span.range()];
    let mut out = Vec::with_capacity(lines.len());
    for line in lines {
        let opens = matches!(s(line.first), "if" | "elif" | "else" | "for" | "while");
        let mut depth = 0i32;
        let colon = (line.first..line.last).find(|&i| {
            match s(i) {
                "(" | "[" | "{" => depth += 1,
                ")" | "]" | "}" => depth -= 1,
                _ => {}
            }
            depth == 0 && s(i) == ":"
        });
        match colon.filter(|_| opens) {
            Some(c) => {
                out.push(Line {
                    indent: line.indent,
                    indent_text: line.indent_text.clone(),
                    first: line.first,
                    last: c,
                });
                out.push(Line {
                    indent: line.indent + 1,
                    indent_text: format!("{}    ", line.indent_text),
                    first: c + 1,
                    last: line.last,
                });
            }
            None => out.push(line),
        }
    }
    out
}

/// `def name(a: T, b=1) -> R:` as `fn name(a, b) {`, and the parameters.
fn def_header(text: &str, code: &[Token], line: &Line) -> (String, Vec<String>) {
    let s = |i: usize| &text[code[i].span.range()];
    let name = if line.first < line.last {
        s(line.first + 1)
    } else {
        "controller"
    };
    let mut params = Vec::new();
    let mut depth = 0;
    let mut expect_name = true;
    for t in code.iter().take(line.last).skip(line.first + 2) {
        match &text[t.span.range()] {
            w @ ("(" | "[") => {
                depth += 1;
                if depth == 1 && w == "(" {
                    expect_name = true;
                }
            }
            ")" | "]" => depth -= 1,
            "," if depth == 1 => expect_name = true,
            w if depth == 1 && expect_name && t.kind == TokKind::Ident => {
                if w != "self" {
                    params.push(w.to_string());
                }
                expect_name = false;
            }
            _ => {}
        }
    }
    (format!("fn {name}({}) {{", params.join(", ")), params)
}

/// `range(n)` / `range(a, b)` in a `for` header, and its lingo range.
fn range_call(text: &str, code: &[Token], line: &Line) -> Option<(Span, String)> {
    let s = |i: usize| &text[code[i].span.range()];
    let at = (line.first..line.last).find(|&i| s(i) == "range" && s(i + 1) == "(")?;
    let close = (at + 2..=line.last).find(|&i| s(i) == ")")?;
    let args: Vec<&str> = text[code[at + 1].span.end..code[close].span.start]
        .split(',')
        .map(str::trim)
        .collect();
    let bounds = match args.as_slice() {
        [n] if !n.is_empty() => format!("0..{n}"),
        [a, b] => format!("{a}..{b}"),
        // A step has no lingo form; the checker says so about `range`.
        _ => return None,
    };
    Some((code[at].span.to(code[close].span), bounds))
}

/// `name = …` or `name: T = …`: the name, and the annotation to remove.
fn assigned_name(text: &str, code: &[Token], line: &Line) -> Option<(String, Option<Span>)> {
    let s = |i: usize| &text[code[i].span.range()];
    let t = code[line.first];
    if t.kind != TokKind::Ident || line.first == line.last {
        return None;
    }
    if matches!(s(line.first), "let" | "const" | "return" | "fn") {
        return None;
    }
    if s(line.first + 1) == "=" {
        return Some((s(line.first).to_string(), None));
    }
    if s(line.first + 1) == ":" {
        let eq = (line.first + 2..=line.last).find(|&i| s(i) == "=")?;
        let annotation = Span::new(code[line.first].span.end, code[eq - 1].span.end);
        return Some((s(line.first).to_string(), Some(annotation)));
    }
    None
}

/// Merge edits that touch into one, keeping their order: a statement's
/// `;` and the `}` closing its block go in at the same offset. (Overlaps
/// do not arise from the pass above; one would be dropped.)
fn coalesce(mut edits: Vec<Edit>) -> Vec<Edit> {
    edits.sort_by_key(|e| (e.span.start, e.span.end));
    let mut out: Vec<Edit> = Vec::with_capacity(edits.len());
    for e in edits {
        match out.last_mut() {
            Some(prev) if e.span.start == prev.span.end => {
                prev.replacement.push_str(&e.replacement);
                prev.span = Span::new(prev.span.start, e.span.end);
            }
            Some(prev) if e.span.start < prev.span.end => {}
            _ => out.push(e),
        }
    }
    out
}
