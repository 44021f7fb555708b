//! Statements and blocks: assignment, effects, loops (with the run-time
//! trip charge), `if` chains, and the jumps out of used values.

use std::sync::Arc;

use super::compiler::{s, CompileResult, Compiler, Flow, StmtCode};
use super::expr::resolve_index;
use super::scalar::{BoolExpr, FloatExpr};
use super::vector::VectorCode;
use super::{unsupported, ExecError, Slot};
use crate::lang::ir::{BinOp, Block, Expr, LocalId, Place, Stmt, TExpr};
use crate::lang::source::Span;
use crate::lang::types::Ty;

impl<'p> Compiler<'p> {
    /// A block whose tail is the function's result, written to `ret`.
    pub(super) fn body_block(
        &mut self,
        fi: usize,
        b: &Block,
        ret: Slot,
    ) -> CompileResult<StmtCode> {
        let mut stmts = self.stmts(fi, &b.stmts)?;
        if let Some(t) = &b.tail {
            stmts.push(self.write_result(fi, t, ret)?);
        }
        Ok(sequence(stmts))
    }

    pub(super) fn write_result(
        &mut self,
        fi: usize,
        t: &TExpr,
        ret: Slot,
    ) -> CompileResult<StmtCode> {
        if self.value_jumps {
            if let Some(code) = self.write_result_with_jumps(fi, t, ret)? {
                return Ok(code);
            }
        }
        match &t.kind {
            Expr::If(c, then, els)
                if t.ty == self.program.functions[fi].ret || t.ty == Ty::Unit =>
            {
                let c = self.bool(fi, c)?.code();
                let (a, b) = (
                    self.body_block(fi, then, ret)?,
                    self.body_block(fi, els, ret)?,
                );
                Ok(s(move |f| if c(f) { a(f) } else { b(f) }))
            }
            Expr::Block(inner) => self.body_block(fi, inner, ret),
            _ if ret == Slot::None => self.effect(fi, t),
            _ => {
                // A function returning the local it built needs no copy:
                // the layout gave both the same slots.
                if let (Expr::Local(l), Slot::Float(r)) = (&t.kind, ret) {
                    if self.local_slot(fi, *l) == Slot::Float(r) {
                        return Ok(s(|_| Flow::Normal));
                    }
                }
                Ok(Arc::from(self.store(fi, t, ret)?))
            }
        }
    }

    /// `write_result` for a result whose value a jump may leave.
    pub(super) fn write_result_with_jumps(
        &mut self,
        fi: usize,
        t: &TExpr,
        ret: Slot,
    ) -> CompileResult<Option<StmtCode>> {
        use super::effects::value_may_jump as jumps;
        let is_branch = matches!(&t.kind, Expr::If(..))
            && (t.ty == self.program.functions[fi].ret || t.ty == Ty::Unit);
        Ok(match &t.kind {
            Expr::If(c, a, b) if is_branch && jumps(c) => {
                let (h, r) = self.hoist(fi, c)?;
                let rest = TExpr {
                    kind: Expr::If(Box::new(r), a.clone(), b.clone()),
                    ty: t.ty,
                    span: t.span,
                };
                let rest = self.write_result(fi, &rest, ret)?;
                Some(sequence(vec![h, unwound(), rest]))
            }
            Expr::If(..) if is_branch => None,
            Expr::Block(_) => None,
            _ if ret == Slot::None => Some(self.stmt(fi, &Stmt::Expr(t.clone()))?),
            _ if jumps(t) => {
                let (h, r) = self.hoist(fi, t)?;
                let rest = self.write_result(fi, &r, ret)?;
                Some(sequence(vec![h, unwound(), rest]))
            }
            _ => None,
        })
    }

    pub(super) fn stmts(&mut self, fi: usize, stmts: &[Stmt]) -> CompileResult<Vec<StmtCode>> {
        stmts.iter().map(|st| self.stmt(fi, st)).collect()
    }

    pub(super) fn block(&mut self, fi: usize, b: &Block) -> CompileResult<StmtCode> {
        let mut stmts = self.stmts(fi, &b.stmts)?;
        if let Some(t) = &b.tail {
            stmts.push(if self.value_jumps {
                self.stmt(fi, &Stmt::Expr(t.clone()))?
            } else {
                self.effect(fi, t)?
            });
        }
        Ok(sequence(stmts))
    }

