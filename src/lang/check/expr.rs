//! Checking expressions: literals, variables, operators, indexing,
//! properties and method-call chains.

use rhai::{ASTFlags, Expr as RExpr};

use super::stmt::{to_float, IfUse};
use super::{error_expr, nearest, Checker, FnCx};
use crate::lang::builtins::CONSTANTS;
use crate::lang::diagnostic::{Code, Diagnostic};
use crate::lang::ir::{swizzle, BinOp, Expr, TExpr};
use crate::lang::source::Span;
use crate::lang::types::{Ty, MAX_VECTOR_DIM};

impl<'a> Checker<'a> {
    /// Check an expression whose value is used.
    pub(super) fn expr(&mut self, cx: &mut FnCx, e: &'a RExpr) -> TExpr {
        let span = self.span(e.start_position());
        let lit = |kind, ty| TExpr { kind, ty, span };
        match e {
            RExpr::IntegerConstant(i, _) => lit(Expr::Int(*i), Ty::Int),
            RExpr::FloatConstant(x, _) => lit(Expr::Float(**x), Ty::Float),
            RExpr::BoolConstant(b, _) => lit(Expr::Bool(*b), Ty::Bool),
            RExpr::Unit(_) => lit(Expr::Unit, Ty::Unit),
            RExpr::StringConstant(..) | RExpr::InterpolatedString(..) | RExpr::CharConstant(..) => {
                self.error(
                    Diagnostic::error(Code::StringValue, span, "strings are not values in lingo")
                        .with_label("a string")
                        .with_help("strings are accepted only as entity names, in the arguments of functions that take them"),
                );
                error_expr(span)
            }
            RExpr::Array(items, _) => self.vector_literal(cx, items, span),
            RExpr::DynamicConstant(d, _) => {
                if let Some(items) = d.read_lock::<rhai::Array>() {
                    let mut out = Vec::new();
                    for item in items.iter() {
                        // An int component stays marked as one: stored, it
                        // would stay an int in Rhai (`int_vectors`).
                        let x = match (item.as_float(), item.as_int()) {
                            (Ok(x), _) => Expr::Float(x),
                            (_, Ok(i)) => Expr::ToFloat(Box::new(TExpr {
                                kind: Expr::Int(i),
                                ty: Ty::Int,
                                span,
                            })),
                            _ => return self.unsupported(span, "this constant"),
                        };
                        out.push(TExpr {
                            kind: x,
                            ty: Ty::Float,
                            span,
                        });
                    }
                    let n = out.len() as u16;
                    return TExpr {
                        kind: Expr::VecLit(out),
                        ty: Ty::Vec(n),
                        span,
                    };
                }
                if d.is_fnptr() {
                    self.error(
                        Diagnostic::error(
                            Code::Closure,
                            span,
                            "closures and function pointers are not part of lingo",
                        )
                        .with_label("a closure")
                        .with_help("write a named helper `fn` and call it"),
                    );
                    return error_expr(span);
                }
                self.unsupported(span, "this constant")
            }
            RExpr::Map(..) => {
                self.error(
                    Diagnostic::error(Code::ObjectMap, span, "object maps are not part of lingo")
                        .with_label("`#{ ... }` map")
                        .with_help("use separate variables or a vector"),
                );
                error_expr(span)
            }
            RExpr::ThisPtr(_) => {
                self.error(
                    Diagnostic::error(Code::ThisPointer, span, "`this` is not part of lingo")
                        .with_label("`this`")
                        .with_help("pass the value as a parameter"),
                );
                error_expr(span)
            }
            RExpr::Variable(v, _, _) => self.variable(cx, &v.1, span),
            RExpr::Stmt(block) => match block.statements() {
                [rhai::Stmt::If(fc, pos)] => self.if_expr(cx, fc, self.span(*pos), IfUse::Value),
                _ => self.block_expr(cx, block),
            },
            RExpr::FnCall(fc, pos) => self.call(cx, fc, *pos, None),
            RExpr::MethodCall(fc, pos) => self.call(cx, fc, *pos, None),
            RExpr::And(items, _) | RExpr::Or(items, _) => {
                let is_and = matches!(e, RExpr::And(..));
                let mut iter = items.iter();
                let first = iter.next().map(|x| self.condition(cx, x));
                let mut acc = first.unwrap_or_else(|| error_expr(span));
                for item in iter {
                    let rhs = self.condition(cx, item);
                    let s = acc.span.to(rhs.span);
                    let kind = if is_and {
                        Expr::And(Box::new(acc), Box::new(rhs))
                    } else {
                        Expr::Or(Box::new(acc), Box::new(rhs))
                    };
                    acc = TExpr {
                        kind,
                        ty: Ty::Bool,
                        span: s,
                    };
                }
                acc
            }
            RExpr::Index(x, flags, pos) => {
                let base = self.expr(cx, &x.lhs);
                self.chain(cx, base, Link::Index, &x.rhs, *flags, self.span(*pos))
            }
            RExpr::Dot(x, flags, pos) => {
                let base = self.expr(cx, &x.lhs);
                self.chain(cx, base, Link::Dot, &x.rhs, *flags, self.span(*pos))
            }
            RExpr::Property(p, pos) => {
                self.error(
                    Diagnostic::error(
                        Code::Unsupported,
                        self.span(*pos),
                        format!("property `{}` without a value", p.2),
                    )
                    .with_label("property"),
                );
                error_expr(span)
            }
            RExpr::Coalesce(..) => self.unsupported(span, "`??`"),
            #[allow(unreachable_patterns)]
            _ => self.unsupported(span, "this expression"),
        }
    }

