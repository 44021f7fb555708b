//! lingo's builtin functions: names, signatures as documented, and the
//! scalar kernels that both the closure compiler and the reference
//! evaluator call, so the two differ only where they should — in how a
//! program is executed, not in what `sin` means.

/// A builtin function.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Builtin {
    /// `zeros(n)`: a `vecN` of zeros; `n` a constant.
    Zeros,
    /// `vec3(x, y, z)`.
    Vec3,
    /// `norm(v)`: Euclidean length.
    Norm,
    /// `normalize(v)`: `v / norm(v)`, or `v` itself when its norm is 0.
    Normalize,
    /// `dot(a, b)`.
    Dot,
    /// `cross(a, b)` of two `vec3`s.
    Cross,
    /// `clip(x, lo, hi)`: scalars or vectors (bounds scalar or per component).
    Clip,
    /// `min(a, b)`.
    Min,
    /// `max(a, b)`.
    Max,
    /// `atan2(y, x)`.
    Atan2,
    /// An element-wise one-argument math function.
    Unary(UnaryFn),
}

/// The element-wise one-argument builtins.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum UnaryFn {
    /// `abs`
    Abs,
    /// `sqrt`
    Sqrt,
    /// `sin`
    Sin,
    /// `cos`
    Cos,
    /// `tan`
    Tan,
    /// `asin`
    Asin,
    /// `acos`
    Acos,
    /// `atan`
    Atan,
    /// `exp`
    Exp,
    /// `deg2rad`
    Deg2Rad,
    /// `rad2deg`
    Rad2Deg,
}

impl UnaryFn {
    /// The kernel.
    #[inline]
    pub fn apply(self, x: f64) -> f64 {
        match self {
            UnaryFn::Abs => x.abs(),
            UnaryFn::Sqrt => x.sqrt(),
            UnaryFn::Sin => x.sin(),
            UnaryFn::Cos => x.cos(),
            UnaryFn::Tan => x.tan(),
            UnaryFn::Asin => x.asin(),
            UnaryFn::Acos => x.acos(),
            UnaryFn::Atan => x.atan(),
            UnaryFn::Exp => x.exp(),
            UnaryFn::Deg2Rad => x.to_radians(),
            UnaryFn::Rad2Deg => x.to_degrees(),
        }
    }
}

/// One row of the builtin table.
pub struct BuiltinInfo {
    /// Name as programs call it.
    pub name: &'static str,
    /// The builtin.
    pub builtin: Builtin,
    /// Signature as the API listing shows it.
    pub signature: &'static str,
    /// One line on what it does.
    pub doc: &'static str,
}

macro_rules! table {
    ($($name:literal => $b:expr, $sig:literal, $doc:literal;)*) => {
        /// Every builtin, in the order the API listing shows them.
        pub const BUILTINS: &[BuiltinInfo] = &[
            $(BuiltinInfo { name: $name, builtin: $b, signature: $sig, doc: $doc },)*
        ];
    };
}

