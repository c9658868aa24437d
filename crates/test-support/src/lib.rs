//! Helpers shared by the workspace's tests. Not published.
//!
//! [`CountingAllocator`] is the one counting global allocator of the allocation-free tests
//! (fuzzy `evaluate`, the drives' `step`, sensing queries, behaviours and coordinators, a full
//! simulation tick). A test binary installs it with
//!
//! ```
//! use braitenberg_test_support::{CountingAllocator, allocations_during};
//!
//! #[global_allocator]
//! static GLOBAL: CountingAllocator = CountingAllocator;
//!
//! fn main() {
//!     let n = allocations_during(|| {
//!         core::hint::black_box(vec![1u8; 10]);
//!     });
//!     assert_eq!(n, 1);
//! }
//! ```
//!
//! and reads the count with [`allocations`] or [`allocations_during`].
//!
//! The count is per thread (the test harness runs tests on several threads), so a test sees
//! only the allocations of its own thread. Every call that hands out memory counts once:
//! `alloc`, `alloc_zeroed` and `realloc` (a `realloc` may move the block); `dealloc` does not.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// A global allocator that forwards every call to [`System`] unchanged and counts, per thread,
/// the calls that hand out memory.
#[derive(Debug, Clone, Copy, Default)]
pub struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn bump() {
    // `try_with`: no panic while a thread is being torn down.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: forwards every call to the system allocator unchanged; only counts.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        bump();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

/// Allocations counted so far on this thread (only while [`CountingAllocator`] is the global
/// allocator; otherwise always 0).
pub fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

/// Allocations counted on this thread while `f` runs.
pub fn allocations_during(f: impl FnOnce()) -> u64 {
    let before = allocations();
    f();
    allocations() - before
}

/// Every file under `dir`, in every subfolder, sorted; none if `dir` does not exist (the corpus
/// and conformance replays walk their data folders with it).
///
/// # Panics
/// On an unreadable folder entry.
#[must_use]
pub fn files_under(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    fn walk(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for entry in entries {
            let path = entry.expect("a readable folder entry").path();
            if path.is_dir() {
                walk(&path, out);
            } else {
                out.push(path);
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, &mut out);
    out.sort();
    out
}
