//! The compiler proper: slot layout, expressions by type, statements,
//! blocks and calls.

use std::sync::Arc;

use super::scalar::{float_arith, float_compare, int_arith, int_compare, CB, CF, CI};
use super::vector::{self, Operand, CV, V};
use super::{
    unsupported, ArgValue, CompileError, ExecError, Frame, RecordedCall, Slot, MAX_RECORDED_CALLS,
};
use crate::lang::builtins::{self, Builtin, UnaryFn};
use crate::lang::ir::{BinOp, Block, Expr, LocalId, Place, Program, Stmt, TExpr};
use crate::lang::schema::{FunctionKind, HostArg, Schema, MAX_PARAMS};
use crate::lang::source::Span;
use crate::lang::types::{Ty, MAX_VECTOR_DIM};

/// How a statement ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    /// Go on with the next statement.
    Normal,
    /// Leave the innermost loop.
    Break,
    /// Next iteration.
    Continue,
    /// Leave the function.
    Return,
}

/// Compiled statement code.
pub(crate) type S = Arc<dyn Fn(&mut Frame) -> Flow + Send + Sync>;

type R<T> = Result<T, CompileError>;

fn s(f: impl Fn(&mut Frame) -> Flow + Send + Sync + 'static) -> S {
    Arc::new(f)
}

pub(crate) struct Compiler<'p> {
    program: &'p Program,
    schema: &'p Schema,
    locals: Vec<Vec<Slot>>,
    rets: Vec<Slot>,
    init_f: Vec<f64>,
    ni: usize,
    bodies: Vec<Option<S>>,
    /// Whether loops charge their trips (always, but for measuring).
    pub charge_loops: bool,
    /// Whether a jump can leave a value anywhere in the program
    /// (`effects`): only then is code compiled with the unwind checks.
    value_jumps: bool,
    /// Whether a value anywhere in the program assigns a variable
    /// (`effects`): only then are variable reads deferred.
    value_assigns: bool,
}

impl<'p> Compiler<'p> {
    pub fn new(program: &'p Program, schema: &'p Schema) -> Self {
        Self {
            program,
            schema,
            locals: Vec::new(),
            rets: Vec::new(),
            init_f: Vec::new(),
            ni: 0,
            bodies: vec![None; program.functions.len()],
            charge_loops: true,
            value_jumps: super::effects::program_has_value_jumps(program),
            value_assigns: super::effects::program_has_value_assigns(program),
        }
    }

    fn alloc_f(&mut self, n: usize) -> usize {
        let at = self.init_f.len();
        self.init_f.resize(at + n, 0.0);
        at
    }

    fn alloc_i(&mut self) -> usize {
        self.ni += 1;
        self.ni - 1
    }

    fn alloc(&mut self, ty: Ty) -> Slot {
        match ty {
            Ty::Float => Slot::F(self.alloc_f(1)),
            Ty::Vec(n) => Slot::F(self.alloc_f(n as usize)),
            Ty::Int | Ty::Bool => Slot::I(self.alloc_i()),
            Ty::Name(_) | Ty::Unit | Ty::Error => Slot::None,
        }
    }

    /// Give every local and return value of every function its slots.
    pub fn layout(&mut self) {
        for f in &self.program.functions {
            let types: Vec<Ty> = f.locals.iter().map(|l| l.ty).collect();
            let slots: Vec<Slot> = types.into_iter().map(|t| self.alloc(t)).collect();
            // `... out }` with no `return`: the result lives where `out` does.
            let r = match returned_local(f) {
                Some(l)
                    if matches!(slots[l.0 as usize], Slot::F(_))
                        && f.locals[l.0 as usize].ty == f.ret =>
                {
                    slots[l.0 as usize]
                }
                _ => self.alloc(f.ret),
            };
            self.locals.push(slots);
            self.rets.push(r);
        }
    }

    pub fn local_slot(&self, f: usize, l: LocalId) -> Slot {
        self.locals[f][l.0 as usize]
    }

    pub fn ret_slot(&self, f: usize) -> Slot {
        self.rets[f]
    }

    pub fn into_frame(self) -> Frame {
        Frame {
            f: self.init_f.into_boxed_slice(),
            i: vec![0; self.ni].into_boxed_slice(),
            err: None,
            calls: Vec::new(),
            ops: 0,
            budget: 0,
            unwind: Flow::Normal,
        }
    }

    fn fslot(&self, fi: usize, l: LocalId) -> usize {
        match self.locals[fi][l.0 as usize] {
            Slot::F(s) => s,
            _ => usize::MAX,
        }
    }

