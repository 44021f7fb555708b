//! Checking calls: operators (which rhai represents as calls), builtins,
//! helper functions and schema functions.

use rhai::{Expr as RExpr, FnCallExpr, Position};

use super::stmt::to_float;
use super::{error_expr, nearest, Checker, FnCx};
use crate::lang::builtins::{self, Builtin, UnaryFn, ALIASES, BUILTINS};
use crate::lang::diagnostic::{Code, Diagnostic};
use crate::lang::ir::{BinOp, Expr, TExpr};
use crate::lang::schema::{DefaultValue, FunctionDecl, FunctionKind, ValueType};
use crate::lang::source::Span;
use crate::lang::types::{Ty, MAX_VECTOR_DIM};

/// What an argument of an unknown call looks like, to match it against
/// the signatures of the names it may have meant.
enum ArgShape {
    /// A string literal: an entity name.
    Name,
    /// `()`: an unset optional argument.
    Unset,
    /// A value of this type.
    Value(Ty),
}

impl<'a> Checker<'a> {
    /// Check a call. `receiver` is the value before the dot of a method
    /// call (`v.norm()` is `norm(v)`, as in Rhai).
    pub(super) fn call(
        &mut self,
        cx: &mut FnCx,
        fc: &'a FnCallExpr,
        pos: Position,
        receiver: Option<TExpr>,
    ) -> TExpr {
        let span = self.span(pos);
        let name = fc.name.as_str();
        if receiver.is_none() && (fc.op_token.is_some() || is_operator(name)) {
            return self.operator(cx, name, &fc.args, span);
        }
        if fc.capture_parent_scope {
            return self.unsupported(span, "calling with `!` (capturing the caller's scope)");
        }
        match name {
            "print" | "debug" => {
                self.error(
                    Diagnostic::error(
                        Code::PrintDebug,
                        span,
                        format!("`{name}` is not available: programs cannot reach the host"),
                    )
                    .with_label("output is not allowed")
                    .with_help("`lingo run --trace` records every step's inputs and outputs"),
                );
                return error_expr(span);
            }
            "eval" => {
                self.error(
                    Diagnostic::error(Code::Eval, span, "`eval` is not allowed")
                        .with_label("runs code from a string")
                        .with_help("write the code directly"),
                );
                return error_expr(span);
            }
            "Fn" | "call" | "curry" | "is_def_fn" => {
                self.error(
                    Diagnostic::error(
                        Code::Closure,
                        span,
                        "function pointers are not part of lingo",
                    )
                    .with_label("function pointer")
                    .with_help("call the function by name"),
                );
                return error_expr(span);
            }
            "range" => {
                self.error(
                    Diagnostic::error(
                        Code::NonConstantRange,
                        span,
                        "`range(...)` is Python; lingo writes `0..N`",
                    )
                    .with_label("Python range")
                    .with_help("write `for i in 0..N { ... }`"),
                );
                return error_expr(span);
            }
            _ => {}
        }
        if self.fns.contains_key(name) {
            return self.user_call(cx, name, fc, receiver, span);
        }
        if let Some(b) = builtins::lookup(name) {
            let args = self.args(cx, &fc.args, receiver);
            return self.builtin(cx, b, args, span);
        }
        if let Some(i) = self.schema.functions.iter().position(|f| f.name == name) {
            return self.schema_call(cx, i, &fc.args, receiver, span);
        }
        self.unknown_call(cx, name, fc, receiver, span)
    }

