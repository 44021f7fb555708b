//! Checking statements and blocks.

use rhai::{ASTFlags, Expr as RExpr, Stmt as RStmt};

use super::{error_expr, unify, Checker, FnCx};
use crate::lang::diagnostic::{Code, Diagnostic};
use crate::lang::ir::{BinOp, Block, Expr, Place, Stmt, TExpr};
use crate::lang::source::Span;
use crate::lang::types::Ty;

/// A checked block with its type and whether it always returns.
pub(super) struct Checked {
    pub block: Block,
    pub ty: Ty,
    pub diverges: bool,
}

impl<'a> Checker<'a> {
    /// Check a block; its last statement, if an expression, is its value.
    pub(super) fn block(&mut self, cx: &mut FnCx, stmts: &[&'a RStmt]) -> Checked {
        cx.push_scope();
        let mut block = Block::default();
        let last = stmts.iter().rposition(|s| !matches!(s, RStmt::Noop(_)));
        for (i, s) in stmts.iter().enumerate() {
            if Some(i) == last && is_value_statement(s) {
                block.tail = Some(self.tail(cx, s));
            } else {
                self.stmt(cx, s, &mut block.stmts);
            }
        }
        cx.pop_scope();
        let diverges = diverges(&block);
        let ty = block.tail.as_ref().map_or(Ty::Unit, |t| t.ty);
        Checked {
            block,
            ty,
            diverges,
        }
    }

    fn tail(&mut self, cx: &mut FnCx, s: &'a RStmt) -> TExpr {
        match s {
            RStmt::If(fc, pos) => self.if_expr(cx, fc, self.span(*pos), IfUse::Tail),
            RStmt::FnCall(fc, pos) => self.call(cx, fc, *pos, None),
            RStmt::Expr(e) => self.expr(cx, e),
            RStmt::Block(b) => self.block_expr(cx, b),
            _ => unreachable!("is_value_statement admits only these"),
        }
    }

    pub(super) fn block_expr(&mut self, cx: &mut FnCx, b: &'a rhai::StmtBlock) -> TExpr {
        let stmts: Vec<&RStmt> = b.statements().iter().collect();
        let span = self.span(b.position());
        let checked = self.block(cx, &stmts);
        TExpr {
            ty: checked.ty,
            kind: Expr::Block(Box::new(checked.block)),
            span,
        }
    }

    /// `if` as an expression. In a tail position an `if` whose branches
    /// disagree and one of which yields `()` is a statement, as in Rhai.
    pub(super) fn if_expr(
        &mut self,
        cx: &mut FnCx,
        fc: &'a rhai::FlowControl,
        span: Span,
        use_: IfUse,
    ) -> TExpr {
        let cond = self.condition(cx, &fc.expr);
        let then_stmts: Vec<&RStmt> = fc.body.statements().iter().collect();
        let else_stmts: Vec<&RStmt> = fc.branch.statements().iter().collect();
        let mut then = self.block(cx, &then_stmts);
        let mut els = self.block(cx, &else_stmts);
        let ty = if then.diverges {
            els.ty
        } else if els.diverges {
            then.ty
        } else {
            match unify(then.ty, els.ty) {
                Some(t) => t,
                None if use_ == IfUse::Statement => Ty::Unit,
                None if use_ == IfUse::Tail && (then.ty == Ty::Unit || els.ty == Ty::Unit) => {
                    Ty::Unit
                }
                None => {
                    let d = if else_stmts.is_empty() {
                        Diagnostic::error(
                            Code::TypeMismatch,
                            span,
                            format!(
                                "this `if` has no `else`, so it yields `()` when false, not `{}`",
                                then.ty
                            ),
                        )
                        .with_label("`if` without `else` used as a value")
                        .with_help("add an `else` branch with a value of the same type")
                    } else {
                        let d = Diagnostic::error(
                            Code::TypeMismatch,
                            span,
                            format!(
                                "`if` branches have different types: `{}` and `{}`",
                                then.ty, els.ty
                            ),
                        )
                        .with_label("branches disagree");
                        match (then.ty, els.ty) {
                            (Ty::Int, Ty::Float) => {
                                super::int_float_help(d, then.block.tail.as_ref(), self.src)
                            }
                            (Ty::Float, Ty::Int) => {
                                super::int_float_help(d, els.block.tail.as_ref(), self.src)
                            }
                            _ => d,
                        }
                    };
                    self.error(d);
                    Ty::Error
                }
            }
        };
        if ty == Ty::Float {
            coerce_tail(&mut then.block);
            coerce_tail(&mut els.block);
        }
        TExpr {
            kind: Expr::If(Box::new(cond), Box::new(then.block), Box::new(els.block)),
            ty,
            span,
        }
    }

    pub(super) fn condition(&mut self, cx: &mut FnCx, e: &'a RExpr) -> TExpr {
        let cond = self.expr(cx, e);
        if cond.ty != Ty::Bool && cond.ty != Ty::Error {
            self.error(
                Diagnostic::error(
                    Code::TypeMismatch,
                    cond.span,
                    format!("a condition must be `bool`, not `{}`", cond.ty),
                )
                .with_label("not a bool")
                .with_help("compare explicitly, e.g. `x > 0.0`"),
            );
        }
        cond
    }

    fn stmt(&mut self, cx: &mut FnCx, s: &'a RStmt, out: &mut Vec<Stmt>) {
        match s {
            RStmt::Noop(_) => {}
            RStmt::Var(x, flags, pos) => self.let_stmt(
                cx,
                &x.0,
                &x.1,
                flags.intersects(ASTFlags::CONSTANT),
                *pos,
                out,
            ),
            RStmt::Assignment(x) => self.assign(cx, &x.0, &x.1, out),
            RStmt::FnCall(fc, pos) => {
                let e = self.call(cx, fc, *pos, None);
                out.push(Stmt::Expr(e));
            }
            RStmt::Expr(e) => {
                let e = self.expr(cx, e);
                out.push(Stmt::Expr(e));
            }
            RStmt::Block(b) => {
                let e = self.block_expr(cx, b);
                out.push(Stmt::Expr(e));
            }
            RStmt::If(fc, pos) => {
                let e = self.if_expr(cx, fc, self.span(*pos), IfUse::Statement);
                out.push(Stmt::Expr(e));
            }
            RStmt::For(x, pos) => self.for_stmt(cx, &x.0, x.1.as_ref(), &x.2, self.span(*pos), out),
            RStmt::While(fc, pos) | RStmt::Do(fc, _, pos) => {
                let word = if matches!(s, RStmt::Do(..)) {
                    "do"
                } else if matches!(fc.expr, RExpr::Unit(_)) {
                    "loop"
                } else {
                    "while"
                };
                self.error(
                    Diagnostic::error(Code::UnboundedLoop, self.span(*pos), format!("`{word}` loops are not allowed"))
                        .with_label("may run forever")
                        .with_help("use `for i in 0..N { ... }` with a constant N; a controller is called again every step, so state machines need no loop"),
                );
            }
            RStmt::BreakLoop(value, flags, pos) => {
                let span = self.span(*pos);
                if cx.loop_depth == 0 {
                    self.error(
                        Diagnostic::error(
                            Code::Unsupported,
                            span,
                            "`break`/`continue` outside a loop",
                        )
                        .with_label("not in a `for` loop"),
                    );
                } else if value.is_some() {
                    self.error(
                        Diagnostic::error(
                            Code::Unsupported,
                            span,
                            "`break` with a value is not supported",
                        )
                        .with_label("break value"),
                    );
                } else if flags.intersects(ASTFlags::BREAK) {
                    out.push(Stmt::Break);
                } else {
                    out.push(Stmt::Continue);
                }
            }
            RStmt::Return(value, flags, pos) => {
                let span = self.span(*pos);
                if flags.intersects(ASTFlags::BREAK) {
                    self.error(
                        Diagnostic::error(Code::Unsupported, span, "`throw` is not supported")
                            .with_label("exceptions do not exist in lingo")
                            .with_help("return a safe action instead"),
                    );
                    return;
                }
                let e = match value {
                    Some(v) => self.expr(cx, v),
                    None => TExpr {
                        kind: Expr::Unit,
                        ty: Ty::Unit,
                        span,
                    },
                };
                cx.returns.push((e.ty, e.span));
                out.push(Stmt::Return(e));
            }
            RStmt::Switch(_, pos) => self.error(
                Diagnostic::error(
                    Code::Unsupported,
                    self.span(*pos),
                    "`switch` is not supported",
                )
                .with_label("switch")
                .with_help("write an `if` / `else if` chain"),
            ),
            RStmt::TryCatch(_, pos) => self.error(
                Diagnostic::error(
                    Code::Unsupported,
                    self.span(*pos),
                    "`try`/`catch` is not supported",
                )
                .with_label("exceptions do not exist in lingo"),
            ),
            #[allow(unreachable_patterns)]
            _ => self.error(
                Diagnostic::error(
                    Code::Closure,
                    self.span(s.position()),
                    "closures are not part of lingo",
                )
                .with_label("captured variables"),
            ),
        }
    }

    fn let_stmt(
        &mut self,
        cx: &mut FnCx,
        ident: &rhai::Ident,
        init: &'a RExpr,
        constant: bool,
        pos: rhai::Position,
        out: &mut Vec<Stmt>,
    ) {
        let name_span = self.span(ident.pos);
        let _ = pos;
        let declared_with_value = self.src.text()[name_span.end.min(self.src.text().len())..]
            .trim_start()
            .starts_with('=');
        if matches!(init, RExpr::Unit(_)) && !declared_with_value {
            self.error(
                Diagnostic::error(
                    Code::Uninitialised,
                    name_span,
                    format!("`{}` is declared without a value", ident.name),
                )
                .with_label("no initial value")
                .with_help(format!(
                    "write `let {} = 0.0;` (or the value it starts with)",
                    ident.name
                )),
            );
            cx.declare(&ident.name, Ty::Error, true);
            return;
        }
        let is_none =
            matches!(init, RExpr::Variable(v, ..) if v.1 == "None") && cx.lookup("None").is_none();
        if is_none || matches!(init, RExpr::Unit(_)) {
            // Python's `x = None` before an `if` that assigns `x`: the
            // local's type is known only at that assignment.
            let span = self.span(init.start_position());
            let len = if is_none { 4 } else { 2 };
            let id = cx.declare(&ident.name, Ty::Error, !constant);
            cx.unset
                .insert(id, (Span::new(span.start, span.start + len), is_none));
            return;
        }
        let value = self.expr(cx, init);
        let ty = match value.ty {
            Ty::Unit => {
                self.error(
                    Diagnostic::error(
                        Code::TypeMismatch,
                        value.span,
                        format!("`{}` would hold `()`, which is not a value", ident.name),
                    )
                    .with_label("yields ()")
                    .with_help("only numbers, bools and vectors can be stored"),
                );
                Ty::Error
            }
            Ty::Name(_) => {
                self.error(
                    Diagnostic::error(
                        Code::StringValue,
                        value.span,
                        "names cannot be stored in variables",
                    )
                    .with_label("a name")
                    .with_help("pass the name directly where it is used"),
                );
                Ty::Error
            }
            t => t,
        };
        let folded = if constant {
            self.const_int(cx, &value)
        } else {
            None
        };
        let is_int_literal = matches!(value.kind, Expr::Int(_));
        let span = value.span;
        let id = cx.declare(&ident.name, ty, !constant);
        if let Some(v) = folded {
            cx.consts.insert(id, v);
        }
        if is_int_literal {
            cx.int_inits.insert(id, span);
        }
        out.push(Stmt::Let(id, value));
    }

    fn assign(
        &mut self,
        cx: &mut FnCx,
        op: &rhai::OpAssignment,
        be: &'a rhai::BinaryExpr,
        out: &mut Vec<Stmt>,
    ) {
        // Python's `x = ...` where Rhai declares with `let x = ...`: the
        // habit of most answers in the Code-as-Policies style, whose
        // programs are mostly queries stored in names.
        if let RExpr::Variable(v, _, pos) = &be.lhs {
            if op.get_op_assignment_info().is_none() && cx.lookup(&v.1).is_none() {
                let span = self.span(*pos);
                let name = v.1.to_string();
                let rhs = self.expr(cx, &be.rhs);
                self.error(
                    Diagnostic::error(
                        Code::UnknownVariable,
                        span,
                        format!("`{name}` is assigned before it is declared"),
                    )
                    .with_label("not declared")
                    .with_help(format!(
                        "Rhai declares a variable with `let`: `let {name} = ...;`"
                    ))
                    .with_fix(
                        "declare it with `let`",
                        Span::point(span.start),
                        "let ",
                    ),
                );
                // Declared from here on, so its uses do not each report it.
                let ty = match rhs.ty {
                    Ty::Float | Ty::Int | Ty::Bool | Ty::Vec(_) => rhs.ty,
                    _ => Ty::Error,
                };
                cx.declare(&name, ty, true);
                return;
            }
        }
        let Some((place, place_ty, place_span)) = self.place(cx, &be.lhs) else {
            let _ = self.expr(cx, &be.rhs);
            return;
        };
        let local = &cx.locals[place.local().0 as usize];
        if !local.mutable {
            let name = local.name.clone();
            self.error(
                Diagnostic::error(
                    Code::AssignToConstant,
                    place_span,
                    format!("cannot assign to `{name}`"),
                )
                .with_label("a constant or loop variable")
                .with_help(format!(
                    "declare `{name}` with `let` to change it, or use a new variable"
                )),
            );
            return;
        }
        let rhs = self.expr(cx, &be.rhs);
        if let Some((init, was_none)) = cx.unset.remove(&place.local()) {
            self.first_assignment(cx, place.local(), init, was_none, &rhs);
            return;
        }
        let bin = op
            .get_op_assignment_info()
            .and_then(|(.., op_syntax)| BinOp::from_symbol(op_syntax));
        let (result_ty, value) = match bin {
            Some(b) => {
                let lhs_probe = TExpr {
                    kind: Expr::Unit,
                    ty: place_ty,
                    span: place_span,
                };
                let (ty, _, r) = self.binary_types(b, lhs_probe, rhs, place_span);
                (ty, r)
            }
            None => (rhs.ty, rhs),
        };
        if result_ty == Ty::Error || place_ty == Ty::Error {
            return;
        }
        if !result_ty.coerces_to(place_ty) {
            let name = cx.locals[place.local().0 as usize].name.clone();
            let mut d = Diagnostic::error(
                Code::TypeMismatch,
                value.span,
                format!("`{name}` is `{place_ty}`, but this assigns a `{result_ty}`"),
            )
            .with_label(format!("`{result_ty}` here"))
            .with_secondary(place_span, format!("`{place_ty}`"));
            if place_ty == Ty::Int && result_ty == Ty::Float {
                if let Some(&init) = cx.int_inits.get(&place.local()) {
                    let literal = self.src.slice(init).to_string();
                    d = d
                        .with_help(format!(
                            "`let {name} = {literal}` makes `{name}` an int; start it as a float"
                        ))
                        .with_fix(format!("write `{literal}.0`"), init, format!("{literal}.0"));
                }
            }
            self.error(d);
            return;
        }
        // `x = 1` on a float `x`: Rhai would make `x` an int from here on
        // (so `x / 2` and overflow differ); `x += 1` stays a float there.
        if bin.is_none() && place_ty == Ty::Float && value.ty == Ty::Int {
            let name = cx.locals[place.local().0 as usize].name.clone();
            let d = Diagnostic::error(
                Code::TypeMismatch,
                value.span,
                format!("`{name}` holds a float, but this assigns an `int`"),
            )
            .with_label("`int` here")
            .with_secondary(place_span, "`float`");
            self.error(super::int_float_help(d, Some(&value), self.src));
            return;
        }
        out.push(Stmt::Assign(place, bin, value));
    }

    /// The first assignment of a local declared with no value: it takes
    /// the assigned type, and the declaration gets that type's zero as its
    /// fix (the program is rejected until the fix is applied).
    fn first_assignment(
        &mut self,
        cx: &mut FnCx,
        id: crate::lang::ir::LocalId,
        init: Span,
        was_none: bool,
        rhs: &TExpr,
    ) {
        let name = cx.locals[id.0 as usize].name.clone();
        let written = if was_none { "None" } else { "()" };
        let mut d = Diagnostic::error(
            if was_none {
                Code::PythonNone
            } else {
                Code::TypeMismatch
            },
            init,
            format!("`{name}` starts as `{written}`, which a local cannot hold"),
        )
        .with_label("no value");
        // An assignment whose value has its own error says nothing of the
        // type yet; the zero is offered once that error is fixed.
        if rhs.ty != Ty::Error {
            d = d.with_secondary(rhs.span, format!("first assigned a `{}` here", rhs.ty));
        }
        match zero_of(rhs.ty) {
            Some(zero) => {
                cx.locals[id.0 as usize].ty = rhs.ty;
                d = d.with_fix(
                    format!("start `{name}` at `{zero}`, the zero of its type"),
                    init,
                    zero,
                );
            }
            None if rhs.ty == Ty::Error => {}
            None => {
                d = d.with_help(format!(
                    "a local holds a number, a bool or a vector, not a `{}`",
                    rhs.ty
                ))
            }
        }
        self.error(d);
    }

    fn for_stmt(
        &mut self,
        cx: &mut FnCx,
        var: &rhai::Ident,
        counter: Option<&rhai::Ident>,
        fc: &'a rhai::FlowControl,
        span: Span,
        out: &mut Vec<Stmt>,
    ) {
        if let Some(c) = counter {
            self.error(
                Diagnostic::error(
                    Code::Unsupported,
                    self.span(c.pos),
                    "`for (x, i) in ...` is not supported",
                )
                .with_label("counter variable")
                .with_help("write `for i in 0..N` and index with `v[i]`"),
            );
            return;
        }
        let range = match &fc.expr {
            RExpr::FnCall(call, _)
                if call.args.len() == 2 && (call.name == ".." || call.name == "..=") =>
            {
                let a = self.expr(cx, &call.args[0]);
                let b = self.expr(cx, &call.args[1]);
                match (self.const_int(cx, &a), self.const_int(cx, &b)) {
                    (Some(s), Some(e)) => Some((s, e, call.name == "..=")),
                    _ => None,
                }
            }
            _ => None,
        };
        let Some((start, end, inclusive)) = range else {
            let range_span = self.span(fc.expr.start_position());
            self.error(
                Diagnostic::error(
                    Code::NonConstantRange,
                    range_span,
                    "`for` loops must run over a constant range",
                )
                .with_label("not a constant range")
                .with_help("write `for i in 0..N` where N is a literal or a `const`")
                .with_secondary(span, "in this loop"),
            );
            return;
        };
        cx.push_scope();
        let id = cx.declare(&var.name, Ty::Int, false);
        cx.loop_depth += 1;
        let stmts: Vec<&RStmt> = fc.body.statements().iter().collect();
        let body = self.block(cx, &stmts);
        cx.loop_depth -= 1;
        cx.pop_scope();
        out.push(Stmt::For {
            var: id,
            start,
            end,
            inclusive,
            body: body.block,
        });
    }

    /// Resolve an assignment target.
    fn place(&mut self, cx: &mut FnCx, lhs: &'a RExpr) -> Option<(Place, Ty, Span)> {
        let unsupported = |this: &mut Self, span: Span| {
            this.error(
                Diagnostic::error(Code::Unsupported, span, "cannot assign to this")
                    .with_label("assignment target")
                    .with_help("assign to a variable, `v[i]`, or `v.x` / `v.xyz`"),
            );
            None
        };
        let var = |this: &mut Self,
                   cx: &mut FnCx,
                   e: &RExpr|
         -> Option<(crate::lang::ir::LocalId, Span)> {
            match e {
                RExpr::Variable(v, _, pos) => {
                    let span = this.span(*pos);
                    match cx.lookup(&v.1) {
                        Some(id) => Some((id, span)),
                        None => {
                            let _ = this.variable(cx, &v.1, span);
                            None
                        }
                    }
                }
                _ => None,
            }
        };
        match lhs {
            RExpr::Variable(..) => {
                let (id, span) = var(self, cx, lhs)?;
                Some((Place::Local(id), cx.locals[id.0 as usize].ty, span))
            }
            RExpr::Index(x, flags, pos) if flags.intersects(ASTFlags::BREAK) => {
                let span = self.span(*pos);
                let Some((id, vspan)) = var(self, cx, &x.lhs) else {
                    return if matches!(x.lhs, RExpr::Variable(..)) {
                        None
                    } else {
                        unsupported(self, span)
                    };
                };
                let base_ty = cx.locals[id.0 as usize].ty;
                let index = self.expr(cx, &x.rhs);
                let base = TExpr {
                    kind: Expr::Local(id),
                    ty: base_ty,
                    span: vspan,
                };
                let checked = self.index(cx, base, index, span);
                match checked.kind {
                    Expr::Index(_, i) => Some((Place::Index(id, *i), Ty::Float, vspan.to(span))),
                    _ => None,
                }
            }
            RExpr::Dot(x, _, _) => {
                let RExpr::Property(p, ppos) = &x.rhs else {
                    return unsupported(self, self.span(x.rhs.start_position()));
                };
                let Some((id, vspan)) = var(self, cx, &x.lhs) else {
                    return if matches!(x.lhs, RExpr::Variable(..)) {
                        None
                    } else {
                        unsupported(self, self.span(x.lhs.start_position()))
                    };
                };
                let base_ty = cx.locals[id.0 as usize].ty;
                let pspan = self.span(*ppos);
                let base = TExpr {
                    kind: Expr::Local(id),
                    ty: base_ty,
                    span: vspan,
                };
                let checked = self.property(base, &p.2, pspan);
                match checked.kind {
                    Expr::Swizzle { start, len, .. } => {
                        Some((Place::Swizzle(id, start, len), checked.ty, vspan.to(pspan)))
                    }
                    _ => None,
                }
            }
            other => unsupported(self, self.span(other.start_position())),
        }
    }

    /// The value of an integer expression made of literals and `const`s.
    pub(super) fn const_int(&self, cx: &FnCx, e: &TExpr) -> Option<i64> {
        match &e.kind {
            Expr::Int(i) => Some(*i),
            Expr::Local(id) => cx.consts.get(id).copied(),
            Expr::Neg(x) => self.const_int(cx, x)?.checked_neg(),
            Expr::Binary(op, a, b) if e.ty == Ty::Int => {
                let (a, b) = (self.const_int(cx, a)?, self.const_int(cx, b)?);
                match op {
                    BinOp::Add => a.checked_add(b),
                    BinOp::Sub => a.checked_sub(b),
                    BinOp::Mul => a.checked_mul(b),
                    BinOp::Div => a.checked_div(b),
                    _ => None,
                }
            }
            _ => None,
        }
    }
}

/// How an `if` expression's value is used.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum IfUse {
    /// As a statement: the value is dropped.
    Statement,
    /// As a block's last statement.
    Tail,
    /// Inside an expression.
    Value,
}