    pub(super) fn unsupported(&mut self, span: Span, what: &str) -> TExpr {
        self.error(
            Diagnostic::error(
                Code::Unsupported,
                span,
                format!("{what} is not supported in lingo"),
            )
            .with_label("unsupported"),
        );
        error_expr(span)
    }

    fn vector_literal(&mut self, cx: &mut FnCx, items: &'a [RExpr], span: Span) -> TExpr {
        if items.is_empty() {
            self.error(
                Diagnostic::error(Code::TypeMismatch, span, "an empty vector has no dimension")
                    .with_label("empty")
                    .with_help("write `zeros(n)`"),
            );
            return error_expr(span);
        }
        if items.len() > MAX_VECTOR_DIM as usize {
            self.error(
                Diagnostic::error(
                    Code::VectorTooLarge,
                    span,
                    format!(
                        "vectors have at most {MAX_VECTOR_DIM} components, this has {}",
                        items.len()
                    ),
                )
                .with_label("too large"),
            );
            return error_expr(span);
        }
        let mut out = Vec::with_capacity(items.len());
        let mut bad = false;
        for item in items {
            let x = self.expr(cx, item);
            if !x.ty.is_scalar_number() && x.ty != Ty::Error {
                self.error(
                    Diagnostic::error(
                        Code::TypeMismatch,
                        x.span,
                        format!("vector components must be numbers, not `{}`", x.ty),
                    )
                    .with_label("not a number")
                    .with_help("lingo vectors are flat: write each component"),
                );
                bad = true;
            }
            out.push(to_float(x));
        }
        if bad {
            return error_expr(span);
        }
        let n = out.len() as u16;
        TExpr {
            kind: Expr::VecLit(out),
            ty: Ty::Vec(n),
            span,
        }
    }

    /// A variable read.
    pub(super) fn variable(&mut self, cx: &mut FnCx, name: &str, span: Span) -> TExpr {
        if let Some(id) = cx.lookup(name) {
            let ty = cx.locals[id.0 as usize].ty;
            return TExpr {
                kind: Expr::Local(id),
                ty,
                span,
            };
        }
        if let Some((_, value, _)) = CONSTANTS.iter().find(|c| c.0 == name) {
            return TExpr {
                kind: Expr::Float(*value),
                ty: Ty::Float,
                span,
            };
        }
        if matches!(name, "None" | "True" | "False" | "np" | "numpy" | "math") {
            // The Python-habit pass reports these with a fix.
            self.error(
                Diagnostic::error(
                    Code::UnknownVariable,
                    span,
                    format!("`{name}` is not defined"),
                )
                .with_label("Python name"),
            );
            return error_expr(span);
        }
        let mut d = Diagnostic::error(
            Code::UnknownVariable,
            span,
            format!("cannot find `{name}` in this scope"),
        )
        .with_label("not found");
        let is_input = self.schema.input_decl(name).is_some();
        if is_input && cx.is_entry {
            d = d.with_help(format!(
                "`{name}` is an input of {}: add it to the parameters of `{}`",
                self.schema.name, cx.name
            ));
            if let Some(close) = cx.params_close {
                let text = self.src.text();
                let open = text[..close].rfind('(').unwrap_or(close);
                let empty = text[open + 1..close].trim().is_empty();
                let insert = if empty {
                    name.to_string()
                } else {
                    format!(", {name}")
                };
                d = d.with_fix(
                    format!("add the input `{name}` as a parameter"),
                    Span::point(close),
                    insert,
                );
            }
        } else if is_input {
            d = d.with_help(format!("`{name}` is an input; pass it to `{}` as an argument (helpers see only their parameters)", cx.name));
        } else if self.take_suggestion() {
            let mut names = cx.visible_names();
            if cx.is_entry {
                names.extend(self.schema.inputs.iter().map(|i| i.name.clone()));
            }
            let refs: Vec<&str> = names.iter().map(String::as_str).collect();
            if let Some(n) = nearest(name, &refs) {
                let n = n.to_string();
                if cx.lookup(&n).is_some() {
                    d = d.with_fix(format!("did you mean `{n}`?"), span, n);
                } else {
                    d = d.with_help(format!("did you mean the input `{n}`?"));
                }
            }
        }
        self.error(d);
        error_expr(span)
    }