    /// A fresh local of `fi` holding `e`'s value: the code that computes
    /// it, and an expression reading it.
    pub(super) fn hoist(&mut self, fi: usize, e: &TExpr) -> CompileResult<(StmtCode, TExpr)> {
        let slot = self.alloc(e.ty);
        if slot == Slot::None {
            // `()` and names hold nothing: evaluate for the effect.
            let code = self.effect(fi, e)?;
            let kind = if e.ty == Ty::Unit {
                Expr::Unit
            } else {
                e.kind.clone()
            };
            return Ok((
                code,
                TExpr {
                    kind,
                    ty: e.ty,
                    span: e.span,
                },
            ));
        }
        let local = LocalId(self.locals[fi].len() as u32);
        self.locals[fi].push(slot);
        let code = self.store_stmt(fi, e, slot)?;
        Ok((
            code,
            TExpr {
                kind: Expr::Local(local),
                ty: e.ty,
                span: e.span,
            },
        ))
    }

    /// An operator or call whose later operand may assign a variable that
    /// an earlier one reads (`effects`): every operand but a bare variable
    /// or a literal goes to a temporary first, in order, and the rewritten
    /// node reads the variables when it runs, after all of them, as Rhai
    /// does. `None` when nothing needs deferring.
    pub(super) fn defer_reads(
        &mut self,
        fi: usize,
        e: &TExpr,
    ) -> CompileResult<Option<(StmtCode, TExpr)>> {
        if !self.value_assigns {
            return Ok(None);
        }
        let args: Vec<&TExpr> = match &e.kind {
            Expr::Binary(_, a, b) => vec![a, b],
            Expr::Builtin(_, xs) | Expr::Call(_, xs) | Expr::Schema(_, xs) => xs.iter().collect(),
            _ => return Ok(None),
        };
        // A variable read, also behind the int-to-float coercion the
        // checker adds (`k + 0.5` passes `k` itself in Rhai).
        let variable = |a: &TExpr| match &a.kind {
            Expr::Local(_) => true,
            Expr::ToFloat(x) => matches!(x.kind, Expr::Local(_)),
            _ => false,
        };
        let plain = |a: &TExpr| {
            variable(a)
                || matches!(
                    a.kind,
                    Expr::Float(_) | Expr::Int(_) | Expr::Bool(_) | Expr::Unit | Expr::Name { .. }
                )
        };
        let Some(last) = args.iter().rposition(|a| super::effects::value_assigns(a)) else {
            return Ok(None);
        };
        if !args[..last].iter().any(|a| variable(a) || !plain(a)) {
            return Ok(None);
        }
        let mut setup = Vec::new();
        let mut new_args = Vec::with_capacity(args.len());
        for a in args {
            if plain(a) {
                new_args.push(a.clone());
            } else {
                let (h, r) = self.hoist(fi, a)?;
                setup.push(h);
                new_args.push(r);
            }
        }
        let kind = match &e.kind {
            Expr::Binary(op, ..) => {
                let mut it = new_args.into_iter();
                let (a, b) = (it.next(), it.next());
                match (a, b) {
                    (Some(a), Some(b)) => Expr::Binary(*op, Box::new(a), Box::new(b)),
                    _ => return Ok(None),
                }
            }
            Expr::Builtin(b, _) => Expr::Builtin(*b, new_args),
            Expr::Call(i, _) => Expr::Call(*i, new_args),
            Expr::Schema(i, _) => Expr::Schema(*i, new_args),
            _ => return Ok(None),
        };
        Ok(Some((
            sequence(setup),
            TExpr {
                kind,
                ty: e.ty,
                span: e.span,
            },
        )))
    }

