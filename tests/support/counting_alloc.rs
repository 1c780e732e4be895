//! A global allocator that counts allocations and live bytes per thread, for the no-allocation
//! tests and for checking that a free releases memory (the panic tests). Counting per thread
//! keeps the test harness's own threads (which may allocate at any moment while a test runs)
//! out of the count: only the measuring thread's path is judged. A binary has one global
//! allocator, so mounting this module installs it for every test of the binary; the counters
//! cost a thread-local add per allocation, which no test beside the measuring ones notices.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

pub struct Counting;

#[global_allocator]
static GLOBAL: Counting = Counting;

thread_local! {
    // const-initialised and without Drop: reading it never allocates or registers a destructor.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
    /// Bytes allocated minus bytes freed by this thread (negative when it frees what another
    /// thread allocated).
    static LIVE: Cell<isize> = const { Cell::new(0) };
}

fn count(allocated: usize, freed: usize) {
    let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + usize::from(allocated > 0)));
    let _ = LIVE.try_with(|n| n.set(n.get() + allocated as isize - freed as isize));
}

/// Allocations and reallocations made so far by the calling thread.
pub fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

/// Bytes the calling thread holds: allocated minus freed.
#[allow(dead_code)] // read by the panic tests only; the other binaries count allocations
pub fn live_bytes() -> isize {
    LIVE.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count(layout.size(), 0);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        count(0, layout.size());
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count(new_size, layout.size());
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}