fn is_value_statement(s: &RStmt) -> bool {
    matches!(
        s,
        RStmt::Expr(_) | RStmt::FnCall(..) | RStmt::If(..) | RStmt::Block(_)
    )
}

/// Whether a block never completes: it returns, or breaks or continues
/// the enclosing loop, on every path (so an `if` branch like that has no
/// value to agree on, as in `let x = if c { break; } else { 1.0 };`).
pub(super) fn diverges(b: &Block) -> bool {
    b.stmts.iter().any(|s| match s {
        Stmt::Return(_) | Stmt::Break | Stmt::Continue => true,
        Stmt::Expr(e) => expr_diverges(e),
        _ => false,
    }) || b.tail.as_ref().is_some_and(expr_diverges)
}

fn expr_diverges(e: &TExpr) -> bool {
    match &e.kind {
        Expr::If(_, t, f) => diverges(t) && diverges(f),
        Expr::Block(b) => diverges(b),
        _ => false,
    }
}

/// Wrap an integer expression so it yields a float.
pub(super) fn to_float(e: TExpr) -> TExpr {
    if e.ty == Ty::Int {
        let span = e.span;
        TExpr {
            kind: Expr::ToFloat(Box::new(e)),
            ty: Ty::Float,
            span,
        }
    } else {
        e
    }
}

