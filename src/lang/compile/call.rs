//! Calls: helper functions (arguments into the callee's slots), host
//! primitives, and the reward API's recorded calls.

use super::compiler::{s, CompileResult, Compiler, Flow, StmtCode};
use super::vector::VectorCode;
use super::{
    unsupported, ArgValue, CompileError, ExecError, Frame, RecordedCall, Slot, MAX_RECORDED_CALLS,
};
use crate::lang::ir::{Expr, TExpr};
use crate::lang::schema::{FunctionKind, HostArg, MAX_PARAMS};
use crate::lang::source::Span;
use crate::lang::types::{Ty, MAX_VECTOR_DIM};

impl<'p> Compiler<'p> {
    /// Code for a call to a helper: arguments are evaluated into call-site
    /// temporaries first (an argument may call the same helper), then copied
    /// into the parameters, then the body runs.
    pub(super) fn call_setup(
        &mut self,
        fi: usize,
        callee: usize,
        args: &[TExpr],
    ) -> CompileResult<StmtCode> {
        let body = self.function_body(callee)?;
        let params = self.program.functions[callee].params.clone();
        let mut evals: Vec<VectorCode> = Vec::new();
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
                    (Slot::Float(a), Slot::Float(b)) => f.copy(a, b, n),
                    (Slot::Int(a), Slot::Int(b)) => f.i[b] = f.i[a],
                    _ => {}
                }
            }
            body(f);
            Flow::Normal
        }))
    }

    /// A host primitive writing its result to `slot`.
    pub(super) fn host_call(
        &mut self,
        fi: usize,
        index: usize,
        args: &[TExpr],
        slot: Slot,
        e: &TExpr,
    ) -> CompileResult<VectorCode> {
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
        // Names are literals (the checker allows nothing else), kept here
        // rather than in a slot.
        let mut names: Vec<Option<String>> = Vec::new();
        for a in args {
            if let Expr::Name { name, .. } = &a.kind {
                names.push(Some(name.clone()));
                readers.push((Slot::None, a.ty));
                continue;
            }
            let tmp = self.alloc(a.ty);
            evals.push(self.store(fi, a, tmp)?);
            readers.push((tmp, a.ty));
            names.push(None);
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
                    if let Some(name) = &names[k] {
                        host_args[k] = HostArg::Name(name);
                        continue;
                    }
                    host_args[k] = match (*slot, *ty) {
                        (Slot::Float(a), Ty::Vec(n)) => HostArg::Vec(&f.f[a..a + n as usize]),
                        (Slot::Float(a), _) => HostArg::Float(f.f[a]),
                        (Slot::Int(a), Ty::Bool) => HostArg::Bool(f.i[a] != 0),
                        (Slot::Int(a), _) => HostArg::Int(f.i[a]),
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
                    Slot::Float(d) => f.f[d..d + width].copy_from_slice(&out[..width]),
                    Slot::Int(d) if to_int => f.i[d] = out[0] as i64,
                    _ => {}
                },
            }
            Flow::Normal
        }))
    }

    /// A setter, reset or plan call: recorded for the reward specification.
    pub(super) fn schema_effect(
        &mut self,
        fi: usize,
        index: usize,
        args: &[TExpr],
        span: Span,
    ) -> CompileResult<StmtCode> {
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
