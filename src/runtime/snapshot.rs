//! One stable text for everything lingo makes of an LLM answer — which
//! block was taken, the program, the diagnostics and, when it checks, the
//! typed IR — for snapshot tests of recorded answers (`insta`, or a plain
//! diff). lingo's own corpus snapshots are this text; so is
//! `lingo check DIR --format snapshot`.

use super::{check_answer, extract_program, Schema};
use crate::lang::diagnostic::render_human;

/// The snapshot of `answer` checked against `schema`, with diagnostics
/// pointing into a file called `name`. Deterministic: no colour, no
/// paths beyond `name`, no timing; sections in a fixed order.
///
/// ```
/// let schema = lingo::envs::schema("panda-reach").unwrap();
/// let answer = "Here it is:\n```rhai\nfn controller(gripper_position, target_position) {\n    target_position - gripper_position\n}\n```\n";
/// let text = lingo::runtime::snapshot("answer.md", answer, &schema);
/// assert!(text.starts_with("schema: panda-reach\n"));
/// assert!(text.contains("--- program ---\nfn controller("));
/// assert!(text.contains("--- diagnostics ---\n(none)\n"));
/// assert!(text.contains("--- ir ---\n"));
/// ```
pub fn snapshot(name: &str, answer: &str, schema: &Schema) -> String {
    let mut out = format!("schema: {}\n", schema.name);
    out.push_str("--- extraction ---\n");
    match extract_program(answer, schema) {
        Ok((_, e)) => {
            out.push_str(&format!(
                "{} (bytes {}..{} of {})\n",
                e.note,
                e.span.start,
                e.span.end,
                answer.len()
            ));
        }
        Err(_) => out.push_str("no program\n"),
    }
    let checked = check_answer(answer, schema);
    out.push_str("--- program ---\n");
    out.push_str(&checked.program);
    if !checked.program.ends_with('\n') {
        out.push('\n');
    }
    out.push_str("--- diagnostics ---\n");
    if checked.result.diagnostics.is_empty() {
        out.push_str("(none)\n");
    } else {
        let mut rendered = Vec::new();
        // Writing into a Vec cannot fail.
        let _ = render_human(
            &mut rendered,
            name,
            answer,
            &checked.result.diagnostics,
            false,
        );
        out.push_str(&String::from_utf8_lossy(&rendered));
    }
    out.push_str("--- ir ---\n");
    match &checked.result.program {
        Some(ir) => out.push_str(&ir.to_string()),
        None => out.push_str("(none: the program does not check)\n"),
    }
    out
}
