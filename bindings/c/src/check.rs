//! Checking a program, with the diagnostics as JSON and as text.

use std::ffi::{c_char, CString};

use lingo::lang::diagnostic;
use lingo::runtime::AnswerCheck;

use crate::guard::{self, guard, handle, out_ptr, put, text, Failure};
use crate::lingo_schema;
use crate::lingo_status;

/// The result of checking one program: whether it is valid, and its
/// diagnostics (errors and warnings) as JSON and as rendered text.
pub struct lingo_check {
    ok: bool,
    errors: usize,
    warnings: usize,
    op_bound: u64,
    json: CString,
    rendered: CString,
}

/// What a check of `answer` reports, in the two forms a host wants: the
/// JSON `lingo check --format json` prints and the text it renders.
pub(crate) struct Report {
    pub check: AnswerCheck,
    pub json: String,
    pub rendered: String,
}

pub(crate) fn report(answer: &str, schema: &lingo::lang::schema::Schema) -> Report {
    let check = lingo::runtime::check_answer(answer, schema);
    let d = &check.result.diagnostics;
    let value = serde_json::json!({
        "schema": schema.name,
        "ok": check.result.is_ok(),
        "extracted": { "offset": check.offset, "note": check.note },
        "op_bound": check.result.program.as_ref().map(|p| p.op_bound),
        "diagnostics": diagnostic::to_json(answer, d),
    });
    let mut rendered = Vec::new();
    // Writing into a Vec cannot fail.
    let _ = diagnostic::render_human(&mut rendered, "program", answer, d, false);
    Report {
        json: value.to_string(),
        rendered: String::from_utf8_lossy(&rendered).into_owned(),
        check,
    }
}

/// The checked program of `source` (a program or a raw answer) for a
/// schema of the kind wanted: what both compile entry points start from.
/// A rejected program is `LINGO_ERROR_CHECK` with the rendered
/// diagnostics as its message.
pub(crate) unsafe fn checked_program<'a>(
    schema: *const lingo_schema,
    source: *const c_char,
    source_len: usize,
    controller: bool,
) -> Result<(&'a lingo::lang::schema::Schema, lingo::lang::ir::Program), Failure> {
    let schema = &handle(schema, "schema")?.schema;
    let source = text(source, source_len, "source")?;
    if schema.is_controller() != controller {
        let kind = |c: bool| if c { "controller" } else { "reward" };
        return Err(lingo::runtime::RuntimeError::WrongKind {
            schema: schema.name.clone(),
            actual: kind(!controller),
            wanted: kind(controller),
        }
        .into());
    }
    let r = report(source, schema);
    match r.check.result.program {
        Some(program) => Ok((schema, program)),
        None => Err(Failure::new(lingo_status::LINGO_ERROR_CHECK, r.rendered)),
    }
}

fn c_string(s: String) -> CString {
    CString::new(s.replace('\0', "\\0")).unwrap_or_default()
}

/// Check a program (or a raw LLM answer with the program in a fenced
/// block, as `lingo check` takes) against a schema. `source` is UTF-8 of
/// `source_len` bytes and need not be NUL-terminated. A rejected program
/// is still `LINGO_OK`: the result says it is not valid.
#[no_mangle]
pub unsafe extern "C" fn lingo_check_program(
    schema: *const lingo_schema,
    source: *const c_char,
    source_len: usize,
    out: *mut *mut lingo_check,
    error: *mut c_char,
    error_size: usize,
) -> lingo_status {
    guard(error, error_size, || {
        out_ptr(out, "out")?;
        let schema = &handle(schema, "schema")?.schema;
        let source = text(source, source_len, "source")?;
        let r = report(source, schema);
        let errors = r
            .check
            .result
            .diagnostics
            .iter()
            .filter(|d| d.is_error())
            .count();
        put(
            out,
            lingo_check {
                ok: r.check.result.is_ok(),
                errors,
                warnings: r.check.result.diagnostics.len() - errors,
                op_bound: r.check.result.program.as_ref().map_or(0, |p| p.op_bound),
                json: c_string(r.json),
                rendered: c_string(r.rendered),
            },
        );
        Ok::<(), Failure>(())
    })
}

/// Whether the program is valid (it may still have warnings).
#[no_mangle]
pub unsafe extern "C" fn lingo_check_ok(check: *const lingo_check) -> bool {
    guard::value(false, || handle(check, "check").is_ok_and(|c| c.ok))
}

/// How many errors the check found.
#[no_mangle]
pub unsafe extern "C" fn lingo_check_error_count(check: *const lingo_check) -> usize {
    guard::value(0, || handle(check, "check").map_or(0, |c| c.errors))
}

/// How many warnings the check found.
#[no_mangle]
pub unsafe extern "C" fn lingo_check_warning_count(check: *const lingo_check) -> usize {
    guard::value(0, || handle(check, "check").map_or(0, |c| c.warnings))
}

/// The static bound on operations per call of a valid program (0 when
/// invalid).
#[no_mangle]
pub unsafe extern "C" fn lingo_check_op_bound(check: *const lingo_check) -> u64 {
    guard::value(0, || handle(check, "check").map_or(0, |c| c.op_bound))
}

/// The result as JSON, as `lingo check --format json` prints it: `ok`,
/// `op_bound` and `diagnostics`, each with `code`, `severity`, `message`,
/// 1-based `line`/`column`, `help` and machine-applicable `fixes`. Owned by
/// the check; NULL for a NULL check.
#[no_mangle]
pub unsafe extern "C" fn lingo_check_json(check: *const lingo_check) -> *const c_char {
    check.as_ref().map_or(std::ptr::null(), |c| c.json.as_ptr())
}

/// The diagnostics rendered as `lingo check` prints them (rustc-like, no
/// colour; empty for a clean program). Owned by the check.
#[no_mangle]
pub unsafe extern "C" fn lingo_check_rendered(check: *const lingo_check) -> *const c_char {
    check
        .as_ref()
        .map_or(std::ptr::null(), |c| c.rendered.as_ptr())
}

/// Free a check (NULL is a no-op).
#[no_mangle]
pub unsafe extern "C" fn lingo_check_free(check: *mut lingo_check) {
    guard::free(check);
}
