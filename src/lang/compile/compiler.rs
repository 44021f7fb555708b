//! The compiler's state: the frame's slot layout (a float and an int
//! slot per local, per function), and one compiled body per function.
//! Its methods are split by what they compile, as the checker's are:
//! statements (`stmt`), expressions by type (`expr`), calls (`call`).

use std::sync::Arc;

use super::{CompileError, Frame, Slot};
use crate::lang::ir::{Block, Expr, LocalId, Program, Stmt, TExpr};
use crate::lang::schema::Schema;
use crate::lang::types::Ty;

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
pub(crate) type StmtCode = Arc<dyn Fn(&mut Frame) -> Flow + Send + Sync>;

pub(super) type CompileResult<T> = Result<T, CompileError>;

/// Statement code from a closure.
pub(super) fn s(f: impl Fn(&mut Frame) -> Flow + Send + Sync + 'static) -> StmtCode {
    Arc::new(f)
}

pub(crate) struct Compiler<'p> {
    pub(super) program: &'p Program,
    pub(super) schema: &'p Schema,
    pub(super) locals: Vec<Vec<Slot>>,
    pub(super) rets: Vec<Slot>,
    pub(super) init_f: Vec<f64>,
    ni: usize,
    pub(super) bodies: Vec<Option<StmtCode>>,
    /// Whether loops charge their trips (always, but for measuring).
    pub charge_loops: bool,
    /// Whether a jump can leave a value anywhere in the program
    /// (`effects`): only then is code compiled with the unwind checks.
    pub(super) value_jumps: bool,
    /// Whether a value anywhere in the program assigns a variable
    /// (`effects`): only then are variable reads deferred.
    pub(super) value_assigns: bool,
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

    pub(super) fn alloc_f(&mut self, n: usize) -> usize {
        let at = self.init_f.len();
        self.init_f.resize(at + n, 0.0);
        at
    }

    pub(super) fn alloc_i(&mut self) -> usize {
        self.ni += 1;
        self.ni - 1
    }

    pub(super) fn alloc(&mut self, ty: Ty) -> Slot {
        match ty {
            Ty::Float => Slot::Float(self.alloc_f(1)),
            Ty::Vec(n) => Slot::Float(self.alloc_f(n as usize)),
            Ty::Int | Ty::Bool => Slot::Int(self.alloc_i()),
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
                    if matches!(slots[l.0 as usize], Slot::Float(_))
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

    pub(super) fn fslot(&self, fi: usize, l: LocalId) -> usize {
        match self.locals[fi][l.0 as usize] {
            Slot::Float(s) => s,
            _ => usize::MAX,
        }
    }

    pub(super) fn islot(&self, fi: usize, l: LocalId) -> usize {
        match self.locals[fi][l.0 as usize] {
            Slot::Int(s) => s,
            _ => usize::MAX,
        }
    }

    /// The body of function `fi`, compiled once and shared by call sites.
    pub fn function_body(&mut self, fi: usize) -> CompileResult<StmtCode> {
        if let Some(b) = &self.bodies[fi] {
            return Ok(b.clone());
        }
        let ret = self.rets[fi];
        let program = self.program;
        let body = self.body_block(fi, &program.functions[fi].body, ret)?;
        self.bodies[fi] = Some(body.clone());
        Ok(body)
    }
}

/// The local a function yields, when its body ends in that local and it
/// has no `return` anywhere.
pub(super) fn returned_local(f: &crate::lang::ir::Function) -> Option<LocalId> {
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
