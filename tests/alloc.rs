//! No heap allocation per tick in steady state, proven with a counting global allocator. The
//! suite is one binary whose tests run on many threads at once, so the allocator counts only
//! the allocations of the thread that is measuring.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use arbor::bt::{Loader, ManualClock, Registry};

struct Counting;

thread_local! {
    // Const-initialised, so reading them never allocates (no lazy initialisation on first use).
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    // `try_with`: a thread being torn down has no locals left, and allocates then too.
    let _ = COUNTING.try_with(|on| {
        if on.get() {
            let _ = ALLOCS.try_with(|n| n.set(n.get() + 1));
        }
    });
}

/// Allocations by this thread while `f` runs.
fn allocations(f: impl FnOnce()) -> usize {
    ALLOCS.with(|n| n.set(0));
    COUNTING.with(|on| on.set(true));
    f();
    COUNTING.with(|on| on.set(false));
    ALLOCS.with(|n| n.get())
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static A: Counting = Counting;

#[test]
fn ticking_allocates_nothing_in_steady_state() {
    let r: Registry<ManualClock> = Registry::new();
    let extra = "version: 1\nblackboard: {t: 0.2}\ntree:\n  reactive_fallback:\n    - parallel:\n        success: 1\n        children:\n          - timeout: {seconds: 0.5, child: {wait: {seconds: \"{t}\"}}}\n          - retry: {n: 3, child: always_failure}\n    - while_do_else:\n        - inverter: always_success\n        - always_success\n        - repeat: {n: 2, child: {delay: {seconds: 0.1, child: always_success}}}\n";
    let dir = std::env::temp_dir().join(format!("arbor-alloc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("mixed.yaml"), extra).unwrap();
    for file in [
        "benches/trees/a_fallbacks.yaml",
        "benches/trees/b_sequence.yaml",
        "benches/trees/c_reactive.yaml",
        dir.join("mixed.yaml").to_str().unwrap(),
    ] {
        let (_, mut tree) = Loader::new(&r).load(std::path::Path::new(file)).unwrap();
        let mut clock = ManualClock::default();
        for _ in 0..10 {
            tree.tick(&mut clock);
            clock.advance(0.05);
        }
        let n = allocations(|| {
            for _ in 0..1_000 {
                tree.tick(&mut clock);
                clock.advance(0.05);
            }
        });
        assert_eq!(n, 0, "{file}: {n} allocations in 1000 ticks");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_counter_sees_this_threads_allocations() {
    // Without this the test above could pass with a counter that never counts.
    let n = allocations(|| drop(std::hint::black_box(Vec::<u64>::with_capacity(8))));
    assert_eq!(n, 1);
}
