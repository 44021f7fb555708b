//! The types of lingo values.

use std::fmt;

/// Largest vector lingo allows; bigger ones are an allocation bomb, not a
/// robot quantity.
pub const MAX_VECTOR_DIM: u16 = 64;

/// A lingo type. Every expression of an accepted program has exactly one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Ty {
    /// 64-bit float.
    Float,
    /// 64-bit integer (loop counters, indices, literals).
    Int,
    /// Boolean.
    Bool,
    /// A vector of fixed dimension (`vec3`, `vec4`, ...).
    Vec(u16),
    /// A name from the schema's entity set with this index.
    Name(u16),
    /// `()`: no value, or "not set" in an optional argument.
    Unit,
    /// The type of an expression that already has a diagnostic; it unifies
    /// with everything so one mistake gives one error.
    Error,
}

impl Ty {
    /// Whether a value of this type can stand where `want` is expected
    /// (identity, or an integer where a float is expected).
    pub fn coerces_to(self, want: Ty) -> bool {
        self == want
            || self == Ty::Error
            || want == Ty::Error
            || (self == Ty::Int && want == Ty::Float)
    }

    /// Whether the type is a number (int or float).
    pub fn is_scalar_number(self) -> bool {
        matches!(self, Ty::Int | Ty::Float)
    }

    /// The vector dimension, if a vector.
    pub fn vec_dim(self) -> Option<u16> {
        match self {
            Ty::Vec(n) => Some(n),
            _ => None,
        }
    }
}

impl fmt::Display for Ty {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Ty::Float => f.write_str("float"),
            Ty::Int => f.write_str("int"),
            Ty::Bool => f.write_str("bool"),
            Ty::Vec(n) => write!(f, "vec{n}"),
            Ty::Name(_) => f.write_str("name"),
            Ty::Unit => f.write_str("()"),
            Ty::Error => f.write_str("{error}"),
        }
    }
}
