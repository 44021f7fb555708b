//! A controller step allocates nothing: the hot path is closures over a
//! preallocated frame. Checked with a counting global allocator.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    // Per thread: the test harness's own thread allocates now and then
    // while it waits for the test, and those are not the controller's.
    // A const-initialised Cell needs no allocation and no destructor.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn controller_steps_do_not_allocate() {
    for (file, schema) in [
        (
            "examples/controllers/pick_and_place.rhai",
            "panda-pick-and-place",
        ),
        ("examples/controllers/stack.rhai", "panda-stack"),
        ("examples/controllers/push.rhai", "panda-push"),
        ("examples/controllers/rlbench_reach.rhai", "rlbench-pose"),
    ] {
        let src =
            std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file))
                .unwrap();
        let schema = lingo::envs::schema(schema).unwrap();
        let mut c = lingo::runtime::Controller::compile(&src, &schema).unwrap();
        let mut inputs = c.inputs();
        let mut out = vec![0.0; c.output_width()];
        for (k, x) in inputs.as_mut_slice().iter_mut().enumerate() {
            *x = (k as f64 * 0.37).sin() * 0.1;
        }
        c.act(&inputs, &mut out).unwrap();
        let before = allocations();
        for step in 0..100 {
            inputs.as_mut_slice()[0] = step as f64 * 0.001;
            c.act(&inputs, &mut out).unwrap();
        }
        assert_eq!(allocations() - before, 0, "{file} allocated");
    }
}
