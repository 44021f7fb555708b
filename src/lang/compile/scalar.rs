//! Scalar code: floats, integers and booleans.
//!
//! A compiled scalar is a constant, a slot or a closure. Operators match
//! on both operands' shapes and build one closure for the pair, so
//! `a - b` over two variables is a single call that reads two slots.

use super::{ExecError, Frame};
use crate::lang::ir::BinOp;
use crate::lang::source::Span;

/// Compiled float-valued code.
pub(crate) type FloatCode = Box<dyn Fn(&mut Frame) -> f64 + Send + Sync>;
/// Compiled int-valued code.
pub(crate) type IntCode = Box<dyn Fn(&mut Frame) -> i64 + Send + Sync>;
/// Compiled bool-valued code.
pub(crate) type BoolCode = Box<dyn Fn(&mut Frame) -> bool + Send + Sync>;

/// A compiled float expression. The leaf forms are evaluated in place
/// by a `match`, which costs far less than a call through a closure.
pub(crate) enum FloatExpr {
    Const(f64),
    Slot(usize),
    /// `norm` of `n` slots starting here.
    Norm(usize, usize),
    Code(FloatCode),
}

/// A compiled int expression.
pub(crate) enum IntExpr {
    Const(i64),
    Slot(usize),
    Code(IntCode),
}

/// A compiled bool expression: comparisons and logic over leaves are
/// evaluated in place, so a condition like `held && norm(d) < 0.01` costs
/// one call at most.
pub(crate) enum BoolExpr {
    Const(bool),
    /// An integer slot holding 0 or 1.
    Slot(usize),
    Cmp(BinOp, Box<FloatExpr>, Box<FloatExpr>),
    /// A slot compared with a constant.
    SlotCmp(BinOp, usize, f64),
    /// `norm` of slots compared with a constant, without the square root.
    NormCmp(usize, usize, NormTest),
    Not(Box<BoolExpr>),
    And(Box<BoolExpr>, Box<BoolExpr>),
    Or(Box<BoolExpr>, Box<BoolExpr>),
    Code(BoolCode),
}

impl FloatExpr {
    pub fn code(self) -> FloatCode {
        match self {
            FloatExpr::Const(c) => Box::new(move |_| c),
            FloatExpr::Slot(s) => Box::new(move |f| f.f[s]),
            FloatExpr::Code(c) => c,
            leaf => Box::new(move |f| leaf.get(f)),
        }
    }

    /// Evaluate in place: a match is cheaper than a call for the leaves.
    #[inline(always)]
    pub fn get(&self, f: &mut Frame) -> f64 {
        match self {
            FloatExpr::Const(c) => *c,
            FloatExpr::Slot(s) => f.f[*s],
            FloatExpr::Norm(b, n) => crate::lang::builtins::norm(&f.f[*b..*b + *n]),
            FloatExpr::Code(c) => c(f),
        }
    }

    pub fn map(self, op: fn(f64) -> f64) -> FloatExpr {
        match self {
            FloatExpr::Const(c) => FloatExpr::Const(op(c)),
            FloatExpr::Slot(s) => FloatExpr::Code(Box::new(move |f| op(f.f[s]))),
            FloatExpr::Code(c) => FloatExpr::Code(Box::new(move |f| op(c(f)))),
            leaf => FloatExpr::Code(Box::new(move |f| op(leaf.get(f)))),
        }
    }
}

impl IntExpr {
    pub fn code(self) -> IntCode {
        match self {
            IntExpr::Const(c) => Box::new(move |_| c),
            IntExpr::Slot(s) => Box::new(move |f| f.i[s]),
            IntExpr::Code(c) => c,
        }
    }

    pub fn into_float(self) -> FloatExpr {
        match self {
            IntExpr::Const(c) => FloatExpr::Const(c as f64),
            IntExpr::Slot(s) => FloatExpr::Code(Box::new(move |f| f.i[s] as f64)),
            IntExpr::Code(c) => FloatExpr::Code(Box::new(move |f| c(f) as f64)),
        }
    }
}

