//! Python expressions with a lingo form, found on tokens: slices of
//! constant bounds (`v[0:3]`, and `action[0:3] = …` as a statement) and
//! the conditional expression `a if c else b` as a whole right-hand side.
//! What has no mechanical form (a slice with a variable or open bound, a
//! comprehension, `lambda`) is an error at its own span that says so, in
//! place of the bare syntax error rhai would give.

use super::diagnostic::{Code, Diagnostic};
use super::lexer::{TokKind, Token};
use super::python_blocks::construct;
use super::source::Span;

/// Longest slice written out component by component: lingo's largest
/// vector.
const MAX_SLICE: i64 = crate::lang::types::MAX_VECTOR_DIM as i64;

/// Most tokens a conditional expression's parts are looked for in, either
/// side of its `if`: a program's are a line long, and hostile input with
/// thousands of `if`s must not make the search quadratic.
const SCAN: usize = 256;

/// Words that cannot end an expression: an `if` after them starts a
/// statement or a lingo `if` expression, not Python's conditional.
const NOT_AN_OPERAND: [&str; 8] = ["let", "const", "return", "else", "in", "and", "or", "not"];

/// Every slice, conditional expression, comprehension and `lambda`.
pub(crate) fn lint(text: &str, code: &[Token]) -> Vec<Diagnostic> {
    let s = |i: usize| &text[code[i].span.range()];
    let mut out = Vec::new();
    for b in brackets(text, code) {
        if !b.fors.is_empty() {
            out.push(construct(
                code[b.open].span.to(code[b.close].span),
                "a list comprehension",
                "write the components, `[f(v[0]), f(v[1]), f(v[2])]`, or set `out[i]` in a `for i in 0..N` loop",
            ));
        } else if !b.colons.is_empty() {
            out.push(slice(text, code, b.open, b.close, &b.colons));
        }
    }
    for i in 0..code.len() {
        match (code[i].kind, s(i)) {
            (TokKind::Ident, "for")
                if code
                    .get(i + 2)
                    .is_some_and(|t| &text[t.span.range()] == ",") =>
            {
                out.push(construct(
                    code[i].span.to(code[i + 2].span),
                    "a `for` over several names (unpacking, `enumerate`, `zip`)",
                    "write `for i in 0..N { ... }` and index each vector with `v[i]`",
                ))
            }
            (TokKind::Ident, _)
                if (i == 0
                    || matches!(s(i - 1), ";" | "{" | "}")
                    || code[i - 1].line != code[i].line)
                    && unpacks(text, code, i) =>
            {
                out.push(construct(
                    code[i].span,
                    "assigning several names at once (tuple unpacking)",
                    "assign each name on its own line, e.g. `let x = v[0]; let y = v[1];`",
                ))
            }
            (TokKind::Ident, "lambda") => out.push(construct(
                code[i].span,
                "a `lambda`",
                "write a helper function `fn name(args) { ... }` and call it",
            )),
            (TokKind::Ident, "if")
                if i > 0 && code[i - 1].line == code[i].line && ends_operand(text, code[i - 1]) =>
            {
                out.push(conditional(text, code, i));
            }
            _ => {}
        }
    }
    out
}

/// A `[…]` with what stands directly inside it (not in nested brackets).
struct Bracket {
    open: usize,
    close: usize,
    colons: Vec<usize>,
    fors: Vec<usize>,
}

/// Every closed `[…]` that holds a `:` or a `for` directly: one pass with
/// a stack, so deep nesting stays linear.
fn brackets(text: &str, code: &[Token]) -> Vec<Bracket> {
    let mut out = Vec::new();
    // (token, is `[`, colons, fors)
    let mut stack: Vec<(usize, bool, Vec<usize>, Vec<usize>)> = Vec::new();
    for (k, t) in code.iter().enumerate() {
        match &text[t.span.range()] {
            "[" => stack.push((k, true, Vec::new(), Vec::new())),
            "(" | "{" | "#{" => stack.push((k, false, Vec::new(), Vec::new())),
            ":" => {
                if let Some(top) = stack.last_mut().filter(|top| top.1) {
                    top.2.push(k);
                }
            }
            "for" => {
                if let Some(top) = stack.last_mut().filter(|top| top.1) {
                    top.3.push(k);
                }
            }
            ")" | "]" | "}" => {
                if let Some((open, true, colons, fors)) = stack.pop() {
                    if !colons.is_empty() || !fors.is_empty() {
                        out.push(Bracket {
                            open,
                            close: k,
                            colons,
                            fors,
                        });
                    }
                }
            }
            _ => {}
        }
    }
    out
}

