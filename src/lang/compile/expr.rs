//! Expressions by type: floats, ints, bools and vectors, with the
//! builtins each type has.

use super::compiler::{CompileResult, Compiler, Flow};
use super::scalar::{
    float_arith, float_compare, int_arith, int_compare, BoolExpr, FloatExpr, IntExpr,
};
use super::vector::{self, Operand, VectorCode, VectorExpr};
use super::{unsupported, CompileError, ExecError, Slot};
use crate::lang::builtins::{self, Builtin, UnaryFn};
use crate::lang::ir::{BinOp, Expr, TExpr};
use crate::lang::source::Span;
use crate::lang::types::Ty;

impl<'p> Compiler<'p> {
    pub(super) fn float(&mut self, fi: usize, e: &TExpr) -> CompileResult<FloatExpr> {
        if let Some((setup, e)) = self.defer_reads(fi, e)? {
            let inner = self.float(fi, &e)?.code();
            return Ok(FloatExpr::Code(Box::new(move |f| {
                setup(f);
                inner(f)
            })));
        }
        Ok(match &e.kind {
            Expr::Float(x) => FloatExpr::Const(*x),
            Expr::Local(l) => FloatExpr::Slot(self.fslot(fi, *l)),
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
                FloatExpr::Code(Box::new(move |f| {
                    code(f);
                    f.f[at]
                }))
            }
            _ => return Err(unsupported("this float expression", e)),
        })
    }

    /// Evaluate a compound expression into a fresh slot; returns code and
    /// the float slot (or int slot for ints and bools).
    pub(super) fn via_slot(&mut self, fi: usize, e: &TExpr) -> CompileResult<(VectorCode, usize)> {
        let slot = self.alloc(e.ty);
        let at = match slot {
            Slot::Float(a) | Slot::Int(a) => a,
            Slot::None => return Err(unsupported("this value", e)),
        };
        let code: VectorCode = match &e.kind {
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
                    (Slot::Float(r), Slot::Float(d)) => Box::new(move |f| {
                        setup(f);
                        f.copy(r, d, n);
                        Flow::Normal
                    }),
                    (Slot::Int(r), Slot::Int(d)) => Box::new(move |f| {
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

    pub(super) fn index(&mut self, fi: usize, v: &TExpr, i: &TExpr) -> CompileResult<FloatExpr> {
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
        Ok(FloatExpr::Code(Box::new(move |f| {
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

    pub(super) fn float_builtin(
        &mut self,
        fi: usize,
        b: Builtin,
        args: &[TExpr],
    ) -> CompileResult<FloatExpr> {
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
                FloatExpr::Code(Box::new(move |f| {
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
                    (FloatExpr::Const(l), FloatExpr::Const(h)) => {
                        FloatExpr::Code(Box::new(move |f| builtins::clip(x(f), l, h)))
                    }
                    (lo, hi) => {
                        let (lo, hi) = (lo.code(), hi.code());
                        FloatExpr::Code(Box::new(move |f| {
                            let v = x(f);
                            builtins::clip(v, lo(f), hi(f))
                        }))
                    }
                }
            }
            (Builtin::Min | Builtin::Max, [a, c]) => {
                let (a, c) = (self.float(fi, a)?, self.float(fi, c)?);
                if b == Builtin::Min {
                    super::scalar::specialise!(FloatExpr, a, c, |x, y| builtins::fmin(x, y))
                } else {
                    super::scalar::specialise!(FloatExpr, a, c, |x, y| builtins::fmax(x, y))
                }
            }
            (Builtin::Atan2, [y, x]) => {
                let (y, x) = (self.float(fi, y)?, self.float(fi, x)?);
                super::scalar::specialise!(FloatExpr, y, x, |a, c| a.atan2(c))
            }
            (Builtin::Unary(u), [x]) => {
                let x = self.float(fi, x)?;
                match x {
                    FloatExpr::Const(c) => FloatExpr::Const(u.apply(c)),
                    other => {
                        let c = other.code();
                        FloatExpr::Code(Box::new(move |f| u.apply(c(f))))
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

    pub(super) fn int(&mut self, fi: usize, e: &TExpr) -> CompileResult<IntExpr> {
        if let Some((setup, e)) = self.defer_reads(fi, e)? {
            let inner = self.int(fi, &e)?.code();
            return Ok(IntExpr::Code(Box::new(move |f| {
                setup(f);
                inner(f)
            })));
        }
        Ok(match &e.kind {
            Expr::Int(i) => IntExpr::Const(*i),
            Expr::Local(l) => IntExpr::Slot(self.islot(fi, *l)),
            Expr::Neg(x) => {
                let x = self.int(fi, x)?.code();
                let span = e.span;
                IntExpr::Code(Box::new(move |f| {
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
                    .map(|a| self.int(fi, a).map(IntExpr::code))
                    .collect::<CompileResult<_>>()?;
                match (b, codes.as_slice()) {
                    (Builtin::Unary(UnaryFn::Abs), [_]) => {
                        let x = codes
                            .into_iter()
                            .next()
                            .ok_or_else(|| unsupported("abs", e))?;
                        let span = e.span;
                        IntExpr::Code(Box::new(move |f| {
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
                            IntExpr::Code(Box::new(move |f| {
                                let x = a(f);
                                x.min(c(f))
                            }))
                        } else {
                            IntExpr::Code(Box::new(move |f| {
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
                IntExpr::Code(Box::new(move |f| {
                    code(f);
                    f.i[at]
                }))
            }
            _ => return Err(unsupported("this integer expression", e)),
        })
    }

    pub(super) fn bool(&mut self, fi: usize, e: &TExpr) -> CompileResult<BoolExpr> {
        if let Some((setup, e)) = self.defer_reads(fi, e)? {
            let inner = self.bool(fi, &e)?.code();
            return Ok(BoolExpr::Code(Box::new(move |f| {
                setup(f);
                inner(f)
            })));
        }
        Ok(match &e.kind {
            Expr::Bool(b) => BoolExpr::Const(*b),
            Expr::Local(l) => BoolExpr::Slot(self.islot(fi, *l)),
            Expr::Not(x) => match self.bool(fi, x)? {
                BoolExpr::Const(b) => BoolExpr::Const(!b),
                other => BoolExpr::Not(Box::new(other)),
            },
            Expr::And(a, b) => {
                BoolExpr::And(Box::new(self.bool(fi, a)?), Box::new(self.bool(fi, b)?))
            }
            Expr::Or(a, b) => {
                BoolExpr::Or(Box::new(self.bool(fi, a)?), Box::new(self.bool(fi, b)?))
            }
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
                        BoolExpr::Code(Box::new(move |f| a(f) == b(f)))
                    } else {
                        BoolExpr::Code(Box::new(move |f| a(f) != b(f)))
                    }
                }
                _ => return Err(unsupported("this comparison", e)),
            },
            Expr::If(..) | Expr::Block(_) | Expr::Call(..) | Expr::Schema(..) => {
                let (code, at) = self.via_slot(fi, e)?;
                BoolExpr::Code(Box::new(move |f| {
                    code(f);
                    f.i[at] != 0
                }))
            }
            _ => return Err(unsupported("this bool expression", e)),
        })
    }

    pub(super) fn vector(&mut self, fi: usize, e: &TExpr) -> CompileResult<VectorExpr> {
        self.vector_at(fi, e, None)
    }

    /// Compile a vector expression. Element-wise operations write straight
    /// into `into` when given (each component is read before it is
    /// written, so `v = v * 2.0` is safe); other forms may leave the value
    /// elsewhere, and `VectorExpr::store` copies it.
    pub(super) fn vector_at(
        &mut self,
        fi: usize,
        e: &TExpr,
        into: Option<usize>,
    ) -> CompileResult<VectorExpr> {
        if let Some((setup, e)) = self.defer_reads(fi, e)? {
            let inner = self.vector_at(fi, &e, into)?;
            let (base, n, code) = (inner.base, inner.n, inner.code);
            return Ok(VectorExpr {
                base,
                n,
                code: Some(vector::v(move |f| {
                    setup(f);
                    VectorExpr::eval(&code, f);
                })),
            });
        }
        let n = e.ty.vec_dim().unwrap_or(0) as usize;
        Ok(match &e.kind {
            Expr::Local(l) => VectorExpr::at(self.fslot(fi, *l), n),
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
                        VectorExpr::at(dst, n)
                    }
                    None => {
                        let cs = items
                            .iter()
                            .map(|x| self.float(fi, x))
                            .collect::<CompileResult<Vec<_>>>()?;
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
                VectorExpr {
                    base: at,
                    n,
                    code: Some(code),
                }
            }
            _ => return Err(unsupported("this vector expression", e)),
        })
    }

    pub(super) fn operand(&mut self, fi: usize, e: &TExpr) -> CompileResult<Operand> {
        Ok(if matches!(e.ty, Ty::Vec(_)) {
            Operand::Vector(self.vector(fi, e)?)
        } else {
            Operand::Scalar(self.float(fi, e)?)
        })
    }

    pub(super) fn vector_builtin(
        &mut self,
        fi: usize,
        b: Builtin,
        args: &[TExpr],
        n: usize,
        into: Option<usize>,
    ) -> CompileResult<VectorExpr> {
        let direct = !matches!(b, Builtin::Vec3);
        let dst = match into {
            Some(d) if direct => d,
            _ => self.alloc_f(n),
        };
        Ok(match (b, args) {
            // A fresh temporary is never written, so it holds zeros; a
            // given destination must be cleared each call.
            (Builtin::Zeros, _) if into.is_none() => VectorExpr::at(dst, n),
            (Builtin::Zeros, _) => VectorExpr {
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
}

/// Rhai's index rule: negative counts from the end.
#[inline]
pub(super) fn resolve_index(i: i64, n: i64) -> Option<usize> {
    let k = if i < 0 { i + n } else { i };
    (0..n).contains(&k).then_some(k as usize)
}