    /// A statement whose values may be left by a jump (`effects`): its
    /// values go to temporaries first, then a check turns a pending jump
    /// into the statement's flow, and only then does the statement store
    /// anything. `None` when the statement has no such value.
    pub(super) fn stmt_with_jumps(
        &mut self,
        fi: usize,
        st: &Stmt,
    ) -> CompileResult<Option<StmtCode>> {
        use super::effects::value_may_jump as jumps;
        let mut code: Vec<StmtCode> = Vec::new();
        let rest = match st {
            Stmt::Let(l, e) if jumps(e) => {
                let (h, r) = self.hoist(fi, e)?;
                code.push(h);
                Stmt::Let(*l, r)
            }
            Stmt::Return(e) if jumps(e) => {
                let (h, r) = self.hoist(fi, e)?;
                code.push(h);
                Stmt::Return(r)
            }
            Stmt::Assign(place, op, e)
                if jumps(e) || matches!(place, Place::Index(_, i) if jumps(i)) =>
            {
                // Rhai evaluates the value before the target's index.
                let (h, r) = self.hoist(fi, e)?;
                code.push(h);
                let place = match place {
                    Place::Index(l, i) => {
                        let (h, ri) = self.hoist(fi, i)?;
                        code.push(h);
                        Place::Index(*l, ri)
                    }
                    other => other.clone(),
                };
                Stmt::Assign(place, *op, r)
            }
            Stmt::Expr(e) => match &e.kind {
                Expr::If(c, t, x) if jumps(c) => {
                    let (h, r) = self.hoist(fi, c)?;
                    code.push(h);
                    Stmt::Expr(TExpr {
                        kind: Expr::If(Box::new(r), t.clone(), x.clone()),
                        ty: e.ty,
                        span: e.span,
                    })
                }
                Expr::Schema(i, args) | Expr::Call(i, args) if args.iter().any(jumps) => {
                    // Every argument, in order, so the order of evaluation
                    // stays Rhai's.
                    let mut hoisted = Vec::with_capacity(args.len());
                    for a in args {
                        let (h, r) = self.hoist(fi, a)?;
                        code.push(h);
                        hoisted.push(r);
                    }
                    let kind = match &e.kind {
                        Expr::Schema(..) => Expr::Schema(*i, hoisted),
                        _ => Expr::Call(*i, hoisted),
                    };
                    Stmt::Expr(TExpr {
                        kind,
                        ty: e.ty,
                        span: e.span,
                    })
                }
                Expr::If(..) | Expr::Block(_) => return Ok(None),
                _ if jumps(e) => {
                    code.push(self.effect(fi, e)?);
                    code.push(unwound());
                    return Ok(Some(sequence(code)));
                }
                _ => return Ok(None),
            },
            _ => return Ok(None),
        };
        code.push(unwound());
        code.push(self.stmt(fi, &rest)?);
        Ok(Some(sequence(code)))
    }

    pub(super) fn stmt(&mut self, fi: usize, st: &Stmt) -> CompileResult<StmtCode> {
        if self.value_jumps {
            if let Some(code) = self.stmt_with_jumps(fi, st)? {
                return Ok(code);
            }
        }
        Ok(match st {
            Stmt::Let(l, e) => {
                let slot = self.local_slot(fi, *l);
                self.store_stmt(fi, e, slot)?
            }
            Stmt::Assign(place, op, e) => self.assign(fi, place, *op, e)?,
            Stmt::Expr(e) => self.effect(fi, e)?,
            Stmt::For {
                var,
                start,
                end,
                inclusive,
                body,
            } => {
                let v = self.islot(fi, *var);
                // The second wall: each trip charges one against the trip
                // bound (see `bound`), so a loop can never outrun the
                // bound even if the bound were wrong. One add and one
                // compare a trip; the language benchmark measures it.
                let charge = self.charge_loops;
                let span = body
                    .tail
                    .as_ref()
                    .map_or_else(|| Span::point(0), |t| t.span);
                let body = self.block(fi, body)?;
                let range = (*start, *end, *inclusive);
                if charge {
                    for_loop::<true>(range, v, body, span)
                } else {
                    for_loop::<false>(range, v, body, span)
                }
            }
            Stmt::Break => s(|_| Flow::Break),
            Stmt::Continue => s(|_| Flow::Continue),
            Stmt::Return(e) => {
                let ret = self.rets[fi];
                if ret == Slot::None {
                    let eff = self.effect(fi, e)?;
                    s(move |f| {
                        eff(f);
                        Flow::Return
                    })
                } else {
                    let store = self.store(fi, e, ret)?;
                    s(move |f| {
                        store(f);
                        Flow::Return
                    })
                }
            }
        })
    }