impl BoolExpr {
    /// A closure specialised for this condition: operators and tests are
    /// fixed at compile time, so each comparison is its own branch site.
    pub fn code(self) -> BoolCode {
        macro_rules! by_op {
            ($op:expr, |$x:ident| $lhs:expr, $c:expr) => {
                match $op {
                    BinOp::Lt => Box::new(move |$x: &mut Frame| $lhs < $c),
                    BinOp::Le => Box::new(move |$x: &mut Frame| $lhs <= $c),
                    BinOp::Gt => Box::new(move |$x: &mut Frame| $lhs > $c),
                    BinOp::Ge => Box::new(move |$x: &mut Frame| $lhs >= $c),
                    BinOp::Eq => Box::new(move |$x: &mut Frame| $lhs == $c),
                    _ => Box::new(move |$x: &mut Frame| $lhs != $c),
                }
            };
        }
        match self {
            BoolExpr::Const(c) => Box::new(move |_| c),
            BoolExpr::Slot(s) => Box::new(move |f| f.i[s] != 0),
            BoolExpr::SlotCmp(op, s, c) => by_op!(op, |f| f.f[s], c),
            BoolExpr::NormCmp(b, n, NormTest::Above(t)) => {
                Box::new(move |f| crate::lang::builtins::sum_squares(&f.f[b..b + n]) > t)
            }
            BoolExpr::NormCmp(b, n, NormTest::AtMost(t)) => {
                Box::new(move |f| crate::lang::builtins::sum_squares(&f.f[b..b + n]) <= t)
            }
            BoolExpr::Not(x) => {
                let x = x.code();
                Box::new(move |f| !x(f))
            }
            // A flag read inline saves a call in the common `held && ...`.
            BoolExpr::And(a, b) => match (*a, *b) {
                (BoolExpr::Slot(s), b) => {
                    let b = b.code();
                    Box::new(move |f| f.i[s] != 0 && b(f))
                }
                (a, BoolExpr::Slot(s)) => {
                    let a = a.code();
                    Box::new(move |f| a(f) && f.i[s] != 0)
                }
                (a, b) => {
                    let (a, b) = (a.code(), b.code());
                    Box::new(move |f| a(f) && b(f))
                }
            },
            BoolExpr::Or(a, b) => {
                let (a, b) = (a.code(), b.code());
                Box::new(move |f| a(f) || b(f))
            }
            BoolExpr::Cmp(op, a, b) => by_op!(op, |f| a.get(f), b.get(f)),
            BoolExpr::Code(c) => c,
            tree => Box::new(move |f| tree.get(f)),
        }
    }

    /// Evaluate in place.
    pub fn get(&self, f: &mut Frame) -> bool {
        match self {
            BoolExpr::Const(c) => *c,
            BoolExpr::Slot(s) => f.i[*s] != 0,
            BoolExpr::Cmp(op, a, b) => {
                let (x, y) = (a.get(f), b.get(f));
                compare(*op, x, y)
            }
            BoolExpr::SlotCmp(op, s, c) => compare(*op, f.f[*s], *c),
            BoolExpr::NormCmp(b, n, test) => {
                test.holds(crate::lang::builtins::sum_squares(&f.f[*b..*b + *n]))
            }
            BoolExpr::Not(x) => !x.get(f),
            BoolExpr::And(a, b) => a.get(f) && b.get(f),
            BoolExpr::Or(a, b) => a.get(f) || b.get(f),
            BoolExpr::Code(c) => c(f),
        }
    }
}

/// Build `$out` from two `FloatExpr` operands and a body over `$x`, `$y`:
/// constants fold, two-slot and slot-constant pairs get their own
/// closures, anything else reads its operands in place.
macro_rules! specialise {
    ($out:ident, $a:expr, $b:expr, |$x:ident, $y:ident| $body:expr) => {
        match ($a, $b) {
            (FloatExpr::Const($x), FloatExpr::Const($y)) => $out::Const($body),
            (FloatExpr::Slot(i), FloatExpr::Slot(j)) => $out::Code(Box::new(move |f| {
                let ($x, $y) = (f.f[i], f.f[j]);
                $body
            })),
            (FloatExpr::Slot(i), FloatExpr::Const($y)) => $out::Code(Box::new(move |f| {
                let $x = f.f[i];
                $body
            })),
            (FloatExpr::Const($x), FloatExpr::Slot(j)) => $out::Code(Box::new(move |f| {
                let $y = f.f[j];
                $body
            })),
            (FloatExpr::Code(a), FloatExpr::Const($y)) => $out::Code(Box::new(move |f| {
                let $x = a(f);
                $body
            })),
            (FloatExpr::Const($x), FloatExpr::Code(b)) => $out::Code(Box::new(move |f| {
                let $y = b(f);
                $body
            })),
            (FloatExpr::Code(a), FloatExpr::Slot(j)) => $out::Code(Box::new(move |f| {
                let $x = a(f);
                let $y = f.f[j];
                $body
            })),
            (FloatExpr::Slot(i), FloatExpr::Code(b)) => $out::Code(Box::new(move |f| {
                let $x = f.f[i];
                let $y = b(f);
                $body
            })),
            (FloatExpr::Code(a), FloatExpr::Code(b)) => $out::Code(Box::new(move |f| {
                let $x = a(f);
                let $y = b(f);
                $body
            })),
            (a, b) => $out::Code(Box::new(move |f| {
                let $x = a.get(f);
                let $y = b.get(f);
                $body
            })),
        }
    };
}
pub(crate) use specialise;

