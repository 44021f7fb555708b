//! Vector code. A compiled vector is code that leaves `n` components at
//! `base`; reading a variable or a `.xyz` of it needs no code at all.

use super::scalar::FloatExpr;
use super::{Flow, Frame};
use crate::lang::builtins::{self, UnaryFn};
use crate::lang::ir::BinOp;

/// Code writing a vector into its destination slots.
pub(crate) type VectorCode = Box<dyn Fn(&mut Frame) -> Flow + Send + Sync>;

/// Wrap a closure that writes a value as statement-shaped code. Generic,
/// so `body` is inlined: no extra call.
pub(crate) fn v(body: impl Fn(&mut Frame) + Send + Sync + 'static) -> VectorCode {
    Box::new(move |f| {
        body(f);
        Flow::Normal
    })
}

/// A compiled vector expression: after `code` runs (if any), the value is
/// in `f[base .. base + n]`.
pub(crate) struct VectorExpr {
    pub base: usize,
    pub n: usize,
    pub code: Option<VectorCode>,
}

impl VectorExpr {
    pub fn at(base: usize, n: usize) -> VectorExpr {
        VectorExpr {
            base,
            n,
            code: None,
        }
    }

    /// Run the code (if any) and return the base.
    #[inline(always)]
    pub(super) fn eval(code: &Option<VectorCode>, f: &mut Frame) {
        if let Some(c) = code {
            c(f);
        }
    }

    /// Component `k` as a float.
    pub fn component(self, k: usize) -> FloatExpr {
        let at = self.base + k;
        match self.code {
            None => FloatExpr::Slot(at),
            Some(c) => FloatExpr::Code(Box::new(move |f| {
                c(f);
                f.f[at]
            })),
        }
    }

    /// Components `start .. start + len`, sharing the code.
    pub fn slice(self, start: usize, len: usize) -> VectorExpr {
        VectorExpr {
            base: self.base + start,
            n: len,
            code: self.code,
        }
    }

    /// Code that computes the vector and copies it to `dst`.
    pub fn store(self, dst: usize) -> VectorCode {
        let (src, n) = (self.base, self.n);
        match self.code {
            None if src == dst => v(|_: &mut Frame| {}),
            None => v(move |f: &mut Frame| f.copy(src, dst, n)),
            Some(c) if src == dst => c,
            Some(c) => v(move |f: &mut Frame| {
                c(f);
                f.copy(src, dst, n);
            }),
        }
    }
}

/// `dst[k] = op(a[k], b[k])`. Robot vectors are mostly 3-vectors: that
/// size reads both operands with one bounds check each and unrolls.
/// Every component is read before any is written, so `dst` may alias.
#[inline(always)]
fn zip_into(f: &mut Frame, a: usize, b: usize, dst: usize, n: usize, op: impl Fn(f64, f64) -> f64) {
    if n == 3 {
        let (x, y) = (get3(f, a), get3(f, b));
        put3(f, dst, [op(x[0], y[0]), op(x[1], y[1]), op(x[2], y[2])]);
    } else {
        for k in 0..n {
            let v = op(f.f[a + k], f.f[b + k]);
            f.f[dst + k] = v;
        }
    }
}

/// `dst[k] = op(a[k])`, as `zip_into`.
#[inline(always)]
fn map_into(f: &mut Frame, a: usize, dst: usize, n: usize, op: impl Fn(f64) -> f64) {
    if n == 3 {
        let x = get3(f, a);
        put3(f, dst, [op(x[0]), op(x[1]), op(x[2])]);
    } else {
        for k in 0..n {
            let v = op(f.f[a + k]);
            f.f[dst + k] = v;
        }
    }
}

#[inline(always)]
fn get3(f: &Frame, at: usize) -> [f64; 3] {
    let s = &f.f[at..at + 3];
    [s[0], s[1], s[2]]
}

#[inline(always)]
fn put3(f: &mut Frame, at: usize, v: [f64; 3]) {
    f.f[at..at + 3].copy_from_slice(&v);
}

macro_rules! elementwise {
    ($a:ident, $b:ident, $dst:ident, $n:ident, |$x:ident, $y:ident| $body:expr) => {{
        let (ab, bb) = ($a.base, $b.base);
        let (ac, bc) = ($a.code, $b.code);
        v(move |f: &mut Frame| {
            VectorExpr::eval(&ac, f);
            VectorExpr::eval(&bc, f);
            zip_into(f, ab, bb, $dst, $n, |$x, $y| $body);
        })
    }};
}

