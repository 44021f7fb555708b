//! The static operation bound: an upper limit on the operations one call
//! can execute. Every loop has a constant range and no function recurses,
//! so the bound is a finite sum; the run-time charge of the compiled loops
//! is a second wall.
//!
//! Every sum and product saturates: a loop of `i64::MAX` trips inside an
//! expression once wrapped a plain `+` to "8 operations". `u64::MAX` means
//! "more than can be counted" and is always over budget.
//!
//! The run-time wall: each loop trip charges one against the program's
//! *trip bound* — the same sum with every operation but a loop trip
//! counted as 0 (an `if` takes its larger branch, loops multiply). Any run
//! makes at most that many trips, and the trip bound is at most the
//! operation bound, so the wall never stops a program the checker
//! accepted, and no run of an accepted program can outlast its bound even
//! if the bound were wrong. (Charging each trip its body's cost instead is
//! not sound: an `if` whose cheap branch holds a loop would be charged for
//! both.)

use crate::lang::ir::{trip_count, Block, Expr, Program, Stmt, TExpr};
use crate::lang::types::Ty;

/// The bound for one call of the program's entry.
pub(crate) fn operation_bound(p: &Program) -> u64 {
    Costs::new(p, false).function(p.entry)
}

/// The most loop trips one call of the entry can make.
pub(crate) fn trip_bound(p: &Program) -> u64 {
    Costs::new(p, true).function(p.entry)
}

/// Function costs, memoised (a function is costed once however often it
/// is called). `trips`: count loop trips only.
struct Costs<'p> {
    p: &'p Program,
    trips: bool,
    memo: Vec<Option<u64>>,
}

impl<'p> Costs<'p> {
    fn new(p: &'p Program, trips: bool) -> Self {
        Self {
            p,
            trips,
            memo: vec![None; p.functions.len()],
        }
    }

    /// What one operation of `n` values costs in this count.
    fn unit(&self, n: u64) -> u64 {
        if self.trips {
            0
        } else {
            n
        }
    }

    fn function(&mut self, f: usize) -> u64 {
        if let Some(c) = self.memo[f] {
            return c;
        }
        self.memo[f] = Some(u64::MAX); // a cycle cannot occur; be safe if it did
        let p = self.p;
        let c = self
            .block(&p.functions[f].body)
            .saturating_add(self.unit(1));
        self.memo[f] = Some(c);
        c
    }

    fn block(&mut self, b: &Block) -> u64 {
        let mut c: u64 = 0;
        for s in &b.stmts {
            c = c.saturating_add(self.stmt(s));
        }
        if let Some(t) = &b.tail {
            c = c.saturating_add(self.expr(t));
        }
        c
    }

    fn stmt(&mut self, s: &Stmt) -> u64 {
        let one = self.unit(1);
        match s {
            Stmt::Let(_, e) | Stmt::Expr(e) | Stmt::Return(e) => self.expr(e).saturating_add(one),
            Stmt::Assign(place, _, e) => {
                let idx = match place {
                    crate::lang::ir::Place::Index(_, i) => self.expr(i),
                    _ => 0,
                };
                self.expr(e).saturating_add(idx).saturating_add(one)
            }
            // A trip costs its body and one step (a trip, in both counts).
            Stmt::For {
                start,
                end,
                inclusive,
                body,
                ..
            } => trip_count(*start, *end, *inclusive)
                .saturating_mul(self.block(body).saturating_add(1)),
            Stmt::Break | Stmt::Continue => one,
        }
    }

    fn expr(&mut self, e: &TExpr) -> u64 {
        let own = self.unit(width(e.ty));
        let children: u64 = match &e.kind {
            Expr::Float(_)
            | Expr::Int(_)
            | Expr::Bool(_)
            | Expr::Name { .. }
            | Expr::Unit
            | Expr::Local(_) => 0,
            Expr::VecLit(items) | Expr::Builtin(_, items) | Expr::Schema(_, items) => items
                .iter()
                .map(|x| self.expr(x).saturating_add(self.unit(width(x.ty))))
                .fold(0, u64::saturating_add),
            Expr::Call(f, items) => {
                let mut c = self.function(*f);
                for x in items {
                    c = c.saturating_add(self.expr(x));
                }
                c
            }
            Expr::ToFloat(x) | Expr::Neg(x) | Expr::Not(x) | Expr::Swizzle { base: x, .. } => {
                self.expr(x)
            }
            Expr::Binary(_, a, b) | Expr::And(a, b) | Expr::Or(a, b) | Expr::Index(a, b) => {
                self.expr(a).saturating_add(self.expr(b))
            }
            Expr::If(c, t, f) => {
                let branch = self.block(t).max(self.block(f));
                self.expr(c).saturating_add(branch)
            }
            Expr::Block(b) => self.block(b),
        };
        own.saturating_add(children)
    }
}

fn width(t: Ty) -> u64 {
    t.vec_dim().map_or(1, u64::from)
}
