//! What every entry point does before and after its work: check pointers,
//! catch panics, and put the message where the caller asked for it.

use std::ffi::{c_char, CStr};
use std::fmt::{self, Write as _};
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::lingo_status;

/// An error on its way back to C.
pub(crate) struct Failure {
    pub status: lingo_status,
    pub message: String,
}

impl Failure {
    pub fn new(status: lingo_status, message: impl Into<String>) -> Self {
        Failure {
            status,
            message: message.into(),
        }
    }

    pub fn null(what: &str) -> Self {
        Failure::new(lingo_status::LINGO_ERROR_NULL, format!("`{what}` is NULL"))
    }

    pub fn argument(message: impl Into<String>) -> Self {
        Failure::new(lingo_status::LINGO_ERROR_ARGUMENT, message)
    }
}

impl From<lingo::runtime::RuntimeError> for Failure {
    fn from(e: lingo::runtime::RuntimeError) -> Self {
        Failure::new(lingo_status::of(&e), e.to_string())
    }
}

/// Run `f`, turning its error or its panic into a status and writing the
/// message into `error` (at most `error_size` bytes with the NUL).
pub(crate) fn guard(
    error: *mut c_char,
    error_size: usize,
    f: impl FnOnce() -> Result<(), Failure>,
) -> lingo_status {
    let failure = match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => {
            write_message(error, error_size, "");
            return lingo_status::LINGO_OK;
        }
        Ok(Err(failure)) => failure,
        Err(panic) => Failure::new(
            lingo_status::LINGO_ERROR_PANIC,
            format!("lingo panicked: {}", panic_message(&*panic)),
        ),
    };
    write_message(error, error_size, &failure.message);
    failure.status
}

/// Run `f` for a value that cannot fail (a getter); a panic gives `default`.
pub(crate) fn value<T>(default: T, f: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(default)
}

/// Drop a boxed handle; NULL is a no-op, as `free(NULL)` is.
pub(crate) unsafe fn free<T>(handle: *mut T) {
    if !handle.is_null() {
        // A destructor that panics leaks the handle rather than unwinding
        // into C.
        let _ = catch_unwind(AssertUnwindSafe(|| drop(Box::from_raw(handle))));
    }
}

pub(crate) fn panic_message(panic: &(dyn std::any::Any + Send)) -> &str {
    panic
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| panic.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("(no message)")
}

/// Copy `message` into a caller's buffer, truncated on a character
/// boundary and NUL-terminated; a NULL buffer or size 0 takes nothing.
pub(crate) fn write_message(buf: *mut c_char, size: usize, message: &str) {
    if buf.is_null() || size == 0 {
        return;
    }
    let mut n = message.len().min(size - 1);
    while !message.is_char_boundary(n) {
        n -= 1;
    }
    // SAFETY: the caller promises `buf` holds `size` bytes.
    unsafe {
        std::ptr::copy_nonoverlapping(message.as_ptr(), buf.cast::<u8>(), n);
        *buf.add(n) = 0;
    }
}

/// A reference to a live handle, or a NULL error naming the argument.
pub(crate) unsafe fn handle<'a, T>(ptr: *const T, what: &str) -> Result<&'a T, Failure> {
    ptr.as_ref().ok_or_else(|| Failure::null(what))
}

/// A mutable reference to a live handle, or a NULL error.
pub(crate) unsafe fn handle_mut<'a, T>(ptr: *mut T, what: &str) -> Result<&'a mut T, Failure> {
    ptr.as_mut().ok_or_else(|| Failure::null(what))
}

/// Store a new handle through an out-pointer (which must not be NULL; it
/// is set to NULL first, so a failed call leaves no stale handle).
pub(crate) unsafe fn put<T>(out: *mut *mut T, value: T) {
    *out = Box::into_raw(Box::new(value));
}

/// Check an out-pointer and clear what it points to.
pub(crate) unsafe fn out_ptr<T>(out: *mut *mut T, what: &str) -> Result<(), Failure> {
    if out.is_null() {
        return Err(Failure::null(what));
    }
    *out = std::ptr::null_mut();
    Ok(())
}

/// A NUL-terminated UTF-8 argument.
pub(crate) unsafe fn c_str<'a>(ptr: *const c_char, what: &str) -> Result<&'a str, Failure> {
    if ptr.is_null() {
        return Err(Failure::null(what));
    }
    CStr::from_ptr(ptr)
        .to_str()
        .map_err(|e| Failure::argument(format!("`{what}` is not UTF-8: {e}")))
}

/// A UTF-8 argument given as pointer and length (program text need not
/// be NUL-terminated).
pub(crate) unsafe fn text<'a>(
    ptr: *const c_char,
    len: usize,
    what: &str,
) -> Result<&'a str, Failure> {
    if ptr.is_null() {
        return Err(Failure::null(what));
    }
    std::str::from_utf8(std::slice::from_raw_parts(ptr.cast::<u8>(), len))
        .map_err(|e| Failure::argument(format!("`{what}` is not UTF-8: {e}")))
}

/// A message held in place: `lingo_act` must not allocate, so its errors
/// are formatted into this fixed buffer (truncated when longer).
pub(crate) struct MessageBuf {
    bytes: [u8; 512],
    len: usize,
}

impl MessageBuf {
    pub fn new() -> Self {
        MessageBuf {
            bytes: [0; 512],
            len: 0,
        }
    }

    pub fn set(&mut self, args: fmt::Arguments) {
        self.len = 0;
        let _ = self.write_fmt(args);
        self.bytes[self.len] = 0;
    }

    pub fn as_ptr(&self) -> *const c_char {
        self.bytes.as_ptr().cast()
    }
}

impl fmt::Write for MessageBuf {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let room = self.bytes.len() - 1 - self.len;
        let mut n = s.len().min(room);
        while !s.is_char_boundary(n) {
            n -= 1;
        }
        self.bytes[self.len..self.len + n].copy_from_slice(&s.as_bytes()[..n]);
        self.len += n;
        Ok(())
    }
}