table! {
    "zeros" => Builtin::Zeros, "zeros(n: int) -> vecN", "a vector of n zeros; n must be a constant";
    "vec3" => Builtin::Vec3, "vec3(x: float, y: float, z: float) -> vec3", "a 3-vector";
    "norm" => Builtin::Norm, "norm(v: vecN) -> float", "Euclidean length";
    "normalize" => Builtin::Normalize, "normalize(v: vecN) -> vecN", "v / norm(v); v itself when norm(v) is 0";
    "dot" => Builtin::Dot, "dot(a: vecN, b: vecN) -> float", "dot product";
    "cross" => Builtin::Cross, "cross(a: vec3, b: vec3) -> vec3", "cross product";
    "clip" => Builtin::Clip, "clip(x: float|vecN, lo: float|vecN, hi: float|vecN) -> float|vecN", "x limited to [lo, hi], per component for vectors";
    "min" => Builtin::Min, "min(a: num|vecN, b: num|vecN) -> num|vecN", "smaller of two (per component)";
    "max" => Builtin::Max, "max(a: num|vecN, b: num|vecN) -> num|vecN", "larger of two (per component)";
    "atan2" => Builtin::Atan2, "atan2(y: float, x: float) -> float", "angle of (x, y) in radians";
    "abs" => Builtin::Unary(UnaryFn::Abs), "abs(x: num|vecN) -> num|vecN", "absolute value";
    "sqrt" => Builtin::Unary(UnaryFn::Sqrt), "sqrt(x: float|vecN) -> float|vecN", "square root";
    "sin" => Builtin::Unary(UnaryFn::Sin), "sin(x: float|vecN) -> float|vecN", "sine (radians)";
    "cos" => Builtin::Unary(UnaryFn::Cos), "cos(x: float|vecN) -> float|vecN", "cosine (radians)";
    "tan" => Builtin::Unary(UnaryFn::Tan), "tan(x: float|vecN) -> float|vecN", "tangent (radians)";
    "asin" => Builtin::Unary(UnaryFn::Asin), "asin(x: float|vecN) -> float|vecN", "arc sine";
    "acos" => Builtin::Unary(UnaryFn::Acos), "acos(x: float|vecN) -> float|vecN", "arc cosine";
    "atan" => Builtin::Unary(UnaryFn::Atan), "atan(x: float|vecN) -> float|vecN", "arc tangent";
    "exp" => Builtin::Unary(UnaryFn::Exp), "exp(x: float|vecN) -> float|vecN", "e to the x";
    "deg2rad" => Builtin::Unary(UnaryFn::Deg2Rad), "deg2rad(x: float|vecN) -> float|vecN", "degrees to radians";
    "rad2deg" => Builtin::Unary(UnaryFn::Rad2Deg), "rad2deg(x: float|vecN) -> float|vecN", "radians to degrees";
}

/// Constants every program can read.
pub const CONSTANTS: &[(&str, f64, &str)] = &[("PI", std::f64::consts::PI, "π")];

/// Look a builtin up by name.
pub fn lookup(name: &str) -> Option<Builtin> {
    BUILTINS.iter().find(|b| b.name == name).map(|b| b.builtin)
}

/// The name of a builtin.
pub fn name(builtin: Builtin) -> &'static str {
    BUILTINS
        .iter()
        .find(|b| b.builtin == builtin)
        .map_or("?", |b| b.name)
}

/// Names lingo reserves: builtins, constants and Rhai keywords a program
/// may not define as functions.
pub fn is_reserved(name: &str) -> bool {
    lookup(name).is_some() || CONSTANTS.iter().any(|c| c.0 == name)
}

/// `clip` on scalars, as both execution paths compute it. NaN bounds
/// propagate: `clip` must not hide a NaN from the output check.
#[inline]
pub fn clip(x: f64, lo: f64, hi: f64) -> f64 {
    if x.is_nan() || lo.is_nan() || hi.is_nan() {
        return f64::NAN;
    }
    x.max(lo).min(hi)
}

/// `min` on floats; NaN propagates.
#[inline]
pub fn fmin(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.min(b)
    }
}

/// `max` on floats; NaN propagates.
#[inline]
pub fn fmax(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// Euclidean norm: the square root of [`sum_squares`].
#[inline]
pub fn norm(v: &[f64]) -> f64 {
    sum_squares(v).sqrt()
}

/// Sum of squares, left to right (both execution paths sum in this order).
#[inline]
pub fn sum_squares(v: &[f64]) -> f64 {
    // Fixed-size arms let the compiler unroll the common robot vectors;
    // `0.0 + a == a` for the non-negative squares, so every arm sums
    // exactly as the general one does.
    match *v {
        [x, y] => x * x + y * y,
        [x, y, z] => x * x + y * y + z * z,
        [x, y, z, w] => x * x + y * y + z * z + w * w,
        _ => v.iter().map(|x| x * x).sum::<f64>(),
    }
}

/// Names that LLMs reach for, mapped to the lingo builtin they mean.
pub const ALIASES: &[(&str, &str)] = &[
    ("clamp", "clip"),
    ("length", "norm"),
    ("magnitude", "norm"),
    ("linalg_norm", "norm"),
    ("minimum", "min"),
    ("maximum", "max"),
    ("fabs", "abs"),
    ("arctan2", "atan2"),
    ("arctan", "atan"),
    ("arcsin", "asin"),
    ("arccos", "acos"),
    ("radians", "deg2rad"),
    ("degrees", "rad2deg"),
    ("zeros_like", "zeros"),
];
