//! A global allocator that counts allocations, for the allocation tests of
//! every crate (each test binary includes this file with `#[path]`, since a
//! `#[global_allocator]` belongs to one binary).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::Mutex;

struct Counting;

thread_local! {
    // Per thread: the test harness allocates on its own threads while a test
    // runs (collecting the results of the tests that finish), which a global
    // counter would charge to the test. A `Cell<usize>` needs no destructor,
    // so the allocator may touch it at any point of a thread's life.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn tally() {
    // `try_with` fails only while the thread's locals are being torn down.
    let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
}

// SAFETY: every call is forwarded unchanged to the system allocator, which
// upholds the GlobalAlloc contract; the counter has no effect on memory.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        tally();
        // SAFETY: same layout the caller gave us, forwarded as is.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: ptr was returned by System.alloc with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        tally();
        // SAFETY: forwarded unchanged; the caller guarantees the contract.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Counting tests of one binary also take turns, so that one test's timing
/// does not depend on another's.
pub static SERIAL: Mutex<()> = Mutex::new(());

/// Allocations made by `f` on this thread (`f` must not hand work to others).
pub fn count(mut f: impl FnMut()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}