    /// Apply one link of an index/dot chain. Rhai nests the rest of a chain
    /// in the right-hand side; `BREAK` marks the last link.
    fn chain(
        &mut self,
        cx: &mut FnCx,
        base: TExpr,
        link: Link,
        rhs: &'a RExpr,
        flags: ASTFlags,
        span: Span,
    ) -> TExpr {
        let last = flags.intersects(ASTFlags::BREAK);
        match link {
            Link::Index if last => {
                let index = self.expr(cx, rhs);
                self.index(cx, base, index, span)
            }
            Link::Index => match rhs {
                RExpr::Index(x, f, p) | RExpr::Dot(x, f, p) => {
                    let index = self.expr(cx, &x.lhs);
                    let cur = self.index(cx, base, index, span);
                    let next = if matches!(rhs, RExpr::Index(..)) {
                        Link::Index
                    } else {
                        Link::Dot
                    };
                    self.chain(cx, cur, next, &x.rhs, *f, self.span(*p))
                }
                _ => {
                    let index = self.expr(cx, rhs);
                    self.index(cx, base, index, span)
                }
            },
            Link::Dot => match rhs {
                RExpr::Property(p, pos) => self.property(base, &p.2, self.span(*pos)),
                RExpr::MethodCall(fc, pos) => self.call(cx, fc, *pos, Some(base)),
                RExpr::Index(x, f, p) | RExpr::Dot(x, f, p) => {
                    let cur = match &x.lhs {
                        RExpr::Property(pr, pos) => self.property(base, &pr.2, self.span(*pos)),
                        RExpr::MethodCall(fc, pos) => self.call(cx, fc, *pos, Some(base)),
                        other => {
                            return self.unsupported(
                                self.span(other.start_position()),
                                "this member access",
                            )
                        }
                    };
                    let next = if matches!(rhs, RExpr::Index(..)) {
                        Link::Index
                    } else {
                        Link::Dot
                    };
                    self.chain(cx, cur, next, &x.rhs, *f, self.span(*p))
                }
                other => self.unsupported(self.span(other.start_position()), "this member access"),
            },
        }
    }

    /// `base[index]`.
    pub(super) fn index(&mut self, cx: &mut FnCx, base: TExpr, index: TExpr, span: Span) -> TExpr {
        if base.ty == Ty::Error || index.ty == Ty::Error {
            return error_expr(span);
        }
        let Ty::Vec(n) = base.ty else {
            self.error(
                Diagnostic::error(
                    Code::TypeMismatch,
                    base.span,
                    format!("only vectors can be indexed, this is `{}`", base.ty),
                )
                .with_label(format!("`{}`", base.ty)),
            );
            return error_expr(span);
        };
        if index.ty != Ty::Int {
            self.error(
                Diagnostic::error(
                    Code::TypeMismatch,
                    index.span,
                    format!("an index must be an `int`, not `{}`", index.ty),
                )
                .with_label("not an int")
                .with_help("index with an integer literal or a `for` loop variable"),
            );
            return error_expr(span);
        }
        if let Some(i) = self.const_int(cx, &index) {
            // Rhai counts negative indices from the end.
            let ok = (0..n as i64).contains(&i) || (-(n as i64)..0).contains(&i);
            if !ok {
                self.error(
                    Diagnostic::error(
                        Code::IndexOutOfRange,
                        index.span,
                        format!("index {i} is out of range for a `vec{n}`"),
                    )
                    .with_label(format!("valid indices are 0 to {}", n - 1))
                    .with_secondary(base.span, format!("this has {n} components")),
                );
                return error_expr(span);
            }
        }
        let s = base.span.to(index.span);
        TExpr {
            kind: Expr::Index(Box::new(base), Box::new(index)),
            ty: Ty::Float,
            span: s,
        }
    }