    /// A call of a function nobody declares. Its arguments are still
    /// checked for their own errors, except string literals: those are
    /// probably entity names of the function the program meant. A "did you
    /// mean" is an automatic fix only when the candidate accepts these
    /// arguments; a name that is merely close is a help line, since
    /// `fix --write` once turned `set_l2_distance_reward("palm", "apple")`
    /// into `tan("palm", "apple")`.
    fn unknown_call(
        &mut self,
        cx: &mut FnCx,
        name: &str,
        fc: &'a FnCallExpr,
        receiver: Option<TExpr>,
        span: Span,
    ) -> TExpr {
        self.unknown_calls.push(name.to_string());
        let mut shapes: Vec<ArgShape> = receiver
            .map(|r| ArgShape::Value(r.ty))
            .into_iter()
            .collect();
        for a in &fc.args {
            shapes.push(match a {
                RExpr::StringConstant(..) => ArgShape::Name,
                RExpr::Unit(_) => ArgShape::Unset,
                _ => ArgShape::Value(self.expr(cx, a).ty),
            });
        }
        let mut d = Diagnostic::error(
            Code::UnknownFunction,
            span,
            format!("cannot find function `{name}`"),
        )
        .with_label("not a builtin, a schema function or a helper");
        let search = self.take_suggestion();
        let mut candidates: Vec<&str> = Vec::new();
        if search {
            candidates.extend(BUILTINS.iter().map(|b| b.name));
            candidates.extend(self.schema.functions.iter().map(|f| f.name.as_str()));
            candidates.extend(self.fns.keys().map(String::as_str));
        }
        let alias = ALIASES
            .iter()
            .find(|(a, _)| *a == name)
            .map(|(_, b)| *b)
            .filter(|t| *t != "zeros");
        let accepts = |c: &str| self.accepts(c, &shapes);
        let compatible: Vec<&str> = candidates.iter().copied().filter(|c| accepts(c)).collect();
        let fix = alias
            .filter(|a| accepts(a))
            .or_else(|| nearest(name, &compatible));
        let name_span = Span::new(span.start, span.start + name.len());
        if let Some(target) = fix {
            d = d.with_fix(format!("did you mean `{target}`?"), name_span, target);
        } else if let Some(close) = alias.or_else(|| nearest(name, &candidates)) {
            d = d.with_help(format!(
                "`{close}` has a similar name but does not take these arguments: {}",
                self.signature_of(close)
            ));
        } else {
            d = d.with_help(
                "`lingo schema NAME --format md` lists every function a program may call",
            );
        }
        self.error(d);
        error_expr(span)
    }

    /// Whether `callee` (a builtin, schema function or helper) accepts a
    /// call with arguments of these shapes.
    fn accepts(&self, callee: &str, args: &[ArgShape]) -> bool {
        use ArgShape::{Name, Unset, Value};
        let num = |a: &ArgShape| matches!(a, Value(t) if t.is_scalar_number() || *t == Ty::Error);
        let vec = |a: &ArgShape| matches!(a, Value(Ty::Vec(_) | Ty::Error));
        let num_or_vec = |a: &ArgShape| num(a) || vec(a);
        if let Some(b) = builtins::lookup(callee) {
            return match (b, args) {
                (Builtin::Zeros, [Value(Ty::Int | Ty::Error)]) => true,
                (Builtin::Vec3, [x, y, z]) => num(x) && num(y) && num(z),
                (Builtin::Norm | Builtin::Normalize, [v]) => vec(v),
                (Builtin::Dot, [a, b]) => vec(a) && vec(b),
                (Builtin::Cross, [a, b]) => [a, b]
                    .iter()
                    .all(|v| matches!(v, Value(Ty::Vec(3) | Ty::Error))),
                (Builtin::Clip, [x, lo, hi]) => num_or_vec(x) && num_or_vec(lo) && num_or_vec(hi),
                (Builtin::Min | Builtin::Max, [a, b]) => num_or_vec(a) && num_or_vec(b),
                (Builtin::Atan2, [y, x]) => num(y) && num(x),
                (Builtin::Unary(_), [x]) => num_or_vec(x),
                _ => false,
            };
        }
        if let Some(decl) = self.schema.functions.iter().find(|f| f.name == callee) {
            if args.len() < decl.min_arity() || args.len() > decl.params.len() {
                return false;
            }
            return decl.params.iter().zip(args).all(|(p, a)| match (a, &p.ty) {
                (Name, ValueType::Name(_)) => true,
                (Unset, _) => p.optional,
                (Value(Ty::Error), _) => true,
                (Value(t), want) => {
                    !matches!(want, ValueType::Name(_)) && t.coerces_to(self.schema.ty(want))
                }
                (Name, _) => false,
            });
        }
        match self.fns.get(callee) {
            Some(f) => {
                f.params.len() == args.len()
                    && args.iter().all(|a| matches!(a, Value(t) if *t != Ty::Unit))
            }
            None => false,
        }
    }