/// `a op b` on floats.
pub(crate) fn float_arith(op: BinOp, a: FloatExpr, b: FloatExpr) -> FloatExpr {
    match op {
        BinOp::Add => specialise!(FloatExpr, a, b, |x, y| x + y),
        BinOp::Sub => specialise!(FloatExpr, a, b, |x, y| x - y),
        BinOp::Mul => specialise!(FloatExpr, a, b, |x, y| x * y),
        BinOp::Div => specialise!(FloatExpr, a, b, |x, y| x / y),
        BinOp::Rem => specialise!(FloatExpr, a, b, |x, y| x % y),
        BinOp::Pow => specialise!(FloatExpr, a, b, |x, y| x.powf(y)),
        _ => unreachable!("comparisons go through float_compare"),
    }
}

/// `a op b` comparing floats: an in-place comparison node.
pub(crate) fn float_compare(op: BinOp, a: FloatExpr, b: FloatExpr) -> BoolExpr {
    match (a, b) {
        (FloatExpr::Const(x), FloatExpr::Const(y)) => BoolExpr::Const(compare(op, x, y)),
        (FloatExpr::Slot(s), FloatExpr::Const(c)) => BoolExpr::SlotCmp(op, s, c),
        (FloatExpr::Const(c), FloatExpr::Slot(s)) => BoolExpr::SlotCmp(flip(op), s, c),
        (FloatExpr::Norm(b, n), FloatExpr::Const(c)) => match NormTest::new(op, c) {
            Some(t) => BoolExpr::NormCmp(b, n, t),
            None => BoolExpr::Cmp(
                op,
                Box::new(FloatExpr::Norm(b, n)),
                Box::new(FloatExpr::Const(c)),
            ),
        },
        (FloatExpr::Const(c), FloatExpr::Norm(b, n)) => match NormTest::new(flip(op), c) {
            Some(t) => BoolExpr::NormCmp(b, n, t),
            None => BoolExpr::Cmp(
                op,
                Box::new(FloatExpr::Const(c)),
                Box::new(FloatExpr::Norm(b, n)),
            ),
        },
        (a, b) => BoolExpr::Cmp(op, Box::new(a), Box::new(b)),
    }
}

/// `c op x` as `x op' c`.
fn flip(op: BinOp) -> BinOp {
    match op {
        BinOp::Lt => BinOp::Gt,
        BinOp::Le => BinOp::Ge,
        BinOp::Gt => BinOp::Lt,
        BinOp::Ge => BinOp::Le,
        other => other,
    }
}

/// `sqrt(s) op c` decided on `s` alone, exactly.
///
/// `sqrt` is correctly rounded and monotone, so for a constant `c` the set
/// of `s >= 0` with `sqrt(s) <= c` is an interval `[0, t]`, and `t` can be
/// found once by bisecting over the ordered bit patterns of non-negative
/// doubles. The sum of squares is computed exactly as `norm` computes it,
/// so the outcome is bit-for-bit the one the square root would give.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum NormTest {
    /// `s > t`
    Above(f64),
    /// `s <= t`
    AtMost(f64),
    /// The comparison has this value for every number `s` (false for NaN).
    Always(bool),
}