    /// Code that evaluates `e` and writes it to `slot`.
    pub(super) fn store(&mut self, fi: usize, e: &TExpr, slot: Slot) -> CompileResult<VectorCode> {
        Ok(match (e.ty, slot) {
            (Ty::Float, Slot::Float(d)) => match self.float(fi, e)? {
                FloatExpr::Const(c) => Box::new(move |f| {
                    f.f[d] = c;
                    Flow::Normal
                }),
                FloatExpr::Slot(j) => Box::new(move |f| {
                    f.f[d] = f.f[j];
                    Flow::Normal
                }),
                FloatExpr::Code(c) => Box::new(move |f| {
                    f.f[d] = c(f);
                    Flow::Normal
                }),
                leaf => Box::new(move |f| {
                    f.f[d] = leaf.get(f);
                    Flow::Normal
                }),
            },
            (Ty::Vec(_), Slot::Float(d)) => self.vector_at(fi, e, Some(d))?.store(d),
            (Ty::Int, Slot::Int(d)) => {
                let c = self.int(fi, e)?.code();
                Box::new(move |f| {
                    f.i[d] = c(f);
                    Flow::Normal
                })
            }
            (Ty::Bool, Slot::Int(d)) => {
                let c = self.bool(fi, e)?.code();
                Box::new(move |f| {
                    f.i[d] = i64::from(c(f));
                    Flow::Normal
                })
            }
            _ => {
                let eff = self.effect(fi, e)?;
                Box::new(move |f| eff(f))
            }
        })
    }

    pub(super) fn assign(
        &mut self,
        fi: usize,
        place: &Place,
        op: Option<BinOp>,
        e: &TExpr,
    ) -> CompileResult<StmtCode> {
        let func = &self.program.functions[fi];
        let local = place.local();
        let local_ty = func.locals[local.0 as usize].ty;
        let whole = TExpr {
            kind: Expr::Local(local),
            ty: local_ty,
            span: e.span,
        };
        // `x op= e` is `x = x op e`: build that expression and store it.
        let (target, current): (Slot, TExpr) = match place {
            Place::Local(_) => (self.local_slot(fi, local), whole),
            Place::Swizzle(_, start, len) => {
                let ty = if *len == 1 { Ty::Float } else { Ty::Vec(*len) };
                let base = self.fslot(fi, local) + *start as usize;
                (
                    Slot::Float(base),
                    TExpr {
                        kind: Expr::Swizzle {
                            base: Box::new(whole),
                            start: *start,
                            len: *len,
                        },
                        ty,
                        span: e.span,
                    },
                )
            }
            Place::Index(_, index) => {
                let n = local_ty.vec_dim().unwrap_or(0) as i64;
                match index.kind {
                    Expr::Int(k) if resolve_index(k, n).is_some() => {
                        let k = resolve_index(k, n).unwrap_or(0) as u16;
                        let base = self.fslot(fi, local) + k as usize;
                        (
                            Slot::Float(base),
                            TExpr {
                                kind: Expr::Swizzle {
                                    base: Box::new(whole),
                                    start: k,
                                    len: 1,
                                },
                                ty: Ty::Float,
                                span: e.span,
                            },
                        )
                    }
                    _ => return self.assign_index(fi, local, local_ty, index, op, e),
                }
            }
        };
        let value = match op {
            None => e.clone(),
            Some(op) => TExpr {
                kind: Expr::Binary(op, Box::new(current), Box::new(e.clone())),
                ty: target_ty(place, local_ty),
                span: e.span,
            },
        };
        self.store_stmt(fi, &value, target)
    }

    /// `store` as a statement, in one closure for the common float case.
    pub(super) fn store_stmt(
        &mut self,
        fi: usize,
        e: &TExpr,
        slot: Slot,
    ) -> CompileResult<StmtCode> {
        if let (Ty::Float, Slot::Float(d)) = (e.ty, slot) {
            return Ok(match self.float(fi, e)? {
                FloatExpr::Const(c) => s(move |f| {
                    f.f[d] = c;
                    Flow::Normal
                }),
                FloatExpr::Slot(j) => s(move |f| {
                    f.f[d] = f.f[j];
                    Flow::Normal
                }),
                FloatExpr::Code(c) => s(move |f| {
                    f.f[d] = c(f);
                    Flow::Normal
                }),
                leaf => s(move |f| {
                    f.f[d] = leaf.get(f);
                    Flow::Normal
                }),
            });
        }
        Ok(Arc::from(self.store(fi, e, slot)?))
    }

