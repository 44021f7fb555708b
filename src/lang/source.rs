//! Program text, byte spans and the mapping from rhai's line/column
//! positions to byte offsets.

use std::ops::Range;

/// A half-open byte range `[start, end)` into a program's text.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub struct Span {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

impl Span {
    /// A span from `start` to `end`.
    pub const fn new(start: usize, end: usize) -> Self {
        Self { start, end }
    }

    /// An empty span at `at`, used for insertions.
    pub const fn point(at: usize) -> Self {
        Self { start: at, end: at }
    }

    /// The smallest span covering both.
    pub fn to(self, other: Span) -> Span {
        Span::new(self.start.min(other.start), self.end.max(other.end))
    }

    /// Whether the two spans share at least one byte (or are the same point).
    pub fn overlaps(self, other: Span) -> bool {
        if self.start == self.end || other.start == other.end {
            return self.start <= other.end && other.start <= self.end;
        }
        self.start < other.end && other.start < self.end
    }

    /// The span as a `Range`.
    pub fn range(self) -> Range<usize> {
        self.start..self.end
    }

    /// The span moved `by` bytes to the right.
    pub fn shifted(self, by: usize) -> Span {
        Span::new(self.start + by, self.end + by)
    }
}

/// A program's text with a line index, so spans can be shown as
/// `line:column` and rhai positions turned into spans.
#[derive(Clone, Debug)]
pub struct SourceText {
    text: String,
    line_starts: Vec<usize>,
    /// Whether each line is ASCII, where a column is a byte count: the
    /// char walk made every position on a 40 KB line cost 40 KB.
    ascii_lines: Vec<bool>,
}

impl SourceText {
    /// Index `text`.
    pub fn new(text: impl Into<String>) -> Self {
        let text = text.into();
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        let ascii_lines = text.split('\n').map(str::is_ascii).collect();
        Self {
            text,
            line_starts,
            ascii_lines,
        }
    }

    fn is_ascii_line(&self, line: usize) -> bool {
        self.ascii_lines.get(line).copied().unwrap_or(false)
    }

    /// The text.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let line = match self.line_starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i - 1,
        };
        let start = self.line_starts[line];
        let col = if self.is_ascii_line(line) {
            offset - start
        } else {
            self.text[start..floor_char_boundary(&self.text, offset)]
                .chars()
                .count()
        };
        (line + 1, col + 1)
    }

    /// Byte offset of a 1-based line and character column, clamped to the text.
    pub fn offset(&self, line: usize, col: usize) -> usize {
        let Some(&start) = self.line_starts.get(line.saturating_sub(1)) else {
            return self.text.len();
        };
        let end = self
            .line_starts
            .get(line)
            .map_or(self.text.len(), |&next| next - 1);
        if self.is_ascii_line(line.saturating_sub(1)) {
            return (start + col.saturating_sub(1)).min(end);
        }
        self.text[start..end]
            .char_indices()
            .nth(col.saturating_sub(1))
            .map_or(end, |(i, _)| start + i)
    }

    /// The span of the token starting at a rhai position: an identifier,
    /// number, string or operator. Positions with no line become an empty
    /// span at the end of the text.
    pub fn span_at(&self, pos: rhai::Position) -> Span {
        let (Some(line), col) = (pos.line(), pos.position()) else {
            return Span::point(self.text.len());
        };
        let start = self.offset(line, col.unwrap_or(1));
        Span::new(start, start + token_len(&self.text[start..]))
    }

    /// The text of a span.
    pub fn slice(&self, span: Span) -> &str {
        let end = span.end.min(self.text.len());
        &self.text[span.start.min(end)..end]
    }
}

fn floor_char_boundary(s: &str, mut i: usize) -> usize {
    while i > 0 && !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// Length in bytes of the token at the start of `rest`.
fn token_len(rest: &str) -> usize {
    let mut chars = rest.char_indices();
    let Some((_, first)) = chars.next() else {
        return 0;
    };
    if first.is_alphanumeric() || first == '_' {
        let is_number = first.is_ascii_digit();
        return rest
            .char_indices()
            .find(|&(_, c)| !(c.is_alphanumeric() || c == '_' || (is_number && c == '.')))
            .map_or(rest.len(), |(i, _)| i);
    }
    if first == '"' {
        let mut escaped = false;
        for (i, c) in chars {
            match c {
                '\\' if !escaped => escaped = true,
                '"' if !escaped => return i + 1,
                '\n' => return i,
                _ => escaped = false,
            }
        }
        return rest.len();
    }
    const OPERATORS: [&str; 16] = [
        "..=", "**", "==", "!=", "<=", ">=", "&&", "||", "+=", "-=", "*=", "/=", "..", "::", "=>",
        "->",
    ];
    OPERATORS
        .iter()
        .find(|op| rest.starts_with(**op))
        .map_or(first.len_utf8(), |op| op.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_round_trips() {
        let src = SourceText::new("ab\ncdé f\n\nx");
        for (line, col) in [(1, 1), (1, 3), (2, 1), (2, 3), (2, 5), (3, 1), (4, 1)] {
            assert_eq!(src.line_col(src.offset(line, col)), (line, col));
        }
    }

    #[test]
    fn token_spans() {
        let src = SourceText::new("let abc = 12.5 + \"palm\";");
        let span = |col| src.slice(src.span_at(rhai::Position::new(1, col)));
        assert_eq!(span(5), "abc");
        assert_eq!(span(11), "12.5");
        assert_eq!(span(16), "+");
        assert_eq!(span(18), "\"palm\"");
    }
}