    /// How `callee` is called, for a help line.
    fn signature_of(&self, callee: &str) -> String {
        if let Some(b) = BUILTINS.iter().find(|b| b.name == callee) {
            return format!("`{}`", b.signature);
        }
        if let Some(decl) = self.schema.functions.iter().find(|f| f.name == callee) {
            let params: Vec<String> = decl
                .params
                .iter()
                .map(|p| format!("{}: {}", p.name, p.ty))
                .collect();
            return format!("`{}({})`", decl.name, params.join(", "));
        }
        match self.fns.get(callee) {
            Some(f) => format!("`{}({})`", callee, f.params.join(", ")),
            None => format!("`{callee}`"),
        }
    }

    fn args(&mut self, cx: &mut FnCx, args: &'a [RExpr], receiver: Option<TExpr>) -> Vec<TExpr> {
        receiver
            .into_iter()
            .chain(args.iter().map(|a| self.expr(cx, a)))
            .collect()
    }

    fn operator(&mut self, cx: &mut FnCx, name: &str, args: &'a [RExpr], span: Span) -> TExpr {
        match args {
            [x] => {
                let x = self.expr(cx, x);
                self.unary(name, x, span)
            }
            [a, b] => match BinOp::from_symbol(name) {
                Some(op) => {
                    let (a, b) = (self.expr(cx, a), self.expr(cx, b));
                    self.binary(op, a, b, span)
                }
                None if name == ".." || name == "..=" => {
                    self.error(
                        Diagnostic::error(
                            Code::Unsupported,
                            span,
                            "ranges exist only in `for` loops",
                        )
                        .with_label("range")
                        .with_help("write `for i in 0..N { ... }`"),
                    );
                    error_expr(span)
                }
                None => self.unsupported(span, &format!("the operator `{name}`")),
            },
            _ => self.unsupported(span, &format!("the operator `{name}`")),
        }
    }

    fn user_call(
        &mut self,
        cx: &mut FnCx,
        name: &str,
        fc: &'a FnCallExpr,
        receiver: Option<TExpr>,
        span: Span,
    ) -> TExpr {
        let args = self.args(cx, &fc.args, receiver);
        let want = self.fns[name].params.len();
        if args.len() != want {
            let params = self.fns[name].params.join(", ");
            self.error(
                Diagnostic::error(
                    Code::WrongArity,
                    span,
                    format!(
                        "`{name}` takes {want} argument{}, but {} were given",
                        plural(want),
                        args.len()
                    ),
                )
                .with_label(format!("expected `{name}({params})`"))
                .with_secondary(self.fns[name].name_span, "defined here"),
            );
            return error_expr(span);
        }
        if args.iter().any(|a| a.ty == Ty::Error) {
            return error_expr(span);
        }
        for a in &args {
            if matches!(a.ty, Ty::Unit | Ty::Name(_)) {
                self.error(
                    Diagnostic::error(
                        Code::TypeMismatch,
                        a.span,
                        format!("`{}` cannot be passed to a helper", a.ty),
                    )
                    .with_label("not a value"),
                );
                return error_expr(span);
            }
        }
        let types: Vec<Ty> = args.iter().map(|a| a.ty).collect();
        if !self.may_instantiate(name, &types, span) {
            return error_expr(span);
        }
        match self.instantiate(name, types, false, None) {
            Some((index, ret)) if ret != Ty::Error => TExpr {
                kind: Expr::Call(index, args),
                ty: ret,
                span,
            },
            _ => error_expr(span),
        }
    }