    pub(super) fn assign_index(
        &mut self,
        fi: usize,
        local: LocalId,
        local_ty: Ty,
        index: &TExpr,
        op: Option<BinOp>,
        e: &TExpr,
    ) -> CompileResult<StmtCode> {
        let n = local_ty.vec_dim().unwrap_or(0) as i64;
        let base = self.fslot(fi, local);
        let idx = self.int(fi, index)?.code();
        let value = self.float(fi, e)?.code();
        let span = index.span;
        Ok(s(move |f| {
            let i = idx(f);
            let v = value(f);
            let Some(k) = resolve_index(i, n) else {
                f.fail(ExecError::IndexOutOfRange {
                    index: i,
                    len: n as usize,
                    span,
                });
                return Flow::Normal;
            };
            let at = base + k;
            f.f[at] = match op {
                None => v,
                Some(BinOp::Add) => f.f[at] + v,
                Some(BinOp::Sub) => f.f[at] - v,
                Some(BinOp::Mul) => f.f[at] * v,
                Some(BinOp::Div) => f.f[at] / v,
                Some(BinOp::Rem) => f.f[at] % v,
                Some(BinOp::Pow) => f.f[at].powf(v),
                Some(_) => v,
            };
            Flow::Normal
        }))
    }

    /// Code that evaluates `e` for its effects only.
    pub(super) fn effect(&mut self, fi: usize, e: &TExpr) -> CompileResult<StmtCode> {
        if let Some((setup, e)) = self.defer_reads(fi, e)? {
            let rest = self.effect(fi, &e)?;
            return Ok(sequence(vec![setup, rest]));
        }
        Ok(match &e.kind {
            Expr::If(c, then, els)
                if self.value_jumps
                    && if_chain(e)
                        .0
                        .iter()
                        .skip(1)
                        .any(|(c, _)| super::effects::value_may_jump(c)) =>
            {
                // A later arm's condition may jump: one level at a time,
                // so the `else` block hoists it where it is evaluated.
                let arm = (self.bool(fi, c)?, self.block(fi, then)?);
                let last = self.block(fi, els)?;
                branches(vec![arm], last)
            }
            Expr::If(..) => {
                let (arms, last) = if_chain(e);
                let mut compiled = Vec::with_capacity(arms.len());
                for (c, body) in arms {
                    compiled.push((self.bool(fi, c)?, self.block(fi, body)?));
                }
                let last = self.block(fi, last)?;
                branches(compiled, last)
            }
            Expr::Block(b) => self.block(fi, b)?,
            Expr::Schema(i, args) => self.schema_effect(fi, *i, args, e.span)?,
            Expr::Call(callee, args) => self.call_setup(fi, *callee, args)?,
            Expr::Unit
            | Expr::Name { .. }
            | Expr::Local(_)
            | Expr::Float(_)
            | Expr::Int(_)
            | Expr::Bool(_) => s(|_| Flow::Normal),
            _ => match e.ty {
                Ty::Float => {
                    let c = self.float(fi, e)?.code();
                    s(move |f| {
                        c(f);
                        Flow::Normal
                    })
                }
                Ty::Vec(_) => {
                    let c = self.vector(fi, e)?.code;
                    s(move |f| {
                        if let Some(c) = &c {
                            c(f);
                        }
                        Flow::Normal
                    })
                }
                Ty::Int => {
                    let c = self.int(fi, e)?.code();
                    s(move |f| {
                        c(f);
                        Flow::Normal
                    })
                }
                Ty::Bool => {
                    let c = self.bool(fi, e)?.code();
                    s(move |f| {
                        c(f);
                        Flow::Normal
                    })
                }
                _ => return Err(unsupported("this expression as a statement", e)),
            },
        })
    }

    /// A value-yielding `if`/block: its statements, and the code writing
    /// its tail to `slot`. A block with no tail always jumps away (the
    /// checker typed it as diverging), so it writes nothing.
    pub(super) fn value_block(
        &mut self,
        fi: usize,
        b: &Block,
        slot: Slot,
    ) -> CompileResult<(StmtCode, VectorCode)> {
        let stmts = sequence(self.stmts(fi, &b.stmts)?);
        let write: VectorCode = match &b.tail {
            Some(t) => self.store(fi, t, slot)?,
            None => Box::new(|_| Flow::Normal),
        };
        Ok((stmts, write))
    }
}

/// A `for` loop over a constant range; with `CHARGE`, each trip charges
/// one against the frame's budget first (the second wall).
pub(super) fn for_loop<const CHARGE: bool>(
    (start, end, inclusive): (i64, i64, bool),
    v: usize,
    body: StmtCode,
    span: Span,
) -> StmtCode {
    s(move |f| {
        // `RangeInclusive` is slower to step than `Range`; counting to an
        // inclusive `last` handles both (`i64::MAX..=i64::MAX` runs once).
        let last = if inclusive {
            Some(end)
        } else {
            end.checked_sub(1)
        };
        let Some(last) = last else {
            return Flow::Normal;
        };
        if start > last {
            return Flow::Normal;
        }
        let mut i = start;
        loop {
            if CHARGE && !f.charge(span) {
                return Flow::Return;
            }
            f.i[v] = i;
            match body(f) {
                Flow::Break => break,
                Flow::Return => return Flow::Return,
                Flow::Normal | Flow::Continue => {}
            }
            if i == last {
                break;
            }
            i += 1;
        }
        Flow::Normal
    })
}

