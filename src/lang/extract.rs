//! Finding the program in an LLM answer: Markdown prose with fenced
//! blocks, or a bare program.
//!
//! The fence scanner is written by hand: a full Markdown parser would give
//! us far more than fences, and we need the byte offset of each block and a
//! diagnostic for a block that a truncated answer left open.

use super::diagnostic::{Code, Diagnostic};
use super::source::Span;

/// Language tags whose blocks may hold the program, best first.
const PROGRAM_TAGS: [&str; 8] = [
    "rhai",
    "lingo",
    "rust",
    "rs",
    "",
    "javascript",
    "js",
    "python",
];

/// What a program must contain to count as the answer's program.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Want<'a> {
    /// A controller with this entry function.
    Controller(&'a str),
    /// A reward program calling any of these functions.
    Reward(&'a [&'a str]),
}

/// A fenced code block.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Block {
    /// The info string's first word, lower case (`""` when none).
    pub tag: String,
    /// The block's content.
    pub content: Span,
    /// 1-based line of the opening fence.
    pub line: usize,
    /// Whether a closing fence was found.
    pub closed: bool,
}

/// The program chosen from an answer.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Extracted {
    /// Where the program is in the answer.
    pub span: Span,
    /// Which block (0-based) it came from, `None` for a bare program.
    pub block: Option<usize>,
    /// How many fenced blocks the answer had.
    pub blocks: usize,
    /// A sentence saying what was chosen, for people and transcripts.
    pub note: String,
    /// Warnings (an unclosed fence, a choice among blocks).
    pub warnings: Vec<Diagnostic>,
}

/// Every fenced block of `answer`.
pub fn blocks(answer: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut offset = 0;
    let mut open: Option<(char, usize, String, usize, usize)> = None; // fence char, len, tag, content start, line
    for (lineno, line) in answer.split_inclusive('\n').enumerate() {
        let trimmed = line.trim_start_matches(' ');
        let indent = line.len() - trimmed.len();
        let fence_char = trimmed.chars().next().filter(|c| *c == '`' || *c == '~');
        let fence_len = fence_char.map_or(0, |c| trimmed.chars().take_while(|x| *x == c).count());
        match (&open, fence_char) {
            (None, Some(c)) if indent <= 3 && fence_len >= 3 => {
                let info = trimmed[fence_len..].trim();
                let tag = info
                    .split_whitespace()
                    .next()
                    .unwrap_or("")
                    .to_ascii_lowercase();
                open = Some((c, fence_len, tag, offset + line.len(), lineno + 1));
            }
            (Some((c, len, ..)), Some(fc))
                if fc == *c
                    && fence_len >= *len
                    && trimmed[fence_len..].trim().is_empty()
                    && indent <= 3 =>
            {
                let (_, _, tag, start, line) = open.take().unwrap_or_default();
                out.push(Block {
                    tag,
                    content: Span::new(start, offset),
                    line,
                    closed: true,
                });
            }
            _ => {}
        }
        offset += line.len();
    }
    if let Some((_, _, tag, start, line)) = open {
        out.push(Block {
            tag,
            content: Span::new(start.min(answer.len()), answer.len()),
            line,
            closed: false,
        });
    }
    out
}

fn relevant(code: &str, want: Want<'_>) -> bool {
    match want {
        Want::Controller(entry) => code
            .match_indices("fn ")
            .any(|(i, _)| code[i + 3..].starts_with(entry)),
        Want::Reward(api) => code
            .match_indices('(')
            .any(|(i, _)| api.iter().any(|f| code[..i].ends_with(f))),
    }
}

/// Choose the program in `answer`. The rule, in order: blocks tagged as
/// code (rhai first, then rust, untagged, js, python); among them those
/// that contain the entry function (controllers) or call the reward API
/// (rewards); if several remain and one contains all the others it wins,
/// if they are all equal the first wins, otherwise the answer is ambiguous.
pub fn extract(answer: &str, want: Want<'_>) -> Result<Extracted, Box<Diagnostic>> {
    let all = blocks(answer);
    let whole = Span::new(0, answer.len());
    if all.is_empty() {
        let trimmed = answer.trim();
        let looks_like_code =
            trimmed.contains('(') || trimmed.contains(';') || trimmed.contains('{');
        if !looks_like_code {
            return Err(Box::new(no_code(
                answer,
                "the answer has no code block and no program text",
            )));
        }
        return Ok(Extracted {
            span: whole,
            block: None,
            blocks: 0,
            note: "the whole answer is the program (no fenced blocks)".into(),
            warnings: Vec::new(),
        });
    }
    let texts: Vec<&str> = all
        .iter()
        .map(|b| answer[b.content.range()].trim())
        .collect();
    let text = |i: usize| texts[i];
    // Each block is scanned once: answers with a thousand blocks were
    // quadratic when this was asked per tag and per pair.
    let is_relevant: Vec<bool> = texts.iter().map(|t| relevant(t, want)).collect();
    let mut candidates: Vec<usize> = Vec::new();
    for tag in PROGRAM_TAGS {
        candidates = (0..all.len())
            .filter(|&i| all[i].tag == tag && !text(i).is_empty())
            .collect();
        if candidates.iter().any(|&i| is_relevant[i]) {
            break;
        }
    }
    if !candidates.iter().any(|&i| is_relevant[i]) {
        // No block contains the program's shape: take any code block and let
        // the checker say what is missing.
        candidates = (0..all.len())
            .filter(|&i| PROGRAM_TAGS.contains(&all[i].tag.as_str()) && !text(i).is_empty())
            .collect();
    } else {
        candidates.retain(|&i| is_relevant[i]);
    }
    let Some(&first) = candidates.first() else {
        return Err(Box::new(no_code(
            answer,
            "the answer's code blocks are empty or not program code",
        )));
    };
    let chosen = if candidates.len() == 1 {
        first
    } else if let Some(sup) = superset(&candidates, text) {
        sup
    } else {
        let lines: Vec<String> = candidates
            .iter()
            .map(|&i| format!("line {}", all[i].line))
            .collect();
        let mut d = Diagnostic::error(
            Code::ConflictingPrograms,
            all[candidates[1]].content,
            format!("the answer has {} different programs", candidates.len()),
        )
        .with_label("a second, different program")
        .with_secondary(all[first].content, "the first program")
        .with_help("put the complete program in one fenced block, or take one with `--block N`");
        d.notes
            .push(format!("program blocks start at {}", lines.join(", ")));
        return Err(Box::new(d));
    };
    Ok(taken(answer, &all, chosen, "program from"))
}

