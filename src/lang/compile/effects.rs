//! What evaluating an expression can do besides yielding a value, which
//! the compiler must order as Rhai does.
//!
//! **Jumps.** A `return`, `break` or `continue` inside an `if` or block
//! whose value is used, as in `let x = if c { return a; } else { 1.0 };`,
//! which Rhai runs.
//!
//! A closure computing a value returns a number and has nowhere to send a
//! jump, so such a jump sets `Frame::unwind` instead; the enclosing
//! statement evaluates its values into temporaries first, sees the flag
//! and turns it back into a [`Flow`](super::Flow), before any store. Only
//! code this analysis marks pays for the checks: programs without such
//! jumps compile exactly as before.
//!
//! **Assignments.** A block inside an expression may assign a variable
//! that an earlier operand reads: `a + { a = 2.0; 1.0 }`. Rhai passes a
//! variable operand by reference and reads it when the operator runs,
//! after every operand, so that is 3.0; the compiler defers such reads the
//! same way (`Compiler::defer_reads`), again only where this analysis
//! finds an assignment inside a value.

use crate::lang::ir::{visit_expr, visit_expr_shallow, Block, Expr, Place, Program, Stmt, TExpr};

/// Whether any function of `p` has a jump that can leave a value.
pub(super) fn program_has_value_jumps(p: &Program) -> bool {
    p.functions.iter().any(|f| block_has_value_jumps(&f.body))
}

fn block_has_value_jumps(b: &Block) -> bool {
    let mut found = false;
    crate::lang::ir::visit_exprs(b, &mut |e| match &e.kind {
        Expr::If(_, t, x) => found |= escapes(t, false) || escapes(x, false),
        Expr::Block(inner) => found |= escapes(inner, false),
        _ => {}
    });
    found
}

/// Whether evaluating `e` for its value may set the unwind flag: an `if`
/// or block inside it (not inside their own statements, whose jumps their
/// statements handle) has a jump that leaves it.
pub(super) fn value_may_jump(e: &TExpr) -> bool {
    let mut found = false;
    visit_expr_shallow(e, &mut |x| match &x.kind {
        Expr::If(_, t, f) => found |= escapes(t, false) || escapes(f, false),
        Expr::Block(b) => found |= escapes(b, false),
        _ => {}
    });
    found
}

/// Whether a jump in `b` leaves it: any `return`, and `break`/`continue`
/// not inside a loop of `b`, in its statements or the values within them.
pub(super) fn escapes(b: &Block, in_loop: bool) -> bool {
    b.stmts.iter().any(|s| match s {
        Stmt::Return(_) => true,
        Stmt::Break | Stmt::Continue => !in_loop,
        Stmt::For { body, .. } => escapes(body, true),
        Stmt::Let(_, e) | Stmt::Expr(e) => nested(e, in_loop),
        Stmt::Assign(place, _, e) => {
            nested(e, in_loop) || matches!(place, Place::Index(_, i) if nested(i, in_loop))
        }
    }) || b.tail.as_ref().is_some_and(|t| nested(t, in_loop))
}

fn nested(e: &TExpr, in_loop: bool) -> bool {
    let mut hit = false;
    visit_expr(e, &mut |x| {
        if !hit {
            hit = match &x.kind {
                Expr::If(_, t, f) => escapes(t, in_loop) || escapes(f, in_loop),
                Expr::Block(b) => escapes(b, in_loop),
                _ => false,
            };
        }
    });
    hit
}

/// Whether any `if` or block used as a value in `p` assigns a variable.
pub(super) fn program_has_value_assigns(p: &Program) -> bool {
    p.functions.iter().any(|f| {
        let mut found = false;
        crate::lang::ir::visit_exprs(&f.body, &mut |e| found |= value_assigns(e));
        found
    })
}

/// Whether evaluating `e` may assign a variable: an `if` or block inside
/// it has an assignment, at any depth.
pub(super) fn value_assigns(e: &TExpr) -> bool {
    let mut found = false;
    visit_expr(e, &mut |x| match &x.kind {
        Expr::If(_, t, f) => found |= block_assigns(t) || block_assigns(f),
        Expr::Block(b) => found |= block_assigns(b),
        _ => {}
    });
    found
}

fn block_assigns(b: &Block) -> bool {
    b.stmts.iter().any(|s| match s {
        Stmt::Assign(..) => true,
        Stmt::For { body, .. } => block_assigns(body),
        Stmt::Let(_, e) | Stmt::Expr(e) | Stmt::Return(e) => value_assigns(e),
        Stmt::Break | Stmt::Continue => false,
    }) || b.tail.as_ref().is_some_and(value_assigns)
}