fn coerce_tail(b: &mut Block) {
    if let Some(t) = b.tail.take() {
        b.tail = Some(to_float(t));
    }
}

/// After a function's return type is known, make every `return` and the
/// tail yield exactly that type.
pub(super) fn coerce_returns(b: &mut Block, ret: Ty) {
    if ret != Ty::Float {
        return;
    }
    coerce_return_stmts(b);
    if b.tail.as_ref().is_some_and(|t| t.ty == Ty::Int) {
        coerce_tail(b);
    }
}

fn coerce_return_stmts(b: &mut Block) {
    for s in &mut b.stmts {
        match s {
            Stmt::Return(e) => *e = to_float(std::mem::replace(e, error_expr(Span::point(0)))),
            Stmt::For { body, .. } => coerce_return_stmts(body),
            Stmt::Expr(e) | Stmt::Let(_, e) | Stmt::Assign(_, _, e) => coerce_nested(e),
            _ => {}
        }
    }
    if let Some(t) = &mut b.tail {
        coerce_nested(t);
    }
}

fn coerce_nested(e: &mut TExpr) {
    match &mut e.kind {
        Expr::If(_, t, f) => {
            coerce_return_stmts(t);
            coerce_return_stmts(f);
        }
        Expr::Block(b) => coerce_return_stmts(b),
        _ => {}
    }
}

/// The value a local of type `ty` starts at when a program wrote `None`
/// for it.
fn zero_of(ty: Ty) -> Option<String> {
    Some(match ty {
        Ty::Float => "0.0".into(),
        Ty::Int => "0".into(),
        Ty::Bool => "false".into(),
        Ty::Vec(n) => format!("zeros({n})"),
        Ty::Name(_) | Ty::Unit | Ty::Error => return None,
    })
}