impl NormTest {
    fn new(op: BinOp, c: f64) -> Option<NormTest> {
        if c.is_nan() {
            return None;
        }
        let largest = |p: &dyn Fn(f64) -> bool| -> Option<f64> {
            // Largest non-negative double `s` with `p(s)`, for `p` true on
            // an initial interval.
            if !p(0.0) {
                return None;
            }
            let (mut lo, mut hi) = (0u64, f64::INFINITY.to_bits());
            if p(f64::INFINITY) {
                return Some(f64::INFINITY);
            }
            while hi - lo > 1 {
                let mid = lo + (hi - lo) / 2;
                if p(f64::from_bits(mid)) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            Some(f64::from_bits(lo))
        };
        Some(match op {
            BinOp::Gt | BinOp::Le => match largest(&|s: f64| s.sqrt() <= c) {
                Some(t) if op == BinOp::Gt => NormTest::Above(t),
                Some(t) => NormTest::AtMost(t),
                None => NormTest::Always(op == BinOp::Gt),
            },
            BinOp::Lt | BinOp::Ge => match largest(&|s: f64| s.sqrt() < c) {
                // `sqrt(s) < c` exactly for `s <= t`.
                Some(t) if op == BinOp::Lt => NormTest::AtMost(t),
                Some(t) => NormTest::Above(t),
                None => NormTest::Always(op == BinOp::Ge),
            },
            _ => return None,
        })
    }

    #[inline(always)]
    fn holds(self, s: f64) -> bool {
        match self {
            NormTest::Above(t) => s > t,
            NormTest::AtMost(t) => s <= t,
            NormTest::Always(b) => b && !s.is_nan(),
        }
    }
}

/// A float comparison.
#[inline(always)]
fn compare(op: BinOp, x: f64, y: f64) -> bool {
    match op {
        BinOp::Lt => x < y,
        BinOp::Le => x <= y,
        BinOp::Gt => x > y,
        BinOp::Ge => x >= y,
        BinOp::Eq => x == y,
        _ => x != y,
    }
}

/// Integer arithmetic, checked as Rhai checks it.
pub(crate) fn int_arith(op: BinOp, a: IntExpr, b: IntExpr, span: Span) -> IntExpr {
    if let (IntExpr::Const(x), IntExpr::Const(y)) = (&a, &b) {
        if let Ok(v) = int_op(op, *x, *y, span) {
            return IntExpr::Const(v);
        }
    }
    let (a, b) = (a.code(), b.code());
    IntExpr::Code(Box::new(move |f| {
        let (x, y) = (a(f), b(f));
        match int_op(op, x, y, span) {
            Ok(v) => v,
            Err(e) => {
                f.fail(e);
                0
            }
        }
    }))
}

/// One checked integer operation.
pub(crate) fn int_op(op: BinOp, x: i64, y: i64, span: Span) -> Result<i64, ExecError> {
    let overflow = |op| ExecError::Overflow { op, span };
    match op {
        BinOp::Add => x.checked_add(y).ok_or(overflow("+")),
        BinOp::Sub => x.checked_sub(y).ok_or(overflow("-")),
        BinOp::Mul => x.checked_mul(y).ok_or(overflow("*")),
        BinOp::Div if y == 0 => Err(ExecError::DivisionByZero { span }),
        BinOp::Div => x.checked_div(y).ok_or(overflow("/")),
        BinOp::Rem if y == 0 => Err(ExecError::DivisionByZero { span }),
        BinOp::Rem => x.checked_rem(y).ok_or(overflow("%")),
        BinOp::Pow if y < 0 => Err(ExecError::NegativePower { span }),
        BinOp::Pow => u32::try_from(y)
            .ok()
            .and_then(|y| x.checked_pow(y))
            .ok_or(overflow("**")),
        _ => unreachable!("comparisons go through int_compare"),
    }
}

/// Integer comparison.
pub(crate) fn int_compare(op: BinOp, a: IntExpr, b: IntExpr) -> BoolExpr {
    let (a, b) = (a.code(), b.code());
    macro_rules! cmp {
        ($o:tt) => {
            BoolExpr::Code(Box::new(move |f| a(f) $o b(f)))
        };
    }
    match op {
        BinOp::Lt => cmp!(<),
        BinOp::Le => cmp!(<=),
        BinOp::Gt => cmp!(>),
        BinOp::Ge => cmp!(>=),
        BinOp::Eq => cmp!(==),
        BinOp::Ne => cmp!(!=),
        _ => unreachable!(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The square-root-free comparison agrees with `sqrt(s) op c` for every
    /// `s`, in particular on both sides of each threshold.
    #[test]
    fn norm_tests_are_exact() {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut constants = vec![
            0.0,
            -0.0,
            -1.0,
            1e-9,
            0.01,
            0.015,
            0.02,
            0.05,
            0.1,
            0.5,
            1.0,
            3.0,
            1e300,
            f64::INFINITY,
            f64::MIN_POSITIVE,
        ];
        for _ in 0..200 {
            constants.push(f64::from_bits(next() >> 2)); // random non-negative doubles
        }
        for &c in &constants {
            for op in [BinOp::Lt, BinOp::Le, BinOp::Gt, BinOp::Ge] {
                let test = NormTest::new(op, c).expect("non-NaN constant");
                let mut samples = vec![0.0, f64::INFINITY, f64::NAN, f64::MIN_POSITIVE, c * c];
                if let NormTest::Above(t) | NormTest::AtMost(t) = test {
                    samples.extend([
                        t,
                        t.next_up(),
                        t.next_down(),
                        (c * c).next_up(),
                        (c * c).next_down(),
                    ]);
                }
                for _ in 0..200 {
                    samples.push(f64::from_bits(next() >> 2));
                }
                for s in samples.into_iter().filter(|s| s.is_nan() || *s >= 0.0) {
                    assert_eq!(
                        test.holds(s),
                        compare(op, s.sqrt(), c),
                        "sqrt({s:e}) {op:?} {c:e} via {test:?}"
                    );
                }
            }
        }
    }
}