    /// `base.x`, `base.xyz`, ...
    pub(super) fn property(&mut self, base: TExpr, name: &str, span: Span) -> TExpr {
        if base.ty == Ty::Error {
            return error_expr(span);
        }
        let Some((start, len)) = swizzle(name) else {
            let d = Diagnostic::error(Code::Unsupported, span, format!("no property `{name}`"))
                .with_label("unknown property")
                .with_help(
                    "vectors have `.x .y .z .w` and `.xyz`; other values have no properties",
                );
            let d = match name {
                "len" | "length" | "size" => d.with_help("vector sizes are fixed by their type"),
                _ => d,
            };
            self.error(d);
            return error_expr(span);
        };
        let Ty::Vec(n) = base.ty else {
            self.error(
                Diagnostic::error(
                    Code::TypeMismatch,
                    base.span,
                    format!("`.{name}` needs a vector, this is `{}`", base.ty),
                )
                .with_label(format!("`{}`", base.ty)),
            );
            return error_expr(span);
        };
        if start + len > n {
            self.error(
                Diagnostic::error(
                    Code::IndexOutOfRange,
                    span,
                    format!(
                        "`.{name}` needs at least {} components; this is a `vec{n}`",
                        start + len
                    ),
                )
                .with_label("out of range"),
            );
            return error_expr(span);
        }
        let ty = if len == 1 { Ty::Float } else { Ty::Vec(len) };
        let s = base.span.to(span);
        TExpr {
            kind: Expr::Swizzle {
                base: Box::new(base),
                start,
                len,
            },
            ty,
            span: s,
        }
    }

    /// Check a unary operator.
    pub(super) fn unary(&mut self, op: &str, x: TExpr, span: Span) -> TExpr {
        if x.ty == Ty::Error {
            return error_expr(span);
        }
        let s = span.to(x.span);
        match (op, x.ty) {
            ("-", Ty::Int | Ty::Float | Ty::Vec(_)) => {
                let ty = x.ty;
                TExpr {
                    kind: Expr::Neg(Box::new(x)),
                    ty,
                    span: s,
                }
            }
            ("+", Ty::Int | Ty::Float) => x,
            ("!", Ty::Bool) => TExpr {
                kind: Expr::Not(Box::new(x)),
                ty: Ty::Bool,
                span: s,
            },
            _ => {
                self.error(
                    Diagnostic::error(
                        Code::TypeMismatch,
                        span,
                        format!("`{op}` cannot be applied to `{}`", x.ty),
                    )
                    .with_label(format!("`{}`", x.ty)),
                );
                error_expr(span)
            }
        }
    }

    /// Check a binary operator; returns the IR node.
    pub(super) fn binary(&mut self, op: BinOp, a: TExpr, b: TExpr, span: Span) -> TExpr {
        let (ty, a, b) = self.binary_types(op, a, b, span);
        if ty == Ty::Error {
            return error_expr(span);
        }
        let s = a.span.to(b.span);
        TExpr {
            kind: Expr::Binary(op, Box::new(a), Box::new(b)),
            ty,
            span: s,
        }
    }

    /// The result type of `a op b`, with the operands coerced. Returns the
    /// right operand coerced as the third value so compound assignment can
    /// reuse it.
    pub(super) fn binary_types(
        &mut self,
        op: BinOp,
        a: TExpr,
        b: TExpr,
        span: Span,
    ) -> (Ty, TExpr, TExpr) {
        use Ty::*;
        if a.ty == Error || b.ty == Error {
            return (Error, a, b);
        }
        let arithmetic = matches!(op, BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div);
        let result = match (a.ty, b.ty) {
            (Int, Int) => Some(if op.is_comparison() { Bool } else { Int }),
            (Int | Float, Int | Float) => {
                let ty = if op.is_comparison() { Bool } else { Float };
                return (ty, to_float(a), to_float(b));
            }
            (Bool, Bool) if matches!(op, BinOp::Eq | BinOp::Ne) => Some(Bool),
            (Vec(n), Vec(m)) if arithmetic && n == m => Some(Vec(n)),
            (Vec(n), Int | Float) if arithmetic => return (Vec(n), a, to_float(b)),
            (Int | Float, Vec(n)) if arithmetic => return (Vec(n), to_float(a), b),
            _ => None,
        };
        match result {
            Some(t) => (t, a, b),
            None => {
                let mut d = Diagnostic::error(
                    Code::TypeMismatch,
                    span,
                    format!("`{}` {} `{}` is not defined", a.ty, op.symbol(), b.ty),
                )
                .with_label(format!("`{}` and `{}`", a.ty, b.ty))
                .with_secondary(a.span, format!("`{}`", a.ty))
                .with_secondary(b.span, format!("`{}`", b.ty));
                d = match (a.ty, b.ty) {
                    (Vec(n), Vec(m)) if n != m => d.with_help(format!("vectors must have the same dimension ({n} vs {m}); use `.xyz` or index components")),
                    (Vec(_), _) | (_, Vec(_)) if op.is_comparison() => d.with_help("compare components (`v.x < 0.1`) or lengths (`norm(v) < 0.1`)"),
                    _ => d,
                };
                self.error(d);
                (Error, a, b)
            }
        }
    }
}

#[derive(Clone, Copy)]
enum Link {
    Index,
    Dot,
}
