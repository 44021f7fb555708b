//! The closure compiler: typed IR in, a tree of Rust closures over a flat
//! slot frame out.
//!
//! Why it is fast: every local and temporary has a fixed slot, allocated
//! at compile time (no recursion means no function is active twice), so a
//! call touches no heap and no `Dynamic`. Scalar expressions compile to
//! `FloatExpr` — a constant, a slot or a closure — so leaves cost no
//! call and each operator specialises on its operands' shapes. Vector
//! results go to temporaries; reading a vector variable costs nothing.
//! Errors (integer overflow, a bad dynamic index, a failing host call) set
//! a flag in the frame instead of unwinding, so the hot path carries no
//! `Result`.

mod call;
mod compiler;
mod effects;
mod expr;
mod scalar;
mod stmt;
mod vector;

use std::fmt;

use super::ir::{Program, TExpr};
use super::schema::Schema;
use super::source::Span;
use super::types::Ty;

pub use compiler::Flow;

/// A value passed to a reward-API call, as recorded.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum ArgValue {
    /// A number.
    Float(f64),
    /// An integer.
    Int(i64),
    /// A boolean.
    Bool(bool),
    /// A vector.
    Vec(Vec<f64>),
    /// An entity name.
    Name(String),
    /// `()`: not set.
    Unset,
}

/// Most setter, reset and plan calls one run of a reward program records:
/// 64 plans of 1,024 terms each fit; a loop of setters within the operation
/// budget would otherwise hold up to a million calls.
pub const MAX_RECORDED_CALLS: usize = 1 << 16;

/// One executed call of a setter, reset or plan function.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedCall {
    /// Index of the function in the schema.
    pub function: usize,
    /// Every argument, defaults filled in.
    pub args: Vec<ArgValue>,
}

/// Why a compiled program failed while running.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ExecError {
    /// Integer arithmetic overflowed (Rhai reports the same).
    #[error("integer overflow in `{op}`")]
    Overflow {
        /// Operator.
        op: &'static str,
        /// Where.
        span: Span,
    },
    /// Integer division or remainder by zero.
    #[error("integer division by zero")]
    DivisionByZero {
        /// Where.
        span: Span,
    },
    /// An integer raised to a negative power.
    #[error("integer raised to a negative power")]
    NegativePower {
        /// Where.
        span: Span,
    },
    /// A computed index outside the vector.
    #[error("index {index} out of range for a vector of {len}")]
    IndexOutOfRange {
        /// The index.
        index: i64,
        /// The vector's dimension.
        len: usize,
        /// Where.
        span: Span,
    },
    /// The run went past the program's static operation bound. The bound
    /// is proven by the checker, so this is the second wall: it means a
    /// bug in lingo, never a slow program.
    #[error("the program ran more loop trips than its bound of {bound}")]
    OperationBudget {
        /// The trip bound.
        bound: u64,
        /// The loop where the budget ran out.
        span: Span,
    },
    /// A reward program made more reward-API calls than are recorded.
    #[error("more than {limit} reward-API calls in one run")]
    TooManyCalls {
        /// The limit ([`MAX_RECORDED_CALLS`]).
        limit: usize,
        /// The call that went over.
        span: Span,
    },
    /// A host primitive reported an error.
    #[error("host function `{name}` failed: {message}")]
    Host {
        /// Function.
        name: String,
        /// Its message.
        message: String,
        /// Where.
        span: Span,
    },
}

impl ExecError {
    /// Where in the program the error happened.
    pub fn span(&self) -> Span {
        match self {
            ExecError::Overflow { span, .. }
            | ExecError::DivisionByZero { span }
            | ExecError::NegativePower { span }
            | ExecError::IndexOutOfRange { span, .. }
            | ExecError::OperationBudget { span, .. }
            | ExecError::TooManyCalls { span, .. }
            | ExecError::Host { span, .. } => *span,
        }
    }
}

/// Why a checked program could not be compiled.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CompileError {
    /// The program calls a host primitive with no implementation bound.
    #[error("host function `{0}` is declared by the schema but has no implementation bound (Schema::bind_host)")]
    UnboundHost(String),
    /// A construct the compiler does not handle.
    #[error("{what} is not supported by the compiler")]
    Unsupported {
        /// What.
        what: String,
        /// Where.
        span: Span,
    },
}