pub(super) fn target_ty(place: &Place, local_ty: Ty) -> Ty {
    match place {
        Place::Local(_) => local_ty,
        Place::Swizzle(_, _, 1) | Place::Index(..) => Ty::Float,
        Place::Swizzle(_, _, len) => Ty::Vec(*len),
    }
}

/// The arms of an `if / else if / ... / else` chain and its final block.
pub(super) fn if_chain(e: &TExpr) -> (Vec<(&TExpr, &Block)>, &Block) {
    static EMPTY: Block = Block {
        stmts: Vec::new(),
        tail: None,
    };
    let mut arms = Vec::new();
    let mut cur = e;
    loop {
        let Expr::If(c, then, els) = &cur.kind else {
            return (arms, &EMPTY);
        };
        arms.push((&**c, &**then));
        let next = match (els.stmts.as_slice(), &els.tail) {
            ([], Some(t)) if matches!(t.kind, Expr::If(..)) => Some(t),
            ([Stmt::Expr(t)], None) if matches!(t.kind, Expr::If(..)) => Some(t),
            _ => None,
        };
        match next {
            Some(t) => cur = t,
            None => return (arms, els),
        }
    }
}

/// One closure for a whole chain: conditions are tested in order in place.
pub(super) fn branches(arms: Vec<(BoolExpr, StmtCode)>, last: StmtCode) -> StmtCode {
    let mut arms: Vec<(super::scalar::BoolCode, StmtCode)> =
        arms.into_iter().map(|(c, a)| (c.code(), a)).collect();
    if arms.len() == 1 {
        let (c, a) = arms.pop().expect("one arm");
        return s(move |f| if c(f) { a(f) } else { last(f) });
    }
    s(move |f| {
        for (c, body) in &arms {
            if c(f) {
                return body(f);
            }
        }
        last(f)
    })
}

/// A pending jump (`Frame::unwind`) as this statement's flow, cleared.
pub(super) fn unwound() -> StmtCode {
    s(|f| std::mem::replace(&mut f.unwind, Flow::Normal))
}

pub(super) fn sequence(mut stmts: Vec<StmtCode>) -> StmtCode {
    // Short sequences get their own closures: no loop, no vector.
    macro_rules! run {
        ($f:ident, $($st:ident),*) => {{
            $(
                let flow = $st($f);
                if flow != Flow::Normal {
                    return flow;
                }
            )*
            Flow::Normal
        }};
    }
    match stmts.len() {
        0 => s(|_| Flow::Normal),
        1 => stmts.pop().unwrap_or_else(|| s(|_| Flow::Normal)),
        2 => {
            let (b, a) = (stmts.pop().expect("2"), stmts.pop().expect("2"));
            s(move |f| run!(f, a, b))
        }
        3..=8 => {
            let n = stmts.len();
            let mut it = stmts.into_iter();
            let mut next = || it.next().unwrap_or_else(|| s(|_| Flow::Normal));
            let (a, b, c) = (next(), next(), next());
            match n {
                3 => s(move |f| run!(f, a, b, c)),
                4 => {
                    let d = next();
                    s(move |f| run!(f, a, b, c, d))
                }
                5 => {
                    let (d, e) = (next(), next());
                    s(move |f| run!(f, a, b, c, d, e))
                }
                6 => {
                    let (d, e, g) = (next(), next(), next());
                    s(move |f| run!(f, a, b, c, d, e, g))
                }
                7 => {
                    let (d, e, g, h) = (next(), next(), next(), next());
                    s(move |f| run!(f, a, b, c, d, e, g, h))
                }
                _ => {
                    let (d, e, g, h, i) = (next(), next(), next(), next(), next());
                    s(move |f| run!(f, a, b, c, d, e, g, h, i))
                }
            }
        }
        _ => s(move |f| {
            for st in &stmts {
                let flow = st(f);
                if flow != Flow::Normal {
                    return flow;
                }
            }
            Flow::Normal
        }),
    }
}
