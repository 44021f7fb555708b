//! lingo's C ABI: check lingo programs, compile controllers into immutable
//! handles, run them from any number of threads, and walk the plans of
//! reward programs — from C, C++ or anything that calls C.
//!
//! The shape follows MuJoCo's C API and wasmtime's: opaque handles, one
//! immutable compiled object shared across threads with per-thread call
//! state (as `mjModel`/`mjData`), errors as values with the message in a
//! caller's buffer, and a `_free` for every handle. Every entry point
//! catches panics (`guard.rs`) and checks its pointers, so a bug or a misuse
//! comes back as a [`lingo_status`], never as a crash in the host.
//!
//! The header is `bindings/c/include/lingo.h`, generated from this crate by
//! cbindgen; `tests/header.rs` fails when it is stale.
#![allow(non_camel_case_types)]
// Every `extern "C"` function checks its pointers before using them; the
// safety contract (valid, live handles from this library) is the header's.
#![allow(clippy::missing_safety_doc)]

mod check;
mod controller;
mod guard;
mod reward;
mod schema;
mod status;

pub use check::*;
pub use controller::*;
pub use reward::*;
pub use schema::*;
pub use status::*;

use std::ffi::c_char;

/// The version this header describes, as `major * 10000 + minor * 100 +
/// patch`; compare it with [`lingo_version`] to catch a header and a
/// library that do not match (MuJoCo's `mjVERSION_HEADER` habit).
pub const LINGO_VERSION_HEADER: u32 = 100;

/// The library's version, in [`LINGO_VERSION_HEADER`]'s form.
#[no_mangle]
pub extern "C" fn lingo_version() -> u32 {
    version_number(env!("CARGO_PKG_VERSION"))
}

/// The library's version as text, e.g. `"0.1.0"` (static; do not free).
#[no_mangle]
pub extern "C" fn lingo_version_string() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

fn version_number(version: &str) -> u32 {
    let mut parts = version
        .split(['.', '-'])
        .map(|p| p.parse::<u32>().unwrap_or(0));
    let (major, minor, patch) = (
        parts.next().unwrap_or(0),
        parts.next().unwrap_or(0),
        parts.next().unwrap_or(0),
    );
    major * 10000 + minor * 100 + patch
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_header_version_is_the_crate_version() {
        assert_eq!(super::lingo_version(), super::LINGO_VERSION_HEADER);
    }
}