/// The mutable state of one execution: every slot of every function.
#[derive(Clone)]
pub struct Frame {
    pub(crate) f: Box<[f64]>,
    pub(crate) i: Box<[i64]>,
    /// Boxed so that clearing it each call writes one word.
    pub(crate) err: Option<Box<ExecError>>,
    pub(crate) calls: Vec<RecordedCall>,
    /// Loop trips made so far in this call.
    pub(crate) ops: u64,
    /// The program's trip bound (`bound`): past it, the run stops.
    pub(crate) budget: u64,
    /// A jump leaving a value, on its way to the enclosing statement
    /// (`effects`); `Flow::Normal` otherwise.
    pub(crate) unwind: Flow,
}

impl Frame {
    /// Copy `n` float slots. Robot vectors are 2 to 7 long, where a plain
    /// loop beats the `memmove` call `copy_within` makes.
    #[inline(always)]
    pub(crate) fn copy(&mut self, src: usize, dst: usize, n: usize) {
        if src == dst {
            return;
        }
        // Straight-line code: LLVM turns a copy loop back into `memmove`.
        let f = &mut self.f;
        match n {
            1 => f[dst] = f[src],
            2 => {
                let (a, b) = (f[src], f[src + 1]);
                f[dst] = a;
                f[dst + 1] = b;
            }
            3 => {
                let (a, b, c) = (f[src], f[src + 1], f[src + 2]);
                f[dst] = a;
                f[dst + 1] = b;
                f[dst + 2] = c;
            }
            4 => {
                let (a, b, c, d) = (f[src], f[src + 1], f[src + 2], f[src + 3]);
                f[dst] = a;
                f[dst + 1] = b;
                f[dst + 2] = c;
                f[dst + 3] = d;
            }
            _ => f.copy_within(src..src + n, dst),
        }
    }

    /// Zero `n` slots: straight-line for small `n` (`fill` calls `memset`).
    #[inline]
    pub(crate) fn zero(&mut self, dst: usize, n: usize) {
        match &mut self.f[dst..dst + n] {
            [a, b, c] => (*a, *b, *c) = (0.0, 0.0, 0.0),
            [a, b, c, d] => (*a, *b, *c, *d) = (0.0, 0.0, 0.0, 0.0),
            rest => rest.fill(0.0),
        }
    }

    /// Write `values` into the slots from `dst`.
    #[inline]
    pub(crate) fn load(&mut self, dst: usize, values: &[f64]) {
        copy_short(&mut self.f[dst..dst + values.len()], values);
    }

    /// Read the slots from `src` into `out`.
    #[inline]
    pub(crate) fn store_into(&self, src: usize, out: &mut [f64]) {
        copy_short(out, &self.f[src..src + out.len()]);
    }

    /// Loop trips the last run made, which the second wall counts: never
    /// more than the program's static trip bound, itself at most its
    /// operation bound ([`crate::lang::ir::Program::op_bound`]).
    pub fn operations(&self) -> u64 {
        self.ops
    }

    /// Charge one loop trip; false when the budget is spent (the error is
    /// set and the loop must stop).
    #[inline(always)]
    pub(crate) fn charge(&mut self, span: Span) -> bool {
        self.ops += 1;
        if self.ops > self.budget {
            self.fail(ExecError::OperationBudget {
                bound: self.budget,
                span,
            });
            return false;
        }
        true
    }

    pub(crate) fn fail(&mut self, e: ExecError) {
        // While a jump unwinds, what is still evaluated is never used, and
        // Rhai would not have run it: its errors do not count.
        if self.err.is_none() && self.unwind == Flow::Normal {
            self.err = Some(Box::new(e));
        }
    }
}

/// Copy between equal-length slices, straight-line for robot vector sizes
/// (for the same reason as `Frame::copy`).
#[inline(always)]
fn copy_short(dst: &mut [f64], src: &[f64]) {
    match (dst, src) {
        ([a, b, c], [x, y, z]) => (*a, *b, *c) = (*x, *y, *z),
        ([a, b, c, d], [x, y, z, w]) => (*a, *b, *c, *d) = (*x, *y, *z, *w),
        (dst, src) => dst.copy_from_slice(src),
    }
}

