//! Status codes: what every entry point returns.

use std::ffi::c_char;

/// What a call did. `LINGO_OK` is 0; every other value is an error whose
/// message went to the caller's buffer (or, for `lingo_act`, to the call
/// state).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum lingo_status {
    /// Success.
    LINGO_OK = 0,
    /// A required pointer was NULL.
    LINGO_ERROR_NULL = 1,
    /// An argument was malformed: text that is not UTF-8, an unknown name,
    /// an index out of range.
    LINGO_ERROR_ARGUMENT = 2,
    /// A schema could not be found or read.
    LINGO_ERROR_SCHEMA = 3,
    /// The checker rejected the program (the message has its diagnostics).
    LINGO_ERROR_CHECK = 4,
    /// A checked program could not be compiled.
    LINGO_ERROR_COMPILE = 5,
    /// A controller was asked of a reward schema, or the other way round.
    LINGO_ERROR_KIND = 6,
    /// An input or output buffer of the wrong length.
    LINGO_ERROR_WIDTH = 7,
    /// The program produced NaN or an infinity.
    LINGO_ERROR_NON_FINITE = 8,
    /// The program ran past its operation bound (a bug in lingo: the
    /// checker proves the bound).
    LINGO_ERROR_BUDGET = 9,
    /// The program failed while running (integer overflow, division by
    /// zero, an index out of range).
    LINGO_ERROR_RUNTIME = 10,
    /// A reward program asked for more plans, time or terms than its schema
    /// allows, or a plan of a bad duration.
    LINGO_ERROR_PLAN = 11,
    /// lingo panicked; the call was abandoned and the handle is still
    /// usable. Please report it.
    LINGO_ERROR_PANIC = 12,
}

/// The name of a status code, e.g. `"LINGO_ERROR_WIDTH"` (static; unknown
/// values give `"LINGO_UNKNOWN_STATUS"`).
#[no_mangle]
pub extern "C" fn lingo_status_name(status: i32) -> *const c_char {
    let name: &'static str = match status {
        0 => "LINGO_OK\0",
        1 => "LINGO_ERROR_NULL\0",
        2 => "LINGO_ERROR_ARGUMENT\0",
        3 => "LINGO_ERROR_SCHEMA\0",
        4 => "LINGO_ERROR_CHECK\0",
        5 => "LINGO_ERROR_COMPILE\0",
        6 => "LINGO_ERROR_KIND\0",
        7 => "LINGO_ERROR_WIDTH\0",
        8 => "LINGO_ERROR_NON_FINITE\0",
        9 => "LINGO_ERROR_BUDGET\0",
        10 => "LINGO_ERROR_RUNTIME\0",
        11 => "LINGO_ERROR_PLAN\0",
        12 => "LINGO_ERROR_PANIC\0",
        _ => "LINGO_UNKNOWN_STATUS\0",
    };
    name.as_ptr().cast()
}

impl lingo_status {
    /// The status of a runtime error.
    pub(crate) fn of(e: &lingo::runtime::RuntimeError) -> Self {
        use lingo::lang::compile::ExecError;
        use lingo::runtime::RuntimeError as E;
        match e {
            E::Extract(_) | E::Check(_) => Self::LINGO_ERROR_CHECK,
            E::Compile(_) => Self::LINGO_ERROR_COMPILE,
            E::Exec(ExecError::OperationBudget { .. }) => Self::LINGO_ERROR_BUDGET,
            E::Exec(_) => Self::LINGO_ERROR_RUNTIME,
            E::WrongKind { .. } => Self::LINGO_ERROR_KIND,
            E::UnknownInput(_) => Self::LINGO_ERROR_ARGUMENT,
            E::WrongWidth { .. } => Self::LINGO_ERROR_WIDTH,
            E::NonFinite { .. } => Self::LINGO_ERROR_NON_FINITE,
            E::BadDuration(_) | E::PlanLimit(_) => Self::LINGO_ERROR_PLAN,
            _ => Self::LINGO_ERROR_RUNTIME,
        }
    }
}