    fn islot(&self, fi: usize, l: LocalId) -> usize {
        match self.locals[fi][l.0 as usize] {
            Slot::I(s) => s,
            _ => usize::MAX,
        }
    }

    /// The body of function `fi`, compiled once and shared by call sites.
    pub fn function_body(&mut self, fi: usize) -> R<S> {
        if let Some(b) = &self.bodies[fi] {
            return Ok(b.clone());
        }
        let ret = self.rets[fi];
        let program = self.program;
        let body = self.body_block(fi, &program.functions[fi].body, ret)?;
        self.bodies[fi] = Some(body.clone());
        Ok(body)
    }

    /// A block whose tail is the function's result, written to `ret`.
    fn body_block(&mut self, fi: usize, b: &Block, ret: Slot) -> R<S> {
        let mut stmts = self.stmts(fi, &b.stmts)?;
        if let Some(t) = &b.tail {
            stmts.push(self.write_result(fi, t, ret)?);
        }
        Ok(sequence(stmts))
    }

    fn write_result(&mut self, fi: usize, t: &TExpr, ret: Slot) -> R<S> {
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
                if let (Expr::Local(l), Slot::F(r)) = (&t.kind, ret) {
                    if self.local_slot(fi, *l) == Slot::F(r) {
                        return Ok(s(|_| Flow::Normal));
                    }
                }
                Ok(Arc::from(self.store(fi, t, ret)?))
            }
        }
    }

    /// `write_result` for a result whose value a jump may leave.
    fn write_result_with_jumps(&mut self, fi: usize, t: &TExpr, ret: Slot) -> R<Option<S>> {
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

    fn stmts(&mut self, fi: usize, stmts: &[Stmt]) -> R<Vec<S>> {
        stmts.iter().map(|st| self.stmt(fi, st)).collect()
    }

    fn block(&mut self, fi: usize, b: &Block) -> R<S> {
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
    fn hoist(&mut self, fi: usize, e: &TExpr) -> R<(S, TExpr)> {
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
    fn defer_reads(&mut self, fi: usize, e: &TExpr) -> R<Option<(S, TExpr)>> {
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
    fn stmt_with_jumps(&mut self, fi: usize, st: &Stmt) -> R<Option<S>> {
        use super::effects::value_may_jump as jumps;
        let mut code: Vec<S> = Vec::new();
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

    fn stmt(&mut self, fi: usize, st: &Stmt) -> R<S> {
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
    fn store(&mut self, fi: usize, e: &TExpr, slot: Slot) -> R<V> {
        Ok(match (e.ty, slot) {
            (Ty::Float, Slot::F(d)) => match self.float(fi, e)? {
                CF::Const(c) => Box::new(move |f| {
                    f.f[d] = c;
                    Flow::Normal
                }),
                CF::Slot(j) => Box::new(move |f| {
                    f.f[d] = f.f[j];
                    Flow::Normal
                }),
                CF::Code(c) => Box::new(move |f| {
                    f.f[d] = c(f);
                    Flow::Normal
                }),
                leaf => Box::new(move |f| {
                    f.f[d] = leaf.get(f);
                    Flow::Normal
                }),
            },
            (Ty::Vec(_), Slot::F(d)) => self.vector_at(fi, e, Some(d))?.store(d),
            (Ty::Int, Slot::I(d)) => {
                let c = self.int(fi, e)?.code();
                Box::new(move |f| {
                    f.i[d] = c(f);
                    Flow::Normal
                })
            }
            (Ty::Bool, Slot::I(d)) => {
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

    fn assign(&mut self, fi: usize, place: &Place, op: Option<BinOp>, e: &TExpr) -> R<S> {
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
                    Slot::F(base),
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
                            Slot::F(base),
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
    fn store_stmt(&mut self, fi: usize, e: &TExpr, slot: Slot) -> R<S> {
        if let (Ty::Float, Slot::F(d)) = (e.ty, slot) {
            return Ok(match self.float(fi, e)? {
                CF::Const(c) => s(move |f| {
                    f.f[d] = c;
                    Flow::Normal
                }),
                CF::Slot(j) => s(move |f| {
                    f.f[d] = f.f[j];
                    Flow::Normal
                }),
                CF::Code(c) => s(move |f| {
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

    fn assign_index(
        &mut self,
        fi: usize,
        local: LocalId,
        local_ty: Ty,
        index: &TExpr,
        op: Option<BinOp>,
        e: &TExpr,
    ) -> R<S> {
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
    fn effect(&mut self, fi: usize, e: &TExpr) -> R<S> {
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
    fn value_block(&mut self, fi: usize, b: &Block, slot: Slot) -> R<(S, V)> {
        let stmts = sequence(self.stmts(fi, &b.stmts)?);
        let write: V = match &b.tail {
            Some(t) => self.store(fi, t, slot)?,
            None => Box::new(|_| Flow::Normal),
        };
        Ok((stmts, write))
    }

    pub(super) fn float(&mut self, fi: usize, e: &TExpr) -> R<CF> {
        if let Some((setup, e)) = self.defer_reads(fi, e)? {
            let inner = self.float(fi, &e)?.code();
            return Ok(CF::Code(Box::new(move |f| {
                setup(f);
                inner(f)
            })));
        }
        Ok(match &e.kind {
            Expr::Float(x) => CF::Const(*x),
            Expr::Local(l) => CF::Slot(self.fslot(fi, *l)),
            Expr::ToFloat(x) => self.int(fi, x)?.into_float(),
            Expr::Neg(x) => self.float(fi, x)?.map(|v| -v),
            Expr::Binary(op, a, b) => {
                let (a, b) = (self.float(fi, a)?, self.float(fi, b)?);
                float_arith(*op, a, b)
            }
            Expr::Index(v, i) => self.index(fi, v, i)?,
            Expr::Swizzle { base, start, .. } => self.vector(fi, base)?.component(*start as usize),
            Expr::Builtin(b, args) => self.float_builtin(fi, *b, args)?,
            Expr::If(..) | Expr::Block(_) | Expr::Call(..) | Expr::Schema(..) => {
                let (code, at) = self.via_slot(fi, e)?;
                CF::Code(Box::new(move |f| {
                    code(f);
                    f.f[at]
                }))
            }
            _ => return Err(unsupported("this float expression", e)),
        })
    }

    /// Evaluate a compound expression into a fresh slot; returns code and
    /// the float slot (or int slot for ints and bools).
    fn via_slot(&mut self, fi: usize, e: &TExpr) -> R<(V, usize)> {
        let slot = self.alloc(e.ty);
        let at = match slot {
            Slot::F(a) | Slot::I(a) => a,
            Slot::None => return Err(unsupported("this value", e)),
        };
        let code: V = match &e.kind {
            Expr::If(c, then, els) => {
                let c = self.bool(fi, c)?.code();
                let (ts, tw) = self.value_block(fi, then, slot)?;
                let (es, ew) = self.value_block(fi, els, slot)?;
                if self.value_jumps {
                    return Ok((
                        Box::new(move |f| {
                            // Skipped while a jump unwinds; a jump out of a
                            // branch is handed to the enclosing statement.
                            if f.unwind != Flow::Normal {
                                return Flow::Normal;
                            }
                            let take = c(f);
                            if f.unwind != Flow::Normal {
                                return Flow::Normal;
                            }
                            let (stmts, write) = if take { (&ts, &tw) } else { (&es, &ew) };
                            match stmts(f) {
                                Flow::Normal => write(f),
                                flow => {
                                    f.unwind = flow;
                                    Flow::Normal
                                }
                            }
                        }),
                        at,
                    ));
                }
                Box::new(move |f| {
                    if c(f) {
                        ts(f);
                        tw(f)
                    } else {
                        es(f);
                        ew(f)
                    }
                })
            }
            Expr::Block(b) => {
                let (bs, w) = self.value_block(fi, b, slot)?;
                if self.value_jumps {
                    return Ok((
                        Box::new(move |f| {
                            if f.unwind != Flow::Normal {
                                return Flow::Normal;
                            }
                            match bs(f) {
                                Flow::Normal => w(f),
                                flow => {
                                    f.unwind = flow;
                                    Flow::Normal
                                }
                            }
                        }),
                        at,
                    ));
                }
                Box::new(move |f| {
                    bs(f);
                    w(f)
                })
            }
            Expr::Call(callee, args) => {
                let setup = self.call_setup(fi, *callee, args)?;
                let ret = self.rets[*callee];
                let n = match e.ty {
                    Ty::Vec(n) => n as usize,
                    _ => 1,
                };
                match (ret, slot) {
                    (Slot::F(r), Slot::F(d)) => Box::new(move |f| {
                        setup(f);
                        f.copy(r, d, n);
                        Flow::Normal
                    }),
                    (Slot::I(r), Slot::I(d)) => Box::new(move |f| {
                        setup(f);
                        f.i[d] = f.i[r];
                        Flow::Normal
                    }),
                    _ => return Err(unsupported("this call", e)),
                }
            }
            Expr::Schema(i, args) => self.host_call(fi, *i, args, slot, e)?,
            _ => return Err(unsupported("this expression", e)),
        };
        Ok((code, at))
    }

    fn index(&mut self, fi: usize, v: &TExpr, i: &TExpr) -> R<CF> {
        let n = v.ty.vec_dim().unwrap_or(0) as i64;
        if let Expr::Int(k) = i.kind {
            if let Some(k) = resolve_index(k, n) {
                return Ok(self.vector(fi, v)?.component(k));
            }
        }
        let vec = self.vector(fi, v)?;
        let (base, code) = (vec.base, vec.code);
        let idx = self.int(fi, i)?.code();
        let span = i.span;
        Ok(CF::Code(Box::new(move |f| {
            if let Some(c) = &code {
                c(f);
            }
            let k = idx(f);
            match resolve_index(k, n) {
                Some(k) => f.f[base + k],
                None => {
                    f.fail(ExecError::IndexOutOfRange {
                        index: k,
                        len: n as usize,
                        span,
                    });
                    0.0
                }
            }
        })))
    }

    fn float_builtin(&mut self, fi: usize, b: Builtin, args: &[TExpr]) -> R<CF> {
        Ok(match (b, args) {
            // `norm([a, b, c])`: straight from the components, no vector.
            (
                Builtin::Norm,
                [TExpr {
                    kind: Expr::VecLit(items),
                    ..
                }],
            ) if items.len() == 3 => {
                let [a, b, c] = [&items[0], &items[1], &items[2]];
                let (a, b, c) = (self.float(fi, a)?, self.float(fi, b)?, self.float(fi, c)?);
                CF::Code(Box::new(move |f| {
                    let (x, y, z) = (a.get(f), b.get(f), c.get(f));
                    builtins::norm(&[x, y, z])
                }))
            }
            (Builtin::Norm, [v]) => vector::norm(self.vector(fi, v)?),
            (Builtin::Dot, [a, b]) => {
                let (a, b) = (self.vector(fi, a)?, self.vector(fi, b)?);
                vector::dot(a, b)
            }
            (Builtin::Clip, [x, lo, hi]) => {
                let (x, lo, hi) = (
                    self.float(fi, x)?.code(),
                    self.float(fi, lo)?,
                    self.float(fi, hi)?,
                );
                match (lo, hi) {
                    (CF::Const(l), CF::Const(h)) => {
                        CF::Code(Box::new(move |f| builtins::clip(x(f), l, h)))
                    }
                    (lo, hi) => {
                        let (lo, hi) = (lo.code(), hi.code());
                        CF::Code(Box::new(move |f| {
                            let v = x(f);
                            builtins::clip(v, lo(f), hi(f))
                        }))
                    }
                }
            }
            (Builtin::Min | Builtin::Max, [a, c]) => {
                let (a, c) = (self.float(fi, a)?, self.float(fi, c)?);
                if b == Builtin::Min {
                    super::scalar::specialise!(CF, a, c, |x, y| builtins::fmin(x, y))
                } else {
                    super::scalar::specialise!(CF, a, c, |x, y| builtins::fmax(x, y))
                }
            }
            (Builtin::Atan2, [y, x]) => {
                let (y, x) = (self.float(fi, y)?, self.float(fi, x)?);
                super::scalar::specialise!(CF, y, x, |a, c| a.atan2(c))
            }
            (Builtin::Unary(u), [x]) => {
                let x = self.float(fi, x)?;
                match x {
                    CF::Const(c) => CF::Const(u.apply(c)),
                    other => {
                        let c = other.code();
                        CF::Code(Box::new(move |f| u.apply(c(f))))
                    }
                }
            }
            _ => {
                return Err(CompileError::Unsupported {
                    what: format!("`{}` yielding a float", builtins::name(b)),
                    span: Span::point(0),
                })
            }
        })
    }

    pub(super) fn int(&mut self, fi: usize, e: &TExpr) -> R<CI> {
        if let Some((setup, e)) = self.defer_reads(fi, e)? {
            let inner = self.int(fi, &e)?.code();
            return Ok(CI::Code(Box::new(move |f| {
                setup(f);
                inner(f)
            })));
        }
        Ok(match &e.kind {
            Expr::Int(i) => CI::Const(*i),
            Expr::Local(l) => CI::Slot(self.islot(fi, *l)),
            Expr::Neg(x) => {
                let x = self.int(fi, x)?.code();
                let span = e.span;
                CI::Code(Box::new(move |f| {
                    let v = x(f);
                    v.checked_neg().unwrap_or_else(|| {
                        f.fail(ExecError::Overflow { op: "-", span });
                        0
                    })
                }))
            }
            Expr::Binary(op, a, b) => {
                let (a, b) = (self.int(fi, a)?, self.int(fi, b)?);
                int_arith(*op, a, b, e.span)
            }
            Expr::Builtin(b, args) => {
                let codes: Vec<_> = args
                    .iter()
                    .map(|a| self.int(fi, a).map(CI::code))
                    .collect::<R<_>>()?;
                match (b, codes.as_slice()) {
                    (Builtin::Unary(UnaryFn::Abs), [_]) => {
                        let x = codes
                            .into_iter()
                            .next()
                            .ok_or_else(|| unsupported("abs", e))?;
                        let span = e.span;
                        CI::Code(Box::new(move |f| {
                            let v = x(f);
                            v.checked_abs().unwrap_or_else(|| {
                                f.fail(ExecError::Overflow { op: "abs", span });
                                0
                            })
                        }))
                    }
                    (Builtin::Min | Builtin::Max, [_, _]) => {
                        let mut it = codes.into_iter();
                        let (a, c) = (
                            it.next().ok_or_else(|| unsupported("min", e))?,
                            it.next().ok_or_else(|| unsupported("min", e))?,
                        );
                        if *b == Builtin::Min {
                            CI::Code(Box::new(move |f| {
                                let x = a(f);
                                x.min(c(f))
                            }))
                        } else {
                            CI::Code(Box::new(move |f| {
                                let x = a(f);
                                x.max(c(f))
                            }))
                        }
                    }
                    _ => return Err(unsupported("this integer builtin", e)),
                }
            }
            Expr::If(..) | Expr::Block(_) | Expr::Call(..) | Expr::Schema(..) => {
                let (code, at) = self.via_slot(fi, e)?;
                CI::Code(Box::new(move |f| {
                    code(f);
                    f.i[at]
                }))
            }
            _ => return Err(unsupported("this integer expression", e)),
        })
    }

    pub(super) fn bool(&mut self, fi: usize, e: &TExpr) -> R<CB> {
        if let Some((setup, e)) = self.defer_reads(fi, e)? {
            let inner = self.bool(fi, &e)?.code();
            return Ok(CB::Code(Box::new(move |f| {
                setup(f);
                inner(f)
            })));
        }
        Ok(match &e.kind {
            Expr::Bool(b) => CB::Const(*b),
            Expr::Local(l) => CB::Slot(self.islot(fi, *l)),
            Expr::Not(x) => match self.bool(fi, x)? {
                CB::Const(b) => CB::Const(!b),
                other => CB::Not(Box::new(other)),
            },
            Expr::And(a, b) => CB::And(Box::new(self.bool(fi, a)?), Box::new(self.bool(fi, b)?)),
            Expr::Or(a, b) => CB::Or(Box::new(self.bool(fi, a)?), Box::new(self.bool(fi, b)?)),
            Expr::Binary(op, a, b) => match (a.ty, b.ty) {
                (Ty::Float, Ty::Float) => {
                    let (a, b) = (self.float(fi, a)?, self.float(fi, b)?);
                    float_compare(*op, a, b)
                }
                (Ty::Int, Ty::Int) => {
                    let (a, b) = (self.int(fi, a)?, self.int(fi, b)?);
                    int_compare(*op, a, b)
                }
                (Ty::Bool, Ty::Bool) => {
                    let (a, b) = (self.bool(fi, a)?.code(), self.bool(fi, b)?.code());
                    if *op == BinOp::Eq {
                        CB::Code(Box::new(move |f| a(f) == b(f)))
                    } else {
                        CB::Code(Box::new(move |f| a(f) != b(f)))
                    }
                }
                _ => return Err(unsupported("this comparison", e)),
            },
            Expr::If(..) | Expr::Block(_) | Expr::Call(..) | Expr::Schema(..) => {
                let (code, at) = self.via_slot(fi, e)?;
                CB::Code(Box::new(move |f| {
                    code(f);
                    f.i[at] != 0
                }))
            }
            _ => return Err(unsupported("this bool expression", e)),
        })
    }

    pub(super) fn vector(&mut self, fi: usize, e: &TExpr) -> R<CV> {
        self.vector_at(fi, e, None)
    }

    /// Compile a vector expression. Element-wise operations write straight
    /// into `into` when given (each component is read before it is
    /// written, so `v = v * 2.0` is safe); other forms may leave the value
    /// elsewhere, and `CV::store` copies it.
    fn vector_at(&mut self, fi: usize, e: &TExpr, into: Option<usize>) -> R<CV> {
        if let Some((setup, e)) = self.defer_reads(fi, e)? {
            let inner = self.vector_at(fi, &e, into)?;
            let (base, n, code) = (inner.base, inner.n, inner.code);
            return Ok(CV {
                base,
                n,
                code: Some(vector::v(move |f| {
                    setup(f);
                    CV::eval(&code, f);
                })),
            });
        }
        let n = e.ty.vec_dim().unwrap_or(0) as usize;
        Ok(match &e.kind {
            Expr::Local(l) => CV::at(self.fslot(fi, *l), n),
            Expr::VecLit(items) => {
                let consts: Option<Vec<f64>> = items
                    .iter()
                    .map(|x| match &x.kind {
                        Expr::Float(c) => Some(*c),
                        Expr::ToFloat(i) => match i.kind {
                            Expr::Int(k) => Some(k as f64),
                            _ => None,
                        },
                        _ => None,
                    })
                    .collect();
                let dst = self.alloc_f(n);
                match consts {
                    Some(values) => {
                        self.init_f[dst..dst + n].copy_from_slice(&values);
                        CV::at(dst, n)
                    }
                    None => {
                        let cs = items
                            .iter()
                            .map(|x| self.float(fi, x))
                            .collect::<R<Vec<_>>>()?;
                        vector::from_components(cs, dst)
                    }
                }
            }
            Expr::Neg(x) => {
                let x = self.vector(fi, x)?;
                let dst = into.unwrap_or_else(|| self.alloc_f(n));
                vector::map(x, dst, |v| -v)
            }
            Expr::Binary(op, a, b) => {
                let dst = into.unwrap_or_else(|| self.alloc_f(n));
                match (a.ty, b.ty) {
                    (Ty::Vec(_), Ty::Vec(_)) => {
                        let a = self.vector(fi, a)?;
                        let b = self.vector(fi, b)?;
                        vector::vec_vec(*op, a, b, dst)
                    }
                    (Ty::Vec(_), _) => {
                        let a = self.vector(fi, a)?;
                        let b = self.float(fi, b)?;
                        vector::vec_scalar(*op, a, b, false, dst)
                    }
                    _ => {
                        let s = self.float(fi, a)?;
                        let v = self.vector(fi, b)?;
                        vector::vec_scalar(*op, v, s, true, dst)
                    }
                }
            }
            Expr::Swizzle { base, start, len } => {
                self.vector(fi, base)?.slice(*start as usize, *len as usize)
            }
            Expr::Builtin(b, args) => self.vector_builtin(fi, *b, args, n, into)?,
            Expr::If(..) | Expr::Block(_) | Expr::Call(..) | Expr::Schema(..) => {
                let (code, at) = self.via_slot(fi, e)?;
                CV {
                    base: at,
                    n,
                    code: Some(code),
                }
            }
            _ => return Err(unsupported("this vector expression", e)),
        })
    }

    fn operand(&mut self, fi: usize, e: &TExpr) -> R<Operand> {
        Ok(if matches!(e.ty, Ty::Vec(_)) {
            Operand::V(self.vector(fi, e)?)
        } else {
            Operand::S(self.float(fi, e)?)
        })
    }

    fn vector_builtin(
        &mut self,
        fi: usize,
        b: Builtin,
        args: &[TExpr],
        n: usize,
        into: Option<usize>,
    ) -> R<CV> {
        let direct = !matches!(b, Builtin::Vec3);
        let dst = match into {
            Some(d) if direct => d,
            _ => self.alloc_f(n),
        };
        Ok(match (b, args) {
            // A fresh temporary is never written, so it holds zeros; a
            // given destination must be cleared each call.
            (Builtin::Zeros, _) if into.is_none() => CV::at(dst, n),
            (Builtin::Zeros, _) => CV {
                base: dst,
                n,
                code: Some(vector::v(move |f| f.zero(dst, n))),
            },
            (Builtin::Vec3, [x, y, z]) => {
                let cs = vec![self.float(fi, x)?, self.float(fi, y)?, self.float(fi, z)?];
                vector::from_components(cs, dst)
            }
            (Builtin::Normalize, [v]) => vector::normalize(self.vector(fi, v)?, dst),
            (Builtin::Cross, [a, c]) => {
                let (a, c) = (self.vector(fi, a)?, self.vector(fi, c)?);
                vector::cross(a, c, dst)
            }
            (Builtin::Clip, [x, lo, hi]) => {
                let x = self.vector(fi, x)?;
                let (lo, hi) = (self.operand(fi, lo)?, self.operand(fi, hi)?);
                vector::clip(x, lo, hi, dst)
            }
            (Builtin::Min | Builtin::Max, [a, c]) => {
                let (a, c) = (self.operand(fi, a)?, self.operand(fi, c)?);
                vector::min_max(a, c, n, b == Builtin::Min, dst)
            }
            (Builtin::Unary(u), [x]) => vector::unary(u, self.vector(fi, x)?, dst),
            _ => {
                return Err(CompileError::Unsupported {
                    what: format!("`{}` yielding a vector", builtins::name(b)),
                    span: Span::point(0),
                })
            }
        })
    }

    /// Code for a call to a helper: arguments are evaluated into call-site
    /// temporaries first (an argument may call the same helper), then copied
    /// into the parameters, then the body runs.
    fn call_setup(&mut self, fi: usize, callee: usize, args: &[TExpr]) -> R<S> {
        let body = self.function_body(callee)?;
        let params = self.program.functions[callee].params.clone();
        let mut evals: Vec<V> = Vec::new();
        let mut copies: Vec<(Slot, Slot, usize)> = Vec::new();
        for (arg, p) in args.iter().zip(params) {
            let tmp = self.alloc(arg.ty);
            evals.push(self.store(fi, arg, tmp)?);
            let width = arg.ty.vec_dim().map_or(1, usize::from);
            copies.push((tmp, self.local_slot(callee, p), width));
        }
        let guard = self.value_jumps;
        Ok(s(move |f| {
            for e in &evals {
                e(f);
            }
            // While a jump unwinds, Rhai would not have made this call.
            if guard && f.unwind != Flow::Normal {
                return Flow::Normal;
            }
            for &(from, to, n) in &copies {
                match (from, to) {
                    (Slot::F(a), Slot::F(b)) => f.copy(a, b, n),
                    (Slot::I(a), Slot::I(b)) => f.i[b] = f.i[a],
                    _ => {}
                }
            }
            body(f);
            Flow::Normal
        }))
    }

    /// A host primitive writing its result to `slot`.
    fn host_call(
        &mut self,
        fi: usize,
        index: usize,
        args: &[TExpr],
        slot: Slot,
        e: &TExpr,
    ) -> R<V> {
        let decl = &self.schema.functions[index];
        if decl.kind != FunctionKind::Host {
            return Err(unsupported("a reward-API call inside an expression", e));
        }
        let host = self
            .schema
            .host_fn(&decl.name)
            .cloned()
            .ok_or_else(|| CompileError::UnboundHost(decl.name.clone()))?;
        let name = decl.name.clone();
        if args.len() > MAX_PARAMS {
            return Err(unsupported(
                &format!("a host call with more than {MAX_PARAMS} arguments"),
                e,
            ));
        }
        let mut evals = Vec::new();
        let mut readers = Vec::new();
        for a in args {
            let tmp = self.alloc(a.ty);
            evals.push(self.store(fi, a, tmp)?);
            readers.push((tmp, a.ty));
        }
        let (width, to_int) = match e.ty {
            Ty::Vec(n) => (n as usize, false),
            Ty::Int | Ty::Bool => (1, true),
            _ => (1, false),
        };
        let span = e.span;
        let guard = self.value_jumps;
        Ok(Box::new(move |f: &mut Frame| {
            for ev in &evals {
                ev(f);
            }
            if guard && f.unwind != Flow::Normal {
                return Flow::Normal;
            }
            // Fixed-size buffers: no allocation per call.
            let mut out = [0.0f64; MAX_VECTOR_DIM as usize];
            let result = {
                let mut host_args = [HostArg::Float(0.0); MAX_PARAMS];
                for (k, (slot, ty)) in readers.iter().enumerate() {
                    host_args[k] = match (*slot, *ty) {
                        (Slot::F(a), Ty::Vec(n)) => HostArg::Vec(&f.f[a..a + n as usize]),
                        (Slot::F(a), _) => HostArg::Float(f.f[a]),
                        (Slot::I(a), Ty::Bool) => HostArg::Bool(f.i[a] != 0),
                        (Slot::I(a), _) => HostArg::Int(f.i[a]),
                        (Slot::None, _) => HostArg::Float(0.0),
                    };
                }
                host(&host_args[..readers.len()], &mut out[..width])
            };
            match result {
                Err(message) => f.fail(ExecError::Host {
                    name: name.clone(),
                    message,
                    span,
                }),
                Ok(()) => match slot {
                    Slot::F(d) => f.f[d..d + width].copy_from_slice(&out[..width]),
                    Slot::I(d) if to_int => f.i[d] = out[0] as i64,
                    _ => {}
                },
            }
            Flow::Normal
        }))
    }

    /// A setter, reset or plan call: recorded for the reward specification.
    fn schema_effect(&mut self, fi: usize, index: usize, args: &[TExpr], span: Span) -> R<S> {
        let decl = &self.schema.functions[index];
        if decl.kind == FunctionKind::Host {
            let tmp = self.alloc(self.schema.ty(&decl.returns));
            let call = TExpr {
                kind: Expr::Schema(index, args.to_vec()),
                ty: self.schema.ty(&decl.returns),
                span,
            };
            let code = self.host_call(fi, index, args, tmp, &call)?;
            return Ok(s(move |f| {
                code(f);
                Flow::Normal
            }));
        }
        type Reader = Box<dyn Fn(&mut Frame) -> ArgValue + Send + Sync>;
        let mut readers: Vec<Reader> = Vec::new();
        for a in args {
            let r: Reader = match (&a.kind, a.ty) {
                (Expr::Name { name, .. }, _) => {
                    let name = name.clone();
                    Box::new(move |_| ArgValue::Name(name.clone()))
                }
                (_, Ty::Unit) => Box::new(|_| ArgValue::Unset),
                (_, Ty::Float) => {
                    let c = self.float(fi, a)?.code();
                    Box::new(move |f| ArgValue::Float(c(f)))
                }
                (_, Ty::Int) => {
                    let c = self.int(fi, a)?.code();
                    Box::new(move |f| ArgValue::Int(c(f)))
                }
                (_, Ty::Bool) => {
                    let c = self.bool(fi, a)?.code();
                    Box::new(move |f| ArgValue::Bool(c(f)))
                }
                (_, Ty::Vec(n)) => {
                    let v = self.vector(fi, a)?;
                    let base = v.base;
                    let code = v.code;
                    Box::new(move |f| {
                        if let Some(c) = &code {
                            c(f);
                        }
                        ArgValue::Vec(f.f[base..base + n as usize].to_vec())
                    })
                }
                _ => return Err(unsupported("this argument", a)),
            };
            readers.push(r);
        }
        Ok(s(move |f| {
            if f.calls.len() >= MAX_RECORDED_CALLS {
                f.fail(ExecError::TooManyCalls {
                    limit: MAX_RECORDED_CALLS,
                    span,
                });
                return Flow::Return;
            }
            let args = readers.iter().map(|r| r(f)).collect();
            f.calls.push(RecordedCall {
                function: index,
                args,
            });
            Flow::Normal
        }))
    }
}

/// A `for` loop over a constant range; with `CHARGE`, each trip charges
/// one against the frame's budget first (the second wall).
fn for_loop<const CHARGE: bool>(
    (start, end, inclusive): (i64, i64, bool),
    v: usize,
    body: S,
    span: Span,
) -> S {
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

fn target_ty(place: &Place, local_ty: Ty) -> Ty {
    match place {
        Place::Local(_) => local_ty,
        Place::Swizzle(_, _, 1) | Place::Index(..) => Ty::Float,
        Place::Swizzle(_, _, len) => Ty::Vec(*len),
    }
}

/// The local a function yields, when its body ends in that local and it
/// has no `return` anywhere.
fn returned_local(f: &crate::lang::ir::Function) -> Option<LocalId> {
    let Some(TExpr {
        kind: Expr::Local(l),
        ..
    }) = &f.body.tail
    else {
        return None;
    };
    let mut returns = false;
    fn scan(b: &Block, found: &mut bool) {
        for st in &b.stmts {
            match st {
                Stmt::Return(_) => *found = true,
                Stmt::For { body, .. } => scan(body, found),
                _ => {}
            }
        }
    }
    scan(&f.body, &mut returns);
    crate::lang::ir::visit_exprs(&f.body, &mut |e| {
        if let Expr::If(_, t, x) = &e.kind {
            scan(t, &mut returns);
            scan(x, &mut returns);
        }
        if let Expr::Block(b) = &e.kind {
            scan(b, &mut returns);
        }
    });
    (!returns).then_some(*l)
}

/// Rhai's index rule: negative counts from the end.
#[inline]
fn resolve_index(i: i64, n: i64) -> Option<usize> {
    let k = if i < 0 { i + n } else { i };
    (0..n).contains(&k).then_some(k as usize)
}

/// The arms of an `if / else if / ... / else` chain and its final block.
fn if_chain(e: &TExpr) -> (Vec<(&TExpr, &Block)>, &Block) {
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
fn branches(arms: Vec<(CB, S)>, last: S) -> S {
    let mut arms: Vec<(super::scalar::B, S)> =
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
fn unwound() -> S {
    s(|f| std::mem::replace(&mut f.unwind, Flow::Normal))
}

fn sequence(mut stmts: Vec<S>) -> S {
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