/// The `n`-th fenced block of `answer` (1-based), whatever it holds: how a
/// person picks one of several complete programs in an answer
/// (`--block N` on the command line).
///
/// ```
/// let answer = "First:\n```rhai\nlet a = 1;\n```\nOr:\n```rhai\nlet b = 2;\n```\n";
/// let e = lingo::lang::extract::extract_block(answer, 2).unwrap();
/// assert_eq!(&answer[e.span.range()], "let b = 2;\n");
/// assert!(lingo::lang::extract::extract_block(answer, 3).is_err());
/// ```
pub fn extract_block(answer: &str, n: usize) -> Result<Extracted, Box<Diagnostic>> {
    let all = blocks(answer);
    match n.checked_sub(1).filter(|&i| i < all.len()) {
        Some(i) => Ok(taken(answer, &all, i, "block chosen:")),
        None => Err(Box::new(no_code(
            answer,
            &format!(
                "--block {n}: the answer has {} fenced block{}",
                all.len(),
                if all.len() == 1 { "" } else { "s" }
            ),
        ))),
    }
}

/// Block `chosen` of `all` as the extraction, with its note and warnings.
fn taken(answer: &str, all: &[Block], chosen: usize, how: &str) -> Extracted {
    let block = &all[chosen];
    let mut warnings = Vec::new();
    if !block.closed {
        warnings.push(
            Diagnostic::warning(
                Code::UnclosedFence,
                Span::point(answer.len()),
                "the code block is not closed; the answer may be truncated",
            )
            .with_secondary(fence_line(answer, block.content.start), "block opened here"),
        );
    }
    let tag = if block.tag.is_empty() {
        "untagged".to_string()
    } else {
        format!("```{}", block.tag)
    };
    let note = format!(
        "{how} block {} of {} ({tag}, line {})",
        chosen + 1,
        all.len(),
        block.line
    );
    Extracted {
        span: block.content,
        block: Some(chosen),
        blocks: all.len(),
        note,
        warnings,
    }
}

/// The candidate whose text contains every other's, the first of them if
/// several are equal. Only a longest text can contain all the others, so
/// one candidate is tested: linear in the candidates, not quadratic.
fn superset<'t>(candidates: &[usize], text: impl Fn(usize) -> &'t str) -> Option<usize> {
    let longest = candidates.iter().map(|&i| text(i).len()).max()?;
    let sup = *candidates.iter().find(|&&i| text(i).len() == longest)?;
    candidates
        .iter()
        .all(|&j| text(sup).contains(text(j)))
        .then_some(sup)
}

/// The opening fence's line (without its newline), given where the
/// block's content starts.
fn fence_line(answer: &str, content_start: usize) -> Span {
    let end = answer[..content_start].trim_end_matches(['\n', '\r']).len();
    let start = answer[..end].rfind('\n').map_or(0, |i| i + 1);
    Span::new(start, end)
}

fn no_code(answer: &str, why: &str) -> Diagnostic {
    Diagnostic::error(
        Code::NoCode,
        Span::new(
            0,
            answer.len().min(answer.find('\n').unwrap_or(answer.len())),
        ),
        "no program found in the answer",
    )
    .with_label(why.to_string())
    .with_help("answer with the program in a ```rhai fenced block")
}

#[cfg(test)]
mod tests {
    use super::*;

    const C: Want<'static> = Want::Controller("controller");

    #[test]
    fn picks_the_program_block() {
        let answer = "Plan:\n```text\n1. open\n```\nCode:\n```rhai\nfn controller(a) { a }\n```\n";
        let e = extract(answer, C).unwrap();
        assert_eq!(&answer[e.span.range()], "fn controller(a) { a }\n");
        assert_eq!(e.block, Some(1));
    }

    #[test]
    fn conflicting_and_missing() {
        let two = "```rhai\nfn controller(a) { 1 }\n```\n```rhai\nfn controller(a) { 2 }\n```\n";
        assert_eq!(extract(two, C).unwrap_err().code, Code::ConflictingPrograms);
        assert_eq!(
            extract("I cannot help with that.", C).unwrap_err().code,
            Code::NoCode
        );
    }

    #[test]
    fn unclosed_block_warns() {
        let e = extract("```rhai\nfn controller(a) { a", C).unwrap();
        assert_eq!(e.warnings[0].code, Code::UnclosedFence);
    }
}