/// Whether the statement starting at `at` is `a, b = …` (or `let a, b = …`).
fn unpacks(text: &str, code: &[Token], at: usize) -> bool {
    let s = |i: usize| code.get(i).map_or("", |t| &text[t.span.range()]);
    let first = if matches!(s(at), "let" | "const") {
        at + 1
    } else {
        at
    };
    let mut k = first;
    let mut names = 0;
    while code.get(k).is_some_and(|t| t.kind == TokKind::Ident) {
        names += 1;
        if s(k + 1) == "," {
            k += 2;
        } else {
            return names > 1 && s(k + 1) == "=";
        }
    }
    false
}

fn ends_operand(text: &str, t: Token) -> bool {
    let w = &text[t.span.range()];
    match t.kind {
        TokKind::Number | TokKind::Str => true,
        TokKind::Ident => !NOT_AN_OPERAND.contains(&w),
        TokKind::Punct => matches!(w, ")" | "]"),
        _ => false,
    }
}

/// A constant integer bound: empty (`None` inside), `3` or `-3`.
fn bound(text: &str, code: &[Token]) -> Result<Option<i64>, ()> {
    let s = |t: &Token| &text[t.span.range()];
    match code {
        [] => Ok(None),
        [n] if n.kind == TokKind::Number => s(n).parse().map(Some).map_err(|_| ()),
        [m, n] if s(m) == "-" && n.kind == TokKind::Number => {
            s(n).parse::<i64>().map(|v| Some(-v)).map_err(|_| ())
        }
        _ => Err(()),
    }
}

fn slice(text: &str, code: &[Token], open: usize, close: usize, colons: &[usize]) -> Diagnostic {
    let s = |i: usize| &text[code[i].span.range()];
    let span = code[open].span.to(code[close].span);
    let d = Diagnostic::error(Code::PythonSlice, span, "slices are Python; lingo has none")
        .with_label("Python slice");
    let person = |why: &str| {
        d.clone()
            .with_note(format!("{why}, so it needs a person"))
            .with_help("write the components as a vector, e.g. `[v[0], v[1], v[2]]`")
    };
    if colons.len() > 1 {
        return person("the slice has a step");
    }
    let colon = colons[0];
    let (Ok(lo), Ok(hi)) = (
        bound(text, &code[open + 1..colon]),
        bound(text, &code[colon + 1..close]),
    ) else {
        return person("a bound is not a constant integer");
    };
    let lo = lo.unwrap_or(0);
    let Some(hi) = hi else {
        return person("the slice runs to the end of a vector of a length not written here");
    };
    if lo < 0 || hi < 0 {
        return person("a negative index counts from an end lingo does not know here");
    }
    if hi <= lo || hi - lo > MAX_SLICE {
        return person(&format!(
            "the slice `{lo}:{hi}` selects no components or too many"
        ));
    }
    // The sliced value must be a plain name: an expression would be
    // written out once per component.
    let base = open
        .checked_sub(1)
        .filter(|&b| code[b].kind == TokKind::Ident)
        .filter(|&b| b == 0 || s(b - 1) != ".");
    let Some(base) = base else {
        return person("the sliced value is not a plain variable");
    };
    let name = s(base);
    let statement_start = base == 0 || matches!(s(base - 1), ";" | "{" | "}");
    if statement_start
        && code
            .get(close + 1)
            .is_some_and(|t| &text[t.span.range()] == "=")
    {
        return slice_assignment(text, code, base, close, lo, hi, d);
    }
    let components: Vec<String> = (lo..hi).map(|k| format!("{name}[{k}]")).collect();
    d.with_fix(
        format!("write the components `{name}[{lo}]` … `{name}[{}]`", hi - 1),
        code[base].span.to(code[close].span),
        format!("[{}]", components.join(", ")),
    )
}