macro_rules! with_scalar {
    ($a:ident, $s:ident, $dst:ident, $n:ident, |$x:ident, $y:ident| $body:expr) => {{
        let (ab, ac) = ($a.base, $a.code);
        match $s {
            FloatExpr::Const($y) => v(move |f: &mut Frame| {
                VectorExpr::eval(&ac, f);
                map_into(f, ab, $dst, $n, |$x| $body);
            }),
            other => v(move |f: &mut Frame| {
                VectorExpr::eval(&ac, f);
                let $y = other.get(f);
                map_into(f, ab, $dst, $n, |$x| $body);
            }),
        }
    }};
}

/// `a op b` on two vectors, into `dst`.
pub(crate) fn vec_vec(op: BinOp, a: VectorExpr, b: VectorExpr, dst: usize) -> VectorExpr {
    let n = a.n;
    let code = match op {
        BinOp::Add => elementwise!(a, b, dst, n, |x, y| x + y),
        BinOp::Sub => elementwise!(a, b, dst, n, |x, y| x - y),
        BinOp::Mul => elementwise!(a, b, dst, n, |x, y| x * y),
        BinOp::Div => elementwise!(a, b, dst, n, |x, y| x / y),
        _ => unreachable!("the checker admits + - * / on vectors"),
    };
    VectorExpr {
        base: dst,
        n,
        code: Some(code),
    }
}

/// `a op s` (or `s op a` when `scalar_first`), into `dst`.
pub(crate) fn vec_scalar(
    op: BinOp,
    a: VectorExpr,
    s: FloatExpr,
    scalar_first: bool,
    dst: usize,
) -> VectorExpr {
    let n = a.n;
    let code = match (op, scalar_first) {
        (BinOp::Add, _) => with_scalar!(a, s, dst, n, |x, y| x + y),
        (BinOp::Mul, _) => with_scalar!(a, s, dst, n, |x, y| x * y),
        (BinOp::Sub, false) => with_scalar!(a, s, dst, n, |x, y| x - y),
        (BinOp::Sub, true) => with_scalar!(a, s, dst, n, |x, y| y - x),
        (BinOp::Div, false) => with_scalar!(a, s, dst, n, |x, y| x / y),
        (BinOp::Div, true) => with_scalar!(a, s, dst, n, |x, y| y / x),
        _ => unreachable!("the checker admits + - * / on vectors"),
    };
    VectorExpr {
        base: dst,
        n,
        code: Some(code),
    }
}

/// An element-wise map, into `dst`.
pub(crate) fn map(
    a: VectorExpr,
    dst: usize,
    op: impl Fn(f64) -> f64 + Send + Sync + 'static,
) -> VectorExpr {
    let (n, ab, ac) = (a.n, a.base, a.code);
    VectorExpr {
        base: dst,
        n,
        code: Some(v(move |f: &mut Frame| {
            VectorExpr::eval(&ac, f);
            map_into(f, ab, dst, n, &op);
        })),
    }
}

/// A unary builtin on each component.
pub(crate) fn unary(u: UnaryFn, a: VectorExpr, dst: usize) -> VectorExpr {
    map(a, dst, move |x| u.apply(x))
}

/// A bound for clip/min/max: a scalar or a vector.
pub(crate) enum Operand {
    Scalar(FloatExpr),
    Vector(VectorExpr),
}

impl Operand {
    /// Code that makes the operand readable, and how to read component k.
    fn split(self) -> (Option<VectorCode>, Reader) {
        match self {
            Operand::Scalar(s) => (None, Reader::Scalar(s)),
            Operand::Vector(v) => (v.code, Reader::Vec(v.base)),
        }
    }
}

enum Reader {
    Scalar(FloatExpr),
    Vec(usize),
}

impl Reader {
    /// A scalar reader evaluates its code once per call, into `cache`.
    #[inline(always)]
    fn prepare(&self, f: &mut Frame) -> f64 {
        match self {
            Reader::Scalar(s) => s.get(f),
            Reader::Vec(_) => 0.0,
        }
    }

    #[inline(always)]
    fn get(&self, f: &Frame, cached: f64, k: usize) -> f64 {
        match self {
            Reader::Vec(b) => f.f[b + k],
            _ => cached,
        }
    }
}

/// `clip(a, lo, hi)` per component.
pub(crate) fn clip(a: VectorExpr, lo: Operand, hi: Operand, dst: usize) -> VectorExpr {
    let (n, ab, ac) = (a.n, a.base, a.code);
    let (lc, lo) = lo.split();
    let (hc, hi) = hi.split();
    if let (Reader::Scalar(lo), Reader::Scalar(hi)) = (&lo, &hi) {
        if let (FloatExpr::Const(l), FloatExpr::Const(h)) = (lo, hi) {
            let (l, h) = (*l, *h);
            return VectorExpr {
                base: dst,
                n,
                code: Some(v(move |f: &mut Frame| {
                    VectorExpr::eval(&ac, f);
                    map_into(f, ab, dst, n, |x| builtins::clip(x, l, h));
                })),
            };
        }
    }
    VectorExpr {
        base: dst,
        n,
        code: Some(v(move |f: &mut Frame| {
            VectorExpr::eval(&ac, f);
            VectorExpr::eval(&lc, f);
            VectorExpr::eval(&hc, f);
            let (l, h) = (lo.prepare(f), hi.prepare(f));
            for k in 0..n {
                f.f[dst + k] = builtins::clip(f.f[ab + k], lo.get(f, l, k), hi.get(f, h, k));
            }
        })),
    }
}

