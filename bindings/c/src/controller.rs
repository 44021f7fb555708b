//! Controllers: compiled once into an immutable handle, run from any
//! thread through a per-thread call state.

use std::ffi::{c_char, CString};

use lingo::runtime::{Controller, RuntimeError};

use crate::check::checked_program;
use crate::guard::{self, c_str, guard, handle, handle_mut, out_ptr, put, Failure, MessageBuf};
use crate::lingo_schema;
use crate::lingo_status;

/// A compiled controller. Immutable: share one across threads and give
/// each thread its own [`lingo_call_state`].
pub struct lingo_controller {
    template: Controller,
    names: Vec<CString>,
    offsets: Vec<usize>,
    widths: Vec<usize>,
}

/// One thread's state for calling a controller: the program's frame and
/// the last error message. Not to be used by two threads at once.
pub struct lingo_call_state {
    controller: Controller,
    inputs: usize,
    outputs: usize,
    message: MessageBuf,
}

/// Check and compile a controller (program text or a raw LLM answer)
/// against a controller schema. On `LINGO_ERROR_CHECK` the message holds
/// the rendered diagnostics; `lingo_check_program` gives them as JSON.
#[no_mangle]
pub unsafe extern "C" fn lingo_controller_compile(
    schema: *const lingo_schema,
    source: *const c_char,
    source_len: usize,
    out: *mut *mut lingo_controller,
    error: *mut c_char,
    error_size: usize,
) -> lingo_status {
    guard(error, error_size, || {
        out_ptr(out, "out")?;
        let (schema, program) = checked_program(schema, source, source_len, true)?;
        let template = Controller::from_program(program, schema)?;
        let inputs = template.inputs();
        let names = inputs
            .names()
            .iter()
            .map(|n| CString::new(n.as_str()).unwrap_or_default())
            .collect();
        let widths = inputs.types().iter().map(|t| t.width()).collect::<Vec<_>>();
        let offsets = widths
            .iter()
            .scan(0, |at, w| {
                let start = *at;
                *at += w;
                Some(start)
            })
            .collect();
        put(
            out,
            lingo_controller {
                template,
                names,
                offsets,
                widths,
            },
        );
        Ok(())
    })
}

/// How many values `lingo_act` reads: every input of the schema, flat, in
/// schema order (vectors by component, bools as 0 or 1).
#[no_mangle]
pub unsafe extern "C" fn lingo_controller_input_width(c: *const lingo_controller) -> usize {
    guard::value(0, || {
        handle(c, "controller").map_or(0, |c| c.widths.iter().sum())
    })
}

/// How many values `lingo_act` writes.
#[no_mangle]
pub unsafe extern "C" fn lingo_controller_output_width(c: *const lingo_controller) -> usize {
    guard::value(0, || {
        handle(c, "controller").map_or(0, |c| c.template.output_width())
    })
}

/// How many named inputs the schema has.
#[no_mangle]
pub unsafe extern "C" fn lingo_controller_input_count(c: *const lingo_controller) -> usize {
    guard::value(0, || handle(c, "controller").map_or(0, |c| c.names.len()))
}

/// The name of input `index` (owned by the controller); NULL when out of
/// range.
#[no_mangle]
pub unsafe extern "C" fn lingo_controller_input_name(
    c: *const lingo_controller,
    index: usize,
) -> *const c_char {
    c.as_ref()
        .and_then(|c| c.names.get(index))
        .map_or(std::ptr::null(), |n| n.as_ptr())
}

/// Where the input `name` sits in `lingo_act`'s input array and how many
/// values it takes.
#[no_mangle]
pub unsafe extern "C" fn lingo_controller_input_slot(
    c: *const lingo_controller,
    name: *const c_char,
    offset: *mut usize,
    width: *mut usize,
    error: *mut c_char,
    error_size: usize,
) -> lingo_status {
    guard(error, error_size, || {
        let c = handle(c, "controller")?;
        let name = c_str(name, "name")?;
        if offset.is_null() || width.is_null() {
            return Err(Failure::null("offset/width"));
        }
        let i = c
            .names
            .iter()
            .position(|n| n.to_bytes() == name.as_bytes())
            .ok_or_else(|| Failure::from(RuntimeError::UnknownInput(name.to_string())))?;
        *offset = c.offsets[i];
        *width = c.widths[i];
        Ok(())
    })
}

