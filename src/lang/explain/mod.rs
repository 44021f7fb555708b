//! Long explanations of the diagnostic codes, as `rustc --explain` gives
//! them: what the code means, with a wrong and a right example each.
//! `lingo explain E0204` prints one; `docs/language.md` lists them all.
//!
//! The text is `codes.md` beside this file; a test checks every example
//! against its schema (the wrong one gives its code, the right one none).
//!
//! ```
//! let e = lingo::lang::explain::explain("E0204").unwrap();
//! assert_eq!(e.title, "unknown entity name");
//! assert_eq!(e.schema, "manipulator-reward");
//! assert!(e.wrong.contains("\"aple\""));
//! ```

use super::diagnostic::Code;

const CODES: &str = include_str!("codes.md");

/// One code's explanation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Explanation {
    /// The code, e.g. `E0204`.
    pub code: &'static str,
    /// Its short title.
    pub title: &'static str,
    /// The bundled schema the examples are written against.
    pub schema: &'static str,
    /// The whole section as Markdown: prose, then both examples.
    pub text: &'static str,
    /// The wrong example's text (a program, or a raw answer).
    pub wrong: &'static str,
    /// The right example's text.
    pub right: &'static str,
}

/// Every explanation, in the order of `codes.md` (numeric).
pub fn all() -> Vec<Explanation> {
    CODES.split("\n## ").skip(1).filter_map(parse).collect()
}

/// The explanation of `code` (`E0204`, case-insensitive), if there is one.
pub fn explain(code: &str) -> Option<Explanation> {
    all()
        .into_iter()
        .find(|e| e.code.eq_ignore_ascii_case(code.trim()))
}

/// The explanation of a diagnostic's code.
pub fn of(code: Code) -> Option<Explanation> {
    explain(code.as_str())
}

fn parse(section: &'static str) -> Option<Explanation> {
    let (head, body) = section.split_once('\n')?;
    let (code, title) = head.split_once(": ")?;
    let schema = body.lines().find_map(|l| l.strip_prefix("schema: "))?;
    Some(Explanation {
        code,
        title,
        schema,
        text: body.trim(),
        wrong: example(body, "Wrong:")?,
        right: example(body, "Right:")?,
    })
}

/// The fenced example after `label`: from its opening fence to the same
/// run of backticks closing it (a raw answer's own fences are shorter).
fn example(body: &'static str, label: &str) -> Option<&'static str> {
    let after = &body[body.find(label)? + label.len()..];
    let open = after.find("```")?;
    let rest = &after[open..];
    let ticks = rest.len() - rest.trim_start_matches('`').len();
    let fence = &rest[..ticks];
    let start = rest.find('\n')? + 1;
    let end = rest[start..]
        .lines()
        .scan(start, |at, line| {
            let here = *at;
            *at += line.len() + 1;
            Some((here, line))
        })
        .find(|(_, line)| *line == fence)?
        .0;
    Some(rest[start..end].trim_end_matches('\n'))
}
