//! Long lines cut to a window around a diagnostic's spans before
//! rendering. codespan prints every labelled line whole: a 40 KB
//! one-line program printed 40 KB per diagnostic. Line numbers and columns
//! stay those of the original text.

use std::ops::Range;

use codespan_reporting::files::{self, Files};

use super::Diagnostic;
use crate::lang::source::Span;

/// Lines longer than this are cut.
const MAX_LINE: usize = 160;
/// Bytes kept on each side of the spans on a cut line.
const CONTEXT: usize = 48;
const CUT: &str = "…";

/// One line of the elided text, and where it came from.
struct Line {
    /// Range of the line in the original text (without its newline).
    orig: Range<usize>,
    /// Kept part of the original line.
    kept: Range<usize>,
    /// Where the line starts in the elided text.
    start: usize,
    /// Bytes before the kept part in the elided line (the cut mark).
    prefix: usize,
    /// Length of the elided line, without its newline.
    len: usize,
}

/// A text with its long lines cut, as a codespan file.
pub(super) struct Elided<'a> {
    name: &'a str,
    orig: &'a str,
    text: String,
    lines: Vec<Line>,
}

impl<'a> Elided<'a> {
    /// The elided file and the diagnostic with its spans moved into it;
    /// `None` when no line the diagnostic touches is long.
    pub(super) fn new(name: &'a str, orig: &'a str, d: &Diagnostic) -> Option<(Self, Diagnostic)> {
        let spans: Vec<Span> = std::iter::once(d.span)
            .chain(d.labels.iter().map(|l| l.span))
            .map(|s| {
                Span::new(
                    s.start.min(orig.len()),
                    s.end.min(orig.len()).max(s.start.min(orig.len())),
                )
            })
            .collect();
        let line_of = |p: usize| -> Range<usize> {
            let start = orig[..p].rfind('\n').map_or(0, |i| i + 1);
            let end = orig[p..].find('\n').map_or(orig.len(), |i| p + i);
            start..end
        };
        if spans
            .iter()
            .all(|s| line_of(s.start).len() <= MAX_LINE && line_of(s.end).len() <= MAX_LINE)
        {
            return None;
        }
        let mut text = String::with_capacity(orig.len().min(1 << 16));
        let mut lines = Vec::new();
        let mut at = 0;
        for raw in orig.split_inclusive('\n') {
            let body = raw.strip_suffix('\n').unwrap_or(raw);
            let orig_range = at..at + body.len();
            let start = text.len();
            let (kept, prefix) = if body.len() <= MAX_LINE {
                (orig_range.clone(), 0)
            } else {
                let inside: Vec<&Span> = spans
                    .iter()
                    .filter(|s| s.end >= orig_range.start && s.start <= orig_range.end)
                    .collect();
                let (lo, hi) = match (
                    inside.iter().map(|s| s.start).min(),
                    inside.iter().map(|s| s.end).max(),
                ) {
                    (Some(lo), Some(hi)) => (lo.max(orig_range.start), hi.min(orig_range.end)),
                    _ => (orig_range.start, orig_range.start),
                };
                let from = floor_char(orig, lo.saturating_sub(CONTEXT).max(orig_range.start));
                let to = ceil_char(orig, (hi + CONTEXT).min(orig_range.end));
                (
                    from..to,
                    if from > orig_range.start {
                        CUT.len()
                    } else {
                        0
                    },
                )
            };
            if prefix > 0 {
                text.push_str(CUT);
            }
            text.push_str(&orig[kept.clone()]);
            if kept.end < orig_range.end {
                text.push_str(CUT);
            }
            let len = text.len() - start;
            if raw.ends_with('\n') {
                text.push('\n');
            }
            lines.push(Line {
                orig: orig_range,
                kept,
                start,
                prefix,
                len,
            });
            at += raw.len();
        }
        let elided = Elided {
            name,
            orig,
            text,
            lines,
        };
        let mut moved = d.clone();
        moved.span = elided.map_span(moved.span);
        for l in &mut moved.labels {
            l.span = elided.map_span(l.span);
        }
        // Fix edits are shown as text, not by position: keep them.
        Some((elided, moved))
    }