/// The static bound on operations one call may charge.
#[no_mangle]
pub unsafe extern "C" fn lingo_controller_op_bound(c: *const lingo_controller) -> u64 {
    guard::value(0, || {
        handle(c, "controller").map_or(0, |c| c.template.program().op_bound)
    })
}

/// Free a controller (NULL is a no-op). Call states made from it stay
/// valid: each holds what it needs.
#[no_mangle]
pub unsafe extern "C" fn lingo_controller_free(c: *mut lingo_controller) {
    guard::free(c);
}

/// A new call state for `controller`, for one thread.
#[no_mangle]
pub unsafe extern "C" fn lingo_call_state_new(
    controller: *const lingo_controller,
    out: *mut *mut lingo_call_state,
    error: *mut c_char,
    error_size: usize,
) -> lingo_status {
    guard(error, error_size, || {
        out_ptr(out, "out")?;
        let c = handle(controller, "controller")?;
        put(
            out,
            lingo_call_state {
                controller: c.template.clone(),
                inputs: c.widths.iter().sum(),
                outputs: c.template.output_width(),
                message: MessageBuf::new(),
            },
        );
        Ok(())
    })
}

/// Run the controller once: read `n_in` inputs (`lingo_controller_input_width`
/// of them), write `n_out` outputs (`lingo_controller_output_width`).
/// Allocates nothing. On an error the outputs are unspecified and
/// `lingo_call_state_message` says what happened; the state stays usable.
#[no_mangle]
pub unsafe extern "C" fn lingo_act(
    state: *mut lingo_call_state,
    inputs: *const f64,
    n_in: usize,
    outputs: *mut f64,
    n_out: usize,
) -> lingo_status {
    let Ok(state) = handle_mut(state, "state") else {
        return lingo_status::LINGO_ERROR_NULL;
    };
    let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        if (inputs.is_null() && n_in > 0) || (outputs.is_null() && n_out > 0) {
            state
                .message
                .set(format_args!("`inputs` or `outputs` is NULL"));
            return lingo_status::LINGO_ERROR_NULL;
        }
        if n_in != state.inputs || n_out != state.outputs {
            state.message.set(format_args!(
                "the controller reads {} input value(s) and writes {} output value(s); given {n_in} and {n_out}",
                state.inputs, state.outputs
            ));
            return lingo_status::LINGO_ERROR_WIDTH;
        }
        // A NULL pointer is a valid empty array in C but not in Rust.
        let inputs = if n_in == 0 {
            &[][..]
        } else {
            std::slice::from_raw_parts(inputs, n_in)
        };
        let outputs = if n_out == 0 {
            &mut [][..]
        } else {
            std::slice::from_raw_parts_mut(outputs, n_out)
        };
        match state.controller.act_flat(inputs, outputs) {
            Ok(()) => lingo_status::LINGO_OK,
            Err(e) => {
                state.message.set(format_args!("{e}"));
                lingo_status::of(&e)
            }
        }
    }));
    run.unwrap_or_else(|panic| {
        state.message.set(format_args!(
            "lingo panicked: {}",
            guard::panic_message(&*panic)
        ));
        lingo_status::LINGO_ERROR_PANIC
    })
}

/// The message of the last failed `lingo_act` on this state (owned by the
/// state; empty before any failure).
#[no_mangle]
pub unsafe extern "C" fn lingo_call_state_message(state: *const lingo_call_state) -> *const c_char {
    state
        .as_ref()
        .map_or(c"`state` is NULL".as_ptr(), |s| s.message.as_ptr())
}

/// Free a call state (NULL is a no-op).
#[no_mangle]
pub unsafe extern "C" fn lingo_call_state_free(state: *mut lingo_call_state) {
    guard::free(state);
}
