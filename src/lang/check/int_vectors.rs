//! An int component of a vector that is stored (`let v = [1, 2, 3];`, a
//! helper's argument or result) stays an int in Rhai, whose arrays hold
//! any value; read back (`v[0] / 2`) it divides as an int there and as a
//! float in lingo, whose vectors hold floats. The fuzzer found it. A
//! vector used at once (a setter's argument, `norm([1, 2, 3])`, the
//! controller's result, arithmetic) agrees, so only stored ones are asked
//! to be written with floats.

use crate::lang::diagnostic::{Applicability, Code, Diagnostic, Edit};
use crate::lang::ir::{Block, Expr, Function, Place, Stmt, TExpr};
use crate::lang::lexer::{lex, TokKind};
use crate::lang::source::{SourceText, Span};

/// Diagnostics for every stored vector of `f` with an int component.
pub(super) fn check_function(
    f: &Function,
    is_entry: bool,
    src: &SourceText,
    out: &mut Vec<Diagnostic>,
) {
    let mut w = Walk {
        src,
        out,
        helper: !is_entry,
    };
    if w.helper {
        if let Some(t) = &f.body.tail {
            w.stored(t);
        }
    }
    w.block(&f.body);
}

struct Walk<'a> {
    src: &'a SourceText,
    out: &'a mut Vec<Diagnostic>,
    /// A helper's results are stored by its caller.
    helper: bool,
}

impl Walk<'_> {
    fn block(&mut self, b: &Block) {
        for s in &b.stmts {
            match s {
                Stmt::Let(_, e) => {
                    self.stored(e);
                    self.expr(e);
                }
                Stmt::Assign(place, op, e) => {
                    if matches!(place, Place::Local(_)) && op.is_none() {
                        self.stored(e);
                    }
                    if let Place::Index(_, i) = place {
                        self.expr(i);
                    }
                    self.expr(e);
                }
                Stmt::Return(e) => {
                    if self.helper {
                        self.stored(e);
                    }
                    self.expr(e);
                }
                Stmt::Expr(e) => self.expr(e),
                Stmt::For { body, .. } => self.block(body),
                Stmt::Break | Stmt::Continue => {}
            }
        }
        if let Some(t) = &b.tail {
            self.expr(t);
        }
    }

    fn expr(&mut self, e: &TExpr) {
        match &e.kind {
            Expr::Call(_, args) => {
                for a in args {
                    self.stored(a);
                    self.expr(a);
                }
            }
            Expr::If(c, t, f) => {
                self.expr(c);
                self.block(t);
                self.block(f);
            }
            Expr::Block(b) => self.block(b),
            Expr::VecLit(items) | Expr::Builtin(_, items) | Expr::Schema(_, items) => {
                items.iter().for_each(|x| self.expr(x))
            }
            Expr::ToFloat(x) | Expr::Neg(x) | Expr::Not(x) | Expr::Swizzle { base: x, .. } => {
                self.expr(x)
            }
            Expr::Binary(_, a, b) | Expr::And(a, b) | Expr::Or(a, b) | Expr::Index(a, b) => {
                self.expr(a);
                self.expr(b);
            }
            _ => {}
        }
    }

    /// `e` is stored: every vector literal it can yield must be floats.
    fn stored(&mut self, e: &TExpr) {
        match &e.kind {
            Expr::VecLit(items) if items.iter().any(|x| matches!(x.kind, Expr::ToFloat(_))) => {
                self.report(e.span)
            }
            Expr::If(_, t, f) => {
                for b in [t, f] {
                    if let Some(t) = &b.tail {
                        self.stored(t);
                    }
                }
            }
            Expr::Block(b) => {
                if let Some(t) = &b.tail {
                    self.stored(t);
                }
            }
            _ => {}
        }
    }

    fn report(&mut self, span: Span) {
        let mut d = Diagnostic::error(
            Code::TypeMismatch,
            span,
            "this vector has int components, and it is stored",
        )
        .with_label("int component")
        .with_help(
            "lingo's vectors hold floats, but Rhai would keep these ints, so reading one back (`v[0] / 2`) would differ; write them as floats",
        );
        if let Some(edits) = float_edits(self.src, span.start) {
            d = d.with_fix_edits(
                "write the ints as floats",
                edits,
                Applicability::MachineApplicable,
            );
        }
        self.out.push(d);
    }
}

/// `N` → `N.0` for every int literal of the `[...]` starting at `open`.
fn float_edits(src: &SourceText, open: usize) -> Option<Vec<Edit>> {
    let text = src.text();
    if !text[open..].starts_with('[') {
        return None;
    }
    let mut depth = 0usize;
    let mut close = None;
    for (i, c) in text[open..].char_indices() {
        match c {
            '[' => depth += 1,
            ']' => {
                depth -= 1;
                if depth == 0 {
                    close = Some(open + i);
                    break;
                }
            }
            _ => {}
        }
    }
    let close = close?;
    let inner = &text[open..close];
    let edits: Vec<Edit> = lex(inner)
        .into_iter()
        .filter(|t| t.kind == TokKind::Number)
        .filter(|t| {
            let n = &inner[t.span.range()];
            n.chars().all(|c| c.is_ascii_digit() || c == '_')
        })
        .map(|t| Edit {
            span: Span::point(open + t.span.end),
            replacement: ".0".into(),
        })
        .collect();
    (!edits.is_empty()).then_some(edits)
}
