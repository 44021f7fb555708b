//! A tolerant lexer for lint passes.
//!
//! Written by hand rather than reusing rhai's tokenizer because it must lex
//! what rhai rejects — Python comments, single-quoted strings, `elif` —
//! and give byte spans for fixes; it never fails, and it is iterative, so
//! hostile input cannot overflow the stack.

use super::source::Span;

/// What a token is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TokKind {
    /// An identifier or keyword.
    Ident,
    /// A number literal.
    Number,
    /// A `"double"` or `` `backtick` `` string.
    Str,
    /// A `'single'` quoted literal (a char in Rhai, a string in Python).
    SingleQuoted,
    /// Operator or punctuation.
    Punct,
    /// `// ...` or `/* ... */`.
    Comment,
    /// `# ...` to the end of the line.
    HashComment,
}

/// A token.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Token {
    /// Kind.
    pub kind: TokKind,
    /// Where.
    pub span: Span,
    /// 0-based line of the token's start.
    pub line: usize,
}

const PUNCT: [&str; 26] = [
    "..=", "**=", "#{", "**", "==", "!=", "<=", ">=", "&&", "||", "+=", "-=", "*=", "/=", "%=",
    "..", "::", "=>", "->", "<<", ">>", "?.", "??", "|=", "&=", "^=",
];

/// Split `text` into tokens, comments included.
pub fn lex(text: &str) -> Vec<Token> {
    let bytes = text.as_bytes();
    let mut tokens = Vec::new();
    let mut i = 0;
    let mut line = 0;
    while i < bytes.len() {
        let c = bytes[i];
        let start = i;
        let start_line = line;
        let kind;
        if c == b'\n' {
            line += 1;
            i += 1;
            continue;
        } else if c.is_ascii_whitespace() {
            i += 1;
            continue;
        } else if c == b'/' && bytes.get(i + 1) == Some(&b'/') {
            i = line_end(bytes, i);
            kind = TokKind::Comment;
        } else if c == b'/' && bytes.get(i + 1) == Some(&b'*') {
            let mut depth = 0usize;
            while i < bytes.len() {
                if bytes[i..].starts_with(b"/*") {
                    depth += 1;
                    i += 2;
                } else if bytes[i..].starts_with(b"*/") {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    line += usize::from(bytes[i] == b'\n');
                    i += 1;
                }
            }
            kind = TokKind::Comment;
        } else if c == b'#' && bytes.get(i + 1) != Some(&b'{') {
            i = line_end(bytes, i);
            kind = TokKind::HashComment;
        } else if c == b'"' || c == b'`' || c == b'\'' {
            i += 1;
            while i < bytes.len() && bytes[i] != c {
                if bytes[i] == b'\\' {
                    i += 1;
                } else if bytes[i] == b'\n' {
                    if c != b'`' {
                        break;
                    }
                    line += 1;
                }
                i += 1;
            }
            i = (i + 1).min(bytes.len());
            kind = if c == b'\'' {
                TokKind::SingleQuoted
            } else {
                TokKind::Str
            };
        } else if c.is_ascii_digit() {
            while i < bytes.len() {
                let d = bytes[i];
                let exponent_sign = (d == b'+' || d == b'-') && matches!(bytes[i - 1], b'e' | b'E');
                let decimal_point = d == b'.' && bytes.get(i + 1) != Some(&b'.');
                if d.is_ascii_alphanumeric() || d == b'_' || decimal_point || exponent_sign {
                    i += 1;
                } else {
                    break;
                }
            }
            kind = TokKind::Number;
        } else if c.is_ascii_alphabetic() || c == b'_' || c >= 0x80 {
            while i < bytes.len()
                && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_' || bytes[i] >= 0x80)
            {
                i += 1;
            }
            kind = TokKind::Ident;
        } else {
            let len = PUNCT
                .iter()
                .find(|p| bytes[i..].starts_with(p.as_bytes()))
                .map_or(1, |p| p.len());
            i += len;
            kind = TokKind::Punct;
        }
        while !text.is_char_boundary(i.min(text.len())) {
            i += 1;
        }
        i = i.min(text.len());
        tokens.push(Token {
            kind,
            span: Span::new(start, i),
            line: start_line,
        });
    }
    tokens
}

fn line_end(bytes: &[u8], from: usize) -> usize {
    bytes[from..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(bytes.len(), |p| from + p)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<(TokKind, &str)> {
        lex(text)
            .into_iter()
            .map(|t| (t.kind, &text[t.span.range()]))
            .collect()
    }

    #[test]
    fn lexes_python_habits() {
        let toks = kinds("x = 'palm' # note\nfor i in 0..4 { y = 1.5e-3; }");
        assert_eq!(toks[2], (TokKind::SingleQuoted, "'palm'"));
        assert_eq!(toks[3], (TokKind::HashComment, "# note"));
        assert!(toks.contains(&(TokKind::Punct, "..")));
        assert!(toks.contains(&(TokKind::Number, "1.5e-3")));
        assert_eq!(lex("a\nb")[1].line, 1);
    }

    #[test]
    fn never_panics_on_bytes() {
        let text =
            String::from_utf8_lossy(&[0xff, b'"', 0xe2, 0x82, b'#', b'\'', 0xc3]).to_string();
        let _ = lex(&text);
    }
}