    fn builtin(&mut self, cx: &mut FnCx, b: Builtin, args: Vec<TExpr>, span: Span) -> TExpr {
        let name = builtins::name(b);
        let signature = BUILTINS
            .iter()
            .find(|x| x.builtin == b)
            .map_or("", |x| x.signature);
        let arity = match b {
            Builtin::Zeros | Builtin::Norm | Builtin::Normalize | Builtin::Unary(_) => 1,
            Builtin::Dot | Builtin::Cross | Builtin::Min | Builtin::Max | Builtin::Atan2 => 2,
            Builtin::Vec3 | Builtin::Clip => 3,
        };
        if args.len() != arity {
            self.error(
                Diagnostic::error(
                    Code::WrongArity,
                    span,
                    format!(
                        "`{name}` takes {arity} argument{}, but {} were given",
                        plural(arity),
                        args.len()
                    ),
                )
                .with_label(format!("expected `{signature}`")),
            );
            return error_expr(span);
        }
        if args.iter().any(|a| a.ty == Ty::Error) {
            return error_expr(span);
        }
        let tys: Vec<Ty> = args.iter().map(|a| a.ty).collect();
        let vec_or_num = |t: Ty| t.is_scalar_number() || matches!(t, Ty::Vec(_));
        let ret = match (b, tys.as_slice()) {
            (Builtin::Zeros, [Ty::Int]) => match self.const_int(cx, &args[0]) {
                Some(n) if (1..=MAX_VECTOR_DIM as i64).contains(&n) => Some(Ty::Vec(n as u16)),
                Some(n) => {
                    self.error(
                        Diagnostic::error(
                            Code::VectorTooLarge,
                            args[0].span,
                            format!("`zeros({n})`: vectors have 1 to {MAX_VECTOR_DIM} components"),
                        )
                        .with_label("size out of range"),
                    );
                    return error_expr(span);
                }
                None => {
                    self.error(
                        Diagnostic::error(
                            Code::TypeMismatch,
                            args[0].span,
                            "`zeros` needs a constant size",
                        )
                        .with_label("not a constant")
                        .with_help("write the size as a literal, e.g. `zeros(4)`"),
                    );
                    return error_expr(span);
                }
            },
            (Builtin::Vec3, [a, b, c])
                if a.is_scalar_number() && b.is_scalar_number() && c.is_scalar_number() =>
            {
                Some(Ty::Vec(3))
            }
            (Builtin::Norm, [Ty::Vec(_)]) => Some(Ty::Float),
            (Builtin::Normalize, [Ty::Vec(n)]) => Some(Ty::Vec(*n)),
            (Builtin::Dot, [Ty::Vec(n), Ty::Vec(m)]) if n == m => Some(Ty::Float),
            (Builtin::Cross, [Ty::Vec(3), Ty::Vec(3)]) => Some(Ty::Vec(3)),
            (Builtin::Clip, [x, lo, hi])
                if x.is_scalar_number() && lo.is_scalar_number() && hi.is_scalar_number() =>
            {
                Some(Ty::Float)
            }
            (Builtin::Clip, [Ty::Vec(n), lo, hi])
                if [lo, hi]
                    .iter()
                    .all(|t| t.is_scalar_number() || **t == Ty::Vec(*n)) =>
            {
                Some(Ty::Vec(*n))
            }
            (Builtin::Min | Builtin::Max, [Ty::Int, Ty::Int]) => Some(Ty::Int),
            (Builtin::Min | Builtin::Max, [x, y])
                if x.is_scalar_number() && y.is_scalar_number() =>
            {
                Some(Ty::Float)
            }
            (Builtin::Min | Builtin::Max, [x, y]) if vec_or_num(*x) && vec_or_num(*y) => {
                match (x, y) {
                    (Ty::Vec(n), Ty::Vec(m)) if n == m => Some(Ty::Vec(*n)),
                    (Ty::Vec(n), s) | (s, Ty::Vec(n)) if s.is_scalar_number() => Some(Ty::Vec(*n)),
                    _ => None,
                }
            }
            (Builtin::Atan2, [y, x]) if y.is_scalar_number() && x.is_scalar_number() => {
                Some(Ty::Float)
            }
            (Builtin::Unary(UnaryFn::Abs), [Ty::Int]) => Some(Ty::Int),
            (Builtin::Unary(_), [t]) if t.is_scalar_number() => Some(Ty::Float),
            (Builtin::Unary(_), [Ty::Vec(n)]) => Some(Ty::Vec(*n)),
            _ => None,
        };
        let Some(ret) = ret else {
            let given: Vec<String> = tys.iter().map(Ty::to_string).collect();
            let mut d = Diagnostic::error(
                Code::TypeMismatch,
                span,
                format!("`{name}` cannot take ({})", given.join(", ")),
            )
            .with_label(format!("expected `{signature}`"));
            for a in &args {
                d = d.with_secondary(a.span, format!("`{}`", a.ty));
            }
            if let (Builtin::Dot | Builtin::Min | Builtin::Max, [Ty::Vec(n), Ty::Vec(m)]) =
                (b, tys.as_slice())
            {
                d = d.with_help(format!("dimensions differ ({n} vs {m})"));
            }
            self.error(d);
            return error_expr(span);
        };
        // Integer arguments become floats except where the result is an int.
        let args = if ret == Ty::Int || b == Builtin::Zeros {
            args
        } else {
            args.into_iter().map(to_float).collect()
        };
        TExpr {
            kind: Expr::Builtin(b, args),
            ty: ret,
            span,
        }
    }

