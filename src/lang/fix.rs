//! Applying machine-applicable fixes.

use super::diagnostic::{Applicability, Diagnostic, Edit};
use super::schema::Schema;
use super::source::Span;

/// Apply every machine-applicable fix of `diagnostics` to `text`. Edits
/// that overlap an earlier one are skipped (a later round picks them up).
/// Returns the new text and how many fixes were applied.
pub fn apply(text: &str, diagnostics: &[Diagnostic]) -> (String, usize) {
    let (out, count, _) = apply_recorded(text, diagnostics);
    (out, count)
}

/// [`apply`], also returning the edits made (their spans in `text` and
/// the length of what replaced each), in order.
fn apply_recorded(text: &str, diagnostics: &[Diagnostic]) -> (String, usize, Vec<(Span, usize)>) {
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
    let mut made = Vec::with_capacity(accepted.len());
    let mut at = 0;
    for e in accepted {
        if e.span.start < at || e.span.end > text.len() {
            continue;
        }
        out.push_str(&text[at..e.span.start]);
        out.push_str(&e.replacement);
        made.push((e.span, e.replacement.len()));
        at = e.span.end;
    }
    out.push_str(&text[at..]);
    (out, count, made)
}

/// A fixed program, and where its text came from.
#[derive(Clone, Debug, Default)]
pub struct Fixed {
    /// The program after every fix.
    pub text: String,
    /// How many fixes were applied.
    pub applied: usize,
    /// Offsets in `text` back to the program before the fixes.
    pub map: OffsetMap,
}

/// Maps byte offsets in a fixed program back to the program it was fixed
/// from, so what is left to report points at the lines a person wrote.
///
/// ```
/// let schema = lingo::envs::schema("panda-reach").unwrap();
/// let text = "fn controller(gripper_position) {\n    # aim\n    gripper_position * undefined\n}";
/// let fixed = lingo::lang::fix::fix_all_mapped(text, &schema, 8);
/// assert!(fixed.text.contains("// aim"));
/// let at = fixed.text.find("undefined").unwrap();
/// assert_eq!(fixed.map.to_original(at), text.find("undefined").unwrap());
/// ```
#[derive(Clone, Debug, Default)]
pub struct OffsetMap {
    /// Per round of fixes, its edits: the replaced span in that round's
    /// input and the replacement's length, ordered and disjoint.
    rounds: Vec<Vec<(Span, usize)>>,
}

impl OffsetMap {
    /// The offset in the original program of `pos` in the fixed one. An
    /// offset inside replaced text maps into the text it replaced.
    pub fn to_original(&self, pos: usize) -> usize {
        self.rounds
            .iter()
            .rev()
            .fold(pos, |p, edits| before_round(edits, p))
    }

    /// [`to_original`](Self::to_original) on both ends of a span.
    pub fn span_to_original(&self, span: Span) -> Span {
        let start = self.to_original(span.start);
        Span::new(start, self.to_original(span.end).max(start))
    }
}

fn before_round(edits: &[(Span, usize)], pos: usize) -> usize {
    // How much longer the text after the fixes is, up to here.
    let mut grown: isize = 0;
    for &(old, new_len) in edits {
        let new_start = old.start.saturating_add_signed(grown);
        if pos < new_start {
            break;
        }
        if pos < new_start + new_len {
            return old.start + (pos - new_start).min(old.end - old.start);
        }
        grown += new_len as isize - (old.end - old.start) as isize;
    }
    pos.saturating_add_signed(-grown)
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
    let fixed = fix_all_mapped(text, schema, rounds);
    (fixed.text, fixed.applied)
}

/// [`fix_all`], keeping the map from the fixed text back to `text`.
pub fn fix_all_mapped(text: &str, schema: &Schema, rounds: usize) -> Fixed {
    let mut fixed = Fixed {
        text: text.to_string(),
        ..Fixed::default()
    };
    let mut result = super::check_source(text, schema);
    for _ in 0..rounds {
        let (next, n, edits) = apply_recorded(&fixed.text, &result.diagnostics);
        if n == 0 {
            break;
        }
        let next_result = super::check_source(&next, schema);
        if badness(&next, &next_result).is_worse_than(badness(&fixed.text, &result)) {
            break;
        }
        fixed.applied += n;
        fixed.text = next;
        fixed.map.rounds.push(edits);
        result = next_result;
    }
    fixed
}

/// How far a program is from checking.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Badness {
    /// It does not parse: a syntax error hides every other error.
    pub unparsed: bool,
    /// Errors.
    pub errors: usize,
    /// Errors no machine fix addresses.
    pub unfixable: usize,
}

impl Badness {
    /// Whether a program this bad is worse than one `before` bad: it no
    /// longer parses, or it parses as before and has more errors *and* more
    /// that need a person.
    /// Counting either alone misjudges progress: translating a Python
    /// block reveals a dozen habits (`np.`, `and`, `True`) the next round
    /// fixes, and fixing `np.clip` may reveal the wrong output type it
    /// hid, in place of itself.
    pub fn is_worse_than(self, before: Badness) -> bool {
        if self.unparsed != before.unparsed {
            // Parsing at last is progress whatever the checker then finds:
            // its errors were hidden behind the syntax error.
            return self.unparsed;
        }
        self.errors > before.errors && self.unfixable > before.unfixable
    }
}

/// How far `text`, checked as `result`, is from checking.
pub fn badness(text: &str, result: &super::CheckResult) -> Badness {
    let errors: Vec<&Diagnostic> = result.diagnostics.iter().filter(|d| d.is_error()).collect();
    let unparsed = !errors.is_empty() && super::parser_engine().compile(text).is_err();
    let unfixable = errors
        .iter()
        .filter(|d| {
            !d.fixes
                .first()
                .is_some_and(|f| f.applicability == Applicability::MachineApplicable)
        })
        .count();
    Badness {
        unparsed,
        errors: errors.len(),
        unfixable,
    }
}