impl fmt::Debug for Frame {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Frame")
            .field("floats", &self.f.len())
            .field("ints", &self.i.len())
            .finish()
    }
}

/// Where a value of some type lives in the frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Slot {
    /// Float slots starting here (1 for a float, n for a vector).
    Float(usize),
    /// One integer slot (ints, bools).
    Int(usize),
    /// No storage (`()`, names).
    None,
}

/// A compiled program: code shared between threads, plus the initial frame.
pub struct Compiled {
    pub(crate) entry: compiler::StmtCode,
    /// Slots of the entry's parameters, in order.
    pub(crate) params: Vec<(Slot, Ty)>,
    /// Slot of the entry's result.
    pub(crate) ret: (Slot, Ty),
    pub(crate) frame: Frame,
}

impl fmt::Debug for Compiled {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Compiled")
            .field("params", &self.params)
            .field("ret", &self.ret)
            .field("frame", &self.frame)
            .finish()
    }
}

impl Compiled {
    /// A fresh frame for one thread of execution.
    pub fn new_frame(&self) -> Frame {
        self.frame.clone()
    }

    /// Run the entry once on `frame`, whose parameter slots the caller has
    /// filled. The result is in the return slot.
    #[inline]
    pub fn run(&self, frame: &mut Frame) -> Result<(), ExecError> {
        frame.err = None;
        frame.ops = 0;
        frame.unwind = Flow::Normal;
        (self.entry)(frame);
        match frame.err.take() {
            None => Ok(()),
            Some(e) => Err(*e),
        }
    }

    /// Entry parameter slots and types.
    pub(crate) fn params(&self) -> &[(Slot, Ty)] {
        &self.params
    }
}

/// Compile a checked program.
pub fn compile(program: &Program, schema: &Schema) -> Result<Compiled, CompileError> {
    compile_with(program, schema, Options::default())
}

/// How to compile. Only for measuring what the run-time wall costs
/// (`cargo bench --bench language`): a program compiled without it still
/// has its static bound, but nothing checks it at run time.
#[doc(hidden)]
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Charge each loop trip against the static bound (the second wall).
    pub charge_loops: bool,
}

impl Default for Options {
    fn default() -> Self {
        Self { charge_loops: true }
    }
}

/// [`compile`] with [`Options`].
#[doc(hidden)]
pub fn compile_with(
    program: &Program,
    schema: &Schema,
    options: Options,
) -> Result<Compiled, CompileError> {
    let mut c = compiler::Compiler::new(program, schema);
    c.charge_loops = options.charge_loops;
    c.layout();
    let entry = c.function_body(program.entry)?;
    let entry_fn = &program.functions[program.entry];
    let params = entry_fn
        .params
        .iter()
        .map(|l| {
            (
                c.local_slot(program.entry, *l),
                entry_fn.locals[l.0 as usize].ty,
            )
        })
        .collect();
    let ret = (c.ret_slot(program.entry), entry_fn.ret);
    let mut frame = c.into_frame();
    frame.budget = super::bound::trip_bound(program);
    Ok(Compiled {
        entry,
        params,
        ret,
        frame,
    })
}

pub(crate) fn unsupported(what: &str, e: &TExpr) -> CompileError {
    CompileError::Unsupported {
        what: what.into(),
        span: e.span,
    }
}

#[cfg(test)]
mod tests {
    use super::scalar::{BoolExpr, FloatExpr};
    use super::*;

    /// Hot types stay small: every closure returns a `Flow`, every node
    /// holds `FloatExpr`s, and the frame's error is cleared on every call.
    #[test]
    fn hot_types_stay_small() {
        assert_eq!(std::mem::size_of::<Flow>(), 1);
        assert!(
            std::mem::size_of::<FloatExpr>() <= 24,
            "FloatExpr is {} bytes",
            std::mem::size_of::<FloatExpr>()
        );
        assert!(
            std::mem::size_of::<BoolExpr>() <= 32,
            "BoolExpr is {} bytes",
            std::mem::size_of::<BoolExpr>()
        );
        assert_eq!(std::mem::size_of::<Option<Box<ExecError>>>(), 8);
    }
}