/// `min`/`max` with at least one vector operand.
pub(crate) fn min_max(a: Operand, b: Operand, n: usize, is_min: bool, dst: usize) -> VectorExpr {
    let (ac, a) = a.split();
    let (bc, b) = b.split();
    let op = if is_min {
        builtins::fmin
    } else {
        builtins::fmax
    };
    VectorExpr {
        base: dst,
        n,
        code: Some(v(move |f: &mut Frame| {
            VectorExpr::eval(&ac, f);
            VectorExpr::eval(&bc, f);
            let (x, y) = (a.prepare(f), b.prepare(f));
            for k in 0..n {
                f.f[dst + k] = op(a.get(f, x, k), b.get(f, y, k));
            }
        })),
    }
}

/// `norm(a)`.
pub(crate) fn norm(a: VectorExpr) -> FloatExpr {
    let (n, ab) = (a.n, a.base);
    match a.code {
        None => FloatExpr::Norm(ab, n),
        Some(c) => FloatExpr::Code(Box::new(move |f| {
            c(f);
            builtins::norm(&f.f[ab..ab + n])
        })),
    }
}

/// `dot(a, b)`, summed left to right.
pub(crate) fn dot(a: VectorExpr, b: VectorExpr) -> FloatExpr {
    let (n, ab, bb, ac, bc) = (a.n, a.base, b.base, a.code, b.code);
    FloatExpr::Code(Box::new(move |f| {
        VectorExpr::eval(&ac, f);
        VectorExpr::eval(&bc, f);
        let mut s = 0.0;
        for k in 0..n {
            s += f.f[ab + k] * f.f[bb + k];
        }
        s
    }))
}

/// `normalize(a)`: `a` itself when its norm is 0.
pub(crate) fn normalize(a: VectorExpr, dst: usize) -> VectorExpr {
    let (n, ab, ac) = (a.n, a.base, a.code);
    VectorExpr {
        base: dst,
        n,
        code: Some(v(move |f: &mut Frame| {
            VectorExpr::eval(&ac, f);
            let len = builtins::norm(&f.f[ab..ab + n]);
            for k in 0..n {
                let x = f.f[ab + k];
                f.f[dst + k] = if len == 0.0 { x } else { x / len };
            }
        })),
    }
}

/// `cross(a, b)`.
pub(crate) fn cross(a: VectorExpr, b: VectorExpr, dst: usize) -> VectorExpr {
    let (ab, bb, ac, bc) = (a.base, b.base, a.code, b.code);
    VectorExpr {
        base: dst,
        n: 3,
        code: Some(v(move |f: &mut Frame| {
            VectorExpr::eval(&ac, f);
            VectorExpr::eval(&bc, f);
            let (a0, a1, a2) = (f.f[ab], f.f[ab + 1], f.f[ab + 2]);
            let (b0, b1, b2) = (f.f[bb], f.f[bb + 1], f.f[bb + 2]);
            f.f[dst] = a1 * b2 - a2 * b1;
            f.f[dst + 1] = a2 * b0 - a0 * b2;
            f.f[dst + 2] = a0 * b1 - a1 * b0;
        })),
    }
}

/// A vector from scalar components, into `dst`. Components are all
/// evaluated before any is written, so `v = [v.y, v.x, 0.0]` is safe.
pub(crate) fn from_components(items: Vec<FloatExpr>, dst: usize) -> VectorExpr {
    let n = items.len();
    let code: VectorCode = match <[FloatExpr; 3]>::try_from(items) {
        Ok([a, b, c]) => v(move |f: &mut Frame| {
            let (x, y, z) = (a.get(f), b.get(f), c.get(f));
            f.f[dst] = x;
            f.f[dst + 1] = y;
            f.f[dst + 2] = z;
        }),
        Err(items) => v(move |f: &mut Frame| {
            let mut values = [0.0f64; crate::lang::types::MAX_VECTOR_DIM as usize];
            for (v, c) in values.iter_mut().zip(&items) {
                *v = c.get(f);
            }
            f.f[dst..dst + n].copy_from_slice(&values[..n]);
        }),
    };
    VectorExpr {
        base: dst,
        n,
        code: Some(code),
    }
}
