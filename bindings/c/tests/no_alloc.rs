//! `lingo_act` allocates nothing, on success and on its error paths (a
//! wrong width, NULL pointers, a non-finite output): the header promises
//! it. Checked with a counting global allocator, through the same
//! `extern "C"` functions a C program calls.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ptr;

use lingo_c::*;

struct Counting;

thread_local! {
    // Per thread, as in the crate's own allocation test: the harness's
    // thread allocates while it waits, and those are not lingo's.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(p, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe fn state_for(source: &str, schema: &str) -> (*mut lingo_call_state, usize, usize) {
    let name = std::ffi::CString::new(schema).unwrap();
    let mut s = ptr::null_mut();
    assert_eq!(
        lingo_schema_bundled(name.as_ptr(), &mut s, ptr::null_mut(), 0),
        lingo_status::LINGO_OK
    );
    let mut c = ptr::null_mut();
    let status = lingo_controller_compile(
        s,
        source.as_ptr().cast(),
        source.len(),
        &mut c,
        ptr::null_mut(),
        0,
    );
    assert_eq!(status, lingo_status::LINGO_OK);
    let mut state = ptr::null_mut();
    assert_eq!(
        lingo_call_state_new(c, &mut state, ptr::null_mut(), 0),
        lingo_status::LINGO_OK
    );
    let widths = (
        lingo_controller_input_width(c),
        lingo_controller_output_width(c),
    );
    lingo_controller_free(c);
    lingo_schema_free(s);
    (state, widths.0, widths.1)
}

#[test]
fn lingo_act_allocates_nothing_even_when_it_fails() {
    let source = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples/controllers/pick_and_place.rhai"),
    )
    .unwrap();
    unsafe {
        let (state, n_in, n_out) = state_for(&source, "panda-pick-and-place");
        let (nan, nan_in, nan_out) = state_for(
            "fn controller(gripper_position) { sqrt(gripper_position - [1.0, 1.0, 1.0]) }",
            "panda-reach",
        );
        let mut inputs = vec![0.05; n_in];
        let mut out = vec![0.0; n_out];
        let nan_inputs = vec![0.0; nan_in];
        let mut nan_outputs = vec![0.0; nan_out];
        let before = allocations();
        for step in 0..1000 {
            inputs[0] = step as f64 * 1e-4;
            assert_eq!(
                lingo_act(state, inputs.as_ptr(), n_in, out.as_mut_ptr(), n_out),
                lingo_status::LINGO_OK
            );
            assert_eq!(
                lingo_act(state, inputs.as_ptr(), n_in - 1, out.as_mut_ptr(), n_out),
                lingo_status::LINGO_ERROR_WIDTH
            );
            assert_eq!(
                lingo_act(state, ptr::null(), n_in, out.as_mut_ptr(), n_out),
                lingo_status::LINGO_ERROR_NULL
            );
            assert_eq!(
                lingo_act(
                    nan,
                    nan_inputs.as_ptr(),
                    nan_in,
                    nan_outputs.as_mut_ptr(),
                    nan_out
                ),
                lingo_status::LINGO_ERROR_NON_FINITE
            );
        }
        assert_eq!(allocations() - before, 0, "lingo_act allocated");
        let message = std::ffi::CStr::from_ptr(lingo_call_state_message(nan))
            .to_str()
            .unwrap();
        assert!(message.contains("not finite"), "{message}");
        lingo_call_state_free(state);
        lingo_call_state_free(nan);
    }
}