    fn schema_call(
        &mut self,
        cx: &mut FnCx,
        index: usize,
        raw: &'a [RExpr],
        receiver: Option<TExpr>,
        span: Span,
    ) -> TExpr {
        let decl: FunctionDecl = self.schema.functions[index].clone();
        // `reset_reward` and `execute_plan` are in every reward schema:
        // only the other calls say which robot a program is for.
        if !matches!(decl.kind, FunctionKind::Reset | FunctionKind::Plan) {
            self.schema_calls += 1;
        }
        let total = raw.len() + usize::from(receiver.is_some());
        if total < decl.min_arity() || total > decl.params.len() {
            let sig: Vec<String> = decl.params.iter().map(|p| p.name.clone()).collect();
            let want = if decl.min_arity() == decl.params.len() {
                format!("{}", decl.params.len())
            } else {
                format!("{} to {}", decl.min_arity(), decl.params.len())
            };
            self.error(
                Diagnostic::error(
                    Code::WrongArity,
                    span,
                    format!(
                        "`{}` takes {want} arguments, but {total} were given",
                        decl.name
                    ),
                )
                .with_label(format!("expected `{}({})`", decl.name, sig.join(", ")))
                .with_help(if decl.params.iter().any(|p| p.optional) {
                    "pass `()` for a parameter you do not set; do not leave it out"
                } else {
                    "see `lingo schema NAME --format md`"
                }),
            );
            return error_expr(span);
        }
        let mut args: Vec<TExpr> = Vec::with_capacity(decl.params.len());
        let mut receiver = receiver;
        let mut raw_iter = raw.iter();
        let mut ok = true;
        for (k, param) in decl.params.iter().enumerate() {
            let arg = if k == 0 && receiver.is_some() {
                receiver.take().map(Arg::Checked)
            } else {
                raw_iter.next().map(Arg::Raw)
            };
            let value = match arg {
                // `Schema::validate` admits defaults only on numbers,
                // bools and vectors; arity was checked above.
                None => {
                    let lit = |kind, ty| TExpr { kind, ty, span };
                    match param.default_value().unwrap_or(DefaultValue::Float(0.0)) {
                        DefaultValue::Int(i) => lit(Expr::Int(i), Ty::Int),
                        DefaultValue::Bool(b) => lit(Expr::Bool(b), Ty::Bool),
                        DefaultValue::Vec(v) => {
                            let n = v.len() as u16;
                            let items = v.into_iter().map(|x| lit(Expr::Float(x), Ty::Float));
                            lit(Expr::VecLit(items.collect()), Ty::Vec(n))
                        }
                        DefaultValue::Float(x) => lit(Expr::Float(x), Ty::Float),
                    }
                }
                Some(arg) => match self.schema_arg(cx, &decl, param, arg) {
                    Some(v) => v,
                    None => {
                        ok = false;
                        continue;
                    }
                },
            };
            args.push(value);
        }
        if !ok {
            return error_expr(span);
        }
        for group in &decl.exactly_one_unset {
            let unset: Vec<&String> = group
                .iter()
                .filter(|g| {
                    decl.params
                        .iter()
                        .position(|p| &p.name == *g)
                        .is_some_and(|i| args[i].ty == Ty::Unit)
                })
                .collect();
            if unset.len() != 1 {
                let (what, help) = if unset.is_empty() {
                    (
                        "all of them are set",
                        "pass `()` for the one you do not want",
                    )
                } else {
                    ("more than one is `()`", "give a value to all but one")
                };
                self.error(
                    Diagnostic::error(
                        Code::ArgumentConstraint,
                        span,
                        format!(
                            "exactly one of `{}` must be `()`, but {what}",
                            group.join("`, `")
                        ),
                    )
                    .with_label(format!("in this call to `{}`", decl.name))
                    .with_help(help),
                );
                return error_expr(span);
            }
        }
        if decl.kind == FunctionKind::Plan {
            if let Some(d) = args.first() {
                let value = match d.kind {
                    Expr::Float(x) => Some(x),
                    Expr::ToFloat(ref i) => self.const_int(cx, i).map(|i| i as f64),
                    _ => None,
                };
                let most = self.schema.max_plan_seconds;
                if let Some(x) = value.filter(|x| *x > most) {
                    self.error(
                        Diagnostic::error(
                            Code::PlanLimit,
                            d.span,
                            format!("a plan of {x} s is longer than the {most} s {} allows", self.schema.name),
                        )
                        .with_label("too long")
                        .with_help("a task plans a few seconds; give the duration in seconds, e.g. `execute_plan(4)`"),
                    );
                    return error_expr(span);
                }
                if let Some(x) = value.filter(|x| x.is_nan() || *x <= 0.0) {
                    self.error(
                        Diagnostic::error(
                            Code::BadPlanDuration,
                            d.span,
                            format!("a plan must last a positive time, not {x} s"),
                        )
                        .with_label("not positive")
                        .with_help("give the duration in seconds, e.g. `execute_plan(4)`"),
                    );
                    return error_expr(span);
                }
            }
        }
        let ret = self.schema.ty(&decl.returns);
        TExpr {
            kind: Expr::Schema(index, args),
            ty: ret,
            span,
        }
    }