/// `v[a:b] = value;` as one assignment per component.
fn slice_assignment(
    text: &str,
    code: &[Token],
    base: usize,
    close: usize,
    lo: i64,
    hi: i64,
    d: Diagnostic,
) -> Diagnostic {
    let s = |i: usize| &text[code[i].span.range()];
    let name = s(base);
    let rhs_start = close + 2;
    let mut depth = 0;
    let mut end = rhs_start;
    for k in rhs_start..code.len() {
        match s(k) {
            "(" | "[" | "{" => depth += 1,
            ")" | "]" | "}" => depth -= 1,
            ";" if depth == 0 => break,
            _ => {}
        }
        if depth < 0 || (k > rhs_start && depth == 0 && code[k].line != code[k - 1].line) {
            break;
        }
        end = k;
    }
    if end < rhs_start || rhs_start >= code.len() {
        return d.with_help("write one assignment per component, e.g. `v[0] = x[0];`");
    }
    let value = &text[code[rhs_start].span.start..code[end].span.end];
    let scalar = bound(text, &code[rhs_start..=end]).is_ok_and(|b| b.is_some())
        || (rhs_start == end && code[end].kind == TokKind::Number);
    let replacement = if scalar {
        (lo..hi)
            .map(|k| format!("{name}[{k}] = {value}"))
            .collect::<Vec<_>>()
            .join("; ")
    } else {
        let tmp = format!("{name}_{lo}_{hi}");
        let parts: Vec<String> = (lo..hi)
            .map(|k| format!("{name}[{k}] = {tmp}[{}]", k - lo))
            .collect();
        format!("let {tmp} = {value}; {}", parts.join("; "))
    };
    d.with_fix(
        format!(
            "assign the components `{name}[{lo}]` … `{name}[{}]` one by one",
            hi - 1
        ),
        code[base].span.to(code[end].span),
        replacement,
    )
}

/// `a if c else b`: fixed to `if c { a } else { b }` when it is a whole
/// right-hand side or return value.
fn conditional(text: &str, code: &[Token], at: usize) -> Diagnostic {
    let s = |i: usize| &text[code[i].span.range()];
    let d = Diagnostic::error(
        Code::PythonConstruct,
        code[at].span,
        "`a if c else b` is Python's conditional expression",
    )
    .with_label("Python conditional")
    .with_help("lingo writes `if c { a } else { b }`");
    // The operand before `if` starts after `=` or `return` at depth 0.
    let mut depth = 0;
    let mut start = None;
    for k in (at.saturating_sub(SCAN)..at).rev() {
        match s(k) {
            ")" | "]" | "}" => depth += 1,
            "(" | "[" | "{" => {
                if depth == 0 {
                    break;
                }
                depth -= 1;
            }
            "=" | "return" if depth == 0 => {
                start = Some(k + 1);
                break;
            }
            ";" | "," if depth == 0 => break,
            _ => {}
        }
    }
    let Some(start) = start else { return d };
    let mut depth = 0;
    let mut else_at = None;
    let mut end = None;
    for k in at + 1..code.len().min(at + SCAN) {
        match s(k) {
            "(" | "[" | "{" => depth += 1,
            ")" | "]" | "}" => {
                if depth == 0 {
                    end = Some(k - 1);
                    break;
                }
                depth -= 1;
            }
            "else" if depth == 0 && else_at.is_none() => else_at = Some(k),
            ";" | "," if depth == 0 => {
                end = Some(k - 1);
                break;
            }
            _ => {}
        }
        if depth == 0 && code.get(k + 1).is_some_and(|n| n.line != code[k].line) {
            end = Some(k);
            break;
        }
    }
    let Some(end) = end.or((at + SCAN >= code.len()).then(|| code.len() - 1)) else {
        return d;
    };
    let Some(else_at) = else_at.filter(|&e| e > at + 1 && e < end && start < at) else {
        return d;
    };
    let part = |a: usize, b: usize| &text[code[a].span.start..code[b].span.end];
    let replacement = format!(
        "if {} {{ {} }} else {{ {} }}",
        part(at + 1, else_at - 1),
        part(start, at - 1),
        part(else_at + 1, end)
    );
    d.with_fix(
        "write `if c { a } else { b }`",
        Span::new(code[start].span.start, code[end].span.end),
        replacement,
    )
}
