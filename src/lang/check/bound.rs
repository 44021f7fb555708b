//! The static operation bound: an upper limit on the operations one call
//! can execute. Every loop has a constant range and no function recurses,
//! so the bound is a finite sum; the runtime budget is a second wall.

use crate::lang::ir::{Block, Expr, Program, Stmt, TExpr};
use crate::lang::types::Ty;

/// The bound for one call of the program's entry.
pub(super) fn operation_bound(p: &Program) -> u64 {
    let mut memo: Vec<Option<u64>> = vec![None; p.functions.len()];
    function_cost(p, p.entry, &mut memo)
}

fn function_cost(p: &Program, f: usize, memo: &mut Vec<Option<u64>>) -> u64 {
    if let Some(c) = memo[f] {
        return c;
    }
    memo[f] = Some(u64::MAX); // a cycle cannot occur; be safe if it did
    let c = block_cost(p, &p.functions[f].body, memo).saturating_add(1);
    memo[f] = Some(c);
    c
}

fn block_cost(p: &Program, b: &Block, memo: &mut Vec<Option<u64>>) -> u64 {
    let mut c: u64 = 0;
    for s in &b.stmts {
        c = c.saturating_add(stmt_cost(p, s, memo));
    }
    if let Some(t) = &b.tail {
        c = c.saturating_add(expr_cost(p, t, memo));
    }
    c
}

fn stmt_cost(p: &Program, s: &Stmt, memo: &mut Vec<Option<u64>>) -> u64 {
    match s {
        Stmt::Let(_, e) | Stmt::Expr(e) | Stmt::Return(e) => {
            expr_cost(p, e, memo).saturating_add(1)
        }
        Stmt::Assign(place, _, e) => {
            let idx = match place {
                crate::lang::ir::Place::Index(_, i) => expr_cost(p, i, memo),
                _ => 0,
            };
            expr_cost(p, e, memo).saturating_add(idx).saturating_add(1)
        }
        Stmt::For {
            start, end, body, ..
        } => {
            let n = end.saturating_sub(*start).max(0) as u64;
            n.saturating_mul(block_cost(p, body, memo).saturating_add(1))
        }
        Stmt::Break | Stmt::Continue => 1,
    }
}

fn width(t: Ty) -> u64 {
    t.vec_dim().map_or(1, u64::from)
}

fn expr_cost(p: &Program, e: &TExpr, memo: &mut Vec<Option<u64>>) -> u64 {
    let own = width(e.ty);
    let children: u64 = match &e.kind {
        Expr::Float(_)
        | Expr::Int(_)
        | Expr::Bool(_)
        | Expr::Name { .. }
        | Expr::Unit
        | Expr::Local(_) => 0,
        Expr::VecLit(items) | Expr::Builtin(_, items) | Expr::Schema(_, items) => {
            items
                .iter()
                .map(|x| expr_cost(p, x, memo))
                .fold(0, u64::saturating_add)
                + items.iter().map(|x| width(x.ty)).sum::<u64>()
        }
        Expr::Call(f, items) => {
            let mut c = function_cost(p, *f, memo);
            for x in items {
                c = c.saturating_add(expr_cost(p, x, memo));
            }
            c
        }
        Expr::ToFloat(x) | Expr::Neg(x) | Expr::Not(x) | Expr::Swizzle { base: x, .. } => {
            expr_cost(p, x, memo)
        }
        Expr::Binary(_, a, b) | Expr::And(a, b) | Expr::Or(a, b) | Expr::Index(a, b) => {
            expr_cost(p, a, memo).saturating_add(expr_cost(p, b, memo))
        }
        Expr::If(c, t, f) => {
            expr_cost(p, c, memo).saturating_add(block_cost(p, t, memo).max(block_cost(p, f, memo)))
        }
        Expr::Block(b) => block_cost(p, b, memo),
    };
    own.saturating_add(children)
}
