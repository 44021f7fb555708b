//! Setter, reset and plan calls are statements: used as a value (an
//! argument, an operand, a `let`'s value) they yield `()`, and Rhai would
//! still run them, in the middle of evaluating something else. The
//! compiler records them only as statements, so the checker says so
//! instead of letting the call vanish (the fuzzer found
//! `set_torso_targets(…, execute_plan(), …)` planning once in lingo and
//! twice in Rhai).

use crate::lang::diagnostic::{Code, Diagnostic};
use crate::lang::ir::{visit_expr_shallow, Block, Expr, Function, Place, Stmt, TExpr};
use crate::lang::schema::{FunctionKind, Schema};

/// Diagnostics for every reward-API call of `f` used as a value.
pub(super) fn check_function(f: &Function, schema: &Schema, out: &mut Vec<Diagnostic>) {
    Walk { schema, out }.block(&f.body);
}

struct Walk<'a> {
    schema: &'a Schema,
    out: &'a mut Vec<Diagnostic>,
}

impl Walk<'_> {
    fn block(&mut self, b: &Block) {
        self.stmts(&b.stmts);
        if let Some(t) = &b.tail {
            self.statement(t);
        }
    }

    fn stmts(&mut self, stmts: &[Stmt]) {
        for s in stmts {
            match s {
                Stmt::Expr(e) => self.statement(e),
                Stmt::Let(_, e) | Stmt::Return(e) => self.value(e),
                Stmt::Assign(place, _, e) => {
                    if let Place::Index(_, i) = place {
                        self.value(i);
                    }
                    self.value(e);
                }
                Stmt::For { body, .. } => self.block(body),
                Stmt::Break | Stmt::Continue => {}
            }
        }
    }

    /// An expression in statement position (a block's tail counts: its
    /// value, if used, is checked by the caller's `value`).
    fn statement(&mut self, e: &TExpr) {
        match &e.kind {
            Expr::Schema(_, args) | Expr::Call(_, args) => args.iter().for_each(|a| self.value(a)),
            Expr::If(c, t, f) => {
                self.value(c);
                self.block(t);
                self.block(f);
            }
            Expr::Block(b) => self.block(b),
            _ => self.value(e),
        }
    }

    fn value(&mut self, e: &TExpr) {
        let mut blocks: Vec<&Block> = Vec::new();
        visit_expr_shallow(e, &mut |x| match &x.kind {
            Expr::Schema(i, _) if self.is_api(*i) => {
                let name = &self.schema.functions[*i].name;
                self.out.push(
                    Diagnostic::error(
                        Code::ApiCallAsValue,
                        x.span,
                        format!("`{name}` is a statement, not a value"),
                    )
                    .with_label("used as a value")
                    .with_help(format!("call `{name}(...);` on its own line")),
                );
            }
            Expr::If(_, t, f) => {
                blocks.push(t);
                blocks.push(f);
            }
            Expr::Block(b) => blocks.push(b),
            _ => {}
        });
        for b in blocks {
            // A value block's statements are statements; its tail is
            // the value.
            self.stmts(&b.stmts);
            if let Some(t) = &b.tail {
                self.value(t);
            }
        }
    }

    fn is_api(&self, i: usize) -> bool {
        self.schema.functions[i].kind != FunctionKind::Host
    }
}
