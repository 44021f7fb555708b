//! `return`, `break` and `continue` may not leave an `if` or block whose
//! value is used (`let x = if c { return a; } else { 1.0 };`).
//!
//! Rhai allows it; lingo's compiler evaluates a value-yielding expression
//! in a closure that returns a number, so it has nowhere to send the jump.
//! Rejecting it here keeps the promise that whatever the checker accepts
//! compiles and means what it means in Rhai. The walk mirrors the
//! compiler's own split between code run for its effect (statements, a
//! function's final `if`) and code run for its value.

use crate::lang::diagnostic::{Code, Diagnostic};
use crate::lang::ir::{visit_expr, Block, Expr, Function, Stmt, TExpr};
use crate::lang::source::Span;
use crate::lang::types::Ty;

/// Diagnostics for every jump that leaves a used value in `f`.
pub(super) fn check_function(f: &Function, out: &mut Vec<Diagnostic>) {
    let mut w = Walk { ret: f.ret, out };
    w.tail_block(&f.body);
}

struct Walk<'o> {
    ret: Ty,
    out: &'o mut Vec<Diagnostic>,
}

impl Walk<'_> {
    /// A block whose tail is the function's result (`write_result`).
    fn tail_block(&mut self, b: &Block) {
        self.stmts(&b.stmts);
        if let Some(t) = &b.tail {
            match &t.kind {
                Expr::If(c, then, els) if t.ty == self.ret || t.ty == Ty::Unit => {
                    self.value(c);
                    self.tail_block(then);
                    self.tail_block(els);
                }
                Expr::Block(inner) => self.tail_block(inner),
                _ if self.ret == Ty::Unit => self.effect(t),
                _ => self.value(t),
            }
        }
    }

    fn stmts(&mut self, stmts: &[Stmt]) {
        for s in stmts {
            match s {
                Stmt::Let(_, e) | Stmt::Return(e) => self.value(e),
                Stmt::Assign(place, _, e) => {
                    if let crate::lang::ir::Place::Index(_, i) = place {
                        self.value(i);
                    }
                    self.value(e);
                }
                Stmt::Expr(e) => self.effect(e),
                Stmt::For { body, .. } => self.effect_block(body),
                Stmt::Break | Stmt::Continue => {}
            }
        }
    }

    /// A block run for its effect: its tail is a statement too.
    fn effect_block(&mut self, b: &Block) {
        self.stmts(&b.stmts);
        if let Some(t) = &b.tail {
            self.effect(t);
        }
    }

    fn effect(&mut self, e: &TExpr) {
        match &e.kind {
            Expr::If(c, then, els) => {
                self.value(c);
                self.effect_block(then);
                self.effect_block(els);
            }
            Expr::Block(b) => self.effect_block(b),
            Expr::Schema(_, args) | Expr::Call(_, args) => args.iter().for_each(|a| self.value(a)),
            _ => self.value(e),
        }
    }

    /// An expression whose value is used: every `if` or block inside it
    /// must yield normally.
    fn value(&mut self, e: &TExpr) {
        let mut blocks: Vec<&Block> = Vec::new();
        visit_shallow(e, &mut |x| match &x.kind {
            Expr::If(_, t, f) => {
                blocks.push(t);
                blocks.push(f);
            }
            Expr::Block(b) => blocks.push(b),
            _ => {}
        });
        for b in blocks {
            if let Some(span) = escaping_jump(b, false) {
                let span = if span == UNPLACED { e.span } else { span };
                self.out.push(
                    Diagnostic::error(
                        Code::FlowInValue,
                        span,
                        "this jump would leave an expression whose value is used",
                    )
                    .with_label("leaves the value")
                    .with_secondary(e.span, "the value is used here")
                    .with_help(
                        "declare the variable first (`let x = 0.0;`), then use an `if` \
                         statement whose branches assign it or `return`",
                    ),
                );
            }
            // Values nested in the block's own statements.
            self.stmts(&b.stmts);
            if let Some(t) = &b.tail {
                self.value(t);
            }
        }
    }
}

/// Visit `e` and the expressions inside it, but not into the blocks of
/// `if`s and block expressions (whose contents `Walk::value` handles).
fn visit_shallow<'e>(e: &'e TExpr, f: &mut dyn FnMut(&'e TExpr)) {
    f(e);
    match &e.kind {
        Expr::VecLit(items)
        | Expr::Builtin(_, items)
        | Expr::Schema(_, items)
        | Expr::Call(_, items) => items.iter().for_each(|x| visit_shallow(x, f)),
        Expr::ToFloat(x) | Expr::Neg(x) | Expr::Not(x) | Expr::Swizzle { base: x, .. } => {
            visit_shallow(x, f)
        }
        Expr::Binary(_, a, b) | Expr::And(a, b) | Expr::Or(a, b) | Expr::Index(a, b) => {
            visit_shallow(a, f);
            visit_shallow(b, f);
        }
        Expr::If(c, _, _) => visit_shallow(c, f),
        _ => {}
    }
}

/// IR jumps carry no span; such a hit is reported at the value.
const UNPLACED: Span = Span {
    start: usize::MAX,
    end: usize::MAX,
};

/// The first `return` in `b`, or `break`/`continue` not inside a loop of
/// `b`, searching statements and the expressions within them.
fn escaping_jump(b: &Block, in_loop: bool) -> Option<Span> {
    let mut found = None;
    for s in &b.stmts {
        let hit = match s {
            Stmt::Return(e) => Some(e.span),
            Stmt::Break | Stmt::Continue if !in_loop => Some(UNPLACED),
            Stmt::For { body, .. } => escaping_jump(body, true),
            Stmt::Let(_, e) | Stmt::Expr(e) | Stmt::Assign(_, _, e) => nested(e, in_loop),
            Stmt::Break | Stmt::Continue => None,
        };
        if hit.is_some() {
            found = hit;
            break;
        }
    }
    found.or_else(|| b.tail.as_ref().and_then(|t| nested(t, in_loop)))
}

fn nested(e: &TExpr, in_loop: bool) -> Option<Span> {
    let mut hit = None;
    visit_expr(e, &mut |x| {
        if hit.is_none() {
            if let Expr::If(_, t, f) = &x.kind {
                hit = escaping_jump(t, in_loop).or_else(|| escaping_jump(f, in_loop));
            } else if let Expr::Block(b) = &x.kind {
                hit = escaping_jump(b, in_loop);
            }
        }
    });
    hit
}