    fn schema_arg(
        &mut self,
        cx: &mut FnCx,
        decl: &FunctionDecl,
        param: &crate::lang::schema::Param,
        arg: Arg<'a>,
    ) -> Option<TExpr> {
        if let ValueType::Name(set_name) = &param.ty {
            let set = self.schema.entity_set_index(set_name).unwrap_or(0);
            let names = &self.schema.entities[set as usize].names;
            let (text, span) = match arg {
                Arg::Raw(RExpr::StringConstant(s, pos)) => (s.to_string(), self.span(*pos)),
                Arg::Raw(RExpr::Unit(pos)) if param.optional => {
                    return Some(TExpr {
                        kind: Expr::Unit,
                        ty: Ty::Unit,
                        span: self.span(*pos),
                    });
                }
                Arg::Raw(other) => {
                    let e = self.expr(cx, other);
                    if e.ty != Ty::Error {
                        self.error(
                            Diagnostic::error(
                                Code::TypeMismatch,
                                e.span,
                                format!(
                                    "`{}` expects a {set_name} name as a string literal",
                                    param.name
                                ),
                            )
                            .with_label(format!("`{}`, not a name", e.ty))
                            .with_note(format!("{set_name} names: {}", names.join(", "))),
                        );
                    }
                    return None;
                }
                Arg::Checked(e) => {
                    self.error(
                        Diagnostic::error(
                            Code::TypeMismatch,
                            e.span,
                            format!("`{}` expects a {set_name} name", param.name),
                        )
                        .with_label("not a name"),
                    );
                    return None;
                }
            };
            return match names.iter().position(|n| *n == text) {
                Some(i) => Some(TExpr {
                    kind: Expr::Name {
                        set,
                        index: i as u16,
                        name: text,
                    },
                    ty: Ty::Name(set),
                    span,
                }),
                None => {
                    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
                    let mut d = Diagnostic::error(
                        Code::UnknownEntity,
                        span,
                        format!(
                            "`{text}` is not {} {set_name} of {}",
                            if set_name.starts_with(['a', 'e', 'i', 'o', 'u']) {
                                "an"
                            } else {
                                "a"
                            },
                            self.schema.name
                        ),
                    )
                    .with_label(format!("unknown {set_name}"))
                    .with_note(format!("{set_name} names: {}", names.join(", ")));
                    if let Some(n) = nearest(&text, &refs) {
                        d = d.with_fix(
                            format!("did you mean `\"{n}\"`?"),
                            span,
                            format!("\"{n}\""),
                        );
                    }
                    self.error(d);
                    None
                }
            };
        }
        let e = match arg {
            Arg::Raw(r) => self.expr(cx, r),
            Arg::Checked(e) => e,
        };
        if e.ty == Ty::Error {
            return None;
        }
        if e.ty == Ty::Unit {
            if param.optional {
                return Some(e);
            }
            self.error(
                Diagnostic::error(
                    Code::TypeMismatch,
                    e.span,
                    format!("`{}` of `{}` must be set", param.name, decl.name),
                )
                .with_label("`()` is not accepted here")
                .with_help(format!("pass a `{}`", param.ty)),
            );
            return None;
        }
        let want = self.schema.ty(&param.ty);
        if !e.ty.coerces_to(want) {
            let mut d = Diagnostic::error(
                Code::TypeMismatch,
                e.span,
                format!(
                    "`{}` of `{}` is a `{}`, but this is a `{}`",
                    param.name, decl.name, param.ty, e.ty
                ),
            )
            .with_label(format!("expected `{}`", param.ty));
            if param.optional {
                d = d.with_help("pass `()` to leave it unset");
            }
            self.error(d);
            return None;
        }
        let e = if want == Ty::Float { to_float(e) } else { e };
        if let (Some((lo, hi)), Expr::Float(x)) = (param.range, &e.kind) {
            if *x < lo || *x > hi {
                self.diags.push(
                    Diagnostic::warning(
                        Code::ValueOutOfRange,
                        e.span,
                        format!(
                            "`{}` = {x} is outside its documented range [{lo}, {hi}]",
                            param.name
                        ),
                    )
                    .with_label("outside the documented range"),
                );
            }
        }
        Some(e)
    }
}

enum Arg<'a> {
    Raw(&'a RExpr),
    Checked(TExpr),
}

fn is_operator(name: &str) -> bool {
    matches!(
        name,
        "+" | "-"
            | "*"
            | "/"
            | "%"
            | "**"
            | "<"
            | "<="
            | ">"
            | ">="
            | "=="
            | "!="
            | "!"
            | ".."
            | "..="
            | "&"
            | "|"
            | "^"
            | "<<"
            | ">>"
            | "in"
    )
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}
