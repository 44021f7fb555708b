//! Applying machine-applicable fixes.

use super::diagnostic::{Applicability, Diagnostic, Edit};
use super::schema::Schema;

/// Apply every machine-applicable fix of `diagnostics` to `text`. Edits
/// that overlap an earlier one are skipped (a later round picks them up).
/// Returns the new text and how many fixes were applied.
pub fn apply(text: &str, diagnostics: &[Diagnostic]) -> (String, usize) {
    let mut fixes: Vec<&Vec<Edit>> = diagnostics
        .iter()
        .flat_map(|d| d.fixes.iter().take(1))
        .filter(|f| f.applicability == Applicability::MachineApplicable)
        .map(|f| &f.edits)
        .collect();
    fixes.sort_by_key(|edits| edits.iter().map(|e| e.span.start).min());
    let mut accepted: Vec<&Edit> = Vec::new();
    let mut count = 0;
    for edits in fixes {
        let clashes = edits.iter().any(|e| {
            accepted.iter().any(|a| {
                e.span.overlaps(a.span) && !(e.span == a.span && e.replacement == a.replacement)
            })
        });
        let duplicate = edits.iter().all(|e| {
            accepted
                .iter()
                .any(|a| a.span == e.span && a.replacement == e.replacement)
        });
        if clashes || duplicate {
            continue;
        }
        accepted.extend(edits.iter());
        count += 1;
    }
    accepted.sort_by_key(|e| (e.span.start, e.span.end));
    let mut out = String::with_capacity(text.len());
    let mut at = 0;
    for e in accepted {
        if e.span.start < at || e.span.end > text.len() {
            continue;
        }
        out.push_str(&text[at..e.span.start]);
        out.push_str(&e.replacement);
        at = e.span.end;
    }
    out.push_str(&text[at..]);
    (out, count)
}

/// Check, fix, and check again until no machine-applicable fix is left
/// (at most `rounds` times). Returns the final text and the total number
/// of fixes applied.
///
/// ```
/// let schema = lingo::envs::schema("quadruped-reward").unwrap();
/// let (fixed, n) = lingo::lang::fix::fix_all(
///     "reset_reward()\nset_torso_targets(0.3, 0.0, 0.0, None, (0.5, 0.0), 0.0, None)\nexecute_plan(2)",
///     &schema, 8);
/// assert!(n >= 3);
/// assert!(lingo::lang::check_source(&fixed, &schema).is_ok(), "{fixed}");
/// ```
///
/// A round is kept only if the program checks no worse after it (see
/// [`badness`]): a fix that lands in the wrong place is dropped, never
/// written.
pub fn fix_all(text: &str, schema: &Schema, rounds: usize) -> (String, usize) {
    let mut current = text.to_string();
    let mut result = super::check_source(&current, schema);
    let mut total = 0;
    for _ in 0..rounds {
        let (next, n) = apply(&current, &result.diagnostics);
        if n == 0 {
            break;
        }
        let next_result = super::check_source(&next, schema);
        if badness(&next, &next_result) > badness(&current, &result) {
            break;
        }
        total += n;
        current = next;
        result = next_result;
    }
    (current, total)
}

/// How far a program is from checking: a program that does not parse is
/// worse than any that does (a syntax error hides every other error);
/// then the number of errors.
pub fn badness(text: &str, result: &super::CheckResult) -> (bool, usize) {
    let errors = result.diagnostics.iter().filter(|d| d.is_error()).count();
    let unparsed = errors > 0 && super::parser_engine().compile(text).is_err();
    (unparsed, errors)
}