    pub(super) fn text(&self) -> &str {
        &self.text
    }

    fn line_at(&self, orig_pos: usize) -> usize {
        self.lines
            .partition_point(|l| l.orig.end < orig_pos)
            .min(self.lines.len().saturating_sub(1))
    }

    fn map(&self, p: usize) -> usize {
        let Some(l) = self.lines.get(self.line_at(p)) else {
            return 0;
        };
        let p = p.clamp(l.kept.start, l.kept.end);
        l.start + l.prefix + (p - l.kept.start)
    }

    fn map_span(&self, s: Span) -> Span {
        let start = self.map(s.start.min(self.orig.len()));
        Span::new(start, self.map(s.end.min(self.orig.len())).max(start))
    }

    fn elided_line(&self, elided_pos: usize) -> usize {
        self.lines
            .partition_point(|l| l.start + l.len < elided_pos)
            .min(self.lines.len().saturating_sub(1))
    }
}

fn floor_char(s: &str, mut i: usize) -> usize {
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn ceil_char(s: &str, mut i: usize) -> usize {
    while !s.is_char_boundary(i) {
        i += 1;
    }
    i
}

impl<'f> Files<'f> for Elided<'_> {
    type FileId = ();
    type Name = &'f str;
    type Source = &'f str;

    fn name(&'f self, (): ()) -> Result<&'f str, files::Error> {
        Ok(self.name)
    }

    fn source(&'f self, (): ()) -> Result<&'f str, files::Error> {
        Ok(&self.text)
    }

    fn line_index(&'f self, (): (), byte_index: usize) -> Result<usize, files::Error> {
        Ok(self.elided_line(byte_index))
    }

    fn line_range(&'f self, (): (), line_index: usize) -> Result<Range<usize>, files::Error> {
        let l = self
            .lines
            .get(line_index)
            .ok_or(files::Error::LineTooLarge {
                given: line_index,
                max: self.lines.len().saturating_sub(1),
            })?;
        let newline = usize::from(self.text[l.start + l.len..].starts_with('\n'));
        Ok(l.start..l.start + l.len + newline)
    }

    /// The column in the original line, so `file:1:20045` stays true.
    fn column_number(
        &'f self,
        (): (),
        line_index: usize,
        byte_index: usize,
    ) -> Result<usize, files::Error> {
        let Some(l) = self.lines.get(line_index) else {
            return Ok(1);
        };
        let within = byte_index.saturating_sub(l.start + l.prefix);
        let orig_pos = (l.kept.start + within).min(l.kept.end);
        Ok(files::column_index(self.orig, l.orig.clone(), orig_pos) + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::super::{render_human, Code, Diagnostic};
    use crate::lang::source::Span;

    #[test]
    fn long_lines_are_cut_and_columns_kept() {
        let text = format!("{}bad{}", "a".repeat(20_000), "b".repeat(20_000));
        let d =
            Diagnostic::error(Code::Syntax, Span::new(20_000, 20_003), "here").with_label("bad");
        let mut out = Vec::new();
        render_human(&mut out, "x.rhai", &text, &[d], false).unwrap();
        let out = String::from_utf8(out).unwrap();
        assert!(out.len() < 1_000, "{} bytes", out.len());
        assert!(out.contains("x.rhai:1:20001"), "{out}");
        assert!(out.contains("…aaaa"), "{out}");
        assert!(out.contains("bad"), "{out}");
    }

    #[test]
    fn many_diagnostics_are_capped() {
        let text = "x;".repeat(5_000);
        let ds: Vec<Diagnostic> = (0..5_000)
            .map(|i| {
                Diagnostic::error(Code::Syntax, Span::new(2 * i, 2 * i + 1), "bad").with_label("x")
            })
            .collect();
        let mut out = Vec::new();
        render_human(&mut out, "x.rhai", &text, &ds, false).unwrap();
        let out = String::from_utf8(out).unwrap();
        assert!(out.len() < 100_000, "{} bytes", out.len());
        assert!(out.contains("4950 more diagnostic(s) not shown"), "{out}");
    }
}
